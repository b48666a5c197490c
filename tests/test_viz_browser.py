"""The offline viewer in a real browser: headless Chromium (WebGL on SwiftShader).

Chromium is a system package (Debian: ``apt-get install chromium``); CI installs it, so a
missing browser FAILS these tests rather than skipping them.  Each check opens the file
written by ``shrm view`` and reads back what the page recorded on <html> (see
shrm.viz.viewer): uncaught errors, rejected promises and console.error calls in
``data-shrm-errors``, ``data-shrm-status="drawn"`` once plotly has drawn, and the number of
canvases with a live WebGL context.  The screenshot must show the leg colours inside the 3D
scene (drawn only by WebGL), and the home-pose frame ("#frame=0") must differ from the
working pose.
"""
import html
import json
import re
from pathlib import Path

import numpy as np
import pytest

from shrm.cli import main
from shrm.viz import browser
from shrm.viz.style import LEG_STYLE

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "examples" / "paper.toml"
SIZE = (1000, 800)
#: rows, cols of the screenshot inside the 3D scene (the arm stands in its middle; the legend
#: is right of the scene, past col 740, the slider below it, past row 570 of the ~660 px tall
#: viewport: tests/test_viz_layout.py)
SCENE = (slice(120, 540), slice(300, 720))


def _hex(c):
    return np.array([int(c[i:i + 2], 16) for i in (1, 3, 5)])


@pytest.fixture(scope="module")
def chromium():
    exe = browser.find_chromium()
    if exe is None:
        pytest.fail("chromium is not installed (looked for " + ", ".join(browser.CANDIDATES) + "); "
                    "install it: apt-get update && apt-get install -y chromium", pytrace=False)
    return exe


@pytest.fixture(scope="module")
def viewer(tmp_path_factory):
    out = tmp_path_factory.mktemp("view") / "arm.html"
    assert main(["view", str(PAPER), "-o", str(out), "--steps", "20"]) == 0
    return out


def _page_state(dom):
    tag = re.search(r"<html[^>]*>", dom)
    assert tag, "no <html> tag in the DOM"
    attrs = {k: html.unescape(v) for k, v in re.findall(r'([\w-]+)="([^"]*)"', tag.group(0))}
    body = re.sub(r"<script\b.*?</script>", "", dom, flags=re.S | re.I)  # text outside scripts
    return attrs, body


def _leg_pixels(png):
    from PIL import Image

    with Image.open(png) as im:
        a = np.asarray(im.convert("RGB")).astype(int)
    assert a.shape[:2] == (SIZE[1], SIZE[0])
    region = a[SCENE]
    counts = {k: int((np.abs(region - _hex(LEG_STYLE[k]["color"])) <= 40).all(-1).sum()) for k in ("UPS", "RPS")}
    return region, counts


@pytest.mark.parametrize("fragment", ["", "frame=0"], ids=["working", "home"])
def test_page_draws_without_javascript_errors(chromium, viewer, fragment):
    dom = browser.dump_dom(viewer, size=SIZE, fragment=fragment, browser=chromium)
    attrs, body = _page_state(dom)
    errors = json.loads(attrs.get("data-shrm-errors", "null"))
    assert errors == [], f"JavaScript errors: {errors}"
    assert attrs.get("data-shrm-status") == "drawn", f"plot not drawn: {attrs}"
    assert int(attrs.get("data-shrm-gl-canvases", "0")) >= 1, "no WebGL canvas: the 3D scene was not drawn"
    assert attrs.get("data-shrm-frame") == ("0" if fragment else "20")
    assert "WebGL is not supported" not in body


def test_screenshot_shows_the_arm(chromium, viewer, tmp_path):
    work = browser.screenshot(viewer, tmp_path / "work.png", size=SIZE, browser=chromium)
    home = browser.screenshot(viewer, tmp_path / "home.png", size=SIZE, fragment="frame=0", browser=chromium)
    rw, cw = _leg_pixels(work)
    rh, ch = _leg_pixels(home)
    # the leg colours appear in the scene only when WebGL drew the traces (a page without
    # WebGL shows a grey box with a message there: 0 such pixels)
    for counts in (cw, ch):
        assert counts["UPS"] > 500 and counts["RPS"] > 200, f"3D scene not drawn: {counts}"
    changed = (np.abs(rw - rh).sum(-1) > 60).mean()
    assert changed > 0.02, f"the home-pose frame looks like the working pose ({changed:.3%} pixels differ)"


@pytest.fixture(scope="module")
def map_viewer(tmp_path_factory):
    from shrm.sweep.run import run_sweep

    d = tmp_path_factory.mktemp("view-map")
    run_sweep(PAPER, MAP_SAMPLES, d / "paper.zarr", workers=0, engine="numpy", method="sobol")
    out = d / "arm.html"
    assert main(["view", str(PAPER), "-o", str(out), "--steps", "20", "--map", str(d / "paper.zarr"),
                 "--field", "sigma_min"]) == 0
    return out


#: samples of the map drawn as a layer (tests/test_plot_map.py checks what the trace holds)
MAP_SAMPLES = 3000


#: plotly's default 3D scene background (#E5ECF6), behind the cloud's translucent markers
SCENE_BACKGROUND = np.array([229.0, 236.0, 246.0])


def _viridis_pixels(png, opacity=0.6):
    """Pixels of the scene within 8 of a viridis colour drawn 1, 2 or 3 times at ``opacity``
    over the scene background (the cloud's markers, :mod:`shrm.viz.map_layer`)."""
    from matplotlib import colormaps
    from PIL import Image

    ramp = colormaps["viridis"](np.linspace(0, 1, 64))[:, :3] * 255
    pal = np.concatenate([ramp * a + SCENE_BACKGROUND * (1 - a) for a in (1 - (1 - opacity) ** np.arange(1, 4))])
    with Image.open(png) as im:
        px = np.asarray(im.convert("RGB")).astype(float)[SCENE].reshape(-1, 3)
    d = np.min(np.linalg.norm(px[:, None, :] - pal[None], axis=-1), axis=1)
    return int((d <= 8).sum())


def test_the_map_layer_is_drawn_in_the_browser(chromium, viewer, map_viewer, tmp_path):
    dom = browser.dump_dom(map_viewer, size=SIZE, browser=chromium)
    attrs, body = _page_state(dom)
    assert json.loads(attrs.get("data-shrm-errors", "null")) == []
    assert attrs.get("data-shrm-status") == "drawn" and int(attrs.get("data-shrm-gl-canvases", "0")) >= 1
    traces = json.loads(attrs["data-shrm-traces"])
    plain = json.loads(_page_state(browser.dump_dom(viewer, size=SIZE, browser=chromium))[0]["data-shrm-traces"])
    assert traces[:-1] == plain  # the arm's traces, then the cloud
    name, points = traces[-1]
    assert name.startswith("sweep map: ") and "sigma_min" in name and 0.9 * MAP_SAMPLES < points <= MAP_SAMPLES
    with_map = _viridis_pixels(browser.screenshot(map_viewer, tmp_path / "map.png", size=SIZE, browser=chromium))
    without = _viridis_pixels(browser.screenshot(viewer, tmp_path / "plain.png", size=SIZE, browser=chromium))
    print(f"viridis pixels in the scene: {with_map} with the map, {without} without")
    assert with_map > 5 * without + 300, f"the cloud is not drawn: {with_map} vs {without} viridis pixels"


# -- an arm path animated (shrm view CONFIG --path path.csv) -------------------------------------

#: samples of the animated path: swept in leg space (no IK), poses tracked by module_fk_track
PATH_SAMPLES = 16


@pytest.fixture(scope="module")
def path_viewer(tmp_path_factory):
    import shrm
    from shrm.arm.path import leg_path
    from shrm.arm.path.io import write_path

    sol = shrm.solve_arm(shrm.load_config(PAPER))
    s = np.linspace(0.0, 1.0, PATH_SAMPLES)[:, None, None]
    legs = sol.legs * (1.0 - 0.2 * s) + 0.2 * s * sol.legs[:, ::-1]  # every module bends the other way
    poses, p = np.empty_like(legs), sol.poses
    for k in range(PATH_SAMPLES):
        p = shrm.module_fk_track(_key(sol, "L"), _key(sol, "l"), legs[k], p).poses
        poses[k] = p
    d = tmp_path_factory.mktemp("view-path")
    write_path(d / "path.csv", leg_path(sol.arm, legs, poses))
    out = d / "path.html"
    assert main(["view", str(PAPER), "-o", str(out), "--path", str(d / "path.csv")]) == 0
    return out


def test_the_path_animation_plays_in_the_browser(chromium, path_viewer, tmp_path):
    attrs, body = _page_state(browser.dump_dom(path_viewer, size=SIZE, fragment="play", browser=chromium))
    assert json.loads(attrs.get("data-shrm-errors", "null")) == [], attrs.get("data-shrm-errors")
    assert attrs.get("data-shrm-status") == "drawn" and int(attrs.get("data-shrm-gl-canvases", "0")) >= 1
    # every frame shown once, in order, to the last
    assert attrs.get("data-shrm-play") == "done", f"the animation did not finish: {attrs}"
    assert attrs.get("data-shrm-played") == str(PATH_SAMPLES) and attrs.get("data-shrm-frame") == str(PATH_SAMPLES - 1)
    traces = json.loads(attrs["data-shrm-traces"])
    assert traces[-1] == [f"target path ({PATH_SAMPLES} samples)", PATH_SAMPLES]
    first = browser.screenshot(path_viewer, tmp_path / "first.png", size=SIZE, fragment="frame=0", browser=chromium)
    last = browser.screenshot(path_viewer, tmp_path / "last.png", size=SIZE, browser=chromium)
    (r0, c0), (r1, c1) = _leg_pixels(first), _leg_pixels(last)
    for counts in (c0, c1):
        assert counts["UPS"] > 500 and counts["RPS"] > 200, f"3D scene not drawn: {counts}"
    changed = (np.abs(r0 - r1).sum(-1) > 60).mean()
    assert changed > 0.02, f"the path's first frame looks like its last ({changed:.3%} pixels differ)"


def _key(sol, key):
    """The 2-UPS/PS+RPS parameter ``key`` ("L" or "l", m) of each module of a solved arm, (n,)."""
    return np.array([m.params[key] for m in sol.config.modules])
