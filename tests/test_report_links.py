"""Issue #16, the report side: source links pinned to the revision, the paper's provenance, errata
by severity, dependencies (lists, transitive impact of a REFUTED claim, a graph per paper) and the
status badges.

Every test renders a hand-made results document (no check runs): its expected lists, counts and
links are written out by hand from the document below, never taken from the report's own output.
Its ids and texts are hostile (markup, quotes, TeX specials), as in a stranger's results file.
"""
from __future__ import annotations

import copy
import json
import re
import xml.etree.ElementTree as ET

import pytest

from dqverify.cli.main import main as cli_main
from dqverify.reports import build_view, render_html, render_report, render_tex
from dqverify.reports.badges import badge_svg
from dqverify.reports.provenance import check_source, pinned_url, remote_of

SHA = "0123456789abcdef0123456789abcdef01234567"
HOSTILE_ID = 'p:<b>bold</b>&"q\'/x'
ORIGIN = "dqverify.proofs.papers.axyb.theorems:_build_thm35.<locals>.build"


def _claim(cid, verdict, uses=(), **extra):
    record = {
        "id": cid, "paper": cid.split(":")[0], "title": f"title of {cid}", "statement": "$A X = B$ with 50% & #1",
        "verdict": verdict, "expected": verdict, "as_expected": True, "scope": "[exact] 3 instances",
        "uses": list(uses), "uses_status": {}, "rests_on_unverified": [], "parts": [],
        "evidence": [{"name": "the check", "method": "exact", "role": "decide", "outcome": verdict.lower(),
                      "scope": "3 instances", "instances": 3, "evidence": {}, "counterexample": None,
                      "origin": ORIGIN, "origin_line": 120}],
        "counterexample": {"x": 1} if verdict == "REFUTED" else None,
    }
    record.update(extra)
    return record


def _document(remote: str | None = "https://github.com/owner/dqverify", revision: str = SHA) -> dict:
    """Paper p: base (REFUTED, substantive) <- mid <- top <- the hostile id (a chain), pres and unc
    REFUTED (presentational, unclassified), lone (INCONCLUSIVE) is used by top; paper q: q:a uses p:base across papers,
    q:b uses a claim that is not in the run."""
    claims = [
        _claim("p:base", "REFUTED", severity="substantive", severity_reason="the theorem as printed is false",
               source={"page": 7, "equation": "(3.2)", "lines": [120, 131], "file": "paper.txt",
                       "quote": "is solvable iff"}),
        _claim("p:mid", "CONFIRMED", ["p:base"]),
        _claim("p:top", "PROVED", ["p:mid", "p:lone"]),
        _claim(HOSTILE_ID, "CONFIRMED", ["p:top"]),
        _claim("p:pres", "REFUTED", severity="presentational"),
        _claim("p:unc", "REFUTED"),
        _claim("p:lone", "INCONCLUSIVE"),
        _claim("q:a", "CONFIRMED", ["p:base"]),
        _claim("q:b", "PROVED", ["q:missing"]),
    ]
    environment = {"git_revision": revision, "python": "3", "platform": "x", "packages": {}}
    if remote is not None:
        environment["git_remote"] = remote
    return {"schema": "dqverify.results/1", "generated": "2025-01-01T00:00:00+00:00", "seed": 0, "quick": True,
            "environment": environment, "options": {}, "claims": claims,
            "summary": {"severity": {"p": {"substantive": 1, "presentational": 1, "unclassified": 1}}}}


def _svgs(html: str) -> list[str]:
    return re.findall(r'<svg class="deps".*?</svg>', html, re.S)


# --- source links ----------------------------------------------------------------------------------

def test_links_are_pinned_to_the_revision_with_a_remote():
    html = render_html(_document())
    href = f"https://github.com/owner/dqverify/blob/{SHA}/proofs/papers/axyb/theorems.py#L120"
    assert f'href="{href}"' in html
    assert f"proofs/papers/axyb/theorems.py:120 @ {SHA[:12]}" in html
    assert "dqverify.proofs.papers.axyb.theorems:_build_thm35.&lt;locals&gt;.build" in html
    # the only URLs leaving the file are these source links (navigation, never loaded)
    urls = re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)["']""", html)
    outside = {u for u in urls if not u.startswith(("#", "data:"))}
    assert outside == {href}
    assert not re.search(r"""src\s*=\s*["']https?:""", html)


def test_without_a_remote_the_path_and_revision_are_text():
    html = render_html(_document(remote=None))
    assert f"proofs/papers/axyb/theorems.py:120 @ {SHA[:12]}" in html
    assert "https://" not in html
    assert all(u.startswith(("#", "data:")) for u in re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)["']""", html))


def test_without_a_revision_there_is_no_pin_and_no_link():
    source = check_source({"origin": ORIGIN, "origin_line": 12}, {"git_revision": "unknown",
                                                                  "git_remote": "https://github.com/o/r"})
    assert source["href"] is None and source["text"] == "proofs/papers/axyb/theorems.py:12"
    dirty = check_source({"origin": ORIGIN}, {"git_revision": SHA + "-dirty", "git_remote": "https://github.com/o/r"})
    assert dirty["href"] == f"https://github.com/o/r/blob/{SHA}/proofs/papers/axyb/theorems.py" and dirty["dirty"]
    assert "(local changes)" in dirty["text"]
    # a plugin's module has no path in this repository: the function alone, no link
    plugin = check_source({"origin": "dqverify_roth.paper:roth_cases"}, {"git_revision": SHA,
                                                                           "git_remote": "https://github.com/o/r"})
    assert plugin == {"function": "dqverify_roth.paper:roth_cases", "path": None, "line": None, "text": "",
                      "href": None, "dirty": False}
    # an origin recorded as a dict with a relative path is taken as it is
    given = check_source({"origin": {"function": "m.n:f", "path": "examples/plugin-paper/dqverify_roth/paper.py",
                                     "line": 3}}, {"git_revision": SHA})
    assert given["path"] == "examples/plugin-paper/dqverify_roth/paper.py" and given["line"] == 3


@pytest.mark.parametrize("remote", [
    'https://github.com/o/r" onmouseover="alert(1)', "javascript:alert(1)", "http://github.com/o/r",
    "https://github.com/o/../../evil", "https://user:token@github.com/o/r", "git@github.com:o/r.git", 42,
])
def test_a_hostile_remote_gives_no_link(remote):
    assert remote_of({"git_remote": remote}) is None
    document = _document(remote=remote)
    html = render_html(document)
    assert "alert(1)" not in html and 'onmouseover="' not in html
    assert all(u.startswith(("#", "data:")) for u in re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)["']""", html))


def test_forge_styles():
    assert pinned_url("https://gitlab.com/g/sub/r", SHA, "proofs/x.py", 7) == \
        f"https://gitlab.com/g/sub/r/-/blob/{SHA}/proofs/x.py#L7"
    assert pinned_url("https://bitbucket.org/o/r", SHA, "proofs/x.py", 7) == \
        f"https://bitbucket.org/o/r/src/{SHA}/proofs/x.py#lines-7"
    assert pinned_url("https://codeberg.org/o/r", SHA, "proofs/x.py", None) == \
        f"https://codeberg.org/o/r/src/commit/{SHA}/proofs/x.py"


@pytest.mark.parametrize("url, expected", [
    ("git@github.com:owner/repo.git", "https://github.com/owner/repo"),
    ("https://github.com/owner/repo.git", "https://github.com/owner/repo"),
    ("https://user:secret@gitlab.com/g/sub/repo", "https://gitlab.com/g/sub/repo"),
    ("ssh://git@gitlab.example.org:2222/g/repo.git", "https://gitlab.example.org/g/repo"),
    ("/srv/git/repo.git", None), ("file:///srv/repo", None), ("", None),
])
def test_the_runner_records_the_remote_as_https(url, expected, monkeypatch):
    from dqverify.proofs import runner

    class Done:
        returncode, stdout = (0 if url else 1), url + "\n"
    monkeypatch.setattr(runner.subprocess, "run", lambda *a, **k: Done())
    assert runner._git_remote() == expected


# --- provenance and severity --------------------------------------------------------------------

def test_paper_provenance_and_severity_are_shown():
    html = render_html(_document())
    assert "p. 7, eq. (3.2), lines 120-131" in html and "is solvable iff" in html
    assert "the theorem as printed is false" in html
    tex = render_tex(_document())
    assert "p. 7, eq. (3.2), lines 120-131" in tex


def test_severity_counts_in_the_summary():
    view = build_view(_document())
    rows = {r["paper"]: r for r in view["severity"]["rows"]}
    assert rows["p"] == {"paper": "p", "refuted": 3, "substantive": 1, "presentational": 1, "unclassified": 1}
    assert rows["q"] == {"paper": "q", "refuted": 0, "substantive": 0, "presentational": 0, "unclassified": 0}
    html = render_html(_document())
    row = re.search(r'<tr><td><a href="#paper-p">p</a></td>(.*?)</tr>', html.split('id="errata"')[1]).group(1)
    assert re.findall(r">(\d+)</td>", row) == ["3", "1", "1", "1"]
    tex = render_tex(_document())
    assert re.search(r"^p & 3 & 1 & 1 & 1 & \\texttt\{badge-p.svg\}", tex, re.M)


# --- dependencies --------------------------------------------------------------------------------

def test_dependency_lists_and_transitive_impact():
    claims = build_view(_document())["claims"]
    base = claims["p:base"]
    assert [u["id"] for u in base["used_by"]] == ["p:mid", "q:a"]
    assert [(i["id"], i["via"]) for i in base["impact"]] == [
        ("p:mid", []), ("q:a", []), ("p:top", ["p:mid"]), (HOSTILE_ID, ["p:mid", "p:top"])]
    assert [(r["id"], r["via"]) for r in claims[HOSTILE_ID]["rests_on_refuted"]] == [("p:base", ["p:top", "p:mid"])]
    assert claims["p:lone"]["rests_on_refuted"] == [] and [u["id"] for u in claims["p:lone"]["used_by"]] == ["p:top"]
    assert claims["p:pres"]["impact"] == []                          # refuted, but nothing rests on it
    assert [(u["id"], u["verdict"], u["linked"]) for u in claims["q:b"]["uses"]] == [("q:missing", "not run", False)]

    html = render_html(_document())
    finding = html.split('id="finding:p:base"')[1].split('class="finding"')[0]
    assert "4 claims rest on it" in finding and "through p:mid → p:top" in finding
    assert "&lt;b&gt;bold&lt;/b&gt;&amp;" in finding and "<b>bold</b>" not in html


def test_dependency_cycles_and_self_uses_terminate():
    document = _document()
    document["claims"][0]["uses"] = ["p:mid", "p:base", 7, None]          # a cycle, a self-use, junk
    claims = build_view(document)["claims"]
    assert [i["id"] for i in claims["p:base"]["impact"]] == ["p:mid", "q:a", "p:top", HOSTILE_ID]
    assert len(_svgs(render_html(document))) == 2


def test_the_graph_svg_is_well_formed_and_deterministic():
    html = render_html(_document())
    svgs = _svgs(html)
    assert len(svgs) == 2 and svgs == _svgs(render_html(_document()))     # one per paper, same bytes
    trees = [ET.fromstring(svg) for svg in svgs]
    p = trees[0]
    labels = [t.text for t in p.iter("text")]
    # paper p: the six claims with a dependency (pres and unc use nothing and nothing uses them), q:a uses p:base
    assert sorted(labels) == sorted(["base", "mid", "top", "<b>bold</b>&\"q'/x", "lone", "q:a"])
    links = [a.get("href") for a in p.iter("a")]
    assert "#p:base" in links and len(links) == 6
    assert len(p.findall("path")) == 5                                  # mid-base, top-mid, top-lone, hostile-top, q:a-base
    red = [e for e in p.findall("path") if e.get("stroke") == "#c62828"]
    assert len(red) == 4                                                # every edge out of base's closure
    q = trees[1]
    assert sorted(t.text for t in q.iter("text")) == ["a", "b", "missing", "p:base"]
    assert "url(" not in "".join(svgs) and "http" not in "".join(svgs)


def test_the_graph_is_a_figure_in_the_latex_report():
    files = render_report(_document(), formats=("tex",))
    assert {"figures/deps-p.png", "figures/deps-q.png", "badge-p.svg", "badge-q.svg"} <= set(files)
    assert files["figures/deps-p.png"].startswith(b"\x89PNG")
    assert files["figures/deps-p.png"] == render_report(_document(), formats=("tex",))["figures/deps-p.png"]
    tex = files["report.tex"].decode()
    assert "figures/deps-p.png" in tex and "figures/deps-q.png" in tex
    assert r"\href{https://github.com/owner/dqverify/blob/" + SHA + r"/proofs/papers/axyb/theorems.py\#L120}" in tex


# --- badges --------------------------------------------------------------------------------------

SVG = "{http://www.w3.org/2000/svg}"


def test_badge_bytes_are_deterministic_and_well_formed():
    first = render_report(_document(), formats=("html",))
    again = render_report(copy.deepcopy(_document(remote=None, revision="fedcba9")), formats=("html",))
    assert first["badge-p.svg"] == again["badge-p.svg"]              # neither revision nor date enters
    root = ET.fromstring(first["badge-p.svg"])
    assert root.tag == SVG + "svg" and root.get("height") == "20"
    assert root.find(SVG + "title").text == "p: 6/7, 3 refuted"          # p:lone is INCONCLUSIVE
    texts = [t.text for t in root.iter(SVG + "text")]
    assert texts == ["p", "p", "6/7, 3 refuted", "6/7, 3 refuted"]
    assert b'fill="#dfb317"' in first["badge-p.svg"]                     # partial: yellow
    q = ET.fromstring(first["badge-q.svg"])
    assert q.find(SVG + "title").text == "q: 2/2, 0 refuted" and b'fill="#4c1"' in first["badge-q.svg"]
    assert first["badge-p.svg"].endswith(b"</svg>\n") and b"\r" not in first["badge-p.svg"]


def test_badge_colours_and_escaping():
    assert b'fill="#4c1"' in badge_svg("k", decided=3, total=3, refuted=1)
    assert b'fill="#dfb317"' in badge_svg("k", decided=2, total=3, refuted=1)
    failing = badge_svg("k", decided=3, total=3, refuted=1, unexpected=1)
    assert b'fill="#e05d44"' in failing and b"1 unexpected" in failing
    hostile = badge_svg('<k&"', decided=1, total=1, refuted=0)
    assert ET.fromstring(hostile).find(SVG + "title").text == '<k&": 1/1, 0 refuted'


def test_report_writes_the_badges_with_the_other_files(tmp_path, capsys):
    results = tmp_path / "results.json"
    results.write_text(json.dumps(_document()), encoding="utf-8")
    out = tmp_path / "out"
    assert cli_main(["report", "--results", str(results), "--out", str(out), "--format", "html"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["badge-p.svg", "badge-q.svg", "report.html"]
    assert "wrote 2 badges" in capsys.readouterr().out
    # a results file that is one of the badges is refused, before anything is written
    clash = out / "badge-p.svg"
    clash.write_text(json.dumps(_document()), encoding="utf-8")
    before = clash.read_bytes()
    code = cli_main(["report", "--results", str(clash), "--out", str(out), "--format", "html"])
    err = capsys.readouterr().err
    assert code == 2 and "badge-p.svg" in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert clash.read_bytes() == before


# --- old results files ---------------------------------------------------------------------------

def test_old_results_without_the_new_fields_still_render():
    document = _document()
    del document["environment"]["git_remote"], document["summary"]
    for claim in document["claims"]:
        for key in ("severity", "severity_reason", "source", "uses", "uses_status", "rests_on_unverified", "parts"):
            claim.pop(key, None)
        for check in claim["evidence"]:
            check.pop("origin"), check.pop("origin_line")
    files = render_report(document, formats=("html", "tex"))
    html = files["report.html"].decode()
    assert "No claim of this paper uses another claim." in html and not _svgs(html)
    assert "theorems.py" not in html
    view = build_view(document)
    assert {r["paper"]: r["unclassified"] for r in view["severity"]["rows"]} == {"p": 3, "q": 0}
    assert sorted(n for n in files if n.startswith("badge-")) == ["badge-p.svg", "badge-q.svg"]
    assert not [n for n in files if n.startswith("figures/deps-")]


def test_the_pdf_compiles_with_links_graphs_and_hostile_ids():
    """pdflatex takes the source links (\\href with an escaped #), the graphs and the hostile ids."""
    import shutil

    from pypdf import PdfReader
    import io

    if shutil.which("pdflatex") is None:
        pytest.fail("pdflatex is missing: run the setup (`make test` installs texlive-latex-base)")
    document = _document()
    weird = "p:$\\frac{1}{2}$\x00^^5c\\input{/etc/hostname}%#~_{\u202e"     # TeX, a NUL, a bidi control
    document["claims"] += [_claim(weird, "REFUTED", ["p:base"]), _claim("p:z", "PROVED", [weird])]
    files = render_report(document, formats=("html", "pdf"))
    for svg in _svgs(files["report.html"].decode()):
        ET.fromstring(svg)                                              # still well-formed XML
    pdf = files["report.pdf"]
    reader = PdfReader(io.BytesIO(pdf))
    uris = {a.get_object()["/A"].get("/URI") for page in reader.pages for a in (page.get("/Annots") or [])
            if "/A" in a.get_object()} - {None}
    assert uris == {f"https://github.com/owner/dqverify/blob/{SHA}/proofs/papers/axyb/theorems.py#L120"}
    text = "\n".join(page.extract_text() for page in reader.pages)
    assert "Errata by severity" in text and "Impact:" in text and "Dependencies among the claims of paper p" in text


def test_a_graph_too_large_to_draw_is_left_out():
    from dqverify.reports.deps import MAX_GRAPH_NODES

    document = _document()
    chain = [_claim(f"p:c{i}", "PROVED", [f"p:c{i - 1}"] if i else []) for i in range(MAX_GRAPH_NODES + 1)]
    document["claims"] = chain
    files = render_report(document, formats=("html", "tex"))
    html = files["report.html"].decode()
    assert not _svgs(html) and f"has {MAX_GRAPH_NODES + 1} claims, too many to draw" in html
    assert "figures/deps-p.png" not in files and "too many to draw" in files["report.tex"].decode()
    assert build_view(document)["claims"]["p:c0"]["used_by"][0]["id"] == "p:c1"
