"""Forward dynamics of an arm of parallel modules: given leg forces in, the motion out
(docs/dynamics.md, Forward dynamics).

Generalised coordinates: the actuated legs' lengths r (n dof of them).  Every module's pose is
its legs' FK at every evaluation (the type's ``fk_track`` from the last pose, to
:data:`~shrm.tolerances.FORWARD_FK_TOL`): the motion cannot leave the constraint manifold, the
closure residual max |ik(pose) - r| is measured and reported at every sample.

Equations of motion, from the inverse dynamics (:func:`.inverse.inverse_dynamics`), which is
affine in the leg accelerations:  F_id(r, r', r'') = A(r) r'' + b(r, r').  Its columns come from
one batched call at r'' = 0 and at the n dof unit accelerations: b = F_id(r, r', 0),
A e_k = F_id(r, r', e_k) - b.  The applied leg forces F (tension positive) give
r'' = A^-1 (F - b).  -A is the mass matrix M(r) in leg coordinates (symmetric positive
definite); the kinetic energy is T = r'^T M r' / 2.

Integrator: the classical 4th-order Runge-Kutta scheme (RK4) on (r, r', w) with a fixed step
(w the work done on the arm by the legs and the load, dw/dt = -sum F_j r_j' + P_load, integrated
with the motion).  Global error O(dt^4): the energy balance error T + V - (T + V)_0 - w at a
fixed time is O(dt^4) (docs/dynamics.md gives the measured order).  RK4 is not symplectic: over
long horizons its energy error grows linearly in time.
"""
from dataclasses import dataclass

import numpy as np

from ..arm.fk import arm_fk_modules
from ..argcheck import as_array
from ..errors import ShrmError
from ..tolerances import FORWARD_CLOSURE_MAX, FORWARD_FK_TOL
from .inertia import ArmInertia
from .inverse import inverse_dynamics

#: the integrator of :func:`forward_dynamics`
METHOD = "rk4"


@dataclass(frozen=True)
class ForwardDynamics:
    """The motion of an arm under given leg forces, at K = steps + 1 samples.

    t : (K,)                           s
    legs, leg_rates, leg_accels : (K, n, dof)   m, m/s, m/s^2
    poses : (K, n, dof)                the modules' poses: the legs' FK (the types' coordinates)
    leg_forces : (K, n, dof)           the applied leg forces (N, tension positive)
    kinetic, potential : (K,)          T = r'^T M r' / 2 and V = -sum m g . c (J)
    work : (K,)                        work done on the arm by the legs and the load since t[0] (J)
    power : (K,)                       sum F_j r_j' (W), the sign of :attr:`.InverseDynamics.power`
    closure_residual : (K,)            max |ik(pose) - legs| over the modules (m)
    method, dt                         the integrator and its step (s)
    """

    t: np.ndarray
    legs: np.ndarray
    leg_rates: np.ndarray
    leg_accels: np.ndarray
    poses: np.ndarray
    leg_forces: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    work: np.ndarray
    power: np.ndarray
    closure_residual: np.ndarray
    method: str
    dt: float

    @property
    def energy(self):
        """T + V (K,) (J)."""
        return self.kinetic + self.potential

    @property
    def energy_error(self):
        """The energy balance's error (K,) (J): T + V - (T + V)(t[0]) - work (0 for the exact motion)."""
        return self.energy - self.energy[0] - self.work


def potential_energy(arm, poses, inertia):
    """V = -sum_bodies m g . c (J) at poses (..., n, dof): the platforms, the payload and both
    bodies of every leg (their centres on the leg, :mod:`.inertia`), in m_10."""
    fr = arm_fk_modules(arm, poses, engine="numpy")
    g = np.asarray(inertia.gravity, float)
    V = np.zeros(np.shape(poses)[:-2])
    for k, m in enumerate(arm.modules):
        Rb, Ob = fr.base2world[..., k, :3, :3], fr.base2world[..., k, :3, 3]
        Rp, op = fr.platform2world[..., k, :3, :3], fr.platform2world[..., k, :3, 3]
        bodies = [inertia.modules[k].platform] + ([inertia.payload] if k == arm.n - 1 else [])
        for b in bodies:
            V -= b.mass * (op + Rp @ b.center) @ g
        layout = m.legs_layout()
        for leg, li in zip(layout, inertia.legs_of(k, len(layout))):
            A = Ob + Rb @ np.asarray(leg.base, float)
            P = op + Rp @ np.asarray(leg.platform, float)
            u = (P - A) / np.linalg.norm(P - A, axis=-1, keepdims=True)
            V -= li.cylinder_mass * (A + li.cylinder_center * u) @ g + li.piston_mass * (P - li.piston_center * u) @ g
    return V


class _Model:
    """The right-hand side of the equations of motion of one arm, its poses tracked by FK."""

    def __init__(self, arm, inertia, leg_forces, load, pose):
        self.arm, self.inertia, self.forces, self.load = arm, inertia, leg_forces, load
        self.pose = pose
        self.mask = np.asarray(arm.leg_mask)              # the legs (n, D); False on the padding
        N = int(self.mask.sum())
        #: the real legs' entries (..., N) of per-leg arrays (..., n, D); a reshape where there is
        #: no padding (the arithmetic of an arm of one dof as it always was, bit for bit)
        self.own = ((lambda x: x.reshape(x.shape[:-2] + (-1,))) if self.mask.all()
                    else (lambda x: x[..., self.mask]))
        self.unit = np.zeros((N + 1, arm.n, arm.dof))
        self.unit[1:, self.mask] = np.eye(N)

    def fk(self, r):
        """The poses (n, D) at legs r by the types' fk_track from the last pose (converged: a
        step it refuses, e.g. a jump to another branch, stops the run), and the residual (m)."""
        arm = self.arm
        res, failed = np.full(r.shape, np.nan), False
        for mod, idx, _ in arm.groups:
            out = mod.fk_track(r[idx, :mod.dof], self.pose[idx, :mod.dof], tol=FORWARD_FK_TOL)
            res[idx, :mod.dof] = np.asarray(out.poses, float)
            failed = failed or not np.all(out.converged)
        back = arm.per_module(lambda m, _, p: np.asarray(m.ik(p), float), res, tail=(arm.dof,), legwise_out=True)
        resid = float(np.abs(back - r)[self.mask].max())
        if failed or not np.all(np.isfinite(res[self.mask])) or not resid <= FORWARD_CLOSURE_MAX:
            raise ShrmError(f"forward_dynamics: the legs' FK fails at legs {np.round(r, 6).tolist()} m (residual "
                            f"{resid:.3g} m): the motion reaches a singular pose")
        return res, resid

    def applied(self, t, r, rd):
        """The applied forces (n, D) at t, legs r, rates rd (N; 0 on the padding)."""
        F = np.zeros_like(r) if self.forces is None else np.asarray(self.forces(t, r.copy(), rd.copy()), float)
        if F.shape != r.shape or not np.all(np.isfinite(F[self.mask])):
            raise ShrmError(f"forward_dynamics: leg_forces(t, legs, leg_rates) must return finite (n, dof) = "
                            f"{r.shape} forces (N) (any value beyond a module's dof), got {F.shape} at t = {t:g} s")
        return np.where(self.mask, F, 0.0)

    def __call__(self, t, r, rd, *, keep=False):
        """(r'', dw/dt, the sample's record or None) at time t (s), legs r, rates rd (n, dof)."""
        pose, resid = self.fk(r)
        if keep:
            self.pose = pose
        K = len(self.unit)
        res = inverse_dynamics(self.arm, r, rd, self.unit, self.inertia, load=self.load,
                               poses=np.broadcast_to(pose, (K,) + pose.shape))
        m, own = self.mask, self.own
        F0 = own(res.leg_forces[0])
        A = (own(res.leg_forces[1:]) - F0).T                        # column k: e_k's forces
        F = self.applied(t, r, rd)
        rdd = np.where(m, 0.0, np.nan)
        rdd[m] = np.linalg.solve(A, own(F) - F0)
        v = own(rd)
        load_power = float(np.sum(own(res.part("load")[0]) * v))
        dw = -float(np.sum(own(F) * v)) + load_power
        if not keep:
            return rdd, dw, None
        rec = dict(pose=pose, rdd=rdd, F=np.where(m, F, np.nan), T=-0.5 * v @ A @ v,
                   V=float(potential_energy(self.arm, pose, self.inertia)), P=float(np.sum(own(F) * v)), resid=resid)
        return rdd, dw, rec


def _rk4_step(f, t, r, rd, h):
    """One classical Runge-Kutta step of (r, r', w) from t by h (s); (r, r', dw, the record at t)."""
    a1, w1, rec = f(t, r, rd, keep=True)
    a2, w2, _ = f(t + h / 2, r + h / 2 * rd, rd + h / 2 * a1)
    a3, w3, _ = f(t + h / 2, r + h / 2 * (rd + h / 2 * a1), rd + h / 2 * a2)
    a4, w4, _ = f(t + h, r + h * (rd + h / 2 * a2), rd + h * a3)
    k2, k3 = rd + h / 2 * a1, rd + h / 2 * a2
    r1 = r + h / 6 * (rd + 2 * k2 + 2 * k3 + (rd + h * a3))
    rd1 = rd + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
    return r1, rd1, h / 6 * (w1 + 2 * w2 + 2 * w3 + w4), rec


def _checked(arm, inertia, legs0, leg_rates0, t_span, dt, poses0, load, where):
    r = arm.check_array(legs0, "legs0", where, positive=True)
    rd = arm.check_array(leg_rates0, "leg_rates0", where)
    if r.shape != (arm.n, arm.dof) or rd.shape != r.shape:
        raise ShrmError(f"{where}: legs0 and leg_rates0 must be one state ({arm.n}, {arm.dof}), "
                        f"got {r.shape}, {rd.shape}")
    if not isinstance(inertia, ArmInertia):
        raise ShrmError(f"{where}: inertia must be a shrm.dynamics.ArmInertia, got {type(inertia).__name__}")
    t0, t1 = (float(x) for x in np.asarray(t_span, float).reshape(2))
    if not (np.isfinite(t0) and np.isfinite(t1) and t1 > t0 and np.isfinite(dt) and dt > 0):
        raise ShrmError(f"{where}: t_span must be (t0, t1) with t1 > t0 (s) and dt > 0 (s), got {t_span!r}, {dt!r}")
    if poses0 is None:
        poses0 = arm.per_module(lambda m, _, x: m.continuation(x)[0], r, tail=(arm.dof,), legwise_out=True)
    poses0 = arm.check_array(poses0, "poses0", where)
    load = None if load is None else as_array(load, "load", where, tail=(6,))
    if load is not None and load.shape != (6,):
        raise ShrmError(f"{where}: load must be one wrench [F; T] of shape (6,), got {load.shape}")
    return r, rd, (t0, t1), poses0, load


def forward_dynamics(arm, inertia, legs0, leg_rates0, leg_forces, t_span, *, dt, poses0=None, load=None):
    """The motion of an arm under given leg forces (the module docstring; docs/dynamics.md).

    Parameters
    ----------
    arm : Arm
        The arm (its module objects and twists).
    inertia : ArmInertia
        The bodies' masses (kg) and inertias (kg m^2), the payload and gravity (m/s^2)
        (:mod:`.inertia`).
    legs0, leg_rates0 : array-like, shape (n, dof)
        The initial leg lengths (m) and rates (m/s); on an arm mixing dofs (n, D), the padding
        beyond a module's dof ignored (NaN in the result's per-leg arrays).
    leg_forces : callable or None
        ``leg_forces(t, legs, leg_rates)`` -> (n, dof): the applied leg forces (N, tension
        positive, the sign of :func:`.inverse.inverse_dynamics`) at time t (s), legs (m) and
        rates (m/s); None: no leg forces (the legs slide freely).
    t_span : (t0, t1)
        The start and end times (s); the motion is integrated over ceil((t1 - t0) / dt) equal steps.
    dt : float
        The largest step (s).
    poses0 : array-like, shape (n, dof), optional
        The modules' poses at legs0 (the working modes; the types' coordinates: m and rad);
        None: by the types' continuation.
    load : array-like, shape (6,), optional
        A constant end wrench [F (N); T (N m)] at o_n in m_10, as in the inverse dynamics.

    Returns
    -------
    ForwardDynamics
    """
    where = "forward_dynamics"
    if leg_forces is not None and not callable(leg_forces):
        raise ShrmError(f"{where}: leg_forces must be a function (t, legs, leg_rates) -> (n, dof) N, or None; "
                        f"got {type(leg_forces).__name__}")
    r, rd, (t0, t1), pose, load = _checked(arm, inertia, legs0, leg_rates0, t_span, dt, poses0, load, where)
    steps = max(1, int(np.ceil((t1 - t0) / dt * (1.0 - 8 * np.finfo(float).eps))))   # 0.3 / 0.1: 3 steps
    h = (t1 - t0) / steps
    f = _Model(arm, inertia, leg_forces, load, pose)
    rows, w = [], 0.0
    for k in range(steps + 1):
        t = t0 + k * h
        if k == steps:
            rec = f(t, r, rd, keep=True)[2]
            dw = 0.0
        else:
            r1, rd1, dw, rec = _rk4_step(f, t, r, rd, h)
        rows.append((t, r, rd, rec, w))
        if k < steps:
            r, rd, w = r1, rd1, w + dw
    return _result(rows, h)


def _result(rows, h):
    col = lambda key: np.array([row[3][key] for row in rows])
    return ForwardDynamics(t=np.array([row[0] for row in rows]), legs=np.array([row[1] for row in rows]),
                           leg_rates=np.array([row[2] for row in rows]), leg_accels=col("rdd"), poses=col("pose"),
                           leg_forces=col("F"), kinetic=col("T"), potential=col("V"),
                           work=np.array([row[4] for row in rows]), power=col("P"),
                           closure_residual=col("resid"), method=METHOD, dt=h)
