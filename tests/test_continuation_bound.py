"""The compiled working-mode check of 2-UPS/PS+RPS (modules/ups_ps_rps/_kernels/continuation.py)
decides its regularity test by a certified lower bound of sigma_min
(:func:`..singularity._sigma_min_above`) and reuses each step's end Jacobian: the same poses and
codes, bit for bit, as a step that evaluates everything afresh and computes sigma_min exactly
(the kernel before; the reference below, in Python over the same compiled pieces)."""
import math

import numpy as np
import pytest

from shrm.engine import numba_available

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra fast) is not installed")

#: the paper's modules (examples/paper.toml): L, l (m) and the nominal legs (m)
PAPER = np.array([(1.10, 0.9, 1.10, 1.30, 1.40), (1.00, 0.8, 1.00, 1.20, 1.30),
                  (0.90, 0.7, 0.90, 1.10, 1.20), (0.80, 0.6, 0.80, 1.00, 1.10)])


def _reference(L, l, legs, n_steps, tol, sing_tol, max_halvings, counts):
    """(ok, x (3,)): the continuation from home as the kernel did it before (Jacobian at each
    step's start afresh, sigma_min exact); counts["undecided"]: regularity tests the bound
    leaves to sigma_min."""
    from shrm.modules.ups_ps_rps._kernels import continuation as k
    from shrm.modules.ups_ps_rps._kernels.legs import _legs_sq, _legs_sq_jacobian, _pose_distance
    from shrm.modules.ups_ps_rps._kernels.polish import _newton
    from shrm.modules.ups_ps_rps._kernels.singularity import _regularity, _sigma_min_above
    from shrm.tolerances import CONTINUATION_CORRECTOR_ITER as ITER, CONTINUATION_RESIDUAL_FLOOR as FLOOR

    def trig(x):
        return math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])

    Js, J, f, dx, cs = np.empty(9), np.empty(9), np.empty(3), np.empty(3), np.empty(4)
    x = np.full(3, np.nan)
    rbar = (legs[0] + legs[1] + legs[2]) / 3.0
    if not rbar > abs(L - l):
        return False, x
    r0 = np.full(3, rbar)
    x[:] = math.sqrt(rbar * rbar - (L - l) ** 2), 0.0, 0.0
    sign0 = np.sign(_regularity(L, l, x[0], *trig(x), Js)[1])
    s, ds, halvings = 0.0, 1.0 / n_steps, 0
    while True:
        hit = ds >= 1.0 - s - k.CONTINUATION_END
        dsk = 1.0 - s if hit else ds
        s_new = 1.0 if hit else s + dsk
        q = _legs_sq(L, l, x[0], *trig(x))
        _legs_sq_jacobian(L, l, x[0], *trig(x), Js)
        for j in range(3):
            J[3 * j:3 * j + 3] = Js[3 * j:3 * j + 3] / (2.0 * math.sqrt(max(q[j], 0.0)))
            f[j] = (r0[j] + s_new * (legs[j] - r0[j])) - (r0[j] + s * (legs[j] - r0[j]))
        k._solve3(J, f, dx)
        xn = np.where(np.isfinite(dx), x + dx, x)
        cs[:] = trig(xn)
        rn = r0 + s_new * (legs - r0)
        ok = (_newton(L, l, rn[0], rn[1], rn[2], xn, cs, ITER, k.STEP_TOL, J, f, dx) <= max(tol, FLOOR)
              and _pose_distance(*xn, *x, L) < k.CONTINUATION_MAX_JUMP)
        if ok:
            sm, det = _regularity(L, l, xn[0], *trig(xn), Js)
            counts["undecided"] += not _sigma_min_above(Js, sing_tol)
            ok = sm >= sing_tol and np.sign(det) == sign0
        if ok:
            x[:], s, halvings = xn, s_new, 0
            ds = min(2.0 * dsk, 1.0 / n_steps)
            if hit:
                return True, x
        else:
            halvings += 1
            if halvings > max_halvings or dsk < k.CONTINUATION_MIN_STEP:
                return False, x
            ds = dsk * 0.5


def _modules(rng):
    """200 paper modules with legs within -/+ 25 % of nominal, 40 with legs 0.3-2.2 x nominal
    (folds, singular paths), 10 without a home pose."""
    k = rng.integers(0, 4, 250)
    L, l = PAPER[k, 0], PAPER[k, 1]
    legs = np.concatenate([PAPER[k[:200], 2:] * rng.uniform(0.75, 1.25, (200, 3)),
                           PAPER[k[200:240], 2:] * rng.uniform(0.3, 2.2, (40, 3)),
                           np.abs(L - l)[240:, None] * rng.uniform(0.5, 1.0, (10, 3))])
    return L, l, legs


@pytest.mark.parametrize("sing_tol", [1e-6, 0.2])
def test_the_kernel_gives_the_reference_poses_and_codes_bit_for_bit(rng, sing_tol):
    # sing_tol 0.2 puts steps where the bound does not decide (sigma_min computed) and paths
    # that fail the sigma_min rule into the sample
    from shrm.modules.ups_ps_rps._kernels.continuation import home_continuation, off_working_branch
    from shrm.tolerances import CONTINUATION_MAX_HALVINGS_DEFAULT as H, CONTINUATION_STEPS_DEFAULT as N
    from shrm.tolerances import MODE_MATCH_TOL_DEFAULT, RESIDUAL_TOL_DEFAULT as TOL

    L, l, legs = _modules(rng)
    counts = {"undecided": 0}
    ok = np.zeros(len(L), bool)
    want = np.empty((len(L), 3))
    got = np.full(3, np.nan)
    for i in range(len(L)):
        ok[i], want[i] = _reference(L[i], l[i], legs[i], N, TOL, sing_tol, H, counts)
        got[:] = np.nan
        assert home_continuation(L[i], l[i], legs[i], N, TOL, sing_tol, H, got) == ok[i]
        assert got.tobytes() == want[i].tobytes()
    assert 0 < (~ok).sum() < len(L) // 2
    if sing_tol > 1e-3:
        assert counts["undecided"] > 0
    poses = np.where(np.isfinite(want), want, 0.0)
    poses[::3] += 1e-4  # (other branch)
    out = np.empty(len(L), np.int8)
    off_working_branch(L, l, legs, poses, np.ones(len(L), bool), N, np.full(len(L), TOL), sing_tol, H,
                       MODE_MATCH_TOL_DEFAULT, out)
    d = np.array([max(abs(poses[i, 0] - want[i, 0]) / L[i], *abs(poses[i, 1:] - want[i, 1:])) for i in range(len(L))])
    np.testing.assert_array_equal(out, np.where(~ok, 2, np.where(d <= MODE_MATCH_TOL_DEFAULT, 0, 1)))


def _matrices(rng, n):
    """n 3x3 matrices (n, 9) U diag(s) V^T, sigma_min from 1 down to 1e-17 of sigma_max,
    scaled by 1e-3 to 1e3, and their sigma_min (numpy's SVD)."""
    U = np.linalg.qr(rng.normal(size=(n, 3, 3)))[0]
    V = np.linalg.qr(rng.normal(size=(n, 3, 3)))[0]
    s = np.stack([rng.uniform(0.5, 2.0, n), rng.uniform(0.01, 1.0, n), 10.0 ** rng.uniform(-17, 0, n)], -1)
    A = np.einsum("nij,nj,nkj->nik", U, s, V) * 10.0 ** rng.uniform(-3, 3, n)[:, None, None]
    return A.reshape(n, 9), np.linalg.svd(A, compute_uv=False)


def test_the_bound_passes_only_matrices_whose_sigma_min_passes(rng):
    # the kernel skips sigma_min where _sigma_min_above says True: then the sigma_min it
    # would have computed (and the true one, to rounding) is >= the tolerance; and the bound
    # decides every matrix of sigma_min >= 2 tol (it is >= sigma_min / sqrt(3)), so most steps
    from shrm.numerics._kernels.linalg import _sigma_min3_near
    from shrm.modules.ups_ps_rps._kernels.singularity import _sigma_min_above

    A, sv = _matrices(rng, 3000)
    for a, s in zip(A, sv):
        sm = _sigma_min3_near(a, 0.0)
        for tol in (s[2] * np.array([0.3, 0.5, 0.577, 0.58, 0.9, 0.999999, 1.0, 1.000001, 1.5])):
            if _sigma_min_above(a, tol):
                assert sm >= tol
                assert s[2] >= tol - 64 * np.finfo(float).eps * s[0]
            elif s[2] > 1e-8 * s[0]:
                assert tol > 0.5 * s[2]
    assert not _sigma_min_above(np.zeros(9), 1e-6)
    assert not _sigma_min_above(np.array([np.inf, 0, 0, 0, 1, 0, 0, 0, 1.0]), 1e-6)
    assert not _sigma_min_above(np.array([np.nan, 0, 0, 0, 1, 0, 0, 0, 1.0]), 1e-6)


def test_the_bound_decides_the_leg_jacobians_of_the_paper_modules(rng):
    # the step end's Jacobians are those of leg_jacobians and _regularity, bit for bit; the
    # scaled ones of working-mode poses are far from singular: the bound decides them at
    # CONTINUATION_SING_TOL_DEFAULT (so the kernel skips sigma_min there)
    from shrm.modules.ups_ps_rps._kernels.singularity import (_leg_jacobians, _regularity, _sigma_min_above,
                                                              leg_jacobians)
    from shrm.tolerances import CONTINUATION_SING_TOL_DEFAULT

    Jr, Js, Jt, Jl = np.empty(9), np.empty(9), np.empty(9), np.empty((1, 3, 3))
    for L, l, *_ in PAPER:
        for Z, b, lam in zip(L * rng.uniform(0.8, 1.6, 50), rng.uniform(-0.4, 0.4, 50), rng.uniform(-0.4, 0.4, 50)):
            x = np.array([Z, b, lam])
            det = _leg_jacobians(L, l, x, Jr, Js)
            sm, det_ref = _regularity(L, l, Z, math.cos(b), math.sin(b), math.cos(lam), math.sin(lam), Jt)
            assert Js.tobytes() == Jt.tobytes() and det == det_ref
            leg_jacobians(np.array([L]), np.array([l]), x[None], Jl)
            assert Jr.tobytes() == Jl.tobytes()
            assert _sigma_min_above(Js, CONTINUATION_SING_TOL_DEFAULT) and sm >= CONTINUATION_SING_TOL_DEFAULT
