"""Bad hexapod configs through ``shrm solve``: one line naming the module, exit 2, no traceback.

Coincident and collinear joints are refused by the joints' check, an architecturally singular
design (singular at every pose, e.g. planar base and platform related by an affine map) by the
design check at fixed poses (:func:`shrm.modules.hexapod.checks.check_architecture`), a design
singular at its home pose by the home-pose check (:func:`shrm.modules.hexapod.config.check_design`), legs that
reach no pose by the solve (no real assembly mode), printed with the joints to 6 digits."""
import sys

import numpy as np
import pytest

from hexapod_fixtures import continued_solver
from shrm.cli import main
from shrm.errors import ShrmError
from shrm.modules.hexapod.geometry import semi_regular
from shrm.modules.hexapod.module import Hexapod

SEMI = "{radius = 0.20, half_angle_deg = 12.0}"
PLAT = "{radius = 0.15, half_angle_deg = 12.0}"
LEGS = "[0.30, 0.31, 0.32, 0.31, 0.30, 0.29]"
#: planar joints of the base (6, 3) (m) and an affine image of them: singular at every pose
BASE = semi_regular(0.20, 12.0)
AFFINE = BASE @ np.array([[0.9, 0.3, 0.0], [0.1, 0.6, 0.0], [0.0, 0.0, 1.0]]).T
#: the semi-regular platform turned 90 deg about z: singular at the home pose only (Fichter's
#: singularity of planar hexagons: the platform turned +-90 deg from its symmetric position)
FICHTER = semi_regular(0.15, 12.0, platform=True) @ np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def _joints(x):
    return "[" + ", ".join("[" + ", ".join(repr(float(c)) for c in p) + "]" for p in x) + "]"


def _solve(tmp_path, capsys, base=SEMI, platform=PLAT, legs=LEGS):
    cfg = tmp_path / "bad.toml"
    good = f"[[modules]]\nbase = {SEMI}\nplatform = {PLAT}\nlegs = {LEGS}\n"
    cfg.write_text(f'type = "6-UPS"\n{good}\n[[modules]]\nbase = {base}\nplatform = {platform}\nlegs = {legs}\n')
    code = main(["solve", str(cfg)])
    err = capsys.readouterr().err
    from shrm._numba_cache import COMPILE_NOTICE  # a first run with an empty cache says it compiles
    return code, "".join(line for line in err.splitlines(True) if not line.startswith(COMPILE_NOTICE[:30]))


@pytest.fixture
def solver(monkeypatch):
    """The all-solutions solver replaced by a stand-in that finds nothing (the solve's own
    message for legs without a real mode)."""
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", continued_solver())


@pytest.mark.parametrize("base, platform, match", [
    (_joints(np.r_[BASE[:1], BASE[:5]]), PLAT, "modules[2]: base joints 1 and 2 coincide"),
    (SEMI, _joints(np.c_[np.linspace(0, 0.1, 6), 2 * np.linspace(0, 0.1, 6), np.zeros(6)]),
     "modules[2]: the platform joints lie on one line"),
    (SEMI, _joints(AFFINE), "modules[2]: the hexapod is architecturally singular"),
    (_joints(BASE + [0, 0, 0.1]), _joints(0.5 * BASE), "modules[2]: the hexapod is architecturally singular"),
    (SEMI, _joints(FICHTER), "modules[2]: the hexapod is singular at its home pose"),
])
def test_a_bad_design_is_one_line_naming_the_module(tmp_path, capsys, base, platform, match):
    code, err = _solve(tmp_path, capsys, base, platform)
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("shrm: error: " + match), err


def test_legs_that_reach_no_pose_are_one_line_with_the_joints_to_six_digits(tmp_path, capsys, solver):
    code, err = _solve(tmp_path, capsys, legs="[0.05, 0.3, 0.05, 0.3, 0.05, 0.3]")
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("shrm: error: module 2: leg lengths ") and "admit no real assembly mode" in err
    assert "base = [(0.19563, -0.0415823, 0), " in err and len(err) < 500, err


def test_the_architecture_check_passes_the_semi_regular_and_general_designs():
    from shrm.modules.hexapod.checks import check_architecture

    check_architecture(Hexapod(base=BASE, platform=semi_regular(0.15, 12.0, platform=True)), "m")
    rng = np.random.default_rng(7)
    check_architecture(Hexapod(base=rng.uniform(-1, 1, (6, 3)), platform=rng.uniform(-1, 1, (6, 3))), "m")
    with pytest.raises(ShrmError, match="^m: the hexapod is architecturally singular"):
        check_architecture(Hexapod(base=BASE, platform=AFFINE), "m")
