"""Issue #20: the reference behind the ``agreement`` field of ``dqverify solve``, and the exact tier
made fast for float and long-decimal inputs.

* ``--reference exact|refined|none`` and the default ``auto``; ``--reference-budget`` (a skipped
  reference says why, the exit code stays 0) and progress on stderr;
* the refined reference (iterative refinement with exact residuals) agrees with the exact solution
  to the digits it claims, on general and Hermitian problems with decimal and float inputs, and
  declines rank-deficient systems;
* the exact tier's reduced Gram route (:meth:`ExactTier.min_norm_solve`) gives the same rationals as
  the route before (:meth:`ExactTier.min_norm_solve_factored`) and as the pseudoinverse, and the
  fraction-free residual and the column-operation Hermitian projection equal their definitions.

Timing targets live in ``bench/axyb.py`` (``make bench``), never here.
"""
from __future__ import annotations

import argparse
import io
import json
import math
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import flint
import numpy as np
import pytest

from dqverify.cli import solve as solve_cli
from dqverify.cli.solve import add_parser as add_solve_parser, run as run_solve
from dqverify.numeric import EXACT, FLOAT64, DQMatrix, Tier, ball_tier, mp_tier
from dqverify.numeric import axyb, axyb_reference
from dqverify.numeric.agreement import agreement_digits
from dqverify.numeric.axyb_reference import ReferenceUnavailable, exact_reference, refined_reference

ROOT = Path(__file__).resolve().parents[1]
EX42 = ROOT / "examples" / "axyb-ex4.2.txt"
EX44 = ROOT / "examples" / "axyb-ex4.4.txt"


# --- inputs --------------------------------------------------------------------------------------

def _float_matrix(rng, m, n) -> DQMatrix:
    """Standard normal float64 entries, read exactly (binary rationals), as a float64 solve gets them."""
    return DQMatrix(rng.standard_normal((8, m, n)), FLOAT64).to_tier(EXACT)


def _decimal_matrix(rng, m, n, digits=17) -> DQMatrix:
    """Entries as 17-significant-digit decimals (what a user's JSON holds), read exactly."""
    values = [[[f"{v:.{digits - 1}e}" for v in row] for row in comp] for comp in rng.standard_normal((8, m, n))]
    return DQMatrix(EXACT.asarray(values), EXACT)


def _problem(kind: str, m: int, n: int, p: int, seed: int):
    rng = np.random.default_rng(seed)
    make = _float_matrix if kind == "float" else _decimal_matrix
    return make(rng, m, n), make(rng, n, p), make(rng, m, p)


def _problem_file(tmp_path: Path, n: int, seed: int, name: str = "problem.json") -> Path:
    rng = np.random.default_rng(seed)
    matrices = {key: [[[repr(float(v)) for v in rng.standard_normal(8)] for _ in range(n)] for _ in range(n)]
                for key in "ABC"}
    path = tmp_path / name
    path.write_text(json.dumps({"schema": "dqverify.problem/1", "matrices": matrices}))
    return path


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dqverify")
    add_solve_parser(parser.add_subparsers(dest="command"))
    return parser


def solve_inprocess(*argv: str) -> tuple[dict, str]:
    args = _parser().parse_args(["solve", *map(str, argv)])
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        assert run_solve(args) == 0
    document, _ = json.JSONDecoder().raw_decode(out.getvalue())
    return document, err.getvalue()


# --- the three references and the default --------------------------------------------------------

@pytest.fixture(scope="module")
def float_problem(tmp_path_factory) -> Path:
    return _problem_file(tmp_path_factory.mktemp("reference"), 3, seed=2020)


@pytest.mark.parametrize("problem", ["axyb", "axyb-hermitian"])
def test_exact_refined_and_none(float_problem, problem):
    exact, err = solve_inprocess(problem, "--input", float_problem, "--tier", "float64", "--reference", "exact")
    agreement = exact["agreement"]
    assert agreement["reference"] == "exact" and agreement["digits_X"] >= 11 and agreement["digits_Y"] >= 11
    assert "agrees with exact to" in err

    refined, err = solve_inprocess(problem, "--input", float_problem, "--tier", "float64", "--reference", "refined")
    agreement = refined["agreement"]
    assert agreement["reference"] == "refined" and agreement["reference_digits"] >= 20       # 17 + 3 wanted
    assert "exact residuals" in agreement["reference_method"]
    assert "agrees with the refined reference to" in err
    for key in ("digits_X", "digits_Y"):            # the same float64 answer, measured against either
        assert abs(agreement[key] - exact["agreement"][key]) < 0.05
    assert refined["X"] == exact["X"] and refined["Y"] == exact["Y"]

    none, err = solve_inprocess(problem, "--input", float_problem, "--tier", "float64", "--reference", "none")
    assert none["agreement"] == {"reference": None, "note": "no reference computed (--reference none)"}
    assert "agrees" not in err and none["X"] == exact["X"]


def test_auto_takes_exact_when_cheap_and_refined_otherwise(tmp_path):
    small, _ = solve_inprocess("axyb", "--input", EX42, "--tier", "float64")       # 2-decimal inputs, n = 2
    assert small["agreement"]["reference"] == "exact"
    A, B, _ = _problem("float", 4, 4, 4, seed=1)
    assert axyb_reference.exact_cost_estimate(A, B) > solve_cli.AUTO_EXACT_SECONDS
    large, _ = solve_inprocess("axyb", "--input", _problem_file(tmp_path, 4, seed=1), "--tier", "float64")
    assert large["agreement"]["reference"] == "refined"


def test_mp_and_ball_get_a_reference_to_their_digits(float_problem):
    mp, _ = solve_inprocess("axyb", "--input", float_problem, "--tier", "mp", "--dps", "30", "--reference", "refined")
    assert mp["agreement"]["reference_digits"] >= 33 and mp["agreement"]["digits_X"] >= 25
    ball, _ = solve_inprocess("axyb", "--input", EX42, "--tier", "ball", "--dps", "20", "--reference", "refined")
    assert ball["agreement"]["reference"] == "refined" and ball["agreement"]["digits_X"] >= 15
    assert ball["certificate"]["rank"] == ball["certificate"]["rank_augmented"] == 32    # exact ranks, no solve


def test_auto_falls_back_to_exact_when_the_refinement_declines(tmp_path, monkeypatch):
    """A rank-deficient A and B = 0: [U V] is rank-deficient, so the Gram matrix is singular."""
    zero = [[[0] * 8 for _ in range(2)] for _ in range(2)]
    A = [[[1, 0, 0, 0, 0, 0, 0, 0], [2, 0, 0, 0, 0, 0, 0, 0]], [[2, 0, 0, 0, 0, 0, 0, 0], [4, 0, 0, 0, 0, 0, 0, 0]]]
    C = [[[1, 2, 0, 0, 0, 0, 0, 1], [0, 0, 3, 0, 0, 0, 0, 0]], [[0, 1, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 1, 0, 0, 0]]]
    path = tmp_path / "deficient.json"
    path.write_text(json.dumps({"schema": "dqverify.problem/1", "matrices": {"A": A, "B": zero, "C": C}}))
    document, _ = solve_inprocess("axyb", "--input", path, "--tier", "float64")
    assert document["agreement"]["reference"] == "exact"            # cheap: auto takes exact at once
    monkeypatch.setattr(solve_cli, "AUTO_EXACT_SECONDS", -1.0)       # auto now tries the refinement first
    document, _ = solve_inprocess("axyb", "--input", path, "--tier", "float64")
    assert document["agreement"]["reference"] == "exact" and "declined" in document["agreement"]["note"]
    refined, _ = solve_inprocess("axyb", "--input", path, "--tier", "float64", "--reference", "refined")
    assert refined["agreement"]["reference"] is None and "singular" in refined["agreement"]["skipped"]
    assert "--reference exact" in refined["agreement"]["skipped"]
    A_, B_, C_ = (DQMatrix.from_entries(M, EXACT) for M in (A, zero, C))
    with pytest.raises(ReferenceUnavailable, match="rank-deficient"):
        refined_reference(A_, B_, C_)


# --- the budget and progress ------------------------------------------------------------------------

def test_budget_skip_says_why_and_keeps_exit_code_zero(tmp_path):
    path = _problem_file(tmp_path, 4, seed=3)                     # exact: about 0.4 s, refined 0.05 s
    out = subprocess.run([sys.executable, "-m", "dqverify", "solve", "axyb", "--input", str(path), "--tier",
                          "float64", "--reference", "exact", "--reference-budget", "0.01"],
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    document, _ = json.JSONDecoder().raw_decode(out.stdout)
    agreement = document["agreement"]
    assert agreement["reference"] is None and agreement["requested"] == "exact"
    assert "did not finish within the 0.01 s budget" in agreement["skipped"]
    assert "--reference-budget" in agreement["skipped"] and "predicted" in agreement["skipped"]
    assert "reference skipped" in out.stderr
    assert document["X"] and document["consistent"] is True      # the solve itself is unaffected


def test_progress_on_stderr_for_a_reference_that_takes_long(tmp_path, monkeypatch):
    """n = 5 (400 unknowns): the reference runs in a forked child, whose progress the parent relays
    once PROGRESS_AFTER_SECONDS have passed (0 here, so every message shows)."""
    path = _problem_file(tmp_path, 5, seed=8)
    monkeypatch.setattr(solve_cli, "PROGRESS_AFTER_SECONDS", 0.0)
    _, err = solve_inprocess("axyb", "--input", path, "--tier", "float64", "--reference", "refined")
    lines = [line for line in err.splitlines() if line.startswith("dqverify solve: refined reference:")]
    assert any("digits known" in line for line in lines) and all("of the 60 s budget" in line for line in lines)
    monkeypatch.setattr(solve_cli, "PROGRESS_AFTER_SECONDS", 2.0)
    _, err = solve_inprocess("axyb", "--input", path, "--tier", "float64", "--reference", "refined")
    assert "refined reference:" not in err                        # quick: no progress lines


@pytest.mark.parametrize("value", ["-1", "abc", "1e7"])
def test_bad_budget_is_a_usage_error(value):
    with pytest.raises(SystemExit):
        with redirect_stderr(io.StringIO()):
            _parser().parse_args(["solve", "axyb", "--input", str(EX42), "--reference-budget", value])


def test_budget_zero_runs_in_process_without_a_limit(float_problem):
    document, _ = solve_inprocess("axyb", "--input", float_problem, "--tier", "float64", "--reference-budget", "0")
    assert document["agreement"]["reference"] in ("exact", "refined")


# --- the refined reference against the exact solution ------------------------------------------------

@pytest.mark.parametrize("kind", ["float", "decimal"])
@pytest.mark.parametrize("hermitian, shape", [(False, (2, 2, 2)), (False, (1, 2, 3)), (False, (3, 2, 1)),
                                               (False, (3, 3, 3)), (True, (1, 1, 1)), (True, (2, 2, 2)),
                                               (True, (3, 3, 3))])
def test_refined_digits_agree_with_exact(kind, hermitian, shape):
    A, B, C = _problem(kind, *shape, seed=sum(shape) + 17 * hermitian)
    exact = exact_reference(A, B, C, hermitian=hermitian)
    for wanted in (20, 45):
        refined = refined_reference(A, B, C, hermitian=hermitian, digits=wanted)
        assert refined.digits >= wanted
        for mine, truth in ((refined.X, exact.X), (refined.Y, exact.Y)):
            assert agreement_digits(mine, truth) >= refined.digits - 0.5     # the digits it claims are true
    if hermitian:
        assert refined.X == refined.X.H and refined.Y == refined.Y.H


def test_refined_declines_when_n_is_below_m_and_p():
    """(X, Y) = (W B, A W) solves AX = YB for every n x n W, so [U V] (8mp x 8n(p+m)) has rank at
    most 8n(p + m - n) < 8mp when m > n < p: the Gram matrix N N^T is singular."""
    A, B, C = _problem("decimal", 3, 1, 2, seed=4)
    with pytest.raises(ReferenceUnavailable, match="singular"):
        refined_reference(A, B, C)


def test_refined_printed_form_is_the_printed_system():
    A, B, C = _problem("decimal", 2, 2, 2, seed=5)
    exact = exact_reference(A, B, C, form="printed")
    refined = refined_reference(A, B, C, form="printed", digits=30)
    assert agreement_digits(refined.X, exact.X) >= 29.5 and agreement_digits(refined.Y, exact.Y) >= 29.5


def test_refined_reference_of_zero_right_side_is_zero():
    A, B, _ = _problem("decimal", 2, 2, 2, seed=6)
    refined = refined_reference(A, B, DQMatrix.zeros(2, 2, EXACT))
    assert refined.digits == math.inf and refined.X == DQMatrix.zeros(2, 2, EXACT)


@pytest.mark.parametrize("form", ["corrected", "printed"])
@pytest.mark.parametrize("shape", [(1, 1, 1), (2, 3, 1), (3, 2, 2)])
def test_marker_system_is_the_exact_coefficient_matrix(form, shape):
    """The refined reference gathers [U V] from markers; it must be the exact system entry for entry."""
    A, B, _ = _problem("decimal", *shape, seed=7)
    sparse, d = axyb_reference._system_integers(A, B, form)
    M = axyb.coefficient_matrix(A, B, form)
    identity = np.eye(M.shape[1], dtype=np.int64).astype(object)
    gathered = np.stack([sparse.matvec(identity[:, j]) for j in range(M.shape[1])], axis=1)
    assert (EXACT.asarray(gathered) == M * EXACT.scalar(d)).all()


# --- the exact tier's fast path equals the old one ----------------------------------------------------

@pytest.mark.parametrize("kind", ["float", "decimal"])
@pytest.mark.parametrize("hermitian, shape", [(False, (2, 2, 2)), (False, (1, 2, 3)), (False, (3, 1, 2)),
                                               (True, (2, 2, 2)), (True, (3, 3, 3))])
def test_exact_fast_path_equals_the_old_path(kind, hermitian, shape):
    A, B, C = _problem(kind, *shape, seed=100 + sum(shape))
    if hermitian:
        system, c, _ = axyb._hermitian_system(A, B, C, "corrected")
    else:
        system, c = axyb.coefficient_matrix(A, B), axyb.rhs_vector(C)
    fast = EXACT.min_norm_solve(system, c)
    assert (fast == EXACT.min_norm_solve_factored(system, c)).all()
    if system.shape[0] * system.shape[1] <= 600:
        assert (fast == Tier.min_norm_solve(EXACT, system, c)).all()         # the pseudoinverse itself


def test_exact_solver_with_the_fast_path_equals_the_old_solver():
    """solve_axyb_hermitian now projects by column operations and reduces duplicate columns; the
    solution, residual and certificate are those of the product M P and the old Gram route."""
    A, B, C = _problem("decimal", 2, 2, 2, seed=9)
    solution = axyb.solve_axyb_hermitian(A, B, C)
    n = 2
    P = axyb.hermitian_projector(n, EXACT)
    zero = EXACT.zeros(P.shape)
    MP = EXACT.matmul(axyb.coefficient_matrix(A, B), np.block([[P, zero], [zero, P]]))
    z = EXACT.min_norm_solve_factored(MP, axyb.rhs_vector(C))
    X, Y = axyb.unknowns_from_vector(z, n, n, n, EXACT)
    assert solution.X == X and solution.Y == Y
    assert solution.residual == (A @ X - Y @ B - C).norm_squared()
    assert solution.certificate == axyb.exact_certificate(MP, axyb.rhs_vector(C))
    assert axyb.axyb_certificate(A, B, C, hermitian=True) == solution.certificate


@pytest.mark.parametrize("tier", [EXACT, FLOAT64, mp_tier(30), ball_tier(100)], ids=lambda t: t.describe())
def test_column_projection_equals_the_projector_product(tier):
    rng = np.random.default_rng(11)
    for n in ((1, 2, 3) if tier.native or tier.is_exact else (1, 2)):    # mp products of objects are slow
        A, B = (DQMatrix(rng.standard_normal((8, n, n)), FLOAT64).to_tier(tier) for _ in range(2))
        M = axyb.coefficient_matrix(A, B)
        P = axyb.hermitian_projector(n, tier)
        zero = tier.zeros(P.shape)
        product = tier.matmul(M, np.block([[P, zero], [zero, P]]))
        columns = axyb.project_hermitian(M, n, tier)
        if tier.encloses:
            assert all(a.mid() == b.mid() for a, b in zip(product.flat, columns.flat))
        else:
            assert (product == columns).all()


def test_fraction_free_residual_equals_the_definition():
    A, B, C = _problem("decimal", 2, 3, 2, seed=12)
    rng = np.random.default_rng(12)
    X = DQMatrix(EXACT.asarray([[[f"{v}/{7 + k}" for k, v in enumerate(row)] for row in comp]
                                for comp in rng.integers(-9, 9, (8, 3, 2)).tolist()]), EXACT)
    Y = _decimal_matrix(rng, 2, 3)
    assert axyb.residual_fr(A, B, C, X, Y) == (A @ X - Y @ B - C).norm_squared()


def test_rank_with_reduced_columns_is_the_rank():
    rng = np.random.default_rng(13)
    for _ in range(60):
        rows, cols = rng.integers(1, 7, size=2)
        M = rng.integers(-2, 3, size=(rows, cols))
        if cols > 2:
            M[:, 1] = -M[:, 0]                                     # a duplicate up to sign
            M[:, 2] = 0                                            # a zero column
        exact = EXACT.asarray(M.astype(object))
        assert EXACT.rank(exact) == flint.fmpq_mat(int(rows), int(cols), [int(v) for v in M.ravel()]).rank()


# --- the one budget helper (cli/budget.py), shared by solve and check --replay ----------------------

def test_budget_helper_runs_in_a_child_and_returns_its_value():
    import os

    from dqverify.cli.budget import run_within_budget

    parent = os.getpid()
    status, value = run_within_budget(lambda progress: os.getpid(), 60)
    assert status == "ok" and value != parent                        # computed in a forked child
    assert run_within_budget(lambda progress: os.getpid(), 0) == ("ok", parent)      # 0: in this process


def test_budget_helper_timeout_kills_the_child_and_reports_the_last_progress():
    import os
    import time

    from dqverify.cli.budget import run_within_budget

    def slow(progress):
        progress(str(os.getpid()))
        time.sleep(60)
        return "never"

    status, last = run_within_budget(slow, 0.5)
    assert status == "timeout" and last.isdigit()
    with pytest.raises(ProcessLookupError):                           # killed and reaped
        os.kill(int(last), 0)


def test_budget_helper_errors_are_one_line():
    import os

    from dqverify.cli.budget import run_within_budget

    def fails(progress):
        raise ValueError("bad\nthing")

    assert run_within_budget(fails, 60) == ("error", "ValueError: bad thing")
    assert run_within_budget(fails, 0) == ("error", "ValueError: bad thing")
    status, message = run_within_budget(lambda progress: os._exit(3), 60)
    assert status == "error" and "exit code 3" in message
    with pytest.raises(KeyError):                                     # in process, only `errors` are caught
        run_within_budget(lambda progress: {}["x"], 0)


def test_budget_helper_relays_progress_lines(capsys):
    from dqverify.cli.budget import run_within_budget

    def chatty(progress):
        progress("half way")
        return 1

    line = lambda text, elapsed: f"progress: {text}"                 # noqa: E731
    assert run_within_budget(chatty, 60, line=line, progress_after=0.0) == ("ok", 1)
    assert "progress: half way" in capsys.readouterr().err
    assert run_within_budget(chatty, 60, line=line, progress_after=30.0) == ("ok", 1)
    assert "progress" not in capsys.readouterr().err                  # quick: nothing said
    assert run_within_budget(chatty, 60) == ("ok", 1)                 # no line: nothing relayed
    assert capsys.readouterr().err == ""
