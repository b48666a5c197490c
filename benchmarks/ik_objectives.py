"""Each objective of arm_ik_redundant against the plain minimum-norm arm_ik: its measure before
and after on N targets, and the share of targets where it is better after.

    NUMBA_NUM_THREADS=1 python benchmarks/ik_objectives.py [--targets 1000] [--quick]

The arm and targets of benchmarks/ik_redundancy.py (4 paper modules cycled, strokes nominal
-/+ 20 %; exact FK of the working modes of legs within nominal -/+ 15 %, seed 0, full pose), no
scene.  "strokes" and "shape" by the fast route, "singularity" and the statics objectives by the
reference route (the fast route does not compute them): "stiffness" along the direction of the
load force of examples/paper.toml, "deflection" and "leg_force" under that load
(:func:`shrm.arm.redundancy.objectives_statics.from_config`).  "improved": better after than
before (lower, higher for singularity and stiffness); a target the plain solve misses counts as
not solved.
"""
import argparse
import os
import sys
import time

import numpy as np

import shrm
from ik_redundancy import bench_arm, targets
from shrm.arm.redundancy import arm_ik_redundant
from shrm.arm.redundancy.objectives_statics import STATICS_OBJECTIVES, from_config

ROUTES = {"strokes": "fast", "singularity": "reference", "shape": "fast", "stiffness": "reference",
          "deflection": "reference", "leg_force": "reference"}
HIGHER = ("singularity", "stiffness")


def objective(name):
    """The objective of ``name``: a statics one from examples/paper.toml's [load], else the name."""
    return from_config(name, shrm.load_config("examples/paper.toml")) if name in STATICS_OBJECTIVES else name


def table(N, quick, which):
    arm = bench_arm(4)
    T = targets(arm, N)
    print("| objective | route | targets | solved | improved | measure before (median) | after (median) |"
          " ms / solve (median) |")
    print("|---|---|---|---|---|---|---|---|")
    for obj in which:
        spec = objective(obj)
        before, after, better, ok, times = [], [], 0, 0, []
        for t in T:
            t0 = time.perf_counter()
            r = arm_ik_redundant(arm, t, objectives=[spec], max_iter=5 if quick else 40, method=ROUTES[obj])
            times.append(time.perf_counter() - t0)
            if not r.ok:
                continue
            ok += 1
            b, a = r.before[obj], r.after[obj]
            before.append(b), after.append(a)
            better += (a > b) if obj in HIGHER else (a < b)
            if len(times) % 100 == 0:  # (progress on stderr: a long run under load can be read early)
                print(f"{obj}: {len(times)} targets, {ok} solved, {better} improved", file=sys.stderr, flush=True)
        print(f"| {obj} | {ROUTES[obj]} | {N} | {ok} | {100 * better / N:.1f} % | {np.median(before):.4g} | "
              f"{np.median(after):.4g} | {1e3 * np.median(times):.2f} |", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--targets", type=int, default=1000)
    p.add_argument("--objectives", nargs="+", default=list(ROUTES), choices=list(ROUTES))
    p.add_argument("--quick", action="store_true", help="smoke run: 5 targets, few iterations")
    a = p.parse_args()
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {os.getloadavg()[0]:.2f}, "
          f"NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '-')}")
    table(5 if a.quick else a.targets, a.quick, a.objectives)


if __name__ == "__main__":
    main()
