"""Reading problems: the papers' notation (numeric.notation.parse_quaternion / parse_text) and
problem JSON (schema dqverify.problem/1).

Expected values come from the example files' own text, read here with a separate tokenizer,
or are written out by hand.  Parser gaps these tests found (zero denominators, ratios after a
decimal point, deep JSON, huge exponents) were fixed; their tests stay as regressions.
"""
from __future__ import annotations

import json
import re
import tempfile
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from dqverify.numeric import EXACT, FLOAT64, DQMatrix
from dqverify.numeric.notation import (
    PROBLEM_SCHEMA,
    NotationError,
    format_dq_text,
    parse_problem_json,
    parse_quaternion,
    parse_text,
    read_problem,
)

ROOT = Path(__file__).resolve().parents[1]
EX42 = ROOT / "examples" / "axyb-ex4.2.txt"
EX44 = ROOT / "examples" / "axyb-ex4.4.txt"
F = Fraction


# --- parse_quaternion ----------------------------------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("0.83 - 0.37i + 0.16j - 0.39k", (F(83, 100), F(-37, 100), F(4, 25), F(-39, 100))),
    ("i", (0, 1, 0, 0)),
    ("-k", (0, 0, 0, -1)),
    ("+ 0j", (0, 0, 0, 0)),
    ("-0.64 - 0.64i + 0j - 0.43k", (F(-16, 25), F(-16, 25), 0, F(-43, 100))),
    ("1/2i", (0, F(1, 2), 0, 0)),              # a ratio coefficient binds to the unit: (1/2) i
    ("-3/4 + 5/6k", (F(-3, 4), 0, 0, F(5, 6))),
    ("-k + 2", (2, 0, 0, -1)),                 # any order
    ("j - 1", (-1, 0, 1, 0)),
    ("i + i - 3i", (0, -1, 0, 0)),             # repeated terms add up
    ("1 + 2", (3, 0, 0, 0)),
    ("3*i - 2 * j", (0, 3, -2, 0)),            # an optional '*'
    (".5i", (0, F(1, 2), 0, 0)),
    ("5.k", (0, 0, 0, 5)),
    ("1e3k - 2.5e-1", (F(-1, 4), 0, 0, 1000)),
    ("   7   ", (7, 0, 0, 0)),
    ("+1", (1, 0, 0, 0)),
    ("0", (0, 0, 0, 0)),
])
def test_parse_quaternion_reads(text, expected):
    result = parse_quaternion(text)
    assert result == tuple(F(v) for v in expected)
    assert all(isinstance(v, Fraction) for v in result)


@pytest.mark.parametrize("text", [
    "", "   ", "1 2", "i j", "ii", "2i3", "--1", "+-i", "1 +", "2 - i + j*3", "x", "1 + x", "0.83 - 0.37 i_",
    "i/2", "1,5", "nan", "inf", "2 eps", "(1)",
])
def test_parse_quaternion_rejects(text):
    with pytest.raises(NotationError):
        parse_quaternion(text)


def test_parse_quaternion_zero_denominator_is_a_notation_error():
    with pytest.raises(NotationError):
        parse_quaternion("1/0 + i")


@pytest.mark.parametrize("text", ["1e-5/3 + j", "5.1/3i", ".5/2", "5./3k"])
def test_parse_quaternion_decimal_with_ratio_is_a_notation_error(text):
    try:
        parse_quaternion(text)
    except NotationError:
        return
    pytest.fail(f"accepted {text!r}")


# --- the example files ---------------------------------------------------------------------------

_TOKEN = re.compile(r"([+-]?)\s*(\d+\.\d+)([ijk]?)")


def _by_hand(entry: str) -> tuple[Fraction, ...]:
    """Independent reader for the example files' entries (every coefficient is written out)."""
    parts = [Fraction(0)] * 4
    for sign, number, unit in _TOKEN.findall(entry):
        parts["1ijk".index(unit or "1")] += Fraction(number) * (-1 if sign == "-" else 1)
    return tuple(parts)


def _entry(M: DQMatrix, i: int, j: int, dual: bool) -> tuple[Fraction, ...]:
    offset = 4 if dual else 0
    return tuple(Fraction(int(v.p), int(v.q)) for v in M.data[offset:offset + 4, i, j])


@pytest.mark.parametrize("path, problem, checks", [
    (EX42, "axyb", [
        ("A", 0, 0, False, "0.83 - 0.37i + 0.16j - 0.39k"),
        ("A", 0, 1, False, "-0.64 - 0.64i + 0j - 0.43k"),
        ("A", 1, 1, True, "0.33 + 0.50i + 0.34j - 0.73k"),
        ("B", 1, 0, False, "-0.55 - 0.83i + 0.08j - 0.05k"),
        ("B", 0, 1, True, "-0.60 + 0.44i - 0.45j - 0.50k"),
        ("C", 1, 1, True, "0.62 + 0.06i + 0.02j - 0.78k"),
    ]),
    (EX44, "axyb-hermitian", [
        ("A", 0, 0, False, "0.70 - 1.58i - 1.33j + 0.02k"),
        ("B", 1, 1, False, "2.53 - 0.87i - 2.33j + 0.45k"),
        ("C", 0, 1, False, "-0.07 - 5.05i - 1.17j - 6.23k"),
        ("C", 1, 1, True, "0.46 - 0.21i - 4.46j - 0.80k"),
    ]),
])
def test_example_files(path, problem, checks):
    text = path.read_text()
    declared, matrices = read_problem(path)
    assert declared == problem
    assert set(matrices) == {"A", "B", "C"}
    assert all(M.shape == (2, 2) for M in matrices.values())
    for name, i, j, dual, entry in checks:
        assert entry in text                       # the substring really is in the file
        assert _entry(matrices[name], i, j, dual) == _by_hand(entry), (name, i, j, dual)


def test_example_4_2_a00_standard_part():
    _, matrices = read_problem(EX42)
    assert _entry(matrices["A"], 0, 0, False) == (F(83, 100), F(-37, 100), F(4, 25), F(-39, 100))


def test_example_file_in_float64_rounds_the_decimals():
    _, matrices = read_problem(EX42, FLOAT64)
    assert matrices["A"].data[0, 0, 0] == 0.83 and matrices["A"].data[3, 0, 0] == -0.39


def test_format_dq_text_reads_back_exactly():
    _, matrices = read_problem(EX44)
    for M in matrices.values():
        again = parse_text("Z = " + format_dq_text(M))["Z"]
        assert again.exactly_equals(M)


@pytest.mark.parametrize("text, words", [
    ("A = [ 1, 2 ; 3 ]", ["A", "different lengths"]),
    ("A = [ 1 ] + [ 1, 2 ] eps", ["A", "1x1", "1x2"]),
    ("A = [ 1 ]\nA = [ 2 ]", ["A", "twice"]),
    ("A = [ 1 + q ]", ["A", "row 1"]),
    ("A = [ 1 ; ]", ["A", "row 2"]),
    ("A = 1", ["A"]),
    ("hello A = [1]", ["unexpected text"]),
    ("just words", ["no matrix"]),
    ("B = [1] + [2]", ["B"]),                  # dual block without eps
])
def test_parse_text_errors_name_the_matrix(text, words):
    with pytest.raises(NotationError) as info:
        parse_text(text)
    for word in words:
        assert word in str(info.value)


def test_parse_text_dual_block_and_comments():
    matrices = parse_text("# a comment\nM = [ 1 + i, -j ; k, 2 ]  # trailing\n  + [ 0, 1/3 ; 0, -k ] ε\nN = [ 5 ]")
    M = matrices["M"]
    assert M.shape == (2, 2) and matrices["N"].shape == (1, 1)
    assert [Fraction(int(v.p), int(v.q)) for v in M.data[:, 0, 1]] == [0, 0, -1, 0, F(1, 3), 0, 0, 0]
    assert [Fraction(int(v.p), int(v.q)) for v in M.data[:, 1, 1]] == [2, 0, 0, 0, 0, 0, 0, -1]
    assert all(v == 0 for v in matrices["N"].data[4:].flat)


# --- problem JSON --------------------------------------------------------------------------------

def _document(**matrices) -> dict:
    return {"schema": PROBLEM_SCHEMA, "problem": "axyb", "matrices": matrices}


ONE = [1, 0, 0, 0, 0, 0, 0, 0]


def test_problem_json_reads_and_round_trips():
    A = [[["0.83", -0.37, "4/25", "-39/100", 0, 1, "-1", 2.5]], [[0, 0, 0, 0, 0, 0, 0, "1/3"]]]
    problem, matrices = parse_problem_json(json.loads(json.dumps(_document(A=A))))
    assert problem == "axyb" and matrices["A"].shape == (2, 1)
    expected = [F(83, 100), F(-37, 100), F(4, 25), F(-39, 100), 0, 1, -1, F(5, 2)]
    assert [Fraction(int(v.p), int(v.q)) for v in matrices["A"].data[:, 0, 0]] == expected
    assert Fraction(int(matrices["A"].data[7, 1, 0].p), int(matrices["A"].data[7, 1, 0].q)) == F(1, 3)
    # write it back (exact rational strings) and read it again
    lists = matrices["A"].to_fraction_lists()
    back = [[[str(lists[c][i][j]) for c in range(8)] for j in range(1)] for i in range(2)]
    _, again = parse_problem_json(json.loads(json.dumps(_document(A=back))))
    assert again["A"].exactly_equals(matrices["A"])


def test_problem_json_floats_are_read_as_their_decimal():
    _, matrices = parse_problem_json(_document(A=[[[0.1, 0, 0, 0, 0, 0, 0, 0]]]))
    value = matrices["A"].data[0, 0, 0]
    assert Fraction(int(value.p), int(value.q)) == F(1, 10)


@pytest.mark.parametrize("document, words", [
    ({"schema": "dqverify.problem/2", "matrices": {"A": [[ONE]]}}, ["schema"]),
    ({"matrices": {"A": [[ONE]]}}, ["schema"]),
    ({"schema": PROBLEM_SCHEMA}, ["matrices"]),
    ({"schema": PROBLEM_SCHEMA, "matrices": {}}, ["matrices"]),
    ({"schema": PROBLEM_SCHEMA, "matrices": [[ONE]]}, ["matrices"]),
    (_document(A=[[ONE[:7]]]), ["A[1,1]", "8"]),
    (_document(A=[[ONE + [0]]]), ["A[1,1]", "8"]),
    (_document(B=[[ONE, ["x", 0, 0, 0, 0, 0, 0, 0]]]), ["B[1,2]", "'x'"]),
    (_document(B=[[ONE], [[0, 0, "1/0", 0, 0, 0, 0, 0]]]), ["B[2,1]"]),
    (_document(C=[[[0, 0, 0, None, 0, 0, 0, 0]]]), ["C[1,1]"]),
    (_document(C=[[[0, 0, 0, True, 0, 0, 0, 0]]]), ["C[1,1]", "True"]),
    (_document(C=[[[0, 0, 0, [1], 0, 0, 0, 0]]]), ["C[1,1]"]),
    (_document(D=[[ONE, ONE], [ONE]]), ["D", "row 2"]),
    (_document(D=[]), ["D"]),
    (_document(D=[[]]), ["D"]),
    (_document(D=[ONE]), ["D"]),
    (_document(D="1 + i"), ["D"]),
    ([1, 2], ["object"]),
])
def test_problem_json_errors_name_the_matrix(document, words):
    with pytest.raises(NotationError) as info:
        parse_problem_json(document)
    for word in words:
        assert word in str(info.value)


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e9999"])
def test_problem_json_non_finite_from_a_file(tmp_path, literal):
    """Python's json reads NaN and Infinity; all are refused.  JSON numbers are read exactly from
    their text (issue #19), so 1e999 is the exact 10**999; 1e9999 is beyond MAX_DIGITS and refused."""
    path = tmp_path / "p.json"
    path.write_text('{"schema": "dqverify.problem/1", "matrices": {"E": [[[0, 0, %s, 0, 0, 0, 0, 0]]]}}' % literal)
    with pytest.raises(NotationError, match=r"E\[1,1\]"):
        read_problem(path)


def test_read_problem_file_errors(tmp_path):
    with pytest.raises(NotationError, match="cannot read"):
        read_problem(tmp_path / "absent.json")
    with pytest.raises(NotationError, match="cannot read"):
        read_problem(tmp_path)
    (tmp_path / "latin1.txt").write_bytes("A = [ 1 ] # caf\xe9".encode("latin-1"))
    with pytest.raises(NotationError, match="UTF-8"):
        read_problem(tmp_path / "latin1.txt")
    (tmp_path / "bad.json").write_text('{"schema": ')
    with pytest.raises(NotationError, match="malformed JSON at line 1"):
        read_problem(tmp_path / "bad.json")


def test_read_problem_deeply_nested_json(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text('{"a": ' + "[" * 100_000)
    with pytest.raises(NotationError):
        read_problem(path)


# --- fuzz: arbitrary input raises only NotationError ---------------------------------------------

_TOKENS = ["A", "B", "C", "X", " = ", "=", "[", "]", ",", ";", " + ", "+", "-", " - ", "i", "j", "k", "eps", "ε",
           "*", "/", ".", "e", "E", "0", "1", "2", "37", "0.83", "1/3", "\n", "#", " ", "problem: axyb\n",
           "problem", ":", "{", "}", '"', '"schema"', '"dqverify.problem/1"', '"matrices"', '"A"', "null", "true",
           "NaN", "[[[", "]]]", "1e5", "-"]

_NUMBERS = st.one_of(st.integers(0, 999).map(str), st.sampled_from(["0.83", ".5", "5.", "1/3", "22/7", "0", "2e3",
                                                                      "1E-2", "00", "0/5", "3/09"]))
_TERMS = st.tuples(st.sampled_from(["", "+", "-", " + ", " - ", "+-"]), st.one_of(st.just(""), _NUMBERS),
                   st.sampled_from(["", "", "i", "j", "k", "*i", " k", "q"])).map("".join)
_ENTRIES = st.lists(_TERMS, min_size=1, max_size=4).map("".join)
_BLOCKS = st.lists(st.lists(_ENTRIES, min_size=1, max_size=3).map(", ".join), min_size=1, max_size=3) \
    .map(lambda rows: "[ " + " ; ".join(rows) + " ]")


@st.composite
def _near_valid(draw):
    """Assignments that mostly follow the grammar, with a token dropped in now and then."""
    pieces = []
    for name in draw(st.lists(st.sampled_from(["A", "B", "C", "A2", "problem"]), min_size=1, max_size=3)):
        text = f"{name} = {draw(_BLOCKS)}"
        if draw(st.booleans()):
            text += f" + {draw(_BLOCKS)} {draw(st.sampled_from(['eps', 'ε', 'epsilon', '']))}"
        pieces.append(text)
    text = "\n".join(pieces)
    if draw(st.booleans()):
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.sampled_from(_TOKENS)) + text[at:]
    return text


fuzz_text = st.one_of(
    st.text(max_size=120),
    st.lists(st.sampled_from(_TOKENS), max_size=40).map("".join),
    st.lists(st.one_of(st.sampled_from(_TOKENS), st.text(max_size=3)), max_size=30).map("".join),
    _near_valid(),
)


@given(fuzz_text)
def test_parse_text_raises_only_notation_error(text):
    try:
        matrices = parse_text(text)
    except NotationError:
        return
    assert all(isinstance(M, DQMatrix) for M in matrices.values())


@given(fuzz_text)
def test_read_problem_raises_only_notation_error(text):
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "problem"
        path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
        try:
            _, matrices = read_problem(path, EXACT)
        except NotationError:
            return
    assert all(isinstance(M, DQMatrix) for M in matrices.values())


@pytest.mark.parametrize("text", ["1e99999999 + i", "A = [ 1e123456 ]"])
def test_huge_exponents_are_refused_quickly(text):
    with pytest.raises(NotationError):
        if text.startswith("A"):
            parse_text(text)
        else:
            parse_quaternion(text)


# --- check_range asks the tier (issue #14 / #15) --------------------------------------------------

def test_check_range_asks_the_tier_for_its_range():
    """float64 refuses what it cannot hold; exact, mp and ball hold every number the reader takes.
    A tier of one's own with a narrower range is refused by its own number, not by a name."""
    from dqverify.numeric import ball_tier, mp_tier
    from dqverify.numeric.notation import RANGE_MARGIN_LOG2, check_range
    from dqverify.numeric.tiers import Float64Tier

    tiny, huge = F(1, 10**310), F(10**310)
    for value in (tiny, huge, -huge):
        M = {"A": DQMatrix.from_entries([[[0, 0, value, 0, 0, 0, 0, 0]]])}
        with pytest.raises(NotationError, match=r"A\[1,1\] component 3: .* outside the float64 range"):
            check_range(M, FLOAT64)
        for tier in (EXACT, mp_tier(30), ball_tier(100)):
            check_range(M, tier)
    edge = 2 ** (FLOAT64.magnitude_log2 - RANGE_MARGIN_LOG2)               # 2**996 passes, 2**998 does not
    check_range({"A": DQMatrix.from_entries([[[edge, F(1, edge), 0, 0, 0, 0, 0, 0]]])}, FLOAT64)
    with pytest.raises(NotationError):
        check_range({"A": DQMatrix.from_entries([[[4 * edge, 0, 0, 0, 0, 0, 0, 0]]])}, FLOAT64)

    class Narrow(Float64Tier):                      # same name, another range: the number decides
        magnitude_log2 = 60 + RANGE_MARGIN_LOG2

    check_range({"B": DQMatrix.from_entries([[[2 ** 59, 0, 0, 0, 0, 0, 0, 0]]])}, Narrow())
    with pytest.raises(NotationError, match=r"B\[1,1\] component 1"):
        check_range({"B": DQMatrix.from_entries([[[2 ** 62, 0, 0, 0, 0, 0, 0, 0]]])}, Narrow())
    assert EXACT.magnitude_log2 is None and mp_tier(20).magnitude_log2 is None


# --- shapes while parsing (issue #19) -------------------------------------------------------------

def test_json_shapes_prescan():
    from dqverify.numeric.notation import json_shapes

    entry = [0, "1/2", 0.5, 0, 0, 0, 0, "-3"]
    document = {"schema": PROBLEM_SCHEMA, "matrices": {"A": [[entry] * 3] * 2, "B": [[entry]] * 4}}
    assert json_shapes(json.dumps(document).encode()) == {"A": (2, 3), "B": (4, 1)}
    assert json_shapes(b"[1, 2") is None                                   # not JSON: the parser says why
    assert json_shapes(b'{"matrices": 3}') is None
    assert json_shapes(b'{"matrices": {"A": []}}') is None
    # larger than one scan chunk: the chunks are cut where no entry is split
    from dqverify.numeric import notation
    big = {"schema": PROBLEM_SCHEMA, "matrices": {"A": [[[1.25] * 8] * 300] * 300}}
    raw = json.dumps(big).encode()
    assert len(raw) > notation._SCAN_CHUNK and json_shapes(raw) == {"A": (300, 300)}


def test_shapes_are_checked_before_numbers_are_read():
    """The callback sees every shape before any number is converted: a bad number in the last
    entry is never reached when the callback refuses (JSON with and without the pre-scan, text)."""
    from dqverify.numeric.notation import parse_problem_bytes

    seen = []

    def refuse(shapes):
        seen.append(dict(shapes))
        if sum(r * c for r, c in shapes.values()) > 5:
            raise NotationError(f"too many entries: {shapes}")

    good = [1, 0, 0, 0, 0, 0, 0, 0]
    document = {"schema": PROBLEM_SCHEMA, "matrices": {"A": [[good, good]], "B": [[good]] * 3 + [[good[:7] + ["x"]]]}}
    with pytest.raises(NotationError, match="too many entries"):
        parse_problem_bytes(json.dumps(document).encode(), "p.json", check_shapes=refuse)
    assert seen[0] == {"A": (1, 2), "B": (4, 1)}                           # the pre-scan: all at once
    seen.clear()
    with pytest.raises(NotationError, match="too many entries"):          # without the pre-scan
        parse_problem_json(document, check_shapes=refuse)
    assert seen == [{"A": (1, 2)}, {"A": (1, 2), "B": (4, 1)}]
    seen.clear()
    text = "A = [ 1, 2 ; 3, 4 ]\nB = [ 1 ; 2 ] + [ 0 ; @ ] eps\n"
    with pytest.raises(NotationError, match="too many entries"):
        parse_text(text, check_shapes=refuse)
    assert seen == [{"A": (2, 2)}, {"A": (2, 2), "B": (2, 1)}]
    # within the limits, the same callback lets the numbers be read, and errors are as before
    with pytest.raises(NotationError, match="cannot read quaternion"):
        parse_text("A = [ 1 ; 2 ] + [ 0 ; @ ] eps\n", check_shapes=refuse)
    assert parse_text("A = [ 1, 2 ]\n", check_shapes=refuse)["A"].shape == (1, 2)
