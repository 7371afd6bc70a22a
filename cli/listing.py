"""``dqverify list``: claim ids, titles, expected verdicts and provenance; ``--json`` writes the manifest.

The manifest (``dqverify.manifest/1``, JSON Schema in ``docs/claims-manifest.schema.json``) lists
every paper (key, title, where it was loaded from) and every claim: its statement, expected
verdict, ``uses`` and ``parts``, where it is printed (``source``: file, page, equation, line span
and a verbatim quote), its ``severity`` with the one-line ``severity_reason``, and the
``module:function`` of each check, derived from the check's run function (``file`` and ``line``
locate it).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from rich.console import Console
from rich.table import Table

from dqverify.proofs.model import check_origin
from dqverify.schemas import MANIFEST_SCHEMA

from .claims import PAPERS_HELP, add_paper_options, check_paper_option, exit_code, registry_for
from .files import check_output_file, write_atomic

__all__ = ["add_parser", "run", "manifest"]

EXIT_OK = 0


def add_parser(sub) -> argparse.ArgumentParser:
    lister = sub.add_parser("list", help="print claim ids, titles, expected verdicts and where each is printed",
                            description="List the claims. " + PAPERS_HELP)
    add_paper_options(lister)
    lister.add_argument("--json", metavar="FILE", type=Path,
                        help=f"write the claim manifest ({MANIFEST_SCHEMA}) to FILE ('-': standard output) "
                             "instead of the table")
    return lister


def _claim_entry(claim) -> dict:
    return {
        "id": claim.id, "paper": claim.paper, "label": claim.label, "variant": claim.variant,
        "title": claim.title, "statement": claim.statement, "form": claim.form, "reading": claim.reading,
        "expected": claim.expected.value, "uses": list(claim.uses), "parts": list(claim.parts),
        "pending": claim.pending,
        "source": claim.source.as_json() if claim.source is not None else None,
        "severity": claim.severity or None,
        "severity_reason": claim.severity_reason or None,
        "checks": [{"name": c.name, "method": c.method, "role": c.role, **check_origin(c)} for c in claim.checks],
        "mutants": [m.name for m in claim.mutants],
    }


def manifest(registry, claims) -> dict:
    """The ``dqverify.manifest/1`` document of ``claims`` (papers of ``registry`` that have one)."""
    keys = list(dict.fromkeys(c.paper for c in claims))
    papers = []
    for key in keys:
        paper = registry.paper(key)
        papers.append({"key": key, "title": paper.title if paper else "", "source": paper.source if paper else "built-in",
                       "numbered_statements": list(paper.numbered_statements) if paper else []})
    return {"schema": MANIFEST_SCHEMA, "papers": papers, "claims": [_claim_entry(c) for c in claims]}


def _short(function: str) -> str:
    """``dqverify.proofs.papers.sdqo.functions:_eq9.<locals>.sample`` -> ``functions:_eq9.sample``."""
    module, _, name = function.partition(":")
    return f"{module.rsplit('.', 1)[-1]}:{name.replace('.<locals>', '')}"


def run(args: argparse.Namespace) -> int:
    if args.json is not None and str(args.json) != "-":
        check_output_file(args.json)
    registry = registry_for(args)
    check_paper_option(args)
    claims = registry.for_paper(args.paper) if args.paper else list(registry.claims)
    if args.json is not None:
        text = json.dumps(manifest(registry, claims), indent=1, sort_keys=True) + "\n"
        if str(args.json) == "-":
            sys.stdout.write(text)
        else:
            write_atomic(args.json, text)
        return exit_code(args, EXIT_OK)
    table = Table(title=f"{len(claims)} claims", show_lines=False)
    table.add_column("id", no_wrap=True)
    table.add_column("title")
    table.add_column("expected", no_wrap=True)
    table.add_column("printed at")
    table.add_column("checks (module:function)")
    for claim in claims:
        where = claim.source.describe() if claim.source is not None else ""
        if claim.severity:
            where = f"{where} [{claim.severity}]".strip()
        origins = ", ".join(dict.fromkeys(_short(check_origin(c)["function"]) for c in claim.checks))
        table.add_row(claim.id, claim.title, claim.expected.value, where, origins)
    Console(width=180).print(table)
    return exit_code(args, EXIT_OK)
