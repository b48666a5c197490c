"""Compiled Newton tracking of hexapods: :func:`..newton.newton` step for step, per module, with
the near-singularity flag of :mod:`.sigma` (sigma_min of the scaled twist-form Jacobian,
:func:`..jacobian.leg_sigma_min`, against ``sing_tol``) and, on demand, the value
(:func:`sigma_at`).

Scratch of one module (allocated once per call, :func:`_scratch`): q (4,) quaternion, p (3,),
Rb (6, 3) = R b_j, e (6, 3) unit legs, f (6,) residuals, J (6, 6), dx (6,), M (6, 6) the
Jacobian that the elimination overwrites, d (6,) squared column norms of the Jacobi sweeps, dq
(4,) a step's turn; :func:`track` also keeps :data:`TRACK_SCRATCH`.
"""
import math

import numba as nb
import numpy as np

from ..tolerances import (
    HEXAPOD_NEWTON_RES_STOP,
    HEXAPOD_NEWTON_STEP_TOL,
    HEXAPOD_SERIES_ANGLE,
    HEXAPOD_SERIES_SIN,
)
from .sigma import PAIRS, _above, _gram_sigma_min, _jacobi_sigma_min, _sigma_min  # noqa: F401 (also ../_arm_ik's)

#: the scratch of one module: (name, shape)
SCRATCH = (("q", (4,)), ("p", (3,)), ("Rb", (6, 3)), ("e", (6, 3)), ("f", (6,)), ("J", (6, 6)),
           ("dx", (6,)), ("M", (6, 6)), ("d", (6,)), ("dq", (4,)))
#: what :func:`track` keeps besides: q0 (4,) the start's quaternion
TRACK_SCRATCH = (("q0", (4,)),)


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


@nb.njit(cache=True, error_model="numpy")
def _solve_in_place(M, f, dx):
    """dx = -M^-1 f by Gaussian elimination with partial pivoting, M (6, 6) overwritten by its
    factors; False when a pivot is exactly zero."""
    for i in range(6):
        dx[i] = -f[i]
    for c in range(6):
        piv, big = c, abs(M[c, c])
        for i in range(c + 1, 6):
            if abs(M[i, c]) > big:
                piv, big = i, abs(M[i, c])
        if not big > 0.0:
            return False
        if piv != c:
            for k in range(c, 6):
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


@nb.njit(cache=True, error_model="numpy")
def _distance_q(x0, x, q, q0, size):
    """max(|p - p0| / size, the angle between q0 and q) (:func:`..pose.pose_distance`) of poses
    x0, x (6,), q0, q (4,) their quaternions."""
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
        _jacobian(Rb, e, M)
        if not _solve_in_place(M, f, dx):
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


@nb.njit(cache=True, error_model="numpy")
def _residual_jacobian(A, B, r, q, p, f, M):
    """f = r(q, p) - r (6,) and the twist-form Jacobian (:func:`_jacobian`) into M (6, 6), in one
    pass over the legs; returns max |f| (m), NaN where not finite."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    R00, R01, R02 = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    R10, R11, R12 = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    R20, R21, R22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    big = 0.0
    for j in range(6):
        b0, b1, b2 = B[j, 0], B[j, 1], B[j, 2]
        u0 = R00 * b0 + R01 * b1 + R02 * b2
        u1 = R10 * b0 + R11 * b1 + R12 * b2
        u2 = R20 * b0 + R21 * b1 + R22 * b2
        e0, e1, e2 = u0 + p[0] - A[j, 0], u1 + p[1] - A[j, 1], u2 + p[2] - A[j, 2]
        rj = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
        ir = 1.0 / rj
        e0, e1, e2 = e0 * ir, e1 * ir, e2 * ir
        M[j, 0], M[j, 1], M[j, 2] = e0, e1, e2
        M[j, 3], M[j, 4], M[j, 5] = u1 * e2 - u2 * e1, u2 * e0 - u0 * e2, u0 * e1 - u1 * e0
        f[j] = rj - r[j]
        if not abs(f[j]) <= big:
            big = abs(f[j]) if math.isfinite(f[j]) else np.inf
    return big if big < np.inf else np.nan


@nb.njit(cache=True, error_model="numpy")
def _newton_final(A, B, r, q, p, unit, max_iter, f, M, dx, dq):
    """:func:`_newton`'s steps from q (4,), p (3,) (updated in place), ending with f and the
    Jacobian M (6, 6) at the final pose; returns (steps, max |f| there (m))."""
    steps, big = 0, np.nan
    fresh = False
    for _ in range(max_iter):
        big = _residual_jacobian(A, B, r, q, p, f, M)
        fresh = True
        if big <= HEXAPOD_NEWTON_RES_STOP * unit:
            break
        if not _solve_in_place(M, f, dx):
            dx[:] = np.nan
        fresh = False
        for a in range(3):
            p[a] += dx[a]
        _turn(dx, q, dq)
        steps += 1
        step = max(max(abs(dx[0]), abs(dx[1]), abs(dx[2])) / unit, max(abs(dx[3]), abs(dx[4]), abs(dx[5])))
        if not step > HEXAPOD_NEWTON_STEP_TOL:
            break
    if not fresh:
        big = _residual_jacobian(A, B, r, q, p, f, M)
    return steps, big


@nb.njit(cache=True, error_model="numpy")
def track(base, platform, legs, start, unit, size, max_iter, sing_tol, poses, residual, sigma_min, iterations,
          moved, singular):
    """Newton from start (N, 6) at legs (N, 6) (m) for N modules, module i of joints
    base[i % k], platform[i % k] (k, 6, 3) (m), unit[i % k] and size[i % k] (k,) (m): poses
    (N, 6), residual (N,) (m, max_j |r_j(pose) - r_j|), iterations (N,), moved (N,), the
    distance of the pose from its start (:func:`..pose.pose_distance`), and where sing_tol > 0
    singular (N,) bool, sigma_min < sing_tol (:func:`.sigma._above`, and :func:`.sigma._sigma_min`
    where that does not decide: its value into sigma_min (N,), NaN elsewhere, which
    :func:`sigma_at` fills on demand)."""
    sc = _scratch()
    q, p, Rb, e, f, J, dx, M, d, dq = sc
    q0 = np.empty(4)
    k = base.shape[0]
    for i in range(legs.shape[0]):
        m = i % k
        A, B, r, x0 = base[m], platform[m], legs[i], start[i]
        _quaternion(x0[3], x0[4], x0[5], q)
        finite = True
        for a in range(6):
            finite = finite and math.isfinite(x0[a])
        for a in range(4):
            q0[a] = q[a]
        for a in range(3):
            p[a] = x0[a]
        its, big = _newton_final(A, B, r, q, p, unit[m], max_iter if finite else 0, f, M, dx, dq)
        iterations[i] = its
        x = poses[i]
        for a in range(3):
            x[a] = p[a]
        _rotation_vector(q, x)
        moved[i] = _distance_q(x0, x, q, q0, size[m])
        residual[i] = big
        sigma_min[i] = np.nan
        singular[i] = False
        if sing_tol > 0.0 and math.isfinite(big) and not _above(M, size[m], sing_tol, J):
            sigma_min[i] = _sigma_min(M, size[m], J, d)
            singular[i] = not sigma_min[i] >= sing_tol


@nb.njit(cache=True, error_model="numpy")
def sigma_at(base, platform, size, poses, out):
    """sigma_min (:func:`.sigma._sigma_min`) into out (N,) of module i (joints base[i % k],
    platform[i % k] (k, 6, 3) m, size[i % k] (k,) m) at poses (N, 6) (m, rad), where out[i] is
    NaN (entries already there are kept); NaN where the Jacobian is not finite."""
    q, p, f, r = np.empty(4), np.empty(3), np.empty(6), np.zeros(6)
    J, M, d = np.empty((6, 6)), np.empty((6, 6)), np.empty(6)
    k = base.shape[0]
    for i in range(poses.shape[0]):
        if not math.isnan(out[i]):
            continue
        m, x = i % k, poses[i]
        _quaternion(x[3], x[4], x[5], q)
        for a in range(3):
            p[a] = x[a]
        _residual_jacobian(base[m], platform[m], r, q, p, f, J)
        fin = True
        for a in range(6):
            for b in range(6):
                fin = fin and math.isfinite(J[a, b])
        out[i] = _sigma_min(J, size[m], M, d) if fin else np.nan
