"""Status badges per paper, shields-style SVG (issue #16): ``<paper> | decided/total, N refuted``.

A claim is *decided* when its verdict is PROVED, CONFIRMED or REFUTED (INCONCLUSIVE, VACUOUS and
NOT_CHECKED are not).  The colour says what a repository README should say about it: green when
every claim is decided and every verdict is the recorded expectation, red when a verdict differs
from its expectation (the check run fails), yellow otherwise.  The bytes depend only on the counts
and the paper key: no date, no revision, no font lookup (text widths come from a fixed table of
Verdana 11 px advances, and ``textLength`` pins them in every renderer).

>>> svg = badge_svg("axyb", decided=33, total=33, refuted=8, unexpected=0)
>>> svg.startswith(b'<svg xmlns="http://www.w3.org/2000/svg"') and b"33/33, 8 refuted" in svg
True
"""
from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr

__all__ = ["DECIDED", "badge_svg", "badge_counts", "badge_name", "COLORS"]

DECIDED = ("PROVED", "CONFIRMED", "REFUTED")
COLORS = {"passing": "#4c1", "partial": "#dfb317", "failing": "#e05d44"}

# Verdana 11 px advance widths (the metric shields.io lays its badges out with), ASCII only
_WIDTHS = {
    **dict.fromkeys("0123456789", 7.0), " ": 3.9, "/": 4.9, ",": 3.6, ".": 3.6, ":": 4.5, "-": 4.9, "_": 7.0,
    "(": 4.5, ")": 4.5, "|": 4.9,
    "a": 6.7, "b": 6.9, "c": 5.8, "d": 6.9, "e": 6.6, "f": 3.9, "g": 6.9, "h": 7.0, "i": 3.0, "j": 3.8,
    "k": 6.5, "l": 3.0, "m": 10.7, "n": 7.0, "o": 6.7, "p": 6.9, "q": 6.9, "r": 4.7, "s": 5.7, "t": 4.3,
    "u": 7.0, "v": 6.5, "w": 9.0, "x": 6.5, "y": 6.5, "z": 5.8,
    "A": 7.5, "B": 7.5, "C": 7.7, "D": 8.5, "E": 6.9, "F": 6.3, "G": 8.5, "H": 8.3, "I": 4.6, "J": 5.0,
    "K": 7.6, "L": 6.1, "M": 9.3, "N": 8.2, "O": 8.7, "P": 6.6, "Q": 8.7, "R": 7.7, "S": 7.5, "T": 6.8,
    "U": 8.1, "V": 7.5, "W": 10.9, "X": 7.5, "Y": 6.8, "Z": 7.5,
}


def _width(text: str) -> int:
    """The text's width in px (rounded up), at least 1."""
    tenths = sum(int(round(_WIDTHS.get(ch, 7.0) * 10)) for ch in text)
    return max(1, -(-tenths // 10))


def badge_name(paper: str) -> str:
    """The badge's file name (the paper key is already restricted to letters, digits, ``-`` and ``_``)."""
    return f"badge-{paper}.svg"


def badge_counts(claims: list[dict]) -> dict:
    """``{"total", "decided", "refuted", "unexpected", "status"}`` for one paper's claims."""
    total = len(claims)
    decided = sum(1 for c in claims if c["verdict"] in DECIDED)
    refuted = sum(1 for c in claims if c["verdict"] == "REFUTED")
    unexpected = sum(1 for c in claims if not c.get("as_expected", True))
    status = "failing" if unexpected else ("passing" if decided == total else "partial")
    return {"total": total, "decided": decided, "refuted": refuted, "unexpected": unexpected, "status": status}


def badge_svg(paper: str, *, decided: int, total: int, refuted: int, unexpected: int = 0) -> bytes:
    """The badge as standalone SVG bytes (UTF-8, XML-escaped text, a final newline)."""
    status = "failing" if unexpected else ("passing" if decided == total else "partial")
    left = str(paper)
    right = f"{decided}/{total}, {refuted} refuted" + (f", {unexpected} unexpected" if unexpected else "")
    lw, rw = _width(left) + 10, _width(right) + 10
    width = lw + rw
    label = f"{left}: {right}"
    color = COLORS[status]

    def text(x_centre: float, content: str, length: int) -> str:
        x = int(round(x_centre * 10))
        body = escape(content)
        return (f'<text aria-hidden="true" x="{x}" y="150" fill="#010101" fill-opacity=".3" transform="scale(.1)" '
                f'textLength="{length * 10}">{body}</text>'
                f'<text x="{x}" y="140" transform="scale(.1)" fill="#fff" textLength="{length * 10}">{body}</text>')

    svg = (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="20" role="img" aria-label={quoteattr(label)}>'
        f"<title>{escape(label)}</title>"
        '<linearGradient id="s" x2="0" y2="100%"><stop offset="0" stop-color="#bbb" stop-opacity=".1"/>'
        '<stop offset="1" stop-opacity=".1"/></linearGradient>'
        f'<clipPath id="r"><rect width="{width}" height="20" rx="3" fill="#fff"/></clipPath>'
        f'<g clip-path="url(#r)"><rect width="{lw}" height="20" fill="#555"/>'
        f'<rect x="{lw}" width="{rw}" height="20" fill="{color}"/>'
        f'<rect width="{width}" height="20" fill="url(#s)"/></g>'
        '<g fill="#fff" text-anchor="middle" font-family="Verdana,Geneva,DejaVu Sans,sans-serif" '
        'text-rendering="geometricPrecision" font-size="110">'
        + text(lw / 2, left, lw - 10) + text(lw + rw / 2, right, rw - 10) +
        "</g></svg>\n")
    return svg.encode("utf-8")
