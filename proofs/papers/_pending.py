"""Registered statements whose checks have not landed yet: verdict NOT_CHECKED, computed."""
from __future__ import annotations

from ..model import Claim, Verdict


def pending_claim(claim_id: str, title: str, statement: str, issue: int) -> Claim:
    """A numbered statement that is registered (so the lint sees it) but has no check yet."""
    return Claim(
        id=claim_id,
        title=title,
        statement=statement,
        expected=Verdict.NOT_CHECKED,
        pending=f"checks land with issue #{issue}",
    )
