"""Headless Chromium: a screenshot and the final DOM of a local HTML file (the viewer).

Chromium is not a Python package: on Debian ``apt-get install chromium`` (``/usr/bin/chromium``).
WebGL runs on the CPU through SwiftShader (``--enable-unsafe-swiftshader``); no network is used
(``--disable-background-networking``) and every run gets a fresh, temporary profile.
"""
import os
import shutil
import signal
import subprocess
import tempfile
from pathlib import Path

from ..errors import ShrmError

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium():
    """Path of a Chromium executable on PATH, or None."""
    for name in CANDIDATES:
        p = shutil.which(name)
        if p:
            return p
    return None


def _require_chromium(browser=None):
    exe = browser or find_chromium()
    if not exe:
        raise ShrmError("chromium not found on PATH (looked for " + ", ".join(CANDIDATES) +
                        "); install it, e.g. on Debian: apt-get install chromium")
    return exe


def chromium_flags(user_data_dir):
    """The flags of every run: headless, no sandbox or GPU, SwiftShader WebGL, fresh profile."""
    return ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
            "--disable-background-networking", "--no-first-run", "--hide-scrollbars",
            "--mute-audio", f"--user-data-dir={user_data_dir}"]


def _kill(proc):
    """Kill the browser's process group and reap it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:  # already gone
        pass
    proc.communicate()


def run_chromium(html_path, extra, *, fragment="", browser=None, timeout=90.0):
    """Run headless Chromium on ``html_path`` (a local file, ``#fragment`` appended to its URL)
    with ``extra`` flags.

    Returns the CompletedProcess (stdout, stderr as text).  The browser's process group is
    killed when it outlives ``timeout`` (s), and a ShrmError is raised; and on Ctrl-C (the
    KeyboardInterrupt goes on).
    """
    exe = _require_chromium(browser)
    url = Path(html_path).resolve().as_uri() + (f"#{fragment}" if fragment else "")
    with tempfile.TemporaryDirectory(prefix="shrm-chromium-") as profile:
        cmd = [exe, *chromium_flags(profile), *extra, url]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                start_new_session=True, stdin=subprocess.DEVNULL)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            _kill(proc)
            raise ShrmError(f"chromium did not finish within {timeout:g} s on {html_path}") from None
        except BaseException:  # Ctrl-C (KeyboardInterrupt): the browser, in a session of its own, goes too
            _kill(proc)
            raise
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


def screenshot(html_path, png_path, *, size=(1000, 800), budget_ms=8000, fragment="", browser=None,
               timeout=90.0):
    """Save a PNG screenshot of ``html_path`` at ``size`` (w, h) px after ``budget_ms`` of
    virtual time.  Returns ``png_path``; raises ShrmError when no image was written."""
    png_path = Path(png_path).resolve()
    if png_path.exists():
        png_path.unlink()
    r = run_chromium(html_path, [f"--screenshot={png_path}", f"--window-size={size[0]},{size[1]}",
                                 f"--virtual-time-budget={int(budget_ms)}"], fragment=fragment, browser=browser,
                     timeout=timeout)
    if not png_path.exists() or png_path.stat().st_size == 0:
        tail = (r.stderr or "").strip().splitlines()[-3:]
        raise ShrmError(f"chromium wrote no screenshot (exit {r.returncode}): {' | '.join(tail)}")
    return png_path


def dump_dom(html_path, *, size=(1000, 800), budget_ms=8000, fragment="", browser=None, timeout=90.0):
    """The serialized DOM of ``html_path`` after ``budget_ms`` of virtual time (text)."""
    r = run_chromium(html_path, ["--dump-dom", f"--window-size={size[0]},{size[1]}",
                                 f"--virtual-time-budget={int(budget_ms)}"], fragment=fragment, browser=browser,
                     timeout=timeout)
    if not r.stdout.strip():
        tail = (r.stderr or "").strip().splitlines()[-3:]
        raise ShrmError(f"chromium returned no DOM (exit {r.returncode}): {' | '.join(tail)}")
    return r.stdout
