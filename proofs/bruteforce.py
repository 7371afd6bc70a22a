"""Ground truth without pseudoinverses: exact RREF solution sets and minimal norms.

These functions decide consistency, the dimension of a solution set and the minimal
(weighted) norm element of it from the reduced row echelon form over Q alone, so the
checks that use them share no code with the pseudoinverse formulas they test.
"""
from __future__ import annotations

from dataclasses import dataclass

import flint
import numpy as np

from dqverify.numeric import EXACT, DQMatrix
from dqverify.numeric.axyb import brute_force_matrix, hermitian_basis_matrix, rhs_vector

__all__ = ["SolutionSet", "solution_set", "min_weighted_norm_solution", "axyb_ground_truth",
           "hermitian_ground_truth", "random_low_rank", "random_hermitian"]


@dataclass(frozen=True)
class SolutionSet:
    consistent: bool
    particular: np.ndarray | None     # n x 1
    null_basis: np.ndarray            # n x d (columns)

    @property
    def dimension(self) -> int:
        return int(self.null_basis.shape[1])


def solution_set(M: np.ndarray, c: np.ndarray) -> SolutionSet:
    """``{x : M x = c}`` over Q from the RREF of ``[M | c]``."""
    rows, cols = M.shape
    augmented = EXACT.to_flint(np.hstack([M, c]))
    reduced, rank = augmented.rref()
    pivots = []
    col = 0
    for row in range(rank):
        while reduced[row, col] == 0:
            col += 1
        pivots.append(col)
    consistent = cols not in pivots
    free = [j for j in range(cols) if j not in pivots]
    basis = EXACT.zeros((cols, len(free)))
    for k, f in enumerate(free):
        basis[f, k] = flint.fmpq(1)
        for row, pc in enumerate(pivots):
            if pc < cols:
                basis[pc, k] = -reduced[row, f]
    if not consistent:
        return SolutionSet(False, None, basis)
    particular = EXACT.zeros((cols, 1))
    for row, pc in enumerate(pivots):
        particular[pc, 0] = reduced[row, cols]
    return SolutionSet(True, particular, basis)


def min_weighted_norm_solution(M: np.ndarray, c: np.ndarray, weight: np.ndarray | None = None) -> np.ndarray:
    """The least-squares solution of ``M x = c`` of least ``x^T W x`` (W diagonal positive, default I).

    Least squares first: the solutions of the normal equations ``M^T M x = M^T c``, which are
    always consistent; then the minimum of the weighted norm over that affine set, from
    ``(N^T W N) t = -N^T W x_p`` solved exactly.
    """
    normal = solution_set(EXACT.matmul(M.T, M), EXACT.matmul(M.T, c))
    assert normal.consistent
    x_p, N = normal.particular, normal.null_basis
    if N.shape[1] == 0:
        return x_p
    NW = N.T if weight is None else EXACT.matmul(N.T, weight)
    lhs = EXACT.to_flint(EXACT.matmul(NW, N))
    rhs = EXACT.to_flint(-EXACT.matmul(NW, x_p))
    t = EXACT.from_flint(lhs.solve(rhs))
    return x_p + EXACT.matmul(N, t)


def random_low_rank(rng: np.random.Generator, m: int, n: int, rank: int | None = None, bound: int = 2) -> DQMatrix:
    """An integer DQ matrix of at most the given (standard-part) rank, as F G, on purpose."""
    if rank is None or rank >= min(m, n):
        return DQMatrix.random_integer(m, n, rng, bound=bound)
    if rank == 0:
        return DQMatrix.zeros(m, n)
    return DQMatrix.random_integer(m, rank, rng, bound=bound) @ DQMatrix.random_integer(rank, n, rng, bound=bound)


def random_hermitian(rng: np.random.Generator, n: int, bound: int = 2) -> DQMatrix:
    """An integer n x n Hermitian DQ matrix, X + X^H for a random integer X."""
    X = DQMatrix.random_integer(n, n, rng, bound=bound)
    return X + X.H


def axyb_ground_truth(A: DQMatrix, B: DQMatrix, C: DQMatrix) -> dict:
    """Brute force for AX - YB = C: the matrix from the map, the solution set, the minimal norm."""
    M = brute_force_matrix(A, B)
    c = rhs_vector(C)
    space = solution_set(M, c)
    return {"matrix": M, "rhs": c, "space": space, "minimal": min_weighted_norm_solution(M, c)}


def hermitian_ground_truth(A: DQMatrix, B: DQMatrix, C: DQMatrix) -> dict:
    """Brute force for Hermitian X, Y: coordinates w in the Hermitian basis (built from the map),
    minimizing the F^R-norm ``w^T (H^T H) w``; returns psi^c(V_r) stacked (X; Y)."""
    n = A.shape[0]
    M = brute_force_matrix(A, B)
    H = hermitian_basis_matrix(n)
    zero = EXACT.zeros(H.shape)
    big = np.block([[H, zero], [zero, H]])
    system = EXACT.matmul(M, big)
    c = rhs_vector(C)
    space = solution_set(system, c)
    w = min_weighted_norm_solution(system, c, EXACT.matmul(big.T, big))
    return {"system": system, "space": space, "basis": big, "minimal": EXACT.matmul(big, w), "rhs": c}
