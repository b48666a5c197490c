"""Follow-the-leader (shrm.follow_the_leader): time per step of an arm of n modules along a bent
curve, against one plain arm_ik call of the same arm in the same run.

    NUMBA_NUM_THREADS=1 python benchmarks/follow.py [--n 10] [--steps 40] [--repeats 5] [--quick]

Arm: n 2-UPS/PS+RPS modules (examples/paper_limits.toml's four cycled, legs 1.2 m, strokes
[0.6, 1.8] m).  Curve: up the z axis for 0.6 of the start chain's length L, then an arc of radius
8 m; the tip inserted from 0.8 L to 1.09 L in ``--steps`` steps.  Rows: "fit step" is the
per-step loop (the Gauss-Newton fit, the deviations and the checks of each step) over the steps;
"whole call" adds the start (the working poses of the start legs), the type's IK of every step's
legs and the working-branch check of all steps; "plain arm_ik" is one
``shrm.arm_ik(arm, end pose, 1.01 x the nominal legs, branch="working")`` of a step's end pose.
Medians over the repeats; ratios within this run.  The CPU columns are time.process_time: on a
shared, loaded machine the wall time also counts the time other processes hold the cores.
"""
import argparse
import os
import time
import tomllib

import numpy as np

import shrm
from shrm.arm.follow.curve import LeaderCurve
from shrm.arm.follow.fit import ChainFit
from shrm.arm.follow.follow import _run, _stations
from shrm.arm.working_mode import working_modes


def bench_arm(n):
    data = tomllib.load(open("examples/paper_limits.toml", "rb"))
    data["modules"] = [dict(data["modules"][k % 4], legs=[1.2, 1.2, 1.2]) for k in range(n)]
    return shrm.Arm.from_config(shrm.parse_config(data))


def bent(length, radius=8.0):
    th = np.linspace(0, 0.5 * length / radius, 80)
    arc = np.stack([radius * (1 - np.cos(th)), 0 * th, 0.6 * length + radius * np.sin(th)], 1)
    return np.vstack([[[0, 0, z] for z in np.linspace(0.1, 0.6 * length, 10)[:-1]], arc])


def median_time(fn, repeats, clock=time.perf_counter):
    """Median seconds of fn() over repeats (after one warm-up call) by ``clock``: wall time, or
    time.process_time, the CPU time of this process (what a loaded machine's other work leaves out)."""
    fn()
    out = []
    for _ in range(repeats):
        t = clock()
        fn()
        out.append(clock() - t)
    return float(np.median(out))


def rows(n, steps, repeats, engine):
    arm = bench_arm(n)
    poses0 = working_modes(arm, np.asarray(arm.legs)[None], "benchmark")[0]
    w, L = _stations(arm, poses0)
    pts = bent(L)
    s = np.linspace(0.8 * L, 1.09 * L, steps)
    curve, fit = LeaderCurve.from_tip_path(pts), ChainFit(arm, engine)
    tol = 1e-3 * float(np.mean(arm.sizes))
    t_fit = median_time(lambda: _run(fit, curve, w, s, poses0, tol, 0.15, 30), repeats) / steps
    cpu_fit = median_time(lambda: _run(fit, curve, w, s, poses0, tol, 0.15, 30), repeats, time.process_time) / steps
    t_all = median_time(lambda: shrm.follow_the_leader(arm, pts, s, engine=engine), repeats) / steps
    res = shrm.follow_the_leader(arm, pts, s, engine=engine)
    target = shrm.arm_fk_modules(arm, res.poses[steps // 2]).platform2world[-1]
    ik = lambda: shrm.arm_ik(arm, target, 1.01 * np.asarray(arm.legs), branch="working", engine=engine)  # noqa: E731
    t_ik, cpu_ik = median_time(ik, repeats), median_time(ik, repeats, time.process_time)
    return dict(n=n, engine=engine, status=res.status, dev=res.max_deviation, ang=res.max_angle,
                iters=float(np.mean(res.iterations)), fit=t_fit, all=t_all, ik=t_ik, cpu_fit=cpu_fit,
                cpu_ik=cpu_ik)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[10])
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--engines", nargs="+", default=["numba", "numpy"])
    ap.add_argument("--quick", action="store_true", help="a smoke run: 4 steps, 1 repeat")
    a = ap.parse_args()
    if a.quick:
        a.steps, a.repeats = 4, 1
    print(f"NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '(unset)')}, load average "
          f"{os.getloadavg()[0]:.2f}, {a.steps} steps, median of {a.repeats}")
    print("| n | engine | status | max deviation (m) | max angle (rad) | GN iterations / step | fit step (ms) | "
          "whole call / step (ms) | plain arm_ik (ms) | fit step / arm_ik | fit step CPU (ms) | arm_ik CPU (ms) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in a.n:
        for eng in a.engines:
            r = rows(n, a.steps, a.repeats, eng)
            print(f"| {r['n']} | {r['engine']} | {r['status']} | {r['dev']:.2e} | {r['ang']:.4f} | {r['iters']:.2f} | "
                  f"{1e3 * r['fit']:.3f} | {1e3 * r['all']:.3f} | {1e3 * r['ik']:.3f} | {r['fit'] / r['ik']:.4f} | "
                  f"{1e3 * r['cpu_fit']:.3f} | {1e3 * r['cpu_ik']:.3f} |")


if __name__ == "__main__":
    main()
