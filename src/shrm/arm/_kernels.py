"""Compiled whole-arm frames (Eqs. 19-21) by a sequential O(n) product.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from .._numba_cache import guard

guard()

from ..conventions import platform_rotation_cs  # noqa: E402
from ..numerics._kernels.bind import compiled  # noqa: E402

#: the shared rotation entries (conventions.py), compiled
_platform_rotation = compiled(platform_rotation_cs, inline="always")


@njit(cache=True)
def arm_frames(poses, ctw, stw, B, P):
    """arm.arm_fk for A arms of n modules: poses (A, n, 3), twist rotations Rz(angle_k) as
    cos/sin (n,) -> base2world B and platform2world P (A, n, 4, 4), by the sequential
    product P_k = P_(k-1) Rz(angle_k) M_k (Eqs. 19-21)."""
    A = poses.shape[0]
    n = poses.shape[1]
    for a in range(A):
        # running platform frame: rotation Q (3x3) and origin t
        Q00, Q01, Q02 = 1.0, 0.0, 0.0
        Q10, Q11, Q12 = 0.0, 1.0, 0.0
        Q20, Q21, Q22 = 0.0, 0.0, 1.0
        t0, t1, t2 = 0.0, 0.0, 0.0
        for k in range(n):
            c, s = ctw[k], stw[k]
            # base frame: Q Rz
            G00 = Q00 * c + Q01 * s
            G01 = -Q00 * s + Q01 * c
            G10 = Q10 * c + Q11 * s
            G11 = -Q10 * s + Q11 * c
            G20 = Q20 * c + Q21 * s
            G21 = -Q20 * s + Q21 * c
            G02, G12, G22 = Q02, Q12, Q22
            Bk = B[a, k]
            Bk[0, 0], Bk[0, 1], Bk[0, 2], Bk[0, 3] = G00, G01, G02, t0
            Bk[1, 0], Bk[1, 1], Bk[1, 2], Bk[1, 3] = G10, G11, G12, t1
            Bk[2, 0], Bk[2, 1], Bk[2, 2], Bk[2, 3] = G20, G21, G22, t2
            Bk[3, 0], Bk[3, 1], Bk[3, 2], Bk[3, 3] = 0.0, 0.0, 0.0, 1.0
            Z, b, lam = poses[a, k, 0], poses[a, k, 1], poses[a, k, 2]
            R00, R01, R02, R10, R11, R12, R20, R21, R22 = _platform_rotation(math.cos(b), math.sin(b), math.cos(lam),
                                                                             math.sin(lam))
            t0 = t0 + G02 * Z
            t1 = t1 + G12 * Z
            t2 = t2 + G22 * Z
            Q00 = G00 * R00 + G01 * R10 + G02 * R20
            Q01 = G00 * R01 + G01 * R11 + G02 * R21
            Q02 = G00 * R02 + G01 * R12 + G02 * R22
            Q10 = G10 * R00 + G11 * R10 + G12 * R20
            Q11 = G10 * R01 + G11 * R11 + G12 * R21
            Q12 = G10 * R02 + G11 * R12 + G12 * R22
            Q20 = G20 * R00 + G21 * R10 + G22 * R20
            Q21 = G20 * R01 + G21 * R11 + G22 * R21
            Q22 = G20 * R02 + G21 * R12 + G22 * R22
            Pk = P[a, k]
            Pk[0, 0], Pk[0, 1], Pk[0, 2], Pk[0, 3] = Q00, Q01, Q02, t0
            Pk[1, 0], Pk[1, 1], Pk[1, 2], Pk[1, 3] = Q10, Q11, Q12, t1
            Pk[2, 0], Pk[2, 1], Pk[2, 2], Pk[2, 3] = Q20, Q21, Q22, t2
            Pk[3, 0], Pk[3, 1], Pk[3, 2], Pk[3, 3] = 0.0, 0.0, 0.0, 1.0
