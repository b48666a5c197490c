"""``shrm verify`` and ``shrm export-mjcf`` from the command line, and verify_arm's interface."""
import json
import subprocess
import sys

import mujoco
import pytest

from conftest import EXAMPLES, ROOT
from shrm import load_config
from shrm.errors import ShrmError
from shrm.verify import verify_arm

PAPER = str(EXAMPLES / "paper.toml")


def run(*args, code=None):
    cmd = [sys.executable, "-m", "shrm", *args] if code is None else [sys.executable, "-c", code, *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)


def test_verify_json_paper():
    r = run("verify", PAPER, "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["ok"] is True
    for key in ("pose_error_max", "twist_error_rel", "closure_residual", "initial_residual", "iterations"):
        assert key in doc["mujoco"]
    for key in ("stiffness_error_rel", "deformation_error_rel", "leg_force_error_rel",
                "constraint_force_error_rel", "deformation_fe"):
        assert key in doc["opensees"]
    assert doc["bounds"] == {"pose": 1e-9, "twist": 1e-7, "stiffness": 1e-4, "deformation": 1e-4, "force": 1e-4}
    assert [m["count_bertini"] for m in doc["bertini"]["modules"]] == [8, 8, 8, 8]
    assert all(c["ok"] for c in doc["checks"]) and len(doc["checks"]) == 10
    assert r.stderr == ""  # no progress bar off a TTY, no engine chatter (tests/test_quiet_engines.py)
    assert doc["notes"] == []


def test_verify_text_paper():
    r = run("verify", PAPER)
    assert r.returncode == 0, r.stderr
    assert "stiffness K" in r.stdout and "result: ok" in r.stdout
    assert r.stderr == ""


def test_verify_exits_1_when_a_bound_is_exceeded():
    r = run("verify", PAPER, "--json", "--stiffness-tol", "1e-30")
    assert r.returncode == 1
    doc = json.loads(r.stdout)
    assert doc["ok"] is False
    assert [c["name"] for c in doc["checks"] if not c["ok"]] == ["stiffness_error_rel"]


def test_verify_one_engine():
    r = run("verify", PAPER, "--json", "--engine", "mujoco")
    assert r.returncode == 0
    doc = json.loads(r.stdout)
    assert doc["opensees"] is None and doc["bertini"] is None and doc["mujoco"]["pose_error_max"] < 1e-9


def test_missing_file_exits_2():
    r = run("verify", "no-such-file.toml")
    assert r.returncode == 2 and "no such file" in r.stderr and "Traceback" not in r.stderr
    r = run("export-mjcf", "no-such-file.toml", "-o", "x.xml")
    assert r.returncode == 2 and "no such file" in r.stderr


def test_bad_option_exits_2():
    assert run("verify", PAPER, "--pose-tol", "-1").returncode == 2


@pytest.mark.parametrize("engine,module,package", [("mujoco", "mujoco", "mujoco"),
                                                    ("opensees", "openseespy", "openseespy"),
                                                    ("bertini", "bertini", "bertini2")])
def test_missing_engine_names_the_extra(engine, module, package):
    code = (f"import sys; sys.modules[{module!r}] = None; sys.argv[0] = 'shrm'; "
            "from shrm.cli import main; sys.exit(main(sys.argv[1:]))")
    r = run("verify", PAPER, "--engine", engine, code=code)
    assert r.returncode == 2
    assert f"{package} is not installed" in r.stderr and "pip install 'shrm[verify]'" in r.stderr


def test_export_mjcf_writes_a_loadable_model(tmp_path):
    out = tmp_path / "arm.xml"
    r = run("export-mjcf", PAPER, "-o", str(out))
    assert r.returncode == 0, r.stderr
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.nq == 52 and m.nv == 48 and m.nkey == 1


def test_export_mjcf_unwritable_exits_2(tmp_path):
    r = run("export-mjcf", PAPER, "-o", str(tmp_path / "missing-dir" / "arm.xml"))
    assert r.returncode == 2 and "cannot write" in r.stderr


def test_verify_arm_interface():
    cfg = load_config(PAPER)
    with pytest.raises(TypeError):
        verify_arm(cfg, pose_tolerance=1e-9)  # unknown keyword
    with pytest.raises(ShrmError, match="unknown engine"):
        verify_arm(cfg, engines=("ansys",))
    with pytest.raises(ShrmError, match="expected an ArmConfig"):
        verify_arm("paper.toml")
    rep = verify_arm(cfg, pose_tol=1e-30)
    assert not rep.ok and rep.to_json()["ok"] is False


def test_verify_a_load_near_the_double_range(tmp_path):
    """A load of 1e300 N (the reader takes it; the deformations are ~1e295 m): the relative
    errors are those of the scaled vectors, as for any load (they were inf / inf = NaN and the
    check FAILED); and a figure that does overflow is one line and exit 2 under --json, never the
    NaN / Infinity tokens that strict JSON parsers reject."""
    text = (EXAMPLES / "paper.toml").read_text()
    assert "force = [-30.0, -30.0, -50.0]" in text
    cfg = tmp_path / "huge.toml"
    cfg.write_text(text.replace("force = [-30.0, -30.0, -50.0]", "force = [1e300, -30.0, -50.0]"))
    r = run("verify", str(cfg), "--json", "--engine", "opensees")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["ok"] is True and 0 < doc["opensees"]["deformation_error_rel"] < 1e-8
    stiff = tmp_path / "stiff.toml"
    assert "EI = " in text
    stiff.write_text("\n".join("EI = 1e300" if line.startswith("EI = ") else line for line in text.splitlines()))
    r = run("verify", str(stiff), "--json", "--engine", "opensees")
    assert r.returncode == 2 and r.stdout == ""  # (EI 1e300: the FE stiffness overflows)
    assert r.stderr.count("\n") == 1 and "opensees.stiffness_error_rel is inf, not a finite number" in r.stderr
