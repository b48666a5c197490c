"""Triangle-mesh obstacles (shrm.scene.mesh): the segment- and disc-triangle distances against an
independent minimisation (scipy's SLSQP over the two sets' parameters), the plate mesh of
examples/scenes/wall_hole_mesh.toml against the same plate as four boxes (test_scene's own
distance code), the gradient against finite differences, a solve with every clearance checked
by the boxes, the route choice, bad mesh files (one line, CLI exit 2), and the viewer's trace."""
import numpy as np
import pytest
from scipy.optimize import minimize

pytest.importorskip("trimesh")

import shrm  # noqa: E402
from shrm.arm.redundancy import arm_ik_redundant  # noqa: E402
from shrm.cli import main  # noqa: E402
from shrm.errors import ShrmError  # noqa: E402
from shrm.scene import ArmBody, Mesh, clearances, load_scene, parse_scene  # noqa: E402
from shrm.scene.mesh import discs_vs_mesh, segments_vs_mesh  # noqa: E402
from shrm.scene.mesh_distance import disc_triangle, segment_triangle  # noqa: E402

from conftest import EXAMPLES  # noqa: E402
from test_redundancy import arm_of, check_solution, targets  # noqa: E402
from test_scene import disc_clearance, fd_gradient, segment_clearance  # noqa: E402

SCENES = EXAMPLES / "scenes"
MESH_SCENE = load_scene(SCENES / "wall_hole_mesh.toml")
BOX_SCENE = load_scene(SCENES / "wall_hole.toml")            # the same plate as four boxes
PLATE = MESH_SCENE.obstacles[0]


def qp_distance(point_of, lo, hi, cons, starts):
    """Least |x(s) - y(s)| over parameters s in [lo, hi] with constraints ``cons`` (SLSQP)."""
    f = lambda s: np.sum((point_of(s)[0] - point_of(s)[1]) ** 2)  # noqa: E731
    best = np.inf
    for s0 in starts:
        r = minimize(f, s0, method="SLSQP", bounds=list(zip(lo, hi)), constraints=cons,
                     options={"ftol": 1e-16, "maxiter": 300})
        best = min(best, np.sqrt(max(r.fun, 0.0)))
    return best


def test_segment_triangle_equals_a_minimisation():
    rng = np.random.default_rng(1)
    for _ in range(16):
        p, q, A, B, C = (rng.normal(size=3) for _ in range(5))
        x, y, d, hit = segment_triangle(p, q, A, B, C)
        ref = qp_distance(lambda s: (p + s[0] * (q - p), A + s[1] * (B - A) + s[2] * (C - A)), [0, 0, 0], [1, 1, 1],
                          [{"type": "ineq", "fun": lambda s: 1 - s[1] - s[2]}], ([0.5, 0.3, 0.3], [0, 0, 0], [1, 0, 1]))
        assert abs(d - ref) < 1e-7 and abs(np.linalg.norm(x - y) - d) < 1e-12
        assert hit == (ref < 1e-7)


def test_disc_triangle_equals_a_minimisation():
    rng = np.random.default_rng(2)
    for _ in range(8):
        c, A, B, C = (rng.normal(size=3) for _ in range(4))
        z = rng.normal(size=3)
        z /= np.linalg.norm(z)
        e1 = np.cross(z, [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2, R = np.cross(z, e1), rng.uniform(0.2, 1.0)
        x, y, d, slack = disc_triangle(*(v[None] for v in (c, z, e1, e2)), np.array([R]), A[None], B[None], C[None])
        cons = [{"type": "ineq", "fun": lambda s: 1 - s[2] - s[3]},
                {"type": "ineq", "fun": lambda s: R * R - s[0] ** 2 - s[1] ** 2}]
        starts = ([0, 0, 0.3, 0.3], [0.5 * R, 0, 0, 1], [0, -0.5 * R, 1, 0])
        ref = qp_distance(lambda s: (c + s[0] * e1 + s[1] * e2, A + s[2] * (B - A) + s[3] * (C - A)),
                          [-R, -R, 0, 0], [R, R, 1, 1], cons, starts)
        assert d[0] - slack[0] <= ref + 1e-8 and d[0] >= ref - 1e-7 and slack[0] < 1e-8  # (SLSQP's tol)


def plate_inside(x):
    """The plate's material (z 2.75..2.85, |x - 0.35|, |y| <= 3.3, outside the hole of half side 1.3)."""
    u, v = abs(x[0] - 0.35), abs(x[1])
    return 2.75 < x[2] < 2.85 and max(u, v) < 3.3 and max(u, v) > 1.3


def test_plate_mesh_equals_the_boxes():
    rng = np.random.default_rng(3)
    a = rng.uniform([-4, -4, 2.2], [4, 4, 3.4], (40, 3))
    b = a + 0.5 * rng.normal(size=a.shape)
    x, f, slack, n, exact = segments_vs_mesh(PLATE, a, b, np.inf)
    assert exact.all() and (f > 0).sum() > 20 and (f <= 0).sum() > 3
    for k in range(len(a)):
        ref = min(segment_clearance(o, a[k], b[k], 0.0) for o in BOX_SCENE.obstacles)
        if ref > 1e-9:   # clear of the plate: the distance itself
            assert abs(f[k] - ref) < 1e-8
        else:            # crossing (0) or inside (minus its distance from the surface): <= 0
            assert f[k] <= 0 and (f[k] < 0) == (plate_inside(a[k]) and plate_inside(b[k]))
    c = rng.uniform([-2, -2, 2.3], [2, 2, 3.3], (6, 3))
    e1, e2, z = np.tile(np.eye(3), (6, 1, 1)).transpose(1, 0, 2)
    x, f, slack, n, exact = discs_vs_mesh(PLATE, c, z, e1, e2, np.full(6, 0.4), np.inf)
    for k in range(6):
        ref = min(disc_clearance(o, c[k], e1[k], e2[k], 0.4) for o in BOX_SCENE.obstacles)
        if ref > 1e-6:   # (SLSQP's point may leave the disc by ~1e-9: its value is not an upper bound)
            assert f[k] - slack[k] <= ref + 1e-8 and f[k] >= ref - 1e-6
        else:
            assert f[k] - slack[k] <= 1e-9


def test_inside_a_closed_mesh_only():
    a, b = np.array([[2.5, 0.0, 2.8]]), np.array([[2.6, 0.5, 2.79]])   # in the plate's material
    f_closed = segments_vs_mesh(PLATE, a, b, np.inf)[1]
    open_plate = Mesh(PLATE.vertices, PLATE.faces[1:])                  # one triangle off: no inside
    f_open = segments_vs_mesh(open_plate, a, b, np.inf)[1]
    assert PLATE.closed and not open_plate.closed
    assert abs(f_closed[0] + 0.04) < 1e-12 and abs(f_open[0] - 0.04) < 1e-12   # b is 0.04 m below the top


def test_crossing_normal_points_the_way_out():
    a = np.array([[2.5, 0.0, 2.8], [2.5, 0.0, 2.7]])
    b = np.array([[2.5, 0.0, 2.9], [2.5, 0.0, 2.86]])
    x, f, slack, n, exact = segments_vs_mesh(PLATE, a, b, np.inf)
    assert np.all(f == 0) and exact.all()
    # one end in the material: out through the top (+z); through the plate, b 0.01 m above: back down
    assert np.allclose(n, [[0, 0, 1], [0, 0, -1]])


def test_gradient_matches_finite_differences():
    arm, _ = arm_of("paper_limits.toml")
    body = ArmBody(arm, 0.03, 0.4)
    sol = shrm.solve_arm(shrm.load_config(EXAMPLES / "paper_limits.toml"))
    legs, poses = np.array(sol.legs), np.array(sol.poses)
    top = shrm.arm_fk_modules(arm, poses[None]).platform2world[0, 2, :3, 3]   # beside the third module
    plate = {"shape": "mesh", "file": "meshes/plate_hole.obj", "scale": 0.2, "rpy_deg": [60, 10, 0],
             "translation": list(top + [0.6, 0.1, 0])}
    scene = parse_scene({"margin": 0.02, "obstacles": [plate]}, "test", SCENES)
    c = clearances(body, scene, poses)
    ex = c.exact & (c.distance > 0) & (np.abs(c.gradient).sum((1, 2)) > 0)
    assert ex.sum() > 5
    fd = fd_gradient(arm, body, scene, legs, poses)
    assert np.abs(fd[ex] - c.gradient[ex]).max() < 1e-5 * max(1.0, np.abs(c.gradient).max())


def test_solved_in_the_mesh_scene_clear_by_the_boxes():
    arm, body = arm_of("paper_limits.toml", leg_radius=0.03, platform_radius=0.3)
    t = targets(arm, 2, seed=2)[0]          # its plain solution crosses the plate (clearance < 0)
    assert clearances(body, MESH_SCENE, shrm.arm_ik(arm, t, branch="working").poses).minimum < 0
    res = arm_ik_redundant(arm, t, scene=MESH_SCENE, body=body, objectives=["strokes"], max_iter=4)
    assert res.ok, res.message
    check_solution(arm, res, t, body, BOX_SCENE)           # every clearance >= margin - 1e-9, by the boxes
    with pytest.raises(ShrmError, match="method 'fast' does not handle mesh obstacles") as e:
        arm_ik_redundant(arm, t, scene=MESH_SCENE, body=body, method="fast", max_iter=1)
    assert "\n" not in str(e.value)


def test_transform_keys_and_stl(tmp_path):
    import trimesh

    trimesh.Trimesh(PLATE.vertices, PLATE.faces).export(tmp_path / "plate.stl")
    s = parse_scene({"obstacles": [{"shape": "mesh", "file": "plate.stl", "scale": 2.0, "rpy_deg": [0, 0, 90],
                                    "translation": [1, 2, 3]}]}, "t", tmp_path)
    m = s.obstacles[0]
    R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    want = 2.0 * PLATE.vertices @ R.T + [1, 2, 3]
    assert m.closed and len(m.faces) == 32 and s.has_mesh and not BOX_SCENE.has_mesh
    assert np.allclose(np.sort(m.vertices, 0), np.sort(want, 0), atol=1e-6)   # (STL stores float32)


@pytest.mark.parametrize("content, words", [
    (None, "no such mesh file"),
    (b"solid x\nthis is not an stl\x00\xff", "cannot read mesh"),
    (b"# no faces\nv 0 0 0\nv 1 0 0\n", "no triangles"),
    (b"v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n", "non-finite"),
])
def test_bad_mesh_file_one_line(tmp_path, capsys, content, words):
    name = "bad.stl" if content and content.startswith(b"solid") else "bad.obj"
    if content is not None:
        (tmp_path / name).write_bytes(content)
    scene = tmp_path / "scene.toml"
    scene.write_text(f'[[obstacles]]\nshape = "mesh"\nfile = "{name}"\n')
    with pytest.raises(ShrmError) as e:
        load_scene(scene)
    assert words in str(e.value) and "\n" not in str(e.value) and "obstacles[1]" in str(e.value)
    assert main(["ik", str(EXAMPLES / "paper_limits.toml"), "--target", "1", "0.2", "4", "--scene", str(scene)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and "Traceback" not in err


def test_missing_trimesh_names_the_extra(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "trimesh", None)
    with pytest.raises(ShrmError, match=r"need trimesh: pip install 'shrm\[scene\]'"):
        load_scene(SCENES / "wall_hole_mesh.toml")
    Mesh(PLATE.vertices, PLATE.faces)        # a mesh from arrays needs no trimesh


def test_viewer_draws_the_mesh():
    from shrm.viz.scene_layer import obstacle_traces

    (t,) = obstacle_traces(MESH_SCENE, (np.zeros(3), np.ones(3)))
    assert t["type"] == "mesh3d" and t["name"] == "obstacle 1 (mesh)" and len(t["i"]) == 32
    v = np.column_stack([t["x"], t["y"], t["z"]])
    assert np.abs(PLATE.signed_distance(v)[0]).max() < 1e-12
