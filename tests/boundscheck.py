"""Run a script with numba's bounds checks on (NUMBA_BOUNDSCHECK=1: every index checked,
IndexError otherwise) in a fresh process with its own compile cache, so every kernel it uses is
compiled afresh with the checks; the tests folder is on its path (conftest helpers)."""
import os
import subprocess
import sys


def run_with_boundscheck(script, tmp_path, timeout):
    """Run ``script`` (Python source) so; assert it exits 0 and prints a line starting "ok"."""
    env = dict(os.environ, NUMBA_BOUNDSCHECK="1", NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    tests_dir = os.path.dirname(os.path.abspath(__file__))
    env["PYTHONPATH"] = tests_dir + os.pathsep + env.get("PYTHONPATH", "")
    run = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=timeout)
    assert run.returncode == 0, run.stderr[-3000:]
    assert run.stdout.startswith("ok"), run.stdout
