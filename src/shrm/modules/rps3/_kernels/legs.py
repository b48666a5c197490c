"""A 3-RPS mode from a real root t1, compiled (:mod:`..candidates`, :mod:`..polish`): theta_2,
theta_3 from the sides E_12, E_31, Newton on the three sides in (theta_1, theta_2, theta_3)
(analytic Jacobian) until its step is at the rounding level, the pose of the leg angles, and
Newton steps in the pose chart on ik(pose) = legs until the leg residual is at the floor
(RPS3_LEG_FLOOR times the longest leg) or stops falling (near a fold, or the chart's edge)."""
import math

import numba as nb
import numpy as np

from ..tolerances import (
    RPS3_KERNEL_FD_STEP,
    RPS3_KERNEL_POSE_STEPS,
    RPS3_LEG_FLOOR,
    RPS3_NEWTON_STEP_TOL,
    RPS3_THETA_QUADRATIC_RATIO,
    RPS3_THETA_QUADRATIC_STEP,
    RPS3_THETA_TURN_STEP,
)
from ..geometry import U, W

_S3 = math.sqrt(3.0)


@nb.njit(cache=True, error_model="numpy")
def solve3(J, F, x):
    """x = J^-1 F (3 x 3, Cramer's rule); False where det J is 0 or not finite."""
    ok, x[0], x[1], x[2] = _solve3s(J[0, 0], J[0, 1], J[0, 2], J[1, 0], J[1, 1], J[1, 2], J[2, 0], J[2, 1], J[2, 2],
                                    F[0], F[1], F[2])
    return ok


@nb.njit(cache=True, error_model="numpy")
def _solve3s(a0, a1, a2, b0, b1, b2, d0, d1, d2, F0, F1, F2):
    """(ok, x0, x1, x2): x = J^-1 F of the rows (a, b, d) of J by Cramer's rule (scalars; ok
    False, x NaN where det J is 0 or not finite)."""
    c0 = b1 * d2 - b2 * d1
    c1 = b2 * d0 - b0 * d2
    c2 = b0 * d1 - b1 * d0
    det = a0 * c0 + a1 * c1 + a2 * c2
    ok = (det != 0) & (abs(det) < np.inf)
    det = det if ok else np.nan
    x0 = (F0 * c0 + a1 * (b2 * F2 - F1 * d2) + a2 * (F1 * d1 - b1 * F2)) / det
    x1 = (a0 * (F1 * d2 - b2 * F2) + F0 * c1 + a2 * (b0 * F2 - F1 * d0)) / det
    x2 = (a0 * (b1 * F2 - F1 * d1) + a1 * (F1 * d0 - b0 * F2) + F0 * c2) / det
    return ok, x0, x1, x2


@nb.njit(cache=True, error_model="numpy")
def _side_line(L, l, rj, rk, cj, sj):
    """(a, b, d) of E_jk = a cos theta_k + b sin theta_k + d at theta_j."""
    return 3 * L * rk + rj * rk * cj, -2 * rj * rk * sj, 3 * L * L + rj * rj + rk * rk - 3 * l * l + 3 * L * rj * cj


@nb.njit(cache=True, error_model="numpy")
def _circle(a, b, d, cs):
    """The two points (cos, sin) of the unit circle with a cos + b sin + d = 0 (clipped: the
    nearest when the line misses it by rounding), into cs (2, 2): angle phi +/- half, phi the
    direction of (a, b), cos half = -d / |(a, b)| (angle sums: no trigonometry)."""
    cs[0, 0], cs[0, 1], cs[1, 0], cs[1, 1] = _circle_pts(a, b, d)


@nb.njit(cache=True, error_model="numpy")
def _circle_pts(a, b, d):
    """:func:`_circle`'s points as (cos_0, sin_0, cos_1, sin_1) (NaN where |(a, b)| is not > 0)."""
    h = math.sqrt(a * a + b * b)
    x = min(1.0, max(-1.0, -d / h))
    y = math.sqrt(1.0 - x * x)
    cp, sp = a / h, b / h
    if not h > 0:
        return np.nan, np.nan, np.nan, np.nan
    return cp * x - sp * y, sp * x + cp * y, cp * x + sp * y, sp * x - cp * y


@nb.njit(cache=True, error_model="numpy")
def _start(L, l, r, t1, rank, c, s, t2, t3, e, used):
    """The cosines c and sines s (3,) of the leg angles of the root t1 = tan(theta_1 / 2): the
    rank-th best pair (theta_2, theta_3) closing E_23 (t2, t3 (2, 2): (cos, sin) of the two
    theta_2 and theta_3; e (4,), used (4,) bool: scratch)."""
    q = 1.0 / (1.0 + t1 * t1)
    c1, s1 = (1.0 - t1 * t1) * q, 2.0 * t1 * q
    a, b, d = _side_line(L, l, r[0], r[1], c1, s1)
    _circle(a, b, d, t2)
    a, b, d = _side_line(L, l, r[0], r[2], c1, s1)
    _circle(a, b, d, t3)
    for p in range(2):
        a, b, d = _side_line(L, l, r[1], r[2], t2[p, 0], t2[p, 1])
        for q in range(2):
            v = abs(a * t3[q, 0] + b * t3[q, 1] + d)
            e[2 * p + q] = v if v == v else np.inf
    used[:] = False
    k = 0
    for _ in range(rank + 1):           # the rank-th smallest of e (first of equals first)
        k = -1
        for q in range(4):
            if not used[q] and (k < 0 or e[q] < e[k]):
                k = q
        used[k] = True
    c[0], s[0], c[1], s[1], c[2], s[2] = c1, s1, t2[k // 2, 0], t2[k // 2, 1], t3[k % 2, 0], t3[k % 2, 1]


@nb.njit(cache=True, error_model="numpy")
def _max_abs(a, b):
    """max_j |a_j - b_j| of (3,) arrays, NaN when one is NaN (as numpy's max)."""
    worst = 0.0
    for j in range(3):
        v = abs(a[j] - b[j])
        if v != v:
            return np.nan
        worst = max(worst, v)
    return worst


@nb.njit(cache=True, error_model="numpy")
def _sides_jacobian(L, l, r, c, s, F, J):
    """F (3,): the sides E_jk at leg angles of cosines c and sines s (3,); J (3, 3): d F / d theta."""
    for p in range(3):
        j, k = p, (p + 1) % 3
        J[p, 3 - j - k] = 0.0
        F[p], J[p, j], J[p, k] = _side(L, l, r[j], r[k], c[j], s[j], c[k], s[k])


@nb.njit(cache=True, error_model="numpy")
def _side(L, l, rj, rk, cj, sj, ck, sk):
    """(E_jk, d E_jk / d theta_j, d E_jk / d theta_k) at leg angles of cosines cj, ck and sines sj, sk."""
    K = 3 * L * L + rj * rj + rk * rk - 3 * l * l
    F = K + 3 * L * rj * cj + 3 * L * rk * ck + rj * rk * cj * ck - 2 * rj * rk * sj * sk
    dj = -3 * L * rj * sj - rj * rk * sj * ck - 2 * rj * rk * cj * sk
    dk = -3 * L * rk * sk - rj * rk * cj * sk - 2 * rj * rk * sj * ck
    return F, dj, dk


@nb.njit(cache=True, error_model="numpy")
def _newton(L, l, r, max_iter, F, J, step, c, s):
    """Newton on the three sides E_jk(theta) = 0 from leg angles of cosines c and sines s (3,),
    in place (F, step (3,) and J (3, 3): scratch).  A step of at most RPS3_THETA_TURN_STEP turns
    (c, s) by angle sums with its truncated series (:func:`_turn`), a larger one by angle sums with
    cos, sin of the step (no atan2).  Stops
    after a step below RPS3_NEWTON_STEP_TOL, or below RPS3_THETA_QUADRATIC_STEP and
    RPS3_THETA_QUADRATIC_RATIO times the one before (converging quadratically), or after
    max_iter (near a fold, where it converges linearly)."""
    prev = np.inf
    for it in range(max_iter):
        _sides_jacobian(L, l, r, c, s, F, J)
        if not solve3(J, F, step):
            return
        size = 0.0
        for j in range(3):
            size = max(size, abs(step[j]))
        if size <= RPS3_THETA_TURN_STEP:
            _turn(c, s, step)
        elif size == size:
            for j in range(3):
                cd, sd = math.cos(step[j]), math.sin(step[j])
                c[j], s[j] = c[j] * cd + s[j] * sd, s[j] * cd - c[j] * sd
        quadratic = size <= RPS3_THETA_QUADRATIC_STEP and size <= RPS3_THETA_QUADRATIC_RATIO * prev
        if not size > RPS3_NEWTON_STEP_TOL or quadratic:
            return
        prev = size


@nb.njit(cache=True, error_model="numpy")
def _turn(c, s, d):
    """cos, sin (3,) of theta - d from those of theta, in place, for |d| <= RPS3_THETA_TURN_STEP
    (angle sums with cos d = 1 - d^2/2, sin d = d - d^3/6: exact to ~d^4 / 24, below rounding)."""
    for j in range(3):
        c[j], s[j] = _turn1(c[j], s[j], d[j])


@nb.njit(cache=True, error_model="numpy")
def _turn1(c, s, d):
    """:func:`_turn` of one angle: (cos, sin) of theta - d from c, s of theta."""
    cd, sd = 1.0 - 0.5 * d * d, d - d * d * d / 6.0
    return c * cd + s * sd, s * cd - c * sd


@nb.njit(cache=True, error_model="numpy")
def _pose(L, l, r, c, s, pose):
    """The pose (3,) of leg angles of cosines c and sines s (3,) in the chart of the signed radius
    l (:func:`.geometry.pose_from_joints`); returns cos beta, sin beta, cos lambda, sin lambda
    from the platform's normal, as the angles are (no trigonometry: within an ulp or two of
    cos, sin of the stored angles)."""
    pz, ez0, ez1, ez2, h = _pose_parts(L, l, r[0], r[1], r[2], c[0], c[1], c[2], s[0], s[1], s[2])
    pose[0], pose[1], pose[2] = pz, math.atan2(-ez1, ez2), math.atan2(ez0, h)
    if not h > 0:
        return math.cos(pose[1]), math.sin(pose[1]), math.cos(pose[2]), math.sin(pose[2])
    return ez2 / h, -ez1 / h, h, ez0


@nb.njit(cache=True, error_model="numpy", inline="always")
def _pose_parts(L, l, r0, r1, r2, c0, c1, c2, s0, s1, s2):
    """(Z, ez (3), |(ez_1, ez_2)|) of the pose of :func:`_pose` (scalars; ez the platform's unit normal)."""
    a0, a1, a2 = L + r0 * c0, L + r1 * c1, L + r2 * c2
    P0 = (a0 * U[0, 0], a0 * U[0, 1], r0 * s0)
    P1 = (a1 * U[1, 0], a1 * U[1, 1], r1 * s1)
    P2 = (a2 * U[2, 0], a2 * U[2, 1], r2 * s2)
    sl = _S3 * l
    ex0, ex1, ex2 = (P0[0] - P2[0]) / sl, (P0[1] - P2[1]) / sl, (P0[2] - P2[2]) / sl
    ey0 = (P1[0] - (P0[0] + P1[0] + P2[0]) / 3) / l
    ey1 = (P1[1] - (P0[1] + P1[1] + P2[1]) / 3) / l
    pz = (P0[2] + P1[2] + P2[2]) / 3
    ey2 = (P1[2] - pz) / l
    ez0, ez1, ez2 = ex1 * ey2 - ex2 * ey1, ex2 * ey0 - ex0 * ey2, ex0 * ey1 - ex1 * ey0
    n = math.sqrt(ez0 * ez0 + ez1 * ez1 + ez2 * ez2)
    ez0, ez1, ez2 = ez0 / n, ez1 / n, ez2 / n
    return pz, ez0, ez1, ez2, math.sqrt(ez1 * ez1 + ez2 * ez2)     # |ez| = 1: no overflow


@nb.njit(cache=True, error_model="numpy")
def _pose_newton(L, l, r, pose, trig, floor, F, Fh, J, x):
    """Up to RPS3_KERNEL_POSE_STEPS Newton steps on ik(pose) = r in the pose chart (forward-
    difference Jacobian, step RPS3_KERNEL_FD_STEP), in place, while the leg residual (m) is above
    ``floor``; a step that does not lower it is undone and ends the polish.  Returns the residual
    max_j |r_j(pose) - r_j| (m) (F, Fh, x (3,) and J (3, 3): scratch).  The cosines and sines of
    an angle the difference does not move are the pose's (:func:`ik_trig`: the same bits)."""
    cb, sb, cl, sl = trig
    ik_trig(L, l, pose[0], cb, sb, cl, sl, F)
    res = _max_abs(F, r)
    for _ in range(RPS3_KERNEL_POSE_STEPS):
        if not res > floor:
            break
        for j in range(3):
            F[j] -= r[j]
        for k in range(3):
            h = RPS3_KERNEL_FD_STEP * (L if k == 0 else 1.0)
            if k == 0:
                ik_trig(L, l, pose[0] + h, cb, sb, cl, sl, Fh)
            elif k == 1:
                b = pose[1] + h
                ik_trig(L, l, pose[0], math.cos(b), math.sin(b), cl, sl, Fh)
            else:
                lam = pose[2] + h
                ik_trig(L, l, pose[0], cb, sb, math.cos(lam), math.sin(lam), Fh)
            for j in range(3):
                J[j, k] = (Fh[j] - r[j] - F[j]) / h
        if not solve3(J, F, Fh):
            break
        for j in range(3):
            x[j] = pose[j] - Fh[j]
        nb_, nsb, ncl, nsl = math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])
        ik_trig(L, l, x[0], nb_, nsb, ncl, nsl, F)
        new = _max_abs(F, r)
        if not new < res:
            break
        res = new
        pose[0], pose[1], pose[2] = x[0], x[1], x[2]
        cb, sb, cl, sl = nb_, nsb, ncl, nsl
    return res


@nb.njit(cache=True, error_model="numpy")
def residual(L, l, r, pose, out):
    """max_j |r_j(pose) - r_j| (m) of the pose for the signed radius l (out (3,): scratch)."""
    ik(L, l, pose, out)
    return _max_abs(out, r)


@nb.njit(cache=True, error_model="numpy")
def _tan_half(c, s):
    """tan(x / 2) of cos x = c, sin x = s: s / (1 + c) where c >= 0, (1 - c) / s otherwise (no
    cancellation either way: a few ulp, as tan(x / 2))."""
    return s / (1.0 + c) if c >= 0 else (1.0 - c) / s


@nb.njit(cache=True, error_model="numpy")
def ik(L, l, pose, out):
    """The leg lengths out (3,) (m) at the pose for the signed radius l (:func:`.geometry.ik`);
    scalar code, R = Rx(beta) Ry(lambda) Rz(gamma) written out (:func:`ik_trig`)."""
    b, lam = pose[1], pose[2]
    ik_trig(L, l, pose[0], math.cos(b), math.sin(b), math.cos(lam), math.sin(lam), out)


@nb.njit(cache=True, error_model="numpy")
def ik_trig(L, l, Z, cb, sb, cl, sl, out):
    """:func:`ik` at the pose (Z, beta, lambda) given by Z (m) and cb, sb, cl, sl: the cosines and
    sines of beta and lambda."""
    out[0], out[1], out[2] = _ik3(L, l, Z, cb, sb, cl, sl)


@nb.njit(cache=True, error_model="numpy", inline="always")
def _ik3(L, l, Z, cb, sb, cl, sl):
    """:func:`ik_trig`'s three leg lengths (m) as a tuple."""
    u = _tan_half(cb, sb) * _tan_half(cl, sl)       # gamma = -2 atan u: cos, sin by half angles
    v = 1.0 / u if abs(u) > 1.0 else u
    q = 1.0 / (1.0 + v * v)
    cg, sg = (1.0 - v * v) * q, -2.0 * v * q
    if abs(u) > 1.0:
        cg = -cg
    # rows of Rx Ry, then times Rz: R[i] = (m0 cg + m1 sg, -m0 sg + m1 cg, m2)
    m = ((cl, 0.0, sl), (sb * sl, cb, -sb * cl), (-cb * sl, sb, cb * cl))
    R = ((m[0][0] * cg + m[0][1] * sg, -m[0][0] * sg + m[0][1] * cg, m[0][2]),
         (m[1][0] * cg + m[1][1] * sg, -m[1][0] * sg + m[1][1] * cg, m[1][2]),
         (m[2][0] * cg + m[2][1] * sg, -m[2][0] * sg + m[2][1] * cg, m[2][2]))
    c0, c1, c2 = _cw(R, 0), _cw(R, 1), _cw(R, 2)                  # unrolled: the lanes' loop vectorises
    x = ((0.0 + c0 * W[0, 0]) + c1 * W[1, 0]) + c2 * W[2, 0]
    y = ((0.0 + c0 * W[0, 1]) + c1 * W[1, 1]) + c2 * W[2, 1]
    x, y = -(2.0 / 3.0) * l * x, -(2.0 / 3.0) * l * y
    return _leg(x, y, Z, l, L, R, 0), _leg(x, y, Z, l, L, R, 1), _leg(x, y, Z, l, L, R, 2)


@nb.njit(cache=True, error_model="numpy")
def _cw(R, j):
    """w_j . (R u_j)'s horizontal part: W[j] . (R[0] . u_j, R[1] . u_j) (R rows of tuples)."""
    u0, u1 = U[j, 0], U[j, 1]
    return W[j, 0] * (R[0][0] * u0 + R[0][1] * u1) + W[j, 1] * (R[1][0] * u0 + R[1][1] * u1)


@nb.njit(cache=True, error_model="numpy")
def _leg(x, y, Z, l, L, R, j):
    """Leg j's length (m) of the platform at centre (x, y, Z) turned by R (rows of tuples)."""
    u0, u1 = U[j, 0], U[j, 1]
    d0 = x + l * (R[0][0] * u0 + R[0][1] * u1) - L * u0
    d1 = y + l * (R[1][0] * u0 + R[1][1] * u1) - L * u1
    d2 = Z + l * (R[2][0] * u0 + R[2][1] * u1)
    return math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)


@nb.njit(cache=True, error_model="numpy")
def canonical(pose):
    """The pose (3,) in place with lambda in [-pi/2, pi/2] and beta in (-pi, pi] (:func:`..pose.canonical`)."""
    if abs(pose[2]) <= 0.5 * np.pi and abs(pose[1]) < np.pi:
        return
    lam = math.atan2(math.sin(pose[2]), math.cos(pose[2]))
    beta = pose[1]
    if abs(lam) > 0.5 * np.pi:
        lam = math.copysign(np.pi, lam) - lam
        beta += np.pi
    pose[1], pose[2] = math.atan2(math.sin(beta), math.cos(beta)), lam


@nb.njit(cache=True, error_model="numpy")
def scratch():
    """Scratch of :func:`mode_of_root`: th (spare), t2, t3, e, used, F, G, step, c, s, J."""
    return (np.zeros(3), np.zeros((2, 2)), np.zeros((2, 2)), np.zeros(4), np.zeros(4, np.bool_), np.zeros(3), np.zeros(3),
            np.zeros(3), np.zeros(3), np.zeros(3), np.zeros((3, 3)))


@nb.njit(cache=True, error_model="numpy")
def mode_of_root(L, l, r, t1, rank, max_iter, sc, pose):
    """The mode of the real root t1 of module (L, l, legs r (3,)), from the rank-th best pair
    (theta_2, theta_3): pose (3,) in the chart of l or -l; returns (residual (m), twisted)."""
    th, t2, t3, e, used, F, G, step, c, s, J = sc
    return mode_of_root_in(L, l, r, t1, rank, max_iter, t2, t3, e, used, F, G, step, c, s, J, pose)


@nb.njit(cache=True, error_model="numpy")
def mode_of_root_in(L, l, r, t1, rank, max_iter, t2, t3, e, used, F, G, step, c, s, J, pose):
    """:func:`mode_of_root` with the scratch arrays (:func:`scratch`, but th) as arguments (no
    tuple to unpack per root)."""
    _start(L, l, r, t1, rank, c, s, t2, t3, e, used)
    _newton(L, l, r, max_iter, F, J, step, c, s)
    tw = 3 * L + r[0] * c[0] + r[1] * c[1] + r[2] * c[2] < 0
    ls = -l if tw else l
    trig = _pose(L, ls, r, c, s, pose)
    floor = RPS3_LEG_FLOOR * max(r[0], max(r[1], r[2]))
    res = _pose_newton(L, ls, r, pose, trig, 0.25 * floor, F, G, J, step)
    canonical(pose)
    return res, tw


@nb.njit(cache=True, error_model="numpy")
def polish(L, l, legs, t1, rank, max_iter, poses, resid, twisted):
    """Candidates k (flat): the mode of root t1[k] of module (L[k], l[k], legs[k]) (second-best
    pair where rank[k] = 1): poses (m, 3), resid (m,) m, twisted (m,)."""
    sc = scratch()
    for k in range(L.shape[0]):
        resid[k], twisted[k] = mode_of_root(L[k], l[k], legs[k], t1[k], rank[k], max_iter, sc, poses[k])
