"""Back-substitution of a proven real root to its assembly mode in ball arithmetic (r1 != r3).

Units of L throughout: z = Z/L, l = l/L, R_j = r_j**2/L**2 (exact rationals, :mod:`.exact`).
The equations are the derivation's (derivation/resultant.py, docs/certification.md):
(7b) the line 2 l z s - 2 l c = P(z) in (c, s) = (cos beta, sin beta), P = R2 - z**2 - 1 - l**2;
(sum) cos lambda = Q(z) - c, Q = (3 (z**2 + 1 + l**2) - S) / (3 l);
(7a) sqrt(3) l (2 z c - s) sin lambda = R3 - R1, squared: g3 = (1 - (Q - c)**2)(2 z c - s)**2 - d / (3 l**2) = 0.

Why a simple real root z of the polynomial is exactly one mode when d = (R3 - R1)**2 > 0: the
polynomial is the resultant in t = tan(beta/2) of (7b) and g3, so a root z has a common
(complex) t; for real z a non-real common t comes with its conjugate and a zero of order two,
and two common t give order two as well: a simple root has exactly one common point (c, s),
real, on the unit circle (t infinite is beta = pi).  There g3 = 0 with d > 0 forces
|Q - c| < 1 and 2 z c - s != 0, so cos lambda = Q - c and sin lambda from (7a) are one lambda.
Which of the line's two points on the circle it is, is decided here: the one whose g3 ball
holds 0 (the other's must exclude it, or both points coincide within the balls).
"""
import math

from ._flint import flint_module


def _branch(fl, z, c, s, Q, e):
    """(beta, lambda) balls of the point (c, s) of root z, or None when g3 there excludes 0
    (not the mode); ``e`` = (l, R3 - R1, d) as balls."""
    lr, dR, d = e
    k = 2 * z * c - s
    cl = Q - c
    g3 = (1 - cl * cl) * k * k - d / (3 * lr * lr)
    if not g3.contains(0):
        return None
    if k.contains(0):
        return "undecided"
    sl = dR / (fl.arb(3).sqrt() * lr * k)
    return angle(fl, c, s), angle(fl, cl, sl)


def angle(fl, c, s):
    """atan2(s, c) as a ball for a point known to lie on the unit circle, across the cut at
    pi: near (-1, 0) it is pi + atan2(-s, -c) (the mid may then lie a little beyond pi; the
    caller wraps the reported mid into (-pi, pi])."""
    if c.upper() < 0 and s.contains(0):
        return fl.arb.atan2(-s, -c) + fl.arb.pi()
    return fl.arb.atan2(s, c)


def mode_of_root(em, w, prec):
    """The mode (z, beta, lambda) as arb balls (z = Z/L > 0, the root's positive square root)
    of the proven simple real root w > 0 (arb) of ExactModule em with d > 0, at ``prec`` bits;
    None when the balls are too wide to decide (raise the precision)."""
    fl = flint_module()
    with fl.ctx.workprec(prec):
        lr = fl.arb(em.l)
        R1, R2, R3 = (fl.arb(x) for x in em.R)
        z = w.sqrt()
        P = R2 - w - 1 - lr * lr
        Q = (3 * (w + 1 + lr * lr) - fl.arb(em.S)) / (3 * lr)
        n0, n1 = -2 * lr, 2 * lr * z
        nn = n0 * n0 + n1 * n1
        h = (1 - P * P / nn).nonnegative_part().sqrt()
        sq = nn.sqrt()
        u0, u1 = -n1 / sq, n0 / sq
        p0, p1 = n0 * (P / nn), n1 * (P / nn)
        e = (lr, R3 - R1, fl.arb(em.d))
        bp = _branch(fl, z, p0 + h * u0, p1 + h * u1, Q, e)
        bm = _branch(fl, z, p0 - h * u0, p1 - h * u1, Q, e)
    if bp == "undecided" or bm == "undecided" or (bp is None and bm is None):
        return None
    if bp is not None and bm is not None:
        # both points hold g3 = 0 within the balls: decided only if they are one point
        if not (bp[0].overlaps(bm[0]) and bp[1].overlaps(bm[1])):
            return None
        return z, bp[0].union(bm[0]), bp[1].union(bm[1])
    b = bp if bp is not None else bm
    return z, b[0], b[1]


def zero_root_modes(em):
    """The modes at z = 0 when w = 0 is a simple root (d > 0): exact (c, s**2) from (7b) at
    z = 0; two modes (c, +-s) when s**2 > 0 and g3 = 0 there (exact rational test), else none.
    Returns a list of (c, s2, sign) with sign the sign of s."""
    lr = em.l
    c = -(em.R[1] - 1 - lr * lr) / (2 * lr)
    s2 = 1 - c * c
    if s2 <= 0:
        return []
    Q = (3 * (1 + lr * lr) - em.S) / (3 * lr)
    if (1 - (Q - c) ** 2) * s2 != em.d / (3 * lr * lr):
        return []
    return [(c, s2, 1), (c, s2, -1)]


def zero_mode_balls(em, c, s2, sign, prec):
    """(z, beta, lambda) balls of a mode at z = 0 from zero_root_modes."""
    fl = flint_module()
    with fl.ctx.workprec(prec):
        lr = fl.arb(em.l)
        cb = fl.arb(c)
        sb = sign * fl.arb(s2).sqrt()
        sl = fl.arb(em.R[2] - em.R[0]) / (fl.arb(3).sqrt() * lr * (-sb))
        cl = fl.arb((3 * (1 + em.l * em.l) - em.S) / (3 * em.l)) - cb
        return fl.arb(0), angle(fl, cb, sb), angle(fl, cl, sl)


def wrap_mid(x):
    """A float angle mid wrapped into (-pi, pi]."""
    y = math.remainder(x, 2 * math.pi)
    return math.pi if y == -math.pi else y
