"""The fast route's working-branch checks (shrm.arm.redundancy.fast_branch): one continuation per
solve where the last iterate is on the working branch, and every result checked: a last iterate
off the branch (here made so by a check that flags it, as the loop's determinant test cannot see
it) is replaced by an earlier one, and a result that is the start is the checked plain solve."""
import numpy as np
import pytest

import shrm.arm.branch as branch
from shrm.arm.redundancy import arm_ik_redundant

from test_redundancy import arm_of, targets


@pytest.fixture(scope="module")
def case():
    arm, body = arm_of("paper_limits.toml")
    target = targets(arm, 1, seed=3)[0]
    res = arm_ik_redundant(arm, target, objectives=["strokes"], max_iter=6, method="fast")
    assert res.ok and res.iterations >= 2
    return arm, target, res


def _spy(monkeypatch, flag=None):
    """Count the working-branch checks; ``flag(legs row) -> bool``: rows to report OTHER_BRANCH."""
    real, calls = branch.off_working_branch, []

    def spy(arm, legs, poses, check=None, *, engine=None):
        calls.append(len(legs))
        out = real(arm, legs, poses, check, engine=engine)
        if flag is not None:
            for t in range(len(legs)):
                if flag(np.asarray(legs[t])):
                    out[t] = branch.OTHER_BRANCH
        return out

    monkeypatch.setattr(branch, "off_working_branch", spy)
    return calls


def test_one_continuation_when_the_result_is_on_branch(case, monkeypatch):
    arm, target, first = case
    calls = _spy(monkeypatch)
    res = arm_ik_redundant(arm, target, objectives=["strokes"], max_iter=6, method="fast")
    assert calls == [1]  # (the result's check only: the start's is not needed)
    assert np.array_equal(res.legs, first.legs) and res.iterations == first.iterations
    assert not np.any(branch.off_working_branch(arm, res.legs[None], res.poses[None]))


def test_a_last_iterate_off_branch_is_replaced(case, monkeypatch):
    arm, target, first = case
    _spy(monkeypatch, lambda legs: np.array_equal(legs, first.legs))
    res = arm_ik_redundant(arm, target, objectives=["strokes"], max_iter=6, method="fast")
    assert res.ok and not np.array_equal(res.legs, first.legs)
    assert res.iterations == first.iterations - 1  # (the iterate before it)
    assert res.ik.branch == "working"  # (the start checked too: the result might have been it)


def test_a_result_that_is_the_start_is_checked(case, monkeypatch):
    arm, target, _ = case
    res = arm_ik_redundant(arm, target, objectives=["strokes"], max_iter=0, method="fast")
    assert res.iterations == 0 and res.ik.branch == "working"
    _spy(monkeypatch, lambda legs: True)  # (every pose off the branch: no start, no result)
    res = arm_ik_redundant(arm, target, objectives=["strokes"], max_iter=6, method="fast")
    assert not res.ok and res.status == "other_branch"


def _leg_det(module, pose, h=1e-6):
    """det d r / d pose of a module's IK at one pose, by central differences."""
    cols = [(np.asarray(module.ik(pose + e), float) - np.asarray(module.ik(pose - e), float)) / (2 * h)
            for e in h * np.eye(len(pose))]
    return np.linalg.det(np.array(cols).T)


def test_the_determinant_sign_does_not_single_out_the_working_mode(case):
    # why the result is always checked: at these legs another real assembly mode has the working
    # mode's determinant sign, so the fast loop's determinant test could not tell them apart
    arm = case[0]
    module = arm.modules[0]
    legs = np.asarray(arm.legs, float)[0]
    res = module.fk_all(legs[None])
    modes = np.asarray(res.poses)[0][np.asarray(res.valid)[0]]
    codes = module.working_mode_codes(np.repeat(legs[None], len(modes), 0), modes)
    signs = np.sign([_leg_det(module, p) for p in modes])
    on = np.flatnonzero(codes == branch.ON_BRANCH)
    assert len(on) == 1
    assert np.any((codes != branch.ON_BRANCH) & (signs == signs[on[0]]))
