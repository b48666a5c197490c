"""Exact module data and the exact univariate P(t1) over Q (python-flint), as derivation/rps3.md.

The sides G_jk are built from the same formula as :func:`..polynomial.side_biquadratic`, in
exact rationals (fmpq_mpoly in t1, t2, t3); P = Res_t2(G_12, Res_t3(G_23, G_31)).
"""
import importlib
from fractions import Fraction

from ....errors import MissingExtraError


def flint_module():
    """The ``flint`` module, or MissingExtraError naming the ``certify`` extra."""
    try:
        return importlib.import_module("flint")
    except ImportError as e:
        raise MissingExtraError("python-flint", "certify") from e


def fmpq(x):
    """The float x as an exact flint rational."""
    fl = flint_module()
    f = Fraction(float(x))
    return fl.fmpq(f.numerator, f.denominator)


def _side(L, l, rj, rk, tj, tk):
    """(1 + tj^2)(1 + tk^2) E_jk (:mod:`..polynomial`) as an exact polynomial."""
    one_j, one_k = 1 + tj * tj, 1 + tk * tk
    cj, ck, sj, sk = 1 - tj * tj, 1 - tk * tk, 2 * tj, 2 * tk
    K = 3 * L * L + rj * rj + rk * rk - 3 * l * l
    return K * one_j * one_k + 3 * L * rj * cj * one_k + 3 * L * rk * one_j * ck + rj * rk * cj * ck - 2 * rj * rk * sj * sk


def exact_univariate(L, l, legs):
    """P(t1) (fmpq_poly) of the module L, l, legs (floats, m, taken exactly)."""
    fl = flint_module()
    ctx = fl.fmpq_mpoly_ctx.get(("t1", "t2", "t3"), "lex")
    t1, t2, t3 = ctx.gens()
    Lq, lq = fmpq(L), fmpq(l)
    r = [fmpq(x) for x in legs]
    G12, G23, G31 = _side(Lq, lq, r[0], r[1], t1, t2), _side(Lq, lq, r[1], r[2], t2, t3), _side(Lq, lq, r[2], r[0], t3, t1)
    P = G12.resultant(G23.resultant(G31, "t3"), "t2")
    coeffs = [fl.fmpq(0)] * (P.degrees()[0] + 1)
    for (e1, _, _), c in zip(P.monoms(), P.coeffs()):
        coeffs[e1] = c
    return fl.fmpq_poly(coeffs)


def real_roots(P):
    """The real roots of P: (list of (arb enclosure, multiplicity)), proven (arb's isolation
    gives a real root an imaginary part exactly 0)."""
    return [(z.real, m) for z, m in P.complex_roots() if z.imag.is_zero()]
