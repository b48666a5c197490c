"""Joint centres of the whole arm in the base frame m_10, for the verification models.

Built here module by module straight from the geometry of :mod:`shrm.conventions`
(Eqs. 2, 4, 19), with a plain loop, so the engines' models do not share shrm's arm
kinematics (:func:`shrm.arm_fk`, a prefix product) beyond the conventions themselves.
"""
from dataclasses import dataclass

import numpy as np

from ..conventions import base_points, module_twist_angle, platform_points, platform_rotation, rot_z


@dataclass(frozen=True)
class ArmGeometry:
    """Frames and joint centres of an n-module arm, all in m_10 (m).

    base_rotation : (n, 3, 3)      R(m_10 <- m_i0)
    base_origin : (n, 3)           O_i (equal to o_(i-1) for i >= 2)
    platform_rotation : (n, 3, 3)  R(m_10 <- m_i1)
    platform_origin : (n, 3)       o_i
    A : (n, 3, 3)                  base joints A_ij (rows j = 1..3)
    B : (n, 3, 3)                  platform joints B_ij
    """

    base_rotation: np.ndarray
    base_origin: np.ndarray
    platform_rotation: np.ndarray
    platform_origin: np.ndarray
    A: np.ndarray
    B: np.ndarray

    @property
    def n(self):
        return self.A.shape[0]


def arm_geometry(L, l, poses, twist):
    """Chain the modules (Eq. 19) and place every joint centre in m_10.

    Parameters
    ----------
    L, l : array-like, shape (n,)    circumradii (m)
    poses : array-like, shape (n, 3) (Z, beta, lambda) of each module in its own base frame
    twist : float                    angle (rad) between consecutive modules

    Returns
    -------
    ArmGeometry
    """
    L, l, poses = (np.asarray(x, float) for x in (L, l, poses))
    n = poses.shape[0]
    R0, O = np.zeros((n, 3, 3)), np.zeros((n, 3))
    R1, o = np.zeros((n, 3, 3)), np.zeros((n, 3))
    A, B = np.zeros((n, 3, 3)), np.zeros((n, 3, 3))
    Rb, pb = np.eye(3), np.zeros(3)
    for k in range(n):
        if k > 0:
            Rb = R1[k - 1] @ rot_z(module_twist_angle(k + 1, twist))
            pb = o[k - 1]
        Z, beta, lam = poses[k]
        R0[k], O[k] = Rb, pb
        R1[k] = Rb @ platform_rotation(beta, lam)
        o[k] = pb + Rb @ np.array([0.0, 0.0, Z])
        A[k] = pb + base_points(L[k]) @ Rb.T
        B[k] = o[k] + platform_points(l[k]) @ R1[k].T
    return ArmGeometry(base_rotation=R0, base_origin=O, platform_rotation=R1, platform_origin=o, A=A, B=B)
