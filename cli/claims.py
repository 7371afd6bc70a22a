"""The claims a command acts on, from ``--claim`` and ``--paper`` (``check`` and ``report``)."""
from __future__ import annotations

import argparse

from dqverify.proofs.registry import UnknownClaim, default_registry

from .errors import UsageError

__all__ = ["current_registry", "select_claims"]


def current_registry():
    """The registry every command reads (one place, so tests can substitute it)."""
    return default_registry()


def select_claims(args: argparse.Namespace):
    """The registry and the claims picked by ``--claim`` (with their parts) and ``--paper``."""
    registry = current_registry()
    if args.claim:
        try:
            claims = registry.closure(args.claim)
        except UnknownClaim as error:
            raise UsageError(f"unknown claim id {error.args[0]!r}; `dqverify list` shows the ids") from None
        if args.paper:
            claims = [c for c in claims if c.paper == args.paper]
            if not claims:
                raise UsageError(f"no claim is selected: {', '.join(args.claim)} "
                                 f"{'is' if len(args.claim) == 1 else 'are'} not in paper {args.paper}; "
                                 f"drop --paper or pick claims of {args.paper} (`dqverify list --paper {args.paper}`)")
    elif args.paper:
        claims = registry.for_paper(args.paper)
    else:
        claims = list(registry.claims)
    if not claims:
        raise UsageError("no claim is selected; `dqverify list` shows the ids")
    return registry, claims

