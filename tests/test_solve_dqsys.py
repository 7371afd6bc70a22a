"""Exact solvers of paper dqsys (AX = B, XC = D; one-sided; eta-Hermitian) and ``dqverify solve dqsys``.

The references are computed here, independently of :mod:`numeric.dqsys_solve` and
:func:`numeric.dqsys.system_matrix`:

* the real system is built in this file from the real representation psi
  (``psi^c(AX) = psi(A) psi^c(X)``, column by column of X) and, for XC = D, from the equivalent
  ``C^H X^H = D^H`` with the conjugate transpose written out by hand; its exact ranks come from
  SymPy (``DomainMatrix`` over QQ), not python-flint;
* eta-Hermitian X is imposed by extra rows ``X^{eta*} - X = 0`` (the map ``q -> -eta q^- eta``
  from a hand-written Hamilton product), not by the symmetrizer the solver uses;
* every returned X is checked by hand-written dual quaternion products over Fractions.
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

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import QQ
from sympy.polys.matrices import DomainMatrix

from dqverify.numeric import EXACT, DQMatrix
from dqverify.numeric.dqsys_solve import MAX_UNKNOWNS, DQSysInputError, solve_dqsys
from dqverify.numeric.notation import parse_text
from dqverify.cli.errors import UsageError
from dqverify.cli.solve import SOLUTION_SCHEMA, add_parser as add_solve_parser, run as run_solve

ROOT = Path(__file__).resolve().parents[1]
EX41 = ROOT / "examples" / "dqsys-ex4.1.txt"

#: Example 4.1 as printed in the paper (Section 4), written out here, not read from examples/.
PRINTED_41 = """
A = [ i, 0 ; 0, j ] + [ k, j ; 0, i ] eps
B = [ i, -1 ; 0, i ] + [ k, -1 + i + j ; -1, 0 ] eps
C = [ 1 + i, 0 ; j, k ] + [ 0, 1 ; j, 0 ] eps
D = [ 1 + i + k, -j ; -i, -1 ] + [ 2k, 1 - j ; -i + 2j - k, k ] eps
X = [ 1, i ; 0, k ] + [ 0, i ; j, 1 ] eps
"""

SIGNS = (1, -1, -1, -1, 1, -1, -1, -1)          # conjugation of the 8 components
UNIT = {"i": (0, 1, 0, 0), "j": (0, 0, 1, 0), "k": (0, 0, 0, 1)}


# --- hand-written dual quaternion arithmetic over Fractions ---------------------------------------

from tests.handwritten import conj_transpose, dq_matmul, entries, fractions_of  # noqa: E402,F401
from tests.handwritten import dq_sub as minus  # noqa: E402
from tests.handwritten import qmul as _qmul  # noqa: E402
from tests.handwritten import squared_norm as sq_norm  # noqa: E402

def _eta_q(eta, q):
    """``-eta q^- eta`` for one quaternion (4 Fractions)."""
    e = UNIT[eta]
    bar = (q[0], -q[1], -q[2], -q[3])
    return tuple(-v for v in _qmul(_qmul(e, bar), e))


def eta_conj(eta, X):
    """``X^{eta*} = -eta X^H eta`` entry by entry: (X^{eta*})[a][b] = -eta conj(X[b][a]) eta."""
    return [[list(_eta_q(eta, X[b][a][:4])) + list(_eta_q(eta, X[b][a][4:])) for b in range(len(X))]
            for a in range(len(X[0]))]


def dq(rows) -> DQMatrix:
    return DQMatrix.from_entries(rows, EXACT)


# --- the independent real system -----------------------------------------------------------------

def _frac_matrix(array) -> list[list[Fraction]]:
    return [[Fraction(int(v.p), int(v.q)) if hasattr(v, "q") else Fraction(v) for v in row] for row in array]


def _u_index(n, i, j, c):
    """Coordinate of X[i, j] component c: the columns of psi^c(X) (8n x k) stacked."""
    return j * 8 * n + c * n + i


def _x_from_u(u, n, k):
    return [[[u[_u_index(n, i, j, c)] for c in range(8)] for j in range(k)] for i in range(n)]


def _u_from_x(X):
    n, k = len(X), len(X[0])
    u = [Fraction(0)] * (8 * n * k)
    for i in range(n):
        for j in range(k):
            for c in range(8):
                u[_u_index(n, i, j, c)] = X[i][j][c]
    return u


def _block_diag_rows(P, copies, width_each):
    """Rows of I_copies (x) P as lists of length copies * width_each."""
    rows = []
    for b in range(copies):
        for r in P:
            rows.append([Fraction(0)] * (b * width_each) + list(r) + [Fraction(0)] * ((copies - b - 1) * width_each))
    return rows


def _column_stack(Y):
    """psi^c(Y) of an entries matrix, columns stacked (the u-order for that matrix)."""
    m, n = len(Y), len(Y[0])
    return [Y[i][j][c] for j in range(n) for c in range(8) for i in range(m)]


def real_system(A, B, C, D, n, k):
    """(M, b) in the u coordinates of X (n x k): AX = B by psi(A) psi^c(X), XC = D by C^H X^H = D^H."""
    rows, rhs = [], []
    N = 8 * n * k
    if A is not None:
        P = _frac_matrix(dq(A).psi())                       # 8m x 8n
        rows += _block_diag_rows(P, k, 8 * n)
        rhs += _column_stack(B)
    if C is not None:
        CH = conj_transpose(C)                              # l x k
        P = _frac_matrix(dq(CH).psi())                      # 8l x 8k
        # T: u -> columns of psi^c(X^H) stacked (X^H is k x n), a signed permutation
        T = []
        for b in range(n):
            for c in range(8):
                for a in range(k):
                    row = [Fraction(0)] * N
                    row[_u_index(n, b, a, c)] = Fraction(SIGNS[c])
                    T.append(row)
        blocks = _block_diag_rows(P, n, 8 * k)               # acts on psi^c(X^H) column by column
        rows += [[sum((r[t] * T[t][s] for t in range(len(T)) if r[t]), Fraction(0)) for s in range(N)]
                 for r in blocks]
        rhs += _column_stack(conj_transpose(D))
    return rows, rhs


def eta_rows(eta, n):
    """Rows of X^{eta*} - X = 0 in the u coordinates of an n x n X."""
    N = 8 * n * n
    out = []
    for a in range(n):
        for b in range(n):
            for part in (0, 4):
                for c in range(4):
                    row = [Fraction(0)] * N
                    # component c of part of (X^{eta*})[a][b] = eta-map of X[b][a]; read it off units
                    for c2 in range(4):
                        unit = [Fraction(0)] * 4
                        unit[c2] = Fraction(1)
                        row[_u_index(n, b, a, part + c2)] += _eta_q(eta, unit)[c]
                    row[_u_index(n, a, b, part + c)] -= 1
                    out.append(row)
    return out


def sympy_rank(rows, ncols) -> int:
    if not rows:
        return 0
    return DomainMatrix([[QQ(v.numerator, v.denominator) for v in r] for r in rows], (len(rows), ncols), QQ).rank()


def augmented(rows, rhs):
    return [list(r) + [v] for r, v in zip(rows, rhs)]


def test_real_system_builder_is_right():
    """The test's own ground truth: M u(X) equals the stacked psi^c of AX and of (XC)^H."""
    m = parse_text(PRINTED_41)
    A, B, C, D, X = (entries(m[name]) for name in "ABCDX")
    rows, _ = real_system(A, B, C, D, 2, 2)
    u = _u_from_x(X)
    image = [sum((r[t] * u[t] for t in range(len(u))), Fraction(0)) for r in rows]
    assert image == _column_stack(dq_matmul(A, X)) + _column_stack(conj_transpose(dq_matmul(X, C)))
    # the eta rows vanish exactly on eta-Hermitian matrices
    for eta in "ijk":
        H = [[[x + y for x, y in zip(a, b)] for a, b in zip(ra, rb)] for ra, rb in zip(X, eta_conj(eta, X))]
        assert eta_conj(eta, H) == H and eta_conj(eta, eta_conj(eta, X)) == X
        for u, zero in ((_u_from_x(H), True), (_u_from_x(X), False)):
            values = [sum((r[t] * u[t] for t in range(len(u)) if r[t]), Fraction(0)) for r in eta_rows(eta, 2)]
            assert all(v == 0 for v in values) == zero


# --- Example 4.1 through the command line ----------------------------------------------------------

def run_cli(*args, cwd=ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "dqverify", "solve", *map(str, args)], capture_output=True,
                          text=True, timeout=120, cwd=cwd)


def test_example_4_1_via_cli():
    out = run_cli("dqsys", "--input", "examples/dqsys-ex4.1.txt")
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr and len(out.stderr.strip().splitlines()) == 1
    document = json.loads(out.stdout)
    assert document["schema"] == SOLUTION_SCHEMA
    assert (document["problem"], document["equations"], document["eta"], document["tier"]) == \
        ("dqsys", ["AX = B", "XC = D"], None, "exact")
    assert document["consistent"] is True and document["solution_set_dimension"] == 0
    assert "residual_FR_squared" not in document
    printed = parse_text(PRINTED_41)
    assert fractions_of(document["X"]) == entries(printed["X"])
    assert document["formula_agrees"] is True and document["X_source"] == "formula"
    # the certificate against SymPy's ranks of the independent real system
    A, B, C, D = (entries(printed[name]) for name in "ABCD")
    rows, rhs = real_system(A, B, C, D, 2, 2)
    assert document["certificate"] == {"rank": sympy_rank(rows, 32), "rank_augmented":
                                       sympy_rank(augmented(rows, rhs), 33), "unknowns": 32}
    X = fractions_of(document["X"])
    assert dq_matmul(A, X) == B and dq_matmul(X, C) == D


# --- property tests: the system and the one-sided equations ---------------------------------------

small = st.integers(-2, 2)


@st.composite
def dq_ints(draw, m, n):
    return [[[Fraction(draw(small)) for _ in range(8)] for _ in range(n)] for _ in range(m)]


@st.composite
def low_rank(draw, m, n):
    """Standard part F G (small integer quaternion factors, rank < min(m, n) when possible), dual random."""
    top = min(m, n)
    r = draw(st.integers(0, top - 1 if top > 1 else 1))
    dual = draw(dq_ints(m, n))
    if r == 0:
        standard = [[[Fraction(0)] * 4 for _ in range(n)] for _ in range(m)]
    else:
        F = [[e[:4] + [Fraction(0)] * 4 for e in row] for row in draw(dq_ints(m, r))]
        G = [[e[:4] + [Fraction(0)] * 4 for e in row] for row in draw(dq_ints(r, n))]
        standard = [[e[:4] for e in row] for row in dq_matmul(F, G)]
    return [[standard[i][j] + dual[i][j][4:] for j in range(n)] for i in range(m)]


@st.composite
def system_instances(draw, equations):
    m, n, k, l = (draw(st.integers(1, 3)) for _ in range(4))
    if n * k > 6:                                  # keep SymPy's and flint's work small
        k = max(1, 6 // n)
    A, C = draw(low_rank(m, n)), draw(low_rank(k, l))
    X = draw(dq_ints(n, k))
    B, D = dq_matmul(A, X), dq_matmul(X, C)
    kinds = {"AX = B": ["consistent", "perturb B", "perturb dual of B"],
             "XC = D": ["consistent", "perturb D", "perturb dual of D"]}.get(
        equations, ["consistent", "perturb B", "perturb D", "perturb dual of B", "perturb dual of D"])
    kind = draw(st.sampled_from(kinds))

    def perturb(M, rows, cols, dual_only):
        E = draw(dq_ints(rows, cols))
        return [[x[:4] + [v + w for v, w in zip(x[4:], y[4:])] if dual_only else [v + w for v, w in zip(x, y)]
                 for x, y in zip(rx, ry)] for rx, ry in zip(M, E)]

    if kind.endswith("B"):
        B = perturb(B, m, k, "dual" in kind)
    elif kind.endswith("D"):
        D = perturb(D, n, l, "dual" in kind)
    if equations == "AX = B":
        C = D = None
    elif equations == "XC = D":
        A = B = None
    return A, B, C, D, n, k


def _check_against_brute_force(solution, A, B, C, D, n, k, eta=None):
    """Consistency, dimension, exactness of X and (inconsistent) minimal-norm least squares, against SymPy.

    For eta the unknowns are all of X with the extra rows X^{eta*} - X = 0; the least-squares part is then
    checked inside the eta-Hermitian subspace: the normal equations restricted to it, and X orthogonal to
    every eta-Hermitian Z with AZ = 0."""
    rows, rhs = real_system(A, B, C, D, n, k)
    M_rows = [list(r) for r in rows]
    extra = eta_rows(eta, n) if eta else []
    rows, rhs = rows + extra, rhs + [Fraction(0)] * len(extra)
    N = 8 * n * k
    rank = sympy_rank(rows, N)
    rank_aug = sympy_rank(augmented(rows, rhs), N + 1)
    assert solution.consistent == (rank == rank_aug)
    assert solution.solution_set_dimension == N - rank
    X = entries(solution.X)
    assert (len(X), len(X[0])) == (n, k)
    residual = Fraction(0)
    if A is not None:
        residual += sq_norm(minus(dq_matmul(A, X), B))
    if C is not None:
        residual += sq_norm(minus(dq_matmul(X, C), D))
    if solution.consistent:
        assert residual == 0                                   # X solves every equation exactly
        if solution.formula_agrees:
            assert solution.X_source == "formula" and solution.X_formula is None
        else:                                                  # the formula's X really fails
            F = entries(solution.X_formula)
            assert (A is not None and dq_matmul(A, F) != B) or (C is not None and dq_matmul(F, C) != D) or \
                (eta is not None and eta_conj(eta, F) != F)
    else:
        assert residual > 0 and solution.formula_agrees is False
        assert Fraction(str(solution.residual_FR_squared)) == residual
        u = _u_from_x(X)
        if eta is None:
            # minimal-norm least squares: normal equations M^T (M u - b) = 0 and u in the row space of M
            r = [sum((row[t] * u[t] for t in range(N) if row[t]), Fraction(0)) - c for row, c in zip(rows, rhs)]
            for s in range(N):
                assert sum((rows[t][s] * r[t] for t in range(len(rows)) if rows[t][s]), Fraction(0)) == 0
            assert sympy_rank(rows + [u], N) == rank
        else:
            _check_eta_least_squares(A, B, X, n, eta, M_rows + extra)
    return rank, rank_aug


def _herm(eta, Z):
    return [[[x + y for x, y in zip(a, b)] for a, b in zip(ra, rb)] for ra, rb in zip(Z, eta_conj(eta, Z))]


def _check_eta_least_squares(A, B, X, n, eta, homogeneous_rows):
    """<AZ, AX - B> = 0 for every eta-Hermitian Z (least squares in the subspace), and <X, Z> = 0 for every
    eta-Hermitian Z with AZ = 0 (minimal norm), Z from SymPy's null space of [M; X^{eta*} - X]."""
    N = 8 * n * n
    R = minus(dq_matmul(A, X), B)
    for t in range(N):
        unit = [Fraction(0)] * N
        unit[t] = Fraction(1)
        AZ = dq_matmul(A, _herm(eta, _x_from_u(unit, n, n)))
        assert sum((p * q for ra, rr in zip(AZ, R) for a, r in zip(ra, rr) for p, q in zip(a, r)), Fraction(0)) == 0
    kernel = DomainMatrix([[QQ(v.numerator, v.denominator) for v in r] for r in homogeneous_rows],
                          (len(homogeneous_rows), N), QQ).nullspace().to_Matrix()
    u = _u_from_x(X)
    for z in range(kernel.rows):
        assert sum((Fraction(int(kernel[z, t].p), int(kernel[z, t].q)) * u[t] for t in range(N)), Fraction(0)) == 0


@pytest.mark.parametrize("equations", ["AX = B, XC = D", "AX = B", "XC = D"])
def test_random_rank_deficient_instances_against_sympy(equations):
    @given(system_instances(equations))
    def check(instance):
        A, B, C, D, n, k = instance
        solution = solve_dqsys(*(None if M is None else dq(M) for M in (A, B, C, D)))
        rank, rank_aug = _check_against_brute_force(solution, A, B, C, D, n, k)
        assert solution.certificate == {"rank": rank, "rank_augmented": rank_aug, "unknowns": 8 * n * k}
        assert solution.equations == tuple(e for e, M in (("AX = B", A), ("XC = D", C)) if M is not None)

    check()


def test_strategies_meet_both_verdicts():
    """The strategies reach consistent and inconsistent instances of each problem (not vacuous)."""
    seen = set()
    for equations in ("AX = B, XC = D", "AX = B", "XC = D"):
        @settings(max_examples=25)
        @given(system_instances(equations))
        def collect(instance):
            A, B, C, D, n, k = instance
            seen.add((equations, solve_dqsys(*(None if M is None else dq(M) for M in (A, B, C, D))).consistent))

        collect()
    for eta in "ijk":
        @settings(max_examples=15)
        @given(eta_instances(eta))
        def collect_eta(instance):
            A, B, n = instance
            seen.add((eta, solve_dqsys(dq(A), dq(B), eta=eta).consistent))

        collect_eta()
    assert seen == {(e, v) for e in ("AX = B, XC = D", "AX = B", "XC = D", "i", "j", "k") for v in (True, False)}


# --- eta-Hermitian -------------------------------------------------------------------------------

@st.composite
def eta_instances(draw, eta):
    """Consistent: A = H G, B = A H = H G H with H, G eta-Hermitian (H of low rank); else B eta-Hermitian
    at random and A of low rank."""
    n = draw(st.integers(1, 3))

    if draw(st.booleans()):
        F = draw(low_rank(n, n))
        H = dq_matmul(F, eta_conj(eta, F))
        G = _herm(eta, draw(dq_ints(n, n)))
        A = dq_matmul(H, G)
        B = dq_matmul(A, H)
    else:
        A = draw(low_rank(n, n))
        B = _herm(eta, draw(dq_ints(n, n)))
    return A, B, n


@pytest.mark.parametrize("eta", ["i", "j", "k"])
def test_eta_hermitian_against_sympy(eta):
    @settings(max_examples=15)
    @given(eta_instances(eta))
    def check(instance):
        A, B, n = instance
        assert eta_conj(eta, B) == B
        solution = solve_dqsys(dq(A), dq(B), eta=eta)
        assert solution.eta == eta and solution.equations == ("AX = B",)
        X = entries(solution.X)
        assert eta_conj(eta, X) == X                        # the returned X is eta-Hermitian
        # dimension of the eta-Hermitian subspace = 8n^2 - rank of the constraint rows
        N = 8 * n * n
        assert solution.certificate["eta_hermitian_subspace_dimension"] == N - sympy_rank(eta_rows(eta, n), N)
        assert solution.certificate["unknowns"] == N
        _check_against_brute_force(solution, A, B, None, None, n, n, eta=eta)

    check()


@pytest.mark.parametrize("eta", ["i", "j", "k"])
def test_no_eta_hermitian_solution(eta):
    """A = diag(2, 1), B = [[0, 1], [1, 0]]: the only solution A^-1 B = [[0, 1/2], [1, 0]] is not eta-Hermitian."""
    m = parse_text("A = [2, 0 ; 0, 1]\nB = [0, 1 ; 1, 0]")
    general = solve_dqsys(m["A"], m["B"])
    assert general.consistent and general.solution_set_dimension == 0
    assert entries(general.X) == entries(parse_text("X = [0, 1/2 ; 1, 0]")["X"])
    solution = solve_dqsys(m["A"], m["B"], eta=eta)
    assert solution.consistent is False and solution.formula_agrees is False
    assert solution.certificate["rank"] < solution.certificate["rank_augmented"]
    X = entries(solution.X)
    assert eta_conj(eta, X) == X
    # the eta-Hermitian least-squares solution: real symmetric [[0, x], [x, 0]] minimizing (2x - 1)^2 + (x - 1)^2
    # gives x = 3/5, residual 1/5 (the other components only add to the residual)
    assert X == entries(parse_text("X = [0, 3/5 ; 3/5, 0]")["X"])
    assert Fraction(str(solution.residual_FR_squared)) == Fraction(1, 5)


def test_input_errors_of_the_solver():
    m = parse_text("A = [1, 0]\nB = [1 ; 2]\nS = [1, i ; -i, 1]\nR = [1, 2 ; 3, 4]")
    with pytest.raises(DQSysInputError, match="A is 1x2, B is 2x1"):
        solve_dqsys(m["A"], m["B"])
    with pytest.raises(DQSysInputError, match="without D"):
        solve_dqsys(C=m["A"])
    with pytest.raises(DQSysInputError, match="Hermitian"):
        solve_dqsys(m["S"], m["R"], eta="j")
    with pytest.raises(DQSysInputError, match="square"):
        solve_dqsys(m["A"], m["A"], eta="j")
    with pytest.raises(DQSysInputError, match="eta"):
        solve_dqsys(m["S"], m["S"], eta="x")
    big = DQMatrix.zeros(9, 9)
    with pytest.raises(DQSysInputError, match=f"648.*{MAX_UNKNOWNS}"):
        solve_dqsys(big, big)


# --- the command line: one-sided problems, eta, bad input ------------------------------------------

def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dqverify")
    add_solve_parser(parser.add_subparsers(dest="command"))
    return parser


def solve_inprocess(*argv):
    args = _parser().parse_args(["solve", *map(str, argv)])
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        assert run_solve(args) == 0
    document, end = json.JSONDecoder().raw_decode(out.getvalue())
    return document, out.getvalue()[end:], err.getvalue()


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_cli_one_sided_equations(tmp_path):
    ab = _write(tmp_path / "ab.txt", "problem: dqsys\nA = [ i, 0 ; 0, j ] + [ k, j ; 0, i ] eps\n"
                                     "B = [ i, -1 ; 0, i ] + [ k, -1 + i + j ; -1, 0 ] eps\n")
    document, rest, err = solve_inprocess("dqsys", "--input", ab, "--text")
    assert document["equations"] == ["AX = B"] and document["consistent"] is True
    assert document["sizes"] == {"m": 2, "n": 2, "k": 2, "X": [2, 2]}
    assert fractions_of(document["X"]) == entries(parse_text(PRINTED_41)["X"])     # A is invertible
    assert "X = [" in rest and "AX = B" in err
    cd = _write(tmp_path / "cd.txt", "C = [ 1, 0 ; 0, 0 ]\nD = [ 1, 0 ; 0, 1 ]\n")
    document, _, _ = solve_inprocess("dqsys", "--input", cd)
    assert document["equations"] == ["XC = D"] and document["consistent"] is False
    assert Fraction(document["residual_FR_squared"]) == 1            # column 2 of XC is 0, D has 1 there
    assert document["certificate"]["unknowns"] == 32


def test_cli_eta(tmp_path):
    path = _write(tmp_path / "eta.json", json.dumps({"schema": "dqverify.problem/1", "problem": "dqsys-eta",
                  "matrices": {"A": [[[2] + [0] * 7, [0] * 8], [[0] * 8, [1] + [0] * 7]],
                               "B": [[[0] * 8, [1] + [0] * 7], [[1] + [0] * 7, [0] * 8]]}}))
    document, _, err = solve_inprocess("dqsys-eta", "--eta", "j", "--input", path)
    assert (document["problem"], document["eta"], document["consistent"]) == ("dqsys-eta", "j", False)
    assert document["residual_FR_squared"] == "1/5" and "inconsistent" in err
    assert fractions_of(document["X"]) == entries(parse_text("X = [0, 3/5 ; 3/5, 0]")["X"])


def test_help_describes_dqsys():
    text = add_solve_parser(argparse.ArgumentParser(prog="dqverify").add_subparsers()).format_help()
    for word in ("dqsys", "dqsys-eta", "--eta", "dqverify solve dqsys --input examples/dqsys-ex4.1.txt"):
        assert word in text


def _bad_cases(tmp: Path) -> dict:
    one = [1, 0, 0, 0, 0, 0, 0, 0]
    return {
        "missing-D": (["dqsys", "--input", _write(tmp / "nod.txt", "A = [1]\nB = [1]\nC = [1]\n")],
                      ["missing matrix D", "C"]),
        "eta-missing": (["dqsys-eta", "--input", _write(tmp / "e.txt", "A = [1]\nB = [1]\n")], ["--eta"]),
        "eta-for-dqsys": (["dqsys", "--eta", "i", "--input", EX41], ["--eta", "dqsys-eta"]),
        "structured-exact": (["dqsys", "--input", EX41, "--method", "structured"], ["--method", "float64", "exact"]),
        "ball-too-large": (["dqsys", "--tier", "ball", "--input", _write(tmp / "bigball.json", json.dumps(
            {"schema": "dqverify.problem/1", "matrices": {"A": [[one] * 9] * 9, "B": [[one] * 9] * 9}}))],
            ["648", "600", "ball"]),
        "non-conforming": (["dqsys", "--input", _write(tmp / "sizes.json", json.dumps(
            {"schema": "dqverify.problem/1", "matrices": {"A": [[one, one]], "B": [[one]], "C": [[one], [one]],
                                                          "D": [[one], [one]]}}))],
            ["A is 1x2", "B is 1x1", "C is 2x1", "D is 2x1"]),
        "not-eta-hermitian": (["dqsys-eta", "--eta", "k", "--input", _write(tmp / "nh.txt", "A = [1]\nB = [2k]\n")],
                              ["k-Hermitian"]),
        "too-large": (["dqsys", "--input", _write(tmp / "big.json", json.dumps(
            {"schema": "dqverify.problem/1", "matrices": {"A": [[one] * 9] * 9, "B": [[one] * 9] * 9}}))],
            ["648", "600"]),
    }


@pytest.mark.parametrize("case", ["missing-D", "eta-missing", "structured-exact", "non-conforming"])
def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, case):
    argv, words = _bad_cases(tmp_path)[case]
    target = tmp_path / "new.json"
    out = run_cli(*argv, "--output", target)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dqverify: error: "), out.stderr
    for word in words:
        assert word in lines[0]
    assert out.stdout == "" and not target.exists()


@pytest.mark.parametrize("case", ["missing-D", "eta-missing", "eta-for-dqsys", "structured-exact", "non-conforming",
                                  "not-eta-hermitian", "too-large", "ball-too-large"])
def test_bad_input_raises_usage_error_in_process(tmp_path, case):
    argv, words = _bad_cases(tmp_path)[case]
    with pytest.raises(UsageError) as info:
        run_solve(_parser().parse_args(["solve", *map(str, argv)]))
    assert "\n" not in str(info.value)
    for word in words:
        assert word in str(info.value)


def test_axyb_refuses_eta():
    with pytest.raises(UsageError, match="--eta"):
        run_solve(_parser().parse_args(["solve", "axyb", "--eta", "i", "--input", str(EX41)]))


# --- issue #15: no silent non-convergence; honest digits; issue #19: shapes while reading ---------

#: Seed of the random float dqsys problem below.
DQSYS_FLOAT_SEED = 1519


def _float_dqsys(tmp_path: Path, n: int = 4) -> Path:
    import numpy as np

    rng = np.random.default_rng(DQSYS_FLOAT_SEED)
    mats = {name: [[[repr(float(v)) for v in rng.standard_normal(8)] for _ in range(n)] for _ in range(n)]
            for name in "ABCD"}
    return _write(tmp_path / "dqsys-floats.json", json.dumps({"schema": "dqverify.problem/1", "matrices": mats}))


def test_dqsys_structured_solve_that_does_not_converge_exits_1(tmp_path):
    """A random (inconsistent) AX = B, XC = D with --maxiter 1: exit 1, one line, converged false in
    the JSON that is still written; without --maxiter the same solve converges and exits 0."""
    problem = _float_dqsys(tmp_path)
    target = tmp_path / "x.json"
    out = run_cli("dqsys", "--input", problem, "--tier", "float64", "--method", "structured", "--maxiter", "1",
                  "--reference", "none", "--output", target)
    assert out.returncode == 1, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and "NOT converged" in out.stderr
    document = json.loads(target.read_text())
    assert document["converged"] is False and document["solver"]["converged"] is False
    assert document["iterations"] >= 1 and document["X"]
    out = run_cli("dqsys", "--input", problem, "--tier", "float64", "--method", "structured", "--reference", "none",
                  "--output", target)
    assert out.returncode == 0, out.stderr
    document = json.loads(target.read_text())
    assert document["converged"] is True and "NOT converged" not in out.stderr


def test_dqsys_numbers_follow_the_tier(tmp_path):
    document, _, _ = solve_inprocess("dqsys", "--input", EX41)
    assert document["numbers"]["format"] == "exact rational" and document["converged"] is True
    document, _, _ = solve_inprocess("dqsys", "--input", _float_dqsys(tmp_path, 2), "--tier", "float64",
                                     "--reference", "none")
    values = [v for row in document["X"] for entry in row for v in entry]
    assert document["numbers"]["round_trip"] is True
    assert all(v == "0" or v == repr(float(v)) for v in values)
    document, _, _ = solve_inprocess("dqsys", "--input", EX41, "--digits", "4")
    assert all("/" not in v for row in document["X"] for entry in row for v in entry)


def test_dqsys_over_limit_shapes_are_refused_while_reading(tmp_path):
    """X would be 30 x 30 (7200 unknowns > 600 exact): refused from the shapes, although a number is bad."""
    one = ", ".join(["1"] * 30)
    block = "[ " + " ; ".join([one] * 29 + [one[:-1] + "@"]) + " ]"
    path = _write(tmp_path / "big.txt", f"A = {block}\nB = {block}\n")
    with pytest.raises(UsageError, match="7200 real unknowns; the limit is 600"):
        solve_inprocess("dqsys", "--input", path)
