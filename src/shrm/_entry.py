"""The console entry point of ``shrm`` and of ``python -m shrm``.

Ctrl-C anywhere -- while the command's modules are imported, while numba compiles, while a
command solves, writes or waits for Chromium -- ends the command with one line on stderr
(:data:`INTERRUPTED`) and exit code :data:`EXIT_INTERRUPTED`, never a traceback; the process
then ends at once (the command's ``finally`` blocks and ``with`` exits have run by then).  This module
imports nothing of shrm before the ``try`` (``import shrm`` itself imports nothing:
:mod:`shrm`'s PEP 562 ``__getattr__``), so the handler is in place before any heavy import.

Python raises the KeyboardInterrupt in whatever Python code runs when the signal arrives.  In a
ctypes callback (numba's LLVM object cache is told of every module it compiles that way) the
exception cannot propagate: Python reports it to ``sys.unraisablehook`` ("Exception ignored on
calling ctypes callback function", a traceback) and goes on, and the command went on compiling
and computing.  :func:`_unraisable` (installed by :func:`main`) sends the interrupt again
instead, so it is raised in the next Python code outside the callback, and says nothing.
"""
import signal
import sys

#: exit code of a command stopped by Ctrl-C (128 + SIGINT, the shells' convention)
EXIT_INTERRUPTED = 128 + signal.SIGINT
#: the one line printed on stderr when Ctrl-C stops a command
INTERRUPTED = "shrm: interrupted (Ctrl-C)"
#: s after a KeyboardInterrupt lost in a callback before SIGINT is sent again (module docstring)
REDELIVER_S = 0.05


def _unraisable(hook):
    """A ``sys.unraisablehook`` that sends SIGINT again for a KeyboardInterrupt that could not be
    raised (module docstring) and leaves every other report to ``hook``."""
    def report(unraisable):
        if isinstance(unraisable.exc_value, KeyboardInterrupt):
            import os
            import threading
            import time

            def again():  # (from another thread, after REDELIVER_S: raised here, it would be lost again)
                time.sleep(REDELIVER_S)
                os.kill(os.getpid(), signal.SIGINT)

            threading.Thread(target=again, name="shrm-sigint", daemon=True).start()
            return
        hook(unraisable)

    return report


def main(argv=None):
    """Run the command line (:func:`shrm.cli.main`) of ``argv`` (default ``sys.argv[1:]``);
    return its exit code; after Ctrl-C, end the process with :data:`EXIT_INTERRUPTED`."""
    hook = sys.unraisablehook
    try:
        sys.unraisablehook = _unraisable(hook)
        import warnings

        # zarr's coroutines that Ctrl-C leaves unawaited (shrm sweep) say so at exit: noise
        warnings.filterwarnings("ignore", message="coroutine .* was never awaited", category=RuntimeWarning)
        from .cli import main as cli_main

        code = cli_main(argv)
    except KeyboardInterrupt:
        _quiet_exit(INTERRUPTED)
    finally:
        sys.unraisablehook = hook
    if code == EXIT_INTERRUPTED:  # a command that caught Ctrl-C itself (shrm sweep) and said so
        _quiet_exit(None)
    return code


def _quiet_exit(line):
    """After Ctrl-C: print ``line`` (if any) on stderr and end the process at once, with
    :data:`EXIT_INTERRUPTED`: a second Ctrl-C is ignored, and no thread or task the interrupt
    left behind (zarr's I/O loop, with its reports of pending tasks) can hold the exit or print."""
    import os

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for stream, text in ((sys.stdout, None), (sys.stderr, line)):
        try:
            if text is not None:
                print(text, file=stream)
            stream.flush()
        except (OSError, ValueError):  # a closed or broken stream: nothing more to say there
            pass
    os._exit(EXIT_INTERRUPTED)
