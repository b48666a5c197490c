"""The inertia keys of a config (shrm.io.configinertia) and ``shrm dynamics`` (shrm.dynamics_cli)."""
import copy
import json
import tomllib

import numpy as np
import pytest

from conftest import ROOT
from shrm.arm.model import Arm
from shrm.cli import main
from shrm.dynamics import inverse_dynamics
from shrm.dynamics.pathcsv import leg_motion
from shrm.errors import ShrmError
from shrm.io.config import load_config, parse_config

EXAMPLE = ROOT / "examples" / "paper_dynamics.toml"


def _data():
    with open(EXAMPLE, "rb") as f:
        return tomllib.load(f)


def test_the_example_reads_its_inertia_model_and_a_mass_not_given_is_zero():
    ai = load_config(EXAMPLE).arm_inertia()
    assert tuple(ai.gravity) == (0.0, 0.0, -9.81) and ai.payload.mass == 2.0
    assert ai.payload.inertia[1, 1] == 0.0075 and ai.payload.inertia[0, 1] == 0.0
    assert [m.platform.mass for m in ai.modules] == [21.04, 16.63, 12.73, 9.35]
    assert all(len(m.legs) == 4 and m.legs[3].piston_inertia[1] == 0.00016 for m in ai.modules)
    plain = load_config(ROOT / "examples" / "paper.toml").arm_inertia()
    assert plain.payload.mass == 0.0 and all(m.platform.mass == 0.0 and m.legs == () for m in plain.modules)


def _set(d, keys, value):
    for k in keys[:-1]:
        d = d[k]
    d[keys[-1]] = value


@pytest.mark.parametrize("keys, value, message", [
    (("payload", "mass"), -1.0, "payload.mass: a mass must be >= 0 (kg), got -1"),
    (("payload", "masss"), 1.0, "payload: unknown key 'masss'"),
    (("gravity",), [0.0, -9.81], "gravity: expected a list of 3 numbers"),
    (("inertia", "legs", "piston_center"), -0.1, "inertia.legs.piston_center: a distance along the leg must be >= 0"),
    (("inertia", "legs", "cylinder_inertia"), [0.01, 0.03], "inertia.legs: cylinder_inertia (I_t, I_a) has principal"),
    (("modules", 0, "inertia", "platform", "inertia"), [1.0, 1.0, 3.0], "modules[1].inertia.platform: inertia has"),
    (("modules", 1, "inertia", "legs"), [{}, {}], "modules[2].inertia.legs: expected one table for every leg or a list"),
    (("modules", 2, "inertia", "platform", "center"), [0.0, "a", 0.0], "modules[3].inertia.platform.center[1]: expected"),
])
def test_a_bad_inertia_key_is_one_line_naming_it(keys, value, message):
    data = copy.deepcopy(_data())
    _set(data, keys, value)
    with pytest.raises(ShrmError) as e:
        parse_config(data)
    assert str(e.value).startswith(message) and "\n" not in str(e.value)


def _path_file(tmp_path, cfg, amplitude):
    """A hand-written path CSV: t_s and the legs of every module (no poses), legs of the
    config + amplitude sin(t)."""
    legs0 = np.array([m.legs for m in cfg.modules])
    t = np.linspace(0.0, 1.0, 6)
    legs = legs0 + amplitude * np.sin(t)[:, None, None]
    head = ["t_s"] + [f"m{i}_r{j}_m" for i in range(1, 5) for j in range(1, 4)]
    rows = [",".join(head)] + [",".join(repr(float(x)) for x in [tk, *lk.ravel()]) for tk, lk in zip(t, legs)]
    p = tmp_path / "path.csv"
    p.write_text("# a comment line\n" + "\n".join(rows) + "\n")
    return p, t, legs


def test_shrm_dynamics_writes_the_forces_of_inverse_dynamics(tmp_path, capsys):
    cfg = load_config(EXAMPLE)
    p, t, legs = _path_file(tmp_path, cfg, 0.02)
    out = tmp_path / "forces.csv"
    assert main(["dynamics", str(EXAMPLE), "--path", str(p), "-o", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    arm = Arm.from_config(cfg)
    rd, rdd = leg_motion(t, legs)
    ref = inverse_dynamics(arm, legs, rd, rdd, cfg.arm_inertia(), load=np.r_[cfg.force, cfg.torque])
    assert np.array_equal(np.array(doc["leg_forces_N"]), ref.leg_forces)
    assert np.array_equal(np.array(doc["inertia_N"]), ref.part("inertia"))
    head, *rows = [r.split(",") for r in out.read_text().splitlines()]
    col = head.index("m2_r3_force_N")
    assert len(rows) == 6 and [float(r[col]) for r in rows] == ref.leg_forces[:, 1, 2].tolist()
    parts = [head.index(f"m2_r3_{k}_N") for k in ("gravity", "inertia", "load")]
    assert np.allclose([sum(float(r[k]) for k in parts) for r in rows], ref.leg_forces[:, 1, 2], rtol=1e-13)


def test_shrm_dynamics_at_rest_has_no_inertia_part(tmp_path, capsys):
    cfg = load_config(EXAMPLE)
    p, _, _ = _path_file(tmp_path, cfg, 0.0)
    assert main(["dynamics", str(EXAMPLE), "--path", str(p), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert np.abs(doc["inertia_N"]).max() == 0.0 and np.abs(doc["gravity_N"]).max() > 10.0


@pytest.mark.parametrize("edit, message", [
    (lambda s: s.replace("m3_r2_m", "m3_rx_m"), "no column 'm3_r2_m'"),
    (lambda s: s.replace("\n0.2,", "\n0.0,", 1), "the times t_s must increase strictly"),
    (lambda s: s.replace(",1.3,", ",abc,", 1), "expected a number, got 'abc'"),
])
def test_a_bad_path_file_is_one_line_and_exit_2(tmp_path, capsys, edit, message):
    cfg = load_config(EXAMPLE)
    p, _, _ = _path_file(tmp_path, cfg, 0.0)
    p.write_text(edit(p.read_text()))
    assert main(["dynamics", str(EXAMPLE), "--path", str(p)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_a_bad_inertia_key_on_the_command_line_is_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace("[payload]\nmass = 2.0", "[payload]\nmass = -2.0"))
    assert main(["dynamics", str(bad), "--path", str(tmp_path / "none.csv")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("shrm: error: payload.mass: a mass must be >= 0") and err.count("\n") == 1
