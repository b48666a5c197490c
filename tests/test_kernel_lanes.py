"""The SIMD lanes of the compiled kernels against the scalar solver, bit for bit.

The lanes claim to run ``_newton``'s operations in ``_newton``'s order, so that a module in a
lane gives exactly the bits it would give alone (batch = single calls, and both engines' golden
outputs rest on it).  Two lane codes are checked against the scalar ``_newton``:

- tracking: ``fk_track`` (32 modules side by side in ``_track_iteration``) against a loop that
  runs ``_newton`` on each module from the same start;
- polish: ``_newton_first`` (the branch-free first Newton step over a module's jobs) against
  ``_newton`` from the same start, on every job where ``_newton_first`` says its step ended the
  iteration.

Equality is of the IEEE bits (float64 viewed as uint64), not to a tolerance.
"""
import math

import numpy as np
import pytest

from conftest import random_modules
from shrm.engine import numba_available
from shrm.tolerances import TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT, TRACK_TOL_DEFAULT
from shrm.modules.ups_ps_rps.tolerances import STEP_TOL

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")

#: polish jobs of one module at most (one per root in w): the row length of _newton_first's job rows
JOBS = 12

if numba_available():
    from numba import njit

    from shrm.modules.ups_ps_rps._kernels.polish import _newton, _newton_first
    from shrm.modules.ups_ps_rps._kernels.track import fk_track
    from shrm.numerics._kernels.angles import _wrap_in_range

    @njit
    def _scalar_track(L, l, legs, start, max_iter, step_tol, poses, resid):
        """What fk_track does for one module, alone: _newton from the start (cos/sin of the
        start's angles, fk_track's step_tol STEP_TOL, patience 0), module by module."""
        x = np.empty(3)
        cs = np.empty(4)
        J = np.empty(9)
        f = np.empty(3)
        dx = np.empty(3)
        for m in range(L.shape[0]):
            x[0], x[1], x[2] = start[m, 0], start[m, 1], start[m, 2]
            cs[0], cs[1] = math.cos(x[1]), math.sin(x[1])
            cs[2], cs[3] = math.cos(x[2]), math.sin(x[2])
            resid[m] = _newton(L[m], l[m], legs[m, 0], legs[m, 1], legs[m, 2], x, cs, max_iter, step_tol, J, f, dx)
            poses[m, 0], poses[m, 1], poses[m, 2] = x[0], x[1], x[2]

    @njit
    def _first_against_newton(L, l, legs, starts, njobs, max_iter, first, alone, done):
        """Per module m, its njobs[m] jobs (starts[m, q]) through _newton_first at once, and each
        job through _newton alone.  first, alone (M, JOBS, 4): (Z, beta, lambda, residual) of the
        two (angles of _newton_first wrapped as its caller does); done (M, JOBS): jdone."""
        jx = np.empty(3 * JOBS)
        jc = np.empty(4 * JOBS)
        jr = np.empty(JOBS)
        jdone = np.empty(JOBS)
        x = np.empty(3)
        cs = np.empty(4)
        J = np.empty(9)
        f = np.empty(3)
        dx = np.empty(3)
        for m in range(L.shape[0]):
            r1, r2, r3 = legs[m, 0], legs[m, 1], legs[m, 2]
            nj = njobs[m]
            for q in range(nj):
                for k in range(3):
                    jx[JOBS * k + q] = starts[m, q, k]
                jc[q], jc[JOBS + q] = math.cos(starts[m, q, 1]), math.sin(starts[m, q, 1])
                jc[2 * JOBS + q], jc[3 * JOBS + q] = math.cos(starts[m, q, 2]), math.sin(starts[m, q, 2])
                jdone[q] = 0.0
            _newton_first(L[m], l[m], r1, r2, r3, jx, jc, jr, jdone, nj, STEP_TOL)
            for q in range(nj):
                done[m, q] = jdone[q]
                first[m, q, 0] = jx[q]
                first[m, q, 1] = _wrap_in_range(jx[JOBS + q])
                first[m, q, 2] = _wrap_in_range(jx[2 * JOBS + q])
                first[m, q, 3] = jr[q]
                for k in range(3):
                    x[k] = starts[m, q, k]
                for k in range(4):
                    cs[k] = jc[JOBS * k + q]
                res = _newton(L[m], l[m], r1, r2, r3, x, cs, max_iter, STEP_TOL, J, f, dx)
                alone[m, q, 0], alone[m, q, 1], alone[m, q, 2], alone[m, q, 3] = x[0], x[1], x[2], res


def _lanes(L, l, legs, start, max_iter):
    """Poses (N, 3) and residuals (N,) of fk_track (the lanes; its flags are not compared)."""
    n = len(L)
    poses, resid, smin = np.empty((n, 3)), np.empty(n), np.empty(n)
    conv = np.empty(n, bool)
    fk_track(L, l, legs, start, TRACK_TOL_DEFAULT, max_iter, TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT,
             poses, conv, resid, smin)
    return poses, resid


def _scalar(L, l, legs, start, max_iter, step_tol=STEP_TOL):
    """Poses (N, 3) and residuals (N,) of _newton, module by module."""
    n = len(L)
    poses, resid = np.empty((n, 3)), np.empty(n)
    _scalar_track(L, l, legs, start, max_iter, step_tol, poses, resid)
    return poses, resid


def _bits_differ(a, b):
    """Boolean mask (over the leading axis) of entries whose float64 bits differ."""
    a, b = np.ascontiguousarray(a, float), np.ascontiguousarray(b, float)
    d = a.view(np.uint64) != b.view(np.uint64)
    return d.reshape(len(d), -1).any(-1)


@pytest.fixture(scope="module")
def modules():
    from shrm import module_ik

    rng = np.random.default_rng(20261215)
    L, l, p = random_modules(rng, 20_000)
    return L, l, module_ik(L, l, p), p, rng


@pytest.mark.parametrize("max_iter", [20, 1, 0])
@pytest.mark.parametrize("away", [1e-3, 3e-2, 0.3])
def test_tracking_lanes_are_newton_bit_for_bit(modules, away, max_iter):
    L, l, legs, p, _ = modules
    rng = np.random.default_rng(int(away * 1e4) + max_iter)
    start = p + rng.normal(scale=away, size=p.shape) * np.stack([L, np.ones_like(L), np.ones_like(L)], -1)
    lp, lr = _lanes(L, l, legs, start, max_iter)
    sp, sr = _scalar(L, l, legs, start, max_iter)
    bad = _bits_differ(lp, sp) | _bits_differ(lr, sr)
    assert not bad.any(), (f"{int(bad.sum())} of {len(L)} modules differ from _newton; first {np.flatnonzero(bad)[:5]}, "
                           f"largest pose difference {np.nanmax(np.abs(lp - sp)):.3g}")
    if max_iter > 0:
        # the comparison is not between two idle copies of the start
        assert _bits_differ(lp, start).mean() > 0.99


def test_the_comparison_can_fail(modules):
    # one ulp in one coordinate of one module, or in one residual, is a difference
    L, l, legs, p, rng = modules
    n = 2000
    start = p[:n] + rng.normal(scale=1e-3, size=(n, 3))
    lp, lr = _lanes(L[:n], l[:n], legs[:n], start, 20)
    sp, sr = _scalar(L[:n], l[:n], legs[:n], start, 20)
    assert not (_bits_differ(lp, sp) | _bits_differ(lr, sr)).any()
    k = 1234
    moved = sp.copy()
    moved[k, 2] = np.nextafter(moved[k, 2], np.inf)
    assert np.flatnonzero(_bits_differ(lp, moved)).tolist() == [k]
    moved = sr.copy()
    moved[k] = np.nextafter(moved[k], np.inf)
    assert np.flatnonzero(_bits_differ(lr, moved)).tolist() == [k]
    # and so does one stopping rule changed in the scalar solver alone (its step test ten
    # times looser than the lanes'): a few percent of the modules then differ
    sp, sr = _scalar(L[:n], l[:n], legs[:n], start, 20, step_tol=10 * STEP_TOL)
    assert (_bits_differ(lp, sp) | _bits_differ(lr, sr)).mean() > 0.01


def test_first_polish_step_is_newton_bit_for_bit(modules):
    L, l, legs, p, rng = modules
    M = 5000
    L, l, legs, p = L[:M], l[:M], legs[:M], p[:M]
    # jobs near the module's pose, as the closed-form candidates are: from exact to 1e-6 away
    # (a first step that ends the iteration needs a start within about 1e-9), 1 to JOBS jobs
    scale = 10.0 ** rng.uniform(-17, -6, (M, JOBS, 1))
    scale[:, 0] = 0.0
    starts = p[:, None, :] + scale * rng.normal(size=(M, JOBS, 3)) * np.stack(
        [L, np.ones(M), np.ones(M)], -1)[:, None, :]
    njobs = rng.integers(1, JOBS + 1, M)
    first, alone = np.full((M, JOBS, 4), np.nan), np.full((M, JOBS, 4), np.nan)
    done = np.zeros((M, JOBS))
    _first_against_newton(L, l, legs, starts, njobs, 20, first, alone, done)
    done = done != 0.0
    jobs = np.arange(JOBS)[None, :] < njobs[:, None]
    # both ways of ending in the first step occur: a step below step_tol (pose kept), and a
    # step below 1e-9 whose new residual is at the rounding level (pose moved)
    kept = done & ~_bits_differ(first[..., :3].reshape(-1, 3), starts.reshape(-1, 3)).reshape(M, JOBS)
    assert kept.sum() > 1000 and (done & ~kept).sum() > 1000
    bad = _bits_differ(first[done], alone[done])
    assert not bad.any(), f"{int(bad.sum())} of {int(done.sum())} first steps differ from _newton"
    # the comparison can fail: where _newton goes on after its first step (jdone 0), the first
    # step's pose is (mostly) not _newton's result
    rest = jobs & ~done
    assert rest.sum() > 1000 and _bits_differ(first[rest], alone[rest]).mean() > 0.1
