"""Compiled whole-arm inverse kinematics of arms of 2-UPS/PS+RPS modules (:func:`ik_batch`).

The algorithm is the one of :mod:`shrm.arm.ik.reference` (docs/ik.md), one target at a time:
projected Gauss-Newton steps of minimum weighted leg change on the 6 x 3n leg-to-end
Jacobian (built in O(n) from each module's 3x3 leg Jacobian), legs held at their stroke limits
by an active set, a line search on the squared task error.  A trial moves each module to the
first-order prediction of its pose and takes that pose's own legs (exact IK: the loop closures
hold by construction) where they lie within the strokes and no leg is held at a limit; any
other module is tracked by Newton to the clipped legs.  Either way a trial is refused where a
module's sigma_min falls below sing_tol or its correction is large beside its predicted move
(so each stays on its branch).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ..._numba_cache import guard

guard()

from ...modules.ups_ps_rps._kernels.legs import _legs_sq, _legs_sq_jacobian, _pose_distance, _residual_cs  # noqa: E402
from ...modules.ups_ps_rps._kernels.polish import _newton  # noqa: E402
from ...numerics._kernels.angles import _wrap_in_range  # noqa: E402
from ...numerics._kernels.bind import compiled  # noqa: E402
from ...numerics._kernels.linalg import _sigma_min3  # noqa: E402
from ...tolerances import (IK_ACTIVE_SET_PASSES, IK_DAMPING, IK_LIMIT_GAIN, IK_LIMIT_MARGIN, IK_MAX_HALVINGS,  # noqa: E402
                           IK_SECONDARY_ERROR, IK_CORRECTOR_RATIO, IK_CORRECTOR_FLOOR, STEP_TOL,
                           TRACK_MAX_ITER_DEFAULT, TRACK_MAX_STEP_DEFAULT)
from .._kernels import arm_frames, arm_frames_cs  # noqa: E402
from .formulas import leg_end_column_cs, rotation_vector_cs  # noqa: E402
from .result import AT_LIMIT, MAX_ITER, OK, SINGULAR, START_FAILED, UNREACHABLE  # noqa: E402

_rotation_vector = compiled(rotation_vector_cs, inline="always")

#: the scratch W of the tracking: a tuple of 1-D arrays (the loops make no views: their
#: reference counts cost as much as a part of a module's Newton step), Newton's Jacobian (9,),
#: residual and step (3,), the scaled leg Jacobian (9,), and one module's tracked pose (3,),
#: its cos/sin (4,) and leg Jacobian (9,) before they go into their rows
_J, _F, _DX, _JS, _X, _CS, _JR = range(7)


@njit(cache=True)
def _scratch():
    """A new tracking scratch W (see above)."""
    return (np.empty(9), np.empty(3), np.empty(3), np.empty(9), np.empty(3), np.empty(4), np.empty(9))


_leg_end_column = compiled(leg_end_column_cs, inline="always")


@njit(cache=True, error_model="numpy")
def _track(L, l, r0, r1, r2, s0, s1, s2, p0, p1, p2, W, track_tol, sing_tol):
    """Newton from pose (s0, s1, s2) to legs (r0, r1, r2) (m) of one module: the pose into
    W[_X] (3,), its cos/sin into W[_CS] (4,), the leg Jacobian d r / d pose there into W[_JR]
    (9,); returns (tracked, sigma_min or a lower bound of it that is >= sing_tol).  Tracked:
    residual <= track_tol (m), sigma_min of the scaled leg Jacobian >= sing_tol, within
    TRACK_MAX_STEP_DEFAULT of the previous pose (p0, p1, p2)."""
    x, cs = W[_X], W[_CS]
    x[0], x[1], x[2] = s0, s1, s2
    cs[0], cs[1], cs[2], cs[3] = math.cos(s1), math.sin(s1), math.cos(s2), math.sin(s2)
    res = _newton(L, l, r0, r1, r2, x, cs, TRACK_MAX_ITER_DEFAULT, STEP_TOL, W[_J], W[_F], W[_DX])
    sm = _leg_jacobian(L, l, r0, r1, r2, x[0], cs, W[_JR], W[_JS], sing_tol)
    jump = _pose_distance(x[0], x[1], x[2], p0, p1, p2, L)
    ok = (res <= track_tol) and (sm >= sing_tol) and (jump <= TRACK_MAX_STEP_DEFAULT)
    return ok, sm


@njit(cache=True, inline="always")
def _keep(W, k, X, CS, JR):
    """The module's tracked pose, cos/sin and leg Jacobian (W[_X], W[_CS], W[_JR]) into row k of
    X (n, 3), CS (n, 4), JR (n, 9)."""
    x, cs, jr = W[_X], W[_CS], W[_JR]
    for a in range(3):
        X[k, a] = x[a]
    for a in range(4):
        CS[k, a] = cs[a]
    for a in range(9):
        JR[k, a] = jr[a]


@njit(cache=True, error_model="numpy")
def _leg_jacobian(L, l, r0, r1, r2, Z, cs, Jr, Js, sing_tol):
    """d r / d(Z, beta, lambda) (9,) row-major into Jr at the pose Z (m), cos/sin cs (4,) of legs
    (r0, r1, r2) (m), and
    sigma_min of its columns scaled by (1, 1/L, 1/L) (pure number; Js scratch (9,)) -- or, where
    the cheap bound sigma_min >= |det Js| / |Js|_F**2 already shows sigma_min >= sing_tol, that
    bound (the exact value costs a Newton iteration on a cubic, :func:`_scaled_sigma`)."""
    _legs_sq_jacobian(L, l, Z, cs[0], cs[1], cs[2], cs[3], Jr)
    iL = 1.0 / L
    for j, r in enumerate((r0, r1, r2)):
        ir = 0.5 / r  # d r_j = d(r_j**2) / (2 r_j)
        Jr[3 * j] *= ir
        Jr[3 * j + 1] *= ir
        Jr[3 * j + 2] *= ir
        Js[3 * j] = Jr[3 * j]
        Js[3 * j + 1] = Jr[3 * j + 1] * iL
        Js[3 * j + 2] = Jr[3 * j + 2] * iL
    a, b, c, d, e, f, g, h, i = Js[0], Js[1], Js[2], Js[3], Js[4], Js[5], Js[6], Js[7], Js[8]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    fro = a * a + b * b + c * c + d * d + e * e + f * f + g * g + h * h + i * i
    bound = abs(det) / fro  # sigma_1 sigma_2 <= |J|_F**2 / 2
    return bound if bound >= sing_tol else _sigma_min3(Js)


@njit(cache=True, error_model="numpy")
def _scaled_sigma(L, JR, sig, Js):
    """The exact sigma_min (n,) of every module's leg Jacobian JR (n, 9), columns scaled by
    (1, 1/L, 1/L), into sig."""
    for k in range(L.shape[0]):
        iL = 1.0 / L[k]
        for j in range(3):
            Js[3 * j] = JR[k, 3 * j]
            Js[3 * j + 1] = JR[k, 3 * j + 1] * iL
            Js[3 * j + 2] = JR[k, 3 * j + 2] * iL
        sig[k] = _sigma_min3(Js)


@njit(cache=True, error_model="numpy")
def _columns(JR, legs, cs, B, P, rho, C, D):
    """The leg-to-end Jacobian C (n, 3, 6): C[k, j] the end twist (m_10, v at o_n; the omega rows
    times rho, m/rad) per unit rate of leg j of module k, from the modules' leg Jacobians JR
    (n, 9) and the frames B, P (1, n, 4, 4); and D (n, 3, 3): D[k, j] the pose rate (dZ, dbeta,
    dlambda) of module k per unit rate of its leg j."""
    n = legs.shape[0]
    e0, e1, e2 = P[0, n - 1, 0, 3], P[0, n - 1, 1, 3], P[0, n - 1, 2, 3]
    for k in range(n):  # (entries by index: a row view per module costs its reference counts)
        d0, d1, d2 = e0 - P[0, k, 0, 3], e1 - P[0, k, 1, 3], e2 - P[0, k, 2, 3]
        a, b, c = JR[k, 0], JR[k, 1], JR[k, 2]
        d, f, g = JR[k, 3], JR[k, 4], JR[k, 5]
        h, i, q = JR[k, 6], JR[k, 7], JR[k, 8]
        A0, A1, A2 = f * q - g * i, g * h - d * q, d * i - f * h  # cofactors of the first row
        idet = 1.0 / (a * A0 + b * A1 + c * A2)  # (the module is regular: its sigma_min >= sing_tol)
        # the inverse (adjugate / det): its column j is the pose rate per unit rate of leg j
        D[k, 0, 0], D[k, 0, 1], D[k, 0, 2] = A0 * idet, A1 * idet, A2 * idet
        D[k, 1, 0], D[k, 1, 1], D[k, 1, 2] = (c * i - b * q) * idet, (a * q - c * h) * idet, (b * h - a * i) * idet
        D[k, 2, 0], D[k, 2, 1], D[k, 2, 2] = (b * g - c * f) * idet, (c * d - a * g) * idet, (a * f - b * d) * idet
        for j in range(3):
            dZ, db, dl = D[k, j, 0], D[k, j, 1], D[k, j, 2]
            c = _leg_end_column(dZ, db, dl, cs[k, 0], cs[k, 1], B[0, k, 0, 0], B[0, k, 0, 1], B[0, k, 0, 2],
                                B[0, k, 1, 0], B[0, k, 1, 1], B[0, k, 1, 2], B[0, k, 2, 0], B[0, k, 2, 1],
                                B[0, k, 2, 2], d0, d1, d2)
            for q in range(3):
                C[k, j, q] = c[q]
                C[k, j, q + 3] = c[q + 3] * rho


@njit(cache=True, inline="always")
def _rt(T, E, i, j):
    """Entry (i, j) of R_T R_E^T (rotation parts of 4x4 transforms)."""
    return T[i, 0] * E[j, 0] + T[i, 1] * E[j, 1] + T[i, 2] * E[j, 2]


@njit(cache=True, error_model="numpy")
def _error(P, target, full, rho, e):
    """The task error e (6,) = [p_t - p_n (m); rho rotvec(R_t R_n^T)] (only e[:3] when not
    ``full``) from the frames P (1, n, 4, 4); returns (|position error| m, angle rad, merit
    |e|**2)."""
    n = P.shape[1]
    E = P[0, n - 1]
    for q in range(3):
        e[q] = target[q, 3] - E[q, 3]
    perr = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    if not full:
        e[3] = e[4] = e[5] = 0.0
        return perr, 0.0, perr * perr
    v0, v1, v2 = _rotation_vector(_rt(target, E, 0, 0), _rt(target, E, 0, 1), _rt(target, E, 0, 2),
                                  _rt(target, E, 1, 0), _rt(target, E, 1, 1), _rt(target, E, 1, 2),
                                  _rt(target, E, 2, 0), _rt(target, E, 2, 1), _rt(target, E, 2, 2))
    e[3], e[4], e[5] = rho * v0, rho * v1, rho * v2
    oerr = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    return perr, oerr, perr * perr + (rho * oerr) ** 2


@njit(cache=True, error_model="numpy")
def _gram(C, w, free, A):
    """The lower triangle of C W^-1 C^T (6 x 6) over the free legs into A, summed in registers (a
    sum into A itself goes through memory: A might alias C).  The first m rows and columns are
    those of the m task rows."""
    g00 = g10 = g11 = g20 = g21 = g22 = g30 = g31 = g32 = g33 = g40 = g41 = g42 = g43 = g44 = 0.0
    g50 = g51 = g52 = g53 = g54 = g55 = 0.0
    for k in range(C.shape[0]):
        iw = 1.0 / w[k]
        for j in range(3):
            if free[k, j]:
                c0, c1, c2, c3, c4, c5 = C[k, j, 0], C[k, j, 1], C[k, j, 2], C[k, j, 3], C[k, j, 4], C[k, j, 5]
                d0, d1, d2, d3, d4, d5 = c0 * iw, c1 * iw, c2 * iw, c3 * iw, c4 * iw, c5 * iw
                g00 += d0 * c0
                g10 += d1 * c0
                g11 += d1 * c1
                g20 += d2 * c0
                g21 += d2 * c1
                g22 += d2 * c2
                g30 += d3 * c0
                g31 += d3 * c1
                g32 += d3 * c2
                g33 += d3 * c3
                g40 += d4 * c0
                g41 += d4 * c1
                g42 += d4 * c2
                g43 += d4 * c3
                g44 += d4 * c4
                g50 += d5 * c0
                g51 += d5 * c1
                g52 += d5 * c2
                g53 += d5 * c3
                g54 += d5 * c4
                g55 += d5 * c5
    A[0, 0] = g00
    A[1, 0], A[1, 1] = g10, g11
    A[2, 0], A[2, 1], A[2, 2] = g20, g21, g22
    A[3, 0], A[3, 1], A[3, 2], A[3, 3] = g30, g31, g32, g33
    A[4, 0], A[4, 1], A[4, 2], A[4, 3], A[4, 4] = g40, g41, g42, g43, g44
    A[5, 0], A[5, 1], A[5, 2], A[5, 3], A[5, 4], A[5, 5] = g50, g51, g52, g53, g54, g55


@njit(cache=True, error_model="numpy")
def _factor(C, w, free, m, A):
    """The Cholesky factor (lower triangle of A (6, 6)) of C W^-1 C^T + mu I over the free legs
    (m rows of C), mu = IK_DAMPING times the mean diagonal.  False when it is not positive
    definite (no step exists)."""
    _gram(C, w, free, A)
    tr = 0.0
    for a in range(m):
        tr += A[a, a]
    mu = IK_DAMPING * tr / m
    for a in range(m):
        for b in range(a + 1):
            s = A[a, b] + (mu if a == b else 0.0)
            for q in range(b):
                s -= A[a, q] * A[b, q]
            if a == b:
                if not s > 0.0:
                    return False
                A[a, a] = math.sqrt(s)
            else:
                A[a, b] = s / A[b, b]
    return True


@njit(cache=True, error_model="numpy")
def _chol_solve(A, m, rhs, y):
    """y = (G G^T)^-1 rhs for the factor G in A's lower triangle (m x m)."""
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


@njit(cache=True, error_model="numpy")
def _min_norm_step(C, w, free, e, m, A, y, dr):
    """dr (n, 3) minimising sum_k w_k |dr_k|**2 subject to C dr = e (m rows of C used) over the
    free legs (0 elsewhere): dr = W^-1 C^T y with (C W^-1 C^T + mu I) y = e.  Returns False
    when the normal matrix is singular."""
    if not _factor(C, w, free, m, A):
        return False
    _chol_solve(A, m, e, y)
    y0, y1, y2 = y[0], y[1], y[2]  # (in registers: dr might alias y)
    y3, y4, y5 = (y[3], y[4], y[5]) if m == 6 else (0.0, 0.0, 0.0)
    for k in range(C.shape[0]):
        iw = 1.0 / w[k]
        for j in range(3):
            s = 0.0
            if free[k, j]:
                s = C[k, j, 0] * y0 + C[k, j, 1] * y1 + C[k, j, 2] * y2
                if m == 6:
                    s = s + C[k, j, 3] * y3 + C[k, j, 4] * y4 + C[k, j, 5] * y5
            dr[k, j] = s * iw
    return True


@njit(cache=True, error_model="numpy")
def _limit_avoidance(C, w, free, m, A, lo, hi, legs, z, s, u, dr):
    """Add to dr the secondary motion: each free leg farther than IK_LIMIT_MARGIN (of its half
    stroke) from the middle of its stroke pulled back by IK_LIMIT_GAIN of the excess, projected
    onto the null space of the task (weighted: z - W^-1 C^T (C W^-1 C^T)^-1 C z, with the
    factor in A), so that to first order it does not change the end pose.  Returns whether it
    added anything."""
    n = C.shape[0]
    anyz = False
    for k in range(n):
        for j in range(3):
            z[k, j] = 0.0
            half = 0.5 * (hi[k, j] - lo[k, j])
            if free[k, j] and half < np.inf:
                v = (legs[k, j] - 0.5 * (lo[k, j] + hi[k, j])) / half
                x = abs(v) - IK_LIMIT_MARGIN
                if x > 0.0:
                    z[k, j] = -IK_LIMIT_GAIN * x * half * (1.0 if v > 0 else -1.0)
                    anyz = True
    if not anyz:
        return False
    for a in range(m):
        t = 0.0
        for k in range(n):
            for j in range(3):
                t += C[k, j, a] * z[k, j]
        s[a] = t
    _chol_solve(A, m, s, u)
    for k in range(n):
        iw = 1.0 / w[k]
        for j in range(3):
            if free[k, j]:
                t = 0.0
                for a in range(m):
                    t += C[k, j, a] * u[a]
                dr[k, j] += z[k, j] - t * iw
    return True


@njit(cache=True, error_model="numpy")
def _bounded_step(C, w, lo, hi, legs, e, m, free, A, y, dr):
    """The minimum-norm step with the legs at a stroke limit that it would push outwards held
    fixed (an active set, at most IK_ACTIVE_SET_PASSES passes).  Returns False when no step
    exists (every leg held, or a singular normal matrix)."""
    n = C.shape[0]
    for k in range(n):
        for j in range(3):
            free[k, j] = True
    for _ in range(IK_ACTIVE_SET_PASSES):
        if not _min_norm_step(C, w, free, e, m, A, y, dr):
            return False
        changed = False
        for k in range(n):
            for j in range(3):
                if free[k, j] and ((legs[k, j] <= lo[k, j] and dr[k, j] < 0.0)
                                   or (legs[k, j] >= hi[k, j] and dr[k, j] > 0.0)):
                    free[k, j] = False
                    changed = True
        if not changed:
            return True
    return True


@njit(cache=True, error_model="numpy")
def _pose_step(L, l, lo, hi, k, x0, x1, x2, W):
    """Whether the legs of the pose (x0, x1, x2) of module k (its exact IK) lie within the
    strokes lo, hi (n, 3): then the pose, angles wrapped to (-pi, pi], into W[_X], its cos/sin
    into W[_CS] and its legs (m) into W[_F]."""
    x, cs, r = W[_X], W[_CS], W[_F]
    cs[0], cs[1], cs[2], cs[3] = math.cos(x1), math.sin(x1), math.cos(x2), math.sin(x2)
    q1, q2, q3 = _legs_sq(L, l, x0, cs[0], cs[1], cs[2], cs[3])
    r[0], r[1], r[2] = math.sqrt(q1), math.sqrt(q2), math.sqrt(q3)
    for j in range(3):
        if not (lo[k, j] <= r[j] <= hi[k, j]):
            return False
    x[0], x[1], x[2] = x0, _wrap_in_range(x1), _wrap_in_range(x2)
    return True


@njit(cache=True, error_model="numpy")
def _trial(L, l, legs, poses, D, dr, alpha, lo, hi, cap, track_tol, sing_tol, nlegs, nposes, ncs, nJR, sig, W):
    """The trial of step alpha cap dr: each module at the first-order prediction x = poses + D
    (clip(legs + alpha cap dr, lo, hi) - legs) of its pose (a continuation's predictor).  Where
    no leg of the module is clipped to a limit and the legs of x (its exact IK) lie within the
    strokes, x and those legs (the pose step: no Newton); elsewhere Newton from x to the clipped
    legs.  Legs into nlegs, poses into nposes, ncs, nJR (cos/sin, leg Jacobians), sig
    (sigma_min).  Refused where a module's sigma_min falls below sing_tol, it moves more than
    TRACK_MAX_STEP_DEFAULT, Newton does not converge, or the correction (Newton's, or after a
    pose step the first-order one D (clipped legs - legs of x) that Newton would make) exceeds
    IK_CORRECTOR_RATIO times the predicted move plus IK_CORRECTOR_FLOOR.  Returns (-1, 0) when
    every module is accepted, else (the first module that is not, its sigma_min; inf for a
    refused correction)."""
    n = L.shape[0]
    for k in range(n):
        x0, x1, x2 = poses[k, 0], poses[k, 1], poses[k, 2]
        held = False
        for j in range(3):
            nlegs[k, j] = min(max(legs[k, j] + alpha * cap * dr[k, j], lo[k, j]), hi[k, j])
            held = held or nlegs[k, j] == lo[k, j] or nlegs[k, j] == hi[k, j]
            d = nlegs[k, j] - legs[k, j]
            x0 += D[k, j, 0] * d
            x1 += D[k, j, 1] * d
            x2 += D[k, j, 2] * d
        if not held and _pose_step(L[k], l[k], lo, hi, k, x0, x1, x2, W):  # the prediction's own legs: in strokes
            r = W[_F]
            # the correction Newton would make towards the step's legs, to first order: D (legs - r)
            g0, g1, g2 = nlegs[k, 0] - r[0], nlegs[k, 1] - r[1], nlegs[k, 2] - r[2]
            corr = _pose_distance(x0 + D[k, 0, 0] * g0 + D[k, 1, 0] * g1 + D[k, 2, 0] * g2,
                                  x1 + D[k, 0, 1] * g0 + D[k, 1, 1] * g1 + D[k, 2, 1] * g2,
                                  x2 + D[k, 0, 2] * g0 + D[k, 1, 2] * g1 + D[k, 2, 2] * g2, x0, x1, x2, L[k])
            nlegs[k, 0], nlegs[k, 1], nlegs[k, 2] = r[0], r[1], r[2]
            sm = _leg_jacobian(L[k], l[k], r[0], r[1], r[2], x0, W[_CS], W[_JR], W[_JS], sing_tol)
            _keep(W, k, nposes, ncs, nJR)
            sig[k] = sm
            pred = _pose_distance(x0, x1, x2, poses[k, 0], poses[k, 1], poses[k, 2], L[k])  # (the move: x is the pose)
            if sm < sing_tol or pred > TRACK_MAX_STEP_DEFAULT:
                return k, sm
            if corr > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
                return k, np.inf
            continue
        ok, sm = _track(L[k], l[k], nlegs[k, 0], nlegs[k, 1], nlegs[k, 2], x0, x1, x2, poses[k, 0], poses[k, 1],
                        poses[k, 2], W, track_tol, sing_tol)
        _keep(W, k, nposes, ncs, nJR)
        sig[k] = sm
        if not ok:
            return k, sm
        # the corrector must stay small beside the predicted move (a continuation's branch test)
        pred = _pose_distance(x0, x1, x2, poses[k, 0], poses[k, 1], poses[k, 2], L[k])
        corr = _pose_distance(nposes[k, 0], nposes[k, 1], nposes[k, 2], x0, x1, x2, L[k])
        if corr > IK_CORRECTOR_RATIO * pred + IK_CORRECTOR_FLOOR:
            return k, np.inf
    return -1, 0.0


@njit(cache=True, error_model="numpy")
def _step_cap(L, dr, leg_step):
    """The factor (<= 1) that keeps every leg change within leg_step times its module's L."""
    cap = 1.0
    for k in range(dr.shape[0]):
        for j in range(3):
            a = abs(dr[k, j])
            if a * cap > leg_step * L[k]:
                cap = leg_step * L[k] / a
    return cap


@njit(cache=True, error_model="numpy")
def _blocking(C, e, m, legs, lo, hi, out):
    """Legs at a stroke limit that the descent direction C^T e pushes outwards, into out (n, 3);
    returns whether there is one."""
    any_ = False
    for k in range(C.shape[0]):
        for j in range(3):
            g = 0.0
            for a in range(m):
                g += C[k, j, a] * e[a]
            out[k, j] = (legs[k, j] <= lo[k, j] and g < 0.0) or (legs[k, j] >= hi[k, j] and g > 0.0)
            any_ = any_ or out[k, j]
    return any_


@njit(cache=True, error_model="numpy")
def _line_search(L, l, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, track_tol, sing_tol, merit,
                 nlegs, nposes, ncs, nJR, nsig, nB, nP, ne, W):
    """alpha = 1, 1/2, ... (IK_MAX_HALVINGS): the first trial (:func:`_trial`) whose every module
    tracks and whose squared error is below ``merit``, into the n* arrays.  Returns (accepted,
    the module of the worst refused trial (-1: none) and its sigma_min, the trial's position
    error, angle and squared error)."""
    n = L.shape[0]
    alpha, smod, ssig = 1.0, -1, 0.0
    for _ in range(IK_MAX_HALVINGS):
        k, sm = _trial(L, l, legs, poses, D, dr, alpha, lo, hi, cap, track_tol, sing_tol, nlegs, nposes, ncs, nJR,
                       nsig, W)
        if k < 0:
            arm_frames_cs(nposes, ncs, ctw, stw, nB, nP)
            np_, no_, nm = _error(nP, target, full, rho, ne)
            if nm < merit:
                return True, smod, ssig, np_, no_, nm
        elif smod < 0 or sm < ssig:
            smod, ssig = k, sm
        alpha *= 0.5
    return False, smod, ssig, 0.0, 0.0, 0.0


@njit(cache=True, error_model="numpy")
def _start(L, l, legs, poses, cs, JR, sig, track_tol, W):
    """Every module checked at its given pose and start legs, in place (poses, cs, JR, sig): a
    pose within track_tol (m) of its legs is kept, any other tracked by Newton.  Returns -1, or
    the first module that does not track (its pose is not one of its legs)."""
    c, jr = W[_CS], W[_JR]
    for k in range(L.shape[0]):
        Z, b, lam = poses[k, 0], poses[k, 1], poses[k, 2]
        c[0], c[1], c[2], c[3] = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
        if _residual_cs(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, c[0], c[1], c[2], c[3]) <= track_tol:
            sig[k] = _leg_jacobian(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, c, jr, W[_JS], 0.0)
            W[_X][0], W[_X][1], W[_X][2] = Z, b, lam
        else:
            ok, sig[k] = _track(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, b, lam, Z, b, lam, W, track_tol,
                                0.0)
            if not ok:
                return k
        _keep(W, k, poses, cs, JR)
    return -1


@njit(cache=True, error_model="numpy")
def _solve_one(L, l, ctw, stw, lo, hi, w, rho, target, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
               legs, poses, end, sig, S, Sb, info):
    """arm_ik of one target, in place on legs, poses (n, 3) (the start on entry); the end pose
    (4, 4) and each module's sigma_min (n,) at the result into end, sig.  S: float scratch
    arrays, Sb: bool (n, 3) x 2; info (6,) out: status (START_FAILED: the start poses do not
    track, info[4] the module), iterations, perr, oerr, singular module (-1), its sigma_min."""
    n = L.shape[0]
    cs, nlegs, nposes, ncs, dr, C, B, P, nB, nP, A, y, e, ne, W, D, nsig, JR, nJR, Z, y2, u2, dr0 = S
    size = 0.0
    for k in range(n):
        size += L[k] / n
    free, blk = Sb
    m = 6 if full else 3
    bad = _start(L, l, legs, poses, cs, JR, sig, track_tol, W)
    if bad >= 0:
        info[0], info[1], info[4] = START_FAILED, 0, bad
        return
    arm_frames(poses.reshape(1, n, 3), ctw, stw, B, P)
    perr, oerr, merit = _error(P, target, full, rho, e)
    status, it, smod, ssig = MAX_ITER, 0, -1, 0.0
    while True:
        if perr <= tol_p and oerr <= tol_o:
            status = OK
            break
        _columns(JR, legs, cs, B, P, rho, C, D)
        if it >= max_iter:  # at the cap with legs at limits blocking: AT_LIMIT, not MAX_ITER
            if _blocking(C, e, m, legs, lo, hi, blk):
                status = AT_LIMIT
            break
        if not _bounded_step(C, w, lo, hi, legs, e, m, free, A, y, dr):
            status = AT_LIMIT if _blocking(C, e, m, legs, lo, hi, blk) else UNREACHABLE
            break
        plain = True
        if perr > IK_SECONDARY_ERROR * size or oerr > IK_SECONDARY_ERROR:
            dr0[:] = dr
            plain = not _limit_avoidance(C, w, free, m, A, lo, hi, legs, Z, y2, u2, dr)
        while True:
            cap = _step_cap(L, dr, leg_step)
            accepted, smod, ssig, np_, no_, nm = _line_search(
                L, l, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, track_tol, sing_tol, merit,
                nlegs, nposes, ncs, nJR, nsig, nB, nP, ne, W)
            if accepted or plain:
                break
            dr[:] = dr0  # the step with the secondary motion failed: the plain step
            plain = True
        if not accepted:
            status = SINGULAR if smod >= 0 else (AT_LIMIT if _blocking(C, e, m, legs, lo, hi, blk) else UNREACHABLE)
            break
        # the trial's arrays become the current ones (swapped, not copied)
        legs, nlegs, poses, nposes, cs, ncs, sig, nsig = nlegs, legs, nposes, poses, ncs, cs, nsig, sig
        JR, nJR, B, nB, P, nP, e, ne = nJR, JR, nB, B, nP, P, ne, e
        perr, oerr, merit = np_, no_, nm
        it += 1
        smod = -1
    if it % 2:  # the result is in the scratch: into the caller's arrays
        nlegs[:] = legs
        nposes[:] = poses
        sig = nsig
    end[:] = P[0, n - 1]
    _scaled_sigma(L, JR, sig, W[_JS])
    info[0], info[1], info[2], info[3], info[4], info[5] = status, it, perr, oerr, smod, ssig


@njit(cache=True, error_model="numpy")
def ik_batch(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
             legs, poses, end, sig, info):
    """arm_ik of T targets (T, 4, 4) (position targets: the last column only, ``full`` False) of
    one arm of n modules (L, l, twist cos/sin ctw, stw, (n,); bounds lo, hi (n, 3) m; weights w
    (n,); rho m/rad), in place on legs, poses (T, n, 3) (the starts on entry); out: end poses
    end (T, 4, 4), sigma_min sig (T, n), info (T, 6): status, iterations, position error (m),
    orientation error (rad), singular module, its sigma_min (_solve_one)."""
    n = L.shape[0]
    S = (np.empty((n, 4)), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 4)), np.empty((n, 3)),
         np.empty((n, 3, 6)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)),
         np.empty((1, n, 4, 4)), np.empty((6, 6)), np.empty(6), np.empty(6), np.empty(6), _scratch(),
         np.empty((n, 3, 3)), np.empty(n), np.empty((n, 9)), np.empty((n, 9)), np.empty((n, 3)), np.empty(6),
         np.empty(6), np.empty((n, 3)))
    Sb = (np.empty((n, 3), np.bool_), np.empty((n, 3), np.bool_))
    for t in range(targets.shape[0]):
        _solve_one(L, l, ctw, stw, lo, hi, w, rho, targets[t], full, tol_p, tol_o, max_iter, sing_tol, leg_step,
                   track_tol, legs[t], poses[t], end[t], sig[t], S, Sb, info[t])


@njit(cache=True, error_model="numpy")
def ik_checked(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
               rot_tol, legs0, poses0, legs, poses, end, sig, info, status, iters, smod, refused, at_limit):
    """arm_ik's one-call route (solve.py, _fast): the input checks, ik_batch and the result's
    fields in one compiled call.  Returns, before solving, 1 when a target is not finite or not
    a rigid transform (:func:`first_bad_target`), 2 when a start leg is not finite and positive or lies
    outside its stroke, 3 when a start pose is not finite (the caller then goes the checking
    route, which says which and why); else 0 after solving.  Start legs0, poses0 (S, n, 3),
    S = 1 (one start for every target) or T; out: ik_batch's legs, poses (T, n, 3), end, sig,
    info, and status (T,) int8, iters, smod (T,) int, refused (T,) (NaN unless SINGULAR),
    at_limit (T, n, 3) bool."""
    if first_bad_target(targets, rot_tol) >= 0:
        return 1
    S, n = legs0.shape[0], legs0.shape[1]
    for s in range(S):
        for k in range(n):
            for j in range(3):
                v = legs0[s, k, j]
                if not (0.0 < v < np.inf and lo[k, j] <= v <= hi[k, j]):
                    return 2
                if not np.isfinite(poses0[s, k, j]):
                    return 3
    for t in range(targets.shape[0]):
        s = t if S > 1 else 0
        for k in range(n):
            for j in range(3):
                legs[t, k, j] = legs0[s, k, j]
                poses[t, k, j] = poses0[s, k, j]
    ik_batch(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
             legs, poses, end, sig, info)
    for t in range(targets.shape[0]):
        status[t], iters[t], smod[t] = int(info[t, 0]), int(info[t, 1]), int(info[t, 4])
        refused[t] = info[t, 5] if smod[t] >= 0 else np.nan
        for k in range(n):
            for j in range(3):
                at_limit[t, k, j] = legs[t, k, j] <= lo[k, j] or legs[t, k, j] >= hi[k, j]
    return 0


@njit(cache=True, error_model="numpy")
def first_bad_target(T, tol):
    """The first of T (N, 4, 4) that is not finite or not a rigid transform -- |R^T R - I| > tol,
    |det R - 1| > tol, or a last row other than (0, 0, 0, 1) -- or -1 (arm_ik's check, numpy's
    in solve.py, where as_array has checked the entries finite before)."""
    for t in range(T.shape[0]):
        M = T[t]
        for a in range(3):
            if not np.isfinite(M[a, 3]):  # (a NaN rotation or last row fails the tests below)
                return t
        dev = 0.0
        for i in range(3):
            for j in range(3):
                g = M[0, i] * M[0, j] + M[1, i] * M[1, j] + M[2, i] * M[2, j] - (1.0 if i == j else 0.0)
                dev = max(dev, abs(g))
        det = (M[0, 0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]) - M[0, 1] * (M[1, 0] * M[2, 2] - M[1, 2] * M[2, 0])
               + M[0, 2] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]))
        last = M[3, 0] != 0.0 or M[3, 1] != 0.0 or M[3, 2] != 0.0 or M[3, 3] != 1.0
        if not (dev <= tol and abs(det - 1.0) <= tol) or last:
            return t
    return -1
