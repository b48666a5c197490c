"""The fast route's pair culling and coarse-first searches (shrm.arm.redundancy._kernels.pairs):
the plane bound of a disc is a lower bound of the clearance (against the tests' own sampled
distances) and tight where it should be; the coarse first search changes no clearance below the
influence distance (the ones the iteration uses) and keeps the others lower bounds."""
import numpy as np

from shrm.arm.redundancy._kernels import shapes as SH
from shrm.arm.redundancy._kernels.pairs import _plane_gap, pair_clearances

from test_redundancy_fast import mixed_run


def _frame(rng):
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    e1 = np.cross(n, rng.normal(size=3))
    e1 /= np.linalg.norm(e1)
    return n, e1, np.cross(n, e1)


def _disc_row(c, n, e1, e2, R):
    row = np.zeros(SH.ROW)
    row[SH.KIND], row[SH.RAD] = SH.DISC, R
    row[SH.P:SH.P + 3], row[SH.Q:SH.Q + 3], row[SH.E1:SH.E1 + 3], row[SH.E2:SH.E2 + 3] = c, n, e1, e2
    return row


def _to_disc(x, c, n, R):
    """Distances (m) of points x (..., 3) from the disc (centre c, unit normal n, radius R): the
    in-plane part clamped to the radius, then the Euclidean distance."""
    w = x - c
    h = w @ n
    p = w - h[..., None] * n
    rho = np.linalg.norm(p, axis=-1)
    f = np.where(rho > R, R / np.maximum(rho, 1e-300), 1.0)
    return np.linalg.norm(w - f[..., None] * p, axis=-1)


def _disc_points(c, e1, e2, R, k=60):
    r, t = np.meshgrid(np.linspace(0, R, k), np.linspace(0, 2 * np.pi, 3 * k, endpoint=False))
    return c + (r * np.cos(t))[..., None] * e1 + (r * np.sin(t))[..., None] * e2


def test_plane_gap_is_a_lower_bound():
    rng = np.random.default_rng(3)
    S = 1
    hits = 0
    for _ in range(150):
        (n1, a1, b1), (n2, a2, b2) = _frame(rng), _frame(rng)
        c1, c2 = rng.normal(size=3) * 0.3, rng.normal(size=3) * 0.3
        R1, R2 = rng.uniform(0.05, 0.4, 2)
        D = np.array([_disc_row(c1, n1, a1, b1, R1), _disc_row(c2, n2, a2, b2, R2)])
        SA, SB = rng.normal(size=(1, 3)) * 0.4, rng.normal(size=(1, 3)) * 0.4
        srad = np.array([0.02])
        # two discs (primitives S and S + 1)
        g = _plane_gap(S, S + 1, False, S, SA, SB, srad, D, (0.0, 0.0, 0.0), 0.0)
        true_dd = min(_to_disc(_disc_points(c2, a2, b2, R2), c1, n1, R1).min(),
                      _to_disc(_disc_points(c1, a1, b1, R1), c2, n2, R2).min())
        assert g <= true_dd + 1e-12
        # a segment (primitive 0) against disc S + 1
        g = _plane_gap(0, S + 1, False, S, SA, SB, srad, D, (0.0, 0.0, 0.0), 0.0)
        seg = SA[0] + np.linspace(0, 1, 4001)[:, None] * (SB[0] - SA[0])
        assert g <= _to_disc(seg, c2, n2, R2).min() - srad[0] + 1e-12
        # a disc against an obstacle's bounding sphere (centre cs, radius rs)
        cs, rs = rng.normal(size=3) * 0.5, rng.uniform(0.01, 0.3)
        g = _plane_gap(S, 0, True, S, SA, SB, srad, D, tuple(cs), rs)
        assert g <= np.linalg.norm(_disc_points(c1, a1, b1, R1) - cs, axis=-1).min() - rs + 1e-12
        hits += g > 0
    assert hits > 10   # (the bound is informative in many of the draws)


def test_plane_gap_is_tight_for_stacked_and_tilted_discs():
    z = np.array([0.0, 0.0, 1.0])
    x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    one = (np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1))
    for h, phi, R in ((0.5, 0.0, 0.3), (0.5, 0.3, 0.3), (0.4, 0.6, 0.2)):
        # disc b at height h above disc a (radius 0.6, larger: b's lowest rim point lies over a),
        # tilted by phi about x: its lowest point is h - R sin(phi) above a's plane
        nb = np.array([0.0, -np.sin(phi), np.cos(phi)])
        yb = np.array([0.0, np.cos(phi), np.sin(phi)])
        D = np.array([_disc_row(np.zeros(3), z, x, y, 0.6), _disc_row(h * z, nb, x, yb, R)])
        g = _plane_gap(1, 2, False, 1, *one, D, (0.0, 0.0, 0.0), 0.0)
        assert abs(g - (h - R * np.sin(phi))) < 1e-12
        true = _to_disc(_disc_points(h * z, x, yb, R, k=200), np.zeros(3), z, 0.6).min()
        assert g <= true + 1e-12 and true - g < 1e-4


def test_coarse_first_search_changes_no_near_clearance():
    from shrm.tolerances import SCENE_FAST_DISC_GOLDEN_ITER, SCENE_FAST_GOLDEN_ITER

    run, q = mixed_run()
    st = run.state(q)
    pairs, obst, srad = run.lay_t[8], run.lay_t[9], run.lay_t[5]
    S, scr = len(run.lay_t[2]), run.scr
    Np = len(pairs)
    out = {}
    for name, fine in (("default", run.influence), ("refined", np.inf)):
        dist, exact, wit = np.zeros(Np), np.zeros(Np, np.bool_), np.zeros((Np, scr["wit"].shape[1]))
        pair_clearances(pairs, obst, S, scr["SA"], scr["SB"], srad, scr["D"], run.cull, fine, SCENE_FAST_GOLDEN_ITER,
                        SCENE_FAST_DISC_GOLDEN_ITER, dist, exact, wit)
        out[name] = dist, exact
    (d0, x0), (d1, x1) = out["default"], out["refined"]
    assert np.array_equal(x0, x1) and np.array_equal(d0, st.dist)
    near = x0 & (d0 < run.influence)
    assert near.sum() >= 3 and np.array_equal(d0[near], d1[near])
    far = x0 & ~near
    assert np.all(d0[far] <= d1[far] + 1e-9)              # (coarse lower bounds)
    assert np.any(d0[far] < d1[far] - 1e-6)               # (the coarse search did run for some)
