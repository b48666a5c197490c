"""The certified modes of a module with r1 = r3 exactly (d = 0), from exact branch polynomials.

With d = 0, Eq. (7a) reads sqrt(3) l (2 z c - s) sin lambda = 0 and the resultant is not
squarefree; the modes split exactly into two branches (units of L, w = z**2, P and Q as in
:mod:`.modes`):

- S_sigma (sin lambda = 0, cos lambda = sigma = +-1): c = Q - sigma, and (7b) with c**2 + s**2
  = 1 is F_sigma(w) = 4 l**2 w (1 - c**2) - (P + 2 l c)**2 = 0 (a cubic, leading term -4 w**3).
  A root w > 0 gives the modes (+-z, +-beta, lambda) with s = (P + 2 l c)/(2 l z); w = 0
  gives beta from c alone: two modes when c**2 < 1, one when c**2 = 1 (exact rationals).
- T (2 z c = s, lambda = +-acos kappa, kappa = Q - c): c**2 (1 + 4 w) = 1 and (7b) give
  G(w) = P**2 (1 + 4 w) - 4 l**2 (2 w - 1)**2 = 0 (leading term 4 w**3), c = P / (2 l (2 w - 1)).
  A root with |kappa| < 1 gives four modes (+-z, +-beta, +-lambda), |kappa| > 1 none, and
  |kappa| = 1 is a mode of S (not counted twice).  kappa = sigma exactly is decided by the
  gcd of G with N_sigma(w) = (Q - sigma) 2 l (2 w - 1) - P; w = 1/2 (c = +-1/sqrt 3, two
  points, kappa irrational so never +-1) and w = 0 (s = 0, one point, exact) are taken out first.

Roots come from flint's rigorous isolation (distinct roots; real ones exactly real).
"""
from ....errors import ShrmError
from ....tolerances import CERTIFY_PREC_MAX, CERTIFY_PREC_START
from ._flint import flint_module
from .exact import w_polynomial
from .modes import angle, wrap_mid
from .roots import isolate_roots


def _polys(fl, em):
    """(P, Q, F_plus, F_minus, G, N_plus, N_minus) as fmpq_poly in w."""
    lr = em.l
    w = fl.fmpq_poly([0, 1])
    P = (em.R[1] - 1 - lr * lr) - w
    Q = fl.fmpq_poly([(3 * (1 + lr * lr) - em.S) / (3 * lr), 1 / lr])
    F = {sg: 4 * lr * lr * w * (1 - (Q - sg) ** 2) - (P + 2 * lr * (Q - sg)) ** 2 for sg in (1, -1)}
    G = P * P * (1 + 4 * w) - 4 * lr * lr * (2 * w - 1) ** 2
    N = {sg: (Q - sg) * 2 * lr * (2 * w - 1) - P for sg in (1, -1)}
    return P, Q, F, G, N


def _positive_real_roots(fl, poly, prec):
    """Arb balls of the distinct real roots w > 0 of fmpq_poly ``poly`` (w = 0 not a root)."""
    if poly.degree() < 1:
        return []
    num = poly.numer()
    while True:
        rs = [r for r in isolate_roots(num, prec) if r.real]
        if not any(r.box.real.contains(0) for r in rs):
            return [r.box.real for r in rs if r.box.real.lower() > 0]
        prec *= 2
        if prec > CERTIFY_PREC_MAX:
            raise ShrmError("certify: a root sign undecided at the precision cap")


def _strip(poly, root):
    """poly divided by (w - root) as often as root is a root of it (exact)."""
    fl = flint_module()
    lin = fl.fmpq_poly([-root, 1])
    while poly.degree() >= 1 and poly(root) == 0:
        poly = poly // lin
    return poly


def _branch_s(fl, em, F, sg, prec, out):
    """Modes of S_sigma: appended to ``out`` as (z, beta, lambda) balls."""
    lam = fl.arb(0) if sg == 1 else fl.arb.pi()
    lr = em.l
    if F(0) == 0:
        c0 = (3 * (1 + lr * lr) - em.S) / (3 * lr) - sg
        s2 = 1 - c0 * c0
        if s2 >= 0:
            for sign in ((1, -1) if s2 > 0 else (1,)):
                out.append((fl.arb(0), angle(fl, fl.arb(c0), sign * fl.arb(s2).sqrt()), lam))
    for w in _positive_real_roots(fl, _strip(F, 0), prec):
        z = w.sqrt()
        c = (3 * (w + 1 + lr * lr) - fl.arb(em.S)) / (3 * fl.arb(lr)) - sg
        P = fl.arb(em.R[1] - 1 - lr * lr) - w
        s = (P + 2 * fl.arb(lr) * c) / (2 * fl.arb(lr) * z)
        b = angle(fl, c, s)
        out += [(z, b, lam), (-z, -b, lam)]


def _kappa_modes(fl, z, c, s, kappa, out):
    """The modes (z, beta, +-acos kappa) of a T point, if |kappa| < 1; False if undecided."""
    if (kappa.abs_upper() < 1):
        b, lam = angle(fl, c, s), kappa.acos()
        out += [(z, b, lam), (z, b, -lam)]
        return True
    return kappa.abs_lower() > 1


def _branch_t(fl, em, G, N, prec, out):
    """Modes of T appended to ``out``; False if a |kappa| < 1 test is undecided at prec."""
    lr = em.l
    q0 = (3 * (1 + lr * lr) - em.S) / (3 * lr)
    ok = True
    if G(0) == 0:  # z = 0: c = -P(0)/(2 l) = +-1, s = 0, kappa exact
        c0 = -(em.R[1] - 1 - lr * lr) / (2 * lr)
        kap = q0 - c0
        if kap * kap < 1:
            b, lam = angle(fl, fl.arb(c0), fl.arb(0)), fl.arb(kap).acos()
            out += [(fl.arb(0), b, lam), (fl.arb(0), b, -lam)]
    half = fl.fmpq(1, 2)
    if G(half) == 0:  # w = 1/2: c = +-1/sqrt(3), two points per z
        for zs in (1, -1):
            z = zs * fl.arb(half).sqrt()
            for cs in (1, -1):
                c = cs / fl.arb(3).sqrt()
                ok &= _kappa_modes(fl, z, c, 2 * z * c, q0 + fl.arb(half) / fl.arb(lr) - c, out)
    H = _strip(_strip(G, 0), half)
    H = H // H.gcd(H.derivative())
    for sg in (1, -1):
        H = H // H.gcd(N[sg])
    for w in _positive_real_roots(fl, H, prec):
        P = fl.arb(em.R[1] - 1 - lr * lr) - w
        c = P / (2 * fl.arb(lr) * (2 * w - 1))
        kappa = fl.arb(q0) + w / fl.arb(lr) - c
        for z in (w.sqrt(), -w.sqrt()):
            ok &= _kappa_modes(fl, z, c, 2 * z * c, kappa, out)
    return ok


def equal_legs_modes(em, L):
    """Certified modes of a module with r1 = r3: the same tuple as driver.certify_module."""
    from .driver import _floats
    fl = flint_module()
    prec = CERTIFY_PREC_START
    while True:
        with fl.ctx.workprec(prec):
            _, _, F, G, N = _polys(fl, em)
            balls = []
            for sg in (1, -1):
                _branch_s(fl, em, F[sg], sg, prec, balls)
            if _branch_t(fl, em, G, N, prec, balls):
                break
        prec *= 2
        if prec > CERTIFY_PREC_MAX:
            raise ShrmError("certify: r1 = r3 module undecided at the precision cap")
    roots = isolate_roots(w_polynomial(em), prec)
    w_mids = [complex(r.box.mid()) for r in roots for _ in range(r.mult)]
    modes, rads = [], []
    for bl in balls:
        m, r = _floats(bl, L, prec)
        modes.append(m)
        rads.append(r)
    return w_mids, modes, rads, prec
