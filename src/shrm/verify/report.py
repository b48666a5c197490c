"""The verification report: bounds, pass/fail, the ``shrm verify`` table and JSON document.

JSON keys are a public interface: later versions add keys, never rename them.
"""
import math
from dataclasses import dataclass

from ._quiet import notes_of

#: default bounds (m or rad; relative errors are dimensionless): shrm.tolerances
from ..tolerances import (DEFORMATION_TOL_DEFAULT, FORCE_TOL_DEFAULT, POSE_TOL_DEFAULT,  # noqa: F401
                          STIFFNESS_TOL_DEFAULT, TWIST_TOL_DEFAULT)


@dataclass(frozen=True)
class Bounds:
    """Largest accepted discrepancy of each compared quantity.

    pose : m and rad, platform positions/rotations and the closure residual (MuJoCo)
    twist : relative, end and module twists (MuJoCo)
    stiffness : relative (Frobenius), K (OpenSees)
    deformation : relative (2-norm), C W (OpenSees)
    force : relative (max-norm), leg and constraint forces (OpenSees)

    ``pose`` also bounds the distance of shrm's assembly modes to Bertini's.  ``mode_count``
    (a class constant, not a field: never tuned, not in the JSON bounds) is the number of
    modules whose mode counts may differ between shrm and Bertini: none.
    """

    mode_count = 0

    pose: float = POSE_TOL_DEFAULT
    twist: float = TWIST_TOL_DEFAULT
    stiffness: float = STIFFNESS_TOL_DEFAULT
    deformation: float = DEFORMATION_TOL_DEFAULT
    force: float = FORCE_TOL_DEFAULT

    def to_json(self):
        return dict(self.__dict__)


#: (engine, attribute, bound field, label) of every pass/fail check
CHECKS = (
    ("mujoco", "pose_error_max", "pose", "platform pose error, max over modules (m | rad)"),
    ("mujoco", "closure_residual", "pose", "loop-closure residual after settle (m)"),
    ("mujoco", "twist_error_rel", "twist", "end twist, relative error"),
    ("mujoco", "module_twist_error_rel", "twist", "module twists, max relative error"),
    ("opensees", "stiffness_error_rel", "stiffness", "stiffness K, relative Frobenius error"),
    ("opensees", "deformation_error_rel", "deformation", "deformation C W, relative error"),
    ("opensees", "leg_force_error_rel", "force", "active leg forces, relative error"),
    ("opensees", "constraint_force_error_rel", "force", "constraint forces, relative error"),
    ("bertini", "mode_count_mismatch", "mode_count", "modules whose mode count differs from shrm's"),
    ("bertini", "pose_error_max", "pose", "assembly modes, max distance to shrm's (m | rad)"),
)


@dataclass(frozen=True)
class VerifyReport:
    """Result of :func:`shrm.verify.verify_arm`.

    mujoco : MujocoCheck or None      (None when that engine was not run)
    opensees : OpenseesCheck or None
    bounds : Bounds
    title : str; n : int              the arm's title and number of modules
    bertini : BertiniCheck or None
    """

    mujoco: object
    opensees: object
    bounds: Bounds
    title: str
    n: int
    bertini: object = None

    def checks(self):
        """List of (engine, name, value, bound, ok, label) for the engines that ran."""
        out = []
        for engine, attr, bound, label in CHECKS:
            res = getattr(self, engine)
            if res is None:
                continue
            if getattr(res, attr) is None:  # nothing to compare (e.g. no constraint forces)
                continue
            v, b = float(getattr(res, attr)), float(getattr(self.bounds, bound))
            out.append((engine, attr, v, b, bool(v <= b), label))
        return out

    @property
    def notes(self):
        """What the engines said during the checks (warnings, messages), "<engine>: ..." each,
        MuJoCo's and OpenSees' then Bertini's; empty when they said nothing."""
        out = []
        for res in (self.mujoco, self.opensees):
            out += list(getattr(res, "notes", ()) or ())
        if self.bertini is not None and self.bertini.log:
            out += list(notes_of([self.bertini.log], "Bertini"))
        return tuple(out)

    @property
    def ok(self):
        """True when every discrepancy is within its bound."""
        return all(c[4] for c in self.checks())

    def to_json(self):
        """The ``shrm verify --json`` document as a dict."""
        return {
            "title": self.title,
            "n": self.n,
            "mujoco": None if self.mujoco is None else self.mujoco.to_json(),
            "opensees": None if self.opensees is None else self.opensees.to_json(),
            "bertini": None if self.bertini is None else self.bertini.to_json(),
            "bounds": self.bounds.to_json(),
            "checks": [{"engine": e, "name": a, "value": v if math.isfinite(v) else None, "bound": b, "ok": ok}
                       for e, a, v, b, ok, _ in self.checks()],
            "ok": self.ok,
            "notes": list(self.notes),
        }

    def to_text(self):
        """Human-readable table of discrepancies (and a few model facts)."""
        title = self.title or "arm"
        lines = [f"shrm verify: {title} ({self.n} module{'s' if self.n != 1 else ''})", ""]
        w = max(len(c[5]) for c in self.checks()) if self.checks() else 20
        lines.append(f"  {'engine':<9} {'quantity':<{w}}  {'value':>9}  {'bound':>7}")
        lines.append(f"  {'-' * 9} {'-' * w}  {'-' * 9}  {'-' * 7}")
        for e, _, v, b, ok, label in self.checks():
            lines.append(f"  {e:<9} {label:<{w}}  {v:9.2e}  {b:7.0e}  {'ok' if ok else 'EXCEEDS'}")
        mj, fe = self.mujoco, self.opensees
        if mj is not None:
            lines += ["", f"  MuJoCo: {mj.nq} qpos, {mj.nv} dofs, {mj.n_constraints} equality rows; seed "
                      f"perturbed by up to {mj.perturbation:g} per dof: residual {mj.initial_residual:.2e} m "
                      f"-> {mj.closure_residual:.2e} m in {mj.iterations} Gauss-Newton steps"]
        if fe is not None:
            lines += ["", f"  OpenSees: {fe.n_nodes} nodes, {fe.n_elements} beam-column elements; "
                      "deformation of o_n under the load:",
                      f"    {'':10} {'dx (mm)':>11} {'dy (mm)':>11} {'dz (mm)':>11} {'rx (mrad)':>11} "
                      f"{'ry (mrad)':>11} {'rz (mrad)':>11}"]
            for name, dev in (("shrm", fe.deformation_shrm), ("OpenSees", fe.deformation_fe)):
                lines.append(f"    {name:10} " + " ".join(f"{1e3 * x:11.6f}" for x in dev))
        if self.bertini is not None:
            lines += [""] + _bertini_lines(self.bertini)
        if self.notes:
            lines += ["", "  notes (what the engines said):"] + [f"    {t}" for t in self.notes]
        lines += ["", "result: " + ("ok, every discrepancy within its bound" if self.ok
                                    else "FAILED, a discrepancy exceeds its bound")]
        return "\n".join(lines)


def _bertini_lines(bt):
    """The Bertini part of :meth:`VerifyReport.to_text`: one row per module."""
    lines = [f"  Bertini {bt.version}: total-degree homotopy, {int(bt.paths.max())} paths per module, seed {bt.seed}; "
             f"a solution is real",
             f"  when |Im| <= {bt.imag_tol:g} of its size; shrm's modes against the real solutions:",
             f"    {'module':>6} {'modes shrm':>10} {'modes Bertini':>13} {'finite':>6} {'failed':>6} "
             f"{'max distance':>12} {'time (s)':>8}"]
    for i in range(len(bt.count_shrm)):
        flag = "" if bt.count_shrm[i] == bt.count_bertini[i] else "  COUNTS DIFFER"
        if not bt.count_certain[i]:
            flag += "  (shrm: count uncertain, near-singular)"
        lines.append(f"    {i + 1:>6} {bt.count_shrm[i]:>10} {bt.count_bertini[i]:>13} {bt.finite[i]:>6} "
                     f"{bt.failed[i]:>6} {bt.pose_error[i]:>12.2e} {bt.seconds[i]:>8.2f}{flag}")
    return lines
