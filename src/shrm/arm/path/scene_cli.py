"""The options of ``shrm path`` for waypoints, scenes and follow-the-leader (:mod:`.cli`):
``--waypoint X Y Z`` (repeated) ``[--waypoint-rpy R P Y ...]``, ``--scene scene.toml
[--objective NAME[:WEIGHT[:PRIORITY]]] [--max-depth N]``, ``--follow-the-leader``
(docs/redundancy.md, "Paths with a scene").

Exit codes as ``shrm path``: 0 every sample clear and every interval certified (and the insertion
followed); 1 not (the summary and the file are still written; one line on stderr names the first
bad sample or interval); 2 bad input, one line on stderr.
"""
import sys

import numpy as np

from ...cliargs import finite_float, int_range
from ...errors import ShrmError

#: the most bisections --max-depth takes (2**12 sub-intervals of one interval)
MAX_DEPTH_MAX = 12


def add_scene_options(p, shape, coord):
    """Add the options (module docstring) to the parser ``p``; ``shape``: its group of curves."""
    shape.add_argument("--waypoint", type=coord, nargs=3, action="append", metavar=("X", "Y", "Z"),
                       help="a waypoint of the end (m, m_10), repeated (>= 2): the cubic spline through them")
    p.add_argument("--waypoint-rpy", type=finite_float, nargs=3, action="append", metavar=("R", "P", "Y"),
                   help="the end rotation Rz(Y) Ry(P) Rx(R) (degrees, m_10) at each --waypoint, one per "
                        "waypoint: slerped between them (default: the nominal rotation held)")
    p.add_argument("--scene", metavar="TOML", default=None,
                   help="obstacles and margin: every sample by arm_ik_redundant keeps the clearance, every "
                        "interval between samples certified or bisected (docs/redundancy.md)")
    p.add_argument("--objective", action="append", default=None, metavar="NAME[:WEIGHT[:PRIORITY]]",
                   help="with --scene: a secondary objective of every sample (strokes, singularity, shape; "
                        "default none: the sample nearest the previous one)")
    p.add_argument("--max-depth", type=int_range(0, MAX_DEPTH_MAX), default=None, metavar="N",
                   help="with --scene: bisections of one interval at most (default PATH_SUBDIVISION_DEPTH)")
    p.add_argument("--follow-the-leader", action="store_true",
                   help="insert the arm along the curve by follow-the-leader (shrm follow) instead of the IK, "
                        "and report its deviation (with --scene: its clearance at and between the samples)")


def check_scene_options(args):
    """A ShrmError for a combination of these options that makes no sense."""
    if args.waypoint_rpy is not None and args.waypoint is None:
        raise ShrmError("--waypoint-rpy belongs to --waypoint")
    if args.waypoint is not None:
        if len(args.waypoint) < 2:
            raise ShrmError("--waypoint: give at least two waypoints (repeat --waypoint X Y Z)")
        if args.waypoint_rpy is not None and len(args.waypoint_rpy) != len(args.waypoint):
            raise ShrmError(f"--waypoint-rpy: give one per --waypoint ({len(args.waypoint)}), "
                            f"got {len(args.waypoint_rpy)}")
        if args.waypoint_rpy is not None and args.position_only:
            raise ShrmError("--waypoint-rpy gives rotations: it does not go with --position-only")
    if args.scene is None and (args.objective is not None or args.max_depth is not None):
        raise ShrmError(f"{'--objective' if args.objective is not None else '--max-depth'} needs --scene")
    if args.follow_the_leader and (args.objective is not None or args.max_depth is not None):
        raise ShrmError("--follow-the-leader inserts along the curve: it takes no --objective or --max-depth")
    if args.follow_the_leader and args.force_max is not None:
        raise ShrmError("--follow-the-leader does not take --force-max")


def path_curve(args, end_pose):
    """The curve (:mod:`.curves`) of the parsed options; ``end_pose`` (4, 4) the nominal end pose."""
    from .curves import CircleCurve, LineCurve, SplineCurve
    from .targets import pose_matrix, rpy_rotation

    R = None if args.position_only else end_pose[:3, :3]
    if args.waypoint is not None:
        if args.waypoint_rpy is not None:
            return SplineCurve(args.waypoint, rotations=rpy_rotation(np.deg2rad(np.array(args.waypoint_rpy))))
        return SplineCurve(args.waypoint, rotation=R)
    if args.line is not None:
        a, b = np.array(args.line, float), np.array(args.to, float)
        return LineCurve(a, b) if R is None else LineCurve(pose_matrix(a, R), pose_matrix(b, R))
    normal = (0.0, 0.0, 1.0) if args.normal is None else tuple(args.normal)
    return CircleCurve(np.array(args.circle, float), float(args.radius), np.array(normal, float), R)


def scene_summary(sp):
    """The lines about the clearance (and the insertion) of a ScenePath."""
    lines = []
    if sp.follow is not None:
        r = sp.follow
        lines.append(f"follow-the-leader: {r.status} ({r.message}); largest centre deviation "
                     f"{r.max_deviation:.3e} m (tolerance {r.tol_position:.3e} m)")
    if np.isfinite(sp.clearance).any() or sp.method != "follow-the-leader":
        k = int(np.argmin(sp.clearance))
        added = int((~sp.given).sum())
        counts = {s: sp.interval_status.count(s) for s in dict.fromkeys(sp.interval_status)}
        lines.append(f"clearance: least {sp.clearance[k]:.6g} m at sample {k} ({sp.worst_pair[k]}), margin "
                     f"{sp.margin:.6g} m; {int(sp.samples_clear.sum())} of {len(sp.clearance)} samples clear"
                     + (f" ({added} added by bisection)" if added else ""))
        if len(sp.interval_bound):
            j = int(np.argmin(sp.interval_bound))
            lines.append(f"intervals: {', '.join(f'{s} {c}' for s, c in counts.items())}; least certified bound "
                         f"{sp.interval_bound[j]:.6g} m (interval {j}, {sp.interval_pair[j]})")
    return lines


def scene_problem(sp):
    """One line about the first sample not clear or interval not certified, or None."""
    bad = np.flatnonzero(~sp.samples_clear)
    if bad.size:
        k = int(bad[0])
        return f"sample {k} is not clear: {sp.sample_status[k]} (clearance {sp.clearance[k]:.4g} m)"
    for j, s in enumerate(sp.interval_status):
        if s != "certified":
            return (f"interval {j} (samples {j}-{j + 1}) is {s}: certified bound {sp.interval_bound[j]:.4g} m "
                    f"< margin {sp.margin:g} m ({sp.interval_pair[j]})")
    if sp.follow is not None and not sp.follow.ok:
        return f"follow-the-leader: {sp.follow.message}"
    return None


def run_scene_path(args, arm, legs, end):
    """The ScenePath of ``shrm path`` with --scene or --follow-the-leader, and its summary lines."""
    from ...io.config import load_config
    from ...scene import ArmBody, load_scene
    from ..redundancy.cli import parse_objective
    from .follow_along import follow_path
    from .clear_path import scene_path

    scene = load_scene(args.scene) if args.scene is not None else None
    body = ArmBody.from_config(load_config(args.config), arm)
    curve = path_curve(args, end)
    if args.follow_the_leader:
        return follow_path(arm, curve, args.steps, scene=scene, body=body, start=legs, duration=args.duration,
                           tol_position=args.tol_position, engine=args.engine)
    opts = dict(objectives=[parse_objective(t) for t in (args.objective or [])], max_iter=args.max_iter,
                tol_position=args.tol_position, tol_orientation=args.tol_orientation, engine=args.engine)
    if args.max_depth is not None:
        opts["max_depth"] = args.max_depth
    return scene_path(arm, curve, args.steps, scene, body=body, start=legs, duration=args.duration, **opts)


def report(args, arm, sp, lines):
    """Print the summary, write -o, and return the exit code (module docstring)."""
    from ..ik_cli import EXIT_NOT_SOLVED
    from .cli import first_problem

    print("\n".join(lines + scene_summary(sp)))
    if args.output is not None:
        from .scene_io import write_scene_path
        write_scene_path(args.output, sp, arm)
        print(f"wrote {args.output}")
    problem = first_problem(sp.path) or scene_problem(sp)
    if problem is not None:
        print(f"shrm: path: {problem}", file=sys.stderr)
        return EXIT_NOT_SOLVED
    return 0
