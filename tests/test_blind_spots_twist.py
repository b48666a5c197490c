"""Twist angles other than 60 deg: ``solve_arm`` and ``shrm solve`` use the config's twist_deg
in the frames, the velocities and the statics.

Independent sources: the arm functions called directly with that twist (arm_fk, arm_velocity,
arm_statics), the relative rotation of consecutive frames written here (Rz(twist (-1)**i),
paper Eq. 19), and the verification engines (MuJoCo's closed loops and OpenSees' frame model,
both built from the config's twist_deg by code of their own).
"""
import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import arm_fk, arm_statics, arm_velocity, load_config, solve_arm
from shrm.verify.geometry import independent_arm_geometry
from shrm.verify.mujoco_check import check_mujoco
from shrm.verify.opensees_check import check_opensees

TWISTS = (25.0, -40.0)
#: distinct leg rates per module (m/s) and a load with a torque (N, N m): every column of the
#: velocity and statics maps enters
RATES = ((0.3, -0.2, 0.5), (-0.4, 0.1, 0.25), (0.2, 0.6, -0.1), (0.05, -0.3, 0.35))
FORCE, TORQUE = (-30.0, 12.0, -50.0), (4.0, -7.0, 2.5)


def _config(twist_deg):
    cfg = load_config(EXAMPLES / "paper.toml")
    mods = tuple(dataclasses.replace(m, rates=r) for m, r in zip(cfg.modules, RATES))
    return cfg.replace(modules=mods, twist_deg=twist_deg, force=FORCE, torque=TORQUE)


@pytest.fixture(scope="module")
def solutions():
    return {t: solve_arm(_config(t)) for t in TWISTS + (60.0,)}


def _sizes(sol):
    """(L, l) (n,) of the solution's 2-UPS/PS+RPS modules (m), from their config entries."""
    return tuple(np.array([m.params[k] for m in sol.config.modules]) for k in ("L", "l"))


def _direct(sol, twist_deg):
    """Frames, velocity and statics of the solution's poses by the arm functions with the twist."""
    tw = np.deg2rad(twist_deg)
    mat = {k: np.array([m.material[k] for m in sol.config.modules]) for k in ("E", "S", "EI")}
    return (arm_fk(sol.poses, tw), arm_velocity(*_sizes(sol), sol.poses, sol.rates, tw),
            arm_statics(*_sizes(sol), sol.legs, sol.poses, np.array(sol.config.wrench), tw, **mat))


@pytest.mark.parametrize("twist", TWISTS)
def test_solve_arm_uses_the_twist_everywhere(solutions, twist):
    sol = solutions[twist]
    F, V, S = _direct(sol, twist)
    np.testing.assert_allclose(sol.frames.platform2world, F.platform2world, rtol=0, atol=1e-13)
    np.testing.assert_allclose(sol.frames.base2world, F.base2world, rtol=0, atol=1e-13)
    np.testing.assert_allclose(sol.velocity.end_twist, V.end_twist, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(sol.velocity.module_twists, V.module_twists, rtol=1e-12, atol=1e-13)
    for name in ("compliance", "stiffness", "forces", "deflections", "deformation", "G"):
        a, b = getattr(sol.statics, name), getattr(S, name)
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12 * np.abs(b).max(), err_msg=name)


@pytest.mark.parametrize("twist", TWISTS)
def test_the_twist_matters(solutions, twist):
    """The same poses at 60 deg give other end velocities, compliances and forces: the
    comparison above can tell the twists apart."""
    sol, ref = solutions[twist], solutions[60.0]
    np.testing.assert_allclose(sol.poses, ref.poses, atol=1e-12)  # the modules do not depend on it
    assert np.linalg.norm(sol.velocity.end_twist - ref.velocity.end_twist) > 1e-2 * np.linalg.norm(
        ref.velocity.end_twist)
    assert np.linalg.norm(sol.statics.compliance - ref.statics.compliance) > 1e-2 * np.linalg.norm(
        ref.statics.compliance)
    assert np.abs(sol.statics.forces - ref.statics.forces).max() > 1e-2 * np.abs(ref.statics.forces).max()


@pytest.mark.parametrize("twist", TWISTS)
def test_frames_are_turned_by_the_twist(solutions, twist):
    """R(m_(i-1)1 <- m_i0) = Rz(twist (-1)**i) between consecutive modules, and the same
    origin (Eq. 19), read off the solution's frames; the verification's own geometry agrees."""
    sol = solutions[twist]
    P, B = sol.frames.platform2world, sol.frames.base2world
    for i in range(2, sol.config.n + 1):
        a = np.deg2rad(twist) * (-1.0) ** i
        Rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        rel = np.linalg.inv(P[i - 2]) @ B[i - 1]
        np.testing.assert_allclose(rel[:3, :3], Rz, atol=1e-13)
        np.testing.assert_allclose(rel[:3, 3], 0.0, atol=1e-13)
    g = independent_arm_geometry(sol.arm, sol.poses)
    np.testing.assert_allclose(g.platform2world, P, atol=1e-13)


@pytest.mark.parametrize("twist", TWISTS)
def test_engines_agree_at_the_twist(solutions, twist):
    """MuJoCo and OpenSees build the arm from twist_deg themselves (issue 4's bounds)."""
    sol = solutions[twist]
    mj = check_mujoco(sol)
    assert mj.pose_error_max <= 1e-9 and mj.closure_residual <= 1e-13
    assert mj.twist_error_rel <= 1e-7 and mj.module_twist_error_rel <= 1e-7
    fe = check_opensees(sol)
    for name in ("stiffness_error_rel", "compliance_error_rel", "deformation_error_rel", "leg_force_error_rel",
                 "constraint_force_error_rel"):
        assert getattr(fe, name) <= 1e-4, name


def _toml(twist_deg):
    mods = load_config(EXAMPLES / "paper.toml").modules
    lines = [f"twist_deg = {twist_deg!r}", "[load]", f"force = {list(FORCE)}", f"torque = {list(TORQUE)}"]
    for m, r in zip(mods, RATES):
        lines += ["[[modules]]", f"L = {m.L!r}", f"l = {m.l!r}", f"legs = {list(m.legs)}", f"rates = {list(r)}"]
    return "\n".join(lines) + "\n"


def test_cli_solve_json_uses_the_twist(tmp_path, solutions):
    twist = -40.0
    path = tmp_path / "arm.toml"
    path.write_text(_toml(twist))
    p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(path), "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["twist_deg"] == twist
    poses = np.array([[m["working"][k] for k in ("Z", "beta", "lambda")] for m in doc["modules"]])
    np.testing.assert_allclose(poses, solutions[twist].poses, atol=1e-12)
    F, V, S = _direct(solutions[twist], twist)
    np.testing.assert_allclose(doc["end"]["position"], F.end_position, atol=1e-12)
    np.testing.assert_allclose(doc["end"]["rotation"], F.end_rotation, atol=1e-12)
    np.testing.assert_allclose(doc["end"]["velocity"], V.end_twist[:3], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(doc["end"]["angular_velocity"], V.end_twist[3:], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(doc["stiffness"], S.stiffness, rtol=1e-8, atol=1e-10 * np.abs(S.stiffness).max())
    np.testing.assert_allclose(doc["deformation"], S.deformation, rtol=1e-8, atol=1e-14)
    np.testing.assert_allclose([m["leg_forces"] for m in doc["modules"]], S.forces[:, :3], rtol=1e-9, atol=1e-9)
