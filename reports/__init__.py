"""Verification reports rendered from the results JSON (HTML, LaTeX/PDF: issue #6)."""
