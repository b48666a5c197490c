"""All-solutions forward kinematics of the 6-UPS module (shrm.modules.hexapod.fk, docs/hexapod-fk.md)."""
import importlib.util

import numpy as np
import pytest

from shrm.errors import ShrmError
from shrm.modules.hexapod.fk import AT_INFINITY, N_SOLUTIONS, REGULAR, fk_all
from shrm.modules.hexapod.fk import _kernels as K
from shrm.modules.hexapod.fk.solve import start_system
from shrm.modules.hexapod.fk.study import rotation, sign_fixed
from shrm.modules.hexapod.tolerances import HEXAPOD_FK_LEG_RTOL

import hexapod_independent_fk as independent
from shrm.modules.hexapod.designs import DIETMAIER_BASE, DIETMAIER_LEGS, DIETMAIER_PLATFORM



def semi_regular(Rb, ab, Rp, ap):
    """Base joints at radius Rb, angles +-ab about 0, 120, 240 deg; platform joints at Rp, +-ap
    about 60, 180, 300 deg; leg j joins base joint j to the nearest platform joint."""
    th = np.deg2rad([0.0, 120.0, 240.0])
    ang_b = np.array([t + s * ab for t in th for s in (-1, 1)])
    ang_p = np.array([t + np.pi / 3 + s * ap for t in th for s in (-1, 1)])
    base = np.stack([Rb * np.cos(ang_b), Rb * np.sin(ang_b), 0 * ang_b], 1)
    platform = np.stack([Rp * np.cos(ang_p), Rp * np.sin(ang_p), 0 * ang_p], 1)
    return base, np.roll(platform, 1, axis=0)


def random_design(rng, kind):
    if kind == "general":
        return rng.uniform(-1, 1, (6, 3)), rng.uniform(-0.7, 0.7, (6, 3))
    if kind == "planar":
        return (np.c_[rng.uniform(-1, 1, (6, 2)), np.zeros(6)], np.c_[rng.uniform(-0.7, 0.7, (6, 2)), np.zeros(6)])
    return semi_regular(1.0, np.deg2rad(rng.uniform(5, 25)), rng.uniform(0.4, 0.8), np.deg2rad(rng.uniform(5, 25)))


def random_pose(rng, tilt=1.0):
    q = np.r_[1.0, tilt * rng.uniform(-0.5, 0.5, 3)]
    return sign_fixed(q / np.linalg.norm(q)), np.r_[rng.uniform(-0.3, 0.3, 2), rng.uniform(0.7, 1.2)]


def legs_of(base, platform, q, p):
    return np.linalg.norm(platform @ rotation(q).T + p - base, axis=1)


def real_poses(res):
    return res.real_quaternion[res.is_real], res.real_position[res.is_real]


def test_dietmaier_platform_has_40_real_solutions():
    res = fk_all(DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS)
    assert res.n_real == 40 and res.complete and not res.uncertain
    assert (res.status == REGULAR).all()
    q, p = real_poses(res)
    assert np.abs(legs_of_many(q, p) / DIETMAIER_LEGS - 1).max() <= HEXAPOD_FK_LEG_RTOL
    assert (q[:, 0] > 0).all() and np.allclose(np.linalg.norm(q, axis=1), 1, rtol=0, atol=1e-15)


def legs_of_many(q, p):
    return np.stack([legs_of(DIETMAIER_BASE, DIETMAIER_PLATFORM, qk, pk) for qk, pk in zip(q, p)])


@pytest.mark.parametrize("kind", ["general", "planar", "semi-regular"])
def test_legs_of_a_known_pose_give_that_pose_back(kind):
    rng = np.random.default_rng({"general": 1, "planar": 2, "semi-regular": 3}[kind])
    for _ in range(4):
        base, platform = random_design(rng, kind)
        q, p = random_pose(rng)
        res = fk_all(base, platform, legs_of(base, platform, q, p))
        qr, pr = real_poses(res)
        assert res.complete and not res.uncertain
        assert (np.abs(qr - q).max(1) + np.abs(pr - p).max(1)).min() < 1e-9
        assert np.nanmax(res.leg_error[res.is_real]) <= HEXAPOD_FK_LEG_RTOL


def test_planar_solutions_come_in_mirror_pairs_through_the_base_plane():
    rng = np.random.default_rng(4)
    base, platform = random_design(rng, "planar")
    q, p = random_pose(rng)
    res = fk_all(base, platform, legs_of(base, platform, q, p))
    qr, pr = real_poses(res)
    M = np.diag([1.0, 1.0, -1.0])
    for qk, pk in zip(qr, pr):               # (R, p) -> (M R M, M p): q -> (w, -x, -y, z)
        qm, pm = sign_fixed(qk * [1, -1, -1, 1]), M @ pk
        assert (np.abs(qr - qm).max(1) + np.abs(pr - pm).max(1)).min() < 1e-9
    assert res.n_real % 2 == 0 and res.n_finite == N_SOLUTIONS


def test_semi_regular_hexagons_have_28_finite_solutions_and_12_at_infinity():
    # measured with this solver on every semi-regular design tried (docs/hexapod-fk.md): the
    # 3-fold symmetry sends 12 of the 40 generic solutions to infinity (e.e -> 0)
    rng = np.random.default_rng(5)
    for _ in range(3):
        base, platform = random_design(rng, "semi-regular")
        q, p = random_pose(rng)
        res = fk_all(base, platform, legs_of(base, platform, q, p))
        assert res.complete and res.n_finite == 28 and res.n_at_infinity == 12
        assert np.isnan(res.quaternion[res.status == AT_INFINITY]).all()


def test_random_general_platforms_have_40_distinct_solutions_and_the_independent_real_ones():
    rng = np.random.default_rng(6)
    for _ in range(20):
        base, platform = random_design(rng, "general")
        legs = rng.uniform(0.8, 1.6, 6)
        res = fk_all(base, platform, legs)
        assert res.complete and res.n_finite == N_SOLUTIONS and (res.status == REGULAR).all()
        qi, pi = independent.real_solutions(base, platform, legs, n_starts=200)
        qr, pr = real_poses(res)
        assert len(qi) <= res.n_real
        for qk, pk in zip(qi, pi):
            assert (np.abs(qr - qk).max(1) + np.abs(pr - pk).max(1)).min() < 1e-6


def test_a_batch_equals_a_loop_of_single_calls():
    rng = np.random.default_rng(7)
    designs = [random_design(rng, "general") for _ in range(4)]
    base = np.stack([d[0] for d in designs]).reshape(2, 2, 6, 3)
    platform = np.stack([d[1] for d in designs]).reshape(2, 2, 6, 3)
    legs = rng.uniform(0.8, 1.6, (2, 2, 6))
    res = fk_all(base, platform, legs)
    assert res.quaternion.shape == (2, 2, 40, 4) and res.n_real.shape == (2, 2)
    one = fk_all(base[1, 0], platform[1, 0], legs[1, 0])
    np.testing.assert_array_equal(res.real_quaternion[1, 0], one.real_quaternion)
    np.testing.assert_array_equal(res.study[1, 0], one.study)


def test_stored_start_system_holds_40_distinct_regular_solutions():
    P0, c, X0 = start_system()
    assert X0.shape == (N_SOLUTIONS, 8)
    wk = K.workspace()
    for x in X0:
        K.evaluate(x, P0, P0, c, wk[K.W_H], wk[K.W_J], wk[K.W_HT], wk[K.W_U], wk[K.W_W])
        assert np.abs(wk[K.W_H]).max() < 1e-12
        assert K.end_rcond(x.copy(), P0, c, K.workspace()) > 1e-6
    d = np.abs(X0[:, None] - X0[None]).max(-1) + np.eye(N_SOLUTIONS)
    assert d.min() > 1e-3


@pytest.mark.parametrize("args, match", [
    ((np.zeros((5, 3)), np.zeros((6, 3)), np.ones(6)), "must be"),
    ((np.zeros((6, 3)), np.zeros((6, 3)), -np.ones(6)), "positive"),
    ((np.zeros((6, 3)), np.full((6, 3), np.nan), np.ones(6)), "finite"),
    ((np.zeros((2, 6, 3)), np.zeros((3, 6, 3)), np.ones(6)), "broadcast"),
])
def test_bad_input_is_one_clear_error(args, match):
    with pytest.raises(ShrmError, match=match):
        fk_all(*args)


def test_retries_must_be_a_count():
    with pytest.raises(ShrmError, match="retries"):
        fk_all(DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS, retries=-1)


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("bertini") is None, reason="Bertini 2 (PyPI bertini2) not installed")
def test_real_count_agrees_with_bertini2(tmp_path):
    import bertini_hexapod
    rng = np.random.default_rng(8)
    for k in range(2):
        base, platform = random_design(rng, "general")
        legs = rng.uniform(0.8, 1.6, 6)
        n_finite, n_real = bertini_hexapod.solve(base, platform, legs, seed=k + 1, directory=tmp_path / str(k))
        res = fk_all(base, platform, legs)
        assert (n_finite, n_real) == (res.n_finite, res.n_real)


def test_a_double_solution_is_flagged_and_its_pose_still_found():
    # the platform turned 90 deg about z over a semi-regular base is a singular configuration
    # (Fichter 1986): its pose is a double solution, reached by two paths
    base, platform = semi_regular(1.0, np.deg2rad(10), 0.6, np.deg2rad(15))
    q, p = np.array([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]), np.array([0.0, 0.0, 0.9])
    res = fk_all(base, platform, legs_of(base, platform, q, p))
    qr, pr = real_poses(res)
    assert res.uncertain and res.uncertain_solution.any()
    assert (np.abs(qr - q).max(1) + np.abs(pr - p).max(1)).min() < 1e-6   # a double root: ~sqrt(eps)


def test_units_and_frame_origins_do_not_change_the_solutions():
    # millimetres and joints far from the frames' origins: the same poses, p in the new units
    rng = np.random.default_rng(9)
    base, platform = random_design(rng, "general")
    q, p = random_pose(rng)
    legs = legs_of(base, platform, q, p)
    ref = fk_all(base, platform, legs)
    shift_a, shift_b = np.array([3.0, -2.0, 1.0]), np.array([-1.0, 4.0, 0.5])
    mm = fk_all(1e3 * (base + shift_a), 1e3 * (platform + shift_b), 1e3 * legs)
    assert mm.n_real == ref.n_real and mm.n_finite == ref.n_finite
    qr, pr = real_poses(ref)
    for qk, pk in zip(*real_poses(mm)):      # p_mm = 1e3 (p + shift_a - R shift_b)
        p_m = pk / 1e3 - shift_a + rotation(qk) @ shift_b
        assert (np.abs(qr - qk).max(1) + np.abs(pr - p_m).max(1)).min() < 1e-9


def test_a_far_finite_solution_is_not_taken_for_one_at_infinity():
    # a planar design of benchmarks/hexapod_fk_census.py (seed 0) with two regular solutions
    # ~800 m away (|e.e| / |x|^2 ~ 5e-8 there; at true infinities it is ~1e-20)
    base = np.c_[[[-0.9905334322913708, -0.7752828575180324], [-0.6068109325530986, 0.9980320012215704],
                  [-0.9303459019694813, 0.9709909358148592], [-0.5068720154049124, 0.9449950538655048],
                  [0.2161403010849634, -0.6007130948644954], [0.8759531238198206, 0.12102177785518764]], np.zeros(6)]
    platform = np.c_[[[-0.27097251145070034, -0.30063157748977787], [-0.4151174768001616, 0.6299679167598822],
                      [-0.2019074063699452, 0.13888292198037822], [-0.2629200273469737, -0.02615697715949583],
                      [0.6277730301016071, -0.6478325345937245], [0.30076811507132883, -0.0566261254000775]],
                     np.zeros(6)]
    legs = np.array([1.3276531570227617, 1.7058065697483051, 1.7816854922907124, 1.4653369134755845,
                     0.8606591647215761, 1.3765502836595567])
    res = fk_all(base, platform, legs)
    assert res.n_finite == N_SOLUTIONS and res.n_at_infinity == 0 and res.complete
    assert np.nanmax(np.abs(res.position)) > 300          # m, the platform is ~1 m


@pytest.mark.slow
def test_the_numpy_engine_runs_the_same_kernel_code_uncompiled():
    # ~10 s: the tracker interpreted; the arithmetic is the compiled kernel's, so the same poses
    rng = np.random.default_rng(12)
    base, platform = random_design(rng, "general")
    legs = legs_of(base, platform, *random_pose(rng))
    a, b = fk_all(base, platform, legs, engine="numba"), fk_all(base, platform, legs, engine="numpy")
    assert (a.info["engine"], b.info["engine"]) == ("numba", "numpy")
    np.testing.assert_array_equal(a.is_real, b.is_real)
    np.testing.assert_allclose(a.real_quaternion, b.real_quaternion, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.real_position, b.real_position, rtol=0, atol=1e-12)


def test_an_unknown_engine_is_one_clear_error():
    with pytest.raises(ShrmError, match="engine"):
        fk_all(DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS, engine="fortran")
