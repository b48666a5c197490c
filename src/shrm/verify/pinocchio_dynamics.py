"""Inverse dynamics of an arm by Pinocchio (docs/dynamics.md, Pinocchio): the leg forces that
the arm's spanning tree with its loop closures as constraints needs at a state.

Method, all from Pinocchio (``pin`` on PyPI, the ``dynamics`` extra) but the linear algebra of
the constraints:

1. The tree: Pinocchio's own MJCF parser (``buildModelFromMJCF``) reads the exported model
   (:func:`.mjcf.arm_mjcf` with the inertia model: the same bodies, masses, centres and
   inertias); a U joint becomes a composite joint of its two hinges, a ball a spherical joint,
   every site a frame.  Gravity is set from the inertia model.
2. The cut joints: each ``connect`` of the MJCF (the S joints of the actuated legs cut open)
   is the constraint p(tip) - p(b) = 0 of two frames, three rows of their point Jacobians
   (``getFrameJacobian``, LOCAL_WORLD_ALIGNED); each leg lock the unit row of its slide.  The
   configuration q is the keyframe (the closed-form joint angles of shrm's pose), projected
   onto the loops by Gauss-Newton on those rows (``integrate``) to :data:`CLOSURE_TOL_DEFAULT`.
3. v solves the rows with the leg rates; a with the leg accelerations and the velocity
   products of the cut points (their classical accelerations at a = 0,
   ``getFrameClassicalAcceleration``: exact, no differences).
4. ``rnea`` gives the tree's tau = M a + C v + g; the end load enters as -J(o_n)^T W.  The
   multipliers lambda of tau = A^T lambda are the cut joints' and the locks' forces; a slide's
   multiplier pushes the leg out, so the leg force (tension positive) is -lambda.
"""
import os
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from ..errors import MissingExtraError, ShrmError
from ..tolerances import CLOSURE_TOL_DEFAULT
from .mjcf import BALL, arm_mjcf

#: Gauss-Newton steps of the projection onto the loops (it starts ~1e-16 m off: one or two)
PROJECT_STEPS_MAX = 20


def import_pinocchio():
    """Return the ``pinocchio`` module or raise MissingExtraError("pin", "dynamics")."""
    try:
        import pinocchio
    except ImportError as e:
        raise MissingExtraError("pin", "dynamics") from e
    return pinocchio


@dataclass(frozen=True)
class PinocchioDynamics:
    """Pinocchio's leg forces at one state.

    leg_forces : (n, dof)      N, tension positive
    closure_residual : float   max |p(tip) - p(b)| of the cut joints after the projection (m)
    force_residual : float     max |A^T lambda - tau| (N, N m): the constraint rows explain tau
    nv : int                   the tree's dofs
    """

    leg_forces: np.ndarray
    closure_residual: float
    force_residual: float
    nv: int


def _massless_explicit(xml):
    """The MJCF text with an explicit massless ``<inertial>`` in every body without one: the
    model takes no mass from its geoms, and Pinocchio's parser wants every body's inertia
    written out."""
    root = ET.fromstring(xml)
    for body in root.iter("body"):
        if body.find("inertial") is None:
            body.insert(0, ET.Element("inertial", pos="0 0 0", mass="0", diaginertia="0 0 0"))
    return ET.tostring(root, encoding="unicode")


def _build(pin, mj, gravity):
    """The Pinocchio model and data of the MJCF text of ``mj`` (:class:`.mjcf.ArmMjcf`)."""
    fd, path = tempfile.mkstemp(suffix=".xml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(_massless_explicit(mj.xml))
        model = pin.buildModelFromMJCF(path)
    finally:
        os.unlink(path)
    model.gravity.linear = np.asarray(gravity, float)
    return model, model.createData()


def _configuration(pin, model, mj):
    """q (nq,) from the MJCF keyframe: joint by joint by name (a composite U joint takes its
    hinges' values in turn), a ball's quaternion (w, x, y, z) as Pinocchio's (x, y, z, w)."""
    values, at = {}, 0
    for name, kind in mj.joints:
        k = 4 if kind == BALL else 1
        v = mj.keyframe[at:at + k]
        values[name] = np.r_[v[1:], v[0]] if kind == BALL else v
        at += k
    order = [name for name, _ in mj.joints]
    q = np.array(pin.neutral(model))
    for j in range(1, model.njoints):
        name, jm = model.names[j], model.joints[j]
        first = name[len("Composite_"):] if name.startswith("Composite_") else name
        k = order.index(first)
        vals, count = [], 0
        while count < jm.nq:
            vals.append(values[order[k]])
            count += len(values[order[k]])
            k += 1
        q[jm.idx_q:jm.idx_q + jm.nq] = np.concatenate(vals)
    return q


def _cuts(mj):
    """(connects [(site1, site2)], locks [(slide joint, module, leg)]) of the MJCF's equality."""
    eq = ET.fromstring(mj.xml).find("equality")
    connects = [(e.get("site1"), e.get("site2")) for e in eq.iter("connect")]
    locks = []
    for e in eq.iter("joint"):
        name = e.get("joint1")
        i, j = name[1:].split("_p")
        locks.append((name, int(i) - 1, int(j) - 1))
    return connects, locks


class _Loops:
    """The cut joints' rows of one model (frames by id, the locks' dof indices)."""

    def __init__(self, pin, model, connects, locks):
        self.pin, self.model = pin, model
        self.pairs = [(model.getFrameId(a), model.getFrameId(b)) for a, b in connects]
        self.locks = [(model.joints[model.getJointId(name)].idx_v, i, j) for name, i, j in locks]
        self.ref = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def residual(self, data):
        return np.concatenate([data.oMf[a].translation - data.oMf[b].translation for a, b in self.pairs])

    def rows(self, data):
        pin, m = self.pin, self.model
        J = [pin.getFrameJacobian(m, data, a, self.ref)[:3] - pin.getFrameJacobian(m, data, b, self.ref)[:3]
             for a, b in self.pairs]
        L = np.zeros((len(self.locks), m.nv))
        for row, (dof, _, _) in enumerate(self.locks):
            L[row, dof] = 1.0
        return np.concatenate(J + [L])

    def velocity_products(self, data):
        """The cut points' relative classical accelerations at a = 0 (after forwardKinematics(q, v, 0))."""
        acc = lambda f: self.pin.getFrameClassicalAcceleration(self.model, data, f, self.ref).linear
        return np.concatenate([acc(a) - acc(b) for a, b in self.pairs])

    def by_legs(self, x):
        """Values (n, dof) of the legs on the lock rows, zeros on the connect rows."""
        out = np.zeros(3 * len(self.pairs) + len(self.locks))
        for row, (_, i, j) in enumerate(self.locks):
            out[3 * len(self.pairs) + row] = x[i, j]
        return out


def _project(pin, model, data, loops, q, tol):
    """q moved onto the loops (Gauss-Newton on the connect rows, the slides kept); the residual (m)."""
    k = 3 * len(loops.pairs)
    for _ in range(PROJECT_STEPS_MAX + 1):
        pin.framesForwardKinematics(model, data, q)
        r = loops.residual(data)
        if np.abs(r).max() <= tol:
            return q, float(np.abs(r).max())
        pin.computeJointJacobians(model, data, q)
        A = loops.rows(data)
        dq = -np.linalg.lstsq(A, np.r_[r, np.zeros(A.shape[0] - k)], rcond=None)[0]
        q = pin.integrate(model, q, dq)
    raise ShrmError(f"Pinocchio projection: closure residual {np.abs(r).max():.3g} m after {PROJECT_STEPS_MAX} "
                    f"Gauss-Newton steps (tol {tol:.3g} m): the arm is near a singular pose")


def _state(pin, arm, legs, poses, rates, inertia, tol):
    """(model, data, loops, q, v, closure residual) of the tree at legs, poses and leg rates (n, dof)."""
    mj = arm_mjcf(arm, legs, poses, inertia=inertia)
    model, data = _build(pin, mj, inertia.gravity)
    loops = _Loops(pin, model, *_cuts(mj))
    q, closure = _project(pin, model, data, loops, _configuration(pin, model, mj), tol)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    v = np.linalg.solve(loops.rows(data), loops.by_legs(np.asarray(rates, float)))
    return model, data, loops, q, v, closure


def _load_tau(pin, arm, model, data, loops, q, load):
    """The joint forces (nv,) that balance the end load [F; T] at o_n (m_10): -J(o_n)^T W."""
    if load is None:
        return np.zeros(model.nv)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    Jo = pin.getFrameJacobian(model, data, model.getFrameId(f"m{arm.n}_o"), loops.ref)
    return -Jo.T @ np.asarray(load, float)


def pinocchio_inverse_dynamics(arm, legs, poses, rates, accels, inertia, *, load=None, tol=CLOSURE_TOL_DEFAULT):
    """Pinocchio's leg forces (:class:`PinocchioDynamics`) at legs, poses, leg rates and
    accelerations (n, dof) (m, the types' coordinates, m/s, m/s^2) of ``arm`` with ``inertia``
    (:class:`shrm.dynamics.ArmInertia`) and the end ``load`` [F; T] (6,) at o_n in m_10;
    ``tol`` the closure residual of the projection (m)."""
    pin = import_pinocchio()
    model, data, loops, q, v, closure = _state(pin, arm, legs, poses, rates, inertia, tol)
    A = loops.rows(data)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    rhs = loops.by_legs(np.asarray(accels, float))
    rhs[:3 * len(loops.pairs)] = -loops.velocity_products(data)
    a = np.linalg.solve(A, rhs)
    tau = np.array(pin.rnea(model, data, q, v, a)) + _load_tau(pin, arm, model, data, loops, q, load)
    lam = np.linalg.lstsq(A.T, tau, rcond=None)[0]
    F = np.where(arm.leg_mask, 0.0, np.nan)                # NaN: the padding of a mixed arm
    k = 3 * len(loops.pairs)
    for row, (_, i, j) in enumerate(loops.locks):
        F[i, j] = -lam[k + row]
    return PinocchioDynamics(leg_forces=F, closure_residual=closure,
                             force_residual=float(np.abs(A.T @ lam - tau).max()), nv=int(model.nv))


def pinocchio_forward_accelerations(arm, legs, poses, rates, leg_forces, inertia, *, load=None,
                                    tol=CLOSURE_TOL_DEFAULT):
    """Pinocchio's leg accelerations (n, dof) (m/s^2) under the leg forces (n, dof) (N, tension
    positive) at legs, poses and leg rates (n, dof) (m, the types' coordinates, m/s): the tree's
    mass matrix (``crba``) and bias forces (``nonLinearEffects``, gravity included) with the cut
    joints as constraints (the legs free), the KKT system
    [M  C^T; C  0] [a; -mu] = [tau - h; -C' v] solved densely; tau = -F on each leg's slide."""
    pin = import_pinocchio()
    model, data, loops, q, v, _ = _state(pin, arm, legs, poses, rates, inertia, tol)
    k = 3 * len(loops.pairs)
    C = loops.rows(data)[:k]
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    gamma = loops.velocity_products(data)
    M = np.array(pin.crba(model, data, q))
    M = np.triu(M) + np.triu(M, 1).T
    h = np.array(pin.nonLinearEffects(model, data, q, v))
    tau = -_load_tau(pin, arm, model, data, loops, q, load)
    for dof, i, j in loops.locks:
        tau[dof] -= leg_forces[i][j]
    K = np.block([[M, C.T], [C, np.zeros((k, k))]])
    a = np.linalg.solve(K, np.r_[tau - h, -gamma])[:model.nv]
    out = np.where(arm.leg_mask, 0.0, np.nan)
    for dof, i, j in loops.locks:
        out[i, j] = a[dof]
    return out
