"""Progress bars: drawn on a terminal (stderr), silent when not a TTY or under --json."""
import io
import os
import pty
import subprocess
import sys

from shrm.progress import Progress


class _TTY(io.StringIO):
    def isatty(self):
        return True


def test_bar_only_on_a_tty():
    tty, pipe = _TTY(), io.StringIO()
    for stream in (tty, pipe):
        bar = Progress("work", stream=stream)
        for k in range(1, 4):
            bar.update(k, 3)
        bar.close()
    assert "work [" in tty.getvalue() and "3/3" in tty.getvalue()
    assert pipe.getvalue() == ""
    off = _TTY()
    bar = Progress("work", enabled=False, stream=off)
    bar.update(3, 3)
    bar.close()
    assert off.getvalue() == ""


def _big_config(tmp_path, n=60):
    mods = "".join("[[modules]]\nL = 1.0\nl = 0.8\nlegs = [1.1, 1.2, 1.25]\n" for _ in range(n))
    f = tmp_path / "big.toml"
    f.write_text(mods)
    return f


def test_solve_shows_bar_on_a_terminal_and_not_under_json(tmp_path):
    f = _big_config(tmp_path)
    # stderr on a pseudo-terminal: the bar is drawn
    master, slave = pty.openpty()
    p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(f)], stdout=subprocess.DEVNULL,
                       stderr=slave, timeout=300)
    os.close(slave)
    chunks = []
    try:
        while True:
            data = os.read(master, 65536)
            if not data:
                break
            chunks.append(data)
    except OSError:
        pass
    os.close(master)
    assert p.returncode == 0
    assert b"solve [" in b"".join(chunks)
    # --json on a terminal, and a pipe without --json: silent
    master, slave = pty.openpty()
    p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(f), "--json"], stdout=subprocess.DEVNULL,
                       stderr=slave, timeout=300)
    os.close(slave)
    os.set_blocking(master, False)
    try:
        data = os.read(master, 65536)
    except (BlockingIOError, OSError):
        data = b""
    os.close(master)
    assert p.returncode == 0 and b"solve [" not in data
    p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(f)], capture_output=True, timeout=300)
    assert p.returncode == 0 and p.stderr == b""
