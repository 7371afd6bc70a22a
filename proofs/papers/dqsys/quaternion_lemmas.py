"""Paper dqsys: Lemma 2.3, Theorem 2.4 and Lemma 3.1, the quaternion results the main theorem rests on.
"""
from __future__ import annotations

from dqverify.numeric import DQMatrix, QMatrix
from dqverify.numeric.dqsys import (
    L,
    R,
    image_dimension,
    lemma23,
    pinv,
    quaternion_map_matrix,
    rank,
    stacked,
    theorem24,
)
from dqverify.proofs.authoring import Claim, Verdict, solution_set

from .common import matrices_record, mutant, random_q, sampled
from .instances import (
    LEM23_CONDITIONS,
    LEM23_KINDS,
    THM24_CONDITIONS,
    THM24_KINDS,
    THM24_REDUNDANT,
    failing,
    lemma23_instance,
    low_rank_q,
    theorem24_instance,
)

__all__ = ["claims"]


# --- Lemma 2.3, Theorem 2.4, Lemma 3.1 ------------------------------------------------------------
#
# Instance i is of kind KINDS[i % len(KINDS)] (Tally.cycle), so a replay rebuilds it; every condition
# that can fail alone has a kind where exactly it fails.  Mutants drop one condition at a time.

def _flip_c00(system) -> dict[str, bool]:
    """Lemma 2.3 with C00 = C3 + A3 A2^+ C2 B2^+ B3 (sign flipped) in R_A00 C00 L_B00 = 0."""
    C00 = system.C3 + system.A3 @ pinv(system.A2) @ system.C2 @ pinv(system.B2) @ system.B3
    return {"ra00": (R(system.A00) @ C00 @ L(system.B00)).is_zero()}


def _lem23(drop: str | None = None, replace: str | None = None):
    def sample(rng, tally):
        kind = tally.cycle(LEM23_KINDS)
        A2, B2, C2, A3, B3, C3 = lemma23_instance(rng, kind)
        system = lemma23(A2, B2, C2, A3, B3, C3)
        p, q = system.unknown_shape
        M = quaternion_map_matrix([(p, q)], lambda Y: [A2 @ Y @ B2, A3 @ Y @ B3])
        truth = solution_set(M, stacked([C2, C3]))
        conditions = system.conditions()
        down = failing(conditions, LEM23_CONDITIONS)
        tally.add("consistent" if truth.consistent else f"only {LEM23_CONDITIONS[down[0]]} fails" if len(down) == 1
                  else "inconsistent, several fail" if down else "inconsistent, none fails")
        stated = {s: conditions[name] for s, name in LEM23_CONDITIONS.items()}
        if replace is not None:
            stated.update(_flip_c00(system))
        stated.pop(drop, None)
        record = {"kind": kind, **matrices_record(A2=A2, B2=B2, C2=C2, A3=A3, B3=B3, C3=C3)}
        if not tally.pair("solvable <=> the five conditions", truth.consistent, all(stated.values())):
            return {"part": "the five conditions decide solvability", **record, "conditions": conditions}
        if truth.consistent:
            W = [random_q(rng, (p, q)) for _ in range(4)]
            Y = system.general(*W)
            if not ((A2 @ Y @ B2 - C2).is_zero() and (A3 @ Y @ B3 - C3).is_zero()):
                return {"part": "the general formula solves the system", **record}
            image = image_dimension(lambda a, b, c, d: DQMatrix.from_parts(system.general(a, b, c, d),
                                                                              QMatrix.zeros(p, q)), [(p, q)] * 4)
            if image != truth.dimension:
                return {"part": "the general formula reaches the whole solution set", **record,
                        "formula_image_dimension": image, "solution_set_dimension": truth.dimension}
        return None
    return sample


def _thm24(drop: str | None = None):
    def sample(rng, tally):
        kind = tally.cycle(THM24_KINDS)
        A, A1, B, C, C1, D = theorem24_instance(rng, kind)
        n, k = A.shape[1], C.shape[0]
        system = theorem24(A, A1, B, C, C1, D)
        M = quaternion_map_matrix([(n, k), (n, k)], lambda X, Y: [A @ X + A1 @ Y @ R(C), X @ C + L(A) @ Y @ C1])
        truth = solution_set(M, stacked([B, D]))
        conditions = system.conditions()
        down = failing(conditions, THM24_CONDITIONS)
        tally.add("consistent" if truth.consistent else f"only {THM24_CONDITIONS[down[0]]} fails" if len(down) == 1
                  else "inconsistent, several fail" if down else "inconsistent, none fails")
        stated = {s: conditions[name] for s, name in THM24_CONDITIONS.items()}
        stated.pop(drop, None)
        record = {"kind": kind, **matrices_record(A=A, A1=A1, B=B, C=C, C1=C1, D=D)}
        if not tally.pair("(2.4) consistent <=> (2.5)", truth.consistent, all(stated.values())):
            return {"part": "(2.5) decides consistency of (2.4)", **record, "conditions": conditions}
        if truth.consistent:
            Us = [random_q(rng, (n, k)) for _ in range(5)]
            X, Y = system.general(*Us)
            if not ((A @ X + A1 @ Y @ R(C) - B).is_zero() and (X @ C + L(A) @ Y @ C1 - D).is_zero()):
                return {"part": "the general formula solves (2.4)", **record}
            image = image_dimension(lambda *u: DQMatrix.from_parts(*system.general(*u)), [(n, k)] * 5)
            if image != truth.dimension:
                return {"part": "the general formula reaches the whole solution set", **record,
                        "formula_image_dimension": image, "solution_set_dimension": truth.dimension}
        return None
    return sample


def _thm24_redundant(rng, tally):
    """AD = BC implies C2 L_B2 = 0 and R_A3 C3 = 0 in (2.5)."""
    kind = tally.cycle(THM24_KINDS)
    A, A1, B, C, C1, D = theorem24_instance(rng, kind)
    conditions = theorem24(A, A1, B, C, C1, D).conditions()
    for slug in THM24_REDUNDANT:
        name = THM24_CONDITIONS[slug]
        if conditions["AD = BC"] and not conditions[name]:
            return {"part": f"AD = BC => {name}", "kind": kind, **matrices_record(A=A, A1=A1, B=B, C=C, C1=C1, D=D),
                    "conditions": conditions}
        if not conditions[name]:
            tally.add(f"{name} fails, AD = BC fails")
    if conditions["AD = BC"]:
        tally.add("AD = BC holds")
    return None


def _lem31(change: str | None = None):
    def sample(rng, tally):
        n, m, l, k, l1, l2 = (int(v) for v in rng.integers(1, 4, size=6))
        A = low_rank_q(rng, n, m, int(rng.integers(0, min(n, m) + 1)))
        B = low_rank_q(rng, n, l, int(rng.integers(0, min(n, l) + 1)))
        C = low_rank_q(rng, k, m, int(rng.integers(0, min(k, m) + 1)))
        D = low_rank_q(rng, l1, l, int(rng.integers(0, min(l1, l) + 1)))
        E = low_rank_q(rng, k, l2, int(rng.integers(0, min(k, l2) + 1)))
        tally.add("rank-deficient D or E" if rank(D) < min(D.shape) or rank(E) < min(E.shape) else "full-rank D and E")
        Z = QMatrix.zeros
        RE = QMatrix.identity(k) if change == "drop-re" else R(E)
        left = rank(QMatrix.block([[A, B @ L(D)], [RE @ C, Z(k, l)]]))
        right = rank(QMatrix.block([[A, B, Z(n, l2)], [C, Z(k, l), E], [Z(l1, m), D, Z(l1, l2)]])) - rank(E)
        if change != "drop-rd":
            right -= rank(D)
        if left != right:
            return {"part": "rank identity", **matrices_record(A=A, B=B, C=C, D=D, E=E), "left": left, "right": right}
        return None
    return sample


def _quaternion_results() -> list[Claim]:
    lem23 = sampled("conditions, formula, reach", "brute force against the five conditions; the formula's image",
                    _lem23, 32, 8, "dqsys:lem2.3",
                    f"sizes 1..2 (1..3 for the breaks), coefficients of chosen rank, instance i of kind "
                    f"LEM23_KINDS[i mod {len(LEM23_KINDS)}]: " + ", ".join(LEM23_KINDS),
                    required_kinds=("consistent", *(f"only {n} fails" for n in LEM23_CONDITIONS.values())),
                    required_pairs=("solvable <=> the five conditions",))
    thm24 = sampled("conditions, formula, reach", "brute force against (2.5); the formula's image",
                    _thm24, 24, 8, "dqsys:thm2.4",
                    f"m, n, k, l in 1..2 (1..3 for the breaks), A, C of chosen rank, instance i of kind "
                    f"THM24_KINDS[i mod {len(THM24_KINDS)}]: " + ", ".join(THM24_KINDS),
                    required_kinds=("consistent", *(f"only {THM24_CONDITIONS[s]} fails" for s in THM24_CONDITIONS
                                                    if s not in THM24_REDUNDANT)),
                    required_pairs=("(2.4) consistent <=> (2.5)",))
    thm24_redundant = sampled("on every kind of instance", "AD = BC => C2 L_B2 = 0 and R_A3 C3 = 0",
                              lambda: _thm24_redundant, 16, 8, "dqsys:thm2.4/redundant-c2lb2-ra3c3",
                              "kinds " + ", ".join(THM24_KINDS),
                              required_kinds=("AD = BC holds", "C2 L_B2 = 0 fails, AD = BC fails",
                                              "R_A3 C3 = 0 fails, AD = BC fails"))
    lem31 = sampled("exact ranks", "both sides by exact quaternion ranks", _lem31, 50, 12, "dqsys:lem3.1",
                    "all sizes 1..3, every matrix of chosen rank", required_kinds=("rank-deficient D or E",))
    return [
        Claim(id="dqsys:lem2.3", title="Lemma 2.3: A2 Y B2 = C2, A3 Y B3 = C3 over the quaternions",
              statement=r"Solvable iff $R_{A_2}C_2=0$, $C_2L_{B_2}=0$, $R_{A_3}C_3=0$, $C_3L_{B_3}=0$, "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0$; then $Y=\Phi+L_{A_2}L_{A_{00}}W_1+W_2R_{B_{00}}R_{B_2}+"
                        r"L_{A_2}W_3R_{B_3}+L_{A_3}W_4R_{B_2}$.", expected=Verdict.CONFIRMED,
              reading="Cited from He and Wang (2015); checked as printed here, including Phi.",
              checks=(lem23(),),
              mutants=(*(mutant(f"drop-{s}", "drop-condition", f"without {n}", lem23, drop=s)
                         for s, n in LEM23_CONDITIONS.items()),
                       mutant("flip-sign-c00", "flip-sign", "C00 = C3 + A3 A2^+ C2 B2^+ B3", lem23, replace="flip-c00"))),
        Claim(id="dqsys:thm2.4", title="Theorem 2.4: AX + A1 Y R_C = B, XC + L_A Y C1 = D",
              statement=r"Consistent iff (2.5) $AD=BC$, $R_{A_i}C_i=0$, $C_iL_{B_i}=0$ ($i=2,3$), "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0$; then $X=A^\dagger(B-A_1YR_C)+L_A(D-L_AYC_1)C^\dagger+"
                        r"L_AU_1R_C$ with $Y$ from Lemma 2.3.", expected=Verdict.CONFIRMED, uses=("dqsys:lem2.3",),
              reading="The sizes that make (2.4) conform: A1 is m x n and C1 is k x l when X, Y are n x k. "
                      "Dropping C2 L_B2 = 0 or R_A3 C3 = 0 leaves a true statement (claim "
                      "dqsys:thm2.4/redundant-c2lb2-ra3c3), so they are not mutants.",
              checks=(thm24(),),
              mutants=tuple(mutant(f"drop-{s}", "drop-condition", f"(2.5) without {THM24_CONDITIONS[s]}", thm24, drop=s)
                            for s in THM24_CONDITIONS if s not in THM24_REDUNDANT)),
        Claim(id="dqsys:thm2.4/redundant-c2lb2-ra3c3", title="Theorem 2.4: AD = BC implies C2 L_B2 = 0 and R_A3 C3 = 0",
              statement=r"In (2.5), $AD=BC$ implies $C_2L_{B_2}=0$ and $R_{A_3}C_3=0$.", form="derived",
              expected=Verdict.CONFIRMED, uses=("dqsys:thm2.4",), checks=(thm24_redundant(),),
              reading="Found by mutation. By hand: C2 L_B2 = R_A B C C^+ = R_A A D C^+ = 0 and "
                      "R_A3 C3 = A^+ A D L_C = A^+ B C L_C = 0."),
        Claim(id="dqsys:lem3.1", title="Lemma 3.1: a rank identity of Marsaglia and Styan",
              statement=r"$r\begin{bmatrix}A&BL_D\\R_EC&0\end{bmatrix}=r\begin{bmatrix}A&B&0\\C&0&E\\0&D&0"
                        r"\end{bmatrix}-r(E)-r(D)$.", expected=Verdict.CONFIRMED,
              checks=(lem31(),),
              mutants=(mutant("drop-rd", "other", "without the term - r(D)", lem31, change="drop-rd"),
                       mutant("drop-re", "other", "C in place of R_E C", lem31, change="drop-re"))),
    ]


def claims() -> list[Claim]:
    return [*_quaternion_results()]
