"""Whether the modules of a hexapod arm IK's solutions sit in their working modes, compiled
(:func:`check_kernel`): each module followed from its home pose (:func:`..geometry.home_pose`)
along the straight leg segment to its legs in CONTINUATION_STEPS_DEFAULT equal steps of the
compiled tracking with fk_track's defaults (:func:`_code`) -- the default continuation of
:meth:`shrm.modules.base.ModuleType.follow` that :meth:`~shrm.modules.base.ModuleType.working_mode_codes`
runs for the type -- and the pose it reaches compared with the solution's within
MODE_MATCH_TOL_DEFAULT (:func:`..pose.pose_distance`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....tolerances import TRACK_MAX_ITER_DEFAULT, TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT
from ...base import NO_WORKING_MODE, ON_BRANCH, OTHER_BRANCH
from .._kernels.track import _jacobian, _quaternion, _residual, _rotation_vector, _sigma_min, _solve_in_place, _turn
from ..tolerances import HEXAPOD_NEWTON_RES_STOP, HEXAPOD_NEWTON_STEP_TOL
from .kin import NK, _det_bound, _dist, _finite6, _module
from .trial import module_scratch


@njit(cache=True, error_model="numpy")
def _home(A, Bp, legs, x):
    """The home pose (0, 0, h, 0, 0, 0) into x (:func:`..geometry.home_height`: the mean squared
    legs matched); False where there is none."""
    c1, c2 = 0.0, 0.0
    for j in range(6):
        d0, d1, d2 = Bp[j, 0] - A[j, 0], Bp[j, 1] - A[j, 1], Bp[j, 2] - A[j, 2]
        c2 += (d0 * d0 + d1 * d1 + d2 * d2 - legs[j] * legs[j]) / 6.0
        c1 += d2 / 6.0
    disc = c1 * c1 - c2
    x[:] = 0.0
    x[2] = -c1 + math.sqrt(disc) if disc >= 0.0 else np.nan
    return disc >= 0.0


@njit(cache=True, error_model="numpy")
def _step(A, Bp, r, x, size, unit, res_stop, sc, Jm):
    """One continuation step: Newton (:func:`.._kernels.track._newton`'s steps) from the guess x
    (6,) to legs r (6,) (m), in place, stopped once the residual is <= res_stop (m) (or at
    HEXAPOD_NEWTON_STEP_TOL, or after TRACK_MAX_ITER_DEFAULT steps).  Returns (the residual
    max_j |r_j(q) - r_j| (m) at the result's quaternion q, sigma_min of its scaled J or the
    bound of :func:`.kin._det_bound` where that is >= TRACK_SING_TOL_DEFAULT)."""
    q, p, Rb, e, f, J, dx, M, d, dq = sc
    _quaternion(x[3], x[4], x[5], q)
    p[0], p[1], p[2] = x[0], x[1], x[2]
    res = _residual(A, Bp, r, q, p, Rb, e, f) if _finite6(x) else np.nan
    for _ in range(TRACK_MAX_ITER_DEFAULT):
        if not res > res_stop:
            break
        _jacobian(Rb, e, M)
        if not _solve_in_place(M, f, dx):
            dx[:] = np.nan
        p[0], p[1], p[2] = p[0] + dx[0], p[1] + dx[1], p[2] + dx[2]
        _turn(dx, q, dq)
        res = _residual(A, Bp, r, q, p, Rb, e, f)
        step = max(max(abs(dx[0]), abs(dx[1]), abs(dx[2])) / unit, max(abs(dx[3]), abs(dx[4]), abs(dx[5])))
        if not step > HEXAPOD_NEWTON_STEP_TOL:
            break
    x[0], x[1], x[2] = p[0], p[1], p[2]
    _rotation_vector(q, x)
    _jacobian(Rb, e, J)
    for j in range(6):
        for a in range(6):
            Jm[j, a] = J[j, a] / size if a >= 3 else J[j, a]
    b = _det_bound(Jm, M)
    return res, (b if b >= TRACK_SING_TOL_DEFAULT else _sigma_min(Jm, 1.0, M, d))


@njit(cache=True, error_model="numpy")
def _code(A, Bp, size, unit, ttol, legs, pose, n_steps, match_tol, x, x1, r0, rt, K, Wm):
    """The code of one module at legs (6,) (m) and pose (6,) against its working mode: the steps
    of the numpy continuation (fk_track from grid point to grid point of the leg segment, with
    its defaults: residual <= ttol (m), sigma_min >= TRACK_SING_TOL_DEFAULT, a move within
    TRACK_MAX_STEP_DEFAULT), each Newton started from the linear extrapolation of the two
    previous grid points' poses and, but for the last, stopped at ttol (the same poses to
    within ttol; the last one to rounding)."""
    if not _home(A, Bp, legs, x):
        return NO_WORKING_MODE
    _module(A, Bp, x, K, 0, r0)
    y = Wm[1]
    for s in range(1, n_steps + 1):
        for j in range(6):
            rt[j] = r0[j] + (s / n_steps) * (legs[j] - r0[j])
        for a in range(6):
            y[a] = x[a]
            if s > 1:
                x[a] = 2.0 * x[a] - x1[a]
            x1[a] = y[a]
        res, sm = _step(A, Bp, rt, x, size, unit, HEXAPOD_NEWTON_RES_STOP * unit if s == n_steps else ttol, Wm[7],
                        Wm[4])
        if not (res <= ttol and _finite6(x) and sm >= TRACK_SING_TOL_DEFAULT
                and _dist(y, x, size, Wm[2], Wm[3]) <= TRACK_MAX_STEP_DEFAULT):
            return NO_WORKING_MODE
    return ON_BRANCH if _dist(x, pose, size, Wm[2], Wm[3]) <= match_tol else OTHER_BRANCH


@njit(cache=True, error_model="numpy")
def check_kernel(A, Bp, size, unit, ttol, legs, poses, info, reached, off, n_steps, match_tol, other):
    """arm_ik's working-branch check of T solutions (legs, poses (T, n, 6) of modules of joints
    A, Bp (n, 6, 3) m; info (T, 6), its status in column 0) in place: the modules of every
    target whose status is ``reached`` whose code (:func:`_code`) is not ON_BRANCH into other
    (T, n) bool (the other targets' rows all False), and status ``off`` into info where any is."""
    K, Wm = np.empty((1, NK)), module_scratch()
    x, x1, r0, rt = np.empty(6), np.empty(6), np.empty(6), np.empty(6)
    for t in range(legs.shape[0]):
        check = info[t, 0] == reached
        any_off = False
        for k in range(legs.shape[1]):
            other[t, k] = check and _code(A[k], Bp[k], size[k], unit[k], ttol[k], legs[t, k], poses[t, k], n_steps,
                                          match_tol, x, x1, r0, rt, K, Wm) != ON_BRANCH
            any_off = any_off or other[t, k]
        if any_off:
            info[t, 0] = off
