"""Inverse dynamics of an arm of parallel modules: the leg forces along a motion, O(n)
(docs/dynamics.md, Recursion).

1. Motion (:mod:`.kinematics`): every module's twist and acceleration from its legs, every
   platform's absolute motion by prefix sums.
2. Needed wrenches: each body's m (a_c - g) and I alpha + omega x I omega (about the origin of
   m_10), split into a gravity part and an inertia part; the legs' (:mod:`.legs`) give the
   known part of their platform joints' forces.
3. Backward pass (suffix sums): the wrench S_(i+1) that everything above platform i needs; the
   platform's balance J_i^T [F_i; lambda_i] = R_i0^T (W_load + W_legs,i - N_p,i - S_(i+1)) (about
   o_i, m_i0), the form of the statics (:mod:`shrm.arm.statics`: at rest, without leg masses,
   F_s = G^T W): leg forces F tension positive, constraint forces lambda in the type's
   ``spring_names`` order and signs.
"""
from dataclasses import dataclass

import numpy as np

from ..argcheck import as_array, batch_shape
from ..errors import ShrmError
from .inertia import ArmInertia
from .kinematics import arm_motion, cross
from .legs import leg_forces, leg_relative

#: the parts of :attr:`InverseDynamics.parts`, in order
PARTS = ("load", "gravity", "inertia")


@dataclass(frozen=True)
class InverseDynamics:
    """The forces of an arm along a motion (every array batched over (...)).

    leg_forces : (..., n, D)          the actuated legs' forces (N), tension positive (D the
                                      arm's :attr:`~shrm.arm.model.Arm.dof`; NaN beyond a
                                      module's dof on an arm mixing dofs)
    constraint_forces : (..., n, 6-d)  each module's constraint forces (N, N m; its type's
                                      ``spring_names[dof:]``, the statics' signs; d the
                                      smallest dof, NaN beyond a module's 6 - dof)
    parts : (3, ..., n, 6)            the six forces of each module's Jacobian rows (its legs',
                                      then its constraint rows') from the load, gravity and
                                      inertia alone (:data:`PARTS`); they add up to the total
    poses : (..., n, dof)             the modules' poses used
    power : (...)                     sum over legs of F_j r_j' (W): -(d/dt)(kinetic + potential
                                      energy) + the load's power (docs/dynamics.md)
    engine : str                      the route that made them, "numba" (:mod:`.compiled`) or "numpy"
    """

    leg_forces: np.ndarray
    constraint_forces: np.ndarray
    parts: np.ndarray
    poses: np.ndarray
    power: np.ndarray
    engine: str = "numpy"

    def part(self, name):
        """The leg forces (..., n, dof) of one part: "load", "gravity" or "inertia" (NaN where
        :attr:`leg_forces` is: the padding of an arm mixing dofs)."""
        p = self.parts[PARTS.index(name)][..., :self.leg_forces.shape[-1]]
        pad = np.isnan(self.leg_forces)
        return np.where(pad, np.nan, p) if pad.any() else p


def _body_on_platform(body, motion, k, g):
    """Needed wrenches (2, ..., 6) about the origin (gravity, inertia) of a rigid body fixed to
    platform k (its centre and inertia in m_k1)."""
    Rp = motion.frames.platform2world[..., k, :3, :3]
    x = np.einsum("...ab,b->...a", Rp, body.center)
    C = motion.frames.platform2world[..., k, :3, 3] + x
    w, al = motion.omega[..., k, :], motion.alpha[..., k, :]
    acc = motion.acc[..., k, :] + cross(al, x) + cross(w, cross(w, x))
    Iw = Rp @ body.inertia @ np.swapaxes(Rp, -1, -2)
    Iv = lambda v: np.einsum("...ab,...b->...a", Iw, v)
    Fi = body.mass * acc
    Fg = np.broadcast_to(-body.mass * np.asarray(g), Fi.shape)
    Mi = Iv(al) + cross(w, Iv(w))
    return np.stack([np.concatenate([Fg, cross(C, Fg)], -1), np.concatenate([Fi, Mi + cross(C, Fi)], -1)])


def _leg_arrays(legs):
    """The inertia of k modules' j-th legs as arrays (k,) (a dict, :func:`.legs.leg_forces`)."""
    out = {f"{p}_{q}": np.array([getattr(g, f"{p}_{q}") for g in legs]) for p in ("cylinder", "piston")
           for q in ("mass", "center")}
    for p in ("cylinder", "piston"):
        I = np.array([getattr(g, f"{p}_inertia") for g in legs])
        out[f"{p}_inertia"] = (I[:, 0], I[:, 1])
    return out


def _group_legs(inertia, motion, mod, idx, g):
    """(needed wrenches (2, ..., k, 6), known platform-joint wrenches (2, ..., k, 6)) about the
    origin of m_10 of the legs of the modules idx (k,) of one type (``mod`` stacked), summed
    over each module's legs."""
    layout = mod.legs_layout()
    sub = lambda x: x[..., idx, :]
    T = np.asarray(mod.transform(sub(motion.poses)), float)
    cols = dict(Rb=motion.frames.base2world[..., idx, :3, :3], Ob=motion.frames.base2world[..., idx, :, :][..., :3, 3],
                wb=sub(motion.base_omega), ab=sub(motion.base_alpha),
                point=lambda x, w, q: motion.point(x, w, q, idx))
    per_module = [inertia.legs_of(int(k), len(layout)) for k in idx]
    need = plat = 0.0
    for j, leg in enumerate(layout):
        rel = leg_relative(leg, T, sub(motion.twists), sub(motion.accels))
        nd, pf = leg_forces(leg, _leg_arrays([legs[j] for legs in per_module]), rel, cols, g)
        need, plat = need + nd, plat + pf
    return need, plat


def _needed(arm, inertia, motion, load):
    """(needed wrenches of each module's platform bodies, of its legs, known wrenches on each
    platform from its legs), each (3, ..., n, 6) about the origin of m_10 in :data:`PARTS`
    order; the load enters as the last platform's need of -W (W moved from o_n to the origin)."""
    g, n = inertia.gravity, arm.n
    shape = (3,) + motion.twists.shape
    need, legs, plat = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    for k in range(n):
        need[1:, ..., k, :] = _body_on_platform(inertia.modules[k].platform, motion, k, g)
    need[1:, ..., n - 1, :] += _body_on_platform(inertia.payload, motion, n - 1, g)
    for mod, idx, _ in arm.groups:
        nd, pf = _group_legs(inertia, motion, mod, idx, g)
        legs[1:, ..., idx, :] = nd
        plat[1:, ..., idx, :] = pf
    on = motion.frames.platform2world[..., n - 1, :3, 3]
    need[0, ..., n - 1, :3] = -load[..., :3]
    need[0, ..., n - 1, 3:] = -(load[..., 3:] + cross(on, load[..., :3]))
    return need, legs, plat


def _checked(arm, legs, leg_rates, leg_accels, inertia, load, poses, where):
    """The arguments of :func:`inverse_dynamics` checked and broadcast to one batch shape."""
    legs = arm.check_array(legs, "legs", where, positive=True)
    rates = arm.check_array(leg_rates, "leg_rates", where)
    accels = arm.check_array(leg_accels, "leg_accels", where)
    if not isinstance(inertia, ArmInertia):
        raise ShrmError(f"{where}: inertia must be a shrm.dynamics.ArmInertia, got {type(inertia).__name__}")
    if len(inertia.modules) != arm.n:
        raise ShrmError(f"{where}: inertia has {len(inertia.modules)} modules, the arm {arm.n}")
    load = np.zeros(6) if load is None else as_array(load, "load", where, tail=(6,))
    shapes = dict(legs=legs.shape[:-1], leg_rates=rates.shape[:-1], leg_accels=accels.shape[:-1],
                  load=load.shape[:-1] + (arm.n,))
    if poses is not None:
        poses = arm.check_array(poses, "poses", where)
        shapes["poses"] = poses.shape[:-1]
    full = batch_shape(where, **shapes) + (arm.dof,)
    if poses is None:
        poses = arm.per_module(lambda m, _, r: m.continuation(r)[0], legs, tail=(arm.dof,), legwise_out=True)
    b = lambda x: np.broadcast_to(x, full)
    return b(legs), b(rates), b(accels), np.broadcast_to(load, full[:-2] + (6,)), b(poses)


def _unpadded(arm, x):
    """A per-leg array (..., n, D) with its padding (an arm mixing dofs) made 0: the rows
    [r'; 0] of a module with fewer legs than D (its constraint rows)."""
    return np.where(arm.leg_mask, x, 0.0) if arm.mixed_dof else x


def split_rows(arm, y):
    """(leg forces (..., n, D), constraint forces (..., n, 6 - min dof)) of the six forces per
    module y (..., n, 6) in its Jacobian's row order: module k's first dof_k are its legs', the
    rest its constraint rows'; NaN where a module has fewer (an arm mixing dofs)."""
    if not arm.mixed_dof:
        return y[..., :arm.dof], y[..., arm.dof:]
    dofs = np.array(arm.dofs)
    cols = np.arange(6)
    legs = np.where(cols[:arm.dof] < dofs[:, None], y[..., :arm.dof], np.nan)
    width = 6 - int(dofs.min())
    src = np.minimum(dofs[:, None] + cols[:width], 5)
    cons = np.take_along_axis(y, np.broadcast_to(src, y.shape[:-1] + (width,)), -1)
    return legs, np.where(cols[:width] < 6 - dofs[:, None], cons, np.nan)


def _engine(arm, engine, where):
    """"numba" (the compiled route, :mod:`.compiled`) or "numpy" for ``engine``
    (:func:`shrm.engine.resolve`): "auto" runs numpy for an arm with a type without point rows,
    "numba" then raises."""
    from ..engine import resolve
    from .compiled import supports

    if resolve(engine) == "numpy":
        return "numpy"
    if supports(arm):
        return "numba"
    if engine == "numba":
        raise ShrmError(f"{where}: engine 'numba' needs every module type's point_rows; use engine='numpy'")
    return "numpy"


def inverse_dynamics(arm, legs, leg_rates, leg_accels, inertia, *, load=None, poses=None, engine=None):
    """The leg forces that move an arm along a motion (docs/dynamics.md; the module docstring).

    Parameters
    ----------
    arm : Arm
        The arm (its module objects and twists).
    legs : array-like, shape (..., n, dof)
        Leg lengths (m).  On an arm mixing dofs every per-leg array is (..., n, D), D the
        largest dof, its padding beyond a module's dof ignored (:attr:`~shrm.arm.model.Arm.leg_mask`;
        docs/dynamics.md, "Arms of six-leg modules and arms mixing dofs").
    leg_rates : array-like, shape (..., n, dof)
        Leg rates (m/s).
    leg_accels : array-like, shape (..., n, dof)
        Leg accelerations (m/s^2).
    inertia : ArmInertia
        The bodies' masses (kg) and inertias (kg m^2), the payload and gravity (m/s^2)
        (:mod:`.inertia`).
    load : array-like, shape (..., 6), optional
        The end wrench [F (N); T (N m)] at o_n in m_10 (a config's ``[load]``), as in the
        statics; None: no load.
    poses : array-like, shape (..., n, dof), optional
        The modules' poses at ``legs`` (the types' coordinates: m and rad); None: each module's working
        mode by its type's continuation from its home pose.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`: "numba" the compiled recursion (:mod:`.compiled`; every module type
        gives :meth:`~shrm.modules.base.ModuleType.point_rows`), "numpy" the reference; None,
        "auto": numba when installed and every type gives its point rows.

    Returns
    -------
    InverseDynamics
    """
    where = "inverse_dynamics"
    legs, rates, accels, load, poses = _checked(arm, legs, leg_rates, leg_accels, inertia, load, poses, where)
    route = _engine(arm, engine, where)
    rd, rdd = _unpadded(arm, rates), _unpadded(arm, accels)
    if route == "numba":
        from .compiled import model, parts as compiled_parts

        parts = compiled_parts(arm, model(arm, inertia), poses, rd, rdd, load)
    else:
        parts = _parts_numpy(arm, inertia, poses, rd, rdd, load)
    F, lam = split_rows(arm, parts.sum(0))
    return InverseDynamics(leg_forces=F, constraint_forces=lam, parts=parts, poses=poses,
                           power=np.einsum("...nj,...nj->...", _unpadded(arm, F), rd), engine=route)


def _parts_numpy(arm, inertia, poses, rates, accels, load):
    """The parts (3, ..., n, 6) by numpy (the reference route; the module docstring)."""
    motion = arm_motion(arm, poses, rates, accels)
    need, leg_need, plat = _needed(arm, inertia, motion, load)
    total = np.flip(np.cumsum(np.flip(need + leg_need, -2), -2), -2)
    rhs = plat + leg_need - total                        # = plat - N_p,i - S_(i+1)
    o = motion.frames.platform2world[..., :3, 3]
    Rt = np.swapaxes(motion.frames.base2world[..., :3, :3], -1, -2)
    F, M = rhs[..., :3], rhs[..., 3:] - cross(o, rhs[..., :3])
    X = np.concatenate([np.einsum("...ab,...b->...a", Rt, F), np.einsum("...ab,...b->...a", Rt, M)], -1)
    with np.errstate(over="ignore", invalid="ignore"):
        return np.linalg.solve(np.swapaxes(motion.jacobians, -1, -2), X[..., None])[..., 0]
