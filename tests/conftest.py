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
