"""The step of one iteration of the compiled hexapod arm IK, for modules of six legs: the damped
normal matrix over the free legs and the minimum-norm step (:func:`_min_norm_step`), the active
set (:func:`_bounded_step`), the secondary motion away from the limits (:func:`_limit_avoidance`),
the cap on the leg change (:func:`_step_cap`) and the blocking test (:func:`_blocking`): the rules
of :mod:`shrm.arm.ik.reference` and of the 2-UPS/PS+RPS kernel
(:mod:`shrm.modules.ups_ps_rps._kernels.arm_ik.step`, written there for three legs), with the
legs per module taken from the arrays' shapes.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.linalg import cholesky_solve
from ....tolerances import IK_ACTIVE_SET_PASSES, IK_DAMPING, IK_LIMIT_GAIN, IK_LIMIT_MARGIN


@njit(cache=True, error_model="numpy")
def _factor(C, w, free, m, A):
    """The Cholesky factor (lower triangle of A (6, 6)) of C W^-1 C^T + mu I over the free legs
    (m rows of C (n, dof, 6)), mu = IK_DAMPING times the mean diagonal.  False when it is not
    positive definite (no step exists)."""
    for a in range(m):
        for b in range(a + 1):
            A[a, b] = 0.0
    for k in range(C.shape[0]):
        iw = 1.0 / w[k]
        for j in range(C.shape[1]):
            if free[k, j]:
                for a in range(m):
                    ca = C[k, j, a] * iw
                    for b in range(a + 1):
                        A[a, b] += ca * C[k, j, b]
    tr = 0.0
    for a in range(m):
        tr += A[a, a]
    mu = IK_DAMPING * tr / m
    for a in range(m):
        for b in range(a + 1):
            s = A[a, b] + (mu if a == b else 0.0)
            for q in range(b):
                s -= A[a, q] * A[b, q]
            if a == b:
                if not s > 0.0:
                    return False
                A[a, a] = math.sqrt(s)
            else:
                A[a, b] = s / A[b, b]
    return True


@njit(cache=True, error_model="numpy")
def _min_norm_step(C, w, free, e, m, A, y, dr):
    """dr (n, dof) minimising sum_k w_k |dr_k|**2 subject to C dr = e (m rows of C used) over the
    free legs (0 elsewhere): dr = W^-1 C^T y with (C W^-1 C^T + mu I) y = e.  False when the
    normal matrix is singular."""
    if not _factor(C, w, free, m, A):
        return False
    cholesky_solve(A, m, e, y)
    for k in range(C.shape[0]):
        iw = 1.0 / w[k]
        for j in range(C.shape[1]):
            s = 0.0
            if free[k, j]:
                for a in range(m):
                    s += C[k, j, a] * y[a]
            dr[k, j] = s * iw
    return True


@njit(cache=True, error_model="numpy")
def _bounded_step(C, w, lo, hi, legs, e, m, free, A, y, dr):
    """The minimum-norm step with the legs at a stroke limit that it would push outwards held
    fixed (an active set, at most IK_ACTIVE_SET_PASSES passes).  False when no step exists."""
    free[:] = True
    for _ in range(IK_ACTIVE_SET_PASSES):
        if not _min_norm_step(C, w, free, e, m, A, y, dr):
            return False
        changed = False
        for k in range(C.shape[0]):
            for j in range(C.shape[1]):
                if free[k, j] and ((legs[k, j] <= lo[k, j] and dr[k, j] < 0.0)
                                   or (legs[k, j] >= hi[k, j] and dr[k, j] > 0.0)):
                    free[k, j] = False
                    changed = True
        if not changed:
            return True
    return True


@njit(cache=True, error_model="numpy")
def _limit_avoidance(C, w, free, m, A, lo, hi, legs, z, s, u, dr):
    """Add to dr the secondary motion (:func:`shrm.modules.ups_ps_rps._kernels.arm_ik.step._limit_avoidance`):
    each free leg beyond IK_LIMIT_MARGIN of its half stroke from the middle pulled back by
    IK_LIMIT_GAIN of the excess, projected onto the task's weighted null space (the factor in
    A).  Returns whether it added anything."""
    n, dof = C.shape[0], C.shape[1]
    anyz = False
    for k in range(n):
        for j in range(dof):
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
            for j in range(dof):
                t += C[k, j, a] * z[k, j]
        s[a] = t
    cholesky_solve(A, m, s, u)
    for k in range(n):
        iw = 1.0 / w[k]
        for j in range(dof):
            if free[k, j]:
                t = 0.0
                for a in range(m):
                    t += C[k, j, a] * u[a]
                dr[k, j] += z[k, j] - t * iw
    return True


@njit(cache=True, error_model="numpy")
def _step_cap(size, dr, leg_step):
    """The factor (<= 1) that keeps every leg change within leg_step times its module's size (m)."""
    cap = 1.0
    for k in range(dr.shape[0]):
        for j in range(dr.shape[1]):
            a = abs(dr[k, j])
            if a * cap > leg_step * size[k]:
                cap = leg_step * size[k] / a
    return cap


@njit(cache=True, error_model="numpy")
def _blocking(C, e, m, legs, lo, hi, out):
    """Legs at a stroke limit that the descent direction C^T e pushes outwards, into out (n, dof);
    returns whether there is one."""
    any_ = False
    for k in range(C.shape[0]):
        for j in range(C.shape[1]):
            g = 0.0
            for a in range(m):
                g += C[k, j, a] * e[a]
            out[k, j] = (legs[k, j] <= lo[k, j] and g < 0.0) or (legs[k, j] >= hi[k, j] and g > 0.0)
            any_ = any_ or out[k, j]
    return any_
