"""Joint centres of the whole arm in the base frame m_10, for the verification models.

Built here module by module straight from the geometry of :mod:`shrm.conventions`
(Eqs. 2, 4, 19), with a plain loop, so the engines' models do not share shrm's arm
kinematics (:func:`shrm.arm_fk`, a prefix product) beyond the conventions themselves.  The
result is the same :class:`~shrm.arm.geometry.ArmGeometry` that
:func:`shrm.arm.geometry.arm_geometry` builds from arm_fk.
"""
import numpy as np

from ..arm.geometry import ArmGeometry
from ..conventions import base_points, module_twist_angle, platform_points, platform_rotation, rot_z


def _transform(R, p):
    """Homogeneous transform (4, 4) of rotation R (3, 3) and translation p (3,)."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def independent_arm_geometry(L, l, poses, twist_angle):
    """Chain the modules (Eq. 19) one by one and place every joint centre in m_10.

    Parameters
    ----------
    L, l : array-like, shape (n,)    circumradii (m)
    poses : array-like, shape (n, 3) (Z [m], beta [rad], lambda [rad]) of each module in its
                                     own base frame
    twist_angle : float              angle (rad) between consecutive modules

    Returns
    -------
    ArmGeometry
        Without batch axes.
    """
    L, l, poses = (np.asarray(x, float) for x in (L, l, poses))
    n = poses.shape[0]
    T0, T1 = np.zeros((n, 4, 4)), np.zeros((n, 4, 4))
    A, B = np.zeros((n, 3, 3)), np.zeros((n, 3, 3))
    Rb, pb = np.eye(3), np.zeros(3)
    for k in range(n):
        if k > 0:
            Rb = T1[k - 1, :3, :3] @ rot_z(module_twist_angle(k + 1, twist_angle))
            pb = T1[k - 1, :3, 3]
        Z, beta, lam = poses[k]
        R1 = Rb @ platform_rotation(beta, lam)
        o = pb + Rb @ np.array([0.0, 0.0, Z])
        T0[k], T1[k] = _transform(Rb, pb), _transform(R1, o)
        A[k] = pb + base_points(L[k]) @ Rb.T
        B[k] = o + platform_points(l[k]) @ R1.T
    return ArmGeometry(base_joints=A, platform_joints=B, base_centers=T0[:, :3, 3].copy(),
                       platform_centers=T1[:, :3, 3].copy(), base2world=T0, platform2world=T1)
