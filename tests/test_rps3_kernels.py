"""The 3-RPS numba stages against the numpy route: the same modes, flags and counts."""
import numpy as np
import pytest

pytest.importorskip("numba")

from rps3_oracle import real_mode_count  # noqa: E402
from shrm.modules.rps3.fk_all import fk_all  # noqa: E402
from shrm.modules.rps3.module import Rps3  # noqa: E402
from test_rps3_oracle import dyadic_modules, near_singular_modules  # noqa: E402


def _same_modes(a, b, tol=1e-9):
    """Per module, the sorted upright and twisted poses of results a, b agree to tol."""
    for i in range(a.valid.shape[0]):
        for pa, va, pb, vb in ((a.poses, a.valid, b.poses, b.valid), (a.twisted_poses, a.twisted,
                                                                      b.twisted_poses, b.twisted)):
            x, y = np.sort(pa[i][va[i]], 0), np.sort(pb[i][vb[i]], 0)
            assert x.shape == y.shape and np.abs(x - y).max(initial=0.0) < tol, i


def test_numba_and_numpy_give_the_same_modes():
    rng = np.random.default_rng(5)
    L, l, legs = dyadic_modules(rng, 600)
    a, b = fk_all(L, l, legs, engine="numba"), fk_all(L, l, legs, engine="numpy")
    assert a.engine == "numba" and b.engine == "numpy"
    certain = a.count_certain & b.count_certain
    assert certain.mean() > 0.98 and np.array_equal(a.count[certain], b.count[certain])
    _same_modes(type(a)(**{**a.__dict__, "valid": a.valid & certain[:, None], "twisted": a.twisted & certain[:, None]}),
                type(b)(**{**b.__dict__, "valid": b.valid & certain[:, None], "twisted": b.twisted & certain[:, None]}))
    assert np.nanmax(a.residual / legs.max(-1, keepdims=True)) < 1e-10


def test_numba_counts_against_the_oracle_near_folds():
    mods = near_singular_modules(40, seed=3)
    L, l = np.array([m[0] for m in mods]), np.array([m[1] for m in mods])
    legs = np.array([m[2] for m in mods])
    res = fk_all(L, l, legs, engine="numba")
    exact = np.array([real_mode_count(*m)[0] for m in mods])
    assert np.all(exact[res.count_certain] == res.count[res.count_certain])


def test_the_type_offers_its_kernels():
    k = Rps3(1.0, 0.5).kernels()
    assert k is not None and hasattr(k, "w_roots") and hasattr(k, "polish")


def _unit_modules(n, seed):
    """Random modules of the benchmark's kind (tilts within +/- 40 deg), in units of L."""
    from shrm.modules.rps3.geometry import ik
    rng = np.random.default_rng(seed)
    L = np.ones(n)
    l = rng.uniform(0.2, 1.2, n)
    P = np.stack([rng.uniform(0.3, 2.0, n), *np.deg2rad(rng.uniform(-40, 40, (2, n)))], -1)
    return L, l, ik(L, l, P)


def test_the_kernel_coefficients_equal_the_numpy_ones():
    # polynomial arithmetic in t1 (the kernel) against P on circles of nodes and a DFT (numpy)
    from shrm.modules.rps3._kernels import coefficients as kc
    from shrm.modules.rps3.polynomial import w_coefficients
    L, l, legs = _unit_modules(300, 8)
    ref = w_coefficients(L, l, legs)
    G, sc, c = np.zeros((3, 3, 3)), kc.scratch(), np.zeros(9)
    for i in range(L.size):
        kc.sides(L[i], l[i], legs[i], G)
        kc.w_coefficients(G, sc, c)
        sign = np.sign(c @ ref[i])
        assert np.max(np.abs(sign * c - ref[i])) < 1e-11, i


def test_aberth_settles_on_every_random_module():
    # with a fixed step tolerance (1e-11 relative) it stalled at 100 sweeps on ~7 % of modules
    # (close roots move by rounding noise); frozen at the rounding floor it settles everywhere
    from shrm.modules.rps3._kernels import coefficients as kc
    from shrm.modules.rps3._kernels import roots as kr
    L, l, legs = _unit_modules(3000, 9)
    G, sc, c = np.zeros((3, 3, 3)), kc.scratch(), np.zeros(9)
    z, zr, zi, done = np.zeros(8, complex), np.zeros(8), np.zeros(8), np.zeros(8, bool)
    settled = []
    for i in range(L.size):
        kc.sides(L[i], l[i], legs[i], G)
        kc.w_coefficients(G, sc, c)
        settled.append(kr.aberth(c, z, zr, zi, done))
        M = np.zeros((8, 8))
        M[1:, :-1] = np.eye(7)
        M[:, -1] = -c[:-1] / c[-1]
        ev = np.linalg.eigvals(M)
        # the same roots as the companion eigenvalues, to what a cluster of three real roots
        # 1e-4 apart allows (eps^(1/3) ~ 6e-6 relative)
        assert np.max(np.min(np.abs(z[:, None] - ev[None]), 1) / np.maximum(np.abs(ev), 1.0)) < 2e-5, i
    assert all(settled)


def test_a_batch_is_a_loop_of_single_modules_bit_for_bit():
    L, l, legs = dyadic_modules(np.random.default_rng(6), 40)
    a = fk_all(L, l, legs, engine="numba")
    for i in range(0, 40, 7):
        b = fk_all(L[i], l[i], legs[i], engine="numba")
        for name in ("roots", "poses", "valid", "residual", "twisted", "twisted_poses", "count_certain", "near_singular"):
            x, y = np.asarray(getattr(a, name)[i]), np.asarray(getattr(b, name))
            assert x.tobytes() == y.tobytes(), (i, name)


def test_the_lanes_give_the_bits_of_one_module_alone():
    # w_roots runs the Aberth iteration on SIMD lanes with refills; each lane must do exactly
    # what roots.aberth does on its module alone (a module that drops its degree: roots inf)
    from shrm.modules.rps3._kernels import coefficients as kc
    from shrm.modules.rps3._kernels import roots as kr
    from shrm.modules.rps3._kernels import w_roots
    L, l, legs = _unit_modules(500, 10)
    out = np.empty((L.size, 8), complex)
    w_roots(L, l, legs, out)
    G, sc, c = np.zeros((3, 3, 3)), kc.scratch(), np.zeros(9)
    z, zr, zi, done, M = np.zeros(8, complex), np.zeros(8), np.zeros(8), np.zeros(8, bool), np.zeros((8, 8), complex)
    for i in range(L.size):
        kc.sides(L[i], l[i], legs[i], G)
        kc.w_coefficients(G, sc, c)
        kr.w_roots_of(c, z, zr, zi, done, M)
        assert z.tobytes() == out[i].tobytes(), i


def test_the_newton_turn_is_exact_to_rounding_up_to_its_step_bound():
    # Newton's steps in the leg angles up to RPS3_THETA_TURN_STEP turn (cos, sin) by the
    # truncated series instead of cos, sin of the new angle: the same to 2 ulp
    from shrm.modules.rps3._kernels.legs import _turn
    from shrm.modules.rps3.tolerances import RPS3_THETA_TURN_STEP
    th = np.array([0.3, -2.9, 1.7])
    for d in (RPS3_THETA_TURN_STEP, -RPS3_THETA_TURN_STEP, 0.37 * RPS3_THETA_TURN_STEP, 1e-9):
        c, s, step = np.cos(th), np.sin(th), np.full(3, d)
        _turn(c, s, step)
        assert np.max(np.abs(c - np.cos(th - d))) <= 4.5e-16, d
        assert np.max(np.abs(s - np.sin(th - d))) <= 4.5e-16, d


def test_the_polish_lanes_give_the_bits_of_the_scalar_polish():
    # lane_modes runs the common path (one Newton step, no pose step) on SIMD lanes and redoes
    # the rest by the scalar mode_of_root: every candidate must come out as the scalar polish's
    from shrm.modules.rps3._kernels import polish, w_roots
    from shrm.modules.rps3._kernels.polish_lanes import V_ROWS, X_ROWS, lane_modes
    L, l, legs = _unit_modules(400, 12)
    l[::5] *= -1.0                                  # the twisted chart's signed radius too
    w = np.empty((L.size, 8), complex)
    w_roots(L, l, legs, w)
    i, k = np.nonzero(np.isfinite(w) & (np.abs(w.imag) <= 1e-2 * np.maximum(np.abs(w), 1.0)))
    rank = np.arange(i.size) % 2
    t1 = np.sqrt(np.maximum(w[i, k].real, 0.0))
    X = np.stack([L[i], l[i], *legs[i].T, t1, rank.astype(float)])
    assert X.shape[0] == X_ROWS
    P, res, tw = np.empty((i.size, 3)), np.empty(i.size), np.empty(i.size, bool)
    lane_modes(X, i.size, np.empty((V_ROWS, i.size)), P, res, tw, 30)
    Q, rq, tq = np.empty((i.size, 3)), np.empty(i.size), np.empty(i.size, bool)
    polish(L[i], l[i], legs[i], t1, rank, 30, Q, rq, tq)
    assert P.tobytes() == Q.tobytes() and res.tobytes() == rq.tobytes() and np.array_equal(tw, tq)
