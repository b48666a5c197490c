"""One leg of a module for the compiled inverse dynamics (:mod:`._kernels`): :mod:`.legs`'s
equations, computed in the module's base frame m_i0 about O_i (the caller turns the base
motion and gravity into m_i0 and the summed wrenches back to m_10)."""
import math

from numba import njit

from ._kernel_vec import FASTMATH, add, cross, dot, mul, rot, sub

#: the base joints' codes in the legs' kind array
JOINT_CODES = {"U": 0, "R": 1, "S": 2, "P": 3}
#: a leg's inertia columns
LEG_FIELDS = ("cylinder_mass", "cylinder_center", "cylinder_It", "cylinder_Ia",
              "piston_mass", "piston_center", "piston_It", "piston_Ia")
_U, _R, _S, _P = 0, 1, 2, 3
_CM, _CH, _CT, _CA, _PM, _PH, _PT, _PA = range(8)


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _spin(kind, t, u, ud, udd):
    """The leg's spin s and its rate s' about its axis (:func:`.legs._spin`): c g / (1 - c^2)
    for a U base joint (first axis t, m_i0), else 0."""
    if kind != _U:
        return 0.0, 0.0
    c, cd = dot(t, u), dot(t, ud)
    g, gd = dot(t, cross(u, ud)), dot(t, cross(u, udd))
    q = 1.0 / (1.0 - c * c)
    return c * g * q, (cd * g + c * gd) * q + 2.0 * c * c * cd * g * (q * q)


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _relative(A, p, Rr, orr, tw, ac):
    """The leg's motion relative to m_i0 (:func:`.legs.leg_relative`): P, v_P, a_P, r, u, u', u''
    for the module transform (Rr, orr) (m_i1 -> m_i0), twist tw and acceleration ac (6,)."""
    v, w = (tw[0], tw[1], tw[2]), (tw[3], tw[4], tw[5])
    a, al = (ac[0], ac[1], ac[2]), (ac[3], ac[4], ac[5])
    d = rot(Rr, p)
    P = add(orr, d)
    wd = cross(w, d)
    vP = add(v, wd)
    aP = add(add(a, cross(al, d)), cross(w, wd))
    s = sub(P, A)
    r = math.sqrt(dot(s, s))
    ir = 1.0 / r
    u = mul(ir, s)
    rd = dot(u, vP)
    ud = mul(ir, sub(vP, mul(rd, u)))
    rdd = dot(u, aP) + r * dot(ud, ud)
    udd = mul(ir, sub(sub(aP, mul(rdd, u)), mul(2.0 * rd, ud)))
    return P, vP, aP, r, u, ud, udd


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _free_force(kind, t, U, M, r):
    """The platform joint's force normal to the leg that the base joint's free axes fix
    (:func:`.legs._free_force`; t the joint's axis, M the leg's need about A)."""
    if kind == _S:
        return mul(1.0 / r, cross(U, M))
    if kind == _P:
        return (0.0, 0.0, 0.0)
    if kind == _R:
        return mul(-dot(t, M) / r, cross(t, U))
    tu = cross(t, U)
    nn = math.sqrt(dot(tu, tu))
    b2 = mul(1.0 / nn, tu)
    return sub(mul(-dot(t, M) / (r * nn), b2), mul(dot(b2, M) / r, cross(b2, U)))


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _point_acc(base, x, w, q):
    """Absolute acceleration (m_i0 components) of a point at x from O_i moving relative to m_i0
    with velocity w and acceleration q, base = (omega, alpha, acceleration of O_i) (m_i0)
    (:meth:`.kinematics.ArmMotion.point`)."""
    wb, ab, accb = base
    return add(add(add(accb, cross(ab, x)), cross(wb, cross(wb, x))), add(mul(2.0, cross(wb, w)), q))


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def leg(kind, A, p, t, li, Rr, orr, tw, ac, base, g):
    """One leg (:func:`.legs.leg_forces`) about O_i in m_i0: its bodies' needed wrenches
    (gravity F, M; inertia F, M) and its platform joint's known force f and moment P x f
    (gravity; inertia), for the base point A, platform point p (m_i1), axis t, inertia li
    (LEG_FIELDS), the module's motion and base = (omega, alpha, acceleration of O_i), g (m_i0)."""
    P, vP, aP, r, u, ud, udd = _relative(A, p, Rr, orr, tw, ac)
    s, sd = _spin(kind, t, u, ud, udd)
    wb, ab = base[0], base[1]
    wL = add(cross(u, ud), mul(s, u))
    omega = add(wb, wL)
    alpha = add(add(add(ab, cross(u, udd)), add(mul(sd, u), mul(s, ud))), cross(wb, wL))
    h1, h2, m1, m2 = li[_CH], li[_PH], li[_CM], li[_PM]
    x1, x2 = add(A, mul(h1, u)), sub(P, mul(h2, u))
    a1 = _point_acc(base, x1, mul(h1, ud), mul(h1, udd))
    a2 = _point_acc(base, x2, sub(vP, mul(h2, ud)), sub(aP, mul(h2, udd)))
    # I x = It x + (Ia - It)(U . x) U; omega x I omega = (Ia - It)(U . omega)(omega x U)
    It, dI = li[_CT] + li[_PT], (li[_CA] - li[_CT]) + (li[_PA] - li[_PT])
    rotM = add(mul(It, alpha), mul(dI, add(mul(dot(u, alpha), u), mul(dot(u, omega), cross(omega, u)))))
    G1, G2 = mul(-m1, g), mul(-m2, g)
    I1, I2 = mul(m1, a1), mul(m2, a2)
    Fg, Fi = add(G1, G2), add(I1, I2)
    Mg = add(cross(x1, G1), cross(x2, G2))
    Mi = add(rotM, add(cross(x1, I1), cross(x2, I2)))
    fg = sub(_free_force(kind, t, u, sub(Mg, cross(A, Fg)), r), mul(dot(G2, u), u))
    fi = sub(_free_force(kind, t, u, sub(Mi, cross(A, Fi)), r), mul(dot(I2, u), u))
    return Fg, Mg, Fi, Mi, fg, cross(P, fg), fi, cross(P, fi)
