"""``dqverify solve``: minimal F^R-norm solutions of AX - YB = C (paper axyb, Algorithms 4.1, 4.3),
and exact solutions of AX = B, XC = D (paper dqsys, Theorem 3.2, Corollaries 3.3-3.5).

Two entry points, dispatched by :mod:`dqverify.cli.main`:

* :func:`add_parser` adds the ``solve`` subcommand to an argparse subparsers object;
* :func:`run` runs it and returns the exit code (0), or raises
  :class:`dqverify.cli.errors.UsageError` with a one-line message for every bad input (exit code 2).

Output (versioned, ``"schema": "dqverify.solution/1"``)::

    {"schema", "problem", "form", "tier", "input", "sizes": {"m", "n", "p"},
     "consistent", "consistency_basis", "certificate", "X", "Y",
     "residual_FR", "residual_kind", "agreement"}

A matrix is a list of rows; an entry is a list of 8 strings in the component order of
:mod:`numeric.conventions`: exact rationals (``"-37/100"``) in the exact tier, decimals with
``--dps`` significant digits of the tier's value otherwise.  The ball tier reports midpoints
and, in ``X_radius`` / ``Y_radius`` / ``residual_FR_radius``, the largest radius.

The dqsys problems (``dqsys``, ``dqsys-eta``) are exact only (:func:`numeric.dqsys_solve.solve_dqsys`);
their output, same schema::

    {"schema", "problem", "equations", "eta", "tier", "input", "sizes", "consistent", "certificate",
     "solution_set_dimension", "X", "X_source", "formula", "formula_agrees",
     ["X_formula"], ["residual_FR_squared"]}

``residual_FR_squared`` is present when the problem is inconsistent (X is then the minimal-norm
least-squares solution), ``X_formula`` when the paper's formula does not solve a consistent problem.

Every certificate of a non-exact tier (ball always, float64/mp with ``--certify``) is computed
from the *input as given* (exact rationals), by the exact solver, so it certifies the problem
the user wrote and not its rounding to binary.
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
from dqverify.numeric.axyb import solve_axyb, solve_axyb_hermitian
from dqverify.numeric.axyb_structured import solve_axyb_structured
from dqverify.numeric.dqsys_solve import solve_dqsys
from dqverify.numeric.notation import NotationError, format_dq_text, read_problem
from dqverify.numeric.tiers import EXACT, tier_by_name, to_fraction
from dqverify.schemas import SOLUTION_SCHEMA

from .errors import UsageError
from .files import write_atomic

__all__ = ["add_parser", "run", "SOLUTION_SCHEMA", "UNKNOWN_LIMITS", "STRUCTURED_UNKNOWN_LIMITS"]

PROBLEMS = ("axyb", "axyb-hermitian", "dqsys", "dqsys-eta")
DQSYS_PROBLEMS = ("dqsys", "dqsys-eta")
TIERS = ("exact", "ball", "mp", "float64")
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
#: Exponents this long make exact parsing of one number take seconds to forever (10**10**7).
_HUGE_EXPONENT = re.compile(r"\d[eE][+-]?0*\d{7,}")

_EPILOG = """\
problems:
  axyb            AX - YB = C, Algorithm 4.1: test (5) and the minimal F^R-norm solution (7)
                  (the least-squares minimal-norm solution when the system is inconsistent)
  axyb-hermitian  Hermitian X, Y with AX - YB = C, Algorithm 4.3 (square A, B, C of one size)
  dqsys           AX = B, XC = D (paper dqsys, Theorem 3.2), exact tier only: A m x n, B m x k,
                  C k x l, D n x l, X n x k.  With only A, B in the file: AX = B (Corollary 3.3);
                  with only C, D: XC = D (Corollary 3.4); "equations" says which were solved.
                  Decided by exact ranks of the real system in all 8nk unknowns (at most 600);
                  X is the paper's formula with free parameters 0 ("formula_agrees" says whether
                  it really solves the system), or the minimal-norm least-squares solution with
                  "residual_FR_squared" when the system is inconsistent
  dqsys-eta       eta-Hermitian X (X^{eta*} = X) with AX = B, Corollary 3.5; needs --eta i|j|k,
                  A and B square n x n with B eta-Hermitian; exact tier only

forms:
  corrected  V = -N psi(I (x) B^H) N with the conjugation signs (Theorem 3.5 corrected);
             Hermitian: the minimal F^R-norm Hermitian solution
  printed    the paper's printed N1, N2; Hermitian: formula (11), minimal Euclidean norm of (X^, Y^)

tiers: exact (rationals; certificate always), ball (arb, ceil(3.33 dps) + 10 bits; certificate
always), mp (mpmath at --dps digits), float64.  Non-exact tiers are compared with an exact solve
when the problem has at most 2000 real unknowns (the "agreement" field).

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
                    "and agreement against an exact solve; exact solutions of AX = B, XC = D "
                    "(paper dqsys, Theorem 3.2, Corollaries 3.3-3.5) with an exact rank certificate.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_EPILOG,
    )
    solve.add_argument("problem", choices=PROBLEMS,
                       help="axyb (general, Algorithm 4.1), axyb-hermitian (Algorithm 4.3), dqsys "
                            "(AX = B and/or XC = D, Theorem 3.2) or dqsys-eta (eta-Hermitian AX = B)")
    solve.add_argument("--input", metavar="FILE", type=Path, required=True,
                       help="problem JSON (schema dqverify.problem/1) or papers' notation; "
                            "must define matrices A, B and C (axyb); A, B, C, D, or A, B, or C, D (dqsys)")
    solve.add_argument("--tier", choices=TIERS, default="exact",
                       help="tier of exactness (default exact; dqsys problems support exact only)")
    solve.add_argument("--eta", choices=("i", "j", "k"),
                       help="dqsys-eta only (required there): solve for X with X^{eta*} = X")
    solve.add_argument("--dps", type=int, default=50, metavar="N",
                       help="decimal digits: mp precision, ball precision ceil(3.33 N) + 10 bits, and the "
                            "significant digits of decimal output (default 50)")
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
    return solve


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

    try:
        head = Path(path).read_bytes()
    except OSError as error:
        raise UsageError(f"cannot read {path}: {error.strerror or error}") from None
    if _HUGE_EXPONENT.search(head.decode("utf-8", errors="replace")):
        raise UsageError(f"{path}: a number has an exponent of 7 or more digits; write it out or scale the problem")
    try:
        declared, matrices = read_problem(path, EXACT)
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
    tier = A.tier
    R = A @ X - Y @ B - C
    with tier.context():
        total = R.norm_squared().nonnegative_part()
        return total.sqrt()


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
        if A.tier.name == "ball":
            raise UsageError(f"the ball tier could not certify an inverse at {A.tier.describe()}; "
                             f"raise --dps or use --tier exact") from None
        raise


def _agreement(solution, reference, tier) -> dict:

    digits_x = agreement_digits(solution.X, reference.X)
    digits_y = agreement_digits(solution.Y, reference.Y)
    out = {"reference": "exact", "digits_X": round(digits_x, 2), "digits_Y": round(digits_y, 2)}
    low = min(digits_x, digits_y)
    if tier.name == "float64" and low < WARN_DIGITS:
        out["warning"] = (f"float64 keeps only {low:.1f} digits against the exact solution "
                          f"(fewer than {WARN_DIGITS}); use --tier exact, ball or mp")
    elif tier.name != "float64" and low < WARN_DIGITS:
        out["warning"] = (f"{tier.describe()} keeps only {low:.1f} digits against the exact solution "
                          f"(fewer than {WARN_DIGITS}); raise --dps or use --tier exact")
    return out


def run(args: argparse.Namespace) -> int:
    """Run ``dqverify solve`` with parsed ``args``; 0 on success, :class:`UsageError` on bad input."""

    if args.problem in DQSYS_PROBLEMS:
        return _run_dqsys(args)
    if getattr(args, "eta", None) is not None:
        raise UsageError(f"--eta is only for problem dqsys-eta; {args.problem} does not take it")
    if getattr(args, "form", None) is None:
        args.form = "corrected"
    tier = _tier(args.tier, args.dps)
    _check_output(args.output)
    A, B, C = _read_input(args.input, args.problem)
    (m, n), (_, p) = A.shape, B.shape
    unknowns = 8 * n * (p + m)
    method = _method(args, tier, unknowns)
    limit = (STRUCTURED_UNKNOWN_LIMITS if method == "structured" else UNKNOWN_LIMITS)[tier.name]
    if unknowns > limit:
        hint = ""
        if method == "dense" and tier.name in STRUCTURED_UNKNOWN_LIMITS:
            hint = ("; --form printed needs the dense solver, so this size cannot be run as printed"
                    if args.form == "printed" else "; --method structured goes further")
        raise UsageError(f"problem too large for the {method} solver in the {tier.name} tier: A is {m}x{n}, "
                         f"B is {n}x{p}, so 8n(p+m) = {unknowns} real unknowns; the limit is {limit}{hint}")
    exact_possible = unknowns <= UNKNOWN_LIMITS["exact"]
    if args.certify and not exact_possible:
        raise UsageError(f"--certify needs exact ranks, limited to {UNKNOWN_LIMITS['exact']} real unknowns; "
                         f"this problem has {unknowns}")

    if tier.is_exact:
        solution = _solve(args.problem, A, B, C, args.form)
        reference = solution
    else:
        solution = _solve(args.problem, A.to_tier(tier), B.to_tier(tier), C.to_tier(tier), args.form, method)
        reference = _solve(args.problem, A, B, C, args.form) if exact_possible else None

    consistent, basis, certificate = solution.consistent, solution.consistency_basis, solution.certificate
    if not tier.is_exact and (tier.name == "ball" or args.certify):
        certificate = dict(reference.certificate)
        consistent = certificate["consistent"]
        basis = "exact ranks over Q of the input as given (exact reference solve)"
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
    if tier.name == "ball":
        residual = _ball_residual(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier), solution.X, solution.Y)
        document["X_radius"] = tier.max_radius(solution.X.data)
        document["Y_radius"] = tier.max_radius(solution.Y.data)
    else:
        residual = solution.residual
    document["residual_FR"] = _number(residual, tier.is_exact, decimals)
    if tier.name == "ball":
        document["residual_FR_radius"] = float(residual.rad())
    document["residual_kind"] = "squared (exact tier)" if tier.is_exact else "norm"
    if method == "structured":
        details = solution.details
        document["solver"] = {key: details[key] for key in
                              ("strategy", "iterations", "converged", "stop_reason", "tolerance", "history")}
    if tier.is_exact:
        document["agreement"] = {"reference": None, "note": "the exact tier is the reference"}
    elif reference is None:
        document["agreement"] = {"reference": None,
                                 "note": f"no exact reference: {unknowns} real unknowns > "
                                         f"{UNKNOWN_LIMITS['exact']}"}
    else:
        document["agreement"] = _agreement(solution, reference, tier)

    _emit(document, args)
    if args.text:
        digits = None if tier.is_exact else args.dps
        sys.stdout.write(f"X = {format_dq_text(solution.X, digits)}\nY = {format_dq_text(solution.Y, digits)}\n")

    value = to_fraction(residual)
    if tier.is_exact:
        shown = "||AX - YB - C||^2 = " + ("0" if value == 0 else f"{float(value):.3g} (exact rational in the JSON)")
    elif tier.name == "ball":
        shown = f"||AX - YB - C|| <= {float(residual.upper()):.3g}"
    else:
        shown = f"||AX - YB - C|| = {float(value):.3g}"
    state = "consistent" if consistent else "inconsistent (least-squares solution)"
    agreement = document["agreement"]
    agree = (f"; agrees with exact to {min(agreement['digits_X'], agreement['digits_Y']):.1f} digits"
             if agreement.get("reference") == "exact" else "")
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
    iterative = tier.name in ("float64", "mp")
    if method == "structured":
        if not iterative:
            raise UsageError(f"--method structured is iterative (float64 or mp); the {tier.name} tier solves "
                             f"exactly with flint: drop --method or use --tier float64/mp")
        if args.form == "printed":
            raise UsageError("--form printed evaluates the paper's dense formula; it needs --method dense")
        return method
    if method == "dense" or not iterative or args.form == "printed":
        return "dense"
    return "structured" if unknowns >= AUTO_STRUCTURED_FROM[args.problem][tier.name] else "dense"


# --- dqsys: AX = B, XC = D (paper dqsys) -------------------------------------------------------

def _check_output(output: Path | None) -> None:
    if output is not None:
        directory = output.parent if str(output.parent) else Path(".")
        if not directory.is_dir():
            raise UsageError(f"cannot write {output}: directory {directory} does not exist")
        if output.is_dir():
            raise UsageError(f"cannot write {output}: it is a directory")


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


def _run_dqsys(args: argparse.Namespace) -> int:
    """``solve dqsys`` and ``solve dqsys-eta`` (exact tier only)."""

    if args.tier != "exact":
        raise UsageError(f"{args.problem} supports only the exact tier (the certificate is exact ranks over Q); "
                         f"got --tier {args.tier}; drop --tier or use --tier exact")
    eta = getattr(args, "eta", None)
    if args.problem == "dqsys-eta" and eta is None:
        raise UsageError("dqsys-eta needs --eta i, j or k (the eta of X^{eta*} = X)")
    if args.problem == "dqsys" and eta is not None:
        raise UsageError("--eta is only for problem dqsys-eta; run `dqverify solve dqsys-eta --eta "
                         f"{eta} ...` for eta-Hermitian solutions")
    if getattr(args, "form", None) is not None:
        raise UsageError(f"--form is only for the axyb problems; {args.problem} evaluates the paper's formula "
                         f"and reports whether it solves the system (formula_agrees)")
    if getattr(args, "method", "auto") not in (None, "auto"):
        raise UsageError(f"--method is only for the axyb problems; {args.problem} is solved exactly with flint")
    _check_output(args.output)
    A, B, C, D = _read_dqsys_input(args.input, args.problem)
    try:
        solution = solve_dqsys(A, B, C, D, eta=eta)
    except ValueError as error:
        raise UsageError(f"{args.input}: {_one_line(error)}") from None

    decimals = _Decimals(args.dps)
    n, k = solution.X.shape
    sizes: dict[str, Any] = {}
    if A is not None:
        sizes.update(m=A.shape[0], n=A.shape[1], k=B.shape[1])
    if C is not None:
        sizes.update(k=C.shape[0], l=C.shape[1], n=D.shape[0])
    sizes["X"] = [n, k]
    document: dict[str, Any] = {
        "schema": SOLUTION_SCHEMA,
        "problem": args.problem,
        "equations": list(solution.equations),
        "eta": eta,
        "tier": EXACT.describe(),
        "input": str(args.input),
        "sizes": sizes,
        "consistent": bool(solution.consistent),
        "certificate": dict(solution.certificate),
        "solution_set_dimension": int(solution.solution_set_dimension),
        "X": solution.X.to_rows(str),
        "X_source": solution.X_source,
        "formula": solution.formula,
        "formula_agrees": bool(solution.formula_agrees),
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
        state = (f"inconsistent ({kind}minimal-norm least-squares X, residual^2 = {float(residual):.3g}, "
                 f"exact rational in the JSON)")
    print(f"dqverify solve {args.problem} ({', '.join(solution.equations)}; exact): {state} [{ranks}, "
          f"{cert['unknowns']} unknowns]{where}", file=sys.stderr)
    return 0
