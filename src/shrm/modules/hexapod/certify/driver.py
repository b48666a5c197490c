"""certify_solutions: approximate 6-UPS poses in, certified boxes and a proven real count out.

Steps (docs/hexapod-certify.md): the exact data scaled by a power of two; the chart; each
approximation as Study parameters, polished by Newton (not rigorous); the Krawczyk test
(:mod:`.krawczyk`), first centred on the real part of near-real ones; the conjugates of the
non-real boxes; the distinct boxes (:mod:`.boxes`); the count.
"""
import numpy as np

from ....errors import ShrmError
from ..tolerances import (
    HEXAPOD_CERTIFY_NEWTON_STEPS,
    HEXAPOD_CERTIFY_NEWTON_STOP,
    HEXAPOD_CERTIFY_REAL_SEED,
    HEXAPOD_CERTIFY_TIGHT_RADIUS,
    HEXAPOD_CERTIFY_TIGHT_STEP,
)
from .boxes import Boxes, distinct, misses_reals, with_conjugates
from .evaluate import jacobian, residual
from .inputs import check_approx, check_platform, power_of_two_scale
from .krawczyk import MU, round_up, certify
from .result import CertifiedHexapodResult
from .study import HEXAPOD_GENERIC_SOLUTIONS, StudySystem, choose_chart, pose_to_study, study_to_pose

ENGINES = ("midrad", "flint")


def certify_solutions(base, platform, legs, approx, *, engine="midrad",
                      newton_steps=HEXAPOD_CERTIFY_NEWTON_STEPS, real_seed=HEXAPOD_CERTIFY_REAL_SEED):
    """Certify approximate forward-kinematics solutions of one 6-UPS platform.

    Parameters
    ----------
    base : array-like, shape (6, 3)
        Base joints a_j (m, frame m_i0).
    platform : array-like, shape (6, 3)
        Platform joints b_j (m, frame m_i1).
    legs : array-like, shape (6,)
        Leg lengths r_j = |R b_j + p - a_j| (m).
    approx : (q, p)
        Approximate poses: q (k, 4) quaternions (w, x, y, z), any nonzero scale, and p (k, 3)
        translations (m, m_i0), complex or real; or one (k, 7) array [q, p].
    engine : {"midrad", "flint"}
        Double midpoint-radius arithmetic (fast) or python-flint balls (the reference).
    newton_steps : int
        Newton steps at most before the test (HEXAPOD_CERTIFY_NEWTON_STEPS); 0: test as given.
    real_seed : float
        |Im x| / max(1, |x|) up to which a point is first tested as real (HEXAPOD_CERTIFY_REAL_SEED).

    Returns
    -------
    CertifiedHexapodResult
    """
    if engine not in ENGINES:
        raise ShrmError(f"certify_solutions: engine must be one of {ENGINES}, got {engine!r}")
    if isinstance(newton_steps, bool) or not isinstance(newton_steps, (int, np.integer)) or newton_steps < 0:
        raise ShrmError(f"certify_solutions: newton_steps must be an integer >= 0, got {newton_steps!r}")
    if not isinstance(real_seed, (int, float, np.floating)) or not real_seed >= 0:
        raise ShrmError(f"certify_solutions: real_seed must be a number >= 0, got {real_seed!r}")
    base, platform, legs = check_platform(base, platform, legs)
    q, p = check_approx(approx)
    s = power_of_two_scale(base, platform, legs)
    chart = choose_chart(q)
    sy = StudySystem(base / s, platform / s, legs / s, chart)
    with np.errstate(all="ignore"):
        x = newton(sy, pose_to_study(q, p / s, chart), newton_steps)
    boxes, ok = _certify_all(sy, x, real_seed, engine)
    _tighten(sy, boxes, newton_steps, engine)
    boxes = with_conjugates(boxes)
    kept, dup, unres = distinct(boxes)
    return _result(sy, s, boxes, ok, kept, dup, unres, len(q), engine)


def newton(sy, x, steps):
    """Up to ``steps`` Newton steps on F from x (k, 8), keeping each point's best iterate
    (max |F|).  A point is done once its step is below HEXAPOD_CERTIFY_NEWTON_STOP, or below its
    square root without falling fourfold (the rounding level of an ill-conditioned point); all
    done ends the loop."""
    F = residual(sy, x)
    best, fbest = x.copy(), _fnorm(F)
    last = np.full(len(x), np.inf)
    for _ in range(steps):
        try:
            d = np.linalg.solve(jacobian(sy, x), F[..., None])[..., 0]
        except np.linalg.LinAlgError:
            break
        x = x - d
        F = residual(sy, x)
        f = _fnorm(F)
        better = f < fbest
        best[better], fbest[better] = x[better], f[better]
        size = np.max(np.abs(d) / np.maximum(1, np.abs(x)), 1)
        stalled = (size >= last / 4) & (size <= np.sqrt(HEXAPOD_CERTIFY_NEWTON_STOP))
        if np.all((size <= HEXAPOD_CERTIFY_NEWTON_STOP) | stalled):
            break
        last = size
    return best


def _fnorm(F):
    """max |F| per point (inf where not finite)."""
    f = np.max(np.abs(F), 1)
    return np.where(np.isfinite(f), f, np.inf)


def _certify_all(sy, x, real_seed, engine):
    """(Boxes of the certified approximations, ok (k,) bool).  Each point is tested in one
    vectorised round after another: first centred on its real part when near-real, else
    complex; a real-centred failure is retried complex, a complex box that meets the reals
    (proving neither) is retried real-centred, each kind of centre once per point."""
    test = certify if engine == "midrad" else _flint_certify
    k = len(x)
    finite = np.all(np.isfinite(x), 1)
    size = np.maximum(1, np.max(np.abs(np.where(finite[:, None], x, 0)), 1))
    real = finite & (np.max(np.abs(x.imag), 1) <= real_seed * size)      # the kind of centre to test
    tried = {True: real.copy(), False: finite & ~real}
    st = {"mid": np.zeros((k, 8), complex), "rho": np.full(k, np.nan),
          "a": np.full((k, 8), np.inf), "c": np.full((k, 8), np.inf), "h": np.full((k, 8), np.inf)}
    ok, pending = np.zeros(k, bool), finite.copy()
    while np.any(pending):
        idx = np.flatnonzero(pending)
        m = np.where(real[idx, None], x[idx].real + 0j, x[idx])
        good, r, (a, c, h) = test(sy, m)
        meets = good & ~real[idx] & ~misses_reals(m, np.nan_to_num(r))
        done = good & ~meets
        for key, val in (("mid", m), ("rho", r), ("a", a), ("c", c), ("h", h)):
            st[key][idx[done]] = val[done]
        ok[idx[done]] = True
        retry = np.where(meets, True, np.where(done, False, ~real[idx]))     # the other kind of centre
        again = ~done & _untried(tried, idx, retry)
        pending[:] = False
        pending[idx[again]] = True
        real[idx[again]] = retry[again]
        for kind in (True, False):
            tried[kind][idx[again & (retry == kind)]] = True
    b = Boxes(st["mid"], st["rho"], real & ok, st["a"], st["c"], st["h"], np.arange(k))
    return b.take(np.flatnonzero(ok)), ok


def _untried(tried, idx, kind):
    """Whether the centre of kind ``kind`` (bool per point: real) is yet untried at idx."""
    return np.where(kind, ~tried[True][idx], ~tried[False][idx])


def _tighten(sy, b, steps, engine):
    """Boxes wider than HEXAPOD_CERTIFY_TIGHT_RADIUS whose mid Newton still moves (a step of
    HEXAPOD_CERTIFY_TIGHT_STEP of the radius or more) replaced, in place, by the box about the
    mid polished by Newton when that one certifies and lies inside the old one (so it holds the
    same solution); a real box's mid is polished and kept real (it stays real-centred)."""
    idx = np.flatnonzero(b.rho > HEXAPOD_CERTIFY_TIGHT_RADIUS)
    if len(idx) == 0:
        return
    with np.errstate(all="ignore"):
        d = np.linalg.solve(jacobian(sy, b.mid[idx]), residual(sy, b.mid[idx])[..., None])[..., 0]
        idx = idx[np.max(np.abs(d), 1) >= HEXAPOD_CERTIFY_TIGHT_STEP * b.rho[idx]]
    if len(idx) == 0:
        return                                   # wide from rounding alone: Newton cannot help
    m0 = b.mid[idx]
    with np.errstate(all="ignore"):
        m = newton(sy, m0, steps)
    m = np.where(b.real[idx, None], m.real + 0j, m)
    test = certify if engine == "midrad" else _flint_certify
    good, r, (a, c, h) = test(sy, m)
    with np.errstate(invalid="ignore"):
        inside = good & np.all(np.abs(m - m0) * (1 + MU) + round_up(r)[:, None] <= b.rho[idx, None] * (1 - MU), 1)
    j = idx[inside]
    b.mid[j], b.rho[j], b.a[j], b.c[j], b.h[j] = m[inside], r[inside], a[inside], c[inside], h[inside]


def _flint_certify(sy, m):
    """The reference test (python-flint balls), same return as :func:`.krawczyk.certify`."""
    from .flint_reference import certify_flint
    return certify_flint(sy, m)


def _result(sy, s, boxes, ok, kept, dup, unres, k, engine):
    """The CertifiedHexapodResult of the certified boxes."""
    order = np.flatnonzero(kept)
    order = order[np.argsort(~boxes.real[order], kind="stable")]
    row = np.full(len(kept), -1)
    row[order] = np.arange(len(order))
    status, solution = np.full(k, "failed", dtype=object), np.full(k, -1)
    for i in range(np.count_nonzero(ok)):               # the conjugates after: no approximation of their own
        src = boxes.source[i]
        if kept[i]:
            status[src], solution[src] = ("real" if boxes.real[i] else "nonreal"), row[i]
        elif dup[i] >= 0:
            status[src], solution[src] = "duplicate", row[dup[i]]
        elif unres[i]:
            status[src] = "unresolved"
    kb = boxes.take(order)
    rq, rp = study_to_pose(kb.mid[kb.real].real)
    res = _leg_residual(sy, rq, rp) * s
    n = len(order)
    return CertifiedHexapodResult(
        count=int(np.count_nonzero(kb.real)), count_certain=bool(n == HEXAPOD_GENERIC_SOLUTIONS), n_certified=n,
        quaternions=rq, translations=rp * s, residual=res, study=kb.mid, radius=kb.rho, real=kb.real,
        status=status.astype(str), solution=solution, chart=sy.chart.copy(), scale=float(s), engine=engine)


def _leg_residual(sy, q, p):
    """max_j | |R b_j + p - a_j| - r_j | (count,) in units of the scale."""
    w, x, y, z = q.T
    R = np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                  np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                  np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)
    d = np.einsum("kab,jb->kja", R, sy.platform) + p[:, None, :] - sy.base[None]
    return np.max(np.abs(np.linalg.norm(d, axis=2) - sy.legs[None]), axis=1) if len(q) else np.zeros(0)
