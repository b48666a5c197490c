"""The viewer's legend and controls never cover the arm: checked in headless Chromium.

For each page and window size, the page (``shrm view``) reports the boxes of its legend, slider,
play buttons and mode bar (``data-shrm-boxes``, CSS px, from the DOM); a screenshot of the same
page with those hidden (``#bare``: the layout is unchanged) shows where the arm is drawn: the
bounding box of the pixels of its distinctive colours (UPS and RPS legs, platforms, end point).
No box may overlap the arm's, nor the 3D scene's.  Chromium is a system package that CI
installs: a missing browser fails these tests.
"""
import html
import json
import re

import numpy as np
import pytest

from shrm.cli import main
from shrm.viz import browser
from shrm.viz.style import END_COLOR, LEG_STYLE, PLATFORM_COLOR

from conftest import EXAMPLES

#: window sizes (w, h px): the screenshot's default, a laptop's, a narrow window
SIZES = [(1000, 800), (1280, 720), (600, 800)]
#: the colours only the arm is drawn in, and how far (per channel, 0-255) a pixel may be off
ARM_COLORS = (LEG_STYLE["UPS"]["color"], LEG_STYLE["RPS"]["color"], PLATFORM_COLOR, END_COLOR)
COLOR_TOL = 30
#: the fewest arm pixels a drawn arm has at these sizes (a blank scene has none)
ARM_PIXELS_MIN = 300


@pytest.fixture(scope="module")
def chromium():
    exe = browser.find_chromium()
    if exe is None:
        pytest.fail("chromium is not installed: apt-get update && apt-get install -y chromium", pytrace=False)
    return exe


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    d = tmp_path_factory.mktemp("layout")
    out = {"paper": d / "paper.html", "still": d / "still.html", "tall": d / "tall.html"}
    assert main(["view", str(EXAMPLES / "paper.toml"), "-o", str(out["paper"]), "--steps", "4"]) == 0
    assert main(["view", str(EXAMPLES / "paper.toml"), "-o", str(out["still"]), "--steps", "0"]) == 0
    # eight modules bending to one side: an arm that fills its scene
    mods = "".join(f"[[modules]]\nL = 1.0\nl = 0.8\nlegs = [{a}, 1.2, 1.3]\n" for a in (1.0, 1.05) * 4)
    (d / "tall.toml").write_text(mods)
    assert main(["view", str(d / "tall.toml"), "-o", str(out["tall"]), "--steps", "4"]) == 0
    return out


def _boxes(dom):
    tag = re.search(r"<html[^>]*>", dom).group(0)
    attrs = {k: html.unescape(v) for k, v in re.findall(r'([\w-]+)="([^"]*)"', tag)}
    assert attrs.get("data-shrm-status") == "drawn", attrs
    return json.loads(attrs["data-shrm-boxes"])


def _arm_box(png):
    """[left, top, right, bottom] (px) of the arm's pixels in a screenshot."""
    from PIL import Image

    with Image.open(png) as im:
        a = np.asarray(im.convert("RGB")).astype(int)
    mask = np.zeros(a.shape[:2], bool)
    for c in ARM_COLORS:
        rgb = np.array([int(c[i:i + 2], 16) for i in (1, 3, 5)])
        mask |= (np.abs(a - rgb) <= COLOR_TOL).all(-1)
    assert mask.sum() > ARM_PIXELS_MIN, f"the arm is not drawn ({mask.sum()} pixels of its colours)"
    rows, cols = np.flatnonzero(mask.any(1)), np.flatnonzero(mask.any(0))
    return [cols[0], rows[0], cols[-1] + 1, rows[-1] + 1]


def _overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


#: (page, window size) checked: every page at the default size, every size on the paper's page
CASES = [("paper", s) for s in SIZES] + [("still", SIZES[0]), ("tall", SIZES[0]), ("tall", SIZES[2])]


@pytest.mark.parametrize("page, size", CASES, ids=[f"{p}-{w}x{h}" for p, (w, h) in CASES])
def test_legend_and_controls_never_cover_the_arm(chromium, pages, page, size, tmp_path):
    boxes = _boxes(browser.dump_dom(pages[page], size=size, browser=chromium))
    arm = _arm_box(browser.screenshot(pages[page], tmp_path / "bare.png", size=size, fragment="bare",
                                      browser=chromium))
    print(page, size, "arm", arm, boxes)
    assert "legend" in boxes and "scene" in boxes
    if page != "still":
        assert "slider" in boxes and "buttons" in boxes
    for name, box in boxes.items():
        if name == "scene" or box[2] <= box[0] or box[3] <= box[1]:  # the scene itself; an empty box
            continue
        assert not _overlap(box, arm), f"the {name} {box} covers the arm {arm}"
        assert not _overlap(box, boxes["scene"]), f"the {name} {box} covers the 3D scene {boxes['scene']}"
