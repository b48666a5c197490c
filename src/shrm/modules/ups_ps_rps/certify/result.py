"""The result type of the certified path (``module_fk_all(..., certify=True)``)."""
from dataclasses import dataclass

import numpy as np

from ..result import ModuleFKResult


@dataclass(frozen=True)
class CertifiedFKResult(ModuleFKResult):
    """All assembly modes of modules, each proven (docs/certification.md); unpacks like
    :class:`ModuleFKResult` as (roots, poses, valid, residual).

    Attributes
    ----------
    roots : ndarray, complex, shape (..., 24)
        Midpoints of the proven enclosures of the 24 roots Z (m), sorted as the fast path's
        (real first, increasing); a multiple root appears as often as its multiplicity.
    poses : ndarray, shape (..., 24, 3)
        The certified modes (Z [m], beta [rad], lambda [rad]): midpoints of their enclosures
        (angles wrapped into (-pi, pi]), in the slot of their root; NaN where no mode.
    valid : ndarray, bool, shape (..., 24)
        True exactly in the slots of certified modes.
    residual : ndarray, shape (..., 24)
        max_j |r_j(pose) - r_j| (m) of the float midpoint pose, NaN where not valid.
    count : ndarray, int, shape (...,)
        The proven number of real assembly modes of each module.
    radius : ndarray, shape (..., 24)
        Enclosure radius of each mode, in Z/L and rad (max of |Z - Z*|/L, |beta - beta*|,
        |lambda - lambda*| over the enclosure, about the reported float pose): the true mode
        lies within it; NaN where not valid.
    precision_bits : ndarray, int, shape (...,)
        The highest working precision (bits) the module needed.
    engine : str
        ``"certified"``.
    """

    count: np.ndarray = None
    radius: np.ndarray = None
    precision_bits: np.ndarray = None
    engine: str = "certified"
