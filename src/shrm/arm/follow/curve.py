"""The leader curve of follow-the-leader (docs/redundancy.md): a polyline in the arm's base frame
m_10 (m), parametrised by arc length s (m) from the base origin o_0.

The tip's path is given as points (N, 3); the curve starts at o_0 (the straight segment from o_0
to the first point is prepended when that point is farther than FOLLOW_BASE_GAP), so the
retracted arm stands on it.  Points along the curve are interpolated linearly between vertices;
tangents are unit vectors interpolated between the vertices' tangents (the mean of the two
segments' directions at an inner vertex), so they turn continuously along s.
"""
from dataclasses import dataclass

import numpy as np

from ...errors import ShrmError
from ...tolerances import FOLLOW_BASE_GAP, SCENE_NORM_FLOOR


def _unit(v):
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), SCENE_NORM_FLOOR)


@dataclass(frozen=True)
class LeaderCurve:
    """A polyline from the base origin.

    points : (N, 3)   vertices, m, m_10; points[0] is the base origin o_0 = 0
    s : (N,)          arc length of each vertex (m), increasing from 0
    tangents : (N, 3) unit tangents at the vertices
    """

    points: np.ndarray
    s: np.ndarray
    tangents: np.ndarray

    @classmethod
    def from_tip_path(cls, path, where="follow_the_leader"):
        """The curve of a tip path (N, 3) (m, m_10): o_0, then the path (module docstring); a
        ShrmError of one line for a path that is not finite points (..., 3) or that repeats one."""
        p = np.asarray(path, float)
        if p.ndim != 2 or p.shape[1] != 3 or len(p) < 1 or not np.all(np.isfinite(p)):
            raise ShrmError(f"{where}: the tip path must be finite points (N, 3) in m, got shape {p.shape}")
        if np.linalg.norm(p[0]) > FOLLOW_BASE_GAP:
            p = np.vstack([np.zeros(3), p])
        seg = np.linalg.norm(np.diff(p, axis=0), axis=-1)
        if len(p) < 2 or not np.all(seg > FOLLOW_BASE_GAP):
            k = int(np.argmin(seg)) + 1 if len(seg) else 0
            raise ShrmError(f"{where}: the tip path repeats a point (vertex {k} of the curve from the base); "
                            "give distinct successive points")
        d = _unit(np.diff(p, axis=0))
        t = np.vstack([d[:1], _unit(d[:-1] + d[1:]), d[-1:]]) if len(d) > 1 else np.vstack([d, d])
        return cls(p, np.concatenate([[0.0], np.cumsum(seg)]), t)

    @property
    def length(self):
        """The curve's arc length (m)."""
        return float(self.s[-1])

    def _locate(self, sigma):
        sigma = np.minimum(np.maximum(np.asarray(sigma, float), 0.0), self.length)   # (np.clip: slow on small arrays)
        k = np.minimum(np.maximum(np.searchsorted(self.s, sigma, side="right") - 1, 0), len(self.s) - 2)
        u = (sigma - self.s[k]) / (self.s[k + 1] - self.s[k])
        return k, u[..., None]

    def at(self, sigma):
        """Points (..., 3) and unit tangents (..., 3) at arc lengths sigma (...) (m; clipped to the
        curve)."""
        k, u = self._locate(sigma)
        x = (1 - u) * self.points[k] + u * self.points[k + 1]
        return x, _unit((1 - u) * self.tangents[k] + u * self.tangents[k + 1])

    def distance(self, x, near=None, window=None):
        """Distance (...,) (m) of points x (..., 3) (m_10) from the polyline: the least over its
        segments (exact); with arc lengths ``near`` (...,) (m) and ``window`` (int), over the
        segments within ``window`` of the one at ``near`` (an upper bound of the exact one,
        cheaper on long curves)."""
        x = np.asarray(x, float)
        if near is not None and window is not None and len(self.s) > 2 * window + 2:
            k, _ = self._locate(near)
            idx = np.minimum(np.maximum(k[..., None] + np.arange(-window, window + 1), 0), len(self.s) - 2)
            a, b = self.points[idx], self.points[idx + 1]
            ab = b - a
            w = x[..., None, :] - a
            t = np.minimum(np.maximum(np.sum(w * ab, -1) / np.sum(ab * ab, -1), 0.0), 1.0)
            return np.min(np.linalg.norm(w - t[..., None] * ab, axis=-1), axis=-1)
        a, b = self.points[:-1], self.points[1:]
        ab = b - a
        w = x[..., None, :] - a
        t = np.clip(np.einsum("...si,si->...s", w, ab) / np.einsum("si,si->s", ab, ab), 0.0, 1.0)
        return np.min(np.linalg.norm(w - t[..., None] * ab, axis=-1), axis=-1)
