"""The compiled kernels (numba, extra 'fast') against the numpy reference path, and the
engine switch.  Skipped only when numba is truly absent."""
import pathlib
import sys

import numpy as np
import pytest

import shrm
from conftest import random_modules
from independent_fk import sweep_modes
from shrm import engine as _engine, module_fk_all, module_fk_track, module_ik
from shrm.modules.ups_ps_rps._engine import kernels as _ups_kernels
from shrm.errors import MissingExtraError, ShrmError
from shrm.numerics.angles import _wrap
from shrm.modules.ups_ps_rps.polynomial import polynomial_coefficients

numba = pytest.importorskip("numba")
from shrm.modules.ups_ps_rps import _kernels  # noqa: E402
from shrm.numerics._kernels import linalg as _linalg_kernels  # noqa: E402
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "derivation"))
import kernel_coeffs as _kernels_gen  # noqa: E402


def _wrapdist(a, b, L):
    return np.maximum(np.abs(a[..., 0] - b[..., 0]) / L, np.abs(_wrap(a[..., 1:] - b[..., 1:])).max(-1))


def test_generated_lane_coefficients_are_in_sync():
    # _generated/kernel_coeffs.py is generated from resultant_coeffs.py by derivation/kernel_coeffs.py
    assert _kernels_gen.TARGET.read_text() == _kernels_gen.source()


def test_kernel_coefficients_equal_numpy(rng):
    L, l, p = random_modules(rng, 500)
    legs = module_ik(L, l, p)
    out = np.full((500, 13), np.nan)  # (not np.empty: its memory may hold the right numbers already)
    _kernels.coefficients(L, l, legs, out)
    ref = polynomial_coefficients(L, l, legs)
    # same expressions; powers (l**12, ...) are evaluated differently, and the sums cancel
    assert np.all(np.abs(out - ref) <= 1e-11 * np.abs(ref).max(-1, keepdims=True))


def test_kernel_modes_equal_numpy_modes(rng):
    # the same modes (count and values), and the same slots, as the numpy path
    L, l, p = random_modules(rng, 1500)
    legs = module_ik(L, l, p)
    a = module_fk_all(L, l, legs, engine="numba")
    b = module_fk_all(L, l, legs, engine="numpy")
    for k in range(len(L)):
        ma, ra = a.modes(k)
        mb, _ = b.modes(k)
        assert len(ma) == len(mb), k
        assert np.all(_wrapdist(ma, mb, L[k]) < 1e-9), k
        assert np.all(ra <= 1e-10)
    assert np.all(np.isnan(a.poses[~a.valid])) and np.all(np.isnan(a.residual[~a.valid]))
    # roots: conjugate pairs exact, real roots real, each root near the companion eigenvalue
    d = np.abs(a.roots[:, :, None] - b.roots[:, None, :]).min(-1)
    assert np.median(d / L[:, None]) < 1e-12
    assert np.all(d / L[:, None] < 1e-4)


@pytest.mark.parametrize("L,l,legs", [
    (1.0, 0.8, [1.2, 1.2, 1.2]),     # home pose, all legs equal
    (1.0, 0.8, [1.1, 1.3, 1.1]),     # r1 = r3
    (0.5, 0.5, [0.3, 0.9, 0.3]),     # L = l, r1 = r3
    (1.0, 0.8, [0.1, 3.0, 0.1]),     # no real mode
])
def test_kernel_degenerate_data_equal_numpy(L, l, legs):
    a = module_fk_all(L, l, legs, engine="numba")
    b = module_fk_all(L, l, legs, engine="numpy")
    ma, ra = a.modes()
    mb, _ = b.modes()
    assert len(ma) == len(mb)
    for q in mb:  # as sets: modes of equal Z (lambda -> -lambda when r1 = r3) may swap order
        assert np.min(_wrapdist(ma, q[None, :], L)) < 1e-9
    assert np.all(ra <= 1e-10)
    for q in sweep_modes(L, l, legs):
        assert np.min(_wrapdist(ma, q[None, :], L)) < 1e-7


def test_kernel_special_poses():
    # the cases of test_module_fk.test_special_poses, through the kernel
    L, l = 1.0, 0.7
    cases = [[0.8, np.arctan2(1.6, L), 0.4], [1e-3, 0.3, -0.2], [0.0, 0.3, -0.2],
             [0.9, np.deg2rad(120), 0.3], [0.9, 0.2, np.deg2rad(-135)], [0.9, np.deg2rad(170), np.deg2rad(175)]]
    for p in map(np.array, cases):
        res = module_fk_all(L, l, module_ik(L, l, p), engine="numba")
        m, r = res.modes()
        assert np.min(_wrapdist(m, p[None, :], L)) < 1e-9, p
        assert np.all(r <= 1e-10)


def test_kernel_root_fallback_path(rng):
    # modules whose Aberth iteration fails take the companion eigenvalues; exercise that path
    L, l, p = random_modules(rng, 40)
    legs = module_ik(L, l, p)
    from shrm.modules.ups_ps_rps.polynomial import _companion_roots_w

    W = _companion_roots_w(polynomial_coefficients(L, l, legs))
    out = (np.empty((40, 24), complex), np.empty((40, 24, 3)), np.empty((40, 24), bool), np.empty((40, 24)),
           np.empty(40, bool), np.empty((40, 24), bool))
    _kernels.fk_all_from_w(L, l, legs, W, 1e-10, 1e-4, 1e-3, 10.0, 1e-7, 30, 1e-4, *out)
    ref = module_fk_all(L, l, legs, engine="numpy")
    np.testing.assert_array_equal(out[2], ref.valid)
    np.testing.assert_array_equal(out[4], ref.count_certain)
    np.testing.assert_array_equal(out[5], ref.near_singular)
    np.testing.assert_allclose(out[1][out[2]], ref.poses[ref.valid], rtol=0, atol=1e-9)


def test_kernel_tracking_equals_numpy(rng):
    L, l, p = random_modules(rng, 2000, 60, 60, (0.5, 1.5))
    legs = module_ik(L, l, p)
    start = p + rng.normal(scale=0.01, size=p.shape) * np.stack([L, np.ones_like(L), np.ones_like(L)], -1)
    a = module_fk_track(L, l, legs, start, engine="numba")
    b = module_fk_track(L, l, legs, start, engine="numpy")
    both = a.converged & b.converged
    assert both.sum() > 0.95 * len(L)
    # flags may differ only where sigma_min sits at the threshold or Newton is at the edge
    assert (a.converged != b.converged).mean() < 0.002
    np.testing.assert_allclose(a.poses[both], b.poses[both], rtol=0, atol=1e-10)
    # sigma_min follows the pose, which near a fold is known to ~eps / sigma_min only
    np.testing.assert_allclose(a.sigma_min[both], b.sigma_min[both], rtol=1e-9, atol=1e-9)


def test_kernel_sigma_min_matches_svd(rng):
    J = rng.normal(size=(300, 3, 3))
    J[:100, 2] = J[:100, 0] + 1e-9 * rng.normal(size=(100, 3))  # nearly singular
    got = np.array([_linalg_kernels._sigma_min3(Jk.reshape(-1)) for Jk in J])
    ref = np.linalg.svd(J, compute_uv=False)[:, -1]
    np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-15 * np.abs(J).max())


def test_kernel_jacobians_and_cond_equal_numpy(rng):
    from shrm.modules.ups_ps_rps import jacobian
    from shrm.numerics import linalg

    L, l, p = random_modules(rng, 400, 60, 60, (0.3, 1.8))
    Jk = jacobian.module_jacobian(L, l, p, engine="numba")
    ck = linalg.jacobian_condition(Jk, engine="numba")
    Jn = jacobian.module_jacobian(L, l, p, engine="numpy")
    cn = linalg.jacobian_condition(Jn, engine="numpy")
    np.testing.assert_allclose(Jk, Jn, rtol=0, atol=1e-13)
    np.testing.assert_allclose(ck, cn, rtol=1e-9)
    with shrm.use_engine("numpy"):  # the context default reaches the dispatchers
        np.testing.assert_array_equal(jacobian.module_jacobian(L, l, p), Jn)
        np.testing.assert_array_equal(linalg.jacobian_condition(Jn), cn)


def test_kernel_arm_frames_equal_numpy(rng):
    from shrm.modules.ups_ps_rps import arm

    _, _, p = random_modules(rng, 2 * 300, 40, 40, (0.5, 1.5))
    p = p.reshape(2, 300, 3)
    fk = arm.arm_fk(p, engine="numba")
    fn = arm.arm_fk(p, engine="numpy")
    assert (fk.engine, fn.engine) == ("numba", "numpy")
    np.testing.assert_allclose(fk.platform2world, fn.platform2world, rtol=0, atol=1e-11)
    np.testing.assert_allclose(fk.base2world, fn.base2world, rtol=0, atol=1e-11)
    with shrm.use_engine("numpy"):
        np.testing.assert_array_equal(arm.arm_fk(p).platform2world, fn.platform2world)


def test_engine_switch(monkeypatch):
    assert _ups_kernels("numpy") is None
    assert _ups_kernels("auto") is _kernels
    assert _engine.resolve() == _engine.resolve("auto") == _engine.resolve("numba") == "numba"
    with pytest.raises(ShrmError, match="engine"):
        _ups_kernels("fortran")
    with pytest.raises(ShrmError, match="engine"):
        module_fk_all(1.0, 0.8, [1.2, 1.2, 1.2], engine="fortran")
    with shrm.use_engine("numpy"):
        assert _engine.resolve() == "numpy" and _ups_kernels(None) is None
        assert _engine.resolve("numba") == "numba"  # an explicit engine wins
        assert shrm.module_fk_all(1.0, 0.8, [1.2, 1.2, 1.2]).engine == "numpy"
    monkeypatch.setattr(_engine, "numba_available", lambda: False)
    assert _ups_kernels("auto") is None and _engine.resolve() == "numpy"
    with pytest.raises(MissingExtraError, match=r"shrm\[fast\]"):
        _ups_kernels("numba")
    with pytest.raises(MissingExtraError, match=r"shrm\[fast\]"):
        with shrm.use_engine("numba"):
            pass
    # the public entry points still work on the numpy path
    res = shrm.module_fk_all(1.0, 0.8, [1.2, 1.2, 1.2])
    assert res.valid.any() and res.engine == "numpy"
    assert shrm.arm_fk([[1.0, 0.1, 0.2]]).engine == "numpy"
