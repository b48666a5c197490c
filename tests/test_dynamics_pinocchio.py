"""shrm.dynamics against Pinocchio (an engine that shares no code with shrm): the arm's spanning
tree read by Pinocchio's own MJCF parser from the exported model with the same inertias, the
cut joints' constraint Jacobians and velocity products from its frames, its ``rnea`` at the
same states (shrm.verify.pinocchio_dynamics; docs/dynamics.md, Pinocchio)."""
import numpy as np
import pytest

from shrm.dynamics import ArmInertia, Body, Leg, ModuleInertia, inverse_dynamics
from test_dynamics import _arm, _random_inertia, _random_ten_module_arm, _trajectory

pytest.importorskip("pinocchio")

#: 1 (relative to the largest leg force).  Pinocchio's leg forces against shrm's: both exact
#: rigid-body dynamics, Pinocchio's loops projected to CLOSURE_TOL_DEFAULT (1e-13 m), so
#: rounding and that residual: measured 2e-15 .. 1.3e-14 (docs/dynamics.md, Pinocchio).
PINOCCHIO_REL = 1e-12


def documented_inertia(arm):
    """The inertia model of docs/dynamics.md (Pinocchio): every platform 4 kg with its centre
    2 cm above o_i, diag(0.1, 0.1, 0.2) kg m^2; every leg a 1.2 kg cylinder (centre 0.3 m from
    its base joint, (I_t, I_a) = (0.02, 0.002) kg m^2) and a 0.6 kg piston (centre 0.2 m from
    its platform joint, (0.01, 0.001) kg m^2); a 2 kg payload 5 cm above o_n,
    diag(0.01, 0.01, 0.01) kg m^2; gravity (0, 0, -9.81) m/s^2."""
    leg = Leg(cylinder_mass=1.2, cylinder_center=0.3, cylinder_inertia=(0.02, 0.002),
              piston_mass=0.6, piston_center=0.2, piston_inertia=(0.01, 0.001))
    plat = Body(mass=4.0, center=(0, 0, 0.02), inertia=np.diag([0.1, 0.1, 0.2]))
    return ArmInertia(modules=tuple(ModuleInertia(platform=plat, legs=(leg,) * len(m.legs_layout()))
                                    for m in arm.modules),
                      payload=Body(mass=2.0, center=(0, 0, 0.05), inertia=np.eye(3) * 0.01))


def _compare(arm, legs, poses, rates, accels, inert, load=None):
    from shrm.verify.pinocchio_dynamics import pinocchio_inverse_dynamics

    res = inverse_dynamics(arm, legs, rates, accels, inert, load=load, poses=poses)
    pn = pinocchio_inverse_dynamics(arm, legs, poses, rates, accels, inert, load=load)
    err = np.abs(res.leg_forces - pn.leg_forces).max() / np.abs(res.leg_forces).max()
    assert err <= PINOCCHIO_REL, err
    return res, pn


def test_pinocchio_paper_documented_inertia_along_a_path():
    cfg, arm, legs0 = _arm("paper.toml")
    inert = documented_inertia(arm)
    r, rd, rdd, pose_at = _trajectory(arm, legs0, np.random.default_rng(31), scale=0.3)
    for t in (0.0, 0.35):
        res, pn = _compare(arm, r(t), pose_at(t), rd(t), rdd(t), inert, load=np.r_[cfg.force, cfg.torque])
        assert np.abs(res.part("inertia")).max() > 1.0      # the motion matters, not only the weights


@pytest.mark.parametrize("name", ["rps3.toml", "mixed.toml"])
def test_pinocchio_other_types_random_inertia(name):
    cfg, arm, legs0 = _arm(name)
    rng = np.random.default_rng(11)
    inert = _random_inertia(arm, rng)
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng, scale=0.3)
    _compare(arm, r(0.3), pose_at(0.3), rd(0.3), rdd(0.3), inert, load=np.r_[cfg.force, cfg.torque])


def test_pinocchio_random_ten_module_arm_along_a_path():
    """A random arm of 10 modules of both types, random twists, at two states of a path with accelerations."""
    arm, inert, (r, rd, rdd, pose_at) = _random_ten_module_arm()
    for t in (0.0, 0.3):
        _, pn = _compare(arm, r(t), pose_at(t), rd(t), rdd(t), inert, load=np.array([5.0, -3, -20, 1, 0, 2]))
        assert pn.closure_residual <= 1e-13


def test_missing_pinocchio_names_the_extra(monkeypatch):
    import builtins

    from shrm.errors import MissingExtraError
    from shrm.verify.pinocchio_dynamics import import_pinocchio

    real = builtins.__import__
    monkeypatch.setattr(builtins, "__import__",
                        lambda name, *a, **k: (_ for _ in ()).throw(ImportError(name)) if name == "pinocchio"
                        else real(name, *a, **k))
    with pytest.raises(MissingExtraError, match=r"shrm\[dynamics\]"):
        import_pinocchio()


#: 1 (relative to the largest leg acceleration).  shrm's forward dynamics (the inverse dynamics'
#: columns) against Pinocchio's constrained dynamics (crba, nonLinearEffects, the cut joints'
#: KKT system): rounding, measured 5e-15 (paper) and 8e-15 (mixed).
PINOCCHIO_FORWARD_REL = 1e-12


@pytest.mark.parametrize("name", ["paper.toml", "mixed.toml"])
def test_pinocchio_forward_accelerations_under_given_leg_forces(name):
    from shrm.dynamics import forward_dynamics
    from shrm.verify.pinocchio_dynamics import pinocchio_forward_accelerations

    cfg, arm, legs0 = _arm(name)
    rng = np.random.default_rng(3)
    inert = _random_inertia(arm, rng)
    rd0, F = rng.normal(size=legs0.shape) * 0.3, rng.normal(size=legs0.shape) * 50.0
    load = np.r_[cfg.force, cfg.torque]
    res = forward_dynamics(arm, inert, legs0, rd0, lambda t, r, v: F, (0.0, 1e-3), dt=1e-3, load=load)
    a = pinocchio_forward_accelerations(arm, legs0, res.poses[0], rd0, F, inert, load=load)
    assert np.abs(a - res.leg_accels[0]).max() <= PINOCCHIO_FORWARD_REL * np.abs(a).max()
