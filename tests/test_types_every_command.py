"""Every command of the CLI on an arm of each module type: 3-RPS (examples/rps3.toml), a mixed
arm of 3-RPS and 2-UPS/PS+RPS modules (examples/mixed.toml) and the toy type
(tests/toytype/data/toy_mixed.toml, registered for the call).  One run per command and config,
in process (:func:`shrm.cli.main`), each with a check of what it wrote."""
import contextlib
import json
import xml.etree.ElementTree as ET
from dataclasses import replace

import numpy as np
import pytest

from conftest import EXAMPLES, ROOT
from shrm.arm.solve import solve_arm
from shrm.cli import main
from shrm.io.config import load_config
from shrm.tolerances import MODE_MATCH_TOL_DEFAULT
from toytype import registered

CONFIGS = {"rps3": EXAMPLES / "rps3.toml", "mixed": EXAMPLES / "mixed.toml",
           "toy": ROOT / "tests" / "toytype" / "data" / "toy_mixed.toml"}
#: how far the IK target and the path move the end from the config's end position (m)
MOVE_M = 0.02
#: end positions (m) from the frames of the JSON report agree to this (m); the chain multiplies
#: 4x4 transforms of O(1) m: a few ulps
CHAIN_TOL_M = 1e-12
#: legs from the IK reproduce its target to this (m): the IK's position tolerance scale
IK_TOL_M = 1e-8


def _context(name):
    """The toy types registered for the toy config, nothing otherwise."""
    return registered() if name == "toy" else contextlib.nullcontext()


def _run(name, *args):
    with _context(name):
        return main([args[0], str(CONFIGS[name]), *args[1:]])


def _solved(name, legs=None):
    with _context(name):
        cfg = load_config(CONFIGS[name])
        if legs is not None:  # the config at other legs
            cfg = replace(cfg, modules=tuple(replace(m, legs=tuple(map(float, r))) for m, r in zip(cfg.modules, legs)))
        return cfg, solve_arm(cfg)


@pytest.mark.parametrize("name", ["rps3", "mixed"])
def test_solve_gives_each_module_the_working_mode_its_type_continues_to(name):
    """The working mode of a module without mode/pose_hint is its type's continuation from the
    home pose (for 3-RPS: not the 2-UPS/PS+RPS continuation)."""
    cfg, sol = _solved(name)
    for mc, ms in zip(cfg.modules, sol.modules):
        assert ms.how == "continuation"
        p, failed = mc.module.continuation(np.array(mc.legs))
        assert not failed
        assert mc.module.pose_distance(ms.working, p) <= MODE_MATCH_TOL_DEFAULT
        assert np.max(np.abs(mc.module.ik(ms.working) - np.array(mc.legs))) <= IK_TOL_M


@pytest.mark.parametrize("name", CONFIGS)
def test_solve_tables(name, capsys):
    assert _run(name, "solve") == 0
    out = capsys.readouterr().out
    assert out.count("<- working") == len(_solved(name)[0].modules)


@pytest.mark.parametrize("name", CONFIGS)
def test_solve_json_frames_chain_to_the_end(name, capsys):
    assert _run(name, "solve", "--json") == 0
    d = json.loads(capsys.readouterr().out)
    T = np.eye(4)
    for k, m in enumerate(d["modules"]):
        np.testing.assert_allclose(np.array(m["base_frame"]) @ np.array(m["working"]["transform"]),
                                   m["platform_frame"], atol=CHAIN_TOL_M)
        T = np.array(m["platform_frame"])
    np.testing.assert_allclose(T[:3, 3], d["end"]["position"], atol=CHAIN_TOL_M)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["rps3", "mixed"])
def test_solve_certify_agrees_with_the_float_solve(name, capsys):
    assert _run(name, "solve", "--certify", "--json") == 0
    d = json.loads(capsys.readouterr().out)
    _, sol = _solved(name)
    for m, ms in zip(d["modules"], sol.modules):
        assert m["working"]["index"] == ms.working_index
        assert len(m["assembly_modes"]) == len(ms.modes)


@pytest.mark.parametrize("name", CONFIGS)
def test_ik_legs_reproduce_the_target_through_solve(name, capsys):
    target = _solved(name)[1].frames.end_position + MOVE_M
    assert _run(name, "ik", "--target", *map(str, target), "--json") == 0
    d = json.loads(capsys.readouterr().out)
    legs = [m["legs"] for m in d["modules"]]
    cfg, sol = _solved(name, legs)
    np.testing.assert_allclose(sol.frames.end_position, target, atol=IK_TOL_M)
    assert [tuple(m["pose"]) for m in d["modules"]] == [mc.module.pose_names for mc in cfg.modules]


def test_ik_table_names_each_type_s_legs_and_pose(capsys):
    """The toy arm's table heads its toy modules with their names (legs p1.., pose x, y, z in m)
    and its 2-UPS/PS+RPS module with its own."""
    target = _solved("toy")[1].frames.end_position + MOVE_M
    assert _run("toy", "ik", "--target", *map(str, target)) == 0
    heads = [s for s in capsys.readouterr().out.splitlines() if s.startswith("module ")]
    assert len(heads) == 2 and "p1 (m)" in heads[0] and "x (m)" in heads[0] and "beta (deg)" in heads[1]


@pytest.mark.parametrize("name", CONFIGS)
def test_path_writes_its_samples(name, tmp_path):
    end = _solved(name)[1].frames.end_position
    out = tmp_path / "path.csv"
    assert _run(name, "path", "--line", *map(str, end), "--to", *map(str, end + MOVE_M), "--steps", "3",
                "-o", str(out)) == 0
    rows = [r for r in out.read_text().splitlines() if r and not r.startswith("#")]
    assert len(rows) == 1 + 4  # a header and the samples 0..3


@pytest.mark.parametrize("name", CONFIGS)
def test_plot_and_view_write_their_files(name, tmp_path):
    png, html = tmp_path / "arm.png", tmp_path / "arm.html"
    assert _run(name, "plot", "-o", str(png)) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert _run(name, "view", "-o", str(html), "--steps", "2") == 0
    assert "<html" in html.read_text()[:2000].lower()


@pytest.mark.parametrize("name", ["rps3", "mixed"])
def test_export_mjcf_has_a_body_per_module(name, tmp_path):
    xml = tmp_path / "arm.xml"
    assert _run(name, "export-mjcf", "-o", str(xml)) == 0
    root = ET.parse(xml).getroot()
    assert root.tag == "mujoco" and len(root.findall(".//body")) >= len(_solved(name)[0].modules)


def test_export_mjcf_of_a_joint_mujoco_has_no_model_for_is_one_line(tmp_path, capsys):
    """The toy's legs are single P joints, which the MJCF writer does not model (U, R, S bases):
    exit 2 and one line naming the leg and the joint."""
    assert _run("toy", "export-mjcf", "-o", str(tmp_path / "arm.xml")) == 2
    err = [s for s in capsys.readouterr().err.splitlines() if not s.startswith("shrm: compiling")]
    assert len(err) == 1 and err[0].startswith("shrm: error: ") and "leg p1" in err[0] and "'P'" in err[0]


@pytest.mark.slow
@pytest.mark.parametrize("name", CONFIGS)
def test_sweep_and_plot_map(name, tmp_path, capsys):
    """The sweep runs on every config; its map is drawn.  The toy arm (two translating modules under
    a 2-UPS/PS+RPS) has no leg motion that turns its end about z, so every sample's arm Jacobian
    is singular (status "singular Jacobian" or "singular path"): plot-map then says in one line
    that there is nothing to draw."""
    store, png = tmp_path / "map.zarr", tmp_path / "map.png"
    assert _run(name, "sweep", "--samples", "8", "-o", str(store), "--workers", "1") == 0
    capsys.readouterr()
    code = main(["plot-map", str(store), "-o", str(png)])
    if name == "toy":
        err = capsys.readouterr().err.strip().splitlines()
        assert code == 2 and len(err) == 1 and "no sample with status ok" in err[0]
        return
    assert code == 0
    assert png.stat().st_size > 0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["rps3", "mixed"])
@pytest.mark.parametrize("engine", ["mujoco", "opensees", "bertini"])
def test_verify(name, engine, capsys):
    pytest.importorskip({"mujoco": "mujoco", "opensees": "openseespy", "bertini": "bertini"}[engine])
    assert _run(name, "verify", "--engine", engine, "--json") == 0
    assert json.loads(capsys.readouterr().out)


def test_the_default_continuation_names_the_first_module_whose_path_fails_and_its_index():
    """ModuleType.continuation_info's default: a SingularityError naming the first failed module
    of the batch, with its index (solve_modules retries the modules before it)."""
    from dataclasses import dataclass

    from shrm.errors import SingularityError
    from toytype import Toy3P

    @dataclass(frozen=True)
    class Stuck(Toy3P):  # the toy whose second module's path does not converge
        def follow(self, r0, r1, start, *, engine=None):
            p, _ = super().follow(r0, r1, start, engine=engine)
            return p, np.array([True, False, False])

    mod = Stuck.stack([Stuck(L=1.0, l=0.9)] * 3)
    legs = np.array([[1.2, 1.1, 1.3]] * 3)
    with pytest.raises(SingularityError, match="^b: following") as e:
        mod.continuation_info(legs, where=["a", "b", "c"])
    assert e.value.index == 1
    p, info = Toy3P.stack([Toy3P(L=1.0, l=0.9)] * 3).continuation_info(legs, where=["a", "b", "c"])
    assert info == {} and np.allclose(Toy3P(L=1.0, l=0.9).ik(p), legs)
