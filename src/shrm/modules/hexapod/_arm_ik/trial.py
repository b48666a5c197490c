"""The modules of the compiled hexapod arm IK one at a time: tracking by the compiled Newton of
:mod:`.._kernels.track`, the check of the start (:func:`_start`), the trial step (pose step or
Newton, :func:`_trial`) and the line search (:func:`_line_search`), as
:mod:`shrm.modules.rps3._arm_ik.trial` for the 3-RPS type (the rules of :mod:`shrm.arm.ik.reference`).

Module scratch Wm (:func:`module_scratch`): r (6,) legs, y (6,) a pose, qa, qb (4,), Jm, M
(6, 6), d (6,) and the tracking kernel's scratch.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....tolerances import (IK_CORRECTOR_FLOOR, IK_CORRECTOR_RATIO, IK_MAX_HALVINGS, TRACK_MAX_ITER_DEFAULT,
                             TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT)
from ...ups_ps_rps._kernels.arm_ik.task import _error
from .._kernels.track import _newton, _scratch, _sigma_min
from .chain import arm_frames_k
from .kin import _dist, _finite6, _module, _scaled, _sigma


@njit(cache=True)
def module_scratch():
    """The module scratch Wm (the module doc)."""
    return (np.empty(6), np.empty(6), np.empty(4), np.empty(4), np.empty((6, 6)), np.empty((6, 6)), np.empty(6),
            _scratch())


@njit(cache=True, error_model="numpy")
def _newton_to(A, Bp, legs, x, K, k, unit, Wm):
    """Newton (:func:`.._kernels.track._newton`, TRACK_MAX_ITER_DEFAULT steps) from pose x (6,)
    to legs (6,) (m), in place; K[k] at the result; returns the residual max_j |r_j(x) - legs_j| (m)."""
    r = Wm[0]
    _newton(A, Bp, legs, x, unit, TRACK_MAX_ITER_DEFAULT, Wm[7], x)
    _module(A, Bp, x, K, k, r)
    res = 0.0
    for j in range(6):
        g = abs(r[j] - legs[j])
        if not g <= res:
            res = g if g == g else np.inf
    return res


@njit(cache=True, error_model="numpy")
def _start(A, Bp, size, unit, ttol, legs, poses, K, Wm):
    """Every module tracked from its given pose to its start legs (as fk_track with its defaults:
    the residual within ttol[k] (m), sigma_min >= TRACK_SING_TOL_DEFAULT, a move within
    TRACK_MAX_STEP_DEFAULT), in place (poses, K).  Returns -1, or the first module that does
    not track (its pose is not one of its legs)."""
    y = Wm[1]
    for k in range(A.shape[0]):
        y[:] = poses[k]
        res = _newton_to(A[k], Bp[k], legs[k], poses[k], K, k, unit[k], Wm)
        ok = (res <= ttol[k] and _finite6(poses[k])
              and _sigma(K, k, size[k], TRACK_SING_TOL_DEFAULT, Wm[4], Wm[5], Wm[6]) >= TRACK_SING_TOL_DEFAULT
              and _dist(y, poses[k], size[k], Wm[2], Wm[3]) <= TRACK_MAX_STEP_DEFAULT)
        if not ok:
            return k
    return -1


@njit(cache=True, error_model="numpy")
def _scaled_sigma(size, K, sig, Wm):
    """The exact sigma_min (n,) of every module's scaled J (records K) into sig."""
    for k in range(size.shape[0]):
        _scaled(K, k, size[k], Wm[4])
        sig[k] = _sigma_min(Wm[4], 1.0, Wm[5], Wm[6])


@njit(cache=True, error_model="numpy")
def _predict(poses, D, legs, nlegs, k, x):
    """The first-order prediction x (6,) = poses[k] + D[k]^T (nlegs[k] - legs[k])."""
    for q in range(6):
        x[q] = poses[k, q]
    for j in range(6):
        g = nlegs[k, j] - legs[k, j]
        for q in range(6):
            x[q] += D[k, j, q] * g


@njit(cache=True, error_model="numpy")
def _trial(A, Bp, size, unit, legs, poses, D, dr, alpha, lo, hi, cap, ttol, sing_tol, nlegs, nposes, nK, Wm):
    """The trial of step alpha cap dr (:func:`shrm.modules.rps3._arm_ik.trial._trial`): each
    module at the first-order prediction x = poses + D (clip(legs + alpha cap dr, lo, hi) -
    legs); where no leg is clipped to a limit and the legs of x lie within the strokes, x and
    those legs (the pose step), elsewhere Newton from x to the clipped legs.  Returns (-1, 0)
    when every module is accepted, else (the first that is not, its sigma_min; inf for a
    refused correction)."""
    r, y = Wm[0], Wm[1]
    for k in range(A.shape[0]):
        held = False
        for j in range(6):
            nlegs[k, j] = min(max(legs[k, j] + alpha * cap * dr[k, j], lo[k, j]), hi[k, j])
            held = held or nlegs[k, j] == lo[k, j] or nlegs[k, j] == hi[k, j]
        x = nposes[k]
        _predict(poses, D, legs, nlegs, k, x)
        pred = _dist(x, poses[k], size[k], Wm[2], Wm[3])
        _module(A[k], Bp[k], x, nK, k, r)
        inside = True
        for j in range(6):
            inside = inside and lo[k, j] <= r[j] <= hi[k, j]
        if not held and inside:  # the prediction's own legs: the pose step
            for q in range(6):
                y[q] = x[q]
                for j in range(6):
                    y[q] += D[k, j, q] * (nlegs[k, j] - r[j])
            corr = _dist(y, x, size[k], Wm[2], Wm[3])
            for j in range(6):
                nlegs[k, j] = r[j]
            sm = _sigma(nK, k, size[k], sing_tol, Wm[4], Wm[5], Wm[6])
            if sm < sing_tol or pred > TRACK_MAX_STEP_DEFAULT:
                return k, sm
            if corr > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
                return k, np.inf
            continue
        y[:] = x
        res = _newton_to(A[k], Bp[k], nlegs[k], x, nK, k, unit[k], Wm)
        sm = _sigma(nK, k, size[k], sing_tol, Wm[4], Wm[5], Wm[6])
        ok = res <= ttol[k] and sm >= sing_tol and _finite6(x)
        if not ok or _dist(x, poses[k], size[k], Wm[2], Wm[3]) > TRACK_MAX_STEP_DEFAULT:
            return k, sm
        if _dist(x, y, size[k], Wm[2], Wm[3]) > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
            return k, np.inf
    return -1, 0.0


@njit(cache=True, error_model="numpy")
def _line_search(A, Bp, size, unit, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, ttol, sing_tol,
                 merit, nlegs, nposes, nK, nB, nP, ne, Wm):
    """alpha = 1, 1/2, ... (IK_MAX_HALVINGS): the first trial whose every module tracks and whose
    squared error is below ``merit``, into the n* arrays.  Returns (accepted, the module of the
    worst refused trial (-1: none) and its sigma_min, the trial's position error, angle and
    squared error)."""
    alpha, smod, ssig = 1.0, -1, 0.0
    for _ in range(IK_MAX_HALVINGS):
        k, sm = _trial(A, Bp, size, unit, legs, poses, D, dr, alpha, lo, hi, cap, ttol, sing_tol, nlegs, nposes, nK,
                       Wm)
        if k < 0:
            arm_frames_k(nK, ctw, stw, nB, nP)
            np_, no_, nm = _error(nP, target, full, rho, ne)
            if nm < merit:
                return True, smod, ssig, np_, no_, nm
        elif smod < 0 or sm < ssig:
            smod, ssig = k, sm
        alpha *= 0.5
    return False, smod, ssig, 0.0, 0.0, 0.0
