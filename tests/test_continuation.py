"""The one predictor-corrector continuation (shrm.numerics.continuation): each rule trips, the
batch equals per-module calls bit for bit, grid points are hit exactly."""
import numpy as np
import pytest

from shrm import module_ik
from shrm.modules.ups_ps_rps.working_mode import continuation, follow_leg_path, home_pose
from shrm.errors import SingularityError
from shrm.numerics.continuation import continuation as path_continuation
from shrm.tolerances import CONTINUATION_MAX_HALVINGS_DEFAULT, CONTINUATION_RESIDUAL_FLOOR

#: legs (L = 1, l = 0.8) whose straight path from home folds at 73 % (tests/test_working_mode.py)
FOLD = (1.0, 0.8, [1.6599155144732247, 0.5455190114937067, 1.5604476434834353])


def _bits(a):
    return np.ascontiguousarray(a).view(np.uint8)


# -- a toy model: legs = pose (d = 1), so the corrector sees the path fraction tried --------------

def toy(r0=0.0, r1=1.0, m=1, *, det=None, sigma=None, jump_at=None, residual=None, log=None, **kw):
    """Continue m identity modules (legs = pose, distance |dx| / 4) from r0 to r1; the optional
    functions of the pose x replace det, sigma_min, add a jump of 2 beyond ``jump_at``, or set
    the residual."""
    def corrector(k, legs, x):
        if log is not None:
            log.append(legs[:, 0].copy())
        out = legs.copy()
        if jump_at is not None:
            out = out + 2.0 * (legs > jump_at)
        res = np.zeros(len(k)) if residual is None else residual(legs[:, 0])
        return out, res

    def regularity(k, x):
        s = np.ones(len(k)) if sigma is None else sigma(x[:, 0])
        d = np.ones(len(k)) if det is None else det(x[:, 0])
        return s, d

    start = np.full((m, 1), r0)
    return path_continuation(start, start, np.full((m, 1), r1), jacobian=lambda k, x: np.ones((len(k), 1, 1)),
                             corrector=corrector, regularity=regularity,
                             distance=lambda k, a, b: 0.25 * np.abs(a - b)[:, 0], **kw)


def test_regular_toy_path_takes_n_steps():
    r = toy(n_steps=8)
    assert r.steps.tolist() == [8] and r.poses[0, 0] == 1.0 and r.sigma_min[0] == 1.0


def test_det_sign_change_is_caught():
    # sigma_min stays 1: only the sign of det says that x = 0.5 was crossed
    with pytest.raises(SingularityError, match="module 1: .* singularity") as e:
        toy(det=lambda x: 0.5 - x, n_steps=8)
    assert 0.5 - 1e-8 < e.value.fraction < 0.5  # the steps shrink towards x = 0.5
    toy(det=lambda x: 1.5 - x, n_steps=8)  # no crossing: no error


def test_sigma_min_rule_trips():
    with pytest.raises(SingularityError) as e:
        toy(sigma=lambda x: np.maximum(0.5 - x, 0.0), sing_tol=1e-3, n_steps=8)  # a fold at x = 0.5
    assert 0.499 - 1e-8 < e.value.fraction <= 0.499 and e.value.sigma_min == pytest.approx(1e-3)
    r = toy(sigma=lambda x: np.abs(x - 0.5) + 0.01, sing_tol=1e-3, n_steps=8)
    assert r.sigma_min[0] == pytest.approx(0.01)  # the smallest value met along the path


def test_jump_rule_trips():
    with pytest.raises(SingularityError) as e:
        toy(jump_at=0.3, n_steps=8)
    assert 0.3 - 1e-8 < e.value.fraction <= 0.3


def test_residual_rule_and_its_floor():
    with pytest.raises(SingularityError) as e:
        toy(residual=lambda s: np.where(s > 0.6, 1.0, 0.0), n_steps=8)
    assert 0.6 - 1e-8 < e.value.fraction <= 0.6
    toy(residual=lambda s: np.full(s.shape, 5e-11), tol=1e-10)
    with pytest.raises(SingularityError):
        toy(residual=lambda s: np.full(s.shape, 5e-11), tol=1e-11)
    toy(residual=lambda s: np.full(s.shape, 0.5 * CONTINUATION_RESIDUAL_FLOOR), tol=0.0)


def test_halving_and_doubling():
    # the corrector fails on the first try of a fraction in (0.4, 0.6]: the step halves there,
    # doubles back to 1 / n_steps after the accepted step, and the last step ends on s = 1
    log, tried = [], set()

    def residual(s):
        out = np.where((s > 0.4) & (s <= 0.6) & ~np.isin(s, list(tried)), 1.0, 0.0)
        tried.update(s.tolist())
        return out

    r = toy(residual=residual, n_steps=4, log=log)
    assert np.concatenate(log).tolist() == [0.25, 0.5, 0.375, 0.625, 0.875, 1.0]
    assert r.steps.tolist() == [5]


def test_halving_limit_and_min_step():
    log = []
    with pytest.raises(SingularityError, match="choose another start"):
        toy(residual=lambda s: np.ones(s.shape), log=log)
    assert len(log) == CONTINUATION_MAX_HALVINGS_DEFAULT + 1  # the first try, then every halving
    log = []
    with pytest.raises(SingularityError):
        toy(residual=lambda s: np.ones(s.shape), n_steps=2 * 10**9, log=log)  # ds below the minimum step
    assert len(log) == 1


def test_grid_points_are_hit_exactly():
    grid = np.linspace(0.0, 1.0, 11)  # not binary fractions
    r = toy(r0=0.2, r1=1.7, m=3, grid=grid, n_steps=7)
    want = 0.2 + grid * (1.7 - 0.2)
    assert r.grid_poses.shape == (11, 3, 1)
    assert np.array_equal(_bits(r.grid_poses[:, :, 0]), _bits(np.repeat(want[:, None], 3, 1)))
    assert np.array_equal(_bits(r.grid_poses[-1]), _bits(r.poses))
    # a grid without s = 0 and s = 1, whose second point is not s + (g - s): 0.15 + (0.41 - 0.15)
    # is not 0.41 in floating point
    assert 0.15 + (0.41 - 0.15) != 0.41
    r = toy(grid=[0.15, 0.41], n_steps=1)
    assert r.grid_poses[:, 0, 0].tolist() == [0.15, 0.41] and r.poses[0, 0] == 1.0


def test_bad_grid_and_steps():
    from shrm.errors import ShrmError

    for grid in ([0.5, 0.2], [0.0, 1.5], [[0.5]]):
        with pytest.raises(ShrmError, match="grid"):
            toy(grid=grid)
    with pytest.raises(ShrmError, match="n_steps"):
        toy(n_steps=0)


# -- the module: the working mode's continuation --------------------------------------------------

def _regular_legs(rng, n):
    """Legs of n modules at poses near home (Z in [0.8, 1.5] L, |beta|, |lambda| <= 25 deg)."""
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.6, 1.0, n)
    P = np.stack([L * rng.uniform(0.8, 1.5, n), *np.deg2rad(rng.uniform(-25, 25, (2, n)))], -1)
    return L, l, module_ik(L, l, P)


def test_batch_equals_per_module_calls_bit_for_bit(rng):
    L, l, legs = _regular_legs(rng, 40)
    one = [continuation(L[k], l[k], legs[k]) for k in range(40)]
    poses, info = continuation(L, l, legs)
    assert np.array_equal(_bits(poses), _bits(np.array([p for p, _ in one])))
    assert np.array_equal(_bits(info["sigma_min"]), _bits(np.array([i["sigma_min"] for _, i in one])))
    assert info["steps"].tolist() == [i["steps"] for _, i in one]
    assert all(type(i["sigma_min"]) is float and type(i["steps"]) is int for _, i in one)  # JSON types
    # broadcasting: one module size for every leg set, and a 2-D batch
    p2, i2 = continuation(L[0], l[0], (legs[0] * np.array([1.0, 1.01, 0.99, 1.02])[:, None]).reshape(2, 2, 3))
    assert p2.shape == (2, 2, 3) and i2["steps"].shape == (2, 2)
    assert np.array_equal(_bits(p2[0, 0]), _bits(one[0][0]))


def test_fold_raises_naming_the_module(rng):
    L, l, legs = _regular_legs(rng, 3)
    L[1], l[1], legs[1] = FOLD[0], FOLD[1], FOLD[2]
    with pytest.raises(SingularityError, match="module 2: the path from the home pose .* 'mode' or 'pose_hint'") as e:
        continuation(L, l, legs)
    with pytest.raises(SingularityError) as e1:
        continuation(*FOLD, where="module 2")
    assert (e.value.fraction, e.value.sigma_min, str(e.value)) == (e1.value.fraction, e1.value.sigma_min, str(e1.value))
    assert 0.5 < e.value.fraction < 0.9
    # without the sigma_min rule the fold is still caught (the corrector or the det sign)
    with pytest.raises(SingularityError, match="module 2"):
        continuation(L, l, legs, sing_tol=0.0)


def test_module_grid_points(rng):
    L, l, legs = _regular_legs(rng, 5)
    x0, r0 = home_pose(L, l, legs)
    grid = np.linspace(0.0, 1.0, 9)
    r = follow_leg_path(L, l, x0, r0, legs, grid=grid)
    path = r0[None] + grid[:, None, None] * (legs - r0)[None]
    assert np.abs(module_ik(L, l, r.grid_poses) - path).max() <= 1e-10
    assert np.array_equal(_bits(r.grid_poses[0]), _bits(x0))
    assert np.array_equal(_bits(r.grid_poses[-1]), _bits(r.poses))
    np.testing.assert_allclose(r.poses, continuation(L, l, legs)[0], atol=1e-9)
