"""A leg's motion and the forces its two bodies need (docs/dynamics.md, Legs).

Leg from the base joint A (fixed in m_i0) to the platform joint P = o_i + R p (m_i0), length r,
unit axis u, all relative to m_i0 first:

    v_P = v + omega x d,  a_P = a + alpha x d + omega x (omega x d)          (d = R p)
    r' = u . v_P,  u' = (v_P - r' u) / r,  r'' = u . a_P + r |u'|^2,  u'' = (a_P - r'' u - 2 r' u') / r

Its angular velocity relative to m_i0 is u x u' + s u: the spin s about its own axis is the
base joint's.  R (axis w normal to the leg) and P (the leg fixed in direction): s = 0.  U (first
axis t fixed in m_i0, second axis along t x u fixed in the leg): s = c g / (1 - c^2) with
c = t . u, g = t . (u x u').  S: s = 0 (the spin is free and decoupled; a body of revolution
keeps it at 0).

Forces: the leg system (cylinder and piston) needs the wrench M_A (about A, m_10) that its
bodies' accelerations and weights require; its base joint gives no moment about its free axes
e, so the platform joint's force f on the platform obeys (e x u) . f = -e . M_A / r; the
piston's balance along u gives f . u = -F - F_piston . u (F the leg force, tension positive).
What these fix of f is the leg's known part; the rest (F and the forces along the type's
constraint rows) the module's Jacobian gives.
"""
import numpy as np

from .kinematics import cross


def _dot(a, b):
    return np.einsum("...a,...a->...", a, b)


def _spin(kind, axis, u, ud, udd):
    """Spin s and its rate s' (...) of a leg with base joint ``kind`` ("U", "R", "S", "P")."""
    if kind != "U":
        z = np.zeros(u.shape[:-1])
        return z, z
    t = np.asarray(axis, float)
    c, cd = _dot(t, u), _dot(t, ud)
    g, gd = _dot(t, cross(u, ud)), _dot(t, cross(u, udd))
    q = 1.0 - c * c
    s = c * g / q
    return s, (cd * g + c * gd) / q + 2.0 * c * c * cd * g / (q * q)


def leg_relative(leg, T, tw, ac):
    """The leg's motion relative to m_i0 (a dict of (..., k, 3) and (..., k) arrays) for module
    transforms T (..., k, 4, 4), twists tw and accelerations ac (..., k, 6) (m_i0)."""
    A = np.broadcast_to(np.asarray(leg.base, float), T.shape[:-2] + (3,))
    d = np.einsum("...ab,...b->...a", T[..., :3, :3], np.asarray(leg.platform, float))
    v, w, a, al = tw[..., :3], tw[..., 3:], ac[..., :3], ac[..., 3:]
    P = T[..., :3, 3] + d
    vP = v + cross(w, d)
    aP = a + cross(al, d) + cross(w, cross(w, d))
    s = P - A
    r = np.linalg.norm(s, axis=-1)
    u = s / r[..., None]
    rd = _dot(u, vP)
    ud = (vP - rd[..., None] * u) / r[..., None]
    rdd = _dot(u, aP) + r * _dot(ud, ud)
    udd = (aP - rdd[..., None] * u - 2.0 * rd[..., None] * ud) / r[..., None]
    sp, spd = _spin(leg.joints[0], leg.axis, u, ud, udd)
    omega = cross(u, ud) + sp[..., None] * u
    alpha = cross(u, udd) + spd[..., None] * u + sp[..., None] * ud
    return dict(A=A, P=P, vP=vP, aP=aP, r=r, u=u, ud=ud, udd=udd, omega=omega, alpha=alpha)


def _body_wrench(mass, It, Ia, U, omega, alpha, acc, C, g):
    """Needed wrenches about the origin (2, ..., 6) (gravity, inertia) of a body of revolution
    about U (m_10) with centre C, absolute omega, alpha, centre acceleration acc (m_10)."""
    m = mass[..., None]
    Iw = lambda x: It[..., None] * x + (Ia - It)[..., None] * _dot(U, x)[..., None] * U
    Fg = -m * np.asarray(g, float)
    Fi = m * acc
    Mi = Iw(alpha) + cross(omega, Iw(omega))
    Fg = np.broadcast_to(Fg, Fi.shape)
    return np.stack([np.concatenate([Fg, cross(C, Fg)], -1), np.concatenate([Fi, Mi + cross(C, Fi)], -1)])


def _free_force(kind, axis, Rb, U, M, r):
    """The part (2, ..., 3) of the platform joint's force normal to the leg that the base
    joint's free axes fix: (e x U) . f = -e . M / r for every free axis e (m_10)."""
    rr = r[..., None]
    if kind == "S":
        return cross(U, M) / rr
    if kind == "P":
        return np.zeros_like(M)
    axis = np.asarray(axis, float)                  # (3,), or (k, 3) of k modules side by side
    t = np.einsum("...ab,b->...a" if axis.ndim == 1 else "...ab,...b->...a", Rb, axis)
    if kind == "R":
        e = cross(t, U)
        return -(_dot(t, M)[..., None] / rr) * e
    tu = cross(t, U)
    n = np.linalg.norm(tu, axis=-1)[..., None]
    b2 = tu / n
    return -(_dot(t, M)[..., None] / (rr * n)) * b2 - (_dot(b2, M)[..., None] / rr) * cross(b2, U)


def leg_forces(leg, inert, rel, motion, g):
    """(needed wrench of the leg's bodies, known wrench of its platform joint on the platform),
    each (2, ..., k, 6) (gravity, inertia) about the origin of m_10, for the leg's relative
    motion ``rel`` (:func:`leg_relative`), the modules' :class:`~.kinematics.ArmMotion` columns
    ``motion`` (a dict of (..., k, ...) arrays) and the leg's inertia arrays ``inert``."""
    Rb, Ob = motion["Rb"], motion["Ob"]
    W = lambda x: np.einsum("...ab,...b->...a", Rb, x)
    U, ud, udd = W(rel["u"]), W(rel["ud"]), W(rel["udd"])
    Aw, Pw = W(rel["A"]), W(rel["P"])
    wL = W(rel["omega"])
    omega = motion["wb"] + wL
    alpha = motion["ab"] + W(rel["alpha"]) + cross(motion["wb"], wL)
    h1, h2 = inert["cylinder_center"][..., None], inert["piston_center"][..., None]
    x1, x2 = Aw + h1 * U, Pw - h2 * U
    _, a1 = motion["point"](x1, h1 * ud, h1 * udd)
    _, a2 = motion["point"](x2, W(rel["vP"]) - h2 * ud, W(rel["aP"]) - h2 * udd)
    w1 = _body_wrench(inert["cylinder_mass"], *inert["cylinder_inertia"], U, omega, alpha, a1, Ob + x1, g)
    w2 = _body_wrench(inert["piston_mass"], *inert["piston_inertia"], U, omega, alpha, a2, Ob + x2, g)
    need = w1 + w2
    Aabs = Ob + Aw
    M_A = need[..., 3:] - cross(Aabs, need[..., :3])
    f = _free_force(leg.joints[0], leg.axis, Rb, U, M_A, rel["r"]) - _dot(w2[..., :3], U)[..., None] * U
    Pabs = Ob + Pw
    return need, np.concatenate([f, cross(Pabs, f)], -1)
