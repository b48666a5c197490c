"""Mesh-obstacle distances: shrm's numpy route (shrm.scene.mesh) against coal (FCL's successor,
PyPI ``coal``) on a torus of about 1 000 triangles; prints one markdown table.

    .venv/bin/python benchmarks/scene_mesh.py [--segments 30] [--repeats 15]

The body: ``--segments`` random leg segments (capsules of radius 0.03 m) near the torus, and 10
platform discs of radius 0.3 m (shrm only: coal has no disc; a flat cylinder is not the same
set).  shrm computes all segments in one vectorised call (:func:`shrm.scene.mesh.segments_vs_mesh`);
coal calls ``coal.distance`` once per capsule against the torus's BVH (OBBRSS), each with its
witness points.  Both give each capsule's distance; the largest difference over the capsules
that do not touch the mesh is printed (they should agree to rounding).  One thread, median of
``--repeats`` (min in brackets) after a warm-up; the load average is printed.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402

import numpy as np  # noqa: E402

from run import timed  # noqa: E402  ((median, min) s)


def torus(major=1.0, minor=0.3, nu=40, nv=12):
    """Vertices (nu nv, 3) and faces (2 nu nv, 3) of a torus about z (m)."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, nu, endpoint=False), np.linspace(0, 2 * np.pi, nv, endpoint=False),
                       indexing="ij")
    V = np.stack([(major + minor * np.cos(v)) * np.cos(u), (major + minor * np.cos(v)) * np.sin(u),
                  minor * np.sin(v)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a, b, c, d = i * nv + j, ((i + 1) % nu) * nv + j, ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V, F


def coal_route(V, F, a, b, r):
    import coal

    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(F), len(V))
    bvh.addVertices(np.ascontiguousarray(V, float))
    bvh.addTriangles(np.ascontiguousarray(F, np.int64))
    bvh.endModel()
    caps = []
    for p, q in zip(a, b):
        ax = q - p
        L = float(np.linalg.norm(ax))
        z = ax / L
        x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
        x /= np.linalg.norm(x)
        caps.append((coal.Capsule(r, L), coal.Transform3s(np.column_stack([x, np.cross(z, x), z]), 0.5 * (p + q))))
    eye = coal.Transform3s()

    def run():
        out = np.empty(len(caps))
        for k, (cap, tf) in enumerate(caps):
            req, res = coal.DistanceRequest(), coal.DistanceResult()
            out[k] = coal.distance(cap, tf, bvh, eye, req, res)
        return out
    return run


def main():
    from shrm.scene.mesh import Mesh, discs_vs_mesh, segments_vs_mesh

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--segments", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=15)
    args = ap.parse_args()
    V, F = torus()
    mesh = Mesh(V, F, "torus")
    rng = np.random.default_rng(0)
    a = rng.uniform(-1.6, 1.6, (args.segments, 3))
    b = a + 0.5 * rng.normal(size=a.shape)
    r = 0.03
    c = rng.uniform(-1.6, 1.6, (10, 3))
    z = rng.normal(size=c.shape)
    z /= np.linalg.norm(z, axis=1)[:, None]
    e1 = np.cross(z, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2, R = np.cross(z, e1), np.full(10, 0.3)
    cull = 0.52
    ours = lambda: segments_vs_mesh(mesh, a, b, cull)  # noqa: E731
    rows = [("shrm numpy, all segments in one call", *timed(ours, args.repeats))]
    rows.append(("shrm numpy, one segment", *timed(lambda: segments_vs_mesh(mesh, a[:1], b[:1], cull), args.repeats)))
    rows.append(("shrm numpy, 10 discs in one call",
                 *timed(lambda: discs_vs_mesh(mesh, c, z, e1, e2, R, cull), args.repeats)))
    diff = "-"
    try:
        run = coal_route(V, F, a, b, r)
        rows.append(("coal, one distance call per capsule", *timed(run, args.repeats)))
        x, f, slack, n, exact = segments_vs_mesh(mesh, a, b, np.inf)
        d = run()
        clear = (f - r > 1e-9) & (d > 1e-9)
        diff = f"{np.max(np.abs(f[clear] - r - d[clear])):.2e} over {clear.sum()} capsules"
    except ImportError:
        rows.append(("coal: not installed", np.nan, np.nan))
    print(f"torus of {len(mesh.faces)} triangles, {args.segments} capsules; load average "
          f"{os.getloadavg()[0]:.1f}; max |shrm - coal| {diff}\n")
    print("| route | ms per call (median) | (min) |\n|---|---|---|")
    for name, med, mn in rows:
        print(f"| {name} | {1e3 * med:.3f} | ({1e3 * mn:.3f}) |")  # (ms)


if __name__ == "__main__":
    main()
