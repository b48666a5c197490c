"""Whole-arm forward kinematics (paper Eqs. 19-21) for any number of modules, O(n).

Frames and units: :mod:`shrm.conventions`.  Module k (0-based position along the arm,
paper index i = k + 1) has base frame m_i0 and platform frame m_i1; every transform here
is expressed in the arm's base frame m_10 and broadcasts over leading batch axes.
"""
from dataclasses import dataclass

import numpy as np

from ..conventions import TWIST_DEG_DEFAULT, platform_rotation, rot_z
from ..engine import kernels


def _prefix_products(T, block=64):
    """Inclusive prefix products T[0] @ T[1] @ ... @ T[k] along axis -3, O(n) work.

    Sequential products inside blocks of ``block`` (batched over the blocks), then a sequential
    pass over the block totals: n + n/block matrix products in about block + n/block numpy calls.
    """
    T = np.asarray(T, dtype=float)
    n = T.shape[-3]
    lead = T.shape[:-3]
    b = max(1, min(block, n))
    m = -(-n // b)
    pad = m * b - n
    if pad:
        eye = np.broadcast_to(np.eye(T.shape[-1]), lead + (pad,) + T.shape[-2:])
        T = np.concatenate([T, eye], axis=-3)
    Tb = T.reshape(lead + (m, b) + T.shape[-2:])
    out = np.empty_like(Tb)
    acc = Tb[..., :, 0, :, :]
    out[..., :, 0, :, :] = acc
    for k in range(1, b):
        acc = acc @ Tb[..., :, k, :, :]
        out[..., :, k, :, :] = acc
    run = out[..., 0, -1, :, :]
    for j in range(1, m):
        out[..., j, :, :, :] = run[..., None, :, :] @ out[..., j, :, :, :]
        run = out[..., j, -1, :, :]
    return out.reshape(lead + (m * b,) + T.shape[-2:])[..., :n, :, :]


def module_transforms(poses):
    """m_i1 -> m_i0 transforms of modules, shape (..., 4, 4), from poses (..., 3)."""
    poses = np.asarray(poses, dtype=float)
    T = np.zeros(poses.shape[:-1] + (4, 4))
    T[..., :3, :3] = platform_rotation(poses[..., 1], poses[..., 2])
    T[..., 2, 3] = poses[..., 0]
    T[..., 3, 3] = 1.0
    return T


def twist_angles(n, twist=np.deg2rad(TWIST_DEG_DEFAULT)):
    """Rz angles (rad) of m_i0 relative to m_(i-1)1 for i = 1..n (Eq. 19); the first is 0."""
    i = np.arange(1, n + 1)
    a = twist * (-1.0) ** i
    a[0] = 0.0
    return a


@dataclass(frozen=True)
class ArmFrames:
    """Frames of every module in the arm's base frame m_10.

    base2world : (..., n, 4, 4)      m_i0 -> m_10
    platform2world : (..., n, 4, 4)  m_i1 -> m_10
    """

    base2world: np.ndarray
    platform2world: np.ndarray

    @property
    def end_position(self):
        """o_n in m_10 (m), shape (..., 3)."""
        return self.platform2world[..., -1, :3, 3]

    @property
    def end_rotation(self):
        """R(m_10 <- m_n1), shape (..., 3, 3) (Eq. 21)."""
        return self.platform2world[..., -1, :3, :3]

    @property
    def centers(self):
        """o_i of every module in m_10 (m), shape (..., n, 3) (Eq. 20)."""
        return self.platform2world[..., :3, 3]


def arm_fk(poses, twist=np.deg2rad(TWIST_DEG_DEFAULT)):
    """Forward kinematics of the whole arm from module poses (Eqs. 19-21).

    Parameters
    ----------
    poses : array-like, shape (..., n, 3)
        (Z, beta, lambda) of modules 1..n, each in its own base frame.
    twist : float
        Angle (rad) between consecutive modules; module i >= 2 is Rz(twist*(-1)**i) from
        module i-1's platform.

    Returns
    -------
    ArmFrames
    """
    poses = np.asarray(poses, dtype=float)
    if poses.ndim < 2 or poses.shape[-1] != 3:
        raise ValueError(f"poses must have shape (..., n, 3), got {poses.shape}")
    n = poses.shape[-2]
    kern = kernels()
    if kern is not None:  # compiled sequential product (shrm._kernels.arm_frames), O(n)
        ang = twist_angles(n, twist)
        flat = np.ascontiguousarray(poses).reshape(-1, n, 3)
        B = np.empty(flat.shape[:2] + (4, 4))
        P = np.empty_like(B)
        kern.arm_frames(flat, np.cos(ang), np.sin(ang), B, P)
        shape = poses.shape[:-1] + (4, 4)
        return ArmFrames(base2world=B.reshape(shape), platform2world=P.reshape(shape))
    M = module_transforms(poses)  # m_i1 -> m_i0
    Tw = np.zeros((n, 4, 4))
    Tw[:, :3, :3] = rot_z(twist_angles(n, twist))
    Tw[:, 3, 3] = 1.0
    # step k: m_k0 -> m_(k-1)1 (twist) then m_k1 -> m_k0 (module)
    steps = Tw @ M
    P = _prefix_products(steps)  # m_k1 -> m_10
    # base frames: P_(k-1) @ Tw_k  (m_k0 -> m_10)
    B = np.empty_like(P)
    B[..., 0, :, :] = Tw[0]
    B[..., 1:, :, :] = P[..., :-1, :, :] @ Tw[1:]
    return ArmFrames(base2world=B, platform2world=P)
