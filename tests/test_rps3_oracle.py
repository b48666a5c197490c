"""The 3-RPS real-mode count against an exact oracle (tests/rps3_oracle.py) on dyadic modules:
1000 random ones, and near-singular ones (legs 2^-20 and 2^-36 L from where two real modes meet)."""
import numpy as np
import pytest

from rps3_oracle import real_mode_count
from shrm.modules.rps3.fk_all import fk_all
from shrm.modules.rps3.geometry import ik

GRID = 1024


def dyadic_modules(rng, n):
    """L in [0.5, 2] m, l in [0.2, 1.2] L, legs in [0.5, 2.5] L, all multiples of 2^-20 m."""
    L = rng.integers(GRID // 2, 2 * GRID, n) / GRID
    l = L * rng.integers(200, 1200, n) / GRID
    legs = L[:, None] * rng.integers(GRID // 2, 5 * GRID // 2, (n, 3)) / GRID
    return L, l, legs


@pytest.mark.parametrize("engine", ["numpy", "auto"])
def test_count_equals_the_exact_count_on_1000_random_modules(engine):
    rng = np.random.default_rng(25)
    L, l, legs = dyadic_modules(rng, 1000)
    res = fk_all(L, l, legs, engine=engine)
    exact = np.array([real_mode_count(L[i], l[i], legs[i])[0] for i in range(len(L))])
    assert np.all(exact[res.count_certain] == res.count[res.count_certain])
    assert np.mean(res.count_certain) > 0.98
    assert set(np.unique(exact)) >= {0, 4, 8, 12, 16}          # every even count up to the most occurs
    assert np.all(exact <= 16)


def _bisect_to_fold(L, l, legs, lo, hi, bits):
    """r1 values a < b, b - a = L 2^-bits, between lo and hi (exact counts differ there) with
    different exact counts: a module just each side of where two real modes meet."""
    c_lo = real_mode_count(L, l, (lo, *legs[1:]))[0]
    a, b = lo, hi
    while b - a > L * 2.0**-bits:
        m = (a + b) / 2
        if real_mode_count(L, l, (m, *legs[1:]))[0] == c_lo:
            a = m
        else:
            b = m
    return a, b


def near_singular_modules(n, seed=7):
    """n modules (dyadic) next to a fold of the real-mode count (half at 2^-20 L, half at 2^-36 L)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        L, l, legs = (x[0] for x in dyadic_modules(rng, 1))
        lo, hi = 0.5 * L, 2.5 * L
        if real_mode_count(L, l, (lo, *legs[1:]))[0] == real_mode_count(L, l, (hi, *legs[1:]))[0]:
            continue
        a, b = _bisect_to_fold(L, l, legs, lo, hi, 20 if len(out) % 4 < 2 else 36)
        out += [(L, l, (a, *legs[1:])), (L, l, (b, *legs[1:]))]
    return out[:n]


@pytest.mark.slow
def test_count_on_near_singular_modules():
    mods = near_singular_modules(120)
    L, l = np.array([m[0] for m in mods]), np.array([m[1] for m in mods])
    legs = np.array([m[2] for m in mods])
    res = fk_all(L, l, legs)
    exact = np.array([real_mode_count(*m)[0] for m in mods])
    certain = res.count_certain
    assert np.all(exact[certain] == res.count[certain])
    # where flagged, the float count may be off: near a fold Newton stalls at points within the
    # residual bound ~1e-6 apart, kept as separate modes (2^-36 L from the fold: a complex pair
    # then passes as one or two modes per sign)
    assert np.all(np.abs(exact - res.count) <= 4)
    # the modes reproduce their legs: to rounding where the count is certain, within the
    # residual bound (1e-10 m times the power of two nearest L) elsewhere (Newton then stops
    # near the fold, 2^-36 L from a root)
    rel = res.residual / legs.max(-1, keepdims=True)
    bound = 1e-10 * 2.0 ** np.round(np.log2(L))[:, None]
    assert np.nanmax(rel[certain]) < 1e-12 and np.all(np.nan_to_num(res.residual) <= bound)
    assert np.any(~certain) and np.any(res.near_singular)


def test_modes_of_random_poses_are_counted_like_the_oracle():
    rng = np.random.default_rng(3)
    n = 50
    L = rng.integers(GRID // 2, 2 * GRID, n) / GRID
    l = L * rng.integers(200, 1000, n) / GRID
    P = np.stack([L * rng.uniform(0.4, 1.5, n), rng.uniform(-0.6, 0.6, n), rng.uniform(-0.6, 0.6, n)], -1)
    legs = np.round(ik(L, l, P) * GRID) / GRID
    res = fk_all(L, l, legs)
    exact = np.array([real_mode_count(L[i], l[i], legs[i])[0] for i in range(n)])
    assert np.all(exact[res.count_certain] == res.count[res.count_certain]) and np.all(exact >= 2)


@pytest.mark.parametrize("engine", ["numpy", "auto"])
def test_a_long_leg_keeps_its_close_pair_of_large_roots(engine):
    # r1 = 2.4 L: roots t1 near 40 (theta_1 near pi), the top coefficients 13 decades under the
    # bottom ones; from the unit circle of nodes alone the real pair t1 = 40.56, 40.76 came out
    # as a complex one (4 modes instead of 8, the count not flagged)
    L, l, legs = 1.0517578125, 0.8863935470581055, [2.521548271179199, 1.2037696838378906, 0.6316709518432617]
    assert real_mode_count(L, l, legs)[0] == 8
    res = fk_all(L, l, legs, engine=engine)
    assert res.count == 8
