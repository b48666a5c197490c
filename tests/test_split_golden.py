"""Bit for bit: arm_ik, arm_path and the working-mode continuation give, on both engines, the
outputs recorded before ``shrm/arm/ik/_kernels.py`` became a folder of stage files and
``numerics.continuation.continuation`` was cut into its stages (a refactor that changes no
behaviour).

tests/golden/split.npz holds every field of every result (legs, poses, end poses, errors,
statuses, iterations, at_limit, sigma_min, restarted, the path's times and rates, the
continuation's poses, sigma_min, steps, grid poses and failed flags) and the message of every
error, of the cases of tests/golden/split_cases.py: reachable, unreachable and beyond-stroke
targets, points and poses, with and without start legs and poses, per-target starts,
restarts on and off, weights, every tolerance and cap, one target, nested and empty batches,
bad input.  Its inputs are made from fixed seeds by the same code on every run, so the bits
are pinned on the platform that recorded them (split.npz's ``platform``); elsewhere the test
skips (record it there from a landed commit, as tests/golden/record.py says).
"""
import pathlib
import sys

import numpy as np
import pytest

from shrm.engine import numba_available

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "golden"))
import split_cases  # noqa: E402


def _differs(a, b):
    """Why a and b are not the same bits ('' when they are): dtype, shape, or the count of
    entries whose bytes differ (NaN payloads and signs of zero included)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    if a.dtype != b.dtype:
        return f"dtype {a.dtype} != {b.dtype}"
    if a.shape != b.shape:
        return f"shape {a.shape} != {b.shape}"
    if a.dtype.kind in "US":
        return "" if np.array_equal(a, b) else f"text {a!r} != {b!r}"
    if a.size == 0:
        return ""
    n = int(np.any(a.view(np.uint8).reshape(a.shape + (-1,)) != b.view(np.uint8).reshape(b.shape + (-1,)),
                   axis=-1).sum())
    return f"{n} entries" if n else ""


@pytest.fixture(scope="module")
def golden():
    with np.load(split_cases.GOLDEN) as z:
        data = {k: z[k] for k in z.files}
    here = split_cases.platform()
    if str(data["platform"]) != here:
        pytest.skip(f"split.npz was recorded on {data['platform']}, this is {here}")
    return data


@pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")
def test_every_case_gives_the_recorded_bits(golden):
    new = split_cases.compute()
    want = sorted(k for k in golden if k != "platform")
    assert sorted(new) == want
    bad = {k: why for k in want if (why := _differs(new[k], golden[k]))}
    assert not bad, bad


def test_the_comparison_sees_one_bit():
    a = np.array([1.0, np.nan, 0.0])
    assert _differs(a, a.copy()) == ""
    assert _differs(a, np.array([1.0, np.nan, -0.0])) == "1 entries"
    assert _differs(a, np.where(np.isnan(a), a, np.nextafter(a, 2))) == "2 entries"
    assert _differs(a, a.astype(np.float32)).startswith("dtype")
    assert _differs(np.array("x"), np.array("y")).startswith("text")
