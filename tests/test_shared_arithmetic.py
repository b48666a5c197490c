"""The arithmetic written once (shrm.numerics.primitives) gives the same bits in both engines.

Each shared function is run by numpy on arrays and, compiled by the kernels, on the same
values one at a time; the results must be identical bit for bit (the shared functions use
only IEEE-exact operations besides + - * /, so nothing may differ).  Also the kernels' lazy
twin of angle_gap.  Skipped only when numba is absent.
"""
import numpy as np
import pytest

pytest.importorskip("numba")
from numba import njit  # noqa: E402

from shrm.modules.ups_ps_rps.conventions import platform_rotation_cs  # noqa: E402
from shrm.modules.ups_ps_rps import _kernels  # noqa: E402, F401  (runs the cache guard)
from shrm.modules.ups_ps_rps._kernels import candidates as kc, jacobian as kj, legs as kl  # noqa: E402
from shrm.modules.ups_ps_rps._kernels import count as kn, modes as km, polish as kp  # noqa: E402
from shrm.modules.ups_ps_rps.candidates import candidate_residual_cs, candidates_cs  # noqa: E402
from shrm.modules.ups_ps_rps.jacobian import leg_row_cs  # noqa: E402
from shrm.modules.ups_ps_rps.polish import newton_step_cs, residual_sq_cs, step_scale_cs  # noqa: E402
from shrm.modules.ups_ps_rps.count import near_axis_cs, roots_close_cs  # noqa: E402
from shrm.modules.ups_ps_rps.polynomial import root_flags_cs, root_is_nonreal_cs, start_z_cs  # noqa: E402
from shrm.modules.ups_ps_rps.pose import pose_distance_cs  # noqa: E402
from shrm.numerics._kernels import angles as ka, linalg as kla  # noqa: E402
from shrm.numerics.angles import angle_gap, wrap  # noqa: E402
from shrm.numerics.linalg import solve3_cs  # noqa: E402

N = 4000


def _bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=float)).view(np.uint64)


def _loop(fn, n_in, n_out):
    """An njit loop applying the compiled fn (n_in scalar args, n_out scalar results)."""
    args = ", ".join(f"X[{i}, k]" for i in range(n_in))
    if n_out == 1:
        body = f"        out[0, k] = fn({args})\n"
    else:
        body = f"        res = fn({args})\n" + "".join(f"        out[{i}, k] = res[{i}]\n" for i in range(n_out))
    ns = {"fn": fn}
    exec("def run(X, out):\n    for k in range(X.shape[1]):\n" + body, ns)
    return njit(error_model="numpy")(ns["run"])  # as the kernels that inline them


def _same(shared, compiled, cols, n_out):
    X = np.array(cols, dtype=float)
    with np.errstate(all="ignore"):
        ref = shared(*X)
    ref = ref if isinstance(ref, tuple) else (ref,)
    out = np.empty((n_out, X.shape[1]))
    _loop(compiled, X.shape[0], n_out)(X, out)
    for i in range(n_out):
        r = np.broadcast_to(np.asarray(ref[i], dtype=float), out[i].shape)
        assert np.array_equal(_bits(r), _bits(out[i])), f"output {i}: {np.sum(_bits(r) != _bits(out[i]))} differ"


@pytest.fixture
def r():
    return np.random.default_rng(20261215)


def test_angles(r):
    d = np.concatenate([r.uniform(-7, 7, N), [np.pi, -np.pi, 0.0, -0.0, 3 * np.pi]])
    _same(wrap, ka._wrap, [d], 1)
    _same(angle_gap, ka._angle_gap, [d], 1)  # the lazy twin equals the shared definition


def test_pose_distance(r):
    a = r.uniform(-4, 4, (7, N))
    a[6] = np.abs(a[6]) + 0.1  # L > 0
    _same(pose_distance_cs, kl._pose_distance, list(a), 1)


def test_solve3_newton_step_and_cap(r):
    A = r.normal(size=(12, N))
    A[:, :100] *= 1e-8  # small systems, the regularity test's floor
    A[3:6, 100:200] = A[0:3, 100:200]  # singular rows
    _same(solve3_cs, kla._solve3_regular, list(A), 4)
    L = r.uniform(0.3, 2, N)
    l = L * r.uniform(0.2, 1.2, N)
    Z = L * r.uniform(0.3, 2, N)
    b, lam = r.uniform(-1.4, 1.4, (2, N))
    legs = L * r.uniform(0.5, 2.5, (3, N))
    _same(newton_step_cs, kp._newton_step, [L, l, *legs, Z, np.cos(b), np.sin(b), np.cos(lam), np.sin(lam)], 7)
    d = r.normal(scale=0.7, size=(3, N))
    _same(step_scale_cs, kp._step_scale, [L, *d], 1)


def test_residual_and_candidates(r):
    q = r.uniform(-0.1, 4, (3, N))
    legs = r.uniform(0.1, 2, (3, N))
    _same(residual_sq_cs, kl._residual_sq, [*q, *legs], 1)
    L = r.uniform(0.3, 2, N)
    l = L * r.uniform(0.2, 1.2, N)
    legs = L * r.uniform(0.5, 2.5, (3, N))
    legs[2, :500] = legs[0, :500]  # r1 = r3: Eq. (7a)'s numerator vanishes
    Z = L * r.uniform(-2, 2, N)
    _same(candidates_cs, kc._candidates, [L, l, *legs, Z], 10)
    c, s, cl, sl = r.uniform(-1, 1, (4, N))
    cl[:50] = sl[:50] = 0.0  # normalisation of a zero vector
    _same(candidate_residual_cs, kc._candidate_residual, [L, l, *legs, Z, c, s, cl, sl], 3)


def test_roots_rotation_and_leg_rows(r):
    zr, zi = r.normal(size=(2, N)) * np.logspace(-8, 0, N)
    L = r.uniform(0.3, 2, N)
    _same(root_is_nonreal_cs, km._nonreal, [zr, zi, L], 1)
    imag, loose = np.full(N, 1e-4), np.full(N, 1e-3)
    _same(root_flags_cs, km._flags, [zr, zi, L, imag, loose], 2)
    _same(start_z_cs, kc._start_z, [zr, zi, (r.uniform(size=N) < 0.5).astype(float)], 1)
    margin = np.full(N, 1e-4)
    _same(near_axis_cs, kn._near_axis, [zr, zi, L, margin], 1)
    _same(roots_close_cs, kn._roots_close, [zr, zi, zr + r.normal(size=N) * 1e-4, zi, L, margin], 1)
    b, lam = r.uniform(-3, 3, (2, N))
    cs = [np.cos(b), np.sin(b), np.cos(lam), np.sin(lam)]
    _same(platform_rotation_cs, kj._platform_rotation, cs, 9)
    R = [np.broadcast_to(x, (N,)) for x in platform_rotation_cs(*cs)]
    l = L * r.uniform(0.2, 1.2, N)
    Z = L * r.uniform(0.3, 2, N)
    for ux, uy in ((0.5 * np.sqrt(3), -0.5), (0.0, 1.0)):
        _same(leg_row_cs, kj._leg_row, [L, l, Z, R[0], R[1], R[3], R[4], R[6], R[7], np.full(N, ux), np.full(N, uy)], 9)


def test_the_comparison_sees_one_ulp():
    a = np.array([1.0, 2.0])
    b = a.copy()
    b[1] = np.nextafter(2.0, 3.0)
    assert not np.array_equal(_bits(a), _bits(b))
