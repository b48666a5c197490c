"""Drawing geometry: every leg's joint centres and the module frames of an arm, from its types.

The legs are the module types' own (:meth:`~shrm.modules.base.ModuleType.legs_layout`): any
number, any joints; a module's platform sits where its type's
:meth:`~shrm.modules.base.ModuleType.transform` puts it.  Everything broadcasts over leading
batch axes (``...``), e.g. the frames of an animation.  Frames and units:
:mod:`shrm.conventions`.
"""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ArmDrawing:
    """Frames and leg joint centres of an n-module arm, every point in m_10 (m).

    base2world, platform2world : (..., n, 4, 4)   m_i0 -> m_10 and m_i1 -> m_10
    layouts : tuple of n tuples of LegLayout       each module's legs, in its type's order
    base_joints, platform_joints : tuple of n arrays (..., m_i, 3)   every leg's base and
                                   platform joint centre
    """

    base2world: np.ndarray
    platform2world: np.ndarray
    layouts: tuple
    base_joints: tuple
    platform_joints: tuple

    @property
    def n(self):
        """Number of modules."""
        return len(self.layouts)

    @property
    def base_centers(self):
        """O_i, (..., n, 3) (m)."""
        return self.base2world[..., :3, 3]

    @property
    def platform_centers(self):
        """o_i, (..., n, 3) (m)."""
        return self.platform2world[..., :3, 3]

    @property
    def points(self):
        """Every joint centre and frame origin, shape (..., k, 3): for axis limits."""
        return np.concatenate(list(self.base_joints) + list(self.platform_joints)
                              + [self.base_centers, self.platform_centers], axis=-2)

    def __getitem__(self, index):
        """The drawing of the batch entry ``index`` (an index into the leading batch axes)."""
        return ArmDrawing(self.base2world[index], self.platform2world[index], self.layouts,
                          tuple(a[index] for a in self.base_joints), tuple(b[index] for b in self.platform_joints))

    def actuated(self, k):
        """Indices (into module k's layout) of its actuated legs."""
        return [j for j, g in enumerate(self.layouts[k]) if g.actuated]


def _apply(T, p):
    """Apply homogeneous transforms T (..., 4, 4) to points p (..., k, 3)."""
    return np.einsum("...ab,...kb->...ka", T[..., :3, :3], p) + T[..., None, :3, 3]


def _layout_points(layout, side):
    return np.array([np.asarray(getattr(g, side), float) for g in layout]).reshape(-1, 3)


def module_points(module, poses):
    """A module's layout, its legs' base joints (..., m, 3) and platform joints (..., m, 3) in
    m_i0 (m), and its transforms m_i1 -> m_i0 (..., 4, 4), at poses (..., dof)."""
    layout = tuple(module.legs_layout())
    T = np.asarray(module.transform(poses), float)
    A = _layout_points(layout, "base") + np.zeros(T.shape[:-2] + (1, 3))
    B = np.einsum("...ab,...jb->...ja", T[..., :3, :3], _layout_points(layout, "platform") + np.zeros(A.shape)) \
        + T[..., None, :3, 3]
    return layout, A, B, T


def arm_drawing(arm, poses, frames=None):
    """The drawing of an arm at poses (..., n, dof); ``frames`` its ArmFrames at those poses
    (default: :func:`shrm.arm.fk.arm_fk_modules`)."""
    poses = np.asarray(poses, float)
    if frames is None:
        from ..arm.fk import arm_fk_modules

        frames = arm_fk_modules(arm, poses)
    T0 = frames.base2world
    layouts, A, B = [], [], []
    for k, module in enumerate(arm.modules):
        layout, a, b, _ = module_points(module, poses[..., k, :])
        layouts.append(layout)
        A.append(_apply(T0[..., k, :, :], a))
        B.append(_apply(T0[..., k, :, :], b))
    return ArmDrawing(T0, frames.platform2world, tuple(layouts), tuple(A), tuple(B))


def module_geometry(module, poses):
    """Single modules in their own base frame m_i0 (for the assembly-mode figure): the drawing
    of a one-module arm at poses (..., dof), base frame = identity."""
    layout, A, B, T = module_points(module, poses)
    T0 = np.broadcast_to(np.eye(4), T.shape).copy()
    return ArmDrawing(T0[..., None, :, :], T[..., None, :, :].copy(), (layout,), (A, ), (B, ))
