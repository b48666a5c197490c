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
