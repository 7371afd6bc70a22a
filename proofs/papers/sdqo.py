"""Paper sdqo: L. Qi, "Standard dual quaternion optimization and its application in hand-eye
calibration" (2022) (``../shared/papers/002_b9cadaf629cca398.txt``).

The claims live in topic modules: :mod:`.sdqo_symbolic` (identities among formulas (4)-(8)),
:mod:`.sdqo_optimization` (Proposition 3.1, Theorem 4.1 on finite models), and, where checks
have not landed yet, registered statements with verdict NOT_CHECKED.  The paper cites a
"Theorem 2.3" that it does not contain; :func:`_xref` records that as a finding.
"""
from __future__ import annotations

import re

from ..model import Check, CheckContext, CheckResult, Claim, Verdict
from ._pending import pending_claim

NUMBERED_STATEMENTS = (
    "thm2.1", "thm2.2", "prop3.1", "thm3.2", "cor3.3", "cor3.4", "thm3.5", "thm3.6", "thm4.1",
)

_PAPER = "002_b9cadaf629cca398.txt"
_KIND = {"Theorem": "thm", "Corollary": "cor", "Proposition": "prop", "Lemma": "lem", "Definition": "def"}

_PENDING = {
    "thm2.1": ("Theorem 2.1", r"Eigendecomposition $\hat\Sigma = \hat U^{*}\hat A\hat U$ of a dual quaternion Hermitian matrix"),
    "thm2.2": ("Theorem 2.2", r"A Hermitian $\hat A$ has exactly $n$ dual number eigenvalues; PSD/PD iff they are nonnegative/positive and appreciable"),
    "thm3.2": ("Theorem 3.2", r"Sum, product, minimum and maximum of standard dual quaternion functions are standard"),
    "cor3.3": ("Corollary 3.3", r"The same for $m$ functions"),
    "cor3.4": ("Corollary 3.4", r"$(\hat f)^m$ is standard"),
    "thm3.5": ("Theorem 3.5", r"Logarithm and exponential of a standard unit dual quaternion function are standard"),
    "thm3.6": ("Theorem 3.6", r"Composition of standard unit dual quaternion functions is standard"),
}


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
    from . import sdqo_optimization, sdqo_symbolic

    xref = Claim(id="sdqo:sec3/cross-references", title="Section 3: cross-references point at existing statements",
                 statement=r"The k-th eigenvalue is a standard function ``by Theorem 2.3''.",
                 expected=Verdict.REFUTED,
                 reading="The paper has Theorems 2.1 and 2.2 only; the mathematical claim itself (the k-th eigenvalue "
                         "is standard) follows from Theorem 2.1 and is checked on its own.",
                 checks=(Check("citations resolve", "exact", _xref),))
    pending = [pending_claim(f"sdqo:{label}", title, statement, 5) for label, (title, statement) in _PENDING.items()]
    return [*sdqo_symbolic.claims(), *pending, *sdqo_symbolic.power_claims(), *sdqo_optimization.claims(), xref]
