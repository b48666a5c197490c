"""Compiled sigma_min of a hexapod's 6 x 6 leg Jacobian (twist form, angular columns over the
size: :func:`..jacobian.leg_sigma_min`) and the near-singularity flag of the tracking kernel.

- :func:`_sigma_min`: the value, by the Gram route (:func:`_gram_sigma_min`: Householder
  tridiagonal, Laguerre from below) where it is well conditioned, else the one-sided Jacobi SVD
  (:func:`_jacobi_sigma_min`);
- :func:`_above`: whether sigma_min is surely above a threshold, by one Cholesky factorisation
  of the shifted Gram matrix (the flag's bound: docs/hexapod-fk.md, "Tracking and the near-singularity flag").
"""
import math

import numba as nb
import numpy as np

from ....tolerances import JACOBI_MAX_SWEEPS
from ..tolerances import (
    HEXAPOD_GRAM_RATIO_MAX,
    HEXAPOD_LAGUERRE_MAX_STEPS,
    HEXAPOD_LAGUERRE_PROBE,
    HEXAPOD_LAGUERRE_STEP_TOL,
    HEXAPOD_SIGMA_SHIFT_EPS,
)

_EPS = 2.220446049250313e-16

#: the 15 column pairs of a 6 x 6 Jacobi sweep in 5 rounds of 3 disjoint pairs (the circle
#: method): consecutive rotations touch other columns, so their dependency chains overlap
PAIRS = np.array([[0, 5], [1, 4], [2, 3], [0, 4], [5, 3], [1, 2], [0, 3], [4, 2], [5, 1], [0, 2], [3, 1], [4, 5],
                  [0, 1], [2, 5], [3, 4]])


@nb.njit(cache=True)
def _sigma_min(J, size, M, d):
    """Smallest singular value of J (6, 6) with columns 3..5 over ``size``: by the Gram route
    (:func:`_gram_sigma_min`) where it is well conditioned, else by the Jacobi SVD
    (:func:`_jacobi_sigma_min`); M (6, 6), d (6,) scratch."""
    s = _gram_sigma_min(J, size, M, d)
    return s if s >= 0.0 else _jacobi_sigma_min(J, size, M, d)


@nb.njit(cache=True, error_model="numpy", inline="always")
def _gram(J, size, G, both):
    """G = Js^T Js (Js: J (6, 6) with columns 3..5 over ``size``, m) into the lower triangle of
    G (6, 6), and into the upper one too where ``both``; returns trace G."""
    tr = 0.0
    for a in range(6):
        sa = 1.0 / size if a >= 3 else 1.0
        for b in range(a + 1):
            sb = 1.0 / size if b >= 3 else 1.0
            g = 0.0
            for i in range(6):
                g += J[i, a] * J[i, b]
            G[a, b] = g * (sa * sb)
            if both:
                G[b, a] = G[a, b]
        tr += G[a, a]
    return tr


@nb.njit(cache=True, error_model="numpy")
def _gram_sigma_min(J, size, M, d):
    """sqrt of the smallest eigenvalue of G = Js^T Js (Js: J with columns 3..5 over ``size``):
    G into M, Householder-reduced to a tridiagonal (diagonal d, off-diagonal M[:5, 5]), then
    :func:`_laguerre_lowest`.  -1 where trace G / lambda_min exceeds HEXAPOD_GRAM_RATIO_MAX (the
    squared conditioning would show in the result) or Laguerre does not settle (G: :func:`_gram`)."""
    tr = _gram(J, size, M, True)
    _tridiagonal(M, d)
    low = d[0]
    for a in range(1, 6):
        low = min(low, d[a])
    if not tr <= HEXAPOD_GRAM_RATIO_MAX * low:  # lambda_min <= every diagonal entry: ill conditioned for sure
        return -1.0
    lam = _laguerre_lowest(d, M, tr / HEXAPOD_GRAM_RATIO_MAX)
    if not (lam > 0.0 and tr <= HEXAPOD_GRAM_RATIO_MAX * lam):
        return -1.0
    return math.sqrt(lam)


@nb.njit(cache=True, error_model="numpy")
def _tridiagonal(M, d):
    """Householder reduction of the symmetric M (6, 6) (both triangles, overwritten) to the
    tridiagonal of the same eigenvalues: its diagonal into d (6,), its off-diagonal into
    M[0:5, 5] (entry k: between rows k and k + 1)."""
    for k in range(4):
        s2 = 0.0
        for i in range(k + 1, 6):
            s2 += M[i, k] * M[i, k]
        x0 = M[k + 1, k]
        alpha = -math.copysign(math.sqrt(s2), x0)
        vv = s2 - x0 * x0 + (x0 - alpha) ** 2
        d[k] = M[k, k]
        if vv == 0.0:
            M[k, 5] = x0
            continue
        M[k + 1, k] = x0 - alpha  # v (entries k+1..5 of column k)
        beta = 2.0 / vv
        pv = 0.0
        for i in range(k + 1, 6):  # p = beta A v into row k (entries k+1..5), p.v
            p = 0.0
            for j in range(k + 1, 6):
                p += M[i, j] * M[j, k]
            M[k, i] = beta * p
            pv += M[k, i] * M[i, k]
        h = 0.5 * beta * pv
        for i in range(k + 1, 6):  # w = p - h v; A <- A - v w^T - w v^T
            M[k, i] -= h * M[i, k]
        for i in range(k + 1, 6):
            for j in range(k + 1, i + 1):
                M[i, j] -= M[i, k] * M[k, j] + M[k, i] * M[j, k]
                M[j, i] = M[i, j]
        M[k, 5] = alpha
    d[4], d[5] = M[4, 4], M[5, 5]
    M[4, 5] = M[5, 4]


@nb.njit(cache=True, error_model="numpy")
def _pivot_sums(d, M, x):
    """(all pivots positive, S1, S2) of the tridiagonal (diagonal d (6,), off-diagonal M[0:5, 5])
    at x: S1 = sum 1 / (lambda_i - x) = -p'/p, S2 = sum 1 / (lambda_i - x)**2 = (p'/p)**2 - p''/p
    of its characteristic polynomial p = det(T - x I) by the three-term recurrence of the leading
    minors p_i = (d_(i-1) - x) p_(i-1) - e_(i-2)**2 p_(i-2) and its derivatives (no division in
    the chain).  All pivots p_i / p_(i-1) positive: x is below the lowest eigenvalue (Sylvester)."""
    a0, a1, b0, b1, c0, c1 = 1.0, d[0] - x, 0.0, -1.0, 0.0, 0.0  # p, p', p'' of orders i - 2, i - 1
    pos = a1 > 0.0
    for i in range(1, 6):
        t, e2 = d[i] - x, M[i - 1, 5] * M[i - 1, 5]
        a0, a1, b0, b1, c0, c1 = a1, t * a1 - e2 * a0, b1, t * b1 - a1 - e2 * b0, c1, t * c1 - 2.0 * b1 - e2 * c0
        pos = pos and a1 > 0.0
    r = b1 / a1
    return pos, -r, r * r - c1 / a1


@nb.njit(cache=True, error_model="numpy")
def _laguerre_lowest(d, M, floor):
    """The smallest eigenvalue of the tridiagonal (diagonal d (6,), off-diagonal M[0:5, 5]) of a
    positive definite matrix by Laguerre's method on its characteristic polynomial (degree 6)
    from 0 (:func:`_pivot_sums`).  The plain step rises monotonically to the lowest eigenvalue
    (a polynomial of real roots; cubically once near it); where the estimated multiplicity
    m = S1**2 / S2 of the eigenvalues ahead is >= 1.5 (a near-double one: the semi-regular
    design's) the step for m = 2, which may overshoot: then the plain step from the last point
    below instead.  Done once a point x and x (1 + HEXAPOD_LAGUERRE_STEP_TOL) bracket it (the
    pivots' signs; probed once a plain step is below HEXAPOD_LAGUERRE_PROBE of x).  -1 where
    it does not settle within HEXAPOD_LAGUERRE_MAX_STEPS evaluations, or where the sums at 0
    show it below ``floor`` (lambda_min <= 6 / S1(0) and <= sqrt(6 / S2(0)))."""
    lo, x, plain, probe = 0.0, 0.0, 0.0, False
    for it in range(HEXAPOD_LAGUERRE_MAX_STEPS):
        pos, s1, s2 = _pivot_sums(d, M, x)
        if it == 0 and not (6.0 >= floor * s1 and 6.0 >= floor * floor * s2):
            return -1.0
        if not pos:  # above the lowest eigenvalue
            if probe or x <= lo * (1.0 + HEXAPOD_LAGUERRE_STEP_TOL):  # (the probe: it lies in [lo, x])
                return 0.5 * (lo + x)
            x, probe = lo + plain, False
            continue
        if probe:  # the probe is below it too: go on from there
            probe = False
        lo = x
        disc = max(6.0 * s2 - s1 * s1, 0.0)
        plain = 6.0 / (s1 + math.sqrt(5.0 * disc))
        if plain <= HEXAPOD_LAGUERRE_PROBE * x:  # next to it: the plain step, then the probe above
            x = lo + plain
            lo, x, probe = x, x * (1.0 + HEXAPOD_LAGUERRE_STEP_TOL), True
            continue
        x = lo + (6.0 / (s1 + math.sqrt(2.0 * disc)) if s1 * s1 >= 1.5 * s2 else plain)
    return -1.0


@nb.njit(cache=True)
def _jacobi_sigma_min(J, size, M, d):
    """Smallest singular value of J with columns 3..5 over ``size`` by one-sided Jacobi (Hestenes)
    on M (6, 6), the columns as its rows: column pairs (:data:`PAIRS`) rotated until orthogonal to rounding, d (6,) the
    squared column norms carried through the rotations; then the smallest column norm."""
    for i in range(6):                 # M[k] = column k of the scaled J (rows: contiguous)
        for k in range(6):
            M[k, i] = J[i, k] / size if k >= 3 else J[i, k]
    for _ in range(JACOBI_MAX_SWEEPS):
        rot = False
        for k in range(6):
            s2 = 0.0
            for i in range(6):
                s2 += M[k, i] * M[k, i]
            d[k] = s2
        for pq in range(15):
            a, b = PAIRS[pq, 0], PAIRS[pq, 1]
            g = 0.0
            for i in range(6):
                g += M[a, i] * M[b, i]
            if g * g <= (_EPS * _EPS) * (d[a] * d[b]):
                continue
            rot = True
            zeta = (d[b] - d[a]) / (2.0 * g)
            t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
            c = 1.0 / math.sqrt(1.0 + t * t)
            s = c * t
            for i in range(6):
                u, v = M[a, i], M[b, i]
                M[a, i], M[b, i] = c * u - s * v, s * u + c * v
            d[a] -= t * g
            d[b] += t * g
        if not rot:
            break
    out = np.inf
    for k in range(6):
        s2 = 0.0
        for i in range(6):
            s2 += M[k, i] * M[k, i]
        out = min(out, math.sqrt(s2))
    return out


@nb.njit(cache=True, error_model="numpy")
def _above(J, size, tau, G):
    """True where sigma_min of J (6, 6) with columns 3..5 over ``size`` is surely above ``tau``
    (>= 0): the Cholesky factorisation of G - mu I, G = Js^T Js (:func:`_gram`, into G (6, 6),
    its lower triangle overwritten by the factor) and mu = tau**2 + HEXAPOD_SIGMA_SHIFT_EPS eps
    trace G, runs with positive pivots.  The shift exceeds the rounding of G and of the factorisation (each within
    ~(6 + 7) 6 eps max_a G_aa in the 2-norm), so then lambda_min(G) > tau**2 exactly, and by
    more than an SVD's rounding.  False: not shown (sigma_min near or below ``tau``)."""
    tr = _gram(J, size, G, False)
    mu = tau * tau + HEXAPOD_SIGMA_SHIFT_EPS * _EPS * tr
    for k in range(6):
        s = G[k, k] - mu
        for j in range(k):
            s -= G[k, j] * G[k, j]
        if not s > 0.0:
            return False
        s = math.sqrt(s)
        G[k, k] = s
        ir = 1.0 / s
        for i in range(k + 1, 6):
            t = G[i, k]
            for j in range(k):
                t -= G[i, j] * G[k, j]
            G[i, k] = t * ir
    return True
