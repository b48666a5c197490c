"""Joint centres and frames of every module of an arm, in the arm's base frame m_10.

One class for every user (drawing, verification models), constructors: the batched
:func:`arm_geometry_modules` here, for an :class:`~shrm.arm.model.Arm` of modules of any types
(their :meth:`~shrm.modules.base.ModuleType.legs_layout` and
:meth:`~shrm.modules.base.ModuleType.transform`, the frames of
:func:`shrm.arm.fk.arm_fk_modules`); the convenience ``arm_geometry(L, l, poses, twist_angle)``
of the paper's module type (in that type's folder, importable from here for a deprecation
period); and the independent plain loop of
:func:`shrm.verify.geometry.independent_arm_geometry`, which shares nothing with arm_fk but the
conventions (so that the verification engines do not check shrm against itself).

Frames and units: :mod:`shrm.conventions`.  Module k (0-based) has base frame m_(k+1)0 with
origin O_(k+1) (the base centre) and platform frame m_(k+1)1 with origin o_(k+1).
"""
from dataclasses import dataclass, fields

import numpy as np

from .fk import arm_fk_modules


@dataclass(frozen=True)
class ArmGeometry:
    """Frames and joint centres of an n-module arm, every point in m_10 (m).

    base_joints : (..., n, dof, 3)      the base joint centres of each module's actuated legs
                                        (its type's ``leg_names`` order)
    platform_joints : (..., n, dof, 3)  their platform joint centres
    base_centers : (..., n, 3)          O_i, the origin of m_i0 (equal to o_(i-1) for i >= 2)
    platform_centers : (..., n, 3)      o_i, the origin of m_i1
    base2world, platform2world : (..., n, 4, 4)   m_i0 -> m_10 and m_i1 -> m_10
    passive_base_joints, passive_platform_joints : (..., n, p, 3) or None
        The base and platform joint centres of the modules' passive legs
        (:class:`~shrm.modules.base.LegLayout` with ``actuated`` False, in their layout's order),
        p the most passive legs a module of the arm has, NaN rows for a module with fewer; None
        where the constructor does not give them (the verification's).
    """

    base_joints: np.ndarray
    platform_joints: np.ndarray
    base_centers: np.ndarray
    platform_centers: np.ndarray
    base2world: np.ndarray
    platform2world: np.ndarray
    passive_base_joints: np.ndarray = None
    passive_platform_joints: np.ndarray = None

    @property
    def n(self):
        """Number of modules."""
        return self.base_centers.shape[-2]

    @property
    def leg_lengths(self):
        """|platform joint - base joint| of the actuated legs (m), shape (..., n, dof)."""
        return np.linalg.norm(self.platform_joints - self.base_joints, axis=-1)

    @property
    def points(self):
        """Every actuated joint centre and frame origin, shape (..., n * (2 dof + 2), 3): for axis
        limits."""
        p = np.concatenate([self.base_joints, self.platform_joints, self.base_centers[..., None, :],
                            self.platform_centers[..., None, :]], axis=-2)
        return p.reshape(p.shape[:-3] + (-1, 3))

    def __getitem__(self, index):
        """The geometry of the batch entry ``index`` (an index into the leading batch axes)."""
        return ArmGeometry(**{f.name: None if getattr(self, f.name) is None else getattr(self, f.name)[index]
                              for f in fields(self)})


def apply_transforms(T, p):
    """Apply homogeneous transforms T (..., 4, 4) to points p (..., k, 3)."""
    return np.einsum("...ab,...kb->...ka", T[..., :3, :3], p) + T[..., None, :3, 3]


def _layout(module, actuated, width):
    """The base (in m_i0) and platform (in m_i1) joint centres (width, 3) of one module's actuated
    or passive legs (:meth:`~shrm.modules.base.ModuleType.legs_layout`), NaN rows after its own."""
    legs = [g for g in module.legs_layout() if bool(g.actuated) == actuated]
    base, plat = np.full((width, 3), np.nan), np.full((width, 3), np.nan)
    for j, g in enumerate(legs):
        base[j], plat[j] = np.asarray(g.base, float), np.asarray(g.platform, float)
    return base, plat


def _joints(arm, poses, frames, actuated):
    """Base and platform joint centres (..., n, width, 3) in m_10 of the arm's actuated (width dof)
    or passive legs (width the most of a module; None where no module has one)."""
    width = arm.dof if actuated else max(sum(not g.actuated for g in m.legs_layout()) for m in arm.modules)
    if width == 0:
        return None, None
    base, plat = (np.array(x) for x in zip(*(_layout(m, actuated, width) for m in arm.modules)))
    lead = poses.shape[:-2]
    M = arm.transforms(poses)
    A = apply_transforms(frames.base2world, np.broadcast_to(base, lead + base.shape))
    B = apply_transforms(frames.base2world, apply_transforms(M, np.broadcast_to(plat, lead + plat.shape)))
    return A, B


def arm_geometry_modules(arm, poses, *, engine=None):
    """Joint centres of the whole arm in m_10: each module's legs (its type's
    :meth:`~shrm.modules.base.ModuleType.legs_layout`) placed by its transform and the arm's
    frames (:func:`shrm.arm.fk.arm_fk_modules`).

    Parameters
    ----------
    arm : Arm
        n modules of any types.
    poses : array-like, shape (..., n, dof)
        Module poses (each type's coordinates, SI: m, rad), each in its own base frame.
    engine : {None, "auto", "numba", "numpy"}
        The engine of the frames (:mod:`shrm.engine`).

    Returns
    -------
    ArmGeometry
        With the passive legs' joint centres.
    """
    poses = arm.check_array(poses, "poses", "arm_geometry_modules", finite=False)
    frames = arm_fk_modules(arm, poses, engine=engine)
    A, B = _joints(arm, poses, frames, True)
    PA, PB = _joints(arm, poses, frames, False)
    T = frames.base2world
    return ArmGeometry(base_joints=A, platform_joints=B, base_centers=T[..., :3, 3].copy(),
                       platform_centers=frames.centers.copy(), base2world=T, platform2world=frames.platform2world,
                       passive_base_joints=PA, passive_platform_joints=PB)
