"""Targets of a path of the end platform: straight lines and circles in the arm's base frame m_10.

A target is the top platform frame m_n1 in m_10: an end position (..., 3) (m), or an end pose
(..., 4, 4) (m_n1 -> m_10, translation in m), as :func:`shrm.arm.ik.arm_ik` takes them.  The
functions here return the samples of a path on the axis before the target's own axes:
positions (..., N, 3) or poses (..., N, 4, 4), N = steps + 1 (both ends included), and
broadcast over leading batch axes.  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np

from ...argcheck import as_array, batch_shape
from ...conventions import rot_x, rot_y, rot_z
from ...errors import ShrmError
from ...tolerances import IK_ROTATION_CHECK_TOL

#: the most intervals of one path: a path keeps ~10 kB a sample of a four-module arm while it is
#: solved (10**5 samples: ~1 GB and ~30 s, 10**6: ~8 GB, measured 2026-12-25), more with more
#: modules; 10**7 did not fit in this machine's 24 GiB
STEPS_MAX = 10**6


def rpy_rotation(rpy):
    """Rotation R(m_10 <- m_n1) = Rz(yaw) Ry(pitch) Rx(roll) of roll, pitch, yaw angles.

    Parameters
    ----------
    rpy : array-like, shape (..., 3)
        (roll, pitch, yaw) (rad): about the base frame's x, y and z axes, applied in that
        order (fixed axes; ``shrm ik --rpy`` takes them in degrees).

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    a = as_array(rpy, "rpy", "rpy_rotation", tail=(3,))
    return rot_z(a[..., 2]) @ rot_y(a[..., 1]) @ rot_x(a[..., 0])


def pose_matrix(position, rotation):
    """The end pose (m_n1 -> m_10) of an end position and rotation.

    Parameters
    ----------
    position : array-like, shape (..., 3)
        o_n in m_10 (m).
    rotation : array-like, shape (..., 3, 3)
        R(m_10 <- m_n1), a rotation (checked: orthonormal, det +1, within IK_ROTATION_CHECK_TOL).

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    where = "pose_matrix"
    p = as_array(position, "position", where, tail=(3,))
    R = check_rotation(rotation, "rotation", where)
    shape = batch_shape(where, position=p.shape[:-1], rotation=R.shape[:-2])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def check_rotation(R, name, where):
    """``R`` as a float array (..., 3, 3) of rotations, or a ShrmError naming ``name``."""
    R = as_array(R, name, where, tail=(3, 3))
    with np.errstate(over="ignore", invalid="ignore"):
        off = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max((-1, -2), initial=0.0)
        det = np.abs(np.linalg.det(R) - 1.0) if R.size else np.zeros(R.shape[:-2])
    bad = ~((off <= IK_ROTATION_CHECK_TOL) & (det <= IK_ROTATION_CHECK_TOL))
    if np.any(bad):
        row = tuple(int(i) for i in np.argwhere(bad)[0])
        at = f" (row {row[0] if len(row) == 1 else row})" if row else ""
        raise ShrmError(f"{where}: {name} must be a rotation matrix (orthonormal, det +1){at}")
    return R


def check_target(target, name, where):
    """A target as a float array: positions (..., 3) or poses (..., 4, 4) (m_n1 -> m_10, whose
    rotation is checked (IK_ROTATION_CHECK_TOL, as arm_ik) and whose last row is exactly
    (0, 0, 0, 1)); returns (array, is_pose)."""
    a = as_array(target, name, where)
    if a.ndim >= 2 and a.shape[-2:] == (4, 4):
        last = np.abs(a[..., 3, :] - [0.0, 0.0, 0.0, 1.0]).max(-1, initial=0.0)
        if np.any(last > 0):  # exactly, as arm_ik takes it
            raise ShrmError(f"{where}: {name} is a pose (4, 4) whose last row is not (0, 0, 0, 1)")
        check_rotation(a[..., :3, :3], f"{name}'s rotation", where)
        return a, True
    if a.ndim >= 1 and a.shape[-1] == 3:
        return a, False
    raise ShrmError(f"{where}: {name} must be a position (..., 3) or a pose (..., 4, 4), got shape {a.shape}")


def _steps(steps, where, minimum=1):
    """``steps`` as an int in [minimum, STEPS_MAX], or a ShrmError."""
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)):
        raise ShrmError(f"{where}: steps must be an integer, got {steps!r}")
    if not minimum <= steps <= STEPS_MAX:
        raise ShrmError(f"{where}: steps must be between {minimum} and {STEPS_MAX}, got {steps}")
    return int(steps)


def line_poses(start, end, steps):
    """Equally spaced samples of the straight line from ``start`` to ``end`` in m_10.

    Parameters
    ----------
    start, end : array-like, shape (..., 3) or (..., 4, 4)
        End positions (m), or end poses m_n1 -> m_10 (both the same kind).  Between two poses
        the position moves on the line and the rotation turns at a constant rate about one axis
        (slerp: R(s) = R0 exp(s log(R0^T R1)), the shorter way).
    steps : int
        Intervals: N = steps + 1 samples, ``start`` and ``end`` included (1 <= steps <= STEPS_MAX).

    Returns
    -------
    ndarray, shape (..., N, 3) or (..., N, 4, 4)
        Positions (m) or poses, sample k at s = k / steps.
    """
    where = "line_poses"
    steps = _steps(steps, where)
    a, a_pose = check_target(start, "start", where)
    b, b_pose = check_target(end, "end", where)
    if a_pose != b_pose:
        raise ShrmError(f"{where}: start and end must both be positions (3,) or both poses (4, 4)")
    tail = a.shape[-2:] if a_pose else a.shape[-1:]
    shape = batch_shape(where, start=a.shape[:a.ndim - len(tail)], end=b.shape[:b.ndim - len(tail)])
    s = np.linspace(0.0, 1.0, steps + 1)
    pa = a[..., :3, 3] if a_pose else a
    pb = b[..., :3, 3] if a_pose else b
    with np.errstate(over="ignore", invalid="ignore"):
        p = pa[..., None, :] + s[:, None] * (pb - pa)[..., None, :]
    if not np.isfinite(p).all():
        raise ShrmError(f"{where}: the line's positions overflow (|start|, |end| near the double range)")
    p = np.broadcast_to(p, shape + (steps + 1, 3))
    if not a_pose:
        return np.array(p)
    R = _slerp(np.broadcast_to(a[..., :3, :3], shape + (3, 3)), np.broadcast_to(b[..., :3, :3], shape + (3, 3)), s)
    return _poses(p, R)


def _slerp(R0, R1, s):
    """R0 exp(s log(R0^T R1)) (..., N, 3, 3) for rotations R0, R1 (..., 3, 3) and s (N,)."""
    from scipy.spatial.transform import Rotation

    rel = np.swapaxes(R0, -1, -2) @ R1
    w = Rotation.from_matrix(rel.reshape(-1, 3, 3)).as_rotvec().reshape(rel.shape[:-2] + (3,))
    turn = Rotation.from_rotvec((s[:, None] * w[..., None, :]).reshape(-1, 3)).as_matrix()
    return R0[..., None, :, :] @ turn.reshape(w.shape[:-1] + (len(s), 3, 3))


def _poses(p, R):
    T = np.zeros(p.shape[:-1] + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def circle_axes(normal, where="circle_axes"):
    """Two unit vectors u, v (..., 3) that span the plane of unit normal n = normal / |normal|,
    with u x v = n: u is the base frame's x axis projected on the plane and normalised (its y
    axis where |n_x| > 1/sqrt(2), so that the projection is never short).

    Parameters
    ----------
    normal : array-like, shape (..., 3)
        The plane's normal in m_10 (any length > 0, pure number).
    where : str
        The function named in the error messages.

    Returns
    -------
    u, v : ndarray, shape (..., 3)
    """
    nv = as_array(normal, "normal", where, tail=(3,))
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        scale = np.abs(nv).max(-1, keepdims=True, initial=0.0)
        m = nv / scale
        n = m / np.linalg.norm(m, axis=-1, keepdims=True)
    if not np.isfinite(n).all():
        raise ShrmError(f"{where}: normal must be a non-zero vector")
    axis = np.where(np.abs(n[..., :1]) > np.sqrt(0.5), [0.0, 1.0, 0.0], [1.0, 0.0, 0.0])
    u = axis - np.sum(axis * n, -1, keepdims=True) * n
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    return u, np.cross(n, u)


def circle_poses(center, radius, normal, steps, rotation=None):
    """Equally spaced samples of a full circle in m_10, counter-clockwise about ``normal``.

    Sample k is c + radius (cos t_k u + sin t_k v), t_k = 2 pi k / steps, with u, v of
    :func:`circle_axes`: the first sample is the circle's point in the direction u, and the
    last is the first again (a closed loop).

    Parameters
    ----------
    center : array-like, shape (..., 3)
        The circle's centre c in m_10 (m).
    radius : array-like, shape (...)
        Its radius (m, > 0).
    normal : array-like, shape (..., 3)
        The normal of its plane in m_10 (any length > 0, pure number).
    steps : int
        Intervals: N = steps + 1 samples (3 <= steps <= STEPS_MAX).
    rotation : array-like, shape (..., 3, 3), optional
        R(m_10 <- m_n1) held along the circle: the samples are poses.  None: positions only.

    Returns
    -------
    ndarray, shape (..., N, 3) or (..., N, 4, 4)
        Positions (m), or poses m_n1 -> m_10 with ``rotation``.
    """
    where = "circle_poses"
    steps = _steps(steps, where, minimum=3)
    c = as_array(center, "center", where, tail=(3,))
    r = as_array(radius, "radius", where, positive=True)
    u, v = circle_axes(normal, where)
    R = None if rotation is None else check_rotation(rotation, "rotation", where)
    shapes = dict(center=c.shape[:-1], radius=r.shape, normal=u.shape[:-1])
    if R is not None:
        shapes["rotation"] = R.shape[:-2]
    shape = batch_shape(where, **shapes)
    t = 2.0 * np.pi * np.arange(steps + 1) / steps
    t[-1] = 0.0  # the loop closes exactly
    ring = np.cos(t)[:, None] * u[..., None, :] + np.sin(t)[:, None] * v[..., None, :]
    with np.errstate(over="ignore", invalid="ignore"):
        p = c[..., None, :] + np.asarray(r)[..., None, None] * ring
    if not np.isfinite(p).all():
        raise ShrmError(f"{where}: the circle's positions overflow (centre or radius near the double range)")
    p = np.broadcast_to(p, shape + (steps + 1, 3))
    if R is None:
        return np.array(p)
    return _poses(p, np.broadcast_to(R[..., None, :, :], shape + (steps + 1, 3, 3)))
