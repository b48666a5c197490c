"""Sub-command ``shrm ik CONFIG --target X Y Z [--rpy R P Y] [--json]`` (plugin of :mod:`shrm.cli`).

The arm's inverse kinematics (:func:`shrm.arm.ik.arm_ik`) for one end target in the base frame
m_10, from the config's legs and working modes.  ``--target`` is o_n (m); ``--rpy`` adds the
end rotation R(m_10 <- m_n1) = Rz(yaw) Ry(pitch) Rx(roll) (degrees, fixed axes x, y, z of
m_10; :func:`shrm.arm.path.targets.rpy_rotation`); without it the target is a position only.

Exit codes: 0 solved (status ok); 1 not solved (unreachable, at a stroke limit, singular, or
out of iterations: the closest pose found and its status are printed as for a solution, and
one line on stderr says why); 2 bad input (config, option), one line on stderr.
"""
import sys

import numpy as np

from ..cliargs import finite_float, positive_float, positive_int
from ..engine import ENGINES

#: exit code of a target the IK did not reach (its result is still printed)
EXIT_NOT_SOLVED = 1
#: the largest --max-iter
MAX_ITER_MAX = 10**6


def add_ik_options(p):
    """The options passed to every arm_ik call (``shrm ik``, ``shrm path``)."""
    p.add_argument("--tol-position", type=positive_float(), default=None, metavar="M",
                   help="position tolerance (m; default: arm_ik's)")
    p.add_argument("--tol-orientation", type=positive_float(), default=None, metavar="RAD",
                   help="orientation tolerance (rad; default: arm_ik's)")
    p.add_argument("--max-iter", type=positive_int(MAX_ITER_MAX), default=None, metavar="N",
                   help="iteration cap of every IK solve (default: arm_ik's)")
    p.add_argument("--engine", choices=ENGINES, default=None, help="engine (default auto)")


def ik_options(args):
    """The arm_ik keywords of the parsed options of :func:`add_ik_options`."""
    given = dict(tol_position=args.tol_position, tol_orientation=args.tol_orientation, max_iter=args.max_iter)
    return dict({k: v for k, v in given.items() if v is not None}, engine=args.engine)  # None: arm_ik's default


def add_subcommands(subparsers):
    p = subparsers.add_parser("ik", help="inverse kinematics of the arm for one end position or pose (m_10)")
    p.add_argument("config", help="TOML config file (start: its legs and working modes)")
    p.add_argument("--target", type=finite_float, nargs=3, required=True, metavar=("X", "Y", "Z"),
                   help="end position o_n in the base frame m_10 (m)")
    p.add_argument("--rpy", type=finite_float, nargs=3, metavar=("R", "P", "Y"),
                   help="end rotation Rz(yaw) Ry(pitch) Rx(roll) in m_10 (degrees; default: position only)")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.add_argument("--scene", metavar="TOML", default=None,
                   help="obstacles and margin (docs/redundancy.md): the solution keeps the clearance")
    p.add_argument("--objective", action="append", default=None, metavar="NAME[:WEIGHT[:PRIORITY]]",
                   help="secondary objective in the task's null space (strokes, singularity, shape); repeatable")
    add_ik_options(p)
    p.set_defaults(func=cmd_ik)


def nominal(config, engine=None):
    """The solved config (:func:`shrm.solve_arm`): its Arm, legs (n, 3) m, working poses (n, 3)
    and end pose (4, 4) at the config's legs."""
    from ..io.config import load_config
    from .solve import solve_arm

    sol = solve_arm(load_config(config), engine=engine)
    return sol.arm, sol.legs, sol.poses, sol.frames.platform2world[-1]


def _target(args):
    from .path.targets import pose_matrix, rpy_rotation

    p = np.array(args.target, float)
    if args.rpy is None:
        return p
    return pose_matrix(p, rpy_rotation(np.deg2rad(args.rpy)))


def restart_note(res):
    """One line when the result comes from a restart (its legs are not near the config's), else None."""
    if not bool(res.restarted):
        return None
    return ("the solve from the config's legs did not reach the target; this result comes from a restart "
            "(another start within the strokes), every module checked against its working mode"
            if res.branch == "working" else
            "the solve from the config's legs did not reach the target; this result comes from a restart "
            "(another start within the strokes)")


def _checked(res):
    """True when the result's modules were checked against their working modes (a reached
    target under branch "working")."""
    from .ik import OK, OTHER_BRANCH

    return res.branch == "working" and int(res.status) in (OK, OTHER_BRANCH)


def _pose_hint(res, k, arm):
    """Module k's pose as a config ``pose_hint`` (its type's pose coordinates, in their units)."""
    return [float(x) for x in res.poses[k, :arm.modules[k].dof]]


def ik_json(res, target, arm):
    """The JSON document of an ArmIK of one target (legs, poses, end pose, status, errors, branch)
    of ``arm`` (each module's pose under its type's ``pose_names``).

    Every module carries ``pose_hint`` (its pose, the config key that makes ``shrm solve`` put
    it in this mode) and ``working_branch`` (False: not its configured working mode at these
    legs; None where not checked: a target not reached, or branch "tracked");
    ``other_branch_modules`` lists the False ones (1-based); ``base_frame`` and
    ``platform_frame`` are its frames (4x4, m_i0 -> m_10 and m_i1 -> m_10, m), as ``shrm solve
    --json`` gives them.  On an arm mixing dofs a module lists its own legs and pose only (no
    padding)."""
    from .ik import OK, STATUS_NAMES

    R = res.end_pose[:3, :3]
    pose = target.ndim == 2
    other = np.asarray(res.other_branch, bool)
    return {"status": STATUS_NAMES[int(res.status)], "ok": bool(int(res.status) == OK),
            "branch": res.branch, "restarted": bool(res.restarted), "restart_note": restart_note(res),
            "other_branch_modules": [int(k) + 1 for k in np.flatnonzero(other)],
            "target": {"position": (target[:3, 3] if pose else target).tolist(),
                       "rotation": target[:3, :3].tolist() if pose else None},
            "position_error": float(res.position_error), "orientation_error": float(res.orientation_error),
            "iterations": int(res.iterations), "engine": res.engine,
            "singular_module": None if int(res.singular_module) < 0 else int(res.singular_module) + 1,
            "end": {"position": res.end_pose[:3, 3].tolist(), "rotation": R.tolist()},
            "modules": [{"index": k + 1, "legs": res.legs[k, :d].tolist(), "at_limit": res.at_limit[k, :d].tolist(),
                         "pose": dict(zip(arm.modules[k].pose_names, res.poses[k, :d].tolist())),
                         "pose_hint": _pose_hint(res, k, arm),
                         "working_branch": (not bool(other[k])) if _checked(res) else None,
                         "sigma_min": float(res.sigma_min[k]), **fr}
                        for (k, d), fr in zip(enumerate(arm.dofs), _frames(arm, res.poses))]}


def _frames(arm, poses):
    """Every module's base_frame and platform_frame at poses (n, dof) (4x4 lists, m_i0 -> m_10 and
    m_i1 -> m_10, m; None where the poses have no frames)."""
    from ..errors import ShrmError
    from .redundancy.cli import frames_json

    try:
        return frames_json(arm, poses)
    except (ShrmError, ValueError, FloatingPointError):
        return [{"base_frame": None, "platform_frame": None}] * arm.n


def ik_text(res, target, arm):
    """The tables of ``shrm ik`` (text) of ``arm``: each module's legs and pose under its type's
    names (a heading wherever the names change from the module below)."""
    from .ik import STATUS_NAMES

    kind = "pose" if target.ndim == 2 else "position"
    p = target[:3, 3] if target.ndim == 2 else target
    e = res.end_pose[:3, 3]
    lines = [f"target {kind}: o_n = ({p[0]:.6f}, {p[1]:.6f}, {p[2]:.6f}) m in m_10",
             f"status: {STATUS_NAMES[int(res.status)]} after {int(res.iterations)} iterations (engine {res.engine})"
             + (", restarted" if bool(res.restarted) else ""),
             f"position error {float(res.position_error):.3e} m, orientation error "
             f"{float(res.orientation_error):.3e} rad",
             f"end o_n = ({e[0]:.6f}, {e[1]:.6f}, {e[2]:.6f}) m"]
    heading = None
    for k in range(res.legs.shape[0]):
        mod = arm.modules[k]
        if _heading(mod) != heading:
            heading = _heading(mod)
            lines.append(heading)
        lines.append(_row(res, k, mod))
    note = restart_note(res)
    if note:
        lines.append(f"note: {note}")
    if np.any(res.other_branch):
        mods = [int(k) + 1 for k in np.flatnonzero(res.other_branch)]
        lines.append(f"note: module(s) {', '.join(map(str, mods))} are not in their configured working mode at these "
                     "legs; with these legs, the pose_hint (the module's pose coordinates, in m and rad) below makes "
                     "'shrm solve' give this pose:")
        lines += [f"  module {k}: pose_hint = {_pose_hint(res, k - 1, arm)}" for k in mods]
    return "\n".join(lines)


def _heading(module):
    """The table heading of modules of ``module``'s type: its legs (m), its pose coordinates
    (lengths in m, angles in deg)."""
    pose = [f"{n} ({'m' if u == 'm' else 'deg'})" for n, u in zip(module.pose_names, module.pose_units)]
    return ("module" + "".join(f" {f'{n} (m)':>10s}" for n in module.leg_names)
            + "".join(f" {h:>12s}" for h in pose) + "  sigma_min  branch   at limit")


def _row(res, k, module):
    """The table row of module k (0-based) of an ArmIK: its own legs and pose (no padding)."""
    d = module.dof
    lim = ",".join(module.leg_names[j] for j in np.flatnonzero(res.at_limit[k, :d])) or "-"
    br = "other" if bool(res.other_branch[k]) else ("working" if _checked(res) else
                                                    ("tracked" if res.branch == "tracked" else "-"))
    pose = [f"{x:12.6f}" if u == "m" else f"{np.rad2deg(x):12.4f}" for x, u in zip(res.poses[k], module.pose_units)]
    return (f"{k + 1:6d} " + " ".join(f"{r:10.6f}" for r in res.legs[k, :d]) + " " + " ".join(pose)
            + f" {float(res.sigma_min[k]):10.3e}  {br:8s} {lim}")


def _miss(res):
    """The closest pose's distance from the target: position, and orientation where it counts."""
    text = f"{float(res.position_error):.4g} m"
    if float(res.orientation_error) > 0:
        text += f" and {float(res.orientation_error):.4g} rad"
    return text


def why_not(res):
    """One line: why an ArmIK of one target is not a solution."""
    from .ik import AT_LIMIT, MAX_ITER, OTHER_BRANCH, SINGULAR, STATUS_NAMES, UNREACHABLE

    s = int(res.status)
    if s == UNREACHABLE:
        return f"the target is unreachable: the closest pose found is {_miss(res)} from it"
    if s == OTHER_BRANCH:
        mods = ", ".join(str(int(k) + 1) for k in np.flatnonzero(res.other_branch))
        return (f"the target is reached only with module(s) {mods} outside their configured working mode (no start "
                "tried reached it on the working branch); the pose hints printed reproduce this pose")
    if s == AT_LIMIT:
        held = [f"module {k + 1} r{j + 1}" for k, j in np.argwhere(res.at_limit)]
        return f"legs held at their stroke limits block the target ({', '.join(held) or 'none named'})"
    if s == SINGULAR:
        k = int(res.singular_module)
        return f"a step would take module {k + 1} through a singularity (sigma_min {float(res.refused_sigma_min):.3g})"
    if s == MAX_ITER:
        return f"no convergence within {int(res.iterations)} iterations ({_miss(res)} off)"
    return f"status {STATUS_NAMES[s]}"


def cmd_ik(args):
    from .ik import OK, arm_ik

    if args.scene is not None or args.objective:
        from .redundancy.cli import cmd_ik_redundant
        return cmd_ik_redundant(args, _target(args), nominal, ik_options(args))
    target = _target(args)
    arm, legs, poses, _ = nominal(args.config, args.engine)
    res = arm_ik(arm, target, legs, start_poses=poses, branch="working", **ik_options(args))
    if args.json:
        from ..io.jsontext import dumps
        sys.stdout.write(dumps(ik_json(res, target, arm)) + "\n")
    else:
        print(ik_text(res, target, arm))
    if int(res.status) != OK:
        print(f"shrm: ik: {why_not(res)}", file=sys.stderr)
        return EXIT_NOT_SOLVED
    return 0
