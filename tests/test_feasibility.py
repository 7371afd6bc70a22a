"""proofs/feasibility.py: answers come with certificates, and the certificates are checked exactly."""
from __future__ import annotations

from fractions import Fraction as F
from itertools import product

import numpy as np
import pytest

from dqverify.proofs.feasibility import (
    FarkasCertificate,
    FeasiblePoint,
    LinearProblem,
    UpperBound,
    decide,
    lower_bound,
    upper_bound,
)


def _triangle(offset):
    """x >= 0, y >= 0 (bounds) and x + y <= offset, x - y <= 1/3."""
    return LinearProblem.from_rows([[1, 1], [1, -1]], [offset, F(1, 3)], lower=[0, 0], upper=[2, 2])


def test_feasible_point_is_verified_exactly():
    problem = _triangle(F(1, 1000))
    answer = decide(problem)
    assert answer.status == "feasible"
    point = answer.certificate
    assert isinstance(point, FeasiblePoint) and point.verify(problem)
    assert all(isinstance(v, F) for v in point.z)
    assert point.slack is not None and point.slack >= 0


def test_infeasible_has_a_verified_farkas_certificate():
    problem = _triangle(F(-1, 1000))
    answer = decide(problem)
    assert answer.status == "infeasible"
    certificate = answer.certificate
    assert isinstance(certificate, FarkasCertificate) and certificate.verify(problem)
    assert certificate.gap > 0
    record = certificate.as_record(["x + y <= c", "x - y <= 1/3"])
    assert record["support"] >= 1 and "x + y <= c" in record["y"]


def test_tampered_farkas_certificates_are_rejected():
    problem = _triangle(F(-1, 1000))
    good = decide(problem).certificate
    assert good.verify(problem)
    # a negative weight, a wrong gap, a wrong length, and weights that do not prove anything
    assert not FarkasCertificate((-good.y[0], *good.y[1:]), good.gap).verify(problem)
    assert not FarkasCertificate(good.y, good.gap + 1).verify(problem)
    assert not FarkasCertificate(good.y[:1], good.gap).verify(problem)
    assert not FarkasCertificate((F(0), F(1)), F(1)).verify(problem)
    # the same weights do not prove a feasible problem empty
    feasible = problem.with_rhs([F(1, 1000), F(1, 3)])
    assert not good.verify(feasible)
    assert not FarkasCertificate(good.y, good.gap).verify(feasible)


def test_tampered_points_are_rejected():
    problem = _triangle(F(1, 1000))
    good = decide(problem).certificate
    assert not FeasiblePoint((F(-1, 10**12), good.z[1])).verify(problem)       # below a bound
    assert not FeasiblePoint((F(1), F(1))).verify(problem)                     # violates x + y <= c
    assert not FeasiblePoint(good.z[:1]).verify(problem)
    assert not good.verify(problem.with_rhs([F(-1), F(1, 3)]))


def test_no_float_rounding_decides_a_tight_problem_wrongly():
    """x + y <= 0 with x, y >= 0 is feasible only at the corner; x + y <= -1e-15 is empty."""
    touching = LinearProblem.from_rows([[1, 1]], [0], lower=[0, 0], upper=[1, 1])
    answer = decide(touching)
    assert answer.status in ("feasible", "undecided")
    if answer.status == "feasible":
        assert answer.certificate.verify(touching)
    empty = touching.with_rhs([F(-1, 10**15)])
    answer = decide(empty)
    assert answer.status in ("infeasible", "undecided")
    if answer.status == "infeasible":
        assert answer.certificate.verify(empty)


def test_unbounded_variables():
    problem = LinearProblem.from_rows([[1, -1], [-1, 1]], [1, -2], lower=[None, 0], upper=[None, None])
    answer = decide(problem)                       # x - y <= 1 and y - x <= -2, i.e. 2 <= x - y <= 1
    assert answer.status == "infeasible" and answer.certificate.verify(problem)
    relaxed = problem.with_rhs([1, 5])
    answer = decide(relaxed)
    assert answer.status == "feasible" and answer.certificate.verify(relaxed)


def test_upper_and_lower_bounds_bracket_the_optimum():
    rng = np.random.default_rng(7)
    for _ in range(20):
        A = rng.integers(-3, 4, size=(4, 2))
        b = rng.integers(0, 5, size=4)
        problem = LinearProblem.from_rows(A.tolist(), b.tolist(), lower=[-1, -1], upper=[1, 1])
        c = rng.integers(-3, 4, size=2).tolist()
        # the optimum over a fine grid is a lower estimate of the true maximum
        grid = [F(k, 20) for k in range(-20, 21)]
        values = [c[0] * x + c[1] * y for x, y in product(grid, grid)
                  if all(a0 * x + a1 * y <= bi for (a0, a1), bi in zip(A.tolist(), b.tolist()))]
        bound = upper_bound(problem, c)
        assert bound is not None and bound.verify(problem)
        assert bound.value >= max(values)
        assert float(bound.value) <= bound.attained + 1e-9
        low, certificate = lower_bound(problem, c)
        assert low <= min(values) and certificate.verify(problem)


def test_tampered_bound_is_rejected():
    problem = LinearProblem.from_rows([[1, 1]], [1], lower=[0, 0], upper=[1, 1])
    bound = upper_bound(problem, [2, 1])
    assert bound.verify(problem)
    assert not UpperBound(bound.c, bound.y, bound.value - F(1, 10), bound.attained).verify(problem)
    assert not UpperBound(bound.c, tuple(-v for v in bound.y), bound.value, bound.attained).verify(problem)


def test_shared_matrix_many_right_hand_sides():
    """with_rhs / with_bounds keep the exact and float matrices (the mutants of an example reuse them)."""
    base = _triangle(F(1))
    shifted = base.with_rhs([F(-1), F(1, 3)])
    assert shifted.A is base.A and shifted.A_float is base.A_float
    assert decide(base).status == "feasible" and decide(shifted).status == "infeasible"
    boxed = base.with_bounds([F(1, 2), F(1, 2)], [2, 2])          # x, y >= 1/2 but x + y <= 1: the corner only
    answer = decide(boxed)
    assert answer.status in ("feasible", "undecided")


def test_bad_input_is_rejected():
    with pytest.raises(ValueError):
        LinearProblem.from_rows([[1, 1], [1]], [0, 0])
    with pytest.raises(ValueError):
        LinearProblem.from_rows([[1, 1]], [0, 0])
    with pytest.raises(ValueError):
        LinearProblem.from_rows([[1]], [0], lower=[1], upper=[0])


def test_example_42_joint_consistency_and_a_tampered_certificate():
    """The real use (paper axyb, Example 4.2): the printed numbers are explained by one rounding, an entry
    moved by 0.05 is not, and its Farkas certificate stops proving anything once tampered with."""
    from dqverify.proofs.papers.axyb import examples

    printed = examples.joint_test("ex4.2")
    assert printed.status == "explained"
    assert float(printed.record["largest |x - printed|"]) <= 0.005
    ex = examples.example("ex4.2")
    moved = list(ex.outputs)
    moved[0] += examples.OUTPUT_MOVE
    result = examples.joint_test("ex4.2", outputs=moved)
    assert result.status == "not explained"
    joint = examples._joint("ex4.2")
    problem, _ = examples._relaxed(joint, moved, ex.inputs)
    names = list(problem.row_names)
    y = [F(result.record["farkas"]["y"].get(name, "0")) for name in names]
    certificate = FarkasCertificate(tuple(y), F(result.record["farkas"]["gap"]))
    assert certificate.verify(problem)
    assert not certificate.verify(examples._relaxed(joint, ex.outputs, ex.inputs)[0])   # the printed numbers
    heavier = list(y)
    k = max(range(len(y)), key=lambda r: y[r])
    heavier[k] = 0
    assert not FarkasCertificate(tuple(heavier), certificate.gap).verify(problem)
