"""The trial step and the line search of the compiled whole-arm IK: each module moved to the
first-order prediction of its pose and either taken at that pose's own legs (the pose step,
:func:`_pose_step`) or tracked by Newton to the clipped legs (:func:`_trial`); alpha halved until
a trial tracks and lowers the error (:func:`_line_search`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ..legs import _legs_sq, _pose_distance
from .....numerics._kernels.angles import _wrap_in_range
from .....tolerances import IK_CORRECTOR_FLOOR, IK_CORRECTOR_RATIO, IK_MAX_HALVINGS, TRACK_MAX_STEP_DEFAULT
from ..frames import arm_frames_cs
from .task import _error
from .track import _CS, _F, _JR, _JS, _X, _keep, _leg_jacobian, _track


@njit(cache=True, error_model="numpy")
def _pose_step(L, l, lo, hi, k, x0, x1, x2, W):
    """Whether the legs of the pose (x0, x1, x2) of module k (its exact IK) lie within the
    strokes lo, hi (n, 3): then the pose, angles wrapped to (-pi, pi], into W[_X], its cos/sin
    into W[_CS] and its legs (m) into W[_F]."""
    x, cs, r = W[_X], W[_CS], W[_F]
    cs[0], cs[1], cs[2], cs[3] = math.cos(x1), math.sin(x1), math.cos(x2), math.sin(x2)
    q1, q2, q3 = _legs_sq(L, l, x0, cs[0], cs[1], cs[2], cs[3])
    r[0], r[1], r[2] = math.sqrt(q1), math.sqrt(q2), math.sqrt(q3)
    for j in range(3):
        if not (lo[k, j] <= r[j] <= hi[k, j]):
            return False
    x[0], x[1], x[2] = x0, _wrap_in_range(x1), _wrap_in_range(x2)
    return True


@njit(cache=True, error_model="numpy")
def _trial(L, l, legs, poses, D, dr, alpha, lo, hi, cap, track_tol, sing_tol, nlegs, nposes, ncs, nJR, sig, W):
    """The trial of step alpha cap dr: each module at the first-order prediction x = poses + D
    (clip(legs + alpha cap dr, lo, hi) - legs) of its pose (a continuation's predictor).  Where
    no leg of the module is clipped to a limit and the legs of x (its exact IK) lie within the
    strokes, x and those legs (the pose step: no Newton); elsewhere Newton from x to the clipped
    legs.  Legs into nlegs, poses into nposes, ncs, nJR (cos/sin, leg Jacobians), sig
    (sigma_min).  Refused where a module's sigma_min falls below sing_tol, it moves more than
    TRACK_MAX_STEP_DEFAULT, Newton does not converge, or the correction (Newton's, or after a
    pose step the first-order one D (clipped legs - legs of x) that Newton would make) exceeds
    IK_CORRECTOR_RATIO times the predicted move plus IK_CORRECTOR_FLOOR.  Returns (-1, 0) when
    every module is accepted, else (the first module that is not, its sigma_min; inf for a
    refused correction)."""
    n = L.shape[0]
    for k in range(n):
        x0, x1, x2 = poses[k, 0], poses[k, 1], poses[k, 2]
        held = False
        for j in range(3):
            nlegs[k, j] = min(max(legs[k, j] + alpha * cap * dr[k, j], lo[k, j]), hi[k, j])
            held = held or nlegs[k, j] == lo[k, j] or nlegs[k, j] == hi[k, j]
            d = nlegs[k, j] - legs[k, j]
            x0 += D[k, j, 0] * d
            x1 += D[k, j, 1] * d
            x2 += D[k, j, 2] * d
        if not held and _pose_step(L[k], l[k], lo, hi, k, x0, x1, x2, W):  # the prediction's own legs: in strokes
            r = W[_F]
            # the correction Newton would make towards the step's legs, to first order: D (legs - r)
            g0, g1, g2 = nlegs[k, 0] - r[0], nlegs[k, 1] - r[1], nlegs[k, 2] - r[2]
            corr = _pose_distance(x0 + D[k, 0, 0] * g0 + D[k, 1, 0] * g1 + D[k, 2, 0] * g2,
                                  x1 + D[k, 0, 1] * g0 + D[k, 1, 1] * g1 + D[k, 2, 1] * g2,
                                  x2 + D[k, 0, 2] * g0 + D[k, 1, 2] * g1 + D[k, 2, 2] * g2, x0, x1, x2, L[k])
            nlegs[k, 0], nlegs[k, 1], nlegs[k, 2] = r[0], r[1], r[2]
            sm = _leg_jacobian(L[k], l[k], r[0], r[1], r[2], x0, W[_CS], W[_JR], W[_JS], sing_tol)
            _keep(W, k, nposes, ncs, nJR)
            sig[k] = sm
            pred = _pose_distance(x0, x1, x2, poses[k, 0], poses[k, 1], poses[k, 2], L[k])  # (the move: x is the pose)
            if sm < sing_tol or pred > TRACK_MAX_STEP_DEFAULT:
                return k, sm
            if corr > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
                return k, np.inf
            continue
        ok, sm = _track(L[k], l[k], nlegs[k, 0], nlegs[k, 1], nlegs[k, 2], x0, x1, x2, poses[k, 0], poses[k, 1],
                        poses[k, 2], W, track_tol, sing_tol)
        _keep(W, k, nposes, ncs, nJR)
        sig[k] = sm
        if not ok:
            return k, sm
        # the corrector must stay small beside the predicted move (a continuation's branch test)
        pred = _pose_distance(x0, x1, x2, poses[k, 0], poses[k, 1], poses[k, 2], L[k])
        corr = _pose_distance(nposes[k, 0], nposes[k, 1], nposes[k, 2], x0, x1, x2, L[k])
        if corr > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
            return k, np.inf
    return -1, 0.0


@njit(cache=True, error_model="numpy")
def _line_search(L, l, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, track_tol, sing_tol, merit,
                 nlegs, nposes, ncs, nJR, nsig, nB, nP, ne, W):
    """alpha = 1, 1/2, ... (IK_MAX_HALVINGS): the first trial (:func:`_trial`) whose every module
    tracks and whose squared error is below ``merit``, into the n* arrays.  Returns (accepted,
    the module of the worst refused trial (-1: none) and its sigma_min, the trial's position
    error, angle and squared error)."""
    n = L.shape[0]
    alpha, smod, ssig = 1.0, -1, 0.0
    for _ in range(IK_MAX_HALVINGS):
        k, sm = _trial(L, l, legs, poses, D, dr, alpha, lo, hi, cap, track_tol, sing_tol, nlegs, nposes, ncs, nJR,
                       nsig, W)
        if k < 0:
            arm_frames_cs(nposes, ncs, ctw, stw, nB, nP)
            np_, no_, nm = _error(nP, target, full, rho, ne)
            if nm < merit:
                return True, smod, ssig, np_, no_, nm
        elif smod < 0 or sm < ssig:
            smod, ssig = k, sm
        alpha *= 0.5
    return False, smod, ssig, 0.0, 0.0, 0.0
