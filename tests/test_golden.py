"""Bit for bit: both engines' outputs equal the golden file recorded before the reshape.

tests/golden/golden.npz holds the inputs and the outputs (all modes of 10 000 modules,
tracking from perturbed starts with max_iter 20, 1 and 0, frames, velocities, Jacobians and
statics of 300 random arms at six twist angles, and ``shrm solve --json`` / tables of the
paper's arm).  It was written by tests/golden/record.py; a change of bits needs a new file
in a commit of its own that says why.
"""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from shrm.engine import numba_available

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "golden"))
import record  # noqa: E402

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))]


@pytest.fixture(scope="module")
def golden():
    with np.load(record.TARGET) as z:
        return {k: z[k] for k in z.files}


def _same_bits(a, b):
    """Number of entries whose bytes differ (NaN payloads and signs of zero included)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return -1
    if a.size == 0:
        return 0
    av = a.view(np.uint8).reshape(a.shape + (-1,))
    bv = b.view(np.uint8).reshape(b.shape + (-1,))
    return int(np.any(av != bv, axis=-1).sum())


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_outputs_are_golden(golden, engine):
    inp = {k[3:]: v for k, v in golden.items() if k.startswith("in/")}
    new = record.compute(inp, engine)
    keys = sorted(k for k in golden if k.startswith(engine + "/"))
    assert sorted(new) == keys
    bad = {k: _same_bits(new[k], golden[k]) for k in keys}
    bad = {k: v for k, v in bad.items() if v}
    assert not bad, f"entries whose bits differ from the golden file: {bad}"


def test_golden_check_can_fail(golden):
    # the comparison sees a one-ulp change and a flipped sign of zero
    a = golden["numba/fk_residual"].copy()
    k = np.flatnonzero(np.isfinite(a.ravel()))[0]
    b = a.copy()
    b.ravel()[k] = np.nextafter(b.ravel()[k], np.inf)
    assert _same_bits(a, b) == 1
    assert _same_bits(np.array([0.0]), np.array([-0.0])) == 1


@pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")
def test_cli_outputs_are_golden(golden):
    root = HERE.parent
    for key, extra in (("cli_json", ["--json"]), ("cli_text", [])):
        p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(root / "examples" / "paper.toml"), *extra],
                           capture_output=True, text=True, check=True, cwd=root)
        assert p.stdout == str(golden[key]), key
