"""Issue #18: the report's "Peer implementations" section, from ``dqverify oracle peers --json``.

A hand-made ``dqverify.peers/1`` document renders in the HTML (parsed with the standard library's
HTML parser) and in the LaTeX/PDF; hostile strings in the peers file (it may come from anyone) are
escaped in both, and TeX in it never reads a file; a bad peers file is one line and exit 2 before
anything runs or is written; the JSON Schema in ``docs/peers.schema.json`` and the report's own
validation agree.  End to end (skipped only when the ``peers`` extra is missing): ``oracle peers
--json`` on a small exported corpus reproduces the quatica finding of the issue (its third-order and
long-run Newton-Schulz pseudoinverses give NaN on the rank-deficient vectors, its real-SVD path fails
the well-scaled cond-1e12 vector), its one-line reproducer reproduces it, and the report shows it.
The expected findings come from the corpus's certified references (exact or 50-digit), not from
any output of ours.
"""
from __future__ import annotations

import copy
import io
import json
import math
import shlex
import shutil
from contextlib import redirect_stderr, redirect_stdout
from html.parser import HTMLParser
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from dqverify.cli.main import main as cli_main
from dqverify.reports import PeersError, render_html, render_tex, validate_peers
from dqverify.schemas import PEERS_SCHEMA, RESULTS_SCHEMA

ROOT = Path(__file__).resolve().parent.parent
SCHEMA_DOC = ROOT / "docs" / "peers.schema.json"
SECRET = "SECRET-PEERS-0815"

RESULTS = {"schema": RESULTS_SCHEMA, "generated": "2026-01-01T00:00:00Z", "seed": 0,
           "claims": [{"id": "axyb:fake", "verdict": "PROVED", "expected": "PROVED", "statement": "$A = A$",
                       "scope": "[exact] by hand", "evidence": [], "title": "a fake claim"}]}


def _row(**changes) -> dict:
    row = {"family": "qrank-pinv", "peer": "quatica-real-svd", "distribution": "quatica", "version": "1.0.1",
           "call": "utils.compute_real_svd_pinv on real_expand", "passed": 5, "graded": 6,
           "worst_error": 3.18e11, "worst_ratio": 40.8, "first_failure": "qrank-pinv-cond1e12-01",
           "failure": "pinv err 3.18e+11 > tol 7.8e+09", "convention": [], "convention_matched": [],
           "failed": ["qrank-pinv-cond1e12-01"],
           "reproducer": "dqverify oracle export corpus --families qrank-pinv --seed 0 && dqverify oracle peers "
                         "corpus --peers quatica-real-svd --vectors qrank-pinv-cond1e12-01"}
    row.update(changes)
    return row


PEERS = {
    "schema": PEERS_SCHEMA, "generator": "by hand", "corpus": {"seed": 0, "families": ["qrank-pinv", "dq-exp-log"],
                                                               "vectors": 36},
    "missing": ["peer opencv-tsai: opencv-python-headless is not installed (pip install 'dqverify[peers]'); skipped"],
    "rows": [
        _row(),
        _row(peer="quatica-newton-schulz-3", passed=3, worst_error=None, worst_ratio=None,
             first_failure="qrank-pinv-rankdef-01", failure="NaN or inf in the answer; pinv err inf > tol 1.39e-13",
             failed=["qrank-pinv-rankdef-01 (NaN)", "qrank-pinv-rankdef-02 (NaN)", "qrank-pinv-cond1e12-01 (NaN)"],
             reproducer="dqverify oracle peers DIR --peers quatica-newton-schulz-3 --vectors qrank-pinv-rankdef-01"),
        _row(family="dq-exp-log", peer="dqrobotics-exp-log", distribution="dqrobotics", version="26.4.0a7",
             call="dqrobotics.exp, dqrobotics.log", passed=6, graded=15, worst_error=2.2e-16, worst_ratio=0.0124,
             first_failure=None, failure=None, failed=[], reproducer=None,
             convention=[f"dq-exp-log-exp-{i:02d}" for i in range(9)], convention_matched=["decoupled"]),
    ],
}


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli_main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


def _write(path: Path, document) -> Path:
    path.write_text(document if isinstance(document, str) else json.dumps(document), encoding="utf-8")
    return path


class _Table(HTMLParser):
    """The cells (text) of each row of ``<table class="peers">``, and the section's headings and notes."""

    def __init__(self):
        super().__init__()
        self.rows: list[list[str]] = []
        self.headers: list[str] = []
        self.section_text = ""
        self._in_section = self._in_table = False
        self._depth = 0
        self._cell: list[str] | None = None
        self._header: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "section" and attrs.get("id") == "peers":
            self._in_section, self._depth = True, 0
        elif tag == "section" and self._in_section:
            self._depth += 1
        if not self._in_section:
            return
        if tag == "table" and "peers" in (attrs.get("class") or "").split():
            self._in_table = True
        elif self._in_table and tag == "tr" and "peer" in (attrs.get("class") or "").split():
            self.rows.append([])
        elif self._in_table and tag == "td":
            self._cell = []
        elif self._in_table and tag == "th":
            self._header = []

    def handle_endtag(self, tag):
        if tag == "section" and self._in_section:
            if self._depth == 0:
                self._in_section = False
            self._depth -= 1
        elif tag == "table":
            self._in_table = False
        elif tag == "td" and self._cell is not None:
            self.rows[-1].append(" ".join("".join(self._cell).split()))
            self._cell = None
        elif tag == "th" and self._header is not None:
            self.headers.append(" ".join("".join(self._header).split()))
            self._header = None

    def handle_data(self, data):
        if self._in_section:
            self.section_text += data
        if self._cell is not None:
            self._cell.append(data + " ")
        if self._header is not None:
            self._header.append(data + " ")


def _parse(html: str) -> _Table:
    table = _Table()
    table.feed(html)
    table.close()
    return table


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict:
    directory = tmp_path_factory.mktemp("report-peers")
    return {"dir": directory, "results": _write(directory / "results.json", RESULTS),
            "peers": _write(directory / "peers.json", PEERS)}


# --- a hand-made peers file renders ---------------------------------------------------------------

def test_the_html_section_has_every_column_and_row(files):
    out = files["dir"] / "html"
    code, stdout, err = run("report", "--results", files["results"], "--peers", files["peers"], "--output", out,
                            "--format", "html", "--bench", files["dir"] / "none.json")
    assert code == 0, err
    html = (out / "report.html").read_text(encoding="utf-8")
    assert '<a href="#peers">Peer implementations</a>' in html
    table = _parse(html)
    assert table.headers == ["family", "peer and version", "vectors passed", "worst error (× tolerance)",
                             "convention differences (not failures)", "first failing vector and reproducer"]
    assert [r[0] for r in table.rows] == ["qrank-pinv", "qrank-pinv", "dq-exp-log"]
    svd, ns3, explog = table.rows
    assert svd[1].startswith("quatica-real-svd quatica 1.0.1")
    assert svd[2].startswith("5 of 6") and "1 failed" in svd[2]
    assert svd[3].startswith("40.8") and "absolute 3.18e+11" in svd[3]
    assert svd[4] == "none"
    assert svd[5].startswith("qrank-pinv-cond1e12-01 : pinv err 3.18e+11 > tol 7.8e+09")
    assert "dqverify oracle peers corpus --peers quatica-real-svd --vectors qrank-pinv-cond1e12-01" in svd[5]
    assert ns3[3].startswith("not finite") and "3 failed" in ns3[2]
    assert "qrank-pinv-rankdef-02 (NaN)" in ns3[5]
    # a convention difference is labelled, and not counted as a failure
    assert explog[2] == "6 of 15" and explog[5] == "none"
    assert explog[4].startswith("convention difference 9: the answers equal the decoupled reference")
    assert "dq-exp-log-exp-07 and 1 more" in explog[4]
    assert "opencv-python-headless is not installed" in table.section_text
    assert "seed 0; families qrank-pinv, dq-exp-log; 36 vectors" in table.section_text
    # a failing row is marked as such, a passing one too
    assert html.count('<tr class="peer fail"') == 2 and html.count('<tr class="peer pass"') == 1


def test_the_latex_has_the_rows_and_the_pdf_shows_them(files):
    pypdf = pytest.importorskip("pypdf")
    if shutil.which("pdflatex") is None:
        pytest.fail("pdflatex is missing: run the setup (`make report` installs texlive-latex-base)")
    out = files["dir"] / "pdf"
    code, _, err = run("report", "--results", files["results"], "--peers", files["peers"], "--output", out,
                       "--format", "tex,pdf", "--bench", files["dir"] / "none.json")
    assert code == 0, err
    tex = (out / "report.tex").read_text(encoding="utf-8")
    assert r"\section{Peer implementations}\label{sec:peers}" in tex
    assert r"\texttt{quatica-\allowbreak{}real-\allowbreak{}svd}" in tex
    assert "5 of 6" in tex and "3 of 6" in tex and "6 of 15" in tex
    assert r"\textcolor{vREFUTED}{\textbf{40.8}}" in tex and r"\textcolor{vREFUTED}{\textbf{not finite}}" in tex
    assert r"\textbf{convention difference}: 9, the answers equal the decoupled reference" in tex
    text = " ".join(page.extract_text() for page in pypdf.PdfReader(out / "report.pdf").pages)
    assert "Peer implementations" in text and "convention difference" in text
    flat = "".join(text.split())
    assert "quatica-real-svd" in flat and "qrank-pinv-cond1e12-01" in flat and "dqrobotics-exp-log" in flat


def test_without_peers_there_is_no_section(files):
    html = render_html(RESULTS, figs=[])
    tex = render_tex(RESULTS, figs=[])
    assert 'id="peers"' not in html and "Peer implementations" not in html
    assert "Peer implementations" not in tex


def test_a_peers_file_with_no_rows_says_so(files):
    html = render_html(RESULTS, figs=[], peers={"schema": PEERS_SCHEMA, "rows": []})
    assert 'id="peers"' in html and "No peer was graded." in html
    assert "No peer was graded." in render_tex(RESULTS, figs=[], peers={"schema": PEERS_SCHEMA, "rows": []})


# --- hostile strings ------------------------------------------------------------------------------

HOSTILE_HTML = '<script>alert(1)</script></td></tr></table><img src=x onerror=alert(2)>"\'&amp;'


def _hostile(secret: Path) -> dict:
    document = copy.deepcopy(PEERS)
    tex = rf"\input{{{secret}}} $\csname input\endcsname{{{secret}}}$ ^^5cinput \write18{{touch /tmp/pwned}} % # & _ ~ {{ }} \\"
    document["rows"][0].update(family=HOSTILE_HTML, peer=tex, version="1.0\x00\x07\u03b5", call=HOSTILE_HTML + tex,
                               failure=tex, first_failure=HOSTILE_HTML, reproducer=f"rm -rf / ; {tex} {HOSTILE_HTML}",
                               failed=[tex, HOSTILE_HTML])
    document["rows"][2]["convention"] = [tex, HOSTILE_HTML]
    document["rows"][2]["convention_matched"] = [tex]
    document["missing"] = [HOSTILE_HTML, tex]
    document["corpus"]["families"] = [HOSTILE_HTML, tex]
    return document


def test_hostile_strings_are_escaped_in_html(files):
    html = render_html(RESULTS, figs=[], peers=_hostile(files["dir"] / "secret.tex"))
    section = html.split('<section class="block" id="peers">', 1)[1].split("</section>", 1)[0]
    assert "<script>" not in section and "<img" not in section and "onerror=alert(2)>" not in section
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in section
    table = _parse(html)
    assert len(table.rows) == 3 and all(len(r) == 6 for r in table.rows)     # the markup is not broken
    assert table.rows[0][0] == " ".join(HOSTILE_HTML.split())


def test_hostile_strings_are_escaped_in_tex_and_never_read_files(files, tmp_path):
    pypdf = pytest.importorskip("pypdf")
    if shutil.which("pdflatex") is None:
        pytest.fail("pdflatex is missing: run the setup (`make report` installs texlive-latex-base)")
    secret = tmp_path / "secret.tex"
    secret.write_text(SECRET + "\n")
    peers = _write(tmp_path / "hostile.json", _hostile(secret))
    out = tmp_path / "out"
    code, _, err = run("report", "--results", files["results"], "--peers", peers, "--output", out,
                       "--format", "tex,pdf", "--bench", tmp_path / "none.json")
    assert code == 0, err
    tex = (out / "report.tex").read_text(encoding="utf-8").replace(r"\textbackslash{}", "BACKSLASH")
    section = tex.split(r"\section{Peer implementations}", 1)[1].split(r"\section{Paper", 1)[0]
    for command in (r"\input", r"\csname", r"\write18", "^^5c"):
        assert command not in section
    assert r"\%" in section and r"\#" in section and r"\&" in section and "\x00" not in section
    text = "".join(page.extract_text() for page in pypdf.PdfReader(out / "report.pdf").pages)
    assert SECRET not in text and "secret.tex" in "".join(text.split())
    assert not Path("/tmp/pwned").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hostile.json", "out", "secret.tex"]


_piece = st.sampled_from([r"\input{/etc/hostname}", r"\write18{touch /tmp/pwned}", "^^5c", r"\catcode`\|=0",
                          "$", "{", "}", r"\\", "%", "#", "&", "_", "~", "^", "\u03b5", "<b>", "</td>", "\x00",
                          "\n", "-", "--"]) | st.text(max_size=4)


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow],
          phases=[Phase.explicit, Phase.reuse, Phase.generate])        # no shrinking: the example is printed as is
@given(pieces=st.lists(_piece, max_size=6),
       field=st.sampled_from(["family", "peer", "distribution", "version", "call", "failure", "first_failure",
                              "reproducer"]))
def test_fuzz_peer_fields_stay_text(pieces, field):
    document = copy.deepcopy(PEERS)
    document["rows"][0][field] = "".join(pieces)
    tex = render_tex(RESULTS, figs=[], peers=document)
    section = tex.split(r"\section{Peer implementations}", 1)[1].split(r"\section{Paper", 1)[0]
    cleaned = section.replace(r"\textbackslash{}", "BACKSLASH")
    assert r"\input{/etc" not in cleaned and r"\write18" not in cleaned and r"\catcode" not in cleaned
    assert "^^5c" not in cleaned and "\x00" not in cleaned
    assert section.count(r"\\") == 1 + len(document["rows"])                 # the header and one per row
    html = render_html(RESULTS, figs=[], peers=document)
    table = _parse(html)
    assert len(table.rows) == 3 and all(len(r) == 6 for r in table.rows)
    body = html.split('<table class="peers">', 1)[1].split("</table>", 1)[0]
    assert "<b>" not in body and "</td></tr><" not in body.replace("</td>\n      </tr>", "")


# --- bad peers files --------------------------------------------------------------------------------

def _bad(change):
    document = copy.deepcopy(PEERS)
    change(document)
    return document


BAD = [
    (None, "does not exist"),
    ("{not json", "is not JSON"),
    ("[1, 2]", "expected a JSON object"),
    ({"schema": RESULTS_SCHEMA, "rows": []}, "expected 'dqverify.peers/1'"),
    ({"schema": PEERS_SCHEMA}, "'rows' must be a list"),
    (_bad(lambda d: d["rows"].append("row")), "rows[3] is not an object"),
    (_bad(lambda d: d["rows"][0].pop("passed")), "has no 'passed'"),
    (_bad(lambda d: d["rows"][0].update(passed=7)), "passed 7 of only 6"),
    (_bad(lambda d: d["rows"][0].update(convention=["a", "b"])), "2 convention differences, more than the 6"),
    (_bad(lambda d: d["rows"][0].update(passed=True)), "'passed' must be a count"),
    (_bad(lambda d: d["rows"][0].update(graded=-1, passed=0)), "'graded' must be a count"),
    (_bad(lambda d: d["rows"][0].update(worst_ratio=-1)), "'worst_ratio' must be a finite number"),
    (_bad(lambda d: d["rows"][0].update(worst_error="big")), "'worst_error' must be a finite number"),
    (_bad(lambda d: d["rows"][0].update(peer=["x"])), "'peer' must be a string"),
    (_bad(lambda d: d["rows"][0].update(reproducer=3)), "'reproducer' must be a string or null"),
    (_bad(lambda d: d["rows"][0].update(failed=[1])), "'failed' must be a list of strings"),
    (_bad(lambda d: d.update(missing="none")), "'missing' must be a list of strings"),
    (_bad(lambda d: d["corpus"].update(seed="0")), "'seed' must be an integer"),
    (json.dumps(PEERS).replace('"worst_ratio": 40.8', '"worst_ratio": NaN'), "'worst_ratio' must be a finite number"),
    (json.dumps(PEERS).replace('"worst_ratio": 40.8', '"worst_ratio": Infinity'), "must be a finite number"),
    ('{"schema": "dqverify.peers/1", "schema": "x", "rows": []}', "duplicate key"),
]


@pytest.mark.parametrize("content, words", BAD, ids=[str(i) for i in range(len(BAD))])
def test_a_bad_peers_file_is_one_line_and_exit_2(content, words, files, tmp_path):
    path = tmp_path / "peers.json"
    if content is not None:
        _write(path, content)
    out = tmp_path / "out"
    code, stdout, err = run("report", "--results", files["results"], "--peers", path, "--output", out)
    assert "Traceback" not in err and code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dqverify: error: ") and words in lines[0], err
    assert not (out / "report.html").exists() and not (out / "report.pdf").exists()


def test_a_bad_peers_file_is_refused_before_the_checks_run(tmp_path):
    bad = _write(tmp_path / "peers.json", {"schema": PEERS_SCHEMA})
    out = tmp_path / "out"
    code, _, err = run("report", "--claim", "sdqo:eq4", "--quick", "--peers", bad, "--output", out)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "'rows' must be a list" in err
    assert "sdqo:eq4" not in err and not (out / "results.json").exists()      # no check ran


def test_the_report_never_overwrites_the_peers_file(files, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    peers = _write(out / "report.tex", PEERS)
    before = peers.read_bytes()
    code, _, err = run("report", "--results", files["results"], "--peers", peers, "--output", out, "--format", "tex")
    assert code == 2 and len(err.strip().splitlines()) == 1 and "refusing to overwrite" in err
    assert peers.read_bytes() == before


def test_the_json_schema_and_the_report_agree():
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads(SCHEMA_DOC.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    assert not list(validator.iter_errors(PEERS))
    validate_peers(PEERS)
    for content, words in BAD:
        if not isinstance(content, dict):
            continue
        with pytest.raises(PeersError):
            validate_peers(content)
        if "more than the" not in words and "of only" not in words:     # a JSON Schema cannot compare fields
            assert list(validator.iter_errors(content)), words


# --- end to end: oracle peers --json on an exported corpus ----------------------------------------

@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("peers-e2e") / "corpus"
    assert run("oracle", "export", directory, "--families", "qrank-pinv,dq-exp-log")[0] == 0
    return directory


def test_oracle_peers_json_reproduces_the_quatica_finding(corpus, files, tmp_path, monkeypatch):
    pytest.importorskip("quatica", reason="quatica (the peers extra: pip install 'dqverify[peers]') is not installed")
    jsonschema = pytest.importorskip("jsonschema")
    path = tmp_path / "peers.json"
    code, out, err = run("oracle", "peers", corpus, "--peers",
                         "quatica-rank,quatica-newton-schulz-long,quatica-newton-schulz-3,quatica-real-svd",
                         "--json", path)
    assert code == 0, err
    document = json.loads(path.read_text(encoding="utf-8"))         # strict JSON: no NaN or Infinity tokens
    assert document["schema"] == PEERS_SCHEMA
    assert not list(jsonschema.Draft202012Validator(json.loads(SCHEMA_DOC.read_text())).iter_errors(document))
    assert document["corpus"]["seed"] == 0 and document["corpus"]["families"] == ["qrank-pinv", "dq-exp-log"]
    rows = {r["peer"]: r for r in document["rows"]}
    assert set(rows) == {"quatica-rank", "quatica-newton-schulz-long", "quatica-newton-schulz-3", "quatica-real-svd"}
    assert all(r["family"] == "qrank-pinv" and r["graded"] == 6 and r["version"] for r in rows.values())
    assert rows["quatica-rank"]["passed"] == 6 and rows["quatica-rank"]["first_failure"] is None
    # the Newton-Schulz pseudoinverses diverge to NaN on the rank-deficient vectors
    for name in ("quatica-newton-schulz-long", "quatica-newton-schulz-3"):
        row = rows[name]
        assert {"qrank-pinv-rankdef-01 (NaN)", "qrank-pinv-rankdef-02 (NaN)"} <= set(row["failed"])
        assert row["worst_ratio"] is None and row["worst_error"] is None          # not finite
        assert row["first_failure"] == "qrank-pinv-rankdef-01" and row["failure"].startswith("NaN")
    assert rows["quatica-newton-schulz-long"]["passed"] == 4
    # the real-SVD path drops rank at an absolute 1e-12 on a well-scaled matrix of condition 1e12
    svd = rows["quatica-real-svd"]
    assert svd["passed"] == 5 and svd["failed"] == ["qrank-pinv-cond1e12-01"]
    assert svd["first_failure"] == "qrank-pinv-cond1e12-01" and math.isfinite(svd["worst_ratio"])
    assert svd["worst_ratio"] > 1 and svd["worst_error"] > 1e9
    # the one-line reproducer reproduces it, in a fresh directory
    monkeypatch.chdir(tmp_path)
    outputs = []
    for command in svd["reproducer"].split(" && "):
        argv = shlex.split(command)
        assert argv[0] == "dqverify"
        code, out, err = run(*argv[1:])
        assert code == 0, err
        outputs.append(out)
    assert "| quatica-real-svd (" in outputs[-1] and "0 of 1" in outputs[-1] and "`qrank-pinv-cond1e12-01`" in outputs[-1]
    # and the report shows it
    report = tmp_path / "report"
    code, _, err = run("report", "--results", files["results"], "--peers", path, "--output", report,
                       "--format", "html", "--bench", tmp_path / "none.json")
    assert code == 0, err
    table = _parse((report / "report.html").read_text(encoding="utf-8"))
    cells = {r[1].split()[0]: r for r in table.rows}
    assert cells["quatica-real-svd"][2].startswith("5 of 6")
    assert cells["quatica-newton-schulz-3"][3].startswith("not finite")


def test_oracle_peers_json_labels_convention_differences(corpus, tmp_path):
    pytest.importorskip("dqrobotics", reason="dqrobotics (the peers extra: pip install 'dqverify[peers]') is not installed")
    code, out, err = run("oracle", "peers", corpus, "--peers", "dqrobotics-exp-log", "--json", "-")
    assert code == 0, err
    document = json.loads(out)                       # '-': the JSON alone on standard output
    (row,) = document["rows"]
    assert row["passed"] + len(row["convention"]) == row["graded"] == 15 and len(row["convention"]) == 9
    assert row["convention_matched"] == ["decoupled"] and row["failed"] == [] and row["first_failure"] is None
    assert 0 <= row["worst_ratio"] <= 1


def test_oracle_peers_json_is_checked_before_grading(corpus, tmp_path):
    code, _, err = run("oracle", "peers", corpus, "--json", corpus / "peers.json")
    assert code == 2 and "refusing to overwrite an input" in err and not (corpus / "peers.json").exists()
    code, _, err = run("oracle", "peers", corpus, "--json", tmp_path / "a.md", "--output", tmp_path / "a.md")
    assert code == 2 and "same file" in err and not (tmp_path / "a.md").exists()
    code, _, err = run("oracle", "peers", corpus, "--json", tmp_path / "no" / "peers.json")
    assert code == 2 and len(err.strip().splitlines()) == 1 and "does not exist" in err
    code, _, err = run("oracle", "peers", corpus, "--json", tmp_path)
    assert code == 2 and "is a directory" in err
