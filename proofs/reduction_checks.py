"""A check kind: an identity PROVED for every size, by reduction to finitely many constant identities.

:func:`structure_constant_check` runs a reduction of :mod:`dqverify.symbolic.reduction` (a
function of a :class:`~dqverify.symbolic.reduction.Structure`, the conventions it is computed
from) and turns what it verified into a :class:`~dqverify.proofs.model.CheckResult`:

* every constant identity holds: ``proved``, with the scope "every size, by reduction to the
  structure constants (N identities among 8x8 constant matrices, ...); assumes (cited) ..."
  naming the standard lemmas the reduction relies on;
* one fails and a concrete instance (every size 1) shows the two sides differ: ``refuted``, with
  the failing constant identity and that instance as the counterexample;
* one fails but no instance was found: ``inconclusive`` (a coefficient identity failing is
  sufficient for a refutation only with a witness).

:func:`grid_only` marks a grid check for which no finite reduction exists, so the claim's
scope says so.

>>> from dqverify.symbolic.reduction import Structure, theorem_22
>>> run = structure_constant_check(theorem_22, "psi homomorphism")
>>> result = run(CheckContext())
>>> result.outcome, result.scope.startswith("PROVED for every size, by reduction to the structure constants")
('proved', True)
>>> bad = structure_constant_check(theorem_22, "psi homomorphism", Structure().with_transposed_pattern())
>>> bad(CheckContext()).outcome
'refuted'
"""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

from dqverify.symbolic.reduction import ConstantIdentity, Reduction, Structure

from .model import Check, CheckContext, CheckResult

__all__ = ["reduction_result", "structure_constant_check", "reduction_check", "grid_only", "GRID_ONLY"]

#: The words every grid-only scope carries.
GRID_ONLY = "no finite reduction: grid only"


def _rows(M) -> list:
    return [[str(M[i, j]) for j in range(M.shape[1])] for i in range(M.shape[0])]


def _identity_record(identity: ConstantIdentity) -> dict:
    return {"identity": identity.label, "word": identity.word, "shape": identity.shape,
            "constant_lhs": _rows(identity.lhs), "constant_rhs": _rows(identity.rhs)}


def _scope(reduction: Reduction) -> str:
    return (f"every size, by reduction to {reduction.basis} ({reduction.describe_counts()}); "
            f"assumes (cited): {'; '.join(reduction.assumes)}")


def reduction_result(reduction: Reduction) -> CheckResult:
    """The outcome of a reduction as a check result (module docstring)."""
    evidence = {"reduction": reduction.basis, "structure": reduction.structure, "identities": reduction.count,
                "by_shape": reduction.counts, "per_statement": reduction.per_statement(),
                "cited_assumptions": list(reduction.assumes)}
    if reduction.holds:
        return CheckResult("proved", "PROVED for " + _scope(reduction), "symbolic", evidence, None, reduction.count)
    failures = reduction.failures
    evidence["failing_identities"] = len(failures)
    first = failures[0]
    if reduction.witness is None:
        scope = (f"reduction to {reduction.basis}: {len(failures)} of its {reduction.count} constant identities "
                 f"fail, but no instance shows the two sides differ")
        return CheckResult("inconclusive", scope, "symbolic", {**evidence, "first_failure": _identity_record(first)},
                           None, reduction.count,
                           f"the constant identity for {first.word} fails, but no size-1 instance shows it; "
                           "the reduction alone does not decide")
    where = reduction.witness.get("sizes") or f"n = {reduction.witness.get('n')}"
    scope = (f"REFUTED by reduction to {reduction.basis}: {len(failures)} of its {reduction.count} constant "
             f"identities fail, and an instance ({where}) shows the two sides differ")
    counter = {**_identity_record(first), "witness": reduction.witness,
               "failing": [f"{i.label}: {i.word}" for i in failures[:12]],
               "note": "the coefficient of the word differs between the two sides; the witness is an instance "
                       "where the two sides differ"}
    return CheckResult("refuted", scope, "symbolic", evidence, counter, reduction.count,
                       f"{first.label}: the constant identity for {first.word} fails "
                       f"({len(failures)} of {reduction.count} fail)")


def structure_constant_check(build: Callable[[Structure], Reduction], label: str,
                             structure: Structure | None = None) -> Callable[[CheckContext], CheckResult]:
    """A check run that verifies ``build(structure)`` (default: the conventions) exactly.

    The result does not depend on the seed or on ``--quick``: the reduction is finite.
    ``run.replay`` re-verifies the stored failing identity.
    """
    chosen = structure or Structure.from_conventions()

    def run(context: CheckContext) -> CheckResult:
        return reduction_result(build(chosen))

    def replay(counterexample: dict) -> CheckResult:
        if not isinstance(counterexample, dict) or not isinstance(counterexample.get("identity"), str) \
                or not isinstance(counterexample.get("word"), str):
            raise ValueError("a reduction counterexample names its \"identity\" and \"word\"")
        reduction = build(chosen)
        matches = [i for i in reduction.identities
                   if i.label == counterexample["identity"] and i.word == counterexample["word"]]
        if not matches:
            raise ValueError(f"{label}: the reduction has no constant identity {counterexample['identity']!r} "
                             f"for {counterexample['word']!r}")
        identity = matches[0]
        scope = f"replay of the constant identity for {identity.word} ({identity.label})"
        if identity.holds:
            return CheckResult("proved", scope + ": it holds", "symbolic", {}, None, 1)
        counter = {**_identity_record(identity), "witness": reduction.witness}
        return CheckResult("refuted", scope, "symbolic", {}, counter, 1,
                           f"{identity.label}: the constant identity for {identity.word} fails")

    replay.kind = "reduction"
    run.replay = replay
    return run


def reduction_check(name: str, description: str, build: Callable[[Structure], Reduction], role: str = "decide",
                    structure: Structure | None = None) -> Check:
    """A :class:`Check` (method ``symbolic``) running :func:`structure_constant_check`."""
    return Check(name, "symbolic", structure_constant_check(build, name, structure), description, role)


def grid_only(run: Callable[[CheckContext], CheckResult], reason: str) -> Callable[[CheckContext], CheckResult]:
    """Wrap a grid check so its scope says ``no finite reduction: grid only (reason)``."""

    def wrapped(context: CheckContext) -> CheckResult:
        result = run(context)
        return replace(result, scope=f"{result.scope}; {GRID_ONLY} ({reason})")

    if callable(getattr(run, "replay", None)):
        wrapped.replay = run.replay
    return wrapped
