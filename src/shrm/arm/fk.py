"""Whole-arm forward kinematics (paper Eqs. 19-21) for any number of modules, O(n).

Frames and units: :mod:`shrm.conventions`.  Module k (0-based position along the arm,
paper index i = k + 1) has base frame m_i0 and platform frame m_i1; every transform here
is expressed in the arm's base frame m_10 and broadcasts over leading batch axes.

:func:`arm_fk_modules` takes an :class:`~shrm.arm.model.Arm` of any module types and twist
angles; the convenience ``arm_fk(poses, twist_angle)`` of the paper's module type lives in that
type's folder (importable from here for a deprecation period).
"""
from dataclasses import dataclass

import numpy as np

from ..argcheck import as_scalar
from ..conventions import TWIST_DEG_DEFAULT, rot_z
from ..engine import resolve
from ..errors import ShrmError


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


def check_frames(frames, poses, where):
    """A ShrmError unless the frames of arms whose poses (..., n, dof) are finite are finite
    (the sum of the modules' offsets overflows near the double range)."""
    fin = np.isfinite(poses).all((-1, -2))
    ok = np.isfinite(frames.platform2world).all((-1, -2, -3))
    if not np.all(ok | ~fin):
        raise ShrmError(f"{where}: the frames overflow: the module offsets (Z) add up beyond the double range")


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
    kern = compiled_frames_kernels(arm) if eng == "numba" else None
    if kern is not None:
        return frames_compiled(kern, poses, ang)
    return chain_frames(arm.transforms(poses), ang, eng)


def compiled_frames_kernels(arm):
    """The kernels (:meth:`~shrm.modules.base.ModuleType.kernels`) whose ``arm_frames`` compute the
    arm's frames from its poses: those of its modules' type when they are all of one type with
    ``compiled_transform``, else None."""
    if not arm.compiled_transform or len(arm.groups) != 1:
        return None
    return arm.modules[0].kernels()


def frames_compiled(kern, poses, ang):
    """ArmFrames by a type's compiled sequential product ``kern.arm_frames`` (O(n)), from poses
    (..., n, dof) and twist angles (n,) (:attr:`~shrm.modules.base.ModuleType.compiled_transform`)."""
    n, dof = poses.shape[-2:]
    flat = np.ascontiguousarray(poses).reshape(-1, n, dof)
    B = np.empty(flat.shape[:2] + (4, 4))
    P = np.empty_like(B)
    kern.arm_frames(flat, np.cos(ang), np.sin(ang), B, P)
    shape = poses.shape[:-1] + (4, 4)
    return ArmFrames(base2world=B.reshape(shape), platform2world=P.reshape(shape), engine="numba")


def chain_frames(M, ang, eng):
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
