"""Compiled 6x6 module Jacobians (Eq. 26 corrected).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from .legs import SQRT3


@njit(cache=True)
def _module_jacobian(L, l, Z, b, lam, J):
    """velocity.module_jacobian for one module into J (6, 6)."""
    cb, sb, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
    # R = Rx(b) Ry(lam)
    R00, R01, R02 = cl, 0.0, sl
    R10, R11, R12 = sb * sl, cb, -sb * cl
    R20, R21, R22 = -cb * sl, sb, cb * cl
    for i in range(6):
        for j in range(6):
            J[i, j] = 0.0
    h = SQRT3 / 2
    for j in range(3):
        if j == 0:
            ux, uy = h, -0.5
        elif j == 1:
            ux, uy = 0.0, 1.0
        else:
            ux, uy = -h, -0.5
        px, py = l * ux, l * uy
        ex = R00 * px + R01 * py
        ey = R10 * px + R11 * py
        ez = R20 * px + R21 * py
        dxv = ex - L * ux
        dyv = ey - L * uy
        dzv = ez + Z
        nr = math.sqrt(dxv * dxv + dyv * dyv + dzv * dzv)
        dxv /= nr
        dyv /= nr
        dzv /= nr
        J[j, 0] = dxv
        J[j, 1] = dyv
        J[j, 2] = dzv
        J[j, 3] = ey * dzv - ez * dyv
        J[j, 4] = ez * dxv - ex * dzv
        J[j, 5] = ex * dyv - ey * dxv
        if j == 1:
            # RPS constraint force along X through B_2: [X, e_2 x X]
            J[5, 0] = 1.0
            J[5, 3] = 0.0
            J[5, 4] = ez
            J[5, 5] = -ey
    J[3, 0] = 1.0
    J[4, 1] = 1.0


@njit(cache=True)
def jacobians(L, l, poses, J):
    """Module Jacobians of N modules: L, l (N,), poses (N, 3) -> J (N, 6, 6)."""
    for m in range(L.shape[0]):
        _module_jacobian(L[m], l[m], poses[m, 0], poses[m, 1], poses[m, 2], J[m])
