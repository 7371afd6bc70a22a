"""Paper dqsys: L.-M. Xie, Q.-W. Wang, "A system of dual quaternion matrix equations with
its applications" (``../shared/papers/001_f8653595ef0559e1.txt``).

Ground truth is brute force: the exact real linear system in all real unknowns, built
column by column from the linear map (:func:`numeric.dqsys.system_matrix`), solved by RREF
over Q (:mod:`proofs.bruteforce`).  Every check tallies its instances by kind.

Findings:

* Corollary 3.5 prints "(1) The matrix equation AX = B is consistent" as equivalent to (2);
  (3.17) is necessary for an eta-Hermitian solution but not for consistency, so the printed
  equivalence fails (A = diag(2, 1), B = [[0, 1], [1, 0]] is a replayable instance).
  ``cor3.5/corrected`` reads (1) as "AX = B has an eta-Hermitian solution".
* The proof of (2) <=> (3) in Theorem 3.2 argues each condition of (3.3) against its rank
  equality one by one.  R_A00 C00 L_B00 = 0 <=> (3.7) fails on its own (on instances where only
  R_A2 C2 = 0 fails, (3.7) fails too); the theorem's joint equivalence holds.
* Redundant conditions, found by mutation (issue #13) and claims of their own: under (3.1) and
  (3.2), C2 L_B2 = 0 and R_A3 C3 = 0 always hold (``thm3.2/redundant-c2lb2-ra3c3``); (3.4a),
  (3.4b), (3.5b), (3.6a) follow from the rest of (3) (``thm3.2/redundant-ranks``); likewise in
  Theorem 2.4 and Corollaries 3.3-3.5.  C3 L_B3 = 0 is *not* redundant: a system with 1 x 2
  matrices A and C fails it alone and is inconsistent (mutant ``thm3.2/(1)<=>(2)~drop-c3lb3``).
"""
from __future__ import annotations

from dqverify.proofs.authoring import Claim

from . import corollaries, definitions, examples, projectors, provenance, quaternion_lemmas, theorem32

__all__ = ["NUMBERED_STATEMENTS", "claims"]

NUMBERED_STATEMENTS = (
    "rem2.1", "def2.1", "def2.2", "prop2.2", "lem2.3", "thm2.4", "lem3.1", "thm3.2",
    "cor3.3", "cor3.4", "cor3.5", "rem3.6", "ex4.1",
)


def claims() -> list[Claim]:
    return provenance.annotate([*projectors.claims(), *definitions.claims(), *quaternion_lemmas.claims(),
                                *theorem32.claims(), *corollaries.claims(), *examples.claims()])
