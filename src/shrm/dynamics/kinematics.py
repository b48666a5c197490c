"""The motion of every module and body of an arm from its legs' lengths, rates and accelerations
(docs/dynamics.md, Accelerations), O(n) and batched over leading axes.

Module i's twist relative to its base, t_i = [v_oi; omega_i] (m_i0), solves J_i t_i = [r'; 0]
(:meth:`~shrm.modules.base.ModuleType.jacobian`), its derivative in m_i0 solves
J_i t_i' = [r''; 0] - (d/dt J_i) t_i (:meth:`~shrm.modules.base.ModuleType.jacobian_rate`).  The
absolute motion of each platform (m_10) is the chain's prefix sum (the base of module i + 1 is
fixed to platform i, same origin):

    omega_p,i = omega_b,i + R_i0 omega_i          alpha_p,i = alpha_b,i + R_i0 omega_i' + omega_b,i x R_i0 omega_i
    a_oi = a_Oi + alpha_b,i x d_i + omega_b,i x (omega_b,i x d_i) + 2 omega_b,i x R_i0 v_i + R_i0 v_i'

with d_i = o_i - O_i (m_10), so every sum is a cumulative sum over the modules.
"""
from dataclasses import dataclass

import numpy as np

from ..arm.fk import arm_fk_modules
from ..errors import ShrmError


def cross(a, b):
    """a x b over the last axis (3,), broadcast: np.cross without its axis handling (5x faster
    on the small arrays of the recursion)."""
    a1, a2, a3 = a[..., 0], a[..., 1], a[..., 2]
    b1, b2, b3 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1], -1)


@dataclass(frozen=True)
class ArmMotion:
    """The motion of an arm of n modules at one state (every array batched over (...)).

    poses : (..., n, dof)                the modules' poses
    frames : ArmFrames                   the modules' frames (m_10)
    jacobians : (..., n, 6, 6)           the modules' Jacobians (m_i0)
    twists, accels : (..., n, 6)         t_i and t_i' relative to the base, in m_i0
                                         (m/s, rad/s; m/s^2, rad/s^2)
    base_omega, base_alpha : (..., n, 3) absolute angular velocity, acceleration of m_i0 (m_10)
    base_vel, base_acc : (..., n, 3)     absolute velocity, acceleration of O_i (m_10)
    omega, alpha, vel, acc : (..., n, 3) the same of the platform m_i1 and its centre o_i
    """

    poses: np.ndarray
    frames: object
    jacobians: np.ndarray
    twists: np.ndarray
    accels: np.ndarray
    base_omega: np.ndarray
    base_alpha: np.ndarray
    base_vel: np.ndarray
    base_acc: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray
    vel: np.ndarray
    acc: np.ndarray

    def point(self, x, w, q, idx=slice(None)):
        """Absolute velocity and acceleration (m_10) of points of the modules idx at x (..., k, 3)
        from O_i (m_10) moving relative to m_i0 with velocity w and acceleration q (..., k, 3)
        (m_10 components)."""
        wb, ab = self.base_omega[..., idx, :], self.base_alpha[..., idx, :]
        v = self.base_vel[..., idx, :] + cross(wb, x) + w
        a = self.base_acc[..., idx, :] + cross(ab, x) + cross(wb, cross(wb, x)) + 2.0 * cross(wb, w) + q
        return v, a


def _solve6(J, rhs):
    return np.linalg.solve(J, rhs[..., None])[..., 0]


def _padded(x, width=6):
    out = np.zeros(x.shape[:-1] + (width,))
    out[..., :x.shape[-1]] = x
    return out


def _exclusive(inc, step):
    """The prefix sums before each module: inclusive sums ``inc`` less each module's ``step``."""
    return inc - step


def arm_motion(arm, poses, rates, accels):
    """:class:`ArmMotion` of ``arm`` at poses, leg rates and leg accelerations (..., n, dof)
    (the types' coordinates; m/s; m/s^2; on an arm mixing dofs the padding of rates and
    accelerations is read as 0, the rows [r'; 0] of a module's constraint rows)."""
    frames = arm_fk_modules(arm, poses, engine="numpy")
    J = arm.jacobians(poses, engine="numpy")
    rates, accels = (np.where(arm.leg_mask, x, 0.0) if arm.mixed_dof else x for x in (rates, accels))
    tw = _solve6(J, _padded(rates))
    try:
        rate_term = arm.per_module(lambda m, _, p, t: m.jacobian_rate(p, t), poses, tw, tail=(6,),
                                   legwise=(True, False))
    except NotImplementedError as e:
        raise ShrmError(f"inverse_dynamics: {e}") from None
    ac = _solve6(J, _padded(accels) - rate_term)
    Rb = frames.base2world[..., :3, :3]
    rot = lambda x: np.einsum("...ab,...b->...a", Rb, x)
    v, w, a, al = rot(tw[..., :3]), rot(tw[..., 3:]), rot(ac[..., :3]), rot(ac[..., 3:])
    om = np.cumsum(w, axis=-2)
    wb = _exclusive(om, w)
    step = al + cross(wb, w)
    alp = np.cumsum(step, axis=-2)
    ab = _exclusive(alp, step)
    d = frames.platform2world[..., :3, 3] - frames.base2world[..., :3, 3]
    step = cross(wb, d) + v
    vel = np.cumsum(step, axis=-2)
    vb = _exclusive(vel, step)
    step = cross(ab, d) + cross(wb, cross(wb, d)) + 2.0 * cross(wb, v) + a
    acc = np.cumsum(step, axis=-2)
    return ArmMotion(poses=poses, frames=frames, jacobians=J, twists=tw, accels=ac, base_omega=wb, base_alpha=ab, base_vel=vb,
                     base_acc=_exclusive(acc, step), omega=om, alpha=alp, vel=vel, acc=acc)
