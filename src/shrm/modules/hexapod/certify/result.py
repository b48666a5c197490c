"""The result of :func:`.driver.certify_solutions` (certified 6-UPS forward kinematics)."""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CertifiedHexapodResult:
    """Certified solutions of one 6-UPS platform's forward kinematics (docs/hexapod-certify.md).

    Attributes
    ----------
    count : int
        The number of distinct real poses certified (a proven lower bound of the real poses;
        all of them when ``count_certain``).
    count_certain : bool
        True when ``n_certified`` == 40 (HEXAPOD_GENERIC_SOLUTIONS): then the certified
        solutions are all isolated solutions of the system and ``count`` is the number of
        isolated real poses.
    n_certified : int
        Distinct certified solutions, real and non-real (conjugates of certified ones included).
    quaternions : ndarray, shape (count, 4)
        The real poses' rotations q = (w, x, y, z) (scalar first, unit, w >= 0): floats of the
        certified boxes' mids.
    translations : ndarray, shape (count, 3)
        The real poses' p (m, in the base frame m_i0): x_i0 = R(q) x_i1 + p.
    residual : ndarray, shape (count,)
        max_j | |R b_j + p - a_j| - r_j | (m) of those float poses.
    study : ndarray, complex, shape (n_certified, 8)
        Mids of all distinct certified boxes, Study parameters (e, g) in the chart
        ``chart``.e = 1, g in units of ``scale`` m; real ones first.
    radius : ndarray, shape (n_certified,)
        Radii of the boxes (each coordinate's disc; e in 1, g in ``scale`` m): the solution
        lies within it of ``study``.
    real : ndarray, bool, shape (n_certified,)
        Certified real (a box centred on the reals), else certified non-real.
    status : ndarray, str, shape (k,)
        Per input approximation: ``"real"``, ``"nonreal"`` (certified, counted), ``"duplicate"``
        (certified, the same solution as an earlier one), ``"unresolved"`` (certified, overlaps
        another box without proof that they are one), ``"failed"`` (not certified).
    solution : ndarray, int, shape (k,)
        Row of ``study`` holding each approximation's solution, -1 when none.
    chart : ndarray, shape (4,)
        The chart c (real, dyadic) of the system.
    scale : float
        The power of two (m) the lengths were divided by (exact).
    engine : str
        ``"midrad"`` (double midpoint-radius arithmetic) or ``"flint"`` (arb balls).
    """

    count: int
    count_certain: bool
    n_certified: int
    quaternions: np.ndarray
    translations: np.ndarray
    residual: np.ndarray
    study: np.ndarray
    radius: np.ndarray
    real: np.ndarray
    status: np.ndarray
    solution: np.ndarray
    chart: np.ndarray
    scale: float
    engine: str = "midrad"
