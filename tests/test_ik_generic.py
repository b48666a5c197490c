"""arm_ik on arms of a module type other than 2-UPS/PS+RPS (the toy 3-P type of
tests/toytype), alone and mixed with 2-UPS/PS+RPS modules, under every engine: the compiled
solver serves only arms whose every module's type provides it (:meth:`ModuleType.kernels`),
the others get the numpy reference on the module interface.  The toy's size parameters are
called L and l, as the 2-UPS/PS+RPS module's: a route that solved it with the 2-UPS/PS+RPS
kinematics would run and give legs that miss the target through the toy's own FK.
"""
import numpy as np
import pytest

import shrm
from shrm.arm.ik import OK
from shrm.engine import numba_available
from toytype import Toy3P, Toy3PNamed, registered

ENGINES = ["numpy"] + (["numba", "auto"] if numba_available() else [])


def _toy_arm():
    mods = [Toy3P(1.0, 0.9), Toy3P(0.8, 0.7), Toy3P(1.2, 1.0)]
    return shrm.Arm.alternating(mods, legs=[[1.2, 1.1, 1.3], [1.0, 0.9, 1.1], [1.4, 1.2, 1.5]])


def _mixed_arm():
    mods = [Toy3P(1.0, 0.9), shrm.UpsPsRps(1.0, 0.8), Toy3P(1.1, 0.9)]
    return shrm.Arm.alternating(mods, legs=[[1.2, 1.1, 1.3], [1.0, 1.2, 1.3], [1.3, 1.2, 1.4]])


def _named_arm():
    mods = [Toy3PNamed(1.0, 0.9), shrm.UpsPsRps(1.0, 0.8), Toy3PNamed(1.1, 0.9)]
    return shrm.Arm.alternating(mods, legs=[[1.2, 1.1, 1.3], [1.0, 1.2, 1.3], [1.3, 1.2, 1.4]])


def _targets(arm, n=6, seed=2):
    """End poses (n, 4, 4) of legs near the nominal ones, in their working modes."""
    from shrm.arm.ik.start import start_poses_of

    rng = np.random.default_rng(seed)
    legs = np.asarray(arm.legs) * rng.uniform(0.93, 1.07, (n, arm.n, arm.dof))
    poses = start_poses_of(arm, legs, None, (n,), "test")
    return shrm.arm_fk_modules(arm, poses, engine="numpy").platform2world[:, -1]


def _check_reached(arm, res, T):
    """Every target reached, every toy module's pose its own FK of its legs, and the arm's FK at
    the result's poses (the toy's own kinematics) gives the target."""
    assert np.all(res.status == OK), res.status
    for k, m in enumerate(arm.modules):
        if isinstance(m, (Toy3P, Toy3PNamed)):
            np.testing.assert_allclose(res.poses[:, k], m.fk(res.legs[:, k]), atol=1e-12)
            np.testing.assert_allclose(m.ik(res.poses[:, k]), res.legs[:, k], atol=1e-12)
        else:
            np.testing.assert_allclose(m.ik(res.poses[:, k]), res.legs[:, k], atol=1e-10)
    end = shrm.arm_fk_modules(arm, res.poses, engine="numpy").platform2world[:, -1]
    np.testing.assert_allclose(end[:, :3, 3], T[:, :3, 3], atol=1e-8)
    np.testing.assert_allclose(end[:, :3, :3], T[:, :3, :3], atol=1e-8)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("make", [_toy_arm, _mixed_arm, _named_arm], ids=["toy", "mixed", "named"])
@pytest.mark.parametrize("branch", ["working", "tracked"])
def test_arm_ik_solves_other_types_with_their_own_kinematics(engine, make, branch):
    with registered():
        arm = make()
        T = _targets(arm)
        res = shrm.arm_ik(arm, T, branch=branch, engine=engine)
        _check_reached(arm, res, T)
        assert res.engine == shrm.engine.resolve(engine)


@pytest.mark.parametrize("engine", ENGINES)
def test_arm_ik_points_on_a_toy_arm(engine):
    with registered():
        arm = _toy_arm()
        T = _targets(arm, seed=5)
        res = shrm.arm_ik(arm, T[:, :3, 3], start=arm.legs, engine=engine)
        assert np.all(res.status == OK), res.status
        end = shrm.arm_fk_modules(arm, res.poses, engine="numpy").platform2world[:, -1]
        np.testing.assert_allclose(end[:, :3, 3], T[:, :3, 3], atol=1e-8)


def test_registered_restores_the_registry():
    from shrm.modules import MODULE_TYPES

    before = dict(MODULE_TYPES)
    with pytest.raises(RuntimeError):
        with registered():
            assert MODULE_TYPES[Toy3P.type_name] is Toy3P
            raise RuntimeError("inside")
    assert MODULE_TYPES == before
