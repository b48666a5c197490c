"""The platform frame of a 2-UPS/PS+RPS module from its pose (paper Eq. 4d, alpha = 0).

Pose (Z, beta, lambda): o_i = (0, 0, Z) in m_i0 and R(m_i0 <- m_i1) = Rx(beta) Ry(lambda)
(:mod:`shrm.conventions`).  The compiled arm frames (:func:`shrm.modules.ups_ps_rps._kernels.frames.arm_frames`)
compute the same transform inline.
"""
import numpy as np

from .conventions import platform_rotation


def module_transforms(poses):
    """m_i1 -> m_i0 transforms of modules.

    Parameters
    ----------
    poses : array-like, shape (..., 3)
        (Z [m], beta [rad], lambda [rad]).

    Returns
    -------
    ndarray, shape (..., 4, 4)
        Homogeneous transforms (rotation 1, translation m).
    """
    poses = np.asarray(poses, dtype=float)
    T = np.zeros(poses.shape[:-1] + (4, 4))
    T[..., :3, :3] = platform_rotation(poses[..., 1], poses[..., 2])
    T[..., 2, 3] = poses[..., 0]
    T[..., 3, 3] = 1.0
    return T
