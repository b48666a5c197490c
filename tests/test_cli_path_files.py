"""Bad path files, output files and huge configs at the command line: one clear line, exit 2.

``shrm view --path`` with infinite, NaN or decreasing times or NaN targets (was: accepted, or a
traceback); ``shrm path -o`` onto a file that is not a path file (was: replaced, and checked only
after the solve); ``--duration`` (was: "fastest timing" printed for a scaled timing); configs
with lengths near the double range (was: four RuntimeWarnings before the error line).

Pinned numbers: the rate limit 0.5 m/s of examples/paper_limits.toml; the rest is computed here.
"""
import csv
import io
import subprocess
import sys

import numpy as np
import pytest

import shrm
from shrm.arm.path import leg_path
from shrm.arm.path.io import write_path
from shrm.cli import main
from shrm.errors import ShrmError
from shrm.io.config import LENGTH_MAX_M

from conftest import EXAMPLES, ROOT

LIMITS = EXAMPLES / "paper_limits.toml"
PAPER = EXAMPLES / "paper.toml"
LINE = ["--line", "0.5", "0.5", "3.5", "--to", "0.55", "0.5", "3.45", "--steps", "6"]


@pytest.fixture(scope="module")
def sol():
    return shrm.solve_arm(shrm.load_config(LIMITS))


@pytest.fixture
def path_csv(sol, tmp_path):
    """A path of the paper arm written by write_path: legs swept +5 %, poses tracked (no IK)."""
    s = np.linspace(0.0, 1.0, 5)[:, None, None]
    legs = sol.legs * (1.0 + 0.05 * s)
    poses, p = np.empty_like(legs), sol.poses
    modules = type(sol.arm.modules[0]).stack(sol.arm.modules)  # the arm's modules side by side
    for k in range(len(legs)):
        p = modules.fk_track(legs[k], p).poses
        poses[k] = p
    return write_path(tmp_path / "p.csv", leg_path(sol.arm, legs, poses))


def _edit(f, column, row, value):
    """Set the CSV field ``column`` of sample ``row`` to ``value`` (text)."""
    lines = f.read_text().splitlines()
    head = [k for k, ln in enumerate(lines) if not ln.startswith("#")][0]
    rows = list(csv.reader(lines[head:]))
    rows[1 + row][rows[0].index(column)] = value
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    f.write_text("\n".join(lines[:head]) + "\n" + buf.getvalue())


def _one_line(capsys, match):
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err and "internal error" not in err, err
    assert match in err, err
    return err


@pytest.mark.parametrize("column, row, value, match", [
    ("t_s", 2, "inf", "sample 2 has a time t_s that is not finite"),
    ("t_s", 3, "nan", "sample 3 has a time t_s that is not finite"),
    ("t_s", 2, "0.0", "the times decrease at sample 2"),
    ("target_x_m", 1, "nan", "sample 1 has a target that is not finite"),
    ("m2_r1_m", 4, "-inf", "sample 4 has a leg length that is not finite"),
    ("m1_Z_m", 0, "nan", "sample 0 has a pose that is not finite"),
], ids=["inf-time", "nan-time", "decreasing", "nan-target", "inf-leg", "nan-pose"])
def test_view_refuses_a_path_file_of_bad_numbers(path_csv, tmp_path, capsys, column, row, value, match):
    _edit(path_csv, column, row, value)
    out = tmp_path / "v.html"
    assert main(["view", str(LIMITS), "-o", str(out), "--path", str(path_csv)]) == 2
    _one_line(capsys, match)
    assert not out.exists()


def test_view_still_draws_a_good_path_file(path_csv, tmp_path):
    assert main(["view", str(LIMITS), "-o", str(tmp_path / "v.html"), "--path", str(path_csv)]) == 0


@pytest.mark.parametrize("name, text", [("notes.csv", "a,b\n1,2\n"), ("data.json", '{"format": "other"}\n'),
                                        ("ok.csv", None)], ids=["csv", "json", "directory"])
def test_path_never_overwrites_another_file_and_checks_before_solving(tmp_path, capsys, monkeypatch, name, text):
    import shrm.arm.path.cli as path_cli

    target = tmp_path / name
    if text is None:
        target.mkdir()
    else:
        target.write_text(text)
    solved = []
    monkeypatch.setattr(path_cli, "nominal", lambda *a, **k: solved.append(1) or pytest.fail("solved first"))
    assert main(["path", str(LIMITS), *LINE, "-o", str(target)]) == 2
    _one_line(capsys, "is a directory" if text is None else "not a path file of shrm; not overwritten")
    assert not solved
    if text is not None:
        assert target.read_text() == text


@pytest.mark.parametrize("suffix", [".csv", ".json"])
def test_path_replaces_its_own_file_and_an_empty_one(tmp_path, suffix):
    f = tmp_path / f"p{suffix}"
    f.write_text("")
    assert main(["path", str(LIMITS), *LINE, "-o", str(f)]) == 0
    first = f.read_text()
    assert "shrm path 1" in first
    assert main(["path", str(LIMITS), *LINE[:-1], "4", "-o", str(f)]) == 0  # again, over its own file
    assert f.read_text() != first


def test_duration_says_how_the_path_is_timed(capsys):
    assert main(["path", str(LIMITS), *LINE]) == 0
    fastest = capsys.readouterr().out.splitlines()[0]
    assert "the fastest timing under rate_max" in fastest and "--duration" not in fastest
    assert main(["path", str(LIMITS), *LINE, "--duration", "100"]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    assert "over 100 s (--duration: the fastest timing under rate_max, " in line and "scaled by" in line, line
    assert "faster than rate_max" not in line
    assert main(["path", str(LIMITS), *LINE, "--duration", "1e-6"]) == 1  # legs beyond their rate limits
    line = capsys.readouterr().out.splitlines()[0]
    assert "faster than rate_max allows" in line, line


HUGE = "[[modules]]\nL = 1e308\nl = 0.8e308\nlegs = [1e308, 1.2e308, 1.3e308]\n"


def test_a_config_near_the_double_range_is_one_line_without_warnings(tmp_path):
    f = tmp_path / "huge.toml"
    f.write_text(HUGE)
    r = subprocess.run([sys.executable, "-m", "shrm", "solve", str(f)], capture_output=True, text=True, timeout=600,
                       cwd=str(ROOT))
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [f"shrm: error: modules[1].L: a length must be at most "
                                             f"{LENGTH_MAX_M:.3g} m (beyond, sums of the module's lengths "
                                             f"overflow), got 1e+308 m"], r.stderr


@pytest.mark.parametrize("edit, key", [
    (lambda t: t.replace("legs = [1.10, 1.30, 1.40]", "legs = [1.10, 1.30, 6e307]"), r"modules\[1\].legs\[2\]"),
    (lambda t: t.replace("L = 1.10", "L = 1e308"), r"modules\[1\].L"),
    (lambda t: "stroke = [0.5, 1.7e308]\n" + t, r"stroke\[1\]"),
], ids=["leg", "L", "stroke"])
def test_every_length_of_a_config_is_bounded(edit, key):
    import tomllib

    text = edit(PAPER.read_text())
    with pytest.raises(ShrmError, match=key + ": a length must be at most"):
        shrm.parse_config(tomllib.loads(text))
    ok = tomllib.loads(PAPER.read_text().replace("L = 1.10", f"L = {LENGTH_MAX_M!r}"))
    assert shrm.parse_config(ok).modules[0].params["L"] == LENGTH_MAX_M


def test_negative_numbers_in_exponent_form_are_values(capsys):
    """``--to -1e-1 ...`` (was: "expected 3 arguments": argparse took -1e-1 for an option)."""
    assert main(["path", str(LIMITS), "--line", "0.5", "0.5", "3.5", "--to", "-1e-1", "0.5", "3.4", "--steps", "3"]) == 0
    assert "path: line, 4 samples" in capsys.readouterr().out


@pytest.mark.parametrize("argv, match", [
    (["--circle", "0.5", "0.5", "3.5", "--radius", "1e151", "--steps", "4"], "--radius: must be at most 1e+150"),
    (["--line", "1e151", "0", "0", "--to", "0", "0", "1", "--steps", "3"], "--line: must be at most 1e+150 m"),
    ([*LINE, "--duration", "1e13"], "--duration: must be at most 1e+12"),
], ids=["radius", "line", "duration"])
def test_path_options_beyond_the_arithmetic_are_one_line(capsys, argv, match):
    """(was: RuntimeWarnings then "module_fk_track: legs must be finite"; "time_derivative: times
    must be finite")"""
    with pytest.raises(SystemExit) as e:
        main(["path", str(LIMITS), *argv])
    assert e.value.code == 2
    _one_line(capsys, match)


def test_a_huge_rate_ratio_is_printed_in_a_few_digits(capsys):
    """(was: the ratio of a 1e-300 s path in 300 digits)"""
    assert main(["path", str(LIMITS), *LINE, "--duration", "1e-300"]) == 1
    line = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("largest leg rate")][0]
    assert len(line) < 160 and "e+29" in line, line
