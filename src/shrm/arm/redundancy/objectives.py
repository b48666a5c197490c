"""Secondary objectives of :func:`~shrm.arm.redundancy.solve.arm_ik_redundant`: a value to
lower and its gradient with respect to the leg lengths (n, dof), each on the module interface.

Each objective's ``measure`` is the number users read (docs/redundancy.md); its ``value`` is
what the solver lowers (the measure, or minus it where larger is better).
"""
import numpy as np

from ...errors import ShrmError
from ...tolerances import REDUNDANCY_FD_STEP

#: m per m of module size: the central-difference step of the pose derivatives below
_H = REDUNDANCY_FD_STEP


def pose_rates(arm, poses):
    """d pose / d legs (n, dof, dof) of every module at poses (n, dof): the inverse of the
    central difference of its exact IK (:meth:`~shrm.modules.base.ModuleType.ik`); a module of
    fewer coordinates than the arm's dof (an arm mixing dofs) fills its own block, zeros the rest."""
    n, dof = arm.n, arm.dof
    out = np.zeros((n, dof, dof))
    for k, m in enumerate(arm.modules):
        d = m.dof
        h = _H * np.where(m.pose_is_length, float(m.size), 1.0)
        step = np.eye(d) * h
        p = poses[k, :d]
        dr = (np.asarray(m.ik(p + step), float) - np.asarray(m.ik(p - step), float)) / (2 * h[:, None])  # (d, d)
        out[k, :d, :d] = np.linalg.inv(dr.T)
    return out


class Objective:
    """A secondary objective: ``name``, ``measure(arm, legs, poses)`` (float), ``better``
    ("lower" or "higher"), ``value`` (lowered) and ``gradient`` (n, dof) of the value."""

    name = ""
    better = "lower"

    def value(self, arm, legs, poses):
        m = self.measure(arm, legs, poses)
        return m if self.better == "lower" else -m


class StrokeCentring(Objective):
    """The mean of ((r - c) / h)^2 over every leg: c the middle of its stroke and h its half
    stroke (an arm without strokes: c its nominal leg, h a fifth of it)."""

    name = "strokes"

    def _centre(self, arm):
        """(c, h) (n, dof) m, kept on the (frozen) arm."""
        kept = arm.__dict__.get("_stroke_centre")
        if kept is not None:
            return kept
        lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
        if np.all(np.isfinite(hi[arm.leg_mask])):  # (an arm mixing dofs pads with NaN)
            out = 0.5 * (lo + hi), 0.5 * (hi - lo)
        elif arm.legs is None:
            raise ShrmError("arm_ik_redundant: objective 'strokes' needs strokes or nominal legs (arm.legs)")
        else:
            out = np.asarray(arm.legs, float), 0.2 * np.asarray(arm.legs, float)
        for a in out:
            a.flags.writeable = False
        object.__setattr__(arm, "_stroke_centre", out)
        return out

    def measure(self, arm, legs, poses):
        c, h = self._centre(arm)
        return _mean_legs(arm, ((legs - c) / h) ** 2)

    def gradient(self, arm, legs, poses):
        c, h = self._centre(arm)
        return _legs_only(arm, 2.0 * (legs - c) / h ** 2 / _count(arm, legs))


class ReferenceShape(Objective):
    """The mean of ((r - r_ref) / L)^2 over every leg: r_ref (n, dof) m (default the arm's
    nominal legs), L the module's size."""

    name = "shape"

    def __init__(self, reference=None):
        self.reference = reference

    def _ref(self, arm):
        ref = arm.legs if self.reference is None else self.reference
        if ref is None:
            raise ShrmError("arm_ik_redundant: objective 'shape' needs a reference (or the arm's nominal legs)")
        return np.asarray(ref, float), arm.sizes[:, None]

    def measure(self, arm, legs, poses):
        r, L = self._ref(arm)
        return _mean_legs(arm, ((legs - r) / L) ** 2)

    def gradient(self, arm, legs, poses):
        r, L = self._ref(arm)
        return _legs_only(arm, 2.0 * (legs - r) / L ** 2 / _count(arm, legs))


class Singularity(Objective):
    """The smallest sigma_min over the modules (:meth:`~shrm.modules.base.ModuleType.sigma_min`,
    larger is farther from a singularity); its gradient is that module's."""

    name = "singularity"
    better = "higher"

    def measure(self, arm, legs, poses):
        return float(min(float(m.sigma_min(p[:m.dof])) for m, p in zip(arm.modules, poses)))

    def gradient(self, arm, legs, poses):
        sig = [float(m.sigma_min(p[:m.dof])) for m, p in zip(arm.modules, poses)]
        k = int(np.argmin(sig))
        m = arm.modules[k]
        d, p = m.dof, poses[k, :m.dof]
        h = _H * np.where(m.pose_is_length, float(m.size), 1.0)
        ds = np.array([(float(m.sigma_min(p + e)) - float(m.sigma_min(p - e))) / (2 * hj)
                       for e, hj in zip(np.eye(d) * h, h)])
        g = np.zeros_like(legs)
        g[k, :d] = -(ds @ pose_rates(arm, poses)[k, :d, :d])  # (the value is -sigma_min)
        return g


# the objectives of the arm's statics build on Objective above (so imported here)
from .objectives_statics import EndDeflection, EndStiffness, LegForce  # noqa: E402

OBJECTIVES = {"strokes": StrokeCentring, "singularity": Singularity, "shape": ReferenceShape,
              "stiffness": EndStiffness, "deflection": EndDeflection, "leg_force": LegForce}


def _statics_by_name(name):
    """The ShrmError of a statics objective given by name alone (it needs a direction or a load)."""
    what = "a direction, EndStiffness(direction)" if name == "stiffness" else \
        f"a load, {OBJECTIVES[name].__name__}(wrench)"
    raise ShrmError(f"arm_ik_redundant: objective {name!r} needs {what} of shrm.arm.redundancy.objectives_statics "
                    f"(m_10; from a config: objectives_statics.from_config({name!r}, cfg))")


def parse_objectives(objectives, reference=None):
    """[(Objective, weight, priority)] of ``objectives``: names, Objective instances, or (name or
    Objective, weight, priority) tuples (weight > 0, priority an int >= 0, 0 the highest;
    default 1.0 and 0)."""
    out = []
    for item in objectives:
        single = isinstance(item, (str, Objective))
        name, weight, prio = (item, 1.0, 0) if single else (tuple(item) + (1.0, 0)[len(item) - 1:])[:3]
        label = name.name if isinstance(name, Objective) else name
        if not isinstance(name, Objective) and name not in OBJECTIVES:
            raise ShrmError(f"arm_ik_redundant: unknown objective {name!r} (known: {', '.join(OBJECTIVES)})")
        if not (np.isfinite(weight) and weight > 0):
            raise ShrmError(f"arm_ik_redundant: objective {label!r}: weight must be a positive number, got {weight!r}")
        if not (isinstance(prio, (int, np.integer)) and prio >= 0):
            raise ShrmError(f"arm_ik_redundant: objective {label!r}: priority must be an integer >= 0, got {prio!r}")
        if isinstance(name, Objective):
            obj = name
        elif name in ("stiffness", "deflection", "leg_force"):
            _statics_by_name(name)
        else:
            obj = ReferenceShape(reference) if name == "shape" else OBJECTIVES[name]()
        out.append((obj, float(weight), int(prio)))
    return out


def _mean(x):
    """np.mean of an array (its operations: the sum, then one division), as a float."""
    return float(x.sum()) / x.size


def _mean_legs(arm, x):
    """:func:`_mean` of x (n, dof) over the arm's legs (an arm mixing dofs pads the rest of a
    row: :attr:`shrm.Arm.leg_mask`; the same operations where it pads none)."""
    return _mean(x) if arm.leg_mask.all() else _mean(x[arm.leg_mask])


def _count(arm, legs):
    """How many legs the arm has (legs.size where no row is padded)."""
    return legs.size if arm.leg_mask.all() else int(arm.leg_mask.sum())


def _legs_only(arm, g):
    """g (n, dof) with its padded entries 0 (an arm mixing dofs)."""
    return g if arm.leg_mask.all() else np.where(arm.leg_mask, g, 0.0)
