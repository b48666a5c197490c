"""Whole-arm velocity (paper Eqs. 27-30) from module Jacobians with constraint wrenches (Eqs. 23-26:
:meth:`shrm.modules.base.ModuleType.jacobian`), for arms of any module types.

The conveniences ``inverse_velocity``, ``forward_velocity`` and ``arm_velocity`` of the paper's
module type (sizes instead of an Arm) live in that type's folder (importable from here for a
deprecation period).

Frames, twist ordering and units: :mod:`shrm.conventions`.  Module twists ``[v; omega]`` are
of the platform relative to its base, v at o_i, in m_i0.  End twists are of the terminal
platform, v at o_n, in m_10.  Everything broadcasts over leading batch axes.
"""
from dataclasses import dataclass

import numpy as np

from ..argcheck import as_scalar, batch_shape, check_option
from ..conventions import skew
from ..engine import resolve
from ..errors import ShrmError, SingularityError
from ..numerics.linalg import _solve, jacobian_condition
from ..numerics.units import size_exponents
from ..tolerances import COND_MAX_DEFAULT
from .fk import arm_fk_modules


def check_cond(J, cond_max, where, engine, *, arm=False, size=None):
    """cond(J_i) (...,) of module Jacobians J (..., 6, 6), or a SingularityError where one exceeds
    cond_max (1), naming ``where`` and, with ``arm`` (J of shape (..., n, 6, 6)), the first
    singular module (1-based).  The one singularity test of velocity and statics.

    The columns of J have mixed units (1 and m), so its condition number depends on the unit
    of length: a module of size (m, (...) or broadcasting) outside [0.25, 2] m is measured in
    its own units (:func:`shrm.numerics.units.size_exponents`: the moment columns times 2**-k),
    which makes the test the same at any scale; the others as they are."""
    k = None if size is None else size_exponents(size)
    if k is not None:
        J = np.array(J, dtype=float, copy=True)
        J[..., 3:] = np.ldexp(J[..., 3:], -np.broadcast_to(k, J.shape[:-2])[..., None, None])
    cond = jacobian_condition(J, engine=engine)
    bad = ~(cond <= cond_max)
    if np.any(bad):
        k = tuple(np.argwhere(bad)[0])
        who = f"{where}, module {k[-1] + 1}" if arm else where
        raise SingularityError(f"{who}: module Jacobian is singular (condition number {cond[k]:.3g} > "
                               f"cond_max = {cond_max:.3g})")
    return cond


_NO_TWIST = object()


def check_arm_options(where, cond_max, twist_angle=_NO_TWIST):
    """cond_max (> 0, +inf allowed: no test) and twist_angle (finite, rad; when given) of the
    arm functions, checked: a ShrmError naming ``where`` and the option."""
    cond_max = check_option(cond_max, "cond_max", where, positive=True, finite=False)
    if twist_angle is _NO_TWIST:
        return cond_max
    return cond_max, as_scalar(twist_angle, "twist_angle", where)


def module_twists(J, rates, cond_max, where, eng, arm=False, size=None):
    """Module twists (..., 6) and cond (...) from Jacobians J (..., 6, 6) and leg rates (..., dof)
    (``size``: the modules' sizes, m, for :func:`check_cond`)."""
    cond = check_cond(J, cond_max, where, eng, arm=arm, size=size)
    rhs = np.zeros(batch_shape(where, J=J.shape[:-2], rates=rates.shape[:-1]) + J.shape[-1:])
    rhs[..., :rates.shape[-1]] = rates
    with np.errstate(over="ignore", invalid="ignore"):
        tw = _solve(J, rhs[..., None], engine=eng)[..., 0]
    _check_twists(where, tw)
    return tw, cond


def _check_twists(where, tw):
    """A ShrmError unless the twists are finite (leg rates near the double range overflow)."""
    if not np.isfinite(tw).all():
        raise ShrmError(f"{where}: the velocities are not finite (they overflow): the leg rates are too large "
                        "for double precision; check the rates")


def lever_arms(frames):
    """p_on - p_oi (m_10, m), shape (..., n, 3): from each module's platform centre to o_n."""
    c = frames.centers
    return c[..., -1:, :] - c


def module_to_end(frames):
    """J_Ri (Eq. 30, generalised): maps module i's twist (m_i0, at o_i) to the end twist.

    J_Ri = [[R_i0, -S(p_on - p_oi) R_i0], [0, R_i0]] with R_i0 = R(m_10 <- m_i0); the lever arm
    is the suffix sum sum_(j>i) R_j0 o_j of Eq. (29).

    Parameters
    ----------
    frames : ArmFrames
        Of an arm of n modules (:func:`shrm.arm_fk`).

    Returns
    -------
    ndarray, shape (..., n, 6, 6)
    """
    R = frames.base2world[..., :3, :3]
    p = lever_arms(frames)
    JR = np.zeros(R.shape[:-2] + (6, 6))
    JR[..., :3, :3] = R
    JR[..., 3:, 3:] = R
    JR[..., :3, 3:] = -skew(p) @ R
    return JR


@dataclass(frozen=True)
class ArmVelocity:
    """Velocities of an arm.

    module_twists : (..., n, 6)  [v_oi; omega_i] in m_i0 (m/s, rad/s)
    end_twist : (..., 6)         [v_on; omega_n] in m_10 (m/s, rad/s)
    cond : (..., n)              condition numbers of the J_i
    engine : str                 the engine that made it, "numba" or "numpy"
    """

    module_twists: np.ndarray
    end_twist: np.ndarray
    cond: np.ndarray
    engine: str = "numpy"


def arm_velocity_modules(arm, poses, rates, *, cond_max=COND_MAX_DEFAULT, engine=None):
    """End velocity of o_n and angular velocity of the terminal platform (Eqs. 27-30), O(n), of an
    :class:`~shrm.arm.model.Arm` of modules of any types, from its modules' Jacobians.

    Parameters
    ----------
    arm : Arm
    poses : array-like, shape (..., n, dof)   module poses (each module type's coordinates, SI: m, rad)
    rates : array-like, shape (..., n, dof)   leg rates (m/s)
    cond_max : float                          bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    ArmVelocity

    Raises
    ------
    SingularityError
        Some cond(J_i) > cond_max.
    """
    where = "arm_velocity_modules"
    cond_max = check_arm_options(where, cond_max)
    poses = arm.check_array(poses, "poses", where)
    rates = arm.check_array(rates, "rates", where)
    if arm.mixed_dof:  # the padding (NaN) rates no leg: the rows beyond a module's dof are constraints
        rates = np.where(arm.leg_mask, rates, 0.0)
    batch_shape(where, poses=poses.shape[:-1], rates=rates.shape[:-1])
    eng = resolve(engine)
    return end_velocity(arm.jacobians(poses, engine=eng), arm_fk_modules(arm, poses, engine=eng), rates, cond_max,
                         eng, arm.sizes)


def end_velocity(J, frames, rates, cond_max, eng, size):
    """ArmVelocity from module Jacobians (..., n, 6, 6), the arm's frames, leg rates and the
    modules' sizes (m)."""
    tw, cond = module_twists(J, rates, cond_max, "arm", eng, arm=True, size=size)
    with np.errstate(over="ignore", invalid="ignore"):
        end = np.einsum("...nij,...nj->...i", module_to_end(frames), tw)
    _check_twists("arm", end)
    return ArmVelocity(module_twists=tw, end_twist=end, cond=cond, engine=eng)
