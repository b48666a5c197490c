"""Working modes of 3-RPS modules, compiled: the continuation from home and the tables' poses.

:func:`follow_home` is the generic definition of a module's working mode
(:meth:`shrm.modules.base.ModuleType.home_modes`: the home pose at the mean leg, then
:meth:`~shrm.modules.base.ModuleType.follow`'s equal steps of :func:`..track.fk_track` along
the straight leg path) one module after the other; :func:`table_poses` predicts a module's
pose from the table of its box (:mod:`..sweep_table`; the rules of
:mod:`shrm.modules.ups_ps_rps.sweep_table`) and runs Newton from there.  Poses (Z m, beta rad,
lambda rad), legs m.
"""
import numpy as np
from numba import njit

from ....sweep.evaluator import NO_HOME, OK, SINGULAR_PATH
from ....tolerances import SWEEP_TABLE_MAX_JUMP, SWEEP_TABLE_NEWTON_ITER, SWEEP_TABLE_SIGMA_MIN
from ...ups_ps_rps.sweep_table import NODE_POSE, NODE_SIGMA2, NODE_SLOPE
from .geometry import newton, pose_distance, regularity


@njit(cache=True, error_model="numpy")
def _follow(L, l, legs, steps, max_iter, tol, max_step, sing_tol, x, R, o, RU, e, r, T, J, S, r0, t, start):
    """One module from its home pose along the straight leg path to legs (3,) (m): x (3,) the
    pose reached; returns (code OK / SINGULAR_PATH / NO_HOME, sigma_min at x, the smallest
    sigma_min met along the path)."""
    rm = (legs[0] + legs[1] + legs[2]) / 3.0
    q = rm * rm - (L - l) ** 2
    if not q >= 0.0:
        return NO_HOME, np.nan, np.nan
    x[0], x[1], x[2] = np.sqrt(q), 0.0, 0.0
    newton(L, l, legs, x, 0, R, o, RU, e, r, T, J)  # r = ik(home)
    r0[0], r0[1], r0[2] = r[0], r[1], r[2]
    low = np.inf
    sm = np.nan
    for j in range(1, steps + 1):
        f = j / steps
        for a in range(3):
            t[a] = r0[a] + f * (legs[a] - r0[a])
            start[a] = x[a]
        res = newton(L, l, t, x, max_iter, R, o, RU, e, r, T, J)
        sm = regularity(L, J, S, 0.0 if j == 1 else sm * sm)[0]  # the last step's sigma_min**2: a start
        low = min(low, sm)
        jump = pose_distance(x[0], x[1], x[2], start[0], start[1], start[2], L)
        if not (res <= tol and sm >= sing_tol and not jump > max_step and abs(x[0]) < np.inf
                and abs(x[1]) < np.inf and abs(x[2]) < np.inf):
            return SINGULAR_PATH, np.nan, np.nan
    return OK, sm, low


@njit(cache=True, error_model="numpy")
def follow_home(L, l, legs, steps, max_iter, tol, max_step, sing_tol, poses, sigma, path_sigma, code):
    """The working modes of M modules L, l, tol (M,) (m) at legs (M, 3) (m) by the continuation
    from home (``steps`` equal steps of at most ``max_iter`` Newton iterations, each converged
    within ``tol`` (m), sigma_min >= sing_tol and a pose step <= max_step (Z/L and rad)).  Out:
    poses (M, 3), sigma (M,) sigma_min at them, path_sigma (M,) the smallest along the path
    (NaN where not OK), code (M,) int8 OK, SINGULAR_PATH or NO_HOME."""
    R, o, RU, e = np.empty((3, 3)), np.empty(3), np.empty((3, 3)), np.empty((3, 3))
    r, J, r0, t, start, x = np.empty(3), np.empty(9), np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    T, S = np.empty(6), np.empty(9)
    for m in range(legs.shape[0]):
        c, sm, low = _follow(L[m], l[m], legs[m], steps, max_iter, tol[m], max_step, sing_tol, x, R, o, RU, e, r,
                             T, J, S, r0, t, start)
        code[m], sigma[m], path_sigma[m] = c, sm, low
        for a in range(3):
            poses[m, a] = x[a] if c == OK else np.nan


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


@njit(cache=True, error_model="numpy")
def table_poses(L, l, tol, legs, tix, lo, hi, step, k, D, sign, poses, sigma, ok):
    """Working modes of N samples of n modules from their tables: L, l, tol (n,) m (tol the
    residual bound of :func:`follow_home`); legs (N, n, 3) m; tix (n,) each module's table; lo,
    hi, step (T, 3) m; k nodes per leg; D (T, k**3, NODE_WIDTH), sign (T, (k-1)**3) int8.  Out:
    poses (N, n, 3), sigma (N, n) sigma_min there, ok (N, n) True where the pose is the working
    mode by the table's rules (elsewhere the caller continues the module from home)."""
    R, o, RU, e = np.empty((3, 3)), np.empty(3), np.empty((3, 3)), np.empty((3, 3))
    r, J, x, p, T, S = np.empty(3), np.empty(9), np.empty(3), np.empty(3), np.empty(6), np.empty(9)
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
            x[0], x[1], x[2] = p[0], p[1], p[2]
            res = newton(L[i], l[i], rr, x, SWEEP_TABLE_NEWTON_ITER, R, o, RU, e, r, T, J)
            sm, det = regularity(L[i], J, S, g)
            jump = pose_distance(x[0], x[1], x[2], p[0], p[1], p[2], L[i])
            for a in range(3):
                poses[s, i, a] = x[a]
            sigma[s, i] = sm
            ok[s, i] = (res <= tol[i]) and (jump <= SWEEP_TABLE_MAX_JUMP) and (sm >= SWEEP_TABLE_SIGMA_MIN) and \
                (det * sg > 0.0)
