"""The claim registry, built explicitly from one module per paper (no import side effects)."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from .model import Claim
from .papers import axyb, dqsys, sdqo

__all__ = ["Registry", "PAPERS", "default_registry", "UnknownClaim"]

PAPERS = {"axyb": axyb, "dqsys": dqsys, "sdqo": sdqo}


class UnknownClaim(KeyError):
    """A claim id or paper key that the registry does not know."""


@dataclass(frozen=True)
class Registry:
    claims: tuple[Claim, ...]

    def __post_init__(self) -> None:
        seen: set[str] = set()
        for claim in self.claims:
            if claim.id in seen:
                raise ValueError(f"duplicate claim id {claim.id}")
            seen.add(claim.id)

    def ids(self) -> list[str]:
        return [c.id for c in self.claims]

    def get(self, claim_id: str) -> Claim:
        for claim in self.claims:
            if claim.id == claim_id:
                return claim
        raise UnknownClaim(claim_id)

    def for_paper(self, paper: str) -> list[Claim]:
        if paper not in PAPERS:
            raise UnknownClaim(paper)
        return [c for c in self.claims if c.paper == paper]

    def closure(self, claim_ids: list[str]) -> list[Claim]:
        """The claims asked for plus their parts, in registry order."""
        wanted: set[str] = set()
        stack = list(claim_ids)
        while stack:
            claim = self.get(stack.pop())
            if claim.id not in wanted:
                wanted.add(claim.id)
                stack.extend(claim.parts)
        return [c for c in self.claims if c.id in wanted]


@lru_cache(maxsize=1)
def default_registry() -> Registry:
    claims: list[Claim] = []
    for module in PAPERS.values():
        claims.extend(module.claims())
    return Registry(tuple(claims))
