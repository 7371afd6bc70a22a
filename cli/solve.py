"""``dqverify solve``: minimal F^R-norm solutions of AX - YB = C (paper axyb, Algorithms 4.1, 4.3),
and solutions of AX = B, XC = D in every tier (paper dqsys, Theorem 3.2, Corollaries 3.3-3.5).

Two entry points, dispatched by :mod:`dqverify.cli.main`:

* :func:`add_parser` adds the ``solve`` subcommand to an argparse subparsers object;
* :func:`run` runs it and returns the exit code (0), or raises
  :class:`dqverify.cli.errors.UsageError` with a one-line message for every bad input (exit code 2).

Output (versioned, ``"schema": "dqverify.solution/1"``)::

    {"schema", "problem", "form", "tier", "input", "sizes": {"m", "n", "p"},
     "consistent", "consistency_basis", "certificate", "X", "Y",
     "residual_FR", "residual_kind", "agreement"}

A matrix is a list of rows; an entry is a list of 8 strings in the component order of
:mod:`dqverify.conventions`: exact rationals (``"-37/100"``) in the exact tier, decimals with
``--dps`` significant digits of the tier's value otherwise.  The ball tier reports midpoints
and, in ``X_radius`` / ``Y_radius`` / ``residual_FR_radius``, the largest radius.

The dqsys problems (``dqsys``, ``dqsys-eta``) run in every tier: exact by brute force over Q
(:func:`numeric.dqsys_solve.solve_dqsys`), float64 / mp / ball by
:func:`numeric.dqsys_solve.solve_dqsys_numerically` (the paper's route and the minimal-norm
least-squares route; structured by default), their exact or refined reference run within
``--reference-budget``.  Their output, same schema::

    {"schema", "problem", "equations", "eta", "tier", "input", "sizes", "consistent", "consistency_basis",
     "certificate", "solution_set_dimension", "X", "X_source", "formula", "formula_agrees",
     "paper_conditions", "paper_rank_conditions", "method", "agreement", ["X_formula"],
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
METHODS = ("auto", "structured", "dense")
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
#: Exponents this long make exact parsing of one number take seconds to forever (10**10**7).
_HUGE_EXPONENT = re.compile(r"\d[eE][+-]?0*\d{7,}")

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

exit codes: 0 solved, 2 usage or input error (one line on stderr)

examples:
  dqverify solve axyb --input examples/axyb-ex4.2.txt
  dqverify solve axyb --input examples/axyb-ex4.2.txt --tier mp --dps 30 --output sol.json
  dqverify solve axyb-hermitian --input examples/axyb-ex4.4.txt --text
  dqverify solve axyb --input problem.json --tier float64 --certify --form printed
  dqverify solve axyb --input big.json --tier float64 --method structured --output sol.json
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
                            "input; read once, at most 64 MiB); "
                            "must define matrices A, B and C (axyb); A, B, C, D, or A, B, or C, D (dqsys)")
    solve.add_argument("--tier", choices=TIERS, default="exact",
                       help="tier of exactness (default exact)")
    solve.add_argument("--eta", choices=("i", "j", "k"),
                       help="dqsys-eta only (required there): solve for X with X^{eta*} = X")
    solve.add_argument("--dps", type=_dps, default=50, metavar="N",
                       help="decimal digits: mp precision, ball precision ceil(3.33 N) + 10 bits, and the "
                            f"significant digits of decimal output (default 50, at most {MAX_DPS})")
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
                            "Exact and ball tiers always solve densely with flint")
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


def _read_matrices(path: Path, problem: str) -> dict:
    """Read every matrix of the input file exactly and check the declared problem."""

    raw = read_input(path, "input")             # once: FIFOs and standard input work
    if str(path) == STDIN:
        path = Path("(standard input)")
    if _HUGE_EXPONENT.search(raw.decode("utf-8", errors="replace")):
        raise UsageError(f"{path}: a number has an exponent of 7 or more digits; write it out or scale the problem")
    try:
        declared, matrices = parse_problem_bytes(raw, str(path), EXACT)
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


def _read_input(path: Path, problem: str):
    """Read A, B, C exactly; check names, problem and sizes.  Returns (A, B, C)."""
    matrices = _read_matrices(path, problem)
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


def _number(value: Any, exact: bool, decimals: _Decimals) -> str:

    fraction = to_fraction(value)
    return str(fraction) if exact else decimals(fraction)


def _ball_residual(A, B, C, X, Y):
    """An enclosure of ``||AX - YB - C||_{F^R}`` that stays finite when the residual ball contains 0."""
    return (A @ X - Y @ B - C).norm_FR()          # the ball tier roots the nonnegative part


# --- solving -------------------------------------------------------------------------------------

def _solve(problem: str, A, B, C, form: str, method: str = "dense"):

    solver = solve_axyb if problem == "axyb" else solve_axyb_hermitian
    try:
        if method == "structured":
            return solve_axyb_structured(A, B, C, hermitian=problem == "axyb-hermitian")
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


def _say(message: str) -> None:
    try:
        print(message, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def _within_budget(compute, budget: float, label: str) -> tuple[str, Any]:
    """``compute(progress)`` in a forked child killed after ``budget`` seconds (0: no budget, in
    this process).  Returns ``("ok", value)``, ``("timeout", last progress message)`` or
    ``("error", message)``.

    Progress messages of the child are relayed to stderr once it has run for
    :data:`PROGRESS_AFTER_SECONDS`, and a line every :data:`PROGRESS_EVERY_SECONDS` says it is
    still running.  Ctrl-C and SIGTERM stop the child with the parent.
    """
    import multiprocessing
    import time

    started = time.monotonic()

    def line(text: str) -> str:
        return (f"dqverify solve: {label} reference: {text} [{time.monotonic() - started:.0f} s"
                + (f" of the {budget:g} s budget" if budget else "") + "; --reference none skips it]")

    if not budget or "fork" not in multiprocessing.get_all_start_methods():
        def progress(text: str) -> None:
            if time.monotonic() - started >= PROGRESS_AFTER_SECONDS:
                _say(line(text))
        try:
            return "ok", compute(progress)
        except (ArithmeticError, ValueError, MemoryError) as error:
            return "error", _one_line(f"{type(error).__name__}: {error}")[:300]

    import os
    import signal
    import warnings

    fork = multiprocessing.get_context("fork")
    receive, send = fork.Pipe(duplex=False)

    def child() -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)       # the parent handles Ctrl-C and kills us
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        _die_with_parent()
        _one_blas_thread()
        try:
            value = compute(lambda text: send.send(("progress", str(text))))
            send.send(("ok", value))
        except BaseException as error:                     # reported as one line by the parent
            send.send(("error", _one_line(f"{type(error).__name__}: {error}")[:300]))
        finally:
            send.close()

    for stream in (sys.stdout, sys.stderr):                # nothing buffered is written twice
        try:
            stream.flush()
        except (AttributeError, OSError, ValueError):
            pass
    process = fork.Process(target=child, daemon=True, name=f"dqverify {label} reference")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)   # "multi-threaded, fork() may deadlock" (3.12+)
        process.start()
    send.close()
    deadline = started + budget
    last, said = "running", None
    try:
        while True:
            now = time.monotonic()
            if now >= deadline:
                return "timeout", last
            elapsed = now - started
            if elapsed >= PROGRESS_AFTER_SECONDS and (said is None or now - said >= PROGRESS_EVERY_SECONDS):
                _say(line(last))
                said = now
            wait = deadline - now
            if elapsed < PROGRESS_AFTER_SECONDS:
                wait = min(wait, PROGRESS_AFTER_SECONDS - elapsed)
            else:
                wait = min(wait, PROGRESS_EVERY_SECONDS - (now - said))
            if not receive.poll(max(wait, 0.0)):
                continue
            try:
                kind, value = receive.recv()
            except EOFError:
                code = process.exitcode if process.exitcode is not None else "unknown"
                return "error", f"the reference process ended without a result (exit code {code})"
            if kind == "progress":
                last = value
                if time.monotonic() - started >= PROGRESS_AFTER_SECONDS:
                    _say(line(last))
                    said = time.monotonic()
                continue
            return kind, value
    finally:
        if process.is_alive():
            try:
                os.kill(process.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        process.join()
        receive.close()


def _one_blas_thread() -> None:
    """In the reference child only (a forked copy that exits when done): OpenBLAS on one thread.

    The reference's float64 work is a few products and one Cholesky factorization of a Gram matrix
    of at most 1000 rows (milliseconds on one core).  OpenBLAS threads that spin for a busy core
    can make the same calls take seconds on a loaded machine.  Linux with numpy's OpenBLAS only;
    elsewhere, or if the library is not found, nothing changes.
    """
    try:
        import ctypes

        with open("/proc/self/maps") as maps:
            paths = {line.split()[-1] for line in maps if "openblas" in line.split()[-1].lower()
                     and ".so" in line.split()[-1]}
        for path in sorted(paths):
            library = ctypes.CDLL(path)
            for name in ("scipy_openblas_set_num_threads64_", "openblas_set_num_threads64_",
                         "scipy_openblas_set_num_threads", "openblas_set_num_threads"):
                setter = getattr(library, name, None)
                if setter is not None:
                    setter(1)
                    break
    except (OSError, AttributeError, ValueError):
        pass


def _die_with_parent() -> None:
    """Linux: the kernel kills the reference child when the command dies, however it dies."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        import signal

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)     # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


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
    A, B, C = _read_input(args.input, args.problem)
    try:
        check_range({"A": A, "B": B, "C": C}, args.tier)
    except NotationError as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None
    (m, n), (_, p) = A.shape, B.shape
    unknowns = 8 * n * (p + m)
    method = _method(args, tier, unknowns)
    limit = (STRUCTURED_UNKNOWN_LIMITS if method == "structured" else UNKNOWN_LIMITS)[args.tier]
    if unknowns > limit:
        hint = ""
        if method == "dense" and tier.floating:
            hint = ("; --form printed needs the dense solver, so this size cannot be run as printed"
                    if args.form == "printed" else "; --method structured goes further")
        raise UsageError(f"problem too large for the {method} solver in the {args.tier} tier: A is {m}x{n}, "
                         f"B is {n}x{p}, so 8n(p+m) = {unknowns} real unknowns; the limit is {limit}{hint}")
    exact_possible = unknowns <= UNKNOWN_LIMITS["exact"]
    if args.certify and not exact_possible:
        raise UsageError(f"--certify needs exact ranks, limited to {UNKNOWN_LIMITS['exact']} real unknowns; "
                         f"this problem has {unknowns}")

    if tier.is_exact:
        solution = _solve(args.problem, A, B, C, args.form)
    else:
        solution = _solve(args.problem, A.to_tier(tier), B.to_tier(tier), C.to_tier(tier), args.form, method)

    consistent, basis, certificate = solution.consistent, solution.consistency_basis, solution.certificate
    if not tier.is_exact and (tier.certified or args.certify):
        certificate = axyb_certificate(A, B, C, hermitian=args.problem == "axyb-hermitian", form=args.form)
        consistent = certificate["consistent"]
        basis = "exact ranks over Q of the input as given (exact rank certificate)"
        if solution.consistent != consistent:
            basis += f"; the {tier.describe()} test says {'consistent' if solution.consistent else 'inconsistent'}"

    decimals = _Decimals(args.dps)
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
        "X": solution.X.to_rows(str if tier.is_exact else decimals),
        "Y": solution.Y.to_rows(str if tier.is_exact else decimals),
    }
    if tier.encloses:
        residual = _ball_residual(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier), solution.X, solution.Y)
        document["X_radius"] = tier.max_radius(solution.X.data)
        document["Y_radius"] = tier.max_radius(solution.Y.data)
    else:
        residual = solution.residual
    document["residual_FR"] = _number(residual, tier.is_exact, decimals)
    if tier.encloses:
        document["residual_FR_radius"] = float(residual.rad())
    document["residual_kind"] = "squared (exact tier)" if tier.is_exact else "norm"
    if method == "structured":
        details = solution.details
        document["solver"] = {key: details[key] for key in
                              ("strategy", "iterations", "converged", "stop_reason", "tolerance", "history")}
    if tier.is_exact:
        document["agreement"] = {"reference": None, "note": "the exact tier is the reference"}
    else:
        document["agreement"] = _agreement_field(args, tier, A, B, C, solution, unknowns)

    _emit(document, args)
    if args.text:
        digits = None if tier.is_exact else args.dps
        sys.stdout.write(f"X = {format_dq_text(solution.X, digits)}\nY = {format_dq_text(solution.Y, digits)}\n")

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
    if method == "structured":
        details = solution.details
        where = (f"; structured, {details['iterations']} LSQR iterations"
                 f"{'' if details['converged'] else ' (NOT converged: ' + details['stop_reason'] + ')'}") + where
    print(f"dqverify solve {args.problem} ({args.form}, {tier.describe()}): {state} [{basis}]; {shown}{agree}{where}",
          file=sys.stderr)
    return 0


def _method(args: argparse.Namespace, tier, unknowns: int) -> str:
    """The solver ``--method`` asks for, resolved (auto) and checked against tier and form."""
    method = getattr(args, "method", "auto") or "auto"
    iterative = tier.floating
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


def _read_dqsys_input(path: Path, problem: str):
    """(A, B, C, D) for the equations the file defines; None where a pair is absent."""
    matrices = _read_matrices(path, problem)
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
    _check_output(args.output, args.input)
    A, B, C, D = _read_dqsys_input(args.input, args.problem)
    try:
        check_range({name: M for name, M in zip("ABCD", (A, B, C, D)) if M is not None}, args.tier)
        x_shape, equations = check_problem(A, B, C, D, eta, any_tier=True)
    except (NotationError, DQSysInputError) as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None
    n, k = x_shape
    unknowns = 8 * n * k
    if tier.is_exact:
        return _run_dqsys_exact(args, A, B, C, D, eta)
    if tier.floating:
        limits = DQSYS_STRUCTURED_LIMITS if method == "structured" else DQSYS_DENSE_LIMITS
        limit = limits[args.tier]
    else:
        limit = MAX_UNKNOWNS
    if unknowns > limit:
        hint = "; --method structured goes further" if tier.floating and method == "dense" else ""
        raise UsageError(f"problem too large for the {method if tier.floating else 'exact'} solver in the "
                         f"{args.tier} tier: X is {n}x{k}, so 8nk = {unknowns} real unknowns; the limit is "
                         f"{limit}{hint}")
    if args.certify and unknowns > MAX_UNKNOWNS:
        raise UsageError(f"--certify needs exact ranks, limited to {MAX_UNKNOWNS} real unknowns; this problem has "
                         f"{unknowns}")
    paper = unknowns <= DQSYS_PAPER_ROUTE_LIMITS.get(args.tier, MAX_UNKNOWNS)
    try:
        solution = solve_dqsys_numerically(A, B, C, D, tier=tier, eta=eta, method=method, paper_route=paper)
    except ValueError as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None
    except ArithmeticError as error:
        raise UsageError(f"the {tier.describe()} solver failed ({_one_line(error)}); the entries may span too "
                         f"many orders of magnitude: scale the problem, or use --tier exact") from None
    solution, agreement = _dqsys_agreement(args, solution, unknowns)

    decimals = _Decimals(args.dps)
    number = decimals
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
    document["residual_FR"] = _number(residual, False, decimals)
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

    _emit(document, args)
    if args.text:
        sys.stdout.write(f"X = {format_dq_text(solution.X, args.dps)}\n")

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
    if solution.solver is not None:
        details = solution.solver
        steps = (f"{details['refinements']} refinements, " if "refinements" in details else "")
        where = (f"; structured, {steps}{details['iterations']} LSQR iterations"
                 f"{'' if details['converged'] else ' (NOT converged: ' + details['stop_reason'] + ')'}") + where
    print(f"dqverify solve {args.problem} ({', '.join(equations)}; {tier.describe()}): {state} "
          f"[{solution.consistency_basis}]; {shown}{agree}{where}", file=sys.stderr)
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

    decimals = _Decimals(args.dps)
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
        "X": solution.X.to_rows(str),
        "X_source": solution.X_source,
        "formula": solution.formula,
        "formula_agrees": bool(solution.formula_agrees),
        "paper_conditions": conditions,
        "paper_rank_conditions": rank_conditions,
        "agreement": {"reference": None, "note": "the exact tier is the reference"},
    }
    if solution.X_formula is not None:
        document["X_formula"] = solution.X_formula.to_rows(str)
    if not solution.consistent:
        document["residual_FR_squared"] = _number(solution.residual_FR_squared, True, decimals)

    _emit(document, args)
    if args.text:
        sys.stdout.write(f"X = {format_dq_text(solution.X)}\n")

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
