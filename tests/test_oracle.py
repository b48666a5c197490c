"""Self-tests of the certified FK oracle (tests/oracle), which imports nothing from shrm.

Units: metres and radians; poses (Z, beta, lambda) as in tests/oracle/exact_fk.py.
"""
import math
import statistics

import numpy as np
import pytest
import sympy as sp

from oracle.exact_fk import eliminant, exact_modes, legs_from_pose
from oracle.near_singular import (GRID, equal_outer_legs, equal_radii, near_singular_modules,
                                  random_modules, sigma_min)


def _wrap(a):
    """Angle in (-pi, pi]."""
    a = math.remainder(a, 2 * math.pi)
    return math.pi if a == -math.pi else a


def _dist(m, p):
    return max(abs(m[0] - p[0]), abs(_wrap(m[1] - p[1])), abs(_wrap(m[2] - p[2])))


def _check_residuals(L, l, legs, res):
    for m in res.modes:
        assert -math.pi < m[1] <= math.pi and -math.pi < m[2] <= math.pi
        back = legs_from_pose(L, l, *m)
        assert np.allclose(back, legs, rtol=1e-12, atol=1e-12 * L), (m, back, legs)


def _check_symmetric(res):
    for m in res.modes:
        mirror = (-m[0], _wrap(-m[1]), _wrap(-m[2]))
        assert any(_dist(mirror, q) < 1e-12 for q in res.modes), (m, res.modes)


def test_known_pose_is_recovered_and_modes_are_symmetric():
    L, l, legs, poses = random_modules(40, seed=1)
    times = []
    for i in range(len(L)):
        res = exact_modes(L[i], l[i], *legs[i])
        times.append(res.seconds)
        assert res.count % 2 == 0 and res.count == len(res.modes) <= 24
        _check_residuals(L[i], l[i], legs[i], res)
        _check_symmetric(res)
        assert all(p["krawczyk"].startswith("unique root") for p in res.proof)
        if sigma_min(L[i], l[i], poses[i]) > 1e-3:   # legs rounded to 2^-30: pose moves < 1e-6
            assert min(_dist(m, poses[i]) for m in res.modes) < 1e-6
    assert statistics.median(times) < 0.06


def test_equal_outer_legs_give_lambda_pairs():
    L, l, legs, poses = equal_outer_legs(20, seed=2)
    for i in range(len(L)):
        assert legs[i, 0] == legs[i, 2]
        res = exact_modes(L[i], l[i], *legs[i])
        _check_residuals(L[i], l[i], legs[i], res)
        _check_symmetric(res)
        for Z, b, lam in res.modes:
            if lam not in (0.0, math.pi):
                # sin(lambda) != 0 needs L sin(beta) = 2 Z cos(beta), and then -lambda too
                assert abs(L[i] * math.sin(b) - 2 * Z * math.cos(b)) < 1e-12
                assert any(_dist((Z, b, -lam), q) < 1e-12 for q in res.modes)
        if sigma_min(L[i], l[i], poses[i]) > 1e-3:
            assert min(_dist(m, poses[i]) for m in res.modes) < 1e-6


def test_hand_case_r1_equals_r3():
    """L = l = 1/4 m, all legs 5/8 m: the platform turned by pi about z (beta = lambda = pi,
    R = Rz(pi)) at Z = 3/8 m (3-4-5 triangle: Z^2 + (L + l)^2 = (5/8)^2), its mirror at
    Z = -3/8, and the untwisted poses (+-5/8, 0, 0) (B_j above A_j, r = Z since L = l)."""
    res = exact_modes(0.25, 0.25, 0.625, 0.625, 0.625)
    for m in [(0.375, math.pi, math.pi), (-0.375, math.pi, math.pi), (0.625, 0.0, 0.0),
              (-0.625, 0.0, 0.0)]:
        assert m in res.modes                         # exact: beta = pi decided exactly
    assert res.count == 8
    _check_residuals(0.25, 0.25, (0.625,) * 3, res)
    _check_symmetric(res)


def test_hand_case_z_zero_beta_pi():
    """L = l = 1/4, legs 1/2: (0, pi, pi) is a mode (B_j = -A_j) and its own mirror, so the
    count is odd."""
    res = exact_modes(0.25, 0.25, 0.5, 0.5, 0.5)
    assert (0.0, math.pi, math.pi) in res.modes
    k = res.modes.index((0.0, math.pi, math.pi))
    assert res.proof[k]["krawczyk"].startswith("failed")   # det J = 0 there: algebraic only
    assert res.count % 2 == 1
    _check_residuals(0.25, 0.25, (0.5,) * 3, res)
    _check_symmetric(res)


def _rat(x):
    return sp.Rational(*float(x).as_integer_ratio())


def _sympy_eliminant(L, l, r):
    """Z-eliminant built by sympy straight from the joint vectors: leg 2 solved for c, the
    sum for cos(lambda), the difference for sin(lambda); the resultant in s of the two circle
    conditions, over QQ."""
    Z, c, s, cl, sl = sp.symbols("Z c s cl sl")
    L, l = _rat(L), _rat(l)
    r2 = [_rat(x) ** 2 for x in r]
    h3 = sp.sqrt(3) / 2
    R = sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]]) * sp.Matrix([[cl, 0, sl], [0, 1, 0], [-sl, 0, cl]])
    A = [sp.Matrix([h3 * L, -L / 2, 0]), sp.Matrix([0, L, 0]), sp.Matrix([-h3 * L, -L / 2, 0])]
    B = [sp.Matrix([h3 * l, -l / 2, 0]), sp.Matrix([0, l, 0]), sp.Matrix([-h3 * l, -l / 2, 0])]
    eq = [sp.expand(sum(t ** 2 for t in (sp.Matrix([0, 0, Z]) + R * b - a)) - q) for a, b, q in zip(A, B, r2)]
    eq = [e.subs({cl ** 2: 1 - sl ** 2}) for e in eq]
    eq = [sp.expand(e.subs({c ** 2: 1 - s ** 2})) for e in eq]
    c_sol = sp.solve(eq[1], c)[0]
    tot = sp.expand((eq[0] + eq[2]).subs(c, c_sol))
    cl_sol = sp.solve(tot, cl)[0]
    dif = sp.expand((eq[0] - eq[2]).subs(c, c_sol))
    sl_sol = sp.solve(dif, sl)[0]
    circ_b = sp.numer(sp.together(c_sol ** 2 + s ** 2 - 1))
    circ_l = sp.numer(sp.together(cl_sol ** 2 + sl_sol ** 2 - 1))
    return sp.Poly(sp.resultant(circ_b, circ_l, s), Z)


@pytest.mark.parametrize("i", [0, 1])
def test_eliminant_degree_against_sympy(i):
    L, l, legs, _ = random_modules(2, seed=5)
    ours = sp.Poly([int(x) for x in reversed(eliminant(L[i], l[i], *legs[i]).coeffs())],
                   sp.Symbol("Z"))
    theirs = _sympy_eliminant(L[i], l[i], legs[i])
    Zs = sp.Symbol("Z")
    extra = sp.Poly(Zs ** 2 + _rat(L[i]) ** 2, Zs)

    def core(p):
        p = sp.Poly(p, Zs).primitive()[1]
        while True:
            q, rem = sp.div(p, extra)
            if not rem.is_zero:
                return p.monic()
            p = q

    assert core(ours).degree() == 24
    assert core(ours) == core(theirs)


def test_near_singular_generator_hits_targets():
    L, l, legs, sig, poses = near_singular_modules(40, seed=3, return_poses=True)
    assert np.all((sig >= 0.5e-10) & (sig <= 2e-3))
    lg = np.log10(sig)
    assert lg.max() - lg.min() > 5                    # spread over the decades
    for i in range(len(L)):
        assert abs(sigma_min(L[i], l[i], poses[i]) - sig[i]) <= 1e-3 * sig[i] + 1e-14
        assert np.array_equal(legs[i], legs_from_pose(L[i], l[i], *poses[i]))
        assert L[i] == round(L[i] / GRID) * GRID and l[i] == round(l[i] / GRID) * GRID
        res = exact_modes(L[i], l[i], *legs[i])
        _check_residuals(L[i], l[i], legs[i], res)
        if sig[i] > 1e-6:                             # float legs move the mode by ~sqrt(1e-16)
            assert min(_dist(m, poses[i]) for m in res.modes) < 1e-6


def test_equal_radii_are_exact():
    L, l, legs, poses = equal_radii(10, seed=4)
    assert np.array_equal(L, l)
    for i in range(len(L)):
        res = exact_modes(L[i], l[i], *legs[i])
        _check_residuals(L[i], l[i], legs[i], res)
        _check_symmetric(res)
