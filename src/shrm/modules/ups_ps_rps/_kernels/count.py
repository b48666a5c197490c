"""Compiled count flags (:mod:`..count`): the shared tests, compiled loops.

:func:`count_module` runs at the end of each module's modes in :func:`.fk_all.fk_all` (while the
module is in cache); :func:`count_flags` is the same over a batch.  Imported only when numba is
installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....numerics._kernels.bind import compiled
from ..count import close_radius2_cs, near_axis_cs, roots_close_cs

_near_axis = compiled(near_axis_cs, inline="always")
_close_radius2 = compiled(close_radius2_cs, inline="always")
#: the shared closeness test, compiled (tests/test_shared_arithmetic.py pins it to the shared one)
_roots_close = compiled(roots_close_cs, inline="always", close_radius2_cs=_close_radius2)

#: roots farther than SUPERSET x margin from the axis cannot be within 2 margin of a root within
#: margin of it (|Im Z_j| <= 3 margin max(|Z_k|, L) and max(|Z_j|, L) >= (1 - 2 margin)
#: max(|Z_k|, L)), so the cluster test looks at those roots only: the same flags as the full
#: test of count.cluster_roots, for margin <= 0.1
SUPERSET = 4.0


@njit(cache=True, inline="always")
def _sort_by_real(roots, cand, nc):
    """cand[:nc] (root slots) sorted by Re Z (insertion sort: a handful of entries)."""
    for a in range(1, nc):
        u = cand[a]
        b = a - 1
        while b >= 0 and roots[cand[b]].real > roots[u].real:
            cand[b + 1] = cand[b]
            b -= 1
        cand[b + 1] = u


@njit(cache=True, inline="always")
def _has_close(roots, cand, nc, a, r2, Lm, margin):
    """Whether a root of cand[:nc] (sorted by Re Z) other than cand[a] is close to root cand[a]
    by roots_close_cs (Lm m, ``margin``); the scan stops where Re Z alone is farther than the
    radius, r2 = close_radius2_cs of root cand[a]."""
    zr, zi = roots[cand[a]].real, roots[cand[a]].imag
    for step in (1, -1):
        b = a + step
        while 0 <= b < nc:
            dr = zr - roots[cand[b]].real
            if dr * dr > r2:
                break
            if _roots_close(zr, zi, roots[cand[b]].real, roots[cand[b]].imag, Lm, margin):
                return True
            b += step
    return False


@njit(cache=True)
def count_module(Lm, margin, roots, valid, near, cand):
    """count.count_flags for one module: roots (24,) and valid (24,) in, near (24,) written;
    cand (24,) int work.  Returns count_certain."""
    nc = 0
    ok = True
    for k in range(24):
        inside = _near_axis(roots[k].real, roots[k].imag, Lm, SUPERSET * margin)
        # a mode of a root far from the axis is a cluster root; the others are looked at below
        near[k] = valid[k] and not inside
        ok = ok and not near[k]
        cand[nc] = k
        nc += 1 if inside else 0
    _sort_by_real(roots, cand, nc)
    for a in range(nc):
        k = cand[a]
        zr, zi = roots[k].real, roots[k].imag
        axis = _near_axis(zr, zi, Lm, margin)
        cl = valid[k] and not axis
        if axis:
            cl = _has_close(roots, cand, nc, a, _close_radius2(zr, zi, Lm, margin), Lm, margin)
        near[k] = cl and valid[k]
        ok = ok and not cl
    return ok


@njit(cache=True)
def count_flags(L, roots, valid, margin, certain, near):
    """count.count_flags for n modules: L (n,), roots (n, 24), valid (n, 24); certain (n,) and
    near (n, 24) written."""
    cand = np.empty(24, np.int64)
    for m in range(L.shape[0]):
        certain[m] = count_module(L[m], margin, roots[m], valid[m], near[m], cand)
