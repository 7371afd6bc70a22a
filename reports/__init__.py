"""Verification reports rendered from the results JSON (``dqverify.results/1``): HTML, LaTeX, PDF.

One source, two renderings (issue #6): :func:`build_view` computes what a report shows from the
results document; Jinja2 templates in ``reports/templates/`` lay it out as one offline HTML file
and as LaTeX that ``pdflatex`` (Debian's ``texlive-latex-base``) compiles into a PDF with a table
of contents and hyperlinks; :func:`render_badges` draws a status badge per paper.  Source links,
provenance and severity: :mod:`.provenance`; dependencies and their graphs: :mod:`.deps`; the
"Peer implementations" section from a ``dqverify.peers/1`` document: :mod:`.peers`.
``dqverify report`` (``cli/report.py``) reads the files and writes what these functions return:
the views are a pure function of the results JSON.
"""
from .model import RESULTS_SCHEMA, VERDICTS, ResultsError, build_view, pretty_lines, validate_results
from .peers import PEERS_SCHEMA, PeersError, peers_view, validate_peers
from .render import FORMATS, PdfError, compile_pdf, render_badges, render_html, render_tex, render_report

__all__ = [
    "RESULTS_SCHEMA", "VERDICTS", "FORMATS", "ResultsError", "PdfError", "validate_results",
    "build_view", "pretty_lines", "render_html", "render_tex", "compile_pdf", "render_report",
    "render_badges", "PEERS_SCHEMA", "PeersError", "validate_peers", "peers_view",
]
