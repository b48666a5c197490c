"""The TOML configuration of an arm (read with the standard library's ``tomllib``).

Schema (SI units; README.md "Config file" shows it for the default module type)::

    title = "optional text"
    type = "..."                      # optional, the module type of every module (default:
                                      #   shrm.modules.DEFAULT_MODULE_TYPE)
    twist_deg = 60.0                  # optional, deg: module i >= 2 turned twist_deg (-1)**i
                                      #   about z from module i-1 (the alternating rule)
    stroke = [0.8, 1.6]               # optional, m, [r_min, r_max] of every leg (the default of
                                      #   every module), or one [min, max] per leg of the type
    rate_max = 0.6                    # optional, m/s, |rate| limit of every leg (the default of
                                      #   every module), or one number per leg of the type
    [material]                        # optional; keys of the modules' types (material_keys),
    E = 2.11e11                       #   each positive; defaults: each type's material_default
    [load]                            # optional, at o_n in the base frame m_10
    force = [fx, fy, fz]              # N
    torque = [tx, ty, tz]             # N m
    [[modules]]                       # one table per module, bottom to top
    type = "..."                      # optional, this module's type (default: the top-level type)
    <the type's own keys>             # its config_keys (e.g. circumradii, m): ModuleType.from_table
    legs = [...]                      # m, one length per leg (the type's leg_names)
    rates = [...]                     # optional, m/s, one per leg (default 0)
    stroke = [[...], ...]             # optional, m: this module's strokes, one [r_min, r_max]
                                      #   for all its legs or one per leg
    rate_max = [...]                  # optional, m/s: this module's limits, one number or one per leg
    mode = 0                          # optional: index into the sorted real modes, or
    pose_hint = [...]                 # optional: the mode nearest this pose (the type's
                                      #   pose_names, in its pose_units)
    twist_deg = 30.0                  # optional, deg: R(m_(i-1)1 <- m_i0) = Rz(twist_deg) of this
                                      #   module (replaces the alternating rule for it; module 1: 0)
    material = { E = ... }            # optional per-module override of [material]
    inertia = { ... }                 # optional, this module's bodies (:mod:`.configinertia`)
    gravity, [payload], [inertia]     # optional, the inertia model (:mod:`.configinertia`,
                                      #   docs/dynamics.md): read by ``shrm dynamics``
    [sweep]                           # optional, read by ``shrm sweep`` only (docs/maps.md)
    leg_min = 0.9                     # m: one number, one per module, or one per leg per module
    leg_max = 1.5                     # m: the same forms (default: the strokes, else each config
                                      #   leg -/+ 20 %)
    method = "sobol"                  # "uniform" (default), "sobol" or "grid"
    seed = 0                          # non-negative integer (default 0)

A ``[[modules]]`` table is read by its type (:class:`shrm.modules.base.ModuleType`): the keys
above are checked with the type's ``dof`` and ``leg_names``, its own keys by its ``from_table``;
any other key is refused, naming it.  Modules of different types may be stacked.

A module's ``stroke`` and ``rate_max`` replace the top-level ones (each key on its own); with
neither given the module has none (``None`` in :class:`ModuleConfig`).  Either every module has
a stroke or none has (the same for ``rate_max``): an arm holds its limits as one array
(:class:`shrm.arm.model.Arm`).  Checked: finite, 0 < r_min < r_max, rate_max > 0; the
module's ``legs`` inside its strokes (r_min <= r_j <= r_max) and its ``rates`` within its
limits (|rate_j| <= rate_max_j), the bounds included.

Known module types: :data:`shrm.modules.MODULE_TYPES`.  From Python, :func:`parse_config` also
takes any mapping for a table and the other forms of :mod:`shrm.io.configvalues`.
"""
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from ..conventions import TWIST_DEG_DEFAULT
from ..dynamics.inertia import GRAVITY_DEFAULT, ArmInertia, Body, ModuleInertia
from ..errors import ShrmError
from ..modules import DEFAULT_MODULE_TYPE, MODULE_TYPES, ModuleType, module_type
from . import configinertia
from .configlimits import TopLimits, _check_limits, _limit, _rate_max, _stroke
from .configvalues import (LENGTH_MAX_M, _index, _is_list, _length, _lengths, _number, _show, _table,  # noqa: F401
                           _unknown, _vector)

#: the arm's body for clearance (m, >= 0; :mod:`shrm.scene.body`): arm-wide or per module
_BODY = {"leg_radius", "platform_radius"}
_TOP = {"title", "type", "twist_deg", "material", "load", "modules", "sweep", "stroke", "rate_max", "gravity", "payload",
        "inertia"} | _BODY
#: the keys of every [[modules]] table, whatever its type (its own keys: ModuleType.config_keys)
_MODULE_GENERIC = {"type", "legs", "rates", "mode", "pose_hint", "material", "stroke", "rate_max", "twist_deg",
                   "inertia"} | _BODY
_LOAD = {"force", "torque"}
_SWEEP = {"leg_min", "leg_max", "method", "seed"}


def _own_keys(cls):
    """The keys of a type's own entries of a [[modules]] table (its config_keys)."""
    return tuple(k for k, _ in cls.config_keys)


def _material_names(cls):
    """The material keys a module of type ``cls`` accepts: its material_keys and the keys of its
    material_default (SI units)."""
    return set(cls.material_keys) | set(cls.material_default)


#: the keys of a [[modules]] table of the default type, and of any type's [material] (for tests
#: that sample keys)
_MODULE = _MODULE_GENERIC | set(_own_keys(MODULE_TYPES[DEFAULT_MODULE_TYPE]))
_MATERIAL = set().union(*(_material_names(cls) for cls in MODULE_TYPES.values()))


@dataclass(frozen=True)
class ModuleConfig:
    """One checked ``[[modules]]`` table (SI units), read by its module type.

    module : ModuleType             the module (its type's own parameters, e.g. sizes in m)
    legs : (dof,) tuple of float    leg lengths, in the type's leg_names order (m)
    rates : (dof,) tuple of float   leg rates (m/s); None (default): 0
    mode : int or None              index into the sorted real assembly modes
    pose_hint : (dof,) tuple or None  a pose (the type's pose_names and pose_units): the mode
                                    nearest it
    material : dict                 the type's material entries (SI units); None (default):
                                    its material_default
    stroke : (dof, 2) tuple or None ((r_min, r_max) of each leg) (m); None: no stroke limits
    rate_max : (dof,) tuple or None |rate| limit of each leg (m/s); None: no rate limits
    twist_deg : float or None       deg, Rz angle of this module on the previous one's platform;
                                    None: the arm's alternating rule
    inertia : ModuleInertia or None its bodies (:mod:`shrm.dynamics.inertia`); None: massless
                                    (not part of :meth:`as_dict`, the sweep's identity)
    leg_radius, platform_radius : float or None   m, >= 0: the capsules around its legs and
                                    the disc around its platform (:mod:`shrm.scene.body`); None: 0

    Derived: :attr:`type` (the type's name), :attr:`params` (the type's own entries {key:
    float}, :meth:`ModuleType.to_table`) and :attr:`dof`; a type's own key also reads as an
    attribute (``params[key]`` is the documented form).  Built by :func:`parse_config`, or by
    hand with a module object (``ModuleConfig(module=..., legs=...)``).
    """

    module: ModuleType
    legs: tuple
    rates: tuple = None
    mode: int | None = None
    pose_hint: tuple | None = None
    material: dict = None
    stroke: tuple | None = None
    rate_max: tuple | None = None
    twist_deg: float | None = None
    inertia: object = None
    leg_radius: float | None = None
    platform_radius: float | None = None

    def __post_init__(self):
        if not isinstance(self.module, ModuleType):
            raise ShrmError(f"ModuleConfig: module must be a ModuleType (shrm.modules.MODULE_TYPES), "
                            f"got {_show(self.module)}")
        object.__setattr__(self, "legs", tuple(float(x) for x in self.legs))
        if self.rates is None:
            object.__setattr__(self, "rates", (0.0,) * self.module.dof)
        if self.material is None:
            object.__setattr__(self, "material", dict(self.module.material_default))

    @property
    def type(self):
        """The module type's name (its config ``type``)."""
        return self.module.type_name

    @property
    def params(self):
        """The type's own entries {key: float} (:meth:`ModuleType.to_table`)."""
        return self.module.to_table()

    @property
    def dof(self):
        """Legs (and pose coordinates) of the module."""
        return self.module.dof

    def as_dict(self):
        """The module as plain data: the type's own entries (:attr:`params`), legs, rates, mode,
        pose_hint, material, type, stroke, rate_max, and twist_deg when given (the layout a
        sweep store keeps as the config's identity, :meth:`ArmConfig.as_dict`)."""
        out = {**self.params, "legs": self.legs, "rates": self.rates, "mode": self.mode, "pose_hint": self.pose_hint,
               "material": dict(self.material), "type": self.type, "stroke": self.stroke, "rate_max": self.rate_max}
        if self.twist_deg is not None:
            out["twist_deg"] = self.twist_deg
        return out

    def __getattr__(self, name):
        # a type's own key as an attribute (only reached for names that are no field)
        module = self.__dict__.get("module")
        if module is not None and name in _own_keys(type(module)):
            return self.params[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")


@dataclass(frozen=True)
class ArmConfig:
    modules: tuple
    twist_deg: float = TWIST_DEG_DEFAULT
    #: the top-level [material] over the default type's material_default (SI units)
    material: dict = field(default_factory=lambda: dict(MODULE_TYPES[DEFAULT_MODULE_TYPE].material_default))
    force: tuple = (0.0, 0.0, 0.0)
    torque: tuple = (0.0, 0.0, 0.0)
    title: str = ""
    type: str = DEFAULT_MODULE_TYPE  # the default of the modules' type
    #: the optional [sweep] table, checked (leg limits (m) as a number, one per module or one
    #: per leg per module; method; seed); shrm.sweep.settings resolves it
    sweep: dict = field(default_factory=dict)
    #: the inertia model's top-level keys (:mod:`.configinertia`): gravity (m/s^2, m_10) and the
    #: payload (a shrm.dynamics.Body in m_n1, None: massless); not part of :meth:`as_dict`
    gravity: tuple = GRAVITY_DEFAULT
    payload: object = None

    def arm_inertia(self):
        """The :class:`shrm.dynamics.ArmInertia` of the config: the modules' bodies (massless where
        none is given), the payload and gravity."""
        return ArmInertia(modules=tuple(m.inertia or ModuleInertia() for m in self.modules),
                          payload=self.payload or Body(), gravity=self.gravity)

    @property
    def n(self):
        return len(self.modules)

    @property
    def wrench(self):
        return tuple(self.force) + tuple(self.torque)

    def replace(self, **kw):
        return replace(self, **kw)

    def as_dict(self):
        """The config as plain data (dicts, tuples, numbers, text), each module as
        :meth:`ModuleConfig.as_dict`: what a sweep store keeps as the config's identity and a
        map's arm is checked against (the layout of ``dataclasses.asdict`` before module
        objects, so stores made before resume)."""
        return {"modules": [m.as_dict() for m in self.modules], "twist_deg": self.twist_deg,
                "material": dict(self.material), "force": self.force, "torque": self.torque, "title": self.title,
                "type": self.type, "sweep": dict(self.sweep)}


def _type(v, key):
    if not isinstance(v, str):
        raise ShrmError(f"{key}: expected a string, got {_show(v)}")
    return module_type(v, key)


def _material(d, base, where, allowed):
    """``base`` updated with the material table ``d`` (keys in ``allowed``, positive numbers)."""
    _unknown(_table(d, where), allowed, where)
    out = dict(base)
    for k, v in d.items():
        out[k] = _number(v, f"{where}.{k}", positive=True)
    return out


def _radius(v, key):
    """A body radius (m): a number >= 0."""
    x = _number(v, key)
    if x < 0:
        raise ShrmError(f"{key}: must be >= 0 m, got {x:g}")
    return x


def _body_radii(m, w, top):
    """A module's leg_radius and platform_radius: its own, else the top-level ones ``top``."""
    top = top or {}
    return {k: _radius(m[k], f"{w}.{k}") if k in m else top.get(k) for k in sorted(_BODY)}


def _module(m, w, top_material, arm_type, limits, first, top_inertia=None, top_body=None):
    """The :class:`ModuleConfig` of the ``[[modules]]`` table ``m`` named ``w``, read by its
    type; ``top_material``: the [material] entries given; ``limits``: the top-level
    :class:`~shrm.io.configlimits.TopLimits`; ``first``: True for module 1 (no previous module to twist from)."""
    _table(m, w)
    cls = _type(m.get("type", arm_type), f"{w}.type")
    _unknown(m, _MODULE_GENERIC | set(_own_keys(cls)), w)
    for k in (*_own_keys(cls), "legs"):
        if k not in m:
            raise ShrmError(f"{w}: missing key {k!r}")
    module = cls.from_table(m, w)
    mode = m.get("mode")
    mode = None if mode is None else _index(mode, f"{w}.mode")
    if mode is not None and "pose_hint" in m:
        raise ShrmError(f"{w}: give either 'mode' or 'pose_hint', not both")
    names, dof = tuple(cls.leg_names), cls.dof
    stroke, rate_max = limits.get(names)
    allowed = _material_names(cls)
    base = {**cls.material_default, **{k: v for k, v in top_material.items() if k in allowed}}
    cfg = ModuleConfig(
        module=module,
        legs=_lengths(m["legs"], f"{w}.legs", dof),
        rates=_vector(m.get("rates", [0.0] * dof), f"{w}.rates", dof),
        mode=mode,
        pose_hint=_vector(m["pose_hint"], f"{w}.pose_hint", dof) if "pose_hint" in m else None,
        material=_material(m.get("material", {}), base, f"{w}.material", allowed),
        stroke=_stroke(m["stroke"], f"{w}.stroke", names) if "stroke" in m else stroke,
        rate_max=_rate_max(m["rate_max"], f"{w}.rate_max", names) if "rate_max" in m else rate_max,
        twist_deg=_twist(m, w, first),
        inertia=_inertia(m, w, module, top_inertia),
        **_body_radii(m, w, top_body),
    )
    _check_limits(w, cfg, f"{w}.stroke" if "stroke" in m else "the top-level stroke",
                  f"{w}.rate_max" if "rate_max" in m else "the top-level rate_max")
    return cfg


def _inertia(m, w, module, top):
    """The module's ModuleInertia (its ``inertia`` keys over the top-level ones) or None."""
    if m.get("inertia") is None and top is None:
        return None
    return configinertia.merged(m.get("inertia"), top, w, len(module.legs_layout()))


def _twist(m, w, first):
    """A module's ``twist_deg`` (deg) or None; module 1 sits on the arm's base: 0 only."""
    if "twist_deg" not in m:
        return None
    t = _number(m["twist_deg"], f"{w}.twist_deg")
    if first and t != 0:
        raise ShrmError(f"{w}.twist_deg: module 1 has no previous module (its base frame is the arm's base frame "
                        f"m_10): give 0 or leave it out, got {t:g} deg")
    return t


def _all_or_none(mods, key):
    """ShrmError when some modules have ``key`` (stroke, rate_max) and others not."""
    has = [getattr(m, key) is not None for m in mods]
    if any(has) and not all(has):
        raise ShrmError(f"modules[{has.index(False) + 1}]: no {key}, while modules[{has.index(True) + 1}] has one; "
                        f"give every module a {key}, or one at top level (the default of every module)")


def _sweep(d, dofs):
    """The checked [sweep] table of an arm of modules with ``dofs`` legs each (its keys'
    forms; the sweep checks the rest: leg_min < leg_max, the method's name)."""
    _unknown(_table(d, "sweep"), _SWEEP, "sweep")
    out = {k: _limit(d[k], f"sweep.{k}", dofs) for k in ("leg_min", "leg_max") if k in d}
    if "method" in d:
        if not isinstance(d["method"], str):
            raise ShrmError(f"sweep.method: expected a string, got {_show(d['method'])}")
        out["method"] = d["method"]
    if "seed" in d:
        out["seed"] = _index(d["seed"], "sweep.seed")
    return out


def _top_material(d, arm_type):
    """(the [material] entries given, the ArmConfig's material: them over the default type's
    material_default); keys: those of any known type."""
    allowed = set().union(*(_material_names(cls) for cls in MODULE_TYPES.values()))
    given = _material(d, {}, "material", allowed)
    return given, {**arm_type.material_default, **given}


def parse_config(data, source="config"):
    """Validate a config mapping (as from ``tomllib``) and return an :class:`ArmConfig`.

    Parameters
    ----------
    data : mapping
        The config as nested dicts, lists and numbers (SI units, README "Config file"); Python
        callers may also pass other mappings, tuples and other sequences, 1-D numpy vectors,
        numpy scalars, fractions and decimals (:mod:`shrm.io.configvalues`).
    source : str
        Name of the source, for error messages.

    Returns
    -------
    ArmConfig

    Raises
    ------
    ShrmError
        Naming the key that is unknown, missing or bad.
    """
    if not isinstance(data, Mapping):
        raise ShrmError(f"{source}: expected a table at top level, got {_show(data)}")
    _unknown(data, _TOP, source)
    title = data.get("title", "")
    if not isinstance(title, str):
        raise ShrmError(f"title: expected a string, got {_show(title)}")
    arm_type = _type(data.get("type", DEFAULT_MODULE_TYPE), "type")
    twist = _number(data.get("twist_deg", TWIST_DEG_DEFAULT), "twist_deg")
    given, material = _top_material(data.get("material", {}), arm_type)
    load = _table(data.get("load", {}), "load")
    _unknown(load, _LOAD, "load")
    force = _vector(load.get("force", [0.0, 0.0, 0.0]), "load.force")
    torque = _vector(load.get("torque", [0.0, 0.0, 0.0]), "load.torque")
    top_inertia = configinertia.check_top_inertia(data)
    gravity, payload = configinertia.gravity(data), configinertia.payload(data)
    limits = TopLimits(data)
    limits.get(tuple(arm_type.leg_names))  # the top-level limits checked before the modules
    if "modules" not in data:
        raise ShrmError(f"{source}: missing key 'modules' (one [[modules]] table per module)")
    mods = data["modules"]
    if not _is_list(mods) or not len(mods):
        raise ShrmError(f"modules: expected one or more [[modules]] tables, got {_show(mods)}")
    top_body = {k: _radius(data[k], k) for k in _BODY if k in data}
    out = [_module(m, f"modules[{i}]", given, arm_type.type_name, limits, i == 1, top_inertia, top_body)
           for i, m in enumerate(mods, start=1)]
    _all_or_none(out, "stroke")
    _all_or_none(out, "rate_max")
    return ArmConfig(modules=tuple(out), twist_deg=twist, material=material, force=force, torque=torque,
                     title=title, type=arm_type.type_name, sweep=_sweep(data.get("sweep", {}), [m.dof for m in out]),
                     gravity=gravity, payload=payload if payload.mass or payload.inertia.any() else None)


def _utf8_text(raw, path):
    """The text of a config file's bytes: UTF-8 (TOML's encoding), a leading UTF-8 byte-order
    mark dropped; anything else is a ShrmError that says where and what to do."""
    if raw[:2] in (b"\xff\xfe", b"\xfe\xff"):
        raise ShrmError(f"{path}: the file is UTF-16 text; TOML files are UTF-8: save it as UTF-8")
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = raw[:e.start].count(b"\n") + 1
        raise ShrmError(f"{path}: not UTF-8 text (byte 0x{raw[e.start]:02x} at offset {e.start}, line {line}); "
                        "TOML files are UTF-8: save it as UTF-8") from None


def load_config(path):
    """Read and validate a TOML config file.

    Parameters
    ----------
    path : str or path
        The TOML file (README "Config file").

    Returns
    -------
    ArmConfig

    Raises
    ------
    ShrmError
        When the file is missing, unreadable, not TOML, or a key is bad (named).
    """
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except FileNotFoundError:
        raise ShrmError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise ShrmError(f"{path}: is a directory, not a TOML file") from None
    except OSError as e:
        raise ShrmError(f"{path}: cannot read: {e.strerror}") from None
    try:
        data = tomllib.loads(_utf8_text(raw, path))
    except tomllib.TOMLDecodeError as e:
        raise ShrmError(f"{path}: invalid TOML: {e}") from None
    return parse_config(data, str(path))
