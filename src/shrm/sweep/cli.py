"""Sub-command ``shrm sweep CONFIG --samples N -o map.zarr`` (plugin of :mod:`shrm.cli`).

dask and zarr are imported by the handler only (through :func:`~.run.run_sweep`); a missing one
is one line naming ``pip install 'shrm[sweep]'`` and exit 2, like every bad input.  Ctrl-C
closes the cluster, keeps the chunks done, and exits with 130.
"""
import sys

from ..cliargs import int_range, positive_float, positive_int
from ..engine import ENGINES
from .run import CHUNK_DEFAULT, CHUNK_MAX, CLUSTER_MIN_SAMPLES, SAMPLES_MAX
from .sampling import METHODS

#: the largest --seed (numpy's SeedSequence takes any non-negative integer; 2^63 - 1 is plenty)
SEED_MAX = 2 ** 63 - 1
#: the most --workers of a local cluster
WORKERS_MAX = 4096
#: exit code of an interrupted sweep (128 + SIGINT)
EXIT_INTERRUPTED = 130


def add_subcommands(subparsers):
    p = subparsers.add_parser(
        "sweep", help="evaluate the arm at N sampled leg lengths on Dask into a Zarr store (docs/maps.md)")
    p.add_argument("config", help="TOML config file (its optional [sweep] table: leg_min, leg_max, method, seed)")
    p.add_argument("--samples", "-n", type=positive_int(SAMPLES_MAX), required=True, metavar="N",
                   help="number of samples (grid: k^(dof n), dof legs per module)")
    p.add_argument("-o", "--output", required=True, metavar="MAP.zarr", help="the store's directory (new unless --resume)")
    p.add_argument("--chunk", type=positive_int(CHUNK_MAX), default=CHUNK_DEFAULT, metavar="M",
                   help=f"samples per chunk and per task (default {CHUNK_DEFAULT}, at most {CHUNK_MAX})")
    p.add_argument("--workers", type=int_range(0, WORKERS_MAX), default=None, metavar="K",
                   help=f"run on a local cluster of K worker processes (0: in this process; default: in this "
                        f"process below {CLUSTER_MIN_SAMPLES:g} samples to compute, else a cluster of this "
                        "machine's cores; docs/maps.md)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="use this running Dask scheduler instead")
    p.add_argument("--resume", action="store_true",
                   help="continue the store: compute the chunks not done, and the done ones whose data are damaged")
    p.add_argument("--method", choices=METHODS, default=None, help="sampling method (default: config's, else uniform)")
    p.add_argument("--seed", type=int_range(0, SEED_MAX), default=None, help="seed (default: config's, else 0)")
    p.add_argument("--leg-min", type=positive_float(), default=None, metavar="M",
                   help="lower stroke limit of every leg (m; default: config's [sweep], else its strokes, "
                        "else each config leg - 20 %%)")
    p.add_argument("--leg-max", type=positive_float(), default=None, metavar="M",
                   help="upper stroke limit of every leg (m; default: config's [sweep], else its strokes, "
                        "else each config leg + 20 %%)")
    p.add_argument("--engine", choices=ENGINES, default=None, help="engine of every task (default auto)")
    p.set_defaults(func=cmd_sweep)


def _summary(report):
    status = ", ".join(f"{k} {v}" for k, v in report.status.items())
    damaged = (f" ({report.recomputed} of them done before but damaged: data missing or unreadable)"
               if report.recomputed else "")
    return (f"{report.path}: {report.n_samples} samples in {report.n_chunks} chunks "
            f"({report.computed} computed now{damaged}, {report.n_chunks - report.computed} done before); "
            f"engine {report.engine}, {report.workers}\n"
            f"status: {status}\n"
            f"wall time {report.wall_s:.1f} s")


def cmd_sweep(args):
    from ..progress import Progress

    bar = Progress("sweep")
    try:
        from .run import run_sweep

        report = run_sweep(args.config, args.samples, args.output,
                           chunk=args.chunk, workers=args.workers,
                           scheduler=args.scheduler, resume=args.resume, method=args.method, seed=args.seed,
                           leg_min=args.leg_min, leg_max=args.leg_max, engine=args.engine, progress=bar)
    except KeyboardInterrupt:
        bar.close()
        print(f"shrm: interrupted; the chunks done are kept in {args.output}: rerun with --resume to finish",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    bar.close()
    print(_summary(report))
    return 0
