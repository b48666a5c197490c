"""3-RPS fk_all near (not at) a drop of the univariate's degree: two legs just above L + l, so
that legs 1 and 2 of the modes lie nearly flat in the base plane (theta_1 near pi, roots w =
tan^2(theta_1/2) ~ 8 / eps).  The numpy engine took p(w)'s top coefficients from circles up to
|w| = 4096 only; there c8 came out 22 % off and the real roots of two modes a complex pair: 0
modes where certify proves 4 (legs [2 + 2^-20, 2, 1] m, L = l = 1 m; the numba engine, whose
coefficients come from polynomial arithmetic, had them).  Such a module (a root with Re w >
RPS3_FAR_ROOT) is solved again from wider circles (fk_all._far_roots).  Oracle: certify=True."""
import numpy as np
import pytest

from shrm.modules.rps3.fk_all import fk_all
from shrm.modules.rps3.geometry import ik
from shrm.tolerances import RESIDUAL_TOL_DEFAULT


def _modules():
    """Two legs at or just above L + l (L = l = 1 m and L = 1, l = 0.5 m), the third shorter:
    the 9 that the numpy engine had wrong before and right after, of 315 modules with two legs
    at L + l + (eps, 0), (eps, eps) or (-eps, 0) in each position, eps = 2^-10, 2^-15 .. 2^-40,
    (L, l, third leg) = (1, 1, 1), (1, 0.5, 0.7), (0.75, 1.25, 1.5), (1.5, 0.75, 2.5), (1, 1.5, 3)
    m, counts (upright, twisted) against certify (the commit that added this test)."""
    e = [2.0 ** -k for k in (20, 25, 30, 35, 40)]
    rows = [(1.0, 1.0, [2 + e[0], 2, 1]), (1.0, 1.0, [2, 1, 2 + e[0]]), (1.0, 1.0, [2 + e[0], 1, 2 + e[0]]),
            (1.0, 1.0, [2 + e[1], 1, 2 + e[1]]), (1.0, 0.5, [1.5 + e[1], 1.5, 0.7])]
    rows += [(1.0, 0.5, [1.5, 0.7, 1.5 + x]) for x in e[1:]]
    return (np.array([r[0] for r in rows]), np.array([r[1] for r in rows]), np.array([r[2] for r in rows], float))


def test_legs_just_above_L_plus_l_have_the_certified_modes():
    # before: numpy fewer modes than certify on each (e.g. 0 of 4 at legs [2 + 2^-20, 2, 1]);
    # on all 315: numpy 60 wrong before (26 with no mode), 51 after (12), none newly wrong
    pytest.importorskip("flint")
    L, l, legs = _modules()
    res = fk_all(L, l, legs, engine="numpy")
    for i in range(len(L)):
        cert = fk_all(L[i], l[i], legs[i], certify=True)
        assert (res.valid[i].sum(), res.twisted[i].sum()) == (cert.valid.sum(), cert.twisted.sum()), (i, legs[i])
        for fam, key, sign in (("valid", "poses", 1.0), ("twisted", "twisted_poses", -1.0)):
            P, C = getattr(res, key)[i][getattr(res, fam)[i]], getattr(cert, key)[getattr(cert, fam)]
            if P.size:
                assert np.max(np.abs(ik(L[i], sign * l[i], P) - legs[i])) <= RESIDUAL_TOL_DEFAULT
                assert np.max(np.min(np.abs(P[:, None] - C[None]).max(-1), -1)) < 1e-6, (i, fam, legs[i])
