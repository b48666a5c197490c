"""The module's forward-kinematics polynomial: degree 24 in Z, even (degree 12 in w = (Z/L)**2).

Coefficients from the generated resultant (derivation/resultant.py, docs/derivation.md), roots
as companion-matrix eigenvalues (the numpy engine; the compiled engine uses Aberth lanes,
:mod:`._kernels.roots`).  Frames and units: :mod:`shrm.conventions`."""
import numpy as np

from ...numerics.primitives import fmax, logical_not, select
from .tolerances import ROOT_ZERO_FLUSH, SORT_IMAG_TOL
from ._generated.resultant_coeffs import resultant_coefficients_w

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
    c = polynomial_coefficients(L, l, legs)
    w = _companion_roots_w(c)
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
