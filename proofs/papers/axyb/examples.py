"""Paper axyb, Examples 4.2 and 4.4, held against the printed numbers.

The printed inputs are parsed exactly as 2-decimal rationals from ``examples/``.  The
printed outputs are rounded to 2 decimals too, so a printed entry is a *mismatch* only when
it lies farther from our exact value than the certified movement bound (every input entry
moved by up to 0.005, :mod:`numeric.sensitivity`) plus 0.005 (its own rounding).
"""
from __future__ import annotations

from fractions import Fraction
from importlib import resources
from pathlib import Path

import numpy as np

from dqverify.conventions import COMPONENTS
from dqverify.numeric import FLOAT64
from dqverify.numeric.axyb import (
    coefficient_matrix,
    perturbation_norm_bound,
    residual_fr,
    rhs_vector,
    solve_axyb,
    solve_axyb_hermitian,
)
from dqverify.numeric.notation import read_problem
from dqverify.numeric.sensitivity import certified_perturbation_bound
from dqverify.numeric.tiers import to_fraction
from dqverify.proofs.model import Check, CheckContext, CheckResult, Claim, Verdict

__all__ = ["claims", "EXAMPLES_DIR"]

EXAMPLES_DIR = Path(str(resources.files("dqverify.examples")))
ROUNDING = Fraction(1, 200)


def _load(name: str) -> dict:
    _, matrices = read_problem(EXAMPLES_DIR / name)
    return matrices


def _labels(n: int, p: int, m: int) -> list[str]:
    """Names of the entries of (psi^c(V_r(X)); psi^c(V_r(Y))) in order."""
    labels = []
    for name, rows, cols in (("X", n, p), ("Y", m, n)):
        for comp in COMPONENTS:
            for i in range(rows):
                for j in range(cols):
                    labels.append(f"{name}[{i + 1},{j + 1}] {comp}")
    return labels


def _stack(X, Y) -> np.ndarray:
    return np.vstack([X.vec_rows().psi_c(), Y.vec_rows().psi_c()])


def _compare(printed: np.ndarray, exact: np.ndarray, bound: list[Fraction], labels: list[str]) -> tuple[list, list]:
    table, mismatches = [], []
    for k, label in enumerate(labels):
        p, e = to_fraction(printed[k, 0]), to_fraction(exact[k, 0])
        allowed = bound[k] + ROUNDING
        ok = abs(p - e) <= allowed
        row = {"entry": label, "printed": f"{float(p):.2f}", "ours": f"{float(e):.6f}",
               "movement_bound": f"{float(bound[k]):.4f}", "allowed": f"{float(allowed):.4f}",
               "difference": f"{float(abs(p - e)):.4f}", "within_rounding": bool(abs(p - e) <= ROUNDING),
               "match": bool(ok)}
        table.append(row)
        if not ok:
            mismatches.append(row)
    return table, mismatches


def _general_bound(data: dict):
    A, B = data["A"], data["B"]
    (m, n), p = A.shape, B.shape[1]
    return certified_perturbation_bound(lambda x: (coefficient_matrix(x["A"], x["B"]), rhs_vector(x["C"])),
                                        {k: data[k] for k in "ABC"}, ROUNDING,
                                        perturbation_norm_bound(m, n, p, ROUNDING))


# --- Example 4.2 -------------------------------------------------------------------------------

def _ex42(context: CheckContext) -> CheckResult:
    data = _load("axyb-ex4.2.txt")
    printed = _load("axyb-ex4.2-printed-solution.txt")
    A, B, C = data["A"], data["B"], data["C"]
    (m, n), p = A.shape, B.shape[1]
    exact = solve_axyb(A, B, C, certify=True)
    bound = _general_bound(data)
    z = _stack(exact.X, exact.Y)
    if not (z == bound.solution).all():
        raise ArithmeticError("the saddle-point solution differs from the pseudoinverse solution")
    table, mismatches = _compare(_stack(printed["X"], printed["Y"]), z, bound.bound, _labels(n, p, m))
    floating = solve_axyb(A.to_tier(FLOAT64), B.to_tier(FLOAT64), C.to_tier(FLOAT64))
    printed_form = solve_axyb(A, B, C, form="printed")
    far = sum(1 for r in table if not r["within_rounding"])
    evidence = {
        "comparison": table,
        "certificate": exact.certificate,
        "exact_residual_FR_squared": str(exact.residual),
        "float64_residual_FR": f"{floating.residual:.3e}",
        "claimed_residual_FR": "6.80e-15",
        "residual_note": "The printed data are consistent (exact ranks equal), so the exact residual is 0 and a "
                         "float64 solve attains a residual of the claimed size.",
        "printed_X_Y_residual_FR": f"{float(residual_fr(*(M.to_tier(FLOAT64) for M in (A, B, C, printed['X'], printed['Y'])))):.3e}",
        "printed_formula_N1_residual_FR_squared": str(printed_form.residual),
        "source_of_printed_numbers": "The printed X, Y agree with the minimal-norm solution computed with the "
                                     "corrected N1 (every entry within the certified bound); the printed N1 of "
                                     "Theorem 3.5 gives a pair with a nonzero residual, so it did not produce them.",
        "entries_beyond_output_rounding": far,
        "max_movement_bound": f"{float(max(bound.bound)):.4f}",
        "contraction": f"{float(bound.contraction):.3f}",
    }
    scope = (f"exact solution of the printed 2-decimal data; {len(table)} entries compared; certified movement "
             f"bound for inputs moved by <= 0.005 ({bound.parameters} input components, {bound.form} saddle "
             f"point, contraction {float(bound.contraction):.3f}); {far} entries differ by more than 0.005 but lie "
             f"within the bound")
    if mismatches or not exact.consistent:
        counter = {"mismatches": mismatches, "consistent": exact.consistent}
        return CheckResult("refuted", scope, "exact", evidence, counter, len(table),
                           f"{len(mismatches)} printed entries lie outside the certified bound")
    return CheckResult("confirmed", scope, "exact", evidence, None, len(table))


# --- Example 4.4 -------------------------------------------------------------------------------

def _ex44_hermitian(context: CheckContext) -> CheckResult:
    data = _load("axyb-ex4.4.txt")
    printed = _load("axyb-ex4.4-printed-solution.txt")
    A, B, C = data["A"], data["B"], data["C"]
    X, Y = printed["X"], printed["Y"]
    n = A.shape[0]
    hermitian = {"X": X.H.exactly_equals(X), "Y": Y.H.exactly_equals(Y)}
    deviation = {k: f"{M.H.max_abs_difference(M):.2f}" for k, M in (("X", X), ("Y", Y))}
    exact = solve_axyb_hermitian(A, B, C, certify=True)
    ls_residual = float(exact.residual) ** 0.5
    general = solve_axyb(A, B, C, certify=True)
    bound = _general_bound(data)
    table, mismatches = _compare(_stack(X, Y), _stack(general.X, general.Y), bound.bound, _labels(n, n, n))
    evidence = {
        "printed_X_is_Hermitian": hermitian["X"], "printed_Y_is_Hermitian": hermitian["Y"],
        "max |M^H - M| of the printed matrices": deviation,
        "hermitian_system_certificate": exact.certificate,
        "hermitian_least_squares_residual_FR": f"{ls_residual:.6f}",
        "claimed_residual_FR": "1.67e-14",
        "residual_note": "The Hermitian system for the printed data is inconsistent (exact ranks differ), so no "
                         "Hermitian pair has a residual below the least-squares value above.",
        "what_the_printed_numbers_are": "The printed X, Y are compared with the general (non-Hermitian) minimal "
                                        "F^R-norm solution of Algorithm 4.1 on the same data: "
                                        f"{len(table) - len(mismatches)} of {len(table)} entries agree within the "
                                        "certified bound.",
        "comparison_with_general_solution": table,
        "general_solution_certificate": general.certificate,
    }
    scope = (f"exact: Hermitian test of the printed X, Y; exact rank certificate of the Hermitian system "
             f"{exact.certificate['shape']}; least-squares residual; comparison with Algorithm 4.1 under a certified "
             f"0.005 input-rounding bound")
    failures = []
    if not all(hermitian.values()):
        failures.append("the printed 'Hermitian solution' is not Hermitian")
    if not exact.consistent and ls_residual > 1e-6:
        failures.append(f"the Hermitian system is inconsistent: no Hermitian pair has residual below {ls_residual:.4f}, "
                        "not 1.67e-14")
    if failures:
        counter = {"findings": failures, "printed_X": deviation["X"], "printed_Y": deviation["Y"],
                   "certificate": exact.certificate, "least_squares_residual": f"{ls_residual:.6f}"}
        return CheckResult("refuted", scope, "exact", evidence, counter, 1, "; ".join(failures))
    return CheckResult("confirmed", scope, "exact", evidence, None, 1)


def claims() -> list[Claim]:
    reading = "Inputs parsed exactly as 2-decimal rationals from examples/axyb-ex4.*.txt; printed outputs likewise."
    return [
        Claim(id="axyb:ex4.2", title="Example 4.2: the printed minimal F^R-norm solution of a 2 x 2 instance",
              statement=r"For the printed $A, B, C\in\mathbb{DQ}^{2\times2}$, Algorithm 4.1 gives the printed $X, Y$ "
                        r"with $\|AX-YB-C\|_{F^R}=6.80\times10^{-15}$.",
              expected=Verdict.CONFIRMED, reading=reading, uses=("axyb:alg4.1/corrected",),
              checks=(Check("printed X, Y against the exact solution with a certified rounding bound", "exact", _ex42,
                            "Exact minimal-norm solution; certified movement bound; residual claim."),)),
        Claim(id="axyb:ex4.4", title="Example 4.4: the printed minimal F^R-norm Hermitian solution",
              statement=r"For the printed $A, B, C\in\mathbb{DQ}^{2\times2}$, Algorithm 4.3 gives the printed "
                        r"Hermitian $X, Y$ with $\|AX-YB-C\|_{F^R}=1.67\times10^{-14}$.",
              expected=Verdict.REFUTED, reading=reading, uses=("axyb:alg4.3",),
              checks=(Check("printed X, Y are Hermitian and attain the residual", "exact", _ex44_hermitian,
                            "Hermitian test, exact rank certificate, least-squares residual, what the numbers are."),)),
    ]
