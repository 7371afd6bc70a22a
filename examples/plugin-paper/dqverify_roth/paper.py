"""The claims of paper ``roth`` (``paper.md`` beside this package), written only against the
documented API: ``import dqverify`` and ``dqverify.authoring``.

This file is self-contained, so it also works without installing anything:
``dqverify check --papers-from dqverify_roth/paper.py``.

* ``roth:lem1`` (PROVED): the block identity behind the easy direction of Theorem 1, with generic
  real symbols on a grid of sizes;
* ``roth:thm1`` (CONFIRMED): Roth's criterion for AX - YB = C, against the exact solution set
  of the real linear system (brute force), on rank-deficient instances, both sides of the
  equivalence seen true and false; its mutant (the block without B) must be REFUTED;
* ``roth:thm2`` (REFUTED): the same rank criterion for AX - XB = C, as printed; the
  counterexample is a seeded instance that replays;
* ``roth:thm2/corrected`` (CONFIRMED): what survives, the direction "solvable => rank equality".
"""
from __future__ import annotations

import sympy

from dqverify import authoring as dq

KEY = "roth"
TITLE = ("W. E. Roth, \"The equations AX - YB = C and AX - XB = C in matrices\", Proc. Amer. Math. Soc. 3 "
         "(1952), read over the quaternions: the dqverify plugin example (examples/plugin-paper/paper.md)")
NUMBERED_STATEMENTS = ("lem1", "thm1", "thm2")
PAPER = "paper.md"


# --- Lemma 1: a symbolic identity ---------------------------------------------------------------

def _block(rows):
    """A symbolic quaternion block matrix, component by component."""
    return dq.SymbolicQMatrix.from_components(
        sympy.ImmutableMatrix(sympy.Matrix.vstack(*[sympy.Matrix.hstack(*[b.components[c] for b in row])
                                                    for row in rows]))
        for c in range(4))


def _lemma1(sizes):
    m, n, p, q = sizes
    Q = dq.SymbolicQMatrix
    A, B = Q.generic("a", m, n), Q.generic("b", p, q)
    X, Y = Q.generic("x", n, q), Q.generic("y", m, p)
    C = A @ X - Y @ B
    left = _block([[Q.identity(m), Y], [Q.zeros(p, m), Q.identity(p)]])
    right = _block([[Q.identity(n), -X], [Q.zeros(q, n), Q.identity(q)]])
    middle = _block([[A, C], [Q.zeros(p, n), B]])
    target = _block([[A, Q.zeros(m, q)], [Q.zeros(p, n), B]])
    return dq.SymbolicCase({"A": A, "B": B, "X": X, "Y": Y},
                           [("[[I, Y], [0, I]] [[A, C], [0, B]] [[I, -X], [0, I]] = diag(A, B)",
                             left @ middle @ right, target)])


# --- instances -----------------------------------------------------------------------------------

def _rank(rng, m, n):
    """A rank for an m x n matrix, below full three times in four (where criteria break)."""
    top = min(m, n)
    return int(rng.integers(0, top)) if top and rng.integers(0, 4) else top


def _two_sided(rng, tally):
    """A, B rank-deficient on purpose; C = AX - YB (``consistent``) or random (``random``)."""
    kind = tally.cycle(("consistent", "random"))
    m, n, p, q = (int(v) for v in rng.integers(1, 4, size=4))
    A, B = dq.low_rank_q(rng, m, n, _rank(rng, m, n)), dq.low_rank_q(rng, p, q, _rank(rng, p, q))
    if kind == "consistent":
        C = A @ dq.random_q(rng, n, q) - dq.random_q(rng, m, p) @ B
    else:
        C = dq.random_q(rng, m, q)
    tally.add(kind)
    return A, B, C


def _one_sided(rng, tally):
    """Square A, B; C = AX - XB (``consistent``), B = A with C = AX1 - X2A (``shared``), or random."""
    kind = tally.cycle(("shared", "consistent", "random"))
    m, n = (int(v) for v in rng.integers(1, 3, size=2))
    A = dq.low_rank_q(rng, m, m, _rank(rng, m, m)) if rng.integers(0, 2) else dq.random_q(rng, m, m)
    if kind == "shared":
        B = A
        C = A @ dq.random_q(rng, m, m) - dq.random_q(rng, m, m) @ A
    else:
        B = dq.low_rank_q(rng, n, n, _rank(rng, n, n)) if rng.integers(0, 2) else dq.random_q(rng, n, n)
        if kind == "consistent":
            X = dq.random_q(rng, m, n)
            C = A @ X - X @ B
        else:
            C = dq.random_q(rng, m, n)
    tally.add(kind)
    return A, B, C


def _roth_rank(A, B, C) -> bool:
    """rank [[A, C], [0, B]] = rank A + rank B (exact quaternion ranks)."""
    zero = dq.QMatrix.zeros(B.shape[0], A.shape[1])
    return dq.quaternion_rank(dq.QMatrix.block([[A, C], [zero, B]])) == dq.quaternion_rank(A) + dq.quaternion_rank(B)


def _without_b(A, B, C) -> bool:
    """The mutant's criterion: rank [A C] = rank A (B dropped from the block)."""
    return dq.quaternion_rank(dq.QMatrix.block([[A, C]])) == dq.quaternion_rank(A)


def _record(A, B, C, **more) -> dict:
    return {"A": A.to_rows(), "B": B.to_rows(), "C": C.to_rows(), **more,
            "note": "entries are quaternions [1, i, j, k], exact"}


THM1 = "AX - YB = C is solvable <=> the rank equality"


def _thm1_sample(criterion):
    def sample(rng, tally):
        A, B, C = _two_sided(rng, tally)
        (m, n), (p, q) = A.shape, B.shape
        solvable = dq.is_consistent(lambda X, Y: A @ X - Y @ B, [(n, q), (m, p)], C)
        if not tally.pair(THM1, solvable, criterion(A, B, C)):
            return _record(A, B, C, solvable=solvable, part="the criterion disagrees with the brute force")
        return None
    return sample


def _sylvester(A, B, C) -> bool:
    return dq.is_consistent(lambda X: A @ X - X @ B, [(A.shape[0], B.shape[0])], C)


THM2 = "AX - XB = C is solvable <=> the rank equality"


def _thm2_sample(rng, tally):
    A, B, C = _one_sided(rng, tally)
    solvable, equal = _sylvester(A, B, C), _roth_rank(A, B, C)
    if not tally.pair(THM2, solvable, equal):
        return _record(A, B, C, solvable=solvable, rank_equality=equal,
                       part="the rank equality holds but AX - XB = C has no solution" if equal else
                       "AX - XB = C is solvable but the rank equality fails")
    return None


def _thm2_corrected_sample(rng, tally):
    A, B, C = _one_sided(rng, tally)
    solvable = _sylvester(A, B, C)
    tally.add("solvable" if solvable else "not solvable")
    if solvable and not _roth_rank(A, B, C):
        return _record(A, B, C, part="AX - XB = C is solvable but the rank equality fails")
    return None


# --- the claims ----------------------------------------------------------------------------------

def _thm1_check(criterion=_roth_rank) -> dq.Check:
    return dq.exact_sampled("against brute force", "Roth's criterion against the exact solution set of the real "
                            "system in all 4(nq + mp) unknowns", _thm1_sample(criterion), 60, 20,
                            label="thm1-instances", describe="sizes 1..3, A and B rank-deficient 3 times in 4",
                            required_kinds=("consistent", "random"), required_pairs=(THM1,))


def claims() -> list[dq.Claim]:
    block = r"\operatorname{rank}\begin{bmatrix} A & C \\ 0 & B \end{bmatrix} = \operatorname{rank} A + \operatorname{rank} B"
    return [
        dq.Claim(
            "roth:lem1", "Lemma 1: the block identity for C = AX - YB",
            r"\begin{bmatrix} I & Y \\ 0 & I \end{bmatrix}\begin{bmatrix} A & AX - YB \\ 0 & B \end{bmatrix}"
            r"\begin{bmatrix} I & -X \\ 0 & I \end{bmatrix} = \begin{bmatrix} A & 0 \\ 0 & B \end{bmatrix}",
            dq.Verdict.PROVED,
            (dq.symbolic_identity("block identity", "both sides with generic quaternion symbols", _lemma1,
                                  dq.size_grid((1, 2), 4), [(1, 1, 1, 1), (2, 1, 1, 2)], "m, n, p, q"),),
            source=dq.Source(equation="Lemma 1", lines=(10, 12), file=PAPER)),
        dq.Claim(
            "roth:thm1", "Theorem 1 (Roth): solvability of AX - YB = C by ranks",
            r"\exists X, Y:\ AX - YB = C \iff " + block,
            dq.Verdict.CONFIRMED, (_thm1_check(),), uses=("roth:lem1",),
            hypotheses=("A, B, C quaternion matrices of conforming sizes",),
            mutants=(dq.Mutant("drop-b", "drop-condition", "the criterion rank [A C] = rank A (B dropped)",
                               (_thm1_check(_without_b),)),),
            source=dq.Source(equation="Theorem 1", lines=(14, 17), file=PAPER)),
        dq.Claim(
            "roth:thm2", "Theorem 2: the rank criterion for AX - XB = C (as printed)",
            r"\exists X:\ AX - XB = C \iff " + block,
            dq.Verdict.REFUTED,
            (dq.exact_sampled("against brute force", "the printed criterion against the exact solution set of "
                              "the real system in all 4mn unknowns", _thm2_sample, 60, 20,
                              describe="sizes 1..2; B = A, consistent and random C",
                              required_kinds=("shared", "consistent", "random"), required_pairs=(THM2,)),),
            severity="substantive",
            reading="The printed criterion is Theorem 1's; for one unknown, Roth's criterion is similarity of the "
                    "two block matrices, which the rank equality does not imply.",
            source=dq.Source(equation="Theorem 2", lines=(19, 22), file=PAPER)),
        dq.Claim(
            "roth:thm2/corrected", "Theorem 2, corrected: solvability implies the rank equality",
            r"\exists X:\ AX - XB = C \implies " + block,
            dq.Verdict.CONFIRMED,
            (dq.exact_sampled("against brute force", "solvable instances (by brute force) satisfy the rank equality",
                              _thm2_corrected_sample, 60, 20, label="thm2-corrected",
                              describe="sizes 1..2; B = A, consistent and random C",
                              required_kinds=("solvable",)),),
            form="corrected", uses=("roth:thm1",),
            reading="Only the direction => survives: a solution X gives the solution (X, X) of AX - YB = C.",
            source=dq.Source(equation="Theorem 2", lines=(19, 22), file=PAPER)),
    ]
