"""Distances between the arm's primitives and triangles, vectorised over (primitive, triangle)
rows with numpy (docs/redundancy.md, "Mesh obstacles").  All points in m_10, m.

- :func:`point_triangle`: the closest point of triangles to points (Ericson, *Real-Time
  Collision Detection* §5.1.5, by Voronoi regions);
- :func:`segment_segment`: the closest points of two segments (Ericson §5.1.9);
- :func:`segment_triangle`: the closest points of a segment and a triangle: zero where the
  segment crosses the triangle (Moller-Trumbore), else the least of its two end points against
  the triangle and the segment against the triangle's three edges (the closest pair of two
  convex polytopes lies on a vertex-face or an edge-edge pair);
- :func:`disc_triangle`: the closest points of a disc and a triangle: the least of the
  triangle's three edges against the disc (golden sections of the convex distance from the
  disc, a lower bound within their slack) and of the disc's rim points nearest the triangle's
  plane or on it (the extremes and zeros of the rim's height above the plane, closed forms)
  whose feet fall inside the triangle;
- :func:`winding_inside`: whether points are inside a closed mesh (the generalised winding
  number, Van Oosterom-Strackee solid angles; Jacobson et al. 2013).
"""
import numpy as np

from ..tolerances import SCENE_NORM_FLOOR
from .golden import segment_min
from .shapes import disc_distance


def _dot(u, v):
    return np.einsum("...i,...i", u, v)


def point_triangle(x, A, B, C):
    """The points (..., 3) of triangles A, B, C (..., 3) nearest points x (..., 3)."""
    ab, ac, ax = B - A, C - A, x - A
    d1, d2 = _dot(ab, ax), _dot(ac, ax)
    bx, cx = x - B, x - C
    d3, d4, d5, d6 = _dot(ab, bx), _dot(ac, bx), _dot(ab, cx), _dot(ac, cx)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    den = np.where(va + vb + vc != 0, va + vb + vc, 1.0)
    v, w = vb / den, vc / den                           # the face region (barycentric)
    out = A + v[..., None] * ab + w[..., None] * ac
    edges = ((vc <= 0) & (d1 >= 0) & (d3 <= 0), (vb <= 0) & (d2 >= 0) & (d6 <= 0),
             (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0))
    for (P, Q), on in zip(((A, B), (A, C), (B, C)), edges):   # edge regions
        pq = Q - P
        t = np.clip(_dot(x - P, pq) / np.maximum(_dot(pq, pq), SCENE_NORM_FLOOR), 0.0, 1.0)
        out = np.where(on[..., None], P + t[..., None] * pq, out)
    for P, on in ((A, (d1 <= 0) & (d2 <= 0)), (B, (d3 >= 0) & (d4 <= d3)), (C, (d6 >= 0) & (d5 <= d6))):
        out = np.where(on[..., None], P, out)                  # vertex regions
    return out


def segment_segment(p1, q1, p2, q2):
    """The closest points (x on p1 -> q1, y on p2 -> q2) (..., 3) of two segments."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f, c, b = _dot(d1, d1), _dot(d2, d2), _dot(d2, r), _dot(d1, r), _dot(d1, d2)
    den = a * e - b * b
    s = np.where(den > SCENE_NORM_FLOOR * np.maximum(a * e, 1.0),
                 np.clip((b * f - c * e) / np.where(den > 0, den, 1.0), 0.0, 1.0), 0.0)
    t = (b * s + f) / np.maximum(e, SCENE_NORM_FLOOR)
    s = np.where(t < 0, np.clip(-c / np.maximum(a, SCENE_NORM_FLOOR), 0.0, 1.0), s)
    s = np.where(t > 1, np.clip((b - c) / np.maximum(a, SCENE_NORM_FLOOR), 0.0, 1.0), s)
    t = np.clip(t, 0.0, 1.0)
    return p1 + s[..., None] * d1, p2 + t[..., None] * d2


def segment_crossing(p, q, A, B, C):
    """Where segments p -> q (..., 3) cross triangles A, B, C: (crosses (...,) bool, the point)."""
    d, e1, e2 = q - p, B - A, C - A
    h = np.cross(d, e2)
    det = _dot(e1, h)
    ok = np.abs(det) > SCENE_NORM_FLOOR
    inv = 1.0 / np.where(ok, det, 1.0)
    s = p - A
    u = inv * _dot(s, h)
    k = np.cross(s, e1)
    v, t = inv * _dot(d, k), inv * _dot(e2, k)
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0) & (t <= 1)
    return hit, p + t[..., None] * d


def segment_triangle(p, q, A, B, C):
    """Closest points of segments p -> q and triangles A, B, C (..., 3): x (segment), y
    (triangle), the distance (...,) (m, 0 where they cross) and ``crosses`` (...,) bool."""
    cand = [(p, point_triangle(p, A, B, C)), (q, point_triangle(q, A, B, C))]
    cand += [segment_segment(p, q, P, Q) for P, Q in ((A, B), (B, C), (C, A))]
    xs, ys = np.stack([c[0] for c in cand]), np.stack([c[1] for c in cand])
    k = np.argmin(np.linalg.norm(xs - ys, axis=-1), axis=0)
    x = np.take_along_axis(xs, k[None, ..., None], 0)[0]
    y = np.take_along_axis(ys, k[None, ..., None], 0)[0]
    hit, z = segment_crossing(p, q, A, B, C)
    x, y = np.where(hit[..., None], z, x), np.where(hit[..., None], z, y)
    return x, y, np.where(hit, 0.0, np.linalg.norm(x - y, axis=-1)), hit


def winding_inside(points, tri):
    """True where points (Q, 3) are inside the closed, consistently oriented mesh of triangles
    ``tri`` (T, 3, 3): the winding number (the solid angles' sum over 4 pi) above 1/2."""
    a, b, c = (tri[None, :, i] - np.asarray(points, float)[:, None] for i in range(3))
    la, lb, lc = (np.linalg.norm(v, axis=-1) for v in (a, b, c))
    num = _dot(a, np.cross(b, c))
    den = la * lb * lc + _dot(a, b) * lc + _dot(b, c) * la + _dot(c, a) * lb
    w = np.arctan2(num, den).sum(-1) / (2 * np.pi)
    return np.abs(w) > 0.5


def _inside_triangle(y, A, B, C):
    """True where points y (..., 3) of the triangles' planes lie in the triangles (barycentric)."""
    v0, v1, v2 = B - A, C - A, y - A
    d00, d01, d11, d20, d21 = _dot(v0, v0), _dot(v0, v1), _dot(v1, v1), _dot(v2, v0), _dot(v2, v1)
    den = d00 * d11 - d01 * d01
    v = (d11 * d20 - d01 * d21) / np.where(den > 0, den, 1.0)
    w = (d00 * d21 - d01 * d20) / np.where(den > 0, den, 1.0)
    return (den > 0) & (v >= 0) & (w >= 0) & (v + w <= 1)


def _rim_candidates(c, e1, e2, R, A, B, C):
    """The rim points (4, P, 3) of discs nearest the triangles' planes and on them, their
    distances (4, P) from the planes (inf where the foot is outside the triangle) and the feet."""
    nt = np.cross(B - A, C - A)
    nt = nt / np.maximum(np.linalg.norm(nt, axis=-1), SCENE_NORM_FLOOR)[..., None]
    h0, al, be = _dot(c - A, nt), _dot(e1, nt), _dot(e2, nt)
    rho = np.hypot(al, be)
    top = np.arctan2(be, al)
    cz = -h0 / np.maximum(R * rho, SCENE_NORM_FLOOR)
    ok = np.abs(cz) <= 1
    ac = np.arccos(np.clip(cz, -1.0, 1.0))
    th = np.stack([top, top + np.pi, top + ac, top - ac])
    x = c + R[..., None] * (np.cos(th)[..., None] * e1 + np.sin(th)[..., None] * e2)
    h = _dot(x - A, nt)
    y = x - h[..., None] * nt
    valid = _inside_triangle(y, A, B, C) & np.stack([np.ones_like(ok), np.ones_like(ok), ok, ok])
    return x, np.where(valid, np.abs(h), np.inf), y


def disc_triangle(c, z, e1, e2, R, A, B, C):
    """Closest points of discs (centres c, unit normals z, in-plane unit axes e1, e2 (P, 3),
    radii R (P,)) and triangles A, B, C (P, 3): x (disc), y (triangle), the distance (P,) (a
    value attained) and its slack (P,) (m: the true distance is at least distance - slack)."""
    fn = lambda q: disc_distance(q, c, z, R)[0]  # noqa: E731
    xs, fs, ss = [], [], []
    for P0, Q0 in ((A, B), (B, C), (C, A)):
        y, f, slack = segment_min(fn, P0, Q0)
        xs.append(disc_distance(y, c, z, R)[1])
        fs.append(f)
        ss.append(slack)
        xs[-1] = np.stack([xs[-1], y])
    rx, rf, ry = _rim_candidates(c, e1, e2, R, A, B, C)
    pairs = np.concatenate([np.stack(xs), np.stack([rx, ry], 1)])     # (7, 2, P, 3)
    f = np.concatenate([np.stack(fs), rf])
    slack = np.concatenate([np.stack(ss), np.zeros_like(rf)])
    k = np.argmin(f - slack, axis=0)
    pick = np.take_along_axis(pairs, k[None, None, :, None], 0)[0]
    return pick[0], pick[1], np.take_along_axis(f, k[None], 0)[0], np.take_along_axis(slack, k[None], 0)[0]
