"""Sweeps on real Dask clusters give the serial evaluation bit for bit: a LocalCluster of two
worker processes; ``shrm sweep --scheduler`` on a ``dask scheduler`` and two ``dask worker``
processes; the same with a worker killed (SIGKILL) mid-sweep; and a sweep interrupted with
Ctrl-C (SIGINT) then finished with ``--resume``.  Every process a test starts is stopped by it."""
import os
import signal
import subprocess

import numpy as np
import pytest

pytest.importorskip("zarr", reason="zarr (extra 'sweep') not installed")
pytest.importorskip("distributed", reason="dask.distributed (extra 'sweep') not installed")
psutil = pytest.importorskip("psutil")

from shrm.sweep import run_sweep  # noqa: E402
from sweep_helpers import (ENGINE, assert_same_as, chunks_done, dask_cluster, env, interruptible_shrm_cmd,  # noqa: E402
                           serial_reference, shrm_cmd, stop, wait_for, write_config)

#: a small sweep, and a longer one to kill a worker of or interrupt mid-way: 200 chunks of 3
#: samples, so that it cannot end between its first chunks and the kill or interrupt (with 40
#: chunks of 15 a sweep once finished first)
N, M = 300, 50
N_INT, M_INT = 600, 3
#: seconds a sweep of these sizes may take on two busy cores
RUN_TIMEOUT_S = 120.0


@pytest.fixture(scope="module")
def config(tmp_path_factory):
    cfg = write_config(tmp_path_factory.mktemp("dask"))
    return cfg, serial_reference(cfg, N, M)


@pytest.fixture(scope="module")
def interrupt_reference(config):
    return serial_reference(config[0], N_INT, M_INT)


def _children(pid=None):
    """The processes below this one (or pid), without multiprocessing's resource tracker (it
    lives as long as its parent, by design)."""
    out = []
    for p in psutil.Process(pid).children(recursive=True):
        try:
            if "resource_tracker" not in " ".join(p.cmdline()):
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


def _alive(procs):
    out = []
    for p in procs:
        try:
            if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


def test_local_cluster_of_two_processes_equals_serial_and_is_closed(config, tmp_path):
    cfg, ref = config
    before = {p.pid for p in _children()}
    report = run_sweep(cfg, N, tmp_path / "m.zarr", chunk=M, workers=2, engine=ENGINE)
    assert report.workers == "LocalCluster of 2" and report.computed == 6
    assert_same_as(tmp_path / "m.zarr", ref)
    left = [p for p in _children() if p.pid not in before]
    try:
        wait_for(lambda: not _alive(left), 10, f"the cluster's processes {left} to end")
    finally:
        for p in _alive(left):
            p.kill()


def test_the_compiled_route_on_two_worker_processes_equals_serial(config, tmp_path):
    """The tables of working modes are built in each worker process: the maps still equal the
    serial ones bit for bit (the compiled route, numba caches loaded by the workers)."""
    pytest.importorskip("numba", reason="numba (extra 'fast') not installed")
    cfg = config[0]
    ref = serial_reference(cfg, N, M, engine="numba")
    report = run_sweep(cfg, N, tmp_path / "m.zarr", chunk=M, workers=2, engine="numba")
    assert report.engine == "numba" and report.computed == 6
    assert_same_as(tmp_path / "m.zarr", ref)


def test_cli_on_an_existing_scheduler_equals_serial(config, tmp_path):
    cfg, ref = config
    out = tmp_path / "m.zarr"
    with dask_cluster(tmp_path) as (address, _):
        p = subprocess.run(shrm_cmd("sweep", cfg, "--samples", N, "-o", out, "--chunk", M, "--scheduler", address,
                                    "--engine", ENGINE), env=env(), capture_output=True, text=True,
                           timeout=RUN_TIMEOUT_S)
    assert p.returncode == 0, p.stderr
    assert f"{N} samples in 6 chunks (6 computed now" in p.stdout and address in p.stdout
    assert p.stderr == ""
    assert_same_as(out, ref)


def test_a_worker_killed_mid_sweep_costs_only_its_chunks(config, interrupt_reference, tmp_path):
    cfg, ref = config[0], interrupt_reference
    out = tmp_path / "m.zarr"
    total = -(-N_INT // M_INT)
    with dask_cluster(tmp_path) as (address, workers):
        sweep = subprocess.Popen(shrm_cmd("sweep", cfg, "-n", N_INT, "-o", out, "--chunk", M_INT,
                                          "--scheduler", address, "--engine", ENGINE),
                                 env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            wait_for(lambda: chunks_done(out) >= 1 or sweep.poll() is not None, RUN_TIMEOUT_S, "a chunk done")
            workers[0].send_signal(signal.SIGKILL)
            at_kill = chunks_done(out)
            stdout, stderr = sweep.communicate(timeout=RUN_TIMEOUT_S)
        finally:
            stop(sweep, signal.SIGKILL)
        assert workers[0].wait(10) == -signal.SIGKILL and workers[1].poll() is None
    assert sweep.returncode == 0, stderr
    assert 1 <= at_kill < total, "the worker was not killed mid-sweep"
    assert f"({total} computed now" in stdout
    assert_same_as(out, ref)


def test_an_interrupted_sweep_is_finished_by_resume(config, interrupt_reference, tmp_path):
    cfg, ref = config[0], interrupt_reference
    out = tmp_path / "m.zarr"
    total = -(-N_INT // M_INT)
    args = ("sweep", cfg, "-n", N_INT, "-o", out, "--chunk", M_INT, "--engine", ENGINE)
    sweep = subprocess.Popen(interruptible_shrm_cmd(*args, "--workers", 2), env=env(), stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, start_new_session=True)
    cluster = []
    try:
        wait_for(lambda: chunks_done(out) >= 2 or sweep.poll() is not None, RUN_TIMEOUT_S, "two chunks done")
        cluster = _children(sweep.pid)
        os.killpg(sweep.pid, signal.SIGINT)  # the whole group, workers too, as a terminal's Ctrl-C
        stdout, stderr = sweep.communicate(timeout=RUN_TIMEOUT_S)
        wait_for(lambda: not _alive(cluster), 30, "the cluster's processes to end")
    finally:
        stop(sweep, signal.SIGKILL)
        for p in _alive(cluster):
            p.kill()
    assert sweep.returncode == 130, stderr
    assert stderr.count("\n") == 1 and stderr.startswith("shrm: interrupted") and "--resume" in stderr, stderr
    assert len(cluster) >= 2, "no worker processes seen"
    done = chunks_done(out)
    assert 2 <= done < total, "not interrupted mid-sweep"
    p = subprocess.run(shrm_cmd(*args, "--resume", "--workers", 0), env=env(), capture_output=True, text=True,
                       timeout=RUN_TIMEOUT_S)
    assert p.returncode == 0, p.stderr
    assert f"({total - done} computed now, {done} done before)" in p.stdout
    assert_same_as(out, ref)
    assert np.isnan(ref["cond"]).any()  # failing samples are compared too
