import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def random_modules(rng, n, beta_max_deg=80.0, lam_max_deg=80.0, z_range=(0.3, 2.0)):
    """Random modules and poses as in issue 2's acceptance: L in [0.3, 2] m, l in [0.2, 1.2] L,
    Z in z_range * L, |beta|, |lambda| up to the given bounds."""
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    Z = L * rng.uniform(*z_range, n)
    b = np.deg2rad(rng.uniform(-beta_max_deg, beta_max_deg, n))
    lam = np.deg2rad(rng.uniform(-lam_max_deg, lam_max_deg, n))
    return L, l, np.stack([Z, b, lam], -1)


def regular_modules(rng, n, cond_max=20.0):
    """Random modules (|beta|, |lambda| <= 40 deg, Z in [0.6, 1.6] L) that are all well
    conditioned (cond J_i < cond_max), so that finite differences are not dominated by
    truncation error near a fold."""
    from shrm import module_jacobian

    L, l, P = random_modules(rng, 6 * n + 10, 40, 40, (0.6, 1.6))
    cond = np.linalg.cond(module_jacobian(L, l, P))
    keep = np.flatnonzero(cond < cond_max)[:n]
    assert keep.size == n
    return L[keep], l[keep], P[keep]


def fd4(f, h):
    """Fourth-order central difference of f(s) at s = 0 with step h (f returns arrays)."""
    return (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h)
