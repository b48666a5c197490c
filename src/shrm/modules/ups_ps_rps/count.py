"""How far a float mode count can be trusted: root clusters near the real axis, duplicate modes.

A real assembly mode belongs to a real root Z of the FK polynomial.  Where two roots nearly
meet on (or next to) the real axis -- the module is near a singularity, where two modes merge
-- rounding decides whether the solver sees two real roots or a complex pair, so a float count
may be off by two there (tests/oracle/README.md measures it).  This stage, run after the modes
of either engine:

1. drops a mode that lies within ``dedupe_tol`` (pose distance, Z/L and rad) of a mode with a
   smaller leg residual (the first of equals kept), so no two reported modes are closer;
2. flags each root that lies within COUNT_MARGIN of the real axis and within 2 COUNT_MARGIN of
   another root (relative to max(|Z|, L)), and each root farther from the axis that still
   gave a mode (a loose conjugate pair that polished to a real mode: a perturbed near-double
   real root, whose partner may be missing): a *cluster* root;
3. ``count_certain`` (per module) is False where any root is a cluster root, and
   ``near_singular`` (per slot) marks the valid modes of cluster roots.

The tests are written once (:func:`near_axis_cs`, :func:`roots_close_cs`); the loops are the
engine's (numpy here, :mod:`._kernels.count` compiled), with the same order of the duplicate
rule.  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np

from ...numerics.primitives import fmax
from ...tolerances import COUNT_MARGIN
from .pose import pose_distance_cs


def near_axis_cs(zr, zi, L, margin):
    """Whether the root Z = zr + i zi (m) lies within ``margin`` max(|Z|, L) of the real axis."""
    return zi * zi <= margin * margin * fmax(zr * zr + zi * zi, L * L)


def roots_close_cs(zr, zi, yr, yi, L, margin):
    """Whether root Y = yr + i yi lies within 2 ``margin`` max(|Z|, L) of root Z = zr + i zi (m)."""
    dr = zr - yr
    di = zi - yi
    return dr * dr + di * di <= 4.0 * margin * margin * fmax(zr * zr + zi * zi, L * L)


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


def drop_duplicates(L, poses, valid, residual, dedupe_tol):
    """Drop (in place: valid False, pose and residual NaN) every mode within dedupe_tol of a
    mode with a smaller residual, pairs (i < j) in slot order: of a close pair the one with
    the larger residual goes (j on a tie).  Arrays (n, 24[, 3]), L (n,)."""
    P = np.where(valid[..., None], poses, np.nan)
    d = pose_distance_cs(P[:, :, None, 0], P[:, :, None, 1], P[:, :, None, 2],
                         P[:, None, :, 0], P[:, None, :, 1], P[:, None, :, 2], L[:, None, None])
    n = poses.shape[1]
    close = (d <= dedupe_tol) & np.triu(np.ones((n, n), bool), 1)
    for m in np.flatnonzero(close.any((1, 2))):
        for i, j in zip(*np.nonzero(close[m])):
            if not (valid[m, i] and valid[m, j]):
                continue
            k = i if residual[m, i] > residual[m, j] else j
            valid[m, k] = False
            residual[m, k] = np.nan
            poses[m, k] = np.nan


def count_flags(L, roots, poses, valid, residual, dedupe_tol, margin=COUNT_MARGIN):
    """The stage of the module docstring on flattened results (n, 24[, 3]), L (n,): duplicates
    dropped in place; returns (count_certain (n,) bool, near_singular (n, 24) bool)."""
    drop_duplicates(L, poses, valid, residual, dedupe_tol)
    cl = cluster_roots(roots, valid, L, margin)
    return ~cl.any(-1), cl & valid
