"""An arm: modules of any type in series, the twist angles between them, their materials.

Module k (0-based, paper index i = k + 1) sits on module k-1's platform with the same origin,
rotated about z: R(m_(i-1)1 <- m_i0) = Rz(twist_angles[k]); module 1's base frame m_10 is the
arm's base frame, so twist_angles[0] = 0 (:mod:`shrm.conventions`).  The arm functions of
this package take an :class:`Arm` (``arm_fk_modules``, ``arm_velocity_modules``,
``arm_statics_modules``, ``deflection_maps_modules``) and use only the module interface
(:class:`shrm.modules.base.ModuleType`).  An arm may also carry its legs' stroke and rate
limits and nominal lengths (checked in :mod:`shrm.arm.limits`).

Layout of the per-leg arrays (poses, legs, rates: (..., n, D)): D = :attr:`Arm.dof`, the largest
dof of the arm's modules; module k's entries are the columns [:dof_k] (its type's pose and leg
order), the columns dof_k..D-1 are padding, NaN (:func:`pad_rows`, :attr:`Arm.leg_mask`).  An arm
whose modules all have one dof (every 3-leg arm, every arm of hexapods) has no padding: its
arrays are exactly (..., n, dof) as before.  docs/module-types.md ("Arms mixing dofs").
"""
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..argcheck import as_array
from ..conventions import TWIST_DEG_DEFAULT
from ..errors import ShrmError
from ..modules import ModuleType
from .fk import twist_angles as _alternating_angles
from .limits import check_legs_in_strokes, check_per_leg, check_strokes, leg_bounds


def pad_rows(rows):
    """The per-module vectors ``rows`` (n sequences of dof_k numbers) as one float array (n, D),
    D = max dof_k, NaN beyond each row's length (the padding of an arm mixing dofs); rows of
    one length are ``np.array(rows, float)`` itself."""
    rows = [np.asarray(r, dtype=float) for r in rows]
    if len({r.shape for r in rows}) <= 1:
        return np.array(rows, dtype=float)
    out = np.full((len(rows), max(len(r) for r in rows)), np.nan)
    for k, r in enumerate(rows):
        out[k, :len(r)] = r
    return out


def _material_default(module):
    """The type's material_default ({} for a type whose springs take no material)."""
    return getattr(module, "material_default", {})


def _material(mat, name, module):
    """A module's material: the given entries (positive numbers) over its type's defaults
    (:attr:`ModuleType.material_default`; keys its material_keys and those defaults' keys)."""
    default = _material_default(module)
    allowed = set(getattr(module, "material_keys", ())) | set(default)
    if not isinstance(mat, dict) or not set(mat) <= allowed:
        raise ShrmError(f"Arm: {name} must be a dict with keys from {sorted(allowed)}")
    out = dict(default)
    for key, v in mat.items():
        a = as_array(v, f"{name}[{key!r}]", "Arm", positive=True)
        if a.ndim:
            raise ShrmError(f"Arm: {name}[{key!r}] must be a number, got shape {a.shape}")
        out[key] = float(a)
    return out


def _every_module(cfg, key):
    """The modules' ``key`` (``stroke`` or ``rate_max``) as a list, or None when no module has it."""
    values = [getattr(m, key) for m in cfg.modules]
    if all(v is None for v in values):
        return None
    if any(v is None for v in values):
        k = next(k for k, v in enumerate(values, start=1) if v is None)
        raise ShrmError(f"Arm.from_config: modules[{k}] has no {key} while others have; give every module one")
    return values


def _working_modes(spec, n, dof):
    """The arm's working modes (:class:`Arm`) as a tuple of n entries: None, an int >= 0, or a
    tuple of dof finite floats."""
    if spec is None:
        return (None,) * n
    spec = tuple(spec)
    if len(spec) != n:
        raise ShrmError(f"Arm: working_modes must have one entry per module ({n}), got {len(spec)}")
    out = []
    for k, w in enumerate(spec, start=1):
        if w is None or (isinstance(w, (int, np.integer)) and not isinstance(w, bool) and w >= 0):
            out.append(None if w is None else int(w))
            continue
        if isinstance(w, (bool, int, np.integer, float, str)):
            raise ShrmError(f"Arm: working_modes[{k}] must be None, a mode index >= 0 or a pose hint of {dof} "
                            f"numbers, got {w!r}")
        a = as_array(w, f"working_modes[{k}]", "Arm")
        if a.shape != (dof,):
            raise ShrmError(f"Arm: working_modes[{k}] as a pose hint must have {dof} numbers, got shape {a.shape}")
        out.append(tuple(float(x) for x in a))
    return tuple(out)


@dataclass(frozen=True)
class Arm:
    """An arm of n modules.

    Parameters
    ----------
    modules : sequence of ModuleType, length n >= 1
        Bottom to top, of any types and dofs (the per-leg arrays' layout: the module doc).
    twist_angles : array-like, shape (n,)
        Angle (rad) of R(m_(i-1)1 <- m_i0) = Rz(angle) for each module; the first is 0.
    materials : sequence of n dicts, optional
        Per-module material: entries of the module's type (its ``material_keys``, and the keys
        of its ``material_default``; SI units), positive, over the type's ``material_default``
        (the default of every entry not given and of the whole dict).
    strokes : array-like, shape (n, dof, 2), optional
        Stroke limits [r_min, r_max] (m) of leg j of module k, finite, 0 < r_min < r_max;
        None (default): no stroke limits.  On an arm mixing dofs padded as the legs (NaN beyond
        a module's dof), or one sequence per module of its own legs' [r_min, r_max].
    rate_limits : array-like, shape (n, dof), optional
        Limits of |leg rate| (m/s), finite, positive; None (default): no rate limits (padded
        as ``strokes`` on an arm mixing dofs).
    legs : array-like, shape (n, dof), optional
        The nominal leg lengths (m), finite, positive, inside the strokes (the bounds
        included) when both are given; None (default): not given.
    working_modes : sequence of n entries, optional
        Each module's working mode, as a config's ``mode`` / ``pose_hint`` define it (the
        meaning :func:`shrm.solve_arm` gives them): None (follow the continuation from the home
        pose), an int k >= 0 (the k-th real mode in the sorted order of ``assembly_modes``) or
        a pose hint of dof numbers (the real mode nearest it; m and rad).  Default: None for
        every module.  :func:`shrm.arm_ik` keeps its results on these (:mod:`shrm.arm.branch`).

    ``strokes``, ``rate_limits`` and ``legs`` are kept as read-only float arrays (or None);
    :attr:`leg_bounds` gives the strokes with (0, inf) where none are given.
    """

    modules: tuple
    twist_angles: tuple
    materials: tuple = None
    strokes: np.ndarray = None
    rate_limits: np.ndarray = None
    legs: np.ndarray = None
    working_modes: tuple = None

    def __post_init__(self):
        mods = tuple(self.modules)
        if not mods:
            raise ShrmError("Arm: an arm needs at least one module")
        for k, m in enumerate(mods, start=1):
            if not isinstance(m, ModuleType):
                raise ShrmError(f"Arm: modules[{k}] must be a ModuleType (shrm.modules.MODULE_TYPES), got {type(m).__name__}")
        ang = as_array(self.twist_angles, "twist_angles", "Arm")
        if ang.shape != (len(mods),):
            raise ShrmError(f"Arm: twist_angles must have shape ({len(mods)},), one per module, got {ang.shape}")
        if ang[0] != 0:
            raise ShrmError("Arm: twist_angles[0] must be 0 (module 1's base frame is the arm's base frame m_10)")
        mats = tuple(_material_default(m) for m in mods) if self.materials is None else tuple(self.materials)
        if len(mats) != len(mods):
            raise ShrmError(f"Arm: materials must have one dict per module ({len(mods)}), got {len(mats)}")
        checked = {}  # (id of a given dict, type) -> its checked copy (one dict shared by many modules)
        for k, (mat, m) in enumerate(zip(mats, mods), start=1):
            if (id(mat), type(m)) not in checked:
                checked[id(mat), type(m)] = _material(mat, f"materials[{k}]", m)
        object.__setattr__(self, "modules", mods)
        object.__setattr__(self, "twist_angles", tuple(float(a) for a in ang))
        object.__setattr__(self, "materials", tuple(checked[id(mat), type(m)] for mat, m in zip(mats, mods)))
        n, dof = len(mods), max(m.dof for m in mods)
        pad = (np.arange(dof)[None, :] < np.array([m.dof for m in mods])[:, None]) if len({m.dof for m in mods}) > 1 \
            else None  # (an arm mixing dofs: its limits are padded as its legs, shrm.arm.limits)
        strokes = check_strokes(self.strokes, n, dof, mask=pad)
        legs = self._checked_legs(self.legs, n, dof)
        check_legs_in_strokes(legs, strokes)
        object.__setattr__(self, "strokes", strokes)
        object.__setattr__(self, "rate_limits", check_per_leg(self.rate_limits, "rate_limits", "m/s", n, dof,
                                                              mask=pad))
        object.__setattr__(self, "legs", legs)
        object.__setattr__(self, "working_modes", _working_modes(self.working_modes, n, dof))

    def __eq__(self, other):
        """Equal arms: the same modules, twist angles, materials and leg limits (arrays by value)."""
        if other.__class__ is not self.__class__:
            return NotImplemented
        same = (lambda a, b: a is b if a is None or b is None else np.array_equal(a, b, equal_nan=True))
        return (self.modules == other.modules and self.twist_angles == other.twist_angles
                and self.materials == other.materials and self.working_modes == other.working_modes
                and all(same(getattr(self, k), getattr(other, k)) for k in ("strokes", "rate_limits", "legs")))

    @classmethod
    def alternating(cls, modules, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), materials=None, *,
                    strokes=None, rate_limits=None, legs=None, working_modes=None):
        """The paper's arm: module i >= 2 turned Rz(twist_angle (-1)**i) from module i-1 (Eq. 19);
        ``materials``, ``strokes`` (n, dof, 2) (m), ``rate_limits`` (n, dof) (m/s) and ``legs``
        (n, dof) (m) and ``working_modes`` as in :class:`Arm`."""
        modules = tuple(modules)
        return cls(modules, _alternating_angles(len(modules), twist_angle), materials,
                   strokes=strokes, rate_limits=rate_limits, legs=legs, working_modes=working_modes)

    @classmethod
    def from_config(cls, cfg):
        """The arm of an :class:`~shrm.io.config.ArmConfig`: its modules (each config's
        ``module``, built by its type), the twist angles (alternating ones of ``twist_deg``,
        Eq. 19, where a module gives no ``twist_deg`` of its own), per-module materials, the
        config's legs, its working modes (``mode`` / ``pose_hint``), and its strokes and rate
        limits when every module has them (None when no module has; a config with some is a
        ShrmError naming the first module without)."""
        mods = tuple(m.module for m in cfg.modules)
        angles = np.array(_alternating_angles(len(mods), np.deg2rad(cfg.twist_deg)), dtype=float)
        for k, m in enumerate(cfg.modules):
            if m.twist_deg is not None:
                angles[k] = np.deg2rad(m.twist_deg)
        return cls(mods, angles, tuple(m.material for m in cfg.modules),
                   strokes=_every_module(cfg, "stroke"), rate_limits=_every_module(cfg, "rate_max"),
                   legs=[m.legs for m in cfg.modules],
                   working_modes=[m.mode if m.mode is not None else m.pose_hint for m in cfg.modules])

    @cached_property
    def leg_bounds(self):
        """(n, dof, 2) read-only [lower, upper] of every leg (m): :attr:`strokes`, or (0, inf)
        when the arm has none."""
        return leg_bounds(self.strokes, self.n, self.dof)

    @property
    def n(self):
        """Number of modules."""
        return len(self.modules)

    def _checked_legs(self, legs, n, dof):
        """The nominal legs (n, dof) (m) checked (:func:`~shrm.arm.limits.check_per_leg`), their
        padding NaN; per-module lists of an arm mixing dofs are padded (:func:`pad_rows`)."""
        mask = np.array([[j < m.dof for j in range(dof)] for m in self.modules])
        if legs is None or mask.all():
            return check_per_leg(legs, "legs", "m", n, dof)
        a = pad_rows(legs) if not isinstance(legs, np.ndarray) else np.asarray(legs, float)
        if a.shape != (n, dof):
            raise ShrmError(f"Arm: legs must have shape ({n}, {dof}) (module, leg in m; NaN beyond a module's "
                            f"dof), got {a.shape}")
        checked = check_per_leg(np.where(mask, a, 1.0), "legs", "m", n, dof)
        out = np.where(mask, checked, np.nan)
        out.flags.writeable = False
        return out

    @cached_property
    def dof(self):
        """Columns D of the per-leg arrays (..., n, D): the largest dof of the modules (every
        module's dof on an arm of one dof; the module doc's layout)."""
        return max(m.dof for m in self.modules)

    @cached_property
    def dofs(self):
        """(n,) tuple of the modules' dof."""
        return tuple(m.dof for m in self.modules)

    @property
    def mixed_dof(self):
        """True when the modules' dofs differ (the per-leg arrays are padded)."""
        return len(set(self.dofs)) > 1

    @cached_property
    def leg_mask(self):
        """(n, D) read-only bool: True on module k's columns [:dof_k], False on the padding."""
        mask = np.arange(self.dof)[None, :] < np.array(self.dofs)[:, None]
        mask.flags.writeable = False
        return mask

    @cached_property
    def groups(self):
        """The modules by type: tuple of (stacked module (:meth:`ModuleType.stack`), their
        positions (k,) int, their materials {name: (k,)}), in order of first appearance."""
        by_type = {}
        for k, m in enumerate(self.modules):
            by_type.setdefault(type(m), []).append(k)
        out = []
        for cls, idx in by_type.items():
            mat = {name: np.array([self.materials[k][name] for k in idx]) for name in _material_default(cls)}
            out.append((cls.stack([self.modules[k] for k in idx]), np.array(idx), mat))
        return tuple(out)

    def per_module(self, fn, *arrays, tail, legwise=None, legwise_out=False):
        """Evaluate ``fn(stacked_module, materials, *parts)`` for each group of modules and put the
        results in module order.

        ``arrays`` have shape (..., n, x): each group gets its rows (..., k, x).  On an arm mixing
        dofs a per-leg array (poses, legs: ``legwise``, a bool per array; None: every array) is
        cut to the group's first dof columns.  ``fn`` returns (..., k) + ``tail``; the result has
        shape (..., n) + ``tail``; ``legwise_out``: the result is per-leg (``tail`` ends in
        :attr:`dof`), a group's part fills its first dof columns and the padding is NaN.  With
        one type of module ``fn`` is called once on the whole arrays (no copies).
        """
        if len(self.groups) == 1:
            mod, _, mat = self.groups[0]
            return fn(mod, mat, *arrays)
        legwise = (True,) * len(arrays) if legwise is None else tuple(legwise)
        out, tail = None, tuple(tail)
        for mod, idx, mat in self.groups:
            cut = self.mixed_dof and mod.dof < self.dof
            part = fn(mod, mat, *(a[..., idx, :mod.dof] if cut and lw else a[..., idx, :]
                                  for a, lw in zip(arrays, legwise)))
            if out is None:
                lead = part.shape[:part.ndim - len(tail) - 1]
                out = np.empty(lead + (self.n,) + tail, part.dtype)
                if legwise_out and self.mixed_dof:
                    out[...] = np.nan
            cols = slice(0, mod.dof) if cut and legwise_out else slice(None)
            out[(..., idx) + (slice(None),) * (len(tail) - 1) + (cols,) * bool(tail)] = part
        return out

    @cached_property
    def sizes(self):
        """(n,) length scale of every module (m), :attr:`ModuleType.size`."""
        return np.array([float(m.size) for m in self.modules])

    def check_array(self, x, name, where, finite=True, positive=False):
        """``x`` (poses, legs, rates) as a float array of shape (..., n, dof), or a ShrmError
        naming ``name`` (:func:`shrm.argcheck.as_array`).  On an arm mixing dofs only the
        modules' own columns are checked and the padding is made NaN (a copy)."""
        if not self.mixed_dof:
            return as_array(x, name, where, tail=(self.n, self.dof), finite=finite, positive=positive)
        a = as_array(x, name, where, tail=(self.n, self.dof), finite=False)
        as_array(np.where(self.leg_mask, a, 1.0), name, where, finite=finite, positive=positive)
        return np.where(self.leg_mask, a, np.nan)

    def transforms(self, poses):
        """m_i1 -> m_i0 transforms of every module, (..., n, 4, 4), at poses (..., n, dof)."""
        return self.per_module(lambda m, _, p: m.transform(p), poses, tail=(4, 4))

    def jacobians(self, poses, *, engine=None):
        """Module Jacobians (..., n, 6, 6) at poses (..., n, dof) (:meth:`ModuleType.jacobian`)."""
        return self.per_module(lambda m, _, p: m.jacobian(p, engine=engine), poses, tail=(6, 6))

    def spring_stiffness(self, legs, poses):
        """Spring stiffnesses (..., n, 6) (N/m) of every module with its material."""
        return self.per_module(lambda m, mat, r, p: m.spring_stiffness(r, p, mat), legs, poses, tail=(6,))

    @property
    def compiled_transform(self):
        """True when every module's transform is computed by the compiled arm frames."""
        return all(m.compiled_transform for m in self.modules)
