"""shrm.dynamics on hexapod arms against MuJoCo and Pinocchio (engines that share no code with
shrm: the exported MJCF with the same inertias; shrm.verify.mujoco_dynamics and
shrm.verify.pinocchio_dynamics), moving with gravity and the config's load: examples/hexapods.toml
(four 6-UPS modules) and examples/mixed_hexapod.toml (3-RPS modules under hexapods)."""
import numpy as np
import pytest

from shrm.dynamics import inverse_dynamics
from test_dynamics import _random_inertia
from test_dynamics_hexapod import _arm, _trajectory

#: 1 (relative to the largest leg force).  Both engines' leg forces against shrm's: exact
#: rigid-body dynamics with closed loops (their loops closed to ~1e-15 m), so rounding:
#: measured 4e-15 .. 8e-15 (MuJoCo 4.5e-15 hexapods, Pinocchio 4.2e-15 mixed; docs/dynamics.md).
ENGINE_REL = 1e-12


def _state(name):
    cfg, arm, legs0 = _arm(name)
    rng = np.random.default_rng(11)
    inert = _random_inertia(arm, rng)
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng, scale=0.1)
    t = 0.3
    return arm, (r(t), pose_at(t), rd(t), rdd(t)), inert, np.r_[cfg.force, cfg.torque]


def _check(arm, state, inert, load, engine_forces):
    legs, poses, rates, accels = state
    res = inverse_dynamics(arm, legs, rates, accels, inert, load=load, poses=poses)
    assert np.array_equal(np.isnan(engine_forces), ~arm.leg_mask)
    err = np.nanmax(np.abs(res.leg_forces - engine_forces)) / np.nanmax(np.abs(res.leg_forces))
    assert err <= ENGINE_REL, err


def test_mujoco_leg_forces_of_a_hexapod_arm():
    pytest.importorskip("mujoco")
    from shrm.verify.mujoco_dynamics import mujoco_inverse_dynamics

    arm, state, inert, load = _state("hexapods.toml")
    legs, poses, rates, accels = state
    _check(arm, state, inert, load,
           mujoco_inverse_dynamics(arm, legs, poses, rates, accels, inert, load=load).leg_forces)


def test_pinocchio_leg_forces_of_a_mixed_arm():
    pytest.importorskip("pinocchio")
    from shrm.verify.pinocchio_dynamics import pinocchio_inverse_dynamics

    arm, state, inert, load = _state("mixed_hexapod.toml")
    legs, poses, rates, accels = state
    _check(arm, state, inert, load,
           pinocchio_inverse_dynamics(arm, legs, poses, rates, accels, inert, load=load).leg_forces)
