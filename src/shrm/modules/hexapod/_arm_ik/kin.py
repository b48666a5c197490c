"""One 6-UPS module of the compiled hexapod arm IK: the pose's record (quaternion, frame, legs,
twist-form leg Jacobian), sigma_min (with a determinant bound that spares the SVD), the pose
distance, and the pose rates and module twists per unit leg rate.

The formulas of :mod:`..geometry` (quaternion, rotation, ik), :mod:`..jacobian`
(module_jacobian, left_jacobian, leg_sigma_min) and :mod:`..pose` (pose_distance) for one
module; each module's values live in one row of a record K (n, NK) whose fields
:data:`RECORD` declares.  Frames and units: :mod:`shrm.conventions` (R = R(m_i0 <- m_i1), o
the platform origin o_i in m_i0 (m); the twist [v at o_i; omega] in m_i0).

Imported only when numba is installed (extra ``fast``).
"""
import math

from numba import njit

from .._kernels.track import _distance_q, _quaternion, _sigma_min
from ..tolerances import HEXAPOD_SERIES_ANGLE

#: the fields of a module's row of the record K: the quaternion q (w, x, y, z) of the pose's
#: rotation vector, R (row-major), the origin o (m) and the twist-form leg Jacobian J (6 x 6
#: row-major, rows the legs [e_j, (R b_j) x e_j], :func:`..jacobian.module_jacobian`)
RECORD = (("q", 4), ("R", 9), ("o", 3), ("J", 36))


def _offsets(fields):
    out, at = [], 0
    for _, size in fields:
        out.append(at)
        at += size
    return tuple(out) + (at,)


_Q, _R, _O, _J, NK = _offsets(RECORD)


@njit(cache=True, error_model="numpy")
def _module(A, Bp, x, K, k, r):
    """Module k of joints A, Bp (6, 3) (m) at pose x (6,): q, R, o and J into K[k], its legs
    r_j = |R b_j + p - a_j| into r (6,) (m)."""
    _quaternion(x[3], x[4], x[5], K[k, _Q:_Q + 4])
    w, qx, qy, qz = K[k, _Q], K[k, _Q + 1], K[k, _Q + 2], K[k, _Q + 3]
    R00, R01, R02 = 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy)
    R10, R11, R12 = 2 * (qx * qy + w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w * qx)
    R20, R21, R22 = 2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), 1 - 2 * (qx * qx + qy * qy)
    for j in range(6):
        b0, b1, b2 = Bp[j, 0], Bp[j, 1], Bp[j, 2]
        u0, u1, u2 = R00 * b0 + R01 * b1 + R02 * b2, R10 * b0 + R11 * b1 + R12 * b2, R20 * b0 + R21 * b1 + R22 * b2
        d0, d1, d2 = u0 + x[0] - A[j, 0], u1 + x[1] - A[j, 1], u2 + x[2] - A[j, 2]
        rj = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        e0, e1, e2 = d0 / rj, d1 / rj, d2 / rj
        r[j] = rj
        c = _J + 6 * j
        K[k, c], K[k, c + 1], K[k, c + 2] = e0, e1, e2
        K[k, c + 3], K[k, c + 4], K[k, c + 5] = u1 * e2 - u2 * e1, u2 * e0 - u0 * e2, u0 * e1 - u1 * e0
    K[k, _R], K[k, _R + 1], K[k, _R + 2] = R00, R01, R02
    K[k, _R + 3], K[k, _R + 4], K[k, _R + 5] = R10, R11, R12
    K[k, _R + 6], K[k, _R + 7], K[k, _R + 8] = R20, R21, R22
    K[k, _O], K[k, _O + 1], K[k, _O + 2] = x[0], x[1], x[2]


@njit(cache=True, error_model="numpy")
def _scaled(K, k, size, Jm):
    """Module k's J with its angular columns over ``size`` (m) into Jm (6, 6) (pure number)."""
    iS = 1.0 / size
    for j in range(6):
        for a in range(6):
            Jm[j, a] = K[k, _J + 6 * j + a] * (iS if a >= 3 else 1.0)


@njit(cache=True, error_model="numpy")
def _det_bound(Jm, M):
    """A lower bound of sigma_min of Jm (6, 6): |det| (5 / |Jm|_F^2)^(5/2) (the arithmetic-geometric
    mean of the five larger squared singular values); det by elimination with partial pivoting
    on M (6, 6)."""
    fro = 0.0
    for i in range(6):
        for a in range(6):
            M[i, a] = Jm[i, a]
            fro += Jm[i, a] * Jm[i, a]
    det = 1.0
    for c in range(6):
        piv, big = c, abs(M[c, c])
        for i in range(c + 1, 6):
            if abs(M[i, c]) > big:
                piv, big = i, abs(M[i, c])
        if not big > 0.0:
            return 0.0
        if piv != c:
            for a in range(6):
                M[c, a], M[piv, a] = M[piv, a], M[c, a]
        det *= M[c, c]
        for i in range(c + 1, 6):
            g = M[i, c] / M[c, c]
            for a in range(c + 1, 6):
                M[i, a] -= g * M[c, a]
    return abs(det) * (5.0 / fro) ** 2.5


@njit(cache=True, error_model="numpy")
def _sigma(K, k, size, sing_tol, Jm, M, d):
    """sigma_min (pure number) of module k's scaled J (:func:`..jacobian.leg_sigma_min`) -- or,
    where the bound of :func:`_det_bound` already shows it >= sing_tol (> 0), that bound."""
    _scaled(K, k, size, Jm)
    if sing_tol > 0.0:
        b = _det_bound(Jm, M)
        if b >= sing_tol:
            return b
    return _sigma_min(Jm, 1.0, M, d)


@njit(cache=True, error_model="numpy")
def _dist(a, b, size, qa, qb):
    """:func:`..pose.pose_distance` of poses a, b (6,) (m, rad) of a module of ``size`` (m); qa,
    qb (4,) scratch."""
    _quaternion(b[3], b[4], b[5], qb)
    _quaternion(a[3], a[4], a[5], qa)
    return _distance_q(a, b, qb, qa, size)


@njit(cache=True, error_model="numpy")
def _left(x, k, Ls):
    """The left Jacobian J_l (3, 3) of the rotation vector x[3:6] into Ls[k]
    (:func:`..jacobian.left_jacobian`)."""
    r0, r1, r2 = x[3], x[4], x[5]
    t2 = r0 * r0 + r1 * r1 + r2 * r2
    t = math.sqrt(t2)
    if t < HEXAPOD_SERIES_ANGLE:
        a, b = 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0
    else:
        a, b = (1.0 - math.cos(t)) / t2, (t - math.sin(t)) / (t2 * t)
    # K = [rho]x, K^2 = rho rho^T - t^2 I
    Ls[k, 0, 0], Ls[k, 0, 1], Ls[k, 0, 2] = 1.0 + b * (r0 * r0 - t2), -a * r2 + b * r0 * r1, a * r1 + b * r0 * r2
    Ls[k, 1, 0], Ls[k, 1, 1], Ls[k, 1, 2] = a * r2 + b * r1 * r0, 1.0 + b * (r1 * r1 - t2), -a * r0 + b * r1 * r2
    Ls[k, 2, 0], Ls[k, 2, 1], Ls[k, 2, 2] = -a * r1 + b * r2 * r0, a * r0 + b * r2 * r1, 1.0 + b * (r2 * r2 - t2)


@njit(cache=True, error_model="numpy")
def _pose_rates(K, k, Ls, G, D):
    """D[k] (6, 6): D[k, j, q] the rate of pose coordinate q per unit rate of leg j, the inverse
    of the chart's leg Jacobian J T (T = [[I, 0], [0, J_l]], :func:`..jacobian.leg_jacobian`), by
    Gauss-Jordan elimination with partial pivoting on G (6, 12); False where J T is singular."""
    for i in range(6):
        for a in range(3):
            G[i, a] = K[k, _J + 6 * i + a]
            G[i, 3 + a] = (K[k, _J + 6 * i + 3] * Ls[k, 0, a] + K[k, _J + 6 * i + 4] * Ls[k, 1, a]
                           + K[k, _J + 6 * i + 5] * Ls[k, 2, a])
        for a in range(6):
            G[i, 6 + a] = 1.0 if a == i else 0.0
    for c in range(6):
        piv, big = c, abs(G[c, c])
        for i in range(c + 1, 6):
            if abs(G[i, c]) > big:
                piv, big = i, abs(G[i, c])
        if not big > 0.0:
            return False
        if piv != c:
            for a in range(12):
                G[c, a], G[piv, a] = G[piv, a], G[c, a]
        ip = 1.0 / G[c, c]
        for a in range(12):
            G[c, a] *= ip
        for i in range(6):
            if i != c:
                g = G[i, c]
                if g != 0.0:
                    for a in range(c, 12):
                        G[i, a] -= g * G[c, a]
    for q in range(6):
        for j in range(6):
            D[k, j, q] = G[q, 6 + j]
    return True


@njit(cache=True, error_model="numpy")
def _finite6(x):
    """Whether every entry of x (6,) is finite."""
    ok = True
    for a in range(6):
        ok = ok and math.isfinite(x[a])
    return ok

