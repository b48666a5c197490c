"""MJCF (MuJoCo XML) model of an n(2-UPS/PS+RPS) arm, generated from its config.

No MuJoCo import here: this module writes text.  The model is the mechanism, not a pose of
it; the working pose enters only as the keyframe ``shrm`` (the seed for the settle).

Body tree of module i (frames in :mod:`shrm.conventions`; every body's frame below is given
in its parent's frame)::

    m{i}_base          m_i0; for i = 1 the world origin, for i >= 2 a child of
                       m{i-1}_platform rotated Rz(twist_angle (-1)**i) -- no joint: the rigid,
                       twisted connection between modules (Eq. 19)
      m{i}_leg{j}      at A_ij, j = 1, 3: U joint = hinges m{i}_u{j}a about t_j = z x a_j
                       then m{i}_u{j}b about a_j (a_j = A_ij / |A_ij|, the radial axis)
        m{i}_rod{j}    slide m{i}_p{j} along the leg (local z): the active P joint;
                       site m{i}_tip{j} = the S-joint centre at distance r_ij from A_ij
      m{i}_leg2        at A_i2: R joint = hinge m{i}_r2 about X_i
        m{i}_rod2      slide m{i}_p2, site m{i}_tip2
      m{i}_ps          slide m{i}_pz along Z_i: the passive PS leg's P joint (qpos = Z_i)
        m{i}_platform  m_i1: ball m{i}_s at o_i (the PS leg's S joint); sites m{i}_b{j}
                       at B_ij and m{i}_o at o_i

Loop closure: ``connect`` equality constraints make site m{i}_tip{j} coincide with m{i}_b{j}
(the S joints of the three active legs).  Leg lengths: ``joint`` equality constraints lock
every slide m{i}_p{j} at r_ij (polycoef; the slides have qpos0 = 0).  Per module 12 dofs
(6 + 2 + 4) and 12 equality rows (9 + 3): the closed arm is rigid.  Gravity and contacts
are off; the geoms only give the bodies mass and a picture.
"""
import os
import tempfile
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np

from ..conventions import SQRT3, TWIST_DEG_DEFAULT, base_points, module_twist_angle, platform_points
from ..modules.ups_ps_rps.ik import module_points

#: the ball joint's quaternion occupies 4 qpos entries (w, x, y, z)
BALL = "ball"


@dataclass(frozen=True)
class ArmMjcf:
    """A generated model.

    xml : str                    the MJCF document
    joints : tuple of (name, kind)  every joint in MuJoCo's qpos order; kind is
                                 "hinge", "slide" or "ball"
    keyframe : ndarray (nq,)     qpos of the keyframe ``shrm`` (the working pose)
    leg_joints : tuple of str    the active slides m{i}_p{j}, module by module, j = 1..3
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


def platform_quaternion(beta, lam):
    """Unit quaternion (w, x, y, z) of R = Rx(beta) Ry(lambda) (Eq. 4d)."""
    cb, sb, cl, sl = np.cos(beta / 2), np.sin(beta / 2), np.cos(lam / 2), np.sin(lam / 2)
    return np.array([cb * cl, sb * cl, cb * sl, sb * sl])


def u_joint_axes():
    """Hinge axes (t_j, a_j) of the U joints of legs 1 and 3 in m_i0, shape (2, 2, 3) (unit).

    a_j is the radial unit vector of A_ij, t_j = z x a_j the tangent.  With the leg frame's
    z along the leg at zero angles, R = Rot(t, q_a) Rot(a, q_b); the U joint is singular only
    when the leg lies along t_j (horizontal), far from the working poses.
    """
    a = np.array([[SQRT3 / 2, -0.5, 0.0], [-SQRT3 / 2, -0.5, 0.0]])
    t = np.cross([0.0, 0.0, 1.0], a)
    return np.stack([np.stack([t[0], a[0]]), np.stack([t[1], a[1]])])


def leg_angles(L, l, pose):
    """Seed values of the leg joints of one module at ``pose`` (closed form).

    Returns
    -------
    u : ndarray (2, 2)   (q_a, q_b) of the U joints of legs 1 and 3 (rad)
    r2 : float           R-joint angle of leg 2 about X_i (rad)
    lengths : ndarray (3,)  |B_j - A_j| (m)

    The leg direction d = Rot(t, q_a) Rot(a, q_b) z = cos q_b cos q_a z + cos q_b sin q_a a
    - sin q_b t, and Rot(X, q) z = (0, -sin q, cos q).
    """
    A, B, _, _ = module_points(L, l, pose)
    d = B - A
    lengths = np.linalg.norm(d, axis=-1)
    d = d / lengths[:, None]
    axes = u_joint_axes()
    u = np.zeros((2, 2))
    for k, j in enumerate((0, 2)):
        t, a = axes[k]
        u[k, 1] = np.arcsin(np.clip(-d[j] @ t, -1.0, 1.0))
        u[k, 0] = np.arctan2(d[j] @ a, d[j][2])
    r2 = np.arctan2(-d[1][1], d[1][2])
    return u, float(r2), lengths


def _leg_geoms(r, rad):
    return (f'<geom type="capsule" fromto="0 0 0 0 0 {_f(0.55 * r)}" size="{_f(rad)}" '
            f'rgba="0.35 0.45 0.75 1"/>')


def _rod_geoms(r, rad):
    return (f'<geom type="capsule" fromto="0 0 {_f(-0.55 * r)} 0 0 0" size="{_f(0.6 * rad)}" '
            f'rgba="0.8 0.8 0.85 1"/>')


def _triangle(P, rad, rgba):
    out = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        out.append(f'<geom type="capsule" fromto="{_v(P[a])} {_v(P[b])}" size="{_f(rad)}" rgba="{rgba}"/>')
    return out


def _leg_body(i, j, A, r, rad, b, u, r2, joints, key, leg_joints, eq):
    """The MJCF lines of leg j (0-based) of module i (1-based) at base joint A, locked at length
    r (m): its U (legs 1, 3) or R (leg 2) joint, the prismatic rod and its tip site; appends
    its joints, keyframe values, locked joint and equality constraints to the lists given."""
    lines = [f'{b}<body name="m{i}_leg{j + 1}" pos="{_v(A)}">']
    if j == 1:
        lines.append(f'{b}  <joint name="m{i}_r2" type="hinge" axis="1 0 0"/>')
        joints.append((f"m{i}_r2", "hinge"))
        key.append(r2)
    else:
        kk = 0 if j == 0 else 1
        axes = u_joint_axes()
        for s, q in (("a", 0), ("b", 1)):
            lines.append(f'{b}  <joint name="m{i}_u{j + 1}{s}" type="hinge" axis="{_v(axes[kk, q])}"/>')
            joints.append((f"m{i}_u{j + 1}{s}", "hinge"))
            key.append(u[kk, q])
    lines.append(f'{b}  {_leg_geoms(r, rad)}')
    lines.append(f'{b}  <body name="m{i}_rod{j + 1}">')
    lines.append(f'{b}    <joint name="m{i}_p{j + 1}" type="slide" axis="0 0 1"/>')
    joints.append((f"m{i}_p{j + 1}", "slide"))
    leg_joints.append(f"m{i}_p{j + 1}")
    key.append(r)
    lines.append(f'{b}    {_rod_geoms(r, rad)}')
    lines.append(f'{b}    <site name="m{i}_tip{j + 1}" size="{_f(1.5 * rad)}"/>')
    lines.append(f'{b}  </body>')
    lines.append(f'{b}</body>')
    eq.append(f'    <connect name="m{i}_s{j + 1}" site1="m{i}_tip{j + 1}" site2="m{i}_b{j + 1}"/>')
    eq.append(f'    <joint name="m{i}_lock{j + 1}" joint1="m{i}_p{j + 1}" polycoef="{_f(r)} 0 0 0 0"/>')
    return lines


def arm_mjcf(L, l, legs, poses, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), title="shrm arm"):
    """Generate the MJCF model of the arm.

    Parameters
    ----------
    L, l : array-like, shape (n,)      circumradii (m)
    legs : array-like, shape (n, 3)    locked leg lengths r_ij (m)
    poses : array-like, shape (n, 3)   working poses (Z, beta, lambda) for the keyframe
    twist_angle : float                angle (rad) between consecutive modules (Eq. 19)

    Returns
    -------
    ArmMjcf
    """
    L, l, legs, poses = (np.asarray(x, float) for x in (L, l, legs, poses))
    n = poses.shape[0]
    joints, key, leg_joints, eq = [], [], [], []
    lines = [
        f'<mujoco model={quoteattr(title)}>',
        '  <compiler angle="radian" autolimits="true"/>',
        '  <option gravity="0 0 0" jacobian="dense">',
        '    <flag contact="disable"/>',
        '  </option>',
        '  <default>',
        '    <geom contype="0" conaffinity="0" density="1000"/>',
        '  </default>',
        '  <worldbody>',
    ]
    close = []
    ind = "    "
    for k in range(n):
        i = k + 1
        Lk, lk = L[k], l[k]
        rad = 0.02 * Lk
        A, Bp = base_points(Lk), platform_points(lk)  # m_i0 and m_i1
        u, r2, _ = leg_angles(Lk, lk, poses[k])
        if k == 0:
            lines.append(f'{ind}<body name="m{i}_base">')
        else:
            a = module_twist_angle(i, twist_angle)
            lines.append(f'{ind}<body name="m{i}_base" quat="{_v([np.cos(a / 2), 0, 0, np.sin(a / 2)])}">')
        b = ind + "  "
        lines += [b + g for g in _triangle(A, rad, "0.3 0.3 0.3 1")]
        for j in range(3):
            lines += _leg_body(i, j, A[j], legs[k, j], rad, b, u, r2, joints, key, leg_joints, eq)
        Z = poses[k, 0]
        zvis = float(np.mean(legs[k]))  # ~ the home Z, for the picture only
        lines += [
            f'{b}<geom type="capsule" fromto="0 0 0 0 0 {_f(0.5 * zvis)}" size="{_f(1.5 * rad)}"'
            ' rgba="0.6 0.3 0.3 1"/>',
            f'{b}<body name="m{i}_ps">',
            f'{b}  <joint name="m{i}_pz" type="slide" axis="0 0 1"/>',
            f'{b}  <geom type="capsule" fromto="0 0 {_f(-0.55 * zvis)} 0 0 0" size="{_f(rad)}"'
            ' rgba="0.8 0.5 0.5 1"/>',
            f'{b}  <body name="m{i}_platform">',
            f'{b}    <joint name="m{i}_s" type="ball"/>',
        ]
        joints += [(f"m{i}_pz", "slide"), (f"m{i}_s", BALL)]
        key.append(Z)
        key += list(platform_quaternion(poses[k, 1], poses[k, 2]))
        p = b + "    "
        lines += [p + g for g in _triangle(Bp, rad, "0.75 0.6 0.2 1")]
        lines.append(f'{p}<site name="m{i}_o" size="{_f(1.5 * rad)}"/>')
        for j in range(3):
            lines.append(f'{p}<site name="m{i}_b{j + 1}" pos="{_v(Bp[j])}" size="{_f(1.5 * rad)}"/>')
        close.append((b, p))
        ind = p
    for b, p in reversed(close):
        lines += [f"{b}  </body>", f"{b}</body>", f"{b[:-2]}</body>"]
    lines += ['  </worldbody>', '  <equality>', *eq, '  </equality>', '  <keyframe>',
              f'    <key name="shrm" qpos="{_v(key)}"/>', '  </keyframe>', '</mujoco>']
    return ArmMjcf(xml="\n".join(lines) + "\n", joints=tuple(joints), keyframe=np.array(key),
                   leg_joints=tuple(leg_joints))


def solution_mjcf(sol):
    """:func:`arm_mjcf` for an :class:`~shrm.solve.ArmSolution` (its working poses as keyframe)."""
    cfg = sol.config
    return arm_mjcf(sol.L, sol.l, sol.legs, sol.poses, twist_angle=np.deg2rad(cfg.twist_deg),
                    title=cfg.title or "shrm arm")
