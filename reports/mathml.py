r"""Statements as typeset mathematics: MathML for HTML, checked LaTeX for the PDF.

A claim's ``statement`` is LaTeX text with inline math between ``$...$``.  For HTML each math
segment becomes MathML (latex2mathml; no JavaScript, no fonts from anywhere) and each text segment
is HTML-escaped.  For LaTeX the math segments are kept as they are and the text segments have
the characters escaped that are illegal in text mode (``_ ^ & % #``), so the statement compiles.

>>> [kind for kind, _ in split_math(r"For $x\in\mathbb R$: $x^2 \ge 0$.")]
['text', 'math', 'text', 'math', 'text']
>>> print(tex_escape("S_D & 50% #1"))
S\_D \& 50\% \#1
>>> print(statement_tex(r"$\|X\|_{F^R}$ for S_D"))
$\|X\|_{F^R}$ for S\_D
"""
from __future__ import annotations

import re
from functools import lru_cache
from html import escape as _html_escape

from markupsafe import Markup

__all__ = ["split_math", "statement_html", "statement_tex", "tex_escape", "tex_is_safe", "math_html",
           "MathConversionError"]


class MathConversionError(ValueError):
    """A math segment that latex2mathml cannot convert."""


_MATH = re.compile(r"(?<!\\)\$(.+?)(?<!\\)\$", re.S)


def split_math(statement: str) -> list[tuple[str, str]]:
    """Split ``statement`` into ``('text', ...)`` and ``('math', ...)`` segments (inline ``$...$``)."""
    parts: list[tuple[str, str]] = []
    position = 0
    for match in _MATH.finditer(statement):
        if match.start() > position:
            parts.append(("text", statement[position:match.start()]))
        parts.append(("math", match.group(1)))
        position = match.end()
    if position < len(statement):
        parts.append(("text", statement[position:]))
    return parts


def _text_html(text: str) -> str:
    text = text.replace("\\$", "$").replace("``", "\u201c").replace("''", "\u201d").replace("`", "\u2018")
    text = text.replace("---", "\u2014").replace("--", "\u2013").replace("~", "\u00a0")
    return _html_escape(text, quote=False)


# MathML Core (Chromium) ignores mathvariant other than "normal": map letters to the Unicode
# mathematical alphanumeric symbols instead, so \mathbb{DQ} shows as double-struck letters.
_ALPHA_START = {"bold": 0x1D400, "italic": 0x1D434, "bold-italic": 0x1D468, "script": 0x1D49C,
                "bold-script": 0x1D4D0, "fraktur": 0x1D504, "double-struck": 0x1D538, "bold-fraktur": 0x1D56C,
                "sans-serif": 0x1D5A0, "bold-sans-serif": 0x1D5D4, "monospace": 0x1D670}
_DIGIT_START = {"bold": 0x1D7CE, "double-struck": 0x1D7D8, "sans-serif": 0x1D7E2, "bold-sans-serif": 0x1D7EC,
                "monospace": 0x1D7F6}
_HOLES = {  # letters that live in the Letterlike Symbols block
    ("italic", "h"): "\u210e", ("script", "B"): "\u212c", ("script", "E"): "\u2130", ("script", "F"): "\u2131",
    ("script", "H"): "\u210b", ("script", "I"): "\u2110", ("script", "L"): "\u2112", ("script", "M"): "\u2133",
    ("script", "R"): "\u211b", ("script", "e"): "\u212f", ("script", "g"): "\u210a", ("script", "o"): "\u2134",
    ("fraktur", "C"): "\u212d", ("fraktur", "H"): "\u210c", ("fraktur", "I"): "\u2111", ("fraktur", "R"): "\u211c",
    ("fraktur", "Z"): "\u2128", ("double-struck", "C"): "\u2102", ("double-struck", "H"): "\u210d",
    ("double-struck", "N"): "\u2115", ("double-struck", "P"): "\u2119", ("double-struck", "Q"): "\u211a",
    ("double-struck", "R"): "\u211d", ("double-struck", "Z"): "\u2124",
}


def _styled(variant: str, text: str) -> str | None:
    out = []
    for ch in text:
        if (variant, ch) in _HOLES:
            out.append(_HOLES[(variant, ch)])
        elif "A" <= ch <= "Z" and variant in _ALPHA_START:
            out.append(chr(_ALPHA_START[variant] + ord(ch) - ord("A")))
        elif "a" <= ch <= "z" and variant in _ALPHA_START:
            out.append(chr(_ALPHA_START[variant] + 26 + ord(ch) - ord("a")))
        elif "0" <= ch <= "9" and variant in _DIGIT_START:
            out.append(chr(_DIGIT_START[variant] + ord(ch) - ord("0")))
        else:
            return None
    return "".join(out)


_VARIANT = re.compile(r'<(mi|mn|mtext)([^>]*?) mathvariant="([a-z-]+)"([^>]*)>([A-Za-z0-9]+)</\1>')


def _unicode_variants(mathml: str) -> str:
    def replace(match: re.Match) -> str:
        tag, before, variant, after, text = match.groups()
        styled = None if variant == "normal" else _styled(variant, text)
        if styled is None:
            return match.group(0)
        # a single styled letter stays upright-as-given (MathML would italicize a lone <mi>)
        extra = ' mathvariant="normal"' if tag == "mi" and len(styled) == 1 else ""
        return f"<{tag}{before}{extra}{after}>{styled}</{tag}>"

    return _VARIANT.sub(replace, mathml)


@lru_cache(maxsize=4096)
def math_html(latex: str, display: str = "inline") -> str:
    """MathML for one LaTeX math segment.  Raises :class:`MathConversionError` on failure."""
    from latex2mathml.converter import convert

    try:
        return _unicode_variants(convert(latex, display=display))
    except Exception as error:  # latex2mathml raises a zoo of exception types
        raise MathConversionError(f"cannot convert {latex!r} to MathML: {error}") from error


def statement_html(statement: str, failures: list | None = None) -> Markup:
    """HTML for a statement: escaped text and MathML.  A segment that cannot be converted is shown
    as its LaTeX source in ``<code class="tex">`` and appended to ``failures``."""
    out = []
    for kind, chunk in split_math(statement or ""):
        if kind == "text":
            out.append(_text_html(chunk))
            continue
        try:
            out.append(math_html(chunk))
        except MathConversionError as error:
            if failures is not None:
                failures.append(str(error))
            out.append(f'<code class="tex">${_html_escape(chunk)}$</code>')
    return Markup("".join(out))


_TEX_SPECIAL = {
    "\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "_": r"\_", "^": r"\textasciicircum{}",
    "&": r"\&", "%": r"\%", "#": r"\#", "$": r"\$", "~": r"\textasciitilde{}",
    "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}",
}
# Characters outside ASCII that appear in readings and scopes; anything else becomes '?'.
_TEX_UNICODE = {
    "\u2212": "-", "\u2013": "--", "\u2014": "---", "\u2018": "`", "\u2019": "'", "\u201c": "``",
    "\u201d": "''", "\u2026": r"\dots{}", "\u00a0": "~", "\u00d7": r"$\times$", "\u2264": r"$\le$",
    "\u2265": r"$\ge$", "\u2260": r"$\ne$", "\u2248": r"$\approx$", "\u00b1": r"$\pm$",
    "\u03b5": r"$\varepsilon$", "\u03b7": r"$\eta$", "\u03c8": r"$\psi$", "\u03bb": r"$\lambda$",
    "\u2297": r"$\otimes$", "\u21d4": r"$\Leftrightarrow$", "\u2192": r"$\to$", "\u221a": r"$\surd$",
    "\u2208": r"$\in$", "\u2205": r"$\emptyset$", "\u2211": r"$\sum$", "\u2016": r"$\|$",
    "\u2713": "yes", "\u2717": "no", "\u00b2": r"$^2$", "\u2081": r"$_1$", "\u2082": r"$_2$",
    "\u207a": r"$^+$", "\u1d34": r"$^H$", "\u00e9": r"\'e", "\u00e8": r"\`e", "\u00fc": r'\"u',
    "\u00f6": r'\"o', "\u00e4": r'\"a',
}


def tex_escape(text: object) -> str:
    r"""Escape plain text for LaTeX text mode (every special character, control characters and
    non-ASCII).

    >>> tex_escape("50% of S_D\x00")
    '50\\% of S\\_D?'
    """
    out = []
    for ch in str(text):
        if ch in _TEX_SPECIAL:
            out.append(_TEX_SPECIAL[ch])
        elif ch in "\t\n":
            out.append(" ")
        elif ord(ch) < 32 or ord(ch) == 127:
            out.append("?")                    # pdflatex stops at a control character ("invalid character")
        elif ord(ch) < 128:
            out.append(ch)
        else:
            out.append(_TEX_UNICODE.get(ch, "?"))
    return "".join(out)


_TEXT_SEGMENT_ESCAPES = {"_": r"\_", "^": r"\textasciicircum{}", "&": r"\&", "%": r"\%", "#": r"\#",
                         "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}"}


def _text_tex(text: str) -> str:
    out = []
    for ch in text:
        if ch in _TEXT_SEGMENT_ESCAPES:
            out.append(_TEXT_SEGMENT_ESCAPES[ch])
        elif ord(ch) < 128:
            out.append(ch)
        else:
            out.append(_TEX_UNICODE.get(ch, "?"))
    return "".join(out)


def _balanced(latex: str) -> bool:
    depth = 0
    escaped = False
    for ch in latex:
        if escaped:
            escaped = False
        elif ch == "\\":
            escaped = True
        elif ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth < 0:
                return False
    return depth == 0


#: TeX that could read or write files, run programs, or change how TeX reads what follows (so that
#: the rest could do so): a statement holding any of it is shown as escaped source, never run.
#: Results files come from others (CI artifacts), so their statements are untrusted.
_UNSAFE_TEX = re.compile(
    r"\\(?:input|include|includeonly|InputIfFileExists|IfFileExists|openin|openout|read|readline|write|"
    r"immediate|closein|closeout|newread|newwrite|endinput|catcode|lccode|uccode|sfcode|mathcode|delcode|"
    r"csname|endcsname|string|scantokens|detokenize|unexpanded|expandafter|noexpand|def|edef|gdef|xdef|let|"
    r"futurelet|global|outer|long|newcommand|renewcommand|providecommand|newenvironment|renewenvironment|"
    r"DeclareRobustCommand|makeatletter|makeatother|usepackage|RequirePackage|documentclass|special|"
    r"pdf[A-Za-z]*|directlua|latelua|includegraphics|verbatiminput|lstinputlisting|loop|repeat|"
    r"every[A-Za-z]*|output|shipout|jobname|batchmode|nonstopmode|scrollmode|errorstopmode|"
    r"end\s*\{\s*document|begin\s*\{\s*filecontents)(?![A-Za-z])"
    r"|\^\^"                        # ^^5c is a backslash to TeX
    r"|filecontents"
)


def tex_is_safe(statement: str) -> bool:
    """Whether ``statement`` is free of the TeX of :data:`_UNSAFE_TEX`.

    >>> tex_is_safe(r"$\\|X\\|_{F^R}$"), tex_is_safe(r"$\\input{/etc/passwd}$"), tex_is_safe("$^^5cinput x$")
    (True, False, False)
    """
    return _UNSAFE_TEX.search(statement or "") is None


def statement_tex(statement: str) -> Markup:
    """The statement for LaTeX: math kept as it is, text mode made safe.  Math segments with
    unbalanced braces or an unmatched ``\\begin``/``\\end`` (OCR damage) are shown verbatim-escaped
    instead of breaking the document, and so is a whole statement with TeX that could touch files
    (:func:`tex_is_safe`: ``\\input``, ``\\write``, ``\\catcode``, ``\\csname``, ``^^``, ...).

    >>> print(statement_tex(r"$\\input{/etc/passwd}$"))
    \\texttt{\\$\\textbackslash{}input\\{/etc/passwd\\}\\$}
    """
    if not tex_is_safe(statement):
        return Markup(r"\texttt{" + tex_escape(statement) + "}")
    out = []
    for kind, chunk in split_math(statement or ""):
        if kind == "text":
            out.append(_text_tex(chunk))
        elif _balanced(chunk) and chunk.count("\\begin") == chunk.count("\\end") and "\n\n" not in chunk:
            out.append(f"${chunk}$")
        else:
            out.append(r"\texttt{" + tex_escape("$" + chunk + "$") + "}")
    text = "".join(out)
    if len(re.findall(r"(?<!\\)\$", text)) % 2:     # a stray unescaped dollar in a text segment
        text = tex_escape(statement)
    return Markup(text)
