"""The modes of many candidate roots t1 at once (:func:`lane_modes`), the common case on SIMD lanes.

Almost every candidate of a random module needs, from its start (:func:`.legs._start`), one
Newton step in the leg angles (the roots are exact to rounding: the step is ~1e-14) and no step
in the pose chart (the pose of the leg angles already reproduces the legs to the leg floor).
That path is written here without branches or trigonometry (but the two atan2 of the pose), in
loops over the candidates that the compiler turns into SIMD code; a candidate that leaves it
(a larger step, a singular Jacobian, a residual above a quarter of the floor, rank > 1) is
redone by the scalar :func:`.legs.mode_of_root_in`.  Each lane does exactly the operations of
the scalar path, through the same scalar helpers of :mod:`.legs`, so the modes are its bits
(tests/test_rps3_kernels.py).
"""
import math

import numba as nb
import numpy as np

from ..tolerances import RPS3_LEG_FLOOR, RPS3_THETA_QUADRATIC_STEP, RPS3_THETA_TURN_STEP
from .legs import (_circle_pts, _ik3, _pose_parts, _side, _side_line, _solve3s, _turn1, canonical, mode_of_root_in,
                   scratch)

#: rows of the candidates' input array X (:func:`lane_modes`): L, l, the 3 legs, t1, rank
X_ROWS = 7
#: rows of the work array V: cos, sin of the 3 leg angles, then Z, ez0, ez1, ez2, |(ez1, ez2)|,
#: the residual, the twisted flag and the fast flags of the leg angles and of the pose (both
#: 1.0: the lane's result stands; two rows, each written once: the pose's loop vectorises)
_C, _S, _Z, _E, _H, _RES, _TW, _FAST, _KEEP = 0, 3, 6, 7, 10, 11, 12, 13, 14
V_ROWS = 15
_OPTS = dict(cache=True, error_model="numpy")


@nb.njit(**_OPTS)
def _err(v):
    """|v|, inf for NaN (:func:`.legs._start`'s closing errors)."""
    v = abs(v)
    return v if v == v else np.inf


@nb.njit(**_OPTS)
def _pick(e0, e1, e2, e3, rank):
    """The index of the rank-th smallest of e0..e3 (rank 0 or 1; the first of equals first), as
    :func:`.legs._start`'s loop picks it, by comparisons only."""
    k0, m0 = 0, e0
    k0, m0 = (1, e1) if e1 < m0 else (k0, m0)
    k0, m0 = (2, e2) if e2 < m0 else (k0, m0)
    k0, m0 = (3, e3) if e3 < m0 else (k0, m0)
    k1, m1 = (1, e1) if k0 == 0 else (0, e0)
    k1, m1 = (1, e1) if k0 > 1 and e1 < m1 else (k1, m1)
    k1, m1 = (2, e2) if k0 != 2 and e2 < m1 else (k1, m1)
    k1, m1 = (3, e3) if k0 != 3 and e3 < m1 else (k1, m1)
    return k1 if rank == 1 else k0


@nb.njit(**_OPTS)
def _start_lanes(X, V, m):
    """The cosines and sines V[_C:_S + 3] of the start of each candidate (:func:`.legs._start`)."""
    for b in range(np.uint64(m)):
        L, l, r0, r1, r2, t1, rank = X[0, b], X[1, b], X[2, b], X[3, b], X[4, b], X[5, b], X[6, b]
        q = 1.0 / (1.0 + t1 * t1)
        c1, s1 = (1.0 - t1 * t1) * q, 2.0 * t1 * q
        a, bb, d = _side_line(L, l, r0, r1, c1, s1)
        pc0, ps0, pc1, ps1 = _circle_pts(a, bb, d)
        a, bb, d = _side_line(L, l, r0, r2, c1, s1)
        qc0, qs0, qc1, qs1 = _circle_pts(a, bb, d)
        a, bb, d = _side_line(L, l, r1, r2, pc0, ps0)
        e0, e1 = _err(a * qc0 + bb * qs0 + d), _err(a * qc1 + bb * qs1 + d)
        a, bb, d = _side_line(L, l, r1, r2, pc1, ps1)
        e2, e3 = _err(a * qc0 + bb * qs0 + d), _err(a * qc1 + bb * qs1 + d)
        k = _pick(e0, e1, e2, e3, rank)
        V[_C, b], V[_S, b] = c1, s1
        V[_C + 1, b], V[_S + 1, b] = (pc0, ps0) if k < 2 else (pc1, ps1)
        V[_C + 2, b], V[_S + 2, b] = (qc0, qs0) if k % 2 == 0 else (qc1, qs1)
        V[_FAST, b] = 1.0 if rank == 0 or rank == 1 else 0.0


@nb.njit(**_OPTS)
def _newton_lanes(X, V, m):
    """One Newton step on the sides (:func:`.legs._newton`), kept where it ends the iteration
    (a step of at most RPS3_THETA_QUADRATIC_STEP, turned by :func:`.legs._turn1`)."""
    for b in range(np.uint64(m)):
        L, l, r0, r1, r2 = X[0, b], X[1, b], X[2, b], X[3, b], X[4, b]
        c0, c1, c2, s0, s1, s2 = V[_C, b], V[_C + 1, b], V[_C + 2, b], V[_S, b], V[_S + 1, b], V[_S + 2, b]
        F0, j00, j01 = _side(L, l, r0, r1, c0, s0, c1, s1)
        F1, j11, j12 = _side(L, l, r1, r2, c1, s1, c2, s2)
        F2, j22, j20 = _side(L, l, r2, r0, c2, s2, c0, s0)
        ok, x0, x1, x2 = _solve3s(j00, j01, 0.0, 0.0, j11, j12, j20, 0.0, j22, F0, F1, F2)
        size = max(max(max(0.0, abs(x0)), abs(x1)), abs(x2))
        go = ok & (size <= RPS3_THETA_QUADRATIC_STEP) & (size <= RPS3_THETA_TURN_STEP)
        V[_C, b], V[_S, b] = _turn1(c0, s0, x0)
        V[_C + 1, b], V[_S + 1, b] = _turn1(c1, s1, x1)
        V[_C + 2, b], V[_S + 2, b] = _turn1(c2, s2, x2)
        V[_FAST, b] = V[_FAST, b] if go else 0.0


@nb.njit(**_OPTS)
def _pose_lanes(X, V, m):
    """The pose's parts (:func:`.legs._pose_parts`), the twisted flag and the leg residual
    (:func:`.legs._ik3`), fast where it is at a quarter of the leg floor (no pose Newton step)."""
    for b in range(np.uint64(m)):
        L, l, r0, r1, r2 = X[0, b], X[1, b], X[2, b], X[3, b], X[4, b]
        c0, c1, c2, s0, s1, s2 = V[_C, b], V[_C + 1, b], V[_C + 2, b], V[_S, b], V[_S + 1, b], V[_S + 2, b]
        tw = 3 * L + r0 * c0 + r1 * c1 + r2 * c2 < 0
        ls = -l if tw else l
        pz, ez0, ez1, ez2, h = _pose_parts(L, ls, r0, r1, r2, c0, c1, c2, s0, s1, s2)
        o0, o1, o2 = _ik3(L, ls, pz, ez2 / h, -ez1 / h, h, ez0)
        v0, v1, v2 = abs(o0 - r0), abs(o1 - r1), abs(o2 - r2)
        res = max(max(max(0.0, v0), v1), v2)
        res = np.nan if (v0 != v0) | (v1 != v1) | (v2 != v2) else res
        floor = RPS3_LEG_FLOOR * max(r0, max(r1, r2))
        V[_Z, b], V[_E, b], V[_E + 1, b], V[_E + 2, b], V[_H, b] = pz, ez0, ez1, ez2, h
        V[_RES, b], V[_TW, b] = res, 1.0 if tw else 0.0
        V[_KEEP, b] = 1.0 if (h > 0.0) & ((res <= 0.25 * floor) | (res != res)) else 0.0   # not res > floor / 4


@nb.njit(**_OPTS)
def lane_modes(X, m, V, P, res, tw, max_iter):
    """The modes of candidates X[:, :m] (rows :data:`X_ROWS`: module L, l, legs (3), root t1,
    rank: the rank-th best pair (theta_2, theta_3)): poses P (m, 3), residuals res (m,) and
    twisted tw (m,), as :func:`.legs.mode_of_root_in` gives them (V (V_ROWS, >= m): scratch)."""
    _start_lanes(X, V, m)
    _newton_lanes(X, V, m)
    _pose_lanes(X, V, m)
    t2, t3, e, used, F, G, step, c, s, J = scratch()[1:]
    r = np.zeros(3)
    for b in range(m):
        if V[_FAST, b] == 1.0 and V[_KEEP, b] == 1.0 and max_iter >= 1:
            P[b, 0], P[b, 1] = V[_Z, b], math.atan2(-V[_E + 1, b], V[_E + 2, b])
            P[b, 2] = math.atan2(V[_E, b], V[_H, b])
            canonical(P[b])
            res[b], tw[b] = V[_RES, b], V[_TW, b] == 1.0
            continue
        r[0], r[1], r[2] = X[2, b], X[3, b], X[4, b]
        res[b], tw[b] = mode_of_root_in(X[0, b], X[1, b], r, X[5, b], int(X[6, b]), max_iter, t2, t3, e, used, F, G,
                                        step, c, s, J, P[b])
