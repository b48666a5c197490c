"""Every core function takes leading batch axes: a batch call equals a loop of single calls,
bit for bit (every function is elementwise over the batch: each module, or each arm, is
computed by the same operations whether it is alone or in a batch)."""
import numpy as np
import pytest

from conftest import random_modules
from shrm.engine import numba_available
from shrm import (arm_fk, arm_statics, arm_velocity, module_fk_all, module_fk_track, module_ik,
                  module_jacobian)
from shrm.numerics.linalg import jacobian_condition

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))]


def _arms(rng, a, n):
    L, l, p = random_modules(rng, a * n, 30, 30, (0.8, 1.5))
    return L.reshape(a, n), l.reshape(a, n), p.reshape(a, n, 3)


def test_module_ik_batch(rng):
    L, l, p = random_modules(rng, 12)
    batch = module_ik(L.reshape(2, 2, 3), l.reshape(2, 2, 3), p.reshape(2, 2, 3, 3))
    loop = np.array([module_ik(L[k], l[k], p[k]) for k in range(12)]).reshape(2, 2, 3, 3)
    np.testing.assert_array_equal(batch, loop)


@pytest.mark.parametrize("engine", ENGINES)
def test_module_fk_all_batch(rng, engine):
    L, l, p = random_modules(rng, 30)
    legs = module_ik(L, l, p)
    batch = module_fk_all(L.reshape(5, 6), l.reshape(5, 6), legs.reshape(5, 6, 3), engine=engine)
    assert batch.roots.shape == (5, 6, 24) and batch.poses.shape == (5, 6, 24, 3)
    for k in range(30):
        one = module_fk_all(L[k], l[k], legs[k], engine=engine)
        i, j = divmod(k, 6)
        np.testing.assert_array_equal(batch.roots[i, j], one.roots)
        np.testing.assert_array_equal(batch.valid[i, j], one.valid)
        np.testing.assert_array_equal(batch.poses[i, j], one.poses)
        np.testing.assert_array_equal(batch.residual[i, j], one.residual)


@pytest.mark.parametrize("engine", ENGINES)
def test_module_fk_track_batch(rng, engine):
    L, l, p = random_modules(rng, 24, 60, 60, (0.5, 1.5))
    legs = module_ik(L, l, p)
    start = p + rng.normal(scale=0.01, size=p.shape)
    batch = module_fk_track(L.reshape(4, 6), l.reshape(4, 6), legs.reshape(4, 6, 3), start.reshape(4, 6, 3),
                            engine=engine)
    assert batch.poses.shape == (4, 6, 3) and batch.converged.shape == (4, 6)
    for k in range(24):
        one = module_fk_track(L[k], l[k], legs[k], start[k], engine=engine)
        i, j = divmod(k, 6)
        np.testing.assert_array_equal(batch.poses[i, j], one.poses)
        np.testing.assert_array_equal(batch.residual[i, j], one.residual)
        assert batch.converged[i, j] == one.converged
        np.testing.assert_array_equal(batch.sigma_min[i, j], one.sigma_min)


def test_module_jacobian_and_condition_batch(rng):
    L, l, p = random_modules(rng, 12, 40, 40, (0.6, 1.6))
    J = module_jacobian(L.reshape(3, 4), l.reshape(3, 4), p.reshape(3, 4, 3))
    c = jacobian_condition(J)
    assert J.shape == (3, 4, 6, 6) and c.shape == (3, 4)
    for k in range(12):
        i, j = divmod(k, 4)
        Jk = module_jacobian(L[k], l[k], p[k])
        np.testing.assert_array_equal(J[i, j], Jk)
        np.testing.assert_array_equal(c[i, j], jacobian_condition(Jk))
    # one geometry, many poses: L and l broadcast against the poses
    Jb = module_jacobian(1.0, 0.8, p)
    assert Jb.shape == (12, 6, 6)
    for k in range(12):
        np.testing.assert_array_equal(Jb[k], module_jacobian(1.0, 0.8, p[k]))


def test_arm_fk_batch(rng):
    _, _, p = _arms(rng, 3, 7)
    fr = arm_fk(p)
    assert fr.platform2world.shape == (3, 7, 4, 4)
    for a in range(3):
        one = arm_fk(p[a])
        np.testing.assert_array_equal(fr.platform2world[a], one.platform2world)
        np.testing.assert_array_equal(fr.base2world[a], one.base2world)


def test_arm_velocity_batch(rng):
    L, l, p = _arms(rng, 3, 6)
    rates = rng.normal(size=p.shape)
    v = arm_velocity(L, l, p, rates)
    assert v.end_twist.shape == (3, 6) and v.module_twists.shape == (3, 6, 6)
    for a in range(3):
        one = arm_velocity(L[a], l[a], p[a], rates[a])
        np.testing.assert_array_equal(v.end_twist[a], one.end_twist)
        np.testing.assert_array_equal(v.module_twists[a], one.module_twists)
        np.testing.assert_array_equal(v.cond[a], one.cond)


def test_arm_statics_batch(rng):
    L, l, p = _arms(rng, 3, 5)
    legs = module_ik(L, l, p)
    W = rng.normal(size=(3, 6)) * [10, 10, 10, 1, 1, 1]
    st = arm_statics(L, l, legs, p, W)
    assert st.stiffness.shape == (3, 6, 6) and st.forces.shape == (3, 5, 6)
    for a in range(3):
        one = arm_statics(L[a], l[a], legs[a], p[a], W[a])
        for name in ("compliance", "stiffness", "forces", "deformation", "deflections", "G", "cond",
                     "spring_stiffness"):
            np.testing.assert_array_equal(getattr(st, name)[a], getattr(one, name), err_msg=name)
