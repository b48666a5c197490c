"""Compiled point rows of 3-RPS modules (:func:`..jacobian.module_point_rows`), written into the
caller's arrays: what ``kernels().point_rows`` gives the compiled inverse dynamics
(:mod:`shrm.dynamics.compiled`).

Per module at a pose (Z, beta, lambda) (:mod:`..geometry`): R(m_i0 <- m_i1) = Rx(beta)
Ry(lambda) Rz(gamma), gamma = -2 atan(tan(beta/2) tan(lambda/2)); o_i = (x, y, Z) with
(x, y) = -(2 l / 3) sum_j w_j (w_j . R u_j); rows 0-2 the legs A_j -> B_j (unit, 1/r_j) at the
arms d_j = l R u_j = B_j - o_i, rows 3-5 the R joints' fixed axes w_j (inverse length 0) at the
same arms; l signed (a twisted mode).  Imported only when numba is installed (extra ``fast``).
Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ..geometry import U, W


@njit(cache=True, error_model="numpy")
def _rotation(b, lam):
    """R(m_i0 <- m_i1) (row-major 9-tuple) at tilt (beta, lambda) (rad) of the upright family."""
    g = -2.0 * math.atan(math.tan(0.5 * b) * math.tan(0.5 * lam))
    cb, sb, cl, sl, cg, sg = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam), math.cos(g), math.sin(g)
    return (cl * cg, -cl * sg, sl,
            sb * sl * cg + cb * sg, cb * cg - sb * sl * sg, -sb * cl,
            sb * sg - cb * sl * cg, cb * sl * sg + sb * cg, cb * cl)


@njit(cache=True, error_model="numpy")
def _rows(L, l, Z, b, lam, nrm, arm, inv):
    """The point rows of one module (m_i0): nrm, arm (6, 3), inv (6,)."""
    R = _rotation(b, lam)
    x = y = 0.0
    for j in range(3):
        ux, uy = U[j, 0], U[j, 1]                       # u_j has no z component
        ru0, ru1, ru2 = R[0] * ux + R[1] * uy, R[3] * ux + R[4] * uy, R[6] * ux + R[7] * uy
        arm[j, 0], arm[j, 1], arm[j, 2] = l * ru0, l * ru1, l * ru2
        arm[3 + j, 0], arm[3 + j, 1], arm[3 + j, 2] = l * ru0, l * ru1, l * ru2
        c = W[j, 0] * ru0 + W[j, 1] * ru1 + W[j, 2] * ru2
        x += c * W[j, 0]
        y += c * W[j, 1]
        nrm[3 + j, 0], nrm[3 + j, 1], nrm[3 + j, 2] = W[j, 0], W[j, 1], W[j, 2]
        inv[3 + j] = 0.0
    x, y = -(2.0 / 3.0) * l * x, -(2.0 / 3.0) * l * y
    for j in range(3):
        e0, e1, e2 = x + arm[j, 0] - L * U[j, 0], y + arm[j, 1] - L * U[j, 1], Z + arm[j, 2]
        r = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
        nrm[j, 0], nrm[j, 1], nrm[j, 2] = e0 / r, e1 / r, e2 / r
        inv[j] = 1.0 / r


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
