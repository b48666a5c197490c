"""A hexapod's own keys of a config's ``[[modules]]`` table: ``base`` and ``platform``.

Each is either six joints, ``[[x, y, z], ...]`` (m; base joints in m_i0, platform joints in
m_i1, leg j from base joint j to platform joint j), or the semi-regular shorthand, a table
``{radius = R, half_angle_deg = a}`` (m, deg): three pairs of joints on the circle of radius R
in the z = 0 plane at +/- a about the angles 0, 120, 240 deg (the base) or 60, 180, 300 deg
(the platform: turned 60 deg), legs in the zig-zag of :func:`.geometry.semi_regular`.  The
shorthand is read into the joints; :func:`joints_entry` writes the joints back.
"""
from collections.abc import Mapping

import numpy as np

from ...errors import ShrmError
from ...io.configvalues import _is_list, _length, _number, _show, _unknown
from .geometry import semi_regular

#: the keys of the semi-regular shorthand (and their units)
SHORTHAND_KEYS = (("radius", "m"), ("half_angle_deg", "deg"))


class JointList(tuple):
    """Six joints ((x, y, z), ...) (m) as a config entry: a tuple of tuples of floats that
    formats with a number's format spec applied to every coordinate (``f"{v:g}"``), as the
    tables print a type's own entries."""

    def __format__(self, spec):
        """Every coordinate formatted with ``spec`` (an empty spec: 6 significant digits)."""
        spec = spec or ".6g"
        return "[" + ", ".join("(" + ", ".join(format(c, spec) for c in p) + ")" for p in self) + "]"


def joints_entry(joints):
    """The config entry (:class:`JointList`) of joints (6, 3) (m)."""
    return JointList(tuple(float(c) for c in p) for p in np.asarray(joints, float))


def read_joints(value, key, *, platform):
    """Joints (6, 3) (m) of a config's ``base`` or ``platform`` entry ``value`` (six [x, y, z]
    or the shorthand table); ``key`` names it in messages (e.g. ``modules[2].base``)."""
    if isinstance(value, Mapping):
        _unknown(value, {k for k, _ in SHORTHAND_KEYS}, key)
        for k, _ in SHORTHAND_KEYS:
            if k not in value:
                raise ShrmError(f"{key}: missing key {k!r} (the semi-regular shorthand is "
                                "{radius = <m>, half_angle_deg = <deg>})")
        radius = _length(value["radius"], f"{key}.radius")
        half = _number(value["half_angle_deg"], f"{key}.half_angle_deg")
        if not 0 <= half < 60:
            raise ShrmError(f"{key}.half_angle_deg: must be in [0, 60) deg (the pairs would meet or cross), "
                            f"got {half:g}")
        return semi_regular(radius, half, platform=platform)
    if not _is_list(value) or len(value) != 6 or not all(_is_list(p) and len(p) == 3 for p in value):
        raise ShrmError(f"{key}: expected six joints [[x, y, z], ...] (m) or the semi-regular shorthand "
                        f"{{radius = <m>, half_angle_deg = <deg>}}, got {_show(value)}")
    return np.array([[_number(c, f"{key}[{j}][{a}]") for a, c in enumerate(p)] for j, p in enumerate(value)])


def check_design(module, legs, where):
    """A ShrmError naming ``where`` when the hexapod ``module`` is architecturally singular
    (:func:`.checks.check_architecture`), or singular at its home pose for
    the table's ``legs`` (sigma_min below HEXAPOD_DESIGN_SIGMA_MIN: e.g. equal hexagons not
    turned, whose parallel legs leave the turn about z free).  Legs not six positive lengths:
    the reader's one line (``where.legs``); legs without a home pose: nothing to check."""
    from ...io.configvalues import _lengths
    from ...tolerances import SIZE_RATIO_MAX
    from . import geometry
    from .tolerances import HEXAPOD_DESIGN_SIGMA_MIN, HEXAPOD_LENGTH_MAX
    from .geometry import home_pose
    from .checks import check_architecture

    check_architecture(module, where)
    size = max(float(module.size), float(geometry.joint_radius(module.platform)))
    if legs is None:
        return
    r = np.array(_lengths(legs, f"{where}.legs", 6))
    if not (r.min() >= size / SIZE_RATIO_MAX and r.max() <= min(SIZE_RATIO_MAX * size, HEXAPOD_LENGTH_MAX)):
        raise ShrmError(f"{where}.legs: {[float(x) for x in r]} m against joints of circumradius {size:.6g} m are out "
                        f"of proportion: every leg must lie within {1 / SIZE_RATIO_MAX:g} .. {SIZE_RATIO_MAX:g} times "
                        "it")
    x0 = home_pose(module.base, module.platform, r)
    if np.all(np.isfinite(x0)):
        s = float(module.sigma_min(x0))
        if not s >= HEXAPOD_DESIGN_SIGMA_MIN:
            raise ShrmError(f"{where}: the hexapod is singular at its home pose (platform parallel at "
                            f"z = {x0[2]:.6g} m; sigma_min {s:.3g}): its legs cannot hold the platform there; "
                            "change the joints")
