"""One 3-RPS module's modes from its 8 roots w, compiled, as :func:`..fk_all._solve_unit` and
:func:`..fk_all.count_flags` do on arrays: which roots are tried, the 16 first slots (t1 = +/-
sqrt(w), the second the mirror theta -> -theta of the first: pose (-Z, -beta, -lambda)), the
extra slots (the other pairs (theta_2, theta_3) of a close root), the dedupe, the extras'
placement, the count flags.  Slots: :data:`N_SLOTS` first, then N_SLOTS for each rank q = 1 ..
N_PAIRS - 1 (the q-th best pair, slots 16 q ..), :data:`N_ALL` in all.  The tried roots are listed as
candidates (:func:`list_candidates`), polished many at once (:mod:`.polish_lanes`) and put back
into the slots (:func:`fill_slots`)."""
import math

import numba as nb
import numpy as np

from ....tolerances import CLOSE_ROOTS
from ..tolerances import RPS3_COUNT_MARGIN, RPS3_EXTRA_MODE_SEPARATION, RPS3_LEG_FLOOR, RPS3_TRIPLE_ROOT_SPREAD
from ..fk_all import N_PAIRS, N_SLOTS
from .legs import canonical

#: candidate slots of a module: N_SLOTS first ones, then N_SLOTS per rank 1 .. N_PAIRS - 1
N_ALL = N_PAIRS * N_SLOTS


@nb.njit(cache=True, error_model="numpy")
def scratch():
    """Per module: tryit, loose (8,) bool; close (8, 8) bool; poses (N_ALL, 3); residuals
    (N_ALL,); twisted, tried, ok, drop (N_ALL,) bool; idx (N_ALL,) int (the ok slots, :func:`dedupe`)."""
    b8 = np.zeros(8, np.bool_)
    ba = np.zeros(N_ALL, np.bool_)
    return (b8, b8.copy(), np.zeros((8, 8), np.bool_), np.zeros((N_ALL, 3)), np.zeros(N_ALL), ba,
            ba.copy(), ba.copy(), ba.copy(), np.zeros(N_ALL, np.int64))


@nb.njit(cache=True, error_model="numpy")
def _tried_roots(w, imag_tol, loose_imag_tol, tryit, loose, close):
    """tryit, loose (8,): the roots w tried as real (loose: beyond imag_tol); close (8, 8):
    roots within CLOSE_ROOTS max(|w_a|, 1) of each other, or within RPS3_TRIPLE_ROOT_SPREAD
    max(|w_a|, 1) when w_a has two or more roots that near (squared moduli: no hypot;
    :func:`..fk_all._close_roots`)."""
    for a in range(8):
        m = max(math.sqrt(w[a].real * w[a].real + w[a].imag * w[a].imag), 1.0)
        rel = abs(w[a].imag) / m
        fin = math.isfinite(w[a].real) and math.isfinite(w[a].imag)
        tryit[a] = fin and rel <= loose_imag_tol and w[a].real >= -imag_tol * m
        loose[a] = tryit[a] and rel > imag_tol
        lim, wide = CLOSE_ROOTS * m, RPS3_TRIPLE_ROOT_SPREAD * m
        n_near = 0
        for b in range(8):
            dr, di = w[a].real - w[b].real, w[a].imag - w[b].imag
            d2 = dr * dr + di * di
            close[a, b] = a != b and d2 <= lim * lim
            n_near += a != b and d2 <= wide * wide
        if n_near >= 2:
            for b in range(8):
                dr, di = w[a].real - w[b].real, w[a].imag - w[b].imag
                close[a, b] |= a != b and dr * dr + di * di <= wide * wide


@nb.njit(cache=True, error_model="numpy")
def list_candidates(L, l, r, w, opts, tryit, loose, close, X, slot, m):
    """The tried roots of module (L, l, legs r (3,)) with roots w (8,) (tryit, loose (8,), close
    (8, 8): :func:`_tried_roots`) appended as candidates m, m + 1, ... to X (rows
    :data:`.polish_lanes.X_ROWS`) with their first slot in slot: each tried root k once (slot 2 k;
    its mirror the slot after) and, when it has a close root, again from each other pair
    (theta_2, theta_3), the rank-q best in slot 16 q + 2 k.  Returns the new m."""
    _tried_roots(w, opts[0], opts[1], tryit, loose, close)
    for s in range(0, N_ALL, 2):
        k = (s % N_SLOTS) // 2
        rank = s // N_SLOTS
        if not (tryit[k] and (rank == 0 or close[k].any())):
            continue
        X[0, m], X[1, m], X[2, m], X[3, m], X[4, m] = L, l, r[0], r[1], r[2]
        X[5, m], X[6, m] = math.sqrt(max(w[k].real, 0.0)), float(rank)
        slot[m] = s
        m += 1
    return m


@nb.njit(cache=True, error_model="numpy")
def fill_slots(r, tol, Pc, rc, twc, slot, c0, c1, sc):
    """Poses, residuals, twisted, tried and ok (N_ALL slots) of the module from its candidates
    c0..c1-1 (poses Pc, residuals rc, twisted twc, first slots slot: :func:`list_candidates`);
    True when a tried candidate stalled above the leg floor within tol (near a fold: the count
    is uncertain)."""
    tryit, loose, close, P, res, tw, tried, ok, drop, idx = sc
    floor = RPS3_LEG_FLOOR * max(r[0], max(r[1], r[2]))
    for a in range(N_ALL):
        tried[a] = ok[a] = False
    stalled = False
    for c in range(c0, c1):
        s = slot[c]
        tried[s] = tried[s + 1] = True
        P[s, 0], P[s, 1], P[s, 2] = Pc[c, 0], Pc[c, 1], Pc[c, 2]
        res[s], tw[s] = rc[c], twc[c]
        P[s + 1, 0], P[s + 1, 1], P[s + 1, 2] = -P[s, 0], -P[s, 1], -P[s, 2]
        canonical(P[s + 1])
        res[s + 1], tw[s + 1] = res[s], tw[s]
        ok[s] = ok[s + 1] = res[s] <= tol and res[s] <= floor
        stalled |= res[s] <= tol and not res[s] <= floor
    return stalled


@nb.njit(cache=True, error_model="numpy")
def distance(P, a, b, L):
    """max(|dZ| / L, wrapped |d beta|, wrapped |d lambda|) of poses P[a], P[b] (P (m, 3))
    (:func:`..pose.pose_distance`; rows by index: no array views in the slots' loops)."""
    d = abs(P[a, 0] - P[b, 0]) / L
    for j in (1, 2):
        g = abs(P[a, j] - P[b, j])
        if g > np.pi:
            g = g % (2 * np.pi)
            g = min(g, 2 * np.pi - g)
        d = max(d, g)
    return d


@nb.njit(cache=True, error_model="numpy")
def within(P, a, b, L, tol):
    """distance(P, a, b, L) <= tol, without the angles when |dZ| / L alone exceeds tol (the
    same answer: the distance is the max of the three)."""
    return not abs(P[a, 0] - P[b, 0]) / L > tol and distance(P, a, b, L) <= tol


@nb.njit(cache=True, error_model="numpy")
def _better(a, b, res, loose):
    """Slot b's mode is kept over slot a's: a first slot before an extra one, an extra one of a
    lower rank before one of a higher, then one of a root tried as real before one of a loose
    root, then the smaller residual, then the earlier slot."""
    ga, gb = a // N_SLOTS, b // N_SLOTS
    if ga != gb:
        return gb < ga
    la, lb = loose[(a % N_SLOTS) // 2], loose[(b % N_SLOTS) // 2]
    if la != lb:
        return la
    return res[b] < res[a] or (res[b] == res[a] and b < a)


@nb.njit(cache=True, error_model="numpy")
def dedupe(L, dedupe_tol, sc):
    """ok without the slots whose mode is within dedupe_tol of a better slot's of the same family."""
    tryit, loose, close, P, res, tw, tried, ok, drop, idx = sc
    m = 0
    for a in range(N_ALL):                         # the ok slots, in order: only their pairs
        drop[a] = False
        if ok[a]:
            idx[m] = a
            m += 1
    for i in range(m):
        a = idx[i]
        for j in range(i + 1, m):
            b = idx[j]
            if tw[a] == tw[b] and within(P, a, b, L, dedupe_tol):
                if _better(a, b, res, loose):
                    drop[a] = True
                else:
                    drop[b] = True
    for i in range(m):
        ok[idx[i]] = not drop[idx[i]]


@nb.njit(cache=True, error_model="numpy")
def place_extras(L, sc):
    """Each extra mode (slot e = 16 q + k, rank q >= 1, kept by the dedupe) at least
    RPS3_EXTRA_MODE_SEPARATION from every other mode of its family of rank at most q into the
    first free first slot j of a root close to slot k's (or j = k), else into k ^ 1 (the mirror
    slot of the same root w) when free, in the order of the slots; ok[:16] and the first slots
    updated (:func:`..fk_all._place_extras`)."""
    tryit, loose, close, P, res, tw, tried, ok, drop, idx = sc
    for a in range(N_SLOTS):                       # drop: the first slots' ok before placing
        drop[a] = ok[a]
    for e in range(N_SLOTS, N_ALL):
        k = e % N_SLOTS
        if not ok[e]:
            continue
        near = False
        for b in range(N_SLOTS * (e // N_SLOTS + 1)):
            if b != e and ok[b] and tw[b] == tw[e] and distance(P, b, e, L) < RPS3_EXTRA_MODE_SEPARATION:
                near = True
                break
        if near:
            continue
        f = -1
        for j in range(N_SLOTS):
            if (close[k // 2, j // 2] or j == k) and not drop[j]:
                f = j
                break
        if f < 0 and not drop[k ^ 1]:              # the mirror slot of the same root w
            f = k ^ 1
        if f >= 0:
            P[f, 0], P[f, 1], P[f, 2] = P[e, 0], P[e, 1], P[e, 2]
            res[f], tw[f], drop[f] = res[e], tw[e], True
    for a in range(N_SLOTS):
        ok[a] = drop[a]


@nb.njit(cache=True, error_model="numpy")
def count_flags(t, ok, loose, near):
    """near (16,) bool: the modes whose root t1 (t (16,) complex) is within RPS3_COUNT_MARGIN of
    the real axis and twice that of another root, or polished from a loose root (loose (8,));
    returns True when no root is so (the count is certain) (:func:`..fk_all.count_flags`)."""
    certain = True
    for a in range(N_SLOTS):
        sa = max(math.sqrt(t[a].real * t[a].real + t[a].imag * t[a].imag), 1.0)
        cl = False
        if abs(t[a].imag) <= RPS3_COUNT_MARGIN * sa:
            lim = 2 * RPS3_COUNT_MARGIN * sa
            for b in range(N_SLOTS):
                dr, di = t[a].real - t[b].real, t[a].imag - t[b].imag
                if b != a and dr * dr + di * di <= lim * lim:
                    cl = True
                    break
        cl |= ok[a] and loose[a // 2]
        near[a] = cl and ok[a]
        certain &= not cl
    return certain
