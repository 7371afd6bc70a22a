"""AX = B, XC = D (paper dqsys) in every tier and at scale (issue #21).

Against brute force and the exact tier:

* the structured solver (:mod:`numeric.dqsys_structured`) in float64 gives the minimal-norm
  least-squares solution of the real ``8nk``-unknown system within 1e-10 (relative), and mp gives it
  to its digits, on consistent, inconsistent, rectangular, one-sided, rank-deficient (one or both
  standard parts) and eta-Hermitian instances; the reference is the exact minimal-norm solution of the
  real system over Q (:func:`numeric.dqsys_solve.exact_minimal_norm`, built column by column);
* :func:`numeric.dqsys_solve.solve_dqsys_tier` in float64, mp and ball: consistency as the exact
  certificate says, X within the tier's digits of its exact counterpart, a ball X that encloses it,
  eta-Hermitian X exactly eta-Hermitian, and an uncertified run that says it is a numerical judgement;
* the paper's conditions evaluated numerically (float64 and mp, with the stated tolerance) decide as
  the exact ones do on instances built to break exactly one condition of Theorem 3.2;
* ``dqverify solve dqsys`` / ``dqsys-eta`` with ``--tier float64|mp|ball``.
"""
from __future__ import annotations

import argparse
import io
import json
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from dqverify.cli.solve import add_parser as add_solve_parser, run as run_solve
from dqverify.numeric import EXACT, FLOAT64, DQMatrix, ball_tier, mp_tier
from dqverify.numeric.agreement import agreement_digits
from dqverify.numeric.dqsys import theorem32
from dqverify.numeric.dqsys_solve import (DQSysInputError, exact_minimal_norm, solve_dqsys, solve_dqsys_tier,
                                          verdict_digits)
from dqverify.numeric.dqsys_structured import solve_dqsys_structured
from dqverify.numeric.notation import parse_text

ROOT = Path(__file__).resolve().parents[1]
EX41 = ROOT / "examples" / "dqsys-ex4.1.txt"
MP = mp_tier(30)


def _low_rank(rng, m: int, n: int, rank: int) -> DQMatrix:
    """Standard part F G of quaternion rank <= ``rank`` (small integers), dual part random."""
    if rank == 0:
        standard = np.zeros((4, m, n), dtype=object)
    else:
        F, G = DQMatrix.random_integer(m, rank, rng, bound=2), DQMatrix.random_integer(rank, n, rng, bound=2)
        standard = (F.standard @ G.standard).data
    dual = DQMatrix.random_integer(m, n, rng, bound=2).data[4:]
    return DQMatrix(EXACT.asarray(np.concatenate([standard, dual])), EXACT)


#: (name, m, n, k, l, rank A0, rank C0, consistent): X is n x k, A m x n, C k x l.
CASES = [
    ("square consistent", 3, 3, 3, 3, 3, 3, True),
    ("square inconsistent", 3, 3, 3, 3, 3, 3, False),
    ("rectangular inconsistent", 4, 3, 2, 3, 3, 2, False),
    ("A0 rank-deficient", 3, 3, 2, 2, 1, 2, False),
    ("A0 zero", 2, 2, 2, 2, 0, 2, False),
    ("both rank-deficient, consistent", 3, 3, 3, 3, 2, 2, True),
    ("both rank-deficient, inconsistent", 3, 3, 3, 3, 2, 2, False),
    ("wide A, tall C", 2, 3, 3, 2, 2, 2, False),
]


def _instance(seed: int, m, n, k, l, rank_a, rank_c, consistent):
    rng = np.random.default_rng([21, seed])
    A, C = _low_rank(rng, m, n, rank_a), _low_rank(rng, k, l, rank_c)
    X = DQMatrix.random_integer(n, k, rng)
    B, D = A @ X, X @ C
    if not consistent:
        B = B + DQMatrix.random_integer(m, k, rng)
    return A, B, C, D


def _relative(candidate: DQMatrix, reference: DQMatrix) -> float:
    a = np.array(candidate.to_tier(FLOAT64).data, dtype=float)
    b = np.array(reference.to_tier(FLOAT64).data, dtype=float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def _wanted(tier) -> float:
    """Digits of agreement a tier must reach here: 10 in float64 (1e-10 relative), its digits less 3 above."""
    return 10.0 if tier.native else float(tier.digits) - 3


def _brute(A, B, C, D, eta=None) -> DQMatrix:
    return exact_minimal_norm(A, B, C, D, eta=eta)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_structured_float64_and_mp_against_brute_force(case):
    name, *sizes = case
    A, B, C, D = _instance(CASES.index(case), *sizes)
    for equations in ("both", "AX = B", "XC = D"):
        args = {"both": (A, B, C, D), "AX = B": (A, B, None, None), "XC = D": (None, None, C, D)}[equations]
        truth = _brute(*args)
        f64 = solve_dqsys_structured(*(None if M is None else M.to_tier(FLOAT64) for M in args))
        assert f64.details["converged"], (name, equations, f64.details["stop_reason"])
        assert _relative(f64.X, truth) <= 1e-10, (name, equations, f64.details["strategy"])
        if equations == "both":
            mp = solve_dqsys_structured(*(None if M is None else M.to_tier(MP) for M in args))
            assert mp.details["converged"], (name, mp.details["stop_reason"])
            assert agreement_digits(mp.X, truth) >= MP.digits - 2, (name, mp.details["strategy"])


def test_strategies_are_the_documented_ones():
    """D injective (one full-rank standard part suffices) is preconditioned; both deficient is not."""
    one = _instance(3, 3, 3, 2, 2, 1, 2, False)
    both = _instance(5, 3, 3, 3, 3, 2, 2, False)
    s1 = solve_dqsys_structured(*(M.to_tier(FLOAT64) for M in one))
    s2 = solve_dqsys_structured(*(M.to_tier(FLOAT64) for M in both))
    assert s1.details["injective"] and s1.details["strategy"].startswith("right-preconditioned")
    assert (s1.details["rank_A0"], s1.details["rank_C0"]) == (1, 2)
    assert not s2.details["injective"] and s2.details["strategy"].startswith("unpreconditioned")
    mp = solve_dqsys_structured(*(M.to_tier(MP) for M in both))
    assert "M^T y" in mp.details["strategy"] and mp.details["refinements"] >= 3


@pytest.mark.parametrize("eta", ["i", "j", "k"])
def test_structured_eta_hermitian_against_brute_force(eta):
    rng = np.random.default_rng([21, 100, "ijk".index(eta)])
    for rank in (3, 2):
        A = _low_rank(rng, 3, 3, rank)
        B = DQMatrix.random_integer(3, 3, rng)
        B = B + B.eta_conjugate(eta)
        truth = _brute(A, B, None, None, eta=eta)
        assert truth.eta_conjugate(eta) == truth
        for tier in (FLOAT64, MP):
            s = solve_dqsys_structured(A.to_tier(tier), B.to_tier(tier), eta=eta)
            assert s.X.eta_conjugate(eta) == s.X                  # symmetrized exactly
            if tier.native:
                assert _relative(s.X, truth) <= 1e-10
            else:
                assert agreement_digits(s.X, truth) >= tier.digits - 2


def test_eta_minimal_norm_is_the_symmetrized_real_system():
    """The reduction the structured eta solver uses, (3.26), against the exact tier's own route (the real
    system restricted by the symmetrizer): the same minimal-norm least-squares eta-Hermitian X."""
    m = parse_text("A = [2, 0 ; 0, 1]\nB = [0, 1 ; 1, 0]")
    exact = solve_dqsys(m["A"], m["B"], eta="j")           # inconsistent: X = [[0, 3/5], [3/5, 0]]
    assert not exact.consistent
    assert exact_minimal_norm(m["A"], m["B"], None, None, eta="j") == exact.X
    s = solve_dqsys_structured(m["A"].to_tier(FLOAT64), m["B"].to_tier(FLOAT64), eta="j")
    assert _relative(s.X, exact.X) <= 1e-12


def test_structured_at_scale_recovers_the_unique_solution():
    """n = 24 (4608 real unknowns, beyond brute force): A_0 invertible, so X is unique."""
    rng = np.random.default_rng([21, 24])
    A, C, X = (DQMatrix(rng.standard_normal((8, 24, 24)), FLOAT64) for _ in range(3))
    s = solve_dqsys_structured(A, A @ X, C, X @ C)
    assert s.details["injective"] and s.details["converged"]
    assert s.relative_residual < 1e-12 and s.X.max_abs_difference(X) < 1e-9


def test_structured_refuses_certified_tiers_and_bad_sizes():
    A = DQMatrix.identity(2)
    with pytest.raises(ValueError, match="iterative"):
        solve_dqsys_structured(A, A, A, A)
    with pytest.raises(DQSysInputError, match="sizes do not conform"):
        solve_dqsys_structured(A.to_tier(FLOAT64), DQMatrix.zeros(3, 2, FLOAT64))


# --- every tier: the paper's route, certificates, agreement ---------------------------------------

TIERS = [FLOAT64, MP, ball_tier(140)]


@pytest.mark.parametrize("tier", TIERS, ids=lambda t: t.describe())
@pytest.mark.parametrize("case", [CASES[0], CASES[1], CASES[5], CASES[6]], ids=lambda c: c[0])
def test_every_tier_against_the_exact_tier(tier, case):
    name, *sizes = case
    A, B, C, D = _instance(CASES.index(case), *sizes)
    exact = solve_dqsys(A, B, C, D)
    s = solve_dqsys_tier(A, B, C, D, tier=tier)
    assert s.consistent == exact.consistent and s.certificate == exact.certificate
    assert s.consistency_basis.startswith("exact ranks over Q")
    assert s.solution_set_dimension == exact.solution_set_dimension
    digits, against = verdict_digits(s)
    assert digits >= _wanted(tier), (name, tier.describe(), against)
    if s.X_source == "formula":                       # the paper's formula, evaluated in the tier
        assert exact.formula_agrees and agreement_digits(s.X, exact.X) >= _wanted(tier)
    else:
        assert agreement_digits(s.X, exact_minimal_norm(A, B, C, D)) >= _wanted(tier)
    if tier.encloses:                                 # every ball contains the exact value
        truth = exact.X if s.X_source == "formula" or not exact.consistent else exact_minimal_norm(A, B, C, D)
        assert all(tier.contains(ball, value) for ball, value in zip(s.X.data.flat, truth.data.flat))
    else:
        assert s.tolerance["relative"] == pytest.approx(1000 * 3 * float(tier.eps))
        assert s.numerical_consistent == exact.consistent
        if exact.consistent:
            assert all(v["holds"] for v in s.conditions.values())
            assert all(v["holds"] for v in s.rank_conditions.values())


@pytest.mark.parametrize("tier", [FLOAT64, MP], ids=lambda t: t.describe())
def test_uncertified_consistency_says_it_is_numerical(tier):
    for index in (0, 1):
        A, B, C, D = _instance(index, *CASES[index][1:])
        s = solve_dqsys_tier(A, B, C, D, tier=tier, certify=False)
        assert s.certificate is None and s.verdict is None
        assert "numerical judgement" in s.consistency_basis and "NOT certified" in s.consistency_basis
        assert s.consistent == CASES[index][-1]
        assert s.solution_set_dimension == 0 and s.dimension_basis.startswith("numerical")


@pytest.mark.parametrize("eta", ["i", "k"])
@pytest.mark.parametrize("tier", TIERS, ids=lambda t: t.describe())
def test_eta_hermitian_in_every_tier(tier, eta):
    rng = np.random.default_rng([21, 7, "ijk".index(eta)])
    F = _low_rank(rng, 2, 2, 2)
    H = F @ F.eta_conjugate(eta)
    G = DQMatrix.random_integer(2, 2, rng)
    G = G + G.eta_conjugate(eta)
    A = H @ G
    for B in (A @ H, H + DQMatrix.identity(2)):               # consistent (X = H), then usually not
        exact = solve_dqsys(A, B, eta=eta)
        s = solve_dqsys_tier(A, B, tier=tier, eta=eta)
        assert s.consistent == exact.consistent
        assert s.X.eta_conjugate(eta).exactly_equals(s.X)       # (balls: their midpoints)
        assert verdict_digits(s)[0] >= _wanted(tier)


def test_ball_tier_needs_the_exact_solve():
    big = DQMatrix.zeros(9, 9)
    with pytest.raises(DQSysInputError, match="ball"):
        solve_dqsys_tier(big, big, tier=ball_tier(100))


BREAKS = ["consistent", "break ra0b0", "break d0lc0", "break a0d0", "break a0d1", "break ra2c2", "break c3lb3",
          "break ra00"]


@pytest.mark.parametrize("kind", BREAKS)
def test_numerical_conditions_decide_as_the_exact_ones(kind):
    """Instances built to fail exactly one condition of Theorem 3.2 (2): float64 and mp, with the stated
    tolerance, find the same conditions true and false as the exact evaluation."""
    from dqverify.proofs.papers.dqsys.instances import theorem32_instance

    A, B, C, D = theorem32_instance(np.random.default_rng([21, BREAKS.index(kind)]), kind, max_size=3)
    exact = theorem32(A, B, C, D).matrix_conditions()
    for tier in (FLOAT64, MP):
        s = solve_dqsys_tier(A, B, C, D, tier=tier, certify=False)
        assert {name: v["holds"] for name, v in s.conditions.items()} == exact, (kind, tier.describe())


# --- the command line -------------------------------------------------------------------------------

def _solve(*argv):
    parser = argparse.ArgumentParser(prog="dqverify")
    add_solve_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["solve", *map(str, argv)])
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        assert run_solve(args) == 0
    document, end = json.JSONDecoder().raw_decode(out.getvalue())
    return document, out.getvalue()[end:], err.getvalue()


@pytest.mark.parametrize("tier", ["float64", "mp", "ball"])
def test_cli_example_4_1_in_every_tier(tier):
    document, _, err = _solve("dqsys", "--input", EX41, "--tier", tier, "--dps", 30, "--reference", "exact",
                              "--reference-budget", 0)
    assert document["consistent"] is True and document["certificate"]["rank"] == 32
    assert document["consistency_basis"].startswith("exact ranks over Q")
    assert document["X_source"] == "formula" and document["formula_agrees"] is True
    assert document["solution_set_dimension"] == 0
    assert document["agreement"]["reference"] == "exact" and document["agreement"]["digits_X"] >= (
        15 if tier == "float64" else 29)
    assert all(v["holds"] for v in document["paper_conditions"].values())
    X = DQMatrix.from_rows(document["X"])                       # the decimals, read exactly
    exact = solve_dqsys(*(parse_text(EX41.read_text())[name] for name in "ABCD")).X
    assert X.max_abs_difference(exact) < 1e-12
    if tier == "ball":
        assert "X_radius" in document and "residual_FR_radius" in document
    else:
        assert document["tolerance"]["relative"] > 0 and "eps" in document["tolerance"]["rule"]
        assert document["solver"]["converged"] is True
    assert "agrees with exact" in err


def test_cli_without_reference_is_a_numerical_judgement(tmp_path):
    path = tmp_path / "cd.txt"
    path.write_text("C = [ 1, 0 ; 0, 0 ]\nD = [ 1, 0 ; 0, 1 ]\n")          # inconsistent XC = D
    document, _, err = _solve("dqsys", "--input", path, "--tier", "float64", "--reference", "none")
    assert document["consistent"] is False and document["certificate"] is None
    assert "NOT certified" in document["consistency_basis"]
    assert document["agreement"] == {"reference": None, "note": "no reference computed (--reference none)"}
    assert float(document["residual_FR"]) == pytest.approx(1.0)
    document, _, _ = _solve("dqsys", "--input", path, "--tier", "float64", "--method", "dense", "--certify")
    assert document["consistent"] is False and document["certificate"]["unknowns"] == 32
    assert document["method"] == "dense" and document["agreement"]["digits_X"] >= 15


def test_cli_eta_in_float64(tmp_path):
    path = tmp_path / "eta.txt"
    path.write_text("A = [2, 0 ; 0, 1]\nB = [0, 1 ; 1, 0]\n")
    document, _, err = _solve("dqsys-eta", "--eta", "j", "--input", path, "--tier", "float64", "--reference", "exact")
    assert document["consistent"] is False and document["eta"] == "j"
    X = [[[float(Fraction(c)) for c in entry] for entry in row] for row in document["X"]]
    assert X[0][1][0] == pytest.approx(0.6) and X[1][0][0] == pytest.approx(0.6) and X[0][0][0] == 0
    assert document["agreement"]["compared_with"] == "the exact minimal-norm least-squares solution"
    assert "(3.17) A0 B0 = B0 A0^eta*" in document["paper_conditions"]
