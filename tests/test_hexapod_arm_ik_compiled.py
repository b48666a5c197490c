"""The compiled arm IK of 6-UPS arms (modules/hexapod/_arm_ik, ``Hexapod.kernels().arm_ik``)
against the numpy reference route (shrm.arm.ik.reference) on the four-hexapod arm of
examples/hexapods.toml with strokes: the same statuses and iterations, the legs and poses to
the prediction's finite-difference error, the same working-branch verdicts."""
import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import Arm, arm_fk_modules, arm_ik
from shrm.arm.ik.options import _entry, _compiled_constants
from shrm.arm.working_mode import working_modes
from shrm.engine import numba_available
from shrm.errors import ShrmError
from shrm.io.config import load_config
from shrm.tolerances import IK_POSITION_TOL_DEFAULT

needs_numba = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') is not installed")

#: the strokes (m) of the test arm: the example's legs are 0.29-0.32 m
STROKE = (0.26, 0.36)
#: m: the solvers' legs agree to this -- the compiled pose rates are analytic, the reference's
#: central differences (IK_PREDICTOR_FD_STEP), so a pose step's legs differ at ~1e-11 m
LEG_AGREEMENT = 1e-9


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    text = (EXAMPLES / "hexapods.toml").read_text().replace("twist_deg = 0.0", f"twist_deg = 0.0\nstroke = {list(STROKE)}")
    path = tmp_path_factory.mktemp("hexapod_ik") / "hexapods.toml"
    path.write_text(text)
    return Arm.from_config(load_config(path))


def _targets(arm, rng, k):
    """k end poses (k, 4, 4) of the arm at legs within +/- 5 % of its nominal ones, on their working modes."""
    legs = np.clip(arm.legs * rng.uniform(0.95, 1.05, (k,) + arm.legs.shape), *STROKE)
    return arm_fk_modules(arm, working_modes(arm, legs, "test")).platform2world[..., -1, :, :]


def _agree(a, b, arm):
    """The same statuses and branches; where the target is reached, the same iterations and legs
    within LEG_AGREEMENT."""
    assert np.array_equal(a.status, b.status)
    assert np.array_equal(a.other_branch, b.other_branch) and np.array_equal(a.restarted, b.restarted)
    ok = a.status == 0
    assert np.array_equal(a.iterations[ok], b.iterations[ok])
    assert np.abs(a.legs[ok] - b.legs[ok]).max(initial=0.0) < LEG_AGREEMENT
    tol = IK_POSITION_TOL_DEFAULT * np.mean(arm.sizes)
    assert (a.position_error[ok] <= tol).all() and (b.position_error[ok] <= tol).all()
    assert np.abs(a.sigma_min[ok] - b.sigma_min[ok]).max(initial=0.0) < 1e-9


@needs_numba
def test_the_type_has_a_compiled_arm_ik_that_serves_the_arm(arm):
    assert arm.modules[0].kernels().arm_ik is _entry(arm, "numba")
    assert _entry(arm, "numpy") is None


@needs_numba
def test_compiled_and_numpy_routes_agree_on_pose_and_point_targets(arm, rng):
    T = _targets(arm, rng, 3)
    a, b = (arm_ik(arm, T, engine=e) for e in ("numba", "numpy"))
    assert (a.status == 0).all() and a.engine == "numba"
    _agree(a, b, arm)
    pa, pb = (arm_ik(arm, T[:2, :3, 3] + [0.0, 0.02, 0.0], engine=e) for e in ("numba", "numpy"))
    _agree(pa, pb, arm)


@needs_numba
def test_an_unreachable_point_gets_the_numpy_status(arm):
    end = arm_fk_modules(arm, working_modes(arm, arm.legs[None], "test")).platform2world[0, -1]
    far = end[:3, 3] + [0.0, 0.0, 0.5]  # (0.5 m above: beyond the strokes' reach)
    a, b = (arm_ik(arm, far, max_iter=6, restart=False, engine=e) for e in ("numba", "numpy"))
    assert a.status != 0
    _agree(a, b, arm)


@needs_numba
def test_the_one_call_route_equals_the_checking_route(arm, rng):
    T = _targets(arm, rng, 2)
    arm_ik(arm, T[0], engine="numba")  # (the working modes at the nominal legs kept: the next call goes in one)
    one = [arm_ik(arm, t, engine="numba") for t in T]
    both = arm_ik(arm, np.array(T).reshape(2, 1, 4, 4), start=np.array(arm.legs)[None].repeat(2, 0)[:, None],
                  engine="numba")  # (a start per target: the checking route)
    for k in range(2):
        assert np.array_equal(one[k].legs, both.legs[k, 0]) and one[k].status == both.status[k, 0]


@needs_numba
def test_the_compiled_branch_check_equals_the_types_working_mode_codes(arm, rng):
    T = _targets(arm, rng, 1)
    r = arm_ik(arm, T, engine="numba")
    legs, poses = np.array(r.legs), np.array(r.poses)
    poses[0, 2, 3] += 1e-3  # module 3's pose moved off its working mode (1 mrad)
    entry = _entry(arm, "numba")
    info = np.zeros((1, 6))
    other = entry.check_branch(_compiled_constants(arm, entry), legs, poses, info)
    codes = arm.modules[0].working_mode_codes(legs[0], poses[0], engine="numpy")
    assert np.array_equal(other[0], codes != 0) and other[0].tolist() == [False, False, True, False]
    assert info[0, 0] == 5  # OTHER_BRANCH


@needs_numba
def test_start_poses_that_do_not_track_are_refused_as_by_numpy(arm, rng):
    T = _targets(arm, rng, 1)
    bad = np.array(working_modes(arm, arm.legs[None], "test")[0])
    bad[1, 2] += 0.2  # module 2's platform 0.2 m off: Newton lands on no pose near it
    for e in ("numba", "numpy"):
        with pytest.raises(ShrmError, match="start_poses.*module 2"):
            arm_ik(arm, T[0], start_poses=bad, engine=e)


@needs_numba
def test_the_gram_sigma_min_equals_numpys_svd_even_at_a_double_smallest_singular_value(rng):
    from hexapod_fixtures import random_poses
    from shrm.modules.hexapod._kernels.track import _gram_sigma_min, _sigma_min
    from shrm.modules.hexapod.jacobian import leg_sigma_min, module_jacobian

    m = _module()
    x = np.concatenate([[[0.0, 0.0, 0.27, 0.0, 0.0, 0.0]], random_poses(rng, 5, 0.27, tilt=0.15, shift=0.03)])
    J = module_jacobian(m.base, m.platform, x)  # (the home pose x[0]: sigma_min is double there, by symmetry)
    M, d = np.empty((6, 6)), np.empty(6)
    gram = np.array([_gram_sigma_min(np.ascontiguousarray(j), m.size, M, d) for j in J])
    assert (gram > 0).all()  # (the Gram route serves the example's design: trace / sigma_min**2 ~ 20)
    assert np.abs(gram - leg_sigma_min(m.base, m.platform, m.size, x)).max() < 1e-13
    bad = np.array(J[1])
    bad[:, 5] = bad[:, 4] * (1 + 1e-9)  # nearly singular: the Gram route declines, the SVD answers
    assert _gram_sigma_min(bad, m.size, M, d) == -1.0
    Js = bad.copy()
    Js[:, 3:] /= m.size
    assert abs(_sigma_min(bad, m.size, M, d) - np.linalg.svd(Js, compute_uv=False)[-1]) < 1e-15


def _module():
    from shrm.modules.hexapod.geometry import semi_regular
    from shrm.modules.hexapod.module import Hexapod

    return Hexapod(base=semi_regular(0.20, 12.0), platform=semi_regular(0.15, 12.0, platform=True))
