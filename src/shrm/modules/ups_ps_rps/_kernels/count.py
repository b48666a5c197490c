"""Compiled count flags and duplicate rule (:mod:`..count`): the shared tests, compiled loops.

:func:`count_module` runs at the end of each module's modes in :func:`.fk_all.fk_all` (while the
module is in cache); :func:`count_flags` is the same over a batch.  Imported only when numba is
installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....numerics._kernels.bind import compiled
from ..count import near_axis_cs, roots_close_cs
from .legs import _pose_distance

_near_axis = compiled(near_axis_cs, inline="always")
_roots_close = compiled(roots_close_cs, inline="always")

#: roots farther than SUPERSET x margin from the axis cannot be within 2 margin of a root within
#: margin of it (|Im Z_j| <= 3 margin max(|Z_k|, L) and max(|Z_j|, L) >= (1 - 2 margin)
#: max(|Z_k|, L)), so the cluster test looks at those roots only: the same flags as the full
#: test of count.cluster_roots, for margin <= 0.1
SUPERSET = 4.0


@njit(cache=True)
def _drop_duplicates(Lm, tol, poses, valid, resid):
    """count.drop_duplicates for one module: poses (24, 3), valid and resid (24,)."""
    for i in range(24):
        if not valid[i]:
            continue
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
def count_module(Lm, dedupe_tol, margin, roots, poses, valid, resid, near, cand):
    """count.count_flags for one module: roots (24,), poses (24, 3), valid, resid (24,)
    (duplicates dropped in place), near (24,) written; cand (24,) int work.  Returns
    count_certain."""
    _drop_duplicates(Lm, dedupe_tol, poses, valid, resid)
    nc = 0
    for k in range(24):
        near[k] = False
        if _near_axis(roots[k].real, roots[k].imag, Lm, SUPERSET * margin):
            cand[nc] = k
            nc += 1
    ok = True
    for a in range(nc):
        k = cand[a]
        zr, zi = roots[k].real, roots[k].imag
        axis = _near_axis(zr, zi, Lm, margin)
        cl = valid[k] and not axis
        if axis:
            for b in range(nc):
                j = cand[b]
                if j != k and _roots_close(zr, zi, roots[j].real, roots[j].imag, Lm, margin):
                    cl = True
                    break
        near[k] = cl and valid[k]
        ok = ok and not cl
    for k in range(24):  # a mode of a root far from the axis (only candidates were looked at)
        if valid[k] and not _near_axis(roots[k].real, roots[k].imag, Lm, SUPERSET * margin):
            near[k] = True
            ok = False
    return ok


@njit(cache=True)
def count_flags(L, roots, poses, valid, resid, dedupe_tol, margin, certain, near):
    """count.count_flags for n modules: L (n,), roots (n, 24), poses (n, 24, 3), valid and
    resid (n, 24) (duplicates dropped in place); certain (n,) and near (n, 24) written."""
    cand = np.empty(24, np.int64)
    for m in range(L.shape[0]):
        certain[m] = count_module(L[m], dedupe_tol, margin, roots[m], poses[m], valid[m], resid[m], near[m], cand)
