"""The compiled route of shrm.sweep.evaluate (a ``box`` and the numba engine: tables of working
modes, shrm.modules.ups_ps_rps.sweep_table, and one kernel per sample, shrm.modules.ups_ps_rps._kernels.sweep) keeps the evaluator's
definitions: its working modes are the continuation's, its end pose, sigma_min, cond, stiffness
and deflection today's evaluator's (the continuation route) to 1e-10, samples whose path meets a
singularity are flagged, and a sample's bits depend on the box and its legs only."""
import dataclasses
import importlib

import numpy as np
import pytest

pytest.importorskip("numba", reason="numba (extra 'fast') not installed")

from conftest import EXAMPLES  # noqa: E402
from shrm import load_config, solve_arm  # noqa: E402
from shrm.arm.model import Arm  # noqa: E402
from shrm.modules.ups_ps_rps.working_mode import continuation  # noqa: E402
from shrm.errors import ShrmError  # noqa: E402
from shrm.modules.ups_ps_rps.pose import pose_distance  # noqa: E402
from shrm.sweep import OK, SINGULAR_PATH, evaluate, sweep_settings  # noqa: E402
from shrm.modules.ups_ps_rps.sweep import table_modes  # noqa: E402
from shrm.sweep.sampling import sample_chunk  # noqa: E402
from shrm.sweep.task import SweepJob, compute_chunk  # noqa: E402

#: samples checked against the per-sample continuation (benchmarks/sweep.py checks 10 000)
N_MODES = 1000
#: samples checked against today's evaluator, and against solve_arm
N_VALUES, N_SOLVE = 300, 5
#: relative agreement of the values (issue 15), and of the poses (Z/L and rad): both solve the
#: leg equations to the rounding level
REL = 1e-10
POSE_TOL = 1e-13
#: a box of one module (L = 1 m, l = 0.8 m) across the fold of tests/test_sweep_evaluate.py's
#: FOLD path: about half of its samples have a path from home that meets a singularity
FOLD_MODULE = (1.0, 0.8)
FOLD_BOX = ([1.41, 0.62, 1.38], [1.61, 0.82, 1.58])
FIELDS = ("poses", "status", "end_position", "end_rotation", "sigma_min", "cond", "k_trans_min", "k_rot_min",
          "deformation")


def _bits(a):
    return np.ascontiguousarray(a).view(np.uint8)


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert np.array_equal(np.isnan(a), np.isnan(b))
    return float(np.nanmax(np.abs(a - b)) / np.nanmax(np.abs(b)))


@pytest.fixture(scope="module")
def paper():
    cfg = load_config(EXAMPLES / "paper.toml")
    s = sweep_settings(cfg)
    box = (s.leg_min, s.leg_max)
    legs = sample_chunk(s.leg_min, s.leg_max, "uniform", 5, 0, N_MODES, N_MODES)
    arm = Arm.from_config(cfg)
    return cfg, arm, box, legs, evaluate(arm, legs, cfg.wrench, box=box)


def _sizes(arm):
    return np.array([m.L for m in arm.modules]), np.array([m.l for m in arm.modules])


def test_fast_modes_are_the_continuations(paper):
    cfg, arm, box, legs, r = paper
    assert r.route == "table" and r.engine == "numba"
    L, l = _sizes(arm)
    ref, info = continuation(np.broadcast_to(L, legs.shape[:2]), np.broadcast_to(l, legs.shape[:2]), legs,
                             on_failure="flag")
    np.testing.assert_array_equal(r.status == OK, ~info["failed"].any(-1))
    ok = r.status == OK
    assert ok.mean() > 0.99
    assert pose_distance(r.poses[ok], ref[ok], L).max() <= POSE_TOL
    from_table = table_modes(arm, legs, L, l, box)[4]
    assert from_table.mean() > 0.99  # the table made them, not the fallback


def test_fast_values_equal_todays_evaluator(paper):
    cfg, arm, box, legs, r = paper
    ref = evaluate(arm, legs[:N_VALUES], cfg.wrench)
    assert ref.route == "continuation"
    np.testing.assert_array_equal(r.status[:N_VALUES], ref.status)
    for name in FIELDS[2:]:
        assert _rel(getattr(r, name)[:N_VALUES], getattr(ref, name)) <= REL, name


def test_fast_values_equal_solve_arm(paper):
    cfg, arm, box, legs, r = paper
    for i in range(N_SOLVE):
        c = cfg.replace(modules=tuple(dataclasses.replace(m, legs=tuple(float(x) for x in new))
                                      for m, new in zip(cfg.modules, legs[i])))
        sol = solve_arm(c)
        K = sol.statics.stiffness
        assert _rel(r.end_position[i], sol.frames.end_position) <= REL
        assert _rel(r.end_rotation[i], sol.frames.end_rotation) <= REL
        assert _rel(r.k_trans_min[i], np.linalg.eigvalsh(K[:3, :3])[0]) <= REL
        assert _rel(r.k_rot_min[i], np.linalg.eigvalsh(K[3:, 3:])[0]) <= REL
        assert _rel(r.deformation[i], sol.statics.deformation) <= REL


def test_samples_across_a_singularity_are_flagged():
    L, l = FOLD_MODULE
    cfg = load_config(EXAMPLES / "paper.toml")
    cfg = cfg.replace(modules=(dataclasses.replace(cfg.modules[0], module=type(cfg.modules[0].module)(L, l)),))
    arm = Arm.from_config(cfg)
    lo, hi = np.array(FOLD_BOX[0]), np.array(FOLD_BOX[1])
    legs = (lo + np.random.default_rng(3).random((2000, 3)) * (hi - lo))[:, None, :]
    r = evaluate(arm, legs, cfg.wrench, box=(lo[None], hi[None]))
    ref, info = continuation(L, l, legs[:, 0], on_failure="flag")
    np.testing.assert_array_equal(r.status == SINGULAR_PATH, info["failed"])
    assert 0.2 < info["failed"].mean() < 0.8
    ok = ~info["failed"]
    assert pose_distance(r.poses[ok, 0], ref[ok], L).max() <= POSE_TOL
    from_table = table_modes(arm, legs, np.array([L]), np.array([l]), (lo[None], hi[None]))[4][:, 0]
    assert from_table.mean() > 0.2 and not (from_table & info["failed"]).any()


def test_bits_depend_on_the_box_and_the_legs_only(paper):
    cfg, arm, box, legs, r = paper
    part = [evaluate(arm, legs[a:b], cfg.wrench, box=box) for a, b in ((0, 7), (7, 400), (400, N_MODES))]
    for name in FIELDS:
        np.testing.assert_array_equal(_bits(np.concatenate([getattr(p, name) for p in part])),
                                      _bits(getattr(r, name)), err_msg=name)
    # chunks of a sobol sweep (chunk c is a slice of one sequence) give the same bits at any chunk size
    s = dataclasses.replace(sweep_settings(cfg), method="sobol")
    runs = []
    for chunk in (40, 25):
        job = SweepJob(cfg=cfg, settings=s, n_samples=100, chunk_size=chunk, engine="numba", path="")
        runs.append([compute_chunk(job, c) for c in range(-(-100 // chunk))])
    for name in FIELDS:
        a, b = (np.concatenate([getattr(x[1], name) for x in run]) for run in runs)
        np.testing.assert_array_equal(_bits(a), _bits(b), err_msg=name)


def test_kinematics_only_and_legs_outside_the_box(paper):
    cfg, arm, box, legs, r = paper
    out = legs[:50].copy()
    out[::2, 1, 0] = box[1][1, 0] + 0.01  # beyond leg_max: continued from home
    kin = evaluate(arm, out, cfg.wrench, box=box, stiffness=False)
    ref = evaluate(arm, out, cfg.wrench)
    np.testing.assert_array_equal(kin.status, ref.status)
    for name in ("poses", "end_position", "end_rotation", "sigma_min"):
        assert _rel(getattr(kin, name), getattr(ref, name)) <= REL, name
    assert np.isnan(kin.cond).all() and np.isnan(kin.k_trans_min).all() and np.isnan(kin.deformation).all()
    np.testing.assert_array_equal(_bits(kin.poses[1::2]), _bits(r.poses[1:50:2]))


def test_singular_jacobian_status_as_todays(paper, monkeypatch):
    ev = importlib.import_module("shrm.sweep.evaluator")
    cfg, arm, box, legs, r = paper
    monkeypatch.setattr(ev, "COND_MAX_DEFAULT", float(np.median(r.cond[:40])))
    fast, ref = evaluate(arm, legs[:40], cfg.wrench, box=box), evaluate(arm, legs[:40], cfg.wrench)
    assert (fast.status == ev.SINGULAR_JACOBIAN).any() and (fast.status == OK).any()
    np.testing.assert_array_equal(fast.status, ref.status)
    for name in ("cond", "k_trans_min", "k_rot_min", "deformation"):
        assert _rel(getattr(fast, name), getattr(ref, name)) <= REL, name


@pytest.mark.parametrize("box", [(np.ones((4, 3)),), (np.ones((3, 3)), np.full((3, 3), 2.0)),
                                 (np.full((4, 3), 2.0), np.ones((4, 3)))])
def test_bad_box_is_refused(paper, box):
    cfg, arm, _, legs, _ = paper
    with pytest.raises(ShrmError, match="box"):
        evaluate(arm, legs[:2], box=box)
