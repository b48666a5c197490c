"""One compiled evaluation of the fast route at poses q: twists, legs, task, body, clearances
and the gradient rows of the pairs within the influence distance (:mod:`.kinematics`,
:mod:`.pairs`).

``lay`` (the arm, body and scene, fixed for a solve) and ``scr`` (the outputs, overwritten) are
tuples whose entries are named by :data:`LAYOUT` and :data:`SCRATCH` (shapes there).
"""
from numba import njit

from .kinematics import body, differences, legs, task, twists_of
from .pairs import gradient_rows, pair_clearances

#: the entries of ``lay``: actuated legs' joint centres LA (m_k0), LB (m_k1) (n, dof, 3);
#: segments' module smod (S,), ends SAl (m_k0), SBl (m_k1) (S, 3), radii srad (S,); discs'
#: module dmod (Dn,), radii drad (Dn,); pairs (Np, 3) (:func:`.pairs.pair_clearances`);
#: obstacle rows obst (K, ROW)
LAYOUT = ("LA", "LB", "smod", "SAl", "SBl", "srad", "dmod", "drad", "pairs", "obst")
#: the entries of ``scr``: V, W (n, dof, 3); dR (n, dof, 9), dp (n, dof, 3) (d M_k / d q_kj,
#: m_k0); r (n, dof), Jr (n, dof, dof); e (6,), C (6, N); SA, SB (S, 3), D (Dn, ROW), o (n, 3);
#: dist (Np,), exact (Np,) bool, wit (Np, WIT); active (Np,) int, G (Np, N) (wit and G may
#: come unzeroed: an evaluation writes a pair's rows before it reads them;
#: shrm.arm.redundancy.fast._WRITTEN_FIRST)
SCRATCH = ("V", "W", "dR", "dp", "r", "Jr", "e", "C", "SA", "SB", "D", "o", "dist", "exact", "wit", "active", "G")


@njit(cache=True)
def perturbed(q, h, Qb):
    """Qb (1 + 2 dof, n, dof): q, then q + h_j e_j and q - h_j e_j (coordinate j of every module)."""
    dof = q.shape[1]
    for a in range(Qb.shape[0]):
        Qb[a] = q
    for j in range(dof):
        for k in range(q.shape[0]):
            Qb[1 + j, k, j] += h[k, j]
            Qb[1 + dof + j, k, j] -= h[k, j]


@njit(cache=True)
def evaluate(Bb, Fb, h, target, full, lay, scr, want_pairs, influence, cull, iters_seg, iters_disc, analytic):
    """Fill ``scr`` at the poses whose frames are Bb[0], Fb[0]: with ``analytic``, from the
    module rates dR, dp that ``scr`` already holds (the type's ``local_rates``), else from the
    moved poses' frames Bb[1:], Fb[1:] (:func:`perturbed`; central differences); with
    ``want_pairs`` the clearances and the gradient rows of the exact pairs below ``influence``
    (m) (:func:`clearances`); returns how many rows (``active[:count]``, ``G[:count]``)."""
    LA, LB = lay[0], lay[1]
    V, W, dR, dp, r, Jr, e, C = scr[0], scr[1], scr[2], scr[3], scr[4], scr[5], scr[6], scr[7]
    dof = V.shape[1]
    if not analytic:
        differences(Bb[0], Fb[0], Bb[1:1 + dof], Fb[1:1 + dof], Bb[1 + dof:], Fb[1 + dof:], h, dR, dp)
    twists_of(Bb[0], Fb[0], dR, dp, V, W)
    legs(Bb[0], Fb[0], LA, LB, dR, dp, r, Jr)
    task(Fb[0], target, full, V, W, e, C)
    if not want_pairs:
        return 0
    return clearances(Bb, Fb, lay, scr, influence, cull, iters_seg, iters_disc)


@njit(cache=True)
def clearances(Bb, Fb, lay, scr, influence, cull, iters_seg, iters_disc):
    """The part of :func:`evaluate` with ``want_pairs`` after the kinematics: the body, the
    clearances and the gradient rows, at the frames Bb[0], Fb[0] whose twists (V, W) ``scr``
    already holds (an evaluation without pairs at the same frames, e.g. the last Newton step's);
    returns the count of rows."""
    LA, LB, smod, SAl, SBl, srad, dmod, drad, pairs, obst = lay
    V, W, dR, dp, r, Jr, e, C, SA, SB, D, o, dist, exact, wit, active, G = scr
    body(Bb[0], Fb[0], smod, SAl, SBl, dmod, drad, SA, SB, D, o)
    pair_clearances(pairs, obst, smod.shape[0], SA, SB, srad, D, cull, influence, iters_seg, iters_disc, dist, exact,
                    wit)
    count = 0
    for p in range(dist.shape[0]):
        if exact[p] and dist[p] < influence:
            active[count] = p
            count += 1
    gradient_rows(pairs, active[:count], smod.shape[0], SB, smod, dmod, wit, V, W, o, G[:count])
    return count
