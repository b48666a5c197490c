"""Compiled back-substitution of a real root Z to its six candidate poses (Eqs. 7a-7b).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from .legs import SQRT3, _legs_sq, _residual_sq
from .workspace import CV




@njit(cache=True)
def _job_candidates(L, l, r1, r2, r3, Z, q, cz, cv):
    """module_fk._candidates for job q (one real root Z, m), in the same order (two beta from
    Eq. 7b, each with lambda from Eq. 7a, +sqrt, -sqrt), before the normalisation of (cos
    lambda, sin lambda) (_candidate_residuals): candidate 6 q + k into cz[6 q + k] (Z) and
    cv[i * CV + 6 q + k] (i = 0..3: cos beta, sin beta, the unnormalised cos lambda, sin
    lambda)."""
    L2 = L * L
    R1 = r1 * r1 / L2
    R2 = r2 * r2 / L2
    R3 = r3 * r3 / L2
    lr = l / L
    z = Z / L
    P = R2 - z * z - 1 - lr * lr
    n0 = -2 * lr
    n1 = 2 * lr * z
    nn = n0 * n0 + n1 * n1
    p00 = n0 * (P / nn)
    p01 = n1 * (P / nn)
    h = math.sqrt(max(1 - P * P / nn, 0.0))
    sq = math.sqrt(nn)
    u0 = -n1 / sq
    u1 = n0 / sq
    Q = (3 * (z * z + 1 + lr * lr) - (R1 + R2 + R3)) / (3 * lr)
    for bi in range(2):
        sg = 1.0 if bi == 0 else -1.0
        c = p00 + sg * h * u0
        s = p01 + sg * h * u1
        nm = math.sqrt(c * c + s * s)
        c = c / nm
        s = s / nm
        cl = min(max(Q - c, -1.0), 1.0)
        den = SQRT3 * lr * (2 * z * c - s)
        sla = (R3 - R1) / den if den != 0.0 else np.nan
        if np.isfinite(sla):
            sla = min(max(sla, -1.0), 1.0)
        else:
            sla = 0.0
        slb = math.sqrt(1 - cl * cl)
        for j in range(3):
            k = 6 * q + 3 * bi + j
            cz[k] = Z
            cv[k] = c
            cv[CV + k] = s
            cv[2 * CV + k] = cl
            cv[3 * CV + k] = sla if j == 0 else (slb if j == 1 else -slb)


@njit(cache=True, error_model="numpy")
def _candidate_residuals(L, l, r1, r2, r3, cz, cv, nc):
    """Normalise (cos lambda, sin lambda) of candidates 0 .. nc - 1 (as module_fk._candidates) and put
    their leg residuals into cv[4 * CV + k]; one loop that vectorises (no branches, constant
    row offsets, unsigned indices)."""
    for k in range(np.uint64(nc)):
        Z = cz[k]
        c = cv[k]
        s = cv[np.uint64(CV) + k]
        cl = cv[np.uint64(2 * CV) + k]
        sl = cv[np.uint64(3 * CV) + k]
        hl = math.sqrt(cl * cl + sl * sl)
        pos = hl > 0.0
        ccl = cl / hl if pos else 1.0
        csl = sl / hl if pos else 0.0
        q1, q2, q3 = _legs_sq(L, l, Z, c, s, ccl, csl)
        cv[np.uint64(2 * CV) + k] = ccl
        cv[np.uint64(3 * CV) + k] = csl
        cv[np.uint64(4 * CV) + k] = _residual_sq(q1, q2, q3, r1, r2, r3)
