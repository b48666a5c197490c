"""Kinematics and velocity of an arm checked with MuJoCo (closed loops by equality constraints).

Method
    1. Build the MJCF of :mod:`shrm.verify.mjcf` and load it.
    2. Seed qpos with shrm's working pose (keyframe ``shrm``, same assembly branch), then
       perturb every dof by a uniform random amount in [-perturbation, perturbation]
       (rad or m) so that MuJoCo, not the seed, closes the loops.
    3. Settle: Gauss-Newton on MuJoCo's own equality-constraint residuals ``efc_pos`` (the
       connect gaps, m, and the leg-lock offsets, m) with their Jacobian ``efc_J``, both from
       ``mj_fwdPosition``; the step is applied with ``mj_integratePos`` (quaternion-aware).
    4. Compare every module's platform frame (MuJoCo's ``xpos``/``xmat``, m_10) with shrm's
       :class:`~shrm.arm.ArmFrames`.
    5. Velocity: at the settled configuration solve ``efc_J qvel = b`` (b = 0 on the connect
       rows, the leg rates on the lock rows) for every joint rate, then take the terminal
       platform's twist from ``mj_jacBody`` (v at o_n and omega, m_10) and each module's
       twist relative to its base from ``mj_jac`` (v at o_i, in m_i0), and compare with shrm.

MuJoCo's warnings go to a hook of ours (not to stderr, nor to ``MUJOCO_LOG.TXT`` in the
working directory) and whatever it prints is captured (:mod:`._quiet`); both become the
check's ``notes``, or part of the error message when the check fails.  A model MuJoCo
cannot compile, and its fatal errors, are ShrmErrors.

Frames, units and twist ordering: :mod:`shrm.conventions`.
"""
import contextlib
import re
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ..tolerances import CLOSURE_TOL_DEFAULT, PERTURBATION_DEFAULT, SETTLE_MAX_ITER_DEFAULT
from ._engines import import_mujoco
from ._quiet import engine_output, notes_of, with_notes
from .mjcf import solution_mjcf

#: defaults of the settle (keyword arguments everywhere below): shrm.tolerances
MAX_ITER_DEFAULT = SETTLE_MAX_ITER_DEFAULT


@dataclass(frozen=True)
class MujocoCheck:
    """MuJoCo against shrm for one arm.

    position_error : (n,)      |o_i(MuJoCo) - o_i(shrm)| in m_10 (m)
    rotation_error : (n,)      angle of R_i1(MuJoCo)^T R_i1(shrm) (rad)
    pose_error_max : float     max of both over all modules (m or rad)
    end_position_error, end_rotation_error : float   the terminal platform's (m, rad)
    initial_residual : float   max |efc_pos| at the perturbed seed (m)
    closure_residual : float   max |efc_pos| after the settle (m)
    iterations : int           Gauss-Newton steps taken
    perturbation : float       seed perturbation bound (m or rad per dof)
    end_twist_mujoco, end_twist_shrm : (6,)   [v_on; omega] in m_10 (m/s, rad/s)
    twist_error_rel : float    |end twist difference| / |shrm end twist|
    module_twist_error_rel : float   the same, max over modules, for module twists (m_i0, o_i)
    velocity_residual : float  max |efc_J qvel - b| (m/s)
    nq, nv, n_constraints : int   sizes of the MuJoCo model (qpos, dofs, equality rows)
    notes : tuple of str       MuJoCo's warnings and output during the check, "MuJoCo: ..."
    """

    position_error: np.ndarray
    rotation_error: np.ndarray
    pose_error_max: float
    end_position_error: float
    end_rotation_error: float
    initial_residual: float
    closure_residual: float
    iterations: int
    perturbation: float
    end_twist_mujoco: np.ndarray
    end_twist_shrm: np.ndarray
    twist_error_rel: float
    module_twist_error_rel: float
    velocity_residual: float
    nq: int
    nv: int
    n_constraints: int
    notes: tuple = ()

    def to_json(self):
        """Plain-Python dict (the ``mujoco`` section of ``shrm verify --json``)."""
        return {
            "pose_error_max": self.pose_error_max,
            "position_error_max": float(np.max(self.position_error)),
            "rotation_error_max": float(np.max(self.rotation_error)),
            "end_position_error": self.end_position_error,
            "end_rotation_error": self.end_rotation_error,
            "position_error": self.position_error.tolist(),
            "rotation_error": self.rotation_error.tolist(),
            "initial_residual": self.initial_residual,
            "closure_residual": self.closure_residual,
            "iterations": self.iterations,
            "perturbation": self.perturbation,
            "twist_error_rel": self.twist_error_rel,
            "module_twist_error_rel": self.module_twist_error_rel,
            "velocity_residual": self.velocity_residual,
            "end_twist_mujoco": self.end_twist_mujoco.tolist(),
            "end_twist_shrm": self.end_twist_shrm.tolist(),
            "nq": self.nq, "nv": self.nv, "n_constraints": self.n_constraints,
            "notes": list(self.notes),
        }


def rotation_angle(Ra, Rb):
    """Angle (rad) of Ra^T Rb, accurate near 0: |Ra - Rb|_F = 2 sqrt(2) sin(angle / 2)."""
    s = np.linalg.norm(np.asarray(Ra) - np.asarray(Rb)) / (2.0 * np.sqrt(2.0))
    return float(2.0 * np.arcsin(min(s, 1.0)))


def rel_error(a, b):
    """|a - b| / |b| (2-norms); |a - b| when b = 0."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    nb = np.linalg.norm(b)
    d = np.linalg.norm(a - b)
    return float(d / nb) if nb > 0 else float(d)


def _equality_rows(mujoco, m, d):
    """Residuals (k,) and Jacobian (k, nv) of the equality rows of MuJoCo's constraint set."""
    nefc = d.nefc
    rows = np.flatnonzero(d.efc_type[:nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY)
    J = np.asarray(d.efc_J).reshape(-1)[: nefc * m.nv].reshape(nefc, m.nv)  # dense (MJCF option)
    return np.array(d.efc_pos[rows]), J[rows], rows


def settle(m, d, qpos, *, tol=CLOSURE_TOL_DEFAULT, max_iter=MAX_ITER_DEFAULT):
    """Gauss-Newton on the equality residuals, from ``qpos`` (nq,).  Updates ``d`` in place.

    Each step solves min |J dq + r| (least squares, minimum norm) with MuJoCo's ``efc_J`` and
    moves qpos by ``mj_integratePos``.  Returns (initial residual, final residual, steps),
    residuals as max |efc_pos| (m).  Raises ShrmError when tol is not met in max_iter steps.
    """
    mujoco = import_mujoco()
    d.qpos[:] = qpos
    mujoco.mj_fwdPosition(m, d)
    r, J, _ = _equality_rows(mujoco, m, d)
    r0 = float(np.max(np.abs(r)))
    it = 0
    while not np.max(np.abs(r)) <= tol:
        if not np.all(np.isfinite(r)):
            raise ShrmError(f"MuJoCo settle: the closure residual is not finite after {it} Gauss-Newton "
                            "steps; the model overflows (check the modules' sizes and legs)")
        if it >= max_iter:
            raise ShrmError(f"MuJoCo settle: closure residual {np.max(np.abs(r)):.3g} m after "
                            f"{max_iter} Gauss-Newton steps (tol {tol:.3g} m): the arm is near a singular "
                            "pose, or too large for this absolute tolerance; verify it with --engine opensees "
                            "or bertini")
        dq = -np.linalg.lstsq(J, r, rcond=None)[0]
        q = np.array(d.qpos)
        mujoco.mj_integratePos(m, q, dq, 1.0)
        d.qpos[:] = q
        mujoco.mj_fwdPosition(m, d)
        r, J, _ = _equality_rows(mujoco, m, d)
        it += 1
    return r0, float(np.max(np.abs(r))), it


def joint_rates(mujoco, m, d, rates_by_joint):
    """Every joint rate qvel (nv,) from the active leg rates, by the constraint Jacobian.

    rates_by_joint : dict  slide joint name -> leg rate (m/s).  The connect rows get zero
    velocity (the loops stay closed); each lock row m{i}_lock{j} gets its leg's rate.
    Returns (qvel, residual max |J qvel - b|).
    """
    _, J, rows = _equality_rows(mujoco, m, d)
    b = np.zeros(rows.size)
    for k, row in enumerate(rows):
        eq = d.efc_id[row]
        if m.eq_type[eq] == mujoco.mjtEq.mjEQ_JOINT:
            b[k] = rates_by_joint[mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, m.eq_obj1id[eq])]
    qvel = np.linalg.solve(J, b)
    return qvel, float(np.max(np.abs(J @ qvel - b)))


def _point_jacobian(mujoco, m, d, body, point):
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jac(m, d, jp, jr, np.asarray(point, float), body)
    return np.vstack([jp, jr])


#: said once after MuJoCo's inertia warnings: why they do not touch this check
INERTIA_NOTE = ("MuJoCo: (the inertia warning concerns MuJoCo's mass matrix: the bodies' masses follow the "
                "module sizes, and modules of very different sizes make it ill-conditioned; the settle and "
                "the twists use the constraint rows only, no masses)")


def _warning_text(msg):
    """MuJoCo's warning text without its trailing simulation time (always 0 here)."""
    return re.sub(r"\s*Time = [-+0-9.e]+\.?\s*$", "", str(msg))


def _notes(log):
    notes = notes_of(log, "MuJoCo")
    if any("Inertia matrix" in t for t in notes):
        notes += (INERTIA_NOTE,)
    return notes


@contextlib.contextmanager
def _quiet_mujoco(mujoco, log):
    """MuJoCo's warnings (through its user warning hook: neither printed nor written to
    MUJOCO_LOG.TXT) and whatever it prints go to ``log``; its fatal errors and failed linear
    algebra on its rows become ShrmErrors, and an error raised inside gets the notes."""
    prev = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda msg: log.append(f"WARNING: {_warning_text(msg)}\n"))
    try:
        with engine_output(log):
            yield
    except mujoco.FatalError as e:
        raise ShrmError(with_notes(f"MuJoCo: {' '.join(str(e).split())}", notes_of(log, "MuJoCo"))) from None
    except np.linalg.LinAlgError as e:
        raise ShrmError(with_notes(f"MuJoCo: the constraint rows cannot be solved ({e}); the arm is at or "
                                   "near a singular configuration", notes_of(log, "MuJoCo"))) from None
    except ShrmError as e:
        if not notes_of(log, "MuJoCo"):
            raise
        raise ShrmError(with_notes(str(e), notes_of(log, "MuJoCo"))) from None
    finally:
        mujoco.set_mju_user_warning(prev)


def load_model(mujoco, model):
    """Compile an :class:`~.mjcf.ArmMjcf` (MjModel); a model MuJoCo rejects is a ShrmError
    naming the body and its module."""
    try:
        return mujoco.MjModel.from_xml_string(model.xml)
    except ValueError as e:
        lines = [t.strip() for t in str(e).splitlines() if t.strip()]
        what = lines[0].removeprefix("Error:").strip() if lines else "unknown error"
        body = re.search(r"Element name '(m(\d+)_\w+)'", str(e))
        where = f" (body {body.group(1)})" if body else ""
        module = f"the sizes and legs of module {body.group(2)}" if body else "the modules' sizes and legs"
        raise ShrmError(f"MuJoCo cannot compile the arm's model: {what}{where}; its masses and inertias follow "
                        f"the module sizes: check {module}, or verify with --engine opensees or bertini") from None


def check_mujoco(sol, *, perturbation=PERTURBATION_DEFAULT, seed=0, tol=CLOSURE_TOL_DEFAULT,
                 max_iter=MAX_ITER_DEFAULT, progress=None):
    """Settle the arm's MuJoCo model from shrm's working pose and compare poses and twists.

    Parameters
    ----------
    sol : ArmSolution            from :func:`shrm.solve_arm`
    perturbation : float         seed perturbation bound per dof (m or rad)
    seed : int                   seed of the perturbation's random generator
    tol, max_iter                settle tolerance (m) and Gauss-Newton step cap
    progress : callable(done, total) or None

    Returns
    -------
    MujocoCheck   (``notes``: MuJoCo's warnings and output, if any)

    Raises
    ------
    ShrmError     the model does not compile or settle, or MuJoCo fails; the message ends
                  with MuJoCo's warnings when it gave any
    """
    mujoco = import_mujoco()
    model = solution_mjcf(sol)
    log = []
    with _quiet_mujoco(mujoco, log):
        m, d, r0, r1, it = _settled(mujoco, model, sol, perturbation, seed, tol, max_iter)
    if progress is not None:
        progress(1, 2)
    with _quiet_mujoco(mujoco, log):
        pos_err, rot_err, end_mj, mod_err, vres = _compare(mujoco, m, d, model, sol)
    if progress is not None:
        progress(2, 2)
    end_shrm = np.asarray(sol.velocity.end_twist)
    return MujocoCheck(
        position_error=pos_err, rotation_error=rot_err,
        pose_error_max=float(max(pos_err.max(), rot_err.max())),
        end_position_error=float(pos_err[-1]), end_rotation_error=float(rot_err[-1]),
        initial_residual=r0, closure_residual=r1, iterations=it, perturbation=float(perturbation),
        end_twist_mujoco=end_mj, end_twist_shrm=end_shrm, twist_error_rel=rel_error(end_mj, end_shrm),
        module_twist_error_rel=float(mod_err), velocity_residual=vres, nq=int(m.nq), nv=int(m.nv),
        n_constraints=int(d.nefc), notes=_notes(log))


def _settled(mujoco, model, sol, perturbation, seed, tol, max_iter):
    """Steps 1-3: (MjModel, MjData at the settled pose, initial residual, final residual, steps)."""
    m = load_model(mujoco, model)
    if mujoco.mj_isSparse(m):
        raise ShrmError("MuJoCo model uses a sparse constraint Jacobian; the MJCF asks for dense")
    d = mujoco.MjData(m)
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)]
    if names != [nm for nm, _ in model.joints]:
        raise ShrmError("MJCF joint order differs from MuJoCo's qpos order")
    rng = np.random.default_rng(seed)
    q = np.array(m.key_qpos[0])
    mujoco.mj_integratePos(m, q, rng.uniform(-perturbation, perturbation, m.nv), 1.0)
    r0, r1, it = settle(m, d, q, tol=tol, max_iter=max_iter)
    return m, d, r0, r1, it


def _compare(mujoco, m, d, model, sol):
    """Steps 4-5: position and rotation errors (n,), MuJoCo's end twist (6,), the largest
    relative module twist error and the velocity residual."""
    n = sol.poses.shape[0]
    P = sol.frames.platform2world
    pos_err, rot_err = np.zeros(n), np.zeros(n)
    plat = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"m{k + 1}_platform") for k in range(n)]
    base = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"m{k + 1}_base") for k in range(n)]
    for k in range(n):
        pos_err[k] = np.linalg.norm(d.xpos[plat[k]] - P[k, :3, 3])
        rot_err[k] = rotation_angle(d.xmat[plat[k]].reshape(3, 3), P[k, :3, :3])

    rates = np.asarray(sol.rates, float)
    qvel, vres = joint_rates(mujoco, m, d, dict(zip(model.leg_joints, rates[sol.arm.leg_mask])))
    Jend = _point_jacobian(mujoco, m, d, plat[-1], d.xpos[plat[-1]])
    end_mj = Jend @ qvel
    mod_err = 0.0
    for k in range(n):
        o = d.xpos[plat[k]]
        Jrel = _point_jacobian(mujoco, m, d, plat[k], o) - _point_jacobian(mujoco, m, d, base[k], o)
        R0 = d.xmat[base[k]].reshape(3, 3)
        tw = Jrel @ qvel
        tw = np.concatenate([R0.T @ tw[:3], R0.T @ tw[3:]])
        mod_err = max(mod_err, rel_error(tw, sol.velocity.module_twists[k]))
    return pos_err, rot_err, end_mj, mod_err, vres
