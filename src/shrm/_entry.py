"""The console entry point of ``shrm`` and of ``python -m shrm``.

Ctrl-C anywhere -- while the command's modules are imported, while numba compiles, while a
command solves, writes or waits for Chromium -- ends the command with one line on stderr
(:data:`INTERRUPTED`) and exit code :data:`EXIT_INTERRUPTED`, never a traceback.  This module
imports nothing of shrm before the ``try`` (``import shrm`` itself imports nothing:
:mod:`shrm`'s PEP 562 ``__getattr__``), so the handler is in place before any heavy import.
"""
import signal
import sys

#: exit code of a command stopped by Ctrl-C (128 + SIGINT, the shells' convention)
EXIT_INTERRUPTED = 128 + signal.SIGINT
#: the one line printed on stderr when Ctrl-C stops a command
INTERRUPTED = "shrm: interrupted (Ctrl-C)"


def main(argv=None):
    """Run the command line (:func:`shrm.cli.main`) of ``argv`` (default ``sys.argv[1:]``);
    return its exit code, or :data:`EXIT_INTERRUPTED` after Ctrl-C."""
    try:
        import warnings

        # zarr's coroutines that Ctrl-C leaves unawaited (shrm sweep) say so at exit: noise
        warnings.filterwarnings("ignore", message="coroutine .* was never awaited", category=RuntimeWarning)
        from .cli import main as cli_main

        code = cli_main(argv)
    except KeyboardInterrupt:
        _quiet_exit()
        try:
            sys.stdout.flush()
        except (OSError, ValueError):  # a closed or broken stdout: nothing more to say there
            pass
        print(INTERRUPTED, file=sys.stderr)
        return EXIT_INTERRUPTED
    if code == EXIT_INTERRUPTED:  # a command that caught Ctrl-C itself (shrm sweep) and said so
        _quiet_exit()
    return code


def _quiet_exit():
    """After Ctrl-C: a second one is ignored, and asyncio's reports of the tasks the interrupt
    left pending (zarr's, with their tracebacks, at exit) are not printed."""
    import logging

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    logging.getLogger("asyncio").setLevel(logging.CRITICAL + 1)
