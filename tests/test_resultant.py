"""The generated polynomial coefficients against the sympy derivation (derivation/resultant.py).

The full symbolic resultant takes ~35 s; here the derivation's equations are specialised to
exact rational data first (milliseconds each) and their Sylvester resultant is compared with
the generated coefficients, and the polynomial is checked to vanish at known modes.
"""
import importlib.util
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from conftest import ROOT, random_modules
from shrm.modules.ups_ps_rps.polynomial import polynomial_coefficients, polynomial_roots
from shrm.modules.ups_ps_rps.ik import module_ik

spec = importlib.util.spec_from_file_location("derivation_resultant", ROOT / "derivation" / "resultant.py")
deriv = importlib.util.module_from_spec(spec)
spec.loader.exec_module(deriv)


@pytest.mark.parametrize("data", [
    (Fraction(11, 10), Fraction(9, 10), (Fraction(11, 10), Fraction(13, 10), Fraction(14, 10))),  # Table I, PM 1
    (Fraction(1), Fraction(3, 5), (Fraction(7, 5), Fraction(6, 5), Fraction(9, 10))),
    (Fraction(3, 2), Fraction(17, 10), (Fraction(2), Fraction(21, 10), Fraction(5, 2))),
])
def test_generated_coefficients_equal_sympy_resultant(data):
    L, l, legs = data
    Rsq = [(r / L) ** 2 for r in legs]
    subs = {deriv.l: sp.Rational(l / L), deriv.R2: sp.Rational(Rsq[1]), deriv.S: sp.Rational(sum(Rsq)),
            deriv.d: sp.Rational((Rsq[2] - Rsq[0]) ** 2)}
    h2, h3 = deriv.equations()
    res = sp.Poly(sp.resultant(sp.expand(h2.subs(subs)), sp.expand(h3.subs(subs)), deriv.t), deriv.Z)
    assert res.degree() == 24
    exact = np.array([float(res.coeff_monomial(deriv.Z ** (2 * k))) for k in range(13)])
    ours = polynomial_coefficients(float(L), float(l), np.array([float(r) for r in legs]))
    # the generator divided the raw resultant by 256 l^4 (stated in the generated file)
    exact = exact / float(256 * (l / L) ** 4)
    np.testing.assert_allclose(ours, exact, rtol=1e-11, atol=1e-11 * np.abs(exact).max())


def test_polynomial_vanishes_at_modes_and_is_degree_24(rng):
    L, l, p = random_modules(rng, 200)
    legs = module_ik(L, l, p)
    c = polynomial_coefficients(L, l, legs)
    assert np.all(c[:, 12] == 20736.0)  # constant leading coefficient: degree is always 24
    w = (p[:, 0] / L) ** 2
    val = np.polynomial.polynomial.polyval(w, c.T, tensor=False)
    scale = np.polynomial.polynomial.polyval(w, np.abs(c).T, tensor=False)
    assert np.all(np.abs(val) <= 1e-10 * scale)
    roots = polynomial_roots(L, l, legs)
    assert roots.shape == (200, 24)
    assert np.all(np.min(np.abs(roots - p[:, :1]), axis=1) <= 1e-6 * L)
