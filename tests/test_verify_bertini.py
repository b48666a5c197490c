"""Bertini 2 against shrm: every module's assembly modes (issue 12, part 4).

Pinned numbers: the counts (8 real modes, 24 finite solutions, 48 paths) are engine runs of
Bertini 4.0.0 on the paper's PM 1 (``shrm verify examples/paper.toml --engine bertini``) and
agree with shrm's module_fk_all; the distances measured there are 7e-14 .. 2e-13 (m, rad),
so the bound 1e-9 is the verify default (POSE_TOL_DEFAULT), not a tuned value.
"""
import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import EXAMPLES, ROOT
from shrm import load_config, module_fk_all, solve_arm
from shrm.modules.ups_ps_rps.conventions import base_points, platform_points, platform_rotation
from shrm.errors import MissingExtraError
from shrm.tolerances import POSE_TOL_DEFAULT
from shrm.verify import verify_arm
from shrm.verify._engines import import_bertini
from shrm.modules import UpsPsRps
from shrm.modules.ups_ps_rps.homotopy import leg_polynomials
from shrm.verify.bertini_check import compare_modes, module_modes_bertini
from test_verify_arms import random_arm, random_arms

bertini = pytest.importorskip("bertini")

PAPER = EXAMPLES / "paper.toml"


def _legs_from_geometry(L, l, pose):
    """|o + R B_j - A_j| (m) straight from the joint positions of shrm.conventions."""
    o = np.array([0.0, 0.0, pose[0]])
    R = platform_rotation(pose[1], pose[2])
    return np.linalg.norm(o + platform_points(l) @ R.T - base_points(L), axis=-1)


def test_leg_polynomials_vanish_at_poses_built_from_the_geometry(rng):
    for _ in range(20):
        L = rng.uniform(0.3, 2.0)
        l = L * rng.uniform(0.2, 1.2)
        pose = np.array([L * rng.uniform(-2.0, 2.0), *rng.uniform(-np.pi, np.pi, 2)])
        legs = _legs_from_geometry(L, l, pose)
        x = (pose[0] / L, np.cos(pose[1]), np.sin(pose[1]), np.cos(pose[2]), np.sin(pose[2]))
        assert np.max(np.abs(leg_polynomials(x, L, l, legs))) < 1e-13
        wrong = (x[0] * 1.01,) + x[1:]
        assert np.max(np.abs(leg_polynomials(wrong, L, l, legs))) > 1e-6


def test_paper_module_1_matches_module_fk_all():
    m = load_config(PAPER).modules[0]
    shrm_modes, _ = module_fk_all(m.L, m.l, m.legs).modes()
    bm = module_modes_bertini(UpsPsRps(m.L, m.l), m.legs)
    assert (bm.paths, bm.finite, bm.failed) == (48, 24, 0)
    count_a, count_b, dist = compare_modes(shrm_modes, bm.poses)
    assert count_a == count_b == 8
    assert dist <= POSE_TOL_DEFAULT
    assert np.all(bm.imag < 1e-12)
    assert bm.log == ""


def test_compare_modes_catches_a_wrong_mode_set():
    m = load_config(PAPER).modules[0]
    good, _ = module_fk_all(m.L, m.l, m.legs).modes()
    assert compare_modes(good, good) == (8, 8, 0.0)
    wrapped = good + [0.0, 2 * np.pi, -2 * np.pi]       # the same modes, angles off by 2 pi
    assert compare_modes(good, wrapped)[2] < 1e-12
    missing = compare_modes(good[1:], good)
    assert missing[:2] == (7, 8) and missing[2] > 1e-3   # the dropped mode has no partner
    doubled = np.vstack([good[:-1], good[:1]])           # a mode twice, another missing
    assert compare_modes(doubled, good)[:2] == (8, 8) and compare_modes(doubled, good)[2] > 1e-3
    shifted = good.copy()
    shifted[3, 1] += 1e-7
    assert compare_modes(shifted, good)[2] > POSE_TOL_DEFAULT
    assert compare_modes(np.zeros((0, 3)), good)[2] == np.inf
    assert compare_modes(np.zeros((0, 3)), np.zeros((0, 3))) == (0, 0, 0.0)


def test_small_random_arm_passes_and_a_wrong_mode_set_fails(capfd, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                       # Bertini's records would land here
    cfg, _ = random_arm(np.random.default_rng(1212), 2)
    sol = solve_arm(cfg)
    rec = bertini.recording()
    rep = verify_arm(sol, engines=("bertini",))
    assert rep.ok and rep.mujoco is None and rep.opensees is None
    bt = rep.bertini
    assert np.array_equal(bt.count_shrm, bt.count_bertini) and bt.mode_count_mismatch == 0
    assert bt.pose_error_max <= POSE_TOL_DEFAULT and list(bt.paths) == [48, 48]
    out, err = capfd.readouterr()
    assert out == "" and err == ""                    # nothing of Bertini's on stdout/stderr
    assert list(tmp_path.iterdir()) == [] and bertini.recording() == rec
    doc = rep.to_json()
    json.dumps(doc, allow_nan=False)
    assert [c["name"] for c in doc["checks"]] == ["mode_count_mismatch", "pose_error_max"]
    assert doc["bertini"]["modules"][0]["count_bertini"] == len(sol.modules[0].modes)
    assert "modes Bertini" in rep.to_text() and "result: ok" in rep.to_text()

    bad = list(sol.modules)
    bad[1] = dataclasses.replace(bad[1], modes=bad[1].modes[1:])      # shrm "misses" a mode
    rep_bad = verify_arm(dataclasses.replace(sol, modules=tuple(bad)), engines=("bertini",))
    assert not rep_bad.ok and rep_bad.bertini.mode_count_mismatch == 1
    assert rep_bad.bertini.pose_error[1] > POSE_TOL_DEFAULT
    assert "COUNTS DIFFER" in rep_bad.to_text()


def test_random_six_module_arm_passes():
    cfg = next(cfg for cfg, _ in random_arms() if cfg.n == 6)      # the acceptance's n = 6 arm
    bt = verify_arm(cfg, engines=("bertini",)).bertini
    assert bt.mode_count_mismatch == 0 and bt.pose_error_max <= POSE_TOL_DEFAULT
    assert bt.failed.sum() == 0 and list(bt.finite) == [24] * 6


def test_missing_bertini_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "bertini", None)
    with pytest.raises(MissingExtraError, match=r"bertini2.*shrm\[verify\]"):
        import_bertini()


def test_cli_engine_bertini_on_the_paper_arm():
    r = subprocess.run([sys.executable, "-m", "shrm", "verify", str(PAPER), "--engine", "bertini", "--json"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    doc = json.loads(r.stdout)
    assert doc["ok"] is True and doc["mujoco"] is None and doc["opensees"] is None
    mods = doc["bertini"]["modules"]
    assert [m["count_shrm"] for m in mods] == [m["count_bertini"] for m in mods] == [8, 8, 8, 8]
    assert doc["bertini"]["pose_error_max"] <= POSE_TOL_DEFAULT
