"""Paper dqsys: helpers shared by its topic modules (records, symbolic checks, the example file)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from dqverify.numeric import QMatrix
from dqverify.proofs.checks import symbolic_identity_check
from dqverify.proofs.model import Check

__all__ = ["EXAMPLE", "ETAS", "matrices_record", "sym", "random_q"]

EXAMPLE = Path(str(resources.files("dqverify.examples") / "dqsys-ex4.1.txt"))
ETAS = ("i", "j", "k")


def matrices_record(**matrices) -> dict:
    return {name: M.to_rows() for name, M in matrices.items()}


def sym(name, description, build, full, quick, size_names, role="decide") -> Check:
    return Check(name, "symbolic", symbolic_identity_check(build, full, quick, size_names, name), description, role)


def random_q(rng, shape):
    return QMatrix.random_integer(*shape, rng, bound=2)


