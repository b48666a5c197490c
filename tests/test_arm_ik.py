"""Whole-arm inverse kinematics (shrm.arm_ik): targets made by exact FK are reached, the legs
reproduce them through module FK, each module stays on its working branch, the statuses say
why a target is not reached, and bad input is one clear error."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import shrm
from shrm.arm.ik import AT_LIMIT, OK, SINGULAR, UNREACHABLE, arm_ik
from shrm.arm.ik.formulas import rotation_vector
from shrm.modules.ups_ps_rps.end_column import leg_end_column_cs
from shrm.modules.ups_ps_rps.working_mode import continuation
from shrm.engine import numba_available
from shrm.errors import ShrmError

from conftest import EXAMPLES

ENGINES = ["numpy"] + (["numba"] if numba_available() else [])


def _paper(n=4):
    """An arm of n modules cycling through the paper's four (Table I), its nominal legs, L, l."""
    cfg = shrm.load_config(EXAMPLES / "paper.toml")
    mods = [cfg.modules[k % 4] for k in range(n)]
    arm = shrm.Arm.alternating([shrm.UpsPsRps(m.L, m.l) for m in mods])
    nominal = np.array([m.legs for m in mods])
    return arm, nominal, np.array([m.L for m in mods]), np.array([m.l for m in mods])


def _working_poses(L, l, legs):
    """Working modes (N, n, 3) of legs (N, n, 3): the continuation from each module's home pose."""
    N, n = legs.shape[:2]
    return continuation(np.broadcast_to(L, (N, n)), np.broadcast_to(l, (N, n)), legs)[0]


def _targets(arm, nominal, L, l, N, seed, spread=0.15):
    """Reachable end poses (N, 4, 4): exact FK of legs within +-spread of the nominal legs."""
    legs = nominal * np.random.default_rng(seed).uniform(1 - spread, 1 + spread, (N,) + nominal.shape)
    return shrm.arm_fk_modules(arm, _working_poses(L, l, legs)).platform2world[:, -1], legs


def _fk_end(arm, L, l, legs):
    """End poses (N, 4, 4) of legs (N, n, 3) by exact FK on the working branch (no arm_ik code)."""
    return shrm.arm_fk_modules(arm, _working_poses(L, l, legs)).platform2world[:, -1]


def _angle(Ra, Rb):
    return np.linalg.norm(Rotation.from_matrix(Ra @ np.swapaxes(Rb, -1, -2)).as_rotvec(), axis=-1)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("n", [4, 10])
def test_reachable_poses_are_reached_and_the_legs_reproduce_them(engine, n):
    arm, nominal, L, l = _paper(n)
    N = 120 if engine == "numba" else 30
    T, _ = _targets(arm, nominal, L, l, N, seed=n)
    r = arm_ik(arm, T, start=nominal, engine=engine)
    assert r.engine == engine and r.legs.shape == (N, n, 3) and r.status.shape == (N,)
    assert np.all(r.status == OK), np.bincount(r.status)
    assert r.position_error.max() <= 1e-10 and r.orientation_error.max() <= 1e-9
    # independent check: the returned legs through exact FK (continuation from home: the working branch)
    E = _fk_end(arm, L, l, r.legs)
    assert np.abs(E[:, :3, 3] - T[:, :3, 3]).max() <= 1e-10
    assert _angle(E[:, :3, :3], T[:, :3, :3]).max() <= 1e-9
    # and the reported poses are the working modes of those legs
    assert np.abs(_working_poses(L, l, r.legs) - r.poses).max() <= 1e-9
    assert np.abs(r.end_pose - E).max() <= 1e-10
    assert not r.at_limit.any() and np.all(r.legs > 0)


def test_the_engines_agree():
    if not numba_available():
        pytest.skip("numba (extra fast) is not installed")
    arm, nominal, L, l = _paper(4)
    T, _ = _targets(arm, nominal, L, l, 25, seed=3)
    a = arm_ik(arm, T, start=nominal, engine="numpy")
    b = arm_ik(arm, T, start=nominal, engine="numba")
    assert np.array_equal(a.status, b.status) and np.array_equal(a.iterations, b.iterations)
    assert np.abs(a.legs - b.legs).max() <= 1e-9


@pytest.mark.parametrize("engine", ENGINES)
def test_position_targets(engine):
    arm, nominal, L, l = _paper(4)
    T, _ = _targets(arm, nominal, L, l, 20, seed=5)
    p = T[:, :3, 3]
    r = arm_ik(arm, p, start=nominal, engine=engine)
    assert np.all(r.ok) and np.all(r.orientation_error == 0)
    assert np.abs(_fk_end(arm, L, l, r.legs)[:, :3, 3] - p).max() <= 1e-10
    # fewer constraints than a pose: the minimum-norm change from the start is no larger
    full = arm_ik(arm, T, start=nominal, engine=engine)
    d_pos = np.linalg.norm((r.legs - nominal).reshape(20, -1), axis=1)
    d_full = np.linalg.norm((full.legs - nominal).reshape(20, -1), axis=1)
    assert np.all(d_pos <= d_full * (1 + 1e-6))


def test_a_single_target_and_batch_shapes():
    arm, nominal, L, l = _paper(4)
    T, _ = _targets(arm, nominal, L, l, 6, seed=7)
    one = arm_ik(arm, T[2], start=nominal)
    assert one.legs.shape == (4, 3) and one.status.shape == () and one.end_pose.shape == (4, 4)
    grid = arm_ik(arm, T.reshape(2, 3, 4, 4), start=nominal)
    assert grid.legs.shape == (2, 3, 4, 3) and grid.sigma_min.shape == (2, 3, 4)
    assert np.array_equal(grid.legs.reshape(6, 4, 3)[2], one.legs)  # a target's result does not depend on its batch


def test_the_leg_columns_are_the_derivative_of_the_end_pose():
    """leg_end_column_cs (the compiled solver's Jacobian) against central differences of exact FK
    over each leg, and against the 6x6 route (module Jacobian inverse, module_to_end)."""
    arm, nominal, L, l = _paper(4)
    poses = _working_poses(L, l, nominal[None])[0]
    fr = shrm.arm_fk_modules(arm, poses)
    B, P = fr.base2world, fr.platform2world
    h = 1e-6
    J6 = shrm.module_jacobian(L, l, poses)
    route = shrm.module_to_end(fr) @ np.linalg.solve(J6, np.eye(6)[:, :3])  # (n, 6, 3)
    for k in range(4):
        Jr = shrm.leg_jacobian(L[k], l[k], poses[k])  # d r / d pose
        dpose = np.linalg.inv(Jr)
        for j in range(3):
            col = leg_end_column_cs(*dpose[:, j], np.cos(poses[k, 1]), np.sin(poses[k, 1]), *B[k, :3, :3].ravel(),
                                    *(P[-1, :3, 3] - P[k, :3, 3]))
            col = np.array(col)
            Ep, Em = (_fk_end(arm, L, l, (nominal + s * h * np.eye(12)[3 * k + j].reshape(4, 3))[None])[0]
                      for s in (1, -1))
            v = (Ep[:3, 3] - Em[:3, 3]) / (2 * h)
            w = Rotation.from_matrix(Ep[:3, :3] @ Em[:3, :3].T).as_rotvec() / (2 * h)
            assert np.abs(col - np.r_[v, w]).max() <= 1e-7 * max(1.0, np.abs(col).max())
            assert np.abs(col - route[k, :, j]).max() <= 1e-10 * max(1.0, np.abs(col).max())


def _trial_setup(n=4, seed=5):
    """The compiled solver's state at the nominal legs of the paper arm: its kernels, the arm's
    sizes, legs, poses, and the kernel's leg Jacobians D (n, 3, 3) and columns C (n, 3, 6)."""
    from shrm.modules.ups_ps_rps._kernels import arm_ik as K

    arm, nominal, L, l = _paper(n)
    legs, poses = nominal.copy(), _working_poses(L, l, nominal[None])[0].copy()
    cs, JR, sig, W = np.empty((n, 4)), np.empty((n, 9)), np.empty(n), K._scratch()
    assert K._start(L, l, legs, poses, cs, JR, sig, 1e-12, W) == -1
    ctw, stw = K.constants(arm)[2:4]  # the twists' cos/sin
    B, P = np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4))
    K.arm_frames(poses.reshape(1, n, 3), ctw, stw, B, P)
    C, D = np.empty((n, 3, 6)), np.empty((n, 3, 3))
    K._columns(JR, legs, cs, B, P, 1.0, C, D)
    return K, arm, L, l, legs, poses, D, C, W


def _trial(K, L, l, legs, poses, D, dr, lo, hi, W):
    n = len(L)
    out = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 4)), np.empty((n, 9)), np.empty(n)
    k, sm = K._trial(L, l, legs, poses, D, dr, 1.0, lo, hi, 1.0, 1e-10, 1e-6, *out, W)
    return k, sm, out[0], out[1]


def test_the_compiled_columns_and_pose_rates_are_the_inverse_leg_jacobian_route():
    if not numba_available():
        pytest.skip("numba (extra fast) is not installed")
    K, arm, L, l, legs, poses, D, C, W = _trial_setup()
    fr = shrm.arm_fk_modules(arm, poses)
    route = shrm.module_to_end(fr) @ np.linalg.solve(shrm.module_jacobian(L, l, poses), np.eye(6)[:, :3])
    for k in range(4):
        inv = np.linalg.inv(shrm.leg_jacobian(L[k], l[k], poses[k]))  # d pose / d r (numpy's LAPACK)
        assert np.abs(np.swapaxes(D[k], 0, 1) - inv).max() <= 1e-12 * np.abs(inv).max()
        assert np.abs(C[k].T - route[k]).max() <= 1e-10 * np.abs(route[k]).max()


def test_the_pose_step_closes_the_loops_holds_clipped_legs_and_refuses_a_poor_prediction():
    """The compiled trial: a module with no leg clipped takes its predicted pose and that pose's
    own legs (its exact IK, second order away from the linear step); a module with a leg
    clipped to its limit is tracked by Newton, the leg exactly at the limit; a prediction whose
    first-order correction is large beside its move is refused (sigma inf: the branch test)."""
    if not numba_available():
        pytest.skip("numba (extra fast) is not installed")
    K, arm, L, l, legs, poses, D, C, W = _trial_setup()
    rng = np.random.default_rng(8)
    lo, hi = np.zeros((4, 3)), np.full((4, 3), np.inf)
    dr = rng.uniform(-1, 1, (4, 3)) * 1e-3 * L[:, None]
    k, sm, nlegs, nposes = _trial(K, L, l, legs, poses, D, dr, lo, hi, W)
    assert k == -1
    assert np.abs(shrm.module_ik(L, l, nposes) - nlegs).max() <= 1e-14  # the loops: closed to rounding
    off = np.abs(nlegs - (legs + dr)).max()
    assert 0.0 < off <= 1e-3 * np.abs(dr).max()  # second order: the pose step, not a track to legs + dr
    # module 2 with leg 1 clipped to its lower limit: tracked to the clipped legs
    lo[1, 0], dr[1, 0] = legs[1, 0], -abs(dr[1, 0])
    k, sm, nlegs, nposes = _trial(K, L, l, legs, poses, D, dr, lo, hi, W)
    assert k == -1 and nlegs[1, 0] == lo[1, 0]
    assert np.array_equal(nlegs[1], legs[1] + np.maximum(dr[1], lo[1] - legs[1]))
    assert np.abs(shrm.module_ik(L[1], l[1], nposes[1]) - nlegs[1]).max() <= 1e-10
    # a poor predictor (three times the pose rates): its own legs overshoot the step by 2 dr, and
    # the correction back (2/3 of the predicted move) exceeds IK_CORRECTOR_RATIO = 0.5 of it
    lo[1, 0] = 0.0
    dr = rng.uniform(-1, 1, (4, 3)) * 3e-2 * L[:, None]
    assert _trial(K, L, l, legs, poses, D, dr, lo, hi, W)[0] == -1
    k, sm, _, _ = _trial(K, L, l, legs, poses, 3.0 * D, dr, lo, hi, W)
    assert k == 0 and sm == np.inf


def test_rotation_vector_against_scipy_including_near_pi(rng):
    v = rng.normal(size=(500, 3))
    ang = np.r_[rng.uniform(0, np.pi, 400), np.pi - 10.0 ** rng.uniform(-12, -2, 90), np.zeros(5), np.full(5, 1e-9)]
    v = v / np.linalg.norm(v, axis=1, keepdims=True) * ang[:, None]
    R = Rotation.from_rotvec(v).as_matrix()
    got = rotation_vector(R)
    ref = Rotation.from_matrix(R).as_rotvec()
    # at theta = pi, v and -v are the same rotation
    d = np.minimum(np.linalg.norm(got - ref, axis=1), np.linalg.norm(got + ref, axis=1))
    assert d.max() <= 1e-7
    assert np.abs(np.linalg.norm(got, axis=1) - ang).max() <= 1e-7


@pytest.mark.parametrize("engine", ENGINES)
def test_a_step_into_a_singularity_is_refused(engine):
    """With sing_tol above the modules' sigma_min every step is refused: status SINGULAR, with
    the module and the sigma_min the refused step would have given, below sing_tol."""
    arm, nominal, L, l = _paper(4)
    T, _ = _targets(arm, nominal, L, l, 3, seed=9)
    r = arm_ik(arm, T, start=nominal, sing_tol=10.0, engine=engine)
    assert np.all(r.status == SINGULAR)
    assert np.all((r.singular_module >= 0) & (r.singular_module < 4))
    assert np.all(r.refused_sigma_min < 10.0) and np.all(r.iterations == 0)
    assert np.array_equal(r.legs, np.broadcast_to(nominal, r.legs.shape))  # nothing was taken


@pytest.mark.parametrize("engine", ENGINES)
def test_a_target_out_of_reach_is_reported_not_reached(engine):
    """A point 100 m away with legs of at most 3 m: stopped at the stroke limits, the closest
    point found reported with its distance (which exact FK of the returned legs confirms)."""
    arm, nominal, L, l = _paper(4)
    if getattr(arm, "leg_bounds", None) is None:
        pytest.skip("needs Arm strokes")
    arm = shrm.Arm.alternating(arm.modules, strokes=np.stack([nominal * 0.8, nominal * 1.2], -1))
    r = arm_ik(arm, np.array([100.0, 0.0, 0.0]), start=nominal, engine=engine)
    assert r.status in (AT_LIMIT, UNREACHABLE) and r.status == AT_LIMIT and r.at_limit.any()
    E = _fk_end(arm, L, l, r.legs[None])[0]
    assert abs(np.linalg.norm(E[:3, 3] - [100.0, 0, 0]) - r.position_error) <= 1e-9
    assert r.position_error > 90


def test_bad_input_is_one_clear_error():
    arm, nominal, L, l = _paper(4)
    T, _ = _targets(arm, nominal, L, l, 1, seed=1)
    bad = T[0].copy()
    bad[0, 0] = 2.0
    cases = [
        (lambda: arm_ik(arm, bad, start=nominal), "not a rigid transform"),
        (lambda: arm_ik(arm, np.zeros((4, 5)), start=nominal), "position (..., 3) or a pose"),
        (lambda: arm_ik(arm, [np.nan, 0, 1], start=nominal), "target"),
        (lambda: arm_ik(arm, T[0], start=nominal[:3]), "start"),
        (lambda: arm_ik(arm, T[0], start=-nominal), "start"),
        (lambda: arm_ik(arm, T[0], start=nominal, weights=[1, 2]), "weights"),
        (lambda: arm_ik(arm, T[0], start=nominal, weights=[1, 1, 0, 1]), "weights"),
        (lambda: arm_ik(arm, T[0], start=nominal, tol_position=0), "tol_position"),
        (lambda: arm_ik(arm, T[0], start=nominal, max_iter=-1), "max_iter"),
        (lambda: arm_ik(arm, T[0], start=nominal, start_poses=np.zeros((4, 3)) + [1, 0, 0]), "start_poses"),
        (lambda: arm_ik("arm", T[0], start=nominal), "Arm"),
    ]
    for call, text in cases:
        with pytest.raises(ShrmError, match=None) as err:
            call()
        msg = str(err.value)
        assert "\n" not in msg and msg.startswith("arm_ik") and text in msg, msg


def test_the_hard_set_is_solved_and_every_failure_says_why():
    """Targets and random starts over the full strokes (a tenth of the legs within 0.1 % of a
    limit): nearly all solved; each failure's status agrees with its fields, and its reported
    distance is the exact FK distance of the legs it returns."""
    import sys

    sys.path.insert(0, str(EXAMPLES.parent / "benchmarks"))
    from ik_accuracy import NEAR_FRACTION, accuracy_arm, draw, exact_errors, working

    arm, L, l = accuracy_arm(4)
    rng = np.random.default_rng(11)
    N = 400
    tl, sl = draw(rng, arm, N, NEAR_FRACTION), draw(rng, arm, N, NEAR_FRACTION)
    (pt, okt), (ps, oks) = working(L, l, tl), working(L, l, sl)
    keep = okt & oks
    T = shrm.arm_fk_modules(arm, pt[keep]).platform2world[:, -1]
    r = arm_ik(arm, T, start=sl[keep], start_poses=ps[keep])
    dp, dr = exact_errors(arm, L, l, r.legs, T)
    assert r.ok.mean() >= 0.99, np.bincount(r.status)
    assert np.all(dp[r.ok] <= 1e-10) and np.all(dr[r.ok] <= 1e-9)
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    assert np.all((r.legs >= lo) & (r.legs <= hi))
    for k in np.flatnonzero(~r.ok):
        assert r.status[k] in (UNREACHABLE, AT_LIMIT, SINGULAR, shrm.arm.ik.MAX_ITER)
        assert abs(dp[k] - r.position_error[k]) <= 1e-9 and (dp[k] > 1e-10 or dr[k] > 1e-9)
        if r.status[k] == AT_LIMIT:
            assert r.at_limit[k].any()
        if r.status[k] == SINGULAR:
            assert r.singular_module[k] >= 0 and r.refused_sigma_min[k] < 1e-6
    assert r.restarted.any()  # the restart is what reaches some of them


def test_the_engines_agree_on_hard_targets_with_strokes():
    """Random starts and targets over the full strokes (limit avoidance, active set, restarts):
    the numpy reference and the compiled solver take the same steps."""
    if not numba_available():
        pytest.skip("numba (extra fast) is not installed")
    import sys

    sys.path.insert(0, str(EXAMPLES.parent / "benchmarks"))
    from ik_accuracy import NEAR_FRACTION, accuracy_arm, draw, working

    arm, L, l = accuracy_arm(4)
    rng = np.random.default_rng(12)
    tl, sl = draw(rng, arm, 12, NEAR_FRACTION), draw(rng, arm, 12, NEAR_FRACTION)
    (pt, okt), (ps, oks) = working(L, l, tl), working(L, l, sl)
    keep = okt & oks
    T = shrm.arm_fk_modules(arm, pt[keep]).platform2world[:, -1]
    a = arm_ik(arm, T, start=sl[keep], start_poses=ps[keep], engine="numpy")
    b = arm_ik(arm, T, start=sl[keep], start_poses=ps[keep], engine="numba")
    assert np.array_equal(a.status, b.status) and np.array_equal(a.restarted, b.restarted)
    assert np.abs(a.iterations - b.iterations).max() <= 1
    assert np.abs(a.legs - b.legs).max() <= 1e-8


def test_an_arm_without_strokes_restarts_near_its_nominal_legs():
    """The paper arm has no strokes: its restarts are Halton points of the box r (1 -/+
    IK_RESTART_SPAN) around the nominal legs r (not r itself, the default start), and they
    reach a pose target (near the nominal end point, rotated far from the nominal end) at which
    the solve from the nominal legs stops singular with numpy 2.4 (before the restarts had
    this box, the arm failed it)."""
    from scipy.spatial.transform import Rotation

    from shrm.arm.ik.solve import _restart_points
    from shrm.tolerances import IK_RESTART_SPAN, IK_RESTARTS

    sol = shrm.solve_arm(shrm.load_config(EXAMPLES / "paper.toml"))
    lo, hi = sol.arm.leg_bounds[..., 0], sol.arm.leg_bounds[..., 1]
    assert not np.isfinite(hi).any()
    pts = _restart_points(sol.arm, lo, hi)
    r = np.asarray(sol.legs)
    assert len(pts) == IK_RESTARTS
    for p in pts:
        assert np.all(np.abs(p / r - 1) <= IK_RESTART_SPAN + 1e-15) and np.max(np.abs(p / r - 1)) > 1e-3
    assert len({p.tobytes() for p in pts}) == IK_RESTARTS
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", [10.0, -5.0, 20.0], degrees=True).as_matrix()
    T[:3, 3] = [1.0, 0.2, 4.0]
    res = arm_ik(sol.arm, T, sol.legs, start_poses=sol.poses)
    assert res.ok, res.status
    if res.restarted:
        assert not arm_ik(sol.arm, T, sol.legs, start_poses=sol.poses, restart=False).ok


def test_the_one_call_route_gives_the_checking_routes_bits():
    """arm_ik's one-call route (solve._fast: float64 arrays, one compiled call) against the checking
    route (the same call with lists, which only that route takes): every field bit for bit, for
    pose and point targets, one start and one per target; and inputs the kernel's checks refuse
    go to the checking route, which names them."""
    if not numba_available():
        pytest.skip("numba (extra fast) is not installed")
    from shrm.arm.ik import solve

    arm, nominal, L, l = _paper(4)
    arm = shrm.Arm.alternating(arm.modules, legs=nominal)  # (a default start: its nominal legs)
    T, _ = _targets(arm, nominal, L, l, 12, seed=21)
    P = _working_poses(L, l, nominal[None])[0]
    starts = nominal * np.random.default_rng(4).uniform(0.97, 1.03, (12, 4, 3))  # one start per target
    start_poses = _working_poses(L, l, starts)
    points = T[:, :3, 3].copy()
    cases = ((T, {}), (points, {}), (T[3], {}), (T, {"start": starts, "start_poses": start_poses}),
             (T, {"start_poses": P}), (points, {"start": nominal, "start_poses": P}))
    for target, kw in cases:
        arm_ik(arm, target, engine="numba", **kw)  # (the first call keeps the working modes of the start)
        lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
        opts = (np.ones(4), 1.0, 1e-10, 1e-9, 100, 1e-6)
        fast = solve._fast(arm, solve._entry(arm, "numba"), target, kw.get("start"), kw.get("start_poses"), lo, hi,
                           opts, True, "start_poses" not in kw)
        assert fast is not None, (target.shape, list(kw))
        a = arm_ik(arm, target, engine="numba", **kw)
        b = arm_ik(arm, target.tolist(), engine="numba", **{k: v.tolist() for k, v in kw.items()})
        for field in ("legs", "poses", "end_pose", "position_error", "orientation_error", "iterations", "status",
                      "at_limit", "singular_module", "sigma_min", "refused_sigma_min", "restarted", "other_branch"):
            x, y = getattr(a, field), getattr(b, field)
            assert x.dtype == y.dtype and x.shape == y.shape, field
            assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), field
    bad = T.copy()
    bad[2, 0, 3] = np.nan
    with pytest.raises(ShrmError, match="target must be finite"):
        arm_ik(arm, bad, engine="numba")
    bad = T.copy()
    bad[1, :3, :3] *= 1.01
    with pytest.raises(ShrmError, match="not a rigid transform"):
        arm_ik(arm, bad, engine="numba")
    with pytest.raises(ShrmError, match="outside"):
        arm_ik(shrm.Arm.alternating(arm.modules, strokes=np.stack([nominal * 0.9, nominal * 1.1], -1), legs=nominal),
               T, start=nominal * 1.2, engine="numba")
    with pytest.raises(ShrmError, match="start_poses must be finite"):
        arm_ik(arm, T, start_poses=np.full((4, 3), np.nan), engine="numba")


@pytest.mark.parametrize("engine", ENGINES)
def test_an_empty_batch_gives_empty_results(engine):
    # no targets: empty fields of the batch shape (the start-pose lookup once indexed the first target)
    arm = shrm.Arm.from_config(shrm.load_config(EXAMPLES / "paper.toml"))
    for target, shape in ((np.empty((0, 4, 4)), (0,)), (np.empty((0, 3)), (0,)), (np.empty((2, 0, 4, 4)), (2, 0))):
        r = arm_ik(arm, target, engine=engine)
        assert r.legs.shape == shape + (4, 3) and r.status.shape == shape and r.end_pose.shape == shape + (4, 4)
