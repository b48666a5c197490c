"""shrm.dynamics on arms of 6-UPS hexapods and on arms mixing dofs (hexapods on 3-leg modules,
per-leg arrays (..., n, 6) NaN-padded): the hexapod's rows against central differences, the
power balance against the bodies' energies (tests/dynamics_energy.py), the statics under the
weights at rest, the compiled route against the numpy one (docs/dynamics.md, "Any module type")."""
import numpy as np
import pytest

from conftest import ROOT
from dynamics_energy import energy_rate
from shrm.arm.model import Arm
from shrm.arm.statics import arm_statics_modules
from shrm.dynamics import ArmInertia, ModuleInertia, inverse_dynamics
from shrm.io.config import load_config
from test_dynamics import _end_power, _random_inertia

#: 1 (relative to the largest |(d/dt J) t|).  The hexapod's Jacobian rate against central
#: differences of J along a motion (step 1e-5 s): truncation h^2 and rounding eps/h, measured
#: 8e-11.
RATE_REL = 1e-8
#: 1 (relative to sum |F_j r_j'| over the parts).  Power balance, as tests/test_dynamics.py's
#: POWER_REL but the bound 1e-9 of docs/dynamics.md: measured 2e-12 .. 1.8e-10 on these two arms.
POWER_REL = 1e-9
#: 1 (relative).  At rest against the statics: the same forces by another product of the same
#: Jacobians: rounding, measured 4e-16.
STATICS_REL = 1e-12
#: 1 (relative).  The compiled route against the numpy one: rounding, measured 6e-16.
ROUTES_REL = 1e-12


def _arm(name):
    cfg = load_config(ROOT / "examples" / name)
    arm = Arm.from_config(cfg)
    return cfg, arm, np.array(arm.legs)


def _trajectory(arm, legs0, rng, scale=0.05):
    """legs(t) = legs0 + c1 t + c2 t^2 + c3 t^3 (m; NaN on the padding) and its derivatives, and
    pose_at(t) by the modules' fk_track from the working mode at legs0 (the FK, not the dynamics)."""
    c = rng.normal(size=(3,) + legs0.shape) * scale
    r = lambda t: legs0 + c[0] * t + c[1] * t ** 2 + c[2] * t ** 3
    rd = lambda t: c[0] + 2 * c[1] * t + 3 * c[2] * t ** 2 + 0 * legs0
    rdd = lambda t: 2 * c[1] + 6 * c[2] * t + 0 * legs0
    p0 = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs0, tail=(arm.dof,), legwise_out=True)

    def pose_at(t):
        return arm.per_module(lambda m, _, x, s: m.fk_track(x, s, tol=1e-15).poses, r(t), p0, tail=(arm.dof,),
                              legwise_out=True)
    return r, rd, rdd, pose_at


def test_hexapod_rows_against_central_differences():
    """(d/dt J) t of two hexapods side by side (stacked) at a batch of poses against central
    differences of J along the motion with the pose rates q (twist t = T(p) q); the point rows
    rebuild J, 1/r the legs' lengths."""
    from shrm.modules.hexapod.jacobian import twist_map

    _, arm, legs = _arm("hexapods.toml")
    mod, _, _ = arm.groups[0]
    rng = np.random.default_rng(2)
    stacked = type(arm.modules[0]).stack(arm.modules[:2])
    p0 = np.stack([m.home_pose(x) for m, x in zip(arm.modules[:2], legs[:2])])
    p = p0 + rng.normal(size=(3, 2, 6)) * 0.02
    q = rng.normal(size=(3, 2, 6)) * np.r_[0.1, 0.1, 0.1, 0.5, 0.5, 0.5]
    tw = np.einsum("...ab,...b->...a", twist_map(p), q)
    h = 1e-5
    dJ = (stacked.jacobian(p + h * q) - stacked.jacobian(p - h * q)) / (2 * h)
    expect = np.einsum("...ab,...b->...a", dJ, tw)
    got = stacked.jacobian_rate(p, tw)
    assert np.abs(got - expect).max() <= RATE_REL * np.abs(expect).max(), np.abs(got - expect).max()
    n, d, inv = stacked.point_rows(p)
    assert np.allclose(np.concatenate([n, np.cross(d, n)], -1), stacked.jacobian(p), rtol=0, atol=1e-15)
    assert np.allclose(inv * stacked.ik(p), 1.0, rtol=0, atol=1e-15)
    assert np.array_equal(got[1, 0], arm.modules[0].jacobian_rate(p[1, 0], tw[1, 0]))


@pytest.mark.parametrize("name", ["hexapods.toml", "mixed_hexapod.toml"])
def test_power_balance_and_the_compiled_route(name):
    """Every body massive, a payload and the config's load, a cubic leg path: sum F r' against
    -(d/dt)(T + V) + the load's power; the compiled route gives the numpy route's forces."""
    cfg, arm, legs0 = _arm(name)
    rng = np.random.default_rng(3)
    inert = _random_inertia(arm, rng)
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng)
    W = np.r_[cfg.force, cfg.torque]
    t, h = 0.3, 1e-3
    res = inverse_dynamics(arm, r(t), rd(t), rdd(t), inert, load=W, poses=pose_at(t), engine="numpy")
    expect = -energy_rate(arm, pose_at, t, h, inert) + _end_power(arm, pose_at, t, h, W)
    scale = np.nansum(np.abs(res.parts[..., :arm.dof] * rd(t)))
    assert abs(res.power - expect) <= POWER_REL * scale, (res.power, expect, scale)
    fast = inverse_dynamics(arm, r(t), rd(t), rdd(t), inert, load=W, poses=pose_at(t))
    assert np.array_equal(np.isnan(fast.leg_forces), np.isnan(res.leg_forces))
    assert np.nanmax(np.abs(fast.leg_forces - res.leg_forces)) <= ROUTES_REL * np.nanmax(np.abs(res.leg_forces))


@pytest.mark.parametrize("name", ["hexapods.toml", "mixed_hexapod.toml"])
def test_rest_equals_statics_under_the_weights(name):
    """At rest, platform masses and a payload: the statics of the load plus each body's weight,
    a platform's weight as the end load of the arm cut above it (superposition)."""
    from shrm.arm.fk import arm_fk_modules

    cfg, arm, legs = _arm(name)
    full = _random_inertia(arm, np.random.default_rng(5))
    inert = ArmInertia(modules=tuple(ModuleInertia(platform=m.platform) for m in full.modules), payload=full.payload)
    W = np.r_[cfg.force, cfg.torque]
    res = inverse_dynamics(arm, legs, 0 * legs, 0 * legs, inert, load=W, engine="numpy")
    fr = arm_fk_modules(arm, res.poses)
    expect = arm_statics_modules(arm, legs, res.poses, W).forces
    for k in range(arm.n):
        for b in [inert.modules[k].platform] + ([inert.payload] if k == arm.n - 1 else []):
            x = fr.platform2world[k, :3, :3] @ b.center
            w = np.r_[b.mass * inert.gravity, np.cross(x, b.mass * inert.gravity)]
            sub = Arm(modules=arm.modules[:k + 1], twist_angles=arm.twist_angles[:k + 1],
                      materials=arm.materials[:k + 1])
            cut = (slice(0, k + 1), slice(0, sub.dof))
            expect[:k + 1] += arm_statics_modules(sub, legs[cut], res.poses[cut], w).forces
    got = res.parts.sum(0)
    assert np.abs(got - expect).max() <= STATICS_REL * np.abs(expect).max()
    assert np.all(res.part("inertia")[arm.leg_mask] == 0.0)


def test_a_mixed_arm_pads_its_forces_with_nan():
    """Two 3-RPS modules under two hexapods: leg forces (n, 6), NaN beyond a 3-RPS module's three
    legs; constraint forces (n, 3), the 3-RPS modules' three, NaN for the hexapods (none); a
    batch equals a loop of single calls."""
    cfg, arm, legs = _arm("mixed_hexapod.toml")
    inert = _random_inertia(arm, np.random.default_rng(7))
    rd = np.where(arm.leg_mask, 0.05, np.nan)
    one = inverse_dynamics(arm, legs, -rd, 0.1 * np.nan_to_num(rd), inert, engine="numpy")
    res = inverse_dynamics(arm, np.stack([legs, legs]), np.stack([rd, -rd]), 0.1 * np.nan_to_num(rd), inert,
                           poses=one.poses, engine="numpy")
    assert res.leg_forces.shape == (2, 4, 6) and res.constraint_forces.shape == (2, 4, 3)
    assert np.array_equal(np.isnan(res.leg_forces[0]), ~arm.leg_mask)
    assert np.isnan(res.constraint_forces[:, 2:]).all() and np.isfinite(res.constraint_forces[:, :2]).all()
    assert np.array_equal(np.isnan(res.part("gravity")), np.isnan(res.leg_forces))
    assert np.allclose(one.leg_forces, res.leg_forces[1], rtol=1e-13, atol=1e-12, equal_nan=True)
    assert np.isclose(one.power, np.nansum(one.leg_forces * -rd), rtol=1e-14)
