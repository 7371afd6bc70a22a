"""The doctests of every module of the installed ``dqverify`` package, and of the README.

Doctests run here, against ``dqverify.*`` as imported, rather than through pytest's file
collection: the folders map to ``dqverify.<folder>`` only through the package's ``package-dir``,
so collecting them by path would import a second copy under another name.
"""
from __future__ import annotations

import doctest
import importlib
import pkgutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PARTS = ("dqverify", "dqverify.symbolic", "dqverify.numeric", "dqverify.proofs", "dqverify.reports", "dqverify.cli")


def _modules() -> list[str]:
    """Every module of every part (the parts live in separate folders, so each is walked on its own)."""
    names = set(PARTS)
    for part in PARTS:
        package = importlib.import_module(part)
        names |= {info.name for info in pkgutil.walk_packages(package.__path__, part + ".")}
    return sorted(names - {"dqverify.__main__"})


MODULES = _modules()
_FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _run(tests: list[doctest.DocTest]) -> tuple[int, str]:
    lines: list[str] = []
    runner = doctest.DocTestRunner(optionflags=_FLAGS)
    for test in tests:
        runner.run(test, out=lines.append)
    return runner.failures, "".join(lines)


@pytest.mark.parametrize("name", MODULES)
def test_module_doctests(name):
    module = importlib.import_module(name)
    tests = [t for t in doctest.DocTestFinder().find(module, name) if t.examples]
    failures, report = _run(tests)
    assert failures == 0, report


def test_every_part_has_doctests():
    """Each room states at least some identities as doctests (a missing walk would find none)."""
    with_doctests = {name.split(".")[1] for name in MODULES if "." in name
                     and any(t.examples for t in doctest.DocTestFinder().find(importlib.import_module(name), name))}
    assert {"symbolic", "numeric", "proofs"} <= with_doctests


def test_readme_python_examples():
    parser = doctest.DocTestParser()
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    test = parser.get_doctest(text, {}, "README.md", str(ROOT / "README.md"), 0)
    assert len(test.examples) >= 5, "the README's Python section has its examples"
    failures, report = _run([test])
    assert failures == 0, report
