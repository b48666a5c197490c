"""Record the golden outputs of both engines (tests/golden/golden.npz) for the bit-for-bit test.

    .venv/bin/python tests/golden/record.py            # writes tests/golden/golden.npz
    .venv/bin/python tests/golden/record.py --platform # writes tests/golden/golden-<platform>.npz

The inputs (about 10 000 modules, tracking starts, random arms at several twist angles) are
made here from a fixed seed and stored beside the outputs, so the test (test_golden.py) reads
them from the file and never depends on this generator.  Regenerate only in a commit of its
own that says why the bits changed.

The same code gives other bits on another CPU: numpy picks its SIMD loops (sin, cos, ...) by
the instruction sets it finds, and OpenBLAS its kernels by the core.  ``--platform`` records
the outputs of this machine (:func:`platform`) for the inputs already in golden.npz, outputs
only, into a file of its own; test_golden.py accepts the outputs of an engine when they equal,
bit for bit, those of one of the records.  Record a platform only from code whose bits the
existing records already pin (a landed commit, unchanged), in a commit of its own.
"""
import json
import pathlib
import subprocess
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
TARGET = HERE / "golden.npz"
SEED = 20261215


def _poses(rng, n, L, angle_deg, z_range):
    Z = L * rng.uniform(*z_range, n)
    b = np.deg2rad(rng.uniform(-angle_deg, angle_deg, n))
    lam = np.deg2rad(rng.uniform(-angle_deg, angle_deg, n))
    return np.stack([Z, b, lam], -1)


def make_inputs():
    """Inputs of every golden case, as a dict of arrays."""
    import shrm

    rng = np.random.default_rng(SEED)
    L_parts, l_parts, legs_parts = [], [], []

    def add(L, l, legs):
        L_parts.append(np.asarray(L, float))
        l_parts.append(np.asarray(l, float))
        legs_parts.append(np.asarray(legs, float))

    # random modules (the ranges of the round-trip tests), legs from IK
    n = 5000
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    add(L, l, shrm.module_ik(L, l, _poses(rng, n, L, 80, (0.3, 2.0))))
    # large angles (folds, near-singular modes)
    n = 1000
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    add(L, l, shrm.module_ik(L, l, _poses(rng, n, L, 175, (0.02, 2.0))))
    # r1 = r3 exactly (lambda = 0 gives it) and L = l
    n = 1500
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    p = _poses(rng, n, L, 80, (0.3, 2.0))
    legs = shrm.module_ik(L, l, p)
    legs[:, 2] = legs[:, 0]
    add(L, l, legs)
    n = 500
    L = rng.uniform(0.3, 2.0, n)
    add(L, L, shrm.module_ik(L, L, _poses(rng, n, L, 80, (0.3, 2.0))))
    # legs drawn at random (many without a real mode)
    n = 1000
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    add(L, l, L[:, None] * rng.uniform(0.1, 3.0, (n, 3)))
    # near the home pose (equal legs, tiny perturbations: clusters of roots)
    n = 996
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    r = L * rng.uniform(0.5, 2.5, n)
    legs = r[:, None] * (1 + rng.choice([0.0, 1e-9, 1e-6, 1e-3], (n, 1)) * rng.standard_normal((n, 3)))
    add(L, l, legs)
    # the paper's four modules (Table I)
    add([1.1, 1.0, 0.9, 0.8], [0.9, 0.8, 0.7, 0.6],
        [[1.10, 1.30, 1.40], [1.00, 1.20, 1.30], [1.20, 1.10, 1.00], [1.15, 1.25, 1.05]])
    fk_L, fk_l, fk_legs = np.concatenate(L_parts), np.concatenate(l_parts), np.concatenate(legs_parts)

    # tracking: legs of a pose, starts perturbed by 1e-3, 3e-2 and 0.3 (Z/L and rad)
    n = 10000
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    p = _poses(rng, n, L, 80, (0.3, 2.0))
    legs = shrm.module_ik(L, l, p)
    scale = rng.choice([1e-3, 3e-2, 0.3], n)
    d = scale[:, None] * rng.standard_normal((n, 3))
    d[:, 0] *= L
    tr = dict(tr_L=L, tr_l=l, tr_legs=legs, tr_start=p + d)

    # random arms: n modules, several twist angles, poses of well-conditioned modules
    arms = {}
    for k, (n_mod, twist_deg) in enumerate([(1, 60.0), (2, 45.0), (4, 60.0), (4, -30.0), (7, 20.0), (12, 60.0)]):
        A = 50
        L = rng.uniform(0.3, 2.0, (A, n_mod))
        l = L * rng.uniform(0.2, 1.2, (A, n_mod))
        P = _poses(rng, A * n_mod, L.reshape(-1), 40, (0.6, 1.6)).reshape(A, n_mod, 3)
        arms[f"arm{k}_L"] = L
        arms[f"arm{k}_l"] = l
        arms[f"arm{k}_poses"] = P
        arms[f"arm{k}_legs"] = shrm.module_ik(L, l, P)
        arms[f"arm{k}_rates"] = rng.uniform(-0.5, 0.5, (A, n_mod, 3))
        arms[f"arm{k}_wrench"] = rng.uniform(-50, 50, (A, 6))
        arms[f"arm{k}_twist"] = np.array(np.deg2rad(twist_deg))
        arms[f"arm{k}_E"] = rng.uniform(1e11, 3e11, (A, n_mod))
        arms[f"arm{k}_S"] = rng.uniform(5e-4, 2e-3, (A, n_mod))
        arms[f"arm{k}_EI"] = rng.uniform(1e4, 5e4, (A, n_mod))
    return dict(fk_L=fk_L, fk_l=fk_l, fk_legs=fk_legs, **tr, **arms)


def compute(inp, engine):
    """Every golden output of ``engine`` ("numba" or "numpy") for the inputs ``inp``."""
    import shrm

    out = {}
    fk = shrm.module_fk_all(inp["fk_L"], inp["fk_l"], inp["fk_legs"], engine=engine)
    out.update(fk_roots=fk.roots, fk_poses=fk.poses, fk_valid=fk.valid, fk_residual=fk.residual)
    for mi in (20, 1, 0):
        tr = shrm.module_fk_track(inp["tr_L"], inp["tr_l"], inp["tr_legs"], inp["tr_start"], max_iter=mi,
                                  engine=engine)
        out.update({f"tr{mi}_poses": tr.poses, f"tr{mi}_converged": tr.converged, f"tr{mi}_residual": tr.residual,
                    f"tr{mi}_sigma_min": tr.sigma_min})
    k = 0
    while f"arm{k}_L" in inp:
        g = {name: inp[f"arm{k}_{name}"] for name in ("L", "l", "poses", "legs", "rates", "wrench", "twist", "E",
                                                       "S", "EI")}
        tw = float(g["twist"])
        fr = shrm.arm_fk(g["poses"], tw, engine=engine)
        vel = shrm.arm_velocity(g["L"], g["l"], g["poses"], g["rates"], tw, engine=engine)
        st = shrm.arm_statics(g["L"], g["l"], g["legs"], g["poses"], g["wrench"], tw, E=g["E"], S=g["S"],
                              EI=g["EI"], engine=engine)
        J = shrm.module_jacobian(g["L"], g["l"], g["poses"], engine=engine)
        out.update({f"arm{k}_base2world": fr.base2world, f"arm{k}_platform2world": fr.platform2world,
                    f"arm{k}_module_twists": vel.module_twists, f"arm{k}_end_twist": vel.end_twist,
                    f"arm{k}_vcond": vel.cond, f"arm{k}_J": J})
        for name in ("G", "spring_stiffness", "forces", "deflections", "compliance", "stiffness", "deformation",
                     "cond"):
            out[f"arm{k}_st_{name}"] = getattr(st, name)
        k += 1
    return {f"{engine}/{key}": np.asarray(v) for key, v in out.items()}


def cli_outputs():
    """``shrm solve examples/paper.toml`` as JSON and as tables (the compiled engine)."""
    res = {}
    for key, extra in (("cli_json", ["--json"]), ("cli_text", [])):
        p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(ROOT / "examples" / "paper.toml"), *extra],
                           capture_output=True, text=True, check=True, cwd=ROOT)
        res[key] = np.array(p.stdout)
    json.loads(str(res["cli_json"]))
    return res


def platform():
    """What the bits depend on beyond the code: numpy's highest x86 SIMD level (X86_V2, V3, V4;
    else the machine) and OpenBLAS's core, e.g. "X86_V3-Haswell"."""
    import platform as _platform

    from numpy._core._multiarray_umath import __cpu_features__

    levels = sorted(k for k, v in __cpu_features__.items() if v and k.startswith("X86_V"))
    simd = levels[-1] if levels else _platform.machine()
    try:
        import threadpoolctl
    except ImportError:
        return simd
    cores = [i.get("architecture") or i.get("internal_api") for i in threadpoolctl.threadpool_info()
             if i.get("user_api") == "blas"]
    return "-".join([simd] + sorted(set(cores)))


def platform_target():
    """The record of this platform: tests/golden/golden-<platform>.npz."""
    return HERE / f"golden-{platform()}.npz"


def record_platform():
    """This machine's outputs of the inputs in golden.npz into :func:`platform_target`."""
    with np.load(TARGET) as z:
        inp = {k[3:]: z[k] for k in z.files if k.startswith("in/")}
    data = {"platform": np.array(platform())}
    for engine in ("numba", "numpy"):
        data.update(compute(inp, engine))
    data.update(cli_outputs())
    out = platform_target()
    np.savez_compressed(out, **data)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB, {len(data)} arrays)")


def main():
    if "--platform" in sys.argv[1:]:
        record_platform()
        return
    inp = make_inputs()
    data = {f"in/{k}": v for k, v in inp.items()}
    for engine in ("numba", "numpy"):
        data.update(compute(inp, engine))
    data.update(cli_outputs())
    np.savez_compressed(TARGET, **data)
    print(f"wrote {TARGET} ({TARGET.stat().st_size / 1e6:.1f} MB, {len(data)} arrays, "
          f"{inp['fk_L'].size} modules, {inp['tr_L'].size} tracking starts)")


if __name__ == "__main__":
    main()
