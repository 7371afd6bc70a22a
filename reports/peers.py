"""The report's "Peer implementations" section, from a ``dqverify.peers/1`` document (issue #18).

``dqverify oracle peers DIR --json FILE`` grades public implementations (quatica, DQ Robotics,
OpenCV) on an oracle corpus and writes the rows; ``dqverify report --peers FILE`` renders them in
the HTML and the LaTeX/PDF.  This module reads the parsed JSON only: :func:`validate_peers` checks
every field the section shows (one-line :class:`PeersError` otherwise; the rules are those of
``docs/peers.schema.json``, plus finite numbers and passed + convention differences <= graded), and :func:`peers_view`
computes what the templates lay out.  The file may come from anyone, so every string is cut to a
bounded length here and escaped by the templates (HTML autoescape, :func:`tex_escape` for LaTeX).

Columns: family, peer and version, vectors passed of those graded, the worst error relative to the
vector's tolerance (a pass is at most 1), the convention differences (answers that fail a vector
but pass the same input's vector in another convention: labelled, not failures), and the first
failing vector with its one-line reproducer.
"""
from __future__ import annotations

import math
from typing import Any

from dqverify.errors import InputError
from dqverify.schemas import PEERS_SCHEMA

__all__ = ["PEERS_SCHEMA", "PeersError", "validate_peers", "peers_view"]

MAX_ROWS = 500           # rows accepted in one file
MAX_FIELD = 240          # characters shown of a text field
MAX_REPRODUCER = 400     # characters shown of a reproducer (a shell line)
MAX_IDS = 8              # vector ids listed per cell; the rest are counted

_ROW_TEXT = ("family", "peer", "distribution", "version", "call")
_ROW_OPTIONAL_TEXT = ("first_failure", "failure", "reproducer")
_ROW_LISTS = ("convention", "convention_matched", "failed")
_ROW_NUMBERS = ("worst_error", "worst_ratio")


class PeersError(InputError):
    """The peers file is malformed or of another schema (one-line message)."""


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)) and math.isfinite(value)


def _strings(value: Any) -> bool:
    return isinstance(value, list) and all(isinstance(item, str) for item in value)


def validate_peers(document: Any, where: str = "peers") -> None:
    """Check the parts of a ``dqverify.peers/1`` document the report shows."""
    if not isinstance(document, dict):
        raise PeersError(f"{where}: expected a JSON object, got {type(document).__name__}")
    schema = document.get("schema")
    if schema != PEERS_SCHEMA:
        raise PeersError(f"{where}: schema is {str(schema)[:60]!r}, expected {PEERS_SCHEMA!r}")
    rows = document.get("rows")
    if not isinstance(rows, list):
        raise PeersError(f"{where}: 'rows' must be a list")
    if len(rows) > MAX_ROWS:
        raise PeersError(f"{where}: {len(rows)} rows, more than {MAX_ROWS}")
    if "missing" in document and not _strings(document["missing"]):
        raise PeersError(f"{where}: 'missing' must be a list of strings")
    corpus = document.get("corpus")
    if corpus is not None:
        if not isinstance(corpus, dict):
            raise PeersError(f"{where}: 'corpus' must be an object")
        if corpus.get("seed") is not None and not _is_int(corpus["seed"]):
            raise PeersError(f"{where}: corpus 'seed' must be an integer or null")
        if "families" in corpus and not _strings(corpus["families"]):
            raise PeersError(f"{where}: corpus 'families' must be a list of strings")
        if "vectors" in corpus and not (_is_int(corpus["vectors"]) and corpus["vectors"] >= 0):
            raise PeersError(f"{where}: corpus 'vectors' must be a count")
    for index, row in enumerate(rows):
        at = f"{where}: rows[{index}]"
        if not isinstance(row, dict):
            raise PeersError(f"{at} is not an object")
        for key in (*_ROW_TEXT, *_ROW_OPTIONAL_TEXT, *_ROW_LISTS, *_ROW_NUMBERS, "passed", "graded"):
            if key not in row:
                raise PeersError(f"{at} has no {key!r}")
        for key in _ROW_TEXT:
            if not isinstance(row[key], str):
                raise PeersError(f"{at}: {key!r} must be a string")
        for key in _ROW_OPTIONAL_TEXT:
            if row[key] is not None and not isinstance(row[key], str):
                raise PeersError(f"{at}: {key!r} must be a string or null")
        for key in _ROW_LISTS:
            if not _strings(row[key]):
                raise PeersError(f"{at}: {key!r} must be a list of strings")
        for key in _ROW_NUMBERS:
            value = row[key]
            if value is not None and not (_is_number(value) and value >= 0):
                raise PeersError(f"{at}: {key!r} must be a finite number >= 0, or null (not finite)")
        for key in ("passed", "graded"):
            if not (_is_int(row[key]) and row[key] >= 0):
                raise PeersError(f"{at}: {key!r} must be a count (an integer >= 0)")
        if row["passed"] > row["graded"]:
            raise PeersError(f"{at}: passed {row['passed']} of only {row['graded']} graded")
        if row["passed"] + len(row["convention"]) > row["graded"]:
            raise PeersError(f"{at}: {row['passed']} passed and {len(row['convention'])} convention differences, "
                             f"more than the {row['graded']} graded")


def _text(value: Any, limit: int = MAX_FIELD) -> str:
    """A one-line text field, whitespace folded, cut at ``limit`` characters."""
    if not isinstance(value, str):
        return ""
    text = " ".join(value.split())
    return text if len(text) <= limit else text[:limit] + "..."


def _ids(items: list[str]) -> dict:
    return {"shown": [_text(i, 80) for i in items[:MAX_IDS]], "more": max(0, len(items) - MAX_IDS)}


def _number(value: float | None) -> str:
    return "not finite" if value is None else f"{value:.3g}"


def _row_view(row: dict) -> dict:
    failures = row["graded"] - row["passed"] - len(row["convention"])
    ratio = row["worst_ratio"]
    return {
        "family": _text(row["family"], 80),
        "peer": _text(row["peer"], 80),
        "distribution": _text(row["distribution"], 80),
        "version": _text(row["version"], 80),
        "call": _text(row["call"]),
        "passed": row["passed"],
        "graded": row["graded"],
        "failures": max(0, failures),
        "ok": failures <= 0,
        # the worst error relative to the tolerance (<= 1 passes), then the absolute error
        "worst": "not finite" if ratio is None else f"{ratio:.3g}",
        "worst_ok": ratio is not None and ratio <= 1,
        "worst_error": _number(row["worst_error"]),
        "conventions": len(row["convention"]),
        "convention_ids": _ids(row["convention"]),
        "convention_matched": [_text(m, 80) for m in row["convention_matched"][:MAX_IDS]],
        "first_failure": _text(row["first_failure"], 80) if row["first_failure"] is not None else None,
        "failure": _text(row["failure"]),
        "failed": _ids(row["failed"]),
        "reproducer": _text(row["reproducer"], MAX_REPRODUCER) if row["reproducer"] is not None else None,
    }


def peers_view(document: dict) -> dict:
    """What the "Peer implementations" section shows.  ``document`` must pass :func:`validate_peers`."""
    validate_peers(document)
    rows = [_row_view(row) for row in document["rows"]]
    corpus = document.get("corpus") or {}
    families = [_text(f, 40) for f in (corpus.get("families") or [])[:20]]
    parts = []
    if corpus.get("seed") is not None:
        parts.append(f"seed {corpus['seed']}")
    if families:
        parts.append("families " + ", ".join(families))
    if corpus.get("vectors") is not None:
        parts.append(f"{corpus['vectors']} vectors")
    return {
        "schema": PEERS_SCHEMA,
        "rows": rows,
        "missing": [_text(line) for line in (document.get("missing") or [])[:50]],
        "corpus": "; ".join(parts),
        "n_failing": sum(1 for r in rows if not r["ok"]),
        "n_conventions": sum(1 for r in rows if r["conventions"]),
    }
