"""The engines' own output kept off the terminal: what MuJoCo, OpenSees and Bertini print.

The engines are C/C++ libraries; they write to the file descriptors 1 and 2 directly, past
``sys.stdout`` and ``sys.stderr``.  :func:`engine_output` sends both descriptors (and the
Python streams) to a temporary file around an engine call and hands back what was written,
so that ``shrm verify`` prints only its report (or one error line) and the engine's words
end up in the report's notes or in the error message (:func:`notes_of`, :func:`with_notes`).

OpenSeesPy prints "Process 0 Terminating" on descriptor 2 when the interpreter exits: its
C-level exit handler (``Py_AtExit``, run after every Python ``atexit`` function, when no
Python code runs any more) deletes the interpreter object, whose destructor writes the
line.  It cannot be called earlier from Python, so :func:`mute_exit_banner` registers an
``atexit`` function that points descriptor 2 at the null device for those last C-level
handlers; Python's own late messages still reach the terminal through a copy of the
descriptor.
"""
import atexit
import contextlib
import ctypes
import io
import os
import re
import sys
import tempfile

#: captured lines that are no news: banners the engines print on every run
BANNERS = (re.compile(r"^Process \d+ Terminating$"),)


def _flush_c_stdio():
    """Flush the C library's stdout/stderr buffers (text printed by an engine but not yet
    written to its descriptor)."""
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError, TypeError):  # no C library to ask (not POSIX)
        pass


def _flush_python():
    for s in (sys.stdout, sys.stderr):
        try:
            s.flush()
        except (AttributeError, OSError, ValueError):
            pass


def _redirect(fds, target):
    """dup2 ``target`` onto every descriptor of ``fds`` that is open; returns {fd: saved copy}."""
    saved = {}
    for fd in fds:
        try:
            saved[fd] = os.dup(fd)
        except OSError:  # closed: nothing to keep quiet
            continue
        os.dup2(target, fd)
    return saved


def _restore(saved):
    for fd, copy in saved.items():
        os.dup2(copy, fd)
        os.close(copy)


@contextlib.contextmanager
def engine_output(log):
    """Run the block with descriptors 1 and 2, ``sys.stdout`` and ``sys.stderr`` sent to a
    temporary file; append the text written there to the list ``log`` (also when the block
    raises).  Process-wide while it runs: call it around engine calls only, not around
    shrm's own output (progress bars)."""
    _flush_python()
    py_out, py_err = io.StringIO(), io.StringIO()
    with tempfile.TemporaryFile() as tmp:
        saved = _redirect((1, 2), tmp.fileno())
        try:
            with contextlib.redirect_stdout(py_out), contextlib.redirect_stderr(py_err):
                yield
        finally:
            _flush_c_stdio()
            _restore(saved)
            tmp.seek(0)
            log.append(tmp.read().decode(errors="replace") + py_out.getvalue() + py_err.getvalue())


def notes_of(log, engine):
    """The captured text of ``log`` (list of str) as report notes: one per distinct line,
    banners dropped, "<engine>: <line>" with " (k times)" when repeated, in order of first
    appearance."""
    counts = {}
    for text in log:
        for line in text.splitlines():
            line = line.strip()
            if line and not any(b.match(line) for b in BANNERS):
                counts[line] = counts.get(line, 0) + 1
    return tuple(f"{engine}: {line}" + (f" ({k} times)" if k > 1 else "") for line, k in counts.items())


def with_notes(message, notes):
    """``message`` followed by the engine's notes, on one line (for an error that they explain)."""
    return message if not notes else f"{message} [{'; '.join(notes)}]"


def _mute_fd2():
    """atexit: descriptor 2 to the null device; sys.stderr (and sys.__stderr__), where they
    wrote to descriptor 2, to a copy of it."""
    _flush_python()
    _flush_c_stdio()
    try:
        keep = os.dup(2)
        null = os.open(os.devnull, os.O_WRONLY)
    except OSError:
        return
    os.dup2(null, 2)
    os.close(null)
    stream = None
    for name in ("stderr", "__stderr__"):
        s = getattr(sys, name, None)
        try:
            on_fd2 = s is not None and s.fileno() == 2
        except (AttributeError, OSError, ValueError):
            on_fd2 = False
        if on_fd2:
            if stream is None:
                stream = io.TextIOWrapper(io.FileIO(keep, "w"), encoding=getattr(s, "encoding", None) or "utf-8",
                                          errors="backslashreplace", line_buffering=True, write_through=True)
            setattr(sys, name, stream)
    if stream is None:
        os.close(keep)


_muted = []


def mute_exit_banner():
    """Register (once per process) the atexit function that keeps the C-level exit handlers
    of the engines (OpenSeesPy's "Process 0 Terminating") off descriptor 2."""
    if not _muted:
        atexit.register(_mute_fd2)
        _muted.append(True)
