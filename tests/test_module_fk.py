"""All-modes module FK (issue 2 acceptance): round trips, an independent solver, symmetry, degenerate data."""
import numpy as np
import pytest

from conftest import random_modules
from independent_fk import sweep_modes
from shrm import NoRealModeError, module_fk_all, module_fk_track, module_ik
from shrm.engine import numba_available
from shrm.errors import ShrmError
from shrm.modules.ups_ps_rps.fk_all import module_modes
from shrm.modules.ups_ps_rps.ik import leg_jacobian
from shrm.tolerances import TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT, TRACK_TOL_DEFAULT

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))]


def _wrapdist(a, b, L):
    d = np.abs(np.pi - np.mod(np.pi - (a[..., 1:] - b[..., 1:]), 2 * np.pi)).max(-1)
    return np.maximum(np.abs(a[..., 0] - b[..., 0]) / L, d)


def _sigma_min(L, l, p):
    J = leg_jacobian(L, l, p) * np.stack([np.ones_like(L), 1 / L, 1 / L], -1)[..., None, :]
    return np.linalg.svd(J, compute_uv=False)[..., -1]


def test_round_trip_1000_random_poses(rng):
    N = 1000
    L, l, p = random_modules(rng, N)
    smin = _sigma_min(L, l, p)
    keep = smin >= 1e-6
    print(f"\nround trip: {N} poses, {int((~keep).sum())} left out within 1e-6 of a singularity")
    L, l, p = L[keep], l[keep], p[keep]
    legs = module_ik(L, l, p)
    res = module_fk_all(L, l, legs)
    assert res.roots.shape == (len(L), 24) and res.poses.shape == (len(L), 24, 3)
    d = np.where(res.valid, _wrapdist(res.poses, p[:, None, :], L[:, None]), np.inf).min(-1)
    assert np.all(d <= 1e-9), f"generating pose missed: worst {d.max():.3g}"
    assert np.all(res.residual[res.valid] <= 1e-10)
    assert np.all(np.isnan(res.poses[~res.valid]))
    counts = res.valid.sum(-1)
    print("real modes per module:", dict(zip(*np.unique(counts, return_counts=True))))


def test_mode_count_matches_independent_sweep(rng):
    # the same 1000-pose distribution as the round trip; each module must give the same mode set
    L, l, p = random_modules(rng, 1000)
    legs = module_ik(L, l, p)
    res = module_fk_all(L, l, legs)
    mism = []
    for k in range(len(L)):
        ours, _ = res.modes(k)
        ref = sweep_modes(L[k], l[k], legs[k])
        if len(ours) != len(ref) or not np.all(_wrapdist(ours, ref, L[k]) < 1e-7):
            mism.append((k, len(ours), len(ref)))
    assert not mism, f"mode sets differ (module, ours, sweep): {mism}"


def test_mirror_symmetry(rng):
    L, l, p = random_modules(rng, 300)
    legs = module_ik(L, l, p)
    res = module_fk_all(L, l, legs)
    for k in range(len(L)):
        m, _ = res.modes(k)
        mirrored = -m
        for q in mirrored:
            assert np.min(_wrapdist(m, q[None, :], L[k])) < 1e-9
    # roots come in +/- pairs
    r = np.sort_complex(res.roots[0])
    np.testing.assert_allclose(np.sort_complex(-res.roots[0]), r, atol=1e-9)


@pytest.mark.parametrize("L,l,legs", [
    (1.0, 0.8, [1.2, 1.2, 1.2]),     # home pose, all legs equal
    (1.0, 0.8, [1.1, 1.3, 1.1]),     # r1 = r3
    (1.1, 0.9, [1.25, 1.25, 1.25]),
    (0.5, 0.5, [0.3, 0.9, 0.3]),      # L = l, r1 = r3
])
def test_r1_equals_r3(L, l, legs):
    roots, modes, resid = module_modes(L, l, legs)
    assert np.all(resid <= 1e-10)
    ref = sweep_modes(L, l, legs)
    # the sweep cannot see the lambda = 0 family's tangential roots reliably; every sweep mode must be ours
    for q in ref:
        assert np.min(_wrapdist(modes, q[None, :], L)) < 1e-7
    # lambda -> -lambda symmetry when r1 = r3
    for q in modes:
        assert np.min(_wrapdist(modes, (q * [1, 1, -1])[None, :], L)) < 1e-9
    # the home pose is among the modes when all legs are equal
    if legs[0] == legs[1] == legs[2]:
        Zh = np.sqrt(legs[0] ** 2 - (L - l) ** 2)
        assert np.min(_wrapdist(modes, np.array([[Zh, 0, 0]]), L)) < 1e-12


def test_special_poses():
    L, l = 1.0, 0.7
    cases = [
        [0.8, np.arctan2(2 * 0.8, L), 0.4],   # 2 Z cos(beta) - L sin(beta) = 0
        [1e-3, 0.3, -0.2],                    # Z near 0
        [0.0, 0.3, -0.2],                     # Z = 0
        [0.9, np.deg2rad(120), 0.3],           # |beta| > 90 deg
        [0.9, 0.2, np.deg2rad(-135)],          # |lambda| > 90 deg
        [0.9, np.deg2rad(170), np.deg2rad(175)],
    ]
    for p in cases:
        p = np.array(p)
        legs = module_ik(L, l, p)
        _, modes, resid = module_modes(L, l, legs)
        assert np.min(_wrapdist(modes, p[None, :], L)) < 1e-9, p
        assert np.all(resid <= 1e-10)


def test_no_real_mode_is_a_clear_error():
    with pytest.raises(NoRealModeError, match="module 3"):
        module_modes(1.0, 0.8, [0.1, 3.0, 0.1], where="module 3")
    with pytest.raises(ShrmError, match="positive"):
        module_fk_all(1.0, 0.8, [1.0, -1.0, 1.0])
    with pytest.raises(ShrmError, match="finite"):
        module_fk_all(1.0, np.nan, [1.0, 1.0, 1.0])
    with pytest.raises(ShrmError, match="shape"):
        module_fk_all(1.0, 0.8, [1.0, 1.0])


def test_batch_equals_loop(rng):
    L, l, p = random_modules(rng, 24)
    legs = module_ik(L, l, p)
    batch = module_fk_all(L.reshape(4, 6), l.reshape(4, 6), legs.reshape(4, 6, 3))
    for k in range(24):
        single = module_fk_all(L[k], l[k], legs[k])
        i, j = divmod(k, 6)
        np.testing.assert_allclose(batch.roots[i, j], single.roots, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(batch.valid[i, j], single.valid)
        np.testing.assert_allclose(batch.poses[i, j], single.poses, rtol=0, atol=1e-12)


def test_tracking(rng):
    L, l, p = random_modules(rng, 500, 60, 60, (0.5, 1.5))
    legs = module_ik(L, l, p)
    start = p + rng.normal(scale=[0.01, 0.01, 0.01], size=p.shape) * np.stack([L, np.ones_like(L), np.ones_like(L)], -1)
    tr = module_fk_track(L, l, legs, start)
    assert tr.poses.shape == (500, 3)
    good = tr.converged
    assert good.mean() > 0.95
    assert np.all(tr.residual[good] <= 1e-10)
    # away from singularities (where two branches come close) the start's branch is kept
    regular = good & (_sigma_min(L, l, p) > 0.05)
    assert regular.sum() > 300
    np.testing.assert_allclose(tr.poses[regular], p[regular], atol=1e-9)


@pytest.mark.parametrize("engine", ENGINES)
def test_tracking_jump_to_another_mode_is_flagged(engine):
    # a start 0.11 (Z/L and rad) from assembly mode A, from which Newton converges onto
    # another mode B, 0.39 from the start: a solution (tiny residual, regular Jacobian) on the
    # wrong branch, which only the max_step test can flag
    L, l, legs = 1.73, 1.22, np.array([1.24, 2.634, 1.206])
    start = np.array([-1.35, -1.0, -0.001])
    modes, _ = module_fk_all(L, l, legs, engine=engine).modes()
    from_start = _wrapdist(modes, start, L)
    a = from_start.argmin()
    # the start is on A's branch: within max_step of A, and 3 times closer to A than to any other mode
    assert from_start[a] < TRACK_MAX_STEP_DEFAULT and 3 * from_start[a] < np.sort(from_start)[1]
    tr = module_fk_track(L, l, legs, start, engine=engine)
    to_reached = _wrapdist(modes, tr.poses, L)
    b = to_reached.argmin()
    assert to_reached[b] < 1e-9 and b != a  # Newton converged, onto another assembly mode
    assert _wrapdist(tr.poses, start, L) > TRACK_MAX_STEP_DEFAULT
    assert tr.residual <= TRACK_TOL_DEFAULT and tr.sigma_min >= TRACK_SING_TOL_DEFAULT
    assert not tr.converged
    # the flag is max_step's: without it the same pose counts as converged
    free = module_fk_track(L, l, legs, start, engine=engine, max_step=np.inf)
    np.testing.assert_array_equal(free.poses, tr.poses)
    assert free.converged


def test_double_root_at_a_singular_pose():
    # a pose where det of the leg Jacobian vanishes (found by bracketing det along Z): two
    # assembly modes merge, the polynomial has a double root there, and shrm reports it once
    from scipy.optimize import brentq

    L, l, b, lam = 1.0, 0.8, 0.3, 0.4
    det = lambda Z: np.linalg.det(leg_jacobian(L, l, np.array([Z, b, lam])))
    Z0 = brentq(det, 0.3, 0.7, xtol=1e-15)
    p = np.array([Z0, b, lam])
    legs = module_ik(L, l, p)
    res = module_fk_all(L, l, legs)
    near = np.abs(res.roots - Z0) < 1e-5
    assert near.sum() == 2  # double root
    modes, resid = res.modes()
    d = _wrapdist(modes, p[None, :], L)
    assert d.min() < 1e-7 and np.sort(d)[1] > 1e-3  # found, and only once
    assert np.all(resid <= 1e-10)
