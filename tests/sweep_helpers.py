"""Shared pieces of the sweep tests (tests/test_sweep_*.py): a config whose leg limits give
failing samples as well as good ones, the serial reference of a sweep (its chunks evaluated one
by one in this process, without the store), the comparison of a store with it, and Dask
services started as subprocesses (always stopped, killed when they do not stop)."""
import contextlib
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np

from conftest import EXAMPLES, ROOT

#: wide stroke limits (m) around the paper's legs: about 1 sample in 3 has no mode path
SWEEP_TABLE = '\n[sweep]\nleg_min = 0.7\nleg_max = 1.6\nmethod = "uniform"\nseed = 11\n'
#: the engine of the tests (no compilation in each worker process)
ENGINE = "numpy"
#: the fields of a map compared with the serial reference
FIELDS = ("legs", "poses", "status", "end_position", "end_rotation", "sigma_min", "cond", "k_trans_min",
          "k_rot_min", "deformation")
#: seconds a Dask service may take to start on two busy cores
START_TIMEOUT_S = 60.0


def write_config(tmp_path, name="arm.toml"):
    """The paper's config with SWEEP_TABLE, in tmp_path."""
    p = tmp_path / name
    p.write_text((EXAMPLES / "paper.toml").read_text() + SWEEP_TABLE)
    return p


def serial_reference(config_path, n_samples, chunk, engine=ENGINE, **overrides):
    """{field: array} of a sweep computed chunk by chunk in this process (no store, no Dask)."""
    from shrm import load_config
    from shrm.sweep import sweep_settings
    from shrm.sweep.sampling import n_chunks
    from shrm.sweep.task import SweepJob, compute_chunk

    cfg = load_config(config_path)
    job = SweepJob(cfg=cfg, settings=sweep_settings(cfg, **overrides), n_samples=n_samples, chunk_size=chunk,
                   engine=engine, path="")
    parts = [compute_chunk(job, c) for c in range(n_chunks(n_samples, chunk))]
    out = {"legs": np.concatenate([legs for legs, _ in parts])}
    for f in FIELDS[1:]:
        out[f] = np.concatenate([getattr(s, f) for _, s in parts])
    return out


def assert_same_as(store_path, ref):
    """Every field of the store at store_path equals ref bit for bit (NaN where ref has NaN)."""
    import zarr

    g = zarr.open_group(str(store_path), mode="r")
    assert (g["done"][:] == 1).all(), "not every chunk is done"
    for f in FIELDS:
        a = g[f][:]
        assert a.dtype == ref[f].dtype and a.shape == ref[f].shape, f
        assert np.array_equal(a.view(np.uint8), np.ascontiguousarray(ref[f]).view(np.uint8)), f"{f} differs"


def env():
    """The environment of a subprocess: this checkout's src first on the path."""
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src")] + ([e["PYTHONPATH"]] if e.get("PYTHONPATH") else []))
    return e


def shrm_cmd(*args):
    return [sys.executable, "-m", "shrm", *map(str, args)]


#: ``python -m shrm`` with Ctrl-C handled as in a terminal even when this test run ignores SIGINT
#: (a background job of a non-interactive shell does, and Python then keeps it ignored)
_INTERRUPTIBLE = ("import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
                  "from shrm.cli import main; sys.exit(main())")


def interruptible_shrm_cmd(*args):
    """shrm_cmd whose process takes SIGINT as a KeyboardInterrupt whatever this process inherited."""
    return [sys.executable, "-c", _INTERRUPTIBLE, *map(str, args)]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop(proc, sig=signal.SIGTERM, timeout=10.0):
    """Stop a subprocess: ``sig``, then SIGKILL when it is still alive after ``timeout`` s."""
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _wait_workers(address, n):
    from distributed import Client

    with Client(address, timeout=START_TIMEOUT_S, set_as_default=False) as c:
        c.wait_for_workers(n, timeout=START_TIMEOUT_S)


@contextlib.contextmanager
def dask_cluster(tmp_path, n_workers=2):
    """A ``dask scheduler`` and n ``dask worker`` processes (no nanny, 1 thread each) on
    localhost; yields (address, worker processes); every process is stopped on leaving."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = []
    try:
        log = open(tmp_path / "scheduler.log", "w")
        procs.append(subprocess.Popen([sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1",
                                       "--port", str(port), "--no-dashboard"], env=env(), stdout=log, stderr=log))
        workers = []
        for i in range(n_workers):
            wlog = open(tmp_path / f"worker{i}.log", "w")
            w = subprocess.Popen([sys.executable, "-m", "dask", "worker", address, "--nthreads", "1",
                                  "--no-nanny", "--no-dashboard", "--name", f"w{i}"],
                                 env=env(), stdout=wlog, stderr=wlog)
            procs.append(w)
            workers.append(w)
        _wait_workers(address, n_workers)
        yield address, workers
    finally:
        for p in reversed(procs):
            stop(p)


def wait_for(predicate, timeout, what):
    """Poll predicate() every 20 ms until it is true, or fail after timeout s."""
    t0 = time.monotonic()
    while not predicate():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(0.02)


def chunks_done(store_path):
    """The number of done flags set in a store (0 while it does not exist yet)."""
    import zarr

    try:
        return int(zarr.open_group(str(store_path), mode="r")["done"][:].sum())
    except Exception:  # not created yet, or its metadata being written
        return 0
