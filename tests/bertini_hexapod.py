"""The 6-UPS forward kinematics solved by Bertini 2 (PyPI ``bertini2``, module ``bertini``), as an
independent reference: Study parameters (e, g) with e.e = 1, Study's quadric e.g = 0 and the six
legs |e b_j - a_j e - 2 g|^2 = r_j^2, written here from the quaternion product (no shrm code);
a total-degree homotopy (256 paths; every pose appears twice, as +-(e, g))."""
import numpy as np


def _qmul(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return [pw * qw - px * qx - py * qy - pz * qz, pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx, pw * qz + px * qy - py * qx + pz * qw]


def system(base, platform, legs):
    import bertini as pb
    C = lambda v: pb.coefficient(repr(float(v)))  # noqa: E731 (exact decimal of the double)
    e, g = pb.variables("e", 4), pb.variables("g", 4)
    s = pb.System()
    s.add_variable_group(list(e) + list(g))
    s.add_function(sum(e[k] * e[k] for k in range(4)) - 1)
    s.add_function(sum(e[k] * g[k] for k in range(4)))
    for j in range(6):
        a, b = [0] + [C(v) for v in base[j]], [0] + [C(v) for v in platform[j]]
        eb, ae = _qmul(e, b), _qmul(a, e)
        u = [eb[k] - ae[k] - 2 * g[k] for k in range(4)]
        s.add_function(sum(u[k] * u[k] for k in range(4)) - C(legs[j] ** 2))
    return s


def solve(base, platform, legs, seed=1, directory=None, real_tol=1e-8, same_tol=1e-6):
    """(number of distinct finite poses, number of real ones) found by Bertini 2 (double precision)."""
    import bertini as pb
    res = pb.solve(system(base, platform, legs), seed=seed, mptype="double", show_progress=False,
                   directory=None if directory is None else str(directory))
    X = np.array([[complex(v) for v in sol] for sol in res.solutions])
    X *= np.where(X[:, 0].real < 0, -1, 1)[:, None]
    keep = []
    for i, x in enumerate(X):
        if all(np.abs(x - X[j]).max() > same_tol for j in keep):
            keep.append(i)
    X = X[keep]
    return len(X), int((np.abs(X.imag).max(1) < real_tol * np.maximum(np.abs(X).max(1), 1)).sum())
