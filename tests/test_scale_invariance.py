"""The same module at any scale has the same modes, scaled (shrm.modules.ups_ps_rps.scale).

Independent witness: the modes of the module as given (L in the unit band, the tuned range);
its copies scaled by 10**p and 2**j must give the same count and the same poses (Z over the
scale, angles as they are), with both engines, for forward kinematics, tracking and IK."""
import numpy as np
import pytest

import shrm
from shrm.engine import numba_available
from shrm.errors import ShrmError

ENGINES = ["numpy"] + (["numba"] if numba_available() else [])
SCALES = [2.0**-1000, 1e-300, 1e-150, 1e-20, 1e-6, 1e-3, 0.1, 10.0, 1e3, 1e6, 1e20, 1e150, 1e300, 2.0**1000]


def _modules(n=150, seed=5):
    rng = np.random.default_rng(seed)
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    P = np.stack([L * rng.uniform(0.3, 2.0, n), *np.deg2rad(rng.uniform(-80, 80, (2, n)))], -1)
    return L, l, shrm.module_ik(L, l, P), P


@pytest.mark.parametrize("engine", ENGINES)
def test_fk_all_is_scale_invariant(engine):
    L, l, legs, _ = _modules()
    ref = shrm.module_fk_all(L, l, legs, engine=engine)
    assert ref.valid.any(-1).all()
    for s in SCALES:
        res = shrm.module_fk_all(L * s, l * s, legs * s, engine=engine)
        np.testing.assert_array_equal(res.valid.sum(-1), ref.valid.sum(-1), err_msg=f"scale {s:g}")
        np.testing.assert_array_equal(res.count_certain, ref.count_certain, err_msg=f"scale {s:g}")
        for i in range(len(L)):
            a, ra = ref.modes(i)
            b, rb = res.modes(i)
            np.testing.assert_allclose(b[:, 0] / s, a[:, 0], rtol=0, atol=1e-9 * L[i], err_msg=f"scale {s:g}")
            np.testing.assert_allclose(b[:, 1:], a[:, 1:], rtol=0, atol=1e-9, err_msg=f"scale {s:g}")
            # the default residual bound scales with the module: 1e-10 m times 2**k < 2 L s
            assert np.all(rb <= 4e-10 * L[i] * s), f"scale {s:g}"
        # the roots scale too (to the precision of roots of polynomials with near-double roots,
        # about sqrt(eps); the modes above are polished)
        np.testing.assert_allclose(res.roots / s, ref.roots, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("engine", ENGINES)
def test_powers_of_two_give_the_same_bits(engine):
    """Outside the unit band a module is solved as its copy scaled by 2**-k: copies by powers of
    two are then one problem, and their answers are exactly 2**j times each other."""
    L, l, legs, _ = _modules(40)
    L, l, legs = L * 8, l * 8, legs * 8  # all outside [0.25, 2] m
    a = shrm.module_fk_all(L, l, legs, engine=engine)
    for j in (-600, -40, 5, 300):
        f = 2.0**j
        b = shrm.module_fk_all(L * f, l * f, legs * f, engine=engine)
        np.testing.assert_array_equal(b.valid, a.valid)
        np.testing.assert_array_equal(b.poses[..., 0], a.poses[..., 0] * f)
        np.testing.assert_array_equal(b.poses[..., 1:], a.poses[..., 1:])
        np.testing.assert_array_equal(b.residual, a.residual * f)


@pytest.mark.parametrize("engine", ENGINES)
def test_tracking_and_ik_are_scale_invariant(engine):
    L, l, legs, P = _modules(100)
    start = P + np.array([0.01, 0.02, -0.02]) * np.stack([L, np.ones_like(L), np.ones_like(L)], -1)
    ref = shrm.module_fk_track(L, l, legs, start, engine=engine)
    for s in (1e-200, 1e-8, 1e9, 1e250):
        r = shrm.module_fk_track(L * s, l * s, legs * s, start * np.array([s, 1, 1]), engine=engine)
        np.testing.assert_array_equal(r.converged, ref.converged)
        np.testing.assert_allclose(r.poses[:, 0] / s, ref.poses[:, 0], rtol=1e-11)
        np.testing.assert_allclose(r.poses[:, 1:], ref.poses[:, 1:], rtol=0, atol=1e-11)
        np.testing.assert_allclose(r.sigma_min, ref.sigma_min, rtol=1e-9)
        np.testing.assert_allclose(shrm.module_ik(L * s, l * s, P * np.array([s, 1, 1])) / s, legs, rtol=1e-13)


def test_solve_of_a_scaled_arm(tmp_path):
    """The paper's arm in micrometres or in megametres: the same modes and working modes."""
    from shrm.io.config import load_config
    from shrm.arm.solve import solve_arm
    import dataclasses
    cfg = load_config(shrm.__file__.replace("src/shrm/__init__.py", "examples/paper.toml"))
    ref = solve_arm(cfg)
    conds = {}
    for s in (1e-6, 1e6, 1e6 * 2.0**30):
        mods = tuple(dataclasses.replace(m, module=dataclasses.replace(m.module, L=m.module.L * s, l=m.module.l * s),
                                         legs=tuple(r * s for r in m.legs)) for m in cfg.modules)
        sol = solve_arm(cfg.replace(modules=mods))
        for a, b in zip(ref.modules, sol.modules):
            assert len(a.modes) == len(b.modes) and a.working_index == b.working_index and b.how == "continuation"
            np.testing.assert_allclose(b.modes[:, 0] / s, a.modes[:, 0], rtol=1e-11)
        conds[s] = sol.velocity.cond
        # cond(J_i) mixes units (1 and m): off the unit band it is taken in the module's own
        # units (L in [0.5, 1) m), within a factor 4 of the SI value of the unscaled arm
        assert np.all(np.abs(np.log(sol.velocity.cond / ref.velocity.cond)) < np.log(4.0))
    np.testing.assert_array_equal(conds[1e6], conds[1e6 * 2.0**30])


@pytest.mark.parametrize("bad, what", [
    (dict(legs=[1.1, 1.3, 1e308]), "legs = .* out of proportion"),
    (dict(legs=[1.1, 1.3, 1e-7]), "legs = .* out of proportion"),
    (dict(l=1e-9), "l = 1e-09 m .* out of proportion"),
    (dict(l=1e7), "l = 1e\\+07 m .* out of proportion"),
])
def test_lopsided_modules_are_rejected(bad, what):
    kw = dict(L=1.1, l=0.9, legs=[1.1, 1.3, 1.4])
    kw.update(bad)
    with pytest.raises(ShrmError, match="module_fk_all: " + what):
        shrm.module_fk_all(kw["L"], kw["l"], kw["legs"])
    # in a batch, the row is named
    legs = np.array([[1.1, 1.3, 1.4]] * 3)
    legs[2] = kw["legs"]
    with pytest.raises(ShrmError, match=r"\(row 2\)"):
        shrm.module_fk_all(1.1, np.array([0.9, 0.9, kw["l"]]), legs)
