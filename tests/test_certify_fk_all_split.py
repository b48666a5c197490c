"""module_fk_all split along its stages (input checks, certified route, unit-band route, scaled
route: _fk_all_scaled, _empty_parts, _scale_back_into, _scaled_result) with no behaviour change
on the float path: the new function against the body it had before the split (kept here
verbatim, on the same helpers), every field bit for bit (NaN positions and payloads too), on
random, near-singular, edge and far-scaled modules, with and without options and ``out``, on
both engines.  (At the split the same comparison was also made against golden outputs recorded
from the unsplit commit, 64 cases: 0 differences.)"""
import numpy as np
import pytest

import shrm
from conftest import random_modules
from oracle.near_singular import near_singular_modules
from shrm.modules.ups_ps_rps import fk_all as F
from shrm.tolerances import DEDUPE_TOL_DEFAULT, POLISH_MAX_ITER_DEFAULT, RESIDUAL_TOL_DEFAULT
from shrm.modules.ups_ps_rps.tolerances import (
    IMAG_TOL_DEFAULT,
    LOOSE_IMAG_TOL_DEFAULT,
    LOOSE_REACH_DEFAULT,
)

FIELDS = ("roots", "poses", "valid", "residual", "count_certain", "near_singular")


def _unsplit(L, l, legs, tol=None, *, imag_tol=IMAG_TOL_DEFAULT, loose_imag_tol=LOOSE_IMAG_TOL_DEFAULT,
             loose_reach=LOOSE_REACH_DEFAULT, dedupe_tol=DEDUPE_TOL_DEFAULT, max_iter=POLISH_MAX_ITER_DEFAULT,
             engine=None, out=None):
    """module_fk_all's float path as it was before the split (commit 3e25274), verbatim."""
    np_, N_ROOTS = np, F.N_ROOTS
    L, l, legs = F.check_module_input(L, l, legs, where="module_fk_all")
    F.check_proportions(L, l, legs, "module_fk_all")
    tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter = F._check_options(
        tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter)
    if out is not None:
        out = F._check_out(out, L.shape)
    eng = F.resolve(engine)
    options = (imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter)
    k = F.size_exponents(L)
    if k is None:
        return F._fk_all_unit(eng, L, l, legs, RESIDUAL_TOL_DEFAULT if tol is None else tol, options, out)
    shape, n = L.shape, L.size
    k = k.reshape(n)
    Lu, lu = F.scaled(L.reshape(n), -k), F.scaled(l.reshape(n), -k)
    legsu = F.scaled(legs.reshape(n, 3), -k)
    roots, poses = np_.empty((n, N_ROOTS), complex), np_.empty((n, N_ROOTS, 3))
    valid, residual = np_.empty((n, N_ROOTS), bool), np_.empty((n, N_ROOTS))
    certain, near = np_.empty(n, bool), np_.empty((n, N_ROOTS), bool)
    for t, rows in F.groups(F.unit_tolerance(tol, RESIDUAL_TOL_DEFAULT, k)):
        r = F._fk_all_unit(eng, Lu[rows], lu[rows], legsu[rows], t, options, None)
        kr = k[rows]
        roots[rows], poses[rows] = F.scale_roots(r.roots, kr), F.scale_poses(r.poses, kr)
        valid[rows], residual[rows] = r.valid, F.scaled(r.residual, kr)
        certain[rows], near[rows] = r.count_certain, r.near_singular
    arrays = (roots.reshape(shape + (N_ROOTS,)), poses.reshape(shape + (N_ROOTS, 3)),
              valid.reshape(shape + (N_ROOTS,)), residual.reshape(shape + (N_ROOTS,)))
    if out is not None:
        for a, b in zip(out, arrays):
            a[...] = b
        arrays = tuple(out)
    return F.ModuleFKResult(*arrays, engine=eng, count_certain=certain.reshape(shape),
                            near_singular=near.reshape(shape + (N_ROOTS,)))


def _cases():
    rng = np.random.default_rng(123)
    L, l, p = random_modules(rng, 24)
    legs = shrm.module_ik(L, l, p)
    yield (L, l, legs), {}
    yield (L[:24].reshape(4, 6), l[:24].reshape(4, 6), legs[:24].reshape(4, 6, 3)), {}
    Ln, ln, legsn = near_singular_modules(12, 3)[:3]
    yield (Ln, ln, legsn), {}
    yield (Ln, ln, legsn), dict(tol=1e-8, imag_tol=1e-6, loose_imag_tol=1e-2, loose_reach=np.inf,
                                dedupe_tol=1e-7, max_iter=5)
    yield (np.ones(12), np.full(12, 0.7), rng.uniform(0.1, 3.0, (12, 3))), {}
    yield (1.0, 0.7, [1.1, 1.3, 1.4]), {}
    yield (1.0, 0.6, [1.2, 1.1, 1.2]), {}
    yield (1.0, 0.5, [0.5, 0.5, 0.5]), {}
    yield (np.zeros(0), np.zeros(0), np.zeros((0, 3))), {}
    for s in (2.0 ** -40, 1e-9, 3.0, 1e200, 1e-200, 1e300):
        yield (L[:10] * s, l[:10] * s, legs[:10] * s), {}
        yield (L[:10] * s, l[:10] * s, legs[:10] * s), dict(tol=1e-10 * s)
    fac = np.concatenate([np.ones(5), np.full(5, 1e5), np.full(5, 1e-5)])
    yield (L[:15] * fac, l[:15] * fac, legs[:15] * fac[:, None]), {}
    yield (L[:15] * fac, l[:15] * fac, legs[:15] * fac[:, None]), dict(tol=1e-9)


def _same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind in "fc") \
        and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_split_module_fk_all_is_the_unsplit_one_bit_for_bit(engine):
    for args, kw in _cases():
        new, old = shrm.module_fk_all(*args, engine=engine, **kw), _unsplit(*args, engine=engine, **kw)
        assert new.engine == old.engine and type(new) is type(old)
        for f in FIELDS:
            assert _same_bits(getattr(new, f), getattr(old, f)), (f, np.shape(args[0]), kw)
        outs = [tuple(np.full_like(np.asarray(a), 7) for a in old) for _ in range(2)]
        new, old = (fn(*args, engine=engine, out=o, **kw) for fn, o in zip((shrm.module_fk_all, _unsplit), outs))
        assert all(a is b for a, b in zip(new, outs[0])) and all(a is b for a, b in zip(old, outs[1]))
        for f in FIELDS:
            assert _same_bits(getattr(new, f), getattr(old, f)), ("out", f, np.shape(args[0]), kw)


@pytest.mark.parametrize("kw", [dict(tol=-1.0), dict(max_iter=-1), dict(out=5), dict(engine="bogus")])
def test_split_module_fk_all_refuses_as_before(kw):
    args = (1.0, 0.7, [1.1, 1.3, 1.4])
    with pytest.raises(shrm.ShrmError) as new:
        shrm.module_fk_all(*args, **kw)
    with pytest.raises(shrm.ShrmError) as old:
        _unsplit(*args, **kw)
    assert str(new.value) == str(old.value)
