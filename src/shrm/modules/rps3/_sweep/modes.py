"""Working modes of 3-RPS modules, compiled: the continuation from home and the tables' poses.

:func:`follow_home` is the type's definition of a module's working mode
(:meth:`shrm.modules.rps3.module.Rps3.follow` from the home pose at the mean leg, under numba:
:func:`.._arm_ik.branch._follow_home`, RPS3_CONTINUATION_STEPS grid intervals with halvings, a
second-order predictor and a det-sign guard), called one module after the other;
:func:`node_modes` the same for a table's nodes, with the smallest sigma_min along each path;
:func:`table_poses` predicts a module's pose from the table of its box (:mod:`..sweep_table`;
the rules of :mod:`shrm.modules.ups_ps_rps.sweep_table`) and runs Newton from there (the
type's :func:`.._arm_ik.branch._newton_cs`).  Poses (Z m, beta rad, lambda rad), legs m.
"""
import math

import numpy as np
from numba import njit

from ....sweep.evaluator import NO_HOME, OK, SINGULAR_PATH
from ....tolerances import SWEEP_TABLE_MAX_JUMP, SWEEP_TABLE_NEWTON_ITER, SWEEP_TABLE_SIGMA_MIN, TRACK_TOL_DEFAULT
from ...ups_ps_rps.sweep_table import NODE_POSE, NODE_SIGMA2, NODE_SLOPE
from .._arm_ik.branch import _C, _CS, _H, _X, ST, _det, _eval, _follow_home, _newton_cs, _step
from .._arm_ik.kin import _J, NK, _module_cs, _sigma
from ..tolerances import RPS3_CONTINUATION_MAX_HALVINGS, RPS3_CONTINUATION_STEPS
from .geometry import pose_distance, regularity


@njit(cache=True, error_model="numpy")
def _home(L, l, legs, x):
    """The home pose x (3,) (out) of a module L, l (m) at legs (3,) (m): (sqrt(r^2 - (L - l)^2), 0,
    0) at their mean r (the rule of :func:`.._arm_ik.branch._follow_home`); False where r^2 <
    (L - l)^2 (no home pose)."""
    rm = (legs[0] + legs[1] + legs[2]) / 3.0
    q = rm * rm - (L - l) ** 2
    if not q >= 0.0:
        return False
    x[0], x[1], x[2] = math.sqrt(q), 0.0, 0.0
    return True


@njit(cache=True, error_model="numpy")
def follow_home(L, l, legs, poses, sigma, code):
    """The working modes of M modules L, l (M,) (m) at legs (M, 3) (m) by the type's compiled
    continuation from home (:func:`.._arm_ik.branch._follow_home`, RPS3_CONTINUATION_STEPS
    grid intervals).  Out: poses (M, 3), sigma (M,) sigma_min at them (NaN where not OK), code
    (M,) int8 OK, SINGULAR_PATH or NO_HOME."""
    K, Js, x, cs = np.empty((1, NK)), np.empty(9), np.empty(3), np.empty(4)
    for m in range(legs.shape[0]):
        c = NO_HOME
        if _home(L[m], l[m], legs[m], x):
            ttol = TRACK_TOL_DEFAULT * 2.0 ** np.round(np.log2(L[m]))
            c = OK if _follow_home(L[m], l[m], legs[m], ttol, RPS3_CONTINUATION_STEPS, x, cs, K, Js) \
                else SINGULAR_PATH
        code[m] = c
        sigma[m] = _sigma(L[m], K, 0, Js, np.inf) if c == OK else np.nan
        for a in range(3):
            poses[m, a] = x[a] if c == OK else np.nan


@njit(cache=True, error_model="numpy")
def _follow_low(L, l, r1, ttol, x, K, Js):
    """:func:`.._arm_ik.branch._follow_home` of one module (L, l m) to legs r1 (3,) (m), x (3,)
    the pose reached (in: the home pose, :func:`_home`), step by step (its control flow around
    :func:`.._arm_ik.branch._step`, bit for bit: tests/test_rps3_sweep.py), and the smallest
    sigma_min at the poses of its passed steps (NaN where the path fails)."""
    n = RPS3_CONTINUATION_STEPS
    a0, a1, a2 = _module_cs(L, l, x[0], 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, K, 0, True)
    st, s0 = np.empty(ST), np.empty(ST)
    st[_X], st[_X + 1], st[_X + 2] = x[0], 0.0, 0.0
    st[_CS], st[_CS + 1], st[_CS + 2], st[_CS + 3] = 1.0, 0.0, 1.0, 0.0
    _eval(L, l, st, K)
    sign0 = _det(K)
    st[_C], st[_C + 1], st[_C + 2], st[_H] = 0.0, 0.0, 0.0, 1.0 / n
    low, ok = np.inf, True
    for j in range(n):
        s0[:] = st
        for k in range(RPS3_CONTINUATION_MAX_HALVINGS + 1):
            if k:
                st[:] = s0
                _eval(L, l, st, K)
            m, low_k = 1 << k, low
            for i in range(1, m + 1):
                ok = _step(L, l, a0, a1, a2, r1[0], r1[1], r1[2], (j * m + i) / (n * m), j == n - 1 and i == m,
                           1.0 / (n * m), ttol, sign0, st, K, Js)
                if not ok:
                    break
                low_k = min(low_k, _sigma(L, K, 0, Js, np.inf))
            if ok:
                low = low_k
                break
        if not ok:
            break
    x[0], x[1], x[2] = st[_X], st[_X + 1], st[_X + 2]
    return low if ok else np.nan


@njit(cache=True, error_model="numpy")
def node_modes(L, l, legs, poses, sigma, path_sigma):
    """The working modes of M nodes of one module L, l (m) at legs (M, 3) (m), as
    :func:`follow_home` (poses (M, 3), sigma (M,), NaN where not OK), and path_sigma (M,) the
    smallest sigma_min along each path (:func:`_follow_low`; NaN where not OK)."""
    K, Js, x = np.empty((1, NK)), np.empty(9), np.empty(3)
    ttol = TRACK_TOL_DEFAULT * 2.0 ** np.round(np.log2(L))
    for m in range(legs.shape[0]):
        low = _follow_low(L, l, legs[m], ttol, x, K, Js) if _home(L, l, legs[m], x) else np.nan
        path_sigma[m] = low
        sigma[m] = _sigma(L, K, 0, Js, np.inf) if low == low else np.nan
        for a in range(3):
            poses[m, a] = x[a] if low == low else np.nan


@njit(cache=True, inline="always", error_model="numpy")
def _predict(D, k, j0, j1, j2, t0, t1, t2, e0, e1, e2, h0, h1, h2, x):
    """The pose x (3,) predicted in cell (j0, j1, j2) of a table D (k**3, NODE_WIDTH) at
    fractions t and offsets e = r - (lower corner) (m) (the blend of
    shrm.modules.ups_ps_rps._kernels.sweep._predict); returns the blend of sigma_min**2."""
    x[0], x[1], x[2] = 0.0, 0.0, 0.0
    g = 0.0
    for c in range(8):
        o0, o1, o2 = (c >> 2) & 1, (c >> 1) & 1, c & 1
        w = (t0 if o0 else 1.0 - t0) * (t1 if o1 else 1.0 - t1) * (t2 if o2 else 1.0 - t2)
        row = D[((j0 + o0) * k + (j1 + o1)) * k + (j2 + o2)]
        d0, d1, d2 = e0 - o0 * h0, e1 - o1 * h1, e2 - o2 * h2
        for a in range(3):
            s = NODE_SLOPE + 3 * a
            x[a] += w * (row[NODE_POSE + a] + row[s] * d0 + row[s + 1] * d1 + row[s + 2] * d2)
        g += w * row[NODE_SIGMA2]
    return g


@njit(cache=True, inline="always", error_model="numpy")
def _newton_at(L, l, r, p, x, cs, K):
    """Newton on the legs of x (3,) (out) = r (3,) (m) from the pose p (3,), to rounding
    (:func:`.._arm_ik.branch._newton_cs`: the cosines and sines cs (4,) of beta, lambda carried
    by angle sums, at most SWEEP_TABLE_NEWTON_ITER steps); K[0] (with J) at x.  Returns the
    residual (m)."""
    x[0], x[1], x[2] = p[0], p[1], p[2]
    cs[0], cs[1], cs[2], cs[3] = math.cos(p[1]), math.sin(p[1]), math.cos(p[2]), math.sin(p[2])
    q0, q1, q2 = _module_cs(L, l, x[0], x[1], x[2], cs[0], cs[1], cs[2], cs[3], K, 0, True)
    return _newton_cs(L, l, r[0], r[1], r[2], x, cs, q0, q1, q2, K, SWEEP_TABLE_NEWTON_ITER, 0.0)[0]


@njit(cache=True, inline="always", error_model="numpy")
def _regularity(L, K, S, guess):
    """(sigma_min, det) of K[0]'s leg Jacobian with columns scaled by (1, 1/L, 1/L) (into S (9,))
    (:func:`.geometry.regularity`)."""
    for a in range(9):
        S[a] = K[0, _J + a]
    return regularity(L, S, S, guess)


@njit(cache=True, error_model="numpy")
def table_poses(L, l, tol, legs, tix, lo, hi, step, k, D, sign, poses, sigma, ok):
    """Working modes of N samples of n modules from their tables: L, l, tol (n,) m (tol the
    residual bound of :func:`follow_home`); legs (N, n, 3) m; tix (n,) each module's table; lo,
    hi, step (T, 3) m; k nodes per leg; D (T, k**3, NODE_WIDTH), sign (T, (k-1)**3) int8.  Out:
    poses (N, n, 3), sigma (N, n) sigma_min there, ok (N, n) True where the pose is the working
    mode by the table's rules (elsewhere the caller continues the module from home)."""
    K, x, p, cs, S = np.empty((1, NK)), np.empty(3), np.empty(3), np.empty(4), np.empty(9)
    for s in range(legs.shape[0]):
        for i in range(legs.shape[1]):
            ok[s, i] = False
            q = tix[i]
            rr = legs[s, i]
            if not (lo[q, 0] <= rr[0] <= hi[q, 0] and lo[q, 1] <= rr[1] <= hi[q, 1] and lo[q, 2] <= rr[2] <= hi[q, 2]):
                continue
            u0 = (rr[0] - lo[q, 0]) / step[q, 0]
            u1 = (rr[1] - lo[q, 1]) / step[q, 1]
            u2 = (rr[2] - lo[q, 2]) / step[q, 2]
            j0, j1, j2 = min(int(u0), k - 2), min(int(u1), k - 2), min(int(u2), k - 2)
            sg = sign[q, (j0 * (k - 1) + j1) * (k - 1) + j2]
            if sg == 0:
                continue
            g = _predict(D[q], k, j0, j1, j2, u0 - j0, u1 - j1, u2 - j2, rr[0] - (lo[q, 0] + j0 * step[q, 0]),
                         rr[1] - (lo[q, 1] + j1 * step[q, 1]), rr[2] - (lo[q, 2] + j2 * step[q, 2]),
                         step[q, 0], step[q, 1], step[q, 2], p)
            res = _newton_at(L[i], l[i], rr, p, x, cs, K)
            sm, det = _regularity(L[i], K, S, g)
            jump = pose_distance(x[0], x[1], x[2], p[0], p[1], p[2], L[i])
            for a in range(3):
                poses[s, i, a] = x[a]
            sigma[s, i] = sm
            ok[s, i] = (res <= tol[i]) and (jump <= SWEEP_TABLE_MAX_JUMP) and (sm >= SWEEP_TABLE_SIGMA_MIN) and \
                (det * sg > 0.0)
