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

from ..errors import ShrmError

#: codes of :meth:`ModuleType.working_mode_codes` (and :func:`shrm.arm.branch.off_working_branch`):
#: the pose is the working mode, another mode, or the working mode is not defined at those legs
#: (no home pose, a singular path, too few modes)
ON_BRANCH, OTHER_BRANCH, NO_WORKING_MODE = 0, 1, 2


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


@dataclass(frozen=True)
class LegBeam:
    """A leg of :meth:`ModuleType.legs_layout` as the elastic beam of a frame model (OpenSees)
    whose stiffness gives the type's springs (:meth:`ModuleType.spring_stiffness`).

    E : float          Young's modulus (Pa)
    A : float          cross-section (m^2); 0 where the leg's P joint is free (a passive leg:
                       no axial force)
    I : float          second moment of area about both section axes (m^4)
    G : float          shear modulus (Pa); every leg ends in an S joint, so none carries torsion
                       (its torsion constant is 0) and G enters nothing
    z_axis : ndarray (3,) or None   the section's local z (unit, m_i0, normal to the leg): an
                       R joint's axis, the one bending moment it releases; None: any normal
    springs : tuple of (int, ndarray (3,))   the constraint springs this leg's bending makes:
                       (index into :attr:`ModuleType.spring_names`, >= dof; the direction
                       (unit, m_i0) along which the leg's shear force at its platform joint
                       measures it).  An actuated leg's axial spring is its index in
                       :attr:`ModuleType.leg_names`.
    """

    E: float
    A: float
    I: float
    G: float
    z_axis: np.ndarray = None
    springs: tuple = ()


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
    #: what the roots of the type's forward-kinematics univariate (``fk_all(...).roots``) are: a
    #: name (the JSON's ``roots_<name>``) and a label with its unit (the tables); None (this
    #: default): the first pose coordinate (``pose_names[0]``, ``pose_units[0]``)
    root_name: ClassVar[str | None] = None
    root_label: ClassVar[str | None] = None
    #: a ``[[modules]]`` table of one module of the type (its :attr:`config_keys`, ``legs`` and
    #: ``rates``, SI units) that ``shrm warmup`` (:mod:`shrm.warmup`) stacks four times into an
    #: arm to compile the type's kernels; None (this default): the warm-up leaves the type out
    warmup_table: ClassVar[dict | None] = None
    #: further ``[[modules]]`` tables (as :attr:`warmup_table`) of single modules whose solve takes
    #: kernels the warm-up arms' modules do not (the 2-UPS/PS+RPS type's long legs); ``shrm
    #: warmup``'s solve step solves each as an arm of one module (:func:`shrm.warmup.warmup_extra_configs`)
    warmup_extra_tables: ClassVar[tuple] = ()

    def _freeze_sizes(self, **sizes):
        """Store checked size parameters (m) on this frozen instance: all numbers, or arrays (k,) of
        one length (k modules side by side); a number stays a float, arrays are read-only copies."""
        shapes = {np.shape(x) for x in sizes.values()}
        if len(shapes) > 1 or any(len(sh) > 1 for sh in shapes):
            got = " and ".join(str(np.shape(x)) for x in sizes.values())
            raise ShrmError(f"{self.type_name}: {' and '.join(sizes)} must be numbers, or arrays (k,) of one "
                            f"length, got shapes {got}")
        for name, x in sizes.items():
            x = float(x) if np.ndim(x) == 0 else np.array(x, float)
            if not isinstance(x, float):
                x.flags.writeable = False
            object.__setattr__(self, name, x)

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

    def jacobian_rate(self, poses, twists):
        """The velocity-product term (d/dt J) t (..., 6) of the Jacobian (:meth:`jacobian`) at
        poses (..., dof) moving with module twists t (..., 6) ([v_oi; omega_i], m_i0, m/s and
        rad/s): the module's accelerations solve J t' = [r''; 0] - (d/dt J) t (units of the
        rows times 1/s^2: m/s^2 for the leg rows).  The dynamics (:mod:`shrm.dynamics`) needs
        it; a type whose rows are point rows [n, d x n] writes it with
        :mod:`shrm.modules.rates`.  This default raises NotImplementedError."""
        raise NotImplementedError(f"{self.type_name}: no jacobian_rate (the dynamics needs it)")

    def point_rows(self, poses):
        """The Jacobian's six rows (:meth:`jacobian`) as point rows [n, d x n] at poses (..., dof),
        for the compiled dynamics (:mod:`shrm.dynamics.compiled`): normals n (..., 6, 3) (unit,
        m_i0), arms d (..., 6, 3) (m, m_i0: the vector o_i -> the row's point, fixed to the
        platform) and inverse lengths (..., 6) (1/m): 1/r for a leg row (n the unit leg vector
        from its base point fixed in m_i0, length r), 0 for a row whose n is fixed in m_i0.
        Rows in the order and signs of :meth:`jacobian`.  This default raises
        NotImplementedError (the numpy dynamics then serves)."""
        raise NotImplementedError(f"{self.type_name}: no point_rows (the compiled dynamics needs them)")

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

    @property
    def length_unit(self):
        """The unit of length (m) the module is solved in: 1.0, or a power of two for a module
        far from 1 m solved as its scaled copy (float, or (k,) for stacked modules); the
        reports show a root as real when its imaginary part is small against it.  This
        default: 1.0 (a type that scales its modules overrides it)."""
        return 1.0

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

    def follow_grid(self, r0, r1, start, grid, *, where, origin="the start pose", tol=None, advice=None,
                    max_halvings=None):
        """Poses (G, m, dof) of m modules (this instance stacked, :meth:`stack`) at the points
        r0 + s (r1 - r0), s in ``grid`` (G,) increasing in [0, 1], of the straight leg segments
        r0 -> r1 (m, dof) (m), followed from ``start`` (m, dof), poses at r0.  ``where`` (m,)
        names the modules, ``origin`` the start, ``advice`` the way out, in messages; ``tol``
        a leg residual bound (m) or None (the type's default).  A path that meets a
        singularity raises :class:`shrm.errors.SingularityError`.  ``max_halvings``: the step
        halvings allowed in a row of a type's own continuation (None: its default; this
        default's :meth:`follow` has its own step control).  This default: :meth:`follow`
        from grid point to grid point (a type with a continuation of its own overrides it)."""
        from ..errors import SingularityError

        r0, r1, p = (np.asarray(a, float) for a in (r0, r1, start))
        out, s_prev = [], 0.0
        for s in np.asarray(grid, float):
            if s != s_prev:
                p, ok = self.follow(r0 + s_prev * (r1 - r0), r0 + s * (r1 - r0), p)
                if not np.all(ok):
                    i = int(np.flatnonzero(~np.asarray(ok))[0])
                    raise SingularityError(f"{where[i]}: the path from {origin} meets a singularity before s = {s:g}"
                                           + (f"; {advice}" if advice else ""))
            out.append(np.array(p, float))
            s_prev = s
        return np.stack(out)

    def continuation(self, legs, *, where=None, engine=None, on_failure="raise"):
        """The working modes (..., dof) at legs (..., dof) (m): each module followed from its
        home pose (:meth:`home_pose`) along the straight leg segment from the home pose's legs
        to ``legs`` (:meth:`follow`), and failed (...) bool, True where the path did not
        converge (it meets a singularity: the branch is ambiguous).

        ``where``: the modules' names for messages (a str, or one per entry of the batch in C
        order).  ``on_failure`` "raise": a ShrmError naming the first failed module; "flag":
        NaN poses where failed.  A type with a continuation of its own (scaling, its own
        messages) overrides it."""
        legs = np.asarray(legs, float)
        x0 = np.asarray(self.home_pose(legs), float)
        p, ok = self.follow(np.asarray(self.ik(x0), float), legs, x0, engine=engine)
        failed = ~np.asarray(ok, bool)
        if on_failure == "raise" and failed.any():
            i = int(np.flatnonzero(failed.ravel())[0])
            name = where if where is None or isinstance(where, str) else list(where)[i]
            raise ShrmError(f"{name or 'module'}: following the working mode from the home pose to legs "
                            f"{legs.reshape(-1, legs.shape[-1])[i].tolist()} m fails (a singularity on the way); "
                            "choose the mode with 'mode' or 'pose_hint'")
        return np.where(failed[..., None], np.nan, p), failed

    def continuation_info(self, legs, *, tol=None, where=None, engine=None):
        """The working modes (k, dof) of k modules side by side (:meth:`stack`) at legs (k, dof)
        (m) by :meth:`continuation`, and what the path met: a dict of (k,) arrays that
        ``shrm solve`` reports with each module's working mode (e.g. ``sigma_min``, ``steps``;
        this default gives none).  A path that meets a singularity raises a
        :class:`~shrm.errors.SingularityError` whose ``index`` is the first such module;
        ``tol``: the leg residual bound (m) of a type whose continuation takes one (this
        default's :meth:`follow` has its own)."""
        from ..errors import SingularityError

        legs = np.asarray(legs, float)
        p, failed = self.continuation(legs, where=where, engine=engine, on_failure="flag")
        failed = np.atleast_1d(np.asarray(failed, bool))
        if failed.any():
            i = int(np.flatnonzero(failed)[0])
            name = where if where is None or isinstance(where, str) else list(where)[i]
            raise SingularityError(f"{name or 'module'}: following the working mode from the home pose to legs "
                                   f"{legs.reshape(-1, legs.shape[-1])[i].tolist()} m fails (a singularity on the "
                                   "way); choose the mode with 'mode' or 'pose_hint'", index=i)
        return p, {}

    def choose_mode(self, modes, *, how="continuation", pose=None, index=None, where="module"):
        """(index, mode) of the working mode among ``modes`` (m, dof) (sorted as by
        :meth:`fk_all`): ``how`` "index": ``modes[index]``; "pose_hint": the mode nearest
        ``pose`` (:meth:`pose_distance`, ties to the lower index); "continuation": the mode
        nearest the continued ``pose``, a ShrmError when none is within
        MODE_MATCH_TOL_DEFAULT.  ``where``: the module's name for messages."""
        from ..tolerances import MODE_MATCH_TOL_DEFAULT

        if how == "index":
            if not 0 <= index < len(modes):
                raise ShrmError(f"{where}: mode index {index} out of range (0..{len(modes) - 1} real modes)")
            return index, modes[index]
        pose = np.asarray(pose, float)
        with np.errstate(over="ignore", invalid="ignore"):
            d = np.asarray(self.pose_distance(modes, pose[None, :]), float)
        k = int(np.argmin(d))
        if how == "pose_hint" and not np.isfinite(d[k]):
            raise ShrmError(f"{where}: pose_hint {pose.tolist()} lies too far from every assembly mode to measure "
                            "(its distance overflows); give a pose near the wanted mode")
        if how == "continuation" and not d[k] <= MODE_MATCH_TOL_DEFAULT:
            raise ShrmError(f"{where}: continued pose {pose.tolist()} matches no assembly mode "
                            f"(nearest at distance {d[k]:.3g})")
        return k, modes[k]

    def working_mode_codes(self, legs, poses, *, engine=None):
        """Codes (...) int8 (:data:`ON_BRANCH`, :data:`OTHER_BRANCH`, :data:`NO_WORKING_MODE`) of
        poses (..., dof) at legs (..., dof) (m) against the working modes there
        (:meth:`continuation`, matched within MODE_MATCH_TOL_DEFAULT of :meth:`pose_distance`).
        This default runs the continuation on the whole batch, and row by row (the first axis)
        where that raises (a row without a home pose is NO_WORKING_MODE)."""
        from ..tolerances import MODE_MATCH_TOL_DEFAULT

        legs, poses = np.asarray(legs, float), np.asarray(poses, float)
        try:
            p, failed = self.continuation(legs, engine=engine, on_failure="flag")
        except ShrmError:
            if legs.ndim < 3:
                return np.full(legs.shape[:-1], NO_WORKING_MODE, np.int8)
            return np.stack([self.working_mode_codes(r, x, engine=engine) for r, x in zip(legs, poses)])
        d = self.pose_distance(p, poses)
        return np.where(failed, NO_WORKING_MODE, np.where(d <= MODE_MATCH_TOL_DEFAULT, ON_BRANCH,
                                                          OTHER_BRANCH)).astype(np.int8)

    def home_modes(self, legs, *, engine=None):
        """The default working modes at legs (..., dof) (m), batched and without raising: the
        poses followed from the home pose along the straight leg path (the arm's mode of a
        module without ``mode`` or ``pose_hint``).  Returns poses (..., dof) (NaN where not
        found), has_home (...) bool (a home pose exists for the legs) and followed (...) bool
        (the path from it was followed without meeting a singularity).  This default: the
        :meth:`home_pose` of each module (a ShrmError: no home pose) and its legs (:meth:`ik`),
        then one :meth:`follow` of all the entries with a home pose side by side (:meth:`stack`:
        a type's follow treats each entry on its own, so the poses are those of one follow per
        entry, bit for bit; tested), not one call per entry (which cost a type whose follow
        steps through :meth:`fk_track` ~4 ms a module in Python overhead)."""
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
        idx = np.flatnonzero(home)
        if idx.size:
            r0 = np.stack([np.asarray(mods[k].ik(start[k]), float) for k in idx])
            part = type(self).stack([mods[k] for k in idx])
            p, good = part.follow(r0, flat[idx], start[idx], engine=engine)
            good = np.asarray(good, bool).reshape(idx.size)
            poses[idx], ok[idx] = np.where(good[:, None], np.asarray(p, float).reshape(idx.size, -1), np.nan), good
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
        one module's legs (dof,): a triple (variable names, equations as text in them, a function
        from a solution (complex array (len(variables),)) to a pair: the pose (dof,) and a bool
        "real": False
        where even a real solution is no real pose of the module).  The caller keeps the
        solutions whose imaginary parts are small (its own bound) and "real".

        The text of an equation is an expression of the variables, integers, decimal numbers
        (the double each denotes, exactly), ``+``, ``-``, ``*``, ``**`` or ``^`` (a
        non-negative integer power), ``q(p, r)`` (the exact rational p/r) and ``sqrt(x)``,
        evaluated left to right as written (so the solver's expression is the same, operation
        for operation, every time): :mod:`shrm.verify.polynomial_text`."""
        raise NotImplementedError(f"{self.type_name}: no polynomial system")

    def rotation_quaternion(self, poses):
        """Unit quaternions (..., 4), (w, x, y, z), of the rotation R(m_i0 <- m_i1) of
        :meth:`transform` at poses (..., dof) (e.g. a MuJoCo ball joint's qpos).  This default:
        from the matrix (:func:`shrm.numerics.quaternion.matrix_quaternion`); a type with a
        closed form overrides it."""
        from ..numerics.quaternion import matrix_quaternion

        return matrix_quaternion(np.asarray(self.transform(poses), float)[..., :3, :3])

    def leg_beams(self, material):
        """The legs of :meth:`legs_layout` as the beams of a frame model (tuple of
        :class:`LegBeam`, the same order), for a module's material {key: float} (SI units; the
        keys :attr:`material_keys`, and others the config gives)."""
        raise NotImplementedError(f"{self.type_name}: no frame model of its legs")

    def kernels(self):
        """The type's compiled kernels (a module) for the numba engine, or None: the generic
        numpy routes then run (:mod:`shrm.engine`).  Called only under the numba engine.

        Entries the generic code looks for on it (each optional):

        ``arm_ik``
            the type's compiled whole-arm IK, which :func:`shrm.arm_ik` uses for an arm whose
            every module is of this type: ``constants(arm)`` (anything; kept per arm),
            ``first_bad_target(targets (T, 4, 4), tol)`` (the first target that is not a
            rigid transform, or -1), ``solve(constants, targets, legs, poses, lo, hi, opts,
            where)`` and ``fast(constants, targets, legs0, poses0, lo, hi, opts)`` with the
            outputs of :mod:`shrm.arm.ik.solve`'s routes, or None where they do not serve the
            call (the numpy reference :mod:`shrm.arm.ik.reference` then solves it); optionally
            ``check_branch(constants, legs, poses, info)``, the working-branch check of an arm
            whose modules all follow from home, in place (the codes of :meth:`working_mode_codes`).

        ``local_rates``
            ``local_rates(poses (n, dof), dR (n, dof, 9), dp (n, dof, 3))``: d M / d pose_j of
            each module's :meth:`transform` M (m_i1 -> m_i0) at its pose, in place: the
            rotation's derivative (row-major, per unit coordinate) and the origin's (m per unit
            coordinate), in m_i0; all arrays float64, C-contiguous.  The fast redundancy route
            (:mod:`shrm.arm.redundancy.fast`) takes its twists from it, else from central
            differences of ``arm_frames``.

        ``point_rows``
            ``point_rows(module, poses (B, k, dof), at (k,), normals, arms, inv)``: the
            :meth:`point_rows` of the stacked ``module`` (k modules) written into the rows ``at``
            of normals, arms (B, n, 6, 3) and inv (B, n, 6), which the compiled inverse dynamics
            (:mod:`shrm.dynamics.compiled`) uses instead of the numpy :meth:`point_rows`."""
        return None

    @abc.abstractmethod
    def pose_distance(self, a, b):
        """Distance (...) between poses a, b (..., dof): a pure number (lengths over the
        module's size, angles in rad), the measure of its tolerances."""
