"""Corners of the certified path that mutation testing found unexercised (tools/mutate.py):
a mode at Z = 0 exactly. Independent witness: the exact oracle of tests/oracle (no shrm code)."""
import numpy as np
import pytest

import shrm

pytest.importorskip("flint")
from oracle.exact_fk import exact_modes  # noqa: E402


@pytest.mark.parametrize("L, l", [(1.0, 0.5), (1.0, 0.25), (2.0, 0.5), (0.75, 1.5)])
def test_flat_concentric_mode_at_z_zero_is_certified(L, l):
    """Legs of length |L - l| exactly: the platform lies in the base plane, concentric (Z = 0,
    beta = lambda = 0), a root w = 0 of the polynomial with r1 = r3 (the degenerate branches)."""
    legs = [abs(L - l)] * 3
    oracle = exact_modes(L, l, *legs)
    cert = shrm.module_fk_all(L, l, legs, certify=True)
    modes = cert.poses[cert.valid]
    assert int(cert.count) == len(oracle.modes) >= 1
    ref = np.array(sorted(oracle.modes))
    np.testing.assert_allclose(np.array(sorted(map(tuple, modes))), ref, atol=1e-12)
    assert any(np.all(np.abs(m) <= 1e-15) for m in modes)  # the Z = 0 mode itself


def test_modes_at_beta_pi_have_tight_wrapped_enclosures():
    """Modes with beta = +-pi: the balls' mid-points straddle the branch cut, the reported angle
    is wrapped into (-pi, pi] and its radius must still be the ball's (not a turn of 2 pi)."""
    rng = np.random.default_rng(1)
    n = 20
    L = rng.uniform(0.5, 1.5, n)
    l = L * rng.uniform(0.5, 1.0, n)
    P = np.stack([L * rng.uniform(0.5, 1.5, n), np.full(n, np.pi), rng.uniform(-1, 1, n)], -1)
    legs = shrm.module_ik(L, l, P)
    cert = shrm.module_fk_all(L, l, legs, certify=True)
    r = cert.radius[cert.valid]
    assert r.size and np.all(r < 1e-6), r.max()
    ang = cert.poses[cert.valid][:, 1:]
    assert np.all((ang > -np.pi) & (ang <= np.pi))
    # the generating pose is among the certified modes (beta = pi is -pi wrapped)
    for i in range(n):
        m = cert.poses[i][cert.valid[i]]
        d = np.abs(np.angle(np.exp(1j * (m[:, 1] - np.pi)))) + np.abs(m[:, 0] - P[i, 0]) / L[i] + np.abs(m[:, 2] - P[i, 2])
        assert d.min() < 1e-8


def test_modes_at_z_zero_with_unequal_side_legs_are_certified():
    """w = 0 a simple root with r1 != r3 (d > 0, certify.modes.zero_root_modes): L = 1, l = 1.25,
    legs (0.5, 1.25, 1.25), found by an exact search over legs in steps of 1/32 (their squares
    are exact rationals: the constant term of the exact polynomial vanishes and the rational test
    g3 = 0 at z = 0 holds).  Two mirror modes lie at Z = 0 exactly, among 8; every certified mode
    gives the legs back and the float engine finds the same modes."""
    from shrm import module_fk_all, module_ik
    legs = [0.5, 1.25, 1.25]
    r = module_fk_all(1.0, 1.25, legs, certify=True)
    assert int(r.count) == 8
    P = r.poses[r.valid]
    zero = P[:, 0] == 0.0
    assert zero.sum() == 2
    np.testing.assert_allclose(module_ik(1.0, 1.25, P), np.tile(legs, (8, 1)), rtol=0, atol=1e-12)
    a, b = P[zero]
    np.testing.assert_allclose(a[1:], -b[1:], rtol=0, atol=1e-15)  # (beta, lambda) -> (-beta, -lambda)
    f = module_fk_all(1.0, 1.25, legs)
    F = f.poses[f.valid]
    assert len(F) == 8
    key = lambda p: (round(abs(p[0]), 9), round(p[1], 9))
    assert sorted(map(key, F)) == sorted(map(key, P))


def test_a_box_is_tried_only_below_half_the_gap_to_the_next_root():
    """certify.roots: the Krawczyk box about a float root (half-width rad) is tried only when
    rad < gap / 2, gap the distance to the nearest other float root, so that two proven boxes
    cannot overlap.  On x**2 - 2 at sqrt(2): with gap = 3 rad the box is proven, with gap =
    1.5 rad it is not tried."""
    import math
    flint = pytest.importorskip("flint")
    from shrm.modules.ups_ps_rps.certify.roots import _validate_one
    p = flint.acb_poly(flint.fmpz_poly([-2, 0, 1]))
    dp = p.derivative()
    z = complex(math.sqrt(2.0))
    with flint.ctx.workprec(53):
        free = _validate_one(flint, p, dp, z, math.inf)
        assert free is not None and free.box.contains(flint.arb(2).sqrt())
        rad = float(free.box.real.rad())
        assert rad > 0
        assert _validate_one(flint, p, dp, z, 3.0 * rad) is not None
        assert _validate_one(flint, p, dp, z, 1.5 * rad) is None
