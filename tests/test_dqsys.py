"""Paper dqsys formulas (numeric.dqsys) against brute force on the real linear system."""
from __future__ import annotations

import json

import numpy as np
import sympy
from hypothesis import given
from hypothesis import strategies as st

import pytest

from dqverify.numeric import EXACT, DQMatrix, QMatrix
from dqverify.numeric.dqsys import (L, R, corollary33, corollary34, corollary35, lemma23, pinv, system_matrix,
                                    theorem24, theorem32)
from dqverify.proofs.checks import Tally, sampled_check
from dqverify.proofs.model import CheckContext, Verdict
from dqverify.proofs.papers.dqsys.instances import (COR33_CONDITIONS, COR33_KINDS, COR34_CONDITIONS, COR34_KINDS,
                                                    LEM23_CONDITIONS, LEM23_KINDS, THM24_CONDITIONS, THM24_KINDS,
                                                    SYSTEM_KINDS, THM32_CONDITIONS, THM32_INDEPENDENT, failing,
                                                    lemma23_instance, low_rank_q, one_sided_instance,
                                                    system_instance, theorem24_instance, theorem32_instance)
from dqverify.proofs.papers.dqsys.theorem32 import system_truth
from dqverify.proofs.registry import default_registry

seeds = st.integers(0, 2**32 - 1)


def _sympy_consistent(M: np.ndarray, rhs: np.ndarray) -> bool:
    """Independent engine: SymPy's exact ranks of the system and the augmented system."""
    Ms = sympy.Matrix([[sympy.Rational(str(v)) for v in row] for row in M])
    aug = Ms.row_join(sympy.Matrix([[sympy.Rational(str(v))] for v in rhs.ravel()]))
    return Ms.rank() == aug.rank()


@given(st.sampled_from(SYSTEM_KINDS), seeds)
def test_theorem32_conditions_agree_with_brute_force(kind, seed):
    """An independent engine (SymPy's exact ranks) on small systems; the coverage-directed kinds are
    checked against the flint brute force below (SymPy is too slow at their sizes)."""
    A, B, C, D = system_instance(np.random.default_rng(seed), kind, max_size=2)
    n, k = A.shape[1], C.shape[0]
    M = system_matrix(A, C, (n, k))
    rhs = np.vstack([B.psi_c().reshape(-1, 1), D.psi_c().reshape(-1, 1)])
    consistent = _sympy_consistent(M, rhs)
    t = theorem32(A, B, C, D)
    assert all(t.matrix_conditions().values()) == consistent
    if consistent:
        rng = np.random.default_rng(seed + 1)
        X = t.general(*[QMatrix.random_integer(*s, rng, bound=2) for s in t.parameter_shapes()])
        assert (A @ X).exactly_equals(B) and (X @ C).exactly_equals(D)


@given(seeds)
def test_one_sided_formulas_solve(seed):
    rng = np.random.default_rng(seed)
    A = DQMatrix.from_parts(low_rank_q(rng, 2, 3, 1), QMatrix.random_integer(2, 3, rng, bound=2))
    X = DQMatrix.random_integer(3, 2, rng, bound=2)
    conditions, ranks, general = corollary33(A, A @ X)
    assert all(conditions.values()) and all(a == b for a, b in ranks.values())
    Z = general(QMatrix.random_integer(3, 2, rng), QMatrix.random_integer(3, 2, rng))
    assert (A @ Z).exactly_equals(A @ X)
    C = DQMatrix.from_parts(low_rank_q(rng, 3, 2, 1), QMatrix.random_integer(3, 2, rng, bound=2))
    Y = DQMatrix.random_integer(2, 3, rng, bound=2)
    conditions, ranks, general = corollary34(C, Y @ C)
    assert all(conditions.values()) and all(a == b for a, b in ranks.values())
    W = general(QMatrix.random_integer(2, 3, rng), QMatrix.random_integer(2, 3, rng))
    assert (W @ C).exactly_equals(Y @ C)


@given(seeds)
def test_projectors_and_penrose(seed):
    rng = np.random.default_rng(seed)
    A = low_rank_q(rng, 3, 2, int(rng.integers(0, 3)))
    P = pinv(A)
    assert A @ P @ A == A and P @ A @ P == P and (A @ P).H == A @ P and (P @ A).H == P @ A
    assert L(A) @ L(A) == L(A) and R(A).H == R(A)
    for eta in "ijk":
        assert L(A).eta_conjugate(eta) == R(A.eta_conjugate(eta))


def test_corollary35_printed_equivalence_fails_on_a_replayable_instance():
    """A = diag(2, 1), B = [[0, 1], [1, 0]] (real, so eta-Hermitian): AX = B is consistent
    (A is invertible) but (3.17) fails; and indeed X = A^-1 B is not eta-Hermitian."""
    A = DQMatrix.from_entries([[[2] + [0] * 7, [0] * 8], [[0] * 8, [1] + [0] * 7]])
    B = DQMatrix.from_entries([[[0] * 8, [1] + [0] * 7], [[1] + [0] * 7, [0] * 8]])
    M = system_matrix(A, None, (2, 2))
    assert _sympy_consistent(M, B.psi_c().reshape(-1, 1))
    _, conditions, _ = corollary35(A, B, "j")
    assert not conditions["(3.17) A0 B0 = B0 A0^eta*"]
    X = DQMatrix.from_entries([[[0] * 8, [EXACT.scalar("1/2")] + [0] * 7], [[1] + [0] * 7, [0] * 8]])
    assert (A @ X).exactly_equals(B) and not X.eta_conjugate("j").exactly_equals(X)


# --- coverage-directed instances (issue #13) ---------------------------------------------------------------

def _dq(rows_st, rows_dual):
    """A DQ matrix with real entries: standard and dual parts as nested lists of integers."""
    return DQMatrix.from_entries([[[a, 0, 0, 0, b, 0, 0, 0] for a, b in zip(r0, r1)] for r0, r1 in zip(rows_st, rows_dual)])


def test_a_1x2_system_fails_only_c3lb3_and_is_inconsistent():
    """The issue's instance: A = [1 0], C = [1 0], B = 0, D = [[0, 0], [0, 1]] eps.  (3.1), (3.2) and
    four conditions of (3.3) hold, C3 L_B3 = 0 fails, and XC = D has no solution (X1 [1 0] would need
    a nonzero second column)."""
    A, C = _dq([[1, 0]], [[0, 0]]), _dq([[1, 0]], [[0, 0]])
    B, D = _dq([[0]], [[0]]), _dq([[0, 0], [0, 0]], [[0, 0], [0, 1]])
    conditions = theorem32(A, B, C, D).matrix_conditions()
    assert failing(conditions, THM32_CONDITIONS) == ["c3lb3"]
    M = system_matrix(A, C, (2, 1))
    rhs = np.vstack([B.psi_c().reshape(-1, 1), D.psi_c().reshape(-1, 1)])
    assert not _sympy_consistent(M, rhs)
    assert not system_truth(A, B, C, D).consistent


@pytest.mark.parametrize("slug", THM32_INDEPENDENT)
@pytest.mark.parametrize("seed", range(3))
def test_each_break_kind_fails_exactly_its_condition(slug, seed):
    A, B, C, D = theorem32_instance(np.random.default_rng([seed, 13]), f"break {slug}")
    assert failing(theorem32(A, B, C, D).matrix_conditions(), THM32_CONDITIONS) == [slug]
    assert not system_truth(A, B, C, D).consistent


@pytest.mark.parametrize("seed", range(3))
def test_the_other_generators_break_exactly_one_condition(seed):
    rng = np.random.default_rng([seed, 14])
    for side, kinds, names, conditions_of in (("AX=B", COR33_KINDS, COR33_CONDITIONS, corollary33),
                                              ("XC=D", COR34_KINDS, COR34_CONDITIONS, corollary34)):
        for kind in (k for k in kinds if k.startswith("break")):
            coefficient, rhs = one_sided_instance(rng, side, kind)
            assert failing(conditions_of(coefficient, rhs)[0], names) == [kind.split()[1]], (side, kind)
    for kind in (k for k in LEM23_KINDS if k.startswith("break")):
        assert failing(lemma23(*lemma23_instance(rng, kind)).conditions(), LEM23_CONDITIONS) == [kind.split()[1]]
    for kind in (k for k in THM24_KINDS if k.startswith("break") and " with " not in k):
        assert failing(theorem24(*theorem24_instance(rng, kind)).conditions(), THM24_CONDITIONS) == [kind.split()[1]]


def test_dropping_c3lb3_from_theorem32_is_refuted_with_a_stored_replayable_instance():
    claim = default_registry().get("dqsys:thm3.2/(1)<=>(2)")
    (mutant,) = [m for m in claim.mutant_claims() if m.id.endswith("~drop-c3lb3")]
    assert mutant.expected is Verdict.REFUTED
    (check,) = mutant.checks
    result = check.run(CheckContext(seed=0, quick=True))
    assert result.outcome == "refuted"
    stored = json.loads(json.dumps(result.counterexample))
    assert stored["kind"] == "break c3lb3" and stored["failing in the statement tested"] == []
    assert stored["consistent (brute force)"] is False
    again = check.replay(stored)
    assert again.outcome == "refuted" and json.loads(json.dumps(again.counterexample)) == stored
    # the claim itself holds on the same instance: only the mutant fails there
    assert claim.checks[0].replay(stored).outcome == "confirmed"


# --- generic: pairs and replay of sampled checks ------------------------------------------------------------

def test_a_pair_is_confirmed_only_after_both_sides_were_seen_true_and_false():
    def always_true(rng, tally):
        tally.pair("P <=> Q", True, True)
    result = sampled_check(always_true, 4, 4, "exact", "t", "demo")(CheckContext())
    assert result.outcome == "vacuous" and "never seen false" in result.reason
    assert result.evidence["pairs"]["P <=> Q"]["both hold"] == 4

    def both(rng, tally):
        value = tally.cycle((True, False))
        tally.pair("P <=> Q", value, value)
    assert sampled_check(both, 4, 4, "exact", "t", "demo")(CheckContext()).outcome == "confirmed"
    missing = sampled_check(both, 4, 4, "exact", "t", "demo", required_pairs=("R <=> S",))(CheckContext())
    assert missing.outcome == "vacuous" and "R <=> S: never tested" in missing.reason


def test_replay_rebuilds_the_instance_of_a_sampler_that_reads_the_tally():
    """A sampler choosing by the running counts (not by ``tally.index``) still replays exactly:
    the stored counterexample keeps the counts from before its instance."""
    def sample(rng, tally):
        kind = ("a", "b", "c")[tally.counts.get("sample", 0) % 3]
        tally.add("sample")
        value = int(rng.integers(0, 1000))
        if kind == "c" and value % 2 == 0:
            return {"kind": kind, "value": value}
        return None
    check = sampled_check(sample, 60, 60, "exact", "t", "demo")
    result = check(CheckContext(seed=3))
    assert result.outcome == "refuted"
    stored = json.loads(json.dumps(result.counterexample))
    assert stored["tally_before"]["sample"] == stored["seed"][1]
    assert check.replay(stored).counterexample == result.counterexample
    assert Tally(index=7).cycle("abc") == "b"
