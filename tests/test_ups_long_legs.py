"""Legs long compared with the module (up to SIZE_RATIO_MAX L): every real assembly mode found.

In w = (Z/L)**2 the roots of such a module crowd near w = mean r**2 / L**2, a cluster that the
float coefficients in w spread over ~1 % of Z: before the shifted polynomial
(shrm.modules.ups_ps_rps.polynomial, derivation/derive_shifted.py) modes were lost from legs
of ~6-8 L on and ``shrm solve`` refused legs of 3000 m on a 1.1 m module; and for legs beyond
~1e4 L the default residual and dedupe tolerances were below the legs' rounding level (modes
refused, one mode reported twice).  The certified path (python-flint) is the reference here.
"""
import importlib.util
import json
import math

import numpy as np
import pytest

from shrm import cli
from shrm.errors import NoRealModeError, ShrmError
from shrm.modules.ups_ps_rps.fk_all import module_fk_all, module_modes
from shrm.modules.ups_ps_rps.ik import legs_squared
from shrm.modules.ups_ps_rps.pose import pose_distance
from shrm.modules.ups_ps_rps.polynomial import (_companion_roots_w, long_legs, polynomial_coefficients,
                                                polynomial_roots_w, shifted_coefficients)
from shrm.modules.ups_ps_rps.tolerances import SHIFT_MIN_MEAN_LEG2

from conftest import EXAMPLES, ROOT

ENGINES = ["numpy", "numba"]
L0, l0 = 1.1, 0.9


def _equal_leg_modes(L, l, r):
    """Two of the modes of equal legs r, in closed form: (Z, 0, 0) with Z**2 = r**2 - (L - l)**2,
    and (Z, pi, pi) with Z**2 = r**2 - (L + l)**2."""
    return [(math.sqrt(r * r - (L - l) ** 2), 0.0, 0.0), (math.sqrt(r * r - (L + l) ** 2), math.pi, math.pi)]


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("r", [3000.0, 1e4, 1e5, 1.09e6])
def test_equal_long_legs_give_their_modes(engine, r):
    """Equal legs r on the paper's module 1 (L = 1.1 m, l = 0.9 m): the closed-form modes and
    their mirrors are found, 8 modes in all (the certified count), residuals at rounding level.
    Before the fix: no mode from 3000 m on (exit 2 of shrm solve)."""
    res = module_fk_all(L0, l0, [r, r, r], engine=engine)
    P = res.poses[res.valid]
    assert len(P) == 8
    for q in _equal_leg_modes(L0, l0, r):
        for s in (1, -1):
            assert pose_distance(P, np.array(q) * s, L0).min() < 1e-6, (q, s)
    assert np.all(res.residual[res.valid] <= 4 * np.finfo(float).eps * r)


def _ik_modules(rng, rho, n):
    """Modules L in [0.3, 3] m, l in [0.3, 2] L, with the legs of random poses at Z ~ rho L."""
    L = rng.uniform(0.3, 3.0, n)
    l = L * rng.uniform(0.3, 2.0, n)
    poses = np.stack([rho * L * rng.uniform(0.9, 1.0, n), rng.uniform(-3.1, 3.1, n), rng.uniform(-3.1, 3.1, n)], -1)
    return L, l, poses, np.sqrt(legs_squared(L, l, poses))


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("rho", [6.0, 8.0, 12.0, 30.0, 1e3, 2e4, 1e5, 9e5])
def test_long_legs_of_random_poses_match_the_certified_count(engine, rho):
    """Legs of random poses (tilts up to 178 deg) at Z ~ rho L: the generating pose is found and
    the count is the certified one (no mode lost, none reported twice).  Before the fix the
    count fell short from rho ~ 6-8 on, and from rho ~ 10 on modules had no mode at all."""
    pytest.importorskip("flint")
    rng = np.random.default_rng(int(rho * 7) + 1)
    L, l, poses, legs = _ik_modules(rng, rho, 12)
    res = module_fk_all(L, l, legs, engine=engine)
    cert = module_fk_all(L, l, legs, certify=True)
    np.testing.assert_array_equal(res.valid.sum(-1), cert.count)
    for i in range(len(L)):
        assert pose_distance(res.poses[i][res.valid[i]], poses[i], L[i]).min() < 1e-6, i


@pytest.mark.parametrize("engine", ENGINES)
def test_one_mode_is_not_reported_twice(engine):
    """Legs ~2e4 L with beta near pi/2, where the legs' rounding leaves lambda uncertain by
    ~1e-7 rad: 8 modes (certified), not 13 (copies of one mode 1.5e-7 rad apart, which the
    default dedupe distance 1e-7 kept apart before the fix)."""
    legs = [21907.950441494544, 21909.29555613411, 21907.940735491946]
    res = module_fk_all(L0, l0, legs, engine=engine)
    assert res.valid.sum() == 8


def test_engines_agree_on_long_legs():
    """numpy and numba: the same modes of long legs (to the legs' rounding level)."""
    rng = np.random.default_rng(5)
    L, l, poses, legs = _ik_modules(rng, 3e3, 16)
    a = module_fk_all(L, l, legs, engine="numpy")
    b = module_fk_all(L, l, legs, engine="numba")
    np.testing.assert_array_equal(a.valid.sum(-1), b.valid.sum(-1))
    for i in range(len(L)):
        Pa, Pb = a.poses[i][a.valid[i]], b.poses[i][b.valid[i]]
        d = pose_distance(Pa[:, None, :], Pb[None, :, :], L[i])
        assert d.min(1).max() < 1e-6 and d.min(0).max() < 1e-6


def test_impossible_long_legs_are_still_refused():
    """Legs 1e5, 1e5, 1.0001e5 m differ by 10 m, more than |A3 - A1| + |B3 - B1| = sqrt(3) (L + l)
    = 3.46 m allows: no mode (the certified count is 0 too), the usual clear error."""
    with pytest.raises(NoRealModeError, match="admit no real assembly mode"):
        module_modes(L0, l0, [1e5, 1e5, 1.0001e5])


def test_given_tol_below_the_legs_rounding_level_is_refused():
    """A residual bound below the rounding level of legs of 1e6 m (about eps r = 2.2e-10 m) is
    one clear error, not 'admit no real assembly mode'; None gives the modes."""
    with pytest.raises(ShrmError, match=r"tol = 1e-10 m is below the rounding level of legs of 1e\+06 m"):
        module_fk_all(L0, l0, [1e6, 1e6, 1e6], tol=1e-10)
    assert module_fk_all(L0, l0, [1e6, 1e6, 1e6], tol=1e-6).valid.sum() == 8
    assert module_fk_all(L0, l0, [1e6, 1e6, 1e6]).valid.sum() == 8


def test_roots_of_ordinary_modules_are_the_w_polynomial_s_to_the_bit():
    """Modules whose mean squared leg is at most SHIFT_MIN_MEAN_LEG2 L**2 keep the companion
    roots of the polynomial in w bit for bit, also in a batch with long-legged ones."""
    rng = np.random.default_rng(3)
    L = np.full(64, L0)
    l = np.full(64, l0)
    legs = rng.uniform(0.7, 2.5, (64, 3))
    legs[::4] *= 2000.0
    short = ~long_legs(L, legs)
    assert short.sum() == 48 and np.all(np.mean(legs[short] ** 2, -1) / L0**2 <= SHIFT_MIN_MEAN_LEG2)
    W = polynomial_roots_w(L, l, legs)
    ref = _companion_roots_w(polynomial_coefficients(L, l, legs))
    np.testing.assert_array_equal(W[short], ref[short])


def test_shifted_polynomial_is_the_w_polynomial():
    """The coefficients in u = w - c are those in w, shifted (a well-conditioned module, where
    both give the roots to ~1e-12), and their roots are the exact ones where w's are not."""
    L, l, legs = 1.1, 0.9, np.array([1.1, 1.3, 1.4])
    a, c = shifted_coefficients(L, l, legs)
    w = np.sort_complex(_companion_roots_w(polynomial_coefficients(L, l, legs)))
    u = np.sort_complex(_companion_roots_w(a) + c)
    np.testing.assert_allclose(u, w, rtol=0, atol=1e-9)
    # Horner shift of the w coefficients, evaluated at a few points
    cw = polynomial_coefficients(L, l, legs)
    for x in (-0.7, 0.1, 1.3):
        assert np.polyval(a[::-1], x) == pytest.approx(np.polyval(cw[::-1], x + c), rel=1e-9)


def test_generated_shifted_coefficients_in_sync():
    pytest.importorskip("flint")
    spec = importlib.util.spec_from_file_location("derive_shifted", ROOT / "derivation" / "derive_shifted.py")
    derive_shifted = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(derive_shifted)
    assert derive_shifted.TARGET == ROOT / "src/shrm/modules/ups_ps_rps/_generated/shifted_coeffs.py"
    assert derive_shifted.TARGET.read_text() == derive_shifted.source()


@pytest.mark.parametrize("legs", [[3000.0, 3000.0, 3000.0], [1e5, 1e5, 1.00001e5], [1e6, 1e6, 1e6]])
def test_cli_solves_long_legs(tmp_path, capsys, legs):
    """shrm solve on examples/paper.toml with module 1's legs long: exit 0, and each reported
    mode reproduces the legs to the rounding level (before: exit 2, 'admit no real assembly
    mode')."""
    src = (EXAMPLES / "paper.toml").read_text()
    assert src.count("legs = [1.10, 1.30, 1.40]") == 1
    cfg = tmp_path / "long.toml"
    cfg.write_text(src.replace("legs = [1.10, 1.30, 1.40]", f"legs = [{legs[0]!r}, {legs[1]!r}, {legs[2]!r}]"))
    code = cli.main(["solve", str(cfg), "--json"])
    out = capsys.readouterr().out
    assert code == 0
    m = json.loads(out)["modules"][0]
    P = np.array([[a["Z"], a["beta"], a["lambda"]] for a in m["assembly_modes"]])
    assert len(P) == 8
    r = np.sqrt(legs_squared(m["L"], m["l"], P))
    assert np.abs(r - np.array(legs)).max() <= 4 * np.finfo(float).eps * max(legs)


@pytest.mark.parametrize("engine", ENGINES)
def test_long_legs_flag_no_regular_mode_near_singular(engine):
    """Measured in Z every root of long legs crowds within ~1/(2 (r/L)**2) of |Z| ~ r, inside
    COUNT_MARGIN: before the fix every mode of a module from ~100 L on was ``near_singular``
    (3418 of 3888 modes of 500 random modules, 5-8.7e5 L), though the scaled leg Jacobian's
    sigma_min of those modes is as for ordinary modules (median 0.3).  Their roots of the u
    polynomial are now tested in u: no mode with sigma_min > 1e-2 is flagged, and a module
    whose count is certain has the certified count."""
    from shrm.modules.ups_ps_rps.singularity import leg_sigma_min

    rng = np.random.default_rng(41)
    parts = [_ik_modules(rng, rho, 8) for rho in (100.0, 3e3, 1e5, 8e5)]
    L, l, poses, legs = (np.concatenate([p[i] for p in parts]) for i in range(4))
    res = module_fk_all(L, l, legs, engine=engine)
    i, k = np.nonzero(res.valid)
    s = leg_sigma_min(L[i], l[i], res.poses[i, k])
    assert (s > 1e-2).sum() > 100
    assert not res.near_singular[i, k][s > 1e-2].any()
    if importlib.util.find_spec("flint"):
        cert = module_fk_all(L, l, legs, certify=True)
        sure = res.count_certain
        np.testing.assert_array_equal(res.valid.sum(-1)[sure], cert.count[sure])


def test_long_leg_clusters_are_measured_in_u():
    """count.long_leg_cluster_roots on made-up roots of a module with c = 1e8 (legs ~1e4 L):
    two real roots 1e-6 apart in u are a cluster (both flagged, the count uncertain), two 0.1
    apart are not, nor is a root with its mirror -Z; the roots of the w polynomial (Re w < c/2)
    keep the test of cluster_roots."""
    from shrm.modules.ups_ps_rps.count import cluster_roots, long_leg_cluster_roots

    c = 1e8
    def z(u):
        return np.sqrt(complex(c + u))

    base = [z(0.3), -z(0.3), z(-0.6), -z(-0.6), 1.5j, -1.5j]
    for du, want in ((1e-6, True), (0.1, False)):
        roots = np.array(base + [z(0.3 + du), -z(0.3 + du)] + [0.2 + 7.0j * (q + 1) for q in range(16)])
        valid = np.zeros(24, bool)
        valid[[0, 1, 2, 3]] = True
        cl = long_leg_cluster_roots(roots[None], valid[None], np.array([1.0]), np.array([c]))[0]
        assert cl[0] == want and cl[6] == want and cl[1] == want and cl[7] == want, du
        assert not cl[2] and not cl[3]
        np.testing.assert_array_equal(cl[4:6], cluster_roots(roots[None], valid[None], np.array([1.0]))[0, 4:6])


@pytest.mark.parametrize("legs", [[1e6, 1e6 + 0.2, 1e6 + 0.3], [3e5, 3e5 + 0.5, 3e5 - 0.25]])
def test_working_mode_of_unequal_long_legs(tmp_path, capsys, legs):
    """The working mode's continuation from home to unequal legs of ~1e6 m: a leg of 1e6 m rounds
    at 1.2e-10 m, above the default residual bound 1e-10 m, so no corrector step was accepted and
    ``shrm solve`` said the path "meets a singularity" with a smallest singular value of 1. Now
    the bound is raised to the legs' rounding level: exit 0, and both engines' working-mode
    checks put the solved pose on the working branch."""
    from shrm.modules.base import ON_BRANCH
    from shrm.modules.ups_ps_rps.module import UpsPsRps

    src = (EXAMPLES / "paper.toml").read_text()
    cfg = tmp_path / "long.toml"
    cfg.write_text(src.replace("legs = [1.10, 1.30, 1.40]", f"legs = [{legs[0]!r}, {legs[1]!r}, {legs[2]!r}]"))
    code = cli.main(["solve", str(cfg), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    w = json.loads(out)["modules"][0]["working"]
    pose = np.array([[w["Z"], w["beta"], w["lambda"]]])
    assert np.abs(np.sqrt(legs_squared(L0, l0, pose))[0] - legs).max() <= 4 * np.finfo(float).eps * max(legs)
    mod = UpsPsRps(L0, l0)
    for engine in ENGINES:
        assert mod.working_mode_codes(np.array([legs]), pose, engine=engine).tolist() == [ON_BRANCH], engine


def test_residual_bound_of_ordinary_legs_is_the_tolerance_to_the_bit():
    from shrm.modules.ups_ps_rps.working_mode import leg_residual_bound
    from shrm.tolerances import RESIDUAL_TOL_DEFAULT

    rng = np.random.default_rng(3)
    r0, r1 = rng.uniform(0.01, 7e3, (2, 2000, 3))
    got = leg_residual_bound(RESIDUAL_TOL_DEFAULT, r0, r1)
    assert np.array_equal(got, np.full(2000, RESIDUAL_TOL_DEFAULT))
    assert leg_residual_bound(RESIDUAL_TOL_DEFAULT, [[1e6] * 3], [[1e6] * 3])[0] > RESIDUAL_TOL_DEFAULT
