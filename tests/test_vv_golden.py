"""No change of bits in the verification models and pictures of the 2-UPS/PS+RPS paper arm.

tests/golden/vv/ holds them as recorded from the code before viz/ and verify/ were made
type-generic (tests/golden/vv_outputs.py): the MJCF text, the OpenSees, MuJoCo and Bertini
checks, the arm and mode figures' plotted data and the viewer's plotly JSON.  Each must come
out equal, character for character (floats written by repr: equal bits), to vv/'s or, as the bits
depend on the CPU, to one platform's recording of the same code (vv-<platform>/:
tests/golden/vv_outputs.py --platform), as tests/test_golden.py does.
"""
import importlib.util
import sys

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "tests" / "golden"))
import vv_outputs  # noqa: E402

NAMES = sorted(p.name for p in vv_outputs.TARGET.iterdir())


def _needs(name):
    engine = vv_outputs.ENGINE_OF.get(name.split(".")[0])
    if engine and importlib.util.find_spec(engine) is None:
        pytest.skip(f"{engine} not installed")


@pytest.mark.parametrize("name", NAMES)
def test_output_equals_the_recording(name):
    _needs(name)
    got = vv_outputs.outputs([name])[name]
    recorded = [p for p in (vv_outputs.TARGET / name, *vv_outputs.HERE.glob(f"vv-*/{name}")) if p.exists()]
    assert any(got == p.read_text(encoding="utf-8") for p in recorded), \
        f"{name} on {vv_outputs.platform_target().name}: not the recorded output ({', '.join(p.parent.name + '/' + p.name for p in recorded)})"


def test_every_output_is_recorded():
    """The recording holds the nine outputs (a lost file would silently shrink the test)."""
    assert len(NAMES) == 9 and "mjcf.xml" in NAMES and "viewer_8.json" in NAMES
