"""The one-call entry of the compiled hexapod arm IK (:func:`ik_checked`: the input checks,
:func:`~.iterate.ik_batch` and the result's fields), as the 3-RPS kernel's
(:func:`shrm.modules.rps3._arm_ik.checked.ik_checked`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ...ups_ps_rps._kernels.arm_ik.checked import first_bad_target
from .iterate import ik_batch


@njit(cache=True, error_model="numpy")
def ik_checked(A, Bp, size, unit, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step,
               ttol, rot_tol, legs0, poses0, legs, poses, end, sig, info, status, iters, smod, refused, at_limit):
    """arm_ik's one-call route (solve.py, _fast).  Returns, before solving, 1 when a target is
    not finite or not a rigid transform, 2 when a start leg is not finite and positive or lies
    outside its stroke, 3 when a start pose is not finite (the caller then goes the checking
    route, which says which and why); else 0 after solving.  Start legs0, poses0 (S, n, 6),
    S = 1 (one start for every target) or T; out: ik_batch's legs, poses (T, n, 6), end, sig,
    info, and status (T,) int8, iters, smod (T,) int, refused (T,) (NaN unless SINGULAR),
    at_limit (T, n, 6) bool."""
    if first_bad_target(targets, rot_tol) >= 0:
        return 1
    S, n = legs0.shape[0], legs0.shape[1]
    for s in range(S):
        for k in range(n):
            for j in range(6):
                v = legs0[s, k, j]
                if not (0.0 < v < np.inf and lo[k, j] <= v <= hi[k, j]):
                    return 2
                if not np.isfinite(poses0[s, k, j]):
                    return 3
    for t in range(targets.shape[0]):
        s = t if S > 1 else 0
        legs[t] = legs0[s]
        poses[t] = poses0[s]
    ik_batch(A, Bp, size, unit, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step,
             ttol, legs, poses, end, sig, info)
    for t in range(targets.shape[0]):
        status[t], iters[t], smod[t] = int(info[t, 0]), int(info[t, 1]), int(info[t, 4])
        refused[t] = info[t, 5] if smod[t] >= 0 else np.nan
        for k in range(n):
            for j in range(6):
                at_limit[t, k, j] = legs[t, k, j] <= lo[k, j] or legs[t, k, j] >= hi[k, j]
    return 0
