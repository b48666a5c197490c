"""The platform rotation of a 2-UPS/PS+RPS module as a unit quaternion (paper Eq. 4d)."""
import numpy as np


def platform_quaternion(beta, lam):
    """Unit quaternion (..., 4), (w, x, y, z), of R = Rx(beta) Ry(lambda) (Eq. 4d): the product
    of the half-angle quaternions of Rx(beta) and Ry(lambda).  beta, lam (...) in rad."""
    cb, sb, cl, sl = np.cos(beta / 2), np.sin(beta / 2), np.cos(lam / 2), np.sin(lam / 2)
    return np.stack([cb * cl, sb * cl, cb * sl, sb * sl], -1)
