"""The 3-RPS numba stages against the numpy route: the same modes, flags and counts."""
import numpy as np
import pytest

pytest.importorskip("numba")

from rps3_oracle import real_mode_count  # noqa: E402
from shrm.modules.rps3.fk_all import fk_all  # noqa: E402
from shrm.modules.rps3.module import Rps3  # noqa: E402
from test_rps3_oracle import dyadic_modules, near_singular_modules  # noqa: E402


def _same_modes(a, b, tol=1e-9):
    """Per module, the sorted upright and twisted poses of results a, b agree to tol."""
    for i in range(a.valid.shape[0]):
        for pa, va, pb, vb in ((a.poses, a.valid, b.poses, b.valid), (a.twisted_poses, a.twisted,
                                                                      b.twisted_poses, b.twisted)):
            x, y = np.sort(pa[i][va[i]], 0), np.sort(pb[i][vb[i]], 0)
            assert x.shape == y.shape and np.abs(x - y).max(initial=0.0) < tol, i


def test_numba_and_numpy_give_the_same_modes():
    rng = np.random.default_rng(5)
    L, l, legs = dyadic_modules(rng, 600)
    a, b = fk_all(L, l, legs, engine="numba"), fk_all(L, l, legs, engine="numpy")
    assert a.engine == "numba" and b.engine == "numpy"
    certain = a.count_certain & b.count_certain
    assert certain.mean() > 0.98 and np.array_equal(a.count[certain], b.count[certain])
    _same_modes(type(a)(**{**a.__dict__, "valid": a.valid & certain[:, None], "twisted": a.twisted & certain[:, None]}),
                type(b)(**{**b.__dict__, "valid": b.valid & certain[:, None], "twisted": b.twisted & certain[:, None]}))
    assert np.nanmax(a.residual / legs.max(-1, keepdims=True)) < 1e-10


def test_numba_counts_against_the_oracle_near_folds():
    mods = near_singular_modules(40, seed=3)
    L, l = np.array([m[0] for m in mods]), np.array([m[1] for m in mods])
    legs = np.array([m[2] for m in mods])
    res = fk_all(L, l, legs, engine="numba")
    exact = np.array([real_mode_count(*m)[0] for m in mods])
    assert np.all(exact[res.count_certain] == res.count[res.count_certain])


def test_the_type_offers_its_kernels():
    k = Rps3(1.0, 0.5).kernels()
    assert k is not None and hasattr(k, "w_roots") and hasattr(k, "polish")
