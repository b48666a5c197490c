"""cond of the 6 x 3n leg-to-end Jacobian of a sweep sample, fixed-size: the eigenvalues at the
ends of the spectrum of its 6 x 6 Gram matrix instead of a general SVD.

A = [G_1[:, :3] ... G_n[:, :3]] (:func:`shrm.modules.ups_ps_rps._kernels.sweep._leg_cond`'s
matrix, m/m and 1/m entries as the generic route's); M = A A^T / s (s its largest diagonal
entry: cond is scale-free), reduced to a tridiagonal T = Q^T M Q by four Householder
reflections, whose characteristic polynomial p (the three-term recurrence) has the eigenvalues
lambda_1 >= ... >= lambda_6 >= 0 of M as real roots.  Newton on p converges monotonically to
lambda_1 from Gershgorin's upper bound and to lambda_6 from 0 (p is real-rooted: no iterate
overshoots), and cond = sqrt(lambda_1 / lambda_6).  Forming M squares cond: its rounding moves
lambda_6 by ~12 eps lambda_1, so cond by ~6 eps cond**2 relative; where cond comes out above
RPS3_SWEEP_GRAM_COND_MAX (or any step fails) the caller takes the SVD route instead.

Imported only when numba is installed (extra ``fast``).
"""
import math

import numpy as np
from numba import njit

from ..tolerances import RPS3_SWEEP_GRAM_COND_MAX, RPS3_SWEEP_GRAM_NEWTON_MAX, RPS3_SWEEP_GRAM_ROOT_STEP


@njit(cache=True, inline="always", error_model="numpy")
def _gram(G, n, M):
    """M (6, 6) = A A^T over its largest diagonal entry, A = [G_k[:, :3]] (G (n, 6, 6)); False
    where M is not finite or its diagonal not positive."""
    for a in range(6):
        for b in range(a, 6):
            acc = 0.0
            for k in range(n):
                acc += G[k, a, 0] * G[k, b, 0] + G[k, a, 1] * G[k, b, 1] + G[k, a, 2] * G[k, b, 2]
            M[a, b] = acc
            M[b, a] = acc
    s = 0.0
    for a in range(6):
        if not (M[a, a] > 0.0 and M[a, a] < np.inf):
            return False
        s = max(s, M[a, a])
    inv = 1.0 / s
    for a in range(6):
        for b in range(6):
            M[a, b] *= inv
    return True


@njit(cache=True, inline="always", error_model="numpy")
def _tridiagonal(M, d, e, v, p):
    """The tridiagonal T = Q^T M Q of a symmetric M (6, 6) (destroyed): diagonal d (6,) and
    off-diagonal e (5,), by Householder reflections I - 2 v v^T / v^T v on columns 0..3."""
    for j in range(4):
        nrm = 0.0
        for i in range(j + 1, 6):
            nrm += M[i, j] * M[i, j]
        nrm = math.sqrt(nrm)
        x0 = M[j + 1, j]
        alpha = -nrm if x0 >= 0.0 else nrm
        e[j] = alpha
        vv = 0.0
        for i in range(j + 1, 6):
            v[i] = M[i, j]
        v[j + 1] = x0 - alpha
        for i in range(j + 1, 6):
            vv += v[i] * v[i]
        if vv > 0.0:  # M[j+1:, j+1:] <- H M H, H = I - 2 v v^T / vv: with p = M v 2/vv, w = p - (v.p / vv) v
            f = 2.0 / vv
            vp = 0.0
            for i in range(j + 1, 6):
                acc = 0.0
                for k in range(j + 1, 6):
                    acc += M[i, k] * v[k]
                p[i] = f * acc
                vp += v[i] * p[i]
            h = 0.5 * f * vp
            for i in range(j + 1, 6):
                p[i] -= h * v[i]
            for i in range(j + 1, 6):
                for k in range(j + 1, 6):
                    M[i, k] -= v[i] * p[k] + p[i] * v[k]
        d[j] = M[j, j]
    d[4], d[5], e[4] = M[4, 4], M[5, 5], M[5, 4]


@njit(cache=True, inline="always", error_model="numpy")
def _newton_step(d, e, x):
    """p(x) / p'(x) of T's characteristic polynomial p(x) = det(T - x I) (the three-term
    recurrence)."""
    p0, p1 = 1.0, d[0] - x
    q0, q1 = 0.0, -1.0
    for i in range(1, 6):
        b2 = e[i - 1] * e[i - 1]
        p0, p1 = p1, (d[i] - x) * p1 - b2 * p0
        q0, q1 = q1, (d[i] - x) * q1 - p0 - b2 * q0
    return p1 / q1


@njit(cache=True, inline="always", error_model="numpy")
def _extreme_root(d, e, x, up):
    """The largest (``up`` False: from x above it, decreasing) or smallest (``up`` True: from x
    below it, increasing) root of p by monotone Newton, ended by a step below
    RPS3_SWEEP_GRAM_ROOT_STEP relative (or one that turns back: rounding); NaN where it does not
    settle within RPS3_SWEEP_GRAM_NEWTON_MAX steps."""
    for _ in range(RPS3_SWEEP_GRAM_NEWTON_MAX):
        y = x - _newton_step(d, e, x)
        if not (y > x if up else y < x) or not abs(y) < np.inf:
            return x
        if abs(y - x) <= RPS3_SWEEP_GRAM_ROOT_STEP * abs(y):
            return y
        x = y
    return np.nan


@njit(cache=True, error_model="numpy")
def gram_cond(G, n, M, d, e, v, p):
    """cond (2-norm) of A = [G_1[:, :3] ... G_n[:, :3]] (G (n, 6, 6)) from its Gram matrix
    (module docstring), or NaN where that route does not answer (cond above
    RPS3_SWEEP_GRAM_COND_MAX, M not finite or not positive definite, Newton unsettled).
    Scratch M (6, 6), d, v, p (6,), e (5,)."""
    if not _gram(G, n, M):
        return np.nan
    _tridiagonal(M, d, e, v, p)
    top = 0.0
    for i in range(6):
        top = max(top, d[i] + (abs(e[i - 1]) if i > 0 else 0.0) + (abs(e[i]) if i < 5 else 0.0))
    hi = _extreme_root(d, e, top, False)
    lo = _extreme_root(d, e, 0.0, True)
    c = math.sqrt(hi / lo)
    return c if (lo > 0.0 and c <= RPS3_SWEEP_GRAM_COND_MAX) else np.nan
