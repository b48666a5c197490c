"""Study parameters of a 6-UPS pose and the square system certified (docs/hexapod-certify.md).

A pose x_i0 = R x_i1 + p (R of the quaternion q = (w, x, y, z), scalar first) has the Study
parameters (e, g) = (t q, t p q / 2) for any t != 0 (quaternion products, p and the joints as
pure quaternions).  With N = e.e, R x = e x conj(e) / N and p = 2 g conj(e) / N.  Leg j,
|R b_j + p - a_j|^2 = r_j^2 times N, is the quadric (derivation in docs/hexapod-certify.md)

    f_j = kappa_j N + 4 g.g - 2 u_j.v_j + 4 g.(u_j - v_j),   u_j = e b_j,  v_j = a_j e,
    kappa_j = |a_j|^2 + |b_j|^2 - r_j^2,

and the system F = (f_1 .. f_6, e.g, c.e - 1) in x = (e, g) in C^8 is square: e.g = 0 (the
Study quadric) makes p pure, the chart c.e = 1 (c real) picks one point per pose.  Its solutions
with N != 0 are exactly the poses with c.e != 0 (40 for generic data).
"""
import numpy as np

#: the charts tried, real and dyadic (exact); the one farthest from every approximation's c.q = 0 is used
CHARTS = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
                  + [[1, s1, s2, s3] for s1 in (1, -1) for s2 in (1, -1) for s3 in (1, -1)], float)


def left_matrix(a):
    """(..., 4, 4) L with L e = a e for pure quaternions a (..., 3) (scalar first)."""
    z = np.zeros(a.shape[:-1])
    a1, a2, a3 = a[..., 0], a[..., 1], a[..., 2]
    return np.stack([np.stack([z, -a1, -a2, -a3], -1), np.stack([a1, z, -a3, a2], -1),
                     np.stack([a2, a3, z, -a1], -1), np.stack([a3, -a2, a1, z], -1)], -2)


def right_matrix(b):
    """(..., 4, 4) M with M e = e b for pure quaternions b (..., 3) (scalar first)."""
    z = np.zeros(b.shape[:-1])
    b1, b2, b3 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([np.stack([z, -b1, -b2, -b3], -1), np.stack([b1, z, b3, -b2], -1),
                     np.stack([b2, -b3, z, b1], -1), np.stack([b3, b2, -b1, z], -1)], -2)


def qmul(p, q):
    """Quaternion products p q of (..., 4) arrays (scalar first)."""
    w1, x1, y1, z1 = np.moveaxis(p, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(q, -1, 0)
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], -1)


def pose_to_study(q, p, chart):
    """Study points x (k, 8) complex in the chart c.e = 1 of poses q (k, 4), p (k, 3) (m)."""
    e = q / (q @ chart)[:, None]
    pq = np.concatenate([np.zeros(p.shape[:-1] + (1,), p.dtype), p], -1)
    return np.concatenate([e, qmul(pq, e) / 2], -1)


def study_to_pose(x):
    """Poses (q (k, 4) with q.q = 1 and w >= 0 for real ones, p (k, 3) m) of Study points x (k, 8)."""
    e, g = x[:, :4], x[:, 4:]
    n = np.sum(e * e, -1)
    p = 2 * qmul(g, e * np.array([1, -1, -1, -1]))[:, 1:] / n[:, None]
    q = e / np.sqrt(n)[:, None]
    if not np.iscomplexobj(q):
        q = np.where(q[:, :1] < 0, -q, q)
    return q, p


def choose_chart(q):
    """The chart c (4,) of :data:`CHARTS` maximising min_i |c.q_i| / (|c| |q_i|)."""
    q = q[np.all(np.isfinite(q), axis=1)]
    qn = q / np.linalg.norm(q, axis=-1, keepdims=True)
    score = np.min(np.abs(qn @ CHARTS.T) / np.linalg.norm(CHARTS, axis=1), axis=0) if len(q) else np.ones(len(CHARTS))
    return CHARTS[int(np.argmax(score))]


class StudySystem:
    """The exact data of F (floats, exact dyadic rationals) and the float matrices it needs.

    base, platform (6, 3), legs (6,) in units of ``scale`` m (a power of two: exact), chart (4,).
    """

    def __init__(self, base, platform, legs, chart):
        self.base, self.platform, self.legs, self.chart = base, platform, legs, chart
        self.La, self.Rb = left_matrix(base), right_matrix(platform)          # (6, 4, 4), exact
        self.absLa, self.absRb = np.abs(self.La), np.abs(self.Rb)
        #: per sign (signed, absolute): (e -> u, e -> v, g -> Rb^T g, g -> La^T g) as (4, 24)
        #: matrices (u = (e @ M).reshape(k, 6, 4)), and Rb, La (6, 4, 4)
        self.ops = {}
        for key, Rb, La in ((False, self.Rb, self.La), (True, self.absRb, self.absLa)):
            self.ops[key] = (Rb.reshape(24, 4).T.copy(), La.reshape(24, 4).T.copy(),
                             Rb.transpose(1, 0, 2).reshape(4, 24).copy(), La.transpose(1, 0, 2).reshape(4, 24).copy(),
                             Rb, La)
        sq = np.sum(base * base, 1) + np.sum(platform * platform, 1)
        self.kappa = sq - legs * legs                                          # rounded; see evaluate
        self.kappa_abs = sq + legs * legs
        self.abs_chart = np.abs(chart)

#: the number of forward-kinematics solutions of a general 6-UPS platform over C (Raghavan 1993;
#: Ronga and Vust; Husty 1996; Dietmaier 1998: 40 real): the bound behind ``count_certain``
HEXAPOD_GENERIC_SOLUTIONS = 40
