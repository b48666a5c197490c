"""An experiment, not used by shrm: the 40 paths of the 6-UPS parameter homotopy tracked in
lockstep as SIMD lanes (docs/hexapod-fk.md, "Lanes: measured, not kept"), timed against the
compiled scalar tracker (:func:`shrm.modules.hexapod.fk._kernels.track_all`).

    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_fk_lanes.py [--platforms 10]

The same homotopy, predictor, corrector and step control as :func:`._kernels.track`, run for all
paths at once: a *round* makes one Newton iteration on every live path (its own t, step size
and phase), the data laid out as structures of arrays (real and imaginary parts apart, the path
index innermost) so that LLVM may vectorise the evaluation and the 8 x 8 elimination across the
paths; the per-path decisions (accept, refuse, predict) are scalar code between rounds; a
finished path leaves the lanes (the last live one takes its place).  The augmented elimination
(row pivots on |Re| + |Im| chosen per lane and applied by compare-and-select) solves the Newton
step and the tangent with the Jacobian at the iterate before the last step (the scalar tracker
evaluates the tangent's right-hand side after it).

Prints, per platform, the steps of both trackers, the largest difference of the normalised end
points and both CPU times; then the medians.  Finding (docs/hexapod-fk.md): the same paths, but
numba's LLVM vectorises only part of the lane loops, and the lockstep tracker is ~10 % slower.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import math  # noqa: E402
import pathlib  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numba as nb  # noqa: E402
import numpy as np  # noqa: E402

from shrm.modules.hexapod.tolerances import (  # noqa: E402
    HEXAPOD_FK_CORRECTOR_FIRST,
    HEXAPOD_FK_CORRECTOR_TOL,
    HEXAPOD_FK_END_ITER,
    HEXAPOD_FK_END_ZONE,
    HEXAPOD_FK_MAX_STEPS,
    HEXAPOD_FK_STEP0,
    HEXAPOD_FK_STEP_GROWTH,
    HEXAPOD_FK_STEP_MIN,
)
from shrm.tolerances import SCALE_FLOOR  # noqa: E402

_jit = nb.njit(error_model="numpy")

NX = 8
#: columns of the augmented system: J (8), -H, -dH/dtau
NA = NX + 2
#: phases of a path: correcting the start point (t = 0), tracking, the end game at t = 1
START, TRACK, END = 0, 1, 2
#: columns of the float state Sf (t, previous t, step, target t of the correction, last Newton step)
F_T, F_TPREV, F_H, F_TN, F_PREV = 0, 1, 2, 3, 4
#: columns of the integer state Si (phase, Newton iteration, steps, the path's index)
I_PHASE, I_IT, I_STEPS, I_IDX = 0, 1, 2, 3
#: rows of the complex state V: accepted point x, its tangent dx/dt, the previous point and tangent
V_X, V_DX, V_XPREV, V_DPREV = 0, 1, 2, 3


@_jit
def _leg(e0, e1, e2, e3, d0, d1, d2, s0, s1, s2):
    """N e = e b - a e for d = a - b, s = a + b (see :func:`._kernels.apply_n`), four scalars."""
    return (d0 * e1 + d1 * e2 + d2 * e3, -d0 * e0 - (s1 * e3 - s2 * e2), -d1 * e0 - (s2 * e1 - s0 * e3),
            -d2 * e0 - (s0 * e2 - s1 * e1))


@_jit
def _legs(n, Xr, Xi, taur, taui, Q0, QD, Ar, Ai):
    """Rows 1..6 of the augmented system [J | -H | -Ht] of every lane (legs, S2)."""
    for j in range(6):
        q0, qd = Q0[j], QD[j]
        for l in range(n):
            tau = complex(taur[l], taui[l])
            d0, d1, d2 = q0[0] + tau * qd[0], q0[1] + tau * qd[1], q0[2] + tau * qd[2]
            s0, s1, s2 = q0[3] + tau * qd[3], q0[4] + tau * qd[4], q0[5] + tau * qd[5]
            r2 = q0[6] + tau * qd[6]
            e0, e1, e2, e3 = complex(Xr[0, l], Xi[0, l]), complex(Xr[1, l], Xi[1, l]), \
                complex(Xr[2, l], Xi[2, l]), complex(Xr[3, l], Xi[3, l])
            n0, n1, n2, n3 = _leg(e0, e1, e2, e3, d0, d1, d2, s0, s1, s2)
            u0, u1 = n0 - 2.0 * complex(Xr[4, l], Xi[4, l]), n1 - 2.0 * complex(Xr[5, l], Xi[5, l])
            u2, u3 = n2 - 2.0 * complex(Xr[6, l], Xi[6, l]), n3 - 2.0 * complex(Xr[7, l], Xi[7, l])
            ee = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3
            h = u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3 - r2 * ee
            w0, w1, w2, w3 = _leg(u0, u1, u2, u3, d0, d1, d2, s0, s1, s2)
            m0, m1, m2, m3 = _leg(e0, e1, e2, e3, qd[0], qd[1], qd[2], qd[3], qd[4], qd[5])
            ht = 2.0 * (u0 * m0 + u1 * m1 + u2 * m2 + u3 * m3) - qd[6] * ee
            row = (-2.0 * (w0 + r2 * e0), -2.0 * (w1 + r2 * e1), -2.0 * (w2 + r2 * e2), -2.0 * (w3 + r2 * e3),
                   -4.0 * u0, -4.0 * u1, -4.0 * u2, -4.0 * u3, -h, -ht)
            for k in range(NA):
                Ar[1 + j, k, l], Ai[1 + j, k, l] = row[k].real, row[k].imag


@_jit
def _evaluate(n, Xr, Xi, taur, taui, Q0, QD, c, Ar, Ai):
    """The augmented system [J | -H | -Ht] (8, 10) of every lane: S1 (row 0), the legs, the patch (row 7)."""
    _legs(n, Xr, Xi, taur, taui, Q0, QD, Ar, Ai)
    for l in range(n):
        sr, si, hr, hi = -1.0, 0.0, 0.0, 0.0
        for k in range(NX):
            sr += c[k].real * Xr[k, l] - c[k].imag * Xi[k, l]
            si += c[k].real * Xi[k, l] + c[k].imag * Xr[k, l]
            Ar[7, k, l], Ai[7, k, l] = c[k].real, c[k].imag
        for k in range(4):
            er, ei, gr, gi = Xr[k, l], Xi[k, l], Xr[4 + k, l], Xi[4 + k, l]
            hr += er * gr - ei * gi
            hi += er * gi + ei * gr
            Ar[0, k, l], Ai[0, k, l], Ar[0, 4 + k, l], Ai[0, 4 + k, l] = gr, gi, er, ei
        Ar[0, 8, l], Ai[0, 8, l], Ar[0, 9, l], Ai[0, 9, l] = -hr, -hi, 0.0, 0.0
        Ar[7, 8, l], Ai[7, 8, l], Ar[7, 9, l], Ai[7, 9, l] = -sr, -si, 0.0, 0.0


@_jit
def _pivots(n, col, Ar, Ai, piv, best, ok):
    """piv[l] = the row (>= col) of the largest |Re| + |Im| in column col of lane l; ok[l] False if 0."""
    for l in range(n):
        best[l] = abs(Ar[col, col, l]) + abs(Ai[col, col, l])
        piv[l] = col
    for i in range(col + 1, NX):
        for l in range(n):
            v = abs(Ar[i, col, l]) + abs(Ai[i, col, l])
            m = v > best[l]
            best[l] = v if m else best[l]
            piv[l] = i if m else piv[l]
    for l in range(n):
        ok[l] = ok[l] and best[l] > 0.0


@_jit
def _eliminate(n, Ar, Ai, piv, best, ok, Rr, Ri, fr, fi):
    """Gaussian elimination with row pivoting of the augmented systems of the lanes, then back
    substitution: columns 8 and 9 become the Newton step and the tangent direction."""
    for col in range(NX):
        _pivots(n, col, Ar, Ai, piv, best, ok)
        for k in range(col, NA):                      # the pivot row R, gathered by selects
            for l in range(n):
                Rr[k, l], Ri[k, l] = Ar[col, k, l], Ai[col, k, l]
            for i in range(col + 1, NX):
                for l in range(n):
                    m = piv[l] == i
                    Rr[k, l] = Ar[i, k, l] if m else Rr[k, l]
                    Ri[k, l] = Ai[i, k, l] if m else Ri[k, l]
        for l in range(n):                            # 1 / pivot
            a, b = Rr[col, l], Ri[col, l]
            q = 1.0 / (a * a + b * b)
            best[l], fr[l] = a * q, -b * q
        for i in range(col + 1, NX):                  # row i (the old row col where it was the pivot)
            for l in range(n):
                m = piv[l] == i
                a = Ar[col, col, l] if m else Ar[i, col, l]
                b = Ai[col, col, l] if m else Ai[i, col, l]
                fi[l] = a * fr[l] + b * best[l]
                Ar[i, col, l] = a * best[l] - b * fr[l]
            for k in range(col + 1, NA):
                for l in range(n):
                    m = piv[l] == i
                    a = Ar[col, k, l] if m else Ar[i, k, l]
                    b = Ai[col, k, l] if m else Ai[i, k, l]
                    f, g = Ar[i, col, l], fi[l]
                    Ar[i, k, l] = a - (f * Rr[k, l] - g * Ri[k, l])
                    Ai[i, k, l] = b - (f * Ri[k, l] + g * Rr[k, l])
        for k in range(col, NA):
            for l in range(n):
                Ar[col, k, l], Ai[col, k, l] = Rr[k, l], Ri[k, l]
    _back(n, Ar, Ai)


@_jit
def _back(n, Ar, Ai):
    """Back substitution of the two right-hand sides (columns 8, 9) on the triangular factor."""
    for i in range(NX - 1, -1, -1):
        for k in range(i + 1, NX):
            for r in range(NX, NA):
                for l in range(n):
                    a, b, yr, yi = Ar[i, k, l], Ai[i, k, l], Ar[k, r, l], Ai[k, r, l]
                    Ar[i, r, l] -= a * yr - b * yi
                    Ai[i, r, l] -= a * yi + b * yr
        for l in range(n):
            a, b = Ar[i, i, l], Ai[i, i, l]
            q = 1.0 / (a * a + b * b)
            a, b = a * q, -b * q
            for r in range(NX, NA):
                yr, yi = Ar[i, r, l], Ai[i, r, l]
                Ar[i, r, l], Ai[i, r, l] = yr * a - yi * b, yr * b + yi * a


@_jit
def _set_time(l, t, gamma, taur, taui, dtau):
    """tau = t / (t + gamma (1 - t)) of lane l, and dtau/dt."""
    den = t + gamma * (1.0 - t)
    tau = t / den
    taur[l], taui[l], dtau[l] = tau.real, tau.imag, gamma / (den * den)


@_jit
def _predict(l, V, Sf, Xr, Xi):
    """The predicted point at the target time of lane l into its iterate (Euler on the first
    step, then the cubic Hermite extrapolation of the last two points, :func:`._kernels._predict`)."""
    t, tp, tn = Sf[l, F_T], Sf[l, F_TPREV], Sf[l, F_TN]
    if tp < 0.0:
        h = tn - t
        for k in range(NX):
            z = V[l, V_X, k] + h * V[l, V_DX, k]
            Xr[k, l], Xi[k, l] = z.real, z.imag
        return
    D = t - tp
    s = (tn - tp) / D
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    for k in range(NX):
        z = h00 * V[l, V_XPREV, k] + h10 * D * V[l, V_DPREV, k] + h01 * V[l, V_X, k] + h11 * D * V[l, V_DX, k]
        Xr[k, l], Xi[k, l] = z.real, z.imag


@_jit
def _next(l, gamma, V, Sf, Si, Xr, Xi, taur, taui, dtau, go):
    """Start the next correction of lane l (a step if ``go``, t < 1 and steps remain, else the
    end game); True if the path is done (its end point in V[l, V_X])."""
    t = Sf[l, F_T]
    Si[l, I_IT], Sf[l, F_PREV] = 0, np.inf
    if go and t < 1.0 and Si[l, I_STEPS] < HEXAPOD_FK_MAX_STEPS:
        Si[l, I_STEPS] += 1
        h = min(Sf[l, F_H], 1.0 - t)
        Sf[l, F_H] = h
        Sf[l, F_TN] = 1.0 if t + h >= 1.0 else t + h
        _predict(l, V, Sf, Xr, Xi)
        _set_time(l, Sf[l, F_TN], gamma, taur, taui, dtau)
        Si[l, I_PHASE] = TRACK
        return False
    if t < 1.0 - HEXAPOD_FK_END_ZONE:
        return True
    for k in range(NX):
        Xr[k, l], Xi[k, l] = V[l, V_X, k].real, V[l, V_X, k].imag
    _set_time(l, 1.0, gamma, taur, taui, dtau)
    Si[l, I_PHASE] = END
    return False


@_jit
def _newton(l, Ar, Ai, Xr, Xi, ok, Sf, Si):
    """Apply lane l's Newton step; returns (converged, failed) of its correction."""
    phase, it = Si[l, I_PHASE], Si[l, I_IT]
    iters = 3 if phase == TRACK else HEXAPOD_FK_END_ITER
    first = HEXAPOD_FK_CORRECTOR_FIRST if phase == TRACK else np.inf
    tol = 0.0 if phase == END else HEXAPOD_FK_CORRECTOR_TOL
    if not ok[l]:
        return False, True
    step, size = 0.0, 0.0
    for k in range(NX):
        Xr[k, l] += Ar[k, NX, l]
        Xi[k, l] += Ai[k, NX, l]
        step += Ar[k, NX, l] ** 2 + Ai[k, NX, l] ** 2
        size += Xr[k, l] ** 2 + Xi[k, l] ** 2
    step, size = math.sqrt(step), max(math.sqrt(size), SCALE_FLOOR)
    if it == 0 and step > first * size:
        return False, True
    if step <= tol * size or (it > 0 and step * step <= tol * size * Sf[l, F_PREV]):
        return True, False
    Sf[l, F_PREV], Si[l, I_IT] = step, it + 1
    return False, it + 1 >= iters


@_jit
def _update(l, gamma, Ar, Ai, Xr, Xi, ok, V, Sf, Si, taur, taui, dtau):
    """Lane l after a round: continue its correction, accept or refuse, start the next one;
    True if the path is done (its end point in V[l, V_X], t reached and steps in Sf, Si)."""
    conv, fail = _newton(l, Ar, Ai, Xr, Xi, ok, Sf, Si)
    if not (conv or fail):
        return False
    phase = Si[l, I_PHASE]
    if phase == TRACK and fail:
        Sf[l, F_H] *= 0.5
        if Sf[l, F_H] < HEXAPOD_FK_STEP_MIN:
            return _next(l, gamma, V, Sf, Si, Xr, Xi, taur, taui, dtau, False)   # end game or done
        return _next(l, gamma, V, Sf, Si, Xr, Xi, taur, taui, dtau, True)
    for k in range(NX):
        if phase == TRACK:
            V[l, V_XPREV, k], V[l, V_DPREV, k] = V[l, V_X, k], V[l, V_DX, k]
        V[l, V_X, k] = complex(Xr[k, l], Xi[k, l])
        V[l, V_DX, k] = complex(Ar[k, NX + 1, l], Ai[k, NX + 1, l]) * dtau[l]
    if phase == END or (phase == START and fail):
        return True
    if phase == START:
        Sf[l, F_T], Sf[l, F_TPREV], Sf[l, F_H], Si[l, I_STEPS] = 0.0, -1.0, HEXAPOD_FK_STEP0, 0
    else:
        Sf[l, F_TPREV], Sf[l, F_T] = Sf[l, F_T], Sf[l, F_TN]
        Sf[l, F_H] *= HEXAPOD_FK_STEP_GROWTH[Si[l, I_IT]]
    return _next(l, gamma, V, Sf, Si, Xr, Xi, taur, taui, dtau, True)


@_jit
def _move(src, dst, Xr, Xi, V, Sf, Si, taur, taui, dtau):
    """Copy lane src's state into lane dst."""
    for k in range(NX):
        Xr[k, dst], Xi[k, dst] = Xr[k, src], Xi[k, src]
    V[dst], Sf[dst], Si[dst] = V[src], Sf[src], Si[src]
    taur[dst], taui[dst], dtau[dst] = taur[src], taui[src], dtau[src]


@_jit
def _round(n, gamma, X, tend, steps, Ar, Ai, Xr, Xi, ok, V, Sf, Si, taur, taui, dtau):
    """The decisions after a round of n lanes; a finished lane writes its end point, t reached
    and steps (X, tend, steps at its path's index) and the last live lane takes its place.
    Returns the number of live lanes."""
    for l in range(n - 1, -1, -1):
        if _update(l, gamma, Ar, Ai, Xr, Xi, ok, V, Sf, Si, taur, taui, dtau):
            i = Si[l, I_IDX]
            X[i], tend[i], steps[i] = V[l, V_X], Sf[l, F_T], Si[l, I_STEPS]
            n -= 1
            if l != n:
                _move(n, l, Xr, Xi, V, Sf, Si, taur, taui, dtau)
    for l in range(n):
        ok[l] = True
    return n


@_jit
def _legs_table(P):
    """Per leg (a - b, a + b, r^2) (6, 7) of the parameter rows P (6, 7) = (a, b, r^2)."""
    Q = np.empty((6, 7), np.complex128)
    for j in range(6):
        for k in range(3):
            Q[j, k], Q[j, 3 + k] = P[j, k] - P[j, 3 + k], P[j, k] + P[j, 3 + k]
        Q[j, 6] = P[j, 6]
    return Q


@_jit
def track_lanes(X0, P0, P1, c, gamma, X, tend, steps, lw):
    """Track every start point X0[i] (n, 8) from the parameters P0 to P1 (:func:`._kernels.track_all`
    without the rcond): end points X (n, 8), time reached tend (n,) and steps (n,); lw the
    scratch arrays of :func:`lane_workspace` (for at least n lanes)."""
    Ar, Ai, Xr, Xi, Rr, Ri, best, fr, fi, piv, ok, V, Sf, Si, taur, taui, dtau = lw
    Q0, QD = _legs_table(P0), _legs_table(P1 - P0)
    n = X0.shape[0]
    for l in range(n):
        for k in range(NX):
            Xr[k, l], Xi[k, l] = X0[l, k].real, X0[l, k].imag
        Sf[l, F_T], Sf[l, F_TPREV], Sf[l, F_H], Sf[l, F_TN], Sf[l, F_PREV] = 0.0, -1.0, HEXAPOD_FK_STEP0, 0.0, np.inf
        Si[l, I_PHASE], Si[l, I_IT], Si[l, I_STEPS], Si[l, I_IDX] = START, 0, 0, l
        _set_time(l, 0.0, gamma, taur, taui, dtau)
        ok[l] = True
    while n > 0:
        _evaluate(n, Xr, Xi, taur, taui, Q0, QD, c, Ar, Ai)
        _eliminate(n, Ar, Ai, piv, best, ok, Rr, Ri, fr, fi)
        n = _round(n, gamma, X, tend, steps, Ar, Ai, Xr, Xi, ok, V, Sf, Si, taur, taui, dtau)


def lane_workspace(n=40):
    """The scratch arrays of :func:`track_lanes` for n lanes (a tuple, in its order)."""
    f = np.zeros
    return (f((NX, NA, n)), f((NX, NA, n)), f((NX, n)), f((NX, n)), f((NA, n)), f((NA, n)), f(n), f(n), f(n),
            f(n, np.int64), np.ones(n, np.bool_), f((n, 4, NX), np.complex128), f((n, 5)), f((n, 4), np.int64),
            f(n), f(n), f(n, np.complex128))


def main():
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
    from test_hexapod_fk import (DIETMAIER_BASE, DIETMAIER_LEGS, DIETMAIER_PLATFORM, legs_of, random_design,
                                 random_pose)

    from shrm.modules.hexapod.fk import _kernels as K
    from shrm.modules.hexapod.fk.solve import GAMMAS, _target, start_system
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--platforms", type=int, default=10, help="general platforms (and half as many planar, semi-regular)")
    a = ap.parse_args()
    rng, cases = np.random.default_rng(0), [(DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS)]
    for kind in ["general"] * a.platforms + ["planar", "semi-regular"] * (a.platforms // 2):
        b, p = random_design(rng, kind)
        q, pp = random_pose(rng)
        cases.append((b, p, legs_of(b, p, q, pp)))
    P0, c, X0 = start_system()
    n = X0.shape[0]
    wk, lw = K.workspace(), lane_workspace(n)
    Xa, ta, sa, rc = np.zeros_like(X0), np.zeros(n), np.zeros(n, np.int64), np.zeros(n)
    Xb, tb, sb = np.zeros_like(X0), np.zeros(n), np.zeros(n, np.int64)
    print(f"load average {os.getloadavg()[0]:.2f}")
    tk, tl = [], []
    for b, p, legs in cases:
        P1 = _target(b, p, legs)[0]
        for _ in range(2):                          # the first call compiles
            c0 = time.process_time()
            K.track_all(X0, P0, P1, c, GAMMAS[0], Xa, ta, sa, rc, wk)
            c1 = time.process_time()
            track_lanes(X0, P0, P1, c, GAMMAS[0], Xb, tb, sb, lw)
            c2 = time.process_time()
        tk.append(c1 - c0)
        tl.append(c2 - c1)
        d = np.abs(Xa / np.linalg.norm(Xa, axis=1)[:, None] - Xb / np.linalg.norm(Xb, axis=1)[:, None]).max()
        print(f"steps scalar {sa.sum():5d} lanes {sb.sum():5d}  end points differ by {d:.1e}  "
              f"CPU ms scalar {1e3 * (c1 - c0):.2f} lanes {1e3 * (c2 - c1):.2f}")
    print(f"CPU median ms: scalar {1e3 * np.median(tk):.2f}, lanes {1e3 * np.median(tl):.2f}")


if __name__ == "__main__":
    main()
