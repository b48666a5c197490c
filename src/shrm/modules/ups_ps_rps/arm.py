"""The arm functions of 2-UPS/PS+RPS modules given by their sizes L, l and the paper's
alternating twist: the conveniences ``arm_fk``, ``inverse_velocity``, ``forward_velocity``,
``arm_velocity``, ``deflection_maps`` and ``arm_statics`` (top-level ``shrm.<name>``).  Any arm
(:class:`shrm.arm.model.Arm` of any module types): :mod:`shrm.arm.fk`, :mod:`shrm.arm.velocity`,
:mod:`shrm.arm.statics` (``*_modules``), whose arithmetic these share.

Frames and units: :mod:`.conventions`, :mod:`shrm.conventions`.
"""
import numpy as np

from ...argcheck import as_arm_array, as_array, as_scalar, batch_shape
from .checks import check_module_poses
from ...arm.fk import chain_frames, check_frames, frames_compiled, twist_angles
from ...arm.statics import maps_of, statics_of
from ...arm.velocity import check_arm_options, end_velocity, module_twists
from ...conventions import TWIST_DEG_DEFAULT
from ...engine import resolve
from ...errors import ShrmError
from ...tolerances import COND_MAX_DEFAULT
from .conventions import MATERIAL_DEFAULT
from .jacobian import _module_jacobian
from .springs import _spring_stiffness, spring_problem
from .transform import module_transforms


def arm_fk(poses, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), *, engine=None):
    """Forward kinematics of an arm of 2-UPS/PS+RPS modules from their poses (Eqs. 19-21).

    Parameters
    ----------
    poses : array-like, shape (..., n, 3)
        (Z [m], beta [rad], lambda [rad]) of modules 1..n, each in its own base frame; n >= 1.
        Finite, or NaN for a missing pose (its frames and those after it are NaN).
    twist_angle : float
        Angle (rad) between consecutive modules; module i >= 2 is Rz(twist_angle*(-1)**i) from
        module i-1's platform.  Other twist angles, other module types: :func:`arm_fk_modules`.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine` (None: the current default).

    Returns
    -------
    ArmFrames
    """
    poses = as_arm_array(poses, "poses", "arm_fk", 3, finite=False)
    if np.isinf(poses).any():
        raise ShrmError(f"arm_fk: poses must be finite (or NaN: no pose, NaN frames); "
                        f"row {tuple(int(i) for i in np.argwhere(np.isinf(poses))[0][:-1])} holds an infinity")
    twist_angle = as_scalar(twist_angle, "twist_angle", "arm_fk")
    with np.errstate(over="ignore", invalid="ignore"):
        frames = _arm_fk(poses, twist_angles(poses.shape[-2], twist_angle), resolve(engine))
    check_frames(frames, poses, "arm_fk")
    return frames


def _arm_fk(poses, ang, eng):
    """:func:`arm_fk` of checked poses (..., n, 3), twist angles (n,) and a resolved engine."""
    if eng == "numba":
        from . import _kernels

        return frames_compiled(_kernels, poses, ang)
    return chain_frames(module_transforms(poses), ang, eng)


def inverse_velocity(L, l, poses, twists, *, engine=None):
    """Leg rates from module twists (Eq. 23), and the twists' violation of the joint constraints.

    Parameters
    ----------
    L, l : array-like, shape (...,)       circumradii (m)
    poses : array-like, shape (..., 3)    (Z [m], beta [rad], lambda [rad])
    twists : array-like, shape (..., 6)   [v_oi (m/s); omega_i (rad/s)] in m_i0
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    rates : ndarray, shape (..., 3)       leg rates (m/s)
    violation : ndarray, shape (..., 3)   the constraint rows of J_i times the twist (m/s);
                                          zero for an admissible twist
    """
    where = "inverse_velocity"
    L, l, poses = check_module_poses(L, l, poses, where)
    twists = as_array(twists, "twists", where, tail=(6,))
    batch_shape(where, poses=poses.shape[:-1], twists=twists.shape[:-1])
    q = np.einsum("...ij,...j->...i", _module_jacobian(L, l, poses, engine), twists)
    return q[..., :3], q[..., 3:]


def forward_velocity(L, l, poses, rates, *, cond_max=COND_MAX_DEFAULT, where="module", engine=None):
    """Module twists from leg rates: J_i [v; omega] = [rates; 0] (Eq. 26).

    Parameters
    ----------
    L, l : array-like, shape (...,)       circumradii (m)
    poses : array-like, shape (..., 3)    (Z [m], beta [rad], lambda [rad])
    rates : array-like, shape (..., 3)    leg rates (m/s)
    cond_max : float                      bound on cond(J_i) (1)
    where : str                           names the module in a SingularityError
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    twists : ndarray, shape (..., 6)      [v_oi (m/s); omega_i (rad/s)] in m_i0
    cond : ndarray, shape (...)           cond(J_i)

    Raises
    ------
    SingularityError
        cond(J_i) > cond_max.
    """
    L, l, poses = check_module_poses(L, l, poses, "forward_velocity")
    cond_max = check_arm_options("forward_velocity", cond_max)
    rates = as_array(rates, "rates", "forward_velocity", tail=(3,))
    batch_shape("forward_velocity", poses=poses.shape[:-1], rates=rates.shape[:-1])
    eng = resolve(engine)
    return module_twists(_module_jacobian(L, l, poses, eng), rates, cond_max, where, eng, size=L)


def arm_velocity(L, l, poses, rates, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), *, cond_max=COND_MAX_DEFAULT,
                 engine=None):
    """End velocity of o_n and angular velocity of the terminal platform (Eqs. 27-30), O(n), of an
    arm of 2-UPS/PS+RPS modules (any arm: :func:`arm_velocity_modules`).

    Parameters
    ----------
    L, l : array-like, shape (..., n)        circumradii (m)
    poses : array-like, shape (..., n, 3)    module poses (Z [m], beta [rad], lambda [rad])
    rates : array-like, shape (..., n, 3)    leg rates (m/s)
    twist_angle : float                      angle (rad) between modules (:func:`shrm.arm_fk`)
    cond_max : float                         bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    ArmVelocity

    Raises
    ------
    SingularityError
        Some cond(J_i) > cond_max.
    """
    where = "arm_velocity"
    cond_max, twist_angle = check_arm_options(where, cond_max, twist_angle)
    L, l, poses = check_module_poses(L, l, poses, where, arm=True)
    rates = as_arm_array(rates, "rates", where, 3)
    batch_shape(where, poses=poses.shape[:-1], rates=rates.shape[:-1])
    ang = twist_angles(poses.shape[-2], twist_angle)
    eng = resolve(engine)
    return end_velocity(_module_jacobian(L, l, poses, eng), _arm_fk(poses, ang, eng), rates, cond_max, eng, L)


def deflection_maps(L, l, poses, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), *, cond_max=COND_MAX_DEFAULT,
                    engine=None):
    """G_i = J_Ri J_i^-1 of an arm of 2-UPS/PS+RPS modules (any arm: :func:`deflection_maps_modules`).

    Parameters
    ----------
    L, l : array-like, shape (..., n)        circumradii (m)
    poses : array-like, shape (..., n, 3)    module poses (Z [m], beta [rad], lambda [rad])
    twist_angle : float                      angle (rad) between modules (:func:`shrm.arm_fk`)
    cond_max : float                         bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    G : ndarray, shape (..., n, 6, 6)        module spring deflections -> end displacement
    cond : ndarray, shape (..., n)           cond(J_i)
    """
    L, l, poses = check_module_poses(L, l, poses, "deflection_maps", arm=True)
    cond_max, twist_angle = check_arm_options("deflection_maps", cond_max, twist_angle)
    return _maps(L, l, poses, twist_angle, cond_max, resolve(engine))


def _maps(L, l, poses, twist_angle, cond_max, eng):
    """:func:`deflection_maps` of checked arrays and a resolved engine."""
    ang = twist_angles(poses.shape[-2], twist_angle)
    return maps_of(_module_jacobian(L, l, poses, eng), _arm_fk(poses, ang, eng), cond_max, eng, L)


def arm_statics(L, l, legs, poses, wrench, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), *, E=MATERIAL_DEFAULT["E"],
                S=MATERIAL_DEFAULT["S"], EI=MATERIAL_DEFAULT["EI"], cond_max=COND_MAX_DEFAULT, engine=None):
    """Spring forces, deflections, compliance and stiffness of an arm of 2-UPS/PS+RPS modules
    (Eqs. 31-37, corrected; any arm: :func:`arm_statics_modules`).

    Parameters
    ----------
    L, l : array-like, shape (..., n)      circumradii (m)
    legs : array-like, shape (..., n, 3)   leg lengths (m)
    poses : array-like, shape (..., n, 3)  module poses (Z [m], beta [rad], lambda [rad])
    wrench : array-like, shape (..., 6)    [F (N); T (N m)] at o_n in m_10
    twist_angle : float                    angle (rad) between modules (:func:`shrm.arm_fk`)
    E, S, EI : array-like, shape (..., n)  per-module material (Pa, m^2, N m^2)
    cond_max : float                       bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    ArmStatics

    Raises
    ------
    SingularityError
        Some cond(J_i) > cond_max.
    """
    where = "arm_statics"
    cond_max, twist_angle = check_arm_options(where, cond_max, twist_angle)
    L, l, poses = check_module_poses(L, l, poses, where, arm=True)
    legs = as_arm_array(legs, "legs", where, 3, positive=True)
    wrench = as_array(wrench, "wrench", where, tail=(6,))
    E, S, EI = (as_array(x, name, where, positive=True) for x, name in ((E, "E"), (S, "S"), (EI, "EI")))
    arm_shape = batch_shape(where, poses=poses.shape[:-1], legs=legs.shape[:-1], wrench=wrench.shape[:-1] + (1,))
    for name, x in (("E", E), ("S", S), ("EI", EI)):  # one value, one per module, or per arm and module
        if batch_shape(where, **{name: x.shape, "the arm": arm_shape}) != arm_shape:
            raise ShrmError(f"{where}: {name} of shape {x.shape} does not fit the arm's modules {arm_shape}")
    eng = resolve(engine)
    G, cond = _maps(L, l, poses, twist_angle, cond_max, eng)
    kp = _spring_stiffness(legs, poses, E, S, EI)
    return statics_of(G, cond, kp, wrench, eng,
                      lambda idx: spring_problem(kp[idx], np.broadcast_to(poses[..., 0], kp.shape[:-1])[idx]))
