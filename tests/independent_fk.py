"""An independent forward-kinematics solver for the tests: a dense sweep in beta.

It shares no code with shrm's resultant route.  For each beta on a grid, Eq. (7b) is a
quadratic in Z (two branches), the sum of the leg equations gives cos(lambda), and
sin(lambda) = +/- sqrt(1 - cos^2) (two branches); the remaining equation (7a) becomes a
scalar function g(beta) on four branches whose sign changes (and near-zero local minima,
and branch junctions) seed a Newton iteration on the raw leg equations, with a
finite-difference Jacobian of distances between joint centres built by hand.
"""
import numpy as np

from shrm.modules.ups_ps_rps.conventions import base_points, platform_points, platform_rotation


def legs_by_points(L, l, pose):
    """Leg lengths from hand-built joint centres; pose (..., 3)."""
    pose = np.asarray(pose, float)
    R = platform_rotation(pose[..., 1], pose[..., 2])
    B = np.einsum("...ab,jb->...ja", R, platform_points(l)) + np.stack(
        [0 * pose[..., 0], 0 * pose[..., 0], pose[..., 0]], -1)[..., None, :]
    return np.linalg.norm(B - base_points(L), axis=-1)


def newton_fd(L, l, legs, x, iters=40, h=1e-7):
    """Newton with a central-difference Jacobian on many seeds at once; x (k, 3)."""
    x = np.array(x, float).reshape(-1, 3)
    for _ in range(iters):
        f = legs_by_points(L, l, x) - legs
        J = np.empty(x.shape[:1] + (3, 3))
        for k in range(3):
            d = np.zeros(3)
            d[k] = h
            J[:, :, k] = (legs_by_points(L, l, x + d) - legs_by_points(L, l, x - d)) / (2 * h)
        dx = np.einsum("kij,kj->ki", np.linalg.pinv(J, rcond=1e-13), f)
        step = np.maximum(np.maximum(np.abs(dx[:, 0]) / (0.5 * L), np.abs(dx[:, 1:]).max(-1) / 0.5), 1.0)
        x = x - dx / step[:, None]
        if np.abs(dx).max() < 1e-15:
            break
    x[:, 1:] = np.pi - np.mod(np.pi - x[:, 1:], 2 * np.pi)
    return x, np.abs(legs_by_points(L, l, x) - legs).max(-1)


def branches(L, l, legs, beta):
    """g on the 4 branches, shape (4, nb), with Z, lambda; NaN where a branch does not exist."""
    r1s, r2s, r3s = np.asarray(legs) ** 2
    cb, sb = np.cos(beta), np.sin(beta)
    disc = (l * sb) ** 2 - (L * L + l * l - 2 * L * l * cb - r2s)
    sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
    out = []
    for zs in (+1, -1):
        Z = -l * sb + zs * sq
        cl = (3 * (Z * Z + L * L + l * l) - (r1s + r2s + r3s)) / (3 * L * l) - cb
        sl0 = np.sqrt(np.where(np.abs(cl) <= 1, 1 - cl * cl, np.nan))
        for ss in (+1, -1):
            sl = ss * sl0
            g = np.sqrt(3) * l * sl * (2 * Z * cb - L * sb) - (r3s - r1s)
            out.append((g, Z, np.arctan2(sl, cl)))
    return out


def sweep_modes(L, l, legs, n_beta=20001, tol=1e-10, dedupe=1e-7):
    beta = np.linspace(-np.pi, np.pi, n_beta)
    seeds = []
    br = branches(L, l, legs, beta)
    for g, Z, lam in br:
        ok = np.isfinite(g)
        s = np.sign(g)
        idx = np.flatnonzero(ok[:-1] & ok[1:] & (s[:-1] * s[1:] <= 0))
        for i in idx:
            t = g[i] / (g[i] - g[i + 1]) if g[i] != g[i + 1] else 0.5
            seeds.append((Z[i] + t * (Z[i + 1] - Z[i]), beta[i] + t * (beta[i + 1] - beta[i]), lam[i]))
        # near-zero local minima of |g| (tangential roots) and branch ends (junctions)
        a = np.abs(g)
        inner = np.flatnonzero(ok[1:-1] & ok[:-2] & ok[2:] & (a[1:-1] <= a[:-2]) & (a[1:-1] <= a[2:]))
        scale = np.nanmax(a) if np.any(ok) else 1.0
        for i in inner + 1:
            if a[i] < 1e-3 * scale:
                seeds.append((Z[i], beta[i], lam[i]))
        ends = np.flatnonzero(ok[:-1] != ok[1:])
        for i in ends:
            j = i if ok[i] else i + 1
            seeds.append((Z[j], beta[j], lam[j]))
    modes = []
    if not seeds:
        return np.zeros((0, 3))
    xs, rs = newton_fd(L, l, np.asarray(legs, float), np.array(seeds))
    for x, res in zip(xs, rs):
        if res <= tol and not any(
            max(abs(x[0] - m[0]) / L, *np.abs(np.pi - np.mod(np.pi - (x[1:] - m[1:]), 2 * np.pi))) < dedupe
            for m in modes
        ):
            modes.append(x)
    return np.array(sorted(modes, key=lambda m: m[0])).reshape(-1, 3)
