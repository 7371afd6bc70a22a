"""Paper dqsys: helpers shared by its topic modules (records, symbolic checks, the example file)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from dqverify.numeric import QMatrix
from dqverify.proofs.authoring import Check, Mutant, sampled_check, symbolic_identity_check

__all__ = ["EXAMPLE", "ETAS", "matrices_record", "sym", "random_q", "sampled", "mutant"]

EXAMPLE = Path(str(resources.files("dqverify.examples") / "dqsys-ex4.1.txt"))
ETAS = ("i", "j", "k")


def matrices_record(**matrices) -> dict:
    return {name: M.to_rows() for name, M in matrices.items()}


def sym(name, description, build, full, quick, size_names, role="decide") -> Check:
    return Check(name, "symbolic", symbolic_identity_check(build, full, quick, size_names, name), description, role)


def random_q(rng, shape):
    return QMatrix.random_integer(*shape, rng, bound=2)


def sampled(name, description, factory, full, quick, label, describe, required_kinds=(), required_pairs=()):
    """A maker of one exact sampled check: ``make()`` is the claim's check, ``make(**change)`` a mutant's.

    ``factory(**change)`` builds the sampler.  A mutant's check has the claim's name, counts,
    label (so the same base seed and the same instances) and required kinds; only the statement
    under test differs (``change``, e.g. ``drop="c3lb3"``).
    """
    def make(**change) -> Check:
        return Check(name, "exact", sampled_check(factory(**change), full, quick, "exact", label, describe,
                                                  required_kinds=required_kinds, required_pairs=required_pairs),
                     description)
    return make


def mutant(name, kind, description, make, **change) -> Mutant:
    """A mutant whose one check is ``make(**change)`` (see :func:`sampled`)."""
    return Mutant(name, kind, description, (make(**change),))

