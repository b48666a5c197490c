"""Sub-command ``shrm dynamics CONFIG --path path.csv [-o forces.csv] [--json]`` (plugin of
:mod:`shrm.cli`; docs/dynamics.md "Command line").

The leg forces (N, tension positive) that move the config's arm along a timed leg path
(:mod:`shrm.dynamics.pathcsv`: the columns ``t_s`` and ``m<i>_<leg>_m``, optionally the
modules' poses; ``shrm path -o path.csv`` writes such a file), with the config's inertia model
(``gravity``, ``[payload]``, ``[inertia]``, each module's ``inertia``: a mass not given is
zero) and its ``[load]`` acting at o_n as in the statics.  Each force is given with its gravity,
inertia and load parts.  ``-o`` writes the CSV (:func:`~shrm.dynamics.pathcsv.forces_csv`),
``--json`` prints one JSON document; neither: a summary table.

Exit codes: 0 done; 2 bad input (one line on stderr).
"""
import sys

import numpy as np


def add_subcommands(subparsers):
    from .engine import ENGINES

    p = subparsers.add_parser("dynamics", help="leg forces (N) along a timed leg path: inverse dynamics")
    p.add_argument("config", help="TOML config file (the arm, its inertia model, gravity and [load])")
    p.add_argument("--path", required=True, metavar="CSV",
                   help="the timed path: columns t_s (s) and m<i>_<leg>_m (m), optionally the modules' poses "
                        "(shrm path -o writes one)")
    p.add_argument("-o", "--output", metavar="FILE", help="write the forces as CSV (.csv)")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.add_argument("--engine", choices=ENGINES, default=None, help="numba (compiled) or numpy (the reference)")
    p.set_defaults(func=cmd_dynamics)


def _solve(args):
    from .arm.model import Arm
    from .dynamics import inverse_dynamics
    from .dynamics.pathcsv import leg_motion, read_leg_path
    from .errors import ShrmError
    from .io.config import load_config

    if args.output is not None and not str(args.output).lower().endswith(".csv"):
        raise ShrmError(f"-o {args.output}: the forces file must end in .csv (or use --json)")
    cfg = load_config(args.config)
    arm = Arm.from_config(cfg)
    t, legs, poses = read_leg_path(args.path, arm.modules)
    if poses is None:
        poses = _poses(arm, cfg, legs)
    rates, accels = leg_motion(t, legs)
    res = inverse_dynamics(arm, legs, rates, accels, cfg.arm_inertia(), load=np.r_[cfg.force, cfg.torque],
                           poses=poses, engine=args.engine)
    bad = ~(np.isfinite(res.leg_forces) | ~arm.leg_mask).all(axis=(-1, -2))      # the padding is NaN
    if bad.any():
        raise ShrmError(f"{args.path}: sample {int(np.flatnonzero(bad)[0]) + 1}: a module is singular there "
                        "(no finite leg forces)")
    return arm, t, legs, rates, accels, res


def _poses(arm, cfg, legs):
    """The modules' poses along a path file without pose columns: each sample's working mode by
    its type's continuation from the home pose (a config's ``mode`` or ``pose_hint`` is not
    followed: give the poses as columns, as ``shrm path -o`` writes them)."""
    from .errors import ShrmError

    try:
        return arm.per_module(lambda m, _, r: m.continuation(r)[0], legs, tail=(arm.dof,), legwise_out=True)
    except ShrmError as e:
        raise ShrmError(f"{e}; give the modules' poses as columns of the path file") from None


def _summary(arm, t, res):
    lines = [f"{len(t)} samples, t = {t[0]:g} .. {t[-1]:g} s, engine {res.engine}; leg forces (N, tension positive):",
             f"{'module':>6} {'leg':>4} {'min':>12} {'max':>12} {'max |gravity|':>14} {'max |inertia|':>14}"]
    g, q = res.part("gravity"), res.part("inertia")
    for i, m in enumerate(arm.modules):
        for j, r in enumerate(m.leg_names[:m.dof]):
            f = res.leg_forces[:, i, j]
            lines.append(f"{i + 1:>6} {r:>4} {f.min():>12.6g} {f.max():>12.6g} {np.abs(g[:, i, j]).max():>14.6g} "
                         f"{np.abs(q[:, i, j]).max():>14.6g}")
    lines.append(f"largest |power|: {np.abs(res.power).max():.6g} W")
    return "\n".join(lines)


def cmd_dynamics(args):
    from .dynamics.pathcsv import forces_csv, forces_json
    from .errors import ShrmError

    arm, t, legs, rates, accels, res = _solve(args)
    if args.output is not None:
        text = forces_csv(arm.modules, t, legs, rates, accels, res)
        try:
            with open(args.output, "w", encoding="utf-8") as f:
                f.write(text)
        except OSError as e:
            raise ShrmError(f"-o {args.output}: cannot write: {e.strerror}") from None
    if args.json:
        from .io.jsontext import dumps

        doc = forces_json(arm.modules, t, legs, rates, accels, res)
        sys.stdout.write(dumps({k: v.tolist() if isinstance(v, np.ndarray) else v for k, v in doc.items()}) + "\n")
    elif args.output is None:
        print(_summary(arm, t, res))
    return 0
