"""Joint centres of every module of an arm in the arm's base frame m_10 (for drawing).

Frames and units: :mod:`shrm.conventions`.  Module k (0-based) has base frame m_(k+1)0 with
origin O_(k+1) (the base centre) and platform frame m_(k+1)1 with origin o_(k+1).  Legs 1 and
3 (A_1-B_1, A_3-B_3) are UPS, leg 2 (A_2-B_2) is RPS, the passive PS leg runs O_i-o_i.
Everything broadcasts over leading batch axes (``...``), e.g. the frames of an animation.
"""
from dataclasses import dataclass

import numpy as np

from ..arm.fk import arm_fk
from ..conventions import TWIST_DEG_DEFAULT
from ..modules.ups_ps_rps.ik import module_points

#: leg index j (0-based) -> joint type; the PS leg is drawn separately (O_i -> o_i)
LEG_TYPES = ("UPS", "RPS", "UPS")


def _apply(T, p):
    """Apply homogeneous transforms T (..., 4, 4) to points p (..., k, 3)."""
    return np.einsum("...ab,...kb->...ka", T[..., :3, :3], p) + T[..., None, :3, 3]


@dataclass(frozen=True)
class ArmGeometry:
    """Drawing geometry of an arm, every point in m_10 (m).

    base_joints : (..., n, 3, 3)      A_ij (rows j = 1..3)
    platform_joints : (..., n, 3, 3)  B_ij
    base_centers : (..., n, 3)        O_i, the origin of m_i0
    platform_centers : (..., n, 3)    o_i, the origin of m_i1
    base2world, platform2world : (..., n, 4, 4)   m_i0 -> m_10 and m_i1 -> m_10
    """

    base_joints: np.ndarray
    platform_joints: np.ndarray
    base_centers: np.ndarray
    platform_centers: np.ndarray
    base2world: np.ndarray
    platform2world: np.ndarray

    @property
    def leg_lengths(self):
        """|B_ij - A_ij| (m), shape (..., n, 3)."""
        return np.linalg.norm(self.platform_joints - self.base_joints, axis=-1)

    @property
    def points(self):
        """Every drawn point, shape (..., n * 8, 3): for axis limits."""
        p = np.concatenate([self.base_joints, self.platform_joints, self.base_centers[..., None, :],
                            self.platform_centers[..., None, :]], axis=-2)
        return p.reshape(p.shape[:-3] + (-1, 3))


def module_geometry(L, l, poses):
    """Geometry of single modules in their own base frame m_i0 (for the assembly-mode figure).

    L, l : array-like, shape (...,)  circumradii (m); poses : array-like, shape (..., 3).
    Returns an :class:`ArmGeometry` with n = 1 (arrays (..., 1, ...)), base frame = identity.
    """
    A, B, o, R = module_points(L, l, poses)
    shape = o.shape[:-1]
    T0 = np.broadcast_to(np.eye(4), shape + (4, 4)).copy()
    T1 = T0.copy()
    T1[..., :3, :3] = R
    T1[..., :3, 3] = o
    return ArmGeometry(base_joints=A[..., None, :, :], platform_joints=B[..., None, :, :],
                       base_centers=np.zeros(shape + (1, 3)), platform_centers=o[..., None, :],
                       base2world=T0[..., None, :, :], platform2world=T1[..., None, :, :])


def arm_geometry(L, l, poses, twist=np.deg2rad(TWIST_DEG_DEFAULT)):
    """Joint centres of the whole arm in m_10 (module points of Eq. 5, frames of Eqs. 19-21).

    Parameters
    ----------
    L, l : array-like, shape (n,) or (..., n)
        Base and platform circumradii of modules 1..n (m).
    poses : array-like, shape (..., n, 3)
        (Z [m], beta [rad], lambda [rad]) of every module in its base frame.
    twist : float
        Angle (rad) between consecutive modules (see :func:`shrm.arm.arm_fk`).

    Returns
    -------
    ArmGeometry
    """
    poses = np.asarray(poses, dtype=float)
    L = np.broadcast_to(np.asarray(L, dtype=float), poses.shape[:-1])
    l = np.broadcast_to(np.asarray(l, dtype=float), poses.shape[:-1])
    frames = arm_fk(poses, twist)
    A, B, _, _ = module_points(L, l, poses)  # m_i0
    T = frames.base2world
    return ArmGeometry(base_joints=_apply(T, A), platform_joints=_apply(T, B),
                       base_centers=T[..., :3, 3].copy(), platform_centers=frames.centers.copy(),
                       base2world=T, platform2world=frames.platform2world)
