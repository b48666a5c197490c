"""One scalar per OK sample of a sweep's map, to colour its point cloud by (numpy only; used by
``shrm plot-map`` and ``shrm view --map``).

A field is an array of the map (docs/maps.md) reduced to one number per sample:

- ``k_trans_min`` (N/m), ``k_rot_min`` (N m/rad), ``cond`` (1): as stored;
- ``sigma_min`` (1): the smallest over the modules of each module's sigma_min (the module
  nearest a singularity decides);
- ``deformation`` (m): |dp|, the norm of the translational part of C W = [dp; dtheta] (m_10).
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from .evaluator import OK

#: name -> (axis label, unit); the first is the default
FIELDS = {
    "k_trans_min": ("k_trans_min, smallest translational end stiffness", "N/m"),
    "k_rot_min": ("k_rot_min, smallest rotational end stiffness", "N m/rad"),
    "sigma_min": ("sigma_min, smallest over the modules", "1"),
    "cond": ("cond, condition number of the leg-to-end Jacobian", "1"),
    "deformation": ("|dp|, end deflection under the config's load", "m"),
}
FIELD_DEFAULT = "k_trans_min"


@dataclass(frozen=True)
class MapField:
    """A field on the OK samples of a map.

    name : str                  the field (a key of :data:`FIELDS`)
    label : str                 what it is, for an axis
    unit : str                  its unit ("1": pure number)
    positions : (k, 3) float    the OK samples' end positions o_n in m_10 (m), in sample order
    values : (k,) float         the field at those samples (unit ``unit``)
    index : (k,) int            their sample indices in the map
    status : (N,) int8          every sample's status code (:mod:`.evaluator`; -1 not computed)
    """

    name: str
    label: str
    unit: str
    positions: np.ndarray
    values: np.ndarray
    index: np.ndarray
    status: np.ndarray

    @property
    def text(self):
        """str: "label (unit)"."""
        return f"{self.label} ({self.unit})"


def field_values(m, name, ok):
    """The field ``name`` of map ``m`` on the samples ``ok`` (bool (N,)), one per sample."""
    if name == "sigma_min":
        return np.min(m["sigma_min"][ok], axis=1)
    if name == "deformation":
        return np.linalg.norm(m["deformation"][ok][:, :3], axis=1)
    return np.asarray(m[name][ok], float)


def map_field(m, name=FIELD_DEFAULT):
    """The field ``name`` on the OK samples of a map.

    Parameters
    ----------
    m : SweepMap
        A sweep's map (:func:`~.map.open_map`).
    name : str
        One of :data:`FIELDS`.

    Returns
    -------
    MapField
        The OK end positions (m, m_10) and the field there.  A map without an OK sample, or
        whose OK samples hold a non-finite value, is a ShrmError.
    """
    if name not in FIELDS:
        raise ShrmError(f"unknown field {name!r} (choose from {', '.join(FIELDS)})")
    status = np.asarray(m["status"])
    ok = status == OK
    if not ok.any():
        done = int(np.sum(status >= 0))
        raise ShrmError(f"{m.path}: no sample with status ok (of {status.size}, {done} computed); "
                        "nothing to draw")
    pos = np.asarray(m["end_position"][ok], float)
    val = field_values(m, name, ok)
    bad = ~(np.isfinite(val) & np.isfinite(pos).all(axis=1))
    if bad.any():
        raise ShrmError(f"{m.path}: {int(bad.sum())} ok samples hold a non-finite end position or {name}")
    label, unit = FIELDS[name]
    return MapField(name=name, label=label, unit=unit, positions=pos, values=val,
                    index=np.flatnonzero(ok), status=status)


__all__ = ["FIELDS", "FIELD_DEFAULT", "MapField", "map_field", "field_values"]
