"""One step of follow-the-leader: the arm's pose coordinates fitted so that every platform
centre o_i sits at its station on the leader curve and its z axis along the curve's tangent
(docs/redundancy.md, "Follow-the-leader").

Unknowns: the pose coordinates q (n, dof) of every module (each type's own, m and rad).  The
residual, in pure numbers: (o_i(q) - x_i) / L_i (3 per module: x_i the station, L_i the module's
size), FOLLOW_TANGENT_WEIGHT (z_i(q) x t_i) (3 per module: t_i the tangent) and
FOLLOW_STROKE_WEIGHT times each leg's excess over its stroke (inset by FOLLOW_STROKE_INSET L_i)
over L_i.  Gauss-Newton (damped, backtracking) from a warm start; the Jacobian by forward
differences of the frames of all the perturbed poses in one batch, computed by the type's
compiled chained frames where it has them (:func:`shrm.arm.fk.compiled_frames_kernels`), else
by :func:`shrm.arm.fk.arm_fk_modules`.  Leg lengths are the distances between the joint centres
of :meth:`~shrm.modules.base.ModuleType.legs_layout` (the actuated legs), read off the same
frames, so each iteration is one batched frame computation.
"""
import numpy as np

from ...tolerances import FOLLOW_DAMPING, FOLLOW_FD_STEP, FOLLOW_NULL_FLOOR, FOLLOW_STEP_TOL, FOLLOW_STROKE_INSET, \
    FOLLOW_STROKE_WEIGHT, FOLLOW_TANGENT_WEIGHT

class ChainFit:
    """The fixed parts of the fit for one arm: free coordinates, units, actuated legs' joint
    centres (m_i0 and m_i1), strokes, the frame routine and its scratch."""

    def __init__(self, arm, engine=None):
        from ...engine import resolve
        from ..fk import compiled_frames_kernels

        self.arm, n, dof = arm, arm.n, arm.dof
        self.size = np.asarray(arm.sizes, float)
        self.free = np.flatnonzero(arm.leg_mask.ravel())
        unit = np.array([[self.size[k] if (j < m.dof and m.pose_units[j] == "m") else 1.0 for j in range(dof)]
                         for k, m in enumerate(arm.modules)])
        self.h = FOLLOW_FD_STEP * unit.ravel()[self.free]
        self.unit = unit.ravel()[self.free]
        self.b, self.p = np.zeros((n, dof, 3)), np.zeros((n, dof, 3))
        for k, m in enumerate(arm.modules):
            for j, leg in enumerate(m.legs_layout()[:m.dof]):
                self.b[k, j], self.p[k, j] = leg.base, leg.platform
        self.bT, self.pT = np.swapaxes(self.b, 1, 2).copy(), np.swapaxes(self.p, 1, 2).copy()
        L = self.size[:, None]
        self.lo = np.ascontiguousarray(arm.leg_bounds[..., 0] + FOLLOW_STROKE_INSET * L)
        self.hi = np.ascontiguousarray(arm.leg_bounds[..., 1] - FOLLOW_STROKE_INSET * L)
        self.mask = np.ascontiguousarray(arm.leg_mask)
        self.kern = compiled_frames_kernels(arm) if resolve(engine) == "numba" else None
        self.engine = engine
        ang = np.asarray(arm.twist_angles, float)
        self.cs = (np.cos(ang), np.sin(ang))
        A = len(self.free) + 1
        self.scratch = (np.empty((A, n, 4, 4)), np.empty((A, n, 4, 4)))
        self.R = np.empty((A, 6 * n + n * dof))

    def records(self):
        """The compiled step loop's FIT and SCRATCH records (:mod:`._steps`)."""
        fit = (self.free.astype(np.int64), self.h, self.unit, self.bT, self.pT, self.lo, self.hi, self.size,
               self.mask, self.cs[0], self.cs[1])
        B, P = self.scratch
        n, dof = self.arm.n, self.arm.dof
        return tuple(np.ascontiguousarray(a) for a in fit), (np.empty((len(B), n, dof)), B, P, self.R,
                                                             np.empty((n, dof)))

    def steps(self, q0, X, T, s, tol_p, max_iter):
        """The compiled route of :func:`.follow._run`'s loop (:func:`._steps.follow_steps`): poses,
        platform frames (K', n, 4, 4), legs (m) and iterations of the steps fitted (K' <= K)."""
        from ._steps import run_steps

        K, (n, dof) = len(s), q0.shape
        Q, P, L, it = np.empty((K, n, dof)), np.empty((K, n, 4, 4)), np.empty((K, n, dof)), np.zeros(K, np.int64)
        par = (FOLLOW_TANGENT_WEIGHT, FOLLOW_STROKE_WEIGHT, FOLLOW_DAMPING, FOLLOW_STEP_TOL)
        fit, scr = self.records()
        done = run_steps(self.kern.arm_frames, np.array(q0, float), np.ascontiguousarray(X), np.ascontiguousarray(T),
                         np.ascontiguousarray(s, float), fit, scr, par, int(max_iter), float(tol_p), Q, P, L, it)
        return Q[:done], P[:done], L[:done], it[:done]

    def frames(self, Q):
        """Base and platform frames (A, n, 4, 4) (m_i0, m_i1 -> m_10) of poses Q (A, n, dof)."""
        if self.kern is not None:
            B, P = (s[:len(Q)] for s in self.scratch)
            self.kern.arm_frames(np.ascontiguousarray(Q), self.cs[0], self.cs[1], B, P)
            return B, P
        from ..fk import arm_fk_modules

        f = arm_fk_modules(self.arm, Q, engine=self.engine)
        return f.base2world, f.platform2world

    def legs(self, B, P):
        """Actuated leg lengths (A, n, dof) (m; 0 on padding) from frames (A, n, 4, 4)."""
        a = B[..., :3, :3] @ self.bT + B[..., :3, 3:]        # (A, n, 3, dof) joint centres in m_10
        c = P[..., :3, :3] @ self.pT + P[..., :3, 3:]
        d = c - a
        return np.sqrt(np.sum(d * d, axis=-2))

    def residual(self, B, P, x, t):
        """Residuals (A, M) (module docstring) of frames (A, n, 4, 4) against stations x and unit
        tangents t (n, 3) (m_10), and the legs (A, n, dof) (m)."""
        legs = self.legs(B, P)
        pos = (P[..., :3, 3] - x) / self.size[:, None]
        z = P[..., :3, 2]
        ang = FOLLOW_TANGENT_WEIGHT * (z[..., [1, 2, 0]] * t[:, [2, 0, 1]] - z[..., [2, 0, 1]] * t[:, [1, 2, 0]])
        over = np.maximum(legs - self.hi, 0.0) + np.minimum(legs - self.lo, 0.0)
        st = np.where(self.mask, FOLLOW_STROKE_WEIGHT * over / self.size[:, None], 0.0)
        A = len(P)
        return np.concatenate([pos.reshape(A, -1), ang.reshape(A, -1), st.reshape(A, -1)], axis=1), legs

    def evaluate(self, q, x, t):
        """At poses q (n, dof): the cost, the Gauss-Newton step (m,) (a function: computed on
        demand), the platform frames P (n, 4, 4) and the legs (n, dof) (m)."""
        m = len(self.free)
        Q = np.repeat(q.reshape(1, -1), m + 1, axis=0)
        Q[np.arange(1, m + 1), self.free] += self.h
        B, P = self.frames(Q.reshape((m + 1,) + q.shape))
        if self.kern is not None:
            from ._kernel import gn_rows

            legs = np.empty(q.shape)
            cost, dq = gn_rows(B, P, self.bT, self.pT, self.lo, self.hi, self.size, self.mask, x, t,
                               FOLLOW_TANGENT_WEIGHT, FOLLOW_STROKE_WEIGHT, self.h, FOLLOW_DAMPING, self.R, legs)
            return float(cost), (lambda: dq), P[0].copy(), legs
        R, legs = self.residual(B, P, x, t)

        def step():
            J = (R[1:] - R[0]) / self.h[:, None]              # (m, M)
            H = J @ J.T
            d = H[np.diag_indices(m)] * (1.0 + FOLLOW_DAMPING)
            H[np.diag_indices(m)] = np.maximum(d, FOLLOW_NULL_FLOOR * d.max()) if d.max() > 0 else 1.0
            return -np.linalg.solve(H, J @ R[0])
        return float(R[0] @ R[0]), step, P[0].copy(), legs[0].copy()

    def solve(self, q, x, t, max_iter):
        """Fitted poses (n, dof) from the start q, with their platform frames P (n, 4, 4), legs
        (n, dof) (m), the iterations and whether the step fell below FOLLOW_STEP_TOL: damped
        Gauss-Newton, a step that raises the cost halved from the last accepted pose."""
        q = np.array(q, float)
        x, t = np.ascontiguousarray(x, float), np.ascontiguousarray(t, float)
        prev, best, dq = None, np.inf, None
        for it in range(1, max_iter + 1):
            cost, step, P, legs = self.evaluate(q, x, t)
            if prev is not None and not cost <= best:      # backtrack: half the last step
                dq = 0.5 * dq
                if np.max(np.abs(dq) / self.unit) < FOLLOW_STEP_TOL:
                    break
                q = prev.copy()
                q.reshape(-1)[self.free] += dq
                continue
            best, out = cost, (q.copy(), P, legs)
            dq = step()
            if np.max(np.abs(dq) / self.unit) < FOLLOW_STEP_TOL:
                return out + (it, True)
            prev = q.copy()
            q.reshape(-1)[self.free] += dq
        return out + (it, False)
