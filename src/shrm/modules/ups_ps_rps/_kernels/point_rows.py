"""Compiled point rows of 2-UPS/PS+RPS modules (:func:`..jacobian.module_point_rows`), written
into the caller's arrays: what ``kernels().point_rows`` gives the compiled inverse dynamics
(:mod:`shrm.dynamics.compiled`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ..conventions import platform_rotation_cs
from ....numerics._kernels.bind import compiled
from ..jacobian import LEG_DIRECTIONS, leg_row_cs

_platform_rotation = compiled(platform_rotation_cs, inline="always")
_leg_row = compiled(leg_row_cs, inline="always")


@njit(cache=True)
def _rows(L, l, Z, b, lam, nrm, arm, inv):
    """The point rows of one module (m_i0): nrm, arm (6, 3), inv (6,)."""
    R00, R01, R02, R10, R11, R12, R20, R21, R22 = _platform_rotation(math.cos(b), math.sin(b), math.cos(lam),
                                                                     math.sin(lam))
    for i in range(6):
        inv[i] = 0.0
        for a in range(3):
            nrm[i, a] = 0.0
            arm[i, a] = 0.0
    for j in range(3):
        ux, uy = LEG_DIRECTIONS[j]
        d0, d1, d2, m0, m1, m2, ex, ey, ez = _leg_row(L, l, Z, R00, R01, R10, R11, R20, R21, ux, uy)
        nrm[j, 0], nrm[j, 1], nrm[j, 2] = d0, d1, d2
        arm[j, 0], arm[j, 1], arm[j, 2] = ex, ey, ez
        dx, dy, dz = ex - L * ux, ey - L * uy, ez + Z
        inv[j] = 1.0 / math.sqrt(dx * dx + dy * dy + dz * dz)
        if j == 1:  # the RPS leg's force along X through B_2
            arm[5, 0], arm[5, 1], arm[5, 2] = ex, ey, ez
    nrm[3, 0] = 1.0  # the PS leg's X and Y through o_i
    nrm[4, 1] = 1.0
    nrm[5, 0] = 1.0


@njit(cache=True)
def _batch(L, l, poses, at, nrm, arm, inv):
    """Point rows of B samples of k modules: L, l (k,), poses (B, k, 3) into rows ``at[m]`` of
    nrm, arm (B, n, 6, 3), inv (B, n, 6)."""
    for s in range(poses.shape[0]):
        for m in range(poses.shape[1]):
            q = at[m]
            _rows(L[m], l[m], poses[s, m, 0], poses[s, m, 1], poses[s, m, 2], nrm[s, q], arm[s, q], inv[s, q])


def point_rows(mod, poses, at, nrm, arm, inv):
    """The point rows of the stacked module ``mod`` (k modules) at poses (B, k, 3) written into
    the rows ``at`` (k,) of nrm, arm (B, n, 6, 3) and inv (B, n, 6) (m_i0; 1/m)."""
    k = poses.shape[1]
    L = np.ascontiguousarray(np.broadcast_to(np.asarray(mod.L, float), (k,)))
    l = np.ascontiguousarray(np.broadcast_to(np.asarray(mod.l, float), (k,)))
    _batch(L, l, np.ascontiguousarray(poses, dtype=float), np.asarray(at, np.int64), nrm, arm, inv)
