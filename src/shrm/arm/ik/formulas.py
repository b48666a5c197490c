"""Arithmetic of the whole-arm inverse kinematics, written once for both engines.

Shared functions (:mod:`shrm.numerics.primitives`): numpy runs them on arrays, the kernels
(:mod:`._kernels`) compile them for scalars.  Frames and units: :mod:`shrm.conventions`;
twists are [v; omega] with v at the end point o_n, both in the arm's base frame m_10.
"""
import numpy as np

from ...numerics.primitives import atan2, fmax, logical_not, select, sqrt
from ...tolerances import SCALE_FLOOR


def norm3_cs(x, y, z):
    """|(x, y, z)| without overflow: sqrt(x**2 + y**2 + z**2) where that sum is finite (its
    bits), else the largest magnitude m times |(x, y, z) / m| (finite wherever the vector is,
    e.g. a position error of 1e200 m)."""
    s = x * x + y * y + z * z
    m = fmax(fmax(fmax(x, -x), fmax(y, -y)), fmax(z, -z))
    mm = select(m > 0.0, m, 1.0)
    a, b, c = x / mm, y / mm, z / mm
    return select(s < np.inf, sqrt(s), mm * sqrt(a * a + b * b + c * c))


def rotation_vector_cs(R00, R01, R02, R10, R11, R12, R20, R21, R22):
    """The rotation vector (rad) of a rotation matrix R (nine entries, row-major): theta u with
    R = exp(theta [u]x), theta in [0, pi].

    Away from pi (cos theta >= 0) from the skew part, w = sin(theta) u; near pi (cos theta < 0)
    the axis comes from the symmetric part (R + R^T)/2 - cos(theta) I = (1 - cos theta) u u^T
    (its largest column), signed along w, so that neither branch divides by a small number."""
    c = (R00 + R11 + R22 - 1.0) * 0.5
    w0 = (R21 - R12) * 0.5
    w1 = (R02 - R20) * 0.5
    w2 = (R10 - R01) * 0.5
    s = sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    th = atan2(s, c)
    f = select(s > SCALE_FLOOR, th / fmax(s, SCALE_FLOOR), 1.0)  # theta / sin(theta) -> 1 as theta -> 0
    b00 = R00 - c
    b11 = R11 - c
    b22 = R22 - c
    b01 = (R01 + R10) * 0.5
    b02 = (R02 + R20) * 0.5
    b12 = (R12 + R21) * 0.5
    i0 = (b00 >= b11) & (b00 >= b22)
    i1 = logical_not(i0) & (b11 >= b22)
    u0 = select(i0, b00, select(i1, b01, b02))
    u1 = select(i0, b01, select(i1, b11, b12))
    u2 = select(i0, b02, select(i1, b12, b22))
    un = sqrt(u0 * u0 + u1 * u1 + u2 * u2)
    g = select(u0 * w0 + u1 * w1 + u2 * w2 < 0.0, -th, th) / fmax(un, SCALE_FLOOR)
    big = c < 0.0
    return select(big, g * u0, f * w0), select(big, g * u1, f * w1), select(big, g * u2, f * w2)


def rotation_vector(R):
    """Rotation vectors (..., 3) (rad) of rotation matrices R (..., 3, 3) (:func:`rotation_vector_cs`)."""
    R = np.asarray(R, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = rotation_vector_cs(*(R[..., i, j] for i in range(3) for j in range(3)))
    return np.stack(np.broadcast_arrays(*v), -1)


def leg_end_column_cs(dZ, db, dl, cb, sb, G00, G01, G02, G10, G11, G12, G20, G21, G22, d0, d1, d2):
    """The end twist [v (m/s); omega (rad/s)] (m_10, v at o_n) that one unit leg rate (1 m/s) of a
    2-UPS/PS+RPS module gives, six values.

    (dZ [m/m], db, dl [rad/m]) is the pose rate per unit leg rate (a column of the inverse of the
    3x3 leg Jacobian d r / d(Z, beta, lambda)); cb, sb: cos and sin of the module's beta; G: the
    rotation R(m_10 <- m_i0) of its base frame, row-major; d = o_n - o_i (m, m_10), from the
    module's platform centre to the end.  The module twist in m_i0 is v = (0, 0, dZ) at o_i and
    omega = (db, cb dl, sb dl) (R = Rx(beta) Ry(lambda)); in m_10 and moved to o_n,
    v_n = G v + (G omega) x d."""
    wx = G00 * db + G01 * (cb * dl) + G02 * (sb * dl)
    wy = G10 * db + G11 * (cb * dl) + G12 * (sb * dl)
    wz = G20 * db + G21 * (cb * dl) + G22 * (sb * dl)
    vx = G02 * dZ + (wy * d2 - wz * d1)
    vy = G12 * dZ + (wz * d0 - wx * d2)
    vz = G22 * dZ + (wx * d1 - wy * d0)
    return vx, vy, vz, wx, wy, wz
