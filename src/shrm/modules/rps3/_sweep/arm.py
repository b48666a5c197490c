"""An arm of 3-RPS modules at N samples, compiled: the frames of the chain, the deflection maps,
cond of the leg-to-end Jacobian and the end stiffness, one sample after the other.

The arm's arithmetic (:func:`shrm.arm.fk.chain_frames`, :func:`shrm.arm.statics.maps_of`,
:func:`shrm.arm.statics.statics_of`) with this type's module Jacobian and springs
(:mod:`.geometry`, :mod:`..springs`); the linear algebra of the statics (6x6 inverses, the
condition numbers, the 3x3 eigenvalues) is the compiled sweep's
(:mod:`shrm.modules.ups_ps_rps._kernels.sweep`), so both types' sweeps define cond, the
SINGULAR_JACOBIAN test and the stiffness the same way.  Frames and units: :mod:`shrm.conventions`,
:mod:`shrm.sweep.evaluator`.
"""
import numpy as np
from numba import njit

from ....numerics._kernels.linalg import _cond_jacobi, _pair_order
from ...ups_ps_rps._kernels.frames import _twisted
from ...ups_ps_rps._kernels.sweep import (STATICS_OK, STATICS_REFER, STATICS_SINGULAR, _deflection_map, _eig3_min,
                                          _frobenius, _leg_cond)
from .cond import gram_cond
from .geometry import module_jacobian, module_state

__all__ = ["STATICS_OK", "STATICS_REFER", "STATICS_SINGULAR", "arm_kinematics", "arm_stiffness"]


@njit(cache=True, error_model="numpy")
def _chain(L, l, poses, s, ctw, stw, Rb, oc, Jm, Re, R, o, RU, e, r, T):
    """The frames of sample s (:func:`shrm.arm.fk.chain_frames`): base rotations Rb (n, 3, 3) =
    R(m_10 <- m_i0), platform centres oc (n, 3) in m_10 (m), the end rotation Re (3, 3), and the
    module Jacobians Jm (n, 6, 6) (m_i0)."""
    Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
    t0, t1, t2 = 0.0, 0.0, 0.0
    for k in range(poses.shape[1]):
        G00, G01, G02, G10, G11, G12, G20, G21, G22 = _twisted(Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22,
                                                               ctw[k], stw[k])
        Rb[k, 0, 0], Rb[k, 0, 1], Rb[k, 0, 2] = G00, G01, G02
        Rb[k, 1, 0], Rb[k, 1, 1], Rb[k, 1, 2] = G10, G11, G12
        Rb[k, 2, 0], Rb[k, 2, 1], Rb[k, 2, 2] = G20, G21, G22
        module_state(L[k], l[k], poses[s, k, 0], poses[s, k, 1], poses[s, k, 2], R, o, RU, e, r, T)
        module_jacobian(RU, e, Jm[k])
        t0 += G00 * o[0] + G01 * o[1] + G02 * o[2]
        t1 += G10 * o[0] + G11 * o[1] + G12 * o[2]
        t2 += G20 * o[0] + G21 * o[1] + G22 * o[2]
        Q00, Q01, Q02 = G00 * R[0, 0] + G01 * R[1, 0] + G02 * R[2, 0], G00 * R[0, 1] + G01 * R[1, 1] + G02 * R[2, 1], \
            G00 * R[0, 2] + G01 * R[1, 2] + G02 * R[2, 2]
        Q10, Q11, Q12 = G10 * R[0, 0] + G11 * R[1, 0] + G12 * R[2, 0], G10 * R[0, 1] + G11 * R[1, 1] + G12 * R[2, 1], \
            G10 * R[0, 2] + G11 * R[1, 2] + G12 * R[2, 2]
        Q20, Q21, Q22 = G20 * R[0, 0] + G21 * R[1, 0] + G22 * R[2, 0], G20 * R[0, 1] + G21 * R[1, 1] + G22 * R[2, 1], \
            G20 * R[0, 2] + G21 * R[1, 2] + G22 * R[2, 2]
        oc[k, 0], oc[k, 1], oc[k, 2] = t0, t1, t2
    Re[0, 0], Re[0, 1], Re[0, 2] = Q00, Q01, Q02
    Re[1, 0], Re[1, 1], Re[1, 2] = Q10, Q11, Q12
    Re[2, 0], Re[2, 1], Re[2, 2] = Q20, Q21, Q22


@njit(cache=True, error_model="numpy")
def arm_kinematics(L, l, poses, ok, ctw, stw, end_p, end_R):
    """End position end_p (N, 3) (m, m_10) and rotation end_R (N, 3, 3) of the samples with ok
    (N,) True, from poses (N, n, 3) of modules L, l (n,) (m) and the twists' cos/sin (n,)."""
    n = poses.shape[1]
    Rb, oc, Jm = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 6, 6))
    R, o, RU, e, r, T = np.empty((3, 3)), np.empty(3), np.empty((3, 3)), np.empty((3, 3)), np.empty(3), np.empty(6)
    for s in range(poses.shape[0]):
        if ok[s]:
            _chain(L, l, poses, s, ctw, stw, Rb, oc, Jm, end_R[s], R, o, RU, e, r, T)
            end_p[s, 0], end_p[s, 1], end_p[s, 2] = oc[n - 1, 0], oc[n - 1, 1], oc[n - 1, 2]


@njit(cache=True, inline="always", error_model="numpy")
def _inverse6(A, X, M):
    """X = A^-1 of a 6x6 matrix A by Gaussian elimination with partial pivoting on the copy M
    (the arithmetic of numerics._kernels.linalg._gesv with B = I, on 2-d arrays of a size known
    when compiled); False when A or X is not finite or a pivot is zero."""
    for i in range(6):
        for j in range(6):
            if not abs(A[i, j]) < np.inf:
                return False
            M[i, j] = A[i, j]
            X[i, j] = 1.0 if i == j else 0.0
    for c in range(6):
        p = c
        big = abs(M[c, c])
        for i in range(c + 1, 6):
            if abs(M[i, c]) > big:
                big = abs(M[i, c])
                p = i
        if big == 0.0:
            return False
        if p != c:
            for j in range(6):
                M[c, j], M[p, j] = M[p, j], M[c, j]
                X[c, j], X[p, j] = X[p, j], X[c, j]
        inv = 1.0 / M[c, c]
        for i in range(c + 1, 6):
            f = M[i, c] * inv
            if f != 0.0:
                for j in range(c + 1, 6):
                    M[i, j] -= f * M[c, j]
                for j in range(6):
                    X[i, j] -= f * X[c, j]
    for i in range(5, -1, -1):
        for j in range(6):
            t = X[i, j]
            for q in range(i + 1, 6):
                t -= M[i, q] * X[q, j]
            X[i, j] = t / M[i, i]
    for i in range(6):
        for j in range(6):
            if not abs(X[i, j]) < np.inf:
                return False
    return True


@njit(cache=True, error_model="numpy")
def _module_maps(Jm, Rb, oc, cond_max, Ji, M6, W6, d6, P6, G):
    """The deflection maps G (n, 6, 6) = J_R J^-1 from the module Jacobians Jm (n, 6, 6) and the
    frames (Rb, oc).  Returns 0, 1 where a module Jacobian has cond > cond_max (2-norm, as the
    2-UPS/PS+RPS sweep's: first bounded by |J|_F |J^-1|_F, then _cond_jacobi), or 2 where one
    cannot be inverted (G is then incomplete).  Ji, M6 (6, 6): the inverse and scratch."""
    n = Jm.shape[0]
    singular = 0
    for k in range(n):
        if not _inverse6(Jm[k], Ji, M6):
            return 2
        if not (_frobenius(Jm[k]) * _frobenius(Ji) <= cond_max) and not (_cond_jacobi(Jm[k], W6, d6, P6) <= cond_max):
            singular = 1
        _deflection_map(Ji, Rb[k], oc[n - 1, 0] - oc[k, 0], oc[n - 1, 1] - oc[k, 1], oc[n - 1, 2] - oc[k, 2], G[k])
    return singular


@njit(cache=True, error_model="numpy")
def _statics(G, legs, s, ES, EI, wrench, kp, C, K, M6, B3, defo):
    """C = sum_i G_i K_p,i^-1 G_i^T, K = C^-1 and the deflection C W (defo (6,)) of sample s
    (:func:`shrm.arm.statics.statics_of`) with the springs of :func:`..springs.spring_stiffness`
    (E S / r_j, 3 EI / r_j**3); returns (code, smallest eigenvalue of K[:3, :3] (N/m), of
    K[3:, 3:] (N m/rad))."""
    n = G.shape[0]
    for k in range(n):
        for j in range(3):
            r = legs[s, k, j]
            kp[k, j], kp[k, 3 + j] = ES[k] / r, 3.0 * EI[k] / (r * r * r)
        for j in range(6):
            if not (kp[k, j] > 0.0 and kp[k, j] < np.inf):
                return STATICS_REFER, np.nan, np.nan
            kp[k, j] = 1.0 / kp[k, j]
    for a in range(6):
        for b in range(a, 6):
            acc = 0.0
            for k in range(n):
                for q in range(6):
                    acc += G[k, a, q] * kp[k, q] * G[k, b, q]
            C[a, b] = acc
            C[b, a] = acc
    for a in range(6):
        acc = 0.0
        for b in range(6):
            if not abs(C[a, b]) < np.inf:
                return STATICS_REFER, np.nan, np.nan
            acc += C[a, b] * wrench[b]
        defo[a] = acc
    if not _inverse6(C, K, M6):
        return STATICS_REFER, np.nan, np.nan
    for a in range(6):
        if not (K[a, a] > 0.0 and K[a, a] < np.inf):
            return STATICS_REFER, np.nan, np.nan
        for b in range(a + 1, 6):
            v = 0.5 * (K[a, b] + K[b, a])
            K[a, b] = v
            K[b, a] = v
    return STATICS_OK, _eig3_min(K, 0, B3), _eig3_min(K, 3, B3)


@njit(cache=True, error_model="numpy")
def _cond(G, n, A, Rq, Rt, Wc, dc, Pc, M, d, e, v, p):
    """cond of the 6 x 3n leg-to-end Jacobian (shrm.sweep.evaluator): from its Gram matrix
    (:func:`.cond.gram_cond`) up to RPS3_SWEEP_GRAM_COND_MAX, else by the SVD of the compiled
    2-UPS/PS+RPS sweep (_leg_cond, which also decides SINGULAR_JACOBIAN)."""
    c = gram_cond(G, n, M, d, e, v, p) if 3 * n >= 6 else np.nan
    return c if c == c else _leg_cond(G, n, A, Rq, Rt, Wc, dc, Pc)


@njit(cache=True, error_model="numpy")
def arm_stiffness(L, l, poses, legs, ok, ctw, stw, ES, EI, wrench, cond_max, end_p, end_R, cond, kt, kr, defo,
                  code):
    """End pose, cond of the 6 x 3n leg-to-end Jacobian, the end stiffness's smallest
    translational and rotational eigenvalues and the deflection C W of the samples with ok (N,)
    True, and each one's ``code`` (STATICS_*; cond is set for STATICS_SINGULAR, the stiffness
    only for STATICS_OK), as :func:`shrm.modules.ups_ps_rps._kernels.sweep.arm_stiffness`.
    L, l (n,) m; poses (N, n, 3); legs (N, n, 3) m; ctw, stw (n,); ES (n,) N, EI (n,) N m^2;
    wrench (6,) [F N; T N m] at o_n in m_10; cond_max (1)."""
    N, n = poses.shape[0], poses.shape[1]
    Rb, oc, G, kp, Jm = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 6, 6)), np.empty((n, 6)), \
        np.empty((n, 6, 6))
    R, o, RU, e, r, T = np.empty((3, 3)), np.empty(3), np.empty((3, 3)), np.empty((3, 3)), np.empty(3), np.empty(6)
    Ji, C, K, M6, W6 = np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 6))
    d6, P6 = np.empty(6), _pair_order(6)
    c, m = min(6, 3 * n), max(6, 3 * n)
    A, Rq, Rt, Wc, dc, Pc = np.empty((m, m)), np.empty((c, c)), np.empty((c, c)), np.empty((c, c)), np.empty(c), \
        _pair_order(c)
    B3, Mg, dg, eg, vg, pg = np.empty((3, 3)), np.empty((6, 6)), np.empty(6), np.empty(5), np.empty(6), np.empty(6)
    for s in range(N):
        if not ok[s]:
            continue
        _chain(L, l, poses, s, ctw, stw, Rb, oc, Jm, end_R[s], R, o, RU, e, r, T)
        end_p[s, 0], end_p[s, 1], end_p[s, 2] = oc[n - 1, 0], oc[n - 1, 1], oc[n - 1, 2]
        maps = _module_maps(Jm, Rb, oc, cond_max, Ji, M6, W6, d6, P6, G)
        cond[s] = np.inf if maps == 2 else _cond(G, n, A, Rq, Rt, Wc, dc, Pc, Mg, dg, eg, vg, pg)
        if maps != 0 or not (cond[s] <= cond_max):
            code[s] = STATICS_SINGULAR
            continue
        code[s], kt[s], kr[s] = _statics(G, legs, s, ES, EI, wrench, kp, C, K, M6, B3, defo[s])
