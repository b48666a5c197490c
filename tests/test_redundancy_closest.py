"""arm_ik_redundant where the target cannot be reached with the clearance (docs/redundancy.md,
"Statuses"): status "blocked" and the closest clear pose, checked independently (the strokes and
working modes of its legs, exact FK of those modes, the clearance by test_scenes_suite's own
distance code, not shrm.scene's), its end error reported and below the start's; a reachable
target in a scene still "ok"; ``shrm ik`` prints and exits as for its other non-ok statuses."""
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import shrm
from shrm.arm.redundancy import BLOCKED, arm_ik_redundant
from shrm.cli import main
from shrm.scene import HalfSpace, Scene, Sphere

from conftest import EXAMPLES
from test_redundancy import arm_of, targets
from test_scenes_suite import MARGIN_SLACK, check_pose, clearance_here

ARM, BODY = arm_of("paper_limits.toml", leg_radius=0.03)
TARGET = targets(ARM, 1, seed=2)[0]                    # a pose the arm reaches (exact FK of legs)
P = TARGET[:3, 3]
INSIDE = Scene((Sphere(P, 0.25),), 0.02)               # the target inside a sphere
WALL = Scene((HalfSpace(P - [0, 0, 0.15], np.array([0, 0, -1.0])),), 0.02)   # behind a ceiling


def end_errors(arm, poses, target):
    """(m, rad) of the end at poses (exact FK) from the target."""
    end = shrm.arm_fk_modules(arm, poses).platform2world[-1]
    rot = Rotation.from_matrix(target[:3, :3] @ end[:3, :3].T).magnitude() if target.ndim == 2 else 0.0
    return np.linalg.norm(end[:3, 3] - target[:3, 3] if target.ndim == 2 else end[:3, 3] - target), rot


def check_closest(arm, body, scene, res, target):
    """The independent checks of a "blocked" result: clear, strokes, working modes, errors."""
    assert res.status == BLOCKED and not res.ok and "cannot be reached" in res.message
    modes = check_pose(arm, res.legs, res.poses)
    assert clearance_here(body, scene, modes) >= scene.margin - MARGIN_SLACK
    pe, oe = end_errors(arm, modes, target)
    assert np.isclose(res.position_error, pe, atol=1e-9) and np.isclose(res.orientation_error, oe, atol=1e-7)
    start = end_errors(arm, shrm.solve_arm(shrm.load_config(EXAMPLES / "paper_limits.toml")).poses, target)
    w = float(np.mean(arm.sizes))
    assert (pe / w) ** 2 + oe ** 2 < (start[0] / w) ** 2 + start[1] ** 2          # nearer than the start legs
    s0 = res.closest_start_error                                                  # and than its first clear pose
    assert (pe / w) ** 2 + oe ** 2 <= (s0[0] / w) ** 2 + s0[1] ** 2 + 1e-15
    return pe, oe


@pytest.mark.parametrize("method", ["reference", "fast"])
def test_target_inside_an_obstacle_gives_the_closest_clear_pose(method):
    res = arm_ik_redundant(ARM, TARGET, scene=INSIDE, body=BODY, objectives=["strokes"], max_iter=20, method=method)
    assert res.ik.status == 0 and res.clearance_before < 0          # the arm reaches it; the plain pose is not clear
    pe, _ = check_closest(ARM, BODY, INSIDE, res, TARGET)
    assert pe >= 0.25 + 0.02                                          # o_n itself clears the sphere and margin


def test_clearing_falls_back_to_the_shortfalls_alone(monkeypatch):
    # while clearing, the QP's figure holds the end error and the shortfalls: the two can balance
    # inside the margin, where its step lowers no shortfall (0.0197 m of 0.02 m for the CLI test's
    # target below, on one CPU: the search ended without a clear pose). Here that QP never gives a
    # step; the search must still end clear, by the QP of the shortfalls alone
    import shrm.arm.redundancy.closest as closest

    real, asked = closest._qp, []

    def balanced(ctx, st, trust, clear_only=False):
        asked.append(clear_only)
        return real(ctx, st, trust, clear_only) if clear_only else None

    monkeypatch.setattr(closest, "_qp", balanced)
    res = arm_ik_redundant(ARM, TARGET, scene=INSIDE, body=BODY, objectives=["strokes"], max_iter=20, method="fast")
    assert False in asked and True in asked
    pe, _ = check_closest(ARM, BODY, INSIDE, res, TARGET)
    assert pe >= 0.25 + 0.02


def test_target_behind_a_wall_gives_the_closest_clear_pose():
    res = arm_ik_redundant(ARM, TARGET, scene=WALL, body=BODY, objectives=["strokes"], max_iter=20)
    check_closest(ARM, BODY, WALL, res, TARGET)


@pytest.mark.parametrize("method", ["reference", "fast"])
def test_reachable_target_in_a_scene_still_ok(method):
    # a sphere far from the body: every pair is culled (no exact pair), the solve is "ok"
    scene = Scene((Sphere(np.array([5.0, 5.0, 0.0]), 0.5), Sphere(P + [0.6, 0, 0], 0.1)), 0.02)
    res = arm_ik_redundant(ARM, TARGET, scene=scene, body=BODY, objectives=["strokes"], max_iter=5, method=method)
    assert res.ok and res.status == "ok" and res.closest_start_error is None
    modes = check_pose(ARM, res.legs, res.poses)
    assert clearance_here(BODY, scene, modes) >= scene.margin - MARGIN_SLACK
    assert end_errors(ARM, modes, TARGET)[0] <= 1e-10 * float(np.mean(ARM.sizes)) + 1e-12


def test_unreached_target_keeps_its_status_with_a_clear_pose():
    # beyond the strokes: arm_ik's closest pose is put inside a sphere; the result keeps arm_ik's
    # status and is the closest clear pose instead
    far = TARGET.copy()
    far[:3, 3] = 3 * P
    plain = shrm.arm_ik(ARM, far)
    assert int(plain.status) != 0
    scene = Scene((Sphere(plain.end_pose[:3, 3], 0.2),), 0.02)
    res = arm_ik_redundant(ARM, far, scene=scene, body=BODY, objectives=[], max_iter=20)
    assert res.status == shrm.arm.ik.STATUS_NAMES[int(plain.status)] and res.clearance_before < 0
    modes = check_pose(ARM, res.legs, res.poses)
    assert clearance_here(BODY, scene, modes) >= scene.margin - MARGIN_SLACK
    assert "closest clear pose" in res.message


def test_cli_blocked_one_line_exit_1_and_json_frames(capsys, tmp_path):
    cfg, scene = tmp_path / "arm.toml", tmp_path / "scene.toml"
    cfg.write_text((EXAMPLES / "paper_limits.toml").read_text().replace("rate_max = 0.5\n",
                                                                        "rate_max = 0.5\nleg_radius = 0.03\n", 1))
    scene.write_text('margin = 0.02\n[[obstacles]]\nshape = "sphere"\ncenter = [1.0, 0.2, 4.0]\nradius = 0.25\n')
    args = ["ik", str(cfg), "--target", "1.0", "0.2", "4.0", "--scene", str(scene), "--max-iter", "10"]
    assert main(args) == 1
    out, err = capsys.readouterr()
    assert out.splitlines()[0].startswith("status: blocked (the target cannot be reached with the margin 0.02 m")
    assert len(err.strip().splitlines()) == 1 and "closest clear pose" in err
    assert main(args + ["--json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["status"] == "blocked" and doc["clearance"] >= 0.02 and doc["closest_start_error"] is not None
    top = np.array(doc["modules"][-1]["platform_frame"])
    assert np.isclose(np.linalg.norm(top[:3, 3] - [1.0, 0.2, 4.0]), doc["position_error"], atol=1e-12)
    assert all(np.array(m["base_frame"]).shape == (4, 4) for m in doc["modules"])


def test_cli_plain_json_has_the_frames(capsys):
    assert main(["ik", str(EXAMPLES / "paper_limits.toml"), "--target", "1.0", "0.2", "4.0", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    top = np.array(doc["modules"][-1]["platform_frame"])
    assert np.allclose(top[:3, 3], [1.0, 0.2, 4.0], atol=1e-9)
    base2, top1 = np.array(doc["modules"][1]["base_frame"]), np.array(doc["modules"][0]["platform_frame"])
    assert np.allclose(base2[:3, 3], top1[:3, 3]) and np.allclose(base2[:3, 2], top1[:3, 2])   # o_1, z_1 shared


def test_reference_route_with_no_pair_near_the_body():
    # every pair culled (no exact pair): the reference route's QP once failed on the empty rows
    scene = Scene((Sphere(np.array([5.0, 5.0, 0.0]), 0.5),), 0.02)
    res = arm_ik_redundant(ARM, TARGET, scene=scene, body=BODY, objectives=["strokes"], max_iter=3, method="reference")
    assert res.ok and res.clearance >= scene.margin
    check_pose(ARM, res.legs, res.poses)
