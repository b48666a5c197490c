"""Module generators for the oracle tests (imports nothing from shrm).

Geometry, frames and units as in :mod:`oracle.exact_fk` (metres, radians; pose (Z, beta,
lambda) of the platform frame in the base frame, R = Rx(beta) Ry(lambda)).  Leg lengths are
computed here from the joint positions, in float64.

Every generator returns float64 numpy arrays; each float is an exact rational, which is what
the oracle certifies.  L and l are rounded to the grid 2^-30 m (small integers for the exact
arithmetic); so are the legs of :func:`random_modules`, :func:`equal_outer_legs` and
:func:`equal_radii` (the generating pose is then a mode of the rounded module only to about
1e-9).  The legs of :func:`near_singular_modules` are *not* rounded by default: near a
singularity (a fold of the leg map) a leg perturbation eps moves the mode and its sigma_min by
about sqrt(eps), so 2^-30 rounding (eps ~ 5e-10) would wipe out every target below ~1e-5;
float64 legs (eps ~ 1e-16) keep targets down to ~1e-8 at the realised mode (see
``leg_grid``).  The sigma_min returned is that of the *generating pose*.
"""
import math

import numpy as np

from .exact_fk import legs_from_pose

__all__ = ["GRID", "on_grid", "legs_sq_and_jacobian", "sigma_min", "random_modules",
           "equal_outer_legs", "equal_radii", "near_singular_modules"]

GRID = 2.0 ** -30
_H3 = math.sqrt(3.0) / 2


def on_grid(x, grid=GRID):
    """x rounded to the nearest multiple of grid (float64, exact)."""
    return np.round(np.asarray(x, float) / grid) * grid


def legs_sq_and_jacobian(L, l, pose):
    """(r^2 (3,), d r^2 / d(Z, beta, lambda) (3, 3)) at one pose, float64, from the joint
    positions: p_j = o + R B_j - A_j, r_j^2 = |p_j|^2, d r_j^2 = 2 p_j . d p_j."""
    Z, b, lam = pose
    c, s, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
    r2 = np.empty(3)
    J = np.empty((3, 3))
    for j, ((ax, ay), (bx, by)) in enumerate(zip(((_H3 * L, -L / 2), (0.0, L), (-_H3 * L, -L / 2)),
                                                 ((_H3 * l, -l / 2), (0.0, l), (-_H3 * l, -l / 2)))):
        p = np.array([bx * cl - ax, by * c + bx * sl * s - ay, Z + by * s - bx * sl * c])
        dZ = np.array([0.0, 0.0, 1.0])
        db = np.array([0.0, -by * s + bx * sl * c, by * c + bx * sl * s])
        dl = np.array([-bx * sl, bx * cl * s, -bx * cl * c])
        r2[j] = p @ p
        J[j] = 2 * np.array([p @ dZ, p @ db, p @ dl])
    return r2, J


def _scaled_jacobian(L, l, pose):
    r2, J = legs_sq_and_jacobian(L, l, pose)
    Jr = J / (2 * np.sqrt(r2))[:, None]           # d r_j / d(Z, beta, lambda)
    return Jr * np.array([1.0, 1.0 / L, 1.0 / L])  # dimensionless


def sigma_min(L, l, pose):
    """Smallest singular value of d r / d(Z, beta, lambda) with columns scaled (1, 1/L, 1/L)
    (dimensionless; r in m, Z in m, angles in rad)."""
    return float(np.linalg.svd(_scaled_jacobian(L, l, pose), compute_uv=False)[-1])


def _det(L, l, pose):
    return float(np.linalg.det(_scaled_jacobian(L, l, pose)))


def _random_geometry(rng):
    L = float(on_grid(rng.uniform(0.3, 2.0)))
    l = float(on_grid(L * rng.uniform(0.2, 1.2)))
    return L, l


def _random_pose(rng, L):
    d = math.radians(80.0)
    return np.array([L * rng.uniform(0.3, 2.0), rng.uniform(-d, d), rng.uniform(-d, d)])


def random_modules(n, seed):
    """n random modules: L ~ U(0.3, 2) m, l = L U(0.2, 1.2), pose Z = L U(0.3, 2), beta, lambda
    ~ U(-80, 80) deg.  Returns (L (n,), l (n,), legs (n, 3), poses (n, 3)); L, l, legs on the
    2^-30 grid."""
    rng = np.random.default_rng(seed)
    Ls, ls, legs, poses = [], [], [], []
    for _ in range(n):
        L, l = _random_geometry(rng)
        pose = _random_pose(rng, L)
        Ls.append(L), ls.append(l), poses.append(pose)
        legs.append(on_grid(legs_from_pose(L, l, *pose)))
    return np.array(Ls), np.array(ls), np.array(legs), np.array(poses)


def equal_outer_legs(n, seed):
    """n modules with r1 = r3 exactly (as floats).  The pose is drawn as in
    :func:`random_modules`, then made symmetric: half with lambda = 0 (sin lambda = 0), half
    with L sin(beta) = 2 Z cos(beta) (the factor of r1^2 - r3^2 that can vanish with
    lambda != 0; lambda and -lambda are then both modes).  Returns (L, l, legs, poses)."""
    rng = np.random.default_rng(seed)
    Ls, ls, legs, poses = [], [], [], []
    for i in range(n):
        L, l = _random_geometry(rng)
        pose = _random_pose(rng, L)
        if i % 2 == 0:
            pose[2] = 0.0
        else:
            pose[1] = math.atan2(2 * pose[0], L)
        r = on_grid(legs_from_pose(L, l, *pose))
        r[2] = r[0]
        Ls.append(L), ls.append(l), poses.append(pose), legs.append(r)
    return np.array(Ls), np.array(ls), np.array(legs), np.array(poses)


def equal_radii(n, seed):
    """n modules with L = l exactly, otherwise as :func:`random_modules`.  Returns (L, l, legs,
    poses)."""
    rng = np.random.default_rng(seed)
    Ls, legs, poses = [], [], []
    for _ in range(n):
        L, _ = _random_geometry(rng)
        pose = _random_pose(rng, L)
        Ls.append(L), poses.append(pose)
        legs.append(on_grid(legs_from_pose(L, L, *pose)))
    L = np.array(Ls)
    return L, L.copy(), np.array(legs), np.array(poses)


def _bisect(fun, t0, t1, iters=80):
    """A sign change of fun in [t0, t1] (fun(t0), fun(t1) of opposite signs), to float
    resolution; returns the end on t0's side."""
    f0 = fun(t0)
    for _ in range(iters):
        tm = 0.5 * (t0 + t1)
        if tm == t0 or tm == t1:
            break
        fm = fun(tm)
        if (fm > 0) == (f0 > 0):
            t0, f0 = tm, fm
        else:
            t1 = tm
    return t0, t1


def near_singular_modules(n, seed, lo=1e-10, hi=1e-3, leg_grid=None, return_poses=False):
    """n near-singular modules: sigma_min (see :func:`sigma_min`) of the generating pose is
    log-uniform in [lo, hi].

    Each: a random geometry and a regular pose p0 (as in :func:`random_modules`); random poses
    p1 (Z = L U(0.1, 2.5), beta, lambda ~ U(-170, 170) deg) until det J(p1) has the other sign;
    bisection on det J along the segment p0 -> p1 gives a singular pose p*; then bisection on
    log sigma_min(p) - log target between p* and p0 gives the pose (retried if sigma_min(p0) <
    target or the bracket does not hold).  Legs from that pose in float64, rounded to leg_grid
    if given (see the module docstring for why the default is no rounding).

    Returns (L (n,), l (n,), legs (n, 3), sigma_min (n,)) [, poses (n, 3)].
    """
    rng = np.random.default_rng(seed)
    out_L, out_l, out_legs, out_sig, out_pose = [], [], [], [], []
    while len(out_L) < n:
        target = 10.0 ** rng.uniform(math.log10(lo), math.log10(hi))
        L, l = _random_geometry(rng)
        p0 = _random_pose(rng, L)
        d0 = _det(L, l, p0)
        if sigma_min(L, l, p0) < 10 * target:
            continue
        for _ in range(50):
            d = math.radians(170.0)
            p1 = np.array([L * rng.uniform(0.1, 2.5), rng.uniform(-d, d), rng.uniform(-d, d)])
            if (_det(L, l, p1) > 0) != (d0 > 0):
                break
        else:
            continue
        seg = lambda t: p0 + t * (p1 - p0)
        ts, _ = _bisect(lambda t: _det(L, l, seg(t)), 0.0, 1.0)   # ts on p0's side of p*
        g = lambda t: math.log(max(sigma_min(L, l, seg(t)), 1e-300)) - math.log(target)
        if not (g(ts) < 0 < g(0.0)):
            continue
        t_lo, t_hi = _bisect(g, ts, 0.0)
        t = t_lo if abs(g(t_lo)) < abs(g(t_hi)) else t_hi
        pose = seg(t)
        sig = sigma_min(L, l, pose)
        if not (0.5 * target < sig < 2 * target):
            continue
        legs = np.array(legs_from_pose(L, l, *pose))
        if leg_grid is not None:
            legs = on_grid(legs, leg_grid)
        out_L.append(L), out_l.append(l), out_legs.append(legs), out_sig.append(sig)
        out_pose.append(pose)
    res = (np.array(out_L), np.array(out_l), np.array(out_legs), np.array(out_sig))
    return res + (np.array(out_pose),) if return_poses else res
