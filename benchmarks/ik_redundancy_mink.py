"""mink with its collision-avoidance limit on the scene of benchmarks/ik_redundancy.py, beside
shrm's fast route (arm_ik_redundant, method="fast") in the same run, on the same targets.

    NUMBA_NUM_THREADS=1 python benchmarks/ik_redundancy_mink.py [--targets 50] [--n 4 10] [--quick]

Model and method (docs/redundancy.md, "mink on the same scene"): shrm's MJCF
(:func:`shrm.verify.mjcf.arm_mjcf`, behind ``shrm export-mjcf``) at the nominal legs, edited
here: the leg locks dropped (benchmarks/ik_mink.py), the strokes as the slides' ranges, each
leg of :class:`shrm.scene.ArmBody` as two capsules along it (one on its base-side body, one on
its sliding body, each COVER times the nominal leg: exactly the leg's capsule for legs within
[COVER, 2 COVER] times nominal, checked: ``cover_ok``), each platform a cylinder of half-height
DISC_HALF_HEIGHT, the obstacles as world geoms (a half-space as a plane).
``mink.CollisionAvoidanceLimit`` over shrm's pairs (body-obstacle, and body-body of modules >= 2
apart), given as they are (:func:`_pairs_limit_class`: mink's own filter would drop module 1's
legs against the world), minimum distance margin + REDUNDANCY_CLEARANCE_SLACK, gain
REDUNDANCY_DAMPER_GAIN, detection distance per VARIANTS; ``mink.ConfigurationLimit`` (strokes);
in two rows ``mink.VelocityLimit`` (each slide's step <= REDUNDANCY_STEP_MAX L_i).  Loop
closures **hard**: the 3n ``connect`` equalities as ``solve_ik``'s ``constraints=`` (the QP's
equality rows J dq = -e), not a cost.  ``mink.FrameTask`` on m{n}_platform (full pose), dt 1,
daqp (QP_OPTIONS), damping 1e-12, from the nominal legs, until the end pose and the closures
are within the tolerances or MAX_ITER steps (an infeasible QP ends the solve: a failure).

Success (:func:`check`, the same for shrm's rows), independent of MuJoCo: the legs within the
strokes; shrm's FK of the legs on the working modes at the target within shrm's tolerances
(1e-10 m per m of mean module size, 1e-9 rad; "loose": 1e-6 m, 1e-4 rad); the closures'
residual in MuJoCo within the position tolerance; every clearance of :func:`shrm.scene.clearances`
(self pairs included, lower bounds, disc searches refined: CHECK_DISC_ITER) at that FK
>= margin - CLEARANCE_CHECK_TOL.
"""
import argparse
import contextlib
import functools
import importlib.util
import os
import pathlib
import re
import time

import numpy as np

from ik_mink import DAMPING, QP_SOLVER, free_slides_xml
from ik_redundancy import bench_arm, cell, targets
from ik_sets import pose_errors, working_poses
from shrm.arm.fk import arm_fk_modules
from shrm.arm.redundancy import arm_ik_redundant
from shrm.arm.working_mode import working_modes
from shrm.errors import ShrmError
from shrm.numerics.quaternion import matrix_quaternion
import shrm.scene.clearance as clearance_module
from shrm.scene import ArmBody, clearances
from shrm.scene.golden import disc_min
from shrm.tolerances import (IK_ORIENTATION_TOL_DEFAULT, IK_POSITION_TOL_DEFAULT, REDUNDANCY_CLEARANCE_SLACK,
                             REDUNDANCY_DAMPER_GAIN, REDUNDANCY_INFLUENCE, REDUNDANCY_STEP_MAX)
from shrm.verify.mjcf import arm_mjcf, leg_directions

#: the body of benchmarks/ik_redundancy.py (m)
LEG_RADIUS, PLATFORM_RADIUS = 0.03, 0.3
#: each leg's two capsules are this share of its nominal length (module docstring)
COVER = 0.65
#: m, the half-height of a platform's cylinder (shrm's disc has none; MuJoCo needs one)
DISC_HALF_HEIGHT = 1e-6
#: m, the clearance check: every clearance >= margin - this
CLEARANCE_CHECK_TOL = 1e-9
#: golden-section iterations per level of the check's disc searches (shrm's default,
#: SCENE_DISC_GOLDEN_ITER = 18, is conservative by up to 1.4e-3 m per m of radius: 4e-4 m here)
CHECK_DISC_ITER = 48
#: m, rad: the loose tolerances
LOOSE = (1e-6, 1e-4)
#: daqp's options: its primal feasibility tolerance (default 1e-6, which lets the slides pass
#: their ranges by up to ~1e-6 m) down to rounding of the legs
QP_OPTIONS = dict(primal_tol=1e-12)
#: mink steps per solve at most
MAX_ITER = 200
#: the mink rows: (name, leg step cap per step (times L_i, None: none), detection distance
#: (margin + this times the mean module size))
VARIANTS = (("mink, full steps", None, REDUNDANCY_INFLUENCE),
            (f"mink, leg steps <= {REDUNDANCY_STEP_MAX} L", REDUNDANCY_STEP_MAX, REDUNDANCY_INFLUENCE),
            (f"mink, leg steps <= {REDUNDANCY_STEP_MAX} L, detection margin + 1 L", REDUNDANCY_STEP_MAX, 1.0))
_RGBA = 'rgba="0.2 0.7 0.3 0.3"'


def _f(v):
    return " ".join(repr(float(x)) for x in np.ravel(v))


def _capsule(name, a, b, r):
    return (f'<geom name="{name}" type="capsule" fromto="{_f(a)} {_f(b)}" size="{r!r}" contype="1" '
            f'conaffinity="1" {_RGBA}/>')


def _quat_z_to(d):
    """Quaternion (w, x, y, z) turning z into the unit vector d."""
    d = np.asarray(d, float) / np.linalg.norm(d)
    w = np.cross([0.0, 0.0, 1.0], d)
    s, c = np.linalg.norm(w), d[2]
    if s < 1e-15:
        return np.array([1.0, 0, 0, 0]) if c > 0 else np.array([0.0, 1, 0, 0])
    h = 0.5 * np.arctan2(s, c)
    return np.concatenate([[np.cos(h)], np.sin(h) * w / s])


def obstacle_geom(k, o):
    """The MJCF geom line of obstacle k (a shrm.scene shape, m_10 = MuJoCo's world)."""
    common = f'name="obst{k}" contype="1" conaffinity="1" rgba="0.8 0.3 0.3 0.4"'
    if o.kind == "sphere":
        return f'<geom {common} type="sphere" pos="{_f(o.center)}" size="{float(o.radius)!r}"/>'
    if o.kind == "capsule":
        return f'<geom {common} type="capsule" fromto="{_f(o.a)} {_f(o.b)}" size="{float(o.radius)!r}"/>'
    if o.kind == "box":
        return (f'<geom {common} type="box" pos="{_f(o.center)}" size="{_f(0.5 * np.asarray(o.size))}" '
                f'quat="{_f(matrix_quaternion(np.asarray(o.rotation, float)))}"/>')
    if o.kind == "halfspace":
        return f'<geom {common} type="plane" pos="{_f(o.point)}" size="0 0 1" quat="{_f(_quat_z_to(o.normal))}"/>'
    raise ValueError(f"no MuJoCo geom for a {o.kind!r} obstacle")


def _insert_after(xml, body, line):
    """``line`` as the first child of <body name="body" ...> (exactly one such body)."""
    pat = re.compile(rf'^(\s*)<body name="{re.escape(body)}"[^>]*>\n', re.M)
    out, count = pat.subn(lambda m: m.group(0) + m.group(1) + "  " + line + "\n", xml)
    if count != 1:
        raise RuntimeError(f"expected one body {body!r} in the MJCF, found {count}")
    return out


def _leg_geoms(xml, i, module, nominal_legs, pose, radius):
    """The two capsules of every leg of module i (1-based) at nominal legs; returns xml, names."""
    _, length = leg_directions(module, pose)
    names, j = [], 0
    for g, L0 in zip(module.legs_layout(), length):
        c = COVER * float(L0)
        if g.actuated:
            j += 1
            lower, upper = f"m{i}_leg{j}", f"m{i}_rod{j}"
            a0, a1, b0, b1 = np.zeros(3), [0, 0, c], [0, 0, -c], np.zeros(3)
        else:  # a passive P-first leg: fixed sleeve in the base, the slide's body at the tip
            u = np.array([0.0, 0, 1]) if g.axis is None else np.asarray(g.axis, float)
            A = np.asarray(g.base, float)
            lower, upper = f"m{i}_base", f"m{i}_{g.name}"
            a0, a1, b0, b1 = A, A + c * u, -c * u, np.zeros(3)
        for body, p, q, s in ((lower, a0, a1, "a"), (upper, b0, b1, "b")):
            names.append(f"c_m{i}_{g.name}_{s}")
            xml = _insert_after(xml, body, _capsule(names[-1], p, q, radius))
    return xml, names


def scene_xml(arm, nominal_legs, body, scene):
    """The MJCF text of the arm and the scene (module docstring), the body geoms' names with
    their modules (0-based), and the obstacle geoms' names."""
    nominal_legs = np.asarray(nominal_legs, float)
    poses = working_poses(arm, nominal_legs)
    xml = free_slides_xml(arm_mjcf(arm, nominal_legs, poses).xml, arm.n)
    bounds = np.asarray(arm.leg_bounds, float)
    geoms, owner = [], []
    for k, m in enumerate(arm.modules):
        i = k + 1
        for j in range(m.dof):
            old = f'<joint name="m{i}_p{j + 1}" type="slide" axis="0 0 1"/>'
            if xml.count(old) != 1:
                raise RuntimeError(f"expected one slide {old!r}")
            xml = xml.replace(old, old[:-2] + f' range="{_f(bounds[k, j])}"/>')
        xml, names = _leg_geoms(xml, i, m, nominal_legs[k], poses[k], float(body.leg_radius[k]))
        if body.platform_radius[k] > 0:
            names.append(f"c_m{i}_disc")
            xml = _insert_after(xml, f"m{i}_platform", f'<geom name="{names[-1]}" type="cylinder" size="'
                                f'{float(body.platform_radius[k])!r} {DISC_HALF_HEIGHT!r}" contype="1" '
                                f'conaffinity="1" {_RGBA}/>')
        geoms += names
        owner += [k] * len(names)
    obst = [obstacle_geom(k, o) for k, o in enumerate(scene.obstacles)]
    xml = xml.replace("  <worldbody>\n", "  <worldbody>\n" + "".join(f"    {g}\n" for g in obst), 1)
    return xml, geoms, np.array(owner), [f"obst{k}" for k in range(len(obst))]


def _pairs_limit_class():
    """mink.CollisionAvoidanceLimit over the geom id pairs given, as given (no pair filter)."""
    import mink

    class PairsLimit(mink.CollisionAvoidanceLimit):
        def _construct_geom_id_pairs(self, geom_pairs):
            return [(min(a, b), max(a, b)) for a, b in geom_pairs]

    return PairsLimit


def geom_pairs(model, geoms, owner, obstacles):
    """Geom id pairs: every body geom with every obstacle, body geoms of modules >= 2 apart."""
    import mujoco

    gid = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in geoms])
    oid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in obstacles]
    pairs = [(int(a), int(b)) for a in gid for b in oid]
    i, j = np.nonzero(owner[:, None] - owner[None, :] >= 2)
    return pairs + [(int(gid[a]), int(gid[b])) for a, b in zip(i, j)]


class MinkScene:
    """mink on the arm in a scene (module docstring): ``solve(target)`` -> (legs (n, 3) m, steps,
    status: "converged", "max_iter" or "qp_infeasible")."""

    def __init__(self, arm, body, scene, *, position_tol, orientation_tol, max_iter=MAX_ITER, step_cap=None,
                 detection=None):
        import mink
        import mujoco

        self._mink, self.arm, self.n = mink, arm, arm.n
        nominal = np.asarray(arm.legs, float)
        xml, geoms, owner, obst = scene_xml(arm, nominal, body, scene)
        self.model = m = mujoco.MjModel.from_xml_string(xml)
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"m{i}_p{j}")
               for i in range(1, arm.n + 1) for j in (1, 2, 3)]
        self.slide_adr = m.jnt_qposadr[ids]
        self.q0 = m.key_qpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "shrm")].copy()
        self.body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"m{arm.n}_platform")
        closures = [f"m{i}_s{j}" for i in range(1, arm.n + 1) for j in (1, 2, 3)]
        self.closures = mink.EqualityConstraintTask(m, cost=1.0, equalities=closures)
        self.task = mink.FrameTask(f"m{arm.n}_platform", "body", position_cost=1.0, orientation_cost=1.0)
        size = float(np.mean(arm.sizes))
        self.pairs = geom_pairs(m, geoms, owner, obst)
        self.collision = _pairs_limit_class()(
            m, self.pairs, gain=REDUNDANCY_DAMPER_GAIN,
            minimum_distance_from_collisions=scene.margin + REDUNDANCY_CLEARANCE_SLACK,
            collision_detection_distance=scene.margin + REDUNDANCY_INFLUENCE * size if detection is None else detection)
        self.limits = [mink.ConfigurationLimit(m), self.collision]
        if step_cap is not None:  # |d r_ij| <= step_cap L_i per step (dt = 1): mink's VelocityLimit
            self.limits.append(mink.VelocityLimit(m, {f"m{i}_p{j}": step_cap * float(arm.sizes[i - 1])
                                                      for i in range(1, arm.n + 1) for j in (1, 2, 3)}))
        self.configuration = mink.Configuration(m, self.q0)
        self.position_tol, self.orientation_tol, self.max_iter = position_tol, orientation_tol, max_iter

    def errors(self, target):
        """Position (m), orientation (rad) errors of m_n1 and the closures' largest |residual| (m)."""
        d = self.configuration.data
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = d.xmat[self.body].reshape(3, 3), d.xpos[self.body]
        dp, dr = pose_errors(T, target)
        return float(dp), float(dr), float(np.max(np.abs(self.closures.compute_error(self.configuration))))

    def solve(self, target):
        mink, conf = self._mink, self.configuration
        conf.update(self.q0)
        self.task.set_target(mink.SE3.from_matrix(np.asarray(target, dtype=float)))
        it, status = 0, "max_iter"
        while it < self.max_iter:
            dp, dr, dc = self.errors(target)
            if dp <= self.position_tol and dr <= self.orientation_tol and dc <= self.position_tol:
                status = "converged"
                break
            try:
                v = mink.solve_ik(conf, [self.task], 1.0, QP_SOLVER, damping=DAMPING, limits=self.limits,
                                  constraints=[self.closures], **QP_OPTIONS)
            except mink.NoSolutionFound:
                status = "qp_infeasible"
                break
            conf.integrate_inplace(v, 1.0)
            it += 1
        return conf.data.qpos[self.slide_adr].reshape(self.n, 3).copy(), it, status


@contextlib.contextmanager
def _fine_discs():
    """shrm.scene.clearances with CHECK_DISC_ITER-level disc searches (a lower bound within
    ~1e-10 m per m of radius) while inside."""
    clearance_module.disc_min = functools.partial(disc_min, iters=CHECK_DISC_ITER)
    try:
        yield
    finally:
        clearance_module.disc_min = disc_min


def measures(arm, body, scene, target, legs):
    """shrm's check of legs (n, 3) (m): the legs' largest excess over the strokes (m), and at
    shrm's FK of the legs on the working modes the end's position (m) and orientation (rad)
    errors, the least clearance (m) and whether the two capsules of every leg cover it."""
    lo, hi = np.asarray(arm.leg_bounds)[..., 0], np.asarray(arm.leg_bounds)[..., 1]
    out = dict(beyond=float(np.max(np.maximum(lo - legs, legs - hi))), dp=np.inf, dr=np.inf, clearance=-np.inf,
               cover_ok=False)
    try:
        poses = working_modes(arm, legs[None], "mink result")[0]
    except ShrmError:
        return out
    dp, dr = pose_errors(arm_fk_modules(arm, poses[None]).platform2world[0, -1], target)
    with _fine_discs():
        out.update(dp=float(dp), dr=float(dr), clearance=clearances(body, scene, poses, gradients=False).minimum)
    nominal = [leg_directions(m, p)[1] for m, p in zip(arm.modules, working_poses(arm, np.asarray(arm.legs)))]
    now = [leg_directions(m, p)[1] for m, p in zip(arm.modules, poses)]
    out["cover_ok"] = all(np.all((r >= COVER * r0) & (r <= 2 * COVER * r0)) for r, r0 in zip(now, nominal))
    return out


def check(m, closure_residual, margin, tols):
    """The first failure (a reason, "" for none) of :func:`measures` ``m`` and the closures'
    residual (m) at the tolerances ``tols`` = (m, rad); strokes within max(tols[0], 1e-9 m)."""
    for bad, reason in ((m["beyond"] > max(CLEARANCE_CHECK_TOL, tols[0]), "strokes"),
                        (not np.isfinite(m["dp"]), "no working mode"),
                        (m["dp"] > tols[0] or m["dr"] > tols[1], "end pose"),
                        (closure_residual > tols[0], "closures"),
                        (m["clearance"] < margin - CLEARANCE_CHECK_TOL, "clearance")):
        if bad:
            return reason
    return ""


def shrm_solver(arm, body, scene, max_iter):
    """shrm's fast route as ``solve(target)`` -> (legs (n, 3) m, steps, status) (closures exact)."""
    def solve(t):
        r = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["strokes"], max_iter=max_iter, method="fast")
        return np.asarray(r.legs), r.iterations, r.status

    return solve


def run(solve, closure, arm, body, scene, T, tols):
    """``solve`` on the targets T after one warm-up: times (s), successes (T, 2) (strict,
    loose), per target (steps, status, measures with the strict failure's reason); ``closure``
    (target) is the closures' residual (m) after a solve.  The solves run back to back and the
    checks after them all: a check between two solves (FK, every clearance with refined disc
    searches) leaves the caches cold for the next, which made shrm's 1 ms solves ~1.5 times
    slower (mink's, 10-20 ms, less)."""
    solve(T[0])
    times, ok, info, solved = [], np.zeros((len(T), 2), bool), [], []
    for t in T:
        t0 = time.perf_counter()
        legs, steps, status = solve(t)
        times.append(time.perf_counter() - t0)
        solved.append((legs, steps, status, closure(t)))  # (the residual now: the solver's state is this solve's)
    for k, (t, (legs, steps, status, residual)) in enumerate(zip(T, solved)):
        m = dict(measures(arm, body, scene, t, legs), closure=residual)
        reasons = [check(m, m["closure"], scene.margin, tol) or ("" if status in ("ok", "converged") else status)
                   for tol in tols]
        ok[k] = [not r for r in reasons]
        info.append((steps, status, dict(m, reason=reasons[0])))
    return np.array(times), ok, info


def _rate(ok):
    return f"{int(ok.sum())} / {len(ok)} ({100 * ok.mean():.0f} %)"


def _counts(xs):
    u, c = np.unique(xs, return_counts=True)
    return ", ".join(f"{a} {b}" for a, b in zip(u, c)) or "none"


def _notes(name, info, margin):
    """Two lines on a row: steps, statuses, failures, worst measures."""
    m, counts = [i[2] for i in info], _counts
    return [f"{name}: steps median {np.median([i[0] for i in info]):.0f}, max "
            f"{max(i[0] for i in info)}; statuses: {counts([i[1] for i in info])}; strict failures: "
            f"{counts([x['reason'] for x in m if x['reason']])}",
            f"{name}: worst over targets: legs beyond the strokes by {max(x['beyond'] for x in m):.2g} m, end "
            f"position error {max(x['dp'] for x in m):.2g} m, orientation "
            f"{max(x['dr'] for x in m):.2g} rad, closure residual {max(x['closure'] for x in m):.2g} m, least "
            f"clearance {min(x['clearance'] for x in m):.4g} m (margin {margin} m); the two capsules cover "
            f"every leg in {sum(x['cover_ok'] for x in m)} / {len(m)}"]


def rows(n, N, max_iter, shrm_iter):
    """The table rows (markdown) of n modules on N targets, and the notes on the mink rows."""
    arm = bench_arm(n)
    body = ArmBody(arm, LEG_RADIUS, PLATFORM_RADIUS)
    scene = cell(arm)
    T = targets(arm, N, seed=1)
    tols = ((IK_POSITION_TOL_DEFAULT * float(np.mean(arm.sizes)), IK_ORIENTATION_TOL_DEFAULT), LOOSE)
    ts, oks, info = run(shrm_solver(arm, body, scene, shrm_iter), lambda t: 0.0, arm, body, scene, T, tols)
    base = np.median(ts)
    table = [(f"shrm fast (strokes, max_iter {shrm_iter})", ts, oks)]
    notes = _notes(f"n = {n}, shrm fast", info, scene.margin)
    size = float(np.mean(arm.sizes))
    for name, cap, det in VARIANTS:
        s = MinkScene(arm, body, scene, position_tol=tols[0][0], orientation_tol=tols[0][1], max_iter=max_iter,
                      step_cap=cap, detection=scene.margin + det * size)
        tm, okm, info = run(s.solve, lambda t: s.errors(t)[2], arm, body, scene, T, tols)
        table.append((f"{name} (max {max_iter})", tm, okm))
        notes += _notes(f"n = {n}, {name} ({len(s.pairs)} geom pairs)", info, scene.margin)
        notes.append(f"n = {n}, {name}: strict success where shrm fast has none: {int((okm[:, 0] & ~oks[:, 0]).sum())}"
                     f"; none where shrm fast has one: {int((~okm[:, 0] & oks[:, 0]).sum())}")
    out = [f"| {n} | {len(scene.obstacles)} | {name} | {_rate(ok[:, 0])} | {_rate(ok[:, 1])} | "
           f"{1e3 * np.median(t):.2f} | {1e3 * t.max():.2f} | {np.median(t) / base:.1f} |" for name, t, ok in table]
    return out, notes


def section(quick=False, ns=(10,), N=20, max_iter=MAX_ITER, shrm_iter=10):
    """The whole section as markdown text (the table and the notes), with the load average."""
    missing = [m for m in ("mink", "daqp", "mujoco") if importlib.util.find_spec(m) is None]
    if missing:
        return f"mink on the same scene: not run ({', '.join(missing)} not installed: pip install -e '.[bench]')"
    if quick:
        ns, N, max_iter, shrm_iter = (4,), 2, 30, 3
    head = [f"mink on the same scene ({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
            f"{os.getloadavg()[0]:.2f}, NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '-')}"
            f"{', smoke run' if quick else ''}):", "",
            "| n | obstacles | method | success (1e-10 m/m, 1e-9 rad) | success (1e-6 m, 1e-4 rad) | "
            "median ms / solve | max ms | ratio to shrm fast (median) |", "|---|---|---|---|---|---|---|---|"]
    notes = []
    for n in ns:
        with contextlib.chdir(pathlib.Path(__file__).resolve().parents[1]):  # (bench_arm reads examples/)
            r, nt = rows(n, N, max_iter, shrm_iter)
        head += r
        notes += nt
    return "\n".join(head + [""] + notes + [f"(load average at the end {os.getloadavg()[0]:.2f})"])


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--targets", type=int, default=50)
    p.add_argument("--n", type=int, nargs="+", default=[4, 10])
    p.add_argument("--max-iter", type=int, default=MAX_ITER, help="mink steps per solve at most")
    p.add_argument("--quick", action="store_true", help="smoke run (n = 4, 2 targets, 30 steps), < 30 s")
    a = p.parse_args()
    print(section(a.quick, tuple(a.n), a.targets, a.max_iter))


if __name__ == "__main__":
    main()
