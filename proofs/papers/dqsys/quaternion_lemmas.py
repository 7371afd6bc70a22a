"""Paper dqsys: Lemma 2.3, Theorem 2.4 and Lemma 3.1, the quaternion results the main theorem rests on.
"""
from __future__ import annotations

from dqverify.numeric import DQMatrix, QMatrix
from dqverify.numeric.dqsys import (
    L,
    R,
    image_dimension,
    lemma23,
    quaternion_map_matrix,
    rank,
    stacked,
    theorem24,
)
from dqverify.proofs.bruteforce import solution_set
from dqverify.proofs.checks import sampled_check
from dqverify.proofs.model import Check, Claim, Verdict

from .common import matrices_record, random_q
from .instances import (
    low_rank_q,
    quaternion_system,
)

__all__ = ["claims"]


# --- Lemma 2.3, Theorem 2.4, Lemma 3.1 ------------------------------------------------------------

def _lem23_sample(rng, tally):
    consistent = bool(tally.counts.get("sample", 0) % 2 == 0)
    tally.add("sample")
    A2, B2, C2, A3, B3, C3 = quaternion_system(rng, consistent)
    system = lemma23(A2, B2, C2, A3, B3, C3)
    p, q = system.unknown_shape
    M = quaternion_map_matrix([(p, q)], lambda Y: [A2 @ Y @ B2, A3 @ Y @ B3])
    truth = solution_set(M, stacked([C2, C3]))
    tally.add("consistent" if truth.consistent else "inconsistent")
    record = matrices_record(A2=A2, B2=B2, C2=C2, A3=A3, B3=B3, C3=C3)
    conditions = system.conditions()
    if all(conditions.values()) != truth.consistent:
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


def _thm24_sample(rng, tally):
    consistent = bool(tally.counts.get("sample", 0) % 2 == 0)
    tally.add("sample")
    m, n, k, l = (int(v) for v in rng.integers(1, 3, size=4))
    A = low_rank_q(rng, m, n, int(rng.integers(0, min(m, n) + 1)))
    C = low_rank_q(rng, k, l, int(rng.integers(0, min(k, l) + 1)))
    A1, C1 = random_q(rng, (m, n)), random_q(rng, (k, l))
    if consistent:
        X0, Y0 = random_q(rng, (n, k)), random_q(rng, (n, k))
        B = A @ X0 + A1 @ Y0 @ R(C)
        D = X0 @ C + L(A) @ Y0 @ C1
    else:
        B, D = random_q(rng, (m, k)), random_q(rng, (n, l))
    system = theorem24(A, A1, B, C, C1, D)
    M = quaternion_map_matrix([(n, k), (n, k)], lambda X, Y: [A @ X + A1 @ Y @ R(C), X @ C + L(A) @ Y @ C1])
    truth = solution_set(M, stacked([B, D]))
    tally.add("consistent" if truth.consistent else "inconsistent")
    record = matrices_record(A=A, A1=A1, B=B, C=C, C1=C1, D=D)
    conditions = system.conditions()
    if all(conditions.values()) != truth.consistent:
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


def _lem31_sample(rng, tally):
    n, m, l, k, l1, l2 = (int(v) for v in rng.integers(1, 4, size=6))
    A = low_rank_q(rng, n, m, int(rng.integers(0, min(n, m) + 1)))
    B = low_rank_q(rng, n, l, int(rng.integers(0, min(n, l) + 1)))
    C = low_rank_q(rng, k, m, int(rng.integers(0, min(k, m) + 1)))
    D = low_rank_q(rng, l1, l, int(rng.integers(0, min(l1, l) + 1)))
    E = low_rank_q(rng, k, l2, int(rng.integers(0, min(k, l2) + 1)))
    tally.add("rank-deficient D or E" if rank(D) < min(D.shape) or rank(E) < min(E.shape) else "full-rank D and E")
    Z = QMatrix.zeros
    left = rank(QMatrix.block([[A, B @ L(D)], [R(E) @ C, Z(k, l)]]))
    right = rank(QMatrix.block([[A, B, Z(n, l2)], [C, Z(k, l), E], [Z(l1, m), D, Z(l1, l2)]])) - rank(E) - rank(D)
    if left != right:
        return {"part": "rank identity", **matrices_record(A=A, B=B, C=C, D=D, E=E), "left": left, "right": right}
    return None


def _quaternion_results() -> list[Claim]:
    return [
        Claim(id="dqsys:lem2.3", title="Lemma 2.3: A2 Y B2 = C2, A3 Y B3 = C3 over the quaternions",
              statement=r"Solvable iff $R_{A_2}C_2=0$, $C_2L_{B_2}=0$, $R_{A_3}C_3=0$, $C_3L_{B_3}=0$, "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0$; then $Y=\Phi+L_{A_2}L_{A_{00}}W_1+W_2R_{B_{00}}R_{B_2}+"
                        r"L_{A_2}W_3R_{B_3}+L_{A_3}W_4R_{B_2}$.", expected=Verdict.CONFIRMED,
              reading="Cited from He and Wang (2015); checked as printed here, including Phi.",
              checks=(Check("conditions, formula, reach", "exact",
                            sampled_check(_lem23_sample, 40, 10, "exact", "dqsys:lem2.3",
                                          "all sizes 1..2, coefficients of chosen (often deficient) rank, "
                                          "consistent and random right-hand sides alternately",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:thm2.4", title="Theorem 2.4: AX + A1 Y R_C = B, XC + L_A Y C1 = D",
              statement=r"Consistent iff (2.5) $AD=BC$, $R_{A_i}C_i=0$, $C_iL_{B_i}=0$ ($i=2,3$), "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0$; then $X=A^\dagger(B-A_1YR_C)+L_A(D-L_AYC_1)C^\dagger+"
                        r"L_AU_1R_C$ with $Y$ from Lemma 2.3.", expected=Verdict.CONFIRMED, uses=("dqsys:lem2.3",),
              reading="The sizes that make (2.4) conform: A1 is m x n and C1 is k x l when X, Y are n x k.",
              checks=(Check("conditions, formula, reach", "exact",
                            sampled_check(_thm24_sample, 30, 8, "exact", "dqsys:thm2.4",
                                          "m, n, k, l in 1..2, A, C of chosen rank",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:lem3.1", title="Lemma 3.1: a rank identity of Marsaglia and Styan",
              statement=r"$r\begin{bmatrix}A&BL_D\\R_EC&0\end{bmatrix}=r\begin{bmatrix}A&B&0\\C&0&E\\0&D&0"
                        r"\end{bmatrix}-r(E)-r(D)$.", expected=Verdict.CONFIRMED,
              checks=(Check("exact ranks", "exact",
                            sampled_check(_lem31_sample, 50, 12, "exact", "dqsys:lem3.1",
                                          "all sizes 1..3, every matrix of chosen rank",
                                          required_kinds=("rank-deficient D or E",))),)),
    ]


def claims() -> list[Claim]:
    return [*_quaternion_results()]
