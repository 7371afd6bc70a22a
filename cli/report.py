"""``dqverify report``: render the results JSON into HTML, LaTeX and PDF (issue #6).

``dqverify report [--results FILE] [--out DIR] [--format html,tex,pdf] [--peers FILE]``

Without ``--results`` the checks run first (``--quick``, ``--seed``, ``--paper``, ``--claim`` as
for ``dqverify check``), with one progress line per claim on stderr, and the results are also
written to ``DIR/results.json``.  The report is rendered from the results document only
(:mod:`reports`), never from printed output.  Besides the report, ``DIR/badge-<paper>.svg`` per
paper (:mod:`dqverify.reports.badges`).  ``--peers FILE`` (``dqverify oracle peers --json``, schema
``dqverify.peers/1``) adds the section "Peer implementations" (:mod:`dqverify.reports.peers`); the
file is read and checked before anything runs.  Every file is rendered first, then each is written to a
temporary name and all are renamed into place together.  Bad input raises
:class:`dqverify.cli.errors.UsageError` (exit code 2).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from dqverify.proofs.model import CheckContext
from dqverify.proofs.runner import results_document, run_claims
from dqverify.reports import PdfError, render_report, validate_peers, validate_results
from dqverify.reports.badges import badge_name
from dqverify.reports.model import paper_keys

from .claims import PAPERS_HELP, add_paper_options, check_paper_option, exit_code, select_claims
from .errors import UsageError
from .files import check_output_dir, read_json, refuse_overwrite, write_all_atomic, write_atomic

__all__ = ["add_parser", "run", "DEFAULT_OUT", "DEFAULT_BENCH"]

DEFAULT_OUT = Path("reports/build")
DEFAULT_BENCH = Path(__file__).resolve().parent.parent / "bench" / "handeye-results.json"
_FORMATS = ("html", "tex", "pdf")


def _formats(text: str) -> tuple[str, ...]:
    chosen = tuple(dict.fromkeys(part.strip().lower() for part in text.split(",") if part.strip()))
    unknown = [f for f in chosen if f not in _FORMATS]
    if unknown or not chosen:
        raise argparse.ArgumentTypeError(
            f"unknown format {', '.join(unknown) or '(none)'}; choose from {','.join(_FORMATS)}")
    return chosen


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``report`` subcommand to ``subparsers`` (the object ``add_subparsers`` returns)."""

    report = subparsers.add_parser(
        "report", help="render the results as HTML, LaTeX and PDF (runs the checks without --results)",
        description="Render a results document (schema dqverify.results/1) into DIR/report.html (one offline "
                    "file), DIR/report.tex (+ DIR/figures/*.png) and DIR/report.pdf (pdflatex), and a status "
                    "badge per paper, DIR/badge-<paper>.svg.")
    report.add_argument("--results", metavar="FILE", type=Path,
                        help="results JSON written by `dqverify check --json`; without it the checks run first")
    report.add_argument("--output", "--out", dest="out", metavar="DIR", type=Path, default=DEFAULT_OUT,
                        help=f"output directory (default {DEFAULT_OUT}; created if missing)")
    report.add_argument("--format", metavar="LIST", type=_formats, default=_FORMATS, dest="formats",
                        help="comma-separated subset of html,tex,pdf (default all three)")
    report.add_argument("--bench", metavar="FILE", type=Path, default=DEFAULT_BENCH,
                        help="hand-eye benchmark JSON to plot if it exists (default bench/handeye-results.json)")
    report.add_argument("--peers", metavar="FILE", type=Path, default=None,
                        help="peer grading JSON (schema dqverify.peers/1) written by `dqverify oracle peers --json`: "
                             "adds the section \"Peer implementations\"")
    group = report.add_argument_group("when the checks run (no --results)", PAPERS_HELP)
    group.add_argument("--quick", action="store_true", help="smaller sizes and fewer samples")
    group.add_argument("--seed", type=int, default=0, help="seed of every random choice (default 0)")
    add_paper_options(group)
    group.add_argument("--claim", action="append", default=[], metavar="ID", help="only this claim (repeatable)")
    group.add_argument("--no-progress", action="store_true", help="no progress lines on stderr")
    return report


def _run_checks(args: argparse.Namespace) -> dict:
    registry, claims = select_claims(args)
    total = len(claims)
    counter = {"n": 0}

    def done(outcome) -> None:
        counter["n"] += 1
        if not args.no_progress:
            mark = "ok " if outcome.as_expected else "DIFF"
            print(f"[{counter['n']:>3}/{total}] [{mark}] {outcome.claim.id:<34} {outcome.verdict.value:<12} "
                  f"({outcome.seconds:.1f}s)", file=sys.stderr, flush=True)

    run = run_claims(registry, claims, CheckContext(seed=args.seed, quick=args.quick), done=done)
    options = {"paper": args.paper, "claim": args.claim}
    if args.papers_from:
        options["papers_from"] = list(args.papers_from)
    return results_document(run, options, papers=registry.papers)


def _bench(path: Path | None) -> dict | None:
    """The hand-eye benchmark results for the report's figure, when the file is there and usable."""
    if path is None or not path.is_file():
        return None
    try:
        bench = read_json(path, "benchmark file")
    except UsageError:
        return None                  # the figure is optional; a broken benchmark file only drops it
    return bench if isinstance(bench, dict) else None


def run(args: argparse.Namespace) -> int:
    """Run ``dqverify report``; return the exit code (0 when the report was written)."""
    out: Path = args.out
    if args.results is None:
        check_paper_option(args)                  # an unknown --paper is refused before anything is written
    if out.exists() and not out.is_dir():
        raise UsageError(f"cannot write the report: {out} exists and is not a directory")
    names = ["report.html", "report.tex", "report.pdf"] + ([] if args.results is not None else ["results.json"])
    inputs = [("--results", args.results), ("--bench", args.bench), ("--peers", args.peers)]
    refuse_overwrite([(f"the report's {name}", out / name) for name in names], inputs)
    check_output_dir(out)                          # before any check runs or anything is rendered
    peers = None
    if args.peers is not None:                     # a bad peers file is refused before the checks run
        peers = read_json(args.peers, "peers file")
        validate_peers(peers, str(args.peers))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"cannot create {out}: {error.strerror}") from None
    if args.results is not None:
        document = read_json(args.results, "results file")
        validate_results(document, str(args.results))
    else:
        document = _run_checks(args)
        validate_results(document, "the checks' results")
    # the badges' names depend on the papers in the results: checked once those are known
    refuse_overwrite([(f"the report's {badge_name(key)}", out / badge_name(key)) for key in paper_keys(document)],
                     inputs)
    results = {} if args.results is not None else \
        {"results.json": (json.dumps(document, indent=1, sort_keys=True) + "\n").encode("utf-8")}
    try:
        files = {**results, **render_report(document, args.formats, bench=_bench(args.bench), peers=peers)}
    except PdfError as error:
        if results:                                # the checks' results are kept even so
            write_atomic(out / "results.json", results["results.json"])
        raise UsageError(str(error) + (f"; the results are in {out / 'results.json'}" if results else "")) from None
    # every file is rendered (and the PDF compiled), then all are written and renamed together
    for name in files:
        (out / name).parent.mkdir(parents=True, exist_ok=True)
    write_all_atomic({out / name: data for name, data in files.items()})
    for name in ("report.html", "report.tex", "report.pdf"):
        if name in files:
            print(f"wrote {out / name}")
    badges = sorted(name for name in files if name.startswith("badge-"))
    if badges:
        print(f"wrote {len(badges)} badge{'s' if len(badges) != 1 else ''}: " + ", ".join(str(out / b) for b in badges))
    return exit_code(args, 0)
