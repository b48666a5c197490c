"""The step of one iteration of the compiled whole-arm IK: the active set of legs held at their
stroke limits (:func:`_bounded_step`), the secondary motion away from the limits in the task's
null space (:func:`_limit_avoidance`), the cap on the leg change (:func:`_step_cap`) and the
test for legs at a limit that block the descent (:func:`_blocking`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from .....numerics._kernels.linalg import cholesky_solve
from .....tolerances import IK_ACTIVE_SET_PASSES, IK_LIMIT_GAIN, IK_LIMIT_MARGIN
from .normal import _min_norm_step


@njit(cache=True, error_model="numpy")
def _limit_avoidance(C, w, free, m, A, lo, hi, legs, z, s, u, dr):
    """Add to dr the secondary motion: each free leg farther than IK_LIMIT_MARGIN (of its half
    stroke) from the middle of its stroke pulled back by IK_LIMIT_GAIN of the excess, projected
    onto the null space of the task (weighted: z - W^-1 C^T (C W^-1 C^T)^-1 C z, with the
    factor in A), so that to first order it does not change the end pose.  Returns whether it
    added anything."""
    n = C.shape[0]
    anyz = False
    for k in range(n):
        for j in range(3):
            z[k, j] = 0.0
            half = 0.5 * (hi[k, j] - lo[k, j])
            if free[k, j] and half < np.inf:
                v = (legs[k, j] - 0.5 * (lo[k, j] + hi[k, j])) / half
                x = abs(v) - IK_LIMIT_MARGIN
                if x > 0.0:
                    z[k, j] = -IK_LIMIT_GAIN * x * half * (1.0 if v > 0 else -1.0)
                    anyz = True
    if not anyz:
        return False
    for a in range(m):
        t = 0.0
        for k in range(n):
            for j in range(3):
                t += C[k, j, a] * z[k, j]
        s[a] = t
    cholesky_solve(A, m, s, u)
    for k in range(n):
        iw = 1.0 / w[k]
        for j in range(3):
            if free[k, j]:
                t = 0.0
                for a in range(m):
                    t += C[k, j, a] * u[a]
                dr[k, j] += z[k, j] - t * iw
    return True


@njit(cache=True, error_model="numpy")
def _bounded_step(C, w, lo, hi, legs, e, m, free, A, y, dr):
    """The minimum-norm step with the legs at a stroke limit that it would push outwards held
    fixed (an active set, at most IK_ACTIVE_SET_PASSES passes).  Returns False when no step
    exists (every leg held, or a singular normal matrix)."""
    n = C.shape[0]
    for k in range(n):
        for j in range(3):
            free[k, j] = True
    for _ in range(IK_ACTIVE_SET_PASSES):
        if not _min_norm_step(C, w, free, e, m, A, y, dr):
            return False
        changed = False
        for k in range(n):
            for j in range(3):
                if free[k, j] and ((legs[k, j] <= lo[k, j] and dr[k, j] < 0.0)
                                   or (legs[k, j] >= hi[k, j] and dr[k, j] > 0.0)):
                    free[k, j] = False
                    changed = True
        if not changed:
            return True
    return True


@njit(cache=True, error_model="numpy")
def _step_cap(L, dr, leg_step):
    """The factor (<= 1) that keeps every leg change within leg_step times its module's L."""
    cap = 1.0
    for k in range(dr.shape[0]):
        for j in range(3):
            a = abs(dr[k, j])
            if a * cap > leg_step * L[k]:
                cap = leg_step * L[k] / a
    return cap


@njit(cache=True, error_model="numpy")
def _blocking(C, e, m, legs, lo, hi, out):
    """Legs at a stroke limit that the descent direction C^T e pushes outwards, into out (n, 3);
    returns whether there is one."""
    any_ = False
    for k in range(C.shape[0]):
        for j in range(3):
            g = 0.0
            for a in range(m):
                g += C[k, j, a] * e[a]
            out[k, j] = (legs[k, j] <= lo[k, j] and g < 0.0) or (legs[k, j] >= hi[k, j] and g > 0.0)
            any_ = any_ or out[k, j]
    return any_
