"""The compiled step loop of follow-the-leader (:mod:`shrm.arm.follow._steps`): one call that
gives, bit for bit, what the step-by-step loop of :meth:`ChainFit.solve` gives on the same
compiled frames (the same arithmetic), including where it stops at a tip out of reach."""
import numpy as np
import pytest

from shrm.arm.follow import LeaderCurve
from shrm.arm.follow.fit import ChainFit
from shrm.arm.follow.follow import _fit_steps, _stations
from shrm.arm.working_mode import working_modes

from test_follow import PAPER6, L6, bent_path

pytest.importorskip("numba")


@pytest.mark.parametrize("top", [1.08, 2.0], ids=["followed", "out-of-reach"])
def test_compiled_loop_is_the_python_loop_bit_for_bit(top):
    poses0 = working_modes(PAPER6, np.asarray(PAPER6.legs)[None], "t")[0]
    w, _ = _stations(PAPER6, poses0)
    curve = LeaderCurve.from_tip_path(bent_path(L6) if top < 1.5 else [[0, 0, z] for z in np.linspace(0.5, 20, 40)])
    s = np.linspace(0.8 * L6, top * L6, 4)
    X, T = curve.at(s[:, None] * w)
    fit = ChainFit(PAPER6, "numba")
    assert fit.kern is not None
    tol = 1e-3 * float(np.mean(PAPER6.sizes))
    got, want = fit.steps(poses0, X, T, s, tol, 30), _fit_steps(fit, X, T, s, poses0, tol, 30)
    assert len(got[0]) == len(want[0]) == (4 if top < 1.5 else 3)
    for a, b in zip(got, want):
        assert np.array_equal(a, b)
