"""The 6-UPS Gough-Stewart hexapod as a :class:`~shrm.modules.base.ModuleType`: thin calls to
this folder's functions with the module's joints ``base``, ``platform``."""
from dataclasses import dataclass

import numpy as np

from ...conventions import PAPER_MATERIAL
from ...errors import ShrmError
from ..base import LegBeam, LegLayout, ModuleType
from . import geometry
from .checks import check_joints
from .jacobian import leg_sigma_min, module_jacobian
from .pose import pose_distance


@dataclass(frozen=True, eq=False)
class Hexapod(ModuleType):
    """A 6-UPS Gough-Stewart module: six UPS legs from base joints a_j to platform joints b_j.

    Pose (x, y, z [m], rx, ry, rz [rad]): the platform origin o_i in m_i0 and the rotation
    vector of R(m_i0 <- m_i1) (:mod:`.geometry`).  Legs (u1, ..., u6) [m], u_j = |R b_j + p - a_j|.
    Springs: the six legs' axial stiffness E S / u_j (:mod:`.springs`); no constraint wrench.

    Parameters
    ----------
    base : array (6, 3), or (k, 6, 3) for k modules side by side (:meth:`ModuleType.stack`)
        Base joints a_j in m_i0 (m): six distinct points, not all on one line.
    platform : array (6, 3) or (k, 6, 3)
        Platform joints b_j in m_i1 (m), the same conditions.
    """

    base: np.ndarray
    platform: np.ndarray

    type_name = "6-UPS"
    dof = 6
    pose_names = ("x", "y", "z", "rx", "ry", "rz")
    pose_units = ("m", "m", "m", "rad", "rad", "rad")
    leg_names = ("u1", "u2", "u3", "u4", "u5", "u6")
    spring_names = leg_names
    spring_labels = leg_names
    material_keys = ("E", "S")
    material_default = {k: PAPER_MATERIAL[k] for k in ("E", "S", "EI", "G")}
    max_modes = 40
    root_name = "z"
    config_keys = (("base", "m"), ("platform", "m"))
    #: a module of examples/hexapods.toml, its joints written out (the warm-up scales them)
    warmup_table = {"base": geometry.semi_regular(0.20, 12.0).tolist(),
                    "platform": geometry.semi_regular(0.15, 12.0, platform=True).tolist(),
                    "legs": [0.30, 0.31, 0.32, 0.31, 0.30, 0.29], "rates": [0.05] * 6}

    def __post_init__(self):
        base = check_joints(self.base, "base", self.type_name)
        platform = check_joints(self.platform, "platform", self.type_name)
        if base.shape != platform.shape:
            raise ShrmError(f"{self.type_name}: base and platform must have one shape, got {base.shape} and "
                            f"{platform.shape}")
        for name, x in (("base", base), ("platform", platform)):
            x = np.array(x, float)
            x.flags.writeable = False
            object.__setattr__(self, name, x)

    def __eq__(self, other):
        return (type(other) is type(self) and np.array_equal(self.base, other.base)
                and np.array_equal(self.platform, other.platform))

    def __hash__(self):
        return hash((self.base.shape, self.base.tobytes(), self.platform.tobytes()))

    @classmethod
    def from_table(cls, table, where):
        """The module of a ``[[modules]]`` table: its ``base`` and ``platform`` (:mod:`.config`),
        checked, and a design not singular at its home pose for the table's legs; one ShrmError
        line naming ``where`` otherwise."""
        from .config import check_design, read_joints

        for k, _ in cls.config_keys:
            if k not in table:
                raise ShrmError(f"{where}: missing key {k!r}")
        base = read_joints(table["base"], f"{where}.base", platform=False)
        platform = read_joints(table["platform"], f"{where}.platform", platform=True)
        try:
            module = cls(base=base, platform=platform)
        except ShrmError as e:
            raise ShrmError(f"{where}: {str(e).split(': ', 1)[-1]}") from None
        check_design(module, table.get("legs"), where)
        return module

    def to_table(self):
        """{"base": joints, "platform": joints} (:func:`.config.joints_entry`: six (x, y, z), m)."""
        from .config import joints_entry
        return {"base": joints_entry(self.base), "platform": joints_entry(self.platform)}

    @classmethod
    def from_config(cls, module_config):
        return module_config.module

    @classmethod
    def stack(cls, modules):
        """One instance for ``modules`` side by side: base, platform (k, 6, 3)."""
        return cls(base=np.stack([m.base for m in modules]), platform=np.stack([m.platform for m in modules]))

    def _each(self, count):
        """``count`` single modules in the C order of a batch (..., k) (:meth:`ModuleType._each`)."""
        one = [type(self)(base=b, platform=p) for b, p in zip(self.base.reshape(-1, 6, 3),
                                                            self.platform.reshape(-1, 6, 3))]
        return [one[i % len(one)] for i in range(count)]

    def home_pose(self, legs):
        """The platform parallel to the base (R = I) at (0, 0, h) (:func:`.geometry.home_pose`: the
        legs' mean square matched); a ShrmError where no such h exists."""
        pose = geometry.home_pose(self.base, self.platform, legs)
        if not np.all(np.isfinite(pose)):
            raise ShrmError(f"{self.type_name}: home pose does not exist: the legs {np.asarray(legs).tolist()} m "
                            "are too short for the platform parallel to the base; choose the assembly mode "
                            "('mode' or 'pose_hint')")
        return pose

    def ik(self, poses):
        return geometry.ik(self.base, self.platform, poses)

    def fk_all(self, legs, **kw):
        """Every real assembly mode (:class:`.result.HexapodFKResult`) by the all-solutions solver
        :func:`shrm.modules.hexapod.fk.fk_all` (imported when called)."""
        from .modes import fk_all
        return fk_all(self, legs, **kw)

    def fk_track(self, legs, start, **kw):
        from .track import fk_track
        return fk_track(self.base, self.platform, legs, start, **kw)

    def follow(self, r0, r1, start, *, engine=None):
        """The default continuation (:meth:`ModuleType.follow`: CONTINUATION_STEPS_DEFAULT equal
        steps of :meth:`fk_track` with its defaults); under numba its step loop in one compiled
        call (:func:`._kernels.follow.follow`, the same poses and flags bit for bit)."""
        from ...engine import resolve

        if resolve(engine) != "numba":
            return super().follow(r0, r1, start, engine=engine)
        from .track import follow_compiled

        return follow_compiled(self.base, self.platform, r0, r1, start)

    def transform(self, poses):
        return geometry.transform(poses)

    def jacobian(self, poses, *, engine=None):
        """Rows: the six legs [e_j^T, ((R b_j) x e_j)^T] on the twist [v_oi; omega] (m_i0)."""
        return module_jacobian(self.base, self.platform, np.asarray(poses, float))

    def jacobian_rate(self, poses, twists):
        """(d/dt J) t of the six leg rows (:func:`.rates.module_jacobian_rate`)."""
        from .rates import module_jacobian_rate
        return module_jacobian_rate(self.base, self.platform, poses, twists)

    def point_rows(self, poses):
        """The six leg rows as point rows (:func:`.rates.module_point_rows`)."""
        from .rates import module_point_rows
        return module_point_rows(self.base, self.platform, poses)

    def spring_stiffness(self, legs, poses, material):
        from .springs import spring_stiffness
        return spring_stiffness(legs, *(material[k] for k in self.material_keys))

    @property
    def size(self):
        """The base joints' circumradius about their centroid (m)."""
        s = geometry.joint_radius(self.base)
        return float(s) if np.ndim(s) == 0 else s

    @property
    def length_unit(self):
        return 1.0

    def pose_distance(self, a, b):
        return pose_distance(a, b, self.size)

    def sigma_min(self, poses):
        return leg_sigma_min(self.base, self.platform, self.size, np.asarray(poses, float))

    def polynomial_system(self, legs):
        """The forward kinematics in Study parameters for Bertini (:mod:`.system`: 8 equations,
        total degree 128, 40 finite solutions for a general platform)."""
        from .system import polynomial_system
        return polynomial_system(self.base, self.platform, legs)

    def rotation_quaternion(self, poses):
        """(w, x, y, z) of the pose's rotation vector, closed form (:func:`.geometry.quaternion`)."""
        return geometry.quaternion(np.asarray(poses, float)[..., 3:])

    def legs_layout(self):
        """Six UPS legs u1..u6 from a_j to b_j; the U joint's base-fixed axis is horizontal, the
        tangent z x (a_j - c) / |...| of the base joints' circle about their centroid c (x where
        a_j is on the vertical through c) (:func:`.geometry.u_axes`)."""
        A, B = np.moveaxis(self.base, -2, 0), np.moveaxis(self.platform, -2, 0)
        T = np.moveaxis(geometry.u_axes(self.base), -2, 0)
        return tuple(LegLayout(self.leg_names[j], "UPS", True, A[j].copy(), B[j].copy(), T[j].copy())
                     for j in range(6))

    def leg_beams(self, material):
        """Six axial beams (E, S; I = EI / E in bending, released by the U and S joints, so only
        the axial springs E S / u_j of :meth:`spring_stiffness` come out of the frame model)."""
        E, S = float(material["E"]), float(material["S"])
        EI = float(material.get("EI", self.material_default["EI"]))
        G = float(material.get("G", self.material_default["G"]))
        return tuple(LegBeam(E, S, EI / E, G) for _ in range(6))

    def kernels(self):
        """The compiled kernels (:mod:`._kernels`: the tracking, and ``arm_ik``, the compiled arm IK
        :mod:`._arm_ik`) when numba is installed, else None."""
        from ...engine import numba_available
        if not numba_available():
            return None
        from . import _kernels
        return _kernels
