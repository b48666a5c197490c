"""Compiled (numba) kernels for the hot paths; the numpy code beside each public function is
the reference they are tested against (tests/test_batch_kernels.py).

Imported only when numba is installed (extra ``fast``); :mod:`shrm._engine` decides.  The
kernels loop over the flattened batch, single-threaded, one module (or one arm) at a time,
except where SIMD pays: the roots in w and the tracking Newton iteration run on lanes of
modules, the polish of a module's roots in loops over its roots; every lane computes what
the module alone would (same operations, same bits).  The math is the one of the numpy
path, named at each function (the leg equations are module_ik's own functions, compiled):

- :func:`fk_all` -- all assembly modes (module_fk.py, docs/derivation.md): coefficients of the
  degree-12 polynomial in w = (Z/L)**2 (generated, :mod:`shrm._kernels_coeffs`), its 12 roots
  by the Aberth-Ehrlich iteration run on LANES modules side by side (SIMD,
  :mod:`shrm._kernels_roots`), Z = +/- sqrt(w) L, back-substitution (Eqs. 7a-7b) and Newton
  on the raw leg equations (Eq. 5) of one root of each +/- pair (the other is its exact
  mirror (Z, beta, lambda) -> (-Z, -beta, -lambda)), and the same careful path as the numpy
  code for degenerate data; modules whose Aberth iteration does not converge get numpy's
  companion eigenvalues (:func:`fk_all_from_w`).
- :func:`fk_track` -- Newton from a start pose (TRACK_LANES modules side by side), sigma_min of
  the scaled leg Jacobian.
- :func:`jacobians`, :func:`conds` -- module Jacobians (Eq. 26 corrected) and 2-norm
  condition numbers by one-sided Jacobi SVD.
- :func:`arm_frames` -- whole-arm frames (Eqs. 19-21) by a sequential O(n) product.

Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ._kernels_coeffs import CHUNK, coefficients_w_lanes
from ._kernels_roots import LANES, R_DONE, R_FAIL, R_ZI, R_ZR, ROWS, T_ROWS, lane_finished, lane_load, lane_sweep
from .module_ik import legs_squared_cs, legs_squared_jacobian_cs

SQRT3 = math.sqrt(3.0)
PI = math.pi
TWO_PI = 2.0 * math.pi
EPS = 2.220446049250313e-16

#: non-contracting Newton steps in a row after which an extra try is given up (_newton)
PATIENCE = 4

#: candidates per module in _modes_from_w (6 for each of up to 12 jobs): row length of its
#: candidate work rows
CV = 72

#: workspace sizes of _modes_from_w (floats, ints, booleans) and where its candidate rows start
WK_CZ = 280
WK_CV = WK_CZ + 72
WK_FLOATS = WK_CV + 5 * 72
WK_INTS = 132
WK_BOOLS = 132

#: status codes of fk_all per module
OK = 0
ROOTS_FAILED = 1

#: sweep limit per module of the lane Aberth iteration (LANES modules side by side,
#: :mod:`shrm._kernels_roots`)
MAX_SWEEPS = 200

#: the generated coefficients, CHUNK modules per call, as SIMD code: IEEE arithmetic without
#: contraction (so that the vector loop and its scalar remainder give the same bits and a
#: module's coefficients do not depend on its place in the batch), division by zero gives
#: inf instead of raising (which would keep the loop scalar)
_coeffs_lanes = njit(cache=True, error_model="numpy")(coefficients_w_lanes)


# ----------------------------------------------------------------------------- leg equations
#: the leg equations and their Jacobian: module_ik's formulas, compiled for scalars
_legs_sq = njit(cache=True)(legs_squared_cs)
_legs_sq_jac = njit(cache=True)(legs_squared_jacobian_cs)


@njit(cache=True)
def _legs_sq_jacobian(L, l, Z, cb, sb, cl, sl, J):
    """_legs_sq_jac into J (9,)."""
    J[0], J[1], J[2], J[3], J[4], J[5], J[6], J[7], J[8] = _legs_sq_jac(L, l, Z, cb, sb, cl, sl)


@njit(cache=True, inline="always")
def _residual_sq(q1, q2, q3, r1, r2, r3):
    """max_j |sqrt(q_j) - r_j| (m) from squared leg lengths q_j; NaN if any term is NaN."""
    d1 = abs(math.sqrt(max(q1, 0.0)) - r1)
    d2 = abs(math.sqrt(max(q2, 0.0)) - r2)
    d3 = abs(math.sqrt(max(q3, 0.0)) - r3)
    return np.nan if ((d1 != d1) | (d2 != d2) | (d3 != d3)) else max(d1, max(d2, d3))


@njit(cache=True)
def _residual_cs(L, l, r1, r2, r3, Z, cb, sb, cl, sl):
    """max_j |r_j(pose) - r_j| (m) from cos/sin of the angles; NaN if any term is NaN."""
    q1, q2, q3 = _legs_sq(L, l, Z, cb, sb, cl, sl)
    return _residual_sq(q1, q2, q3, r1, r2, r3)


@njit(cache=True)
def _residual(L, l, r1, r2, r3, Z, b, lam):
    return _residual_cs(L, l, r1, r2, r3, Z, math.cos(b), math.sin(b), math.cos(lam), math.sin(lam))


@njit(cache=True)
def _wrap_in_range(a):
    """Wrap to (-pi, pi]; angles already there are returned unchanged (bit for bit)."""
    if a > PI or a <= -PI:
        return PI - ((PI - a) % TWO_PI)
    return a


@njit(cache=True)
def _wrap(a):
    """numpy's module_fk._wrap: pi - mod(pi - a, 2 pi)."""
    return PI - ((PI - a) % TWO_PI)


@njit(cache=True, inline="always")
def _solve3_regular(a00, a01, a02, a10, a11, a12, a20, a21, a22, f0, f1, f2):
    """(regular, x): x solves the 3x3 system A x = f by Gaussian elimination with partial
    pivoting, and regular says whether A is regular by the criterion of module_fk._solve3
    (|det| > 1e-13 max|A|**3; x means nothing otherwise).  Branch-free (the pivoting as
    selections), so that loops calling it vectorise."""
    det = a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) + a02 * (a10 * a21 - a11 * a20)
    sc = max(max(max(abs(a00), abs(a01)), max(abs(a02), abs(a10))),
             max(max(abs(a11), abs(a12)), max(max(abs(a20), abs(a21)), abs(a22))))
    sc = sc * sc * sc
    regular = abs(det) > 1e-13 * max(sc, 1e-300)
    s1 = (abs(a10) > abs(a00)) & (abs(a10) >= abs(a20))  # rows 0 and 1 swap
    s2 = (not s1) & (abs(a20) > abs(a00))  # rows 0 and 2 swap
    p00 = a10 if s1 else (a20 if s2 else a00)
    p01 = a11 if s1 else (a21 if s2 else a01)
    p02 = a12 if s1 else (a22 if s2 else a02)
    g0 = f1 if s1 else (f2 if s2 else f0)
    p10 = a00 if s1 else a10
    p11 = a01 if s1 else a11
    p12 = a02 if s1 else a12
    g1 = f0 if s1 else f1
    p20 = a00 if s2 else a20
    p21 = a01 if s2 else a21
    p22 = a02 if s2 else a22
    g2 = f0 if s2 else f2
    m1 = p10 / p00
    p11 -= m1 * p01
    p12 -= m1 * p02
    g1 -= m1 * g0
    m2 = p20 / p00
    p21 -= m2 * p01
    p22 -= m2 * p02
    g2 -= m2 * g0
    s3 = abs(p21) > abs(p11)  # rows 1 and 2 swap
    e11 = p21 if s3 else p11
    e12 = p22 if s3 else p12
    h1 = g2 if s3 else g1
    e21 = p11 if s3 else p21
    e22 = p12 if s3 else p22
    h2 = g1 if s3 else g2
    m3 = e21 / e11
    e22 -= m3 * e12
    h2 -= m3 * h1
    x2 = h2 / e22
    x1 = (h1 - e12 * x2) / e11
    return regular, (g0 - p01 * x1 - p02 * x2) / p00, x1, x2


@njit(cache=True, error_model="numpy")
def _solve3(J, f, dx):
    """J dx = f for a 3x3 J (row-major, 9 entries); pseudo-inverse where J is (near) singular,
    with the criterion of module_fk._solve3 (|det| <= 1e-13 max|J|**3)."""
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
    P = np.linalg.pinv(M, 1e-12)
    for i in range(3):
        dx[i] = P[i, 0] * f[0] + P[i, 1] * f[1] + P[i, 2] * f[2]


@njit(cache=True, inline="always")
def _rotate_small(c, s, d):
    """_rotate's branch for |d| < 1e-2: Taylor terms of cos d, sin d (the first omitted
    terms are below 3e-21 there)."""
    d2 = d * d
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)))
    sd = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0))))
    return c * cd + s * sd, s * cd - c * sd


@njit(cache=True)
def _rotate(c, s, d):
    """(cos(a - d), sin(a - d)) from c = cos a, s = sin a: _rotate_small for |d| < 1e-2,
    math.cos/sin otherwise."""
    if abs(d) < 1e-2:
        return _rotate_small(c, s, d)
    cd = math.cos(d)
    sd = math.sin(d)
    return c * cd + s * sd, s * cd - c * sd


@njit(cache=True)
def _newton(L, l, r1, r2, r3, x, cs, max_iter, step_tol, J, f, dx, patience=0):
    """module_fk.newton_polish for one pose x (3,), in place; returns the residual (m).

    ``cs`` (4,) holds (cos beta, sin beta, cos lambda, sin lambda) of x on entry and on exit;
    it follows the Newton steps by angle addition, so an iteration costs no trigonometric
    call once the steps are small.  The iteration stops, as newton_polish, after at most
    ``max_iter`` steps or when a step is below ``step_tol`` (relative; that step is not
    applied), when a step below 1e-11 (Z/L and rad) is not smaller than a quarter of the one
    before (the rounding floor, where newton_polish would go on to ``max_iter``; not applied),
    or right after a step below 1e-9 when the new residual is below 1e-12 max(L, 1) m (Newton's
    quadratic convergence puts the next step at the rounding level).  The residual is always the one of the returned pose, which the callers
    compare with their ``tol``.  With ``patience`` > 0 the iteration also gives up after that
    many steps in a row above 1e-8 that are not 10% shorter than the one before (Newton is
    then not in the basin of a solution; used for the extra tries of the careful path, whose
    failures cost most of its time).  Angles are wrapped to (-pi, pi] at the end (unchanged
    when already inside)."""
    t1, t2, t3 = r1 * r1, r2 * r2, r3 * r3
    zs = step_tol * max(L, 1.0)
    as_ = step_tol * 10.0
    cb, sb, cl, sl = cs[0], cs[1], cs[2], cs[3]
    q1 = q2 = q3 = 0.0
    prev = np.inf
    grow = 0
    for it in range(max_iter + 1):
        Z = x[0]
        q1, q2, q3 = _legs_sq(L, l, Z, cb, sb, cl, sl)
        if it == max_iter:
            break
        f[0] = q1 - t1
        f[1] = q2 - t2
        f[2] = q3 - t3
        _legs_sq_jacobian(L, l, Z, cb, sb, cl, sl, J)
        _solve3(J, f, dx)
        for k in range(3):
            if not np.isfinite(dx[k]):
                dx[k] = 0.0
        lim = max(abs(dx[0]) / (0.5 * L), max(abs(dx[1]), abs(dx[2])) / 0.5)
        if lim > 1.0:
            dx[0] /= lim
            dx[1] /= lim
            dx[2] /= lim
        if abs(dx[0]) <= zs and max(abs(dx[1]), abs(dx[2])) <= as_:
            break
        # rounding-noise floor: a tiny step that did not shrink cannot improve x
        size = max(abs(dx[0]) / L, max(abs(dx[1]), abs(dx[2])))
        if size <= 1e-11 and size >= 0.25 * prev:
            break
        if patience > 0:
            grow = grow + 1 if (size > 1e-8 and size > 0.9 * prev) else 0
            if grow >= patience:
                break
        prev = size
        x[0] -= dx[0]
        x[1] -= dx[1]
        x[2] -= dx[2]
        if abs(dx[1]) < 1e-2:
            cb, sb = _rotate(cb, sb, dx[1])
        else:
            cb, sb = math.cos(x[1]), math.sin(x[1])
        if abs(dx[2]) < 1e-2:
            cl, sl = _rotate(cl, sl, dx[2])
        else:
            cl, sl = math.cos(x[2]), math.sin(x[2])
        if size <= 1e-9:
            # Newton converges quadratically: after a step this small the next one is at the
            # rounding level; stop if the residual at the new pose confirms it
            q1, q2, q3 = _legs_sq(L, l, x[0], cb, sb, cl, sl)
            if _residual_sq(q1, q2, q3, r1, r2, r3) <= 1e-12 * max(L, 1.0):
                break
    x[1] = _wrap_in_range(x[1])
    x[2] = _wrap_in_range(x[2])
    cs[0], cs[1], cs[2], cs[3] = cb, sb, cl, sl
    return _residual_sq(q1, q2, q3, r1, r2, r3)


# ----------------------------------------------------------------------------- roots in w
@njit(cache=True)
def _conjugate_pairs(wr, wi, paired):
    """Make the roots of a real polynomial exactly conjugate-symmetric, as the companion
    eigenvalues of the numpy path are: a root whose nearest partner to its conjugate is
    nearer than the root is to its own conjugate forms a pair with it (mean real part,
    +/- mean |imaginary part|); a root with no such partner is real."""
    n = wr.shape[0]
    for k in range(n):
        paired[k] = False
    for k in range(n):
        if paired[k]:
            continue
        if wi[k] == 0.0:
            paired[k] = True
            continue
        best = -1
        bd = 4.0 * wi[k] * wi[k]
        for j in range(n):
            if j == k or paired[j]:
                continue
            d = (wr[j] - wr[k]) ** 2 + (wi[j] + wi[k]) ** 2
            if d < bd:
                bd = d
                best = j
        paired[k] = True
        if best < 0:
            wi[k] = 0.0
        else:
            paired[best] = True
            xr = 0.5 * (wr[k] + wr[best])
            yi = 0.5 * (abs(wi[k]) + abs(wi[best]))
            wr[k] = xr
            wr[best] = xr
            wi[k] = yi
            wi[best] = -yi


@njit(cache=True)
def _chunk_coeffs(L, l, legs, m0, n, wc, out):
    """module_fk.polynomial_coefficients of modules m0 .. m0 + n - 1 (n <= CHUNK): coefficient
    i of module m0 + j into out[i * CHUNK + j].  wc (4 * CHUNK,): work."""
    lv = wc[0:CHUNK]
    R2v = wc[CHUNK:2 * CHUNK]
    Sv = wc[2 * CHUNK:3 * CHUNK]
    dv = wc[3 * CHUNK:4 * CHUNK]
    for j in range(n):
        m = m0 + j
        L2 = L[m] * L[m]
        R1 = legs[m, 0] * legs[m, 0] / L2
        R2 = legs[m, 1] * legs[m, 1] / L2
        R3 = legs[m, 2] * legs[m, 2] / L2
        lv[j] = l[m] / L[m]
        R2v[j] = R2
        Sv[j] = R1 + R2 + R3
        dv[j] = (R3 - R1) ** 2
    _coeffs_lanes(lv, R2v, Sv, dv, out, n)


# ----------------------------------------------------------------------------- modes
@njit(cache=True)
def _job_candidates(L, l, r1, r2, r3, Z, q, cz, cv):
    """module_fk._candidates for job q (one real root Z, m), in the same order (two beta from
    Eq. 7b, each with lambda from Eq. 7a, +sqrt, -sqrt), before the normalisation of (cos
    lambda, sin lambda) (_candidate_residuals): candidate 6 q + k into cz[6 q + k] (Z) and
    cv[i * CV + 6 q + k] (i = 0..3: cos beta, sin beta, the unnormalised cos lambda, sin
    lambda)."""
    L2 = L * L
    R1 = r1 * r1 / L2
    R2 = r2 * r2 / L2
    R3 = r3 * r3 / L2
    lr = l / L
    z = Z / L
    P = R2 - z * z - 1 - lr * lr
    n0 = -2 * lr
    n1 = 2 * lr * z
    nn = n0 * n0 + n1 * n1
    p00 = n0 * (P / nn)
    p01 = n1 * (P / nn)
    h = math.sqrt(max(1 - P * P / nn, 0.0))
    sq = math.sqrt(nn)
    u0 = -n1 / sq
    u1 = n0 / sq
    Q = (3 * (z * z + 1 + lr * lr) - (R1 + R2 + R3)) / (3 * lr)
    for bi in range(2):
        sg = 1.0 if bi == 0 else -1.0
        c = p00 + sg * h * u0
        s = p01 + sg * h * u1
        nm = math.sqrt(c * c + s * s)
        c = c / nm
        s = s / nm
        cl = min(max(Q - c, -1.0), 1.0)
        den = SQRT3 * lr * (2 * z * c - s)
        sla = (R3 - R1) / den if den != 0.0 else np.nan
        if np.isfinite(sla):
            sla = min(max(sla, -1.0), 1.0)
        else:
            sla = 0.0
        slb = math.sqrt(1 - cl * cl)
        for j in range(3):
            k = 6 * q + 3 * bi + j
            cz[k] = Z
            cv[k] = c
            cv[CV + k] = s
            cv[2 * CV + k] = cl
            cv[3 * CV + k] = sla if j == 0 else (slb if j == 1 else -slb)


@njit(cache=True, error_model="numpy")
def _candidate_residuals(L, l, r1, r2, r3, cz, cv, nc):
    """Normalise (cos lambda, sin lambda) of candidates 0 .. nc - 1 (as module_fk._candidates) and put
    their leg residuals into cv[4 * CV + k]; one loop that vectorises (no branches, constant
    row offsets, unsigned indices)."""
    for k in range(np.uint64(nc)):
        Z = cz[k]
        c = cv[k]
        s = cv[np.uint64(CV) + k]
        cl = cv[np.uint64(2 * CV) + k]
        sl = cv[np.uint64(3 * CV) + k]
        hl = math.sqrt(cl * cl + sl * sl)
        pos = hl > 0.0
        ccl = cl / hl if pos else 1.0
        csl = sl / hl if pos else 0.0
        q1, q2, q3 = _legs_sq(L, l, Z, c, s, ccl, csl)
        cv[np.uint64(2 * CV) + k] = ccl
        cv[np.uint64(3 * CV) + k] = csl
        cv[np.uint64(4 * CV) + k] = _residual_sq(q1, q2, q3, r1, r2, r3)


@njit(cache=True, inline="always")
def _newton_step(L, l, r1, r2, r3, Z, cb, sb, cl, sl):
    """The Newton step of _newton at one pose, branch-free (for the SIMD loops): squared legs
    (q1, q2, q3) there, whether _solve3 takes its regular branch, and that branch's step
    (d0, d1, d2), bit for bit."""
    q1, q2, q3 = _legs_sq(L, l, Z, cb, sb, cl, sl)
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = _legs_sq_jac(L, l, Z, cb, sb, cl, sl)
    regular, d0, d1, d2 = _solve3_regular(a00, a01, a02, a10, a11, a12, a20, a21, a22,
                                          q1 - r1 * r1, q2 - r2 * r2, q3 - r3 * r3)
    return q1, q2, q3, regular, d0, d1, d2


@njit(cache=True, error_model="numpy")
def _newton_first(L, l, r1, r2, r3, jx, jc, jr, jdone, nj, step_tol):
    """The first step of _newton for the jobs q < nj (start (Z, beta, lambda) in jx[:, q], cos
    and sin in jc[:, q]), when that step ends the iteration: jdone[q] = True and jx[:, q],
    jr[q] bit for bit what _newton returns then (angles not yet wrapped; patience plays no
    part in a first step).  jdone[q] = False where _newton would go on, or would take a path
    left out here (a (near) singular Jacobian, a non-finite or limited step): the caller then
    runs _newton.  jdone: 1.0 (done) or 0.0.  Branch-free, so that the loop over the jobs
    vectorises (call with max_iter >= 1 only)."""
    zs = step_tol * max(L, 1.0)
    as_ = step_tol * 10.0
    rtol = 1e-12 * max(L, 1.0)
    for q in range(np.uint64(nj)):
        Z = jx[q]
        b = jx[np.uint64(12) + q]
        lam = jx[np.uint64(24) + q]
        cb = jc[q]
        sb = jc[np.uint64(12) + q]
        cl = jc[np.uint64(24) + q]
        sl = jc[np.uint64(36) + q]
        q1, q2, q3, regular, d0, d1, d2 = _newton_step(L, l, r1, r2, r3, Z, cb, sb, cl, sl)
        finite = (abs(d0) < np.inf) & (abs(d1) < np.inf) & (abs(d2) < np.inf)
        unlimited = not (max(abs(d0) / (0.5 * L), max(abs(d1), abs(d2)) / 0.5) > 1.0)
        tiny = (abs(d0) <= zs) & (max(abs(d1), abs(d2)) <= as_)
        size = max(abs(d0) / L, max(abs(d1), abs(d2)))
        # the step (the Taylor branch of _rotate: a step that can end the iteration is tiny)
        Zn = Z - d0
        bn = b - d1
        ln = lam - d2
        cbn, sbn = _rotate_small(cb, sb, d1)
        cln, sln = _rotate_small(cl, sl, d2)
        n1, n2, n3 = _legs_sq(L, l, Zn, cbn, sbn, cln, sln)
        res = _residual_sq(q1 if tiny else n1, q2 if tiny else n2, q3 if tiny else n3, r1, r2, r3)
        jdone[q] = 1.0 if (regular & finite & unlimited & (tiny | ((size <= 1e-9) & (res <= rtol)))) else 0.0
        jx[q] = Z if tiny else Zn
        jx[np.uint64(12) + q] = b if tiny else bn
        jx[np.uint64(24) + q] = lam if tiny else ln
        jr[q] = res


@njit(cache=True)
def _angle_gap(d):
    """|wrap(d)| (module_fk._wrap), without the modulo when |d| <= pi already."""
    return abs(d) if abs(d) <= PI else abs(_wrap(d))


@njit(cache=True)
def _pose_distance(a0, a1, a2, b0, b1, b2, L):
    """module_fk._pose_distance: max(|dZ|/L, wrapped angle differences)."""
    dz = abs((a0 - b0) / L)
    da = max(_angle_gap(a1 - b1), _angle_gap(a2 - b2))
    return max(dz, da)


@njit(cache=True, error_model="numpy")
def _z_from_w(wr, wi, L, Zr, Zi):
    """Z = +/- sqrt(w) L of the 12 roots w: Z_i into (Zr[i], Zi[i]), -Z_i into slot i + 12,
    real parts below 1e-300 set to +0.  The principal square root (as cmath.sqrt, including
    the sign of zero imaginary parts) by the cancellation-free half-angle formulas, t =
    sqrt((r + |a|) / 2), then (t, b / 2t) for a >= 0 and (|b| / 2t, t sign b) otherwise; the
    branches are selections, so that the loop vectorises."""
    for i in range(np.uint64(12)):
        a = wr[i]
        b = wi[i]
        r = math.sqrt(a * a + b * b)
        t = math.sqrt(0.5 * (r + abs(a)))
        up = a >= 0.0
        v = (b if up else abs(b)) / (2.0 * t)
        zr = t if up else v
        zi = v if up else math.copysign(t, b)
        zero = r == 0.0
        zr = (0.0 if zero else zr) * L
        zi = (b if zero else zi) * L
        flush = abs(zr) < 1e-300
        Zr[i] = 0.0 if flush else zr
        Zi[i] = zi
        Zr[np.uint64(12) + i] = 0.0 if flush else -zr
        Zi[np.uint64(12) + i] = -zi


@njit(cache=True)
def _root_after(v, u, nonreal, Zr, Zi):
    """True when root v sorts after root u: key (non-real, real part, imaginary part)."""
    if nonreal[v] != nonreal[u]:
        return nonreal[v]
    if Zr[v] != Zr[u]:
        return Zr[v] > Zr[u]
    return Zi[v] > Zi[u]


@njit(cache=True)
def _modes_from_w(L, l, r1, r2, r3, wr, wi, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter,
                  roots, poses, valid, resid, wk, wki, wkb, cw, ci):
    """Everything of module_fk_all after the roots in w, for one module."""
    # Z = +/- sqrt(w) L, slot u and u + 12 are mirrors
    Zr = wk[64:88]
    Zi = wk[88:112]
    _z_from_w(wr, wi, L, Zr, Zi)
    # sort by (non-real, real, imag) as module_fk._sort_roots
    nonreal = wkb[0:24]
    L2 = L * L
    for u in range(24):
        nonreal[u] = Zi[u] * Zi[u] > 1e-12 * max(Zr[u] * Zr[u] + Zi[u] * Zi[u], L2)
    # sort the 12 roots +z, their mirrors -z are then sorted in the reverse order (negation
    # reverses the (real, imag) order); merge the two within the (non-real) key
    A = wki[48:60]
    for u in range(12):
        A[u] = u
    for a in range(1, 12):
        u = A[a]
        b = a - 1
        while b >= 0 and _root_after(A[b], u, nonreal, Zr, Zi):
            A[b + 1] = A[b]
            b -= 1
        A[b + 1] = u
    nrl = 0  # the real-group entries of A come first
    while nrl < 12 and not nonreal[A[nrl]]:
        nrl += 1
    B = wki[108:120]
    for q in range(nrl):
        B[q] = A[nrl - 1 - q] + 12
    for q in range(nrl, 12):
        B[q] = A[11 - (q - nrl)] + 12
    order = wki[0:24]
    ia = 0
    ib = 0
    for q in range(24):
        if ib >= 12:
            order[q] = A[ia]
            ia += 1
        elif ia >= 12:
            order[q] = B[ib]
            ib += 1
        elif _root_after(A[ia], B[ib], nonreal, Zr, Zi):
            order[q] = B[ib]
            ib += 1
        else:
            order[q] = A[ia]
            ia += 1
    pos = wki[24:48]
    for s in range(24):
        pos[order[s]] = s
        roots[s] = complex(Zr[order[s]], Zi[order[s]])
    near = wkb[24:48]
    loose = wkb[60:84]
    it2 = imag_tol * imag_tol
    lt2 = max(it2, loose_imag_tol * loose_imag_tol)
    for s in range(24):
        zr_, zi_ = roots[s].real, roots[s].imag
        a2 = max(zr_ * zr_ + zi_ * zi_, L2)
        near[s] = zi_ * zi_ <= it2 * a2
        # a cluster of real roots may come out of the root finder as complex pairs with
        # |Im Z| above imag_tol: those (one of each pair) are tried too, a failure is no alarm
        loose[s] = (not near[s]) & (zi_ >= 0.0) & (zi_ * zi_ <= lt2 * a2)
    for s in range(24):
        valid[s] = False
        resid[s] = np.nan
        for k in range(3):
            poses[s, k] = np.nan
    x = wk[30:33]
    cs = wk[33:37]
    J = wk[37:46]
    f = wk[46:49]
    dx = wk[49:52]
    failed = False
    # one polish job per tried root; the two roots of a conjugate pair have the same real
    # part, hence the same candidates and the same polish: the second one shares the first
    # one's job (bit for bit the same result)
    jZ = wk[160:172]
    jc = wk[172:220]  # rows of 12: cos beta, sin beta, cos lambda, sin lambda
    jx = wk[220:256]  # rows of 12: Z, beta, lambda
    jr = wk[256:268]
    jnear = wkb[108:120]
    jobof = wki[120:132]
    nj = 0
    for i in range(12):
        jobof[i] = -1
        s = pos[i]
        if not (near[s] or loose[s]):
            continue
        for q in range(nj):
            if jZ[q] == roots[s].real and jnear[q] == near[s]:
                jobof[i] = q
                break
        if jobof[i] < 0:
            jZ[nj] = roots[s].real
            jnear[nj] = near[s]
            jobof[i] = nj
            nj += 1
    # the jobs stage by stage (short independent iterations, which the processor overlaps):
    # the best of the six closed-form candidates, its angles, the first Newton step
    cz = wk[WK_CZ:WK_CZ + CV]
    cv = wk[WK_CV:WK_CV + 5 * CV]
    for q in range(nj):
        _job_candidates(L, l, r1, r2, r3, jZ[q], q, cz, cv)
    _candidate_residuals(L, l, r1, r2, r3, cz, cv, 6 * nj)
    for q in range(nj):
        # the candidate with the smallest residual (the first of equals; the first one if
        # every residual is NaN), as module_fk_all
        best = 6 * q
        bres = np.inf
        for k in range(6 * q, 6 * q + 6):
            if cv[4 * CV + k] < bres:
                bres = cv[4 * CV + k]
                best = k
        for i in range(4):
            jc[i * 12 + q] = cv[i * CV + best]
    for q in range(nj):
        jx[12 + q] = math.atan2(jc[12 + q], jc[q])
        jx[24 + q] = math.atan2(jc[36 + q], jc[24 + q])
    jdone = wk[268:280]
    for q in range(nj):
        jx[q] = jZ[q]
        jdone[q] = 0.0
    if max_iter >= 1:
        _newton_first(L, l, r1, r2, r3, jx, jc, jr, jdone, nj, 1e-15)
    for q in range(nj):
        if jdone[q] != 0.0:
            jx[12 + q] = _wrap_in_range(jx[12 + q])
            jx[24 + q] = _wrap_in_range(jx[24 + q])
            continue
        # the mirror root's polish is exactly the mirror of this one (the leg equations,
        # the candidates and the Newton steps are odd-symmetric in (Z, beta, lambda)).
        # Always at least one step: a tiny leg residual is no tiny pose error near a
        # singularity (tests/test_module_fk.py, round trip)
        x[0] = jZ[q]
        x[1] = math.atan2(jc[12 + q], jc[q])
        x[2] = math.atan2(jc[36 + q], jc[24 + q])
        for k in range(4):
            cs[k] = jc[k * 12 + q]
        jr[q] = _newton(L, l, r1, r2, r3, x, cs, max_iter, 1e-15, J, f, dx, 0 if jnear[q] else PATIENCE)
        jx[q] = x[0]
        jx[12 + q] = x[1]
        jx[24 + q] = x[2]
    for i in range(12):
        q = jobof[i]
        if q < 0:
            continue
        s = pos[i]
        sm = pos[i + 12]
        x0, x1, x2, rx = jx[q], jx[12 + q], jx[24 + q], jr[q]
        # a loose root's mode counts only near the root (module_fk_all, loose_reach)
        if rx <= tol and (near[s] or abs(x0 - roots[s].real) <= loose_reach * abs(roots[s].imag)):
            valid[s] = True
            resid[s] = rx
            poses[s, 0] = x0
            poses[s, 1] = x1
            poses[s, 2] = x2
            m1 = _wrap_in_range(-x1)
            m2 = _wrap_in_range(-x2)
            rm = rx
            if m1 != -x1 or m2 != -x2:
                rm = _residual(L, l, r1, r2, r3, -x0, m1, m2)
            if rm <= tol:
                valid[sm] = True
                resid[sm] = rm
                poses[sm, 0] = -x0
                poses[sm, 1] = m1
                poses[sm, 2] = m2
            else:
                failed = True
        elif near[s]:
            failed = True
    # careful path triggers (module_fk_all): a near-real root that did not polish, two slots
    # holding the same mode, two tried roots close together unless both are near-real and
    # polished (to different modes).  The w-roots involved are "suspect": the careful path
    # polishes all six candidates of each of them.
    suspect = wkb[48:60]
    for i in range(12):
        suspect[i] = near[pos[i]] & (not (valid[pos[i]] & valid[pos[i + 12]]))
    tried = wkb[84:108]  # the roots whose candidates are tried: near-real and loose (+ mirrors)
    for s in range(24):
        tried[s] = near[s] | loose[s] | loose[pos[(order[s] + 12) % 24]]
    careful = failed
    iv = wki[60:84]
    inr = wki[84:108]
    nv = 0
    nnr = 0
    for s in range(24):  # the lists without branches (an entry past the end is overwritten)
        iv[nv] = s
        nv += 1 if valid[s] else 0
        inr[nnr] = s
        nnr += 1 if tried[s] else 0
    lim2 = (1e3 * dedupe_tol * L) ** 2
    for a in range(nv):
        s = iv[a]
        for b in range(a + 1, nv):
            t = iv[b]
            if (poses[s, 0] - poses[t, 0]) ** 2 < lim2:
                if _pose_distance(poses[s, 0], poses[s, 1], poses[s, 2],
                                  poses[t, 0], poses[t, 1], poses[t, 2], L) < 1e3 * dedupe_tol:
                    careful = True
                    # a loose try that met a near-real root's mode: only the loose root is
                    # suspect (the near-real one has polished)
                    if near[s] or not near[t]:
                        suspect[order[t] % 12] = True
                    if near[t] or not near[s]:
                        suspect[order[s] % 12] = True
    cl2 = (1e-3 * L) ** 2
    for a in range(nnr):
        s = inr[a]
        for b in range(a + 1, nnr):
            t = inr[b]
            dr = roots[s].real - roots[t].real
            di = roots[s].imag - roots[t].imag
            # two close near-real roots that both polished, to different modes (no dup above),
            # have given what a double root can give; anything else is suspect
            if dr * dr + di * di < cl2 and not (near[s] and near[t] and valid[s] and valid[t]):
                careful = True
                suspect[order[s] % 12] = True
                suspect[order[t] % 12] = True
    if careful:
        _careful(L, l, r1, r2, r3, roots, pos, order, tried, suspect, tol, dedupe_tol, max_iter,
                 poses, valid, resid, cw, ci)


#: careful-path workspace sizes (_careful): up to 24 + 12 * 12 candidate poses
_NC_MAX = 24 + 12 * 12
CAREFUL_FLOATS = 8 * _NC_MAX + 64 + 6 * CV
CAREFUL_INTS = 2 * _NC_MAX + 24


@njit(cache=True)
def _careful(L, l, r1, r2, r3, roots, pos, order, near, suspect, tol, dedupe_tol, max_iter,
             poses, valid, resid, cw, ci):
    """module_fk._careful_modes + _assign_slots: every candidate of every suspect near-real
    root (and its mirror) is polished, joined with the modes already polished from the other
    roots, those within tol are kept, duplicates removed (best residual first), and each mode
    gets the free root slot nearest its Z.  cw (CAREFUL_FLOATS,), ci (CAREFUL_INTS,): work."""
    nsus = 0
    for i in range(12):
        if suspect[i] and near[pos[i]]:
            nsus += 1
    nc = 24 + 12 * nsus
    C = cw[0:3 * nc].reshape((nc, 3))
    R = cw[3 * _NC_MAX:3 * _NC_MAX + nc]
    modes = cw[4 * _NC_MAX:4 * _NC_MAX + 3 * nc].reshape((nc, 3))
    mres = cw[7 * _NC_MAX:7 * _NC_MAX + nc]
    o = 8 * _NC_MAX
    cz = cw[o + 64:o + 64 + CV]
    cv = cw[o + 64 + CV:o + 64 + 6 * CV]
    x = cw[o + 30:o + 33]
    cs = cw[o + 33:o + 37]
    J = cw[o + 37:o + 46]
    f = cw[o + 46:o + 49]
    dx = cw[o + 49:o + 52]
    rank = ci[0:nc]
    best = ci[_NC_MAX:_NC_MAX + nc]
    k = 0
    for s in range(24):
        if valid[s] and not suspect[order[s] % 12]:
            C[k, 0] = poses[s, 0]
            C[k, 1] = poses[s, 1]
            C[k, 2] = poses[s, 2]
            R[k] = resid[s]
            k += 1
    seen = ci[2 * _NC_MAX:2 * _NC_MAX + 12]
    nseen = 0
    for i in range(12):
        s = pos[i]
        if not (suspect[i] and near[s]):
            continue
        # a root with the real part of one done already (the other root of a conjugate
        # pair) would add the same candidates bit for bit, which the deduplication drops
        again = False
        for j in range(nseen):
            if roots[seen[j]].real == roots[s].real:
                again = True
                break
        if again:
            continue
        seen[nseen] = s
        nseen += 1
        _job_candidates(L, l, r1, r2, r3, roots[s].real, 0, cz, cv)
        _candidate_residuals(L, l, r1, r2, r3, cz, cv, 6)
        for c in range(6):
            x[0] = cz[c]
            x[1] = math.atan2(cv[CV + c], cv[c])
            x[2] = math.atan2(cv[3 * CV + c], cv[2 * CV + c])
            for j in range(4):
                cs[j] = cv[j * CV + c]
            rx = _newton(L, l, r1, r2, r3, x, cs, max_iter, 1e-15, J, f, dx, PATIENCE)
            C[k, 0] = x[0]
            C[k, 1] = x[1]
            C[k, 2] = x[2]
            R[k] = rx
            k += 1
            m1 = _wrap_in_range(-x[1])
            m2 = _wrap_in_range(-x[2])
            C[k, 0] = -x[0]
            C[k, 1] = m1
            C[k, 2] = m2
            R[k] = rx if (m1 == -x[1] and m2 == -x[2]) else _residual(L, l, r1, r2, r3, -x[0], m1, m2)
            k += 1
    nc = k
    # candidates by residual, stable (insertion sort: nc is a few dozen; NaN last)
    for q in range(nc):
        u = q
        b = q - 1
        while b >= 0 and (R[rank[b]] > R[u] or (R[rank[b]] != R[rank[b]] and R[u] == R[u])):
            rank[b + 1] = rank[b]
            b -= 1
        rank[b + 1] = u
    m = 0
    for q in range(nc):
        k = rank[q]
        if not (R[k] <= tol):
            continue
        new = True
        for j in range(m):
            if abs(C[k, 0] - modes[j, 0]) <= dedupe_tol * L and _pose_distance(
                    C[k, 0], C[k, 1], C[k, 2], modes[j, 0], modes[j, 1], modes[j, 2], L) <= dedupe_tol:
                new = False
                break
        if new:
            modes[m, 0] = C[k, 0]
            modes[m, 1] = C[k, 1]
            modes[m, 2] = C[k, 2]
            mres[m] = R[k]
            m += 1
    for s in range(24):
        valid[s] = False
        resid[s] = np.nan
        for j in range(3):
            poses[s, j] = np.nan
    # greedy: the (mode, slot) pair of smallest |root - Z| / L first, ties by mode then slot
    # (the order of module_fk._assign_slots' sorted tuples).  Each unplaced mode keeps its
    # nearest free slot (first in slot order among equals); the pair taken is the smallest
    # of those (first in mode order among equals), and the modes whose slot it took look again
    bd = R  # the candidates' residuals are no longer needed: nearest distances per mode
    for i in range(m):
        best[i] = -1
    placed = 0
    while placed < min(m, 24):
        bi = -1
        for i in range(m):
            if best[i] == -2:  # placed
                continue
            if best[i] == -1:
                bs = -1
                d = np.inf
                for s in range(24):
                    if not valid[s]:
                        ds = abs(roots[s] - modes[i, 0]) / L
                        if ds < d or bs < 0:
                            d = ds
                            bs = s
                best[i] = bs
                bd[i] = d
            if bi < 0 or bd[i] < bd[bi]:
                bi = i
        bs = best[bi]
        best[bi] = -2
        valid[bs] = True
        poses[bs, 0] = modes[bi, 0]
        poses[bs, 1] = modes[bi, 1]
        poses[bs, 2] = modes[bi, 2]
        resid[bs] = mres[bi]
        placed += 1
        for i in range(m):
            if best[i] == bs:
                best[i] = -1


@njit(cache=True)
def fk_all(L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter, roots, poses, valid, resid,
           status):
    """All modes of N modules: L, l (N,), legs (N, 3) -> outputs (N, 24[, 3]) and status (N,).

    The roots in w of up to LANES modules at a time come from the lane Aberth iteration
    (:mod:`shrm._kernels_roots`); a module leaves its lane when its roots are final (or
    failed, status ROOTS_FAILED, or still moving after MAX_SWEEPS sweeps) and the next
    module takes the lane."""
    n = L.shape[0]
    B = min(n, LANES)
    if B == 0:
        return
    S = np.zeros(ROWS * LANES)
    T = np.empty(T_ROWS * LANES)
    C = np.empty(B, np.complex128)
    lane_mod = np.empty(B, np.int64)
    sweeps = np.zeros(B, np.int64)
    a = np.empty(13)
    wr = np.empty(12)
    wi = np.empty(12)
    lg = np.empty(13)
    hull = np.empty(13, np.int64)
    wk = np.empty(WK_FLOATS)
    wki = np.empty(WK_INTS, np.int64)
    wkb = np.empty(WK_BOOLS, np.bool_)
    cw = np.empty(CAREFUL_FLOATS)
    ci = np.empty(CAREFUL_INTS, np.int64)
    wc = np.empty(4 * CHUNK)
    cb = np.empty(13 * CHUNK)  # coefficients of modules c0 .. c0 + CHUNK - 1
    c0 = -CHUNK
    for b in range(B):
        if b >= c0 + CHUNK:
            c0 = b
            _chunk_coeffs(L, l, legs, c0, min(CHUNK, n - c0), wc, cb)
        for i in range(13):
            a[i] = cb[i * CHUNK + b - c0]
        lane_load(S, b, a, lg, hull, wr, wi)
        lane_mod[b] = b
    nxt = B
    active = B
    while active > 0:
        lane_sweep(S, T, C, B)
        for b in range(B):
            m = lane_mod[b]
            if m < 0:
                continue
            sweeps[b] += 1
            fin = lane_finished(S, b)
            if not fin and sweeps[b] < MAX_SWEEPS:
                continue
            if fin and S[R_FAIL * LANES + b] == 0.0:
                for i in range(12):
                    wr[i] = S[(R_ZR + i) * LANES + b]
                    wi[i] = S[(R_ZI + i) * LANES + b]
                _conjugate_pairs(wr, wi, wkb[0:12])
                status[m] = OK
                _modes_from_w(L[m], l[m], legs[m, 0], legs[m, 1], legs[m, 2], wr, wi, tol, imag_tol,
                              loose_imag_tol, loose_reach, dedupe_tol, max_iter, roots[m], poses[m], valid[m],
                              resid[m],
                              wk, wki, wkb, cw, ci)
            else:
                status[m] = ROOTS_FAILED
            if nxt < n:
                if nxt >= c0 + CHUNK:
                    c0 = nxt
                    _chunk_coeffs(L, l, legs, c0, min(CHUNK, n - c0), wc, cb)
                for i in range(13):
                    a[i] = cb[i * CHUNK + nxt - c0]
                lane_load(S, b, a, lg, hull, wr, wi)
                lane_mod[b] = nxt
                sweeps[b] = 0
                nxt += 1
            else:  # no module left: the lane idles (all its roots are final, nothing moves)
                lane_mod[b] = -1
                for k in range(12):
                    S[(R_DONE + k) * LANES + b] = 1.0
                active -= 1


@njit(cache=True)
def fk_all_from_w(L, l, legs, W, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter, roots, poses, valid,
                  resid):
    """As fk_all, with the roots in w given (W (N, 12) complex), for the modules whose Aberth
    iteration did not converge (their roots then come from numpy's companion eigenvalues)."""
    wr = np.empty(12)
    wi = np.empty(12)
    wk = np.empty(WK_FLOATS)
    wki = np.empty(WK_INTS, np.int64)
    wkb = np.empty(WK_BOOLS, np.bool_)
    cw = np.empty(CAREFUL_FLOATS)
    ci = np.empty(CAREFUL_INTS, np.int64)
    for m in range(L.shape[0]):
        for i in range(12):
            wr[i] = W[m, i].real
            wi[i] = W[m, i].imag
        _modes_from_w(L[m], l[m], legs[m, 0], legs[m, 1], legs[m, 2], wr, wi, tol, imag_tol, loose_imag_tol,
                      loose_reach, dedupe_tol, max_iter, roots[m], poses[m], valid[m], resid[m], wk, wki, wkb, cw, ci)


@njit(cache=True)
def coefficients(L, l, legs, out):
    """Coefficients (N, 13) of N modules, as fk_all computes them (for the tests)."""
    wc = np.empty(4 * CHUNK)
    cb = np.empty(13 * CHUNK)
    for m0 in range(0, L.shape[0], CHUNK):
        n = min(CHUNK, L.shape[0] - m0)
        _chunk_coeffs(L, l, legs, m0, n, wc, cb)
        for j in range(n):
            for i in range(13):
                out[m0 + j, i] = cb[i * CHUNK + j]


# ----------------------------------------------------------------------------- tracking
@njit(cache=True)
def _sigma_min3(J):
    """Smallest singular value of a 3x3 matrix (9 entries, row-major).

    sigma_min**2 is the smallest root of det(lambda I - J^T J) = lambda**3 - t lambda**2 +
    m lambda - det(J)**2, with t = |J|_F**2 and m the sum of the squared 2x2 minors of J
    (Cauchy-Binet); the cubic is concave and increasing on [0, lambda_min], so Newton from 0
    climbs to it monotonically.  All three invariants come from J itself, so a small
    sigma_min keeps its absolute accuracy eps |J| (no squaring of the condition number)."""
    a, b, c, d, e, f, g, h, i = J[0], J[1], J[2], J[3], J[4], J[5], J[6], J[7], J[8]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    t = a * a + b * b + c * c + d * d + e * e + f * f + g * g + h * h + i * i
    m = ((a * e - b * d) ** 2 + (a * f - c * d) ** 2 + (b * f - c * e) ** 2
         + (a * h - b * g) ** 2 + (a * i - c * g) ** 2 + (b * i - c * h) ** 2
         + (d * h - e * g) ** 2 + (d * i - f * g) ** 2 + (e * i - f * h) ** 2)
    if not (np.isfinite(det) and np.isfinite(t) and np.isfinite(m)):
        return np.nan
    d2 = det * det
    if d2 == 0.0:
        return 0.0
    lam = d2 / m  # the first Newton iterate from 0; a lower bound of lambda_min
    for _ in range(200):
        q = ((lam - t) * lam + m) * lam - d2
        dq = (3.0 * lam - 2.0 * t) * lam + m
        if q >= 0.0 or dq <= 0.0:
            break
        step = -q / dq
        lam += step
        if step <= 1e-16 * lam:
            break
    return math.sqrt(lam)


#: modules side by side in fk_track's Newton iteration, and the rows of its lane state
TRACK_LANES = 32
_TZ, _TB, _TL, _TCB, _TSB, _TCL, _TSL, _TPREV, _TACT, _TFB, _TQ1, _TQ2, _TQ3, _TR1, _TR2, _TR3, _TLL, _TSC = range(18)
TRACK_ROWS = 18


@njit(cache=True, error_model="numpy")
def _track_iteration(T, nb, last):
    """One iteration of _newton (patience 0, step_tol 1e-15) on the active lanes 0 .. nb - 1 of
    the tracking state T (TRACK_ROWS * TRACK_LANES,), branch-free so that it vectorises, with
    _newton's operations in _newton's order (so each lane gives _newton's bits).  A lane stops
    (active 0) where _newton stops, its squared legs (rows _TQ*) those of the pose it
    returns; where _newton would take a path left out here (a (near) singular Jacobian, a
    step of 1e-2 rad or more, which _newton follows with cos/sin), the lane stops with the
    fallback flag set, and the caller runs _newton.  ``last``: the iteration max_iter, where
    _newton only evaluates the legs."""
    W = np.uint64(TRACK_LANES)
    for b in range(np.uint64(nb)):
        act = T[np.uint64(_TACT) * W + b] != 0.0
        L = T[np.uint64(_TLL) * W + b]
        l = T[np.uint64(_TSC) * W + b]
        r1 = T[np.uint64(_TR1) * W + b]
        r2 = T[np.uint64(_TR2) * W + b]
        r3 = T[np.uint64(_TR3) * W + b]
        Z = T[np.uint64(_TZ) * W + b]
        bb = T[np.uint64(_TB) * W + b]
        lam = T[np.uint64(_TL) * W + b]
        cb = T[np.uint64(_TCB) * W + b]
        sb = T[np.uint64(_TSB) * W + b]
        cl = T[np.uint64(_TCL) * W + b]
        sl = T[np.uint64(_TSL) * W + b]
        prev = T[np.uint64(_TPREV) * W + b]
        q1, q2, q3, regular, d0, d1, d2 = _newton_step(L, l, r1, r2, r3, Z, cb, sb, cl, sl)
        d0 = d0 if abs(d0) < np.inf else 0.0
        d1 = d1 if abs(d1) < np.inf else 0.0
        d2 = d2 if abs(d2) < np.inf else 0.0
        lim = max(abs(d0) / (0.5 * L), max(abs(d1), abs(d2)) / 0.5)
        dv = lim if lim > 1.0 else 1.0
        d0 = d0 / dv
        d1 = d1 / dv
        d2 = d2 / dv
        tiny = (abs(d0) <= 1e-15 * max(L, 1.0)) & (max(abs(d1), abs(d2)) <= 1e-15 * 10.0)
        size = max(abs(d0) / L, max(abs(d1), abs(d2)))
        floor = (size <= 1e-11) & (size >= 0.25 * prev)
        trig = (abs(d1) >= 1e-2) | (abs(d2) >= 1e-2)
        Zn = Z - d0
        bn = bb - d1
        ln = lam - d2
        cbn, sbn = _rotate_small(cb, sb, d1)
        cln, sln = _rotate_small(cl, sl, d2)
        n1, n2, n3 = _legs_sq(L, l, Zn, cbn, sbn, cln, sln)
        rn = _residual_sq(n1, n2, n3, r1, r2, r3)
        fall = act & (not last) & (not regular)
        stop_here = act & (last | (regular & (tiny | floor)))  # stops before the step: q here
        moved = act & (not last) & regular & (not tiny) & (not floor)
        fall = fall | (moved & trig)
        moved = moved & (not trig)
        stop_new = moved & (size <= 1e-9) & (rn <= 1e-12 * max(L, 1.0))  # stops after it
        T[np.uint64(_TZ) * W + b] = Zn if moved else Z
        T[np.uint64(_TB) * W + b] = bn if moved else bb
        T[np.uint64(_TL) * W + b] = ln if moved else lam
        T[np.uint64(_TCB) * W + b] = cbn if moved else cb
        T[np.uint64(_TSB) * W + b] = sbn if moved else sb
        T[np.uint64(_TCL) * W + b] = cln if moved else cl
        T[np.uint64(_TSL) * W + b] = sln if moved else sl
        T[np.uint64(_TPREV) * W + b] = size if moved else prev
        T[np.uint64(_TQ1) * W + b] = n1 if stop_new else (q1 if stop_here else T[np.uint64(_TQ1) * W + b])
        T[np.uint64(_TQ2) * W + b] = n2 if stop_new else (q2 if stop_here else T[np.uint64(_TQ2) * W + b])
        T[np.uint64(_TQ3) * W + b] = n3 if stop_new else (q3 if stop_here else T[np.uint64(_TQ3) * W + b])
        T[np.uint64(_TFB) * W + b] = 1.0 if fall else T[np.uint64(_TFB) * W + b]
        T[np.uint64(_TACT) * W + b] = 1.0 if (moved & (not stop_new)) else 0.0


@njit(cache=True)
def fk_track(L, l, legs, start, tol, max_iter, max_step, sing_tol, poses, conv, resid, smin):
    """module_fk_track for N modules (flattened): _newton from the start pose, TRACK_LANES
    modules at a time in SIMD lanes (_track_iteration; the modules it leaves out run _newton
    itself), then sigma_min of the scaled leg Jacobian."""
    x = np.empty(3)
    cs = np.empty(4)
    J = np.empty(9)
    f = np.empty(3)
    dx = np.empty(3)
    Js = np.empty(9)
    W = TRACK_LANES
    T = np.zeros(TRACK_ROWS * W)
    n = L.shape[0]
    for m0 in range(0, n, W):
        nb = min(W, n - m0)
        for b in range(nb):
            m = m0 + b
            T[_TLL * W + b] = L[m]
            T[_TSC * W + b] = l[m]
            T[_TR1 * W + b] = legs[m, 0]
            T[_TR2 * W + b] = legs[m, 1]
            T[_TR3 * W + b] = legs[m, 2]
            T[_TZ * W + b] = start[m, 0]
            T[_TB * W + b] = start[m, 1]
            T[_TL * W + b] = start[m, 2]
            T[_TCB * W + b] = math.cos(start[m, 1])
            T[_TSB * W + b] = math.sin(start[m, 1])
            T[_TCL * W + b] = math.cos(start[m, 2])
            T[_TSL * W + b] = math.sin(start[m, 2])
            T[_TPREV * W + b] = np.inf
            T[_TACT * W + b] = 1.0
            T[_TFB * W + b] = 0.0
            T[_TQ1 * W + b] = 0.0  # _newton's q before any evaluation (max_iter < 0)
            T[_TQ2 * W + b] = 0.0
            T[_TQ3 * W + b] = 0.0
        for it in range(max_iter + 1):
            _track_iteration(T, nb, it == max_iter)
            active = False
            for b in range(nb):
                if T[_TACT * W + b] != 0.0:
                    active = True
                    break
            if not active:
                break
        for b in range(nb):
            m = m0 + b
            Lm, lm = L[m], l[m]
            r1, r2, r3 = legs[m, 0], legs[m, 1], legs[m, 2]
            x_ok = np.isfinite(start[m, 0]) and np.isfinite(start[m, 1]) and np.isfinite(start[m, 2])
            if T[_TFB * W + b] != 0.0:
                x[0] = start[m, 0]
                x[1] = start[m, 1]
                x[2] = start[m, 2]
                cs[0], cs[1], cs[2], cs[3] = math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])
                res = _newton(Lm, lm, r1, r2, r3, x, cs, max_iter, 1e-15, J, f, dx)
            else:
                x[0] = T[_TZ * W + b]
                x[1] = _wrap_in_range(T[_TB * W + b])
                x[2] = _wrap_in_range(T[_TL * W + b])
                cs[0], cs[1], cs[2], cs[3] = T[_TCB * W + b], T[_TSB * W + b], T[_TCL * W + b], T[_TSL * W + b]
                res = _residual_sq(T[_TQ1 * W + b], T[_TQ2 * W + b], T[_TQ3 * W + b], r1, r2, r3)
            # leg Jacobian d r / d pose at the result, columns scaled by (1, 1/L, 1/L)
            Z = x[0]
            cb, sb, cl, sl = cs[0], cs[1], cs[2], cs[3]
            q1, q2, q3 = _legs_sq(Lm, lm, Z, cb, sb, cl, sl)
            _legs_sq_jacobian(Lm, lm, Z, cb, sb, cl, sl, Js)
            iL = 1.0 / Lm
            for j, q in enumerate((q1, q2, q3)):
                ir = 0.5 / math.sqrt(max(q, 0.0))  # d r_j = d(r_j**2) / (2 r_j)
                Js[3 * j] = Js[3 * j] * ir
                Js[3 * j + 1] = Js[3 * j + 1] * ir * iL
                Js[3 * j + 2] = Js[3 * j + 2] * ir * iL
            sm = _sigma_min3(Js)
            jump = _pose_distance(x[0], x[1], x[2], start[m, 0], start[m, 1], start[m, 2], Lm) > max_step
            fin = np.isfinite(x[0]) and np.isfinite(x[1]) and np.isfinite(x[2])
            poses[m, 0] = x[0]
            poses[m, 1] = x[1]
            poses[m, 2] = x[2]
            resid[m] = res
            smin[m] = sm
            conv[m] = x_ok and fin and (res <= tol) and (sm >= sing_tol) and not jump


# ----------------------------------------------------------------------------- Jacobians
@njit(cache=True)
def _module_jacobian(L, l, Z, b, lam, J):
    """velocity.module_jacobian for one module into J (6, 6)."""
    cb, sb, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
    # R = Rx(b) Ry(lam)
    R00, R01, R02 = cl, 0.0, sl
    R10, R11, R12 = sb * sl, cb, -sb * cl
    R20, R21, R22 = -cb * sl, sb, cb * cl
    for i in range(6):
        for j in range(6):
            J[i, j] = 0.0
    h = SQRT3 / 2
    for j in range(3):
        if j == 0:
            ux, uy = h, -0.5
        elif j == 1:
            ux, uy = 0.0, 1.0
        else:
            ux, uy = -h, -0.5
        px, py = l * ux, l * uy
        ex = R00 * px + R01 * py
        ey = R10 * px + R11 * py
        ez = R20 * px + R21 * py
        dxv = ex - L * ux
        dyv = ey - L * uy
        dzv = ez + Z
        nr = math.sqrt(dxv * dxv + dyv * dyv + dzv * dzv)
        dxv /= nr
        dyv /= nr
        dzv /= nr
        J[j, 0] = dxv
        J[j, 1] = dyv
        J[j, 2] = dzv
        J[j, 3] = ey * dzv - ez * dyv
        J[j, 4] = ez * dxv - ex * dzv
        J[j, 5] = ex * dyv - ey * dxv
        if j == 1:
            # RPS constraint force along X through B_2: [X, e_2 x X]
            J[5, 0] = 1.0
            J[5, 3] = 0.0
            J[5, 4] = ez
            J[5, 5] = -ey
    J[3, 0] = 1.0
    J[4, 1] = 1.0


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
    for _ in range(60):
        for j in range(n):
            s2 = 0.0
            for i in range(n):
                s2 += W[i, j] * W[i, j]
            d[j] = s2
        rot = False
        for pq in range(P.shape[0]):
            p = P[pq, 0]
            q = P[pq, 1]
            if True:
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
def jacobians(L, l, poses, J):
    """Module Jacobians of N modules: L, l (N,), poses (N, 3) -> J (N, 6, 6)."""
    for m in range(L.shape[0]):
        _module_jacobian(L[m], l[m], poses[m, 0], poses[m, 1], poses[m, 2], J[m])


@njit(cache=True)
def conds(J, out):
    """2-norm condition numbers of N square matrices J (N, k, k)."""
    W = np.empty((J.shape[1], J.shape[2]))
    d = np.empty(J.shape[2])
    P = _pair_order(J.shape[2])
    for m in range(J.shape[0]):
        out[m] = _cond_jacobi(J[m], W, d, P)


# ----------------------------------------------------------------------------- arm frames
@njit(cache=True)
def arm_frames(poses, ctw, stw, B, P):
    """arm.arm_fk for A arms of n modules: poses (A, n, 3), twist rotations Rz(angle_k) as
    cos/sin (n,) -> base2world B and platform2world P (A, n, 4, 4), by the sequential
    product P_k = P_(k-1) Rz(angle_k) M_k (Eqs. 19-21)."""
    A = poses.shape[0]
    n = poses.shape[1]
    for a in range(A):
        # running platform frame: rotation Q (3x3) and origin t
        Q00, Q01, Q02 = 1.0, 0.0, 0.0
        Q10, Q11, Q12 = 0.0, 1.0, 0.0
        Q20, Q21, Q22 = 0.0, 0.0, 1.0
        t0, t1, t2 = 0.0, 0.0, 0.0
        for k in range(n):
            c, s = ctw[k], stw[k]
            # base frame: Q Rz
            G00 = Q00 * c + Q01 * s
            G01 = -Q00 * s + Q01 * c
            G10 = Q10 * c + Q11 * s
            G11 = -Q10 * s + Q11 * c
            G20 = Q20 * c + Q21 * s
            G21 = -Q20 * s + Q21 * c
            G02, G12, G22 = Q02, Q12, Q22
            Bk = B[a, k]
            Bk[0, 0], Bk[0, 1], Bk[0, 2], Bk[0, 3] = G00, G01, G02, t0
            Bk[1, 0], Bk[1, 1], Bk[1, 2], Bk[1, 3] = G10, G11, G12, t1
            Bk[2, 0], Bk[2, 1], Bk[2, 2], Bk[2, 3] = G20, G21, G22, t2
            Bk[3, 0], Bk[3, 1], Bk[3, 2], Bk[3, 3] = 0.0, 0.0, 0.0, 1.0
            Z, b, lam = poses[a, k, 0], poses[a, k, 1], poses[a, k, 2]
            cb, sb, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
            R00, R01, R02 = cl, 0.0, sl
            R10, R11, R12 = sb * sl, cb, -sb * cl
            R20, R21, R22 = -cb * sl, sb, cb * cl
            t0 = t0 + G02 * Z
            t1 = t1 + G12 * Z
            t2 = t2 + G22 * Z
            Q00 = G00 * R00 + G01 * R10 + G02 * R20
            Q01 = G00 * R01 + G01 * R11 + G02 * R21
            Q02 = G00 * R02 + G01 * R12 + G02 * R22
            Q10 = G10 * R00 + G11 * R10 + G12 * R20
            Q11 = G10 * R01 + G11 * R11 + G12 * R21
            Q12 = G10 * R02 + G11 * R12 + G12 * R22
            Q20 = G20 * R00 + G21 * R10 + G22 * R20
            Q21 = G20 * R01 + G21 * R11 + G22 * R21
            Q22 = G20 * R02 + G21 * R12 + G22 * R22
            Pk = P[a, k]
            Pk[0, 0], Pk[0, 1], Pk[0, 2], Pk[0, 3] = Q00, Q01, Q02, t0
            Pk[1, 0], Pk[1, 1], Pk[1, 2], Pk[1, 3] = Q10, Q11, Q12, t1
            Pk[2, 0], Pk[2, 1], Pk[2, 2], Pk[2, 3] = Q20, Q21, Q22, t2
            Pk[3, 0], Pk[3, 1], Pk[3, 2], Pk[3, 3] = 0.0, 0.0, 0.0, 1.0


# ----------------------------------------------------------------------------- small solves
@njit(cache=True)
def solve_small(A, B, X):
    """X = A^-1 B for N small systems: A (N, k, k), B (N, k, r) -> X (N, k, r), by Gaussian
    elimination with partial pivoting (as LAPACK's gesv).  Returns False when a pivot is
    exactly zero (the caller then lets numpy raise its LinAlgError)."""
    k = A.shape[1]
    r = B.shape[2]
    M = np.empty((k, k))
    for m in range(A.shape[0]):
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
