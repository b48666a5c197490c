"""Where a LocalCluster pays off: the wall time of ``run_sweep`` in this process against a fresh
LocalCluster (its start and stop included, as ``shrm sweep`` pays them) for growing N
(docs/maps.md, "In process or on a cluster").

    .venv/bin/python benchmarks/sweep_threshold.py                       # N = 2e4 .. 1e6, 2 workers
    .venv/bin/python benchmarks/sweep_threshold.py --samples 20000 200000 --workers 2

The paper arm (examples/paper.toml), default box, uniform, chunks of --chunk samples, numba
engine (its cache warmed by a first in-process run); each store in a temporary directory.
Prints one row per N: in process (s), cluster (s), their ratio.
"""
import argparse
import pathlib
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]


def wall(n_samples, chunk, where):
    """Wall time (s) of one sweep; ``where`` is "process" or a worker count (LocalCluster)."""
    from shrm.sweep.run import run_sweep

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_sweep(str(ROOT / "examples" / "paper.toml"), n_samples, str(pathlib.Path(tmp) / "map.zarr"),
                  chunk=chunk, workers=0 if where == "process" else where, engine="numba")
        return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, nargs="*", default=[20000, 100000, 300000, 1000000])
    ap.add_argument("--chunk", type=int, default=100000)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    wall(2000, a.chunk, "process")  # compile / load the kernels once
    print(f"{'N':>9} {'in process (s)':>15} {f'cluster of {a.workers} (s)':>18} {'cluster / process':>18}", flush=True)
    for n in a.samples:
        p = wall(n, a.chunk, "process")
        c = wall(n, a.chunk, a.workers)
        print(f"{n:>9} {p:>15.2f} {c:>18.2f} {c / p:>18.2f}", flush=True)


if __name__ == "__main__":
    main()
