"""The dynamics of an arm mixing dofs (examples/mixed_hexapod.toml: two 3-RPS modules under two
6-UPS hexapods) through its config (six legs' inertia for a hexapod), ``shrm dynamics`` (the
path CSV and the forces' CSV and JSON of each module's own legs) and the forward dynamics."""
import json
import tomllib

import numpy as np
import pytest

from conftest import ROOT
from shrm import forward_dynamics
from shrm.arm.model import Arm
from shrm.cli import main
from shrm.dynamics import inverse_dynamics
from shrm.dynamics.pathcsv import leg_motion
from shrm.errors import ShrmError
from shrm.io.config import load_config, parse_config as _parse
from shrm.tolerances import FORWARD_CLOSURE_MAX
from test_dynamics import _random_inertia
from test_dynamics_hexapod import _trajectory

MIXED = ROOT / "examples" / "mixed_hexapod.toml"
#: m.  The inverse dynamics' forces along a cubic leg path (0.02 s, one RK4 step): RK4's error
#: (O(dt^4)), measured 2.7e-9 m.
PATH_LEG_ERR = 1e-8

LEG = "{ cylinder_mass = 1.2, cylinder_center = 0.1, cylinder_inertia = [0.002, 0.0002], " \
      "piston_mass = 0.6, piston_center = 0.08, piston_inertia = [0.001, 0.0001] }"
INERTIA = f"""
[payload]
mass = 1.5
center = [0.0, 0.0, 0.05]
[inertia]
platform = {{ mass = 3.0, center = [0.0, 0.0, 0.01], inertia = [0.02, 0.02, 0.04] }}
legs = {LEG}
"""


def parse_config(text):
    return _parse(tomllib.loads(text))


def _config(tmp_path, extra=INERTIA, last=""):
    p = tmp_path / "mixed.toml"
    p.write_text(MIXED.read_text() + last + extra)
    return p


def test_a_hexapods_six_legs_in_the_config():
    """One table for every leg (3 or 6 of them), or a module's own list of six; a top-level list
    that fits one type only is one line naming the module."""
    cfg = parse_config(MIXED.read_text() + INERTIA)
    ai = cfg.arm_inertia()
    assert [len(m.legs) for m in ai.modules] == [3, 3, 6, 6] and ai.modules[3].legs[5].piston_mass == 0.6
    six = ", ".join(LEG.replace("1.2", f"{1 + k}") for k in range(6))
    own = parse_config(MIXED.read_text() + f"inertia = {{ legs = [{six}] }}\n").arm_inertia()
    assert [g.cylinder_mass for g in own.modules[3].legs] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    with pytest.raises(ShrmError, match=r"list of 3 tables .* got 6 for modules\[1\]; give that module its own"):
        parse_config(MIXED.read_text() + f"[inertia]\nlegs = [{six}]\n")


def _path_file(tmp_path, arm, legs0):
    """t_s, each module's own legs (3 or 6 columns), legs0 + 0.01 sin(3 t) (m), and its pose
    (the FK tracked from the working mode at legs0, sample by sample)."""
    t = np.linspace(0.0, 0.5, 6)
    legs = legs0 + 0.01 * np.sin(3 * t)[:, None, None]
    pose = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs0, tail=(arm.dof,), legwise_out=True)
    poses = []
    for lk in legs:
        pose = arm.per_module(lambda m, _, x, s: m.fk_track(x, s, tol=1e-15).poses, lk, pose, tail=(arm.dof,),
                              legwise_out=True)
        poses.append(pose)
    cols = [(i, j, f"m{i + 1}_{r}_m") for i, m in enumerate(arm.modules) for j, r in enumerate(m.leg_names)]
    pcols = [(i, j, f"m{i + 1}_{q}_{u}") for i, m in enumerate(arm.modules)
             for j, (q, u) in enumerate(zip(m.pose_names, m.pose_units))]
    head = ["t_s"] + [c for _, _, c in cols + pcols]
    rows = [",".join(head)] + [",".join(repr(float(x)) for x in [tk] + [lk[i, j] for i, j, _ in cols]
                                        + [pk[i, j] for i, j, _ in pcols]) for tk, lk, pk in zip(t, legs, poses)]
    p = tmp_path / "path.csv"
    p.write_text("\n".join(rows) + "\n")
    return p, t, legs, np.array(poses)


def test_shrm_dynamics_of_a_mixed_arm(tmp_path, capsys):
    """The CSV has each module's own legs' columns and constraint forces, the JSON each module's
    own lists; both are the inverse dynamics'."""
    cfgp = _config(tmp_path)
    cfg = load_config(cfgp)
    arm = Arm.from_config(cfg)
    p, t, legs, poses = _path_file(tmp_path, arm, np.array(arm.legs))
    out = tmp_path / "forces.csv"
    assert main(["dynamics", str(cfgp), "--path", str(p), "-o", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    rd, rdd = leg_motion(t, legs)
    ref = inverse_dynamics(arm, legs, rd, rdd, cfg.arm_inertia(), load=np.r_[cfg.force, cfg.torque], poses=poses)
    assert [len(x) for x in doc["leg_forces_N"][0]] == [3, 3, 6, 6]
    assert [len(x) for x in doc["constraint_forces"][0]] == [3, 3, 0, 0]
    assert doc["leg_forces_N"][4][0] == ref.leg_forces[4, 0, :3].tolist()
    assert doc["leg_forces_N"][4][3] == ref.leg_forces[4, 3].tolist()
    head, *rows = [r.split(",") for r in out.read_text().splitlines()]
    assert "m1_r3_force_N" in head and "m1_r4_force_N" not in head and "m4_u6_force_N" in head
    assert all(len(r) == len(head) for r in rows)
    assert [float(r[head.index("m4_u6_force_N")]) for r in rows] == ref.leg_forces[:, 3, 5].tolist()
    assert np.isfinite(ref.leg_forces[:, 3]).all() and np.abs(ref.part("inertia")[:, 3]).max() > 0.0


def test_forward_dynamics_of_a_mixed_arm_follows_the_inverse_dynamics_path():
    """The inverse dynamics' forces along a cubic leg path give the path back (one RK4 step), the
    padding stays NaN, the modules stay on their legs' FK."""
    cfg = load_config(MIXED)
    arm = Arm.from_config(cfg)
    rng = np.random.default_rng(5)
    inert = _random_inertia(arm, rng)
    load = np.r_[cfg.force, cfg.torque]
    r, rd, rdd, pose_at = _trajectory(arm, np.array(arm.legs), rng, scale=0.1)
    F = lambda t, x, v: inverse_dynamics(arm, r(t), rd(t), rdd(t), inert, load=load, poses=pose_at(t)).leg_forces
    res = forward_dynamics(arm, inert, r(0), rd(0), F, (0.0, 0.02), dt=0.02, poses0=pose_at(0), load=load)
    mask = arm.leg_mask
    err = max(np.abs(res.legs[k] - r(t))[mask].max() for k, t in enumerate(res.t))
    assert err <= PATH_LEG_ERR, err
    assert res.closure_residual.max() <= FORWARD_CLOSURE_MAX
    assert np.isnan(res.leg_accels[:, ~mask]).all() and np.isfinite(res.leg_accels[:, mask]).all()
    assert res.kinetic[-1] > 0.0 and np.abs(res.energy_error).max() <= 1e-6 * np.abs(res.work).max()
