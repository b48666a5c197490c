"""The task of the compiled whole-arm IK: the leg-to-end Jacobian (:func:`_columns`, built in
O(n) from the modules' leg Jacobians) and the task error (:func:`_error`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from .....numerics._kernels.bind import compiled
from .....arm.ik.formulas import norm3_cs, rotation_vector_cs
from ...end_column import leg_end_column_cs

_rotation_vector = compiled(rotation_vector_cs, inline="always")
_norm3 = compiled(norm3_cs, inline="always")
_leg_end_column = compiled(leg_end_column_cs, inline="always")


@njit(cache=True, error_model="numpy")
def _columns(JR, legs, cs, B, P, rho, C, D):
    """The leg-to-end Jacobian C (n, 3, 6): C[k, j] the end twist (m_10, v at o_n; the omega rows
    times rho, m/rad) per unit rate of leg j of module k, from the modules' leg Jacobians JR
    (n, 9) and the frames B, P (1, n, 4, 4); and D (n, 3, 3): D[k, j] the pose rate (dZ, dbeta,
    dlambda) of module k per unit rate of its leg j."""
    n = legs.shape[0]
    e0, e1, e2 = P[0, n - 1, 0, 3], P[0, n - 1, 1, 3], P[0, n - 1, 2, 3]
    for k in range(n):  # (entries by index: a row view per module costs its reference counts)
        d0, d1, d2 = e0 - P[0, k, 0, 3], e1 - P[0, k, 1, 3], e2 - P[0, k, 2, 3]
        a, b, c = JR[k, 0], JR[k, 1], JR[k, 2]
        d, f, g = JR[k, 3], JR[k, 4], JR[k, 5]
        h, i, q = JR[k, 6], JR[k, 7], JR[k, 8]
        A0, A1, A2 = f * q - g * i, g * h - d * q, d * i - f * h  # cofactors of the first row
        idet = 1.0 / (a * A0 + b * A1 + c * A2)  # (the module is regular: its sigma_min >= sing_tol)
        # the inverse (adjugate / det): its column j is the pose rate per unit rate of leg j
        D[k, 0, 0], D[k, 0, 1], D[k, 0, 2] = A0 * idet, A1 * idet, A2 * idet
        D[k, 1, 0], D[k, 1, 1], D[k, 1, 2] = (c * i - b * q) * idet, (a * q - c * h) * idet, (b * h - a * i) * idet
        D[k, 2, 0], D[k, 2, 1], D[k, 2, 2] = (b * g - c * f) * idet, (c * d - a * g) * idet, (a * f - b * d) * idet
        for j in range(3):
            dZ, db, dl = D[k, j, 0], D[k, j, 1], D[k, j, 2]
            c = _leg_end_column(dZ, db, dl, cs[k, 0], cs[k, 1], B[0, k, 0, 0], B[0, k, 0, 1], B[0, k, 0, 2],
                                B[0, k, 1, 0], B[0, k, 1, 1], B[0, k, 1, 2], B[0, k, 2, 0], B[0, k, 2, 1],
                                B[0, k, 2, 2], d0, d1, d2)
            for q in range(3):
                C[k, j, q] = c[q]
                C[k, j, q + 3] = c[q + 3] * rho


@njit(cache=True, inline="always")
def _rt(T, E, i, j):
    """Entry (i, j) of R_T R_E^T (rotation parts of 4x4 transforms)."""
    return T[i, 0] * E[j, 0] + T[i, 1] * E[j, 1] + T[i, 2] * E[j, 2]


@njit(cache=True, error_model="numpy")
def _error(P, target, full, rho, e):
    """The task error e (6,) = [p_t - p_n (m); rho rotvec(R_t R_n^T)] (only e[:3] when not
    ``full``) from the frames P (1, n, 4, 4); returns (|position error| m, angle rad, merit
    |e|**2)."""
    n = P.shape[1]
    E = P[0, n - 1]
    for q in range(3):
        e[q] = target[q, 3] - E[q, 3]
    perr = _norm3(e[0], e[1], e[2])
    if not full:
        e[3] = e[4] = e[5] = 0.0
        return perr, 0.0, perr * perr
    v0, v1, v2 = _rotation_vector(_rt(target, E, 0, 0), _rt(target, E, 0, 1), _rt(target, E, 0, 2),
                                  _rt(target, E, 1, 0), _rt(target, E, 1, 1), _rt(target, E, 1, 2),
                                  _rt(target, E, 2, 0), _rt(target, E, 2, 1), _rt(target, E, 2, 2))
    e[3], e[4], e[5] = rho * v0, rho * v1, rho * v2
    oerr = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    return perr, oerr, perr * perr + (rho * oerr) ** 2
