"""Checks of the shared numerics that a deliberately planted bug got through before (docs/testing.md,
"Deliberate bugs"): the continuation's residual test and default singularity threshold, the
Newton step cap, the row pivoting of the compiled small solver.

Every expectation is computed here, independently of the code it checks: a toy continuation on
a cubic in one variable, the raw Newton step from finite differences of the module's leg
lengths, numpy.linalg.solve.  Pinned numbers name their source."""
import numpy as np
import pytest

import shrm
from shrm.engine import numba_available
from shrm.numerics.linalg import kernels
from shrm.errors import SingularityError
from shrm.numerics.continuation import continuation
from shrm.numerics.linalg import _solve

ENGINES = ["numpy"] + (["numba"] if numba_available() else [])
needs_numba = pytest.mark.skipif(not numba_available(), reason="numba (extra fast) is not installed")


# --------------------------------------------------------------------------- continuation (toy: r = x**3 + a x)
def _cubic(a, newton_iter):
    """The four callables of :func:`continuation` for m scalar "modules" with leg r = x**3 + a x
    (d = 1): dr/dx = 3 x**2 + a, sigma_min = |dr/dx|, det = dr/dx, and a corrector of
    ``newton_iter`` Newton iterations that reports its true residual |r(x) - r|."""
    def f(x):
        return x ** 3 + a * x

    def jacobian(k, x):
        return (3 * x ** 2 + a)[..., None]

    def corrector(k, legs, x):
        x = x.copy()
        for _ in range(newton_iter):
            x = x - (f(x) - legs) / (3 * x ** 2 + a)
        return x, np.abs(f(x) - legs)[:, 0]

    def regularity(k, x):
        d = 3 * x[:, 0] ** 2 + a
        return np.abs(d), d

    def distance(k, p, q):
        return np.abs(p - q)[:, 0]

    return f, dict(jacobian=jacobian, corrector=corrector, regularity=regularity, distance=distance)


def test_the_continuation_accepts_a_step_only_within_its_residual_tolerance():
    """A corrector of a single Newton iteration leaves residuals far above tol on the default
    steps: the continuation must halve until each step's residual is within tol, so the end
    pose solves the end legs to tol (the corrector's own residual is reported truthfully)."""
    f, fns = _cubic(1.0, newton_iter=1)
    x0 = np.array([[0.2], [-0.5]])
    r0, r1 = f(x0), f(x0) + 3.0
    tol = 1e-9  # m (above CONTINUATION_RESIDUAL_FLOOR = 1e-12, tolerances.py)
    res = continuation(x0, r0, r1, tol=tol, n_steps=8, **fns)
    assert np.all(np.abs(f(res.poses) - r1) <= tol)
    # the exact end: the real root of the monotone cubic x**3 + x = r1
    exact = np.array([[np.real(z[np.abs(z.imag) < 1e-9][0]) for z in (np.roots([1, 0, 1, -r[0]]) for r in r1)]]).T
    np.testing.assert_allclose(res.poses, exact, atol=1e-9)


def test_the_continuation_default_singularity_threshold_is_its_documented_one():
    """r = x**3 + a x from x = -1 to its narrowest place x = 0, where sigma_min = a.
    CONTINUATION_SING_TOL_DEFAULT is 1e-6 (tolerances.py: below it the branch is ambiguous): with
    the default sing_tol the path with a = 1e-5 arrives, the one with a = 1e-7 is stopped."""
    x0 = np.array([[-1.0]])
    for a, passes in ((1e-5, True), (1e-7, False)):
        f, fns = _cubic(a, newton_iter=60)
        r0, r1 = f(x0), np.zeros((1, 1))
        if passes:
            res = continuation(x0, r0, r1, **fns)
            np.testing.assert_allclose(res.poses, [[0.0]], atol=1e-9)
            assert res.sigma_min[0] == pytest.approx(a, rel=1e-6)
        else:
            with pytest.raises(SingularityError):
                continuation(x0, r0, r1, **fns)


# --------------------------------------------------------------------------- Newton's step cap
def _raw_newton_step(L, l, legs, pose, h=1e-5):
    """The uncapped Newton step on r_j(pose)**2 = legs_j**2 at ``pose``, its Jacobian by
    fourth-order central differences of the module's IK (shrm.module_ik)."""
    def q(p):
        return np.asarray(shrm.module_ik(L, l, p)) ** 2

    J = np.empty((3, 3))
    for c in range(3):
        e = np.zeros(3)
        e[c] = h
        J[:, c] = (-q(pose + 2 * e) + 8 * q(pose + e) - 8 * q(pose - e) + q(pose - 2 * e)) / (12 * h)
    return -np.linalg.solve(J, q(pose) - legs ** 2)


@pytest.mark.parametrize("engine", ENGINES)
def test_one_newton_step_is_the_raw_step_capped_at_half_a_radian(engine):
    """A start 0.9 rad off in beta: the raw Newton step turns beta by more than 0.5 rad, so one
    step (max_iter=1, no jump test) is the raw step scaled down to an angle step of exactly
    STEP_CAP_ANGLE = 0.5 rad (tolerances.py; the Z part stays within STEP_CAP_Z L = 0.5 L)."""
    L, l = 1.0, 0.7
    true = np.array([1.1, 0.3, -0.2])
    legs = np.asarray(shrm.module_ik(L, l, true))
    start = true + [0.05, -0.9, 0.1]
    d = _raw_newton_step(L, l, legs, start)
    lim = max(abs(d[0]) / (0.5 * L), abs(d[1]) / 0.5, abs(d[2]) / 0.5)
    assert np.max(np.abs(d[1:])) > 0.6 and lim == max(abs(d[1:])) / 0.5  # (the angle cap binds)
    got = shrm.module_fk_track(L, l, legs, start, max_iter=1, max_step=np.inf, engine=engine).poses
    step = np.asarray(got) - start
    np.testing.assert_allclose(step, d / lim, rtol=1e-6, atol=1e-9)
    assert abs(np.max(np.abs(step[1:])) - 0.5) <= 1e-9


# --------------------------------------------------------------------------- the compiled small solver
def _needs_pivoting(rng):
    """Systems (N, k, k) whose leading pivots are tiny or zero (Gaussian elimination without row
    exchanges loses every digit or divides by zero), well conditioned otherwise."""
    A = [np.array([[0.0, 1.0], [1.0, 0.0]]), np.array([[1e-18, 1.0], [1.0, 1.0]])]
    for k in (3, 6):
        M = rng.normal(size=(k, k)) + k * np.eye(k)[::-1]  # large anti-diagonal, small diagonal
        M[0, 0] = 1e-17
        A.append(M)
    return A


@needs_numba
def test_the_compiled_small_solve_pivots_rows(rng):
    """solve_small (the kernels' shared solver, partial pivoting as LAPACK's gesv) against
    numpy.linalg.solve on systems that need row exchanges, and shrm's small-solve route."""
    kern = kernels("numba")
    for A in _needs_pivoting(rng):
        k = A.shape[0]
        B = rng.normal(size=(1, k, 2))
        X = np.empty_like(B)
        assert kern.solve_small(A[None], B, X)
        ref = np.linalg.solve(A, B[0])
        np.testing.assert_allclose(X[0], ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
        np.testing.assert_allclose(_solve(A, B[0], engine="numba"), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
