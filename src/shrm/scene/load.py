"""A scene: obstacles in the arm's base frame m_10 (m) and the clearance margin (docs/redundancy.md).

TOML schema (all lengths in m, points in m_10)::

    margin = 0.02                       # m, >= 0: the clearance every body point keeps
    [[obstacles]]
    shape = "sphere"                    # center = [x, y, z], radius
    [[obstacles]]
    shape = "capsule"                   # a = [...], b = [...], radius
    [[obstacles]]
    shape = "box"                       # center, size = [sx, sy, sz], rpy_deg = [r, p, y] (optional:
                                        #   R(m_10 <- box) = Rz(y) Ry(p) Rx(r), degrees)
    [[obstacles]]
    shape = "halfspace"                 # point, normal (the free side is where it points)
    [[obstacles]]
    shape = "mesh"                      # file (STL, OBJ or PLY, relative to the scene file),
                                        #   optional scale (1), rpy_deg, translation ([0, 0, 0]):
                                        #   points = R (scale v) + translation (trimesh: the
                                        #   ``scene`` extra; :mod:`shrm.scene.mesh`)

From Python: :func:`parse_scene` takes the same mapping, or build :class:`Scene` from the
shapes of :mod:`shrm.scene.shapes`.
"""
import tomllib
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ..io.configvalues import _is_list, _number, _show, _table, _unknown, _vector
from pathlib import Path

from .mesh import Mesh, load_mesh
from .shapes import Box, Capsule, HalfSpace, Sphere

#: the keys of each shape's table (besides ``shape``), and which are optional
_KEYS = {"sphere": ({"center", "radius"}, set()), "capsule": ({"a", "b", "radius"}, set()),
         "box": ({"center", "size"}, {"rpy_deg"}), "halfspace": ({"point", "normal"}, set()),
         "mesh": ({"file"}, {"scale", "rpy_deg", "translation"})}
_TOP = {"margin", "obstacles"}


@dataclass(frozen=True)
class Scene:
    """Obstacles (tuple of :mod:`shrm.scene.shapes` objects and :class:`~shrm.scene.mesh.Mesh`, m_10) and
    ``margin`` (m, >= 0)."""

    obstacles: tuple = ()
    margin: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        m = _number(self.margin, "scene.margin")
        if m < 0:
            raise ShrmError(f"scene.margin: must be >= 0 m, got {m:g}")
        object.__setattr__(self, "margin", m)
        for k, o in enumerate(self.obstacles, start=1):
            if not isinstance(o, (Sphere, Capsule, Box, HalfSpace, Mesh)):
                raise ShrmError(f"scene.obstacles[{k}]: expected a Sphere, Capsule, Box, HalfSpace or Mesh, got "
                                f"{type(o).__name__}")

    @property
    def has_mesh(self):
        """True when some obstacle is a triangle :class:`~shrm.scene.mesh.Mesh`."""
        return any(o.kind == "mesh" for o in self.obstacles)

    def reference_only(self, method, where):
        """True when only the reference route of arm_ik_redundant serves this scene (it has a
        mesh) and ``method`` is None; a ShrmError when ``method`` is "fast" (the compiled route
        has no mesh distances)."""
        if not self.has_mesh:
            return False
        if method == "fast":
            k = next(k for k, o in enumerate(self.obstacles, start=1) if o.kind == "mesh")
            raise ShrmError(f"{where}: method 'fast' does not handle mesh obstacles (obstacles[{k}]); use "
                            "method='reference' or None")
        return True


def _point(d, key, where):
    return np.array(_vector(d[key], f"{where}.{key}", 3), float)


def _radius(d, where):
    return _number(d["radius"], f"{where}.radius", positive=True)


def _rotation(d, where):
    from ..arm.path.targets import rpy_rotation

    if "rpy_deg" not in d:
        return np.eye(3)
    return rpy_rotation(np.deg2rad(np.array(_vector(d["rpy_deg"], f"{where}.rpy_deg", 3), float)))


def _mesh(d, where, base):
    """The :class:`Mesh` of a ``shape = "mesh"`` table (its file relative to ``base``)."""
    if not isinstance(d["file"], str):
        raise ShrmError(f"{where}.file: expected a file name, got {_show(d['file'])}")
    scale = _number(d.get("scale", 1.0), f"{where}.scale", positive=True)
    t = _point(d, "translation", where) if "translation" in d else np.zeros(3)
    return load_mesh(d["file"], base, scale, _rotation(d, where), t, where)


def _obstacle(d, where, base=None):
    """The shape of one ``[[obstacles]]`` table named ``where``."""
    _table(d, where)
    shape = d.get("shape")
    if shape not in _KEYS:
        raise ShrmError(f"{where}.shape: expected one of {', '.join(_KEYS)}, got {_show(shape)}")
    need, optional = _KEYS[shape]
    _unknown(d, need | optional | {"shape"}, where)
    missing = sorted(need - set(d))
    if missing:
        raise ShrmError(f"{where}: missing key {missing[0]!r} (a {shape} needs {', '.join(sorted(need))})")
    if shape == "sphere":
        return Sphere(_point(d, "center", where), _radius(d, where))
    if shape == "capsule":
        return Capsule(_point(d, "a", where), _point(d, "b", where), _radius(d, where))
    if shape == "box":
        size = np.array(_vector(d["size"], f"{where}.size", 3, positive=True), float)
        return Box(_point(d, "center", where), size, _rotation(d, where))
    if shape == "halfspace":
        n = _point(d, "normal", where)
        norm = float(np.linalg.norm(n))
        if not norm > 0:
            raise ShrmError(f"{where}.normal: must not be the zero vector")
        return HalfSpace(_point(d, "point", where), n / norm)
    return _mesh(d, where, base)


def parse_scene(data, source="scene", base=None):
    """The :class:`Scene` of a mapping (as from ``tomllib``; module docstring); a ShrmError of one
    line naming the bad key.  Mesh files are relative to the directory ``base`` (default the
    current one)."""
    _table(data, source)
    _unknown(data, _TOP, source)
    margin = _number(data.get("margin", 0.0), f"{source}: margin")
    if margin < 0:
        raise ShrmError(f"{source}: margin must be >= 0 m, got {margin:g}")
    obs = data.get("obstacles", [])
    if not _is_list(obs):
        raise ShrmError(f"{source}: obstacles: expected [[obstacles]] tables, got {_show(obs)}")
    return Scene(tuple(_obstacle(o, f"{source}: obstacles[{k}]", base) for k, o in enumerate(obs, start=1)), margin)


def load_scene(path):
    """The :class:`Scene` of a TOML file (module docstring); a ShrmError of one line when the file
    is missing, not TOML or a key is bad."""
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except FileNotFoundError:
        raise ShrmError(f"{path}: no such scene file") from None
    except OSError as e:
        raise ShrmError(f"{path}: cannot read: {e.strerror or e}") from None
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ShrmError(f"{path}: invalid TOML: {e}") from None
    return parse_scene(data, str(path), Path(path).parent)
