"""``dqverify report``: the results JSON rendered as offline HTML (checked in headless Chromium)
and as LaTeX compiled by pdflatex (checked with pypdf).

The results come from a real quick run of a fast subset of claims (both example tables, refuted
claims with and without a corrected form, all three papers), plus synthesized records for every
verdict kind the run did not produce (always INCONCLUSIVE and VACUOUS), with hostile text in
their fields.  Chromium and pdflatex are required: when one is missing the test fails and says
to run the setup (the Makefile installs them); it does not skip.
"""
from __future__ import annotations

import argparse
import copy
import json
import shutil
from pathlib import Path

import pytest

from dqverify.errors import InputError
from dqverify.proofs.model import CheckContext, Verdict
from dqverify.proofs.registry import default_registry
from dqverify.cli.report import add_parser as add_report_parser, run as run_report
from dqverify.proofs.runner import results_document, run_claims
from dqverify.reports.render import _fragment

CHROMIUM = "/usr/bin/chromium"
SETUP_HINT = ("run the setup: `make report` (or `make test`) installs it; by hand: apt-get install -y "
              "--no-install-recommends chromium texlive-latex-base, and .venv/bin/pip install -e '.[report]'")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]

#: A fast subset (a few seconds, quick): both example tables, refuted claims with a corrected form
#: (dqsys:cor3.5, dqsys:thm3.2/proof-steps) and without one (axyb:thm3.5 here), an id with "<=>".
FAST_CLAIMS = [
    "axyb:def2.1", "axyb:lem2.9", "axyb:thm3.5", "axyb:thm3.6/(10)", "axyb:ex4.2", "axyb:ex4.4",
    "dqsys:rem2.1", "dqsys:cor3.5", "dqsys:cor3.5/corrected", "dqsys:thm3.2/(1)<=>(2)",
    "dqsys:thm3.2/proof-steps", "dqsys:thm3.2/proof-steps/corrected",
    "sdqo:eq4", "sdqo:prop3.1", "sdqo:prop3.1/corrected", "sdqo:thm4.1",
]
HOSTILE = r"50% of S_D & #1 {braces} ~tilde^ \backslash $dollar <b>not bold</b> \"quoted\""


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dqverify")
    add_report_parser(parser.add_subparsers(dest="command"))
    return parser


def _args(*argv: str) -> argparse.Namespace:
    return _parser().parse_args(["report", *argv])


def _synthesize(template: dict, claim_id: str, verdict: str) -> dict:
    record = copy.deepcopy(template)
    paper = claim_id.split(":")[0]
    outcome = {"INCONCLUSIVE": "inconclusive", "VACUOUS": "vacuous", "NOT_CHECKED": None}.get(verdict, "confirmed")
    record.update({
        "id": claim_id, "paper": paper, "label": claim_id.split(":")[1], "variant": "",
        "title": f"Synthesized {verdict} record: {HOSTILE}",
        "statement": r"For $A\in\mathbb{DQ}^{m\times n}$: $A\bowtie B$, $A\ltimes B\rtimes C$, $A^\dagger$, "
                     r"$\begin{bmatrix} a & b \\ c & d \end{bmatrix}$, and S_D with 50% & #1.",
        "reading": f"Reading with specials: {HOSTILE}",
        "verdict": verdict, "expected": verdict, "as_expected": True,
        "scope": f"[exact] 0 of 12 sampled instances met the hypotheses; {HOSTILE}",
        "reason": f"synthesized for the report tests ({verdict})",
        "uses": ["axyb:thm3.5"], "uses_status": {"axyb:thm3.5": "REFUTED"}, "rests_on_unverified": ["axyb:thm3.5"],
        "parts": [], "counterexample": None,
        "evidence": [] if outcome is None else [{
            "name": f"synthesized check {HOSTILE}", "method": "exact", "role": "decide", "description": "",
            "outcome": outcome, "scope": "12 seeded instances", "instances": 0 if verdict == "VACUOUS" else 3,
            "reason": "timed out" if verdict == "INCONCLUSIVE" else "no instance met the hypotheses",
            "evidence": {"counts": {"hypotheses met": 0, "sampled": 12}}, "counterexample": None,
        }],
    })
    return record


@pytest.fixture(scope="module")
def results_document_all_verdicts() -> dict:
    registry = default_registry()
    known = {c.id for c in registry.claims}
    wanted = {c.id for c in registry.closure([i for i in FAST_CLAIMS if i in known])}
    assert {"axyb:ex4.2", "axyb:ex4.4"} <= wanted and {c.split(":")[0] for c in wanted} == {"axyb", "dqsys", "sdqo"}
    claims = [c for c in registry.claims if c.id in wanted]
    run = run_claims(registry, claims, CheckContext(seed=0, quick=True))
    document = results_document(run, {"paper": None, "claim": FAST_CLAIMS})
    document = json.loads(json.dumps(document))                  # exactly what a results file holds
    template = document["claims"][0]
    present = {c["verdict"] for c in document["claims"]}
    synthetic = {"INCONCLUSIVE": "dqsys:synthetic/inconclusive", "VACUOUS": "sdqo:synthetic/vacuous",
                 "NOT_CHECKED": "sdqo:synthetic/not-checked", "PROVED": "axyb:synthetic/proved",
                 "CONFIRMED": "axyb:synthetic/confirmed", "REFUTED": "axyb:synthetic/refuted"}
    for verdict in [v.value for v in Verdict]:
        if verdict in ("INCONCLUSIVE", "VACUOUS") or verdict not in present:
            document["claims"].append(_synthesize(template, synthetic[verdict], verdict))
    return document


@pytest.fixture(scope="module")
def built(results_document_all_verdicts, tmp_path_factory) -> dict:
    """The three outputs, written by ``dqverify report --results``."""
    if shutil.which("pdflatex") is None:
        pytest.fail(f"pdflatex is missing: {SETUP_HINT}")
    work = tmp_path_factory.mktemp("report")
    results = work / "results.json"
    results.write_text(json.dumps(results_document_all_verdicts), encoding="utf-8")
    out = work / "build"
    code = run_report(_args("--results", str(results), "--out", str(out), "--format", "html,tex,pdf"))
    assert code == 0
    return {"dir": out, "document": results_document_all_verdicts, "html": out / "report.html",
            "tex": out / "report.tex", "pdf": out / "report.pdf"}


def test_every_verdict_kind_is_covered(results_document_all_verdicts):
    assert {c["verdict"] for c in results_document_all_verdicts["claims"]} == {v.value for v in Verdict}


def test_report_verdict_order_is_the_model_order():
    from dqverify.reports import VERDICTS

    assert VERDICTS == tuple(v.value for v in Verdict)


def test_outputs_written_atomically(built):
    names = sorted(p.relative_to(built["dir"]).as_posix() for p in built["dir"].rglob("*") if p.is_file())
    assert {"report.html", "report.tex", "report.pdf", "figures/verdicts.png", "figures/ex4-2-bound.png",
            "figures/deps-axyb.png", "badge-axyb.svg", "badge-dqsys.svg", "badge-sdqo.svg"} <= set(names)
    assert not [n for n in names if n.endswith(".tmp") or "/." in "/" + n], names
    tex = built["tex"].read_text(encoding="utf-8")
    for fig in ("figures/verdicts.png", "figures/ex4-2-bound.png"):
        assert "\\includegraphics[width=" in tex and fig in tex


def test_html_is_one_offline_file(built):
    import re

    html = built["html"].read_text(encoding="utf-8")
    # the one kind of URL allowed out of the file: a link (never loaded) to a check's source at the
    # run's revision, when the run knew its remote (a clone of a hosted repository)
    remote = built["document"]["environment"].get("git_remote")
    pinned = re.compile(r'<a class="source" href="%s/[^"]+"' % re.escape(remote)) if remote else None
    loaded = pinned.sub("<a", html) if pinned else html
    urls = re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)["']""", loaded, re.I)
    assert urls and all(u.startswith(("#", "data:")) for u in urls), [u for u in urls if not u.startswith(("#", "data:"))]
    assert "http://" not in loaded.replace("http://www.w3.org/1998/Math/MathML", "")
    assert "https://" not in loaded.replace(f"git remote</td><td class=\"mono\">{remote}<", "") \
        and "@import" not in html and "url(" not in html
    assert html.count("data:image/png;base64,") >= 3        # verdicts, ex4.2 and ex4.4
    body = html.split("<body>", 1)[1].split("<script>")[0]
    # statements are MathML; the OCR quotes that locate a statement in the paper's text stay verbatim
    assert "<math" in html and "\\mathbb" not in re.sub(r'<code class="quote">.*?</code>', "", body)
    # hostile text is escaped, not interpreted
    assert "<b>not bold</b>" not in html and "&lt;b&gt;not bold&lt;/b&gt;" in html


def test_html_content(built):
    html = built["html"].read_text(encoding="utf-8")
    document = built["document"]
    refuted = [c for c in document["claims"] if c["verdict"] == "REFUTED"]
    for claim in refuted:
        assert f'id="finding:{claim["id"]}"'.replace("<", "&lt;").replace(">", "&gt;") in html
    assert "Corrected form" in html and "dqsys:cor3.5/corrected" in html
    # the example tables, with the Example 4.4 mismatch marked
    assert 'id="example:axyb:ex4.2"' in html and 'id="example:axyb:ex4.4"' in html
    assert html.count('class="mismatch"') >= 1 and "X[1,1] st.i" in html
    for key in ("generated", "seed", "quick", "git revision", "sympy", "python-flint"):
        assert f"<td>{key}</td>" in html


def test_statements_convert_to_mathml(results_document_all_verdicts):
    from dqverify.reports import render_html

    render_html(results_document_all_verdicts)
    assert render_html.last_math_failures == []


def _launch(playwright, user_data_dir):
    return playwright.chromium.launch_persistent_context(
        user_data_dir, executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS,
        viewport={"width": 1280, "height": 900})


def test_html_in_headless_chromium(built, tmp_path):
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} is missing: {SETUP_HINT}")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail(f"the Python package playwright is missing: {SETUP_HINT}")
    from PIL import Image

    document = built["document"]
    ids = [c["id"] for c in document["claims"]]
    requests, problems = [], []
    with sync_playwright() as playwright:
        context = _launch(playwright, str(tmp_path / "profile"))
        try:
            page = context.new_page()
            page.on("request", lambda r: requests.append(r.url))
            page.on("console", lambda m: problems.append(f"console {m.type}: {m.text}") if m.type in ("error", "warning") else None)
            page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
            page.goto(built["html"].resolve().as_uri())
            page.wait_for_load_state("load")

            shot = tmp_path / "report.png"
            page.screenshot(path=str(shot))
            assert shot.stat().st_size > 20_000
            image = Image.open(shot).convert("RGB")
            assert image.size == (1280, 900)
            assert len(image.getcolors(maxcolors=1 << 20) or []) > 50     # not a blank page

            # one element per claim id, with exactly that id
            found = page.evaluate("ids => ids.map(id => { const el = document.getElementById(id);"
                                  " return el ? el.tagName + '|' + el.getAttribute('data-verdict') : null; })", ids)
            missing = [i for i, f in zip(ids, found) if f is None or not f.startswith("ARTICLE|")]
            assert not missing, missing

            # a link to #axyb:thm3.5 (and to the "<=>" id) works
            for target in ("axyb:thm3.5", "dqsys:thm3.2/(1)<=>(2)"):
                page.locator(f'nav#toc a[href="{_fragment(target)}"]').click()
                page.wait_for_function("id => decodeURIComponent(location.hash.slice(1)) === id", arg=target)
                box = page.evaluate("id => { const r = document.getElementById(id).getBoundingClientRect();"
                                    " return [r.top, window.innerHeight]; }", target)
                assert 0 <= box[0] < box[1], (target, box)

            # the verdict filter
            def visible(verdict):
                return page.evaluate("v => Array.from(document.querySelectorAll('article.claim'))"
                                     ".filter(a => a.getAttribute('data-verdict') === v && a.offsetParent !== null).length",
                                     verdict)

            total = {v: sum(1 for c in document["claims"] if c["verdict"] == v) for v in [x.value for x in Verdict]}
            assert all(visible(v) == n for v, n in total.items())
            page.click('button[data-filter="REFUTED"]')
            assert visible("REFUTED") == total["REFUTED"] and visible("PROVED") == 0 and visible("CONFIRMED") == 0
            assert page.get_attribute('button[data-filter="REFUTED"]', "aria-pressed") == "true"
            page.click('button[data-filter="VACUOUS"]')
            assert visible("VACUOUS") == total["VACUOUS"] == 1 and visible("REFUTED") == 0
            page.click('button[data-filter="ALL"]')
            assert all(visible(v) == n for v, n in total.items())
        finally:
            context.close()
    assert requests, "no request at all was seen"
    outside = [u for u in requests if not u.startswith(("file:", "data:"))]
    assert not outside, outside
    assert not problems, problems


def test_pdf_outline_and_text(built):
    from pypdf import PdfReader

    reader = PdfReader(str(built["pdf"]))
    assert len(reader.pages) > 3
    top = [item.title for item in reader.outline if not isinstance(item, list)]
    for paper in ("axyb", "dqsys", "sdqo"):
        entries = [t for t in top if f"Paper {paper}" in t]
        assert len(entries) == 1, (paper, top)
    # the printed table of contents lists every paper section too
    toc = reader.pages[0].extract_text()
    assert all(f"Paper {p}" in toc for p in ("axyb", "dqsys", "sdqo")), toc
    text = "\n".join(page.extract_text() for page in reader.pages)
    assert "axyb:thm3.5" in text and "REFUTED" in text and "dqsys:cor3.5" in text
    links = sum(1 for page in reader.pages for a in (page.get("/Annots") or [])
                if a.get_object().get("/Subtype") == "/Link")
    assert links > 20


def test_tex_escapes_text_and_keeps_statements(built):
    tex = built["tex"].read_text(encoding="utf-8")
    assert r"\usepackage{amsmath,amssymb}" in tex and r"\usepackage[" in tex and "hyperref" in tex
    assert r"\tableofcontents" in tex
    assert tex.count(r"\section{Paper ") == 3
    assert r"$A\bowtie B$" in tex and r"\begin{bmatrix}" in tex
    assert r"50\% of S\_D \& \#1 \{braces\}" in tex


def test_running_the_checks_first(tmp_path, capsys):
    out = tmp_path / "fresh"
    code = run_report(_args("--claim", "sdqo:eq4", "--claim", "dqsys:rem2.1", "--quick", "--out", str(out),
                            "--format", "html"))
    assert code == 0
    err = capsys.readouterr().err
    assert "sdqo:eq4" in err and "dqsys:rem2.1" in err and "[  1/2]" in err
    assert (out / "report.html").is_file() and not (out / "report.pdf").exists()
    saved = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert saved["schema"] == "dqverify.results/1" and len(saved["claims"]) == 2


@pytest.mark.parametrize("content, message", [
    (None, "does not exist"),
    ("{not json", "is not JSON"),
    ('{"schema": "dqverify.solution/1", "claims": []}', "schema is 'dqverify.solution/1'"),
    ('{"schema": "dqverify.results/1"}', "'claims' must be a list"),
    ('{"schema": "dqverify.results/1", "claims": [{"id": "a:b"}]}', "has no 'verdict'"),
    ('{"schema": "dqverify.results/1", "claims": [{"id": "a:b", "verdict": "MAYBE", "statement": "", '
     '"scope": "", "evidence": []}]}', "unknown verdict 'MAYBE'"),
    ('[1, 2]', "expected a JSON object"),
])
def test_bad_results_are_usage_errors(tmp_path, content, message):
    """An unusable results file is an InputError (the command line's one line and exit 2)."""
    path = tmp_path / "results.json"
    if content is not None:
        path.write_text(content, encoding="utf-8")
    with pytest.raises(InputError) as caught:
        run_report(_args("--results", str(path), "--out", str(tmp_path / "out")))
    assert message in str(caught.value) and "\n" not in str(caught.value)
    assert not (tmp_path / "out" / "report.html").exists()


def test_bad_format_is_rejected():
    with pytest.raises(SystemExit):
        _parser().parse_args(["report", "--format", "html,docx"])


def test_pretty_printing_truncates():
    from dqverify.reports import pretty_lines

    big = [[[str(i), "0", "0", "0", "0", "0", "0", "0"] for _ in range(6)] for i in range(7)]
    lines = pretty_lines({"M": big, "q": "123456789012345678901234567890/7", "seed": 14997976007047067449})
    by_key = {item["key"]: item["lines"] for item in lines}
    assert by_key["M"][0] == "7 x 6 dual quaternion matrix:" and "2 more" in by_key["M"][1]
    assert any("3 more rows" in line for line in by_key["M"])
    assert by_key["q"] == ["~1.76367e+28"] and by_key["seed"] == ["14997976007047067449"]


def test_source_links_and_dependencies_of_a_real_run(built):
    """Each check's ``module:function`` resolves to a file and line that define that function (read
    from the source files here, independently of the report); the refuted axyb:thm3.5 lists the
    synthesized claims that use it as its impact; each paper's graph is well-formed SVG."""
    import re
    import xml.etree.ElementTree as ET

    from dqverify.reports.provenance import check_source

    root = Path(__file__).resolve().parent.parent
    html = built["html"].read_text(encoding="utf-8")
    environment = built["document"]["environment"]
    resolved = 0
    for claim in built["document"]["claims"]:
        for check in claim["evidence"]:
            source = check_source(check, environment)
            if source is None or source["line"] is None:
                continue
            name = source["function"].rsplit(".", 1)[-1].rsplit(":", 1)[-1]
            line = (root / source["path"]).read_text(encoding="utf-8").splitlines()[source["line"] - 1]
            assert (f"def {name}(" in line) if name != "<lambda>" else ("lambda" in line), (source, line)
            assert source["text"].replace("&", "&amp;") in html
            resolved += 1
    assert resolved >= 10
    finding = html.split('id="finding:axyb:thm3.5"')[1].split('class="finding"')[0]
    users = [c["id"] for c in built["document"]["claims"] if "axyb:thm3.5" in (c.get("uses") or [])]
    assert users and all(f"<code>{u}</code>" in finding for u in users)
    svgs = re.findall(r'<svg class="deps".*?</svg>', html, re.S)
    assert len(svgs) == 3
    for svg in svgs:
        assert ET.fromstring(svg).find("title") is not None
