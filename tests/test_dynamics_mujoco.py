"""shrm.dynamics against MuJoCo (an engine that shares no code with shrm): the exported MJCF
with the same inertias (shrm.verify.mjcf_inertia), MuJoCo's mass matrix, bias forces and
constraint Jacobians at the same states (shrm.verify.mujoco_dynamics); and the velocity-product
term of the module Jacobians against central differences along the motion."""
import dataclasses

import numpy as np
import pytest

from shrm.dynamics import inverse_dynamics
from shrm.modules import module_type
from test_dynamics import _arm, _random_inertia, _random_ten_module_arm, _trajectory

#: 1 (relative to the largest leg force).  MuJoCo's leg forces against shrm's: both exact
#: rigid-body dynamics with closed loops (MuJoCo's loops settled to its closure residual
#: ~1e-15 m), so rounding: measured 1e-15 .. 5e-15 (docs/dynamics.md).
MUJOCO_REL = 1e-12
#: 1 (relative).  (d/dt J) t against central differences of J along the motion, step 1e-5:
#: truncation ~1e-10, rounding ~1e-11.
JDOT_REL = 1e-7


def _compare(arm, legs, poses, rates, accels, inert, load=None):
    pytest.importorskip("mujoco")
    from shrm.verify.mujoco_dynamics import mujoco_inverse_dynamics

    res = inverse_dynamics(arm, legs, rates, accels, inert, load=load, poses=poses)
    mj = mujoco_inverse_dynamics(arm, legs, poses, rates, accels, inert, load=load)
    err = np.abs(res.leg_forces - mj.leg_forces).max() / np.abs(res.leg_forces).max()
    assert err <= MUJOCO_REL, err
    return res


@pytest.mark.parametrize("name", ["paper.toml", "rps3.toml", "mixed.toml"])
def test_mujoco_leg_forces_moving_with_gravity_and_load(name):
    cfg, arm, legs0 = _arm(name)
    rng = np.random.default_rng(11)
    inert = _random_inertia(arm, rng)
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng, scale=0.3)
    _compare(arm, r(0.3), pose_at(0.3), rd(0.3), rdd(0.3), inert, load=np.r_[cfg.force, cfg.torque])


def test_mujoco_leg_forces_inertia_alone():
    """No gravity, no load: the inertial forces alone (what a static check cannot see)."""
    cfg, arm, legs0 = _arm("paper.toml")
    rng = np.random.default_rng(12)
    inert = dataclasses.replace(_random_inertia(arm, rng), gravity=(0.0, 0.0, 0.0))
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng, scale=0.3)
    res = _compare(arm, r(0.2), pose_at(0.2), rd(0.2), rdd(0.2), inert)
    assert np.abs(res.part("inertia")).max() > 10.0


def test_mujoco_random_ten_module_arm():
    """A random arm of 10 modules of both types, random twists, along a path with accelerations."""
    arm, inert, (r, rd, rdd, pose_at) = _random_ten_module_arm()
    _compare(arm, r(0.25), pose_at(0.25), rd(0.25), rdd(0.25), inert, load=np.array([5.0, -3, -20, 1, 0, 2]))


@pytest.mark.parametrize("name, params, pose", [("2-UPS/PS+RPS", dict(L=1.1, l=0.9), [1.2, 0.1, -0.2]),
                                                ("3-RPS", dict(L=1.0, l=0.7), [1.1, 0.15, -0.1])])
def test_jacobian_rate_equals_central_differences_along_the_motion(name, params, pose):
    m = module_type(name)(**params)
    p0 = np.array(pose)
    rd = np.random.default_rng(2).normal(size=3)
    t = np.linalg.solve(m.jacobian(p0), np.r_[rd, 0, 0, 0])
    h = 1e-5
    r0 = m.ik(p0)
    dJ = (m.jacobian(m.fk_track(r0 + h * rd, p0, tol=1e-15).poses)
          - m.jacobian(m.fk_track(r0 - h * rd, p0, tol=1e-15).poses)) / (2 * h)
    got = m.jacobian_rate(p0, t)
    assert np.abs(got - dJ @ t).max() <= JDOT_REL * np.abs(dJ @ t).max()
