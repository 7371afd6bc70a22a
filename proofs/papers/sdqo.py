"""Paper sdqo: L. Qi, "Standard dual quaternion optimization and its application in hand-eye
calibration" (2022) (``../shared/papers/002_b9cadaf629cca398.txt``).

Every numbered statement is registered; the checks land with issue #5.  The paper's
Section 3 cites "Theorem 2.3", which the paper does not contain; issue #5 records it.
"""
from __future__ import annotations

from ..model import Claim
from ._pending import pending_claim

NUMBERED_STATEMENTS = (
    "thm2.1", "thm2.2", "prop3.1", "thm3.2", "cor3.3", "cor3.4", "thm3.5", "thm3.6", "thm4.1",
)

_TITLES = {
    "thm2.1": ("Theorem 2.1", r"Eigendecomposition $\hat\Sigma = \hat U^{*}\hat A\hat U$ of a dual quaternion Hermitian matrix"),
    "thm2.2": ("Theorem 2.2", r"A Hermitian $\hat A$ has exactly $n$ dual number eigenvalues; PSD/PD iff they are nonnegative/positive and appreciable"),
    "prop3.1": ("Proposition 3.1", r"A global optimum of SDQO (15) gives global optima of QOPI (16) and QOPII (17)"),
    "thm3.2": ("Theorem 3.2", r"Sum, product, minimum and maximum of standard dual quaternion functions are standard"),
    "cor3.3": ("Corollary 3.3", r"The same for $m$ functions"),
    "cor3.4": ("Corollary 3.4", r"$(\hat f)^m$ is standard"),
    "thm3.5": ("Theorem 3.5", r"Logarithm and exponential of a standard unit dual quaternion function are standard"),
    "thm3.6": ("Theorem 3.6", r"Composition of standard unit dual quaternion functions is standard"),
    "thm4.1": ("Theorem 4.1", r"Two-stage solution of the equality constrained SDQO (19) via (20) and (21)"),
}


def claims() -> list[Claim]:
    return [pending_claim(f"sdqo:{label}", title, statement, 5) for label, (title, statement) in _TITLES.items()]
