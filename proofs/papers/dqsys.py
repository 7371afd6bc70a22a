"""Paper dqsys: L.-M. Xie, Q.-W. Wang, "A system of dual quaternion matrix equations with
its applications" (``../shared/papers/001_f8653595ef0559e1.txt``).

Every numbered statement is registered; the checks land with issue #4.
"""
from __future__ import annotations

from ..model import Claim
from ._pending import pending_claim

#: Numbered statements as they appear in the paper (the registry lint compares against this).
NUMBERED_STATEMENTS = (
    "rem2.1", "def2.1", "def2.2", "prop2.2", "lem2.3", "thm2.4", "lem3.1", "thm3.2",
    "cor3.3", "cor3.4", "cor3.5", "rem3.6", "ex4.1",
)

_TITLES = {
    "rem2.1": ("Remark 2.1", r"Remark on dual quaternion notation"),
    "def2.1": ("Definition 2.1", r"Dual quaternion matrices and their standard and infinitesimal parts"),
    "def2.2": ("Definition 2.2", r"$\eta$-Hermitian matrices: $A = A^{\eta*} = -\eta A^{*}\eta$, $\eta\in\{i,j,k\}$"),
    "prop2.2": ("Proposition 2.2", r"Properties of the quaternion Moore--Penrose inverse and its $\eta$-conjugate"),
    "lem2.3": ("Lemma 2.3", r"Solvability of $A X = B$, $X C = D$ over the quaternions"),
    "thm2.4": ("Theorem 2.4", r"Rank characterization used for the system"),
    "lem3.1": ("Lemma 3.1", r"Auxiliary quaternion result for Section 3"),
    "thm3.2": ("Theorem 3.2", r"Solvability of $(AX, XC) = (B, D)$ over dual quaternions, (1)$\Leftrightarrow$(2)$\Leftrightarrow$(3), general solution (3.8)--(3.10)"),
    "cor3.3": ("Corollary 3.3", r"The one-sided equation $AX = B$"),
    "cor3.4": ("Corollary 3.4", r"The one-sided equation $XC = D$"),
    "cor3.5": ("Corollary 3.5", r"$\eta$-Hermitian solutions"),
    "rem3.6": ("Remark 3.6", r"Remark on the special cases"),
    "ex4.1": ("Example 4.1", r"Numerical example with printed $X$, products and ranks"),
}


def claims() -> list[Claim]:
    return [pending_claim(f"dqsys:{label}", title, statement, 4) for label, (title, statement) in _TITLES.items()]
