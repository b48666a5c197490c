"""3-RPS module: the pose chart, IK and FK round trips, Jacobians, springs, tracking."""
import numpy as np
import pytest

from shrm.errors import ShrmError
from shrm.modules import MODULE_TYPES, module_type
from shrm.modules.rps3 import geometry
from shrm.modules.rps3.fk_all import fk_all
from shrm.modules.rps3.module import Rps3
from shrm.modules.rps3.pose import canonical


def random_poses(rng, n, tilt_deg=50.0):
    """Modules L in [0.3, 2] m, l in [0.2, 1.2] L, and upright poses Z in [0.3, 2] L, tilts up to tilt_deg."""
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    t = np.deg2rad(tilt_deg)
    return L, l, np.stack([L * rng.uniform(0.3, 2.0, n), rng.uniform(-t, t, n), rng.uniform(-t, t, n)], -1)


def _rates_fd(l, poses, h=1e-6):
    """The twist (..., 6, 3) per unit pose rate by central differences of geometry.frame."""
    out = np.zeros(poses.shape[:-1] + (6, 3))
    R0 = geometry.frame(l, poses)[1]
    for k in range(3):
        d = np.zeros(3)
        d[k] = h
        (p1, R1), (p0, R0m) = geometry.frame(l, poses + d), geometry.frame(l, poses - d)
        out[..., :3, k] = (p1 - p0) / (2 * h)
        Om = (R1 - R0m) / (2 * h) @ np.swapaxes(R0, -1, -2)
        out[..., 3:, k] = np.stack([Om[..., 2, 1], Om[..., 0, 2], Om[..., 1, 0]], -1)
    return out


def test_registered_and_complete():
    T = module_type("3-RPS")
    assert T is Rps3 and MODULE_TYPES["3-RPS"] is Rps3
    m = T.from_table({"L": 1.0, "l": 0.5}, "modules[1]")
    assert m.to_table() == {"L": 1.0, "l": 0.5} and m.max_modes == 16
    assert len(m.spring_names) == len(m.spring_labels) == 6 and m.leg_names == ("r1", "r2", "r3")
    with pytest.raises(ShrmError, match="missing key 'l'"):
        T.from_table({"L": 1.0}, "modules[1]")


def test_joints_stay_in_their_leg_planes_and_rotation_is_admissible(rng):
    L, l, P = random_poses(rng, 500)
    for ls in (l, -l):
        B = geometry.platform_joints(ls, P)
        assert np.abs(np.einsum("...ja,ja->...j", B, geometry.W)).max() < 1e-14
    R = geometry.rotation(P)
    assert np.abs(R[..., 0, 1] - R[..., 1, 0]).max() < 1e-15       # q0 q3 = 0 (upright: q3 = 0)
    assert np.abs(np.linalg.det(R) - 1).max() < 1e-14
    T = geometry.transform(l, P)
    Bh = T[:, None, :3, :3] @ (l[:, None, None] * geometry.U)[..., None] + T[:, None, :3, 3:]
    assert np.abs(Bh[..., 0] - geometry.platform_joints(l, P)).max() < 1e-14


def test_every_mode_reproduces_the_legs_and_ik_of_fk_round_trips(rng):
    L, l, P = random_poses(rng, 400)
    legs = geometry.ik(L, l, P)
    res = fk_all(L, l, legs)
    for ls, poses, ok in ((l, res.poses, res.valid), (-l, res.twisted_poses, res.twisted)):
        r = geometry.ik(L[:, None], ls[:, None], np.where(ok[..., None], poses, 0.0))
        rel = np.abs(r - legs[:, None, :]) / legs[:, None, :]
        assert np.max(np.where(ok[..., None], rel, 0.0)) < 1e-12
    # the generating pose is among the modes (FK of IK), and IK of each FK pose gives the legs
    d = np.max(np.abs(res.poses - P[:, None, :]) / np.array([1.0, 1.0, 1.0]), -1)
    assert np.all(np.nanmin(np.where(res.valid, d, np.inf), -1) < 1e-9)
    assert np.all(res.count % 2 == 0) and np.all(res.count <= 16)
    # mirror pairs: Z -> -Z
    Z = np.sort(np.where(res.valid, res.poses[..., 0], np.nan), -1)
    for i in range(20):
        z = Z[i][np.isfinite(Z[i])]
        assert np.allclose(z, -z[::-1], atol=1e-10)


def test_canonical_chart_is_the_same_configuration(rng):
    L, l, P = random_poses(rng, 200, 85)
    P2 = P.copy()
    P2[:, 1], P2[:, 2] = P[:, 1] + np.pi, np.pi - P[:, 2]
    assert np.abs(geometry.ik(L, l, P2) - geometry.ik(L, l, P)).max() < 1e-12
    assert np.abs(canonical(P2) - P).max() < 1e-12


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_twist_map_and_jacobian_against_central_differences(rng, sign):
    L, l, P = random_poses(rng, 200)
    ls = sign * l
    from shrm.modules.rps3.jacobian import leg_jacobian, module_jacobian, twist_map
    T = twist_map(ls, P)
    assert np.abs(T - _rates_fd(ls, P)).max() < 1e-7
    J = module_jacobian(L, ls, P)
    assert np.abs(J[..., 3:, :] @ _rates_fd(ls, P)).max() < 1e-7          # constraint rows: admissible motion
    assert np.abs(J[..., 3:, :] @ T).max() < 1e-13
    fd = np.zeros((len(L), 3, 3))
    for k in range(3):
        d = np.zeros(3)
        d[k] = 1e-6
        fd[..., k] = (geometry.ik(L, ls, P + d) - geometry.ik(L, ls, P - d)) / 2e-6
    assert np.abs(leg_jacobian(L, ls, P) - fd).max() < 1e-7


def test_springs_positive_and_sigma_min(rng):
    L, l, P = random_poses(rng, 50)
    m = Rps3.stack([Rps3(float(a), float(b)) for a, b in zip(L, l)])
    legs = m.ik(P)
    k = m.spring_stiffness(legs, P, m.material_default)
    assert k.shape == (50, 6) and np.all(np.isfinite(k) & (k > 0))
    E, S, EI = (m.material_default[x] for x in ("E", "S", "EI"))
    assert np.allclose(k[:, :3], E * S / legs) and np.allclose(k[:, 3:], 3 * EI / legs**3)
    s = m.sigma_min(P)
    assert np.all(s > 0) and np.all(np.isfinite(s))


def test_sigma_min_vanishes_where_the_mirror_pair_meets():
    # Z = 0, flat: the platform in the base plane, where a mode meets its mirror
    m = Rps3(1.0, 0.5)
    assert m.sigma_min(np.array([0.0, 0.0, 0.0])) < 1e-12
    assert m.sigma_min(np.array([0.8, 0.0, 0.0])) > 0.1


def test_fk_track_follows_a_small_step(rng):
    L, l, P = random_poses(rng, 100, 40)
    m = Rps3.stack([Rps3(float(a), float(b)) for a, b in zip(L, l)])
    target = P + np.array([0.01, 0.02, -0.02]) * np.array([1.0, 1.0, 1.0])
    res = m.fk_track(m.ik(target), P)
    assert np.all(res.converged)
    assert np.abs(res.poses - target).max() < 1e-10
    poses, ok = m.follow(m.ik(P), m.ik(target), P)
    assert np.all(ok) and np.abs(poses - target).max() < 1e-10


def test_home_pose_and_layout():
    m = Rps3(1.0, 0.6)
    h = m.home_pose(np.array([1.0, 1.1, 0.9]))
    assert np.allclose(m.ik(h), 1.0)
    lay = m.legs_layout()
    assert [x.name for x in lay] == ["r1", "r2", "r3"] and all(x.joints == "RPS" and x.actuated for x in lay)
    for j, x in enumerate(lay):
        assert np.allclose(np.cross([0, 0, 1.0], x.base / 1.0), x.axis)


def test_bad_input_is_one_clear_error():
    with pytest.raises(ShrmError, match="legs"):
        fk_all(1.0, 0.5, [1.0, -1.0, 1.0])
    with pytest.raises(ShrmError, match="certify"):
        fk_all(1.0, 0.5, [1.0, 1.0, 1.0], certify="yes")
    with pytest.raises(ShrmError, match="L"):
        Rps3(-1.0, 0.5)


def test_polynomial_system_solutions_give_poses(rng):
    m = Rps3(1.0, 0.6)
    P = np.array([0.9, 0.2, -0.1])
    names, eqs, to_pose = m.polynomial_system(m.ik(P))
    th = geometry.leg_angles(1.0, 0.6, P)
    sol = np.ravel(np.stack([np.cos(th), np.sin(th)], -1))
    env = dict(zip(names, sol))
    for e in eqs:
        assert abs(eval(e.replace("^", "**"), {}, env)) < 1e-12
    pose, real = to_pose(sol)
    assert real and np.allclose(pose, P)


def test_two_equal_legs_give_every_mode():
    # r2 = r3: modes in mirrored pairs (theta_1, theta_2, theta_3), (theta_1, theta_3, theta_2)
    # share theta_1 (double roots w); the second root of a close pair takes the second-best
    # (theta_2, theta_3) so that both modes are found (16 here, as the certified path proves)
    res = fk_all(0.9794921875, 0.7537498474121094, [1.804025650024414, 2.360729217529297, 2.360729217529297])
    assert res.count == 16 and not res.count_certain


def test_no_home_pose_is_one_clear_error():
    with pytest.raises(ShrmError, match="home pose does not exist"):
        Rps3(1.0, 0.2).home_pose(np.array([0.5, 0.6, 0.7]))
