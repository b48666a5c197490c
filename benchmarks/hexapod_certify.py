"""Time of the certified 6-UPS forward kinematics per platform (40 approximate solutions in,
40 certified boxes and the proven real count out), one thread.

    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_certify.py [--repeat 30] [--flint]
    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_certify.py --quick     # smoke test

Platforms: the stored oracle cases (tests/data/hexapod_certify_cases.npz: Dietmaier's, 12
random general ones, a planar and a semi-regular one; approximations from Bertini 2).  Per
platform: the median and max over --repeat calls after one warm-up, of the wall time and of
the thread's CPU time (the CPU time is the figure to read on a shared, loaded machine); a
last row over all platforms.  --flint adds the reference engine (python-flint balls) on one
call per platform, and its ratio to the fast engine's median.  Target: 10 ms per platform.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import pathlib  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from hexapod_oracle import load_cases  # noqa: E402

from shrm.modules.hexapod.certify import certify_solutions  # noqa: E402

TARGET_MS = 10.0


def time_calls(args, repeat, engine="midrad"):
    """(wall ms (repeat,), cpu ms (repeat,), last result) of ``repeat`` calls after a warm-up."""
    res = certify_solutions(*args, engine=engine)
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.thread_time()
        res = certify_solutions(*args, engine=engine)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
    return 1e3 * np.array(wall), 1e3 * np.array(cpu), res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--flint", action="store_true", help="also time the python-flint reference engine")
    ap.add_argument("--quick", action="store_true", help="3 platforms, 3 repeats (smoke test)")
    a = ap.parse_args(argv)
    cases = load_cases()
    names = sorted(cases)[:3] if a.quick else sorted(cases)
    repeat = 3 if a.quick else a.repeat
    head = f"{'platform':12s} {'k':>3s} {'cert':>4s} {'real':>4s} {'certain':>7s} {'wall med':>9s} {'wall max':>9s} {'cpu med':>8s} {'cpu max':>8s}"
    print(head + ("  flint ms  ratio" if a.flint else ""))
    allw, allc = [], []
    for n in names:
        base, platform, legs, q, p = cases[n]
        args = (base, platform, legs, (q, p))
        w, c, r = time_calls(args, repeat)
        allw.append(w)
        allc.append(c)
        row = (f"{n:12s} {len(q):3d} {r.n_certified:4d} {r.count:4d} {str(r.count_certain):>7s} "
               f"{np.median(w):9.2f} {w.max():9.2f} {np.median(c):8.2f} {c.max():8.2f}")
        if a.flint:
            t0 = time.perf_counter()
            certify_solutions(*args, engine="flint")
            tf = 1e3 * (time.perf_counter() - t0)
            row += f"  {tf:8.0f} {tf / np.median(w):6.0f}"
        print(row)
    w, c = np.concatenate(allw), np.concatenate(allc)
    print(f"{'all':12s} {'':3s} {'':4s} {'':4s} {'':7s} {np.median(w):9.2f} {w.max():9.2f} {np.median(c):8.2f} {c.max():8.2f}")
    print(f"target {TARGET_MS} ms per platform (median); numpy {np.__version__}, 1 thread")


if __name__ == "__main__":
    main()
