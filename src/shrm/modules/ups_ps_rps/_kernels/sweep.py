"""Compiled kernels of the fast sweep evaluator: module poses from the tables of working modes,
the arm's end pose, and the singularity measures and end stiffness of every sample, one sample
after the other (no Python loop over samples).

Imported only when numba is installed (extra ``fast``).  The arithmetic is the shared one: the
leg equations, Newton (``_newton``), sigma_min of the scaled leg Jacobian, the module Jacobian,
the arm's frames (``shrm.modules.ups_ps_rps._kernels.frames``), the one-sided Jacobi condition number and the 6x6
inverses (``_gesv``: the elimination of numpy's solve under the compiled engine) are the
compiled functions the other kernels use; what is new here is linear algebra of the statics
(a Householder QR and the eigenvalues of 3x3 blocks).  The
scratch arrays of each kernel are allocated once per call, one named array each.  Frames and
units: :mod:`shrm.conventions`, :mod:`shrm.arm.statics`.
"""
import math

import numpy as np
from numba import njit

from ...._numba_cache import guard

guard()

from ....numerics._kernels.linalg import EPS, _cond_jacobi, _gesv, _pair_order  # noqa: E402
from ....tolerances import (
    RESIDUAL_TOL_DEFAULT,
    SWEEP_TABLE_MAX_JUMP,
    SWEEP_TABLE_NEWTON_ITER,
    SWEEP_TABLE_SIGMA_MIN,
)
from ..tolerances import STEP_TOL, SWEEP_EIG3_MAX_SWEEPS, SWEEP_EIG3_SKIP
from ..sweep_table import NODE_POSE, NODE_SIGMA2, NODE_SLOPE  # noqa: E402
from .frames import _platform_frame, _twisted  # noqa: E402
from .jacobian import _module_jacobian  # noqa: E402
from .legs import _pose_distance  # noqa: E402
from .polish import _newton  # noqa: E402
from .singularity import _regularity  # noqa: E402


@njit(cache=True, inline="always")
def _predict(D, k, j0, j1, j2, t0, t1, t2, e0, e1, e2, h0, h1, h2):
    """The pose predicted in cell (j0, j1, j2) of a table D (k**3, NODE_WIDTH) at fractions t (of
    the cell) and offsets e = r - (lower corner) (m): sum_c w_c (x_c + S_c (r - r_c)) over the 8
    corners c, w_c the trilinear weights, S_c half the corner's slope (table.py); and the
    trilinear blend of the corners' sigma_min**2 (a start of the sample's, not a value)."""
    x0 = 0.0
    x1 = 0.0
    x2 = 0.0
    g = 0.0
    for c in range(8):
        o0 = (c >> 2) & 1
        o1 = (c >> 1) & 1
        o2 = c & 1
        w = (t0 if o0 else 1.0 - t0) * (t1 if o1 else 1.0 - t1) * (t2 if o2 else 1.0 - t2)
        row = D[((j0 + o0) * k + (j1 + o1)) * k + (j2 + o2)]
        d0 = e0 - o0 * h0
        d1 = e1 - o1 * h1
        d2 = e2 - o2 * h2
        s = NODE_SLOPE
        x0 += w * (row[NODE_POSE] + row[s] * d0 + row[s + 1] * d1 + row[s + 2] * d2)
        x1 += w * (row[NODE_POSE + 1] + row[s + 3] * d0 + row[s + 4] * d1 + row[s + 5] * d2)
        x2 += w * (row[NODE_POSE + 2] + row[s + 6] * d0 + row[s + 7] * d1 + row[s + 8] * d2)
        g += w * row[NODE_SIGMA2]
    return x0, x1, x2, g


@njit(cache=True)
def table_poses(L, l, legs, tix, lo, hi, step, k, D, sign, poses, cs, sigma, ok):
    """Working modes of N samples of n modules from their tables (rules: shrm.modules.ups_ps_rps.sweep_table).

    L, l (n,) m; legs (N, n, 3) m; tix (n,) the table of each module; lo, hi, step (T, 3) m the
    tables' boxes and spacings; k nodes per leg; D (T, k**3, NODE_WIDTH) and sign (T, (k-1)**3)
    int8 the tables' nodes and cells.  Out: poses (N, n, 3) (Z m, beta, lambda rad), cs (N, n, 4)
    their (cos beta, sin beta, cos lambda, sin lambda), sigma (N, n) sigma_min there, ok (N, n)
    True where the pose is the working mode by the table's rules (elsewhere the values mean
    nothing: the caller continues those modules from home)."""
    x = np.empty(3)
    c4 = np.empty(4)
    J = np.empty(9)
    f = np.empty(3)
    dx = np.empty(3)
    Js = np.empty(9)
    for s in range(legs.shape[0]):
        for i in range(legs.shape[1]):
            ok[s, i] = False
            T = tix[i]
            r0, r1, r2 = legs[s, i, 0], legs[s, i, 1], legs[s, i, 2]
            if not (lo[T, 0] <= r0 <= hi[T, 0] and lo[T, 1] <= r1 <= hi[T, 1] and lo[T, 2] <= r2 <= hi[T, 2]):
                continue
            u0 = (r0 - lo[T, 0]) / step[T, 0]
            u1 = (r1 - lo[T, 1]) / step[T, 1]
            u2 = (r2 - lo[T, 2]) / step[T, 2]
            j0, j1, j2 = min(int(u0), k - 2), min(int(u1), k - 2), min(int(u2), k - 2)
            sg = sign[T, (j0 * (k - 1) + j1) * (k - 1) + j2]
            if sg == 0:
                continue
            p0, p1, p2, g = _predict(D[T], k, j0, j1, j2, u0 - j0, u1 - j1, u2 - j2, r0 - (lo[T, 0] + j0 * step[T, 0]),
                                  r1 - (lo[T, 1] + j1 * step[T, 1]), r2 - (lo[T, 2] + j2 * step[T, 2]),
                                  step[T, 0], step[T, 1], step[T, 2])
            x[0], x[1], x[2] = p0, p1, p2
            c4[0], c4[1], c4[2], c4[3] = math.cos(p1), math.sin(p1), math.cos(p2), math.sin(p2)
            res = _newton(L[i], l[i], r0, r1, r2, x, c4, SWEEP_TABLE_NEWTON_ITER, STEP_TOL, J, f, dx)
            sm, det = _regularity(L[i], l[i], x[0], c4[0], c4[1], c4[2], c4[3], Js, g)
            jump = _pose_distance(x[0], x[1], x[2], p0, p1, p2, L[i])
            for a in range(3):
                poses[s, i, a] = x[a]
            for a in range(4):
                cs[s, i, a] = c4[a]
            sigma[s, i] = sm
            ok[s, i] = (res <= RESIDUAL_TOL_DEFAULT) and (jump <= SWEEP_TABLE_MAX_JUMP) and \
                (sm >= SWEEP_TABLE_SIGMA_MIN) and (det * sg > 0.0)


@njit(cache=True)
def _chain(poses, cs, s, ctw, stw, Rb, o, Re):
    """The frames of sample s (Eqs. 19-21, shrm.modules.ups_ps_rps._kernels.frames): base rotations Rb (n, 3, 3) =
    R(m_10 <- m_i0), platform centres o (n, 3) in m_10 (m), and the end rotation Re (3, 3)."""
    Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
    t0, t1, t2 = 0.0, 0.0, 0.0
    for k in range(poses.shape[1]):
        G00, G01, G02, G10, G11, G12, G20, G21, G22 = _twisted(Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22,
                                                               ctw[k], stw[k])
        Rb[k, 0, 0], Rb[k, 0, 1], Rb[k, 0, 2] = G00, G01, G02
        Rb[k, 1, 0], Rb[k, 1, 1], Rb[k, 1, 2] = G10, G11, G12
        Rb[k, 2, 0], Rb[k, 2, 1], Rb[k, 2, 2] = G20, G21, G22
        t0, t1, t2, Q00, Q01, Q02, Q10, Q11, Q12, Q20, Q21, Q22 = _platform_frame(
            G00, G01, G02, G10, G11, G12, G20, G21, G22, t0, t1, t2, poses[s, k, 0],
            cs[s, k, 0], cs[s, k, 1], cs[s, k, 2], cs[s, k, 3])
        o[k, 0], o[k, 1], o[k, 2] = t0, t1, t2
    Re[0, 0], Re[0, 1], Re[0, 2] = Q00, Q01, Q02
    Re[1, 0], Re[1, 1], Re[1, 2] = Q10, Q11, Q12
    Re[2, 0], Re[2, 1], Re[2, 2] = Q20, Q21, Q22


@njit(cache=True)
def arm_kinematics(poses, cs, ok, ctw, stw, end_p, end_R):
    """End position end_p (N, 3) (m, m_10) and rotation end_R (N, 3, 3) of the samples with ok
    (N,) True, from poses (N, n, 3), their cos/sin cs (N, n, 4) and the twists' cos/sin (n,)."""
    n = poses.shape[1]
    Rb = np.empty((n, 3, 3))
    o = np.empty((n, 3))
    for s in range(poses.shape[0]):
        if ok[s]:
            _chain(poses, cs, s, ctw, stw, Rb, o, end_R[s])
            end_p[s, 0], end_p[s, 1], end_p[s, 2] = o[n - 1, 0], o[n - 1, 1], o[n - 1, 2]


@njit(cache=True)
def _inverse(A, I, X, M):
    """X[0] = A[0]^-1 of a small square matrix (A, X (1, k, k); I (1, k, k) the identity; M (k,
    k) scratch) by the project's Gaussian elimination with partial pivoting (``_gesv``, as
    numpy's solve under the compiled engine); False when A or its inverse is not finite or a
    pivot is zero."""
    k = A.shape[1]
    for i in range(k):
        for j in range(k):
            if not abs(A[0, i, j]) < np.inf:
                return False
    if not _gesv(A, I, X, 0, M):
        return False
    for i in range(k):
        for j in range(k):
            if not abs(X[0, i, j]) < np.inf:
                return False
    return True


@njit(cache=True)
def _frobenius(A):
    """|A|_F of a matrix."""
    s = 0.0
    for i in range(A.shape[0]):
        for j in range(A.shape[1]):
            s += A[i, j] * A[i, j]
    return math.sqrt(s)


@njit(cache=True)
def _deflection_map(Ji, R, px, py, pz, G):
    """G = J_R J^-1 (shrm.arm.statics) from J^-1 (6, 6), R = R(m_10 <- m_i0) (3, 3) and the lever
    p = p_on - p_oi (m_10, m): rows 3-5 R (J^-1)[3:], rows 0-2 R (J^-1)[:3] - p x (rows 3-5)."""
    for c in range(6):
        a0 = R[0, 0] * Ji[0, c] + R[0, 1] * Ji[1, c] + R[0, 2] * Ji[2, c]
        a1 = R[1, 0] * Ji[0, c] + R[1, 1] * Ji[1, c] + R[1, 2] * Ji[2, c]
        a2 = R[2, 0] * Ji[0, c] + R[2, 1] * Ji[1, c] + R[2, 2] * Ji[2, c]
        b0 = R[0, 0] * Ji[3, c] + R[0, 1] * Ji[4, c] + R[0, 2] * Ji[5, c]
        b1 = R[1, 0] * Ji[3, c] + R[1, 1] * Ji[4, c] + R[1, 2] * Ji[5, c]
        b2 = R[2, 0] * Ji[3, c] + R[2, 1] * Ji[4, c] + R[2, 2] * Ji[5, c]
        G[0, c] = a0 - (py * b2 - pz * b1)
        G[1, c] = a1 - (pz * b0 - px * b2)
        G[2, c] = a2 - (px * b1 - py * b0)
        G[3, c] = b0
        G[4, c] = b1
        G[5, c] = b2


@njit(cache=True)
def _householder_r(A, m, c, R):
    """The triangle R (c, c) of the QR factorisation of A[:m, :c] (m >= c), by Householder
    reflections in place on A (its singular values are A's)."""
    for j in range(c):
        nrm = 0.0
        for i in range(j, m):
            nrm += A[i, j] * A[i, j]
        nrm = math.sqrt(nrm)
        alpha = -nrm if A[j, j] >= 0.0 else nrm
        v0 = A[j, j] - alpha
        vv = v0 * v0 + (nrm * nrm - A[j, j] * A[j, j])
        A[j, j] = v0
        if vv > 0.0:
            for q in range(j + 1, c):
                dot = 0.0
                for i in range(j, m):
                    dot += A[i, j] * A[i, q]
                f = 2.0 * dot / vv
                for i in range(j, m):
                    A[i, q] -= f * A[i, j]
        for q in range(c):
            R[j, q] = 0.0 if q < j else A[j, q]
        R[j, j] = alpha


@njit(cache=True)
def _leg_cond(G, n, A, R, Rt, W, d, P):
    """2-norm condition number of the 6 x 3n leg-to-end Jacobian [G_1[:, :3] ... G_n[:, :3]]
    (shrm.sweep.evaluator): Householder R of the taller of it and its transpose, then the
    one-sided Jacobi SVD of R^T (_cond_jacobi); inf where it is not finite."""
    c = min(6, 3 * n)
    m = max(6, 3 * n)
    for k in range(n):
        for j in range(3):
            for i in range(6):
                if 3 * n >= 6:
                    A[3 * k + j, i] = G[k, i, j]
                else:
                    A[i, 3 * k + j] = G[k, i, j]
    _householder_r(A, m, c, R)
    for i in range(c):
        for j in range(c):
            Rt[i, j] = R[j, i]
    v = _cond_jacobi(Rt, W, d, P)
    return v if v == v else np.inf


@njit(cache=True)
def _eig3_min(K, o, B):
    """Smallest eigenvalue of the symmetric 3x3 block K[o:o+3, o:o+3], by cyclic Jacobi rotations
    on its copy B (3, 3) (shrm.tolerances SWEEP_EIG3_*)."""
    for i in range(3):
        for j in range(3):
            B[i, j] = K[o + i, o + j]
    for _ in range(SWEEP_EIG3_MAX_SWEEPS):
        rot = False
        for p, q in ((0, 1), (0, 2), (1, 2)):
            apq = B[p, q]
            if abs(apq) <= SWEEP_EIG3_SKIP * EPS * math.sqrt(abs(B[p, p] * B[q, q])):
                continue
            rot = True
            zeta = (B[q, q] - B[p, p]) / (2.0 * apq)
            t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
            c = 1.0 / math.sqrt(1.0 + t * t)
            s = c * t
            for r in range(3):
                brp, brq = B[r, p], B[r, q]
                B[r, p], B[r, q] = c * brp - s * brq, s * brp + c * brq
            for r in range(3):
                bpr, bqr = B[p, r], B[q, r]
                B[p, r], B[q, r] = c * bpr - s * bqr, s * bpr + c * bqr
        if not rot:
            break
    return min(B[0, 0], min(B[1, 1], B[2, 2]))


#: results of a sample's statics (arm_stiffness ``code``)
STATICS_OK = 0
#: a module Jacobian or the leg-to-end Jacobian has a condition number above cond_max
STATICS_SINGULAR = 1
#: a spring stiffness, C or K is not finite or K not positive: the caller runs shrm.arm.statics,
#: which names the problem
STATICS_REFER = 2


@njit(cache=True)
def _module_maps(poses, s, L, l, cond_max, Rb, o, Jm3, Ji3, I6, M6, W6, d6, P6, G):
    """The deflection maps G (n, 6, 6) of sample s from its frames (Rb, o).  Returns 0, or 1 where
    a module Jacobian has cond > cond_max (2-norm; first bounded by |J|_F |J^-1|_F, then
    _cond_jacobi, the function of shrm.numerics.linalg.jacobian_condition), or 2 where one cannot
    be inverted (G is then incomplete).  Jm3, Ji3 (1, 6, 6): the Jacobian and its inverse."""
    n = poses.shape[1]
    singular = 0
    Jm, Ji = Jm3[0], Ji3[0]
    for k in range(n):
        _module_jacobian(L[k], l[k], poses[s, k, 0], poses[s, k, 1], poses[s, k, 2], Jm)
        if not _inverse(Jm3, I6, Ji3, M6):
            return 2
        if not (_frobenius(Jm) * _frobenius(Ji) <= cond_max) and not (_cond_jacobi(Jm, W6, d6, P6) <= cond_max):
            singular = 1
        _deflection_map(Ji, Rb[k], o[n - 1, 0] - o[k, 0], o[n - 1, 1] - o[k, 1], o[n - 1, 2] - o[k, 2], G[k])
    return singular


@njit(cache=True, inline="always")
def spring_stiffness(ES, EI, r1, r2, r3, Z):
    """The six spring stiffnesses (N/m) of a module (paper Eq. 34, :func:`..springs.spring_stiffness`,
    equal to it to rounding: tests/test_sweep_generic.py): E S / r_j, 3 EI / |Z|^3 twice,
    3 EI / r2^3; ES (N), EI (N m^2), legs (m), Z (m)."""
    z = abs(Z)
    u = 3.0 * EI / (z * z * z)
    return ES / r1, ES / r2, ES / r3, u, u, 3.0 * EI / (r2 * r2 * r2)


@njit(cache=True)
def _statics(G, legs, poses, s, ES, EI, wrench, kp, C3, K3, I6, M6, B3, defo):
    """Compliance C = sum_i G_i K_p,i^-1 G_i^T (6, 6), stiffness K = C^-1 and the deflection C W
    (defo (6,)) of sample s (shrm.arm.statics, Eqs. 34-37 corrected), C3, K3 (1, 6, 6); returns
    (code, smallest eigenvalue of K[:3, :3] (N/m), of K[3:, 3:] (N m/rad)).  kp (n, 6) holds
    the springs' compliances 1 / k (each division once, not once per entry of C)."""
    n = G.shape[0]
    C, K = C3[0], K3[0]
    for k in range(n):
        kp[k, 0], kp[k, 1], kp[k, 2], kp[k, 3], kp[k, 4], kp[k, 5] = spring_stiffness(
            ES[k], EI[k], legs[s, k, 0], legs[s, k, 1], legs[s, k, 2], poses[s, k, 0])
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
    if not _inverse(C3, I6, K3, M6):
        return STATICS_REFER, np.nan, np.nan
    for a in range(6):
        if not (K[a, a] > 0.0 and K[a, a] < np.inf):
            return STATICS_REFER, np.nan, np.nan
        for b in range(a + 1, 6):
            v = 0.5 * (K[a, b] + K[b, a])
            K[a, b] = v
            K[b, a] = v
    return STATICS_OK, _eig3_min(K, 0, B3), _eig3_min(K, 3, B3)


@njit(cache=True)
def arm_stiffness(poses, cs, legs, ok, L, l, ctw, stw, ES, EI, wrench, cond_max, end_p, end_R, cond, kt, kr,
                  defo, code):
    """End pose, cond of the 6 x 3n leg-to-end Jacobian, the end stiffness's smallest
    translational and rotational eigenvalues and the deflection C W of the samples with ok (N,)
    True (shrm.sweep.evaluator.evaluate), and each one's ``code`` (STATICS_*; cond is set for
    STATICS_SINGULAR, the stiffness only for STATICS_OK).  poses (N, n, 3), cs (N, n, 4), legs
    (N, n, 3) m; L, l (n,) m; ctw, stw (n,) the twists' cos/sin; ES (n,) N, EI (n,) N m^2 per
    module; wrench (6,) [F N; T N m] at o_n in m_10; cond_max (1)."""
    N, n = poses.shape[0], poses.shape[1]
    Rb, o, G, kp = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 6, 6)), np.empty((n, 6))
    Jm3, Ji3, C3, K3 = np.empty((1, 6, 6)), np.empty((1, 6, 6)), np.empty((1, 6, 6)), np.empty((1, 6, 6))
    I6, M6, W6 = np.eye(6).reshape(1, 6, 6), np.empty((6, 6)), np.empty((6, 6))
    d6, P6 = np.empty(6), _pair_order(6)
    c, m = min(6, 3 * n), max(6, 3 * n)
    A, R, Rt, Wc, dc, Pc = np.empty((m, m)), np.empty((c, c)), np.empty((c, c)), np.empty((c, c)), np.empty(c), \
        _pair_order(c)
    B3 = np.empty((3, 3))
    for s in range(N):
        if not ok[s]:
            continue
        _chain(poses, cs, s, ctw, stw, Rb, o, end_R[s])
        end_p[s, 0], end_p[s, 1], end_p[s, 2] = o[n - 1, 0], o[n - 1, 1], o[n - 1, 2]
        maps = _module_maps(poses, s, L, l, cond_max, Rb, o, Jm3, Ji3, I6, M6, W6, d6, P6, G)
        cond[s] = np.inf if maps == 2 else _leg_cond(G, n, A, R, Rt, Wc, dc, Pc)
        if maps != 0 or not (cond[s] <= cond_max):
            code[s] = STATICS_SINGULAR
            continue
        code[s], kt[s], kr[s] = _statics(G, legs, poses, s, ES, EI, wrench, kp, C3, K3, I6, M6, B3, defo[s])
