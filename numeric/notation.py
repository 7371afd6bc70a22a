"""Read dual quaternion matrices from the papers' notation and from problem JSON.

Text notation (one or more assignments; ``#`` starts a comment)::

    A = [ 0.83 - 0.37i + 0.16j - 0.39k, -0.64 - 0.64i + 0j - 0.43k ;
          -0.76 - 0.25i + 0.58j - 0.14k, -0.27 - 0.96i - 0.03j + 0k ]
      + [ 0.34 + 0.35i + 0.70j + 0.52k, 0.41 - 0.29i - 0.76j - 0.41k ;
          -0.02 - 0.65i + 0.72j + 0.24k, 0.33 + 0.50i + 0.34j - 0.73k ] eps

Entries are separated by ``,`` and rows by ``;``; the dual block is optional and is
marked by ``eps`` (or ``ε``).  Numbers are read exactly as decimals or ratios.

Problem JSON (``"schema": "dqverify.problem/1"``): ``"problem"`` and ``"matrices"`` mapping
names to lists of rows whose entries are lists of 8 values (component order of
:mod:`dqverify.conventions`), each a JSON number or a string holding an exact decimal or
rational.  JSON numbers are read from their decimal text, exactly (``1e-400`` is not 0 and
``1.00000000000000000001`` is not 1), as are strings.

Limits, so that no number makes a solve silently wrong or unbounded: a number has at most
:data:`MAX_DIGITS` digits in its numerator and in its denominator (``1e4400`` is refused in every
tier); exponents have at most 4 digits; :func:`check_range` refuses numbers that a tier cannot
hold (float64: nonzero magnitudes outside about 1e-300 .. 1e300) before a solve in that tier.

Shapes are checked while parsing (``check_shapes``): the readers call it with the shape of every
matrix before any of its numbers is converted, and a JSON document's shapes are found first by a
cheap pre-scan (:func:`json_shapes`: each innermost list becomes one placeholder, a C-speed
substitution), so a caller refuses an over-limit problem before the document is built in memory.

>>> parse_quaternion("0.83 - 0.37i + 0.16j - 0.39k")
(Fraction(83, 100), Fraction(-37, 100), Fraction(4, 25), Fraction(-39, 100))
>>> parse_quaternion("-k + 2")
(Fraction(2, 1), Fraction(0, 1), Fraction(0, 1), Fraction(-1, 1))
"""
from __future__ import annotations

import json
import math
import re
from fractions import Fraction
from pathlib import Path
from typing import Any, Callable

import numpy as np

from dqverify.schemas import PROBLEM_SCHEMA

from .matrices import DQMatrix
from .tiers import EXACT, Tier

__all__ = ["NotationError", "parse_quaternion", "parse_text", "parse_problem_json", "parse_problem_bytes",
           "read_problem", "check_range", "json_shapes", "JSONNumber", "MAX_DIGITS", "PROBLEM_SCHEMA",
           "format_dq_text", "ShapeCheck"]

#: At most this many decimal digits in the numerator and in the denominator of any number.
MAX_DIGITS = 1000
_MAX_BITS = int(MAX_DIGITS * 3.3219280948873626) + 1
#: :func:`check_range` keeps this many binary orders of magnitude inside a bounded tier's range
#: (``Tier.magnitude_log2``), so that the products and sums of a solve stay finite: float64 takes
#: |log2 x| <= 1022 - 26 = 996 (2**996 is about 6.7e299).
RANGE_MARGIN_LOG2 = 26

#: ``check_shapes(shapes)``: called with ``{name: (rows, columns)}`` of the matrices known so far
#: (all of them after a JSON pre-scan, then one more after each matrix is split); raises
#: :class:`NotationError` for a problem over the caller's limits.
ShapeCheck = Callable[[dict], None]


class JSONNumber(str):
    """The decimal text of a JSON number, kept as written (``json.loads(parse_float=...)``)."""

    def __repr__(self) -> str:
        return str.__str__(self)


def _is_text(value: Any) -> bool:
    """A JSON string (not the text of a JSON number)."""
    return isinstance(value, str) and not isinstance(value, JSONNumber)


def _short(text: object, limit: int = 40) -> str:
    """``repr`` of ``text``, cut to ``limit`` characters (messages stay one short line)."""
    shown = repr(str(text) if isinstance(text, JSONNumber) else text)
    return shown if len(shown) <= limit else shown[:limit] + "...(" + str(len(str(text))) + " characters)"


def _bounded(value: Fraction, where: str, shown: object) -> Fraction:
    if max(abs(value.numerator), value.denominator).bit_length() > _MAX_BITS:
        raise NotationError(f"{where}: {_short(shown)} has more than {MAX_DIGITS} digits "
                            f"(or an exponent beyond about ±{MAX_DIGITS}); scale the problem")
    return value

# A coefficient is an integer ratio (3/7) or a decimal with an optional short exponent (0.83, 2e-3);
# a ratio after a decimal point or an exponent is refused, and exponents have at most 4 digits so that
# exact parsing stays fast.
_TERM = re.compile(r"\s*([+-])?\s*(\d+/\d+(?![.\deE])|(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d{1,4})?(?![\d/]))?"
                   r"\s*\*?\s*([ijk])?\s*")


class NotationError(ValueError):
    """Input that cannot be read; the message says where and what to do."""


def _fraction(number: str, context: str) -> Fraction:
    if len(number) > 2 * MAX_DIGITS + 8:
        raise NotationError(f"the number {_short(number)} has more than {MAX_DIGITS} digits; scale the problem")
    try:
        value = Fraction(number)
    except ZeroDivisionError:
        raise NotationError(f"zero denominator in {_short(context.strip())}") from None
    except ValueError:
        raise NotationError(f"cannot read the number {_short(number)} in {_short(context.strip())}") from None
    return _bounded(value, "number", number)


def parse_quaternion(text: str) -> tuple[Fraction, Fraction, Fraction, Fraction]:
    """Read ``a + bi + cj + dk`` (any order, terms may repeat, coefficients optional for units)."""
    source = text.strip()
    shown = _short(source)
    if not source:
        raise NotationError("empty quaternion entry")
    parts = [Fraction(0)] * 4
    position = 0
    seen = False
    while position < len(source):
        match = _TERM.match(source, position)
        if not match or match.end() == position or (match.group(2) is None and match.group(3) is None):
            raise NotationError(f"cannot read quaternion {shown} at {source[position:position + 12]!r}")
        sign, number, unit = match.groups()
        if seen and sign is None:
            raise NotationError(f"missing + or - between terms in {shown}")
        value = _fraction(number, text) if number is not None else Fraction(1)
        if sign == "-":
            value = -value
        parts["1ijk".index(unit or "1")] += value
        position = match.end()
        seen = True
    return tuple(parts)  # type: ignore[return-value]


_ASSIGN = re.compile(r"([A-Za-z][A-Za-z0-9_]*)\s*=")
_BLOCKS = re.compile(r"^\s*\[([^\[\]]*)\]\s*(?:\+\s*\[([^\[\]]*)\]\s*(?:eps|ε|epsilon|\\varepsilon)\s*)?$", re.S)


def _split_block(body: str, name: str) -> list[list[str]]:
    """The entries of a block as text, rows split at ``;`` and entries at ``,`` (nothing parsed yet)."""
    matrix = []
    for r, row in enumerate(body.split(";")):
        entries = row.split(",")
        if len(entries) == 1 and not entries[0].strip():
            raise NotationError(f"{name}: row {r + 1} is empty")
        matrix.append(entries)
    widths = {len(row) for row in matrix}
    if len(widths) != 1:
        raise NotationError(f"{name}: rows have different lengths {sorted(widths)}")
    return matrix


def _parse_split(matrix: list[list[str]], name: str) -> list[list[tuple[Fraction, ...]]]:
    out = []
    for r, row in enumerate(matrix):
        try:
            out.append([parse_quaternion(e) for e in row])
        except NotationError as error:
            raise NotationError(f"{name}, row {r + 1}: {error}") from None
    return out


def parse_text(text: str, tier: Tier = EXACT, check_shapes: ShapeCheck | None = None) -> dict[str, DQMatrix]:
    """Read every ``NAME = [..] + [..] eps`` assignment of a text in the papers' notation.

    Two passes: every matrix is split into entries first (``check_shapes``, :data:`ShapeCheck`, is
    called after each), and only then are the numbers read."""
    lines = [line.split("#", 1)[0] for line in text.splitlines()]
    cleaned = "\n".join(lines)
    matches = list(_ASSIGN.finditer(cleaned))
    if not matches:
        raise NotationError("no matrix found; write NAME = [ a + bi + cj + dk, ... ; ... ] + [ ... ] eps")
    result: dict[str, DQMatrix] = {}
    shapes: dict[str, tuple[int, int]] = {}
    prefix = cleaned[:matches[0].start()].strip()
    if prefix and not prefix.lower().startswith("problem"):
        raise NotationError(f"unexpected text before the first matrix: {prefix[:30]!r}")
    split: list[tuple[str, list, list | None]] = []
    for index, match in enumerate(matches):
        name = match.group(1)
        if name.lower() == "problem":
            continue
        end = matches[index + 1].start() if index + 1 < len(matches) else len(cleaned)
        body = cleaned[match.end():end]
        blocks = _BLOCKS.match(body)
        if not blocks:
            raise NotationError(f"{name}: expected [ ... ] optionally followed by + [ ... ] eps")
        standard = _split_block(blocks.group(1), name)
        dual = _split_block(blocks.group(2), name + " (dual part)") if blocks.group(2) is not None else None
        if dual is not None and (len(dual), len(dual[0])) != (len(standard), len(standard[0])):
            raise NotationError(f"{name}: standard part is {len(standard)}x{len(standard[0])} but dual part is "
                                f"{len(dual)}x{len(dual[0])}")
        if name in shapes:
            raise NotationError(f"{name} is given twice")
        shapes[name] = (len(standard), len(standard[0]))
        if check_shapes is not None:
            check_shapes(dict(shapes))
        split.append((name, standard, dual))
    for name, standard, dual in split:
        standard = _parse_split(standard, name)
        dual = _parse_split(dual, name + " (dual part)") if dual is not None else None
        entries = [[list(standard[i][j]) + (list(dual[i][j]) if dual else [0, 0, 0, 0])
                    for j in range(len(standard[0]))] for i in range(len(standard))]
        result[name] = DQMatrix.from_entries(entries, tier)
    return result


def _exact_value(value: Any, where: str) -> Fraction:
    if isinstance(value, Fraction):
        return _bounded(value, where, value)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise NotationError(f"{where}: {_short(value)} is not a number (use a JSON number or a string like "
                            f"\"-37/100\")")
    if isinstance(value, float) and not math.isfinite(value):
        raise NotationError(f"{where}: non-finite value {value!r}")
    if isinstance(value, int):
        if value.bit_length() > _MAX_BITS:
            raise NotationError(f"{where}: an integer with more than {MAX_DIGITS} digits; scale the problem")
        return Fraction(value)
    if isinstance(value, str):
        if len(value) > 2 * MAX_DIGITS + 8:
            raise NotationError(f"{where}: {_short(value)} has more than {MAX_DIGITS} digits; scale the problem")
        if re.search(r"[eE][+-]?\d{5,}", value):
            raise NotationError(f"{where}: the exponent of {_short(value)} is too large (at most 4 digits)")
    try:
        result = Fraction(value) if not isinstance(value, float) else Fraction(repr(value))
    except (ValueError, ZeroDivisionError):
        raise NotationError(f"{where}: {_short(value)} is not an exact decimal or rational") from None
    return _bounded(result, where, value)


def parse_problem_json(document: Any, tier: Tier = EXACT,
                       check_shapes: ShapeCheck | None = None) -> tuple[str | None, dict[str, DQMatrix]]:
    """Read a ``dqverify.problem/1`` document into named matrices.

    ``check_shapes`` (:data:`ShapeCheck`) is called with the shapes of the matrices before any
    number is converted."""
    if not isinstance(document, dict):
        raise NotationError("a problem file must be a JSON object")
    schema = document.get("schema")
    if schema is None:
        raise NotationError(f"the JSON object has no \"schema\" field; add \"schema\": \"{PROBLEM_SCHEMA}\"")
    if schema != PROBLEM_SCHEMA:
        raise NotationError(f"schema is {schema!r}; expected {PROBLEM_SCHEMA!r}")
    if "problem" in document and not _is_text(document["problem"]):
        raise NotationError(f"\"problem\" must be a string such as \"axyb\", not {document['problem']!r}")
    matrices = document.get("matrices")
    if not isinstance(matrices, dict) or not matrices:
        raise NotationError("\"matrices\" must be an object mapping names to matrices")
    result = {}
    shapes: dict[str, tuple[int, int]] = {}
    for name, rows in matrices.items():
        if not isinstance(rows, list) or not rows or not all(isinstance(r, list) for r in rows):
            raise NotationError(f"{name}: a matrix is a non-empty list of rows")
        shapes[name] = (len(rows), len(rows[0]))
        if check_shapes is not None:
            check_shapes(dict(shapes))
    for name, rows in matrices.items():
        width = len(rows[0])
        if width == 0:
            raise NotationError(f"{name}: rows are empty")
        entries = []
        for i, row in enumerate(rows):
            if len(row) != width:
                raise NotationError(f"{name}: row {i + 1} has {len(row)} entries, row 1 has {width}")
            out_row = []
            for j, entry in enumerate(row):
                if not isinstance(entry, list) or len(entry) != 8:
                    raise NotationError(f"{name}[{i + 1},{j + 1}]: an entry is a list of 8 components")
                out_row.append([_exact_value(v, f"{name}[{i + 1},{j + 1}]") for v in entry])
            entries.append(out_row)
        result[name] = DQMatrix.from_entries(entries, tier)
    problem = document.get("problem")
    return (problem if _is_text(problem) else None), result


def _no_duplicates(pairs: list) -> dict:
    out: dict = {}
    for key, value in pairs:
        if key in out:
            raise NotationError(f"the key {_short(key)} is given twice")
        out[key] = value
    return out


def load_json_exactly(text: str) -> Any:
    """``json.loads`` that keeps every number's decimal text (:class:`JSONNumber`) and refuses
    duplicate keys.  Raises ``json.JSONDecodeError``, ``RecursionError`` or :class:`NotationError`."""
    return json.loads(text, parse_float=JSONNumber, parse_int=JSONNumber, object_pairs_hook=_no_duplicates)


def read_problem(path: Path, tier: Tier = EXACT) -> tuple[str | None, dict[str, DQMatrix]]:
    """Read a problem file, JSON or text notation, chosen by content (the file is read once)."""
    try:
        with open(path, "rb") as handle:
            raw = handle.read()
    except OSError as error:
        raise NotationError(f"cannot read {path}: {error.strerror or error}") from None
    return parse_problem_bytes(raw, str(path), tier)


#: :func:`json_shapes`: an innermost list (an entry), and the bytes scanned at a time.
_INNERMOST = re.compile(rb"\[[^\[\]]*\]")
_SCAN_CHUNK = 1 << 20


def json_shapes(raw: bytes) -> dict[str, tuple[int, int]] | None:
    """The shapes ``{name: (rows, columns)}`` of a problem JSON's matrices, found without building
    its numbers: every innermost list (an entry) is replaced by ``0`` (one C-speed substitution)
    and the small skeleton that remains is parsed.  ``None`` when the skeleton is not a problem
    document of the usual layout (the full parse then reports what is wrong).

    >>> json_shapes(b'{"matrices": {"A": [[[1,0,0,0,0,0,0,0], [2,0,0,0,0,0,0,0]]]}}')
    {'A': (1, 2)}
    """
    pieces, start = [], 0
    while start < len(raw):                   # in chunks cut after a "]", which no entry straddles,
        end = raw.find(b"]", start + _SCAN_CHUNK) + 1 or len(raw)     # so the scan's memory stays small
        pieces.append(_INNERMOST.sub(b"0", raw[start:end]))
        start = end
    skeleton = b"".join(pieces)
    try:
        document = json.loads(skeleton)
    except (ValueError, RecursionError):
        return None
    matrices = document.get("matrices") if isinstance(document, dict) else None
    if not isinstance(matrices, dict):
        return None
    shapes = {}
    for name, rows in matrices.items():
        if not isinstance(rows, list) or not rows or not all(isinstance(r, list) for r in rows):
            return None
        shapes[name] = (len(rows), len(rows[0]))
    return shapes


def parse_problem_bytes(raw: bytes, name: str, tier: Tier = EXACT,
                        check_shapes: ShapeCheck | None = None) -> tuple[str | None, dict[str, DQMatrix]]:
    """Read a problem from the bytes of a file called ``name`` (for messages): JSON or text notation,
    chosen by content.  JSON numbers are read exactly, from their decimal text.

    ``check_shapes`` (:data:`ShapeCheck`) sees the shapes before the numbers are built: for JSON
    once from the pre-scan :func:`json_shapes` (before the document is parsed) and again for each
    matrix as it is read; for text after each matrix is split into entries."""
    path = name
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise NotationError(f"{path} is not UTF-8 text") from None
    if text.startswith("\ufeff"):
        text = text[1:]
    if text.lstrip()[:1] in ("{", "["):
        if check_shapes is not None:
            shapes = json_shapes(raw)
            if shapes:
                check_shapes(shapes)
        try:
            document = load_json_exactly(text)
        except json.JSONDecodeError as error:
            raise NotationError(f"{path}: malformed JSON at line {error.lineno}: {error.msg}") from None
        except RecursionError:
            raise NotationError(f"{path}: JSON nested too deeply") from None
        return parse_problem_json(document, tier, check_shapes)
    problem = None
    first = re.search(r"^\s*problem\s*[:=]\s*([A-Za-z0-9_-]+)", text, re.M)
    if first:
        problem = first.group(1)
        text = text[:first.start()] + text[first.end():]
    return problem, parse_text(text, tier, check_shapes)


def check_range(matrices: dict[str, DQMatrix], tier: Tier) -> None:
    """Refuse, before a solve in ``tier``, numbers that the tier cannot hold: a nonzero magnitude
    beyond ``tier.magnitude_log2 - RANGE_MARGIN_LOG2`` binary orders (float64: outside about
    1e-300 .. 1e300) would become 0 or inf (a silently wrong answer).  Tiers with unbounded
    exponents (``magnitude_log2`` None: exact, mp, ball) hold every number the reader accepts.
    ``matrices`` are exact (as read).

    >>> from .tiers import FLOAT64
    >>> M = DQMatrix.from_entries([[["1e-310", 0, 0, 0, 0, 0, 0, 0]]])
    >>> check_range({"A": M}, EXACT) is None
    True
    >>> check_range({"A": M}, FLOAT64)
    Traceback (most recent call last):
    ...
    dqverify.numeric.notation.NotationError: A[1,1] component 1: 1.0e-310 is outside the float64 range (nonzero magnitudes between about 1e-300 and 1e300); use --tier exact, ball or mp, or scale the problem
    """
    if tier.magnitude_log2 is None:
        return
    from .tiers import to_fraction

    bound = tier.magnitude_log2 - RANGE_MARGIN_LOG2
    decades = round(bound * math.log10(2))
    low, high = f"1e-{decades}", f"1e{decades}"
    for name, M in matrices.items():
        for index, value in np.ndenumerate(M.data):
            f = to_fraction(value)
            if f == 0:
                continue
            log2 = abs(f.numerator).bit_length() - f.denominator.bit_length()
            if abs(log2) > bound:
                c, i, j = index
                raise NotationError(
                    f"{name}[{i + 1},{j + 1}] component {c + 1}: {_decimal(f, 3)} is outside the "
                    f"{tier.describe()} range (nonzero magnitudes between about {low} and {high}); use --tier "
                    f"exact, ball or mp, or scale the problem")


def format_dq_text(X: DQMatrix, digits: int | None = None, number_format: Callable[[Fraction], str] | None = None
                   ) -> str:
    """The papers' notation for a matrix (exact rationals, or decimals to ``digits``, or each
    value's exact rational written by ``number_format``)."""
    from .tiers import to_fraction

    def number(value: Any) -> str:
        f = to_fraction(value)
        if number_format is not None:
            return number_format(f)
        if digits is None:
            return str(f)
        return f"{float(f):.{digits}g}" if digits <= 17 else _decimal(f, digits)

    def quaternion(parts: list) -> str:
        text = number(parts[0])
        for unit, value in zip("ijk", parts[1:]):
            s = number(value)
            text += f" - {s[1:]}{unit}" if s.startswith("-") else f" + {s}{unit}"
        return text

    def block(offset: int) -> str:
        m, n = X.shape
        rows = [", ".join(quaternion([X.data[offset + c, i, j] for c in range(4)]) for j in range(n)) for i in range(m)]
        return "[ " + " ;\n    ".join(rows) + " ]"

    return f"{block(0)}\n  + {block(4)} eps"


def _decimal(value: Fraction, digits: int) -> str:
    import mpmath

    ctx = mpmath.MPContext()
    ctx.dps = digits + 5
    return ctx.nstr(ctx.mpf(value.numerator) / value.denominator, digits)
