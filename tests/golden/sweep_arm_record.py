"""Record the golden outputs of the sweep evaluator and the arm functions of the paper's arm
(tests/golden/sweep_arm.npz) for the bit-for-bit test tests/test_sweep_arm_golden.py.

    .venv/bin/python tests/golden/sweep_arm_record.py

What it records, each under both engines: :func:`shrm.sweep.evaluate` of a small uniform
sample of examples/paper.toml and examples/paper_limits.toml over their sweep boxes (the
numpy continuation route, the compiled table route, and the compiled continuation route
without a box), with stiffness; :func:`shrm.modules.ups_ps_rps.geometry.arm_geometry`, ``arm_fk``,
``arm_fk_modules``, ``arm_velocity(_modules)``, ``deflection_maps(_modules)`` and
``arm_statics(_modules)`` of the paper's arm at its working poses and at perturbed poses.
The inputs are made from the examples and a fixed seed and stored beside the outputs.  The
bits depend on the CPU (tests/golden/record.py ``platform``): the file names the platform
it was recorded on.  Regenerate only in a commit of its own that says why the bits changed.
"""
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
TARGET = HERE / "sweep_arm.npz"
SEED = 20261223
N_SAMPLES = 40
N_ARMS = 12
CONFIGS = ("paper", "paper_limits")


def _config(name):
    from shrm.io.config import load_config

    return load_config(str(ROOT / "examples" / f"{name}.toml"))


def make_inputs():
    """The inputs of every case, as a dict of arrays."""
    from shrm.arm.solve import solve_arm
    from shrm.sweep.sampling import sample_chunk
    from shrm.sweep.settings import sweep_settings

    inp = {}
    for name in CONFIGS:
        cfg = _config(name)
        s = sweep_settings(cfg)
        inp[f"{name}/legs"] = sample_chunk(s.leg_min, s.leg_max, "uniform", 7, 0, N_SAMPLES, N_SAMPLES)
        inp[f"{name}/leg_min"], inp[f"{name}/leg_max"] = s.leg_min, s.leg_max
        inp[f"{name}/wrench"] = np.asarray(cfg.wrench, float)
    cfg = _config("paper")
    sol = solve_arm(cfg, engine="numpy")
    poses = np.asarray(sol.poses, float)
    rng = np.random.default_rng(SEED)
    batch = poses + rng.normal(0.0, 1.0, (N_ARMS,) + poses.shape) * np.array([0.02, 0.05, 0.05])
    inp["arm/poses"] = np.concatenate([poses[None], batch])
    inp["arm/L"] = np.array([m.L for m in cfg.modules], float)
    inp["arm/l"] = np.array([m.l for m in cfg.modules], float)
    inp["arm/rates"] = rng.uniform(-0.5, 0.5, inp["arm/poses"].shape)
    inp["arm/wrench"] = np.asarray(cfg.wrench, float)
    return inp


def _samples(prefix, s):
    """The arrays of an ArmSamples under ``prefix``."""
    names = ("poses", "status", "end_position", "end_rotation", "sigma_min", "cond", "k_trans_min", "k_rot_min",
             "deformation")
    out = {f"{prefix}/{k}": np.asarray(getattr(s, k)) for k in names}
    out[f"{prefix}/route"] = np.array(s.route)
    return out


def sweep_outputs(inp, engine):
    """evaluate() of both configs: with the box (both engines), and without it (numba)."""
    from shrm.arm.model import Arm
    from shrm.sweep.evaluator import evaluate

    out = {}
    for name in CONFIGS:
        arm = Arm.from_config(_config(name))
        legs, w = inp[f"{name}/legs"], inp[f"{name}/wrench"]
        box = (inp[f"{name}/leg_min"], inp[f"{name}/leg_max"])
        out.update(_samples(f"{engine}/sweep/{name}/box", evaluate(arm, legs, w, engine=engine, box=box)))
        out.update(_samples(f"{engine}/sweep/{name}/nostiff", evaluate(arm, legs, w, engine=engine, box=box,
                                                                       stiffness=False)))
        if engine == "numba":
            out.update(_samples(f"{engine}/sweep/{name}/nobox", evaluate(arm, legs, w, engine=engine)))
    return out


def arm_outputs(inp, engine):
    """The arm functions of the paper's arm at the poses of ``inp``."""
    import shrm
    from shrm.modules.ups_ps_rps.geometry import arm_geometry
    from shrm.arm.model import Arm
    from shrm.arm.statics import deflection_maps_modules
    from shrm.modules.ups_ps_rps.arm import deflection_maps

    arm = Arm.from_config(_config("paper"))
    P, L, l, rates, w = inp["arm/poses"], inp["arm/L"], inp["arm/l"], inp["arm/rates"], inp["arm/wrench"]
    legs = shrm.module_ik(L, l, P)
    p = f"{engine}/arm"
    out = {}
    g = arm_geometry(L, l, P)
    for k in ("base_joints", "platform_joints", "base_centers", "platform_centers", "base2world", "platform2world"):
        out[f"{p}/geometry/{k}"] = getattr(g, k)
    for tag, f in (("fk", shrm.arm_fk(P, engine=engine)), ("fk_modules", shrm.arm_fk_modules(arm, P, engine=engine))):
        out[f"{p}/{tag}/base2world"], out[f"{p}/{tag}/platform2world"] = f.base2world, f.platform2world
    for tag, v in (("velocity", shrm.arm_velocity(L, l, P, rates, engine=engine)),
                   ("velocity_modules", shrm.arm_velocity_modules(arm, P, rates, engine=engine))):
        for k in ("module_twists", "end_twist", "cond"):
            out[f"{p}/{tag}/{k}"] = getattr(v, k)
    for tag, m in (("maps", deflection_maps(L, l, P, engine=engine)),
                   ("maps_modules", deflection_maps_modules(arm, P, engine=engine))):
        out[f"{p}/{tag}/G"], out[f"{p}/{tag}/cond"] = m
    mat = arm.materials[0]
    for tag, st in (("statics", shrm.arm_statics(L, l, legs, P, w, E=mat["E"], S=mat["S"], EI=mat["EI"],
                                                 engine=engine)),
                    ("statics_modules", shrm.arm_statics_modules(arm, legs, P, w, engine=engine))):
        for k in ("G", "spring_stiffness", "forces", "deflections", "compliance", "stiffness", "deformation",
                  "cond"):
            out[f"{p}/{tag}/{k}"] = getattr(st, k)
    return out


def compute(inp, engine):
    """Every output of one engine."""
    return {**sweep_outputs(inp, engine), **arm_outputs(inp, engine)}


def main():
    sys.path.insert(0, str(HERE))
    from record import platform

    inp = make_inputs()
    data = {f"in/{k}": v for k, v in inp.items()}
    data["platform"] = np.array(platform())
    for engine in ("numba", "numpy"):
        data.update(compute(inp, engine))
    np.savez_compressed(TARGET, **data)
    print(f"wrote {TARGET} ({TARGET.stat().st_size / 1e3:.0f} kB, {len(data)} arrays)")


if __name__ == "__main__":
    main()
