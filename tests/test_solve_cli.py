"""``dqverify solve``: paper axyb, Examples 4.2 and 4.4, a random rank-deficient instance, bad input.

Every solution is checked independently of the solver: the products AX and YB are recomputed
here with hand-written Hamilton formulas over Fractions (and with DQMatrix), and the
minimal-norm solution of a rank-deficient instance is compared with SymPy's ``Matrix.pinv``.
The numeric solves run in-process (through :func:`dqverify.cli.solve.run_solve` and a parser
built with :func:`dqverify.cli.solve.add_solve_parser`); exit codes, stderr and files are checked
through ``python -m dqverify solve`` in a subprocess.
"""
from __future__ import annotations

import argparse
import io
import json
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import sympy

from dqverify.numeric import EXACT, DQMatrix
from dqverify.numeric.axyb import brute_force_matrix
from dqverify.numeric.notation import parse_text
from dqverify.cli.errors import UsageError
from dqverify.cli.solve import SOLUTION_SCHEMA, add_parser as add_solve_parser, run as run_solve

ROOT = Path(__file__).resolve().parents[1]
EX42 = ROOT / "examples" / "axyb-ex4.2.txt"
EX44 = ROOT / "examples" / "axyb-ex4.4.txt"
#: Seed of the random rank-deficient instance (recorded so the instance can be replayed).
RANK_DEFICIENT_SEED = 20240607


# --- helpers -------------------------------------------------------------------------------------

from tests.handwritten import conj_transpose as dq_conjugate_transpose  # noqa: E402
from tests.handwritten import dq_matmul, dq_sub, entries, fractions_of, squared_norm  # noqa: E402,F401

def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dqverify")
    add_solve_parser(parser.add_subparsers(dest="command"))
    return parser


def solve_inprocess(*argv: str) -> tuple[dict, str, str]:
    """Run ``solve`` in this process; return (solution JSON, the rest of stdout, stderr)."""
    args = _parser().parse_args(["solve", *map(str, argv)])
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = run_solve(args)
    assert code == 0
    if args.output is not None:
        return json.loads(Path(args.output).read_text()), out.getvalue(), err.getvalue()
    document, end = json.JSONDecoder().raw_decode(out.getvalue())
    return document, out.getvalue()[end:], err.getvalue()


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "dqverify", "solve", *map(str, args)], capture_output=True,
                          text=True, timeout=120, cwd=cwd or ROOT)


def problem_matrices(path: Path) -> dict[str, list]:
    return {name: entries(M) for name, M in parse_text(path.read_text().replace("problem:", "#")).items()}


def problem_json(path: Path, matrices: dict[str, list], problem: str | None = None) -> Path:
    document = {"schema": "dqverify.problem/1",
                "matrices": {name: [[[str(v) for v in entry] for entry in row] for row in M]
                             for name, M in matrices.items()}}
    if problem is not None:
        document["problem"] = problem
    path.write_text(json.dumps(document))
    return path


# --- Example 4.2 ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ex42_exact():
    return solve_inprocess("axyb", "--input", EX42)


def test_example_4_2_exact_is_consistent_with_equal_ranks(ex42_exact):
    document, _, err = ex42_exact
    assert document["schema"] == SOLUTION_SCHEMA
    assert (document["problem"], document["form"], document["tier"]) == ("axyb", "corrected", "exact")
    assert document["sizes"] == {"m": 2, "n": 2, "p": 2}
    assert document["consistent"] is True
    certificate = document["certificate"]
    assert certificate["rank"] == certificate["rank_augmented"] == 32
    assert document["residual_FR"] == "0"
    assert document["residual_kind"] == "squared (exact tier)"
    assert len(err.strip().splitlines()) == 1 and "consistent" in err and "exact" in err


def test_example_4_2_exact_solution_satisfies_the_equation(ex42_exact):
    document, _, _ = ex42_exact
    M = problem_matrices(EX42)
    X, Y = fractions_of(document["X"]), fractions_of(document["Y"])
    assert (len(X), len(X[0]), len(Y), len(Y[0])) == (2, 2, 2, 2)
    assert all(len(entry) == 8 for row in X + Y for entry in row)
    # hand-written products
    assert dq_sub(dq_matmul(M["A"], X), dq_matmul(Y, M["B"])) == M["C"]
    # and the library's DQMatrix products
    A, B, C = (DQMatrix.from_entries(M[k], EXACT) for k in "ABC")
    Xm, Ym = DQMatrix.from_entries(X, EXACT), DQMatrix.from_entries(Y, EXACT)
    assert (A @ Xm - Ym @ B).exactly_equals(C)


def test_example_4_2_exact_solution_is_the_minimal_norm_one(ex42_exact):
    """Against SymPy's pseudoinverse of the brute-force matrix of (X, Y) -> AX - YB."""
    document, _, _ = ex42_exact
    M = problem_matrices(EX42)
    z = _sympy_min_norm(M)
    assert _unknown_vector(fractions_of(document["X"]), fractions_of(document["Y"])) == z


def test_example_4_2_text_output_reads_back(tmp_path):
    out = tmp_path / "s.json"
    document, text, _ = solve_inprocess("axyb", "--input", EX42, "--output", out, "--text")
    back = {name: entries(M) for name, M in parse_text(text).items()}
    assert set(back) == {"X", "Y"}
    assert back["X"] == fractions_of(document["X"]) and back["Y"] == fractions_of(document["Y"])


def test_example_4_2_printed_form_does_not_solve_the_equation():
    """Theorem 3.5 as printed (N1 = N2 = diag[I, -I x 7]) gives X, Y with AX - YB != C."""
    document, _, _ = solve_inprocess("axyb", "--input", EX42, "--form", "printed")
    assert document["form"] == "printed"
    M = problem_matrices(EX42)
    R = dq_sub(dq_sub(dq_matmul(M["A"], fractions_of(document["X"])), dq_matmul(fractions_of(document["Y"]), M["B"])),
               M["C"])
    assert squared_norm(R) > Fraction(1)
    assert Fraction(document["residual_FR"]) == squared_norm(R)


@pytest.fixture(scope="module")
def ex42_float64():
    return solve_inprocess("axyb", "--input", EX42, "--tier", "float64", "--dps", "20")


def test_example_4_2_float64_agrees_with_exact(ex42_exact, ex42_float64):
    document, _, _ = ex42_float64
    assert document["tier"] == "float64" and document["residual_kind"] == "norm"
    assert document["certificate"] is None
    agreement = document["agreement"]
    assert agreement["reference"] == "exact"
    assert agreement["digits_X"] >= 12 and agreement["digits_Y"] >= 12
    assert "warning" not in agreement
    assert float(document["residual_FR"]) < 1e-12
    exact = ex42_exact[0]
    for key in ("X", "Y"):
        approx, reference = fractions_of(document[key]), fractions_of(exact[key])
        diff = max(abs(a - b) for ra, rb in zip(approx, reference) for ea, eb in zip(ra, rb) for a, b in zip(ea, eb))
        assert diff < Fraction(1, 10 ** 10)


def test_example_4_2_float64_certify_gives_exact_ranks():
    document, _, _ = solve_inprocess("axyb", "--input", EX42, "--tier", "float64", "--certify")
    assert document["certificate"]["rank"] == document["certificate"]["rank_augmented"] == 32
    assert document["consistent"] is True and "exact" in document["consistency_basis"]


def test_example_4_2_mp_agrees_with_exact_to_25_digits(ex42_exact):
    document, _, _ = solve_inprocess("axyb", "--input", EX42, "--tier", "mp", "--dps", "30")
    assert document["tier"] == "mp(dps=30)"
    assert document["agreement"]["digits_X"] >= 25 and document["agreement"]["digits_Y"] >= 25
    exact = ex42_exact[0]
    for key in ("X", "Y"):
        approx, reference = fractions_of(document[key]), fractions_of(exact[key])
        diff = max(abs(a - b) for ra, rb in zip(approx, reference) for ea, eb in zip(ra, rb) for a, b in zip(ea, eb))
        assert diff < Fraction(1, 10 ** 24)
        # 30 significant digits are printed
        assert max(len(v.lstrip("-").replace(".", "").split("e")[0].lstrip("0")) for row in document[key]
                   for entry in row for v in entry) <= 30


def test_example_4_2_ball_has_radii_and_a_finite_residual(ex42_exact):
    document, _, _ = solve_inprocess("axyb", "--input", EX42, "--tier", "ball", "--dps", "20")
    assert document["tier"] == "ball(prec=77)"                 # ceil(20 * 3.33) + 10
    assert document["certificate"]["rank"] == document["certificate"]["rank_augmented"] == 32
    assert 0 < document["X_radius"] < 1e-10 and 0 < document["Y_radius"] < 1e-10
    residual, radius = float(document["residual_FR"]), document["residual_FR_radius"]
    assert residual == residual and 0 <= residual - radius and residual + radius < 1e-10   # not NaN
    assert document["agreement"]["digits_X"] >= 15


# --- Example 4.4 ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ex44_exact():
    return solve_inprocess("axyb-hermitian", "--input", EX44)


def test_example_4_4_exact_is_inconsistent(ex44_exact):
    document, _, err = ex44_exact
    assert document["problem"] == "axyb-hermitian"
    assert document["consistent"] is False
    assert (document["certificate"]["rank"], document["certificate"]["rank_augmented"]) == (24, 25)
    assert "inconsistent" in err
    M = problem_matrices(EX44)
    X, Y = fractions_of(document["X"]), fractions_of(document["Y"])
    R = dq_sub(dq_sub(dq_matmul(M["A"], X), dq_matmul(Y, M["B"])), M["C"])
    assert squared_norm(R) > 0 and Fraction(document["residual_FR"]) == squared_norm(R)


def test_example_4_4_solution_is_hermitian(ex44_exact):
    document, _, _ = ex44_exact
    for key in ("X", "Y"):
        Z = fractions_of(document[key])
        assert dq_conjugate_transpose(Z) == Z
        assert DQMatrix.from_entries(Z, EXACT).H.exactly_equals(DQMatrix.from_entries(Z, EXACT))


def test_example_4_4_solution_is_least_squares_over_hermitian_matrices(ex44_exact):
    """The residual is orthogonal to A E and E B for every Hermitian direction E (normal equations)."""
    document, _, _ = ex44_exact
    M = problem_matrices(EX44)
    X, Y = fractions_of(document["X"]), fractions_of(document["Y"])
    R = dq_sub(dq_sub(dq_matmul(M["A"], X), dq_matmul(Y, M["B"])), M["C"])

    def inner(P, Q):
        return sum((a * b for rp, rq in zip(P, Q) for ep, eq in zip(rp, rq) for a, b in zip(ep, eq)), Fraction(0))

    directions = 0
    for comp in range(8):
        for u in range(2):
            for v in range(2):
                if (u == v and comp not in (0, 4)) or u > v:
                    continue
                E = [[[Fraction(0)] * 8 for _ in range(2)] for _ in range(2)]
                E[u][v][comp] = Fraction(1)
                E[v][u][comp] = Fraction(1) if comp in (0, 4) else Fraction(-1)
                assert dq_conjugate_transpose(E) == E
                assert inner(dq_matmul(M["A"], E), R) == 0
                assert inner(dq_matmul(E, M["B"]), R) == 0
                directions += 1
    assert directions == 12                                      # 4n^2 - 2n for n = 2


# --- a random rank-deficient instance ------------------------------------------------------------

def _unknown_vector(X, Y) -> list[Fraction]:
    """(psi^c(V_r(X)); psi^c(V_r(Y))): component-major, then the row-major index of the entry."""
    out = []
    for Z in (X, Y):
        out += [Z[i][j][c] for c in range(8) for i in range(len(Z)) for j in range(len(Z[0]))]
    return out


def _sympy_min_norm(M: dict[str, list]) -> list[Fraction]:
    A, B = (DQMatrix.from_entries(M[k], EXACT) for k in "AB")
    brute = brute_force_matrix(A, B)
    S = sympy.Matrix([[sympy.Rational(int(v.p), int(v.q)) for v in row] for row in brute])
    C = M["C"]
    c = sympy.Matrix([sympy.Rational(C[i][j][k].numerator, C[i][j][k].denominator)
                      for k in range(8) for i in range(len(C)) for j in range(len(C[0]))])
    z = S.pinv() * c
    return [Fraction(int(sympy.fraction(v)[0]), int(sympy.fraction(v)[1])) for v in z]


def _random_dq(rng, m, n):
    return [[[Fraction(int(v)) for v in rng.integers(-2, 3, size=8)] for _ in range(n)] for _ in range(m)]


@pytest.fixture(scope="module")
def rank_deficient(tmp_path_factory):
    rng = np.random.default_rng(RANK_DEFICIENT_SEED)
    F, G = _random_dq(rng, 2, 1), _random_dq(rng, 1, 2)
    H, K = _random_dq(rng, 2, 1), _random_dq(rng, 1, 2)
    matrices = {"A": dq_matmul(F, G), "B": dq_matmul(H, K), "C": _random_dq(rng, 2, 2)}   # rank 1 A and B
    path = problem_json(tmp_path_factory.mktemp("rd") / "problem.json", matrices, "axyb")
    return path, matrices


def test_rank_deficient_instance_matches_sympy_pinv(rank_deficient):
    path, matrices = rank_deficient
    document, _, _ = solve_inprocess("axyb", "--input", path)
    certificate = document["certificate"]
    assert certificate["rank"] < 32                               # deliberately rank-deficient
    z = _sympy_min_norm(matrices)
    assert _unknown_vector(fractions_of(document["X"]), fractions_of(document["Y"])) == z
    assert document["consistent"] is (certificate["rank"] == certificate["rank_augmented"])


def test_rank_deficient_instance_float64_agrees(rank_deficient):
    path, matrices = rank_deficient
    document, _, _ = solve_inprocess("axyb", "--input", path, "--tier", "float64")
    z = _sympy_min_norm(matrices)
    approx = _unknown_vector(fractions_of(document["X"]), fractions_of(document["Y"]))
    assert max(abs(a - b) for a, b in zip(approx, z)) < Fraction(1, 10 ** 9)
    assert document["agreement"]["digits_X"] >= 9


# --- bad input -----------------------------------------------------------------------------------

def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _bad_cases(tmp: Path) -> dict[str, tuple[list[str], list[str]]]:
    one = [1, 0, 0, 0, 0, 0, 0, 0]
    big = [[[0] * 8 for _ in range(12)] for _ in range(12)]       # 8n(p+m) = 8*12*24 = 2304 > 2000
    return {
        "nonexistent": (["axyb", "--input", str(tmp / "no-such-file.json")], ["no-such-file.json", "cannot read"]),
        "malformed-json": (["axyb", "--input", str(_write(tmp / "bad.json", '{"schema": "dqverify.problem/1", '))],
                           ["malformed JSON"]),
        "garbage-text": (["axyb", "--input", str(_write(tmp / "garbage.txt", "A = [ 1 + banana ]\n"))], ["A"]),
        "missing-C": (["axyb", "--input", str(_write(tmp / "noc.txt", "A = [ 1 ]\nB = [ 2i ]\n"))],
                      ["C", "found A, B"]),
        "non-conforming": (["axyb", "--input", str(_write(tmp / "sizes.json", json.dumps(
            {"schema": "dqverify.problem/1", "matrices": {"A": [[one, one]], "B": [[one, one, one]], "C": [[one]]}})))],
            ["A is 1x2", "B is 1x3", "C is 1x1"]),
        "problem-mismatch": (["axyb-hermitian", "--input", str(EX42)], ["axyb", "axyb-hermitian"]),
        "not-square-hermitian": (["axyb-hermitian", "--input", str(_write(tmp / "rect.json", json.dumps(
            {"schema": "dqverify.problem/1", "matrices": {"A": [[one, one]], "B": [[one], [one]], "C": [[one]]}})))],
            ["square", "A is 1x2"]),
        "zero-denominator": (["axyb", "--input", str(_write(tmp / "zero.txt", "A = [1/0]\nB = [1]\nC = [1]\n"))],
                             ["zero"]),
        "decimal-ratio": (["axyb", "--input", str(_write(tmp / "ratio.txt", "A = [5.1/3]\nB = [1]\nC = [1]\n"))],
                          ["5.1/3"]),
        "deep-json": (["axyb", "--input", str(_write(tmp / "deep.json", '{"a": ' + "[" * 100_000))], ["nested"]),
        "huge-exponent": (["axyb", "--input", str(_write(tmp / "huge.txt", "A = [1e99999999]\nB = [1]\nC = [1]\n"))],
                          ["exponent"]),
        "too-large-for-exact": (["axyb", "--input", str(_write(tmp / "big.json", json.dumps(
            {"schema": "dqverify.problem/1", "matrices": {"A": big, "B": big, "C": big}})))], ["2304", "2000"]),
    }


BAD = ["nonexistent", "malformed-json", "garbage-text", "missing-C", "non-conforming", "problem-mismatch",
       "not-square-hermitian", "zero-denominator", "decimal-ratio", "deep-json", "huge-exponent",
       "too-large-for-exact"]


@pytest.mark.parametrize("case", BAD)
def test_bad_input_is_one_line_and_exit_2(tmp_path, case):
    argv, words = _bad_cases(tmp_path)[case]
    target = tmp_path / "new.json"
    out = run_cli(*argv, "--output", target)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dqverify: error: "), out.stderr
    for word in words:
        assert word in lines[0]
    assert out.stdout == ""
    assert not target.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".") or p.suffix == ".tmp"]


def test_bad_input_leaves_an_existing_output_alone(tmp_path):
    existing = _write(tmp_path / "existing.json", "keep me\n")
    out = run_cli("axyb", "--input", _write(tmp_path / "noc.txt", "A = [1]\nB = [1]\n"), "--output", existing)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert existing.read_text() == "keep me\n"


@pytest.mark.parametrize("case", BAD)
def test_bad_input_raises_usage_error_in_process(tmp_path, case):
    argv, words = _bad_cases(tmp_path)[case]
    args = _parser().parse_args(["solve", *argv])
    with pytest.raises(UsageError) as info:
        run_solve(args)
    message = str(info.value)
    assert "\n" not in message
    for word in words:
        assert word in message


def test_usage_errors_for_options(tmp_path):
    for argv, word in ((["--tier", "ball", "--dps", "5"], "ball"), (["--tier", "mp", "--dps", "3"], "mp"),
                       (["--output", str(tmp_path / "missing-dir" / "s.json")], "does not exist"),
                       (["--output", str(tmp_path)], "directory")):
        args = _parser().parse_args(["solve", "axyb", "--input", str(EX42), *argv])
        with pytest.raises(UsageError, match=word):
            run_solve(args)


# --- the command line ----------------------------------------------------------------------------

def test_cli_writes_output_atomically(tmp_path):
    target = tmp_path / "solution.json"
    out = run_cli("axyb", "--input", EX42, "--output", target)
    assert out.returncode == 0, out.stderr
    assert out.stdout == ""
    assert "Traceback" not in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["solution.json"]       # no temporary left
    document = json.loads(target.read_text())
    assert document["schema"] == SOLUTION_SCHEMA and document["consistent"] is True
    assert document["input"] == str(EX42)


def test_cli_prints_json_and_text_to_stdout():
    out = run_cli("axyb-hermitian", "--input", EX44, "--tier", "float64", "--dps", "8", "--text")
    assert out.returncode == 0, out.stderr
    document, end = json.JSONDecoder().raw_decode(out.stdout)
    assert document["consistent"] is False and document["tier"] == "float64"
    assert "X = [" in out.stdout[end:] and "Y = [" in out.stdout[end:] and "eps" in out.stdout[end:]
    assert "inconsistent" in out.stderr and "float64" in out.stderr


def test_cli_help_teaches():
    out = run_cli("--help")
    assert out.returncode == 0
    for word in ("axyb-hermitian", "--input", "--tier", "--dps", "--form", "--output", "--text", "--certify",
                 "examples", "exit codes"):
        assert word in out.stdout


@pytest.mark.parametrize("tier, size, certify, method, words", [
    ("mp", 9, False, "dense", ["dense", "mp", "1296", "1200", "--method structured"]),   # 8*9*(9+9)
    ("ball", 12, False, "auto", ["ball", "2304", "2000"]),
    ("float64", 36, False, "dense", ["float64", "20736", "20000"]),    # 8*36*72
    ("mp", 36, False, "auto", ["structured", "mp", "20736", "20000"]),
    ("float64", 12, True, "auto", ["--certify", "2304", "2000"]),
])
def test_size_limits_are_refused_up_front(tmp_path, tier, size, certify, method, words):
    zero = [[[0] * 8 for _ in range(size)] for _ in range(size)]
    path = _write(tmp_path / "big.json", json.dumps({"schema": "dqverify.problem/1",
                                                     "matrices": {"A": zero, "B": zero, "C": zero}}))
    argv = (["solve", "axyb", "--input", str(path), "--tier", tier, "--method", method]
            + (["--certify"] if certify else []))
    with pytest.raises(UsageError) as info:
        run_solve(_parser().parse_args(argv))
    for word in words:
        assert word in str(info.value)


# --- --method: the structured solver behind the same command (issue #8) ----------------------------

def _random_problem(tmp_path: Path, n: int, seed: int) -> Path:
    rng = np.random.default_rng(seed)
    matrices = {name: [[[str(round(float(v), 6)) for v in rng.standard_normal(8)] for _ in range(n)] for _ in range(n)]
                for name in "ABC"}
    return _write(tmp_path / f"random-{n}.json", json.dumps({"schema": "dqverify.problem/1", "matrices": matrices}))


def _unknowns(document: dict) -> np.ndarray:
    return np.array([[float(v) for v in entry] for M in (document["X"], document["Y"]) for row in M for entry in row])


def test_structured_and_dense_methods_agree_and_auto_picks_by_size(tmp_path):
    path = _random_problem(tmp_path, 4, seed=801)
    dense, _, _ = solve_inprocess("axyb", "--input", path, "--tier", "float64", "--method", "dense")
    structured, _, err = solve_inprocess("axyb", "--input", path, "--tier", "float64", "--method", "structured")
    auto, _, _ = solve_inprocess("axyb", "--input", path, "--tier", "float64")
    assert (dense["method"], structured["method"], auto["method"]) == ("dense", "structured", "structured")
    difference = np.linalg.norm(_unknowns(structured) - _unknowns(dense)) / np.linalg.norm(_unknowns(dense))
    assert difference <= 1e-10
    assert structured["solver"]["converged"] and structured["solver"]["iterations"] == len(structured["solver"]["history"]) - 1
    assert "LSQR iterations" in err
    small, _, _ = solve_inprocess("axyb", "--input", _random_problem(tmp_path, 2, seed=802), "--tier", "float64")
    assert small["method"] == "dense"


def test_structured_method_solves_past_the_dense_limit(tmp_path):
    """n = 36: 20736 real unknowns, over the dense float64 limit; no exact reference either."""
    document, _, _ = solve_inprocess("axyb", "--input", _random_problem(tmp_path, 36, seed=803), "--tier", "float64")
    assert document["method"] == "structured" and document["consistent"]
    assert float(document["residual_FR"]) < 1e-8
    assert document["agreement"]["reference"] is None


@pytest.mark.parametrize("argv, words", [
    (["axyb", "--tier", "exact", "--method", "structured"], ["float64 or mp", "flint"]),
    (["axyb", "--tier", "float64", "--method", "structured", "--form", "printed"], ["--method dense"]),
    (["dqsys", "--method", "dense"], ["--method is only for the axyb problems"]),
])
def test_method_usage_errors(tmp_path, argv, words):
    path = EX42 if argv[0] == "axyb" else ROOT / "examples" / "dqsys-ex4.1.txt"
    with pytest.raises(UsageError) as info:
        run_solve(_parser().parse_args(["solve", argv[0], "--input", str(path), *argv[1:]]))
    for word in words:
        assert word in str(info.value)
