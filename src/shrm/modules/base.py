"""What a module type provides, so that an arm can stack modules of any type.

A module type is a frozen dataclass deriving from :class:`ModuleType`: its fields are the
module's size parameters (m), its methods the module's kinematics and springs, each batched
over leading axes.  The arm (:class:`shrm.arm.model.Arm`) uses only this interface.  Adding a
type means a folder ``modules/<type>/`` with a class like
:class:`shrm.modules.ups_ps_rps.module.UpsPsRps` and an entry in
:data:`shrm.modules.MODULE_TYPES`.

Frames, units and orderings: :mod:`shrm.conventions`.  A module's pose has ``dof``
coordinates; its platform frame is m_i1, its base frame m_i0.
"""
import abc
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np


@dataclass(frozen=True)
class LegLayout:
    """One leg of a module type, for pictures, MuJoCo and OpenSees models (no kinematics).

    name : str             the leg's name, e.g. ``"r1"`` (an actuated leg's name is its entry
                           of :attr:`ModuleType.leg_names`) or ``"ps"`` for a passive leg
    joints : str           the joints from base to platform, e.g. ``"UPS"``, ``"RPS"``, ``"PS"``
                           (U universal, R revolute, P prismatic, S spherical)
    actuated : bool        True when its P joint is driven (its length is a leg coordinate)
    base : ndarray (3,) or (k, 3)      the base joint's centre in m_i0 (m)
    platform : ndarray (3,) or (k, 3)  the platform joint's centre in m_i1 (m)
    axis : ndarray (3,) or None        an R joint's axis (unit, m_i0) at the base; a U joint's
                                       first (base-fixed) axis; None for an S or a fixed base
    """

    name: str
    joints: str
    actuated: bool
    base: np.ndarray
    platform: np.ndarray
    axis: np.ndarray = None


class ModuleType(abc.ABC):
    """The interface of a parallel module type (the pattern of mink's Task, scikit-fem's Element).

    Attributes
    ----------
    type_name : str
        The config's ``type`` string, e.g. ``"2-UPS/PS+RPS"``.
    dof : int
        Number of pose coordinates = number of actuated legs.
    stroke_limits : tuple (min, max) of float, or None
        Leg length limits (m), None where the type does not model them.
    compiled_transform : bool
        True when the type's :meth:`kernels` have ``arm_frames(poses (A, n, dof), cos, sin of
        the twist angles (n,), B, P)`` that computes the frames of :meth:`transform` chained
        (e.g. :func:`shrm.modules.ups_ps_rps._kernels.frames.arm_frames`); arms of modules all
        of such a type then use it under the numba engine.  False: the arm multiplies the
        transforms of :meth:`transform`.

    Notes
    -----
    An instance whose parameters are arrays of shape (k,) stands for k modules of the type side
    by side (:meth:`stack`); its methods then take poses (..., k, dof) and legs (..., k, dof).
    The arm calls each method once per type of module it holds, on such a stacked instance.
    """

    type_name: ClassVar[str]
    dof: ClassVar[int]
    stroke_limits: ClassVar[tuple | None] = None
    compiled_transform: ClassVar[bool] = False
    #: the pose coordinates' names (dof,), e.g. ("Z", "beta", "lambda"), and units ("m" or "rad")
    pose_names: ClassVar[tuple]
    pose_units: ClassVar[tuple]
    #: the actuated legs' names (dof,), e.g. ("r1", "r2", "r3")
    leg_names: ClassVar[tuple]
    #: the six springs of :meth:`spring_stiffness` (the Jacobian's rows): names and table labels
    spring_names: ClassVar[tuple]
    spring_labels: ClassVar[tuple]
    #: the material keys the springs use (required, with :attr:`material_default`'s values as
    #: defaults) and the type's default material {key: value} (SI units)
    material_keys: ClassVar[tuple]
    material_default: ClassVar[dict]
    #: the most assembly modes a module of the type can have (complex solutions of its forward
    #: kinematics counted with the branches a pose makes): the width of the result arrays
    max_modes: ClassVar[int]
    #: the type's own keys of a config's ``[[modules]]`` table (its size parameters) with their
    #: units, e.g. (("L", "m"), ("l", "m")); :meth:`from_table` reads them
    config_keys: ClassVar[tuple]

    @property
    def pose_is_length(self):
        """(dof,) bool: True where a pose coordinate is a length (m)."""
        return np.array([u == "m" for u in self.pose_units])

    @classmethod
    def from_table(cls, table, where):
        """The module of a config's ``[[modules]]`` table (a mapping; ``where`` names it in
        messages, e.g. ``"modules[2]"``): its :attr:`config_keys`, each a positive finite length
        in this default (a type with other parameters overrides it).  Other keys of the table
        (legs, mode, material, ...) are the config's; a missing or bad own key is a ShrmError
        naming ``where.key``."""
        from ..argcheck import config_length

        return cls(**{k: config_length(table, k, where) for k, _ in cls.config_keys})

    def to_table(self):
        """The module's parameters as a config table's entries {key: float} (:attr:`config_keys`)."""
        return {k: float(getattr(self, k)) for k, _ in self.config_keys}

    @classmethod
    @abc.abstractmethod
    def from_config(cls, module_config):
        """The module of a config's ``[[modules]]`` table (:class:`shrm.io.config.ModuleConfig`)."""

    @classmethod
    def stack(cls, modules):
        """One instance standing for ``modules`` (all of this type) side by side: each parameter
        an array (k,) in their order."""
        return cls(**{f.name: np.array([getattr(m, f.name) for m in modules], dtype=float) for f in fields(cls)})

    @abc.abstractmethod
    def home_pose(self, legs):
        """The pose (dof,) the working-mode continuation starts from for legs (dof,) (m)."""

    @abc.abstractmethod
    def ik(self, poses):
        """Leg lengths (..., dof) (m) at poses (..., dof)."""

    @abc.abstractmethod
    def fk_all(self, legs, **kw):
        """Every real assembly mode for legs (..., dof): a result with ``poses``, ``valid``."""

    @abc.abstractmethod
    def fk_track(self, legs, start, **kw):
        """The pose nearest ``start`` (..., dof) for legs (..., dof), by Newton: a result with
        ``poses`` and ``converged``."""

    @abc.abstractmethod
    def transform(self, poses):
        """m_i1 -> m_i0 transforms (..., 4, 4) at poses (..., dof)."""

    @abc.abstractmethod
    def jacobian(self, poses, *, engine=None):
        """The (..., 6, 6) module Jacobian at poses (..., dof): rows 0..dof-1 map the module twist
        [v_oi; omega_i] (m_i0) to leg rates (m/s), the other 6 - dof rows are constraint
        wrenches (zero on admissible twists)."""

    @abc.abstractmethod
    def spring_stiffness(self, legs, poses, material):
        """Stiffness (..., 6) (N/m) of the six springs whose deflections the Jacobian's rows
        measure; ``material`` maps names (E, S, EI, ...) to arrays broadcasting with (...).
        Unchecked: inf, 0 or NaN where the model has no finite positive value (the arm's
        statics rejects those, naming the module)."""

    @property
    @abc.abstractmethod
    def size(self):
        """The module's length scale (m), float or (k,): its pose distances and tolerances refer
        to it, and a module far from 1 m is solved in its own units
        (:mod:`shrm.modules.ups_ps_rps.scale`)."""

    def follow(self, r0, r1, start, *, engine=None):
        """Poses (..., dof) reached by following the modules from ``start`` (..., dof), a pose
        at legs r0, along the straight leg segments r0 -> r1 (..., dof) (m), and (...) bool:
        True where every step converged.  This default: CONTINUATION_STEPS_DEFAULT equal steps
        of :meth:`fk_track` (a type with a continuation of its own overrides it)."""
        from ..tolerances import CONTINUATION_STEPS_DEFAULT

        r0, r1, p = np.asarray(r0, float), np.asarray(r1, float), np.asarray(start, float)
        ok = np.ones(p.shape[:-1], bool)
        for j in range(1, CONTINUATION_STEPS_DEFAULT + 1):
            res = self.fk_track(r0 + (j / CONTINUATION_STEPS_DEFAULT) * (r1 - r0), p, engine=engine)
            p, ok = np.asarray(res.poses, float), ok & np.asarray(res.converged, bool)
        return p, ok

    def home_modes(self, legs, *, engine=None):
        """The default working modes at legs (..., dof) (m), batched and without raising: the
        poses followed from the home pose along the straight leg path (the arm's mode of a
        module without ``mode`` or ``pose_hint``).  Returns poses (..., dof) (NaN where not
        found), has_home (...) bool (a home pose exists for the legs) and followed (...) bool
        (the path from it was followed without meeting a singularity).  This default: the
        :meth:`home_pose` of each module (a ShrmError: no home pose), then :meth:`follow`
        from its legs (:meth:`ik`)."""
        from ..errors import ShrmError

        legs = np.asarray(legs, float)
        flat = legs.reshape(-1, legs.shape[-1])
        mods = self._each(flat.shape[0])
        start = np.full(flat.shape, np.nan)
        for k, (m, r) in enumerate(zip(mods, flat)):
            try:
                start[k] = m.home_pose(r)
            except ShrmError:
                pass
        home = np.isfinite(start).all(-1)
        poses = np.full(flat.shape, np.nan)
        ok = np.zeros(len(flat), bool)
        for k in np.flatnonzero(home):
            p, good = mods[k].follow(mods[k].ik(start[k]), flat[k], start[k], engine=engine)
            poses[k], ok[k] = np.where(good, p, np.nan), bool(good)
        shape = legs.shape[:-1]
        return poses.reshape(legs.shape), home.reshape(shape), ok.reshape(shape)

    def _each(self, count):
        """``count`` single modules of this instance, in the C order of a batch (..., k) whose last
        axis is this instance's k modules side by side (k = 1 for a single module)."""
        params = [np.asarray(getattr(self, f.name), float) for f in fields(self)]
        k = int(np.prod(np.broadcast_shapes(*(p.shape for p in params)), dtype=int))
        one = [type(self)(**{f.name: float(np.broadcast_to(p, (k,))[j]) for f, p in zip(fields(self), params)})
               for j in range(k)]
        return [one[i % k] for i in range(count)]

    def spring_problem(self, kp, pose):
        """What is wrong with one module's spring stiffnesses kp (6,) (N/m, :meth:`spring_stiffness`)
        at its pose (dof,), as one phrase for an error message, or None when all six are
        positive and finite.  This default names the first bad spring (:attr:`spring_labels`)."""
        bad = np.flatnonzero(~(np.isfinite(kp) & (kp > 0)))
        if not bad.size:
            return None
        j = int(bad[0])
        return (f"the stiffness of spring {self.spring_labels[j]} is {kp[j]:.6g} N/m, not a positive finite number "
                f"at this pose; check the material ({', '.join(self.material_keys)}) and the pose")

    def sweep_route(self):
        """The type's compiled route of the sweep evaluator (:func:`shrm.sweep.evaluator.evaluate`
        under the compiled engine with a box), or None (this default): the generic route runs.
        The route is a function ``(arm, legs, wrench, box, stiffness, cond_max)`` of an arm whose
        modules are all of this type, checked legs (N, n, dof) (m), wrench (6,) and box
        (leg_min, leg_max) (n, dof) (m), that returns an :class:`~shrm.sweep.evaluator.ArmSamples`
        with the generic route's definitions, or None where it does not serve the arm."""
        return None

    def sigma_min(self, poses):
        """(...) the regularity of poses (..., dof): the smallest singular value of the leg
        Jacobian made a pure number by the type's scaling (0 where two assembly modes meet)."""
        raise NotImplementedError(f"{self.type_name}: no sigma_min")

    def legs_layout(self):
        """The module's legs, actuated and passive (tuple of :class:`LegLayout`), in a fixed order
        that starts with the actuated legs in :attr:`leg_names` order."""
        raise NotImplementedError(f"{self.type_name}: no legs_layout")

    def polynomial_system(self, legs):
        """The forward kinematics as a polynomial system for a homotopy solver (Bertini), for
        one module's legs (dof,): (variable names, equations as text in them, a function from a
        solution (complex array (len(variables),)) to the pose (dof,) and a bool "real")."""
        raise NotImplementedError(f"{self.type_name}: no polynomial system")

    def kernels(self):
        """The type's compiled kernels (a module) for the numba engine, or None: the generic
        numpy routes then run (:mod:`shrm.engine`)."""
        return None

    @abc.abstractmethod
    def pose_distance(self, a, b):
        """Distance (...) between poses a, b (..., dof): a pure number (lengths over the
        module's size, angles in rad), the measure of its tolerances."""
