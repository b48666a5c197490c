"""``shrm sweep``: a run prints its summary; every bad input is one line on stderr and exit 2
(no traceback), before anything is written."""
import subprocess

import pytest

pytest.importorskip("zarr", reason="zarr (extra 'sweep') not installed")

from sweep_helpers import ENGINE, env, free_port, shrm_cmd, write_config  # noqa: E402


def _run(*args, timeout=120):
    return subprocess.run(shrm_cmd("sweep", *args), env=env(), capture_output=True, text=True, timeout=timeout)


def _one_line_error(p, match):
    assert p.returncode == 2, (p.stdout, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("shrm: error: "), p.stderr
    assert match in lines[0], lines[0]
    assert "Traceback" not in p.stderr and p.stdout == ""


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """A config and a finished store of it (in this process: --workers 0)."""
    tmp = tmp_path_factory.mktemp("cli")
    cfg = write_config(tmp)
    out = tmp / "map.zarr"
    p = _run(cfg, "--samples", 40, "-o", out, "--chunk", 16, "--workers", 0, "--engine", ENGINE)
    assert p.returncode == 0, p.stderr
    return tmp, cfg, out, p


def test_a_sweep_prints_its_summary(made):
    _, _, out, p = made
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[0] == f"{out}: 40 samples in 3 chunks (3 computed now, 0 done before); " \
                                       f"engine {ENGINE}, in process"
    assert p.stdout.splitlines()[1].startswith("status: ") and "wall time" in p.stdout
    assert p.stderr == ""  # no progress bar off a terminal


@pytest.mark.parametrize("args,match", [
    (["--samples", 0], "argument --samples/-n: must be a positive integer, got 0"),
    (["--samples", -5], "must be a positive integer, got -5"),
    (["--samples", "many"], "expected an integer, got 'many'"),
    (["--samples", 10, "--chunk", 0], "argument --chunk: must be a positive integer, got 0"),
    (["--samples", 10, "--workers", -1], "argument --workers: must be between 0 and"),
    (["--samples", 10, "--method", "halton"], "argument --method: invalid choice: 'halton'"),
    (["--samples", 10, "--leg-min", 1.5, "--leg-max", 1.2], "leg_min must be below leg_max"),
    (["--samples", 10, "--method", "grid"], "needs N = k^12 samples"),
    (["--samples", 10, "--scheduler", "http://host:1"], "--scheduler: expected an address tcp://HOST:PORT"),
])
def test_bad_numbers_are_one_line_and_exit_2(made, args, match):
    tmp, cfg, _, _ = made
    p = _run(cfg, "-o", tmp / "new.zarr", *args)
    _one_line_error(p, match)
    assert not (tmp / "new.zarr").exists()


def test_an_existing_store_needs_resume_and_the_same_sweep(made):
    _, cfg, out, _ = made
    _one_line_error(_run(cfg, "-n", 40, "-o", out, "--chunk", 16, "--workers", 0, "--engine", ENGINE),
                    "already exists (use --resume")
    _one_line_error(_run(cfg, "-n", 40, "-o", out, "--chunk", 16, "--workers", 0, "--engine", ENGINE,
                         "--resume", "--seed", 3), "made with another seed (11, now 3)")
    p = _run(cfg, "-n", 40, "-o", out, "--chunk", 16, "--workers", 0, "--engine", ENGINE, "--resume")
    assert p.returncode == 0 and "(0 computed now, 3 done before)" in p.stdout, p.stderr


def test_an_unwritable_output_path(made):
    tmp, cfg, _, _ = made
    _one_line_error(_run(cfg, "-n", 10, "-o", tmp / "no" / "such" / "m.zarr"), "does not exist")
    (tmp / "file").write_text("")
    _one_line_error(_run(cfg, "-n", 10, "-o", tmp / "file" / "m.zarr"), "is not a directory")
    _one_line_error(_run(cfg, "-n", 10, "-o", tmp / "file", "--resume"), "not a shrm map")


def test_an_unreachable_scheduler(made):
    tmp, cfg, _, _ = made
    address = f"tcp://127.0.0.1:{free_port()}"  # nothing listens there
    p = _run(cfg, "-n", 10, "-o", tmp / "u.zarr", "--scheduler", address, timeout=60)
    _one_line_error(p, f"cannot reach the Dask scheduler {address} within 5 s")
    assert not (tmp / "u.zarr").exists()


def test_a_bad_config_is_one_line(made):
    tmp, _, _, _ = made
    bad = tmp / "bad.toml"
    bad.write_text('[[modules]]\nL = 1.0\nl = 0.8\nlegs = [1.0, 1.1, 1.2]\n[sweep]\nmethod = "halton"\n')
    _one_line_error(_run(bad, "-n", 10, "-o", tmp / "b.zarr"), "sweep.method: unknown method 'halton'")


def test_the_seed_range_is_inclusive(made):
    """--seed takes 0 .. 2**63 - 1 (SEED_MAX, inclusive); 2**63 is one line, exit 2."""
    tmp, cfg, _, _ = made
    p = _run(cfg, "-o", tmp / "seed-max.zarr", "--samples", 3, "--workers", 0, "--engine", ENGINE,
             "--seed", 2 ** 63 - 1)
    assert p.returncode == 0, p.stderr
    p = _run(cfg, "-o", tmp / "seed-over.zarr", "--samples", 3, "--seed", 2 ** 63)
    _one_line_error(p, "argument --seed: must be between 0 and 9223372036854775807, got 9223372036854775808")
    assert not (tmp / "seed-over.zarr").exists()
