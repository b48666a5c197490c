"""Distance between 6-UPS hexapod poses (x, y, z, rx, ry, rz) (:mod:`.geometry`)."""
import numpy as np

from .geometry import quaternion


def rotation_angle(a, b):
    """The angle (...) (rad, in [0, pi]) of R(a)^T R(b) for poses a, b (..., 6): 2 acos |q_a . q_b|
    (computed as 4 atan2(|q_a - q_b|, |q_a + q_b|), accurate near 0)."""
    qa, qb = quaternion(np.asarray(a, float)[..., 3:]), quaternion(np.asarray(b, float)[..., 3:])
    dot = (qa * qb).sum(-1, keepdims=True)
    qb = np.where(dot < 0, -qb, qb)
    return 4.0 * np.arctan2(np.linalg.norm(qa - qb, axis=-1), np.linalg.norm(qa + qb, axis=-1))


def pose_distance(a, b, size):
    """max(|p_a - p_b| / size, angle of R_a^T R_b) (pure number) of poses a, b (..., 6), size (...) m."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.maximum(np.linalg.norm(a[..., :3] - b[..., :3], axis=-1) / size, rotation_angle(a, b))
