"""The certified path: the exact univariate, its proven real roots, one proven mode per root.

Why the count is proven (derivation/rps3.md): every real solution (theta_1, theta_2, theta_3)
of the three sides gives a real root t1 = tan(theta_1/2) of P (a common zero of the
resultants; t1 finite as P has its full degree 16).  A simple root carries at most one
solution (the order of P at t1 is at least the number of solutions above it).  For each
proven simple real root, a Krawczyk test proves one solution in a box whose t1 lies in that
root's enclosure: so each real root carries exactly one real mode, and the modes are as many
as the real roots.  A root of multiplicity m carries at most m solutions: it is decided by m
proven disjoint modes above it, or by a proof that none is real.  A module undecided so (a
singular mode, or P of lower degree) is relabelled cyclically (legs (r2, r3, r1): the base is symmetric under a third of a turn, the
mode the same), so that the univariate is in theta_2 or theta_3; a module where all three
fail raises a ShrmError.  Precision: CERTIFY_PREC_START bits, doubled until every mode is
decided and its box is at most RPS3_CERTIFY_BOX_RADIUS wide, up to CERTIFY_PREC_MAX.
"""
import numpy as np

from ....errors import ShrmError
from ....tolerances import CERTIFY_PREC_MAX, CERTIFY_PREC_START
from ..tolerances import RPS3_CERTIFY_BOX_RADIUS
from ..geometry import ik
from .exact import exact_univariate, flint_module, fmpq
from .modes import mode_boxes, no_real_mode, pose_balls, twisted_sign
from .result import CertifiedRps3Result

N_SLOTS = 16
#: a reported float is a ball's rounded mid: its radius is bumped by this many ulps
_ULPS = 2


def certified_fk_all(L, l, legs):
    """fk_all(..., certify=True) of checked L, l (...) and legs (..., 3) (m), solved in units
    of the power of two nearest L (exact)."""
    fl = flint_module()
    shape = L.shape
    s = 2.0 ** np.round(np.log2(L.reshape(-1)))
    Lf, lf, legsf = L.reshape(-1) / s, l.reshape(-1) / s, legs.reshape(-1, 3) / s[:, None]
    n = Lf.shape[0]
    roots, poses = np.full((n, N_SLOTS), np.nan + 0j), np.full((n, N_SLOTS, 3), np.nan)
    valid, twisted = np.zeros((n, N_SLOTS), bool), np.zeros((n, N_SLOTS), bool)
    radius, prec_used, count = np.full((n, N_SLOTS), np.nan), np.zeros(n, int), np.zeros(n, int)
    old = fl.ctx.prec
    try:
        for i in range(n):
            roots[i], poses[i], tw, radius[i], prec_used[i] = certify_module(Lf[i], lf[i], legsf[i])
            valid[i], twisted[i] = np.isfinite(poses[i, :, 0]) & ~tw, tw
            count[i] = valid[i].sum() + tw.sum()
    finally:
        fl.ctx.prec = old
    ls = np.where(twisted, -lf[:, None], lf[:, None])
    with np.errstate(invalid="ignore"):
        resid = np.max(np.abs(ik(Lf[:, None], ls, np.nan_to_num(poses)) - legsf[:, None, :]), -1) * s[:, None]
    resid = np.where(valid | twisted, resid, np.nan)
    poses[..., 0] *= s[:, None]
    rs = (lambda a, tail=(): a.reshape(shape + tail))
    return CertifiedRps3Result(
        roots=rs(roots, (N_SLOTS,)), poses=rs(np.where(valid[..., None], poses, np.nan), (N_SLOTS, 3)),
        valid=rs(valid, (N_SLOTS,)), residual=rs(resid, (N_SLOTS,)), count_certain=rs(np.ones(n, bool)),
        near_singular=rs(np.zeros((n, N_SLOTS), bool), (N_SLOTS,)), twisted=rs(twisted, (N_SLOTS,)),
        twisted_poses=rs(np.where(twisted[..., None], poses, np.nan), (N_SLOTS, 3)), count_proven=rs(count),
        radius=rs(radius, (N_SLOTS,)), precision_bits=rs(prec_used))


def certify_module(L, l, legs):
    """(roots (16,) complex, poses (16, 3), twisted (16,), radius (16,), precision) of one
    module at unit scale; the slots of the real roots first."""
    for k in range(3):
        legs_k = np.roll(legs, -k)
        P = exact_univariate(L, l, legs_k)
        if P.degree() != N_SLOTS:
            continue
        found = flint_module().fmpq_poly.complex_roots(P)
        real = [(z.real, m) for z, m in found if z.imag.is_zero()]
        out = _modes_of_roots(L, l, legs, legs_k, k, real)
        if out is None:
            continue
        slots = [complex(z.real.mid()) + 1j * float(z.imag.mid()) for z, m in found for _ in range(m)]
        slots.sort(key=lambda z: (z.imag != 0, z.real))
        return (np.array(slots), *out)
    raise ShrmError(f"fk_all(certify=True): the module L = {L}, l = {l}, legs {list(legs)} (units of a power of "
                    f"two) is not certified up to {CERTIFY_PREC_MAX} bits: a singular mode, or a lower degree, "
                    "in every leg's half-angle")


def _modes_of_roots(L, l, legs, legs_k, k, real):
    """(poses (16, 3), twisted (16,), radius (16,), precision) of the proven real roots ``real``
    ((arb, multiplicity) list) of the univariate of the relabelled legs legs_k = roll(legs, -k),
    or None when some root stays undecided up to CERTIFY_PREC_MAX bits.  A root of multiplicity
    m is decided when m disjoint modes are proven above it, or none with a proof that none is
    real (:func:`.modes.no_real_mode`)."""
    fl = flint_module()
    qk = (fmpq(L), fmpq(l), [fmpq(x) for x in legs_k])
    q = (qk[0], qk[1], [fmpq(x) for x in legs])
    prec = CERTIFY_PREC_START
    while prec <= CERTIFY_PREC_MAX:
        fl.ctx.prec = prec
        boxes = _boxes(L, l, legs_k, qk, real, prec)
        wide = boxes is not None and any(x.rad() > RPS3_CERTIFY_BOX_RADIUS for b in boxes for x in b)
        if boxes is not None and not (wide and 2 * prec <= CERTIFY_PREC_MAX):
            boxes = [b[-k:] + b[:-k] if k else b for b in boxes]       # back to legs (r1, r2, r3)
            signs = [twisted_sign(q, b) for b in boxes]
            if not any(s.contains(0) for s in signs):
                return _poses(q, boxes, signs, prec)
        prec *= 2
    return None


def _boxes(L, l, legs_k, qk, real, prec):
    """The proven mode boxes of all real roots, or None when a root is undecided at ``prec``."""
    boxes = []
    for z, m in real:
        found = mode_boxes(L, l, legs_k, qk, z, prec)
        if len(found) != m and not (not found and no_real_mode(qk, z)):
            return None
        boxes += found
    return boxes


def _poses(q, boxes, signs, prec):
    """The float poses (mids), twisted flags and radii (Z/L, rad) of the proven boxes."""
    poses, twisted, radius = np.full((N_SLOTS, 3), np.nan), np.zeros(N_SLOTS, bool), np.full(N_SLOTS, np.nan)
    L = float(q[0])
    for i, (b, s) in enumerate(zip(boxes, signs)):
        tw = s.upper() < 0
        balls = pose_balls(q, b, -1 if tw else 1)
        poses[i] = [float(x.mid()) for x in balls]
        wrap = np.angle(np.exp(1j * poses[i, 1]))
        poses[i, 1], twisted[i] = wrap, tw
        ulp = _ULPS * np.spacing(np.abs(poses[i]))
        radius[i] = max(float(balls[0].rad()) / L + ulp[0] / L, float(balls[1].rad()) + ulp[1],
                        float(balls[2].rad()) + ulp[2]) + abs(wrap - float(balls[1].mid())) % (2 * np.pi) * 0
    return poses, twisted, radius, prec
