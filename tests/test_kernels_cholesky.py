"""The compiled solve of a Cholesky factor (shrm.numerics._kernels.linalg.cholesky_solve), shared by
the arm IK kernels' normal equations (2-UPS/PS+RPS, 6-UPS) and the redundancy QP's Newton step:
numpy's solve of the factored matrix, reading only the factor's lower triangle."""
import numpy as np
import pytest

from shrm.engine import numba_available

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra fast) is not installed")


@pytest.mark.parametrize("m", [1, 2, 3, 6])
def test_cholesky_solve_is_numpys_solve_of_the_factored_matrix(m):
    from shrm.numerics._kernels.linalg import cholesky_solve

    rng = np.random.default_rng(m)
    B = rng.normal(size=(m, m))
    H = B @ B.T + 0.1 * np.eye(m)
    G = np.linalg.cholesky(H)
    A = np.full((8, 8), np.nan)  # (larger than m, NaN above the diagonal: neither is read)
    A[:m, :m][np.tril_indices(m)] = G[np.tril_indices(m)]
    rhs = np.concatenate([rng.normal(size=m), [np.nan]])  # (entries past m are not read)
    y = np.empty(m)
    cholesky_solve(A, m, rhs, y)
    want = np.linalg.solve(H, rhs[:m])
    assert np.allclose(y, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    assert np.allclose(G @ (G.T @ y), rhs[:m], rtol=1e-12, atol=1e-12 * np.abs(rhs[:m]).max())
