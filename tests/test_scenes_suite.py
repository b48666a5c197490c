"""A suite of scenes (a wall with a hole, a pipe with a bend, a cluttered cell of 10 obstacles, the
arm's own body folded back): solutions of arm_ik_redundant and steps of follow_the_leader, each
checked by this file's own distance computation (closest points on segments in closed form or by
scipy's bounded scalar minimiser, over discs by SLSQP; not shrm.scene's golden sections):
clearance >= margin - 1e-9 m, the end pose within arm_ik's tolerances, strokes held, modules on
their working branch, the follow deviation within its tolerance."""
import numpy as np
import pytest
from scipy.optimize import minimize, minimize_scalar
from scipy.spatial.transform import Rotation

import shrm
from shrm.arm.follow import follow_the_leader
from shrm.arm.path.targets import rpy_rotation
from shrm.arm.redundancy import arm_ik_redundant
from shrm.arm.working_mode import working_modes
from shrm.scene import ArmBody, Box, HalfSpace, Scene, Sphere, load_scene

from conftest import EXAMPLES
from test_follow import L6, arm_of, bent_path

MARGIN_SLACK = 1e-9          # m, the acceptance's allowance (issue 27)


# ------------------------------------------------------------------ distances written here
def sd(o, x):
    """Signed distance (m) of point x (3,) from obstacle o (box: the clamped point in its frame)."""
    if isinstance(o, Sphere):
        return np.linalg.norm(x - o.center) - o.radius
    if isinstance(o, HalfSpace):
        return float(np.dot(x - o.point, o.normal))
    y = o.rotation.T @ (x - o.center)
    h = 0.5 * o.size
    q = np.abs(y) - h
    return np.linalg.norm(np.maximum(q, 0)) if np.any(q > 0) else float(np.max(q))


def seg_obstacle(o, a, b):
    """Least signed distance over the segment a-b (convex in the point: Brent's bounded search)."""
    if isinstance(o, Sphere):
        t = np.clip(np.dot(o.center - a, b - a) / np.dot(b - a, b - a), 0, 1)
        return np.linalg.norm(a + t * (b - a) - o.center) - o.radius
    r = minimize_scalar(lambda t: sd(o, a + t * (b - a)), bounds=(0, 1), method="bounded", options={"xatol": 1e-12})
    return min(r.fun, sd(o, a), sd(o, b))


def disc_obstacle(o, c, e1, e2, R):
    f = lambda z: sd(o, c + z[0] * e1 + z[1] * e2)  # noqa: E731
    best = min(f(R * np.array([np.cos(u), np.sin(u)])) for u in np.linspace(0, 2 * np.pi, 13))
    for z0 in ([0, 0], [0.6 * R, 0], [0, 0.6 * R], [-0.6 * R, -0.3 * R]):
        r = minimize(f, z0, method="SLSQP", constraints=[{"type": "ineq", "fun": lambda z: R * R - z @ z}],
                     options={"ftol": 1e-15, "maxiter": 300})
        z = r.x * min(1.0, R / max(np.linalg.norm(r.x), 1e-300))
        best = min(best, f(z))
    return best


def seg_seg(p1, q1, p2, q2):
    """Distance between segments p1-q1 and p2-q2 (closest points by clamped parameters, both ways)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f, b, c = d1 @ d1, d2 @ d2, d2 @ r, d1 @ d2, d1 @ r
    den = a * e - b * b
    s = np.clip((b * f - c * e) / den, 0, 1) if den > 1e-14 * a * e else 0.0
    t = (b * s + f) / e
    if t < 0 or t > 1:
        t = np.clip(t, 0, 1)
        s = np.clip((b * t - c) / a, 0, 1)
    return np.linalg.norm(p1 + s * d1 - p2 - t * d2)


def primitives(body, poses):
    """Leg segments [(module, a, b, radius)] and discs [(module, c, e1, e2, R)] at poses (m_10)."""
    arm = body.arm
    fr = shrm.arm_fk_modules(arm, poses)
    segs, discs = [], []
    for k, m in enumerate(arm.modules):
        Tb, Tp = fr.base2world[k], fr.platform2world[k]
        for leg in m.legs_layout():
            segs.append((k, Tb[:3, :3] @ leg.base + Tb[:3, 3], Tp[:3, :3] @ leg.platform + Tp[:3, 3], body.leg_radius[k]))
        if body.platform_radius[k] > 0:
            discs.append((k, Tp[:3, 3], Tp[:3, 0], Tp[:3, 1], body.platform_radius[k]))
    return segs, discs


def clearance_here(body, scene, poses, self_pairs=True):
    """The least clearance (m) of the body from the obstacles and (legs of modules two or more
    apart) from itself; a pair whose Lipschitz bound (the distance at the primitive's centre less
    its half-extent: every signed distance is 1-Lipschitz) already clears the margin by 1 mm is
    given by that bound."""
    segs, discs = primitives(body, poses)
    far = scene.margin + 1e-3
    out = np.inf
    for o in scene.obstacles:
        for _, a, b, r in segs:
            bound = sd(o, 0.5 * (a + b)) - 0.5 * np.linalg.norm(b - a) - r
            out = min(out, bound if bound >= far else seg_obstacle(o, a, b) - r)
        for _, c, e1, e2, R in discs:
            bound = sd(o, c) - R
            out = min(out, bound if bound >= far else disc_obstacle(o, c, e1, e2, R))
    if self_pairs:
        for i, (ki, a1, b1, r1) in enumerate(segs):
            for kj, a2, b2, r2 in segs[i + 1:]:
                if abs(ki - kj) >= 2:
                    out = min(out, seg_seg(a1, b1, a2, b2) - r1 - r2)
    return out


# ------------------------------------------------------------------ the checks
def check_pose(arm, legs, poses):
    """Strokes held and the poses the working modes of their legs (continuation from home)."""
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    assert np.all(legs >= lo) and np.all(legs <= hi)
    modes = working_modes(arm, np.asarray(legs)[None], "test")[0]
    assert np.allclose(modes, poses, atol=1e-8)
    return modes


def check_solution(arm, body, scene, res, target):
    assert res.ok, res.message
    modes = check_pose(arm, res.legs, res.poses)
    end = shrm.arm_fk_modules(arm, modes).platform2world[-1]
    assert np.linalg.norm(end[:3, 3] - target[:3, 3]) <= 1e-10 * float(np.mean(arm.sizes)) + 1e-12
    assert Rotation.from_matrix(end[:3, :3] @ target[:3, :3].T).magnitude() <= 1e-9
    assert clearance_here(body, scene, modes) >= scene.margin - MARGIN_SLACK


def check_follow(arm, body, scene, res, count):
    assert res.ok, res.message
    assert len(res.insertion) == count
    assert np.all(res.deviation <= res.tol_position) and np.all(res.angle <= res.tol_angle)
    for legs, poses in zip(res.legs, res.poses):
        modes = check_pose(arm, legs, poses)
        assert clearance_here(body, scene, modes) >= scene.margin - MARGIN_SLACK


def pipe(R=5.0, a=1.5, z0=0.45 * 1.2 * L6, th_max=0.9, M=6, t=0.1):
    """A square duct of inner half-width a (m) up the z axis to z0, then bent over th_max (rad) with
    radius R (m) towards +x, its walls boxes of thickness t (m); margin 0.02 m."""
    obs = [Box(np.array([s * (a + t / 2), 0, (z0 + 0.2) / 2]), np.array([t, 2 * a + 0.2, z0 - 0.2]), np.eye(3))
           for s in (-1, 1)]
    obs += [Box(np.array([2.0, s * (a + t / 2), z0 + 2.0]), np.array([9.0, t, 9.0]), np.eye(3)) for s in (-1, 1)]
    for j in range(M):
        th = (j + 0.5) * th_max / M
        for rho in (R + a + t / 2, R - a - t / 2):
            obs.append(Box(np.array([R - rho * np.cos(th), 0, z0 + rho * np.sin(th)]),
                           np.array([t, 2 * a + 0.2, 1.1 * rho * th_max / M]), rpy_rotation([0, th, 0])))
    return Scene(tuple(obs), 0.02)


ARM6 = arm_of("paper_limits.toml", 6)
BODY6 = ArmBody(ARM6, 0.03, 0.3)
SCENES = {"wall_hole": (load_scene(EXAMPLES / "scenes" / "wall_hole.toml"), bent_path(L6, radius=12.0)),
          "cell": (load_scene(EXAMPLES / "scenes" / "cell.toml"), bent_path(L6, radius=12.0)),
          "pipe": (pipe(), bent_path(1.2 * L6, radius=5.0, straight=0.45))}


@pytest.mark.parametrize("name", list(SCENES))
def test_scene_follow_and_redundant_solution(name):
    scene, pts = SCENES[name]
    assert name != "cell" or len(scene.obstacles) == 10
    res = follow_the_leader(ARM6, pts, np.linspace(0.85 * L6, 1.05 * L6, 2), scene=scene, body=BODY6)
    check_follow(ARM6, BODY6, scene, res, 2)
    # the end pose of the last step, solved from legs 3 % off it: clear, the pose exact
    target = shrm.arm_fk_modules(ARM6, res.poses[-1]).platform2world[-1]
    sol = arm_ik_redundant(ARM6, target, scene=scene, body=BODY6, objectives=["strokes"], start=1.03 * res.legs[-1],
                           max_iter=3)
    check_solution(ARM6, BODY6, scene, sol, target)


def test_body_folded_back_keeps_its_own_clearance():
    arm = arm_of("paper_limits.toml", 10)
    body, scene = ArmBody(arm, 0.05, 0.0), Scene((), 0.02)      # self-clearance only
    R, z0 = 2.5, 7.2                                             # m: up the z axis, then a U-turn
    th = np.linspace(0, np.pi, 100)
    pts = np.vstack([[[0, 0, 0.5]], np.stack([R * (1 - np.cos(th)), 0 * th, z0 + R * np.sin(th)], 1)])
    res = follow_the_leader(arm, pts, np.linspace(z0, 13.5, 4), start=np.full((10, 3), 0.75), scene=scene,
                            body=body, tol_angle=0.3)
    check_follow(arm, body, scene, res, 4)
    tip = res.centres[-1, -1]
    assert tip[2] < res.centres[-1, 6, 2]           # folded: the tip has come back below module 7's centre
    target = shrm.arm_fk_modules(arm, res.poses[-1]).platform2world[-1]
    sol = arm_ik_redundant(arm, target, scene=scene, body=body, objectives=[], start=res.legs[-1], max_iter=2)
    check_solution(arm, body, scene, sol, target)
