"""The result type of the certified 3-RPS path (``fk_all(..., certify=True)``)."""
from dataclasses import dataclass

import numpy as np

from ..result import Rps3FKResult


@dataclass(frozen=True)
class CertifiedRps3Result(Rps3FKResult):
    """All assembly modes, each proven; fields as :class:`~..result.Rps3FKResult` (roots: the
    midpoints of the proven enclosures of the 16 roots t1, real ones first), and

    count : ndarray, int, shape (...)
        The proven number of real assembly modes (upright and twisted).
    radius : ndarray, shape (..., 16)
        The enclosure radius (Z/L and rad) of each mode about its reported float pose; NaN
        where the slot has no mode.
    precision_bits : ndarray, int, shape (...)
        The working precision the module needed.
    """

    count_proven: np.ndarray = None
    radius: np.ndarray = None
    precision_bits: np.ndarray = None
    engine: str = "certified"

    @property
    def count(self):
        """(...) int: the proven number of real assembly modes."""
        return self.count_proven
