"""The one-call entry of the compiled whole-arm IK (:func:`ik_checked`: the input checks,
:func:`~.iterate.ik_batch` and the result's fields) and the check of the targets
(:func:`first_bad_target`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from .iterate import ik_batch


@njit(cache=True, error_model="numpy")
def ik_checked(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
               rot_tol, legs0, poses0, legs, poses, end, sig, info, status, iters, smod, refused, at_limit):
    """arm_ik's one-call route (solve.py, _fast): the input checks, ik_batch and the result's
    fields in one compiled call.  Returns, before solving, 1 when a target is not finite or not
    a rigid transform (:func:`first_bad_target`), 2 when a start leg is not finite and positive or lies
    outside its stroke, 3 when a start pose is not finite (the caller then goes the checking
    route, which says which and why); else 0 after solving.  Start legs0, poses0 (S, n, 3),
    S = 1 (one start for every target) or T; out: ik_batch's legs, poses (T, n, 3), end, sig,
    info, and status (T,) int8, iters, smod (T,) int, refused (T,) (NaN unless SINGULAR),
    at_limit (T, n, 3) bool."""
    if first_bad_target(targets, rot_tol) >= 0:
        return 1
    S, n = legs0.shape[0], legs0.shape[1]
    for s in range(S):
        for k in range(n):
            for j in range(3):
                v = legs0[s, k, j]
                if not (0.0 < v < np.inf and lo[k, j] <= v <= hi[k, j]):
                    return 2
                if not np.isfinite(poses0[s, k, j]):
                    return 3
    for t in range(targets.shape[0]):
        s = t if S > 1 else 0
        for k in range(n):
            for j in range(3):
                legs[t, k, j] = legs0[s, k, j]
                poses[t, k, j] = poses0[s, k, j]
    ik_batch(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
             legs, poses, end, sig, info)
    for t in range(targets.shape[0]):
        status[t], iters[t], smod[t] = int(info[t, 0]), int(info[t, 1]), int(info[t, 4])
        refused[t] = info[t, 5] if smod[t] >= 0 else np.nan
        for k in range(n):
            for j in range(3):
                at_limit[t, k, j] = legs[t, k, j] <= lo[k, j] or legs[t, k, j] >= hi[k, j]
    return 0


@njit(cache=True, error_model="numpy")
def first_bad_target(T, tol):
    """The first of T (N, 4, 4) that is not finite or not a rigid transform -- |R^T R - I| > tol,
    |det R - 1| > tol, or a last row other than (0, 0, 0, 1) -- or -1 (arm_ik's check, numpy's
    in solve.py, where as_array has checked the entries finite before)."""
    for t in range(T.shape[0]):
        M = T[t]
        for a in range(3):
            if not np.isfinite(M[a, 3]):  # (a NaN rotation or last row fails the tests below)
                return t
        dev = 0.0
        for i in range(3):
            for j in range(3):
                g = M[0, i] * M[0, j] + M[1, i] * M[1, j] + M[2, i] * M[2, j] - (1.0 if i == j else 0.0)
                dev = max(dev, abs(g))
        det = (M[0, 0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]) - M[0, 1] * (M[1, 0] * M[2, 2] - M[1, 2] * M[2, 0])
               + M[0, 2] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]))
        last = M[3, 0] != 0.0 or M[3, 1] != 0.0 or M[3, 2] != 0.0 or M[3, 3] != 1.0
        if not (dev <= tol and abs(det - 1.0) <= tol) or last:
            return t
    return -1
