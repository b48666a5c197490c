"""Scenes of obstacles and the arm's clearance from them (docs/redundancy.md).

:class:`Scene` (``margin`` and obstacles in m_10: convex :class:`Sphere`, :class:`Capsule`,
:class:`Box`, :class:`HalfSpace`; triangle meshes, :class:`Mesh`), read from TOML by :func:`load_scene` or a mapping by
:func:`parse_scene`; :class:`ArmBody` covers the arm (capsules around the legs, discs around
the platforms) and :func:`clearances` gives every pair's signed clearance and its gradient with
respect to the leg lengths.
"""
from .body import ArmBody
from .clearance import Clearance, clearances
from .load import Scene, load_scene, parse_scene
from .mesh import Mesh, load_mesh
from .shapes import Box, Capsule, HalfSpace, Sphere

__all__ = ["ArmBody", "Box", "Capsule", "Clearance", "HalfSpace", "Mesh", "Scene", "Sphere", "clearances", "load_mesh",
           "load_scene", "parse_scene"]
