"""Compiled careful path for degenerate data: polish every candidate of the suspect roots,
remove duplicates, give each mode a root slot.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from .candidates import CV, _candidate_residuals, _job_candidates
from .legs import _pose_distance, _residual
from .polish import PATIENCE, _newton
from ....numerics._kernels.angles import _wrap_in_range


#: careful-path workspace sizes (_careful): up to 24 + 12 * 12 candidate poses
_NC_MAX = 24 + 12 * 12


CAREFUL_FLOATS = 8 * _NC_MAX + 64 + 6 * CV


CAREFUL_INTS = 2 * _NC_MAX + 24


@njit(cache=True)
def _careful(L, l, r1, r2, r3, roots, pos, order, near, suspect, tol, dedupe_tol, max_iter,
             poses, valid, resid, cw, ci):
    """module_fk._careful_modes + _assign_slots: every candidate of every suspect near-real
    root (and its mirror) is polished, joined with the modes already polished from the other
    roots, those within tol are kept, duplicates removed (best residual first), and each mode
    gets the free root slot nearest its Z.  cw (CAREFUL_FLOATS,), ci (CAREFUL_INTS,): work."""
    nsus = 0
    for i in range(12):
        if suspect[i] and near[pos[i]]:
            nsus += 1
    nc = 24 + 12 * nsus
    C = cw[0:3 * nc].reshape((nc, 3))
    R = cw[3 * _NC_MAX:3 * _NC_MAX + nc]
    modes = cw[4 * _NC_MAX:4 * _NC_MAX + 3 * nc].reshape((nc, 3))
    mres = cw[7 * _NC_MAX:7 * _NC_MAX + nc]
    o = 8 * _NC_MAX
    cz = cw[o + 64:o + 64 + CV]
    cv = cw[o + 64 + CV:o + 64 + 6 * CV]
    x = cw[o + 30:o + 33]
    cs = cw[o + 33:o + 37]
    J = cw[o + 37:o + 46]
    f = cw[o + 46:o + 49]
    dx = cw[o + 49:o + 52]
    rank = ci[0:nc]
    best = ci[_NC_MAX:_NC_MAX + nc]
    k = 0
    for s in range(24):
        if valid[s] and not suspect[order[s] % 12]:
            C[k, 0] = poses[s, 0]
            C[k, 1] = poses[s, 1]
            C[k, 2] = poses[s, 2]
            R[k] = resid[s]
            k += 1
    seen = ci[2 * _NC_MAX:2 * _NC_MAX + 12]
    nseen = 0
    for i in range(12):
        s = pos[i]
        if not (suspect[i] and near[s]):
            continue
        # a root with the real part of one done already (the other root of a conjugate
        # pair) would add the same candidates bit for bit, which the deduplication drops
        again = False
        for j in range(nseen):
            if roots[seen[j]].real == roots[s].real:
                again = True
                break
        if again:
            continue
        seen[nseen] = s
        nseen += 1
        _job_candidates(L, l, r1, r2, r3, roots[s].real, 0, cz, cv)
        _candidate_residuals(L, l, r1, r2, r3, cz, cv, 6)
        for c in range(6):
            x[0] = cz[c]
            x[1] = math.atan2(cv[CV + c], cv[c])
            x[2] = math.atan2(cv[3 * CV + c], cv[2 * CV + c])
            for j in range(4):
                cs[j] = cv[j * CV + c]
            rx = _newton(L, l, r1, r2, r3, x, cs, max_iter, 1e-15, J, f, dx, PATIENCE)
            C[k, 0] = x[0]
            C[k, 1] = x[1]
            C[k, 2] = x[2]
            R[k] = rx
            k += 1
            m1 = _wrap_in_range(-x[1])
            m2 = _wrap_in_range(-x[2])
            C[k, 0] = -x[0]
            C[k, 1] = m1
            C[k, 2] = m2
            R[k] = rx if (m1 == -x[1] and m2 == -x[2]) else _residual(L, l, r1, r2, r3, -x[0], m1, m2)
            k += 1
    nc = k
    # candidates by residual, stable (insertion sort: nc is a few dozen; NaN last)
    for q in range(nc):
        u = q
        b = q - 1
        while b >= 0 and (R[rank[b]] > R[u] or (R[rank[b]] != R[rank[b]] and R[u] == R[u])):
            rank[b + 1] = rank[b]
            b -= 1
        rank[b + 1] = u
    m = 0
    for q in range(nc):
        k = rank[q]
        if not (R[k] <= tol):
            continue
        new = True
        for j in range(m):
            if abs(C[k, 0] - modes[j, 0]) <= dedupe_tol * L and _pose_distance(
                    C[k, 0], C[k, 1], C[k, 2], modes[j, 0], modes[j, 1], modes[j, 2], L) <= dedupe_tol:
                new = False
                break
        if new:
            modes[m, 0] = C[k, 0]
            modes[m, 1] = C[k, 1]
            modes[m, 2] = C[k, 2]
            mres[m] = R[k]
            m += 1
    for s in range(24):
        valid[s] = False
        resid[s] = np.nan
        for j in range(3):
            poses[s, j] = np.nan
    # greedy: the (mode, slot) pair of smallest |root - Z| / L first, ties by mode then slot
    # (the order of module_fk._assign_slots' sorted tuples).  Each unplaced mode keeps its
    # nearest free slot (first in slot order among equals); the pair taken is the smallest
    # of those (first in mode order among equals), and the modes whose slot it took look again
    bd = R  # the candidates' residuals are no longer needed: nearest distances per mode
    for i in range(m):
        best[i] = -1
    placed = 0
    while placed < min(m, 24):
        bi = -1
        for i in range(m):
            if best[i] == -2:  # placed
                continue
            if best[i] == -1:
                bs = -1
                d = np.inf
                for s in range(24):
                    if not valid[s]:
                        ds = abs(roots[s] - modes[i, 0]) / L
                        if ds < d or bs < 0:
                            d = ds
                            bs = s
                best[i] = bs
                bd[i] = d
            if bi < 0 or bd[i] < bd[bi]:
                bi = i
        bs = best[bi]
        best[bi] = -2
        valid[bs] = True
        poses[bs, 0] = modes[bi, 0]
        poses[bs, 1] = modes[bi, 1]
        poses[bs, 2] = modes[bi, 2]
        resid[bs] = mres[bi]
        placed += 1
        for i in range(m):
            if best[i] == bs:
                best[i] = -1
