"""``dqverify check``: run the checks, compare the verdicts, write results and JUnit; ``--replay``."""
from __future__ import annotations

import argparse
import json
import sys
import textwrap
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from dqverify.proofs.junit import junit_xml
from dqverify.proofs.model import CheckContext, Verdict
from dqverify.proofs.registry import UnknownClaim
from dqverify.proofs.replay import replay_claim
from dqverify.proofs.runner import (
    DEFAULT_TIMEOUT,
    default_jobs,
    mutation_summary,
    results_document,
    run_claims,
    run_mutants,
)

from .baseline import compare, load_baseline
from .budget import fork_available, run_within_budget
from .claims import PAPERS_HELP, add_paper_options, exit_code, registry_for, select_claims
from .errors import UsageError
from .files import check_output_file, read_json, refuse_overwrite, write_all_atomic

__all__ = ["EPILOG", "add_parser", "run"]

EXIT_OK, EXIT_DIFFERS = 0, 1
#: The largest --timeout (the event loop's poll takes at most 2**31 ms).
MAX_TIMEOUT = 1e6

EPILOG = """\
verdicts:
  PROVED        holds symbolically or exactly for every instance in the stated scope
  CONFIRMED     holds on every sampled instance (exact or high precision)
  REFUTED       a counterexample exists; it is stored in the results
  INCONCLUSIVE  ran out of time or precision, or float64 alone
  VACUOUS       no sampled instance met the hypotheses
  NOT_CHECKED   no check yet

exit codes: 0 all verdicts as expected, 1 a verdict differs, 2 usage or input error
  with --baseline FILE: 0 every claim in both the baseline and this run has the same
    verdict, 1 a verdict changed or a baseline claim no longer exists (missing); claims
    new in this run are reported and do not fail; baseline claims not selected by
    --paper/--claim are ignored; 2 the baseline cannot be read, is not
    dqverify.results/1 or has no claims.  Differences from the expected verdicts are
    still printed but do not decide the exit code.
  with --claim ID --replay FILE: 0 the stored counterexample reproduces (the check still
    fails on it), 1 it no longer fails, 2 FILE is unreadable or holds no counterexample
    of ID.  FILE is a results file, one claim record from it, or a bare counterexample.
  Ctrl-C: 130, SIGTERM: 143; the forked children are killed and nothing is written.
  a paper plugin that does not load: one line naming it, the other papers still run and
    their results are written, and the exit code is 2.

%s

time budget: --timeout SECONDS (default 300) per claim.  Each claim's checks run in a
  forked child process; a claim that overruns is killed and becomes INCONCLUSIVE
  ("exceeded the N s budget") and the run goes on.  --timeout 0 runs in-process with no
  budget; at most 1e6 s.  A --replay gets the same budget.

examples:
  dqverify list --paper axyb
  dqverify check --paper axyb --json results.json
  dqverify check --claim axyb:thm2.2 --claim axyb:lem2.9 --seed 7
  dqverify check --quick --junit junit.xml
  dqverify check --baseline results-baseline.json
  dqverify check --claim axyb:thm3.5 --replay results.json
  dqverify check --papers-from claims.py --paper mypaper --quick
""" % "\n".join(textwrap.wrap(PAPERS_HELP, 88))



def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number of seconds: {text!r}") from None
    if not value >= 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"the budget must be 0 (none) or a positive number of seconds, not {text!r}")
    if value > MAX_TIMEOUT:
        raise argparse.ArgumentTypeError(f"the budget {text!r} is more than the {MAX_TIMEOUT:g} s allowed; "
                                         f"use 0 for no budget")
    return value


def _jobs(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--jobs needs a whole number of claims at once, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"--jobs must be at least 1, not {text!r}")
    return value



def add_parser(sub) -> argparse.ArgumentParser:
    check = sub.add_parser("check", help="run the checks and compare every verdict with its expected verdict",
                           formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EPILOG)
    add_paper_options(check)
    check.add_argument("--claim", action="append", default=[], metavar="ID",
                       help="only this claim (repeatable), e.g. axyb:thm2.2")
    check.add_argument("--quick", action="store_true",
                       help="smaller sizes and fewer samples (the scope in the results says which)")
    check.add_argument("--output", "--json", dest="json", metavar="FILE", type=Path,
                       help="write the results JSON here (schema dqverify.results/1); --json is the older spelling")
    check.add_argument("--junit", metavar="FILE", type=Path, help="write JUnit XML, one test case per claim")
    check.add_argument("--seed", type=int, default=0, help="seed of every random choice (default 0); recorded")
    check.add_argument("--no-progress", action="store_true", help="no progress bar and no per-claim lines on stderr")
    check.add_argument("--timeout", type=_seconds, default=DEFAULT_TIMEOUT, metavar="SECONDS",
                       help="time budget per claim (default %(default)g); an overrun is INCONCLUSIVE; 0 disables")
    check.add_argument("--jobs", type=_jobs, default=None, metavar="N",
                       help="claims checked at once, each in its own forked child (default: the CPUs "
                            "available, here %d); verdicts do not depend on it. Needs a --timeout > 0"
                            % default_jobs())
    check.add_argument("--baseline", metavar="FILE", type=Path,
                       help="compare the verdicts with this results file instead of the expected verdicts "
                            "(exit codes below)")
    check.add_argument("--mutants", action="store_true",
                       help="also run every declared mutant of the selected claims (a statement made false by "
                            "one change); each must be REFUTED. Prints the mutation score; a survivor exits 1")
    check.add_argument("--replay", metavar="FILE", type=Path,
                       help="with one --claim: re-run the counterexample stored in FILE (exit codes below)")
    return check


def run(args: argparse.Namespace) -> int:
    if args.replay is not None:
        return _replay(args)
    if args.jobs is not None and args.jobs > 1 and not args.timeout:
        raise UsageError(f"--jobs {args.jobs} runs claims in forked children, which --timeout 0 turns off; "
                         f"drop --timeout 0 (a budget of 0 runs everything in this process, one claim at a time)")
    refuse_overwrite([("--output", args.json), ("--junit", args.junit)], [("--baseline", args.baseline)])
    for target in (args.json, args.junit):       # before the run, so that no result is lost
        check_output_file(target)
    baseline = None
    if args.baseline is not None:
        baseline = load_baseline(args.baseline)      # read first: a bad baseline fails before the run
    registry, claims = select_claims(args)
    context = CheckContext(seed=args.seed, quick=args.quick)
    err = Console(stderr=True)
    out = Console(width=140)
    show = not args.no_progress and err.is_terminal
    with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                  TimeElapsedColumn(), console=err, disable=not show, transient=True) as progress:
        task = progress.add_task("checking", total=len(claims))

        def on_start(claim, index, total):
            progress.update(task, description=f"checking {claim.id}")

        def on_done(outcome):
            progress.advance(task)
            if not show and not args.no_progress:
                mark = "ok " if outcome.as_expected else "DIFF"
                print(f"[{mark}] {outcome.claim.id:<28} {outcome.verdict.value:<12} ({outcome.seconds:.1f}s)",
                      file=sys.stderr, flush=True)

        jobs = default_jobs() if args.jobs is None else args.jobs
        run = run_claims(registry, claims, context, progress=on_start, done=on_done, timeout=args.timeout,
                         jobs=jobs)
        mutants = mutation = None
        if args.mutants:
            declared = sum(len(c.mutants) for c in claims)
            progress.reset(task, total=declared, description="mutants")

            def on_mutant_done(outcome):
                progress.advance(task)
                if not show and not args.no_progress:
                    mark = "kill" if outcome.verdict is Verdict.REFUTED else "LIVE"
                    print(f"[{mark}] {outcome.claim.id:<50} {outcome.verdict.value:<12} ({outcome.seconds:.1f}s)",
                          file=sys.stderr, flush=True)

            mutants = run_mutants(claims, context, progress=on_start, done=on_mutant_done, timeout=args.timeout,
                                  jobs=jobs)
            mutation = mutation_summary(claims, mutants)

    options = {"paper": args.paper, "claim": args.claim, "mutants": bool(args.mutants)}
    if args.papers_from:
        options["papers_from"] = list(args.papers_from)
    document = results_document(run, options, mutants, mutation, papers=registry.papers)
    outputs = {}                     # both are written, then both renamed: never one new beside one old
    if args.json is not None:
        outputs[args.json] = json.dumps(document, indent=1, sort_keys=True) + "\n"
    if args.junit is not None:
        outputs[args.junit] = junit_xml(document)
    write_all_atomic(outputs)

    table = Table(title=f"dqverify check: {len(run.outcomes)} claims, seed {run.seed}"
                        f"{', quick' if run.quick else ''}, {run.seconds:.1f}s")
    table.add_column("paper")
    for verdict in Verdict:
        table.add_column(verdict.value, justify="right")
    for paper, row in run.counts().items():
        table.add_row(paper, *[str(row[v.value]) for v in Verdict])
    out.print(table)
    unexpected = run.unexpected()
    if unexpected:
        diff = Table(title="verdicts that differ from the expected ones", title_style="bold red")
        diff.add_column("claim")
        diff.add_column("expected")
        diff.add_column("got")
        diff.add_column("reason")
        for o in unexpected:
            diff.add_row(o.claim.id, o.claim.expected.value, o.verdict.value, o.decision.reason)
        out.print(diff)
    survivors = _report_mutation(mutation, out) if mutation is not None else 0
    if baseline is not None:
        status = _report_baseline(baseline, run, registry, out)
        return exit_code(args, EXIT_DIFFERS if survivors else status)
    if unexpected or survivors:
        return exit_code(args, EXIT_DIFFERS)
    out.print("every verdict is as expected")
    return exit_code(args, EXIT_OK)


def _report_mutation(mutation: dict, out: Console) -> int:
    """Print the mutation score per paper and every surviving mutant; return how many survived."""
    table = Table(title=f"mutation score: {mutation['killed']}/{mutation['declared']} mutants killed")
    for column in ("paper", "declared", "killed", "score"):
        table.add_column(column, justify="left" if column == "paper" else "right")
    for paper, row in mutation["per_paper"].items():
        table.add_row(paper, str(row["declared"]), str(row["killed"]),
                      "-" if row["score"] is None else f"{100 * row['score']:.1f}%")
    out.print(table)
    if mutation["survivors"]:
        live = Table(title="mutants that survived (each is a check without power, or a redundant condition)",
                     title_style="bold red")
        for column in ("mutant", "verdict", "reason"):
            live.add_column(column)
        for s in mutation["survivors"]:
            live.add_row(s["id"], s["verdict"], s["reason"])
        out.print(live)
    return len(mutation["survivors"])


def _report_baseline(baseline, run, registry, out) -> int:


    now = {o.claim.id: o.verdict.value for o in run.outcomes}
    result = compare(baseline, now, registry.ids())
    if (baseline.seed, baseline.quick) != (run.seed, run.quick):
        out.print(f"note: the baseline was made with seed {baseline.seed}{', quick' if baseline.quick else ''}; "
                  f"this run uses seed {run.seed}{', quick' if run.quick else ''}")
    if result.changed or result.missing:
        table = Table(title=f"verdicts that differ from the baseline {baseline.path}", title_style="bold red")
        table.add_column("claim")
        table.add_column("baseline")
        table.add_column("now")
        for claim_id, before, after in result.changed:
            table.add_row(claim_id, before, after)
        for claim_id, before in result.missing:
            table.add_row(claim_id, before, "missing (no such claim now)")
        out.print(table)
    if result.new:
        out.print(f"new claims, not in the baseline (not a failure): "
                  f"{', '.join(f'{c} {v}' for c, v in result.new)}")
    out.print(f"baseline: {result.unchanged} unchanged, {len(result.changed)} changed, {len(result.missing)} missing, "
              f"{len(result.new)} new, {result.out_of_scope} not selected")
    return EXIT_OK if result.ok else EXIT_DIFFERS


def _replay(args: argparse.Namespace) -> int:
    if len(args.claim) != 1:
        raise UsageError("--replay needs exactly one --claim ID")
    for flag, value in (("--baseline", args.baseline), ("--json", args.json), ("--junit", args.junit),
                        ("--paper", args.paper)):
        if value is not None:
            raise UsageError(f"--replay cannot be combined with {flag}")
    try:
        claim = registry_for(args).get(args.claim[0])
    except UnknownClaim as error:
        raise UsageError(f"unknown claim id {error.args[0]!r}; `dqverify list` shows the ids") from None
    document = read_json(args.replay, "replay file")
    return exit_code(args, _replay_within_budget(claim, document, args, args.timeout))


def _replay_within_budget(claim, document, args: argparse.Namespace, timeout: float) -> int:
    """Replay in a forked child killed after ``timeout`` seconds (the claim's budget, ``--timeout``;
    :func:`dqverify.cli.budget.run_within_budget`): an edited counterexample (larger sizes) cannot run
    unbounded.  ``--timeout 0`` or no fork: in this process, without a budget."""
    from dqverify.errors import InputError

    if not timeout or not fork_available():
        return replay_claim(claim, document, args.replay, args.seed, args.quick, sys.stdout)
    import io

    def compute(progress) -> tuple:
        out = io.StringIO()
        try:
            return "exit", replay_claim(claim, document, args.replay, args.seed, args.quick, out), out.getvalue()
        except InputError as error:
            return "input", str(error), out.getvalue()
        except Exception as error:                        # reported as one line below
            return "error", f"{type(error).__name__}: {str(error)[:200]}", out.getvalue()

    status, value = run_within_budget(compute, timeout, name=f"dqverify replay {claim.id}")
    if status == "timeout":
        raise UsageError(f"the replay of {claim.id} exceeded the {timeout:g} s budget (--timeout); "
                         f"the counterexample may be larger than the claim's checks allow")
    if status != "ok":
        raise UsageError(f"the replay of {claim.id} failed: {value}")
    kind, value, text = value
    sys.stdout.write(text)
    if kind == "exit":
        return value
    if kind == "input":
        raise UsageError(value)
    raise UsageError(f"cannot replay the counterexample of {claim.id}: {value}")

