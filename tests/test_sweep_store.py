"""shrm.sweep.store and open_map, with sweeps in this process (workers=0): the layout (one array
per field, chunked by the sweep's chunk, plain zarr readable, attributes that say how the map was
made), the map equals the serial evaluation of its chunks bit for bit, resume recomputes exactly
the chunks not done, and the refusals (an existing store, another sweep's store)."""
import json

import numpy as np
import pytest

zarr = pytest.importorskip("zarr", reason="zarr (extra 'sweep') not installed")

import shrm  # noqa: E402
from shrm.errors import ShrmError  # noqa: E402
from shrm.sweep import open_map, run_sweep  # noqa: E402
from shrm.sweep.store import FIELDS as STORE_FIELDS  # noqa: E402
from sweep_helpers import ENGINE, FIELDS, assert_same_as, serial_reference, write_config  # noqa: E402

N, M = 150, 30


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("store")
    cfg = write_config(tmp)
    out = tmp / "map.zarr"
    report = run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE)
    return cfg, out, report, serial_reference(cfg, N, M)


def test_the_map_equals_the_serial_evaluation_of_its_chunks(swept):
    cfg, out, report, ref = swept
    assert_same_as(out, ref)
    st = ref["status"]
    assert (st == 0).any() and (st != 0).any()  # good and failing samples, NaN rows among them
    assert np.isnan(ref["k_trans_min"]).any()
    assert report.computed == report.n_chunks == 5 and report.engine == ENGINE
    assert sum(report.status.values()) == N and report.status["ok"] == int((st == 0).sum())


def test_layout_is_plain_zarr_chunked_by_the_sweep(swept):
    cfg, out, _, _ = swept
    g = zarr.open_group(str(out), mode="r")
    assert set(STORE_FIELDS) == set(FIELDS) and set(g.array_keys()) == set(FIELDS) | {"done"}
    for name in FIELDS:
        a = g[name]
        assert a.shape[0] == N and a.chunks[0] == M and a.chunks[1:] == a.shape[1:], name
        assert a.attrs["unit"] and a.attrs["meaning"], name
    assert g["done"].shape == (5,) and g["done"].chunks == (1,)
    assert g["k_trans_min"].attrs["unit"] == "N/m" and "m_10" in g["end_position"].attrs["meaning"]
    at = g.attrs
    assert at["config_text"] == cfg.read_text() and at["method"] == "uniform" and at["seed"] == 11
    assert at["n_samples"] == N and at["chunk_size"] == M and at["engine"] == ENGINE
    assert at["shrm_version"] == shrm.__version__ and at["format"] == "shrm-map/1"
    assert np.array_equal(at["leg_min"], np.full((4, 3), 0.7)) and at["units"]["leg_min"] == "m"
    assert json.loads(at["config"])["modules"][0]["L"] == 1.1


def test_open_map_gives_named_read_only_arrays_with_units(swept):
    _, out, _, ref = swept
    m = open_map(out)
    assert m.complete and m.names[-1] == "done" and "cond" in m
    assert np.array_equal(m["cond"], ref["cond"], equal_nan=True)
    assert m.units["deformation"] == "m, m, m, rad, rad, rad" and m.attrs["n_samples"] == N
    with pytest.raises(ValueError):
        m["cond"][0] = 1.0
    with pytest.raises(KeyError, match="not an array of the map"):
        m["stiffness"]
    with pytest.raises(ShrmError, match="cannot open it as a shrm map"):
        open_map(out / "nothing-here")


def test_resume_recomputes_exactly_the_chunks_not_done(swept, tmp_path):
    cfg, _, _, ref = swept
    out = tmp_path / "m.zarr"
    run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE)
    g = zarr.open_group(str(out), mode="r+")
    # an interrupted sweep: chunks 1 and 3 half written (garbage, not marked done), chunk 4 never started
    for c in (1, 3):
        g["done"][c] = 0
        g["k_rot_min"][c * M:(c + 1) * M] = -1.0
    g["done"][4] = 0
    g["status"][4 * M:] = -1
    seen = []
    report = run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE, resume=True,
                       progress=lambda done, total: seen.append((done, total)))
    assert report.computed == 3 and seen == [(1, 3), (2, 3), (3, 3)]
    assert_same_as(out, ref)
    again = run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE, resume=True)
    assert again.computed == 0


def test_resume_starts_a_missing_store(swept, tmp_path):
    cfg, _, _, ref = swept
    report = run_sweep(cfg, N, tmp_path / "new.zarr", chunk=M, workers=0, engine=ENGINE, resume=True)
    assert report.computed == 5
    assert_same_as(tmp_path / "new.zarr", ref)


@pytest.mark.parametrize("change,match", [
    ({"seed": 12}, "another seed"),
    ({"chunk": 50}, "another chunk_size"),
    ({"n": 151}, "another n_samples"),
    ({"method": "sobol"}, "another method"),
    ({"leg_max": 1.5}, "another leg_max"),
    ({"engine": "other"}, "another engine"),
])
def test_resume_refuses_another_sweeps_store(swept, change, match):
    cfg, out, _, _ = swept
    kw = dict(chunk=M, workers=0, engine=ENGINE, resume=True)
    n = change.pop("n", N)
    if change.get("engine") == "other":
        from shrm.engine import numba_available
        if not numba_available():
            pytest.skip("needs a second engine (numba, extra 'fast')")
        change["engine"] = "numba"
    kw.update(change)
    with pytest.raises(ShrmError, match=match + r".*--resume needs the same"):
        run_sweep(cfg, n, out, **kw)


def test_resume_refuses_another_config(swept, tmp_path):
    cfg, out, _, _ = swept
    other = tmp_path / "other.toml"
    other.write_text(cfg.read_text().replace("L = 1.10", "L = 1.15"))
    with pytest.raises(ShrmError, match="made with another config"):
        run_sweep(other, N, out, chunk=M, workers=0, engine=ENGINE, resume=True)
    # a comment changes the text, not the config: accepted (nothing left to do)
    same = tmp_path / "same.toml"
    same.write_text("# a comment\n" + cfg.read_text())
    assert run_sweep(same, N, out, chunk=M, workers=0, engine=ENGINE, resume=True).computed == 0


def test_an_existing_path_is_refused_without_resume(swept, tmp_path):
    cfg, out, _, _ = swept
    with pytest.raises(ShrmError, match="already exists .use --resume"):
        run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE)
    (tmp_path / "dir").mkdir()
    with pytest.raises(ShrmError, match="not a shrm map"):
        run_sweep(cfg, N, tmp_path / "dir", chunk=M, workers=0, engine=ENGINE, resume=True)
    for bad in ({"n_samples": 0}, {"n_samples": 2.5}, {"chunk": -1}, {"workers": -2}):
        kw = dict(n_samples=N, chunk=M, workers=0)
        kw.update(bad)
        with pytest.raises(ShrmError, match="must be a"):
            run_sweep(cfg, kw.pop("n_samples"), tmp_path / "x.zarr", engine=ENGINE, **kw)
    assert not (tmp_path / "x.zarr").exists()


@pytest.mark.parametrize("module,workers", [("zarr", 0), ("distributed", 2)])
def test_a_missing_package_names_the_sweep_extra(swept, tmp_path, monkeypatch, module, workers):
    from shrm.errors import MissingExtraError

    cfg, _, _, _ = swept
    monkeypatch.setitem(__import__("sys").modules, module, None)  # import fails
    with pytest.raises(MissingExtraError, match=r"pip install 'shrm\[sweep\]'"):
        run_sweep(cfg, N, tmp_path / "m.zarr", chunk=M, workers=workers, engine=ENGINE)
    assert not (tmp_path / "m.zarr").exists()
