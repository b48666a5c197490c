"""Kinetic and potential energy of an arm's bodies from their poses alone (no shrm dynamics):
every body's pose from the modules' transforms and legs_layout, its velocities by central
differences of those poses in time.  The independent side of the power-balance tests."""
import numpy as np

from shrm.arm.fk import arm_fk_modules

#: 4th-order central differences: offsets and weights of f'(t) ~ sum w f(t + k h) / h
STENCIL = ((-2, 1 / 12), (-1, -8 / 12), (1, 8 / 12), (2, -1 / 12))


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def body_poses(arm, poses, inertia):
    """[(mass, centre (..., 3), R (..., 3, 3), inertia in the body frame (3, 3))] of every body
    of the arm at poses (..., n, dof), in m_10."""
    fr = arm_fk_modules(arm, poses, engine="numpy")
    out = []
    for k, m in enumerate(arm.modules):
        Rb, Ob = fr.base2world[..., k, :3, :3], fr.base2world[..., k, :3, 3]
        Rp, op = fr.platform2world[..., k, :3, :3], fr.platform2world[..., k, :3, 3]
        bodies = [(inertia.modules[k].platform, Rp, op)]
        if k == arm.n - 1:
            bodies.append((inertia.payload, Rp, op))
        for b, R, o in bodies:
            out.append((b.mass, o + R @ b.center, R, b.inertia))
        layout = m.legs_layout()
        for leg, li in zip(layout, inertia.legs_of(k, len(layout))):
            A = Ob + Rb @ np.asarray(leg.base, float)
            P = op + Rp @ np.asarray(leg.platform, float)
            u = _unit(P - A)
            kind = leg.joints[0]
            if kind == "P":
                R = Rb
            else:
                x = _unit(np.cross(Rb @ leg.axis, u)) if kind == "U" else Rb @ leg.axis
                R = np.stack([x, np.cross(u, x), u], -1)
            for mass, c, I in ((li.cylinder_mass, A + li.cylinder_center * u, li.cylinder_inertia),
                               (li.piston_mass, P - li.piston_center * u, li.piston_inertia)):
                out.append((mass, c, R, np.diag([I[0], I[0], I[1]])))
    return out


def energy(arm, pose_at, t, h, inertia):
    """(kinetic, potential) energy (J) at time t; pose_at(t) gives the poses (n, dof)."""
    at = [body_poses(arm, pose_at(t + k * h), inertia) for k, _ in STENCIL]
    now = body_poses(arm, pose_at(t), inertia)
    T = V = 0.0
    g = inertia.gravity
    for b, (mass, c, R, I) in enumerate(now):
        v = sum(w * at[s][b][1] for s, (_, w) in enumerate(STENCIL)) / h
        Rd = sum(w * at[s][b][2] for s, (_, w) in enumerate(STENCIL)) / h
        W = Rd @ R.T
        om = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
        T += 0.5 * mass * v @ v + 0.5 * om @ (R @ I @ R.T) @ om
        V -= mass * g @ c
    return T, V


def energy_rate(arm, pose_at, t, h, inertia):
    """d/dt (kinetic + potential) (W) at t by the same differences of :func:`energy`."""
    return sum(w * sum(energy(arm, pose_at, t + k * h, h, inertia)) for k, w in STENCIL) / h
