"""Proven enclosures of all roots of the integer polynomial in w (flint acb boxes).

Fast route: float roots (companion eigenvalues of the float polynomial) validated one by one
by the Krawczyk test in complex ball arithmetic.  For a box X around a point m and y close to
1/p'(m), K(X) = m - y p(m) + (1 - y p'(X)) (X - m) contains every zero of p in X, and
K(X) inside the interior of X proves exactly one zero in X (Krawczyk; for analytic p the mean
value form holds with p'(X) a convex enclosure of p' over X).  A box centred on the real axis
holds, with a root, its conjugate: exactly one root there is a real root.  One root of each
conjugate pair is validated, the other is its mirror image.  Pairwise disjoint boxes whose
count (with mirrors) is the degree contain every root, each once: all roots are simple.

When that fails (clusters, multiple roots, a poor float root) the roots come from flint's
rigorous isolation (``fmpz_poly.complex_roots``, squarefree factorisation inside), with
multiplicities.  Real roots are then those returned with an exactly zero imaginary part.
"""
import math

import numpy as np

from ..tolerances import CERTIFY_BOX_FACTOR, CERTIFY_REAL_SEED
from ._flint import flint_module


class Root:
    """One root of p: ``box`` (acb, proven to hold it and no other root of p), ``mult``
    (multiplicity), ``real`` (proven real: the box is symmetric about the real axis)."""

    __slots__ = ("box", "mult", "real")

    def __init__(self, box, mult, real):
        self.box, self.mult, self.real = box, mult, real


def krawczyk(fl, p, dp, m, rad, real):
    """The Krawczyk test of acb_poly p (derivative dp) on the box of half-width ``rad`` (float)
    about the exact point m (acb); True proves exactly one root of p in that box."""
    X = fl.acb(fl.arb(m.real.mid(), rad), fl.arb(0 if real else m.imag.mid(), rad))
    d = dp(m)
    if d.rad() > 0 and d.contains(0):
        return None
    y = fl.acb(1) / fl.acb(complex(d.mid()))
    K = m - y * p(m) + (1 - y * dp(X)) * (X - m)
    return X if X.contains_interior(K) else None


def _validate_one(fl, p, dp, z, gap):
    """A proven box about the float root z (None if the test fails); gap: float distance to the
    nearest other float root."""
    real = abs(z.imag) <= CERTIFY_REAL_SEED * abs(z)
    m = fl.acb(z.real) if real else fl.acb(z.real, z.imag)
    d = dp(m)
    if not d.contains(0):  # one Newton step from the float root (at most doubles its digits)
        m = (m - p(m) / d).mid()
        m = fl.acb(m.real) if real else m
        d = dp(m)
    step = float((p(m) / d).abs_upper()) if not d.contains(0) else math.inf
    floor = math.ldexp(max(abs(z), 1.0), -fl.ctx.prec + 4)
    rad = CERTIFY_BOX_FACTOR * max(step, floor)
    if not rad < gap / 2:
        return None
    X = krawczyk(fl, p, dp, m, rad, real)
    return None if X is None else Root(X, 1, real)


def validate_float_roots(p, zs, prec):
    """Proven simple roots of fmpz_poly p from float approximations zs (deg p,) complex, or
    None when the fast route fails (see the module docstring)."""
    fl = flint_module()
    n = p.degree()
    if len(zs) != n:
        return None
    with fl.ctx.workprec(prec):
        return _validate(fl, p, np.asarray(zs, dtype=complex), n)


def _validate(fl, p, zs, n):
    ap = fl.acb_poly(p)
    dp = ap.derivative()
    dist = np.abs(zs[:, None] - zs[None, :]) + np.diag(np.full(n, np.inf))
    gap = dist.min(1)
    out, done = [], np.zeros(n, bool)
    for i in np.argsort(np.abs(zs.imag), kind="stable"):
        if done[i]:
            continue
        z = zs[i]
        if z.imag < 0 and abs(z.imag) > CERTIFY_REAL_SEED * abs(z):
            continue  # its conjugate partner (imag > 0) is validated and mirrored
        r = _validate_one(fl, ap, dp, z, gap[i])
        if r is None:
            return None
        done[i] = True
        out.append(r)
        if not r.real:
            j = int(np.argmin(np.abs(zs - z.conjugate()) + np.where(done, np.inf, 0.0)))
            done[j] = True
            out.append(Root(r.box.conjugate(), 1, False))
    if len(out) != n or not _disjoint([r.box for r in out]):
        return None
    return out


def _disjoint(boxes):
    """No two boxes overlap (flint's test, on the pairs whose float mids are not already
    farther apart than twice the sum of their float half-widths)."""
    mid = np.array([complex(b.mid()) for b in boxes])
    rad = np.array([max(float(b.real.rad()), float(b.imag.rad())) for b in boxes])
    near = np.abs(mid[:, None] - mid[None, :]) <= 2 * (rad[:, None] + rad[None, :]) * np.sqrt(2)
    i, j = np.nonzero(np.triu(near, 1))
    return all(not boxes[a].overlaps(boxes[b]) for a, b in zip(i, j))


def isolate_roots(p, prec):
    """Proven roots of fmpz_poly p with multiplicities by flint's rigorous isolation."""
    fl = flint_module()
    with fl.ctx.workprec(prec):
        roots = p.complex_roots()
    return [Root(fl.acb(z), int(mult), fl.acb(z).imag == 0) for z, mult in roots]


def refine_real_root(p, root, prec):
    """The real simple root ``root`` of p enclosed in a box of relative width about 2**-prec
    (Newton at ``prec`` bits, then a Krawczyk proof with its real interval inside the old box's);
    None on failure."""
    fl = flint_module()
    with fl.ctx.workprec(prec):
        ap = fl.arb_poly(p)
        dp = ap.derivative()
        x = root.box.real.mid()
        for _ in range(int(math.log2(max(prec, 2))) + 2):
            d = dp(x)
            if d.contains(0):
                return None
            x = (x - ap(x) / d).mid()
        step = float((ap(x) / dp(x)).abs_upper())
        rad = CERTIFY_BOX_FACTOR * max(step, math.ldexp(max(abs(float(x.mid())), 1.0), -prec + 4))
        X = krawczyk(fl, fl.acb_poly(p), fl.acb_poly(p).derivative(), fl.acb(x), rad, True)
    # X (centred on the real axis) holds exactly one root, real by symmetry; inside the old
    # box's real interval it is that box's root (an isolated root's box is exactly real: its
    # imaginary part is 0, so the real parts are compared)
    if X is None or not root.box.real.contains(X.real):
        return None
    return Root(X, 1, True)
