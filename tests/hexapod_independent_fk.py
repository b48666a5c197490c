"""An independent 6-UPS forward solver for the tests: many random Newton starts in Cayley
(Gibbs) parameters.  It shares no code with shrm.modules.hexapod.fk (no Study parameters, no
homotopy): the pose is (c, p), R = ((1 - c.c) I + 2 c c^T + 2 [c]x) / (1 + c.c), the residual is
|R b_j + p - a_j|^2 - r_j^2, the Jacobian is by central differences, and the rotations are
turned into quaternions by scipy.  It finds a subset of the real solutions (a lower bound)."""
import numpy as np
from scipy.spatial.transform import Rotation


def cayley(c):
    """R (k, 3, 3) of Gibbs vectors c (k, 3)."""
    cc = np.einsum("ki,ki->k", c, c)
    cx = np.zeros(c.shape[:1] + (3, 3))
    cx[:, 0, 1], cx[:, 0, 2], cx[:, 1, 2] = -c[:, 2], c[:, 1], -c[:, 0]
    cx -= np.transpose(cx, (0, 2, 1))
    R = (1 - cc)[:, None, None] * np.eye(3) + 2 * np.einsum("ki,kj->kij", c, c) + 2 * cx
    return R / (1 + cc)[:, None, None]


def residual(base, platform, legs, z):
    """|R b_j + p - a_j|^2 - r_j^2 (k, 6) at z = (c, p) (k, 6)."""
    R = cayley(z[:, :3])
    v = np.einsum("kab,jb->kja", R, platform) + z[:, None, 3:] - base
    return np.einsum("kja,kja->kj", v, v) - legs ** 2


def real_solutions(base, platform, legs, n_starts=800, iters=40, seed=0, h=1e-7):
    """Distinct real poses found from random starts: (quaternions (m, 4) w > 0, p (m, 3) m)."""
    rng = np.random.default_rng(seed)
    s = float(np.max(legs))
    z = np.concatenate([np.tan(rng.uniform(-1.5, 1.5, (n_starts, 3)) / 2) * 2,
                        base.mean(0) + s * rng.uniform(-1.5, 1.5, (n_starts, 3))], axis=1)
    for _ in range(iters):
        f = residual(base, platform, legs, z)
        J = np.empty(z.shape + (6,))
        for k in range(6):
            d = np.zeros(6)
            d[k] = h * max(1.0, s)
            J[:, :, k] = (residual(base, platform, legs, z + d) - residual(base, platform, legs, z - d)) / (2 * d[k])
        dz = np.einsum("kij,kj->ki", np.linalg.pinv(J, rcond=1e-12), f)
        z = z - dz / np.maximum(1.0, np.abs(dz).max(-1) / s)[:, None]
        if np.abs(dz).max(-1).min() < 1e-14 * s and _ == iters // 2:   # drop the starts far from converging
            z = z[np.abs(dz).max(-1) < 1e-3 * s]
    ok = np.abs(residual(base, platform, legs, z)).max(-1) < 1e-10 * s * s
    q = Rotation.from_matrix(cayley(z[ok, :3])).as_quat()[:, [3, 0, 1, 2]]
    q *= np.where(q[:, 0] < 0, -1, 1)[:, None]
    poses = np.concatenate([q, z[ok, 3:] / s], axis=1)
    keep = []
    for i, x in enumerate(poses):
        if all(np.abs(x - poses[j]).max() > 1e-6 for j in keep):
            keep.append(i)
    return q[keep], z[ok][keep, 3:]
