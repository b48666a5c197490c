"""The modules of the compiled 3-RPS arm IK one at a time: tracking by Newton, the check of the
start (:func:`_start`), the trial step (pose step or Newton, :func:`_trial`) and the line
search (:func:`_line_search`), as :mod:`shrm.modules.ups_ps_rps._kernels.arm_ik.trial` for the
2-UPS/PS+RPS type (the rules of :mod:`shrm.arm.ik.reference`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....numerics._kernels.linalg import _sigma_min3
from ....tolerances import (IK_CORRECTOR_FLOOR, IK_CORRECTOR_RATIO, IK_MAX_HALVINGS, TRACK_MAX_ITER_DEFAULT,
                             TRACK_MAX_STEP_DEFAULT)
from ...ups_ps_rps._kernels.arm_ik.task import _error
from ...ups_ps_rps._kernels.legs import _pose_distance
from .chain import arm_frames_k
from .kin import _J, _module, _newton, _sigma


@njit(cache=True, error_model="numpy")
def _track(L, l, r0, r1, r2, X, K, k, p0, p1, p2, tol, sing_tol, Js):
    """Newton from pose X[k] (with its record K[k] not yet computed) to legs (r0, r1, r2) (m),
    in place; returns (tracked, sigma_min or a lower bound >= sing_tol).  Tracked: residual <=
    tol (m), sigma_min >= sing_tol, within TRACK_MAX_STEP_DEFAULT of the pose (p0, p1, p2)."""
    x = X[k]
    q0, q1, q2 = _module(L, l, x[0], x[1], x[2], K, k, True)
    res = _newton(L, l, r0, r1, r2, x, q0, q1, q2, K, k, TRACK_MAX_ITER_DEFAULT, 0.0)[0]
    sm = _sigma(L, K, k, Js, sing_tol)
    ok = (res <= tol) and (sm >= sing_tol) and (_pose_distance(x[0], x[1], x[2], p0, p1, p2, L)
                                                  <= TRACK_MAX_STEP_DEFAULT)
    return ok and np.isfinite(x[0]) and np.isfinite(x[1]) and np.isfinite(x[2]), sm


@njit(cache=True, error_model="numpy")
def _start(L, l, legs, poses, K, sig, ttol, Js):
    """Every module checked at its given pose and start legs, in place (poses, K, sig): a pose
    within ttol[k] (m) of its legs is kept, any other tracked by Newton.  Returns -1, or the
    first module that does not track (its pose is not one of its legs)."""
    for k in range(L.shape[0]):
        Z, b, lam = poses[k, 0], poses[k, 1], poses[k, 2]
        q0, q1, q2 = _module(L[k], l[k], Z, b, lam, K, k, True)
        res = max(abs(q0 - legs[k, 0]), abs(q1 - legs[k, 1]), abs(q2 - legs[k, 2]))
        if res <= ttol[k]:
            sig[k] = _sigma(L[k], K, k, Js, 0.0)
            continue
        ok, sig[k] = _track(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], poses, K, k, Z, b, lam, ttol[k], 0.0, Js)
        if not ok:
            return k
    return -1


@njit(cache=True, error_model="numpy")
def _scaled_sigma(L, K, sig, Js):
    """The exact sigma_min (n,) of every module's leg Jacobian (records K), columns scaled by
    (1, 1/L, 1/L), into sig."""
    for k in range(L.shape[0]):
        iL = 1.0 / L[k]
        for j in range(3):
            Js[3 * j] = K[k, _J + 3 * j]
            Js[3 * j + 1] = K[k, _J + 3 * j + 1] * iL
            Js[3 * j + 2] = K[k, _J + 3 * j + 2] * iL
        sig[k] = _sigma_min3(Js)


@njit(cache=True, error_model="numpy")
def _trial(L, l, legs, poses, D, dr, alpha, lo, hi, cap, ttol, sing_tol, nlegs, nposes, nK, sig, Js):
    """The trial of step alpha cap dr (:func:`shrm.modules.ups_ps_rps._kernels.arm_ik.trial._trial`):
    each module at the first-order prediction x = poses + D (clip(legs + alpha cap dr, lo, hi) -
    legs); where no leg is clipped to a limit and the legs of x lie within the strokes, x and
    those legs (the pose step), elsewhere Newton from x to the clipped legs.  Returns (-1, 0)
    when every module is accepted, else (the first that is not, its sigma_min; inf for a
    refused correction)."""
    for k in range(L.shape[0]):
        x0, x1, x2 = poses[k, 0], poses[k, 1], poses[k, 2]
        held = False
        for j in range(3):
            nlegs[k, j] = min(max(legs[k, j] + alpha * cap * dr[k, j], lo[k, j]), hi[k, j])
            held = held or nlegs[k, j] == lo[k, j] or nlegs[k, j] == hi[k, j]
            d = nlegs[k, j] - legs[k, j]
            x0 += D[k, j, 0] * d
            x1 += D[k, j, 1] * d
            x2 += D[k, j, 2] * d
        nposes[k, 0], nposes[k, 1], nposes[k, 2] = x0, x1, x2
        pred = _pose_distance(x0, x1, x2, poses[k, 0], poses[k, 1], poses[k, 2], L[k])
        r0, r1, r2 = _module(L[k], l[k], x0, x1, x2, nK, k, True)
        inside = (lo[k, 0] <= r0 <= hi[k, 0]) and (lo[k, 1] <= r1 <= hi[k, 1]) and (lo[k, 2] <= r2 <= hi[k, 2])
        if not held and inside:  # the prediction's own legs: the pose step
            g0, g1, g2 = nlegs[k, 0] - r0, nlegs[k, 1] - r1, nlegs[k, 2] - r2
            corr = _pose_distance(x0 + D[k, 0, 0] * g0 + D[k, 1, 0] * g1 + D[k, 2, 0] * g2,
                                  x1 + D[k, 0, 1] * g0 + D[k, 1, 1] * g1 + D[k, 2, 1] * g2,
                                  x2 + D[k, 0, 2] * g0 + D[k, 1, 2] * g1 + D[k, 2, 2] * g2, x0, x1, x2, L[k])
            nlegs[k, 0], nlegs[k, 1], nlegs[k, 2] = r0, r1, r2
            sm = _sigma(L[k], nK, k, Js, sing_tol)
            sig[k] = sm
            if sm < sing_tol or pred > TRACK_MAX_STEP_DEFAULT:
                return k, sm
            if corr > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
                return k, np.inf
            continue
        x = nposes[k]
        res = _newton(L[k], l[k], nlegs[k, 0], nlegs[k, 1], nlegs[k, 2], x, r0, r1, r2, nK, k,
                      TRACK_MAX_ITER_DEFAULT, 0.0)[0]
        sm = _sigma(L[k], nK, k, Js, sing_tol)
        sig[k] = sm
        ok = (res <= ttol[k]) and sm >= sing_tol and np.isfinite(x[0]) and np.isfinite(x[1]) and np.isfinite(x[2])
        if not ok or _pose_distance(x[0], x[1], x[2], poses[k, 0], poses[k, 1], poses[k, 2],
                                    L[k]) > TRACK_MAX_STEP_DEFAULT:
            return k, sm
        if _pose_distance(x[0], x[1], x[2], x0, x1, x2, L[k]) > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
            return k, np.inf
    return -1, 0.0


@njit(cache=True, error_model="numpy")
def _line_search(L, l, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, ttol, sing_tol, merit,
                 nlegs, nposes, nK, nsig, nB, nP, ne, Js):
    """alpha = 1, 1/2, ... (IK_MAX_HALVINGS): the first trial whose every module tracks and whose
    squared error is below ``merit``, into the n* arrays.  Returns (accepted, the module of the
    worst refused trial (-1: none) and its sigma_min, the trial's position error, angle and
    squared error)."""
    alpha, smod, ssig = 1.0, -1, 0.0
    for _ in range(IK_MAX_HALVINGS):
        k, sm = _trial(L, l, legs, poses, D, dr, alpha, lo, hi, cap, ttol, sing_tol, nlegs, nposes, nK, nsig, Js)
        if k < 0:
            arm_frames_k(nK, ctw, stw, nB, nP)
            np_, no_, nm = _error(nP, target, full, rho, ne)
            if nm < merit:
                return True, smod, ssig, np_, no_, nm
        elif smod < 0 or sm < ssig:
            smod, ssig = k, sm
        alpha *= 0.5
    return False, smod, ssig, 0.0, 0.0, 0.0
