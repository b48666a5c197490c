"""Certified boxes: real or not, their conjugates, and the distinct ones among them.

A box is a polydisc {x in C^8 : |x_l - m_l| <= rho} holding exactly one solution of the real
system F (:mod:`.krawczyk`).  Centred on a real point it is its own conjugate, so its solution
x equals conj(x): real.  A box with |Im m_l| > rho for some l misses the reals: its solution
is not real, and conj(box) holds exactly one solution, conj(x) (a second certified box for
free).  Two boxes with |m_l - m'_l| > rho + rho' for some l are disjoint: different solutions.
Two that overlap hold one solution when the box about m of radius max(rho, |m - m'| + rho')
(which holds both) passes the test: then they are one solution; otherwise the pair is
unresolved.
"""
from dataclasses import dataclass

import numpy as np

from .krawczyk import MU, round_up, holds


@dataclass
class Boxes:
    """Certified boxes: mids (n, 8) complex, radii (n,), real (n,) bool, bounds (a, c, h) (n, 8)
    each (for re-tests at other radii), source (n,) int: the approximation each came from."""

    mid: np.ndarray
    rho: np.ndarray
    real: np.ndarray
    a: np.ndarray
    c: np.ndarray
    h: np.ndarray
    source: np.ndarray

    def take(self, idx):
        """The boxes idx."""
        return Boxes(*(getattr(self, f)[idx] for f in ("mid", "rho", "real", "a", "c", "h", "source")))


def misses_reals(mid, rho):
    """Whether each box (mid (k, 8), rho (k,)) misses the reals: some |Im m_l| > rho (bool (k,))."""
    return np.any(np.abs(mid.imag) > round_up(rho)[:, None], axis=1)


def with_conjugates(b):
    """The boxes b followed by the conjugates of the non-real ones (same radius, same bounds)
    that are disjoint from every box of b (a conjugate box that meets one is, but for a
    degenerate case, that box's solution: dropping it loses nothing proven)."""
    c = b.take(np.flatnonzero(~b.real))
    c.mid = np.conj(c.mid)
    new = ~np.any(~_disjoint(c, b), axis=1) if len(b.rho) else np.zeros(0, bool)
    c = c.take(np.flatnonzero(new))
    return Boxes(*(np.concatenate([getattr(b, f), getattr(c, f)]) for f in ("mid", "rho", "real", "a", "c", "h", "source")))


def _disjoint(b1, b2):
    """(n1, n2) bool: box i of b1 and box j of b2 provably disjoint."""
    d = np.abs(b1.mid[:, None, :] - b2.mid[None, :, :]) * (1 - MU)
    return np.any(d > round_up(b1.rho[:, None] + b2.rho[None, :])[:, :, None], axis=2)


def disjoint(b):
    """(n, n) bool: boxes i, j provably disjoint (the diagonal False)."""
    return _disjoint(b, b)


def _same(b, i, j):
    """Whether the box about mid_j of radius max(rho_j, |mid_i - mid_j| + rho_i) passes the test
    (then boxes i and j hold one and the same solution)."""
    r = max(b.rho[j], float(round_up(np.max(np.abs(b.mid[i] - b.mid[j])) + b.rho[i])))
    return bool(holds(b.a[j:j + 1], b.c[j:j + 1], b.h[j:j + 1], np.array([r]))[0])


def distinct(b):
    """(kept (n,) bool, duplicate_of (n,) int, unresolved (n,) bool): the boxes kept are
    pairwise disjoint; a box not kept is either a proven duplicate of the kept box
    duplicate_of[i], or overlaps a kept box without proof that it is the same solution
    (unresolved).  Earlier boxes are preferred."""
    n = len(b.rho)
    dis = disjoint(b)
    kept, dup, unres = np.zeros(n, bool), np.full(n, -1), np.zeros(n, bool)
    if np.all(dis | np.eye(n, dtype=bool)):
        return ~kept, dup, unres
    for i in range(n):
        clash = [j for j in np.flatnonzero(kept) if not dis[i, j]]
        if not clash:
            kept[i] = True
            continue
        j = clash[0]
        if len(clash) == 1 and (_same(b, i, j) or _same(b, j, i)):
            dup[i] = j
        else:
            unres[i] = True
    return kept, dup, unres
