"""Follow-the-leader (shrm.follow_the_leader): time per step of an arm of n modules along a bent
curve, against one plain arm_ik call of the same arm in the same run.

    NUMBA_NUM_THREADS=1 python benchmarks/follow.py [--n 10] [--steps 40] [--repeats 9] [--quick]

Arm: n 2-UPS/PS+RPS modules (examples/paper_limits.toml's four cycled, legs 1.2 m, strokes
[0.6, 1.8] m).  Curve: up the z axis for 0.6 of the start chain's length L, then an arc of radius
8 m; the tip inserted from 0.8 L to 1.09 L in ``--steps`` steps.  Rows: "fit step" is the
per-step loop (the Gauss-Newton fit, the deviations and the checks of each step) over the steps;
"its compiled loop alone" is the one compiled call of the fits (numba route), "the step-by-step
loop instead" the same fits by a Python loop over the steps and the Gauss-Newton iterations with
one compiled call per iteration (the route before the loop was compiled, kept as the numpy
route's loop); "whole call" adds the start (the working poses of the start legs), the type's IK
of every step's legs and the working-branch check of all steps; "plain arm_ik" is one
``shrm.arm_ik(arm, end pose, 1.01 x the nominal legs, branch="working")`` of a step's end pose.
Each call is timed by wall clock and by CPU time (time.process_time) in the same repeat; the
table gives the median and the largest over the repeats of both, and the medians' ratios to
plain arm_ik in this run.  On a shared, loaded machine the wall time also counts the time other
processes hold the cores: compare the CPU columns and the ratios, and read the load average
printed before and after.  In the numba route the per-step loop is one compiled call
(:mod:`shrm.arm.follow._steps`).
"""
import argparse
import os
import time
import tomllib

import numpy as np

import shrm
from shrm.arm.follow.curve import LeaderCurve
from shrm.arm.follow.fit import ChainFit
from shrm.arm.follow.follow import _fit_steps, _run, _stations
from shrm.arm.working_mode import working_modes


def bench_arm(n):
    data = tomllib.load(open("examples/paper_limits.toml", "rb"))
    data["modules"] = [dict(data["modules"][k % 4], legs=[1.2, 1.2, 1.2]) for k in range(n)]
    return shrm.Arm.from_config(shrm.parse_config(data))


def bent(length, radius=8.0):
    th = np.linspace(0, 0.5 * length / radius, 80)
    arc = np.stack([radius * (1 - np.cos(th)), 0 * th, 0.6 * length + radius * np.sin(th)], 1)
    return np.vstack([[[0, 0, z] for z in np.linspace(0.1, 0.6 * length, 10)[:-1]], arc])


def times(fn, repeats):
    """Wall (time.perf_counter) and CPU (time.process_time, this process only: what a loaded
    machine's other work leaves out) seconds of each of ``repeats`` calls of fn(), after two
    warm-up calls (the first may compile, or load from numba's cache, what the second meets
    again): two arrays (repeats,)."""
    fn()
    fn()
    wall, cpu = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        fn()
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - w)
    return np.array(wall), np.array(cpu)


def rows(n, steps, repeats, engine):
    arm = bench_arm(n)
    poses0 = working_modes(arm, np.asarray(arm.legs)[None], "benchmark")[0]
    w, L = _stations(arm, poses0)
    pts = bent(L)
    s = np.linspace(0.8 * L, 1.09 * L, steps)
    curve, fit = LeaderCurve.from_tip_path(pts), ChainFit(arm, engine)
    tol = 1e-3 * float(np.mean(arm.sizes))
    res = shrm.follow_the_leader(arm, pts, s, engine=engine)
    target = shrm.arm_fk_modules(arm, res.poses[steps // 2]).platform2world[-1]
    out = dict(n=n, engine=engine, status=res.status, dev=res.max_deviation, tol=res.tol_position,
               ang=res.max_angle, iters=float(np.mean(res.iterations)))
    out["fit"] = [t / steps for t in times(lambda: _run(fit, curve, w, s, poses0, tol, 0.15, 30), repeats)]
    if fit.kern is not None:                 # the same fits, one compiled call per Gauss-Newton iteration
        X, T = curve.at(s[:, None] * w)
        out["py"] = [t / steps for t in times(lambda: _fit_steps(fit, X, T, s, poses0, tol, 30), repeats)]
        out["loop"] = [t / steps for t in times(lambda: fit.steps(poses0, X, T, s, tol, 30), repeats)]
    out["all"] = [t / steps for t in times(lambda: shrm.follow_the_leader(arm, pts, s, engine=engine), repeats)]
    out["ik"] = times(lambda: shrm.arm_ik(arm, target, 1.01 * np.asarray(arm.legs), branch="working",
                                          engine=engine), repeats)
    return out


def table(r):
    """The rows of one arm and engine: each timed call's wall and CPU ms, median and max, and
    the medians' ratio to plain arm_ik."""
    head = (f"{r['n']} modules, {r['engine']}: {r['status']}, max deviation {r['dev']:.2e} m (tolerance "
            f"{r['tol']:.2e} m), max angle {r['ang']:.4f} rad, {r['iters']:.2f} GN iterations / step")
    lines = [head, "| call | wall median (ms) | wall max (ms) | CPU median (ms) | CPU max (ms) | "
             "wall / arm_ik wall | CPU / arm_ik CPU |", "|---|---|---|---|---|---|---|"]
    ik_w, ik_c = (float(np.median(v)) for v in r["ik"])
    for name, key in (("fit step (per step)", "fit"), ("  its compiled loop alone", "loop"),
                      ("  the step-by-step loop instead", "py"), ("whole call (per step)", "all"),
                      ("plain arm_ik", "ik")):
        if key not in r:
            continue
        wall, cpu = r[key]
        lines.append(f"| {name} | {1e3 * np.median(wall):.3f} | {1e3 * wall.max():.3f} | {1e3 * np.median(cpu):.3f} | "
                     f"{1e3 * cpu.max():.3f} | {np.median(wall) / ik_w:.3f} | {np.median(cpu) / ik_c:.3f} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[10])
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--engines", nargs="+", default=["numba", "numpy"])
    ap.add_argument("--quick", action="store_true", help="a smoke run: 4 steps, 1 repeat")
    a = ap.parse_args()
    if a.quick:
        a.steps, a.repeats = 4, 1
    print(f"NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '(unset)')}, {a.steps} steps, "
          f"{a.repeats} repeats, load average {' '.join(f'{v:.2f}' for v in os.getloadavg())} (1, 5, 15 min) at start")
    for n in a.n:
        for eng in a.engines:
            print(table(rows(n, a.steps, a.repeats, eng)))
            print(f"load average {os.getloadavg()[0]:.2f} after\n")


if __name__ == "__main__":
    main()
