"""Each metric of ``shrm verify`` trips on its own: corrupt exactly one quantity of shrm's
solution by a small amount and the report marks exactly that check as exceeding its bound.

The engines (MuJoCo, OpenSees, Bertini) build their models from the config alone (L, l, legs,
twist_deg, the material), never from the corrupted arrays, so they are the independent side;
each corruption is far above its bound (shrm.tolerances: poses 1e-9, twists 1e-7 relative,
K, C W and forces 1e-4 relative) and far below anything that would move another check.
"""
import dataclasses

import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import load_config, module_ik, parse_config, solve_arm
from shrm.conventions import rot_x
from shrm.verify import verify_arm


@pytest.fixture(scope="module")
def paper():
    return solve_arm(load_config(EXAMPLES / "paper.toml"))


def _replace(sol, part, **kw):
    return dataclasses.replace(sol, **{part: dataclasses.replace(getattr(sol, part), **kw)})


def _failing(report):
    return {(e, name) for e, name, _, _, ok, _ in report.checks() if not ok}


def _assert_only(report, engine, name):
    assert _failing(report) == {(engine, name)}
    assert not report.ok
    doc = report.to_json()
    assert [(c["engine"], c["name"]) for c in doc["checks"] if not c["ok"]] == [(engine, name)]
    assert doc["ok"] is False
    label = [c[5] for c in report.checks() if c[:2] == (engine, name)][0]
    lines = report.to_text().splitlines()
    assert [t for t in lines if t.rstrip().endswith("EXCEEDS")] == [t for t in lines if label in t]


def test_the_uncorrupted_solution_passes(paper):
    r = verify_arm(paper, engines=("mujoco", "opensees"))
    assert r.ok and not _failing(r)


def _rotated(paper):
    P = paper.frames.platform2world.copy()
    P[1, :3, :3] = P[1, :3, :3] @ rot_x(1e-6)  # module 2's platform turned by 1e-6 rad
    return _replace(paper, "frames", platform2world=P)


def _moved(paper):
    P = paper.frames.platform2world.copy()
    P[2, :3, 3] += [1e-6, 0.0, 0.0]  # module 3's platform centre moved by 1 micrometre
    return _replace(paper, "frames", platform2world=P)


def _end_twist(paper):
    t = paper.velocity.end_twist.copy()
    t[4] += 1e-5 * np.linalg.norm(t)
    return _replace(paper, "velocity", end_twist=t)


def _module_twist(paper):
    t = paper.velocity.module_twists.copy()
    t[0, 3] += 1e-5 * np.linalg.norm(t[0])
    return _replace(paper, "velocity", module_twists=t)


@pytest.mark.parametrize("corrupt, name", [(_rotated, "pose_error_max"), (_moved, "pose_error_max"),
                                           (_end_twist, "twist_error_rel"),
                                           (_module_twist, "module_twist_error_rel")])
def test_mujoco_metrics_trip_alone(paper, corrupt, name):
    bad = corrupt(paper)
    _assert_only(verify_arm(bad, engines=("mujoco",)), "mujoco", name)
    assert verify_arm(bad, engines=("opensees",)).ok  # the statics are untouched


def test_rotation_error_is_the_angle(paper):
    """The rotation metric is the angle of the corruption (1e-6 rad), not a position error."""
    r = verify_arm(_rotated(paper), engines=("mujoco",)).mujoco
    assert r.rotation_error[1] == pytest.approx(1e-6, rel=1e-4)
    assert r.position_error.max() <= 1e-12 and np.delete(r.rotation_error, 1).max() <= 1e-12
    m = verify_arm(_moved(paper), engines=("mujoco",)).mujoco
    assert m.position_error[2] == pytest.approx(1e-6, rel=1e-4) and m.rotation_error.max() <= 1e-12


def _stiffness(paper):
    return _replace(paper, "statics", stiffness=paper.statics.stiffness * (1 + 1e-3))


def _deformation(paper):
    d = paper.statics.deformation.copy()
    d[1] += 1e-3 * np.linalg.norm(d)
    return _replace(paper, "statics", deformation=d)


def _leg_forces(paper):
    f = paper.statics.forces.copy()
    f[:, :3] *= 1 + 1e-3
    return _replace(paper, "statics", forces=f)


def _constraint_forces(paper):
    f = paper.statics.forces.copy()
    f[3, 4] += 1e-3 * np.abs(f[:, 3:]).max()
    return _replace(paper, "statics", forces=f)


@pytest.mark.parametrize("corrupt, name", [(_stiffness, "stiffness_error_rel"),
                                           (_deformation, "deformation_error_rel"),
                                           (_leg_forces, "leg_force_error_rel"),
                                           (_constraint_forces, "constraint_force_error_rel")])
def test_opensees_metrics_trip_alone(paper, corrupt, name):
    bad = corrupt(paper)
    r = verify_arm(bad, engines=("opensees",))
    _assert_only(r, "opensees", name)
    assert 5e-4 < getattr(r.opensees, name) < 2e-3  # the size of the corruption
    assert verify_arm(bad, engines=("mujoco",)).ok  # the kinematics are untouched


@pytest.fixture(scope="module")
def one_module():
    L, l, P = 1.0, 0.8, (1.1, 0.2, -0.25)
    return solve_arm(parse_config({"modules": [{"L": L, "l": l, "legs": module_ik(L, l, P).tolist()}]}))


def _with_modes(sol, modes):
    ms = dataclasses.replace(sol.modules[0], modes=modes)
    return dataclasses.replace(sol, modules=(ms,))


def test_bertini_metrics_trip_alone(one_module):
    sol = one_module
    assert verify_arm(sol, engines=("bertini",)).ok
    modes = sol.modules[0].modes
    assert len(modes) >= 2
    shifted = modes.copy()
    shifted[1, 2] += 1e-6  # one mode's lambda off by 1e-6 rad: the count is right
    r = verify_arm(_with_modes(sol, shifted), engines=("bertini",))
    _assert_only(r, "bertini", "pose_error_max")
    assert r.bertini.pose_error_max == pytest.approx(1e-6, rel=1e-3)
    # one mode reported twice: every mode has its partner, only the count differs
    r = verify_arm(_with_modes(sol, np.concatenate([modes, modes[:1]])), engines=("bertini",))
    _assert_only(r, "bertini", "mode_count_mismatch")
    assert r.bertini.mode_count_mismatch == 1


def test_bertini_real_modes_use_the_relative_imaginary_part():
    """bertini_check._real_modes keeps a solution when max_k |Im x_k| / max(1, max_k |x_k|) is
    at most imag_tol (shrm.tolerances.BERTINI_IMAG_TOL's measure): Im 1e-9 passes a bound of
    6e-10 at max |x| = 3 (1e-9 / 3) and fails it at max |x| = 1.5 (1e-9 / 1.5)."""
    from shrm.modules import UpsPsRps
    from shrm.verify.bertini_check import _real_modes
    c, s = np.cos(0.3), np.sin(0.3)
    X = np.array([[1.5 + 1e-9j, c, s, c, s], [3.0 + 1e-9j, c, s, c, s]])
    to_pose = UpsPsRps(2.0, 1.0).polynomial_system([1.0, 1.0, 1.0])[2]  # Z = L z with L = 2 m
    poses, imag = _real_modes(X, to_pose, 6e-10, 5)
    assert poses.shape == (1, 3)
    np.testing.assert_allclose(poses[0], [6.0, 0.3, 0.3], rtol=1e-15)
    np.testing.assert_allclose(imag, [1e-9 / 3.0], rtol=1e-15)


def test_opensees_check_reports_progress_case_by_case():
    """check_opensees calls progress(k, 7) for its six unit wrenches and the load case, in order."""
    pytest.importorskip("openseespy")
    from shrm.verify.opensees_check import check_opensees
    sol = solve_arm(load_config(EXAMPLES / "paper.toml"))
    calls = []
    check_opensees(sol, progress=lambda k, n: calls.append((k, n)))
    assert calls == [(k, 7) for k in range(1, 8)]


def test_verify_reports_progress_and_names_its_module_count(paper):
    """verify_arm's progress runs over MuJoCo's 2 steps and OpenSees' 7 to (9, 9); the text
    report names its arm's module count, singular for one."""
    calls = []
    r = verify_arm(paper, engines=("mujoco", "opensees"), progress=lambda k, n: calls.append((k, n)))
    assert calls[-1] == (9, 9) and {n for _, n in calls} == {9}
    assert [k for k, _ in calls] == sorted(k for k, _ in calls)
    assert r.to_text().splitlines()[0].endswith("(4 modules)")
    for n, text in ((1, "(1 module)"), (2, "(2 modules)")):
        assert dataclasses.replace(r, n=n).to_text().splitlines()[0].endswith(text)
