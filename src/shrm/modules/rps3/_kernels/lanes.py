"""The Aberth iteration of :func:`.roots.aberth` on LANES modules side by side (SIMD).

The state of the lanes is one flat array S of rows of LANES (coefficients, roots' real and
imaginary parts, final flags: :data:`ROWS`), S[row * LANES + b]; the correction of root k is
loops over the lanes with unsigned indices that the compiler turns into SIMD code.  A lane whose
module has settled (or given up: its companion eigenvalues then) is refilled with the next module
at the end of a sweep, so no lane waits for the slowest module of a group.  Each lane does
exactly the operations of :func:`.roots.aberth` on its module (Gauss-Seidel over the roots, the
same final tests), so the roots are the bits of a module alone (tests/test_rps3_kernels.py).
"""
import numba as nb
import numpy as np

from ....tolerances import SCALE_FLOOR
from ..tolerances import RPS3_ABERTH_FINAL_STEP, RPS3_ABERTH_FLOOR, RPS3_ABERTH_MAX_SWEEPS
from .roots import companion_roots, start_circles

#: modules side by side (a multiple of the SIMD width)
LANES = 32
#: rows of S: the coefficients c_0..c_8, Re and Im of the 8 roots, 1.0 where a root is final
R_C, R_ZR, R_ZI, R_DONE = 0, 9, 17, 25
ROWS = 33
#: rows of the work array T: Re, Im of p and p', the rounding bound, Re, Im of the reciprocal sum
T_ROWS = 7
_FLOOR2 = RPS3_ABERTH_FLOOR * RPS3_ABERTH_FLOOR
_FINAL2 = RPS3_ABERTH_FINAL_STEP * RPS3_ABERTH_FINAL_STEP
_OPTS = dict(cache=True, error_model="numpy")


@nb.njit(**_OPTS)
def _horner(k, S, T):
    """p(z_k), p'(z_k) and sum_j |c_j| |z_k|^j in every lane (:func:`.roots._horner`): the loop
    over the lanes outside, the 8 Horner steps inside (fully unrolled: the lanes' loop vectorises)."""
    B = np.uint64(LANES)
    oz, oi, o8 = np.uint64((R_ZR + k) * LANES), np.uint64((R_ZI + k) * LANES), np.uint64(8 * LANES)
    for b in range(B):
        xr, xi = S[oz + b], S[oi + b]
        a = np.sqrt(xr * xr + xi * xi)
        c8 = S[o8 + b]
        pr, pi_, dr, di, bound = c8, 0.0, 0.0, 0.0, abs(c8)
        for jj in range(8):
            ca = S[np.uint64((7 - jj) * LANES) + b]
            dr, di = dr * xr - di * xi + pr, dr * xi + di * xr + pi_
            pr, pi_ = pr * xr - pi_ * xi + ca, pr * xi + pi_ * xr
            bound = bound * a + abs(ca)
        T[b], T[B + b], T[2 * B + b], T[3 * B + b], T[4 * B + b] = pr, pi_, dr, di, bound


@nb.njit(**_OPTS)
def _root_k(k, S, T):
    """One Aberth correction of root k in every lane (:func:`.roots.aberth`, :func:`.roots._correction`)."""
    B = np.uint64(LANES)
    oz, oi, od = np.uint64((R_ZR + k) * LANES), np.uint64((R_ZI + k) * LANES), np.uint64((R_DONE + k) * LANES)
    _horner(k, S, T)
    for b in range(B):
        T[5 * B + b], T[6 * B + b] = 0.0, 0.0
    for j in range(8):
        if j != k:
            ojr, oji = np.uint64((R_ZR + j) * LANES), np.uint64((R_ZI + j) * LANES)
            for b in range(B):
                ur, ui = S[oz + b] - S[ojr + b], S[oi + b] - S[oji + b]
                q = 1.0 / (ur * ur + ui * ui)
                T[5 * B + b] += ur * q
                T[6 * B + b] -= ui * q
    for b in range(B):
        pr, pi_, dr, di, bd = T[b], T[B + b], T[2 * B + b], T[3 * B + b], T[4 * B + b]
        sr, si = T[5 * B + b], T[6 * B + b]
        small = pr * pr + pi_ * pi_ <= _FLOOR2 * bd * bd
        q = 1.0 / (dr * dr + di * di)
        rr, ri = (pr * dr + pi_ * di) * q, (pi_ * dr - pr * di) * q
        er, ei = 1.0 - (rr * sr - ri * si), -(rr * si + ri * sr)
        q = 1.0 / (er * er + ei * ei)
        cr, ci = (rr * er + ri * ei) * q, (ri * er - rr * ei) * q
        go = (S[od + b] == 0.0) & (not small)         # & and |, not and / or: no branches
        xr, xi = S[oz + b] - cr, S[oi + b] - ci
        final = go & (cr * cr + ci * ci <= _FINAL2 * (xr * xr + xi * xi))
        S[oz + b] = xr if go else S[oz + b]
        S[oi + b] = xi if go else S[oi + b]
        S[od + b] = 1.0 if (small | final) else S[od + b]


@nb.njit(**_OPTS)
def _load(C, W, i, b, S, z):
    """Lane b takes the first module from i on whose degree does not drop (those before it get
    roots inf), or stays idle (all final) when there is none; returns (its index or -1, next i)."""
    n = C.shape[0]
    while i < n and not abs(C[i, 8]) > SCALE_FLOOR:
        W[i, :] = np.inf
        i += 1
    if i == n:
        for k in range(8):
            S[(R_DONE + k) * LANES + b] = 1.0
        return -1, i
    start_circles(C[i], z)
    for j in range(9):
        S[(R_C + j) * LANES + b] = C[i, j]
    for k in range(8):
        S[(R_ZR + k) * LANES + b], S[(R_ZI + k) * LANES + b] = z[k].real, z[k].imag
        S[(R_DONE + k) * LANES + b] = 0.0
    return i, i + 1


@nb.njit(**_OPTS)
def lane_roots(C, W):
    """The 8 roots W (n, 8) complex of the polynomials C (n, 9) (ascending, max |c| = 1; inf
    where the degree drops)."""
    S, T = np.zeros(ROWS * LANES), np.zeros(T_ROWS * LANES)
    z, M = np.zeros(8, np.complex128), np.zeros((8, 8), np.complex128)
    idx, sweeps = np.full(LANES, -1), np.zeros(LANES, np.int64)
    for b in range(LANES):                          # idle lanes: p = w^8, every root final
        S[(R_C + 8) * LANES + b] = 1.0
    nxt, busy = 0, 0
    for b in range(LANES):
        idx[b], nxt = _load(C, W, nxt, b, S, z)
        busy += idx[b] >= 0
    while busy:
        for k in range(8):
            _root_k(k, S, T)
        for b in range(LANES):
            if idx[b] < 0:
                continue
            sweeps[b] += 1
            settled = True
            for k in range(8):
                settled &= S[(R_DONE + k) * LANES + b] == 1.0
            if not settled and sweeps[b] < RPS3_ABERTH_MAX_SWEEPS:
                continue
            i = idx[b]
            if settled:
                for k in range(8):
                    W[i, k] = complex(S[(R_ZR + k) * LANES + b], S[(R_ZI + k) * LANES + b])
            else:
                companion_roots(C[i], z, M)
                W[i, :] = z
            sweeps[b] = 0
            idx[b], nxt = _load(C, W, nxt, b, S, z)
            busy -= idx[b] < 0
