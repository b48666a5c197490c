"""3-RPS fk_all(certify=True): proven counts against the exact oracle, proven modes against the
float ones, symmetric data (repeated roots), near-singular data, the missing extra."""
import sys

import numpy as np
import pytest

from rps3_oracle import real_mode_count
from shrm.errors import MissingExtraError
from shrm.modules.rps3.fk_all import fk_all
from shrm.modules.rps3.geometry import ik
from test_rps3_oracle import dyadic_modules, near_singular_modules


def _check_modes(c, L, l, legs):
    """Every certified mode reproduces its legs, with a tiny enclosure.  Near the chart's edge
    (|beta| near pi: a half turn about a horizontal axis, where the two families meet) the yaw
    gamma = -2 atan(tan(beta/2) tan(lambda/2)) amplifies a pose's rounding, hence 1e-9 there."""
    for ls, poses, ok in ((l, c.poses, c.valid), (-l, c.twisted_poses, c.twisted)):
        r = ik(L[:, None], ls[:, None], np.where(ok[..., None], poses, 0.0))
        rel = np.where(ok[..., None], np.abs(r - legs[:, None, :]) / legs[:, None, :], 0.0).max(-1)
        edge = np.abs(np.nan_to_num(poses[..., 1])) > 3.0
        assert rel[~edge].max() < 1e-12 and rel.max() < 1e-9
    assert np.nanmax(c.radius) < 1e-12 and np.all(c.count == c.valid.sum(-1) + c.twisted.sum(-1))


def test_certified_count_is_the_exact_count_and_modes_are_the_float_ones():
    rng = np.random.default_rng(11)
    L, l, legs = dyadic_modules(rng, 150)
    c = fk_all(L, l, legs, certify=True)
    f = fk_all(L, l, legs)
    generic = np.array([len(set(x)) == 3 for x in legs])        # equal legs: repeated roots, see below
    exact = np.array([real_mode_count(L[i], l[i], legs[i])[0] for i in range(len(L))])
    assert np.all(c.count[generic] == exact[generic])
    assert c.engine == "certified" and np.all(c.count_certain)
    _check_modes(c, L, l, legs)
    for i in np.flatnonzero(f.count_certain):
        a, b = np.sort(c.poses[i][c.valid[i]], 0), np.sort(f.poses[i][f.valid[i]], 0)
        assert a.shape == b.shape and np.abs(a - b).max(initial=0.0) < 1e-9


def test_equal_legs_give_repeated_roots_and_all_modes_are_proven():
    # r2 = r3: the mirror through the plane of u_1 and z maps modes to modes with the same
    # theta_1, so P(t1) has double roots; each double real root carries two proven modes
    L, l, legs = np.array([0.9794921875]), np.array([0.7537498474121094]), np.array(
        [[1.804025650024414, 2.360729217529297, 2.360729217529297]])
    c = fk_all(L, l, legs, certify=True)
    assert c.count[0] == 16 and real_mode_count(L[0], l[0], legs[0])[0] == 12
    _check_modes(c, L, l, legs)


@pytest.mark.slow
def test_certified_count_near_folds():
    mods = near_singular_modules(40, seed=9)
    L, l = np.array([m[0] for m in mods]), np.array([m[1] for m in mods])
    legs = np.array([m[2] for m in mods])
    c = fk_all(L, l, legs, certify=True)
    exact = np.array([real_mode_count(*m)[0] for m in mods])
    assert np.all(c.count == exact)
    _check_modes(c, L, l, legs)


def test_certify_at_other_scales_is_the_scaled_answer():
    rng = np.random.default_rng(2)
    L, l, legs = dyadic_modules(rng, 5)
    a = fk_all(L, l, legs, certify=True)
    b = fk_all(L * 2.0**20, l * 2.0**20, legs * 2.0**20, certify=True)
    assert np.array_equal(a.count, b.count)
    assert np.allclose(np.nan_to_num(a.poses[..., 0]) * 2.0**20, np.nan_to_num(b.poses[..., 0]), rtol=1e-14)


def test_without_flint_a_missing_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "flint", None)
    with pytest.raises(MissingExtraError, match="certify"):
        fk_all(1.0, 0.5, [1.0, 1.1, 1.2], certify=True)
