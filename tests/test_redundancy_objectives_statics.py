"""The statics objectives of arm_ik_redundant (shrm.arm.redundancy.objectives_statics): each
gradient against central differences of its figure in the legs (the poses by each module's own
Newton, fk_track: independent of the objectives' pose differences and IK inversion), one solve
each that improves its measure and reaches the target (checked by the arm's exact FK), and a
config without a load refused in one line."""
import numpy as np
import pytest

import shrm
from shrm.arm.redundancy import arm_ik_redundant
from shrm.arm.redundancy.objectives_statics import EndDeflection, EndStiffness, LegForce, from_config
from shrm.arm.working_mode import working_modes
from shrm.cli import main
from shrm.errors import ShrmError

from conftest import EXAMPLES

PAPER = EXAMPLES / "paper_limits.toml"


def setup(name="paper_limits.toml"):
    cfg = shrm.load_config(EXAMPLES / name)
    return cfg, shrm.Arm.from_config(cfg)


def objectives(cfg):
    return [EndStiffness([0.0, 0.0, 1.0]), EndStiffness([1.0, -0.5, 0.2, 0.0, 0.0, 0.3]),
            from_config("deflection", cfg), from_config("leg_force", cfg), from_config("stiffness", cfg)]


def legs_fd(obj, arm, legs, poses, rel=1e-6):
    """d value / d legs (n, dof) by central differences, each module's pose by its fk_track."""
    g = np.zeros_like(legs)
    for k, m in enumerate(arm.modules):
        for j in range(m.dof):
            h = rel * float(m.size)
            vals = []
            for s in (h, -h):
                r = legs.copy()
                r[k, j] += s
                fk = m.fk_track(r[k], poses[k])
                assert np.all(fk.converged)
                q = poses.copy()
                q[k] = fk.poses
                vals.append(obj.value(arm, r, q))
            g[k, j] = (vals[0] - vals[1]) / (2 * h)
    return g


@pytest.mark.parametrize("name", ["paper_limits.toml", "rps3.toml"])
def test_gradient_matches_finite_differences(name):
    cfg, arm = setup(name)
    legs = np.asarray(arm.legs, float) * np.random.default_rng(3).uniform(0.95, 1.05, arm.legs.shape)
    poses = working_modes(arm, legs[None], "test")[0]
    for obj in objectives(cfg):
        g, fd = obj.gradient(arm, legs, poses), legs_fd(obj, arm, legs, poses)
        assert np.linalg.norm(g - fd) <= 1e-5 * np.linalg.norm(fd), obj.name
        if obj.name != "leg_force":  # (it lowers the p-norm, its measure is the max)
            assert obj.value(arm, legs, poses) == pytest.approx(
                np.log(obj.measure(arm, legs, poses)) * (-1 if obj.better == "higher" else 1), rel=1e-15)


def test_leg_force_measure_is_the_largest_leg_force():
    cfg, arm = setup()
    legs = np.asarray(arm.legs, float)
    poses = working_modes(arm, legs[None], "test")[0]
    st = shrm.arm.statics.arm_statics_modules(arm, legs, poses, cfg.wrench)
    top = np.abs(st.forces[:, :3]).max()   # the paper's module: its three actuated legs first
    obj = LegForce(cfg.wrench)
    assert obj.measure(arm, legs, poses) == top
    assert top <= np.exp(obj.value(arm, legs, poses)) <= (3 * arm.n) ** (1 / 16) * top
    defl = EndDeflection(cfg.wrench).measure(arm, legs, poses)
    assert defl == pytest.approx(np.linalg.norm((st.compliance @ np.asarray(cfg.wrench))[:3]), rel=1e-12)


@pytest.mark.parametrize("k", range(4))
def test_one_solve_improves_each_measure(k):
    cfg, arm = setup()
    obj = [EndStiffness([0.0, 0.0, 1.0]), from_config("deflection", cfg), from_config("leg_force", cfg),
           from_config("stiffness", cfg)][k]
    legs = np.asarray(arm.legs, float) * np.random.default_rng(k).uniform(0.9, 1.1, arm.legs.shape)
    target = shrm.arm_fk_modules(arm, working_modes(arm, legs[None], "test")[0]).platform2world[-1]
    res = arm_ik_redundant(arm, target, objectives=[(obj, 1.0, 0)], max_iter=4)
    assert res.ok, res.message
    b, a = res.before[obj.name], res.after[obj.name]
    assert a > b if obj.better == "higher" else a < b
    end = shrm.arm_fk_modules(arm, working_modes(arm, np.asarray(res.legs)[None], "test")[0]).platform2world[-1]
    assert np.linalg.norm(end[:3, 3] - target[:3, 3]) <= 1e-9
    assert np.linalg.norm(end[:3, :3] - target[:3, :3]) <= 1e-9


def test_priority_holds_across_units():
    """leg_force first, stiffness (N/m, 1e5 times larger numbers) second: the first must not get
    worse (with the figures themselves lowered, the stiffness outweighed the priority ratio)."""
    cfg, arm = setup()
    first, second = from_config("leg_force", cfg), EndStiffness([0.0, 0.0, 1.0])
    res = arm_ik_redundant(arm, np.array([1.0, 0.2, 4.0]), objectives=[(first, 1.0, 0), (second, 1.0, 1)])
    assert res.ok, res.message
    assert res.after["leg_force"] < res.before["leg_force"]


def test_by_name_needs_a_load_or_direction():
    cfg, arm = setup()
    for name, word in (("leg_force", "load"), ("deflection", "load"), ("stiffness", "direction")):
        with pytest.raises(ShrmError, match=word):
            arm_ik_redundant(arm, np.zeros(3), objectives=[name])
    with pytest.raises(ShrmError, match=r"missing key \[load\]"):
        from_config("leg_force", cfg.replace(force=(0.0, 0.0, 0.0)))
    with pytest.raises(ShrmError, match="direction"):
        EndStiffness([0.0, 0.0])


@pytest.mark.parametrize("objective, word", [("leg_force", r"missing key [load]"), ("deflection", "[load]"),
                                              ("stiffness", "stiffness=X,Y,Z"), ("stiffness=1,0", "stiffness=X,Y,Z")])
def test_cli_config_without_load_one_line(tmp_path, capsys, objective, word):
    text = PAPER.read_text().split("[load]")
    cfg = tmp_path / "noload.toml"
    cfg.write_text(text[0] + text[1][text[1].index("[[modules]]"):])
    assert main(["ik", str(cfg), "--target", "1", "0.2", "4", "--objective", objective]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and word in err[0], err
