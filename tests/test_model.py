"""Verdicts are computed, and a false statement is REFUTED with a counterexample that replays."""
from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from dqverify.numeric import EXACT, DQMatrix
from dqverify.proofs.checks import SymbolicCase, sampled_check, symbolic_identity_check
from dqverify.proofs.model import CheckContext, CheckResult, Verdict, combine, combine_parts
from dqverify.symbolic import DualQuaternionMatrix as SDQ


def _r(outcome, method="exact", **kw):
    if outcome == "refuted":
        kw.setdefault("counterexample", {"x": 1})
    return CheckResult(outcome, "scope", method, **kw)


@pytest.mark.parametrize("outcomes, verdict", [
    ([], Verdict.NOT_CHECKED),
    ([("proved", "symbolic")], Verdict.PROVED),
    ([("proved", "symbolic"), ("confirmed", "exact")], Verdict.CONFIRMED),
    ([("proved", "symbolic"), ("refuted", "exact")], Verdict.REFUTED),
    ([("confirmed", "exact"), ("inconclusive", "mp")], Verdict.INCONCLUSIVE),
    ([("vacuous", "exact")], Verdict.VACUOUS),
    ([("vacuous", "exact"), ("confirmed", "exact")], Verdict.INCONCLUSIVE),
    ([("confirmed", "float64")], Verdict.INCONCLUSIVE),
    ([("confirmed", "float64"), ("confirmed", "mp")], Verdict.CONFIRMED),
])
def test_combination_rules(outcomes, verdict):
    assert combine([_r(o, m) for o, m in outcomes]).verdict is verdict


def test_corroborating_check_does_not_weaken_a_proof_but_can_refute():
    proved, confirmed, refuted = _r("proved", "symbolic"), _r("confirmed"), _r("refuted")
    assert combine([proved, confirmed], ["decide", "corroborate"]).verdict is Verdict.PROVED
    assert combine([proved, refuted], ["decide", "corroborate"]).verdict is Verdict.REFUTED


def test_refuted_result_requires_counterexample():
    with pytest.raises(ValueError):
        CheckResult("refuted", "s", "exact")


def test_parts_take_the_weakest_verdict():
    assert combine_parts({"a": Verdict.PROVED, "b": Verdict.REFUTED}).verdict is Verdict.REFUTED
    assert combine_parts({"a": Verdict.PROVED, "b": Verdict.PROVED}).verdict is Verdict.PROVED


def _false_identity(sizes):
    """conj(XZ) = conj(X) conj(Z) is false for quaternions (the true rule reverses the order)."""
    m, n, p = sizes
    X, Z = SDQ.generic("X", m, n), SDQ.generic("Z", n, p)
    return SymbolicCase({"X": X, "Z": Z}, [("conj(XZ) = conj(X)conj(Z)", (X @ Z).conjugate(),
                                            X.conjugate() @ Z.conjugate())])


def _entries_to_dq(entries):
    return DQMatrix.from_entries([[[Fraction(v) for v in entry] for entry in row] for row in entries], EXACT)


def test_false_identity_is_refuted_and_the_counterexample_replays():
    run = symbolic_identity_check(_false_identity, [(1, 1, 1)], [(1, 1, 1)], "m, n, p", "test")
    result = run(CheckContext(seed=4))
    assert result.outcome == "refuted"
    assert combine([result]).verdict is Verdict.REFUTED
    counter = result.counterexample
    # Replay with the independent numeric engine: the instance really breaks the identity.
    X, Z = _entries_to_dq(counter["inputs"]["X"]), _entries_to_dq(counter["inputs"]["Z"])
    assert not (X @ Z).conjugate().exactly_equals(X.conjugate() @ Z.conjugate())
    # ...and the correct rule conj(XZ)^T = Z^H X^H holds there.
    assert ((X @ Z).conjugate().transpose()).exactly_equals(Z.H @ X.H)


def test_same_seed_same_counterexample():
    run = symbolic_identity_check(_false_identity, [(1, 1, 1)], [(1, 1, 1)], "m, n, p", "test")
    assert run(CheckContext(seed=9)).counterexample == run(CheckContext(seed=9)).counterexample


def test_sampled_check_reports_vacuous_when_a_required_kind_never_occurs():
    def sample(rng, tally):
        tally.add("consistent")
        return None

    result = sampled_check(sample, 5, 2, "exact", "t", "demo", required_kinds=("inconsistent",))(CheckContext())
    assert result.outcome == "vacuous"
    assert combine([result]).verdict is Verdict.VACUOUS


def test_sampled_check_refutes_with_seed():
    def sample(rng, tally):
        tally.add("any")
        value = int(rng.integers(0, 10))
        return {"value": value} if value > 4 else None

    result = sampled_check(sample, 50, 5, "exact", "t", "demo")(CheckContext(seed=1))
    assert result.outcome == "refuted"
    base, index = result.counterexample["seed"]
    assert int(np.random.default_rng([base, index]).integers(0, 10)) == result.counterexample["value"]
