"""``shrm follow CONFIG --path tip.csv``: :func:`~shrm.arm.follow.follow_the_leader` from the
command line (docs/redundancy.md, "Follow-the-leader").

The tip path is a CSV file of points in m_10 (m): columns ``x, y, z`` named in a header (other
columns are ignored), or three unnamed columns; ``#`` lines are comments.  Prints a table of the
steps (or ``--json``: one document with every step's legs, poses, centres, deviations and
angles; ``-o`` writes that document to a file).  Exit codes: 0 followed; 1 not followed (the
message names the step and module); 2 bad input, one line on stderr.
"""
import csv
import sys

import numpy as np

from ...errors import ShrmError


def read_tip_path(path):
    """Points (N, 3) (m, m_10) of a tip-path CSV file (module docstring); a ShrmError of one line."""
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(line for line in f if line.strip() and not line.lstrip().startswith("#"))]
    except FileNotFoundError:
        raise ShrmError(f"{path}: no such tip-path file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ShrmError(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from None
    if not rows:
        raise ShrmError(f"{path}: no points (expected columns x, y, z in m)")
    head = [c.strip().lower() for c in rows[0]]
    cols, body = ([head.index(c) for c in "xyz"], rows[1:]) if set("xyz") <= set(head) else ([0, 1, 2], rows)
    try:
        pts = np.array([[float(r[c]) for c in cols] for r in body], float)
    except (ValueError, IndexError):
        raise ShrmError(f"{path}: expected numbers in columns x, y, z (m) on every row") from None
    if pts.shape[0] < 1 or not np.all(np.isfinite(pts)):
        raise ShrmError(f"{path}: expected finite points in columns x, y, z (m)")
    return pts


def add_subcommands(subparsers):
    from ...cliargs import positive_float, positive_int
    from ...engine import ENGINES
    from .follow import STEPS_MAX

    p = subparsers.add_parser("follow", help="follow-the-leader insertion along a tip path (docs/redundancy.md)")
    p.add_argument("config", help="TOML config file (its legs start the insertion)")
    p.add_argument("--path", required=True, metavar="CSV", help="the tip's path: columns x, y, z in m_10 (m)")
    p.add_argument("--steps", type=positive_int(STEPS_MAX), default=None,
                   help=f"steps of the insertion (default 50, at most {STEPS_MAX})")
    p.add_argument("--scene", metavar="TOML", default=None, help="obstacles and margin: every step keeps them")
    p.add_argument("--tol-position", type=positive_float(), default=None, metavar="M",
                   help="bound of every platform centre's distance from the curve (m)")
    p.add_argument("--tol-angle", type=positive_float(), default=None, metavar="RAD",
                   help="bound of every frame's angle from the curve's tangent (rad)")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.add_argument("-o", "--output", default=None, metavar="JSON", help="write the JSON document to this file")
    p.add_argument("--engine", choices=ENGINES, default=None, help="engine (default auto)")
    p.set_defaults(func=cmd_follow)


def follow_json(res, arm):
    """The JSON document of a FollowResult."""
    steps = [{"insertion": float(res.insertion[k]), "legs": res.legs[k].tolist(), "poses": res.poses[k].tolist(),
              "centres": res.centres[k].tolist(), "deviation": res.deviation[k].tolist(),
              "angle": res.angle[k].tolist(), "iterations": int(res.iterations[k]),
              "clearance": float(res.clearance[k]) if np.isfinite(res.clearance[k]) else None}
             for k in range(len(res.insertion))]
    return {"status": res.status, "ok": res.ok, "message": res.message, "step": res.step, "module": res.module,
            "tol_position": res.tol_position, "tol_angle": res.tol_angle, "max_deviation": res.max_deviation,
            "max_angle": res.max_angle, "stations": res.stations.tolist(), "curve": res.curve.points.tolist(),
            "pose_names": [list(m.pose_names) for m in arm.modules], "steps": steps}


def follow_text(res):
    lines = [f"status: {res.status} ({res.message})",
             f"largest centre deviation {res.max_deviation:.3e} m (tolerance {res.tol_position:.3e} m), "
             f"largest frame angle {res.max_angle:.4g} rad (tolerance {res.tol_angle:.4g} rad)",
             "  step  insertion_m  max_deviation_m  max_angle_rad  clearance_m"]
    for k in range(len(res.insertion)):
        lines.append(f"{k:6d} {res.insertion[k]:12.6f} {res.deviation[k].max():16.3e} {res.angle[k].max():14.6f} "
                     + (f"{res.clearance[k]:12.6g}" if np.isfinite(res.clearance[k]) else f"{'-':>12}"))
    return "\n".join(lines)


def cmd_follow(args):
    from ...io.config import load_config
    from ...io.jsontext import dumps
    from ...scene import ArmBody, load_scene
    from ...tolerances import FOLLOW_ANGLE_TOL_DEFAULT
    from ..model import Arm
    from .follow import STEPS_DEFAULT, follow_the_leader

    pts = read_tip_path(args.path)
    cfg = load_config(args.config)
    arm = Arm.from_config(cfg)
    scene = load_scene(args.scene) if args.scene is not None else None
    res = follow_the_leader(arm, pts, steps=args.steps or STEPS_DEFAULT, scene=scene,
                            body=ArmBody.from_config(cfg, arm) if scene is not None else None,
                            tol_position=args.tol_position,
                            tol_angle=args.tol_angle if args.tol_angle is not None else FOLLOW_ANGLE_TOL_DEFAULT,
                            engine=args.engine)
    doc = dumps(follow_json(res, arm)) + "\n" if (args.json or args.output) else None
    if args.output:
        with open(args.output, "w") as f:
            f.write(doc)
    sys.stdout.write(doc if args.json else follow_text(res) + "\n")
    if not res.ok:
        print(f"shrm: follow: {res.message}", file=sys.stderr)
        return 1
    return 0
