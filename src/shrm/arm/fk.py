"""Whole-arm forward kinematics (paper Eqs. 19-21) for any number of modules, O(n).

Frames and units: :mod:`shrm.conventions`.  Module k (0-based position along the arm,
paper index i = k + 1) has base frame m_i0 and platform frame m_i1; every transform here
is expressed in the arm's base frame m_10 and broadcasts over leading batch axes.

Two entries, one product: :func:`arm_fk` (poses of 2-UPS/PS+RPS modules and the paper's
alternating twist) and :func:`arm_fk_modules` (an :class:`~shrm.arm.model.Arm` of any module
types and twist angles).
"""
from dataclasses import dataclass

import numpy as np

from ..argcheck import as_arm_array, as_scalar
from ..conventions import TWIST_DEG_DEFAULT, rot_z
from ..engine import kernels, resolve
from ..errors import ShrmError
from ..modules.ups_ps_rps.transform import module_transforms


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


def twist_angles(n, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT)):
    """Rz angles of m_i0 relative to m_(i-1)1 for i = 1..n of the paper's arm (Eq. 19).

    Parameters
    ----------
    n : int
        Number of modules, >= 1.
    twist_angle : float
        Angle (rad) between consecutive modules: module i >= 2 is turned twist_angle (-1)**i.

    Returns
    -------
    ndarray, shape (n,)
        Angles (rad); the first is 0.
    """
    twist_angle = as_scalar(twist_angle, "twist_angle", "twist_angles")
    if n < 1:
        raise ShrmError("twist_angles: an arm needs at least one module")
    i = np.arange(1, n + 1)
    a = twist_angle * (-1.0) ** i
    a[0] = 0.0
    return a


@dataclass(frozen=True)
class ArmFrames:
    """Frames of every module in the arm's base frame m_10.

    base2world : (..., n, 4, 4)      m_i0 -> m_10
    platform2world : (..., n, 4, 4)  m_i1 -> m_10
    engine : str                     the engine that made them, "numba" or "numpy"
    """

    base2world: np.ndarray
    platform2world: np.ndarray
    engine: str = "numpy"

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


def arm_fk(poses, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), *, engine=None):
    """Forward kinematics of an arm of 2-UPS/PS+RPS modules from their poses (Eqs. 19-21).

    Parameters
    ----------
    poses : array-like, shape (..., n, 3)
        (Z [m], beta [rad], lambda [rad]) of modules 1..n, each in its own base frame; n >= 1.
        Finite, or NaN for a missing pose (its frames and those after it are NaN).
    twist_angle : float
        Angle (rad) between consecutive modules; module i >= 2 is Rz(twist_angle*(-1)**i) from
        module i-1's platform.  Other twist angles, other module types: :func:`arm_fk_modules`.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine` (None: the current default).

    Returns
    -------
    ArmFrames
    """
    poses = as_arm_array(poses, "poses", "arm_fk", 3, finite=False)
    if np.isinf(poses).any():
        raise ShrmError(f"arm_fk: poses must be finite (or NaN: no pose, NaN frames); "
                        f"row {tuple(int(i) for i in np.argwhere(np.isinf(poses))[0][:-1])} holds an infinity")
    twist_angle = as_scalar(twist_angle, "twist_angle", "arm_fk")
    with np.errstate(over="ignore", invalid="ignore"):
        frames = _arm_fk(poses, twist_angles(poses.shape[-2], twist_angle), resolve(engine))
    check_frames(frames, poses, "arm_fk")
    return frames


def check_frames(frames, poses, where):
    """A ShrmError unless the frames of arms whose poses (..., n, dof) are finite are finite
    (the sum of the modules' offsets overflows near the double range)."""
    fin = np.isfinite(poses).all((-1, -2))
    ok = np.isfinite(frames.platform2world).all((-1, -2, -3))
    if not np.all(ok | ~fin):
        raise ShrmError(f"{where}: the frames overflow: the module offsets (Z) add up beyond the double range")


def _arm_fk(poses, ang, eng):
    """:func:`arm_fk` of checked poses (..., n, 3), twist angles (n,) and a resolved engine."""
    if eng == "numba":
        return _frames_compiled(poses, ang)
    return _frames(module_transforms(poses), ang, eng)


def arm_fk_modules(arm, poses, *, engine=None):
    """Forward kinematics of an :class:`~shrm.arm.model.Arm` from its modules' poses.

    Parameters
    ----------
    arm : Arm
        Its modules' :meth:`~shrm.modules.base.ModuleType.transform` and its twist angles.
    poses : array-like, shape (..., n, dof)
        Module poses (each module type's coordinates, SI: m, rad), each in its own base frame.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`; the compiled frames serve arms whose modules all have
        ``compiled_transform``.

    Returns
    -------
    ArmFrames
    """
    poses = arm.check_array(poses, "poses", "arm_fk_modules", finite=False)
    ang = np.array(arm.twist_angles)
    eng = resolve(engine)
    if eng == "numba" and arm.compiled_transform:
        return _frames_compiled(poses, ang)
    return _frames(arm.transforms(poses), ang, eng)


def _frames_compiled(poses, ang):
    """ArmFrames by the compiled sequential product (shrm.modules.ups_ps_rps._kernels.frames.arm_frames), O(n), from
    2-UPS/PS+RPS poses (..., n, 3) and twist angles (n,)."""
    n = poses.shape[-2]
    flat = np.ascontiguousarray(poses).reshape(-1, n, 3)
    B = np.empty(flat.shape[:2] + (4, 4))
    P = np.empty_like(B)
    kernels("numba").arm_frames(flat, np.cos(ang), np.sin(ang), B, P)
    shape = poses.shape[:-1] + (4, 4)
    return ArmFrames(base2world=B.reshape(shape), platform2world=P.reshape(shape), engine="numba")


def _frames(M, ang, eng):
    """ArmFrames from module transforms M (..., n, 4, 4) (m_i1 -> m_i0) and twist angles (n,)."""
    n = M.shape[-3]
    Tw = np.zeros((n, 4, 4))
    Tw[:, :3, :3] = rot_z(ang)
    Tw[:, 3, 3] = 1.0
    # step k: m_k0 -> m_(k-1)1 (twist) then m_k1 -> m_k0 (module)
    steps = Tw @ M
    P = _prefix_products(steps)  # m_k1 -> m_10
    # base frames: P_(k-1) @ Tw_k  (m_k0 -> m_10)
    B = np.empty_like(P)
    B[..., 0, :, :] = Tw[0]
    B[..., 1:, :, :] = P[..., :-1, :, :] @ Tw[1:]
    return ArmFrames(base2world=B, platform2world=P, engine=eng)
