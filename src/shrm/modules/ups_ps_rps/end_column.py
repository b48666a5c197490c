"""The end twist one unit leg rate of a 2-UPS/PS+RPS module gives (the compiled arm IK's
leg-to-end Jacobian columns, :mod:`._kernels.arm_ik.task`): arithmetic only, written once for
both engines (:mod:`shrm.numerics.primitives`).  Frames and units: :mod:`shrm.conventions`."""


def leg_end_column_cs(dZ, db, dl, cb, sb, G00, G01, G02, G10, G11, G12, G20, G21, G22, d0, d1, d2):
    """The end twist [v (m/s); omega (rad/s)] (m_10, v at o_n) that one unit leg rate (1 m/s) of a
    2-UPS/PS+RPS module gives, six values.

    (dZ [m/m], db, dl [rad/m]) is the pose rate per unit leg rate (a column of the inverse of the
    3x3 leg Jacobian d r / d(Z, beta, lambda)); cb, sb: cos and sin of the module's beta; G: the
    rotation R(m_10 <- m_i0) of its base frame, row-major; d = o_n - o_i (m, m_10), from the
    module's platform centre to the end.  The module twist in m_i0 is v = (0, 0, dZ) at o_i and
    omega = (db, cb dl, sb dl) (R = Rx(beta) Ry(lambda)); in m_10 and moved to o_n,
    v_n = G v + (G omega) x d."""
    wx = G00 * db + G01 * (cb * dl) + G02 * (sb * dl)
    wy = G10 * db + G11 * (cb * dl) + G12 * (sb * dl)
    wz = G20 * db + G21 * (cb * dl) + G22 * (sb * dl)
    vx = G02 * dZ + (wy * d2 - wz * d1)
    vy = G12 * dZ + (wz * d0 - wx * d2)
    vz = G22 * dZ + (wx * d1 - wy * d0)
    return vx, vy, vz, wx, wy, wz
