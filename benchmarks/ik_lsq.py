"""Baseline B of benchmarks/ik.py: scipy.optimize.least_squares(method="dogbox") on shrm's arm FK.

Unknowns: the 3n legs x (m), bounded by the strokes (:func:`stroke_bounds`: the arm's or its
modules' when it has them, else nominal * (1 -/+ STROKE_FRACTION_DEFAULT), the sweep's default).
Residual (6,): [p(x) - p_target (m); phi (rad)], phi the rotation vector of
E = R_target R(x)^T; legs -> module poses by :func:`shrm.module_fk_track` from the poses of the
previous evaluation (the working branch; the first from the nominal poses), -> end pose by
:func:`shrm.arm_fk_modules` (Eqs. 19-21).

Jacobian (6, 3n), analytic: the end twist [v_on; omega_n] (m_10) per unit leg rate of leg j of
module i is J_Ri (J_i^-1)[:, j] (Eqs. 26, 30: :func:`shrm.module_to_end` of the frames, the
module Jacobians J_i of :meth:`shrm.Arm.jacobians`), so d p / d x is its v rows; and with
dR/dt = S(omega) R, dE/dt E^T = -S(E omega), so d phi / d x = -Jl^-1(phi) E (omega rows), Jl^-1
the inverse left Jacobian of SO(3):
Jl^-1(phi) = I - S(phi)/2 + (1/theta^2 - (1 + cos theta) / (2 theta sin theta)) S(phi)^2.
"""
import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import shrm
from ik_sets import arm_sizes, working_poses
from shrm.conventions import skew
from shrm.sweep.settings import STROKE_FRACTION_DEFAULT

#: the tolerances of least_squares: small enough that it can reach 1e-10 m (it stops on the
#: first met; 1e-15 is above the machine epsilon, as least_squares requires)
XTOL = FTOL = GTOL = 1e-15
#: residual evaluations per solve at most
MAX_NFEV_DEFAULT = 100
#: below this rotation angle (rad) Jl^-1 is I - S/2 + S^2/12 (its series; exact to double)
SMALL_ANGLE = 1e-4


def inverse_left_jacobian(phi):
    """Jl^-1(phi) (3, 3) of a rotation vector phi (3,) (rad) (module docstring)."""
    th = float(np.linalg.norm(phi))
    S = skew(phi)
    c = 1.0 / 12.0 if th < SMALL_ANGLE else 1.0 / th**2 - (1.0 + np.cos(th)) / (2.0 * th * np.sin(th))
    return np.eye(3) - 0.5 * S + c * (S @ S)


def stroke_bounds(arm, nominal_legs):
    """(lower, upper) (3n,) (m) of the legs: the arm's ``leg_bounds`` (n, 3, 2) where it has them
    (as arm_ik reads them), else the modules' stroke_limits, else the sweep's default."""
    nominal = np.asarray(nominal_legs, dtype=float)
    b = getattr(arm, "leg_bounds", None)
    if b is not None:
        b = np.asarray(b, dtype=float)
        return b[..., 0].ravel(), b[..., 1].ravel()
    lim = [m.stroke_limits for m in arm.modules]
    if all(x is not None for x in lim):
        lo = np.repeat([x[0] for x in lim], 3)
        hi = np.repeat([x[1] for x in lim], 3)
        return lo, hi
    return (nominal * (1 - STROKE_FRACTION_DEFAULT)).ravel(), (nominal * (1 + STROKE_FRACTION_DEFAULT)).ravel()


class LsqSolver:
    """least_squares(method="dogbox") over the 3n legs (module docstring).

    Parameters
    ----------
    arm : shrm.Arm                       n 2-UPS/PS+RPS modules
    nominal_legs : array-like, (n, 3)    the start legs (m)
    max_nfev : int                       residual evaluations at most
    """

    def __init__(self, arm, nominal_legs, *, max_nfev=MAX_NFEV_DEFAULT):
        self.arm, self.n = arm, arm.n
        self.L, self.l = arm_sizes(arm)
        self.x0 = np.asarray(nominal_legs, dtype=float).ravel()
        self.nominal_poses = working_poses(arm, nominal_legs)
        self.bounds = stroke_bounds(arm, nominal_legs)
        self.max_nfev = max_nfev
        self._E3 = np.eye(6)[:, :3]

    def _evaluate(self, x):
        """Poses, frames, end rotation error E and phi at legs x (3n,); cached for the Jacobian."""
        if self._cache is not None and np.array_equal(self._cache[0], x):
            return self._cache[1]
        legs = x.reshape(self.n, 3)
        tr = shrm.module_fk_track(self.L, self.l, legs, self._poses)
        if not tr.converged.all():  # a far trial point: from the nominal poses instead
            tr = shrm.module_fk_track(self.L, self.l, legs, self.nominal_poses)
        self._poses = tr.poses
        frames = shrm.arm_fk_modules(self.arm, tr.poses)
        E = self._target[:3, :3] @ frames.end_rotation.T
        phi = Rotation.from_matrix(E).as_rotvec()
        r = np.concatenate([frames.end_position - self._target[:3, 3], phi])
        self._cache = (x.copy(), (tr.poses, frames, E, phi, r))
        return self._cache[1]

    def residual(self, x):
        """[p(x) - p_target (m); phi (rad)], shape (6,)."""
        return self._evaluate(x)[4]

    def jacobian(self, x):
        """d residual / d x, shape (6, 3n) (module docstring)."""
        poses, frames, E, phi, _ = self._evaluate(x)
        per_leg = np.linalg.solve(self.arm.jacobians(poses), np.broadcast_to(self._E3, (self.n, 6, 3)))
        tw = shrm.module_to_end(frames) @ per_leg  # (n, 6, 3): end twist per unit leg rate
        J = np.concatenate(list(tw), axis=1)  # (6, 3n), leg order module by module
        J[3:] = -inverse_left_jacobian(phi) @ E @ J[3:]
        return J

    def start(self, target):
        """Set the target (4, 4) and reset the tracked poses to the nominal ones."""
        self._target = np.asarray(target, dtype=float)
        self._poses = self.nominal_poses
        self._cache = None

    def solve(self, target):
        """Legs (n, 3) (m), residual evaluations and least_squares' status for one target (4, 4)."""
        self.start(target)
        res = least_squares(self.residual, self.x0, jac=self.jacobian, bounds=self.bounds, method="dogbox",
                            xtol=XTOL, ftol=FTOL, gtol=GTOL, max_nfev=self.max_nfev)
        return res.x.reshape(self.n, 3), res.nfev, res.status
