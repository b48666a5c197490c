"""The compiled end-point processing of the 6-UPS forward kinematics (shrm.modules.hexapod.fk._post)
against the numpy Study maps it replaces in fk_all (shrm.modules.hexapod.fk.study)."""
import numpy as np

from shrm.modules.hexapod.fk import _post as Q
from shrm.modules.hexapod.fk.study import normalised, pose_from_study, rotation, study_from_pose
from shrm.modules.hexapod.tolerances import HEXAPOD_FK_LEG_RTOL
from shrm.modules.hexapod.designs import DIETMAIER_BASE, DIETMAIER_PLATFORM


def _end_points(rng):
    """Random complex Study parameters (8, 8): generic rows, one at infinity (e.e = 0), one
    whose leading real part is negative, one with a zero leading real part."""
    X = rng.standard_normal((8, 8)) + 1j * rng.standard_normal((8, 8))
    X[1, :4] = [1.0, 1j, 0.0, 0.0]                  # e.e = 0
    X[2, 0] = -3.0 + 0.5j
    X[3, 0] = 0.25j
    return X


def test_classify_normalises_as_the_numpy_study_map():
    X = _end_points(np.random.default_rng(0))
    xn, status = np.empty_like(X), np.empty(8, np.int8)
    Q.classify(X, np.ones(8), np.ones(8), xn, status)
    ref, ratio = normalised(X)
    np.testing.assert_allclose(xn, ref, rtol=0, atol=1e-14)
    assert (status == np.where(ratio < 1e-12, Q.AT_INFINITY, Q.REGULAR)).all() and status[1] == Q.AT_INFINITY


def test_classify_flags_stalled_and_singular_paths():
    X = _end_points(np.random.default_rng(1))
    xn, status = np.empty_like(X), np.empty(8, np.int8)
    Q.classify(X, np.r_[0.5, 1.0, 1.0, 0.995, np.ones(4)], np.r_[1.0, 1.0, 1e-12, np.ones(5)], xn, status)
    assert list(status[:4]) == [Q.FAILED, Q.AT_INFINITY, Q.SINGULAR, Q.SINGULAR]


def test_poses_are_the_numpy_poses_of_the_study_parameters():
    rng = np.random.default_rng(2)
    q = rng.standard_normal((5, 4)) + 0.1j * rng.standard_normal((5, 4))
    q /= np.sqrt((q * q).sum(-1, keepdims=True))
    x = study_from_pose(q, rng.standard_normal((5, 3)) + 0j)
    status = np.zeros(5, np.int8)
    status[4] = Q.AT_INFINITY
    s, ca, cb = 0.75, np.array([0.1, -0.2, 0.3]), np.array([0.05, 0.0, -0.4])
    qo, po = np.empty((5, 4), complex), np.empty((5, 3), complex)
    Q.poses(x, status, s, ca, cb, qo, po)
    qr, pr = pose_from_study(x)
    pr = s * pr + ca - np.einsum("nij,j->ni", rotation(np.where(status[:, None] == Q.AT_INFINITY, 0, qr)), cb)
    np.testing.assert_allclose(qo[:4], qr[:4], rtol=0, atol=1e-15)
    assert np.isnan(qo[4]).all()
    np.testing.assert_allclose(po, pr, rtol=0, atol=1e-14)


def test_the_real_polish_brings_a_nearby_pose_to_its_legs():
    q = np.array([0.9, 0.1, -0.2, 0.3])
    q /= np.linalg.norm(q)
    p = np.array([0.05, -0.1, 0.8])
    legs = np.linalg.norm(DIETMAIER_PLATFORM @ rotation(q).T + p - DIETMAIER_BASE, axis=1)
    qs, ps = -(q + 1e-4 * np.array([1.0, -2.0, 0.5, 1.0])), p + 1e-4   # off, and of the other sign
    err = Q.polish(DIETMAIER_BASE, DIETMAIER_PLATFORM, legs, qs, ps)
    assert err <= HEXAPOD_FK_LEG_RTOL and qs[0] > 0
    np.testing.assert_allclose(qs, q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ps, p, rtol=0, atol=1e-12)
