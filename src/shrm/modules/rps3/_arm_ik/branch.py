"""The 3-RPS continuation compiled (:meth:`Rps3.follow` under numba, :func:`follow_kernel`), and
whether 3-RPS modules sit in their working modes (:meth:`Rps3.working_mode_codes` under numba,
:func:`codes_kernel`): each module followed from its home pose along the straight leg segment
to its legs by the steps of :mod:`shrm.modules.rps3.continuation` (RPS3_CONTINUATION_STEPS
grid intervals, halved where a step fails, with the rules of
:func:`shrm.modules.rps3.track.fk_track` and a det-sign guard), and the pose it reaches
compared with the given one.  Its poses agree with the numpy continuation's to rounding, not
bit for bit (tests/test_rps3_continuation.py).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....tolerances import (
    MODE_MATCH_TOL_DEFAULT,
    TRACK_MAX_ITER_DEFAULT,
    TRACK_MAX_STEP_DEFAULT,
    TRACK_SING_TOL_DEFAULT,
    TRACK_TOL_DEFAULT,
)
from ..tolerances import RPS3_CONTINUATION_MAX_HALVINGS, RPS3_CONTINUATION_STEPS
from ...base import NO_WORKING_MODE, ON_BRANCH, OTHER_BRANCH
from ...ups_ps_rps._kernels.legs import _pose_distance
from ....numerics._kernels.angles import _rotate
from ..tolerances import RPS3_NEWTON_STEP_TOL
from .kin import _J, NK, _module_cs, _sigma, _solve_j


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
    (m): the pose (sqrt(r^2 - (L - l)^2), 0, 0) at the mean r of the legs, then :func:`_follow`
    from its legs; False where there is no home pose or the path fails."""
    rbar = (r1[0] + r1[1] + r1[2]) / 3.0
    z2 = rbar * rbar - (L - l) ** 2
    if not z2 >= 0.0:
        return False
    x[0], x[1], x[2] = math.sqrt(z2), 0.0, 0.0
    a0, a1, a2 = _module_cs(L, l, x[0], 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, K, 0, True)
    return _follow(L, l, a0, a1, a2, r1[0], r1[1], r1[2], ttol, n_steps, x, cs, K, Js)


@njit(cache=True, inline="always")
def _det(K):
    """det J of K[0]."""
    a, b, c = K[0, _J + 0], K[0, _J + 1], K[0, _J + 2]
    d, e, f = K[0, _J + 3], K[0, _J + 4], K[0, _J + 5]
    g, h, i = K[0, _J + 6], K[0, _J + 7], K[0, _J + 8]
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


#: the state of the continuation between steps, one array of ST: the pose x (Z m, beta, lambda
#: rad), the cosines and sines of beta and lambda, the legs q of x (m), the previous step's
#: second-order term c (the pose less its first-order prediction) and that step's length h
#: (path fraction); a second copy holds the state at the start of a grid interval
STATE = (("x", 3), ("cs", 4), ("q", 3), ("c", 3), ("h", 1))
_X, _CS, _Q, _C, _H, ST = 0, 3, 7, 10, 13, 14


@njit(cache=True, error_model="numpy")
def _follow(L, l, a0, a1, a2, b0, b1, b2, ttol, n_steps, x, cs, K, Js):
    """The 3-RPS continuation (:func:`shrm.modules.rps3.continuation.follow`, its numpy form):
    the pose x (3,) (in: a pose at legs a, out: the pose reached) followed along the straight
    leg segment a -> b (m) in n_steps equal grid intervals, each one step (:func:`_step`) or,
    where that fails, 2**k equal substeps for the least k <= RPS3_CONTINUATION_MAX_HALVINGS
    that pass (from the interval's start again); False where none does."""
    st, s0 = np.empty(ST), np.empty(ST)
    st[_X], st[_X + 1], st[_X + 2] = x[0], x[1], x[2]
    st[_CS], st[_CS + 1], st[_CS + 2], st[_CS + 3] = math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])
    _eval(L, l, st, K)
    sign0 = _det(K)
    st[_C], st[_C + 1], st[_C + 2], st[_H] = 0.0, 0.0, 0.0, 1.0 / n_steps
    ok = True
    for j in range(n_steps):
        s0[:] = st
        for k in range(RPS3_CONTINUATION_MAX_HALVINGS + 1):
            if k:
                st[:] = s0
                _eval(L, l, st, K)
            m = 1 << k
            for i in range(1, m + 1):
                ok = _step(L, l, a0, a1, a2, b0, b1, b2, (j * m + i) / (n_steps * m), j == n_steps - 1 and i == m,
                           1.0 / (n_steps * m), ttol, sign0, st, K, Js)
                if not ok:
                    break
            if ok:
                break
        if not ok:
            break
    x[0], x[1], x[2] = st[_X], st[_X + 1], st[_X + 2]
    cs[:] = st[_CS:_CS + 4]
    return ok


@njit(cache=True, error_model="numpy")
def _eval(L, l, st, K):
    """The legs of the state's pose into st[_Q:] and its K[0] (with J)."""
    st[_Q], st[_Q + 1], st[_Q + 2] = _module_cs(L, l, st[_X], st[_X + 1], st[_X + 2], st[_CS], st[_CS + 1],
                                                st[_CS + 2], st[_CS + 3], K, 0, True)


@njit(cache=True, error_model="numpy")
def _step(L, l, a0, a1, a2, b0, b1, b2, s, last, h, ttol, sign0, st, K, Js):
    """One step of the continuation to the legs a + s (b - a) (m), of length h (path fraction),
    from the state st (:data:`STATE`, K[0] at its pose), in place: Newton (:func:`_newton_cs`)
    from a second-order prediction (the leg Jacobian's first-order one plus the previous step's
    second-order term, scaled by (h / its h)**2), stopped once the residual is within ttol (m;
    the last step: at rounding, from cosines and sines computed afresh).  False where it fails:
    residual > ttol, sigma_min < TRACK_SING_TOL_DEFAULT, a move beyond TRACK_MAX_STEP_DEFAULT,
    a non-finite pose, or det J of another sign than sign0's (a fold crossed)."""
    t0, t1, t2 = a0 + s * (b0 - a0), a1 + s * (b1 - a1), a2 + s * (b2 - a2)
    p0, p1, p2 = st[_X], st[_X + 1], st[_X + 2]
    g = (h / st[_H]) ** 2
    ok, d0, d1, d2 = _solve_j(K, 0, t0 - st[_Q], t1 - st[_Q + 1], t2 - st[_Q + 2])
    c0, c1, c2 = (g * st[_C], g * st[_C + 1], g * st[_C + 2]) if ok else (0.0, 0.0, 0.0)
    d0, d1, d2 = d0 + c0, d1 + c1, d2 + c2
    x = st[_X:_X + 3]
    cs = st[_CS:_CS + 4]
    x[0], x[1], x[2] = p0 + d0, p1 + d1, p2 + d2
    if last:
        cs[0], cs[1], cs[2], cs[3] = math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])
    else:
        cs[0], cs[1] = _rotate(cs[0], cs[1], -d1)
        cs[2], cs[3] = _rotate(cs[2], cs[3], -d2)
    e0, e1, e2 = x[0], x[1], x[2]
    q0, q1, q2 = _module_cs(L, l, x[0], x[1], x[2], cs[0], cs[1], cs[2], cs[3], K, 0, True)
    res, q0, q1, q2 = _newton_cs(L, l, t0, t1, t2, x, cs, q0, q1, q2, K, TRACK_MAX_ITER_DEFAULT,
                                 0.0 if last else ttol)
    st[_Q], st[_Q + 1], st[_Q + 2] = q0, q1, q2
    st[_C], st[_C + 1], st[_C + 2] = c0 + (x[0] - e0), c1 + (x[1] - e1), c2 + (x[2] - e2)
    st[_H] = h
    return (res <= ttol and _sigma(L, K, 0, Js, TRACK_SING_TOL_DEFAULT) >= TRACK_SING_TOL_DEFAULT
            and _pose_distance(x[0], x[1], x[2], p0, p1, p2, L) <= TRACK_MAX_STEP_DEFAULT
            and np.isfinite(x[0]) and np.isfinite(x[1]) and np.isfinite(x[2]) and _det(K) * sign0 > 0.0)


@njit(cache=True, error_model="numpy")
def follow_kernel(L, l, r0, r1, start, n_steps, poses, ok):
    """:func:`_follow` of m modules (row i of module L[i], l[i] m) from poses start (m, 3) at
    legs r0 (m, 3) to legs r1 (m, 3) (m): the poses reached into poses (m, 3), True into ok (m,)
    where every step passed (the tracking tolerance of fk_track: TRACK_TOL_DEFAULT times the
    power of two nearest L)."""
    K, Js, x, cs = np.empty((1, NK)), np.empty(9), np.empty(3), np.empty(4)
    for i in range(r0.shape[0]):
        ttol = TRACK_TOL_DEFAULT * 2.0 ** np.round(np.log2(L[i]))
        x[0], x[1], x[2] = start[i, 0], start[i, 1], start[i, 2]
        ok[i] = _follow(L[i], l[i], r0[i, 0], r0[i, 1], r0[i, 2], r1[i, 0], r1[i, 1], r1[i, 2], ttol, n_steps,
                        x, cs, K, Js)
        poses[i, 0], poses[i, 1], poses[i, 2] = x[0], x[1], x[2]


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
        out[i] = _code(L[i % k], l[i % k], legs[i], poses[i], n_steps, match_tol, x, cs, K, Js)


@njit(cache=True, error_model="numpy")
def _code(L, l, legs, pose, n_steps, match_tol, x, cs, K, Js):
    """The code of one module (L, l m) at legs (3,) (m) and pose (3,) (:func:`codes_kernel`)."""
    ttol = TRACK_TOL_DEFAULT * 2.0 ** np.round(np.log2(L))
    if not _follow_home(L, l, legs, ttol, n_steps, x, cs, K, Js):
        return NO_WORKING_MODE
    if _pose_distance(x[0], x[1], x[2], pose[0], pose[1], pose[2], L) <= match_tol:
        return ON_BRANCH
    return OTHER_BRANCH


@njit(cache=True, error_model="numpy")
def check_kernel(L, l, legs, poses, info, reached, off, n_steps, match_tol, other):
    """arm_ik's working-branch check of T solutions (legs, poses (T, n, 3) of modules L, l (n,)
    m; info (T, 6), its status in column 0) in place: the modules of every target whose status
    is ``reached`` whose code (:func:`_code`) is not ON_BRANCH into other (T, n) bool (the other
    targets' rows all False), and status ``off`` into info where any is."""
    K, Js, x, cs = np.empty((1, NK)), np.empty(9), np.empty(3), np.empty(4)
    for t in range(legs.shape[0]):
        check = info[t, 0] == reached
        any_off = False
        for k in range(legs.shape[1]):
            other[t, k] = check and _code(L[k], l[k], legs[t, k], poses[t, k], n_steps, match_tol, x, cs, K,
                                          Js) != ON_BRANCH
            any_off = any_off or other[t, k]
        if any_off:
            info[t, 0] = off


def working_mode_codes(L, l, legs, poses):
    """Codes (...) int8 of poses (..., 3) at legs (..., 3) of modules L, l (broadcasting with
    (...), m) against their working modes (:meth:`shrm.modules.base.ModuleType.working_mode_codes`;
    a module without a home pose is NO_WORKING_MODE on its own)."""
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    shape = legs.shape[:-1]
    L, l = np.asarray(L, float), np.asarray(l, float)
    if not (L.ndim <= 1 and L.shape == l.shape and shape[len(shape) - L.ndim:] == L.shape and poses.shape == legs.shape):
        L, l = (np.broadcast_to(a, shape).reshape(-1) for a in (L, l))  # (the general case: one per row)
    if poses.shape != legs.shape:
        poses = np.broadcast_to(poses, legs.shape)
    n = math.prod(shape)
    out = np.empty(n, np.int8)
    codes_kernel(np.ascontiguousarray(L.reshape(-1)), np.ascontiguousarray(l.reshape(-1)),
                 np.ascontiguousarray(legs.reshape(n, 3)), np.ascontiguousarray(poses.reshape(n, 3)),
                 RPS3_CONTINUATION_STEPS, MODE_MATCH_TOL_DEFAULT, out)
    return out.reshape(shape)
