"""3-RPS fk_all where the univariate in t1 = tan(theta_1/2) loses its degree, and sizes out of
range.  The leading coefficient of P(t1) is 2304 r2^4 r3^4 Q+^2 Q-^2 (Q+-, quartics in the
legs; sympy, Res_t2 of the sides' t1^2 parts), zero e.g. at two legs equal to L + l (the legs 1
and 2 can lie flat in the base plane, theta_1 = theta_2 = pi).  With dyadic data the compiled
engine's coefficient is then exactly 0 and it returned no mode at all (fk_all._degree_drops:
the module is solved relabelled, or from the univariate of lower degree, flagged).  Oracle:
certify=True (its own exact univariate, relabelled where the degree drops)."""
import warnings

import numpy as np
import pytest

from shrm.errors import ShrmError
from shrm.modules.rps3.fk_all import fk_all
from shrm.modules.rps3.geometry import ik
from shrm.tolerances import RESIDUAL_TOL_DEFAULT

ENGINES = ["numpy", "numba"]


def _engine(engine):
    if engine == "numba":
        pytest.importorskip("numba")
    return engine


def _degenerate(n=15, seed=7):
    """Dyadic modules with two legs equal to L + l (in every position), the third random."""
    rng = np.random.default_rng(seed)
    L = rng.integers(512, 2048, n) / 1024
    l = L * rng.integers(256, 1600, n) / 1024
    legs = np.stack([L + l, L + l, L * rng.integers(512, 3000, n) / 1024], -1)
    for k in range(n):
        legs[k] = np.roll(legs[k], k % 3)
    return L, l, legs


def _reproduce(res, L, l, legs):
    for i in range(len(L)):
        for tw, P in ((False, res.poses[i][res.valid[i]]), (True, res.twisted_poses[i][res.twisted[i]])):
            if P.size:
                err = np.max(np.abs(ik(L[i], -l[i] if tw else l[i], P) - legs[i]))
                assert err <= RESIDUAL_TOL_DEFAULT * 2.0 ** np.round(np.log2(L[i])), (i, tw, err)


@pytest.mark.parametrize("engine", ENGINES)
def test_two_legs_at_L_plus_l_have_the_certified_modes(engine):
    # before: the numba engine gave 0 modes on 5 of these 15 (its leading coefficient exactly 0;
    # on 60 such modules, 36 of them certified: 11 wrong before, 0 after; numpy 0 and 0)
    pytest.importorskip("flint")
    L, l, legs = _degenerate()
    res = fk_all(L, l, legs, engine=_engine(engine))
    _reproduce(res, L, l, legs)
    for i in range(len(L)):
        try:
            cert = fk_all(L[i], l[i], legs[i], certify=True)
        except ShrmError:          # a singular mode there (the count changes across it): flagged
            assert not res.count_certain[i]
            continue
        assert res.count[i] == cert.count, (i, res.count[i], cert.count)


@pytest.mark.parametrize("engine", ENGINES)
def test_three_legs_at_L_plus_l_give_the_upright_modes_flagged(engine):
    # every labelling loses the degree (the twisted mode theta = (pi, pi, pi) lies flat, singular);
    # the 8 upright modes of the finite roots (the numpy engine's before: numba gave 0), flagged
    L, l = np.array([1.0]), np.array([0.5])
    legs = np.full((1, 3), 1.5)
    res = fk_all(L, l, legs, engine=_engine(engine))
    assert res.valid.sum() == 8 and not res.count_certain[0]
    home = np.sqrt(1.5 ** 2 - 0.25)
    assert np.min(np.abs(res.poses[0][res.valid[0]] - [home, 0.0, 0.0]).max(-1)) < 1e-12
    _reproduce(res, L, l, legs)
    # the source of 8: certify cannot decide at this singular point, but just below and just above
    # it (legs 1.5 -/+ 2^-30 m) it proves 8 upright modes (and 0, resp. 8, twisted ones)
    pytest.importorskip("flint")
    for d in (-2.0 ** -30, 2.0 ** -30):
        cert = fk_all(L, l, legs + d, certify=True)
        assert int(cert.count[0]) - int(np.asarray(cert.twisted)[0].sum()) == 8, d


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("L, l, legs", [(1.0, 1e300, [1.0, 1.2, 1.3]), (1e300, 1e300, [1e300] * 3),
                                        (1.0, 1e7, [1.0, 1.2, 1.3]), (1.0, 1.0, [1.0, 1e-7, 1.0])])
def test_sizes_out_of_range_give_one_error_and_no_warning(engine, L, l, legs):
    # before: l = 1e300 printed a numpy overflow RuntimeWarning, then a LinAlgError
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ShrmError, match=r"^rps3 fk_all: (L = .* every length must be at most 2.04e\+90 m|"
                                            r"(l|legs) = .* against L = .* is out of proportion)") as e:
            fk_all(L, l, legs, engine=_engine(engine))
    assert "\n" not in str(e.value)
