"""Certified forward kinematics of one 2-UPS/PS+RPS module (test oracle, independent of shrm).

Imports nothing from shrm: the geometry is re-derived here from the joint positions.

Geometry (units: metres and radians; frames as in the paper's Sec. 2.1)
    Base frame m0 (origin O at the base centre), platform frame m1 (origin o at the platform
    centre).  Base joint centres in m0, platform joint centres in m1::

        A1 = ( sqrt(3) L/2, -L/2, 0),  A2 = (0, L, 0),  A3 = (-sqrt(3) L/2, -L/2, 0)
        B1 = ( sqrt(3) l/2, -l/2, 0),  B2 = (0, l, 0),  B3 = (-sqrt(3) l/2, -l/2, 0)

    Pose (Z, beta, lambda): o = (0, 0, Z) in m0 and the platform rotation R = Rx(beta) Ry(lambda);
    leg j has length r_j = |o + R B_j - A_j|.  Writing c, s = cos beta, sin beta and
    cl, sl = cos lambda, sin lambda, R (x, y, 0) = (x cl, y c + x sl s, y s - x sl c), and

        r2^2       = Z^2 + 2 l Z s - 2 L l c + L^2 + l^2                     (leg 2)
        r1^2+r3^2  = 2 (L^2 + l^2 + Z^2 - L l c / 2 - 3 L l cl / 2 - l Z s)   (sum)
        r1^2-r3^2  = sqrt(3) l sl (L s - 2 Z c)                              (difference)

Elimination (a route of its own: no half-angle substitution, a pseudo-remainder instead of a
Sylvester matrix).  With k = 2 L l, K = L^2 + l^2 - r2^2, E = Z^2 + K, h = 3 L l / 2,
D = r1^2 - r3^2, S = r1^2 + r3^2 (all exact rationals: every float is one):

    leg 2 gives c = (E + 2 l Z s) / k (L, l > 0), and then
    C'(Z, s) = k^2 (c^2 + s^2 - 1) = a s^2 + b s + c0,  a = 4 l^2 (Z^2 + L^2) > 0 for real Z,
    the sum gives cl = N / h with N = Z^2 + L^2 + l^2 - S/2 - E/4 - (3/2) l Z s,
    the difference gives sl = D k / (sqrt(3) l Mk), Mk = k (L s - 2 Z c) (linear in s), and
    cl^2 + sl^2 = 1 becomes Qk(Z, s) = 3 l^2 Mk^2 (N^2 - h^2) + k^2 h^2 D^2 = 0 (quartic in s).

    Qk = 0 is *equivalent* to "there is a real lambda": if Mk != 0 it is cl^2 + sl^2 = 1 for the
    cl, sl above; if Mk = 0 it says D = 0, and then the difference equation holds for every
    lambda and only cl = N / h (|cl| <= 1) constrains lambda.  Reducing Qk modulo C' in s,
    a^3 Qk = q C' + (u s + v), and the eliminant is

        P(Z) = a v^2 - b u v + c0 u^2   in Q[Z]   (= a^j Res_s(C', Qk), up to a constant).

Completeness.  Every real solution (Z, beta, lambda) gives a real (Z, s) with C' = Qk = 0, so s
is a common root of C' and u s + v at Z (a(Z) != 0), so P(Z) = 0: every real solution's Z is a
real root of P.  P is factored exactly into irreducibles over Z; the real roots of each
irreducible factor f are isolated rigorously by FLINT (``fmpz_poly.complex_roots``: balls that
provably contain exactly one root each, real roots with an exactly zero imaginary part).  At a
real root Z0 of f every real (s, lambda) is enumerated, with exact decisions by divisibility
(for g in Q[Z], g(Z0) = 0 iff f | g, since f is irreducible and f(Z0) = 0):

    branch A, f does not divide u: the only common root is s = -v(Z0)/u(Z0), real;
    branch B, f | u and f | v: both roots of C' are common; they are real iff the
        discriminant b^2 - 4 a c0 is >= 0 at Z0 (= 0 decided by f | disc, else by its sign);
    f | u but not v cannot happen (P(Z0) = a v^2 != 0); it is asserted.

    For each real (Z0, s), c = (E + 2 l Z0 s)/k and beta = atan2(s, c).  Lambda:
    D != 0: Mk != 0 (shown above), one lambda = atan2(sl, cl).
    D == 0 (r1 = r3): if Mk != 0 then N = +-h exactly (decided by divisibility): lambda = 0 or pi;
        if Mk = 0 then cl = N/h and lambda = +-acos(cl): two modes if |cl| < 1, one (0 or pi)
        if N = +-h, none if |cl| > 1.
    Every "is it zero" question about a quantity linear in s, p0(Z0) + p1(Z0) s, is decided
    exactly (branch A: f | (p0 u - p1 v); branch B: f | p1 and f | p0, or f | (a p0^2 - b p0 p1 +
    c0 p1^2) and then the root is the one whose ball contains 0); a quantity proven non-zero
    has its sign decided by ball arithmetic at a precision raised until the ball excludes 0.
    beta = pi (s = 0, c = -1), Z = 0 and double roots (tangent beta line, merging modes) need no
    special route: they are exact cases of the predicates above (s = 0 is decided exactly, so
    beta in (-pi, pi] is exactly pi there).

Each distinct real (Z, s, lambda) is one mode: distinct roots Z0, distinct roots s, +-lambda.

Second, independent proof of each mode: a Krawczyk test in arb on the three *raw* leg equations
|o + R B_j - A_j|^2 = r_j^2 in (Z, beta, lambda) (built from the joint positions, not from the
eliminant), around the mode's high-precision midpoint: success proves a unique real solution
in a box of the reported radius (it checks the derivation as well as the floats).  It fails,
as it must, at exactly singular modes (det J = 0, e.g. a double root); those rest on the
algebraic decision alone, and the record says so.

Undecidable inputs: if P is identically zero (u = v = 0 in Q[Z]: C' divides Qk, a continuum of
solutions), or L, l or r2 is not positive, ``exact_modes`` raises :class:`OracleUndecided`.
No other case is left undecided (the precision loop raises its precision up to 2^16 bits and
raises OracleUndecided only if that is exhausted, which has not been observed).

Accuracy of the returned floats: each of Z, beta, lambda is the midpoint of an arb ball whose
radius is below 2^-70 times its magnitude (or below 2^-1000 absolutely), i.e. within well under
1e-15 relative of the exact value (the float conversion adds at most half an ulp).
"""
from dataclasses import dataclass, field
from fractions import Fraction
import math
import time

import flint
from flint import arb, fmpq, fmpq_poly, fmpz_poly

__all__ = ["OracleResult", "OracleUndecided", "exact_modes", "eliminant", "legs_from_pose",
           "to_fmpq"]


class OracleUndecided(Exception):
    """The oracle cannot decide this module (continuum of solutions, or degenerate input)."""


@dataclass
class OracleResult:
    """Certified assembly modes of one module.

    count : int                 exact number of distinct real solutions (Z, beta, lambda)
    modes : list of (Z, beta, lambda) floats (m, rad, rad), beta, lambda in (-pi, pi],
            sorted by (Z, beta, lambda)
    proof : list of dict, one per mode, how it was decided: ``factor`` (index into the
            factorisation), ``factor_degree``, ``multiplicity`` (of that factor in P), ``root``
            (index among its real roots), ``Z_ball`` (FLINT's isolating ball), ``decisions``
            (branch A/B and each exact predicate used), ``krawczyk`` (result of the
            independent interval test on the leg equations)
    eliminant_degree : degree of P(Z) (before factoring)
    factors : list of (degree, multiplicity, number of real roots) of P's irreducible factors
    complex_im_min : smallest |Im Z| over the non-real roots of P's factors (inf if none),
            a measure of how close the module is to gaining two real modes
    prec : bits of precision at which every decision was made
    seconds : wall time of the call
    """
    count: int
    modes: list
    proof: list = field(default_factory=list)
    eliminant_degree: int = 0
    factors: list = field(default_factory=list)
    complex_im_min: float = math.inf
    prec: int = 0
    seconds: float = 0.0


def to_fmpq(x):
    """The exact rational value of a float (or int / Fraction) as flint.fmpq."""
    if isinstance(x, Fraction):
        return fmpq(x.numerator, x.denominator)
    p, q = float(x).as_integer_ratio() if not isinstance(x, int) else (x, 1)
    return fmpq(p, q)


def legs_from_pose(L, l, Z, beta, lam):
    """Leg lengths (r1, r2, r3) in m from the pose, in float64, from the joint positions
    (the geometry of the module docstring).  L, l, Z in m, beta, lam in rad."""
    c, s, cl, sl = math.cos(beta), math.sin(beta), math.cos(lam), math.sin(lam)
    h3 = math.sqrt(3.0) / 2
    out = []
    for (ax, ay), (bx, by) in zip(((h3 * L, -L / 2), (0.0, L), (-h3 * L, -L / 2)),
                                  ((h3 * l, -l / 2), (0.0, l), (-h3 * l, -l / 2))):
        px = bx * cl - ax
        py = by * c + bx * sl * s - ay
        pz = Z + by * s - bx * sl * c
        out.append(math.sqrt(px * px + py * py + pz * pz))
    return tuple(out)


# ---------------------------------------------------------------------------------------
# polynomials in s with coefficients in Q[Z]: lists [p0, p1, ...] of fmpq_poly
_Z = fmpq_poly([0, 1])


def _padd(p, q):
    n = max(len(p), len(q))
    return [(p[i] if i < len(p) else 0) + (q[i] if i < len(q) else 0) for i in range(n)]


def _pmul(p, q):
    out = [fmpq_poly(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] = out[i + j] + a * b
    return out


def _pscale(p, f):
    return [f * x for x in p]


def _system(L, l, r1, r2, r3):
    """The exact polynomials of the module docstring.  Returns a dict of fmpq / fmpq_poly."""
    L, l = to_fmpq(L), to_fmpq(l)
    R1, R2, R3 = (to_fmpq(r) ** 2 for r in (r1, r2, r3))
    Z = _Z
    k = 2 * L * l
    K = L * L + l * l - R2
    E = Z * Z + K
    h = fmpq(3, 2) * L * l
    D = R1 - R3
    S = R1 + R3
    Cp = [E * E - k * k, 4 * l * Z * E, 4 * l * l * Z * Z + k * k]          # C'(Z, s)
    Mk = [-2 * Z * E, fmpq_poly([2 * L * L * l]) - 4 * l * Z * Z]           # k (L s - 2 Z c)
    N = [Z * Z + L * L + l * l - S / 2 - E / 4, fmpq(-3, 2) * l * Z]        # h cl
    N2h2 = _padd(_pmul(N, N), [fmpq_poly([-h * h])])
    Qk = _padd(_pscale(_pmul(_pmul(Mk, Mk), N2h2), fmpq_poly([3 * l * l])),
               [fmpq_poly([k * k * h * h * D * D])])
    # pseudo-remainder of Qk by C' in s
    Rm = list(Qk)
    a, b, c0 = Cp[2], Cp[1], Cp[0]
    while len(Rm) > 2:
        d = len(Rm) - 1
        top = Rm[d]
        Rm = _pscale(Rm, a)
        for i, ci in enumerate(Cp):
            Rm[d - 2 + i] = Rm[d - 2 + i] - top * ci
        assert Rm[d].is_zero()
        Rm = Rm[:d]
        while len(Rm) > 1 and Rm[-1].is_zero():
            Rm = Rm[:-1]
    v = Rm[0]
    u = Rm[1] if len(Rm) > 1 else fmpq_poly(0)
    P = a * v * v - b * u * v + c0 * u * u
    return dict(R2=(R1, R2, R3), L=L, l=l, k=k, K=K, E=E, h=h, D=D, S=S, Cp=Cp, a=a, b=b, c0=c0, Mk=Mk, N=N,
                u=u, v=v, P=P, disc=b * b - 4 * a * c0)


def eliminant(L, l, r1, r2, r3):
    """The eliminant P(Z) of the module docstring as a primitive fmpz_poly (Z in m)."""
    P = _system(L, l, r1, r2, r3)["P"]
    if P.is_zero():
        return fmpz_poly(0)
    Pz = P.numer()
    cont = Pz.content()
    return fmpz_poly([x // cont for x in Pz.coeffs()])


# ---------------------------------------------------------------------------------------
class _NeedPrec(Exception):
    pass


def _ev(p, x):
    """Evaluate fmpq_poly p at the arb x (Horner)."""
    cs = p.coeffs()
    acc = arb(0)
    for cf in reversed(cs):
        acc = acc * x + arb(cf)
    return acc


def _sign(x):
    """Sign of an arb proven non-zero; raises _NeedPrec if the ball still contains 0."""
    if x > 0:
        return 1
    if x < 0:
        return -1
    raise _NeedPrec


def _divides(f, g):
    return g.is_zero() or (g % f).is_zero()


def _tight(x):
    m = abs(x.mid())
    r = x.rad()
    return r < arb(2) ** -1000 or r < m * arb(2) ** -70


def _atan2(y, x, y_zero):
    """atan2 in (-pi, pi] with y = 0 decided exactly (then x != 0, sign from the ball)."""
    if y_zero:
        return arb(0) if _sign(x) > 0 else arb.pi()
    _sign(y)
    return arb.atan2(y, x)


def _modes_at_root(sy, f, Z0, record):
    """All real (Z0, beta, lambda) at the real root Z0 (arb) of the irreducible factor f."""
    u, v, a, b, c0 = sy["u"], sy["v"], sy["a"], sy["b"], sy["c0"]
    l, k, h, D, E = sy["l"], sy["k"], sy["h"], sy["D"], sy["E"]
    fu, fv = _divides(f, u), _divides(f, v)
    out = []
    if not fu:
        branch = "A"
        uz, vz = _ev(u, Z0), _ev(v, Z0)
        roots = [-vz / uz]

        def lin_zero(p0, p1, idx):
            return _divides(f, p0 * u - p1 * v)
    else:
        assert fv, "f | u without f | v contradicts P(Z0) = 0"
        branch = "B"
        disc = sy["disc"]
        az, bz = _ev(a, Z0), _ev(b, Z0)
        if _divides(f, disc):
            roots = [-bz / (2 * az)]
            record_disc = "disc = 0 (f | disc): one double root s"
        else:
            dz = _ev(disc, Z0)
            if _sign(dz) < 0:
                return [], "B: both roots of C' common, disc < 0: no real s"
            sq = dz.sqrt()
            roots = [(-bz - sq) / (2 * az), (-bz + sq) / (2 * az)]
            record_disc = "disc > 0: two real s"

        def lin_zero(p0, p1, idx):
            p0 = p0 if isinstance(p0, fmpq_poly) else fmpq_poly([p0])
            p1 = p1 if isinstance(p1, fmpq_poly) else fmpq_poly([p1])
            if _divides(f, p1):
                return _divides(f, p0)
            if not _divides(f, a * p0 * p0 - b * p0 * p1 + c0 * p1 * p1):
                return False
            if len(roots) == 1:
                return True
            vals = [_ev(p0, Z0) + _ev(p1, Z0) * s for s in roots]
            inz = [x.contains(0) for x in vals]
            if inz[idx] and not inz[1 - idx]:
                return True
            if inz[1 - idx] and not inz[idx]:
                return False
            raise _NeedPrec
    one = fmpq_poly([1])
    zero = fmpq_poly([0])
    for idx, s in enumerate(roots):
        notes = [branch if branch == "A" else "B: " + record_disc]
        s_zero = lin_zero(zero, one, idx)
        if s_zero:
            s = arb(0)
            notes.append("s = 0 exactly")
        c = (_ev(E, Z0) + 2 * arb(l) * Z0 * s) / arb(k)
        beta = _atan2(s, c, s_zero)
        Mk0, Mk1 = sy["Mk"]
        N0, N1 = sy["N"]
        Nz = _ev(N0, Z0) + _ev(N1, Z0) * s
        hz = arb(h)
        lams = []
        if D != 0:
            Mz = _ev(Mk0, Z0) + _ev(Mk1, Z0) * s
            _sign(Mz)
            sl = arb(D) * arb(k) / (arb(3).sqrt() * arb(l) * Mz)
            cl = Nz / hz
            lams.append(_atan2(sl, cl, False))
            notes.append("D != 0: Mk != 0, one lambda")
        else:
            m_zero = lin_zero(Mk0, Mk1, idx)
            np_zero = lin_zero(N0 - fmpq_poly([h]), N1, idx)
            nm_zero = lin_zero(N0 + fmpq_poly([h]), N1, idx)
            if not m_zero:
                assert np_zero or nm_zero, "D = 0, Mk != 0 requires N = +-h"
                lams.append(arb(0) if np_zero else arb.pi())
                notes.append("D = 0, Mk != 0: N = %sh exactly, sin(lambda) = 0" % ("+" if np_zero else "-"))
            else:
                notes.append("D = 0, Mk = 0 exactly: lambda free in the difference equation")
                if np_zero:
                    lams.append(arb(0))
                    notes.append("N = +h exactly: lambda = 0")
                elif nm_zero:
                    lams.append(arb.pi())
                    notes.append("N = -h exactly: lambda = pi")
                else:
                    cl = Nz / hz
                    if _sign(1 - cl * cl) > 0:
                        lam = arb.atan2((1 - cl * cl).sqrt(), cl)
                        lams += [lam, -lam]
                        notes.append("|cl| < 1: two modes +-lambda")
                    else:
                        notes.append("|cl| > 1: no real lambda")
        for lam in lams:
            for x in (Z0, beta, lam):
                if not _tight(x):
                    raise _NeedPrec
            out.append(((float(Z0.mid()), float(beta.mid()), float(lam.mid())), notes,
                        (Z0, beta, lam)))
    return out, None


def _leg_residuals_and_jacobian(sy, x):
    """F_j = |o + R B_j - A_j|^2 - r_j^2 and dF_j/d(Z, beta, lambda) in arb at x = (Z, beta,
    lambda) (arb balls), straight from the joint positions (not from the eliminant)."""
    L, l = arb(sy["L"]), arb(sy["l"])
    Z, b, lam = x
    c, s, cl, sl = b.cos(), b.sin(), lam.cos(), lam.sin()
    h3 = arb(3).sqrt() / 2
    F, J = [], []
    for (ax, ay), (bx, by), r2 in zip(((h3 * L, -L / 2), (arb(0), L), (-h3 * L, -L / 2)),
                                      ((h3 * l, -l / 2), (arb(0), l), (-h3 * l, -l / 2)),
                                      sy["R2"]):
        p = (bx * cl - ax, by * c + bx * sl * s - ay, Z + by * s - bx * sl * c)
        db = (arb(0), -by * s + bx * sl * c, by * c + bx * sl * s)
        dl = (-bx * sl, bx * cl * s, -bx * cl * c)
        F.append(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - arb(r2))
        J.append([2 * p[2], 2 * sum(pi * di for pi, di in zip(p, db)),
                  2 * sum(pi * di for pi, di in zip(p, dl))])
    return F, J


def _krawczyk(sy, balls):
    """Krawczyk test on the three leg equations in (Z, beta, lambda) around the mode's
    high-precision midpoint: returns a string, "unique root in box radius rho" when
    K(X) lies in the interior of X (existence and uniqueness of a real solution in X), or
    "failed: ..." (expected at singular modes: the algebraic decision above stands alone)."""
    m = [arb(x.mid()) for x in balls]
    Fm, Jm = _leg_residuals_and_jacobian(sy, m)
    try:
        Y = flint.arb_mat([[arb(e.mid()) for e in row] for row in Jm]).inv()
    except (ZeroDivisionError, ValueError):
        return "failed: J(mid) not invertible"
    Y = flint.arb_mat([[arb(Y[i, j].mid()) for j in range(3)] for i in range(3)])
    YF = Y * flint.arb_mat([[f] for f in Fm])
    delta = max(float(abs(YF[i, 0]).mid()) + float(YF[i, 0].rad()) for i in range(3))
    for rho in (1e3 * delta + 2.0 ** -(flint.ctx.prec - 8), max(delta, 1e-300) ** 0.5, 1e-20):
        X = [arb(mi, rho) for mi in m]
        _, JX = _leg_residuals_and_jacobian(sy, X)
        YJ = Y * flint.arb_mat(JX)
        K = []
        for i in range(3):
            ki = m[i] - YF[i, 0]
            for j in range(3):
                ki += ((1 if i == j else 0) - YJ[i, j]) * (X[j] - m[j])
            K.append(ki)
        if all(X[i].contains_interior(K[i]) for i in range(3)):
            return "unique root in box radius %.1e" % rho
    return "failed: no contraction (near-singular Jacobian)"


_PRECS = (128, 256, 512, 1024, 2048, 4096, 8192, 16384, 65536)


def exact_modes(L, l, r1, r2, r3):
    """Certified real assembly modes of one module.

    Parameters
    ----------
    L, l : float   base and platform circumradii (m), > 0
    r1, r2, r3 : float   leg lengths (m), r2 > 0
        Each float is taken as the exact rational it represents.

    Returns
    -------
    OracleResult  (exact count, modes as floats, a proof record per mode; see the module
    docstring for the completeness argument and the accuracy of the floats).

    Raises
    ------
    OracleUndecided  if the eliminant vanishes identically (a continuum of solutions) or the
    input is degenerate (L, l, r2 not positive).
    """
    t0 = time.perf_counter()
    if not (L > 0 and l > 0 and r2 > 0):
        raise OracleUndecided("L, l and r2 must be positive (got %r)" % ((L, l, r1, r2, r3),))
    sy = _system(L, l, r1, r2, r3)
    P = sy["P"]
    if P.is_zero():
        raise OracleUndecided("eliminant identically zero (C' divides Qk): continuum of "
                              "solutions for %r" % ((L, l, r1, r2, r3),))
    Pz = P.numer()
    _, facs = Pz.factor()
    old = flint.ctx.prec
    try:
        for prec in _PRECS:
            flint.ctx.prec = prec
            try:
                modes, proof, finfo, immin = [], [], [], math.inf
                for fi, (fz, mult) in enumerate(facs):
                    if fz.degree() < 1:
                        continue
                    f = fmpq_poly(fz)
                    roots = fz.complex_roots()
                    real = [r for r, _ in roots if r.imag.is_zero()]
                    for r, _ in roots:
                        if not r.imag.is_zero():
                            immin = min(immin, abs(float(r.imag.mid())))
                    finfo.append((fz.degree(), mult, len(real)))
                    for ri, r in enumerate(real):
                        Z0 = r.real
                        got, why = _modes_at_root(sy, f, Z0, None)
                        for pose, notes, balls in got:
                            modes.append(pose)
                            proof.append(dict(factor=fi, factor_degree=fz.degree(),
                                              multiplicity=mult, root=ri, decisions=notes,
                                              Z_ball=Z0.str(20, radius=True),
                                              krawczyk=_krawczyk(sy, balls)))
                break
            except _NeedPrec:
                continue
        else:
            raise OracleUndecided("precision exhausted at %d bits for %r" % (prec, (L, l, r1, r2, r3)))
    finally:
        flint.ctx.prec = old
    order = sorted(range(len(modes)), key=lambda i: modes[i])
    return OracleResult(count=len(modes), modes=[modes[i] for i in order],
                        proof=[proof[i] for i in order], eliminant_degree=P.degree(),
                        factors=finfo, complex_im_min=immin, prec=prec,
                        seconds=time.perf_counter() - t0)
