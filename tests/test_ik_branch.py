"""arm_ik's working branch: an ``ok`` result's legs give its end pose through ``shrm solve``.

The check is independent of the IK: the legs of every ok result are put into a copy of the
config and solved by :func:`shrm.solve_arm` (all assembly modes by the degree-24 polynomial,
the working modes by continuation from home, or by the config's ``mode`` / ``pose_hint``),
whose end pose must equal the IK's.  Results on another branch say ``other_branch`` and name
the modules; their poses, given as pose hints, reproduce them.  Paths: a segment the module's
continuation follows to another assembly mode is not continuous, even where one Newton solve
from the previous pose lands on the old branch.  ``leg_path`` refuses legs outside their
strokes and poses that are not their legs' poses.
"""
import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

import shrm
from shrm.arm.ik import OK, OTHER_BRANCH, arm_ik
from shrm.errors import ShrmError

from conftest import EXAMPLES

#: m: the end pose shrm solve gives from an ok result's legs must be this close to the IK's
REPRODUCE_TOL = 1e-8


@pytest.fixture(scope="module")
def limits():
    cfg = shrm.load_config(EXAMPLES / "paper_limits.toml")
    return cfg, shrm.solve_arm(cfg)


def _solve_end(cfg, legs, hints=None):
    """The end pose (4, 4) shrm.solve_arm gives with the module legs (n, 3) in the config
    (and pose hints {module index: pose} replacing the configured working modes)."""
    hints = hints or {}
    mods = tuple(dataclasses.replace(m, legs=tuple(float(x) for x in legs[k]), rates=(0.0, 0.0, 0.0),
                                     **({"pose_hint": tuple(hints[k]), "mode": None} if k in hints else {}))
                 for k, m in enumerate(cfg.modules))
    return shrm.solve_arm(dataclasses.replace(cfg, modules=mods)).frames.platform2world[-1]


def _reachable(sol, N, seed):
    """End poses (N', 4, 4) made by exact FK at legs 0.6..1.4 x nominal within the strokes, at
    their working modes (the continuation; legs where it meets a singularity are left out)."""
    from shrm.modules.ups_ps_rps.working_mode import continuation

    lo, hi = sol.arm.leg_bounds[..., 0], sol.arm.leg_bounds[..., 1]
    legs = np.clip(sol.legs * np.random.default_rng(seed).uniform(0.6, 1.4, (N,) + sol.legs.shape), lo, hi)
    L = np.broadcast_to([m.L for m in sol.arm.modules], legs.shape[:2])
    l = np.broadcast_to([m.l for m in sol.arm.modules], legs.shape[:2])
    poses, info = continuation(L, l, legs, on_failure="flag")
    keep = ~info["failed"].any(-1)
    return shrm.arm_fk_modules(sol.arm, poses[keep]).platform2world[:, -1]


def test_every_ok_result_is_reproduced_by_solve(limits):
    """200 reachable targets of examples/paper_limits.toml (legs 0.6-1.4 x nominal): every ok
    result's legs, solved by shrm.solve_arm, give the IK's end pose within 1e-8 m; every
    other_branch result's poses, given as pose hints, do too.  (Before the branch rule, ok
    results whose legs solve put the end elsewhere, by up to 0.95 m, were 1-3 %.)"""
    cfg, sol = limits
    targets = _reachable(sol, 200, seed=24)
    res = arm_ik(sol.arm, targets)
    assert res.branch == "working"
    ok = np.flatnonzero(res.status == OK)
    assert ok.size >= 0.9 * len(targets)
    for t in ok:
        end = _solve_end(cfg, res.legs[t])
        assert np.abs(end[:3, 3] - res.end_pose[t, :3, 3]).max() <= REPRODUCE_TOL, t
        assert not res.other_branch[t].any()
    for t in np.flatnonzero(res.status == OTHER_BRANCH):
        mods = np.flatnonzero(res.other_branch[t])
        assert mods.size
        end = _solve_end(cfg, res.legs[t], {k: res.poses[t, k] for k in mods})
        assert np.abs(end[:3, 3] - res.end_pose[t, :3, 3]).max() <= REPRODUCE_TOL, t


def test_the_reported_target_says_other_branch_and_its_hints_reproduce_it(limits, tmp_path):
    """The target of the report (1.2, 0.2, 4) m, rpy (30, 90, -20) deg: reached only off the
    working branch; ``shrm ik --json`` says other_branch, names the modules, carries their pose
    hints, and shrm solve with those hints gives the IK's end point."""
    cfg, _ = limits
    out = subprocess.run([sys.executable, "-m", "shrm", "ik", str(EXAMPLES / "paper_limits.toml"), "--target", "1.2",
                          "0.2", "4", "--rpy", "30", "90", "-20", "--json"], capture_output=True, text=True, timeout=900)
    assert out.returncode == 1, out.stderr
    doc = json.loads(out.stdout)
    assert doc["status"] == "other_branch" and not doc["ok"] and doc["branch"] == "working"
    assert doc["other_branch_modules"]
    lines = [x for x in out.stderr.splitlines() if not x.startswith("shrm: compiling")]  # (a cold cache's notice)
    assert len(lines) == 1 and "outside their configured working mode" in lines[0], out.stderr
    legs = np.array([m["legs"] for m in doc["modules"]])
    hints = {m["index"] - 1: m["pose_hint"] for m in doc["modules"] if not m["working_branch"]}
    assert sorted(k + 1 for k in hints) == doc["other_branch_modules"]
    end = _solve_end(cfg, legs, hints)
    assert np.abs(end[:3, 3] - np.array(doc["end"]["position"])).max() <= REPRODUCE_TOL
    # without the hints, shrm solve puts the end elsewhere: the status was needed
    assert np.abs(_solve_end(cfg, legs)[:3, 3] - np.array(doc["end"]["position"])).max() > 1e-3


def test_a_restart_is_shown_in_the_table_and_the_json(limits):
    """A target the solve from the config's legs does not reach: the restart that reaches it is
    named in the text (status line and a note) and in the JSON (restarted, restart_note)."""
    from shrm.arm.ik_cli import ik_json, ik_text

    _, sol = limits
    T = np.eye(4)
    T[:3, 3] = [1.0, 0.2, 4.0]
    from scipy.spatial.transform import Rotation

    T[:3, :3] = Rotation.from_euler("xyz", [10.0, -5.0, 20.0], degrees=True).as_matrix()
    first = arm_ik(sol.arm, T, sol.legs, start_poses=sol.poses, branch="working", restart=False)
    res = arm_ik(sol.arm, T, sol.legs, start_poses=sol.poses, branch="working")
    assert not first.ok and res.ok and bool(res.restarted)
    text = ik_text(res, T, sol.arm)
    assert ", restarted" in text.splitlines()[1] and "note: " in text and "restart" in text.split("note: ")[1]
    doc = ik_json(res, T, sol.arm)
    assert doc["restarted"] is True and "restart" in doc["restart_note"]
    assert ik_json(first, T, sol.arm)["restarted"] is False and ik_json(first, T, sol.arm)["restart_note"] is None


def test_tracked_is_the_branch_of_the_start_and_working_is_checked(limits):
    """branch="tracked" never says other_branch (the motion's branch); "working" checks every
    reached target, and the default is "working" without start poses, "tracked" with them."""
    _, sol = limits
    targets = _reachable(sol, 60, seed=5)
    w = arm_ik(sol.arm, targets)
    t = arm_ik(sol.arm, targets, branch="tracked")
    g = arm_ik(sol.arm, targets, sol.legs, start_poses=sol.poses)
    assert w.branch == "working" and t.branch == "tracked" and g.branch == "tracked"
    assert not (t.status == OTHER_BRANCH).any() and not t.other_branch.any()
    # (sol.poses are solve's polished modes, arm_ik's default start its continuation: equal to rounding)
    assert np.array_equal(t.status, g.status) and np.allclose(t.legs, g.legs, rtol=0, atol=1e-9)
    plain = (w.status == OK) & ~w.restarted
    assert np.array_equal(w.legs[plain], t.legs[plain])  # the check changes no result it passes
    for name, bad in (("branch", "both"), ("restart", "no"), ("restart", 1)):
        with pytest.raises(ShrmError, match=name):
            arm_ik(sol.arm, targets[0], **{name: bad})


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_the_branch_check_is_the_one_of_solve(limits, engine):
    """off_working_branch against shrm.solve_arm's working modes on random legs: ON_BRANCH
    exactly where the poses are solve's (both engines), OTHER_BRANCH at another real mode."""
    from shrm.arm.branch import ON_BRANCH, OTHER_BRANCH as OFF, off_working_branch
    from shrm.engine import numba_available

    if engine == "numba" and not numba_available():
        pytest.skip("numba (extra fast) is not installed")
    cfg, sol = limits
    rng = np.random.default_rng(8)
    for _ in range(6):
        legs = np.clip(sol.legs * rng.uniform(0.75, 1.25, sol.legs.shape), 0.6, 1.8)
        mods = tuple(dataclasses.replace(m, legs=tuple(legs[k])) for k, m in enumerate(cfg.modules))
        s = shrm.solve_arm(dataclasses.replace(cfg, modules=mods))
        codes = off_working_branch(sol.arm, legs[None], s.poses[None], engine=engine)
        assert (codes == ON_BRANCH).all()
        other = s.poses.copy()
        for k, ms in enumerate(s.modules):
            if len(ms.modes) > 1:
                other[k] = ms.modes[(ms.working_index + 1) % len(ms.modes)]
        codes = off_working_branch(sol.arm, legs[None], other[None], engine=engine)[0]
        moved = np.any(other != s.poses, axis=-1)
        assert np.array_equal(codes == OFF, moved)


def test_a_configured_mode_index_is_the_working_branch(limits):
    """A module given ``mode = k`` in the config: arm_ik starts from that mode and its ok
    results keep that mode (shrm solve with the result's legs gives the IK's end pose)."""
    cfg, _ = limits
    base = shrm.solve_arm(cfg)
    k = next(k for k, ms in enumerate(base.modules) if len(ms.modes) > 1)
    other = (base.modules[k].working_index + 1) % len(base.modules[k].modes)
    mods = tuple(dataclasses.replace(m, mode=other) if i == k else m for i, m in enumerate(cfg.modules))
    cfg2 = dataclasses.replace(cfg, modules=mods)
    sol = shrm.solve_arm(cfg2)
    assert sol.arm.working_modes[k] == other
    targets = _reachable(base, 20, seed=3)
    # targets near the config's pose in that mode: small leg changes
    near = shrm.arm_fk_modules(sol.arm, sol.poses[None]).platform2world[:, -1]
    res = arm_ik(sol.arm, np.concatenate([near, targets]), sol.legs)
    assert res.status[0] == OK
    for t in np.flatnonzero(res.status == OK):
        end = _solve_end(cfg2, res.legs[t])
        assert np.abs(end[:3, 3] - res.end_pose[t, :3, 3]).max() <= REPRODUCE_TOL, t


def test_arm_working_modes_are_checked():
    mods = [shrm.UpsPsRps(1.0, 0.8)] * 2
    arm = shrm.Arm.alternating(mods, working_modes=[None, (1.0, 0.0, 0.0)])
    assert arm.working_modes == (None, (1.0, 0.0, 0.0))
    assert shrm.Arm.alternating(mods).working_modes == (None, None)
    for bad, what in (([None], "one entry per module"), ([None, -1], "working_modes\\[2\\]"),
                      ([True, None], "working_modes\\[1\\]"), ([None, (1.0, 0.0)], "3 numbers"),
                      ([None, (1.0, np.nan, 0.0)], "finite")):
        with pytest.raises(ShrmError, match=what):
            shrm.Arm.alternating(mods, working_modes=bad)


# a segment of one module (L = 1, l = 0.8) found by search: one Newton solve from the pose at
# RA lands at NEWTON (the old branch), the continuation along RA -> RB ends at CONTINUED
RA = [1.7635258298948515, 1.490623169341354, 1.4970389927790477]
XA = [0.012659556581514401, -1.9555783675751013, -2.38897723953516]
RB = [1.7584026331686882, 1.5750807746458266, 1.4799500728387123]


def test_a_segment_that_changes_mode_is_not_continuous():
    """leg_path over that segment: with the pose one Newton solve gives, the sample is not
    continuous (the executed straight motion carries the module elsewhere); with the
    continuation's pose it is."""
    from shrm.arm.path import leg_path

    mod = shrm.UpsPsRps(1.0, 0.8)
    arm = shrm.Arm((mod,), (0.0,))
    newton = np.asarray(mod.fk_track(np.array(RB), np.array(XA)).poses)
    continued, ok = mod.follow(np.array(RA), np.array(RB), np.array(XA))
    assert bool(ok) and mod.pose_distance(newton, continued) > 1e-2
    legs = np.array([[RA], [RB]])
    jumped = leg_path(arm, legs, np.array([[XA], [newton]]))
    assert not jumped.branch_ok[1, 0] and not jumped.ok
    followed = leg_path(arm, legs, np.array([[XA], [continued]]))
    assert followed.branch_ok.all() and followed.ok


def test_leg_path_refuses_legs_outside_strokes_and_poses_not_of_their_legs(limits):
    from shrm.arm.path import leg_path

    _, sol = limits
    legs = np.stack([sol.legs, sol.legs])
    poses = np.stack([sol.poses, sol.poses])
    assert leg_path(sol.arm, legs, poses).ok
    out = legs.copy()
    out[1, 2, 0] = 1.9  # the stroke is [0.6, 1.8] m
    with pytest.raises(ShrmError, match=r"legs\[1\] r1 of module 3 = 1.9 m lies outside its stroke"):
        leg_path(sol.arm, out, poses)
    wrong = poses.copy()
    wrong[1, 1, 0] += 1e-3
    with pytest.raises(ShrmError, match=r"poses\[1\] of module 2 is not a pose of its legs"):
        leg_path(sol.arm, legs, wrong)
