"""Paper dqsys, Theorem 3.2: solvability of AX = B, XC = D, its proof steps and the general solution.

Every check runs on the coverage-directed instances of :mod:`.instances` (``THM32_KINDS``): for
each condition of (2) that can fail alone, instances where exactly that one fails.  The kind of
instance ``i`` is ``THM32_KINDS[i % len(THM32_KINDS)]`` (``Tally.cycle``), so a replay rebuilds it.

Mutants (issue #13) drop one condition at a time from the statement under test, flip a sign or
conjugate a matrix, and run the claim's own check on the same instances.  Dropping C2 L_B2 = 0 or
R_A3 C3 = 0 from (2), or (3.4a), (3.4b), (3.5b), (3.6a) from (3), leaves a true statement: those
conditions are redundant, and the claims ``thm3.2/redundant-c2lb2-ra3c3`` and
``thm3.2/redundant-ranks`` state so, instead of mutants.
"""
from __future__ import annotations

import numpy as np

from dqverify.numeric import DQMatrix, QMatrix
from dqverify.numeric.dqsys import (
    L,
    R,
    image_dimension,
    pinv,
    rank,
    system_matrix,
    theorem32,
)
from dqverify.proofs.authoring import Claim, Verdict, solution_set

from .common import matrices_record, mutant, random_q, sampled
from .instances import (
    RANK_37,
    THM32_CONDITIONS,
    THM32_INDEPENDENT,
    THM32_KINDS,
    theorem32_instance,
)

__all__ = ["claims", "system_truth", "RANKS", "STATEMENT3"]


# --- Theorem 3.2 -------------------------------------------------------------------------------------

def system_truth(A, B, C, D):
    n, k = A.shape[1], C.shape[0]
    M = system_matrix(A, C, (n, k))
    rhs = np.vstack([B.psi_c().reshape(-1, 1), D.psi_c().reshape(-1, 1)])
    return solution_set(M, rhs)


#: (3.4)-(3.7): slug -> the rank equality's name in :meth:`numeric.dqsys.Theorem32.rank_conditions`.
RANKS = {
    "3.4a": "(3.4) r[A0 B0] = r(A0)",
    "3.4b": "(3.4) r[C0; D0] = r(C0)",
    "3.5a": "(3.5) r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]",
    "3.5b": "(3.5) r[A0, A1 D0 - B1 C0] = r(A0)",
    "3.6a": "(3.6) r[C0; B0 C1 - A0 D1] = r(C0)",
    "3.6b": "(3.6) r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]",
    "3.7": RANK_37,
}
#: Statement (3): the equations (3.2) and the rank equalities.
STATEMENT3 = {"3.2a": THM32_CONDITIONS["a0d0"], "3.2b": THM32_CONDITIONS["a0d1"], **RANKS}
#: Elements of (3) implied by the others (claim dqsys:thm3.2/redundant-ranks).
RANKS_REDUNDANT = ("3.4a", "3.4b", "3.5b", "3.6a")
STATEMENT3_INDEPENDENT = tuple(s for s in STATEMENT3 if s not in RANKS_REDUNDANT)


def _instance(rng, tally):
    kind = tally.cycle(THM32_KINDS)
    return kind, theorem32_instance(rng, kind)


def _record(kind, A, B, C, D) -> dict:
    return {"kind": kind, "sizes": {"m": A.shape[0], "n": A.shape[1], "k": C.shape[0], "l": C.shape[1]},
            **matrices_record(A=A, B=B, C=C, D=D)}


def _statement2(t, drop: str | None = None, replace=None) -> dict[str, bool]:
    """(2) as a dict slug -> truth, with ``drop`` removed and ``replace(t)`` (slug -> truth) substituted."""
    mc = t.matrix_conditions()
    out = {slug: mc[name] for slug, name in THM32_CONDITIONS.items()}
    if replace is not None:
        out.update(replace(t))
    out.pop(drop, None)
    return out


def _statement3(t, drop: str | None = None, replace=None) -> dict[str, bool]:
    mc, rc = t.matrix_conditions(), t.rank_conditions()
    out = {slug: (mc[name] if slug.startswith("3.2") else rc[name][0] == rc[name][1]) for slug, name in STATEMENT3.items()}
    if replace is not None:
        out.update(replace(t))
    out.pop(drop, None)
    return out


def _real_kind(conditions: dict[str, bool], consistent: bool) -> str:
    down = [s for s in THM32_CONDITIONS if not conditions[THM32_CONDITIONS[s]]]
    if consistent:
        return "consistent"
    if len(down) == 1:
        return f"only {THM32_CONDITIONS[down[0]]} fails"
    return "inconsistent, several fail" if down else "inconsistent, none fails"


# mutations of single conditions ----------------------------------------------------------------------

def _flip_a1d0(t) -> dict[str, bool]:
    """(3.2b) with the sign of A1 D0 flipped: A0 D1 - B0 C1 = B1 C0 + A1 D0."""
    p = t.parts
    return {"a0d1": (p["A0"] @ p["D1"] - p["B0"] @ p["C1"] - p["B1"] @ p["C0"] - p["A1"] @ p["D0"]).is_zero()}


def _flip_b0c1(t) -> dict[str, bool]:
    """(3.2b) with the sign of B0 C1 flipped: A0 D1 + B0 C1 = B1 C0 - A1 D0."""
    p = t.parts
    return {"a0d1": (p["A0"] @ p["D1"] + p["B0"] @ p["C1"] - p["B1"] @ p["C0"] + p["A1"] @ p["D0"]).is_zero()}


def _conjugate_ra0b0(t) -> dict[str, bool]:
    """(3.1) R_A0 B0 = 0 read with the conjugate (overline) of A0: R_{conj(A0)} B0 = 0."""
    p = t.parts
    return {"ra0b0": (R(p["A0"].conjugate()) @ p["B0"]).is_zero()}


def _flip_37(t) -> dict[str, bool]:
    """(3.7) with B1 C0 + A1 D0 in place of B1 C0 - A1 D0 (top right block)."""
    p = t.parts
    A0, A1, B0, B1, C0, C1, D0, D1 = (p[k] for k in ("A0", "A1", "B0", "B1", "C0", "C1", "D0", "D1"))
    m, n = A0.shape
    k, l = C0.shape
    Z = QMatrix.zeros
    left = rank(QMatrix.block([[B1 @ C1 - A1 @ D1, A0, B1 @ C0 + A1 @ D0], [C0, Z(k, n), Z(k, l)],
                               [B0 @ C1 - A0 @ D1, Z(m, n), Z(m, l)]]))
    return {"3.7": left == rank(A0) + rank(C0)}


_REPLACE = {"flip-a1d0": _flip_a1d0, "flip-b0c1": _flip_b0c1, "conjugate-ra0b0": _conjugate_ra0b0,
            "flip-37": _flip_37}


# (1) <=> (2) ------------------------------------------------------------------------------------------

def _thm32_12(drop: str | None = None, replace: str | None = None):
    def sample(rng, tally):
        kind, (A, B, C, D) = _instance(rng, tally)
        truth = system_truth(A, B, C, D)
        t = theorem32(A, B, C, D)
        tally.add(_real_kind(t.matrix_conditions(), truth.consistent))
        two = _statement2(t, drop, _REPLACE.get(replace))
        if not tally.pair("(1) consistent <=> (2)", truth.consistent, all(two.values())):
            return {"part": "(1) <=> (2)", **_record(kind, A, B, C, D), "conditions": t.matrix_conditions(),
                    "consistent (brute force)": truth.consistent,
                    "failing in the statement tested": [s for s, v in two.items() if not v]}
        return None
    return sample


# (2) <=> (3) ------------------------------------------------------------------------------------------

def _thm32_23(drop: str | None = None, replace: str | None = None):
    def sample(rng, tally):
        kind, (A, B, C, D) = _instance(rng, tally)
        t = theorem32(A, B, C, D)
        two = all(_statement2(t).values())
        full3 = _statement3(t)
        down3 = [s for s, v in full3.items() if not v]
        tally.add("(2) holds" if two else "(2) fails")
        tally.add(f"(3): only {down3[0]} fails" if len(down3) == 1 else "(3): all hold" if not down3 else "(3): several fail")
        three = all(_statement3(t, drop, _REPLACE.get(replace)).values())
        if not tally.pair("(2) <=> (3)", two, three):
            return {"part": "(2) <=> (3)", **_record(kind, A, B, C, D), "(2)": two, "(3)": three,
                    "rank_conditions": {k: list(v) for k, v in t.rank_conditions().items()}}
        return None
    return sample


# proof steps: each condition with its rank form ----------------------------------------------------------

#: (matrix condition slug, rank equality slug) as the proof pairs them.
PAIRS = (("ra0b0", "3.4a"), ("d0lc0", "3.4b"), ("ra2c2", "3.5a"), ("c2lb2", "3.5b"), ("ra3c3", "3.6a"),
         ("c3lb3", "3.6b"), ("ra00", "3.7"))
#: The setting the proof argues in: (3.1) and (3.2), for every pair of (3.3).
PRINTED_SETTINGS = {"ra0b0": "always", "d0lc0": "always", "ra2c2": "(3.1), (3.2)", "c2lb2": "(3.1), (3.2)",
                    "ra3c3": "(3.1), (3.2)", "c3lb3": "(3.1), (3.2)", "ra00": "(3.1), (3.2)"}
#: The corrected claim: C2 L_B2 and R_A3 C3 always hold under (3.1), (3.2), so their pairs are tested
#: where both sides can fail, under (3.1) and (3.2a) alone; (3.7) needs the other four of (3.3).
CORRECTED_SETTINGS = {**PRINTED_SETTINGS, "c2lb2": "(3.1), (3.2a)", "ra3c3": "(3.1), (3.2a)",
                      "ra00": "(3.1), (3.2), the rest of (3.3)"}


def _in_setting(setting: str, mc: dict[str, bool]) -> bool:
    c = {s: mc[n] for s, n in THM32_CONDITIONS.items()}
    base = c["ra0b0"] and c["d0lc0"]
    return {"always": True,
            "(3.1), (3.2a)": base and c["a0d0"],
            "(3.1), (3.2)": base and c["a0d0"] and c["a0d1"],
            "(3.1), (3.2), the rest of (3.3)": base and c["a0d0"] and c["a0d1"] and c["ra2c2"] and c["c2lb2"]
            and c["ra3c3"] and c["c3lb3"]}[setting]


def _pair_name(matrix_slug: str, rank_slug: str) -> str:
    return f"{THM32_CONDITIONS[matrix_slug].split(' ', 1)[1]} <=> {RANKS[rank_slug]}"


def _thm32_steps(settings: dict[str, str], change: dict[str, str] | None = None):
    """Each pair of the proof on the instances of its setting (``change`` overrides settings: mutants)."""
    settings = {**settings, **(change or {})}

    def sample(rng, tally):
        kind, (A, B, C, D) = _instance(rng, tally)
        t = theorem32(A, B, C, D)
        mc, rc = t.matrix_conditions(), t.rank_conditions()
        for matrix_slug, rank_slug in PAIRS:
            if not _in_setting(settings[matrix_slug], mc):
                continue
            left, right = rc[RANKS[rank_slug]]
            holds = mc[THM32_CONDITIONS[matrix_slug]]
            if not tally.pair(_pair_name(matrix_slug, rank_slug), holds, left == right):
                return {"part": f"{THM32_CONDITIONS[matrix_slug]} <=> {RANKS[rank_slug]} "
                                f"(setting: {settings[matrix_slug]})", **_record(kind, A, B, C, D),
                        "matrix condition": holds, "ranks": [left, right],
                        "conditions": mc}
        return None
    return sample


# the general solution (3.8)-(3.10) ----------------------------------------------------------------------

def _formula(t, change: str | None):
    """(3.8)-(3.10) as printed (``change=None``) or with one change (mutants)."""
    if change is None:
        return t.general
    A0, C0 = t.parts["A0"], t.parts["C0"]
    A0p, C0p, LA0, RC0 = pinv(A0), pinv(C0), L(A0), R(C0)
    sign = -1 if change == "flip-x1" else 1

    def general(U1, U2, U3, U4, U5) -> DQMatrix:
        U = t.inner.general(U2, U3, U4, U5)
        X0 = t.X0_particular + LA0 @ U @ RC0
        A11UR = t.A11 @ U @ RC0
        X1 = (A0p @ (t.B11 + A11UR if sign < 0 else t.B11 - A11UR) + LA0 @ (t.D11 - LA0 @ U @ t.C11) @ C0p)
        if change != "drop-u1":
            X1 = X1 + LA0 @ U1 @ RC0
        return DQMatrix.from_parts(X0, X1)
    return general


def _thm32_formula(change: str | None = None):
    def sample(rng, tally):
        kind = tally.cycle(("consistent", "consistent, A0 and C0 deficient"))
        A, B, C, D = theorem32_instance(rng, kind)
        truth = system_truth(A, B, C, D)
        t = theorem32(A, B, C, D)
        deficient = rank(A.standard) < min(A.shape) or rank(C.standard) < min(C.shape)
        tally.add("rank-deficient A0 or C0" if deficient else "full-rank A0 and C0")
        record = _record(kind, A, B, C, D)
        general = _formula(t, change)
        Us = [random_q(rng, s) for s in t.parameter_shapes()]
        X = general(*Us)
        if not ((A @ X).exactly_equals(B) and (X @ C).exactly_equals(D)):
            return {"part": "(3.8)-(3.10) solve the system", **record}
        image = image_dimension(general, t.parameter_shapes())
        tally.add("formula reaches the solution set" if image == truth.dimension else "formula misses part")
        if image != truth.dimension:
            return {"part": "(3.8)-(3.10) reach the whole solution set", **record,
                    "formula_image_dimension": image, "solution_set_dimension (brute force)": truth.dimension}
        return None
    return sample


# redundant conditions ----------------------------------------------------------------------------------

def _redundant_33(rng, tally):
    """(3.1) and (3.2) imply C2 L_B2 = 0 and R_A3 C3 = 0."""
    kind, (A, B, C, D) = _instance(rng, tally)
    mc = theorem32(A, B, C, D).matrix_conditions()
    c = {s: mc[n] for s, n in THM32_CONDITIONS.items()}
    setting = c["ra0b0"] and c["d0lc0"] and c["a0d0"] and c["a0d1"]
    if setting:
        tally.add("(3.1), (3.2) hold")
    for slug in ("c2lb2", "ra3c3"):
        if setting and not c[slug]:
            return {"part": f"(3.1), (3.2) => {THM32_CONDITIONS[slug]}", **_record(kind, A, B, C, D), "conditions": mc}
        if not c[slug]:
            tally.add(f"{THM32_CONDITIONS[slug]} fails, (3.1) or (3.2) fails")
    return None


#: (hypotheses, conclusion) among the slugs of (3): each conclusion follows from its hypotheses.
RANK_IMPLICATIONS = ((("3.5a",), "3.4a"), (("3.6b",), "3.4b"), (("3.2b", "3.4a"), "3.5b"), (("3.2b", "3.4b"), "3.6a"))


def _implication_name(hypotheses, conclusion) -> str:
    return f"{' and '.join(hypotheses)} => {conclusion}"


def _redundant_ranks(rng, tally):
    kind, (A, B, C, D) = _instance(rng, tally)
    three = _statement3(theorem32(A, B, C, D))
    for hypotheses, conclusion in RANK_IMPLICATIONS:
        name = _implication_name(hypotheses, conclusion)
        if all(three[h] for h in hypotheses):
            tally.add(f"{name}: hypotheses hold")
            if not three[conclusion]:
                return {"part": name, **_record(kind, A, B, C, D), "(3)": three}
        if not three[conclusion]:
            tally.add(f"{name}: conclusion fails")
    return None


def _theorem32() -> list[Claim]:
    hyp = ("A in DQ^{m x n}, B in DQ^{m x k}, C in DQ^{k x l}, D in DQ^{n x l}",)
    uses = ("dqsys:thm2.4", "dqsys:lem2.3", "dqsys:lem3.1")
    describe = (f"sizes 1..3, A0 and C0 of chosen rank, instance i of kind THM32_KINDS[i mod {len(THM32_KINDS)}]: "
                + ", ".join(THM32_KINDS))
    only = tuple(f"only {THM32_CONDITIONS[s]} fails" for s in THM32_INDEPENDENT)
    one_two = sampled("against the real linear system in all 8nk unknowns",
                      "brute force (exact RREF) against (2), on instances failing each condition alone",
                      _thm32_12, 45, 15, "dqsys:thm3.2/(1)<=>(2)", describe,
                      required_kinds=("consistent", *only), required_pairs=("(1) consistent <=> (2)",))
    two_three = sampled("jointly", "(2) against (3), on instances failing each element of (3) alone",
                        _thm32_23, 45, 15, "dqsys:thm3.2/(2)<=>(3)", describe,
                        required_kinds=("(2) holds", "(2) fails",
                                        *(f"(3): only {s} fails" for s in STATEMENT3_INDEPENDENT)),
                        required_pairs=("(2) <=> (3)",))
    steps = sampled("pair by pair", "each pair in the proof's setting", lambda: _thm32_steps(PRINTED_SETTINGS),
                    30, 15, "dqsys:thm3.2/steps", describe)
    steps_corrected = sampled("pair by pair, (3.7) jointly", "each pair in the setting it needs",
                              lambda **change: _thm32_steps(CORRECTED_SETTINGS, change or None),
                              30, 15, "dqsys:thm3.2/steps", describe,
                              required_pairs=tuple(_pair_name(*p) for p in PAIRS))
    formula = sampled("solves, and reaches the whole solution set", "image dimension against brute force",
                      _thm32_formula, 20, 6, "dqsys:thm3.2/formula",
                      "consistent instances (kinds consistent and 'consistent, A0 and C0 deficient' alternately), "
                      "sizes 1..3, random U, U1..U5; image dimension of the formula against the brute-force solution set", required_kinds=("rank-deficient A0 or C0",))
    redundant33 = sampled("on every kind of instance", "(3.1), (3.2) => C2 L_B2 = 0 and R_A3 C3 = 0",
                          lambda: _redundant_33, 30, 15, "dqsys:thm3.2/redundant-c2lb2-ra3c3", describe,
                          required_kinds=("(3.1), (3.2) hold", f"{THM32_CONDITIONS['c2lb2']} fails, (3.1) or (3.2) fails",
                                          f"{THM32_CONDITIONS['ra3c3']} fails, (3.1) or (3.2) fails"))
    redundant_ranks = sampled("on every kind of instance", "the four implications among the elements of (3)",
                              lambda: _redundant_ranks, 30, 15, "dqsys:thm3.2/redundant-ranks", describe,
                              required_kinds=tuple(f"{_implication_name(h, c)}: {what}" for h, c in RANK_IMPLICATIONS
                                                   for what in ("hypotheses hold", "conclusion fails")))

    drops12 = tuple(mutant(f"drop-{s}", "drop-condition", f"(2) without {THM32_CONDITIONS[s]}", one_two, drop=s)
                    for s in THM32_INDEPENDENT)
    signs12 = (mutant("flip-sign-a1d0", "flip-sign", "(3.2b) printed as A0 D1 - B0 C1 = B1 C0 + A1 D0", one_two,
                      replace="flip-a1d0"),
               mutant("flip-sign-b0c1", "flip-sign", "(3.2b) printed as A0 D1 + B0 C1 = B1 C0 - A1 D0", one_two,
                      replace="flip-b0c1"),
               mutant("conjugate-a0", "conjugation", "(3.1) read as R_{conj(A0)} B0 = 0 (an overline on A0)", one_two,
                      replace="conjugate-ra0b0"))
    drops23 = tuple(mutant(f"drop-{s}", "drop-condition", f"(3) without {STATEMENT3[s]}", two_three, drop=s)
                    for s in STATEMENT3_INDEPENDENT)
    signs23 = (mutant("flip-sign-3.7", "flip-sign", "(3.7) with B1 C0 + A1 D0 in place of B1 C0 - A1 D0", two_three,
                      replace="flip-37"),)
    steps_mutants = (
        mutant("drop-joint-hypothesis", "drop-condition",
               "R_A00 C00 L_B00 = 0 <=> (3.7) under (3.1), (3.2) alone, without the other four of (3.3)",
               steps_corrected, ra00="(3.1), (3.2)"),
        *(mutant(f"drop-setting-{s}", "drop-condition",
                 f"{THM32_CONDITIONS[s].split(' ', 1)[1]} <=> its rank equality on every instance, outside its setting",
                 steps_corrected, **{s: "always"}) for s in ("ra2c2", "c2lb2", "ra3c3", "c3lb3")),
    )
    formula_mutants = (
        mutant("flip-sign-x1", "flip-sign", "(3.9) with B11 + A11 U R_C0 in place of B11 - A11 U R_C0", formula,
               change="flip-x1"),
        mutant("drop-term-u1", "drop-condition", "(3.9) without the term L_A0 U1 R_C0", formula, change="drop-u1"),
    )
    redundancy_note = ("Redundant, so not mutants: dropping C2 L_B2 = 0 or R_A3 C3 = 0 leaves a true statement "
                       "(claim dqsys:thm3.2/redundant-c2lb2-ra3c3).")
    return [
        Claim(id="dqsys:thm3.2/(1)<=>(2)", title="Theorem 3.2 (1) <=> (2): consistency and (3.1)-(3.3)",
              statement=r"$(AX,XC)=(B,D)$ is consistent iff (3.1) $R_{A_0}B_0=0$, $D_0L_{C_0}=0$; (3.2) $A_0D_0="
                        r"B_0C_0$, $A_0D_1-B_0C_1=B_1C_0-A_1D_0$; (3.3) $R_{A_2}C_2=0,\dots,R_{A_{00}}C_{00}L_{B_{00}}=0$.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses, checks=(one_two(),),
              mutants=(*drops12, *signs12),
              reading="Every condition that can fail alone is made to fail alone, by a construction that keeps the "
                      "other eight (proofs/papers/dqsys/instances.py, THM32_KINDS); the tally records what each "
                      "instance really was, and both sides of (1) <=> (2) must be seen true and false. "
                      + redundancy_note),
        Claim(id="dqsys:thm3.2/(2)<=>(3)", title="Theorem 3.2 (2) <=> (3): the rank conditions (3.4)-(3.7)",
              statement=r"(2) holds iff (3.2) and the rank equalities (3.4)-(3.7) hold.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses, checks=(two_three(),),
              mutants=(*drops23, *signs23),
              reading="(3) is read as (3.2a), (3.2b) and the seven rank equalities. Dropping (3.4a), (3.4b), (3.5b) "
                      "or (3.6a) leaves a true statement (claim dqsys:thm3.2/redundant-ranks), so those are not "
                      "mutants; dropping any other element is."),
        Claim(id="dqsys:thm3.2/proof-steps", title="Theorem 3.2, proof of (2) <=> (3): each condition with its rank form",
              statement=r"The proof argues (3.1) $\Leftrightarrow$ (3.4) and each condition of (3.3) $\Leftrightarrow$ its "
                        r"rank equality in (3.5)-(3.7) one by one, assuming (3.1) and (3.2).",
              expected=Verdict.REFUTED, hypotheses=hyp, uses=uses, checks=(steps(),),
              reading="Each pair is tested on its own, in the proof's setting ((3.1) and (3.2) hold) for the "
                      "(3.3) pairs, and on every instance for the (3.1) pairs. The joint equivalence (2) <=> (3) "
                      "is a separate claim and holds. The kind 'break ra2c2, (3.7) fails' is the constructed "
                      "counterexample: only R_A2 C2 = 0 fails, so R_A00 C00 L_B00 = 0 holds while (3.7) fails."),
        Claim(id="dqsys:thm3.2/proof-steps/corrected",
              title="Theorem 3.2, proof steps, corrected: each pair in the setting it needs; (3.7) only jointly",
              statement=r"(3.1) $\Leftrightarrow$ (3.4) pair by pair; given (3.1), (3.2): $R_{A_2}C_2=0\Leftrightarrow$ "
                        r"(3.5a), $C_3L_{B_3}=0\Leftrightarrow$ (3.6b); given (3.1), $A_0D_0=B_0C_0$: "
                        r"$C_2L_{B_2}=0\Leftrightarrow$ (3.5b), $R_{A_3}C_3=0\Leftrightarrow$ (3.6a); given (3.1), (3.2) "
                        r"and the other four conditions of (3.3), $R_{A_{00}}C_{00}L_{B_{00}}=0\Leftrightarrow$ (3.7).",
              form="corrected", expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses, checks=(steps_corrected(),),
              mutants=steps_mutants,
              reading="Under (3.1) and (3.2) both sides of C2 L_B2 = 0 <=> (3.5b) and of R_A3 C3 = 0 <=> (3.6a) "
                      "always hold (claims dqsys:thm3.2/redundant-*), so these two pairs are tested in the wider "
                      "setting (3.1), (3.2a), where both sides can fail. Every pair must have had both sides seen "
                      "true and false."),
        Claim(id="dqsys:thm3.2/(3.8)-(3.10)", title="Theorem 3.2: the general solution (3.8)-(3.10)",
              statement=r"$X=X_0+X_1\epsilon$ with (3.8) $X_0=A_0^\dagger B_0+L_{A_0}D_0C_0^\dagger+L_{A_0}UR_{C_0}$, "
                        r"(3.9) $X_1=\dots$, (3.10) $U=\Phi+\dots$ is the general solution.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses, checks=(formula(),), mutants=formula_mutants),
        Claim(id="dqsys:thm3.2/redundant-c2lb2-ra3c3",
              title="Theorem 3.2: (3.1) and (3.2) imply C2 L_B2 = 0 and R_A3 C3 = 0",
              statement=r"If (3.1) and (3.2) hold, then $C_2L_{B_2}=0$ and $R_{A_3}C_3=0$: two of the five "
                        r"conditions (3.3) are redundant in (2).",
              form="derived", expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses, checks=(redundant33(),),
              reading="Found by mutation: the mutants dropping these from (2) survived. By hand: with D0 L_C0 = 0 and "
                      "A0 D0 = B0 C0, X0' C0 = D0, so C2 L_B2 = R_A0 B11 C0 C0^+ = R_A0 (B1 C0 - A1 D0) C0^+ "
                      "= R_A0 (A0 D1 - B0 C1) C0^+ = 0 by (3.2b) and R_A0 B0 = 0; the mirror argument gives "
                      "R_A3 C3 = A0^+ (A0 D1 - B0 C1) L_C0 = A0^+ (B1 C0 - A1 D0) L_C0 = 0. C3 L_B3 = 0 is not "
                      "redundant (mutant dqsys:thm3.2/(1)<=>(2)~drop-c3lb3). The check also requires instances "
                      "where each fails, with (3.1) or (3.2) failing."),
        Claim(id="dqsys:thm3.2/redundant-ranks",
              title="Theorem 3.2: (3.4a), (3.4b), (3.5b), (3.6a) follow from the rest of (3)",
              statement=r"(3.5a) $\Rightarrow$ (3.4a); (3.6b) $\Rightarrow$ (3.4b); (3.2b) and (3.4a) $\Rightarrow$ "
                        r"(3.5b); (3.2b) and (3.4b) $\Rightarrow$ (3.6a).",
              form="derived", expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses, checks=(redundant_ranks(),),
              reading="Found by mutation: the mutants dropping these from (3) survived. By hand: (3.5a) puts "
                      "[B1; B0] in the column space of [A0 A1; 0 A0], so B0 = A0 v; (3.6b) is its mirror image; "
                      "under (3.2b), A1 D0 - B1 C0 = B0 C1 - A0 D1, which lies in the column space of A0 when B0 "
                      "does (and in the row space of C0 when D0 does). Each implication needs instances where its "
                      "hypotheses hold and where its conclusion fails."),
        Claim(id="dqsys:thm3.2", title="Theorem 3.2: solvability and general solution of (AX, XC) = (B, D)",
              statement=r"(1) $\Leftrightarrow$ (2) $\Leftrightarrow$ (3), and the general solution (3.8)-(3.10).",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              parts=("dqsys:thm3.2/(1)<=>(2)", "dqsys:thm3.2/(2)<=>(3)", "dqsys:thm3.2/(3.8)-(3.10)")),
    ]


def claims() -> list[Claim]:
    return [*_theorem32()]
