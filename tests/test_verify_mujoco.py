"""MuJoCo against shrm: platform poses (<= 1e-9 m/rad) and twists (<= 1e-7 relative).

Pinned bounds are issue 4's acceptance.  The measured values (engine runs, see
docs/verification.md) are ~1e-15 for poses and twists.
"""
import dataclasses

import mujoco
import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import arm_fk, arm_velocity, load_config, solve_arm
from shrm.errors import ShrmError
from shrm.verify import solution_mjcf
from shrm.verify.mujoco_check import check_mujoco, rotation_angle, settle
from test_verify_arms import random_arms

POSE_TOL, TWIST_TOL = 1e-9, 1e-7


@pytest.fixture(scope="module")
def paper():
    return solve_arm(load_config(EXAMPLES / "paper.toml"))


def _assert_within(c):
    assert c.pose_error_max <= POSE_TOL
    assert c.closure_residual <= 1e-13
    assert c.twist_error_rel <= TWIST_TOL
    assert c.module_twist_error_rel <= TWIST_TOL
    assert c.velocity_residual <= 1e-12


def test_paper_arm(paper):
    c = check_mujoco(paper)
    _assert_within(c)
    # the seed was really perturbed: MuJoCo had to close loops open by ~1e-3 m
    assert c.initial_residual > 1e-4 and c.iterations >= 2
    assert c.perturbation == 1e-3
    assert c.end_position_error <= POSE_TOL and c.end_rotation_error <= POSE_TOL


@pytest.mark.parametrize("k", range(len(random_arms())))
def test_random_arms(k):
    cfg, _ = random_arms()[k]
    c = check_mujoco(solve_arm(cfg), seed=k)
    _assert_within(c)
    assert c.initial_residual > 1e-4


def test_larger_perturbation_settles_to_the_same_branch(paper):
    c = check_mujoco(paper, perturbation=2e-2, seed=7)
    _assert_within(c)
    assert c.initial_residual > 1e-2


def test_check_detects_wrong_kinematics(paper):
    """A wrong twist sign between modules, or wrong leg rates, is caught by the engine."""
    wrong = dataclasses.replace(paper, frames=arm_fk(paper.poses, -np.deg2rad(60.0)))
    assert check_mujoco(wrong).pose_error_max > 1e-2
    rates = np.array([m.rates for m in paper.config.modules]) * 1.01
    vel = arm_velocity(_key(paper, "L"), _key(paper, "l"), paper.poses, rates)
    assert check_mujoco(dataclasses.replace(paper, velocity=vel)).twist_error_rel > 1e-3


def test_settle_reports_failure(paper):
    model = solution_mjcf(paper)
    m = mujoco.MjModel.from_xml_string(model.xml)
    d = mujoco.MjData(m)
    q = np.array(m.key_qpos[0])
    mujoco.mj_integratePos(m, q, np.full(m.nv, 1e-2), 1.0)
    with pytest.raises(ShrmError, match="closure residual"):
        settle(m, d, q, max_iter=1)


def test_mujoco_velocity_matches_its_own_finite_difference(paper):
    """The efc_J route to the joint rates agrees with settled poses at r +- h r' (MuJoCo only)."""
    model = solution_mjcf(paper)
    m = mujoco.MjModel.from_xml_string(model.xml)
    d = mujoco.MjData(m)
    rates = np.array([mc.rates for mc in paper.config.modules]).reshape(-1)
    locks = [e for e in range(m.neq) if m.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT]
    r0 = np.array([m.eq_data[e, 0] for e in locks])
    end = m.body(f"m{paper.config.n}_platform").id
    h = 1e-5

    def pose_at(s):
        for e, r, v in zip(locks, r0, rates):
            m.eq_data[e, 0] = r + s * v
        settle(m, d, m.key_qpos[0], tol=1e-14)
        return np.array(d.xpos[end]), np.array(d.xmat[end]).reshape(3, 3)

    (p1, R1), (p2, R2) = pose_at(h), pose_at(-h)
    v = (p1 - p2) / (2 * h)
    W = (R1 - R2) @ paper.frames.end_rotation.T / (2 * h)  # skew(omega)
    omega = np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2
    tw = np.concatenate([v, omega])
    ref = paper.velocity.end_twist
    assert np.linalg.norm(tw - ref) / np.linalg.norm(ref) < 1e-8


def test_rotation_angle_is_accurate_near_zero():
    from shrm.conventions import rot_x, rot_z

    for a in (1e-14, 1e-9, 1e-3, 1.0, 3.0):
        R = rot_z(0.3) @ rot_x(0.2)
        assert rotation_angle(R, R @ rot_x(a)) == pytest.approx(a, rel=1e-6)


def _key(sol, key):
    """The 2-UPS/PS+RPS parameter ``key`` ("L" or "l", m) of each module of a solved arm, (n,)."""
    return np.array([m.params[key] for m in sol.config.modules])
