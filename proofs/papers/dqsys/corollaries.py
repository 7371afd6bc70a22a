"""Paper dqsys: Corollaries 3.3-3.5 (one-sided and eta-Hermitian solutions) and Remark 3.6.
"""
from __future__ import annotations

import numpy as np

from dqverify.numeric import EXACT, DQMatrix
from dqverify.numeric.dqsys import (
    corollary33,
    corollary34,
    corollary35,
    image_dimension,
    linear_map_matrix,
    system_matrix,
    theorem32,
)
from dqverify.proofs.bruteforce import solution_set
from dqverify.proofs.checks import sampled_check
from dqverify.proofs.model import Check, Claim, Verdict

from .common import ETAS, matrices_record, random_q
from .instances import (
    eta_hermitian,
    eta_hermitian_low_rank,
    low_rank_dq,
)

__all__ = ["claims"]


# --- Corollaries 3.3-3.5, Remark 3.6 -----------------------------------------------------------------

def _one_sided_sample(side: str):
    def sample(rng, tally):
        consistent = tally.counts.get("sample", 0) % 2 == 0
        tally.add("sample")
        m, n, k = (int(v) for v in rng.integers(1, 4, size=3))
        coeff = low_rank_dq(rng, m, n, int(rng.integers(0, min(m, n) + 1)))
        if side == "AX=B":
            X = DQMatrix.random_integer(n, k, rng, bound=2)
            rhs = coeff @ X if consistent else DQMatrix.random_integer(m, k, rng, bound=2)
            conditions, ranks, general = corollary33(coeff, rhs)
            M = system_matrix(coeff, None, (n, k))
            shapes = [(n, k), (n, k)]
            solves = lambda Z: (coeff @ Z).exactly_equals(rhs)
        else:
            X = DQMatrix.random_integer(k, m, rng, bound=2)
            rhs = X @ coeff if consistent else DQMatrix.random_integer(k, n, rng, bound=2)
            conditions, ranks, general = corollary34(coeff, rhs)
            M = system_matrix(None, coeff, (k, m))
            shapes = [(k, m), (k, m)]
            solves = lambda Z: (Z @ coeff).exactly_equals(rhs)
        truth = solution_set(M, rhs.psi_c().reshape(-1, 1))
        tally.add("consistent" if truth.consistent else "inconsistent")
        record = matrices_record(coefficient=coeff, rhs=rhs)
        two, three = all(conditions.values()), all(a == b for a, b in ranks.values())
        if two != truth.consistent or three != truth.consistent:
            return {"part": "(1) <=> (2) <=> (3)", **record, "(2)": two, "(3)": three, "consistent": truth.consistent}
        if truth.consistent:
            Z = general(*[random_q(rng, s) for s in shapes])
            if not solves(Z):
                return {"part": "the general solution solves the equation", **record}
            image = image_dimension(general, shapes)
            if image != truth.dimension:
                return {"part": "the general solution reaches every solution", **record,
                        "formula_image_dimension": image, "solution_set_dimension": truth.dimension}
        return None
    return sample


def _eta_symmetrizer(n: int, eta: str) -> np.ndarray:
    return linear_map_matrix((n, n), lambda Z: (Z + Z.eta_conjugate(eta)).psi_c().reshape(-1, 1))


def _eta_truth(A: DQMatrix, B: DQMatrix, eta: str):
    """Brute force: eta-Hermitian X = (Z + Z^eta*)/2 ranges over all eta-Hermitian matrices."""
    n = A.shape[1]
    S = _eta_symmetrizer(n, eta)
    M = system_matrix(A, None, (n, n))
    composite = EXACT.matmul(M, S)
    target = B.psi_c().reshape(-1, 1) * EXACT.scalar(2)
    space = solution_set(composite, target)
    dimension = EXACT.rank(S) - EXACT.rank(composite)
    return space, dimension


def _cor35_instance(rng, tally, want_solution: bool):
    """B must be eta-Hermitian (the corollary's hypothesis), so A and B are n x n.

    With a solution: A = F F^{eta*} (eta-Hermitian, standard part of chosen rank) and
    B = A (A + c I), so X = A + c I is an eta-Hermitian solution.  Otherwise A of chosen rank
    and a random eta-Hermitian B."""
    eta = ETAS[int(rng.integers(0, 3))]
    n = int(rng.integers(1, 3))
    if want_solution:
        A = eta_hermitian_low_rank(rng, n, eta)
        X = A + DQMatrix.identity(n).scale(int(rng.integers(-2, 3)))
        B = A @ X
    else:
        A = low_rank_dq(rng, n, n, int(rng.integers(0, n + 1)))
        B = eta_hermitian(rng, n, eta)
    return A, B, eta


def _cor35_printed_sample(rng, tally):
    """(1) as printed, 'AX = B is consistent', against (2)."""
    eta = ETAS[int(rng.integers(0, 3))]
    n = int(rng.integers(1, 3))
    A = DQMatrix.random_integer(n, n, rng, bound=2)
    B = eta_hermitian(rng, n, eta)
    consistent = solution_set(system_matrix(A, None, (n, n)), B.psi_c().reshape(-1, 1)).consistent
    _, conditions, _ = corollary35(A, B, eta)
    two = all(conditions.values())
    tally.add(f"consistent, (2) {'holds' if two else 'fails'}" if consistent else "inconsistent")
    if consistent != two:
        return {"part": "(1) 'AX = B is consistent' <=> (2)", **matrices_record(A=A, B=B), "eta": eta,
                "consistent (brute force)": consistent, "(2)": two,
                "failing": [k for k, v in conditions.items() if not v]}
    return None


def _cor35_corrected_sample(rng, tally):
    want = tally.counts.get("sample", 0) % 2 == 0
    tally.add("sample")
    A, B, eta = _cor35_instance(rng, tally, want)
    if A is None:
        return None
    space, dimension = _eta_truth(A, B, eta)
    tally.add(f"eta = {eta}")
    tally.add("has an eta-Hermitian solution" if space.consistent else "no eta-Hermitian solution")
    t32, conditions, general = corollary35(A, B, eta)
    two = all(conditions.values())
    record = {**matrices_record(A=A, B=B), "eta": eta}
    if two != space.consistent:
        return {"part": "(1') eta-Hermitian solvability <=> (2)", **record, "(2)": two,
                "failing": [k for k, v in conditions.items() if not v]}
    if space.consistent:
        X = general(*[random_q(rng, s) for s in t32.parameter_shapes()])
        if not (X.eta_conjugate(eta).exactly_equals(X) and (A @ X).exactly_equals(B)):
            return {"part": "the symmetrized formula gives eta-Hermitian solutions", **record}
        image = image_dimension(general, t32.parameter_shapes())
        if image != dimension:
            return {"part": "the formula reaches every eta-Hermitian solution", **record,
                    "formula_image_dimension": image, "solution_set_dimension": dimension}
    return None


def _rem36_sample(rng, tally):
    """eta-Hermitian solutions of XC = D are those of C^{eta*} X = D^{eta*} (Remark 3.6's 'same method')."""
    eta = ETAS[int(rng.integers(0, 3))]
    n, k = (int(v) for v in rng.integers(1, 3, size=2))
    C = low_rank_dq(rng, n, k, int(rng.integers(0, min(n, k) + 1)))
    X = eta_hermitian(rng, n, eta)
    D = X @ C if rng.integers(0, 2) else DQMatrix.random_integer(n, k, rng, bound=2)
    S = _eta_symmetrizer(n, eta)
    direct = solution_set(EXACT.matmul(system_matrix(None, C, (n, n)), S), D.psi_c().reshape(-1, 1) * EXACT.scalar(2))
    # the method of Corollary 3.5: Theorem 3.2 on (C^eta* X = D^eta*, X C = D), then symmetrize
    t32 = theorem32(C.eta_conjugate(eta), D.eta_conjugate(eta), C, D)
    reduced = all(t32.matrix_conditions().values())

    def general(*u):
        X = t32.general(*u)
        return (X + X.eta_conjugate(eta)).scale(EXACT.scalar(1) / 2)

    tally.add("has an eta-Hermitian solution" if direct.consistent else "no eta-Hermitian solution")
    if direct.consistent != reduced:
        return {"part": "XC = D eta-Hermitian solvability via Corollary 3.5 on C^eta* X = D^eta*",
                **matrices_record(C=C, D=D), "eta": eta}
    if direct.consistent:
        Z = general(*[random_q(rng, s) for s in t32.parameter_shapes()])
        if not (Z @ C).exactly_equals(D):
            return {"part": "the transferred formula solves XC = D", **matrices_record(C=C, D=D), "eta": eta}
    return None


def _corollaries() -> list[Claim]:
    return [
        Claim(id="dqsys:cor3.3", title="Corollary 3.3: the equation AX = B",
              statement=r"$AX=B$ is solvable iff $R_{A_0}B_0=0$, $R_{A_2}C_2=0$ iff the two rank equalities; then "
                        r"$X_0=A_0^\dagger B_0+L_{A_0}W$, $X_1=A_0^\dagger(B_{11}-A_{11}W)+L_{A_0}W_1$, "
                        r"$W=A_2^\dagger C_2+L_{A_2}W_2$.", expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2",),
              checks=(Check("(1) <=> (2) <=> (3), formula, reach", "exact",
                            sampled_check(_one_sided_sample("AX=B"), 40, 10, "exact", "dqsys:cor3.3",
                                          "m, n, k in 1..3, A0 of chosen rank",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:cor3.4", title="Corollary 3.4: the equation XC = D",
              statement=r"$XC=D$ is solvable iff $D_0L_{C_0}=0$, $C_3L_{B_3}=0$ iff the two rank equalities; then "
                        r"$X_0=D_0C_0^\dagger+UR_{C_0}$, $X_1=(D_{11}-UC_{11})C_0^\dagger+U_1R_{C_0}$, "
                        r"$U=C_3B_3^\dagger+U_2R_{B_3}$.", expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2",),
              checks=(Check("(1) <=> (2) <=> (3), formula, reach", "exact",
                            sampled_check(_one_sided_sample("XC=D"), 40, 10, "exact", "dqsys:cor3.4",
                                          "m, n, k in 1..3, C0 of chosen rank",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:cor3.5", title="Corollary 3.5: eta-Hermitian solutions of AX = B",
              statement=r"For $B^{\eta*}=B$: (1) the matrix equation $AX=B$ is consistent $\Leftrightarrow$ (2) "
                        r"(3.17), (3.18) $\Leftrightarrow$ (3) (3.17), (3.19)-(3.21); the general $\eta$-Hermitian "
                        r"solution is $X=(\widetilde X+\widetilde X^{\eta*})/2$ with (3.22)-(3.24).",
              expected=Verdict.REFUTED, uses=("dqsys:thm3.2", "dqsys:prop2.2"),
              reading="Statement (1) is printed as 'AX = B is consistent'; that is what is checked here.",
              checks=(Check("(1) as printed against (2)", "exact",
                            sampled_check(_cor35_printed_sample, 30, 10, "exact", "dqsys:cor3.5",
                                          "square A in DQ^{n x n}, n in 1..2, random eta-Hermitian B, random eta")),)),
        Claim(id="dqsys:cor3.5/corrected", title="Corollary 3.5, corrected: (1) is eta-Hermitian solvability",
              statement=r"For $B^{\eta*}=B$: $AX=B$ has an $\eta$-Hermitian solution iff (3.17) and (3.18) hold; the "
                        r"symmetrized formula gives every $\eta$-Hermitian solution.", form="corrected",
              expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2", "dqsys:prop2.2"),
              reading="(3.21) prints A_1^eta without the star; read as A_1^eta*. The formula is Theorem 3.2 applied "
                      "to (3.26) followed by the symmetrization, as the proof says.",
              checks=(Check("against brute force over the eta-Hermitian subspace", "exact",
                            sampled_check(_cor35_corrected_sample, 40, 12, "exact", "dqsys:cor3.5/corrected",
                                          "m, n in 1..2, A0 of chosen rank, B = A X for eta-Hermitian X or random "
                                          "eta-Hermitian B, eta random",
                                          required_kinds=("has an eta-Hermitian solution",
                                                          "no eta-Hermitian solution"))),)),
        Claim(id="dqsys:rem3.6", title="Remark 3.6: eta-Hermitian solutions of XC = D by the same method",
              statement=r"The $\eta$-Hermitian solutions of $XC=D$ are obtained by the same method as in Corollary 3.5.",
              expected=Verdict.CONFIRMED, uses=("dqsys:cor3.5/corrected",),
              reading="Made checkable as the method of Corollary 3.5 transferred: X eta-Hermitian solves XC = D iff "
                      "it solves the system C^eta* X = D^eta*, X C = D (Proposition 2.2); Theorem 3.2 decides that "
                      "system and symmetrization gives eta-Hermitian solutions. No eta-Hermitian hypothesis on D.",
              checks=(Check("transfer to Corollary 3.5 against brute force", "exact",
                            sampled_check(_rem36_sample, 30, 10, "exact", "dqsys:rem3.6",
                                          "n, k in 1..2, C0 of chosen rank, random eta",
                                          required_kinds=("has an eta-Hermitian solution",
                                                          "no eta-Hermitian solution"))),)),
    ]


def claims() -> list[Claim]:
    return [*_corollaries()]
