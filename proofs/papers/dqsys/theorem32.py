"""Paper dqsys, Theorem 3.2: solvability of AX = B, XC = D, its proof steps and the general solution.
"""
from __future__ import annotations

import numpy as np

from dqverify.numeric.dqsys import (
    image_dimension,
    rank,
    system_matrix,
    theorem32,
)
from dqverify.proofs.bruteforce import solution_set
from dqverify.proofs.checks import sampled_check
from dqverify.proofs.model import Check, Claim, Verdict

from .common import matrices_record, random_q
from .instances import (
    SYSTEM_KINDS,
    system_instance,
)

__all__ = ["claims"]


# --- Theorem 3.2 -------------------------------------------------------------------------------------

def system_truth(A, B, C, D):
    n, k = A.shape[1], C.shape[0]
    M = system_matrix(A, C, (n, k))
    rhs = np.vstack([B.psi_c().reshape(-1, 1), D.psi_c().reshape(-1, 1)])
    return solution_set(M, rhs)


def _groups(conditions: dict[str, bool]) -> dict[str, bool]:
    return {g: all(v for k, v in conditions.items() if k.startswith(g)) for g in ("(3.1)", "(3.2)", "(3.3)")}


def _kind_of(groups: dict[str, bool], consistent: bool) -> str:
    failing = [g for g, ok in groups.items() if not ok]
    if consistent:
        return "consistent"
    if len(failing) == 1:
        return f"inconsistent, only {failing[0]} fails"
    return "inconsistent, several fail" if failing else "inconsistent, none fails"


def _next_kind(tally) -> str:
    count = tally.counts.get("sample", 0)
    tally.add("sample")
    return SYSTEM_KINDS[count % len(SYSTEM_KINDS)]


def _thm32_12_sample(rng, tally):
    A, B, C, D = system_instance(rng, _next_kind(tally))
    truth = system_truth(A, B, C, D)
    conditions = theorem32(A, B, C, D).matrix_conditions()
    groups = _groups(conditions)
    tally.add(_kind_of(groups, truth.consistent))
    if all(groups.values()) != truth.consistent:
        return {"part": "(1) <=> (2)", **matrices_record(A=A, B=B, C=C, D=D), "conditions": conditions,
                "consistent (brute force)": truth.consistent}
    return None


def _statement3(t) -> bool:
    mc, rc = t.matrix_conditions(), t.rank_conditions()
    return _groups(mc)["(3.2)"] and all(a == b for a, b in rc.values())


def _thm32_23_sample(rng, tally):
    A, B, C, D = system_instance(rng, _next_kind(tally))
    t = theorem32(A, B, C, D)
    two, three = all(t.matrix_conditions().values()), _statement3(t)
    tally.add("(2) holds" if two else "(2) fails")
    if two != three:
        return {"part": "(2) <=> (3)", **matrices_record(A=A, B=B, C=C, D=D), "(2)": two, "(3)": three,
                "rank_conditions": {k: list(v) for k, v in t.rank_conditions().items()}}
    return None


_PAIRS = (
    ("(3.1) R_A0 B0 = 0", "(3.4) r[A0 B0] = r(A0)"),
    ("(3.1) D0 L_C0 = 0", "(3.4) r[C0; D0] = r(C0)"),
    ("(3.3) R_A2 C2 = 0", "(3.5) r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]"),
    ("(3.3) C2 L_B2 = 0", "(3.5) r[A0, A1 D0 - B1 C0] = r(A0)"),
    ("(3.3) R_A3 C3 = 0", "(3.6) r[C0; B0 C1 - A0 D1] = r(C0)"),
    ("(3.3) C3 L_B3 = 0", "(3.6) r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]"),
    ("(3.3) R_A00 C00 L_B00 = 0",
     "(3.7) r[B1C1 - A1D1, A0, B1C0 - A1D0; C0, 0, 0; B0C1 - A0D1, 0, 0] = r(A0) + r(C0)"),
)


def _thm32_steps_sample(joint: bool):
    """The proof's one-by-one equivalences, on instances where (3.1) and (3.2) hold (its setting).

    ``joint=True`` tests the (3.7) pair only where the other four conditions of (3.3) hold."""
    def sample(rng, tally):
        return _thm32_steps(rng, tally, joint)
    return sample


def _thm32_steps(rng, tally, joint: bool):
    kind = ("consistent", "break (3.3)", "random")[tally.counts.get("sample", 0) % 3]
    tally.add("sample")
    A, B, C, D = system_instance(rng, kind)
    t = theorem32(A, B, C, D)
    mc, rc = t.matrix_conditions(), t.rank_conditions()
    groups = _groups(mc)
    setting = groups["(3.1)"] and groups["(3.2)"]
    others = all(v for k, v in mc.items() if k.startswith("(3.3)") and "A00" not in k)
    for matrix_name, rank_name in _PAIRS:
        if not setting and not matrix_name.startswith("(3.1)"):
            continue
        if joint and "A00" in matrix_name and not others:
            continue
        left, right = rc[rank_name]
        agree = mc[matrix_name] == (left == right)
        tally.add(f"{matrix_name.split(' ', 1)[1]}: {'holds' if mc[matrix_name] else 'fails'}")
        if not agree:
            return {"part": f"{matrix_name} <=> {rank_name}", **matrices_record(A=A, B=B, C=C, D=D),
                    "matrix condition": mc[matrix_name], "ranks": [left, right]}
    return None


def _thm32_formula_sample(rng, tally):
    A, B, C, D = system_instance(rng, "consistent")
    truth = system_truth(A, B, C, D)
    t = theorem32(A, B, C, D)
    tally.add("rank-deficient A0 or C0" if rank(A.standard) < min(A.shape) or rank(C.standard) < min(C.shape)
              else "full-rank A0 and C0")
    record = matrices_record(A=A, B=B, C=C, D=D)
    Us = [random_q(rng, s) for s in t.parameter_shapes()]
    X = t.general(*Us)
    if not ((A @ X).exactly_equals(B) and (X @ C).exactly_equals(D)):
        return {"part": "(3.8)-(3.10) solve the system", **record}
    image = image_dimension(t.general, t.parameter_shapes())
    tally.add("formula reaches the solution set" if image == truth.dimension else "formula misses part")
    if image != truth.dimension:
        return {"part": "(3.8)-(3.10) reach the whole solution set", **record,
                "formula_image_dimension": image, "solution_set_dimension (brute force)": truth.dimension}
    return None


def _theorem32() -> list[Claim]:
    hyp = ("A in DQ^{m x n}, B in DQ^{m x k}, C in DQ^{k x l}, D in DQ^{n x l}",)
    uses = ("dqsys:thm2.4", "dqsys:lem2.3", "dqsys:lem3.1")
    describe = "sizes 1..3, A0 and C0 of chosen rank, kinds cycling through " + ", ".join(SYSTEM_KINDS)
    return [
        Claim(id="dqsys:thm3.2/(1)<=>(2)", title="Theorem 3.2 (1) <=> (2): consistency and (3.1)-(3.3)",
              statement=r"$(AX,XC)=(B,D)$ is consistent iff (3.1) $R_{A_0}B_0=0$, $D_0L_{C_0}=0$; (3.2) $A_0D_0="
                        r"B_0C_0$, $A_0D_1-B_0C_1=B_1C_0-A_1D_0$; (3.3) $R_{A_2}C_2=0,\dots,R_{A_{00}}C_{00}L_{B_{00}}=0$.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("against the real linear system in all 8nk unknowns", "exact",
                            sampled_check(_thm32_12_sample, 60, 36, "exact", "dqsys:thm3.2/(1)<=>(2)", describe,
                                          required_kinds=("consistent", "inconsistent, only (3.1) fails",
                                                          "inconsistent, only (3.2) fails",
                                                          "inconsistent, only (3.3) fails"))),),
              reading="Each way of being inconsistent is built on purpose: only (3.1), only (3.2), only (3.3) "
                      "failing (see proofs/papers/dqsys/instances.py); the tally records what each instance really is."),
        Claim(id="dqsys:thm3.2/(2)<=>(3)", title="Theorem 3.2 (2) <=> (3): the rank conditions (3.4)-(3.7)",
              statement=r"(2) holds iff (3.2) and the rank equalities (3.4)-(3.7) hold.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("jointly", "exact",
                            sampled_check(_thm32_23_sample, 60, 15, "exact", "dqsys:thm3.2/(2)<=>(3)", describe,
                                          required_kinds=("(2) holds", "(2) fails"))),)),
        Claim(id="dqsys:thm3.2/proof-steps", title="Theorem 3.2, proof of (2) <=> (3): each condition with its rank form",
              statement=r"The proof argues (3.1) $\Leftrightarrow$ (3.4) and each condition of (3.3) $\Leftrightarrow$ its "
                        r"rank equality in (3.5)-(3.7) one by one, assuming (3.1) and (3.2).",
              expected=Verdict.REFUTED, hypotheses=hyp, uses=uses,
              reading="Each pair is tested on its own, in the proof's setting ((3.1) and (3.2) hold) for the "
                      "(3.3) pairs, and on every instance for the (3.1) pairs. The joint equivalence (2) <=> (3) "
                      "is a separate claim and holds.",
              checks=(Check("pair by pair", "exact",
                            sampled_check(_thm32_steps_sample(False), 60, 30, "exact", "dqsys:thm3.2/steps",
                                          "consistent, break (3.3) and random instances, sizes 1..3")),)),
        Claim(id="dqsys:thm3.2/proof-steps/corrected",
              title="Theorem 3.2, proof steps, corrected: (3.7) matches R_A00 C00 L_B00 = 0 only jointly",
              statement=r"Given (3.1), (3.2) and the other four conditions of (3.3), "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0\Leftrightarrow$ (3.7); the other pairs hold one by one.",
              form="corrected", expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("pair by pair, (3.7) jointly", "exact",
                            sampled_check(_thm32_steps_sample(True), 60, 30, "exact", "dqsys:thm3.2/steps",
                                          "consistent, break (3.3) and random instances, sizes 1..3",
                                          required_kinds=("R_A00 C00 L_B00 = 0: holds",
                                                          "R_A00 C00 L_B00 = 0: fails"))),)),
        Claim(id="dqsys:thm3.2/(3.8)-(3.10)", title="Theorem 3.2: the general solution (3.8)-(3.10)",
              statement=r"$X=X_0+X_1\epsilon$ with (3.8) $X_0=A_0^\dagger B_0+L_{A_0}D_0C_0^\dagger+L_{A_0}UR_{C_0}$, "
                        r"(3.9) $X_1=\dots$, (3.10) $U=\Phi+\dots$ is the general solution.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("solves, and reaches the whole solution set", "exact",
                            sampled_check(_thm32_formula_sample, 30, 8, "exact", "dqsys:thm3.2/formula",
                                          "consistent instances, sizes 1..3, random U, U1..U5; image dimension of "
                                          "the formula against the brute-force solution set",
                                          required_kinds=("rank-deficient A0 or C0",))),)),
        Claim(id="dqsys:thm3.2", title="Theorem 3.2: solvability and general solution of (AX, XC) = (B, D)",
              statement=r"(1) $\Leftrightarrow$ (2) $\Leftrightarrow$ (3), and the general solution (3.8)-(3.10).",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              parts=("dqsys:thm3.2/(1)<=>(2)", "dqsys:thm3.2/(2)<=>(3)", "dqsys:thm3.2/(3.8)-(3.10)")),
    ]


def claims() -> list[Claim]:
    return [*_theorem32()]
