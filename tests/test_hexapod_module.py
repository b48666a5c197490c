"""The 6-UPS hexapod type (shrm.modules.hexapod): IK and tracking round trips, the Jacobian and
the pose-rate map against central differences, the springs against the Hessian of their
potential, the compiled tracking against numpy, the modes through a stand-in solver."""
import sys
import types

import numpy as np
import pytest

from hexapod_fixtures import assembler, dietmaier, random_poses, standin_solver
from shrm.engine import numba_available
from shrm.errors import ShrmError
from shrm.modules.base import ModuleType
from shrm.modules.hexapod import geometry
from shrm.modules.hexapod.jacobian import leg_jacobian, left_jacobian
from shrm.modules.hexapod.module import Hexapod
from shrm.modules.hexapod.springs import twist_stiffness
from shrm.numerics.quaternion import matrix_quaternion

#: rounding of O(1) m poses after Newton (m, rad): a few ulps of the Jacobian's condition
ROUND_TRIP_TOL = 1e-12
#: central differences of step H (m, rad) are exact to O(H^2) ~ 1e-10 on O(1) curvatures
H = 1e-5
FD_TOL = 1e-8
needs_numba = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') is not installed")
ENGINES = ["numpy", pytest.param("numba", marks=needs_numba)]
DESIGNS = {"assembler": (assembler, 0.27), "dietmaier": (dietmaier, None)}


def _design(name, rng, n=20):
    """A module and n poses near a pose of it (Dietmaier: near the pose of the identity at z = 0.8 m)."""
    make, h = DESIGNS[name]
    m = make()
    return m, random_poses(rng, n, 0.8 if h is None else h, tilt=0.25, shift=0.03)


def test_the_type_is_a_module_type_with_six_legs():
    m = assembler()
    assert isinstance(m, ModuleType) and m.dof == 6 and len(m.leg_names) == len(m.pose_names) == 6
    assert m.max_modes == 40 and m.spring_names == m.leg_names == ("u1", "u2", "u3", "u4", "u5", "u6")


@pytest.mark.parametrize("name", DESIGNS)
@pytest.mark.parametrize("engine", ENGINES)
def test_track_from_a_nearby_start_returns_the_pose_of_the_legs(name, engine, rng):
    m, x = _design(name, rng)
    res = m.fk_track(m.ik(x), x + rng.uniform(-0.01, 0.01, x.shape), engine=engine)
    assert res.converged.all()
    assert np.abs(res.poses - x).max() < ROUND_TRIP_TOL
    assert np.abs(m.ik(res.poses) - m.ik(x)).max() < ROUND_TRIP_TOL


@needs_numba
@pytest.mark.parametrize("name", DESIGNS)
def test_compiled_tracking_takes_the_numpy_steps(name, rng):
    m, x = _design(name, rng, 50)
    start, legs = x + rng.uniform(-0.02, 0.02, x.shape), m.ik(x)
    a, b = (m.fk_track(legs, start, engine=e) for e in ("numpy", "numba"))
    assert np.array_equal(a.iterations, b.iterations) and np.array_equal(a.converged, b.converged)
    # both stop at rounding: poses agree to eps over the pose's sigma_min (its conditioning)
    assert (np.abs(a.poses - b.poses).max(-1) < 1e-14 / a.sigma_min).all()
    assert np.abs(a.sigma_min - b.sigma_min).max() < 1e-13
    assert np.abs(a.residual - b.residual).max() < 1e-15


@pytest.mark.parametrize("engine", ENGINES)
def test_a_stacked_instance_tracks_each_module_as_alone(engine, rng):
    mods = [assembler(), dietmaier(), Hexapod(base=2 * dietmaier().base, platform=2 * dietmaier().platform)]
    stacked = Hexapod.stack(mods)
    x = np.stack([random_poses(rng, 4, h, tilt=0.2, shift=0.02) for h in (0.27, 0.8, 1.6)], 1)  # (4, 3, 6)
    x[:, 2, :3] *= 1.0
    legs = stacked.ik(x)
    start = x + 0.005
    both = stacked.fk_track(legs, start, engine=engine)
    for k, m in enumerate(mods):
        one = m.fk_track(legs[:, k], start[:, k], engine=engine)
        assert np.array_equal(both.poses[:, k], one.poses) and np.array_equal(both.converged[:, k], one.converged)


def test_track_flags_a_start_that_is_not_finite_and_a_jump():
    m = assembler()
    x = np.array([0.0, 0.0, 0.27, 0.0, 0.0, 0.0])
    bad = m.fk_track(m.ik(x), np.full(6, np.nan), engine="numpy")
    assert not bad.converged and np.isnan(bad.poses).all()
    far = m.fk_track(m.ik(x), x + [0, 0, 0.1, 0.3, 0, 0], max_step=0.05, engine="numpy")
    assert not far.converged and np.abs(far.poses - x).max() < ROUND_TRIP_TOL


@pytest.mark.parametrize("name", DESIGNS)
def test_twist_jacobian_is_the_legs_rate_under_a_small_displacement(name, rng):
    # r_j(exp(h [w]) R, p + h v) by central differences against J [v; w]
    m, x = _design(name, rng, 5)
    for pose in x:
        R, p = geometry.rotation(pose), pose[:3]
        J = m.jacobian(pose)
        for col in np.eye(6):
            def legs_at(h):
                Rh = geometry.quaternion_matrix(geometry.quaternion(h * col[3:])) @ R
                return np.linalg.norm(np.einsum("ab,jb->ja", Rh, m.platform) + p + h * col[:3] - m.base, axis=-1)
            fd = (legs_at(H) - legs_at(-H)) / (2 * H)
            assert np.abs(fd - J @ col).max() < FD_TOL


@pytest.mark.parametrize("name", DESIGNS)
def test_leg_jacobian_is_the_derivative_of_ik_in_the_pose_chart(name, rng):
    m, x = _design(name, rng, 5)
    for pose in x:
        fd = np.stack([(m.ik(pose + H * e) - m.ik(pose - H * e)) / (2 * H) for e in np.eye(6)], -1)
        assert np.abs(fd - leg_jacobian(m.base, m.platform, pose)).max() < FD_TOL


@pytest.mark.parametrize("t", [0.0, 3e-5, 0.4, 2.5, 3.1])
def test_left_jacobian_maps_rotation_vector_rates_to_the_angular_velocity(t, rng):
    # omega = vee(R' R^T) by central differences of R(rho)
    axis = rng.normal(size=3)
    rho = t * axis / np.linalg.norm(axis)
    R = geometry.rotation(np.r_[0, 0, 0, rho])
    for e in np.eye(3):
        dR = (geometry.rotation(np.r_[0, 0, 0, rho + H * e]) - geometry.rotation(np.r_[0, 0, 0, rho - H * e])) / (2 * H)
        W = dR @ R.T
        assert np.abs(np.array([W[2, 1], W[0, 2], W[1, 0]]) - left_jacobian(rho) @ e).max() < FD_TOL


def test_quaternion_and_rotation_vector_are_inverse_and_match_the_matrix(rng):
    rho = rng.normal(size=(200, 3))
    rho *= rng.uniform(0, np.pi, (200, 1)) / np.linalg.norm(rho, axis=-1, keepdims=True)
    rho[:3] = [[0, 0, 0], [1e-9, 0, 0], [0, 2e-5, 1e-5]]
    q = geometry.quaternion(rho)
    assert np.abs(geometry.rotation_vector(q) - rho).max() < 1e-14
    poses = np.concatenate([np.zeros((200, 3)), rho], -1)
    qm = matrix_quaternion(geometry.rotation(poses))
    qm *= np.sign((qm * q).sum(-1))[:, None]
    assert np.abs(assembler().rotation_quaternion(poses) - qm).max() < 1e-14


def test_pose_distance_measures_the_rotation_not_its_vector():
    m = assembler()
    rho = np.array([0.0, 0.0, np.pi - 0.1])
    same = rho - 2 * np.pi * rho / np.linalg.norm(rho)          # the same rotation, |rho| = pi + 0.1
    a, b = np.r_[0, 0, 0.27, rho], np.r_[0, 0, 0.27, same]
    assert np.array_equal(m.ik(a).round(14), m.ik(b).round(14))
    assert m.pose_distance(a, b) < 1e-14
    c = np.r_[0.02, 0, 0.27, rho]
    assert abs(m.pose_distance(a, c) - 0.02 / m.size) < 1e-14
    d = np.r_[0, 0, 0.27, 0, 0, np.pi - 0.1 + 1e-3]
    assert abs(m.pose_distance(a, d) - 1e-3) < 1e-12


def test_transform_places_the_platform_joints_at_the_legs(rng):
    m, x = _design("dietmaier", rng, 10)
    T = m.transform(x)
    B = np.einsum("nab,jb->nja", T[:, :3, :3], m.platform) + T[:, None, :3, 3]
    assert np.abs(np.linalg.norm(B - m.base, axis=-1) - m.ik(x)).max() < 1e-15


def test_springs_are_the_hessian_of_the_legs_potential(rng):
    # U(d) = 1/2 sum_j k_j (r_j(d) - r_j)^2 over small displacements d = [dp; dtheta] (m_i0):
    # its Hessian by central differences of U is J^T diag(k) J at the equilibrium
    m, x = _design("dietmaier", rng, 3)
    E, S = 2.11e11, 0.0013
    for pose in x:
        legs = m.ik(pose)
        k = m.spring_stiffness(legs, pose, {"E": E, "S": S})
        assert np.allclose(k, E * S / legs, rtol=1e-15)
        R, p = geometry.rotation(pose), pose[:3]

        def U(d):
            Rd = geometry.quaternion_matrix(geometry.quaternion(d[3:])) @ R
            r = np.linalg.norm(np.einsum("ab,jb->ja", Rd, m.platform) + p + d[:3] - m.base, axis=-1)
            return 0.5 * np.sum(k * (r - legs) ** 2)
        h, eye = 1e-4, np.eye(6)
        hess = np.array([[(U(h * (a + b)) - U(h * (a - b)) - U(h * (b - a)) + U(-h * (a + b))) / (4 * h * h)
                          for b in eye] for a in eye])
        K = twist_stiffness(m.base, m.platform, pose, legs, E, S)
        assert np.abs(hess - K).max() < 1e-5 * np.abs(K).max()


def test_home_pose_is_parallel_at_the_legs_mean_square():
    m = assembler()
    legs = np.full(6, 0.30)
    x0 = m.home_pose(legs)
    assert np.array_equal(x0[[0, 1, 3, 4, 5]], np.zeros(5))
    assert np.abs(m.ik(x0) - legs).max() < 1e-15            # semi-regular: equal legs at the home pose
    with pytest.raises(ShrmError, match="home pose does not exist"):
        m.home_pose(np.full(6, 0.05))


def test_continuation_from_home_reaches_the_legs_on_the_upper_mode():
    m = assembler()
    legs = np.array([0.30, 0.31, 0.32, 0.31, 0.30, 0.29])
    p, failed = m.continuation(legs)
    assert not failed and p[2] > 0 and np.abs(m.ik(p) - legs).max() < 1e-12
    both = Hexapod.stack([m, dietmaier()])                   # home_modes goes module by module
    r = np.stack([legs, dietmaier().ik(np.array([0.01, 0.0, 0.8, 0.05, 0.0, 0.02]))])
    poses, home, followed = both.home_modes(r)
    assert home.all() and followed.all() and np.abs(poses[0] - p).max() < 1e-14
    assert np.abs(both.ik(poses) - r).max() < 1e-12


def test_sigma_min_is_small_near_a_singular_design():
    # equal hexagons not turned: parallel vertical legs, the turn about z is free
    base = geometry.semi_regular(0.2, 12.0)
    m = Hexapod(base=base, platform=base)
    assert m.sigma_min(np.array([0, 0, 0.3, 0, 0, 0])) < 1e-12
    assert assembler().sigma_min(np.array([0, 0, 0.27, 0, 0, 0])) > 0.1


def test_legs_layout_and_beams_describe_six_ups_legs():
    m = assembler()
    lay = m.legs_layout()
    assert [g.name for g in lay] == list(m.leg_names) and all(g.joints == "UPS" and g.actuated for g in lay)
    assert np.array_equal(np.stack([g.base for g in lay]), m.base)
    assert np.array_equal(np.stack([g.platform for g in lay]), m.platform)
    # a U joint's base-fixed axis is horizontal (the MJCF's second hinge is axis x z)
    for mod in (m, dietmaier()):
        t = np.stack([g.axis for g in mod.legs_layout()])
        assert np.allclose(np.linalg.norm(t, axis=-1), 1.0, atol=1e-15) and np.all(t[:, 2] == 0)
    beams = m.leg_beams({"E": 2e11, "S": 1e-3, "EI": 2e4, "G": 8e10})
    assert len(beams) == 6 and all(b.A == 1e-3 and b.springs == () for b in beams)


def test_fk_all_reports_the_solver_s_real_modes_as_poses(monkeypatch):
    m = assembler()
    legs = np.array([0.30, 0.31, 0.32, 0.31, 0.30, 0.29])
    up, _ = m.continuation(legs)
    down = up * [1, 1, -1, -1, -1, 1]                            # its mirror image in the base plane
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", standin_solver(np.stack([up, down])))
    res = m.fk_all(legs)
    assert res.poses.shape == (40, 6) and res.count == 2 and res.count_certain and res.engine == "stand-in"
    assert np.nanmax(res.residual) < 1e-13
    modes, _ = res.modes()
    assert modes[0, 2] < 0 < modes[1, 2]
    k, mode = m.choose_mode(modes, how="continuation", pose=up)
    assert k == 1 and m.pose_distance(mode, up) < 1e-12


def test_fk_all_without_the_solver_is_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", None)
    with pytest.raises(ShrmError, match="all-solutions solver shrm.modules.hexapod.fk is missing"):
        assembler().fk_all(np.full(6, 0.3))


@pytest.mark.parametrize("bad, match", [
    (lambda b: b[[0, 0, 1, 2, 3, 4]], "joints 1 and 2 coincide"),
    (lambda b: np.outer(np.linspace(0, 1, 6), [1.0, 2.0, 0.0]), "lie on one line"),
    (lambda b: b[:5], r"must have shape \(\.\.\., 6, 3\)"),
])
def test_a_bad_design_is_one_line_naming_the_type(bad, match):
    with pytest.raises(ShrmError, match="^6-UPS: .*" + match) as e:
        Hexapod(base=bad(geometry.semi_regular(0.2, 12.0)), platform=geometry.semi_regular(0.15, 12.0, platform=True))
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("engine", ENGINES)
def test_sing_tol_zero_skips_sigma_min_but_not_the_jump_test(engine, rng):
    m, x = _design("assembler", rng, 10)
    full = m.fk_track(m.ik(x), x + 0.005, engine=engine)
    fast = m.fk_track(m.ik(x), x + 0.005, sing_tol=0.0, engine=engine)
    assert np.isnan(fast.sigma_min).all() and np.array_equal(fast.poses, full.poses) and fast.converged.all()
    far = m.fk_track(m.ik(x), x + [0, 0, 0.02, 0, 0, 0], sing_tol=0.0, max_step=0.05, engine=engine)
    assert not far.converged.any()                      # moved 0.02 m / 0.2 m = 0.1 > 0.05


def test_fk_all_keeps_the_modes_within_tol(monkeypatch):
    m = assembler()
    legs = np.array([0.30, 0.31, 0.32, 0.31, 0.30, 0.29])
    up, _ = m.continuation(legs)
    off = up + [0, 0, 1e-6, 0, 0, 0]                           # a "mode" 1e-6 m off the legs
    solver = standin_solver(np.stack([up, off]))
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", types.SimpleNamespace(
        fk_all=lambda b, p, r, **kw: _no_polish(solver.fk_all(b, p, r), off)))
    assert m.fk_all(legs).count == 1 and m.fk_all(legs, tol=1e-5).count == 2
    with pytest.raises(ShrmError, match="engine"):
        m.fk_all(legs, engine="fortran")


def _no_polish(sol, pose):
    """The stand-in's result with slot 1 set to ``pose`` as given (not polished by Newton)."""
    sol.real_position[1], sol.real_quaternion[1], sol.is_real[1] = pose[:3], geometry.quaternion(pose[3:]), True
    return sol


@needs_numba
def test_the_compiled_follow_takes_the_default_continuation_s_steps_bit_for_bit():
    """Hexapod.follow under numba (one compiled call) against ModuleType.follow (64 calls of
    fk_track): the same poses and flags, bit for bit, on a stack of two designs (legs +/-40 % about
    the nominal ones, so that some paths meet a singularity or a jump) and with a start broadcast
    over the batch; the numpy engine is the default itself."""
    stack = Hexapod.stack([assembler(), dietmaier()])
    rng = np.random.default_rng(11)
    x0 = np.array([[0.0, 0.0, 0.27, 0.0, 0.0, 0.0], [0.0, 0.0, 0.8, 0.0, 0.0, 0.0]])
    r0 = np.asarray(stack.ik(x0), float)
    r1 = r0[None] * rng.uniform(0.6, 1.4, (60, 2, 6))
    got = stack.follow(r0, r1, x0, engine="numba")
    want = ModuleType.follow(stack, r0, r1, x0, engine="numba")
    assert got[0].shape == want[0].shape == (60, 2, 6) and got[1].shape == (60, 2)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])
    assert 0 < want[1].sum() < want[1].size  # (both outcomes occur)
    with pytest.raises(ShrmError, match="legs must be positive"):
        stack.follow(r0, -r1, x0, engine="numba")


@pytest.mark.parametrize("change, match", [
    ({1: ("base = {radius = 0.20, half_angle_deg = 12.0}", "base = {radius = 1e300, half_angle_deg = 12.0}")},
     r"modules\[2\]: base joint coordinates must be at most 2.04e\+90 m"),
    ({3: ("legs = [0.29, 0.30, 0.30, 0.31, 0.32, 0.31]", "legs = [0.29, 0.30, 0.30, 1e300, 0.32, 0.31]")},
     r"modules\[4\]\.legs: .* out of proportion: every leg must lie within 1e-06 \.\. 1e\+06 times it"),
    ({0: ("legs = [0.30, 0.31, 0.32, 0.31, 0.30, 0.29]", "legs = [0.30, 0.31, 0.32, 0.31, 0.30, 1e-9]")},
     r"modules\[1\]\.legs: .* out of proportion"),
])
def test_hexapods_out_of_scale_are_one_line_without_overflow_warnings(tmp_path, change, match):
    """Joints or legs far out of the type's range (squared lengths overflow past ~1e154 m) are
    refused by the config reader in one line, with no numpy overflow warning on the way (a base
    of radius 1e300 m was reported as "base joints 1 and 1 coincide")."""
    import warnings
    from pathlib import Path

    import shrm

    text = (Path(__file__).resolve().parents[1] / "examples" / "hexapods.toml").read_text()
    parts = text.split("[[modules]]")
    for k, (old, new) in change.items():
        assert old in parts[k + 1]
        parts[k + 1] = parts[k + 1].replace(old, new)
    path = tmp_path / "arm.toml"
    path.write_text("[[modules]]".join(parts))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ShrmError, match=match) as e:
            shrm.load_config(str(path))
    assert "\n" not in str(e.value)


def test_a_pose_hint_too_far_to_measure_is_one_line(tmp_path):
    """A pose hint whose distance from every mode overflows (z = 1e300 m) picked mode 0 with a numpy
    overflow warning; it is one line naming the module."""
    import warnings
    from pathlib import Path

    import shrm

    text = (Path(__file__).resolve().parents[1] / "examples" / "hexapods.toml").read_text()
    old = "legs = [0.30, 0.31, 0.32, 0.31, 0.30, 0.29]"
    assert text.count(old) == 1
    path = tmp_path / "arm.toml"
    path.write_text(text.replace(old, old + "\npose_hint = [0.0, 0.0, 1e300, 0.0, 0.0, 0.0]"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ShrmError, match=r"module 1: pose_hint .* too far from every assembly mode") as e:
            shrm.solve_arm(shrm.load_config(str(path)))
    assert "\n" not in str(e.value)
