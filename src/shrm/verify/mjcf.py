"""MJCF (MuJoCo XML) model of an arm of parallel modules, generated from its module types' legs.

No MuJoCo import here: this module writes text.  The model is the mechanism, not a pose of
it; the working pose enters only as the keyframe ``shrm`` (the seed for the settle).

Body tree of module i, built from its type's :meth:`~shrm.modules.base.ModuleType.legs_layout`
(frames in :mod:`shrm.conventions`; every body's frame below is given in its parent's frame)::

    m{i}_base          m_i0; for i = 1 the world origin, for i >= 2 a child of
                       m{i-1}_platform rotated Rz(twist angle) -- no joint: the rigid,
                       twisted connection between modules (Eq. 19)
      m{i}_leg{j}      actuated leg j (1-based, leg_names order) at its base joint A_ij, its
                       base joint: U = hinges m{i}_u{j}a about the layout axis t_j then
                       m{i}_u{j}b about a_j = t_j x z; R = hinge m{i}_r{j} about its axis;
                       the leg lies along the body's z at zero joint angles
        m{i}_rod{j}    slide m{i}_p{j} along the leg (local z): the active P joint;
                       site m{i}_tip{j} = the platform joint's centre at r_ij from A_ij
      m{i}_{name}      a passive leg whose first joint is P (e.g. the PS leg): slide m{i}_pz
                       along its axis (z of m_i0 unless the layout gives one)
        m{i}_platform  m_i1, on the passive leg's S joint: ball m{i}_s at its platform point;
                       sites m{i}_b{j} at the actuated legs' platform joints, m{i}_o at o_i

A module without a passive leg hangs its platform on its last actuated leg's rod instead (the
ball m{i}_s is that leg's S joint).  Loop closure: ``connect`` equality constraints make site
m{i}_tip{j} coincide with m{i}_b{j} (the S joints of the other actuated legs).  Leg lengths:
``joint`` equality constraints lock every slide m{i}_p{j} at r_ij (polycoef; the slides have
qpos0 = 0).  Gravity and contacts are off; the geoms only give the bodies mass and a picture.
With an inertia model (``arm_mjcf(..., inertia=)``, :class:`shrm.dynamics.ArmInertia`) the
bodies carry its masses instead (:mod:`.mjcf_inertia`) and gravity is on.
"""
import os
import tempfile
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import ShrmError
from ..numerics.quaternion import matrix_quaternion
from . import mjcf_inertia as _mi

#: the ball joint's quaternion occupies 4 qpos entries (w, x, y, z)
BALL = "ball"
_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class ArmMjcf:
    """A generated model.

    xml : str                    the MJCF document
    joints : tuple of (name, kind)  every joint in MuJoCo's qpos order; kind is
                                 "hinge", "slide" or "ball"
    keyframe : ndarray (nq,)     qpos of the keyframe ``shrm`` (the working pose)
    leg_joints : tuple of str    the active slides m{i}_p{j}, module by module, in leg order
    """

    xml: str
    joints: tuple
    keyframe: np.ndarray
    leg_joints: tuple

    def write(self, path):
        """Write the XML to ``path``, whole or not at all: to a temporary file in the same
        directory, renamed to ``path`` when complete (deleted on error; OSError propagates)."""
        real = os.path.realpath(path)
        fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(real)}.", dir=os.path.dirname(real))
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(self.xml)
            mask = os.umask(0)
            os.umask(mask)
            os.chmod(tmp, 0o666 & ~mask)
            os.replace(tmp, real)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)


def _f(x):
    return repr(float(x))


def _v(v):
    return " ".join(_f(x) for x in v)


def _axis(v):
    """An axis as MJCF text: integers where every component is one (e.g. "1 0 0")."""
    v = np.asarray(v, float)
    if np.all(v == np.round(v)) and not np.any(np.signbit(v) & (v == 0)):
        return " ".join(str(int(x)) for x in v)
    return _v(v)


def _u_axes(leg):
    """Hinge axes (t, a) (m_i0, unit) of a U joint at the base: t the layout's axis (default
    z x the radial direction of the base point), a = t x z.  With the leg along z at zero
    angles, R = Rot(t, q_a) Rot(a, q_b); singular only when the leg lies along t."""
    if leg.axis is None:
        r = np.asarray(leg.base, float) * [1.0, 1.0, 0.0]
        t = np.cross(_Z, r / np.linalg.norm(r))
    else:
        t = np.asarray(leg.axis, float)
    return t, np.cross(t, _Z)


def _base_angles(leg, d):
    """Seed values (rad) of a leg's base joints for its unit direction d (m_i0), closed form:
    U: Rot(t, q_a) Rot(a, q_b) z = cos q_b cos q_a z + cos q_b sin q_a a - sin q_b t;
    R about w: Rot(w, q) z = cos q z + sin q (w x z)."""
    kind = leg.joints[0]
    if kind == "U":
        t, a = _u_axes(leg)
        qb = np.arcsin(np.clip(-d @ t, -1.0, 1.0))
        return [float(np.arctan2(d @ a, d[2])), float(qb)]
    if kind == "R":
        return [float(np.arctan2(d @ np.cross(np.asarray(leg.axis, float), _Z), d[2]))]
    return []


def leg_directions(module, pose):
    """Unit directions (m, 3) and lengths (m,) of a module's legs (its layout order) at
    ``pose``, in m_i0: from each base joint to its platform joint (the type's transform)."""
    layout = module.legs_layout()
    T = np.asarray(module.transform(pose), float)
    A = np.array([np.asarray(g.base, float) for g in layout])
    b = np.array([np.asarray(g.platform, float) for g in layout])
    B = np.einsum("...ab,...jb->...ja", T[:3, :3], b) + T[:3, 3][None, :]
    d = B - A
    lengths = np.linalg.norm(d, axis=-1)
    return d / lengths[:, None], lengths


def _leg_geoms(r, rad):
    return (f'<geom type="capsule" fromto="0 0 0 0 0 {_f(0.55 * r)}" size="{_f(rad)}" '
            f'rgba="0.35 0.45 0.75 1"/>')


def _rod_geoms(r, rad):
    return (f'<geom type="capsule" fromto="0 0 {_f(-0.55 * r)} 0 0 0" size="{_f(0.6 * rad)}" '
            f'rgba="0.8 0.8 0.85 1"/>')


def _polygon(P, rad, rgba):
    """Capsules around the closed polygon through the points P (k, 3)."""
    out = []
    for a in range(len(P)):
        b = (a + 1) % len(P)
        out.append(f'<geom type="capsule" fromto="{_v(P[a])} {_v(P[b])}" size="{_f(rad)}" rgba="{rgba}"/>')
    return out


def _num(x):
    """A coordinate as MJCF text, an exact zero as "0"."""
    return "0" if x == 0 else _f(x)


def _rot(w, q):
    """Rotation matrix (3, 3) by q (rad) about the unit axis w (Rodrigues)."""
    K = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    return np.eye(3) + np.sin(q) * K + (1.0 - np.cos(q)) * (K @ K)


def _z_to(d):
    """The rotation (3, 3) turning z into the unit vector d about z x d (the shortest)."""
    w = np.cross(_Z, d)
    s = np.linalg.norm(w)
    if s == 0:
        return np.eye(3) if d[2] > 0 else _rot(np.array([1.0, 0.0, 0.0]), np.pi)
    return _rot(w / s, np.arctan2(s, d[2]))


class _Model:
    """What the module bodies add to the model: joints, keyframe values, active slides, equality rows."""

    def __init__(self, inertia=None):
        self.joints, self.key, self.leg_joints, self.eq = [], [], [], []
        self.inertia = inertia

    def inertial(self, b, make, *args):
        """The line of an ``<inertial>`` element (:mod:`.mjcf_inertia`) at indentation b, or none."""
        line = None if self.inertia is None else make(*args)
        return [] if line is None else [b + line]

    def joint(self, line, name, kind, values):
        self.joints.append((name, kind))
        self.key += list(values)
        return line


def _base_joint_lines(mdl, i, j, leg, d, b):
    """The MJCF lines of leg j's base joint (U: two hinges, R: one, S: a ball) with their seed
    values for the leg direction d (m_i0); returns (lines, the leg body's rotation R(m_i0 <- leg))."""
    kind, q = leg.joints[0], _base_angles(leg, d)
    if kind == "U":
        t, a = _u_axes(leg)
        return ([mdl.joint(f'{b}  <joint name="m{i}_u{j}{s}" type="hinge" axis="{_axis(ax)}"/>', f"m{i}_u{j}{s}",
                           "hinge", [v]) for s, ax, v in (("a", t, q[0]), ("b", a, q[1]))],
                _rot(t, q[0]) @ _rot(a, q[1]))
    if kind == "R":
        w = np.asarray(leg.axis, float)
        return [mdl.joint(f'{b}  <joint name="m{i}_r{j}" type="hinge" axis="{_axis(w)}"/>', f"m{i}_r{j}", "hinge",
                          q)], _rot(w, q[0])
    if kind == "S":
        R = _z_to(d)
        return [mdl.joint(f'{b}  <joint name="m{i}_a{j}" type="ball"/>', f"m{i}_a{j}", BALL,
                          matrix_quaternion(R))], R
    raise ShrmError(f"MJCF: leg {leg.name}: no model of a base joint {kind!r} in {leg.joints!r} (U, R or S)")


def _platform_open(mdl, i, b, parent_R, module, pose, point):
    """The platform body m{i}_platform hung on its ball joint at ``point`` (m_i1) from a parent
    body of rotation parent_R (m_i0) whose origin is the joint's centre."""
    pos = "" if not np.any(point) else f' pos="{_v(-np.asarray(point, float))}"'
    jpos = "" if not np.any(point) else f' pos="{_v(point)}"'
    if parent_R is None:
        quat = module.rotation_quaternion(pose)
    else:
        quat = matrix_quaternion(parent_R.T @ np.asarray(module.transform(pose), float)[:3, :3])
    return [f'{b}<body name="m{i}_platform"{pos}>',
            mdl.joint(f'{b}  <joint name="m{i}_s" type="ball"{jpos}/>', f"m{i}_s", BALL, quat),
            *mdl.inertial(b + "  ", lambda: _mi.platform_line(mdl.inertia, i - 1))]


def _actuated_leg(mdl, i, j, leg, r, d, rad, b, spine):
    """Actuated leg j (1-based) locked at length r (m): its base joint, the prismatic rod and
    its tip site; with ``spine`` = (module, pose) the platform hangs on its tip.  Returns the
    lines and the closing lines (innermost last)."""
    lines = [f'{b}<body name="m{i}_leg{j}" pos="{_v(leg.base)}">']
    joint_lines, R = _base_joint_lines(mdl, i, j, leg, d, b)
    lines += joint_lines
    lines += mdl.inertial(b + "  ", lambda: _mi.cylinder_line(mdl.legs[j - 1]))
    lines.append(f'{b}  {_leg_geoms(r, rad)}')
    lines.append(f'{b}  <body name="m{i}_rod{j}">')
    lines.append(mdl.joint(f'{b}    <joint name="m{i}_p{j}" type="slide" axis="0 0 1"/>', f"m{i}_p{j}", "slide", [r]))
    mdl.leg_joints.append(f"m{i}_p{j}")
    lines += mdl.inertial(b + "    ", lambda: _mi.piston_line(mdl.legs[j - 1]))
    lines.append(f'{b}    {_rod_geoms(r, rad)}')
    lines.append(f'{b}    <site name="m{i}_tip{j}" size="{_f(1.5 * rad)}"/>')
    if spine is None:
        mdl.eq.append(f'    <connect name="m{i}_s{j}" site1="m{i}_tip{j}" site2="m{i}_b{j}"/>')
    mdl.eq.append(f'    <joint name="m{i}_lock{j}" joint1="m{i}_p{j}" polycoef="{_f(r)} 0 0 0 0"/>')
    if spine is None:
        return lines + [f'{b}  </body>', f'{b}</body>'], []
    lines += _platform_open(mdl, i, b + "    ", R, *spine, leg.platform)
    return lines, [f'{b}</body>', f'{b}  </body>', f'{b}    </body>']


def _passive_leg(mdl, i, leg, d, zvis, rad, b, module, pose):
    """A passive leg whose first joint is P carrying the platform: its fixed sleeve (a geom of
    the base body), its slide m{i}_pz and the platform on its S joint.  Returns (lines, closing)."""
    A = np.asarray(leg.base, float)
    u = _Z if leg.axis is None else np.asarray(leg.axis, float)
    T = np.asarray(module.transform(pose), float)
    tip = T[:3, :3] @ np.asarray(leg.platform, float) + T[:3, 3]
    sleeve = " ".join(_num(x) for x in np.concatenate([A, A + 0.5 * zvis * u]))
    rod = " ".join(_num(x) for x in np.concatenate([-0.55 * zvis * u, np.zeros(3)]))
    pos = "" if not np.any(A) else f' pos="{_v(A)}"'
    lines = [f'{b}<geom type="capsule" fromto="{sleeve}" size="{_f(1.5 * rad)}" rgba="0.6 0.3 0.3 1"/>',
             f'{b}<body name="m{i}_{leg.name}"{pos}>',
             mdl.joint(f'{b}  <joint name="m{i}_pz" type="slide" axis="{_axis(u)}"/>', f"m{i}_pz", "slide",
                       [(tip - A) @ u]),
             f'{b}  <geom type="capsule" fromto="{rod}" size="{_f(rad)}" rgba="0.8 0.5 0.5 1"/>',
             *mdl.inertial(b + "  ", lambda: _mi.piston_line(mdl.legs[mdl.layout.index(leg)], u))]
    lines[1:1] = mdl.inertial(b, lambda: _mi.cylinder_line(mdl.legs[mdl.layout.index(leg)], u, A))
    lines += _platform_open(mdl, i, b + "  ", None, module, pose, leg.platform)
    return lines, [f'{b}</body>', f'{b}  </body>']


def _module_lines(mdl, k, module, legs, pose, twist, ind):
    """The bodies of module k (0-based) at indentation ``ind``: (lines, closing lines, the
    indentation inside its platform)."""
    i = k + 1
    try:
        layout = tuple(module.legs_layout())
    except NotImplementedError as e:
        raise ShrmError(f"MJCF: {e} (ModuleType.legs_layout)") from None
    active = [g for g in layout if g.actuated]
    passive = [g for g in layout if not g.actuated and g.joints[0] == "P"]
    d, _ = leg_directions(module, pose)
    mdl.layout = layout
    mdl.legs = None if mdl.inertia is None else mdl.inertia.legs_of(k, len(layout))
    rad = 0.02 * float(module.size)
    quat = "" if k == 0 else f' quat="{_v([np.cos(twist / 2), 0, 0, np.sin(twist / 2)])}"'
    lines, closing = [f'{ind}<body name="m{i}_base"{quat}>'], [f"{ind}</body>"]
    b = ind + "  "
    lines += [b + g for g in _polygon([np.asarray(g.base, float) for g in active], rad, "0.3 0.3 0.3 1")]
    spine = (module, pose)
    for j, leg in enumerate(active, start=1):
        on = spine if not passive and j == len(active) else None
        leg_lines, leg_close = _actuated_leg(mdl, i, j, leg, float(legs[j - 1]), d[layout.index(leg)], rad, b, on)
        lines += leg_lines
        closing += leg_close
    if passive:
        leg = passive[0]
        pl, pc = _passive_leg(mdl, i, leg, d[layout.index(leg)], float(np.mean(legs)), rad, b, module, pose)
        lines += pl
        closing += pc
    p = closing[-1].replace("</body>", "") + "  "
    lines += [p + g for g in _polygon([np.asarray(g.platform, float) for g in active], rad, "0.75 0.6 0.2 1")]
    lines.append(f'{p}<site name="m{i}_o" size="{_f(1.5 * rad)}"/>')
    lines += [f'{p}<site name="m{i}_b{j}" pos="{_v(g.platform)}" size="{_f(1.5 * rad)}"/>'
              for j, g in enumerate(active, start=1)]
    return lines, closing, p


def arm_mjcf(arm, legs, poses, title="shrm arm", *, inertia=None):
    """Generate the MJCF model of the arm.

    Parameters
    ----------
    arm : Arm                            its modules (their legs_layout, transform) and twist angles
    legs : array-like, shape (n, dof)    locked lengths of the actuated legs (m)
    poses : array-like, shape (n, dof)   working poses for the keyframe (the types' coordinates)
    inertia : ArmInertia, optional       the bodies' masses and inertias and gravity
                                         (:mod:`.mjcf_inertia`); None: masses from the geoms'
                                         density, no gravity (a kinematic model)

    Returns
    -------
    ArmMjcf
    """
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    mdl = _Model(inertia)
    grav = "0 0 0" if inertia is None else _v(inertia.gravity)
    geom_mass = "" if inertia is None else ' inertiafromgeom="false"'
    lines = [
        f'<mujoco model={quoteattr(title)}>',
        f'  <compiler angle="radian" autolimits="true"{geom_mass}/>',
        f'  <option gravity="{grav}" jacobian="dense">',
        '    <flag contact="disable"/>',
        '  </option>',
        '  <default>',
        '    <geom contype="0" conaffinity="0" density="1000"/>',
        '  </default>',
        '  <worldbody>',
    ]
    closing, ind = [], "    "
    for k, module in enumerate(arm.modules):
        ml, mc, ind = _module_lines(mdl, k, module, legs[k], poses[k], arm.twist_angles[k], ind)
        lines += ml
        closing += mc
    lines += closing[::-1]
    lines += ['  </worldbody>', '  <equality>', *mdl.eq, '  </equality>', '  <keyframe>',
              f'    <key name="shrm" qpos="{_v(mdl.key)}"/>', '  </keyframe>', '</mujoco>']
    return ArmMjcf(xml="\n".join(lines) + "\n", joints=tuple(mdl.joints), keyframe=np.array(mdl.key),
                   leg_joints=tuple(mdl.leg_joints))


def solution_mjcf(sol):
    """:func:`arm_mjcf` for an :class:`~shrm.solve.ArmSolution` (its working poses as keyframe)."""
    return arm_mjcf(sol.arm, sol.legs, sol.poses, title=sol.config.title or "shrm arm")
