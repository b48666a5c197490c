"""3-RPS geometry: joint directions, the pose chart and its parasitic motion, inverse kinematics.

Module (:mod:`shrm.conventions` for frames and units).  Base joints A_j = L u_j (m_i0),
platform joints B_j = l u_j (m_i1), u_j the unit vectors of
:func:`shrm.conventions.triangle_points` (vertex 2 on +Y).  Leg j: an R joint at A_j with axis
w_j = z x u_j (tangent to the base circle), an actuated P joint of length r_j = |B_j - A_j|
and an S joint at B_j.  Leg j stays in the plane of u_j and z:

    B_j (m_i0) = (L + r_j cos theta_j) u_j + r_j sin theta_j z,

theta_j (rad) measured from +u_j (outward) toward +z (theta_j = pi/2: the leg vertical).

Pose chart (Z [m], beta [rad], lambda [rad]): the platform centre o_i = (x, y, Z) and
R(m_i0 <- m_i1) = Rx(beta) Ry(lambda) Rz(gamma).  The three R joints allow only rotations
whose quaternion has q0 q3 = 0 (derivation/rps3.md): the *upright* family q3 = 0 (rotations
about a horizontal axis, the identity among them), which this chart covers, with

    gamma = -2 atan(tan(beta/2) tan(lambda/2)),
    (x, y) = -(2 l / 3) sum_j w_j (w_j . R u_j),

and the *twisted* family q0 = 0 (half turns), which is the upright family of the same module
with l -> -l (B_j = -l u_j: the platform turned by pi about z).  Functions here take the
platform radius ``l`` with its sign, so that a twisted mode is a pose of the chart with -l.
"""
import numpy as np

from ...conventions import rot_x, rot_y, rot_z, triangle_points

#: u_j (3, 3): the unit joint directions (rows j), and w_j = z x u_j, the R joints' axes
U = triangle_points(1.0)
W = np.cross(np.array([0.0, 0.0, 1.0]), U)


def parasitic_yaw(beta, lam):
    """gamma (rad) of the upright family at tilt (beta, lambda) (rad): -2 atan(tan(b/2) tan(l/2))."""
    return -2.0 * np.arctan(np.tan(0.5 * np.asarray(beta, float)) * np.tan(0.5 * np.asarray(lam, float)))


def rotation(poses):
    """R(m_i0 <- m_i1) (..., 3, 3) at poses (..., 3)."""
    poses = np.asarray(poses, float)
    b, lam = poses[..., 1], poses[..., 2]
    return rot_x(b) @ rot_y(lam) @ rot_z(parasitic_yaw(b, lam))


def centre(l, R, Z):
    """o_i (..., 3) in m_i0 (m) of platforms of signed radius l (...,) m, rotation R (..., 3, 3), height Z."""
    RU = np.einsum("...ab,jb->...ja", R, U)                       # (..., 3, 3): R u_j
    c = np.einsum("ja,...ja->...j", W, RU)                          # w_j . R u_j
    xy = -(2.0 / 3.0) * np.asarray(l, float)[..., None] * np.einsum("...j,ja->...a", c, W[:, :2])
    return np.concatenate([xy, np.asarray(Z, float)[..., None]], -1)


def frame(l, poses):
    """(o_i (..., 3) m, R (..., 3, 3)) at poses (..., 3) for signed platform radius l (...,) m."""
    poses = np.asarray(poses, float)
    R = rotation(poses)
    return centre(l, R, poses[..., 0]), R


def platform_joints(l, poses):
    """B_j in m_i0 (..., 3, 3) (rows j, m) at poses (..., 3), signed platform radius l (...,) m."""
    p, R = frame(l, poses)
    return p[..., None, :] + np.asarray(l, float)[..., None, None] * np.einsum("...ab,jb->...ja", R, U)


def ik(L, l, poses):
    """Leg lengths (..., 3) (m) at poses (..., 3) of modules L, l (...,) m (l signed: see module doc)."""
    B = platform_joints(l, poses)
    A = np.asarray(L, float)[..., None, None] * U
    return np.linalg.norm(B - A, axis=-1)


def transform(l, poses):
    """m_i1 -> m_i0 homogeneous transforms (..., 4, 4) at poses (..., 3)."""
    p, R = frame(l, poses)
    T = np.zeros(p.shape[:-1] + (4, 4))
    T[..., :3, :3], T[..., :3, 3], T[..., 3, 3] = R, p, 1.0
    return T


def leg_angles(L, l, poses):
    """theta_j (..., 3) (rad) of the legs at poses (..., 3): B_j - A_j = r_j (cos u_j + sin z)."""
    B = platform_joints(l, poses)
    d = B - np.asarray(L, float)[..., None, None] * U
    return np.arctan2(d[..., 2], np.einsum("...ja,ja->...j", d, U))


def joints_from_angles(L, legs, theta):
    """B_j in m_i0 (..., 3, 3) of legs (..., 3) m at leg angles theta (..., 3) rad."""
    a = np.asarray(L, float)[..., None] + legs * np.cos(theta)
    return a[..., None] * U + (legs * np.sin(theta))[..., None] * np.array([0.0, 0.0, 1.0])


def pose_from_joints(P, l):
    """The pose (..., 3) of platform joints P (..., 3, 3) (m_i0, m) for signed radius l (...,) m:
    Z the centroid's height, (beta, lambda) from the platform normal (lambda in [-pi/2, pi/2])."""
    l = np.asarray(l, float)[..., None]
    p = P.mean(-2)
    ex = (P[..., 0, :] - P[..., 2, :]) / (np.sqrt(3.0) * l)
    ey = (P[..., 1, :] - p) / l
    ez = np.cross(ex, ey)
    ez = ez / np.linalg.norm(ez, axis=-1, keepdims=True)
    beta = np.arctan2(-ez[..., 1], ez[..., 2])
    lam = np.arctan2(ez[..., 0], np.hypot(ez[..., 1], ez[..., 2]))
    return np.stack([p[..., 2], beta, lam], -1)


def home_pose(L, l, legs):
    """The pose (..., 3) at equal legs, all at the mean of legs (..., 3): (sqrt(r^2 - (L - l)^2), 0, 0);
    NaN where the mean is <= |L - l|."""
    r = np.asarray(legs, float).mean(-1)
    with np.errstate(invalid="ignore"):
        Z = np.sqrt(r * r - (np.asarray(L, float) - np.asarray(l, float)) ** 2)
    return np.stack([Z, np.zeros_like(Z), np.zeros_like(Z)], -1)
