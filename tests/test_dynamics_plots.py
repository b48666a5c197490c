"""Pictures of the leg forces (docs/dynamics.md "Pictures"): ``shrm plot forces.csv -o
forces.html`` (leg forces and power against time) and ``shrm view --path --forces`` (legs
coloured by force), from a forces file of ``shrm dynamics`` on examples/paper_dynamics.toml."""
import csv

import numpy as np
import pytest

import shrm
from shrm.arm.path import leg_path
from shrm.arm.path.io import write_path
from shrm.cli import main

from conftest import EXAMPLES

EXAMPLE = EXAMPLES / "paper_dynamics.toml"
N = 5


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """(sol, the path, path.csv, forces.csv of shrm dynamics along it)."""
    sol = shrm.solve_arm(shrm.load_config(EXAMPLE))
    s = np.linspace(0.0, 1.0, N)[:, None, None]
    legs = sol.legs * (1.0 + 0.04 * np.sin(3.0 * s))
    L, l_ = (np.array([m.params[k] for m in sol.config.modules]) for k in ("L", "l"))
    poses, p = np.empty_like(legs), sol.poses
    for k in range(N):
        p = shrm.module_fk_track(L, l_, legs[k], p).poses
        poses[k] = p
    path = leg_path(sol.arm, legs, poses, duration=0.5)
    d = tmp_path_factory.mktemp("forces")
    pf = write_path(d / "path.csv", path)
    ff = d / "forces.csv"
    assert main(["dynamics", str(EXAMPLE), "--path", str(pf), "-o", str(ff), "--engine", "numpy"]) == 0
    return sol, path, pf, ff


def _columns(ff):
    with open(ff) as f:
        rows = list(csv.reader(f))
    return {c: np.array([float(r[k]) for r in rows[1:]]) for k, c in enumerate(rows[0])}


def test_the_forces_figure_has_a_trace_per_leg_and_the_power(files):
    from shrm.viz.forces_figure import forces_figure, read_forces

    _, _, _, ff = files
    fig, col = forces_figure(read_forces(ff)), _columns(ff)
    names = [f"m{i} r{j}" for i in range(1, 5) for j in range(1, 4)]
    assert [t.name for t in fig.data] == names + ["power"]
    for t in fig.data[:-1]:
        i, r = t.name.split()
        assert list(t.x) == col["t_s"].tolist() and list(t.y) == col[f"{i}_{r}_force_N"].tolist()
        assert t.yaxis == "y"
    assert list(fig.data[-1].y) == col["power_W"].tolist() and fig.data[-1].yaxis == "y2"
    assert "N" in fig.layout.yaxis.title.text and "W" in fig.layout.yaxis2.title.text


def test_shrm_plot_writes_html_and_a_bad_file_is_one_line(files, tmp_path, capsys):
    _, _, pf, ff = files
    out = tmp_path / "f.html"
    assert main(["plot", str(ff), "-o", str(out)]) == 0
    assert out.stat().st_size > 100_000 and "m4 r3" in out.read_text()
    for argv, message in (([str(pf), "-o", str(out)], "not a forces file of shrm dynamics -o"),
                          ([str(ff), "-o", str(tmp_path / "f.png")], "the plot of a forces file is an HTML file")):
        assert main(["plot", *argv]) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1 and "Traceback" not in err


def _rgb(scale, v):
    from plotly.colors import sample_colorscale, unlabel_rgb

    return np.array(unlabel_rgb(sample_colorscale(scale, [v], colortype="rgb")[0]))


def test_the_viewer_colours_each_leg_by_its_force(files):
    from shrm.viz.forces_figure import read_forces
    from shrm.viz.forces_layer import path_forces
    from shrm.viz.viewer import viewer_figure

    sol, path, _, ff = files
    forces = path_forces(sol, path, read_forces(ff))
    fig = viewer_figure(sol, path=path, forces=forces)
    assert len(fig.frames) == N
    lo = hi = None
    for k, fr in enumerate(fig.frames):
        act = [t for t in fr.data if t.line.cmin is not None]
        vals = np.concatenate([np.asarray(t.line.color, float)[::3] for t in act])
        # the actuated legs in the drawing's order (module by module, each module's UPS legs then its RPS)
        assert sorted(vals.tolist()) == sorted(forces[k].ravel().tolist())
        # and each leg's colour is the force its hover text shows
        shown = [float(x.split("force ")[1].split(" N")[0]) for t in act for x in t.text[::3]]
        assert np.allclose(shown, vals, rtol=1e-5)
        assert act[0].line.showscale and not any(t.line.showscale for t in act[1:])
        lo, hi = act[0].line.cmin, act[0].line.cmax
    assert lo == -hi == -np.abs(forces).max()
    # the colours are monotone in force: blue (compression) -> red (tension)
    # (a signed darkness: grey at 0 N, darker blue the more compression, darker red the more tension;
    # plotly rounds each channel to an integer: 3 of slack)
    scale = [list(c) for c in act[0].line.colorscale]
    f = np.r_[lo, np.sort(forces.ravel()), 0.0, hi]
    rgb = np.array([_rgb(scale, (v - lo) / (hi - lo)) for v in np.sort(f)])
    signed = np.sign(rgb[:, 0] - rgb[:, 2]) * (765.0 - rgb.sum(1))
    assert np.all(np.diff(signed) >= -3) and signed[0] < -500 and signed[-1] > 500


def test_shrm_view_forces_and_bad_forces_files_are_one_line(files, tmp_path, capsys):
    sol, path, pf, ff = files
    out = tmp_path / "v.html"
    assert main(["view", str(EXAMPLE), "--path", str(pf), "--forces", str(ff), "-o", str(out)]) == 0
    assert "leg force (N)" in out.read_text()
    other = tmp_path / "other.csv"
    other.write_text(ff.read_text().replace("m4_", "m5_"))
    shifted = tmp_path / "shifted.csv"
    head, *rows = ff.read_text().splitlines()
    k = head.split(",").index("m1_r1_m")
    rows = [",".join(c if j != k else repr(float(c) + 0.01) for j, c in enumerate(r.split(","))) for r in rows]
    shifted.write_text("\n".join([head, *rows]) + "\n")
    for argv, message in (
            (["--path", str(pf), "--forces", str(pf)], "not a forces file of shrm dynamics -o"),
            (["--path", str(pf), "--forces", str(other)], "is of another arm"),
            (["--path", str(pf), "--forces", str(shifted)], "is of another path"),
            (["--forces", str(ff)], "--forces colours the legs along a path")):
        assert main(["view", str(EXAMPLE), *argv, "-o", str(out)]) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1 and "Traceback" not in err
