"""``shrm ik`` and ``shrm path``: what they print and write, their exit codes (0 solved, 1 not
solved or not continuous, 2 bad input, one line, no traceback)."""
import dataclasses
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import shrm
from shrm.arm.ik import arm_ik
from shrm.arm.path.io import read_path
from shrm.cli import main

from conftest import EXAMPLES

PAPER = EXAMPLES / "paper.toml"
LIMITS = EXAMPLES / "paper_limits.toml"
TARGET = ["1.0", "0.2", "4.0"]  # m, near the paper arm's nominal end (1.11, 0.17, 4.12) m


def _json(capsys, argv, code=0):
    assert main(argv) == code
    return json.loads(capsys.readouterr().out)


def _code(argv):
    """The exit code of ``shrm argv``: main's return, or argparse's exit (bad options)."""
    try:
        return main(argv)
    except SystemExit as e:
        return e.code


def test_ik_position_target(capsys):
    doc = _json(capsys, ["ik", str(PAPER), "--target", *TARGET, "--json"])
    assert doc["status"] == "ok" and doc["ok"] and doc["target"]["rotation"] is None
    np.testing.assert_allclose(doc["end"]["position"], [1.0, 0.2, 4.0], atol=1e-9)
    sol = shrm.solve_arm(shrm.load_config(PAPER))
    r = arm_ik(sol.arm, np.array([1.0, 0.2, 4.0]), sol.legs, start_poses=sol.poses)
    np.testing.assert_array_equal([m["legs"] for m in doc["modules"]], r.legs)
    assert main(["ik", str(PAPER), "--target", *TARGET]) == 0
    out = capsys.readouterr().out
    assert "status: ok" in out and "target position" in out
    assert f"{r.legs[3, 2]:10.6f}" in out.splitlines()[-1]  # module 4's r3 in its row


def _reachable_pose():
    """End position (m) and rotation of the paper arm at its legs changed by a few percent (the
    target is reachable by construction, and near the start)."""
    cfg = shrm.load_config(PAPER)
    legs = np.asarray(shrm.solve_arm(cfg).legs) * (1 + 0.04 * np.array([[1, -1, 0.5], [0, 1, -1], [-0.5, 0, 1],
                                                                         [1, 0.5, -1]]))
    moved = cfg.replace(modules=tuple(dataclasses.replace(m, legs=tuple(float(x) for x in r))
                                      for m, r in zip(cfg.modules, legs)))
    T = shrm.solve_arm(moved).frames.platform2world[-1]
    return T[:3, 3], T[:3, :3]


def test_ik_rpy_is_rz_ry_rx_in_degrees(capsys):
    p, R_end = _reachable_pose()
    rpy = Rotation.from_matrix(R_end).as_euler("xyz", degrees=True)
    doc = _json(capsys, ["ik", str(PAPER), "--target", *map(repr, p.tolist()), "--rpy", *map(repr, rpy.tolist()),
                         "--json"])
    R = Rotation.from_euler("xyz", rpy, degrees=True).as_matrix()  # fixed axes: Rz(y) Ry(p) Rx(r)
    np.testing.assert_allclose(doc["target"]["rotation"], R, atol=1e-15)
    assert doc["status"] == "ok"
    np.testing.assert_allclose(doc["end"]["rotation"], R, atol=1e-8)
    assert doc["orientation_error"] < 1e-9


def test_ik_unreachable_is_exit_1_with_the_status(capsys):
    assert main(["ik", str(LIMITS), "--target", "30", "0", "0"]) == 1
    c = capsys.readouterr()
    assert "status: " in c.out and "status: ok" not in c.out
    err = c.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("shrm: ik: ") and "Traceback" not in c.err


@pytest.mark.parametrize("argv, message", [
    (["--target", "1", "2"], "expected 3 arguments"),
    (["--target", "1", "nan", "2"], "must be a finite number"),
    (["--target", "1", "x", "2"], "expected a number"),
    (["--target", *TARGET, "--rpy", "1", "2", "inf"], "must be a finite number"),
    (["--target", *TARGET, "--max-iter", "0"], "positive integer"),
    (["--target", *TARGET, "--tol-position", "-1"], "finite positive"),
])
def test_ik_bad_options_exit_2(capsys, argv, message):
    assert _code(["ik", str(PAPER), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_ik_bad_config_exit_2(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(PAPER.read_text().replace("L = 1.10", "L = -1.10"))
    assert main(["ik", str(bad), "--target", *TARGET]) == 2
    assert capsys.readouterr().err.startswith("shrm: error: modules[1].L")
    assert main(["ik", str(tmp_path / "none.toml"), "--target", *TARGET]) == 2


def test_path_line_to_csv(capsys, tmp_path):
    out = tmp_path / "line.csv"
    assert main(["path", str(LIMITS), "--line", "1.1", "0.17", "4.1", "--to", "1.2", "0.1", "4.0", "--steps", "40",
                 "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "41 samples" in text and "status: ok 41" in text and "fastest timing under rate_max" in text
    assert "= 1.000000 of its limit 0.5 m/s" in text
    p = read_path(out)
    assert p.n_samples == 41 and p.ok and p.targets.shape == (41, 4, 4)
    sol = shrm.solve_arm(shrm.load_config(LIMITS))
    np.testing.assert_allclose(p.end_pose[:, :3, :3], np.broadcast_to(sol.frames.end_rotation, (41, 3, 3)),
                               atol=1e-9)  # the nominal end rotation held
    np.testing.assert_allclose(p.end_pose[[0, -1], :3, 3], [[1.1, 0.17, 4.1], [1.2, 0.1, 4.0]], atol=1e-9)


def test_path_circle_position_only_to_json(capsys, tmp_path):
    out = tmp_path / "circle.json"
    assert main(["path", str(PAPER), "--circle", "1.0", "0.17", "4.1", "--radius", "0.1", "--normal", "0", "1", "1",
                 "--steps", "24", "--position-only", "--duration", "3", "-o", str(out)]) == 0
    assert "equally spaced in time" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert doc["format"] == "shrm path 1" and doc["target"] == "position" and doc["samples"] == 25
    assert doc["rate_limits_mps"] is None and doc["t_s"][-1] == 3.0
    p = read_path(out)
    np.testing.assert_allclose(np.linalg.norm(p.end_pose[:, :3, 3] - [1.0, 0.17, 4.1], axis=-1), 0.1, atol=1e-9)


def test_path_not_solved_is_exit_1(capsys, tmp_path):
    out = tmp_path / "far.csv"
    assert main(["path", str(LIMITS), "--line", "1.1", "0.17", "4.1", "--to", "30", "0", "0", "--steps", "4",
                 "--position-only", "-o", str(out)]) == 1
    c = capsys.readouterr()
    assert "status: ok" in c.out and out.exists()
    err = c.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("shrm: path: ") and "not solved or not continuous" in err[0]


@pytest.mark.parametrize("argv, message", [
    (["--line", "1", "0", "4", "--steps", "3"], "--line needs --to"),
    (["--circle", "1", "0", "4", "--steps", "8"], "--circle needs --radius"),
    (["--circle", "1", "0", "4", "--radius", "0.1", "--steps", "2"], "at least 3"),
    (["--line", "1", "0", "4", "--to", "1", "0", "4", "--radius", "1", "--steps", "3"], "belong to --circle"),
    (["--line", "1", "0", "4", "--circle", "1", "0", "4", "--steps", "3"], "not allowed with"),
    (["--line", "1", "0", "4", "--to", "1", "0", "4", "--steps", "3", "-o", "p.txt"], ".csv or .json"),
    (["--circle", "1", "0", "4", "--radius", "0.1", "--normal", "0", "0", "0", "--steps", "8"], "non-zero"),
    (["--line", "1", "0", "4", "--to", "1", "0", "4"], "required: --steps"),
])
def test_path_bad_options_exit_2(capsys, argv, message):
    assert _code(["path", str(PAPER), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
