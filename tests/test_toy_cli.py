"""``shrm ik`` and ``shrm path`` on an arm of the toy 3-P type and a 2-UPS/PS+RPS module
(tests/toytype/data/toy_mixed.toml, the toy registered): the generic arm IK solves it, and
the legs it prints and writes put the end on the target through the toy's own kinematics."""
import json
import pathlib

import numpy as np
import pytest

import shrm
from shrm.arm.path.io import read_path
from shrm.cli import main
from toytype import registered

CONFIG = pathlib.Path(__file__).resolve().parent / "toytype" / "data" / "toy_mixed.toml"
ENGINES = ["numpy", "auto"]


def _arm_and_end(legs, poses_of):
    """The toy arm and the end position (m) at legs (n, 3): each module's pose by its own FK
    (the 2-UPS/PS+RPS module: the pose the command gave, ``poses_of``)."""
    arm = shrm.Arm.from_config(shrm.load_config(CONFIG))
    poses = np.array([m.fk(legs[k]) if hasattr(m, "fk") else poses_of[k] for k, m in enumerate(arm.modules)])
    return arm, shrm.arm_fk_modules(arm, poses[None], engine="numpy").platform2world[0, -1, :3, 3]


@pytest.mark.parametrize("engine", ENGINES)
def test_ik_on_a_toy_arm(capsys, engine):
    with registered():
        assert main(["ik", str(CONFIG), "--target", "0.3", "0.2", "3.0", "--engine", engine, "--json"]) == 0
        doc = json.loads(capsys.readouterr().out)
        assert doc["status"] == "ok"
        legs = np.array([m["legs"] for m in doc["modules"]])
        poses = np.array([list(m["pose"].values()) for m in doc["modules"]])
        _, end = _arm_and_end(legs, poses)
    np.testing.assert_allclose(end, [0.3, 0.2, 3.0], atol=1e-8)


@pytest.mark.parametrize("engine", ENGINES)
def test_path_on_a_toy_arm(capsys, tmp_path, engine):
    out = tmp_path / "line.json"
    with registered():
        assert main(["path", str(CONFIG), "--line", "0.3", "0.2", "3.0", "--to", "0.35", "0.1", "2.95", "--steps", "8",
                     "--position-only", "--engine", engine, "-o", str(out)]) == 0
        capsys.readouterr()
        p = read_path(out)
        assert p.ok and p.n_samples == 9
        ends = np.array([_arm_and_end(p.legs[i], p.poses[i])[1] for i in range(9)])
    assert p.targets.shape == (9, 3)  # (position targets)
    np.testing.assert_allclose(ends, p.targets, atol=1e-8)


def test_path_csv_names_the_toy_pose_and_legs(capsys, tmp_path):
    """The path CSV of the toy arm names each module's columns by its type (the toy: legs p1..p3,
    pose x, y, z in m; the 2-UPS/PS+RPS module: r1..r3, Z, beta, lambda), and reads back."""
    out = tmp_path / "line.csv"
    with registered():
        assert main(["path", str(CONFIG), "--line", "0.3", "0.2", "3.0", "--to", "0.35", "0.1", "2.95", "--steps", "4",
                     "--position-only", "--engine", "numpy", "-o", str(out)]) == 0
        capsys.readouterr()
        head = [ln for ln in out.read_text().splitlines() if not ln.startswith("#")][0].split(",")
        p = read_path(out)
        kinds = [type(m).__name__ for m in shrm.Arm.from_config(shrm.load_config(CONFIG)).modules]
    for i, kind in enumerate(kinds, start=1):
        want = ([f"m{i}_p1_m", f"m{i}_x_m", f"m{i}_y_m", f"m{i}_z_m"] if kind != "UpsPsRps" else
                [f"m{i}_r1_m", f"m{i}_Z_m", f"m{i}_beta_rad", f"m{i}_lambda_rad"])
        assert all(c in head for c in want), (kind, want)
    assert p.ok and p.n_samples == 5 and [nm for nm, _ in p.names[0][1]] == (
        ["x", "y", "z"] if kinds[0] != "UpsPsRps" else ["Z", "beta", "lambda"])
