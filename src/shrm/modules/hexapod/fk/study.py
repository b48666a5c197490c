"""Study parameters of a 6-UPS pose, and back (derivation/hexapod/README.md, Eq. S0).

A pose (R, p), x_i0 = R x_i1 + p, with R = R(q) for the unit quaternion q = (w, x, y, z)
(scalar first), has the Study parameters (e, g) = (q, -p q / 2) (quaternion product, p pure),
up to a common (complex) factor.  Leg j's length is |e b_j - a_j e - 2 g| / |e| (a_j the base
joint in m_i0, b_j the platform joint in m_i1).  The functions broadcast over leading axes and
accept complex arrays (the dots are bilinear: complex solutions are continued analytically).
"""
import numpy as np

from ....tolerances import SCALE_FLOOR


def qmul(p, q):
    """Quaternion product p q, p and q (..., 4) scalar first."""
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack([pw * qw - px * qx - py * qy - pz * qz, pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx, pw * qz + px * qy - py * qx + pz * qw], axis=-1)


def qconj(q):
    """Conjugate quaternion (..., 4)."""
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def pure(v):
    """The pure quaternion (0, v) (..., 4) of a vector v (..., 3)."""
    return np.concatenate([np.zeros(v.shape[:-1] + (1,), v.dtype), v], axis=-1)


def rotation(q):
    """R(q) (..., 3, 3) of a unit quaternion q (..., 4) (w, x, y, z), the standard matrix."""
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                     np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                     np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def sign_fixed(q):
    """q or -q (..., 4): the real part of the first component whose real part is not zero
    made positive (w > 0 for a real rotation; the shared convention)."""
    re = np.real(q)
    nz = np.abs(re) > 0
    first = np.argmax(nz, axis=-1)
    lead = np.take_along_axis(re, first[..., None], -1)[..., 0]
    return np.where((lead < 0)[..., None], -q, q)


def study_from_pose(q, p):
    """(e, g) (..., 8) = (q, -p q / 2) of a pose: q (..., 4) unit quaternion, p (..., 3) m."""
    return np.concatenate([q, -0.5 * qmul(pure(p), q)], axis=-1)


def normalised(x):
    """Study parameters x (..., 8) scaled so that e.e = 1 (bilinear) and sign-fixed; the ones
    at infinity (e.e = 0) scaled to |x| = 1 instead.  Returns (x, |e.e| / |x|^2 before)."""
    e = x[..., :4]
    ee = np.sum(e * e, axis=-1)
    size = np.maximum(np.sum(np.abs(x) ** 2, axis=-1), SCALE_FLOOR)
    ratio = np.abs(ee) / size
    scale = np.where(ratio > 0, np.sqrt(ee + 0j), np.sqrt(size))
    y = x / scale[..., None]
    flip = sign_fixed(y[..., :4])[..., 0] != y[..., 0]
    return np.where(flip[..., None], -y, y), ratio


def pose_from_study(x):
    """(q (..., 4), p (..., 3) m) of normalised Study parameters x (e.e = 1): q = e,
    p = -2 g e~ (vector part)."""
    e, g = x[..., :4], x[..., 4:]
    return e, (-2.0 * qmul(g, qconj(e)))[..., 1:]


def leg_lengths(base, platform, q, p):
    """|R(q) b_j + p - a_j| (..., 6) m; base, platform (..., 6, 3), q (..., 4), p (..., 3)."""
    R = rotation(q)
    v = np.einsum("...ik,...jk->...ji", R, platform) + p[..., None, :] - base
    return np.sqrt(np.sum(v * v, axis=-1))
