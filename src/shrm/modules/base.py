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
from dataclasses import fields
from typing import ClassVar

import numpy as np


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
        True when the compiled arm frames (:func:`shrm.arm._kernels.arm_frames`, which take
        poses) compute :meth:`transform`; arms of such modules then use them under the numba
        engine.  False: the arm multiplies the transforms of :meth:`transform`.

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

    @abc.abstractmethod
    def pose_distance(self, a, b):
        """Distance (...) between poses a, b (..., dof): a pure number (lengths over the
        module's size, angles in rad), the measure of its tolerances."""
