"""Replay reproduces every stored counterexample (issue #13).

For every claim of the registry that is expected REFUTED (every paper), run it in quick mode,
write the results document as the command line would (through JSON), and replay the stored
counterexample with :func:`dqverify.proofs.replay.replay_claim`, as ``dqverify check --claim ID
--replay FILE`` does.  It must reproduce; for a sampled or symbolic check, the replay must rebuild
the very instance that was stored (the sampler sees the same ``tally.index`` and tally counts).
"""
from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from dqverify.proofs.model import CheckContext, Verdict
from dqverify.proofs.registry import default_registry
from dqverify.proofs.replay import replay_claim
from dqverify.proofs.runner import results_document, run_claims

REGISTRY = default_registry()
REFUTED = [c.id for c in REGISTRY.claims if c.expected is Verdict.REFUTED and not c.parts]


def test_there_are_refuted_claims_in_every_paper():
    assert {claim_id.split(":")[0] for claim_id in REFUTED} == {"axyb", "dqsys", "sdqo"}


@pytest.mark.parametrize("claim_id", REFUTED)
def test_the_stored_counterexample_replays(claim_id):
    claim = REGISTRY.get(claim_id)
    run = run_claims(REGISTRY, [claim], CheckContext(seed=0, quick=True))
    (outcome,) = run.outcomes
    assert outcome.verdict is Verdict.REFUTED, outcome.decision.reason
    document = json.loads(json.dumps(results_document(run, {"claim": [claim_id], "quick": True})))
    (record,) = document["claims"]
    assert record["counterexample"] and record["counterexample_check"]
    check = next(c for c in claim.checks if c.name == record["counterexample_check"])
    out = io.StringIO()
    code = replay_claim(claim, document, Path("results.json"), 0, True, out)
    assert code == 0, out.getvalue()
    assert "REPRODUCED" in out.getvalue()
    if getattr(check.replay, "kind", None) in ("sampled", "symbolic"):
        assert "agrees with the stored counterexample" in out.getvalue(), out.getvalue()
