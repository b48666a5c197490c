"""Whole-arm FK (Eqs. 19-21) against a naive frame-by-frame product, for any n."""
import time

import numpy as np

from conftest import random_modules
from shrm import arm_fk
from shrm.conventions import rot_z
from shrm.modules.ups_ps_rps.conventions import platform_rotation


def naive(poses, twist):
    T = np.eye(4)
    bases, plats = [], []
    for i, p in enumerate(poses, start=1):
        if i >= 2:
            Tw = np.eye(4)
            Tw[:3, :3] = rot_z(twist * (-1.0) ** i)
            T = T @ Tw
        bases.append(T.copy())
        M = np.eye(4)
        M[:3, :3] = platform_rotation(p[1], p[2])
        M[2, 3] = p[0]
        T = T @ M
        plats.append(T.copy())
    return np.array(bases), np.array(plats)


def test_arm_fk_matches_naive_product(rng):
    for n in (1, 2, 3, 7, 33):
        _, _, poses = random_modules(rng, n)
        tw = np.deg2rad(rng.uniform(-90, 90))
        fr = arm_fk(poses, tw)
        B, P = naive(poses, tw)
        np.testing.assert_allclose(fr.base2world, B, atol=1e-12)
        np.testing.assert_allclose(fr.platform2world, P, atol=1e-12)
        # Eq. (20): o_n = sum_i R(m_10 <- m_i0) o_i
        o = np.stack([np.zeros(n), np.zeros(n), poses[:, 0]], -1)
        np.testing.assert_allclose(fr.end_position, np.einsum("nij,nj->i", fr.base2world[:, :3, :3], o), atol=1e-12)


def test_default_twist_is_60_degrees_alternating(rng):
    _, _, poses = random_modules(rng, 3)
    fr = arm_fk(poses)
    # base of module 2 relative to platform of module 1: Rz(+60 deg); module 3: Rz(-60 deg)
    rel2 = np.linalg.inv(fr.platform2world[0]) @ fr.base2world[1]
    rel3 = np.linalg.inv(fr.platform2world[1]) @ fr.base2world[2]
    np.testing.assert_allclose(rel2[:3, :3], rot_z(np.pi / 3), atol=1e-12)
    np.testing.assert_allclose(rel3[:3, :3], rot_z(-np.pi / 3), atol=1e-12)
    np.testing.assert_allclose(rel2[:3, 3], 0, atol=1e-12)


def test_ten_thousand_modules_and_batches(rng):
    _, _, poses = random_modules(rng, 10000, 5, 5)
    t = time.perf_counter()
    fr = arm_fk(poses)
    elapsed = time.perf_counter() - t
    print(f"\narm_fk n=10000: {elapsed * 1e3:.1f} ms")
    R = fr.end_rotation
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-9)
    B, P = naive(poses[:500], np.pi / 3)
    np.testing.assert_allclose(fr.platform2world[:500], P, atol=1e-10)
    # leading batch axes
    _, _, p2 = random_modules(rng, 15)
    batch = arm_fk(p2.reshape(3, 5, 3))
    for k in range(3):
        np.testing.assert_allclose(batch.platform2world[k], arm_fk(p2.reshape(3, 5, 3)[k]).platform2world, atol=1e-14)
