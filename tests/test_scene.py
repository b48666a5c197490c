"""Scenes (shrm.scene): the TOML file and its errors, the arm's body, and the clearances and their
gradients, each against an independent computation (closest points by scipy's minimisers, the
body's legs against the leg lengths, finite differences)."""
import tomllib

import numpy as np
import pytest
from scipy.optimize import minimize, minimize_scalar

import shrm
from shrm.arm.fk import ArmFrames
from shrm.arm.path.targets import rpy_rotation
from shrm.cli import main
from shrm.errors import ShrmError
from shrm.scene import ArmBody, Box, Capsule, HalfSpace, Scene, Sphere, clearances, load_scene, parse_scene

from conftest import EXAMPLES

SCENES = EXAMPLES / "scenes"


# ------------------------------------------------------------------ independent point distances
def point_sd(o, x):
    """Signed distance of x (3,) from obstacle o, written again here (closest points by clamping)."""
    if isinstance(o, Sphere):
        return np.linalg.norm(x - o.center) - o.radius
    if isinstance(o, Capsule):
        ab = o.b - o.a
        t = np.clip(np.dot(x - o.a, ab) / np.dot(ab, ab), 0, 1)
        return np.linalg.norm(x - o.a - t * ab) - o.radius
    if isinstance(o, HalfSpace):
        return np.dot(x - o.point, o.normal)
    y = o.rotation.T @ (x - o.center)
    h = o.size / 2
    c = np.clip(y, -h, h)
    return np.linalg.norm(y - c) if np.any(np.abs(y) > h) else -np.min(h - np.abs(y))


def segment_clearance(o, a, b, r):
    res = minimize_scalar(lambda t: point_sd(o, a + t * (b - a)), bounds=(0, 1), method="bounded",
                          options={"xatol": 1e-12})
    return min(res.fun, point_sd(o, a), point_sd(o, b)) - r


def disc_clearance(o, c, e1, e2, R):
    f = lambda z: point_sd(o, c + z[0] * e1 + z[1] * e2)  # noqa: E731
    best = np.inf
    for z0 in ([0, 0], [0.5 * R, 0], [0, -0.5 * R], [-0.5 * R, 0.3 * R]):
        res = minimize(f, z0, method="SLSQP", constraints=[{"type": "ineq", "fun": lambda z: R * R - z @ z}],
                       options={"ftol": 1e-14, "maxiter": 200})
        best = min(best, res.fun, f(res.x * min(1, R / max(np.linalg.norm(res.x), 1e-300))))
    return best


def independent_clearance(body, scene, poses):
    """The least clearance (m) of the body from the scene's obstacles, by the functions above."""
    arm = body.arm
    fr = shrm.arm_fk_modules(arm, poses)
    out = np.inf
    for k, m in enumerate(arm.modules):
        Tb, Tp = fr.base2world[k], fr.platform2world[k]
        for leg in m.legs_layout():
            a = Tb[:3, :3] @ leg.base + Tb[:3, 3]
            b = Tp[:3, :3] @ leg.platform + Tp[:3, 3]
            out = min([out] + [segment_clearance(o, a, b, body.leg_radius[k]) for o in scene.obstacles])
        if body.platform_radius[k] > 0:
            out = min([out] + [disc_clearance(o, Tp[:3, 3], Tp[:3, 0], Tp[:3, 1], body.platform_radius[k])
                               for o in scene.obstacles])
    return out


@pytest.fixture(scope="module")
def paper():
    data = tomllib.load(open(EXAMPLES / "paper_limits.toml", "rb"))
    cfg = shrm.parse_config({**data, "leg_radius": 0.03, "platform_radius": 0.5})
    sol = shrm.solve_arm(cfg)
    return cfg, sol, ArmBody.from_config(cfg, sol.arm)


MIXED = Scene((Sphere(np.array([0.8, 0.3, 2.0]), 0.3), Box(np.array([-0.9, 0, 2.5]), np.array([0.4, 0.5, 0.3]),
                                                             rpy_rotation([0.3, 0.2, 0.5])),
               Capsule(np.array([0.5, -1, 1]), np.array([0.5, 1, 1.2]), 0.1),
               HalfSpace(np.array([0, 0, -0.1]), np.array([0, 0, 1.0]))), 0.02)


# ------------------------------------------------------------------ the file
def test_example_scenes_load():
    cell = load_scene(SCENES / "cell.toml")
    assert cell.margin == 0.02 and len(cell.obstacles) == 10
    kinds = [o.kind for o in cell.obstacles]
    assert kinds.count("sphere") == 6 and kinds.count("box") == 3 and kinds.count("halfspace") == 1
    assert len(load_scene(SCENES / "wall_hole.toml").obstacles) == 4


def test_api_scene_equals_file():
    s = parse_scene({"margin": 0.1, "obstacles": [{"shape": "halfspace", "point": [0, 0, 1], "normal": [0, 0, 2]}]})
    h = s.obstacles[0]
    assert np.allclose(h.normal, [0, 0, 1]) and h.signed_distance(np.array([0, 0, 3.0]))[0] == 2.0  # free side up


@pytest.mark.parametrize("data, words", [
    ({"margin": -1}, "margin must be >= 0"),
    ({"margin": 0, "extra": 1}, "unknown key 'extra'"),
    ({"obstacles": [{"shape": "cone"}]}, "obstacles[1].shape"),
    ({"obstacles": [{"shape": "sphere", "center": [0, 0, 0]}]}, "missing key 'radius'"),
    ({"obstacles": [{"shape": "sphere", "center": [0, 0], "radius": 1}]}, "obstacles[1].center"),
    ({"obstacles": [{"shape": "sphere", "center": [0, 0, 0], "radius": -1}]}, "obstacles[1].radius"),
    ({"obstacles": [{"shape": "box", "center": [0, 0, 0], "size": [1, 0, 1]}]}, "obstacles[1].size"),
    ({"obstacles": [{"shape": "halfspace", "point": [0, 0, 0], "normal": [0, 0, 0]}]}, "zero vector"),
    ({"obstacles": [{"shape": "mesh", "file": "part.stl"}]}, "no such mesh file"),
])
def test_bad_scene_one_line(data, words):
    with pytest.raises(ShrmError) as e:
        parse_scene(data)
    assert words in str(e.value) and "\n" not in str(e.value)


def test_bad_scene_cli_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('margin = 0.1\n[[obstacles]]\nshape = "capsule"\na = [0, 0, 0]\nradius = 1\n')
    assert main(["ik", str(EXAMPLES / "paper_limits.toml"), "--target", "1", "0.2", "4", "--scene", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "missing key 'b'" in err and len(err.splitlines()) == 1


def test_body_radii_from_config_and_checked():
    data = tomllib.load(open(EXAMPLES / "paper_limits.toml", "rb"))
    data["leg_radius"] = 0.02
    data["modules"][1]["platform_radius"] = 0.4
    cfg = shrm.parse_config(data)
    body = ArmBody.from_config(cfg)
    assert body.leg_radius.tolist() == [0.02] * 4 and body.platform_radius.tolist() == [0, 0.4, 0, 0]
    data["modules"][2]["leg_radius"] = -0.1
    with pytest.raises(ShrmError, match=r"modules\[3\].leg_radius: must be >= 0"):
        shrm.parse_config(data)


# ------------------------------------------------------------------ the body and its clearances
def test_leg_segments_have_the_leg_lengths(paper):
    _, sol, body = paper
    fr = shrm.arm_fk_modules(sol.arm, sol.poses)
    a, b, _, _ = body.segments(ArmFrames(fr.base2world, fr.platform2world))
    k = 0
    for i, m in enumerate(sol.arm.modules):
        for leg in m.legs_layout():
            if leg.actuated:
                assert np.linalg.norm(b[k] - a[k]) == pytest.approx(sol.legs[i][m.leg_names.index(leg.name)], abs=1e-12)
            k += 1


def test_clearance_matches_independent(paper):
    _, sol, body = paper
    c = clearances(body, MIXED, sol.poses, self_collision=False)
    got = c.minimum
    want = independent_clearance(body, MIXED, sol.poses)
    # a lower bound, within its golden-section slack (SCENE_DISC_GOLDEN_ITER) of the true value
    assert want - 2e-3 <= got <= want + 1e-9
    assert got < 0  # (this scene cuts the arm: a real check of the sign)


def test_the_pairs_indices_name_the_pairs_the_labels_name(paper):
    """Clearance.first / second / with_obstacle: each pair's body primitive (the segments in
    order, then the platform discs) and obstacle or other primitive, as its label says."""
    _, sol, body = paper
    c = clearances(body, MIXED, sol.poses, self_collision=True)
    segs = [f"module {i + 1} leg {leg.name}" for i, m in enumerate(sol.arm.modules) for leg in m.legs_layout()]
    names = segs + [f"module {i + 1} platform" for i in range(sol.arm.n)]
    assert c.with_obstacle.any() and c.distance.size == c.first.size == c.second.size
    for lab, i, j, ob in zip(c.labels, c.first, c.second, c.with_obstacle):
        assert lab == (f"{names[i]} / obstacle {j + 1}" if ob else f"{names[i]} / {names[j]}")


def test_self_clearance_folded_arm():
    # a 3-RPS arm folded back on itself: the top module's platform disc comes near the first module
    cfg = shrm.load_config(EXAMPLES / "rps3.toml")
    arm = shrm.Arm.from_config(cfg)
    body = ArmBody(arm, 0.02, 0.3)
    sol = shrm.solve_arm(cfg)
    c = clearances(body, Scene(), sol.poses)
    assert c.distance.size and all("/ module" in lab for lab in c.labels)
    assert np.isfinite(c.minimum)


def fd_gradient(arm, body, scene, legs, poses, h=1e-6):
    out = np.zeros((len(clearances(body, scene, poses, gradients=False).distance),) + legs.shape)
    for i in range(legs.shape[0]):
        for j in range(legs.shape[1]):
            val = []
            for s in (1, -1):
                L = legs.copy()
                L[i, j] += s * h
                p = np.array([m.fk_track(L[k], poses[k]).poses for k, m in enumerate(arm.modules)])
                val.append(clearances(body, scene, p, gradients=False).distance)
            out[:, i, j] = (val[0] - val[1]) / (2 * h)
    return out


@pytest.mark.parametrize("config, obstacles", [("paper_limits.toml", (0, 2, 3)), ("rps3.toml", (0, 1, 2))])
def test_gradients_match_finite_differences(config, obstacles):
    cfg = shrm.load_config(EXAMPLES / config)
    sol = shrm.solve_arm(cfg)
    arm = sol.arm
    body = ArmBody(arm, 0.03, 0.4)
    scene = Scene(tuple(MIXED.obstacles[k] for k in obstacles), 0.02)
    c = clearances(body, scene, sol.poses)
    fd = fd_gradient(arm, body, scene, np.array(sol.legs), np.array(sol.poses))
    ex = c.exact & (np.abs(c.gradient).sum((1, 2)) > 0)
    assert ex.sum() > 5
    assert np.abs(fd[ex] - c.gradient[ex]).max() < 1e-5 * max(1.0, np.abs(c.gradient).max())
