"""The IK benchmark's harness (benchmarks/ik_sets.py, ik_lsq.py, ik_mink.py without mink): its arms, its
targets, its judge, and the least-squares baseline's Jacobian.  No timing (benchmarks/ik.py times)."""
import pathlib
import sys

import numpy as np
import pytest

from conftest import fd4
from independent_fk import legs_by_points
from shrm.conventions import rot_z
from shrm.modules.ups_ps_rps.conventions import platform_rotation

BENCH = pathlib.Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCH))
import ik_lsq  # noqa: E402
import ik_mink  # noqa: E402  (imports mink only when a MinkSolver is made)
import ik_sets  # noqa: E402


def hand_end_pose(poses, twist):
    """End pose (4, 4) of m_n1 in m_10 by a hand-built chain (Eq. 19: module i >= 2 turned
    Rz(twist (-1)**i); each module [R(beta, lambda), (0, 0, Z)]), no shrm FK."""
    T = np.eye(4)
    for k, (Z, b, lam) in enumerate(poses):
        Rz = np.eye(4)
        if k:
            Rz[:3, :3] = rot_z(twist * (-1.0) ** (k + 1))
        M = np.eye(4)
        M[:3, :3], M[2, 3] = platform_rotation(b, lam), Z
        T = T @ Rz @ M
    return T


@pytest.mark.parametrize("n", [1, 4, 6])
def test_bench_arm_cycles_the_paper_modules(n):
    arm, legs = ik_sets.bench_arm(n)
    assert arm.n == n and legs.shape == (n, 3)
    # examples/paper.toml: module 1 has L = 1.10 m, l = 0.9 m, legs (1.10, 1.30, 1.40) m
    assert (arm.modules[0].L, arm.modules[0].l) == (1.10, 0.9)
    np.testing.assert_array_equal(legs[0], [1.10, 1.30, 1.40])
    for k in range(4, n):
        assert arm.modules[k] == arm.modules[k - 4]
        np.testing.assert_array_equal(legs[k], legs[k - 4])
    tw = np.deg2rad(ik_sets.TWIST_DEG)
    np.testing.assert_allclose(arm.twist_angles, [0.0] + [tw * (-1.0) ** i for i in range(2, n + 1)])


def test_easy_targets_are_reached_by_their_legs():
    arm, nominal = ik_sets.bench_arm(6)
    ts = ik_sets.easy_targets(arm, nominal, 8, seed=3)
    assert ts.targets.shape == (8, 4, 4) and ts.legs.shape == ts.poses.shape == (8, 6, 3)
    spread = ts.legs / nominal - 1
    assert np.all(np.abs(spread) <= ik_sets.LEG_SPREAD) and np.ptp(spread) > ik_sets.LEG_SPREAD
    # independently of shrm's FK: the poses give the legs (hand-built joint centres), and the
    # targets are the hand-built chain of the poses
    L, l = ik_sets.arm_sizes(arm)
    for k in range(arm.n):
        np.testing.assert_allclose(legs_by_points(L[k], l[k], ts.poses[:, k]), ts.legs[:, k], rtol=0, atol=1e-12)
    for T, P in zip(ts.targets, ts.poses):
        np.testing.assert_allclose(hand_end_pose(P, np.deg2rad(ik_sets.TWIST_DEG)), T, rtol=0, atol=1e-12)
    # the judge: shrm's exact FK of the legs from the nominal poses reproduces the targets
    c = ik_sets.check_legs(arm, ts.legs, ts.targets, ik_sets.working_poses(arm, nominal))
    assert c.ok.all() and c.position_error.max() < 1e-12 and c.orientation_error.max() < 1e-12
    again = ik_sets.easy_targets(arm, nominal, 8, seed=3)
    np.testing.assert_array_equal(again.targets, ts.targets)
    assert not np.array_equal(ik_sets.easy_targets(arm, nominal, 8, seed=4).legs, ts.legs)


def test_check_legs_rejects_near_misses_and_nan():
    arm, nominal = ik_sets.bench_arm(4)
    ts = ik_sets.easy_targets(arm, nominal, 3, seed=0)
    P = ik_sets.working_poses(arm, nominal)
    legs = ts.legs.copy()
    legs[0, 2, 1] += 1e-9  # 1 nm on one leg: the end moves by about that, above 1e-10 m
    legs[1, 0, 0] = np.nan
    c = ik_sets.check_legs(arm, legs, ts.targets, P)
    assert c.ok.tolist() == [False, False, True]
    assert c.position_error[0] > ik_sets.POSITION_TOL and np.isnan(c.position_error[1])
    one = ik_sets.check_legs(arm, ts.legs[2], ts.targets[2], P)
    assert one.ok.shape == () and one.ok


def test_pose_errors_small_angles():
    T = np.eye(4)
    T[:3, :3] = rot_z(3e-12)
    T[:3, 3] = [0.0, 4e-11, 3e-11]
    dp, dr = ik_sets.pose_errors(T, np.eye(4))
    assert dp == pytest.approx(5e-11, rel=1e-12) and dr == pytest.approx(3e-12, rel=1e-9)


def test_lsq_jacobian_matches_finite_differences():
    arm, nominal = ik_sets.bench_arm(5)
    ts = ik_sets.easy_targets(arm, nominal, 1, seed=1)
    s = ik_lsq.LsqSolver(arm, nominal)
    s.start(ts.targets[0])
    x = ts.legs[0].ravel() * 0.99  # away from the target: a rotation error of some size
    J = s.jacobian(x)
    assert J.shape == (6, 15)

    def residual(h, k):
        e = np.zeros_like(x)
        e[k] = h
        return s.residual(x + e).copy()

    fd = np.stack([fd4(lambda h: residual(h, k), 1e-4) for k in range(15)], -1)
    np.testing.assert_allclose(J, fd, rtol=0, atol=1e-8 * np.abs(J).max())


def test_inverse_left_jacobian_inverts_the_left_jacobian():
    phi = np.array([0.3, -0.2, 0.5])
    th = np.linalg.norm(phi)
    S = ik_lsq.skew(phi)
    Jl = np.eye(3) + (1 - np.cos(th)) / th**2 * S + (th - np.sin(th)) / th**3 * (S @ S)
    np.testing.assert_allclose(ik_lsq.inverse_left_jacobian(phi) @ Jl, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(ik_lsq.inverse_left_jacobian(phi * 1e-6) @ np.eye(3),
                               np.eye(3) - 0.5 * S * 1e-6, atol=1e-13)


def test_lsq_solves_an_easy_target():
    arm, nominal = ik_sets.bench_arm(4)
    ts = ik_sets.easy_targets(arm, nominal, 2, seed=2)
    s = ik_lsq.LsqSolver(arm, nominal)
    legs = np.array([s.solve(T)[0] for T in ts.targets])
    lo, hi = s.bounds
    assert np.all((legs.reshape(2, -1) >= lo) & (legs.reshape(2, -1) <= hi))
    assert ik_sets.check_legs(arm, legs, ts.targets, ik_sets.working_poses(arm, nominal)).ok.all()


def test_mink_model_has_free_slides_and_the_closures():
    mujoco = pytest.importorskip("mujoco")  # the verify extra, which the tests install
    arm, nominal = ik_sets.bench_arm(3)
    m = ik_mink.arm_mjcf(arm, nominal, ik_sets.working_poses(arm, nominal))
    model = mujoco.MjModel.from_xml_string(ik_mink.free_slides_xml(m.xml, 3))
    assert model.neq == 9 and np.all(model.eq_type == mujoco.mjtEq.mjEQ_CONNECT)
    assert model.nv == 12 * 3
    with pytest.raises(RuntimeError, match="9 leg locks"):
        ik_mink.free_slides_xml(m.xml.replace('name="m1_lock1"', 'name="x"'), 3)
