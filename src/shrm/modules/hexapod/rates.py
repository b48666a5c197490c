"""6-UPS hexapod rows for the dynamics: the Jacobian's point rows and their time derivative
(:meth:`shrm.modules.base.ModuleType.point_rows`, :meth:`~shrm.modules.base.ModuleType.jacobian_rate`).

Every row of the hexapod's Jacobian (:func:`.jacobian.module_jacobian`) is a leg row
[e_j^T, (d_j x e_j)^T] (m_i0): the unit vector e_j of leg j from its base joint a_j (fixed in
m_i0) to its platform joint B_j = o_i + d_j, d_j = R b_j (the arm, fixed to the platform), length
r_j = |B_j - a_j|.  Its velocity-product term is the leg row's of :mod:`shrm.modules.rates`:

    (d/dt row_j) . t = (|v_Bj|^2 - (e_j . v_Bj)^2) / r_j + e_j . (omega x (omega x d_j)),
    v_Bj = v + omega x d_j

(docs/dynamics.md, Accelerations).  A hexapod has no constraint row.
"""
import numpy as np

from ..rates import leg_row_rates
from .geometry import rotation


def _legs(base, platform, poses):
    """(arms d_j = R b_j, leg vectors B_j - a_j) (..., 6, 3) (m, m_i0) at poses (..., 6)."""
    poses = np.asarray(poses, float)
    arms = np.einsum("...ab,...jb->...ja", rotation(poses), np.asarray(platform, float))
    return arms, arms + poses[..., None, :3] - np.asarray(base, float)


def module_jacobian_rate(base, platform, poses, twists):
    """(d/dt J) t (..., 6) (m/s^2) of the six leg rows at poses (..., 6) moving with module
    twists t (..., 6) ([v_oi; omega_i], m_i0, m/s and rad/s), joints base, platform (..., 6, 3) (m)."""
    arms, legs = _legs(base, platform, poses)
    return leg_row_rates(legs, arms, twists)


def module_point_rows(base, platform, poses):
    """The six leg rows as point rows at poses (..., 6): normals e_j (..., 6, 3) (unit, m_i0),
    arms d_j = R b_j (..., 6, 3) (m, m_i0) and inverse lengths 1/r_j (..., 6) (1/m)."""
    arms, legs = _legs(base, platform, poses)
    r = np.linalg.norm(legs, axis=-1)
    return legs / r[..., None], arms, 1.0 / r
