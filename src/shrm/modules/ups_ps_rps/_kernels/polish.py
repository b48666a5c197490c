"""Compiled Newton on the raw leg equations (Eq. 5): the scalar solver, its branch-free step
and its first step on a module's jobs at once.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.angles import _rotate, _rotate_small, _wrap_in_range
from ....numerics._kernels.linalg import _solve3, _solve3_regular
from ....tolerances import LENGTH_FLOOR, SMALL_ANGLE
from ..tolerances import (
    ANGLE_STEP_FACTOR,
    PATIENCE_MIN_STEP,
    PATIENCE_SHRINK,
    QUADRATIC_STOP_RESIDUAL,
    QUADRATIC_STOP_STEP,
    ROUNDING_FLOOR_RATIO,
    ROUNDING_FLOOR_STEP,
)
from ....numerics._kernels.bind import compiled
from ..polish import newton_step_cs, step_scale_cs
from .legs import _legs_sq, _legs_sq_jac, _legs_sq_jacobian, _residual_sq

#: the shared Newton step with its regularity test, and the step cap (polish.py), compiled;
#: inlined into the SIMD loops that call them (branch-free)
_newton_step = compiled(newton_step_cs, inline="always", legs_squared_cs=_legs_sq,
                        legs_squared_jacobian_cs=_legs_sq_jac, solve3_cs=_solve3_regular)
_step_scale = compiled(step_scale_cs, inline="always")


@njit(cache=True)
def _newton(L, l, r1, r2, r3, x, cs, max_iter, step_tol, J, f, dx, patience=0):
    """Newton on the leg equations for one pose x (3,), in place; returns the residual (m).

    ``cs`` (4,) holds (cos beta, sin beta, cos lambda, sin lambda) of x on entry and on exit;
    it follows the Newton steps by angle addition, so an iteration costs no trigonometric
    call once the steps are small (below SMALL_ANGLE).  Steps are capped (STEP_CAP_Z L,
    STEP_CAP_ANGLE).  The iteration stops (names from :mod:`shrm.tolerances`):
    after at most ``max_iter`` steps; when a step is below ``step_tol`` (|dZ| relative to
    max(L, LENGTH_FLOOR), angles times ANGLE_STEP_FACTOR; that step is not applied); when a
    step below ROUNDING_FLOOR_STEP (Z/L and rad) is not smaller than ROUNDING_FLOOR_RATIO
    times the one before (the rounding floor; not applied); or right after a step below
    QUADRATIC_STOP_STEP when the new residual is below QUADRATIC_STOP_RESIDUAL max(L,
    LENGTH_FLOOR) (quadratic convergence puts the next step at the rounding level).  The
    residual is always the one of the returned pose, which the callers compare with their
    ``tol``.  With ``patience`` > 0 the iteration also gives up after that many steps in a
    row above PATIENCE_MIN_STEP that are not shorter than PATIENCE_SHRINK times the one
    before (Newton is then not in the basin of a solution; used for the extra tries of the
    careful path, whose failures cost most of its time).  Angles are wrapped to (-pi, pi] at
    the end (unchanged when already inside)."""
    t1, t2, t3 = r1 * r1, r2 * r2, r3 * r3
    zs = step_tol * max(L, LENGTH_FLOOR)
    as_ = step_tol * ANGLE_STEP_FACTOR
    cb, sb, cl, sl = cs[0], cs[1], cs[2], cs[3]
    q1 = q2 = q3 = 0.0
    prev = np.inf
    grow = 0
    for it in range(max_iter + 1):
        Z = x[0]
        q1, q2, q3 = _legs_sq(L, l, Z, cb, sb, cl, sl)
        if it == max_iter:
            break
        f[0] = q1 - t1
        f[1] = q2 - t2
        f[2] = q3 - t3
        _legs_sq_jacobian(L, l, Z, cb, sb, cl, sl, J)
        _solve3(J, f, dx)
        for k in range(3):
            if not np.isfinite(dx[k]):
                dx[k] = 0.0
        dv = _step_scale(L, dx[0], dx[1], dx[2])
        if dv != 1.0:  # (a division by 1 changes nothing, but costs its latency)
            dx[0] /= dv
            dx[1] /= dv
            dx[2] /= dv
        if abs(dx[0]) <= zs and max(abs(dx[1]), abs(dx[2])) <= as_:
            break
        # rounding-noise floor: a tiny step that did not shrink cannot improve x
        size = max(abs(dx[0]) / L, max(abs(dx[1]), abs(dx[2])))
        if size <= ROUNDING_FLOOR_STEP and size >= ROUNDING_FLOOR_RATIO * prev:
            break
        if patience > 0:
            grow = grow + 1 if (size > PATIENCE_MIN_STEP and size > PATIENCE_SHRINK * prev) else 0
            if grow >= patience:
                break
        prev = size
        x[0] -= dx[0]
        x[1] -= dx[1]
        x[2] -= dx[2]
        if abs(dx[1]) < SMALL_ANGLE:
            cb, sb = _rotate(cb, sb, dx[1])
        else:
            cb, sb = math.cos(x[1]), math.sin(x[1])
        if abs(dx[2]) < SMALL_ANGLE:
            cl, sl = _rotate(cl, sl, dx[2])
        else:
            cl, sl = math.cos(x[2]), math.sin(x[2])
        if size <= QUADRATIC_STOP_STEP:
            # Newton converges quadratically: after a step this small the next one is at the
            # rounding level; stop if the residual at the new pose confirms it
            q1, q2, q3 = _legs_sq(L, l, x[0], cb, sb, cl, sl)
            if _residual_sq(q1, q2, q3, r1, r2, r3) <= QUADRATIC_STOP_RESIDUAL * max(L, LENGTH_FLOOR):
                break
    x[1] = _wrap_in_range(x[1])
    x[2] = _wrap_in_range(x[2])
    cs[0], cs[1], cs[2], cs[3] = cb, sb, cl, sl
    return _residual_sq(q1, q2, q3, r1, r2, r3)


@njit(cache=True, inline="always")
def _trial_step(L, l, Z, b, lam, cb, sb, cl, sl, d0, d1, d2):
    """The pose after a small Newton step (d0 m, d1, d2 rad; cos and sin by the Taylor branch of
    _rotate) and the squared legs there: (Z, beta, lambda, cb, sb, cl, sl, q1, q2, q3)."""
    cbn, sbn = _rotate_small(cb, sb, d1)
    cln, sln = _rotate_small(cl, sl, d2)
    Zn = Z - d0
    n1, n2, n3 = _legs_sq(L, l, Zn, cbn, sbn, cln, sln)
    return Zn, b - d1, lam - d2, cbn, sbn, cln, sln, n1, n2, n3


@njit(cache=True, error_model="numpy")
def _newton_first(L, l, r1, r2, r3, jx, jc, jr, jdone, nj, step_tol, ox=0, oc=0, orr=0, od=0):
    """The first step of _newton for the jobs q < nj (start (Z, beta, lambda) in jx[:, q], cos
    and sin in jc[:, q]), when that step ends the iteration: jdone[q] = True and jx[:, q],
    jr[q] bit for bit what _newton returns then (angles not yet wrapped; patience plays no
    part in a first step).  jdone[q] = False where _newton would go on, or would take a path
    left out here (a (near) singular Jacobian, a non-finite or limited step): the caller then
    runs _newton.  jdone: 1.0 (done) or 0.0.  Branch-free, so that the loop over the jobs
    vectorises (call with max_iter >= 1 only).  Entry i of jx, jc, jr, jdone is at ox + i, oc + i,
    orr + i, od + i: the four may be slots of one workspace array (no view is made)."""
    zs = step_tol * max(L, LENGTH_FLOOR)
    as_ = step_tol * ANGLE_STEP_FACTOR
    rtol = QUADRATIC_STOP_RESIDUAL * max(L, LENGTH_FLOOR)
    ux, uc, ur, ud = np.uint64(ox), np.uint64(oc), np.uint64(orr), np.uint64(od)
    for q in range(np.uint64(nj)):
        Z = jx[ux + q]
        b = jx[ux + np.uint64(12) + q]
        lam = jx[ux + np.uint64(24) + q]
        cb = jc[uc + q]
        sb = jc[uc + np.uint64(12) + q]
        cl = jc[uc + np.uint64(24) + q]
        sl = jc[uc + np.uint64(36) + q]
        q1, q2, q3, regular, d0, d1, d2 = _newton_step(L, l, r1, r2, r3, Z, cb, sb, cl, sl)
        finite = (abs(d0) < np.inf) & (abs(d1) < np.inf) & (abs(d2) < np.inf)
        unlimited = _step_scale(L, d0, d1, d2) == 1.0
        tiny = (abs(d0) <= zs) & (max(abs(d1), abs(d2)) <= as_)
        size = max(abs(d0) / L, max(abs(d1), abs(d2)))
        # the step (the Taylor branch of _rotate: a step that can end the iteration is tiny)
        Zn, bn, ln, cbn, sbn, cln, sln, n1, n2, n3 = _trial_step(L, l, Z, b, lam, cb, sb, cl, sl, d0, d1, d2)
        res = _residual_sq(q1 if tiny else n1, q2 if tiny else n2, q3 if tiny else n3, r1, r2, r3)
        jdone[ud + q] = 1.0 if (regular & finite & unlimited & (tiny | ((size <= QUADRATIC_STOP_STEP) & (res <= rtol)))) else 0.0
        jx[ux + q] = Z if tiny else Zn
        jx[ux + np.uint64(12) + q] = b if tiny else bn
        jx[ux + np.uint64(24) + q] = lam if tiny else ln
        jr[ur + q] = res
