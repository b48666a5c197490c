"""How far a float mode count can be trusted: root clusters near the real axis, duplicate modes.

A real assembly mode belongs to a real root Z of the FK polynomial.  Where two roots nearly
meet on (or next to) the real axis -- the module is near a singularity, where two modes merge
-- rounding decides whether the solver sees two real roots or a complex pair, so a float count
may be off by two (or more) there (tests/oracle/README.md measures it).  This stage, run after
the modes of either engine:

1. flags each root that lies within COUNT_MARGIN of the real axis and within 2 COUNT_MARGIN of
   another root (relative to max(|Z|, L)), and each root farther from the axis that still
   gave a mode (a loose conjugate pair that polished to a real mode: a perturbed near-double
   real root, whose partner may be missing): a *cluster* root;
2. ``count_certain`` (per module) is False where any root is a cluster root, and
   ``near_singular`` (per slot) marks the valid modes of cluster roots.

No two reported modes are closer than ``dedupe_tol`` (pose distance, Z/L and rad) in either
engine: two slots closer than DUPLICATE_FACTOR dedupe_tol send the module down the careful
path, which keeps one mode of every group closer than dedupe_tol (tests/test_oracle_agreement.py
checks it on the near-singular modules).  Copies of a mode further apart than that (near a
singularity Newton can stall at several points ~1e-6 apart) are not merged, since two genuine
modes can be as close (the oracle finds real pairs 3e-8 apart); their count is flagged instead.

Modules with long legs (rms leg > 4 L) have the roots of their polynomial in u tested in u
instead (:func:`long_leg_cluster_roots`, both engines, after them; docs/derivation.md, "Long
legs").

The tests are written once (:func:`near_axis_cs`, :func:`close_radius2_cs`,
:func:`roots_close_cs`); the loops are the engine's (numpy here, :mod:`._kernels.count`
compiled).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np

from ...numerics.primitives import fmax
from .tolerances import COUNT_MARGIN, LONG_COUNT_ROUNDING_ULPS


def near_axis_cs(zr, zi, L, margin):
    """Whether the root Z = zr + i zi (m) lies within ``margin`` max(|Z|, L) of the real axis."""
    return zi * zi <= margin * margin * fmax(zr * zr + zi * zi, L * L)


def close_radius2_cs(zr, zi, L, margin):
    """(2 ``margin`` max(|Z|, L))**2 (m**2): the squared radius around root Z = zr + i zi (m)
    within which another root makes a cluster."""
    return 4.0 * margin * margin * fmax(zr * zr + zi * zi, L * L)


def roots_close_cs(zr, zi, yr, yi, L, margin):
    """Whether root Y = yr + i yi lies within 2 ``margin`` max(|Z|, L) of root Z = zr + i zi (m)."""
    dr = zr - yr
    di = zi - yi
    return dr * dr + di * di <= close_radius2_cs(zr, zi, L, margin)


def cluster_roots(roots, valid, L, margin=COUNT_MARGIN):
    """Cluster roots (..., 24) bool of roots (..., 24) complex (m) with modes ``valid`` (..., 24)
    of modules L (...,) m."""
    zr, zi = roots.real, roots.imag
    Lb = np.asarray(L, dtype=float)[..., None]
    axis = near_axis_cs(zr, zi, Lb, margin)
    close = roots_close_cs(zr[..., :, None], zi[..., :, None], zr[..., None, :], zi[..., None, :],
                           Lb[..., None], margin)
    n = roots.shape[-1]
    close &= ~np.eye(n, dtype=bool)
    return (axis & close.any(-1)) | (valid & ~axis)


def count_flags(L, roots, valid, margin=COUNT_MARGIN):
    """The flags of the module docstring for flattened results roots, valid (n, 24), L (n,):
    (count_certain (n,) bool, near_singular (n, 24) bool)."""
    cl = cluster_roots(roots, valid, L, margin)
    return ~cl.any(-1), cl & valid


def long_leg_cluster_roots(roots, valid, L, c, margin=COUNT_MARGIN):
    """Cluster roots (n, 24) of modules with long legs (polynomial.long_legs): roots (n, 24)
    complex (m), modes ``valid`` (n, 24), L (n,) m, c (n,) the shift of
    polynomial.shifted_coefficients (units of L**2).

    Their roots with Re w >= c/2 (w = (Z/L)**2) come from the polynomial in u = w - c
    (polynomial.combine_roots), where they lie at separate scales and are resolved as an
    ordinary module's roots are in w; measured in Z they all crowd within ~1/(2 (r/L)**2) of
    |Z| ~ r, inside COUNT_MARGIN, and every mode would be flagged.  So these roots are tested in
    u as an ordinary module's are in Z (w = z**2 doubles the relative margins): near the axis
    when |Im u| <= 2 margin max(|u|, 1), and a cluster with a root of the same sign of Re Z
    within max(4 margin max(|u|, 1), LONG_COUNT_ROUNDING_ULPS eps c) (the rounding of u
    recomputed from Z); the other roots (those of the polynomial in w) as in
    :func:`cluster_roots`."""
    c = np.asarray(c, dtype=float)[:, None]
    z = roots / np.asarray(L, dtype=float)[:, None]
    w = z * z
    u = w - c
    upper = w.real >= 0.5 * c
    au2 = np.maximum(u.real * u.real + u.imag * u.imag, 1.0)
    axis = u.imag * u.imag <= 4.0 * margin * margin * au2
    rad = np.maximum(4.0 * margin * np.sqrt(au2), LONG_COUNT_ROUNDING_ULPS * np.finfo(float).eps * c)
    close = np.abs(u[:, :, None] - u[:, None, :]) <= rad[:, :, None]
    close &= (z.real[:, :, None] * z.real[:, None, :] > 0) & upper[:, None, :]
    close &= ~np.eye(roots.shape[-1], dtype=bool)
    in_u = (axis & close.any(-1)) | (valid & ~axis)
    return np.where(upper, in_u, cluster_roots(roots, valid, L, margin))
