"""Compiled leg equations (ik.py's formulas compiled for scalars), leg residuals and the pose distance.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ..ik import legs_squared_cs, legs_squared_jacobian_cs
from ....numerics._kernels.angles import _angle_gap


SQRT3 = math.sqrt(3.0)


#: the leg equations and their Jacobian: module_ik's formulas, compiled for scalars
_legs_sq = njit(cache=True)(legs_squared_cs)


_legs_sq_jac = njit(cache=True)(legs_squared_jacobian_cs)


@njit(cache=True)
def _legs_sq_jacobian(L, l, Z, cb, sb, cl, sl, J):
    """_legs_sq_jac into J (9,)."""
    J[0], J[1], J[2], J[3], J[4], J[5], J[6], J[7], J[8] = _legs_sq_jac(L, l, Z, cb, sb, cl, sl)


@njit(cache=True, inline="always")
def _residual_sq(q1, q2, q3, r1, r2, r3):
    """max_j |sqrt(q_j) - r_j| (m) from squared leg lengths q_j; NaN if any term is NaN."""
    d1 = abs(math.sqrt(max(q1, 0.0)) - r1)
    d2 = abs(math.sqrt(max(q2, 0.0)) - r2)
    d3 = abs(math.sqrt(max(q3, 0.0)) - r3)
    return np.nan if ((d1 != d1) | (d2 != d2) | (d3 != d3)) else max(d1, max(d2, d3))


@njit(cache=True)
def _residual_cs(L, l, r1, r2, r3, Z, cb, sb, cl, sl):
    """max_j |r_j(pose) - r_j| (m) from cos/sin of the angles; NaN if any term is NaN."""
    q1, q2, q3 = _legs_sq(L, l, Z, cb, sb, cl, sl)
    return _residual_sq(q1, q2, q3, r1, r2, r3)


@njit(cache=True)
def _residual(L, l, r1, r2, r3, Z, b, lam):
    return _residual_cs(L, l, r1, r2, r3, Z, math.cos(b), math.sin(b), math.cos(lam), math.sin(lam))


@njit(cache=True)
def _pose_distance(a0, a1, a2, b0, b1, b2, L):
    """module_fk._pose_distance: max(|dZ|/L, wrapped angle differences)."""
    dz = abs((a0 - b0) / L)
    da = max(_angle_gap(a1 - b1), _angle_gap(a2 - b2))
    return max(dz, da)
