"""The compiled route of :func:`.inverse.inverse_dynamics`: the arrays of the kernel
(:mod:`._kernels`) packed from the arm, its inertia model and the states, and the kernel run on
the flattened batch.

What the kernel needs of each module type comes through the module interface: its frames
(:func:`shrm.arm.fk.arm_fk_modules`), its Jacobian's point rows (its compiled
``kernels().point_rows`` written into the kernel's arrays where it has one, else
:meth:`~shrm.modules.base.ModuleType.point_rows`) and its legs' joints
(:meth:`~shrm.modules.base.ModuleType.legs_layout`).  The numpy route is the reference
(tests/test_dynamics_compiled.py: the two agree to rounding).
"""
from collections import namedtuple

import numpy as np

#: the per-sample arrays (the kernel's module docstring): frames, point rows, leg motion, load
State = namedtuple("State", "B2W P2W nrm arm inv rates accels load")
#: the arm's inertia model and legs' joints: gravity, bodies on platforms, legs
Model = namedtuple("Model", "g owner mass center inertia kind A p axis legs")
#: the kernel's scratch space, one sample at a time: each module's Jacobian factors (LU, piv,
#: dinv), the twist and acceleration being formed (tw, ac), what each module and everything on
#: it needs (tot) and its legs' part of its balance (own) (3 parts x 6), the suffix sum S and
#: the right-hand sides x (3 x 6)
Work = namedtuple("Work", "LU piv dinv tw ac tot own S x")
#: the samples of one pass of frames, point rows and kernel hold about this many modules
#: (their arrays ~1.5 MB, reused pass after pass: a whole batch's fresh arrays cost more in
#: page faults than the kernel itself at n = 100; benchmarks/dynamics.py)
CHUNK_MODULES = 2048


def supports(arm):
    """True when every module type of ``arm`` gives its point rows (the compiled route)."""
    from ..modules.base import ModuleType

    return all(type(mod).point_rows is not ModuleType.point_rows for mod, _, _ in arm.groups)


def _bodies(arm, inertia):
    """(owner, mass, centre, inertia) of every body fixed to a platform, sorted by owner (the
    kernel visits them with their platforms): each platform, then
    the payload on the last one (m_i1)."""
    bodies = [(k, m.platform) for k, m in enumerate(inertia.modules)] + [(arm.n - 1, inertia.payload)]
    bodies = [(k, b) for k, b in bodies if b.mass > 0 or np.any(b.inertia)]
    if not bodies:
        bodies = [(0, inertia.modules[0].platform)]
    return (np.array([k for k, _ in bodies], np.int64), np.array([b.mass for _, b in bodies], float),
            np.array([b.center for _, b in bodies], float).reshape(-1, 3),
            np.array([b.inertia for _, b in bodies], float).reshape(-1, 3, 3))


#: the last (arm, inertia, Model): both are frozen (read-only arrays), so a repeated call reuses it
_LAST = [None]


def model(arm, inertia):
    """The :class:`Model` of ``arm`` with its inertia model (:class:`.inertia.ArmInertia`); the
    one of the previous call when it had the same two objects."""
    last = _LAST[0]
    if last is not None and last[0] is arm and last[1] is inertia:
        return last[2]
    md = _model(arm, inertia)
    _LAST[0] = (arm, inertia, md)
    return md


def _model(arm, inertia):
    from ._kernels import JOINT_CODES, LEG_FIELDS

    layouts = [mod.legs_layout() for mod, _, _ in arm.groups]
    count = max(len(layout) for layout in layouts)
    kind = np.full((arm.n, count), -1, np.int64)
    A, p, axis = (np.zeros((arm.n, count, 3)) for _ in range(3))
    legs = np.zeros((arm.n, count, len(LEG_FIELDS)))
    for (mod, idx, _), layout in zip(arm.groups, layouts):
        for j, leg in enumerate(layout):
            kind[idx, j] = JOINT_CODES[leg.joints[0]]
            A[idx, j] = np.broadcast_to(np.asarray(leg.base, float), (len(idx), 3))
            p[idx, j] = np.broadcast_to(np.asarray(leg.platform, float), (len(idx), 3))
            if leg.axis is not None:
                axis[idx, j] = np.broadcast_to(np.asarray(leg.axis, float), (len(idx), 3))
        per = [inertia.legs_of(int(k), len(layout)) for k in idx]
        for j in range(len(layout)):
            legs[idx, j] = _leg_table([g[j] for g in per])
    return Model(np.array(inertia.gravity, float), *_bodies(arm, inertia), kind, A, p, axis, legs)


def _leg_table(legs):
    """The inertia columns (k, LEG_FIELDS) of k legs."""
    I = np.array([(g.cylinder_inertia, g.piston_inertia) for g in legs], float).reshape(-1, 2, 2)
    mc = np.array([(g.cylinder_mass, g.cylinder_center, g.piston_mass, g.piston_center) for g in legs], float)
    return np.stack([mc[:, 0], mc[:, 1], I[:, 0, 0], I[:, 0, 1], mc[:, 2], mc[:, 3], I[:, 1, 0], I[:, 1, 1]], -1)


def _work(n):
    z = np.zeros
    return Work(z((n, 6, 6)), z((n, 6), np.int64), z((n, 6)), z(6), z(6), z((n, 3, 6)), z((n, 3, 6)), z((3, 6)),
                z((3, 6)))


def parts(arm, md, poses, rates, accels, load):
    """The parts (3, ..., n, 6) (:attr:`.inverse.InverseDynamics.parts`) by the kernel, for
    poses, leg rates and accelerations (..., n, dof) and the load (..., 6), broadcast alike;
    the batch in chunks of about :data:`CHUNK_MODULES` modules."""
    from ..arm.fk import arm_fk_modules
    from . import _kernels

    shape, n = poses.shape[:-2], arm.n
    B = int(np.prod(shape, dtype=int))
    flat = lambda x: np.reshape(x, (B,) + x.shape[len(shape):])
    poses, rates, accels, load = flat(poses), flat(rates), flat(accels), flat(load)
    out = np.empty((3, B, n, 6))
    C = max(1, min(B, CHUNK_MODULES // n))
    rows = (np.empty((C, n, 6, 3)), np.empty((C, n, 6, 3)), np.empty((C, n, 6)))
    fns = [getattr(mod.kernels(), "point_rows", None) for mod, _, _ in arm.groups]
    ws = _work(n)
    c = np.ascontiguousarray
    for s in range(0, B, C):
        e = min(B, s + C)
        fr = arm_fk_modules(arm, poses[s:e])
        nrm, arm_, inv = (r[:e - s] for r in rows)
        _point_rows(arm, fns, poses[s:e], nrm, arm_, inv)
        st = State(c(fr.base2world), c(fr.platform2world), nrm, arm_, inv, c(rates[s:e]), c(accels[s:e]),
                   c(load[s:e]))
        _kernels.inverse_dynamics(st, md, ws, out, s)
    return out.reshape((3,) + shape + (n, 6))


def _point_rows(arm, fns, poses, nrm, arm_, inv):
    """The point rows nrm, arm_ (c, n, 6, 3), inv (c, n, 6) of the modules at poses (c, n, dof)
    written in place: by each type's compiled ``kernels().point_rows`` (``fns``, per group) where
    it has one, else by its numpy :meth:`~shrm.modules.base.ModuleType.point_rows`."""
    for (mod, idx, _), fn in zip(arm.groups, fns):
        x = poses if len(arm.groups) == 1 else poses[..., idx, :mod.dof]
        if fn is not None:
            fn(mod, x, idx, nrm, arm_, inv)
            continue
        a, b, r = mod.point_rows(x)
        nrm[:, idx], arm_[:, idx], inv[:, idx] = a, b, r
