"""Compiled all-modes forward kinematics of a batch of modules: the lane driver.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ..tolerances import ABERTH_MAX_SWEEPS
from .._generated.kernel_coeffs import CHUNK
from .coeffs import _chunk_coeffs
from .count import count_module
from .modes import _modes_from_w
from .pairs import _conjugate_pairs
from .roots import LANES, ROWS, R_DONE, R_FAIL, R_ZI, R_ZR, T_ROWS, lane_finished, lane_load, lane_sweep
from .workspace import CAREFUL_FLOATS, CAREFUL_INTS, MODE_BOOLS, MODE_FLOATS, MODE_INTS, PAIRED, PAIRED_END


#: status codes of fk_all per module
OK = 0


ROOTS_FAILED = 1


#: lane_mod entries of a lane without a module: not yet filled, and idle (no module left)
EMPTY = -2
IDLE = -1


#: sweep limit per module of the lane Aberth iteration (:mod:`.roots`)
MAX_SWEEPS = ABERTH_MAX_SWEEPS


@njit(cache=True)
def fk_all(L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter, margin, roots, poses, valid,
           resid, certain, near, status):
    """All modes of N modules: L, l (N,), legs (N, 3) -> outputs (N, 24[, 3]), count flags
    certain (N,) and near (N, 24) (:func:`.count.count_module`, ``margin``), and status (N,).

    The roots in w of up to LANES modules at a time come from the lane Aberth iteration
    (:mod:`.roots`); a module leaves its lane when its roots are final (or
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
    wk = np.empty(MODE_FLOATS)
    wki = np.empty(MODE_INTS, np.int64)
    wkb = np.empty(MODE_BOOLS, np.bool_)
    cw = np.empty(CAREFUL_FLOATS)
    ci = np.empty(CAREFUL_INTS, np.int64)
    cand = np.empty(24, np.int64)
    wc = np.empty(4 * CHUNK)
    cb = np.empty(13 * CHUNK)  # coefficients of modules c0 .. c0 + CHUNK - 1
    c0 = -CHUNK
    for b in range(B):
        lane_mod[b] = EMPTY
    nxt = 0
    active = B
    while True:
        for b in range(B):
            m = lane_mod[b]
            if m == IDLE:
                continue
            if m != EMPTY:
                sweeps[b] += 1
                fin = lane_finished(S, b)
                if not fin and sweeps[b] < MAX_SWEEPS:
                    continue
                if fin and S[R_FAIL * LANES + b] == 0.0:
                    for i in range(12):
                        wr[i] = S[(R_ZR + i) * LANES + b]
                        wi[i] = S[(R_ZI + i) * LANES + b]
                    _conjugate_pairs(wr, wi, wkb[PAIRED:PAIRED_END])
                    status[m] = OK
                    _modes_from_w(L[m], l[m], legs[m, 0], legs[m, 1], legs[m, 2], wr, wi, tol, imag_tol,
                                  loose_imag_tol, loose_reach, dedupe_tol, max_iter, roots[m], poses[m], valid[m],
                                  resid[m], wk, wki, wkb, cw, ci)
                    certain[m] = count_module(L[m], margin, roots[m], valid[m], near[m], cand)
                else:
                    status[m] = ROOTS_FAILED
            if nxt < n:  # the next module into the lane (its chunk of coefficients first)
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
                lane_mod[b] = IDLE
                for k in range(12):
                    S[(R_DONE + k) * LANES + b] = 1.0
                active -= 1
        if active == 0:
            break
        lane_sweep(S, T, C, B)


@njit(cache=True)
def poly_roots(A, W, status):
    """The 12 roots of each of N polynomials of degree 12 (ascending coefficients A (N, 13))
    by the lane Aberth iteration of fk_all (the same starts, sweeps and finality tests), made
    exactly conjugate-symmetric (_conjugate_pairs) as there: into W (N, 12) complex, status
    (N,) OK, or ROOTS_FAILED (W's row then not set).  For the two polynomials of a module with
    long legs (polynomial.polynomial_roots_w), whose roots fk_all_from_w then takes."""
    n = A.shape[0]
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
    paired = np.empty(12, np.bool_)
    for b in range(B):
        lane_mod[b] = EMPTY
    nxt = 0
    active = B
    while True:
        for b in range(B):
            m = lane_mod[b]
            if m == IDLE:
                continue
            if m != EMPTY:
                sweeps[b] += 1
                fin = lane_finished(S, b)
                if not fin and sweeps[b] < MAX_SWEEPS:
                    continue
                if fin and S[R_FAIL * LANES + b] == 0.0:
                    for i in range(12):
                        wr[i] = S[(R_ZR + i) * LANES + b]
                        wi[i] = S[(R_ZI + i) * LANES + b]
                    _conjugate_pairs(wr, wi, paired)
                    for i in range(12):
                        W[m, i] = complex(wr[i], wi[i])
                    status[m] = OK
                else:
                    status[m] = ROOTS_FAILED
            if nxt < n:
                for i in range(13):
                    a[i] = A[nxt, i]
                lane_load(S, b, a, lg, hull, wr, wi)
                lane_mod[b] = nxt
                sweeps[b] = 0
                nxt += 1
            else:
                lane_mod[b] = IDLE
                for k in range(12):
                    S[(R_DONE + k) * LANES + b] = 1.0
                active -= 1
        if active == 0:
            break
        lane_sweep(S, T, C, B)


@njit(cache=True)
def fk_all_from_w(L, l, legs, W, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter, margin, roots, poses,
                  valid, resid, certain, near):
    """As fk_all, with the roots in w given (W (N, 12) complex), for the modules whose Aberth
    iteration did not converge (their roots then come from numpy's companion eigenvalues)."""
    wr = np.empty(12)
    wi = np.empty(12)
    wk = np.empty(MODE_FLOATS)
    wki = np.empty(MODE_INTS, np.int64)
    wkb = np.empty(MODE_BOOLS, np.bool_)
    cw = np.empty(CAREFUL_FLOATS)
    ci = np.empty(CAREFUL_INTS, np.int64)
    cand = np.empty(24, np.int64)
    for m in range(L.shape[0]):
        for i in range(12):
            wr[i] = W[m, i].real
            wi[i] = W[m, i].imag
        _modes_from_w(L[m], l[m], legs[m, 0], legs[m, 1], legs[m, 2], wr, wi, tol, imag_tol, loose_imag_tol,
                      loose_reach, dedupe_tol, max_iter, roots[m], poses[m], valid[m], resid[m], wk, wki, wkb, cw, ci)
        certain[m] = count_module(L[m], margin, roots[m], valid[m], near[m], cand)
