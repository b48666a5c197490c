"""Guards of the CLI and the arm functions that mutation testing found untested
(tools/mutate.py): each test fails when its guard is changed."""
import argparse
import sys

import numpy as np
import pytest

import shrm
from shrm import cli
from shrm.cliargs import int_range, positive_float
from shrm.arm.model import Arm
from shrm.errors import ShrmError
from shrm.modules import UpsPsRps


def test_positive_float_bounds():
    parse = positive_float(10.0)
    assert parse("1e-300") == 1e-300 and parse("0.5") == 0.5 and parse("10") == 10.0
    for bad in ("0", "-1e-9", "nan", "inf", "10.000001"):
        with pytest.raises(argparse.ArgumentTypeError):
            parse(bad)


def test_int_range_is_inclusive():
    parse = int_range(0, 2000)
    assert parse("0") == 0 and parse("2000") == 2000
    for bad in ("-1", "2001", "1.5"):
        with pytest.raises(argparse.ArgumentTypeError):
            parse(bad)


def test_internal_error_names_the_innermost_shrm_frame(monkeypatch, capsys, tmp_path):
    """A bug inside shrm (here: the modes' fk_all made to return None) is one line naming the file
    and line of shrm where it was raised, exit 2."""
    import inspect
    import shrm.arm.solve as solve
    monkeypatch.setattr(solve, "fk_all_modules", lambda *a, **k: [None])
    cfg = tmp_path / "arm.toml"
    cfg.write_text("[[modules]]\nL = 1.0\nl = 0.8\nlegs = [1.1, 1.2, 1.25]\n")
    code = cli.main(["solve", str(cfg)])
    err = capsys.readouterr().err
    src, first = inspect.getsourcelines(solve.solve_modules)
    line = first + next(i for i, t in enumerate(src) if "count = np.array(" in t)
    assert code == 2 and err.count("\n") == 1
    assert err.startswith(f"shrm: error: internal error (AttributeError at solve.py:{line}: "), err
    assert err.rstrip().endswith("please report it with the command and the config file")


def test_broken_pipe_is_exit_0(monkeypatch):
    import shrm.io.config as config

    def pipe(path):
        raise BrokenPipeError
    monkeypatch.setattr(config, "load_config", pipe)
    assert cli.main(["solve", "x.toml"]) == 0


def test_home_pose_needs_mean_leg_above_the_gap():
    from shrm.modules.ups_ps_rps.working_mode import home_pose
    with pytest.raises(ShrmError, match="home pose does not exist"):
        home_pose(1.0, 0.5, [0.5, 0.5, 0.5])  # r_bar = |L - l| exactly: Z would be 0
    pose, _ = home_pose(1.0, 0.5, [0.5, 0.5, 0.5 + 3e-9])
    assert pose[0] > 0


def test_forward_velocity_checks_batch_shapes():
    from shrm.modules.ups_ps_rps.arm import forward_velocity
    poses = np.array([[1.0, 0.1, 0.1], [1.1, 0.0, 0.2]])
    # (named by the poses and rates the caller gave, not by arrays made from them)
    with pytest.raises(ShrmError, match=r"forward_velocity: batch shapes do not broadcast: poses \(2,\), rates \(3,\)"):
        forward_velocity(1.0, 0.8, poses, np.zeros((3, 3)))
    tw, cond = forward_velocity(1.0, 0.8, poses, np.zeros((2, 3)))
    assert tw.shape == (2, 6) and cond.shape == (2,)


def test_statics_error_names_the_module_of_a_batched_arm():
    L, l = np.ones((2, 3)), np.full((2, 3), 0.8)
    poses = np.tile([1.0, 0.1, 0.1], (2, 3, 1))
    poses[1, 2, 0] = 0.0  # arm 1, module 3: Z = 0
    legs = shrm.module_ik(L, l, poses)
    with pytest.raises(ShrmError, match=r"\(arm 1\), module 3: Z = 0"):
        shrm.arm_statics(L, l, legs, poses, np.ones((2, 6)))


def test_numba_available_is_false_when_numba_cannot_be_imported(monkeypatch):
    from shrm import engine
    import importlib.util
    monkeypatch.delitem(sys.modules, "numba", raising=False)
    monkeypatch.setattr(importlib.util, "find_spec", lambda name: None)
    assert engine.numba_available() is False


def test_numba_available_is_false_when_numba_is_installed_but_broken(monkeypatch):
    import builtins
    import importlib.util
    from shrm import engine
    monkeypatch.delitem(sys.modules, "numba", raising=False)
    monkeypatch.setattr(importlib.util, "find_spec", lambda name: object())
    real_import = builtins.__import__

    def broken(name, *args, **kwargs):
        if name == "numba":
            raise ImportError("numba built for another numpy")
        return real_import(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", broken)
    assert engine.numba_available() is False


def test_module_objects_are_frozen():
    """A module object's sizes are part of the arm's identity: they cannot be changed in place."""
    import dataclasses
    from shrm.modules.ups_ps_rps.module import UpsPsRps
    m = UpsPsRps(L=1.0, l=0.8)
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.L = 2.0
    assert m.dof == 3 and m.size == 1.0


def test_results_are_frozen():
    import dataclasses
    fk = shrm.module_fk_all(1.0, 0.8, [1.1, 1.2, 1.25])
    tr = shrm.module_fk_track(1.0, 0.8, [1.1, 1.2, 1.25], fk.modes()[0][-1])
    for res, name in ((fk, "poses"), (tr, "poses")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(res, name, None)


def test_spring_stiffness_rejects_an_underflow_to_zero():
    from shrm.modules.ups_ps_rps.springs import spring_stiffness
    legs, poses = [1.1, 1.2, 1.3], [1.0, 0.1, 0.1]
    assert np.all(spring_stiffness(legs, poses) > 0)
    with pytest.raises(ShrmError, match="spring r1 is 0 N/m, not a positive finite number"):
        spring_stiffness(legs, poses, E=1e-300, S=1e-300)  # E S underflows to 0


def test_export_mjcf_needs_its_output(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["export-mjcf", "examples/paper.toml"])
    assert e.value.code == 2
    assert "the following arguments are required: -o/--output" in capsys.readouterr().err


def test_progress_bar_of_an_empty_job_is_full():
    import io
    from shrm.progress import Progress

    class TTY(io.StringIO):
        def isatty(self):
            return True
    out = TTY()
    bar = Progress("work", stream=out)
    bar.update(0, 0)
    bar.close()
    assert "[" + "#" * 30 + "]" in out.getvalue() and "#" * 31 not in out.getvalue()


def test_missing_plot_package_names_the_package_and_the_extra(monkeypatch):
    import importlib
    from shrm.errors import MissingExtraError
    from shrm.viz import _deps
    real = importlib.import_module

    def missing(name, *args):
        if name.startswith("matplotlib"):
            raise ModuleNotFoundError("No module named 'matplotlib'", name=None)
        return real(name, *args)
    monkeypatch.setattr(importlib, "import_module", missing)
    with pytest.raises(MissingExtraError) as e:
        _deps.require("matplotlib.pyplot")
    assert e.value.package == "matplotlib" and e.value.extra == "plot"


def test_long_internal_error_text_is_cut_to_its_limit():
    """An exception text longer than the limit is cut to exactly ``limit`` characters, ending
    in "..."; a shorter one is kept whole (on one line)."""
    long = "x" * 300
    cut = cli._one_line(long, 200)
    assert len(cut) == 200 and cut == "x" * 197 + "..."
    assert cli._one_line("a\nb", 200) == "a b"
    assert cli._one_line("y" * 200, 200) == "y" * 200


def test_solve_reports_progress_module_by_module():
    """solve_arm's progress callback gets (k, n) for k = 1 .. n, the last call (n, n)."""
    from shrm.arm.solve import solve_arm
    from shrm.io.config import load_config
    cfg = load_config("examples/paper.toml")
    calls = []
    solve_arm(cfg, progress=lambda i, n: calls.append((i, n)))
    n = cfg.n
    assert calls[-n:] == [(k, n) for k in range(1, n + 1)]


def test_arm_config_default_load_is_the_config_files_default():
    """An ArmConfig made in Python without a load carries none, as a config file without a
    [load] table: force and torque zero."""
    from shrm.io.config import ArmConfig, parse_config
    from_file = parse_config({"modules": [{"L": 1.0, "l": 0.8, "legs": [1.1, 1.2, 1.25]}]})
    made = ArmConfig(modules=from_file.modules)
    assert made.force == from_file.force == (0.0, 0.0, 0.0)
    assert made.torque == from_file.torque == (0.0, 0.0, 0.0)
    assert made.wrench == (0.0,) * 6


def test_a_bad_config_value_is_shown_whole_up_to_its_limit():
    """A bad value of up to 60 characters appears whole in the message; a longer one is cut to
    60, ending in "..."."""
    from shrm.io.config import _show
    assert _show("x" * 58) == repr("x" * 58)  # 60 characters with the quotes
    cut = _show("x" * 59)
    assert len(cut) == 60 and cut.endswith("...")


def test_output_file_replaces_an_existing_writable_file(tmp_path):
    """viz._output.output_file writes over an existing file that may be written (a picture made
    again), atomically, with a new file's permissions."""
    from shrm.viz._output import output_file
    target = tmp_path / "arm.png"
    target.write_bytes(b"old")
    with output_file(target) as tmp:
        with open(tmp, "wb") as f:
            f.write(b"new")
    assert target.read_bytes() == b"new"
    assert [p.name for p in tmp_path.iterdir()] == ["arm.png"]  # no temporary file left


@pytest.mark.parametrize("command", ["plot", "view"])
def test_pictures_need_their_output_file(command, capsys):
    """``shrm plot`` and ``shrm view`` without -o: argparse's one line naming the option, exit 2."""
    with pytest.raises(SystemExit) as e:
        cli.main([command, "examples/paper.toml"])
    assert e.value.code == 2
    assert "the following arguments are required: -o/--output" in capsys.readouterr().err


def test_deflection_ellipsoids_of_a_batch_equal_each_alone():
    """viz.ellipsoid.deflection_ellipsoid takes compliances (..., 6, 6): a batch of two gives
    each one's semi-axes (the eigenvalues of the translational block times the force)."""
    from shrm.viz.ellipsoid import deflection_ellipsoid
    rng = np.random.default_rng(3)
    A = rng.normal(size=(2, 6, 6))
    C = A @ np.swapaxes(A, -1, -2) * 1e-6  # symmetric positive definite, m/N
    both = deflection_ellipsoid(C, 2.0)
    for k in range(2):
        one = deflection_ellipsoid(C[k], 2.0)
        np.testing.assert_allclose(both.semi_axes[k], one.semi_axes, rtol=1e-12)
        np.testing.assert_allclose(np.sort(one.semi_axes), np.sort(2.0 * np.linalg.eigvalsh(C[k, :3, :3])),
                                   rtol=1e-12)


def test_viewer_path_names_the_module_that_misses_its_working_mode():
    """viz.path.working_path: a forward path that does not end at the given working pose is an
    error naming that module (1-based)."""
    from shrm.modules.ups_ps_rps.working_mode import continuation
    from shrm.viz.path import working_path
    L, l = np.array([1.0, 1.0, 1.0]), np.array([0.8, 0.8, 0.8])
    legs = np.array([[1.1, 1.2, 1.25]] * 3)
    working, _ = continuation(L, l, legs)
    modes = shrm.module_fk_all(1.0, 0.8, legs[0])
    other = next(p for p in modes.poses[modes.valid] if np.abs(p - working[0]).max() > 0.1)
    working[1] = other
    with pytest.raises(ShrmError, match=r"^module 2: the path from the home pose ends at"):
        working_path(Arm([UpsPsRps(a, b) for a, b in zip(L, l)], [0.0, 0.5, -0.5]), legs, working, steps=5)


def test_module_geometry_keeps_the_batch_shape():
    """viz.geometry.module_geometry of one pose (3,) has no batch axes; of poses (2, 4, 3),
    batch axes (2, 4); either way one module (n = 1) with its platform centre at the pose's o."""
    from shrm.viz.geometry import module_geometry
    one = module_geometry(UpsPsRps(1.0, 0.8), np.array([1.1, 0.1, 0.2]))
    assert one.base2world.shape == (1, 4, 4) and one.platform_centers.shape == (1, 3)
    np.testing.assert_array_equal(one.base2world[0], np.eye(4))
    poses = np.tile([1.1, 0.1, 0.2], (2, 4, 1))
    many = module_geometry(UpsPsRps(1.0, 0.8), poses)
    assert many.base2world.shape == (2, 4, 1, 4, 4) and many.platform_centers.shape == (2, 4, 1, 3)
    np.testing.assert_array_equal(many.platform_centers[1, 3], one.platform_centers)
