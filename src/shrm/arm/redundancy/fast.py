"""The fast route of :func:`~shrm.arm.redundancy.solve.arm_ik_redundant` (``method="fast"``,
docs/redundancy.md "Method: the fast route"): the null-space iteration in the poses' coordinates,
compiled (:mod:`._kernels`).

The variables are the modules' poses q (n, dof); every module's legs follow from its pose in
closed form (the distance between each actuated leg's joint centres), so the task (the end pose,
from the type's frames), the legs, the body and every clearance are explicit functions of q with
derivatives from each module's transform's rates: the type's own (``kernels().local_rates``,
where it has them) or central differences of the frames.  A step is one small QP (:func:`._kernels.qp.
null_space_qp`): the step nearest the objectives' descent direction that keeps the task to first
order, the clearances as velocity dampers (a pair below margin + influence may close at most
REDUNDANCY_DAMPER_GAIN of its distance to margin + slack), the strokes and a trust box; then
Newton onto the task (minimum-norm steps, to a share of arm_ik's tolerances).  A trial is
accepted as in the reference route (:mod:`.solve`): every clearance (a lower bound) >= margin
and a lower objective, or a lower shortfall while some clearance is below the margin; legs
within the strokes; no module's leg Jacobian determinant changes sign or falls near zero.

Where the type's frames are compiled, the whole iteration runs in one compiled call
(:func:`._kernels.loop.iterate`, the same steps and tests as :func:`iterate`'s loop below, which
serves the other types).
"""

import numpy as np

from ...tolerances import (REDUNDANCY_CLEARANCE_SLACK, REDUNDANCY_DAMPER_GAIN, REDUNDANCY_DET_SHARE, REDUNDANCY_FD_STEP,
                           REDUNDANCY_HALVINGS, REDUNDANCY_INFLUENCE, REDUNDANCY_NEWTON_MAX, REDUNDANCY_NEWTON_SHARE,
                           REDUNDANCY_PRIORITY_RATIO, REDUNDANCY_QP_SWEEP_TOL, REDUNDANCY_QP_SWEEPS,
                           REDUNDANCY_FAST_REL_IMPROVEMENT, REDUNDANCY_STEP_MAX,
                           SCENE_FAST_DISC_GOLDEN_ITER, SCENE_FAST_GOLDEN_ITER, SCENE_NORM_FLOOR)
from .layout import body_layout, obstacle_rows, pair_label, pair_list

#: the objectives the fast route computes (the others: the reference route)
FAST_OBJECTIVES = ("strokes", "shape")


def serves(prob):
    """True when the fast route can solve ``prob``: its objectives are all of FAST_OBJECTIVES
    and the arm's modules have one number of pose coordinates (an arm mixing 3- and 6-dof
    modules pads its poses, which the fast route's arrays do not hold)."""
    return all(o.name in FAST_OBJECTIVES for o, _, _ in prob.objectives) and \
        len({m.dof for m in prob.arm.modules}) == 1


class _State:
    """The evaluation at one q: legs r, Jr, error e, C, and (with pairs) clearances and the rows."""

    def __init__(self, q, run, pairs):
        self.q = q
        count = run.evaluate(q, pairs)
        s = run.scr
        self.r, self.Jr, self.e, self.C = s["r"].copy(), s["Jr"].copy(), s["e"].copy(), s["C"].copy()
        if pairs:
            self.dist = s["dist"].copy()
            self.G, self.act = s["G"][:count].copy(), s["active"][:count].copy()
            self.dmin = float(self.dist.min()) if self.dist.size else np.inf

    def errors(self):
        return float(np.linalg.norm(self.e[:3])), float(np.linalg.norm(self.e[3:]))


#: the scratch arrays whose entries an evaluation writes before it reads them (a pair's witness
#: and gradient row: only for the pairs it finds exact, and below the influence distance), left
#: unzeroed: (Np, WIT) and (Np, N), the largest, for Np in the thousands
_WRITTEN_FIRST = ("wit", "G")


def _scratch(name, shape, dtype=float):
    """A new scratch array of :data:`._kernels.SCRATCH` entry ``name``: zeroed, or left as it
    comes where the evaluation writes it first (:data:`_WRITTEN_FIRST`)."""
    return np.empty(shape, dtype) if name in _WRITTEN_FIRST else np.zeros(shape, dtype)


class _Run:
    """The fixed arrays of one solve and the compiled calls on them."""

    def __init__(self, prob, tol_p, tol_o):
        from . import _kernels as K

        arm = prob.arm
        self.K, self.prob, self.tol_p, self.tol_o = K, prob, tol_p, tol_o
        self.lay = body_layout(prob.body)
        self.__dict__.update(_fixed(prob, self.lay, K))
        self.target = np.eye(4) if not prob.full else np.ascontiguousarray(prob.target, float)
        if not prob.full:
            self.target[:3, 3] = prob.target
        self.rows = 6 if prob.full else 3
        self.quad = quadratic(prob)
        self._arrays(arm.n, arm.dof)

    def _arrays(self, n, dof):
        K, L = self.K, self.lay
        A, Np, N = 1 + 2 * dof, len(self.pairs), n * dof
        S, Dn = len(L["smod"]), len(L["dmod"])
        self.Qb, self.Bb, self.Fb = np.zeros((A, n, dof)), np.zeros((A, n, 4, 4)), np.zeros((A, n, 4, 4))
        shapes = dict(V=(n, dof, 3), W=(n, dof, 3), dR=(n, dof, 9), dp=(n, dof, 3), r=(n, dof), Jr=(n, dof, dof),
                      e=(6,), C=(6, N), SA=(S, 3), SB=(S, 3), D=(Dn, K.ROW), o=(n, 3), dist=(Np,), wit=(Np, K.WIT),
                      G=(Np, N))
        self.scr = {k: _scratch(k, v) for k, v in shapes.items()}
        self.scr["exact"], self.scr["active"] = _scratch("exact", Np, np.bool_), _scratch("active", Np, np.int64)
        self.scr_t = tuple(self.scr[k] for k in K.SCRATCH)

    def frames(self):
        if self.kern is not None:
            self.kern.arm_frames(self.Qb, self.ctw, self.stw, self.Bb, self.Fb)
            return
        from ..fk import arm_fk_modules

        f = arm_fk_modules(self.prob.arm, self.Qb, engine="numpy")
        self.Bb[...], self.Fb[...] = f.base2world, f.platform2world

    def evaluate(self, q, pairs):
        analytic = self.rates is not None
        if analytic:  # (the frames at q, the twists from the type's rates)
            self.Qb[0] = q
            self.kern.arm_frames(self.Qb[:1], self.ctw, self.stw, self.Bb[:1], self.Fb[:1])
            self.rates(np.ascontiguousarray(q, float), self.scr["dR"], self.scr["dp"])
        else:
            self.K.perturbed(q, self.h, self.Qb)
            self.frames()
        return self.K.evaluate(self.Bb, self.Fb, self.h, self.target, self.prob.full, self.lay_t, self.scr_t,
                               bool(pairs) and len(self.pairs) > 0, self.influence, self.cull,
                               SCENE_FAST_GOLDEN_ITER, SCENE_FAST_DISC_GOLDEN_ITER, analytic)

    def state(self, q, pairs=True):
        st = _State(q, self, pairs and len(self.pairs) > 0)
        if not (pairs and len(self.pairs) > 0):
            st.dist, st.G, st.act, st.dmin = np.zeros(0), np.zeros((0, q.size)), np.zeros(0, np.int64), np.inf
        return st


def _fixed(prob, lay, K):
    """The read-only arrays of a solve that depend on the arm, body, scene and self_collision
    only (not on the target or the objectives), kept on the body's layout for that scene: the
    type's kernels and module rates (``local_rates`` or None), cos/sin of the twist angles,
    difference steps h (n, dof), pairs and obstacle
    rows, margin, influence and cull distances (m), reach (n,) m, strokes lo, hi (n, dof) m and
    the layout tuple of the kernels (inputs only: no kernel writes into them)."""
    kept = lay["kept_fixed"]
    key = (id(prob.scene), bool(prob.self_collision))
    got = kept.get(key)
    if got is not None and got[0] is prob.scene:
        return got[1]
    from ..fk import compiled_frames_kernels

    arm = prob.arm
    n, dof = arm.n, arm.dof
    ang = np.array(arm.twist_angles, float)
    kern = compiled_frames_kernels(arm)
    out = dict(kern=kern, rates=getattr(kern, "local_rates", None), ang=ang, ctw=np.cos(ang), stw=np.sin(ang),
               scale=lay["scale"], h=np.ascontiguousarray((REDUNDANCY_FD_STEP * lay["scale"]).reshape(n, dof)))
    K_obst = obstacle_rows(prob.scene) if prob.scene is not None else np.zeros((0, K.ROW))
    out["pairs"] = pair_list(lay, len(K_obst), prob.self_collision) if prob.scene is not None else \
        np.zeros((0, 3), np.int64)
    out["margin"] = prob.scene.margin if prob.scene is not None else -np.inf
    out["influence"] = out["cull"] = out["margin"] + REDUNDANCY_INFLUENCE * float(np.mean(arm.sizes))
    out["reach"] = 4.0 * REDUNDANCY_STEP_MAX * np.asarray(arm.sizes, float)
    out["lo"], out["hi"] = np.ascontiguousarray(prob.lo), np.ascontiguousarray(prob.hi)
    out["lay_t"] = tuple(lay[k] for k in K.LAYOUT[:-2]) + (out["pairs"], np.ascontiguousarray(K_obst, float))
    if len(kept) >= 8:
        kept.clear()
    kept[key] = (prob.scene, out)
    return out


def _dets(st, run):
    """Each module's determinant of its scaled leg Jacobian (n,)."""
    n, dof = st.r.shape
    return np.linalg.det(st.Jr * run.scale.reshape(n, dof)[:, None, :])


def quadratic(prob):
    """The objectives as one quadratic of the legs: [(a (n, dof) m^-2, c (n, dof) m)] with value
    sum a (r - c)^2: "strokes" and "shape" (:mod:`.objectives`), each weighed by its weight and
    REDUNDANCY_PRIORITY_RATIO ** level (as :meth:`.solve._Problem.merit`)."""
    out = []
    for o, w, p in prob.objectives:
        c, h = o._centre(prob.arm) if o.name == "strokes" else o._ref(prob.arm)
        c, h = np.asarray(c, float), np.asarray(h, float)
        if c.shape != h.shape:
            c, h = np.broadcast_arrays(c, h)
        wl = REDUNDANCY_PRIORITY_RATIO ** prob.levels.index(p)
        out.append((wl * w / (h ** 2 * c.size), c))
    return out


def _merit(run, legs):
    """The weighted objective (:func:`quadratic`) at legs (n, dof)."""
    return float(sum(np.sum(a * (legs - c) ** 2) for a, c in run.quad))


def _metric(run, st):
    """(S, Tm (N, N), the Gauss-Newton step yd (N,) in the metric's coordinates): the
    Gauss-Newton metric of the objective in the scaled coordinates x, H = Jr_s^T diag(2 a) Jr_s
    = L L^T per module, Tm = L^-T, S = diag(scale) Tm, yd = -Tm^T (its gradient in x)."""
    n, dof = st.r.shape
    if not run.quad:
        return np.diag(run.scale), np.eye(n * dof), np.zeros(n * dof)
    a2 = sum(2.0 * a for a, _ in run.quad)
    gr = sum(2.0 * a * (st.r - c) for a, c in run.quad)
    S, Tm, g, yd = np.empty((n * dof, n * dof)), np.empty((n * dof, n * dof)), np.empty(n * dof), np.empty(n * dof)
    run.K.gauss_newton_metric(st.Jr, run.scale, a2, gr, S, Tm, g, yd)
    return S, Tm, yd


def _penalty(run, st):
    """The sum of squared shortfalls (m^2) of the clearances below margin + slack."""
    short = np.maximum(run.margin + REDUNDANCY_CLEARANCE_SLACK - st.dist, 0.0)
    return float(np.sum(short ** 2))


def _qp(run, st, phase, trust):
    """The QP's step dq (n, dof) (module docstring): towards the Gauss-Newton step of the
    objective (none while clearing), in its metric."""
    n, dof = st.r.shape
    S, Tm, yd = _metric(run, st)
    if phase != "objective":
        yd = np.zeros(n * dof)
    rows = st.act
    need = run.margin + REDUNDANCY_CLEARANCE_SLACK - st.dist[rows]
    bc = np.where(need > 0, need, REDUNDANCY_DAMPER_GAIN * need)
    dq = np.zeros(n * dof)
    run.K.null_space_qp(st.C, st.e, run.rows, S, Tm, yd, st.G, bc, st.Jr, st.r, run.lo, run.hi, run.reach,
                        2.0 * trust, REDUNDANCY_QP_SWEEPS, REDUNDANCY_QP_SWEEP_TOL, dq)
    return dq.reshape(n, dof)


def _project(run, q):
    """The state on the task from poses q (Newton, minimum-norm steps) or None."""
    best = None
    for _ in range(REDUNDANCY_NEWTON_MAX):
        st = run.state(q, pairs=False)
        pe, oe = st.errors()
        if not (np.isfinite(pe) and np.isfinite(oe)):
            return None
        if pe <= REDUNDANCY_NEWTON_SHARE * run.tol_p and oe <= REDUNDANCY_NEWTON_SHARE * run.tol_o:
            return run.state(q)
        if best is not None and pe + oe >= best:
            break
        best = pe + oe
        dq = np.zeros(q.size)
        if not run.K.min_norm_step(st.C, st.e, run.rows, run.scale, dq):
            return None
        q = q + dq.reshape(q.shape)
    st = run.state(q)
    pe, oe = st.errors()
    return st if pe <= run.tol_p and oe <= run.tol_o else None


def _judge(run, st, trial, phase, now, det0):
    """The trial's figure when it is accepted (module docstring), else None."""
    prob = run.prob
    if np.any(trial.r < prob.lo) or np.any(trial.r > prob.hi):
        return None
    d = _dets(trial, run)
    if np.any(np.sign(d) != np.sign(det0)) or np.any(np.abs(d) < REDUNDANCY_DET_SHARE * np.abs(det0)):
        return None
    if phase == "clear":
        new = _penalty(run, trial)
    elif trial.dmin < run.margin:
        return None
    else:
        new = _merit(run, trial.r)
    return new if new < now else None


def _step(run, st, phase, now, trust, det0):
    """(accepted state, its figure, the trust it was found at) or None, halving the trust."""
    floor = REDUNDANCY_STEP_MAX * 0.5 ** REDUNDANCY_HALVINGS
    while trust >= floor:
        trial = _project(run, st.q + _qp(run, st, phase, trust))
        new = None if trial is None else _judge(run, st, trial, phase, now, det0)
        if new is not None:
            return trial, new, trust
        trust *= 0.5
    return None


def iterate(run, q0, max_iter, compiled=None):
    """The accepted states [_State or _Kept], from the plain solve's poses q0: in one compiled
    call (:func:`._kernels.loop.iterate`) where the type's frames are compiled (``compiled``
    None or True), else (or ``compiled`` False) step by step below."""
    if run.kern is not None and compiled is not False:
        return _iterate_compiled(run, np.ascontiguousarray(q0, float), int(max_iter))
    prob = run.prob
    st = run.state(np.ascontiguousarray(q0, float))
    det0 = _dets(st, run)
    path, trust = [st], REDUNDANCY_STEP_MAX
    for _ in range(max_iter):
        phase = "clear" if st.dmin < run.margin else "objective"
        if phase == "objective" and not prob.objectives:
            break
        now = _penalty(run, st) if phase == "clear" else _merit(run, st.r)
        found = _step(run, st, phase, now, trust, det0)
        if found is None:
            break
        st, new, trust = found
        path.append(st)
        trust = min(2.0 * trust, REDUNDANCY_STEP_MAX)
        if phase == "objective" and (now - new) / max(abs(now), SCENE_NORM_FLOOR) < REDUNDANCY_FAST_REL_IMPROVEMENT:
            break
    return path


class _Kept:
    """An accepted state of the compiled loop: poses q, legs r (n, dof), clearances dist (Np,),
    end pose (4, 4)."""

    def __init__(self, q, r, dist, end):
        self.q, self.r, self.dist, self.end = q, r, dist, end


def _iterate_compiled(run, q0, max_iter):
    """:func:`iterate` in one call of :func:`._kernels.loop.iterate`."""
    from ._kernels import loop, trial

    n, dof = run.prob.arm.n, run.prob.arm.dof
    N, Np = n * dof, len(run.pairs)
    qa, qc = np.empty((len(run.quad), n, dof)), np.empty((len(run.quad), n, dof))
    for i, (a, c) in enumerate(run.quad):
        qa[i], qc[i] = a, c
    arrays = dict(Qb=run.Qb, ctw=run.ctw, stw=run.stw, Bb=run.Bb, Fb=run.Fb, h=run.h, target=run.target,
                  scale=run.scale, lo=run.lo, hi=run.hi, reach=run.reach, qa=qa, qc=qc, S=np.zeros((N, N)),
                  Tm=np.zeros((N, N)), g=np.zeros(N), yd=np.zeros(N), dq=np.zeros(N), x0=np.zeros(N), nz=np.zeros(N),
                  Q1=run.Qb[:1], B1=run.Bb[:1], F1=run.Fb[:1])
    prm = np.zeros(trial.PRM)
    prm[trial.ROWS], prm[trial.FULL], prm[trial.PAIRS] = run.rows, float(run.prob.full), float(Np > 0)
    prm[trial.TOL_P], prm[trial.TOL_O], prm[trial.MARGIN] = run.tol_p, run.tol_o, run.margin
    prm[trial.INFLUENCE], prm[trial.CULL] = run.influence, run.cull
    prm[trial.ANALYTIC] = float(run.rates is not None)
    other = tuple(_scratch(k, a.shape, a.dtype) for k, a in zip(run.K.SCRATCH, run.scr_t))
    Qp, Rp = np.zeros((max_iter + 1, n, dof)), np.zeros((max_iter + 1, n, dof))
    Dp, Ep = np.empty((max_iter + 1, Np)), np.zeros((max_iter + 1, 4, 4))  # (Dp: the rows kept are written)
    args = (q0, tuple(arrays[k] for k in trial.RUN), run.lay_t, run.scr_t, other, prm, max_iter, Qp, Rp, Dp, Ep)
    rates = run.rates if run.rates is not None else run.K.no_local_rates
    count = loop.run_iterate(run.kern.arm_frames, rates, args)
    return [_Kept(Qp[k], Rp[k], Dp[k], Ep[k]) for k in range(count)]


def end_pose(run, st):
    """The end pose (4, 4) (m_n1 -> m_10) of a state."""
    if isinstance(st, _Kept):
        return st.end.copy()
    run.K.perturbed(st.q, run.h, run.Qb)
    run.frames()
    return run.Fb[0, -1].copy()


def worst(run, st):
    """(least clearance (m, a lower bound; +inf without pairs), its pair's label)."""
    if not st.dist.size:
        return np.inf, ""
    p = int(st.dist.argmin())
    return float(st.dist[p]), pair_label(run.lay, run.pairs, p)


def least(st):
    """The least clearance of a state (m, a lower bound; +inf without pairs)."""
    return float(np.minimum.reduce(st.dist)) if st.dist.size else np.inf
