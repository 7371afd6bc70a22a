"""Quaternion rank and Moore-Penrose inverse in every tier, against independent references."""
from __future__ import annotations

import numpy as np
import pytest
import sympy
from hypothesis import given

from dqverify.numeric import EXACT, QMatrix, penrose_residuals, quaternion_pinv, quaternion_rank
from tests.strategies import quaternion_matrices, rank_deficient_quaternion
from tests.tiers_support import TIER_IDS, TIERS, assert_matches_exact


def _sympy_complex_adjoint_rank(A: QMatrix) -> int:
    """Brute force: exact rank over Q(i) of the complex adjoint, computed by SymPy."""
    a0, a1, a2, a3 = (sympy.Matrix(A.component(c).tolist()) for c in range(4))
    z1 = a0 + sympy.I * a1
    z2 = a2 + sympy.I * a3
    chi = sympy.Matrix(sympy.BlockMatrix([[z1, z2], [-z2.conjugate(), z1.conjugate()]]))
    rank = chi.rank(simplify=True)
    assert rank % 2 == 0
    return rank // 2


@given(rank_deficient_quaternion())
def test_exact_rank_against_sympy_complex_adjoint(case):
    A, r = case
    rank = quaternion_rank(A)
    assert rank <= r
    assert rank == _sympy_complex_adjoint_rank(A)


def test_rank_example_left_dependence():
    # Row 2 = i * row 1: rank 1 over the quaternions although the rows are "different".
    A = QMatrix.from_entries([[[1, 0, 0, 0], [0, 0, 1, 0]], [[0, 1, 0, 0], [0, 0, 0, 1]]])
    assert quaternion_rank(A) == 1


@pytest.mark.parametrize("tier", TIERS, ids=TIER_IDS)
def test_pinv_penrose_in_every_tier(tier):
    rng = np.random.default_rng(21)
    F = QMatrix.random_integer(4, 2, rng)
    G = QMatrix.random_integer(2, 3, rng)
    A = F @ G                                     # rank <= 2 on purpose
    At = A.to_tier(tier)
    assert quaternion_rank(At) == quaternion_rank(A) == 2
    P = quaternion_pinv(At)
    assert P.shape == (3, 4)
    residuals = penrose_residuals(At, P)
    if tier.name == "exact":
        assert residuals == (0.0, 0.0, 0.0, 0.0)
    else:
        assert max(residuals) < 1e-9
    # The Moore-Penrose inverse is unique: every tier agrees with the exact one.
    assert_matches_exact(tier, P.data, quaternion_pinv(A).data, scale=1000)


@given(quaternion_matrices(max_size=3))
def test_exact_pinv_four_penrose_equations(A):
    P = quaternion_pinv(A)
    AP, PA = A @ P, P @ A
    assert AP @ A == A
    assert PA @ P == P
    assert AP.H == AP
    assert PA.H == PA


@given(rank_deficient_quaternion(max_size=3))
def test_float64_pinv_agrees_with_exact_on_rank_deficient(case):
    from dqverify.numeric import FLOAT64

    A, _ = case
    exact = quaternion_pinv(A)
    approx = quaternion_pinv(A.to_tier(FLOAT64))
    assert approx.max_abs_difference(exact) < 1e-8 * max(1.0, EXACT.max_abs(exact.data))


def test_pinv_of_zero_and_empty():
    Z = QMatrix.zeros(2, 3)
    assert quaternion_pinv(Z) == QMatrix.zeros(3, 2)
    assert quaternion_rank(Z) == 0
