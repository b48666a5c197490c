"""Joint centres and frames of every module of an arm, in the arm's base frame m_10.

One class for every user (drawing, verification models), two constructors: the batched
:func:`arm_geometry` here, from :func:`shrm.arm.fk.arm_fk`, and the independent plain loop of
:func:`shrm.verify.geometry.independent_arm_geometry`, which shares nothing with arm_fk but
the conventions (so that the verification engines do not check shrm against itself).

Frames and units: :mod:`shrm.conventions`.  Module k (0-based) has base frame m_(k+1)0 with
origin O_(k+1) (the base centre) and platform frame m_(k+1)1 with origin o_(k+1).
"""
from dataclasses import dataclass, fields

import numpy as np

from ..conventions import TWIST_DEG_DEFAULT
from ..modules.ups_ps_rps.ik import module_points
from .fk import arm_fk


@dataclass(frozen=True)
class ArmGeometry:
    """Frames and joint centres of an n-module arm, every point in m_10 (m).

    base_joints : (..., n, 3, 3)      A_ij (rows j = 1..3)
    platform_joints : (..., n, 3, 3)  B_ij
    base_centers : (..., n, 3)        O_i, the origin of m_i0 (equal to o_(i-1) for i >= 2)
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
    def n(self):
        """Number of modules."""
        return self.base_centers.shape[-2]

    @property
    def leg_lengths(self):
        """|B_ij - A_ij| (m), shape (..., n, 3)."""
        return np.linalg.norm(self.platform_joints - self.base_joints, axis=-1)

    @property
    def points(self):
        """Every joint centre and frame origin, shape (..., n * 8, 3): for axis limits."""
        p = np.concatenate([self.base_joints, self.platform_joints, self.base_centers[..., None, :],
                            self.platform_centers[..., None, :]], axis=-2)
        return p.reshape(p.shape[:-3] + (-1, 3))

    def __getitem__(self, index):
        """The geometry of the batch entry ``index`` (an index into the leading batch axes)."""
        return ArmGeometry(**{f.name: getattr(self, f.name)[index] for f in fields(self)})


def _apply(T, p):
    """Apply homogeneous transforms T (..., 4, 4) to points p (..., k, 3)."""
    return np.einsum("...ab,...kb->...ka", T[..., :3, :3], p) + T[..., None, :3, 3]


def arm_geometry(L, l, poses, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT)):
    """Joint centres of the whole arm in m_10 (module points of Eq. 5, frames of Eqs. 19-21).

    Parameters
    ----------
    L, l : array-like, shape (n,) or (..., n)
        Base and platform circumradii of modules 1..n (m).
    poses : array-like, shape (..., n, 3)
        (Z [m], beta [rad], lambda [rad]) of every module in its base frame.
    twist_angle : float
        Angle (rad) between consecutive modules (see :func:`shrm.arm.fk.arm_fk`).

    Returns
    -------
    ArmGeometry
    """
    poses = np.asarray(poses, dtype=float)
    L = np.broadcast_to(np.asarray(L, dtype=float), poses.shape[:-1])
    l = np.broadcast_to(np.asarray(l, dtype=float), poses.shape[:-1])
    frames = arm_fk(poses, twist_angle)
    A, B, _, _ = module_points(L, l, poses)  # m_i0
    T = frames.base2world
    return ArmGeometry(base_joints=_apply(T, A), platform_joints=_apply(T, B),
                       base_centers=T[..., :3, 3].copy(), platform_centers=frames.centers.copy(),
                       base2world=T, platform2world=frames.platform2world)
