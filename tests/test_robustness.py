"""Robustness of ``dqverify check``: time budgets, Ctrl-C, replay, baselines, JUnit, fuzzed inputs."""
from __future__ import annotations

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dqverify.cli import claims as cli_claims
from dqverify.cli.main import main as cli_main
from dqverify.proofs.checks import sampled_check
from dqverify.proofs.junit import junit_xml
from dqverify.proofs.model import Check, CheckContext, CheckResult, Claim, Verdict
from dqverify.proofs.registry import Registry, default_registry
from dqverify.proofs.runner import RESULTS_SCHEMA, run_claims
from tests.signals_support import interrupt_a_running_check, running

ROOT = Path(__file__).resolve().parent.parent
REFUTED = ["axyb:thm3.5", "dqsys:cor3.5", "sdqo:prop3.1"]
SELECTION = [arg for claim in [*REFUTED, "axyb:thm2.3"] for arg in ("--claim", claim)]


# --- fixtures ------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """One quick run of three refuted claims and a proved one: results JSON and JUnit XML."""
    directory = tmp_path_factory.mktemp("run")
    results, junit = directory / "results.json", directory / "junit.xml"
    code = cli_main(["check", *SELECTION, "--quick", "--no-progress", "--json", str(results), "--junit", str(junit)])
    assert code == 0
    return results, junit


def _slow(seconds):
    def run(context):
        time.sleep(seconds)
        return CheckResult("proved", "slept", "exact")
    return run


def _fast(context):
    return CheckResult("proved", "instantly", "exact")


def _fake_registry(*extra: Claim) -> Registry:
    return Registry(tuple(extra))


def _claim(claim_id, *checks, expected=Verdict.PROVED):
    return Claim(id=claim_id, title="fake", statement="fake", expected=expected, checks=tuple(checks))


# --- 1. time budget ------------------------------------------------------------------------------

def test_a_claim_over_its_budget_is_inconclusive_and_the_run_goes_on(monkeypatch, tmp_path, capsys):
    registry = _fake_registry(_claim("axyb:slow", Check("sleeps", "exact", _slow(60))),
                              _claim("axyb:fast", Check("returns", "exact", _fast)))
    monkeypatch.setattr(cli_claims, "default_registry", lambda: registry)
    results = tmp_path / "r.json"
    began = time.monotonic()
    code = cli_main(["check", "--timeout", "1", "--no-progress", "--json", str(results)])
    assert time.monotonic() - began < 15
    assert code == 1                                    # the slow claim was expected PROVED
    records = {r["id"]: r for r in json.loads(results.read_text())["claims"]}
    assert records["axyb:slow"]["verdict"] == "INCONCLUSIVE"
    assert records["axyb:slow"]["reason"] == "exceeded the 1 s budget"
    assert records["axyb:slow"]["evidence"][0]["outcome"] == "inconclusive"
    assert records["axyb:fast"]["verdict"] == "PROVED"
    assert "axyb:slow" in capsys.readouterr().out


def test_a_check_that_kills_its_process_is_inconclusive(monkeypatch, tmp_path):
    def dies(context):
        os._exit(3)
    registry = _fake_registry(_claim("axyb:dies", Check("exits", "exact", dies)),
                              _claim("axyb:fast", Check("returns", "exact", _fast)))
    monkeypatch.setattr(cli_claims, "default_registry", lambda: registry)
    results = tmp_path / "r.json"
    assert cli_main(["check", "--timeout", "5", "--no-progress", "--json", str(results)]) == 1
    records = {r["id"]: r for r in json.loads(results.read_text())["claims"]}
    assert records["axyb:dies"]["verdict"] == "INCONCLUSIVE"
    assert "exit code 3" in records["axyb:dies"]["reason"]
    assert records["axyb:fast"]["verdict"] == "PROVED"


@pytest.mark.parametrize("jobs", ["1", "2", "3"])
def test_parallel_jobs_keep_budgets_and_registry_order(monkeypatch, tmp_path, jobs):
    """Two slow claims at once under --jobs 2 take one budget, not two; the results keep the
    registry's order whatever order the children finish in."""
    registry = _fake_registry(_claim("axyb:slow-a", Check("sleeps", "exact", _slow(60))),
                              _claim("axyb:slow-b", Check("sleeps", "exact", _slow(60))),
                              _claim("axyb:fast", Check("returns", "exact", _fast)),
                              _claim("axyb:nap", Check("naps", "exact", _slow(0.3))))
    monkeypatch.setattr(cli_claims, "default_registry", lambda: registry)
    results = tmp_path / "r.json"
    began = time.monotonic()
    assert cli_main(["check", "--timeout", "2", "--jobs", jobs, "--no-progress", "--json", str(results)]) == 1
    elapsed = time.monotonic() - began
    records = json.loads(results.read_text())["claims"]
    assert [r["id"] for r in records] == ["axyb:slow-a", "axyb:slow-b", "axyb:fast", "axyb:nap"]
    assert [r["verdict"] for r in records] == ["INCONCLUSIVE", "INCONCLUSIVE", "PROVED", "PROVED"]
    assert all(r["reason"] == "exceeded the 2 s budget" for r in records[:2])
    if jobs != "1":
        assert elapsed < 3.9            # both budgets ran side by side (one after the other is >= 4 s)


def test_parallel_run_gives_the_same_results_as_a_sequential_one(tmp_path):
    documents = []
    for jobs in ("1", "2"):
        out = tmp_path / f"r{jobs}.json"
        assert cli_main(["check", *SELECTION, "--quick", "--no-progress", "--jobs", jobs, "--json", str(out)]) == 0
        document = json.loads(out.read_text())
        for key in ("generated", "timing", "environment"):
            document.pop(key, None)
        documents.append(document)
    assert documents[0] == documents[1]


@pytest.mark.parametrize("value", ["0", "-1", "two"])
def test_a_bad_jobs_value_is_a_usage_error(value, capsys):
    assert cli_main(["check", "--jobs", value]) == 2
    assert "--jobs" in capsys.readouterr().err


def test_timeout_zero_runs_in_process(monkeypatch):
    registry = _fake_registry(_claim("axyb:fast", Check("returns", "exact", _fast)))
    monkeypatch.setattr(cli_claims, "default_registry", lambda: registry)
    assert cli_main(["check", "--timeout", "0", "--no-progress"]) == 0


def test_without_fork_the_checks_run_in_process_with_a_warning(monkeypatch, capsys):
    from dqverify.proofs import runner

    monkeypatch.setattr(runner, "fork_available", lambda: False)
    monkeypatch.setattr(runner, "_WARNED", [])
    registry = _fake_registry(_claim("axyb:fast", Check("returns", "exact", _fast)))
    monkeypatch.setattr(cli_claims, "default_registry", lambda: registry)
    assert cli_main(["check", "--timeout", "5", "--no-progress"]) == 0
    assert "warning: the 'fork' start method is unavailable" in capsys.readouterr().err


@pytest.mark.parametrize("value", ["-1", "x", "nan", "inf"])
def test_a_bad_timeout_is_a_usage_error(value, capsys):
    assert cli_main(["check", "--timeout", value]) == 2
    assert "Traceback" not in capsys.readouterr().err


# --- 2. Ctrl-C -----------------------------------------------------------------------------------

@pytest.mark.parametrize("jobs", [1, 2])
def test_ctrl_c_kills_the_children_exits_130_and_writes_nothing(tmp_path, jobs):
    """Exit code 130, one line, the old results file kept, the child gone (one claim at a time,
    and in the parallel runner)."""
    interrupt_a_running_check(tmp_path, signal.SIGINT, jobs=jobs)


def _fork_then(monkeypatch, in_parent=None, in_child=None):
    """Make ``os.fork`` (as multiprocessing calls it) run ``in_parent`` / ``in_child`` right after
    the fork, where CPython runs the at-fork hooks."""
    real_fork = os.fork

    def fork():
        pid = real_fork()
        if pid == 0 and in_child:
            try:
                in_child()
            except BaseException:                # never let a forked copy of pytest run on
                os._exit(3)
        elif pid and in_parent:
            in_parent()
        return pid
    monkeypatch.setattr(os, "fork", fork)


def _ctrl_c_inside_an_at_fork_hook(swallowed):
    """Ctrl-C arriving while the parent forks: CPython runs ``logging``'s at-fork hook first, and a
    KeyboardInterrupt raised there is only printed, then lost (issue #19: the parent then waited
    for the claim).  Here the hook is played by a ``try``/``except`` that records what it catches."""
    def hook():
        try:
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(100_000):             # bytecode: the handler runs here unless held
                pass
        except KeyboardInterrupt:
            swallowed.append(True)
    return hook


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_ctrl_c_during_the_fork_is_raised_after_the_child_is_registered(monkeypatch, tmp_path, jobs):
    pidfile = tmp_path / "child.pid"

    def slow(context):
        pidfile.write_text(str(os.getpid()))
        time.sleep(60)
        return CheckResult("proved", "slept", "exact")
    swallowed: list[bool] = []
    _fork_then(monkeypatch, in_parent=_ctrl_c_inside_an_at_fork_hook(swallowed))
    claims = [_claim("axyb:slow", Check("sleeps", "exact", slow)), _claim("axyb:slow2", Check("sleeps", "exact", slow))]
    began = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        run_claims(_fake_registry(*claims), claims, CheckContext(), timeout=300, jobs=jobs)
    assert not swallowed, "the Ctrl-C was raised inside the fork's hooks"
    assert time.monotonic() - began < 50, "the Ctrl-C waited for the claim"
    assert not multiprocessing.active_children()
    if pidfile.exists():
        pid = int(pidfile.read_text())
        for _ in range(100):
            if not running(pid):
                break
            time.sleep(0.05)
        assert not running(pid), "the child process still runs"


def test_a_ctrl_c_that_reaches_a_new_child_does_not_break_it(monkeypatch):
    """A terminal sends Ctrl-C to the whole process group: a child that gets it before it
    installed its own handlers must not die with a traceback (the parent alone decides)."""
    def ctrl_c():
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(100_000):                 # bytecode: the handler runs here unless held
            pass
    _fork_then(monkeypatch, in_child=ctrl_c)
    claims = [_claim("axyb:fast", Check("at once", "exact", _fast))]
    run = run_claims(_fake_registry(*claims), claims, CheckContext(), timeout=60, jobs=1)
    assert [o.verdict for o in run.outcomes] == [Verdict.PROVED], run.outcomes[0].decision.reason


def test_signals_held_are_raised_at_the_end_of_the_block_through_their_handlers():
    from dqverify.proofs.runner import _signals_held

    reached = []
    with pytest.raises(KeyboardInterrupt):
        with _signals_held():
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(100_000):
                pass
            reached.append(True)
    assert reached and signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with _signals_held():                            # nothing held: nothing raised
        pass


def test_a_ctrl_c_while_the_command_line_loads_is_raised_once_it_has_loaded(monkeypatch, capsys):
    """Issue #19: a Ctrl-C during start-up landed inside third-party imports, where mpmath's bare
    ``except:`` around ``import gmpy2`` swallowed it (the check then ran to the end) and gmpy2's
    PyRun_String left CPython's "unhandled KeyboardInterrupt" flag set (exit code -2 after the
    message).  The command line holds signals while it loads and raises them afterwards."""
    from dqverify.cli import check as check_cli
    from dqverify.cli import main as main_module

    real_build_parser = main_module.build_parser

    def loading():
        try:                                     # like mpmath's import of gmpy2
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(100_000):
                pass
        except:                                  # noqa: E722 - the point of the test
            pytest.fail("the Ctrl-C was raised inside the imports")
        return real_build_parser()

    def must_not_run(args):
        raise AssertionError("the command ran after the Ctrl-C")
    monkeypatch.setattr(main_module, "build_parser", loading)
    monkeypatch.setattr(check_cli, "run", must_not_run)
    capsys.readouterr()
    assert cli_main(["check", "--claim", "axyb:def2.1", "--quick"]) == 130
    assert capsys.readouterr().err == "dqverify: interrupted; nothing was written\n"
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


# --- 3. replay -----------------------------------------------------------------------------------

def test_refuted_records_name_the_check_of_their_counterexample(quick_run):
    document = json.loads(quick_run[0].read_text())
    for record in document["claims"]:
        if record["id"] in REFUTED:
            names = [e["name"] for e in record["evidence"] if e["counterexample"]]
            assert record["counterexample_check"] == names[0]
            assert record["counterexample"] == record["evidence"][[e["name"] for e in record["evidence"]]
                                                                 .index(names[0])]["counterexample"]
        else:
            assert record["counterexample_check"] is None


@pytest.mark.parametrize("claim", REFUTED)
def test_replay_of_a_refuted_claim_reproduces(claim, quick_run, capsys):
    assert cli_main(["check", "--claim", claim, "--replay", str(quick_run[0])]) == 0
    out = capsys.readouterr().out
    assert "REPRODUCED" in out and claim in out


def test_replay_from_a_claim_record_and_from_a_bare_counterexample(quick_run, tmp_path, capsys):
    document = json.loads(quick_run[0].read_text())
    records = {r["id"]: r for r in document["claims"]}
    record_file, bare_file = tmp_path / "record.json", tmp_path / "bare.json"
    for claim in ("dqsys:cor3.5", "axyb:thm3.5"):
        record_file.write_text(json.dumps(records[claim]))
        assert cli_main(["check", "--claim", claim, "--replay", str(record_file)]) == 0
        bare_file.write_text(json.dumps(records[claim]["counterexample"]))  # the check is found by its kind
        assert cli_main(["check", "--claim", claim, "--replay", str(bare_file)]) == 0
    assert "REPRODUCED" in capsys.readouterr().out
    assert cli_main(["check", "--claim", "axyb:thm2.3", "--replay", str(record_file)]) == 2
    assert "holds the record of claim 'axyb:thm3.5'" in capsys.readouterr().err


def test_symbolic_replay_by_inputs_by_seed_and_generically(quick_run):
    record = next(r for r in json.loads(quick_run[0].read_text())["claims"] if r["id"] == "axyb:thm3.5")
    check = next(c for c in default_registry().get("axyb:thm3.5").checks if c.name == record["counterexample_check"])
    stored = record["counterexample"]
    by_inputs = check.replay(stored)
    assert by_inputs.outcome == "refuted" and "stored integer inputs" in by_inputs.scope
    assert by_inputs.counterexample["inputs"] == stored["inputs"]
    by_seed = check.replay({**stored, "inputs": {"not": "these"}})
    assert by_seed.outcome == "refuted" and "stored seed" in by_seed.scope
    assert by_seed.counterexample["inputs"] == stored["inputs"]       # the search is deterministic
    generic = check.replay({k: v for k, v in stored.items() if k not in ("inputs", "seed")})
    assert generic.outcome == "refuted" and "generic symbols" in generic.scope
    with pytest.raises(ValueError):
        check.replay({**stored, "sizes": "large"})


def test_replay_of_a_claim_without_counterexample_exits_2(quick_run, capsys):
    assert cli_main(["check", "--claim", "axyb:thm2.3", "--replay", str(quick_run[0])]) == 2
    err = capsys.readouterr().err
    assert "axyb:thm2.3 has no stored counterexample (verdict PROVED)" in err
    assert len(err.strip().splitlines()) == 1


def test_replay_usage_errors(quick_run, capsys):
    assert cli_main(["check", "--replay", str(quick_run[0])]) == 2
    assert "exactly one --claim" in capsys.readouterr().err
    assert cli_main(["check", "--claim", "axyb:thm3.5", "--replay", str(quick_run[0]), "--json", "x.json"]) == 2
    assert "cannot be combined" in capsys.readouterr().err
    assert cli_main(["check", "--claim", "axyb:nope", "--replay", str(quick_run[0])]) == 2
    assert "unknown claim id" in capsys.readouterr().err


def test_replay_that_no_longer_fails_exits_1(monkeypatch, tmp_path, capsys):
    passing = Check("always holds", "exact", sampled_check(lambda rng, tally: None, 3, 2, "exact", "fake", "nothing"))
    monkeypatch.setattr(cli_claims, "default_registry", lambda: _fake_registry(_claim("axyb:fixed", passing)))
    stored = tmp_path / "c.json"
    stored.write_text(json.dumps({"seed": [12345, 0], "part": "it failed once"}))
    assert cli_main(["check", "--claim", "axyb:fixed", "--replay", str(stored)]) == 1
    assert "NOT REPRODUCED" in capsys.readouterr().out


# --- 4. baseline ---------------------------------------------------------------------------------

def _baseline_check(path, capsys):
    code = cli_main(["check", *SELECTION, "--quick", "--no-progress", "--baseline", str(path)])
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    return code, captured


def test_baseline_identical_exits_0(quick_run, capsys):
    code, captured = _baseline_check(quick_run[0], capsys)
    assert code == 0
    assert "baseline: 4 unchanged, 0 changed, 0 missing, 0 new" in captured.out


def test_baseline_with_a_changed_verdict_exits_1(quick_run, tmp_path, capsys):
    document = json.loads(quick_run[0].read_text())
    for record in document["claims"]:
        if record["id"] == "dqsys:cor3.5":
            record["verdict"] = "CONFIRMED"
    changed = tmp_path / "changed.json"
    changed.write_text(json.dumps(document))
    code, captured = _baseline_check(changed, capsys)
    assert code == 1
    row = next(line for line in captured.out.splitlines() if "dqsys:cor3.5" in line)
    assert "CONFIRMED" in row and "REFUTED" in row
    assert row.index("CONFIRMED") < row.index("REFUTED")             # claim, baseline, now


def test_baseline_missing_claims_fail_and_new_claims_do_not(quick_run, tmp_path, capsys):
    document = json.loads(quick_run[0].read_text())
    document["claims"] = [r for r in document["claims"] if r["id"] != "axyb:thm2.3"]
    fewer = tmp_path / "fewer.json"
    fewer.write_text(json.dumps(document))
    code, captured = _baseline_check(fewer, capsys)
    assert code == 0 and "axyb:thm2.3 PROVED" in captured.out and "1 new" in captured.out
    document["claims"].append({"id": "axyb:retired", "verdict": "PROVED"})
    fewer.write_text(json.dumps(document))
    code, captured = _baseline_check(fewer, capsys)
    assert code == 1 and "axyb:retired" in captured.out and "1 missing" in captured.out


@pytest.mark.parametrize("content, message", [
    ("{not json", "is not JSON"),
    ('{"schema": "something/2", "claims": []}', "has schema 'something/2'"),
    (json.dumps({"schema": RESULTS_SCHEMA, "claims": {}}), "no list of claims"),
    (json.dumps({"schema": RESULTS_SCHEMA, "claims": [{"id": "axyb:thm2.3", "verdict": "TRUE"}]}), "no valid verdict"),
    (json.dumps([1, 2]), "not a results document"),
    (json.dumps({"schema": RESULTS_SCHEMA, "claims": []}), "has no claims"),
])
def test_malformed_baseline_exits_2_with_one_line(content, message, tmp_path, capsys):
    path = tmp_path / "baseline.json"
    path.write_text(content)
    code, captured = _baseline_check(path, capsys)
    assert code == 2
    assert message in captured.err
    assert len(captured.err.strip().splitlines()) == 1
    assert captured.out == ""                     # nothing ran


def test_baseline_that_does_not_exist_exits_2(tmp_path, capsys):
    code, captured = _baseline_check(tmp_path / "nowhere.json", capsys)
    assert code == 2 and "does not exist" in captured.err


# --- 5. JUnit ------------------------------------------------------------------------------------

_CASE_RESULTS = {"failure", "error", "skipped"}


def _number(element, name, integer=True):
    value = element.get(name)
    assert value is not None, f"<{element.tag}> lacks the required attribute {name}"
    number = int(value) if integer else float(value)
    assert number >= 0, f"<{element.tag} {name}={value!r}> is negative"
    return number


def validate_junit(text: str) -> None:
    """The common JUnit XML rules (the Jenkins/Ant junit.xsd that CI tools read)."""
    root = ET.fromstring(text.encode("utf-8"))
    assert root.tag == "testsuites"
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    total_time = 0.0
    suites = list(root)
    assert suites and all(s.tag == "testsuite" for s in suites)
    for suite in suites:
        assert suite.get("name"), "a testsuite needs a name"
        declared = {key: _number(suite, key) for key in totals}
        suite_time = _number(suite, "time", integer=False)
        counted = dict.fromkeys(totals, 0)
        seen_case = False
        for child in suite:
            assert child.tag in ("properties", "testcase", "system-out", "system-err"), child.tag
            if child.tag != "testcase":
                assert not seen_case or child.tag != "properties", "properties come first"
                continue
            seen_case = True
            counted["tests"] += 1
            assert child.get("name") and child.get("classname")
            _number(child, "time", integer=False)
            kinds = [c.tag for c in child if c.tag in _CASE_RESULTS]
            assert len(kinds) <= 1, "a testcase has at most one of failure, error, skipped"
            order = [c.tag for c in child]
            assert set(order) <= _CASE_RESULTS | {"system-out", "system-err"}
            if kinds:
                assert order.index(kinds[0]) == 0, "the result element comes before system-out"
                element = child.find(kinds[0])
                if kinds[0] in ("failure", "error"):
                    assert element.get("message"), f"<{kinds[0]}> needs a message"
                counted[{"failure": "failures", "error": "errors", "skipped": "skipped"}[kinds[0]]] += 1
        assert counted == declared, f"suite {suite.get('name')}: declared {declared}, counted {counted}"
        for key in totals:
            totals[key] += declared[key]
        total_time += suite_time
    for key in ("tests", "failures", "errors"):
        assert _number(root, key) == totals[key]
    if root.get("skipped") is not None:
        assert _number(root, "skipped") == totals["skipped"]
    if root.get("time") is not None:
        assert abs(_number(root, "time", integer=False) - total_time) < 0.01


def test_junit_of_a_run_is_valid(quick_run):
    validate_junit(quick_run[1].read_text(encoding="utf-8"))


def test_junit_with_failures_skips_and_odd_text_is_valid(quick_run):
    document = json.loads(quick_run[0].read_text())
    first, second = document["claims"][0], document["claims"][1]
    first.update(as_expected=False, verdict="INCONCLUSIVE", reason="exceeded\x00 the <1> s & \"budget\"")
    second.update(verdict="NOT_CHECKED", expected="NOT_CHECKED", reason="")
    document["claims"].append({**first, "id": "sdqo:other", "paper": "sdqo", "reason": "\x1b[31m"})
    text = junit_xml(document)
    validate_junit(text)
    root = ET.fromstring(text.encode("utf-8"))
    assert root.get("failures") == "2" and root.get("skipped") == "1"


def test_the_validator_rejects_broken_junit():
    good = '<testsuites tests="1" failures="0" errors="0"><testsuite name="a" tests="1" failures="0" errors="0" ' \
           'skipped="0" time="0.1"><testcase name="x" classname="c" time="0.1"/></testsuite></testsuites>'
    validate_junit(good)
    for broken in (good.replace('failures="0" errors="0" skipped', 'failures="1" errors="0" skipped'),
                   good.replace(' time="0.1"><testcase', '><testcase'),
                   good.replace('<testcase name="x" classname="c" time="0.1"/>',
                                '<testcase name="x" classname="c" time="0.1"><failure/></testcase>'),
                   good.replace('time="0.1"/>', 'time="fast"/>')):
        with pytest.raises((AssertionError, ValueError)):
            validate_junit(broken)


# --- 6. fuzzed files -----------------------------------------------------------------------------

FUZZ = settings(max_examples=25, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

_json = st.recursive(st.none() | st.booleans() | st.integers(-10, 10) | st.floats(allow_nan=False) | st.text(max_size=8),
                     lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
                     max_leaves=12)
_raw = st.binary(max_size=300) | st.text(max_size=300)


def _as_bytes(content) -> bytes:
    if isinstance(content, bytes):
        return content
    if isinstance(content, str):
        return content.encode("utf-8", errors="surrogatepass")
    return json.dumps(content).encode()


def _run_fuzzed(capsys, argv) -> int:
    capsys.readouterr()
    code = cli_main(argv)
    captured = capsys.readouterr()
    assert "Traceback" not in captured.out + captured.err
    assert code == 2, (argv, code, captured.err[-300:])
    assert len([line for line in captured.err.splitlines() if line.startswith("dqverify: error")]) == 1
    return code


def _not_a_valid_baseline(claims) -> bool:
    verdicts = {v.value for v in Verdict}
    return not isinstance(claims, list) or not claims or any(
        not isinstance(r, dict) or not isinstance(r.get("id"), str) or r.get("verdict") not in verdicts
        for r in claims)


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@FUZZ
@given(content=_raw | _json.filter(lambda v: not isinstance(v, dict) or v.get("schema") != RESULTS_SCHEMA)
       | st.builds(lambda c: {"schema": RESULTS_SCHEMA, "claims": c}, _json.filter(_not_a_valid_baseline)))
def test_fuzz_baseline(content, fuzz_dir, capsys):
    path = fuzz_dir / "baseline.json"
    path.write_bytes(_as_bytes(content))
    _run_fuzzed(capsys, ["check", "--claim", "axyb:thm2.3", "--quick", "--no-progress", "--baseline", str(path)])


_bad_counterexample = _json.filter(lambda v: not isinstance(v, dict) or "seed" not in v)


@FUZZ
@given(content=_raw | _json
       | st.builds(lambda c, name: {"id": "dqsys:cor3.5", "verdict": "REFUTED", "counterexample": c,
                                    "counterexample_check": name}, _bad_counterexample, st.none() | st.text(max_size=8))
       | st.builds(lambda c: {"schema": RESULTS_SCHEMA, "claims": [{"id": "dqsys:cor3.5", "counterexample": c}]},
                   _bad_counterexample))
def test_fuzz_replay(content, fuzz_dir, capsys):
    if isinstance(content, dict) and isinstance(content.get("seed"), list):
        content = {**content, "seed": "not a seed"}
    path = fuzz_dir / "replay.json"
    path.write_bytes(_as_bytes(content))
    _run_fuzzed(capsys, ["check", "--claim", "dqsys:cor3.5", "--replay", str(path)])


@FUZZ
@given(content=_raw | _json.filter(lambda v: not isinstance(v, dict) or v.get("schema") != RESULTS_SCHEMA)
       | st.builds(lambda c: {"schema": RESULTS_SCHEMA, "claims": c},
                   _json.filter(lambda c: not isinstance(c, list)
                                or any(not isinstance(r, dict) or "id" not in r for r in c))))
def test_fuzz_report_results(content, fuzz_dir, capsys):
    path = fuzz_dir / "results.json"
    path.write_bytes(_as_bytes(content))
    _run_fuzzed(capsys, ["report", "--results", str(path), "--out", str(fuzz_dir / "out"), "--format", "html"])


@FUZZ
@given(content=_raw | _json | st.builds(lambda m: {"schema": "dqverify.problem/1", "problem": "axyb", **m},
                                        st.dictionaries(st.sampled_from("ABC"), _json, max_size=3)))
def test_fuzz_solve_input(content, fuzz_dir, capsys):
    path = fuzz_dir / "problem.txt"
    path.write_bytes(_as_bytes(content))
    _run_fuzzed(capsys, ["solve", "axyb", "--input", str(path)])


@FUZZ
@given(robot=_raw | _json, camera=_raw | _json)
def test_fuzz_handeye_files(robot, camera, fuzz_dir, capsys):
    robot_path, camera_path = fuzz_dir / "robot.txt", fuzz_dir / "camera.txt"
    robot_path.write_bytes(_as_bytes(robot))
    camera_path.write_bytes(_as_bytes(camera))
    _run_fuzzed(capsys, ["handeye", "--robot", str(robot_path), "--camera", str(camera_path)])


@FUZZ
@given(argv=st.lists(st.sampled_from(["check", "--claim", "--replay", "--baseline", "--timeout", "--seed", "--paper",
                                      "-1", "x", "", "axyb", "axyb:thm2.3", "--json", "/nonexistent/r.json",
                                      "--junit", "report", "solve", "handeye", "--input", "--results"]),
                     min_size=1, max_size=6))
def test_fuzz_argument_parsing(argv, capsys):
    """Random argument lists end with a code and at most one error line, never a traceback.

    Lists that would start a real run of the checks are skipped: only parsing is fuzzed."""
    runs = argv[0] == "check" and "--replay" not in argv and "--baseline" not in argv
    if runs or argv[0] == "report":
        argv = [*argv, "--paper", "nonsense"]        # make sure nothing runs: an invalid choice
    capsys.readouterr()
    code = cli_main(argv)
    captured = capsys.readouterr()
    assert "Traceback" not in captured.out + captured.err
    assert code in (0, 1, 2)
    assert len([line for line in captured.err.splitlines() if line.startswith("dqverify: error")]) <= 1


def test_jobs_with_timeout_zero_is_a_usage_error(capsys):
    assert cli_main(["check", "--jobs", "2", "--timeout", "0", "--quick"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--timeout 0" in err[0]


@pytest.mark.parametrize("argv", [["check", "--paper", "nope"], ["check", "--seed", "abc"],
                                  ["solve", "axyb"], ["solve", "axyb", "--input", "x", "--tier", "quad"]])
def test_argument_errors_are_one_line_with_a_help_pointer(argv):
    out = subprocess.run([sys.executable, "-m", "dqverify", *argv], capture_output=True, text=True, cwd=ROOT,
                         timeout=60)
    lines = out.stderr.strip().splitlines()
    assert out.returncode == 2 and len(lines) == 1, out.stderr
    assert lines[0].startswith("dqverify: error:") and "--help" in lines[0]


@pytest.mark.parametrize("content, words", [
    ('{"matrices": {}}', ['no "schema" field', "dqverify.problem/1"]),
    ("[1, 2]", ["must be a JSON object"]),
    ('{"schema": "dqverify.problem/1", "problem": 5, "matrices": {"A": [[[1,0,0,0,0,0,0,0]]]}}',
     ['"problem" must be a string']),
])
def test_problem_json_mistakes_get_plain_messages(tmp_path, content, words):
    path = tmp_path / "p.json"
    path.write_text(content)
    out = subprocess.run([sys.executable, "-m", "dqverify", "solve", "axyb", "--input", str(path)],
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
    for word in words:
        assert word in out.stderr
