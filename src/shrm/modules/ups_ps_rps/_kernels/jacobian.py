"""Compiled 6x6 module Jacobians (Eq. 26 corrected).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from ..conventions import platform_rotation_cs
from ....numerics._kernels.bind import compiled
from ..jacobian import LEG_DIRECTIONS, leg_row_cs

#: the shared rotation entries (conventions.py) and leg rows (jacobian.py), compiled
_platform_rotation = compiled(platform_rotation_cs, inline="always")
_leg_row = compiled(leg_row_cs, inline="always")


@njit(cache=True)
def _module_jacobian(L, l, Z, b, lam, J):
    """The 6x6 module Jacobian of one module (jacobian.module_jacobian) into J (6, 6)."""
    R00, R01, R02, R10, R11, R12, R20, R21, R22 = _platform_rotation(math.cos(b), math.sin(b), math.cos(lam),
                                                                     math.sin(lam))
    for i in range(6):
        for j in range(6):
            J[i, j] = 0.0
    for j in range(3):
        ux, uy = LEG_DIRECTIONS[j]
        d0, d1, d2, m0, m1, m2, ex, ey, ez = _leg_row(L, l, Z, R00, R01, R10, R11, R20, R21, ux, uy)
        J[j, 0] = d0
        J[j, 1] = d1
        J[j, 2] = d2
        J[j, 3] = m0
        J[j, 4] = m1
        J[j, 5] = m2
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
