"""Module Jacobians with constraint wrenches (paper Eqs. 23-26) and whole-arm velocity (Eqs. 27-30).

Frames, twist ordering and units: :mod:`shrm.conventions`.  Module twists ``[v; omega]`` are
of the platform relative to its base, v at o_i, in m_i0.  End twists are of the terminal
platform, v at o_n, in m_10.  Everything broadcasts over leading batch axes.
"""
from dataclasses import dataclass

import numpy as np

from ..conventions import TWIST_DEG_DEFAULT, skew
from ..errors import SingularityError
from ..modules.ups_ps_rps.jacobian import module_jacobian
from ..numerics.linalg import _solve, jacobian_condition
from .fk import arm_fk

#: default bound on the condition number of J_i beyond which it is called singular
COND_MAX_DEFAULT = 1e10


def _check_cond(J, cond_max, where):
    cond = jacobian_condition(J)
    bad = ~(cond <= cond_max)
    if np.any(bad):
        raise SingularityError(f"{where}: module Jacobian is singular (condition number "
                               f"{np.max(np.where(bad, cond, 0)):.3g} > cond_max = {cond_max:.3g})")
    return cond


def inverse_velocity(L, l, poses, twists):
    """Leg rates (..., 3) m/s from module twists (..., 6) [v_oi; omega_i] in m_i0 (Eq. 23).

    The constraint rows of J_i give the twist's violation of the joint constraints; they are
    returned as the second output (..., 3) and vanish for an admissible twist.
    """
    q = np.einsum("...ij,...j->...i", module_jacobian(L, l, poses), np.asarray(twists, float))
    return q[..., :3], q[..., 3:]


def forward_velocity(L, l, poses, rates, *, cond_max=COND_MAX_DEFAULT, where="module"):
    """Module twists (..., 6) from leg rates (..., 3): J_i [v; omega] = [rates; 0] (Eq. 26).

    Raises :class:`~shrm.errors.SingularityError` when cond(J_i) > cond_max.
    Returns (twists (..., 6), cond (...)).
    """
    J = module_jacobian(L, l, poses)
    cond = _check_cond(J, cond_max, where)
    rhs = np.zeros(J.shape[:-1])
    rhs[..., :3] = rates
    return _solve(J, rhs[..., None])[..., 0], cond


def lever_arms(frames):
    """p_on - p_oi (m_10, m), shape (..., n, 3): from each module's platform centre to o_n."""
    c = frames.centers
    return c[..., -1:, :] - c


def module_to_end(frames):
    """J_Ri (Eq. 30, generalised): maps module i's twist (m_i0, at o_i) to the end twist.

    J_Ri = [[R_i0, -S(p_on - p_oi) R_i0], [0, R_i0]] with R_i0 = R(m_10 <- m_i0); the lever arm
    is the suffix sum sum_(j>i) R_j0 o_j of Eq. (29).  Shape (..., n, 6, 6).
    """
    R = frames.base2world[..., :3, :3]
    p = lever_arms(frames)
    JR = np.zeros(R.shape[:-2] + (6, 6))
    JR[..., :3, :3] = R
    JR[..., 3:, 3:] = R
    JR[..., :3, 3:] = -skew(p) @ R
    return JR


@dataclass(frozen=True)
class ArmVelocity:
    """Velocities of an arm.

    module_twists : (..., n, 6)  [v_oi; omega_i] in m_i0 (m/s, rad/s)
    end_twist : (..., 6)         [v_on; omega_n] in m_10 (m/s, rad/s)
    cond : (..., n)              condition numbers of the J_i
    """

    module_twists: np.ndarray
    end_twist: np.ndarray
    cond: np.ndarray


def arm_velocity(L, l, poses, rates, twist=np.deg2rad(TWIST_DEG_DEFAULT), *, cond_max=COND_MAX_DEFAULT):
    """End velocity of o_n and angular velocity of the terminal platform (Eqs. 27-30), O(n).

    Parameters
    ----------
    L, l : array-like, shape (..., n)
    poses : array-like, shape (..., n, 3)
    rates : array-like, shape (..., n, 3)  leg rates (m/s)
    """
    tw, cond = forward_velocity(L, l, poses, rates, cond_max=cond_max, where="arm")
    frames = arm_fk(poses, twist)
    JR = module_to_end(frames)
    end = np.einsum("...nij,...nj->...i", JR, tw)
    return ArmVelocity(module_twists=tw, end_twist=end, cond=cond)
