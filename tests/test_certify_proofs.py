"""The proof steps of the certified path, each against a case that a weaker step would pass:
the Krawczyk test proves a root only when K(X) lies in the interior of X (an enclosure that
merely overlaps X proves nothing), and a reported radius is rounded outward (the ball lies
within it, exactly, not just within its float rounding)."""
import numpy as np
import pytest

flint = pytest.importorskip("flint")
from shrm.modules.ups_ps_rps.certify.driver import _floats  # noqa: E402
from shrm.modules.ups_ps_rps.certify.roots import krawczyk, validate_float_roots  # noqa: E402


def _x2_minus_2():
    p = flint.acb_poly(flint.fmpz_poly([-2, 0, 1]))
    return p, p.derivative()


def test_krawczyk_refuses_a_box_whose_enclosure_only_overlaps_it():
    """p = x**2 - 2 on the box of half-width 0.38 about 1: X = [0.62, 1.38] (+ the same
    imaginary width) holds no root (sqrt 2 = 1.414...), and K(X) = 1.5 - (X - 1)**2 reaches
    down to about 1.21 < 1.38: K(X) overlaps X, it is not inside it.  No root is proven."""
    p, dp = _x2_minus_2()
    with flint.ctx.workprec(64):
        m = flint.acb(1)
        X = flint.acb(flint.arb(1, 0.38), flint.arb(0, 0.38))
        y = flint.acb(0.5)
        K = m - y * p(m) + (1 - y * dp(X)) * (X - m)
        assert K.overlaps(X) and not X.contains_interior(K)  # the premise
        assert not X.contains(flint.arb(2).sqrt()) and not X.contains(-flint.arb(2).sqrt())
        assert krawczyk(flint, p, dp, m, 0.38, True) is None
        assert krawczyk(flint, p, dp, m, 0.38, False) is None


def test_krawczyk_proves_a_box_with_its_root_inside():
    p, dp = _x2_minus_2()
    with flint.ctx.workprec(64):
        X = krawczyk(flint, p, dp, flint.acb(1.4), 0.05, True)
        assert X is not None and X.contains(flint.arb(2).sqrt())


@pytest.mark.parametrize("seed", range(3))
def test_validated_boxes_hold_their_roots(seed):
    """validate_float_roots on polynomials with known integer roots and perturbed seeds:
    every proven box holds exactly its true root."""
    rng = np.random.default_rng(seed)
    roots = rng.choice(np.arange(-40, 41), 8, replace=False)
    p = flint.fmpz_poly([1])
    for r in roots:
        p *= flint.fmpz_poly([-int(r), 1])
    seeds = roots + rng.uniform(-1e-9, 1e-9, 8)
    got = validate_float_roots(p, seeds.astype(complex), 64)
    assert got is not None and len(got) == 8
    for r in roots:
        assert sum(b.box.contains(flint.acb(int(r))) for b in got) == 1


@pytest.mark.parametrize("prec", [64, 128, 256])
def test_reported_radius_is_rounded_outward(prec):
    """_floats on balls whose mids carry more bits than a float (the precision of the proof)
    and radii of 30 bits far below them: the distance from the reported float to the ball's
    far end is then no float, and rounded to the nearest float (or down) it falls short of the
    ball for about half of them.  Each reported radius must hold the whole ball, exactly."""
    rng = np.random.default_rng(prec)
    misses = 0
    with flint.ctx.workprec(prec):
        for _ in range(200):
            mids = [flint.arb(flint.fmpq(int(rng.integers(1, 2**62)) * 2**(prec - 62) + int(rng.integers(0, 2**50)),
                                         2**prec)) * s for s in (1.3, 0.7, -0.9)]
            rads = [float(r) for r in 10.0 ** rng.uniform(-40, -18, 3)]
            balls = tuple(flint.arb(m.mid(), r) for m, r in zip(mids, rads))
            for L in (1.0, 0.75):
                (Z, b, lam), rad = _floats(balls, L, prec)
                misses += not _exactly_within(balls[0], Z, rad, L)
                misses += (not _exactly_within(balls[1], b, rad)) + (not _exactly_within(balls[2], lam, rad))
    assert misses == 0


def _exactly_within(ball, f, rad, L=1.0):
    """ball (arb, units of L) within [f/L - rad, f/L + rad] (floats), decided exactly (with
    f/L rounded in the direction that makes the test harder: 2000 bits is exact here)."""
    with flint.ctx.workprec(2000):
        lo = ball.mid() - ball.rad()
        hi = ball.mid() + ball.rad()
        c = flint.arb(f) / flint.arb(L)
        return bool(hi - c.upper() <= flint.arb(rad)) and bool(c.lower() - lo <= flint.arb(rad))
