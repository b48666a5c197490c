"""The fast route of arm_ik_redundant (method="fast", shrm.arm.redundancy.fast): every "ok"
result checked by the tests' own code (exact FK of its legs from the working modes, the strokes,
the clearance from obstacles by test_scene's distance functions and between modules two apart
by the segment-segment distance below), its objectives better than the plain solution's, its
clearances lower bounds of the independent ones, and its options refused where it cannot serve."""
import numpy as np
import pytest

import shrm
from shrm.arm.redundancy import BLOCKED, NO_CLEARANCE, arm_ik_redundant
from shrm.errors import ShrmError
from shrm.scene import Box, Capsule, HalfSpace, Scene, Sphere, load_scene

from test_redundancy import SCENES, arm_of, check_solution, targets
from test_scene import independent_clearance


def _segment_distance(a, b, c, d):
    """Least distance between segments a-b and c-d: the least of the interior critical point of
    |a + s u - c - t v|^2 (when inside [0, 1]^2) and the four edges' minima (each a clipped 1-D
    projection), an independent closed form."""
    u, v, w = b - a, d - c, a - c
    best = np.inf
    M = np.array([[u @ u, -u @ v], [-u @ v, v @ v]])
    if abs(np.linalg.det(M)) > 1e-14:
        s, t = np.linalg.solve(M, [-u @ w, v @ w])
        if 0 <= s <= 1 and 0 <= t <= 1:
            best = np.linalg.norm(w + s * u - t * v)
    for p, q, e in ((a, c, v), (b, c, v), (c, a, u), (d, a, u)):
        k = np.clip((p - q) @ e / max(e @ e, 1e-300), 0, 1)
        best = min(best, np.linalg.norm(p - q - k * e))
    return best


def self_clearance(body, poses):
    """The least clearance (m) between leg capsules of modules at least two apart."""
    arm = body.arm
    fr = shrm.arm_fk_modules(arm, poses)
    segs = []
    for k, m in enumerate(arm.modules):
        Tb, Tp = fr.base2world[k], fr.platform2world[k]
        segs += [(k, Tb[:3, :3] @ leg.base + Tb[:3, 3], Tp[:3, :3] @ leg.platform + Tp[:3, 3]) for leg in m.legs_layout()]
    out = np.inf
    for i, (ki, a, b) in enumerate(segs):
        for kj, c, d in segs[i + 1:]:
            if abs(ki - kj) >= 2:
                out = min(out, _segment_distance(a, b, c, d) - body.leg_radius[ki] - body.leg_radius[kj])
    return out


def check_fast(arm, res, target, body, scene):
    check_solution(arm, res, target, body, scene)
    assert self_clearance(body, res.poses) >= scene.margin - 1e-9
    assert res.clearance <= independent_clearance(body, scene, res.poses) + 1e-12  # (a lower bound)


@pytest.mark.parametrize("scene_file", ["cell.toml", "wall_hole.toml"])
def test_fast_scenes_every_solution_checked(scene_file):
    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    scene = load_scene(SCENES / scene_file)
    statuses = []
    for t in targets(arm, 3, seed=2):
        res = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["strokes"], max_iter=10, method="fast")
        statuses.append(res.status)
        if res.ok:
            check_fast(arm, res, t, body, scene)
            assert res.after["strokes"] <= res.before["strokes"]
        else:
            # blocked: the closest clear pose (tests/test_redundancy_closest.py); no_clearance: none found
            assert res.status in (NO_CLEARANCE, BLOCKED)
            assert (res.clearance >= scene.margin) == (res.status == BLOCKED)
    assert "ok" in statuses


MIXED = Scene((Sphere(np.array([0.8, 0.3, 2.0]), 0.3), Box(np.array([-0.9, 0, 2.5]), np.array([0.4, 0.5, 0.3]),
                                                             np.eye(3)),
               Capsule(np.array([0.5, -1, 1]), np.array([0.5, 1, 1.2]), 0.1),
               HalfSpace(np.array([0, 0, -0.1]), np.array([0, 0, 1.0]))), 0.02)


def test_fast_mixed_shapes_and_clearing():
    # every shape kind near the arm; the plain solution may violate the margin: the fast route
    # must clear it (or say it could not), every ok result checked
    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    oks = 0
    for t in targets(arm, 4, seed=7):
        res = arm_ik_redundant(arm, t, scene=MIXED, body=body, objectives=["shape"], max_iter=15, method="fast")
        if res.ok:
            oks += 1
            check_fast(arm, res, t, body, MIXED)
        else:
            assert res.status in (NO_CLEARANCE, BLOCKED, "unreachable", "at_limit"), res.status
    assert oks >= 2


def test_fast_point_target_and_objectives_improve():
    arm, _ = arm_of("paper_limits.toml")
    better = 0
    T = targets(arm, 6, seed=1)
    for t in T:
        res = arm_ik_redundant(arm, t[:3, 3], objectives=["strokes", ("shape", 0.5, 1)], max_iter=10, method="fast")
        assert res.ok, res.message
        assert np.linalg.norm(shrm.arm_fk_modules(arm, res.poses).platform2world[-1][:3, 3] - t[:3, 3]) <= 1e-9
        better += res.after["strokes"] < res.before["strokes"]
    assert better >= 0.95 * len(T)


def test_fast_refuses_what_it_cannot_serve():
    arm, _ = arm_of("paper_limits.toml")
    t = targets(arm, 1, seed=3)[0]
    with pytest.raises(ShrmError, match="method 'fast'"):
        arm_ik_redundant(arm, t, objectives=["singularity"], method="fast")
    with pytest.raises(ShrmError, match="method must be"):
        arm_ik_redundant(arm, t, method="slsqp")
    res = arm_ik_redundant(arm, t, objectives=["singularity"], max_iter=2)  # (None: the reference route)
    assert res.ok


def test_fast_refuses_an_arm_mixing_pose_dofs():
    # 3-RPS modules (3 pose coordinates) under 6-UPS ones (6): the fast route's arrays hold one
    # dof, so method "fast" says so in one line and the default takes the reference route (it
    # raised a numpy reshape error before)
    arm, body = arm_of("mixed_hexapod.toml", stroke=[0.2, 0.45], leg_radius=0.03, platform_radius=0.2)
    assert sorted({m.dof for m in arm.modules}) == [3, 6]
    scene = load_scene(SCENES / "cell.toml")
    t = targets(arm, 1, seed=3, span=0.05)[0]
    with pytest.raises(ShrmError, match="one number of pose coordinates"):
        arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["strokes"], method="fast")
    res = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["strokes"], max_iter=2)
    assert res.ok
    check_solution(arm, res, t, body, scene)


def test_fast_3rps_numpy_frames():
    # a type without compiled frames: the fast route takes the arm's numpy frames
    arm, body = arm_of("rps3.toml", leg_radius=0.03)
    scene = load_scene(SCENES / "cell.toml")
    t = targets(arm, 1, seed=4)[0]
    res = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["strokes"], max_iter=5, method="fast")
    if res.ok:
        check_fast(arm, res, t, body, scene)
    else:
        assert res.status in (NO_CLEARANCE, BLOCKED)


def mixed_run():
    """(fast._Run, plain poses q (n, dof)) of one target of the paper arm (leg radius 0.03 m,
    platform radius 0.3 m) in the mixed scene (every obstacle kind, discs and legs)."""
    from shrm.arm.redundancy import fast
    from shrm.arm.redundancy.objectives import parse_objectives
    from shrm.arm.redundancy.solve import _Problem

    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    t = targets(arm, 1, seed=7)[0]
    prob = _Problem(arm, t, MIXED, body, parse_objectives(["strokes"]), dict(tol_position=None, tol_orientation=1e-9,
                                                                             engine=None), True)
    return fast._Run(prob, 1e-10, 1e-9), np.asarray(shrm.arm_ik(arm, t, branch="working").poses, float)


def test_fast_clearance_gradients_match_central_differences():
    # the gradient rows (twists composed from the frames' differences) against central
    # differences of the compiled clearances themselves, for the pairs within the influence
    # distance of a pose in the mixed scene (every obstacle kind, discs and legs)
    run, q = mixed_run()
    st = run.state(q)
    assert len(st.act) >= 3
    eps = 1e-6
    for c in range(q.size):
        e = np.zeros(q.size)
        e[c] = eps * run.scale[c]
        up, dn = run.state(q + e.reshape(q.shape)), run.state(q - e.reshape(q.shape))
        fd = (up.dist[st.act] - dn.dist[st.act]) / (2 * eps * run.scale[c])
        assert np.allclose(st.G[:, c], fd, atol=1e-5), (c, st.G[:, c], fd)


def test_fast_compiled_loop_is_the_step_by_step_loop():
    # the whole iteration in one compiled call (type with compiled frames) takes the same
    # steps as the loop of Python calls: the same accepted poses, bit for bit, in the cell
    # scene where the margin binds
    from shrm.arm.redundancy import fast
    from shrm.arm.redundancy.objectives import parse_objectives
    from shrm.arm.redundancy.solve import _Problem

    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    scene = load_scene(SCENES / "cell.toml")
    for t in targets(arm, 2, seed=2):
        prob = _Problem(arm, t, scene, body, parse_objectives(["strokes"]), dict(tol_position=None,
                                                                                 tol_orientation=1e-9, engine=None), True)
        run = fast._Run(prob, 1e-10, 1e-9)
        q = np.asarray(shrm.arm_ik(arm, t, branch="working").poses, float)
        one, steps = fast.iterate(run, q, 6, compiled=True), fast.iterate(run, q, 6, compiled=False)
        assert len(one) == len(steps) >= 2
        for a, b in zip(one, steps):
            assert np.array_equal(a.q, b.q) and np.array_equal(a.r, b.r) and np.array_equal(a.dist, b.dist)
        assert np.array_equal(fast.end_pose(run, one[-1]), fast.end_pose(run, steps[-1]))


def test_fast_qp_factors():
    # the QP's task split (Householder QR of Cs^T, the basis applied, not formed; the SVD where
    # Cs is rank deficient) gives the least-norm solution (numpy's pinv) and an orthonormal
    # null-space basis (built here column by column from _to_null, checked against _from_null
    # and Cs); the metric's Cholesky inverse is numpy's
    from shrm.arm.redundancy._kernels.qp import _cholesky_inverse, _from_null, _task_split, _to_null, null_dimension

    rng = np.random.default_rng(0)
    for Cs, full in ((rng.normal(size=(6, 15)), True), (np.vstack([rng.normal(size=(5, 15)), np.zeros((1, 15))]), False),
                     (rng.normal(size=(3, 15)), True)):
        e = rng.normal(size=Cs.shape[0])
        split = _task_split(Cs, e)
        x0, k = split[0], null_dimension(split)
        rank = np.linalg.matrix_rank(Cs)
        assert split[1] == full and k == 15 - rank
        Nb, w = np.empty((k, 15)), np.empty(15)
        for c in range(15):
            _to_null(split, np.eye(15)[c], w, Nb[:, c])
        assert np.allclose(Nb @ Nb.T, np.eye(k), atol=1e-12) and np.allclose(Cs @ Nb.T, 0, atol=1e-12)
        z, back = rng.normal(size=k), np.empty(15)
        _from_null(split, z, back)
        assert np.allclose(back, Nb.T @ z, atol=1e-12)
        assert np.allclose(x0, np.linalg.pinv(Cs) @ e, atol=1e-12)
    A = rng.normal(size=(4, 4))
    H = A @ A.T + np.eye(4)
    Li = np.empty((4, 4))
    _cholesky_inverse(H.copy(), Li)
    assert np.allclose(Li, np.linalg.inv(np.linalg.cholesky(H)), atol=1e-12)
