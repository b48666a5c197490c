"""sigma_min of the scaled leg Jacobian (shrm.modules.ups_ps_rps.singularity.leg_sigma_min)."""
import numpy as np

from conftest import random_modules
from shrm import leg_jacobian, module_ik
from shrm.modules.ups_ps_rps.singularity import leg_sigma_min


def test_against_svd_one_module_at_a_time(rng):
    L, l, P = random_modules(rng, 200)
    got, det = leg_sigma_min(L, l, P, with_det=True)
    for k in range(200):
        J = leg_jacobian(L[k], l[k], P[k]) * [1.0, 1.0 / L[k], 1.0 / L[k]]  # columns Z/L, beta, lambda
        assert got[k] == np.linalg.svd(J, compute_uv=False)[-1]
        assert np.sign(det[k]) == np.sign(np.linalg.det(J))
    np.testing.assert_array_equal(leg_sigma_min(L, l, P), got)


def test_against_finite_differences(rng):
    # d(r/L) / d(Z/L, beta, lambda) by central differences, independent of leg_jacobian
    L, l, P = random_modules(rng, 50, 40, 40, (0.6, 1.6))
    h = 1e-6
    J = np.empty((50, 3, 3))
    for c, scale in enumerate((L, 1.0, 1.0)):
        e = np.zeros(3)
        e[c] = 1.0
        d = h * np.asarray(scale)[..., None] * e
        J[:, :, c] = (module_ik(L, l, P + d) - module_ik(L, l, P - d)) / (2 * h) / L[:, None]
    np.testing.assert_allclose(leg_sigma_min(L, l, P), np.linalg.svd(J, compute_uv=False)[:, -1],
                               rtol=1e-6, atol=1e-9)


def test_dimensionless_under_scaling():
    # a module scaled by c (L, l and Z times c, angles unchanged) has the same sigma_min
    L, l, P = 0.7, 0.55, np.array([0.8, 0.3, -0.45])
    for c in (0.01, 3.1, 250.0):
        Pc = P * [c, 1.0, 1.0]
        np.testing.assert_allclose(leg_sigma_min(c * L, c * l, Pc), leg_sigma_min(L, l, P), rtol=1e-12)
        # the unscaled Jacobian's sigma_min is not (it mixes m/m and m/rad)
        s_raw = np.linalg.svd(leg_jacobian(c * L, c * l, Pc), compute_uv=False)[-1]
        s_raw1 = np.linalg.svd(leg_jacobian(L, l, P), compute_uv=False)[-1]
        assert abs(s_raw / s_raw1 - 1) > 1e-3


def test_broadcast_and_non_finite(rng):
    L, l, P = random_modules(rng, 12)
    P = P.reshape(3, 4, 3)
    P[1, 2] = np.nan
    s, det = leg_sigma_min(L.reshape(3, 4), l.reshape(3, 4), P, with_det=True)
    assert s.shape == det.shape == (3, 4)
    assert np.isnan(s[1, 2]) and np.isnan(det[1, 2]) and np.isfinite(np.delete(s.ravel(), 6)).all()
    flat = leg_sigma_min(L, l, P.reshape(12, 3))
    np.testing.assert_array_equal(flat, s.ravel())
    # one module size for many poses
    one = leg_sigma_min(L[0], l[0], P[0])
    np.testing.assert_array_equal(one, [leg_sigma_min(L[0], l[0], p) for p in P[0]])
    assert leg_sigma_min(L[0], l[0], np.zeros((0, 3))).shape == (0,)


def _compiled():
    import pytest

    pytest.importorskip("numba", reason="numba (extra 'fast') not installed")
    from shrm.modules.ups_ps_rps import _kernels
    from shrm.numerics._kernels import linalg

    return _kernels, linalg


def test_compiled_leg_jacobians_are_the_numpy_ones_bit_for_bit(rng):
    # the continuation's predictor with the compiled engine: the same operations
    kern, _ = _compiled()
    L, l, P = random_modules(rng, 2000, 175, 175, (0.02, 2.0))
    J = np.empty((2000, 3, 3))
    kern.leg_jacobians(L, l, P, J)
    np.testing.assert_array_equal(J, leg_jacobian(L, l, P))


def test_compiled_regularity_against_svd(rng):
    kern, _ = _compiled()
    L, l, P = random_modules(rng, 2000)
    s, d, c4 = np.empty(2000), np.empty(2000), np.empty((2000, 4))
    kern.leg_regularity(L, l, P, s, d, c4)
    ref, det = leg_sigma_min(L, l, P, with_det=True)
    np.testing.assert_allclose(s, ref, rtol=1e-9, atol=1e-13)
    np.testing.assert_allclose(d, det, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(c4, np.stack([np.cos(P[:, 1]), np.sin(P[:, 1]), np.cos(P[:, 2]),
                                                np.sin(P[:, 2])], -1))
    P[:3] = np.nan
    P[3, 0] = np.inf
    kern.leg_regularity(L, l, P, s, d, c4)
    assert np.isnan(s[:4]).all() and np.isnan(d[:4]).all() and np.isfinite(s[4:]).all()


def test_sigma_min_from_a_guess_is_the_same_root(rng):
    """_sigma_min3_near with any guess (below, above, far above the root, past the cubic's
    inflection, NaN) returns sigma_min as from no guess to the cubic's rounding (1e-14
    relative), and the SVD's, where the two smallest singular values are apart (where they
    cluster, the cubic's nearly double root costs both starts the same digits)."""
    _, la = _compiled()
    from numba import njit

    @njit
    def run(Js, guesses, out):
        for k in range(Js.shape[0]):
            for g in range(guesses.shape[1]):
                out[k, g] = la._sigma_min3_near(Js[k], guesses[k, g])

    M = 3000
    Q1 = np.linalg.qr(rng.normal(size=(M, 3, 3)))[0]
    Q2 = np.linalg.qr(rng.normal(size=(M, 3, 3)))[0]
    sv = np.sort(rng.uniform(0.05, 1.0, (M, 3)), -1)
    sv[: M // 4, 0] = 10.0 ** rng.uniform(-9, -2, M // 4)  # near singular
    J = Q1 @ (sv[:, :, None] * Q2)
    ref = np.linalg.svd(J, compute_uv=False)[:, -1]
    lam = ref ** 2
    guesses = np.stack([np.zeros(M), lam * 0.999, lam * 1.001, lam * 1.3, lam * 4.0, np.full(M, 10.0),
                        np.full(M, np.nan)], -1)
    out = np.empty(guesses.shape)
    run(np.ascontiguousarray(J.reshape(M, 9)), guesses, out)
    scale = np.linalg.norm(J.reshape(M, 9), axis=1)
    apart = sv[:, 1] - sv[:, 0] > 0.05
    for g in range(guesses.shape[1]):
        d = np.abs(out[:, g] - out[:, 0])
        assert np.all(d[apart] <= 1e-14 * out[apart, 0]) and np.all(d <= 1e-11 * scale), g
        assert np.all(np.abs(out[apart, g] - ref[apart]) <= 1e-13 * scale[apart]), g
