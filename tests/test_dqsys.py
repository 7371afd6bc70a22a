"""Paper dqsys formulas (numeric.dqsys) against brute force on the real linear system."""
from __future__ import annotations

import numpy as np
import sympy
from hypothesis import given
from hypothesis import strategies as st

from dqverify.numeric import EXACT, DQMatrix, QMatrix
from dqverify.numeric.dqsys import L, R, corollary33, corollary34, corollary35, pinv, system_matrix, theorem32
from dqverify.proofs.papers.dqsys.instances import SYSTEM_KINDS, low_rank_q, system_instance

seeds = st.integers(0, 2**32 - 1)


def _sympy_consistent(M: np.ndarray, rhs: np.ndarray) -> bool:
    """Independent engine: SymPy's exact ranks of the system and the augmented system."""
    Ms = sympy.Matrix([[sympy.Rational(str(v)) for v in row] for row in M])
    aug = Ms.row_join(sympy.Matrix([[sympy.Rational(str(v))] for v in rhs.ravel()]))
    return Ms.rank() == aug.rank()


@given(st.sampled_from(SYSTEM_KINDS), seeds)
def test_theorem32_conditions_agree_with_brute_force(kind, seed):
    A, B, C, D = system_instance(np.random.default_rng(seed), kind, max_size=2)
    n, k = A.shape[1], C.shape[0]
    M = system_matrix(A, C, (n, k))
    rhs = np.vstack([B.psi_c().reshape(-1, 1), D.psi_c().reshape(-1, 1)])
    consistent = _sympy_consistent(M, rhs)
    t = theorem32(A, B, C, D)
    assert all(t.matrix_conditions().values()) == consistent
    if consistent:
        rng = np.random.default_rng(seed + 1)
        X = t.general(*[QMatrix.random_integer(*s, rng, bound=2) for s in t.parameter_shapes()])
        assert (A @ X).exactly_equals(B) and (X @ C).exactly_equals(D)


@given(seeds)
def test_one_sided_formulas_solve(seed):
    rng = np.random.default_rng(seed)
    A = DQMatrix.from_parts(low_rank_q(rng, 2, 3, 1), QMatrix.random_integer(2, 3, rng, bound=2))
    X = DQMatrix.random_integer(3, 2, rng, bound=2)
    conditions, ranks, general = corollary33(A, A @ X)
    assert all(conditions.values()) and all(a == b for a, b in ranks.values())
    Z = general(QMatrix.random_integer(3, 2, rng), QMatrix.random_integer(3, 2, rng))
    assert (A @ Z).exactly_equals(A @ X)
    C = DQMatrix.from_parts(low_rank_q(rng, 3, 2, 1), QMatrix.random_integer(3, 2, rng, bound=2))
    Y = DQMatrix.random_integer(2, 3, rng, bound=2)
    conditions, ranks, general = corollary34(C, Y @ C)
    assert all(conditions.values()) and all(a == b for a, b in ranks.values())
    W = general(QMatrix.random_integer(2, 3, rng), QMatrix.random_integer(2, 3, rng))
    assert (W @ C).exactly_equals(Y @ C)


@given(seeds)
def test_projectors_and_penrose(seed):
    rng = np.random.default_rng(seed)
    A = low_rank_q(rng, 3, 2, int(rng.integers(0, 3)))
    P = pinv(A)
    assert A @ P @ A == A and P @ A @ P == P and (A @ P).H == A @ P and (P @ A).H == P @ A
    assert L(A) @ L(A) == L(A) and R(A).H == R(A)
    for eta in "ijk":
        assert L(A).eta_conjugate(eta) == R(A.eta_conjugate(eta))


def test_corollary35_printed_equivalence_fails_on_a_replayable_instance():
    """A = diag(2, 1), B = [[0, 1], [1, 0]] (real, so eta-Hermitian): AX = B is consistent
    (A is invertible) but (3.17) fails; and indeed X = A^-1 B is not eta-Hermitian."""
    A = DQMatrix.from_entries([[[2] + [0] * 7, [0] * 8], [[0] * 8, [1] + [0] * 7]])
    B = DQMatrix.from_entries([[[0] * 8, [1] + [0] * 7], [[1] + [0] * 7, [0] * 8]])
    M = system_matrix(A, None, (2, 2))
    assert _sympy_consistent(M, B.psi_c().reshape(-1, 1))
    _, conditions, _ = corollary35(A, B, "j")
    assert not conditions["(3.17) A0 B0 = B0 A0^eta*"]
    X = DQMatrix.from_entries([[[0] * 8, [EXACT.scalar("1/2")] + [0] * 7], [[1] + [0] * 7, [0] * 8]])
    assert (A @ X).exactly_equals(B) and not X.eta_conjugate("j").exactly_equals(X)
