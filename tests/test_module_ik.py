"""Module IK (Eq. 5) against the joint-centre geometry, and its Jacobian against finite differences."""
import numpy as np

from conftest import random_modules
from shrm.modules.ups_ps_rps.conventions import base_points, platform_points, platform_rotation
from shrm.modules.ups_ps_rps.ik import leg_jacobian, legs_squared, legs_squared_jacobian, module_ik


def _legs_from_points(L, l, poses):
    # independent route: build the points by hand, one module at a time
    out = []
    for Lk, lk, p in zip(L, l, poses):
        R = platform_rotation(p[1], p[2])
        A = base_points(Lk)
        B = (R @ platform_points(lk).T).T + np.array([0, 0, p[0]])
        out.append(np.linalg.norm(B - A, axis=1))
    return np.array(out)


def test_ik_matches_point_geometry(rng):
    L, l, poses = random_modules(rng, 300, 170, 170, (-2, 2))
    np.testing.assert_allclose(module_ik(L, l, poses), _legs_from_points(L, l, poses), rtol=0, atol=1e-13)


def test_paper_eq7_identities(rng):
    # Eqs. (7a)-(7c) of the paper, as printed, hold for our IK
    L, l, p = random_modules(rng, 100, 170, 170, (-2, 2))
    Z, b, lam = p.T
    r = legs_squared(L, l, p)
    q = np.sqrt(3)
    np.testing.assert_allclose(r[:, 2] - r[:, 0], 2 * q * l * Z * np.cos(b) * np.sin(lam) - q * l * L * np.sin(b) * np.sin(lam), atol=1e-12)
    np.testing.assert_allclose(r[:, 1], Z**2 + L**2 + l**2 + 2 * l * Z * np.sin(b) - 2 * L * l * np.cos(b), atol=1e-12)
    np.testing.assert_allclose(r[:, 2] + r[:, 0] - 2 * r[:, 1], -6 * l * np.sin(b) * Z + 3 * L * l * np.cos(b) - 3 * l * L * np.cos(lam), atol=1e-12)


def test_jacobians_match_finite_differences(rng):
    L, l, p = random_modules(rng, 200, 170, 170, (0.1, 2))
    h = 1e-6
    J2 = legs_squared_jacobian(L, l, p)
    J1 = leg_jacobian(L, l, p)
    for k in range(3):
        dp = np.zeros(3)
        dp[k] = h
        fd2 = (legs_squared(L, l, p + dp) - legs_squared(L, l, p - dp)) / (2 * h)
        fd1 = (module_ik(L, l, p + dp) - module_ik(L, l, p - dp)) / (2 * h)
        np.testing.assert_allclose(J2[..., k], fd2, rtol=1e-7, atol=1e-7 * np.abs(fd2).max())
        np.testing.assert_allclose(J1[..., k], fd1, rtol=1e-7, atol=1e-7 * np.abs(fd1).max())


def test_ik_broadcasts_and_batch_equals_loop(rng):
    L, l, p = random_modules(rng, 12)
    batch = module_ik(L.reshape(3, 4), l.reshape(3, 4), p.reshape(3, 4, 3))
    loop = np.array([module_ik(L[k], l[k], p[k]) for k in range(12)]).reshape(3, 4, 3)
    np.testing.assert_array_equal(batch, loop)
    # one module geometry, many poses: L and l broadcast against the poses
    many = module_ik(1.0, 0.8, p)
    assert many.shape == (12, 3)
    np.testing.assert_array_equal(many, np.array([module_ik(1.0, 0.8, p[k]) for k in range(12)]))
