"""Run claims, compute verdicts, propagate along ``uses``, and build the results document."""
from __future__ import annotations

import datetime as _dt
import multiprocessing
import os
import platform
import signal
import subprocess
import sys
import time
import traceback
import warnings
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable

from dqverify.schemas import RESULTS_SCHEMA

from .model import (Check, CheckContext, CheckResult, Claim, Decision, Verdict, check_origin, combine, combine_parts,
                    jsonable)
from .registry import Registry, default_registry

__all__ = ["ClaimOutcome", "RunResult", "check", "run_claims", "run_mutants", "mutation_summary", "results_document", "severity_counts", "environment", "RESULTS_SCHEMA",
           "DEFAULT_TIMEOUT", "fork_available", "default_jobs"]

_GOOD = (Verdict.PROVED, Verdict.CONFIRMED)
DEFAULT_TIMEOUT = 300.0


@dataclass
class ClaimOutcome:
    claim: Claim
    decision: Decision
    checks: list[tuple[Check, CheckResult]] = field(default_factory=list)
    seconds: float = 0.0
    uses_status: dict[str, str] = field(default_factory=dict)

    @property
    def verdict(self) -> Verdict:
        return self.decision.verdict

    @property
    def as_expected(self) -> bool:
        return self.decision.verdict is self.claim.expected


@dataclass
class RunResult:
    outcomes: list[ClaimOutcome]
    seed: int
    quick: bool
    seconds: float

    def unexpected(self) -> list[ClaimOutcome]:
        return [o for o in self.outcomes if not o.as_expected]

    def counts(self) -> dict[str, dict[str, int]]:
        table: dict[str, dict[str, int]] = {}
        for o in self.outcomes:
            row = table.setdefault(o.claim.paper, {v.value: 0 for v in Verdict})
            row[o.verdict.value] += 1
        return table


def _run_check(check: Check, context: CheckContext) -> CheckResult:
    try:
        return check.run(context)
    except Exception as error:  # a crashing check decides nothing; say why
        detail = traceback.format_exception_only(type(error), error)[-1].strip()
        return CheckResult("inconclusive", "the check raised an error", check.method,
                           evidence={"error": detail}, reason=f"check {check.name} raised {detail}")


def fork_available() -> bool:
    """Whether claims can run in forked children (POSIX 'fork' start method)."""
    return "fork" in multiprocessing.get_all_start_methods()


def _portable(result: CheckResult) -> CheckResult:
    """The result with JSON-ready evidence, so it crosses the pipe from a child unchanged.

    The results document applies :func:`jsonable` anyway, so this does not change it."""
    return CheckResult(result.outcome, result.scope, result.method, jsonable(result.evidence),
                       jsonable(result.counterexample), int(result.instances), str(result.reason))


def _child(checks: tuple[Check, ...], context: CheckContext, connection, parent: int | None = None) -> None:
    """In the forked child: run the checks one by one, sending each result as it is done.

    The child starts with the parent's signals held (:func:`_signals_held`), so a Ctrl-C that
    reaches it before this point (a terminal sends it to the whole process group) is dropped,
    not raised as a traceback from multiprocessing's start-up code."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)    # the parent handles Ctrl-C and kills us
    signal.signal(signal.SIGTERM, signal.SIG_DFL)   # not the command line's handler: die quietly
    _die_with_parent(parent)
    try:
        for index, check in enumerate(checks):
            result = _portable(_run_check(check, context))
            try:
                connection.send((index, result))
            except Exception as error:                # e.g. evidence that does not pickle
                detail = traceback.format_exception_only(type(error), error)[-1].strip()
                connection.send((index, CheckResult("inconclusive", "the result could not be sent back", check.method,
                                                    evidence={"error": detail},
                                                    reason=f"check {check.name}: result not transferable ({detail})")))
        connection.send(("done", None))
    finally:
        connection.close()


def _die_with_parent(parent: int | None = None) -> None:
    """Linux: the kernel sends this child SIGKILL when its parent dies, however the parent ends
    (even by SIGKILL), so no check keeps computing as an orphan.  Elsewhere nothing happens.

    ``parent`` is the pid of the process that forked us: if it died before the request was made
    (the kernel then never sends the signal), the child ends at once."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        PR_SET_PDEATHSIG = 1
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        pass
    if parent is not None and os.getppid() != parent:
        os._exit(1)


@contextmanager
def _signals_held():
    """SIGINT and SIGTERM are held (recorded, not raised) inside the block, then raised through
    the handlers they had, in the order they came (main thread only; elsewhere nothing changes).

    For forking a child and registering it (issue #19): a KeyboardInterrupt raised inside
    ``os.fork()``'s at-fork hooks (``logging`` registers some) is only printed and then lost,
    so the parent waited for the claim to finish; one raised after the fork but before the
    child is registered leaves the child unkilled; and a child forked while the parent's
    handler raises can itself raise before it installs its own handlers."""
    held: list[int] = []

    def hold(signum, frame):
        held.append(signum)

    previous = {}
    try:
        for signum in (signal.SIGINT, signal.SIGTERM):
            handler = signal.getsignal(signum)
            if handler is not None:                  # None: set outside Python, leave it alone
                signal.signal(signum, hold)
                previous[signum] = handler
    except ValueError:                               # not the main thread
        pass
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(held):
            signal.raise_signal(signum)              # through the handler restored: may raise here


def _stop(process) -> None:
    if getattr(process, "_popen", None) is None:     # never started
        return
    if process.is_alive():
        try:
            os.kill(process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
    process.join()


class _ClaimChild:
    """One claim's checks running in a forked child, with its pipe, budget and results so far.

    Create it inside :func:`_signals_held` and register it before the block ends, so that a
    Ctrl-C is raised only once the child can be found and killed."""

    def __init__(self, claim: Claim, context: CheckContext, timeout: float):
        fork = multiprocessing.get_context("fork")
        self.claim = claim
        self.timeout = timeout
        self.receive, send = fork.Pipe(duplex=False)
        self.process = fork.Process(target=_child, args=(claim.checks, context, send, os.getpid()), daemon=True,
                                    name=f"dqverify {claim.id}")
        self.results: dict[int, CheckResult] = {}
        self.problem = ""
        self.finished = False
        for stream in (sys.stdout, sys.stderr):               # nothing buffered is written twice
            try:
                stream.flush()
            except (AttributeError, OSError, ValueError):
                pass
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)   # "multi-threaded, fork() may deadlock" (3.12+)
            self.process.start()
        send.close()
        self.began = time.perf_counter()
        self.deadline = time.monotonic() + timeout if timeout > 0 else None

    def remaining(self) -> float | None:
        return None if self.deadline is None else max(0.0, self.deadline - time.monotonic())

    def receive_ready(self) -> None:
        """Read what the child sent (called when the pipe is readable)."""
        while not self.finished and self.receive.poll():
            try:
                index, result = self.receive.recv()
            except EOFError:
                self.process.join()
                self.problem = f"the check process died (exit code {self.process.exitcode})"
                self.finished = True
                return
            if index == "done":
                self.finished = True
            else:
                self.results[index] = result

    def check_budget(self) -> None:
        if not self.finished and self.deadline is not None and time.monotonic() >= self.deadline:
            self.problem = f"exceeded the {self.timeout:g} s budget"
            self.finished = True

    def close(self) -> list[CheckResult]:
        """Stop the child; one result per check (INCONCLUSIVE for checks that did not finish)."""
        _stop(self.process)
        self.receive.close()
        out = []
        problem = self.problem
        for index, check in enumerate(self.claim.checks):
            if index in self.results:
                out.append(self.results[index])
            elif problem and index == len(self.results):
                out.append(CheckResult("inconclusive", f"stopped: {problem}", check.method,
                                       evidence={"stopped": problem}, reason=problem))
            else:
                out.append(CheckResult("inconclusive", f"not run: the claim {problem}", check.method,
                                       evidence={"stopped": problem}, reason=f"not run: the claim {problem}"))
        return out


def _run_forked(claim: Claim, context: CheckContext, timeout: float) -> tuple[list[CheckResult], str]:
    """Run a claim's checks in a forked child within ``timeout`` seconds (0: no budget).

    Returns the results (one per check) and, when the budget was exceeded or the child died,
    the reason; checks that did not finish are INCONCLUSIVE."""
    child = None
    try:
        with _signals_held():
            child = _ClaimChild(claim, context, timeout)
        while not child.finished:
            if child.receive.poll(child.remaining()):
                child.receive_ready()
            child.check_budget()
    finally:
        if child is not None:
            with _signals_held():                        # a second Ctrl-C waits until the child is killed
                results = child.close()
    return results, child.problem


def default_jobs() -> int:
    """Claims run at once by default: the CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


_WARNED: list[bool] = []


def run_claims(
    registry: Registry,
    claims: Iterable[Claim],
    context: CheckContext,
    progress: Callable[[Claim, int, int], None] | None = None,
    done: Callable[[ClaimOutcome], None] | None = None,
    timeout: float | None = None,
    jobs: int = 1,
) -> RunResult:
    """Run ``claims`` (parts first), then compute verdicts and the status of their ``uses``.

    With ``timeout`` (seconds per claim, > 0) each claim's checks run in a forked child
    process; a claim that overruns is killed and becomes INCONCLUSIVE with the reason
    "exceeded the N s budget".  ``None`` or ``0`` runs in-process without a budget.  Where
    the 'fork' start method is unavailable the checks run in-process, with a warning.
    A KeyboardInterrupt kills the running child and propagates.  With ``jobs > 1`` (forked
    mode only) up to ``jobs`` claims run at once; verdicts do not depend on it (every check
    draws from its own seeded generator), only the order of the ``done`` callbacks does.
    """
    ordered = list(claims)
    ordered.sort(key=lambda c: bool(c.parts))        # parts before the claims made of them
    forked = bool(timeout) and timeout > 0
    if forked and not fork_available():
        forked = False
        if not _WARNED:
            _WARNED.append(True)
            print("dqverify: warning: the 'fork' start method is unavailable here; checks run in-process "
                  "without a time budget", file=sys.stderr)
    start = time.perf_counter()
    decided: dict[str, ClaimOutcome] = {}
    if forked and jobs > 1:
        _run_parallel(ordered, context, float(timeout), jobs, decided, progress, done)
    for index, claim in enumerate(ordered):
        if claim.id in decided:
            continue
        if progress:
            progress(claim, index, len(ordered))
        began = time.perf_counter()
        if claim.parts:
            verdicts = {p: decided[p].verdict for p in claim.parts if p in decided}
            decision = combine_parts(verdicts)
            outcome = ClaimOutcome(claim, decision)
        else:
            problem = ""
            if forked and claim.checks:
                results, problem = _run_forked(claim, context, float(timeout))
            else:
                results = [_run_check(check, context) for check in claim.checks]
            outcome = _decide(claim, results, problem)
        outcome.seconds = time.perf_counter() - began
        decided[claim.id] = outcome
        if done:
            done(outcome)
    for outcome in decided.values():
        for used in outcome.claim.uses:
            if used in decided:
                outcome.uses_status[used] = decided[used].verdict.value
            else:
                registry.get(used)          # must exist; lint also checks this
                outcome.uses_status[used] = "not run"
    by_registry = [decided[c.id] for c in registry.claims if c.id in decided]
    return RunResult(by_registry, context.seed, context.quick, time.perf_counter() - start)


def check(claims: Iterable[str] = (), *, paper: str | None = None, quick: bool = False, seed: int = 0,
          timeout: float | None = None, jobs: int = 1, registry: Registry | None = None) -> RunResult:
    """Check claims by id (with their parts), or every claim of ``paper``, or every claim.

    The Python face of ``dqverify check``: the same verdicts for the same ``seed`` and ``quick``.

    >>> run = check(["axyb:def2.1"], quick=True)
    >>> [(o.claim.id, o.verdict.value, o.as_expected) for o in run.outcomes]
    [('axyb:def2.1', 'PROVED', True)]
    """
    registry = default_registry() if registry is None else registry
    if claims:
        chosen = registry.closure(list(claims))
        if paper is not None:
            chosen = [c for c in chosen if c.paper == paper]
    elif paper is not None:
        chosen = registry.for_paper(paper)
    else:
        chosen = list(registry.claims)
    return run_claims(registry, chosen, CheckContext(seed=seed, quick=quick), timeout=timeout, jobs=jobs)


def run_mutants(claims: Iterable[Claim], context: CheckContext, progress=None, done=None,
                timeout: float | None = None, jobs: int = 1) -> RunResult:
    """Run every mutant of ``claims`` (issue #13): each is a claim expected REFUTED."""
    mutants = [m for claim in claims for m in claim.mutant_claims()]
    return run_claims(Registry(tuple(mutants)), mutants, context, progress=progress, done=done, timeout=timeout,
                      jobs=jobs)


def mutation_summary(claims: Iterable[Claim], run: RunResult) -> dict:
    """The mutation score: killed (REFUTED) mutants over declared mutants, per paper and per claim.

    A mutant is killed only when its checks refute it; any other verdict (CONFIRMED, PROVED,
    INCONCLUSIVE, VACUOUS) is a survivor, listed by name with its verdict and reason.
    """
    by_id = {o.claim.id: o for o in run.outcomes}
    per_claim: dict[str, dict] = {}
    per_paper: dict[str, dict] = {}
    survivors = []
    for claim in claims:
        if not claim.mutants:
            continue
        row = per_claim.setdefault(claim.id, {"declared": 0, "killed": 0, "survivors": []})
        paper = per_paper.setdefault(claim.paper, {"declared": 0, "killed": 0})
        for mutant, mutant_claim in zip(claim.mutants, claim.mutant_claims()):
            outcome = by_id.get(mutant_claim.id)
            if outcome is None:
                continue
            row["declared"] += 1
            paper["declared"] += 1
            if outcome.verdict is Verdict.REFUTED:
                row["killed"] += 1
                paper["killed"] += 1
            else:
                row["survivors"].append(mutant.name)
                survivors.append({"id": mutant_claim.id, "claim": claim.id, "mutant": mutant.name, "kind": mutant.kind,
                                  "description": mutant.description, "verdict": outcome.verdict.value,
                                  "reason": outcome.decision.reason})
    declared = sum(p["declared"] for p in per_paper.values())
    killed = sum(p["killed"] for p in per_paper.values())

    def score(row):
        return round(row["killed"] / row["declared"], 4) if row["declared"] else None

    for row in (*per_claim.values(), *per_paper.values()):
        row["score"] = score(row)
    kinds: dict[str, int] = {}
    for claim in claims:
        for mutant in claim.mutants:
            kinds[mutant.kind] = kinds.get(mutant.kind, 0) + 1
    return {"declared": declared, "killed": killed, "score": score({"declared": declared, "killed": killed}),
            "per_paper": per_paper, "per_claim": per_claim, "kinds": kinds, "survivors": survivors}


def _decide(claim: Claim, results: list[CheckResult], problem: str) -> ClaimOutcome:
    pairs = list(zip(claim.checks, results))
    decision = combine([r for _, r in pairs], [c.role for c, _ in pairs])
    if problem:
        decision = Decision(Verdict.INCONCLUSIVE, decision.scope, problem)
    return ClaimOutcome(claim, decision, pairs)


def _run_parallel(ordered: list[Claim], context: CheckContext, timeout: float, jobs: int,
                  decided: dict[str, ClaimOutcome], progress, done) -> None:
    """Run the claims that have checks in up to ``jobs`` forked children at once."""
    from multiprocessing.connection import wait

    pending = [(index, claim) for index, claim in enumerate(ordered) if claim.checks and not claim.parts]
    pending.reverse()
    active: list[_ClaimChild] = []
    try:
        while pending or active:
            while pending and len(active) < jobs:
                index, claim = pending.pop()
                if progress:
                    progress(claim, index, len(ordered))
                with _signals_held():                    # registered before a Ctrl-C can be raised
                    active.append(_ClaimChild(claim, context, timeout))
            budgets = [r for r in (child.remaining() for child in active) if r is not None]
            for connection in wait([child.receive for child in active], min(budgets) if budgets else None):
                for child in active:
                    if child.receive is connection:
                        child.receive_ready()
            for child in list(active):
                child.check_budget()
                if child.finished:
                    results = child.close()
                    active.remove(child)                 # after close: a Ctrl-C inside it still finds the child
                    outcome = _decide(child.claim, results, child.problem)
                    outcome.seconds = time.perf_counter() - child.began
                    decided[child.claim.id] = outcome
                    if done:
                        done(outcome)
    finally:
        with _signals_held():                            # a second Ctrl-C waits until every child is killed
            for child in active:
                child.close()


def _git_revision() -> str:
    try:
        root = Path(__file__).resolve().parent.parent
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
        if out.returncode == 0:
            dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                                   capture_output=True, text=True, timeout=5).stdout.strip()
            return out.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        pass
    return "unknown"


def _git_remote() -> str | None:
    """``remote.origin.url`` as a browsable https URL (GitHub/GitLab-style hosts), without any
    credentials; ``None`` when there is no remote or it is a local path.  No network is used."""
    import re

    try:
        root = Path(__file__).resolve().parent.parent
        out = subprocess.run(["git", "-C", str(root), "config", "--get", "remote.origin.url"],
                             capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return None
    url = out.stdout.strip() if out.returncode == 0 else ""
    match = (re.fullmatch(r"(?:ssh|git|https?)://(?:[^@/]*@)?([A-Za-z0-9.-]+)(?::\d+)?/(.+?)(?:\.git)?/?", url)
             or re.fullmatch(r"[A-Za-z0-9._-]+@([A-Za-z0-9.-]+):(?!/)(.+?)(?:\.git)?/?", url))
    if not match or not re.fullmatch(r"[A-Za-z0-9._~/-]+", match.group(2)) or ".." in match.group(2):
        return None
    return f"https://{match.group(1).lower()}/{match.group(2)}"


def environment() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    versions = {}
    for package in ("sympy", "mpmath", "numpy", "scipy", "python-flint"):
        try:
            versions[package] = version(package)
        except PackageNotFoundError:
            versions[package] = "missing"
    try:
        own = version("dqverify")
    except PackageNotFoundError:
        own = "source"
    return {
        "dqverify": own,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "packages": versions,
        "git_revision": _git_revision(),
        "git_remote": _git_remote(),
    }


def _outcome_record(outcome: ClaimOutcome) -> dict:
    claim = outcome.claim
    checks = []
    for check, result in outcome.checks:
        checks.append({
            "name": check.name,
            "method": check.method,
            "role": check.role,
            "description": check.description,
            "outcome": result.outcome,
            "scope": result.scope,
            "instances": result.instances,
            "reason": result.reason,
            "evidence": jsonable(result.evidence),
            "counterexample": jsonable(result.counterexample),
            "origin": check_origin(check)["function"],
            "origin_line": check_origin(check)["line"],      # the report links module:function to file:line
        })
    refuting = next((c for c in checks if c["counterexample"]), None)
    counterexample = refuting["counterexample"] if refuting else None
    weak = {k: v for k, v in outcome.uses_status.items() if v not in (Verdict.PROVED.value, Verdict.CONFIRMED.value)}
    return {
        "id": claim.id,
        "paper": claim.paper,
        "label": claim.label,
        "variant": claim.variant,
        "title": claim.title,
        "statement": claim.statement,
        "form": claim.form,
        "reading": claim.reading,
        "hypotheses": list(claim.hypotheses),
        "verdict": outcome.verdict.value,
        "expected": claim.expected.value,
        "as_expected": outcome.as_expected,
        "scope": outcome.decision.scope,
        "reason": outcome.decision.reason or claim.pending,
        "methods": sorted({c["method"] for c in checks}),
        "uses": list(claim.uses),
        "uses_status": outcome.uses_status,
        "rests_on_unverified": sorted(weak),
        "parts": list(claim.parts),
        "evidence": checks,
        "counterexample": counterexample,
        "counterexample_check": refuting["name"] if refuting else None,
        "source": claim.source.as_json() if claim.source is not None else None,
        "severity": claim.severity or None,
        "severity_reason": claim.severity_reason or None,
    }


def severity_counts(run: RunResult) -> dict[str, dict[str, int]]:
    """Per paper, the REFUTED claims by severity: substantive, presentational, and not classified yet."""
    table: dict[str, dict[str, int]] = {}
    for o in run.outcomes:
        if o.verdict is Verdict.REFUTED and not o.claim.mutant_of:
            row = table.setdefault(o.claim.paper, {"substantive": 0, "presentational": 0, "unclassified": 0})
            row[o.claim.severity or "unclassified"] += 1
    return table


def results_document(run: RunResult, options: dict, mutants: RunResult | None = None,
                     mutation: dict | None = None, papers=()) -> dict:
    """The ``dqverify.results/1`` document.  Only ``generated`` and ``timing`` vary between
    runs with the same seed; everything else is deterministic.  With ``mutants`` (a run of
    :func:`run_mutants`) it also carries ``mutation`` (:func:`mutation_summary`) and ``mutants``.
    ``papers`` (:class:`~dqverify.proofs.registry.Paper` objects, e.g. ``registry.papers``) adds
    ``papers``: the title and source of every paper with a claim in the run (plugins included)."""
    document = {
        "schema": RESULTS_SCHEMA,
        "generated": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "environment": environment(),
        "seed": run.seed,
        "quick": run.quick,
        "options": options,
        "summary": {
            "claims": len(run.outcomes),
            "unexpected": [o.claim.id for o in run.unexpected()],
            "counts": run.counts(),
            "severity": severity_counts(run),
        },
        "claims": [_outcome_record(o) for o in run.outcomes],
        "timing": {"total_seconds": round(run.seconds, 3),
                   "claims": {o.claim.id: round(o.seconds, 3) for o in run.outcomes}},
    }
    in_run = {o.claim.paper for o in run.outcomes}
    described = {p.key: {"title": p.title, "source": p.source} for p in papers if p.key in in_run}
    if described:
        document["papers"] = described
    if mutants is not None:
        document["mutation"] = mutation
        document["mutants"] = [{**_outcome_record(o), "mutant_of": o.claim.mutant_of} for o in mutants.outcomes]
        document["timing"]["mutants_seconds"] = round(mutants.seconds, 3)
    return document
