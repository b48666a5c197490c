"""module_fk_all(..., out=...): results written into given arrays equal a plain call."""
import numpy as np
import pytest

from conftest import random_modules
from shrm import module_fk_all, module_ik
from shrm.errors import ShrmError

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not __import__("shrm.engine").engine.numba_available(), reason="numba not installed"))]


@pytest.mark.parametrize("engine", ENGINES)
def test_out_is_filled_like_a_plain_call(rng, engine):
    L, l, p = random_modules(rng, 60)
    L, l, p = L.reshape(3, 20), l.reshape(3, 20), p.reshape(3, 20, 3)
    legs = module_ik(L, l, p)
    ref = module_fk_all(L, l, legs, engine=engine)
    # reuse the arrays of another call (garbage in them must not leak into the result)
    other = module_fk_all(L[::-1].copy(), l[::-1].copy(), legs[::-1].copy(), engine=engine)
    got = module_fk_all(L, l, legs, engine=engine, out=other)
    for a, b in zip(got, ref):
        np.testing.assert_array_equal(a, b)
    assert got.roots is other.roots and got.poses is other.poses
    # a plain tuple works too
    bufs = tuple(np.empty_like(a) for a in ref)
    got2 = module_fk_all(L, l, legs, engine=engine, out=bufs)
    for a, b in zip(got2, ref):
        np.testing.assert_array_equal(a, b)


def test_out_is_checked(rng):
    L, l, p = random_modules(rng, 4)
    legs = module_ik(L, l, p)
    ref = module_fk_all(L, l, legs, engine="numpy")
    r, P, v, e = ref.roots.copy(), ref.poses.copy(), ref.valid.copy(), ref.residual.copy()
    cases = [
        ((r, P, v), "4 arrays"),
        ((r.astype(np.complex64), P, v, e), "complex128"),
        ((r, P[:3], v, e), "shape"),
        ((r, np.asfortranarray(np.empty((4, 3, 24))).transpose(0, 2, 1), v, e), "C-contiguous"),
        ("not arrays", "4 arrays"),
    ]
    ro = e.copy()
    ro.flags.writeable = False
    cases.append(((r, P, v, ro), "writeable"))
    buf = np.empty(4 * 24 * 3)
    cases.append(((r, buf.reshape(4, 24, 3), v, buf[:96].reshape(4, 24)), "overlap"))
    for out, msg in cases:
        with pytest.raises(ShrmError, match=msg):
            module_fk_all(L, l, legs, out=out)
