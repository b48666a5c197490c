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


#: events of :func:`_lanes_next`: lane b's module m has its roots (in wr, wi) or failed; lane b
#: takes module m next (its 13 coefficients into ``a`` before the next call); nothing left
LANE_ROOTS = 0
LANE_FAILED = 1
LANE_LOAD = 2
LANES_END = 3

#: the entries of the scheduler state ``st`` of :func:`_lanes_next` (int64 array of ST_SIZE):
#: the lane at hand, where in its turn the scheduler stands (ST_AT_* below), the next module, the
#: lanes still busy
ST_LANE, ST_AT, ST_NEXT, ST_ACTIVE = 0, 1, 2, 3
ST_SIZE = 4
ST_AT_POLL, ST_AT_REFILL, ST_AT_LOAD = 0, 1, 2


@njit(cache=True)
def _lanes_start(n, B):
    """The lane state of a run of :func:`_lanes_next` over n modules on B = min(n, LANES) lanes:
    (S, T, C, lane_mod, sweeps, st), every lane EMPTY, and its caller's arrays (a (13,) the
    coefficients of the module to load, lg (13,) and hull (13,) scratch, wr, wi (12,) the roots
    handed back)."""
    S = np.zeros(ROWS * LANES)
    T = np.empty(T_ROWS * LANES)
    C = np.empty(B, np.complex128)
    lane_mod = np.full(B, EMPTY, np.int64)
    sweeps = np.zeros(B, np.int64)
    st = np.zeros(ST_SIZE, np.int64)
    st[ST_ACTIVE] = B
    return S, T, C, lane_mod, sweeps, st, np.empty(13), np.empty(13), np.empty(13, np.int64), np.empty(12), \
        np.empty(12)


@njit(cache=True)
def _lanes_next(n, S, T, C, lane_mod, sweeps, st, a, lg, hull, wr, wi, paired):
    """The lane scheduler of the Aberth iteration (:mod:`.roots`) over n polynomials, shared by
    :func:`fk_all` and :func:`poly_roots`, run on to its next event: returns (event, m).

    After each sweep the lanes are visited in turn; a lane's module leaves it when its roots
    are final (or failed, or still moving after MAX_SWEEPS sweeps) -- LANE_ROOTS, its 12 roots
    in wr, wi made exactly conjugate-symmetric (_conjugate_pairs, pairs marked in ``paired``),
    or LANE_FAILED -- and the next module takes the lane: LANE_LOAD, the caller puts module m's
    ascending coefficients in ``a`` and calls again (which loads them); with no module left the
    lane idles (all its roots final, nothing moves).  LANES_END when every lane idles.  The
    state (S .. st) is :func:`_lanes_start`'s; lg, hull are scratch."""
    B = lane_mod.shape[0]
    b = st[ST_LANE]
    at = st[ST_AT]
    while True:
        if b == B:
            if st[ST_ACTIVE] == 0:
                return LANES_END, -1
            lane_sweep(S, T, C, B)
            b = 0
        if at == ST_AT_POLL:
            m = lane_mod[b]
            if m == IDLE:
                b += 1
                continue
            at = ST_AT_REFILL
            if m != EMPTY:
                sweeps[b] += 1
                fin = lane_finished(S, b)
                if not fin and sweeps[b] < MAX_SWEEPS:
                    b += 1
                    at = ST_AT_POLL
                    continue
                st[ST_LANE], st[ST_AT] = b, ST_AT_REFILL
                if fin and S[R_FAIL * LANES + b] == 0.0:
                    for i in range(12):
                        wr[i] = S[(R_ZR + i) * LANES + b]
                        wi[i] = S[(R_ZI + i) * LANES + b]
                    _conjugate_pairs(wr, wi, paired)
                    return LANE_ROOTS, m
                return LANE_FAILED, m
        if at == ST_AT_REFILL:
            if st[ST_NEXT] < n:
                st[ST_LANE], st[ST_AT] = b, ST_AT_LOAD
                return LANE_LOAD, st[ST_NEXT]
            lane_mod[b] = IDLE
            for k in range(12):
                S[(R_DONE + k) * LANES + b] = 1.0
            st[ST_ACTIVE] -= 1
        else:  # ST_AT_LOAD: the caller has put module st[ST_NEXT]'s coefficients in a
            lane_load(S, b, a, lg, hull, wr, wi)
            lane_mod[b] = st[ST_NEXT]
            sweeps[b] = 0
            st[ST_NEXT] += 1
        b += 1
        at = ST_AT_POLL


@njit(cache=True)
def fk_all(L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter, margin, roots, poses, valid,
           resid, certain, near, status):
    """All modes of N modules: L, l (N,), legs (N, 3) -> outputs (N, 24[, 3]), count flags
    certain (N,) and near (N, 24) (:func:`.count.count_module`, ``margin``), and status (N,).

    The roots in w of up to LANES modules at a time come from the lane Aberth iteration
    (:mod:`.roots`, :func:`_lanes_next`); a module leaves its lane when its roots are final (or
    failed, status ROOTS_FAILED, or still moving after MAX_SWEEPS sweeps) and the next
    module takes the lane."""
    n = L.shape[0]
    if n == 0:
        return
    S, T, C, lane_mod, sweeps, st, a, lg, hull, wr, wi = _lanes_start(n, min(n, LANES))
    wk = np.empty(MODE_FLOATS)
    wki = np.empty(MODE_INTS, np.int64)
    wkb = np.empty(MODE_BOOLS, np.bool_)
    cw = np.empty(CAREFUL_FLOATS)
    ci = np.empty(CAREFUL_INTS, np.int64)
    cand = np.empty(24, np.int64)
    wc = np.empty(4 * CHUNK)
    cb = np.empty(13 * CHUNK)  # coefficients of modules c0 .. c0 + CHUNK - 1
    c0 = -CHUNK
    paired = wkb[PAIRED:PAIRED_END]
    while True:
        event, m = _lanes_next(n, S, T, C, lane_mod, sweeps, st, a, lg, hull, wr, wi, paired)
        if event == LANES_END:
            break
        if event == LANE_ROOTS:
            status[m] = OK
            _modes_from_w(L[m], l[m], legs[m, 0], legs[m, 1], legs[m, 2], wr, wi, tol, imag_tol, loose_imag_tol,
                          loose_reach, dedupe_tol, max_iter, roots[m], poses[m], valid[m], resid[m], wk, wki, wkb,
                          cw, ci)
            certain[m] = count_module(L[m], margin, roots[m], valid[m], near[m], cand)
        elif event == LANE_FAILED:
            status[m] = ROOTS_FAILED
        else:  # LANE_LOAD: module m's coefficients (its chunk of coefficients first)
            if m >= c0 + CHUNK:
                c0 = m
                _chunk_coeffs(L, l, legs, c0, min(CHUNK, n - c0), wc, cb)
            for i in range(13):
                a[i] = cb[i * CHUNK + m - c0]


@njit(cache=True)
def poly_roots(A, W, status):
    """The 12 roots of each of N polynomials of degree 12 (ascending coefficients A (N, 13))
    by the lane Aberth iteration of fk_all (the same scheduler, :func:`_lanes_next`: the same
    starts, sweeps and finality tests), made exactly conjugate-symmetric (_conjugate_pairs) as
    there: into W (N, 12) complex, status (N,) OK, or ROOTS_FAILED (W's row then not set).  For
    the two polynomials of a module with long legs (polynomial.polynomial_roots_w), whose roots
    fk_all_from_w then takes."""
    n = A.shape[0]
    if n == 0:
        return
    S, T, C, lane_mod, sweeps, st, a, lg, hull, wr, wi = _lanes_start(n, min(n, LANES))
    paired = np.empty(12, np.bool_)
    while True:
        event, m = _lanes_next(n, S, T, C, lane_mod, sweeps, st, a, lg, hull, wr, wi, paired)
        if event == LANES_END:
            break
        if event == LANE_ROOTS:
            for i in range(12):
                W[m, i] = complex(wr[i], wi[i])
            status[m] = OK
        elif event == LANE_FAILED:
            status[m] = ROOTS_FAILED
        else:  # LANE_LOAD
            for i in range(13):
                a[i] = A[m, i]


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
