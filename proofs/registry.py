"""The claim registry, built explicitly from one module per paper (no import side effects).

The three built-in papers are :data:`PAPERS`.  Papers of other researchers come in as *plugins*
(issue #16), loaded explicitly by :func:`load_papers`, never by importing this module:

* an installed distribution names them in the entry-point group :data:`ENTRY_POINT_GROUP`
  (``dqverify.papers``); each entry point is a module or an object;
* a repository without packaging names a file (``path/to/claims.py``), a package directory or
  a dotted module (``dqverify check --papers-from ...``).

A paper (module or object) has ``KEY`` (the paper key: letters, digits, ``-`` and ``_``),
``TITLE`` (optional), ``NUMBERED_STATEMENTS`` (optional: every label it lists must have a claim)
and ``claims()``, returning :class:`~dqverify.proofs.model.Claim` objects whose ids start with
``KEY:``.  A module may instead list several papers in ``PAPERS``.  Loading a plugin runs its
code, as pytest runs a ``conftest.py``.  A broken plugin (it does not import, ``claims()``
raises, an id is malformed or clashes, a reference is dangling) becomes one
:class:`PluginError` naming it; the other papers load regardless.

>>> papers, errors = load_papers(entry_points=False)
>>> [p.key for p in papers], errors
(['axyb', 'dqsys', 'sdqo'], [])
"""
from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import re
import sys
import traceback
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Sequence

from .model import MUTANT_SEPARATOR, Check, Claim, Verdict
from .papers import axyb, dqsys, sdqo

__all__ = ["Registry", "PAPERS", "default_registry", "UnknownClaim", "Paper", "PluginError", "load_papers",
           "validate_paper", "registry_with_plugins", "ENTRY_POINT_GROUP", "PAPER_KEY", "NO_PLUGINS_ENV"]

PAPERS = {"axyb": axyb, "dqsys": dqsys, "sdqo": sdqo}
#: The entry-point group an installed distribution registers its papers in.
ENTRY_POINT_GROUP = "dqverify.papers"
#: Set to 1 to skip the papers of installed distributions (``--papers-from`` still loads).
NO_PLUGINS_ENV = "DQVERIFY_NO_PLUGINS"
#: A paper key: it becomes part of every claim id, an HTML anchor and a LaTeX label.
PAPER_KEY = re.compile(r"[A-Za-z0-9_-]{1,40}")
_LABEL = re.compile(r"[a-z][a-z0-9.-]*")


class UnknownClaim(KeyError):
    """A claim id or paper key that the registry does not know."""


@dataclass(frozen=True)
class Paper:
    """One paper: its key, title, numbered statements, claims and where it came from.

    ``source`` says where a plugin was loaded from (``built-in``, ``entry point NAME = VALUE
    (distribution D VERSION)``, ``file PATH`` or ``module NAME``).  An object of this class is
    also a valid plugin by itself (an entry point may name one).
    """

    key: str
    claims: Callable[[], Sequence[Claim]]
    title: str = ""
    numbered_statements: tuple[str, ...] = ()
    source: str = "built-in"

    @property
    def KEY(self) -> str:          # the plugin protocol, so that a Paper is itself a plugin
        return self.key

    @property
    def TITLE(self) -> str:
        return self.title

    @property
    def NUMBERED_STATEMENTS(self) -> tuple[str, ...]:
        return self.numbered_statements


class PluginError(Exception):
    """A plugin that could not be loaded; ``str()`` is one line naming it."""

    def __init__(self, source: str, problem: str, key: str = ""):
        self.source, self.problem, self.key = source, problem, key
        super().__init__(f"paper plugin {source}{f' ({key})' if key else ''}: {problem}")


@dataclass(frozen=True)
class Registry:
    claims: tuple[Claim, ...]
    #: the papers this registry was built from (empty: the papers of the claims, as named by them)
    papers: tuple[Paper, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        seen: set[str] = set()
        for claim in self.claims:
            if claim.id in seen:
                raise ValueError(f"duplicate claim id {claim.id}")
            seen.add(claim.id)

    def ids(self) -> list[str]:
        return [c.id for c in self.claims]

    def get(self, claim_id: str) -> Claim:
        for claim in self.claims:
            if claim.id == claim_id:
                return claim
        raise UnknownClaim(claim_id)

    def paper_keys(self) -> list[str]:
        """Every paper key known here: the registered papers, then those the claims name."""
        keys = [p.key for p in self.papers] or [k for k in PAPERS]
        keys += [c.paper for c in self.claims if c.paper not in keys]
        return list(dict.fromkeys(keys))

    def paper(self, key: str) -> Paper | None:
        """The registered paper ``key`` (``None`` for a registry built from bare claims)."""
        return next((p for p in self.papers if p.key == key), None)

    def for_paper(self, paper: str) -> list[Claim]:
        if paper not in self.paper_keys():
            raise UnknownClaim(paper)
        return [c for c in self.claims if c.paper == paper]

    def closure(self, claim_ids: list[str]) -> list[Claim]:
        """The claims asked for plus their parts, in registry order."""
        wanted: set[str] = set()
        stack = list(claim_ids)
        while stack:
            claim = self.get(stack.pop())
            if claim.id not in wanted:
                wanted.add(claim.id)
                stack.extend(claim.parts)
        return [c for c in self.claims if c.id in wanted]


def _builtin_papers() -> list[Paper]:
    return [Paper(key, module.claims, "", tuple(getattr(module, "NUMBERED_STATEMENTS", ())))
            for key, module in PAPERS.items()]


@lru_cache(maxsize=1)
def default_registry() -> Registry:
    """The three built-in papers (no plugin: see :func:`load_papers`)."""
    papers = _builtin_papers()
    claims: list[Claim] = []
    for paper in papers:
        claims.extend(paper.claims())
    return Registry(tuple(claims), tuple(papers))


# --- plugins -------------------------------------------------------------------------------------

def _one_line(error: BaseException) -> str:
    return traceback.format_exception_only(type(error), error)[-1].strip().splitlines()[0][:300]


def _papers_of(obj: Any, source: str) -> list[Paper]:
    """The papers a loaded module or object declares (``PAPERS`` or itself)."""
    listed = getattr(obj, "PAPERS", None)
    items = list(listed) if isinstance(listed, (list, tuple)) else [obj]
    out = []
    for item in items:
        if isinstance(item, Paper):
            out.append(Paper(item.key, item.claims, item.title, tuple(item.numbered_statements), source))
            continue
        key = getattr(item, "KEY", None)
        claims = getattr(item, "claims", None)
        if not isinstance(key, str):
            raise PluginError(source, "defines no paper KEY (a string such as 'roth')")
        if not callable(claims):
            raise PluginError(source, "defines no claims() function", key)
        title = getattr(item, "TITLE", "") or ""
        numbered = getattr(item, "NUMBERED_STATEMENTS", ()) or ()
        if not isinstance(title, str):
            raise PluginError(source, "TITLE must be a string", key)
        if not (isinstance(numbered, (list, tuple)) and all(isinstance(s, str) for s in numbered)):
            raise PluginError(source, "NUMBERED_STATEMENTS must be a list of labels", key)
        out.append(Paper(key, claims, title, tuple(numbered), source))
    return out


def _load_file(path: Path) -> Any:
    """Import a researcher's file (or package directory) under a private module name."""
    resolved = path.resolve()
    target = resolved / "__init__.py" if resolved.is_dir() else resolved
    name = f"dqverify_plugin_{re.sub(r'[^A-Za-z0-9_]', '_', resolved.stem)}"     # stable: check origins name it
    loaded = sys.modules.get(name)
    if loaded is not None and getattr(loaded, "__dqverify_file__", None) == str(target):
        return loaded
    if loaded is not None:                       # another file of the same name: tell them apart
        name += "_" + hashlib.sha256(str(resolved).encode()).hexdigest()[:12]
    spec = importlib.util.spec_from_file_location(
        name, target, submodule_search_locations=[str(resolved)] if resolved.is_dir() else None)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot import {path}")
    folder = str(resolved.parent)
    if not resolved.is_dir() and folder not in sys.path:    # its sibling modules import, as for a conftest.py
        sys.path.insert(0, folder)
    module = importlib.util.module_from_spec(spec)
    module.__dqverify_file__ = str(target)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    return module


def _is_path(spec: str) -> bool:
    return spec.endswith(".py") or os.sep in spec or "/" in spec or Path(spec).is_dir()


def _from_spec(spec: str) -> tuple[list[Paper], str]:
    """Load ``--papers-from SPEC``: a ``.py`` file, a package directory or a dotted module."""
    if _is_path(spec):
        path = Path(spec)
        source = f"file {spec}"
        if not path.exists():
            raise PluginError(source, "no such file or directory")
        if path.is_dir() and not (path / "__init__.py").is_file():
            raise PluginError(source, "is a directory without __init__.py; name the .py file that defines the paper")
        module = _load_file(path)
    else:
        source = f"module {spec}"
        module = importlib.import_module(spec)
    return _papers_of(module, source), source


def _entry_point_papers() -> list[tuple[list[Paper] | None, str, BaseException | None]]:
    from importlib.metadata import entry_points

    found = []
    for point in sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name):
        dist = getattr(point, "dist", None)
        owner = f" (distribution {dist.name} {dist.version})" if dist is not None else ""
        source = f"entry point {point.name} = {point.value}{owner}"
        try:
            found.append((_papers_of(point.load(), source), source, None))
        except (Exception, SystemExit) as error:                 # noqa: BLE001 - a broken plugin is reported, not raised
            found.append((None, source, error))
    return found


def validate_paper(paper: Paper, taken: dict[str, str]) -> list[Claim]:
    """Call ``paper.claims()`` and check what it returns; raise :class:`PluginError` when it is unusable.

    ``taken`` maps every claim id and paper key already registered to where it came from.
    """
    source, key = paper.source, paper.key
    if not PAPER_KEY.fullmatch(key):
        raise PluginError(source, f"the paper key {key[:40]!r} is not letters, digits, - and _ (at most 40)")
    if f"paper:{key}" in taken:
        raise PluginError(source, f"the paper key {key!r} is already taken by {taken[f'paper:{key}']}", key)
    try:
        claims = list(paper.claims())
    except (Exception, SystemExit) as error:                      # noqa: BLE001
        raise PluginError(source, f"claims() raised {_one_line(error)}", key) from None
    pattern = re.compile(re.escape(key) + r":" + _LABEL.pattern + r"(/[^\s" + re.escape(MUTANT_SEPARATOR) + r"]+)?")
    seen: set[str] = set()
    for claim in claims:
        if not isinstance(claim, Claim):
            raise PluginError(source, f"claims() returned {type(claim).__name__}, not a Claim", key)
        if not isinstance(claim.id, str) or not pattern.fullmatch(claim.id):
            raise PluginError(source, f"bad claim id {str(claim.id)[:60]!r}: ids look like {key}:thm2.1 or "
                                      f"{key}:thm2.1/corrected (label: lower case letters, digits, '.' and '-')", key)
        if claim.id in seen:
            raise PluginError(source, f"claim id {claim.id} occurs twice", key)
        if claim.id in taken:
            raise PluginError(source, f"claim id {claim.id} clashes with {taken[claim.id]}", key)
        seen.add(claim.id)
        if not isinstance(claim.expected, Verdict):
            raise PluginError(source, f"{claim.id}: expected must be a Verdict", key)
        if not all(isinstance(c, Check) for c in claim.checks):
            raise PluginError(source, f"{claim.id}: every check must be a Check", key)
    labels = {c.label for c in claims}
    missing = [s for s in paper.numbered_statements if s not in labels]
    if missing:
        raise PluginError(source, f"numbered statement(s) without a claim: {', '.join(missing)}", key)
    return claims


def load_papers(papers_from: Sequence[str] = (), entry_points: bool | None = None,
                base: Registry | None = None) -> tuple[list[Paper], list[PluginError]]:
    """The built-in papers and every plugin paper that loads, and one error per plugin that does not.

    ``entry_points=None`` loads the installed plugins unless ``$DQVERIFY_NO_PLUGINS`` is set.
    ``base`` is the registry of built-in claims (default :func:`default_registry`).
    """
    return _load(papers_from, entry_points, base)[:2]


def _load(papers_from: Sequence[str], entry_points: bool | None, base: Registry | None):
    base = default_registry() if base is None else base
    if entry_points is None:
        entry_points = os.environ.get(NO_PLUGINS_ENV, "") in ("", "0")
    papers = list(base.papers) or _builtin_papers()
    taken: dict[str, str] = {c.id: f"built-in paper {c.paper}" for c in base.claims}
    taken.update({f"paper:{p.key}": f"the built-in paper {p.key}" for p in papers})
    claims: list[Claim] = list(base.claims)
    errors: list[PluginError] = []
    candidates: list[tuple[list[Paper] | None, str, BaseException | None]] = []
    if entry_points:
        candidates += _entry_point_papers()
    for spec in papers_from:
        try:
            found, source = _from_spec(spec)
            candidates.append((found, source, None))
        except PluginError as error:
            candidates.append((None, error.source, error))
        except (Exception, SystemExit) as error:                 # noqa: BLE001
            source = f"file {spec}" if _is_path(spec) else f"module {spec}"
            candidates.append((None, source, error))
    plugin_claims: dict[str, list[Claim]] = {}
    plugins: list[Paper] = []
    for found, source, error in candidates:
        if error is not None:
            errors.append(error if isinstance(error, PluginError) else
                          PluginError(source, f"cannot be loaded: {_one_line(error)}"))
            continue
        for paper in found or ():
            try:
                got = validate_paper(paper, taken)
            except PluginError as problem:
                errors.append(problem)
                continue
            taken[f"paper:{paper.key}"] = f"{paper.source}"
            taken.update({c.id: paper.source for c in got})
            plugins.append(paper)
            plugin_claims[paper.key] = got
    changed = True
    while changed:                                  # dangling uses/parts: that plugin is broken
        changed = False
        known = {c.id for c in claims} | {c.id for got in plugin_claims.values() for c in got}
        for paper in list(plugins):
            bad = [(c.id, ref) for c in plugin_claims[paper.key] for ref in (*c.uses, *c.parts) if ref not in known]
            if bad:
                errors.append(PluginError(paper.source, f"{bad[0][0]} refers to the unknown claim {bad[0][1]}",
                                          paper.key))
                plugins.remove(paper)
                del plugin_claims[paper.key]
                changed = True
    for paper in plugins:
        claims.extend(plugin_claims[paper.key])
    return papers + plugins, errors, claims


def registry_with_plugins(papers_from: Sequence[str] = (), entry_points: bool | None = None,
                          base: Registry | None = None) -> tuple[Registry, list[PluginError]]:
    """The built-in registry extended by every plugin paper that loads, and the errors of the others."""
    papers, errors, claims = _load(papers_from, entry_points, base)
    return Registry(tuple(claims), tuple(papers)), errors
