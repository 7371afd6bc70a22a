"""pytest plugin: grade a Python implementation on the oracle corpus, one test per vector (issue #18).

    pytest --dqverify-oracle=my_package.my_solver [--dqverify-corpus DIR] [--dqverify-families F,...]

``my_package.my_solver`` is a module with a function ``solve(vector) -> {output name: answer}``
(or ``module:function``).  ``vector`` is one parsed ``vectors/<id>.json`` of ``dqverify.vectors/1``;
each answer is in the candidate layout the corpus README describes (a (dual) quaternion matrix as
rows, entries, components; a real array in its shape; a rank as an integer).  Each vector becomes
the test ``dqverify-oracle::<id>``, graded by the vector's own tolerance; a failure names every
output's error and tolerance.  Without ``--dqverify-corpus`` the default corpus (seed 0) is built
in memory.  The plugin is registered through the ``pytest11`` entry point ``dqverify``; it imports
nothing from dqverify until the option is given, so other test runs pay nothing for it.
"""
from __future__ import annotations

import importlib
from pathlib import Path

import pytest


def pytest_addoption(parser) -> None:
    group = parser.getgroup("dqverify", "dqverify reference oracle")
    group.addoption("--dqverify-oracle", metavar="MODULE[:FUNCTION]", default=None,
                    help="grade MODULE.solve (or MODULE:FUNCTION) on every oracle vector, one test each")
    group.addoption("--dqverify-corpus", metavar="DIR", default=None,
                    help="an exported corpus (default: the default corpus, built in memory)")
    group.addoption("--dqverify-families", metavar="F,...", default=None, help="only these families")


def _solver(spec: str):
    module_name, _, function = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise pytest.UsageError(f"--dqverify-oracle: cannot import {module_name!r}: {error}") from None
    solve = getattr(module, function or "solve", None)
    if not callable(solve):
        raise pytest.UsageError(f"--dqverify-oracle: {module_name} has no function {function or 'solve'!r}")
    return solve


def _vectors(config) -> list[dict]:
    from dqverify.numeric.oracle import FAMILIES, build_corpus

    families = config.getoption("dqverify_families")
    wanted = [f.strip() for f in families.split(",") if f.strip()] if families else None
    corpus = config.getoption("dqverify_corpus")
    if corpus:
        from dqverify.cli.errors import UsageError
        from dqverify.cli.oracle import load_corpus, select_vectors

        try:
            _, vectors = load_corpus(Path(corpus))
            return select_vectors(vectors, wanted)
        except UsageError as error:
            raise pytest.UsageError(f"--dqverify-corpus: {error}") from None
    unknown = [f for f in wanted or () if f not in FAMILIES]
    if unknown:
        raise pytest.UsageError(f"--dqverify-families: unknown {', '.join(unknown)}; families: {', '.join(FAMILIES)}")
    return build_corpus(tuple(wanted) if wanted else FAMILIES)


class OracleFailure(Exception):
    """A vector graded outside its tolerance."""


class OracleItem(pytest.Item):
    def __init__(self, *, vector: dict, solve, **kwargs):
        super().__init__(**kwargs)
        self.vector, self.solve = vector, solve
        self.add_marker(pytest.mark.dqverify_oracle(family=vector["family"]))

    def runtest(self) -> None:
        from dqverify.cli.oracle import describe_grade
        from dqverify.numeric.oracle import decode_value, grade_vector

        raw = self.solve(self.vector)
        if not isinstance(raw, dict):
            raise OracleFailure(f"solve() returned {type(raw).__name__}, not a dict of outputs")
        answers = {}
        for name, spec in self.vector["outputs"].items():
            if name in raw:
                try:
                    answers[name] = decode_value(spec, raw[name], "json")
                except ValueError as error:
                    raise OracleFailure(f"output {name}: {error}") from None
        grade = grade_vector(self.vector, answers)
        if not grade["passed"]:
            raise OracleFailure(f"{self.vector['id']}: {describe_grade(grade)}")

    def repr_failure(self, excinfo):
        if isinstance(excinfo.value, OracleFailure):
            return str(excinfo.value)
        return super().repr_failure(excinfo)

    def reportinfo(self):
        return self.path, None, f"dqverify-oracle::{self.vector['id']}"


class OracleCollector(pytest.Collector):
    def __init__(self, *, vectors: list[dict], solve, **kwargs):
        super().__init__(**kwargs)
        self.vectors, self.solve = vectors, solve

    def collect(self):
        for vector in self.vectors:
            yield OracleItem.from_parent(self, name=vector["id"], vector=vector, solve=self.solve)


def pytest_configure(config) -> None:
    config.addinivalue_line("markers", "dqverify_oracle(family): a dqverify oracle vector (--dqverify-oracle)")


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(session, config, items) -> None:
    spec = config.getoption("dqverify_oracle")
    if not spec:
        return
    solve = _solver(spec)
    collector = OracleCollector.from_parent(session, name="dqverify-oracle", nodeid="dqverify-oracle",
                                           vectors=_vectors(config), solve=solve)
    for item in collector.collect():
        items.append(item)
