"""Stroke limits and leg rate limits: the config keys ``stroke`` and ``rate_max`` (top level and
per module), their checks, the Arm's ``strokes``, ``rate_limits``, ``legs`` and ``leg_bounds``,
the sweep's default range and the CLI's one-line errors."""
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import Arm, ModuleConfig, UpsPsRps, load_config, parse_config
from shrm.errors import ShrmError
from shrm.sweep.run import _canonical
from shrm.sweep.settings import STROKE_FRACTION_DEFAULT, sweep_settings

MOD = {"L": 1.0, "l": 0.8, "legs": [1.0, 1.1, 1.2]}
PER_LEG = [[0.9, 1.1], [1.0, 1.3], [1.1, 1.5]]


def _cfg(top=None, **module):
    """A config of two modules: ``module`` keys on the first, ``top`` keys at top level."""
    return {**(top or {}), "modules": [{**MOD, **module}, dict(MOD)]}


# -- parsing ------------------------------------------------------------------------------

def test_no_limits_anywhere_gives_none():
    cfg = parse_config({"modules": [MOD]})
    assert cfg.modules[0].stroke is None and cfg.modules[0].rate_max is None


def test_top_level_pair_is_every_leg_of_every_module():
    cfg = parse_config(_cfg({"stroke": [0.8, 1.6], "rate_max": 0.5}))
    for m in cfg.modules:
        assert m.stroke == ((0.8, 1.6),) * 3
        assert m.rate_max == (0.5, 0.5, 0.5)
        assert all(isinstance(x, float) for pair in m.stroke for x in pair)


def test_top_level_per_leg_form():
    cfg = parse_config(_cfg({"stroke": PER_LEG, "rate_max": [0.1, 0.2, 0.3]}))
    assert cfg.modules[1].stroke == ((0.9, 1.1), (1.0, 1.3), (1.1, 1.5))
    assert cfg.modules[1].rate_max == (0.1, 0.2, 0.3)


def test_module_value_overrides_the_top_level_one():
    cfg = parse_config(_cfg({"stroke": [0.8, 1.6], "rate_max": 0.5}, stroke=PER_LEG, rate_max=[1, 2, 3]))
    first, second = cfg.modules
    assert first.stroke == tuple(tuple(p) for p in PER_LEG) and first.rate_max == (1.0, 2.0, 3.0)
    assert second.stroke == ((0.8, 1.6),) * 3 and second.rate_max == (0.5,) * 3
    # each key on its own: a module stroke keeps the top-level rate_max
    cfg = parse_config({"rate_max": 0.5, "modules": [{**MOD, "stroke": [0.9, 1.3]}]})
    assert cfg.modules[0].stroke == ((0.9, 1.3),) * 3 and cfg.modules[0].rate_max == (0.5,) * 3


def test_every_module_its_own_limits_without_a_default():
    data = {"modules": [{**MOD, "stroke": [0.5, 1.5], "rate_max": 1.0},
                        {**MOD, "stroke": PER_LEG, "rate_max": [1, 1, 2]}]}
    cfg = parse_config(data)
    assert cfg.modules[0].stroke == ((0.5, 1.5),) * 3
    assert cfg.modules[1].rate_max == (1.0, 1.0, 2.0)


def test_python_sequences_and_numpy_values_are_accepted():
    cfg = parse_config({"modules": [{**MOD, "stroke": (np.float32(0.5), np.array(1.5)),
                                     "rate_max": np.array([1.0, 2.0, 3.0])}]})
    assert cfg.modules[0].stroke == ((0.5, 1.5),) * 3 and cfg.modules[0].rate_max == (1.0, 2.0, 3.0)


def test_limits_on_the_bounds_are_inside():
    # legs (1.0, 1.1, 1.2) exactly on r_min / r_max; rates exactly at -rate_max and +rate_max
    cfg = parse_config({"modules": [{**MOD, "stroke": [[1.0, 1.1], [1.1, 1.2], [0.9, 1.2]],
                                     "rates": [-0.5, 0.5, 0.0], "rate_max": 0.5}]})
    assert cfg.modules[0].stroke[0] == (1.0, 1.1) and cfg.modules[0].rates == (-0.5, 0.5, 0.0)


def test_configs_without_the_keys_are_unchanged():
    cfg = load_config(EXAMPLES / "paper.toml")
    assert all(m.stroke is None and m.rate_max is None for m in cfg.modules)
    # the sweep store's copy of the config (part of its identity) has no new keys
    assert all("stroke" not in m and "rate_max" not in m for m in _canonical(cfg)["modules"])
    with_limits = _canonical(parse_config({"stroke": [0.5, 1.5], "modules": [MOD]}))
    assert with_limits["modules"][0]["stroke"] == ((0.5, 1.5),) * 3
    assert "rate_max" not in with_limits["modules"][0]


@pytest.mark.parametrize("data,match", [
    # the forms
    (_cfg({"stroke": 1.0}), r"^stroke: expected \[r_min, r_max\] or one per leg"),
    (_cfg({"stroke": [1.0, 1.2, 1.4]}), r"^stroke: expected \[r_min, r_max\]"),
    (_cfg(stroke=[[0.9, 1.1], [1.0, 1.3]]), r"^modules\[1\].stroke: expected \[r_min, r_max\]"),
    (_cfg(stroke=[0.9, [1.0, 1.3]]), r"^modules\[1\].stroke: expected \[r_min, r_max\]"),
    (_cfg(stroke=[[0.9, 1.1], [1.0, 1.3], [1.1]]), r"^modules\[1\].stroke\[2\]: expected a list of 2 numbers"),
    (_cfg(stroke="0.9, 1.3"), r"^modules\[1\].stroke: expected \[r_min, r_max\]"),
    (_cfg(stroke=np.array(PER_LEG)), r"^modules\[1\].stroke: expected .* got an array of shape \(3, 2\)"),
    # the numbers
    (_cfg({"stroke": [float("nan"), 1.3]}), r"^stroke\[0\]: must be finite, got nan"),
    (_cfg(stroke=[0.9, float("inf")]), r"^modules\[1\].stroke\[1\]: must be finite, got inf"),
    (_cfg(stroke=[True, 1.3]), r"^modules\[1\].stroke\[0\]: expected a number, got True"),
    (_cfg(stroke=[0.0, 1.3]), r"^modules\[1\].stroke\[0\]: must be positive, got 0.0"),
    (_cfg(stroke=[-0.5, 1.3]), r"^modules\[1\].stroke\[0\]: must be positive, got -0.5"),
    (_cfg({"stroke": [1.3, 0.9]}), r"^stroke: r_min must be below r_max, got \[1.3, 0.9\] m"),
    (_cfg(stroke=[1.0, 1.0]), r"^modules\[1\].stroke: r_min must be below r_max, got \[1.0, 1.0\] m"),
    (_cfg(stroke=[[0.9, 1.1], [1.3, 1.0], [1.1, 1.5]]),
     r"^modules\[1\].stroke\[1\]: r_min must be below r_max \(leg r2\), got \[1.3, 1.0\] m"),
    (_cfg({"rate_max": 0.0}), r"^rate_max: must be positive, got 0.0"),
    (_cfg(rate_max=-1), r"^modules\[1\].rate_max: must be positive, got -1.0"),
    (_cfg(rate_max=[1.0, float("nan"), 1.0]), r"^modules\[1\].rate_max\[1\]: must be finite, got nan"),
    (_cfg(rate_max=[1.0, 2.0]), r"^modules\[1\].rate_max: expected a list of 3 numbers"),
    (_cfg(rate_max="fast"), r"^modules\[1\].rate_max: expected a number, got 'fast'"),
    # the legs and rates against the limits: module, leg, values and where the limit came from
    (_cfg({"stroke": [0.9, 1.15]}),
     r"^modules\[1\].legs: leg r3 = 1.2 m is outside its stroke \[0.9, 1.15\] m \(the top-level stroke\)$"),
    (_cfg(stroke=PER_LEG, legs=[1.0, 0.95, 1.2]),
     r"^modules\[1\].legs: leg r2 = 0.95 m is outside its stroke \[1.0, 1.3\] m \(modules\[1\].stroke\)$"),
    ({"stroke": [0.5, 2.0], "modules": [MOD, {**MOD, "stroke": [1.05, 1.3]}]},
     r"^modules\[2\].legs: leg r1 = 1.0 m is outside its stroke \[1.05, 1.3\] m \(modules\[2\].stroke\)$"),
    (_cfg({"rate_max": 0.5}, rates=[0.1, -0.6, 0.0]),
     r"^modules\[1\].rates: leg r2 rate -0.6 m/s exceeds its rate_max 0.5 m/s \(\|rate\| <= rate_max; "
     r"the top-level rate_max\)$"),
    (_cfg(rates=[0.1, 0.2, 0.35], rate_max=[1, 1, 0.3]),
     r"^modules\[1\].rates: leg r3 rate 0.35 m/s exceeds its rate_max 0.3 m/s .*modules\[1\].rate_max\)$"),
    # some modules with limits, others without
    (_cfg(stroke=[0.5, 1.5]), r"^modules\[2\]: no stroke, while modules\[1\] has one; give every module a stroke"),
    ({"modules": [MOD, {**MOD, "rate_max": 1.0}]}, r"^modules\[1\]: no rate_max, while modules\[2\] has one"),
    # unknown keys are still rejected
    (_cfg({"strokes": [0.5, 1.5]}), r"^config: unknown key 'strokes'"),
    (_cfg(rate_min=0.1), r"^modules\[1\]: unknown key 'rate_min' \(allowed: .*rate_max.*stroke"),
])
def test_bad_limits_name_the_key(data, match):
    with pytest.raises(ShrmError, match=match):
        parse_config(data)


# -- the Arm ------------------------------------------------------------------------------

N = 2
MODULES = (UpsPsRps(1.0, 0.8), UpsPsRps(0.9, 0.7))
STROKES = np.array([PER_LEG, [[0.8, 1.2]] * 3])
LEGS = np.array([[1.0, 1.1, 1.2], [0.9, 1.0, 1.1]])


def test_arm_without_limits():
    arm = Arm.alternating(MODULES)
    assert arm.strokes is None and arm.rate_limits is None and arm.legs is None
    assert arm.leg_bounds.shape == (N, 3, 2)
    assert (arm.leg_bounds[..., 0] == 0).all() and np.isposinf(arm.leg_bounds[..., 1]).all()


def test_arm_keeps_read_only_copies():
    strokes, rates, legs = STROKES.copy(), np.full((N, 3), 0.5), LEGS.copy()
    arm = Arm.alternating(MODULES, strokes=strokes, rate_limits=rates, legs=legs)
    strokes[0, 0, 0] = rates[0, 0] = legs[0, 0] = 99.0  # the caller's arrays are not the arm's
    assert arm.strokes[0, 0, 0] == 0.9 and arm.rate_limits[0, 0] == 0.5 and arm.legs[0, 0] == 1.0
    for a in (arm.strokes, arm.rate_limits, arm.legs, arm.leg_bounds):
        assert a.dtype == np.float64 and not a.flags.writeable
        with pytest.raises(ValueError):
            a[0, 0] = 1.0
    np.testing.assert_array_equal(arm.leg_bounds, STROKES)
    # lists are accepted, and an arm with limits still groups and evaluates its modules
    listed = Arm(MODULES, arm.twist_angles, strokes=STROKES.tolist(), legs=LEGS.tolist())
    np.testing.assert_array_equal(listed.strokes, STROKES)
    assert len(listed.groups) == 1
    poses = np.array([[1.0, 0.05, 0.1], [0.9, -0.05, 0.0]])
    np.testing.assert_array_equal(listed.transforms(poses), Arm.alternating(MODULES).transforms(poses))


def test_arm_equality_compares_the_arrays():
    a = Arm.alternating(MODULES, strokes=STROKES, legs=LEGS)
    assert a == Arm.alternating(MODULES, strokes=STROKES.copy(), legs=LEGS.tolist())
    assert a != Arm.alternating(MODULES, strokes=STROKES + 0.01, legs=LEGS)
    assert a != Arm.alternating(MODULES, legs=LEGS)
    assert Arm.alternating(MODULES) == Arm.alternating(MODULES)


def test_alternating_limits_are_keyword_only():
    arm = Arm.alternating(MODULES, np.deg2rad(45.0), None, strokes=STROKES, rate_limits=np.ones((N, 3)))
    assert arm.twist_angles == Arm.alternating(MODULES, np.deg2rad(45.0)).twist_angles
    np.testing.assert_array_equal(arm.rate_limits, np.ones((N, 3)))
    with pytest.raises(TypeError):
        Arm.alternating(MODULES, 0.5, None, STROKES)


@pytest.mark.parametrize("kw,match", [
    (dict(strokes=STROKES[:, :, 0]), r"^Arm: strokes must have shape \(2, 3, 2\) \(module, leg, \[r_min, r_max\] in m\), "
                                     r"got \(2, 3\)$"),
    (dict(strokes=STROKES[:1]), r"^Arm: strokes must have shape \(2, 3, 2\)"),
    (dict(strokes=[[[0.9, "a"]] * 3] * 2), r"^Arm: strokes must be real numbers"),
    (dict(strokes=np.where(np.arange(12).reshape(N, 3, 2) == 9, np.nan, STROKES)),
     r"^Arm: strokes must be finite; module 2 leg r2 has \[0.8, nan\]$"),
    (dict(strokes=np.where(np.arange(12).reshape(N, 3, 2) == 2, 0.0, STROKES)),
     r"^Arm: strokes must have r_min > 0; module 1 leg r2 has \[0.0, 1.3\] m$"),
    (dict(strokes=np.where(np.arange(12).reshape(N, 3, 2) == 10, 1.2, STROKES)),
     r"^Arm: strokes must have r_min < r_max; module 2 leg r3 has \[1.2, 1.2\] m$"),
    (dict(rate_limits=np.ones(3)), r"^Arm: rate_limits must have shape \(2, 3\) \(module, leg in m/s\), got \(3,\)$"),
    (dict(rate_limits=[[1, 1, 1], [1, np.inf, 1]]), r"^Arm: rate_limits must be finite; module 2 leg r2 has inf$"),
    (dict(rate_limits=[[1, 1, 0], [1, 1, 1]]), r"^Arm: rate_limits must be positive; module 1 leg r3 has 0.0 m/s$"),
    (dict(legs=LEGS.T), r"^Arm: legs must have shape \(2, 3\) \(module, leg in m\), got \(3, 2\)$"),
    (dict(legs=[[1, 1, 1], [1, -1, 1]]), r"^Arm: legs must be positive; module 2 leg r2 has -1.0 m$"),
    (dict(legs=np.ones((N, 3), dtype=bool)), r"^Arm: legs must be real numbers, got booleans$"),
    (dict(strokes=STROKES, legs=[[1.0, 1.1, 1.2], [0.9, 1.25, 1.1]]),
     r"^Arm: legs must lie inside the strokes; module 2 leg r2 = 1.25 m is outside \[0.8, 1.2\] m$"),
])
def test_arm_rejects_bad_limits(kw, match):
    with pytest.raises(ShrmError, match=match):
        Arm.alternating(MODULES, **kw)


# -- from_config --------------------------------------------------------------------------

def test_from_config_round_trip():
    data = {"stroke": [0.8, 1.2], "rate_max": 0.5,
            "modules": [{**MOD, "stroke": PER_LEG, "rate_max": [1, 2, 3]}, {"L": 0.9, "l": 0.7, "legs": LEGS[1].tolist()}]}
    cfg = parse_config(data)
    arm = Arm.from_config(cfg)
    np.testing.assert_array_equal(arm.strokes, STROKES)
    np.testing.assert_array_equal(arm.leg_bounds, [m.stroke for m in cfg.modules])
    np.testing.assert_array_equal(arm.rate_limits, [[1, 2, 3], [0.5, 0.5, 0.5]])
    np.testing.assert_array_equal(arm.legs, [m.legs for m in cfg.modules])
    assert arm == Arm.alternating(MODULES, strokes=STROKES, rate_limits=[[1, 2, 3], [0.5] * 3], legs=LEGS)


def test_from_config_without_limits_gives_the_legs_only():
    cfg = load_config(EXAMPLES / "paper.toml")
    arm = Arm.from_config(cfg)
    assert arm.strokes is None and arm.rate_limits is None
    np.testing.assert_array_equal(arm.legs, [m.legs for m in cfg.modules])
    assert np.isposinf(arm.leg_bounds[..., 1]).all()


def test_from_config_of_hand_built_modules_with_some_strokes():
    mods = (ModuleConfig(module=UpsPsRps(1.0, 0.8), legs=(1.0, 1.1, 1.2), stroke=((0.5, 1.5),) * 3),
            ModuleConfig(module=UpsPsRps(0.9, 0.7), legs=(0.9, 1.0, 1.1)))
    cfg = parse_config({"modules": [MOD, MOD]}).replace(modules=mods)
    with pytest.raises(ShrmError, match=r"^Arm.from_config: modules\[2\] has no stroke while others have"):
        Arm.from_config(cfg)
    # a hand-built stroke that the legs leave is caught by the Arm
    bad = cfg.replace(modules=(mods[0], ModuleConfig(module=UpsPsRps(0.9, 0.7), legs=(0.9, 1.0, 1.6), stroke=((0.5, 1.5),) * 3)))
    with pytest.raises(ShrmError, match=r"^Arm: legs must lie inside the strokes; module 2 leg r3 = 1.6 m"):
        Arm.from_config(bad)


# -- the sweep's default range ------------------------------------------------------------

def test_sweep_default_range_is_the_strokes():
    cfg = parse_config({"stroke": [0.8, 1.2], "modules": [{**MOD, "stroke": PER_LEG}, MOD]})
    s = sweep_settings(cfg)
    np.testing.assert_array_equal(s.leg_min, [[0.9, 1.0, 1.1], [0.8, 0.8, 0.8]])
    np.testing.assert_array_equal(s.leg_max, [[1.1, 1.3, 1.5], [1.2, 1.2, 1.2]])


def test_sweep_table_and_options_win_over_the_strokes_each_on_its_own():
    data = {"stroke": [0.8, 1.6], "modules": [MOD], "sweep": {"leg_max": 1.4}}
    s = sweep_settings(parse_config(data))
    np.testing.assert_array_equal(s.leg_min, [[0.8] * 3])  # from the stroke
    np.testing.assert_array_equal(s.leg_max, [[1.4] * 3])  # from the table
    s = sweep_settings(parse_config(data), leg_min=0.95)
    np.testing.assert_array_equal(s.leg_min, [[0.95] * 3])
    np.testing.assert_array_equal(s.leg_max, [[1.4] * 3])


def test_sweep_default_without_strokes_is_unchanged():
    cfg = load_config(EXAMPLES / "paper.toml")
    legs = np.array([m.legs for m in cfg.modules])
    s = sweep_settings(cfg)
    np.testing.assert_array_equal(s.leg_min, legs * (1 - STROKE_FRACTION_DEFAULT))
    np.testing.assert_array_equal(s.leg_max, legs * (1 + STROKE_FRACTION_DEFAULT))


# -- the CLI ------------------------------------------------------------------------------

def run(*args):
    return subprocess.run([sys.executable, "-m", "shrm", *args], capture_output=True, text=True)


@pytest.mark.parametrize("lines,match", [
    ("stroke = [1.3, 0.9]\n", "stroke: r_min must be below r_max, got [1.3, 0.9] m"),
    ("rate_max = -1.0\n", "rate_max: must be positive, got -1.0"),
    ("stroke = [0.9, 1.1]\n", "modules[1].legs: leg r3 = 1.2 m is outside its stroke [0.9, 1.1] m"),
])
def test_cli_bad_stroke_exits_2_with_one_line(tmp_path, lines, match):
    f = tmp_path / "bad.toml"
    f.write_text(lines + "[[modules]]\nL = 1.0\nl = 0.8\nlegs = [1.0, 1.1, 1.2]\n")
    p = run("solve", str(f))
    assert p.returncode == 2
    assert "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    assert match in p.stderr


def test_cli_solve_with_limits_prints_the_same_document(tmp_path):
    # the limits constrain nothing in `shrm solve`: its JSON is that of the config without them
    text = (EXAMPLES / "paper.toml").read_text()
    f = tmp_path / "limited.toml"
    f.write_text(text.replace('twist_deg = 60.0\n', 'twist_deg = 60.0\nstroke = [0.6, 1.7]\nrate_max = 0.5\n', 1))
    assert "stroke" in f.read_text()
    plain, limited = run("solve", str(EXAMPLES / "paper.toml"), "--json"), run("solve", str(f), "--json")
    assert plain.returncode == 0 and limited.returncode == 0, limited.stderr
    assert json.loads(limited.stdout) == json.loads(plain.stdout)
