"""``shrm warmup`` (the default: the paper's type) compiles the redundancy kernels (``shrm ik
--scene``, with and without objectives) and the follow-the-leader kernels (``shrm follow``): after
it, neither command prints the compile notice (each runs in a fresh process, as in
tests/test_warmup.py)."""
import os
import subprocess
import sys

import numpy as np
import pytest

from shrm._numba_cache import COMPILE_NOTICE

from conftest import EXAMPLES, ROOT

pytest.importorskip("numba")

LIMITS = str(EXAMPLES / "paper_limits.toml")
CELL = str(EXAMPLES / "scenes" / "cell.toml")
#: m, the centre chain of paper_limits.toml's arm at its legs (shrm follow's first insertion on it)
CHAIN = 4.38


def _run(*argv):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "shrm", *argv], capture_output=True, text=True, timeout=1800,
                          env=env, cwd=str(ROOT))


@pytest.fixture(scope="module")
def warmed(tmp_path_factory):
    """The default warm-up run, and a tip path for paper_limits.toml's arm: up the z axis, then
    an arc of radius 8 m in the x-z plane."""
    r = _run("warmup")
    assert r.returncode == 0, r.stderr
    th = np.linspace(0, 0.5 * CHAIN / 8.0, 20)
    pts = np.vstack([[[0, 0, z] for z in np.linspace(0.1, 0.6 * CHAIN, 6)[:-1]],
                     np.stack([8.0 * (1 - np.cos(th)), 0 * th, 0.6 * CHAIN + 8.0 * np.sin(th)], 1)])
    csv = tmp_path_factory.mktemp("tip") / "tip.csv"
    csv.write_text("x,y,z\n" + "\n".join(",".join(f"{v:.17g}" for v in p) for p in pts) + "\n")
    return str(csv)


COMMANDS = [
    ["ik", LIMITS, "--target", "0.5", "0.5", "3.5", "--scene", CELL],
    ["ik", LIMITS, "--target", "0.5", "0.5", "3.5", "--rpy", "0", "10", "0", "--scene", CELL, "--objective", "strokes"],
    ["follow", LIMITS, "--path", "{csv}", "--steps", "3", "--scene", CELL],
]


@pytest.mark.parametrize("argv", COMMANDS, ids=["ik-scene", "ik-scene-pose-strokes", "follow-scene"])
def test_after_the_default_warmup_redundancy_and_follow_compile_nothing(warmed, argv):
    r = _run(*[a.replace("{csv}", warmed) for a in argv])
    assert r.returncode in (0, 1), r.stderr
    assert COMPILE_NOTICE not in r.stderr, f"shrm {' '.join(argv[:1])} compiled after shrm warmup"
    if argv[0] == "follow":
        assert "status: " in r.stdout
