"""Seed robustness (issue #13): every expected dqsys verdict holds for every seed, not a lucky one.

A REFUTED verdict rests on a constructed kind of instance (e.g. ``break ra2c2, (3.7) fails`` for
``dqsys:thm3.2/proof-steps``, an invertible A0 for ``dqsys:cor3.5``), and every CONFIRMED one on
coverage-directed kinds that each seed produces; so the verdicts must not depend on the seed.
"""
from __future__ import annotations

import pytest

from dqverify.proofs.runner import check, default_jobs, fork_available


@pytest.mark.parametrize("seed", range(10))
def test_every_dqsys_verdict_is_as_expected_for_seed(seed):
    # claims run side by side in forked children where possible (verdicts do not depend on it)
    parallel = {"timeout": 600, "jobs": default_jobs()} if fork_available() else {}
    run = check(paper="dqsys", quick=True, seed=seed, **parallel)
    wrong = [(o.claim.id, o.verdict.value, o.claim.expected.value, o.decision.reason) for o in run.unexpected()]
    assert not wrong, f"seed {seed}: {wrong}"
