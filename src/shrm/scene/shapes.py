"""Convex obstacles and their signed distance functions, in the arm's base frame m_10 (m).

Each obstacle is a frozen dataclass with ``signed_distance(points)``: the signed distance (...,)
(m; negative inside) of points (..., 3) in m_10 and its gradient (..., 3) (the outward unit
normal at the nearest surface point).  Every signed distance of a convex set is a convex
function of the point, so its minimum over a segment or a disc is found by golden sections
(:mod:`shrm.scene.golden`).
"""
from dataclasses import dataclass

import numpy as np

from ..tolerances import SCENE_NORM_FLOOR


def _unit(v, eps=SCENE_NORM_FLOOR):
    """v (..., 3) over its norm, and the norm (...,) (a zero vector: itself, 0)."""
    d = np.linalg.norm(v, axis=-1)
    return v / np.maximum(d, eps)[..., None], d


def closest_on_segment(x, a, b):
    """The parameter t (...,) in [0, 1] of the point of the segments a -> b (..., 3) nearest x."""
    ab = b - a
    den = np.einsum("...i,...i", ab, ab)
    t = np.einsum("...i,...i", x - a, ab) / np.where(den > 0, den, 1.0)
    return np.clip(np.where(den > 0, t, 0.0), 0.0, 1.0)


@dataclass(frozen=True)
class Sphere:
    """A ball: ``center`` (3,) m in m_10, ``radius`` m."""

    center: np.ndarray
    radius: float
    kind = "sphere"

    def signed_distance(self, points):
        n, d = _unit(np.asarray(points, float) - self.center)
        return d - self.radius, n

    def bounding_sphere(self):
        return np.asarray(self.center, float), float(self.radius)


@dataclass(frozen=True)
class Capsule:
    """The points within ``radius`` (m) of the segment ``a`` -> ``b`` (3,) (m, m_10)."""

    a: np.ndarray
    b: np.ndarray
    radius: float
    kind = "capsule"

    def signed_distance(self, points):
        x = np.asarray(points, float)
        t = closest_on_segment(x, self.a, self.b)
        n, d = _unit(x - (self.a + t[..., None] * (self.b - self.a)))
        return d - self.radius, n

    def bounding_sphere(self):
        return 0.5 * (self.a + self.b), 0.5 * float(np.linalg.norm(self.b - self.a)) + self.radius


@dataclass(frozen=True)
class Box:
    """An oriented box: ``center`` (3,) m, edge lengths ``size`` (3,) m along its own axes,
    ``rotation`` R(m_10 <- box) (3, 3)."""

    center: np.ndarray
    size: np.ndarray
    rotation: np.ndarray
    kind = "box"

    def signed_distance(self, points):
        y = (np.asarray(points, float) - self.center) @ self.rotation  # box coordinates
        q = np.abs(y) - 0.5 * self.size
        out = np.maximum(q, 0.0)
        n_out, d_out = _unit(np.sign(y) * out)
        k = np.argmax(q, axis=-1)
        inside = np.take_along_axis(q, k[..., None], -1)[..., 0]
        n_in = np.where(np.arange(3) == k[..., None], np.where(y >= 0, 1.0, -1.0), 0.0)
        is_out = d_out > 0
        d = np.where(is_out, d_out, inside)
        n = np.where(is_out[..., None], n_out, n_in)
        return d, n @ self.rotation.T

    def bounding_sphere(self):
        return np.asarray(self.center, float), 0.5 * float(np.linalg.norm(self.size))


@dataclass(frozen=True)
class HalfSpace:
    """The points behind the plane through ``point`` (3,) m with unit ``normal`` (3,): the free
    side is where the normal points."""

    point: np.ndarray
    normal: np.ndarray
    kind = "halfspace"

    def signed_distance(self, points):
        x = np.asarray(points, float)
        d = (x - self.point) @ self.normal
        return d, np.broadcast_to(self.normal, x.shape)

    def bounding_sphere(self):
        return None  # (unbounded: never culled)


def disc_distance(x, center, normal, radius):
    """Distance (...,) (m, >= 0) of points x (..., 3) from discs (..., centre, unit normal (3,),
    radius), and the nearest disc points (..., 3)."""
    w = x - center
    h = np.einsum("...i,...i", w, normal)
    wp = w - h[..., None] * normal
    rho = np.linalg.norm(wp, axis=-1)
    s = np.where(rho > radius, radius / np.maximum(rho, SCENE_NORM_FLOOR), 1.0)
    near = center + s[..., None] * wp
    return np.linalg.norm(x - near, axis=-1), near


def stacked(obstacles):
    """Obstacles of one kind (a list) as per-row parameter arrays, for :func:`row_distance`."""
    kind = obstacles[0].kind
    if kind == "sphere":
        return kind, dict(c=np.array([o.center for o in obstacles]), r=np.array([o.radius for o in obstacles]))
    if kind == "capsule":
        return kind, dict(a=np.array([o.a for o in obstacles]), b=np.array([o.b for o in obstacles]),
                          r=np.array([o.radius for o in obstacles]))
    return kind, dict(c=np.array([o.center for o in obstacles]), R=np.array([o.rotation for o in obstacles]),
                      h=0.5 * np.array([o.size for o in obstacles]))


def row_distance(kind, prm, x, normal=False):
    """Signed distances (P,) of points x (P, 3) from the obstacles of rows of ``prm`` (each
    array's rows matched to x's; :func:`stacked`), and with ``normal`` the unit outward normals."""
    if kind == "sphere":
        w = x - prm["c"]
        d = np.sqrt(np.einsum("pi,pi->p", w, w))
        return (d - prm["r"], w / np.maximum(d, SCENE_NORM_FLOOR)[:, None]) if normal else d - prm["r"]
    if kind == "capsule":
        a, b = prm["a"], prm["b"]
        w = x - (a + closest_on_segment(x, a, b)[:, None] * (b - a))
        d = np.sqrt(np.einsum("pi,pi->p", w, w))
        return (d - prm["r"], w / np.maximum(d, SCENE_NORM_FLOOR)[:, None]) if normal else d - prm["r"]
    y = np.einsum("pi,pij->pj", x - prm["c"], prm["R"])
    q = np.abs(y) - prm["h"]
    out = np.maximum(q, 0.0)
    d = np.sqrt(np.einsum("pi,pi->p", out, out)) + np.minimum(q.max(-1), 0.0)
    if not normal:
        return d
    n = np.stack([Box(c, 2 * h, R).signed_distance(xi)[1] for c, h, R, xi in zip(prm["c"], prm["h"], prm["R"], x)]) \
        if len(x) else np.zeros((0, 3))
    return d, n
