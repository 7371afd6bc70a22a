"""Where each claim comes from: its check's source (``module:function`` -> file and line, pinned to
the run's git revision) and the paper's page, equation and line span (issue #16).

Everything is read from the results JSON, defensively: old results files have no ``origin`` per
check, no ``source`` per claim and no ``git_remote`` in the environment, and still render.  A
results file is input from strangers, so nothing here is trusted to be a URL: a link is built only
from a remote of the form ``https://host/path`` (as :func:`dqverify.proofs.runner.environment`
records it), a hexadecimal revision and a repository path made of safe characters.

>>> env = {"git_revision": "2885045aa1b2c3d4e5f60718293a4b5c6d7e8f90", "git_remote": "https://github.com/o/dqverify"}
>>> link = check_source({"origin": "dqverify.proofs.papers.axyb.theorems:thm35_cases", "origin_line": 120}, env)
>>> link["text"], link["href"]
('proofs/papers/axyb/theorems.py:120 @ 2885045aa1b2', 'https://github.com/o/dqverify/blob/2885045aa1b2c3d4e5f60718293a4b5c6d7e8f90/proofs/papers/axyb/theorems.py#L120')
>>> check_source({"origin": "dqverify.proofs.papers.axyb.theorems:thm35_cases"}, {"git_revision": "2885045"})["href"] is None
True
>>> describe_source({"page": 7, "equation": "(3.2)", "lines": [120, 131]})
'p. 7, eq. (3.2), lines 120-131'
"""
from __future__ import annotations

import re
from typing import Any
from urllib.parse import quote

__all__ = ["PACKAGE_DIRS", "check_source", "describe_source", "pinned_url", "remote_of", "revision_of"]

#: import name -> folder in the repository (pyproject.toml, [tool.setuptools.package-dir]); longest first
PACKAGE_DIRS = (
    ("dqverify.proofs.papers", "proofs/papers"), ("dqverify.symbolic", "symbolic"), ("dqverify.numeric", "numeric"),
    ("dqverify.proofs", "proofs"), ("dqverify.reports", "reports"), ("dqverify.cli", "cli"),
    ("dqverify.examples", "examples"), ("dqverify", "dqverify"),
)

_MODULE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*")
_FUNCTION = re.compile(r"[A-Za-z_<][A-Za-z0-9_.<>]*")
_PATH = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+-]*(/[A-Za-z0-9_][A-Za-z0-9_.+-]*)*\.py")
_REVISION = re.compile(r"([0-9a-f]{7,64})(-dirty)?")
_REMOTE = re.compile(r"https://[A-Za-z0-9-]+(\.[A-Za-z0-9-]+)*(/[A-Za-z0-9_.~-]+)+")
MAX_SHOWN = 160


def _text(value: Any, limit: int = MAX_SHOWN) -> str:
    text = str(value)
    return text if len(text) <= limit else text[:limit] + "..."


def revision_of(environment: dict) -> tuple[str | None, bool]:
    """The run's git revision (a full or abbreviated hexadecimal hash) and whether the working tree
    had local changes; ``(None, False)`` when the results do not know it."""
    match = _REVISION.fullmatch(str((environment or {}).get("git_revision") or ""))
    return (match.group(1), bool(match.group(2))) if match else (None, False)


def remote_of(environment: dict) -> str | None:
    """The run's remote as ``https://host/path`` (no ``..``, no query, no credentials), else ``None``."""
    remote = (environment or {}).get("git_remote")
    if not isinstance(remote, str):
        return None
    remote = remote.strip().rstrip("/")
    if remote.endswith(".git"):
        remote = remote[:-4]
    if not _REMOTE.fullmatch(remote) or "/../" in remote + "/" or "/./" in remote + "/":
        return None
    return remote


def pinned_url(remote: str, revision: str, path: str, line: int | None) -> str:
    """The web address of ``path`` (and ``line``) at ``revision`` on the forge of ``remote``:
    GitHub-style ``/blob/REV/PATH#L12`` by default, ``/-/blob/`` on GitLab, ``/src/REV/PATH#lines-12``
    on Bitbucket, ``/src/commit/`` on Gitea and Codeberg."""
    host = remote.split("/")[2]
    where = quote(path, safe="/")
    if "gitlab" in host:
        return f"{remote}/-/blob/{revision}/{where}" + (f"#L{line}" if line else "")
    if host == "bitbucket.org":
        return f"{remote}/src/{revision}/{where}" + (f"#lines-{line}" if line else "")
    if host == "codeberg.org" or "gitea" in host or "forgejo" in host:
        return f"{remote}/src/commit/{revision}/{where}" + (f"#L{line}" if line else "")
    return f"{remote}/blob/{revision}/{where}" + (f"#L{line}" if line else "")


def _origin_parts(check: dict) -> tuple[str | None, str | None, str | None, int | None]:
    """(module, function, file, line) from a check record, in any of the shapes the runner wrote
    or may write: ``origin: "module:function"``, ``origin: {"function", "file", "line"}``, or
    ``origin_file`` / ``origin_path`` / ``origin_line`` beside it."""
    origin = check.get("origin")
    text, file, line = None, None, None
    if isinstance(origin, str):
        text = origin
    elif isinstance(origin, dict):
        text = origin.get("function") if isinstance(origin.get("function"), str) else None
        if text and ":" not in text and isinstance(origin.get("module"), str):
            text = f"{origin['module']}:{text}"
        file = origin.get("path") or origin.get("file")
        line = origin.get("line")
    file = file or check.get("origin_path") or check.get("origin_file")
    line = line if line is not None else check.get("origin_line")
    module = function = None
    if text:
        module, _, function = text.partition(":")
        if not _MODULE.fullmatch(module) or not _FUNCTION.fullmatch(function or ""):
            module = function = None
    if not isinstance(line, int) or isinstance(line, bool) or line <= 0:
        line = None
    return module, function, file if isinstance(file, str) else None, line


def _repository_path(module: str | None, file: str | None) -> str | None:
    """The file's path in the repository: a relative ``file`` as given, else from the module's name
    through the package folders (``dqverify.proofs.papers.axyb.theorems`` ->
    ``proofs/papers/axyb/theorems.py``).  Modules of other distributions (plugins) have none."""
    if file and not file.startswith("/") and _PATH.fullmatch(file) and ".." not in file.split("/"):
        return file
    if not module:
        return None
    for package, folder in PACKAGE_DIRS:
        if module == package or module.startswith(package + "."):
            rest = module[len(package):].lstrip(".").replace(".", "/")
            stem = f"{folder}/{rest}" if rest else folder
            if (file and file.replace("\\", "/").endswith(f"/{stem}/__init__.py")) or not rest:
                return f"{stem}/__init__.py"
            return f"{stem}.py"
    return None


def check_source(check: dict, environment: dict) -> dict | None:
    """How the report shows where a check's code is: ``{"function", "path", "line", "text", "href",
    "dirty"}``, or ``None`` when the results do not say (old files).

    ``href`` is set only when the path, the revision and the remote are all known; otherwise
    ``text`` (``path:line @ revision``, or the ``module:function`` alone) is shown without a link."""
    module, function, file, line = _origin_parts(check)
    if module is None:
        return None
    path = _repository_path(module, file)
    revision, dirty = revision_of(environment)
    remote = remote_of(environment)
    where = (f"{path}:{line}" if line else path) if path else None
    if where and revision:
        text = f"{where} @ {revision[:12]}" + (" (local changes)" if dirty else "")
    else:
        text = where or ""
    href = pinned_url(remote, revision, path, line) if (path and revision and remote) else None
    return {"function": _text(f"{module}:{function}"), "path": path, "line": line, "text": _text(text),
            "href": href, "dirty": dirty}


def describe_source(source: Any) -> str:
    """A claim's place in its paper (``source`` of the results JSON): ``p. 7, eq. (3.2), lines
    120-131`` (the file first, when given); ``""`` when absent or unusable."""
    if isinstance(source, str):
        return _text(source.strip())
    if not isinstance(source, dict):
        return ""
    parts = []
    if isinstance(source.get("file"), str) and source["file"].strip():
        parts.append(_text(source["file"].strip(), 80))
    page = source.get("page")
    if isinstance(page, (int, str)) and not isinstance(page, bool) and str(page).strip():
        parts.append(f"p. {_text(page, 20)}")
    if isinstance(source.get("equation"), str) and source["equation"].strip():
        label = _text(source["equation"].strip(), 60)
        parts.append(f"eq. {label}" if label.startswith("(") else label)     # "(3.2)", or "Theorem 3.5"
    lines = source.get("lines")
    if isinstance(lines, (list, tuple)) and len(lines) == 2 and all(
            isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in lines):
        parts.append(f"lines {lines[0]}-{lines[1]}" if lines[0] != lines[1] else f"line {lines[0]}")
    return ", ".join(parts)
