"""The dqverify command line as a user runs it: exit codes, files, determinism, JUnit."""
from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from dataclasses import replace

import pytest

from dqverify.cli import claims as cli_claims
from dqverify.cli.main import main as cli_main
from dqverify.proofs.model import Verdict
from dqverify.proofs.registry import Registry, default_registry

FAST = ["--claim", "axyb:thm2.3", "--claim", "axyb:lem2.9", "--claim", "axyb:lem2.5", "--quick"]


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "dqverify", *args], capture_output=True, text=True, timeout=600)


def test_list_shows_ids_and_expected_verdicts():
    out = run_cli("list")
    assert out.returncode == 0
    assert "axyb:thm2.2" in out.stdout and "PROVED" in out.stdout and "REFUTED" in out.stdout
    assert "dqsys:thm3.2" in out.stdout and "sdqo:thm4.1" in out.stdout and "CONFIRMED" in out.stdout


def test_help_teaches():
    out = run_cli("check", "--help")
    assert out.returncode == 0
    for word in ("--paper", "--claim", "--quick", "--json", "--junit", "--seed", "REFUTED", "exit codes"):
        assert word in out.stdout


def test_check_writes_results_and_junit(tmp_path):
    results, junit = tmp_path / "r.json", tmp_path / "j.xml"
    out = run_cli("check", *FAST, "--json", str(results), "--junit", str(junit), "--seed", "3")
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Traceback" not in out.stderr
    document = json.loads(results.read_text())
    assert document["schema"] == "dqverify.results/1"
    assert document["seed"] == 3
    for key in ("python", "packages", "git_revision"):
        assert key in document["environment"]
    ids = [c["id"] for c in document["claims"]]
    assert set(ids) == {"axyb:thm2.3", "axyb:lem2.9", "axyb:lem2.5", "axyb:lem2.5/(a)", "axyb:lem2.5/(b)",
                        "axyb:lem2.5/(c)"}
    for record in document["claims"]:
        for key in ("id", "verdict", "expected", "scope", "statement", "evidence"):
            assert key in record
        assert record["verdict"] == record["expected"]
        assert record["scope"]
    tree = ET.parse(junit)
    root = tree.getroot()
    assert root.tag == "testsuites"
    cases = root.findall("./testsuite/testcase")
    assert len(cases) == len(ids)
    assert all(c.get("name") and c.get("classname") and c.get("time") is not None for c in cases)
    assert root.get("failures") == "0"


def _strip_volatile(document):
    document = dict(document)
    document.pop("generated")
    document.pop("timing")
    return document


def test_same_seed_gives_identical_results(tmp_path):
    first, second = tmp_path / "a.json", tmp_path / "b.json"
    for path in (first, second):
        assert run_cli("check", *FAST, "--seed", "5", "--json", str(path)).returncode == 0
    a, b = json.loads(first.read_text()), json.loads(second.read_text())
    assert _strip_volatile(a) == _strip_volatile(b)


@pytest.mark.parametrize("args, message", [
    (["check", "--claim", "axyb:nope"], "unknown claim id"),
    (["check", "--paper", "nonsense"], "unknown paper 'nonsense'"),     # checked after the plugins load (#16)
    (["check", "--seed", "x"], "invalid int"),
    (["frobnicate"], "invalid choice"),
    (["check", "--claim", "axyb:thm2.3", "--json", "/nonexistent-dir/r.json"], "does not exist"),
])
def test_usage_errors_exit_2_with_one_line(args, message):
    out = run_cli(*args)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert message in out.stderr
    error_lines = [line for line in out.stderr.splitlines() if line.startswith("dqverify: error")]
    assert len(error_lines) == 1


def test_a_changed_verdict_exits_1(monkeypatch, tmp_path, capsys):
    """Record a wrong expectation for one claim: check must exit 1 and name the claim."""
    registry = default_registry()
    claims = tuple(replace(c, expected=Verdict.REFUTED) if c.id == "axyb:thm2.3" else c for c in registry.claims)
    monkeypatch.setattr(cli_claims, "default_registry", lambda: Registry(claims))
    junit = tmp_path / "j.xml"
    code = cli_main(["check", "--claim", "axyb:thm2.3", "--quick", "--no-progress", "--junit", str(junit)])
    assert code == 1
    assert "axyb:thm2.3" in capsys.readouterr().out
    root = ET.parse(junit).getroot()
    assert root.get("failures") == "1"
    assert root.find("./testsuite/testcase/failure") is not None


def test_the_whole_axyb_paper_quick_is_as_expected(tmp_path):
    """Every registered axyb claim decides as recorded (quick scope), in-process."""
    results = tmp_path / "axyb.json"
    assert cli_main(["check", "--paper", "axyb", "--quick", "--no-progress", "--json", str(results)]) == 0
    document = json.loads(results.read_text())
    records = document["claims"]
    assert all(c["verdict"] != "NOT_CHECKED" for c in records), "every axyb statement is decided"
    assert {c["verdict"] for c in records} <= {"PROVED", "CONFIRMED", "REFUTED"}
    for record in records:
        if record["verdict"] == "REFUTED" and not record["parts"]:
            assert record["counterexample"], f"{record['id']} is REFUTED without a stored counterexample"
        if record["form"] == "corrected":
            printed = record["id"].split("/")[0]
            assert printed in {c["id"] for c in records}, "a corrected claim stands beside its printed claim"


@pytest.mark.parametrize("argv, dest, value", [
    (["check", "--output", "r.json"], "json", "r.json"),
    (["check", "--json", "r.json"], "json", "r.json"),
    (["report", "--output", "out"], "out", "out"),
    (["report", "--out", "out"], "out", "out"),
    (["solve", "axyb", "--input", "p.txt", "--output", "s.json"], "output", "s.json"),
    (["handeye", "--robot", "r", "--camera", "c", "--output", "h.json"], "output", "h.json"),
])
def test_one_flag_name_for_one_idea(argv, dest, value):
    """--output names the output of every command; the older spellings stay as aliases."""
    from dqverify.cli.main import build_parser

    args = build_parser().parse_args(argv)
    assert str(getattr(args, dest)) == value
