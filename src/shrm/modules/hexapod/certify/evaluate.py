"""F and its Jacobian at many points in double precision, and their absolute evaluations.

Every function here runs one straight-line program on (data, x); with ``absolute=True`` the same
program runs on |data|, |x| with every subtraction turned into an addition.  For IEEE double
arithmetic (complex products within sqrt(5) u, sums within u, u = 2^-53) the computed value of a
program of depth d differs from the exact one by at most ((1 + 3u)^d - 1) times the absolute
evaluation; the depth here is at most 24 (dot products of 8 counted as depth 8), so
HEXAPOD_CERTIFY_ROUNDING (2^-45 = 256 u, > 72 u) bounds the rounding error relative to the
absolute evaluation (docs/hexapod-certify.md).
"""
import numpy as np


def _parts(sy, x, absolute):
    """e, g (k, 4) and u_j = e b_j, v_j = a_j e (k, 6, 4) of points x (k, 8)."""
    x = np.abs(x) if absolute else x
    e, g = x[:, :4], x[:, 4:]
    Mu, Mv = sy.ops[absolute][:2]
    k = x.shape[0]
    return e, g, (e @ Mu).reshape(k, 6, 4), (e @ Mv).reshape(k, 6, 4)


def residual(sy, x, absolute=False):
    """F(x) (k, 8): the six legs f_j, e.g, c.e - 1 (abs: their absolute evaluations)."""
    e, g, u, v = _parts(sy, x, absolute)
    s = 1.0 if absolute else -1.0
    kap = sy.kappa_abs if absolute else sy.kappa
    N = np.sum(e * e, 1)
    gg = np.sum(g * g, 1)
    uv = np.sum(u * v, 2)
    gw = np.matmul(u + s * v, g[:, :, None])[..., 0]
    legs = kap[None, :] * N[:, None] + 4 * gg[:, None] + s * 2 * uv + 4 * gw
    chart = sy.abs_chart if absolute else sy.chart
    study = np.sum(e * g, 1)
    return np.concatenate([legs, study[:, None], (e @ chart + (1.0 if absolute else -1.0))[:, None]], 1)


def jacobian(sy, x, absolute=False, linear_only=False):
    """dF/dx (k, 8, 8) at x (k, 8) (abs: the absolute evaluation; ``linear_only`` drops the
    constant row of the chart, so that the result is the linear part of J: J(x) - J(y) =
    jacobian(x - y, linear_only=True))."""
    e, g, u, v = _parts(sy, x, absolute)
    x = np.abs(x) if absolute else x
    s = 1.0 if absolute else -1.0
    _, _, MRg, MLg, Rb, La = sy.ops[absolute]
    kap = sy.kappa_abs if absolute else sy.kappa
    k = x.shape[0]
    J = np.zeros((k, 8, 8), x.dtype)
    RbT_v = np.matmul(v[:, :, None, :], Rb[None])[:, :, 0, :]
    LaT_u = np.matmul(u[:, :, None, :], La[None])[:, :, 0, :]
    Tg = (g @ MRg + s * (g @ MLg)).reshape(k, 6, 4)
    J[:, :6, :4] = 2 * kap[None, :, None] * e[:, None, :] + s * 2 * (RbT_v + LaT_u) + 4 * Tg
    J[:, :6, 4:] = 8 * g[:, None, :] + 4 * (u + s * v)
    J[:, 6, :4], J[:, 6, 4:] = g, e
    if not linear_only:
        J[:, 7, :4] = sy.abs_chart if absolute else sy.chart
    return J


def norm_e(x, absolute=False):
    """N = e.e (k,) of points x (k, 8) (abs: sum |e_l|^2)."""
    e = np.abs(x[:, :4]) if absolute else x[:, :4]
    return np.sum(e * e, 1)
