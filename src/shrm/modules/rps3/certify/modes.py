"""One proven mode per proven real root t1 of the exact univariate, and its pose as balls."""
import numpy as np

from ..candidates import leg_angle_choices
from .exact import flint_module
from .krawczyk import krawczyk, newton

#: Newton steps at each precision before the Krawczyk test
_NEWTON_STEPS = 8
#: Krawczyk steps narrowing a proven box
_REFINE_STEPS = 8


def mode_boxes(L, l, legs, q, root, prec):
    """The proven boxes (each 3 arb, theta_j), pairwise disjoint, of the modes above the real
    root ``root`` (arb, t1) of module L, l, legs (floats; q = (L, l, [r_j]) as fmpq) at ``prec``
    bits: Newton from each of the four float angle pairs (theta_2, theta_3) of the root, then
    Krawczyk on a box of radius 2^(-prec/2) whose t1 = tan(theta_1/2) must lie in the root's
    enclosure."""
    fl = flint_module()
    t1 = float(root.mid())
    found = []
    for th in leg_angle_choices(np.float64(L), np.float64(l), np.asarray(legs, float), np.float64(t1)):
        if not np.all(np.isfinite(th)):
            continue
        x = newton(*q, [fl.arb(float(t)) for t in th], _NEWTON_STEPS)
        box = krawczyk(*q, x, fl.arb(2) ** (-(prec // 2)))
        if box is None or not fl.arb.tan(box[0] / 2).overlaps(root):
            continue
        box = _refine(q, box)
        if not any(_same(fl, box, other) for other in found):
            found.append(box)
    return found


def _refine(q, box):
    """The proven box narrowed by repeated Krawczyk steps on itself (each result holds the one
    solution of the box it came from), _REFINE_STEPS at most."""
    for _ in range(_REFINE_STEPS):
        r = max(x.rad() for x in box)
        nxt = krawczyk(*q, box, r * 1.5 if r > 0 else r)
        if nxt is None or max(x.rad() for x in nxt) >= r / 2:
            return box if nxt is None else nxt
        box = nxt
    return box


def _same(fl, a, b):
    """Whether boxes a, b of angles may hold the same point modulo 2 pi (else: disjoint)."""
    two_pi = 2 * fl.arb.pi()
    for x, y in zip(a, b):
        d = x - y
        k = round(float(d.mid()) / (2 * np.pi))
        if not (d - k * two_pi).contains(0):
            return False
    return True


def no_real_mode(q, root):
    """True when no real leg angles lie above the root (arb, t1): the side E_12 (or E_31), a
    line in (cos theta_k, sin theta_k), provably misses the unit circle over the root's ball."""
    fl = flint_module()
    L, l, r = q
    th1 = 2 * fl.arb.atan(root)
    c1, s1 = fl.arb.cos(th1), fl.arb.sin(th1)
    for k in (1, 2):
        a, b = 3 * L * r[k] + r[0] * r[k] * c1, -2 * r[0] * r[k] * s1
        d = 3 * L * L + r[0] * r[0] + r[k] * r[k] - 3 * l * l + 3 * L * r[0] * c1
        if (d * d - a * a - b * b) > 0:
            return True
    return False


def twisted_sign(q, box):
    """3 L + sum_j r_j cos theta_j over the box (arb): > 0 upright, < 0 twisted."""
    fl = flint_module()
    L, _, r = q
    return 3 * L + sum(r[j] * fl.arb.cos(box[j]) for j in range(3))


def _atan2(fl, s, c):
    """atan2(s, c) as a ball, across the cut at pi when the ball straddles it."""
    if c.upper() < 0 and s.contains(0):
        return fl.arb.atan2(-s, -c) + fl.arb.pi()
    return fl.arb.atan2(s, c)


def pose_balls(q, box, sign):
    """(Z, beta, lambda) as balls of the mode in ``box`` for the signed platform radius sign * l."""
    fl = flint_module()
    L, l, r = q
    ls = l * sign
    h = fl.arb(3).sqrt() / 2
    U = [(h, fl.arb(-0.5)), (fl.arb(0), fl.arb(1)), (-h, fl.arb(-0.5))]
    B = []
    for j in range(3):
        a = L + r[j] * fl.arb.cos(box[j])
        B.append((a * U[j][0], a * U[j][1], r[j] * fl.arb.sin(box[j])))
    p = [sum(B[j][i] for j in range(3)) / 3 for i in range(3)]
    ex = [(B[0][i] - B[2][i]) / (fl.arb(3).sqrt() * ls) for i in range(3)]
    ey = [(B[1][i] - p[i]) / ls for i in range(3)]
    ez = [ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]]
    beta = _atan2(fl, -ez[1], ez[2])
    lam = fl.arb.atan2(ez[0], (ez[1] * ez[1] + ez[2] * ez[2]).sqrt())
    return p[2], beta, lam
