"""The velocity-product term (d/dt J) t of a module Jacobian whose rows are point rows
[n^T, (d x n)^T] (m_i0, :meth:`shrm.modules.base.ModuleType.jacobian_rate`): written once for
every type whose Jacobian is made of such rows.

A row [n, d x n] applied to the twist t = [v at o_i; omega] is n . v_P, the rate of the point
P = o_i + d along n (v_P = v + omega x d).  Moving with the twist t (d' = omega x d):

    d/dt (row) . t = n' . v_P + n . (omega x (omega x d))

For a leg row n is the unit vector A -> P (A fixed in m_i0, length r): n' = (v_P - (n . v_P) n) / r,
so n' . v_P = (|v_P|^2 - (n . v_P)^2) / r.  For a constraint row n is fixed in m_i0: n' = 0.
Derivation: docs/dynamics.md (Accelerations).
"""
import numpy as np


def _split(twists, arms):
    """omega (..., 1, 3) and v_P (..., j, 3) of the points at arms (..., j, 3) from twists (..., 6)."""
    twists = np.asarray(twists, float)
    w = twists[..., None, 3:]
    return w, twists[..., None, :3] + np.cross(w, arms)


def centripetal(w, arms, normals):
    """n . (omega x (omega x d)) (..., j) for omega (..., 1, 3), arms d and normals n (..., j, 3)."""
    return np.einsum("...ja,...ja->...j", normals, np.cross(w, np.cross(w, arms)))


def leg_row_rates(legs_vec, arms, twists):
    """(d/dt row) . t (..., j) of leg rows: legs_vec (..., j, 3) the vectors A_j -> P_j (m, m_i0),
    arms (..., j, 3) the vectors o_i -> P_j (m, m_i0), twists (..., 6) (m/s, rad/s)."""
    w, vP = _split(twists, arms)
    r = np.linalg.norm(legs_vec, axis=-1)
    n = legs_vec / r[..., None]
    vn = np.einsum("...ja,...ja->...j", n, vP)
    return (np.einsum("...ja,...ja->...j", vP, vP) - vn * vn) / r + centripetal(w, arms, n)


def fixed_row_rates(normals, arms, twists):
    """(d/dt row) . t (..., j) of rows whose direction n (..., j, 3) is fixed in m_i0, at the
    points o_i + arms (..., j, 3) (m), for twists (..., 6) (m/s, rad/s)."""
    w, _ = _split(twists, arms)
    return centripetal(w, np.asarray(arms, float), np.broadcast_to(normals, np.shape(arms)))
