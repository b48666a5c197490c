"""Working mode: continuation from home, pose hint, index; singular paths are reported."""
import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import load_config, module_ik, solve_arm
from shrm.errors import ShrmError, SingularityError
from shrm.modules.ups_ps_rps.fk_all import module_modes
from shrm.modules.ups_ps_rps.working_mode import choose_mode, continuation, home_pose


def test_home_pose_is_a_mode_and_continuation_stays_there():
    L, l = 1.0, 0.8
    x, legs = home_pose(L, l, [1.1, 1.2, 1.3])
    np.testing.assert_allclose(module_ik(L, l, x), legs, atol=1e-14)
    pose, info = continuation(L, l, legs)
    np.testing.assert_allclose(pose, x, atol=1e-12)


def test_home_pose_batch_and_its_error():
    L, l = np.array([1.0, 1.2]), np.array([0.8, 0.7])
    legs = np.array([[1.1, 1.2, 1.3], [0.9, 1.0, 1.4]])
    x, r = home_pose(L, l, legs)
    for k in range(2):
        xk, rk = home_pose(L[k], l[k], legs[k])
        np.testing.assert_array_equal(x[k], xk)
        np.testing.assert_array_equal(r[k], rk)
    np.testing.assert_allclose(r, np.repeat(legs.mean(-1, keepdims=True), 3, -1), rtol=1e-15)
    np.testing.assert_allclose(module_ik(L, l, x), r, rtol=1e-14)
    legs[1] = 0.3  # r_bar = 0.3 m <= |L - l| = 0.5 m
    with pytest.raises(ShrmError, match="module 2: home pose does not exist"):
        home_pose(L, l, legs, where=["module 1", "module 2"])


def test_continuation_follows_the_branch_through_a_pose_path():
    # a path of poses from home; its leg lengths' straight segment ends on the same branch
    L, l = 1.0, 0.8
    target = np.array([1.05, 0.25, -0.3])
    legs = module_ik(L, l, target)
    pose, info = continuation(L, l, legs)
    np.testing.assert_allclose(pose, target, atol=1e-9)
    assert info["sigma_min"] > 0.1


def test_paper_example_working_modes():
    sol = solve_arm(load_config(EXAMPLES / "paper.toml"))
    for ms in sol.modules:
        assert ms.how == "continuation"
        Z, b, lam = ms.working
        assert Z > 0 and abs(b) < np.deg2rad(30) and abs(lam) < np.deg2rad(30)
        # it is the mode reached from home: the largest-Z mode of these modules
        assert ms.working_index == len(ms.modes) - 1


def test_singular_path_is_reported():
    # r_bar <= |L - l|: no home pose
    with pytest.raises(ShrmError, match="home pose"):
        continuation(1.0, 0.2, [0.5, 0.5, 0.5])
    # legs found by a random search (seed 3, L = 1, l = 0.8) whose straight path from home
    # folds: the home branch turns back at 73 % of the way, where the leg Jacobian is singular
    L, l, legs = 1.0, 0.8, [1.6599155144732247, 0.5455190114937067, 1.5604476434834353]
    with pytest.raises(SingularityError, match="module 2") as e:
        continuation(L, l, legs, where="module 2")
    assert 0.5 < e.value.fraction < 0.9 and e.value.sigma_min < 1e-3
    # independent witness: the modes at these legs exist (4 of them), the path is the problem
    _, modes, _ = module_modes(L, l, legs)
    assert len(modes) == 4


def test_hint_and_index():
    L, l, legs = 1.1, 0.9, [1.1, 1.3, 1.4]
    _, modes, _ = module_modes(L, l, legs)
    k, m = choose_mode(modes, L, how="pose_hint", pose=modes[2] + 0.01)
    assert k == 2
    k, m = choose_mode(modes, L, how="index", index=0)
    np.testing.assert_array_equal(m, modes[0])
    with pytest.raises(ShrmError, match="out of range"):
        choose_mode(modes, L, how="index", index=len(modes))


def _module(L, l, legs, **kw):
    from shrm.io.config import ModuleConfig
    from shrm.modules import UpsPsRps
    return ModuleConfig(module=UpsPsRps(L, l), legs=tuple(legs), **kw)


FOLD = (1.0, 0.8, [1.6599155144732247, 0.5455190114937067, 1.5604476434834353])  # the path folds (above)
NO_MODE = (1.0, 0.8, [0.05, 3.0, 0.05])  # admits no real mode


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_batched_solve_is_the_module_loop(engine):
    """solve_modules (one fk call, one continuation) gives each module the bits it gets alone."""
    from shrm.arm.solve import solve_modules
    from shrm.engine import numba_available
    if engine == "numba" and not numba_available():
        pytest.skip("numba (extra 'fast') not installed")
    cfg = load_config(EXAMPLES / "paper.toml")
    mods = list(cfg.modules) + [_module(1.0, 0.8, [1.1, 1.2, 1.25], mode=0),
                                _module(1.0, 0.8, [1.1, 1.2, 1.25], pose_hint=(1.0, 0.1, 0.0))]
    batch = solve_modules(mods, engine=engine)
    for k, m in enumerate(mods):
        alone = solve_modules([m], engine=engine, first_index=k + 1)[0]
        assert batch[k].index == alone.index == k + 1
        assert batch[k].working_index == alone.working_index and batch[k].how == alone.how
        assert batch[k].info == alone.info
        for name in ("roots", "modes", "residuals", "near_singular"):
            np.testing.assert_array_equal(getattr(batch[k], name), getattr(alone, name))


@pytest.mark.parametrize("bad, message", [
    ([FOLD, NO_MODE], "module 2: the path from the home pose"),
    ([NO_MODE, FOLD], "module 2: leg lengths .* admit no real assembly mode"),
    ([(1.0, 0.8, [1.1, 1.2, 1.25], 99), FOLD], "module 2: mode index 99 out of range"),
    ([FOLD, (1.0, 0.8, [1.1, 1.2, 1.25], 99)], "module 2: the path from the home pose"),
])
def test_batched_solve_reports_the_first_failing_module(bad, message):
    """Errors of the batched solve are those of a module-by-module loop: the first module in order."""
    from shrm.arm.solve import solve_modules
    def make(b):
        return _module(*b[:3], mode=b[3]) if len(b) > 3 else _module(*b)

    good = _module(1.0, 0.8, [1.1, 1.2, 1.25])
    with pytest.raises(ShrmError, match=message):
        solve_modules([good] + [make(b) for b in bad] + [good])
    # with the first bad module replaced by a good one, the second one is reported
    with pytest.raises(ShrmError, match="module 3"):
        solve_modules([good, good, make(bad[1]), good])
