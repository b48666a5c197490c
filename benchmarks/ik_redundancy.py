"""arm_ik_redundant in a scene of 10 obstacles: the time per solve and the success rate of the
fast route (method="fast") and of the reference route (SLSQP steps, method="reference") of an
arm of n modules, in the same run, with the plain arm_ik's time (the objectives' table:
benchmarks/ik_objectives.py).

    NUMBA_NUM_THREADS=1 python benchmarks/ik_redundancy.py [--speed-targets 20] [--n 4 10] [--repeats 3] [--quick]

Targets: exact FK of the working modes of legs drawn uniformly within nominal -/+ 15 % (seed 0),
full pose; strokes nominal -/+ 20 % (benchmarks/ik_accuracy.py's arm).  "improved": the measure
is better after than before (lower for strokes and shape, higher for singularity).  Besides the
routes: the plain arm_ik (the start of every solve) and the working-branch check of its solution
(:func:`shrm.arm.branch.off_working_branch`, which every solve's result pays once more), the
fixed part of a solve.
"""
import argparse
import os
import time

import numpy as np

import shrm
from shrm.arm.branch import off_working_branch
from shrm.arm.redundancy import arm_ik_redundant
from shrm.arm.working_mode import working_modes
from shrm.scene import ArmBody, Box, HalfSpace, Scene, Sphere

STROKE, SPREAD = 0.2, 0.15


def bench_arm(n):
    cfg = shrm.load_config("examples/paper.toml")
    mods = [cfg.modules[k % 4] for k in range(n)]
    nom = np.array([m.legs for m in mods])
    return shrm.Arm.alternating([shrm.UpsPsRps(m.L, m.l) for m in mods],
                                strokes=np.stack([nom * (1 - STROKE), nom * (1 + STROKE)], -1), legs=nom)


def targets(arm, N, seed=0):
    rng = np.random.default_rng(seed)
    legs = np.asarray(arm.legs)[None] * rng.uniform(1 - SPREAD, 1 + SPREAD, (N,) + arm.legs.shape)
    return shrm.arm_fk_modules(arm, working_modes(arm, legs, "benchmark")).platform2world[:, -1]


def cell(arm):
    """10 obstacles around the arm's nominal body: 5 spheres, 4 boxes, the floor."""
    top = shrm.arm_fk_modules(arm, working_modes(arm, np.asarray(arm.legs)[None], "b")[0]).platform2world[:, :3, 3]
    out = [HalfSpace(np.array([0, 0, -0.1]), np.array([0, 0, 1.0]))]
    for k in range(9):
        c = top[(k * (arm.n - 1)) // 8] + 1.6 * np.array([np.cos(2.1 * k), np.sin(2.1 * k), 0.0])
        out.append(Sphere(c, 0.2) if k % 2 else Box(c, np.array([0.3, 0.3, 0.4]), np.eye(3)))
    return Scene(tuple(out), 0.02)


def _row(arm, T, scene, body, method, max_iter, repeats):
    """(median ms per solve, least ms per solve, ok count) of one route on the targets T, each
    solved ``repeats`` times (the least: the time with the least interference of other loads)."""
    arm_ik_redundant(arm, T[0], scene=scene, body=body, objectives=["strokes"], max_iter=2, method=method)  # (warm-up)
    times, ok = [], 0
    for _ in range(repeats):
        for t in T:
            t0 = time.perf_counter()
            r = arm_ik_redundant(arm, t, scene=scene, body=body, objectives=["strokes"], max_iter=max_iter,
                                 method=method)
            times.append(time.perf_counter() - t0)
            ok += r.ok
    return 1e3 * np.median(times), 1e3 * np.min(times), ok // repeats


def _fixed(arm, T):
    """(median ms of the plain arm_ik, median ms of the working-branch check of its solution):
    the start and the end check every solve pays."""
    plain, check = [], []
    for t in T:
        t0 = time.perf_counter()
        ik = shrm.arm_ik(arm, t)
        plain.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        off_working_branch(arm, np.asarray(ik.legs)[None], np.asarray(ik.poses)[None])
        check.append(time.perf_counter() - t0)
    return 1e3 * np.median(plain), 1e3 * np.median(check)


def speed(ns, N, ref_N, quick, repeats):
    print("| n | obstacles | route | solves | status ok | median ms / solve (strokes, max_iter 10) | least ms |"
          " ratio to fast (medians) | plain arm_ik median ms | branch check median ms |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n in ns:
        arm = bench_arm(n)
        body = ArmBody(arm, 0.03, 0.3)
        scene = cell(arm)
        T = targets(arm, N, seed=1)
        shrm.arm_ik(arm, T[0])
        plain, check = _fixed(arm, T)
        it = 3 if quick else 10
        fast_ms, fast_min, fast_ok = _row(arm, T, scene, body, "fast", it, repeats)
        ref_ms, ref_min, ref_ok = _row(arm, T[:ref_N], scene, body, "reference", it, 1)
        for name, ms, least, ok, cnt in (("fast", fast_ms, fast_min, fast_ok, N),
                                         ("reference", ref_ms, ref_min, ref_ok, min(ref_N, N))):
            print(f"| {n} | {len(scene.obstacles)} | {name} | {cnt} | {ok} ({100 * ok / cnt:.0f} %) | {ms:.2f} | "
                  f"{least:.2f} | {ms / fast_ms:.1f} | {plain:.2f} | {check:.2f} |")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--speed-targets", type=int, default=20)
    p.add_argument("--reference-targets", type=int, default=8, help="targets of the (slow) reference rows")
    p.add_argument("--n", type=int, nargs="+", default=[4, 10])
    p.add_argument("--repeats", type=int, default=3, help="solves of each target by the fast route")
    p.add_argument("--quick", action="store_true", help="smoke run: few targets, few iterations")
    a = p.parse_args()
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {os.getloadavg()[0]:.2f}, "
          f"NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '-')}")
    speed(a.n, 3 if a.quick else a.speed_targets, 2 if a.quick else a.reference_targets, a.quick,
          1 if a.quick else a.repeats)
    print(f"(load average at the end {os.getloadavg()[0]:.2f})")


if __name__ == "__main__":
    main()
