"""Every real 3-RPS mode fk_all reports reproduces its legs to 1e-12 relative, both engines:
|ik(mode) - legs| / legs on 1000 random modules and on 120 near-singular ones (two real modes
nearly meeting, tests/test_rps3_oracle.py), for the upright and the twisted modes (ik with -l)."""
import numpy as np
import pytest

from shrm.modules.rps3.fk_all import fk_all
from shrm.modules.rps3.geometry import ik
from test_rps3_oracle import dyadic_modules, near_singular_modules

#: 1 (|ik(mode) - legs| / legs).  The acceptance bound: ~4500 eps, far above the rounding of ik
#: (a few eps) and below what one Newton step short of the floor leaves (1e-11 before the fix).
LEG_REPRODUCTION = 1e-12


@pytest.fixture(scope="module")
def near_singular():
    mods = near_singular_modules(120, seed=11)
    return (np.array([m[0] for m in mods]), np.array([m[1] for m in mods]), np.array([m[2] for m in mods]))


def worst_leg_error(L, l, legs, engine):
    """max over modules and reported modes of max_j |ik(mode)_j - legs_j| / legs_j."""
    res = fk_all(L, l, legs, engine=engine)
    worst = 0.0
    for poses, ok, sign in ((res.poses, res.valid, 1.0), (res.twisted_poses, res.twisted, -1.0)):
        i, k = np.nonzero(ok)
        err = np.abs(ik(L[i], sign * l[i], poses[i, k]) - legs[i]) / legs[i]
        worst = max(worst, float(err.max(initial=0.0)))
    return worst, int(res.count.sum())


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_random_modes_reproduce_their_legs(engine):
    if engine == "numba":
        pytest.importorskip("numba")
    L, l, legs = dyadic_modules(np.random.default_rng(41), 1000)
    worst, n = worst_leg_error(L, l, legs, engine)
    assert n > 3000 and worst <= LEG_REPRODUCTION, worst


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_near_singular_modes_reproduce_their_legs(near_singular, engine):
    if engine == "numba":
        pytest.importorskip("numba")
    worst, n = worst_leg_error(*near_singular, engine)
    assert n > 300 and worst <= LEG_REPRODUCTION, worst
