"""Tests written for mutants of arm/ik and arm/path that survived the mutation run
(docs/testing.md, "arm/ik/ and arm/path/"): the status codes are the documented numbers, the
far error is finite for a negative coordinate too, and the path's first problem is the first."""
import dataclasses

import numpy as np
import pytest

import shrm
from shrm.arm.ik import ArmIK, STATUS_NAMES

from conftest import EXAMPLES


def test_the_status_codes_are_the_documented_numbers():
    """docs/ik.md's table and the JSON's names: ok 0 ... other_branch 5, the compiled solver's
    codes; status_names maps every one."""
    assert STATUS_NAMES == {0: "ok", 1: "unreachable", 2: "at_limit", 3: "singular", 4: "max_iter",
                            5: "other_branch"}
    codes = np.arange(6, dtype=np.int8)
    z = np.zeros(6)
    res = ArmIK(legs=np.zeros((6, 1, 3)), poses=np.zeros((6, 1, 3)), end_pose=np.zeros((6, 4, 4)),
                position_error=z, orientation_error=z, iterations=np.zeros(6, int), status=codes,
                at_limit=np.zeros((6, 1, 3), bool), singular_module=np.full(6, -1), sigma_min=np.zeros((6, 1)),
                refused_sigma_min=z, restarted=np.zeros(6, bool))
    assert res.status_names().tolist() == [STATUS_NAMES[k] for k in range(6)]


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_a_far_error_along_a_negative_axis_is_finite(axis):
    """norm3_cs scales by the largest magnitude, of either sign."""
    from shrm.arm.ik.formulas import norm3_cs

    for sign in (1.0, -1.0):
        v = np.array([3.0, -4.0, 12.0])
        v[axis] = sign * 1e200
        got = float(norm3_cs(*v))
        assert np.isfinite(got) and abs(got / 1e200 - 1) < 1e-12, (axis, sign, got)
    assert float(norm3_cs(3.0, -4.0, 12.0)) == 13.0


def test_the_first_problem_names_the_first_bad_sample():
    from shrm.arm.path.cli import first_problem
    from shrm.arm.path import leg_path

    sol = shrm.solve_arm(shrm.load_config(EXAMPLES / "paper.toml"))
    p = leg_path(sol.arm, np.stack([sol.legs] * 5), np.stack([sol.poses] * 5))
    assert first_problem(p) is None
    status = p.status.copy()
    status[[2, 4]] = 1
    line = first_problem(dataclasses.replace(p, status=status))
    assert "2 of 5 samples" in line and "first: sample 2" in line
