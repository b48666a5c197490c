"""The sweep evaluator takes an arm of any module type through the module interface: a small
module type of the tests (tests/tilter.py: its legs are its pose coordinates plus a constant), alone
and beside a 2-UPS/PS+RPS module, through the generic (numpy) route under both engines."""

import numpy as np
import pytest

from shrm.arm.fk import arm_fk_modules
from shrm.arm.model import Arm
from shrm.arm.statics import arm_statics_modules
from shrm.errors import ShrmError
from shrm.modules.ups_ps_rps.module import UpsPsRps
from shrm.sweep.evaluator import NO_HOME, OK, evaluate
from shrm.sweep.settings import sweep_settings
from tilter import Tilter


ENGINES = ["numpy", "numba"]


def _legs(rng, N, n, lo=0.55, hi=0.9):
    return rng.uniform(lo, hi, (N, n, 3))


@pytest.mark.parametrize("engine", ENGINES)
def test_a_sweep_of_an_arm_of_another_type(engine):
    """Poses, end pose, status and statics of a tilter arm: its own definitions, every sample."""
    arm = Arm.alternating((Tilter(0.5), Tilter(0.4), Tilter(0.5)))
    legs = _legs(np.random.default_rng(1), 30, 3)
    legs[3, 1] = 0.35                      # mean leg below c: no home pose for module 2
    w = np.array([1.0, -2.0, 3.0, 0.1, 0.2, 0.3])
    box = (np.full((3, 3), 0.3), np.full((3, 3), 1.0))
    out = evaluate(arm, legs, w, engine=engine, box=box)
    assert out.route == "continuation" and out.status[3] == NO_HOME and np.isnan(out.poses[3]).all()
    ok = out.status == OK
    assert ok.sum() == 29
    want = legs[ok] - np.array([0.5, 0.4, 0.5])[:, None]
    np.testing.assert_allclose(out.poses[ok], want, rtol=0, atol=1e-15)
    np.testing.assert_allclose(out.end_position[ok], arm_fk_modules(arm, want).end_position, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(out.sigma_min[ok], 1.0)
    st = arm_statics_modules(arm, legs[ok], out.poses[ok], w)
    np.testing.assert_allclose(out.deformation[ok], st.deformation, rtol=1e-12)
    np.testing.assert_allclose(out.k_trans_min[ok], np.linalg.eigvalsh(st.stiffness[:, :3, :3])[:, 0], rtol=1e-12)
    np.testing.assert_allclose(out.k_rot_min[ok], np.linalg.eigvalsh(st.stiffness[:, 3:, 3:])[:, 0], rtol=1e-12)
    assert np.isfinite(out.cond[ok]).all() and (out.cond[ok] >= 1).all()


@pytest.mark.parametrize("engine", ENGINES)
def test_a_mixed_arm_takes_the_generic_route(engine):
    """A 2-UPS/PS+RPS module below a tilter: the generic route, and the 2-UPS module's working
    modes and sigma_min are those of the same module alone (bit for bit)."""
    ups = UpsPsRps(1.0, 0.8)
    arm = Arm.alternating((ups, Tilter(0.5)))
    rng = np.random.default_rng(2)
    legs = np.concatenate([rng.uniform(1.0, 1.3, (20, 1, 3)), _legs(rng, 20, 1)], 1)
    box = (np.full((2, 3), 0.3), np.full((2, 3), 2.0))
    out = evaluate(arm, legs, engine=engine, box=box)
    alone = evaluate(Arm.alternating((ups,)), legs[:, :1], engine=engine)
    assert out.route == "continuation" and (out.status == OK).all()
    np.testing.assert_array_equal(out.poses[:, 0], alone.poses[:, 0])
    np.testing.assert_array_equal(out.sigma_min[:, 0], alone.sigma_min[:, 0])
    np.testing.assert_allclose(out.poses[:, 1], legs[:, 1] - 0.5, rtol=0, atol=1e-15)


def test_the_default_home_modes_flag_what_the_type_cannot_follow():
    """ModuleType.home_modes (the default: home_pose, then follow) on a stacked tilter."""
    mod = Tilter.stack([Tilter(1.0), Tilter(0.5)])
    legs = np.array([[[1.1, 1.2, 1.3], [0.1, 0.2, 0.3]], [[0.5, 0.5, 0.5], [0.6, 0.7, 0.8]]])  # (2, k=2, 3)
    poses, home, ok = mod.home_modes(legs)
    np.testing.assert_array_equal(home, [[True, False], [False, True]])
    np.testing.assert_array_equal(ok, home)
    np.testing.assert_allclose(poses[0, 0], [0.1, 0.2, 0.3], atol=1e-15)
    assert np.isnan(poses[0, 1]).all() and np.isnan(poses[1, 0]).all()


def test_sweep_settings_use_the_modules_dof_and_leg_names(tmp_path):
    """A config's sweep limits have the shape (n, dof) and name the type's legs."""
    from shrm.io.config import load_config

    from pathlib import Path

    cfg = load_config(str(Path(__file__).resolve().parents[1] / "examples" / "paper.toml"))
    s = sweep_settings(cfg, leg_min=0.5, leg_max=2.0)
    assert s.leg_min.shape == (cfg.n, 3)
    with pytest.raises(ShrmError, match=r"module 1 leg r1 is out of scale"):
        sweep_settings(cfg, leg_max=1e300)


def test_the_compiled_sweep_springs_are_the_springs_of_the_type():
    """The spring stiffnesses of the compiled sweep kernel equal those of
    shrm.modules.ups_ps_rps.springs (to rounding: |Z|^3 is a product there, a power here)."""
    pytest.importorskip("numba")
    from shrm.modules.ups_ps_rps._kernels.sweep import spring_stiffness
    from shrm.modules.ups_ps_rps.springs import _spring_stiffness

    rng = np.random.default_rng(3)
    legs, Z = rng.uniform(0.3, 3.0, (200, 3)), rng.uniform(-2.0, 2.0, 200)
    poses = np.stack([Z, rng.uniform(-1, 1, 200), rng.uniform(-1, 1, 200)], -1)
    E, S, EI = rng.uniform(1e9, 3e11, 200), rng.uniform(1e-4, 1e-2, 200), rng.uniform(1e3, 1e5, 200)
    want = _spring_stiffness(legs, poses, E, S, EI)
    got = np.array([spring_stiffness(E[i] * S[i], EI[i], *legs[i], Z[i]) for i in range(200)])
    np.testing.assert_allclose(got, want, rtol=4 * np.finfo(float).eps, atol=0)


def _one_follow_per_entry(mod, legs, engine):
    """The reference of ModuleType.home_modes: each entry alone (home_pose, ik, follow of one module)."""
    flat = legs.reshape(-1, legs.shape[-1])
    mods = mod._each(flat.shape[0])
    poses, home, ok = np.full(flat.shape, np.nan), np.zeros(len(flat), bool), np.zeros(len(flat), bool)
    for k, (m, r) in enumerate(zip(mods, flat)):
        try:
            start = m.home_pose(r)
        except ShrmError:
            continue
        home[k] = True
        p, good = m.follow(m.ik(start), r, start, engine=engine)
        poses[k], ok[k] = np.where(good, p, np.nan), bool(good)
    return poses.reshape(legs.shape), home.reshape(legs.shape[:-1]), ok.reshape(legs.shape[:-1])


@pytest.mark.parametrize("config", ["hexapods", "rps3"])
@pytest.mark.parametrize("engine", ENGINES)
def test_the_default_home_modes_follow_all_entries_at_once_bit_for_bit(config, engine):
    """ModuleType.home_modes follows every entry with a home pose in one call of the type's follow
    (the modules side by side); its poses and flags are those of one follow per entry, bit for bit,
    on legs spread +/-40 % about a real config's (some paths meet a singularity) and rows too short
    for a home pose."""
    if engine == "numba":
        pytest.importorskip("numba")
    from pathlib import Path

    from shrm.io.config import load_config

    arm = Arm.from_config(load_config(str(Path(__file__).resolve().parents[1] / "examples" / f"{config}.toml")))
    (mod, idx, _), = arm.groups
    N = 40 if engine == "numba" else 6
    legs = np.asarray(arm.legs)[None] * np.random.default_rng(3).uniform(0.6, 1.4, (N,) + arm.legs.shape)
    legs[1, 2] *= 0.02  # (no home pose)
    got, want = mod.home_modes(legs, engine=engine), _one_follow_per_entry(mod, legs, engine)
    for g, w in zip(got, want):
        np.testing.assert_array_equal(g, w)
    assert not want[1][1, 2] and want[1].sum() == want[1].size - 1
    assert 0 < want[2].sum() < want[1].sum()  # (both outcomes of the path occur)
