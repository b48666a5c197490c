"""Compiled whole-arm frames (Eqs. 19-21) by a sequential O(n) product.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ...._numba_cache import guard

guard()

from ..conventions import platform_rotation_cs  # noqa: E402
from ....numerics._kernels.bind import compiled  # noqa: E402

#: the shared rotation entries (conventions.py), compiled
_platform_rotation = compiled(platform_rotation_cs, inline="always")


@njit(cache=True, inline="always")
def _twisted(Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22, c, s):
    """Q Rz(angle) from c = cos(angle), s = sin(angle): the base rotation R(m_10 <- m_i0) of a
    module on the platform frame Q = R(m_10 <- m_(i-1)1) (Eq. 19); nine entries, row-major."""
    return (Q00 * c + Q01 * s, -Q00 * s + Q01 * c, Q02,
            Q10 * c + Q11 * s, -Q10 * s + Q11 * c, Q12,
            Q20 * c + Q21 * s, -Q20 * s + Q21 * c, Q22)


@njit(cache=True, inline="always")
def _platform_frame(G00, G01, G02, G10, G11, G12, G20, G21, G22, t0, t1, t2, Z, cb, sb, cl, sl):
    """The platform frame of a module from its base frame (rotation G = R(m_10 <- m_i0), origin
    t in m_10, m) and its pose (Z m; cos, sin of beta and lambda): origin t + G (0, 0, Z) and
    rotation G R(beta, lambda) (Eqs. 4, 20-21); twelve values (origin, then rotation row-major)."""
    R00, R01, R02, R10, R11, R12, R20, R21, R22 = _platform_rotation(cb, sb, cl, sl)
    return (t0 + G02 * Z, t1 + G12 * Z, t2 + G22 * Z,
            G00 * R00 + G01 * R10 + G02 * R20, G00 * R01 + G01 * R11 + G02 * R21, G00 * R02 + G01 * R12 + G02 * R22,
            G10 * R00 + G11 * R10 + G12 * R20, G10 * R01 + G11 * R11 + G12 * R21, G10 * R02 + G11 * R12 + G12 * R22,
            G20 * R00 + G21 * R10 + G22 * R20, G20 * R01 + G21 * R11 + G22 * R21, G20 * R02 + G21 * R12 + G22 * R22)


@njit(cache=True, inline="always")
def _chain_step(B, P, a, k, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22, t0, t1, t2, c, s, Z, cb, sb, cl, sl):
    """Module k of arm a on the running platform frame (rotation Q, origin t): its base frame
    (twist cos/sin c, s) into B[a, k], its platform frame (pose Z, cos/sin of beta and lambda)
    into P[a, k] (entries by index: a view per module costs its reference counts); returns the
    new running frame (origin, then rotation row-major)."""
    G00, G01, G02, G10, G11, G12, G20, G21, G22 = _twisted(Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22, c, s)
    B[a, k, 0, 0], B[a, k, 0, 1], B[a, k, 0, 2], B[a, k, 0, 3] = G00, G01, G02, t0
    B[a, k, 1, 0], B[a, k, 1, 1], B[a, k, 1, 2], B[a, k, 1, 3] = G10, G11, G12, t1
    B[a, k, 2, 0], B[a, k, 2, 1], B[a, k, 2, 2], B[a, k, 2, 3] = G20, G21, G22, t2
    B[a, k, 3, 0], B[a, k, 3, 1], B[a, k, 3, 2], B[a, k, 3, 3] = 0.0, 0.0, 0.0, 1.0
    t0, t1, t2, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = _platform_frame(
        G00, G01, G02, G10, G11, G12, G20, G21, G22, t0, t1, t2, Z, cb, sb, cl, sl)
    P[a, k, 0, 0], P[a, k, 0, 1], P[a, k, 0, 2], P[a, k, 0, 3] = Q00, Q01, Q02, t0
    P[a, k, 1, 0], P[a, k, 1, 1], P[a, k, 1, 2], P[a, k, 1, 3] = Q10, Q11, Q12, t1
    P[a, k, 2, 0], P[a, k, 2, 1], P[a, k, 2, 2], P[a, k, 2, 3] = Q20, Q21, Q22, t2
    P[a, k, 3, 0], P[a, k, 3, 1], P[a, k, 3, 2], P[a, k, 3, 3] = 0.0, 0.0, 0.0, 1.0
    return t0, t1, t2, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22


@njit(cache=True, inline="always")
def _same(x, y):
    """x and y are the same number, the sign of a zero included (sin(-0.0) is -0.0)."""
    return x == y and (x != 0.0 or math.copysign(1.0, x) == math.copysign(1.0, y))


@njit(cache=True)
def arm_frames(poses, ctw, stw, B, P):
    """arm.arm_fk for A arms of n modules: poses (A, n, 3), twist rotations Rz(angle_k) as
    cos/sin (n,) -> base2world B and platform2world P (A, n, 4, 4), by the sequential
    product P_k = P_(k-1) Rz(angle_k) M_k (Eqs. 19-21).  A module's cos/sin are those of the arm
    before where its angle is the same (the batches of difference steps move one coordinate at
    a time: the same numbers, not computed again)."""
    n = poses.shape[1]
    tr = np.full((6, n), np.nan)  # each module's last beta, cos, sin, lambda, cos, sin (NaN: none)
    for a in range(poses.shape[0]):
        # running platform frame: rotation Q (3x3) and origin t
        t0, t1, t2 = 0.0, 0.0, 0.0
        Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
        for k in range(n):
            b, lam = poses[a, k, 1], poses[a, k, 2]
            if not _same(b, tr[0, k]):
                tr[0, k], tr[1, k], tr[2, k] = b, math.cos(b), math.sin(b)
            if not _same(lam, tr[3, k]):
                tr[3, k], tr[4, k], tr[5, k] = lam, math.cos(lam), math.sin(lam)
            t0, t1, t2, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = _chain_step(
                B, P, a, k, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22, t0, t1, t2, ctw[k], stw[k], poses[a, k, 0],
                tr[1, k], tr[2, k], tr[4, k], tr[5, k])


@njit(cache=True)
def arm_frames_cs(poses, cs, ctw, stw, B, P):
    """arm_frames of one arm (B, P (1, n, 4, 4)) from its poses (n, 3) and their cos/sin cs (n,
    4): (cos beta, sin beta, cos lambda, sin lambda), as the callers already have them."""
    t0, t1, t2 = 0.0, 0.0, 0.0
    Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
    for k in range(poses.shape[0]):
        t0, t1, t2, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = _chain_step(
            B, P, 0, k, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22, t0, t1, t2, ctw[k], stw[k], poses[k, 0],
            cs[k, 0], cs[k, 1], cs[k, 2], cs[k, 3])
