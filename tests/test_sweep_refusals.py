"""Sweeps that are refused leave no store behind; input out of range is one line; open_map is
quick on any store; where a sweep runs (in process below a size, a cluster above it or on
request); damaged maps in ``plot-map`` and ``view --map`` are one line; odd voxels and fields."""
import json
import time

import numpy as np
import pytest

zarr = pytest.importorskip("zarr", reason="zarr (extra 'sweep') not installed")

from conftest import EXAMPLES  # noqa: E402
from shrm.cli import main  # noqa: E402
from shrm.errors import ShrmError  # noqa: E402
from shrm.modules.ups_ps_rps.module import UpsPsRps  # noqa: E402
from shrm.sweep import open_map, run_sweep, workspace_volume  # noqa: E402
from shrm.sweep import run as run_mod  # noqa: E402
from shrm.sweep.store import create_store  # noqa: E402
from sweep_helpers import ENGINE, write_config  # noqa: E402

PAPER = EXAMPLES / "paper.toml"


def _run(argv):
    try:
        return main([str(a) for a in argv])
    except SystemExit as e:
        return e.code


def _one_line(capsys):
    err = capsys.readouterr().err
    assert err.startswith("shrm: error: ") and err.count("\n") == 1, err
    assert "internal error" not in err and "Traceback" not in err, err
    return err


def _overflowing(tmp_path):
    """The paper arm with a material whose E S leaves the double range (inf spring stiffness)."""
    p = tmp_path / "big.toml"
    p.write_text(PAPER.read_text().replace("E = 2.11e11", "E = 1e308").replace("S = 0.0013", "S = 1e10"))
    return p


def test_a_material_that_overflows_leaves_no_store(tmp_path):
    out = tmp_path / "m.zarr"
    with pytest.raises(ShrmError, match="leaves the double range"):
        run_sweep(_overflowing(tmp_path), 20, out, chunk=10, workers=0, engine=ENGINE)
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["big.toml"]
    run_sweep(PAPER, 20, out, chunk=10, workers=0, engine=ENGINE)  # the rerun is not blocked
    assert open_map(out).complete


@pytest.mark.parametrize("kw,match", [
    (dict(n_samples=2 ** 41), "at most 1099511627776 samples"),
    (dict(n_samples=2 ** 30 + 1, chunk=2 ** 20, method="sobol"), "sobol takes at most 2"),
    (dict(n_samples=2 ** 22, chunk=2), "more than 1048576 .* use a larger chunk"),
    (dict(n_samples=10, chunk=2 ** 21), "at most 1048576 samples per chunk"),
    (dict(n_samples=10, leg_max=1e300), "out of scale"),
    (dict(n_samples=10, leg_min=1e-300), "out of scale"),
])
def test_a_refused_sweep_makes_no_store(tmp_path, kw, match):
    out = tmp_path / "m.zarr"
    args = dict(chunk=10, workers=0, engine=ENGINE) | kw
    with pytest.raises(ShrmError, match=match):
        run_sweep(PAPER, args.pop("n_samples"), out, **args)
    assert list(tmp_path.iterdir()) == []


def test_leg_limits_out_of_scale_are_one_line(tmp_path, capsys):
    out = tmp_path / "m.zarr"
    assert _run(["sweep", PAPER, "-n", 10, "-o", out, "--workers", 0, "--leg-max", "1e300"]) == 2
    err = _one_line(capsys)
    assert "leg_max 1e+300 m of module 1 leg r1 is out of scale" in err and "inf" not in err
    assert not out.exists()
    assert _run(["sweep", PAPER, "-n", 10, "-o", out, "--workers", 0, "--engine", ENGINE,
                 "--leg-max", "1.5"]) == 0  # in scale: computed
    assert "status: " in capsys.readouterr().out


def test_open_map_is_quick_on_a_store_of_a_million_chunks(tmp_path):
    out = tmp_path / "big.zarr"
    attrs = {"n_samples": 2 ** 20, "chunk_size": 1}
    create_store(out, attrs, 4, UpsPsRps)
    g = zarr.open_group(str(out), mode="r+")
    g["done"][5] = 1
    g["done"][7] = 1
    t0 = time.monotonic()
    m = open_map(out)
    assert not m.complete and "chunks done 2/1048576" in repr(m)
    assert np.flatnonzero(m["done"]).tolist() == [5, 7]
    # a guard, not a benchmark: reading every flag through zarr took minutes (about 1 ms a chunk)
    assert time.monotonic() - t0 < 60.0


def test_where_a_sweep_runs(monkeypatch):
    monkeypatch.setattr(run_mod, "default_workers", lambda: 2)
    big = run_mod.CLUSTER_MIN_SAMPLES
    assert run_mod._where(big - 1, None, None) == (0, "in process")
    assert run_mod._where(big, None, None) == (2, "LocalCluster of 2")
    assert run_mod._where(10, 3, None) == (3, "LocalCluster of 3")  # on request
    assert run_mod._where(big, 0, None) == (0, "in process")
    assert run_mod._where(10, None, "tcp://h:1") == (None, "tcp://h:1")
    monkeypatch.setattr(run_mod, "default_workers", lambda: 1)
    assert run_mod._where(big, None, None) == (0, "in process")  # one core: no cluster


def test_a_small_sweep_without_workers_runs_in_process(tmp_path):
    r = run_sweep(PAPER, 12, tmp_path / "m.zarr", chunk=4, engine=ENGINE)
    assert r.workers == "in process" and r.computed == 3


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    d = tmp_path_factory.mktemp("maps")
    cfg = write_config(d)
    run_sweep(cfg, 40, d / "map.zarr", chunk=10, workers=0, engine=ENGINE)
    return d / "map.zarr"


def _damaged(small_map, tmp_path, how):
    import shutil

    out = tmp_path / "bad.zarr"
    shutil.copytree(small_map, out)
    if how == "truncated":
        p = out / "end_position" / "c" / "1" / "0"
        p.write_bytes(p.read_bytes()[:7])
    elif how == "no-status":
        (out / "status" / "zarr.json").unlink()
    elif how == "no-attrs":
        meta = json.loads((out / "zarr.json").read_text())
        del meta["attributes"]["n_samples"]
        (out / "zarr.json").write_text(json.dumps(meta))
    else:  # the group's metadata cut short
        (out / "zarr.json").write_bytes((out / "zarr.json").read_bytes()[:40])
    return out


@pytest.mark.parametrize("how,match", [("truncated", "'end_position' cannot be read, a chunk is damaged"),
                                       ("no-status", "array 'status' missing or unreadable"),
                                       ("no-attrs", "attribute 'n_samples' missing"),
                                       ("root", "cannot open it as a shrm map")])
@pytest.mark.parametrize("command", ["plot-map", "view"])
def test_a_damaged_map_is_one_line_and_exit_2(small_map, tmp_path, capsys, how, match, command):
    bad = _damaged(small_map, tmp_path, how)
    if command == "plot-map":
        argv = ["plot-map", bad, "-o", tmp_path / "m.png"]
    else:
        argv = ["view", PAPER, "--map", bad, "-o", tmp_path / "v.html", "--steps", "0"]
    assert _run(argv) == 2
    assert match in _one_line(capsys)


def test_a_huge_voxel_is_refused_in_one_line(small_map, tmp_path, capsys):
    assert _run(["plot-map", small_map, "-o", tmp_path / "m.png", "--voxel", "1e300"]) == 2
    assert "must be at most 2.5e+99" in _one_line(capsys)
    with pytest.raises(ShrmError, match="voxel 1e.300 m is too large"):
        workspace_volume(np.zeros((3, 3)), 1e300)
    assert workspace_volume(np.zeros((3, 3)), 1e100).count == 1  # the largest voxel: a finite volume
    assert _run(["plot-map", small_map, "-o", tmp_path / "c.png", "--voxel", "2.5e99", "--convergence"]) == 0


def test_a_field_constant_to_rounding_is_drawn(small_map, tmp_path, capsys):
    import shutil

    out = tmp_path / "flat.zarr"
    shutil.copytree(small_map, out)
    a = zarr.open_group(str(out), mode="r+")["cond"]
    v = a[:]
    a[:] = np.where(np.isfinite(v), 7.0 + 4e-16 * np.arange(len(v)) % 3, v)  # values 4e-16 .. 1e-15 apart
    png = tmp_path / "flat.png"
    assert _run(["plot-map", out, "-o", png, "--field", "cond"]) == 0, capsys.readouterr().err
    assert png.stat().st_size > 0
    from shrm.viz.map_figure import field_range

    lo, hi = field_range(np.array([7.0, 7.0 + 8e-16]))
    assert lo < 7.0 and hi > 7.0 + 8e-16 and (hi - lo) == pytest.approx(1.4e-8, rel=1e-6)
    assert field_range(np.array([1.0, 2.0])) == (1.0, 2.0)
