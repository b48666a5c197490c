"""shrm.forward_dynamics: the motion under given leg forces (docs/dynamics.md, Forward dynamics):
on the constraint manifold at every sample, the energy balance at the integrator's order, the
inverse dynamics' forces along a path give the path back, the energies against the bodies'
poses alone (tests/dynamics_energy.py)."""
import numpy as np
import pytest

from dynamics_energy import energy
from shrm import forward_dynamics
from shrm.dynamics import inverse_dynamics
from shrm.errors import ShrmError
from shrm.tolerances import FORWARD_CLOSURE_MAX
from test_dynamics import _arm, _random_inertia, _trajectory
from test_dynamics_pinocchio import documented_inertia

#: 1.  RK4's global error is O(dt^4): halving the step divides the energy balance error by 16;
#: measured 16.0 (paper, free fall, docs/dynamics.md); the bound leaves room for the next order.
ORDER_RATIO_MIN = 12.0
#: m.  The inverse dynamics' forces along a cubic leg path (mixed arm, 0.04 s, dt 0.02 s): RK4's
#: error, measured 3e-10 m.
PATH_LEG_ERR = 1e-8
#: 1 (relative).  T and V against the bodies' poses (4th-order differences, step 1e-3 s):
#: measured 1e-12 (T), 1e-16 (V).
ENERGY_REL = 1e-9


def test_free_fall_stays_on_the_manifold_and_conserves_energy_at_fourth_order():
    """Paper arm, no leg forces (the legs slide freely), gravity only: conservative."""
    cfg, arm, legs0 = _arm("paper.toml")
    inert = documented_inertia(arm)
    errs = []
    for dt in (0.05, 0.025):
        res = forward_dynamics(arm, inert, legs0, np.zeros_like(legs0), None, (0.0, 0.1), dt=dt)
        assert res.closure_residual.max() <= FORWARD_CLOSURE_MAX
        assert np.all(res.work == 0.0) and res.kinetic[-1] > 1.0          # it falls
        errs.append(abs(res.energy_error[-1]))
    assert errs[0] / errs[1] >= ORDER_RATIO_MIN, errs


def test_inverse_dynamics_forces_give_the_path_back():
    """Mixed arm (both types), every body massive, load on: F(t) by the inverse dynamics of a
    cubic leg path; the forward motion from the path's start follows it."""
    cfg, arm, legs0 = _arm("mixed.toml")
    rng = np.random.default_rng(5)
    inert = _random_inertia(arm, rng)
    load = np.r_[cfg.force, cfg.torque]
    r, rd, rdd, pose_at = _trajectory(arm, legs0, rng, scale=0.3)
    F = lambda t, x, v: inverse_dynamics(arm, r(t), rd(t), rdd(t), inert, load=load, poses=pose_at(t)).leg_forces
    res = forward_dynamics(arm, inert, r(0), rd(0), F, (0.0, 0.04), dt=0.02, poses0=pose_at(0), load=load)
    err = max(np.abs(res.legs[k] - r(t)).max() for k, t in enumerate(res.t))
    assert err <= PATH_LEG_ERR, err
    assert np.abs(res.leg_forces - np.array([F(t, None, None) for t in res.t])).max() == 0.0
    assert np.abs(res.energy_error).max() <= 1e-6 * np.abs(res.work).max()


def test_energies_equal_those_of_the_bodies_poses():
    cfg, arm, legs0 = _arm("mixed.toml")
    rng = np.random.default_rng(6)
    inert = _random_inertia(arm, rng)
    rd0 = rng.normal(size=legs0.shape) * 0.3
    res = forward_dynamics(arm, inert, legs0, rd0, None, (0.0, 1e-3), dt=1e-3)
    p0 = res.poses[0]
    pose_at = lambda t: arm.per_module(lambda m, _, x, s: m.fk_track(x, s, tol=1e-15).poses, legs0 + rd0 * t, p0,
                                       tail=(arm.dof,))
    T, V = energy(arm, pose_at, 0.0, 1e-3, inert)
    assert abs(res.kinetic[0] - T) <= ENERGY_REL * T and abs(res.potential[0] - V) <= ENERGY_REL * abs(V)
    assert res.method == "rk4" and res.dt == 1e-3 and res.t.shape == (2,)


@pytest.mark.parametrize("kw, match", [
    (dict(leg_forces=lambda t, r, v: np.zeros(3)), r"forward_dynamics: leg_forces\(t, legs, leg_rates\) must return"),
    (dict(t_span=(1.0, 0.0)), r"forward_dynamics: t_span must be \(t0, t1\) with t1 > t0"),
    (dict(dt=0.0), r"forward_dynamics: t_span must be .* dt > 0"),
    (dict(inertia="heavy"), r"forward_dynamics: inertia must be a shrm.dynamics.ArmInertia"),
    (dict(legs0=np.ones((2, 4, 3))), r"forward_dynamics: legs0 and leg_rates0 must be one state"),
    (dict(leg_forces=np.zeros((4, 3))), r"forward_dynamics: leg_forces must be a function"),
    (dict(load=[1.0, 2.0]), r"forward_dynamics: load must have shape"),
])
def test_bad_input_is_one_line(kw, match):
    cfg, arm, legs0 = _arm("paper.toml")
    args = dict(inertia=documented_inertia(arm), legs0=legs0, leg_rates0=np.zeros_like(legs0), leg_forces=None,
                t_span=(0.0, 0.01), dt=0.01)
    args.update(kw)
    with pytest.raises(ShrmError, match=match) as e:
        forward_dynamics(arm, args.pop("inertia"), args.pop("legs0"), args.pop("leg_rates0"), args.pop("leg_forces"),
                         args.pop("t_span"), **args)
    assert "\n" not in str(e.value)


def test_a_failed_fk_stops_with_one_line(monkeypatch):
    """An FK that leaves the loops (here: poses off by 1e-9 in every coordinate) is caught at
    the evaluation, not integrated on."""
    cfg, arm, legs0 = _arm("paper.toml")
    cls = type(arm.modules[0])
    real = cls.fk_track
    def off(self, legs, start, **kw):      # converged by its own account, but off the loops
        out = real(self, legs, start, **kw)
        return type("R", (), dict(poses=np.asarray(out.poses) + 1e-9, converged=out.converged))()

    monkeypatch.setattr(cls, "fk_track", off)
    msg = r"forward_dynamics: the legs' FK fails at legs .*\(residual .* m\): the motion reaches a singular pose"
    with pytest.raises(ShrmError, match=msg) as e:
        forward_dynamics(arm, documented_inertia(arm), legs0, np.zeros_like(legs0), None, (0.0, 0.01), dt=0.01)
    assert "\n" not in str(e.value)


def test_a_refused_newton_step_stops_with_one_line(monkeypatch):
    """fk_track's own refusal (not converged: a singular pose, or a step to another branch)."""
    cfg, arm, legs0 = _arm("paper.toml")
    cls = type(arm.modules[0])
    real = cls.fk_track

    def refused(self, legs, start, **kw):
        out = real(self, legs, start, **kw)
        return type("R", (), dict(poses=out.poses, converged=np.zeros(np.shape(out.converged), bool)))()

    monkeypatch.setattr(cls, "fk_track", refused)
    with pytest.raises(ShrmError, match=r"forward_dynamics: the legs' FK fails at legs"):
        forward_dynamics(arm, documented_inertia(arm), legs0, np.zeros_like(legs0), None, (0.0, 0.01), dt=0.01)
