"""Paper dqsys: Corollaries 3.3-3.5 (one-sided and eta-Hermitian solutions) and Remark 3.6.

Instances are coverage-directed (:mod:`.instances`): for every condition, instances where exactly
that one fails.  Instance ``i`` is of kind ``KINDS[i % len(KINDS)]``, so a replay rebuilds it.
Mutants drop one condition at a time, flip a sign, or put a transpose or a plain conjugate
transpose where the statement has an M-P projector or an eta-conjugate.
"""
from __future__ import annotations

import numpy as np

from dqverify.numeric import EXACT, DQMatrix
from dqverify.numeric.dqsys import (
    L,
    R,
    corollary33,
    corollary34,
    corollary35,
    image_dimension,
    linear_map_matrix,
    pinv,
    system_matrix,
    theorem32,
)
from dqverify.proofs.authoring import Claim, Verdict, solution_set

from .common import ETAS, matrices_record, mutant, random_q, sampled
from .instances import (
    COR33_CONDITIONS,
    COR33_KINDS,
    COR34_CONDITIONS,
    COR34_KINDS,
    COR35_CONDITIONS,
    COR35_KINDS,
    COR35_REDUNDANT,
    cor35_instance,
    directed,
    eta_hermitian,
    low_rank_dq,
    one_sided_instance,
)

__all__ = ["claims"]


# --- Corollaries 3.3 and 3.4 ---------------------------------------------------------------------------

#: (3) of each corollary: slug -> the rank equality's name in numeric.dqsys.corollary33 / corollary34.
COR33_RANKS = {"rank1": "r[A0 B0] = r(A0)", "rank2": "r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]"}
COR34_RANKS = {"rank1": "r[C0; D0] = r(C0)", "rank2": "r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]"}


def _flip_b11(A, B) -> dict[str, bool]:
    """Corollary 3.3 with B11 = B1 + A1 A0^+ B0 (sign flipped)."""
    A0, A1, B0, B1 = A.standard, A.dual, B.standard, B.dual
    A2 = R(A0) @ A1 @ L(A0)
    return {"ra2c2": (R(A2) @ R(A0) @ (B1 + A1 @ pinv(A0) @ B0)).is_zero()}


def _transpose_ra0b0(A, B) -> dict[str, bool]:
    """Corollary 3.3 with R_A0 written as L_{A0^T}: the same projector over the reals, not over H."""
    return {"ra0b0": (L(A.standard.T) @ B.standard).is_zero()}


def _flip_d11(C, D) -> dict[str, bool]:
    """Corollary 3.4 with D11 = D1 + D0 C0^+ C1 (sign flipped)."""
    C0, C1, D0, D1 = C.standard, C.dual, D.standard, D.dual
    B3 = R(C0) @ C1 @ L(C0)
    return {"c3lb3": ((D1 + D0 @ pinv(C0) @ C1) @ L(C0) @ L(B3)).is_zero()}


def _transpose_d0lc0(C, D) -> dict[str, bool]:
    """Corollary 3.4 with L_C0 written as R_{C0^T}."""
    return {"d0lc0": (D.standard @ R(C.standard.T)).is_zero()}


_ONE_SIDED_REPLACE = {"flip-b11": _flip_b11, "transpose-ra0b0": _transpose_ra0b0, "flip-d11": _flip_d11,
                      "transpose-d0lc0": _transpose_d0lc0}


def _one_sided_parts(side: str, coeff, rhs):
    if side == "AX=B":
        conditions, ranks, general = corollary33(coeff, rhs)
        n, k = coeff.shape[1], rhs.shape[1]
        return (conditions, ranks, general, COR33_CONDITIONS, COR33_RANKS, system_matrix(coeff, None, (n, k)),
                [(n, k), (n, k)], lambda Z: (coeff @ Z).exactly_equals(rhs))
    conditions, ranks, general = corollary34(coeff, rhs)
    k, m = rhs.shape[0], coeff.shape[0]
    return (conditions, ranks, general, COR34_CONDITIONS, COR34_RANKS, system_matrix(None, coeff, (k, m)),
            [(k, m), (k, m)], lambda Z: (Z @ coeff).exactly_equals(rhs))


def _one_sided(side: str, drop: str | None = None, replace: str | None = None):
    """(1) <=> (2) <=> (3), the formula and its reach; ``drop`` removes a condition of (2) or a rank
    equality of (3) from the statement tested, ``replace`` substitutes a mutated condition."""
    kinds = COR33_KINDS if side == "AX=B" else COR34_KINDS

    def sample(rng, tally):
        kind = tally.cycle(kinds)
        coeff, rhs = one_sided_instance(rng, side, kind)
        conditions, ranks, general, names, rank_names, M, shapes, solves = _one_sided_parts(side, coeff, rhs)
        truth = solution_set(M, rhs.psi_c().reshape(-1, 1))
        down = [s for s, name in names.items() if not conditions[name]]
        tally.add("consistent" if truth.consistent else f"only {names[down[0]]} fails" if len(down) == 1
                  else "inconsistent, several fail" if down else "inconsistent, none fails")
        two = {s: conditions[name] for s, name in names.items()}
        three = {s: ranks[name][0] == ranks[name][1] for s, name in rank_names.items()}
        if replace is not None:
            two.update(_ONE_SIDED_REPLACE[replace](coeff, rhs))
        two.pop(drop, None)
        three.pop(drop, None)
        record = {"kind": kind, **matrices_record(coefficient=coeff, rhs=rhs)}
        agree2 = tally.pair("(1) <=> (2)", truth.consistent, all(two.values()))
        agree3 = tally.pair("(1) <=> (3)", truth.consistent, all(three.values()))
        if not (agree2 and agree3):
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


def _one_sided_redundant(side: str):
    """The second rank equality of (3) implies the first."""
    kinds = COR33_KINDS if side == "AX=B" else COR34_KINDS
    rank_names = COR33_RANKS if side == "AX=B" else COR34_RANKS

    def sample(rng, tally):
        kind = tally.cycle(kinds)
        coeff, rhs = one_sided_instance(rng, side, kind)
        ranks = (corollary33 if side == "AX=B" else corollary34)(coeff, rhs)[1]
        first, second = (ranks[rank_names[s]][0] == ranks[rank_names[s]][1] for s in ("rank1", "rank2"))
        tally.add("the second holds" if second else "the second fails")
        if not first:
            tally.add("the first fails")
        if second and not first:
            return {"part": f"{rank_names['rank2']} => {rank_names['rank1']}", "kind": kind,
                    **matrices_record(coefficient=coeff, rhs=rhs), "ranks": {k: list(v) for k, v in ranks.items()}}
        return None
    return sample


# --- Corollary 3.5, Remark 3.6 -------------------------------------------------------------------------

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


_COR35_PRINTED_KINDS = ("A0 invertible", "random")


def _cor35_printed_instance(rng, kind: str, eta: str):
    """``A0 invertible`` (A then invertible, so AX = B is consistent) with a random eta-Hermitian B,
    drawn until (2) fails: the constructed counterexample to (1) as printed."""
    n = int(rng.integers(1, 3))
    if kind == "random":
        return DQMatrix.random_integer(n, n, rng, bound=2), eta_hermitian(rng, n, eta)

    def build(rng):
        A = DQMatrix.from_parts(low_rank_dq(rng, n, n, n).standard, DQMatrix.random_integer(n, n, rng, bound=2).dual)
        return A, eta_hermitian(rng, n, eta)

    def accept(instance):
        from dqverify.numeric.dqsys import rank
        return rank(instance[0].standard) == n and not all(corollary35(*instance, eta)[1].values())
    return directed(rng, build, accept, 16)


def _cor35_printed_sample(rng, tally):
    """(1) as printed, 'AX = B is consistent', against (2)."""
    eta = ETAS[int(rng.integers(0, 3))]
    kind = tally.cycle(_COR35_PRINTED_KINDS)
    A, B = _cor35_printed_instance(rng, kind, eta)
    n = A.shape[0]
    consistent = solution_set(system_matrix(A, None, (n, n)), B.psi_c().reshape(-1, 1)).consistent
    _, conditions, _ = corollary35(A, B, eta)
    two = all(conditions.values())
    tally.add(f"consistent, (2) {'holds' if two else 'fails'}" if consistent else "inconsistent")
    if not tally.pair("(1) 'AX = B is consistent' <=> (2)", consistent, two):
        return {"part": "(1) 'AX = B is consistent' <=> (2)", "kind": kind, **matrices_record(A=A, B=B), "eta": eta,
                "consistent (brute force)": consistent, "(2)": two,
                "failing": [k for k, v in conditions.items() if not v]}
    return None


def _transpose_a0b0(A, B, eta) -> dict[str, bool]:
    """(3.17a) with A0^{eta T} = -eta A0^T eta (a transpose) in place of A0^{eta*} (a conjugate transpose)."""
    from dqverify.numeric.matrices import quaternion_unit

    A0, B0 = A.standard, B.standard
    unit = quaternion_unit(eta)
    eta_t = -(A0.T.lmul_scalar(unit).rmul_scalar(unit))
    return {"a0b0": (A0 @ B0 - B0 @ eta_t).is_zero()}


def _conjugate_a0b0(A, B, eta) -> dict[str, bool]:
    """(3.17a) with A0^* (the plain conjugate transpose) in place of A0^{eta*}."""
    A0, B0 = A.standard, B.standard
    return {"a0b0": (A0 @ B0 - B0 @ A0.H).is_zero()}


_COR35_REPLACE = {"transpose-a0b0": _transpose_a0b0, "conjugate-a0b0": _conjugate_a0b0}


def _cor35_corrected(drop: str | None = None, replace: str | None = None):
    def sample(rng, tally):
        eta = ETAS[int(rng.integers(0, 3))]
        kind = tally.cycle(COR35_KINDS)
        A, B = cor35_instance(rng, kind, eta)
        space, dimension = _eta_truth(A, B, eta)
        t32, conditions, general = corollary35(A, B, eta)
        tally.add(f"eta = {eta}")
        down = [s for s, name in COR35_CONDITIONS.items() if not conditions[name]]
        tally.add("has an eta-Hermitian solution" if space.consistent else "no eta-Hermitian solution")
        if not space.consistent and len(down) == 1:
            tally.add(f"only {COR35_CONDITIONS[down[0]]} fails")
        two = {s: conditions[name] for s, name in COR35_CONDITIONS.items()}
        if replace is not None:
            two.update(_COR35_REPLACE[replace](A, B, eta))
        two.pop(drop, None)
        record = {"kind": kind, **matrices_record(A=A, B=B), "eta": eta}
        if not tally.pair("(1') eta-Hermitian solvability <=> (2)", space.consistent, all(two.values())):
            return {"part": "(1') eta-Hermitian solvability <=> (2)", **record, "(2)": two,
                    "failing": [COR35_CONDITIONS[s] for s in down]}
        if space.consistent:
            X = general(*[random_q(rng, s) for s in t32.parameter_shapes()])
            if not (X.eta_conjugate(eta).exactly_equals(X) and (A @ X).exactly_equals(B)):
                return {"part": "the symmetrized formula gives eta-Hermitian solutions", **record}
            image = image_dimension(general, t32.parameter_shapes())
            if image != dimension:
                return {"part": "the formula reaches every eta-Hermitian solution", **record,
                        "formula_image_dimension": image, "solution_set_dimension": dimension}
        return None
    return sample


def _cor35_redundant(rng, tally):
    """(3.17) and R_A0 B0 = 0 imply R_{B2^eta*} C3 = 0."""
    eta = ETAS[int(rng.integers(0, 3))]
    kind = tally.cycle(COR35_KINDS)
    A, B = cor35_instance(rng, kind, eta)
    conditions = corollary35(A, B, eta)[1]
    c = {s: conditions[name] for s, name in COR35_CONDITIONS.items()}
    hypotheses = c["a0b0"] and c["a0b1"] and c["ra0b0"]
    if hypotheses:
        tally.add("(3.17), R_A0 B0 = 0 hold")
    if not c["rb2c3"]:
        tally.add("R_{B2^eta*} C3 = 0 fails")
        if hypotheses:
            return {"part": "(3.17), R_A0 B0 = 0 => R_{B2^eta*} C3 = 0", "kind": kind, **matrices_record(A=A, B=B),
                    "eta": eta, "conditions": conditions}
    return None


def _rem36_sample(rng, tally):
    """eta-Hermitian solutions of XC = D are those of C^{eta*} X = D^{eta*} (Remark 3.6's 'same method')."""
    eta = ETAS[int(rng.integers(0, 3))]
    n, k = (int(v) for v in rng.integers(1, 3, size=2))
    C = low_rank_dq(rng, n, k, int(rng.integers(0, min(n, k) + 1)))
    X = eta_hermitian(rng, n, eta)
    kind = tally.cycle(("D = X C, X eta-Hermitian", "random D"))
    D = X @ C if kind == "D = X C, X eta-Hermitian" else DQMatrix.random_integer(n, k, rng, bound=2)
    S = _eta_symmetrizer(n, eta)
    direct = solution_set(EXACT.matmul(system_matrix(None, C, (n, n)), S), D.psi_c().reshape(-1, 1) * EXACT.scalar(2))
    # the method of Corollary 3.5: Theorem 3.2 on (C^eta* X = D^eta*, X C = D), then symmetrize
    t32 = theorem32(C.eta_conjugate(eta), D.eta_conjugate(eta), C, D)
    reduced = all(t32.matrix_conditions().values())

    def general(*u):
        X = t32.general(*u)
        return (X + X.eta_conjugate(eta)).scale(EXACT.scalar(1) / 2)

    tally.add("has an eta-Hermitian solution" if direct.consistent else "no eta-Hermitian solution")
    if not tally.pair("eta-Hermitian solvability of XC = D <=> Theorem 3.2 (2) for C^eta* X = D^eta*, XC = D",
                      direct.consistent, reduced):
        return {"part": "XC = D eta-Hermitian solvability via Corollary 3.5 on C^eta* X = D^eta*", "kind": kind,
                **matrices_record(C=C, D=D), "eta": eta}
    if direct.consistent:
        Z = general(*[random_q(rng, s) for s in t32.parameter_shapes()])
        if not (Z @ C).exactly_equals(D):
            return {"part": "the transferred formula solves XC = D", "kind": kind, **matrices_record(C=C, D=D),
                    "eta": eta}
    return None


def _corollaries() -> list[Claim]:
    def one_sided_checks(side, label, kinds, names, ranks, what):
        only = tuple(f"only {n} fails" for n in names.values())
        make = sampled("(1) <=> (2) <=> (3), formula, reach", "brute force against (2) and (3); the formula's image",
                       lambda **change: _one_sided(side, **change), 30, 8, label,
                       f"m, n, k in 1..3, {what} of chosen rank, instance i of kind {'/'.join(kinds)} by i mod "
                       f"{len(kinds)}", required_kinds=("consistent", *only),
                       required_pairs=("(1) <=> (2)", "(1) <=> (3)"))
        redundant = sampled("the second rank equality implies the first", "on every kind of instance",
                            lambda: _one_sided_redundant(side), 24, 12, f"{label}/redundant-rank",
                            f"m, n, k in 1..3, kinds {'/'.join(kinds)}",
                            required_kinds=("the second holds", "the first fails"))
        drops = tuple(mutant(f"drop-{s}", "drop-condition", f"(2) without {n}", make, drop=s) for s, n in names.items())
        drops += (mutant("drop-rank2", "drop-condition", f"(3) without {ranks['rank2']}", make, drop="rank2"),)
        return make, redundant, drops

    cor33, cor33_redundant, cor33_drops = one_sided_checks("AX=B", "dqsys:cor3.3", COR33_KINDS, COR33_CONDITIONS,
                                                           COR33_RANKS, "A0")
    cor34, cor34_redundant, cor34_drops = one_sided_checks("XC=D", "dqsys:cor3.4", COR34_KINDS, COR34_CONDITIONS,
                                                           COR34_RANKS, "C0")
    cor33_mutants = (*cor33_drops,
                     mutant("flip-sign-b11", "flip-sign", "B11 = B1 + A1 A0^+ B0", cor33, replace="flip-b11"),
                     mutant("transpose-ra0b0", "transpose", "R_A0 written as L_{A0^T} (equal over R, not over H)",
                            cor33, replace="transpose-ra0b0"))
    cor34_mutants = (*cor34_drops,
                     mutant("flip-sign-d11", "flip-sign", "D11 = D1 + D0 C0^+ C1", cor34, replace="flip-d11"),
                     mutant("transpose-d0lc0", "transpose", "L_C0 written as R_{C0^T} (equal over R, not over H)",
                            cor34, replace="transpose-d0lc0"))
    independent35 = tuple(s for s in COR35_CONDITIONS if s not in COR35_REDUNDANT)
    cor35 = sampled("against brute force over the eta-Hermitian subspace", "eta-Hermitian solvability against (2)",
                    _cor35_corrected, 27, 9, "dqsys:cor3.5/corrected",
                    f"n in 1..2, B eta-Hermitian, eta random, instance i of kind COR35_KINDS[i mod {len(COR35_KINDS)}]: "
                    + ", ".join(COR35_KINDS),
                    required_kinds=("has an eta-Hermitian solution", "no eta-Hermitian solution",
                                    *(f"only {COR35_CONDITIONS[s]} fails" for s in independent35)),
                    required_pairs=("(1') eta-Hermitian solvability <=> (2)",))
    cor35_mutants = (*(mutant(f"drop-{s}", "drop-condition", f"(2) without {COR35_CONDITIONS[s]}", cor35, drop=s)
                       for s in independent35),
                     mutant("transpose-a0b0", "transpose", "(3.17a) with -eta A0^T eta in place of A0^{eta*}", cor35,
                            replace="transpose-a0b0"),
                     mutant("conjugate-a0b0", "conjugation", "(3.17a) with A0^* in place of A0^{eta*}", cor35,
                            replace="conjugate-a0b0"))
    cor35_redundant = sampled("on every kind of instance", "(3.17), R_A0 B0 = 0 => R_{B2^eta*} C3 = 0",
                              lambda: _cor35_redundant, 32, 9, "dqsys:cor3.5/redundant-rb2c3",
                              "n in 1..2, B eta-Hermitian, kinds " + ", ".join(COR35_KINDS),
                              required_kinds=("(3.17), R_A0 B0 = 0 hold", "R_{B2^eta*} C3 = 0 fails"))
    cor35_printed = sampled("(1) as printed against (2)", "brute force consistency against (2)",
                            lambda: _cor35_printed_sample, 30, 10, "dqsys:cor3.5",
                            "square A in DQ^{n x n}, n in 1..2, random eta-Hermitian B, random eta; even instances "
                            "have an invertible A0, drawn until (2) fails")
    rem36 = sampled("transfer to Corollary 3.5 against brute force", "brute force over the eta-Hermitian subspace",
                    lambda: _rem36_sample, 30, 10, "dqsys:rem3.6",
                    "n, k in 1..2, C0 of chosen rank, random eta; D = X C (X eta-Hermitian) and random D alternately",
                    required_kinds=("has an eta-Hermitian solution", "no eta-Hermitian solution"))
    return [
        Claim(id="dqsys:cor3.3", title="Corollary 3.3: the equation AX = B",
              statement=r"$AX=B$ is solvable iff $R_{A_0}B_0=0$, $R_{A_2}C_2=0$ iff the two rank equalities; then "
                        r"$X_0=A_0^\dagger B_0+L_{A_0}W$, $X_1=A_0^\dagger(B_{11}-A_{11}W)+L_{A_0}W_1$, "
                        r"$W=A_2^\dagger C_2+L_{A_2}W_2$.", expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2",),
              checks=(cor33(),), mutants=cor33_mutants,
              reading="Dropping r[A0 B0] = r(A0) from (3) leaves a true statement (claim "
                      "dqsys:cor3.3/redundant-rank), so it is not a mutant."),
        Claim(id="dqsys:cor3.3/redundant-rank", title="Corollary 3.3: the second rank equality implies the first",
              statement=r"$r\begin{bmatrix}A_0&B_1&A_1\\0&B_0&A_0\end{bmatrix}=r\begin{bmatrix}A_0&A_1\\0&A_0"
                        r"\end{bmatrix}\Rightarrow r[A_0\ B_0]=r(A_0)$.", form="derived",
              expected=Verdict.CONFIRMED, uses=("dqsys:cor3.3",), checks=(cor33_redundant(),),
              reading="Found by mutation. By hand: the rank equality puts [B1; B0] in the column space of "
                      "[A0 A1; 0 A0], so B0 = A0 v."),
        Claim(id="dqsys:cor3.4", title="Corollary 3.4: the equation XC = D",
              statement=r"$XC=D$ is solvable iff $D_0L_{C_0}=0$, $C_3L_{B_3}=0$ iff the two rank equalities; then "
                        r"$X_0=D_0C_0^\dagger+UR_{C_0}$, $X_1=(D_{11}-UC_{11})C_0^\dagger+U_1R_{C_0}$, "
                        r"$U=C_3B_3^\dagger+U_2R_{B_3}$.", expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2",),
              checks=(cor34(),), mutants=cor34_mutants,
              reading="Dropping r[C0; D0] = r(C0) from (3) leaves a true statement (claim "
                      "dqsys:cor3.4/redundant-rank), so it is not a mutant."),
        Claim(id="dqsys:cor3.4/redundant-rank", title="Corollary 3.4: the second rank equality implies the first",
              statement=r"$r\begin{bmatrix}C_0&0\\D_1&D_0\\C_1&C_0\end{bmatrix}=r\begin{bmatrix}C_0&0\\C_1&C_0"
                        r"\end{bmatrix}\Rightarrow r\begin{bmatrix}C_0\\D_0\end{bmatrix}=r(C_0)$.", form="derived",
              expected=Verdict.CONFIRMED, uses=("dqsys:cor3.4",), checks=(cor34_redundant(),),
              reading="Found by mutation. By hand: the rank equality puts [D1 D0] in the row space of "
                      "[C0 0; C1 C0], so D0 = v C0."),
        Claim(id="dqsys:cor3.5", title="Corollary 3.5: eta-Hermitian solutions of AX = B",
              statement=r"For $B^{\eta*}=B$: (1) the matrix equation $AX=B$ is consistent $\Leftrightarrow$ (2) "
                        r"(3.17), (3.18) $\Leftrightarrow$ (3) (3.17), (3.19)-(3.21); the general $\eta$-Hermitian "
                        r"solution is $X=(\widetilde X+\widetilde X^{\eta*})/2$ with (3.22)-(3.24).",
              expected=Verdict.REFUTED, uses=("dqsys:thm3.2", "dqsys:prop2.2"),
              reading="Statement (1) is printed as 'AX = B is consistent'; that is what is checked here. Even "
                      "instances are the constructed counterexample: A0 invertible (so AX = B is consistent) and "
                      "(2) failing.",
              checks=(cor35_printed(),)),
        Claim(id="dqsys:cor3.5/corrected", title="Corollary 3.5, corrected: (1) is eta-Hermitian solvability",
              statement=r"For $B^{\eta*}=B$: $AX=B$ has an $\eta$-Hermitian solution iff (3.17) and (3.18) hold; the "
                        r"symmetrized formula gives every $\eta$-Hermitian solution.", form="corrected",
              expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2", "dqsys:prop2.2"),
              reading="(3.21) prints A_1^eta without the star; read as A_1^eta*. The formula is Theorem 3.2 applied "
                      "to (3.26) followed by the symmetrization, as the proof says. Dropping R_{B2^eta*} C3 = 0 "
                      "leaves a true statement (claim dqsys:cor3.5/redundant-rb2c3), so it is not a mutant.",
              checks=(cor35(),), mutants=cor35_mutants),
        Claim(id="dqsys:cor3.5/redundant-rb2c3",
              title="Corollary 3.5: (3.17) and R_A0 B0 = 0 imply R_{B2^eta*} C3 = 0",
              statement=r"For $B^{\eta*}=B$: (3.17) and $R_{A_0}B_0=0$ imply $R_{B_2^{\eta*}}C_3=0$.", form="derived",
              expected=Verdict.CONFIRMED, uses=("dqsys:cor3.5/corrected", "dqsys:thm3.2/redundant-c2lb2-ra3c3"),
              reading="Found by mutation. B2^eta* = (R_{A0^eta*})^eta* = L_A0 = A3, so R_{B2^eta*} C3 = 0 is "
                      "R_A3 C3 = 0 of Theorem 3.2 for the system (3.26), redundant there by "
                      "dqsys:thm3.2/redundant-c2lb2-ra3c3 ((3.1) of (3.26) is R_A0 B0 = 0 and its eta-conjugate, "
                      "(3.2) is (3.17)).",
              checks=(cor35_redundant(),)),
        Claim(id="dqsys:rem3.6", title="Remark 3.6: eta-Hermitian solutions of XC = D by the same method",
              statement=r"The $\eta$-Hermitian solutions of $XC=D$ are obtained by the same method as in Corollary 3.5.",
              expected=Verdict.CONFIRMED, uses=("dqsys:cor3.5/corrected",),
              reading="Made checkable as the method of Corollary 3.5 transferred: X eta-Hermitian solves XC = D iff "
                      "it solves the system C^eta* X = D^eta*, X C = D (Proposition 2.2); Theorem 3.2 decides that "
                      "system and symmetrization gives eta-Hermitian solutions. No eta-Hermitian hypothesis on D.",
              checks=(rem36(),)),
    ]


def claims() -> list[Claim]:
    return [*_corollaries()]
