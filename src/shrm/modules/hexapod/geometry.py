"""6-UPS (Gough-Stewart) geometry: the pose chart, inverse kinematics, the home pose, the
semi-regular design.

Module (:mod:`shrm.conventions` for frames and units).  Base joints a_j (m, frame m_i0) and
platform joints b_j (m, frame m_i1), j = 1..6, arrays ``base``, ``platform`` (..., 6, 3).  Leg j
joins a_j to b_j: a U joint at a_j, an actuated P joint of length r_j, an S joint at b_j.  A pose
(R, p) places m_i1 in m_i0, x_i0 = R x_i1 + p, and

    r_j = | R b_j + p - a_j |                                         (the six leg equations)

Pose chart (x, y, z, rx, ry, rz): p = (x, y, z) (m), the origin o_i of m_i1 in m_i0, and the
rotation vector rho = (rx, ry, rz) (rad) of R = exp([rho]x) (Rodrigues: the turn |rho| about
rho / |rho|).  Every rotation has a rotation vector with |rho| <= pi; the poses fk_track returns
have one (:func:`rotation_vector`), and :func:`shrm.modules.hexapod.pose.pose_distance` measures
rotations by their angle, so rho and any rho' with the same R are the same pose.
"""
import numpy as np

from .tolerances import HEXAPOD_SERIES_ANGLE, HEXAPOD_SERIES_SIN

def quaternion(rho):
    """Unit quaternions (..., 4), (w, x, y, z), of rotation vectors rho (..., 3) (rad):
    (cos(t/2), sin(t/2) rho / t), t = |rho| (sin(t/2)/t by its series where t is small)."""
    rho = np.asarray(rho, float)
    t = np.linalg.norm(rho, axis=-1)
    h = 0.5 * t
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(t < HEXAPOD_SERIES_ANGLE, 0.5 - t * t / 48.0, np.sin(h) / np.where(t == 0, 1.0, t))
    return np.concatenate([np.cos(h)[..., None], s[..., None] * rho], -1)


def quaternion_matrix(q):
    """R (..., 3, 3) of unit quaternions q (..., 4), (w, x, y, z)."""
    w, x, y, z = np.moveaxis(np.asarray(q, float), -1, 0)
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                     np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                     np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def rotation_vector(q):
    """Rotation vectors rho (..., 3) (rad), |rho| <= pi, of unit quaternions q (..., 4) (w first):
    2 atan2(|v|, |w|) v / |v| with the sign of w (the inverse of :func:`quaternion`;
    2 v / |w| where |v| < HEXAPOD_SERIES_SIN, |w| = 1 to rounding there)."""
    q = np.asarray(q, float)
    w, v = q[..., 0], q[..., 1:]
    n = np.linalg.norm(v, axis=-1)
    sgn = np.where(w < 0, -1.0, 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(n < HEXAPOD_SERIES_SIN, 2.0 / np.abs(w), 2.0 * np.arctan2(n, np.abs(w)) / np.where(n == 0, 1.0, n))
    return (sgn * f)[..., None] * v


def rotation(poses):
    """R(m_i0 <- m_i1) (..., 3, 3) at poses (..., 6)."""
    return quaternion_matrix(quaternion(np.asarray(poses, float)[..., 3:]))


def platform_joints(platform, poses):
    """R b_j + p (..., 6, 3) (m, m_i0): the platform joints (..., 6, 3) (m_i1) at poses (..., 6)."""
    poses = np.asarray(poses, float)
    R = rotation(poses)
    return np.einsum("...ab,...jb->...ja", R, platform) + poses[..., None, :3]


def ik(base, platform, poses):
    """Leg lengths r_j = |R b_j + p - a_j| (..., 6) (m) at poses (..., 6), joints (..., 6, 3) (m)."""
    return np.linalg.norm(platform_joints(platform, poses) - np.asarray(base, float), axis=-1)


def transform(poses):
    """m_i1 -> m_i0 homogeneous transforms (..., 4, 4) at poses (..., 6)."""
    poses = np.asarray(poses, float)
    T = np.zeros(poses.shape[:-1] + (4, 4))
    T[..., :3, :3], T[..., :3, 3], T[..., 3, 3] = rotation(poses), poses[..., :3], 1.0
    return T


def home_height(base, platform, legs):
    """h (...) (m) of the home pose (R = I, p = (0, 0, h)) at legs (..., 6): the larger root of
    mean_j |b_j + h z - a_j|^2 = mean_j r_j^2; NaN where there is none."""
    d = np.asarray(platform, float) - np.asarray(base, float)                 # (..., 6, 3)
    c2 = (d * d).sum(-1).mean(-1) - (np.asarray(legs, float) ** 2).mean(-1)
    c1 = d[..., 2].mean(-1)
    with np.errstate(invalid="ignore"):
        return -c1 + np.sqrt(c1 * c1 - c2)


def home_pose(base, platform, legs):
    """The home pose (..., 6): the platform parallel to the base (R = I) on the base's z axis,
    p = (0, 0, h), h of :func:`home_height`; NaN where there is no such h."""
    h = home_height(base, platform, legs)
    z = np.zeros_like(h)
    return np.stack([z, z, h, z, z, z], -1)


def semi_regular(radius, half_angle_deg, *, platform=False):
    """Joints (6, 3) (m) of a semi-regular hexagon in its frame's z = 0 plane: three pairs of
    joints on the circle of ``radius`` (m), pair k centred on the angle 120 k deg (the base) or
    120 k + 60 deg (``platform``: the platform turned 60 deg), its joints at +/- the
    ``half_angle_deg`` (deg) about that centre.  Leg j joins base joint j to platform joint j,
    in the zig-zag of a Gough-Stewart platform: base joints at (-a, +a, 120 - a, 120 + a,
    240 - a, 240 + a) deg, platform joints at (-60 + b, 60 - b, 60 + b, 180 - b, 180 + b,
    300 - b) deg (a, b the base's and platform's half angles)."""
    h = float(half_angle_deg)
    if platform:
        ang = np.array([-60 + h, 60 - h, 60 + h, 180 - h, 180 + h, 300 - h])
    else:
        ang = np.array([-h, h, 120 - h, 120 + h, 240 - h, 240 + h])
    t = np.deg2rad(ang)
    return np.stack([radius * np.cos(t), radius * np.sin(t), np.zeros(6)], -1)


def joint_radius(joints):
    """max_j |c_j - mean c| (...) (m) of joints (..., 6, 3): the circumradius about the centroid."""
    c = np.asarray(joints, float)
    return np.linalg.norm(c - c.mean(-2, keepdims=True), axis=-1).max(-1)


def u_axes(base):
    """The U joints' base-fixed axes (..., 6, 3) (unit, m_i0, horizontal): z x (a_j - c) over its
    norm, c the centroid of the base joints (..., 6, 3) (m); (1, 0, 0) where a_j - c is vertical."""
    a = np.asarray(base, float)
    r = (a - a.mean(-2, keepdims=True)) * [1.0, 1.0, 0.0]
    t = np.stack([-r[..., 1], r[..., 0], np.zeros_like(r[..., 0])], -1)
    n = np.linalg.norm(t, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, t / np.where(n > 0, n, 1.0), [1.0, 0.0, 0.0])
