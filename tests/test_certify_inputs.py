"""certify=True's inputs: any scale (the module certified as its copy scaled by a power of two,
the answer scaled back), and every option checked as on the float path (certify a bool only,
engine a valid name, out refused)."""
import math

import numpy as np
import pytest

import shrm
from conftest import random_modules

pytest.importorskip("flint")

PM1 = (1.0, 0.7, np.array([1.10, 1.30, 1.40]))  # examples/paper.toml module 1 shape, 8 modes


@pytest.mark.parametrize("e", [-1000, -700, -40, 40, 700, 1000])
def test_certify_at_any_scale_gives_the_unit_modes_scaled(e, rng):
    """The module times 2**e: the same proven count, and every mode's enclosure meets the unit
    module's (both hold the true mode, scaled exactly), so the mids lie within the sum of the
    radii; the radius (Z/L and rad) is of the unit module's size."""
    L, l, p = random_modules(rng, 6)
    legs = shrm.module_ik(L, l, p)
    unit = shrm.module_fk_all(L, l, legs, certify=True)
    big = shrm.module_fk_all(np.ldexp(L, e), np.ldexp(l, e), np.ldexp(legs, e), certify=True)
    np.testing.assert_array_equal(big.count, unit.count)
    np.testing.assert_array_equal(big.valid, unit.valid)
    v = unit.valid
    Zb = np.ldexp(big.poses[..., 0], -e)
    gap = np.abs(Zb - unit.poses[..., 0]) / L[:, None]
    ang = np.abs(np.angle(np.exp(1j * (big.poses[..., 1:] - unit.poses[..., 1:])))).max(-1)
    lim = big.radius + unit.radius
    assert np.all(gap[v] <= lim[v]) and np.all(ang[v] <= lim[v])
    assert np.all(big.radius[v] < 1e-9)
    assert np.all(big.residual[v] <= math.ldexp(1e-12, e))
    # the roots scaled too
    assert np.all(np.abs(np.ldexp(1.0, -e) * big.roots - unit.roots) <= 1e-9 * np.abs(unit.roots) + 1e-12)


@pytest.mark.parametrize("s", [1e200, 1e-200, 1e300, 1e-300, 1e12])
def test_certify_at_decimal_scales_agrees_with_the_float_path(s):
    L, l, legs = PM1
    c = shrm.module_fk_all(L * s, l * s, legs * s, certify=True)
    f = shrm.module_fk_all(L * s, l * s, legs * s, engine="numpy")
    assert int(c.count) == 8 == int(f.valid.sum())
    cm, fm = c.modes()[0], f.modes()[0]
    assert np.all(np.abs(cm[:, 0] - fm[:, 0]) <= 1e-9 * L * s)
    np.testing.assert_allclose(cm[:, 1:], fm[:, 1:], rtol=0, atol=1e-9)
    assert np.all(c.radius[c.valid] < 1e-9)


def test_a_batch_of_mixed_scales_is_the_loop_of_single_calls(rng):
    L, l, p = random_modules(rng, 6)
    legs = shrm.module_ik(L, l, p)
    k = np.array([0, 300, -300, 5, -5, 0])
    Ls, ls, legss = np.ldexp(L, k), np.ldexp(l, k), np.ldexp(legs, k[:, None])
    batch = shrm.module_fk_all(Ls, ls, legss, certify=True)
    for i in range(6):
        one = shrm.module_fk_all(Ls[i], ls[i], legss[i], certify=True)
        for f in ("roots", "poses", "valid", "residual", "radius", "count", "precision_bits"):
            np.testing.assert_array_equal(getattr(one, f), getattr(batch, f)[i])


@pytest.mark.parametrize("bad", ["no", "yes", 1, 0, None, 1.0, np.array(True), [True]])
def test_certify_is_a_bool_only(bad):
    with pytest.raises(shrm.ShrmError, match=r"certify must be True or False"):
        shrm.module_fk_all(*PM1, certify=bad)


def test_numpy_bools_are_bools():
    assert shrm.module_fk_all(*PM1, certify=np.True_).engine == "certified"
    assert shrm.module_fk_all(*PM1, certify=np.False_, engine="numpy").engine == "numpy"


@pytest.mark.parametrize("bad", ["bogus", "NUMPY", "", 3, "certified"])
def test_certify_checks_the_engine_name(bad):
    with pytest.raises(shrm.ShrmError, match=r"engine must be one of"):
        shrm.module_fk_all(*PM1, certify=True, engine=bad)


@pytest.mark.parametrize("name", [None, "auto", "numpy", "numba"])
def test_certify_takes_every_engine_name(name):
    assert int(shrm.module_fk_all(*PM1, certify=True, engine=name).count) == 8


def test_certify_refuses_out():
    r = shrm.module_fk_all(*PM1, engine="numpy")
    for out in (r, tuple(r), 5):
        with pytest.raises(shrm.ShrmError, match=r"out is not supported with certify=True"):
            shrm.module_fk_all(*PM1, certify=True, out=out)


@pytest.mark.parametrize("kw", [dict(tol=-1.0), dict(tol=np.nan), dict(imag_tol=-1.0), dict(max_iter=1.5),
                                dict(dedupe_tol=np.inf), dict(loose_imag_tol="x")])
def test_certify_checks_the_float_options_it_does_not_use(kw):
    with pytest.raises(shrm.ShrmError, match=next(iter(kw))):
        shrm.module_fk_all(*PM1, certify=True, **kw)


def test_certify_checks_the_inputs_as_the_float_path(rng):
    for args in ((np.nan, 0.7, [1.1, 1.3, 1.4]), (1.0, 0.7, [1.1, -1.3, 1.4]), (1.0, 0.7, [1.1, 1.3]),
                 (1.0, 1e-9, [1.1, 1.3, 1.4])):
        with pytest.raises(shrm.ShrmError):
            shrm.module_fk_all(*args, certify=True)
