"""Generate the stored start system of the 6-UPS forward kinematics homotopy.

Writes src/shrm/modules/hexapod/_data/fk_start.py (exact doubles as hex strings): a random complex platform P0 (6, 7) (rows
(a_j, b_j, r_j^2), the layout of shrm.modules.hexapod.fk._kernels), the random complex affine
patch c (8,) and the 40 solutions X0 (40, 8) of the Study-parameter system S1-S3 (README.md)
at P0.  Method: monodromy.  A random x0 with e.g = 0 and random complex joints a_j, b_j fix
r_j^2 = u_j.u_j / e.e, so x0 solves the system at P0; loops P0 -> P1 -> P2 -> P0 through
random complex parameter points permute the solutions; every new end point is added, until 40
(the generic count, Raghavan 1993; Ronga & Vust 1995) are found.  Then every solution is
checked: residual, Jacobian condition, pairwise distinct.

Run: PYTHONPATH=src python derivation/hexapod/make_start_system.py [--seed 2026]
"""
import argparse
import pathlib

import numpy as np

from shrm.modules.hexapod.fk import _kernels as K

OUT = pathlib.Path(__file__).resolve().parents[2] / "src" / "shrm" / "modules" / "hexapod" / "_data" / "fk_start.py"

HEADER = '''"""The stored start system of the 6-UPS forward kinematics homotopy (generated: do not edit).

Written by derivation/hexapod/make_start_system.py (seed {seed}); read by
shrm.modules.hexapod.fk.solve.start_system.  Exact doubles as float.hex strings, real and
imaginary parts interleaved, row-major: P0 (6, 7) (rows (a_j, b_j, r_j^2) of a random complex
platform), C (8,) (the affine patch c.x = 1), X0 (40, 8) (its 40 solutions x = (e, g)).
"""
SEED = {seed}
'''


def _hex_block(name, a):
    flat = np.stack([a.real.ravel(), a.imag.ravel()], axis=1).ravel()
    items = ",\n    ".join(", ".join(repr(float(v).hex()) for v in flat[i:i + 4]) for i in range(0, len(flat), 4))
    return f"SHAPE_{name} = {a.shape!r}\n{name} = (\n    {items},\n)\n"


def write(P0, c, X0, seed):
    text = HEADER.format(seed=seed) + "".join(_hex_block(n, a) for n, a in (("P0", P0), ("C", c), ("X0", X0)))
    OUT.write_text(text)


def cnormal(rng, *shape):
    return (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)) / np.sqrt(2)


def legs_residual(x, P, c):
    wk = K.workspace()
    K.evaluate(x, P, P, c, wk[K.W_H], wk[K.W_J], wk[K.W_HT], wk[K.W_U], wk[K.W_W])
    return np.abs(wk[K.W_H]).max()


def seed_solution(rng):
    """A random complex platform and one solution of it on a random patch."""
    e, g = cnormal(rng, 4), cnormal(rng, 4)
    g -= (e @ g) / (e @ e) * e                       # Study: e.g = 0
    P = np.zeros((6, K.P_COLS), np.complex128)
    P[:, K.P_A:K.P_A + 3] = cnormal(rng, 6, 3)
    P[:, K.P_B:K.P_B + 3] = cnormal(rng, 6, 3)
    x = np.concatenate([e, g])
    u = np.zeros(4, np.complex128)
    for j in range(6):
        K.apply_n(x, P, j, u)
        u -= 2 * g
        P[j, K.P_R2] = (u @ u) / (e @ e)
    c = cnormal(rng, 8)
    return P, c, x / (c @ x)


def transport(X, Pa, Pb, c):
    n = X.shape[0]
    Y, tend, steps, rc = np.zeros_like(X), np.zeros(n), np.zeros(n, np.int64), np.zeros(n)
    K.track_all(X, Pa, Pb, c, 1.0 + 0.0j, Y, tend, steps, rc, K.workspace())
    return Y[tend >= 1.0]


def add_new(S, Y, tol=1e-8):
    for y in Y:
        if min(np.abs(s - y).max() / max(np.abs(y).max(), 1.0) for s in S) > tol:
            S.append(y)


def main(seed):
    rng = np.random.default_rng(seed)
    P0, c, x0 = seed_solution(rng)
    S = [x0]
    for loop in range(200):
        P1, P2 = P0 + cnormal(rng, *P0.shape), P0 + cnormal(rng, *P0.shape)
        Y = transport(transport(transport(np.array(S), P0, P1, c), P1, P2, c), P2, P0, c)
        add_new(S, Y)
        print(f"loop {loop}: {len(S)} solutions")
        if len(S) >= 40:
            break
    X0 = np.array(S)
    res = max(legs_residual(x, P0, c) for x in X0)
    rc = np.zeros(len(X0))
    for i, x in enumerate(X0):
        rc[i] = K.end_rcond(x.copy(), P0, c, K.workspace())
    d = min(np.abs(X0[i] - X0[k]).max() for i in range(len(X0)) for k in range(i))
    print(f"{len(X0)} solutions; max residual {res:.1e}; min rcond {rc.min():.1e}; min distance {d:.2e}")
    assert len(X0) == 40
    write(P0, c, X0, seed)
    print("wrote", OUT)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=2026)
    main(ap.parse_args().seed)
