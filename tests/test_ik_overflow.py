"""arm_ik's errors never overflow: a target 1e155 or 1e300 m away has a finite position error
(the sum of squares alone would be inf), in both engines, in the text and in the JSON; the
unreachable message names the orientation miss too."""
import json
import subprocess
import sys

import numpy as np
import pytest

import shrm
from shrm.engine import numba_available

from conftest import EXAMPLES

ENGINES = ["numpy"] + (["numba"] if numba_available() else [])


@pytest.fixture(scope="module")
def paper():
    return shrm.solve_arm(shrm.load_config(EXAMPLES / "paper.toml"))


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("x", [1e155, 1e200, 1e300])
def test_a_far_target_has_a_finite_position_error(paper, engine, x):
    res = shrm.arm_ik(paper.arm, np.array([x, 0.0, 4.0]), paper.legs, start_poses=paper.poses, engine=engine,
                      max_iter=5, restart=False)
    err = float(res.position_error)
    assert np.isfinite(err) and abs(err / x - 1) < 1e-9, err
    assert res.status_names() != "ok"


def test_the_engines_agree_on_the_far_error(paper):
    if not numba_available():
        pytest.skip("numba (extra fast) is not installed")
    a, b = (shrm.arm_ik(paper.arm, np.array([1e200, -3e199, 4.0]), paper.legs, start_poses=paper.poses, engine=e,
                        max_iter=3, restart=False) for e in ("numpy", "numba"))
    assert float(a.position_error) == float(b.position_error)


def _ik(*args):
    return subprocess.run([sys.executable, "-m", "shrm", "ik", str(EXAMPLES / "paper.toml"), *args],
                          capture_output=True, text=True, timeout=900)


def test_the_cli_prints_finite_errors_far_away():
    out = _ik("--target", "1e300", "0", "4")
    assert out.returncode == 1 and "inf" not in out.stdout.lower() and "nan" not in out.stdout.lower()
    assert "unreachable" in out.stderr and "1e+300 m" in out.stderr and out.stderr.count("\n") == 1
    js = _ik("--target", "1e155", "0", "4", "--json")
    assert js.returncode == 1, js.stderr
    assert abs(json.loads(js.stdout)["position_error"] / 1e155 - 1) < 1e-9


def test_the_unreachable_message_names_the_orientation_miss(paper):
    from shrm.arm.ik import MAX_ITER, UNREACHABLE
    from shrm.arm.ik_cli import why_not

    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, 40.0]  # far beyond the arm's reach, and turned
    T[:3, :3] = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]
    res = shrm.arm_ik(paper.arm, T, paper.legs, start_poses=paper.poses)
    assert int(res.status) in (UNREACHABLE, MAX_ITER) and float(res.orientation_error) > 0
    line = why_not(res)
    assert " m and " in line and ("rad from it" in line if int(res.status) == UNREACHABLE else "rad off" in line)


def test_a_tolerance_below_the_rounding_is_refused(paper):
    """tol_position 1e-300 m used to end "unreachable" 7e-16 m from the target: a tolerance no
    pose can meet is refused in one line, naming the floor (IK_TOL_FLOOR n size)."""
    from shrm.errors import ShrmError

    with pytest.raises(ShrmError, match=r"tol_position = 1e-300 m is below the rounding of this arm's end position"):
        shrm.arm_ik(paper.arm, np.array([0.1, 0.0, 4.0]), paper.legs, tol_position=1e-300)
    with pytest.raises(ShrmError, match=r"tol_orientation = 1e-20 rad is below the rounding"):
        shrm.arm_ik(paper.arm, np.eye(4), paper.legs, tol_orientation=1e-20)
    from shrm.tolerances import IK_TOL_FLOOR

    size = float(np.mean([m.L for m in paper.arm.modules]))
    shrm.arm_ik(paper.arm, np.array([0.1, 0.0, 4.0]), paper.legs, tol_position=IK_TOL_FLOOR * 4 * size)
