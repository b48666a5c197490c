"""Compiled careful path for degenerate data: polish every candidate of the suspect roots,
remove duplicates, give each mode a root slot (the numpy engine's fk_numpy._careful_modes and
_assign_slots).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.angles import _wrap_in_range
from ..tolerances import PATIENCE, STEP_TOL
from .candidates import _candidate_residuals, _job_candidates, _start_z
from .legs import _pose_distance, _residual
from .polish import _newton
from .workspace import (C_BEST, C_BEST_END, C_CAND, C_CAND_V, C_CAND_V_END, C_CAND_Z, C_CAND_Z_END, C_CS, C_CS_END,
                        C_DX, C_DX_END, C_FX, C_FX_END, C_JAC, C_JAC_END, C_MODES, C_MRES, C_RANK, C_RES, C_SEEN,
                        C_SEEN_END, C_X, C_X_END, CV)


@njit(cache=True, inline="always")
def _careful_candidates(L, l, r1, r2, r3, roots, pos, order, near, nearreal, suspect, max_iter, poses, valid, resid,
                        C, R, cw, ci):
    """The candidate poses C (nc, 3) and residuals R of the careful path: the modes already
    polished from roots that are not suspect, and every candidate of every suspect tried root
    (``near``; from polynomial.start_z_cs, ``nearreal`` the near-real roots) polished by
    Newton, with its mirror.  Returns their number."""
    cz = cw[C_CAND_Z:C_CAND_Z_END]
    cv = cw[C_CAND_V:C_CAND_V_END]
    x = cw[C_X:C_X_END]
    cs = cw[C_CS:C_CS_END]
    k = 0
    for s in range(24):
        if valid[s] and not suspect[order[s] % 12]:
            C[k, 0] = poses[s, 0]
            C[k, 1] = poses[s, 1]
            C[k, 2] = poses[s, 2]
            R[k] = resid[s]
            k += 1
    seen = ci[C_SEEN:C_SEEN_END]
    nseen = 0
    for i in range(12):
        s = pos[i]
        if not (suspect[i] and near[s]):
            continue
        # a root with the start of one done already (the other root of a near-real conjugate
        # pair) would add the same candidates bit for bit, which the deduplication drops
        z0 = _start_z(roots[s].real, roots[s].imag, nearreal[s])
        again = False
        for j in range(nseen):
            if _start_z(roots[seen[j]].real, roots[seen[j]].imag, nearreal[seen[j]]) == z0:
                again = True
                break
        if again:
            continue
        seen[nseen] = s
        nseen += 1
        _job_candidates(L, l, r1, r2, r3, z0, 0, cz, cv)
        _candidate_residuals(L, l, r1, r2, r3, cz, cv, 6)
        for c in range(6):
            x[0] = cz[c]
            x[1] = math.atan2(cv[CV + c], cv[c])
            x[2] = math.atan2(cv[3 * CV + c], cv[2 * CV + c])
            for j in range(4):
                cs[j] = cv[j * CV + c]
            rx = _newton(L, l, r1, r2, r3, x, cs, max_iter, STEP_TOL, cw[C_JAC:C_JAC_END], cw[C_FX:C_FX_END],
                         cw[C_DX:C_DX_END], PATIENCE)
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
    return k


@njit(cache=True, inline="always")
def _distinct_modes(L, tol, dedupe_tol, C, R, nc, rank, modes, mres):
    """The candidates within tol, best residual first, without duplicates (closer than
    dedupe_tol): into modes (m, 3) and mres.  Returns m."""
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
    return m


@njit(cache=True, inline="always")
def _assign_slots(L, roots, modes, mres, m, bd, best, poses, valid, resid):
    """Give each mode the free root slot nearest its Z: poses, valid, resid (24[, 3]) are
    rewritten.  bd (m,), best (m,): work."""
    for s in range(24):
        valid[s] = False
        resid[s] = np.nan
        for j in range(3):
            poses[s, j] = np.nan
    # greedy: the (mode, slot) pair of smallest |root - Z| / L first, ties by mode then slot
    # (the order of module_fk._assign_slots' sorted tuples).  Each unplaced mode keeps its
    # nearest free slot (first in slot order among equals); the pair taken is the smallest
    # of those (first in mode order among equals), and the modes whose slot it took look again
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


@njit(cache=True)
def _careful(L, l, r1, r2, r3, roots, pos, order, near, nearreal, suspect, tol, dedupe_tol, max_iter,
             poses, valid, resid, cw, ci):
    """Every candidate of every suspect tried root (``near``; ``nearreal``: the near-real ones,
    :func:`.modes._make_jobs`) and its mirror is polished, joined
    with the modes already polished from the other roots, those within tol are kept,
    duplicates removed (best residual first), and each mode gets the free root slot nearest
    its Z.  cw (CAREFUL_FLOATS,), ci (CAREFUL_INTS,): work (:mod:`.workspace`)."""
    nsus = 0
    for i in range(12):
        if suspect[i] and near[pos[i]]:
            nsus += 1
    nc = 24 + 12 * nsus
    C = cw[C_CAND:C_CAND + 3 * nc].reshape((nc, 3))
    R = cw[C_RES:C_RES + nc]
    modes = cw[C_MODES:C_MODES + 3 * nc].reshape((nc, 3))
    mres = cw[C_MRES:C_MRES + nc]
    nc = _careful_candidates(L, l, r1, r2, r3, roots, pos, order, near, nearreal, suspect, max_iter, poses, valid,
                             resid, C, R, cw, ci)
    m = _distinct_modes(L, tol, dedupe_tol, C, R, nc, ci[C_RANK:C_RANK + nc], modes, mres)
    # the candidates' residuals are no longer needed: R holds the nearest distances per mode
    _assign_slots(L, roots, modes, mres, m, R, ci[C_BEST:C_BEST_END], poses, valid, resid)
