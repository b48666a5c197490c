"""The certified path for a batch of modules: exact polynomial, proven roots, proven modes.

Precision policy (docs/certification.md): every module starts at CERTIFY_PREC_START bits;
whatever is undecided (a failed root validation, a root whose sign or mode branch the balls
cannot tell) is redone at twice the precision, up to CERTIFY_PREC_MAX bits, where a
ShrmError says so.  The result records the highest precision each module needed.
"""
import dataclasses
import math

import numpy as np

from ....engine import ENGINES
from ....errors import ShrmError
from ....tolerances import CERTIFY_PREC_MAX, CERTIFY_PREC_START
from ..count import cluster_roots
from ..ik import legs_squared_cs
from ..polish import residual_sq_cs
from ..polynomial import N_ROOTS, _companion_roots_w, _sort_roots, polynomial_coefficients
from ._flint import flint_module
from .degenerate import equal_legs_modes
from .exact import exact_module, w_polynomial
from .modes import mode_of_root, wrap_mid, zero_mode_balls, zero_root_modes
from .result import CertifiedFKResult
from .roots import isolate_roots, refine_real_root, validate_float_roots
from ..scale import scale_poses, scale_roots, scaled, size_exponents

#: a reported float is an enclosure's rounded mid; its radius is bumped by this many ulps
_ULPS = 2


def certified_fk_all(L, l, legs, *, engine=None, out=None):
    """module_fk_all(..., certify=True) of checked inputs L, l (...,), legs (..., 3) (m), at
    any scale: modules outside the unit band are certified as their copies scaled by 2**-k
    (:mod:`..scale`; exact, so the same exact polynomial in w = (Z/L)**2 and the same proof),
    Z, the roots and the residuals scaled back by 2**k exactly (radius is in Z/L: unchanged).
    ``engine`` must be a valid name (not used); ``out`` is refused (a ShrmError)."""
    if engine is not None and (not isinstance(engine, str) or engine not in ENGINES):
        raise ShrmError(f"module_fk_all: engine must be one of {ENGINES} or None, got {engine!r}")
    if out is not None:
        raise ShrmError("module_fk_all: out is not supported with certify=True (the certified path "
                        "returns a CertifiedFKResult of its own)")
    k = size_exponents(L)
    if k is None:
        return certify_modules(L, l, legs)
    r = certify_modules(scaled(L, -k), scaled(l, -k), scaled(legs, -k))
    return dataclasses.replace(r, roots=scale_roots(r.roots, k), poses=scale_poses(r.poses, k),
                               residual=scaled(r.residual, k))


def certify_modules(L, l, legs):
    """CertifiedFKResult of checked inputs L, l (...,) and legs (..., 3) (m)."""
    flint_module()
    shape = L.shape
    Lf, lf, legsf = L.reshape(-1), l.reshape(-1), legs.reshape(-1, 3)
    n = Lf.shape[0]
    with np.errstate(all="ignore"):
        seeds = _companion_roots_w(polynomial_coefficients(Lf, lf, legsf)) if n else np.zeros((0, 12), complex)
    roots = np.empty((n, N_ROOTS), complex)
    poses = np.full((n, N_ROOTS, 3), np.nan)
    radius = np.full((n, N_ROOTS), np.nan)
    count = np.zeros(n, np.int64)
    bits = np.zeros(n, np.int64)
    for i in range(n):
        w_mids, modes, rads, bits[i] = certify_module(float(Lf[i]), float(lf[i]), legsf[i], seeds[i])
        z = np.sqrt(np.asarray(w_mids, complex)) * Lf[i]
        roots[i] = _sort_roots(np.concatenate([z, -z]), np.asarray(Lf[i]))
        count[i] = len(modes)
        _assign(np.asarray(modes).reshape(-1, 3), np.asarray(rads), roots[i], poses[i], radius[i])
    valid = np.isfinite(poses[..., 0])
    with np.errstate(all="ignore"):
        p = poses
        q = legs_squared_cs(Lf[:, None], lf[:, None], p[..., 0], np.cos(p[..., 1]), np.sin(p[..., 1]),
                            np.cos(p[..., 2]), np.sin(p[..., 2]))
        res = residual_sq_cs(*q, legsf[:, None, 0], legsf[:, None, 1], legsf[:, None, 2])
    res = np.where(valid, res, np.nan)
    # the count is proven; near_singular by the fast path's definition (count.cluster_roots) on
    # the certified roots, so the flag means the same on both paths
    near = cluster_roots(roots, valid, Lf) & valid
    return CertifiedFKResult(roots=roots.reshape(shape + (N_ROOTS,)), poses=poses.reshape(shape + (N_ROOTS, 3)),
                             valid=valid.reshape(shape + (N_ROOTS,)), residual=res.reshape(shape + (N_ROOTS,)),
                             count_certain=np.ones(shape, bool), near_singular=near.reshape(shape + (N_ROOTS,)),
                             count=count.reshape(shape), radius=radius.reshape(shape + (N_ROOTS,)),
                             precision_bits=bits.reshape(shape))


def _assign(modes, rads, roots, poses, radius):
    """Each mode to the free root slot nearest its Z, modes nearest their roots first (the
    fast path's careful-path rule); poses (24, 3) and radius (24,) are written."""
    if len(modes) == 0:
        return
    dist = np.abs(roots[None, :] - modes[:, 0:1])
    free = np.ones(N_ROOTS, bool)
    for i in np.argsort(dist.min(1), kind="stable"):
        k = int(np.argmin(np.where(free, dist[i], np.inf)))
        free[k] = False
        poses[k], radius[k] = modes[i], rads[i]


def certify_module(L, l, legs, seeds):
    """One module: (the 12 root mids in w (complex, with multiplicity), the modes as float
    (Z, beta, lambda) triples, their radii (Z/L and rad), the precision used in bits)."""
    em = exact_module(L, l, legs)
    if em.d == 0:
        return equal_legs_modes(em, L)
    p = w_polynomial(em)
    cs = p.coeffs()
    k0 = next(k for k, c in enumerate(cs) if c != 0)
    if k0 > 1:
        raise ShrmError(f"certify: w = 0 is a root of multiplicity {k0} (not certified; r = {list(legs)} m)")
    p1 = flint_module().fmpz_poly(cs[k0:])
    s = seeds if k0 == 0 else np.delete(seeds, np.argmin(np.abs(seeds)))
    prec = CERTIFY_PREC_START
    while True:
        out = _attempt(em, p1, s, prec, L)
        if out is not None:
            w_mids, modes, rads = out
            break
        prec *= 2
        if prec > CERTIFY_PREC_MAX:
            raise ShrmError(f"certify: undecided at {CERTIFY_PREC_MAX} bits (L = {L} m, l = {l} m, r = {list(legs)} m)")
    if k0 == 1:
        w_mids = [0.0] + w_mids
        for c, s2, sign in zero_root_modes(em):
            m, r = _floats(zero_mode_balls(em, c, s2, sign, prec), L, prec)
            modes.append(m)
            rads.append(r)
    return w_mids, modes, rads, prec


def _attempt(em, p, seeds, prec, L):
    """Roots and modes at ``prec`` bits, or None if anything is undecided there."""
    roots = validate_float_roots(p, seeds, prec)
    if roots is None:
        roots = validate_float_roots(p, seeds, 2 * prec)
    if roots is None:
        roots = isolate_roots(p, prec)
    w_mids, modes, rads = [], [], []
    for r in roots:
        mid = complex(r.box.mid())
        w_mids += [mid] * r.mult
        if not r.real:
            continue
        if r.mult > 1:
            raise ShrmError("certify: a multiple real root with r1 != r3 (not certified yet)")
        while r.box.real.contains(0):
            r = refine_real_root(p, r, 2 * prec)
            if r is None:
                return None
        if r.box.real.upper() < 0:
            continue
        m = mode_of_root(em, r.box.real, prec)
        if m is None:
            r2 = refine_real_root(p, r, 2 * prec)
            m = None if r2 is None else mode_of_root(em, r2.box.real, 2 * prec)
            if m is None:
                return None
        f, rad = _floats(m, L, prec)
        modes += [f, (-f[0], wrap_mid(-f[1]), wrap_mid(-f[2]))]
        rads += [rad, rad]
    return w_mids, modes, rads


def _floats(balls, L, prec):
    """Float (Z m, beta, lambda) of (z, beta, lambda) balls, and the radius (Z/L and rad) of
    the balls about those floats (angles wrapped into (-pi, pi])."""
    fl = flint_module()
    z, b, lam = balls
    with fl.ctx.workprec(prec):
        Zf = float(z.mid()) * L
        rz = (z - fl.arb(Zf) / fl.arb(L)).abs_upper()
        out, rad = [Zf], float(rz)
        for a in (b, lam):
            f0 = float(a.mid())
            f = wrap_mid(f0)
            ra = float((a - f0).abs_upper()) + abs(f - f0 - round((f - f0) / (2 * math.pi)) * 2 * math.pi) * 2
            out.append(f)
            rad = max(rad, ra)
    for _ in range(_ULPS):
        rad = math.nextafter(rad, math.inf)
    return tuple(out), rad
