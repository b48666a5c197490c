"""The compiled sweep route of 3-RPS arms (shrm.modules.rps3.sweep: tables of working modes over
the box, the compiled continuation from home, one kernel per sample for the chain and the
statics) keeps the generic route's definitions: the same statuses and NaN rules, the values of
the numpy route to rounding, and a sample's bits depend on the box and its own legs only."""
import numpy as np
import pytest

pytest.importorskip("numba", reason="numba (extra 'fast') not installed")

from conftest import EXAMPLES  # noqa: E402
from shrm import load_config  # noqa: E402
from shrm.arm.model import Arm  # noqa: E402
from shrm.modules.rps3 import geometry, jacobian  # noqa: E402
from shrm.modules.rps3.module import Rps3  # noqa: E402
from shrm.modules.rps3.pose import pose_distance  # noqa: E402
from shrm.modules.rps3.sweep_table import home_modes  # noqa: E402
from shrm.sweep import OK, SINGULAR_PATH, evaluate, sweep_settings  # noqa: E402
from shrm.sweep.sampling import sample_chunk  # noqa: E402

#: relative agreement of the values with the numpy route (both solve the same leg equations to
#: rounding; the statics are the same products in another order): 1e-10, as the 2-UPS/PS+RPS
#: sweep's (tests/test_sweep_fast.py); poses (Z/L and rad) to 1e-13
REL = 1e-10
POSE_TOL = 1e-13
#: absolute agreement of the kernels' geometry with the numpy functions (m, m/m, m/rad)
GEOM_TOL = 1e-13
FIELDS = ("end_position", "end_rotation", "sigma_min", "cond", "k_trans_min", "k_rot_min", "deformation")


@pytest.fixture(scope="module")
def example():
    cfg = load_config(EXAMPLES / "rps3.toml")
    s = sweep_settings(cfg)
    return cfg, Arm.from_config(cfg), (s.leg_min, s.leg_max)


def _legs(box, N, seed=0):
    return sample_chunk(box[0], box[1], "uniform", seed, 0, N, N)


def _close(a, b, rel):
    """Equal NaN patterns and |a - b| <= rel max(|b|, 1) elsewhere."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
    fin = np.isfinite(b)
    assert np.all(np.abs(a[fin] - b[fin]) <= rel * np.maximum(np.abs(b[fin]), 1.0))


def test_kernel_geometry_is_the_numpy_geometry():
    """Legs, leg Jacobian, module Jacobian and sigma_min of the kernels equal geometry.ik,
    jacobian.leg_jacobian, jacobian.module_jacobian and jacobian.leg_sigma_min at random poses."""
    from shrm.modules.rps3._sweep import geometry as kg

    rng = np.random.default_rng(3)
    L, l = 1.1, 0.9
    poses = np.stack([rng.uniform(0.6, 1.6, 50), rng.uniform(-0.6, 0.6, 50), rng.uniform(-0.6, 0.6, 50)], -1)
    R, o, RU, e, r, T = np.empty((3, 3)), np.empty(3), np.empty((3, 3)), np.empty((3, 3)), np.empty(3), np.empty(6)
    J, S, Jm = np.empty(9), np.empty(9), np.empty((6, 6))
    for p in poses:
        kg.module_state(L, l, p[0], p[1], p[2], R, o, RU, e, r, T)
        kg.leg_jacobian(l, T, RU, e, J)
        kg.module_jacobian(RU, e, Jm)
        sm, det = kg.regularity(L, J, S, 0.0)
        ref_J = jacobian.leg_jacobian(L, l, p)
        np.testing.assert_allclose(r, geometry.ik(L, l, p), rtol=0, atol=GEOM_TOL)
        np.testing.assert_allclose(R, geometry.rotation(p), rtol=0, atol=GEOM_TOL)
        np.testing.assert_allclose(J.reshape(3, 3), ref_J, rtol=0, atol=GEOM_TOL)
        np.testing.assert_allclose(Jm, jacobian.module_jacobian(L, l, p), rtol=0, atol=GEOM_TOL)
        assert abs(sm - jacobian.leg_sigma_min(L, l, p)) <= GEOM_TOL and np.sign(det) == np.sign(np.linalg.det(ref_J))


def test_compiled_continuation_is_the_generic_one(example):
    """The compiled continuation from home (the tables' nodes and the samples out of trusted cells)
    finds the poses of Rps3.continuation and fails where it fails, over the box of the example's
    last module (a few per cent of its samples meet a singularity on their path)."""
    _, arm, box = example
    m = arm.modules[3]
    legs = _legs(box, 400, seed=5)[:, 3]
    poses, sigma, code = home_modes(float(m.L), float(m.l), legs)
    ref, failed = Rps3(float(m.L), float(m.l)).continuation(legs, on_failure="flag")
    np.testing.assert_array_equal(code != OK, failed)
    assert (code == SINGULAR_PATH).sum() >= 5 and (code[~failed] == OK).all()
    assert pose_distance(poses[~failed], ref[~failed], float(m.L)).max() <= POSE_TOL
    np.testing.assert_allclose(sigma[~failed], m.sigma_min(ref[~failed]), rtol=REL, atol=0)


def test_sweep_continuation_is_the_type_s_compiled_one_bit_for_bit(example):
    """The sweep's continuation from home (samples: home_modes; table nodes: node_modes, which
    also measure sigma_min along the path) is the type's compiled one (Rps3.follow under numba,
    branch.follow_kernel) bit for bit, failures included -- not a continuation of its own."""
    from shrm.modules.rps3.sweep_table import node_modes

    _, arm, box = example
    m = arm.modules[3]
    L, l = float(m.L), float(m.l)
    legs = _legs(box, 300, seed=9)[:, 3]
    poses, sigma, code = home_modes(L, l, legs)
    node_poses, node_sigma, low = node_modes(L, l, legs)
    home = Rps3(L, l).home_pose(legs)
    ref, ok = Rps3(L, l).follow(Rps3(L, l).ik(home), legs, home, engine="numba")
    np.testing.assert_array_equal(code == OK, ok)
    assert (code == SINGULAR_PATH).sum() >= 5
    np.testing.assert_array_equal(poses[ok], ref[ok])
    np.testing.assert_array_equal(node_poses, poses)
    np.testing.assert_array_equal(node_sigma, sigma)
    assert np.all(low[ok] <= sigma[ok]) and np.isnan(low[~ok]).all()


def test_gram_cond_is_the_svd_s_cond(example):
    """cond of the leg-to-end Jacobian from its Gram matrix (_sweep.cond) equals the SVD's
    (numpy) within REL on the matrices of a sweep, and hands the matrices above
    RPS3_SWEEP_GRAM_COND_MAX (and a singular one) to the SVD (NaN)."""
    from shrm.modules.rps3._sweep.cond import gram_cond
    from shrm.modules.rps3.tolerances import RPS3_SWEEP_GRAM_COND_MAX

    rng = np.random.default_rng(11)
    M, d, e, v, p = np.empty((6, 6)), np.empty(6), np.empty(5), np.empty(6), np.empty(6)
    got, ref = [], []
    for k in range(300):  # random 6 x 12 matrices, cond from ~5 to ~1e3 (a spread of singular values)
        U, _ = np.linalg.qr(rng.normal(size=(6, 6)))
        V, _ = np.linalg.qr(rng.normal(size=(12, 12)))
        A = U @ np.diag(np.geomspace(1.0, 10.0 ** -rng.uniform(0.7, 3.0), 6)) @ V[:6] * rng.uniform(0.1, 10.0)
        G = np.zeros((4, 6, 6))
        G[:, :, :3] = A.reshape(6, 4, 3).transpose(1, 0, 2)
        got.append(gram_cond(G, 4, M, d, e, v, p))
        ref.append(np.linalg.cond(A))
    got, ref = np.array(got), np.array(ref)
    served = ref <= 0.99 * RPS3_SWEEP_GRAM_COND_MAX
    np.testing.assert_array_equal(np.isfinite(got), ref <= RPS3_SWEEP_GRAM_COND_MAX)
    assert served.sum() > 100 and (~served).sum() > 50
    assert np.all(np.abs(got[served] - ref[served]) <= REL * ref[served])
    G = np.zeros((4, 6, 6))
    G[:, :5, :3] = 1.0
    assert np.isnan(gram_cond(G, 4, M, d, e, v, p))


@pytest.fixture(scope="module")
def picked(example):
    """Legs of 4 samples that are OK and 2 whose path meets a singularity (by the compiled
    route), and the compiled route's results there."""
    cfg, arm, box = example
    legs = _legs(box, 400)
    out = evaluate(arm, legs, cfg.wrench, engine="numba", box=box)
    idx = np.concatenate([np.flatnonzero(out.status == OK)[:4], np.flatnonzero(out.status == SINGULAR_PATH)[:2]])
    assert len(idx) == 6
    return legs[idx]


def test_compiled_route_equals_the_numpy_route(example, picked):
    """The 3-RPS type has a compiled sweep route ("table"), and its statuses, poses, end pose,
    sigma_min, cond, stiffness and deflection are the numpy route's (every module continued from
    home, the arm functions) on samples of the example's box, failing samples included."""
    cfg, arm, box = example
    fast = evaluate(arm, picked, cfg.wrench, engine="numba", box=box)
    ref = evaluate(arm, picked, cfg.wrench, engine="numpy", box=box)
    assert fast.route == "table" and ref.route == "continuation"
    np.testing.assert_array_equal(fast.status, ref.status)
    ok = ref.status == OK
    assert ok.sum() == 4
    assert np.isnan(fast.poses[~ok]).all() and np.isnan(fast.end_position[~ok]).all()
    L = np.array([float(m.L) for m in arm.modules])
    assert pose_distance(fast.poses[ok], ref.poses[ok], L).max() <= POSE_TOL
    for f in FIELDS:
        _close(getattr(fast, f), getattr(ref, f), REL)


def test_without_stiffness_and_batch_independence(example):
    """stiffness=False keeps the poses and end pose and leaves the statics NaN; a sample gets the
    same bits in any batch (its legs and the box decide)."""
    cfg, arm, box = example
    legs = _legs(box, 300, seed=2)
    full = evaluate(arm, legs, cfg.wrench, engine="numba", box=box)
    bare = evaluate(arm, legs, cfg.wrench, engine="numba", box=box, stiffness=False)
    part = evaluate(arm, legs[7:40:3], cfg.wrench, engine="numba", box=box)
    np.testing.assert_array_equal(bare.poses, full.poses)
    np.testing.assert_array_equal(bare.end_position, full.end_position)
    assert np.isnan(bare.cond).all() and np.isnan(bare.k_trans_min).all()
    for f in ("poses", "status") + FIELDS:
        np.testing.assert_array_equal(getattr(part, f), getattr(full, f)[7:40:3])


def test_route_leaves_modules_out_of_the_unit_band_to_the_generic_route(example):
    """A module far from 1 m (its Jacobian measured in its own units by the generic route) takes
    the generic route: the type's route answers None."""
    cfg, _, box = example
    arm = Arm.alternating((Rps3(4.4, 3.6),) * 4)
    legs = _legs(box, 3) * 4.0
    assert Rps3(4.4, 3.6).sweep_route()(arm, legs, np.zeros(6), (box[0] * 4, box[1] * 4), True, 1e10) is None
