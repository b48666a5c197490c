"""Baseline A of benchmarks/ik.py: mink (differential IK on MuJoCo, QP solver daqp) on shrm's MJCF.

The model is :func:`shrm.verify.mjcf.arm_mjcf` of the arm at its nominal legs with the leg
locks removed: the MJCF locks every active slide m{i}_p{j} at its length by a ``joint``
equality constraint; those 3n constraints are dropped from the XML, so the slides are free
joints of the IK.  The loop closures (the 3n ``connect`` equalities m{i}_s{j}: tip of leg j
on the platform's point B_ij) stay, as *hard* constraints: one
``mink.EqualityConstraintTask`` over them, passed as ``constraints=`` of ``mink.solve_ik``
(the QP's equality rows A dq = -e, satisfied exactly by each step, not traded against the
target).  The target is a ``mink.FrameTask`` on the body m{n}_platform (the frame m_n1) with
the full 6-D pose.  Each step is ``solve_ik`` with dt = 1 (a full Gauss-Newton step: task gain
1, LM damping 1e-12), integrated by ``Configuration.integrate_inplace``, from the keyframe
``shrm`` (the nominal legs' closed mechanism), until the frame's position error is at most
``position_tol`` and its rotation angle at most ``orientation_tol`` (read from MuJoCo's body
pose), or ``max_iter`` steps.  The returned legs are the slide values m{i}_p{j}.
"""
import re

import numpy as np

from ik_sets import pose_errors, working_poses
from shrm.verify.mjcf import arm_mjcf

#: the QP solver of every mink step
QP_SOLVER = "daqp"
#: Levenberg-Marquardt damping of the QP's Hessian (mink's default)
DAMPING = 1e-12
#: mink steps per solve at most
MAX_ITER_DEFAULT = 100
#: a leg lock of shrm's MJCF: <joint name="m{i}_lock{j}" .../> in <equality>
_LOCK = re.compile(r'^\s*<joint name="m\d+_lock\d"[^>]*/>\n', re.M)


def free_slides_xml(xml, n):
    """The MJCF ``xml`` of an n-module arm without its 3n leg locks (checked: exactly 3n)."""
    out, count = _LOCK.subn("", xml)
    if count != 3 * n:
        raise RuntimeError(f"expected {3 * n} leg locks in the MJCF, found {count}")
    return out


class MinkSolver:
    """mink on the arm with free slides and hard loop closures (module docstring).

    Parameters
    ----------
    arm : shrm.Arm                       n 2-UPS/PS+RPS modules, twist TWIST_DEG
    nominal_legs : array-like, (n, 3)    the start legs (m): the keyframe's closed mechanism
    position_tol : float                 stop when the frame's position error is at most this (m)
    orientation_tol : float              ... and its rotation angle at most this (rad)
    max_iter : int                       step cap
    """

    def __init__(self, arm, nominal_legs, *, position_tol, orientation_tol, max_iter=MAX_ITER_DEFAULT):
        import mink
        import mujoco

        self._mink = mink
        n = arm.n
        nominal_legs = np.asarray(nominal_legs, dtype=float)
        m = arm_mjcf(arm, nominal_legs, working_poses(arm, nominal_legs))
        self.model = mujoco.MjModel.from_xml_string(free_slides_xml(m.xml, n))
        ids = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name) for name in m.leg_joints]
        self.slide_adr = self.model.jnt_qposadr[ids]
        self.q0 = self.model.key_qpos[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, "shrm")].copy()
        self.body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"m{n}_platform")
        closures = [f"m{i}_s{j}" for i in range(1, n + 1) for j in (1, 2, 3)]
        self.closures = mink.EqualityConstraintTask(self.model, cost=1.0, equalities=closures)
        self.task = mink.FrameTask(f"m{n}_platform", "body", position_cost=1.0, orientation_cost=1.0)
        self.configuration = mink.Configuration(self.model, self.q0)
        self.n, self.position_tol, self.orientation_tol, self.max_iter = n, position_tol, orientation_tol, max_iter

    def errors(self, target):
        """Position (m) and orientation (rad) error of the frame m_n1 in MuJoCo's current state."""
        d = self.configuration.data
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = d.xmat[self.body].reshape(3, 3), d.xpos[self.body]
        dp, dr = pose_errors(T, target)
        return float(dp), float(dr)

    def solve(self, target):
        """Legs (n, 3) (m), steps taken and the final errors (m, rad) for one target (4, 4)."""
        mink, conf = self._mink, self.configuration
        conf.update(self.q0)
        self.task.set_target(mink.SE3.from_matrix(np.asarray(target, dtype=float)))
        it = 0
        while True:
            dp, dr = self.errors(target)
            if (dp <= self.position_tol and dr <= self.orientation_tol) or it == self.max_iter:
                break
            v = mink.solve_ik(conf, [self.task], 1.0, QP_SOLVER, damping=DAMPING, limits=[],
                              constraints=[self.closures])
            conf.integrate_inplace(v, 1.0)
            it += 1
        return conf.data.qpos[self.slide_adr].reshape(self.n, 3).copy(), it, (dp, dr)

    def closure_residual(self):
        """Largest |residual| (m) of the loop closures in the current state."""
        return float(np.max(np.abs(self.closures.compute_error(self.configuration))))
