"""The arm's body for clearance: capsules around its legs, discs around its platforms.

Every leg of every module (:meth:`shrm.modules.base.ModuleType.legs_layout`, actuated and
passive) is the segment from its base joint's centre (fixed in m_i0) to its platform joint's
centre (fixed in m_i1), swept by a ball of the module's ``leg_radius``; every platform is the
disc of ``platform_radius`` about its frame's origin o_i in its frame's x-y plane.  Radii
(m, >= 0) come from the config (``leg_radius``, ``platform_radius``, arm-wide or per module) or
are given.  Bodies are numbered: 0 the arm's base (fixed), k + 1 module k's platform (0-based k),
so a leg of module k runs from body k to body k + 1.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError


def _radii(value, n, name):
    """A radius (m, >= 0, finite) per module (n,) from a number or a sequence of n."""
    r = np.broadcast_to(np.asarray(value, float), (n,)) if np.ndim(value) == 0 else np.asarray(value, float)
    if r.shape != (n,) or not np.all(np.isfinite(r)) or np.any(r < 0):
        raise ShrmError(f"ArmBody: {name} must be a number >= 0 (m) or one per module ({n}), got {value!r}")
    return np.array(r, float)


@dataclass(frozen=True)
class ArmBody:
    """The covering of an :class:`~shrm.arm.model.Arm` (module docstring).

    arm : Arm
    leg_radius, platform_radius : float or (n,)   m, >= 0
    """

    arm: object
    leg_radius: object = 0.0
    platform_radius: object = 0.0

    def __post_init__(self):
        n = self.arm.n
        object.__setattr__(self, "leg_radius", _radii(self.leg_radius, n, "leg_radius"))
        object.__setattr__(self, "platform_radius", _radii(self.platform_radius, n, "platform_radius"))
        A, B, owner = [], [], []
        for k, m in enumerate(self.arm.modules):
            for leg in m.legs_layout():
                A.append(np.asarray(leg.base, float))
                B.append(np.asarray(leg.platform, float))
                owner.append(k)
        object.__setattr__(self, "_legs", (np.array(A), np.array(B), np.array(owner)))

    @classmethod
    def from_config(cls, cfg, arm=None):
        """The body of a config's arm (:class:`~shrm.io.config.ArmConfig`): each module's
        ``leg_radius`` and ``platform_radius`` (0 where not given)."""
        from ..arm.model import Arm

        arm = Arm.from_config(cfg) if arm is None else arm
        lr = [m.leg_radius or 0.0 for m in cfg.modules]
        pr = [m.platform_radius or 0.0 for m in cfg.modules]
        return cls(arm, lr, pr)

    @property
    def leg_owner(self):
        """(S,) int: the module (0-based) of each leg segment."""
        return self._legs[2]

    def segments(self, frames):
        """Leg segments at the arm's frames (:class:`~shrm.arm.fk.ArmFrames` of one pose):
        ends a, b (S, 3) (m, m_10), radii (S,), bodies (S, 2) of the ends."""
        A, B, k = self._legs
        Tb, Tp = frames.base2world[k], frames.platform2world[k]
        a = np.einsum("sij,sj->si", Tb[:, :3, :3], A) + Tb[:, :3, 3]
        b = np.einsum("sij,sj->si", Tp[:, :3, :3], B) + Tp[:, :3, 3]
        return a, b, self.leg_radius[k], np.stack([k, k + 1], -1)

    def discs(self, frames):
        """Platform discs: centres, unit normals, in-plane axes e1, e2 (n, 3) (m_10), radii (n,),
        bodies (n,); only modules whose platform_radius > 0."""
        k = np.flatnonzero(self.platform_radius > 0)
        T = frames.platform2world[k]
        return T[:, :3, 3], T[:, :3, 2], T[:, :3, 0], T[:, :3, 1], self.platform_radius[k], k + 1


def module_twists(arm, poses, frames):
    """Each module's twist per unit leg rate in m_10: linear velocity of o_i, V (n, 3, dof), and
    angular velocity, W (n, 3, dof), from the module Jacobian's rows ([r'; 0] = J t, t =
    [v_oi; omega_i] in m_i0, :meth:`~shrm.modules.base.ModuleType.jacobian`); zero in the
    padding of an arm mixing dofs (:attr:`shrm.Arm.leg_mask`: a module of 3 legs has no 4th)."""
    n, dof = arm.n, arm.dof
    J = np.asarray(arm.jacobians(poses), float)
    rhs = np.zeros((n, 6, dof))
    rhs[:, np.arange(dof), np.arange(dof)] = arm.leg_mask
    t = np.linalg.solve(J, rhs)                        # (n, 6, dof) in m_i0
    Rb = frames.base2world[:, :3, :3]
    return np.einsum("nij,njd->nid", Rb, t[:, :3]), np.einsum("nij,njd->nid", Rb, t[:, 3:])


def point_jacobian(x, body, twists, frames):
    """d x / d legs (P, 3, n, dof) of points x (P, 3) (m_10) fixed to bodies (P,) (module
    docstring): module j moves the bodies above it, with v(x) = v_oj + omega_j x (x - o_j)."""
    V, W = twists
    o = frames.platform2world[:, :3, 3]                # (n, 3)
    r = x[:, None, :] - o[None]                        # (P, n, 3)
    vel = V[None] + np.cross(W[None], r[..., None], axisa=-2, axisb=-2, axisc=-2)  # (P, n, 3, dof)
    moves = np.arange(len(o))[None, :] < np.asarray(body)[:, None]                # (P, n)
    return np.moveaxis(np.where(moves[..., None, None], vel, 0.0), 2, 1)
