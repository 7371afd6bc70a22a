"""Mixed-precision refinement of AX - YB = C (numeric/refine.py, issue #15) against the exact solver.

The reference is the exact minimal-norm (least-squares) solution over Q (numeric.axyb.solve_axyb,
solve_axyb_hermitian in the exact tier): an independent computation that shares no code with the
refinement's float64 corrections.  Seeds are fixed and recorded per case.
"""
from __future__ import annotations

import numpy as np
import pytest

from dqverify.numeric import EXACT, DQMatrix
from dqverify.numeric.agreement import agreement_digits
from dqverify.numeric.axyb import solve_axyb, solve_axyb_hermitian
from dqverify.numeric.refine import refine_axyb
from dqverify.numeric.tiers import BallTier, mp_tier


def _rand(m, n, rng, bound=3):
    return DQMatrix.random_integer(m, n, rng, EXACT, bound=bound)


def _low_rank(m, n, r, rng):
    """Standard part of quaternion rank r, random dual part."""
    st = (_rand(m, r, rng, 2) @ _rand(r, n, rng, 2)).data[:4]
    return DQMatrix(np.concatenate([st, _rand(m, n, rng, 2).data[4:]]), EXACT)


def _case(kind: str, seed: int):
    rng = np.random.default_rng(seed)
    if kind == "general":
        return _rand(3, 3, rng), _rand(3, 3, rng), _rand(3, 3, rng), False
    if kind == "rank-deficient":            # A_st, B_st of rank 1: M neither onto nor injective
        return _low_rank(3, 3, 1, rng), _low_rank(3, 3, 1, rng), _rand(3, 3, rng), False
    if kind == "inconsistent":              # m = p = 2n: least squares
        return _rand(4, 2, rng), _rand(2, 4, rng), _rand(4, 4, rng), False
    if kind == "hermitian":
        return _rand(3, 3, rng), _rand(3, 3, rng), _rand(3, 3, rng), True
    raise ValueError(kind)


def _exact(A, B, C, hermitian):
    return (solve_axyb_hermitian if hermitian else solve_axyb)(A, B, C)


@pytest.mark.parametrize("kind,seed", [("general", 151), ("rank-deficient", 152), ("inconsistent", 153),
                                       ("hermitian", 154)])
def test_fifty_digits_against_exact(kind, seed):
    A, B, C, hermitian = _case(kind, seed)
    result = refine_axyb(A, B, C, hermitian=hermitian, digits=50)
    exact = _exact(A, B, C, hermitian)
    assert result.converged, result.reason
    assert result.X.tier == mp_tier(50)
    got = min(agreement_digits(result.X_exact, exact.X), agreement_digits(result.Y_exact, exact.Y))
    assert got >= 50, f"{kind}: {got:.1f} digits ({result.reason})"
    assert result.digits_estimate <= got + 1.5          # the estimate does not overclaim
    assert result.gradient <= 1e-50


def test_hermitian_structured_path_and_100_digits():
    """The structured Hermitian corrections (forced: dense=False) and 100 digits in general."""
    A, B, C, _ = _case("hermitian", 155)
    result = refine_axyb(A, B, C, hermitian=True, digits=50, dense=False)
    exact = solve_axyb_hermitian(A, B, C)
    assert result.converged and not result.details["dense"], result.reason
    assert agreement_digits(result.X_exact, exact.X) >= 50 and agreement_digits(result.Y_exact, exact.Y) >= 50
    A, B, C, _ = _case("general", 156)
    deep = refine_axyb(A, B, C, digits=100)
    exact = solve_axyb(A, B, C)
    assert deep.converged and agreement_digits(deep.X_exact, exact.X) >= 100


def test_hermitian_rank_deficient_keeps_the_minimal_norm():
    """The README's constructed case: A = [[1, 1], [0, 0]], B = 0, C = [[1, 0], [0, 0]]; printed (11)
    gives a larger F^R-norm; the refined iterate P M^T w is the minimal-norm one exactly."""
    one, zero = [1] + [0] * 7, [0] * 8
    A = DQMatrix.from_entries([[one, one], [zero, zero]], EXACT)
    C = DQMatrix.from_entries([[one, zero], [zero, zero]], EXACT)
    B = DQMatrix.zeros(2, 2, EXACT)
    result = refine_axyb(A, B, C, hermitian=True, digits=50)
    exact = solve_axyb_hermitian(A, B, C)
    assert result.converged
    assert agreement_digits(result.X_exact, exact.X) >= 50 and agreement_digits(result.Y_exact, exact.Y) >= 50


@pytest.mark.parametrize("kind,seed", [("general", 157), ("hermitian", 158)])
def test_enclosure_contains_the_exact_solution(kind, seed):
    A, B, C, hermitian = _case(kind, seed)
    result = refine_axyb(A, B, C, hermitian=hermitian, digits=50, enclose=True)
    assert result.enclosure is not None, result.enclosure_reason
    enclosure = result.enclosure
    assert 0 < enclosure.radius <= 1e-40
    exact = _exact(A, B, C, hermitian)
    for balls, values in ((enclosure.X, exact.X), (enclosure.Y, exact.Y)):
        assert all(BallTier.contains(b, v) for b, v in zip(balls.data.flat, values.data.flat))


def test_enclosure_can_fail():
    """Shifting one midpoint by more than the radius puts the exact value outside its ball."""
    A, B, C, _ = _case("general", 159)
    result = refine_axyb(A, B, C, digits=50, enclose=True)
    exact = solve_axyb(A, B, C)
    ball = result.enclosure.X.data[0, 0, 0]
    value = exact.X.data[0, 0, 0]
    assert BallTier.contains(ball, value)
    from fractions import Fraction
    from dqverify.numeric.tiers import to_fraction
    shifted = to_fraction(value) + 3 * to_fraction(ball.rad()) + Fraction(1, 10 ** 45)
    assert not BallTier.contains(ball, shifted)


def test_no_enclosure_without_a_certificate():
    A, B, C, _ = _case("rank-deficient", 160)
    result = refine_axyb(A, B, C, digits=30, enclose=True)
    assert result.converged and result.enclosure is None
    assert "no certified right inverse" in result.enclosure_reason


def test_capped_refinement_reports_non_convergence():
    A, B, C, _ = _case("general", 161)
    result = refine_axyb(A, B, C, digits=50, max_steps=2)
    assert not result.converged
    assert "limit" in result.reason and result.iterations == 2
    assert result.digits_estimate < 50


def test_bad_input_is_a_value_error():
    rng = np.random.default_rng(162)
    with pytest.raises(ValueError):
        refine_axyb(_rand(2, 3, rng), _rand(2, 2, rng), _rand(2, 2, rng))
    with pytest.raises(ValueError):
        refine_axyb(_rand(2, 2, rng), _rand(2, 3, rng), _rand(2, 3, rng), hermitian=True)


# --- the fast paths of issue #15 (float64 inputs, incremental exact state, Cholesky, CG) ----------

def _float_problem(n, seed):
    rng = np.random.default_rng(seed)
    from dqverify.numeric import FLOAT64
    return tuple(DQMatrix(rng.standard_normal((8, n, n)), FLOAT64) for _ in range(3))


def test_float64_inputs_are_read_exactly():
    """The mantissa/exponent reading of float64 data equals the rational one, entry for entry
    (zeros, signs, subnormals, wide exponent ranges)."""
    from fractions import Fraction
    from dqverify.numeric import FLOAT64
    from dqverify.numeric.refine import _Exact
    rng = np.random.default_rng(163)
    data = rng.standard_normal((8, 3, 2)) * np.ldexp(1.0, rng.integers(-60, 60, size=(8, 3, 2)))
    data[0, 0, 0], data[1, 1, 1], data[2, 2, 0], data[3, 0, 1] = 0.0, 5e-324, -2.0 ** 70, -0.0
    fast = _Exact.of(DQMatrix(data, FLOAT64))
    for value, num in zip(data.ravel(), fast.ints().ravel()):
        assert Fraction(int(num), fast.den) == Fraction(float(value))
    rounded = _Exact.rounded(data[:, :, :1] * 1e-30)      # 60 bits relative to the largest entry
    top = float(np.max(np.abs(data[:, :, :1] * 1e-30)))
    for value, num in zip((data[:, :, :1] * 1e-30).ravel(), rounded.ints().ravel()):
        assert abs(Fraction(int(num), rounded.den) - Fraction(float(value))) <= Fraction(top) / 2 ** 60


def test_float64_general_against_exact_and_the_exact_residual():
    """Float64 data (n = 5): 50 digits against the exact solver over Q; the residual the
    refinement keeps by linear updates equals the residual recomputed from scratch."""
    A, B, C = _float_problem(5, 164)
    result = refine_axyb(A, B, C, digits=50)
    Ae, Be, Ce = (M.to_tier(EXACT) for M in (A, B, C))
    exact = solve_axyb(Ae, Be, Ce)
    assert result.converged, result.reason
    assert min(agreement_digits(result.X_exact, exact.X), agreement_digits(result.Y_exact, exact.Y)) >= 50
    R = Ae @ result.X_exact - result.Y_exact @ Be - Ce
    from dqverify.numeric.tiers import to_fraction
    squared = sum(to_fraction(v) ** 2 for v in R.data.flat)
    assert squared <= (result.residual * (1 + 1e-12)) ** 2 and squared >= (result.residual * (1 - 1e-12)) ** 2
    assert result.iterations <= 4                      # 13-14 digits per step (INNER_TOL)


def test_larger_float64_problems_against_a_100_digit_refinement():
    """n = 12 general and n = 5 Hermitian (dense Cholesky path): 50 digits against a separate
    100-digit refinement, and the Hermitian one also against the exact solver."""
    A, B, C = _float_problem(12, 165)
    result, deep = refine_axyb(A, B, C, digits=50), refine_axyb(A, B, C, digits=100)
    assert result.converged and deep.converged
    assert min(agreement_digits(result.X_exact, deep.X_exact), agreement_digits(result.Y_exact, deep.Y_exact)) >= 50
    assert agreement_digits(result.X_exact, deep.X_exact) <= 75     # the 100-digit run is a different answer
    A, B, C = _float_problem(5, 166)
    herm = refine_axyb(A, B, C, hermitian=True, digits=50, dense=True)
    assert herm.converged and "Cholesky" in herm.method, herm.method
    exact = solve_axyb_hermitian(*(M.to_tier(EXACT) for M in (A, B, C)))
    assert min(agreement_digits(herm.X_exact, exact.X), agreement_digits(herm.Y_exact, exact.Y)) >= 50
    assert herm.residual > 1e-3                         # inconsistent: the least-squares path is exercised
    default = refine_axyb(A, B, C, hermitian=True, digits=50)        # the eigenbasis path, where it exists
    assert default.converged, default.reason
    assert min(agreement_digits(default.X_exact, exact.X), agreement_digits(default.Y_exact, exact.Y)) >= 50


def test_hermitian_rank_deficient_falls_back_to_the_eigendecomposition():
    one, zero = [1] + [0] * 7, [0] * 8
    A = DQMatrix.from_entries([[one, one], [zero, zero]], EXACT)
    C = DQMatrix.from_entries([[one, zero], [zero, zero]], EXACT)
    result = refine_axyb(A, DQMatrix.zeros(2, 2, EXACT), C, hermitian=True, digits=30)
    assert result.converged and "eigendecomposition" in result.method


def test_hermitian_conjugate_gradient_path_on_an_inconsistent_problem(monkeypatch):
    """The unpreconditioned Hermitian corrections (plain CG on the normal equations: no eigenbasis
    solver, dense=False) on float64 data, against the exact solver: the exact gradient makes the
    inconsistent case converge."""
    import dqverify.numeric.refine as refine
    monkeypatch.setattr(refine, "_eigen_preconditioner", lambda A, B: (None, "switched off by the test"))
    A, B, C = _float_problem(3, 167)
    result = refine_axyb(A, B, C, hermitian=True, digits=50, dense=False)
    assert "unpreconditioned" in result.method and "switched off" in result.method
    exact = solve_axyb_hermitian(*(M.to_tier(EXACT) for M in (A, B, C)))
    assert result.converged and "conjugate gradients" in result.method, result.reason
    assert min(agreement_digits(result.X_exact, exact.X), agreement_digits(result.Y_exact, exact.Y)) >= 50
    assert result.residual > 1e-3


def test_a_cap_at_the_needed_steps_still_converges():
    """The convergence test runs after the last allowed correction too."""
    A, B, C, _ = _case("general", 168)
    free = refine_axyb(A, B, C, digits=50)
    capped = refine_axyb(A, B, C, digits=50, max_steps=free.iterations)
    assert free.converged and capped.converged and capped.iterations == free.iterations
    short = refine_axyb(A, B, C, digits=50, max_steps=free.iterations - 1)
    assert not short.converged and "limit" in short.reason


def test_hermitian_eigenbasis_right_preconditioner():
    """CG on the Hermitian normal equations right-preconditioned by the eigenbasis least-squares
    solver T ~ M^+ (numeric.axyb_structured.HermitianEigen): a few iterations per step, and 50
    digits against the exact solver on an inconsistent float64 problem."""
    from dqverify.numeric import axyb_structured
    if not hasattr(axyb_structured, "HermitianEigen"):
        pytest.skip("numeric.axyb_structured has no HermitianEigen")
    A, B, C = _float_problem(4, 169)
    result = refine_axyb(A, B, C, hermitian=True, digits=50, dense=False)
    exact = solve_axyb_hermitian(*(M.to_tier(EXACT) for M in (A, B, C)))
    assert result.converged and "HermitianEigen" in result.method, result.reason
    assert max(result.inner_iterations) <= 6, result.inner_iterations
    assert min(agreement_digits(result.X_exact, exact.X), agreement_digits(result.Y_exact, exact.Y)) >= 50
    assert result.residual > 1e-3


def test_eigenbasis_solver_with_other_coordinates_is_not_used(monkeypatch):
    """A solver whose unknowns are laid out differently fails the one-time layout check and the
    refinement says so (and still converges without it)."""
    from dqverify.numeric import axyb_structured
    if not hasattr(axyb_structured, "HermitianEigen"):
        pytest.skip("numeric.axyb_structured has no HermitianEigen")

    class Swapped(axyb_structured.HermitianEigen):
        def unknowns(self, z):
            X, Y = super().unknowns(z)
            return Y, X

    monkeypatch.setattr(axyb_structured, "HermitianEigen", Swapped)
    A, B, C = _float_problem(3, 172)
    result = refine_axyb(A, B, C, hermitian=True, digits=30, dense=False)
    assert "layout check failed" in result.method and result.converged, result.method


def test_rational_inputs_with_odd_denominators():
    """Data in thirds and tenths (no power-of-two denominator): the mp output takes the rational route."""
    import flint
    rng = np.random.default_rng(170)
    third = lambda M, d: DQMatrix(np.vectorize(lambda v: flint.fmpq(int(v.p), int(v.q) * d), otypes=[object])(M.data), EXACT)
    A, B, C = third(_rand(3, 3, rng), 3), third(_rand(3, 3, rng), 10), third(_rand(3, 3, rng), 7)
    result = refine_axyb(A, B, C, digits=50)
    exact = solve_axyb(A, B, C)
    assert result.converged and result.X.tier == mp_tier(50)
    assert min(agreement_digits(result.X, exact.X), agreement_digits(result.Y_exact, exact.Y)) >= 50


def test_cg_stops_at_the_null_space_of_a_semidefinite_operator():
    """A projector with a rounding-level right-hand side component in its kernel: CG converges on
    the range and stops (breakdown) instead of stepping 1/curvature along the kernel."""
    from dqverify.numeric.refine import _cg
    K = np.diag([1.0, 1.0, 1.0, 0.0])
    y, iterations, rel, breakdown = _cg(lambda v: K @ v, np.array([1.0, 2.0, 3.0, 1e-13]), 1e-16, 50)
    assert breakdown and iterations <= 2
    assert np.allclose(y[:3], [1.0, 2.0, 3.0], rtol=1e-14) and abs(y[3]) < 1e-12
    assert rel < 1e-13
    y, iterations, rel, breakdown = _cg(lambda v: np.diag([4.0, 1.0]) @ v, np.array([4.0, 1.0]), 1e-14, 50)
    assert not breakdown and rel <= 1e-14 and np.allclose(y, [1.0, 1.0])
