"""Sub-commands ``shrm verify CONFIG`` and ``shrm export-mjcf CONFIG -o FILE``.

Engines are imported inside the handlers only.  ``verify`` exits 0 when every discrepancy
is within its bound and 1 otherwise; errors (bad config, missing engine) exit 2 through
:func:`shrm.cli.main`.
"""
import sys

from ..cliargs import positive_float
from ..tolerances import PERTURBATION_DEFAULT
from .report import (DEFORMATION_TOL_DEFAULT, FORCE_TOL_DEFAULT, POSE_TOL_DEFAULT, STIFFNESS_TOL_DEFAULT,
                     TWIST_TOL_DEFAULT)


def _cmd_verify(args):
    from ..io.config import load_config
    from ..progress import Progress
    from .run import ENGINES, verify_arm

    cfg = load_config(args.config)
    bar = Progress("verify", enabled=None if not args.json else False)
    engines = ENGINES if args.engine == "all" else (args.engine,)
    rep = verify_arm(cfg, pose_tol=args.pose_tol, twist_tol=args.twist_tol, stiffness_tol=args.stiffness_tol,
                     deformation_tol=args.deformation_tol, force_tol=args.force_tol, engines=engines,
                     perturbation=args.perturbation, seed=args.seed, progress=bar)
    bar.close()
    if args.json:
        from ..io.jsontext import dumps

        sys.stdout.write(dumps(rep.to_json()) + "\n")  # (strict: a figure that overflowed is one line, exit 2)
    else:
        print(rep.to_text())
    return 0 if rep.ok else 1


def _cmd_export_mjcf(args):
    from ..io.config import load_config
    from ..errors import ShrmError
    from ..arm.solve import solve_arm
    from .mjcf import solution_mjcf

    sol = solve_arm(load_config(args.config))
    model = solution_mjcf(sol)
    try:
        model.write(args.output)
    except OSError as e:
        raise ShrmError(f"{args.output}: cannot write: {e.strerror}") from None
    print(f"wrote {args.output}: {sol.config.n} modules, {len(model.keyframe)} qpos, keyframe 'shrm' = "
          "shrm's working pose")
    return 0


#: bounds and perturbations: finite numbers > 0 (shrm.cliargs)
_positive = positive_float()


def add_subcommands(subparsers):
    """Add ``verify`` and ``export-mjcf`` to the ``shrm`` parser's sub-parsers."""
    v = subparsers.add_parser("verify", help="check kinematics with MuJoCo, stiffness with OpenSees, "
                                             "assembly modes with Bertini")
    v.add_argument("config", help="TOML config file")
    v.add_argument("--json", action="store_true", help="print one JSON document")
    v.add_argument("--engine", choices=("all", "mujoco", "opensees", "bertini"), default="all",
                   help="run all three engines (default) or one")
    v.add_argument("--pose-tol", type=_positive, default=POSE_TOL_DEFAULT,
                   help="bound on platform pose errors, the closure residual and the distance "
                        "of shrm's modes to Bertini's, m or rad "
                        f"(default {POSE_TOL_DEFAULT:g})")
    v.add_argument("--twist-tol", type=_positive, default=TWIST_TOL_DEFAULT,
                   help=f"bound on relative twist errors (default {TWIST_TOL_DEFAULT:g})")
    v.add_argument("--stiffness-tol", type=_positive, default=STIFFNESS_TOL_DEFAULT,
                   help=f"bound on the relative Frobenius error of K (default {STIFFNESS_TOL_DEFAULT:g})")
    v.add_argument("--deformation-tol", type=_positive, default=DEFORMATION_TOL_DEFAULT,
                   help=f"bound on the relative error of C W (default {DEFORMATION_TOL_DEFAULT:g})")
    v.add_argument("--force-tol", type=_positive, default=FORCE_TOL_DEFAULT,
                   help=f"bound on relative leg/constraint force errors (default {FORCE_TOL_DEFAULT:g})")
    v.add_argument("--perturbation", type=_positive, default=PERTURBATION_DEFAULT,
                   help="MuJoCo seed perturbation per dof, m or rad (default 1e-3)")
    v.add_argument("--seed", type=int, default=0,
                   help="random seed of that perturbation and of Bertini's homotopy (default 0)")
    v.set_defaults(func=_cmd_verify)
    e = subparsers.add_parser("export-mjcf", help="write the arm's MuJoCo model (MJCF XML)")
    e.add_argument("config", help="TOML config file")
    e.add_argument("-o", "--output", required=True, help="output XML file")
    e.set_defaults(func=_cmd_export_mjcf)
