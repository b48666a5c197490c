"""The viewer of a follow-the-leader result (``shrm view CONFIG --follow result.json``): the
leader curve, the tip's trace and the last step's platform centres drawn at the points of the
result that ``shrm follow -o`` wrote, with a scene's obstacles as without it, and a file that is
not a follow result one line (exit 2)."""
import json

import numpy as np
import pytest

import shrm
from shrm.arm.working_mode import working_modes
from shrm.cli import main
from shrm.viz.follow_layer import follow_traces, read_follow

from conftest import EXAMPLES

CONFIG = EXAMPLES / "paper_limits.toml"


@pytest.fixture(scope="module")
def followed(tmp_path_factory):
    """(config's solution, the result file of shrm follow -o, its document): the arm of
    CONFIG inserted 3 steps along a path up the z axis, then bending in the x-z plane."""
    tmp = tmp_path_factory.mktemp("follow")
    arm = shrm.Arm.from_config(shrm.load_config(CONFIG))
    c = shrm.arm_fk_modules(arm, working_modes(arm, np.asarray(arm.legs)[None], "t")[0]).centers
    L = float(np.sum(np.linalg.norm(np.diff(np.vstack([np.zeros(3), c]), axis=0), axis=1)))
    th = np.linspace(0, 0.5 * L / 8.0, 20)
    pts = np.vstack([[[0, 0, z] for z in np.linspace(0.1, 0.6 * L, 6)[:-1]],
                     np.stack([8.0 * (1 - np.cos(th)), 0 * th, 0.6 * L + 8.0 * np.sin(th)], 1)])
    csv = tmp / "tip.csv"
    csv.write_text("x,y,z\n" + "\n".join(",".join(f"{v:.17g}" for v in p) for p in pts) + "\n")
    out = tmp / "follow.json"
    code = main(["follow", str(CONFIG), "--path", str(csv), "--steps", "3", "-o", str(out)])
    doc = json.loads(out.read_text())
    assert code == 0 and doc["ok"] and len(doc["steps"]) == 3, doc["message"]
    return shrm.solve_arm(shrm.load_config(CONFIG)), out, doc


def _named(fig, start):
    out = [t for t in fig.data if (t.name or "").startswith(start)]
    assert len(out) == 1, [t.name for t in fig.data]
    return np.column_stack([out[0].x, out[0].y, out[0].z])


def test_figure_draws_the_curve_and_the_centres_of_the_result(followed):
    from shrm.viz.viewer import viewer_figure

    sol, out, doc = followed
    fig = viewer_figure(sol, steps=0, layers=follow_traces(*read_follow(out)))
    assert np.array_equal(_named(fig, "leader curve"), np.array(doc["curve"]))
    centres = np.array([s["centres"] for s in doc["steps"]])
    assert np.array_equal(_named(fig, "tip o_n traced"), centres[:, -1])
    drawn = _named(fig, "followed platform centres")
    assert np.array_equal(drawn, centres[-1]) and drawn.shape == (sol.arm.n, 3)
    # every centre drawn lies on the curve drawn, within the result's tolerance (the points are the result's)
    a, b = np.array(doc["curve"])[:-1], np.array(doc["curve"])[1:]
    t = np.clip(np.einsum("ksi,si->ks", drawn[:, None] - a, b - a) / np.sum((b - a) ** 2, -1), 0, 1)
    dist = np.linalg.norm(drawn[:, None] - (a + t[..., None] * (b - a)), axis=-1).min(axis=1)
    assert np.all(dist <= doc["tol_position"])


def test_cli_view_follow_with_a_scene(followed, tmp_path):
    _, out, doc = followed
    html = tmp_path / "v.html"
    assert main(["view", str(CONFIG), "-o", str(html), "--steps", "0", "--follow", str(out),
                 "--scene", str(EXAMPLES / "scenes" / "cell.toml")]) == 0
    text = html.read_text()
    assert "leader curve (ok" in text and "followed platform centres o_i (step 2)" in text and "obstacle 1 (" in text


def test_cli_view_follow_bad_files(followed, tmp_path, capsys):
    _, out, doc = followed
    html = tmp_path / "v.html"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"status": "ok"}))
    other = tmp_path / "other.json"
    other.write_text(json.dumps(dict(doc, steps=[dict(s, centres=s["centres"][:-1]) for s in doc["steps"]])))
    for path, phrase in ((tmp_path / "none.json", "no such follow result"), (bad, "not a follow result"),
                         (other, "modules per step")):
        assert main(["view", str(CONFIG), "-o", str(html), "--steps", "0", "--follow", str(path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and phrase in err, err
    assert not html.exists()


def test_plot_draws_the_curve_and_the_centres_of_the_result(followed, tmp_path, capsys, monkeypatch):
    pytest.importorskip("matplotlib")
    import shrm.viz.cli as viz_cli

    sol, out, doc = followed
    drawn = []
    monkeypatch.setattr(viz_cli, "save_figure", lambda fig, path, dpi: drawn.append(fig))   # (the figure, unsaved)
    assert main(["plot", str(CONFIG), "-o", str(tmp_path / "a.png"), "--follow", str(out)]) == 0
    ax = drawn[0].axes[0]
    lines = {ln.get_label().split(" (")[0]: np.column_stack(ln.get_data_3d()) for ln in ax.lines}
    assert np.array_equal(lines["leader curve"], np.array(doc["curve"]))
    assert np.array_equal(lines["tip o_n traced"], np.array([s["centres"][-1] for s in doc["steps"]]))
    dots = [c for c in ax.collections if c.get_label().startswith("followed platform centres")]
    assert len(dots) == 1 and np.array_equal(np.column_stack(dots[0]._offsets3d), np.array(doc["steps"][-1]["centres"]))
    assert main(["plot", str(CONFIG), "-o", str(tmp_path / "a.png"), "--kind", "bars", "--follow", str(out)]) == 2
    assert "--follow belongs to the arm picture" in capsys.readouterr().err
