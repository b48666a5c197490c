"""The viewer's path animation (``shrm view CONFIG --path``) without a browser: the frames are
the path's samples, the target curve a layer, and a path that is not the config's arm's is one
error line (the browser check is in test_viz_browser.py)."""
import numpy as np
import pytest

import shrm
from shrm.arm.path import leg_path
from shrm.arm.path.io import write_path
from shrm.cli import main
from shrm.viz.path_layer import PATH_FRAMES_MAX, path_frames

from conftest import EXAMPLES

PAPER = EXAMPLES / "paper.toml"


@pytest.fixture(scope="module")
def sol():
    return shrm.solve_arm(shrm.load_config(PAPER))


def _path(sol, N):
    s = np.linspace(0.0, 1.0, N)[:, None, None]
    legs = sol.legs * (1.0 + 0.05 * s)
    poses, p = np.empty_like(legs), sol.poses
    for k in range(N):
        p = shrm.module_fk_track(_key(sol, "L"), _key(sol, "l"), legs[k], p).poses
        poses[k] = p
    return leg_path(sol.arm, legs, poses, duration=2.0)


def test_frames_are_the_samples(sol):
    from shrm.viz.viewer import viewer_figure

    p = _path(sol, 9)
    fig = viewer_figure(sol, path=p)
    assert [f.name for f in fig.frames] == [f"k={k}" for k in range(9)]
    assert fig.layout.sliders[0].currentvalue.prefix == "path t = "
    assert [st.label for st in fig.layout.sliders[0].steps] == [f"{t:.2f}" for t in p.times]
    assert fig.data[-1].name == "target path (9 samples)"
    np.testing.assert_allclose(np.column_stack([fig.data[-1].x, fig.data[-1].y, fig.data[-1].z]),
                               p.targets[:, :3, 3])
    # the last frame's end point is the path's last end point
    end = [t for t in fig.frames[-1].data if t.name.startswith("end point")][0]
    np.testing.assert_allclose([end.x[0], end.y[0], end.z[0]], p.end_pose[-1, :3, 3], atol=1e-12)
    # the play button runs at the path's pace within [20, 200] ms: 2 s over 8 intervals is 250
    # ms (200), 2 s over 40 intervals 50 ms
    ms = [viewer_figure(sol, path=q).layout.updatemenus[0].buttons[0].args[1]["frame"]["duration"]
          for q in (p, _path(sol, 41))]
    assert ms == [200.0, 50.0]


def test_long_paths_are_strided():
    idx = path_frames(type("P", (), {"n_samples": 5 * PATH_FRAMES_MAX})())
    assert len(idx) == PATH_FRAMES_MAX and idx[0] == 0 and idx[-1] == 5 * PATH_FRAMES_MAX - 1


def test_view_path_writes_html_and_rejects_bad_paths(sol, tmp_path, capsys):
    f = write_path(tmp_path / "p.json", _path(sol, 5))
    out = tmp_path / "v.html"
    assert main(["view", str(PAPER), "-o", str(out), "--path", str(f)]) == 0
    text = out.read_text(encoding="utf-8")
    assert '"k=0"' in text and '"k=4"' in text and "target path (5 samples)" in text
    assert main(["view", str(PAPER), "-o", str(out), "--path", str(f), "--steps", "3"]) == 2
    assert "--path animates a path instead" in capsys.readouterr().err
    other = tmp_path / "other.toml"
    other.write_text(PAPER.read_text().replace("L = 1.10", "L = 1.20"))
    assert main(["view", str(other), "-o", str(tmp_path / "o.html"), "--path", str(f)]) == 2
    err = capsys.readouterr().err
    assert "was made for another arm" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o.html").exists()
    assert main(["view", str(PAPER), "-o", str(out), "--path", str(tmp_path / "none.csv")]) == 2
    assert "no such file" in capsys.readouterr().err


def _key(sol, key):
    """The 2-UPS/PS+RPS parameter ``key`` ("L" or "l", m) of each module of a solved arm, (n,)."""
    return np.array([m.params[key] for m in sol.config.modules])
