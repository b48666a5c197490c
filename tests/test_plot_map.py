"""``shrm plot-map`` and ``shrm view --map``: pictures of a sweep's map.

The maps are tiny sweeps of the paper arm made in process (run_sweep, workers=0, numpy engine);
every expected value is computed here again from the map's raw arrays (status, end_position,
the field), not taken from the code under test.
"""
from pathlib import Path

import numpy as np
import pytest

from shrm.cli import main
from shrm.sweep.fields import FIELDS, map_field
from shrm.sweep.map import open_map
from shrm.sweep.run import run_sweep
from shrm.sweep.volume import volume_convergence, workspace_volume
from shrm.viz import map_figure
from shrm.viz.map_layer import CLOUD_POINTS_MAX, map_trace, subsample

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "examples" / "paper.toml"
N = 400


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    d = tmp_path_factory.mktemp("maps")
    run_sweep(PAPER, N, d / "paper.zarr", chunk=150, workers=0, engine="numpy", method="sobol")
    # wide strokes: some samples fail (singular paths) next to ok ones
    run_sweep(PAPER, 200, d / "wide.zarr", workers=0, engine="numpy", leg_min=0.7, leg_max=1.6)
    # strokes shorter than |L - l|: no sample has a home pose
    run_sweep(PAPER, 5, d / "none.zarr", workers=0, engine="numpy", leg_min=0.05, leg_max=0.15)
    return d


def _expected(m, name):
    ok = m["status"] == 0
    if name == "sigma_min":
        return m["sigma_min"][ok].min(axis=1)
    if name == "deformation":
        return np.sqrt((m["deformation"][ok, :3] ** 2).sum(axis=1))
    return m[name][ok]


def _run(argv):
    """main's exit code, also when argparse exits (bad option values)."""
    try:
        return main(argv)
    except SystemExit as e:
        return e.code


def _one_error_line(capsys):
    err = capsys.readouterr().err
    assert err.startswith("shrm: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    return err


def test_the_command_writes_a_png_and_prints_the_volume(sweep, tmp_path, capsys):
    out = tmp_path / "map.png"
    assert main(["plot-map", str(sweep / "paper.zarr"), "-o", str(out), "--voxel", "0.2"]) == 0
    from matplotlib import image

    a = image.imread(out)
    assert a.shape[:2] == (900, 1600)  # 16 x 9 in at 100 dpi
    assert a[..., :3].std() > 0.05 and out.stat().st_size > 30_000  # not a blank page
    m = open_map(sweep / "paper.zarr")
    p = m["end_position"][m["status"] == 0]
    cells = {tuple(c) for c in np.floor(p / 0.2).astype(int)}
    line = capsys.readouterr().out
    assert f"({len(cells)} voxels, {len(p)} ok samples of {N})" in line
    assert f"{len(cells) * 0.2**3:.6g} m^3 at voxel 0.2 m" in line


@pytest.mark.parametrize("name", list(FIELDS))
def test_the_colours_are_the_field_on_the_ok_samples(sweep, name):
    m = open_map(sweep / "wide.zarr")
    f = map_field(m, name)
    want = _expected(m, name)
    assert 0 < len(want) < 200  # the wide map has failed samples too
    fig = map_figure.plot_map(f, voxel=0.1)
    cloud = fig.axes[0].collections[0]
    np.testing.assert_array_equal(np.asarray(cloud.get_array()), want)
    np.testing.assert_array_equal(f.positions, m["end_position"][m["status"] == 0])
    # each slab shows the field of the points in it
    for ax, (normal, _, _) in zip(fig.axes[2:5], map_figure.SLABS):
        _, _, inside = map_figure.slab(f.positions, normal)
        assert 0 < inside.sum() < len(want)
        np.testing.assert_array_equal(np.asarray(ax.collections[0].get_array()), want[inside])


def test_the_axes_say_what_they_show_with_units(sweep):
    m = open_map(sweep / "wide.zarr")
    f = map_field(m, "k_trans_min")
    fig = map_figure.plot_map(f, voxel=0.1, title="wide")
    ax3, cb, sz, sx, sy, hf, hs = fig.axes
    assert (ax3.get_xlabel(), ax3.get_ylabel(), ax3.get_zlabel()) == ("x (m)", "y (m)", "z (m)")
    assert cb.get_ylabel().endswith("(N/m)")
    assert (sz.get_xlabel(), sz.get_ylabel()) == ("x (m)", "y (m)")
    assert (sx.get_xlabel(), sx.get_ylabel()) == ("y (m)", "z (m)")
    assert (sy.get_xlabel(), sy.get_ylabel()) == ("x (m)", "z (m)")
    assert "|z - " in sz.get_title() and "|x - " in sx.get_title() and "|y - " in sy.get_title()
    assert hf.get_xlabel().endswith("(N/m)") and "(count)" in hf.get_ylabel()
    assert sum(p.get_height() for p in hf.patches) == len(f.values)
    # status histogram: one bar per code -1..3, as long as that code's count
    st = m["status"]
    assert [round(p.get_width()) for p in hs.patches] == [int(np.sum(st == c)) for c in (-1, 0, 1, 2, 3)]
    assert sum(p.get_width() for p in hs.patches[2:]) > 0  # failures are drawn
    title = fig._suptitle.get_text()
    vol = workspace_volume(f.positions, 0.1)
    assert title.startswith("wide\n") and f"{vol.volume:.4g} m^3 at voxel 0.1 m ({vol.count} voxels" in title
    assert map_field(m, "deformation").text.endswith("(m)")


def test_the_convergence_plot_is_the_volume_of_the_first_samples(sweep, tmp_path):
    m = open_map(sweep / "paper.zarr")
    f = map_field(m, "cond")
    fig = map_figure.plot_volume_convergence(f, voxel=0.1, n_samples=N)
    ax = fig.axes[0]
    assert ax.get_ylabel() == "workspace volume (m^3)" and "samples" in ax.get_xlabel()
    p = m["end_position"]
    for line, v in zip(ax.get_lines(), (0.1, 0.2, 0.4)):
        sizes = line.get_xdata()
        assert sizes[-1] == N
        want = [len({tuple(c) for c in np.floor(p[:n][m["status"][:n] == 0] / v).astype(int)}) * v**3
                for n in sizes]
        np.testing.assert_allclose(line.get_ydata(), want, rtol=1e-12)
        assert np.all(np.diff(line.get_ydata()) >= 0)
    out = tmp_path / "conv.png"
    assert main(["plot-map", str(sweep / "paper.zarr"), "-o", str(out), "--convergence"]) == 0
    assert out.stat().st_size > 10_000


def test_a_field_spanning_decades_is_drawn_on_a_log_scale():
    assert map_figure.uses_log(np.array([1.0, 100.0])) and not map_figure.uses_log(np.array([1.0, 10.0]))
    assert not map_figure.uses_log(np.array([-1.0, 100.0]))


@pytest.mark.parametrize("case", ["missing", "not-a-map", "no-ok", "field", "suffix", "voxel"])
def test_bad_input_is_one_line_and_exit_2(sweep, tmp_path, capsys, case):
    out = tmp_path / "map.png"
    good = str(sweep / "paper.zarr")
    (tmp_path / "empty.zarr").mkdir()
    argv, match = {
        "missing": ([str(tmp_path / "nothing.zarr"), "-o", str(out)], "no such map"),
        "not-a-map": ([str(tmp_path / "empty.zarr"), "-o", str(out)], "empty.zarr"),
        "no-ok": ([str(sweep / "none.zarr"), "-o", str(out)], "no sample with status ok (of 5, 5 computed)"),
        "field": ([good, "-o", str(out), "--field", "legs"], "invalid choice: 'legs'"),
        "suffix": ([good, "-o", str(tmp_path / "map.gif")], "unknown image type"),
        "voxel": ([good, "-o", str(out), "--voxel", "0"], "must be a finite positive number"),
    }[case]
    assert _run(["plot-map", *argv]) == 2
    assert match in _one_error_line(capsys)
    assert not out.exists()


def test_the_viewer_layer_is_the_subsampled_cloud(sweep):
    idx = subsample(50_000)
    assert len(idx) == CLOUD_POINTS_MAX and idx[0] == 0 and idx[-1] == 49_999 and np.all(np.diff(idx) > 0)
    np.testing.assert_array_equal(subsample(50_000), idx)  # deterministic
    np.testing.assert_array_equal(subsample(7), np.arange(7))
    m = open_map(sweep / "paper.zarr")
    f = map_field(m, "sigma_min")
    t = map_trace(f, most=100)
    sel = subsample(len(f.values), 100)
    np.testing.assert_array_equal(np.column_stack([t["x"], t["y"], t["z"]]), f.positions[sel])
    np.testing.assert_array_equal(t["marker"]["color"], _expected(m, "sigma_min")[sel])
    assert t["name"].startswith(f"sweep map: 100 of {len(f.values)} ok end positions") and "sigma_min" in t["name"]


def test_view_with_a_map_adds_one_trace(sweep, tmp_path):
    from shrm.io.config import load_config
    from shrm.arm.solve import solve_arm
    from shrm.viz.viewer import viewer_figure

    sol = solve_arm(load_config(PAPER))
    f = map_field(open_map(sweep / "paper.zarr"))
    plain = viewer_figure(sol, steps=2)
    layered = viewer_figure(sol, steps=2, layers=(map_trace(f),))
    assert len(layered.data) == len(plain.data) + 1
    assert layered.data[-1].name.startswith("sweep map: ")
    assert [len(fr.data) for fr in layered.frames] == [len(plain.data)] * 3  # frames move the arm only
    zr = layered.layout.scene.zaxis.range
    assert zr[0] <= f.positions[:, 2].min() and zr[1] >= f.positions[:, 2].max()
    out = tmp_path / "arm.html"
    assert main(["view", str(PAPER), "-o", str(out), "--steps", "2", "--map", str(sweep / "paper.zarr"),
                 "--field", "k_rot_min"]) == 0
    assert f"sweep map: {len(f.values)} of {len(f.values)} ok end positions, colour k_rot_min" in out.read_text()


@pytest.mark.parametrize("case", ["field-alone", "other-arm", "no-ok"])
def test_view_bad_map_is_one_line_and_exit_2(sweep, tmp_path, capsys, case):
    out = tmp_path / "arm.html"
    other = tmp_path / "other.toml"
    other.write_text(PAPER.read_text().replace("L = 1.10", "L = 1.15"))
    argv, match = {
        "field-alone": ([str(PAPER), "--field", "cond"], "--field colours the --map cloud"),
        "other-arm": ([str(other), "--map", str(sweep / "paper.zarr")], "swept on another arm"),
        "no-ok": ([str(PAPER), "--map", str(sweep / "none.zarr")], "no sample with status ok"),
    }[case]
    assert _run(["view", *argv, "-o", str(out), "--steps", "0"]) == 2
    assert match in _one_error_line(capsys)
    assert not out.exists()
