"""An arm mixing 3-leg and 6-leg modules (examples/mixed_hexapod.toml: two 3-RPS, two 6-UPS)
through the commands: its per-leg arrays are (n, 6), a 3-RPS module's last three columns NaN
(shrm.arm.model's layout), and no command shows the padding.  The hexapods' all-solutions
solver is replaced by the continued stand-in (tests/hexapod_fixtures.py) to keep this lean."""
import json
import sys

import numpy as np
import pytest

from conftest import EXAMPLES
from hexapod_fixtures import continued_solver
from shrm.arm.model import Arm, pad_rows
from shrm.cli import main
from shrm.io.config import load_config

MIXED = str(EXAMPLES / "mixed_hexapod.toml")


def _without_compile_notice(err):
    """stderr without numba's one-time compile notice (a first run with an empty cache)."""
    from shrm._numba_cache import COMPILE_NOTICE
    return "".join(line for line in err.splitlines(True) if not line.startswith(COMPILE_NOTICE[:30]))


@pytest.fixture(autouse=True)
def solver(monkeypatch):
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", continued_solver())


def test_pad_rows_pads_with_nan_and_leaves_rows_of_one_length_alone():
    assert np.array_equal(pad_rows([[1, 2], [3, 4, 5]]), [[1, 2, np.nan], [3, 4, 5]], equal_nan=True)
    same = pad_rows([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    assert same.dtype == float and np.array_equal(same, [[1, 2, 3], [4, 5, 6]])


def test_the_mixed_arm_has_six_columns_and_a_mask_of_its_legs():
    arm = Arm.from_config(load_config(MIXED))
    assert arm.dofs == (3, 3, 6, 6) and arm.dof == 6 and arm.mixed_dof
    assert np.array_equal(arm.leg_mask.sum(-1), [3, 3, 6, 6])
    assert np.isnan(arm.legs[:2, 3:]).all() and np.isfinite(arm.legs[arm.leg_mask]).all()


def test_an_arm_of_one_dof_is_not_padded():
    arm = Arm.from_config(load_config(EXAMPLES / "paper.toml"))
    assert not arm.mixed_dof and arm.legs.shape == (arm.n, 3) and arm.leg_mask.all()


def test_shrm_solve_json_gives_each_module_its_own_legs_and_pose(capsys):
    assert main(["solve", MIXED, "--json"]) == 0
    out = capsys.readouterr().out
    assert "NaN" not in out
    mods = json.loads(out)["modules"]
    assert [len(m["legs"]) for m in mods] == [3, 3, 6, 6]
    assert [len(m["leg_forces"]) for m in mods] == [3, 3, 6, 6]
    assert [sorted(m["working"]) for m in mods[1:3]] == [
        sorted(["Z", "beta", "lambda", "how", "index", "transform"]),
        sorted(["x", "y", "z", "rx", "ry", "rz", "how", "index", "transform"])]
    assert all(np.shape(m["working"]["transform"]) == (4, 4) for m in mods)


def test_shrm_solve_prints_every_module(capsys):
    assert main(["solve", MIXED]) == 0
    out = capsys.readouterr().out
    assert out.count("] m (3-RPS)") == 2 and out.count("] m (6-UPS)") == 2 and "nan" not in out.lower()


@pytest.mark.parametrize("command, name", [("plot", "arm.png"), ("view", "arm.html"), ("export-mjcf", "arm.xml")])
def test_plot_view_and_export_mjcf_write_their_file(tmp_path, capsys, command, name):
    assert main([command, MIXED, "-o", str(tmp_path / name)]) == 0
    assert (tmp_path / name).stat().st_size > 0


@pytest.mark.parametrize("engine", ["mujoco", "opensees"])
def test_verify_mujoco_and_opensees_agree(capsys, engine):
    pytest.importorskip({"mujoco": "mujoco", "opensees": "openseespy"}[engine])
    assert main(["verify", MIXED, "--engine", engine, "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["ok"] and "NaN" not in json.dumps(rep)


def test_a_mixed_arm_equals_its_copy_padding_and_all():
    cfg = load_config(MIXED)
    assert Arm.from_config(cfg) == Arm.from_config(cfg)
