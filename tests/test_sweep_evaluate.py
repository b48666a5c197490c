"""shrm.sweep.evaluate: the batched arm evaluator equals solve_arm sample by sample, flags the
samples whose path from home meets a singularity without touching the others; and the
continuation's on_failure="flag"."""
import dataclasses
import importlib

import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import load_config, solve_arm
from shrm.arm.model import Arm
from shrm.modules.ups_ps_rps.working_mode import continuation
from shrm.errors import SingularityError
from shrm.sweep import NO_HOME, OK, SINGULAR_PATH, evaluate

#: legs (L = 1, l = 0.8) whose straight path from home folds at 73 % (tests/test_working_mode.py)
FOLD = (1.0, 0.8, [1.6599155144732247, 0.5455190114937067, 1.5604476434834353])
N_SAMPLES, N_CHECKED = 200, 20


def _bits(a):
    return np.ascontiguousarray(a).view(np.uint8)


def _with_legs(cfg, legs):
    return cfg.replace(modules=tuple(dataclasses.replace(m, legs=tuple(float(x) for x in new))
                                     for m, new in zip(cfg.modules, legs)))


def _close(a, b, rel=1e-10):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert np.max(np.abs(a - b)) <= rel * np.max(np.abs(b)), (a, b)


@pytest.fixture(scope="module")
def paper():
    cfg = load_config(EXAMPLES / "paper.toml")
    base = np.array([m.legs for m in cfg.modules])
    legs = base * np.random.default_rng(7).uniform(0.9, 1.1, (N_SAMPLES,) + base.shape)
    arm = Arm.from_config(cfg)
    return cfg, arm, legs, evaluate(arm, legs, cfg.wrench)


def test_shapes_and_all_paper_samples_ok(paper):
    cfg, arm, legs, r = paper
    N, n = legs.shape[:2]
    assert r.poses.shape == (N, n, 3) and r.status.shape == (N,) and r.status.dtype == np.int8
    assert r.end_position.shape == (N, 3) and r.end_rotation.shape == (N, 3, 3)
    assert r.sigma_min.shape == (N, n) and r.cond.shape == (N,) and r.deformation.shape == (N, 6)
    assert (r.status == OK).all() and np.isfinite(r.cond).all() and (r.k_trans_min > 0).all()
    assert (r.k_rot_min > 0).all() and (r.sigma_min > 0).all()


def test_equals_solve_arm_per_sample(paper):
    cfg, arm, legs, r = paper
    for i in range(N_CHECKED):
        sol = solve_arm(_with_legs(cfg, legs[i]))
        _close(r.poses[i], sol.poses)
        _close(r.end_position[i], sol.frames.end_position)
        _close(r.end_rotation[i], sol.frames.end_rotation)
        K = sol.statics.stiffness
        _close(r.k_trans_min[i], np.linalg.eigvalsh(K[:3, :3])[0])
        _close(r.k_rot_min[i], np.linalg.eigvalsh(K[3:, 3:])[0])
        _close(r.deformation[i], sol.statics.deformation)
        G = sol.statics.G
        J = np.concatenate([G[k][:, :3] for k in range(arm.n)], axis=1)  # 6 x 3n
        _close(r.cond[i], np.linalg.cond(J), 1e-8)


def test_working_modes_are_the_per_sample_continuation(paper):
    cfg, arm, legs, r = paper
    L = np.array([m.L for m in cfg.modules])
    l = np.array([m.l for m in cfg.modules])
    for i in range(N_CHECKED):
        poses, _ = continuation(L, l, legs[i])
        np.testing.assert_array_equal(r.poses[i], poses)


def _one_module_batch(n_good=6):
    L, l, fold = FOLD
    rng = np.random.default_rng(11)
    good = np.array([1.1, 1.2, 1.25]) * rng.uniform(0.9, 1.1, (n_good, 3))
    legs = np.insert(good, 2, fold, axis=0)[:, None, :]  # (n_good + 1, 1, 3), the fold at 2
    cfg = load_config(EXAMPLES / "paper.toml")
    cfg = cfg.replace(modules=(dataclasses.replace(cfg.modules[0], module=type(cfg.modules[0].module)(L, l), legs=tuple(fold)),))
    return Arm.from_config(cfg), legs, cfg


def test_singular_path_sample_is_flagged_and_the_others_unchanged():
    arm, legs, cfg = _one_module_batch()
    W = np.array(cfg.wrench)
    r = evaluate(arm, legs, W)
    assert r.status[2] == SINGULAR_PATH and (np.delete(r.status, 2) == OK).all()
    for name in ("poses", "end_position", "end_rotation", "sigma_min", "cond", "k_trans_min", "k_rot_min",
                 "deformation"):
        a = getattr(r, name)
        assert np.isnan(a[2]).all(), name
        alone = getattr(evaluate(arm, np.delete(legs, 2, axis=0), W), name)
        np.testing.assert_array_equal(_bits(np.delete(a, 2, axis=0)), _bits(alone), err_msg=name)
    # the default still raises
    with pytest.raises(SingularityError, match="meets a singularity"):
        solve_arm(cfg)


def test_no_home_sample_is_flagged():
    arm, legs, _ = _one_module_batch(2)
    legs = legs.copy()
    legs[0] = 0.1  # r_bar = 0.1 m <= |L - l| = 0.2 m
    r = evaluate(arm, legs)
    assert r.status.tolist() == [NO_HOME, OK, SINGULAR_PATH]
    assert np.isnan(r.poses[0]).all() and np.isnan(r.k_trans_min[0]) and np.isfinite(r.k_trans_min[1])
    np.testing.assert_array_equal(r.deformation[1], 0.0)  # default wrench: zeros


def test_continuation_flag_mode():
    L, l, fold = FOLD
    legs = np.array([[1.1, 1.2, 1.25], fold, [1.0, 1.3, 1.2]])
    with pytest.raises(SingularityError, match="module 2") as e:
        continuation(L, l, legs)
    assert e.value.index == 1
    poses, info = continuation(L, l, legs, on_failure="flag")
    assert info["failed"].tolist() == [False, True, False]
    assert np.isnan(poses[1]).all() and np.isfinite(poses[[0, 2]]).all()
    good, good_info = continuation(L, l, legs[[0, 2]])
    np.testing.assert_array_equal(_bits(poses[[0, 2]]), _bits(good))
    np.testing.assert_array_equal(info["steps"][[0, 2]], good_info["steps"])
    assert "failed" not in good_info  # on_failure="raise": the info of before
    p1, i1 = continuation(L, l, fold, on_failure="flag")
    assert i1["failed"] is True and np.isnan(p1).all()


def test_numerics_continuation_flag_with_grid():
    from shrm.modules.ups_ps_rps.working_mode import follow_leg_path, home_pose
    L, l, fold = FOLD
    legs = np.array([[1.1, 1.2, 1.25], fold])
    x0, r0 = home_pose(L, l, legs)
    Lb, lb = np.full(2, L), np.full(2, l)
    grid = np.linspace(0, 1, 5)
    res = follow_leg_path(Lb, lb, x0, r0, legs, grid=grid, on_failure="flag")
    assert res.failed.tolist() == [False, True] and np.isnan(res.poses[1]).all()
    assert np.isnan(res.grid_poses[:, 1]).all() and np.isfinite(res.grid_poses[:, 0]).all()
    ref = follow_leg_path(Lb[:1], lb[:1], x0[:1], r0[:1], legs[:1], grid=grid)
    assert ref.failed is None
    np.testing.assert_array_equal(_bits(res.grid_poses[:, 0]), _bits(ref.grid_poses[:, 0]))
    with pytest.raises(Exception, match="on_failure"):
        follow_leg_path(Lb, lb, x0, r0, legs, on_failure="ignore")


def test_numpy_engine_agrees(paper):
    cfg, arm, legs, r = paper
    r_np = evaluate(arm, legs[:N_CHECKED], cfg.wrench, engine="numpy")
    assert r_np.engine == "numpy" and (r_np.status == OK).all()
    for name in ("poses", "end_position", "k_trans_min", "k_rot_min", "deformation", "cond"):
        _close(getattr(r_np, name), getattr(r, name)[:N_CHECKED], 1e-8)


def test_singular_jacobian_keeps_the_poses_and_drops_the_stiffness(paper, monkeypatch):
    ev = importlib.import_module("shrm.sweep.evaluator")
    cfg, arm, legs, r = paper
    bound = float(np.median(r.cond[:N_CHECKED]))
    monkeypatch.setattr(ev, "COND_MAX_DEFAULT", bound)  # a bound half of the samples exceed
    s = evaluate(arm, legs[:N_CHECKED], cfg.wrench)
    bad = r.cond[:N_CHECKED] > bound
    assert bad.any() and (~bad).any()
    np.testing.assert_array_equal(s.status, np.where(bad, ev.SINGULAR_JACOBIAN, OK))
    np.testing.assert_array_equal(s.poses, r.poses[:N_CHECKED])
    np.testing.assert_array_equal(s.end_position, r.end_position[:N_CHECKED])
    np.testing.assert_array_equal(s.cond, r.cond[:N_CHECKED])
    assert np.isnan(s.k_trans_min[bad]).all() and np.isnan(s.deformation[bad]).all()
    np.testing.assert_array_equal(s.k_rot_min[~bad], r.k_rot_min[:N_CHECKED][~bad])
