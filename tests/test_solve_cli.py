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


# --- issue #15: no silent non-convergence ---------------------------------------------------------

#: Seed of the random float problems below (recorded so they can be replayed).
FLOAT_SEED = 1515


def _float_problem(tmp_path: Path, n: int, seed: int = FLOAT_SEED, name: str = "floats.json") -> Path:
    rng = np.random.default_rng(seed)
    matrices = {key: [[[repr(float(v)) for v in rng.standard_normal(8)] for _ in range(n)] for _ in range(n)]
                for key in "ABC"}
    path = tmp_path / name
    path.write_text(json.dumps({"schema": "dqverify.problem/1", "matrices": matrices}))
    return path


def solve_code(*argv: str) -> tuple[int, dict | None, str]:
    """Run ``solve`` in this process whatever its exit code: (code, solution JSON, stderr)."""
    args = _parser().parse_args(["solve", *map(str, argv)])
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = run_solve(args)
    if args.output is not None:
        return code, json.loads(Path(args.output).read_text()), err.getvalue()
    document, _ = json.JSONDecoder().raw_decode(out.getvalue())
    return code, document, err.getvalue()


def _residual_of(document: dict, path: Path) -> Fraction:
    """||AX - YB - C||^2 over Q, of the written (decimal) X and Y: hand-written products."""
    M = {name: entries(DQMatrix.from_entries(rows, EXACT))
         for name, rows in json.loads(path.read_text())["matrices"].items()}
    X, Y = fractions_of(document["X"]), fractions_of(document["Y"])
    return squared_norm(dq_sub(dq_sub(dq_matmul(M["A"], X), dq_matmul(Y, M["B"])), M["C"]))


def test_a_solve_that_does_not_converge_exits_1_and_keeps_its_json(tmp_path):
    """--maxiter 1 stops LSQR short of its tolerance: exit 1, one line on stderr, and the JSON is
    written (atomically, to --output) with converged false, the iterations and the residual."""
    problem = _float_problem(tmp_path, 4)
    target = tmp_path / "sol.json"
    out = run_cli("axyb", "--input", problem, "--tier", "float64", "--method", "structured", "--maxiter", "1",
                  "--reference", "none", "--output", target)
    assert out.returncode == 1, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and "NOT converged" in out.stderr
    assert "Traceback" not in out.stderr and "--maxiter" in out.stderr
    document = json.loads(target.read_text())
    assert document["converged"] is False and document["solver"]["converged"] is False
    assert isinstance(document["iterations"], int) and document["iterations"] >= 1
    assert document["convergence"]["tolerance"] > 0 and document["convergence"]["stop_reason"]
    # the residual written is the residual of the written answer (recomputed here over Q), and it
    # is far from the tolerance: the flag is not a formality
    residual = _residual_of(document, problem)
    assert abs(Fraction(document["residual_FR"]) ** 2 - residual) <= Fraction(1, 10**8) * (1 + residual)
    assert residual > Fraction(1, 10**6)
    assert not list(tmp_path.glob(".sol.json.*"))                   # no temporary left behind


def test_a_converged_structured_solve_says_so_and_exits_0(tmp_path):
    problem = _float_problem(tmp_path, 4)
    code, document, err = solve_code("axyb", "--input", problem, "--tier", "float64", "--method", "structured",
                                     "--reference", "none")
    assert code == 0 and document["converged"] is True and document["iterations"] == document["solver"]["iterations"]
    assert "convergence" not in document and len(err.strip().splitlines()) == 1
    assert _residual_of(document, problem) < Fraction(1, 10**20)     # it does solve the (consistent) problem
    code, dense, _ = solve_code("axyb", "--input", problem, "--tier", "float64", "--method", "dense",
                                "--reference", "none")
    assert code == 0 and dense["converged"] is True and "iterations" not in dense        # direct solver


def test_without_a_solver_flag_convergence_is_computed_from_the_residual(tmp_path, monkeypatch):
    """A structured solver that reports no ``converged`` flag: the command line compares the final
    relative residual with the tolerance itself (and fails when it cannot establish convergence)."""
    from dqverify.cli import solve as solve_module

    problem = _float_problem(tmp_path, 3)
    real = solve_module.solve_axyb_structured

    def without_flag(*args, **kwargs):
        solution = real(*args, **kwargs)
        solution.details.pop("converged", None)
        return solution

    monkeypatch.setattr(solve_module, "solve_axyb_structured", without_flag)
    code, document, _ = solve_code("axyb", "--input", problem, "--tier", "float64", "--method", "structured",
                                   "--reference", "none")
    assert code == 0 and document["converged"] is True
    code, document, err = solve_code("axyb", "--input", problem, "--tier", "float64", "--method", "structured",
                                     "--reference", "none", "--maxiter", "1")
    assert code == 1 and document["converged"] is False and "NOT converged" in err
    assert "computed here" in document["convergence"]["basis"]


def test_convergence_rule_by_hand():
    from dqverify.cli.solve import _convergence

    class Bare:
        pass

    never = lambda: None                                              # noqa: E731
    assert _convergence(Bare(), {"converged": True, "iterations": 3}, never)["converged"] is True
    assert _convergence(Bare(), {"converged": False}, lambda: 0.0)["converged"] is False    # the flag decides
    assert _convergence(Bare(), {"tolerance": 1e-14, "history": [1.0, 1e-15]}, never)["converged"] is True
    assert _convergence(Bare(), {"tolerance": 1e-14, "history": [1.0, 1e-3]}, never)["converged"] is False
    assert _convergence(Bare(), {"tolerance": 1e-14}, lambda: 1e-16)["converged"] is True
    assert _convergence(Bare(), {}, never)["converged"] is False      # not established: not converged
    flagged = Bare()
    flagged.converged, flagged.iterations = False, 7                  # a solution attribute wins
    state = _convergence(flagged, {"converged": True, "iterations": 2}, never)
    assert state["converged"] is False and state["iterations"] == 7


def test_maxiter_is_only_for_the_iterative_solver():
    with pytest.raises(UsageError, match="--maxiter"):
        solve_code("axyb", "--input", EX42, "--maxiter", "5")                      # exact: direct
    with pytest.raises(UsageError, match="--maxiter"):
        solve_code("axyb", "--input", EX42, "--tier", "float64", "--method", "dense", "--maxiter", "5")
    for bad in ("0", "-3", "x"):
        with pytest.raises(SystemExit), redirect_stderr(io.StringIO()):
            _parser().parse_args(["solve", "axyb", "--input", str(EX42), "--maxiter", bad])


# --- issue #15: honest output digits --------------------------------------------------------------

def _significant(text: str) -> int:
    mantissa = text.lstrip("-").split("e")[0].split("E")[0].replace(".", "").lstrip("0")
    return len(mantissa.rstrip("0")) or 1


def _numbers(document: dict) -> list[str]:
    return [v for key in ("X", "Y") for row in document[key] for entry in row for v in entry]


def test_float64_numbers_are_written_round_trip_with_at_most_17_digits(tmp_path):
    """Each float64 number reads back as the same double: against the 40-digit decimal of the
    same binary value (--digits 40), which rounds to that double, and as the shortest such text."""
    problem = _float_problem(tmp_path, 3)
    _, short, _ = solve_code("axyb", "--input", problem, "--tier", "float64", "--reference", "none")
    _, long, _ = solve_code("axyb", "--input", problem, "--tier", "float64", "--reference", "none", "--digits", "40")
    assert short["numbers"] == {"format": "decimal", "significant_digits": 17, "round_trip": True,
                                "rule": short["numbers"]["rule"]}
    assert long["numbers"]["significant_digits"] == 40 and long["numbers"]["round_trip"] is False
    texts, exact = _numbers(short), _numbers(long)
    assert len(texts) == 2 * 9 * 8
    for text, value in zip(texts, exact):
        assert float(text) == float(value)                    # the same double
        assert text == "0" or text == repr(float(text))       # and its shortest round-trip text
        assert _significant(text) <= 17
    assert float(short["residual_FR"]) == float(long["residual_FR"])
    assert max(_significant(v) for v in exact) > 17            # the 40 digits were really written
    # the JSON is no longer padded to 50 digits
    assert len(json.dumps(short)) < 0.6 * len(json.dumps(long))


def test_mp_ball_and_exact_numbers_follow_their_tier_and_digits_overrides():
    _, mp, _ = solve_code("axyb", "--input", EX42, "--tier", "mp", "--dps", "30", "--reference", "none")
    assert mp["numbers"]["significant_digits"] == 30 and max(map(_significant, _numbers(mp))) <= 30
    assert max(map(_significant, _numbers(mp))) >= 25
    _, ball, _ = solve_code("axyb", "--input", EX42, "--tier", "ball", "--dps", "20", "--reference", "none")
    assert ball["numbers"]["significant_digits"] == 23                  # floor(77 log10 2)
    assert max(map(_significant, _numbers(ball))) <= 23
    _, exact, _ = solve_code("axyb", "--input", EX42)
    assert exact["numbers"]["format"] == "exact rational" and any("/" in v for v in _numbers(exact))
    _, rounded, _ = solve_code("axyb", "--input", EX42, "--digits", "6")
    assert rounded["numbers"]["significant_digits"] == 6 and not any("/" in v for v in _numbers(rounded))
    assert max(map(_significant, _numbers(rounded))) <= 6
    for a, b in zip(_numbers(rounded), _numbers(exact)):
        assert abs(Fraction(a) - Fraction(b)) <= Fraction(1, 10**5) * max(1, abs(Fraction(b)))
    _, f64, _ = solve_code("axyb", "--input", EX42, "--tier", "float64", "--digits", "8", "--reference", "none")
    assert max(map(_significant, _numbers(f64))) <= 8


def test_text_output_uses_the_same_numbers(tmp_path):
    problem = _float_problem(tmp_path, 2)
    args = _parser().parse_args(["solve", "axyb", "--input", str(problem), "--tier", "float64", "--reference",
                                 "none", "--text"])
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        assert run_solve(args) == 0
    document, end = json.JSONDecoder().raw_decode(out.getvalue())
    back = parse_text(out.getvalue()[end:])
    assert entries(back["X"]) == fractions_of(document["X"]) and entries(back["Y"]) == fractions_of(document["Y"])


def test_help_teaches_digits_maxiter_and_exit_1():
    out = run_cli("--help")
    for word in ("--digits", "--maxiter", "round-trip", "17 significant", "converged", "1 the iterative solver"):
        assert word in out.stdout, word


# --- issue #19: shapes checked while parsing -------------------------------------------------------

def _zeros_json(path: Path, shapes: dict, last: str = "0") -> Path:
    """A problem JSON of zero matrices written fast as text; the very last number is ``last``."""
    entry = "[0,0,0,0,0,0,0,0]"
    parts = []
    for name, (m, n) in shapes.items():
        row = "[" + ",".join([entry] * n) + "]"
        parts.append(f'"{name}": [' + ",".join([row] * m) + "]")
    text = '{"schema": "dqverify.problem/1", "matrices": {' + ", ".join(parts) + "}}"
    path.write_text(text[: text.rindex("0")] + last + text[text.rindex("0") + 1:])
    return path


def test_over_limit_shapes_are_refused_before_the_numbers_are_read(tmp_path):
    """The size error comes first although the last number is unreadable: the numbers were never
    read.  JSON (pre-scan) and the papers' notation (after splitting) alike."""
    path = _zeros_json(tmp_path / "big.json", {"A": (12, 12), "B": (12, 12), "C": (12, 12)}, last='"x"')
    with pytest.raises(UsageError, match=r"8n\(p\+m\) = 2304 real unknowns; the limit is 2000"):
        solve_code("axyb", "--input", path)
    small = _zeros_json(tmp_path / "small.json", {"A": (2, 2), "B": (2, 2), "C": (2, 2)}, last='"x"')
    with pytest.raises(UsageError, match="not an exact decimal"):              # the control: it is read
        solve_code("axyb", "--input", small)
    block = "[ " + " ; ".join([", ".join(["1"] * 12)] * 12) + " ]"
    text = tmp_path / "big.txt"
    text.write_text(f"A = {block}\nB = {block}\nC = {block[:-2]}, @@ ]\n")
    with pytest.raises(UsageError, match="2304 real unknowns"):
        solve_code("axyb", "--input", text)
    # A alone (its numbers unreadable) already exceeds the limit in the text notation
    text.write_text("A = [ " + " ; ".join([", ".join(["@"] * 30)] * 30) + " ]\nB = [1]\nC = [1]\n")
    with pytest.raises(UsageError, match="at least"):
        solve_code("axyb", "--input", text)


def test_the_entry_cap_applies_to_every_matrix_of_the_input(tmp_path, monkeypatch):
    from dqverify.cli import solve as solve_module

    monkeypatch.setattr(solve_module, "MAX_INPUT_ENTRIES", 10)
    path = _zeros_json(tmp_path / "extra.json", {"A": (1, 1), "B": (1, 1), "C": (1, 1), "Z": (3, 4)})
    with pytest.raises(UsageError, match="hold 15 entries .* at most 10"):
        solve_code("axyb", "--input", path)


def test_a_large_over_limit_file_is_refused_quickly_and_in_little_memory(tmp_path):
    """An 8.6 MB problem JSON (480,000 entries, n = 400) for the exact tier: refused from the
    pre-scan.  Parsing it in full, as before, took more than 2 GB; the child's peak memory is
    measured here (ru_maxrss of the child alone, through a wrapper process)."""
    path = _zeros_json(tmp_path / "n400.json", {"A": (400, 400), "B": (400, 400), "C": (400, 400)})
    wrapper = ("import resource, subprocess, sys\n"
               "r = subprocess.run([sys.executable, '-m', 'dqverify', 'solve', 'axyb', '--input', sys.argv[1]],"
               " capture_output=True, text=True)\n"
               "print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
               "sys.stderr.write(r.stderr)\n")
    out = subprocess.run([sys.executable, "-c", wrapper, str(path)], capture_output=True, text=True, timeout=300,
                         cwd=ROOT)
    code, peak_kb = map(int, out.stdout.split())
    assert code == 2 and "too large" in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert peak_kb < 700_000, peak_kb                              # about 200 MB, of which ~150 MB is imports


def test_an_input_over_the_byte_cap_is_refused_before_parsing(tmp_path):
    from dqverify.cli.files import MAX_INPUT_BYTES

    path = tmp_path / "huge.json"
    with open(path, "wb") as handle:                               # sparse: no disk is written
        handle.truncate(MAX_INPUT_BYTES + 1)
    with pytest.raises(UsageError, match="larger than 64 MiB"):
        solve_code("axyb", "--input", path)


# --- --method refined (issue #15): mixed-precision refinement, certified in the ball tier ----------

#: Seed of the full-rank instance of the refined-method tests.
REFINED_SEED = 15


@pytest.fixture(scope="module")
def full_rank(tmp_path_factory):
    rng = np.random.default_rng(REFINED_SEED)
    matrices = {"A": _random_dq(rng, 2, 2), "B": _random_dq(rng, 2, 2), "C": _random_dq(rng, 2, 2)}
    path = problem_json(tmp_path_factory.mktemp("fr") / "problem.json", matrices, "axyb")
    return path, matrices, _sympy_min_norm(matrices)


def _fractions_of_decimals(rows) -> list:
    return [[[Fraction(v) for v in entry] for entry in row] for row in rows]


def test_refined_mp_reaches_the_requested_digits_on_a_rank_deficient_instance(rank_deficient, tmp_path):
    path, matrices = rank_deficient
    document, _, err = solve_inprocess("axyb", "--input", path, "--tier", "mp", "--dps", "40",
                                       "--method", "refined", "--output", tmp_path / "s.json")
    assert document["method"] == "refined" and document["converged"] is True
    z = _sympy_min_norm(matrices)                       # SymPy's pinv of the brute-force matrix
    approx = _unknown_vector(_fractions_of_decimals(document["X"]), _fractions_of_decimals(document["Y"]))
    assert max(abs(a - b) for a, b in zip(approx, z)) < Fraction(1, 10 ** 38)
    assert document["refinement"]["digits"] == 40 and "refined in" in err


def test_refined_ball_encloses_the_exact_solution(full_rank, tmp_path):
    path, _, z = full_rank
    document, _, _ = solve_inprocess("axyb", "--input", path, "--tier", "ball", "--dps", "40",
                                     "--method", "refined", "--output", tmp_path / "s.json")
    mid = _unknown_vector(_fractions_of_decimals(document["X"]), _fractions_of_decimals(document["Y"]))
    radius = Fraction(max(document["X_radius"], document["Y_radius"]))
    assert 0 < radius < Fraction(1, 10 ** 35)
    # the midpoints are written to the ball's digits, so allow one unit of the last written digit
    digits = len(document["X"][0][0][0].lstrip("-0.")) or 1
    assert all(abs(a - b) <= radius + Fraction(1, 10 ** (digits - 2)) for a, b in zip(mid, z))
    assert "enclosure" in document["refinement"]
    # a midpoint moved by 10 radii leaves its ball: the check can fail
    assert not abs(mid[0] + 10 * radius - z[0]) <= radius


def test_refined_ball_without_a_certificate_is_one_line_exit_2(rank_deficient, tmp_path):
    path, _ = rank_deficient
    target = tmp_path / "s.json"
    result = run_cli("axyb", "--input", path, "--tier", "ball", "--dps", "30", "--method", "refined",
                     "--output", target)
    assert result.returncode == 2, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "no certified enclosure" in result.stderr
    assert not target.exists()


def test_refined_needs_a_high_precision_tier(full_rank):
    path, _, _ = full_rank
    for tier in ("float64", "exact"):
        result = run_cli("axyb", "--input", path, "--tier", tier, "--method", "refined")
        assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1, result.stderr
        assert "--method refined" in result.stderr


def test_refined_stopped_short_exits_1_with_converged_false(full_rank, tmp_path):
    path, _, _ = full_rank
    target = tmp_path / "s.json"
    result = run_cli("axyb", "--input", path, "--tier", "mp", "--dps", "60", "--method", "refined",
                     "--maxiter", "1", "--output", target)
    assert result.returncode == 1, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "NOT converged" in result.stderr
    assert json.loads(target.read_text())["converged"] is False


def test_refined_hermitian_agrees_with_the_exact_tier(tmp_path):
    rng = np.random.default_rng(REFINED_SEED + 1)
    matrices = {"A": _random_dq(rng, 2, 2), "B": _random_dq(rng, 2, 2), "C": _random_dq(rng, 2, 2)}
    path = problem_json(tmp_path / "h.json", matrices, "axyb-hermitian")
    exact, _, _ = solve_inprocess("axyb-hermitian", "--input", path, "--output", tmp_path / "e.json")
    refined, _, _ = solve_inprocess("axyb-hermitian", "--input", path, "--tier", "mp", "--dps", "40",
                                    "--method", "refined", "--output", tmp_path / "r.json")
    a = _unknown_vector(fractions_of(exact["X"]), fractions_of(exact["Y"]))
    b = _unknown_vector(_fractions_of_decimals(refined["X"]), _fractions_of_decimals(refined["Y"]))
    assert max(abs(x - y) for x, y in zip(a, b)) < Fraction(1, 10 ** 38)
