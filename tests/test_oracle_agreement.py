"""The certified path and the fast path's count flags against the independent exact oracle
(tests/oracle/, which shares no code with shrm).

On 300 near-singular modules (sigma_min of the generating pose 1e-10 .. 1e-3), 500 random, 100
with r1 = r3 and 50 with L = l (tests/oracle/near_singular.py):

- certified path: the count equals the oracle's on every module, and every oracle mode lies in
  the enclosure of a certified mode (within its radius, plus the oracle's float rounding);
- fast path, either engine: every module whose mode count differs from the oracle's has
  ``count_certain`` False (no unflagged wrong count), no module reports two modes closer than
  ``dedupe_tol``, and the flag does not cry wolf on ordinary modules.
"""
import numpy as np
import pytest

import shrm
from shrm.modules.ups_ps_rps.pose import pose_distance
from shrm.tolerances import DEDUPE_TOL_DEFAULT
from oracle.exact_fk import exact_modes
from oracle.near_singular import equal_outer_legs, equal_radii, near_singular_modules, random_modules

CLASSES = {"near-singular": lambda: near_singular_modules(300, 0)[:3],
           "random": lambda: random_modules(500, 1)[:3],
           "r1 = r3": lambda: equal_outer_legs(100, 1)[:3],
           "L = l": lambda: equal_radii(50, 1)[:3]}


@pytest.fixture(scope="module")
def oracle_counts():
    out = {}
    for name, make in CLASSES.items():
        L, l, legs = make()
        modes = [exact_modes(L[i], l[i], *legs[i]) for i in range(len(L))]
        out[name] = (L, l, legs, np.array([m.count for m in modes]), [m.modes for m in modes])
    return out


def _wrap(a):
    return np.remainder(a + np.pi, 2 * np.pi) - np.pi


def test_certified_counts_and_modes_are_the_oracle_s(oracle_counts):
    pytest.importorskip("flint")
    for name, (L, l, legs, exact, modes) in oracle_counts.items():
        res = shrm.module_fk_all(L, l, legs, certify=True)
        np.testing.assert_array_equal(res.count, exact, err_msg=name)
        np.testing.assert_array_equal(res.valid.sum(-1), exact, err_msg=name)
        assert res.count_certain.all()
        for i in range(len(L)):
            P, R = res.poses[i][res.valid[i]], res.radius[i][res.valid[i]]
            used = set()
            for m in modes[i]:
                d = np.maximum(np.abs(P[:, 0] - m[0]) / L[i],
                               np.maximum(np.abs(_wrap(P[:, 1] - m[1])), np.abs(_wrap(P[:, 2] - m[2]))))
                k = int(np.argmin(d))
                assert d[k] <= R[k] + 1e-14, (name, i, m, P[k], R[k])
                used.add(k)
            assert len(used) == len(P), (name, i)  # one certified mode per oracle mode


@pytest.mark.parametrize("engine", ["numba", "numpy"])
def test_no_unflagged_wrong_count(oracle_counts, engine):
    for name, (L, l, legs, exact, _) in oracle_counts.items():
        res = shrm.module_fk_all(L, l, legs, engine=engine)
        count = res.valid.sum(-1)
        wrong = count != exact
        assert not np.any(wrong & res.count_certain), (name, np.flatnonzero(wrong & res.count_certain))
        if name == "near-singular":  # the class is built to be hard: wrong counts do occur there
            assert wrong.sum() > 0 and (~res.count_certain).sum() >= wrong.sum()
        else:  # ordinary modules: right, and rarely flagged (r1 = r3 has exact double roots: flagged)
            assert not wrong.any(), name
            if name != "r1 = r3":
                assert (~res.count_certain).mean() <= 0.03, (name, (~res.count_certain).mean())
        assert np.all(res.near_singular <= res.valid)
        assert np.all(res.near_singular.any(-1) <= ~res.count_certain)


@pytest.mark.parametrize("engine", ["numba", "numpy"])
def test_no_two_modes_closer_than_dedupe(oracle_counts, engine):
    for name, (L, l, legs, _, _) in oracle_counts.items():
        res = shrm.module_fk_all(L, l, legs, engine=engine)
        for i in range(len(L)):
            P = res.poses[i][res.valid[i]]
            d = pose_distance(P[:, None], P[None, :], L[i])
            np.fill_diagonal(d, np.inf)
            assert d.min(initial=np.inf) > DEDUPE_TOL_DEFAULT, (name, i)


def test_count_flags_of_both_engines_agree_on_given_roots():
    """The compiled count loop (roots sorted by real part, a scan) gives the flags of the plain
    numpy test on the same roots, including constructed clusters at the margin."""
    pytest.importorskip("numba")
    from shrm.modules.ups_ps_rps._kernels import count_flags as kflags
    from shrm.modules.ups_ps_rps.count import count_flags
    rng = np.random.default_rng(3)
    n = 3000
    L = rng.uniform(0.3, 2.0, n)
    z = (rng.normal(size=(n, 12)) + 1j * rng.normal(size=(n, 12)) * np.where(rng.uniform(size=(n, 12)) < 0.5, 1e-3,
                                                                                1.0)) * L[:, None]
    z[:, 0] = z[:, 0].real  # a real root, and in half the modules a root near it
    half = rng.uniform(size=n) < 0.5
    z[half, 1] = z[half, 0] + (rng.uniform(0, 3e-4, half.sum()) * np.exp(2j * np.pi * rng.uniform(size=half.sum()))) * L[half]
    roots = np.concatenate([z, -z], -1)
    axis = np.abs(roots.imag) <= 1e-4 * np.maximum(np.abs(roots), L[:, None])
    valid = (rng.uniform(size=(n, 24)) < 0.4) & (axis | (rng.uniform(size=(n, 24)) < 0.01))
    c, near = np.empty(n, bool), np.empty((n, 24), bool)
    kflags(L, roots, valid, 1e-4, c, near)
    c2, near2 = count_flags(L, roots, valid)
    np.testing.assert_array_equal(c, c2)
    np.testing.assert_array_equal(near, near2)
    assert 0.05 < (~c).mean() < 0.95  # both outcomes are exercised


def test_cluster_flag_on_a_constructed_near_double_root():
    """A module at a pose whose leg Jacobian is nearly singular has its count flagged, one far
    from any singularity (the paper's module) not."""
    L, l, legs, smin = near_singular_modules(5, 7)[:4]
    res = shrm.module_fk_all(L, l, legs)
    assert not res.count_certain[smin < 1e-6].any()
    assert shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4]).count_certain
