"""Compiled leg equations, leg residuals and the pose distance (shared formulas, compiled).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from ....numerics._kernels.angles import _angle_gap
from ....numerics._kernels.bind import compiled
from ..ik import legs_squared_cs, legs_squared_jacobian_cs
from ..polish import residual_sq_cs
from ..pose import pose_distance_cs

#: the leg equations and their Jacobian (ik.py), the leg residual (polish.py) and the pose
#: distance (pose.py): the shared formulas, compiled for scalars
_legs_sq = compiled(legs_squared_cs)
_legs_sq_jac = compiled(legs_squared_jacobian_cs)
_residual_sq = compiled(residual_sq_cs, inline="always")
_pose_distance = compiled(pose_distance_cs, angle_gap=_angle_gap)


@njit(cache=True)
def _legs_sq_jacobian(L, l, Z, cb, sb, cl, sl, J):
    """_legs_sq_jac into J (9,)."""
    J[0], J[1], J[2], J[3], J[4], J[5], J[6], J[7], J[8] = _legs_sq_jac(L, l, Z, cb, sb, cl, sl)


@njit(cache=True)
def _residual_cs(L, l, r1, r2, r3, Z, cb, sb, cl, sl):
    """max_j |r_j(pose) - r_j| (m) from cos/sin of the angles; NaN if any term is NaN."""
    q1, q2, q3 = _legs_sq(L, l, Z, cb, sb, cl, sl)
    return _residual_sq(q1, q2, q3, r1, r2, r3)


@njit(cache=True)
def _residual(L, l, r1, r2, r3, Z, b, lam):
    """max_j |r_j(pose) - r_j| (m) of the pose (Z, b, lam)."""
    return _residual_cs(L, l, r1, r2, r3, Z, math.cos(b), math.sin(b), math.cos(lam), math.sin(lam))
