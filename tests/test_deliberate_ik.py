"""Checks of arm_ik that a deliberately planted bug got through before (docs/testing.md,
"Deliberate bugs"): the branch test of a Newton-tracked module, the iteration cap, the start
legs' strokes on the one-call route, the refused sigma_min, reflections as targets, the module
weights, the jump threshold.

The expectations come from the rules of docs/ik.md, computed here independently of the solver:
the pose rates from finite differences of the module's IK (shrm.module_ik), the weighted
minimum-norm step from finite differences of the modules' FK (shrm.module_fk_track,
shrm.arm_fk_modules), pose distances written out.  Pinned numbers: the strokes [0.6, 1.8] m are
examples/paper_limits.toml's; TRACK_MAX_STEP_DEFAULT = 0.2 and IK_CORRECTOR_RATIO = 0.5,
IK_CORRECTOR_FLOOR = 1e-9 are the rules of docs/ik.md (shrm.tolerances)."""
import numpy as np
import pytest

import shrm
from shrm.arm.ik import MAX_ITER, OK, SINGULAR, arm_ik
from shrm.arm.path import arm_path
from shrm.modules.ups_ps_rps.working_mode import continuation
from shrm.engine import numba_available
from shrm.errors import ShrmError

from conftest import EXAMPLES

ENGINES = ["numpy"] + (["numba"] if numba_available() else [])
needs_numba = pytest.mark.skipif(not numba_available(), reason="numba (extra fast) is not installed")
JUMP_MAX = 0.2  # Z/L and rad: a trial moving a module farther is refused (docs/ik.md, TRACK_MAX_STEP_DEFAULT)
CORRECTOR_RATIO, CORRECTOR_FLOOR = 0.5, 1e-9  # docs/ik.md: the correction's bound beside the predicted move


@pytest.fixture(scope="module")
def sol():
    """The paper arm with strokes [0.6, 1.8] m (examples/paper_limits.toml), solved at its legs."""
    return shrm.solve_arm(shrm.load_config(EXAMPLES / "paper_limits.toml"))


@pytest.fixture(scope="module")
def hard(sol):
    """Random starts and targets over the full strokes (seeded): start legs (M, 4, 3), their
    working modes, and targets (M, 4, 4) made by exact FK of random legs on their working modes."""
    lo, hi = sol.arm.leg_bounds[..., 0], sol.arm.leg_bounds[..., 1]
    rng = np.random.default_rng(0)
    N = 200

    def working(legs):
        p, info = continuation(np.broadcast_to(_key(sol, "L"), (N, 4)), np.broadcast_to(_key(sol, "l"), (N, 4)), legs,
                               on_failure="flag")
        return p, ~info["failed"].any(-1)

    pt, okt = working(rng.uniform(lo, hi, (N,) + lo.shape))
    sl = rng.uniform(lo, hi, (N,) + lo.shape)
    ps, oks = working(sl)
    keep = okt & oks
    T = shrm.arm_fk_modules(sol.arm, pt[keep]).platform2world[:, -1]
    return sl[keep], ps[keep], T


def _gap(a):
    return np.abs((a + np.pi) % (2 * np.pi) - np.pi)


def _distance(a, b, L):
    """Pose distance (Z/L and rad, docs/ik.md): max(|dZ| / L, wrapped |d beta|, wrapped |d lambda|)."""
    return np.maximum(np.abs(a[..., 0] - b[..., 0]) / L, np.maximum(_gap(a[..., 1] - b[..., 1]),
                                                                    _gap(a[..., 2] - b[..., 2])))


def _pose_rates(L, l, poses, h=1e-6):
    """d pose / d legs (..., 3, 3) at poses (..., 3): the inverse of d legs / d pose, by central
    differences of shrm.module_ik."""
    J = np.empty(poses.shape + (3,))
    for c in range(3):
        e = np.zeros(3)
        e[c] = h
        up, down = np.asarray(shrm.module_ik(L, l, poses + e)), np.asarray(shrm.module_ik(L, l, poses - e))
        J[..., c] = (up - down) / (2 * h)
    return np.linalg.inv(J)


# --------------------------------------------------------------------------- one step's rules
def _steps(sol, hard, engine, n_steps, count=None):
    """(before, after) ArmIK pairs of single iterations (max_iter=1, no restart) chained from the
    hard starts: the solver's state is its legs and poses, so step i is the solve's i-th iterate."""
    legs, poses, T = (x[:count] for x in hard)
    prev = arm_ik(sol.arm, T, start=legs, start_poses=poses, max_iter=0, restart=False, engine=engine)
    for _ in range(n_steps):
        r = arm_ik(sol.arm, T, start=prev.legs, start_poses=prev.poses, max_iter=1, restart=False, engine=engine)
        yield prev, r
        prev = r


@pytest.mark.parametrize("engine", ENGINES)
def test_no_step_moves_a_module_farther_than_the_jump_threshold(sol, hard, engine):
    """docs/ik.md, line search: a trial that moves a module more than TRACK_MAX_STEP_DEFAULT (Z/L and
    rad) from its pose is refused.  So every accepted iteration moves each module at most that far."""
    for prev, r in _steps(sol, hard, engine, 6):
        moved = r.iterations == 1
        d = _distance(r.poses, prev.poses, _key(sol, "L"))
        assert moved.any() and d[moved].max() <= JUMP_MAX, np.sort(d[moved].max(-1))[-3:]


@pytest.mark.parametrize("engine", ENGINES)
def test_a_newton_tracked_module_stays_near_its_prediction(sol, hard, engine):
    """docs/ik.md, line search: a module with a leg held at a stroke limit is tracked by Newton from
    the first-order prediction p + (d pose / d legs)(legs' - legs) of its pose; the trial is refused
    when Newton's correction exceeds IK_CORRECTOR_RATIO times the predicted move plus
    IK_CORRECTOR_FLOOR (the branch test).  Checked on every accepted iteration, the pose rates
    from finite differences of the module's IK."""
    lo, hi = sol.arm.leg_bounds[..., 0], sol.arm.leg_bounds[..., 1]
    checked = 0
    for prev, r in _steps(sol, hard, engine, 12 if engine == "numba" else 6):
        pred = prev.poses + np.einsum("tkij,tkj->tki", _pose_rates(_key(sol, "L"), _key(sol, "l"), prev.poses), r.legs - prev.legs)
        held = ((r.legs <= lo) | (r.legs >= hi)).any(-1) & (r.iterations == 1)[:, None]
        corr, move = _distance(r.poses, pred, _key(sol, "L")), _distance(pred, prev.poses, _key(sol, "L"))
        # (1e-9 beyond the floor: the finite-difference pose rates)
        over = held & (corr > CORRECTOR_RATIO * move + CORRECTOR_FLOOR + 1e-9)
        assert not over.any(), [(t, k, corr[t, k], move[t, k]) for t, k in np.argwhere(over)]
        checked += held.sum()
    assert checked >= 10  # (the batch does hold legs at their limits)


# --------------------------------------------------------------------------- the iteration cap
@needs_numba
@pytest.mark.parametrize("max_iter", [0, 1, 2, 3])
def test_both_engines_take_max_iter_steps_at_the_cap(sol, max_iter):
    """Targets 10-20 % of the legs away need more steps than max_iter: both engines stop MAX_ITER
    after exactly max_iter accepted steps, at the same legs; by the one-call route (float64
    arrays) and the checking route (lists)."""
    rng = np.random.default_rng(3)
    legs = sol.legs * rng.uniform(1.1, 1.2, (4,) + sol.legs.shape)
    poses = continuation(np.broadcast_to(_key(sol, "L"), (4, 4)), np.broadcast_to(_key(sol, "l"), (4, 4)), legs)[0]
    T = shrm.arm_fk_modules(sol.arm, poses).platform2world[:, -1]
    opts = dict(start=sol.legs, start_poses=sol.poses, max_iter=max_iter, restart=False)
    a = arm_ik(sol.arm, T, engine="numpy", **opts)
    assert np.all(a.status == MAX_ITER) and np.all(a.iterations == max_iter)
    for target in (T, T.tolist()):
        b = arm_ik(sol.arm, target, engine="numba", **opts)
        assert np.array_equal(b.status, a.status) and np.array_equal(b.iterations, a.iterations), b.iterations
        assert np.abs(b.legs - a.legs).max() <= 1e-9


# --------------------------------------------------------------------------- input checks of every route
@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("where", [(1, 2, 1e-3), (3, 0, -1e-3)])
def test_start_legs_outside_the_strokes_are_refused_by_every_route(sol, engine, where):
    """A start leg 1 mm beyond its stroke is bad input on the one-call route (float64 arrays,
    start poses given: the working modes of those legs, so that nothing else is wrong with the
    start) as on the checking route (lists): one clear error naming the stroke."""
    k, j, out = where
    lo, hi = sol.arm.leg_bounds[..., 0], sol.arm.leg_bounds[..., 1]
    start = sol.legs.copy()
    start[k, j] = (hi if out > 0 else lo)[k, j] + out
    poses = continuation(_key(sol, "L"), _key(sol, "l"), start)[0]
    T = np.array(sol.frames.platform2world[-1])
    for s, t in ((start, T), (start.tolist(), T.tolist()), (start, T[:3, 3].copy())):
        with pytest.raises(ShrmError, match="outside its stroke") as err:
            arm_ik(sol.arm, t, s, start_poses=poses, engine=engine)
        assert "\n" not in str(err.value)


def _reflected(sol):
    """The arm's end pose with its rotation mirrored: R diag(1, 1, -1), orthonormal with det -1."""
    T = np.array(sol.frames.platform2world[-1])
    T[:3, :3] = T[:3, :3] @ np.diag([1.0, 1.0, -1.0])
    assert abs(np.linalg.det(T[:3, :3]) + 1) < 1e-12 and np.allclose(T[:3, :3].T @ T[:3, :3], np.eye(3))
    return T


@pytest.mark.parametrize("engine", ENGINES)
def test_a_reflection_is_not_a_target_rotation(sol, engine):
    """A rotation part with det -1 is not a rigid transform: refused by arm_ik on every route
    (one target, a batch, a list) and by arm_path's own check of its targets, with one clear line."""
    T = _reflected(sol)
    good = np.array(sol.frames.platform2world[-1])
    for target in (T, np.stack([good, T]), T.tolist()):
        with pytest.raises(ShrmError, match="rigid transform") as err:
            arm_ik(sol.arm, target, sol.legs, start_poses=np.array(sol.poses), engine=engine)
        assert "\n" not in str(err.value)
    with pytest.raises(ShrmError, match=r"^arm_path: .*rotation matrix \(orthonormal, det \+1\)"):
        arm_path(sol.arm, np.stack([good, T]), engine=engine)  # (refused before any sample is solved)


# --------------------------------------------------------------------------- the refused sigma_min
@needs_numba
def test_the_refused_sigma_min_is_the_smallest_the_line_search_met(sol, hard):
    """With sing_tol above every sigma_min, every trial of the first step is refused (SINGULAR, no
    step taken) and the result reports the worst refused trial: the smallest sigma_min met.  The
    halvings reach alpha = 2**-29, a trial at the start pose to rounding, so that value is at most
    the module's sigma_min at the start (which the result reports); and the engines agree on it."""
    legs, poses, T = (x[:16] for x in hard)
    out = [arm_ik(sol.arm, T, start=legs, start_poses=poses, sing_tol=10.0, restart=False, engine=e)
           for e in ("numpy", "numba")]
    for r in out:
        assert np.all(r.status == SINGULAR) and np.all(r.iterations == 0)
        k = r.singular_module
        start_sigma = r.sigma_min[np.arange(len(k)), k]
        assert np.all(r.refused_sigma_min <= start_sigma * (1 + 1e-6)), r.refused_sigma_min / start_sigma
    assert np.array_equal(out[0].singular_module, out[1].singular_module)
    np.testing.assert_allclose(out[0].refused_sigma_min, out[1].refused_sigma_min, rtol=1e-9)


# --------------------------------------------------------------------------- the module weights
def _end_position_columns(sol, h=1e-6):
    """d o_n / d legs (3, 12) at the arm's legs: central differences of exact FK, each module
    tracked to the perturbed legs from its pose (shrm.module_fk_track, shrm.arm_fk_modules)."""
    C = np.empty((3, sol.legs.size))
    for c in range(sol.legs.size):
        e = np.zeros(sol.legs.size)
        e[c] = h
        ends = []
        for s in (1, -1):
            legs = sol.legs + s * e.reshape(sol.legs.shape)
            p = shrm.module_fk_track(_key(sol, "L"), _key(sol, "l"), legs, sol.poses, engine="numpy").poses
            ends.append(shrm.arm_fk_modules(sol.arm, p).platform2world[-1, :3, 3])
        C[:, c] = (ends[0] - ends[1]) / (2 * h)
    return C


@pytest.mark.parametrize("engine", ENGINES)
def test_a_weighted_solve_takes_the_weighted_minimum_norm_step(sol, engine):
    """A point 10 um from the arm's end: the solution is, to first order in that distance, the
    minimum of sum_k w_k |dr_k|**2 subject to C dr = d (docs/ik.md, step 3), dr = W^-1 C^T
    (C W^-1 C^T)^-1 d, C from finite differences of exact FK.  A heavy module moves less."""
    C = _end_position_columns(sol)
    d = np.array([4e-6, -7e-6, 5e-6])  # m
    target = np.array(sol.frames.platform2world[-1, :3, 3]) + d
    for w in ([30.0, 1.0, 1.0, 0.1], [1.0, 5.0, 0.2, 1.0]):
        Wi = np.repeat(1.0 / np.asarray(w), 3)
        expect = Wi * (C.T @ np.linalg.solve((C * Wi) @ C.T, d))
        r = arm_ik(sol.arm, target, sol.legs, start_poses=np.array(sol.poses), weights=w, restart=False,
                   engine=engine)
        assert r.status == OK
        got = (r.legs - sol.legs).ravel()
        assert np.abs(got - expect).max() <= 1e-3 * np.abs(expect).max(), (got, expect)
        unweighted = C.T @ np.linalg.solve(C @ C.T, d)
        assert np.abs(unweighted - expect).max() > 0.2 * np.abs(expect).max()  # (the weights matter here)


def _key(sol, key):
    """The 2-UPS/PS+RPS parameter ``key`` ("L" or "l", m) of each module of a solved arm, (n,)."""
    return np.array([m.params[key] for m in sol.config.modules])
