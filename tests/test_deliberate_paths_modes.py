"""Checks of arm paths and working modes that a deliberately planted bug got through before
(docs/testing.md, "Deliberate bugs"): the start of the sample after an unsolved one, the
working-mode match tolerance.

Pinned numbers: the 40 m target is out of reach of legs of at most 1.8 m
(examples/paper_limits.toml); MODE_MATCH_TOL_DEFAULT = 1e-6 (Z/L and rad) is the documented
match tolerance (shrm.tolerances)."""
import numpy as np
import pytest

import shrm
from shrm.arm.ik import OK, arm_ik
from shrm.arm.path import arm_path, line_poses, pose_matrix
from shrm.modules.ups_ps_rps.working_mode import choose_mode, continuation
from shrm.engine import numba_available
from shrm.errors import ShrmError
from shrm.modules.ups_ps_rps.fk_all import module_modes

from conftest import EXAMPLES

MATCH_TOL = 1e-6  # Z/L and rad, MODE_MATCH_TOL_DEFAULT (tolerances.py, docs)


@pytest.fixture(scope="module")
def sol():
    return shrm.solve_arm(shrm.load_config(EXAMPLES / "paper_limits.toml"))


def test_the_sample_after_an_unsolved_one_starts_from_the_last_solved_sample(sol):
    """arm_path's rule (shrm.arm.path.path): a sample the IK does not solve keeps its closest
    pose, and the next sample starts from the last solved one.  Sample 4 after the unreachable
    sample 3 is arm_ik from sample 2's legs and poses, bit for bit; from sample 3's closest pose
    it would be another solution (the arm is redundant), so the check tells the two apart.  (The
    compiled engine where there is one: the numpy engine's restarts take a minute on the 40 m
    target, and the rule is arm_path's, not an engine's.)"""
    engine = "numba" if numba_available() else "numpy"
    T0 = sol.frames.platform2world[-1]
    tg = line_poses(T0, pose_matrix(T0[:3, 3] + [0.2, -0.1, -0.1], T0[:3, :3]), 5)[:, :3, 3].copy()
    tg[3] = [40.0, 0.0, 0.0]
    p = arm_path(sol.arm, tg, engine=engine)
    assert np.all(p.status[[0, 1, 2, 4, 5]] == OK) and p.status[3] != OK
    r = arm_ik(sol.arm, tg[4], p.legs[2], start_poses=p.poses[2], engine=engine)
    np.testing.assert_array_equal(p.legs[4], r.legs)
    np.testing.assert_array_equal(p.poses[4], r.poses)
    other = arm_ik(sol.arm, tg[4], p.legs[3], start_poses=p.poses[3], engine=engine)
    assert other.status == OK and np.abs(other.legs - r.legs).max() > 1e-6


def test_a_continued_pose_off_every_mode_is_not_matched():
    """choose_mode(how="continuation"): the continued pose must lie within MODE_MATCH_TOL_DEFAULT
    of an assembly mode.  A pose 1e-4 off the working mode (100 times the tolerance) matches
    none: one clear error; 1e-8 off it matches that mode."""
    L, l, legs = 1.0, 0.8, np.array([1.1, 1.25, 1.4])
    pose, _ = continuation(L, l, legs)
    _, modes, _ = module_modes(L, l, legs)
    k0, _ = choose_mode(modes, L, how="continuation", pose=pose)
    assert np.abs(modes[k0] - pose).max() <= 1e-9
    for c in range(3):
        off = np.zeros(3)
        off[c] = 100 * MATCH_TOL * (L if c == 0 else 1.0)
        with pytest.raises(ShrmError, match="matches no assembly mode") as err:
            choose_mode(modes, L, how="continuation", pose=pose + off, where="module 2")
        assert str(err.value).startswith("module 2:") and "\n" not in str(err.value)
        k, _ = choose_mode(modes, L, how="continuation", pose=pose + off * 1e-4)
        assert k == k0
