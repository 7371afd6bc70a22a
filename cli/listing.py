"""``dqverify list``: claim ids, titles and expected verdicts."""
from __future__ import annotations

import argparse

from rich.console import Console
from rich.table import Table

from dqverify.proofs.registry import PAPERS

from .claims import current_registry

__all__ = ["add_parser", "run"]

EXIT_OK = 0


def add_parser(sub) -> argparse.ArgumentParser:
    lister = sub.add_parser("list", help="print claim ids, titles and expected verdicts")
    lister.add_argument("--paper", choices=sorted(PAPERS), help="only the claims of this paper")
    return lister


def run(args: argparse.Namespace) -> int:

    registry = current_registry()
    claims = registry.for_paper(args.paper) if args.paper else list(registry.claims)
    table = Table(title=f"{len(claims)} claims", show_lines=False)
    table.add_column("id", no_wrap=True)
    table.add_column("title")
    table.add_column("expected", no_wrap=True)
    for claim in claims:
        table.add_row(claim.id, claim.title, claim.expected.value)
    Console(width=140).print(table)
    return EXIT_OK

