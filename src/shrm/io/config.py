"""The TOML configuration of an arm (read with the standard library's ``tomllib``).

Schema (SI units; see README.md "Config file")::

    title = "optional text"
    type = "2-UPS/PS+RPS"             # optional, the module type of every module (the default)
    twist_deg = 60.0                  # optional, deg, angle between consecutive modules
    stroke = [0.8, 1.6]               # optional, m, [r_min, r_max] of every leg (the default of
                                      #   every module), or [[min1, max1], [min2, max2], [min3, max3]]
    rate_max = 0.6                    # optional, m/s, |rate| limit of every leg (the default of
                                      #   every module), or 3 numbers, one per leg r1, r2, r3
    [material]                        # optional; defaults are the paper's values
    E = 2.11e11                       # Pa
    S = 0.0013                        # m^2, leg cross-section
    EI = 26502.0                      # N m^2, bending stiffness of the constraint legs
    G = 80e9                          # Pa, shear modulus    } accepted; no leg carries torsion
    J = 2.512e-7                      # m^4, polar moment    } (S joints), so they change nothing
    [load]                            # optional, at o_n in the base frame m_10
    force = [fx, fy, fz]              # N
    torque = [tx, ty, tz]             # N m
    [[modules]]                       # one table per module, bottom to top
    type = "2-UPS/PS+RPS"             # optional, this module's type (default: the top-level type)
    L = 1.1                           # m, base circumradius
    l = 0.9                           # m, platform circumradius
    legs = [1.1, 1.3, 1.4]            # m, (r1, r2, r3)
    rates = [0.5, 0.5, 0.5]           # optional, m/s (default 0)
    stroke = [[0.9, 1.3], [1.0, 1.5], [1.0, 1.5]]   # optional, m: this module's strokes, one
                                      #   [r_min, r_max] for its 3 legs or one per leg r1, r2, r3
    rate_max = [0.6, 0.6, 0.8]        # optional, m/s: this module's limits, one number or 3
    mode = 0                          # optional: index into the sorted real modes, or
    pose_hint = [Z, beta, lambda]     # optional: the mode nearest this pose (m, rad)
    material = { E = ... }            # optional per-module override of [material]
    [sweep]                           # optional, read by ``shrm sweep`` only (docs/maps.md)
    leg_min = 0.9                     # m: one number, one per module, or [r1, r2, r3] per module
    leg_max = 1.5                     # m: the same forms (default: the strokes, else each config
                                      #   leg -/+ 20 %)
    method = "sobol"                  # "uniform" (default), "sobol" or "grid"
    seed = 0                          # non-negative integer (default 0)

A module's ``stroke`` and ``rate_max`` replace the top-level ones (each key on its own); with
neither given the module has none (``None`` in :class:`ModuleConfig`).  Either every module has
a stroke or none has (the same for ``rate_max``): an arm holds its limits as one array
(:class:`shrm.arm.model.Arm`).  Checked: finite, 0 < r_min < r_max, rate_max > 0; the
module's ``legs`` inside its strokes (r_min <= r_j <= r_max) and its ``rates`` within its
limits (|rate_j| <= rate_max_j), the bounds included.

Known module types: :data:`shrm.modules.MODULE_TYPES`.  From Python, :func:`parse_config` also
takes any mapping for a table; tuples, ranges, other sequences and 1-D numpy arrays for lists;
numpy integer and floating scalars (and 0-d arrays), fractions and decimals for numbers.  Bools,
complex numbers, text, NaN and infinities are rejected, each naming its key.
"""
import decimal
import math
import numbers
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ..conventions import MATERIAL_DEFAULT, TWIST_DEG_DEFAULT
from ..errors import ShrmError
from ..modules import DEFAULT_MODULE_TYPE, module_type

_TOP = {"title", "type", "twist_deg", "material", "load", "modules", "sweep", "stroke", "rate_max"}
_MODULE = {"type", "L", "l", "legs", "rates", "mode", "pose_hint", "material", "stroke", "rate_max"}
_MATERIAL = set(MATERIAL_DEFAULT)
_LOAD = {"force", "torque"}
_SWEEP = {"leg_min", "leg_max", "method", "seed"}


@dataclass(frozen=True)
class ModuleConfig:
    """One checked ``[[modules]]`` table (SI units).

    L, l : float                    base and platform circumradii (m)
    legs : (3,) tuple of float      leg lengths r1, r2, r3 (m)
    rates : (3,) tuple of float     leg rates (m/s)
    mode : int or None              index into the sorted real assembly modes
    pose_hint : (3,) tuple or None  (Z m, beta rad, lambda rad): the mode nearest it
    material : dict                 E (Pa), S (m^2), EI (N m^2), G (Pa), J (m^4)
    type : str                      the module type's name
    stroke : (3, 2) tuple or None   ((r_min, r_max) of r1, r2, r3) (m); None: no stroke limits
    rate_max : (3,) tuple or None   |rate| limit of r1, r2, r3 (m/s); None: no rate limits
    """

    L: float
    l: float
    legs: tuple
    rates: tuple = (0.0, 0.0, 0.0)
    mode: int | None = None
    pose_hint: tuple | None = None
    material: dict = field(default_factory=lambda: dict(MATERIAL_DEFAULT))
    type: str = DEFAULT_MODULE_TYPE
    stroke: tuple | None = None
    rate_max: tuple | None = None


@dataclass(frozen=True)
class ArmConfig:
    modules: tuple
    twist_deg: float = TWIST_DEG_DEFAULT
    material: dict = field(default_factory=lambda: dict(MATERIAL_DEFAULT))
    force: tuple = (0.0, 0.0, 0.0)
    torque: tuple = (0.0, 0.0, 0.0)
    title: str = ""
    type: str = DEFAULT_MODULE_TYPE  # the default of the modules' type
    #: the optional [sweep] table, checked (leg limits (m) as a number, one per module or
    #: (r1, r2, r3) per module; method; seed); shrm.sweep.settings resolves it
    sweep: dict = field(default_factory=dict)

    @property
    def n(self):
        return len(self.modules)

    @property
    def wrench(self):
        return tuple(self.force) + tuple(self.torque)

    def replace(self, **kw):
        return replace(self, **kw)


#: types that are sequences but not lists of numbers or tables
_NOT_A_LIST = (str, bytes, bytearray, memoryview)


def _show(v, limit=60):
    """A bad value in one short line, for a message (an array by its shape, long text cut)."""
    if isinstance(v, np.ndarray) and v.ndim != 1:
        return f"an array of shape {v.shape}"
    text = " ".join(line.strip() for line in repr(v).splitlines())
    return text if len(text) <= limit else text[:limit - 3] + "..."


#: the largest length of a config (m): 2**1020, 1.1e307, leaves room for the sums and differences
#: of a module's lengths (the mean of its three legs, the distance of two poses), which overflow
#: past about 6e307 m -- numpy's RuntimeWarnings before a later error, instead of one line
LENGTH_MAX_M = 2.0 ** 1020


def _length(v, key):
    """A length (m): a positive number, at most LENGTH_MAX_M."""
    x = _number(v, key, positive=True)
    if x > LENGTH_MAX_M:
        raise ShrmError(f"{key}: a length must be at most {LENGTH_MAX_M:.3g} m (beyond, sums of the module's "
                        f"lengths overflow), got {x:g} m")
    return x


def _lengths(v, key, n=3):
    """A list of ``n`` lengths (m), each as :func:`_length`."""
    return tuple(_length(x, f"{key}[{i}]") for i, x in enumerate(_vector(v, key, n, positive=True)))


def _number(v, key, positive=False):
    """A real number as a float: int, float, numpy integer or floating scalar (or 0-d array),
    Fraction, Decimal; not a bool, complex, string, NaN or infinity."""
    if isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "iuf":
        v = v[()]
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, decimal.Decimal)):
        raise ShrmError(f"{key}: expected a number, got {_show(v)}")
    try:
        x = float(v)
    except (OverflowError, ValueError):  # an int beyond the float range, Decimal('sNaN')
        raise ShrmError(f"{key}: must be finite (|x| < 1.8e308), got {_show(v)}") from None
    if not math.isfinite(x):
        raise ShrmError(f"{key}: must be finite, got {x}")
    if positive and x <= 0:
        raise ShrmError(f"{key}: must be positive, got {x}")
    return x


def _is_list(v):
    """Whether ``v`` is a list as a config holds one: a list, tuple, other sequence (not text or
    bytes) or a 1-D numpy array."""
    if isinstance(v, np.ndarray):
        return v.ndim == 1
    return isinstance(v, Sequence) and not isinstance(v, _NOT_A_LIST)


def _vector(v, key, n=3, positive=False):
    if not _is_list(v) or len(v) != n:
        raise ShrmError(f"{key}: expected a list of {n} numbers, got {_show(v)}")
    return tuple(_number(x, f"{key}[{i}]", positive) for i, x in enumerate(v))


def _index(v, key):
    """A non-negative integer (int, numpy integer or 0-d integer array; not a bool or float)."""
    if isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "iu":
        v = v[()]
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Integral) or v < 0:
        raise ShrmError(f"{key}: expected a non-negative integer index, got {_show(v)}")
    return int(v)


def _type(v, key):
    if not isinstance(v, str):
        raise ShrmError(f"{key}: expected a string, got {_show(v)}")
    return module_type(v, key).type_name


def _table(v, where):
    if not isinstance(v, Mapping):
        raise ShrmError(f"{where}: expected a table, got {_show(v)}")
    return v


def _unknown(d, allowed, where):
    extra = sorted(set(d) - allowed, key=lambda k: (not isinstance(k, str), str(k)))
    if extra:
        raise ShrmError(f"{where}: unknown key {_show(extra[0])} (allowed: {', '.join(sorted(allowed))})")


def _material(d, base, where):
    _unknown(_table(d, where), _MATERIAL, where)
    out = dict(base)
    for k, v in d.items():
        out[k] = _number(v, f"{where}.{k}", positive=True)
    return out


def _limit(v, key, n):
    """A [sweep] leg limit (m): one positive number, a list of n (one per module), or a list of
    n lists of 3 (one per leg); returned as a float or (nested) tuples of floats."""
    if not _is_list(v):
        return _length(v, key)
    if len(v) != n:
        raise ShrmError(f"{key}: expected one number, or a list of {n} (one per module), got {_show(v)}")
    return tuple(_lengths(x, f"{key}[{i}]") if _is_list(x) else _length(x, f"{key}[{i}]") for i, x in enumerate(v))


def _pair(v, key, leg=""):
    """One stroke [r_min, r_max] (m) as a (float, float) tuple, 0 < r_min < r_max."""
    lo, hi = _lengths(v, key, n=2)
    if not lo < hi:
        raise ShrmError(f"{key}: r_min must be below r_max{leg}, got [{lo}, {hi}] m")
    return lo, hi


def _stroke(v, key):
    """A stroke (m): [r_min, r_max] for all 3 legs, or [[min1, max1], [min2, max2], [min3,
    max3]] one per leg r1, r2, r3; returned as a (3, 2) tuple of tuples of floats."""
    if _is_list(v) and len(v) == 2 and not any(_is_list(x) for x in v):
        return (_pair(v, key),) * 3
    if _is_list(v) and len(v) == 3 and all(_is_list(x) for x in v):
        return tuple(_pair(x, f"{key}[{j}]", f" (leg r{j + 1})") for j, x in enumerate(v))
    raise ShrmError(f"{key}: expected [r_min, r_max] or one per leg, [[min1, max1], [min2, max2], "
                    f"[min3, max3]] (m), got {_show(v)}")


def _rate_max(v, key):
    """A leg rate limit (m/s): one positive number for the 3 legs, or 3; a (3,) tuple of floats."""
    if _is_list(v):
        return _vector(v, key, positive=True)
    return (_number(v, key, positive=True),) * 3


def _check_limits(w, cfg, stroke_key, rate_key):
    """ShrmError unless module ``w``'s legs lie in its strokes and its rates within its limits
    (the bounds included); ``stroke_key``, ``rate_key``: where the limits were given."""
    stroke, rate_max = cfg.stroke, cfg.rate_max
    for j, r in enumerate(cfg.legs if stroke is not None else ()):
        lo, hi = stroke[j]
        if not lo <= r <= hi:
            raise ShrmError(f"{w}.legs: leg r{j + 1} = {r} m is outside its stroke [{lo}, {hi}] m ({stroke_key})")
    for j, q in enumerate(cfg.rates if rate_max is not None else ()):
        if not abs(q) <= rate_max[j]:
            raise ShrmError(f"{w}.rates: leg r{j + 1} rate {q} m/s exceeds its rate_max {rate_max[j]} m/s "
                            f"(|rate| <= rate_max; {rate_key})")


def _module(m, w, material, arm_type, limits):
    """The :class:`ModuleConfig` of the ``[[modules]]`` table ``m`` named ``w``; ``limits``: the
    top-level (stroke, rate_max), each None when not given."""
    _unknown(_table(m, w), _MODULE, w)
    for k in ("L", "l", "legs"):
        if k not in m:
            raise ShrmError(f"{w}: missing key {k!r}")
    mode = m.get("mode")
    mode = None if mode is None else _index(mode, f"{w}.mode")
    if mode is not None and "pose_hint" in m:
        raise ShrmError(f"{w}: give either 'mode' or 'pose_hint', not both")
    cfg = ModuleConfig(
        L=_length(m["L"], f"{w}.L"),
        l=_length(m["l"], f"{w}.l"),
        legs=_lengths(m["legs"], f"{w}.legs"),
        rates=_vector(m.get("rates", [0.0, 0.0, 0.0]), f"{w}.rates"),
        mode=mode,
        pose_hint=_vector(m["pose_hint"], f"{w}.pose_hint") if "pose_hint" in m else None,
        material=_material(m.get("material", {}), material, f"{w}.material"),
        type=_type(m.get("type", arm_type), f"{w}.type"),
        stroke=_stroke(m["stroke"], f"{w}.stroke") if "stroke" in m else limits[0],
        rate_max=_rate_max(m["rate_max"], f"{w}.rate_max") if "rate_max" in m else limits[1],
    )
    _check_limits(w, cfg, f"{w}.stroke" if "stroke" in m else "the top-level stroke",
                  f"{w}.rate_max" if "rate_max" in m else "the top-level rate_max")
    return cfg


def _all_or_none(mods, key):
    """ShrmError when some modules have ``key`` (stroke, rate_max) and others not."""
    has = [getattr(m, key) is not None for m in mods]
    if any(has) and not all(has):
        raise ShrmError(f"modules[{has.index(False) + 1}]: no {key}, while modules[{has.index(True) + 1}] has one; "
                        f"give every module a {key}, or one at top level (the default of every module)")


def _sweep(d, n):
    """The checked [sweep] table of an arm of n modules (its keys' forms; the sweep checks
    the rest: leg_min < leg_max, the method's name)."""
    _unknown(_table(d, "sweep"), _SWEEP, "sweep")
    out = {k: _limit(d[k], f"sweep.{k}", n) for k in ("leg_min", "leg_max") if k in d}
    if "method" in d:
        if not isinstance(d["method"], str):
            raise ShrmError(f"sweep.method: expected a string, got {_show(d['method'])}")
        out["method"] = d["method"]
    if "seed" in d:
        out["seed"] = _index(d["seed"], "sweep.seed")
    return out


def parse_config(data, source="config"):
    """Validate a config mapping (as from ``tomllib``) and return an :class:`ArmConfig`.

    Parameters
    ----------
    data : mapping
        The config as nested dicts, lists and numbers (SI units, README "Config file"); Python
        callers may also pass other mappings, tuples and other sequences, 1-D numpy vectors,
        numpy scalars, fractions and decimals (module docstring).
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
    material = _material(data.get("material", {}), MATERIAL_DEFAULT, "material")
    load = _table(data.get("load", {}), "load")
    _unknown(load, _LOAD, "load")
    force = _vector(load.get("force", [0.0, 0.0, 0.0]), "load.force")
    torque = _vector(load.get("torque", [0.0, 0.0, 0.0]), "load.torque")
    limits = (_stroke(data["stroke"], "stroke") if "stroke" in data else None,
              _rate_max(data["rate_max"], "rate_max") if "rate_max" in data else None)
    if "modules" not in data:
        raise ShrmError(f"{source}: missing key 'modules' (one [[modules]] table per module)")
    mods = data["modules"]
    if not _is_list(mods) or not len(mods):
        raise ShrmError(f"modules: expected one or more [[modules]] tables, got {_show(mods)}")
    out = [_module(m, f"modules[{i}]", material, arm_type, limits) for i, m in enumerate(mods, start=1)]
    _all_or_none(out, "stroke")
    _all_or_none(out, "rate_max")
    return ArmConfig(modules=tuple(out), twist_deg=twist, material=material, force=force,
                     torque=torque, title=title, type=arm_type, sweep=_sweep(data.get("sweep", {}), len(out)))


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
