"""Result types of the 6-UPS hexapod's forward kinematics (all modes, tracking)."""
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..result import ModesResult


@dataclass(frozen=True)
class HexapodFKResult(ModesResult):
    """The real assembly modes of hexapods (batched), in 40 slots (:data:`Hexapod.max_modes`).

    Attributes
    ----------
    poses : ndarray, shape (..., 40, 6)
        The real mode (x, y, z, rx, ry, rz) (m, rad; :mod:`.geometry`) of slot k, NaN where none.
    valid : ndarray, bool, shape (..., 40)
        The slots holding a real mode.
    residual : ndarray, shape (..., 40)
        max_j |r_j(pose) - r_j| (m) of each mode, NaN where none.
    engine : str
        What solved it (the solver's own name; not part of the tuple it unpacks as).
    count_certain : ndarray, bool, shape (...)
        False where the solver could not rule out a miscount of the real modes (two of them
        nearly meeting); all True where the solver does not say.
    roots : ndarray or None
        The solver's univariate roots where it gives them (complex (..., 40)), else None.
    """

    poses: np.ndarray
    valid: np.ndarray
    residual: np.ndarray
    engine: str = "hexapod.fk"
    count_certain: np.ndarray = None
    roots: np.ndarray = None

    #: the modes of one module are ordered by z
    mode_order_coordinate = 2

    @property
    def count(self):
        """(...) int: the number of real assembly modes."""
        return self.valid.sum(-1)

    def mode_flags(self, index=()):
        """Near-singular flags of the modes of one module, in the order of :meth:`modes` (m,)
        bool: all False (the solver's count_certain speaks for the module as a whole)."""
        return np.zeros(int(np.asarray(self.valid[index]).sum()), bool)


@dataclass(frozen=True)
class CertifiedHexapodFKResult(HexapodFKResult):
    """The proven real assembly modes of hexapods (``fk_all(..., certify=True)``,
    docs/hexapod-certify.md), in the slots of :class:`HexapodFKResult`: each mode's box holds
    exactly one solution and is proven real; ``count_certain`` True where all 40 solutions were
    proven (then ``count`` is the number of real modes, else a proven lower bound).

    Attributes (besides :class:`HexapodFKResult`'s)
    ----------
    radius : ndarray, shape (..., 40)
        The radius of each mode's box, as the certificate states it: the polydisc about the
        mode's Study parameters (e, g) (e in the chart c.e = 1, a pure number; g in units of the
        power of two the lengths were divided by, m), every coordinate within it; NaN where no mode.
    precision_bits : ndarray, int, shape (...)
        The working precision of the proof: 53 (double midpoint-radius arithmetic).
    """

    radius: np.ndarray = None
    precision_bits: np.ndarray = None
    engine: str = "certified"


@dataclass(frozen=True)
class HexapodTrackResult:
    """Result of tracking: ``poses`` (..., 6), ``converged`` (...) bool, ``residual`` (...) m,
    ``sigma_min`` (...) (:func:`.jacobian.leg_sigma_min`; NaN where tracking skipped it),
    ``iterations`` (...) int, ``engine``; unpacks as (poses, converged).  ``sigma_source``: the
    sigma_min array, or a function of no arguments that computes it (the compiled engine's: its
    flag does not need the value), called when ``sigma_min`` is first read."""

    poses: np.ndarray
    converged: np.ndarray
    residual: np.ndarray
    iterations: np.ndarray
    engine: str = "numpy"
    sigma_source: object = field(default=None, repr=False, compare=False)

    @cached_property
    def sigma_min(self):
        """(...) the smallest singular value of the scaled leg Jacobian at ``poses`` (pure number)."""
        s = self.sigma_source
        return s() if callable(s) else np.asarray(s, float)

    def __iter__(self):
        return iter((self.poses, self.converged))
