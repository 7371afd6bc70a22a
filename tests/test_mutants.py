"""Mutation adequacy (issue #13): mutants are run as claims expected REFUTED, survivors are named,
and the score reaches the results JSON; the registry's own mutants are all killed (quick subset)."""
from __future__ import annotations

import json

import pytest

from dqverify.cli import claims as cli_claims
from dqverify.cli.main import main as cli_main
from dqverify.proofs.model import Check, CheckResult, Claim, Mutant, Verdict
from dqverify.proofs.registry import Registry, default_registry
from dqverify.proofs.runner import mutation_summary, run_mutants
from dqverify.proofs.model import CheckContext


def _check(outcome: str) -> Check:
    def run(context):
        if outcome == "refuted":
            return CheckResult("refuted", "one instance", "exact", {}, {"instance": 1}, 1, "fails")
        return CheckResult(outcome, "one instance", "exact", {}, None, 1)
    return Check(f"returns {outcome}", "exact", run)


def _claim() -> Claim:
    return Claim(id="axyb:toy", title="toy", statement="s", expected=Verdict.PROVED, checks=(_check("proved"),),
                 mutants=(Mutant("drop-a", "drop-condition", "condition a dropped", (_check("refuted"),)),
                          Mutant("flip-b", "flip-sign", "sign of b flipped", (_check("confirmed"),))))


def test_mutant_names_and_kinds_are_validated():
    with pytest.raises(ValueError, match="slug"):
        Mutant("Drop A", "drop-condition", "x", (_check("refuted"),))
    with pytest.raises(ValueError, match="kind"):
        Mutant("drop-a", "typo", "x", (_check("refuted"),))
    with pytest.raises(ValueError, match="no check"):
        Mutant("drop-a", "drop-condition", "x", ())


def test_a_refuted_mutant_is_killed_and_a_confirmed_one_survives():
    claim = _claim()
    run = run_mutants([claim], CheckContext())
    summary = mutation_summary([claim], run)
    assert (summary["declared"], summary["killed"], summary["score"]) == (2, 1, 0.5)
    assert [s["mutant"] for s in summary["survivors"]] == ["flip-b"]
    assert summary["per_claim"]["axyb:toy"]["survivors"] == ["flip-b"]
    assert summary["per_paper"]["axyb"] == {"declared": 2, "killed": 1, "score": 0.5}


def test_check_mutants_reports_the_survivor_and_exits_1(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cli_claims, "default_registry", lambda: Registry((_claim(),)))
    results = tmp_path / "r.json"
    assert cli_main(["check", "--mutants", "--no-progress", "--timeout", "0", "--output", str(results)]) == 1
    out = capsys.readouterr().out
    assert "1/2 mutants killed" in out and "axyb:toy~flip-b" in out
    document = json.loads(results.read_text())
    assert document["mutation"]["score"] == 0.5
    assert {m["id"]: m["verdict"] for m in document["mutants"]} == {"axyb:toy~drop-a": "REFUTED",
                                                                    "axyb:toy~flip-b": "CONFIRMED"}
    assert [c["id"] for c in document["claims"]] == ["axyb:toy"]


def test_without_mutants_nothing_about_them_is_written(tmp_path, monkeypatch):
    monkeypatch.setattr(cli_claims, "default_registry", lambda: Registry((_claim(),)))
    results = tmp_path / "r.json"
    assert cli_main(["check", "--no-progress", "--timeout", "0", "--output", str(results)]) == 0
    assert "mutation" not in json.loads(results.read_text())


def test_every_registered_mutant_is_well_formed():
    registry = default_registry()
    for claim in registry.claims:
        names = [m.name for m in claim.mutants]
        assert len(names) == len(set(names)), f"{claim.id}: duplicate mutant names"
        for mutant_claim in claim.mutant_claims():
            assert mutant_claim.expected is Verdict.REFUTED and mutant_claim.mutant_of == claim.id


def test_the_report_shows_the_mutation_score(tmp_path, monkeypatch):
    from dqverify.reports import render_html, render_tex

    monkeypatch.setattr(cli_claims, "default_registry", lambda: Registry((_claim(),)))
    results = tmp_path / "r.json"
    cli_main(["check", "--mutants", "--no-progress", "--timeout", "0", "--output", str(results)])
    document = json.loads(results.read_text())
    html = render_html(document, figs=[])
    assert "Mutation score" in html and "1 of 2 mutants killed (50.0%)" in html and "axyb:toy~flip-b" in html
    assert "1/2 killed" in html
    tex = render_tex(document, figs=[])
    assert "Mutation score" in tex and "50.0" in tex


QUICK_SUBSET = ("dqsys:thm3.2/(1)<=>(2)", "dqsys:cor3.3", "axyb:thm3.5/corrected", "axyb:lem2.8", "sdqo:thm3.2",
                "sdqo:eq8")


def test_the_registry_mutants_of_a_quick_subset_are_all_killed():
    """make test runs the declared mutants of a quick subset (the full set: `dqverify check --mutants`)."""
    registry = default_registry()
    claims = [registry.get(claim_id) for claim_id in QUICK_SUBSET]
    assert all(claim.mutants for claim in claims), [c.id for c in claims if not c.mutants]
    run = run_mutants(claims, CheckContext(seed=0, quick=True), timeout=300, jobs=2)
    summary = mutation_summary(claims, run)
    assert summary["declared"] == sum(len(c.mutants) for c in claims)
    assert summary["survivors"] == [], summary["survivors"]
    assert summary["score"] == 1.0
