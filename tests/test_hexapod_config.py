"""Hexapod configs: the semi-regular shorthand equals its explicit joints, bad designs and
legs are one line naming the module, examples/hexapods.toml solves through ``shrm solve``
(the all-solutions solver replaced by a stand-in)."""
import sys

import numpy as np
import pytest

from conftest import EXAMPLES
from hexapod_fixtures import continued_solver
from shrm.cli import main
from shrm.errors import ShrmError
from shrm.io.config import load_config, parse_config
from shrm.modules import module_type
from shrm.modules.hexapod.geometry import semi_regular
from shrm.modules.hexapod.module import Hexapod

SHORT = {"base": {"radius": 0.2, "half_angle_deg": 12.0}, "platform": {"radius": 0.15, "half_angle_deg": 12.0}}
LEGS = [0.30, 0.31, 0.32, 0.31, 0.30, 0.29]


def _config(**module):
    return parse_config({"type": "6-UPS", "modules": [{**SHORT, "legs": LEGS, **module}]})


def test_the_type_is_registered_as_6_ups():
    assert module_type("6-UPS") is Hexapod


def test_semi_regular_joints_are_the_documented_angles():
    a = np.deg2rad([-12, 12, 108, 132, 228, 252])
    b = np.deg2rad([-48, 48, 72, 168, 192, 288])
    assert np.allclose(semi_regular(0.2, 12.0), np.c_[0.2 * np.cos(a), 0.2 * np.sin(a), np.zeros(6)], atol=1e-16)
    assert np.allclose(semi_regular(0.15, 12.0, platform=True), np.c_[0.15 * np.cos(b), 0.15 * np.sin(b), np.zeros(6)],
                       atol=1e-16)


def test_the_shorthand_equals_its_explicit_joints():
    short = _config().modules[0].module
    explicit = _config(base=semi_regular(0.2, 12.0).tolist(),
                       platform=semi_regular(0.15, 12.0, platform=True).tolist()).modules[0].module
    assert short == explicit and np.array_equal(short.base, explicit.base)


def test_to_table_reads_back_to_the_same_module():
    m = _config().modules[0].module
    table = {k: [list(p) for p in v] for k, v in m.to_table().items()}
    assert Hexapod.from_table({**table, "legs": LEGS}, "modules[1]") == m
    assert f"{m.to_table()['base']:g}".startswith("[(0.19563, -0.0415823, 0), ")


@pytest.mark.parametrize("module, match", [
    ({"base": {"radius": 0.2}}, r"modules\[1\]\.base: missing key 'half_angle_deg'"),
    ({"base": {"radius": 0.2, "half_angle_deg": 60.0}}, r"modules\[1\]\.base\.half_angle_deg: must be in \[0, 60\)"),
    ({"base": {"radius": -0.2, "half_angle_deg": 10.0}}, r"modules\[1\]\.base\.radius"),
    ({"base": {"radius": 0.2, "half_angle_deg": 10.0, "r": 1}}, r"modules\[1\]\.base: unknown key 'r'"),
    ({"platform": [[0, 0, 0]] * 5}, r"modules\[1\]\.platform: expected six joints"),
    ({"platform": [[0.1, 0, 0]] * 2 + semi_regular(0.15, 12.0, platform=True).tolist()[2:]},
     r"modules\[1\]: platform joints 1 and 2 coincide"),
    ({"base": [[x, 2 * x, 0.0] for x in range(6)]}, r"modules\[1\]: the base joints lie on one line"),
    ({"platform": semi_regular(0.2, 12.0).tolist()}, r"modules\[1\]: the hexapod is architecturally singular"),
    ({"legs": [0.3, 0.3, 0.3, -0.3, 0.3, 0.3]}, r"modules\[1\]\.legs"),
    ({"legs": [0.3] * 3}, r"modules\[1\]\.legs"),
])
def test_a_bad_module_is_one_line_naming_it(module, match):
    with pytest.raises(ShrmError, match="^" + match) as e:
        _config(**module)
    assert "\n" not in str(e.value)


def test_the_example_loads_four_semi_regular_hexapods():
    cfg = load_config(EXAMPLES / "hexapods.toml")
    assert len(cfg.modules) == 4 and all(m.module == _config().modules[0].module for m in cfg.modules)


def test_shrm_solve_of_the_example_chooses_the_upper_modes(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", continued_solver())
    assert main(["solve", str(EXAMPLES / "hexapods.toml")]) == 0
    out = capsys.readouterr().out
    assert out.count("2 real assembly modes") == 4 and out.count("working mode: #1 by continuation") == 4
    assert "F u6 (N)" in out


def test_an_arm_mixing_hexapods_with_three_leg_modules_solves(tmp_path, capsys, monkeypatch):
    # its per-leg arrays are padded to six columns (shrm.arm.model; tests/test_mixed_hexapod_arm.py)
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", continued_solver())
    path = tmp_path / "mixed.toml"
    path.write_text('[[modules]]\ntype = "6-UPS"\nbase = {radius = 0.2, half_angle_deg = 12.0}\n'
                    'platform = {radius = 0.15, half_angle_deg = 12.0}\nlegs = [0.3, 0.31, 0.32, 0.31, 0.3, 0.29]\n'
                    '[[modules]]\ntype = "3-RPS"\nL = 0.2\nl = 0.15\nlegs = [0.3, 0.31, 0.32]\n')
    assert main(["solve", str(path)]) == 0
    out = capsys.readouterr().out
    assert "] m (6-UPS)" in out and "] m (3-RPS)" in out
