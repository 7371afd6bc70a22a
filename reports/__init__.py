"""Verification reports rendered from the results JSON (``dqverify.results/1``): HTML, LaTeX, PDF.

One source, two renderings (issue #6): :func:`build_view` computes what a report shows from the
results document; Jinja2 templates in ``reports/templates/`` lay it out as one offline HTML file
and as LaTeX that ``pdflatex`` (Debian's ``texlive-latex-base``) compiles into a PDF with a table
of contents and hyperlinks.  ``dqverify report`` (``proofs/report_cli.py``) is the command.
"""
from .model import RESULTS_SCHEMA, VERDICTS, ResultsError, build_view, load_results, pretty_lines, validate_results
from .render import FORMATS, PdfError, compile_pdf, render_html, render_tex, write_report

__all__ = [
    "RESULTS_SCHEMA", "VERDICTS", "FORMATS", "ResultsError", "PdfError", "load_results", "validate_results",
    "build_view", "pretty_lines", "render_html", "render_tex", "compile_pdf", "write_report",
]
