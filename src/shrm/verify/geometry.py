"""Joint centres of the whole arm in the base frame m_10, for the verification models.

Built here module by module from each module type's own geometry -- its legs
(:meth:`~shrm.modules.base.ModuleType.legs_layout`) and its platform transform
(:meth:`~shrm.modules.base.ModuleType.transform`) -- chained with the twist angles (Eq. 19) by a
plain loop, so the engines' models do not share shrm's arm kinematics (:func:`shrm.arm_fk`, a
prefix product) beyond the conventions and the types' geometry.
"""
from dataclasses import dataclass

import numpy as np

from ..conventions import rot_z


@dataclass(frozen=True)
class ArmJoints:
    """Frames and leg joint centres of an n-module arm, every point in m_10 (m), no batch axes.

    base2world, platform2world : (n, 4, 4)   m_i0 -> m_10 and m_i1 -> m_10
    layouts : tuple of n tuples of LegLayout  each module's legs (its type's legs_layout)
    base_joints, platform_joints : tuple of n arrays (m_i, 3)   each leg's base and platform
                                   joint centre, in the order of the module's layout
    """

    base2world: np.ndarray
    platform2world: np.ndarray
    layouts: tuple
    base_joints: tuple
    platform_joints: tuple

    @property
    def n(self):
        """Number of modules."""
        return self.base2world.shape[0]

    @property
    def base_centers(self):
        """O_i, the origins of m_i0, shape (n, 3) (m)."""
        return self.base2world[:, :3, 3]

    @property
    def platform_centers(self):
        """o_i, the origins of m_i1, shape (n, 3) (m)."""
        return self.platform2world[:, :3, 3]


def _transform(R, p):
    """Homogeneous transform (4, 4) of rotation R (3, 3) and translation p (3,)."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _points(layout, side):
    """The layout's base (side "base") or platform points as an array (m, 3) (m)."""
    return np.array([np.asarray(getattr(leg, side), float) for leg in layout]).reshape(-1, 3)


def independent_arm_geometry(arm, poses):
    """Chain the modules (Eq. 19) one by one and place every joint centre in m_10.

    Parameters
    ----------
    arm : Arm
        Its modules (types with ``legs_layout`` and ``transform``) and twist angles (rad).
    poses : array-like, shape (n, dof)
        Each module's pose in its own base frame (its type's coordinates, m and rad).

    Returns
    -------
    ArmJoints
    """
    poses = np.asarray(poses, float)
    n = poses.shape[0]
    T0, T1 = np.zeros((n, 4, 4)), np.zeros((n, 4, 4))
    layouts, A, B = [], [], []
    Rb, pb = np.eye(3), np.zeros(3)
    for k, module in enumerate(arm.modules):
        if k > 0:
            Rb = T1[k - 1, :3, :3] @ rot_z(arm.twist_angles[k])
            pb = T1[k - 1, :3, 3]
        Tm = np.asarray(module.transform(poses[k]), float)   # m_i1 -> m_i0
        R1 = Rb @ Tm[:3, :3]
        o = pb + Rb @ Tm[:3, 3]
        T0[k], T1[k] = _transform(Rb, pb), _transform(R1, o)
        layout = tuple(module.legs_layout())
        layouts.append(layout)
        A.append(pb + _points(layout, "base") @ Rb.T)
        B.append(o + _points(layout, "platform") @ R1.T)
    return ArmJoints(base2world=T0, platform2world=T1, layouts=tuple(layouts), base_joints=tuple(A),
                     platform_joints=tuple(B))
