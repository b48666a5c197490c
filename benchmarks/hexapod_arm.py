"""Whole-arm IK of the four-hexapod arm (examples/hexapods.toml) beside the 2-UPS/PS+RPS rows of
the same run (ratios; on a shared machine only ratios of one run compare).

    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_arm.py [--targets 30]
    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_arm.py --quick     # smoke test

Rows, one thread, ``shrm.arm_ik`` per target (benchmarks/module_types.py's ``arm_ik_time``:
targets the end poses at legs within +/- 5 % of the nominal ones, one target per call from the
nominal legs, median over --targets targets, engine auto): the four-hexapod arm (its compiled
arm IK, modules/hexapod/_arm_ik), the same arm by the numpy reference route (engine "numpy",
--numpy-targets targets), the paper's arm of 2-UPS/PS+RPS modules cut to four modules and the
10-module arm of module_types.py's 2-UPS/PS+RPS row.  Target of the hexapod row: 0.5 ms (the
hexapod issue's acceptance).
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from module_types import _config, _try, _working_modes, arm_ik_time, fmt  # noqa: E402

#: s per target of the hexapod row
TARGET = 0.5e-3
ROWS = (("6-UPS", "hexapods.toml", 4), ("2-UPS/PS+RPS", "paper.toml", 4), ("2-UPS/PS+RPS", "paper.toml", 10))
#: the row of the hexapod arm by the numpy reference route
NUMPY_ROW = "6-UPS (numpy route)"


def numpy_route_time(cfg, n_targets, rng):
    """Median seconds per target of shrm.arm_ik(engine="numpy") (the reference route), the
    targets of module_types.py's ``arm_ik_time``."""
    import statistics

    import shrm
    arm = shrm.Arm.from_config(cfg)
    legs = arm.legs * rng.uniform(0.95, 1.05, (n_targets,) + arm.legs.shape)
    T = shrm.arm_fk_modules(arm, _working_modes(arm, legs)).platform2world[..., -1, :, :]
    shrm.arm_ik(arm, T[0], engine="numpy")
    ts, ok = [], 0
    for k in range(n_targets):
        t = time.perf_counter()
        r = shrm.arm_ik(arm, T[k], engine="numpy")
        ts.append(time.perf_counter() - t)
        ok += bool(np.all(np.asarray(r.status) == 0))
    return statistics.median(ts), ok


def measure(targets, numpy_targets):
    """[(type, modules, (median s, reached) or reason)] of the rows."""
    rng = np.random.default_rng(20261224)
    rows = [(name, n, _try(arm_ik_time, _config(toml, n), targets, rng)) for name, toml, n in ROWS]
    rows.insert(1, (NUMPY_ROW, 4, _try(numpy_route_time, _config("hexapods.toml", 4), numpy_targets, rng)))
    return rows


def table(rows, judge=True):
    """Markdown rows: median per target, targets reached, the target, the ratio to the
    2-UPS/PS+RPS arm of the same number of modules."""
    base = {n: v[0] for name, n, v in rows if name == "2-UPS/PS+RPS" and isinstance(v, tuple)}
    ref = {name: v[0] for name, _, v in rows if isinstance(v, tuple)}.get(NUMPY_ROW)
    lines = ["| type | modules | arm_ik per target | target | × numpy route | × 2-UPS/PS+RPS (4) | × 2-UPS/PS+RPS (10) |",
             "|---|---|---|---|---|---|---|"]
    for name, n, v in rows:
        if isinstance(v, str):
            lines.append(f"| {name} | {n} | {v} | | | | |")
            continue
        ok = (f"≤ {fmt(TARGET)}: " + ("yes" if v[0] <= TARGET else "**no**")) if name == "6-UPS" and judge else ""
        six = name.startswith("6-UPS")
        ratios = [f"{v[0] / base[k]:.3g}" if k in base and six else "" for k in (4, 10)]
        vs_numpy = f"{v[0] / ref:.3g}" if ref and six else ""
        lines.append(f"| {name} | {n} | {fmt(v[0])} ({v[1]} reached) | {ok} | {vs_numpy} | {ratios[0]} | {ratios[1]} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=30)
    ap.add_argument("--numpy-targets", type=int, default=5, help="targets of the numpy route's row (~0.25 s each)")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}", flush=True)
    print(table(measure(3 if a.quick else a.targets, 1 if a.quick else a.numpy_targets), judge=not a.quick))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
