"""Command-line interface: ``shrm solve|verify|export-mjcf|plot|view|sweep|ik|path|follow|dynamics CONFIG``, ``shrm warmup``.

Errors print one line on stderr and exit with code 2 (no traceback); so does an exception that
is a bug of shrm rather than of the input (``internal error``, with its type and place).
Ctrl-C is one line and exit code 130 (:mod:`shrm._entry`, the console entry point).  Before
numba compiles the first kernel of a command, one line on stderr says so
(:data:`shrm._numba_cache.COMPILE_NOTICE`); ``shrm warmup`` compiles them all ahead.
"""
import argparse
import importlib
import json
import pathlib
import re
import sys
import traceback

from .cliargs import positive_float
from .errors import MissingExtraError, ShrmError
from .tolerances import RESIDUAL_TOL_DEFAULT

#: modules that add sub-commands; each has ``add_subcommands(subparsers)`` and imports its
#: heavy dependencies lazily, inside the handlers
PLUGINS = ("shrm.verify.cli", "shrm.viz.cli", "shrm.sweep.cli", "shrm.arm.ik_cli", "shrm.arm.path.cli",
           "shrm.dynamics_cli", "shrm.arm.follow.cli")


#: an argument that is a negative number, in any float form (argparse's own misses exponents)
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
#: the line ``shrm warmup`` prints on stderr before it starts
WARMUP_NOTICE = ("shrm warmup: compiling the kernels of {types} once, a few minutes (numba keeps them "
                 "for later runs)")


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), and negative numbers in exponent form (``-1e-3``)
    read as values, not as unknown options (argparse knows only ``-1`` and ``-1.5``)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message):
        self.exit(2, f"shrm: error: {message}\n")


def _cmd_solve(args):
    from .io.config import load_config
    from .progress import Progress
    from .io.report import solution_to_json, solution_to_text
    from .arm.solve import solve_arm

    cfg = load_config(args.config)
    bar = Progress("solve", enabled=None if not args.json else False)
    sol = solve_arm(cfg, tol=args.tol, progress=bar if cfg.n > 50 else None, certify=args.certify)
    bar.close()
    cert = sol.certified
    if args.json:
        from .io.jsontext import dumps
        sys.stdout.write(dumps(solution_to_json(sol, certified=cert)) + "\n")
    else:
        print(solution_to_text(sol, certified=cert))
    return 0


def _cmd_warmup(args):
    from .engine import numba_available
    from .progress import Progress
    from .warmup import warm_up, warmup_types

    if not numba_available():
        print("shrm warmup: numba is not installed (extra 'fast'): the numpy engine has nothing to compile")
        return 0
    types = "all" if args.all_types else None
    if args.config is not None:
        from .errors import ShrmError
        from .io.config import load_config

        if args.all_types:
            raise ShrmError("shrm warmup: give a CONFIG or --all-types, not both")
        types = sorted({m.type for m in load_config(args.config).modules})
    types = warmup_types(types)
    print(WARMUP_NOTICE.format(types=", ".join(types)), file=sys.stderr, flush=True)
    bar = Progress("compiling")
    try:
        report = warm_up(progress=bar, types=types)
    finally:
        bar.close()
    done = (f"{report.compiled} kernels compiled" if report.compiled else "every kernel was in numba's cache")
    print(f"shrm warmup: the kernels of {', '.join(report.steps)} for {', '.join(report.types)} are ready ({done}, "
          f"{report.seconds:.1f} s)")
    return 0


def build_parser():
    p = _Parser(prog="shrm", description="Kinematics and stiffness of arms of stacked parallel modules")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    s = sub.add_parser("solve", help="solve every module and the arm; print tables or --json")
    s.add_argument("config", help="TOML config file")
    s.add_argument("--json", action="store_true", help="print one JSON document")
    s.add_argument("--tol", type=positive_float(), default=None,
                   help=f"leg residual bound for modes (m, finite, > 0; default {RESIDUAL_TOL_DEFAULT:g} m for "
                        "modules of about 1 m, scaled with the module's size otherwise)")
    s.add_argument("--certify", action="store_true",
                   help="the modes are the certified ones: every real assembly mode proven (count, enclosures) and "
                        "the tables, JSON and working modes made of them (python-flint, extra 'certify'; "
                        "docs/certification.md)")
    s.set_defaults(func=_cmd_solve)
    w = sub.add_parser("warmup", help="compile the numba kernels of the commands once, ahead (a few minutes; later "
                                      "runs load them): the default (the paper's) module type's, or CONFIG's types'")
    w.add_argument("config", nargs="?", default=None, help="TOML config file: compile the kernels of its module types")
    w.add_argument("--all-types", action="store_true", help="compile the kernels of every registered module type")
    w.set_defaults(func=_cmd_warmup)
    for name in PLUGINS:
        try:
            mod = importlib.import_module(name)
        except ModuleNotFoundError as e:
            if not name.startswith(str(e.name)):
                raise
            continue
        mod.add_subcommands(sub)
    return p


def _one_line(text, limit=None):
    """``text`` on one line (line breaks as spaces), cut at ``limit`` characters when given."""
    text = " ".join(str(text).splitlines())
    return text if limit is None or len(text) <= limit else text[:limit - 3] + "..."


def internal_error(e):
    """The one-line message of an unexpected exception: its type, where it was raised, what it
    says, and that it is to be reported."""
    tb = traceback.extract_tb(e.__traceback__)
    ours = [f for f in tb if "shrm" in pathlib.Path(f.filename).parts] or tb  # the innermost frame of shrm
    where = f" at {pathlib.Path(ours[-1].filename).name}:{ours[-1].lineno}" if ours else ""
    return (f"internal error ({type(e).__name__}{where}: {_one_line(e, 200)}); "
            "please report it with the command and the config file")


def main(argv=None):
    from ._numba_cache import compile_notice, watch_compilation

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.func is _cmd_warmup:  # says so itself, with its progress
            return args.func(args)
        with watch_compilation(compile_notice()):
            return args.func(args)
    except (ShrmError, MissingExtraError) as e:
        print(f"shrm: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except Exception as e:  # a bug of shrm: still one line and exit 2, never a traceback
        print(f"shrm: error: {internal_error(e)}", file=sys.stderr)
        return 2
