"""The forward kinematics of a 2-UPS/PS+RPS module as a polynomial system (for Bertini).

Paper Eqs. 6-7: the squared leg lengths expanded from Eq. 5 with the geometry of
:mod:`shrm.conventions`, in five unknowns x = (z, cb, sb, cl, sl): z = Z/L, cb, sb = cos,
sin beta and cl, sl = cos, sin lambda, with cb**2 + sb**2 = 1 and cl**2 + sl**2 = 1.  Legs 1
and 3 enter as their half sum (degree 2) and half difference (degree 3), so the total degree is
2 * 3 * 2 * 2 * 2 = 48.  Every coefficient is exact: the sizes and legs (doubles) as
rationals, sqrt(3) as the solver's own square root.
"""
from fractions import Fraction

import numpy as np

from .conventions import SQRT3

VARIABLES = ("z", "cb", "sb", "cl", "sl")


def leg_polynomials(x, L, l, legs, coef=float, sqrt3=None):
    """The five polynomials of a module's forward kinematics (paper Eqs. 6-7, over L**2).

    With z = Z/L, rho = l/L and q_j = r_j/L (pure numbers), the squared legs of
    :func:`shrm.modules.ups_ps_rps.ik.legs_squared_cs` over L**2 are
    common +- odd (legs 1, 3) and leg2, where

    - common = 1 + rho**2 + z**2 - rho cb / 2 - 3 rho cl / 2 - z rho sb
    - odd = sqrt(3) (rho sb sl / 2 - z rho sl cb)
    - leg2 = 1 + rho**2 + z**2 - 2 rho cb + 2 z rho sb

    Parameters
    ----------
    x : sequence of 5 numbers, solver variables or texts
        (z, cb, sb, cl, sl): Z/L, cos beta, sin beta, cos lambda, sin lambda (pure numbers).
    L, l : float
        Base and platform circumradii (m).
    legs : sequence of 3 float
        Leg lengths (r1, r2, r3) (m).
    coef : callable
        Turns an exact rational (a ``fractions.Fraction``) into a coefficient: ``float`` to
        evaluate numbers, a solver coefficient to build expressions.
    sqrt3 : number or solver node, optional
        sqrt(3) in the arithmetic of x (default: the float).

    Returns
    -------
    polys : tuple of 5
        (common - (q1**2 + q3**2)/2, odd - (q1**2 - q3**2)/2, leg2 - q2**2, cb**2 + sb**2 - 1,
        cl**2 + sl**2 - 1): all zero at an assembly mode (pure numbers).
    """
    z, cb, sb, cl, sl = x
    if sqrt3 is None:
        sqrt3 = SQRT3
    Lq = Fraction(L)
    rho = Fraction(l) / Lq
    q1, q2, q3 = (Fraction(r) / Lq for r in legs)
    half = Fraction(1, 2)
    base = coef(1 + rho * rho)
    common = (base + z * z - coef(half * rho) * cb - coef(3 * half * rho) * cl - coef(rho) * z * sb
              - coef(half * (q1 * q1 + q3 * q3)))
    odd = sqrt3 * (coef(half * rho) * sb * sl - coef(rho) * z * sl * cb) - coef(half * (q1 * q1 - q3 * q3))
    leg2 = base + z * z - coef(2 * rho) * cb + coef(2 * rho) * z * sb - coef(q2 * q2)
    one = coef(Fraction(1))
    return common, odd, leg2, cb * cb + sb * sb - one, cl * cl + sl * sl - one


class _Text(str):
    """An expression as text that composes with + - * like the solver's nodes (no
    simplification, parenthesised, so the text evaluates in the same order of operations)."""

    def _op(self, other, op, swap=False):
        a, b = (other, self) if swap else (self, other)
        return _Text(f"({a} {op} {b})")

    def __add__(self, o):
        return self._op(o, "+")

    def __radd__(self, o):
        return self._op(o, "+", True)

    def __sub__(self, o):
        return self._op(o, "-")

    def __rsub__(self, o):
        return self._op(o, "-", True)

    def __mul__(self, o):
        return self._op(o, "*")

    def __rmul__(self, o):
        return self._op(o, "*", True)


def _rational(f):
    f = Fraction(f)
    return _Text(f"q({f.numerator}, {f.denominator})")


def polynomial_system(L, l, legs):
    """:meth:`shrm.modules.base.ModuleType.polynomial_system` of one module (L, l (m), legs (3,) (m)):
    (VARIABLES, the five equations of :func:`leg_polynomials` as text, to_pose)."""
    eqs = leg_polynomials([_Text(v) for v in VARIABLES], L, l, legs, coef=_rational,
                          sqrt3=_Text("sqrt(3)"))
    L = float(L)

    def to_pose(x):
        """(Z, beta, lambda) of a solution x (5,) (its real part), and True: every real
        solution is a real pose."""
        r = np.asarray(x, complex).real
        return np.array([L * r[0], np.arctan2(r[2], r[1]), np.arctan2(r[4], r[3])]), True

    return VARIABLES, tuple(str(e) for e in eqs), to_pose
