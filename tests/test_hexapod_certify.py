"""The certified 6-UPS forward kinematics (shrm.modules.hexapod.certify, docs/hexapod-certify.md).

Approximate solutions come from an independent oracle, Bertini 2's total-degree homotopy on a
system built from strings (tests/hexapod_oracle.py), stored in tests/data/hexapod_certify_cases.npz
(Dietmaier's 40-real platform, 12 random general platforms, a planar and a semi-regular one);
one slow test reruns Bertini.  The fast engine ("midrad") is checked against the textbook
Krawczyk test in python-flint balls (engine "flint").
"""
import numpy as np
import pytest

from hexapod_oracle import DIETMAIER_BASE, DIETMAIER_LEGS, DIETMAIER_PLATFORM, load_cases, legs_of
from shrm.errors import ShrmError
from shrm.modules.hexapod.certify import certify_solutions

CASES = load_cases()
RANDOM = sorted(n for n in CASES if n.startswith("random"))

#: |Im| below this (pose coordinates, m and 1) makes an oracle solution real: the oracle's
#: heuristic, set independently of the certifier (Bertini's endpoints are accurate to ~1e-14)
ORACLE_REAL_TOL = 1e-8


def _oracle_real(q, p):
    return int(np.sum(np.max(np.abs(np.concatenate([q, p], 1).imag), 1) < ORACLE_REAL_TOL))


def _case(name):
    a, b, r, q, p = CASES[name]
    return a, b, r, (q, p)


def test_dietmaier_has_40_real_certified_poses_and_a_certain_count():
    # Dietmaier (1998): this platform has 40 real forward solutions
    res = certify_solutions(*_case("dietmaier"))
    assert (res.count, res.n_certified, res.count_certain) == (40, 40, True)
    assert res.quaternions.shape == (40, 4) and res.translations.shape == (40, 3)
    assert np.max(res.residual) < 1e-12
    np.testing.assert_allclose(legs_of(DIETMAIER_BASE, DIETMAIER_PLATFORM, res.quaternions[7], res.translations[7]),
                               DIETMAIER_LEGS, atol=1e-12)


@pytest.mark.parametrize("name", RANDOM)
def test_random_platforms_certify_40_distinct_with_the_oracles_real_count(name):
    a, b, r, (q, p) = _case(name)
    res = certify_solutions(a, b, r, (q, p))
    assert res.n_certified == 40 and res.count_certain
    assert set(res.status) <= {"real", "nonreal"}
    assert sorted(res.solution) == list(range(40))          # every approximation its own solution
    assert res.count == _oracle_real(q, p) >= 1              # legs made from a real pose
    assert np.max(res.residual) < 1e-12


def test_two_real_poses_near_a_fold_are_certified_apart():
    # random2 with leg 1 at 1e-8 m from a fold (tests/hexapod_oracle.py, NEAR_FOLD_LEG): two of
    # its 10 real poses lie ~1e-4 apart (Study coordinates); both are proven, disjoint
    a, b, r, (q, p) = _case("nearfold")
    res = certify_solutions(a, b, r, (q, p))
    assert (res.n_certified, res.count, res.count_certain) == (40, 10, True) and _oracle_real(q, p) == 10
    real = res.study[res.real]
    gap = np.abs(real[:, None] - real[None]).max(2) + np.eye(10)
    assert 1e-5 < gap.min() < 1e-3


def test_the_flint_reference_certifies_the_same_solutions():
    for name in ("dietmaier", "random2"):
        fast, ref = certify_solutions(*_case(name)), certify_solutions(*_case(name), engine="flint")
        assert (ref.count, ref.n_certified, ref.count_certain) == (fast.count, fast.n_certified, fast.count_certain)
        np.testing.assert_array_equal(ref.real, fast.real)
        # both boxes hold the same unique solution: they meet
        gap = np.max(np.abs(ref.study - fast.study), 1)
        assert np.all(gap <= ref.radius + fast.radius)


def test_a_planar_platform_is_certified():
    # base and platform joints coplanar (generic hexagons): still 40 finite solutions (Bertini)
    res = certify_solutions(*_case("planar"))
    assert res.n_certified == 40 and res.count_certain and res.count == _oracle_real(*_case("planar")[3])


def test_a_semi_regular_platform_certifies_what_it_gets_and_flags_the_count_uncertain():
    # 3-fold symmetric hexagons: Bertini finds only 28 finite solutions (the others leave to
    # infinity for this special geometry); all 28 are certified but 28 < 40 proves nothing
    a, b, r, (q, p) = _case("semiregular")
    res = certify_solutions(a, b, r, (q, p))
    assert len(q) == 28 and res.n_certified == 28 and not res.count_certain
    assert res.count == _oracle_real(q, p)


def test_an_invented_solution_fails_and_changes_nothing():
    a, b, r, (q, p) = _case("random0")
    rng = np.random.default_rng(5)
    fake_q, fake_p = rng.normal(size=(1, 4)) + 0j, rng.normal(size=(1, 3)) + 0j
    res = certify_solutions(a, b, r, (np.concatenate([q, fake_q]), np.concatenate([p, fake_p])))
    assert res.status[-1] == "failed" and res.solution[-1] == -1
    assert (res.n_certified, res.count, res.count_certain) == (40, _oracle_real(q, p), True)


def test_a_duplicated_solution_is_not_counted_twice():
    a, b, r, (q, p) = _case("dietmaier")
    # the same pose again, slightly off and with the quaternion's other sign and another scale
    q2 = np.concatenate([q, -3 * q[5:6] * (1 + 1e-9)])
    p2 = np.concatenate([p, p[5:6] + 1e-9])
    res = certify_solutions(a, b, r, (q2, p2))
    assert res.status[-1] == "duplicate" and res.solution[-1] == res.solution[5]
    assert (res.n_certified, res.count, res.count_certain) == (40, 40, True)


def test_a_missing_real_solution_makes_the_count_uncertain():
    a, b, r, (q, p) = _case("random2")
    real = np.flatnonzero(np.max(np.abs(np.concatenate([q, p], 1).imag), 1) < ORACLE_REAL_TOL)
    keep = np.setdiff1d(np.arange(40), real[:1])
    res = certify_solutions(a, b, r, (q[keep], p[keep]))
    assert (res.n_certified, res.count, res.count_certain) == (39, _oracle_real(q, p) - 1, False)


def test_a_missing_non_real_solution_is_restored_by_its_certified_conjugate():
    a, b, r, (q, p) = _case("random2")
    x = np.concatenate([q, p], 1)
    i = int(np.flatnonzero(np.max(np.abs(x.imag), 1) > ORACLE_REAL_TOL)[0])
    j = int(np.argmin(np.max(np.abs(x - np.conj(x[i])), 1)))       # its conjugate partner
    keep = np.setdiff1d(np.arange(40), [i])
    res = certify_solutions(a, b, r, (q[keep], p[keep]))
    assert (res.n_certified, res.count_certain) == (40, True)
    keep = np.setdiff1d(np.arange(40), [i, j])
    res = certify_solutions(a, b, r, (q[keep], p[keep]))
    assert (res.n_certified, res.count, res.count_certain) == (38, _oracle_real(q, p), False)


def test_a_real_solution_given_off_the_reals_is_still_certified_real():
    # real_seed = 0 sends every point to the complex box first; a real solution's complex box
    # meets the reals: no proof of non-reality, so the real-centred box decides (once, real)
    a, b, r, (q, p) = _case("random2")
    x = np.concatenate([q, p], 1)
    i = int(np.flatnonzero(np.max(np.abs(x.imag), 1) < ORACLE_REAL_TOL)[0])
    q2, p2 = q.copy(), p.copy()
    q2[i] += 1e-4j
    res = certify_solutions(a, b, r, (q2, p2), real_seed=0.0)
    assert res.status[i] == "real"
    assert (res.n_certified, res.count, res.count_certain) == (40, _oracle_real(q, p), True)


def test_real_parts_of_complex_solutions_cannot_make_real_ones():
    # real Newton from real points stays real: whatever it certifies is one of the real poses
    a, b, r, (q, p) = _case("random2")
    res = certify_solutions(a, b, r, (q.real + 0j, p.real + 0j))
    n_real = _oracle_real(q, p)
    assert res.count <= n_real and not res.count_certain and np.all(res.real)
    oracle = certify_solutions(a, b, r, (q, p))
    for qi, pi in zip(res.quaternions, res.translations):       # poses: the charts may differ
        gap = np.max(np.abs(oracle.quaternions - qi), 1) + np.max(np.abs(oracle.translations - pi), 1)
        assert np.min(gap) < 1e-9


def test_a_box_on_the_null_cone_is_not_a_pose():
    # N = e.e = 0 at e = (1, i, 0, 0): no pose there, whatever the test says of F
    from shrm.modules.hexapod.certify.krawczyk import norm_nonzero
    m = np.array([[1, 1j, 0, 0, 0, 0, 0, 0], [1, 0.5, 0, 0, 0, 0, 0, 0]])
    np.testing.assert_array_equal(norm_nonzero(m, np.array([1e-12, 1e-12])), [False, True])
    assert not norm_nonzero(m[1:] * 0 + [[1e-7, 0, 0, 0, 0, 0, 0, 0]], np.array([1e-6]))[0]


def test_overlapping_boxes_are_one_solution_only_with_a_proof():
    # boxes 0 and 1 overlap; 2 is apart.  With bounds that pass at every radius (a = c = h = 0)
    # the box about 1 holding both is certified: a duplicate; with failing bounds: unresolved
    from shrm.modules.hexapod.certify.boxes import Boxes, distinct
    mid = np.array([[0.0] * 8, [1e-6] + [0.0] * 7, [1.0] + [0.0] * 7]) + 0j
    zero, inf = np.zeros((3, 8)), np.full((3, 8), np.inf)
    for bound, want in ((zero, (-1, 0, -1)), (inf, (-1, -1, -1))):
        b = Boxes(mid, np.full(3, 1e-6), np.ones(3, bool), bound, bound, bound, np.arange(3))
        kept, dup, unres = distinct(b)
        assert list(kept) == [True, False, True] and tuple(dup) == want
        assert unres[1] == (bound is inf)


@pytest.mark.parametrize("name", ["random0", "random2", "random7", "planar"])
def test_mangled_approximations_never_overcount(name):
    # drop, duplicate, add random points, shuffle and perturb: the certified counts are lower
    # bounds of the oracle's, and the oracle's whenever the count is certain; every other trial
    # keeps all 40 (plus extras): then it must be certain
    a, b, r, (q, p) = _case(name)
    n_real, rng = _oracle_real(q, p), np.random.default_rng(11)
    for trial in range(12):
        extra = rng.choice(40, size=rng.integers(0, 6))
        idx = rng.permutation(np.concatenate([np.arange(40), extra])) if trial % 2 else \
            rng.choice(40, size=rng.integers(20, 45))
        qq, pp = q[idx] + 10.0 ** rng.uniform(-12, -5) * rng.normal(size=(len(idx), 4)), p[idx]
        junk = rng.normal(size=(rng.integers(0, 5), 4)) + 1j * rng.normal(size=(1, 4))
        qq, pp = np.concatenate([qq, junk]), np.concatenate([pp, rng.normal(size=(len(junk), 3)) + 0j])
        res = certify_solutions(a, b, r, (qq, pp))
        assert res.n_certified <= 40 and res.count <= n_real and len(res.study) == res.n_certified
        assert res.count == n_real if res.count_certain else res.n_certified < 40
        if trial % 2:
            assert res.count_certain


def test_rough_approximations_are_polished_and_certified():
    a, b, r, (q, p) = _case("random3")
    rng = np.random.default_rng(1)
    res = certify_solutions(a, b, r, (q + 1e-6 * rng.normal(size=q.shape), p + 1e-6 * rng.normal(size=p.shape)))
    assert (res.n_certified, res.count) == (40, _oracle_real(q, p))


def test_no_newton_leaves_rough_points_uncertified():
    # the proof does not rest on Newton: without it, points 1e-3 off fail (they are no proof)
    a, b, r, (q, p) = _case("random3")
    res = certify_solutions(a, b, r, (q + 1e-3, p), newton_steps=0)
    assert res.n_certified < 40 and not res.count_certain


def test_solutions_of_other_legs_fail():
    a, b, r, (q, p) = _case("random4")
    res = certify_solutions(a, b, r * 1.01, (q, p), newton_steps=0)
    assert res.n_certified == 0 and res.count == 0 and not res.count_certain


def test_the_certificate_is_invariant_under_a_power_of_two_scale():
    a, b, r, (q, p) = _case("random5")
    base = certify_solutions(a, b, r, (q, p))
    big = certify_solutions(a * 1024, b * 1024, r * 1024, (q, p * 1024))
    assert (big.count, big.n_certified, big.scale) == (base.count, base.n_certified, base.scale * 1024)
    np.testing.assert_array_equal(big.translations, base.translations * 1024)


def test_a_pose_at_half_a_turn_gets_a_chart_that_holds_it():
    # q = (0, 1, 0, 0): w = 0, outside the chart w = 1; the chart chosen must see every pose
    a, b = DIETMAIER_BASE, DIETMAIER_PLATFORM
    q, p = np.array([[0.0, 1.0, 0.0, 0.0]]), np.array([[0.1, 0.2, 1.5]])
    res = certify_solutions(a, b, legs_of(a, b, q[0], p[0]), (q, p))
    assert res.count == 1 and abs(res.chart @ q[0]) > 0
    np.testing.assert_allclose(np.abs(res.quaternions[0]), [0, 1, 0, 0], atol=1e-12)


def test_the_k7_array_form_equals_the_pair_form():
    a, b, r, (q, p) = _case("random6")
    r1, r2 = certify_solutions(a, b, r, (q, p)), certify_solutions(a, b, r, np.concatenate([q, p], 1))
    np.testing.assert_array_equal(r1.study, r2.study)


def test_empty_slots_fail_and_no_approximation_certifies_nothing():
    a, b, r, (q, p) = _case("random0")
    q2 = q.copy()
    q2[3] = np.nan                                  # a solver's empty slot
    res = certify_solutions(a, b, r, (q2, p))
    assert res.status[3] == "failed" and res.solution[3] == -1
    res = certify_solutions(a, b, r, (q[:0], p[:0]))
    assert (res.count, res.n_certified, res.count_certain, len(res.status)) == (0, 0, False, 0)


@pytest.mark.parametrize("args, match", [
    ((np.zeros((5, 3)), DIETMAIER_PLATFORM, DIETMAIER_LEGS), "base must have shape"),
    ((DIETMAIER_BASE, DIETMAIER_PLATFORM, -DIETMAIER_LEGS), "legs must be positive"),
    ((DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS * np.nan), "legs must be finite"),
])
def test_bad_platforms_get_one_clear_line(args, match):
    with pytest.raises(ShrmError, match=match):
        certify_solutions(*args, (np.ones((1, 4)), np.ones((1, 3))))


@pytest.mark.parametrize("approx, match", [
    ((np.ones((2, 4)), np.ones((3, 3))), "as many rows"),
    (np.ones((2, 6)), r"shape \(-1, 7\)"),
    ((np.zeros((1, 4)), np.ones((1, 3))), "nonzero quaternions"),
])
def test_bad_approximations_get_one_clear_line(approx, match):
    with pytest.raises(ShrmError, match=match):
        certify_solutions(DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS, approx)


@pytest.mark.parametrize("kw, match", [({"engine": "arb"}, "engine must be one of"),
                                       ({"newton_steps": -1}, "newton_steps must be"),
                                       ({"newton_steps": 2.5}, "newton_steps must be"),
                                       ({"real_seed": float("nan")}, "real_seed must be")])
def test_bad_options_are_refused(kw, match):
    with pytest.raises(ShrmError, match=match):
        certify_solutions(*_case("dietmaier"), **kw)


def test_unknown_keywords_are_refused():
    with pytest.raises(TypeError):
        certify_solutions(*_case("dietmaier"), tol=1e-9)


@pytest.mark.slow
def test_a_fresh_bertini_run_is_certified():
    pytest.importorskip("bertini")
    from hexapod_oracle import bertini_solve, random_platform
    a, b, r = random_platform(np.random.default_rng(77))
    q, p = bertini_solve(a, b, r, seed=3)
    res = certify_solutions(a, b, r, (q, p))
    assert res.n_certified == 40 and res.count_certain and res.count == _oracle_real(q, p)


def test_the_rounding_bound_holds_against_exact_ball_evaluation():
    # |fl(F) - F| <= HEXAPOD_CERTIFY_ROUNDING * |F|_abs and the same for J, F and J evaluated
    # from the exact float data and points in 256-bit balls (flint_reference.system, written apart)
    flint = pytest.importorskip("flint")
    from shrm.modules.hexapod.certify.evaluate import jacobian, residual
    from shrm.modules.hexapod.certify.flint_reference import system
    from shrm.modules.hexapod.certify.study import StudySystem
    from shrm.modules.hexapod.tolerances import HEXAPOD_CERTIFY_ROUNDING as MU
    a, b, r, _ = _case("random1")
    sy = StudySystem(a, b, r, np.array([1.0, 1.0, -1.0, 1.0]))
    x = np.random.default_rng(3).normal(size=(6, 8)) + 1j * np.random.default_rng(4).normal(size=(6, 8))
    F, Fa, J, Ja = residual(sy, x), residual(sy, x, True), jacobian(sy, x), jacobian(sy, x, True)
    worst = 0.0
    with flint.ctx.workprec(256):
        for k in range(len(x)):
            Fe, Je = system(flint, sy, [flint.acb(complex(z)) for z in x[k]])
            for i in range(8):
                err = abs(complex((Fe[i] - flint.acb(complex(F[k, i]))).mid()))
                worst = max(worst, err / Fa[k, i])
                for j in range(8):
                    e2 = abs(complex((Je[i][j] - flint.acb(complex(J[k, i, j]))).mid()))
                    worst = max(worst, e2 / Ja[k, i, j] if Ja[k, i, j] else e2)
    assert 0 < worst <= MU, worst
