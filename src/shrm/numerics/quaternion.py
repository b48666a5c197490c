"""Unit quaternions of rotation matrices (w, x, y, z), batched over leading axes."""
import numpy as np


def matrix_quaternion(R):
    """The unit quaternion (..., 4), (w, x, y, z) with w >= 0, of rotations R (..., 3, 3).

    Shepperd's method: of 1 + trace and 1 + 2 R_kk - trace (k = x, y, z), the largest is the
    one under the square root, so no division is by a small number."""
    R = np.asarray(R, float)
    t = np.trace(R, axis1=-2, axis2=-1)
    diag = [R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]]
    roots = np.stack([1.0 + t] + [1.0 + 2.0 * d - t for d in diag], -1)
    k = np.argmax(roots, -1)
    r = np.sqrt(np.maximum(np.take_along_axis(roots, k[..., None], -1)[..., 0], 0.0))
    h = 2.0 * r
    dw = (R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1])
    sxy, sxz, syz = R[..., 0, 1] + R[..., 1, 0], R[..., 0, 2] + R[..., 2, 0], R[..., 1, 2] + R[..., 2, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        cases = [np.stack([r / 2, dw[0] / h, dw[1] / h, dw[2] / h], -1),
                 np.stack([dw[0] / h, r / 2, sxy / h, sxz / h], -1),
                 np.stack([dw[1] / h, sxy / h, r / 2, syz / h], -1),
                 np.stack([dw[2] / h, sxz / h, syz / h, r / 2], -1)]
    q = np.choose(k[..., None], cases)
    return np.where(q[..., :1] < 0, -q, q)
