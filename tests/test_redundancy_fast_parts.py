"""Parts of the fast route that its speed rests on, each checked on its own: the scratch it leaves
unzeroed is written before it is read (garbage in it changes no bit of a result), the QP's rows
of a block-diagonal metric equal the dense product (numpy's), and the branch check's constants
kept on a module give the codes computed afresh."""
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
