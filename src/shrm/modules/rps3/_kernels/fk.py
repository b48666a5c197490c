"""The compiled 3-RPS all-modes forward kinematics over a batch (:func:`fk_batch`): per module,
the sides, p(w)'s coefficients (:mod:`.coefficients`, on SIMD lanes: :mod:`.coefficient_lanes`),
its 8 roots (:mod:`.roots` on SIMD lanes: :mod:`.lanes`), the modes of the tried roots (a block
of modules' candidates at once, on SIMD lanes: :mod:`.polish_lanes`), the
dedupe, the extras and the count flags (:mod:`.modes`), written straight into the result's
arrays; and :func:`w_roots`, the roots alone."""
import cmath

import numba as nb
import numpy as np

from . import coefficient_lanes, lanes, modes, polish_lanes
from .modes import N_ALL, N_SLOTS

#: modules whose candidates are polished together (:func:`fk_batch`)
BLOCK = 64


@nb.njit(cache=True, error_model="numpy")
def _coefficients(L, l, r, s, C):
    """p(w)'s coefficients C (n, 9) (max |c| = 1) of modules L, l (n,), legs r (n, 3) in units of
    s (n,), on SIMD lanes (:func:`.coefficient_lanes.lane_coefficients`: the bits of
    :func:`.coefficients.w_coefficients`)."""
    coefficient_lanes.lane_coefficients(L, l, r, s, C)


@nb.njit(cache=True, error_model="numpy")
def w_roots(L, l, legs_, out):
    """The 8 roots out (n, 8) complex of p(w) of modules L, l (n,), legs (n, 3) (inf where the degree drops)."""
    C = np.empty((L.shape[0], 9))
    _coefficients(L, l, legs_, np.ones(L.shape[0]), C)
    lanes.lane_roots(C, out)


@nb.njit(cache=True, error_model="numpy")
def _write(i, s, sc, t, certain, out):
    """Module i's slots into out = (up, twisted_poses, valid, twisted, residual, certain, near),
    lengths times s (m)."""
    up, twp, valid, twisted, resid, cert, near = out
    tryit, loose, close, P, res, tw, tried, ok, drop, idx = sc
    for a in range(N_SLOTS):
        valid[i, a] = ok[a] and not tw[a]
        twisted[i, a] = ok[a] and tw[a]
        resid[i, a] = res[a] * s if ok[a] else np.nan
        for j in range(3):
            v = P[a, j] * (s if j == 0 else 1.0)
            up[i, a, j] = v if valid[i, a] else np.nan
            twp[i, a, j] = v if twisted[i, a] else np.nan
    cert[i] = modes.count_flags(t, ok, loose, near[i]) and certain


@nb.njit(cache=True, error_model="numpy")
def _unit(L, l, r, s, i, rr):
    """Module i's L, l in units of s[i], and its legs into rr (3,)."""
    for j in range(3):
        rr[j] = r[i, j] / s[i]
    return L[i] / s[i], l[i] / s[i]


@nb.njit(cache=True, error_model="numpy")
def fk_batch(L, l, r, s, tol, opts, t_roots, out):
    """Every real mode of modules L, l (n,), legs r (n, 3), in units of s (n,) (a power of two
    near L: the lengths are divided by it, the results multiplied); tol (n,) the residual bound
    in those units; opts = (imag_tol, loose_imag_tol, dedupe_tol, max_iter) (:func:`..fk_all.fk_all`).
    Writes the roots t1 t_roots (n, 16) complex and out = (poses (n, 16, 3), twisted_poses
    (n, 16, 3), valid, twisted (n, 16) bool, residual (n, 16) m, count_certain (n,) bool,
    near_singular (n, 16) bool).  BLOCK modules at a time: their candidates polished together
    (:func:`.polish_lanes.lane_modes`)."""
    n = L.shape[0]
    C, W = np.empty((n, 9)), np.empty((n, 8), np.complex128)
    _coefficients(L, l, r, s, C)
    lanes.lane_roots(C, W)
    for i in range(n):
        for k in range(8):
            q = cmath.sqrt(W[i, k])
            t_roots[i, 2 * k], t_roots[i, 2 * k + 1] = q, -q
    rr, msc = np.zeros(3), modes.scratch()
    mc = N_ALL // 2 * BLOCK                         # candidates of a block, at most (one per slot pair)
    X, V = np.empty((polish_lanes.X_ROWS, mc)), np.empty((polish_lanes.V_ROWS, mc))
    Pc, rc, twc, slot = np.empty((mc, 3)), np.empty(mc), np.empty(mc, np.bool_), np.empty(mc, np.int64)
    first = np.zeros(BLOCK + 1, np.int64)
    tryit, loose, close = np.zeros((BLOCK, 8), np.bool_), np.zeros((BLOCK, 8), np.bool_), np.zeros((BLOCK, 8, 8), np.bool_)
    for g in range(0, n, BLOCK):
        nb_ = min(BLOCK, n - g)
        for j in range(nb_):
            Lu, lu = _unit(L, l, r, s, g + j, rr)
            first[j + 1] = modes.list_candidates(Lu, lu, rr, W[g + j], opts, tryit[j], loose[j], close[j], X, slot,
                                                 first[j])
        polish_lanes.lane_modes(X, first[nb_], V, Pc, rc, twc, opts[3])
        for j in range(nb_):
            _module_modes(L, l, r, s, tol, opts, g + j, j, (tryit, loose, close, Pc, rc, twc, slot, first), rr, msc,
                          t_roots, out)


@nb.njit(cache=True, error_model="numpy")
def _module_modes(L, l, r, s, tol, opts, i, j, blk, rr, msc, t_roots, out):
    """Module i (row j of its block blk: tried roots, candidates' modes, slots, bounds) into out."""
    tryit, loose, close, Pc, rc, twc, slot, first = blk
    for a in range(8):
        msc[0][a], msc[1][a] = tryit[j, a], loose[j, a]
        for b in range(8):
            msc[2][a, b] = close[j, a, b]
    Lu, lu = _unit(L, l, r, s, i, rr)
    stalled = modes.fill_slots(rr, tol[i], Pc, rc, twc, slot, first[j], first[j + 1], msc)
    modes.dedupe(Lu, opts[2], msc)
    modes.place_extras(Lu, msc)
    _write(i, s[i], msc, t_roots[i], not stalled, out)
