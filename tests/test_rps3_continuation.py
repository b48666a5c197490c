"""The 3-RPS working-mode continuation (shrm.modules.rps3.continuation, RPS3_CONTINUATION_STEPS
equal steps; compiled: shrm.modules.rps3._arm_ik.branch) against the fine reference of
benchmarks/rps3_continuation.py (equal steps of fk_track, det J watched; 256 here, 1024 there), reduced: 200
random targets like examples/rps3.toml's modules and 40 near-fold ones (the benchmark runs
10 000 and 500).  The numpy and compiled forms take the same steps with different arithmetic
(cosines carried by angle addition): their poses agree to rounding (1e-12), not bit for bit.
"""
import pathlib
import sys

import numpy as np
import pytest

from shrm.engine import numba_available
from shrm.modules.base import NO_WORKING_MODE, ON_BRANCH
from shrm.modules.rps3 import continuation, geometry
from shrm.modules.rps3.module import Rps3
from shrm.tolerances import MODE_MATCH_TOL_DEFAULT
from shrm.modules.rps3.tolerances import RPS3_CONTINUATION_STEPS

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "benchmarks"))
import rps3_continuation as bench  # noqa: E402


@pytest.fixture(scope="module")
def cases():
    """(L, l, legs, reference poses, reference ok) of 200 random and 40 near-fold targets."""
    rng = np.random.default_rng(17)
    L1, l1, g1 = bench.random_targets(rng, 200)
    L2, l2, g2, _ = bench.near_fold_targets(rng, 40)
    L, l, legs = np.concatenate([L1, L2]), np.concatenate([l1, l2]), np.concatenate([g1, g2])
    ref, ok = bench.reference(L, l, legs, 256)
    return L, l, legs, ref, ok


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_continuation_never_gives_a_wrong_ok(cases, engine):
    """Where the continuation succeeds, the reference does and reaches the same mode; where the
    reference succeeds, the continuation does too (benchmarks/rps3_continuation.py: none
    flagged of 10 000 random and 500 near-fold targets; here at most 2 near-fold ones)."""
    L, l, legs, ref, ref_ok = cases
    p, failed = Rps3(L, l).continuation(legs, engine=engine, on_failure="flag")
    ok = ~failed
    assert not np.any(ok & ~ref_ok)
    assert np.all(Rps3(L[ok], l[ok]).pose_distance(p[ok], ref[ok]) <= MODE_MATCH_TOL_DEFAULT)
    assert np.all(ok[:200] == ref_ok[:200])  # (random targets: nothing flagged)
    assert ref_ok[200:].sum() - ok[200:].sum() <= 2 and ref_ok[200:].sum() > 10


def test_check_codes_are_the_continuation(cases):
    """The compiled working-branch check (Rps3.working_mode_codes under numba) is ON_BRANCH
    exactly where the numpy continuation succeeds and reaches the given pose, NO_WORKING_MODE
    where it fails."""
    L, l, legs, ref, ref_ok = cases
    mod = Rps3(L, l)
    p, failed = mod.continuation(legs, engine="numpy", on_failure="flag")
    codes = mod.working_mode_codes(legs, np.where(failed[:, None], ref, p), engine="numba")
    np.testing.assert_array_equal(codes == NO_WORKING_MODE, failed)
    assert np.all(codes[~failed] == ON_BRANCH)


def test_numpy_and_compiled_follow_take_the_same_steps():
    """Rps3.follow from an arbitrary pose along a leg segment: numpy and compiled poses agree to
    rounding, and both are continuation.follow with RPS3_CONTINUATION_STEPS steps (fewer steps
    give other poses within the tracking tolerance, not the same to rounding)."""
    rng = np.random.default_rng(3)
    L, l, legs = bench.random_targets(rng, 100)
    start = np.stack([L * rng.uniform(1.0, 1.4, 100), *rng.uniform(-0.3, 0.3, (2, 100))], -1)
    r0 = geometry.ik(L, l, start)
    mod = Rps3(L, l)
    pn, okn = mod.follow(r0, legs, start, engine="numpy")
    pc, okc = mod.follow(r0, legs, start, engine="numba")
    np.testing.assert_array_equal(okn, okc)
    assert okn.sum() > 50
    np.testing.assert_allclose(pc[okn], pn[okn], rtol=0, atol=1e-12)
    p16, ok16 = continuation.follow(L, l, r0, legs, start, RPS3_CONTINUATION_STEPS)
    np.testing.assert_array_equal(p16[okn], pn[okn])


def test_det_sign_guard_flags_a_fold_crossing():
    """Just beyond the fold s* of a leg ray, every route fails (the branch has ended): no ok."""
    rng = np.random.default_rng(23)
    L, l, _, (h, s, d) = bench.near_fold_targets(rng, 20)
    beyond = h + (s * 1.01)[:, None] * d
    mod = Rps3(L, l)
    for eng in ("numpy", "numba"):
        _, failed = mod.continuation(beyond, engine=eng, on_failure="flag")
        assert failed.all()
