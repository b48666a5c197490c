"""Compiled (numba) roots of the degree-12 polynomial in w = (Z/L)**2, many modules at once.

The Aberth-Ehrlich iteration (Gauss-Seidel form: root k of a module is corrected with the
latest values of its other roots) runs on ``B`` modules side by side, one module per *lane*:
the state of the lanes is a flat array of ROWS rows of LANES (coefficients, roots, flags), and
the correction of root k is four loops over the lanes that the compiler turns into SIMD
instructions (this is what makes :func:`.fk_all.fk_all` fast; docs/performance.md).
A lane whose module has converged is refilled with the next module at the end of a sweep,
so no lane waits for the slowest module of a group.

Each lane computes exactly what a single module computed alone would (the same IEEE
operations, no fast-math contraction, no reduction across lanes), so a batch call gives the
same bits as a loop of single calls (tests/test_batch_api.py).

A root is final when |p(z)| <= 8 eps sum_i |a_i| |z|**i (it cannot be improved in double
precision) or when its Aberth correction is below 1e-7 |z| (the iteration converges
cubically near simple roots, so the corrected value is then exact to rounding).
"""
import math

import numpy as np
from numba import njit

from ..tolerances import ABERTH_FINAL_STEP2, ABERTH_RESIDUAL_FACTOR
from .workspace import Layout

EPS = 2.220446049250313e-16
TWO_PI = 2.0 * math.pi

#: rows of the lane state S (ROWS * LANES,): coefficients a_0..a_12, derivative coefficients
#: (i + 1) a_(i+1), |a_i|, real and imaginary parts of the 12 roots, done flags (1.0 when
#: the root is final), failure flag (1.0 when an iterate became non-finite)
_S = Layout()
R_A, _ = _S.slot(13)     # a_0 .. a_12
R_DA, _ = _S.slot(12)    # (i + 1) a_(i+1), i = 0 .. 11
R_ABS, _ = _S.slot(13)   # |a_i|
R_ZR, _ = _S.slot(12)    # Re of the 12 roots
R_ZI, _ = _S.slot(12)    # Im of the 12 roots
R_DONE, _ = _S.slot(12)  # 1.0 when the root is final
R_FAIL, _ = _S.slot(1)   # 1.0 when an iterate became non-finite
ROWS = _S.size

#: modules side by side (a multiple of the SIMD width; 32 was the fastest of 16, 32, 64 in
#: benchmarks/run.py).  The lane state is flat, S[row * LANES + b]: constant offsets from one
#: base address, and unsigned indices in the lane loops (no negative-index wraparound, which
#: would make LLVM gather), are what let the loops vectorise without spilling row addresses
LANES = 32

#: rows of the work array T (T_ROWS * LANES,) of lane_corrections: p, p', the sum of
#: reciprocals, the final-root flag
_T = Layout()
T_PR, _ = _T.slot(1)     # Re p(z)
T_PI, _ = _T.slot(1)     # Im p(z)
T_DR, _ = _T.slot(1)     # Re p'(z)
T_DI, _ = _T.slot(1)     # Im p'(z)
T_SMALL, _ = _T.slot(1)  # 1.0 where |p(z)| is at the rounding level
T_SR, _ = _T.slot(1)     # Re of the sum of reciprocals
T_SI, _ = _T.slot(1)     # Im of the sum of reciprocals
T_ROWS = _T.size

#: final-root tests (module docstring; shrm.tolerances)
_SMALL2 = (ABERTH_RESIDUAL_FACTOR * EPS) ** 2
_EARLY2 = ABERTH_FINAL_STEP2

#: IEEE arithmetic, and division by zero gives inf (no Python exception, which would keep
#: the lane loop from becoming SIMD code); no fast-math flag, so no contraction either
_LANE = dict(cache=True, error_model="numpy")


def _unit_tables():
    """(cos, sin) of 2 pi j / m (m = 1..12, j < m) and of 2 pi i / 12 + 1 (i = 0..12)."""
    rot = np.zeros((13, 12, 2))
    for m in range(1, 13):
        for j in range(m):
            rot[m, j] = math.cos(TWO_PI * j / m), math.sin(TWO_PI * j / m)
    off = np.array([[math.cos(TWO_PI * i / 12 + 1.0), math.sin(TWO_PI * i / 12 + 1.0)] for i in range(13)])
    return rot, off


_ROT, _OFF = _unit_tables()



@njit(cache=True)
def _log_approx(x):
    """ln x for x > 0 to about 1e-2 (plenty for starting radii), without a library call:
    x = m 2**e with m in [1, 2), log2 m by a cubic through m = 1, 4/3, 5/3, 2."""
    m, e = math.frexp(x)  # x = m 2**e, m in [0.5, 1)
    m = 2.0 * m
    t = m - 1.0
    return 0.6931471805599453 * (e - 1 + t * (1.4201793 + t * (-0.5351603 + t * 0.1149810)))


@njit(cache=True)
def initial_guesses(a, zr, zi, lg, hull):
    """Aberth start for sum_i a_i w**i: circles whose radii come from the upper convex hull
    (Newton polygon) of (i, log|a_i|) (Bini 1996), the points of the circle of hull edge
    (i1, i2) at angles 2 pi j / (i2 - i1) + 2 pi i1 / 12 + 1 (none of them real)."""
    n = 12
    rot = _ROT
    off = _OFF
    for i in range(n + 1):
        lg[i] = _log_approx(abs(a[i])) if a[i] != 0.0 else -np.inf
    h = 0
    for i in range(n + 1):
        if lg[i] == -np.inf:
            continue
        while h >= 2:
            i1 = hull[h - 2]
            i2 = hull[h - 1]
            if (lg[i2] - lg[i1]) * (i - i1) <= (lg[i] - lg[i1]) * (i2 - i1):
                h -= 1
            else:
                break
        hull[h] = i
        h += 1
    k = 0
    for i in range(hull[0]):  # exact zero roots
        zr[k] = 0.0
        zi[k] = 0.0
        k += 1
    for s in range(h - 1):
        i1 = hull[s]
        i2 = hull[s + 1]
        m = i2 - i1
        r = math.exp((lg[i1] - lg[i2]) / m)
        oc = r * off[i1, 0]
        os_ = r * off[i1, 1]
        for j in range(m):
            zr[k] = oc * rot[m, j, 0] - os_ * rot[m, j, 1]
            zi[k] = oc * rot[m, j, 1] + os_ * rot[m, j, 0]
            k += 1


@njit(cache=True)
def lane_load(S, b, a, lg, hull, zr, zi):
    """Put the polynomial a (13,) into lane b of S, with its Aberth start."""
    initial_guesses(a, zr, zi, lg, hull)
    for i in range(13):
        S[(R_A + i) * LANES + b] = a[i]
        S[(R_ABS + i) * LANES + b] = abs(a[i])
    for i in range(12):
        S[(R_DA + i) * LANES + b] = (i + 1) * a[i + 1]
        S[(R_ZR + i) * LANES + b] = zr[i]
        S[(R_ZI + i) * LANES + b] = zi[i]
        S[(R_DONE + i) * LANES + b] = 0.0
    S[(R_FAIL) * LANES + b] = 0.0


@njit(**_LANE)
def _p_stage(S, T, k, B):
    """p(z_k) and the final-root test of the lanes (T rows 0, 1, 4).  The real polynomial is
    evaluated at the complex z by Knuth's recurrence (b_i = a_i + 2 Re z b_(i+1) - |z|**2
    b_(i+2)): p(z) = z b_1 + (a_0 + s b_2)."""
    for b in range(np.uint64(B)):
        x = S[np.uint64((R_ZR + k) * LANES) + b]
        y = S[np.uint64((R_ZI + k) * LANES) + b]
        r = 2.0 * x
        s = -(x * x + y * y)
        az = math.sqrt(-s)
        b2 = S[np.uint64((R_A + 12) * LANES) + b]
        b1 = S[np.uint64((R_A + 11) * LANES) + b] + r * b2
        e = S[np.uint64((R_ABS + 12) * LANES) + b] * az + S[np.uint64((R_ABS + 11) * LANES) + b]
        for i in range(10, 0, -1):
            t = S[np.uint64((R_A + i) * LANES) + b] + r * b1 + s * b2
            b2 = b1
            b1 = t
            e = e * az + S[np.uint64((R_ABS + i) * LANES) + b]
        e = e * az + S[np.uint64(R_ABS * LANES) + b]
        pr = x * b1 + S[np.uint64(R_A * LANES) + b] + s * b2
        pi = y * b1
        T[np.uint64(T_PR * LANES) + b] = pr
        T[np.uint64(T_PI * LANES) + b] = pi
        T[np.uint64(T_SMALL * LANES) + b] = 1.0 if pr * pr + pi * pi <= _SMALL2 * e * e else 0.0


@njit(**_LANE)
def _d_stage(S, T, k, B):
    """p'(z_k) of the lanes (T rows 2, 3): degree 11, p'(z) = c_0 - conj(z) c_1."""
    for b in range(np.uint64(B)):
        x = S[np.uint64((R_ZR + k) * LANES) + b]
        y = S[np.uint64((R_ZI + k) * LANES) + b]
        r = 2.0 * x
        s = -(x * x + y * y)
        c2 = S[np.uint64((R_DA + 11) * LANES) + b]
        c1 = S[np.uint64((R_DA + 10) * LANES) + b] + r * c2
        for i in range(10, 0, -1):
            t = S[np.uint64((R_DA + i - 1) * LANES) + b] + r * c1 + s * c2
            c2 = c1
            c1 = t
        T[np.uint64(T_DR * LANES) + b] = c1 - x * c2
        T[np.uint64(T_DI * LANES) + b] = y * c2


@njit(**_LANE)
def _s_stage(S, T, k, B):
    """sum_(j != k) 1 / (z_k - z_j) of the lanes (T rows 5, 6), one division per two roots
    (1/d_0 = d_1 / (d_0 d_1)); the j = k term is 0 / 1 (u = 0 exactly, d + 1)."""
    for b in range(np.uint64(B)):
        x = S[np.uint64((R_ZR + k) * LANES) + b]
        y = S[np.uint64((R_ZI + k) * LANES) + b]
        sr = 0.0
        si = 0.0
        for g in range(6):
            j = 2 * g
            u0r = x - S[np.uint64((R_ZR + j) * LANES) + b]
            u0i = y - S[np.uint64((R_ZI + j) * LANES) + b]
            u1r = x - S[np.uint64((R_ZR + j + 1) * LANES) + b]
            u1i = y - S[np.uint64((R_ZI + j + 1) * LANES) + b]
            d0 = (u0r * u0r + u0i * u0i) + (1.0 if k == j else 0.0)
            d1 = (u1r * u1r + u1i * u1i) + (1.0 if k == j + 1 else 0.0)
            inv = 1.0 / (d0 * d1)
            i0 = d1 * inv
            i1 = d0 * inv
            sr += u0r * i0 + u1r * i1
            si -= u0i * i0 + u1i * i1
        T[np.uint64(T_SR * LANES) + b] = sr
        T[np.uint64(T_SI * LANES) + b] = si


@njit(**_LANE)
def _c_stage(T, C, B):
    """The Aberth corrections c = p / (p' - p s) of the lanes, into C; 0 where p is at the
    rounding level."""
    for b in range(np.uint64(B)):
        pr = T[np.uint64(T_PR * LANES) + b]
        pi = T[np.uint64(T_PI * LANES) + b]
        sr = T[np.uint64(T_SR * LANES) + b]
        si = T[np.uint64(T_SI * LANES) + b]
        qr = T[np.uint64(T_DR * LANES) + b] - (pr * sr - pi * si)
        qi = T[np.uint64(T_DI * LANES) + b] - (pr * si + pi * sr)
        iq = 1.0 / (qr * qr + qi * qi)
        cr = (pr * qr + pi * qi) * iq
        ci = (pi * qr - pr * qi) * iq
        C[b] = complex(0.0, 0.0) if T[np.uint64(T_SMALL * LANES) + b] != 0.0 else complex(cr, ci)


@njit(cache=True)
def lane_corrections(S, T, C, k, B):
    """Aberth correction c = p / (p' - p sum_(j != k) 1 / (z_k - z_j)) of root k in each of
    the lanes 0..B-1 of S, into C (B,) complex; 0 where p(z_k) is at the rounding level.
    T (T_ROWS * LANES,): work.  Four loops over the lanes, each of which vectorises (one
    long loop body does too, but its latency then keeps iterations from overlapping)."""
    _p_stage(S, T, k, B)
    _d_stage(S, T, k, B)
    _s_stage(S, T, k, B)
    _c_stage(T, C, B)


@njit(**_LANE)
def _apply(C, zr, zi, done, fail, B):
    """lane_apply on the rows of one root (1-D views), branch-free so that it vectorises."""
    for b in range(B):
        dn = done[b]
        cr = C[b].real
        ci = C[b].imag
        x = zr[b]
        y = zi[b]
        nzr = x - cr
        nzi = y - ci
        finite = abs(nzr) < np.inf and abs(nzi) < np.inf
        upd = dn == 0.0 and finite
        zr[b] = nzr if upd else x
        zi[b] = nzi if upd else y
        fin = cr * cr + ci * ci <= _EARLY2 * (nzr * nzr + nzi * nzi)
        done[b] = 1.0 if (dn != 0.0 or fin or not finite) else 0.0
        fail[b] = 1.0 if (dn == 0.0 and not finite) else fail[b]


@njit(cache=True)
def _row(S, r):
    """Row r of the lane state (a view)."""
    return S[r * LANES:(r + 1) * LANES]


@njit(cache=True)
def lane_apply(S, C, k, B):
    """Apply the corrections C to root k of the lanes where it is not final; mark it final
    (module docstring), or the lane failed when the iterate would be non-finite (the root is
    then left as it was and marked final; the module's roots are not used)."""
    _apply(C, _row(S, R_ZR + k), _row(S, R_ZI + k), _row(S, R_DONE + k), _row(S, R_FAIL), B)


@njit(cache=True)
def lane_sweep(S, T, C, B):
    """One Gauss-Seidel sweep over the 12 roots of every lane."""
    for k in range(12):
        lane_corrections(S, T, C, k, B)
        lane_apply(S, C, k, B)


@njit(cache=True)
def lane_finished(S, b):
    """True when every root of lane b is final."""
    for k in range(12):
        if S[(R_DONE + k) * LANES + b] == 0.0:
            return False
    return True
