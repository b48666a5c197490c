"""Compiled Newton tracking of hexapods: :func:`..newton.newton` step for step, per module, and
sigma_min of the scaled twist-form Jacobian (:func:`..jacobian.leg_sigma_min`) by one-sided
Jacobi SVD.

Scratch of one module (allocated once per call, :func:`_scratch`): q (4,) quaternion, p (3,),
Rb (6, 3) = R b_j, e (6, 3) unit legs, f (6,) residuals, J (6, 6), dx (6,), M (6, 6) the
elimination's copy, d (6,) squared column norms of the Jacobi sweeps, dq (4,) a step's turn.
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
    HEXAPOD_NEWTON_RES_STOP,
    HEXAPOD_NEWTON_STEP_TOL,
    HEXAPOD_SERIES_ANGLE,
    HEXAPOD_SERIES_SIN,
)

_EPS = 2.220446049250313e-16
#: the scratch of one module: (name, shape)
SCRATCH = (("q", (4,)), ("p", (3,)), ("Rb", (6, 3)), ("e", (6, 3)), ("f", (6,)), ("J", (6, 6)),
           ("dx", (6,)), ("M", (6, 6)), ("d", (6,)), ("dq", (4,)))


@nb.njit(cache=True, inline="always")
def _quaternion(rx, ry, rz, q):
    """q (4,) of the rotation vector (rx, ry, rz) (:func:`..geometry.quaternion`)."""
    t = math.sqrt(rx * rx + ry * ry + rz * rz)
    s = 0.5 - t * t / 48.0 if t < HEXAPOD_SERIES_ANGLE else math.sin(0.5 * t) / t
    q[0], q[1], q[2], q[3] = math.cos(0.5 * t), s * rx, s * ry, s * rz


@nb.njit(cache=True)
def _residual(A, B, r, q, p, Rb, e, f):
    """f = r(q, p) - r (6,), Rb = R b_j and the unit legs e (6, 3); returns max |f| (m)."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    R00, R01, R02 = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    R10, R11, R12 = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    R20, R21, R22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    big = 0.0
    for j in range(6):
        b0, b1, b2 = B[j, 0], B[j, 1], B[j, 2]
        Rb[j, 0] = R00 * b0 + R01 * b1 + R02 * b2
        Rb[j, 1] = R10 * b0 + R11 * b1 + R12 * b2
        Rb[j, 2] = R20 * b0 + R21 * b1 + R22 * b2
        s2 = 0.0
        for a in range(3):
            e[j, a] = Rb[j, a] + p[a] - A[j, a]
            s2 += e[j, a] * e[j, a]
        rj = math.sqrt(s2)
        ir = 1.0 / rj
        for a in range(3):
            e[j, a] *= ir
        f[j] = rj - r[j]
        if not abs(f[j]) <= big:
            big = abs(f[j]) if math.isfinite(f[j]) else np.inf
    return big if big < np.inf else np.nan


@nb.njit(cache=True, inline="always")
def _jacobian(Rb, e, J):
    """J (6, 6): rows [e_j, (R b_j) x e_j] (:mod:`..jacobian`)."""
    for j in range(6):
        for a in range(3):
            J[j, a] = e[j, a]
        J[j, 3] = Rb[j, 1] * e[j, 2] - Rb[j, 2] * e[j, 1]
        J[j, 4] = Rb[j, 2] * e[j, 0] - Rb[j, 0] * e[j, 2]
        J[j, 5] = Rb[j, 0] * e[j, 1] - Rb[j, 1] * e[j, 0]


@nb.njit(cache=True)
def _solve6(J, f, dx, M):
    """dx = -J^-1 f by Gaussian elimination with partial pivoting (M: J's copy); False when a
    pivot is exactly zero."""
    for i in range(6):
        dx[i] = -f[i]
        for k in range(6):
            M[i, k] = J[i, k]
    for c in range(6):
        piv, big = c, abs(M[c, c])
        for i in range(c + 1, 6):
            if abs(M[i, c]) > big:
                piv, big = i, abs(M[i, c])
        if not big > 0.0:
            return False
        if piv != c:
            for k in range(6):
                M[c, k], M[piv, k] = M[piv, k], M[c, k]
            dx[c], dx[piv] = dx[piv], dx[c]
        ip = 1.0 / M[c, c]
        for i in range(c + 1, 6):
            g = M[i, c] * ip
            for k in range(c + 1, 6):
                M[i, k] -= g * M[c, k]
            dx[i] -= g * dx[c]
    for i in range(5, -1, -1):
        s = dx[i]
        for k in range(i + 1, 6):
            s -= M[i, k] * dx[k]
        dx[i] = s / M[i, i]
    return True


@nb.njit(cache=True)
def _turn(dx, q, dq):
    """q <- q(dw) q, renormalised (dw = dx[3:], rad); dq (4,) scratch."""
    _quaternion(dx[3], dx[4], dx[5], dq)
    w = dq[0] * q[0] - dq[1] * q[1] - dq[2] * q[2] - dq[3] * q[3]
    x = dq[0] * q[1] + q[0] * dq[1] + dq[2] * q[3] - dq[3] * q[2]
    y = dq[0] * q[2] + q[0] * dq[2] + dq[3] * q[1] - dq[1] * q[3]
    z = dq[0] * q[3] + q[0] * dq[3] + dq[1] * q[2] - dq[2] * q[1]
    n = math.sqrt(w * w + x * x + y * y + z * z)
    q[0], q[1], q[2], q[3] = w / n, x / n, y / n, z / n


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


@nb.njit(cache=True, error_model="numpy")
def _gram_sigma_min(J, size, M, d):
    """sqrt of the smallest eigenvalue of G = Js^T Js (Js: J with columns 3..5 over ``size``):
    G into M, Householder-reduced to a tridiagonal (diagonal d, off-diagonal M[:5, 5]), then
    :func:`_laguerre_lowest`.  -1 where trace G / lambda_min exceeds HEXAPOD_GRAM_RATIO_MAX (the
    squared conditioning would show in the result) or Laguerre does not settle."""
    tr = 0.0
    for a in range(6):
        sa = 1.0 / size if a >= 3 else 1.0
        for b in range(a + 1):
            sb = 1.0 / size if b >= 3 else 1.0
            g = 0.0
            for i in range(6):
                g += J[i, a] * J[i, b]
            M[a, b] = M[b, a] = g * (sa * sb)
        tr += M[a, a]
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


@nb.njit(cache=True, inline="always")
def _rotation_vector(q, out):
    """The rotation vector of q into out[3], out[4], out[5] (:func:`..geometry.rotation_vector`)."""
    n = math.sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    sgn = -1.0 if q[0] < 0 else 1.0
    if n < HEXAPOD_SERIES_SIN:
        g = 2.0 / abs(q[0])
    else:
        g = 2.0 * math.atan2(n, abs(q[0])) / n
    for a in range(3):
        out[3 + a] = sgn * g * q[1 + a]


@nb.njit(cache=True)
def _distance(x0, x, q, q0, size):
    """max(|p - p0| / size, the angle between q0 and q) (:func:`..pose.pose_distance`) of poses
    x0, x (6,), q the quaternion of x; q0 (4,) scratch."""
    _quaternion(x0[3], x0[4], x0[5], q0)
    sgn = -1.0 if q[0] * q0[0] + q[1] * q0[1] + q[2] * q0[2] + q[3] * q0[3] < 0 else 1.0
    dm, dp, dd = 0.0, 0.0, 0.0
    for a in range(4):
        dm += (q[a] - sgn * q0[a]) ** 2
        dp += (q[a] + sgn * q0[a]) ** 2
    for a in range(3):
        dd += (x[a] - x0[a]) ** 2
    return max(math.sqrt(dd) / size, 4.0 * math.atan2(math.sqrt(dm), math.sqrt(dp)))


@nb.njit(cache=True)
def _scratch():
    """The arrays of :data:`SCRATCH`, in its order."""
    return (np.empty(4), np.empty(3), np.empty((6, 3)), np.empty((6, 3)), np.empty(6), np.empty((6, 6)),
            np.empty(6), np.empty((6, 6)), np.empty(6), np.empty(4))


@nb.njit(cache=True)
def _newton(A, B, r, x0, unit, max_iter, sc, out):
    """One module's Newton from x0 (6,) at legs r (6,): the pose into out (6,); returns the steps."""
    q, p, Rb, e, f, J, dx, M, d, dq = sc
    _quaternion(x0[3], x0[4], x0[5], q)
    for a in range(3):
        p[a] = x0[a]
    finite = True
    for a in range(6):
        finite = finite and math.isfinite(x0[a])
    steps = 0
    for _ in range(max_iter if finite else 0):
        if _residual(A, B, r, q, p, Rb, e, f) <= HEXAPOD_NEWTON_RES_STOP * unit:
            break
        _jacobian(Rb, e, J)
        if not _solve6(J, f, dx, M):
            dx[:] = np.nan
        for a in range(3):
            p[a] += dx[a]
        _turn(dx, q, dq)
        steps += 1
        step = max(max(abs(dx[0]), abs(dx[1]), abs(dx[2])) / unit, max(abs(dx[3]), abs(dx[4]), abs(dx[5])))
        if not step > HEXAPOD_NEWTON_STEP_TOL:
            break
    for a in range(3):
        out[a] = p[a]
    _rotation_vector(q, out)
    return steps


@nb.njit(cache=True)
def track(base, platform, legs, start, unit, size, max_iter, with_sigma, poses, residual, sigma_min, iterations,
          moved):
    """Newton from start (N, 6) at legs (N, 6) (m) for N modules, module i of joints
    base[i % k], platform[i % k] (k, 6, 3) (m), unit[i % k] and size[i % k] (k,) (m): poses
    (N, 6), residual (N,) (m, max_j |r_j(pose) - r_j|), sigma_min (N,) (NaN unless
    ``with_sigma``), iterations (N,) and moved (N,), the distance of the pose from its start
    (:func:`..pose.pose_distance`)."""
    sc = _scratch()
    q, p, Rb, e, f, J, dx, M, d, dq = sc
    k = base.shape[0]
    for i in range(legs.shape[0]):
        m = i % k
        A, B, r = base[m], platform[m], legs[i]
        iterations[i] = _newton(A, B, r, start[i], unit[m], max_iter, sc, poses[i])
        x = poses[i]
        _quaternion(x[3], x[4], x[5], q)
        for a in range(3):
            p[a] = x[a]
        moved[i] = _distance(start[i], x, q, dq, size[m])
        big = _residual(A, B, r, q, p, Rb, e, f)
        residual[i] = big if math.isfinite(big) else np.nan
        sigma_min[i] = np.nan
        if with_sigma and math.isfinite(big):
            _jacobian(Rb, e, J)
            sigma_min[i] = _sigma_min(J, size[m], M, d)
