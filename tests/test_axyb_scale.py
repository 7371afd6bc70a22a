"""The structured AX - YB = C solver on the hard inputs of issue #15.

Rank-deficient standard parts with ranks chosen on purpose (0, 1, n/2, n - 1, n), zero dual
parts, non-square and non-onto shapes (m = p = 2n, m > n < p), inconsistent right-hand sides,
and the Hermitian problem (Algorithm 4.3, corrected (11)); float64 and mp.

References, none of them the code under test:
* the dense solvers of ``numeric.axyb`` (pinv of the formed [U V], or of ``M P``);
* brute force: the real matrix of the map built column by column (``brute_force_matrix``),
  restricted to an orthonormal basis of the Hermitian pairs for the Hermitian problem, solved
  by numpy's SVD pseudoinverse or LAPACK's complete orthogonal decomposition (``gelsy``);
* the exact minimal-norm solution (flint) for the mp tier.
"""
from __future__ import annotations

import zlib

import numpy as np
import pytest
import scipy.linalg

from dqverify.numeric import FLOAT64, DQMatrix, QMatrix, mp_tier
from dqverify.numeric.axyb import (brute_force_matrix, hermitian_basis_matrix, rhs_vector, solve_axyb,
                                   solve_axyb_hermitian)
from dqverify.numeric.axyb_structured import solve_axyb_structured

TOL = 1e-10


def _seed(*parts) -> int:
    return zlib.crc32(repr(parts).encode())


def _relative(solution, X_ref, Y_ref) -> float:
    x = np.concatenate([np.ravel(np.array(solution.X.data, dtype=float)), np.ravel(np.array(solution.Y.data, dtype=float))])
    y = np.concatenate([np.ravel(np.asarray(X_ref, dtype=float)), np.ravel(np.asarray(Y_ref, dtype=float))])
    ref = np.linalg.norm(y)
    return float(np.linalg.norm(x - y) / ref) if ref > 0 else float(np.linalg.norm(x))


def _q(rng, m, n, rank=None):
    """A quaternion m x n component array of the given rank (a product of random factors)."""
    rank = min(m, n) if rank is None else rank
    if rank == 0:
        return np.zeros((4, m, n))
    if rank == min(m, n):
        return rng.standard_normal((4, m, n))
    return (QMatrix(rng.standard_normal((4, m, rank)), FLOAT64) @ QMatrix(rng.standard_normal((4, rank, n)), FLOAT64)).data


def _dq(rng, m, n, rank=None, dual=True):
    dual_part = rng.standard_normal((4, m, n)) if dual else np.zeros((4, m, n))
    return DQMatrix(np.concatenate([_q(rng, m, n, rank), dual_part]), FLOAT64)


def _general(m, n, p, rank_a=None, rank_b=None, dual=True, seed=0):
    rng = np.random.default_rng(seed)
    return (_dq(rng, m, n, rank_a, dual), _dq(rng, n, p, rank_b, dual),
            DQMatrix(rng.standard_normal((8, m, p)), FLOAT64))


def _brute_force(A, B, C, driver="svd"):
    """Minimal-norm least-squares solution of the real system built column by column."""
    M = np.array(brute_force_matrix(A, B), dtype=float)
    c = np.array(rhs_vector(C), dtype=float).ravel()
    if driver == "svd":
        z = np.linalg.pinv(M, rcond=1e-11) @ c
    else:                                    # complete orthogonal decomposition, minimal norm
        z = scipy.linalg.lstsq(M, c, cond=1e-11, lapack_driver="gelsy")[0]
    (m, n), (_, p) = A.shape, B.shape
    return z[:8 * n * p].reshape(8, n, p), z[8 * n * p:].reshape(8, m, n)


def _hermitian_brute_force(A, B, C):
    """Minimal-norm Hermitian least-squares solution: the brute-force matrix on an orthonormal
    basis of the Hermitian pairs (columns of H_D over their norms: an isometry onto that subspace)."""
    n = A.shape[0]
    M = np.array(brute_force_matrix(A, B), dtype=float)
    H = np.array(hermitian_basis_matrix(n, FLOAT64), dtype=float)
    H = H / np.linalg.norm(H, axis=0)
    Z = np.zeros_like(H)
    J = np.block([[H, Z], [Z, H]])
    z = J @ (np.linalg.pinv(M @ J, rcond=1e-11) @ np.array(rhs_vector(C), dtype=float).ravel())
    return z[:8 * n * n].reshape(8, n, n), z[8 * n * n:].reshape(8, n, n)


def _assert_converged(solution):
    details = solution.details
    assert details["converged"] is True, details["stop_reason"]
    assert isinstance(details["iterations"], int) and details["iterations"] >= 0
    assert details["relative_residual"] >= 0
    assert details["normal_residual"] is None or details["normal_residual"] <= 1e-10


# --- general problems: ranks chosen on purpose -----------------------------------------------------

RANK_CASES = [  # (m, n, p, rank A_st, rank B_st, dual parts)
    (4, 4, 4, 0, 0, True),          # both standard parts zero: only the dual block couples
    (4, 4, 4, 0, 4, True),
    (4, 4, 4, 3, 3, True),          # rank n - 1 both
    (4, 4, 4, 2, 2, True),          # rank n / 2 both: inactive cells
    (4, 4, 4, 3, 0, True),
    (4, 4, 4, 2, 2, False),         # zero dual parts: two decoupled diagonal problems
    (4, 4, 4, 0, 0, False),         # A = B = 0: the solution is zero
    (5, 3, 5, 3, 3, True),          # m > n < p: not onto
    (6, 3, 6, 2, 1, True),          # m = p = 2n and rank-deficient
    (3, 5, 2, 3, 2, True),          # n > m, p: wide and tall
    (2, 3, 4, 1, 3, False),
    (3, 5, 4, 2, 2, True),          # inactive grid with X rows and Y columns that D never reaches
    (6, 4, 5, 2, 3, True),
]


@pytest.mark.parametrize("case", RANK_CASES, ids=lambda c: "m{}n{}p{}-ra{}-rb{}-{}".format(*c[:5], "dual" if c[5] else "nodual"))
def test_general_rank_cases_match_dense_and_brute_force(case):
    m, n, p, ra, rb, dual = case
    A, B, C = _general(m, n, p, ra, rb, dual, seed=_seed(case))
    structured = solve_axyb_structured(A, B, C)
    _assert_converged(structured)
    dense = solve_axyb(A, B, C)
    X_ref, Y_ref = _brute_force(A, B, C)
    assert _relative(dense, X_ref, Y_ref) <= TOL            # the two references agree
    assert _relative(structured, X_ref, Y_ref) <= TOL
    assert structured.consistent == dense.consistent


def test_general_zero_problem_gives_zero():
    A, B, C = _general(3, 3, 3, 0, 0, False, seed=1)
    solution = solve_axyb_structured(A, B, C)
    _assert_converged(solution)
    assert np.abs(np.asarray(solution.X.data)).max() == 0 and np.abs(np.asarray(solution.Y.data)).max() == 0


@pytest.mark.parametrize("shape, ranks", [((12, 12, 12), (6, 6)), ((16, 8, 16), (8, 8)), ((12, 12, 12), (11, 0))],
                         ids=["n12-half", "ls-m16n8", "n12-r11-r0"])
def test_general_medium_sizes_match_brute_force(shape, ranks):
    """Medium sizes through the real linear system (LAPACK gelsy: QR with pivoting, minimal norm)."""
    A, B, C = _general(*shape, *ranks, seed=_seed(shape, ranks))
    structured = solve_axyb_structured(A, B, C)
    _assert_converged(structured)
    X_ref, Y_ref = _brute_force(A, B, C, driver="gelsy")
    assert _relative(structured, X_ref, Y_ref) <= TOL


def test_rank_deficient_keeps_left_preconditioning_and_non_onto_is_refined():
    """Rank n/2 standard parts: the zero rows are dropped and E M still gives M^+ c (one phase);
    m = p = 2n: K P_N is zero on the inactive dual rows, so the weighted phase is skipped for the
    least-squares residual (right preconditioner) and the consistent part (left preconditioner);
    the 6 x 4 x 5 case of RANK_CASES needs the weighted phase and then both."""
    A, B, C = _general(8, 8, 8, 4, 4, seed=3)
    half = solve_axyb_structured(A, B, C)
    _assert_converged(half)
    assert half.details["preconditioned"] and half.details["inactive_cells"] == 16
    assert half.details["inactive_block"]                     # the exact Schur block on the 4 x 4 grid
    assert [phase["method"] for phase in half.details["phases"]] == ["left-preconditioned LSQR"]
    A, B, C = _general(8, 4, 8, seed=4)
    ls = solve_axyb_structured(A, B, C)
    _assert_converged(ls)
    assert [phase["method"] for phase in ls.details["phases"]] == [
        "right-preconditioned LSQR for the least-squares residual", "left-preconditioned LSQR on the consistent part"]
    assert "K P_N is zero" in ls.details["strategy"]
    assert ls.details["normal_residual"] <= 1e-10 and ls.details["relative_residual"] > 0.1      # inconsistent


def test_non_convergence_is_reported():
    A, B, C = _general(6, 6, 6, 3, 3, seed=5)
    solution = solve_axyb_structured(A, B, C, maxiter=3)
    assert solution.details["converged"] is False
    assert solution.details["iterations"] <= 4 * 3              # 3 per phase, at most 4 phases
    assert solution.details["normal_residual"] > 1e-10
    H = solve_axyb_structured(A, B, C, hermitian=True, maxiter=5)
    assert H.details["converged"] is False and H.details["iterations"] == 5


# --- the Hermitian problem ---------------------------------------------------------------------------

HERMITIAN_CASES = [  # (n, rank A_st, rank B_st, dual parts)
    (1, 1, 1, True), (2, 2, 2, True), (3, 1, 3, True), (4, 4, 4, True), (4, 0, 4, True),
    (4, 3, 3, True), (3, 2, 2, False), (5, 5, 0, True), (6, 3, 6, True),
]


@pytest.mark.parametrize("case", HERMITIAN_CASES, ids=lambda c: "n{}-ra{}-rb{}-{}".format(*c[:3], "dual" if c[3] else "nodual"))
def test_hermitian_matches_dense_corrected_and_brute_force(case):
    n, ra, rb, dual = case
    A, B, C = _general(n, n, n, ra, rb, dual, seed=_seed("h", case))
    structured = solve_axyb_structured(A, B, C, hermitian=True)
    _assert_converged(structured)
    for M in (structured.X, structured.Y):
        assert M.max_abs_difference(M.H) < 1e-13
    dense = solve_axyb_hermitian(A, B, C)                    # corrected (11): (M P)^+ c
    X_ref, Y_ref = _hermitian_brute_force(A, B, C)
    assert _relative(dense, X_ref, Y_ref) <= TOL
    assert _relative(structured, X_ref, Y_ref) <= TOL


def test_hermitian_constructed_counterexample_minimal_norm():
    """A = [[1, 1], [0, 0]], B = 0, C = [[1, 0], [0, 0]]: Y is free, so minimal norm needs Y = 0,
    and (11) as printed returns a larger X (axyb:thm3.6/(11))."""
    data = np.zeros((8, 2, 2))
    data[0] = [[1, 1], [0, 0]]
    A, B = DQMatrix(data, FLOAT64), DQMatrix(np.zeros((8, 2, 2)), FLOAT64)
    c = np.zeros((8, 2, 2))
    c[0, 0, 0] = 1
    C = DQMatrix(c, FLOAT64)
    structured = solve_axyb_structured(A, B, C, hermitian=True)
    _assert_converged(structured)
    dense = solve_axyb_hermitian(A, B, C)
    assert _relative(structured, np.array(dense.X.data), np.array(dense.Y.data)) <= TOL
    assert np.abs(np.asarray(structured.Y.data)).max() == 0


def test_hermitian_medium_size_matches_dense():
    n = 10
    A, B, C = _general(n, n, n, seed=_seed("h-medium"))
    structured = solve_axyb_structured(A, B, C, hermitian=True)
    _assert_converged(structured)
    dense = solve_axyb_hermitian(A, B, C)
    assert _relative(structured, np.array(dense.X.data), np.array(dense.Y.data)) <= TOL


# --- mp ----------------------------------------------------------------------------------------------

def _integer_instance(m, n, p, rank_a, rank_b, seed):
    rng = np.random.default_rng(seed)

    def part(rows, cols, rank):
        if rank == 0:
            return QMatrix.zeros(rows, cols)
        return QMatrix.random_integer(rows, rank, rng, bound=2) @ QMatrix.random_integer(rank, cols, rng, bound=2)

    A = DQMatrix.from_parts(part(m, n, rank_a), QMatrix.random_integer(m, n, rng, bound=2))
    B = DQMatrix.from_parts(part(n, p, rank_b), QMatrix.random_integer(n, p, rng, bound=2))
    return A, B, DQMatrix.random_integer(m, p, rng, bound=3)


def _worst(tier, solution, exact) -> float:
    return float(max(abs(s - tier.scalar(e)) for s, e in zip(
        list(solution.X.data.flat) + list(solution.Y.data.flat), list(exact.X.data.flat) + list(exact.Y.data.flat))))


@pytest.mark.parametrize("shape, ranks", [((2, 2, 2), (1, 0)), ((3, 2, 3), (1, 1)), ((2, 2, 2), (0, 0))],
                         ids=["r1-r0", "m3n2p3-r1-r1", "r0-r0"])
def test_mp_rank_deficient_general_matches_exact(shape, ranks):
    A, B, C = _integer_instance(*shape, *ranks, seed=_seed("mp", shape, ranks))
    exact = solve_axyb(A, B, C)
    tier = mp_tier(30)
    solution = solve_axyb_structured(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier))
    _assert_converged(solution)
    assert _worst(tier, solution, exact) < 1e-24


def test_mp_hermitian_matches_exact():
    A, B, C = _integer_instance(2, 2, 2, 1, 2, seed=_seed("mp-h"))
    exact = solve_axyb_hermitian(A, B, C)
    tier = mp_tier(30)
    solution = solve_axyb_structured(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier), hermitian=True)
    _assert_converged(solution)
    assert _worst(tier, solution, exact) < 1e-24


# --- the Hermitian problem at scale (issue #15): eigenbasis pseudoinverse, right preconditioner -------

@pytest.mark.parametrize("n", [12])
def test_hermitian_eigenbasis_matches_brute_force(n):
    """Full-rank standard parts take the eigenbasis route (a handful of iterations), and give the
    brute-force minimal-norm Hermitian least-squares solution (numpy pinv of the real matrix of the
    map on an orthonormal basis of the Hermitian pairs)."""
    A, B, C = _general(n, n, n, seed=_seed("h-eig", n))
    structured = solve_axyb_structured(A, B, C, hermitian=True)
    _assert_converged(structured)
    assert structured.details["hermitian_method"] == "eigenbasis"
    assert structured.details["iterations"] <= 20
    X_ref, Y_ref = _hermitian_brute_force(A, B, C)
    assert _relative(structured, X_ref, Y_ref) <= TOL
    for M in (structured.X, structured.Y):
        assert M.max_abs_difference(M.H) < 1e-12


def test_hermitian_eigenbasis_matches_dense_corrected_11():
    n = 6
    A, B, C = _general(n, n, n, seed=_seed("h-eig-dense"))
    structured = solve_axyb_structured(A, B, C, hermitian=True)
    _assert_converged(structured)
    assert structured.details["hermitian_method"] == "eigenbasis"
    dense = solve_axyb_hermitian(A, B, C)
    assert _relative(structured, np.array(dense.X.data), np.array(dense.Y.data)) <= TOL


def test_hermitian_pseudoinverse_map_is_brute_force_pinv():
    """The preconditioner itself: T r equals pinv(M J) r for an arbitrary r (brute force), so
    T is the exact least-squares solver of the Hermitian problem, not only an approximation."""
    from dqverify.numeric.axyb_structured import HermitianEigen
    n = 5
    A, B, _ = _general(n, n, n, seed=_seed("h-T"))
    rng = np.random.default_rng(_seed("h-T-rhs"))
    C = DQMatrix(rng.standard_normal((8, n, n)), FLOAT64)
    H = HermitianEigen(A, B)
    X, Y = H.unknowns(H.T(H.rhs(C)))
    X_ref, Y_ref = _hermitian_brute_force(A, B, C)
    x = np.concatenate([np.ravel(X.data), np.ravel(Y.data)])
    y = np.concatenate([np.ravel(X_ref), np.ravel(Y_ref)])
    assert np.linalg.norm(x - y) / np.linalg.norm(y) <= 1e-11


def test_hermitian_at_n24_satisfies_independent_normal_equations():
    """n = 24 (where unpreconditioned LSQR did not converge): the normal equations of the Hermitian
    least-squares problem, recomputed with DQMatrix arithmetic (not the solver's operator):
    herm(A^* R) and herm(R B^*) (the adjoint of the map for the real inner product) vanish
    relative to ||A|| ||R||, with R = AX - YB - C."""
    from dqverify.numeric.axyb_structured import dual_adjoint_apply
    n = 24
    A, B, C = _general(n, n, n, seed=_seed("h-24"))
    solution = solve_axyb_structured(A, B, C, hermitian=True)
    _assert_converged(solution)
    R = (A @ solution.X - solution.Y @ B - C).data
    gx, gy = dual_adjoint_apply(FLOAT64, A.data, B.data, R)
    herm = lambda G: (DQMatrix(G, FLOAT64) + DQMatrix(G, FLOAT64).H).scale(0.5).data
    g = np.sqrt(np.sum(herm(gx) ** 2) + np.sum(herm(gy) ** 2))
    scale = max(np.linalg.norm(A.data), np.linalg.norm(B.data)) * np.linalg.norm(R)
    assert g / scale <= 1e-11
    assert np.linalg.norm(R) > 0.01 * np.linalg.norm(C.data)            # inconsistent: least squares


def test_hermitian_rank_deficient_falls_back_and_keeps_minimal_norm():
    """A_st of rank n - 2: M0 is rank-deficient (G has zero eigenvalues), the eigenbasis route
    refuses, and the unpreconditioned solver gives the brute-force minimal-norm solution."""
    n = 5
    A, B, C = _general(n, n, n, n - 2, n, seed=_seed("h-rank"))
    structured = solve_axyb_structured(A, B, C, hermitian=True)
    _assert_converged(structured)
    assert structured.details["hermitian_method"] == "unpreconditioned"
    assert "rank-deficient" in structured.details["eigenbasis_not_used"]
    X_ref, Y_ref = _hermitian_brute_force(A, B, C)
    assert _relative(structured, X_ref, Y_ref) <= TOL
