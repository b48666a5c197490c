"""``shrm ik CONFIG --target ... [--scene scene.toml] [--objective NAME[:WEIGHT[:PRIORITY]]]``:
:func:`~shrm.arm.redundancy.solve.arm_ik_redundant` from the command line (docs/redundancy.md).

Exit codes: 0 solved with the clearance (status "ok"); 1 not solved, the result printed all the
same and one line on stderr says why: "blocked" (the target cannot be reached with the
clearance: the closest clear pose is printed), "no_clearance" (no clear pose found: the
clearest pose that reaches the target), or the plain solve's status ("unreachable", ...);
2 bad input, one line on stderr.
"""
import sys

import numpy as np

from ...errors import ShrmError


def parse_objective(text, cfg=None):
    """(name or Objective, weight, priority) of ``NAME[=X,Y,Z][:WEIGHT[:PRIORITY]]``, or a
    ShrmError.  The statics objectives (:mod:`.objectives_statics`) are built from the config
    ``cfg`` (an ArmConfig): "deflection" and "leg_force" under its [load]; "stiffness" along
    ``=X,Y,Z`` (or six numbers, m_10), default the direction of the load's force."""
    from .objectives_statics import STATICS_OBJECTIVES, from_config

    parts = text.split(":")
    if len(parts) > 3 or not parts[0]:
        raise ShrmError(f"--objective: expected NAME[:WEIGHT[:PRIORITY]], got {text!r}")
    try:
        weight = float(parts[1]) if len(parts) > 1 else 1.0
        prio = int(parts[2]) if len(parts) > 2 else 0
    except ValueError:
        raise ShrmError(f"--objective: expected NAME[:WEIGHT[:PRIORITY]] (a number, an integer), got {text!r}") from None
    name, _, arg = parts[0].partition("=")
    if name not in STATICS_OBJECTIVES:
        return parts[0], weight, prio
    try:
        direction = [float(x) for x in arg.split(",")] if arg else None
    except ValueError:
        direction = []
    if direction is not None and (name != "stiffness" or len(direction) not in (3, 6)
                                  or not np.all(np.isfinite(direction)) or not np.any(direction)):
        raise ShrmError(f"--objective: expected stiffness=X,Y,Z or six numbers (a nonzero direction in m_10; the "
                        f"other objectives take none), got {text!r}")
    if cfg is None:
        raise ShrmError(f"--objective {name}: needs the arm's config (its [load])")
    return from_config(name, cfg, direction), weight, prio


def frames_json(arm, poses):
    """Every module's base_frame and platform_frame (4x4 lists, m_i0 -> m_10 and m_i1 -> m_10, m)."""
    from ..fk import arm_fk_modules

    f = arm_fk_modules(arm, np.asarray(poses, float)[None])
    return [{"base_frame": f.base2world[0, k].tolist(), "platform_frame": f.platform2world[0, k].tolist()}
            for k in range(arm.n)]


def redundant_json(res, target, arm):
    """The JSON document of a RedundantIK (``shrm ik --json`` with --scene or --objective): the
    result's pose (for "blocked" the closest clear pose) with every module's frames."""
    from ..ik_cli import ik_json

    doc = ik_json(res.ik, target, arm)
    doc.update(status=res.status, ok=res.ok, message=res.message, iterations_null_space=res.iterations,
               position_error=res.position_error, orientation_error=res.orientation_error,
               end={"position": res.end_pose[:3, 3].tolist(), "rotation": res.end_pose[:3, :3].tolist()},
               clearance=None if not np.isfinite(res.clearance) else res.clearance,
               clearance_before=None if not np.isfinite(res.clearance_before) else res.clearance_before,
               worst_pair=res.worst_pair, objectives_before=res.before, objectives_after=res.after,
               closest_steps=res.closest_steps, closest_start_error=None if res.closest_start_error is None else
               dict(zip(("position", "orientation"), res.closest_start_error)))
    for k, (m, fr) in enumerate(zip(doc["modules"], frames_json(arm, res.poses))):
        d = arm.modules[k].dof  # (an arm mixing dofs pads the rest of a row with NaN)
        m.update(legs=res.legs[k, :d].tolist(), pose=dict(zip(arm.modules[k].pose_names, res.poses[k, :d].tolist())),
                 pose_hint=[float(x) for x in res.poses[k, :d]], **fr)
    return doc


def redundant_text(res, arm):
    lines = [f"status: {res.status}" + (f" ({res.message})" if res.message else ""),
             f"position error {res.position_error:.3e} m, orientation error {res.orientation_error:.3e} rad",
             f"clearance {res.clearance:.6g} m (plain solve {res.clearance_before:.6g} m)"
             + (f", least at {res.worst_pair}" if res.worst_pair else ""),
             f"null-space steps: {res.iterations}" + (f", closest-clear-pose steps: {res.closest_steps}"
                                                       if res.closest_start_error is not None else "")]
    lines += [f"objective {k}: {res.before[k]:.6g} -> {res.after[k]:.6g}" for k in res.before]
    names = None
    for k, mod in enumerate(arm.modules):
        if mod.leg_names != names:  # (a header for each run of modules of one type)
            names = mod.leg_names
            lines.append("module " + " ".join(f"{n:>10s}" for n in names))
        lines.append(f"{k + 1:6d} " + " ".join(f"{r:10.6f}" for r in res.legs[k, :mod.dof]))
    return "\n".join(lines)


def cmd_ik_redundant(args, target, nominal, ik_opts):
    from ...io.config import load_config
    from ...scene import ArmBody, load_scene
    from .solve import arm_ik_redundant

    cfg = load_config(args.config)
    objectives = [parse_objective(t, cfg) for t in (args.objective or [])]
    scene = load_scene(args.scene) if args.scene is not None else None
    arm, legs, _, _ = nominal(args.config, args.engine)
    body = ArmBody.from_config(cfg, arm)
    opts = dict(ik_opts)
    if opts.pop("max_iter", None) is not None:
        opts["max_iter"] = args.max_iter  # (--max-iter caps the null-space steps here)
    res = arm_ik_redundant(arm, target, scene=scene, body=body, objectives=objectives, start=legs, **opts)
    if args.json:
        from ...io.jsontext import dumps
        sys.stdout.write(dumps(redundant_json(res, target, arm)) + "\n")
    else:
        print(redundant_text(res, arm))
    if not res.ok:
        print(f"shrm: ik: {res.message}", file=sys.stderr)
        return 1
    return 0
