"""The arm of 6-UPS modules, compiled: its frames from the modules' records (the chained
transforms of :meth:`~shrm.modules.hexapod.module.Hexapod.transform`, as
:func:`shrm.arm.fk.chain_frames`) and the leg-to-end Jacobian of the arm IK.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
from numba import njit

from ...ups_ps_rps._kernels.frames import _twisted
from .kin import _O, _R, _left, _pose_rates


@njit(cache=True, error_model="numpy")
def arm_frames_k(K, ctw, stw, B, P):
    """The base and platform frames B, P (1, n, 4, 4) (m_i0 -> m_10, m_i1 -> m_10) of one arm of
    n modules from their records K (n, NK) (R, o: the transform m_i1 -> m_i0) and the twist
    rotations Rz(angle_k) as cos/sin ctw, stw (n,): B_k = P_(k-1) Rz(angle_k), P_k = B_k M_k."""
    t0, t1, t2 = 0.0, 0.0, 0.0
    Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
    for k in range(K.shape[0]):
        G00, G01, G02, G10, G11, G12, G20, G21, G22 = _twisted(Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22,
                                                               ctw[k], stw[k])
        B[0, k, 0, 0], B[0, k, 0, 1], B[0, k, 0, 2], B[0, k, 0, 3] = G00, G01, G02, t0
        B[0, k, 1, 0], B[0, k, 1, 1], B[0, k, 1, 2], B[0, k, 1, 3] = G10, G11, G12, t1
        B[0, k, 2, 0], B[0, k, 2, 1], B[0, k, 2, 2], B[0, k, 2, 3] = G20, G21, G22, t2
        B[0, k, 3, 0], B[0, k, 3, 1], B[0, k, 3, 2], B[0, k, 3, 3] = 0.0, 0.0, 0.0, 1.0
        o0, o1, o2 = K[k, _O], K[k, _O + 1], K[k, _O + 2]
        t0, t1, t2 = (t0 + G00 * o0 + G01 * o1 + G02 * o2, t1 + G10 * o0 + G11 * o1 + G12 * o2,
                      t2 + G20 * o0 + G21 * o1 + G22 * o2)
        R00, R01, R02 = K[k, _R], K[k, _R + 1], K[k, _R + 2]
        R10, R11, R12 = K[k, _R + 3], K[k, _R + 4], K[k, _R + 5]
        R20, R21, R22 = K[k, _R + 6], K[k, _R + 7], K[k, _R + 8]
        Q00, Q01, Q02 = G00 * R00 + G01 * R10 + G02 * R20, G00 * R01 + G01 * R11 + G02 * R21, G00 * R02 + G01 * R12 + G02 * R22
        Q10, Q11, Q12 = G10 * R00 + G11 * R10 + G12 * R20, G10 * R01 + G11 * R11 + G12 * R21, G10 * R02 + G11 * R12 + G12 * R22
        Q20, Q21, Q22 = G20 * R00 + G21 * R10 + G22 * R20, G20 * R01 + G21 * R11 + G22 * R21, G20 * R02 + G21 * R12 + G22 * R22
        P[0, k, 0, 0], P[0, k, 0, 1], P[0, k, 0, 2], P[0, k, 0, 3] = Q00, Q01, Q02, t0
        P[0, k, 1, 0], P[0, k, 1, 1], P[0, k, 1, 2], P[0, k, 1, 3] = Q10, Q11, Q12, t1
        P[0, k, 2, 0], P[0, k, 2, 1], P[0, k, 2, 2], P[0, k, 2, 3] = Q20, Q21, Q22, t2
        P[0, k, 3, 0], P[0, k, 3, 1], P[0, k, 3, 2], P[0, k, 3, 3] = 0.0, 0.0, 0.0, 1.0


@njit(cache=True, error_model="numpy")
def _columns(K, poses, B, P, rho, C, D, Ls, G):
    """The leg-to-end Jacobian C (n, 6, 6): C[k, j] the end twist (m_10, v at o_n; the omega rows
    times rho, m/rad) per unit rate of leg j of module k, from the modules' records K at poses
    (n, 6) and the frames B, P (1, n, 4, 4); and D (n, 6, 6): D[k, j] the pose rate of module k
    per unit rate of its leg j (:func:`.kin._pose_rates`; Ls (n, 3, 3), G (6, 12) scratch).
    The module twist per leg is [D[k, j, :3]; J_l D[k, j, 3:]] (the columns of J^-1)."""
    n = K.shape[0]
    e0, e1, e2 = P[0, n - 1, 0, 3], P[0, n - 1, 1, 3], P[0, n - 1, 2, 3]
    for k in range(n):
        _left(poses[k], k, Ls)
        _pose_rates(K, k, Ls, G, D)  # (the module is regular: its sigma_min >= sing_tol)
        d0, d1, d2 = e0 - P[0, k, 0, 3], e1 - P[0, k, 1, 3], e2 - P[0, k, 2, 3]
        for j in range(6):
            v0, v1, v2 = D[k, j, 0], D[k, j, 1], D[k, j, 2]
            a0, a1, a2 = D[k, j, 3], D[k, j, 4], D[k, j, 5]
            w0 = Ls[k, 0, 0] * a0 + Ls[k, 0, 1] * a1 + Ls[k, 0, 2] * a2
            w1 = Ls[k, 1, 0] * a0 + Ls[k, 1, 1] * a1 + Ls[k, 1, 2] * a2
            w2 = Ls[k, 2, 0] * a0 + Ls[k, 2, 1] * a1 + Ls[k, 2, 2] * a2
            # into m_10 (the base frame's rotation) and moved from o_k to o_n: v + omega x d
            W0 = B[0, k, 0, 0] * w0 + B[0, k, 0, 1] * w1 + B[0, k, 0, 2] * w2
            W1 = B[0, k, 1, 0] * w0 + B[0, k, 1, 1] * w1 + B[0, k, 1, 2] * w2
            W2 = B[0, k, 2, 0] * w0 + B[0, k, 2, 1] * w1 + B[0, k, 2, 2] * w2
            C[k, j, 0] = B[0, k, 0, 0] * v0 + B[0, k, 0, 1] * v1 + B[0, k, 0, 2] * v2 + (W1 * d2 - W2 * d1)
            C[k, j, 1] = B[0, k, 1, 0] * v0 + B[0, k, 1, 1] * v1 + B[0, k, 1, 2] * v2 + (W2 * d0 - W0 * d2)
            C[k, j, 2] = B[0, k, 2, 0] * v0 + B[0, k, 2, 1] * v1 + B[0, k, 2, 2] * v2 + (W0 * d1 - W1 * d0)
            C[k, j, 3], C[k, j, 4], C[k, j, 5] = W0 * rho, W1 * rho, W2 * rho
