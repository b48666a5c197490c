"""arm_ik's branch rule measured: does every ok result's legs give its end pose through shrm solve?

    .venv/bin/python benchmarks/ik_branch.py                 # 1 000 targets (about a minute)
    .venv/bin/python benchmarks/ik_branch.py --targets 200 --seed 3

Targets: exact FK of legs drawn uniformly in 0.6-1.4 x the nominal legs of
``examples/paper_limits.toml`` (clipped to its strokes [0.6, 1.8] m), every module at its
working mode (the continuation from home; legs where it meets a singularity are drawn again),
solved by ``shrm.arm_ik`` from the config's legs.  Each ok result's legs are put into a copy of
the config and solved by ``shrm.solve_arm`` (all modes by the degree-24 polynomial, working
modes by the continuation): its end point must be within 1e-8 m of the IK's.  For
``other_branch`` results the modules' poses are given as pose hints instead (what
``shrm ik`` prints).  Run for ``branch="working"`` (the default) and ``branch="tracked"`` (the
rule before: ok on the branch tracked from the start).  Prints one markdown table, and the
time of the working-branch check itself (``shrm.arm.branch.off_working_branch`` on one ok
result at a time: every module's continuation from home, at least CONTINUATION_STEPS_DEFAULT
steps; median of ``--repeats`` passes over the results; run with NUMBA_NUM_THREADS=1).
"""
import argparse
import dataclasses
import inspect
import pathlib
import time

import numpy as np

import shrm
from shrm.arm.branch import off_working_branch
from shrm.arm.ik import STATUS_NAMES
from shrm.modules.ups_ps_rps.working_mode import continuation
from shrm.tolerances import CONTINUATION_STEPS_DEFAULT

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: m: the reproduction tolerance of the acceptance
TOL = 1e-8


def targets(sol, N, seed):
    """N reachable end poses (N, 4, 4) (module docstring)."""
    rng = np.random.default_rng(seed)
    lo, hi = sol.arm.leg_bounds[..., 0], sol.arm.leg_bounds[..., 1]
    L = np.array([m.L for m in sol.arm.modules])
    l = np.array([m.l for m in sol.arm.modules])
    out = []
    while sum(len(o) for o in out) < N:
        legs = np.clip(sol.legs * rng.uniform(0.6, 1.4, (N,) + sol.legs.shape), lo, hi)
        poses, info = continuation(np.broadcast_to(L, legs.shape[:2]), np.broadcast_to(l, legs.shape[:2]), legs,
                                   on_failure="flag")
        keep = ~info["failed"].any(-1)
        out.append(shrm.arm_fk_modules(sol.arm, poses[keep]).platform2world[:, -1])
    return np.concatenate(out)[:N]


def solve_end(cfg, legs, hints):
    """End point (3,) shrm.solve_arm gives at legs (n, 3) with pose hints {module: pose}."""
    mods = tuple(dataclasses.replace(m, legs=tuple(float(x) for x in legs[k]), rates=(0.0, 0.0, 0.0),
                                     **({"pose_hint": tuple(hints[k]), "mode": None} if k in hints else {}))
                 for k, m in enumerate(cfg.modules))
    try:
        return shrm.solve_arm(dataclasses.replace(cfg, modules=mods)).frames.platform2world[-1][:3, 3]
    except shrm.ShrmError:  # (no working mode at those legs: not reproduced)
        return np.full(3, np.nan)


def run(cfg, sol, T, branch):
    kw = {"branch": branch} if "branch" in inspect.signature(shrm.arm_ik).parameters else {}
    t0 = time.perf_counter()
    res = shrm.arm_ik(sol.arm, T, **kw)
    dt = time.perf_counter() - t0
    other = getattr(res, "other_branch", np.zeros(res.legs.shape[:2], bool))
    names = res.status_names()
    bad, worst = 0, 0.0
    for t in np.flatnonzero((names == "ok") | (names == "other_branch")):
        hints = {k: res.poses[t, k] for k in np.flatnonzero(other[t])}
        d = float(np.abs(solve_end(cfg, res.legs[t], hints) - res.end_pose[t, :3, 3]).max())
        if not d <= TOL:
            bad += int(names[t] == "ok")
            worst = max(worst, d) if np.isfinite(d) else np.inf
    counts = {s: int((names == s).sum()) for s in STATUS_NAMES.values() if (names == s).any()}
    return counts, bad, worst, dt / len(T)


def check_time(arm, T, repeats):
    """(µs per off_working_branch call on one target's result, number of results timed)."""
    res = shrm.arm_ik(arm, T)
    ok = np.flatnonzero(res.status_names() == "ok")
    legs, poses = np.asarray(res.legs)[ok], np.asarray(res.poses)[ok]
    off_working_branch(arm, legs[:1], poses[:1])  # (compiled)
    passes = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for t in range(len(ok)):
            off_working_branch(arm, legs[t:t + 1], poses[t:t + 1])
        passes.append((time.perf_counter() - t0) / max(len(ok), 1))
    return 1e6 * float(np.median(passes)), len(ok)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=24)
    ap.add_argument("--repeats", type=int, default=7, help="passes of the check's timing (median)")
    a = ap.parse_args()
    cfg = shrm.load_config(ROOT / "examples" / "paper_limits.toml")
    sol = shrm.solve_arm(cfg)
    T = targets(sol, a.targets, a.seed)
    shrm.arm_ik(sol.arm, T[:2])  # (compiled, and the start's working modes kept)
    print(f"{len(T)} reachable targets of examples/paper_limits.toml, legs 0.6-1.4 x nominal, seed {a.seed}\n")
    print("| branch | statuses | ok not reproduced by shrm solve (1e-8 m) | worst (m) | time per target |")
    print("|---|---|---|---|---|")
    for branch in ("working", "tracked"):
        counts, bad, worst, dt = run(cfg, sol, T, branch)
        text = ", ".join(f"{k} {v}" for k, v in counts.items())
        print(f"| {branch} | {text} | {bad} | {worst:.3g} | {dt * 1e6:.0f} µs |")
    us, m = check_time(sol.arm, T, a.repeats)
    n = sol.arm.n
    print(f"\nworking-branch check (off_working_branch) of {m} ok results, {n} modules each: {us:.1f} µs per call,"
          f" {us / n:.2f} µs per module, {us / n / CONTINUATION_STEPS_DEFAULT:.3f} µs per continuation step"
          f" (at most; {CONTINUATION_STEPS_DEFAULT} steps or more per module)")


if __name__ == "__main__":
    main()
