"""Paths among obstacles (shrm.arm.path.scene_path, shrm.scene.motion, ``shrm path --scene``,
``--follow-the-leader``): every sample and the motion between samples clear by the scenes suite's
own distance computation (tests/test_scenes_suite.py, not shrm.scene's), intervals whose motion
is not certified bisected or flagged, curves through waypoints with their frames."""
import json
import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

import shrm
from shrm.arm.ik_cli import nominal
from shrm.arm.path import CircleCurve, LineCurve, SplineCurve, scene_path
from shrm.arm.path.io import read_path
from shrm.cli import main
from shrm.scene import ArmBody, Scene, Sphere, load_scene
from shrm.scene.motion import frame_motion, interval_bound, primitive_motion

from conftest import EXAMPLES
from test_scenes_suite import MARGIN_SLACK, check_pose, clearance_here

CONFIG = EXAMPLES / "paper_limits.toml"
WALL = EXAMPLES / "scenes" / "wall_hole.toml"
ARM, LEGS, POSES, END = nominal(CONFIG)
BODY = ArmBody(ARM, 0.03, 0.3)


def through_the_hole():
    """The end from 0.6 m above the wall (z 2.8 m), the legs through its hole, up and out to x 1.3 m,
    the nominal rotation held (m, m_10)."""
    a, b = END.copy(), END.copy()
    a[:3, 3], b[:3, 3] = [0.6, 0.1, 3.4], [1.3, 0.2, 4.2]
    return LineCurve(a, b)


def check_clear(sp, scene, targets):
    """Every sample clear, on its branch, at its target; every interval's midpoint of the poses
    (a motion of the arm between the samples) clear, all by the suite's distances."""
    assert sp.ok, (sp.sample_status, sp.interval_status)
    p = sp.path
    for k in range(p.n_samples):
        modes = check_pose(ARM, p.legs[k], p.poses[k])
        assert clearance_here(BODY, scene, modes) >= scene.margin - MARGIN_SLACK
        end = shrm.arm_fk_modules(ARM, modes).platform2world[-1]
        assert np.linalg.norm(end[:3, 3] - targets[k][:3, 3]) <= 1e-10 * float(np.mean(ARM.sizes)) + 1e-12
        assert Rotation.from_matrix(end[:3, :3] @ targets[k][:3, :3].T).magnitude() <= 1e-9
    for k in range(p.n_samples - 1):
        assert clearance_here(BODY, scene, 0.5 * (p.poses[k] + p.poses[k + 1])) >= scene.margin - MARGIN_SLACK
    assert np.all(sp.interval_bound <= np.minimum(sp.clearance[:-1], sp.clearance[1:]))


def test_wall_hole_path_clear_at_and_between_samples():
    scene, curve = load_scene(WALL), through_the_hole()
    sp = scene_path(ARM, curve, 2, scene, body=BODY, start=LEGS)
    check_clear(sp, scene, curve.at(sp.u))
    assert sp.u[0] == 0 and sp.u[-1] == 1 and sp.given.sum() == 3
    assert np.all(sp.path.legs[:, :, :3] - LEGS[None, :, :3] != 0)   # (it moved)


def test_interval_not_certified_by_its_ends_is_bisected():
    # one step: both ends clear, but the two ends alone do not certify the motion between them
    scene, curve = load_scene(WALL), through_the_hole()
    sp = scene_path(ARM, curve, 1, scene, body=BODY, start=LEGS)
    ends = np.flatnonzero(sp.given)
    assert list(ends) == [0, sp.path.n_samples - 1] and sp.path.n_samples > 2        # bisected
    for k in ends:
        assert clearance_here(BODY, scene, sp.path.poses[k]) >= scene.margin         # clear at the ends
    f = [shrm.arm_fk_modules(ARM, sp.path.poses[k]) for k in ends]
    from shrm.scene import clearances
    c = [clearances(BODY, scene, sp.path.poses[k], gradients=False) for k in ends]
    assert interval_bound(c[0], c[1], primitive_motion(BODY, *f))[0] < scene.margin  # not certified by them
    check_clear(sp, scene, curve.at(sp.u))


def test_collision_between_clear_samples_is_flagged():
    # a ball at the end's midpoint: the two samples clear it, the motion between them hits it
    A, B = END.copy(), END.copy()
    A[1, 3] -= 0.5
    B[1, 3] += 0.5
    scene = Scene((Sphere(END[:3, 3], 0.05),), 0.02)
    sp = scene_path(ARM, LineCurve(A, B), 1, scene, body=BODY, start=LEGS, max_depth=1)
    q = sp.path.poses
    assert clearance_here(BODY, scene, q[0]) >= scene.margin and clearance_here(BODY, scene, q[-1]) >= scene.margin
    assert clearance_here(BODY, scene, 0.5 * (q[0] + q[-1])) < 0                    # the motion does hit it
    # flagged: not certified at the depth, or (the midpoint's target inside the ball) its sample
    # blocked, i.e. not reachable with the margin: "not_solved"
    assert not sp.ok and set(sp.interval_status) & {"not_certified", "not_solved"}
    assert "certified" not in sp.interval_status
    assert np.all(sp.interval_bound[np.array(sp.interval_status) != "certified"] < scene.margin)


def test_motion_bound_holds_along_the_slerp_of_frames():
    rng = np.random.default_rng(3)
    T0, T1 = np.tile(np.eye(4), (2, 1, 1)), np.tile(np.eye(4), (2, 1, 1))
    T0[:, :3, :3], T1[:, :3, :3] = Rotation.random(2, rng).as_matrix(), Rotation.random(2, rng).as_matrix()
    T0[:, :3, 3], T1[:, :3, 3] = rng.normal(size=(2, 3)), rng.normal(size=(2, 3))
    move, turn = frame_motion(T0, T1)
    p = rng.normal(size=3)                                    # a point fixed in each frame (m)
    for i in range(2):
        rot = Slerp([0, 1], Rotation.from_matrix([T0[i, :3, :3], T1[i, :3, :3]]))
        for s in np.linspace(0, 1, 11):
            x = (1 - s) * T0[i, :3, 3] + s * T1[i, :3, 3] + rot([s]).as_matrix()[0] @ p
            x0 = T0[i, :3, :3] @ p + T0[i, :3, 3]
            assert np.linalg.norm(x - x0) <= s * (move[i] + turn[i] * np.linalg.norm(p)) + 1e-12


def test_spline_through_waypoints_with_slerped_frames():
    W = np.array([[0.5, 0.0, 3.8], [0.9, 0.3, 4.0], [1.2, 0.1, 4.3], [1.0, -0.2, 4.4]])
    R = Rotation.from_euler("xyz", [[0, 0, 0], [10, 0, 20], [0, 15, 30], [5, 5, 5]], degrees=True).as_matrix()
    c = SplineCurve(W, rotations=R)
    knots = np.r_[0, np.cumsum(np.linalg.norm(np.diff(W, axis=0), axis=1))] / np.linalg.norm(np.diff(W, axis=0), axis=1).sum()
    T = c.at(knots)
    assert np.allclose(T[:, :3, 3], W, atol=1e-14) and np.allclose(T[:, :3, :3], R, atol=1e-14)
    mid = c.at([0.5 * (knots[1] + knots[2])])[0, :3, :3]       # halfway between waypoints 2 and 3 in turn
    half = Slerp([0, 1], Rotation.from_matrix(R[1:3]))([0.5]).as_matrix()[0]
    assert np.allclose(mid, half, atol=1e-12)
    held = SplineCurve(W, rotation=R[2]).samples(7)
    assert held.shape == (8, 4, 4) and np.allclose(held[:, :3, :3], R[2])
    ring = CircleCurve([0, 0, 4], 0.5, rotation=R[1]).at([0, 0.25, 1])
    assert np.allclose(ring[:, :3, 3], [[0.5, 0, 4], [0, 0.5, 4], [0.5, 0, 4]]) and np.allclose(ring[:, :3, :3], R[1])
    with pytest.raises(shrm.ShrmError, match="repeats"):
        SplineCurve([[0, 0, 1], [0, 0, 1]])


def straight_config(tmp_path):
    """paper_limits.toml with every module's legs 1.2 m (the arm straight up the z axis)."""
    cfg = tmp_path / "straight.toml"
    cfg.write_text(re.sub(r"(?m)^legs = \[.*\]$", "legs = [1.2, 1.2, 1.2]", CONFIG.read_text()))
    return cfg


def test_cli_scene_json_and_csv(tmp_path, capsys):
    out, csv = tmp_path / "p.json", tmp_path / "p.csv"
    base = ["path", str(CONFIG), "--line", "0.6", "0.1", "3.4", "--to", "1.3", "0.2", "4.2", "--steps", "2",
            "--scene", str(WALL)]
    assert main(base + ["-o", str(out)]) == 0
    assert "intervals: certified" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert doc["ok"] and len(doc["clearance_m"]) == doc["samples"] == len(doc["frames"])
    assert all(i["status"] == "certified" for i in doc["intervals"])
    last = np.array(doc["frames"][-1][-1]["platform_frame"])
    assert np.allclose(last, np.array(doc["end_pose"][-1]), atol=1e-12)
    assert np.array(doc["frames"][0][0]["base_frame"]).shape == (4, 4)
    assert main(base + ["-o", str(csv)]) == 0
    head = [line for line in csv.read_text().splitlines() if not line.startswith("#")][0].split(",")
    assert head[-7:] == ["u", "given", "clearance_m", "sample_status", "interval_lower_bound_m", "interval_status",
                         "deviation_m"]
    assert np.allclose(read_path(csv).legs, read_path(out).legs, rtol=0, atol=0)


def test_cli_follow_the_leader_with_scene(tmp_path, capsys):
    cfg, out = straight_config(tmp_path), tmp_path / "f.json"
    _, _, _, end = nominal(cfg)
    z = end[2, 3]
    code = main(["path", str(cfg), "--line", "0", "0", f"{z:.12g}", "--to", "0", "0", f"{z + 0.3:.12g}", "--steps",
                 "3", "--follow-the-leader", "--scene", str(WALL), "-o", str(out)])
    doc = json.loads(out.read_text())
    assert doc["method"] == "follow-the-leader" and len(doc["follow"]["deviation_m"]) == doc["samples"] == 4
    assert max(doc["follow"]["deviation_m"]) <= doc["follow"]["tol_position_m"]
    arm = shrm.Arm.from_config(shrm.load_config(cfg))
    body, scene = ArmBody.from_config(shrm.load_config(cfg), arm), load_scene(WALL)
    q = np.array(doc["poses"])
    assert code == 0 and doc["ok"] and len(doc["clearance_m"]) == 4                 # the straight arm: clear
    assert [i["status"] for i in doc["intervals"]] == ["certified"] * 3
    for k in range(4):
        assert clearance_here(body, scene, q[k]) >= scene.margin - MARGIN_SLACK
        assert k == 3 or clearance_here(body, scene, 0.5 * (q[k] + q[k + 1])) >= scene.margin - MARGIN_SLACK
    assert "follow-the-leader:" in capsys.readouterr().out


@pytest.mark.parametrize("extra, message", [
    (["--scene", "BAD"], "invalid TOML"),
    (["--objective", "strokes"], "--objective needs --scene"),
    (["--follow-the-leader", "--objective", "strokes", "--scene", "WALL"], "takes no --objective"),
    (["--scene", "NONE"], "no such scene file"),
])
def test_cli_bad_input_one_line(tmp_path, capsys, extra, message):
    bad = tmp_path / "bad.toml"
    bad.write_text("margin = [\n")
    extra = [str(bad) if e == "BAD" else str(WALL) if e == "WALL" else str(tmp_path / "none.toml") if e == "NONE"
             else e for e in extra]
    assert main(["path", str(CONFIG), "--line", "0.6", "0.1", "3.4", "--to", "1.3", "0.2", "4.2", "--steps", "1"]
                + extra) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_cli_waypoint_rotations_one_each(capsys):
    assert main(["path", str(CONFIG), "--waypoint", "0.6", "0.1", "3.4", "--waypoint", "1", "0", "4", "--steps",
                 "2", "--waypoint-rpy", "0", "0", "0"]) == 2
    assert "one per --waypoint" in capsys.readouterr().err
