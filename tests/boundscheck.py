"""Run a script with numba's bounds checks on (NUMBA_BOUNDSCHECK=1: every index checked,
IndexError otherwise) in a fresh process with its own compile cache, so every kernel it uses is
compiled afresh with the checks; the tests folder is on its path (conftest helpers).

The compile cache is one directory for every such run of a pytest process (made at the first,
removed at exit): it holds only code compiled with the checks, so a kernel that two scripts use
(the module kernels under the arm IK's solve) is compiled once, checked, and reused."""
import atexit
import os
import shutil
import subprocess
import sys
import tempfile

#: the compile cache of the checked runs of this process (made on first use)
_CACHE = []


def _cache_dir():
    if not _CACHE:
        _CACHE.append(tempfile.mkdtemp(prefix="shrm-boundscheck-cache-"))
        atexit.register(shutil.rmtree, _CACHE[0], True)
    return _CACHE[0]


def run_with_boundscheck(script, tmp_path, timeout):
    """Run ``script`` (Python source) so; assert it exits 0 and prints a line starting "ok"
    (``tmp_path``: the run's working directory)."""
    env = dict(os.environ, NUMBA_BOUNDSCHECK="1", NUMBA_CACHE_DIR=_cache_dir())
    tests_dir = os.path.dirname(os.path.abspath(__file__))
    env["PYTHONPATH"] = tests_dir + os.pathsep + env.get("PYTHONPATH", "")
    run = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=timeout,
                         cwd=str(tmp_path))
    assert run.returncode == 0, run.stderr[-3000:]
    assert run.stdout.startswith("ok"), run.stdout
