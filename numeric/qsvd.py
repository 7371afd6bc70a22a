"""Quaternion singular value decomposition ``Q = U S V^H`` (float64), built on LAPACK.

Why: the structured solver of ``AX - YB = C`` wants an orthogonal change of coordinates
(and a diagonal preconditioner) in which the coefficient matrices become real diagonal.
That needs *quaternion* unitaries ``U``, ``V``; the complex SVD of the adjoint alone gives
complex unitaries that in general are not adjoints of quaternion matrices.

Method.  The complex adjoint ``chi(Q) = [[Q1, Q2], [-conj(Q2), conj(Q1)]]`` (``Q = Q1 + Q2 j``)
commutes with the antiunitary map ``J([x1; x2]) = [-conj(x2); conj(x1)]``:
``chi(Q) J(x) = J(chi(Q) x)``, and likewise for ``chi(Q)^H``.  So ``J`` maps singular vectors
to singular vectors of the same singular value, and ``x`` is always orthogonal to ``J(x)``;
this is why every singular value of ``chi(Q)`` appears twice.

A complex vector ``x = [x1; x2]`` of length ``2n`` is the first column of ``chi(q)`` for the
quaternion column ``q = x1 - conj(x2) j``; the second column is ``J(x)``.  Because chi is a
``*``-homomorphism, ``chi(p)^H chi(q) = chi(p^H q)``: quaternion columns are orthonormal
exactly when their complex vectors together with their ``J`` partners are orthonormal.

1. Take the full complex SVD of ``chi(Q)``.  Walk through the right singular vectors in
   descending singular value order, project each against the accepted vectors and their
   ``J`` partners (twice, for orthogonality to rounding), and accept the normalized
   remainder when its norm exceeds ``tau = min(1/2, 1/sqrt(n + 1))`` (see
   :func:`_accept_norm`: a plain 1/2 can end short inside a large degenerate cluster).
   The accepted vectors are the columns of ``V``.
2. The first ``r`` columns of ``U`` are ``Q v_i`` for the singular values above
   ``max(m, n) * eps * sigma_max``, orthonormalized in the same ``J``-closed way (a
   quaternion Gram-Schmidt: ``Q V_r = U_r R`` with ``R`` upper triangular, real positive
   diagonal and off-diagonal entries of the order of rounding); the remaining columns
   complete ``U`` from the left singular vectors (left null space first) by the same
   greedy procedure.
3. ``s`` is the real part of the diagonal of ``U^H Q V`` (clipped at 0), sorted descending
   together with the matching columns of ``U`` and ``V``.

>>> import numpy as np
>>> from dqverify.numeric.tiers import FLOAT64
>>> Q = QMatrix(np.random.default_rng(0).standard_normal((4, 3, 2)), FLOAT64)
>>> U, s, V = quaternion_svd(Q)
>>> bool(unitary_defect(U) < 1e-13 and unitary_defect(V) < 1e-13 and s[0] >= s[1] >= 0)
True
"""
from __future__ import annotations

import numpy as np

from .matrices import QMatrix
from .tiers import FLOAT64

__all__ = ["quaternion_svd", "unitary_defect", "j_partner", "complex_columns", "from_complex_columns"]


def j_partner(x: np.ndarray) -> np.ndarray:
    """``J([x1; x2]) = [-conj(x2); conj(x1)]`` applied to each column of a 2n x k array."""
    n = x.shape[0] // 2
    return np.concatenate([-np.conj(x[n:]), np.conj(x[:n])])


def complex_columns(Q: QMatrix) -> np.ndarray:
    """The first block column of ``chi(Q)``: column ``c`` represents quaternion column ``c``."""
    return Q.complex_adjoint()[:, :Q.shape[1]]


def from_complex_columns(x: np.ndarray) -> QMatrix:
    """Inverse of :func:`complex_columns`: the quaternion matrix whose adjoint is ``[x, J(x)]``."""
    return QMatrix.from_complex_adjoint(np.hstack([x, j_partner(x)]), FLOAT64)


def _accept_norm(dim: int) -> float:
    """Smallest remainder norm the greedy pass accepts when building a ``dim``-column unitary.

    A rejected candidate keeps a remainder of norm at most ``tau`` against the final basis, so
    inside an exactly degenerate cluster of quaternion dimension ``c`` the pass ends ``d >= 1``
    vectors short only if ``2d <= (c + d) tau^2``, i.e. ``tau^2 >= 2 / (c + 1)``.  ``tau = 1/2``
    is safe only for ``c <= 6`` (a 30-fold cluster does fail), hence ``tau^2 = 1 / (dim + 1)``
    beyond that.  Rounding leaves remainders of order ``eps * |Q| / gap``; where that is not
    small, the nearly equal singular values simply act as one cluster, which is harmless.
    """
    return min(0.5, 1.0 / np.sqrt(dim + 1.0))


def _extend_basis(basis: np.ndarray, candidates: np.ndarray, count: int, min_norm: float) -> tuple[np.ndarray, list[int]]:
    """Append normalized remainders of the candidate columns (in order) whose norm exceeds
    ``min_norm`` until ``basis`` has ``count`` columns; also return the accepted indices.
    """
    rows, have = candidates.shape[0], basis.shape[1]
    columns = np.zeros((rows, count), dtype=complex)       # filled in place: no per-step copies
    partners = np.zeros((rows, count), dtype=complex)
    columns[:, :have] = basis
    partners[:, :have] = j_partner(basis)
    taken: list[int] = []
    for index in range(candidates.shape[1]):
        if have == count:
            break
        rest = candidates[:, index]
        for _ in range(2):                                  # classical Gram-Schmidt, twice is enough
            current, twins = columns[:, :have], partners[:, :have]
            # A^H x as conj(A^T conj(x)): conjugating the vector, not the matrix
            rest = rest - current @ np.conj(current.T @ np.conj(rest)) - twins @ np.conj(twins.T @ np.conj(rest))
        norm = np.linalg.norm(rest)
        if norm > min_norm:
            columns[:, have] = rest / norm
            partners[:, have] = j_partner(columns[:, have:have + 1])[:, 0]
            have += 1
            taken.append(index)
    if have < count:
        raise ArithmeticError(f"J-closed completion found {have} of {count} columns")
    return columns, taken


def quaternion_svd(Q: QMatrix) -> tuple[QMatrix, np.ndarray, QMatrix]:
    """``Q = U S V^H`` for an m x n quaternion matrix (float64).

    Returns ``U`` (m x m unitary), ``s`` (length ``min(m, n)``, descending, >= 0) and ``V``
    (n x n unitary) with ``U^H Q V`` real diagonal with ``s`` on its diagonal, to rounding.
    Any tier is accepted and converted to float64 first.
    """
    if Q.tier != FLOAT64:
        Q = Q.to_tier(FLOAT64)
    m, n = Q.shape
    if m == 0 or n == 0:
        raise ValueError(f"quaternion_svd needs a nonempty matrix, got {m}x{n}")
    p = min(m, n)
    chi = Q.complex_adjoint()
    left, sigma, right_h = np.linalg.svd(chi, full_matrices=True)
    tol = FLOAT64.rank_cutoff(sigma[0], (m, n))

    xv, taken = _extend_basis(np.zeros((2 * n, 0), complex), right_h.conj().T, n, _accept_norm(n))
    rank = sum(1 for index in taken[:p] if index < sigma.size and sigma[index] > tol)

    images = chi @ xv[:, :rank]
    images = images / np.linalg.norm(images, axis=0)
    xu, _ = _extend_basis(np.zeros((2 * m, 0), complex), images, rank, 0.0)
    # left null space candidates first: the rest lie (to rounding) in the span of Q V_r
    candidates = np.hstack([left[:, 2 * rank:], left[:, :2 * rank]])
    xu, _ = _extend_basis(xu, candidates, m, _accept_norm(m))

    # top-left block of chi(U^H Q V) = chi(U)^H chi(Q) chi(V) holds its 1 and i parts
    s = np.maximum(np.diag(xu.conj().T @ chi @ xv).real[:p], 0.0)
    order = np.argsort(-s, kind="stable")
    xu[:, :p], xv[:, :p], s = xu[:, order], xv[:, order], s[order]
    return from_complex_columns(xu), s, from_complex_columns(xv)


def unitary_defect(U: QMatrix) -> float:
    """``max |U^H U - I|`` over all components (any tier; a float)."""
    return (U.H @ U).max_abs_difference(QMatrix.identity(U.shape[1], U.tier))
