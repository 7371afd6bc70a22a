"""The structured AX - YB = C solver against independent references (issue #8).

References, none of them the code under test:
* the dense Algorithm 4.1 / corrected 4.3 in float64 (pinv of the formed [U V]);
* the exact minimal-norm solution (flint, the exact tier) for small integer instances;
* brute force: the matrix built column by column from the map, and numpy's pinv.
Relative differences are ``||(X, Y)_s - (X, Y)_ref||_F / ||(X, Y)_ref||_F``.
"""
from __future__ import annotations

import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dqverify.numeric import FLOAT64, DQMatrix, QMatrix, mp_tier
from dqverify.numeric.axyb import brute_force_matrix, rhs_vector, solve_axyb, solve_axyb_hermitian
from dqverify.numeric.axyb_structured import solve_axyb_structured

TOL = 1e-10


def _relative(solution, X_ref: np.ndarray, Y_ref: np.ndarray) -> float:
    x = np.array(solution.X.data, dtype=float)
    y = np.array(solution.Y.data, dtype=float)
    ref = np.sqrt(np.sum(X_ref ** 2) + np.sum(Y_ref ** 2))
    diff = np.sqrt(np.sum((x - X_ref) ** 2) + np.sum((y - Y_ref) ** 2))
    return diff / ref if ref > 0 else diff


def _q(rng, m, n):
    return rng.standard_normal((4, m, n))


def _low_rank_q(rng, m, n, r):
    if r == 0:
        return np.zeros((4, m, n))
    return (QMatrix(_q(rng, m, r), FLOAT64) @ QMatrix(_q(rng, r, n), FLOAT64)).data


def _instance(kind: str, m: int, n: int, p: int, seed: int):
    """Float64 instances; the rank-deficient ones are built as products on purpose."""
    rng = np.random.default_rng(seed)
    r = max(1, min(m, n, p) // 2)
    dq = lambda st_, du: DQMatrix(np.concatenate([st_, du]), FLOAT64)
    if kind == "generic":
        A, B = dq(_q(rng, m, n), _q(rng, m, n)), dq(_q(rng, n, p), _q(rng, n, p))
    elif kind == "low-rank-A":
        A, B = dq(_low_rank_q(rng, m, n, r), _q(rng, m, n)), dq(_q(rng, n, p), _q(rng, n, p))
    elif kind == "low-rank-both":         # standard parts not onto: inconsistent in general
        A, B = dq(_low_rank_q(rng, m, n, r), _q(rng, m, n)), dq(_low_rank_q(rng, n, p, r), _q(rng, n, p))
    elif kind == "low-rank-everything":   # dual parts low rank too: a rank-deficient [U V]
        A = dq(_low_rank_q(rng, m, n, r), _low_rank_q(rng, m, n, 1))
        B = dq(_low_rank_q(rng, n, p, r), _low_rank_q(rng, n, p, 1))
    elif kind == "integer":
        A = DQMatrix(rng.integers(-2, 3, (8, m, n)).astype(float), FLOAT64)
        B = DQMatrix(rng.integers(-2, 3, (8, n, p)).astype(float), FLOAT64)
    else:
        raise ValueError(kind)
    C = DQMatrix(rng.standard_normal((8, m, p)), FLOAT64)
    return A, B, C


SMALL_SHAPES = [(1, 1, 1), (3, 3, 3), (2, 3, 4), (4, 3, 2), (5, 2, 6), (3, 6, 2), (6, 5, 7), (8, 8, 8)]
KINDS = ["generic", "low-rank-A", "low-rank-both", "low-rank-everything", "integer"]


@pytest.mark.parametrize("shape", SMALL_SHAPES, ids=lambda s: "x".join(map(str, s)))
@pytest.mark.parametrize("kind", KINDS)
def test_structured_equals_dense(shape, kind):
    m, n, p = shape
    A, B, C = _instance(kind, m, n, p, seed=zlib.crc32(f"{shape}{kind}".encode()))
    dense = solve_axyb(A, B, C)
    structured = solve_axyb_structured(A, B, C)
    assert structured.details["converged"], structured.details["stop_reason"]
    assert _relative(structured, np.array(dense.X.data), np.array(dense.Y.data)) <= TOL
    assert structured.consistent == dense.consistent


@pytest.mark.parametrize("shape, kind", [((12, 12, 12), "generic"), ((12, 12, 12), "low-rank-both"),
                                         ((12, 5, 9), "low-rank-A"), ((5, 12, 7), "integer"),
                                         ((12, 3, 12), "low-rank-everything")],
                         ids=lambda v: "x".join(map(str, v)) if isinstance(v, tuple) else v)
def test_structured_equals_dense_up_to_twelve(shape, kind):
    """The issue's range m, n, p <= 12 at its corners (dense float64 takes seconds here)."""
    A, B, C = _instance(kind, *shape, seed=sum(shape))
    dense = solve_axyb(A, B, C)
    structured = solve_axyb_structured(A, B, C)
    assert _relative(structured, np.array(dense.X.data), np.array(dense.Y.data)) <= TOL
    assert structured.consistent == dense.consistent


@pytest.mark.parametrize("shape", [(2, 2, 2), (3, 2, 4), (4, 4, 4)])
def test_structured_equals_brute_force_pinv(shape):
    """Brute force: the real matrix of the map column by column, numpy's SVD pseudoinverse."""
    A, B, C = _instance("low-rank-both", *shape, seed=7)
    M = np.array(brute_force_matrix(A, B), dtype=float)
    z = np.linalg.pinv(M, rcond=1e-12) @ np.array(rhs_vector(C), dtype=float).ravel()
    m, n, p = shape
    zx, zy = z[:8 * n * p], z[8 * n * p:]
    # psi^c(V_r(.)) lists each component's row-major vectorization in turn: reshape back
    X_ref, Y_ref = zx.reshape(8, n, p), zy.reshape(8, m, n)
    assert _relative(solve_axyb_structured(A, B, C), X_ref, Y_ref) <= TOL


@st.composite
def exact_instances(draw):
    """Small integer instances with deliberately rank-deficient standard parts."""
    m, n, p = (draw(st.integers(1, 3)) for _ in range(3))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    ranks = (draw(st.integers(0, min(m, n))), draw(st.integers(0, min(n, p))))

    def part(rows, cols, rank):
        if rank == 0:
            return QMatrix.zeros(rows, cols)
        return QMatrix.random_integer(rows, rank, rng, bound=2) @ QMatrix.random_integer(rank, cols, rng, bound=2)

    A = DQMatrix.from_parts(part(m, n, ranks[0]), QMatrix.random_integer(m, n, rng, bound=2))
    B = DQMatrix.from_parts(part(n, p, ranks[1]), QMatrix.random_integer(n, p, rng, bound=2))
    C = DQMatrix.random_integer(m, p, rng, bound=3)
    return A, B, C


@settings(max_examples=30)
@given(exact_instances())
def test_structured_float64_matches_the_exact_solution(instance):
    A, B, C = instance
    exact = solve_axyb(A, B, C)                             # flint, minimal norm over Q
    X_ref = np.array(exact.X.data, dtype=float)
    Y_ref = np.array(exact.Y.data, dtype=float)
    structured = solve_axyb_structured(A.to_tier(FLOAT64), B.to_tier(FLOAT64), C.to_tier(FLOAT64))
    if not (X_ref.any() or Y_ref.any()):
        assert max(np.abs(np.array(structured.X.data)).max(), np.abs(np.array(structured.Y.data)).max()) < 1e-12
        return
    assert _relative(structured, X_ref, Y_ref) <= 1e-9
    assert structured.consistent == exact.consistent


@pytest.mark.parametrize("n, rank", [(2, 2), (3, 1), (5, 5), (5, 2)])
def test_structured_hermitian_equals_dense_corrected(n, rank):
    rng = np.random.default_rng(100 + n * 10 + rank)
    A = DQMatrix(np.concatenate([_low_rank_q(rng, n, n, rank), _q(rng, n, n)]), FLOAT64)
    B = DQMatrix(rng.standard_normal((8, n, n)), FLOAT64)
    C = DQMatrix(rng.standard_normal((8, n, n)), FLOAT64)
    dense = solve_axyb_hermitian(A, B, C)                   # corrected (11): (M P)^+ c
    structured = solve_axyb_structured(A, B, C, hermitian=True)
    assert _relative(structured, np.array(dense.X.data), np.array(dense.Y.data)) <= TOL
    for M in (structured.X, structured.Y):
        assert M.max_abs_difference(M.H) < 1e-13
    assert structured.consistent == dense.consistent


@pytest.mark.parametrize("shape", [(2, 2, 2), (3, 2, 3), (2, 3, 1)])
def test_structured_mp_tier_matches_exact_to_working_precision(shape):
    """mp (30 digits): the float64 SVD is re-orthonormalized in mp, the operator is exact."""
    rng = np.random.default_rng(sum(shape))
    m, n, p = shape
    A, B, C = (DQMatrix.random_integer(r, c, rng, bound=3) for r, c in ((m, n), (n, p), (m, p)))
    exact = solve_axyb(A, B, C)
    tier = mp_tier(30)
    structured = solve_axyb_structured(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier))
    worst = max(abs(s - tier.scalar(e))
                for s, e in zip(list(structured.X.data.flat) + list(structured.Y.data.flat),
                                list(exact.X.data.flat) + list(exact.Y.data.flat)))
    assert worst < tier.ctx.mpf(10) ** -24


def test_details_report_history_and_residual():
    A, B, C = _instance("generic", 6, 6, 6, seed=3)
    solution = solve_axyb_structured(A, B, C)
    details = solution.details
    assert details["method"] == "structured" and details["preconditioned"]
    assert details["iterations"] == len(details["history"]) - 1 > 0
    assert details["history"][-1] < 1e-12 < details["history"][0]
    recomputed = (A @ solution.X - solution.Y @ B - C).norm_FR()
    assert abs(recomputed - solution.residual) <= 1e-15 * max(1.0, recomputed)


def test_rejects_exact_tier_and_non_square_hermitian():
    A = DQMatrix.random_integer(2, 2, np.random.default_rng(0))
    with pytest.raises(ValueError, match="float64 or mp"):
        solve_axyb_structured(A, A, A)
    R = DQMatrix(np.ones((8, 2, 3)), FLOAT64)
    with pytest.raises(ValueError, match="square"):
        solve_axyb_structured(R, DQMatrix(np.ones((8, 3, 2)), FLOAT64), DQMatrix(np.ones((8, 2, 2)), FLOAT64),
                              hermitian=True)
