"""An exact oracle for the number of real assembly modes of a 3-RPS module (dyadic data).

Shares no code with shrm.modules.rps3: the sides are written here from the geometry
(u_j . u_k = -1/2 for j != k), over Q (python-flint fmpq_mpoly), t1 and t3 are eliminated
(the solver eliminates t3 and t2), and the real roots of the univariate in t2 are counted
exactly (arb's root isolation of the squarefree part, which proves a root real by giving
it an imaginary part exactly 0).
"""
from fractions import Fraction

import flint

CTX = flint.fmpq_mpoly_ctx.get(("t1", "t2", "t3"), "lex")
T = CTX.gens()


def _q(x):
    f = Fraction(x)
    return flint.fmpq(f.numerator, f.denominator)


def side(L, l, rj, rk, tj, tk):
    """|B_j - B_k|^2 - 3 l^2 times (1 + tj^2)(1 + tk^2), B_j = (X_j u_j + Y_j z) / (1 + tj^2)."""
    pj, pk = 1 + tj * tj, 1 + tk * tk
    Xj, Xk = L * pj + rj * (1 - tj * tj), L * pk + rk * (1 - tk * tk)
    Yj, Yk = 2 * rj * tj, 2 * rk * tk
    a, b = pk * Xj, pj * Xk
    e = a * a + b * b + a * b + (pk * Yj - pj * Yk) ** 2 - 3 * l * l * pj * pj * pk * pk
    q = e / (pj * pk)
    assert q * pj * pk == e
    return q


def univariate_t2(L, l, legs):
    """The univariate in t2 (an fmpq_mpoly in t2 only) of dyadic (or rational) module data."""
    L, l = _q(L), _q(l)
    r = [_q(x) for x in legs]
    t1, t2, t3 = T
    E12, E23, E31 = side(L, l, r[0], r[1], t1, t2), side(L, l, r[1], r[2], t2, t3), side(L, l, r[2], r[0], t3, t1)
    R = E12.resultant(E31, "t1")                 # in t2, t3
    return R.resultant(E23, "t3")


def real_mode_count(L, l, legs):
    """The exact number of distinct real roots t2 of the univariate (= of real assembly modes
    for generic data)."""
    P = univariate_t2(L, l, legs)
    coeffs = [flint.fmpq(0)] * (P.degrees()[1] + 1)
    for (e1, e2, e3), c in zip(P.monoms(), P.coeffs()):
        assert e1 == 0 and e3 == 0
        coeffs[e2] = c
    p = flint.fmpq_poly(coeffs)
    den = p.denom()
    z = flint.fmpz_poly([int(c * den) for c in p.coeffs()])
    sqf = z // z.gcd(z.derivative())
    # arb's isolation returns the real roots with an imaginary part exactly 0 (proven real)
    return sum(1 for root, _ in sqf.complex_roots() if root.imag.is_zero()), p.degree()
