"""Batched golden-section minimisation of convex functions over segments and discs.

A signed distance of a convex set is convex and 1-Lipschitz in the point, so its minimum over a
segment a -> b (a convex function of t in [0, 1]) or over a disc (convex in the disc's plane
coordinates (u, v)) is found by golden sections; the minimum found is a value the function
takes (so an upper bound of the true minimum), and the true minimum is at least that value
less the final bracket times the segment's length (:func:`segment_min`'s ``slack``), the
Lipschitz bound.  The disc's minimum is nested: over u of the minimum over v.
"""
import numpy as np

from ..tolerances import SCENE_DISC_GOLDEN_ITER, SCENE_GOLDEN_ITER

_G = (np.sqrt(5.0) - 1.0) / 2.0


def golden(fn, lo, hi, iters):
    """The minimiser t (P,) and minimum (P,) of convex fn(t (P,)) -> (P,) over [lo, hi] (P,),
    by ``iters`` golden sections (the ends are tried too), and the final bracket width (P,)."""
    lo, hi = np.array(lo, float), np.array(hi, float)
    x1, x2 = hi - _G * (hi - lo), lo + _G * (hi - lo)
    f1, f2 = fn(x1), fn(x2)
    for _ in range(iters):
        left = f1 <= f2
        hi, lo = np.where(left, x2, hi), np.where(left, lo, x1)
        xn = np.where(left, hi - _G * (hi - lo), lo + _G * (hi - lo))
        fn_ = fn(xn)
        x2, f2, x1, f1 = (np.where(left, x1, xn), np.where(left, f1, fn_),
                          np.where(left, xn, x2), np.where(left, fn_, f2))
    width = hi - lo
    t = np.where(f1 <= f2, x1, x2)
    f = np.minimum(f1, f2)
    return t, f, width


def segment_min(fn, a, b, iters=SCENE_GOLDEN_ITER):
    """The point (P, 3) of the segments a -> b (P, 3) where fn(points (P, 3)) -> (P,) (convex,
    1-Lipschitz) is least, its value (P,), and the slack (P,) (m): the true minimum is at least
    value - slack."""
    ab = b - a
    P = a.shape[0]
    t, f, width = golden(lambda t: fn(a + t[:, None] * ab), np.zeros(P), np.ones(P), iters)
    fa, fb = fn(a), fn(b)
    t = np.where(fa < f, 0.0, t)
    f = np.minimum(f, fa)
    t = np.where(fb < f, 1.0, t)
    f = np.minimum(f, fb)
    return a + t[:, None] * ab, f, width * np.linalg.norm(ab, axis=-1)


def disc_min(fn, center, e1, e2, radius, iters=SCENE_DISC_GOLDEN_ITER):
    """The point (P, 3) of the discs (centre (P, 3), in-plane unit axes e1, e2 (P, 3), radius
    (P,)) where convex 1-Lipschitz fn(points (P, 3)) -> (P,) is least, its value and the slack
    (m, as :func:`segment_min`; the nested search adds both brackets, with a factor 2 for the
    inexact inner minima)."""
    R = np.asarray(radius, float)

    def point(u, v):
        return center + u[:, None] * e1 + v[:, None] * e2

    def inner(u):
        w = np.sqrt(np.maximum(R * R - u * u, 0.0))
        return golden(lambda v: fn(point(u, v)), -w, w, iters)

    u, _, width_u = golden(lambda u: inner(u)[1], -R, R, iters)
    v, f, _ = inner(u)
    slack = 2.0 * (width_u + 2.0 * R * _G ** iters)
    return point(u, v), f, slack
