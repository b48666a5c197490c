"""Shared data of the hexapod tests: designs, random poses, and a slow stand-in for the
all-solutions solver shrm.modules.hexapod.fk (Newton from known poses; tests only)."""
import types

import numpy as np

from shrm.modules.hexapod.geometry import quaternion, semi_regular
from shrm.modules.hexapod.module import Hexapod
from shrm.modules.hexapod.designs import DIETMAIER_BASE, DIETMAIER_PLATFORM



def assembler():
    """The semi-regular module of examples/hexapods.toml (radii 0.20 / 0.15 m, half angles 12 deg)."""
    return Hexapod(base=semi_regular(0.20, 12.0), platform=semi_regular(0.15, 12.0, platform=True))


def dietmaier():
    return Hexapod(base=DIETMAIER_BASE, platform=DIETMAIER_PLATFORM)


def random_poses(rng, n, height, *, tilt=0.3, shift=0.05):
    """n poses (n, 6): x, y within +/- shift (m), z = height +/- shift, rotation vectors of norm <= tilt (rad)."""
    p = rng.uniform(-shift, shift, (n, 3)) + [0.0, 0.0, height]
    rho = rng.normal(size=(n, 3))
    rho *= rng.uniform(0, tilt, (n, 1)) / np.linalg.norm(rho, axis=-1, keepdims=True)
    return np.concatenate([p, rho], -1)


def standin_solver(known):
    """A module standing in for shrm.modules.hexapod.fk: ``fk_all(base, platform, legs)`` returns
    the poses of ``known`` (m, 6) that Newton reaches at the legs, in slots 0..m-1 of 40, in the
    fields of the solver's result (real_position, real_quaternion, is_real, uncertain, info;
    :mod:`shrm.modules.hexapod.modes`)."""
    def fk_all(base, platform, legs, **kw):
        m = Hexapod(base=base, platform=platform)
        res = m.fk_track(np.broadcast_to(legs, (len(known), 6)), known, engine="numpy")
        p, q = np.full((40, 3), np.nan), np.full((40, 4), np.nan)
        valid = np.zeros(40, bool)
        n = len(known)
        p[:n], q[:n], valid[:n] = res.poses[:, :3], quaternion(res.poses[:, 3:]), res.converged
        return types.SimpleNamespace(real_position=p, real_quaternion=q, is_real=valid, uncertain=np.False_,
                                     info={"engine": "stand-in"})
    return types.SimpleNamespace(fk_all=fk_all)


def _mirror(x):
    """The mirror image (..., 6) of poses x in the base plane z = 0: p -> S p, R -> S R S
    (S = diag(1, 1, -1)), the other real mode of planar joints at the same legs."""
    return x * [1, 1, -1, -1, -1, 1]


def continued_solver():
    """A stand-in for shrm.modules.hexapod.fk for planar designs, batched: the mode continued
    from the home pose (:meth:`ModuleType.continuation`) and its mirror image, in slots 0, 1, in
    the other field names :mod:`shrm.modules.hexapod.modes` reads (p, quaternions, valid)."""
    def fk_all(base, platform, legs, **kw):
        shape = np.broadcast_shapes(np.shape(base)[:-2], np.shape(legs)[:-1])
        B = np.broadcast_to(base, shape + (6, 3)).reshape(-1, 6, 3)
        P = np.broadcast_to(platform, shape + (6, 3)).reshape(-1, 6, 3)
        L = np.broadcast_to(legs, shape + (6,)).reshape(-1, 6)
        x = np.full((len(L), 40, 6), np.nan)
        for i in range(len(L)):
            up, _ = Hexapod(base=B[i], platform=P[i]).continuation(L[i], on_failure="flag")
            x[i, 0], x[i, 1] = up, _mirror(up)
        valid = np.isfinite(x).all(-1)
        return types.SimpleNamespace(p=x[..., :3].reshape(shape + (40, 3)),
                                     quaternions=quaternion(x[..., 3:]).reshape(shape + (40, 4)),
                                     valid=valid.reshape(shape + (40,)), engine="stand-in")
    return types.SimpleNamespace(fk_all=fk_all)
