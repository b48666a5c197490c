"""Compiled tracking forward kinematics: Newton from a start pose, TRACK_LANES modules side by side.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.angles import _wrap_in_range
from ....numerics._kernels.linalg import _sigma_min3
from ....tolerances import LENGTH_FLOOR, SMALL_ANGLE
from ..tolerances import (
    ANGLE_STEP_FACTOR,
    QUADRATIC_STOP_RESIDUAL,
    QUADRATIC_STOP_STEP,
    ROUNDING_FLOOR_RATIO,
    ROUNDING_FLOOR_STEP,
    STEP_TOL,
)
from .legs import _legs_sq, _legs_sq_jacobian, _pose_distance, _residual_sq
from .polish import _newton, _newton_step, _step_scale, _trial_step


#: modules side by side in fk_track's Newton iteration, and the rows of its lane state
TRACK_LANES = 32


_TZ, _TB, _TL, _TCB, _TSB, _TCL, _TSL, _TPREV, _TACT, _TFB, _TQ1, _TQ2, _TQ3, _TR1, _TR2, _TR3, _TLL, _TSC = range(18)


TRACK_ROWS = 18


@njit(cache=True, error_model="numpy")
def _track_iteration(T, nb, last):
    """One iteration of _newton (patience 0, step_tol STEP_TOL) on the active lanes 0 .. nb - 1 of
    the tracking state T (TRACK_ROWS * TRACK_LANES,), branch-free so that it vectorises, with
    _newton's operations in _newton's order (so each lane gives _newton's bits).  A lane stops
    (active 0) where _newton stops, its squared legs (rows _TQ*) those of the pose it
    returns; where _newton would take a path left out here (a (near) singular Jacobian, a
    step of SMALL_ANGLE rad or more, which _newton follows with cos/sin), the lane stops with the
    fallback flag set, and the caller runs _newton.  ``last``: the iteration max_iter, where
    _newton only evaluates the legs."""
    W = np.uint64(TRACK_LANES)
    for b in range(np.uint64(nb)):
        act = T[np.uint64(_TACT) * W + b] != 0.0
        L = T[np.uint64(_TLL) * W + b]
        l = T[np.uint64(_TSC) * W + b]
        r1 = T[np.uint64(_TR1) * W + b]
        r2 = T[np.uint64(_TR2) * W + b]
        r3 = T[np.uint64(_TR3) * W + b]
        Z = T[np.uint64(_TZ) * W + b]
        bb = T[np.uint64(_TB) * W + b]
        lam = T[np.uint64(_TL) * W + b]
        cb = T[np.uint64(_TCB) * W + b]
        sb = T[np.uint64(_TSB) * W + b]
        cl = T[np.uint64(_TCL) * W + b]
        sl = T[np.uint64(_TSL) * W + b]
        prev = T[np.uint64(_TPREV) * W + b]
        q1, q2, q3, regular, d0, d1, d2 = _newton_step(L, l, r1, r2, r3, Z, cb, sb, cl, sl)
        d0 = d0 if abs(d0) < np.inf else 0.0
        d1 = d1 if abs(d1) < np.inf else 0.0
        d2 = d2 if abs(d2) < np.inf else 0.0
        dv = _step_scale(L, d0, d1, d2)
        d0 = d0 / dv
        d1 = d1 / dv
        d2 = d2 / dv
        tiny = (abs(d0) <= STEP_TOL * max(L, LENGTH_FLOOR)) & (max(abs(d1), abs(d2)) <= STEP_TOL * ANGLE_STEP_FACTOR)
        size = max(abs(d0) / L, max(abs(d1), abs(d2)))
        floor = (size <= ROUNDING_FLOOR_STEP) & (size >= ROUNDING_FLOOR_RATIO * prev)
        trig = (abs(d1) >= SMALL_ANGLE) | (abs(d2) >= SMALL_ANGLE)
        Zn, bn, ln, cbn, sbn, cln, sln, n1, n2, n3 = _trial_step(L, l, Z, bb, lam, cb, sb, cl, sl, d0, d1, d2)
        rn = _residual_sq(n1, n2, n3, r1, r2, r3)
        fall = act & (not last) & (not regular)
        stop_here = act & (last | (regular & (tiny | floor)))  # stops before the step: q here
        moved = act & (not last) & regular & (not tiny) & (not floor)
        fall = fall | (moved & trig)
        moved = moved & (not trig)
        stop_new = moved & (size <= QUADRATIC_STOP_STEP) & (rn <= QUADRATIC_STOP_RESIDUAL * max(L, LENGTH_FLOOR))
        T[np.uint64(_TZ) * W + b] = Zn if moved else Z
        T[np.uint64(_TB) * W + b] = bn if moved else bb
        T[np.uint64(_TL) * W + b] = ln if moved else lam
        T[np.uint64(_TCB) * W + b] = cbn if moved else cb
        T[np.uint64(_TSB) * W + b] = sbn if moved else sb
        T[np.uint64(_TCL) * W + b] = cln if moved else cl
        T[np.uint64(_TSL) * W + b] = sln if moved else sl
        T[np.uint64(_TPREV) * W + b] = size if moved else prev
        T[np.uint64(_TQ1) * W + b] = n1 if stop_new else (q1 if stop_here else T[np.uint64(_TQ1) * W + b])
        T[np.uint64(_TQ2) * W + b] = n2 if stop_new else (q2 if stop_here else T[np.uint64(_TQ2) * W + b])
        T[np.uint64(_TQ3) * W + b] = n3 if stop_new else (q3 if stop_here else T[np.uint64(_TQ3) * W + b])
        T[np.uint64(_TFB) * W + b] = 1.0 if fall else T[np.uint64(_TFB) * W + b]
        T[np.uint64(_TACT) * W + b] = 1.0 if (moved & (not stop_new)) else 0.0


@njit(cache=True)
def _track_load(L, l, legs, start, m0, nb, T):
    """Modules m0 .. m0 + nb - 1 into lanes 0 .. nb - 1 of the tracking state T, at their start."""
    W = TRACK_LANES
    for b in range(nb):
        m = m0 + b
        T[_TLL * W + b] = L[m]
        T[_TSC * W + b] = l[m]
        T[_TR1 * W + b] = legs[m, 0]
        T[_TR2 * W + b] = legs[m, 1]
        T[_TR3 * W + b] = legs[m, 2]
        T[_TZ * W + b] = start[m, 0]
        T[_TB * W + b] = start[m, 1]
        T[_TL * W + b] = start[m, 2]
        T[_TCB * W + b] = math.cos(start[m, 1])
        T[_TSB * W + b] = math.sin(start[m, 1])
        T[_TCL * W + b] = math.cos(start[m, 2])
        T[_TSL * W + b] = math.sin(start[m, 2])
        T[_TPREV * W + b] = np.inf
        T[_TACT * W + b] = 1.0
        T[_TFB * W + b] = 0.0
        T[_TQ1 * W + b] = 0.0  # _newton's q before any evaluation (max_iter < 0)
        T[_TQ2 * W + b] = 0.0
        T[_TQ3 * W + b] = 0.0


@njit(cache=True)
def fk_track(L, l, legs, start, tol, max_iter, max_step, sing_tol, poses, conv, resid, smin):
    """module_fk_track for N modules (flattened): _newton from the start pose, TRACK_LANES
    modules at a time in SIMD lanes (_track_iteration; the modules it leaves out run _newton
    itself), then sigma_min of the scaled leg Jacobian."""
    x = np.empty(3)
    cs = np.empty(4)
    J = np.empty(9)
    f = np.empty(3)
    dx = np.empty(3)
    Js = np.empty(9)
    W = TRACK_LANES
    T = np.zeros(TRACK_ROWS * W)
    n = L.shape[0]
    for m0 in range(0, n, W):
        nb = min(W, n - m0)
        _track_load(L, l, legs, start, m0, nb, T)
        for it in range(max_iter + 1):
            _track_iteration(T, nb, it == max_iter)
            active = False
            for b in range(nb):
                if T[_TACT * W + b] != 0.0:
                    active = True
                    break
            if not active:
                break
        for b in range(nb):
            m = m0 + b
            Lm, lm = L[m], l[m]
            r1, r2, r3 = legs[m, 0], legs[m, 1], legs[m, 2]
            x_ok = np.isfinite(start[m, 0]) and np.isfinite(start[m, 1]) and np.isfinite(start[m, 2])
            if T[_TFB * W + b] != 0.0:  # the lane fell back: _newton itself
                x[0] = start[m, 0]
                x[1] = start[m, 1]
                x[2] = start[m, 2]
                cs[0], cs[1], cs[2], cs[3] = math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])
                res = _newton(Lm, lm, r1, r2, r3, x, cs, max_iter, STEP_TOL, J, f, dx)
            else:
                x[0] = T[_TZ * W + b]
                x[1] = _wrap_in_range(T[_TB * W + b])
                x[2] = _wrap_in_range(T[_TL * W + b])
                cs[0], cs[1], cs[2], cs[3] = T[_TCB * W + b], T[_TSB * W + b], T[_TCL * W + b], T[_TSL * W + b]
                res = _residual_sq(T[_TQ1 * W + b], T[_TQ2 * W + b], T[_TQ3 * W + b], r1, r2, r3)
            # sigma_min of the leg Jacobian d r / d pose at the result, columns scaled by (1, 1/L,
            # 1/L) (dimensionless); written out here: as an inline="always" function it cost the
            # kernel 3 % (benchmarks/compare.py)
            cb, sb, cl, sl = cs[0], cs[1], cs[2], cs[3]
            q1, q2, q3 = _legs_sq(Lm, lm, x[0], cb, sb, cl, sl)
            _legs_sq_jacobian(Lm, lm, x[0], cb, sb, cl, sl, Js)
            iL = 1.0 / Lm
            for j, q in enumerate((q1, q2, q3)):
                ir = 0.5 / math.sqrt(max(q, 0.0))  # d r_j = d(r_j**2) / (2 r_j)
                Js[3 * j] = Js[3 * j] * ir
                Js[3 * j + 1] = Js[3 * j + 1] * ir * iL
                Js[3 * j + 2] = Js[3 * j + 2] * ir * iL
            sm = _sigma_min3(Js)
            jump = _pose_distance(x[0], x[1], x[2], start[m, 0], start[m, 1], start[m, 2], Lm) > max_step
            fin = np.isfinite(x[0]) and np.isfinite(x[1]) and np.isfinite(x[2])
            poses[m, 0] = x[0]
            poses[m, 1] = x[1]
            poses[m, 2] = x[2]
            resid[m] = res
            smin[m] = sm
            conv[m] = x_ok and fin and (res <= tol) and (sm >= sing_tol) and not jump
