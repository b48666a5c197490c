"""The reference engine: the textbook Krawczyk test in python-flint acb balls (slow; used by the
tests to check the midpoint-radius engine, and by ``engine="flint"``).

Written apart from :mod:`.evaluate` (its own quaternion formulas): F and J from the exact float
data as balls, Y the inverse of the ball midpoints of J(m), and

    K(X) = m - Y F(m) + (I - Y J(X)) (X - m)

for the box X = m + [-rho, rho] + i [-rho, rho] in each coordinate; K(X) inside the interior of
X proves exactly one solution in X (Krawczyk 1969, Rump's complex version), N = e.e != 0 on X is
checked on N(X).  rho is the same first guess as the fast engine's; at FLINT_PREC bits.  The
square box lies in the disc of radius sqrt(2) rho: that radius (rounded up) is reported, so
that disjointness and reality are decided on discs as for the fast engine (a disc that misses
the reals or another disc: so does the square inside it).
"""
import numpy as np

from ._flint import flint_module
from .krawczyk import bounds, radius

#: bits of the reference engine's balls (the squares of the double data need 106: exact here)
FLINT_PREC = 128


def _qmul(p, q):
    """Quaternion product of two 4-lists of balls (scalar first)."""
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return [w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2]


def _dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3]


def system(fl, sy, x):
    """(F (8 acb), J (8 x 8 acb)) at the 8 balls x, the data of ``sy`` taken exactly."""
    e, g = x[:4], x[4:]
    zero, one = fl.acb(0), fl.acb(1)
    units = [[one if i == l else zero for i in range(4)] for l in range(4)]
    F, J = [], []
    for j in range(6):
        a = [zero] + [fl.acb(float(t)) for t in sy.base[j]]
        b = [zero] + [fl.acb(float(t)) for t in sy.platform[j]]
        kap = _dot(a, a) + _dot(b, b) - fl.acb(float(sy.legs[j])) ** 2
        u, v = _qmul(e, b), _qmul(a, e)
        w = [u[i] - v[i] for i in range(4)]
        F.append(kap * _dot(e, e) + 4 * _dot(g, g) - 2 * _dot(u, v) + 4 * _dot(g, w))
        row = []
        for l in range(4):
            du, dv = _qmul(units[l], b), _qmul(a, units[l])
            row.append(2 * kap * e[l] - 2 * (_dot(du, v) + _dot(u, dv)) + 4 * (_dot(g, du) - _dot(g, dv)))
        J.append(row + [8 * g[l] + 4 * w[l] for l in range(4)])
    F.append(_dot(e, g))
    J.append(list(g) + list(e))
    c = [fl.acb(float(t)) for t in sy.chart]
    F.append(_dot(c, e) - 1)
    J.append(c + [zero] * 4)
    return F, J


def krawczyk_box(fl, sy, m, rho):
    """Whether the box about m (8 complex) of half-width rho holds exactly one solution with N != 0."""
    X = [fl.acb(fl.arb(z.real, rho), fl.arb(z.imag, rho)) for z in m]
    M = [fl.acb(complex(z)) for z in m]
    Fm, Jm = system(fl, sy, M)
    _, JX = system(fl, sy, X)
    try:
        Y = fl.acb_mat([[z.mid() for z in row] for row in Jm]).inv()
    except (ZeroDivisionError, ValueError):
        return False
    Y = fl.acb_mat([[Y[i, k].mid() for k in range(8)] for i in range(8)])
    eye = fl.acb_mat([[1 if i == k else 0 for k in range(8)] for i in range(8)])
    D = fl.acb_mat([[X[i] - M[i]] for i in range(8)])
    K = fl.acb_mat([[M[i]] for i in range(8)]) - Y * fl.acb_mat([[f] for f in Fm]) + (eye - Y * fl.acb_mat(JX)) * D
    inside = all(X[i].real.contains_interior(K[i, 0].real) and X[i].imag.contains_interior(K[i, 0].imag)
                 for i in range(8))
    return inside and not _dot(X[:4], X[:4]).contains(0)


def certify_flint(sy, m):
    """(ok (k,), rho (k,), (a, c, h)) as :func:`.krawczyk.certify`, the test done by
    :func:`krawczyk_box` at FLINT_PREC bits (a, c, h: the fast engine's, for re-tests)."""
    fl = flint_module()
    a, c, h = bounds(sy, m)
    rho = radius(a, c, h)
    ok = np.zeros(len(m), bool)
    with fl.ctx.workprec(FLINT_PREC):
        for i in range(len(m)):
            ok[i] = bool(np.isfinite(rho[i])) and krawczyk_box(fl, sy, m[i], float(rho[i]))
    disc = np.nextafter(rho * np.sqrt(2), np.inf) * (1 + 2 * np.finfo(float).eps)
    return ok, np.where(ok, disc, np.nan), (a, c, h)
