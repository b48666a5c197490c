"""Parts of the fast route that its speed rests on, each checked on its own: the scratch it leaves
unzeroed is written before it is read (garbage in it changes no bit of a result), the QP's rows
and products of a block-diagonal metric equal the dense ones (numpy's), the Newton step's own
Cholesky solve is numpy's least-norm solution, and the branch check's constants kept on a module
give the codes computed afresh."""
import numpy as np
import pytest

import shrm
from shrm.scene import load_scene

from test_redundancy import SCENES, arm_of, targets

pytest.importorskip("numba")


def _runs(arm, body, scene, t):
    from shrm.arm.redundancy import fast
    from shrm.arm.redundancy.objectives import parse_objectives
    from shrm.arm.redundancy.solve import _Problem

    prob = _Problem(arm, t, scene, body, parse_objectives(["strokes"]), dict(tol_position=None, tol_orientation=1e-9,
                                                                           engine=None), True)
    return fast._Run(prob, 1e-10, 1e-9)


def test_unzeroed_scratch_is_written_before_it_is_read(monkeypatch):
    # the scratch entries left unzeroed (fast._WRITTEN_FIRST) filled with NaN and huge numbers:
    # the same accepted states, bit for bit, compiled and step by step, in the cell scene with
    # self-collision pairs (rows below the influence distance in every state)
    from shrm.arm.redundancy import fast

    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    scene = load_scene(SCENES / "cell.toml")
    t = targets(arm, 1, seed=2)[0]
    q = np.asarray(shrm.arm_ik(arm, t, branch="working").poses, float)
    clean = [fast.iterate(_runs(arm, body, scene, t), q, 6, compiled=c) for c in (True, False)]
    real, filled = fast._scratch, []

    def garbage(name, shape, dtype=float):
        out = real(name, shape, dtype)
        if name in fast._WRITTEN_FIRST:
            out[...] = np.where(np.arange(out.size).reshape(out.shape) % 2, np.nan, -1e300)
            filled.append(name)
        return out

    monkeypatch.setattr(fast, "_scratch", garbage)
    for compiled, ref in zip((True, False), clean):
        got = fast.iterate(_runs(arm, body, scene, t), q, 6, compiled=compiled)
        assert len(got) == len(ref) >= 2
        for a, b in zip(got, ref):
            assert np.array_equal(a.q, b.q) and np.array_equal(a.r, b.r) and np.array_equal(a.dist, b.dist)
    assert set(filled) == set(fast._WRITTEN_FIRST) == {"wit", "G"}


def test_qp_rows_of_a_block_diagonal_metric_are_the_dense_product():
    # qp._rows forms the clearance rows Gc S block by block (S: one dof x dof block per module,
    # as gauss_newton_metric makes it); numpy's dense product, to rounding
    from shrm.arm.redundancy._kernels.qp import _rows

    rng = np.random.default_rng(4)
    n, dof, M = 5, 3, 7
    N = n * dof
    S = np.zeros((N, N))
    for k in range(n):
        S[k * dof:(k + 1) * dof, k * dof:(k + 1) * dof] = rng.normal(size=(dof, dof))
    Gc, bc = rng.normal(size=(M, N)), rng.normal(size=M)
    r = rng.uniform(0.9, 1.1, (n, dof))
    lo, hi, reach = r - 1.0, r + 1.0, np.full(n, 0.1)  # (no stroke within reach: the clearance rows only)
    A, b = _rows(Gc, bc, rng.normal(size=(n, dof, dof)), r, lo, hi, reach, S)
    assert A.shape == (M, N) and np.array_equal(b, bc)
    assert np.allclose(A, Gc @ S, rtol=0, atol=1e-14 * np.abs(Gc).max() * np.abs(S).max() * dof)
    lo[1, 2] = r[1, 2] - 0.05  # (a leg near its lower stroke: one row more, unchanged by the blocks)
    Jr = rng.normal(size=(n, dof, dof))
    A, b = _rows(Gc, bc, Jr, r, lo, hi, reach, S)
    assert A.shape == (M + 1, N) and b[-1] == lo[1, 2] - r[1, 2]
    assert np.allclose(A[-1], Jr[1, 2] @ S[dof:2 * dof], rtol=0, atol=1e-14 * np.abs(S).max() * dof)


def test_min_norm_step_is_the_least_norm_solution():
    # the Newton step onto the task (its own Cholesky solve of the normal matrix): numpy's
    # pinv solution in the scaled coordinates, for pose (6) and point (3) rows; False for a
    # rank-deficient task (a zero row) and for a non-finite one
    from shrm.arm.redundancy._kernels.qp import min_norm_step

    rng = np.random.default_rng(5)
    N = 12
    C, e, scale = rng.normal(size=(6, N)), rng.normal(size=6), rng.uniform(0.05, 2.0, N)
    for rows in (6, 3):
        dq = np.empty(N)
        assert min_norm_step(C, e, rows, scale, dq)
        want = scale * (np.linalg.pinv(C[:rows] * scale) @ e[:rows])
        assert np.allclose(dq, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
        assert np.allclose(C[:rows] @ dq, e[:rows], atol=1e-12)
    bad = C.copy()
    bad[4] = 0.0
    assert not min_norm_step(bad, e, 6, scale, np.empty(N))
    bad = C.copy()
    bad[1, 3] = np.nan
    assert not min_norm_step(bad, e, 6, scale, np.empty(N))


def test_qp_products_of_a_block_diagonal_metric_are_the_dense_ones():
    # the metric's descent step yd = -Tm^T g, the step S (x0 + f Nz) and max |Tm Nz|, each
    # block by block: numpy's dense products, to rounding
    from shrm.arm.redundancy._kernels.qp import _block_max, gauss_newton_metric, scaled_step

    rng = np.random.default_rng(6)
    n, dof = 4, 3
    N = n * dof
    Jr, scale = rng.normal(size=(n, dof, dof)), rng.uniform(0.5, 2.0, N)
    a2, gr = rng.uniform(0.5, 2.0, (n, dof)), rng.normal(size=(n, dof))
    S, Tm, g, yd = np.empty((N, N)), np.empty((N, N)), np.empty(N), np.empty(N)
    gauss_newton_metric(Jr, scale, a2, gr, S, Tm, g, yd)
    assert np.allclose(yd, -(Tm.T @ g), rtol=0, atol=1e-13 * np.abs(Tm).max() * np.abs(g).max())
    assert np.array_equal(S, scale[:, None] * Tm)
    x0, Nz = rng.normal(size=N), rng.normal(size=N)
    big = np.abs(Tm @ Nz).max()
    assert np.isclose(_block_max(Tm, dof, Nz), big, rtol=1e-14)
    for box in (10 * big, 0.5 * big):  # (inside the box: Nz whole; outside: scaled to it)
        dq = np.empty(N)
        scaled_step(S, dof, x0, Nz, big, box, dq)
        want = S @ (x0 + Nz * min(1.0, box / big))
        assert np.allclose(dq, want, rtol=0, atol=1e-13 * np.abs(S).max() * np.abs(x0 + Nz).max())


@pytest.mark.parametrize("size", [1.0, 0.05])  # (inside the unit band; far below it: scaled)
def test_kept_branch_constants_give_the_codes_afresh(size):
    from shrm.modules.ups_ps_rps import branch_codes
    from shrm.modules.ups_ps_rps.working_mode import continuation

    mod = shrm.UpsPsRps.stack([shrm.UpsPsRps(size * (1.0 + 0.1 * k), size * 0.6) for k in range(3)])
    rng = np.random.default_rng(1)
    kept = {}  # (one module's: each batch shape its own constants)
    for shape in ((1, 3), (4, 3), (1, 3)):
        legs = size * rng.uniform(1.1, 1.3, shape + (3,))
        poses, info = continuation(np.broadcast_to(mod.L, shape).ravel(), np.broadcast_to(mod.l, shape).ravel(),
                                   legs.reshape(-1, 3), on_failure="flag", engine="numpy")
        assert not info["failed"].any()
        poses = poses.reshape(legs.shape)
        poses[0, 0, 1] += 0.3  # (one module off its working mode)
        got = branch_codes.working_mode_codes(mod.L, mod.l, legs, poses, engine="numba", kept=kept)
        again = branch_codes.working_mode_codes(mod.L, mod.l, legs, poses, engine="numba", kept=kept)
        fresh = branch_codes.working_mode_codes(mod.L, mod.l, legs, poses, engine="numba")
        numpy = branch_codes.working_mode_codes(mod.L, mod.l, legs, poses, engine="numpy")
        assert np.array_equal(got, fresh) and np.array_equal(again, fresh) and np.array_equal(fresh, numpy)
        assert fresh[0, 0] == branch_codes.OTHER_BRANCH and (fresh.ravel()[1:] == branch_codes.ON_BRANCH).all()
    assert list(kept) == ["_codes_constants"] and list(kept["_codes_constants"]) == [(1, 3), (4, 3)]


def test_local_rates_of_2ups_are_central_differences_of_the_transform():
    # the type's d M / d pose (kernels().local_rates) against central differences of its own
    # numpy transform (conventions: pose (Z, beta, lambda), M = [Rx(beta) Ry(lambda), (0, 0, Z)])
    from shrm.modules.ups_ps_rps._kernels import local_rates

    arm, _ = arm_of("paper_limits.toml")
    mod = arm.modules[0]
    rng = np.random.default_rng(4)
    poses = np.column_stack([rng.uniform(0.8, 1.4, 20), rng.uniform(-1.2, 1.2, 20), rng.uniform(-1.2, 1.2, 20)])
    dR, dp = np.full((20, 3, 9), np.nan), np.full((20, 3, 3), np.nan)
    local_rates(poses, dR, dp)
    h = 1e-6
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        fd = (np.asarray(mod.transform(poses + e)) - np.asarray(mod.transform(poses - e))) / (2 * h)
        assert np.allclose(dR[:, j], fd[:, :3, :3].reshape(20, 9), atol=1e-8, rtol=0)
        assert np.allclose(dp[:, j], fd[:, :3, 3], atol=1e-8, rtol=0)


def test_fast_twists_from_local_rates_are_the_central_differences():
    # at the same poses, the evaluation from the type's rates and from central differences of
    # the frames (the route of types without rates) give the same twists, leg Jacobians, task
    # Jacobian and clearance rows to the differences' accuracy; legs and errors bit for bit
    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    scene = load_scene(SCENES / "cell.toml")
    t = targets(arm, 1, seed=2)[0]
    run = _runs(arm, body, scene, t)
    assert run.rates is not None
    q = np.asarray(shrm.arm_ik(arm, t, branch="working").poses, float)
    got = {}
    for rates in (run.rates, None):
        run.rates = rates
        count = run.evaluate(q, True)
        got[rates is None] = {k: run.scr[k].copy() for k in ("V", "W", "Jr", "C", "r", "e", "dist")}
        got[rates is None]["G"] = run.scr["G"][:count].copy()
    a, b = got[False], got[True]
    assert np.count_nonzero(np.abs(a["G"]).max(axis=1) > 0.5) >= 2  # (rows of pairs that move)
    for k in ("r", "e", "dist"):
        assert np.array_equal(a[k], b[k]), k
    for k in ("V", "W", "Jr", "C", "G"):
        assert np.allclose(a[k], b[k], atol=1e-7, rtol=0), (k, np.abs(a[k] - b[k]).max())
        assert not np.array_equal(a[k], b[k]), k  # (two computations, not one)
