"""Small rules of the sweep code that the larger tests do not pin: Ctrl-C's exit code in this
process, the length at which long messages are cut, frozen records, the empty cloud, and the
home-pose bound (mean leg > |L - l|, strict)."""
import dataclasses

import numpy as np
import pytest

zarr = pytest.importorskip("zarr", reason="zarr (extra 'sweep') not installed")

from conftest import EXAMPLES  # noqa: E402
from shrm import load_config  # noqa: E402
from shrm.arm.model import Arm  # noqa: E402
from shrm.cli import main  # noqa: E402
from shrm.errors import ShrmError  # noqa: E402
from shrm.sweep import NO_HOME, evaluate, open_map, run_sweep, sweep_settings, workspace_volume  # noqa: E402
from shrm.sweep.volume import VolumeConvergence, WorkspaceVolume, volume_convergence  # noqa: E402

PAPER = EXAMPLES / "paper.toml"


def test_ctrl_c_in_a_sweep_is_one_line_and_exit_130(tmp_path, monkeypatch, capsys):
    from shrm.sweep import run as run_mod

    def interrupted(*a, **kw):
        raise KeyboardInterrupt

    monkeypatch.setattr(run_mod, "run_sweep", interrupted)
    out = tmp_path / "m.zarr"
    assert main(["sweep", str(PAPER), "-n", "10", "-o", str(out), "--workers", "0"]) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("shrm: interrupted; the chunks done are kept in "), err


def test_ctrl_c_in_plot_map_is_one_line_and_exit_130(tmp_path, monkeypatch, capsys):
    from shrm.viz import cli as viz_cli

    def interrupted(*a, **kw):
        raise KeyboardInterrupt

    monkeypatch.setattr(viz_cli, "_map_field", interrupted)
    (tmp_path / "m.zarr").mkdir()
    assert main(["plot-map", str(tmp_path / "m.zarr"), "-o", str(tmp_path / "m.png")]) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("shrm: interrupted"), err


def test_a_read_error_is_cut_to_one_short_line(tmp_path):
    run_sweep(PAPER, 6, tmp_path / "m.zarr", chunk=3, workers=0, engine="numpy")
    m = open_map(tmp_path / "m.zarr")

    class Raising:
        def __getitem__(self, key):
            raise RuntimeError("x" * 300 + "\nsecond line")

    class Group:
        def __getitem__(self, name):
            return Raising()

    m._group = Group()
    with pytest.raises(ShrmError) as e:
        m["cond"]
    text = str(e.value)
    assert "x" * 120 in text and "x" * 121 not in text and "\n" not in text


def test_an_unreachable_scheduler_message_is_cut(monkeypatch):
    distributed = pytest.importorskip("distributed")
    from shrm.sweep.run import _client

    def refuse(*a, **kw):
        raise OSError("y" * 400)

    monkeypatch.setattr(distributed, "Client", refuse)
    with pytest.raises(ShrmError, match="cannot reach the Dask scheduler") as e:
        with _client(2, "tcp://127.0.0.1:9"):
            pass
    assert "y" * 160 in str(e.value) and "y" * 161 not in str(e.value)


def test_short_values_in_messages_are_cut_above_the_limit():
    from shrm.sweep.store import _short

    exact = "a" * 38  # its JSON text is 40 characters: kept whole
    assert _short(exact) == f'"{exact}"'
    assert _short("a" * 39) == '"' + "a" * 36 + "..."


def test_records_are_frozen():
    from shrm.sweep.task import SweepJob

    cfg = load_config(PAPER)
    job = SweepJob(cfg=cfg, settings=sweep_settings(cfg), n_samples=1, chunk_size=1, engine="numpy", path="")
    vol = workspace_volume(np.zeros((1, 3)), 0.1)
    conv = volume_convergence(np.zeros((1, 3)), 0.1, [1])
    for rec, field in ((job, "n_samples"), (vol, "count"), (conv, "voxel")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(rec, field, 2)
    assert isinstance(vol, WorkspaceVolume) and isinstance(conv, VolumeConvergence)


def test_an_empty_cloud_occupies_no_voxel():
    v = workspace_volume(np.zeros((0, 3)), 0.1)
    assert (v.count, v.volume, v.points) == (0, 0.0, 0)
    assert volume_convergence(np.zeros((0, 3)), 0.1, [0]).counts.tolist() == [0]


def test_a_mean_leg_equal_to_the_radii_difference_has_no_home_pose():
    cfg = load_config(PAPER)
    # L - l = 0.5 m exactly, and the mean of three legs of 0.5 m is 0.5 m exactly
    cfg = cfg.replace(modules=(dataclasses.replace(cfg.modules[0], module=type(cfg.modules[0].module)(1.25, 0.75), legs=(1.0, 1.0, 1.0)),))
    arm = Arm.from_config(cfg)
    legs = np.array([[[0.5, 0.5, 0.5]], [[0.5, 0.5, 0.5 + 3e-16]]])
    s = evaluate(arm, legs, cfg.wrench, engine="numpy")
    assert s.status[0] == NO_HOME and s.status[1] != NO_HOME


def test_the_table_route_is_taken_with_a_box_and_the_compiled_engine_only():
    pytest.importorskip("numba", reason="numba (extra 'fast') not installed")
    cfg = load_config(PAPER)
    arm, s = Arm.from_config(cfg), sweep_settings(cfg)
    box = (s.leg_min, s.leg_max)
    legs = np.broadcast_to(np.array([m.legs for m in cfg.modules]), (2, cfg.n, 3))
    assert evaluate(arm, legs, cfg.wrench, engine="numba", box=box).route == "table"
    assert evaluate(arm, legs, cfg.wrench, engine="numba").route == "continuation"
    assert evaluate(arm, legs, cfg.wrench, engine="numpy", box=box).route == "continuation"
