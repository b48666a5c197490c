"""Module Jacobians (Eq. 26, corrected) and whole-arm velocity (Eqs. 27-30) against finite differences."""
import numpy as np
import pytest

from conftest import random_modules, regular_modules
from shrm import arm_fk, arm_velocity, forward_velocity, inverse_velocity, module_fk_track, module_ik, module_jacobian
from shrm.modules.ups_ps_rps.conventions import base_points, platform_rotation, platform_points
from shrm.errors import SingularityError


def _rodrigues(w):
    th = np.linalg.norm(w)
    if th == 0:
        return np.eye(3)
    k = w / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def _moved_points(L, l, pose, twist, h):
    """Platform points after the rigid motion exp(h * twist) (v at o, in m_i0)."""
    R = platform_rotation(pose[1], pose[2])
    o = np.array([0.0, 0.0, pose[0]])
    dR = _rodrigues(h * twist[3:])
    # rigid motion about o: x -> o + h v + dR (x - o)
    B = (R @ platform_points(l).T).T + o
    Bm = o + h * twist[:3] + (dR @ (B - o).T).T
    om = o + h * twist[:3]
    return Bm, om


def test_jacobian_rows_match_finite_differences_of_rigid_motions(rng):
    L, l, P = random_modules(rng, 200, 80, 80, (0.3, 2.0))
    h = 1e-6
    worst = 0.0
    for k in range(200):
        J = module_jacobian(L[k], l[k], P[k])
        for _ in range(2):
            tw = rng.normal(size=6) * [L[k], L[k], L[k], 1, 1, 1]
            Bp, op = _moved_points(L[k], l[k], P[k], tw, h)
            Bm, om = _moved_points(L[k], l[k], P[k], tw, -h)
            A = base_points(L[k])
            fd_legs = (np.linalg.norm(Bp - A, axis=1) - np.linalg.norm(Bm - A, axis=1)) / (2 * h)
            # constrained points: o along X and Y (PS leg), B_2 along X (RPS leg)
            fd_c = np.array([(op[0] - om[0]), (op[1] - om[1]), (Bp[1, 0] - Bm[1, 0])]) / (2 * h)
            fd = np.concatenate([fd_legs, fd_c])
            got = J @ tw
            err = np.abs(got - fd).max() / np.abs(fd).max()
            worst = max(worst, err)
    print(f"\nJ_i rows vs finite differences, worst relative error {worst:.2e}")
    assert worst <= 1e-7


def test_constraint_rows_vanish_on_admissible_motions_and_inverse_velocity(rng):
    # moving along the pose coordinates is admissible: constraint rows give 0, active rows dr/dt
    L, l, P = random_modules(rng, 200)
    h = 1e-6
    for k in range(200):
        dp = rng.normal(size=3) * [L[k], 1, 1]
        Rp, Rm = (platform_rotation(*(P[k][1:] + s * h * dp[1:])) for s in (1, -1))
        Rdot = (Rp - Rm) / (2 * h)
        W = Rdot @ platform_rotation(*P[k][1:]).T
        tw = np.array([0, 0, dp[0], W[2, 1], W[0, 2], W[1, 0]])
        rates, viol = inverse_velocity(L[k], l[k], P[k], tw)
        fd = (module_ik(L[k], l[k], P[k] + h * dp) - module_ik(L[k], l[k], P[k] - h * dp)) / (2 * h)
        np.testing.assert_allclose(rates, fd, rtol=1e-7, atol=1e-7 * np.abs(fd).max())
        np.testing.assert_allclose(viol, 0, atol=1e-7 * np.abs(tw).max())


def test_forward_velocity_matches_fd_of_module_fk(rng):
    L, l, P = random_modules(rng, 200, 60, 60, (0.5, 1.8))
    legs = module_ik(L, l, P)
    rates = rng.normal(size=(200, 3))
    tw, cond = forward_velocity(L, l, P, rates)
    h = 1e-6
    fp = module_fk_track(L, l, legs + h * rates, P, tol=1e-12)
    fm = module_fk_track(L, l, legs - h * rates, P, tol=1e-12)
    # near-singular modules have huge third derivatives and FD truncation error (it shrinks as h**2): keep cond < 100
    ok = fp.converged & fm.converged & (cond < 100)
    assert ok.sum() > 150
    dpose = (fp.poses - fm.poses) / (2 * h)
    for k in np.flatnonzero(ok):
        Rdot = (platform_rotation(*fp.poses[k, 1:]) - platform_rotation(*fm.poses[k, 1:])) / (2 * h)
        W = Rdot @ platform_rotation(*P[k, 1:]).T
        fd = np.array([0, 0, dpose[k, 0], W[2, 1], W[0, 2], W[1, 0]])
        np.testing.assert_allclose(tw[k], fd, rtol=0, atol=1e-6 * np.abs(fd).max())


def test_arm_velocity_matches_fd_of_arm_fk(rng):
    h = 1e-4
    worst = 0.0
    for n in range(1, 9):
        for _ in range(3):
            L, l, P = regular_modules(rng, n)
            legs = module_ik(L, l, P)
            rates = rng.normal(size=(n, 3))
            tw = np.deg2rad(rng.uniform(-90, 90))
            v = arm_velocity(L, l, P, rates, tw).end_twist
            F = {}
            for s in (-2, -1, 1, 2):
                tr = module_fk_track(L, l, legs + s * h * rates, P, tol=1e-12)
                assert tr.converged.all()
                F[s] = arm_fk(tr.poses, tw)
            F0 = arm_fk(P, tw)

            def d(get):  # fourth-order central difference
                return (-get(F[2]) + 8 * get(F[1]) - 8 * get(F[-1]) + get(F[-2])) / (12 * h)

            vfd = d(lambda f: f.end_position)
            Wm = d(lambda f: f.end_rotation) @ F0.end_rotation.T
            fd = np.concatenate([vfd, [Wm[2, 1], Wm[0, 2], Wm[1, 0]]])
            worst = max(worst, np.abs(v - fd).max() / np.abs(fd).max())
    print(f"\narm velocity vs FD of arm FK (n = 1..8), worst relative error {worst:.2e}")
    assert worst <= 1e-7


def test_singular_jacobian_is_reported():
    # Z = 0 with beta = lambda = 0: platform in the base plane; the PS rows and the leg rows
    # are dependent (every leg direction is horizontal)
    with pytest.raises(SingularityError, match="condition number"):
        forward_velocity(1.0, 0.8, [0.0, 0.0, 0.0], [0.1, 0.1, 0.1])
    J = module_jacobian(1.0, 0.8, [1.0, 0.1, 0.2])
    _, cond = forward_velocity(1.0, 0.8, [1.0, 0.1, 0.2], [0.1, 0.2, 0.3])
    np.testing.assert_allclose(cond, np.linalg.cond(J))
