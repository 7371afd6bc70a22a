"""Paper sdqo: L. Qi, "Standard dual quaternion optimization and its application in hand-eye
calibration" (2022) (``../shared/papers/002_b9cadaf629cca398.txt``).

The claims live in topic modules: :mod:`.algebra` (identities among formulas (4)-(8) and the power function),
:mod:`.functions` (formulas (1)-(11), Theorems 2.1-3.6 in the mp tier),
:mod:`.optimization` (Proposition 3.1, Theorem 4.1 on finite models),
:mod:`.handeye` (Section 5), :mod:`.families` (random standard functions for the universal
statements) and :mod:`.mutants` (the mutants of every statement, attached to the claims here).  The paper cites a
"Theorem 2.3" that it does not contain; :func:`_xref` records that as a finding.
"""
from __future__ import annotations

import re

from dqverify.proofs.authoring import Check, CheckContext, CheckResult, Claim, Verdict

from . import algebra, functions, handeye, mutants, optimization, provenance

NUMBERED_STATEMENTS = (
    "thm2.1", "thm2.2", "prop3.1", "thm3.2", "cor3.3", "cor3.4", "thm3.5", "thm3.6", "thm4.1",
)

_PAPER = "002_b9cadaf629cca398.txt"
_KIND = {"Theorem": "thm", "Corollary": "cor", "Proposition": "prop", "Lemma": "lem", "Definition": "def"}



#: Every in-paper citation of a numbered statement (label -> the sentence citing it), read off
#: the OCR text once; ``citations_in_text`` re-derives it and a test compares the two.
CITATIONS = {
    "thm2.3": "By Theorem 2.3, this is also a standard dual quaternion function.",
}


def citations_in_text(text: str) -> set[str]:
    """Labels of 'Theorem N.M' etc. cited in the text, excluding statements of other works ('of [18]')
    and the statements' own headers."""
    found = set()
    for match in re.finditer(r"\b(Theorem|Corollary|Proposition|Lemma|Definition) (\d+\.\d+)(\.?)(\s+of\s+\[)?", text):
        kind, number, header_dot, external = match.groups()
        if external or header_dot:
            continue
        found.add(_KIND[kind] + number)
    return found


def _xref(context: CheckContext) -> CheckResult:
    """Every numbered statement the paper cites must exist in the paper."""
    missing = sorted(set(CITATIONS) - set(NUMBERED_STATEMENTS))
    evidence = {"cited": sorted(CITATIONS), "numbered statements": list(NUMBERED_STATEMENTS)}
    scope = f"every in-paper citation of a numbered statement ({len(CITATIONS)} distinct)"
    if missing:
        return CheckResult("refuted", scope, "exact", evidence,
                           {"dangling": missing, "where": [CITATIONS[m] for m in missing]}, len(CITATIONS),
                           f"cites {', '.join(missing)}, which the paper does not contain")
    return CheckResult("proved", scope, "exact", evidence, None, len(CITATIONS))


def claims() -> list[Claim]:
    xref = Claim(id="sdqo:sec3/cross-references", title="Section 3: cross-references point at existing statements",
                 statement=r"The k-th eigenvalue is a standard function ``by Theorem 2.3''.",
                 expected=Verdict.REFUTED,
                 reading="The paper has Theorems 2.1 and 2.2 only; the mathematical claim itself (the k-th eigenvalue "
                         "is standard) follows from Theorem 2.1 and is checked on its own.",
                 checks=(Check("citations resolve", "exact", _xref),))
    return provenance.annotate(mutants.attach([*algebra.claims(), *functions.claims(), *algebra.power_claims(),
                                               *optimization.claims(), xref, *handeye.claims()]))
