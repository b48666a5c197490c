"""The engines keep quiet: what MuJoCo, OpenSees and Bertini print never reaches the terminal
of ``shrm verify``; it ends up in the report's notes or in the one error line."""
import copy
import ctypes
import dataclasses
import json
import os
import subprocess
import sys

import mujoco
import pytest

from conftest import EXAMPLES, ROOT
from shrm import load_config, solve_arm
from shrm.errors import ShrmError
from shrm.verify._quiet import engine_output, notes_of, with_notes
from shrm.verify.mujoco_check import check_mujoco
from shrm.verify.opensees_check import check_opensees

PAPER = EXAMPLES / "paper.toml"
#: the four modules of examples/paper.toml: L, l, legs
MODULES = ((1.10, 0.9, (1.10, 1.30, 1.40)), (1.00, 0.8, (1.00, 1.20, 1.30)),
           (0.90, 0.7, (0.90, 1.10, 1.20)), (0.80, 0.6, (0.80, 1.00, 1.10)))
#: modules 1, 2 at 2 % of the paper's size, module 4 at 100 times: MuJoCo's mass matrix (the
#: bodies' masses follow the sizes) is too ill-conditioned for it, and it warns
WARNS = (0.02, 0.02, 1.0, 100.0)
#: module 4 at 1 %: its rods are too light for MuJoCo to compile the model
TOO_SMALL = (1.0, 1.0, 1.0, 0.01)


def scaled_config(path, factors):
    """examples/paper.toml with module k scaled by factors[k] (L, l, legs); returns path."""
    lines = ['title = "scaled paper arm"', "twist_deg = 60.0",
             "[material]", "E = 2.11e11", "S = 0.0013", "EI = 26502.0", "G = 80e9", "J = 2.512e-7",
             "[load]", "force = [-30.0, -30.0, -50.0]", "torque = [0.0, 0.0, 0.0]"]
    for (L, l, legs), f in zip(MODULES, factors):
        lines += ["[[modules]]", f"L = {L * f!r}", f"l = {l * f!r}", f"legs = {[r * f for r in legs]!r}",
                  "rates = [0.5, 0.5, 0.5]"]
    path.write_text("\n".join(lines) + "\n")
    return path


def shrm_cli(*args, cwd=ROOT):
    """``python -m shrm ARGS`` in ``cwd``, importing this tree's shrm whatever the directory."""
    path = [str(ROOT / "src")] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(path))
    return subprocess.run([sys.executable, "-m", "shrm", *args], capture_output=True, text=True, cwd=cwd, env=env)


def assert_one_error_line(r, *words):
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("shrm: error: ") and r.stderr.count("\n") == 1, r.stderr
    for w in words:
        assert w in r.stderr, r.stderr


# -- the command line --------------------------------------------------------------------------

def test_opensees_says_nothing_on_success():
    # "Process 0 Terminating" came at interpreter exit, from OpenSeesPy's Py_AtExit handler
    r = shrm_cli("verify", str(PAPER), "--engine", "opensees")
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    assert "result: ok" in r.stdout and "notes" not in r.stdout


def test_mujoco_warning_goes_to_the_notes(tmp_path):
    cfg = scaled_config(tmp_path / "warns.toml", WARNS)
    r = shrm_cli("verify", str(cfg), "--engine", "mujoco", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    doc = json.loads(r.stdout)  # nothing but the document on stdout
    assert doc["ok"] is True and doc["notes"] == doc["mujoco"]["notes"]
    assert any("Inertia matrix is too close to singular" in t for t in doc["notes"])
    assert all(t.startswith("MuJoCo: ") for t in doc["notes"])
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()  # MuJoCo's default handler writes one
    r = shrm_cli("verify", str(cfg), "--engine", "mujoco", cwd=tmp_path)
    assert r.stderr == "" and "notes (what the engines said):" in r.stdout and "Inertia matrix" in r.stdout


def test_model_mujoco_cannot_compile_is_one_error_line(tmp_path):
    cfg = scaled_config(tmp_path / "tiny.toml", TOO_SMALL)
    r = shrm_cli("verify", str(cfg), "--engine", "mujoco", cwd=tmp_path)
    assert_one_error_line(r, "MuJoCo cannot compile the arm's model", "module 4", "--engine opensees")
    assert r.stdout == "" and not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_exit_banner_is_muted_and_python_stderr_still_works():
    code = ("import sys; from shrm.verify._engines import import_opensees; import_opensees(); "
            "print('still here', file=sys.stderr)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and r.stderr == "still here\n"


# -- in the library ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def paper():
    return solve_arm(load_config(PAPER))


def test_mujoco_warnings_explain_a_failed_settle(tmp_path, capfd):
    sol = solve_arm(load_config(scaled_config(tmp_path / "warns.toml", WARNS)))
    before = mujoco.get_mju_user_warning()
    with pytest.raises(ShrmError, match="closure residual") as e:
        check_mujoco(sol, max_iter=0)
    msg = str(e.value)
    assert "\n" not in msg and "[MuJoCo: WARNING: Inertia matrix is too close to singular" in msg
    assert capfd.readouterr() == ("", "")
    assert mujoco.get_mju_user_warning() is before  # the hook is put back


def test_opensees_solver_failure_is_an_error_with_its_words(paper, capfd):
    # no axial and no bending stiffness: the frame is a mechanism, LAPACK cannot factor it,
    # and OpenSees still reports the analysis as successful
    # (the frame model reads the arm's materials; an Arm refuses zeros, so they are put in by hand)
    arm = copy.copy(paper.arm)
    object.__setattr__(arm, "materials", tuple(dict(m, S=0.0, EI=0.0) for m in paper.arm.materials))
    bad = dataclasses.replace(paper, arm=arm)
    with pytest.raises(ShrmError, match="OpenSees: its solver failed") as e:
        check_opensees(bad)
    assert "factorization failed" in str(e.value) and "\n" not in str(e.value)
    assert capfd.readouterr() == ("", "")


def test_opensees_notes_are_empty_for_the_paper(paper, capfd):
    c = check_opensees(paper)
    assert c.notes == () and c.to_json()["notes"] == []
    assert capfd.readouterr() == ("", "")


def test_engine_output_captures_descriptors_and_c_buffers(capfd):
    libc = ctypes.CDLL(None)
    log = []
    with engine_output(log):
        os.write(1, b"to fd 1\n")
        os.write(2, b"to fd 2\n")
        libc.printf(b"buffered by C, no newline")  # flushed before the descriptors come back
        print("python stdout")
    assert capfd.readouterr() == ("", "")
    text = log[0]
    for part in ("to fd 1", "to fd 2", "buffered by C, no newline", "python stdout"):
        assert part in text
    with pytest.raises(RuntimeError), engine_output(log):
        os.write(2, b"before the error\n")
        raise RuntimeError("engine failed")
    assert "before the error" in log[1]
    os.write(2, b"after\n")
    assert capfd.readouterr().err == "after\n"  # descriptor 2 restored after the error


def test_notes_drop_banners_and_count_repeats():
    log = ["WARNING a\nProcess 0 Terminating\n\n", "WARNING a\n  WARNING b  \n"]
    assert notes_of(log, "OpenSees") == ("OpenSees: WARNING a (2 times)", "OpenSees: WARNING b")
    assert with_notes("failed", ()) == "failed"
    assert with_notes("failed", ("X: a", "X: b")) == "failed [X: a; X: b]"


def test_python_stderr_still_writes_after_the_exit_mute():
    """verify._quiet._mute_fd2 sends descriptor 2 to the null device (the engines' C exit
    banners) but moves sys.stderr, which wrote to descriptor 2, to a copy of it: a Python
    message written after the mute still arrives, the C-level write does not."""
    code = ("import os, sys\n"
            "from shrm.verify._quiet import _mute_fd2\n"
            "_mute_fd2()\n"
            "os.write(2, b'c-level banner\\n')\n"
            "print('python message', file=sys.stderr)\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                       env=dict(os.environ, PYTHONPATH=str(ROOT / "src")))
    assert p.returncode == 0, p.stderr
    assert p.stderr == "python message\n"
