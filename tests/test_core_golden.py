"""Bit for bit: arm_ik (both engines, the working and the tracked branch rule, a few hundred
targets of examples/paper_limits.toml and examples/paper.toml, reachable and not, pose and
point targets, given start poses), the arms' working modes, their off-working-branch codes and
the modules' own continuation (:meth:`ModuleType.follow`) give the outputs recorded before
arm/ik, arm/working_mode.py and arm/branch.py were made type-generic and the compiled arm IK
moved into the 2-UPS/PS+RPS type's folder (a refactor that changes no behaviour).

The cases: tests/golden/core_cases.py; the data: tests/golden/core.npz, pinned on the platform
that recorded it (elsewhere the test skips), compared as tests/test_split_golden.py does.
"""
import pathlib
import sys

import numpy as np
import pytest

from shrm.engine import numba_available

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "golden"))
import core_cases  # noqa: E402
from test_split_golden import _differs  # noqa: E402

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def golden():
    with np.load(core_cases.GOLDEN) as z:
        data = {k: z[k] for k in z.files}
    here = core_cases.split_cases.platform()
    if str(data["platform"]) != here:
        pytest.skip(f"core.npz was recorded on {data['platform']}, this is {here}")
    return data


@pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")
def test_every_core_case_gives_the_recorded_bits(golden):
    new = core_cases.compute()
    want = sorted(k for k in golden if k != "platform")
    assert sorted(new) == want
    bad = {k: why for k in want if (why := _differs(new[k], golden[k]))}
    assert not bad, bad
