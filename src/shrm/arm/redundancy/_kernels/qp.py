"""Compiled steps of the fast route in the poses' scaled coordinates x = dq / scale (lengths over
the module's size, angles in rad).

:func:`min_norm_step` is the Newton step onto the task (the least ||x|| with C dq = e).
:func:`null_space_qp` is the step of the null-space iteration in a metric's coordinates y
(dq = S y, x = Tm y; :func:`gauss_newton_metric`): the y nearest a wanted yd with C dq = e
(equality, solved in a null-space basis from the Householder QR of (C S)^T, the basis applied by
its reflectors and never formed, or from the SVD where that is rank deficient), the linearised
clearances
Gc dq >= bc and the strokes lo <= r + Jr dq <= hi (rows only for legs within reach of a limit),
its null-space part then scaled into the box |x_i| <= box; the inequalities by Hildreth's dual
coordinate ascent (the dual of a least-distance problem is a bound-constrained quadratic; each
sweep maximises it over one multiplier at a time: Hildreth 1957, Luenberger & Ye, Linear and
Nonlinear Programming, 14.6).
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.linalg import cholesky_solve
from ....tolerances import REDUNDANCY_RANK_TOL, SCENE_NORM_FLOOR


@njit(cache=True)
def min_norm_step(C, e, rows, scale, dq):
    """dq (N,) = scale * Cs^T (Cs Cs^T)^-1 e with Cs = C[:rows] diag(scale) (the normal matrix by
    its Cholesky factor); False when Cs Cs^T is not finite or not positive definite (a pivot
    <= 0: singular, or so near it that rounding decides)."""
    N = C.shape[1]
    A, y = np.empty((rows, rows)), np.empty(rows)
    for i in range(rows):
        for j in range(i + 1):
            t = 0.0
            for c in range(N):
                t += (C[i, c] * scale[c]) * (C[j, c] * scale[c])
            A[i, j] = t
    for j in range(rows):  # (A = L L^T, L into A's lower triangle)
        for i in range(j, rows):
            t = A[i, j]
            for m in range(j):
                t -= A[i, m] * A[j, m]
            if i == j:
                if not t > 0.0 or not t < np.inf:
                    return False
                A[j, j] = math.sqrt(t)
            else:
                A[i, j] = t / A[j, j]
    cholesky_solve(A, rows, e, y)
    for c in range(N):
        t = 0.0
        for i in range(rows):
            t += (C[i, c] * scale[c]) * y[i]
        dq[c] = scale[c] * t
    return True


@njit(cache=True, inline="always")
def _row_by_blocks(G, q, S, dof, out):
    """out[q] = G[q] @ S for S (N, N) block-diagonal, one dof x dof block per module (the
    metric's S: :func:`gauss_newton_metric`), block by block."""
    for k in range(S.shape[0] // dof):
        o = k * dof
        for j in range(dof):
            t = 0.0
            for i in range(dof):
                t += G[q, o + i] * S[o + i, o + j]
            out[q, o + j] = t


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
    for q in range(Gc.shape[0]):
        _row_by_blocks(Gc, q, S, dof, A)
        b[q] = bc[q]
    m = Gc.shape[0]
    for k in range(n):
        o = k * dof
        for i in range(dof):
            for sign, need, use in ((1.0, lo[k, i] - r[k, i], r[k, i] - lo[k, i] < reach[k]),
                                    (-1.0, r[k, i] - hi[k, i], hi[k, i] - r[k, i] < reach[k])):
                if use:  # (sign Jr[k, i] @ S's rows of module k: its block only)
                    for j in range(dof):
                        f = sign * Jr[k, i, j]
                        for c in range(dof):
                            A[m, o + c] += f * S[o + j, o + c]
                    b[m] = need
                    m += 1
    return A, b


@njit(cache=True)
def _reflect(Cs, R, V, vn):
    """The Householder QR of Cs^T (Cs (m, N), m <= N; Golub & Van Loan, Matrix Computations,
    5.2.1): R (N, m) in place upper triangular in its top m rows, reflector j's vector in V[j:,
    j] and its squared norm in vn[j] (0: no reflection, the column below j was zero), so that
    Cs^T = H_0 ... H_{m-1} R with H_j = I - 2 v_j v_j^T / vn[j]."""
    m, N = Cs.shape
    for i in range(N):
        for j in range(m):
            R[i, j] = Cs[j, i]
    for j in range(m):
        nrm = 0.0
        for i in range(j, N):
            nrm += R[i, j] * R[i, j]
        nrm = math.sqrt(nrm)
        vn[j] = 0.0
        if nrm == 0.0:
            continue
        alpha = -nrm if R[j, j] >= 0 else nrm
        t = 0.0
        for i in range(j, N):
            V[i, j] = R[i, j] - alpha if i == j else R[i, j]
            t += V[i, j] * V[i, j]
        vn[j] = t
        for c in range(j, m):
            t = 0.0
            for i in range(j, N):
                t += V[i, j] * R[i, c]
            f = 2.0 * t / vn[j]
            for i in range(j, N):
                R[i, c] -= f * V[i, j]


@njit(cache=True, inline="always")
def _apply(V, vn, w, transposed):
    """w (N,) <- Q^T w (``transposed``) or Q w, Q = H_0 ... H_{m-1} (:func:`_reflect`)."""
    N, m = V.shape
    for s in range(m):
        j = s if transposed else m - 1 - s
        if vn[j] == 0.0:
            continue
        t = 0.0
        for i in range(j, N):
            t += V[i, j] * w[i]
        f = 2.0 * t / vn[j]
        for i in range(j, N):
            w[i] -= f * V[i, j]


@njit(cache=True)
def _task_split(Cs, e):
    """The task Cs x = e (Cs (rows, N)): (x0 (N,), full, V (N, rows), vn (rows,), Nb (k, N)),
    x0 the least-norm solution, the null space's orthonormal basis either implicit (``full``:
    the last N - rows columns of Q of the Householder QR Cs^T = Q R, :func:`_reflect`, so Cs =
    R^T Q1^T and x0 = Q1 R^-T e; :func:`_to_null`, :func:`_from_null` apply it) or, where R is
    rank deficient (a diagonal entry below REDUNDANCY_RANK_TOL of the largest), the rows Nb of
    the SVD's V^T beyond the rank."""
    rows, N = Cs.shape
    R, V, vn = np.empty((N, rows)), np.zeros((N, rows)), np.empty(rows)
    _reflect(Cs, R, V, vn)
    big = 0.0
    for i in range(rows):
        big = max(big, abs(R[i, i]))
    full = big > 0
    for i in range(rows):
        full = full and abs(R[i, i]) > big * REDUNDANCY_RANK_TOL
    x0 = np.zeros(N)
    if full:
        for i in range(rows):  # (R^T y = e, y into x0's top; then x0 = Q [y; 0])
            t = e[i]
            for m in range(i):
                t -= R[m, i] * x0[m]
            x0[i] = t / R[i, i]
        _apply(V, vn, x0, False)
        return x0, True, V, vn, np.zeros((0, N))
    U, s, Vt = np.linalg.svd(Cs)
    rank = 0
    for i in range(s.shape[0]):
        rank += s[i] > s[0] * REDUNDANCY_RANK_TOL
    for i in range(rank):
        x0 += Vt[i] * (U[:, i] @ e) / s[i]
    return x0, False, V, vn, np.ascontiguousarray(Vt[rank:])


@njit(cache=True)
def _to_null(split, u, w, out):
    """out (k,) = Nb u: the null-space coordinates of u (N,) (:func:`_task_split`'s ``split``;
    w (N,) scratch)."""
    full, V, vn, Nb = split[1], split[2], split[3], split[4]
    if full:
        w[:] = u
        _apply(V, vn, w, True)
        rows = V.shape[1]
        for i in range(out.shape[0]):
            out[i] = w[rows + i]
        return
    for i in range(out.shape[0]):
        t = 0.0
        for c in range(u.shape[0]):
            t += Nb[i, c] * u[c]
        out[i] = t


@njit(cache=True)
def _from_null(split, z, out):
    """out (N,) = Nb^T z (:func:`_to_null`'s transpose)."""
    full, V, vn, Nb = split[1], split[2], split[3], split[4]
    if full:
        rows = V.shape[1]
        for i in range(rows):
            out[i] = 0.0
        for i in range(z.shape[0]):
            out[rows + i] = z[i]
        _apply(V, vn, out, False)
        return
    out[:] = 0.0
    for i in range(z.shape[0]):
        for c in range(out.shape[0]):
            out[c] += Nb[i, c] * z[i]


@njit(cache=True)
def null_dimension(split):
    """k: the dimension of the task's null space (:func:`_task_split`)."""
    return split[2].shape[0] - split[2].shape[1] if split[1] else split[4].shape[0]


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
    scaled_step(S, r.shape[1], x0, Nz, big, box, dq)
    return worst, used


@njit(cache=True)
def null_space_direction(C, e, rows, S, Tm, yd, Gc, bc, Jr, r, lo, hi, reach, sweeps, tol, x0_out, nz_out):
    """The QP of :func:`null_space_qp` before its box: the task part x0 and the null-space part
    Nz (N,) of y into x0_out, nz_out; returns (max |Tm Nz|, the largest violation left, the
    sweeps used).  S and Tm are block-diagonal (one dof x dof block per module), and the
    null-space basis is applied, not formed (:func:`_task_split`)."""
    n, dof = r.shape
    N = n * dof
    Cs = np.empty((rows, N))  # (C[:rows] @ S)
    for q in range(rows):
        _row_by_blocks(C, q, S, dof, Cs)
    split = _task_split(Cs, e[:rows])
    x0 = split[0]
    kdim = null_dimension(split)
    w, u, z = np.empty(N), np.empty(N), np.empty(kdim)
    for c in range(N):
        u[c] = yd[c] - x0[c]
    _to_null(split, u, w, z)
    A, b = _rows(Gc, bc, Jr, r, lo, hi, reach, S)
    M = A.shape[0]
    Az, bz = np.empty((M, kdim)), np.empty(M)
    for i in range(M):
        _to_null(split, A[i], w, Az[i])
        t = 0.0
        for c in range(N):
            t += A[i, c] * x0[c]
        bz[i] = b[i] - t
    lam = np.zeros(M)
    aa = np.zeros(M)
    for i in range(M):
        aa[i] = _dot(Az, i, Az[i])
    used = 0
    for used in range(1, sweeps + 1):
        change = 0.0
        for i in range(M):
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
    for i in range(M):
        worst = max(worst, bz[i] - _dot(Az, i, z))
    _from_null(split, z, nz_out)
    x0_out[:] = x0
    return _block_max(Tm, dof, nz_out), worst, used


@njit(cache=True, inline="always")
def _dot(A, i, z):
    """Row i of A (m, k) times z (k,): a loop (a BLAS call per row costs more than the row)."""
    t = 0.0
    for j in range(z.shape[0]):
        t += A[i, j] * z[j]
    return t


@njit(cache=True)
def _block_max(Tm, dof, v):
    """max |Tm v| for Tm (N, N) block-diagonal (dof x dof blocks)."""
    big = 0.0
    for o in range(0, v.shape[0], dof):
        for i in range(dof):
            t = 0.0
            for j in range(dof):
                t += Tm[o + i, o + j] * v[o + j]
            big = max(big, abs(t))
    return big


@njit(cache=True)
def scaled_step(S, dof, x0, Nz, big, box, dq):
    """dq (N,) = S (x0 + Nz), Nz scaled by box / big where big (max |Tm Nz|) > box (the
    feasible set is convex and holds Nz = 0 where no row asks for more); S block-diagonal
    (dof x dof blocks)."""
    f = box / big if big > box else 1.0
    for o in range(0, dq.shape[0], dof):
        for i in range(dof):
            t = 0.0
            for j in range(dof):
                t += S[o + i, o + j] * (x0[o + j] + Nz[o + j] * f)  # (f = 1.0: Nz exactly)
            dq[o + i] = t


@njit(cache=True)
def gauss_newton_metric(Jr, scale, a2, gr, S, Tm, g, yd):
    """The Gauss-Newton metric of sum a (r - c)^2 in the scaled coordinates x (dq = scale x):
    per module H = Js^T diag(a2) Js (Js = Jr diag(scale)) = L L^T, Tm = L^-T block-diagonal,
    S = diag(scale) Tm (N, N), the gradient g (N,) = Js^T gr (gr = 2 a (r - c), (n, dof)) and
    the Gauss-Newton step in the metric's coordinates yd (N,) = -Tm^T g."""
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
    for k in range(n):
        o = k * dof
        for i in range(dof):
            t = 0.0
            for j in range(dof):
                t += Tm[o + j, o + i] * g[o + j]
            yd[o + i] = -t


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
