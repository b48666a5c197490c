"""The module's forward-kinematics polynomial: degree 24 in Z, even (degree 12 in w = (Z/L)**2).

Coefficients from the generated resultant (derivation/resultant.py, docs/derivation.md), roots
as companion-matrix eigenvalues (the numpy engine; the compiled engine uses Aberth lanes,
:mod:`._kernels.roots`).  Frames and units: :mod:`shrm.conventions`."""
import numpy as np

from ._generated.resultant_coeffs import resultant_coefficients_w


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
    """All 24 complex roots Z (m) of the FK polynomial, shape (..., 24), sorted.

    Sorted by (is non-real, real part, imaginary part) so that real roots come first in
    increasing order; mirror pairs Z, -Z are both present (the polynomial is even in Z).
    """
    L = np.asarray(L, dtype=float)
    c = polynomial_coefficients(L, l, legs)
    w = _companion_roots_w(c)
    z = np.sqrt(w.astype(complex))
    Zs = np.concatenate([z, -z], axis=-1) * L[..., None]
    # canonical sign of pure-imaginary/real zero parts for stable output
    Zs = np.where(np.abs(Zs.real) < 1e-300, 0.0 + 1j * Zs.imag, Zs)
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


def _sort_roots(Zs, L, imag_tol=1e-6):
    nonreal = np.abs(Zs.imag) > imag_tol * np.maximum(np.abs(Zs), L[..., None])
    order = np.lexsort((Zs.imag, Zs.real, nonreal), axis=-1)
    return np.take_along_axis(Zs, order, axis=-1)
