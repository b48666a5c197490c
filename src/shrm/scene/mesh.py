"""Triangle-mesh obstacles (docs/redundancy.md, "Mesh obstacles"), in the arm's base frame m_10 (m).

:class:`Mesh` holds vertices and faces; :func:`load_mesh` reads an STL, OBJ or PLY file with
``trimesh`` (the ``scene`` extra, imported only here).  :func:`segments_vs_mesh` and
:func:`discs_vs_mesh` give the body primitives' signed distances from a mesh, their witness
points and normals, for :func:`shrm.scene.clearances`:

- each (primitive, triangle) row is culled first: a triangle whose bounding sphere is farther
  than the nearest triangle's first vertex cannot hold the minimum, and a primitive farther than
  the cull distance from every triangle is given that lower bound (not ``exact``);
- a segment against a triangle is a closed form (:func:`.mesh_distance.segment_triangle`);  a disc
  against a triangle is :func:`.mesh_distance.disc_triangle` (golden sections along the
  triangle's edges, a lower bound within their slack, and closed forms on the disc's rim);
- penetration: a primitive crossing the surface has distance 0 (so its clearance is minus its
  radius: <= 0, not a depth), its normal the crossed triangle's, turned towards its outside
  side where just one side is inside, else away from its shorter side; a primitive wholly
  inside a closed mesh (every edge shared by two faces in
  opposite directions; the winding number of one of its points) has minus its distance from the
  surface (the least depth of its points, not the greatest).  An open mesh has no inside.
"""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ShrmError
from ..tolerances import SCENE_NORM_FLOOR
from .mesh_distance import disc_triangle, point_triangle, segment_triangle, winding_inside
from .shapes import closest_on_segment, disc_distance

#: the file types :func:`load_mesh` reads (trimesh's loaders)
MESH_SUFFIXES = (".stl", ".obj", ".ply")


def _closed(faces):
    """True when every directed edge of ``faces`` (T, 3) appears once and its reverse once."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    fwd = np.unique(e, axis=0)
    if len(fwd) != len(e):
        return False
    rev = np.unique(e[:, ::-1], axis=0)
    return bool(np.array_equal(fwd, np.unique(np.concatenate([fwd, rev]), axis=0)))


@dataclass(frozen=True, eq=False)
class Mesh:
    """A triangle mesh: ``vertices`` (V, 3) m in m_10, ``faces`` (T, 3) vertex indices,
    ``name`` (its file, for messages).  ``closed`` (computed): watertight and consistently
    oriented, so it has an inside."""

    vertices: np.ndarray
    faces: np.ndarray
    name: str = "mesh"
    kind = "mesh"

    def __post_init__(self):
        v, f = np.asarray(self.vertices, float), np.asarray(self.faces)
        if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3 or not len(f):
            raise ShrmError(f"{self.name}: a mesh needs vertices (V, 3) and at least one triangle, got "
                            f"{v.shape} vertices and {f.shape} faces")
        if not np.all(np.isfinite(v)):
            raise ShrmError(f"{self.name}: the mesh has non-finite vertex coordinates")
        if f.dtype.kind not in "iu" or f.min() < 0 or f.max() >= len(v):
            raise ShrmError(f"{self.name}: face indices must be integers in [0, {len(v)})")
        v, inv = np.unique(v, axis=0, return_inverse=True)       # one vertex per point (STL soups)
        f = inv.reshape(-1)[f]
        f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 2] != f[:, 0])]
        if not len(f):
            raise ShrmError(f"{self.name}: the mesh has no triangle of three distinct vertices")
        tri = v[f]
        centre = tri.mean(1)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f)
        object.__setattr__(self, "_tri", tri)
        object.__setattr__(self, "_spheres", (centre, np.linalg.norm(tri - centre[:, None], axis=-1).max(1)))
        object.__setattr__(self, "closed", _closed(f))

    @property
    def triangles(self):
        """(T, 3, 3) the triangles' corners (m, m_10)."""
        return self._tri

    def bounding_sphere(self):
        lo, hi = self.vertices.min(0), self.vertices.max(0)
        c = 0.5 * (lo + hi)
        return c, float(np.linalg.norm(self.vertices - c, axis=-1).max())

    def signed_distance(self, points):
        """Distance (...,) (m) of points (..., 3) from the surface, negative inside a closed mesh,
        and the unit normal (..., 3) along which it grows."""
        x = np.asarray(points, float)
        flat = x.reshape(-1, 3)
        T = self._tri
        y = point_triangle(flat[:, None], T[None, :, 0], T[None, :, 1], T[None, :, 2])
        d = np.linalg.norm(flat[:, None] - y, axis=-1)
        k = np.argmin(d, axis=1)
        d, y = d[np.arange(len(flat)), k], y[np.arange(len(flat)), k]
        s = np.where(winding_inside(flat, T), -1.0, 1.0) if self.closed else np.ones(len(flat))
        n = s[:, None] * (flat - y) / np.maximum(d, SCENE_NORM_FLOOR)[:, None]
        return (s * d).reshape(x.shape[:-1]), n.reshape(x.shape)


def load_mesh(file, base=None, scale=1.0, rotation=None, translation=(0.0, 0.0, 0.0), where="mesh"):
    """The :class:`Mesh` of an STL, OBJ or PLY ``file`` (relative to the directory ``base``),
    its vertices mapped to m_10 as rotation @ (scale * v) + translation; a ShrmError of one line
    when trimesh is missing or the file is missing, unreadable, empty or not finite."""
    path = Path(base or ".") / file
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise ShrmError(f"{where}.file: {path}: expected a mesh file ({', '.join(MESH_SUFFIXES)})")
    if not path.is_file():
        raise ShrmError(f"{where}.file: no such mesh file {path}")
    try:
        import trimesh
    except ImportError:
        raise ShrmError(f"{where}: mesh obstacles need trimesh: pip install 'shrm[scene]'") from None
    try:
        m = trimesh.load(str(path), force="mesh", process=False)
        v, f = np.asarray(m.vertices, float), np.asarray(m.faces, int)
    except Exception as e:  # trimesh's loaders raise many kinds on a bad file
        why = str(e).splitlines()[0] if str(e).strip() else type(e).__name__
        raise ShrmError(f"{where}.file: cannot read mesh {path}: {why}") from None
    if not len(f):
        raise ShrmError(f"{where}.file: {path}: the mesh has no triangles")
    if not np.all(np.isfinite(v)):
        raise ShrmError(f"{where}.file: {path}: the mesh has non-finite vertex coordinates")
    R = np.eye(3) if rotation is None else np.asarray(rotation, float)
    return Mesh(scale * v @ R.T + np.asarray(translation, float), f, f"{where}.file {path}")


def _candidates(mesh, centre, radius, cull, inside, dist):
    """The (primitive, triangle) rows to compute: (rows p, rows t), the least lower bound (P,) and
    which primitives are computed (P,) bool.  ``centre`` (P, 3), ``radius`` (P,): the
    primitives' bounding spheres, each centre a point of its primitive; ``dist(points (Q, P, 3))``
    -> (Q, P) the distances of points from the primitives.  A primitive whose sphere is farther
    than ``cull`` from the mesh's is not computed; else a triangle is kept when the distance of
    its bounding sphere from the primitive (a lower bound) is at most the least distance of a
    triangle's first vertex (an upper bound of the minimum)."""
    mc, mr = mesh.bounding_sphere()
    least = np.linalg.norm(centre - mc, axis=-1) - radius - mr        # the whole mesh's bound first
    near = np.flatnonzero((least <= cull) | inside)
    tc, tr = mesh._spheres
    lb = dist(np.broadcast_to(tc[:, None], (len(tc), len(near), 3)), near).T - tr[None]     # (near, T)
    ub = dist(np.broadcast_to(mesh._tri[:, None, 0], (len(tc), len(near), 3)), near).min(0)
    if len(near):
        least[near] = np.maximum(least[near], lb.min(1))
    need = (least <= cull) | inside
    p, t = np.nonzero((lb <= ub[:, None]) & need[near, None])
    return near[p], t, least, need


def _least(p, value, P):
    """For each of P primitives, the row of ``p`` (R,) with the least ``value`` (R,) (-1: none)."""
    order = np.lexsort((value, p))
    first = np.ones(len(order), bool)
    first[1:] = p[order][1:] != p[order][:-1]
    best = np.full(P, -1)
    best[p[order][first]] = order[first]
    return best


def _crossing_normal(T, x, sides, sides_in):
    """The unit normals (R, 3) of triangles T (R, 3, 3) crossed at x (R, 3) by primitives with two
    points ``sides`` (R, 2, 3) on either side, ``sides_in`` (R, 2) bool whether each is inside
    the mesh: turned towards the side that is outside when just one is (the step pulls the
    primitive out), else away from the shorter side (the step pulls that side back through)."""
    nt = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
    nt /= np.maximum(np.linalg.norm(nt, axis=-1), SCENE_NORM_FLOOR)[:, None]
    h = np.einsum("rki,ri->rk", sides - x[:, None], nt)
    short = np.where(np.abs(h[:, 0]) <= np.abs(h[:, 1]), h[:, 0], h[:, 1])
    out = np.where(sides_in[:, 0], h[:, 1], h[:, 0])
    up = np.where(sides_in[:, 0] != sides_in[:, 1], out >= 0, short < 0)
    return np.where(up[:, None], nt, -nt)


def _finish(x, y, f, slack, crossing, inside, lb, need, sides, tri):
    """Per primitive: witness x (P, 3), signed value (P,), slack (P,), unit normal (P, 3), exact;
    ``inside`` (P, 3) bool: its reference point, then its two ``sides`` (P, 2, 3) inside the
    mesh; ``tri`` (P, 3, 3) its nearest triangle."""
    u = (x - y) / np.maximum(np.linalg.norm(x - y, axis=-1), SCENE_NORM_FLOOR)[:, None]
    s = np.where(inside[:, 0] & ~crossing, -1.0, 1.0)
    n = s[:, None] * u
    if crossing.any():
        n[crossing] = _crossing_normal(tri[crossing], x[crossing], sides[crossing], inside[crossing, 1:])
    value = np.where(need, np.where(crossing, 0.0, s * f), lb)
    return x, value, np.where(need & (s > 0), slack, 0.0), n, need


def segments_vs_mesh(mesh, a, b, cull):
    """Witnesses x (P, 3) on segments a -> b (P, 3) (m, m_10), their signed distances from
    ``mesh`` (P,) (m, no radius; a lower bound where not ``exact``), slack (P,) (0: closed
    form), unit normals (P, 3) and ``exact`` (P,) bool (module docstring)."""
    P = len(a)
    if not P:
        return _empty()
    centre, radius = 0.5 * (a + b), 0.5 * np.linalg.norm(b - a, axis=-1)
    inside = _inside(mesh, np.stack([a, a, b], 1))

    def dist(x, rows):
        a_, b_ = a[rows], b[rows]
        return np.linalg.norm(x - (a_ + closest_on_segment(x, a_, b_)[..., None] * (b_ - a_)), axis=-1)
    p, t, lb, need = _candidates(mesh, centre, radius, cull, inside[:, 0], dist)
    T = mesh._tri[t]
    x, y, d, hit = segment_triangle(a[p], b[p], T[:, 0], T[:, 1], T[:, 2])
    best = _least(p, d, P)
    x_, y_, f = np.zeros((P, 3)), np.zeros((P, 3)), np.zeros(P)
    ok = best >= 0
    x_[ok], y_[ok], f[ok] = x[best[ok]], y[best[ok]], d[best[ok]]
    crossing = np.zeros(P, bool)
    crossing[ok] = hit[best[ok]]
    tri = np.zeros((P, 3, 3))
    tri[ok] = T[best[ok]]
    return _finish(x_, y_, f, np.zeros(P), crossing, inside, lb, need & ok, np.stack([a, b], 1), tri)


def discs_vs_mesh(mesh, c, z, e1, e2, R, cull):
    """As :func:`segments_vs_mesh` for discs (centres, unit normals z, in-plane axes e1, e2 (P,
    3), radii (P,)): :func:`.mesh_distance.disc_triangle`, its slack taken off."""
    P = len(c)
    if not P:
        return _empty()
    sides = np.stack([c + R[:, None] * z, c - R[:, None] * z], 1)
    inside = _inside(mesh, np.concatenate([c[:, None], sides], 1))
    p, t, lb, need = _candidates(mesh, c, R, cull, inside[:, 0],
                                 lambda x, rows: disc_distance(x, c[rows], z[rows], R[rows])[0])
    T = mesh._tri[t]
    x, y, f, slack = disc_triangle(c[p], z[p], e1[p], e2[p], R[p], T[:, 0], T[:, 1], T[:, 2])
    best = _least(p, f - slack, P)
    ok = best >= 0
    x_, y_, f_, s_ = np.zeros((P, 3)), np.zeros((P, 3)), np.zeros(P), np.zeros(P)
    x_[ok], y_[ok], f_[ok], s_[ok] = x[best[ok]], y[best[ok]], f[best[ok]], slack[best[ok]]
    crossing = ok & (f_ - s_ <= 0)
    tri = np.zeros((P, 3, 3))
    tri[ok] = T[best[ok]]
    return _finish(x_, y_, f_, s_, crossing, inside, lb, need & ok, sides, tri)


def _empty():
    return np.zeros((0, 3)), np.zeros(0), np.zeros(0), np.zeros((0, 3)), np.zeros(0, bool)


def _inside(mesh, points):
    """(P, 3) bool: points (P, 3, 3) (three per primitive) inside the closed mesh (False for an
    open one, and outside the mesh's bounding box)."""
    shape = points.shape[:-1]
    points = points.reshape(-1, 3)
    out = np.zeros(len(points), bool)
    if not mesh.closed:
        return out.reshape(shape)
    lo, hi = mesh.vertices.min(0), mesh.vertices.max(0)
    near = np.flatnonzero(np.all((points >= lo) & (points <= hi), axis=-1))
    if len(near):
        out[near] = winding_inside(points[near], mesh._tri)
    return out.reshape(shape)
