"""A sweep through a dask.distributed LocalCluster: wall time, peak memory per worker, and the
parallel efficiency of 2 workers against 1 (docs/performance.md, "Sweeps on a cluster").

    .venv/bin/python benchmarks/sweep_cluster.py                 # 10^7 samples on 2 workers, 4e6 on 1 and 2
    .venv/bin/python benchmarks/sweep_cluster.py --samples 1000000 --efficiency-samples 400000

The paper arm (examples/paper.toml), default sweep box and method (uniform), chunks of 1e5
samples, numba engine; each run on a fresh LocalCluster (processes, one thread each) started
before the clock, its store in a temporary directory.  Every worker's resident set size is
read every POLL_S seconds while the sweep runs (psutil in each worker): the peak per worker
is the largest reading.  Efficiency = (samples/s with 2 workers) / (2 x samples/s with 1).
"""
import argparse
import pathlib
import tempfile
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: s between two readings of the workers' memory
POLL_S = 0.5


def _rss():
    import psutil

    return psutil.Process().memory_info().rss


def run(n_samples, workers):
    """(wall time s, peak RSS per worker in bytes {worker: peak}) of one sweep."""
    import distributed

    from shrm.sweep.run import run_sweep

    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client, tempfile.TemporaryDirectory() as tmp:
        peaks, done = {}, threading.Event()

        def poll():
            while not done.is_set():
                try:
                    for w, v in client.run(_rss).items():
                        peaks[w] = max(peaks.get(w, 0), v)
                except Exception:  # a worker between tasks or closing: next reading
                    pass
                done.wait(POLL_S)

        t = threading.Thread(target=poll, daemon=True)
        t.start()
        t0 = time.perf_counter()
        run_sweep(str(ROOT / "examples" / "paper.toml"), n_samples, str(pathlib.Path(tmp) / "map.zarr"),
                  scheduler=cluster.scheduler_address, engine="numba")
        wall = time.perf_counter() - t0
        done.set()
        t.join()
        return wall, peaks


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000_000)
    ap.add_argument("--efficiency-samples", type=int, default=4_000_000)
    a = ap.parse_args()
    rows = []
    for n, k in ((a.efficiency_samples, 1), (a.efficiency_samples, 2), (a.samples, 2)):
        wall, peaks = run(n, k)
        rows.append((n, k, wall, peaks))
        print(f"{n} samples, {k} worker(s): {wall:.1f} s, {n / wall:,.0f} samples/s, peak RSS per worker "
              f"{', '.join(f'{v / 2**20:.0f} MiB' for v in peaks.values())}", flush=True)
    r1 = rows[0][0] / rows[0][2]
    r2 = rows[1][0] / rows[1][2]
    print("\n| samples | workers | wall time (s) | samples/s | peak RSS per worker (MiB) |")
    print("|---:|---:|---:|---:|---|")
    for n, k, wall, peaks in rows:
        print(f"| {n:,} | {k} | {wall:.1f} | {n / wall:,.0f} | {', '.join(f'{v / 2**20:.0f}' for v in peaks.values())} |")
    print(f"\nparallel efficiency of 2 workers against 1 ({a.efficiency_samples:,} samples): {r2 / (2 * r1):.1%}")


if __name__ == "__main__":
    main()
