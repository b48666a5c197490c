"""Paths (shrm.arm.path): line and circle targets, the time scaling under rate limits, leg rates
against the velocity Jacobian, the continuity checks, arm_path on the paper arm (the 1 000-sample
acceptance), and the CSV / JSON files.

Pinned numbers: the rate limit 0.5 m/s and strokes [0.6, 1.8] m are examples/paper_limits.toml's;
everything else is computed here (exact FK, module_fk_all's modes, scipy's rotations)."""
import dataclasses
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import shrm
from shrm.arm.ik import OK, arm_ik
from shrm.arm.path import (arm_path, circle_poses, end_twists, leg_path, line_poses, pose_matrix, rpy_rotation,
                           time_derivative, time_scaling)
from shrm.arm.path.continuity import branch_continuity
from shrm.arm.path.io import columns, module_names, read_path, write_path
from shrm.errors import ShrmError
from shrm.tolerances import PATH_RATE_TOL

from conftest import EXAMPLES

LIMITS = EXAMPLES / "paper_limits.toml"
RATE_MAX = 0.5  # m/s, examples/paper_limits.toml


@pytest.fixture(scope="module")
def sol():
    return shrm.solve_arm(shrm.load_config(LIMITS))


@pytest.fixture(scope="module")
def swept(sol):
    """A path swept in leg space (no IK): legs +8 % linearly, poses tracked by module_fk_track."""
    return _sweep(sol, 120)


def _sweep(sol, N, scale=1.08):
    s = np.linspace(0.0, 1.0, N)
    legs = sol.legs * (1 + s[:, None, None] * (scale - 1))
    poses = np.empty_like(legs)
    p = sol.poses
    for k in range(N):
        p = shrm.module_fk_track(_key(sol, "L"), _key(sol, "l"), legs[k], p).poses
        poses[k] = p
    return legs, poses


# --------------------------------------------------------------------------- targets
def test_line_positions_and_poses():
    a, b = np.array([0.1, 0.2, 3.0]), np.array([0.5, -0.2, 3.4])
    p = line_poses(a, b, 4)
    np.testing.assert_array_equal(p[0], a)
    np.testing.assert_allclose(p[-1], b, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.diff(p, axis=0), np.broadcast_to((b - a) / 4, (4, 3)), atol=1e-15)
    R0, R1 = rpy_rotation([0.1, -0.2, 0.3]), rpy_rotation([0.5, 0.4, -1.0])
    T = line_poses(pose_matrix(a, R0), pose_matrix(b, R1), 10)
    assert T.shape == (11, 4, 4)
    np.testing.assert_allclose(T[:, :3, 3], line_poses(a, b, 10), atol=1e-15)
    np.testing.assert_allclose(T[0, :3, :3], R0, atol=1e-15)
    np.testing.assert_allclose(T[-1, :3, :3], R1, atol=1e-14)
    # slerp: the rotation turns by equal angles about one axis (scipy's relative rotation vectors)
    steps = Rotation.from_matrix(np.swapaxes(T[:-1, :3, :3], -1, -2) @ T[1:, :3, :3]).as_rotvec()
    total = Rotation.from_matrix(R0.T @ R1).as_rotvec()
    np.testing.assert_allclose(steps, np.broadcast_to(total / 10, steps.shape), atol=1e-14)


def test_circle_lies_on_its_circle_and_closes():
    c, r, nrm = np.array([0.3, -0.1, 3.5]), 0.25, np.array([1.0, 2.0, 2.0])
    p = circle_poses(c, r, nrm, 12)
    n = nrm / 3.0
    assert p.shape == (13, 3)
    np.testing.assert_allclose(np.linalg.norm(p - c, axis=-1), r, rtol=1e-15)
    np.testing.assert_allclose((p - c) @ n, 0.0, atol=1e-15)
    np.testing.assert_array_equal(p[0], p[-1])
    # counter-clockwise about the normal: (p_k - c) x (p_k+1 - c) along +n, equal chords
    turn = np.cross(p[:-1] - c, p[1:] - c) @ n
    np.testing.assert_allclose(turn, r * r * np.sin(2 * np.pi / 12), rtol=1e-13)
    R = rpy_rotation([0.2, 0.1, 0.0])
    T = circle_poses(c, r, nrm, 12, rotation=R)
    np.testing.assert_array_equal(T[:, :3, 3], p)
    np.testing.assert_array_equal(T[:, :3, :3], np.broadcast_to(R, (13, 3, 3)))
    # the default plane's first point is c + r x (normal z)
    np.testing.assert_allclose(circle_poses(c, r, [0, 0, 5.0], 4)[0], c + [r, 0, 0], atol=1e-16)


def test_targets_batch_equals_loop():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(2, 3, 3)), rng.normal(size=(3, 3))
    np.testing.assert_array_equal(line_poses(a, b, 5), np.stack([line_poses(x, b, 5) for x in a]))
    c, r, nrm = rng.normal(size=(4, 3)), rng.uniform(0.1, 1, 4), rng.normal(size=(4, 3))
    R = rpy_rotation(rng.normal(size=(4, 3)))
    np.testing.assert_array_equal(circle_poses(c, r, nrm, 6, R),
                                  np.stack([circle_poses(c[k], r[k], nrm[k], 6, R[k]) for k in range(4)]))


def test_rpy_is_fixed_axes_xyz():
    rpy = np.array([[0.3, -0.4, 1.2], [-2.0, 0.5, 0.1]])
    np.testing.assert_allclose(rpy_rotation(rpy), Rotation.from_euler("xyz", rpy).as_matrix(), atol=1e-15)


@pytest.mark.parametrize("call, match", [
    (lambda: line_poses([0, 0, 0], [1, 1, 1], 0), "steps must be between 1"),
    (lambda: line_poses([0, 0, 0], [1, 1, 1], 2.0), "steps must be an integer"),
    (lambda: line_poses([0, 0, 0], np.eye(4), 3), "both be positions"),
    (lambda: line_poses([0, 0], [1, 1], 3), "position"),
    (lambda: line_poses([0, 0, np.nan], [1, 1, 1], 3), "finite"),
    (lambda: line_poses(np.diag([2.0, 1, 1, 1]), np.eye(4), 3), "rotation matrix"),
    (lambda: line_poses(np.eye(4) + np.eye(4)[3] * 0.5, np.eye(4), 3), "last row"),
    (lambda: circle_poses([0, 0, 0], 1.0, [0, 0, 0], 8), "non-zero"),
    (lambda: circle_poses([0, 0, 0], -1.0, [0, 0, 1], 8), "positive"),
    (lambda: circle_poses([0, 0, 0], 1.0, [0, 0, 1], 2), "between 3"),
    (lambda: circle_poses([0, 0, 0], 1.0, [0, 0, 1], 8, rotation=np.ones((3, 3))), "rotation matrix"),
    (lambda: circle_poses(np.zeros((2, 3)), np.ones(3), [0, 0, 1], 8), "broadcast"),
])
def test_bad_targets_are_one_clear_error(call, match):
    with pytest.raises(ShrmError, match=match):
        call()


# --------------------------------------------------------------------------- timing
def test_fastest_timing_puts_one_leg_of_every_segment_at_its_limit(swept):
    legs = swept[0]
    lim = np.full(legs.shape[1:], RATE_MAX)
    lim[1, 2] = 0.2  # one slower leg
    t = time_scaling(legs, lim)
    seg = np.abs(np.diff(legs, axis=0)) / np.diff(t)[:, None, None] / lim
    np.testing.assert_allclose(seg.max((-1, -2)), 1.0, rtol=1e-12)
    assert t[0] == 0 and np.all(np.diff(t) > 0)
    t2 = time_scaling(legs, lim, duration=3 * t[-1])
    np.testing.assert_allclose(t2, 3 * t, rtol=1e-13)
    np.testing.assert_allclose(time_scaling(legs, None, 2.0), np.linspace(0, 2, len(legs)), rtol=0, atol=0)
    np.testing.assert_array_equal(time_scaling(legs, None), np.linspace(0, 1, len(legs)))
    still = np.concatenate([legs[:1], legs[:1], legs[1:3]])  # a segment where nothing moves
    ts = time_scaling(still, lim)
    assert ts[1] == 0.0 and ts[2] > 0
    assert np.all(time_derivative(ts, still)[:1] == 0)


def test_time_derivative_is_exact_on_parabolas():
    t = np.cumsum(np.r_[0.0, np.random.default_rng(1).uniform(0.1, 1.0, 9)])
    x = np.stack([3 * t ** 2 - t + 2, -t ** 2], -1)
    d = time_derivative(t, x)
    np.testing.assert_allclose(d[1:-1], np.stack([6 * t - 1, -2 * t], -1)[1:-1], rtol=1e-12, atol=1e-12)


def test_leg_rates_drive_the_end_as_the_velocity_jacobian_says(sol):
    # the end twist of arm_velocity_modules(poses, rates) is the time derivative of the path's
    # end pose (the same finite-difference weights): their gap falls as the samples get denser,
    # second order at the inner samples, first order at the two ends (one-sided slopes)
    inner, ends = [], []
    for N in (60, 120, 240):
        p = leg_path(sol.arm, *_sweep(sol, N))
        tw = shrm.arm_velocity_modules(sol.arm, p.poses, p.rates).end_twist
        gap = np.abs(tw - end_twists(p.times, p.end_pose)).max(-1) / np.abs(tw).max()
        inner.append(gap[1:-1].max())
        ends.append(gap[[0, -1]].max())
    print("relative end-twist gap at N = 60, 120, 240: inner", inner, "ends", ends)
    assert inner[-1] < 1e-6 and ends[-1] < 2e-4
    assert inner[1] < 0.3 * inner[0] and inner[2] < 0.3 * inner[1]  # ratio ~ 1/4
    assert ends[1] < 0.6 * ends[0] and ends[2] < 0.6 * ends[1]  # ratio ~ 1/2


# --------------------------------------------------------------------------- continuity
def test_a_swept_path_is_continuous_and_within_its_rates(sol, swept):
    p = leg_path(sol.arm, *swept)
    assert p.ok and p.continuous.all() and p.branch_ok.all() and p.rate_ok.all()
    assert np.nanmax(p.rate_ratio) <= 1 + PATH_RATE_TOL
    assert p.rate_limits.shape == (4, 3) and np.all(p.rate_limits == RATE_MAX)


def test_a_module_on_another_branch_is_flagged(sol, swept):
    legs, poses = swept
    k, i = 57, 2
    modes, _ = shrm.module_fk_all(_key(sol, "L")[i], _key(sol, "l")[i], legs[k, i]).modes()
    other = modes[np.argmax(np.abs(modes - poses[k, i]).max(-1))]  # the mode farthest from the path's
    bad = poses.copy()
    bad[k, i] = other
    ok, dist = branch_continuity(sol.arm, legs, bad)
    assert not ok[k, i] and not ok[k + 1, i]  # into and out of the swapped sample
    assert ok.sum() == ok.size - 2 and dist[k, i] > 1e-3


def test_a_leg_faster_than_its_limit_is_flagged(sol, swept):
    legs, poses = swept
    fast = leg_path(sol.arm, legs, poses, duration=0.5 * leg_path(sol.arm, legs, poses).duration)
    assert not fast.rate_ok[1:].any() and fast.rate_ok[0] and not fast.ok
    np.testing.assert_allclose(np.nanmax(fast.rate_ratio), 2.0, rtol=1e-9)
    jump = legs.copy()
    jump[60:] += 0.01  # a 1 cm step of every leg between samples 59 and 60, then back to rate
    p = leg_path(sol.arm, jump, _track(sol, jump, poses[0]))
    assert p.rate_ok.all()  # the fastest timing gives the jump its time ...
    dt = np.diff(p.times)
    assert dt[59] == pytest.approx(np.abs(jump[60] - jump[59]).max() / RATE_MAX, rel=1e-12)
    assert dt[59] > 10 * np.median(dt)  # ... a long segment, reported by its times


def _track(sol, legs, p):
    out = np.empty_like(legs)
    for k in range(len(legs)):
        p = shrm.module_fk_track(_key(sol, "L"), _key(sol, "l"), legs[k], p).poses
        out[k] = p
    return out


# --------------------------------------------------------------------------- arm_path
def _line(sol, N, d=(0.2, -0.1, -0.1)):
    T0 = sol.frames.platform2world[-1]
    return line_poses(T0, pose_matrix(T0[:3, 3] + d, T0[:3, :3]), N - 1)


def _circle(sol, N, r=0.1):
    T0 = sol.frames.platform2world[-1]
    return circle_poses(T0[:3, 3] - [r, 0, 0], r, [0, 0, 1], N - 1, rotation=T0[:3, :3])


def test_each_sample_is_solved_from_the_one_before(sol):
    tg = _line(sol, 30)
    p = arm_path(sol.arm, tg)
    assert p.ok and p.n_samples == 30 and p.targets.shape == (30, 4, 4)
    k = 17
    r = arm_ik(sol.arm, tg[k], p.legs[k - 1], start_poses=p.poses[k - 1])
    np.testing.assert_array_equal(r.legs, p.legs[k])
    np.testing.assert_array_equal(r.poses, p.poses[k])
    first = arm_ik(sol.arm, tg[0], sol.arm.legs)
    np.testing.assert_array_equal(first.legs, p.legs[0])
    # the legs reproduce the end pose through the modules' FK
    ends = shrm.arm_fk_modules(sol.arm, p.poses).platform2world[:, -1]
    np.testing.assert_allclose(ends, tg, atol=1e-9)
    tw = shrm.arm_velocity_modules(sol.arm, p.poses, p.rates).end_twist
    fd = end_twists(p.times, p.end_pose)
    assert np.abs(tw - fd).max() < 0.02 * np.abs(tw).max()


def test_position_targets_and_no_rate_limits(sol):
    arm = dataclasses.replace(sol.arm, rate_limits=None)
    tg = _line(sol, 20)[:, :3, 3]
    p = arm_path(arm, tg, duration=2.0)
    assert p.ok and p.rate_limits is None and np.all(np.isnan(p.rate_ratio))
    np.testing.assert_array_equal(p.times, np.linspace(0, 2.0, 20))
    assert np.all(p.orientation_error == 0)


def test_an_unreachable_sample_is_reported_and_the_path_goes_on(sol):
    tg = _line(sol, 6)[:, :3, 3]
    tg[3] = [40.0, 0.0, 0.0]
    p = arm_path(sol.arm, tg)
    assert p.status[3] != OK and p.position_error[3] > 1.0  # (arm_ik: max_iter or unreachable)
    assert np.all(p.status[:3] == OK) and not p.ok
    assert "ok" in p.status_counts() and sum(p.status_counts().values()) == 6


def test_arm_path_rejects_unknown_keywords_and_bad_targets(sol):
    with pytest.raises(TypeError):
        arm_path(sol.arm, _line(sol, 3), tol=1e-9)
    with pytest.raises(ShrmError, match=r"shape \(N, 3\) or \(N, 4, 4\)"):
        arm_path(sol.arm, np.zeros((2, 2, 3)))
    with pytest.raises(ShrmError, match="legs and poses"):
        leg_path(sol.arm, np.ones((3, 4, 3)), np.ones((2, 4, 3)))


def test_paper_arm_acceptance_1000_samples(sol):
    """The paper arm (examples/paper_limits.toml): a 0.24 m line and a circle of radius 0.1 m at
    the nominal end rotation, 1 000 samples each: every sample solved, continuous, every leg
    rate within 0.5 m/s, the fastest leg at it."""
    for name, tg in (("line", _line(sol, 1000)), ("circle", _circle(sol, 1000))):
        p = arm_path(sol.arm, tg)
        ratio = np.nanmax(p.rate_ratio)
        print(f"{name}: {p.status_counts()}, {p.duration:.4f} s, max rate / limit {ratio:.12f}, "
              f"continuous {int(p.continuous.sum())}/{p.n_samples}, errors {p.position_error.max():.2e} m "
              f"{p.orientation_error.max():.2e} rad")
        assert p.n_samples == 1000 and np.all(p.status == OK) and p.ok
        assert p.branch_ok.all() and p.rate_ok.all()
        assert ratio <= 1 + PATH_RATE_TOL and ratio > 1 - 1e-9
        assert np.abs(p.rates).max() <= RATE_MAX * (1 + PATH_RATE_TOL)
        assert p.position_error.max() < 1e-9 and p.orientation_error.max() < 1e-9
        lo, hi = sol.arm.leg_bounds[..., 0], sol.arm.leg_bounds[..., 1]
        assert np.all((p.legs >= lo) & (p.legs <= hi))


# --------------------------------------------------------------------------- files
@pytest.mark.parametrize("suffix", [".csv", ".json"])
def test_files_round_trip(sol, tmp_path, suffix):
    p = arm_path(sol.arm, _circle(sol, 25))
    f = write_path(tmp_path / f"p{suffix}", p)
    q = read_path(f)
    for name in ("legs", "poses", "rates", "times", "status", "position_error", "orientation_error", "iterations",
                 "at_limit", "singular_module", "branch_ok", "rate_ok", "rate_limits"):
        np.testing.assert_array_equal(getattr(q, name), getattr(p, name), err_msg=name)
    np.testing.assert_allclose(q.end_pose, p.end_pose, atol=1e-15)
    np.testing.assert_allclose(q.targets, p.targets, atol=1e-15)
    assert q.engine == p.engine and q.ok == p.ok


def test_csv_columns_carry_units(sol, tmp_path):
    p = leg_path(sol.arm, *_sweep(sol, 5))
    text = (write_path(tmp_path / "p.csv", p)).read_text()
    head = [ln for ln in text.splitlines() if not ln.startswith("#")][0].split(",")
    assert head == columns(4, 3, True, module_names(sol.arm.modules))
    assert head[:3] == ["sample", "t_s", "status"]
    for c in ("x_m", "m1_r1_m", "m1_r1_rate_mps", "m4_lambda_rad", "m2_Z_m", "target_qw", "orientation_error_rad"):
        assert c in head
    assert json.loads(text.splitlines()[5].split(":", 1)[1]) == [[RATE_MAX] * 3] * 4  # rate_limits_mps


@pytest.mark.parametrize("edit, match", [
    (lambda t: t.replace('"shrm path 1"', '"other"'), "not a path file"),
    (lambda t: t.replace(",m1_r2_m,", ",m1_rX_m,"), "unexpected columns"),
    (lambda t: t.replace(",ok,", ",fine,", 1), "unknown status 'fine'"),
    (lambda t: t[:t.rindex("\n", 0, len(t) - 1)] + "\n1,2,3\n", "fields"),
    (lambda t: t.replace(",ok,0.", ",ok,zz", 1), "not a number"),
])
def test_bad_csv_is_one_clear_error(sol, tmp_path, edit, match):
    f = write_path(tmp_path / "p.csv", leg_path(sol.arm, *_sweep(sol, 4)))
    f.write_text(edit(f.read_text()))
    with pytest.raises(ShrmError, match=match):
        read_path(f)


def test_bad_path_files_are_one_clear_error(tmp_path):
    with pytest.raises(ShrmError, match="no such file"):
        read_path(tmp_path / "none.csv")
    with pytest.raises(ShrmError, match=".csv or .json"):
        read_path(tmp_path / "p.txt")
    (tmp_path / "p.json").write_text("[1, 2")
    with pytest.raises(ShrmError, match="not JSON"):
        read_path(tmp_path / "p.json")


def _key(sol, key):
    """The 2-UPS/PS+RPS parameter ``key`` ("L" or "l", m) of each module of a solved arm, (n,)."""
    return np.array([m.params[key] for m in sol.config.modules])
