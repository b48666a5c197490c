"""3-vectors as tuples for the compiled inverse dynamics (:mod:`._kernels`): no allocation, the
arithmetic of numpy's row-by-row formulas; a rotation R is a row-major 9-tuple."""
from numba import njit

#: the kernels' floating-point flags: fused multiply-adds and reciprocals, no reassociation,
#: NaN and inf kept (a singular Jacobian still gives NaN)
FASTMATH = {"contract", "arcp"}


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def mul(s, a):
    return (s * a[0], s * a[1], s * a[2])


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def rot(R, x):
    """R x for R a row-major 9-tuple."""
    return (R[0] * x[0] + R[1] * x[1] + R[2] * x[2], R[3] * x[0] + R[4] * x[1] + R[5] * x[2],
            R[6] * x[0] + R[7] * x[1] + R[8] * x[2])


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def rot_t(R, x):
    """R^T x for R a row-major 9-tuple."""
    return (R[0] * x[0] + R[3] * x[1] + R[6] * x[2], R[1] * x[0] + R[4] * x[1] + R[7] * x[2],
            R[2] * x[0] + R[5] * x[1] + R[8] * x[2])
