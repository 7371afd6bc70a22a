"""Dependencies between claims, computed from ``uses`` in the results JSON (issue #16).

For each claim: the claims it uses, the claims that use it, and, for a REFUTED claim, its impact:
every claim that rests on it, directly or through others (the transitive closure of "is used by").
Per paper, a small graph laid out deterministically in layers (a claim stands to the right of
every claim it uses), drawn here as inline SVG for the HTML report (no script, no network, no
external reference) and by :func:`dqverify.reports.plots.dependency_png` for the PDF.

>>> claims = [{"id": "p:a", "verdict": "REFUTED"}, {"id": "p:b", "verdict": "PROVED", "uses": ["p:a"]},
...           {"id": "p:c", "verdict": "CONFIRMED", "uses": ["p:b"]}]
>>> deps = dependencies(claims)
>>> [(i["id"], i["via"]) for i in deps["p:a"]["impact"]]
[('p:b', []), ('p:c', ['p:b'])]
>>> [r["id"] for r in deps["p:c"]["rests_on_refuted"]]
['p:a']
"""
from __future__ import annotations

from collections import deque
from urllib.parse import quote
from xml.sax.saxutils import escape, quoteattr

__all__ = ["dependencies", "paper_graph", "graph_svg", "fragment", "MAX_GRAPH_NODES", "node_label"]

MAX_GRAPH_NODES = 80            # larger graphs are left out (the links per claim stay)
MAX_LABEL = 30                  # characters of a node label (the full id is in its tooltip)
CHAR_W, NODE_H, GAP_X, GAP_Y, PAD = 6.6, 22, 46, 10, 8
TEXT_ON = {"PROVED": "#ffffff", "REFUTED": "#ffffff", "VACUOUS": "#ffffff"}


def _uses(claim: dict) -> list[str]:
    uses = claim.get("uses")
    if not isinstance(uses, list):
        return []
    return list(dict.fromkeys(u for u in uses if isinstance(u, str) and u and u != claim["id"]))


def _closure(start: str, edges: dict[str, list[str]]) -> list[tuple[str, list[str]]]:
    """Every node reachable from ``start`` along ``edges``, breadth first (shortest paths, in the
    order of the edges), each with the nodes between ``start`` and it."""
    parent: dict[str, str | None] = {start: None}
    order, queue = [], deque([start])
    while queue:
        node = queue.popleft()
        for nxt in edges.get(node, ()):
            if nxt not in parent:
                parent[nxt] = node
                order.append(nxt)
                queue.append(nxt)
    out = []
    for node in order:
        via, step = [], parent[node]
        while step is not None and step != start:
            via.append(step)
            step = parent[step]
        out.append((node, via[::-1]))
    return out


def dependencies(claims: list[dict]) -> dict[str, dict]:
    """Per claim id: ``uses`` (ids, in the document's order), ``used_by``, ``impact`` (for a REFUTED
    claim: ``[{"id", "verdict", "via"}]``, every claim resting on it, ``via`` the claims in between)
    and ``rests_on_refuted`` (the REFUTED claims it rests on, directly or transitively)."""
    known = {c["id"]: c for c in claims}
    uses = {c["id"]: _uses(c) for c in claims}
    used_by: dict[str, list[str]] = {c["id"]: [] for c in claims}
    for claim in claims:
        for used in uses[claim["id"]]:
            if used in used_by:
                used_by[used].append(claim["id"])
    out = {}
    for claim in claims:
        cid = claim["id"]
        impact = []
        if claim["verdict"] == "REFUTED":
            impact = [{"id": d, "verdict": known[d]["verdict"], "via": via} for d, via in _closure(cid, used_by)]
        rests = [{"id": r, "via": via} for r, via in _closure(cid, {k: [u for u in v if u in known]
                                                                   for k, v in uses.items()})
                 if known[r]["verdict"] == "REFUTED"]
        out[cid] = {"uses": uses[cid], "used_by": used_by[cid], "impact": impact, "rests_on_refuted": rests}
    return out


def _printable(text: str) -> str:
    """Control characters (invalid in XML, missing from fonts) as ``?``."""
    return "".join(ch if ch.isprintable() else "?" for ch in text)


def node_label(claim_id: str, paper: str) -> str:
    """A node's label: the id without its own paper's prefix, shortened to ``MAX_LABEL`` characters."""
    label = claim_id[len(paper) + 1:] if claim_id.startswith(paper + ":") else claim_id
    label = _printable(label)
    return label if len(label) <= MAX_LABEL else label[:MAX_LABEL - 1] + "\u2026"


def paper_graph(paper: str, claims: list[dict], deps: dict[str, dict]) -> dict | None:
    """The layered layout of the dependency graph of one paper's claims (and of the claims of other
    papers, or not in the run, that they use): ``{"nodes", "edges", "width", "height"}``, ``None``
    when the paper's claims use nothing, and ``{"omitted": n}`` past :data:`MAX_GRAPH_NODES`.

    Deterministic: layers by longest path from the claims that use nothing (cycles are cut at the
    first edge that closes one), then two barycentre sweeps, ties broken by the document's order."""
    verdict = {c["id"]: c["verdict"] for c in claims}
    order = {c["id"]: i for i, c in enumerate(claims)}
    mine = [c["id"] for c in claims if (c.get("paper") or c["id"].split(":", 1)[0]) == paper]
    edges = [(u, cid) for cid in mine for u in deps[cid]["uses"]]           # (used, user)
    edges += [(cid, user) for cid in mine for user in deps[cid]["used_by"] if user not in mine]
    if not edges:
        return None
    nodes = list(dict.fromkeys([n for e in edges for n in e]))
    nodes.sort(key=lambda n: (order.get(n, len(order)), n))
    if len(nodes) > MAX_GRAPH_NODES:
        return {"omitted": len(nodes)}
    preds: dict[str, list[str]] = {n: [] for n in nodes}
    for used, user in edges:
        preds[user].append(used)
    layer: dict[str, int] = {}
    on_stack: set[str] = set()

    def depth(node: str) -> int:                     # iterative: no recursion limit on long chains
        stack = [(node, iter(preds[node]))]
        on_stack.add(node)
        best = {node: 0}
        while stack:
            current, children = stack[-1]
            child = next(children, None)
            if child is None:
                stack.pop()
                on_stack.discard(current)
                layer[current] = best[current]
                if stack:
                    parent = stack[-1][0]
                    best[parent] = max(best[parent], layer[current] + 1)
                continue
            if child in layer:
                best[current] = max(best[current], layer[child] + 1)
            elif child not in on_stack:              # an edge closing a cycle is ignored
                on_stack.add(child)
                best[child] = 0
                stack.append((child, iter(preds[child])))
        return layer[node]

    for n in nodes:
        if n not in layer:
            depth(n)
    columns: list[list[str]] = [[] for _ in range(max(layer.values()) + 1)]
    for n in nodes:
        columns[layer[n]].append(n)
    neighbours: dict[str, list[str]] = {n: [] for n in nodes}
    for used, user in edges:
        neighbours[used].append(user)
        neighbours[user].append(used)
    for sweep in range(2):
        sequence = range(1, len(columns)) if sweep == 0 else range(len(columns) - 2, -1, -1)
        for index in sequence:
            fixed = columns[index - 1] if sweep == 0 else columns[index + 1]
            where = {n: i for i, n in enumerate(fixed)}

            def centre(n, where=where):
                near = [where[m] for m in neighbours[n] if m in where]
                return sum(near) / len(near) if near else float("inf")
            columns[index].sort(key=lambda n: (centre(n), order.get(n, len(order)), n))

    placed, x = {}, PAD
    for column in columns:
        width = max(CHAR_W * len(node_label(n, paper)) + 14 for n in column)
        for row, n in enumerate(column):
            placed[n] = {"id": n, "label": node_label(n, paper), "verdict": verdict.get(n, "not run"),
                         "in_run": n in verdict, "own": n in mine, "x": round(x, 1),
                         "y": PAD + row * (NODE_H + GAP_Y), "w": round(width, 1), "h": NODE_H}
        x += width + GAP_X
    refuted = {n for n in nodes if verdict.get(n) == "REFUTED"}
    successors: dict[str, list[str]] = {n: [] for n in nodes}
    for used, user in edges:
        successors[used].append(user)
    tainted = {d for n in sorted(refuted) for d, _ in _closure(n, successors)}
    drawn = []
    for used, user in edges:
        drawn.append({"from": used, "to": user, "impact": used in refuted or used in tainted})
    height = PAD * 2 + max(len(c) for c in columns) * (NODE_H + GAP_Y) - GAP_Y
    return {"nodes": [placed[n] for n in nodes], "edges": drawn, "width": round(x - GAP_X + PAD, 1),
            "height": height, "layers": len(columns)}


def fragment(claim_id: str) -> str:
    """The URL fragment that targets the element whose id is ``claim_id``."""
    return "#" + quote(claim_id, safe=":/().,=-_~!*'+;@")


def graph_svg(graph: dict, paper: str) -> str:
    """The graph as an inline SVG element (HTML5: no namespace declaration, no ``url(...)``
    reference, arrowheads drawn as polygons).  Every text is XML-escaped; each node in the run
    links to its claim's anchor.  Deterministic: the same graph gives the same bytes."""
    from .plots import VERDICT_COLORS as fills       # one palette for the SVG, the PNG and the badges of the HTML
    nodes = {n["id"]: n for n in graph["nodes"]}
    width, height = graph["width"], graph["height"]
    out = [f'<svg class="deps" role="img" viewBox="0 0 {width:g} {height:g}" width="{width:g}" height="{height:g}" '
           f'aria-label={quoteattr(f"Dependencies among the claims of paper {paper}")}>',
           f"<title>{escape(f'Dependencies among the claims of paper {paper}')}</title>"]
    for edge in graph["edges"]:
        a, b = nodes[edge["from"]], nodes[edge["to"]]
        x1, y1 = a["x"] + a["w"], a["y"] + a["h"] / 2
        x2, y2 = b["x"] - 5, b["y"] + b["h"] / 2
        if x2 <= x1:                                  # same column (a cut cycle): a short hook
            x1, x2 = a["x"] + a["w"], b["x"] + b["w"] + 6
        mid = (x1 + x2) / 2
        color = "#c62828" if edge["impact"] else "#8c959f"
        out.append(f'<path d="M{x1:g},{y1:g} C{mid:g},{y1:g} {mid:g},{y2:g} {x2:g},{y2:g}" fill="none" '
                   f'stroke="{color}" stroke-width="{1.6 if edge["impact"] else 1.1}"/>')
        out.append(f'<polygon points="{x2:g},{y2 - 3.5:g} {x2 + 5:g},{y2:g} {x2:g},{y2 + 3.5:g}" fill="{color}"/>')
    for n in graph["nodes"]:
        fill = fills.get(n["verdict"], "#ffffff")
        ink = TEXT_ON.get(n["verdict"], "#111111") if n["in_run"] else "#5b6470"
        dash = "" if n["own"] and n["in_run"] else ' stroke-dasharray="3,2"'
        tip = f"{_printable(n['id'])}: {n['verdict']}" + ("" if n["own"] else " (outside this paper)")
        box = (f'<rect x="{n["x"]:g}" y="{n["y"]:g}" width="{n["w"]:g}" height="{n["h"]:g}" rx="4" '
               f'fill="{fill if n["in_run"] else "#ffffff"}" stroke="#57606a" stroke-width="0.8"{dash}/>'
               f'<text x="{n["x"] + n["w"] / 2:g}" y="{n["y"] + n["h"] / 2 + 4:g}" text-anchor="middle" '
               f'font-size="11" font-family="DejaVu Sans Mono, Menlo, Consolas, monospace" fill="{ink}">'
               f"{escape(n['label'])}</text>")
        if n["in_run"]:
            out.append(f'<a href={quoteattr(fragment(n["id"]))}><title>{escape(tip)}</title>{box}</a>')
        else:
            out.append(f"<g><title>{escape(tip)}</title>{box}</g>")
    out.append("</svg>")
    return "\n".join(out)
