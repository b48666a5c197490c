"""Corners of the certified path that the mutation run of certify/ pointed at (tools/mutate.py,
docs/testing.md "modules/*/certify/"): the fast proof route is the one taken on ordinary
modules, an undecidable branch is reported as such, a refined root stays in its old box, the
w = 1/2 points of the r1 = r3 branch T, and the result is frozen.  Independent witness where
modes are compared: the exact oracle of tests/oracle (no shrm code)."""
import dataclasses

import numpy as np
import pytest

import shrm
from conftest import random_modules

flint = pytest.importorskip("flint")
from oracle.exact_fk import exact_modes  # noqa: E402
from shrm.modules.ups_ps_rps.certify import driver, modes as cmodes, roots as croots  # noqa: E402


def test_ordinary_modules_are_proven_by_the_krawczyk_route(monkeypatch, rng):
    """Random modules: every root proven from its float seed (the Krawczyk route); flint's
    isolation, the slow fallback, is never needed (docs/certification.md, step 2)."""
    def refuse(*a, **k):
        raise AssertionError("the fallback isolation was used")

    monkeypatch.setattr(driver, "isolate_roots", refuse)
    L, l, p = random_modules(rng, 12)
    legs = shrm.module_ik(L, l, p)
    r = shrm.module_fk_all(L, l, legs, certify=True)
    assert np.all(r.precision_bits == 64)
    assert np.all(r.count == shrm.module_fk_all(L, l, legs, engine="numpy").valid.sum(-1))


def test_a_branch_with_k_straddling_zero_is_undecided():
    """modes._branch: where 2 z c - s may be 0 (and g3 may be 0 there), sin lambda = dR /
    (sqrt 3 l k) is unbounded: the branch is "undecided" (more precision), never a mode."""
    with flint.ctx.workprec(64):
        z, c, s = flint.arb(0.5), flint.arb(0.6), flint.arb(0.6)  # k = 2 z c - s = 0
        e = (flint.arb(0.7), flint.arb(0.1), flint.arb(0, 1e-10))   # d so small that g3 holds 0
        assert cmodes._branch(flint, z, c, s, flint.arb(0.3), e) == "undecided"
        # k = 2 (0.5)(0.8) - 0.6 = 0.2, cos lambda = Q - c = 0 and dR = sqrt 3 l k: a mode, lambda = pi/2
        lr = flint.arb(0.7)
        k = 2 * flint.arb(0.5) * flint.arb(0.8) - flint.arb(0.6)
        dR = flint.arb(3).sqrt() * lr * k
        beta, lam = cmodes._branch(flint, flint.arb(0.5), flint.arb(0.8), flint.arb(0.6), flint.arb(0.8),
                                   (lr, dR, dR * dR))
        assert beta.overlaps(flint.arb.atan2(flint.arb(0.6), flint.arb(0.8))) and lam.overlaps(flint.arb.pi() / 2)


def test_a_refined_root_lies_in_its_old_box():
    """roots.refine_real_root: the sharper box is proven with its real interval inside the old
    box's (the same root), for boxes of either route: the Krawczyk route's (square) and flint's
    isolation's (exactly real, imaginary part 0: before, such a box never "contained" the square
    Krawczyk box, so every refinement after the fallback failed)."""
    p = flint.fmpz_poly([-2, 0, 1])
    square = croots.Root(flint.acb(flint.arb(1.4142, 1e-3), flint.arb(0, 1e-3)), 1, True)
    for old in [square] + [r for r in croots.isolate_roots(p, 64) if r.real]:
        new = croots.refine_real_root(p, old, 256)
        assert new is not None and new.real and old.box.real.contains(new.box.real)
        with flint.ctx.workprec(256):
            assert new.box.contains(flint.arb(2).sqrt()) or new.box.contains(-flint.arb(2).sqrt())
            assert float(new.box.real.rad()) < 1e-70
    # an old box that does not hold the root: no refinement (a root elsewhere is not this one)
    far = croots.Root(flint.acb(flint.arb(1.3, 0.05), flint.arb(0, 0.05)), 1, True)
    assert croots.refine_real_root(p, far, 128) is None


@pytest.mark.parametrize("r", [1.5, 1.25, 1.375, 1.625])
def test_equal_side_legs_with_w_one_half_on_branch_t(r):
    """r1 = r3 = r, L = 1, l = 1.25, r2 = 1.75: R2 = 1.5 + l**2 exactly, so P(w = 1/2) = 0 and
    w = 1/2 is a root of the branch polynomial G (degenerate.py: c = +-1/sqrt 3, kappa
    irrational).  The certified modes are the oracle's."""
    L, l, legs = 1.0, 1.25, [r, 1.75, r]
    oracle = exact_modes(L, l, *legs)
    cert = shrm.module_fk_all(L, l, legs, certify=True)
    got = cert.modes()[0]
    assert int(cert.count) == len(oracle.modes) == len(got)
    ref = np.array(sorted(oracle.modes))
    key = np.lexsort(got.T[::-1])
    np.testing.assert_allclose(got[key], ref, rtol=0, atol=1e-9)
    np.testing.assert_allclose(shrm.module_ik(L, l, got), np.tile(legs, (len(got), 1)), rtol=0, atol=1e-12)
    assert np.any(np.isclose(np.abs(got[:, 0]), np.sqrt(0.5), rtol=0, atol=1e-12))  # a w = 1/2 mode


def test_certified_result_is_frozen():
    r = shrm.module_fk_all(1.0, 0.7, [1.1, 1.3, 1.4], certify=True)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.count = 3


def _same_as_oracle(L, l, legs):
    oracle = exact_modes(L, l, *legs)
    cert = shrm.module_fk_all(L, l, legs, certify=True)
    got = cert.modes()[0]
    assert int(cert.count) == len(oracle.modes) == len(got)
    ref = np.array(sorted(oracle.modes))
    key = np.lexsort(got.T[::-1])
    d = np.abs(got[key] - ref)
    d[:, 1:] = np.abs(np.angle(np.exp(1j * (got[key][:, 1:] - ref[:, 1:]))))
    assert np.all(d <= 1e-9), d.max()
    np.testing.assert_allclose(shrm.module_ik(L, l, got), np.tile(legs, (len(got), 1)), rtol=0, atol=1e-12)
    return got


@pytest.mark.parametrize("scale", [1.0, 2.0, 0.5])
def test_a_triple_root_at_w_zero_of_branch_s(scale):
    """L = 1, l = 1/8, every leg 9/8 = L + l: F_-1(w) = -4 w**3 exactly (c0 = -1, P0 = 1/4; the
    only l for which the cubic has a triple root at 0).  _strip takes w out three times, down
    to a constant; the flat mode (0, pi, pi) among the oracle's 9."""
    got = _same_as_oracle(1.0 * scale, 0.125 * scale, [1.125 * scale] * 3)
    assert len(got) == 9 and np.any(np.all(np.abs(got - [0.0, np.pi, np.pi]) < 1e-12, -1))


def test_a_point_of_branch_t_with_kappa_minus_one():
    """L = 1, l = 1/2, every leg 3/2: G and N_-1 share the root w = 3/4 (found by an exact
    search of legs in steps of 1/32), a point of T with kappa = -1 that is a mode of S_-1; it
    is taken out of T by the gcd (counted once, not undecided)."""
    from shrm.modules.ups_ps_rps.certify import degenerate
    from shrm.modules.ups_ps_rps.certify.exact import exact_module
    em = exact_module(1.0, 0.5, [1.5, 1.5, 1.5])
    _, _, _, G, N = degenerate._polys(flint, em)
    assert G.gcd(N[-1])(flint.fmpq(3, 4)) == 0  # the premise
    _same_as_oracle(1.0, 0.5, [1.5, 1.5, 1.5])


def test_a_mode_where_the_line_touches_the_circle():
    """modes.mode_of_root where Eq. (7b)'s line touches the unit circle: both of its points are
    one, (c, s) = (-4/5, 3/5), both hold g3 = 0, and the mode is their union.  Exact data in
    units of L (no float legs reach a tangent exactly): l = 1/2, w = 9/16 (z = 3/4), R2 =
    49/16 (P = 5/4, |n|**2 = 25/16 = P**2: h = 0 exactly), cos lambda = Q - c = 0 (S =
    531/80), d = 3 l**2 (2 z c - s)**2 = 243/100, R1 + R3 = 143/40."""
    from shrm.modules.ups_ps_rps.certify.exact import ExactModule
    q = flint.fmpq
    dR = q(*(np.sqrt(243.0) / 10).as_integer_ratio())  # R3 - R1 (a float near sqrt(d); sl is near -1)
    R1 = (q(143, 40) - dR) / 2
    em = ExactModule(l=q(1, 2), R=(R1, q(49, 16), R1 + dR), S=q(531, 80), d=q(243, 100), ints=None)
    z, beta, lam = cmodes.mode_of_root(em, flint.arb(q(9, 16)), 64)
    with flint.ctx.workprec(64):
        assert z.overlaps(flint.arb(0.75)) and float(z.rad()) < 1e-15
        assert beta.overlaps(flint.arb.atan2(flint.arb(3) / 5, flint.arb(-4) / 5)) and float(beta.rad()) < 1e-6
        assert lam.overlaps(-flint.arb.pi() / 2) and float(lam.rad()) < 1e-6
