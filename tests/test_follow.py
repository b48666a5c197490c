"""Follow-the-leader (shrm.arm.follow): every followed step checked independently (the legs' own
working poses by continuation, their centres' distance from the curve computed here, strokes,
branch), the failures named by step and module, the compiled and numpy routes agreeing, and
``shrm follow``."""
import json
import tomllib

import numpy as np
import pytest

import shrm
from shrm.arm.follow import LeaderCurve, follow_the_leader
from shrm.arm.working_mode import working_modes
from shrm.cli import main
from shrm.errors import ShrmError

from conftest import EXAMPLES


def arm_of(name, n):
    data = tomllib.load(open(EXAMPLES / name, "rb"))
    data["stroke"] = [0.6, 1.8]
    data["modules"] = [dict(data["modules"][k % len(data["modules"])], legs=[1.2, 1.2, 1.2]) for k in range(n)]
    return shrm.Arm.from_config(shrm.parse_config(data))


def bent_path(length, radius=8.0, straight=0.6, count=60):
    """Points of a path from the base up the z axis for straight * length, then an arc of radius
    (m) in the x-z plane over 0.5 * length."""
    th = np.linspace(0, 0.5 * length / radius, count)
    arc = np.stack([radius * (1 - np.cos(th)), 0 * th, straight * length + radius * np.sin(th)], 1)
    return np.vstack([[[0, 0, z] for z in np.linspace(0.1, straight * length, 8)[:-1]], arc])


def polyline_distance(pts, x):
    """Distance of x (3,) from the polyline o_0 = 0, pts (written again here: each segment by
    its closest point's parameter, clamped)."""
    p = np.vstack([np.zeros(3), pts]) if np.linalg.norm(pts[0]) > 0 else pts
    best = np.inf
    for a, b in zip(p[:-1], p[1:]):
        t = min(max(np.dot(x - a, b - a) / np.dot(b - a, b - a), 0.0), 1.0)
        best = min(best, np.linalg.norm(x - (a + t * (b - a))))
    return best


def check_followed(arm, res, pts):
    """The independent checks of every step of an "ok" result."""
    legs = np.asarray(res.legs)
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    assert np.all(legs >= lo) and np.all(legs <= hi)
    modes = working_modes(arm, legs, "test")                 # the working branch at these legs
    assert np.allclose(modes, res.poses, atol=1e-8)
    centres = shrm.arm_fk_modules(arm, modes).centers
    for k in range(len(legs)):
        for i in range(arm.n):
            assert polyline_distance(pts, centres[k, i]) <= res.tol_position
    assert np.all(res.angle <= res.tol_angle) and np.all(res.deviation <= res.tol_position)


PAPER6 = arm_of("paper_limits.toml", 6)
L6 = 7.10                   # m, about the centre chain of PAPER6 at legs 1.2 m (its stations' length)


def test_bent_path_followed_and_checked():
    pts = bent_path(L6)
    res = follow_the_leader(PAPER6, pts, np.linspace(0.8 * L6, 1.08 * L6, 3))
    assert res.ok, res.message
    assert len(res.insertion) == 3 and res.step == -1
    check_followed(PAPER6, res, pts)
    assert res.max_deviation <= 1e-4 * float(np.mean(PAPER6.sizes))     # (the fit reaches ~1e-6 m here)
    assert np.all(res.tip_error <= res.tol_position)


def test_numpy_and_compiled_routes_agree():
    pts = bent_path(L6)
    s = np.linspace(0.85 * L6, 1.0 * L6, 3)
    a = follow_the_leader(PAPER6, pts, s, engine="numba")
    b = follow_the_leader(PAPER6, pts, s, engine="numpy")
    assert a.ok and b.ok
    assert np.allclose(a.legs, b.legs, atol=1e-9, rtol=0)


def test_sharp_corner_is_a_deviation_named_by_step_and_module():
    # a right-angle corner at z = 4 m: the chain of centres cannot turn it within 0.15 rad per frame
    pts = np.array([[0, 0, 0.5], [0, 0, 4.0], [4.0, 0, 4.0]])
    res = follow_the_leader(PAPER6, pts, np.linspace(0.8 * L6, 1.1 * L6, 6))
    assert res.status == "deviation" and res.step >= 0 and res.module >= 0
    assert f"step {res.step}" in res.message and f"module {res.module + 1}" in res.message
    assert "\n" not in res.message and len(res.insertion) == res.step


def test_insertion_beyond_the_strokes_is_out_of_reach():
    pts = np.array([[0, 0, z] for z in np.linspace(0.5, 20.0, 40)])
    res = follow_the_leader(PAPER6, pts, [1.0 * L6, 1.7 * L6])         # legs <= 1.8 m: about 1.45 L6 at most
    assert res.status == "deviation" and res.step == 1 and res.module == PAPER6.n - 1
    assert "out of reach" in res.message
    assert np.all(res.legs <= PAPER6.leg_bounds[..., 1])


def test_rps3_arm_follows_through_the_interface():
    arm = arm_of("rps3.toml", 3)
    legs = np.full((3, 3), 1.2)
    c = shrm.arm_fk_modules(arm, working_modes(arm, legs[None], "t")[0]).centers
    length = float(np.sum(np.linalg.norm(np.diff(np.vstack([np.zeros(3), c]), axis=0), axis=1)))
    pts = bent_path(length, radius=10.0)
    res = follow_the_leader(arm, pts, np.linspace(0.9 * length, 1.05 * length, 3), start=legs)
    assert res.ok, res.message
    check_followed(arm, res, pts)


def test_curve_and_bad_input():
    c = LeaderCurve.from_tip_path([[0, 0, 1.0], [0, 1.0, 1.0]])
    assert np.allclose(c.points[0], 0) and c.length == pytest.approx(2.0)
    x, t = c.at(np.array([0.5, 1.5]))
    assert np.allclose(x, [[0, 0, 0.5], [0, 0.5, 1.0]]) and np.allclose(np.linalg.norm(t, axis=-1), 1)
    for bad in ([[0, 0, 1.0], [0, 0, 1.0]], [[0, np.nan, 1.0]], [1.0, 2.0]):
        with pytest.raises(ShrmError) as e:
            follow_the_leader(PAPER6, bad)
        assert "\n" not in str(e.value)
    with pytest.raises(ShrmError, match="insertion"):
        follow_the_leader(PAPER6, bent_path(L6), [100.0])


def test_cli_follow(tmp_path, capsys):
    cfg = tmp_path / "arm.toml"
    data = tomllib.load(open(EXAMPLES / "paper_limits.toml", "rb"))
    lines = [f"{k} = {json.dumps(v)}" for k, v in data.items() if not isinstance(v, (dict, list)) or k == "stroke"]
    lines += [f"[{k}]\n" + "\n".join(f"{a} = {json.dumps(b)}" for a, b in v.items()) for k, v in data.items()
              if isinstance(v, dict)]
    for m in PAPER6.modules:
        lines.append(f"[[modules]]\nL = {m.L}\nl = {m.l}\nlegs = [1.2, 1.2, 1.2]\nrates = [0.5, 0.5, 0.5]")
    cfg.write_text("\n".join(lines) + "\n")
    csv = tmp_path / "tip.csv"
    pts = bent_path(L6)
    csv.write_text("# the tip's path, m\nx,y,z\n" + "\n".join(",".join(f"{v:.17g}" for v in p) for p in pts) + "\n")
    out = tmp_path / "f.json"
    code = main(["follow", str(cfg), "--path", str(csv), "--steps", "3", "--json", "-o", str(out)])
    doc = json.loads(capsys.readouterr().out)
    assert doc == json.loads(out.read_text())
    assert doc["status"] in ("ok", "deviation") and len(doc["steps"]) <= 3 and code == (0 if doc["ok"] else 1)
    assert main(["follow", str(cfg), "--path", str(tmp_path / "none.csv")]) == 2
    assert "no such tip-path file" in capsys.readouterr().err
    csv.write_text("x,y,z\n1,2\n")
    assert main(["follow", str(cfg), "--path", str(csv)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "columns x, y, z" in err


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_hexapod_arm_follows_a_straight_insertion(engine):
    """The four-hexapod arm of examples/hexapods.toml inserted along the z axis up to 1.4 m: on
    that line its modules stand parallel, where the fit has a coordinate the residual does not see
    (the top platform's turn about its own z axis), which made the normal equations singular
    (`shrm follow`: "internal error (LinAlgError ...: Singular matrix)"); FOLLOW_NULL_FLOOR gives
    it no step.  Every step checked independently."""
    if engine == "numba":
        pytest.importorskip("numba")
    arm = shrm.Arm.from_config(shrm.load_config(str(EXAMPLES / "hexapods.toml")))
    pts = np.array([[0.0, 0.0, 1.3], [0.0, 0.0, 1.4]])
    res = follow_the_leader(arm, pts, steps=3, engine=engine)
    assert res.ok, res.message
    assert len(res.legs) == 3
    check_followed(arm, res, pts)


def test_steps_are_bounded(tmp_path, capsys):
    """steps beyond STEPS_MAX (10**6) are one clear line (the CLI: exit 2), not a MemoryError for
    10**11 steps or an hour of fits."""
    from shrm.arm.follow.follow import STEPS_MAX

    for bad in (0, STEPS_MAX + 1, 2.5, True):
        with pytest.raises(ShrmError, match="steps must be an integer between 1 and 1000000") as e:
            follow_the_leader(PAPER6, bent_path(L6), steps=bad)
        assert "\n" not in str(e.value)
    csv = tmp_path / "tip.csv"
    csv.write_text("x,y,z\n0,0,3.5\n0.05,0,3.7\n")
    with pytest.raises(SystemExit) as e:  # (argparse's exit)
        main(["follow", str(EXAMPLES / "paper_limits.toml"), "--path", str(csv), "--steps", "100000000000"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "at most 1000000" in err
