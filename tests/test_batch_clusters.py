"""Tight clusters of real roots: no mode may be lost on either engine (module_fk_all)."""
import numpy as np
import pytest

from independent_fk import sweep_modes
from shrm import module_fk_all
from shrm.engine import numba_available
from shrm.numerics.angles import _wrap

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))]


def _wrapdist(a, b, L):
    return np.maximum(np.abs(a[..., 0] - b[..., 0]) / L, np.abs(_wrap(a[..., 1:] - b[..., 1:])).max(-1))


# modules where a tight cluster of real roots came out of the root finders as complex pairs
# just beyond imag_tol (found by comparing both engines with the independent sweep on 35 000
# random and degenerate modules; each engine missed 4 modes in some of them before
# loose_imag_tol)
CLUSTERS = [
    (0.5399844264215294, 0.10823138024755297, [1.0439636623885717, 1.2094133652236736, 1.0440450151827727]),
    (1.822733743704, 1.0118267783025072, [2.5673854228368507, 2.4480136601898863, 2.5673854228368507]),
    (1.0974888119573811, 0.3812515460174893, [0.7210172741636293, 0.717102023034355, 0.7171126136170011]),
]


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("L,l,legs", CLUSTERS)
def test_root_clusters_lose_no_mode(L, l, legs, engine):
    m, r = module_fk_all(L, l, legs, engine=engine).modes()
    ref = sweep_modes(L, l, legs)
    assert len(m) == len(ref)
    for q in ref:
        assert np.min(_wrapdist(m, q[None, :], L)) < 1e-7
    assert np.all(r <= 1e-10)


@pytest.mark.parametrize("engine,n", [("numpy", 400), pytest.param("numba", 4000, marks=ENGINES[1].marks)])
def test_loose_reach_drops_only_other_roots_modes(rng, engine, n):
    # from a genuinely complex loose root Newton reaches some other root's mode; dropping those
    # (loose_reach, a shortcut past the careful path) must leave every mode set as it is
    # without the rule (loose_reach = inf).  Near-symmetric modules (small lambda, r1 close to
    # r3) have the most loose roots.  The careful path stays the backstop: even loose_reach = 0
    # loses no mode here, so this guards the modes, and benchmarks/run.py measures the gain.
    from conftest import random_modules
    from shrm import module_ik

    L, l, p = random_modules(rng, n)
    p[:, 2] *= rng.uniform(0.0, 0.05, n)
    legs = module_ik(L, l, p)
    a = module_fk_all(L, l, legs, engine=engine)
    b = module_fk_all(L, l, legs, engine=engine, loose_reach=np.inf)
    for k in range(n):
        ma, _ = a.modes(k)
        mb, _ = b.modes(k)
        assert len(ma) == len(mb), k
        for q in mb:
            assert np.min(_wrapdist(ma, q[None, :], L[k])) < 1e-9, k
