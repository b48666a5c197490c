"""The joint centres of an arm of 2-UPS/PS+RPS modules given by their sizes L, l: the
convenience ``arm_geometry(L, l, poses, twist_angle)`` (any arm:
:func:`shrm.arm.geometry.arm_geometry_modules`).  Frames and units: :mod:`.conventions`,
:mod:`shrm.conventions`."""
import numpy as np

from .arm import arm_fk
from ...arm.geometry import ArmGeometry, apply_transforms
from ...conventions import TWIST_DEG_DEFAULT
from .ik import module_points


def arm_geometry(L, l, poses, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT)):
    """Joint centres of the whole arm in m_10 (module points of Eq. 5, frames of Eqs. 19-21).

    Parameters
    ----------
    L, l : array-like, shape (n,) or (..., n)
        Base and platform circumradii of modules 1..n (m).
    poses : array-like, shape (..., n, 3)
        (Z [m], beta [rad], lambda [rad]) of every module in its base frame.
    twist_angle : float
        Angle (rad) between consecutive modules (see :func:`.arm.arm_fk`).

    Returns
    -------
    ArmGeometry
        A_ij and B_ij of the three legs; the passive PS leg from O_i to o_i.
    """
    poses = np.asarray(poses, dtype=float)
    L = np.broadcast_to(np.asarray(L, dtype=float), poses.shape[:-1])
    l = np.broadcast_to(np.asarray(l, dtype=float), poses.shape[:-1])
    frames = arm_fk(poses, twist_angle)
    A, B, _, _ = module_points(L, l, poses)  # m_i0
    T = frames.base2world
    O, o = T[..., :3, 3].copy(), frames.centers.copy()
    return ArmGeometry(base_joints=apply_transforms(T, A), platform_joints=apply_transforms(T, B),
                       base_centers=O, platform_centers=o, base2world=T, platform2world=frames.platform2world,
                       passive_base_joints=O[..., None, :].copy(), passive_platform_joints=o[..., None, :].copy())
