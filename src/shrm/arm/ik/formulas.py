"""Arithmetic of the whole-arm inverse kinematics, written once for both engines.

Shared functions (:mod:`shrm.numerics.primitives`): numpy runs them on arrays, the kernels
(a module type's compiled arm IK, :meth:`shrm.modules.base.ModuleType.kernels`) compile them for
scalars.  Frames and units: :mod:`shrm.conventions`;
twists are [v; omega] with v at the end point o_n, both in the arm's base frame m_10.
"""
import numpy as np

from ...numerics.primitives import atan2, fmax, logical_not, select, sqrt
from ...tolerances import NORM3_SQUARE_MAX, SCALE_FLOOR


def norm3_cs(x, y, z):
    """|(x, y, z)| without overflow: sqrt(x**2 + y**2 + z**2) where the largest magnitude m is
    below NORM3_SQUARE_MAX (its bits), else m times |(x, y, z) / m| (finite wherever the vector
    is, e.g. a position error of 1e200 m; NaN where an entry is infinite or NaN).  No square
    overflows on either branch, so numpy raises no overflow warning."""
    m = fmax(fmax(fmax(x, -x), fmax(y, -y)), fmax(z, -z))
    small = m < NORM3_SQUARE_MAX
    xs, ys, zs = select(small, x, 0.0), select(small, y, 0.0), select(small, z, 0.0)
    s = xs * xs + ys * ys + zs * zs
    mm = select(m > 0.0, m, 1.0)
    a, b, c = x / mm, y / mm, z / mm
    return select(small, sqrt(s), mm * sqrt(a * a + b * b + c * c))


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
