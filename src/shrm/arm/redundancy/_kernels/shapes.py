"""Compiled signed distances of points, segments and discs from convex shapes (m, m_10).

A shape is one packed row (:data:`ROW` floats; the layout below, declared once): its kind and
parameters.  Obstacles: sphere (centre P, radius RAD), capsule (ends P, Q, radius RAD), box
(centre P, half sizes Q, rotation ROT = R(m_10 <- box) row-major), half-space (point P, unit
normal Q: the free side is where it points).  The body's discs are rows too (centre P, unit
normal Q, radius RAD, in-plane unit axes E1, E2).  Every signed distance of a convex set is
convex and 1-Lipschitz in the point, so its minimum over a segment or a disc is found by golden
sections; the value found less the final bracket times the length (the Lipschitz bound) is a
lower bound of the true minimum (as :mod:`shrm.scene.golden`).  Spheres, capsules and
half-spaces against segments, and spheres and half-spaces against discs, have closed forms.
"""
import math

from numba import njit

from ....tolerances import SCENE_NORM_FLOOR

#: the packed row of a shape: kind, P (3), Q (3), RAD, ROT (9), E1 (3), E2 (3), BOUND (the
#: bounding-sphere radius about BC, inf for a half-space), BC (3)
KIND, P, Q, RAD, ROT, E1, E2, BOUND, BC = 0, 1, 4, 7, 8, 17, 20, 23, 24
ROW = 27
SPHERE, CAPSULE, BOX, HALFSPACE, DISC = 0, 1, 2, 3, 4

_G = (math.sqrt(5.0) - 1.0) / 2.0
_FLOOR = SCENE_NORM_FLOOR


@njit(cache=True, inline="always")
def _unit(x, y, z):
    d = math.sqrt(x * x + y * y + z * z)
    s = 1.0 / max(d, _FLOOR)
    return x * s, y * s, z * s, d


@njit(cache=True)
def _box(s, x0, x1, x2):
    """Signed distance of a point from box row s, and the outward unit normal (m_10)."""
    w0, w1, w2 = x0 - s[P], x1 - s[P + 1], x2 - s[P + 2]
    y = (s[ROT] * w0 + s[ROT + 3] * w1 + s[ROT + 6] * w2, s[ROT + 1] * w0 + s[ROT + 4] * w1 + s[ROT + 7] * w2,
         s[ROT + 2] * w0 + s[ROT + 5] * w1 + s[ROT + 8] * w2)
    q = (abs(y[0]) - s[Q], abs(y[1]) - s[Q + 1], abs(y[2]) - s[Q + 2])
    o0 = max(q[0], 0.0) * (1.0 if y[0] >= 0 else -1.0)
    o1 = max(q[1], 0.0) * (1.0 if y[1] >= 0 else -1.0)
    o2 = max(q[2], 0.0) * (1.0 if y[2] >= 0 else -1.0)
    n0, n1, n2, d = _unit(o0, o1, o2)
    if not d > 0:
        k = 0 if q[0] >= q[1] and q[0] >= q[2] else (1 if q[1] >= q[2] else 2)
        n0, n1, n2 = 0.0, 0.0, 0.0
        sg = 1.0 if y[k] >= 0 else -1.0
        if k == 0:
            n0 = sg
        elif k == 1:
            n1 = sg
        else:
            n2 = sg
        d = q[k]
    return d, (s[ROT] * n0 + s[ROT + 1] * n1 + s[ROT + 2] * n2, s[ROT + 3] * n0 + s[ROT + 4] * n1 + s[ROT + 5] * n2,
               s[ROT + 6] * n0 + s[ROT + 7] * n1 + s[ROT + 8] * n2)


@njit(cache=True)
def disc_near(s, x0, x1, x2):
    """The point of disc row s nearest a point, and their distance (m, >= 0)."""
    w0, w1, w2 = x0 - s[P], x1 - s[P + 1], x2 - s[P + 2]
    h = w0 * s[Q] + w1 * s[Q + 1] + w2 * s[Q + 2]
    p0, p1, p2 = w0 - h * s[Q], w1 - h * s[Q + 1], w2 - h * s[Q + 2]
    rho = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    f = s[RAD] / max(rho, _FLOOR) if rho > s[RAD] else 1.0
    y0, y1, y2 = s[P] + f * p0, s[P + 1] + f * p1, s[P + 2] + f * p2
    return y0, y1, y2, math.sqrt((x0 - y0) ** 2 + (x1 - y1) ** 2 + (x2 - y2) ** 2)


@njit(cache=True)
def point_value(s, x0, x1, x2):
    """The signed distance (m) of a point from a box or disc row s (the golden sections' function)."""
    if s[KIND] == BOX:
        return _box(s, x0, x1, x2)[0]
    return disc_near(s, x0, x1, x2)[3]


@njit(cache=True)
def seg_golden(s, a, b, iters):
    """min over the segment a -> b (3-tuples) of :func:`point_value`: (t, value, slack (m))."""
    ab0, ab1, ab2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    lo, hi = 0.0, 1.0
    t1, t2 = hi - _G, _G
    f1 = point_value(s, a[0] + t1 * ab0, a[1] + t1 * ab1, a[2] + t1 * ab2)
    f2 = point_value(s, a[0] + t2 * ab0, a[1] + t2 * ab1, a[2] + t2 * ab2)
    for _ in range(iters):
        if f1 <= f2:
            hi, t2, f2 = t2, t1, f1
            t1 = hi - _G * (hi - lo)
            f1 = point_value(s, a[0] + t1 * ab0, a[1] + t1 * ab1, a[2] + t1 * ab2)
        else:
            lo, t1, f1 = t1, t2, f2
            t2 = lo + _G * (hi - lo)
            f2 = point_value(s, a[0] + t2 * ab0, a[1] + t2 * ab1, a[2] + t2 * ab2)
    t, f = (t1, f1) if f1 <= f2 else (t2, f2)
    fa, fb = point_value(s, a[0], a[1], a[2]), point_value(s, b[0], b[1], b[2])
    if fa < f:
        t, f = 0.0, fa
    if fb < f:
        t, f = 1.0, fb
    return t, f, (hi - lo) * math.sqrt(ab0 * ab0 + ab1 * ab1 + ab2 * ab2)


@njit(cache=True)
def _disc_inner(s, d, u, iters):
    """min over v of point_value(s, disc d's point (u, v)) (golden): (v, value, bracket)."""
    w = math.sqrt(max(d[RAD] * d[RAD] - u * u, 0.0))
    c0, c1, c2 = d[P] + u * d[E1], d[P + 1] + u * d[E1 + 1], d[P + 2] + u * d[E1 + 2]
    lo, hi = -w, w
    v1, v2 = hi - _G * (hi - lo), lo + _G * (hi - lo)
    f1 = point_value(s, c0 + v1 * d[E2], c1 + v1 * d[E2 + 1], c2 + v1 * d[E2 + 2])
    f2 = point_value(s, c0 + v2 * d[E2], c1 + v2 * d[E2 + 1], c2 + v2 * d[E2 + 2])
    for _ in range(iters):
        if f1 <= f2:
            hi, v2, f2 = v2, v1, f1
            v1 = hi - _G * (hi - lo)
            f1 = point_value(s, c0 + v1 * d[E2], c1 + v1 * d[E2 + 1], c2 + v1 * d[E2 + 2])
        else:
            lo, v1, f1 = v1, v2, f2
            v2 = lo + _G * (hi - lo)
            f2 = point_value(s, c0 + v2 * d[E2], c1 + v2 * d[E2 + 1], c2 + v2 * d[E2 + 2])
    return (v1, f1) if f1 <= f2 else (v2, f2)


@njit(cache=True)
def disc_golden(s, d, iters):
    """min over disc row d of point_value(s, .) by nested golden sections: (point (3-tuple),
    value, slack (m): both brackets, the inner twice, as :func:`shrm.scene.golden.disc_min`)."""
    R = d[RAD]
    lo, hi = -R, R
    u1, u2 = hi - _G * (hi - lo), lo + _G * (hi - lo)
    f1, f2 = _disc_inner(s, d, u1, iters)[1], _disc_inner(s, d, u2, iters)[1]
    for _ in range(iters):
        if f1 <= f2:
            hi, u2, f2 = u2, u1, f1
            u1 = hi - _G * (hi - lo)
            f1 = _disc_inner(s, d, u1, iters)[1]
        else:
            lo, u1, f1 = u1, u2, f2
            u2 = lo + _G * (hi - lo)
            f2 = _disc_inner(s, d, u2, iters)[1]
    u = u1 if f1 <= f2 else u2
    v, f = _disc_inner(s, d, u, iters)
    x = (d[P] + u * d[E1] + v * d[E2], d[P + 1] + u * d[E1 + 1] + v * d[E2 + 1],
         d[P + 2] + u * d[E1 + 2] + v * d[E2 + 2])
    return x, f, 2.0 * ((hi - lo) + 2.0 * R * _G ** iters)


@njit(cache=True)
def segments_closest(a, b, c, e):
    """Parameters (s, t) in [0, 1] of the closest points of segments a -> b and c -> e
    (3-tuples; Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1 = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    d2 = (e[0] - c[0], e[1] - c[1], e[2] - c[2])
    r = (a[0] - c[0], a[1] - c[1], a[2] - c[2])
    A = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2]
    E = d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2]
    F = d2[0] * r[0] + d2[1] * r[1] + d2[2] * r[2]
    if A <= _FLOOR and E <= _FLOOR:
        return 0.0, 0.0
    if A <= _FLOOR:
        return 0.0, min(max(F / E, 0.0), 1.0)
    C = d1[0] * r[0] + d1[1] * r[1] + d1[2] * r[2]
    if E <= _FLOOR:
        return min(max(-C / A, 0.0), 1.0), 0.0
    Bd = d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2]
    den = A * E - Bd * Bd
    s = min(max((Bd * F - C * E) / den, 0.0), 1.0) if den > 0 else 0.0
    t = (Bd * s + F) / E
    if t < 0.0:
        t, s = 0.0, min(max(-C / A, 0.0), 1.0)
    elif t > 1.0:
        t, s = 1.0, min(max((Bd - C) / A, 0.0), 1.0)
    return s, t


@njit(cache=True, inline="always")
def lerp(a, b, t):
    return a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])


@njit(cache=True)
def point_obstacle(s, x0, x1, x2):
    """Signed distance (m) of a point from obstacle row s and the unit normal (out of it)."""
    k = s[KIND]
    if k == BOX:
        return _box(s, x0, x1, x2)
    if k == HALFSPACE:
        return (x0 - s[P]) * s[Q] + (x1 - s[P + 1]) * s[Q + 1] + (x2 - s[P + 2]) * s[Q + 2], (s[Q], s[Q + 1], s[Q + 2])
    if k == CAPSULE:
        a, b = (s[P], s[P + 1], s[P + 2]), (s[Q], s[Q + 1], s[Q + 2])
        t = segments_closest((x0, x1, x2), (x0, x1, x2), a, b)[1]
        y = lerp(a, b, t)
    else:
        y = (s[P], s[P + 1], s[P + 2])
    n0, n1, n2, d = _unit(x0 - y[0], x1 - y[1], x2 - y[2])
    return d - s[RAD], (n0, n1, n2)
