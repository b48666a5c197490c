"""Config validation and the CLI: clear errors naming the key, exit code 2, JSON keys."""
import json
import subprocess
import sys

import pytest

from conftest import EXAMPLES
from shrm import parse_config
from shrm.errors import ShrmError

GOOD = {"modules": [{"L": 1.0, "l": 0.8, "legs": [1.0, 1.1, 1.2]}]}


def _mod(**kw):
    m = dict(GOOD["modules"][0])
    m.update(kw)
    return {"modules": [m]}


@pytest.mark.parametrize("data,match", [
    ({"modules": [{"L": 1.0, "l": 0.8, "legs": [1, 1, 1]}], "colour": 1}, "unknown key 'colour'"),
    (_mod(legz=[1, 1, 1]), r"modules\[1\]: unknown key 'legz'"),
    ({"modules": [{"L": 1.0, "legs": [1, 1, 1]}]}, r"modules\[1\]: missing key 'l'"),
    ({}, "missing key 'modules'"),
    (_mod(legs=[1.0, 1.0]), r"modules\[1\].legs: expected a list of 3"),
    (_mod(L=float("nan")), r"modules\[1\].L: must be finite"),
    (_mod(l=0.0), r"modules\[1\].l: must be positive"),
    (_mod(legs=[1.0, -1.0, 1.0]), r"modules\[1\].legs\[1\]: must be positive"),
    (_mod(rates=[1.0, "a", 1.0]), r"modules\[1\].rates\[1\]: expected a number"),
    (_mod(mode=-1), r"modules\[1\].mode"),
    (_mod(mode=0, pose_hint=[1, 0, 0]), "either 'mode' or 'pose_hint'"),
    ({**GOOD, "material": {"E": -1.0}}, "material.E: must be positive"),
    ({**GOOD, "material": {"nu": 0.3}}, "material: unknown key 'nu'"),
    ({**GOOD, "load": {"force": [1, 2]}}, "load.force"),
    ({**GOOD, "twist_deg": float("inf")}, "twist_deg: must be finite"),
])
def test_config_errors_name_the_key(data, match):
    with pytest.raises(ShrmError, match=match):
        parse_config(data)


def test_config_defaults():
    cfg = parse_config(GOOD)
    assert cfg.twist_deg == 60.0
    assert cfg.material["E"] == 2.11e11 and cfg.material["S"] == 0.0013 and cfg.material["EI"] == 26502.0
    assert cfg.modules[0].rates == (0.0, 0.0, 0.0) and cfg.wrench == (0.0,) * 6
    cfg = parse_config({**GOOD, "material": {"E": 1e9}, "modules": [dict(GOOD["modules"][0], material={"S": 0.1})]})
    assert cfg.modules[0].material["E"] == 1e9 and cfg.modules[0].material["S"] == 0.1


def run(*args):
    return subprocess.run([sys.executable, "-m", "shrm", *args], capture_output=True, text=True)


def test_cli_solve_json_document():
    p = run("solve", str(EXAMPLES / "paper.toml"), "--json")
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["twist_deg"] == 60.0
    assert len(doc["modules"]) == 4
    m = doc["modules"][0]
    for key in ("index", "L", "l", "legs", "roots_Z", "assembly_modes", "working", "velocity", "leg_forces",
                "constraint_forces", "leg_deformations", "constraint_deformations", "jacobian_cond"):
        assert key in m
    assert len(m["roots_Z"]) == 24 and all(len(z) == 2 for z in m["roots_Z"])
    zs = [a["Z"] for a in m["assembly_modes"]]
    assert zs == sorted(zs)
    assert set(m["assembly_modes"][0]) >= {"Z", "beta", "lambda", "residual", "sigma_min"}
    assert len(m["platform_frame"]) == 4 and len(m["base_frame"]) == 4
    assert m["working"]["how"] == "continuation"
    assert set(doc["end"]) >= {"position", "rotation", "velocity", "angular_velocity"}
    assert len(doc["stiffness"]) == 6 and len(doc["compliance"]) == 6 and len(doc["deformation"]) == 6


def test_cli_solve_tables():
    p = run("solve", str(EXAMPLES / "paper.toml"))
    assert p.returncode == 0, p.stderr
    assert "24 roots" in p.stdout and "working mode" in p.stdout and "Stiffness K" in p.stdout


@pytest.mark.parametrize("content,match", [
    ("[[modules]]\nL = 1.0\nl = 0.8\nlegs = [0.1, 3.0, 0.1]\n", "module 1"),
    ("[[modules]]\nL = 1.0\nl = 0.8\n", "missing key 'legs'"),
    ("[[modules]\n", "invalid TOML"),
    ("[[modules]]\nL = 1.0\nl = 0.8\nlegs = [1.0, 1.0, 1.0]\nmode = 9\n", "out of range"),
])
def test_cli_errors_exit_2_one_line(tmp_path, content, match):
    f = tmp_path / "bad.toml"
    f.write_text(content)
    p = run("solve", str(f))
    assert p.returncode == 2
    assert "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    assert match in p.stderr


def test_cli_usage_errors_exit_2():
    assert run("solve").returncode == 2
    assert run("nosuchcommand").returncode == 2
    assert run("solve", "/nonexistent.toml").returncode == 2
