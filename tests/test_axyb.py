"""AX - YB = C solvers (paper axyb, Theorems 3.5/3.6, Algorithms 4.1/4.3) against brute force."""
from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import sympy
from hypothesis import given
from hypothesis import strategies as st

from dqverify.numeric import EXACT, FLOAT64, DQMatrix, ball_tier, mp_tier, to_fraction
from dqverify.numeric.agreement import agreement_digits
from dqverify.numeric.axyb import (
    brute_force_matrix,
    coefficient_matrix,
    general_solution,
    hermitian_basis_matrix,
    perturbation_norm_bound,
    rhs_vector,
    solve_axyb,
    solve_axyb_hermitian,
)
from dqverify.numeric.sensitivity import certified_perturbation_bound
from dqverify.proofs.bruteforce import hermitian_ground_truth, solution_set
from tests.tiers_support import assert_matches_exact


def _low_rank(rng, m, n, r):
    if r == 0:
        return DQMatrix.zeros(m, n)
    return DQMatrix.random_integer(m, r, rng, bound=2) @ DQMatrix.random_integer(r, n, rng, bound=2)


@st.composite
def instances(draw, square=False):
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    m, n, p = (draw(st.integers(1, 2)) for _ in range(3))
    if square:
        m = p = n
    A = _low_rank(rng, m, n, draw(st.integers(0, min(m, n))))
    B = _low_rank(rng, n, p, draw(st.integers(0, min(n, p))))
    if draw(st.booleans()):
        C = A @ DQMatrix.random_integer(n, p, rng) - DQMatrix.random_integer(m, n, rng) @ B
    else:
        C = DQMatrix.random_integer(m, p, rng)
    return A, B, C


def _sympy_min_norm(M, c):
    """Independent engine: SymPy's exact pseudoinverse of the brute-force matrix."""
    Ms = sympy.Matrix([[sympy.Rational(str(v)) for v in row] for row in M])
    cs = sympy.Matrix([[sympy.Rational(str(v))] for v in c.ravel()])
    return [Fraction(str(v)) for v in Ms.pinv() * cs]


@given(instances())
def test_exact_solver_agrees_with_brute_force(case):
    A, B, C = case
    solution = solve_axyb(A, B, C)
    M, c = brute_force_matrix(A, B), rhs_vector(C)
    assert solution.consistent == solution_set(M, c).consistent
    z = np.vstack([solution.X.vec_rows().psi_c(), solution.Y.vec_rows().psi_c()])
    assert [to_fraction(v) for v in z.ravel()] == _sympy_min_norm(M, c)
    if solution.consistent:
        assert (A @ solution.X - solution.Y @ B).exactly_equals(C)
        assert solution.residual == 0


@given(instances())
def test_general_solution_members_solve(case):
    A, B, C = case
    if not solve_axyb(A, B, C).consistent:
        return
    rng = np.random.default_rng(0)
    y = EXACT.asarray(rng.integers(-3, 4, size=(coefficient_matrix(A, B).shape[1], 1)).astype(object))
    X, Y = general_solution(A, B, C, y)
    assert (A @ X - Y @ B).exactly_equals(C)


def test_printed_n1_is_not_the_map_but_corrected_is():
    rng = np.random.default_rng(7)
    A, B = DQMatrix.random_integer(2, 2, rng), DQMatrix.random_integer(2, 1, rng)
    truth = brute_force_matrix(A, B)
    assert (coefficient_matrix(A, B, "corrected") == truth).all()
    assert not (coefficient_matrix(A, B, "printed") == truth).all()


@pytest.mark.parametrize("tier", [FLOAT64, mp_tier(30), ball_tier(160)], ids=lambda t: t.describe())
def test_tiers_agree_on_rank_deficient_inconsistent_instance(tier):
    rng = np.random.default_rng(3)
    A = _low_rank(rng, 2, 2, 1)
    B = _low_rank(rng, 2, 2, 1)
    C = DQMatrix.random_integer(2, 2, rng)
    exact = solve_axyb(A, B, C)
    assert not exact.consistent
    other = solve_axyb(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier))
    assert other.consistent is False
    assert_matches_exact(tier, other.X.data, exact.X.data, scale=1e3)
    assert_matches_exact(tier, other.Y.data, exact.Y.data, scale=1e3)
    if tier.name != "ball":
        assert agreement_digits(other.X, exact.X) >= (8 if tier.name == "float64" else 20)


@given(instances(square=True))
def test_hermitian_corrected_is_the_fr_minimal_hermitian_solution(case):
    A, B, C = case
    solution = solve_axyb_hermitian(A, B, C)
    assert solution.X.H.exactly_equals(solution.X) and solution.Y.H.exactly_equals(solution.Y)
    truth = hermitian_ground_truth(A, B, C)
    z = np.vstack([solution.X.vec_rows().psi_c(), solution.Y.vec_rows().psi_c()])
    assert (z == truth["minimal"]).all()
    assert solution.consistent == truth["space"].consistent
    printed = solve_axyb_hermitian(A, B, C, form="printed")
    assert printed.X.norm_squared() + printed.Y.norm_squared() >= solution.X.norm_squared() + solution.Y.norm_squared()


def test_printed_formula_11_is_not_minimal_on_a_rank_deficient_instance():
    rng = np.random.default_rng(0)
    for _ in range(20):
        A, B = _low_rank(rng, 2, 2, 1), DQMatrix.random_integer(2, 2, rng)
        X0 = DQMatrix.random_integer(2, 2, rng)
        Y0 = DQMatrix.random_integer(2, 2, rng)
        C = A @ (X0 + X0.H) - (Y0 + Y0.H) @ B
        printed = solve_axyb_hermitian(A, B, C, form="printed")
        corrected = solve_axyb_hermitian(A, B, C)
        if printed.X.norm_squared() + printed.Y.norm_squared() > corrected.X.norm_squared() + corrected.Y.norm_squared():
            assert printed.residual == 0 and corrected.residual == 0
            return
    pytest.fail("no rank-deficient instance separated (11) from the F^R-minimal solution")


def test_hermitian_basis_has_orthogonal_columns_of_norm_1_or_sqrt2():
    H = hermitian_basis_matrix(3)
    gram = H.T @ H
    assert H.shape == (72, 4 * 9 - 6)
    assert all(gram[i, j] == 0 for i in range(gram.shape[0]) for j in range(gram.shape[1]) if i != j)
    assert {to_fraction(gram[i, i]) for i in range(gram.shape[0])} == {1, 2}


def test_sizes_are_checked_with_names():
    A, B, C = DQMatrix.zeros(2, 3), DQMatrix.zeros(2, 2), DQMatrix.zeros(2, 2)
    with pytest.raises(ValueError, match="A is 2x3, B is 2x2"):
        solve_axyb(A, B, C)


def test_certified_bound_covers_real_perturbations():
    """Move every input of a well-conditioned instance by up to the radius; the exact
    solution must stay within the certified bound (an independent, exact computation)."""
    rng = np.random.default_rng(11)
    A, B = DQMatrix.random_integer(2, 2, rng), DQMatrix.random_integer(2, 1, rng)
    C = DQMatrix.random_integer(2, 1, rng)
    radius = Fraction(1, 200)
    build = lambda d: (coefficient_matrix(d["A"], d["B"]), rhs_vector(d["C"]))
    bound = certified_perturbation_bound(build, {"A": A, "B": B, "C": C}, radius, perturbation_norm_bound(2, 2, 1, radius))
    base = solve_axyb(A, B, C)
    z0 = np.vstack([base.X.vec_rows().psi_c(), base.Y.vec_rows().psi_c()])
    assert (z0 == bound.solution).all()
    for trial in range(4):
        moved = {}
        for name, M in (("A", A), ("B", B), ("C", C)):
            signs = rng.choice([-1, 1], size=M.data.shape) if trial < 2 else rng.integers(-5, 6, size=M.data.shape)
            delta = EXACT.asarray((signs.astype(object) * radius / (1 if trial < 2 else 5)))
            moved[name] = DQMatrix(M.data + delta, EXACT)
        other = solve_axyb(moved["A"], moved["B"], moved["C"])
        z = np.vstack([other.X.vec_rows().psi_c(), other.Y.vec_rows().psi_c()])
        for k in range(z.shape[0]):
            assert abs(to_fraction(z[k, 0]) - to_fraction(z0[k, 0])) <= bound.bound[k]
