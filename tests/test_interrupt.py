"""Ctrl-C in every command: one line on stderr, exit code 130, no traceback (shrm._entry).

Each check runs ``python -m shrm`` (or the console entry's ``main``) in a subprocess of its own
process group and sends SIGINT the way a terminal does (to the group), at a moment chosen so
the command is surely still running: while a named module is being imported (an import hook
sends the signal), while the command computes (after its first output), while ``shrm view``
waits for Chromium (whose process must not outlive the command).
"""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from shrm._entry import EXIT_INTERRUPTED, INTERRUPTED
from test_api import PUBLIC

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "examples" / "paper.toml"
LIMITS = ROOT / "examples" / "paper_limits.toml"
#: how long a command may take to stop after SIGINT (s), on a loaded machine
STOP_S = 60.0

#: the child: SIGINT to itself when ``module`` starts being imported, then the console entry
HOOKED = """
import os, signal, sys
class Hook:
    def find_spec(self, name, path=None, target=None):
        if name == {module!r}:
            sys.meta_path.remove(self)
            os.kill(os.getpid(), signal.SIGINT)
        return None
sys.meta_path.insert(0, Hook())
from shrm._entry import main
raise SystemExit(main({argv!r}))
"""


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    return env


def _default_sigint():
    """In the child before it runs Python: SIGINT as at a terminal (a test run in the background
    inherits it ignored, and Python then keeps ignoring it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(cmd, **kw):
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True,
                            start_new_session=True, env=_env(), cwd=str(ROOT), preexec_fn=_default_sigint, **kw)


def _assert_interrupted(proc):
    out, err = proc.communicate(timeout=STOP_S)
    assert "Traceback" not in err, err
    assert proc.returncode == EXIT_INTERRUPTED, (proc.returncode, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("shrm: interrupted"), err  # sweep's adds where its store is
    if "--resume" not in lines[0]:
        assert lines[0] == INTERRUPTED
    return out


@pytest.mark.parametrize("module, argv", [
    ("shrm.cli", ["solve", str(PAPER)]),
    ("numpy", ["solve", str(PAPER)]),
    ("shrm.viz.cli", ["view", str(PAPER), "-o", "never.html"]),
    ("shrm.arm.solve", ["solve", str(PAPER)]),
    ("shrm.modules.ups_ps_rps._kernels", ["solve", str(PAPER)]),
    ("shrm.arm.path.path", ["path", str(LIMITS), "--line", "0.5", "0.5", "3.5", "--to", "0.6", "0.5", "3.4",
                            "--steps", "4"]),
    ("plotly", ["view", str(PAPER), "-o", "never.html"]),
], ids=["cli", "numpy", "viz-cli", "solve", "kernels", "path", "plotly"])
def test_ctrl_c_while_importing_is_one_line_and_exit_130(module, argv):
    proc = _start([sys.executable, "-c", HOOKED.format(module=module, argv=argv)])
    _assert_interrupted(proc)
    assert not (ROOT / "never.html").exists()


def _wait_for(proc, stream_has, timeout=STOP_S * 5):
    """Wait until the child's process has ``stream_has()`` true (or it ended)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout and proc.poll() is None:
        if stream_has():
            return True
        time.sleep(0.05)
    return False


def _children(pid):
    """Pids of the live processes whose parent is ``pid`` (Linux /proc)."""
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if int(fields[1]) == pid and fields[0] != "Z":
                out.append(int(d.name))
    return out


@pytest.mark.parametrize("argv", [
    ["path", str(LIMITS), "--circle", "0.5", "0.5", "3.5", "--radius", "0.05", "--steps", "100000"],
    ["sweep", str(LIMITS), "-n", "1000000", "--workers", "0", "-o", "{tmp}/m.zarr"],
], ids=["path", "sweep"])
def test_ctrl_c_while_computing_is_one_line_and_exit_130(argv, tmp_path):
    """SIGINT once the command is past its imports and into its work (a second after its handler
    started: the path's 100 001 IK solves and the sweep's million samples take minutes)."""
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    trace = tmp_path / "trace"
    # the child writes a mark when the command's handler starts (after every import of the CLI)
    code = (f"import pathlib\nimport shrm.arm.path.cli as p, shrm.sweep.cli as s\n"
            f"def mark(fn):\n    def run(args):\n        pathlib.Path({str(trace)!r}).write_text('run')\n"
            f"        return fn(args)\n    return run\np.cmd_path = mark(p.cmd_path)\ns.cmd_sweep = mark(s.cmd_sweep)\n"
            f"from shrm._entry import main\nraise SystemExit(main({argv!r}))\n")
    proc = _start([sys.executable, "-c", code])
    assert _wait_for(proc, trace.exists), proc.communicate()
    time.sleep(1.0)  # into the solve
    os.killpg(proc.pid, signal.SIGINT)
    _assert_interrupted(proc)


def test_ctrl_c_lost_in_a_ctypes_callback_still_stops_the_command():
    """Ctrl-C that lands in a ctypes callback (numba's LLVM object cache is told of each module
    it compiles that way) cannot propagate there: Python reported "Exception ignored on calling
    ctypes callback function" and the command went on (a sweep compiling its kernel ran on for
    minutes).  The entry sends it again, so it stops the command, with the one line."""
    code = ("import ctypes, time\nimport shrm.arm.path.cli as p\n"
            "def lost(args):\n"
            "    def cb():\n        raise KeyboardInterrupt\n"
            "    ctypes.CFUNCTYPE(None)(cb)()\n"
            "    t = time.monotonic()\n"
            "    while time.monotonic() - t < 30:\n        sum(range(1000))\n"
            "    return 0\n"
            "p.cmd_path = lost\n"
            f"from shrm._entry import main\nraise SystemExit(main({['path', str(LIMITS), '--line', '0', '0', '3.5', '--to', '0.1', '0', '3.5', '--steps', '3']!r}))\n")
    t0 = time.monotonic()
    proc = _start([sys.executable, "-c", code])
    _assert_interrupted(proc)
    assert time.monotonic() - t0 < 25  # (stopped by the interrupt, not by the end of the 30 s loop)


def test_ctrl_c_while_view_waits_for_chromium_stops_chromium_too(tmp_path):
    from shrm.viz import browser

    if browser.find_chromium() is None:
        pytest.fail("chromium is not installed: apt-get install -y chromium", pytrace=False)
    proc = _start([sys.executable, "-m", "shrm", "view", str(PAPER), "-o", str(tmp_path / "v.html"),
                   "--screenshot", str(tmp_path / "v.png")])
    found = []

    def chromium_runs():
        found[:] = [c for c in _children(proc.pid) if "chrom" in Path(f"/proc/{c}/cmdline").read_bytes().decode(
            errors="replace")]
        return bool(found)

    assert _wait_for(proc, chromium_runs), proc.communicate()
    os.killpg(proc.pid, signal.SIGINT)
    _assert_interrupted(proc)
    time.sleep(0.5)
    alive = [c for c in found if Path(f"/proc/{c}").exists() and "Z" not in
             (Path(f"/proc/{c}/stat").read_text().rsplit(")", 1)[1].split()[:1])]
    assert not alive, f"chromium still runs after the command stopped: {alive}"
    assert not (tmp_path / "v.png").exists()


def test_python_m_shrm_and_the_console_entry_are_the_same():
    import tomllib

    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts["shrm"] == "shrm._entry:main"
    assert "from ._entry import main" in (ROOT / "src" / "shrm" / "__main__.py").read_text()


def test_every_public_name_is_there_lazily():
    code = ("import sys, shrm\nheavy = [m for m in ('numpy', 'scipy', 'shrm.arm', 'numba') if m in sys.modules]\n"
            "assert not heavy, heavy\nfor name in shrm.__all__:\n    assert getattr(shrm, name) is not None, name\n"
            "from shrm import arm_ik, UpsPsRps, open_map\nassert shrm.arm_ik is arm_ik\n"
            "assert set(dir(shrm)) >= set(shrm.__all__)\n"
            "try:\n    shrm.not_a_name\nexcept AttributeError as e:\n    assert 'not_a_name' in str(e)\n"
            "else:\n    raise SystemExit('no AttributeError')\nprint(len(shrm.__all__))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(), timeout=300)
    assert r.returncode == 0, r.stderr
    assert int(r.stdout) == len(PUBLIC)  # the pinned list of public names (tests/test_api.py)
