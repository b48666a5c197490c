"""Curves of the end frame m_n1 in m_10, evaluated anywhere along them (docs/ik.md, "Paths").

A curve maps a parameter u in [0, 1] to a target (:mod:`.targets`): an end position (3,) (m),
or an end pose (4, 4) (m_n1 -> m_10) when the curve carries a rotation.  ``at(u)`` of (K,)
parameters gives (K, 3) or (K, 4, 4); ``samples(steps)`` is ``at`` of steps + 1 equal steps of u
(both ends included).  Sub-intervals of a path (:mod:`.clear_path`) are solved at ``at`` of
their mid-parameters, so every curve is defined between its samples too:

- :class:`LineCurve`: o(u) = a + u (b - a); the rotation slerped from the start's to the end's
  (R0 exp(u log(R0^T R1))), or held.
- :class:`CircleCurve`: a full circle c + r (cos 2 pi u e1 + sin 2 pi u e2) (:func:`.targets.circle_axes`),
  the rotation held.
- :class:`SplineCurve`: the natural cubic spline through waypoints (m), parametrised by chord
  length (u_j the share of the polyline's length up to waypoint j); the rotation slerped between
  the waypoints' rotations on each stretch u_j .. u_j+1, or one rotation held.
- :class:`PolylineCurve`: the straight stretches between given targets (one per 1 / (N - 1) of u),
  each a :class:`LineCurve`.
"""
from dataclasses import dataclass

import numpy as np

from ...errors import ShrmError
from .targets import _poses, _slerp, check_rotation, circle_axes


def _u(u):
    u = np.atleast_1d(np.asarray(u, float))
    if u.ndim != 1 or not np.all((u >= 0) & (u <= 1)):
        raise ShrmError("curve.at: the parameters u must be numbers in [0, 1]")
    return u


class _Curve:
    """The shared part: ``samples``, and poses of positions with the curve's rotation."""

    rotation = None

    def samples(self, steps):
        """Targets (steps + 1, 3) or (steps + 1, 4, 4) at u = k / steps."""
        if int(steps) < 1:
            raise ShrmError(f"curve.samples: steps must be >= 1, got {steps}")
        return self.at(np.linspace(0.0, 1.0, int(steps) + 1))

    def _frame(self, p, u):
        if self.rotation is None:
            return p
        return _poses(p, np.broadcast_to(self.rotation, (len(u), 3, 3)))


@dataclass(frozen=True)
class LineCurve(_Curve):
    """From ``start`` to ``end``: both positions (3,) (m) or both poses (4, 4)."""

    start: np.ndarray
    end: np.ndarray

    def at(self, u):
        u = _u(u)
        a, b = np.asarray(self.start, float), np.asarray(self.end, float)
        if a.shape != b.shape or a.shape not in ((3,), (4, 4)):
            raise ShrmError("LineCurve: start and end must both be positions (3,) or both poses (4, 4)")
        pa, pb = (a[:3, 3], b[:3, 3]) if a.ndim == 2 else (a, b)
        p = pa + u[:, None] * (pb - pa)
        return p if a.ndim == 1 else _poses(p, _slerp(a[:3, :3], b[:3, :3], u))


@dataclass(frozen=True)
class CircleCurve(_Curve):
    """About ``center`` (3,) (m) of ``radius`` (m) in the plane of ``normal`` (3,), counter-
    clockwise about it; ``rotation`` (3, 3) held, or None (positions)."""

    center: np.ndarray
    radius: float
    normal: np.ndarray = (0.0, 0.0, 1.0)
    rotation: np.ndarray = None

    def at(self, u):
        u = _u(u)
        e1, e2 = circle_axes(self.normal, "CircleCurve")
        t = np.where(u == 1.0, 0.0, 2.0 * np.pi * u)  # (the loop closes exactly, as circle_poses)
        p = np.asarray(self.center, float) + float(self.radius) * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)
        return self._frame(p, u)


@dataclass(frozen=True)
class SplineCurve(_Curve):
    """Through ``points`` (W, 3) (m, W >= 2, successive ones distinct); ``rotations`` (W, 3, 3)
    slerped between the waypoints, or ``rotation`` (3, 3) held, or neither (positions)."""

    points: np.ndarray
    rotations: np.ndarray = None
    rotation: np.ndarray = None

    def __post_init__(self):
        p = np.asarray(self.points, float)
        if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2 or not np.all(np.isfinite(p)):
            raise ShrmError(f"SplineCurve: the waypoints must be at least two finite points (W, 3) in m, got {p.shape}")
        chord = np.linalg.norm(np.diff(p, axis=0), axis=-1)
        if not np.all(chord > 0):
            raise ShrmError(f"SplineCurve: waypoint {int(np.argmin(chord)) + 2} repeats the one before")
        if self.rotations is not None:
            R = check_rotation(self.rotations, "rotations", "SplineCurve")
            if R.shape != (len(p), 3, 3):
                raise ShrmError(f"SplineCurve: give one rotation per waypoint ({len(p)}), got {R.shape[0]}")
        knots = np.concatenate([[0.0], np.cumsum(chord)]) / chord.sum()
        object.__setattr__(self, "points", p)
        object.__setattr__(self, "_knots", knots)

    def at(self, u):
        from scipy.interpolate import CubicSpline

        u = _u(u)
        pts = CubicSpline(self._knots, self.points, bc_type="natural")(u) if len(self.points) > 2 else \
            self.points[0] + u[:, None] * (self.points[1] - self.points[0])
        if self.rotations is None:
            return self._frame(pts, u)
        R = np.asarray(self.rotations, float)
        j = np.clip(np.searchsorted(self._knots, u, side="right") - 1, 0, len(self._knots) - 2)
        s = (u - self._knots[j]) / (self._knots[j + 1] - self._knots[j])
        turn = np.stack([_slerp(R[i], R[i + 1], s[k:k + 1])[0] for k, i in enumerate(j)])
        return _poses(pts, turn)


@dataclass(frozen=True)
class PolylineCurve(_Curve):
    """Straight stretches between ``targets`` (N, 3) or (N, 4, 4), N >= 2: target k at u = k / (N - 1)."""

    targets: np.ndarray

    def at(self, u):
        u = _u(u)
        t = np.asarray(self.targets, float)
        N = len(t)
        j = np.minimum((u * (N - 1)).astype(int), N - 2)
        s = u * (N - 1) - j
        return np.stack([LineCurve(t[i], t[i + 1]).at(s[k:k + 1])[0] for k, i in enumerate(j)])
