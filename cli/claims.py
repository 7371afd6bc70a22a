"""The claims a command acts on, from ``--claim``, ``--paper`` and ``--papers-from`` (``check``,
``report``, ``list``).

Every command gets its registry here: the built-in papers plus the plugin papers (issue #16), from
the entry-point group ``dqverify.papers`` of the installed distributions and from each
``--papers-from FILE|DIR|MODULE``.  A plugin that does not load is reported at once, one line on
stderr naming it, and the command goes on with the others; its exit code is then 2
(:func:`exit_code`).
"""
from __future__ import annotations

import argparse
import sys

from dqverify.proofs.registry import (
    ENTRY_POINT_GROUP,
    NO_PLUGINS_ENV,
    PAPERS,
    UnknownClaim,
    default_registry,
    registry_with_plugins,
)

from .errors import UsageError

__all__ = ["current_registry", "registry_for", "select_claims", "add_paper_options", "check_paper_option", "exit_code",
           "PAPERS_HELP", "EXIT_USAGE"]

EXIT_USAGE = 2

PAPERS_HELP = (f"papers: the built-in {', '.join(sorted(PAPERS))}, every paper an installed distribution registers "
               f"in the entry-point group {ENTRY_POINT_GROUP} (unless ${NO_PLUGINS_ENV}=1), and every "
               f"--papers-from FILE.py, package DIR or dotted MODULE. Loading a plugin runs its code, as pytest "
               f"runs a conftest.py: name only files you trust. A plugin that does not load gives one line "
               f"naming it; the others still run, and the exit code is 2.")


def add_paper_options(parser, paper_help: str = "only the claims of this paper") -> None:
    """``--paper KEY`` (checked after the plugins load, so plugin keys are accepted) and ``--papers-from``."""
    parser.add_argument("--paper", metavar="KEY",
                        help=f"{paper_help}: {', '.join(sorted(PAPERS))} or a plugin paper's key")
    parser.add_argument("--papers-from", dest="papers_from", action="append", default=[],
                        metavar="FILE|DIR|MODULE",
                        help="also load the papers defined in this file (claims.py), package directory or "
                             "dotted module (repeatable). This runs the file's code")


def current_registry(papers_from=(), errors: list | None = None):
    """The registry every command reads (one place, so tests can substitute ``default_registry``):
    the built-in claims and those of every plugin paper that loads.  Each plugin error is printed as
    one line on stderr and appended to ``errors``."""
    registry, problems = registry_with_plugins(tuple(papers_from), base=default_registry())
    for problem in problems:
        print(f"dqverify: error: {problem}", file=sys.stderr, flush=True)
    if errors is not None:
        errors.extend(problems)
    return registry


def registry_for(args: argparse.Namespace):
    """The registry of this command (loaded once per command; the plugin errors kept on ``args``)."""
    cached = getattr(args, "_registry", None)
    if cached is None:
        args.plugin_errors = []
        cached = current_registry(getattr(args, "papers_from", None) or (), args.plugin_errors)
        args._registry = cached
    return cached


def exit_code(args: argparse.Namespace, code: int) -> int:
    """``code``, or 2 when a plugin paper did not load (its line was printed when it failed)."""
    return EXIT_USAGE if getattr(args, "plugin_errors", None) else code


def _check_paper(registry, paper: str, command: str = "check") -> None:
    if paper not in registry.paper_keys():
        raise UsageError(f"unknown paper {paper!r}; the papers are {', '.join(registry.paper_keys())} "
                         f"(--papers-from FILE loads another; see `dqverify {command} --help`)")


def check_paper_option(args: argparse.Namespace) -> None:
    """Refuse an unknown ``--paper`` (after the plugins load), before anything is written."""
    if getattr(args, "paper", None):
        _check_paper(registry_for(args), args.paper, getattr(args, "command", None) or "check")


def select_claims(args: argparse.Namespace):
    """The registry and the claims picked by ``--claim`` (with their parts) and ``--paper``."""
    registry = registry_for(args)
    check_paper_option(args)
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
