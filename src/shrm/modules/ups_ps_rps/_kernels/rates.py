"""Compiled rates of each module's transform M (m_i1 -> m_i0) per unit rate of its pose
coordinates (Z, beta, lambda): what ``kernels().local_rates`` gives the fast redundancy route
(:meth:`shrm.modules.base.ModuleType.kernels`), in place of central differences of the frames.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from ..conventions import platform_rotation_rates_cs
from ....numerics._kernels.bind import compiled

_rotation_rates = compiled(platform_rotation_rates_cs, inline="always")


@njit(cache=True)
def local_rates(poses, dR, dp):
    """dR (n, 3, 9), dp (n, 3, 3): d M_k / d pose_kj of modules k at poses (n, 3) (Z m, beta,
    lambda rad): the rotation's derivative (row-major, per unit coordinate) and the origin's
    (m per unit coordinate), in m_k0.  The origin (0, 0, Z) moves with Z only, the rotation
    Rx(beta) Ry(lambda) with the angles only."""
    for k in range(poses.shape[0]):
        b, lam = poses[k, 1], poses[k, 2]
        r = _rotation_rates(math.cos(b), math.sin(b), math.cos(lam), math.sin(lam))
        for i in range(9):
            dR[k, 0, i], dR[k, 1, i], dR[k, 2, i] = 0.0, r[i], r[9 + i]
        for j in range(3):
            dp[k, j, 0], dp[k, j, 1], dp[k, j, 2] = 0.0, 0.0, 0.0
        dp[k, 0, 2] = 1.0
