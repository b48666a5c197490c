"""Compiled clearances of the arm's body at one pose: every (primitive, obstacle) and (primitive,
primitive) pair, with witness points, unit normal and the gradient row d clearance / d poses.

The body (:mod:`shrm.scene.body`) at one pose: segments (ends a on body k and b on body k + 1,
k the module, capsule radius) and discs (packed :mod:`.shapes` rows, on body k + 1).  Body 0 is
the arm's base; a point of body b moves with the pose coordinates of modules m < b, at
V[m, j] + W[m, j] x (x - o_m) per unit rate of coordinate j (:mod:`.kinematics`).  A pair's
gradient is n^T (dx/dq - dy/dq) at its witnesses (the envelope theorem), n the unit normal from
y to x.  Pairs whose bounding spheres, or a disc's plane (:func:`_plane_gap`), put them farther
apart than ``cull`` get that bound (``exact`` False) and no gradient.
"""
import math

import numpy as np
from numba import njit

from .shapes import (BC, BOUND, BOX, CAPSULE, HALFSPACE, P, Q, RAD, _box, _unit, disc_golden, disc_near, lerp,
                     point_obstacle, seg_golden, segments_closest)

#: the witness record of a pair (one row of ``wit``): x (3), y (3), normal (3), t of x on its
#: segment (-1: a disc), t of y on its segment (-1: a disc, -2: an obstacle)
WX, WY, WN, TX, TY = 0, 3, 6, 9, 10
WIT = 11
#: 1.  Golden-section iterations (per level, nested) of a first, coarse search (a lower bound within
#: ~0.01 m per m of length, ~0.03 m per m of a disc's radius), refined where that bound is not
#: clear of the influence distance
COARSE = 10


@njit(cache=True, inline="always")
def _store(wit, p, x, y, n, tx, ty):
    for i in range(3):
        wit[p, WX + i], wit[p, WY + i], wit[p, WN + i] = x[i], y[i], n[i]
    wit[p, TX], wit[p, TY] = tx, ty


@njit(cache=True)
def _seg_obstacle(o, a, b, r, iters, wit, p):
    """Clearance (m, a lower bound) of the capsule a -> b (radius r) from obstacle row o."""
    k = o[0]
    if k == BOX:
        t, f, slack = seg_golden(o, a, b, iters)
        x = lerp(a, b, t)
        n = _box(o, x[0], x[1], x[2])[1]
        _store(wit, p, x, (x[0] - f * n[0], x[1] - f * n[1], x[2] - f * n[2]), n, t, -2.0)
        return f - slack - r
    if k == HALFSPACE:
        da = point_obstacle(o, a[0], a[1], a[2])[0]
        db = point_obstacle(o, b[0], b[1], b[2])[0]
        t = 0.0 if da <= db else 1.0
        x = lerp(a, b, t)
        _store(wit, p, x, x, (o[Q], o[Q + 1], o[Q + 2]), t, -2.0)
        return min(da, db) - r
    if k == CAPSULE:
        s, t = segments_closest(a, b, (o[P], o[P + 1], o[P + 2]), (o[Q], o[Q + 1], o[Q + 2]))
        x, y = lerp(a, b, s), lerp((o[P], o[P + 1], o[P + 2]), (o[Q], o[Q + 1], o[Q + 2]), t)
    else:
        c = (o[P], o[P + 1], o[P + 2])
        s = segments_closest(a, b, c, c)[0]
        x, y = lerp(a, b, s), c
    n0, n1, n2, d = _unit(x[0] - y[0], x[1] - y[1], x[2] - y[2])
    _store(wit, p, x, y, (n0, n1, n2), s, -2.0)
    return d - o[RAD] - r


@njit(cache=True)
def _disc_obstacle(o, dr, iters, wit, p):
    """Clearance (m, a lower bound) of disc row dr from obstacle row o."""
    k = o[0]
    if k == BOX:
        x, f, slack = disc_golden(o, dr, iters)
        n = _box(o, x[0], x[1], x[2])[1]
        _store(wit, p, x, (x[0] - f * n[0], x[1] - f * n[1], x[2] - f * n[2]), n, -1.0, -2.0)
        return f - slack
    if k == HALFSPACE:
        zn = dr[Q] * o[Q] + dr[Q + 1] * o[Q + 1] + dr[Q + 2] * o[Q + 2]
        v0, v1, v2, s = _unit(o[Q] - zn * dr[Q], o[Q + 1] - zn * dr[Q + 1], o[Q + 2] - zn * dr[Q + 2])
        R = dr[RAD] if s > 0 else 0.0
        x = (dr[P] - R * v0, dr[P + 1] - R * v1, dr[P + 2] - R * v2)
        _store(wit, p, x, x, (o[Q], o[Q + 1], o[Q + 2]), -1.0, -2.0)
        return point_obstacle(o, x[0], x[1], x[2])[0]
    slack = 0.0
    if k == CAPSULE:
        a, b = (o[P], o[P + 1], o[P + 2]), (o[Q], o[Q + 1], o[Q + 2])
        t, _, slack = seg_golden(dr, a, b, iters)
        y = lerp(a, b, t)
    else:
        y = (o[P], o[P + 1], o[P + 2])
    x0, x1, x2, d = disc_near(dr, y[0], y[1], y[2])
    n0, n1, n2, _ = _unit(x0 - y[0], x1 - y[1], x2 - y[2])
    _store(wit, p, (x0, x1, x2), y, (n0, n1, n2), -1.0, -2.0)
    return d - slack - o[RAD]


@njit(cache=True)
def _self(i, j, S, SA, SB, srad, D, iters, wit, p):
    """Clearance (m, a lower bound) of body primitives i and j (< S: segments, else discs)."""
    slack = 0.0
    if i < S and j < S:
        a, b = (SA[i, 0], SA[i, 1], SA[i, 2]), (SB[i, 0], SB[i, 1], SB[i, 2])
        c, e = (SA[j, 0], SA[j, 1], SA[j, 2]), (SB[j, 0], SB[j, 1], SB[j, 2])
        s, t = segments_closest(a, b, c, e)
        x, y, tx, ty, r = lerp(a, b, s), lerp(c, e, t), s, t, srad[i] + srad[j]
    elif i < S:
        a, b = (SA[i, 0], SA[i, 1], SA[i, 2]), (SB[i, 0], SB[i, 1], SB[i, 2])
        tx, _, slack = seg_golden(D[j - S], a, b, iters)
        x = lerp(a, b, tx)
        y0, y1, y2, _ = disc_near(D[j - S], x[0], x[1], x[2])
        y, ty, r = (y0, y1, y2), -1.0, srad[i]
    else:
        x, _, slack = disc_golden(D[j - S], D[i - S], iters)
        y0, y1, y2, _ = disc_near(D[j - S], x[0], x[1], x[2])
        y, tx, ty, r = (y0, y1, y2), -1.0, -1.0, 0.0
    n0, n1, n2, d = _unit(x[0] - y[0], x[1] - y[1], x[2] - y[2])
    _store(wit, p, x, y, (n0, n1, n2), tx, ty)
    return d - slack - r


@njit(cache=True)
def _bound(i, S, SA, SB, srad, D):
    """Bounding sphere (centre 3-tuple, radius m) of body primitive i."""
    if i < S:
        c = (0.5 * (SA[i, 0] + SB[i, 0]), 0.5 * (SA[i, 1] + SB[i, 1]), 0.5 * (SA[i, 2] + SB[i, 2]))
        h = 0.5 * math.sqrt((SB[i, 0] - SA[i, 0]) ** 2 + (SB[i, 1] - SA[i, 1]) ** 2 + (SB[i, 2] - SA[i, 2]) ** 2)
        return c, h + srad[i]
    return (D[i - S, P], D[i - S, P + 1], D[i - S, P + 2]), D[i - S, RAD]


@njit(cache=True, inline="always")
def _plane_gap(i, j, is_obst, S, SA, SB, srad, D, cj, rj):
    """A lower bound (m) of the clearance of pair (i, j) from a disc's plane, -inf where none:
    a disc i against an obstacle's bounding sphere (centre cj, radius rj), a segment i against
    a disc j with both ends on one side of its plane, and two discs (disc b lies within
    R_b sqrt(1 - (n_a . n_b)^2) of its centre along n_a).  A disc's points are no nearer to
    anything than its plane is, so the bound holds; it culls pairs the bounding spheres of
    flat discs cannot."""
    if is_obst:
        if i < S or not rj < np.inf:
            return -np.inf
        d = D[i - S]
        return abs(d[Q] * (cj[0] - d[P]) + d[Q + 1] * (cj[1] - d[P + 1]) + d[Q + 2] * (cj[2] - d[P + 2])) - rj
    if j < S:
        return -np.inf
    e = D[j - S]
    if i < S:
        da = e[Q] * (SA[i, 0] - e[P]) + e[Q + 1] * (SA[i, 1] - e[P + 1]) + e[Q + 2] * (SA[i, 2] - e[P + 2])
        db = e[Q] * (SB[i, 0] - e[P]) + e[Q + 1] * (SB[i, 1] - e[P + 1]) + e[Q + 2] * (SB[i, 2] - e[P + 2])
        if not da * db > 0:
            return -np.inf
        return min(abs(da), abs(db)) - srad[i]
    d = D[i - S]
    c = d[Q] * e[Q] + d[Q + 1] * e[Q + 1] + d[Q + 2] * e[Q + 2]
    tilt = math.sqrt(max(1.0 - c * c, 0.0))
    w0, w1, w2 = e[P] - d[P], e[P + 1] - d[P + 1], e[P + 2] - d[P + 2]
    ga = abs(d[Q] * w0 + d[Q + 1] * w1 + d[Q + 2] * w2) - e[RAD] * tilt
    gb = abs(e[Q] * w0 + e[Q + 1] * w1 + e[Q + 2] * w2) - d[RAD] * tilt
    return max(ga, gb)


@njit(cache=True)
def pair_clearances(pairs, obst, S, SA, SB, srad, D, cull, fine_below, iters_seg, iters_disc, dist, exact, wit):
    """Clearances dist (Np,) (m, lower bounds) of ``pairs`` (Np, 3): (primitive i, j, is
    obstacle) with j an obstacle row of ``obst`` (K, ROW) or a primitive; witnesses into ``wit``
    (Np, WIT) where ``exact``; farther than ``cull`` (m) by bounding spheres or a disc's plane:
    that bound.  The golden-section searches (a segment against a box or a disc, a disc against
    a box, a capsule or a disc) run COARSE iterations first and again with ``iters_seg`` (or
    ``iters_disc``, nested) where that lower bound is below ``fine_below`` (m): a pair farther
    than that keeps its coarse lower bound (it gives no row, and no test compares it)."""
    P, K = S + D.shape[0], obst.shape[0]
    sph = np.empty((P + K, 4))  # the bounding spheres (centre, radius): the primitives', then the obstacles'
    for i in range(P):
        c, rad = _bound(i, S, SA, SB, srad, D)
        sph[i, 0], sph[i, 1], sph[i, 2], sph[i, 3] = c[0], c[1], c[2], rad
    for j in range(K):
        sph[P + j, 0], sph[P + j, 1], sph[P + j, 2], sph[P + j, 3] = obst[j, BC], obst[j, BC + 1], obst[j, BC + 2], \
            obst[j, BOUND]
    for p in range(pairs.shape[0]):  # (first every pair's sphere gap, in a loop without branches)
        i, j = pairs[p, 0], pairs[p, 1] + P * pairs[p, 2]
        gap = math.sqrt((sph[i, 0] - sph[j, 0]) ** 2 + (sph[i, 1] - sph[j, 1]) ** 2 + (sph[i, 2] - sph[j, 2]) ** 2) - \
            sph[i, 3] - sph[j, 3]
        dist[p] = gap
        exact[p] = not gap > cull
    for p in range(pairs.shape[0]):
        if not exact[p]:
            continue
        i, j, is_obst = pairs[p, 0], pairs[p, 1], pairs[p, 2]
        jj = j + P if is_obst else j
        cj, rj = (sph[jj, 0], sph[jj, 1], sph[jj, 2]), sph[jj, 3]
        gap = max(dist[p], _plane_gap(i, j, is_obst, S, SA, SB, srad, D, cj, rj))
        if gap > cull:
            dist[p], exact[p] = gap, False
            continue
        exact[p] = True
        nested = (i >= S and (not is_obst and j >= S or is_obst and obst[j, 0] == BOX))
        searched = nested or (is_obst and obst[j, 0] == BOX) or (not is_obst and j >= S) or \
            (is_obst and i >= S and obst[j, 0] == CAPSULE)
        for rep in range(2):
            it = COARSE if searched and rep == 0 else (iters_disc if nested else iters_seg)
            if i < S and is_obst:
                a, b = (SA[i, 0], SA[i, 1], SA[i, 2]), (SB[i, 0], SB[i, 1], SB[i, 2])
                dist[p] = _seg_obstacle(obst[j], a, b, srad[i], it, wit, p)
            elif is_obst:
                dist[p] = _disc_obstacle(obst[j], D[i - S], it, wit, p)
            else:
                dist[p] = _self(i, j, S, SA, SB, srad, D, it, wit, p)
            if not searched or dist[p] > fine_below:
                break


@njit(cache=True, inline="always")
def _rate_dot(n, x, m, j, V, W, o):
    """n . (V[m, j] + W[m, j] x (x - o_m))."""
    r0, r1, r2 = x[0] - o[m, 0], x[1] - o[m, 1], x[2] - o[m, 2]
    v0 = V[m, j, 0] + W[m, j, 1] * r2 - W[m, j, 2] * r1
    v1 = V[m, j, 1] + W[m, j, 2] * r0 - W[m, j, 0] * r2
    v2 = V[m, j, 2] + W[m, j, 0] * r1 - W[m, j, 1] * r0
    return n[0] * v0 + n[1] * v1 + n[2] * v2


@njit(cache=True)
def _add_rows(row, sign, n, x, t, prim, S, SB, smod, dmod, V, W, o):
    """row += sign n^T dx/dq of witness x of primitive ``prim`` (a segment at t, or a disc)."""
    dof = V.shape[1]
    if prim < S:
        k = smod[prim]
        for m in range(k):
            for j in range(dof):
                row[m * dof + j] += sign * _rate_dot(n, x, m, j, V, W, o)
        b = (SB[prim, 0], SB[prim, 1], SB[prim, 2])
        for j in range(dof):
            row[k * dof + j] += sign * t * _rate_dot(n, b, k, j, V, W, o)
    else:
        for m in range(dmod[prim - S] + 1):
            for j in range(dof):
                row[m * dof + j] += sign * _rate_dot(n, x, m, j, V, W, o)


@njit(cache=True)
def gradient_rows(pairs, rows, S, SB, smod, dmod, wit, V, W, o, G):
    """G[q] (N,) = d clearance / d poses of pairs[rows[q]] (their witnesses ``wit``)."""
    for q in range(rows.shape[0]):
        p = rows[q]
        G[q, :] = 0.0
        n = (wit[p, WN], wit[p, WN + 1], wit[p, WN + 2])
        x = (wit[p, WX], wit[p, WX + 1], wit[p, WX + 2])
        _add_rows(G[q], 1.0, n, x, wit[p, TX], pairs[p, 0], S, SB, smod, dmod, V, W, o)
        if not pairs[p, 2]:
            y = (wit[p, WY], wit[p, WY + 1], wit[p, WY + 2])
            _add_rows(G[q], -1.0, n, y, wit[p, TY], pairs[p, 1], S, SB, smod, dmod, V, W, o)

