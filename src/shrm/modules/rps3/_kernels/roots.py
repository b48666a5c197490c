"""The 8 complex roots w of the 3-RPS univariate p(w) (degree 8), compiled: the Aberth-Ehrlich
iteration from the circles of p's Newton polygon, each root frozen once |p(w)| is at the
rounding floor of its evaluation (RPS3_ABERTH_FLOOR times sum_j |c_j| |w|^j: below that a
correction is noise, which is why a fixed step tolerance stalled on clustered roots) or once
its correction is below RPS3_ABERTH_FINAL_STEP |w| (cubic convergence: the corrected root is
then exact to rounding); the
companion eigenvalues only when the iteration has not settled in RPS3_ABERTH_MAX_SWEEPS sweeps."""
import math

import numba as nb
import numpy as np

from ....tolerances import SCALE_FLOOR
from ..tolerances import RPS3_ABERTH_FINAL_STEP, RPS3_ABERTH_FLOOR, RPS3_ABERTH_MAX_SWEEPS

_FINAL2 = RPS3_ABERTH_FINAL_STEP * RPS3_ABERTH_FINAL_STEP


#: the starting points' directions, _UNIT[k0, m, j] = exp(i (2 pi j / m + 0.4 + 0.7 k0)): the
#: j-th of m points on the circle of the Newton polygon's edge from k0 (turned off the real axis)
_K0, _M, _J = np.meshgrid(np.arange(8), np.arange(9), np.arange(8), indexing="ij")
_UNIT = np.exp(1j * (2 * np.pi * _J / np.maximum(_M, 1) + 0.4 + 0.7 * _K0))


@nb.njit(cache=True, error_model="numpy")
def start_circles(c, z):
    """Aberth's starting points z (8,): on the circles of the Newton polygon of p (the upper hull
    of (k, log |c_k|)), as many on each as its edge is long (Bini's choice)."""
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
            z[m] = rad * _UNIT[k0, k1 - k0, j]
            m += 1
        k0 = k1


@nb.njit(cache=True, error_model="numpy")
def _horner(c, xr, xi):
    """(p(z), p'(z), sum_j |c_j| |z|^j) at z = xr + i xi, in real arithmetic."""
    a = math.sqrt(xr * xr + xi * xi)
    pr, pi_, dr, di, bound = c[8], 0.0, 0.0, 0.0, abs(c[8])
    for j in range(7, -1, -1):
        dr, di = dr * xr - di * xi + pr, dr * xi + di * xr + pi_
        pr, pi_ = pr * xr - pi_ * xi + c[j], pr * xi + pi_ * xr
        bound = bound * a + abs(c[j])
    return pr, pi_, dr, di, bound


@nb.njit(cache=True, error_model="numpy")
def _correction(k, zr, zi, pr, pi_, dr, di):
    """Aberth's correction N / (1 - N sum_(j != k) 1 / (z_k - z_j)), N = p / p' (real arithmetic)."""
    q = 1.0 / (dr * dr + di * di)
    rr, ri = (pr * dr + pi_ * di) * q, (pi_ * dr - pr * di) * q
    sr, si = 0.0, 0.0
    for j in range(8):
        if j != k:
            ur, ui = zr[k] - zr[j], zi[k] - zi[j]
            q = 1.0 / (ur * ur + ui * ui)
            sr += ur * q
            si -= ui * q
    er, ei = 1.0 - (rr * sr - ri * si), -(rr * si + ri * sr)
    q = 1.0 / (er * er + ei * ei)
    return (rr * er + ri * ei) * q, (ri * er - rr * ei) * q


@nb.njit(cache=True, error_model="numpy")
def aberth(c, z, zr, zi, done):
    """The 8 roots z (8,) complex of p (c (9,) ascending, c[8] != 0), Gauss-Seidel sweeps;
    zr, zi (8,), done (8,) bool: scratch.  False when some root has not reached the floor in
    RPS3_ABERTH_MAX_SWEEPS sweeps."""
    start_circles(c, z)
    for k in range(8):
        zr[k], zi[k], done[k] = z[k].real, z[k].imag, False
    f2 = RPS3_ABERTH_FLOOR * RPS3_ABERTH_FLOOR
    settled = False
    for _ in range(RPS3_ABERTH_MAX_SWEEPS):
        left = 0
        for k in range(8):
            if done[k]:
                continue
            pr, pi_, dr, di, bound = _horner(c, zr[k], zi[k])
            if pr * pr + pi_ * pi_ <= f2 * bound * bound:
                done[k] = True
                continue
            er, ei = _correction(k, zr, zi, pr, pi_, dr, di)
            zr[k] -= er
            zi[k] -= ei
            left += 1
            # converging cubically: a correction this small leaves the root exact to rounding
            done[k] = er * er + ei * ei <= _FINAL2 * (zr[k] * zr[k] + zi[k] * zi[k])
        if left == 0:
            settled = True
            break
    for k in range(8):
        z[k] = complex(zr[k], zi[k])
    return settled


@nb.njit(cache=True, error_model="numpy")
def companion_roots(c, z, M):
    """The 8 roots z of p (c (9,), c[8] != 0) as eigenvalues of its companion matrix M (8, 8) complex."""
    M[:, :] = 0
    for k in range(7):
        M[k + 1, k] = 1.0
    for k in range(8):
        M[k, 7] = -c[k] / c[8]
    z[:] = np.linalg.eigvals(M)


@nb.njit(cache=True, error_model="numpy")
def w_roots_of(c, z, zr, zi, done, M):
    """The 8 roots z (8,) of p (c (9,) scaled to max |c| = 1): inf where the degree drops
    (zr, zi (8,), done (8,) bool, M (8, 8) complex: scratch)."""
    if abs(c[8]) <= SCALE_FLOOR:
        z[:] = np.inf
    elif not aberth(c, z, zr, zi, done):
        companion_roots(c, z, M)
