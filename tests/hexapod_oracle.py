"""An independent oracle for the 6-UPS forward kinematics: Bertini 2 (PyPI ``bertini2``).

It builds its own polynomial system from strings (no shrm code): the Study parameters
x = e (rotation quaternion, scalar first), y = g = p e / 2 of a pose x_i0 = R x_i1 + p, the six
leg equations divided by |e|^2, the Study quadric e.g = 0 and the chart ORACLE_CHART . e = 1.
Bertini tracks the total-degree homotopy (256 paths) and keeps the finite endpoints.  The
endpoints are returned as poses (quaternion (k, 4), translation (k, 3), complex), the format of
:func:`shrm.modules.hexapod.certify.certify_solutions`.

``python tests/hexapod_oracle.py`` regenerates tests/data/hexapod_certify_cases.npz (about 15 s
a platform on a loaded two-core machine; ``--nearfold`` adds the near-fold case only); the tests read that file and rerun Bertini on one
platform only (marked slow).
"""
import pathlib
import sys

import numpy as np
from shrm.modules.hexapod.designs import DIETMAIER_BASE, DIETMAIER_LEGS, DIETMAIER_PLATFORM

CASES = pathlib.Path(__file__).parent / "data" / "hexapod_certify_cases.npz"
#: the oracle's chart (a linear form in e); any generic real vector
ORACLE_CHART = (0.9, 0.3, -0.2, 0.4)



def _qmul(p, q):
    """The quaternion product p q of two 4-lists of expression strings."""
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return [f"(({w1})*({w2})-({x1})*({x2})-({y1})*({y2})-({z1})*({z2}))",
            f"(({w1})*({x2})+({x1})*({w2})+({y1})*({z2})-({z1})*({y2}))",
            f"(({w1})*({y2})-({x1})*({z2})+({y1})*({w2})+({z1})*({x2}))",
            f"(({w1})*({z2})+({x1})*({y2})-({y1})*({x2})+({z1})*({w2}))"]


def bertini_source(base, platform, legs):
    """The Bertini input text of the system (variables x0..x3 = e, y0..y3 = g)."""
    e, g = [f"x{i}" for i in range(4)], [f"y{i}" for i in range(4)]
    lines = []
    for j in range(6):
        a = ["0"] + [repr(float(t)) for t in base[j]]
        b = ["0"] + [repr(float(t)) for t in platform[j]]
        kap = repr(float(base[j] @ base[j] + platform[j] @ platform[j] - legs[j] ** 2))
        u, v = _qmul(e, b), _qmul(a, e)
        f = (f"({kap})*(x0^2+x1^2+x2^2+x3^2) + 4*(y0^2+y1^2+y2^2+y3^2) - 2*("
             + "+".join(f"{u[i]}*{v[i]}" for i in range(4)) + ") + 4*("
             + "+".join(f"y{i}*({u[i]}-{v[i]})" for i in range(4)) + ")")
        lines.append(f"f{j} = {f};")
    lines.append("f6 = x0*y0+x1*y1+x2*y2+x3*y3;")
    lines.append("f7 = " + "+".join(f"({c})*x{i}" for i, c in enumerate(ORACLE_CHART)) + " - 1;")
    return ("variable_group " + ",".join(e + g) + ";\nfunction " + ",".join(f"f{i}" for i in range(8))
            + ";\n" + "\n".join(lines))


def study_to_pose(X):
    """(quaternions (k, 4), translations (k, 3)) of Study points X (k, 8): q = e / sqrt(e.e),
    p = 2 g conj(e) / (e.e) (its scalar part is e.g = 0)."""
    e, g = X[:, :4], X[:, 4:]
    n = np.sum(e * e, 1)
    ec = e * np.array([1, -1, -1, -1])
    w1, x1, y1, z1 = g.T
    w2, x2, y2, z2 = ec.T
    p = np.stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                  w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], 1)
    return e / np.sqrt(n)[:, None], 2 * p / n[:, None]


def bertini_solve(base, platform, legs, *, seed=1, directory="/tmp/shrm-hexapod-oracle"):
    """The oracle's finite solutions as poses (q (k, 4), p (k, 3)) complex."""
    import bertini
    system = bertini.parse.system(bertini_source(np.asarray(base, float), np.asarray(platform, float),
                                                 np.asarray(legs, float)))
    res = bertini.solve(system, seed=seed, directory=directory, show_progress=False)
    X = np.array([np.asarray(s, complex) for s in res]).reshape(-1, 8)
    return study_to_pose(X)


def random_platform(rng):
    """A random general platform: base, platform (6, 3) m in a 1 m cube, legs (6,) m of a random
    real pose (so at least one real solution)."""
    base, platform = rng.uniform(-1, 1, (6, 3)), rng.uniform(-1, 1, (6, 3))
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    p = rng.uniform(-0.5, 0.5, 3) + [0, 0, 1.5]
    return base, platform, legs_of(base, platform, q, p)


def legs_of(base, platform, q, p):
    """Leg lengths (6,) m of the pose (q, p): |R b_j + p - a_j| (independent code)."""
    w, x, y, z = q
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    return np.linalg.norm(platform @ R.T + p - base, axis=1)


def planar_platform(rng):
    """Base and platform joints in the planes z = 0 of their frames (generic hexagons)."""
    base, platform, _ = random_platform(rng)
    base[:, 2] = platform[:, 2] = 0
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return base, platform, legs_of(base, platform, q, np.array([0.1, -0.2, 1.2]))


def semi_regular_platform():
    """Semi-regular hexagons (joints at 120 deg +/- 10 deg on circles of 1 m and 0.5 m, the
    platform's pairs rotated by 60 deg), legs of a pose 1 m above, tilted 10 deg about x."""
    ang_a = np.radians([s * 120 + d for s in range(3) for d in (-10, 10)])
    ang_b = np.radians([s * 120 + 60 + d for s in range(3) for d in (-50, 50)])
    base = np.stack([np.cos(ang_a), np.sin(ang_a), 0 * ang_a], 1)
    platform = 0.5 * np.stack([np.cos(ang_b), np.sin(ang_b), 0 * ang_b], 1)
    h = np.radians(5)
    return base, platform, legs_of(base, platform, np.array([np.cos(h), np.sin(h), 0, 0]), np.array([0, 0, 1.0]))


#: m.  Leg 1 of the case random2 at which two of its real poses merge (a fold): found by
#: continuation in r_1 from random2's legs (Newton on the tracked poses, the step halved until
#: below 1e-14 m); the case "nearfold" takes r_1 = NEAR_FOLD_LEG - 1e-8 m (two real poses 1e-4 apart)
NEAR_FOLD_LEG = 1.8456362312558903


def near_fold_platform(cases):
    """random2 with leg 1 at 1e-8 m from the fold NEAR_FOLD_LEG."""
    a, b, r = (cases["random2"][i] for i in range(3))
    r = r.copy()
    r[0] = NEAR_FOLD_LEG - 1e-8
    return a, b, r


def add_cases(named):
    """Solve and add the cases {name: (base, platform, legs)} to the stored file."""
    data = dict(np.load(CASES))
    for name, (a, b, r) in named.items():
        q, p = bertini_solve(a, b, r)
        data.update({f"{name}/base": a, f"{name}/platform": b, f"{name}/legs": r, f"{name}/q": q, f"{name}/p": p})
        print(name, len(q), flush=True)
    np.savez_compressed(CASES, **data)


def generate(n_random=12, seed=2026):
    """The stored cases: Dietmaier's, n_random random general ones, a planar one, a semi-regular one."""
    rng = np.random.default_rng(seed)
    cases = [("dietmaier", DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS)]
    cases += [(f"random{i}", *random_platform(rng)) for i in range(n_random)]
    cases += [("planar", *planar_platform(rng)), ("semiregular", *semi_regular_platform())]
    out = {}
    for name, a, b, r in cases:
        q, p = bertini_solve(a, b, r)
        out.update({f"{name}/base": a, f"{name}/platform": b, f"{name}/legs": r, f"{name}/q": q, f"{name}/p": p})
        print(name, len(q), flush=True)
    np.savez_compressed(CASES, **out)
    add_cases({"nearfold": near_fold_platform(load_cases())})


def load_cases():
    """{name: (base, platform, legs, q, p)} of the stored cases."""
    data = np.load(CASES)
    names = sorted({k.split("/")[0] for k in data.files})
    return {n: tuple(data[f"{n}/{f}"] for f in ("base", "platform", "legs", "q", "p")) for n in names}


if __name__ == "__main__":
    if sys.argv[1:] == ["--nearfold"]:
        add_cases({"nearfold": near_fold_platform(load_cases())})
    else:
        generate(*(int(a) for a in sys.argv[1:]))
