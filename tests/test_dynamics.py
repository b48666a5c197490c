"""shrm.dynamics: the inverse dynamics against the energy of the bodies (power balance) and the
statics under the weights (docs/dynamics.md, Checks)."""
import numpy as np
import pytest

from dynamics_energy import energy_rate
from shrm.arm.model import Arm
from shrm.arm.statics import arm_statics_modules
from shrm.dynamics import ArmInertia, Body, Leg, ModuleInertia, inverse_dynamics
from shrm.errors import ShrmError
from shrm.io.config import load_config

from conftest import ROOT

#: 1 (relative to sum |F_j r_j'| over the parts).  Power balance: sum F r' against
#: -(d/dt)(T + V) + W . v_end, the energies by two nested 4th-order central differences of FK
#: poses (step 1e-3 s): their truncation and rounding limit the agreement; measured 2e-11 ..
#: 1e-10 on the three example arms (docs/dynamics.md); the bound is the one the dynamics promises.
POWER_REL = 1e-9
#: 1 (relative).  At rest against the statics: the same forces by another product of the same
#: Jacobians: rounding, measured 1e-15.
STATICS_REL = 1e-12


def _arm(name):
    cfg = load_config(ROOT / "examples" / name)
    return cfg, Arm.from_config(cfg), np.array([m.legs for m in cfg.modules], float)


def _random_inertia(arm, rng, payload=True):
    """Every body massive, inertias random (a real body's), centres off the axes."""
    def body(scale):
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        I = Q @ np.diag(rng.uniform(0.5, 1.0, 3)) @ Q.T * scale
        return Body(mass=rng.uniform(1, 5) * scale, center=rng.normal(size=3) * 0.1, inertia=I)

    def leg():
        It = rng.uniform(0.01, 0.05, 2)
        return Leg(cylinder_mass=rng.uniform(0.5, 2), cylinder_center=rng.uniform(0.1, 0.4),
                   cylinder_inertia=(It[0], 0.3 * It[0]), piston_mass=rng.uniform(0.3, 1),
                   piston_center=rng.uniform(0.1, 0.4), piston_inertia=(It[1], 0.2 * It[1]))

    mods = tuple(ModuleInertia(platform=body(1.0), legs=tuple(leg() for _ in m.legs_layout())) for m in arm.modules)
    return ArmInertia(modules=mods, payload=body(0.5) if payload else Body())


def _trajectory(arm, legs0, rng, scale=0.05):
    """legs(t) = legs0 + c1 t + c2 t^2 + c3 t^3 (m) and its derivatives, and pose_at(t) by the
    modules' fk_track from the working mode at legs0 (the FK, not the dynamics)."""
    c = rng.normal(size=(3,) + legs0.shape) * scale
    r = lambda t: legs0 + c[0] * t + c[1] * t ** 2 + c[2] * t ** 3
    rd = lambda t: c[0] + 2 * c[1] * t + 3 * c[2] * t ** 2
    rdd = lambda t: 2 * c[1] + 6 * c[2] * t
    p0 = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs0, tail=(arm.dof,))

    def pose_at(t):
        return arm.per_module(lambda m, _, x, s: m.fk_track(x, s, tol=1e-15).poses, r(t), p0, tail=(arm.dof,))
    return r, rd, rdd, pose_at


def _end_power(arm, pose_at, t, h, W):
    from dynamics_energy import STENCIL
    from shrm.arm.fk import arm_fk_modules

    P = [arm_fk_modules(arm, pose_at(t + k * h)).platform2world[-1] for k, _ in STENCIL]
    dT = sum(w * p for p, (_, w) in zip(P, STENCIL)) / h
    R = arm_fk_modules(arm, pose_at(t)).platform2world[-1, :3, :3]
    Wm = dT[:3, :3] @ R.T
    om = 0.5 * np.array([Wm[2, 1] - Wm[1, 2], Wm[0, 2] - Wm[2, 0], Wm[1, 0] - Wm[0, 1]])
    return W[:3] @ dT[:3, 3] + W[3:] @ om


def _random_ten_module_arm():
    """(arm, inertia, (r, rd, rdd, pose_at)): a random arm of 10 modules of both types with
    random twists, a random inertia model and a polynomial leg path with accelerations (seed 21)."""
    from shrm.arm.model import Arm
    from shrm.modules import module_type

    rng = np.random.default_rng(21)
    mods = []
    for k in range(10):
        L = rng.uniform(0.6, 1.2)
        mods.append(module_type("2-UPS/PS+RPS" if k % 3 else "3-RPS")(L=L, l=L * rng.uniform(0.6, 0.85)))
    arm = Arm(modules=tuple(mods), twist_angles=(0.0,) + tuple(rng.uniform(-1, 1, 9)))
    legs0 = np.array([[m.L * 1.2, m.L * 1.3, m.L * 1.25] for m in mods])
    inert = _random_inertia(arm, rng)
    return arm, inert, _trajectory(arm, legs0, rng, scale=0.2)


@pytest.mark.parametrize("name", ["paper.toml", "rps3.toml", "mixed.toml"])
def test_power_balance_along_a_polynomial_leg_path(name):
    cfg, arm, legs0 = _arm(name)
    rng = np.random.default_rng(3)
    inert = _random_inertia(arm, rng)
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng)
    W = np.r_[cfg.force, cfg.torque]
    h = 1e-3
    for t in (0.0, 0.4):
        res = inverse_dynamics(arm, r(t), rd(t), rdd(t), inert, load=W, poses=pose_at(t))
        expect = -energy_rate(arm, pose_at, t, h, inert) + _end_power(arm, pose_at, t, h, W)
        scale = np.abs(res.parts * np.concatenate([rd(t), np.zeros_like(rd(t))], -1)).sum()
        assert abs(res.power - expect) <= POWER_REL * scale, (res.power, expect, scale)


def test_rest_equals_statics_under_the_weights():
    """At rest, a payload and platform masses: the statics of the load plus each body's weight,
    a platform's weight as the end load of the arm cut above it (superposition)."""
    cfg, arm, legs = _arm("paper.toml")
    rng = np.random.default_rng(5)
    full = _random_inertia(arm, rng)
    inert = ArmInertia(modules=tuple(ModuleInertia(platform=m.platform) for m in full.modules), payload=full.payload)
    W = np.r_[cfg.force, cfg.torque]
    res = inverse_dynamics(arm, legs, 0 * legs, 0 * legs, inert, load=W)
    from shrm.arm.fk import arm_fk_modules
    fr = arm_fk_modules(arm, res.poses)
    g = inert.gravity
    expect = arm_statics_modules(arm, legs, res.poses, W).forces
    for k in range(arm.n):
        bodies = [inert.modules[k].platform] + ([inert.payload] if k == arm.n - 1 else [])
        for b in bodies:
            x = fr.platform2world[k, :3, :3] @ b.center
            w = np.r_[b.mass * g, np.cross(x, b.mass * g)]
            sub = Arm(modules=arm.modules[:k + 1], twist_angles=arm.twist_angles[:k + 1],
                      materials=arm.materials[:k + 1])
            expect[:k + 1] += arm_statics_modules(sub, legs[:k + 1], res.poses[:k + 1], w).forces
    got = np.concatenate([res.leg_forces, res.constraint_forces], -1)
    assert np.abs(got - expect).max() <= STATICS_REL * np.abs(expect).max()
    assert np.allclose(res.part("inertia"), 0.0, atol=0.0)


def test_batch_equals_a_loop_of_single_calls():
    cfg, arm, legs0 = _arm("mixed.toml")
    rng = np.random.default_rng(7)
    inert = _random_inertia(arm, rng)
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng)
    ts = (0.0, 0.2, 0.5)
    batch = inverse_dynamics(arm, np.stack([r(t) for t in ts]), np.stack([rd(t) for t in ts]),
                             np.stack([rdd(t) for t in ts]), inert, poses=np.stack([pose_at(t) for t in ts]))
    for i, t in enumerate(ts):
        one = inverse_dynamics(arm, r(t), rd(t), rdd(t), inert, poses=pose_at(t))
        assert np.array_equal(one.leg_forces, batch.leg_forces[i]) or np.allclose(one.leg_forces, batch.leg_forces[i],
                                                                                    rtol=1e-13, atol=1e-12)


def test_parts_add_up_and_bad_inertia_is_one_line():
    cfg, arm, legs = _arm("paper.toml")
    inert = _random_inertia(arm, np.random.default_rng(1))
    res = inverse_dynamics(arm, legs, 0.1 + 0 * legs, 0.3 + 0 * legs, inert, load=np.r_[cfg.force, cfg.torque])
    assert np.allclose(res.parts.sum(0)[..., :3], res.leg_forces, rtol=1e-14, atol=1e-12)
    with pytest.raises(ShrmError, match="modules, the arm"):
        inverse_dynamics(arm, legs, legs, legs, ArmInertia.massless(2))
    with pytest.raises(ShrmError, match="legs, its type's legs_layout has 4"):
        inverse_dynamics(arm, legs, legs, legs, ArmInertia(modules=(ModuleInertia(legs=(Leg(),)),) * 4))
    with pytest.raises(ShrmError, match="no body has them"):
        Body(mass=1.0, inertia=np.diag([1.0, 1.0, 3.0]))
    with pytest.raises(ShrmError, match="mass >= 0"):
        Leg(piston_mass=-1.0)


def test_a_type_without_jacobian_rate_is_one_line():
    from toytype.module import Toy3P

    m = Toy3P(L=1.0, l=0.5)
    arm = Arm(modules=(m,), twist_angles=(0.0,))
    pose = np.array([[0.05, -0.02, 0.8]])
    legs = m.ik(pose)
    with pytest.raises(ShrmError, match="toy-3P: no jacobian_rate"):
        inverse_dynamics(arm, legs, 0 * legs, 0 * legs, ArmInertia.massless(1), poses=pose)
