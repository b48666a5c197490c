"""Tracking FK (module_fk_track): the ``converged`` flag is False on non-convergence, at a
singularity and on a branch jump, on both engines."""
import numpy as np
import pytest

from conftest import random_modules
from shrm.engine import numba_available
from shrm import module_fk_all, module_fk_track, module_ik
from shrm.numerics.angles import _wrap
from shrm.modules.ups_ps_rps.ik import leg_jacobian

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))]


def _dist(a, b, L):
    return np.maximum(np.abs(a[..., 0] - b[..., 0]) / L, np.abs(_wrap(a[..., 1:] - b[..., 1:])).max(-1))


def _singular_pose(L=1.0, l=0.8, beta=0.3, lam=0.2):
    """A pose where det of the leg Jacobian changes sign along Z (bisection on Z)."""
    det = lambda Z: np.linalg.det(leg_jacobian(L, l, np.array([Z, beta, lam])))
    Zs = np.linspace(0.02, 2.0, 400)
    d = np.array([det(z) for z in Zs])
    i = np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]
    a, b = Zs[i], Zs[i + 1]
    for _ in range(80):
        m = 0.5 * (a + b)
        if np.sign(det(m)) == np.sign(det(a)):
            a = m
        else:
            b = m
    return np.array([0.5 * (a + b), beta, lam])


@pytest.mark.parametrize("engine", ENGINES)
def test_regular_tracking_converges_to_the_start_branch(rng, engine):
    L, l, p = random_modules(rng, 400, 60, 60, (0.5, 1.5))
    legs = module_ik(L, l, p)
    start = p + rng.normal(scale=1e-3, size=p.shape)
    tr = module_fk_track(L, l, legs, start, engine=engine)
    J = leg_jacobian(L, l, p) * np.stack([np.ones_like(L), 1 / L, 1 / L], -1)[..., None, :]
    regular = np.linalg.svd(J, compute_uv=False)[:, -1] > 0.05
    assert regular.sum() > 250
    assert np.all(tr.converged[regular])
    np.testing.assert_allclose(tr.poses[regular], p[regular], atol=1e-9)
    # invariants of the flag
    c = tr.converged
    assert np.all(tr.residual[c] <= 1e-10) and np.all(tr.sigma_min[c] >= 1e-8)
    assert np.all(_dist(tr.poses[c], start[c], L[c]) <= 0.2)


@pytest.mark.parametrize("engine", ENGINES)
def test_no_solution_is_flagged(engine):
    tr = module_fk_track(1.0, 0.8, [0.1, 3.0, 0.1], [1.0, 0.0, 0.0], engine=engine)
    assert not tr.converged
    assert tr.residual > 1e-10


@pytest.mark.parametrize("engine", ENGINES)
def test_non_finite_start_is_flagged(engine):
    tr = module_fk_track(1.0, 0.8, [1.2, 1.2, 1.2], [np.nan, 0.0, 0.0], engine=engine)
    assert not tr.converged


@pytest.mark.parametrize("engine", ENGINES)
def test_too_few_iterations_is_flagged(engine):
    p = np.array([1.0, 0.3, -0.2])
    legs = module_ik(1.0, 0.8, p)
    tr = module_fk_track(1.0, 0.8, legs, p + [0.05, 0.05, 0.05], max_iter=1, engine=engine)
    assert not tr.converged and tr.residual > 1e-10
    tr = module_fk_track(1.0, 0.8, legs, p + [0.05, 0.05, 0.05], engine=engine)
    assert tr.converged


@pytest.mark.parametrize("engine", ENGINES)
def test_singular_pose_is_flagged(engine):
    ps = _singular_pose()
    legs = module_ik(1.0, 0.8, ps)
    tr = module_fk_track(1.0, 0.8, legs, ps, engine=engine)
    assert tr.residual <= 1e-10          # Newton stays on the solution...
    assert tr.sigma_min < 1e-8           # ...which is singular,
    assert not tr.converged              # so it is not reported as a regular track


@pytest.mark.parametrize("engine", ENGINES)
def test_branch_jump_is_flagged(rng, engine):
    # start far from every mode: whatever Newton reaches lies beyond max_step and is flagged
    L, l, p = random_modules(rng, 200, 40, 40, (0.6, 1.5))
    legs = module_ik(L, l, p)
    start = p + np.array([0.0, 0.6, -0.6])
    tr = module_fk_track(L, l, legs, start, max_step=0.2, engine=engine)
    modes = module_fk_all(L, l, legs)
    d_start = np.where(modes.valid, _dist(modes.poses, start[:, None, :], L[:, None]), np.inf).min(-1)
    far = d_start > 0.2  # no mode within max_step of the start
    assert far.sum() > 150
    assert not tr.converged[far].any()
    landed = far & (tr.residual <= 1e-10)
    assert landed.sum() > 50             # Newton did reach a mode: it jumped, and says so
    # the mirror branch (Z, beta, lambda) -> (-Z, -beta, -lambda) is also a jump
    tr2 = module_fk_track(L, l, legs, -p * [1.0, 1.0, 1.0] + [0.0, 0.01, 0.0], max_step=0.2, engine=engine)
    assert not np.any(tr2.converged & (_dist(tr2.poses, p, L) < 1e-9))
