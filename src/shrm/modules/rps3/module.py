"""The 3-RPS module as a :class:`~shrm.modules.base.ModuleType`: thin calls to this folder's
functions with the module's sizes L, l."""
from dataclasses import dataclass

import numpy as np

from .checks import check_sizes
from ...conventions import PAPER_MATERIAL as MATERIAL_DEFAULT
from ...errors import ShrmError
from .tolerances import RPS3_CONTINUATION_STEPS
from ..base import LegLayout, ModuleType
from . import geometry
from .jacobian import leg_sigma_min, module_jacobian, module_jacobian_rate, module_point_rows
from .pose import pose_distance


@dataclass(frozen=True)
class Rps3(ModuleType):
    """A 3-RPS module (Lee & Shah 1988; Tsai 1999): three RPS legs, R axes tangent to the base circle.

    Pose (Z [m], beta [rad], lambda [rad]): the platform centre's height and the tilt
    R = Rx(beta) Ry(lambda) Rz(gamma) of the upright family; gamma, x, y follow
    (:mod:`.geometry`).  Legs (r1, r2, r3) [m].  The twisted family (the platform turned by pi
    about z) is reported by :meth:`fk_all` apart (``twisted``), not as poses.

    Parameters
    ----------
    L, l : float, or array (k,) for k modules side by side (:meth:`ModuleType.stack`)
        Base and platform circumradii (m), positive and finite.
    """

    L: float
    l: float

    type_name = "3-RPS"
    dof = 3
    pose_names = ("Z", "beta", "lambda")
    pose_units = ("m", "rad", "rad")
    leg_names = ("r1", "r2", "r3")
    spring_names = ("r1", "r2", "r3", "c1", "c2", "c3")
    spring_labels = ("r1", "r2", "r3", "R1-T", "R2-T", "R3-T")
    material_keys = ("E", "S", "EI")
    material_default = MATERIAL_DEFAULT
    max_modes = 16
    root_name = "t1"  # the univariate's roots: t1 = tan(theta_1 / 2) of leg 1's angle (a pure number)
    root_label = "t1 = tan(theta_1 / 2)"
    config_keys = (("L", "m"), ("l", "m"))
    warmup_table = {"L": 1.0, "l": 0.8, "legs": [1.0, 1.2, 1.3], "rates": [0.5, 0.5, 0.5]}  # examples/rps3.toml

    def __post_init__(self):
        L, l = check_sizes(self.L, self.l, self.type_name)
        self._freeze_sizes(L=L, l=l)

    @classmethod
    def from_config(cls, module_config):
        return cls(**module_config.params)

    def home_pose(self, legs):
        """The pose at equal legs (their mean r): (sqrt(r^2 - (L - l)^2), 0, 0); a ShrmError
        where r <= |L - l| (no such pose)."""
        pose = geometry.home_pose(self.L, self.l, legs)
        if not np.all(np.isfinite(pose)):
            r = float(np.max(np.asarray(legs, float).mean(-1)[~np.isfinite(pose[..., 0])]))
            raise ShrmError(f"{self.type_name}: home pose does not exist: mean leg length {r} m <= |L - l|; "
                            "choose the assembly mode ('mode' or 'pose_hint')")
        return pose

    def ik(self, poses):
        return geometry.ik(self.L, self.l, poses)

    def fk_all(self, legs, **kw):
        from .fk_all import fk_all
        return fk_all(self.L, self.l, legs, **kw)

    def fk_track(self, legs, start, **kw):
        from .track import fk_track
        return fk_track(self.L, self.l, legs, start, **kw)

    def follow(self, r0, r1, start, *, engine=None):
        """The 3-RPS continuation of :mod:`.continuation` (RPS3_CONTINUATION_STEPS equal steps
        with a second-order predictor and a det-sign guard), compiled under numba
        (:func:`._arm_ik.branch.follow_kernel`, the same steps)."""
        from ...engine import resolve
        from .continuation import follow

        r0, r1, x = (np.asarray(a, float) for a in (r0, r1, start))
        shape = np.broadcast_shapes(r0.shape, r1.shape, x.shape)
        m = int(np.prod(shape[:-1], dtype=int))
        r0, r1, x = (np.ascontiguousarray(np.broadcast_to(a, shape).reshape(m, 3)) for a in (r0, r1, x))
        L, l = (np.ascontiguousarray(np.broadcast_to(np.asarray(a, float), shape[:-1]).reshape(m))
                for a in (self.L, self.l))
        if resolve(engine) == "numba":
            from ._arm_ik.branch import follow_kernel
            p, ok = np.empty((m, 3)), np.empty(m, bool)
            follow_kernel(L, l, r0, r1, x, RPS3_CONTINUATION_STEPS, p, ok)
        else:
            p, ok = follow(L, l, r0, r1, x)
        return p.reshape(shape), ok.reshape(shape[:-1])

    def transform(self, poses):
        return geometry.transform(self.l, poses)

    def jacobian(self, poses, *, engine=None):
        return module_jacobian(self.L, self.l, np.asarray(poses, float))

    def jacobian_rate(self, poses, twists):
        """(d/dt J) t of the point rows of :meth:`jacobian` (:func:`.jacobian.module_jacobian_rate`)."""
        return module_jacobian_rate(self.L, self.l, poses, twists)

    def point_rows(self, poses):
        """The rows of :meth:`jacobian` as point rows (:func:`.jacobian.module_point_rows`)."""
        return module_point_rows(self.L, self.l, poses)

    def spring_stiffness(self, legs, poses, material):
        from .springs import spring_stiffness
        return spring_stiffness(legs, *(material[k] for k in self.material_keys))

    @property
    def size(self):
        return self.L

    def pose_distance(self, a, b):
        return pose_distance(a, b, self.L)

    def sigma_min(self, poses):
        return leg_sigma_min(self.L, self.l, np.asarray(poses, float))

    def legs_layout(self):
        """Three RPS legs, leg j's R axis w_j = z x u_j at A_j (:mod:`.geometry`)."""
        L, l = np.asarray(self.L, float), np.asarray(self.l, float)
        A = np.moveaxis(L[..., None, None] * geometry.U, -2, 0)
        B = np.moveaxis(l[..., None, None] * geometry.U, -2, 0)
        return tuple(LegLayout(f"r{j + 1}", "RPS", True, A[j], B[j], geometry.W[j].copy()) for j in range(3))

    def leg_beams(self, material):
        """The three legs of :meth:`legs_layout` as beams whose frame model gives
        :meth:`spring_stiffness` (:mod:`.frame_model`)."""
        from .frame_model import leg_beams
        return leg_beams(material)

    def kernels(self):
        """The compiled kernels when numba is installed, else None (:mod:`.compiled`): the
        stages of :func:`.fk_all.fk_all` (:mod:`._kernels`) and ``arm_ik`` (:mod:`._arm_ik`)."""
        from ...engine import numba_available
        if not numba_available():
            return None
        from . import compiled
        return compiled

    def working_mode_codes(self, legs, poses, *, engine=None):
        """The default's codes (the continuation from the home pose), compiled under numba
        (:mod:`._arm_ik.branch`; a module without a home pose is NO_WORKING_MODE on its own)."""
        from ...engine import resolve
        if resolve(engine) != "numba":
            return super().working_mode_codes(legs, poses, engine=engine)
        from ._arm_ik.branch import working_mode_codes
        return working_mode_codes(self.L, self.l, legs, poses)

    def sweep_route(self):
        """The compiled sweep of arms of 3-RPS modules in the unit band: tables of working modes
        over the box and one kernel per sample (:mod:`.sweep`)."""
        from .sweep import evaluate_compiled

        return evaluate_compiled

    def polynomial_system(self, legs, family="upright"):
        """Variables c1, s1, c2, s2, c3, s3 (cos, sin theta_j); the three sides and c^2 + s^2 = 1;
        the pose of a solution by :func:`.geometry.pose_from_joints`.  ``family``: which real
        solutions are real poses, "upright" (the default: twisted modes are not), "twisted" or
        "any" (:func:`.system.polynomial_system`)."""
        from .system import polynomial_system
        return polynomial_system(float(self.L), float(self.l), np.asarray(legs, float), family)
