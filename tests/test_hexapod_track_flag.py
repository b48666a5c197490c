"""The compiled hexapod tracking's near-singularity flag (sigma_min < sing_tol, decided without
sigma_min where it can be: shrm.modules.hexapod._kernels.sigma._above) is that of numpy's SVD,
on poses whose sigma_min spans 1e-1 .. 1e-9, with thresholds just below and just above each;
and the sigma_min it computes when read is numpy's."""
import pickle

import numpy as np
import pytest

from hexapod_fixtures import assembler, dietmaier, random_poses
from shrm.engine import numba_available
from shrm.modules.hexapod import geometry
from shrm.modules.hexapod.jacobian import leg_sigma_min
from shrm.modules.hexapod.module import Hexapod

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') is not installed")

#: 1.  Thresholds sing_tol = sigma_min (1 -/+ GAP) about each pose's sigma_min (numpy's SVD): at
#: sigma_min 4e-10 the gap (4e-16) is still above the disagreement of two SVDs of these
#: O(1)-normed Jacobians (a few eps |Js|_2 ~ 1e-16 absolute; measured: below 3e-17 here).
GAP = 1e-6
#: the scale of the joints' non-affine offset of a near-singular design (its sigma_min ~ 0.04 alpha)
ALPHAS = (1e-1, 1e-3, 1e-5, 1e-6, 1e-7, 1e-8)
#: fixed thresholds besides: the default, the width of the Cholesky test's band, an O(1) one
FIXED = (1e-8, 1e-7, 4e-7, 1e-6, 1e-3, 0.05)


def _near_singular(alpha):
    """The semi-regular base joints as platform joints too, offset in plane by alpha times a
    fixed non-affine pattern (alpha = 0: singular at every pose): sigma_min ~ 0.04 alpha."""
    base = geometry.semi_regular(0.2, 12.0)
    d = 0.2 * np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [1, 1, 0], [-1, 1, 0]])
    return Hexapod(base=base, platform=base + alpha * d)


def _cases(rng):
    """(module, poses (n, 6)): the two designs of the tests and the near-singular ones."""
    out = [(assembler(), random_poses(rng, 6, 0.27, tilt=0.25, shift=0.03)),
           (dietmaier(), random_poses(rng, 6, 0.8, tilt=0.25, shift=0.03))]
    return out + [(_near_singular(a), random_poses(rng, 3, 0.3, tilt=0.1, shift=0.02)) for a in ALPHAS]


def _flag_is_the_svds(m, legs, start, tau):
    """The poses' flags at sing_tol = tau (scalar or (n,)) against numpy's SVD at the poses
    returned: converged(tau) == converged(0) and sigma_min >= tau; returns the SVD's sigma_min."""
    free = m.fk_track(legs, start, sing_tol=0.0, engine="numba")
    svd = leg_sigma_min(m.base, m.platform, m.size, free.poses)
    tau = np.where(np.isfinite(tau), tau, FIXED[0]) * np.ones(svd.shape)  # (where Newton failed: NaN)
    got = np.array([m.fk_track(legs[i], start[i], sing_tol=float(tau[i]), engine="numba").converged
                    for i in range(len(svd))])
    want = free.converged & (svd >= tau)
    assert np.array_equal(got, want), (m.size, svd[got != want], tau[got != want])
    return svd


def test_the_compiled_flag_is_numpy_svds_across_the_threshold(rng):
    spread = []
    for m, x in _cases(rng):
        legs = m.ik(x)
        for start in (x, x + rng.uniform(-1e-3, 1e-3, x.shape)):
            svd = _flag_is_the_svds(m, legs, start, FIXED[0])
            for tau in (svd * (1 - GAP), svd * (1 + GAP)) + FIXED[1:]:
                _flag_is_the_svds(m, legs, start, tau)
            spread.append(svd)
    spread = np.concatenate(spread)
    assert np.isfinite(spread).mean() > 0.9
    # the sample spans both sides of every fixed threshold, the near-singular poses included
    assert np.nanmin(spread) < 1e-9 and np.nanmax(spread) > 0.05 and np.sum(spread < 4e-7) >= 6


def test_sigma_min_read_from_the_compiled_result_is_numpys(rng):
    m = Hexapod.stack([assembler(), dietmaier(), _near_singular(1e-5)])
    x = np.stack([random_poses(rng, 4, h, tilt=0.2, shift=0.02) for h in (0.27, 0.8, 0.3)], 1)  # (4, 3, 6)
    res = m.fk_track(m.ik(x), x + 1e-3, engine="numba")
    ref = leg_sigma_min(m.base, m.platform, m.size, res.poses)
    again = pickle.loads(pickle.dumps(res))                      # before the first read: it computes
    assert np.array_equal(again.sigma_min, res.sigma_min) and np.array_equal(again.poses, res.poses)
    assert res.sigma_min.shape == (4, 3) and np.abs(res.sigma_min - ref).max() < 1e-13
    assert np.isnan(m.fk_track(m.ik(x), x, sing_tol=0.0, engine="numba").sigma_min).all()
