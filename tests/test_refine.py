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
