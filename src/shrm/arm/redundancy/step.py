"""One null-space step of :func:`~shrm.arm.redundancy.solve.arm_ik_redundant`: the task's
Jacobian and null space, the prioritised descent direction, and the QP that keeps the linearised
clearances, the strokes and the trust region (docs/redundancy.md, "Method")."""
import numpy as np
from scipy.linalg import null_space
from scipy.optimize import minimize

from ...scene.body import module_twists, point_jacobian

from ...tolerances import REDUNDANCY_QP_FTOL


def task_jacobian(arm, poses, frames, full):
    """C (6 or 3, n * dof): the end's twist (v of o_n, omega; m_10) per unit leg rate."""
    tw = module_twists(arm, poses, frames)
    on = frames.platform2world[-1, :3, 3]
    Cv = point_jacobian(on[None], [arm.n], tw, frames)[0].reshape(3, -1)
    if not full:
        return Cv
    Cw = np.moveaxis(tw[1], 1, 0).reshape(3, -1)  # (3, n * dof): every module turns the end
    return np.vstack([Cv, Cw])


def prioritised_direction(C, grads):
    """The descent direction (n * dof,) of objectives grouped by priority: ``grads`` a list, in
    order of priority, of each level's weighted gradient (n * dof,); level l descends in the null
    space of the task C and of the gradients of the levels before it."""
    rows = [C]
    d = np.zeros(C.shape[1])
    for g in grads:
        N = null_space(np.vstack(rows))
        if N.shape[1] == 0:
            break
        d -= N @ (N.T @ g)
        rows.append(g[None])
    return d


def qp_step(C, d, G, b, lo, hi):
    """dr (n * dof,) nearest d with C dr = 0, G dr >= b and lo <= dr <= hi (all m), or None
    when the QP fails (SLSQP in the null-space coordinates z, dr = N z)."""
    N = null_space(C)
    if N.shape[1] == 0:
        return None
    z0 = N.T @ d
    cons = [{"type": "ineq", "fun": lambda z: N @ z - lo, "jac": lambda z: N},
            {"type": "ineq", "fun": lambda z: hi - N @ z, "jac": lambda z: -N}]
    if len(b):
        A = G @ N
        cons.append({"type": "ineq", "fun": lambda z: A @ z - b, "jac": lambda z: A})
    if all(np.all(c["fun"](z0) >= 0) for c in cons):
        return N @ z0
    res = minimize(lambda z: 0.5 * np.sum((z - z0) ** 2), np.zeros_like(z0), jac=lambda z: z - z0,
                   constraints=cons, method="SLSQP", options={"maxiter": 100, "ftol": REDUNDANCY_QP_FTOL})
    if not res.success:
        return None
    return N @ res.x
