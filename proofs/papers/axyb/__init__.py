"""Paper ``axyb``: Zhang, Li, Tao, Wang, "Solving dual quaternion matrix equation AX - YB = C".

Topic modules: :mod:`.representations` (Section 2: psi, psi^c, the semi-tensor product, V_r/V_c),
:mod:`.theorems` (Problems 1.1-1.2 and Section 3: H-representations, Theorems 3.4-3.6),
:mod:`.algorithms` (Section 4: Algorithms 4.1 and 4.3 in every tier), :mod:`.examples`
(Examples 4.2 and 4.4, with their mutants), :mod:`.instances` (the instance generators they share),
:mod:`.mutants` (the mutants of every other statement, attached to the claims here).
"""
from __future__ import annotations

from dqverify.proofs.authoring import Claim

from . import algorithms, examples, mutants, provenance, representations, theorems

__all__ = ["NUMBERED_STATEMENTS", "claims"]

NUMBERED_STATEMENTS = (
    "prob1.1", "prob1.2", "def2.1", "thm2.2", "thm2.3", "def2.4", "lem2.5", "def2.6", "lem2.7",
    "lem2.8", "lem2.9", "def3.1", "lem3.2", "def3.3", "thm3.4", "thm3.5", "thm3.6", "alg4.1",
    "ex4.2", "alg4.3", "ex4.4",
)


def claims() -> list[Claim]:
    everything = [*representations.claims(), *theorems.claims(), *algorithms.claims(), *examples.claims()]
    order = {label: index for index, label in enumerate(NUMBERED_STATEMENTS)}
    everything.sort(key=lambda c: order[c.label])           # stable: parts keep their order
    return provenance.annotate(mutants.attach(everything))
