"""Bit for bit: both engines' outputs equal the golden file recorded before the reshape.

tests/golden/golden.npz holds the inputs and the outputs (all modes of 10 000 modules,
tracking from perturbed starts with max_iter 20, 1 and 0, frames, velocities, Jacobians and
statics of 300 random arms at six twist angles, and ``shrm solve --json`` / tables of the
paper's arm).  It was written by tests/golden/record.py; a change of bits needs a new file
in a commit of its own that says why.

The bits of the same code depend on the CPU (numpy's SIMD loops, OpenBLAS's kernels):
tests/golden/golden-<platform>.npz hold the outputs, for the same inputs, of the same code
on other platforms (record.py --platform).  An engine's outputs pass when they equal those of
one record in every entry, bit for bit.
"""
import json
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


@pytest.fixture(scope="module")
def records(golden):
    """{name: outputs} of golden.npz and of every platform record beside it."""
    out = {record.TARGET.name: golden}
    for path in sorted(record.HERE.glob("golden-*.npz")):
        with np.load(path) as z:
            out[path.name] = {k: z[k] for k in z.files}
    return out


def _mismatch(new, rec, keys):
    """{key: entries whose bits differ} of new against one record (-1: missing or other shape)."""
    bad = {k: (_same_bits(new[k], rec[k]) if k in rec else -1) for k in keys}
    return {k: v for k, v in bad.items() if v}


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
def test_engine_outputs_are_golden(golden, records, engine):
    inp = {k[3:]: v for k, v in golden.items() if k.startswith("in/")}
    new = record.compute(inp, engine)
    keys = sorted(k for k in golden if k.startswith(engine + "/"))
    assert sorted(new) == keys
    bad = {name: _mismatch(new, rec, keys) for name, rec in records.items()}
    assert any(not b for b in bad.values()), (
        f"on {record.platform()}, entries whose bits differ from each golden record: {bad}")


def test_every_platform_record_holds_every_output(golden, records):
    # a platform record is complete: the same keys as golden.npz (inputs aside), and says its platform
    keys = sorted(k for k in golden if not k.startswith("in/"))
    for name, rec in records.items():
        if name != record.TARGET.name:
            assert sorted(k for k in rec if k != "platform") == keys, name
            assert name == f"golden-{rec['platform']}.npz"


def test_golden_check_can_fail(golden):
    # the comparison sees a one-ulp change and a flipped sign of zero
    a = golden["numba/fk_residual"].copy()
    k = np.flatnonzero(np.isfinite(a.ravel()))[0]
    b = a.copy()
    b.ravel()[k] = np.nextafter(b.ravel()[k], np.inf)
    assert _same_bits(a, b) == 1
    assert _same_bits(np.array([0.0]), np.array([-0.0])) == 1


@pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")
def test_cli_outputs_are_golden(records):
    root = HERE.parent
    out = {}
    for key, extra in (("cli_json", ["--json"]), ("cli_text", [])):
        p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(root / "examples" / "paper.toml"), *extra],
                           capture_output=True, text=True, check=True, cwd=root)
        out[key] = p.stdout
    # the JSON's keys added since these records (every mode's transform: tests/golden/io/io_record.py)
    # are taken out; the numbers parse to the same doubles or the text differs
    sys.path.insert(0, str(HERE / "golden" / "io"))
    from io_record import ADDED_KEYS, without as _without

    def same_output(rec):
        return (out["cli_text"] == str(rec["cli_text"])
                and _without(json.loads(out["cli_json"]), ADDED_KEYS) == json.loads(str(rec["cli_json"])))

    same = [name for name, rec in records.items() if same_output(rec)]
    assert same, f"on {record.platform()}, the CLI's output differs from every golden record"
