"""Compiled working-mode check: each module's continuation from its home pose, compared with a pose.

Imported only when numba is installed (extra ``fast``).  :func:`off_working_branch` follows
every module from its home pose (all legs at their mean r_bar, beta = lambda = 0) along the
straight leg segment to its legs, with the rules of :mod:`shrm.numerics.continuation` (the
same predictor, corrector, acceptance tests, step doubling and halving, the same thresholds),
and compares the pose it reaches with the given one.  It is the check of
:func:`shrm.arm.branch.off_working_branch` (whole-arm IK results: is the pose the one
``shrm solve`` gives at those legs?), not a replacement of the continuation: its 3x3 solves
are the kernels' own, so its poses agree with :func:`shrm.modules.ups_ps_rps.working_mode.continuation` to
rounding, not bit for bit.  Frames and units: :mod:`shrm.conventions` (L, l, legs in the
module's units).

A step costs one evaluation of the leg equations at its end (:func:`.singularity._leg_jacobians`:
the scaled Jacobian of its regularity test and the leg Jacobian of the next step's predictor,
from the same cos/sin), the regularity test is decided by the certified bound of
:func:`.singularity._sigma_min_above` (sigma_min itself only where the bound does not decide),
and the corrector (:func:`.polish._newton`) is compiled inline from its own source: the same
operations as a step that evaluates everything afresh, so the same poses and codes, bit for bit
(tests/test_continuation_bound.py; about 1.6 times faster).
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.linalg import _sigma_min3_near, _solve3
from ....tolerances import (
    CONTINUATION_CORRECTOR_ITER,
    CONTINUATION_END,
    CONTINUATION_MAX_JUMP,
    CONTINUATION_MIN_STEP,
    CONTINUATION_RESIDUAL_FLOOR,
)
from ..tolerances import RESIDUAL_ROUNDING_ULPS, STEP_TOL
from .legs import _pose_distance
from .polish import _newton as _newton_call
from .singularity import _leg_jacobians, _sigma_min_above

#: the double's machine epsilon (the legs' rounding level: RESIDUAL_ROUNDING_ULPS)
EPS = float(np.finfo(np.float64).eps)

#: codes of off_working_branch
ON_BRANCH, OTHER_BRANCH, NO_WORKING_MODE = 0, 1, 2


#: the corrector, :func:`.polish._newton` compiled from its own source inline into the step (the
#: same operations, with the same error model; a call less per step; never compiled on its own,
#: so its cache entry, named after polish.py's function, stays that function's)
_newton = njit(cache=True, inline="always")(_newton_call.py_func)


@njit(cache=True, inline="always")
def _regular(Js, det, sing_tol, sign0):
    """The continuation's regularity test at a step's end: sigma_min >= sing_tol and det of the
    same sign as at the start (sign0), for the scaled leg Jacobian Js (9,) of det ``det``
    (:func:`.singularity._regularity`'s sigma_min and det; NaN fails)."""
    if not (abs(det) < np.inf) or not (np.sign(det) == sign0):
        return False
    if _sigma_min_above(Js, sing_tol):
        return True
    return _sigma_min3_near(Js, 0.0) >= sing_tol


@njit(cache=True, inline="always")
def _step(L, l, x, Jx, r0, r1, s, s_new, res_bound, sing_tol, sign0, xn, Jn, Js, J, f, dx, cs, rn):
    """One continuation step s -> s_new from pose x (3,) with its leg Jacobian Jx (9,): the
    predictor, the corrector and the acceptance tests of :mod:`shrm.numerics.continuation`.
    The new pose in xn (3,) and its leg Jacobian in Jn (9,) (scratch: Js, J (9,), f, dx, rn (3,),
    cs (4,)); True when the step is accepted."""
    for j in range(3):
        f[j] = (r0[j] + s_new * (r1[j] - r0[j])) - (r0[j] + s * (r1[j] - r0[j]))
    _solve3(Jx, f, dx)
    for j in range(3):
        xn[j] = x[j] + dx[j] if np.isfinite(dx[j]) else x[j]
    cs[0], cs[1], cs[2], cs[3] = math.cos(xn[1]), math.sin(xn[1]), math.cos(xn[2]), math.sin(xn[2])
    for j in range(3):
        rn[j] = r0[j] + s_new * (r1[j] - r0[j])
    res = _newton(L, l, rn[0], rn[1], rn[2], xn, cs, CONTINUATION_CORRECTOR_ITER, STEP_TOL, J, f, dx)
    if not (res <= res_bound) or not (_pose_distance(xn[0], xn[1], xn[2], x[0], x[1], x[2], L)
                                      < CONTINUATION_MAX_JUMP):
        return False
    return _regular(Js, _leg_jacobians(L, l, xn, Jn, Js), sing_tol, sign0)


@njit(cache=True)
def home_continuation(L, l, legs, n_steps, tol, sing_tol, max_halvings, x):
    """The pose x (3,) (in place) of one module reached from its home pose at legs (3,) (m);
    False where there is no home pose (r_bar <= |L - l|) or the path meets a singularity."""
    xn, Js, J, f, dx, cs, rn = np.empty(3), np.empty(9), np.empty(9), np.empty(3), np.empty(3), np.empty(4), np.empty(3)
    Jx, Jn = np.empty(9), np.empty(9)
    rbar = (legs[0] + legs[1] + legs[2]) / 3.0
    if not rbar > abs(L - l):
        return False
    r0 = np.full(3, rbar)
    x[0], x[1], x[2] = math.sqrt(rbar * rbar - (L - l) ** 2), 0.0, 0.0
    det0 = _leg_jacobians(L, l, x, Jx, Js)
    sign0 = np.sign(det0) if abs(det0) < np.inf and not math.isnan(_sigma_min3_near(Js, 0.0)) else np.nan
    # (the legs' rounding level, as working_mode.leg_residual_bound: r0's legs r_bar <= the longest)
    rmax = max(legs[0], max(legs[1], legs[2]))
    res_bound = max(max(tol, RESIDUAL_ROUNDING_ULPS * EPS * rmax), CONTINUATION_RESIDUAL_FLOOR)
    s, ds, halvings = 0.0, 1.0 / n_steps, 0
    while True:
        hit = ds >= 1.0 - s - CONTINUATION_END
        dsk = 1.0 - s if hit else ds
        s_new = 1.0 if hit else s + dsk
        if _step(L, l, x, Jx, r0, legs, s, s_new, res_bound, sing_tol, sign0, xn, Jn, Js, J, f, dx, cs, rn):
            x[0], x[1], x[2] = xn[0], xn[1], xn[2]
            Jx, Jn = Jn, Jx
            s, halvings = s_new, 0
            ds = min(2.0 * dsk, 1.0 / n_steps)
            if hit:
                return True
        else:
            halvings += 1
            if halvings > max_halvings or dsk < CONTINUATION_MIN_STEP:
                return False
            ds = dsk * 0.5


@njit(cache=True)
def off_working_branch(L, l, legs, poses, check, n_steps, tol, sing_tol, max_halvings, match_tol, out):
    """For m modules (flattened: L, l, tol (m,), legs, poses (m, 3)) where check[i]: ON_BRANCH
    when the continuation from the home pose to legs[i] ends within match_tol (Z/L and rad) of
    poses[i], OTHER_BRANCH when it ends elsewhere, NO_WORKING_MODE when it fails (no home pose,
    or a singularity on the way); into out (m,) int8 (ON_BRANCH where not check[i])."""
    x = np.empty(3)
    for i in range(L.shape[0]):
        out[i] = ON_BRANCH
        if not check[i]:
            continue
        if not home_continuation(L[i], l[i], legs[i], n_steps, tol[i], sing_tol, max_halvings, x):
            out[i] = NO_WORKING_MODE
        elif not (_pose_distance(x[0], x[1], x[2], poses[i, 0], poses[i, 1], poses[i, 2], L[i]) <= match_tol):
            out[i] = OTHER_BRANCH
