"""The 2-UPS/PS+RPS module as a :class:`~shrm.modules.base.ModuleType`: thin calls to this
folder's functions with the module's sizes L, l."""
from dataclasses import dataclass

import numpy as np

from .conventions import MATERIAL_DEFAULT, SPRING_LABELS, SPRING_NAMES, base_points, platform_points
from ...errors import ShrmError
from ..base import LegLayout, ModuleType
from .checks import check_sizes
from .fk_all import module_fk_all
from .ik import module_ik
from .jacobian import module_jacobian, module_jacobian_rate, module_point_rows
from .pose import _pose_distance
from .springs import _spring_stiffness
from .track import module_fk_track
from .transform import module_transforms
from .working_mode import continuation, follow_leg_path, home_pose


@dataclass(frozen=True)
class UpsPsRps(ModuleType):
    """A 2-UPS/PS+RPS module (Hu et al. 2015): two UPS legs, one RPS leg, a passive PS leg.

    Pose (Z [m], beta [rad], lambda [rad]), legs (r1, r2, r3) [m]: :mod:`shrm.conventions`.

    Parameters
    ----------
    L, l : float, or array (k,) for k modules side by side (:meth:`ModuleType.stack`)
        Base and platform circumradii (m), positive and finite.
    """

    L: float
    l: float

    type_name = "2-UPS/PS+RPS"
    dof = 3
    compiled_transform = True
    pose_names = ("Z", "beta", "lambda")
    pose_units = ("m", "rad", "rad")
    leg_names = ("r1", "r2", "r3")
    spring_names = SPRING_NAMES
    spring_labels = SPRING_LABELS
    material_keys = ("E", "S", "EI")
    material_default = MATERIAL_DEFAULT
    max_modes = 24
    config_keys = (("L", "m"), ("l", "m"))
    #: the warm-up's long legs (rms leg > 4 L, polynomial.long_legs): the lane roots of two
    #: polynomials (kernels().poly_roots, fk_all_from_w), ~2700 L as given and ~9e5 L (the
    #: tolerances' rounding floors: fk_all._fk_all_scaled; equal legs, which the working mode's
    #: continuation from the home pose follows straight up); ordinary legs take neither
    warmup_extra_tables = ({"L": 1.1, "l": 0.9, "legs": [3000.0, 3000.2, 3000.3], "rates": [0.5] * 3},
                           {"L": 1.1, "l": 0.9, "legs": [1e6, 1e6, 1e6], "rates": [0.5] * 3})

    def __post_init__(self):
        L, l = check_sizes(self.L, self.l, self.type_name)
        self._freeze_sizes(L=L, l=l)

    @classmethod
    def from_config(cls, module_config):
        return cls(**module_config.params)

    def home_pose(self, legs):
        return home_pose(self.L, self.l, legs)[0]

    def ik(self, poses):
        return module_ik(self.L, self.l, poses)

    def fk_all(self, legs, **kw):
        return module_fk_all(self.L, self.l, legs, **kw)

    def fk_track(self, legs, start, **kw):
        return module_fk_track(self.L, self.l, legs, start, **kw)

    def transform(self, poses):
        return module_transforms(poses)

    def jacobian(self, poses, *, engine=None):
        return module_jacobian(self.L, self.l, poses, engine=engine)

    def jacobian_rate(self, poses, twists):
        """(d/dt J) t of the point rows of :meth:`jacobian` (:func:`.jacobian.module_jacobian_rate`)."""
        return module_jacobian_rate(self.L, self.l, poses, twists)

    def point_rows(self, poses):
        """The rows of :meth:`jacobian` as point rows (:func:`.jacobian.module_point_rows`)."""
        return module_point_rows(self.L, self.l, poses)

    def spring_stiffness(self, legs, poses, material):
        # unchecked (inf where Z = 0): the arm's statics names the module (shrm.arm.statics)
        return _spring_stiffness(np.asarray(legs, dtype=float), np.asarray(poses, dtype=float),
                                 *(np.asarray(material[k], dtype=float) for k in ("E", "S", "EI")))

    def follow(self, r0, r1, start, *, engine=None):
        """The continuation of :func:`.working_mode.follow_leg_path` (predictor-corrector
        with step halving; a path that meets a singularity is not followed: False)."""
        r0, r1, x = (np.asarray(a, float) for a in (r0, r1, start))
        shape = np.broadcast_shapes(r0.shape, r1.shape, x.shape)
        m = int(np.prod(shape[:-1], dtype=int))
        flat = [np.ascontiguousarray(np.broadcast_to(a, shape).reshape(m, 3)) for a in (r0, r1, x)]
        L = np.broadcast_to(np.asarray(self.L, float), shape[:-1]).reshape(m)
        l = np.broadcast_to(np.asarray(self.l, float), shape[:-1]).reshape(m)
        if m == 0:
            return np.empty(shape), np.ones(shape[:-1], bool)
        res = follow_leg_path(L, l, flat[2], flat[0], flat[1], engine=engine, on_failure="flag")
        return res.poses.reshape(shape), ~res.failed.reshape(shape[:-1])

    def continuation(self, legs, *, where=None, engine=None, on_failure="raise"):
        """:func:`.working_mode.continuation` (from the home pose sqrt(r_bar**2 - (L - l)**2),
        modules outside [0.25, 2] m followed as their copies scaled by a power of two; a path
        that meets a singularity raises a SingularityError, or is flagged)."""
        legs = np.asarray(legs, float)
        L, l = (np.broadcast_to(np.asarray(a, float), legs.shape[:-1]) for a in (self.L, self.l))
        p, info = continuation(L, l, legs, where=where, engine=engine, on_failure=on_failure)
        return p, info["failed"] if on_failure == "flag" else np.zeros(np.shape(p)[:-1], bool)

    def continuation_info(self, legs, *, tol=None, where=None, engine=None):
        """:func:`.working_mode.continuation` of modules side by side (k, 3), with the
        ``sigma_min`` and ``steps`` of each path (k,); a singular path raises its SingularityError."""
        legs = np.asarray(legs, float)
        L, l = (np.broadcast_to(np.asarray(a, float), legs.shape[:-1]) for a in (self.L, self.l))
        return continuation(L, l, legs, tol=tol, where=where, engine=engine)

    def choose_mode(self, modes, *, how="continuation", pose=None, index=None, where="module"):
        """:func:`.working_mode.choose_mode` (a pose hint's Z in proportion with L; ties in the
        max-distance go to the nearest in the sum of the three distances)."""
        from .working_mode import choose_mode

        return choose_mode(modes, self.L, how=how, pose=pose, index=index, where=where)

    def working_mode_codes(self, legs, poses, *, engine=None):
        """:func:`.branch_codes.working_mode_codes` (compiled under numba)."""
        from .branch_codes import working_mode_codes

        return working_mode_codes(self.L, self.l, legs, poses, engine=engine, kept=self.__dict__)

    def home_modes(self, legs, *, engine=None):
        """The continuation from home of :func:`.working_mode.continuation` (on_failure "flag"),
        batched; no home pose where the mean leg length is <= |L - l|."""

        legs = np.asarray(legs, float)
        shape = legs.shape[:-1]
        L, l = (np.broadcast_to(np.asarray(x, float), shape).reshape(-1) for x in (self.L, self.l))
        flat = legs.reshape(-1, 3)
        home = flat.mean(-1) > np.abs(L - l)
        poses, ok = np.full(flat.shape, np.nan), np.zeros(len(flat), bool)
        if home.any():
            p, info = continuation(L[home], l[home], flat[home], where="module", engine=engine, on_failure="flag")
            poses[home], ok[home] = p, ~info["failed"]
        return poses.reshape(legs.shape), home.reshape(shape), ok.reshape(shape)

    def spring_problem(self, kp, pose):
        """:func:`.springs.spring_problem` at the pose's Z."""
        from .springs import spring_problem

        return spring_problem(kp, pose[0])

    def kernels(self):
        """The compiled kernels of this folder (:mod:`._kernels`; the numba engine only), with
        ``arm_ik`` (:mod:`._kernels.arm_ik`: the compiled arm IK)."""
        from . import _kernels

        return _kernels

    def sweep_route(self):
        """The compiled sweep of arms of 2-UPS/PS+RPS modules with L in the unit band: tables of
        working modes over the box and one kernel per sample (:mod:`.sweep`)."""
        from .sweep import evaluate_compiled

        return evaluate_compiled

    @property
    def size(self):
        return self.L

    @property
    def length_unit(self):
        """2**k m for a module solved at the scale 2**-k (L outside the unit band,
        :func:`~shrm.modules.ups_ps_rps.scale.size_exponents`), else 1.0."""
        from .scale import size_exponents

        k = size_exponents(self.L)
        if k is None:
            return 1.0 if np.ndim(self.L) == 0 else np.ones(np.shape(self.L))
        return float(np.ldexp(1.0, int(k))) if np.ndim(k) == 0 else np.ldexp(1.0, k)

    def pose_distance(self, a, b):
        return _pose_distance(np.asarray(a, float), np.asarray(b, float), self.L)

    def sigma_min(self, poses):
        from .singularity import leg_sigma_min

        return leg_sigma_min(self.L, self.l, np.asarray(poses, float))

    def legs_layout(self):
        """Legs 1 and 3 UPS, their U joints' first axis the tangent t_j = z x a_j (a_j the unit
        radial direction of A_ij), leg 2 RPS with its R axis along X_i, the passive PS leg from
        O_i (its P along Z_i) to its S joint at o_i (:mod:`shrm.conventions`)."""
        A = np.moveaxis(base_points(np.asarray(self.L, float)), -2, 0)   # (3, [k,] 3)
        B = np.moveaxis(platform_points(np.asarray(self.l, float)), -2, 0)
        x = np.array([1.0, 0.0, 0.0])
        t = np.cross([0.0, 0.0, 1.0], base_points(1.0)[[0, 2]])  # z x a_j, legs 1 and 3
        zero = np.zeros(np.shape(A[0]))
        return (LegLayout("r1", "UPS", True, A[0], B[0], t[0]),
                LegLayout("r2", "RPS", True, A[1], B[1], x),
                LegLayout("r3", "UPS", True, A[2], B[2], t[1]),
                LegLayout("ps", "PS", False, zero, zero.copy()))

    def rotation_quaternion(self, poses):
        """The closed form of R = Rx(beta) Ry(lambda) (Eq. 4d) in half angles."""
        from .quaternion import platform_quaternion

        poses = np.asarray(poses, float)
        return platform_quaternion(poses[..., 1], poses[..., 2])

    def leg_beams(self, material):
        """The frame model of :mod:`shrm.modules.ups_ps_rps.frame_model`."""
        from .frame_model import leg_beams

        return leg_beams(material)

    def polynomial_system(self, legs):
        """Eqs. 6-7 in (z, cb, sb, cl, sl): :mod:`shrm.modules.ups_ps_rps.homotopy`."""
        from .homotopy import polynomial_system

        return polynomial_system(self.L, self.l, legs)

    def follow_grid(self, r0, r1, start, grid, *, where, origin="the start pose", tol=None, advice=None,
                    **options):
        """The continuation of :mod:`shrm.modules.ups_ps_rps.leg_path` (``options``: its
        ``max_halvings``)."""
        from .leg_path import follow_grid

        return follow_grid(self.L, self.l, r0, r1, start, grid, where=where, origin=origin, tol=tol,
                           advice=advice, **options)
