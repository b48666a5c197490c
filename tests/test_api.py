"""The public API: engine choice (engine=, use_engine, results' engine), the Arm of module
objects against the array entry points, the config's module type, argument checks, and the
pinned list of public names."""
import inspect
import threading

import numpy as np
import pytest

import shrm
from conftest import EXAMPLES, random_modules, regular_modules
from shrm import Arm, UpsPsRps, use_engine
from shrm.conventions import rot_z
from shrm.engine import numba_available, resolve
from shrm.errors import ShrmError
from shrm.modules import MODULE_TYPES, ModuleType, module_type
from shrm.numerics.linalg import _solve, jacobian_condition

ENGINES = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))]
BOTH = ("numba", "numpy") if numba_available() else ("numpy",)


# --------------------------------------------------------------------------- engine choice
def test_use_engine_sets_the_default_and_nests():
    auto = "numba" if numba_available() else "numpy"
    assert resolve() == auto
    with use_engine("numpy"):
        assert resolve() == "numpy"
        assert resolve("auto") == auto  # an explicit engine wins over the context
        with use_engine("auto"):
            assert resolve() == auto
        assert resolve() == "numpy"
        with pytest.raises(RuntimeError):
            with use_engine("auto"):
                raise RuntimeError
        assert resolve() == "numpy"  # restored after an exception
    assert resolve() == auto
    for bad in ("fortran", None, 3):
        with pytest.raises(ShrmError, match="engine|name"):
            with use_engine(bad):
                pass


def test_use_engine_is_per_thread():
    seen = []
    with use_engine("numpy"):
        t = threading.Thread(target=lambda: seen.append(resolve(None)))
        t.start()
        t.join()
        assert resolve() == "numpy"
    assert seen == ["numba" if numba_available() else "numpy"]


def _paper_arm():
    L = np.array([1.1, 1.0, 0.9, 0.8])
    l = np.array([0.9, 0.8, 0.7, 0.6])
    sol = shrm.solve_arm(shrm.load_config(EXAMPLES / "paper.toml"), engine="numpy")
    return L, l, sol.legs, sol.poses, sol.rates, np.array(sol.config.wrench)


def _batched_calls():
    """(name, call(engine)) for every batched public function and the internal dispatchers."""
    L, l, legs, P, rates, W = _paper_arm()
    arm = Arm.alternating([UpsPsRps(a, b) for a, b in zip(L, l)])
    J = shrm.module_jacobian(L, l, P, engine="numpy")
    cfg = shrm.load_config(EXAMPLES / "paper.toml")
    return [
        ("module_fk_all", lambda e: shrm.module_fk_all(L, l, legs, engine=e)),
        ("module_fk_track", lambda e: shrm.module_fk_track(L, l, legs, P, engine=e)),
        ("arm_fk", lambda e: shrm.arm_fk(P, engine=e)),
        ("module_jacobian", lambda e: shrm.module_jacobian(L, l, P, engine=e)),
        ("arm_velocity", lambda e: shrm.arm_velocity(L, l, P, rates, engine=e)),
        ("forward_velocity", lambda e: shrm.forward_velocity(L, l, P, rates, engine=e)),
        ("inverse_velocity", lambda e: shrm.inverse_velocity(L, l, P, np.ones((4, 6)), engine=e)),
        ("arm_statics", lambda e: shrm.arm_statics(L, l, legs, P, W, engine=e)),
        ("deflection_maps", lambda e: shrm.deflection_maps(L, l, P, engine=e)),
        ("arm_fk_modules", lambda e: shrm.arm_fk_modules(arm, P, engine=e)),
        ("arm_velocity_modules", lambda e: shrm.arm_velocity_modules(arm, P, rates, engine=e)),
        ("arm_statics_modules", lambda e: shrm.arm_statics_modules(arm, legs, P, W, engine=e)),
        ("deflection_maps_modules", lambda e: shrm.deflection_maps_modules(arm, P, engine=e)),
        ("solve_arm", lambda e: shrm.solve_arm(cfg, engine=e)),
        ("_solve", lambda e: _solve(J, np.ones((4, 6, 2)), engine=e)),
        ("jacobian_condition", lambda e: jacobian_condition(J, engine=e)),
    ]


@pytest.mark.parametrize("name,call", _batched_calls(), ids=[c[0] for c in _batched_calls()])
def test_every_batched_function_takes_engine(name, call):
    out = {e: call(e) for e in BOTH}
    for e in BOTH:
        with use_engine(e):
            ctx = call(None)
        _assert_same(ctx, out[e])  # None means the context's engine
    with pytest.raises(ShrmError, match="engine"):
        call("fortran")


def _assert_same(a, b):
    """a and b hold the same arrays, bit for bit (results, tuples, arrays)."""
    if isinstance(a, tuple):
        for x, y in zip(a, b):
            _assert_same(x, y)
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b)
    else:
        for k in ("roots", "poses", "valid", "residual", "converged", "sigma_min", "base2world", "platform2world",
                  "module_twists", "end_twist", "cond", "G", "forces", "compliance", "stiffness", "deformation"):
            if hasattr(a, k):
                np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
        assert a.engine == b.engine


@pytest.mark.parametrize("engine", ENGINES)
def test_results_record_their_engine(engine):
    L, l, legs, P, rates, W = _paper_arm()
    assert shrm.module_fk_all(L, l, legs, engine=engine).engine == engine
    assert shrm.module_fk_track(L, l, legs, P, engine=engine).engine == engine
    assert shrm.arm_fk(P, engine=engine).engine == engine
    assert shrm.arm_velocity(L, l, P, rates, engine=engine).engine == engine
    assert shrm.arm_statics(L, l, legs, P, W, engine=engine).engine == engine
    assert shrm.solve_arm(shrm.load_config(EXAMPLES / "paper.toml"), engine=engine).engine == engine
    with use_engine(engine):
        assert shrm.module_fk_all(L, l, legs).engine == engine
    # out=: the result holds the given arrays and says which engine filled them
    other = "numpy" if engine == "numba" else BOTH[0]
    res = shrm.module_fk_all(L, l, legs, engine=other)
    got = shrm.module_fk_all(L, l, legs, engine=engine, out=res)
    assert got.engine == engine and got.roots is res.roots
    # the engine is no part of the tuples
    assert len(tuple(got)) == 4 and len(tuple(shrm.module_fk_track(L, l, legs, P, engine=engine))) == 2


# --------------------------------------------------------------------------- the Arm of module objects
def _random_arm(rng, n, twist_deg):
    L, l, P = regular_modules(rng, n)
    legs = shrm.module_ik(L, l, P)
    rates = rng.uniform(-0.5, 0.5, (n, 3))
    W = rng.uniform(-50, 50, 6)
    mat = {k: rng.uniform(a, b, n) for k, (a, b) in dict(E=(1e11, 3e11), S=(5e-4, 2e-3), EI=(1e4, 5e4)).items()}
    arm = Arm.alternating([UpsPsRps(a, b) for a, b in zip(L, l)], np.deg2rad(twist_deg),
                          [{k: float(v[i]) for k, v in mat.items()} for i in range(n)])
    return arm, L, l, legs, P, rates, W, mat


def _same_bits(a, b):
    np.testing.assert_array_equal(a, b)
    assert np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes()


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("n,twist_deg", [(1, 60.0), (3, 45.0), (6, -30.0), (11, 60.0)])
def test_arm_route_equals_array_route_bit_for_bit(rng, engine, n, twist_deg):
    arm, L, l, legs, P, rates, W, mat = _random_arm(rng, n, twist_deg)
    tw = np.deg2rad(twist_deg)
    a, b = shrm.arm_fk_modules(arm, P, engine=engine), shrm.arm_fk(P, tw, engine=engine)
    _same_bits(a.base2world, b.base2world)
    _same_bits(a.platform2world, b.platform2world)
    a, b = shrm.arm_velocity_modules(arm, P, rates, engine=engine), shrm.arm_velocity(L, l, P, rates, tw,
                                                                                       engine=engine)
    for k in ("module_twists", "end_twist", "cond"):
        _same_bits(getattr(a, k), getattr(b, k))
    a = shrm.arm_statics_modules(arm, legs, P, W, engine=engine)
    b = shrm.arm_statics(L, l, legs, P, W, tw, engine=engine, **mat)
    for k in ("G", "spring_stiffness", "forces", "deflections", "compliance", "stiffness", "deformation", "cond"):
        _same_bits(getattr(a, k), getattr(b, k))
    # batched poses (several configurations of one arm)
    P2 = np.stack([P, P[::-1] if n > 1 else P])
    _same_bits(shrm.arm_fk_modules(arm, P2, engine=engine).platform2world,
               shrm.arm_fk(P2, tw, engine=engine).platform2world)
    _same_bits(shrm.deflection_maps_modules(arm, P2, engine=engine)[0],
               shrm.deflection_maps(L, l, P2, tw, engine=engine)[0])


def _loop_frames(P, angles):
    """Frames by a plain loop of 4x4 products (no prefix products, no kernels)."""
    T = np.eye(4)
    bases, plats = [], []
    for p, a in zip(P, angles):
        Tw = np.eye(4)
        Tw[:3, :3] = rot_z(a)
        T = T @ Tw
        bases.append(T.copy())
        T = T @ UpsPsRps(1.0, 1.0).transform(p)
        plats.append(T.copy())
    return np.array(bases), np.array(plats)


@pytest.mark.parametrize("engine", ENGINES)
def test_arm_with_any_twist_angles_matches_a_loop_of_products(rng, engine):
    n = 9
    _, L, l, legs, P, rates, _, _ = _random_arm(rng, n, 60.0)
    angles = np.concatenate([[0.0], rng.uniform(-np.pi, np.pi, n - 1)])  # not alternating
    arm = Arm([UpsPsRps(a, b) for a, b in zip(L, l)], angles)
    fr = shrm.arm_fk_modules(arm, P, engine=engine)
    B, Pl = _loop_frames(P, angles)
    np.testing.assert_allclose(fr.base2world, B, rtol=0, atol=1e-13)
    np.testing.assert_allclose(fr.platform2world, Pl, rtol=0, atol=1e-13)
    assert fr.engine == engine
    # velocity: the end twist is the sum of the module twists carried to o_n in m_10
    v = shrm.arm_velocity_modules(arm, P, rates, engine=engine)
    R = fr.base2world[:, :3, :3]
    c = fr.platform2world[:, :3, 3]
    w = np.einsum("nij,nj->ni", R, v.module_twists[:, 3:])
    lin = np.einsum("nij,nj->ni", R, v.module_twists[:, :3]) + np.cross(w, c[-1] - c)
    np.testing.assert_allclose(v.end_twist, np.concatenate([lin.sum(0), w.sum(0)]), rtol=1e-12, atol=1e-12)


class _Other(UpsPsRps):
    """Another module type for the tests: the same module, a different class (so the arm groups
    its modules by type); the compiled frames do not know it."""

    type_name = "test-other"
    compiled_transform = False


@pytest.mark.parametrize("engine", ENGINES)
def test_arm_of_mixed_types_equals_one_type(rng, engine):
    arm, L, l, legs, P, rates, W, _ = _random_arm(rng, 7, 45.0)
    mixed = Arm([(_Other if k % 3 == 1 else UpsPsRps)(m.L, m.l) for k, m in enumerate(arm.modules)],
                arm.twist_angles, arm.materials)
    assert len(mixed.groups) == 2 and not mixed.compiled_transform
    ref = shrm.arm_statics_modules(arm, legs, P, W, engine=engine)
    got = shrm.arm_statics_modules(mixed, legs, P, W, engine=engine)
    for k in ("G", "spring_stiffness", "forces", "compliance", "cond"):
        np.testing.assert_allclose(getattr(got, k), getattr(ref, k), rtol=1e-12, atol=1e-15)
    _same_bits(mixed.jacobians(P, engine=engine), arm.jacobians(P, engine=engine))
    _same_bits(mixed.spring_stiffness(legs, P), arm.spring_stiffness(legs, P))
    # frames of a type the kernels do not know are the numpy product, under either engine
    _same_bits(shrm.arm_fk_modules(mixed, P, engine=engine).platform2world,
               shrm.arm_fk_modules(arm, P, engine="numpy").platform2world)


def test_arm_checks_its_parts():
    m = UpsPsRps(1.0, 0.8)
    with pytest.raises(ShrmError, match="at least one module"):
        Arm((), ())
    with pytest.raises(ShrmError, match="twist_angles must have shape"):
        Arm((m, m), (0.0,))
    with pytest.raises(ShrmError, match=r"twist_angles\[0\] must be 0"):
        Arm((m, m), (0.1, 0.2))
    with pytest.raises(ShrmError, match="ModuleType"):
        Arm((m, "module"), (0.0, 0.1))
    with pytest.raises(ShrmError, match=r"materials\[2\]"):
        Arm((m, m), (0.0, 0.1), ({}, {"E": -1.0}))
    with pytest.raises(ShrmError, match="positive"):
        UpsPsRps(-1.0, 0.8)
    arm = Arm.alternating([m, m, m])
    np.testing.assert_array_equal(arm.twist_angles, shrm.arm.fk.twist_angles(3))
    assert arm.materials[0] == shrm.conventions.PAPER_MATERIAL
    with pytest.raises(ShrmError, match=r"poses must have shape \(\.\.\., 3, 3\)"):
        shrm.arm_fk_modules(arm, np.zeros((2, 3)))


def test_module_object_is_a_thin_layer(rng):
    L, l, P = random_modules(rng, 5)
    m = UpsPsRps(float(L[0]), float(l[0]))
    assert isinstance(m, ModuleType) and m.dof == 3 and m.stroke_limits is None
    assert module_type("2-UPS/PS+RPS") is UpsPsRps and MODULE_TYPES["2-UPS/PS+RPS"] is UpsPsRps
    legs = m.ik(P[0])
    np.testing.assert_array_equal(legs, shrm.module_ik(L[0], l[0], P[0]))
    np.testing.assert_array_equal(m.fk_all(legs, engine="numpy").poses,
                                  shrm.module_fk_all(L[0], l[0], legs, engine="numpy").poses)
    np.testing.assert_array_equal(m.fk_track(legs, P[0], engine="numpy").poses,
                                  shrm.module_fk_track(L[0], l[0], legs, P[0], engine="numpy").poses)
    np.testing.assert_array_equal(m.jacobian(P[0], engine="numpy"),
                                  shrm.module_jacobian(L[0], l[0], P[0], engine="numpy"))
    T = m.transform(P[0])
    np.testing.assert_array_equal(T, shrm.arm_fk(P[:1], engine="numpy").platform2world[0])
    assert m.pose_distance(P[0], P[0]) == 0.0
    home = m.home_pose([1.1, 1.2, 1.3] * np.asarray(L[0]))
    assert home[1] == home[2] == 0.0
    s = UpsPsRps.stack([m, UpsPsRps(float(L[1]), float(l[1]))])
    np.testing.assert_array_equal(s.L, L[:2])
    np.testing.assert_array_equal(s.ik(P[:2]), shrm.module_ik(L[:2], l[:2], P[:2]))
    with pytest.raises(ShrmError, match="known: '2-UPS/PS\\+RPS'"):
        module_type("4-XYZ")


# --------------------------------------------------------------------------- config type key
GOOD = {"modules": [{"L": 1.0, "l": 0.8, "legs": [1.0, 1.1, 1.2]}, {"L": 0.9, "l": 0.7, "legs": [1.0, 1.0, 1.0]}]}


def test_config_type_key():
    cfg = shrm.parse_config(GOOD)
    assert cfg.type == "2-UPS/PS+RPS" and all(m.type == "2-UPS/PS+RPS" for m in cfg.modules)
    cfg = shrm.parse_config({**GOOD, "type": "2-UPS/PS+RPS"})
    assert [m.type for m in cfg.modules] == ["2-UPS/PS+RPS"] * 2
    mods = [dict(GOOD["modules"][0], type="2-UPS/PS+RPS"), GOOD["modules"][1]]
    assert [m.type for m in shrm.parse_config({"modules": mods}).modules] == ["2-UPS/PS+RPS"] * 2
    assert all(isinstance(m, UpsPsRps) for m in Arm.from_config(cfg).modules)
    with pytest.raises(ShrmError, match=r"^type: unknown module type '4-XYZ' \(known: '2-UPS/PS\+RPS', '3-RPS', '6-UPS'\)"):
        shrm.parse_config({**GOOD, "type": "4-XYZ"})
    mods = [GOOD["modules"][0], dict(GOOD["modules"][1], type="Stewart")]
    with pytest.raises(ShrmError, match=r"^modules\[2\]\.type: unknown module type 'Stewart'"):
        shrm.parse_config({"modules": mods})
    with pytest.raises(ShrmError, match=r"^type: expected a string"):
        shrm.parse_config({**GOOD, "type": 3})


def test_config_takes_tuples_and_numpy_values():
    data = {"twist_deg": np.float32(45.0), "load": {"force": np.array([1.0, 2.0, 3.0]), "torque": (0, 0, 1)},
            "modules": ({"L": np.float64(1.0), "l": np.int64(1), "legs": np.array([1.0, 1.1, 1.2]),
                         "rates": (0.1, 0.2, 0.3), "mode": np.int64(0)},)}
    cfg = shrm.parse_config(data)
    assert cfg.twist_deg == 45.0 and type(cfg.twist_deg) is float
    assert cfg.force == (1.0, 2.0, 3.0) and cfg.torque == (0.0, 0.0, 1.0)
    m = cfg.modules[0]
    assert (m.L, m.l, m.legs, m.rates, m.mode) == (1.0, 1.0, (1.0, 1.1, 1.2), (0.1, 0.2, 0.3), 0)
    assert all(type(x) is float for x in m.legs) and type(m.mode) is int
    for bad, match in ((dict(legs=np.ones((3, 1))), "legs: expected a list"), (dict(L=True), "L: expected a number"),
                       (dict(L=np.bool_(True)), "L: expected a number"), (dict(legs=(1.0, 1.0)), "legs")):
        with pytest.raises(ShrmError, match=match):
            shrm.parse_config({"modules": [dict(GOOD["modules"][0], **bad)]})


# --------------------------------------------------------------------------- argument checks
@pytest.mark.parametrize("call,match", [
    (lambda: shrm.module_ik(1.0, 0.8, [1.0, 0.0, 0.0, 0.0]), r"module_ik: poses must have shape \(\.\.\., 3\)"),
    (lambda: shrm.module_ik(1.0, 0.8, 1.0), r"module_ik: poses must have shape \(\.\.\., 3\), got \(\)"),
    (lambda: shrm.module_ik(-1.0, 0.8, [1.0, 0.0, 0.0]), "module_ik: L must be positive"),
    (lambda: shrm.module_ik(1.0, np.inf, [1.0, 0.0, 0.0]), "module_ik: l must be finite"),
    (lambda: shrm.arm_fk(np.zeros((0, 3))), "arm_fk: an arm needs at least one module"),
    (lambda: shrm.arm_fk(np.zeros(3)), r"arm_fk: poses must have shape \(\.\.\., n, 3\)"),
    (lambda: shrm.arm_fk(np.zeros((2, 4))), r"arm_fk: poses must have shape \(\.\.\., 3\)"),
    (lambda: shrm.arm_fk(np.ones((2, 3)), [0.1, 0.2]), "twist_angle must be a number"),
    (lambda: shrm.arm_velocity(1.0, 0.8, np.ones((2, 3)), np.full((2, 3), np.nan)), "arm_velocity: rates must be finite"),
    (lambda: shrm.arm_velocity(1.0, 0.8, np.ones((2, 3)), np.ones((3, 3))), "arm_velocity: batch shapes"),
    (lambda: shrm.arm_velocity([1.0, 0.0], 0.8, np.ones((2, 3)), np.ones((2, 3))), "arm_velocity: L must be positive"),
    (lambda: shrm.forward_velocity(1.0, 0.8, [1.0, np.nan, 0.0], [0.1, 0.1, 0.1]), "forward_velocity: poses must be finite"),
    (lambda: shrm.inverse_velocity(1.0, 0.8, [1.0, 0.0, 0.0], [0.1, 0.1, 0.1]), r"inverse_velocity: twists must have shape \(\.\.\., 6\)"),
    (lambda: shrm.module_jacobian(1.0, 0.8, [1.0, 0.0]), "module_jacobian: poses must have shape"),
    (lambda: shrm.arm_statics(1.0, 0.8, np.ones((2, 3)), np.ones((2, 3)), np.ones(5)), r"arm_statics: wrench must have shape \(\.\.\., 6\)"),
    (lambda: shrm.arm_statics(1.0, 0.8, -np.ones((2, 3)), np.ones((2, 3)), np.ones(6)), "arm_statics: legs must be positive"),
    (lambda: shrm.arm_statics(1.0, 0.8, np.ones((2, 3)), np.ones((2, 3)), np.ones(6), E=[1.0, np.nan]), "arm_statics: E must be finite"),
    (lambda: shrm.deflection_maps(1.0, 0.8, np.ones((0, 3))), "deflection_maps: an arm needs at least one module"),
    (lambda: shrm.spring_stiffness([1.0, 1.0], [1.0, 0.0, 0.0]), "spring_stiffness: legs must have shape"),
    (lambda: shrm.module_fk_track(1.0, 0.8, [1.2, 1.2, 1.2], np.ones((2, 3))), "module_fk_track: start"),
])
def test_bad_input_is_a_clear_error(call, match):
    with pytest.raises(ShrmError, match=match):
        call()


# --------------------------------------------------------------------------- public names
PUBLIC = [
    "Arm", "ArmConfig", "ArmFrames", "ArmIK", "ArmInertia", "ArmSolution", "ArmStatics", "ArmVelocity",
    "ForwardDynamics", "InverseDynamics", "MissingExtraError", "ModuleConfig", "ModuleFKResult",
    "ModuleTrackResult", "ModuleType", "NoRealModeError", "RedundantIK", "ShrmError", "SingularityError",
    "UpsPsRps", "arm_fk", "arm_fk_modules", "arm_ik", "arm_ik_redundant", "arm_statics",
    "arm_statics_modules", "arm_velocity", "arm_velocity_modules", "deflection_maps",
    "deflection_maps_modules", "follow_the_leader", "forward_dynamics", "forward_velocity", "inverse_dynamics", "inverse_velocity",
    "leg_jacobian", "load_config", "module_fk_all", "module_fk_track", "module_ik", "module_jacobian",
    "module_to_end", "open_map", "parse_config", "polynomial_roots", "solve_arm", "spring_stiffness",
    "use_engine",
]


def test_public_names_are_pinned():
    # adding or removing a public name is a deliberate act: change this list with it
    assert shrm.__all__ == PUBLIC == sorted(PUBLIC)
    assert all(hasattr(shrm, k) for k in PUBLIC)


def test_public_functions_reject_unknown_keywords():
    # python-control's habit: no public callable swallows a misspelt keyword (no **kwargs)
    for name in PUBLIC:
        obj = getattr(shrm, name)
        if inspect.isclass(obj) and issubclass(obj, BaseException):
            continue
        params = inspect.signature(obj).parameters.values()
        assert not any(p.kind is p.VAR_KEYWORD for p in params), name
    with pytest.raises(TypeError, match="twist"):
        shrm.arm_fk(np.ones((2, 3)), twist=0.5)  # renamed twist_angle, no alias
