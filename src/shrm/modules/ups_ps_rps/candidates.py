"""Back-substitution of a real root Z to (beta, lambda) candidates (Eqs. 7a-7b, corrected).

For a real root Z of the FK polynomial, Eq. (7b) is the line -2 l c + 2 l Z s = P in the
(c, s) = (cos beta, sin beta) plane (lengths in units of L): it meets the unit circle in two
points, the two beta branches.  For each, cos(lambda) = Q - cos(beta), and sin(lambda)
comes from Eq. (7a) and from +/- sqrt(1 - cos(lambda)**2): six candidates per root, of which
Newton polishes the best (docs/derivation.md).

Written once for both engines (:mod:`shrm.numerics.primitives`): :func:`candidates_cs` and
:func:`candidate_residual_cs` are run by numpy on arrays here and compiled by the kernels
(:mod:`._kernels.candidates`), operation for operation the same.
"""
import numpy as np

from ...numerics.primitives import atan2, fmax, fmin, isfinite, select, sqrt
from .conventions import SQRT3
from .ik import legs_squared_cs
from .polish import residual_sq_cs


def _beta_branch_cs(p00, p01, h, u0, u1, Q, z, lr, R1, R3, sg):
    """One beta branch (sg = +1 or -1) of the line meeting the unit circle: (cos beta, sin
    beta, cos lambda (clipped to [-1, 1]), sin lambda from Eq. (7a) (clipped; 0 where it is
    not defined), sqrt(1 - cos(lambda)**2))."""
    c = p00 + sg * h * u0
    s = p01 + sg * h * u1
    nm = sqrt(c * c + s * s)
    c = c / nm
    s = s / nm
    cl = fmin(fmax(Q - c, -1.0), 1.0)
    den = SQRT3 * lr * (2 * z * c - s)
    sla = select(den != 0.0, (R3 - R1) / select(den != 0.0, den, 1.0), np.nan)  # no division by zero
    sla = select(isfinite(sla), fmin(fmax(sla, -1.0), 1.0), 0.0)
    slb = sqrt(1 - cl * cl)
    return c, s, cl, sla, slb


def candidates_cs(L, l, r1, r2, r3, Z):
    """Both beta branches of a real root Z (m) of a module (L, l, legs r1..r3 in m): the ten
    values (c, s, cl, sla, slb) of branch +1, then of branch -1 (see :func:`_beta_branch_cs`).
    The candidates of a branch are (c, s) with lambda from (cl, sla), (cl, slb), (cl, -slb)."""
    L2 = L * L
    R1 = r1 * r1 / L2
    R2 = r2 * r2 / L2
    R3 = r3 * r3 / L2
    lr = l / L
    z = Z / L
    P = R2 - z * z - 1 - lr * lr
    n0 = -2 * lr
    n1 = 2 * lr * z  # (n0, n1): the normal of the line in (c, s)
    nn = n0 * n0 + n1 * n1
    p00 = n0 * (P / nn)
    p01 = n1 * (P / nn)
    h = sqrt(fmax(1 - P * P / nn, 0.0))
    sq = sqrt(nn)
    u0 = -n1 / sq
    u1 = n0 / sq
    Q = (3 * (z * z + 1 + lr * lr) - (R1 + R2 + R3)) / (3 * lr)
    cp, sp, clp, slap, slbp = _beta_branch_cs(p00, p01, h, u0, u1, Q, z, lr, R1, R3, 1.0)
    cm, sm, clm, slam, slbm = _beta_branch_cs(p00, p01, h, u0, u1, Q, z, lr, R1, R3, -1.0)
    return cp, sp, clp, slap, slbp, cm, sm, clm, slam, slbm


def candidate_residual_cs(L, l, r1, r2, r3, Z, c, s, cl, sl):
    """A candidate (Z m; c, s = cos, sin beta; cl, sl = unnormalised cos, sin lambda): the
    normalised (cos lambda, sin lambda) ((1, 0) where both vanish) and the candidate's leg
    residual max_j |r_j(pose) - r_j| (m)."""
    hl = sqrt(cl * cl + sl * sl)
    pos = hl > 0.0
    hs = select(pos, hl, 1.0)  # no division by zero
    ccl = select(pos, cl / hs, 1.0)
    csl = select(pos, sl / hs, 0.0)
    q1, q2, q3 = legs_squared_cs(L, l, Z, c, s, ccl, csl)
    return ccl, csl, residual_sq_cs(q1, q2, q3, r1, r2, r3)


def candidate_table(L, l, legs, Z):
    """The six candidates of real roots Z (m), shape (...,), of modules L, l (...,), legs
    (..., 3): (c, s, ccl, csl, residual), each (..., 6), in the kernels' order (branch +1 with
    lambda from Eq. 7a, +sqrt, -sqrt, then branch -1 likewise); (ccl, csl) normalised."""
    L, l, Z = (np.asarray(x, dtype=float) for x in (L, l, Z))
    legs = np.asarray(legs, dtype=float)
    r1, r2, r3 = legs[..., 0], legs[..., 1], legs[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        cp, sp, clp, slap, slbp, cm, sm, clm, slam, slbm = candidates_cs(L, l, r1, r2, r3, Z)
        c = np.stack([cp, cp, cp, cm, cm, cm], -1)
        s = np.stack([sp, sp, sp, sm, sm, sm], -1)
        cl = np.stack([clp, clp, clp, clm, clm, clm], -1)
        sl = np.stack([slap, slbp, -slbp, slam, slbm, -slbm], -1)
        ccl, csl, res = candidate_residual_cs(L[..., None], l[..., None], r1[..., None], r2[..., None], r3[..., None],
                                              Z[..., None], c, s, cl, sl)
    return c, s, ccl, csl, res


def _candidates(L, l, legs, Z):
    """Back-substitution candidates for real Z (m), shape (...,) -> poses (..., 6, 3)
    (Z, beta, lambda), in the order of :func:`candidate_table`."""
    c, s, ccl, csl, _ = candidate_table(L, l, legs, Z)
    Zc = np.broadcast_to(np.asarray(Z, dtype=float)[..., None], c.shape)
    return np.stack([Zc, atan2(s, c), atan2(csl, ccl)], -1)
