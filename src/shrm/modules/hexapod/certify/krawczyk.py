"""The Krawczyk test in midpoint-radius double arithmetic with outward rounding, vectorised over
approximate solutions (docs/hexapod-certify.md, "The test").

For a point m in C^8 and an approximate inverse Y of J(m), the Newton-like map T(x) = x - Y F(x)
satisfies, on the polydisc X = {|x_l - m_l| <= rho}, componentwise

    |T(x) - m| <= a + c rho + h rho^2,
    a = |Y F(m)|,  c = |I - Y J(m)| 1,  h = |Y| H 1,

where H bounds the (constant) second derivatives: |J(x) - J(m)| <= rho H.  When the right side
is below rho in every row, T maps X into X and is a contraction there (its Lipschitz constant is
at most max(c + h rho) < 1), Y is nonsingular (|I - Y J(m)| < 1), so X holds exactly one
solution of F, and J is nonsingular at it.  a, c, h are computed as upper bounds: each float
evaluation plus HEXAPOD_CERTIFY_ROUNDING times its absolute evaluation, every result rounded
outward (:func:`round_up`).
"""
import numpy as np

from ..tolerances import (
    HEXAPOD_CERTIFY_RADIUS_FACTOR,
    HEXAPOD_CERTIFY_ROUNDING,
    HEXAPOD_CERTIFY_TINY,
)
from .evaluate import jacobian, norm_e, residual

MU = HEXAPOD_CERTIFY_ROUNDING


def round_up(x):
    """An upper bound of a nonnegative quantity computed as x in round-to-nearest."""
    return x * (1 + MU) + HEXAPOD_CERTIFY_TINY


def bounds(sy, m):
    """(a, c, h) (k, 8) each: upper bounds of |Y F(m)|, |I - Y J(m)| 1 and |Y| H 1 at the points
    m (k, 8); rows where J(m) is singular get +inf."""
    F, Fabs = residual(sy, m), residual(sy, m, absolute=True)
    J, Jabs = jacobian(sy, m), jacobian(sy, m, absolute=True)
    with np.errstate(all="ignore"):
        try:
            Y = np.linalg.inv(J)
        except np.linalg.LinAlgError:
            Y = np.stack([_inv_or_nan(A) for A in J])
    aY = np.abs(Y)
    a = round_up(np.einsum("kil,kl->ki", aY, round_up(np.abs(F) + MU * Fabs)))
    eye = np.eye(8)
    C = np.abs(eye - Y @ J) + MU * (eye + aY @ np.abs(J)) + aY @ (MU * Jabs)
    c = round_up(np.sum(round_up(C), 2))
    H = round_up(jacobian(sy, np.ones((1, 8)), absolute=True, linear_only=True)[0])
    h = round_up(np.sum(round_up(aY @ H), 2))
    bad = ~np.all(np.isfinite(Y), axis=(1, 2))
    for z in (a, c, h):
        z[bad] = np.inf
    return a, c, h


def _inv_or_nan(A):
    """inv(A), or NaN where A is singular."""
    try:
        return np.linalg.inv(A)
    except np.linalg.LinAlgError:
        return np.full_like(A, np.nan)


def holds(a, c, h, rho):
    """Whether a + c rho + h rho^2 < rho in every row (bool (k,)), rho (k,)."""
    r = rho[:, None]
    with np.errstate(all="ignore"):
        return np.all(round_up(a + round_up(c * r) + round_up(h * r * r)) < r, axis=1) & (rho > 0)


def radius(a, c, h):
    """A radius rho (k,) to test: HEXAPOD_CERTIFY_RADIUS_FACTOR times the step bound max a / (1 - max c)."""
    cm = np.max(c, 1)
    with np.errstate(all="ignore"):
        rho = HEXAPOD_CERTIFY_RADIUS_FACTOR * np.max(a, 1) / (1 - cm)
    return np.where(cm < 1, np.maximum(rho, 2 * HEXAPOD_CERTIFY_TINY), np.inf)


def norm_nonzero(m, rho):
    """Whether N = e.e is provably nonzero on the boxes (bool (k,)): |N(m)| beyond its rounding
    error plus the variation sum_l (2 |m_l| rho + rho^2) over the box."""
    N, Nabs = norm_e(m), norm_e(m, absolute=True)
    var = np.sum(2 * np.abs(m[:, :4]) * rho[:, None] + rho[:, None] ** 2, 1)
    return np.abs(N) * (1 - MU) > round_up(MU * Nabs + round_up(var))


def certify(sy, m):
    """(ok (k,) bool, rho (k,), (a, c, h)) of the Krawczyk test at the points m (k, 8)."""
    a, c, h = bounds(sy, m)
    rho = radius(a, c, h)
    ok = holds(a, c, h, rho) & norm_nonzero(m, rho)
    return ok, np.where(ok, rho, np.nan), (a, c, h)
