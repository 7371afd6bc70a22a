"""Every expected verdict of papers axyb and sdqo holds for every seed 0-9, in quick mode (issue #13).

A verdict that needs a lucky draw (a refutation found only by some seeds, a required kind of
instance met only by some) is a bug of its generator; this test runs the claims through
:func:`dqverify.proofs.runner.check` in-process for each seed and asserts every verdict.

What is re-run per seed: every check whose outcome can depend on the seed, i.e. the sampled
checks (``sampled_check``) and the witness searches of ``sdqo:prop3.1/converse``.  The other
checks (symbolic identities, reductions to structure constants, the examples, the citation
index) draw nothing from the seed that can change their outcome, so they run once (seed 0) and
their results are reused for every seed; the verdicts are then computed by the runner as usual.

To keep the run time modest, ``axyb:alg4.1/corrected`` and ``axyb:alg4.3/corrected`` (every tier
against brute force, about 6 s per seed each) run for seeds 0-2 only; their samplers alternate the
consistent and inconsistent kinds by construction, so no required kind depends on the seed.
Claims whose checks are all seed-independent are not repeated at all.
"""
from __future__ import annotations

import dataclasses

import pytest

from dqverify.proofs.model import Check, CheckContext
from dqverify.proofs.registry import Registry, default_registry
from dqverify.proofs.runner import _run_check, check

SEEDS = tuple(range(10))
#: claim -> the number of seeds it runs for (the rest run for every seed in SEEDS)
SLOW = {"axyb:alg4.1/corrected": 3, "axyb:alg4.3/corrected": 3}
PAPERS = ("axyb", "sdqo")


def _seed_dependent(check_: Check) -> bool:
    replay = getattr(check_.run, "replay", None)
    return getattr(replay, "kind", "") == "sampled" or "_converse_witness" in getattr(check_.run, "__qualname__", "")


def _frozen(check_: Check, result) -> Check:
    """The check with its (seed-independent) result computed once."""
    return Check(check_.name, check_.method, lambda context, stored=result: stored, check_.description, check_.role)


@pytest.fixture(scope="module")
def seeded_registry():
    """All claims; the seed-dependent ones with their seed-independent checks run once and frozen."""
    base = default_registry()
    chosen, claims = [], []
    for claim in base.claims:
        if claim.paper in PAPERS and not claim.parts and any(_seed_dependent(c) for c in claim.checks):
            context = CheckContext(seed=0, quick=True)
            checks = tuple(c if _seed_dependent(c) else _frozen(c, _run_check(c, context)) for c in claim.checks)
            claim = dataclasses.replace(claim, checks=checks)
            chosen.append(claim.id)
        claims.append(claim)
    return Registry(tuple(claims)), chosen


def test_the_selection_covers_every_sampled_claim(seeded_registry):
    registry, chosen = seeded_registry
    sampled = {c.id for c in default_registry().claims
               if c.paper in PAPERS and any(getattr(getattr(k.run, "replay", None), "kind", "") == "sampled"
                                            for k in c.checks)}
    assert sampled <= set(chosen)
    assert "sdqo:prop3.1/converse" in chosen
    assert set(SLOW) <= set(chosen)


@pytest.mark.parametrize("seed", SEEDS)
def test_every_verdict_holds_for_the_seed(seeded_registry, seed):
    registry, chosen = seeded_registry
    ids = [claim_id for claim_id in chosen if seed < SLOW.get(claim_id, len(SEEDS))]
    run = check(ids, quick=True, seed=seed, registry=registry)
    wrong = [(o.claim.id, o.verdict.value, o.claim.expected.value, o.decision.reason) for o in run.outcomes
             if not o.as_expected]
    assert not wrong, f"seed {seed}: {wrong}"


def test_every_decided_statement_has_mutants():
    """Every PROVED or CONFIRMED claim of axyb and sdqo (but those made of parts) declares mutants, with
    unique names; each confirmed example has one per printed number and direction."""
    from dqverify.proofs.model import Verdict
    from dqverify.proofs.papers.axyb import examples

    for claim in default_registry().claims:
        if claim.paper not in PAPERS or claim.parts or claim.expected not in (Verdict.PROVED, Verdict.CONFIRMED):
            continue
        names = [m.name for m in claim.mutants]
        assert names, f"{claim.id} has no mutant"
        assert len(names) == len(set(names)), claim.id
    for key in ("ex4.2", "ex4.4/general/corrected"):
        ex = examples.example(key)
        names = {m.name for m in default_registry().get(f"axyb:{key}").mutants}
        for label in ex.output_labels:
            assert {f"entry-{examples._slug(label)}+0.05", f"entry-{examples._slug(label)}-0.05"} <= names
        for label in ex.input_labels:
            assert {f"input-{examples._slug(label)}+0.2", f"input-{examples._slug(label)}-0.2"} <= names
        assert "residual+0.05" in names
