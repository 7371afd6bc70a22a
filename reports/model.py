"""The report's view of a ``dqverify.results/1`` document.

Everything the two templates show is computed here, once, from the results JSON: counts per
paper, findings (every REFUTED claim with its counterexample and corrected form), sections per
paper, the example comparison tables and the environment stamp.  The templates only lay it out.
"""
from __future__ import annotations

import re
from fractions import Fraction
from typing import Any

from dqverify.errors import InputError
from dqverify.schemas import RESULTS_SCHEMA, VERDICT_MEANING, VERDICTS

from .badges import badge_counts
from .deps import dependencies, paper_graph
from .provenance import check_source, describe_source, remote_of, revision_of

__all__ = [
    "RESULTS_SCHEMA", "VERDICTS", "PAPER_TITLES", "ResultsError", "validate_results",
    "build_view", "pretty_lines", "format_dq", "paper_keys",
]

PAPER_ORDER = ("axyb", "dqsys", "sdqo")
PAPER_TITLES = {
    "axyb": 'Y. Zhang, Y. Li, R. Tao, T. Wang, "Solving dual quaternion matrix equation AX - YB = C", '
            "Filomat (2025)",
    "dqsys": 'L.-M. Xie, Q.-W. Wang, "A system of dual quaternion matrix equations with its applications"',
    "sdqo": 'L. Qi, "Standard dual quaternion optimization and its application in hand-eye calibration" (2022)',
}
PAPER_SHORT = {"axyb": "AX - YB = C", "dqsys": "AX = B, XC = D", "sdqo": "standard DQ optimization"}
#: Claims whose evidence carries a comparison table, and the evidence key of the table.
EXAMPLE_TABLES = (
    ("axyb:ex4.2", "comparison", "Example 4.2: printed minimal F^R-norm solution against the exact one"),
    ("axyb:ex4.4", "comparison_with_general_solution",
     "Example 4.4: printed 'Hermitian solution' against the exact general minimal-norm solution"),
)
COMPONENTS = ("st.1", "st.i", "st.j", "st.k", "I.1", "I.i", "I.j", "I.k")


class ResultsError(InputError):
    """The results file is unreadable, malformed or of another schema (one-line message)."""


# --- loading ---------------------------------------------------------------------------------------

def validate_results(document: Any, where: str = "results") -> None:
    """Check the parts of the document the report relies on."""
    if not isinstance(document, dict):
        raise ResultsError(f"{where}: expected a JSON object, got {type(document).__name__}")
    schema = document.get("schema")
    if schema != RESULTS_SCHEMA:
        raise ResultsError(f"{where}: schema is {schema!r}, expected {RESULTS_SCHEMA!r}")
    claims = document.get("claims")
    if not isinstance(claims, list):
        raise ResultsError(f"{where}: 'claims' must be a list")
    seen = set()
    for index, claim in enumerate(claims):
        if not isinstance(claim, dict):
            raise ResultsError(f"{where}: claims[{index}] is not an object")
        for key in ("id", "verdict", "statement", "scope", "evidence"):
            if key not in claim:
                raise ResultsError(f"{where}: claims[{index}] has no {key!r}")
        if not isinstance(claim["id"], str) or not claim["id"]:
            raise ResultsError(f"{where}: claims[{index}] has no valid id")
        if claim["id"] in seen:
            raise ResultsError(f"{where}: claim id {claim['id']!r} occurs twice")
        seen.add(claim["id"])
        if claim["verdict"] not in VERDICTS:
            raise ResultsError(f"{where}: claim {claim['id']}: unknown verdict {claim['verdict']!r}")
        if not isinstance(claim["evidence"], list) or not all(isinstance(e, dict) for e in claim["evidence"]):
            raise ResultsError(f"{where}: claim {claim['id']}: 'evidence' must be a list of objects")
        if claim["statement"] is not None and not isinstance(claim["statement"], str):
            raise ResultsError(f"{where}: claim {claim['id']}: 'statement' must be a string")
        paper = claim.get("paper") or claim["id"].split(":", 1)[0]
        if not isinstance(paper, str) or not _PAPER_KEY.fullmatch(paper):
            # the paper key becomes a LaTeX label and an HTML anchor: letters, digits, - and _ only
            raise ResultsError(f"{where}: claim {claim['id'][:60]!r}: the paper {str(paper)[:40]!r} is not a paper "
                               f"key (letters, digits, - and _)")


_PAPER_KEY = re.compile(r"[A-Za-z0-9_-]{1,40}")


def paper_keys(document: dict) -> list[str]:
    """The papers of a valid results document, in report order (the built-in ones first)."""
    present = {_paper_of(c) for c in document["claims"]}
    return [p for p in PAPER_ORDER if p in present] + sorted(present - set(PAPER_ORDER))


def _paper_title(document: dict, key: str) -> str:
    """The paper's title: the built-in one, else the one a plugin paper gave (results ``papers``), else its key."""
    if key in PAPER_TITLES:
        return PAPER_TITLES[key]
    described = document.get("papers")
    entry = described.get(key) if isinstance(described, dict) else None
    title = entry.get("title") if isinstance(entry, dict) else None
    return title[:MAX_TEXT] if isinstance(title, str) and title.strip() else key


# --- pretty printing of counterexamples and evidence -------------------------------------------------

_NUMBER = re.compile(r"^-?\d+(/\d+)?$|^-?\d*\.\d+([eE][-+]?\d+)?$|^-?\d+[eE][-+]?\d+$")
MAX_NUMBER = 12          # longer exact numbers are shown as ~decimals
MAX_ROWS = 4             # matrices: rows and columns shown
MAX_ITEMS = 8            # lists: items shown
MAX_TEXT = 240           # strings: characters shown


def _is_scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _num(value: Any) -> str:
    """A number, shortened: long exact rationals become ``~`` six significant digits."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    text = str(value)
    if isinstance(value, int) or re.fullmatch(r"-?\d{1,24}", text):
        return text                                   # integers (seeds, ranks) stay exact
    if len(text) > MAX_NUMBER and _NUMBER.match(text):
        try:
            return "~" + f"{float(Fraction(text)):.6g}"
        except (ValueError, ZeroDivisionError, OverflowError):
            pass
    return text


def _is_number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)) or (
        isinstance(value, str) and bool(_NUMBER.match(value)))


def _quaternion(parts: list, units=("", "i", "j", "k")) -> str:
    terms = []
    for coefficient, unit in zip(parts, units):
        text = _num(coefficient)
        if text in ("0", "0.0", "-0", "0/1"):
            continue
        negative = text.startswith("-")
        magnitude = text[1:] if negative else text
        if unit and magnitude == "1":
            magnitude = ""
        terms.append(("- " if negative else "+ ") + magnitude + unit)
    if not terms:
        return "0"
    joined = " ".join(terms)
    return joined[2:] if joined.startswith("+ ") else "-" + joined[2:]


def format_dq(entry: list, eps: str = "eps") -> str:
    """One dual quaternion from its 8 components ``[st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]``.

    >>> format_dq(["-3", "0", "1", "-2", "2", "-1", "-3", "2"])
    '(-3 + j - 2k) + eps(2 - i - 3j + 2k)'
    >>> format_dq([1, 0, 0, 0, 0, 0, 0, 0])
    '1'
    """
    standard, dual = _quaternion(entry[:4]), _quaternion(entry[4:])
    if dual == "0":
        return standard
    left = standard if re.fullmatch(r"-?[\w./~]+", standard) else f"({standard})"
    return f"{left} + {eps}({dual})"


def _is_dq(value: Any) -> bool:
    return isinstance(value, list) and len(value) == 8 and all(_is_number(v) for v in value)


def _is_dq_matrix(value: Any) -> bool:
    return (isinstance(value, list) and value and all(isinstance(r, list) and r for r in value)
            and all(_is_dq(e) for r in value for e in r)
            and len({len(r) for r in value}) == 1)


def _is_real_matrix(value: Any) -> bool:
    return (isinstance(value, list) and value and all(isinstance(r, list) and r for r in value)
            and all(_is_number(e) for r in value for e in r) and len({len(r) for r in value}) == 1)


def _cut(items: list, limit: int) -> tuple[list, int]:
    return (items[:limit], len(items) - limit) if len(items) > limit else (items, 0)


def _format_value(value: Any, eps: str) -> list[str]:
    """Lines for one value."""
    if _is_dq_matrix(value) and len(value) == 1 and len(value[0]) == 1:
        return [format_dq(value[0][0], eps)]
    if _is_dq_matrix(value):
        rows, more_rows = _cut(value, MAX_ROWS)
        lines = []
        for row in rows:
            cells, more_cols = _cut(row, MAX_ROWS)
            text = "; ".join(format_dq(e, eps) for e in cells)
            lines.append("[ " + text + (f"; ... {more_cols} more" if more_cols else "") + " ]")
        if more_rows:
            lines.append(f"... {more_rows} more rows")
        shape = f"{len(value)} x {len(value[0])} dual quaternion matrix"
        return [shape + ":"] + ["  " + line for line in lines]
    if _is_real_matrix(value):
        if all(len(r) == 1 for r in value):                     # a column vector
            items, more = _cut([_num(r[0]) for r in value], 3 * MAX_ITEMS)
            return ["[" + ", ".join(items) + (f", ... {more} more" if more else "") + "]^T"]
        rows, more_rows = _cut(value, 2 * MAX_ROWS)
        lines = []
        for row in rows:
            cells, more_cols = _cut(row, 2 * MAX_ROWS)
            lines.append("[" + ", ".join(_num(c) for c in cells) + (", ..." if more_cols else "") + "]")
        if more_rows:
            lines.append(f"... {more_rows} more rows")
        return lines
    if _is_dq(value):
        return [format_dq(value, eps)]
    if isinstance(value, dict):
        if all(_is_scalar(v) for v in value.values()):
            return [", ".join(f"{k}: {_format_scalar(v)}" for k, v in value.items())]
        lines = []
        for key, item in value.items():
            sub = _format_value(item, eps)
            if len(sub) == 1:
                lines.append(f"{key}: {sub[0]}")
            else:
                lines.append(f"{key}:")
                lines.extend("  " + s for s in sub)
        return lines
    if isinstance(value, list):
        items, more = _cut(value, MAX_ITEMS)
        if all(_is_scalar(v) for v in items):
            return ["[" + ", ".join(_format_scalar(v) for v in items) + (f", ... {more} more" if more else "") + "]"]
        lines = []
        for item in items:
            sub = _format_value(item, eps)
            lines.append("- " + sub[0])
            lines.extend("  " + s for s in sub[1:])
        if more:
            lines.append(f"... {more} more")
        return lines
    return [_format_scalar(value)]


def _format_scalar(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, str) and not _is_number(value):
        return value if len(value) <= MAX_TEXT else value[:MAX_TEXT] + f"... ({len(value) - MAX_TEXT} more characters)"
    return _num(value)


def pretty_lines(value: Any, eps: str = "eps") -> list[dict]:
    """A counterexample (or evidence) as ``[{"key": ..., "lines": [...]}]``, truncated sensibly:
    dual quaternion matrices as entries ``a + bi + cj + dk + eps(...)`` (at most 4 x 4 shown), long
    exact rationals as ``~`` six digits, lists after 8 items, text after 240 characters.

    >>> pretty_lines({"sizes": [1, 1, 1], "A": [[["1", "0", "0", "0", "0", "2", "0", "0"]]]})
    [{'key': 'sizes', 'lines': ['[1, 1, 1]']}, {'key': 'A', 'lines': ['1 + eps(2i)']}]
    """
    if value is None:
        return []
    if not isinstance(value, dict):
        return [{"key": "", "lines": _format_value(value, eps)}]
    out = []
    for key, item in value.items():
        lines = _format_value(item, eps)
        out.append({"key": str(key), "lines": lines})
    return out


# --- the view ------------------------------------------------------------------------------------

def _paper_of(claim: dict) -> str:
    return claim.get("paper") or claim["id"].split(":", 1)[0]


def _scope_parts(scope: str) -> list[str]:
    """A claim's scope split at its per-method parts: ``[symbolic] ...; [exact] ...``."""
    parts = [p.strip() for p in re.split(r";\s*(?=\[[a-z0-9_ -]+\])", str(scope or "")) if p.strip()]
    return parts or [""]


SEVERITIES = ("substantive", "presentational")


def _short(value: Any) -> str:
    """A one-line text field of a results file, as text (``""`` when absent), cut at ``MAX_TEXT``."""
    if not isinstance(value, str):
        return ""
    text = " ".join(value.split())
    return text if len(text) <= MAX_TEXT else text[:MAX_TEXT] + "..."


def _severity(claim: dict) -> str | None:
    """``substantive`` or ``presentational`` as the claim states it; anything else is not classified."""
    value = claim.get("severity")
    return value if value in SEVERITIES else None


def _severity_rows(papers: list[str], claims: list[dict]) -> dict:
    """Per paper, the REFUTED claims by severity (computed from the claims, so results files
    without ``summary.severity`` count too: every REFUTED claim is then unclassified)."""
    rows = []
    for paper in papers:
        row = {"paper": paper, "refuted": 0, "substantive": 0, "presentational": 0, "unclassified": 0}
        for claim in claims:
            if _paper_of(claim) == paper and claim["verdict"] == "REFUTED" and not claim.get("mutant_of"):
                row["refuted"] += 1
                row[_severity(claim) or "unclassified"] += 1
        rows.append(row)
    total = {k: sum(r[k] for r in rows) for k in ("refuted", "substantive", "presentational", "unclassified")}
    return {"rows": rows, "total": total}


def _check_view(check: dict, environment: dict | None = None) -> dict:
    evidence = check.get("evidence") or {}
    counts = evidence.get("counts") if isinstance(evidence.get("counts"), dict) else {}
    scope = str(check.get("scope", ""))
    if counts and all(f"{k}: {v}" in scope for k, v in counts.items()):
        counts = {}                                   # the scope already states the counts
    facts = []
    for key, value in evidence.items():
        if key in ("counts", "comparison", "comparison_with_general_solution"):
            continue
        if _is_scalar(value) or (isinstance(value, dict) and all(_is_scalar(v) for v in value.values())
                                 and len(value) <= 8) or (isinstance(value, list) and len(value) <= 12
                                                          and all(_is_scalar(v) for v in value)):
            facts.append({"key": str(key), "value": _format_value(value, "eps")[0]})
    return {
        "name": check.get("name", ""),
        "method": check.get("method", ""),
        "role": check.get("role", "decide"),
        "outcome": check.get("outcome", ""),
        "scope": check.get("scope", ""),
        "instances": check.get("instances"),
        "reason": check.get("reason", ""),
        "description": check.get("description", ""),
        "counts": [{"key": str(k), "value": v} for k, v in counts.items()],
        "facts": facts[:10],
        "has_counterexample": bool(check.get("counterexample")),
        "origin": check_source(check, environment or {}),
    }


def _table_view(claim: dict, key: str, caption: str) -> dict | None:
    for check in claim.get("evidence", []):
        rows = (check.get("evidence") or {}).get(key)
        if isinstance(rows, list) and rows and all(isinstance(r, dict) for r in rows):
            shaped = []
            for row in rows:
                shaped.append({
                    "entry": str(row.get("entry", "")),
                    "printed": str(row.get("printed", "")),
                    "ours": str(row.get("ours", "")),
                    "movement_bound": str(row.get("movement_bound", "")),
                    "allowed": str(row.get("allowed", "")),
                    "difference": str(row.get("difference", "")),
                    "match": bool(row.get("match")),
                    "within_rounding": row.get("within_rounding"),
                })
            mismatches = [r for r in shaped if not r["match"]]
            return {
                "claim": claim["id"], "verdict": claim["verdict"], "key": key, "caption": caption,
                "check": check.get("name", ""), "rows": shaped, "mismatches": len(mismatches),
                "beyond_rounding": sum(1 for r in shaped if r["within_rounding"] is False),
                "mismatch_entries": [r["entry"] for r in mismatches],
            }
    return None


def _corrected_for(claim_id: str, by_id: dict) -> dict | None:
    """The ``<id>/corrected`` claim, else the corrected form of the claim it is a part of."""
    candidates = [claim_id + "/corrected"]
    head = claim_id
    while "/" in head:
        head = head.rsplit("/", 1)[0]
        candidates.append(head + "/corrected")
    for index, candidate in enumerate(candidates):
        if candidate in by_id and candidate != claim_id:
            return {"claim": by_id[candidate], "of_parent": index > 0}
    return None


def build_view(document: dict, *, extra: dict | None = None) -> dict:
    """The view model both templates render.  ``document`` must be a valid results document."""
    validate_results(document)
    claims = document["claims"]
    by_id = {c["id"]: c for c in claims}
    papers = paper_keys(document)

    environment = document.get("environment") if isinstance(document.get("environment"), dict) else {}
    deps = dependencies(claims)

    def ref(cid: str) -> dict:
        return {"id": cid, "verdict": by_id[cid]["verdict"] if cid in by_id else "not run", "linked": cid in by_id}

    views = {}
    for claim in claims:
        uses = [{"id": u, "verdict": (claim.get("uses_status") or {}).get(u, by_id.get(u, {}).get("verdict", "not run")),
                 "linked": u in by_id} for u in deps[claim["id"]]["uses"]]
        parts = [{"id": p, "verdict": by_id[p]["verdict"] if p in by_id else "not run", "linked": p in by_id}
                 for p in claim.get("parts", [])]
        views[claim["id"]] = {
            "id": claim["id"],
            "paper": _paper_of(claim),
            "label": claim.get("label", ""),
            "title": claim.get("title") or claim["id"],
            "statement": claim.get("statement", ""),
            "form": claim.get("form", "printed"),
            "reading": claim.get("reading", ""),
            "hypotheses": list(claim.get("hypotheses") or []),
            "verdict": claim["verdict"],
            "expected": claim.get("expected", claim["verdict"]),
            "as_expected": claim.get("as_expected", claim.get("expected", claim["verdict"]) == claim["verdict"]),
            "scope": claim.get("scope", ""),
            "scope_parts": _scope_parts(claim.get("scope", "")),
            "reason": claim.get("reason", ""),
            "methods": list(claim.get("methods") or sorted({e.get("method", "") for e in claim["evidence"]})),
            "uses": uses,
            "parts": parts,
            "rests_on_unverified": list(claim.get("rests_on_unverified") or []),
            "checks": [_check_view(e, environment) for e in claim["evidence"]],
            "used_by": [ref(u) for u in deps[claim["id"]]["used_by"]],
            "impact": [dict(ref(i["id"]), via=i["via"]) for i in deps[claim["id"]]["impact"]],
            "rests_on_refuted": [dict(ref(r["id"]), via=r["via"]) for r in deps[claim["id"]]["rests_on_refuted"]],
            "source": describe_source(claim.get("source")),
            "source_quote": _short(claim["source"].get("quote")) if isinstance(claim.get("source"), dict) else "",
            "severity": _severity(claim) if claim["verdict"] == "REFUTED" else None,
            "severity_reason": _short(claim.get("severity_reason")) if claim["verdict"] == "REFUTED" else "",
            "refuted": claim["verdict"] == "REFUTED",
            "seconds": (document.get("timing") or {}).get("claims", {}).get(claim["id"]),
            "mutants": None,                 # "k/n killed", set by _mutation_view when the run had mutants
        }

    counts = []
    for paper in papers:
        row = {v: 0 for v in VERDICTS}
        for claim in claims:
            if _paper_of(claim) == paper:
                row[claim["verdict"]] += 1
        counts.append({"paper": paper, "counts": row, "total": sum(row.values())})
    totals = {v: sum(r["counts"][v] for r in counts) for v in VERDICTS}

    findings = []
    for claim in claims:
        if claim["verdict"] != "REFUTED":
            continue
        corrected = _corrected_for(claim["id"], by_id)
        refuting = [e.get("name", "") for e in claim["evidence"] if e.get("outcome") == "refuted"]
        refuted_parts = [p for p in claim.get("parts", []) if by_id.get(p, {}).get("verdict") == "REFUTED"]
        findings.append({
            "claim": views[claim["id"]],
            "counterexample": claim.get("counterexample"),
            "refuting_checks": refuting,
            "refuted_parts": refuted_parts,
            "corrected": views[corrected["claim"]["id"]] if corrected else None,
            "corrected_of_parent": bool(corrected and corrected["of_parent"]),
        })

    tables = [t for t in (_table_view(by_id[cid], key, caption) for cid, key, caption in EXAMPLE_TABLES
                          if cid in by_id) if t]

    stamp = [
        ("generated", document.get("generated", "unknown")),
        ("seed", document.get("seed", "unknown")),
        ("quick", "yes" if document.get("quick") else "no"),
        ("git revision", environment.get("git_revision", "unknown")),
        ("git remote", remote_of(environment) or "none recorded"),
        ("dqverify", environment.get("dqverify", "unknown")),
        ("python", environment.get("python", "unknown")),
        ("platform", environment.get("platform", "unknown")),
    ]
    stamp += [(name, version) for name, version in sorted((environment.get("packages") or {}).items())]
    options = document.get("options") or {}
    if any(options.values()):
        stamp.append(("selection", ", ".join(f"{k}={v}" for k, v in sorted(options.items()) if v)))
    total_seconds = (document.get("timing") or {}).get("total_seconds")
    if total_seconds is not None:
        stamp.append(("check time", f"{total_seconds:.1f} s"))

    unexpected = [c["id"] for c in claims if not views[c["id"]]["as_expected"]]
    revision, dirty = revision_of(environment)
    graphs = {p: paper_graph(p, claims, deps) for p in papers}
    badges = {p: badge_counts([views[c["id"]] for c in claims if _paper_of(c) == p]) for p in papers}
    mutation = _mutation_view(document.get("mutation"), views)
    return {
        "schema": document["schema"],
        "verdicts": VERDICTS,
        "verdict_meaning": VERDICT_MEANING,
        "papers": [{"key": p, "title": _paper_title(document, p), "short": PAPER_SHORT.get(p, p),
                    "claims": [views[c["id"]] for c in claims if _paper_of(c) == p],
                    "graph": graphs[p], "badge": badges[p]} for p in papers],
        "counts": counts,
        "totals": totals,
        "severity": _severity_rows(papers, claims),
        "sources": {"revision": revision, "dirty": dirty, "remote": remote_of(environment)},
        "n_claims": len(claims),
        "findings": findings,
        "tables": tables,
        "stamp": [{"key": k, "value": str(v)} for k, v in stamp],
        "generated": document.get("generated", "unknown"),
        "seed": document.get("seed"),
        "quick": bool(document.get("quick")),
        "git_revision": environment.get("git_revision", "unknown"),
        "unexpected": unexpected,
        "claims": views,
        "mutation": mutation,
        "peers": None,                       # the "Peer implementations" section (reports/peers.py), when given
        **(extra or {}),
    }


def _mutation_view(mutation: Any, views: dict) -> dict | None:
    """The mutation score (``check --mutants``): per paper, per claim, and every survivor.

    Each claim view also gets ``mutants`` ("k/n killed") when the run declared mutants for it.
    """
    if not isinstance(mutation, dict) or not isinstance(mutation.get("per_paper"), dict):
        return None

    def percent(row: dict) -> str:
        score = row.get("score")
        return "-" if not isinstance(score, (int, float)) else f"{100 * score:.1f}%"

    papers = [{"paper": str(paper), "declared": row.get("declared", 0), "killed": row.get("killed", 0),
               "score": percent(row)} for paper, row in mutation["per_paper"].items() if isinstance(row, dict)]
    per_claim = []
    for claim_id, row in (mutation.get("per_claim") or {}).items():
        if not isinstance(row, dict):
            continue
        entry = {"claim": str(claim_id), "declared": row.get("declared", 0), "killed": row.get("killed", 0),
                 "score": percent(row), "survivors": [str(s) for s in row.get("survivors") or []],
                 "linked": claim_id in views}
        per_claim.append(entry)
        if claim_id in views:
            views[claim_id]["mutants"] = f"{entry['killed']}/{entry['declared']} killed"
    survivors = [{"id": str(s.get("id", "")), "verdict": str(s.get("verdict", "")), "reason": str(s.get("reason", "")),
                  "description": str(s.get("description", ""))}
                 for s in mutation.get("survivors") or [] if isinstance(s, dict)]
    return {"declared": mutation.get("declared", 0), "killed": mutation.get("killed", 0), "score": percent(mutation),
            "papers": papers, "claims": per_claim, "survivors": survivors}
