"""The fastest timing of a path under leg force and rate limits (shrm.arm.path.optimal_timing;
docs/dynamics.md, "Timing under force limits"): the force split exact, the limits held and
active, bad inputs one line."""
import sys
from pathlib import Path

import numpy as np
import pytest

from shrm.arm.path.optimal_timing import force_coefficients, optimal_timing, path_spline
from shrm.dynamics import inverse_dynamics
from shrm.errors import ShrmError
from test_dynamics import _arm
from test_dynamics_pinocchio import documented_inertia

pytest.importorskip("toppra")

ROOT = Path(__file__).resolve().parents[1]
#: 1 (relative to the largest force).  a s_ddot + b s_dot^2 + c against inverse_dynamics at the
#: same state: both exact, rounding only (measured 4e-15).
SPLIT_REL = 1e-12
#: 1.  A limit is active where its ratio is within this of 1 (toppra's LPs: ~1e-9).
ACTIVE_TOL = 1e-6


@pytest.fixture(scope="module")
def paper():
    """The paper's arm, the documented inertia model (docs/dynamics.md, Pinocchio), its load and
    a short curved leg path (13 samples, legs within 4 cm of the config's) with its poses."""
    cfg, arm, legs0 = _arm("paper.toml")
    s = np.linspace(0.0, 1.0, 13)[:, None, None]
    d1 = np.array([0.04, -0.03, 0.02])[None, None, :] * np.linspace(1.0, 0.5, arm.n)[None, :, None]
    legs = legs0 + d1 * s + 0.01 * np.sin(np.pi * s) * np.array([1.0, 0.0, -1.0])
    poses = arm.per_module(lambda m, _, r: m.continuation(r)[0], legs, tail=(arm.dof,))
    return arm, documented_inertia(arm), np.r_[cfg.force, cfg.torque], legs, poses


def test_force_split_is_exact(paper):
    arm, inert, load, legs, poses = paper
    _, q, q1, q2 = path_spline(legs)
    a, b, c = force_coefficients(arm, inert, legs, poses, q1, q2, load)
    rng = np.random.default_rng(28)
    sd, sdd = rng.uniform(0.5, 5.0, (13, 1, 1)), rng.uniform(-50.0, 50.0, (13, 1, 1))
    F = inverse_dynamics(arm, q, q1 * sd, q1 * sdd + q2 * sd ** 2, inert, load=load, poses=poses).leg_forces
    assert np.abs(a).max() > 1.0 and np.abs(b).max() > 0.01       # both terms matter
    assert np.abs(F - (a * sdd + b * sd ** 2 + c)).max() <= SPLIT_REL * np.abs(F).max()


@pytest.mark.parametrize("rate_max", [0.5, 0.15, 0.05])   # forces bind, both, rates bind
def test_fastest_timing_holds_the_limits_and_one_is_active_on_every_sample(paper, rate_max):
    arm, inert, load, legs, poses = paper
    static = np.abs(inverse_dynamics(arm, legs, 0 * legs, 0 * legs, inert, load=load, poses=poses).leg_forces).max()
    res = optimal_timing(arm, legs, poses, inert, 1.25 * static, rate_max=rate_max, load=load)
    assert res.ok and res.duration > 0
    assert res.force_ratio.max() <= 1 + ACTIVE_TOL and res.rate_ratio.max() <= 1 + ACTIVE_TOL
    f, r, on = res.force_ratio, res.rate_ratio, lambda x: x >= 1 - ACTIVE_TOL
    # time-optimal (TOPP-RA on the samples): on every segment k -> k + 1 a limit is active at its
    # start or end with the segment's acceleration, or s_dot at its end is the largest from
    # which the rest can still be timed (the switch to braking lies inside the segment)
    seg = on(f[0, :-1]) | on(f[1, 1:]) | on(r[:-1]) | on(r[1:]) | on(res.s_dot[1:] / np.maximum(res.s_dot_max[1:], 1e-300))
    assert seg.all(), (f, r, res.s_dot / res.s_dot_max)
    per_sample = on(f.max(0)) | on(r)
    assert per_sample.sum() >= 2 * len(r) // 3, per_sample      # measured: 10, 10, 11 of 13 samples
    if rate_max > 0.1:
        assert on(f[0, 0]) and on(f[1, -1])                      # full thrust, full brake
    else:
        assert on(r[1:-1]).all()                                 # the rates bind throughout
    assert res.forces.shape == legs.shape and res.s_dot[0] == 0 and res.s_dot[-1] == 0
    # without the force limit only the rates bind: faster
    free = optimal_timing(arm, legs, poses, inert, np.inf, rate_max=rate_max, load=load)
    assert free.duration <= res.duration and free.ok


@pytest.mark.parametrize("kw, msg", [
    (dict(force_max=-1.0), "force_max"),
    (dict(force_max=1.0), "at rest the leg forces exceed force_max"),
    (dict(force_max=None), "force_max (N, > 0) is needed"),
    (dict(force_max=1e4, rate_max=0.0), "rate_max"),
    (dict(force_max=1e4, samples=2), "N >= 3 (from rest to rest)"),
])
def test_bad_inputs_one_line(paper, kw, msg):
    arm, inert, load, legs, poses = paper
    k = kw.pop("samples", len(legs))
    with pytest.raises(ShrmError, match=msg.replace("(", r"\(").replace(")", r"\)")) as e:
        optimal_timing(arm, legs[:k], poses[:k], inert, load=load, **kw)
    assert "\n" not in str(e.value)


def test_legs_that_do_not_move_one_line(paper):
    arm, inert, load, legs, poses = paper
    with pytest.raises(ShrmError, match="do not move"):
        optimal_timing(arm, legs[[0, 0, 0]], poses[[0, 0, 0]], inert, 1e4, rate_max=0.5)


def test_cli_force_max_needs_the_configs_inertia(capsys):
    from shrm.cli import main

    line = ["--line", "0.5", "0.5", "3.5", "--to", "0.55", "0.5", "3.45", "--steps", "4"]
    assert main(["path", str(ROOT / "examples" / "paper_limits.toml"), *line, "--force-max", "400"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("shrm: error: --force-max needs the config's inertia model") and "\n" not in err


def test_cli_force_max_times_the_path(capsys, monkeypatch, tmp_path):
    """With an inertia model (the config's keys come with the config's dynamics; here the
    documented model is given in its place) the path is timed under force_max and rate_max."""
    import shrm.arm.path.cli as path_cli
    from shrm.cli import main

    cfg_file = ROOT / "examples" / "paper_limits.toml"
    cfg, arm, _ = _arm("paper_limits.toml")
    monkeypatch.setattr(path_cli, "config_inertia", lambda c: (documented_inertia(arm), np.r_[cfg.force, cfg.torque]))
    line = ["--line", "0.5", "0.5", "3.5", "--to", "0.55", "0.5", "3.45", "--steps", "6", "--engine", "numpy"]
    out = tmp_path / "p.csv"
    assert main(["path", str(cfg_file), *line, "--force-max", "400", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "the fastest timing under --force-max and rate_max" in text
    assert "forces within their limit: yes" in text, text
    assert main(["path", str(cfg_file), *line, "--force-max", "400", "--duration", "2"]) == 2
    assert "does not take --duration" in capsys.readouterr().err


def test_missing_toppra_one_line(paper, monkeypatch):
    from shrm.errors import MissingExtraError

    arm, inert, load, legs, poses = paper
    monkeypatch.setitem(sys.modules, "toppra", None)
    with pytest.raises(MissingExtraError, match=r"toppra>=0.6.10 is not installed; install it with: pip install 'shrm\[dynamics\]'"):
        optimal_timing(arm, legs, poses, inert, 1e4, rate_max=0.5)


def test_cli_reads_the_configs_inertia_model():
    """--force-max takes the config's own inertia model (examples/paper_dynamics.toml: a 2 kg
    payload, the modules' plates and legs) and the config's end load."""
    from shrm.arm.path.cli import config_inertia
    from shrm.dynamics import ArmInertia

    inertia, load = config_inertia(ROOT / "examples" / "paper_dynamics.toml")
    assert isinstance(inertia, ArmInertia)
    assert inertia.payload.mass == 2.0 and len(inertia.modules) == 4
    assert np.array_equal(load, [-30.0, -30.0, -50.0, 0.0, 0.0, 0.0])
