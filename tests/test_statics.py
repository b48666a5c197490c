"""Statics and stiffness (Sec. 4, corrected): virtual work, equilibrium of every cut, SPD K, round trip."""
import numpy as np
import pytest

from conftest import fd4, random_modules, regular_modules
from shrm import arm_fk, arm_statics, module_fk_track, module_ik
from shrm.modules.ups_ps_rps.ik import module_points
from shrm import spring_stiffness


def _arm(rng, n):
    L, l, P = regular_modules(rng, n)
    return L, l, module_ik(L, l, P), P


def test_virtual_work_and_leg_columns_of_G(rng):
    for n in (1, 3, 6):
        L, l, legs, P = _arm(rng, n)
        W = rng.normal(size=6) * [30, 30, 30, 5, 5, 5]
        st = arm_statics(L, l, legs, P, W)
        for i in range(n):
            dq = rng.normal(size=6) * 1e-4
            np.testing.assert_allclose(W @ (st.G[i] @ dq), st.forces[i] @ dq, rtol=1e-12)
            # the leg columns of G_i: end displacement per unit leg elongation, by FD of arm FK
            F0 = arm_fk(P)
            for j in range(3):
                d = np.zeros((n, 3))
                d[i, j] = 1.0

                def frames(s):
                    tr = module_fk_track(L, l, legs + s * d, P, tol=1e-12)
                    assert tr.converged.all()
                    return arm_fk(tr.poses)

                dp = fd4(lambda s: frames(s).end_position, 1e-4)
                Wm = fd4(lambda s: frames(s).end_rotation, 1e-4) @ F0.end_rotation.T
                fd = np.concatenate([dp, [Wm[2, 1], Wm[0, 2], Wm[1, 0]]])
                np.testing.assert_allclose(st.G[i][:, j], fd, atol=1e-7 * np.abs(fd).max())


def test_equilibrium_of_every_module_cut(rng):
    # forces built from the joint geometry alone (no Jacobian): at a cut through module i's six
    # springs, the forces they exert on everything above balance the external wrench
    for n in (1, 2, 5):
        L, l, legs, P = _arm(rng, n)
        W = rng.normal(size=6) * [30, 30, 30, 5, 5, 5]
        st = arm_statics(L, l, legs, P, W)
        fr = arm_fk(P)
        A, B, o, _ = module_points(L, l, P)
        on = fr.end_position
        for i in range(n):
            T = fr.base2world[i]
            R, t = T[:3, :3], T[:3, 3]
            Aw, Bw, ow = A[i] @ R.T + t, B[i] @ R.T + t, R @ o[i] + t
            X, Y = R[:, 0], R[:, 1]
            lines = []  # (force vector on the upper part, point)
            for j in range(3):
                u = (Bw[j] - Aw[j]) / np.linalg.norm(Bw[j] - Aw[j])
                lines.append((-st.forces[i, j] * u, Bw[j]))  # tension pulls B_j toward A_j
            lines.append((-st.forces[i, 3] * X, ow))
            lines.append((-st.forces[i, 4] * Y, ow))
            lines.append((-st.forces[i, 5] * X, Bw[1]))
            Fsum = sum(f for f, _ in lines) + W[:3]
            Msum = sum(np.cross(p, f) for f, p in lines) + np.cross(on, W[:3]) + W[3:]
            scale = np.abs(W).max() * max(1.0, np.abs(on).max())
            assert np.abs(Fsum).max() <= 1e-9 * scale
            assert np.abs(Msum).max() <= 1e-9 * scale


def test_stiffness_spd_and_round_trip(rng):
    for n in (1, 2, 4, 8):
        L, l, legs, P = _arm(rng, n)
        W = rng.normal(size=6) * [30, 30, 30, 5, 5, 5]
        st = arm_statics(L, l, legs, P, W)
        K, C = st.stiffness, st.compliance
        np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-12 * np.abs(K).max())
        assert np.linalg.eigvalsh(K).min() > 0
        rho = C @ W
        np.testing.assert_allclose(rho, st.deformation, rtol=1e-12)
        # apply C W as a displacement: the minimum-energy spring deflections q_i = K_p^-1 G_i^T K rho
        # reproduce rho, and their spring forces give back W
        KW = K @ rho
        np.testing.assert_allclose(KW, W, rtol=1e-8, atol=1e-8 * np.abs(W).max())
        q = np.einsum("nij,j->ni", np.swapaxes(st.G, 1, 2), KW) / st.spring_stiffness
        np.testing.assert_allclose(np.einsum("nij,nj->i", st.G, q), rho, rtol=1e-8, atol=1e-12)
        f = q * st.spring_stiffness
        np.testing.assert_allclose(f, st.forces, rtol=1e-8, atol=1e-8 * np.abs(st.forces).max())
        np.testing.assert_allclose(st.deflections * st.spring_stiffness, st.forces, rtol=1e-12)


def test_spring_constants():
    # Eq. (34) with the paper's material: k = E S / r and u = 3 EI / len^3
    kp = spring_stiffness([1.0, 2.0, 4.0], [0.5, 0, 0], 2.11e11, 0.0013, 26502.0)
    np.testing.assert_allclose(kp, [2.11e11 * 0.0013, 2.11e11 * 0.0013 / 2, 2.11e11 * 0.0013 / 4,
                                    3 * 26502 / 0.125, 3 * 26502 / 0.125, 3 * 26502 / 8])


def test_singular_module_is_named_by_velocity_and_statics(rng):
    # one singularity test for both: cond_max between the worst module's cond and the others'
    # makes exactly that module singular, and both errors name it
    from shrm import SingularityError, arm_statics, arm_velocity, module_ik, module_jacobian
    from shrm.numerics.linalg import jacobian_condition
    from conftest import random_modules

    L, l, P = random_modules(rng, 5, 40, 40, (0.6, 1.6))
    cond = jacobian_condition(module_jacobian(L, l, P))
    k = int(np.argmax(cond))
    cmax = 0.5 * (cond[k] + np.sort(cond)[-2])
    legs = module_ik(L, l, P)
    with pytest.raises(SingularityError, match=f"module {k + 1}: module Jacobian is singular"):
        arm_velocity(L, l, P, np.zeros((5, 3)), cond_max=cmax)
    with pytest.raises(SingularityError, match=f"module {k + 1}: module Jacobian is singular"):
        arm_statics(L, l, legs, P, np.zeros(6), cond_max=cmax)
    arm_statics(L, l, legs, P, np.zeros(6), cond_max=1.01 * cond[k])  # just above: no error
