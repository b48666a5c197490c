"""The inertia keys of a config (docs/dynamics.md, Config keys): ``gravity``, ``[payload]``,
a top-level ``[inertia]`` (every module's default) and each module's ``inertia`` table.

Schema (SI units; a mass not given is zero, and so is its inertia)::

    gravity = [0.0, 0.0, -9.81]       # optional, m/s^2 in m_10 (this default)
    [payload]                         # optional, fixed to the last platform (m_n1)
    mass = 2.0                        # kg, >= 0 (default 0)
    center = [0.0, 0.0, 0.05]         # m, in m_n1 (default 0)
    inertia = [0.01, 0.01, 0.02]      # kg m^2 about the centre, in m_n1: [Ixx, Iyy, Izz] or a
                                      #   3 x 3 list (symmetric; a real body's) (default 0)
    [inertia]                         # optional: the default of every module
    platform = { mass = 4.0, center = [0, 0, 0.02], inertia = [0.1, 0.1, 0.2] }   # in m_i1
    legs = { cylinder_mass = 1.2, cylinder_center = 0.3, cylinder_inertia = [0.02, 0.002],
             piston_mass = 0.6, piston_center = 0.25, piston_inertia = [0.01, 0.001] }
                                      # one table for every leg of the module's legs_layout, or a
                                      #   list of one table per leg (its order; as many as
                                      #   the type has legs); kg, m along the
                                      #   leg (the cylinder's from the base joint, the piston's
                                      #   from the platform joint), (I_t, I_a) kg m^2
    [[modules]]
    [modules.inertia.platform]        # optional: this module's platform and legs, each key
    mass = 4.0                        #   replacing the top-level [inertia]'s on its own
    [modules.inertia.legs]            #   (also inline: inertia = { platform = { ... } })

Every value is checked as the config's other keys are (:mod:`.configvalues`) and as a body
must be (:mod:`shrm.dynamics.inertia`); a bad one is a one-line ShrmError naming its key.
"""
from ..dynamics.inertia import GRAVITY_DEFAULT, Body, Leg, ModuleInertia
from ..errors import ShrmError
from .configvalues import _is_list, _number, _show, _table, _unknown, _vector

_BODY = {"mass", "center", "inertia"}
_LEG = {f"{p}_{q}" for p in ("cylinder", "piston") for q in ("mass", "center", "inertia")}
_MODULE = {"platform", "legs"}


def _checked(make, where):
    """``make()``, its ShrmError (a body that no real body is) named by ``where``."""
    try:
        return make()
    except ShrmError as e:
        raise ShrmError(f"{where}: {str(e).split(': ', 1)[-1]}") from None


def _mass(v, key):
    x = _number(v, key)
    if x < 0:
        raise ShrmError(f"{key}: a mass must be >= 0 (kg), got {x:g}")
    return x


def _tensor(v, key):
    """An inertia tensor (kg m^2): [Ixx, Iyy, Izz] (principal, in the frame's axes) or 3 x 3."""
    if _is_list(v) and len(v) == 3 and all(_is_list(r) for r in v):
        return tuple(_vector(r, f"{key}[{i}]") for i, r in enumerate(v))
    d = _vector(v, key)
    return tuple(tuple(d[i] if i == j else 0.0 for j in range(3)) for i in range(3))


def body(d, where):
    """The :class:`~shrm.dynamics.inertia.Body` of a table {mass, center, inertia}."""
    _unknown(_table(d, where), _BODY, where)
    kw = {}
    if "mass" in d:
        kw["mass"] = _mass(d["mass"], f"{where}.mass")
    if "center" in d:
        kw["center"] = _vector(d["center"], f"{where}.center")
    if "inertia" in d:
        kw["inertia"] = _tensor(d["inertia"], f"{where}.inertia")
    return _checked(lambda: Body(**kw), where)


def leg(d, where):
    """The :class:`~shrm.dynamics.inertia.Leg` of a table of its six keys."""
    _unknown(_table(d, where), _LEG, where)
    kw = {}
    for p in ("cylinder", "piston"):
        if f"{p}_mass" in d:
            kw[f"{p}_mass"] = _mass(d[f"{p}_mass"], f"{where}.{p}_mass")
        if f"{p}_center" in d:
            c = _number(d[f"{p}_center"], f"{where}.{p}_center")
            if c < 0:
                raise ShrmError(f"{where}.{p}_center: a distance along the leg must be >= 0 (m), got {c:g}")
            kw[f"{p}_center"] = c
        if f"{p}_inertia" in d:
            kw[f"{p}_inertia"] = _vector(d[f"{p}_inertia"], f"{where}.{p}_inertia", 2)
    return _checked(lambda: Leg(**kw), where)


def module_inertia(d, where, count):
    """The :class:`~shrm.dynamics.inertia.ModuleInertia` of an ``inertia`` table of a module
    whose type has ``count`` legs (legs_layout)."""
    _unknown(_table(d, where), _MODULE, where)
    platform = body(d.get("platform", {}), f"{where}.platform")
    return ModuleInertia(platform=platform, legs=_legs(d.get("legs", {}), f"{where}.legs", count))


def _legs(legs, where, count):
    """``count`` Legs: one table for every leg, or a list of ``count`` tables."""
    if _is_list(legs):
        if len(legs) != count:
            raise ShrmError(f"{where}: expected one table for every leg or a list of {count} tables "
                            f"(the module type's legs_layout), got {len(legs)}")
        return tuple(leg(g, f"{where}[{i}]") for i, g in enumerate(legs, start=1))
    return (leg(legs, where),) * count


def merged(own, top, where, count):
    """The ModuleInertia of a module (``where``, ``count`` legs) from its ``inertia`` table
    ``own`` over the top-level one ``top`` (key by key), or None when neither is given."""
    if own is None and top is None:
        return None
    if own is None:
        try:
            return module_inertia(top, "inertia", count)
        except ShrmError as e:          # a list of legs that fits another type's modules
            raise ShrmError(f"{e} for {where}; give that module its own {where}.inertia.legs") from None
    _unknown(_table(own, f"{where}.inertia"), _MODULE, f"{where}.inertia")
    names = {k: (f"{where}.inertia" if k in own else "inertia") for k in _MODULE}
    d = {**(top or {}), **own}
    platform = body(d.get("platform", {}), f"{names['platform']}.platform")
    return ModuleInertia(platform=platform, legs=_legs(d.get("legs", {}), f"{names['legs']}.legs", count))


def gravity(data):
    """The top-level ``gravity`` (m/s^2, m_10), default :data:`GRAVITY_DEFAULT`."""
    return _vector(data.get("gravity", list(GRAVITY_DEFAULT)), "gravity")


def payload(data):
    """The top-level ``[payload]`` Body (m_n1), massless when not given."""
    return body(data.get("payload", {}), "payload")


def check_top_inertia(data):
    """The top-level ``[inertia]`` table checked (its legs' count is each module's), or None."""
    if "inertia" not in data:
        return None
    d = _table(data["inertia"], "inertia")
    _unknown(d, _MODULE, "inertia")
    legs = d.get("legs", {})
    if _is_list(legs) and not legs:
        raise ShrmError(f"inertia.legs: expected a table or a list of tables, got {_show(legs)}")
    return d
