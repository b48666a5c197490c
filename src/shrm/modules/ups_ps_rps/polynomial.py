"""The module's forward-kinematics polynomial: degree 24 in Z, even (degree 12 in w = (Z/L)**2).

Coefficients from the generated resultant (derivation/resultant.py, docs/derivation.md), roots
as companion-matrix eigenvalues (the numpy engine; the compiled engine uses Aberth lanes,
:mod:`._kernels.roots`).  Frames and units: :mod:`shrm.conventions`.

Long legs (mean squared leg p = S/3 above SHIFT_MIN_MEAN_LEG2 L**2): eight of the twelve roots
in w then crowd near w = p, a cluster the coefficients in w cannot resolve in double precision
(derivation/derive_shifted.py).  Those modules take their roots from two polynomials
(:func:`combine_roots`, both engines): the roots with Re w < c/2 from the coefficients in w,
those with Re w >= c/2 from the same polynomial in u = w - c, c = p - 1 - l**2 (coefficients
:func:`shifted_coefficients`), each where it is well conditioned; numpy takes the roots of both
as companion eigenvalues (:func:`polynomial_roots_w`), the compiled engine from its Aberth lanes
(``fk_all._long_roots_w``)."""
import numpy as np

from ...numerics.primitives import fmax, logical_not, select
from .tolerances import ROOT_ZERO_FLUSH, SHIFT_MIN_MEAN_LEG2, SORT_IMAG_TOL
from ._generated.resultant_coeffs import resultant_coefficients_w
from ._generated.shifted_coeffs import shifted_coefficients_u

#: SORT_IMAG_TOL**2 (the sort compares squares)
_SORT2 = SORT_IMAG_TOL * SORT_IMAG_TOL


N_ROOTS = 24


def polynomial_coefficients(L, l, legs):
    """Ascending coefficients of the FK polynomial in w = (Z/L)**2, shape (..., 13).

    The polynomial in Z (m) is ``sum_k c_k (Z/L)**(2k)``; its leading coefficient is the
    constant 20736 (derivation/resultant.py), so the degree is always 24 in Z.
    """
    L, l, legs = (np.asarray(x, dtype=float) for x in (L, l, legs))
    Rsq = legs**2 / (L[..., None] ** 2)
    lr = l / L
    return resultant_coefficients_w(lr, Rsq[..., 1], Rsq.sum(-1), (Rsq[..., 2] - Rsq[..., 0]) ** 2)


def mean_leg2(L, legs):
    """p = (r1**2 + r2**2 + r3**2) / (3 L**2) (1), shape (...,): the mean squared leg in units of L."""
    L, legs = np.asarray(L, dtype=float), np.asarray(legs, dtype=float)
    return (legs[..., 0] * legs[..., 0] + legs[..., 1] * legs[..., 1] + legs[..., 2] * legs[..., 2]) / (3.0 * (L * L))


def long_legs(L, legs):
    """(...,) bool: the modules whose roots come from two polynomials (mean squared leg above
    SHIFT_MIN_MEAN_LEG2 L**2; module docstring)."""
    return mean_leg2(L, legs) > SHIFT_MIN_MEAN_LEG2


def shifted_coefficients(L, l, legs):
    """(a, c): ascending coefficients a (..., 13) of the FK polynomial in u = (Z/L)**2 - c (the
    polynomial of :func:`polynomial_coefficients`, shifted) and the shift c = p - 1 - (l/L)**2
    (...,) (p: :func:`mean_leg2`).  The data p, e = R2 - p and D = (R3 - R1)**2 come from sums and
    differences of the legs, so that they carry relative errors of a few eps even when the legs
    are nearly equal and long (derivation/derive_shifted.py)."""
    L, l, legs = (np.asarray(x, dtype=float) for x in (L, l, legs))
    r1, r2, r3 = legs[..., 0], legs[..., 1], legs[..., 2]
    L2 = L * L
    lr = l / L
    p = mean_leg2(L, legs)
    e = ((r2 - r1) * (r2 + r1) + (r2 - r3) * (r2 + r3)) / (3.0 * L2)
    D = ((r3 - r1) * (r3 + r1) / L2) ** 2
    return shifted_coefficients_u(lr, p, e, D), p - 1.0 - lr * lr


def polynomial_roots_w(L, l, legs):
    """The 12 complex roots in w = (Z/L)**2 of the FK polynomial, shape (..., 12), in no
    particular order: companion eigenvalues of :func:`polynomial_coefficients`, and for the
    modules with :func:`long_legs` the combination of the module docstring (when the two
    polynomials' roots on either side of Re w = c/2 do not add up to 12, the roots in w alone)."""
    L, l, legs = (np.asarray(x, dtype=float) for x in (L, l, legs))
    W = _companion_roots_w(polynomial_coefficients(L, l, legs))
    shape = W.shape[:-1]
    long = np.broadcast_to(long_legs(L, legs), shape)
    if np.any(long):
        W = W.astype(complex)  # (eigvals gives real arrays when every root is real)
        Ll, ll = np.broadcast_to(L, shape)[long], np.broadcast_to(l, shape)[long]
        a, c = shifted_coefficients(Ll, ll, np.broadcast_to(legs, shape + (3,))[long])
        W[long] = combine_roots(W[long], _companion_roots_w(a) + c[:, None], c)
    return W


def combine_roots(W, V, c):
    """Rows (n, 12) of roots in w from the coefficients in w (W) and in u = w - c (V, already
    shifted back): W's roots with Re w < c/2 and V's with Re w >= c/2, in that order; a row
    whose counts do not add up to 12 keeps W."""
    half = 0.5 * c[:, None]
    cat = np.concatenate([W, V], axis=-1).astype(complex)
    take = np.concatenate([W.real < half, V.real >= half], axis=-1)
    fits = take.sum(-1) == 12
    order = np.argsort(~take, axis=-1, kind="stable")[:, :12]  # the taken ones, in order
    return np.where(fits[:, None], np.take_along_axis(cat, order, axis=-1), W)


def polynomial_roots(L, l, legs):
    """All 24 complex roots Z (m) of the FK polynomial (numpy: companion-matrix eigenvalues).

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m).
    legs : array-like, shape (..., 3)
        Leg lengths (r1, r2, r3) (m).

    Returns
    -------
    roots : ndarray, complex, shape (..., 24)
        Z (m), sorted by (is non-real, real part, imaginary part) so that real roots come first
        in increasing order; mirror pairs Z, -Z are both present (the polynomial is even in Z).
    """
    L = np.asarray(L, dtype=float)
    w = polynomial_roots_w(L, l, legs)
    z = np.sqrt(w.astype(complex))
    Zs = np.concatenate([z, -z], axis=-1) * L[..., None]
    # canonical sign of pure-imaginary/real zero parts for stable output
    Zs = np.where(np.abs(Zs.real) < ROOT_ZERO_FLUSH, 0.0 + 1j * Zs.imag, Zs)
    return _sort_roots(Zs, L)


def _companion_roots_w(c):
    """Roots in w (..., 12) of polynomials with ascending coefficients c (..., 13):
    eigenvalues of the companion matrix."""
    shape = c.shape[:-1]
    monic = c[..., :12] / c[..., 12:13]
    comp = np.zeros(shape + (12, 12))
    comp[..., 1:, :-1] = np.eye(11)
    comp[..., :, -1] = -monic
    return np.linalg.eigvals(comp)


def root_is_nonreal_cs(zr, zi, L):
    """The sort key of a root Z = zr + i zi (m) of a module of size L (m): True where |Im Z| >
    SORT_IMAG_TOL max(|Z|, L) (compared on squares).  Written once for both engines."""
    return zi * zi > _SORT2 * fmax(zr * zr + zi * zi, L * L)


def root_flags_cs(zr, zi, L, imag_tol, loose_imag_tol):
    """Which roots Z = zr + i zi (m) are tried as real (module_fk_all): ``near`` where |Im Z| <=
    imag_tol max(|Z|, L), and ``loose`` where not near but |Im Z| <= max(imag_tol,
    loose_imag_tol) max(|Z|, L) (compared on squares; which root of a loose conjugate pair is
    tried is the engine's choice).  Written once for both engines."""
    a2 = fmax(zr * zr + zi * zi, L * L)
    it2 = imag_tol * imag_tol
    lt2 = fmax(it2, loose_imag_tol * loose_imag_tol)
    near = zi * zi <= it2 * a2
    return near, logical_not(near) & (zi * zi <= lt2 * a2)


def start_z_cs(zr, zi, near):
    """Z (m) from which a tried root Z = zr + i zi is polished: Re Z for a near-real root,
    Re Z + Im Z for a loose one (:func:`root_flags_cs`), so that the two roots of a loose
    conjugate pair (perhaps two close real roots pushed off the axis by rounding, whose modes
    lie on either side of Re Z) start apart; odd in Z, like the leg equations (the mirror
    -Z starts at the mirror).  Written once for both engines."""
    return select(near, zr, zr + zi)


def _sort_roots(Zs, L):
    """Roots Zs (..., 24) (m) sorted by (non-real, real part, imaginary part)."""
    nonreal = root_is_nonreal_cs(Zs.real, Zs.imag, L[..., None])
    order = np.lexsort((Zs.imag, Zs.real, nonreal), axis=-1)
    return np.take_along_axis(Zs, order, axis=-1)
