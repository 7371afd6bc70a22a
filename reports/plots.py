"""The report's figures, drawn with matplotlib's Agg backend into PNG bytes.

Every figure is computed from the view model (that is, from the results JSON), never from
printed output.  ``figures(view)`` returns ``[{"name", "title", "caption", "png"}]``.
"""
from __future__ import annotations

import io

__all__ = ["figures", "VERDICT_COLORS", "verdict_counts_png", "example_bound_png", "handeye_png", "dependency_png"]

VERDICT_COLORS = {
    "PROVED": "#1b7a3d", "CONFIRMED": "#6fbf73", "REFUTED": "#c62828",
    "INCONCLUSIVE": "#e0a100", "VACUOUS": "#7e57c2", "NOT_CHECKED": "#b0b7bf",
}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 9, "axes.spines.top": False, "axes.spines.right": False,
                         "svg.hashsalt": "dqverify", "figure.dpi": 100})
    return plt


def _png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=150, bbox_inches="tight", metadata={"Software": None})
    import matplotlib.pyplot as plt

    plt.close(fig)
    return buffer.getvalue()


def verdict_counts_png(view: dict) -> bytes:
    """(a) Verdict counts per paper, stacked bars."""
    plt = _pyplot()
    rows = view["counts"]
    papers = [r["paper"] for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 2.2 + 0.25 * len(papers)))
    left = [0] * len(papers)
    for verdict in view["verdicts"]:
        values = [r["counts"][verdict] for r in rows]
        if not any(values):
            continue
        bars = ax.barh(papers, values, left=left, color=VERDICT_COLORS[verdict], label=verdict,
                       edgecolor="white", linewidth=0.8)
        for bar, value in zip(bars, values):
            if value:
                ax.text(bar.get_x() + bar.get_width() / 2, bar.get_y() + bar.get_height() / 2, str(value),
                        ha="center", va="center", fontsize=8,
                        color="white" if verdict in ("PROVED", "REFUTED", "VACUOUS") else "black")
        left = [a + b for a, b in zip(left, values)]
    ax.invert_yaxis()
    ax.set_xlabel("claims")
    ax.set_title("Verdicts per paper")
    ax.legend(ncol=3, fontsize=8, frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.32))
    return _png(fig)


def _as_float(text: str) -> float | None:
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def example_bound_png(table: dict) -> bytes:
    """(b) Per entry: |printed - ours| against the allowed bound (log scale); mismatches in red."""
    plt = _pyplot()
    rows = table["rows"]
    xs = list(range(len(rows)))
    diffs = [max(_as_float(r["difference"]) or 0.0, 1e-5) for r in rows]
    allowed = [_as_float(r["allowed"]) or float("nan") for r in rows]
    fig, ax = plt.subplots(figsize=(7.2, 3.0))
    colors = ["#1565c0" if r["match"] else "#c62828" for r in rows]
    mismatch = table["mismatches"]
    ax.bar(xs, diffs, color=colors, width=0.75)
    ax.step(xs, allowed, where="mid", color="#333333", linewidth=1.1)
    ax.axhline(0.005, color="#888888", linestyle=":", linewidth=1)
    ax.set_yscale("log")
    ax.set_xlim(-0.8, len(rows) - 0.2)
    # one tick per matrix block (entries come grouped by matrix and component)
    ticks = [i for i, r in enumerate(rows) if i == 0 or r["entry"].split("[")[0] != rows[i - 1]["entry"].split("[")[0]
             or r["entry"].split()[-1] != rows[i - 1]["entry"].split()[-1]]
    ax.set_xticks(ticks)
    ax.set_xticklabels([rows[i]["entry"].replace("[1,1] ", " ") for i in ticks], rotation=60, ha="right", fontsize=6.5)
    ax.set_ylabel("absolute difference")
    ax.set_title(f"{table['claim']}: {len(rows)} printed entries, "
                 f"{mismatch} outside the bound" if mismatch else f"{table['claim']}: all {len(rows)} printed entries within the bound")
    finite = [a for a in allowed if a == a] + diffs
    ax.set_ylim(bottom=5e-6, top=max(finite) * 3)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Patch(color="#1565c0", label="|printed - ours| within the bound"),
               Line2D([], [], color="#333333", linewidth=1.1, label="allowed bound"),
               Line2D([], [], color="#888888", linestyle=":", linewidth=1, label="output rounding 0.005")]
    if mismatch:
        handles.insert(1, Patch(color="#c62828", label="outside the bound"))
    ax.legend(handles=handles, fontsize=7, frameon=False, ncol=len(handles), loc="upper center",
              bbox_to_anchor=(0.5, -0.27))
    return _png(fig)


def handeye_png(bench: dict) -> bytes | None:
    """Optional: mean errors of the hand-eye solvers on the noisy synthetic data."""
    summary = bench.get("noisy_summary")
    if not isinstance(summary, list) or not summary:
        return None
    rows = [r for r in summary if isinstance(r, dict) and "method" in r and "mean_rot_err_deg" in r]
    if not rows:
        return None
    plt = _pyplot()
    labels = [f"{r.get('model', '')}: {r['method']}" for r in rows]
    colors = ["#c62828" if str(r["method"]).startswith("dqverify") else "#78909c" for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(7.2, 0.9 + 0.28 * len(rows)), sharey=True)
    for ax, key, title in ((axes[0], "mean_rot_err_deg", "mean rotation error (deg)"),
                           (axes[1], "mean_trans_err", "mean translation error")):
        ax.barh(labels, [float(r.get(key) or 0.0) for r in rows], color=colors)
        ax.set_title(title, fontsize=9)
        ax.invert_yaxis() if ax is axes[0] else None
        ax.tick_params(axis="y", labelsize=7.5)
    noise = bench.get("noise") or {}
    fig.suptitle(f"Hand-eye calibration on noisy synthetic data (noise {noise.get('rot_deg', '?')} deg, "
                 f"{noise.get('trans', '?')}); dqverify in red", fontsize=9)
    return _png(fig)


def dependency_png(graph: dict, paper: str) -> bytes:
    """(c) The dependency graph of one paper (the layout of :func:`dqverify.reports.deps.paper_graph`):
    a box per claim in its verdict's colour, an arrow from each claim to the claims that use it, red
    where a REFUTED claim's impact flows; claims outside the paper or the run are dashed.  Labels
    are drawn as plain text (no mathtext: ids come from results files)."""
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    from .deps import TEXT_ON

    plt = _pyplot()
    width, height = graph["width"], graph["height"]
    scale = 1 / 72                                    # layout px -> inches, 11 px labels as 7.5 pt
    fig = plt.figure(figsize=(max(width * scale, 2.0), max(height * scale, 0.6)))
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.axis("off")
    nodes = {n["id"]: n for n in graph["nodes"]}
    for edge in graph["edges"]:
        a, b = nodes[edge["from"]], nodes[edge["to"]]
        color = "#c62828" if edge["impact"] else "#8c959f"
        start, end = (a["x"] + a["w"], a["y"] + a["h"] / 2), (b["x"], b["y"] + b["h"] / 2)
        if end[0] <= start[0]:
            end = (b["x"] + b["w"], end[1])
        ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=7, color=color,
                                     linewidth=1.3 if edge["impact"] else 0.8, shrinkA=0, shrinkB=1,
                                     connectionstyle="arc3,rad=0"))
    for n in graph["nodes"]:
        fill = VERDICT_COLORS.get(n["verdict"], "#ffffff") if n["in_run"] else "#ffffff"
        ax.add_patch(FancyBboxPatch((n["x"], n["y"]), n["w"], n["h"], boxstyle="round,pad=0,rounding_size=3",
                                    facecolor=fill, edgecolor="#57606a", linewidth=0.6,
                                    linestyle="-" if n["own"] and n["in_run"] else "--"))
        ink = TEXT_ON.get(n["verdict"], "#111111") if n["in_run"] else "#5b6470"
        ax.text(n["x"] + n["w"] / 2, n["y"] + n["h"] / 2, n["label"], ha="center", va="center", fontsize=7.5,
                family="DejaVu Sans Mono", color=ink, parse_math=False)
    return _png(fig)


def figures(view: dict, bench: dict | None = None, *, dependencies: bool = True) -> list[dict]:
    """The report's figures as PNG bytes; ``bench`` is the parsed ``bench/handeye-results.json``, if any.
    ``dependencies``: also one dependency graph per paper that has one (the LaTeX report's; the HTML
    report draws them as inline SVG)."""
    out = [{"name": "verdicts", "title": "Verdict counts per paper",
            "caption": "Number of claims of each verdict, per paper.", "png": verdict_counts_png(view)}]
    for table in view["tables"]:
        slug = table["claim"].split(":")[-1].replace(".", "-")
        out.append({"name": f"{slug}-bound", "claim": table["claim"],
                    "title": f"{table['claim']}: |printed - ours| against the allowed bound",
                    "caption": "Per printed entry, the absolute difference between the printed value and the "
                               "exact solution (bars), and the allowed bound: the certified movement of the "
                               "exact solution under the input rounding plus 0.005 for the output rounding "
                               "(line). Red bars lie outside the bound.",
                    "png": example_bound_png(table)})
    for paper in view["papers"] if dependencies else ():
        graph = paper.get("graph")
        if graph and "nodes" in graph:
            out.append({"name": f"deps-{paper['key']}", "paper": paper["key"],
                        "title": f"Dependencies among the claims of paper {paper['key']}",
                        "caption": "An arrow from a claim to each claim that uses it; boxes in the colour of "
                                   "their verdict, red arrows where a refuted claim's impact flows, dashed boxes "
                                   "for claims of other papers or not in this run.",
                        "png": dependency_png(graph, paper["key"])})
    if isinstance(bench, dict):
        try:
            png = handeye_png(bench)
        except (ValueError, TypeError, KeyError):
            png = None
        if png:
            out.append({"name": "handeye", "title": "Hand-eye calibration benchmark",
                        "caption": f"From the hand-eye benchmark (schema {bench.get('schema', '?')}): mean "
                                   "rotation and translation errors against ground truth over the noisy "
                                   "synthetic seeds.", "png": png})
    return out
