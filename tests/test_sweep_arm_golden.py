"""Bit for bit: the sweep evaluator and the arm functions of the paper's arm equal the record
tests/golden/sweep_arm.npz, made by tests/golden/sweep_arm_record.py from the code before the
sweep and arm functions were made type-generic (a module type is a folder).

The bits depend on the CPU (tests/golden/record.py ``platform``): on another platform the
outputs are compared to rounding (SWEEP_ARM_GOLDEN_RTOL) instead.
"""
import pathlib
import sys

import numpy as np
import pytest

from shrm.engine import numba_available

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "golden"))
import record  # noqa: E402
import sweep_arm_record  # noqa: E402

#: outside the recording platform: the relative tolerance of a value (pure number)
SWEEP_ARM_GOLDEN_RTOL = 1e-9

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))]


@pytest.fixture(scope="module")
def golden():
    with np.load(sweep_arm_record.TARGET) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="module")
def inputs(golden):
    return {k[3:]: v for k, v in golden.items() if k.startswith("in/")}


def _compare(golden, got, engine):
    """Every recorded output of ``engine`` equals ``got``'s (bit for bit on the recording
    platform); returns the number of arrays compared."""
    same_platform = str(golden["platform"]) == record.platform()
    keys = sorted(k for k in golden if k.startswith(f"{engine}/"))
    assert keys and set(keys) == {k for k in got}, set(keys) ^ set(got)
    for k in keys:
        want, have = golden[k], np.asarray(got[k])
        assert want.shape == have.shape and want.dtype == have.dtype, k
        if same_platform or want.dtype.kind not in "fc":
            assert want.tobytes() == have.tobytes(), f"{k}: the bits differ"
        else:
            np.testing.assert_allclose(have, want, rtol=SWEEP_ARM_GOLDEN_RTOL, atol=0, err_msg=k)
    return len(keys)


@pytest.mark.parametrize("engine", ENGINES)
def test_sweep_bits(golden, inputs, engine):
    got = sweep_arm_record.sweep_outputs(inputs, engine)
    got.update({k: v for k, v in sweep_arm_record.arm_outputs(inputs, engine).items()})
    assert _compare(golden, got, engine) > 50


def test_record_covers_routes_and_statuses(golden):
    """The record holds both routes and samples that fail as well as samples that pass."""
    assert str(golden["numba/sweep/paper/box/route"]) == "table"
    assert str(golden["numpy/sweep/paper/box/route"]) == "continuation"
    status = np.concatenate([golden[f"numpy/sweep/{c}/box/status"] for c in sweep_arm_record.CONFIGS])
    assert (status == 0).sum() >= 10 and np.isfinite(golden["numba/sweep/paper/box/k_trans_min"]).sum() >= 10
