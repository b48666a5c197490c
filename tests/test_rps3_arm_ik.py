"""The compiled arm IK of 3-RPS arms (shrm.modules.rps3._arm_ik, reached by Rps3.kernels().arm_ik)
against the numpy reference on the module interface, its module kinematics against
shrm.modules.rps3.geometry / jacobian, and the compiled working-mode codes against the
default continuation (ModuleType.working_mode_codes).  Tolerances: the compiled and numpy
routes follow the same rules with different arithmetic (an analytic inverse Jacobian against
central differences as the predictor, Newton's own rounding), so their results agree to the IK
tolerances (1e-10 m relative, 1e-9 rad), not bit for bit.
"""
import numpy as np
import pytest

import shrm
from shrm.arm.ik import OK, OTHER_BRANCH, SINGULAR, UNREACHABLE
from shrm.engine import numba_available
from shrm.modules.base import ModuleType, NO_WORKING_MODE, ON_BRANCH
from shrm.modules.rps3 import geometry, jacobian
from shrm.modules.rps3.module import Rps3

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")

EXAMPLE = dict(L=(1.1, 1.0, 0.9, 0.8), l=(0.9, 0.8, 0.7, 0.6),
               legs=((1.10, 1.30, 1.40), (1.00, 1.20, 1.30), (0.90, 1.10, 1.20), (0.80, 1.00, 1.10)))


def _arm(n=10):
    """examples/rps3.toml's modules repeated to n, its twist (60 deg alternating)."""
    mods = [Rps3(EXAMPLE["L"][k % 4], EXAMPLE["l"][k % 4]) for k in range(n)]
    return shrm.Arm.alternating(mods, legs=[EXAMPLE["legs"][k % 4] for k in range(n)],
                                twist_angle=np.deg2rad(60.0))


def _targets(arm, n, seed, spread=0.05):
    """End poses (n, 4, 4) of legs within +/- spread of the nominal ones, in their working modes."""
    from shrm.arm.working_mode import working_modes

    rng = np.random.default_rng(seed)
    legs = np.asarray(arm.legs) * rng.uniform(1 - spread, 1 + spread, (n, arm.n, arm.dof))
    poses = working_modes(arm, legs, "test")
    return shrm.arm_fk_modules(arm, poses, engine="numpy").platform2world[:, -1]


def _random_poses(rng, n):
    return np.stack([rng.uniform(0.8, 1.5, n), *rng.uniform(-0.6, 0.6, (2, n))], -1)


def test_the_type_provides_a_compiled_arm_ik():
    """Rps3.kernels() has arm_ik (failed before: the 3-RPS kernels had none, arm_ik ran the
    numpy reference under numba) and still the fk_all stages."""
    kern = Rps3(1.0, 0.8).kernels()
    assert kern.arm_ik.constants is not None and callable(kern.arm_ik.fast)
    assert callable(kern.w_roots) and callable(kern.polish)


def test_module_kinematics_match_the_numpy_formulas():
    """kin._module's frame, legs, twist map and leg Jacobian, and _sigma's exact sigma_min, are
    geometry.transform / ik and jacobian.twist_map / leg_jacobian / leg_sigma_min to rounding."""
    from shrm.modules.rps3._arm_ik import kin

    rng = np.random.default_rng(5)
    P = _random_poses(rng, 200)
    L, l = rng.uniform(0.5, 1.5, 200), rng.uniform(0.3, 1.2, 200)
    K, Js = np.empty((1, kin.NK)), np.empty(9)
    for i in range(len(P)):
        r = kin._module(L[i], l[i], P[i, 0], P[i, 1], P[i, 2], K, 0, True)
        M = geometry.transform(l[i], P[i])
        np.testing.assert_allclose(K[0, kin._R:kin._R + 9].reshape(3, 3), M[:3, :3], atol=1e-14)
        np.testing.assert_allclose(K[0, kin._O:kin._O + 3], M[:3, 3], atol=1e-14)
        np.testing.assert_allclose(r, geometry.ik(L[i], l[i], P[i]), rtol=1e-14)
        np.testing.assert_allclose(K[0, kin._T:kin._T + 18].reshape(6, 3), jacobian.twist_map(l[i], P[i]), atol=1e-13)
        np.testing.assert_allclose(K[0, kin._J:kin._J + 9].reshape(3, 3), jacobian.leg_jacobian(L[i], l[i], P[i]),
                                   atol=1e-13)
        assert kin._sigma(L[i], K, 0, Js, np.inf) == pytest.approx(float(jacobian.leg_sigma_min(L[i], l[i], P[i])),
                                                                  rel=1e-9, abs=1e-14)


def test_leg_jacobian_by_finite_differences():
    """The compiled leg Jacobian d r / d(Z, beta, lambda) against central differences of the
    compiled legs (step 1e-6: truncation ~1e-12)."""
    from shrm.modules.rps3._arm_ik import kin

    rng = np.random.default_rng(6)
    K, K2 = np.empty((1, kin.NK)), np.empty((1, kin.NK))
    for x in _random_poses(rng, 20):
        kin._module(1.0, 0.7, *x, K, 0, True)
        fd = np.empty((3, 3))
        for c in range(3):
            h = np.zeros(3)
            h[c] = 1e-6
            fd[:, c] = (np.array(kin._module(1.0, 0.7, *(x + h), K2, 0, False))
                        - np.array(kin._module(1.0, 0.7, *(x - h), K2, 0, False))) / 2e-6
        np.testing.assert_allclose(K[0, kin._J:kin._J + 9].reshape(3, 3), fd, atol=1e-8)


def test_arm_frames_match_the_chained_transforms():
    from shrm.modules.rps3._arm_ik import chain, kin

    arm = _arm(6)
    rng = np.random.default_rng(7)
    poses = np.stack([rng.uniform(0.9, 1.3, 6), *rng.uniform(-0.4, 0.4, (2, 6))], -1)
    K = np.empty((6, kin.NK))
    for k, m in enumerate(arm.modules):
        kin._module(m.L, m.l, *poses[k], K, k, False)
    ang = np.array(arm.twist_angles)
    B, P = np.empty((1, 6, 4, 4)), np.empty((1, 6, 4, 4))
    chain.arm_frames_k(K, np.cos(ang), np.sin(ang), B, P)
    f = shrm.arm_fk_modules(arm, poses, engine="numpy")
    np.testing.assert_allclose(B[0], f.base2world, atol=1e-13)
    np.testing.assert_allclose(P[0], f.platform2world, atol=1e-13)


def _agree(a, b, arm, tol_p):
    """Same statuses; where OK, poses within 1e-6 (pose_distance) and legs within 1e-6 m."""
    np.testing.assert_array_equal(a.status, b.status)
    ok = a.status == OK
    d = np.stack([m.pose_distance(a.poses[ok][:, k], b.poses[ok][:, k]) for k, m in enumerate(arm.modules)], -1)
    assert d.max(initial=0.0) < 1e-6
    np.testing.assert_allclose(a.legs[ok], b.legs[ok], atol=1e-6)
    assert np.all(a.position_error[ok] <= tol_p) and np.all(b.position_error[ok] <= tol_p)


def test_compiled_and_numpy_agree_on_120_targets():
    """120 targets (legs within +/- 8 % of the nominal ones) of a 10-module arm, the tracked
    branch: the compiled route and the numpy reference give the same statuses, the same poses
    and legs (to the IK tolerances), and the compiled end poses reach the targets (the numpy
    FK of its poses)."""
    arm = _arm(10)
    T = _targets(arm, 120, seed=11, spread=0.08)
    fast = shrm.arm_ik(arm, T, branch="tracked", engine="numba")
    ref = shrm.arm_ik(arm, T, branch="tracked", engine="numpy")
    assert np.mean(fast.status == OK) > 0.9
    tol_p = 1e-10 * np.mean([m.L for m in arm.modules])
    _agree(fast, ref, arm, tol_p)
    ok = fast.status == OK
    end = shrm.arm_fk_modules(arm, fast.poses[ok], engine="numpy").platform2world[:, -1]
    np.testing.assert_allclose(end[:, :3, 3], T[ok, :3, 3], atol=1e-9)
    np.testing.assert_allclose(end[:, :3, :3], T[ok, :3, :3], atol=1e-8)
    np.testing.assert_allclose(fast.end_pose[ok], end, atol=1e-12)
    for k, m in enumerate(arm.modules):  # the loop closures: each pose's own legs
        np.testing.assert_allclose(m.ik(fast.poses[ok][:, k]), fast.legs[ok][:, k], atol=1e-9)


def test_one_call_route_equals_the_batch():
    """A target solved alone (the one-call route, solve.py _fast) gives the bits of the batch."""
    arm = _arm(10)
    T = _targets(arm, 4, seed=3)
    batch = shrm.arm_ik(arm, T, branch="tracked", engine="numba")
    for t in range(4):
        one = shrm.arm_ik(arm, T[t], branch="tracked", engine="numba")
        assert np.array_equal(one.legs, batch.legs[t]) and np.array_equal(one.poses, batch.poses[t])


def test_working_branch_ok_and_agrees_with_numpy():
    """branch="working" (the default from the nominal legs): targets of the working modes are
    reached OK under both engines, with the same poses."""
    arm = _arm(10)
    T = _targets(arm, 3, seed=4)
    fast = shrm.arm_ik(arm, T, engine="numba")
    ref = shrm.arm_ik(arm, T, engine="numpy")
    assert np.all(fast.status == OK) and fast.branch == "working"
    _agree(fast, ref, arm, 1e-10)


def _yawed_target(n):
    """An arm of the first n modules of the example and a target its end cannot take: the end
    pose at the nominal legs turned 0.5 rad about its own z (a 3-RPS module does not yaw)."""
    from shrm.arm.working_mode import working_modes
    from shrm.conventions import rot_z

    arm = _arm(n)
    p = working_modes(arm, np.asarray(arm.legs)[None], "test")
    T = shrm.arm_fk_modules(arm, p, engine="numpy").platform2world[0, -1].copy()
    T[:3, :3] = T[:3, :3] @ rot_z(0.5)
    return arm, T


@pytest.mark.parametrize("case", ["one module", "two modules", "sing_tol"])
def test_statuses_agree_on_crafted_targets(case):
    """Crafted targets, the same status under both engines (numpy reference: the same rules):
    one module cannot turn its end about z (UNREACHABLE: the least-squares minimum), two modules
    turning it pass a singularity of module 2 (SINGULAR), and a sing_tol above every module's
    sigma_min refuses the first step (SINGULAR)."""
    if case == "sing_tol":
        arm, sing_tol, want = _arm(4), 0.99, SINGULAR
        T = _targets(arm, 2, seed=8)
    else:
        arm, T = _yawed_target(1 if case == "one module" else 2)
        sing_tol, want = 1e-6, UNREACHABLE if case == "one module" else SINGULAR
    a, b = (shrm.arm_ik(arm, T, sing_tol=sing_tol, restart=False, branch="tracked", engine=eng)
            for eng in ("numba", "numpy"))
    assert np.all(a.status == want) and np.all(b.status == want), (a.status, b.status)
    np.testing.assert_array_equal(a.singular_module, b.singular_module)
    # where they stop: a descent that stalls may stop one iteration apart (5 and 6 here)
    np.testing.assert_allclose(a.position_error, b.position_error, rtol=1e-3)
    np.testing.assert_allclose(a.orientation_error, b.orientation_error, rtol=1e-3)
    if want == SINGULAR:
        assert np.all(a.singular_module >= 0) and np.all(a.refused_sigma_min < sing_tol)


def _other_mode(mod, legs, working):
    """A real upright mode (3,) of one module at legs (3,) other than its working mode."""
    res = mod.fk_all(legs[None], engine="numpy")
    modes = res.modes(0)[0]
    far = [m for m in modes if mod.pose_distance(m, working) > 1e-3]
    return np.array(far[0])


def test_other_branch_start_gives_other_branch():
    """Start poses with module 2 on another assembly mode, branch="working": the target of
    those poses is reached on the tracked branch, then flagged OTHER_BRANCH naming module 2,
    under both engines (and "tracked" calls it OK)."""
    arm = _arm(4)
    from shrm.arm.working_mode import working_modes

    legs = np.asarray(arm.legs)
    start = working_modes(arm, legs[None], "test")[0].copy()
    start[1] = _other_mode(arm.modules[1], legs[1], start[1])
    T = shrm.arm_fk_modules(arm, start, engine="numpy").platform2world[-1].copy()
    T[:3, 3] += 1e-3
    for eng in ("numba", "numpy"):
        r = shrm.arm_ik(arm, T, start_poses=start, branch="working", restart=False, engine=eng)
        assert r.status == OTHER_BRANCH, (eng, r.status)
        assert r.other_branch.tolist() == [False, True, False, False]
        assert shrm.arm_ik(arm, T, start_poses=start, branch="tracked", restart=False, engine=eng).status == OK


def test_working_mode_codes_match_the_default():
    """The compiled codes (Rps3.working_mode_codes under numba) are the default continuation's
    (ModuleType.working_mode_codes, numpy): ON_BRANCH at the working modes, OTHER_BRANCH at
    another mode, NO_WORKING_MODE without a home pose."""
    rng = np.random.default_rng(9)
    mod = Rps3(np.array([1.1, 1.0, 0.9, 0.8]), np.array([0.9, 0.8, 0.7, 0.6]))
    legs = np.asarray(EXAMPLE["legs"])[None] * rng.uniform(0.9, 1.1, (6, 4, 3))
    work, failed = mod.continuation(legs, on_failure="flag")
    assert not failed.any()
    other = work.copy()
    for k in range(4):
        one = Rps3(mod.L[k], mod.l[k])
        other[0, k] = _other_mode(one, legs[0, k], work[0, k])
    for poses, want in ((work, ON_BRANCH), (other[:1], None)):
        lg = legs[:len(poses)]
        fast = mod.working_mode_codes(lg, poses, engine="numba")
        ref = ModuleType.working_mode_codes(mod, lg, poses, engine="numpy")
        np.testing.assert_array_equal(fast, ref)
        if want is not None:
            assert np.all(fast == want)
        else:
            assert np.all(fast != ON_BRANCH)
    short = np.full((1, 4, 3), 0.05)  # mean leg <= |L - l|: no home pose
    assert np.all(mod.working_mode_codes(short, work[:1], engine="numba") == NO_WORKING_MODE)


def _check_case():
    """Solutions of an arm of 4 modules (legs, poses (5, 4, 3), info (5, 6)): rows in their
    working modes, row 1 with module 2 on another mode, row 2 not reached (UNREACHABLE, with
    module 1 on another mode), row 3 with module 4 without a home pose (legs too short)."""
    from shrm.arm.working_mode import working_modes

    arm = _arm(4)
    rng = np.random.default_rng(12)
    legs = np.asarray(arm.legs)[None] * rng.uniform(0.95, 1.05, (5, 4, 3))
    poses = working_modes(arm, legs, "test").copy()
    poses[1, 1] = _other_mode(arm.modules[1], legs[1, 1], poses[1, 1])
    poses[2, 0] = _other_mode(arm.modules[0], legs[2, 0], poses[2, 0])
    legs[3, 3] = 0.05
    info = np.zeros((5, 6))
    info[2, 0] = UNREACHABLE
    return arm, legs, poses, info


def test_the_compiled_branch_check_is_off_working_branchs():
    """Rps3.kernels().arm_ik.check_branch (arm_ik's working-branch check in one compiled call;
    before, arm_ik called shrm.arm.branch.off_working_branch, ~20 us of numpy per call around the
    same kernel) gives the modules off_working_branch finds and marks their reached targets
    OTHER_BRANCH; a target not reached is not checked."""
    from shrm.arm.branch import off_working_branch

    arm, legs, poses, info = _check_case()
    entry = arm.modules[0].kernels().arm_ik
    got = info.copy()
    other = entry.check_branch(entry.constants(arm), legs, poses, got)
    want = off_working_branch(arm, legs, poses, info[:, 0] == OK, engine="numba") != 0
    np.testing.assert_array_equal(other, want)
    assert other[1].tolist() == [False, True, False, False] and other[3].tolist() == [False, False, False, True]
    assert not other[[0, 2, 4]].any()
    np.testing.assert_array_equal(got[:, 0], [OK, OTHER_BRANCH, UNREACHABLE, OTHER_BRANCH, OK])


def test_arm_ik_checks_the_branch_without_off_working_branch(monkeypatch):
    """Under numba arm_ik checks a 3-RPS arm's working branch by the compiled check alone (the
    numpy route, off_working_branch, is not called: it raises here), and still flags a target
    reached on another branch (the start poses' module 2 on another mode) OTHER_BRANCH."""
    import shrm.arm.branch
    from shrm.arm.working_mode import working_modes

    def refuse(*a, **k):
        raise AssertionError("off_working_branch called")

    monkeypatch.setattr(shrm.arm.branch, "off_working_branch", refuse)
    arm = _arm(4)
    T = _targets(arm, 2, seed=13)
    assert np.all(shrm.arm_ik(arm, T, engine="numba").status == OK)
    assert shrm.arm_ik(arm, T[0], engine="numba").status == OK  # (the one-call route)
    legs = np.asarray(arm.legs)
    start = working_modes(arm, legs[None], "test")[0].copy()
    start[1] = _other_mode(arm.modules[1], legs[1], start[1])
    T = shrm.arm_fk_modules(arm, start, engine="numpy").platform2world[-1].copy()
    T[:3, 3] += 1e-3
    r = shrm.arm_ik(arm, T, start_poses=start, branch="working", restart=False, engine="numba")
    assert r.status == OTHER_BRANCH and r.other_branch.tolist() == [False, True, False, False]


def test_the_options_defaults_kept_per_arm_are_the_defaults_given():
    """The options' defaults, checked once per arm and kept (arm/ik/options.py), give the bits
    of the same values given; options given after a kept call are still checked."""
    from shrm.errors import ShrmError
    from shrm.tolerances import (IK_MAX_ITER_DEFAULT, IK_ORIENTATION_TOL_DEFAULT, IK_POSITION_TOL_DEFAULT,
                                 IK_SING_TOL_DEFAULT)

    arm = _arm(4)
    T = _targets(arm, 2, seed=14)
    size = float(np.mean(arm.sizes))
    a = shrm.arm_ik(arm, T, engine="numba")
    b = shrm.arm_ik(arm, T, engine="numba", weights=np.ones(4), orientation_weight=size,
                    tol_position=IK_POSITION_TOL_DEFAULT * size, tol_orientation=IK_ORIENTATION_TOL_DEFAULT * 1.0,
                    max_iter=int(IK_MAX_ITER_DEFAULT), sing_tol=IK_SING_TOL_DEFAULT * 1.0)
    assert np.array_equal(a.legs, b.legs) and np.array_equal(a.poses, b.poses) and np.all(a.status == OK)
    with pytest.raises(ShrmError, match="max_iter"):
        shrm.arm_ik(arm, T, max_iter=-1, engine="numba")
    with pytest.raises(ShrmError, match="below the rounding"):
        shrm.arm_ik(arm, T, tol_position=1e-300, engine="numba")


def test_a_lazy_result_is_an_armik_like_any():
    """The one-call route's result (reshaped on first access, result.lazy_result): fields of the
    batch shape, frozen, pickles, equal fields after a copy, AttributeError for other names."""
    import copy
    import dataclasses
    import pickle

    arm = _arm(4)
    r = shrm.arm_ik(arm, _targets(arm, 1, seed=15)[0], engine="numba")
    assert r.legs.shape == (4, 3) and r.other_branch.shape == (4,) and r.status.shape == () and r.ok
    for c in (pickle.loads(pickle.dumps(r)), copy.deepcopy(r)):
        for f in dataclasses.fields(r):
            x, y = np.asarray(getattr(c, f.name)), np.asarray(getattr(r, f.name))
            assert x.dtype == y.dtype and np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), f.name
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.legs = None
    with pytest.raises(AttributeError):
        r.no_such_field
    assert "legs=array" in repr(r)
