"""The compiled inverse dynamics (shrm.dynamics.compiled) against the numpy reference route."""
import numpy as np
import pytest

from shrm.arm.model import Arm
from shrm.dynamics import ArmInertia, inverse_dynamics
from shrm.errors import ShrmError
from test_dynamics import _arm, _random_inertia

pytest.importorskip("numba")

#: 1 (relative to the largest force).  The two routes run the same equations in another order
#: of operations (tuples and fused multiply-adds against numpy's einsum and LAPACK's solve):
#: rounding, measured 2e-16 .. 4e-16 on the three example arms.
COMPILED_REL = 1e-12


@pytest.mark.parametrize("name", ["paper.toml", "rps3.toml", "mixed.toml"])
def test_the_compiled_route_equals_the_numpy_reference(name):
    cfg, arm, legs = _arm(name)
    rng = np.random.default_rng(3)
    inert = _random_inertia(arm, rng)
    poses = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs, tail=(arm.dof,))
    rd, rdd = rng.uniform(-0.3, 0.3, (2, 2, 3) + legs.shape)
    W = np.r_[cfg.force, cfg.torque] + rng.normal(size=(2, 3, 6))
    ref = inverse_dynamics(arm, legs, rd, rdd, inert, load=W, poses=poses, engine="numpy")
    got = inverse_dynamics(arm, legs, rd, rdd, inert, load=W, poses=poses, engine="numba")
    assert (ref.engine, got.engine) == ("numpy", "numba")
    assert got.parts.shape == ref.parts.shape == (3, 2, 3, arm.n, 6)
    scale = np.abs(ref.parts).max()
    assert np.abs(got.parts - ref.parts).max() <= COMPILED_REL * scale
    assert np.abs(got.power - ref.power).max() <= COMPILED_REL * np.abs(ref.power).max()


def test_a_batch_equals_a_loop_and_gravity_alone_has_no_inertia_part():
    cfg, arm, legs = _arm("mixed.toml")
    rng = np.random.default_rng(4)
    inert = _random_inertia(arm, rng)
    poses = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs, tail=(arm.dof,))
    rd, rdd = rng.uniform(-0.3, 0.3, (2, 3) + legs.shape)
    batch = inverse_dynamics(arm, legs, rd, rdd, inert, poses=poses, engine="numba")
    for i in range(3):
        one = inverse_dynamics(arm, legs, rd[i], rdd[i], inert, poses=poses, engine="numba")
        assert np.array_equal(one.parts, batch.parts[:, i])
    rest = inverse_dynamics(arm, legs, 0 * legs, 0 * legs, inert, poses=poses, engine="numba")
    assert np.array_equal(rest.part("inertia"), np.zeros_like(legs)) and np.abs(rest.part("gravity")).max() > 1.0


def test_numba_for_a_type_without_point_rows_is_one_line():
    from toytype.module import Toy3P

    m = Toy3P(L=1.0, l=0.5)
    arm = Arm(modules=(m,), twist_angles=(0.0,))
    pose = np.array([[0.05, -0.02, 0.8]])
    legs = m.ik(pose)
    with pytest.raises(ShrmError, match="engine 'numba' needs every module type's point_rows"):
        inverse_dynamics(arm, legs, 0 * legs, 0 * legs, ArmInertia.massless(1), poses=pose, engine="numba")


def test_a_second_inertia_on_the_same_arm_is_not_the_first_ones_model():
    cfg, arm, legs = _arm("paper.toml")
    rng = np.random.default_rng(5)
    first, second = _random_inertia(arm, rng), _random_inertia(arm, rng)
    poses = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs, tail=(arm.dof,))
    rd = rng.uniform(-0.3, 0.3, legs.shape)
    inverse_dynamics(arm, legs, rd, rd, first, poses=poses, engine="numba")
    got = inverse_dynamics(arm, legs, rd, rd, second, poses=poses, engine="numba")
    ref = inverse_dynamics(arm, legs, rd, rd, second, poses=poses, engine="numpy")
    assert np.abs(got.parts - ref.parts).max() <= COMPILED_REL * np.abs(ref.parts).max()


#: an example arm of every module type that gives compiled point rows (``kernels().point_rows``)
COMPILED_ROWS_EXAMPLES = {"2-UPS/PS+RPS": "paper.toml", "3-RPS": "rps3.toml"}


@pytest.mark.parametrize("type_name", sorted(COMPILED_ROWS_EXAMPLES))
def test_a_types_compiled_point_rows_equal_its_numpy_ones(type_name):
    _, arm, legs = _arm(COMPILED_ROWS_EXAMPLES[type_name])
    mod, idx, _ = arm.groups[0]
    assert mod.type_name == type_name
    fn = mod.kernels().point_rows
    poses = mod.continuation(legs[idx])[0][None] + np.random.default_rng(6).normal(0, 0.01, (5,) + legs.shape)
    got = np.full((5, arm.n, 6, 3), np.nan), np.full((5, arm.n, 6, 3), np.nan), np.full((5, arm.n, 6), np.nan)
    fn(mod, poses, idx, *got)
    for g, r in zip(got, mod.point_rows(poses)):
        assert np.abs(g - np.broadcast_to(r, g.shape)).max() <= COMPILED_REL


def test_an_empty_batch_gives_empty_forces_on_both_routes():
    cfg, arm, legs = _arm("paper.toml")
    empty = np.zeros((0,) + legs.shape) + legs
    inert = _random_inertia(arm, np.random.default_rng(7))
    for engine in ("numpy", "numba"):
        res = inverse_dynamics(arm, empty, 0 * empty, 0 * empty, inert, engine=engine)
        assert res.parts.shape == (3, 0, arm.n, 6) and res.leg_forces.shape == (0, arm.n, arm.dof)


def test_a_batch_in_several_chunks_equals_one_chunk_bit_for_bit(monkeypatch):
    from shrm.dynamics import compiled

    cfg, arm, legs = _arm("mixed.toml")
    rng = np.random.default_rng(8)
    inert = _random_inertia(arm, rng)
    poses = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs, tail=(arm.dof,))
    rd, rdd = rng.uniform(-0.3, 0.3, (2, 7) + legs.shape)
    one = inverse_dynamics(arm, legs, rd, rdd, inert, poses=poses, engine="numba")
    monkeypatch.setattr(compiled, "CHUNK_MODULES", 3 * arm.n)       # chunks of 3, 3 and 1 samples
    many = inverse_dynamics(arm, legs, rd, rdd, inert, poses=poses, engine="numba")
    assert np.array_equal(one.parts, many.parts)
