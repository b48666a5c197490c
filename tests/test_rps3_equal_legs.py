"""3-RPS all-modes FK at equal legs, the module's home pose.  Three equal legs give triple roots
of the univariate, each carrying three modes that share theta_1 (the upright one and two tilted
ones at one root, their mirrors at the other), so every pair (theta_2, theta_3) of such a root is
tried, not only the best two (fk_all._solve_unit, _kernels.modes.list_candidates); a triple root
comes out spread by the cube root of rounding (RPS3_TRIPLE_ROOT_SPREAD), and an extra mode may
take its root's mirror slot.  Checked by the legs the modes reproduce, against certify=True, and
through `shrm solve`."""
import json
import re

import numpy as np
import pytest

from shrm.cli import main
from shrm.modules.rps3.fk_all import fk_all
from shrm.modules.rps3.geometry import ik
from shrm.modules.rps3.pose import pose_distance
from shrm.tolerances import DEDUPE_TOL_DEFAULT, RESIDUAL_TOL_DEFAULT

from conftest import EXAMPLES

ENGINES = ["numpy", "numba"]
#: Z/L and rad: a float mode and its certified twin (both at rounding level, 1e-13)
SAME_POSE = 1e-9
#: (L, l, r) m, equal legs r: the issue's module; the home pose of examples/rps3.toml's first
#: module; a triple root spread beyond CLOSE_ROOTS (16 modes); an extra mode that needs its
#: root's mirror slot (numpy); l > L; the small modules of examples/mixed_hexapod.toml; a large one
EQUAL = [(1.1, 0.9, 1.2), (1.1, 0.9, 1.5), (1.0, 0.5, 1.8389830508474576), (2.0, 1.9, 0.8440677966101695),
         (0.7, 1.2, 2.5), (0.22, 0.17, 0.31), (0.3, 0.2, 1.9347457627118644), (5.0, 3.0, 6.0)]


def _engine(engine):
    if engine == "numba":
        pytest.importorskip("numba")
    return engine


def _modes(res, i=()):
    """[(twisted, pose)] of module i of a result."""
    up = [(False, p) for p in res.poses[i][res.valid[i]]]
    return up + [(True, p) for p in res.twisted_poses[i][res.twisted[i]]]


def _check_legs(res, L, l, legs, i=()):
    """Every mode of module i reproduces its legs (residual at most the default tol at its scale)
    and no two modes of a family are one."""
    modes = _modes(res, i)
    tol = RESIDUAL_TOL_DEFAULT * 2.0 ** np.round(np.log2(L))
    for tw, p in modes:
        assert np.max(np.abs(ik(L, -l if tw else l, p) - legs)) <= tol, (tw, p)
    for a, (ta, pa) in enumerate(modes):
        for tb, pb in modes[a + 1:]:
            assert ta != tb or pose_distance(pa, pb, L) > DEDUPE_TOL_DEFAULT, (pa, pb)


def _same_as_certified(res, cert, L, i=()):
    """Module i has the certified count, and each certified mode is one of its modes."""
    assert res.count[i] == cert.count[i], (res.count[i], cert.count[i])
    found = _modes(res, i)
    for tw, p in _modes(cert, i):
        d = min((pose_distance(p, q, L) for t, q in found if t == tw), default=np.inf)
        assert d < SAME_POSE, (tw, p, d)


@pytest.mark.parametrize("engine", ENGINES)
def test_equal_legs_give_all_eight_modes_with_the_upright_one(engine):
    L, l, r = 1.1, 0.9, 1.2
    res = fk_all(L, l, [r, r, r], engine=_engine(engine))
    # 8 upright modes and no twisted one: the certified modes of this module (python-flint,
    # certify=True, no code shared with the engines), where flint is installed
    assert res.count == 8 and not res.twisted.any()
    try:
        import flint  # noqa: F401
    except ImportError:
        pass
    else:
        cert = fk_all(L, l, [r, r, r], certify=True)
        assert cert.count == 8 and not np.asarray(cert.twisted).any()
    home = np.array([np.sqrt(r * r - (L - l) ** 2), 0.0, 0.0])
    for pose in (home, -home):
        assert np.min(pose_distance(res.poses[res.valid], pose, L)) < 1e-12
    _check_legs(res, L, l, np.full(3, r))


@pytest.mark.parametrize("engine", ENGINES)
def test_equal_legs_have_the_certified_modes(engine):
    pytest.importorskip("flint")
    L, l, r = (np.array(x) for x in zip(*EQUAL))
    legs = np.repeat(r[:, None], 3, 1)
    res, cert = fk_all(L, l, legs, engine=_engine(engine)), fk_all(L, l, legs, certify=True)
    for i in range(len(L)):
        _same_as_certified(res, cert, L[i], i)
        _check_legs(res, L[i], l[i], legs[i], i)


@pytest.mark.parametrize("engine", ENGINES)
def test_near_equal_legs_have_the_certified_modes(engine):
    pytest.importorskip("flint")
    L, l, r = 1.1, 0.9, 1.2
    legs = np.array([row for e in (1e-13, 1e-11, 1e-9, 1e-7, 1e-5, 1e-3)
                     for row in ([r, r, r + e], [r, r + e, r - e], [r + e, r, r], [r, r + e, r + 2 * e])])
    n = len(legs)
    res, cert = fk_all(np.full(n, L), np.full(n, l), legs, engine=_engine(engine)), \
        fk_all(np.full(n, L), np.full(n, l), legs, certify=True)
    for i in range(n):
        _same_as_certified(res, cert, L, i)
        _check_legs(res, L, l, legs[i], i)


@pytest.mark.parametrize("engine", ENGINES)
def test_random_and_two_equal_legs_keep_the_certified_counts(engine):
    # unequal legs (simple roots) and two equal legs (double roots: the second-best pair)
    pytest.importorskip("flint")
    rng = np.random.default_rng(20270101)
    L, l, legs = [], [], []
    for Lk, lk in ((1.1, 0.9), (1.0, 0.5), (0.7, 1.2), (2.0, 1.9)):
        r = rng.uniform(0.8, 2.0, (60, 3))
        r[40:, 1] = r[40:, 0]
        L += [Lk] * 60
        l += [lk] * 60
        legs.append(r)
    L, l, legs = np.array(L), np.array(l), np.concatenate(legs)
    res, cert = fk_all(L, l, legs, engine=_engine(engine)), fk_all(L, l, legs, certify=True)
    assert np.array_equal(res.count, cert.count)


def test_both_engines_find_the_same_modes_at_equal_legs():
    L, l, r = (np.array(x) for x in zip(*EQUAL))
    legs = np.repeat(r[:, None], 3, 1)
    a, b = fk_all(L, l, legs, engine=_engine("numba")), fk_all(L, l, legs, engine="numpy")
    for i in range(len(L)):
        ma, mb = _modes(a, i), _modes(b, i)
        assert len(ma) == len(mb)
        for tw, p in ma:
            assert min(pose_distance(p, q, L[i]) for t, q in mb if t == tw) < SAME_POSE


def _config(tmp_path, example, legs, one_module):
    """A copy of an example config with its first module's legs set (and only that module kept)."""
    text = (EXAMPLES / example).read_text()
    if one_module:
        first = text.index("[[modules]]")
        text = text[:text.index("[[modules]]", first + 1)]
    text = re.sub(r"legs = \[[^\]]*\]", "legs = [" + ", ".join(map(str, legs)) + "]", text, count=1)
    path = tmp_path / example
    path.write_text(text)
    return path


@pytest.mark.parametrize("example, r, one_module", [("rps3.toml", 1.5, True), ("mixed_hexapod.toml", 0.31, False)])
def test_shrm_solve_at_equal_legs_works_in_the_upright_mode(tmp_path, capsys, example, r, one_module):
    path = _config(tmp_path, example, [r, r, r], one_module)
    assert main(["solve", str(path), "--json"]) == 0
    m = json.loads(capsys.readouterr().out)["modules"][0]
    assert m["legs"] == [r, r, r] and len(m["assembly_modes"]) == 8
    w = m["working"]
    assert abs(w["Z"] - np.sqrt(r * r - (m["L"] - m["l"]) ** 2)) < 1e-12
    assert abs(w["beta"]) < 1e-12 and abs(w["lambda"]) < 1e-12
