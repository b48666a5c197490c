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
    import warnings

    from shrm.arm.ik.formulas import norm3_cs

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # (no overflow warning on the way)
        for sign in (1.0, -1.0):
            v = np.array([3.0, -4.0, 12.0])
            v[axis] = sign * 1e200
            got = float(norm3_cs(*v))
            assert np.isfinite(got) and abs(got / 1e200 - 1) < 1e-12, (axis, sign, got)
    with np.errstate(invalid="ignore"):  # (an infinite entry: NaN, not a finite norm)
        assert np.isnan(norm3_cs(np.inf, 1.0, 2.0)) and np.isnan(norm3_cs(1.0, -np.inf, 2.0))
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


def test_a_type_without_its_own_continuation_reaches_the_legs_from_home():
    """The working modes of a module type with only fk_track (start._working_modes, equal
    tracking steps from the home pose): poses whose legs are the legs asked for; the default
    ModuleType.follow likewise ends at the segment's end."""
    from shrm.arm.ik.start import _working_modes
    from shrm.arm.model import Arm
    from shrm.modules.base import ModuleType
    from shrm.modules.ups_ps_rps.result import ModuleTrackResult

    @dataclasses.dataclass(frozen=True)
    class Stage(ModuleType):
        """Three orthogonal prismatic legs: the pose (x, y, z) (m) equals the legs."""
        reach: float = 1.0
        type_name = "stage (test)"
        dof = 3

        @classmethod
        def from_config(cls, module_config):
            raise NotImplementedError

        def home_pose(self, legs):
            return np.full(3, np.mean(legs))

        def ik(self, poses):
            return np.asarray(poses, float)

        def fk_all(self, legs, **kw):
            raise NotImplementedError

        def fk_track(self, legs, start, **kw):
            legs = np.asarray(legs, float)
            return ModuleTrackResult(poses=legs.copy(), converged=np.ones(legs.shape[:-1], bool),
                                     residual=np.zeros(legs.shape[:-1]), sigma_min=np.ones(legs.shape[:-1]))

        def transform(self, poses):
            T = np.broadcast_to(np.eye(4), np.shape(poses)[:-1] + (4, 4)).copy()
            T[..., :3, 3] = poses
            return T

        def jacobian(self, poses, *, engine=None):
            raise NotImplementedError

        def spring_stiffness(self, legs, poses, material):
            raise NotImplementedError

        @property
        def size(self):
            return self.reach

        def pose_distance(self, a, b):
            return np.max(np.abs(np.asarray(a) - np.asarray(b)), -1) / self.reach

    arm = Arm((Stage(), Stage()), (0.0, 0.0))
    legs = np.array([[[0.5, 1.0, 2.0], [1.5, 0.7, 0.9]]])
    assert np.allclose(_working_modes(arm, legs, "test"), legs, rtol=0, atol=1e-12)
    p, ok = Stage().follow(legs[0, 0], legs[0, 1], legs[0, 0])
    assert bool(ok) and np.allclose(p, legs[0, 1], rtol=0, atol=1e-12)


def test_the_smallest_step_counts_are_accepted_and_a_one_sample_path_solves():
    """line_poses takes steps = 1 (its minimum: both ends), circle_poses steps = 3; a path of
    one target is solved and names its engine."""
    from shrm.arm.path import arm_path, circle_poses, line_poses
    from shrm.errors import ShrmError

    assert line_poses([0.0, 0.0, 4.0], [0.1, 0.0, 4.0], 1).shape == (2, 3)
    assert circle_poses([0.0, 0.0, 4.0], 0.1, [0.0, 0.0, 1.0], 3).shape == (4, 3)
    with pytest.raises(ShrmError, match="steps must be between 1"):
        line_poses([0.0, 0.0, 4.0], [0.1, 0.0, 4.0], 0)
    with pytest.raises(ShrmError, match="steps must be between 3"):
        circle_poses([0.0, 0.0, 4.0], 0.1, [0.0, 0.0, 1.0], 2)
    sol = shrm.solve_arm(shrm.load_config(EXAMPLES / "paper.toml"))
    p = arm_path(sol.arm, sol.frames.platform2world[-1][None], sol.legs, start_poses=sol.poses)
    assert p.n_samples == 1 and p.ok and p.engine in ("numba", "numpy")


def test_the_compiled_cheap_sigma_bound_never_exceeds_sigma_min():
    """The compiled IK's leg Jacobian returns |det Js| / |Js|_F**2 where that already shows
    sigma_min >= sing_tol: the bound must be a lower bound of the exact sigma_min of the scaled
    leg Jacobian (the numpy definition, shrm.modules.ups_ps_rps.singularity), or a pose near a
    singularity would pass as regular.  With sing_tol = 0 the kernel returns the bound itself."""
    pytest.importorskip("numba")
    from shrm.modules.ups_ps_rps._kernels.arm_ik.track import _leg_jacobian
    from shrm.modules.ups_ps_rps.ik import module_ik
    from shrm.modules.ups_ps_rps.singularity import leg_sigma_min

    rng = np.random.default_rng(7)
    n = 2000  # wide poses: about one in eight has a leg Jacobian whose rows make a wrong bound visible
    L = rng.uniform(0.5, 2.0, n)
    l = L * rng.uniform(0.1, 1.5, n)
    poses = np.stack([L * rng.uniform(0.05, 3.0, n), rng.uniform(-3.0, 3.0, n), rng.uniform(-3.0, 3.0, n)], -1)
    legs = module_ik(L, l, poses)
    exact = leg_sigma_min(L, l, poses)
    Jr, Js = np.empty(9), np.empty(9)
    worst = 0.0
    for k in range(n):
        Z, b, lam = poses[k]
        cs = np.array([np.cos(b), np.sin(b), np.cos(lam), np.sin(lam)])
        bound = _leg_jacobian(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, cs, Jr, Js, 0.0)
        assert 0.0 <= bound
        worst = max(worst, bound / exact[k])
        # a sing_tol just above the exact sigma_min must give a value below it (the exact one)
        got = _leg_jacobian(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, cs, Jr, Js, exact[k] * 1.001)
        assert got < exact[k] * 1.001, (k, got, exact[k])
    assert worst <= 1.0 + 1e-9, worst
