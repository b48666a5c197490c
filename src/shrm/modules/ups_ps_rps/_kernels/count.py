"""Compiled count flags and duplicate rule (:mod:`..count`): the shared tests, compiled loops.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....numerics._kernels.bind import compiled
from ..count import near_axis_cs, roots_close_cs
from .legs import _pose_distance

_near_axis = compiled(near_axis_cs, inline="always")
_roots_close = compiled(roots_close_cs, inline="always")


@njit(cache=True)
def _drop_duplicates(Lm, tol, poses, valid, resid):
    """count.drop_duplicates for one module: poses (24, 3), valid and resid (24,)."""
    for i in range(24):
        for j in range(i + 1, 24):
            if not (valid[i] and valid[j]):
                continue
            if _pose_distance(poses[i, 0], poses[i, 1], poses[i, 2], poses[j, 0], poses[j, 1], poses[j, 2],
                              Lm) <= tol:
                k = i if resid[i] > resid[j] else j
                valid[k] = False
                resid[k] = np.nan
                for c in range(3):
                    poses[k, c] = np.nan


@njit(cache=True)
def count_flags(L, roots, poses, valid, resid, dedupe_tol, margin, certain, near):
    """count.count_flags for n modules: L (n,), roots (n, 24), poses (n, 24, 3), valid and
    resid (n, 24) (duplicates dropped in place); certain (n,) and near (n, 24) written."""
    for m in range(L.shape[0]):
        Lm = L[m]
        _drop_duplicates(Lm, dedupe_tol, poses[m], valid[m], resid[m])
        ok = True
        for k in range(24):
            zr, zi = roots[m, k].real, roots[m, k].imag
            axis = _near_axis(zr, zi, Lm, margin)
            cl = valid[m, k] and not axis
            if axis:
                for j in range(24):
                    if j != k and _roots_close(zr, zi, roots[m, j].real, roots[m, j].imag, Lm, margin):
                        cl = True
                        break
            near[m, k] = cl and valid[m, k]
            ok = ok and not cl
        certain[m] = ok
