"""arm_ik, shrm ik, shrm path and shrm sweep on an arm mixing 3-leg and 6-leg modules
(examples/mixed_hexapod.toml: two 3-RPS, two 6-UPS; per-leg arrays (..., 4, 6), a 3-RPS
module's last three columns NaN).  The padding never moves and never reaches a norm: an ok
solve has no NaN in a module's own entries and NaN in every padded one.  The hexapods'
all-solutions solver is replaced by the continued stand-in (tests/hexapod_fixtures.py) as in
tests/test_mixed_hexapod_arm.py, to keep this lean."""
import json
import sys

import numpy as np
import pytest

from conftest import EXAMPLES
from hexapod_fixtures import continued_solver
from shrm import arm_ik
from shrm.arm.fk import arm_fk_modules
from shrm.arm.ik import OK
from shrm.arm.model import Arm
from shrm.arm.working_mode import working_modes
from shrm.cli import main
from shrm.errors import ShrmError
from shrm.io.config import load_config

MIXED = str(EXAMPLES / "mixed_hexapod.toml")
#: a known leg change (m) from the example's legs; NaN: the padding
SHIFT = np.array([[0.010, -0.010, 0.005, np.nan, np.nan, np.nan],
                  [0.000, 0.010, -0.010, np.nan, np.nan, np.nan],
                  [0.010, 0.000, -0.010, 0.010, 0.000, -0.010],
                  [0.005, 0.005, 0.000, -0.005, 0.010, 0.000]])


@pytest.fixture(autouse=True)
def solver(monkeypatch):
    monkeypatch.setitem(sys.modules, "shrm.modules.hexapod.fk", continued_solver())


def _without_compile_notice(err):
    from shrm._numba_cache import COMPILE_NOTICE
    return "".join(line for line in err.splitlines(True) if not line.startswith(COMPILE_NOTICE[:30]))


def _stroked(tmp_path):
    """The example with strokes [0.25, 0.36] m and rate_max 0.1 m/s on every leg."""
    text = open(MIXED).read().replace('twist_deg = 0.0', 'twist_deg = 0.0\nstroke = [0.25, 0.36]\nrate_max = 0.1')
    path = tmp_path / "stroked.toml"
    path.write_text(text)
    return str(path)


def _padding_kept(arm, a):
    """Every padded entry NaN, every module's own entry finite."""
    return np.isnan(a[..., ~arm.leg_mask]).all() and np.isfinite(a[..., arm.leg_mask]).all()


def test_arm_ik_round_trip_of_a_known_pose(engine=None):  # (the reference: no compiled solver serves two types)
    arm = Arm.from_config(load_config(MIXED))
    known = arm.legs + SHIFT
    poses = working_modes(arm, known[None], "test")[0]
    target = arm_fk_modules(arm, poses[None]).platform2world[0, -1]
    r = arm_ik(arm, target, engine=engine)
    assert int(r.status) == OK and not bool(r.restarted)
    assert float(r.position_error) <= 1e-10 and float(r.orientation_error) <= 1e-10
    assert _padding_kept(arm, r.legs) and _padding_kept(arm, r.poses) and not r.at_limit[~arm.leg_mask].any()
    # the working branch: the poses are the working modes at the result's legs, which reach the target
    again = working_modes(arm, r.legs[None], "test")[0]
    assert np.allclose(again[arm.leg_mask], r.poses[arm.leg_mask], atol=1e-9)
    end = arm_fk_modules(arm, again[None]).platform2world[0, -1]
    assert np.abs(end - target).max() <= 1e-9
    # from the known legs: those legs back, on the working branch (no step)
    back = arm_ik(arm, target, known, engine=engine)
    assert int(back.status) == OK and int(back.iterations) == 0
    assert np.array_equal(back.legs, known, equal_nan=True) and not back.other_branch.any()
    # whatever the padding of the start holds, it is no leg: the same solve
    junk = arm_ik(arm, target, np.where(arm.leg_mask, arm.legs, 7.0), engine=engine)
    assert np.array_equal(junk.legs, r.legs, equal_nan=True) and int(junk.iterations) == int(r.iterations)


def test_arm_ik_batch_stays_in_per_module_strokes(tmp_path):
    arm = Arm.from_config(load_config(_stroked(tmp_path)))
    assert arm.strokes.shape == (4, 6, 2) and np.isnan(arm.strokes[:2, 3:]).all()
    assert np.isnan(arm.rate_limits[:2, 3:]).all() and (arm.rate_limits[arm.leg_mask] == 0.1).all()
    rng = np.random.default_rng(3)
    legs = np.where(arm.leg_mask, rng.uniform(0.27, 0.34, (3, 4, 6)), np.nan)
    targets = arm_fk_modules(arm, working_modes(arm, legs, "test")).platform2world[:, -1]
    r = arm_ik(arm, targets, engine="numpy")
    assert (r.status == OK).all() and _padding_kept(arm, r.legs)
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    assert ((r.legs >= lo) & (r.legs <= hi))[..., arm.leg_mask].all()
    start = np.array(arm.legs)
    start[2, 1] = 0.4
    with pytest.raises(ShrmError, match="start leg r2 of module 3 = 0.4 m lies outside its stroke"):
        arm_ik(arm, targets[0], start)


def test_strokes_of_a_mixed_arm_are_checked_on_the_real_legs_only():
    cfg = load_config(MIXED)
    base = Arm.from_config(cfg)
    rows = [[(0.2, 0.4)] * m.dof for m in base.modules]
    arm = Arm(base.modules, base.twist_angles, base.materials, strokes=rows, legs=base.legs)
    assert np.isnan(arm.strokes[0, 3:]).all() and (arm.strokes[3, :, 1] == 0.4).all()
    rows[3][5] = (0.4, 0.3)
    with pytest.raises(ShrmError, match="r_min < r_max; module 4 leg r6"):
        Arm(base.modules, base.twist_angles, base.materials, strokes=rows)


def test_a_path_of_a_few_samples_and_its_csv(tmp_path):
    from shrm.arm.path import arm_path
    from shrm.arm.path.io import read_path, write_path

    arm = Arm.from_config(load_config(_stroked(tmp_path)))
    start = working_modes(arm, arm.legs[None], "test")[0]
    end = arm_fk_modules(arm, start[None]).platform2world[0, -1]
    targets = np.array([end[:3, 3] + [0.004 * k, -0.003 * k, 0.0] for k in range(3)])
    p = arm_path(arm, targets)
    assert p.ok and _padding_kept(arm, p.legs) and _padding_kept(arm, p.rates)
    assert p.duration > 0 and np.nanmax(p.rate_ratio) == pytest.approx(1.0)
    write_path(tmp_path / "p.csv", p)
    text = (tmp_path / "p.csv").read_text()
    assert "m1_r3_m," in text and "m1_r4" not in text and "m3_u6_m," in text and "nan" not in text.lower()
    back = read_path(tmp_path / "p.csv")
    assert np.array_equal(back.legs, p.legs, equal_nan=True) and np.array_equal(back.rates, p.rates, equal_nan=True)
    write_path(tmp_path / "p.json", p)
    doc = json.loads((tmp_path / "p.json").read_text())
    assert doc["dofs"] == [3, 3, 6, 6] and doc["legs_m"][0][0][3] is None
    assert np.array_equal(read_path(tmp_path / "p.json").poses, p.poses, equal_nan=True)


def test_a_sweep_of_a_few_samples_into_zarr(tmp_path):
    import zarr

    from shrm.sweep import run_sweep

    out = tmp_path / "m.zarr"
    rep = run_sweep(MIXED, 4, out, chunk=2, workers=0, method="sobol")
    assert rep.status == {"ok": 4}
    g = zarr.open_group(str(out), mode="r")
    legs, poses = g["legs"][:], g["poses"][:]
    assert legs.shape == (4, 4, 6) and np.isnan(legs[:, :2, 3:]).all() and np.isfinite(legs[:, 2:]).all()
    assert np.isnan(poses[:, :2, 3:]).all() and np.isfinite(g["cond"][:]).all()
    assert g.attrs["leg_min"][0][3] is None and "NaN beyond a module's dof" in g["legs"].attrs["meaning"]
    from shrm.sweep.fields import map_field
    from shrm.sweep.map import open_map

    f = map_field(open_map(out), "sigma_min")  # (what shrm plot-map draws: no NaN of the padding reaches it)
    assert len(f.values) == 4 and np.isfinite(f.values).all()


def test_a_sweep_grid_counts_the_real_legs():
    from shrm.sweep.sampling import sample_chunk
    from shrm.sweep.settings import sweep_settings

    s = sweep_settings(load_config(MIXED))
    assert s.leg_min.shape == (4, 6) and np.isnan(s.leg_min[:2, 3:]).all()
    last = 2 ** 18 // 4 - 1  # (2 points on each of the 18 legs, in chunks of 4: the last chunk)
    legs = sample_chunk(s.leg_min, s.leg_max, "grid", 0, last, 4, 2 ** 18)
    assert legs.shape == (4, 4, 6) and np.isnan(legs[:, :2, 3:]).all()
    assert np.array_equal(legs[-1][~np.isnan(legs[-1])], s.leg_max[~np.isnan(s.leg_max)])
    with pytest.raises(ShrmError, match="grid"):
        sample_chunk(s.leg_min, s.leg_max, "grid", 0, 0, 4, 2 ** 24)  # (k^24: the padding counted)


def test_shrm_ik_and_path_rows_exit_0(tmp_path, capsys):
    assert main(["ik", MIXED, "--target", "0.11", "-0.02", "1.16", "--json"]) == 0
    out = capsys.readouterr().out
    doc = json.loads(out)
    assert doc["ok"] and "NaN" not in out
    assert [len(m["legs"]) for m in doc["modules"]] == [3, 3, 6, 6]
    assert [len(m["pose_hint"]) for m in doc["modules"]] == [3, 3, 6, 6]
    assert main(["ik", MIXED, "--target", "0.11", "-0.02", "1.16", "--rpy", "3", "-4", "2"]) == 0
    text = capsys.readouterr().out
    assert "nan" not in text.lower() and text.count(" working ") == 4
    assert main(["path", MIXED, "--line", "0.100", "-0.022", "1.174", "--to", "0.104", "-0.021", "1.17",
                 "--steps", "2", "-o", str(tmp_path / "p.csv")]) == 0
    assert "status: ok 3" in capsys.readouterr().out


@pytest.mark.parametrize("args, says", [
    (["ik", MIXED, "--target", "0.11", "-0.02", "1.16", "--tol-position", "1e-30"], "tol_position"),
    (["sweep", MIXED, "--samples", "4", "-o", "unused.zarr", "--leg-min", "0.5", "--leg-max", "0.4"], "leg_min"),
    (["path", MIXED, "--line", "0", "0", "1.2", "--steps", "2"], "--to")])
def test_bad_input_on_a_mixed_arm_is_one_line_exit_2(capsys, args, says):
    assert main(args) == 2
    err = _without_compile_notice(capsys.readouterr().err)
    assert err.count("\n") == 1 and says in err
