"""The closest clear pose of :func:`~shrm.arm.redundancy.solve.arm_ik_redundant`: where no pose
found reaches the target with every clearance >= the margin, the clear pose whose end is
nearest the target (docs/redundancy.md, "Statuses").

The variables are the modules' poses q (n, dof), each type's own coordinates; the legs follow
from them by the type's closed-form IK (:meth:`~shrm.modules.base.ModuleType.ik`).  The figure
lowered is the weighted end error

    f(q) = |(p(q) - p_t) / L|^2 + |theta(q)|^2

with p the end point o_n and p_t the target's (m, m_10), L the arm's mean module size (m) and
theta the rotation vector of R_t R(q)^T (rad; none for a point target), subject to every
clearance (:func:`shrm.scene.clearances`, a lower bound) >= the margin, the legs within their
strokes, and every module on its working branch.  Each step is one small QP in the scaled
coordinates y = dq / scale (scale: the module's size for a length, 1 for an angle): the
Gauss-Newton step of f, the linearised clearances >= margin + REDUNDANCY_CLEARANCE_SLACK, the
linearised strokes, a trust box |y| <= 2 trust (a module whose legs the step takes out of their
strokes is tracked to its legs clipped to them); while some clearance is below the margin
("clearing") those pairs' shortfalls enter the QP's objective, weighed by
REDUNDANCY_CLOSEST_CLEAR_WEIGHT, instead (where that finds no step, the same QP without the end
error in its figure: the two can balance just inside the margin).  A trial is accepted when its legs are within the
strokes (to REDUNDANCY_CLOSEST_STROKE_ROUND; the result's legs are clipped), no module's
leg-Jacobian determinant changes sign or falls below REDUNDANCY_DET_SHARE of the start's, and it
lowers the figure: the sum of squared shortfalls while clearing, else f with every clearance >=
the margin.  Otherwise the trust is halved, up to REDUNDANCY_HALVINGS times.  It stops when no
step is found, after ``max_iter`` steps, or when a step gains less than
REDUNDANCY_REL_IMPROVEMENT of f: a local minimum, not a certified global one.
The result is the last accepted clear pose on the working branch
(:func:`shrm.arm.branch.off_working_branch`); the search starts from the route's pose (the
clearest pose found that reaches the target, or arm_ik's closest), else from the start legs'
working modes.
"""
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from ...errors import ShrmError
from ...tolerances import (REDUNDANCY_CLEARANCE_SLACK, REDUNDANCY_CLOSEST_CLEAR_WEIGHT, REDUNDANCY_CLOSEST_STROKE_ROUND,
                           REDUNDANCY_DET_SHARE, REDUNDANCY_FD_STEP, REDUNDANCY_HALVINGS, REDUNDANCY_QP_FTOL,
                           REDUNDANCY_REL_IMPROVEMENT, REDUNDANCY_STEP_MAX, SCENE_NORM_FLOOR)


@dataclass(frozen=True)
class Closest:
    """The closest clear pose found.

    legs, poses : (n, dof)        m, the type's pose coordinates (m, rad)
    end_pose : (4, 4)             m_n1 -> m_10
    clearance : float             m, its least clearance (a lower bound, >= the margin)
    worst_pair : str              the pair at ``clearance``
    steps : int                   accepted steps of the search
    start_error : (float, float)  m, rad: the end error of the search's first clear pose
    """

    legs: np.ndarray
    poses: np.ndarray
    end_pose: np.ndarray
    clearance: float
    worst_pair: str
    steps: int
    start_error: tuple


class _State:
    """One evaluation at poses q (n, dof): legs, leg Jacobians, end pose, error, clearance."""

    def __init__(self, ctx, q, gradients):
        self.q = q
        self.r, self.Jr = ctx.legs(q)
        self.end, self.e, self.Je = ctx.end_error(q, gradients)
        self.f = float(self.e @ self.e)
        self.clear = ctx.prob.clearance(q, ctx.prob.frames(q), gradients)
        self.dmin = self.clear.minimum
        self.dets = np.array([np.linalg.det(J * s[None, :]) for J, s in zip(self.Jr, ctx.scales)])


class _Context:
    """The fixed parts of one search: the problem (:class:`.solve._Problem`), the real pose
    coordinates (mask (n, dof), an arm mixing dofs pads the rest) and their scales."""

    def __init__(self, prob):
        arm = prob.arm
        self.prob, self.arm = prob, arm
        self.dofs = [m.dof for m in arm.modules]
        self.mask = np.arange(arm.dof)[None, :] < np.array(self.dofs)[:, None]
        self.scales = [np.where(m.pose_is_length, float(m.size), 1.0) for m in arm.modules]
        self.s = np.concatenate(self.scales)
        self.L = float(np.mean(arm.sizes))
        self.size = np.concatenate([np.full(d, float(m.size)) for m, d in zip(arm.modules, self.dofs)])
        self.margin = prob.scene.margin

    def legs(self, q):
        """Legs (n, dof) m (NaN padding) and each module's d r / d q (dof_k, dof_k) by central
        differences of its IK."""
        r, J = np.full(q.shape, np.nan), []
        for k, (m, d, s) in enumerate(zip(self.arm.modules, self.dofs, self.scales)):
            h = REDUNDANCY_FD_STEP * s
            p = q[k, :d]
            r[k, :d] = np.asarray(m.ik(p), float)
            st = np.diag(h)
            dr = (np.asarray(m.ik(p + st), float) - np.asarray(m.ik(p - st), float)) / (2 * h[:, None])
            J.append(dr.T)
        return r, J

    def errors(self, ends):
        """The error vectors (B, 6 or 3) of end poses (B, 4, 4): [(p - p_t) / L, theta]."""
        from scipy.spatial.transform import Rotation

        t = self.prob.target
        if not self.prob.full:
            return (ends[:, :3, 3] - t) / self.L
        th = Rotation.from_matrix(t[:3, :3][None] @ np.swapaxes(ends[:, :3, :3], 1, 2)).as_rotvec()
        return np.hstack([(ends[:, :3, 3] - t[:3, 3]) / self.L, th])

    def end_error(self, q, gradients):
        """(end pose (4, 4), error e, d e / d y (rows, N) or None) at q: the frames of q and of q
        -/+ h along every real coordinate in one batch (y = dq / scale)."""
        from ..fk import arm_fk_modules

        N = self.s.size
        batch = np.repeat(q[None], 1 + 2 * N if gradients else 1, axis=0)
        if gradients:
            rows, cols = np.nonzero(self.mask)
            j = np.arange(N)
            batch[1 + j, rows, cols] -= REDUNDANCY_FD_STEP * self.s
            batch[1 + N + j, rows, cols] += REDUNDANCY_FD_STEP * self.s
        e = self.errors(arm_fk_modules(self.arm, batch).platform2world[:, -1])
        ends = arm_fk_modules(self.arm, q[None]).platform2world[0, -1]
        if not gradients:
            return ends, e[0], None
        return ends, e[0], ((e[1 + N:] - e[1:1 + N]) / (2 * REDUNDANCY_FD_STEP)).T

    def shortfall(self, st):
        """The sum of squared shortfalls (m^2) of the clearances below margin + slack."""
        short = np.maximum(self.margin + REDUNDANCY_CLEARANCE_SLACK - st.clear.distance, 0.0)
        return float(np.sum(short ** 2))


def _block(J):
    """The block-diagonal (N, N) of the modules' leg Jacobians."""
    from scipy.linalg import block_diag

    return block_diag(*J)


def _qp(ctx, st, trust, clear_only=False):
    """The step dq (n, dof) of the QP (module docstring), or None when SLSQP fails; with
    ``clear_only`` (clearing) the end error left out of its figure."""
    prob, N = ctx.prob, ctx.s.size
    Jq = _block(st.Jr) * ctx.s[None, :]                          # d legs / d y (N, N), m
    cl = st.clear
    k = np.flatnonzero(cl.exact)
    G = cl.gradient[k][:, ctx.mask] @ Jq / ctx.L                # (K, N), 1 per unit y
    need = (ctx.margin + REDUNDANCY_CLEARANCE_SLACK - cl.distance[k]) / ctx.L
    viol = cl.distance[k] < ctx.margin
    Gv, nv, Gc, nc = G[viol], need[viol], G[~viol], need[~viol]
    A, e, W = st.Je, st.e, REDUNDANCY_CLOSEST_CLEAR_WEIGHT
    if clear_only:
        A, e = np.zeros((0, N)), np.zeros(0)
    r, lo, hi = st.r[ctx.mask], prob.lo[ctx.mask], prob.hi[ctx.mask]

    f0 = max(0.5 * (e @ e) + 0.5 * W * (nv @ nv), SCENE_NORM_FLOOR)     # (the QP's figure at y = 0: scaled to 1)

    def fun(y):
        a, b = A @ y + e, Gv @ y - nv
        return (0.5 * (a @ a) + 0.5 * W * (b @ b)) / f0, (A.T @ a + W * (Gv.T @ b)) / f0

    cons = [{"type": "ineq", "fun": lambda y: Jq @ y - (lo - r), "jac": lambda y: Jq},
            {"type": "ineq", "fun": lambda y: (hi - r) - Jq @ y, "jac": lambda y: -Jq}]
    if len(nc):
        cons.append({"type": "ineq", "fun": lambda y: Gc @ y - nc, "jac": lambda y: Gc})
    res = minimize(fun, np.zeros(N), jac=True, bounds=[(-2 * trust, 2 * trust)] * N, constraints=cons,
                   method="SLSQP", options={"maxiter": 100, "ftol": REDUNDANCY_QP_FTOL})
    y = np.clip(res.x, -2 * trust, 2 * trust)
    # any step that lowers the QP's figure serves, SLSQP's exit aside: the trial is judged on the
    # true clearances, strokes and figure (:func:`_accept`)
    if not (np.all(np.isfinite(y)) and fun(y)[0] < 1.0):
        return None
    dq = np.zeros(st.q.shape)
    dq[ctx.mask] = y * ctx.s
    return dq


def _accept(ctx, st, trial, det0):
    """The trial's figure when it is accepted over ``st`` (module docstring), else None."""
    prob = ctx.prob
    r, tol = trial.r[ctx.mask], REDUNDANCY_CLOSEST_STROKE_ROUND * ctx.size
    if np.any(r < prob.lo[ctx.mask] - tol) or np.any(r > prob.hi[ctx.mask] + tol):
        return None
    if np.any(np.sign(trial.dets) != np.sign(det0)) or np.any(np.abs(trial.dets) < REDUNDANCY_DET_SHARE * np.abs(det0)):
        return None
    if st.dmin < ctx.margin:
        return ctx.shortfall(trial) if ctx.shortfall(trial) < ctx.shortfall(st) else None
    return trial.f if trial.dmin >= ctx.margin and trial.f < st.f else None


def _within_strokes(ctx, q):
    """Poses q, each module whose legs leave their strokes (the linearised strokes' curvature)
    tracked (:meth:`~shrm.modules.base.ModuleType.fk_track`) to its legs clipped to them."""
    q = np.array(q, float)
    lo, hi = ctx.prob.lo, ctx.prob.hi
    for k, (m, d) in enumerate(zip(ctx.arm.modules, ctx.dofs)):
        r = np.asarray(m.ik(q[k, :d]), float)
        c = np.clip(r, lo[k, :d], hi[k, :d])
        if np.any(c != r):
            res = m.fk_track(c, q[k, :d])
            if not bool(np.all(res.converged)):
                raise ShrmError("closest: a module does not track to its clipped legs")
            q[k, :d] = np.asarray(res.poses, float)
    return q


def _step(ctx, st, trust, det0):
    """(accepted state, the trust it was found at, relative gain or None while clearing) or None:
    the QP of the module docstring, halving the trust; while clearing, where it finds no step,
    the same with the end error left out of the QP's figure (the end error's pull and the
    shortfalls' push can balance just inside the margin, and a search stalled there ended
    without a clear pose: docs/redundancy.md "Statuses")."""
    found = _halving(ctx, st, trust, det0, False)
    if found is None and st.dmin < ctx.margin:
        found = _halving(ctx, st, trust, det0, True)
    return found


def _halving(ctx, st, trust, det0, clear_only):
    """:func:`_step`'s search with one QP figure (``clear_only``: :func:`_qp`)."""
    floor = REDUNDANCY_STEP_MAX * 0.5 ** REDUNDANCY_HALVINGS
    while trust >= floor:
        dq = _qp(ctx, st, trust, clear_only)
        if dq is not None:
            try:
                trial = _State(ctx, _within_strokes(ctx, st.q + dq), False)
            except (ShrmError, ValueError, FloatingPointError):
                trial = None
            new = None if trial is None else _accept(ctx, st, trial, det0)
            if new is not None:
                gain = None if st.dmin < ctx.margin else (st.f - new) / max(st.f, SCENE_NORM_FLOOR)
                return trial, trust, gain
        trust *= 0.5
    return None


def _descend(ctx, q0, max_iter):
    """The accepted states [_State] from poses q0."""
    st = _State(ctx, np.array(q0, float), True)
    path, trust, det0 = [st], REDUNDANCY_STEP_MAX, st.dets
    for _ in range(max_iter):
        if st.Je is None:
            st = path[-1] = _State(ctx, st.q, True)
        found = _step(ctx, st, trust, det0)
        if found is None:
            break
        st, trust, gain = found
        path.append(st)
        trust = min(2.0 * trust, REDUNDANCY_STEP_MAX)
        if gain is not None and gain < REDUNDANCY_REL_IMPROVEMENT:
            break
    return path


def _best(ctx, path):
    """The Closest of the last clear state of ``path`` on the working branch, or None."""
    from ..branch import off_working_branch
    from .solve import _errors

    clear = [k for k, s in enumerate(path) if s.dmin >= ctx.margin]
    for k in reversed(clear):
        s = path[k]
        if not np.any(off_working_branch(ctx.arm, s.r[None], s.q[None], engine=ctx.prob.ik_opts["engine"])):
            first = path[clear[0]]
            legs = np.where(ctx.mask, np.clip(s.r, ctx.prob.lo, ctx.prob.hi), np.nan)   # (rounding: _accept)
            return Closest(legs=legs, poses=s.q, end_pose=s.end, clearance=s.dmin, worst_pair=s.clear.worst(),
                           steps=k, start_error=_errors(ctx.prob.target, first.end))
    return None


def closest_clear(prob, starts, max_iter):
    """The :class:`Closest` clear pose of ``prob`` (a scene given) from the first of ``starts``
    (poses (n, dof), callables giving them, or None) whose search finds one, or None."""
    ctx = _Context(prob)
    for q0 in starts:
        try:
            q0 = q0() if callable(q0) else q0
            if q0 is None or not np.all(np.isfinite(np.asarray(q0, float)[ctx.mask])):
                continue
            found = _best(ctx, _descend(ctx, q0, max_iter))
        except (ShrmError, ValueError, np.linalg.LinAlgError):
            continue
        if found is not None:
            return found
    return None


def start_poses(prob, start):
    """A callable giving the working modes (n, dof) of the start legs (default the arm's
    nominal legs), or None where there are none."""
    from ..working_mode import working_modes

    legs = prob.arm.legs if start is None else np.asarray(start, float)
    if legs is None:
        return None
    return lambda: working_modes(prob.arm, np.asarray(legs, float)[None], "arm_ik_redundant",
                                 engine=prob.ik_opts["engine"])[0]
