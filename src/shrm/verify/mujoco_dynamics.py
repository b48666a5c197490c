"""Inverse dynamics of an arm by MuJoCo (docs/dynamics.md, MuJoCo): the leg forces that the
exported model (:func:`.mjcf.arm_mjcf` with an inertia model) needs at a state.

Method, all from MuJoCo but the linear algebra of the constraints:

1. Settle the model's loops from shrm's pose (:func:`.mujoco_check.settle`, MuJoCo's own
   equality residuals).
2. The loop constraints as rows: each ``connect`` the point Jacobian of site1's body less
   site2's (``mj_jac``), each leg lock the unit row of its slide; qvel solves them with the
   leg rates, qacc with the leg accelerations and the connect rows' velocity products
   ``mj_jacDot`` (exact, no differences).
3. ``mj_inverse`` with the constraints disabled gives tau = M qacc + c(q, qvel) (gravity
   included); the end load enters as -J(o_n)^T W.  The multipliers lambda of tau = A^T lambda
   are the joints' forces; a leg's slide multiplier is the force pushing it out, so the leg
   force (tension positive) is -lambda.
"""
from dataclasses import dataclass

import numpy as np

from ._engines import import_mujoco
from .mjcf import arm_mjcf
from .mujoco_check import load_model, settle


@dataclass(frozen=True)
class MujocoDynamics:
    """MuJoCo's leg forces at one state.

    leg_forces : (n, dof)      N, tension positive
    closure_residual : float   max |efc_pos| after the settle (m)
    force_residual : float     max |A^T lambda - tau| (N, N m): the constraint rows explain tau
    nv : int                   MuJoCo's dofs
    """

    leg_forces: np.ndarray
    closure_residual: float
    force_residual: float
    nv: int


def _rows(mujoco, m, d):
    """(constraint rows A (k, nv), connect points [(body1, site1, body2, site2)], slide dof of
    each lock row {row: (module, leg)})."""
    rows, connects, locks = [], [], {}
    for e in range(m.neq):
        if m.eq_type[e] == mujoco.mjtEq.mjEQ_CONNECT:
            s1, s2 = m.eq_obj1id[e], m.eq_obj2id[e]
            connects.append((m.site_bodyid[s1], s1, m.site_bodyid[s2], s2))
            rows.append(_point_jac(mujoco, m, d, m.site_bodyid[s1], d.site_xpos[s1])
                        - _point_jac(mujoco, m, d, m.site_bodyid[s2], d.site_xpos[s2]))
        elif m.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT:
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, m.eq_obj1id[e])
            i, j = name[1:].split("_p")
            row = np.zeros((1, m.nv))
            row[0, m.jnt_dofadr[m.eq_obj1id[e]]] = 1.0
            locks[sum(len(r) for r in rows)] = (int(i) - 1, int(j) - 1)
            rows.append(row)
    return np.concatenate(rows), connects, locks


def _point_jac(mujoco, m, d, body, point, dot=False):
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    (mujoco.mj_jacDot if dot else mujoco.mj_jac)(m, d, jp, jr, np.asarray(point, float), int(body))
    return jp


def _by_legs(vals, locks, k):
    out = np.zeros(k)
    for row, (i, j) in locks.items():
        out[row] = vals[i, j]
    return out


def mujoco_inverse_dynamics(arm, legs, poses, rates, accels, inertia, *, load=None):
    """MuJoCo's leg forces (:class:`MujocoDynamics`) at legs, poses, leg rates and accelerations
    (n, dof) (m, the types' coordinates, m/s, m/s^2) of ``arm`` with ``inertia``
    (:class:`shrm.dynamics.ArmInertia`) and the end ``load`` [F; T] (6,) at o_n in m_10."""
    mujoco = import_mujoco()
    model = arm_mjcf(arm, legs, poses, inertia=inertia)
    m = load_model(mujoco, model)
    d = mujoco.MjData(m)
    _, closure, _ = settle(m, d, model.keyframe)
    A, connects, locks = _rows(mujoco, m, d)
    b = _by_legs(np.asarray(rates, float), locks, A.shape[0])
    d.qvel[:] = np.linalg.solve(A, b)
    mujoco.mj_fwdVelocity(m, d)
    dot = np.concatenate([(_point_jac(mujoco, m, d, b1, d.site_xpos[s1], True)
                           - _point_jac(mujoco, m, d, b2, d.site_xpos[s2], True)) @ d.qvel
                          for b1, s1, b2, s2 in connects])
    rhs = _by_legs(np.asarray(accels, float), locks, A.shape[0])
    rhs[[r for r in range(A.shape[0]) if r not in locks]] = -dot
    d.qacc[:] = np.linalg.solve(A, rhs)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    mujoco.mj_inverse(m, d)
    tau = np.array(d.qfrc_inverse)
    if load is not None:
        top = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"m{arm.n}_platform")
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jac(m, d, jp, jr, d.xpos[top], top)
        tau -= jp.T @ load[:3] + jr.T @ load[3:]
    lam = np.linalg.lstsq(A.T, tau, rcond=None)[0]
    F = np.where(arm.leg_mask, 0.0, np.nan)                # NaN: the padding of a mixed arm
    for row, (i, j) in locks.items():
        F[i, j] = -lam[row]
    return MujocoDynamics(leg_forces=F, closure_residual=closure, force_residual=float(np.abs(A.T @ lam - tau).max()),
                          nv=int(m.nv))
