"""Every module of the core, the arm IK and the 2-UPS/PS+RPS type's folder imports first, in a
fresh process (no circular import: ``python -c "import shrm.arm.working_mode"`` used to fail
because the type's module.py imported arm.working_mode at its top)."""
import os
import pathlib
import subprocess
import sys

import pytest

SRC = pathlib.Path(__file__).resolve().parents[1] / "src"
FOLDERS = ("arm/ik", "modules", "modules/ups_ps_rps", "numerics")
FILES = ("arm/working_mode.py", "arm/branch.py", "engine.py", "argcheck.py", "warmup.py", "_numba_cache.py")


def _modules():
    """The dotted names of the modules above (not the compiled kernels: they need numba)."""
    paths = [p for f in FOLDERS for p in sorted((SRC / "shrm" / f).glob("*.py"))]
    paths += [SRC / "shrm" / f for f in FILES]
    out = []
    for p in paths:
        parts = p.relative_to(SRC).with_suffix("").parts
        out.append(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return sorted(set(out))


@pytest.mark.parametrize("name", _modules())
def test_each_module_imports_first_in_a_fresh_process(name):
    env = dict(os.environ, PYTHONPATH=str(SRC) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-c", f"import {name}"], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr.strip().splitlines()[-1:]
