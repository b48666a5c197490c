"""Compiled steps of the fast route in the poses' scaled coordinates x = dq / scale (lengths over
the module's size, angles in rad).

:func:`min_norm_step` is the Newton step onto the task (the least ||x|| with C dq = e).
:func:`null_space_qp` is the step of the null-space iteration in a metric's coordinates y
(dq = S y, x = Tm y; :func:`gauss_newton_metric`): the y nearest a wanted yd with C dq = e
(equality, solved in a null-space basis from the QR factors of (C S)^T, or its SVD where that is
rank deficient), the linearised clearances
Gc dq >= bc and the strokes lo <= r + Jr dq <= hi (rows only for legs within reach of a limit),
its null-space part then scaled into the box |x_i| <= box; the inequalities by Hildreth's dual
coordinate ascent (the dual of a least-distance problem is a bound-constrained quadratic; each
sweep maximises it over one multiplier at a time: Hildreth 1957, Luenberger & Ye, Linear and
Nonlinear Programming, 14.6).
"""
import math

import numpy as np
from numba import njit

from ....tolerances import REDUNDANCY_RANK_TOL, SCENE_NORM_FLOOR


@njit(cache=True)
def min_norm_step(C, e, rows, scale, dq):
    """dq (N,) = scale * Cs^T (Cs Cs^T)^-1 e with Cs = C[:rows] diag(scale); False when Cs Cs^T
    is singular."""
    N = C.shape[1]
    Cs = C[:rows] * scale
    A = Cs @ Cs.T
    if not np.all(np.isfinite(A)) or np.linalg.det(A) == 0.0:
        return False
    y = np.linalg.solve(A, e[:rows].copy())
    x = Cs.T @ y
    for i in range(N):
        dq[i] = scale[i] * x[i]
    return True


@njit(cache=True)
def _rows(Gc, bc, Jr, r, lo, hi, reach, S):
    """The inequality rows A y >= b in the metric's coordinates y (dq = S y, S (N, N)
    block-diagonal, one dof x dof block per module: :func:`gauss_newton_metric`'s): the
    clearances and the strokes within ``reach`` (m) of a limit."""
    n, dof = r.shape
    N = n * dof
    near = 0
    for k in range(n):
        for i in range(dof):
            near += (r[k, i] - lo[k, i] < reach[k]) + (hi[k, i] - r[k, i] < reach[k])
    M = Gc.shape[0] + near
    A, b = np.zeros((M, N)), np.zeros(M)
    for q in range(Gc.shape[0]):  # (Gc[q] @ S, S block-diagonal: its modules' dof x dof blocks)
        for k in range(n):
            o = k * dof
            for j in range(dof):
                t = 0.0
                for i in range(dof):
                    t += Gc[q, o + i] * S[o + i, o + j]
                A[q, o + j] = t
        b[q] = bc[q]
    m = Gc.shape[0]
    for k in range(n):
        for i in range(dof):
            for sign, need, use in ((1.0, lo[k, i] - r[k, i], r[k, i] - lo[k, i] < reach[k]),
                                    (-1.0, r[k, i] - hi[k, i], hi[k, i] - r[k, i] < reach[k])):
                if use:
                    for j in range(dof):
                        A[m] += sign * Jr[k, i, j] * S[k * dof + j]
                    b[m] = need
                    m += 1
    return A, b


@njit(cache=True)
def _householder(A, Q):
    """Q (N, N) orthogonal and R (upper triangular, into A's top m rows, in place) with A (N, m)
    = Q R, by Householder reflections (Golub & Van Loan, Matrix Computations, 5.2.2)."""
    N, m = A.shape
    Q[:] = 0.0
    for i in range(N):
        Q[i, i] = 1.0
    v = np.zeros(N)
    for j in range(m):
        nrm = 0.0
        for i in range(j, N):
            nrm += A[i, j] * A[i, j]
        nrm = math.sqrt(nrm)
        if nrm == 0.0:
            continue
        alpha = -nrm if A[j, j] >= 0 else nrm
        vn = 0.0
        for i in range(j, N):
            v[i] = A[i, j] - alpha if i == j else A[i, j]
            vn += v[i] * v[i]
        for c in range(j, m):
            t = 0.0
            for i in range(j, N):
                t += v[i] * A[i, c]
            f = 2.0 * t / vn
            for i in range(j, N):
                A[i, c] -= f * v[i]
        for r in range(N):
            t = 0.0
            for i in range(j, N):
                t += Q[r, i] * v[i]
            f = 2.0 * t / vn
            for i in range(j, N):
                Q[r, i] -= f * v[i]


@njit(cache=True)
def _task_split(Cs, e):
    """(x0 (N,), Nb (N - rank, N)) of the task Cs x = e (Cs (rows, N)): the least-norm
    solution and an orthonormal basis of the null space, from the QR factors of Cs^T (Cs^T =
    Q R, so Cs = R^T Q1^T: x0 = Q1 R^-T e, Nb = Q2^T); where R is rank deficient (a diagonal
    entry below REDUNDANCY_RANK_TOL of the largest), from the SVD of Cs."""
    rows, N = Cs.shape
    R, Q = np.ascontiguousarray(Cs.T), np.empty((N, N))
    _householder(R, Q)
    big = 0.0
    for i in range(rows):
        big = max(big, abs(R[i, i]))
    full = big > 0
    for i in range(rows):
        full = full and abs(R[i, i]) > big * REDUNDANCY_RANK_TOL
    if full:
        y = np.empty(rows)
        for i in range(rows):
            t = e[i]
            for m in range(i):
                t -= R[m, i] * y[m]
            y[i] = t / R[i, i]
        return np.ascontiguousarray(Q[:, :rows]) @ y, np.ascontiguousarray(Q[:, rows:].T)
    U, s, Vt = np.linalg.svd(Cs)
    rank = 0
    for i in range(s.shape[0]):
        rank += s[i] > s[0] * REDUNDANCY_RANK_TOL
    x0 = np.zeros(N)
    for i in range(rank):
        x0 += Vt[i] * (U[:, i] @ e) / s[i]
    return x0, np.ascontiguousarray(Vt[rank:])


@njit(cache=True)
def null_space_qp(C, e, rows, S, Tm, yd, Gc, bc, Jr, r, lo, hi, reach, box, sweeps, tol, dq):
    """dq (N,) = S y of the QP of the module docstring in a metric's coordinates y: the least
    ||y - yd|| (S = diag(scale) Tm (N, N), x = Tm y the scaled coordinates), its null-space
    part scaled down to |x_i| <= box where it is larger; returns the largest violation left and
    the sweeps used.  ``rows``: 6 (pose) or 3 (point) task rows.  (:func:`null_space_direction`
    then :func:`scaled_step`: the box enters only the last.)"""
    N = C.shape[1]
    x0, Nz = np.empty(N), np.empty(N)
    big, worst, used = null_space_direction(C, e, rows, S, Tm, yd, Gc, bc, Jr, r, lo, hi, reach, sweeps, tol, x0, Nz)
    scaled_step(S, x0, Nz, big, box, dq)
    return worst, used


@njit(cache=True)
def null_space_direction(C, e, rows, S, Tm, yd, Gc, bc, Jr, r, lo, hi, reach, sweeps, tol, x0_out, nz_out):
    """The QP of :func:`null_space_qp` before its box: the task part x0 and the null-space part
    Nz (N,) of y into x0_out, nz_out; returns (max |Tm Nz|, the largest violation left, the
    sweeps used)."""
    x0, Nb = _task_split(C[:rows] @ S, e[:rows])
    z = Nb @ (yd - x0)
    A, b = _rows(Gc, bc, Jr, r, lo, hi, reach, S)
    Az = A @ np.ascontiguousarray(Nb.T)
    bz = b - A @ x0
    lam = np.zeros(A.shape[0])
    aa = np.zeros(A.shape[0])
    for i in range(A.shape[0]):
        aa[i] = _dot(Az, i, Az[i])
    used = 0
    for used in range(1, sweeps + 1):
        change = 0.0
        for i in range(A.shape[0]):
            if aa[i] <= SCENE_NORM_FLOOR:
                continue
            new = max(0.0, lam[i] + (bz[i] - _dot(Az, i, z)) / aa[i])
            d = new - lam[i]
            if d != 0.0:
                for j in range(z.shape[0]):
                    z[j] += d * Az[i, j]
                lam[i] = new
                change = max(change, abs(d) * np.sqrt(aa[i]))
        if change <= tol:
            break
    worst = 0.0
    for i in range(A.shape[0]):
        worst = max(worst, bz[i] - _dot(Az, i, z))
    Nz = np.ascontiguousarray(Nb.T) @ z
    x0_out[:] = x0
    nz_out[:] = Nz
    return np.max(np.abs(Tm @ Nz)), worst, used


@njit(cache=True, inline="always")
def _dot(A, i, z):
    """Row i of A (m, k) times z (k,): a loop (a BLAS call per row costs more than the row)."""
    t = 0.0
    for j in range(z.shape[0]):
        t += A[i, j] * z[j]
    return t


@njit(cache=True)
def scaled_step(S, x0, Nz, big, box, dq):
    """dq (N,) = S (x0 + Nz), Nz scaled by box / big where big (max |Tm Nz|) > box (the
    feasible set is convex and holds Nz = 0 where no row asks for more)."""
    if big > box:
        dq[:] = S @ (x0 + Nz * (box / big))
    else:
        dq[:] = S @ (x0 + Nz)


@njit(cache=True)
def gauss_newton_metric(Jr, scale, a2, gr, S, Tm, g):
    """The Gauss-Newton metric of sum a (r - c)^2 in the scaled coordinates x (dq = scale x):
    per module H = Js^T diag(a2) Js (Js = Jr diag(scale)) = L L^T, Tm = L^-T block-diagonal,
    S = diag(scale) Tm (N, N), and the gradient g (N,) = Js^T gr (gr = 2 a (r - c), (n, dof))."""
    n, dof = gr.shape
    Tm[:] = 0.0
    Js, H, Li = np.empty((dof, dof)), np.empty((dof, dof)), np.empty((dof, dof))
    for k in range(n):
        for i in range(dof):
            for j in range(dof):
                Js[i, j] = Jr[k, i, j] * scale[k * dof + j]
        for i in range(dof):
            for j in range(dof):
                t = 0.0
                for m in range(dof):
                    t += Js[m, i] * a2[k, m] * Js[m, j]
                H[i, j] = t
        tr = np.trace(H)
        for i in range(dof):
            H[i, i] += REDUNDANCY_RANK_TOL * tr / dof
        _cholesky_inverse(H, Li)
        for i in range(dof):
            for j in range(dof):
                Tm[k * dof + i, k * dof + j] = Li[j, i]
            t = 0.0
            for m in range(dof):
                t += Js[m, i] * gr[k, m]
            g[k * dof + i] = t
    for i in range(n * dof):
        S[i] = scale[i] * Tm[i]


@njit(cache=True)
def _cholesky_inverse(H, Li):
    """Li (d, d) = L^-1 of the Cholesky factor L (lower, H = L L^T) of H (d, d), overwriting H
    with L (NaN where H is not positive definite)."""
    d = H.shape[0]
    for j in range(d):
        for i in range(j, d):
            t = H[i, j]
            for m in range(j):
                t -= H[i, m] * H[j, m]
            H[i, j] = math.sqrt(t) if i == j else t / H[j, j]
    Li[:] = 0.0
    for i in range(d):
        Li[i, i] = 1.0 / H[i, i]
        for j in range(i):
            t = 0.0
            for m in range(j, i):
                t += H[i, m] * Li[m, j]
            Li[i, j] = -t / H[i, i]
