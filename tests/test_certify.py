"""The certified path (module_fk_all(..., certify=True), shrm solve --certify): against the fast
path on random modules, round trips from known poses, hand cases (r1 = r3, L = l, a true double
root), the missing extra, and the CLI's JSON keys (docs/certification.md)."""
import importlib
import json

import numpy as np
import pytest

import shrm
from conftest import EXAMPLES, random_modules
from shrm.errors import MissingExtraError
from shrm.modules.ups_ps_rps.pose import _pose_distance

flint = pytest.importorskip("flint")
from shrm.modules.ups_ps_rps.certify import _flint  # noqa: E402
from shrm.modules.ups_ps_rps.certify.exact import _arithmetic_source, exact_module, w_polynomial  # noqa: E402


def _strict(name):
    raise ValueError(f"non-finite JSON constant {name}")


def _modes(res, i):
    p, _ = res.modes(i)
    return p


def _same_modes(a, b, L, tol):
    """Two sets of modes (m, 3) equal within tol (pose distance, Z/L and rad)."""
    if len(a) != len(b):
        return False
    d = _pose_distance(a[:, None, :], b[None, :, :], L)
    return bool(np.all(d.min(1) <= tol) and np.all(d.min(0) <= tol))


def test_exact_polynomial_is_the_generated_one_exactly(rng):
    # the generated statements run on exact rationals (slow, once) against the integer route
    ns = {}
    exec(_arithmetic_source(), ns)
    L, l, p = random_modules(rng, 2)
    legs = shrm.module_ik(L, l, p)
    for i in range(2):
        em = exact_module(L[i], l[i], legs[i])
        c = ns["_coeffs"](em.l, em.R[1], em.S, em.d)
        P = w_polynomial(em)
        ratio = flint.fmpq(int(P.coeffs()[12])) / c[12]
        assert all(flint.fmpq(int(P.coeffs()[k])) == ratio * c[k] for k in range(13))


def test_certified_modes_agree_with_the_fast_path(rng):
    L, l, p = random_modules(rng, 150)
    legs = shrm.module_ik(L, l, p)
    cert = shrm.module_fk_all(L, l, legs, certify=True)
    fast = shrm.module_fk_all(L, l, legs, engine="numpy")
    assert cert.engine == "certified" and isinstance(cert, shrm.ModuleFKResult)
    np.testing.assert_array_equal(cert.count, fast.valid.sum(-1))
    np.testing.assert_array_equal(cert.count, cert.valid.sum(-1))
    np.testing.assert_array_equal(cert.valid, fast.valid)  # same slots
    d = _pose_distance(cert.poses, fast.poses, L[:, None])
    assert np.all(d[cert.valid] < 1e-7)
    assert np.all(cert.radius[cert.valid] < 1e-6) and np.all(np.isnan(cert.radius[~cert.valid]))
    assert np.all(cert.residual[cert.valid] < 1e-9)
    assert np.all(cert.precision_bits >= 64)
    # the root mids are the fast path's roots
    assert np.all(np.abs(cert.roots - fast.roots) <= 1e-6 * np.maximum(np.abs(fast.roots), L[:, None]))


def test_known_pose_is_recovered_and_batch_equals_loop(rng):
    L, l, p = random_modules(rng, 20)
    legs = shrm.module_ik(L, l, p)
    cert = shrm.module_fk_all(L.reshape(4, 5), l.reshape(4, 5), legs.reshape(4, 5, 3), certify=True)
    flat = shrm.module_fk_all(L, l, legs, certify=True)
    np.testing.assert_array_equal(cert.poses.reshape(20, 24, 3), flat.poses)
    for i in range(20):
        m = _modes(flat, i)
        assert np.min(_pose_distance(m, p[i], L[i])) < 1e-9
        one = shrm.module_fk_all(L[i], l[i], legs[i], certify=True)
        np.testing.assert_array_equal(one.poses, flat.poses[i])
        assert one.count.shape == ()


def test_paper_module_has_eight_certified_modes():
    # Table I PM 1 legs (1.10, 1.30, 1.40) m, L = 1 m, l = 0.7 m (examples/paper.toml)
    c = shrm.module_fk_all(1.0, 0.7, [1.10, 1.30, 1.40], certify=True)
    f = shrm.module_fk_all(1.0, 0.7, [1.10, 1.30, 1.40])
    assert int(c.count) == 8 == f.valid.sum()
    assert _same_modes(_modes(c, ()), _modes(f, ()), 1.0, 1e-9)


@pytest.mark.parametrize("pose", [(0.9, 0.3, 0.0), (1.2, -0.5, 0.0), (0.7, 0.2, np.pi)])
def test_equal_side_legs(pose):
    # lambda = 0 or pi gives r1 = r3 exactly (Eq. 7a with sin lambda = 0): the d = 0 branches
    L, l = 1.0, 0.6
    legs = shrm.module_ik(L, l, np.array(pose))
    legs[2] = legs[0]
    c = shrm.module_fk_all(L, l, legs, certify=True)
    m = _modes(c, ())
    assert int(c.count) == len(m) > 0
    assert np.min(_pose_distance(m, np.array(pose), L)) < 1e-9
    assert np.all(c.residual[c.valid] < 1e-9)
    # every mode's mirror (-Z, -beta, -lambda) is a mode
    mirror = -m
    mirror[:, 1:] = np.where(np.isclose(mirror[:, 1:], -np.pi), np.pi, mirror[:, 1:])
    assert _same_modes(m, mirror, L, 1e-9)
    # the fast path finds the same modes (its careful path handles the multiple roots)
    f = shrm.module_fk_all(L, l, legs, engine="numpy")
    assert _same_modes(m, _modes(f, ()), L, 1e-7)


def test_equal_side_legs_is_a_true_double_root():
    # r1 = r3: the resultant has squared factors (exact gcd with the derivative), and the modes
    # off lambda in {0, pi} come in pairs +-lambda at one Z (two modes on one double root)
    L, l, legs = 1.0, 0.6, np.array([1.2, 1.1, 1.2])
    P = w_polynomial(exact_module(L, l, legs))
    assert P.gcd(P.derivative()).degree() >= 1
    c = shrm.module_fk_all(L, l, legs, certify=True)
    m = _modes(c, ())
    f = shrm.module_fk_all(L, l, legs, engine="numpy")
    assert int(c.count) == len(m) and _same_modes(m, _modes(f, ()), L, 1e-7)
    off = m[np.abs(np.sin(m[:, 2])) > 1e-6]
    assert len(off) > 0
    for q in off:
        assert np.min(_pose_distance(m, np.array([q[0], q[1], -q[2]]), L)) < 1e-12


def test_equal_radii():
    # L = l (base and platform triangles of one size)
    rng = np.random.default_rng(7)
    p = np.stack([rng.uniform(0.5, 1.5, 10), rng.uniform(-1, 1, 10), rng.uniform(-1, 1, 10)], -1)
    L = np.ones(10)
    legs = shrm.module_ik(L, L, p)
    c = shrm.module_fk_all(L, L, legs, certify=True)
    f = shrm.module_fk_all(L, L, legs, engine="numpy")
    for i in range(10):
        assert _same_modes(_modes(c, i), _modes(f, i), 1.0, 1e-7)
        assert np.min(_pose_distance(_modes(c, i), p[i], 1.0)) < 1e-9


def test_missing_extra_names_it(monkeypatch):
    real = importlib.import_module

    def fake(name, *a, **k):
        if name == "flint":
            raise ImportError("No module named 'flint'")
        return real(name, *a, **k)

    monkeypatch.setattr(_flint.importlib, "import_module", fake)
    with pytest.raises(MissingExtraError, match=r"shrm\[certify\]"):
        shrm.module_fk_all(1.0, 0.7, [1.1, 1.3, 1.4], certify=True)
    shrm.module_fk_all(1.0, 0.7, [1.1, 1.3, 1.4])  # the float path does not need it


def test_cli_certify_json_keys(capsys):
    from shrm.cli import main
    assert main(["solve", str(EXAMPLES / "paper.toml"), "--json", "--certify"]) == 0
    doc = json.loads(capsys.readouterr().out, parse_constant=_strict)
    assert main(["solve", str(EXAMPLES / "paper.toml"), "--json"]) == 0
    plain = json.loads(capsys.readouterr().out, parse_constant=_strict)
    for m, q in zip(doc["modules"], plain["modules"]):
        assert "certified" not in q
        cert = m.pop("certified")
        assert set(m) == set(q)  # a key added, none changed
        assert set(cert) == {"count", "modes", "precision_bits"}
        assert cert["count"] == len(cert["modes"]) == len(m["assembly_modes"]) == len(q["assembly_modes"])
        for md, cm, fm in zip(cert["modes"], m["assembly_modes"], q["assembly_modes"]):
            assert set(md) == {"Z", "beta", "lambda", "radius", "transform"} and set(cm) == set(fm)
            # the modes are the certified ones (their mids), within 1e-9 of the float path's
            assert all(cm[key] == md[key] for key in ("Z", "beta", "lambda"))
            assert abs(md["Z"] - fm["Z"]) < 1e-9 and 0 <= md["radius"] < 1e-9
    assert main(["solve", str(EXAMPLES / "paper.toml"), "--certify"]) == 0
    assert "certified: 8 real assembly modes" in capsys.readouterr().out
