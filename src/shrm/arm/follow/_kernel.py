"""The compiled part of a follow-the-leader iteration (:mod:`.fit`, the same arithmetic as its
numpy route): from the frames of the perturbed poses (the type's compiled ``arm_frames``), the
residual rows, the cost and the Gauss-Newton step in one call.

Scratch (the caller's, sized once per arm by :class:`.fit.ChainFit`): R (m + 1, M) the
residuals, m the free pose coordinates and M = 6 n + n dof.
"""
import math

import numpy as np
from numba import njit

from ...tolerances import FOLLOW_NULL_FLOOR


@njit(cache=True)
def _residual(B, P, a, bT, pT, lo, hi, size, mask, x, t, wt, ws, r, legs):
    """Residual row r (M,) of frame set ``a`` and its legs (n, dof) (m) (:meth:`.fit.ChainFit.residual`)."""
    n, dof = mask.shape
    for k in range(n):
        L = size[k]
        z0, z1, z2 = P[a, k, 0, 2], P[a, k, 1, 2], P[a, k, 2, 2]
        for i in range(3):
            r[3 * k + i] = (P[a, k, i, 3] - x[k, i]) / L
        r[3 * n + 3 * k] = wt * (z1 * t[k, 2] - z2 * t[k, 1])
        r[3 * n + 3 * k + 1] = wt * (z2 * t[k, 0] - z0 * t[k, 2])
        r[3 * n + 3 * k + 2] = wt * (z0 * t[k, 1] - z1 * t[k, 0])
        for j in range(dof):
            s = 0.0
            for i in range(3):
                ca = B[a, k, i, 3] + B[a, k, i, 0] * bT[k, 0, j] + B[a, k, i, 1] * bT[k, 1, j] + B[a, k, i, 2] * bT[k, 2, j]
                cp = P[a, k, i, 3] + P[a, k, i, 0] * pT[k, 0, j] + P[a, k, i, 1] * pT[k, 1, j] + P[a, k, i, 2] * pT[k, 2, j]
                s += (cp - ca) * (cp - ca)
            d = math.sqrt(s)
            legs[k, j] = d
            over = max(d - hi[k, j], 0.0) + min(d - lo[k, j], 0.0)
            r[6 * n + k * dof + j] = ws * over / L if mask[k, j] else 0.0


@njit(cache=True)
def _gn_step(R, h, m, damp):
    """The Gauss-Newton step (m,) of residual rows R (m + 1, M) (forward differences)."""
    M = R.shape[1]
    J = np.empty((m, M))
    for j in range(m):
        for i in range(M):
            J[j, i] = (R[j + 1, i] - R[0, i]) / h[j]
    H = J @ J.T
    top = 0.0
    for j in range(m):
        H[j, j] *= 1.0 + damp
        top = max(top, H[j, j])
    for j in range(m):  # (FOLLOW_NULL_FLOOR, as fit.ChainFit.evaluate's step)
        H[j, j] = max(H[j, j], FOLLOW_NULL_FLOOR * top) if top > 0.0 else 1.0
    return -np.linalg.solve(H, J @ R[0])


@njit(cache=True)
def gn_rows(B, P, bT, pT, lo, hi, size, mask, x, t, wt, ws, h, damp, R, legs0):
    """The cost (sum of squares) of frame set 0, its legs into legs0 (n, dof) (m), and the
    Gauss-Newton step (m,) from the residual rows R (m + 1, M) of all the sets, filled here."""
    legs = np.empty_like(legs0)
    m = h.size
    for a in range(m + 1):
        _residual(B, P, a, bT, pT, lo, hi, size, mask, x, t, wt, ws, R[a], legs)
        if a == 0:
            legs0[:] = legs
    return np.sum(R[0] * R[0]), _gn_step(R, h, m, damp)
