"""Compiled small linear algebra: 3x3 solves with the regularity test, sigma_min of a 3x3
matrix, 2-norm condition numbers by one-sided Jacobi SVD, small solves with partial pivoting, the
solve of a Cholesky factor (the normal equations of the arm IK steps and the redundancy QP).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ...tolerances import JACOBI_MAX_SWEEPS, PINV_RCOND, SIGMA_MIN_MAX_ITER, SIGMA_MIN_STEP_TOL
from ..linalg import solve3_cs
from .bind import compiled

#: the shared 3x3 solve with its regularity test (shrm.numerics.linalg.solve3_cs), compiled;
#: inlined, so that it takes the error model of the loop it is in
_solve3_regular = compiled(solve3_cs, inline="always")



EPS = 2.220446049250313e-16


@njit(cache=True, error_model="numpy")
def _solve3(J, f, dx):
    """J dx = f for a 3x3 J (row-major, 9 entries); pseudo-inverse where J is (near) singular,
    with the criterion of numerics.linalg._solve3 (|det| <= SOLVE3_RCOND max|J|**3)."""
    ok, dx[0], dx[1], dx[2] = _solve3_regular(J[0], J[1], J[2], J[3], J[4], J[5], J[6], J[7], J[8], f[0], f[1], f[2])
    if ok:
        return
    M = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            M[i, j] = J[3 * i + j]
            if not np.isfinite(M[i, j]):
                dx[0] = np.nan
                dx[1] = np.nan
                dx[2] = np.nan
                return
    P = np.linalg.pinv(M, PINV_RCOND)
    for i in range(3):
        dx[i] = P[i, 0] * f[0] + P[i, 1] * f[1] + P[i, 2] * f[2]


@njit(cache=True, inline="always")
def _invariants3(J):
    """(det J, t = |J|_F**2, m = the sum of the squared 2x2 minors of J) of a 3x3 matrix (9
    entries, row-major): the coefficients of det(lambda I - J^T J) (:func:`_sigma_min3_near`)."""
    a, b, c, d, e, f, g, h, i = J[0], J[1], J[2], J[3], J[4], J[5], J[6], J[7], J[8]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    t = a * a + b * b + c * c + d * d + e * e + f * f + g * g + h * h + i * i
    m = ((a * e - b * d) ** 2 + (a * f - c * d) ** 2 + (b * f - c * e) ** 2
         + (a * h - b * g) ** 2 + (a * i - c * g) ** 2 + (b * i - c * h) ** 2
         + (d * h - e * g) ** 2 + (d * i - f * g) ** 2 + (e * i - f * h) ** 2)
    return det, t, m


@njit(cache=True, inline="always")
def _sigma_min3_near(J, guess):
    """Smallest singular value of a 3x3 matrix (9 entries, row-major), Newton started near a
    guess of sigma_min**2 (pure number; 0 or NaN: no guess).

    sigma_min**2 is the smallest root of det(lambda I - J^T J) = lambda**3 - t lambda**2 +
    m lambda - det(J)**2, with t = |J|_F**2 and m the sum of the squared 2x2 minors of J
    (Cauchy-Binet); the cubic is concave and increasing on [0, lambda_min], so Newton from
    any point of that interval climbs to it monotonically.  The start is d2 / m (the first
    Newton iterate from 0, a lower bound), or the guess where it is larger, below the cubic's
    inflection t / 3 and on its rising part: from a guess above the root one Newton step
    lands below it (the tangent of a concave function lies above it), and the climb goes on
    from there (from d2 / m should the step land below that).  A guess changes the number of
    steps (9 on average from d2 / m for the leg Jacobians of a sweep of the paper arm, 4.5 from
    guesses 0.1 % off), not the root beyond the cubic's rounding (tests/test_singularity.py).  All three invariants come from J itself, so a small sigma_min keeps its absolute
    accuracy eps |J| (no squaring of the condition number)."""
    det, t, m = _invariants3(J)
    if not (np.isfinite(det) and np.isfinite(t) and np.isfinite(m)):
        return np.nan
    d2 = det * det
    if d2 == 0.0:
        return 0.0
    lam = d2 / m  # the first Newton iterate from 0; a lower bound of lambda_min
    if guess > lam and 3.0 * guess < t:
        q = ((guess - t) * guess + m) * guess - d2
        dq = (3.0 * guess - 2.0 * t) * guess + m
        if dq > 0.0:
            lam = max(lam, guess - q / dq) if q > 0.0 else guess
    for _ in range(SIGMA_MIN_MAX_ITER):
        q = ((lam - t) * lam + m) * lam - d2
        dq = (3.0 * lam - 2.0 * t) * lam + m
        if q >= 0.0 or dq <= 0.0:
            break
        step = -q / dq
        lam += step
        if step <= SIGMA_MIN_STEP_TOL * lam:
            break
    return math.sqrt(lam)


@njit(cache=True)
def _sigma_min3(J):
    """Smallest singular value of a 3x3 matrix (9 entries, row-major): :func:`_sigma_min3_near`
    without a guess (Newton from d2 / m)."""
    return _sigma_min3_near(J, 0.0)


@njit(cache=True)
def _pair_order(n):
    """All column pairs (p < q) of n columns, in rounds of disjoint pairs (circle method)."""
    m = n + (n % 2)
    P = np.empty((n * (n - 1) // 2, 2), np.int64)
    k = 0
    for r in range(m - 1):
        # player 0 fixed, players 1..m-1 on a circle turned by r: x_j = 1 + (j + r) mod (m-1);
        # pairs (0, x_0) and (x_i, x_(m-1-i)) for i = 1 .. m/2 - 1
        for i in range(m // 2):
            if i == 0:
                a = 0
                b = 1 + r % (m - 1)
            else:
                a = 1 + (i + r) % (m - 1)
                b = 1 + (m - 1 - i + r) % (m - 1)
            if a < n and b < n:
                P[k, 0] = min(a, b)
                P[k, 1] = max(a, b)
                k += 1
    return P[:k]


@njit(cache=True)
def _cond_jacobi(A, W, d, P):
    """2-norm condition number of a square matrix by one-sided Jacobi SVD (Hestenes) on a
    copy W: column pairs are rotated until orthogonal to rounding, the singular values are
    then the column norms.  The squared norms d are carried through the rotations
    (d_p - t g, d_q + t g) and recomputed at each sweep.  The pairs P come in round-robin
    order (_pair_order): consecutive rotations touch disjoint columns, so the processor
    overlaps their dependency chains.  inf when singular, NaN when not finite."""
    n = A.shape[0]
    for i in range(n):
        for j in range(n):
            W[i, j] = A[i, j]
            if not np.isfinite(W[i, j]):
                return np.nan
    for _ in range(JACOBI_MAX_SWEEPS):
        for j in range(n):
            s2 = 0.0
            for i in range(n):
                s2 += W[i, j] * W[i, j]
            d[j] = s2
        rot = False
        for pq in range(P.shape[0]):
            p = P[pq, 0]
            q = P[pq, 1]
            ga = 0.0
            for i in range(n):
                ga += W[i, p] * W[i, q]
            al = d[p]
            be = d[q]
            if ga * ga <= (EPS * EPS) * (al * be):
                continue
            rot = True
            zeta = (be - al) / (2.0 * ga)
            t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
            c = 1.0 / math.sqrt(1.0 + t * t)
            s = c * t
            for i in range(n):
                wp = W[i, p]
                wq = W[i, q]
                W[i, p] = c * wp - s * wq
                W[i, q] = s * wp + c * wq
            d[p] = al - t * ga
            d[q] = be + t * ga
        if not rot:
            break
    smax = 0.0
    smin = np.inf
    for j in range(n):
        s2 = 0.0
        for i in range(n):
            s2 += W[i, j] * W[i, j]
        sv = math.sqrt(s2)
        smax = max(smax, sv)
        smin = min(smin, sv)
    if smin == 0.0:
        return np.inf
    return smax / smin


@njit(cache=True)
def conds(J, out):
    """2-norm condition numbers of N square matrices J (N, k, k)."""
    W = np.empty((J.shape[1], J.shape[2]))
    d = np.empty(J.shape[2])
    P = _pair_order(J.shape[2])
    for m in range(J.shape[0]):
        out[m] = _cond_jacobi(J[m], W, d, P)


@njit(cache=True, inline="always")
def _gesv(A, B, X, m, M):
    """X[m] = A[m]^-1 B[m] for one small system of stacks A (N, k, k), B (N, k, r), X (N, k, r),
    by Gaussian elimination with partial pivoting (as LAPACK's gesv); M (k, k) scratch.
    Returns False when a pivot is exactly zero."""
    k = A.shape[1]
    r = B.shape[2]
    for i in range(k):
        for j in range(k):
            M[i, j] = A[m, i, j]
        for j in range(r):
            X[m, i, j] = B[m, i, j]
    for c in range(k):
        p = c
        big = abs(M[c, c])
        for i in range(c + 1, k):
            if abs(M[i, c]) > big:
                big = abs(M[i, c])
                p = i
        if big == 0.0:
            return False
        if p != c:
            for j in range(k):
                t = M[c, j]
                M[c, j] = M[p, j]
                M[p, j] = t
            for j in range(r):
                t = X[m, c, j]
                X[m, c, j] = X[m, p, j]
                X[m, p, j] = t
        inv = 1.0 / M[c, c]
        for i in range(c + 1, k):
            f = M[i, c] * inv
            if f != 0.0:
                for j in range(c + 1, k):
                    M[i, j] -= f * M[c, j]
                for j in range(r):
                    X[m, i, j] -= f * X[m, c, j]
    for i in range(k - 1, -1, -1):
        for j in range(r):
            s = X[m, i, j]
            for q in range(i + 1, k):
                s -= M[i, q] * X[m, q, j]
            X[m, i, j] = s / M[i, i]
    return True


@njit(cache=True)
def solve_small(A, B, X):
    """X = A^-1 B for N small systems: A (N, k, k), B (N, k, r) -> X (N, k, r), by Gaussian
    elimination with partial pivoting (:func:`_gesv`).  Returns False when a pivot is exactly
    zero (the caller then lets numpy raise its LinAlgError)."""
    M = np.empty((A.shape[1], A.shape[1]))
    for m in range(A.shape[0]):
        if not _gesv(A, B, X, m, M):
            return False
    return True


@njit(cache=True, error_model="numpy")
def cholesky_solve(A, m, rhs, y):
    """y (m,) = (G G^T)^-1 rhs for the Cholesky factor G in A's lower triangle (m x m; the rest
    of A is not read): G w = rhs, then G^T y = w (y may not alias rhs)."""
    for a in range(m):
        s = rhs[a]
        for q in range(a):
            s -= A[a, q] * y[q]
        y[a] = s / A[a, a]
    for a in range(m - 1, -1, -1):
        s = y[a]
        for q in range(a + 1, m):
            s -= A[q, a] * y[q]
        y[a] = s / A[a, a]
