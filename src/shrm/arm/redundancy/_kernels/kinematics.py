"""Compiled kinematics of the fast route, from frames the module type computes.

Inputs: the frames (base2world B, platform2world F, (n, 4, 4), m_10, m) of the arm at its poses
q (n, dof), and at q + h_j e_j and q - h_j e_j for each coordinate j (Bp, Fp, Bm, Fm (dof, n, 4,
4): coordinate j of every module moved at once, which is enough since a module's own transform
M_k = B_k^-1 F_k depends on its own pose only).  From them:

- twists: per unit rate of coordinate j of module k, the velocity V[k, j] of o_k and the angular
  velocity W[k, j] (m_10) with the modules below held, from dM = d M_k / d q_kj (rotation dR,
  origin dp, m_k0): W = R_Bk vex(dR R^T), V = R_Bk dp, where dM is the type's own
  (``kernels().local_rates``, :func:`twists_of`) or the central difference
  (M_k(+) - M_k(-)) / (2 h_j) of the frames (:func:`differences`);
- the actuated legs r (n, dof) = |M_k b_i - a_i| (the distance between the leg's joint centres,
  a_i in m_k0, b_i in m_k1) and their Jacobian Jr (n, dof, dof) = u_i^T (dR b_i + dp);
- the task: the end's error e (6,) = (p_target - o_n, rotation vector of R_target R_n^T), m_10,
  and its Jacobian C (6, n dof) = [V + W x (o_n - o_m); W];
- the body at q: the legs' segments (ends a in body k, b in body k + 1) and the discs.
"""
import math

from numba import njit

from ....tolerances import SCENE_NORM_FLOOR

from .shapes import DISC, E1, E2, KIND, P, Q, RAD


@njit(cache=True, inline="always")
def _local(B, F, k):
    """M_k = B_k^-1 F_k: rotation (3, 3 as a 9-tuple row-major) and origin (3-tuple), m_k0."""
    R = (B[k, 0, 0] * F[k, 0, 0] + B[k, 1, 0] * F[k, 1, 0] + B[k, 2, 0] * F[k, 2, 0],
         B[k, 0, 0] * F[k, 0, 1] + B[k, 1, 0] * F[k, 1, 1] + B[k, 2, 0] * F[k, 2, 1],
         B[k, 0, 0] * F[k, 0, 2] + B[k, 1, 0] * F[k, 1, 2] + B[k, 2, 0] * F[k, 2, 2],
         B[k, 0, 1] * F[k, 0, 0] + B[k, 1, 1] * F[k, 1, 0] + B[k, 2, 1] * F[k, 2, 0],
         B[k, 0, 1] * F[k, 0, 1] + B[k, 1, 1] * F[k, 1, 1] + B[k, 2, 1] * F[k, 2, 1],
         B[k, 0, 1] * F[k, 0, 2] + B[k, 1, 1] * F[k, 1, 2] + B[k, 2, 1] * F[k, 2, 2],
         B[k, 0, 2] * F[k, 0, 0] + B[k, 1, 2] * F[k, 1, 0] + B[k, 2, 2] * F[k, 2, 0],
         B[k, 0, 2] * F[k, 0, 1] + B[k, 1, 2] * F[k, 1, 1] + B[k, 2, 2] * F[k, 2, 1],
         B[k, 0, 2] * F[k, 0, 2] + B[k, 1, 2] * F[k, 1, 2] + B[k, 2, 2] * F[k, 2, 2])
    d0, d1, d2 = F[k, 0, 3] - B[k, 0, 3], F[k, 1, 3] - B[k, 1, 3], F[k, 2, 3] - B[k, 2, 3]
    p = (B[k, 0, 0] * d0 + B[k, 1, 0] * d1 + B[k, 2, 0] * d2, B[k, 0, 1] * d0 + B[k, 1, 1] * d1 + B[k, 2, 1] * d2,
         B[k, 0, 2] * d0 + B[k, 1, 2] * d1 + B[k, 2, 2] * d2)
    return R, p


@njit(cache=True, inline="always")
def _skew_part(dR, k, j, R0, a, b):
    """(dR R0^T)[a, b] of coordinate j of module k."""
    return dR[k, j, 3 * a] * R0[3 * b] + dR[k, j, 3 * a + 1] * R0[3 * b + 1] + dR[k, j, 3 * a + 2] * R0[3 * b + 2]


@njit(cache=True)
def differences(B, F, Bp, Fp, Bm, Fm, h, dR, dp):
    """dR (n, dof, 9), dp (n, dof, 3): dM of each coordinate by central differences of the
    frames (module docstring), m_k0."""
    n, dof = dR.shape[0], dR.shape[1]
    for k in range(n):
        for j in range(dof):
            Rp, pp = _local(Bp[j], Fp[j], k)
            Rm, pm = _local(Bm[j], Fm[j], k)
            for i in range(9):
                dR[k, j, i] = (Rp[i] - Rm[i]) / (2.0 * h[k, j])
            for i in range(3):
                dp[k, j, i] = (pp[i] - pm[i]) / (2.0 * h[k, j])


@njit(cache=True)
def twists_of(B, F, dR, dp, V, W):
    """V, W (n, dof, 3) (module docstring) from dR (n, dof, 9), dp (n, dof, 3), m_k0."""
    n, dof = V.shape[0], V.shape[1]
    for k in range(n):
        R0, _ = _local(B, F, k)
        for j in range(dof):
            # omega^ = dR R^T (m_k0): omega = (S21, S02, S10)
            w = (0.5 * (_skew_part(dR, k, j, R0, 2, 1) - _skew_part(dR, k, j, R0, 1, 2)),
                 0.5 * (_skew_part(dR, k, j, R0, 0, 2) - _skew_part(dR, k, j, R0, 2, 0)),
                 0.5 * (_skew_part(dR, k, j, R0, 1, 0) - _skew_part(dR, k, j, R0, 0, 1)))
            for a in range(3):
                W[k, j, a] = B[k, a, 0] * w[0] + B[k, a, 1] * w[1] + B[k, a, 2] * w[2]
                V[k, j, a] = B[k, a, 0] * dp[k, j, 0] + B[k, a, 1] * dp[k, j, 1] + B[k, a, 2] * dp[k, j, 2]


@njit(cache=True)
def no_local_rates(poses, dR, dp):
    """The ``local_rates`` passed for a type that has none (never called: the twists are then
    :func:`differences`)."""


@njit(cache=True)
def legs(B, F, LA, LB, dR, dp, r, Jr):
    """Actuated legs r (n, dof) (m) between joint centres LA (m_k0), LB (m_k1) (n, dof, 3), and
    Jr (n, dof, dof) = d r / d pose (from dR, dp of :func:`twists`; skipped when dR is empty)."""
    n, dof = r.shape
    for k in range(n):
        R, p = _local(B, F, k)
        for i in range(dof):
            u = (R[0] * LB[k, i, 0] + R[1] * LB[k, i, 1] + R[2] * LB[k, i, 2] + p[0] - LA[k, i, 0],
                 R[3] * LB[k, i, 0] + R[4] * LB[k, i, 1] + R[5] * LB[k, i, 2] + p[1] - LA[k, i, 1],
                 R[6] * LB[k, i, 0] + R[7] * LB[k, i, 1] + R[8] * LB[k, i, 2] + p[2] - LA[k, i, 2])
            r[k, i] = math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
            if dR.shape[0] == 0:
                continue
            for j in range(dof):
                s = 0.0
                for a in range(3):
                    s += u[a] * (dR[k, j, 3 * a] * LB[k, i, 0] + dR[k, j, 3 * a + 1] * LB[k, i, 1]
                                 + dR[k, j, 3 * a + 2] * LB[k, i, 2] + dp[k, j, a])
                Jr[k, i, j] = s / r[k, i]


@njit(cache=True, inline="always")
def _rt(target, F, k, i, j):
    """(R_target R_k^T)[i, j]."""
    return target[i, 0] * F[k, j, 0] + target[i, 1] * F[k, j, 1] + target[i, 2] * F[k, j, 2]


@njit(cache=True)
def task(F, target, full, V, W, e, C):
    """The end's error e (6,) (m, rad; m_10; rows 3-5 zero for a point target) and Jacobian C
    (6, n dof) (module docstring)."""
    n, dof = V.shape[0], V.shape[1]
    on = (F[n - 1, 0, 3], F[n - 1, 1, 3], F[n - 1, 2, 3])
    for a in range(3):
        e[a] = target[a, 3] - on[a]
        e[3 + a] = 0.0
    if full:
        v = (0.5 * (_rt(target, F, n - 1, 2, 1) - _rt(target, F, n - 1, 1, 2)),   # of E = R_target R_n^T
             0.5 * (_rt(target, F, n - 1, 0, 2) - _rt(target, F, n - 1, 2, 0)),
             0.5 * (_rt(target, F, n - 1, 1, 0) - _rt(target, F, n - 1, 0, 1)))
        s = math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
        c = 0.5 * (_rt(target, F, n - 1, 0, 0) + _rt(target, F, n - 1, 1, 1) + _rt(target, F, n - 1, 2, 2) - 1.0)
        ang = math.atan2(s, c)
        f = ang / s if s > SCENE_NORM_FLOOR else 1.0
        for a in range(3):
            e[3 + a] = f * v[a]
    for m in range(n):
        r = (on[0] - F[m, 0, 3], on[1] - F[m, 1, 3], on[2] - F[m, 2, 3])
        for j in range(dof):
            c = m * dof + j
            C[0, c] = V[m, j, 0] + W[m, j, 1] * r[2] - W[m, j, 2] * r[1]
            C[1, c] = V[m, j, 1] + W[m, j, 2] * r[0] - W[m, j, 0] * r[2]
            C[2, c] = V[m, j, 2] + W[m, j, 0] * r[1] - W[m, j, 1] * r[0]
            for a in range(3):
                C[3 + a, c] = W[m, j, a] if full else 0.0


@njit(cache=True)
def body(B, F, smod, SAl, SBl, dmod, drad, SA, SB, D, o):
    """The body at one pose (m_10): segment ends SA, SB (S, 3) from their joint centres SAl (in
    m_k0), SBl (in m_k1) of modules smod (S,); disc rows D (Dn, ROW) of modules dmod with radii
    drad; platform origins o (n, 3)."""
    for k in range(F.shape[0]):
        for a in range(3):
            o[k, a] = F[k, a, 3]
    for s in range(smod.shape[0]):
        k = smod[s]
        for a in range(3):
            SA[s, a] = B[k, a, 0] * SAl[s, 0] + B[k, a, 1] * SAl[s, 1] + B[k, a, 2] * SAl[s, 2] + B[k, a, 3]
            SB[s, a] = F[k, a, 0] * SBl[s, 0] + F[k, a, 1] * SBl[s, 1] + F[k, a, 2] * SBl[s, 2] + F[k, a, 3]
    for d in range(dmod.shape[0]):
        k = dmod[d]
        D[d, :] = 0.0
        D[d, KIND], D[d, RAD] = DISC, drad[d]
        for a in range(3):
            D[d, P + a], D[d, Q + a] = F[k, a, 3], F[k, a, 2]
            D[d, E1 + a], D[d, E2 + a] = F[k, a, 0], F[k, a, 1]
