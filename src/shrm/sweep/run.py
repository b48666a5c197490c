"""A sweep on Dask: one task per chunk (:func:`~.task.run_chunk`), on a ``LocalCluster`` of
worker processes (one thread each) or on an existing cluster (``scheduler="tcp://HOST:PORT"``).

Fault semantics (docs/maps.md): a task is pure and writes whole chunks, its ``done`` flag
last, so a killed worker costs only the chunks it was running (Dask reschedules them on the
other workers), and an interrupted sweep is continued with ``resume=True``, which computes
exactly the chunks not done.  The client and a cluster it started are closed at the end, on
an error and on Ctrl-C.

dask and zarr are imported inside the functions; without them a MissingExtraError names the
``sweep`` extra.
"""
import contextlib
import hashlib
import json
import logging
import os
import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..engine import resolve
from ..errors import MissingExtraError, ShrmError
from ..modules import module_type
from .sampling import check_method, n_chunks
from .settings import sweep_settings
from .store import check_output, chunks_to_do, clear_done, create_store, status_counts
from .task import SweepJob, run_chunk

#: seconds to wait for an existing Dask scheduler before giving up
CONNECT_TIMEOUT_S = 5.0
#: the form of a scheduler's address: [tcp:// or tls://]HOST:PORT (HOST a name, IPv4 or [IPv6])
SCHEDULER_ADDRESS = re.compile(r"(?:(?:tcp|tls)://)?(?:[\w.\-]+|\[[0-9a-fA-F:.]+\]):\d{1,5}")
#: samples per chunk when none is given
CHUNK_DEFAULT = 100_000
#: the most samples of one chunk: a task holds its chunk's evaluation in memory (a few kB per
#: sample with its temporaries), so 2^20 samples are about a few GB
CHUNK_MAX = 2 ** 20
#: the most chunks of one sweep (each a task, a ``done`` flag file, a file per array)
CHUNKS_MAX = 2 ** 20
#: the most samples of one sweep (CHUNK_MAX x CHUNKS_MAX, about 1.1e12)
SAMPLES_MAX = CHUNK_MAX * CHUNKS_MAX
#: below this many samples to compute, a sweep without --workers runs in this process: a
#: LocalCluster costs its start (processes, imports, the kernels and tables loaded in each
#: worker) and pays off only above it (measured, docs/maps.md "In process or on a cluster")
CLUSTER_MIN_SAMPLES = 2_000_000


@dataclass(frozen=True)
class SweepReport:
    """What a sweep did.

    path : str            the store
    n_samples : int       N
    n_chunks : int        chunks of the store
    computed : int        chunks computed by this run (the others were done before: resume)
    status : dict         {status name: samples} over the whole store
    wall_s : float        wall time of this run (s)
    engine : str          the engine of every chunk
    workers : str         where it ran ("in process", "LocalCluster of K", or the scheduler)
    recomputed : int      chunks among ``computed`` whose done flag was set but whose data were
                          missing or unreadable (resume; docs/maps.md "Damaged stores")
    """

    path: str
    n_samples: int
    n_chunks: int
    computed: int
    status: dict
    wall_s: float
    engine: str
    workers: str
    recomputed: int = 0


def _distributed():
    try:
        import distributed
    except ImportError:
        raise MissingExtraError("dask.distributed", "sweep") from None
    return distributed


def default_workers():
    """The cores this process may use (the default number of LocalCluster workers).

    Returns
    -------
    int
        ``len(os.sched_getaffinity(0))`` where known, else ``os.cpu_count()``.
    """
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@contextlib.contextmanager
def _quiet_children():
    """stdout and stderr on /dev/null while the worker processes are started, so that they
    inherit it: a Ctrl-C (sent to the whole process group) or a dying worker prints nothing of
    theirs; this process's own streams are restored on leaving."""
    saved = []
    try:
        with open(os.devnull, "wb") as null:
            for fd in (1, 2):
                saved.append((fd, os.dup(fd)))
                os.dup2(null.fileno(), fd)
        yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)


@contextlib.contextmanager
def _client(workers, scheduler):
    """A dask.distributed Client (and the LocalCluster it owns), closed on leaving."""
    distributed = _distributed()
    cluster = None
    if scheduler is not None and not SCHEDULER_ADDRESS.fullmatch(scheduler):
        raise ShrmError(f"--scheduler: expected an address tcp://HOST:PORT, got {scheduler!r}")
    try:
        if scheduler is not None:
            try:
                client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
            except (OSError, TimeoutError, ValueError) as e:
                raise ShrmError(f"cannot reach the Dask scheduler {scheduler} within {CONNECT_TIMEOUT_S:g} s: "
                                f"{' '.join(str(e).split())[:160]}") from None
        else:
            with _quiet_children():
                cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                   dashboard_address=None, silence_logs=logging.CRITICAL)
            client = distributed.Client(cluster, set_as_default=False)
        try:
            yield client
        finally:
            client.close()
    except KeyboardInterrupt:
        # (the cluster's shutdown after Ctrl-C logs cancelled tasks at ERROR: the one line the
        # CLI prints is the whole story)
        logging.disable(logging.CRITICAL)
        raise
    finally:
        if cluster is not None:
            cluster.close()


def _token(attrs, path):
    return hashlib.sha1(json.dumps([attrs, str(path)], sort_keys=True).encode()).hexdigest()[:12]


def _run_on(client, job, todo, progress, token):
    """Run the chunks ``todo`` on ``client`` (or in this process when None), reporting each."""
    if client is None:
        for i, c in enumerate(todo, 1):
            run_chunk(job, int(c))
            progress(i, len(todo))
        return
    distributed = _distributed()
    keys = [f"shrm-sweep-{token}-chunk-{c}" for c in todo]
    futures = client.map(run_chunk, [job] * len(todo), [int(c) for c in todo], key=keys, pure=False)
    try:
        for i, fut in enumerate(distributed.as_completed(futures, loop=client.loop), 1):
            try:
                fut.result()
            except ModuleNotFoundError as e:
                if not str(e.name).startswith("shrm"):
                    raise
                raise ShrmError(f"the Dask workers cannot import shrm ({e}); install shrm where they run") from None
            progress(i, len(todo))
    finally:
        client.cancel(futures)


def _config(config):
    """(ArmConfig, its TOML text or "") of a path or an ArmConfig."""
    from ..io.config import ArmConfig, load_config

    if isinstance(config, ArmConfig):
        return config, ""
    cfg = load_config(config)
    with open(config, "rb") as f:
        return cfg, f.read().decode("utf-8-sig")


def _canonical(cfg):
    """The config as a store keeps it (part of its identity): the parsed config without its
    [sweep] table, a module's ``stroke`` and ``rate_max`` only where given (so a store made
    before those keys existed resumes)."""
    out = {k: v for k, v in cfg.as_dict().items() if k != "sweep"}
    out["modules"] = [{k: v for k, v in m.items() if not (k in ("stroke", "rate_max") and v is None)}
                      for m in out["modules"]]
    return out


def _attrs(cfg, text, settings, n_samples, chunk, engine):
    """The store's attributes (JSON values); :data:`~.store.IDENTITY` among them."""
    from .. import __version__

    canonical = _canonical(cfg)
    return {
        "config": json.dumps(canonical, sort_keys=True), "config_text": text,
        "n_samples": n_samples, "chunk_size": chunk, "method": settings.method, "seed": settings.seed,
        "leg_min": _json_legs(settings.leg_min), "leg_max": _json_legs(settings.leg_max), "engine": engine,
        "n_modules": cfg.n, "wrench": list(cfg.wrench), "shrm_version": __version__,
        "working_mode": _working_mode_route(engine),
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "units": {"leg_min": "m", "leg_max": "m", "wrench": "N, N, N, N m, N m, N m (at o_n in m_10)"},
    }


def _json_legs(a):
    """Leg limits (n, dof) (m) as JSON lists, null for NaN (the padding of an arm mixing dofs)."""
    return [[None if np.isnan(v) else v for v in row] for row in a.tolist()]


def _working_mode_route(engine):
    """How the sweep finds the working modes (docs/maps.md "How it is fast"), for the store."""
    from ..tolerances import SWEEP_TABLE_MAX_JUMP, SWEEP_TABLE_NODES, SWEEP_TABLE_SIGMA_MIN

    if engine != "numba":
        return {"route": "continuation from home"}
    return {"route": "table over the sweep box, else continuation from home", "table_nodes": SWEEP_TABLE_NODES,
            "table_sigma_min": SWEEP_TABLE_SIGMA_MIN, "table_max_jump": SWEEP_TABLE_MAX_JUMP}


def _check_counts(n_samples, chunk, workers):
    for name, v in (("samples", n_samples), ("chunk", chunk)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v <= 0:
            raise ShrmError(f"sweep: {name} must be a positive integer, got {v!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 0):
        raise ShrmError(f"sweep: workers must be a non-negative integer, got {workers!r}")
    if n_samples > SAMPLES_MAX:
        raise ShrmError(f"sweep: at most {SAMPLES_MAX} samples (2^40), got {n_samples}")
    if chunk > CHUNK_MAX:
        raise ShrmError(f"sweep: at most {CHUNK_MAX} samples per chunk (2^20: a task holds its chunk in memory), "
                        f"got {chunk}")
    if n_chunks(n_samples, chunk) > CHUNKS_MAX:
        raise ShrmError(f"sweep: {n_samples} samples in chunks of {chunk} are {n_chunks(n_samples, chunk)} chunks, "
                        f"more than {CHUNKS_MAX} (2^20): use a larger chunk")


def _where(n_todo, workers, scheduler):
    """(workers of the LocalCluster, 0 in this process) and the report's words for it."""
    if scheduler is not None:
        return workers, scheduler
    if workers is None:
        workers = default_workers() if n_todo >= CLUSTER_MIN_SAMPLES else 0
        workers = 0 if workers == 1 else workers
    return workers, "in process" if workers == 0 else f"LocalCluster of {workers}"


def _plan(out, resume, attrs, n_samples, chunk):
    """(resuming, chunks to compute, damaged chunks among them) of a sweep into ``out``."""
    resuming = check_output(out, resume)
    if not resuming:
        return False, np.arange(n_chunks(n_samples, chunk)), np.zeros(0, np.int64)
    todo, damaged = chunks_to_do(out, attrs)
    return True, todo, damaged


def run_sweep(config, n_samples, out, *, chunk=CHUNK_DEFAULT, workers=None, scheduler=None, resume=False,
              method=None, seed=None, leg_min=None, leg_max=None, engine=None, progress=None):
    """Evaluate an arm at N sampled leg lengths, chunk by chunk on Dask, into a Zarr store.

    Parameters
    ----------
    config : path or ArmConfig
        The TOML config (its text is kept in the store) or a parsed config.
    n_samples : int
        N (> 0; ``grid``: k^(3n)).
    out : path
        The store's directory; must not exist unless ``resume``.
    chunk : int
        M, samples per chunk and per task (> 0).
    workers : int, optional
        Worker processes of a LocalCluster; 0 runs the chunks one after another in this process,
        without Dask.  Default: in this process below :data:`CLUSTER_MIN_SAMPLES` samples to
        compute (or on one core), else a LocalCluster of this machine's cores.  Ignored with
        ``scheduler``.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://HOST:PORT``), reached within
        :data:`CONNECT_TIMEOUT_S`; its workers must import shrm and see ``out``.
    resume : bool
        Continue the store at ``out`` (made by the same sweep): compute the chunks not done and
        the done ones whose data are missing or unreadable (``recomputed`` in the report).
    method : {None, "uniform", "sobol", "grid"}
        Sampling method (default: the config's [sweep] method, else uniform).
    seed : int, optional
        Seed (default: the config's, else 0).
    leg_min, leg_max : float or array-like, shape (n,) or (n, dof), optional
        Stroke limits (m) (default: the config's, else the config legs -/+ 20 %).
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`, resolved here; every task uses it.
    progress : callable, optional
        ``progress(done, total)`` after each chunk of this run.

    Returns
    -------
    SweepReport
        The store, its chunks, those computed now, the status counts and the wall time (s).
        A sweep refused while it runs (a ShrmError: a material that overflows ...) removes the
        store it made; an interrupted one (Ctrl-C) keeps its chunks done for ``resume``.
    """
    t0 = time.monotonic()
    _check_counts(n_samples, chunk, workers)
    n_samples, chunk = int(n_samples), int(chunk)
    cfg, text = _config(config)
    settings = sweep_settings(cfg, leg_min=leg_min, leg_max=leg_max, method=method, seed=seed)
    check_method(settings.method, n_samples, int((~np.isnan(settings.leg_min)).sum()))  # (its real legs)
    eng = resolve(engine)
    attrs = _attrs(cfg, text, settings, n_samples, chunk, eng)
    resuming, todo, damaged = _plan(out, resume, attrs, n_samples, chunk)
    workers, where = _where(len(todo) * chunk, workers, scheduler)
    job = SweepJob(cfg=cfg, settings=settings, n_samples=n_samples, chunk_size=chunk, engine=eng,
                   path=str(Path(out).absolute()))
    local = scheduler is None and workers == 0
    created = False
    try:
        with contextlib.nullcontext() if local or not len(todo) else _client(workers, scheduler) as client:
            if not resuming:
                create_store(out, attrs, cfg.n, [module_type(m.type) for m in cfg.modules])
                created = True
            clear_done(out, damaged)
            _run_on(client, job, todo, progress or (lambda done, total: None), _token(attrs, job.path))
    except (ShrmError, MissingExtraError):  # a refused sweep leaves no store of its own behind
        if created:
            shutil.rmtree(out, ignore_errors=True)
        raise
    return SweepReport(path=str(out), n_samples=n_samples, n_chunks=n_chunks(n_samples, chunk),
                       computed=len(todo), status=status_counts(out), wall_s=time.monotonic() - t0,
                       engine=eng, workers=where, recomputed=len(damaged))


__all__ = ["run_sweep", "SweepReport", "CONNECT_TIMEOUT_S", "CHUNK_DEFAULT", "CHUNK_MAX", "CHUNKS_MAX", "SAMPLES_MAX",
           "CLUSTER_MIN_SAMPLES"]
