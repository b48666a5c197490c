"""A Krawczyk test for the three side equations E_jk(theta) = 0 (derivation/rps3.md) in ball
arithmetic: a box of leg angles (theta_1, theta_2, theta_3) holding exactly one solution."""
from .exact import flint_module

PAIRS = ((0, 1), (1, 2), (2, 0))


def sides(fl, L, l, r, th):
    """(E_12, E_23, E_31) and their Jacobian d E / d theta (3 x 3 lists) at angles th (arb or
    floats as arb) for exact data L, l, r (fmpq)."""
    c = [fl.arb.cos(t) for t in th]
    s = [fl.arb.sin(t) for t in th]
    E, J = [], []
    for j, k in PAIRS:
        K = 3 * L * L + r[j] * r[j] + r[k] * r[k] - 3 * l * l
        E.append(K + 3 * L * r[j] * c[j] + 3 * L * r[k] * c[k] + r[j] * r[k] * c[j] * c[k] - 2 * r[j] * r[k] * s[j] * s[k])
        row = [fl.arb(0)] * 3
        row[j] = -3 * L * r[j] * s[j] - r[j] * r[k] * s[j] * c[k] - 2 * r[j] * r[k] * c[j] * s[k]
        row[k] = -3 * L * r[k] * s[k] - r[j] * r[k] * c[j] * s[k] - 2 * r[j] * r[k] * s[j] * c[k]
        J.append(row)
    return E, J


def newton(L, l, r, th, steps):
    """``steps`` Newton steps on the sides from angles th (arb midpoints), at the current precision."""
    fl = flint_module()
    x = [fl.arb(t.mid()) for t in th]
    for _ in range(steps):
        E, J = sides(fl, L, l, r, x)
        try:
            d = fl.arb_mat([[a.mid() for a in row] for row in J]).solve(fl.arb_mat([[e.mid()] for e in E]))
        except (ZeroDivisionError, ValueError):
            return x
        x = [fl.arb((x[i] - d[i, 0]).mid()) for i in range(3)]
    return x


def krawczyk(L, l, r, mid, radius):
    """The box mid +/- radius (arb) when the Krawczyk operator maps it into its interior (one
    solution in it, proven), else None."""
    fl = flint_module()
    X = [fl.arb(m.mid(), radius) for m in mid]
    Em, _ = sides(fl, L, l, r, [fl.arb(m.mid()) for m in mid])
    _, JX = sides(fl, L, l, r, X)
    _, Jm = sides(fl, L, l, r, [fl.arb(m.mid()) for m in mid])
    try:
        Y = fl.arb_mat([[a.mid() for a in row] for row in Jm]).inv()
        Y = fl.arb_mat([[Y[i, k].mid() for k in range(3)] for i in range(3)])
    except (ZeroDivisionError, ValueError):
        return None
    M = fl.arb_mat([[1 if i == k else 0 for k in range(3)] for i in range(3)]) - Y * fl.arb_mat(JX)
    D = fl.arb_mat([[X[i] - fl.arb(mid[i].mid())] for i in range(3)])
    K = fl.arb_mat([[fl.arb(mid[i].mid())] for i in range(3)]) - Y * fl.arb_mat([[e] for e in Em]) + M * D
    if all(X[i].contains_interior(K[i, 0]) for i in range(3)):
        return [K[i, 0] for i in range(3)]
    return None
