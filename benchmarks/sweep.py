"""Speed of the sweep evaluator (docs/maps.md "How it is fast"), one process, one core.

    PYTHONPATH=src .venv/bin/python benchmarks/sweep.py [--samples 100000] [--rounds 5] [--check 10000]

The paper arm (examples/paper.toml) over its default sweep box (every leg -/+ 20 %), uniform
samples as a sweep draws them.  Four routes, timed alternately round after round (the best round
of each counts; on a shared machine the spread of single rounds is tens of percent):

- FK + sigma_min: ``evaluate(..., box=box, stiffness=False)`` (tables, compiled kernels);
- full: ``evaluate(..., box=box)`` (also cond, stiffness, deflection);
- today's route: ``evaluate(...)`` without a box (every module continued from home, numba);
- solve_arm per sample (the public one-configuration solver, in a Python loop).

The tables are built once before the timing (their time is printed apart: once per sweep and
worker process).  Then a correctness check on ``--check`` samples: the fast working modes
against the continuation from home of every module, the statuses, and the values against
today's route on the first 2 000.
"""
import argparse
import dataclasses
import pathlib
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _timed(fn):
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def _setup():
    from shrm import load_config
    from shrm.arm.model import Arm
    from shrm.sweep import sweep_settings

    cfg = load_config(ROOT / "examples" / "paper.toml")
    s = sweep_settings(cfg)
    return cfg, Arm.from_config(cfg), (s.leg_min, s.leg_max)


def _solve_arm_loop(cfg, legs):
    from shrm import solve_arm

    for row in legs:
        solve_arm(cfg.replace(modules=tuple(dataclasses.replace(m, legs=tuple(float(x) for x in r))
                                            for m, r in zip(cfg.modules, row))))


def speed(cfg, arm, box, n, rounds):
    """{route: samples/s} (best round of each) and the tables' build time (s)."""
    from shrm.sweep import evaluate
    from shrm.sweep.sampling import sample_chunk
    from shrm.sweep.table import arm_tables

    legs = sample_chunk(box[0], box[1], "uniform", 1, 0, n, n)
    t_table = _timed(lambda: arm_tables(arm, *box))
    evaluate(arm, legs[:50], cfg.wrench, box=box)  # compile / load the kernels
    evaluate(arm, legs[:50], cfg.wrench)
    n_today, n_solve = min(n, 2000), min(n, 40)
    runs = {
        "FK + sigma_min (tables)": (n, lambda: evaluate(arm, legs, cfg.wrench, box=box, stiffness=False)),
        "full: + cond, stiffness, deflection (tables)": (n, lambda: evaluate(arm, legs, cfg.wrench, box=box)),
        "today's route (continuation from home, numba)": (n_today, lambda: evaluate(arm, legs[:n_today], cfg.wrench)),
        "solve_arm per sample": (n_solve, lambda: _solve_arm_loop(cfg, legs[:n_solve])),
    }
    best = {k: np.inf for k in runs}
    for _ in range(rounds):
        for k, (m, fn) in runs.items():
            best[k] = min(best[k], _timed(fn) / m)
    return {k: 1.0 / v for k, v in best.items()}, t_table


def check(cfg, arm, box, n):
    """Agreement of the fast route with the continuation (poses, statuses) and today's route."""
    from shrm.modules.ups_ps_rps.working_mode import continuation
    from shrm.modules.ups_ps_rps.pose import pose_distance
    from shrm.sweep import OK, evaluate
    from shrm.sweep.fast import table_modes
    from shrm.sweep.sampling import sample_chunk

    legs = sample_chunk(box[0], box[1], "uniform", 2, 0, n, n)
    L, l = np.array([m.L for m in arm.modules]), np.array([m.l for m in arm.modules])
    r = evaluate(arm, legs, cfg.wrench, box=box)
    ref, info = continuation(np.broadcast_to(L, legs.shape[:2]), np.broadcast_to(l, legs.shape[:2]), legs,
                             on_failure="flag")
    ok = r.status == OK
    from_table = table_modes(arm, legs, L, l, box)[4]
    m = min(n, 2000)
    today = evaluate(arm, legs[:m], cfg.wrench)
    rel = {}
    for name in ("end_position", "end_rotation", "sigma_min", "cond", "k_trans_min", "k_rot_min", "deformation"):
        a, b = getattr(r, name)[:m], getattr(today, name)
        rel[name] = float(np.nanmax(np.abs(a - b)) / np.nanmax(np.abs(b)))
    return {"samples": n, "status equal": bool(np.array_equal(ok, ~info["failed"].any(-1))),
            "not OK": int((~ok).sum()), "modules from the table": float(from_table.mean()),
            "max pose distance (Z/L, rad)": float(pose_distance(r.poses[ok], ref[ok], L).max()),
            "statuses equal today's": bool(np.array_equal(r.status[:m], today.status)), "max relative": rel}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=int, default=100_000)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--check", type=int, default=10_000)
    a = p.parse_args()
    cfg, arm, box = _setup()
    rates, t_table = speed(cfg, arm, box, a.samples, a.rounds)
    today = rates["today's route (continuation from home, numba)"]
    print(f"paper arm (n = {arm.n}), default box, {a.samples} samples, best of {a.rounds} rounds; "
          f"tables built once in {t_table:.2f} s\n")
    print("| route | samples/s | vs today's route | vs solve_arm |")
    print("|---|---:|---:|---:|")
    for k, v in rates.items():
        print(f"| {k} | {v:,.0f} | {v / today:,.1f} x | {v / rates['solve_arm per sample']:,.0f} x |")
    if a.check:
        print()
        for k, v in check(cfg, arm, box, a.check).items():
            print(f"- {k}: {v}")


if __name__ == "__main__":
    main()
