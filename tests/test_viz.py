"""Static figures, geometry, leg path and the HTML viewer (shrm.viz); the browser check is in
test_viz_browser.py.  Pinned numbers come from the engine (shrm.solve_arm on
examples/paper.toml), never from the pictures."""
import dataclasses
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import shrm
from shrm.cli import main
from shrm.arm.model import Arm
from shrm.modules import UpsPsRps
from shrm.modules.ups_ps_rps.ik import module_ik

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "examples" / "paper.toml"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def sol():
    return shrm.solve_arm(shrm.load_config(PAPER))


def assert_png(path):
    from PIL import Image

    data = Path(path).read_bytes()
    assert data[:8] == PNG_MAGIC, f"{path} is not a PNG"
    with Image.open(path) as im:
        im.verify()
    with Image.open(path) as im:
        w, h = im.size
        assert w > 200 and h > 200
        a = np.asarray(im.convert("RGB"))
    assert (a != a[0, 0]).any(-1).mean() > 0.02, "image is (nearly) blank"


# -- the core stays free of plotting packages ---------------------------------------------------

def test_import_shrm_does_not_import_plotting_packages():
    code = ("import sys, shrm, shrm.viz, shrm.viz.cli, shrm.cli; shrm.cli.build_parser(); "
            "bad = [m for m in ('matplotlib', 'plotly', 'PIL') if m in sys.modules]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_missing_matplotlib_names_the_extra(tmp_path):
    code = ("import sys; sys.modules['matplotlib'] = None; from shrm.cli import main; "
            f"sys.exit(main(['plot', {str(PAPER)!r}, '-o', {str(tmp_path / 'a.png')!r}]))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip() == "shrm: error: matplotlib is not installed; install it with: pip install 'shrm[plot]'"
    assert not (tmp_path / "a.png").exists()


def test_missing_plotly_names_the_extra(tmp_path):
    code = ("import sys; sys.modules['plotly'] = None; from shrm.cli import main; "
            f"sys.exit(main(['view', {str(PAPER)!r}, '-o', {str(tmp_path / 'a.html')!r}]))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 2
    assert "pip install 'shrm[plot]'" in r.stderr and "plotly" in r.stderr


# -- every command writes a valid file ---------------------------------------------------------

@pytest.mark.parametrize("extra", [[], ["--frames"], ["--ellipsoid"], ["--modes", "1"], ["--modes", "4", "--frames"],
                                   ["--kind", "bars"]], ids=lambda e: " ".join(e) or "arm")
def test_plot_writes_png(tmp_path, extra):
    out = tmp_path / "fig.png"
    assert main(["plot", str(PAPER), "-o", str(out), "--dpi", "50", *extra]) == 0
    assert_png(out)


def test_plot_svg(tmp_path):
    out = tmp_path / "fig.svg"
    assert main(["plot", str(PAPER), "-o", str(out), "--kind", "bars"]) == 0
    assert out.read_text()[:200].lstrip().startswith("<?xml")


def test_modes_out_of_range_exit_2(tmp_path):
    out = tmp_path / "m.png"
    r = subprocess.run([sys.executable, "-m", "shrm", "plot", str(PAPER), "--modes", "5", "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "module 5 out of range" in r.stderr and "1..4" in r.stderr
    assert "Traceback" not in r.stderr and not out.exists()


@pytest.mark.parametrize("argv, message", [
    (["plot", "--modes", "0"], "module 0 out of range"),
    (["plot", "--kind", "bars", "--ellipsoid"], "--kind bars takes none"),
    (["plot", "--modes", "1", "--ellipsoid"], "--ellipsoid belongs to the arm picture"),
])
def test_bad_options_exit_2(tmp_path, capsys, argv, message):
    out = tmp_path / ("x.html" if argv[0] == "view" else "x.png")
    assert main([argv[0], str(PAPER), "-o", str(out), *argv[1:]]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("argv, message", [
    (["plot", "--dpi", "0"], "argument --dpi: must be a finite positive number"),
    (["view", "--steps", "-1"], "argument --steps: must be between 0 and"),
])
def test_bad_numbers_exit_2(tmp_path, capsys, argv, message):
    """Numeric options are checked by argparse (shrm.cliargs): one line, exit 2."""
    out = tmp_path / ("x.html" if argv[0] == "view" else "x.png")
    with pytest.raises(SystemExit) as e:
        main([argv[0], str(PAPER), "-o", str(out), *argv[1:]])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


@pytest.mark.parametrize("cmd, name, message", [
    ("plot", "x.jpeg2", "unknown image type"), ("view", "x.png", "HTML file"),
    ("plot", "missing/x.png", "does not exist")])
def test_bad_output_exit_2(tmp_path, capsys, cmd, name, message):
    assert main([cmd, str(PAPER), "-o", str(tmp_path / name)]) == 2
    assert message in capsys.readouterr().err


def test_view_writes_self_contained_html(tmp_path):
    out = tmp_path / "arm.html"
    assert main(["view", str(PAPER), "-o", str(out), "--steps", "8"]) == 0
    text = out.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html>") and text.rstrip().endswith("</html>")
    assert '<script src="http' not in text
    assert not re.findall(r"<script[^>]*\bsrc\s*=", text, flags=re.I), "a script is loaded from elsewhere"
    assert not re.findall(r"<link[^>]*\bhref\s*=", text, flags=re.I)
    assert len(text) > 1_000_000, "plotly.js is not embedded"
    assert "Plotly.newPlot" in text and "data-shrm-errors" in text
    assert '"s=0.000"' in text and '"s=1.000"' in text  # frame names of the 9 slider positions


def test_view_without_slider(tmp_path):
    out = tmp_path / "arm.html"
    assert main(["view", str(PAPER), "-o", str(out), "--steps", "0"]) == 0
    assert "Plotly.addFrames" not in out.read_text(encoding="utf-8")


# -- the geometry drawn is the solver's ---------------------------------------------------------

def _lengths(g):
    """|platform joint - base joint| of every leg, (..., n, legs) (m)."""
    return np.stack([np.linalg.norm(b - a, axis=-1) for a, b in zip(g.base_joints, g.platform_joints)], -2)


def test_geometry_legs_and_chaining(sol):
    from shrm.viz import arm_drawing

    g = arm_drawing(sol.arm, sol.poses)
    np.testing.assert_allclose(_lengths(g)[:, :3], sol.legs, atol=1e-12)
    # module i+1 stands on module i's platform: O_(i+1) = o_i (Eq. 19)
    np.testing.assert_allclose(g.base_centers[1:], g.platform_centers[:-1], atol=1e-12)
    np.testing.assert_allclose(g.platform_centers, sol.frames.centers, atol=1e-12)
    # PS leg length |O_i o_i| = Z_i, and it runs from O_i to o_i
    np.testing.assert_allclose(_lengths(g)[:, 3], np.abs(sol.poses[:, 0]), atol=1e-12)
    np.testing.assert_allclose(np.array(g.base_joints)[:, 3], g.base_centers, atol=1e-15)
    np.testing.assert_allclose(np.array(g.platform_joints)[:, 3], g.platform_centers, atol=1e-15)
    # platform joints are l from o_i, base joints L from O_i
    P, A = np.array(g.platform_joints)[:, :3], np.array(g.base_joints)[:, :3]
    np.testing.assert_allclose(np.linalg.norm(P - g.platform_centers[:, None], axis=-1),
                               np.broadcast_to(_key(sol, "l")[:, None], (4, 3)), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(A - g.base_centers[:, None], axis=-1),
                               np.broadcast_to(_key(sol, "L")[:, None], (4, 3)), atol=1e-12)


def test_geometry_batch_equals_loop(sol):
    from shrm.viz import arm_drawing

    rng = np.random.default_rng(0)
    poses = sol.poses + rng.normal(scale=0.02, size=(5, 4, 3))
    gb = arm_drawing(sol.arm, poses)
    for k in range(5):
        gk = arm_drawing(sol.arm, poses[k])
        np.testing.assert_allclose(gb.platform2world[k], gk.platform2world, atol=1e-14)
        for a, b in zip(gb.base_joints + gb.platform_joints, gk.base_joints + gk.platform_joints):
            np.testing.assert_allclose(a[k], b, atol=1e-14)


def test_module_geometry_is_module_ik(sol):
    from shrm.viz import module_geometry

    ms = sol.modules[0]
    m = len(ms.modes)
    g = module_geometry(sol.arm.modules[0], ms.modes)
    np.testing.assert_allclose(_lengths(g)[:, 0, :3], np.broadcast_to(sol.legs[0], (m, 3)), atol=1e-9)


# -- the viewer's leg path runs along the working branch ----------------------------------------

def test_path_from_home_to_working(sol):
    from shrm.viz import working_path
    from shrm.modules.ups_ps_rps.working_mode import home_pose

    p = working_path(sol.arm, sol.legs, sol.poses, steps=10)
    assert p.poses.shape == (11, 4, 3) and p.legs.shape == (11, 4, 3)
    np.testing.assert_allclose(p.s, np.linspace(0, 1, 11))
    for k in range(4):
        np.testing.assert_allclose(p.poses[0, k], home_pose(_key(sol, "L")[k], _key(sol, "l")[k], sol.legs[k])[0], atol=1e-12)
    np.testing.assert_allclose(p.poses[-1], sol.poses, atol=1e-9)
    np.testing.assert_allclose(p.legs[-1], sol.legs, atol=1e-15)
    np.testing.assert_allclose(module_ik(_key(sol, "L"), _key(sol, "l"), p.poses), p.legs, atol=1e-9)
    # consecutive frames are close: no branch jump
    assert np.abs(np.diff(p.poses, axis=0)).max() < 0.1


def test_path_backward_from_configured_mode(sol):
    """A module put in another mode by index is tracked back from that mode: the path ends in it."""
    from shrm.viz import working_path

    cfg = sol.config
    mods = list(cfg.modules)
    mods[1] = dataclasses.replace(mods[1], mode=6)  # Z = 0.6748 m (engine run; Table II root)
    s2 = shrm.solve_arm(cfg.replace(modules=tuple(mods)))
    assert s2.modules[1].how == "index"
    back = np.array([m.how != "continuation" for m in s2.modules])
    p = working_path(s2.arm, s2.legs, s2.poses, back, steps=12)
    np.testing.assert_allclose(p.poses[-1], s2.poses, atol=1e-12)
    np.testing.assert_allclose(module_ik(_key(s2, "L"), _key(s2, "l"), p.poses), p.legs, atol=1e-9)
    np.testing.assert_allclose(p.legs[0, 1], np.full(3, np.mean(s2.legs[1])), atol=1e-15)


def test_path_meeting_a_singularity_names_the_module():
    """The viewer follows the working mode's continuation: a leg path through a fold (the legs of
    tests/test_working_mode.py) is refused, naming the module and the way out."""
    from shrm.viz import working_path

    legs = [[1.6599155144732247, 0.5455190114937067, 1.5604476434834353]]
    with pytest.raises(shrm.SingularityError, match=r"module 1: the path from the home pose .*\(steps=0"):
        working_path(Arm([UpsPsRps(1.0, 0.8)], [0.0]), legs, [[1.0, 0.0, 0.0]], steps=4)


def test_path_rejects_bad_steps(sol):
    from shrm.viz import working_path

    with pytest.raises(shrm.ShrmError, match="steps"):
        working_path(sol.arm, sol.legs, sol.poses, steps=0)


# -- the ellipsoid is the compliance's ----------------------------------------------------------

def test_ellipsoid_contains_the_deformation(sol):
    """Under a pure force F, dp = C_tt F lies on {C_tt f : |f| = |F|}: |C_tt^-1 dp| = |F|."""
    from shrm.viz import deflection_ellipsoid

    C = sol.statics.compliance
    F = np.asarray(sol.config.force)
    ell = deflection_ellipsoid(C, np.linalg.norm(F))
    Ctt = C[:3, :3]
    np.testing.assert_allclose(ell.axes @ np.diag(ell.semi_axes) @ ell.axes.T, np.linalg.norm(F) * Ctt,
                               rtol=1e-12, atol=1e-18)
    dp = Ctt @ F
    assert np.linalg.norm(np.linalg.solve(Ctt, dp)) == pytest.approx(np.linalg.norm(F), rel=1e-12)
    # surface points: c + s * M u with |u| = 1
    x, y, z = ell.surface(np.array([1.0, 2.0, 3.0]), scale=10.0)
    p = np.stack([x, y, z], -1).reshape(-1, 3) - [1.0, 2.0, 3.0]
    u = np.linalg.solve(10.0 * ell.axes @ np.diag(ell.semi_axes), p.T).T
    np.testing.assert_allclose(np.linalg.norm(u, axis=-1), 1.0, atol=1e-9)


def test_nice_scale():
    from shrm.viz.ellipsoid import nice_scale

    assert nice_scale(0.00947, 0.49) == 50.0
    assert nice_scale(1.0, 1.0) == 1.0
    assert nice_scale(1.0, 3.0) == 2.0


# -- the pictures show the engine's numbers ------------------------------------------------------

def test_bars_heights_are_the_statics(sol):
    from shrm.viz.bars_figure import plot_bars

    fig = plot_bars(sol)
    axes = fig.axes
    expect = [sol.statics.forces[:, :3], sol.statics.forces[:, 3:], sol.statics.deflections[:, :3],
              sol.statics.deflections[:, 3:]]
    for ax, e in zip(axes, expect):
        h = np.array([p.get_height() for p in ax.patches]).reshape(3, -1).T  # (module, j)
        np.testing.assert_allclose(h, e, rtol=1e-12)


def test_modes_figure_titles(sol):
    from shrm.viz.arm_figure import plot_modes

    fig = plot_modes(sol, 1)
    titles = [ax.get_title() for ax in fig.axes]
    assert len(titles) == len(sol.modules[0].modes) == 8
    assert "(working)" in titles[sol.modules[0].working_index]
    assert "Z = 1.2490 m" in titles[sol.modules[0].working_index]  # engine run, Table II root 1.2490


def test_viewer_hover_text_has_pose_and_legs(sol):
    from shrm.viz.viewer import viewer_figure

    fig = viewer_figure(sol, steps=4)
    assert len(fig.frames) == 5
    centres = [t for t in fig.data if t.name.startswith("platform centres")][0]
    Z, b, lam = sol.poses[2]
    t = centres.text[2]
    assert f"Z = {Z:.4f} m" in t and f"β = {b:.4f} rad" in t and f"λ = {lam:.4f} rad" in t
    assert "legs r = (0.9000, 1.1000, 1.2000) m" in t  # examples/paper.toml module 3
    np.testing.assert_allclose([centres.x[-1], centres.y[-1], centres.z[-1]], sol.frames.end_position,
                               atol=1e-12)


def test_viz_functions_reject_unknown_kwargs(sol):
    from shrm.viz.arm_figure import plot_arm
    from shrm.viz.viewer import viewer_figure

    with pytest.raises(TypeError):
        plot_arm(sol, ellipse=True)
    with pytest.raises(TypeError):
        viewer_figure(sol, step=3)


# -- extreme numbers: one error line, no picture of overflowed numbers, no file ------------------

def _config_with(tmp_path, **replace):
    """examples/paper.toml with whole lines replaced: key -> new line (e.g. force="force = [...]")."""
    lines = PAPER.read_text().splitlines()
    for key, line in replace.items():
        lines = [line if ln.split("=")[0].strip() == key else ln for ln in lines]
    path = tmp_path / "extreme.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _leftovers(directory, keep):
    return sorted(p.name for p in Path(directory).iterdir() if p.name not in keep)


@pytest.mark.parametrize("replace, extra", [
    (dict(force="force = [-30.0, -30.0, 1e308]"), ["--ellipsoid"]),  # was: "Axis limits cannot be NaN or Inf"
    (dict(force="force = [-30.0, -30.0, 1e308]"), ["--kind", "bars"]),  # was: "arange: cannot compute length"
    (dict(E="E = 1e308", S="S = 1e308"), ["--ellipsoid"]),  # was: drawn from an infinite spring stiffness
], ids=["load-ellipsoid", "load-bars", "material-ellipsoid"])
def test_plot_extreme_config_is_one_error_line_and_no_file(tmp_path, replace, extra):
    cfg = _config_with(tmp_path, **replace)
    out = tmp_path / "fig.png"
    out.write_bytes(b"previous picture")  # an older picture stays as it was
    r = subprocess.run([sys.executable, "-m", "shrm", "plot", str(cfg), "-o", str(out), "--dpi", "30", *extra],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("shrm: error: ") and r.stderr.count("\n") == 1, r.stderr
    assert "[material]" in r.stderr or "material" in r.stderr.lower()
    assert out.read_bytes() == b"previous picture"
    assert _leftovers(tmp_path, {"extreme.toml", "fig.png"}) == []


def _doctored(sol, **statics):
    return dataclasses.replace(sol, statics=dataclasses.replace(sol.statics, **statics))


def test_figures_name_the_quantity_that_cannot_be_drawn(sol):
    from shrm.errors import ShrmError
    from shrm.viz.arm_figure import plot_arm
    from shrm.viz.bars_figure import plot_bars

    k = np.array(sol.statics.spring_stiffness)
    k[:, :3] = np.inf  # E S overflowed
    with pytest.raises(ShrmError, match=r"^the spring stiffness: not finite \(12 of 24 entries inf or nan\); "
                                        r"check \[material\] and \[load\]"):
        plot_bars(_doctored(sol, spring_stiffness=k))
    with pytest.raises(ShrmError, match="^the spring stiffness: not finite"):
        plot_arm(_doctored(sol, spring_stiffness=k), ellipsoid=True)
    plot_arm(_doctored(sol, spring_stiffness=k))  # without the ellipsoid the statics are not drawn
    with pytest.raises(ShrmError, match=r"^the compliance ellipsoid \(semi-axes \|F\| eig C_tt\): too large to draw"):
        plot_arm(_doctored(sol, compliance=sol.statics.compliance * 1e120), ellipsoid=True)
    with pytest.raises(ShrmError, match=r"^the spring forces: too large to draw \(largest magnitude 1e\+200 N"):
        plot_bars(_doctored(sol, forces=np.full_like(sol.statics.forces, 1e200)))
    with pytest.raises(ShrmError, match="^the deformation C W: not finite"):
        plot_arm(_doctored(sol, deformation=np.full(6, np.nan)), ellipsoid=True)


def test_tiny_load_still_draws_the_ellipsoid(tmp_path):
    cfg = _config_with(tmp_path, force="force = [1e-320, 0.0, 0.0]")  # semi-axes underflow to ~0
    out = tmp_path / "fig.png"
    assert main(["plot", str(cfg), "-o", str(out), "--dpi", "40", "--ellipsoid"]) == 0
    assert_png(out)


def test_failed_write_leaves_no_file(tmp_path, sol):
    from shrm.errors import ShrmError
    from shrm.viz.cli import save_figure
    from shrm.viz.viewer import write_viewer

    class Failing:
        def savefig(self, path, **kw):
            Path(path).write_bytes(b"half a PNG")
            raise OSError(28, "No space left on device")

    out = tmp_path / "fig.png"
    with pytest.raises(ShrmError, match=r"fig.png: cannot write: No space left on device$"):
        save_figure(Failing(), out, dpi=50)
    assert _leftovers(tmp_path, set()) == []
    with pytest.raises(ShrmError, match="cannot write: it is a directory"):
        write_viewer(sol, tmp_path, steps=0)
    assert _leftovers(tmp_path, set()) == []


def _key(sol, key):
    """The 2-UPS/PS+RPS parameter ``key`` ("L" or "l", m) of each module of a solved arm, (n,)."""
    return np.array([m.params[key] for m in sol.config.modules])
