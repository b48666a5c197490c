"""``verify_arm``: solve an arm with shrm and check it with MuJoCo, OpenSees and Bertini 2.

``ENGINES`` are what ``engines=`` and ``shrm verify --engine all`` run: all three.  Bertini
belongs to ``all`` because it is fast: 0.4-0.7 s per module, about 2 s of the paper arm's
3.5 s verify (MuJoCo and OpenSees 1.3 s, once the compiled kernels are cached).
"""
from ..io.config import ArmConfig
from ..errors import ShrmError
from ..tolerances import PERTURBATION_DEFAULT
from ..arm.solve import ArmSolution, solve_arm
from .report import (DEFORMATION_TOL_DEFAULT, FORCE_TOL_DEFAULT, POSE_TOL_DEFAULT, STIFFNESS_TOL_DEFAULT,
                     TWIST_TOL_DEFAULT, Bounds, VerifyReport)

ENGINES = ("mujoco", "opensees", "bertini")


def verify_arm(arm, *, pose_tol=POSE_TOL_DEFAULT, twist_tol=TWIST_TOL_DEFAULT,
               stiffness_tol=STIFFNESS_TOL_DEFAULT, deformation_tol=DEFORMATION_TOL_DEFAULT,
               force_tol=FORCE_TOL_DEFAULT, engines=ENGINES, perturbation=PERTURBATION_DEFAULT, seed=0,
               progress=None):
    """Check an arm's kinematics (MuJoCo), stiffness (OpenSees) and assembly modes (Bertini) against shrm.

    Parameters
    ----------
    arm : ArmConfig or ArmSolution   solved with :func:`shrm.solve_arm` if a config
    pose_tol : float        bound on platform pose errors, the closure residual and the
                            distance of shrm's assembly modes to Bertini's (m, rad)
    twist_tol : float       bound on relative end/module twist errors
    stiffness_tol : float   bound on the relative Frobenius error of K
    deformation_tol : float bound on the relative error of C W
    force_tol : float       bound on the relative leg and constraint force errors
    engines : sequence      any of "mujoco", "opensees", "bertini" (default: all three)
    perturbation : float    MuJoCo seed perturbation per dof (m or rad)
    seed : int              seed of that perturbation, and Bertini's random seed
    progress : callable(done, total) or None

    Returns
    -------
    VerifyReport   (``.ok`` tells whether every bound holds)
    """
    engines = tuple(engines)
    bad = [e for e in engines if e not in ENGINES]
    if bad or not engines:
        raise ShrmError(f"verify: unknown engine {bad[0] if bad else None!r} (choose from {', '.join(ENGINES)})")
    if isinstance(arm, ArmConfig):
        sol = solve_arm(arm)
    elif isinstance(arm, ArmSolution):
        sol = arm
    else:
        raise ShrmError(f"verify: expected an ArmConfig or ArmSolution, got {type(arm).__name__}")
    steps = {"mujoco": 2, "opensees": 7, "bertini": sol.config.n}
    total = sum(steps[e] for e in engines)
    done = 0

    def sub(offset):
        if progress is None:
            return None
        return lambda d, t: progress(offset + d, total)

    mj = fe = None
    if "mujoco" in engines:
        from .mujoco_check import check_mujoco

        mj = check_mujoco(sol, perturbation=perturbation, seed=seed, progress=sub(done))
        done += steps["mujoco"]
    if "opensees" in engines:
        from .opensees_check import check_opensees

        fe = check_opensees(sol, progress=sub(done))
        done += steps["opensees"]
    bt = None
    if "bertini" in engines:
        from .bertini_check import check_bertini

        bt = check_bertini(sol, seed=seed, progress=sub(done))
    bounds = Bounds(pose=pose_tol, twist=twist_tol, stiffness=stiffness_tol, deformation=deformation_tol,
                    force=force_tol)
    return VerifyReport(mujoco=mj, opensees=fe, bounds=bounds, title=sol.config.title, n=sol.config.n,
                        bertini=bt)
