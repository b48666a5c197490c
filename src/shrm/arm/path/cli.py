"""Sub-command ``shrm path CONFIG (--line X Y Z --to X Y Z | --circle CX CY CZ --radius R |
--waypoint X Y Z ...) --steps N [--scene scene.toml] [--follow-the-leader]`` (plugin of :mod:`shrm.cli`).

A straight line or a full circle of the end point o_n in the base frame m_10 (m), in ``--steps``
equal intervals (steps + 1 samples), solved sample by sample by :func:`.path.arm_path` from the
config's legs and working modes.  The end rotation is held at the arm's nominal one (at the
config's legs) unless ``--position-only``.  Prints a summary (statuses, duration, largest leg
rate against its limit, continuity); ``-o path.csv|path.json`` writes the path (:mod:`.io`).
``--waypoint``, ``--scene`` and ``--follow-the-leader``: :mod:`.scene_cli`.

Exit codes: 0 every sample solved and the path continuous; 1 not (the summary and the file are
still written; one line on stderr names the first bad sample); 2 bad input, one line on stderr.
"""
import sys

import numpy as np

from ...cliargs import bounded_float, finite_float, positive_float, positive_int
from ..ik_cli import EXIT_NOT_SOLVED, add_ik_options, ik_options, nominal
from .targets import STEPS_MAX

#: the largest |coordinate| and radius of a path (m): squares of distances between targets and
#: the arm stay within the double range (beyond, the IK's arithmetic overflows)
COORDINATE_MAX_M = 1e150
#: rate ratios up to this are printed with 6 decimals, larger ones with 6 significant digits
RATIO_FIXED_MAX = 1e6
#: the longest --duration (s), about 31 700 years: the sample times and leg rates stay finite
DURATION_MAX_S = 1e12
#: the largest --force-max (N): the force ratios and toppra's bounds stay far inside the double range
FORCE_MAX_N = 1e12


def add_subcommands(subparsers):
    p = subparsers.add_parser("path", help="a line or circle of the end point, solved sample by sample by the IK")
    p.add_argument("config", help="TOML config file (start: its legs and working modes; rate_max: the time scaling)")
    shape = p.add_mutually_exclusive_group(required=True)
    coord = bounded_float(COORDINATE_MAX_M, "m")
    shape.add_argument("--line", type=coord, nargs=3, metavar=("X", "Y", "Z"),
                       help="a straight line from this end position (m, m_10) to --to")
    shape.add_argument("--circle", type=coord, nargs=3, metavar=("CX", "CY", "CZ"),
                       help="a full circle about this centre (m, m_10) of --radius, in the plane of --normal")
    from .scene_cli import add_scene_options
    add_scene_options(p, shape, coord)
    p.add_argument("--to", type=coord, nargs=3, metavar=("X", "Y", "Z"), help="the line's end (m, m_10)")
    p.add_argument("--radius", type=positive_float(COORDINATE_MAX_M), metavar="R", help="the circle's radius (m)")
    p.add_argument("--normal", type=finite_float, nargs=3, metavar=("NX", "NY", "NZ"), default=None,
                   help="the circle plane's normal in m_10 (any length; default 0 0 1)")
    p.add_argument("--steps", type=positive_int(STEPS_MAX), required=True, metavar="N",
                   help="equal intervals of the path (N + 1 samples; a circle needs N >= 3)")
    p.add_argument("--position-only", action="store_true",
                   help="position targets (default: the end rotation held at the nominal one)")
    p.add_argument("--duration", type=positive_float(DURATION_MAX_S), default=None, metavar="S",
                   help="total time (s; the fastest timing under the config's rate_max scaled to it; "
                        "default: that fastest timing, else 1 s equally spaced)")
    p.add_argument("--force-max", type=positive_float(FORCE_MAX_N), default=None, metavar="N",
                   help="|leg force| limit of every leg (N): the fastest timing under it and rate_max "
                        "(needs the config's inertia model; docs/dynamics.md)")
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the path (.csv or .json; an existing file there must be a path file of shrm)")
    add_ik_options(p)
    p.set_defaults(func=cmd_path)


def _check(args):
    from ...errors import ShrmError
    from .scene_cli import check_scene_options

    check_scene_options(args)
    if args.waypoint is not None:
        if args.to is not None or args.radius is not None or args.normal is not None:
            raise ShrmError("--to, --radius and --normal belong to --line and --circle, not to --waypoint")
    elif args.line is not None:
        if args.to is None:
            raise ShrmError("--line needs --to X Y Z (the line's end)")
        if args.radius is not None or args.normal is not None:
            raise ShrmError("--radius and --normal belong to --circle, not to --line")
    else:
        if args.radius is None:
            raise ShrmError("--circle needs --radius R")
        if args.to is not None:
            raise ShrmError("--to belongs to --line, not to --circle")
        if args.steps < 3:
            raise ShrmError(f"--steps must be at least 3 for a circle, got {args.steps}")
    if args.output is not None:  # before solving: a bad name or a file of another kind costs nothing
        from .io import check_output
        check_output(args.output)


def path_targets(args, end_pose):
    """The targets of the parsed options: (N, 3) positions or (N, 4, 4) poses at the rotation
    of ``end_pose`` (4, 4), the arm's nominal end pose."""
    from .targets import circle_poses, line_poses, pose_matrix

    if args.waypoint is not None:
        from .scene_cli import path_curve
        return path_curve(args, end_pose).samples(args.steps)
    R = None if args.position_only else end_pose[:3, :3]
    if args.line is not None:
        a, b = np.array(args.line, float), np.array(args.to, float)
        if R is not None:
            a, b = pose_matrix(a, R), pose_matrix(b, R)
        return line_poses(a, b, args.steps)
    normal = (0.0, 0.0, 1.0) if args.normal is None else args.normal
    return circle_poses(np.array(args.circle, float), args.radius, np.array(normal, float), args.steps, rotation=R)


def timing_text(p, duration=None):
    """How the samples of an ArmPath were timed (``duration``: the --duration given, s, or None)."""
    if p.rate_limits is None:
        return "equally spaced in time (no rate_max)"
    if duration is None:
        return "the fastest timing under rate_max"
    from .timing import time_scaling

    fastest = float(time_scaling(*_own(p.legs, p.rate_limits))[-1])
    if not fastest > 0:
        return "--duration, equally spaced (the legs do not move)"
    return (f"--duration: the fastest timing under rate_max, {fastest:.6g} s, scaled by {duration / fastest:.4g}"
            + ("; faster than rate_max allows" if duration < fastest else ""))


def _own(legs, rate_limits):
    """(legs, rate limits) with the padding of an arm mixing dofs (NaN) as a leg that does not
    move (0 m) and has no limit (inf m/s); unchanged without padding."""
    if not np.isnan(legs).any():
        return legs, rate_limits
    return np.nan_to_num(legs, nan=0.0), np.where(np.isnan(rate_limits), np.inf, rate_limits)


def summary(p, shape, duration=None, timing=None):
    """The lines ``shrm path`` prints about an ArmPath (``duration``: the --duration given, s;
    ``timing``: how it was timed, default :func:`timing_text`)."""
    counts = ", ".join(f"{k} {v}" for k, v in p.status_counts().items())
    cont = p.continuous
    timing = timing_text(p, duration) if timing is None else timing
    lines = [f"path: {shape}, {p.n_samples} samples over {p.duration:.6g} s ({timing}; "
             f"engine {p.engine})",
             f"status: {counts}",
             f"continuity: {int(cont.sum())} of {p.n_samples} samples continuous "
             f"(branch changes {int((~p.branch_ok).sum())}, rate violations {int((~p.rate_ok).sum())})"]
    if p.rate_limits is not None:
        ratio = np.nan_to_num(np.abs(p.rates) / p.rate_limits, nan=-1.0)  # (NaN: the padding of an arm mixing dofs)
        k, i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        r = float(ratio[k, i, j])
        share = f"{r:.6f}" if r < RATIO_FIXED_MAX else f"{r:.6g}"  # never hundreds of digits
        lines.append(f"largest leg rate: {abs(float(p.rates[k, i, j])):.6g} m/s = {share} of its "
                     f"limit {float(p.rate_limits[i, j]):.6g} m/s (module {i + 1}, r{j + 1}, sample {k})")
    else:
        k, i, j = np.unravel_index(int(np.argmax(np.nan_to_num(np.abs(p.rates), nan=-1.0))), p.rates.shape)
        lines.append(f"largest leg rate: {abs(float(p.rates[k, i, j])):.6g} m/s (module {i + 1}, r{j + 1}, sample {k}; no rate_max)")
    lines.append(f"largest errors: position {float(np.nanmax(p.position_error)):.3e} m, "
                 f"orientation {float(np.nanmax(p.orientation_error)):.3e} rad")
    return lines


def first_problem(p):
    """One line about the first sample not solved or not continuous, or None."""
    from ..ik import OK, STATUS_NAMES

    bad = np.flatnonzero((p.status != OK) | ~p.continuous)
    if not bad.size:
        return None
    k = int(bad[0])
    total = f"{bad.size} of {p.n_samples} samples not solved or not continuous; first: sample {k}"
    if int(p.status[k]) != OK:
        return f"{total}, {STATUS_NAMES[int(p.status[k])]} ({float(p.position_error[k]):.4g} m from its target)"
    if not p.branch_ok[k].all():
        return f"{total}, module {int(np.flatnonzero(~p.branch_ok[k])[0]) + 1} changed branch"
    return f"{total}, a leg faster than its rate limit"


def config_inertia(config):
    """(the config's inertia model (shrm.dynamics.ArmInertia), its end load (6,)) for --force-max;
    a ShrmError when the config gives no inertia model."""
    from ...errors import ShrmError
    from ...io.config import load_config

    cfg = load_config(config)
    if cfg.payload is None and all(m.inertia is None for m in cfg.modules):
        raise ShrmError(f"--force-max needs the config's inertia model (masses, [payload], gravity); {config} gives none")
    return cfg.arm_inertia(), np.r_[cfg.force, cfg.torque]


def force_timed(arm, p, inertia, load, force_max):
    """(the ArmPath p retimed by the fastest timing under force_max (N) and its rate limits, the
    summary lines of that timing)."""
    from dataclasses import replace

    from .optimal_timing import optimal_timing

    r = optimal_timing(arm, p.legs, p.poses, inertia, force_max, load=load)
    k, i, j = np.unravel_index(int(np.argmax(np.abs(r.forces))), r.forces.shape)
    lines = [f"force timing: the fastest under force_max {force_max:.6g} N"
             + ("" if p.rate_limits is None else " and rate_max") + f": {r.duration:.6g} s (toppra)",
             f"largest leg force: {abs(float(r.forces[k, i, j])):.6g} N = {float(r.force_ratio.max()):.6f} of "
             f"force_max (module {i + 1}, r{j + 1}, sample {k}); forces within their limit: {'yes' if r.ok else 'no'}"]
    from ...tolerances import TIMING_LIMIT_TOL
    # the legs follow the timing's spline between the samples: its rates at the samples are checked
    timed = replace(p, times=r.times, rates=r.rates, rate_ok=r.rate_ratio <= 1 + TIMING_LIMIT_TOL)
    return timed, lines


def cmd_path(args):
    from ...progress import Progress
    from .path import arm_path

    _check(args)
    if args.force_max is not None and args.duration is not None:
        from ...errors import ShrmError
        raise ShrmError("--force-max times the path itself: it does not take --duration")
    inertia = None if args.force_max is None else config_inertia(args.config)
    arm, legs, poses, end = nominal(args.config, args.engine)
    shape = "line" if args.line is not None else "circle" if args.circle is not None else "spline"
    if args.scene is not None or args.follow_the_leader:
        return _scene_path(args, arm, legs, end, inertia, shape)
    targets = path_targets(args, end)
    bar = Progress("path")
    p = arm_path(arm, targets, legs, start_poses=poses, duration=args.duration, progress=bar, **ik_options(args))
    bar.close()
    lines, timing = [], None
    if inertia is not None:
        p, lines = force_timed(arm, p, *inertia, args.force_max)
        timing = "the fastest timing under --force-max" + ("" if p.rate_limits is None else " and rate_max")
    print("\n".join(summary(p, shape, args.duration, timing) + lines))
    if args.output is not None:
        from .io import write_path
        write_path(args.output, p)
        print(f"wrote {args.output}")
    problem = first_problem(p)
    if problem is not None:
        print(f"shrm: path: {problem}", file=sys.stderr)
        return EXIT_NOT_SOLVED
    return 0


def _scene_path(args, arm, legs, end, inertia, shape):
    """``shrm path`` with --scene or --follow-the-leader (:mod:`.scene_cli`)."""
    from dataclasses import replace

    from .scene_cli import report, run_scene_path

    sp = run_scene_path(args, arm, legs, end)
    if sp.path is None:  # (follow-the-leader followed no step)
        print(f"shrm: path: follow-the-leader followed no step: {sp.follow.message}", file=sys.stderr)
        return EXIT_NOT_SOLVED
    lines, timing = [], None
    if inertia is not None:
        p, lines = force_timed(arm, sp.path, *inertia, args.force_max)
        sp, timing = replace(sp, path=p), "the fastest timing under --force-max"
    how = "follow-the-leader" if sp.method == "follow-the-leader" else "arm_ik_redundant"
    return report(args, arm, sp, summary(sp.path, f"{shape} by {how}", args.duration, timing) + lines)
