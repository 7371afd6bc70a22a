"""Provenance lint (issue #16): where every built-in claim is printed, how much every refuted one
matters, where every check's code is, and that the built-in papers use the documented API only.

* every built-in claim has a source (file, page, label, line span, quote); with the paper texts
  present ($DQVERIFY_PAPERS, ../shared/papers, /work/shared/papers; skipped otherwise), the span
  exists, the quote is in it, a numbered statement's heading opens it, and ``page`` is the
  estimate the ``Source`` docstring documents;
* every claim expected REFUTED has a severity and a one-line reason, and no other claim has one;
* every check's ``module:function`` resolves to a real function at the file and line recorded;
* the papers import from dqverify only what the documented API exports (see
  :mod:`dqverify.proofs.authoring`, "What a paper may import"); each rule is shown to fail on a
  planted offence.
"""
from __future__ import annotations

import ast
import importlib
import importlib.util
import inspect
import re
from pathlib import Path

import pytest

from dqverify.proofs.model import SEVERITIES, Claim, Source, Verdict, check_origin
from dqverify.proofs.registry import PAPERS, default_registry

from .test_registry import PAPER_FILES, PAPERS_DIR

ROOT = Path(__file__).resolve().parents[1]
PAPERS_SOURCE = ROOT / "proofs" / "papers"
registry = default_registry()
#: the page estimate of :class:`Source` for the built-in papers: characters per page
PAGE_CHARS = 2540
HEADINGS = {"prob": "Problem", "def": "Definition", "lem": "Lemma", "thm": "Theorem", "cor": "Corollary",
            "prop": "Proposition", "rem": "Remark", "ex": "Example", "alg": "Algorithm"}


def _text(key: str) -> list[str]:
    return (PAPERS_DIR / PAPER_FILES[key]).read_text(encoding="utf-8").split("\n")


def estimated_page(lines: list[str], first: int) -> int:
    """``1 + c // 2540``, ``c`` the characters before line ``first`` (the rule of the Source docstring)."""
    return 1 + sum(len(line) + 1 for line in lines[: first - 1]) // PAGE_CHARS


def source_problems(claim: Claim, lines: list[str] | None) -> list[str]:
    """What is wrong with ``claim.source`` (against the paper's text ``lines`` when given)."""
    source = claim.source
    if source is None:
        return [f"{claim.id}: no source"]
    problems = []
    if source.file != PAPER_FILES[claim.paper]:
        problems.append(f"{claim.id}: file {source.file!r}, expected {PAPER_FILES[claim.paper]!r}")
    if not isinstance(source.page, int) or source.page < 1:
        problems.append(f"{claim.id}: page {source.page!r}")
    if source.lines is None:
        problems.append(f"{claim.id}: no line span")
    if not source.equation:
        problems.append(f"{claim.id}: no label or equation")
    if not source.quote:
        problems.append(f"{claim.id}: no quote")
    if lines is None or source.lines is None or problems:
        return problems
    first, last = source.lines
    if last > len(lines):
        return [f"{claim.id}: lines {first}-{last}, but the text has {len(lines)}"]
    span = "\n".join(lines[first - 1:last])
    if source.quote not in span:
        problems.append(f"{claim.id}: quote {source.quote!r} is not in lines {first}-{last}")
    kind, number = re.match(r"([a-z]+)(.*)", claim.label).groups()
    if not claim.variant and kind in HEADINGS and not re.search(
            rf"^\**{HEADINGS[kind]} {re.escape(number)}\.", lines[first - 1]):
        problems.append(f"{claim.id}: line {first} does not open with '{HEADINGS[kind]} {number}.'")
    if kind == "eq" and f"({number})" not in span:
        problems.append(f"{claim.id}: equation ({number}) is not in lines {first}-{last}")
    if source.page != estimated_page(lines, first):
        problems.append(f"{claim.id}: page {source.page}, the estimate is {estimated_page(lines, first)}")
    return problems


# --- sources ---------------------------------------------------------------------------------------

def test_every_builtin_claim_has_a_source_with_file_page_label_lines_and_quote():
    problems = [p for claim in registry.claims for p in source_problems(claim, None)]
    assert not problems, "\n".join(problems)


@pytest.mark.skipif(not PAPERS_DIR.is_dir(), reason=f"paper texts not found at {PAPERS_DIR}")
@pytest.mark.parametrize("key", sorted(PAPER_FILES))
def test_every_source_matches_the_paper_text(key):
    lines = _text(key)
    problems = [p for claim in registry.for_paper(key) for p in source_problems(claim, lines)]
    assert not problems, "\n".join(problems)


@pytest.mark.skipif(not PAPERS_DIR.is_dir(), reason=f"paper texts not found at {PAPERS_DIR}")
def test_the_source_lint_catches_a_wrong_span_quote_heading_and_page():
    import dataclasses

    lines = _text("axyb")
    claim = registry.get("axyb:thm3.5")
    assert source_problems(claim, lines) == []

    def moved(**change):
        return dataclasses.replace(claim, source=dataclasses.replace(claim.source, **change))

    assert "not in lines" in source_problems(moved(lines=(321, 339)), lines)[0]            # Theorem 3.6's span
    assert "does not open with 'Theorem 3.5.'" in " ".join(source_problems(moved(lines=(266, 281)), lines))
    assert "the estimate is" in source_problems(moved(page=claim.source.page + 1), lines)[0]
    assert "but the text has" in source_problems(moved(lines=(440, 9999)), lines)[0]
    assert "no source" in source_problems(dataclasses.replace(claim, source=None), lines)[0]
    equation = registry.get("sdqo:eq9")
    wrong = dataclasses.replace(equation, source=dataclasses.replace(equation.source, lines=(117, 117),
                                                                     quote="r^n = q^*r^oq"))
    assert "equation (9) is not in lines 117-117" in " ".join(source_problems(wrong, _text("sdqo")))


def test_corrected_claims_point_at_the_statement_they_correct():
    by_id = {c.id: c for c in registry.claims}
    for claim in registry.claims:
        printed = claim.id.removesuffix("/corrected")
        if claim.form == "corrected" and printed in by_id:
            assert claim.source.lines == by_id[printed].source.lines or \
                set(range(claim.source.lines[0], claim.source.lines[1] + 1)) <= \
                set(range(by_id[printed].source.lines[0], by_id[printed].source.lines[1] + 1)), claim.id


def test_a_quote_is_one_short_line():
    with pytest.raises(ValueError, match="at most 80"):
        Source(quote="x" * 81)
    with pytest.raises(ValueError, match="one line"):
        Source(quote="two\nlines")


# --- severity --------------------------------------------------------------------------------------

def test_every_refuted_claim_has_a_severity_and_a_one_line_reason():
    refuted = [c for c in registry.claims if c.expected is Verdict.REFUTED]
    assert len(refuted) == 15
    for claim in refuted:
        assert claim.severity in SEVERITIES, claim.id
        assert claim.severity_reason and "\n" not in claim.severity_reason, claim.id
    for claim in registry.claims:
        if claim.expected is not Verdict.REFUTED:
            assert not claim.severity and not claim.severity_reason, claim.id
    counts = {s: sum(c.severity == s for c in refuted) for s in SEVERITIES}
    assert counts == {"substantive": 9, "presentational": 6}


def test_a_severity_reason_needs_a_severity():
    with pytest.raises(ValueError, match="needs a severity"):
        Claim("x:thm1", "t", "s", Verdict.REFUTED, severity_reason="why")


def test_provenance_tables_reject_strays_and_gaps():
    from dqverify.proofs.authoring import with_provenance

    claim = Claim("x:thm1", "t", "s", Verdict.REFUTED)
    with pytest.raises(ValueError, match="do not exist: x:thm9"):
        with_provenance([claim], {"x:thm1": Source(page=1), "x:thm9": Source(page=2)})
    with pytest.raises(ValueError, match="without a source: x:thm1"):
        with_provenance([claim], {})
    with pytest.raises(ValueError, match="do not exist: x:lem1"):
        with_provenance([claim], {"x:thm1": Source(page=1)}, {"x:lem1": ("substantive", "r")})


def test_the_results_and_the_manifest_carry_source_quote_and_severity_reason(tmp_path):
    from dqverify.cli.listing import manifest
    from dqverify.proofs.runner import check, results_document

    run = check(["sdqo:sec3/cross-references"], quick=True, timeout=0)
    record = results_document(run, {})["claims"][0]
    claim = registry.get("sdqo:sec3/cross-references")
    assert record["source"] == claim.source.as_json() and record["source"]["quote"].startswith("By Theorem 2.3")
    assert record["severity"] == "presentational" and record["severity_reason"] == claim.severity_reason
    entry = manifest(registry, [claim])["claims"][0]
    assert entry["source"]["lines"] == [227, 227] and entry["severity_reason"] == claim.severity_reason


# --- check origins -----------------------------------------------------------------------------------

def _resolve(function: str):
    """The function object that ``module:qualname`` names (through ``<locals>``, its enclosing function)."""
    module_name, _, qualname = function.partition(":")
    target = importlib.import_module(module_name)
    for part in qualname.split(".<locals>.")[0].split("."):
        target = getattr(target, part)
    return target


def test_every_check_origin_resolves_to_a_real_function():
    seen = 0
    for claim in registry.claims:
        checks = [*claim.checks, *(c for m in claim.mutants for c in m.checks)]
        for check in checks:
            origin = check_origin(check)
            target = _resolve(origin["function"])
            assert inspect.isfunction(target), (claim.id, origin)
            assert Path(origin["file"]).resolve() == Path(inspect.getsourcefile(target)).resolve(), (claim.id, origin)
            first, count = target.__code__.co_firstlineno, len(inspect.getsourcelines(target)[0])
            assert first <= origin["line"] < first + count, (claim.id, origin)
            assert origin["function"].split(":")[0].startswith(("dqverify.proofs.papers.", "dqverify.symbolic.")), origin
            seen += 1
    assert seen > 300


def test_the_origin_resolver_rejects_a_name_that_is_not_there():
    with pytest.raises(AttributeError):
        _resolve("dqverify.proofs.papers.axyb.theorems:no_such_sampler")


# --- the papers import the documented API only ------------------------------------------------------

AUTHORING = "dqverify.proofs.authoring"           # the same module as dqverify.authoring
PUBLIC_PACKAGES = ("dqverify.numeric", "dqverify.symbolic")
PUBLIC_MODULES = ("dqverify.conventions",)


def _public_module(name: str) -> bool:
    if any(part.startswith("_") for part in name.split(".")):
        return False
    return name in PUBLIC_MODULES or any(name == p or name.startswith(p + ".") for p in PUBLIC_PACKAGES)


def _documented(module, name: str) -> bool:
    value = getattr(module, name)
    if inspect.isfunction(value) or inspect.isclass(value):
        return bool(inspect.getdoc(value)) and value.__doc__ is not None
    return True                                  # constants are documented by their module


def _is_submodule(package: str, name: str) -> bool:
    try:
        return importlib.util.find_spec(f"{package}.{name}") is not None
    except ModuleNotFoundError:
        return False


def import_offences(path: Path, package: str, source: str | None = None) -> list[str]:
    """Every import of ``path`` (a module of paper package ``package``) outside the documented API."""
    import dqverify
    from dqverify.proofs import authoring

    tree = ast.parse(source if source is not None else path.read_text(encoding="utf-8"), str(path))
    offences, module_aliases = [], {}

    def module_ok(name: str, line: int, alias: str | None) -> None:
        if not _public_module(name):
            offences.append(f"{path.name}:{line}: imports the private module {name}")
            return
        module = importlib.import_module(name)
        if not inspect.getdoc(module):
            offences.append(f"{path.name}:{line}: {name} has no docstring")
        if alias:
            module_aliases[alias] = module

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name == "dqverify" or a.name.startswith("dqverify."):
                    module_ok(a.name, node.lineno, a.asname)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if node.level > 1:
                    offences.append(f"{path.name}:{node.lineno}: relative import beyond the paper's package")
                continue
            target = node.module or ""
            if not (target == "dqverify" or target.startswith("dqverify.")):
                continue
            if target in (AUTHORING, "dqverify.authoring"):
                offences += [f"{path.name}:{node.lineno}: {a.name} is not in dqverify.authoring.__all__"
                             for a in node.names if a.name not in authoring.__all__]
                continue
            if target == "dqverify":
                offences += [f"{path.name}:{node.lineno}: {a.name} is not in dqverify.__all__"
                             for a in node.names if a.name not in dqverify.__all__]
                continue
            if not _public_module(target):
                offences.append(f"{path.name}:{node.lineno}: imports from the private module {target}")
                continue
            module = importlib.import_module(target)
            for a in node.names:
                if _is_submodule(target, a.name):
                    module_ok(f"{target}.{a.name}", node.lineno, a.asname or a.name)
                elif a.name not in getattr(module, "__all__", ()):
                    offences.append(f"{path.name}:{node.lineno}: {a.name} is not in {target}.__all__")
                elif not _documented(module, a.name):
                    offences.append(f"{path.name}:{node.lineno}: {target}.{a.name} has no docstring")
    for node in ast.walk(tree):                   # reduction.theorem_22 through a module alias
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in module_aliases:
            module = module_aliases[node.value.id]
            if node.attr not in getattr(module, "__all__", ()):
                offences.append(f"{path.name}:{node.lineno}: {node.value.id}.{node.attr} is not in "
                                f"{module.__name__}.__all__")
    return offences


def _paper_modules():
    for key in PAPERS:
        for path in sorted((PAPERS_SOURCE / key).rglob("*.py")):
            yield key, path


@pytest.mark.parametrize("key", sorted(PAPERS))
def test_the_builtin_papers_import_only_the_documented_api(key):
    offences = [o for k, path in _paper_modules() if k == key
                for o in import_offences(path, f"dqverify.proofs.papers.{key}")]
    assert not offences, "\n".join(offences)


@pytest.mark.parametrize("planted, message", [
    ("from dqverify.proofs.checks import Tally\n", "private module dqverify.proofs.checks"),
    ("from dqverify.proofs.authoring import _kind\n", "_kind is not in dqverify.authoring.__all__"),
    ("from dqverify.numeric.dqsys import _block\n", "_block is not in dqverify.numeric.dqsys.__all__"),
    ("from dqverify.numeric.dqsys import TwoEquationSystem\n", "TwoEquationSystem is not in"),
    ("import dqverify.proofs.registry\n", "private module dqverify.proofs.registry"),
    ("from dqverify.reports import render\n", "private module dqverify.reports"),
    ("from dqverify.symbolic import reduction as r\nr._Word\n", "r._Word is not in dqverify.symbolic.reduction"),
    ("from ...proofs import runner\n", "relative import beyond"),
    ("def f():\n    from dqverify.proofs.feasibility import decide\n", "private module dqverify.proofs.feasibility"),
])
def test_the_import_rule_catches_a_private_import(planted, message):
    offences = import_offences(PAPERS_SOURCE / "axyb" / "probe.py", "dqverify.proofs.papers.axyb", planted)
    assert any(message in o for o in offences), offences


def test_the_documented_api_is_what_the_papers_are_allowed():
    """Every name of dqverify.authoring resolves, and the module the papers import is dqverify.authoring."""
    import dqverify
    from dqverify.proofs import authoring

    assert dqverify.authoring is authoring
    for name in authoring.__all__:
        value = getattr(authoring, name)
        if inspect.isfunction(value) or inspect.isclass(value):
            assert inspect.getdoc(value), name
