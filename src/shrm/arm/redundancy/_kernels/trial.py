"""Compiled stages of one trial of the fast route's loop (:mod:`.loop`): the evaluation at a
pose (the type's frames through a first-class function, then :func:`.evaluate.evaluate`), the
objectives' figures, the QP step, the Newton re-projection and the acceptance tests, each the
compiled twin of its Python stage in :mod:`shrm.arm.redundancy.fast` (same order of tests).

``run`` is a tuple named by :data:`RUN` (the fixed arrays of a solve) and ``prm`` a float
array named by the indices below; a state is one ``scr`` tuple of :data:`.evaluate.SCRATCH`.
"""
import math

import numpy as np
from numba import njit

from ....tolerances import (REDUNDANCY_CLEARANCE_SLACK, REDUNDANCY_DAMPER_GAIN, REDUNDANCY_DET_SHARE,
                            REDUNDANCY_NEWTON_MAX, REDUNDANCY_NEWTON_SHARE, REDUNDANCY_QP_SWEEP_TOL,
                            REDUNDANCY_QP_SWEEPS, SCENE_FAST_DISC_GOLDEN_ITER, SCENE_FAST_GOLDEN_ITER)
from .evaluate import clearances, evaluate, perturbed
from .qp import gauss_newton_metric, min_norm_step, null_space_direction, scaled_step

#: the entries of ``run``: Qb (1 + 2 dof, n, dof), ctw, stw (n,), Bb, Fb (1 + 2 dof, n, 4, 4)
#: (the frames' batch); h (n, dof) the difference steps; target (4, 4); scale (N,); lo, hi (n,
#: dof) m the strokes; reach (n,) m; qa (nq, n, dof) m^-2, qc (nq, n, dof) m the objectives'
#: quadratic (:func:`shrm.arm.redundancy.fast.quadratic`); S, Tm (N, N), g, yd, dq, x0, nz (N,)
#: scratch; Q1, B1, F1: the first pose and frames of Qb, Bb, Fb (views: the batch of one pose)
RUN = ("Qb", "ctw", "stw", "Bb", "Fb", "h", "target", "scale", "lo", "hi", "reach", "qa", "qc", "S", "Tm", "g", "yd",
       "dq", "x0", "nz", "Q1", "B1", "F1")
#: the entries of ``prm``: the task's rows (6 or 3), full (1.0 or 0.0), pairs to check (1.0 or
#: 0.0), tol_p (m), tol_o (rad), margin, influence, cull (m), the type's module rates (1.0: its
#: ``local_rates``; 0.0: central differences of the frames)
ROWS, FULL, PAIRS, TOL_P, TOL_O, MARGIN, INFLUENCE, CULL, ANALYTIC = 0, 1, 2, 3, 4, 5, 6, 7, 8
PRM = 9


@njit(cache=True)
def state(frames, rates, q, run, lay, scr, prm, pairs):
    """Fill ``scr`` at poses q (n, dof) (with ``pairs``: the clearances and rows too); returns
    the count of rows.  ``rates``: the type's local_rates (prm[ANALYTIC]), else the frames of
    the moved poses give the twists."""
    Qb, ctw, stw, Bb, Fb, h, target = run[0], run[1], run[2], run[3], run[4], run[5], run[6]
    analytic = prm[ANALYTIC] > 0
    if analytic:
        Qb[0] = q
        frames(run[20], ctw, stw, run[21], run[22])
        rates(q, scr[2], scr[3])
    else:
        perturbed(q, h, Qb)
        frames(Qb, ctw, stw, Bb, Fb)
    return evaluate(Bb, Fb, h, target, prm[FULL] > 0, lay, scr, pairs and prm[PAIRS] > 0, prm[INFLUENCE], prm[CULL],
                    SCENE_FAST_GOLDEN_ITER, SCENE_FAST_DISC_GOLDEN_ITER, analytic)


@njit(cache=True)
def rescan(run, lay, scr, prm):
    """The clearances and rows at the frames already in ``run``, whose kinematics ``scr`` holds
    (:func:`state` at the same q; :func:`project` leaves that state)."""
    if not prm[PAIRS] > 0:
        return 0
    return clearances(run[3], run[4], lay, scr, prm[INFLUENCE], prm[CULL], SCENE_FAST_GOLDEN_ITER,
                      SCENE_FAST_DISC_GOLDEN_ITER)


@njit(cache=True)
def errors(e):
    """(position error m, orientation error rad) of the task error e (6,)."""
    return math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2), math.sqrt(e[3] ** 2 + e[4] ** 2 + e[5] ** 2)


@njit(cache=True)
def dets(Jr, scale, out):
    """Each module's determinant of its scaled leg Jacobian into out (n,)."""
    n, dof = Jr.shape[0], Jr.shape[1]
    M = np.empty((dof, dof))
    for k in range(n):
        for i in range(dof):
            for j in range(dof):
                M[i, j] = Jr[k, i, j] * scale[k * dof + j]
        out[k] = np.linalg.det(M)


@njit(cache=True)
def merit(run, r):
    """The weighted objective sum a (r - c)^2 at legs r (n, dof)."""
    qa, qc = run[11], run[12]
    s = 0.0
    for o in range(qa.shape[0]):
        s += np.sum(qa[o] * (r - qc[o]) ** 2)
    return s


@njit(cache=True)
def penalty(dist, margin, pairs):
    """The sum of squared shortfalls (m^2) of the clearances below margin + slack."""
    s = 0.0
    if pairs:
        for p in range(dist.shape[0]):
            v = margin + REDUNDANCY_CLEARANCE_SLACK - dist[p]
            if v > 0.0:
                s += v * v
    return s


@njit(cache=True)
def dmin(dist, pairs):
    """The least clearance (m), +inf without pairs."""
    return dist.min() if pairs and dist.shape[0] else np.inf


@njit(cache=True)
def qp_direction(run, scr, count, prm, clear):
    """The QP of :func:`shrm.arm.redundancy.fast._qp` at the state ``scr`` before its trust box
    (:func:`.qp.null_space_direction`, into run's S, x0, nz); returns its max |Tm Nz|.  The
    trust only scales the result (:func:`qp_scale`), so a line search solves it once."""
    scale, lo, hi, reach, qa, qc = run[7], run[8], run[9], run[10], run[11], run[12]
    S, Tm, g, yd, x0, nz = run[13], run[14], run[15], run[16], run[18], run[19]
    r, Jr, e, C, dist, active, G = scr[4], scr[5], scr[6], scr[7], scr[12], scr[15], scr[16]
    n, dof = r.shape
    N = n * dof
    if qa.shape[0] == 0:
        S[:] = 0.0
        Tm[:] = 0.0
        for i in range(N):
            S[i, i], Tm[i, i], g[i] = scale[i], 1.0, 0.0
    else:
        a2, gr = np.zeros((n, dof)), np.zeros((n, dof))  # (the sums of fast._metric, in its order)
        for o in range(qa.shape[0]):
            for k in range(n):
                for i in range(dof):
                    a2[k, i] += 2.0 * qa[o, k, i]
                    gr[k, i] += 2.0 * qa[o, k, i] * (r[k, i] - qc[o, k, i])
        gauss_newton_metric(Jr, scale, a2, gr, S, Tm, g, yd)
    if clear or qa.shape[0] == 0:
        yd[:] = 0.0
    bc = np.empty(count)
    for i in range(count):
        need = prm[MARGIN] + REDUNDANCY_CLEARANCE_SLACK - dist[active[i]]
        bc[i] = need if need > 0 else REDUNDANCY_DAMPER_GAIN * need
    return null_space_direction(C, e, int(prm[ROWS]), S, Tm, yd, G[:count], bc, Jr, r, lo, hi, reach,
                                REDUNDANCY_QP_SWEEPS, REDUNDANCY_QP_SWEEP_TOL, x0, nz)[0]


@njit(cache=True)
def qp_scale(run, big, trust):
    """The QP's step at trust ``trust`` into run's dq (N,), from :func:`qp_direction`'s result
    (the same bits as solving the QP with that trust)."""
    scaled_step(run[13], run[0].shape[2], run[18], run[19], big, 2.0 * trust, run[17])


@njit(cache=True)
def project(frames, rates, q, run, lay, scr, prm):
    """Newton onto the task from poses q (n, dof) (in place), minimum-norm steps
    (:func:`shrm.arm.redundancy.fast._project`); ``scr`` then holds the state without its
    clearances.  Returns 1 (reached, to the Newton share), 2 (reached, to the tolerances) or 0."""
    scale, dq = run[7], run[17]
    tp, to = prm[TOL_P], prm[TOL_O]
    best = np.inf
    first = True
    for _ in range(REDUNDANCY_NEWTON_MAX):
        state(frames, rates, q, run, lay, scr, prm, False)
        pe, oe = errors(scr[6])
        if not (np.isfinite(pe) and np.isfinite(oe)):
            return 0
        if pe <= REDUNDANCY_NEWTON_SHARE * tp and oe <= REDUNDANCY_NEWTON_SHARE * to:
            return 1
        if not first and pe + oe >= best:
            break
        first, best = False, pe + oe
        if not min_norm_step(scr[7], scr[6], int(prm[ROWS]), scale, dq):
            return 0
        q += dq.reshape(q.shape)
    else:
        state(frames, rates, q, run, lay, scr, prm, False)
    pe, oe = errors(scr[6])
    return 2 if pe <= tp and oe <= to else 0


@njit(cache=True)
def legs_kept(run, scr, det0, d):
    """True when the legs r of ``scr`` are within the strokes and no module's determinant (into
    d (n,)) changes sign from det0 or falls below REDUNDANCY_DET_SHARE of it."""
    scale, lo, hi = run[7], run[8], run[9]
    r, Jr = scr[4], scr[5]
    n, dof = r.shape
    for k in range(n):
        for i in range(dof):
            if r[k, i] < lo[k, i] or r[k, i] > hi[k, i]:
                return False
    dets(Jr, scale, d)
    for k in range(n):
        if np.sign(d[k]) != np.sign(det0[k]) or abs(d[k]) < REDUNDANCY_DET_SHARE * abs(det0[k]):
            return False
    return True
