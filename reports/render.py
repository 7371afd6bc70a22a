"""Render the results JSON into HTML and LaTeX through Jinja2 templates, and LaTeX into PDF.

One source, two renderings: :func:`reports.model.build_view` computes everything from the
results document; ``templates/report.html.j2`` and ``templates/report.tex.j2`` lay it out.

* HTML is one offline file: MathML statements, PNG figures as ``data:`` URIs, inline CSS and a
  few lines of inline JavaScript for the verdict filter; no URL outside the file.
* LaTeX uses only packages in Debian's ``texlive-latex-base``; text fields are escaped, statements
  are kept as they are (with text-mode specials escaped), figures are PNG files beside the .tex.
* PDF: ``pdflatex`` runs twice in a temporary directory (for the table of contents and the
  outline), then the PDF is moved into place.
"""
from __future__ import annotations

import base64
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from jinja2 import Environment, FileSystemLoader, StrictUndefined, select_autoescape
from markupsafe import Markup

from .badges import badge_name, badge_svg
from .deps import fragment, graph_svg
from .mathml import statement_html, statement_tex, tex_escape
from .model import build_view, pretty_lines
from .peers import peers_view
from .plots import VERDICT_COLORS, figures

__all__ = ["render_html", "render_tex", "compile_pdf", "render_report", "render_badges", "PdfError", "FORMATS",
           "FIGURE_DIR"]

TEMPLATES = Path(__file__).resolve().parent / "templates"
FORMATS = ("html", "tex", "pdf")
FIGURE_DIR = "figures"


class PdfError(RuntimeError):
    """pdflatex is missing or failed (one-line message)."""


# --- HTML ----------------------------------------------------------------------------------------

_fragment = fragment          # the URL fragment of a claim id (one definition, in .deps)


def _html_env() -> Environment:
    env = Environment(loader=FileSystemLoader(str(TEMPLATES)), autoescape=select_autoescape(["j2", "html"]),
                      undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.filters["fragment"] = _fragment
    env.filters["pretty"] = lambda value: pretty_lines(value, eps="\u03b5")
    env.filters["slug"] = lambda s: re.sub(r"[^A-Za-z0-9]+", "-", str(s)).strip("-").lower()
    env.filters["graph_svg"] = lambda paper: Markup(graph_svg(paper["graph"], paper["key"]))
    return env


def _view(document: dict, peers: dict | None) -> dict:
    """The view of the results, with the "Peer implementations" section when a peers document
    (``dqverify.peers/1``, :mod:`.peers`) is given."""
    return build_view(document, extra={"peers": peers_view(peers)} if peers is not None else None)


def render_html(document: dict, *, bench: dict | None = None, figs: list | None = None,
                peers: dict | None = None) -> str:
    """The HTML report (a single offline file); ``peers``: a ``dqverify.peers/1`` document to show."""
    failures: list[str] = []
    view = _view(document, peers)
    figs = figures(view, bench) if figs is None else figs
    env = _html_env()
    env.filters["statement"] = lambda s: statement_html(s, failures)
    images = [dict(f, uri="data:image/png;base64," + base64.b64encode(f["png"]).decode("ascii")) for f in figs]
    html = env.get_template("report.html.j2").render(
        view=view, figures=images, figure=lambda name: next((f for f in images if f["name"] == name), None),
        colors=VERDICT_COLORS)
    render_html.last_math_failures = failures
    return html


render_html.last_math_failures = []


# --- LaTeX ---------------------------------------------------------------------------------------

def _tex_finalize(value):
    if isinstance(value, Markup):
        return str(value)
    if value is None:
        return ""
    return tex_escape(value)


def _tex_target(claim_id: str) -> str:
    """A hyperref destination name for a claim id (letters, digits, and ``-`` only)."""
    slug = re.sub(r"[^A-Za-z0-9]+", "-", claim_id).strip("-")
    return "claim-" + slug + "-" + format(sum(map(ord, claim_id)) % 4096, "x")


def _tex_breakable(text: str) -> Markup:
    r"""Escaped text with break points after ``/``, ``,`` and ``;`` (for long ids and lines)."""
    escaped = tex_escape(text)
    return Markup(re.sub(r"(/|,|;|\\_)", r"\1\\allowbreak{}", escaped))


def _tex_breakable_all(text: str) -> Markup:
    r"""Escaped text with break points after ``-`` too (vector ids, shell lines in narrow columns)."""
    escaped = tex_escape(text)
    return Markup(re.sub(r"(/|,|;|-|\\_)", r"\1\\allowbreak{}", escaped))


def _wrap(lines: list[str], width: int = 92) -> list[str]:
    import textwrap

    out = []
    for line in lines:
        indent = len(line) - len(line.lstrip(" "))
        pieces = textwrap.wrap(line, width=width, subsequent_indent=" " * (indent + 4), break_long_words=True,
                               break_on_hyphens=False, drop_whitespace=True) or [""]
        out.extend(pieces)
    return out


def _tex_lines(lines: list[str]) -> Markup:
    """Monospace lines for LaTeX: escaped, leading spaces kept, one line each."""
    rendered = []
    for line in _wrap(lines):
        indent = len(line) - len(line.lstrip(" "))
        prefix = (r"\hspace*{%.1fem}" % (indent * 0.5)) if indent else ""
        rendered.append(prefix + tex_escape(line.lstrip(" ")))
    return Markup("\\par\n".join(r if r else r"\mbox{}" for r in rendered))


def _tex_env() -> Environment:
    env = Environment(
        loader=FileSystemLoader(str(TEMPLATES)), autoescape=False, undefined=StrictUndefined,
        block_start_string="((*", block_end_string="*))", variable_start_string="(((",
        variable_end_string=")))", comment_start_string="((#", comment_end_string="#))",
        trim_blocks=True, lstrip_blocks=True, finalize=_tex_finalize,
        line_statement_prefix=None, keep_trailing_newline=True,
    )
    env.filters["statement"] = statement_tex
    env.filters["target"] = _tex_target
    env.filters["breakable"] = _tex_breakable
    env.filters["breakall"] = _tex_breakable_all
    env.filters["texlines"] = _tex_lines
    env.filters["pretty"] = lambda value: pretty_lines(value, eps="eps")
    env.filters["raw"] = lambda s: Markup(s)
    env.filters["e"] = lambda s: Markup(tex_escape(s))
    env.filters["hrefurl"] = _tex_url
    return env


def _tex_url(url: str) -> Markup:
    r"""A URL for ``\href``: only the characters :func:`reports.provenance.pinned_url` produces,
    with ``%`` and ``#`` escaped for TeX; anything else becomes an empty target."""
    if not re.fullmatch(r"https://[A-Za-z0-9._~/%#:-]+", url):
        return Markup("")
    return Markup(url.replace("%", r"\%").replace("#", r"\#"))


def render_tex(document: dict, *, figure_dir: str = FIGURE_DIR, figs: list | None = None,
               bench: dict | None = None, peers: dict | None = None) -> str:
    """The LaTeX report.  Figures are referenced as ``<figure_dir>/<name>.png``; ``peers``: a
    ``dqverify.peers/1`` document to show."""
    view = _view(document, peers)
    figs = figures(view, bench) if figs is None else figs
    colors = {k: "%.3f,%.3f,%.3f" % tuple(int(v[i:i + 2], 16) / 255 for i in (1, 3, 5)) for k, v in VERDICT_COLORS.items()}
    files = [dict(f, path=f"{figure_dir}/{f['name']}.png") for f in figs]
    return _tex_env().get_template("report.tex.j2").render(
        view=view, figures=files, figure=lambda name: next((f for f in files if f["name"] == name), None),
        colors=colors)


# --- PDF and files -------------------------------------------------------------------------------

def _pdflatex() -> str:
    found = shutil.which("pdflatex")
    if not found:
        raise PdfError("pdflatex not found: run the setup (`make report` installs texlive-latex-base), "
                       "or ask for --format html,tex")
    return found


def compile_pdf(tex: str, figs: list[dict], *, figure_dir: str = FIGURE_DIR, timeout: float = 180) -> bytes:
    """Compile ``tex`` with pdflatex (twice: table of contents and outline) in a temporary
    directory that holds the figures; return the PDF bytes."""
    pdflatex = _pdflatex()
    with tempfile.TemporaryDirectory(prefix="dqverify-tex-") as work:
        work_path = Path(work)
        (work_path / figure_dir).mkdir()
        for fig in figs:
            (work_path / figure_dir / f"{fig['name']}.png").write_bytes(fig["png"])
        (work_path / "report.tex").write_text(tex, encoding="utf-8")
        command = [pdflatex, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", "report.tex"]
        # TeX never reads or writes a file outside the work directory, and never runs a program:
        # paranoid openin/openout (no absolute paths, no ..), no shell escape (results are input from others)
        env = dict(os.environ, TEXMFOUTPUT=str(work_path), openout_any="p", openin_any="p", shell_escape="f")
        for _ in range(2):
            try:
                run = subprocess.run(command, cwd=work, capture_output=True, text=True, timeout=timeout,
                                     env=env, stdin=subprocess.DEVNULL, errors="replace")
            except subprocess.TimeoutExpired:
                raise PdfError(f"pdflatex took longer than {timeout:.0f} s") from None
            if run.returncode != 0:
                log = (work_path / "report.log").read_text(encoding="utf-8", errors="replace") \
                    if (work_path / "report.log").exists() else run.stdout
                errors = [line for line in log.splitlines() if line.startswith("!")]
                context = ""
                match = re.search(r"^l\.(\d+) (.*)$", log, re.M)
                if match:
                    context = f" at line {match.group(1)} of report.tex: {match.group(2)[:80]}"
                raise PdfError(f"pdflatex failed: {errors[0] if errors else 'exit ' + str(run.returncode)}{context}")
        pdf = work_path / "report.pdf"
        if not pdf.exists():
            raise PdfError("pdflatex wrote no PDF")
        return pdf.read_bytes()


def render_report(document: dict, formats=FORMATS, *, bench: dict | None = None,
                  peers: dict | None = None) -> dict[str, bytes]:
    """The report files of ``document`` as ``{relative name: bytes}``: ``report.{html,tex,pdf}``
    (those in ``formats``), with the .tex its figures under ``figures/``, and always one status
    badge per paper, ``badge-<paper>.svg``.  ``peers`` (a ``dqverify.peers/1`` document) adds the
    "Peer implementations" section to both renderings.  Nothing is written
    here: the PDF is compiled in a private temporary directory, and the caller writes the files."""
    view = build_view(document)
    figs = figures(view, bench, dependencies="tex" in formats or "pdf" in formats)
    files: dict[str, bytes] = {}
    if "html" in formats:
        files["report.html"] = render_html(document, figs=figs, peers=peers).encode("utf-8")
    if "tex" in formats or "pdf" in formats:
        tex = render_tex(document, figs=figs, peers=peers)
        if "pdf" in formats:
            files["report.pdf"] = compile_pdf(tex, figs)
        if "tex" in formats:
            files["report.tex"] = tex.encode("utf-8")
            for fig in figs:
                files[f"{FIGURE_DIR}/{fig['name']}.png"] = fig["png"]
    files.update(render_badges(view))
    return files


def render_badges(view: dict) -> dict[str, bytes]:
    """One status badge per paper, ``{"badge-<paper>.svg": bytes}`` (:mod:`dqverify.reports.badges`)."""
    return {badge_name(paper["key"]): badge_svg(paper["key"], **{k: paper["badge"][k] for k in
                                                                 ("decided", "total", "refuted", "unexpected")})
            for paper in view["papers"]}
