"""Compiled (numba) parameter homotopy of the 6-UPS forward kinematics (docs/hexapod-fk.md).

The system (derivation/hexapod/README.md, Eq. S1-S3), in Study parameters x = (e, g) in C^8,
e the (unnormalised) rotation quaternion and g = -p e / 2 the translation part, on the affine
patch c.x = 1:

- S1, Study's quadric: e.g = 0;
- S2, leg j: u_j.u_j - r_j^2 e.e = 0 with u_j = N(a_j, b_j) e - 2 g, N(a, b) e = e b - a e
  (quaternion products, a = base joint in m_i0, b = platform joint in m_i1, both pure);
- S3, the patch: c.x - 1 = 0.

The dots are bilinear (no conjugation).  A path follows x(t) from the stored generic start
parameters P0 to the target P1 along P(tau) = P0 + tau (P1 - P0), tau = t / (t + gamma (1 - t))
(the gamma trick), t from 0 to 1: cubic Hermite predictor (:func:`track`), Newton corrector
(:func:`correct`), step halved on a refusal and grown by HEXAPOD_FK_STEP_GROWTH after one.
Parameters are laid out per leg, P[j] = (a_j, b_j, r_j^2), see :data:`P_A`, :data:`P_B`,
:data:`P_R2`; the scratch arrays are declared once in :data:`WORKSPACE`.

Compiled per process; numba's file cache is guarded by :func:`shrm._numba_cache.guard`.  The
numpy engine runs these same functions uncompiled (:func:`.engines.kernels` loads a second copy
of this file with ``_PURE`` set): the arithmetic is written once.
"""
import math

import numpy as np

if globals().get("_PURE", False):
    def _jit(f):
        return f
else:
    import numba as nb

    from ...._numba_cache import guard

    guard()
    _jit = nb.njit(cache=True)

from ....tolerances import SCALE_FLOOR
from ..tolerances import (
    HEXAPOD_FK_CORRECTOR_FIRST,
    HEXAPOD_FK_CORRECTOR_TOL,
    HEXAPOD_FK_END_ITER,
    HEXAPOD_FK_END_ZONE,
    HEXAPOD_FK_MAX_STEPS,
    HEXAPOD_FK_STEP0,
    HEXAPOD_FK_STEP_GROWTH,
    HEXAPOD_FK_STEP_MIN,
)

#: first column of a_j (base joint, m_i0) in a parameter row
P_A = 0
#: first column of b_j (platform joint, m_i1)
P_B = 3
#: column of r_j^2 (m^2)
P_R2 = 6
#: columns of a parameter row
P_COLS = 7
#: unknowns (e0..e3, g0..g3) and equations (S1, six S2, S3)
NX = 8
QUAD = 0.1
#: path status codes
REGULAR, AT_INFINITY, SINGULAR, FAILED = 0, 1, 2, 3

#: scratch arrays of one path, (name, shape), complex128: declared once, allocated by
#: :func:`workspace`, indexed by the W_<name> constants derived below
WORKSPACE = (("P", (6, P_COLS)), ("H", (NX,)), ("Ht", (NX,)), ("J", (NX, NX)), ("u", (4,)), ("w", (4,)),
             ("xprev", (NX,)), ("dprev", (NX,)), ("dx", (NX,)), ("dn", (NX,)), ("xp", (NX,)), ("piv", (NX,)))
#: the slots of :data:`WORKSPACE` that hold integers (the LU's row swaps); the others are complex128
INT_SLOTS = ("piv",)
_SLOT = {name: i for i, (name, _) in enumerate(WORKSPACE)}
W_P, W_H, W_HT, W_J, W_U, W_W = _SLOT["P"], _SLOT["H"], _SLOT["Ht"], _SLOT["J"], _SLOT["u"], _SLOT["w"]
W_XPREV, W_DPREV, W_DX, W_DN, W_XP = _SLOT["xprev"], _SLOT["dprev"], _SLOT["dx"], _SLOT["dn"], _SLOT["xp"]
W_PIV = _SLOT["piv"]


@_jit
def apply_n(v, P, j, out):
    """out = N(a_j, b_j) v = v b_j - a_j v (quaternion products, v (4,), a_j, b_j pure, P's row j).

    N = [[0, d^T], [-d, -[s]x]] with d = a - b, s = a + b: skew, so N^T u = -N u."""
    d0, d1, d2 = P[j, P_A] - P[j, P_B], P[j, P_A + 1] - P[j, P_B + 1], P[j, P_A + 2] - P[j, P_B + 2]
    s0, s1, s2 = P[j, P_A] + P[j, P_B], P[j, P_A + 1] + P[j, P_B + 1], P[j, P_A + 2] + P[j, P_B + 2]
    out[0] = d0 * v[1] + d1 * v[2] + d2 * v[3]
    out[1] = -d0 * v[0] - (s1 * v[3] - s2 * v[2])
    out[2] = -d1 * v[0] - (s2 * v[1] - s0 * v[3])
    out[3] = -d2 * v[0] - (s0 * v[2] - s1 * v[1])


@_jit
def _leg(e0, e1, e2, e3, P, j):
    """N(a_j, b_j) e (:func:`apply_n`) of the quaternion (e0, e1, e2, e3), as four scalars."""
    d0, d1, d2 = P[j, P_A] - P[j, P_B], P[j, P_A + 1] - P[j, P_B + 1], P[j, P_A + 2] - P[j, P_B + 2]
    s0, s1, s2 = P[j, P_A] + P[j, P_B], P[j, P_A + 1] + P[j, P_B + 1], P[j, P_A + 2] + P[j, P_B + 2]
    return (d0 * e1 + d1 * e2 + d2 * e3, -d0 * e0 - (s1 * e3 - s2 * e2), -d1 * e0 - (s2 * e1 - s0 * e3),
            -d2 * e0 - (s0 * e2 - s1 * e1))


@_jit
def residual_jacobian(x, P, c, H, J, with_j=True):
    """H = (S1, S2, S3)(x; P) and, if ``with_j``, J = dH/dx (8, 8) (module docstring), on
    scalars: the corrector's evaluation (no tangent part, :func:`tangent_rhs`)."""
    e0, e1, e2, e3, g0, g1, g2, g3 = x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]
    ee = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3
    H[0] = e0 * g0 + e1 * g1 + e2 * g2 + e3 * g3
    s = -1.0 + 0.0j
    for k in range(NX):
        s += c[k] * x[k]
    H[7] = s
    for j in range(6):
        n0, n1, n2, n3 = _leg(e0, e1, e2, e3, P, j)
        u0, u1, u2, u3 = n0 - 2.0 * g0, n1 - 2.0 * g1, n2 - 2.0 * g2, n3 - 2.0 * g3
        r2 = P[j, P_R2]
        H[1 + j] = u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3 - r2 * ee
        if not with_j:
            continue
        w0, w1, w2, w3 = _leg(u0, u1, u2, u3, P, j)
        J[1 + j, 0], J[1 + j, 1] = -2.0 * (w0 + r2 * e0), -2.0 * (w1 + r2 * e1)
        J[1 + j, 2], J[1 + j, 3] = -2.0 * (w2 + r2 * e2), -2.0 * (w3 + r2 * e3)
        J[1 + j, 4], J[1 + j, 5], J[1 + j, 6], J[1 + j, 7] = -4.0 * u0, -4.0 * u1, -4.0 * u2, -4.0 * u3
    if with_j:
        J[0, 0], J[0, 1], J[0, 2], J[0, 3], J[0, 4], J[0, 5], J[0, 6], J[0, 7] = g0, g1, g2, g3, e0, e1, e2, e3
        for k in range(NX):
            J[7, k] = c[k]


@_jit
def tangent_rhs(x, P, dP, Ht):
    """Ht = dH/dtau (8,) at x along the parameter direction dP (module docstring)."""
    e0, e1, e2, e3 = x[0], x[1], x[2], x[3]
    ee = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3
    Ht[0], Ht[7] = 0.0, 0.0
    for j in range(6):
        n0, n1, n2, n3 = _leg(e0, e1, e2, e3, P, j)
        m0, m1, m2, m3 = _leg(e0, e1, e2, e3, dP, j)
        u0, u1, u2, u3 = n0 - 2.0 * x[4], n1 - 2.0 * x[5], n2 - 2.0 * x[6], n3 - 2.0 * x[7]
        Ht[1 + j] = 2.0 * (u0 * m0 + u1 * m1 + u2 * m2 + u3 * m3) - dP[j, P_R2] * ee


@_jit
def evaluate(x, P, dP, c, H, J, Ht, u, w):
    """H = (S1, S2, S3)(x; P), J = dH/dx (8, 8) and Ht = dH/dtau along dP (module docstring);
    u, w (4,) are unused (kept for the callers' layout)."""
    residual_jacobian(x, P, c, H, J)
    tangent_rhs(x, P, dP, Ht)


@_jit
def lu_factor(A, piv):
    """A (n, n) complex = its LU factors in place (partial pivoting on |Re| + |Im|), the row
    swaps in piv (n,) int; False if a pivot is exactly zero."""
    n = A.shape[0]
    for col in range(n):
        p = col
        best = _l1(A[col, col])
        for i in range(col + 1, n):
            v = _l1(A[i, col])
            if v > best:
                p, best = i, v
        piv[col] = p
        if best == 0.0:
            return False
        if p != col:
            for k in range(n):
                A[col, k], A[p, k] = A[p, k], A[col, k]
        inv = 1.0 / A[col, col]
        for i in range(col + 1, n):
            f = A[i, col] * inv
            A[i, col] = f
            for k in range(col + 1, n):
                A[i, k] -= f * A[col, k]
    return True


@_jit
def lu_solve(A, piv, b):
    """b = A^-1 b (in place) from the factors of :func:`lu_factor`."""
    n = b.shape[0]
    for col in range(n):
        p = piv[col]
        if p != col:
            b[col], b[p] = b[p], b[col]
    for col in range(n):
        for i in range(col + 1, n):
            b[i] -= A[i, col] * b[col]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for k in range(i + 1, n):
            s -= A[i, k] * b[k]
        b[i] = s / A[i, i]


@_jit
def solve_inplace(A, b):
    """b = A^-1 b for a complex (n, n) A (overwritten), partial pivoting; returns the ratio of
    the smallest to the largest pivot (a cheap reciprocal condition estimate, 0 if singular)."""
    n = b.shape[0]
    pmin, pmax = np.inf, 0.0
    for col in range(n):
        p = col
        for i in range(col + 1, n):
            if abs(A[i, col]) > abs(A[p, col]):
                p = i
        piv = abs(A[p, col])
        pmin, pmax = min(pmin, piv), max(pmax, piv)
        if piv == 0.0:
            return 0.0
        if p != col:
            for k in range(n):
                A[col, k], A[p, k] = A[p, k], A[col, k]
            b[col], b[p] = b[p], b[col]
        inv = 1.0 / A[col, col]
        for i in range(col + 1, n):
            f = A[i, col] * inv
            if f != 0:
                for k in range(col + 1, n):
                    A[i, k] -= f * A[col, k]
                b[i] -= f * b[col]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for k in range(i + 1, n):
            s -= A[i, k] * b[k]
        b[i] = s / A[i, i]
    return pmin / max(pmax, SCALE_FLOOR)


@_jit
def _l1(z):
    return abs(z.real) + abs(z.imag)


@_jit
def _set_params(P0, dP, t, gamma, P):
    """P = P0 + tau dP at time t; returns dtau/dt (tau = t / (t + gamma (1 - t)))."""
    den = t + gamma * (1.0 - t)
    tau = t / den
    for j in range(6):
        for k in range(P_COLS):
            P[j, k] = P0[j, k] + tau * dP[j, k]
    return gamma / (den * den)


@_jit
def _norm(v):
    s = 0.0
    for k in range(v.shape[0]):
        s += v[k].real * v[k].real + v[k].imag * v[k].imag
    return math.sqrt(s)


@_jit
def correct(x, t, P0, dP, c, gamma, wk, iters, first, tol, dx):
    """Newton on H(., t) from x (in place), at most ``iters`` steps.  Returns the iterations
    used once the step, or from the second on the estimate |step|^2 / |previous step| of the
    next one (quadratic convergence), falls below ``tol`` |x| (and then the tangent dx/dt into
    ``dx``, from the last LU); 0 when it does not (or when the first step exceeds ``first`` |x|)."""
    P, H, J, piv = wk[W_P], wk[W_H], wk[W_J], wk[W_PIV]
    dtau = _set_params(P0, dP, t, gamma, P)
    prev = np.inf
    for it in range(iters):
        residual_jacobian(x, P, c, H, J, True)
        if not lu_factor(J, piv):
            return 0
        for k in range(NX):
            H[k] = -H[k]
        lu_solve(J, piv, H)
        for k in range(NX):
            x[k] += H[k]
        step, size = _norm(H), max(_norm(x), SCALE_FLOOR)
        if it == 0 and step > first * size:
            return 0
        if step <= tol * size or (it > 0 and step * step <= tol * size * prev):
            tangent_rhs(x, P, dP, dx)
            for k in range(NX):
                dx[k] = -dx[k] * dtau
            lu_solve(J, piv, dx)
            return it + 1
        prev = step
    return 0


@_jit
def _predict(x0, d0, t0, x1, d1, t1, t, out):
    """out = the cubic Hermite polynomial through (t0, x0, x0'), (t1, x1, x1') at t (extrapolation)."""
    D = t1 - t0
    s = (t - t0) / D
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    for k in range(NX):
        out[k] = h00 * x0[k] + h10 * D * d0[k] + h01 * x1[k] + h11 * D * d1[k]


@_jit
def track(x, P0, dP, c, gamma, wk):
    """Follow x (8,) (in place) from t = 0 to 1; returns (t reached, steps taken).  Predictor:
    Euler on the first step, then the cubic Hermite extrapolation of the last two points;
    corrector :func:`correct`; the step grows after a corrector of one or two iterations."""
    xprev, dprev, dx, dn, xp = wk[W_XPREV], wk[W_DPREV], wk[W_DX], wk[W_DN], wk[W_XP]
    if correct(x, 0.0, P0, dP, c, gamma, wk, HEXAPOD_FK_END_ITER, np.inf, HEXAPOD_FK_CORRECTOR_TOL, dx) == 0:
        return 0.0, 0
    t, tprev, h, steps = 0.0, -1.0, HEXAPOD_FK_STEP0, 0
    while t < 1.0 and steps < HEXAPOD_FK_MAX_STEPS:
        steps += 1
        h = min(h, 1.0 - t)
        tn = 1.0 if t + h >= 1.0 else t + h
        if tprev < 0.0:
            for k in range(NX):
                xp[k] = x[k] + h * dx[k]
        else:
            _predict(xprev, dprev, tprev, x, dx, t, tn, xp)
        it = correct(xp, tn, P0, dP, c, gamma, wk, 3, HEXAPOD_FK_CORRECTOR_FIRST, HEXAPOD_FK_CORRECTOR_TOL, dn)
        if it > 0:
            for k in range(NX):
                xprev[k], dprev[k], x[k], dx[k] = x[k], dx[k], xp[k], dn[k]
            tprev, t = t, tn
            h *= HEXAPOD_FK_STEP_GROWTH[it - 1]
        else:
            h *= 0.5
            if h < HEXAPOD_FK_STEP_MIN:
                break
    return t, steps


@_jit
def end_rcond(x, P1, c, wk):
    """Reciprocal condition estimate of the Jacobian at x for the target parameters P1."""
    P, H, Ht, J, u, w = wk[W_P], wk[W_H], wk[W_HT], wk[W_J], wk[W_U], wk[W_W]
    evaluate(x, P1, P1, c, H, J, Ht, u, w)
    return solve_inplace(J, Ht)


@_jit
def track_all(X0, P0, P1, c, gamma, X, tend, steps, rcond, wk):
    """Track every start point X0[i] (n, 8) to P1: end points X, time reached, steps, rcond."""
    dP = P1 - P0
    for i in range(X0.shape[0]):
        for k in range(NX):
            X[i, k] = X0[i, k]
        t, n = track(X[i], P0, dP, c, gamma, wk)
        if t >= 1.0 - HEXAPOD_FK_END_ZONE:
            correct(X[i], 1.0, P0, dP, c, gamma, wk, HEXAPOD_FK_END_ITER, np.inf, 0.0, wk[W_DN])
        tend[i], steps[i] = t, n
        rcond[i] = end_rcond(X[i], P1, c, wk)


def workspace():
    """The scratch arrays of :data:`WORKSPACE` (complex128; int64 for :data:`INT_SLOTS`), as a
    tuple in its order."""
    return tuple(np.zeros(shape, np.int64 if name in INT_SLOTS else np.complex128) for name, shape in WORKSPACE)
