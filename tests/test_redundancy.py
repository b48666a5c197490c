"""arm_ik_redundant (shrm.arm.redundancy): every returned solution checked independently (exact
FK of its legs from the working modes, the strokes, the clearance by test_scene's own distance
code), and each objective improving its measure over the plain arm_ik on >= 95 % of a sample."""
import json
import tomllib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import shrm
from shrm.arm.redundancy import BLOCKED, NO_CLEARANCE, arm_ik_redundant
from shrm.arm.working_mode import working_modes
from shrm.cli import main
from shrm.scene import ArmBody, Scene, Sphere, load_scene

from conftest import EXAMPLES
from test_scene import independent_clearance

SCENES = EXAMPLES / "scenes"


def arm_of(name, **body):
    data = tomllib.load(open(EXAMPLES / name, "rb"))
    if "stroke" not in data:
        data["stroke"] = [0.6, 1.8]
    cfg = shrm.parse_config({**data, **body})
    arm = shrm.Arm.from_config(cfg)
    return arm, ArmBody.from_config(cfg, arm)


def targets(arm, count, seed=0, span=0.15):
    """End poses (count, 4, 4) of legs within nominal -/+ span (exact FK of working modes)."""
    rng = np.random.default_rng(seed)
    legs = np.asarray(arm.legs)[None] * rng.uniform(1 - span, 1 + span, (count,) + arm.legs.shape)
    return shrm.arm_fk_modules(arm, working_modes(arm, legs, "test")).platform2world[:, -1]


def check_solution(arm, res, target, body=None, scene=None):
    """The independent checks of an "ok" result."""
    legs = np.asarray(res.legs)
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    real = ~np.isnan(lo)                                        # (an arm mixing dofs pads with NaN)
    assert np.all(np.isfinite(legs[real])) and np.all(legs[real] >= lo[real]) and np.all(legs[real] <= hi[real])
    modes = working_modes(arm, legs[None], "test")[0]           # the working branch at its legs
    assert np.allclose(modes, res.poses, atol=1e-8, equal_nan=True)
    end = shrm.arm_fk_modules(arm, modes).platform2world[-1]
    size = float(np.mean(arm.sizes))
    assert np.linalg.norm(end[:3, 3] - target[:3, 3]) <= 1e-10 * size + 1e-12
    assert Rotation.from_matrix(end[:3, :3] @ target[:3, :3].T).magnitude() <= 1e-9
    if scene is not None:
        assert independent_clearance(body, scene, modes) >= scene.margin - 1e-9


PAPER = arm_of("paper_limits.toml")
RPS3 = arm_of("rps3.toml")


@pytest.mark.parametrize("objective", ["strokes", "singularity", "shape"])
@pytest.mark.parametrize("which", ["paper", "rps3"])
def test_objective_improves_its_measure(objective, which):
    arm, _ = PAPER if which == "paper" else RPS3
    T = targets(arm, 6 if which == "paper" else 4, seed=1)
    better = 0
    for t in T:
        res = arm_ik_redundant(arm, t, objectives=[objective], max_iter=10)
        assert res.ok, res.message
        check_solution(arm, res, t)
        b, a = res.before[objective], res.after[objective]
        better += (a < b) if objective != "singularity" else (a > b)
    assert better >= 0.95 * len(T)


def test_priorities_and_weights():
    arm, _ = PAPER
    t = targets(arm, 1, seed=3)[0]
    res = arm_ik_redundant(arm, t, objectives=[("strokes", 2.0, 0), ("singularity", 1.0, 1)], max_iter=8)
    assert res.ok and res.after["strokes"] < res.before["strokes"]
    assert set(res.after) == {"strokes", "singularity"}


def test_sphere_near_the_body_is_cleared():
    # a sphere put 0.01 m from the plain solution's module 2 leg (margin 0.03): the null-space
    # motion must move the body off it, the end pose still exact
    arm, body = arm_of("paper_limits.toml", leg_radius=0.03)
    for t in targets(arm, 3, seed=5):
        plain = shrm.arm_ik(arm, t)
        fr = shrm.arm_fk_modules(arm, plain.poses)
        leg = arm.modules[1].legs_layout()[0]
        a = fr.base2world[1, :3, :3] @ leg.base + fr.base2world[1, :3, 3]
        b = fr.platform2world[1, :3, :3] @ leg.platform + fr.platform2world[1, :3, 3]
        mid = 0.5 * (a + b)
        out = np.cross(b - a, [0, 0, 1.0])
        out = np.cross(out, b - a)
        out = -out / np.linalg.norm(out) if np.dot(out, mid - fr.platform2world[1, :3, 3]) < 0 else out / np.linalg.norm(out)
        radial = mid - 0.5 * (fr.base2world[1, :3, 3] + fr.platform2world[1, :3, 3])
        radial /= np.linalg.norm(radial)
        scene = Scene((Sphere(mid + radial * (0.03 + 0.01 + 0.1), 0.1),), 0.03)
        res = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=[], max_iter=20)
        assert res.clearance_before < scene.margin
        assert res.ok, res.message
        check_solution(arm, res, t, body, scene)


@pytest.mark.parametrize("scene_file", ["cell.toml", "wall_hole.toml"])
def test_scenes_every_solution_clear(scene_file):
    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    scene = load_scene(SCENES / scene_file)
    statuses = []
    for t in targets(arm, 2, seed=2):
        res = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["strokes"], max_iter=4)
        statuses.append(res.status)
        if res.ok:
            check_solution(arm, res, t, body, scene)
        else:
            # blocked: the closest clear pose (tests/test_redundancy_closest.py); no_clearance: none found
            assert res.status in (NO_CLEARANCE, BLOCKED) and "margin" in res.message
            assert (res.clearance >= scene.margin) == (res.status == BLOCKED)
    assert "ok" in statuses


def test_3rps_in_the_cell():
    arm, body = arm_of("rps3.toml", leg_radius=0.03)
    scene = load_scene(SCENES / "cell.toml")
    t = targets(arm, 1, seed=4)[0]
    res = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["singularity"], max_iter=5)
    if res.ok:
        check_solution(arm, res, t, body, scene)
    else:
        assert res.status in (NO_CLEARANCE, BLOCKED)


def test_cli_json_frames(capsys, tmp_path):
    cfg = tmp_path / "arm.toml"
    cfg.write_text((EXAMPLES / "paper_limits.toml").read_text().replace("rate_max = 0.5\n",
                                                                        "rate_max = 0.5\nleg_radius = 0.03\n", 1))
    code = main(["ik", str(cfg), "--target", "1.0", "0.2", "4.0", "--scene", str(SCENES / "cell.toml"),
                 "--objective", "strokes", "--max-iter", "5", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["status"] == "ok" and doc["clearance"] >= 0.02
    assert doc["objectives_after"]["strokes"] <= doc["objectives_before"]["strokes"]
    top = np.array(doc["modules"][-1]["platform_frame"])
    assert np.allclose(top[:3, 3], [1.0, 0.2, 4.0], atol=1e-9)
    assert all(np.array(m["base_frame"]).shape == (4, 4) for m in doc["modules"])


@pytest.mark.parametrize("objective", ["strokes", "singularity", "deflection"])
def test_mixed_dofs_objective_improves(objective):
    # 3-RPS modules under 6-UPS ones (the arm pads the 3-leg rows with NaN): the objective's
    # measure over the real legs only, the padding held still (it had been NaN, or a traceback
    # for "singularity", and no step was taken), every solution checked independently
    from shrm.arm.redundancy.objectives_statics import from_config

    data = tomllib.load(open(EXAMPLES / "mixed_hexapod.toml", "rb"))
    cfg = shrm.parse_config({**data, "stroke": [0.2, 0.45], "leg_radius": 0.01, "platform_radius": 0.1})
    arm = shrm.Arm.from_config(cfg)
    scene = Scene([Sphere((0.5, 0.4, 0.8), 0.1)], margin=0.01)
    body = ArmBody.from_config(cfg, arm)
    obj = objective if objective != "deflection" else from_config(objective, cfg, None)
    for t in targets(arm, 2, seed=3, span=0.05):
        res = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=[obj], max_iter=4)
        assert res.ok, res.message
        check_solution(arm, res, t, body, scene)
        assert res.iterations >= 1 and np.isnan(res.legs[:2, 3:]).all()
        b, a = res.before[objective], res.after[objective]
        assert np.isfinite(b) and ((a > b) if objective == "singularity" else (a < b))


def test_cli_mixed_dofs_json_and_text(capsys, tmp_path):
    # 3-RPS modules (3 legs) under 6-UPS ones (6): every module's legs and pose with its own
    # count in the JSON (the padding is not output: it had failed as a NaN), a header per type
    cfg = tmp_path / "arm.toml"
    cfg.write_text("leg_radius = 0.01\nplatform_radius = 0.1\n" + (EXAMPLES / "mixed_hexapod.toml").read_text())
    scene = tmp_path / "scene.toml"
    scene.write_text('margin = 0.01\n[[obstacles]]\nshape = "sphere"\ncenter = [0.5, 0.4, 0.8]\nradius = 0.1\n')
    args = ["ik", str(cfg), "--target", "0.11", "-0.02", "1.17", "--scene", str(scene), "--objective", "strokes",
            "--max-iter", "3"]
    code = main(args + ["--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["status"] == "ok" and doc["clearance"] >= 0.01
    assert [len(m["legs"]) for m in doc["modules"]] == [3, 3, 6, 6]
    assert [len(m["pose"]) for m in doc["modules"]] == [3, 3, 6, 6]
    top = np.array(doc["modules"][-1]["platform_frame"])
    assert np.allclose(top[:3, 3], [0.11, -0.02, 1.17], atol=1e-9)
    assert main(args) == 0
    text = capsys.readouterr().out.splitlines()
    heads = [line.split() for line in text if line.startswith("module")]
    assert heads == [["module", "r1", "r2", "r3"], ["module", "u1", "u2", "u3", "u4", "u5", "u6"]]
    assert "nan" not in " ".join(text)


def test_bad_objective_exit_2(capsys):
    assert main(["ik", str(EXAMPLES / "paper_limits.toml"), "--target", "1", "0.2", "4", "--objective", "x:y"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
