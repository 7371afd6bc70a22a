"""Imports flow one way: the algebra and tiers at the bottom, the registry above them, the views
reading JSON only, the command line on top (DESIGN.md, "Layout").  Each rule is checked on the
source (every import statement, at module level or in a function body) and, for the promises
about what an import loads, in a fresh interpreter through ``sys.modules``.
"""
from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: folder -> the dqverify part it becomes (pyproject.toml, [tool.setuptools.package-dir])
FOLDERS = {"dqverify": "dqverify", "symbolic": "dqverify.symbolic", "numeric": "dqverify.numeric",
           "proofs": "dqverify.proofs", "reports": "dqverify.reports", "cli": "dqverify.cli"}
BASE = {"dqverify.conventions", "dqverify.schemas", "dqverify.errors"}
#: part -> the parts it may import (besides itself)
ALLOWED = {
    "base": set(),
    "dqverify.symbolic": {"base"},
    "dqverify.numeric": {"base"},
    "dqverify.proofs": {"base", "dqverify.symbolic", "dqverify.numeric"},
    "dqverify.reports": {"base"},
    "dqverify.cli": {"base", "dqverify.symbolic", "dqverify.numeric", "dqverify.proofs", "dqverify.reports"},
    "dqverify.__main__": {"dqverify.cli"},
    "dqverify": set(),            # the public API names its modules as strings and loads them lazily
}


def _module_name(path: Path) -> str:
    folder = path.relative_to(ROOT).parts[0]
    rest = path.relative_to(ROOT / folder).with_suffix("").parts
    name = ".".join((FOLDERS[folder], *rest))
    return name[: -len(".__init__")] if name.endswith(".__init__") else name


def _part(module: str) -> str:
    if module in BASE:
        return "base"
    if module in ("dqverify", "dqverify.__main__"):
        return module
    return ".".join(module.split(".")[:2])


def _imports(path: Path) -> list[tuple[int, str]]:
    """Every ``dqverify.*`` module imported by ``path``, relative imports resolved."""
    module = _module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found.append((node.lineno, target))
            found += [(node.lineno, f"{target}.{alias.name}") for alias in node.names]
    return [(line, name) for line, name in found if name == "dqverify" or name.startswith("dqverify.")]


def _sources():
    for folder in FOLDERS:
        yield from sorted((ROOT / folder).rglob("*.py"))


def _is_module(name: str) -> bool:
    """``from pkg import name`` names a module or an attribute; keep only real modules and packages."""
    parts = name.split(".")
    for folder, part in sorted(FOLDERS.items(), key=lambda item: -len(item[1])):
        head = part.split(".")
        if parts[: len(head)] == head:
            rest = parts[len(head):]
            where = ROOT / folder / Path(*rest) if rest else ROOT / folder
            return where.with_suffix(".py").is_file() or (where / "__init__.py").is_file()
    return False


def test_the_rules_see_every_room():
    parts = {_part(_module_name(path)) for path in _sources()}
    assert parts == set(ALLOWED), parts


def test_imports_flow_one_way():
    offences = []
    for path in _sources():
        here = _part(_module_name(path))
        for line, target in _imports(path):
            if not _is_module(target):
                continue
            there = _part(target)
            if there != here and there not in ALLOWED[here]:
                offences.append(f"{path.relative_to(ROOT)}:{line}: {here} imports {target}")
    assert not offences, "\n".join(offences)


def test_the_rule_checker_catches_a_forbidden_import(tmp_path, monkeypatch):
    """The checker itself has power: a view importing the registry is reported."""
    fake = ROOT / "reports" / "_layer_probe.py"
    monkeypatch.setattr(sys.modules[__name__], "_sources", lambda: iter([fake]))
    fake.write_text("from dqverify.proofs import registry\nfrom ..numeric import tiers\n", encoding="utf-8")
    try:
        with pytest.raises(AssertionError, match="dqverify.reports imports dqverify.proofs.registry"):
            test_imports_flow_one_way()
    finally:
        fake.unlink()


def _loaded_after(statement: str) -> set[str]:
    code = f"import sys, json; {statement}; print(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    return set(json.loads(out.stdout))


def test_views_load_no_algebra_and_no_registry():
    loaded = _loaded_after("import dqverify.reports")
    assert not {"sympy", "flint", "mpmath", "dqverify.proofs", "dqverify.numeric", "dqverify.symbolic"} & loaded


def test_conventions_need_no_numpy():
    loaded = _loaded_after("import dqverify.conventions, dqverify.schemas, dqverify.errors")
    assert not {"numpy", "sympy", "flint", "mpmath"} & loaded
    assert not {m for m in loaded if m.startswith("dqverify.")} - {"dqverify.conventions", "dqverify.schemas",
                                                                    "dqverify.errors"}


def test_symbolic_loads_no_numeric_engine():
    """SymPy itself imports mpmath (a hard dependency) and python-flint (its ground types when
    installed); dqverify.symbolic adds neither numpy nor dqverify's numeric engine."""
    loaded = _loaded_after("import dqverify.symbolic")
    assert not {"numpy", "dqverify.numeric", "dqverify.proofs", "dqverify.reports", "dqverify.cli"} & loaded


def test_nothing_but_the_entry_point_imports_the_face():
    loaded = _loaded_after("import dqverify, dqverify.proofs, dqverify.reports; dqverify.check")
    assert not {m for m in loaded if m == "dqverify.cli" or m.startswith("dqverify.cli.")}


def test_no_tier_name_branches_outside_the_tiers_module():
    """A tier owns its numbers: nobody else asks a tier for its name to decide what to do."""
    offences = []
    for path in _sources():
        if path == ROOT / "numeric" / "tiers.py":
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if ".name ==" in line or ".name !=" in line or ".name in " in line:
                if "tier" in line or "Tier" in line:
                    offences.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
            elif "tier.name" in line.replace("_tier.name", "tier.name"):
                offences.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not offences, "\n".join(offences)
