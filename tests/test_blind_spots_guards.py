"""Defaults and guards: the paper's material as the statics' default, Z = 0 in the spring
model, the condition-number bound of velocity and statics at its boundary, sigma_min with
L != 1 along the working-mode continuation and in tracking, the continuation's branch-hop
guards on real modules, and two genuine modes 1e-6 apart that must both be reported.

Independent sources: the paper's material (Sec. 5: E = 2.11e11 Pa, S = 0.0013 m^2,
EI = 26502 N m^2), numpy's condition number and SVD, finite differences of the leg lengths
of hand-built joint centres (tests/independent_fk.py) and the exact oracle (tests/oracle).
"""
import numpy as np
import pytest

from independent_fk import legs_by_points
from oracle.exact_fk import exact_modes
from shrm import (Arm, ShrmError, SingularityError, UpsPsRps, arm_statics, arm_statics_modules, arm_velocity,
                  forward_velocity, leg_jacobian, module_fk_all, module_fk_track, module_ik, module_jacobian,
                  parse_config, solve_arm, spring_stiffness)
from shrm.modules.ups_ps_rps.working_mode import continuation, follow_leg_path, home_pose
from shrm.modules.ups_ps_rps.conventions import MATERIAL_DEFAULT
from shrm.engine import numba_available
from shrm.modules.ups_ps_rps.pose import pose_distance

ENGINES = ["numpy"] + (["numba"] if numba_available() else [])
#: the paper's material (Hu et al. 2015, Sec. 5)
PAPER = {"E": 2.11e11, "S": 0.0013, "EI": 26502.0}


def _arm(n=3):
    L = np.array([1.1, 0.9, 0.75])[:n]
    l = 0.8 * L
    P = np.array([[1.2, 0.15, -0.2], [0.95, -0.25, 0.1], [0.8, 0.05, 0.3]])[:n]
    return L, l, P, module_ik(L, l, P), np.array([-30.0, 12.0, -50.0, 4.0, -7.0, 2.5])


# -- material defaults ------------------------------------------------------------------------

def test_default_material_is_the_papers():
    for k, v in PAPER.items():
        assert MATERIAL_DEFAULT[k] == v
    L, l, P, legs, W = _arm()
    default = arm_statics(L, l, legs, P, W)
    for explicit in (arm_statics(L, l, legs, P, W, **PAPER),
                     arm_statics(L, l, legs, P, W, **{k: MATERIAL_DEFAULT[k] for k in PAPER}),
                     arm_statics_modules(Arm.alternating([UpsPsRps(a, b) for a, b in zip(L, l)], materials=[PAPER] * 3),
                                         legs, P, W)):
        for name in ("spring_stiffness", "compliance", "stiffness", "forces", "deflections", "deformation"):
            np.testing.assert_allclose(getattr(default, name), getattr(explicit, name), rtol=1e-14, atol=0,
                                       err_msg=name)
    np.testing.assert_array_equal(spring_stiffness(legs, P), spring_stiffness(legs, P, **PAPER))
    mods = [UpsPsRps(a, b) for a, b in zip(L, l)]
    np.testing.assert_allclose(arm_statics_modules(Arm.alternating(mods), legs, P, W).compliance, default.compliance,
                               rtol=1e-14)
    # a config without [material] is the paper's too
    cfg = parse_config({"modules": [{"L": float(a), "l": float(b), "legs": r.tolist(), "pose_hint": p.tolist()}
                                    for a, b, r, p in zip(L, l, legs, P)],
                        "load": {"force": W[:3].tolist(), "torque": W[3:].tolist()}})
    np.testing.assert_allclose(solve_arm(cfg).statics.compliance, default.compliance, rtol=1e-12)


def test_each_material_constant_changes_the_result():
    L, l, P, legs, W = _arm()
    ref = arm_statics(L, l, legs, P, W, **PAPER)
    for key in PAPER:
        other = arm_statics(L, l, legs, P, W, **{**PAPER, key: PAPER[key] / 10})
        assert np.linalg.norm(other.compliance - ref.compliance) > 1e-3 * np.linalg.norm(ref.compliance), key
    # the springs follow Eq. (34): axial E S / r, bending 3 EI / len**3
    kp = arm_statics(L, l, legs, P, W, **{**PAPER, "EI": PAPER["EI"] / 10}).spring_stiffness
    np.testing.assert_allclose(kp[:, :3], ref.spring_stiffness[:, :3], rtol=1e-15)
    np.testing.assert_allclose(kp[:, 3:], ref.spring_stiffness[:, 3:] / 10, rtol=1e-14)


# -- Z = 0 ------------------------------------------------------------------------------------

@pytest.mark.parametrize("Z", [0.0, -0.0])
def test_z_zero_is_the_documented_error(Z):
    pose = [Z, 0.3, 0.2]
    legs = module_ik(1.0, 0.8, pose)
    assert np.linalg.cond(module_jacobian(1.0, 0.8, pose)) < 100  # a regular pose: only the springs object
    with pytest.raises(ShrmError, match="Z = 0"):
        spring_stiffness(legs, pose)
    with pytest.raises(ShrmError, match="module 2: Z = 0"):
        arm_statics([1.0, 1.0], [0.8, 0.8], [legs, legs], [[1.0, 0.1, 0.1], pose], np.ones(6))


@pytest.mark.parametrize("Z", [1e-120, -1e-120])
def test_tiny_nonzero_z_is_not_called_zero(Z):
    """|Z|**3 underflows to 0 (an infinite bending stiffness), but Z is not 0: the message is
    the overflow one, for either sign of Z."""
    pose = [Z, 0.3, 0.2]
    legs = module_ik(1.0, 0.8, pose)
    with pytest.raises(ShrmError, match="PS-X .* not a positive finite number") as e:
        spring_stiffness(legs, pose)
    assert "Z = 0" not in str(e.value)
    with pytest.raises(ShrmError, match="module 1: the stiffness of spring PS-X") as e:
        arm_statics([1.0], [0.8], [legs], [pose], np.ones(6))
    assert "Z = 0" not in str(e.value)


# -- the condition-number bound ---------------------------------------------------------------

def _pose_with_cond(target):
    """(Z, 0, 0) of the module L = 1, l = 0.8 whose numpy cond(J) is ``target``: bisection in
    log Z towards the singular pose Z = 0 (cond grows like 1/Z there)."""
    def cond(Z):
        return np.linalg.cond(module_jacobian(1.0, 0.8, [Z, 0.0, 0.0]))
    lo, hi = 1e-13, 1e-6  # cond(lo) > target > cond(hi)
    assert cond(lo) > target > cond(hi)
    for _ in range(80):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if cond(mid) > target else (lo, mid)
    pose = np.array([hi, 0.0, 0.0])
    assert cond(hi) == pytest.approx(target, rel=1e-3)
    return pose


def test_cond_bound_is_1e10_on_both_sides():
    """The documented bound (shrm.tolerances.COND_MAX_DEFAULT: cond(J_i) above 1e10 is singular)."""
    above, below = _pose_with_cond(1.05e10), _pose_with_cond(0.95e10)
    rates = [0.1, -0.2, 0.3]
    with pytest.raises(SingularityError, match="condition number 1.05e\\+10 > cond_max = 1e\\+10"):
        forward_velocity(1.0, 0.8, above, rates)
    with pytest.raises(SingularityError, match="module 1: module Jacobian is singular"):
        arm_velocity([1.0], [0.8], [above], [rates])
    with pytest.raises(SingularityError, match="module 1: module Jacobian is singular"):
        arm_statics([1.0], [0.8], [module_ik(1.0, 0.8, above)], [above], np.zeros(6))
    tw, cond = forward_velocity(1.0, 0.8, below, rates)
    assert cond == pytest.approx(0.95e10, rel=1e-3)
    np.testing.assert_allclose(module_jacobian(1.0, 0.8, below) @ tw, rates + [0, 0, 0], rtol=0, atol=1e-5)
    arm_velocity([1.0], [0.8], [below], [rates])
    # cond_max moves the bound either way
    forward_velocity(1.0, 0.8, above, rates, cond_max=1.1e10)
    arm_velocity([1.0], [0.8], [above], [rates], cond_max=1e11)
    with pytest.raises(SingularityError, match="cond_max = 9e\\+09"):
        forward_velocity(1.0, 0.8, below, rates, cond_max=9e9)
    with pytest.raises(SingularityError):
        arm_velocity([1.0], [0.8], [below], [rates], cond_max=9e9)


# -- sigma_min with L != 1 --------------------------------------------------------------------

def _fd_sigma_min(L, l, poses, h=1e-6):
    """sigma_min of d(r/L) / d(Z/L, beta, lambda) by central differences of hand-built legs."""
    poses = np.atleast_2d(poses)
    out = []
    for p in poses:
        J = np.empty((3, 3))
        for c, step in enumerate((h * L, h, h)):
            d = np.zeros(3)
            d[c] = step
            J[:, c] = (legs_by_points(L, l, p + d) - legs_by_points(L, l, p - d)) / (2 * step)
        J[:, 1:] /= L
        out.append(np.linalg.svd(J, compute_uv=False)[-1])
    return np.array(out)


@pytest.mark.parametrize("L", [0.37, 3.1])
def test_continuation_sigma_min_is_the_scaled_one(L):
    """info['sigma_min'] of the working-mode continuation is the smallest sigma_min of the
    scaled leg Jacobian over its accepted steps (64 equal steps here: the grid s = k/64)."""
    l = 0.8 * L
    target = np.array([1.3 * L, 0.35, -0.45])
    legs = module_ik(L, l, target)
    pose, info = continuation(L, l, legs)
    np.testing.assert_allclose(pose, target, atol=1e-10 * L)
    assert info["steps"] == 64
    x0, r0 = home_pose(L, l, legs)
    grid = np.linspace(0.0, 1.0, 65)
    path = follow_leg_path([L], [l], x0[None], r0[None], legs[None], grid=grid).grid_poses[:, 0]
    for s, p in zip(grid, path):  # the path really is the straight leg path
        np.testing.assert_allclose(legs_by_points(L, l, p), r0 + s * (legs - r0), rtol=0, atol=1e-9 * L)
    fd = _fd_sigma_min(L, l, path)
    assert info["sigma_min"] == pytest.approx(fd.min(), rel=1e-6)
    # the module at L = 1 has the same sigma_min along the same (scaled) path
    _, info1 = continuation(1.0, 0.8, module_ik(1.0, 0.8, target / [L, 1, 1]))
    assert info1["sigma_min"] == pytest.approx(info["sigma_min"], rel=1e-9)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("L", [0.37, 3.1])
def test_tracking_sigma_min_is_the_scaled_one(engine, L):
    rng = np.random.default_rng(37)
    l = L * rng.uniform(0.5, 1.1, 20)
    P = np.stack([L * rng.uniform(0.5, 1.6, 20), *rng.uniform(-0.8, 0.8, (2, 20))], -1)
    r = module_fk_track(L, l, module_ik(L, l, P), P + [1e-3 * L, 1e-3, -1e-3], engine=engine)
    assert r.converged.all()
    fd = np.array([_fd_sigma_min(L, li, p)[0] for li, p in zip(l, r.poses)])
    np.testing.assert_allclose(r.sigma_min, fd, rtol=1e-6, atol=1e-9)


# -- the continuation's branch-hop guards on real modules -------------------------------------

#: (l, legs) of modules with L = 1 whose straight leg path from home meets a fold (found by a
#: search over random target poses, L = 1, l in [0.3, 1.1]): a step of the path lands on the
#: other sheet of the fold, with sigma_min well above sing_tol = 1e-6.  With the guards the
#: path stops there with a SingularityError; without the det-sign rule (first) or the jump
#: rule (second) it goes on along another branch to some other mode of the target legs.
DET_SIGN_CASE = (0.7355860798755347, [1.3293838627094465, 2.507511553765391, 1.3329163650235474])
JUMP_CASE = (0.8985743672612898, [1.1573399578194967, 0.528788290003145, 1.9938733194134513])


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("case", [DET_SIGN_CASE, JUMP_CASE], ids=["det-sign", "jump"])
def test_a_path_through_a_fold_stops_there(case, engine):
    l, legs = case
    legs = np.array(legs)
    with pytest.raises(SingularityError, match="meets a singularity") as e:
        continuation(1.0, l, legs, engine=engine)
    s, smin = e.value.fraction, e.value.sigma_min
    assert 0.5 < s < 1.0 and smin > 1e-6  # not stopped by the sigma_min rule
    # independent check that the branch from home ends in a fold near s: the path's pose there
    # solves the legs and its finite-difference sigma_min is small; far from it, it is not
    x0, r0 = home_pose(1.0, l, legs)
    for frac, small in ((s, True), (0.5 * s, False)):
        rs = r0 + frac * (legs - r0)
        p = follow_leg_path([1.0], [l], x0[None], r0[None], rs[None], engine=engine).poses[0]
        assert np.abs(legs_by_points(1.0, l, p) - rs).max() <= 1e-10
        sigma = _fd_sigma_min(1.0, l, p)[0]
        assert (sigma < 1e-3) if small else (sigma > 1e-2), (frac, sigma)
    # solve_arm reports it too (no mode can be chosen by continuation)
    with pytest.raises(SingularityError, match="module 1: the path from the home pose"):
        solve_arm(parse_config({"modules": [{"L": 1.0, "l": l, "legs": legs.tolist()}]}), engine=engine)


# -- two genuine modes 1e-6 apart --------------------------------------------------------------

def _fold_pose():
    """A pose of the module L = 1, l = 0.8 where det of the leg Jacobian is 0 (bisection in
    lambda from 1.1 m, 0.2 rad, -0.25 rad) and the Jacobian's null vector there."""
    def det(lam):
        return np.linalg.det(leg_jacobian(1.0, 0.8, [1.1, 0.2, lam]))
    a, b = -0.25, 1.5
    assert np.sign(det(a)) != np.sign(det(b))
    for _ in range(200):
        c = 0.5 * (a + b)
        a, b = (c, b) if np.sign(det(c)) == np.sign(det(a)) else (a, c)
    P = np.array([1.1, 0.2, a])
    return P, np.linalg.svd(leg_jacobian(1.0, 0.8, P))[2][-1]


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("eps", [5e-7, 2e-6])
def test_two_modes_a_micro_apart_are_both_reported(engine, eps):
    """Legs of the pose P* + eps v (P* on the fold, v its null vector) have two real modes
    about 2 eps apart, near P* + eps v and P* - eps v (the oracle proves the count)."""
    Ps, v = _fold_pose()
    legs = module_ik(1.0, 0.8, Ps + eps * v)
    oracle = np.array(exact_modes(1.0, 0.8, *legs).modes)
    near_o = oracle[pose_distance(oracle, Ps, 1.0) < 1e-3]
    assert len(near_o) == 2 and 1e-7 < pose_distance(near_o[0], near_o[1], 1.0) < 1e-5
    modes, res = module_fk_all(1.0, 0.8, legs, engine=engine).modes()
    assert len(modes) == len(oracle)
    near = modes[pose_distance(modes, Ps, 1.0) < 1e-3]
    assert len(near) == 2
    for m in near_o:  # each oracle mode has its own shrm mode
        assert np.min(pose_distance(near, m, 1.0)) < 0.1 * pose_distance(near_o[0], near_o[1], 1.0)
    for p in near:
        assert np.abs(legs_by_points(1.0, 0.8, p) - legs).max() <= 1e-10


def test_numpy_careful_path_runs_only_where_roots_are_close(monkeypatch):
    """fk_numpy's careful path (every candidate polished, then deduplicated) is for suspect
    modules only (its docstring): the paper's first module has none, the near-double pair
    above takes it, and both give the oracle's modes."""
    from shrm.modules.ups_ps_rps import fk_numpy

    calls = []
    real = fk_numpy._careful_modes
    monkeypatch.setattr(fk_numpy, "_careful_modes", lambda *a: calls.append(a[0]) or real(*a))
    legs = [1.1, 1.3, 1.4]
    modes, _ = module_fk_all(1.1, 0.9, legs, engine="numpy").modes()
    assert calls == []
    oracle = np.array(sorted(exact_modes(1.1, 0.9, *legs).modes, key=lambda m: m[0]))
    np.testing.assert_allclose(modes, oracle, atol=1e-9)
    Ps, v = _fold_pose()
    module_fk_all(1.0, 0.8, module_ik(1.0, 0.8, Ps + 2e-6 * v), engine="numpy")
    assert calls == [1.0]


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_continuation_singularity_bound_is_inclusive(engine):
    """The continuation accepts a pose whose sigma_min is at least sing_tol (numerics.continuation):
    on a path that stays at the home pose (equal legs), sing_tol = sigma_min there exactly passes
    and the next float above it is a singularity.  sigma_min is the engine's own: the SVD's with
    numpy, the compiled cubic's with numba (at the home pose the two smallest singular values
    are equal by symmetry, and the cubic's double root holds only about half the digits)."""
    from shrm.modules.ups_ps_rps.working_mode import continuation, home_pose
    from shrm.errors import SingularityError
    from shrm.modules.ups_ps_rps.singularity import leg_sigma_min
    legs = np.array([1.2, 1.2, 1.2])
    home, _ = home_pose(1.0, 0.8, legs)
    if engine == "numba":
        pytest.importorskip("numba", reason="numba (extra 'fast') not installed")
        from shrm.modules.ups_ps_rps._kernels import leg_regularity
        sig, det = np.empty(1), np.empty(1)
        leg_regularity(np.array([1.0]), np.array([0.8]), np.ascontiguousarray(home.reshape(1, 3)), sig, det,
                       np.empty((1, 4)))
        s = float(sig[0])
        assert abs(s - float(leg_sigma_min(1.0, 0.8, home))) <= 1e-7 * s
    else:
        s = float(leg_sigma_min(1.0, 0.8, home))
    pose, info = continuation(1.0, 0.8, legs, sing_tol=s, engine=engine)
    assert np.array_equal(pose, home) and info["sigma_min"] == s
    with pytest.raises(SingularityError, match="meets a singularity"):
        continuation(1.0, 0.8, legs, sing_tol=float(np.nextafter(s, 1.0)), engine=engine)
