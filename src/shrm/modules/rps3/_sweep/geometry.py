"""One 3-RPS module, compiled: its frame, legs, Jacobians and sigma_min.

The arithmetic of :mod:`..geometry` (the pose chart, the parasitic motion) and :mod:`..jacobian`
(the twist map, the 6x6 module Jacobian, the leg Jacobian d r / d(Z, beta, lambda)), written
for one module at a time with scalars and small scratch arrays (Newton on the legs is the
type's, :func:`.._arm_ik.branch._newton_cs`); equal to them to rounding (tests/test_rps3_sweep.py).  Pose (Z m,
beta rad, lambda rad); legs m; frames m_i0 (:mod:`shrm.conventions`).
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.linalg import _sigma_min3_near
from ..geometry import U as _U, W as _W

#: u_j and w_j = z x u_j (rows j) of :mod:`..geometry`, as constants of the kernels
U = np.ascontiguousarray(_U)
W = np.ascontiguousarray(_W)


@njit(cache=True, inline="always", error_model="numpy")
def module_state(L, l, Z, b, lam, R, o, RU, e, r, T):
    """The state of a module L, l (m; l signed, :mod:`..geometry`) at a pose: R = R(m_i0 <- m_i1)
    (3, 3), the centre o (3,) (m, m_i0), l R u_j (RU (3, 3), rows j, m), the unit legs e_j (3, 3)
    (A_j -> B_j), the leg lengths r (3,) (m) and the trigonometry of the pose T (6,)
    (tan(beta/2), tan(lambda/2), cos beta, sin beta, cos lambda, sin lambda) for
    :func:`leg_jacobian`.  The yaw gamma = -2 atan(t), t = tan(beta/2) tan(lambda/2), enters by
    cos gamma = (1 - t^2) / (1 + t^2), sin gamma = -2 t / (1 + t^2)."""
    tb, tl = math.tan(0.5 * b), math.tan(0.5 * lam)
    cb, sb, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
    T[0], T[1], T[2], T[3], T[4], T[5] = tb, tl, cb, sb, cl, sl
    t = tb * tl
    q = 1.0 / (1.0 + t * t)
    cg, sg = (1.0 - t * t) * q, -2.0 * t * q
    m00, m01, m02 = cl, 0.0, sl
    m10, m11, m12 = sb * sl, cb, -sb * cl
    m20, m21, m22 = -cb * sl, sb, cb * cl
    R[0, 0], R[0, 1], R[0, 2] = m00 * cg + m01 * sg, -m00 * sg + m01 * cg, m02
    R[1, 0], R[1, 1], R[1, 2] = m10 * cg + m11 * sg, -m10 * sg + m11 * cg, m12
    R[2, 0], R[2, 1], R[2, 2] = m20 * cg + m21 * sg, -m20 * sg + m21 * cg, m22
    x, y = 0.0, 0.0
    for j in range(3):
        for a in range(3):
            RU[j, a] = R[a, 0] * U[j, 0] + R[a, 1] * U[j, 1] + R[a, 2] * U[j, 2]
        c = W[j, 0] * RU[j, 0] + W[j, 1] * RU[j, 1] + W[j, 2] * RU[j, 2]
        x += c * W[j, 0]
        y += c * W[j, 1]
    o[0], o[1], o[2] = -(2.0 / 3.0) * l * x, -(2.0 / 3.0) * l * y, Z
    for j in range(3):
        s = 0.0
        for a in range(3):
            RU[j, a] *= l
            e[j, a] = o[a] + RU[j, a] - L * U[j, a]
            s += e[j, a] * e[j, a]
        r[j] = math.sqrt(s)
        for a in range(3):
            e[j, a] /= r[j]


@njit(cache=True, inline="always", error_model="numpy")
def leg_jacobian(l, T, RU, e, J):
    """d r_j / d(Z, beta, lambda) (J (9,), row-major, m/m and m/rad) from :func:`module_state`:
    e_j . v_k + (l R u_j x e_j) . omega_k over the columns k of the twist map
    (:func:`..jacobian.twist_map`)."""
    tb, tl, cb, sb, cl, sl = T[0], T[1], T[2], T[3], T[4], T[5]
    D = 1.0 + tb * tb * tl * tl
    gb, gl = -tl * (1.0 + tb * tb) / D, -tb * (1.0 + tl * tl) / D
    ez0, ez1, ez2 = sl, -sb * cl, cb * cl
    il = 1.0 / l
    for k in range(3):
        if k == 0:
            w0, w1, w2 = 0.0, 0.0, 0.0
        elif k == 1:
            w0, w1, w2 = 1.0 + gb * ez0, gb * ez1, gb * ez2
        else:
            w0, w1, w2 = gl * ez0, cb + gl * ez1, sb + gl * ez2
        vx, vy = 0.0, 0.0
        for j in range(3):
            u0, u1, u2 = RU[j, 0] * il, RU[j, 1] * il, RU[j, 2] * il
            c = W[j, 0] * (w1 * u2 - w2 * u1) + W[j, 1] * (w2 * u0 - w0 * u2) + W[j, 2] * (w0 * u1 - w1 * u0)
            vx += c * W[j, 0]
            vy += c * W[j, 1]
        vx, vy, vz = -(2.0 / 3.0) * l * vx, -(2.0 / 3.0) * l * vy, (1.0 if k == 0 else 0.0)
        for j in range(3):
            a0, a1, a2 = RU[j, 0], RU[j, 1], RU[j, 2]
            e0, e1, e2 = e[j, 0], e[j, 1], e[j, 2]
            J[3 * j + k] = (e0 * vx + e1 * vy + e2 * vz + (a1 * e2 - a2 * e1) * w0 + (a2 * e0 - a0 * e2) * w1
                            + (a0 * e1 - a1 * e0) * w2)


@njit(cache=True, error_model="numpy")
def module_jacobian(RU, e, Jm):
    """The 6x6 module Jacobian (:func:`..jacobian.module_jacobian`) into Jm (6, 6): rows j
    [e_j, l R u_j x e_j], rows 3 + j [w_j, l R u_j x w_j], from :func:`module_state`."""
    for j in range(3):
        a0, a1, a2 = RU[j, 0], RU[j, 1], RU[j, 2]
        for row, v0, v1, v2 in ((j, e[j, 0], e[j, 1], e[j, 2]), (3 + j, W[j, 0], W[j, 1], W[j, 2])):
            Jm[row, 0], Jm[row, 1], Jm[row, 2] = v0, v1, v2
            Jm[row, 3], Jm[row, 4], Jm[row, 5] = a1 * v2 - a2 * v1, a2 * v0 - a0 * v2, a0 * v1 - a1 * v0


@njit(cache=True, inline="always", error_model="numpy")
def regularity(L, J, S, guess):
    """(sigma_min, det) of the leg Jacobian J (9,) with columns scaled by (1, 1/L, 1/L) (into S
    (9,)) (:func:`..jacobian.leg_sigma_min`; ``guess`` of sigma_min**2 or 0:
    linalg._sigma_min3_near)."""
    iL = 1.0 / L
    for i in range(3):
        S[3 * i] = J[3 * i]
        S[3 * i + 1] = J[3 * i + 1] * iL
        S[3 * i + 2] = J[3 * i + 2] * iL
    det = (S[0] * (S[4] * S[8] - S[5] * S[7]) - S[1] * (S[3] * S[8] - S[5] * S[6])
           + S[2] * (S[3] * S[7] - S[4] * S[6]))
    return _sigma_min3_near(S, guess), det


@njit(cache=True, inline="always", error_model="numpy")
def _gap(d):
    """|d| wrapped into [0, pi] (rad), as :func:`..pose._gap`."""
    d = abs(d)
    if d <= math.pi:
        return d
    g = d % (2.0 * math.pi)
    return min(g, 2.0 * math.pi - g)


@njit(cache=True, error_model="numpy")
def pose_distance(a0, a1, a2, b0, b1, b2, L):
    """:func:`..pose.pose_distance` of two poses (pure number)."""
    return max(abs(a0 - b0) / L, max(_gap(a1 - b1), _gap(a2 - b2)))
