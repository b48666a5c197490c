"""Compiled (numba) roots of the degree-12 polynomial in w = (Z/L)**2, many modules at once.

The Aberth-Ehrlich iteration (Gauss-Seidel form: root k of a module is corrected with the
latest values of its other roots) runs on ``B`` modules side by side, one module per *lane*:
the state of the lanes is a (ROWS, B) array whose rows are coefficients, roots and flags, and
the correction of root k is one loop over the lanes that the compiler turns into SIMD
instructions (this is what makes :func:`shrm._kernels.fk_all` fast; docs/performance.md).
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

EPS = 2.220446049250313e-16
TWO_PI = 2.0 * math.pi

#: rows of the lane state S (ROWS, B): coefficients a_0..a_12, derivative coefficients
#: (i + 1) a_(i+1), |a_i|, real and imaginary parts of the 12 roots, done flags (1.0 when
#: the root is final), failure flag (1.0 when an iterate became non-finite)
R_A = 0
R_DA = 13
R_ABS = 25
R_ZR = 38
R_ZI = 50
R_DONE = 62
R_FAIL = 74
ROWS = 75

#: final-root tests (module docstring)
_SMALL2 = (8.0 * EPS) ** 2
_EARLY2 = 1e-14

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
        S[R_A + i, b] = a[i]
        S[R_ABS + i, b] = abs(a[i])
    for i in range(12):
        S[R_DA + i, b] = (i + 1) * a[i + 1]
        S[R_ZR + i, b] = zr[i]
        S[R_ZI + i, b] = zi[i]
        S[R_DONE + i, b] = 0.0
    S[R_FAIL, b] = 0.0


@njit(**_LANE)
def lane_corrections(S, C, k, B):
    """Aberth correction c = p / (p' - p sum_(j != k) 1 / (z_k - z_j)) of root k in each of
    the lanes 0..B-1 of S, into C (B,) complex; 0 where p(z_k) is at the rounding level.

    The real polynomial is evaluated at the complex z by Knuth's recurrence (b_i = a_i +
    2 Re z b_(i+1) - |z|**2 b_(i+2)); the sum of reciprocals takes one division per group
    of four roots (1/d_0 = d_1 d_2 d_3 / (d_0 d_1 d_2 d_3), ...).  Reads S, writes only C,
    so the loop over the lanes vectorises."""
    for b in range(B):
        x = S[R_ZR + k, b]
        y = S[R_ZI + k, b]
        r = 2.0 * x
        s = -(x * x + y * y)
        az = math.sqrt(-s)
        # p(z) = z b_1 + (a_0 + s b_2); p'(z) (degree 11) = c_0 - conj(z) c_1
        b2 = S[R_A + 12, b]
        b1 = S[R_A + 11, b] + r * b2
        c2 = S[R_DA + 11, b]
        c1 = S[R_DA + 10, b] + r * c2
        e = S[R_ABS + 12, b] * az + S[R_ABS + 11, b]
        for i in range(10, 0, -1):
            t = S[R_A + i, b] + r * b1 + s * b2
            b2 = b1
            b1 = t
            t = S[R_DA + i - 1, b] + r * c1 + s * c2
            c2 = c1
            c1 = t
            e = e * az + S[R_ABS + i, b]
        e = e * az + S[R_ABS, b]
        pr = x * b1 + S[R_A, b] + s * b2
        pi = y * b1
        dr = c1 - x * c2
        di = y * c2
        small = pr * pr + pi * pi <= _SMALL2 * e * e
        sr = 0.0
        si = 0.0
        for g in range(3):
            j = 4 * g
            u0r = x - S[R_ZR + j, b]
            u0i = y - S[R_ZI + j, b]
            u1r = x - S[R_ZR + j + 1, b]
            u1i = y - S[R_ZI + j + 1, b]
            u2r = x - S[R_ZR + j + 2, b]
            u2i = y - S[R_ZI + j + 2, b]
            u3r = x - S[R_ZR + j + 3, b]
            u3i = y - S[R_ZI + j + 3, b]
            d0 = u0r * u0r + u0i * u0i if k != j else 1.0
            d1 = u1r * u1r + u1i * u1i if k != j + 1 else 1.0
            d2 = u2r * u2r + u2i * u2i if k != j + 2 else 1.0
            d3 = u3r * u3r + u3i * u3i if k != j + 3 else 1.0
            d01 = d0 * d1
            d23 = d2 * d3
            inv = 1.0 / (d01 * d23)
            i0 = (d1 * d23) * inv
            i1 = (d0 * d23) * inv
            i2 = (d3 * d01) * inv
            i3 = (d2 * d01) * inv
            sr += ((u0r * i0 + u1r * i1) + (u2r * i2 + u3r * i3))
            si -= ((u0i * i0 + u1i * i1) + (u2i * i2 + u3i * i3))
        qr = dr - (pr * sr - pi * si)
        qi = di - (pr * si + pi * sr)
        iq = 1.0 / (qr * qr + qi * qi)
        cr = (pr * qr + pi * qi) * iq
        ci = (pi * qr - pr * qi) * iq
        C[b] = complex(0.0, 0.0) if small else complex(cr, ci)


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
def lane_apply(S, C, k, B):
    """Apply the corrections C to root k of the lanes where it is not final; mark it final
    (module docstring), or the lane failed when the iterate would be non-finite (the root is
    then left as it was and marked final; the module's roots are not used)."""
    _apply(C, S[R_ZR + k], S[R_ZI + k], S[R_DONE + k], S[R_FAIL], B)


@njit(cache=True)
def lane_sweep(S, C, B):
    """One Gauss-Seidel sweep over the 12 roots of every lane."""
    for k in range(12):
        lane_corrections(S, C, k, B)
        lane_apply(S, C, k, B)


@njit(cache=True)
def lane_finished(S, b):
    """True when every root of lane b is final."""
    for k in range(12):
        if S[R_DONE + k, b] == 0.0:
            return False
    return True
