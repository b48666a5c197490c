"""Whether 3-RPS modules sit in their working modes, compiled (:meth:`Rps3.working_mode_codes`
under numba): each module followed from its home pose along the straight leg segment to its
legs as :meth:`shrm.modules.base.ModuleType.continuation` does (CONTINUATION_STEPS_DEFAULT equal
steps of Newton tracking with the rules of :func:`shrm.modules.rps3.track.fk_track`), and the
pose it reaches compared with the given one.  Its poses agree with the numpy continuation's to
rounding, not bit for bit (tests/test_rps3_arm_ik.py).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....tolerances import (CONTINUATION_STEPS_DEFAULT, MODE_MATCH_TOL_DEFAULT, TRACK_MAX_ITER_DEFAULT,
                             TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT, TRACK_TOL_DEFAULT)
from ...base import NO_WORKING_MODE, ON_BRANCH, OTHER_BRANCH
from ...ups_ps_rps._kernels.legs import _pose_distance
from ....numerics._kernels.angles import _rotate
from ..tolerances import RPS3_NEWTON_STEP_TOL
from .kin import NK, _module_cs, _sigma, _solve_j


@njit(cache=True, error_model="numpy")
def _newton_cs(L, l, r0, r1, r2, x, cs, q0, q1, q2, K, max_iter, res_stop):
    """:func:`.kin._newton` on K[0] with the cosines and sines cs (4,) of x[1], x[2] carried
    along by angle addition (:func:`shrm.numerics._kernels.angles._rotate`) instead of
    recomputed.  Returns the residual (m) and the legs of x (m)."""
    for _ in range(max_iter):
        f0, f1, f2 = q0 - r0, q1 - r1, q2 - r2
        if max(abs(f0), abs(f1), abs(f2)) <= res_stop:
            break
        ok, s0, s1, s2 = _solve_j(K, 0, f0, f1, f2)
        if not ok:
            break
        x[0] -= s0
        x[1] -= s1
        x[2] -= s2
        cs[0], cs[1] = _rotate(cs[0], cs[1], s1)
        cs[2], cs[3] = _rotate(cs[2], cs[3], s2)
        q0, q1, q2 = _module_cs(L, l, x[0], x[1], x[2], cs[0], cs[1], cs[2], cs[3], K, 0, True)
        if max(abs(s0) / L, abs(s1), abs(s2)) <= RPS3_NEWTON_STEP_TOL:
            break
    return max(abs(q0 - r0), abs(q1 - r1), abs(q2 - r2)), q0, q1, q2


@njit(cache=True, error_model="numpy")
def _follow_home(L, l, r1, ttol, n_steps, x, cs, K, Js):
    """The pose x (3,) (out) reached from the home pose of one module (L, l m) at legs r1 (3,)
    (m) (:meth:`ModuleType.continuation`: the pose (sqrt(r^2 - (L - l)^2), 0, 0) at the mean r of
    the legs, then n_steps equal steps of fk_track); False where there is no home pose or a step
    does not converge (residual > ttol m, sigma_min < TRACK_SING_TOL_DEFAULT, a move beyond
    TRACK_MAX_STEP_DEFAULT).  Each step's Newton starts from a second-order prediction (the leg
    Jacobian's first-order one plus the previous step's correction) and stops once the residual
    is within ttol (the last step: at rounding, from cosines and sines computed afresh), so it
    costs about one Newton iteration, not four; the poses are the same to within ttol."""
    rbar = (r1[0] + r1[1] + r1[2]) / 3.0
    z2 = rbar * rbar - (L - l) ** 2
    if not z2 >= 0.0:
        return False
    x[0], x[1], x[2] = math.sqrt(z2), 0.0, 0.0
    cs[0], cs[1], cs[2], cs[3] = 1.0, 0.0, 1.0, 0.0
    a0, a1, a2 = _module_cs(L, l, x[0], 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, K, 0, True)
    q0, q1, q2 = a0, a1, a2
    c0 = c1 = c2 = 0.0  # the last step's second-order term: its pose less its first-order prediction
    for j in range(1, n_steps + 1):
        s, last = j / n_steps, j == n_steps
        p0, p1, p2 = x[0], x[1], x[2]
        t0, t1, t2 = a0 + s * (r1[0] - a0), a1 + s * (r1[1] - a1), a2 + s * (r1[2] - a2)
        ok, d0, d1, d2 = _solve_j(K, 0, t0 - q0, t1 - q1, t2 - q2)
        if not ok:
            d0 = d1 = d2 = c0 = c1 = c2 = 0.0
        d0, d1, d2 = d0 + c0, d1 + c1, d2 + c2
        x[0], x[1], x[2] = x[0] + d0, x[1] + d1, x[2] + d2
        if last:
            cs[0], cs[1], cs[2], cs[3] = math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])
        else:
            cs[0], cs[1] = _rotate(cs[0], cs[1], -d1)
            cs[2], cs[3] = _rotate(cs[2], cs[3], -d2)
        e0, e1, e2 = x[0], x[1], x[2]
        q0, q1, q2 = _module_cs(L, l, x[0], x[1], x[2], cs[0], cs[1], cs[2], cs[3], K, 0, True)
        res, q0, q1, q2 = _newton_cs(L, l, t0, t1, t2, x, cs, q0, q1, q2, K, TRACK_MAX_ITER_DEFAULT,
                                     0.0 if last else ttol)
        c0, c1, c2 = c0 + (x[0] - e0), c1 + (x[1] - e1), c2 + (x[2] - e2)  # (from the first-order prediction)
        if not (res <= ttol and _sigma(L, K, 0, Js, TRACK_SING_TOL_DEFAULT) >= TRACK_SING_TOL_DEFAULT
                and _pose_distance(x[0], x[1], x[2], p0, p1, p2, L) <= TRACK_MAX_STEP_DEFAULT
                and np.isfinite(x[0]) and np.isfinite(x[1]) and np.isfinite(x[2])):
            return False
    return True


@njit(cache=True, error_model="numpy")
def codes_kernel(L, l, legs, poses, n_steps, match_tol, out):
    """Codes (m,) int8 into out of m modules (legs, poses (m, 3); row i of module L[i % k],
    l[i % k] of L, l (k,) m: a batch (..., k) flattened): ON_BRANCH where the continuation
    from home (:func:`_follow_home`, the tracking tolerance of fk_track: TRACK_TOL_DEFAULT times
    the power of two nearest L) ends within match_tol (:meth:`Rps3.pose_distance`) of the pose,
    OTHER_BRANCH where it ends elsewhere, NO_WORKING_MODE where it fails."""
    K, Js, x, cs = np.empty((1, NK)), np.empty(9), np.empty(3), np.empty(4)
    k = L.shape[0]
    for i in range(legs.shape[0]):
        Li, li = L[i % k], l[i % k]
        ttol = TRACK_TOL_DEFAULT * 2.0 ** np.round(np.log2(Li))
        if not _follow_home(Li, li, legs[i], ttol, n_steps, x, cs, K, Js):
            out[i] = NO_WORKING_MODE
        elif _pose_distance(x[0], x[1], x[2], poses[i, 0], poses[i, 1], poses[i, 2], Li) <= match_tol:
            out[i] = ON_BRANCH
        else:
            out[i] = OTHER_BRANCH


def working_mode_codes(L, l, legs, poses):
    """Codes (...) int8 of poses (..., 3) at legs (..., 3) of modules L, l (broadcasting with
    (...), m) against their working modes (:meth:`shrm.modules.base.ModuleType.working_mode_codes`;
    a module without a home pose is NO_WORKING_MODE on its own)."""
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    shape = legs.shape[:-1]
    L, l = np.asarray(L, float), np.asarray(l, float)
    if not (L.ndim <= 1 and L.shape == l.shape and shape[len(shape) - L.ndim:] == L.shape and poses.shape == legs.shape):
        L, l = (np.broadcast_to(a, shape).reshape(-1) for a in (L, l))  # (the general case: one per row)
    out = np.empty(int(np.prod(shape, dtype=int)), np.int8)
    codes_kernel(np.ascontiguousarray(L.reshape(-1)), np.ascontiguousarray(l.reshape(-1)),
                 np.ascontiguousarray(legs.reshape(-1, 3)), np.ascontiguousarray(np.broadcast_to(poses, legs.shape).reshape(-1, 3)),
                 CONTINUATION_STEPS_DEFAULT, MODE_MATCH_TOL_DEFAULT, out)
    return out.reshape(shape)
