"""``dqverify solve``: minimal F^R-norm solutions of AX - YB = C (paper axyb, Algorithms 4.1, 4.3),
and solutions of AX = B, XC = D in every tier (paper dqsys, Theorem 3.2, Corollaries 3.3-3.5).

Two entry points, dispatched by :mod:`dqverify.cli.main`:

* :func:`add_parser` adds the ``solve`` subcommand to an argparse subparsers object;
* :func:`run` runs it and returns the exit code (0; 1 when an iterative solver did not reach its
  tolerance, with the JSON written all the same and ``"converged": false``), or raises
  :class:`dqverify.cli.errors.UsageError` with a one-line message for every bad input (exit code 2).

Output (versioned, ``"schema": "dqverify.solution/1"``)::

    {"schema", "problem", "form", "tier", "input", "sizes": {"m", "n", "p"},
     "consistent", "consistency_basis", "certificate", "X", "Y",
     "residual_FR", "residual_kind", "agreement", "converged", "numbers",
     ["iterations"] (structured), ["convergence"] (not converged: stop_reason, tolerance,
     final_relative_residual, basis)}

A matrix is a list of rows; an entry is a list of 8 strings in the component order of
:mod:`dqverify.conventions`, written as the ``numbers`` field says (:func:`_number_format`):
exact rationals (``"-37/100"``) in the exact tier; in float64 the shortest decimal that reads
back as the same double (at most 17 significant digits, Python's ``repr``); in mp and ball
decimals with the tier's own digits (mp ``--dps``, ball ``floor(prec log10 2)``); ``--digits N``
writes N significant digits in every tier.  The ball tier reports midpoints and, in ``X_radius``
/ ``Y_radius`` / ``residual_FR_radius``, the largest radius.

``converged`` (issue #15) is true for the direct solvers (dense, exact, ball) and, for the
iterative structured solver, says whether it reached its tolerance: the solver's own flag, or,
where the solver reports none, its final relative residual against its tolerance
(:func:`_convergence`).  ``iterations`` is present for the iterative solver.  A solve that did
not converge writes its JSON and exits 1 with one line on stderr; nothing is silent.

Shapes are checked while the input is read (issue #19): a problem JSON's shapes are pre-scanned
before its numbers are built (:func:`dqverify.numeric.notation.json_shapes`), text notation's
after each matrix is split, against the size limits below and :data:`MAX_INPUT_ENTRIES`.

The dqsys problems (``dqsys``, ``dqsys-eta``) run in every tier: exact by brute force over Q
(:func:`numeric.dqsys_solve.solve_dqsys`), float64 / mp / ball by
:func:`numeric.dqsys_solve.solve_dqsys_numerically` (the paper's route and the minimal-norm
least-squares route; structured by default), their exact or refined reference run within
``--reference-budget``.  Their output, same schema::

    {"schema", "problem", "equations", "eta", "tier", "input", "sizes", "consistent", "consistency_basis",
     "certificate", "solution_set_dimension", "X", "X_source", "formula", "formula_agrees",
     "paper_conditions", "paper_rank_conditions", "method", "agreement", "converged", "numbers",
     ["iterations", "convergence"] (structured), ["X_formula"],
     ["residual_FR_squared"] (exact), ["solution_set_dimension_basis", "formula_backward_error", "tolerance",
     "residual_FR", "residual_kind", "backward_error", "solver", "X_radius", "residual_FR_radius"] (others)}

``residual_FR_squared`` is present when the problem is inconsistent (X is then the minimal-norm
least-squares solution), ``X_formula`` when the paper's formula does not solve a consistent problem.

Every certificate of a non-exact tier (ball always, float64/mp with ``--certify``) is computed
from the *input as given* (exact rationals), by exact ranks of the system the solver solves, so it
certifies the problem the user wrote and not its rounding to binary.

The ``agreement`` field of a non-exact solve (issue #20) measures its digits against a reference
solution of the input as given, chosen by ``--reference`` (:func:`_agreement_field`): ``exact``
(the exact solver), ``refined`` (:func:`numeric.axyb_reference.refined_reference`: iterative
refinement with exact residuals, independent of the solve it checks) or ``none``; ``auto`` (the
default) takes exact when its predicted cost is below :data:`AUTO_EXACT_SECONDS`, else refined.
The reference runs in a forked child within ``--reference-budget`` seconds; past the budget the
field says it was skipped and why, and the exit code stays 0.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys
from fractions import Fraction
from pathlib import Path
from typing import Any

from dqverify.numeric.agreement import agreement_digits
from dqverify.numeric.axyb import axyb_certificate, solve_axyb, solve_axyb_hermitian
from dqverify.numeric.axyb_reference import (
    ReferenceUnavailable,
    exact_cost_estimate,
    exact_reference,
    refined_reference,
)
from dqverify.numeric.axyb_structured import solve_axyb_structured
from dqverify.numeric.dqsys_solve import solve_dqsys
from dqverify.numeric.notation import NotationError, check_range, format_dq_text, parse_problem_bytes
from dqverify.numeric.tiers import EXACT, tier_by_name, to_fraction
from dqverify.schemas import SOLUTION_SCHEMA

from .budget import run_within_budget
from .errors import UsageError
from .files import STDIN, check_output_file, read_input, refuse_overwrite, write_atomic

__all__ = ["add_parser", "run", "SOLUTION_SCHEMA", "UNKNOWN_LIMITS", "STRUCTURED_UNKNOWN_LIMITS"]

PROBLEMS = ("axyb", "axyb-hermitian", "dqsys", "dqsys-eta")
DQSYS_PROBLEMS = ("dqsys", "dqsys-eta")
TIERS = ("exact", "ball", "mp", "float64")
#: The cost tables below are this command's policy, keyed by its ``--tier`` choices (``args.tier``):
#: what the tiers compute is asked of the tier objects, how big a problem this command takes on
#: in each is measured here.
#: Refuse up front when the number of real unknowns 8n(p + m) exceeds the tier's limit.
UNKNOWN_LIMITS = {"exact": 2000, "ball": 2000, "mp": 1200, "float64": 20000}
#: The structured solver never forms [U V]: its limits are far larger (n = 256 square is 1,048,576).
STRUCTURED_UNKNOWN_LIMITS = {"mp": 20000, "float64": 4_200_000}
METHODS = ("auto", "structured", "dense", "refined")
#: ``--method refined`` (mp and ball tiers): mixed-precision refinement of float64 structured solves
#: (numeric/refine.py, issue #15); its size limit in real unknowns 8n(p + m) (n = 128 square: 262144).
REFINED_UNKNOWN_LIMITS = {"mp": 270_000, "ball": 270_000}
#: ``--method auto`` picks the structured solver from this many real unknowns 8n(p + m) on.
#: Measured on the 2-core reference machine (float64, medians of 5): dense 1.7 ms vs structured
#: 6.3 ms at n = 3 (144 unknowns), 15.6 ms vs 5.9 ms at n = 4 (256).  mp (50 digits): structured
#: wins from n = 1 (0.02 s vs 0.07 s; 0.8 s vs 34 s at n = 3).  Hermitian (unpreconditioned
#: LSQR): dense 0.48 s vs 0.65 s at n = 8, 4.9 s vs 3.9 s at n = 12, so from 8 * 12 * 24 on.
AUTO_STRUCTURED_FROM = {"axyb": {"float64": 256, "mp": 0}, "axyb-hermitian": {"float64": 2304, "mp": 0}}
#: float64 answers that keep fewer digits than this (against exact) carry a warning.
WARN_DIGITS = 6
#: --reference choices (issue #20); the default is auto.
REFERENCES = ("auto", "exact", "refined", "none")
#: --reference auto takes the exact reference when numeric.axyb_reference.exact_cost_estimate
#: predicts at most this (so the default never costs more than a fraction of a second).
AUTO_EXACT_SECONDS = 0.3
#: When the refinement declines (rank-deficient or ill-conditioned systems), auto falls back to the
#: exact reference only when it is predicted to take at most this long (and fits the budget).
AUTO_FALLBACK_SECONDS = 5.0
#: Default and largest --reference-budget (seconds); 0 turns the budget off.  An explicit
#: --reference exact at n = 8 on 17-digit inputs (about 20 s) fits the default.
DEFAULT_REFERENCE_BUDGET = 60.0
MAX_REFERENCE_BUDGET = 1e6
#: A reference that runs longer than this reports its progress on stderr.
PROGRESS_AFTER_SECONDS = 2.0
#: References this small run in the command's own process (a forked child costs more than they do):
#: exact ones predicted under this many seconds, refined ones of at most this many real unknowns.
IN_PROCESS_SECONDS = 0.05
IN_PROCESS_UNKNOWNS = 256
#: ... and says it is still running at least this often.
PROGRESS_EVERY_SECONDS = 5.0
#: References exist up to this many real unknowns (the dense exact and Gram systems).
REFERENCE_UNKNOWN_LIMIT = UNKNOWN_LIMITS["exact"]
#: --dps at most this: mp, ball and decimal output stay bounded (a solve at 1000 digits takes seconds).
MAX_DPS = 1000
#: --maxiter at most this.
MAX_ITERATIONS = 10_000_000
#: No input holds more DQ entries than this, all matrices together (checked while reading, before the
#: numbers are built): the largest square problem any tier takes (structured float64, n = 512: 4.2
#: million real unknowns) has 3 * 512**2 = 786,432.
MAX_INPUT_ENTRIES = 1_048_576
#: Exponents this long make exact parsing of one number take seconds to forever (10**10**7).
_HUGE_EXPONENT = re.compile(rb"(?<=\d)[eE][+-]?0*\d{7}")

_EPILOG = """\
problems:
  axyb            AX - YB = C, Algorithm 4.1: test (5) and the minimal F^R-norm solution (7)
                  (the least-squares minimal-norm solution when the system is inconsistent)
  axyb-hermitian  Hermitian X, Y with AX - YB = C, Algorithm 4.3 (square A, B, C of one size)
  dqsys           AX = B, XC = D (paper dqsys, Theorem 3.2), every tier: A m x n, B m x k,
                  C k x l, D n x l, X n x k.  With only A, B in the file: AX = B (Corollary 3.3);
                  with only C, D: XC = D (Corollary 3.4); "equations" says which were solved.
                  exact: decided by exact ranks of the real system in all 8nk unknowns (at most
                  600).  float64/mp: the paper's conditions and formula in the tier, with the
                  tolerance 1000 max(m, n, k, l) eps ("tolerance"), and the minimal-norm
                  least-squares solution (--method structured, the default: SVD coordinates +
                  LSQR, never the real system; mp refines with exact residuals; dense: the real
                  system's pseudoinverse).  Consistency is certified ("consistency_basis") only by
                  an exact reference (--reference exact, or auto when cheap; --certify); otherwise
                  it is a numerical judgement and says so.  ball: the exact solution enclosed.
                  X is the paper's formula with free parameters 0 when it solves a consistent
                  system ("formula_agrees"), else the minimal-norm least-squares solution
  dqsys-eta       eta-Hermitian X (X^{eta*} = X) with AX = B, Corollary 3.5; needs --eta i|j|k,
                  A and B square n x n with B eta-Hermitian; every tier (float64/mp: the
                  minimal-norm least-squares solution of system (3.26), symmetrized)

forms:
  corrected  V = -N psi(I (x) B^H) N with the conjugation signs (Theorem 3.5 corrected);
             Hermitian: the minimal F^R-norm Hermitian solution
  printed    the paper's printed N1, N2; Hermitian: formula (11), minimal Euclidean norm of (X^, Y^)

tiers: exact (rationals; certificate always), ball (arb, ceil(3.33 dps) + 10 bits; certificate
always), mp (mpmath at --dps digits), float64.

references (--reference; the "agreement" field of non-exact tiers, problems of at most 2000 real
unknowns): the digits of X and Y against a solution of the input as given (exact rationals).
  auto     (default) exact when its predicted cost is under 0.3 s (small or short-decimal
           problems), refined otherwise: never more than a fraction of a second beyond the solve
           (n = 8 with 17-digit inputs: about 0.15 s, general or Hermitian, on 2 cores)
  refined  iterative refinement of the Gram system with exact residuals over Q and float64
           Cholesky corrections, to 3 digits more than the tier carries; independent of the
           solve it checks.  Declines rank-deficient or very ill-conditioned systems (auto then
           falls back to exact when it is predicted under 5 s)
  exact    the exact solver: ~ g^3 b (g = 8mp, b = bits of the inputs' common denominator form);
           n = 8 with 17-digit inputs takes about 20 s
  none     no reference
  The reference runs within --reference-budget seconds (default 60); after that the field says
  it was skipped and why (exit code unchanged).  Past 2 s, progress goes to stderr.

input: a problem JSON (schema dqverify.problem/1) or text in the papers' notation, e.g.
  problem: axyb
  A = [ 0.83 - 0.37i + 0.16j - 0.39k, -0.64 - 0.64i + 0j - 0.43k ; ... ] + [ ... ] eps
  B = [ ... ] + [ ... ] eps
  C = [ ... ] + [ ... ] eps
  (dqsys: A, B, C, D, or only A, B, or only C, D; dqsys-eta: A, B; other names are ignored)

numbers in the output (the "numbers" field says which rule was applied):
  exact    exact rationals ("-37/100")
  float64  the shortest decimal that reads back as the same double: at most 17 significant
           digits, round-trip exact (float(text) is the computed value); never padded to --dps
  mp       --dps significant digits (the tier's precision)
  ball     the midpoints to the tier's digits, floor(prec log10 2); radii in X_radius, Y_radius
  --digits N writes N significant digits instead, in every tier (exact too: then rounded)

iterations: the structured solver runs LSQR to its tolerance ("solver": {"tolerance"} in the JSON)
  within --maxiter steps (default: the solver's own limit).  "converged" says whether it got
  there, "iterations" how many steps it took; a solve that stops short exits 1 (see below).

exit codes: 0 solved, 1 the iterative solver did not reach its tolerance (the JSON is written,
  with "converged": false, and one line on stderr says so), 2 usage or input error (one line
  on stderr; the input is refused while it is read when its shapes exceed the limits)

examples:
  dqverify solve axyb --input examples/axyb-ex4.2.txt
  dqverify solve axyb --input examples/axyb-ex4.2.txt --tier mp --dps 30 --output sol.json
  dqverify solve axyb-hermitian --input examples/axyb-ex4.4.txt --text
  dqverify solve axyb --input problem.json --tier float64 --certify --form printed
  dqverify solve axyb --input big.json --tier float64 --method structured --output sol.json
  dqverify solve axyb --input big.json --tier float64 --method structured --maxiter 200 --digits 8
  dqverify solve axyb --input big.json --tier mp --dps 50 --method refined --output sol50.json
  dqverify solve axyb --input big.json --tier ball --dps 40 --method refined --output enclosure.json
  dqverify solve axyb --input floats.json --tier float64 --reference exact --reference-budget 120
  dqverify solve dqsys --input examples/dqsys-ex4.1.txt
  dqverify solve dqsys-eta --eta j --input problem.json --text
"""


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``solve`` subcommand to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    solve = subparsers.add_parser(
        "solve",
        help="solve AX - YB = C (general or Hermitian) in a chosen tier, or AX = B, XC = D "
             "(general or eta-Hermitian) exactly, and write the solution JSON",
        description="Minimal F^R-norm solution of AX - YB = C over dual quaternions "
                    "(paper axyb, Algorithms 4.1 and 4.3), with an exact consistency certificate "
                    "and agreement against a reference solution (--reference); exact solutions of AX = B, XC = D "
                    "(paper dqsys, Theorem 3.2, Corollaries 3.3-3.5) with an exact rank certificate.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_EPILOG,
    )
    solve.add_argument("problem", choices=PROBLEMS,
                       help="axyb (general, Algorithm 4.1), axyb-hermitian (Algorithm 4.3), dqsys "
                            "(AX = B and/or XC = D, Theorem 3.2) or dqsys-eta (eta-Hermitian AX = B)")
    solve.add_argument("--input", metavar="FILE", type=Path, required=True,
                       help="problem JSON (schema dqverify.problem/1) or papers' notation ('-': standard "
                            "input; read once, at most 64 MiB and 1,048,576 entries; shapes over the limits are "
                            "refused before the numbers are read); "
                            "must define matrices A, B and C (axyb); A, B, C, D, or A, B, or C, D (dqsys)")
    solve.add_argument("--tier", choices=TIERS, default="exact",
                       help="tier of exactness (default exact)")
    solve.add_argument("--eta", choices=("i", "j", "k"),
                       help="dqsys-eta only (required there): solve for X with X^{eta*} = X")
    solve.add_argument("--dps", type=_dps, default=50, metavar="N",
                       help="decimal digits of precision: mp at N digits, ball at ceil(3.33 N) + 10 bits "
                            f"(default 50, at most {MAX_DPS}); float64 is unaffected")
    solve.add_argument("--digits", type=_digits_option, default=None, metavar="N",
                       help="significant digits of the numbers written (JSON and --text); default: as the tier "
                            "holds them: float64 the shortest round-trip decimal (at most 17 digits), mp --dps, "
                            "ball its precision's digits, exact the exact rationals")
    solve.add_argument("--maxiter", type=_maxiter, default=None, metavar="N",
                       help="--method structured: at most N LSQR iterations; --method refined: at most N refinement "
                            "steps (default: the solver's own). A "
                            "solve that stops short of its tolerance exits 1 and writes \"converged\": false")
    solve.add_argument("--form", choices=("corrected", "printed"), default=None,
                       help="axyb problems: corrected formulas (default) or the paper's printed ones")
    solve.add_argument("--output", metavar="FILE", type=Path,
                       help="write the solution JSON here (atomically) instead of stdout")
    solve.add_argument("--text", action="store_true",
                       help="also print X and Y in the papers' notation on stdout")
    solve.add_argument("--method", choices=METHODS, default="auto",
                       help="axyb problems in float64/mp: 'structured' never forms [U V] (quaternion SVD "
                            "coordinates + LSQR, O(n^3) per step, for large n); 'dense' is the paper's "
                            "pseudoinverse of [U V] (O(n^6)); 'auto' (default) picks structured from "
                            "8n(p+m) >= 256 real unknowns in float64 (2304 for axyb-hermitian) and always in mp. "
                            "'refined' (mp and ball tiers, issue #15) computes --dps correct digits from float64 "
                            "structured solves corrected by exact residuals, up to n = 128; in the ball tier it "
                            "also certifies an enclosure (square invertible A_st or B_st, or small Hermitian "
                            "problems) and refuses when it cannot. Otherwise exact and ball solve densely with flint")
    solve.add_argument("--certify", action="store_true",
                       help="float64/mp: also compute the exact rank certificate (exact and ball always do)")
    solve.add_argument("--reference", choices=REFERENCES, default="auto",
                       help="axyb problems in float64, mp and ball: what the 'agreement' digits are measured "
                            "against. 'auto' (default): exact when predicted under "
                            f"{AUTO_EXACT_SECONDS:g} s, else 'refined' (iterative refinement with exact "
                            "residuals: about 0.15 s at n = 8 on 17-digit inputs); 'exact' (the exact "
                            "solver: about 20 s there); 'none'")
    solve.add_argument("--reference-budget", type=_budget, default=DEFAULT_REFERENCE_BUDGET, metavar="SECONDS",
                       help=f"time budget of the reference (default {DEFAULT_REFERENCE_BUDGET:g} s; 0: none); "
                            "past it the agreement field says it was skipped, the exit code stays 0")
    return solve


def _budget(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--reference-budget needs a number of seconds, not {text[:40]!r}") from None
    if not (0 <= value <= MAX_REFERENCE_BUDGET):
        raise argparse.ArgumentTypeError(f"--reference-budget must lie in 0 .. {MAX_REFERENCE_BUDGET:g} seconds; "
                                         f"got {text[:40]}")
    return value


def _digits_option(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--digits needs a whole number of digits, not {text[:40]!r}") from None
    if not (1 <= value <= MAX_DPS):
        raise argparse.ArgumentTypeError(f"--digits must lie in 1 .. {MAX_DPS}; got {value}")
    return value


def _maxiter(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--maxiter needs a whole number of iterations, not {text[:40]!r}") from None
    if not (1 <= value <= MAX_ITERATIONS):
        raise argparse.ArgumentTypeError(f"--maxiter must lie in 1 .. {MAX_ITERATIONS}; got {value}")
    return value


def _dps(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--dps needs a whole number of digits, not {text[:40]!r}") from None
    if value > MAX_DPS:
        raise argparse.ArgumentTypeError(f"--dps {value} is more than the {MAX_DPS} digits allowed")
    return value


# --- input ---------------------------------------------------------------------------------------

def _emit(document: dict, args) -> None:
    """The solution JSON to ``--output`` (atomically) or to stdout."""

    text = json.dumps(document, indent=1) + "\n"
    if args.output is None:
        sys.stdout.write(text)
        return
    try:
        write_atomic(args.output, text)
    except OSError as error:
        raise UsageError(f"cannot write {args.output}: {error.strerror or error}") from None


def _one_line(message: str) -> str:
    return " ".join(str(message).split())


def _read_matrices(path: Path, problem: str, check_shapes=None) -> dict:
    """Read every matrix of the input file exactly and check the declared problem.

    The input is read once (at most :data:`dqverify.cli.files.MAX_INPUT_BYTES`); ``check_shapes``
    (``{name: (rows, columns)}`` -> None, raising :class:`UsageError`) sees the shapes before the
    numbers are built, and :data:`MAX_INPUT_ENTRIES` caps the entries of all matrices together."""

    raw = read_input(path, "input")             # once: FIFOs and standard input work
    if str(path) == STDIN:
        path = Path("(standard input)")
    if _HUGE_EXPONENT.search(raw):                     # on the bytes: the digits are ASCII
        raise UsageError(f"{path}: a number has an exponent of 7 or more digits; write it out or scale the problem")

    def shapes_within_limits(shapes: dict) -> None:
        entries = sum(rows * columns for rows, columns in shapes.values())
        if entries > MAX_INPUT_ENTRIES:
            listed = ", ".join(f"{name} {r}x{c}" for name, (r, c) in list(shapes.items())[:6])
            raise UsageError(f"{path}: the matrices hold {entries} entries ({listed}); at most {MAX_INPUT_ENTRIES} "
                             f"are read (checked before the numbers were read)")
        if check_shapes is not None:
            check_shapes(shapes)

    try:
        declared, matrices = parse_problem_bytes(raw, str(path), EXACT, check_shapes=shapes_within_limits)
    except UsageError:
        raise
    # NotationError is the documented failure; the others are parser gaps (e.g. "1/0", "1e-5/3",
    # deeply nested JSON) that must still end as one line, not a traceback.
    except (NotationError, ValueError, ZeroDivisionError, RecursionError) as error:
        if isinstance(error, NotationError):
            reason = _one_line(error)
        elif isinstance(error, ZeroDivisionError):
            reason = "a number has a zero denominator"
        elif isinstance(error, RecursionError):
            reason = "the JSON is nested too deeply"
        else:
            reason = f"cannot read a number: {_one_line(error)}"
        raise UsageError(f"{path}: {reason}" if str(path) not in reason else reason) from None
    if declared is not None and declared != problem:
        raise UsageError(f"{path} declares problem {declared!r} but the command asks for {problem!r}; "
                         f"run `dqverify solve {declared} ...` or fix the file")
    return matrices


def _read_input(path: Path, problem: str, check_sizes=None):
    """Read A, B, C exactly; check names, problem and sizes.  Returns (A, B, C).

    ``check_sizes(m, n, p, exact)`` refuses a problem over the limits while it is read: with
    ``exact`` False, from the shapes known so far (missing sizes count as 1, a lower bound)."""

    def check_shapes(shapes: dict) -> None:
        if check_sizes is None:
            return
        A, B, C = shapes.get("A"), shapes.get("B"), shapes.get("C")
        if A and B and C:
            (m, n), (n2, p), (mc, pc) = A, B, C
            if n == n2 and (m, p) == (mc, pc):
                check_sizes(m, n, p, True)
            return                                  # sizes that do not conform are reported below
        m = (A or C or (1, 1))[0]
        n = (A[1] if A else B[0]) if (A or B) else 1
        p = (B or C or (1, 1))[1]
        check_sizes(m, n, p, False)

    matrices = _read_matrices(path, problem, check_shapes)
    missing = [name for name in "ABC" if name not in matrices]
    if missing:
        found = ", ".join(sorted(matrices)) or "none"
        raise UsageError(f"{path}: missing matrix {' and '.join(missing)} (AX - YB = C needs A, B and C); "
                         f"found {found}")
    A, B, C = matrices["A"], matrices["B"], matrices["C"]
    (m, n), (n2, p), (mc, pc) = A.shape, B.shape, C.shape
    described = f"A is {m}x{n}, B is {n2}x{p}, C is {mc}x{pc}"
    if n != n2 or (mc, pc) != (m, p):
        raise UsageError(f"{path}: sizes do not conform: {described}; AX - YB = C needs A m x n, B n x p, C m x p")
    if problem == "axyb-hermitian" and not (m == n == p):
        raise UsageError(f"{path}: the Hermitian problem needs square A, B, C of one size; {described}")
    return A, B, C


def _tier(name: str, dps: int):

    if dps < 1:
        raise UsageError(f"--dps must be a positive number of digits; got {dps}")
    if name == "mp" and dps < 5:
        raise UsageError(f"--dps {dps} is too small for the mp tier (at least 5)")
    prec = math.ceil(dps * 3.33) + 10
    if name == "ball" and prec < 30:
        raise UsageError(f"--dps {dps} is too small for the ball tier (at least 6, i.e. 30 bits)")
    return tier_by_name(name, dps=dps, prec=prec)


# --- numbers ---------------------------------------------------------------------------------------

class _Decimals:
    """Exact value of a tier's number, rounded to ``digits`` significant decimal digits."""

    def __init__(self, digits: int):
        import mpmath

        self.digits = digits
        self.ctx = mpmath.MPContext()
        self.ctx.dps = digits + 10

    def __call__(self, value: Fraction) -> str:
        if value == 0:
            return "0"
        return self.ctx.nstr(self.ctx.mpf(value.numerator) / value.denominator, self.digits,
                             min_fixed=-4, max_fixed=self.digits + 1)


def _shortest_double(value: Fraction) -> str:
    """The shortest decimal that reads back as the same double (Python's ``repr``: at most 17
    significant digits); ``value`` is the exact rational of a float64 number."""
    number = float(value)
    return "0" if number == 0 else repr(number)


def _number_format(tier, digits: int | None) -> tuple[Any, dict]:
    """How the numbers of a solution are written: (writer of an exact rational, the ``numbers`` field).

    The tier decides (issue #15, honest output digits): exact rationals in an exact tier; the
    shortest round-trip decimal of a native double (17 significant digits at most, so
    ``float(text)`` is the computed value); the tier's own digits otherwise (mp: ``--dps``, ball:
    ``floor(prec log10 2)``).  ``digits`` (``--digits``) overrides, in every tier."""
    if digits is not None:
        rule = f"--digits {digits}: {digits} significant digits of each value" + \
               (" (rounded from the exact rationals)" if tier.is_exact else "")
        return _Decimals(digits), {"format": "decimal", "significant_digits": digits, "round_trip": False,
                                   "rule": rule}
    if tier.is_exact:
        return str, {"format": "exact rational", "significant_digits": None, "round_trip": True,
                     "rule": "exact rationals p/q (the exact tier)"}
    if tier.native:
        return _shortest_double, {"format": "decimal", "significant_digits": 17, "round_trip": True,
                                  "rule": "the shortest decimal that reads back as the same double (at most 17 "
                                          "significant digits)"}
    shown = int(tier.digits)
    what = "the midpoints, " if tier.encloses else ""
    return _Decimals(shown), {"format": "decimal", "significant_digits": shown, "round_trip": False,
                              "rule": f"{what}{shown} significant digits, the digits {tier.describe()} carries"}


def _backward_error(residual: Any, A, B, C, X, Y) -> float | None:
    """``||AX - YB - C|| / (||C|| + ||A|| ||X|| + ||Y|| ||B||)`` in the F^R-norm, as a float: the
    normwise backward error of the answer, the quantity LSQR's stopping test S1 bounds (None when
    it cannot be formed)."""
    def norm(M) -> float:
        return math.sqrt(float(to_fraction(M.norm_squared())))

    try:
        with X.tier.context():
            scale = norm(C) + norm(A) * norm(X) + norm(Y) * norm(B)
        value = abs(float(to_fraction(residual)))
    except (ArithmeticError, ValueError, TypeError, AttributeError):
        return None
    return value / scale if scale else value


def _convergence(solution, details: dict, relative_residual) -> dict:
    """Whether an iterative solve reached its tolerance (issue #15: no silent non-convergence).

    The solver's own flag when it gives one (an attribute ``converged`` of the solution, or the
    ``converged`` of its details); otherwise computed here: the final relative residual (of the
    residual or normal-equation history, or the answer's normwise backward error) against the
    solver's tolerance.
    When neither is known, convergence is not established and counts as not converged.
    ``relative_residual()`` gives the answer's backward error (called only without a flag)."""
    flag = getattr(solution, "converged", None)
    if flag is None:
        flag = details.get("converged")
    iterations = getattr(solution, "iterations", None)
    if iterations is None:
        iterations = details.get("iterations")
    tolerance = details.get("tolerance")
    finals = [history[-1] for history in (details.get("history"), details.get("normal_history"))
              if isinstance(history, list) and history and isinstance(history[-1], (int, float))]
    if flag is None:
        relative = relative_residual()
        if relative is not None:
            finals.append(relative)
    final = min(finals) if finals else None
    if flag is not None:
        converged, basis = bool(flag), "the solver's own stopping test"
    elif tolerance is not None and final is not None:
        converged = final <= float(tolerance)
        basis = "computed here: the final relative residual against the solver's tolerance (the solver gives no flag)"
    else:
        converged, basis = False, "not established: the solver reports neither a flag nor a residual and a tolerance"
    return {"converged": converged, "iterations": iterations, "stop_reason": details.get("stop_reason"),
            "tolerance": tolerance, "final_relative_residual": final, "basis": basis,
            "refined": bool(details.get("refined"))}


def _convergence_fields(method: str, state: dict | None) -> dict:
    """The ``converged`` (and ``iterations``) fields of the solution JSON."""
    if method not in ("structured", "refined") or state is None:
        return {"converged": True}
    out: dict[str, Any] = {"converged": bool(state["converged"])}
    if state["iterations"] is not None:
        out["iterations"] = int(state["iterations"])
    if not state["converged"]:
        out["convergence"] = {key: state[key] for key in ("stop_reason", "tolerance", "final_relative_residual",
                                                          "basis") if state[key] is not None}
    return out


def _not_converged(label: str, state: dict, shown: str, args) -> int:
    """The one line and exit code 1 of a solve whose iterative solver stopped short of its tolerance
    (its JSON has been written, with ``"converged": false``)."""
    steps = f"after {state['iterations']} iterations" if state["iterations"] is not None else ""
    why = f" ({state['stop_reason']})" if state["stop_reason"] else ""
    final = state["final_relative_residual"]
    against = (f"; relative residual {final:.3g} against the tolerance {float(state['tolerance']):.3g}"
               if final is not None and state["tolerance"] is not None else "")
    where = f"written to {args.output}" if args.output is not None else "written to stdout"
    solver, remedy = (("the refinement", "raise --dps or use --tier exact") if state.get("refined") else
                      ("the structured solver", "raise --maxiter or use --method dense"))
    print(f"{label}: NOT converged: {solver} stopped {steps}{why}{against}; {shown}; the answer is "
          f"not to be trusted (JSON {where} with \"converged\": false); {remedy}",
          file=sys.stderr)
    return 1


def _ball_residual(A, B, C, X, Y):
    """An enclosure of ``||AX - YB - C||_{F^R}`` that stays finite when the residual ball contains 0."""
    return (A @ X - Y @ B - C).norm_FR()          # the ball tier roots the nonnegative part


# --- solving -------------------------------------------------------------------------------------

class _Refined:
    """A :class:`numeric.refine.RefinedAXYB` seen as a solution of this command: X, Y in the tier
    (the ball tier: the certified enclosure), the residual, consistency and convergence."""

    def __init__(self, result, tier, C):
        self.result = result
        if tier.encloses:
            if result.enclosure is None:
                raise UsageError(f"the ball tier found no certified enclosure of the refined solution: "
                                 f"{result.enclosure_reason}; use --tier mp (not certified) or --tier exact")
            self.X, self.Y = result.enclosure.X, result.enclosure.Y
        else:
            self.X, self.Y = result.X, result.Y
        self.residual = result.residual
        scale = max(1.0, math.sqrt(float(to_fraction(C.norm_squared()))))
        cut = 10.0 ** -(result.digits // 2)
        self.consistent = result.residual <= cut * scale
        self.consistency_basis = (f"numerical judgement: the exact residual of the refined answer, {result.residual:.3g}, "
                                  f"is {'at most' if self.consistent else 'above'} 1e-{result.digits // 2} x max(1, ||C||)")
        self.certificate = None
        self.converged = result.converged
        self.iterations = result.iterations
        self.details = {"converged": result.converged, "iterations": result.iterations, "stop_reason": result.reason,
                        "tolerance": 10.0 ** -result.digits, "history": list(result.history), "refined": True}
        self.record = {"method": result.method, "digits": result.digits,
                       "digits_estimate": (result.digits_estimate if math.isfinite(result.digits_estimate)
                                           else float(result.digits)),
                       "steps": result.iterations, "inner_iterations": list(result.inner_iterations),
                       "relative_gradient": result.gradient, "reason": result.reason,
                       "seconds": round(result.seconds, 3)}
        if tier.encloses:
            self.record["enclosure"] = {"radius": result.enclosure.radius, "method": result.enclosure.method}


def _solve_refined(problem: str, A, B, C, tier, dps: int, max_steps: int | None = None) -> _Refined:
    """``--method refined``: numeric.refine.refine_axyb to ``dps`` digits (issue #15), at most
    ``max_steps`` refinement steps (``--maxiter``); the ball tier also asks for the certified enclosure."""
    from dqverify.numeric.refine import refine_axyb

    try:
        result = refine_axyb(A, B, C, hermitian=problem == "axyb-hermitian", digits=dps, enclose=tier.encloses,
                             max_steps=max_steps)
    except ValueError as error:
        raise UsageError(_one_line(error)) from None
    return _Refined(result, tier, C)


def _solve(problem: str, A, B, C, form: str, method: str = "dense", maxiter: int | None = None):

    solver = solve_axyb if problem == "axyb" else solve_axyb_hermitian
    try:
        if method == "structured":
            return solve_axyb_structured(A, B, C, hermitian=problem == "axyb-hermitian", maxiter=maxiter)
        return solver(A, B, C, form=form)
    except ValueError as error:
        raise UsageError(_one_line(error)) from None
    except ZeroDivisionError:
        if A.tier.encloses:
            raise UsageError(f"the ball tier could not certify an inverse at {A.tier.describe()}; "
                             f"raise --dps or use --tier exact") from None
        raise
    except ArithmeticError as error:    # e.g. a basis completion that fails at extreme magnitudes
        raise UsageError(f"the {A.tier.describe()} solver failed ({_one_line(error)}); the entries may span "
                         f"too many orders of magnitude: scale the problem, or use --method dense or "
                         f"--tier exact") from None


def _digits(candidate, reference) -> float:
    """:func:`agreement_digits`, also when the relative error is beyond the float range."""
    try:
        return agreement_digits(candidate, reference)
    except (OverflowError, ValueError):
        a = [to_fraction(v) for v in candidate.data.flat]
        b = [to_fraction(v) for v in reference.data.flat]
        error = max((abs(x - y) for x, y in zip(a, b)), default=Fraction(0))
        scale = max((abs(y) for y in b), default=Fraction(0))
        relative = error / scale if scale else error
        if relative == 0:
            return min(candidate.tier.digits, reference.tier.digits)        # as agreement_digits caps it
        log10 = math.log10(relative.numerator) - math.log10(relative.denominator)
        return max(0.0, -log10)


def _g(value: Fraction) -> str:
    """``value`` to 3 significant digits, also beyond the float range."""
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if number != 0 and math.isfinite(number) and abs(number) >= 1e-300:
        return f"{number:.3g}"
    if value == 0:
        return "0"
    return _Decimals(3)(value)


def _agreement(solution, reference, tier) -> dict:
    """The agreement field of ``solution`` against a :class:`numeric.axyb_reference.Reference`."""
    digits_x = min(_digits(solution.X, reference.X), reference.digits)
    digits_y = min(_digits(solution.Y, reference.Y), reference.digits)
    out: dict[str, Any] = {"reference": reference.kind, "digits_X": round(digits_x, 2), "digits_Y": round(digits_y, 2)}
    against = "the exact solution" if reference.kind == "exact" else "the refined reference"
    if reference.kind == "refined":
        out["reference_digits"] = round(reference.digits, 1)
        out["reference_method"] = reference.method
        if max(digits_x, digits_y) >= reference.digits:
            out["note"] = (f"the reference is known to {reference.digits:.1f} digits; the agreement is at least "
                           f"that where it reaches it")
    low = min(digits_x, digits_y)
    if tier.native and low < WARN_DIGITS:         # hardware precision: only another tier does better
        out["warning"] = (f"float64 keeps only {low:.1f} digits against {against} "
                          f"(fewer than {WARN_DIGITS}); use --tier exact, ball or mp")
    elif not tier.native and low < WARN_DIGITS:
        out["warning"] = (f"{tier.describe()} keeps only {low:.1f} digits against {against} "
                          f"(fewer than {WARN_DIGITS}); raise --dps or use --tier exact")
    return out


def _agreement_field(args: argparse.Namespace, tier, A, B, C, solution, unknowns: int) -> dict:
    """The ``agreement`` field of a non-exact solve: ``--reference`` chosen, run within the budget."""
    mode = getattr(args, "reference", "auto") or "auto"
    if mode == "none":
        return {"reference": None, "note": "no reference computed (--reference none)"}
    if unknowns > REFERENCE_UNKNOWN_LIMIT:
        return {"reference": None, "note": f"no reference: {unknowns} real unknowns > {REFERENCE_UNKNOWN_LIMIT} "
                                           f"(the limit of the exact and refined references)"}
    hermitian = args.problem == "axyb-hermitian"
    budget = getattr(args, "reference_budget", DEFAULT_REFERENCE_BUDGET)
    estimate = exact_cost_estimate(A, B, hermitian=hermitian)
    kind = mode if mode != "auto" else ("exact" if estimate <= AUTO_EXACT_SECONDS else "refined")
    wanted = min(tier.digits + 3, 3 * MAX_DPS)
    exact_words = f"the exact reference (predicted {estimate:.2g} s)"

    def compute(progress) -> dict:
        fallback = None
        if kind == "refined":
            try:
                reference = refined_reference(A, B, C, hermitian=hermitian, form=args.form, digits=wanted,
                                              progress=progress)
            except ReferenceUnavailable as why:
                if mode != "auto" or estimate > AUTO_FALLBACK_SECONDS or (budget and estimate > budget):
                    return {"reference": None, "requested": "refined",
                            "skipped": f"the refined reference declined: {why}; --reference exact computes "
                                       f"{exact_words}" + (f", raise --reference-budget ({budget:g} s) for it"
                                                           if budget and estimate > budget else "")}
                fallback = f"the refined reference declined ({why}); the exact reference was used"
                progress(f"refinement declined; computing {exact_words}")
                reference = exact_reference(A, B, C, hermitian=hermitian, form=args.form)
        else:
            progress(f"computing {exact_words}")
            reference = exact_reference(A, B, C, hermitian=hermitian, form=args.form)
        out = _agreement(solution, reference, tier)
        if fallback:
            out["note"] = fallback
        return out

    label = "exact" if kind == "exact" else "refined"
    tiny = estimate <= IN_PROCESS_SECONDS if kind == "exact" else unknowns <= IN_PROCESS_UNKNOWNS
    status, value = _within_budget(compute, 0 if tiny else budget, label)      # no child for a tiny reference
    if status == "ok":
        return value
    requested = {"reference": None, "requested": label}
    if status == "timeout":
        more = f" (predicted {estimate:.2g} s)" if label == "exact" else ""
        last = f"; it was at: {value}" if label == "refined" and value and value != "running" else ""
        return {**requested, "skipped": f"the {label} reference did not finish within the {budget:g} s budget"
                                        f"{more}{last}; raise --reference-budget, or --reference none to skip it"}
    return {**requested, "skipped": f"the {label} reference failed: {value}"}


def _within_budget(compute, budget: float, label: str) -> tuple[str, Any]:
    """``compute(progress)`` within ``budget`` seconds (0: no budget, in this process), by
    :func:`dqverify.cli.budget.run_within_budget`.  Returns ``("ok", value)``, ``("timeout", last
    progress message)`` or ``("error", message)``.

    Progress messages are relayed to stderr once the reference has run for
    :data:`PROGRESS_AFTER_SECONDS`, and a line every :data:`PROGRESS_EVERY_SECONDS` says it is
    still running.
    """
    def line(text: str, elapsed: float) -> str:
        return (f"dqverify solve: {label} reference: {text} [{elapsed:.0f} s"
                + (f" of the {budget:g} s budget" if budget else "") + "; --reference none skips it]")

    return run_within_budget(compute, budget, name=f"dqverify {label} reference", line=line,
                             progress_after=PROGRESS_AFTER_SECONDS, progress_every=PROGRESS_EVERY_SECONDS,
                             single_thread_blas=True)


def run(args: argparse.Namespace) -> int:
    """Run ``dqverify solve`` with parsed ``args``; 0 on success, :class:`UsageError` on bad input."""

    if args.problem in DQSYS_PROBLEMS:
        return _run_dqsys(args)
    if getattr(args, "eta", None) is not None:
        raise UsageError(f"--eta is only for problem dqsys-eta; {args.problem} does not take it")
    if getattr(args, "form", None) is None:
        args.form = "corrected"
    tier = _tier(args.tier, args.dps)
    _check_output(args.output, args.input)

    def check_sizes(m: int, n: int, p: int, exact: bool) -> None:
        unknowns = 8 * n * (p + m)
        method = _method(args, tier, unknowns) if exact else _largest_method(args, tier)
        limit = {"structured": STRUCTURED_UNKNOWN_LIMITS, "refined": REFINED_UNKNOWN_LIMITS}.get(
            method, UNKNOWN_LIMITS)[args.tier]
        if unknowns > limit:
            hint = ""
            if method == "dense" and tier.floating:
                hint = ("; --form printed needs the dense solver, so this size cannot be run as printed"
                        if args.form == "printed" else "; --method structured goes further")
            sizes = (f"A is {m}x{n}, B is {n}x{p}, so 8n(p+m) = {unknowns}" if exact else
                     f"the matrices read so far make 8n(p+m) at least {unknowns}")
            raise UsageError(f"problem too large for the {method} solver in the {args.tier} tier: {sizes} real "
                             f"unknowns; the limit is {limit}{hint}")

    A, B, C = _read_input(args.input, args.problem, check_sizes)
    try:
        check_range({"A": A, "B": B, "C": C}, tier)
    except NotationError as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None
    (m, n), (_, p) = A.shape, B.shape
    unknowns = 8 * n * (p + m)
    check_sizes(m, n, p, True)
    method = _method(args, tier, unknowns)
    if getattr(args, "maxiter", None) is not None and method not in ("structured", "refined"):
        raise UsageError(f"--maxiter limits the iterative solvers (--method structured or refined); this solve uses the "
                         f"{method} solver, which is direct")
    exact_possible = unknowns <= UNKNOWN_LIMITS["exact"]
    if args.certify and not exact_possible:
        raise UsageError(f"--certify needs exact ranks, limited to {UNKNOWN_LIMITS['exact']} real unknowns; "
                         f"this problem has {unknowns}")

    if tier.is_exact:
        solution = _solve(args.problem, A, B, C, args.form)
    elif method == "refined":
        solution = _solve_refined(args.problem, A, B, C, tier, args.dps, getattr(args, "maxiter", None))
        tier = solution.X.tier          # ball: the enclosure's own precision
    else:
        solution = _solve(args.problem, A.to_tier(tier), B.to_tier(tier), C.to_tier(tier), args.form, method,
                          getattr(args, "maxiter", None))

    consistent, basis, certificate = solution.consistent, solution.consistency_basis, solution.certificate
    if not tier.is_exact and (args.certify or (tier.certified and exact_possible)):
        certificate = axyb_certificate(A, B, C, hermitian=args.problem == "axyb-hermitian", form=args.form)
        consistent = certificate["consistent"]
        basis = "exact ranks over Q of the input as given (exact rank certificate)"
        if solution.consistent != consistent:
            basis += f"; the {tier.describe()} test says {'consistent' if solution.consistent else 'inconsistent'}"

    number, numbers = _number_format(tier, getattr(args, "digits", None))
    iterative = method in ("structured", "refined")
    state_of_solver = (_convergence(solution, getattr(solution, "details", None) or {},
                                    lambda: _backward_error(solution.residual, A, B, C, solution.X, solution.Y))
                       if iterative else None)
    document: dict[str, Any] = {
        "schema": SOLUTION_SCHEMA,
        "problem": args.problem,
        "form": args.form,
        "tier": tier.describe(),
        "input": str(args.input),
        "sizes": {"m": m, "n": n, "p": p},
        "consistent": bool(consistent),
        "consistency_basis": basis,
        "certificate": certificate,
        "method": method,
        "X": solution.X.to_rows(number),
        "Y": solution.Y.to_rows(number),
    }
    if tier.encloses:
        residual = _ball_residual(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier), solution.X, solution.Y)
        document["X_radius"] = tier.max_radius(solution.X.data)
        document["Y_radius"] = tier.max_radius(solution.Y.data)
    else:
        residual = solution.residual
    document["residual_FR"] = number(to_fraction(residual))
    if tier.encloses:
        document["residual_FR_radius"] = float(residual.rad())
    document["residual_kind"] = "squared (exact tier)" if tier.is_exact else "norm"
    document.update(_convergence_fields(method, state_of_solver))
    document["numbers"] = numbers
    if method == "refined":
        document["refinement"] = solution.record
    if method == "structured":
        details = getattr(solution, "details", None) or {}
        document["solver"] = {key: details[key] for key in
                              ("strategy", "iterations", "converged", "stop_reason", "tolerance", "history")
                              if key in details}
    if tier.is_exact:
        document["agreement"] = {"reference": None, "note": "the exact tier is the reference"}
    else:
        document["agreement"] = _agreement_field(args, tier, A, B, C, solution, unknowns)

    _emit(document, args)
    if args.text:
        sys.stdout.write(f"X = {format_dq_text(solution.X, number_format=number)}\n"
                         f"Y = {format_dq_text(solution.Y, number_format=number)}\n")

    value = to_fraction(residual)
    if tier.is_exact:
        shown = "||AX - YB - C||^2 = " + ("0" if value == 0 else f"{_g(value)} (exact rational in the JSON)")
    elif tier.encloses:
        shown = f"||AX - YB - C|| <= {_g(to_fraction(residual.upper()))}"
    else:
        shown = f"||AX - YB - C|| = {_g(value)}"
    state = "consistent" if consistent else "inconsistent (least-squares solution)"
    agreement = document["agreement"]
    if agreement.get("reference") in ("exact", "refined"):
        against = "exact" if agreement["reference"] == "exact" else "the refined reference"
        agree = f"; agrees with {against} to {min(agreement['digits_X'], agreement['digits_Y']):.1f} digits"
    elif agreement.get("skipped"):
        agree = f"; reference skipped: {agreement['skipped']}"
    else:
        agree = ""
    where = f"; written to {args.output}" if args.output is not None else ""
    label = f"dqverify solve {args.problem} ({args.form}, {tier.describe()})"
    if iterative and not state_of_solver["converged"]:
        return _not_converged(label, state_of_solver, shown, args)
    if method == "structured":
        where = f"; structured, {state_of_solver['iterations']} LSQR iterations" + where
    if method == "refined":
        where = (f"; refined in {state_of_solver['iterations']} steps to about "
                 f"{min(solution.record['digits_estimate'], args.dps):.0f} digits" + where)
    print(f"{label}: {state} [{basis}]; {shown}{agree}{where}", file=sys.stderr)
    return 0


def _largest_method(args: argparse.Namespace, tier) -> str:
    """The solver with the largest size limit that ``--method`` and ``--form`` allow in ``tier``."""
    method = getattr(args, "method", "auto") or "auto"
    if method == "refined" and not tier.is_exact and not tier.native:
        return "refined"
    if method == "dense" or not tier.floating or args.form == "printed":
        return "dense"
    return "structured"


def _method(args: argparse.Namespace, tier, unknowns: int) -> str:
    """The solver ``--method`` asks for, resolved (auto) and checked against tier and form."""
    method = getattr(args, "method", "auto") or "auto"
    iterative = tier.floating
    if method == "refined":
        if tier.is_exact or tier.native:
            raise UsageError(f"--method refined computes --dps digits from float64 solves, in the mp tier (or the "
                             f"ball tier, certified); the {args.tier} tier "
                             + ("is exact already: drop --method" if tier.is_exact else "is float64 itself: use --tier mp"))
        if args.form == "printed":
            raise UsageError("--form printed evaluates the paper's dense formula; it needs --method dense")
        return method
    if method == "structured":
        if not iterative:
            raise UsageError(f"--method structured is iterative (float64 or mp); the {args.tier} tier solves "
                             f"exactly with flint: drop --method or use --tier float64/mp")
        if args.form == "printed":
            raise UsageError("--form printed evaluates the paper's dense formula; it needs --method dense")
        return method
    if method == "dense" or not iterative or args.form == "printed":
        return "dense"
    return "structured" if unknowns >= AUTO_STRUCTURED_FROM[args.problem][args.tier] else "dense"


# --- dqsys: AX = B, XC = D (paper dqsys) -------------------------------------------------------

def _check_output(output: Path | None, source: Path | None = None) -> None:
    """Before reading or solving: ``--output`` can be written and is not the input."""
    refuse_overwrite([("--output", output)], [("--input", source)])
    check_output_file(output)


def _read_dqsys_input(path: Path, problem: str, check_sizes=None):
    """(A, B, C, D) for the equations the file defines; None where a pair is absent.

    ``check_sizes(n, k, exact)`` refuses an X of n x k over the limits while the input is read
    (from the shapes known so far; a missing size counts as 1)."""

    def check_shapes(shapes: dict) -> None:
        if check_sizes is None:
            return
        A, B, C, D = (shapes.get(name) for name in "ABCD")
        n = A[1] if A else (D[0] if D else 1)
        k = B[1] if B else (C[0] if C else 1)
        check_sizes(n, k, False)

    matrices = _read_matrices(path, problem, check_shapes)
    present = {name: matrices.get(name) for name in "ABCD"}
    found = ", ".join(sorted(matrices)) or "none"
    for have, lack, equation in (("A", "B", "AX = B"), ("B", "A", "AX = B"), ("C", "D", "XC = D"),
                                 ("D", "C", "XC = D")):
        if present[have] is not None and present[lack] is None:
            raise UsageError(f"{path}: missing matrix {lack} ({equation} needs {equation[0]} and "
                             f"{equation[-1]}; {have} is given); found {found}")
    if problem == "dqsys-eta":
        if present["A"] is None:
            raise UsageError(f"{path}: missing matrices A and B (dqsys-eta solves AX = B); found {found}")
        if present["C"] is not None:
            raise UsageError(f"{path}: dqsys-eta solves AX = B alone, but the file also defines C and D; "
                             f"remove them or run `dqverify solve dqsys`")
    elif present["A"] is None and present["C"] is None:
        raise UsageError(f"{path}: no equation to solve: dqsys needs A and B (AX = B), C and D (XC = D), "
                         f"or all four; found {found}")
    return present["A"], present["B"], present["C"], present["D"]


#: dqsys in the non-exact tiers (issue #21).  Real unknowns 8nk that each solver takes on; the exact
#: and ball tiers stop at numeric.dqsys_solve.MAX_UNKNOWNS (600), the brute force over Q.
DQSYS_DENSE_LIMITS = {"float64": 2000, "mp": 72}
DQSYS_STRUCTURED_LIMITS = {"float64": 4_200_000, "mp": 20000}
#: The paper's route (some 50 quaternion Moore-Penrose inverses and the ranks of (3.4)-(3.7)) is
#: evaluated in float64 up to this many unknowns (n = 64: about 2 s), in mp up to this many (mpmath
#: SVDs: n = k = 3 takes about 2 s); beyond, only the minimal-norm least-squares route runs.
DQSYS_PAPER_ROUTE_LIMITS = {"float64": 32768, "mp": 72}
#: The refined reference (mp refinement with exact residuals) up to this many unknowns.
DQSYS_REFINED_LIMIT = 20000


def _dqsys_method(args: argparse.Namespace, tier) -> str:
    method = getattr(args, "method", "auto") or "auto"
    if not tier.floating:
        if method != "auto":
            raise UsageError(f"--method is only for the axyb problems and for {args.problem} in the float64 and mp "
                             f"tiers; the {args.tier} tier solves the real system exactly with flint: drop --method "
                             f"or use --tier float64/mp")
        return "dense"
    return "structured" if method == "auto" else method


def _dqsys_agreement(args: argparse.Namespace, solution, unknowns: int):
    """(solution, agreement field): ``--reference`` run within ``--reference-budget``; an exact reference
    certifies consistency (:func:`numeric.dqsys_solve.with_verdict`), a refined one does not."""
    from dqverify.numeric.dqsys_solve import (MAX_UNKNOWNS, exact_cost_estimate, exact_verdict, refined_verdict,
                                              with_verdict)

    tier = solution.tier
    if solution.verdict is not None:                       # ball: the exact solve is the answer
        return solution, _dqsys_exact_agreement(solution, None)
    mode = "exact" if args.certify else (getattr(args, "reference", "auto") or "auto")
    if mode == "none":
        return solution, {"reference": None, "note": "no reference computed (--reference none)"}
    inputs = solution.inputs
    estimate = exact_cost_estimate(*inputs, eta=solution.eta) if unknowns <= MAX_UNKNOWNS else math.inf
    if mode == "auto":
        mode = "exact" if unknowns <= MAX_UNKNOWNS and estimate <= AUTO_EXACT_SECONDS else "refined"
    if mode == "exact" and unknowns > MAX_UNKNOWNS:
        return solution, {"reference": None, "requested": "exact",
                          "note": f"no exact reference: {unknowns} real unknowns > {MAX_UNKNOWNS}"}
    if mode == "refined" and unknowns > DQSYS_REFINED_LIMIT:
        return solution, {"reference": None, "requested": "refined",
                          "note": f"no refined reference: {unknowns} real unknowns > {DQSYS_REFINED_LIMIT}"}
    if args.certify:                                       # asked for: no budget
        verdict = exact_verdict(solution)
        solution = with_verdict(solution, verdict)
        return solution, _dqsys_exact_agreement(solution, estimate)
    budget = getattr(args, "reference_budget", DEFAULT_REFERENCE_BUDGET)
    digits = int(min(tier.digits + 3, 3 * MAX_DPS))

    def compute(progress):
        progress(f"computing the {mode} reference" + (f" (predicted {estimate:.2g} s)" if mode == "exact" else ""))
        return exact_verdict(solution) if mode == "exact" else refined_verdict(solution, digits)

    status, value = _within_budget(compute, budget, mode)
    if status == "timeout":
        more = f" (predicted {estimate:.2g} s)" if mode == "exact" else ""
        return solution, {"reference": None, "requested": mode,
                          "skipped": f"the {mode} reference did not finish within the {budget:g} s budget{more}; "
                                     f"raise --reference-budget, or --reference none to skip it"}
    if status != "ok":
        return solution, {"reference": None, "requested": mode, "skipped": f"the {mode} reference failed: {value}"}
    if mode == "exact":
        solution = with_verdict(solution, value)
        return solution, _dqsys_exact_agreement(solution, estimate)
    return solution, _dqsys_refined_agreement(solution, value)


def _dqsys_warning(tier, low: float, against: str) -> dict:
    if low >= WARN_DIGITS:
        return {}
    if tier.native:
        return {"warning": f"float64 keeps only {low:.1f} digits against {against} (fewer than {WARN_DIGITS}); "
                           f"use --tier exact, ball or mp"}
    return {"warning": f"{tier.describe()} keeps only {low:.1f} digits against {against} (fewer than "
                       f"{WARN_DIGITS}); raise --dps or use --tier exact"}


def _dqsys_exact_agreement(solution, estimate) -> dict:
    from dqverify.numeric.dqsys_solve import verdict_digits

    digits, against = verdict_digits(solution)
    out: dict[str, Any] = {"reference": "exact", "digits_X": round(float(digits), 2), "compared_with": against}
    if estimate is not None:
        out["predicted_seconds"] = round(estimate, 3)
    out.update(_dqsys_warning(solution.tier, float(digits), against))
    return out


def _dqsys_refined_agreement(solution, verdict: dict) -> dict:
    out: dict[str, Any] = {"reference": "refined", "reference_digits": round(verdict["reference_digits"], 1),
                           "reference_method": verdict["reference_method"],
                           "reference_backward_error": verdict["reference_backward_error"],
                           "digits_X_min_norm": round(verdict["digits_min_norm"], 2),
                           "compared_with": "the minimal-norm least-squares solution refined with exact residuals"}
    unique = solution.solution_set_dimension == 0
    if solution.X_source != "formula" or unique:
        out["digits_X"] = round(min(verdict["digits_X"], verdict["reference_digits"]), 2)
        low = out["digits_X"]
    else:
        out["note"] = ("X is the paper's formula, another solution than the minimal-norm one (the solution set "
                       "may be larger than one point): only the minimal-norm X is compared")
        low = out["digits_X_min_norm"]
    out.update(_dqsys_warning(solution.tier, low, "the refined reference"))
    return out


def _run_dqsys(args: argparse.Namespace) -> int:
    """``solve dqsys`` and ``solve dqsys-eta``: exact (brute force over Q, the paper's formula), or
    float64 / mp / ball (:func:`numeric.dqsys_solve.solve_dqsys_numerically`)."""
    from dqverify.numeric.dqsys_solve import DQSysInputError, MAX_UNKNOWNS, check_problem, solve_dqsys_numerically

    eta = getattr(args, "eta", None)
    if args.problem == "dqsys-eta" and eta is None:
        raise UsageError("dqsys-eta needs --eta i, j or k (the eta of X^{eta*} = X)")
    if args.problem == "dqsys" and eta is not None:
        raise UsageError("--eta is only for problem dqsys-eta; run `dqverify solve dqsys-eta --eta "
                         f"{eta} ...` for eta-Hermitian solutions")
    if getattr(args, "form", None) is not None:
        raise UsageError(f"--form is only for the axyb problems; {args.problem} evaluates the paper's formula "
                         f"and reports whether it solves the system (formula_agrees)")
    tier = _tier(args.tier, args.dps)
    method = _dqsys_method(args, tier)
    if getattr(args, "maxiter", None) is not None and method != "structured":
        raise UsageError(f"--maxiter limits the iterative solver (--method structured in float64 or mp); this "
                         f"solve uses the {method if tier.floating else 'exact'} solver, which is direct")
    _check_output(args.output, args.input)
    if tier.floating:
        limit = (DQSYS_STRUCTURED_LIMITS if method == "structured" else DQSYS_DENSE_LIMITS)[args.tier]
    else:
        limit = MAX_UNKNOWNS

    def check_sizes(n: int, k: int, exact: bool) -> None:
        unknowns = 8 * n * k
        if unknowns > limit:
            hint = "; --method structured goes further" if tier.floating and method == "dense" else ""
            sizes = f"X is {n}x{k}, so 8nk = {unknowns}" if exact else \
                f"the matrices read so far make X at least {n}x{k}, so 8nk >= {unknowns}"
            raise UsageError(f"problem too large for the {method if tier.floating else 'exact'} solver in the "
                             f"{args.tier} tier: {sizes} real unknowns; the limit is {limit}{hint}")

    A, B, C, D = _read_dqsys_input(args.input, args.problem, check_sizes)
    try:
        check_range({name: M for name, M in zip("ABCD", (A, B, C, D)) if M is not None}, tier)
        x_shape, equations = check_problem(A, B, C, D, eta, any_tier=True)
    except (NotationError, DQSysInputError) as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None
    n, k = x_shape
    unknowns = 8 * n * k
    if tier.is_exact:
        return _run_dqsys_exact(args, A, B, C, D, eta)
    check_sizes(n, k, True)
    if args.certify and unknowns > MAX_UNKNOWNS:
        raise UsageError(f"--certify needs exact ranks, limited to {MAX_UNKNOWNS} real unknowns; this problem has "
                         f"{unknowns}")
    paper = unknowns <= DQSYS_PAPER_ROUTE_LIMITS.get(args.tier, MAX_UNKNOWNS)
    try:
        solution = solve_dqsys_numerically(A, B, C, D, tier=tier, eta=eta, method=method, paper_route=paper,
                                           **({"maxiter": args.maxiter} if getattr(args, "maxiter", None) else {}))
    except ValueError as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None
    except ArithmeticError as error:
        raise UsageError(f"the {tier.describe()} solver failed ({_one_line(error)}); the entries may span too "
                         f"many orders of magnitude: scale the problem, or use --tier exact") from None
    solution, agreement = _dqsys_agreement(args, solution, unknowns)

    number, numbers = _number_format(tier, getattr(args, "digits", None))
    iterative = solution.solver is not None
    state_of_solver = (_convergence(solution, solution.solver, lambda: solution.backward_error)
                       if iterative else None)
    document: dict[str, Any] = {
        "schema": SOLUTION_SCHEMA,
        "problem": args.problem,
        "equations": list(equations),
        "eta": eta,
        "tier": tier.describe(),
        "input": str(args.input),
        "sizes": _dqsys_sizes(A, B, C, D, x_shape),
        "consistent": bool(solution.consistent),
        "consistency_basis": solution.consistency_basis,
        "certificate": solution.certificate,
        "solution_set_dimension": solution.solution_set_dimension,
        "solution_set_dimension_basis": solution.dimension_basis,
        "method": solution.method,
        "X": solution.X.to_rows(number),
        "X_source": solution.X_source,
        "formula": solution.formula,
        "formula_agrees": solution.formula_agrees,
        "formula_backward_error": solution.formula_backward_error,
        "paper_conditions": solution.conditions,
        "paper_rank_conditions": solution.rank_conditions,
        "tolerance": solution.tolerance,
    }
    if solution.consistent and solution.X_formula is not None and solution.X_source != "formula":
        document["X_formula"] = solution.X_formula.to_rows(number)
    residual = solution.residual_FR
    document["residual_FR"] = number(to_fraction(residual))
    document["residual_kind"] = "norm"
    document["backward_error"] = solution.backward_error
    if tier.encloses:
        document["X_radius"] = tier.max_radius(solution.X.data)
        document["residual_FR_radius"] = float(residual.rad())
    if solution.solver is not None:
        document["solver"] = {key: solution.solver[key] for key in
                              ("strategy", "iterations", "converged", "stop_reason", "tolerance", "history",
                               "injective", "rank_A0", "rank_C0", "singular_value_cutoff", "refinements")
                              if key in solution.solver}
    document["agreement"] = agreement
    document.update(_convergence_fields("structured" if iterative else "dense", state_of_solver))
    document["numbers"] = numbers

    _emit(document, args)
    if args.text:
        sys.stdout.write(f"X = {format_dq_text(solution.X, number_format=number)}\n")

    value = to_fraction(residual)
    shown = (f"||r|| <= {_g(to_fraction(residual.upper()))}" if tier.encloses else f"||r|| = {_g(value)}")
    kind = f"{eta}-Hermitian " if eta else ""
    if solution.consistent:
        origin = "the paper's formula" if solution.X_source == "formula" else "the minimal-norm solution"
        state = f"consistent, {kind}X from {origin}"
    else:
        state = f"inconsistent ({kind}minimal-norm least-squares X)"
    if agreement.get("reference") == "exact":
        agree = f"; agrees with exact to {agreement['digits_X']:.1f} digits"
    elif agreement.get("reference") == "refined":
        shown_digits = agreement.get("digits_X", agreement["digits_X_min_norm"])
        agree = f"; agrees with the refined reference to {shown_digits:.1f} digits"
    elif agreement.get("skipped"):
        agree = f"; reference skipped: {agreement['skipped']}"
    else:
        agree = ""
    where = f"; written to {args.output}" if args.output is not None else ""
    label = f"dqverify solve {args.problem} ({', '.join(equations)}; {tier.describe()})"
    if iterative and not state_of_solver["converged"]:
        return _not_converged(label, state_of_solver, shown, args)
    if iterative:
        details = solution.solver
        steps = (f"{details['refinements']} refinements, " if "refinements" in details else "")
        where = f"; structured, {steps}{state_of_solver['iterations']} LSQR iterations" + where
    print(f"{label}: {state} [{solution.consistency_basis}]; {shown}{agree}{where}", file=sys.stderr)
    return 0


def _dqsys_sizes(A, B, C, D, x_shape) -> dict[str, Any]:
    sizes: dict[str, Any] = {}
    if A is not None:
        sizes.update(m=A.shape[0], n=A.shape[1], k=B.shape[1])
    if C is not None:
        sizes.update(k=C.shape[0], l=C.shape[1], n=D.shape[0])
    sizes["X"] = list(x_shape)
    return sizes


def _run_dqsys_exact(args: argparse.Namespace, A, B, C, D, eta) -> int:
    """The exact tier: brute force over Q with the rank certificate, and the paper's formula."""
    from dqverify.numeric.dqsys_solve import exact_conditions

    try:
        solution = solve_dqsys(A, B, C, D, eta=eta)
        conditions, rank_conditions = exact_conditions(A, B, C, D, eta)
    except ValueError as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None

    number, numbers = _number_format(EXACT, getattr(args, "digits", None))
    document: dict[str, Any] = {
        "schema": SOLUTION_SCHEMA,
        "problem": args.problem,
        "equations": list(solution.equations),
        "eta": eta,
        "tier": EXACT.describe(),
        "input": str(args.input),
        "sizes": _dqsys_sizes(A, B, C, D, solution.X.shape),
        "consistent": bool(solution.consistent),
        "consistency_basis": "exact ranks over Q of the real system",
        "certificate": dict(solution.certificate),
        "solution_set_dimension": int(solution.solution_set_dimension),
        "method": "dense",
        "X": solution.X.to_rows(number),
        "X_source": solution.X_source,
        "formula": solution.formula,
        "formula_agrees": bool(solution.formula_agrees),
        "paper_conditions": conditions,
        "paper_rank_conditions": rank_conditions,
        "agreement": {"reference": None, "note": "the exact tier is the reference"},
        "converged": True,
        "numbers": numbers,
    }
    if solution.X_formula is not None:
        document["X_formula"] = solution.X_formula.to_rows(number)
    if not solution.consistent:
        document["residual_FR_squared"] = number(to_fraction(solution.residual_FR_squared))

    _emit(document, args)
    if args.text:
        sys.stdout.write(f"X = {format_dq_text(solution.X, number_format=number)}\n")

    where = f"; written to {args.output}" if args.output is not None else ""
    cert = solution.certificate
    ranks = f"rank {cert['rank']} = rank [M | b] {cert['rank_augmented']}" if solution.consistent else \
        f"rank {cert['rank']} < rank [M | b] {cert['rank_augmented']}"
    kind = f"{eta}-Hermitian " if eta else ""
    if solution.consistent:
        state = (f"consistent, {kind}solution set of real dimension {solution.solution_set_dimension}; "
                 f"the paper's formula {'solves it' if solution.formula_agrees else 'does NOT solve it'}")
    else:
        residual = solution.residual_FR_squared
        state = (f"inconsistent ({kind}minimal-norm least-squares X, residual^2 = {_g(to_fraction(residual))}, "
                 f"exact rational in the JSON)")
    print(f"dqverify solve {args.problem} ({', '.join(solution.equations)}; exact): {state} [{ranks}, "
          f"{cert['unknowns']} unknowns]{where}", file=sys.stderr)
    return 0
