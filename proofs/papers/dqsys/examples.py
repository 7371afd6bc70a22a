"""Paper dqsys, Example 4.1: every printed number replayed exactly.
"""
from __future__ import annotations

from dqverify.numeric import DQMatrix
from dqverify.numeric.dqsys import (
    theorem32,
)
from dqverify.numeric.notation import read_problem
from dqverify.proofs.authoring import Check, CheckContext, CheckResult, Claim, Mutant, Verdict

from .common import EXAMPLE
from .instances import unit_matrix
from .theorem32 import system_truth

__all__ = ["claims"]


# --- Example 4.1 ---------------------------------------------------------------------------------------

_PRINTED_RANKS = {"(3.4) r[A0 B0] = r(A0)": 2, "(3.4) r[C0; D0] = r(C0)": 2,
                  "(3.5) r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]": 4, "(3.5) r[A0, A1 D0 - B1 C0] = r(A0)": 2,
                  "(3.6) r[C0; B0 C1 - A0 D1] = r(C0)": 2, "(3.6) r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]": 4,
                  "(3.7) r[B1C1 - A1D1, A0, B1C0 - A1D0; C0, 0, 0; B0C1 - A0D1, 0, 0] = r(A0) + r(C0)": 4}


def _moved(value, part: str, i: int, j: int):
    """``value`` with its (i, j) entry moved by 1 (real component) in ``part`` ("st", "dual" or a quaternion)."""
    unit = unit_matrix(value.standard.shape if part in ("st", "dual") else value.shape, 0, i, j)
    if part == "st":
        return DQMatrix.from_parts(value.standard + unit, value.dual)
    if part == "dual":
        return DQMatrix.from_parts(value.standard, value.dual + unit)
    return value + unit


def _ex41_check(move: tuple | None = None):
    """The exact replay; ``move`` moves one printed number by 1 (a mutant): ("X", part, i, j),
    ("P1", i, j), ("P2", i, j) or ("rank", name)."""
    def run(context: CheckContext) -> CheckResult:
        return _ex41(context, move)
    return run


def _ex41(context: CheckContext, move: tuple | None = None) -> CheckResult:
    _, d = read_problem(EXAMPLE)
    A, B, C, D, X = (d[k] for k in ("A", "B", "C", "D", "X"))
    P = {k: d[k].standard for k in ("P1", "P2")}                 # printed products (standard part carries them)
    printed_ranks = dict(_PRINTED_RANKS)
    if move is not None and move[0] == "X":
        X = _moved(X, *move[1:])
    elif move is not None and move[0] in P:
        P[move[0]] = _moved(P[move[0]], "q", *move[1:])
    elif move is not None:
        printed_ranks[move[1]] += 1
    t = theorem32(A, B, C, D)
    p = t.parts
    checks = {
        "A0 D0 = printed": (p["A0"] @ p["D0"]) == P["P1"],
        "B0 C0 = printed": (p["B0"] @ p["C0"]) == P["P1"],
        "A0 D1 - B0 C1 = printed": (p["A0"] @ p["D1"] - p["B0"] @ p["C1"]) == P["P2"],
        "B1 C0 - A1 D0 = printed": (p["B1"] @ p["C0"] - p["A1"] @ p["D0"]) == P["P2"],
        "printed X solves AX = B": (A @ X).exactly_equals(B),
        "printed X solves XC = D": (X @ C).exactly_equals(D),
    }
    ours = t.rank_conditions()
    ranks = {}
    for name, printed in printed_ranks.items():
        left, right = ours[name]
        ranks[name] = {"printed": printed, "left": left, "right": right}
        checks[f"rank {name}"] = left == right == printed
    truth = system_truth(A, B, C, D)
    checks["the printed X is the general solution (the solution is unique)"] = truth.consistent and truth.dimension == 0
    evidence = {"checks": checks, "ranks": ranks, "solution_set_dimension": truth.dimension}
    scope = "exact: the printed X, both printed products, all 7 printed rank equalities and the solution set"
    failed = [k for k, v in checks.items() if not v]
    if failed:
        return CheckResult("refuted", scope, "exact", evidence, {"failed": failed}, 1, "; ".join(failed))
    return CheckResult("proved", scope, "exact", evidence, None, 1)


def _ex41_mutants() -> tuple[Mutant, ...]:
    """Every printed output moved by 1: each entry of X (standard and dual part), of P1 and P2, and each rank."""
    def one(name, description, move):
        return Mutant(name, "move-number", description,
                      (Check("exact replay of every printed number", "exact", _ex41_check(move)),))
    out = [one(f"x{i + 1}{j + 1}-{part}+1", f"X[{i + 1},{j + 1}] {part} part moved by 1", ("X", part, i, j))
           for part in ("st", "dual") for i in range(2) for j in range(2)]
    out += [one(f"{p.lower()}-{i + 1}{j + 1}+1", f"{p}[{i + 1},{j + 1}] moved by 1", (p, i, j))
            for p in ("P1", "P2") for i in range(2) for j in range(2)]
    out += [one(f"rank-{index + 1}+1", f"printed rank {name} moved by 1", ("rank", name))
            for index, name in enumerate(_PRINTED_RANKS)]
    return tuple(out)


def _example() -> list[Claim]:
    return [Claim(id="dqsys:ex4.1", title="Example 4.1: a 2 x 2 instance with printed products, ranks and X",
                  statement=r"For the printed $A, B, C, D$: $A_0D_0=B_0C_0$, $A_0D_1-B_0C_1=B_1C_0-A_1D_0$ (printed), "
                            r"the printed ranks, and the general solution is the printed $X$.",
                  expected=Verdict.PROVED, uses=("dqsys:thm3.2",),
                  reading="Inputs from examples/dqsys-ex4.1.txt; 'general solution' read as: the solution set is "
                          "exactly {printed X}.",
                  checks=(Check("exact replay of every printed number", "exact", _ex41_check()),),
                  mutants=_ex41_mutants())]


def claims() -> list[Claim]:
    return [*_example()]
