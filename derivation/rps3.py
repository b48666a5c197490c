"""Check of the 3-RPS forward-kinematics univariate (derivation/rps3.md) with sympy.

Run:  PYTHONPATH=src python derivation/rps3.py

1. The sides |B_j - B_k|^2 - 3 l^2 of the platform triangle, with B_j = (L + r_j cos theta_j) u_j
   + r_j sin theta_j z and tangent half-angles t_j, times (1 + t_j^2)(1 + t_k^2), equal the
   biquadratics G_jk of shrm.modules.rps3.polynomial.side_biquadratic (symbolically, all
   parameters free).
2. For random rational modules, P(t1) = Res_t2(G_12, Res_t3(G_23, G_31)) computed exactly has
   degree 16, is even in t1, and its coefficients equal those the code computes in floats
   (univariate_coefficients), each to 1e-9 relative.
3. The quaternion form of the R joints' constraint: R_12 = R_21 <=> q0 q3 = 0.
"""
import random
from fractions import Fraction

import numpy as np
import sympy as sp

from shrm.modules.rps3.polynomial import side_biquadratic, univariate_coefficients

L, l, rj, rk, tj, tk = sp.symbols("L l r_j r_k t_j t_k")
U = [sp.Matrix([sp.sqrt(3) / 2, -sp.Rational(1, 2), 0]), sp.Matrix([0, 1, 0]),
     sp.Matrix([-sp.sqrt(3) / 2, -sp.Rational(1, 2), 0])]
Z = sp.Matrix([0, 0, 1])


def joint(j, r, t):
    """B_j with the half-angle t = tan(theta_j / 2), times (1 + t^2)."""
    c, s = 1 - t**2, 2 * t
    return (L * (1 + t**2) + r * c) * U[j] + r * s * Z


def side(j, k):
    """(1 + t_j^2)(1 + t_k^2) (|B_j - B_k|^2 - 3 l^2) as a polynomial in t_j, t_k."""
    d = joint(j, rj, tj) * (1 + tk**2) - joint(k, rk, tk) * (1 + tj**2)
    num = sp.expand(d.dot(d) - 3 * l**2 * (1 + tj**2) ** 2 * (1 + tk**2) ** 2)
    return num


def check_sides():
    """Step 1: the side polynomial equals the code's G_jk (its coefficients as polynomials)."""
    for j, k in ((0, 1), (1, 2), (2, 0)):
        s = side(j, k)
        q, rem = sp.div(sp.expand(s), sp.expand((1 + tj**2) * (1 + tk**2)), tj, tk)
        assert rem == 0, "the side is not divisible by (1 + t_j^2)(1 + t_k^2)"
        code = _code_side()
        assert sp.expand(q - code) == 0, (j, k)
    print("1. sides: the code's biquadratic G_jk equals |B_j - B_k|^2 - 3 l^2 (all three sides)")


def _code_side():
    """The code's G_jk with symbolic entries (side_biquadratic runs on object arrays)."""
    G = side_biquadratic(np.array(L, dtype=object), np.array(l, dtype=object), np.array(rj, dtype=object),
                         np.array(rk, dtype=object))
    # the code's constants are floats (1.0, 3.0, 2.0: exact); made rationals here
    return sum(sp.nsimplify(G[a, b], rational=True) * tj**a * tk**b for a in range(3) for b in range(3))


def exact_univariate(Lv, lv, r):
    """P(t1) of rational module data, exactly (sympy resultants)."""
    t1, t2, t3 = sp.symbols("t1 t2 t3")

    def g(rj_, rk_, x, y):
        return sp.expand(_code_side().subs({L: Lv, l: lv, rj: rj_, rk: rk_, tj: x, tk: y}, simultaneous=True))

    R = sp.resultant(g(r[1], r[2], t2, t3), g(r[2], r[0], t3, t1), t3)
    return sp.Poly(sp.resultant(g(r[0], r[1], t1, t2), R, t2), t1)


def check_univariate(n=5, seed=1):
    """Step 2 on n random dyadic modules."""
    rnd = random.Random(seed)
    worst = 0.0
    for _ in range(n):
        Lv = Fraction(rnd.randint(512, 2048), 1024)
        lv = Lv * Fraction(rnd.randint(256, 1024), 1024)
        r = [Lv * Fraction(rnd.randint(512, 2048), 1024) for _ in range(3)]
        P = exact_univariate(*(sp.Rational(x.numerator, x.denominator) for x in (Lv, lv)),
                             [sp.Rational(x.numerator, x.denominator) for x in r])
        assert P.degree() == 16
        ex = [float(c) for c in reversed(P.all_coeffs())]
        assert all(c == 0 for c in ex[1::2]), "P is not even"  # the code computes p(w) only
        num = univariate_coefficients(float(Lv), float(lv), np.array([float(x) for x in r]))
        ex = np.array(ex)
        worst = max(worst, np.max(np.abs(num - ex)[::2] / np.abs(ex[::2])))
    assert worst < 1e-9, worst
    print(f"2. univariate: degree 16, even in t1 (degree 8 in w = t1^2) on {n} random modules; the "
          f"code's float coefficients match the exact resultant's, each to {worst:.1e} relative")


def check_quaternion():
    """Step 3: R_12 - R_21 = -4 q0 q3 for the rotation of a unit quaternion."""
    q0, q1, q2, q3 = sp.symbols("q0:4")
    R12 = 2 * (q1 * q2 - q0 * q3)
    R21 = 2 * (q1 * q2 + q0 * q3)
    assert sp.expand(R12 - R21 + 4 * q0 * q3) == 0
    print("3. R_12 = R_21  <=>  q0 q3 = 0: the upright (q3 = 0) and twisted (q0 = 0) families")


if __name__ == "__main__":
    check_sides()
    check_univariate()
    check_quaternion()
