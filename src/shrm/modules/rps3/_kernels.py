"""Compiled (numba) stages of the 3-RPS forward kinematics, for the numba engine.

Imported only through :meth:`.module.Rps3.kernels` (numba installed, extra ``fast``).  Compiled
per process (``cache=True``: numba's file cache would not see a change of the files these
stages follow).  Two stages, the costly ones of :func:`.fk_all.fk_all`; the dedupe, the extra
slots and the count flags stay numpy:

- :func:`w_roots` -- p(w)'s coefficients as :func:`.polynomial.w_coefficients` (P at the nodes
  of the four circles, half of them by conjugation, a DFT per circle, each coefficient from its
  best circle) and its 8 roots (Aberth-Ehrlich; the companion eigenvalues where it stalls);
- :func:`polish` -- each tried candidate: the leg angles of :func:`.candidates.leg_angles_of_root`
  (the ``rank``-th best pair), Newton on the three sides E_jk(theta) = 0 (derivation/rps3.md),
  the family, the pose (:func:`.geometry.pose_from_joints`), two Newton steps on the leg
  equations in the pose chart (forward differences) and its leg residual (:func:`.geometry.ik`).  The numpy engine runs Newton on ik(pose) = legs instead: the same
  modes, to rounding (tests/test_rps3_kernels.py).
"""
import math

import numba as nb
import numpy as np

from ..._numba_cache import guard

guard()

from ...tolerances import (RPS3_ABERTH_MAX_SWEEPS, RPS3_ABERTH_TOL, RPS3_KERNEL_FD_STEP, RPS3_KERNEL_POSE_STEPS,
                           RPS3_NEWTON_STEP_TOL, SCALE_FLOOR)
from .geometry import U, W
from .polynomial import RADII

_NW = 9
_S3 = math.sqrt(3.0)


@nb.njit(cache=True)
def _sides(L, l, r, G):
    """G[p] (3, 3): coefficients t_j^a t_k^b of the sides p = (12, 23, 31) (:func:`.polynomial.side_biquadratic`)."""
    one, cos, sin = (1.0, 0.0, 1.0), (1.0, 0.0, -1.0), (0.0, 2.0, 0.0)
    for p in range(3):
        rj, rk = r[p], r[(p + 1) % 3]
        K = 3 * L * L + rj * rj + rk * rk - 3 * l * l
        for a in range(3):
            for b in range(3):
                G[p, a, b] = (K * one[a] * one[b] + 3 * L * rj * cos[a] * one[b] + 3 * L * rk * one[a] * cos[b]
                              + rj * rk * cos[a] * cos[b] - 2 * rj * rk * sin[a] * sin[b])


@nb.njit(cache=True)
def _det6(S):
    """det of a complex 6 x 6 matrix (overwritten), Gaussian elimination with partial pivoting."""
    d = 1.0 + 0.0j
    for c in range(6):
        p = c
        for i in range(c + 1, 6):
            if abs(S[i, c]) > abs(S[p, c]):
                p = i
        if S[p, c] == 0:
            return 0.0 + 0.0j
        if p != c:
            for k in range(6):
                S[c, k], S[p, k] = S[p, k], S[c, k]
            d = -d
        d *= S[c, c]
        for i in range(c + 1, 6):
            f = S[i, c] / S[c, c]
            for k in range(c, 6):
                S[i, k] -= f * S[c, k]
    return d


@nb.njit(cache=True)
def _p_at(G, t, S, f, bb, u, v, x, R):
    """P(t) = Res_t2(G_12, Res_t3(G_23, G_31)) at complex t (S: 6 x 6 scratch; f, bb, u, v, x
    (3,) and R (5,) complex scratch)."""
    f[:] = 0
    bb[:] = 0
    tp = (1.0 + 0.0j, t, t * t)
    for a in range(3):
        for b in range(3):
            f[b] += G[0, a, b] * tp[a]
            bb[a] += G[2, a, b] * tp[b]
    # a_c(t2) = G_23[:, c]: R = (a2 b0 - a0 b2)^2 - (a2 b1 - a1 b2)(a1 b0 - a0 b1), degree 4 in t2
    for a in range(3):
        u[a] = G[1, a, 2] * bb[0] - G[1, a, 0] * bb[2]
        v[a] = G[1, a, 2] * bb[1] - G[1, a, 1] * bb[2]
        x[a] = G[1, a, 1] * bb[0] - G[1, a, 0] * bb[1]
    R[:] = 0
    for i in range(3):
        for j in range(3):
            R[i + j] += u[i] * u[j] - v[i] * x[j]
    S[:, :] = 0
    for i in range(4):
        for k in range(3):
            S[i, i + k] = f[2 - k]
    for i in range(2):
        for k in range(5):
            S[4 + i, i + k] = R[4 - k]
    return _det6(S)


@nb.njit(cache=True)
def _coefficients(G, radii, c, sc, half, dft):
    """p(w)'s coefficients c (9,) (ascending), scaled to max |c| = 1 (:mod:`.polynomial`);
    sc: scratch (:func:`_scratch`), half (9,) = exp(i pi n / 9), dft (9, 9) = exp(-2 i pi k n / 9)."""
    S, vals, f, bb, u, v, x, R, best = sc
    best[:] = np.inf
    for rho in radii:
        big = 0.0
        for n in range(_NW // 2 + 1):          # real coefficients: p(conj w) = conj p(w)
            vals[n] = _p_at(G, rho * half[n], S, f, bb, u, v, x, R)
            if n:
                vals[_NW - n] = np.conj(vals[n])
            big = max(big, abs(vals[n]))
        for k in range(_NW):
            err = big / rho ** (2 * k)
            if err < best[k]:
                acc = 0.0 + 0.0j
                for n in range(_NW):
                    acc += vals[n] * dft[k, n]
                best[k] = err
                c[k] = (acc / _NW).real / rho ** (2 * k)
    m = 0.0
    for k in range(_NW):
        m = max(m, abs(c[k]))
    for k in range(_NW):
        c[k] /= m


@nb.njit(cache=True)
def _scratch():
    """Scratch arrays of :func:`_p_at` and :func:`_coefficients`."""
    z3 = np.zeros(3, np.complex128)
    return (np.zeros((6, 6), np.complex128), np.zeros(_NW, np.complex128), z3.copy(), z3.copy(), z3.copy(),
            z3.copy(), z3.copy(), np.zeros(5, np.complex128), np.zeros(_NW))


@nb.njit(cache=True)
def w_roots(L, l, legs, radii, out):
    """The 8 roots out (n, 8) complex of p(w) of modules L, l (n,), legs (n, 3) (inf where the degree drops)."""
    G = np.zeros((3, 3, 3))
    c = np.zeros(_NW)
    M = np.zeros((8, 8), np.complex128)
    sc = _scratch()
    half = np.exp(1j * np.pi * np.arange(_NW) / _NW)
    dft = np.exp(-2j * np.pi * np.outer(np.arange(_NW), np.arange(_NW)) / _NW)
    for i in range(L.shape[0]):
        _sides(L[i], l[i], legs[i], G)
        _coefficients(G, radii, c, sc, half, dft)
        if abs(c[8]) <= SCALE_FLOOR:
            out[i, :] = np.inf
            continue
        if not _aberth(c, out[i]):
            M[:, :] = 0
            for k in range(7):
                M[k + 1, k] = 1.0
            for k in range(8):
                M[k, 7] = -c[k] / c[8]
            out[i, :] = np.linalg.eigvals(M)


@nb.njit(cache=True)
def _start_circles(c, z):
    """Aberth's starting points: on the circles of the Newton polygon of p (the upper hull of
    (k, log |c_k|)), as many on each as its edge is long (Bini's choice)."""
    lg = np.full(9, -np.inf)
    for k in range(9):
        if c[k] != 0:
            lg[k] = math.log(abs(c[k]))
    k0, m = 0, 0
    while lg[k0] == -np.inf:
        z[m] = 0.0
        m += 1
        k0 += 1
    while k0 < 8:
        best, k1 = -np.inf, k0 + 1
        for k in range(k0 + 1, 9):
            slope = (lg[k] - lg[k0]) / (k - k0)
            if slope >= best:
                best, k1 = slope, k
        rad = math.exp(-best)
        for j in range(k1 - k0):
            z[m] = rad * np.exp(1j * (2 * np.pi * j / (k1 - k0) + 0.4 + 0.7 * k0))
            m += 1
        k0 = k1


@nb.njit(cache=True)
def _aberth(c, z):
    """The 8 roots z of p (c (9,) ascending) by the Aberth-Ehrlich iteration from a circle of
    the roots' size; False when it has not converged in RPS3_ABERTH_MAX_SWEEPS sweeps."""
    _start_circles(c, z)
    for _ in range(RPS3_ABERTH_MAX_SWEEPS):
        done = True
        for k in range(8):
            pv, dp = c[8] + 0j, 0j
            for j in range(7, -1, -1):
                dp = dp * z[k] + pv
                pv = pv * z[k] + c[j]
            if pv == 0:
                continue
            ratio = pv / dp
            s = 0j
            for j in range(8):
                if j != k:
                    s += 1.0 / (z[k] - z[j])
            w = ratio / (1.0 - ratio * s)
            z[k] -= w
            if abs(w) > RPS3_ABERTH_TOL * max(abs(z[k]), 1.0):
                done = False
        if done:
            return True
    return False


@nb.njit(cache=True)
def _solve3(J, F, x):
    """x = J^-1 F (3 x 3, Cramer's rule); False where det J is 0 or not finite."""
    a, b, c = J[0], J[1], J[2]
    c0 = b[1] * c[2] - b[2] * c[1]
    c1 = b[2] * c[0] - b[0] * c[2]
    c2 = b[0] * c[1] - b[1] * c[0]
    det = a[0] * c0 + a[1] * c1 + a[2] * c2
    if not (det != 0 and abs(det) < np.inf):
        return False
    x[0] = (F[0] * c0 + a[1] * (b[2] * F[2] - F[1] * c[2]) + a[2] * (F[1] * c[1] - b[1] * F[2])) / det
    x[1] = (a[0] * (F[1] * c[2] - b[2] * F[2]) + F[0] * c1 + a[2] * (b[0] * F[2] - F[1] * c[0])) / det
    x[2] = (a[0] * (b[1] * F[2] - F[1] * c[1]) + a[1] * (F[1] * c[0] - b[0] * F[2]) + F[0] * c2) / det
    return True


@nb.njit(cache=True)
def _side_line(L, l, rj, rk, cj, sj):
    """(a, b, d) of E_jk = a cos theta_k + b sin theta_k + d at theta_j."""
    return 3 * L * rk + rj * rk * cj, -2 * rj * rk * sj, 3 * L * L + rj * rj + rk * rk - 3 * l * l + 3 * L * rj * cj


@nb.njit(cache=True)
def _circle(a, b, d, out):
    """The two angles with a cos + b sin + d = 0 (clipped), into out (2,)."""
    phi = math.atan2(b, a)
    h = math.hypot(a, b)
    x = -d / h if h > 0 else np.nan
    half = math.acos(min(1.0, max(-1.0, x))) if x == x else np.nan
    out[0], out[1] = phi + half, phi - half


@nb.njit(cache=True)
def _start(L, l, r, t1, rank, th, t2, t3, e, used):
    """Leg angles th (3,) of the root t1: the rank-th best pair (theta_2, theta_3) closing E_23
    (t2, t3 (2,), e (4,), used (4,) bool: scratch)."""
    th[0] = 2.0 * math.atan(t1)
    c1, s1 = math.cos(th[0]), math.sin(th[0])
    a, b, d = _side_line(L, l, r[0], r[1], c1, s1)
    _circle(a, b, d, t2)
    a, b, d = _side_line(L, l, r[0], r[2], c1, s1)
    _circle(a, b, d, t3)
    for p in range(2):
        a, b, d = _side_line(L, l, r[1], r[2], math.cos(t2[p]), math.sin(t2[p]))
        for q in range(2):
            v = abs(a * math.cos(t3[q]) + b * math.sin(t3[q]) + d)
            e[2 * p + q] = v if v == v else np.inf
    used[:] = False
    k = 0
    for _ in range(rank + 1):           # the rank-th smallest of e (first of equals first)
        k = -1
        for q in range(4):
            if not used[q] and (k < 0 or e[q] < e[k]):
                k = q
        used[k] = True
    th[1], th[2] = t2[k // 2], t3[k % 2]


@nb.njit(cache=True)
def _max_abs(a, b):
    """max_j |a_j - b_j| of (3,) arrays, NaN when one is NaN (as numpy's max)."""
    worst = 0.0
    for j in range(3):
        v = abs(a[j] - b[j])
        if v != v:
            return np.nan
        worst = max(worst, v)
    return worst


@nb.njit(cache=True)
def _newton(L, l, r, th, max_iter, F, J, step, c, s):
    """Newton on the three sides E_jk(theta) = 0 from th (3,), in place (F, step, c, s (3,) and
    J (3, 3): scratch)."""
    for _ in range(max_iter):
        for j in range(3):
            c[j], s[j] = math.cos(th[j]), math.sin(th[j])
        J[:, :] = 0
        for p in range(3):
            j, k = p, (p + 1) % 3
            K = 3 * L * L + r[j] * r[j] + r[k] * r[k] - 3 * l * l
            F[p] = (K + 3 * L * r[j] * c[j] + 3 * L * r[k] * c[k] + r[j] * r[k] * c[j] * c[k]
                    - 2 * r[j] * r[k] * s[j] * s[k])
            J[p, j] = -3 * L * r[j] * s[j] - r[j] * r[k] * s[j] * c[k] - 2 * r[j] * r[k] * c[j] * s[k]
            J[p, k] = -3 * L * r[k] * s[k] - r[j] * r[k] * c[j] * s[k] - 2 * r[j] * r[k] * s[j] * c[k]
        if not _solve3(J, F, step):
            return
        done = True
        for j in range(3):
            th[j] -= step[j]
            if not abs(step[j]) <= RPS3_NEWTON_STEP_TOL:
                done = False
        if done:
            return


@nb.njit(cache=True)
def _pose(L, l, r, th, pose):
    """The pose (3,) of leg angles th in the chart of the signed radius l (:func:`.geometry.pose_from_joints`)."""
    a0, a1, a2 = L + r[0] * math.cos(th[0]), L + r[1] * math.cos(th[1]), L + r[2] * math.cos(th[2])
    P0 = (a0 * U[0, 0], a0 * U[0, 1], r[0] * math.sin(th[0]))
    P1 = (a1 * U[1, 0], a1 * U[1, 1], r[1] * math.sin(th[1]))
    P2 = (a2 * U[2, 0], a2 * U[2, 1], r[2] * math.sin(th[2]))
    sl = _S3 * l
    ex0, ex1, ex2 = (P0[0] - P2[0]) / sl, (P0[1] - P2[1]) / sl, (P0[2] - P2[2]) / sl
    ey0 = (P1[0] - (P0[0] + P1[0] + P2[0]) / 3) / l
    ey1 = (P1[1] - (P0[1] + P1[1] + P2[1]) / 3) / l
    pz = (P0[2] + P1[2] + P2[2]) / 3
    ey2 = (P1[2] - pz) / l
    ez0, ez1, ez2 = ex1 * ey2 - ex2 * ey1, ex2 * ey0 - ex0 * ey2, ex0 * ey1 - ex1 * ey0
    n = math.sqrt(ez0 ** 2 + ez1 ** 2 + ez2 ** 2)
    ez0, ez1, ez2 = ez0 / n, ez1 / n, ez2 / n
    pose[0], pose[1] = pz, math.atan2(-ez1, ez2)
    pose[2] = math.atan2(ez0, math.hypot(ez1, ez2))


@nb.njit(cache=True)
def _pose_newton(L, l, r, pose, F, Fh, J, x):
    """RPS3_KERNEL_POSE_STEPS Newton steps on ik(pose) = r in the pose chart (forward-difference
    Jacobian, step RPS3_KERNEL_FD_STEP), in place; a step that does not lower the residual is
    undone (F, Fh, x (3,) and J (3, 3): scratch)."""
    for _ in range(RPS3_KERNEL_POSE_STEPS):
        _ik(L, l, pose, F)
        for j in range(3):
            F[j] -= r[j]
        for k in range(3):
            x[0], x[1], x[2] = pose[0], pose[1], pose[2]
            h = RPS3_KERNEL_FD_STEP * (L if k == 0 else 1.0)
            x[k] += h
            _ik(L, l, x, Fh)
            for j in range(3):
                J[j, k] = (Fh[j] - r[j] - F[j]) / h
        if not _solve3(J, F, Fh):
            return
        for j in range(3):
            x[j] = pose[j] - Fh[j]
        _ik(L, l, x, Fh)
        before = 0.0
        for j in range(3):
            v = abs(F[j])
            if v != v:
                before = np.nan
                break
            before = max(before, v)
        if not _max_abs(Fh, r) < before:
            return
        pose[0], pose[1], pose[2] = x[0], x[1], x[2]


@nb.njit(cache=True)
def _residual(L, l, r, pose, out):
    """max_j |r_j(pose) - r_j| (m) of the pose for the signed radius l (out (3,): scratch)."""
    _ik(L, l, pose, out)
    worst = 0.0
    for j in range(3):
        worst = max(worst, abs(out[j] - r[j]))
    return worst


@nb.njit(cache=True)
def _ik(L, l, pose, out):
    """The leg lengths out (3,) (m) at the pose for the signed radius l (:func:`.geometry.ik`);
    scalar code, R = Rx(beta) Ry(lambda) Rz(gamma) written out."""
    b, lam = pose[1], pose[2]
    g = -2.0 * math.atan(math.tan(0.5 * b) * math.tan(0.5 * lam))
    cb, sb, cl, sl, cg, sg = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam), math.cos(g), math.sin(g)
    # rows of Rx Ry, then times Rz: R[i] = (m0 cg + m1 sg, -m0 sg + m1 cg, m2)
    m = ((cl, 0.0, sl), (sb * sl, cb, -sb * cl), (-cb * sl, sb, cb * cl))
    R = ((m[0][0] * cg + m[0][1] * sg, -m[0][0] * sg + m[0][1] * cg, m[0][2]),
         (m[1][0] * cg + m[1][1] * sg, -m[1][0] * sg + m[1][1] * cg, m[1][2]),
         (m[2][0] * cg + m[2][1] * sg, -m[2][0] * sg + m[2][1] * cg, m[2][2]))
    x = y = 0.0
    for j in range(3):
        u0, u1 = U[j, 0], U[j, 1]
        cj = W[j, 0] * (R[0][0] * u0 + R[0][1] * u1) + W[j, 1] * (R[1][0] * u0 + R[1][1] * u1)
        x += cj * W[j, 0]
        y += cj * W[j, 1]
    x, y = -(2.0 / 3.0) * l * x, -(2.0 / 3.0) * l * y
    for j in range(3):
        u0, u1 = U[j, 0], U[j, 1]
        d0 = x + l * (R[0][0] * u0 + R[0][1] * u1) - L * u0
        d1 = y + l * (R[1][0] * u0 + R[1][1] * u1) - L * u1
        d2 = pose[0] + l * (R[2][0] * u0 + R[2][1] * u1)
        out[j] = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)


@nb.njit(cache=True)
def polish(L, l, legs, t1, rank, max_iter, poses, resid, twisted):
    """Candidates k (flat): the mode of root t1[k] of module (L[k], l[k], legs[k]) (second-best
    pair where rank[k] = 1): poses (m, 3), resid (m,), twisted (m,)."""
    th, t2, t3, e, used = np.zeros(3), np.zeros(2), np.zeros(2), np.zeros(4), np.zeros(4, np.bool_)
    F, G, step, c, s, J = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros((3, 3))
    for k in range(L.shape[0]):
        r = legs[k]
        _start(L[k], l[k], r, t1[k], rank[k], th, t2, t3, e, used)
        _newton(L[k], l[k], r, th, max_iter, F, J, step, c, s)
        tw = 3 * L[k] + r[0] * math.cos(th[0]) + r[1] * math.cos(th[1]) + r[2] * math.cos(th[2]) < 0
        ls = -l[k] if tw else l[k]
        _pose(L[k], ls, r, th, poses[k])
        _pose_newton(L[k], ls, r, poses[k], F, G, J, step)
        resid[k] = _residual(L[k], ls, r, poses[k], F)
        twisted[k] = tw
