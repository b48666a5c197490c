"""The viewer with a scene (``shrm view CONFIG --scene``), checked on the figure object: one mesh
per obstacle, the legs' clearance colours the scene module's own clearances, the closest pair's
points that clearance apart, the followed curve's hover per frame, and a bad scene one line."""
import numpy as np
import pytest

import shrm
from shrm.cli import main
from shrm.scene import ArmBody, clearances, load_scene
from shrm.viz.scene_layer import leg_names, scene_layer

from conftest import EXAMPLES

SCENE = EXAMPLES / "scenes" / "cell.toml"


@pytest.fixture(scope="module")
def config(tmp_path_factory):
    """examples/paper_limits.toml with leg capsules of radius 0.03 m."""
    text = (EXAMPLES / "paper_limits.toml").read_text()
    text = text.replace("rate_max = 0.5\n", "rate_max = 0.5\nleg_radius = 0.03\n", 1)
    assert "leg_radius" in text
    path = tmp_path_factory.mktemp("scene") / "arm.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def drawn(config):
    from shrm.viz.viewer import viewer_figure

    sol = shrm.solve_arm(shrm.load_config(config))
    body, scene = ArmBody.from_config(sol.config, sol.arm), load_scene(SCENE)
    return sol, body, scene, viewer_figure(sol, steps=0, frame_layer=scene_layer(body, scene))  # the config's pose


def _trace(traces, start):
    return [t for t in traces if (t.name or "").startswith(start)]


def test_one_mesh_per_obstacle(drawn):
    _, _, scene, fig = drawn
    meshes = [t for t in fig.data if t.type == "mesh3d"]
    assert len(meshes) == len(scene.obstacles) == 10
    assert [t.name for t in meshes] == [f"obstacle {j} ({o.kind})" for j, o in enumerate(scene.obstacles, 1)]
    assert all(len(t.i) > 0 and len(t.x) > 2 for t in meshes)
    assert len(_trace(fig.data, "leg capsules")) == 1 and len(_trace(fig.data, "closest pair")) == 1


def test_meshes_lie_on_the_obstacles():
    from shrm.scene import Box, Capsule, HalfSpace, Scene, Sphere
    from shrm.viz.scene_layer import obstacle_traces

    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    obs = (Sphere(np.array([1.0, 0, 2]), 0.3), Capsule(np.array([0, 0, 1.0]), np.array([0.5, 0.5, 2]), 0.2),
           Box(np.array([0, 1.0, 0]), np.array([0.2, 0.4, 0.6]), R),
           HalfSpace(np.array([0, 0, -0.1]), np.array([0.0, 0.6, 0.8])))
    for o, t in zip(obs, obstacle_traces(Scene(obs), (np.zeros(3), np.ones(3)))):
        v = np.column_stack([t["x"], t["y"], t["z"]])
        assert np.abs(o.signed_distance(v)[0]).max() < 1e-12, o.kind


def test_leg_colours_are_the_scene_clearances(drawn):
    sol, body, scene, fig = drawn
    c = clearances(body, scene, sol.poses, self_collision=False, gradients=False)
    names = leg_names(sol.arm)
    want = [min(d for d, lab in zip(c.distance, c.labels) if lab.startswith(nm + " / ")) for nm in names]
    legs = _trace(fig.data, "leg capsules")[0]
    got = np.asarray(legs.line.color, float)[::3]               # (a, b, gap) per leg
    np.testing.assert_array_equal(np.minimum(got, legs.line.cmax), np.minimum(want, legs.line.cmax))
    assert min(want) == c.minimum and min(want) < legs.line.cmax
    # the closest pair: on the obstacle's surface, the least clearance apart (golden-section slack)
    pair = _trace(fig.data, "closest pair")[0]
    p = np.column_stack([pair.x, pair.y, pair.z])
    o = scene.obstacles[int(c.worst().rsplit(" ", 1)[1]) - 1]
    assert abs(o.signed_distance(p[1:])[0][0]) < 1e-9
    assert np.linalg.norm(p[0] - p[1]) == pytest.approx(c.minimum, abs=1e-6)
    assert legs.line.colorbar.ticktext[0].startswith("margin 0.02")


def test_followed_curve_has_every_frame(drawn):
    from shrm.viz.viewer import viewer_figure

    sol, body, scene, _ = drawn
    fig = viewer_figure(sol, steps=2, frame_layer=scene_layer(body, scene))
    # every frame carries its legs by clearance and its closest pair; the obstacles stay fixed
    assert all(len(_trace(f.data, "leg capsules")) == 1 and len(_trace(f.data, "closest pair")) == 1
               for f in fig.frames)
    assert len([t for t in fig.data if t.type == "mesh3d"]) == len(scene.obstacles)
    tip = _trace(fig.data, "curve of o_n")[0]
    assert len(tip.x) == len(fig.frames) == 3
    for f, k in zip(fig.frames, range(3)):  # the curve runs through each frame's end point o_n
        e = _trace(f.data, "end point")[0]
        np.testing.assert_allclose([tip.x[k], tip.y[k], tip.z[k]], [e.x[0], e.y[0], e.z[0]], atol=1e-12)
    m = clearances(body, scene, sol.poses, self_collision=False, gradients=False).minimum
    assert f"least clearance {m:.4f} m" in tip.text[-1]  # (the last frame: the config's legs, to rounding)


def test_bad_scene_is_one_line(config, tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[obstacles]]\nshape = "sphere"\ncenter = [0, 0, 1]\n')
    out = tmp_path / "v.html"
    assert main(["view", str(config), "--scene", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing key 'radius'" in err and "Traceback" not in err
    assert not out.exists()


def test_plot_draws_the_scene(drawn, config, tmp_path, capsys):
    from shrm.viz.arm_figure import plot_arm
    from shrm.viz.scene_layer import draw_scene_mpl

    sol, body, scene, _ = drawn
    fig = plot_arm(sol)
    ax = fig.axes[0]
    before = len(ax.collections)
    bc = draw_scene_mpl(ax, body, scene, sol.poses)
    assert len(ax.collections) - before == len(scene.obstacles)
    assert bc.minimum == clearances(body, scene, sol.poses, self_collision=False, gradients=False).minimum
    lo, hi = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]).T
    assert np.all(lo <= [-1.8, -1.7, -0.1]) and np.all(hi >= [1.75, 1.85, 4.05])  # cell.toml's boxes and spheres
    import matplotlib.pyplot as plt
    plt.close(fig)
    bad = tmp_path / "bad.toml"
    bad.write_text("margin = -1\n")
    assert main(["plot", str(config), "--scene", str(bad), "-o", str(tmp_path / "p.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "margin must be >= 0" in err
