"""Eigenvalues of dual quaternion Hermitian matrices (paper sdqo, Theorem 2.1, (12)-(14)).

The reference eigenvalues are the ones an exact rational instance is *built* with
(``A^ = U^ Sigma^ U^^*``, U^ verified unitary exactly), never values read from the solver's
output.  The perturbation check is independent of the dual arithmetic: it diagonalizes the
quaternion Hermitian ``A + t A_d`` only.
"""
from __future__ import annotations

import dataclasses
import itertools
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dqverify.numeric import EXACT, FLOAT64, DQMatrix, QMatrix, mp_tier
from dqverify.numeric.dqeig import exact_hermitian_instance, hermitian_eig, perturbation_check
from dqverify.numeric.dual import DualNumber
from dqverify.numeric.qlinalg import quaternion_pinv
from dqverify.numeric.tiers import to_fraction

CASES = [  # (n, multiplicities, dual parts group by group, standard values)
    (3, (2, 1), [Fraction(1, 2), -2, 3], [2, -1]),
    (3, (3,), [4, Fraction(-1, 3), 1], [Fraction(5, 2)]),
    (3, (1, 2), [0, 1, -1], [-1, -3]),
    (4, (2, 2), [1, 3, -2, 5], [1, 0]),
    (4, (1, 3), [2, 2, -1, 0], [3, -2]),          # a repeated dual part inside a group
    (3, (1, 1, 1), [1, 2, 3], [4, 0, -4]),
]
TIER_TOLERANCES = [(FLOAT64, 1e-10, 1e-10), (mp_tier(50), 1e-30, 1e-40)]


def _max_value_error(values, expected) -> float:
    assert len(values) == len(expected)
    return max(max(abs(float(to_fraction(v.std) - w.std)), abs(float(to_fraction(v.dual) - w.dual)))
               for v, w in zip(values, expected))


@pytest.mark.parametrize("n,mult,duals,standard", CASES, ids=[str(c[1]) for c in CASES])
def test_exact_instance_is_hermitian_with_known_spectrum(n, mult, duals, standard):
    A, expected = exact_hermitian_instance(np.random.default_rng(11), n, mult, duals, standard_values=standard)
    assert A.tier is EXACT and A.H.exactly_equals(A)
    # expected: the chosen values with multiplicity, sorted descending in the total order
    chosen = [DualNumber(to_fraction(s), to_fraction(d))
              for s, d in zip([s for s, k in zip(standard, mult) for _ in range(k)], duals)]
    assert expected == sorted(chosen, key=lambda v: (v.std, v.dual), reverse=True)
    # trace identity, exactly: tr A^ = sum of eigenvalues (tr U^ S U^* = tr S)
    trace_st = sum(A.data[0, i, i] for i in range(n))
    trace_du = sum(A.data[4, i, i] for i in range(n))
    assert to_fraction(trace_st) == sum(v.std for v in expected)
    assert to_fraction(trace_du) == sum(v.dual for v in expected)


@pytest.mark.parametrize("tier,tol,structural_tol", TIER_TOLERANCES, ids=["float64", "mp50"])
@pytest.mark.parametrize("n,mult,duals,standard", CASES, ids=[str(c[1]) for c in CASES])
def test_hermitian_eig_recovers_known_dual_eigenvalues(tier, tol, structural_tol, n, mult, duals, standard):
    A, expected = exact_hermitian_instance(np.random.default_rng(5), n, mult, duals, standard_values=standard)
    eig = hermitian_eig(A, tier)
    assert eig.multiplicities == mult
    assert _max_value_error(eig.values, expected) < tol
    assert all(eig.values[i] >= eig.values[i + 1] for i in range(n - 1))   # (13), total order
    assert eig.residual() < structural_tol
    assert eig.unitarity_residual() < structural_tol
    assert eig.diagonalization_residual() < structural_tol
    assert eig.vectors.tier.name == tier.name


@settings(max_examples=12)
@given(seed=st.integers(0, 2 ** 32 - 1),
       mult=st.sampled_from([(2, 1), (1, 2), (3,), (1, 1, 1), (2,), (1, 1)]))
def test_hermitian_eig_random_instances_float64(seed, mult):
    n = sum(mult)
    A, expected = exact_hermitian_instance(np.random.default_rng(seed), n, mult)
    eig = hermitian_eig(A, FLOAT64)
    assert eig.multiplicities == tuple(len(list(g)) for _, g in itertools.groupby(v.std for v in expected))
    assert _max_value_error(eig.values, expected) < 1e-10
    assert eig.residual() < 1e-10 and eig.unitarity_residual() < 1e-10


def test_mp_does_not_touch_global_precision():
    before = mpmath.mp.dps
    A, _ = exact_hermitian_instance(np.random.default_rng(2), 3, (2, 1))
    hermitian_eig(A, mp_tier(60))
    assert mpmath.mp.dps == before


def test_naive_rayleigh_quotients_fail_for_repeated_standard_eigenvalues():
    """Why the compression matters: with another orthonormal basis W of a repeated eigenspace
    (still eigenvectors of A), diag(W^* A_d W) is not the set of dual eigenvalues; only its sum
    (the trace of the compression) is basis-independent."""
    A, expected = exact_hermitian_instance(np.random.default_rng(3), 3, (2, 1), [3, -1, 0], standard_values=[1, -2])
    eig = hermitian_eig(A, mp_tier(50))
    tier = eig.tier
    U = eig.vectors.standard
    Ui = QMatrix(U.data[:, :, :2], tier)
    # an exact 2x2 quaternion unitary (Cayley transform of a skew-Hermitian S) mixing the group
    S = QMatrix.from_entries([[[0, 1, 0, 0], [1, 2, 0, 1]], [[-1, 2, 0, 1], [0, 0, 1, 0]]], EXACT)
    eye = QMatrix.identity(2, EXACT)
    Q = ((eye - S) @ quaternion_pinv(eye + S))
    assert (Q.H @ Q).exactly_equals(eye)
    W = Ui @ Q.to_tier(tier)
    assert (A.standard.to_tier(tier) @ W).max_abs_difference(W) < 1e-40     # still eigenvectors, lambda = 1
    R = W.H @ A.dual.to_tier(tier) @ W
    rayleigh = sorted((R.data[0, i, i] for i in range(2)), reverse=True)
    # R = Q^* diag(3, -1) Q, so max diag R = 3 - 4 |Q_21|^2 < 3 whenever Q mixes the basis
    assert abs(float(to_fraction(rayleigh[0]) - 3)) > 1e-3
    assert abs(float(to_fraction(rayleigh[0] + rayleigh[1]) - 2)) < 1e-40
    assert _max_value_error(eig.values, expected) < 1e-40


@pytest.mark.parametrize("n,mult,duals,standard", [CASES[0], CASES[3], CASES[5]], ids=["(2,1)", "(2,2)", "(1,1,1)"])
def test_perturbation_check_is_first_order(n, mult, duals, standard):
    A, _ = exact_hermitian_instance(np.random.default_rng(9), n, mult, duals, standard_values=standard)
    eig = hermitian_eig(A, mp_tier(50))
    big, small = (perturbation_check(A, eig, Fraction(1, 10 ** k), mp_tier(80)) for k in (8, 10))
    # deviation / t = O(t): at most C t, and it scales linearly in t
    assert big < 1e4 * 1e-8 and small < 1e4 * 1e-10
    assert 30 < big / small < 300


def test_perturbation_check_float64_decomposition():
    A, _ = exact_hermitian_instance(np.random.default_rng(4), 4, (2, 2), [1, -1, 2, 0], standard_values=[2, -1])
    eig = hermitian_eig(A, FLOAT64)
    assert perturbation_check(A, eig, 1e-6) < 1e-2


def test_perturbation_check_detects_wrong_dual_parts():
    A, _ = exact_hermitian_instance(np.random.default_rng(9), 3, (2, 1), [1, 0, 2], standard_values=[1, 0])
    eig = hermitian_eig(A, mp_tier(50))
    wrong = dataclasses.replace(eig, values=[DualNumber(v.std, v.dual + Fraction(1, 2)) for v in eig.values])
    assert perturbation_check(A, wrong, Fraction(1, 10 ** 8)) > 0.4
    assert perturbation_check(A, eig, Fraction(1, 10 ** 8)) < 1e-4


def test_rejects_non_hermitian_and_non_square():
    A = DQMatrix.from_entries([[[1, 0, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0, 0]],
                               [[0, 1, 0, 0, 0, 0, 0, 0], [2, 0, 0, 0, 0, 0, 0, 0]]], EXACT)
    with pytest.raises(ValueError, match="not Hermitian"):
        hermitian_eig(A, FLOAT64)
    with pytest.raises(ValueError):
        hermitian_eig(DQMatrix.zeros(2, 3, EXACT), FLOAT64)
    with pytest.raises(ValueError):
        hermitian_eig(DQMatrix.identity(2, EXACT), EXACT)


def test_dual_hermitian_with_real_dual_part_only():
    # A^ = diag(1, 1) + [[0, 1], [1, 0]] eps: lambda = 1 double, dual parts +-1 (eigenvalues of A_d)
    A = DQMatrix.from_entries([[[1, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 1, 0, 0, 0]],
                               [[0, 0, 0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0, 0, 0, 0]]], EXACT)
    for tier in (FLOAT64, mp_tier(40)):
        eig = hermitian_eig(A, tier)
        assert eig.multiplicities == (2,)
        assert _max_value_error(eig.values, [DualNumber(Fraction(1), Fraction(1)), DualNumber(Fraction(1), Fraction(-1))]) < 1e-12
