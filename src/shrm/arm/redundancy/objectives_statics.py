"""Secondary objectives of :func:`~shrm.arm.redundancy.solve.arm_ik_redundant` from the arm's
statics (:func:`shrm.arm.statics.arm_statics_modules`: paper Sec. 4, Eqs. 31-37, corrected):
the end stiffness along a direction, the end deflection under a load, the largest leg force
under a load (docs/redundancy.md, "Objectives").

Loads and directions are at o_n in the base frame m_10 (:mod:`shrm.conventions`): a wrench
[F (N); T (N m)] (6,).  A load objective built by name takes the config's ``[load]``
(:func:`from_config`); each can also be built with its own wrench.

Every measure is a function of the poses (the legs follow from them, the module's IK); its
gradient in the legs is a central difference in the poses (all of them in one batched statics
call) times the pose rate per leg rate (:func:`.objectives.pose_rates`).
"""
import numpy as np

from ...errors import ShrmError
from ...tolerances import REDUNDANCY_LEG_FORCE_PNORM
from .objectives import _H, Objective, pose_rates

#: the config keys a load objective reads (docs/redundancy.md)
LOAD_KEYS = "[load] force = [fx, fy, fz] (N), torque = [tx, ty, tz] (N m), at o_n in m_10"


def _wrench(wrench, name):
    w = np.asarray(wrench, float)
    if w.shape != (6,) or not np.all(np.isfinite(w)):
        raise ShrmError(f"arm_ik_redundant: objective {name!r}: the load must be a finite wrench [F; T] (6,) "
                        f"at o_n in m_10 (N, N m), got {wrench!r}")
    if not np.any(w):
        raise ShrmError(f"arm_ik_redundant: objective {name!r}: the load is zero (nothing to lower)")
    return w


class _Statics(Objective):
    """An objective of the arm's statics under ``self.wrench`` (6,): a subclass gives
    ``of(statics, arm)`` (B,), the measure of each of a batch, and may give ``figure`` (B,), what
    is lowered in the measure's unit (default the measure, or minus it where higher is better).

    The value lowered is log(figure) (-log(figure) where higher is better): its changes are
    relative ones, free of the unit (N/m, m, N), so that weights and priority levels mix these
    objectives with the others (whose values are pure numbers of order 1)."""

    wrench = np.zeros(6)

    def statics(self, arm, poses, legs=None):
        """ArmStatics at poses (B, n, dof) (legs (B, n, dof) m: default the modules' IK)."""
        from ..statics import arm_statics_modules

        if legs is None:
            legs = arm.per_module(lambda m, _, p: m.ik(p), poses, tail=(arm.dof,), legwise_out=True)
        return arm_statics_modules(arm, legs, poses, self.wrench)

    def figure(self, st, arm):
        return self.of(st, arm)

    def value_of(self, st, arm):
        v = np.log(self.figure(st, arm))
        return v if self.better == "lower" else -v

    def measure(self, arm, legs, poses):
        return float(self.of(self.statics(arm, np.asarray(poses, float)[None], np.asarray(legs, float)[None]), arm)[0])

    def value(self, arm, legs, poses):
        return float(self.value_of(self.statics(arm, np.asarray(poses, float)[None], np.asarray(legs, float)[None]),
                                   arm)[0])

    def pose_gradient(self, arm, poses):
        """d value / d poses (n, dof): central differences, every module's own coordinates."""
        n, dof = arm.n, arm.dof
        cols = [(k, j) for k in range(n) for j in range(int(arm.dofs[k]))]
        h = np.array([_H * (float(arm.modules[k].size) if arm.modules[k].pose_is_length[j] else 1.0)
                      for k, j in cols])
        P = np.repeat(np.asarray(poses, float)[None], 2 * len(cols), 0)
        for i, ((k, j), hi) in enumerate(zip(cols, h)):
            P[2 * i, k, j] += hi
            P[2 * i + 1, k, j] -= hi
        v = self.value_of(self.statics(arm, P), arm).reshape(len(cols), 2)
        g = np.zeros((n, dof))
        for (k, j), d in zip(cols, (v[:, 0] - v[:, 1]) / (2 * h)):
            g[k, j] = d
        return g

    def gradient(self, arm, legs, poses):
        return np.einsum("ki,kij->kj", self.pose_gradient(arm, poses), pose_rates(arm, poses))


class EndStiffness(_Statics):
    """The end stiffness along ``direction`` (3,) or (6,) in m_10: 1 / (u^T C u), C the arm's
    compliance at o_n (:class:`~shrm.arm.statics.ArmStatics`), u the unit direction (a 3-vector
    is a force direction [u; 0]: N/m; a 6-vector [f; t] is taken as given, normalised: N/m for a
    pure force, N m/rad for a pure torque).  The deflection along u of a force along u is F / it."""

    name = "stiffness"
    better = "higher"

    def __init__(self, direction):
        u = np.asarray(direction, float)
        if u.shape not in ((3,), (6,)) or not np.all(np.isfinite(u)) or not np.any(u):
            raise ShrmError(f"arm_ik_redundant: objective 'stiffness': direction must be a nonzero 3-vector (a force "
                            f"direction) or 6-vector [f; t] in m_10, got {direction!r}")
        u = np.concatenate([u, np.zeros(6 - u.size)])
        self.direction = u / np.linalg.norm(u)

    def of(self, st, arm):
        u = self.direction
        return 1.0 / np.einsum("i,...ij,j->...", u, st.compliance, u)


class EndDeflection(_Statics):
    """|dp| (m): the displacement of the end point o_n (the first three of C W, m_10) under the
    load W (6,), [F (N); T (N m)] at o_n in m_10."""

    name = "deflection"

    def __init__(self, wrench):
        self.wrench = _wrench(wrench, self.name)

    def of(self, st, arm):
        return np.linalg.norm(st.deformation[..., :3], axis=-1)


class LegForce(_Statics):
    """The largest |axial force| (N) over every actuated leg (each module's first dof springs,
    :class:`~shrm.arm.statics.ArmStatics` ``forces``) under the load W (6,), [F (N); T (N m)]
    at o_n in m_10.  What is lowered is the smooth p-norm of those forces (its log), p =
    REDUNDANCY_LEG_FORCE_PNORM (between the max and count**(1/p) times it); the measure is the
    max itself."""

    name = "leg_force"

    def __init__(self, wrench):
        self.wrench = _wrench(wrench, self.name)

    @staticmethod
    def _legs(st, arm):
        mask = np.arange(st.forces.shape[-1]) < np.asarray(arm.dofs)[:, None]  # (n, 6)
        return np.abs(st.forces[..., mask])

    def of(self, st, arm):
        return self._legs(st, arm).max(-1)

    def figure(self, st, arm):
        f = self._legs(st, arm)
        top = f.max(-1, keepdims=True)
        p = REDUNDANCY_LEG_FORCE_PNORM
        return top[..., 0] * np.sum((f / top) ** p, -1) ** (1.0 / p)


def from_config(name, cfg, direction=None):
    """The statics objective ``name`` ("stiffness", "deflection", "leg_force") of an
    :class:`~shrm.io.config.ArmConfig`: the load objectives take its ``[load]`` (a ShrmError
    naming the missing key when it has none, or a zero one); "stiffness" takes ``direction``
    (3,) or (6,) in m_10, default the direction of the load's force."""
    if name not in STATICS_OBJECTIVES:
        raise ShrmError(f"objectives_statics.from_config: unknown objective {name!r} "
                        f"(known: {', '.join(STATICS_OBJECTIVES)})")
    if name == "stiffness" and direction is not None:
        return EndStiffness(direction)
    if direction is not None:
        raise ShrmError(f"objective {name!r} takes no direction (it reads the config's [load])")
    if name == "stiffness" and not np.any(cfg.force):
        raise ShrmError("objective 'stiffness' needs a direction: the config has no [load] force = [fx, fy, fz] "
                        "(N, m_10) to take it from; give stiffness=X,Y,Z")
    if not np.any(cfg.wrench):
        raise ShrmError(f"objective {name!r} needs the config's load: missing key {LOAD_KEYS} (or it is zero)")
    return EndStiffness(cfg.force) if name == "stiffness" else STATICS_OBJECTIVES[name](cfg.wrench)


STATICS_OBJECTIVES = {"stiffness": EndStiffness, "deflection": EndDeflection, "leg_force": LegForce}
