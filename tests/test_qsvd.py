"""Quaternion SVD: unitarity, real diagonal U^H Q V, and singular values against the real
representation (an independent reference: each quaternion singular value appears 4 times).

Test unitaries come from a quaternion Gram-Schmidt written here with QMatrix arithmetic
only, so inputs with known singular values do not depend on the code under test.
"""
from __future__ import annotations

import numpy as np
import pytest

from dqverify.numeric import EXACT, FLOAT64, QMatrix
from dqverify.numeric.qsvd import complex_columns, from_complex_columns, j_partner, quaternion_svd, unitary_defect

TOL = 1e-13


def random_q(m: int, n: int, seed: int) -> QMatrix:
    return QMatrix(np.random.default_rng(seed).standard_normal((4, m, n)), FLOAT64)


def column(A: QMatrix, c: int) -> QMatrix:
    return QMatrix(A.data[:, :, c:c + 1], FLOAT64)


def gram_schmidt_unitary(n: int, seed: int) -> QMatrix:
    """A random n x n quaternion unitary: modified Gram-Schmidt (twice) in quaternion arithmetic."""
    A = random_q(n, n, seed)
    done: list[QMatrix] = []
    for c in range(n):
        v = column(A, c)
        for _ in range(2):
            for q in done:
                v = v - q @ (q.H @ v)          # q (q^H v): the quaternion coefficient on the right
        done.append(v.scale(1.0 / np.sqrt(v.norm_squared())))
    return QMatrix(np.concatenate([q.data for q in done], axis=2), FLOAT64)


def with_singular_values(values: list[float], m: int, n: int, seed: int) -> QMatrix:
    """``W1 diag(values) W2`` (m x n) with independent quaternion unitaries W1, W2."""
    D = np.zeros((4, m, n))
    D[0, range(len(values)), range(len(values))] = values
    return gram_schmidt_unitary(m, seed) @ QMatrix(D, FLOAT64) @ gram_schmidt_unitary(n, seed + 1)


def reference_singular_values(Q: QMatrix) -> np.ndarray:
    """Every 4th singular value of the 4m x 4n real representation."""
    sigma = np.linalg.svd(Q.real_representation(), compute_uv=False)
    return np.sort(sigma)[::-1][::4][:min(Q.shape)]


def assert_svd(Q: QMatrix) -> tuple[QMatrix, np.ndarray, QMatrix]:
    m, n = Q.shape
    U, s, V = quaternion_svd(Q)
    assert U.shape == (m, m) and V.shape == (n, n) and s.shape == (min(m, n),)
    assert U.tier.name == V.tier.name == "float64" and s.dtype == np.float64
    assert unitary_defect(U) < TOL and unitary_defect(V) < TOL
    assert np.all(s >= 0) and np.all(np.diff(s) <= 0)
    scale = max(1.0, float(s[0]))
    D = np.zeros((4, m, n))
    D[0, range(s.size), range(s.size)] = s
    assert (U.H @ Q @ V).max_abs_difference(QMatrix(D, FLOAT64)) < TOL * scale
    assert (U @ QMatrix(D, FLOAT64) @ V.H).max_abs_difference(Q) < TOL * scale
    assert np.max(np.abs(s - reference_singular_values(Q))) < TOL * scale
    return U, s, V


@pytest.mark.parametrize("shape", [(1, 1), (3, 3), (2, 5), (5, 2), (12, 12), (7, 12), (12, 7)])
def test_random_shapes(shape):
    assert_svd(random_q(*shape, seed=sum(shape)))


@pytest.mark.parametrize("shape", [(1, 1), (3, 4), (4, 3)])
def test_zero_matrix(shape):
    _, s, _ = assert_svd(QMatrix.zeros(*shape, FLOAT64))
    assert np.all(s == 0)


@pytest.mark.parametrize("m, r, n", [(5, 2, 4), (4, 1, 6), (8, 3, 8), (12, 5, 7)])
def test_exact_rank_deficient_products(m, r, n):
    Q = random_q(m, r, seed=m) @ random_q(r, n, seed=n + 100)
    _, s, _ = assert_svd(Q)
    assert np.all(s[r:] < 1e-13 * s[0]) and s[r - 1] > 1e-3


@pytest.mark.parametrize("values, m, n", [
    ([1, 1, 2], 3, 3),
    ([3, 3, 3, 1, 1], 6, 5),
    ([2, 2, 2, 2], 4, 7),
    ([1, 1 + 1e-9, 2], 3, 3),
    ([1, 1 + 1e-12, 1 + 2e-12, 5, 5 + 1e-10], 5, 6),
    ([1, 1e-6, 1e-12], 4, 3),
])
def test_known_singular_values(values, m, n):
    Q = with_singular_values(values, m, n, seed=7)
    _, s, _ = assert_svd(Q)
    assert np.max(np.abs(s - np.sort(values)[::-1])) < 1e-13 * max(values)


def test_large_scale_and_exact_tier_input():
    assert_svd(random_q(4, 6, seed=3).scale(1e8))
    Q = QMatrix.random_integer(3, 4, np.random.default_rng(5), EXACT)
    U, s, _ = quaternion_svd(Q)
    assert U.tier.name == "float64"
    assert np.max(np.abs(s - reference_singular_values(Q.to_tier(FLOAT64)))) < TOL * s[0]


def test_columns_of_q_v_over_s_are_u():
    Q = random_q(5, 3, seed=11)
    U, s, V = quaternion_svd(Q)
    QV = (Q @ V).data[:, :, :3] / s
    assert np.max(np.abs(QV - U.data[:, :, :3])) < TOL


def test_j_commutes_with_complex_adjoint_and_column_correspondence():
    Q, X = random_q(4, 3, seed=1), random_q(3, 2, seed=2)
    chi, x = Q.complex_adjoint(), complex_columns(X)
    assert np.allclose(chi @ j_partner(x), j_partner(chi @ x), atol=1e-14)
    assert np.allclose(Q.H.complex_adjoint() @ j_partner(chi @ x), j_partner(chi.conj().T @ chi @ x), atol=1e-13)
    assert np.allclose(X.complex_adjoint(), np.hstack([x, j_partner(x)]), atol=0)
    assert from_complex_columns(x) == X
    assert np.allclose(chi @ x, complex_columns(Q @ X), atol=1e-14)


def test_gram_schmidt_helper_is_unitary():
    assert unitary_defect(gram_schmidt_unitary(6, seed=4)) < 1e-14


@pytest.mark.parametrize("values, m, n", [([1.0] * 30, 30, 40), ([2.0] * 10 + [1.0] * 10, 24, 20)])
def test_large_degenerate_cluster(values, m, n):
    # A greedy pass with a fixed acceptance norm of 1/2 ends short here (30-fold cluster).
    Q = with_singular_values(values, m, n, seed=5)
    U, s, V = quaternion_svd(Q)
    D = np.zeros((4, m, n))
    D[0, range(s.size), range(s.size)] = s
    assert unitary_defect(U) < TOL and unitary_defect(V) < TOL
    assert (U.H @ Q @ V).max_abs_difference(QMatrix(D, FLOAT64)) < 1e-13 * s[0]
    assert np.max(np.abs(s - np.sort(values)[::-1])) < 1e-13 * s[0]
