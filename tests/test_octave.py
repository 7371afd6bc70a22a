"""Issue #18: the MATLAB/Octave client (``examples/octave/``) run in Debian's GNU Octave.

The grader ``dqverify_grade.m`` grades the brute-force Octave solver ``dqverify_axyb_bruteforce.m``
on every vector of the ``axyb`` and ``axyb-hermitian`` families of a freshly exported corpus: all
pass, and its answers, written as a candidate, get the same per-vector lines from
``dqverify oracle verify`` (the Python grader of ``numeric/oracle.py``), so the two graders agree.
Two deliberately wrong solvers fail exactly the vectors they should: X moved by a delta that lies
between the vectors' tolerances (the expected set comes from the JSON tolerances, computed here),
and a least-squares solution that is not of minimal norm (the same residual, plus a null vector
of the real system), which must fail every axyb vector on X or Y while its residual_FR passes.
For every other family, dqverify's own float64 answers (a third of them spoiled) are replayed
through the Octave grader, which must print the same lines as ``dqverify oracle verify``.

Without Octave the Octave tests skip, unless ``DQVERIFY_REQUIRE_OCTAVE=1`` (set by ``make test``):
then they fail.  The static checks (MATLAB-compatible syntax, the Makefile wiring) always run.
"""
from __future__ import annotations

import io
import json
import math
import os
import re
import shutil
import subprocess
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from dqverify.cli.main import main as cli_main
from dqverify.numeric.oracle import FAMILIES as ALL_FAMILIES

ROOT = Path(__file__).resolve().parents[1]
CLIENT = ROOT / "examples" / "octave"
FAMILIES = ("axyb", "axyb-hermitian")
SOLVERS = ("struct('axyb', @dqverify_axyb_bruteforce, "
           "'axyb_hermitian', @(A, B, C) dqverify_axyb_bruteforce(A, B, C, true))")
TIMEOUT = 120


def _octave_command() -> list[str] | None:
    if shutil.which("octave-cli"):
        return ["octave-cli", "--no-init-file", "--no-history", "--quiet"]
    if shutil.which("octave"):
        return ["octave", "--no-gui", "--no-init-file", "--no-history", "--quiet"]
    return None


@pytest.fixture(scope="module")
def octave() -> list[str]:
    command = _octave_command()
    if command is None:
        if os.environ.get("DQVERIFY_REQUIRE_OCTAVE") == "1":
            pytest.fail("DQVERIFY_REQUIRE_OCTAVE=1 but GNU Octave is not installed (make system-deps installs it)")
        pytest.skip("GNU Octave is not installed (apt-get install --no-install-recommends octave)")
    return command


def run_octave(octave: list[str], code: str, *paths: Path) -> subprocess.CompletedProcess:
    """Run ``code`` in Octave with the client (and ``paths``) on the load path."""
    where = "".join(f"addpath('{p}'); " for p in (CLIENT, *paths))
    return subprocess.run([*octave, "--eval", where + code], capture_output=True, text=True, timeout=TIMEOUT,
                          cwd=str(ROOT), stdin=subprocess.DEVNULL)


def run_cli(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli_main(["oracle", *[str(a) for a in argv]])
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("octave") / "corpus"
    code, _, err = run_cli("export", directory, "--families", ",".join(FAMILIES))
    assert code == 0, err
    return directory


@pytest.fixture(scope="module")
def vectors(corpus) -> dict[str, dict]:
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    out = {vid: json.loads((corpus / "vectors" / f"{vid}.json").read_text()) for vid in manifest["vectors"]}
    assert {v["family"] for v in out.values()} == set(FAMILIES) and len(out) >= 8
    return out


def graded(out: str) -> dict[str, str]:
    return {m.group(2): m.group(1) for m in re.finditer(r"^\[(pass|FAIL)\] (\S+):", out, re.M)}


def tolerance(vector: dict, name: str) -> float:
    """The tolerance of one output, from the vector's JSON, as the corpus README defines it."""
    t = vector["tolerance"]
    return t["c"] * t["cond"] ** t["cond_power"] * t["unit_roundoff"] * t["scale"] + vector["outputs"][name]["bound"]


# --- the brute-force solver passes, and both graders agree --------------------------------------------
def test_bruteforce_solver_passes_every_axyb_vector(octave, corpus, vectors, tmp_path):
    answers = tmp_path / "answers"
    result = run_octave(octave, f"dqverify_grade_cli('{corpus}', {SOLVERS}, {{}}, '{answers}')")
    assert result.returncode == 0, result.stdout + result.stderr
    assert graded(result.stdout) == {vid: "pass" for vid in vectors}
    for family in FAMILIES:
        count = sum(v["family"] == family for v in vectors.values())
        assert f"family {family}: {count} of {count} passed" in result.stdout
    assert f"verdict: PASS (all {len(vectors)} vectors)" in result.stdout
    inconsistent = [vid for vid, v in vectors.items() if not v["details"]["consistent"]]
    assert inconsistent and all("residual_FR err" in line for line in result.stdout.splitlines()
                                if any(f"] {vid}:" in line for vid in inconsistent))
    # the Octave answers as a candidate: the Python grader prints the same lines, to 3 digits
    code, out, err = run_cli("verify", corpus, answers)
    assert code == 0, out + err
    assert out.splitlines() == result.stdout.splitlines()


# --- deliberately wrong solvers fail the expected vectors ---------------------------------------------
PERTURBED = """\
function [X, Y, residual_FR] = wrong_perturbed(A, B, C, hermitian, delta)
% The brute-force answer with X(1,1) st.1 moved by delta (X stays Hermitian if it was).
[X, Y, residual_FR] = dqverify_axyb_bruteforce(A, B, C, hermitian);
X(1, 1, 1) = X(1, 1, 1) + delta;
end
"""

NULLSPACE = """\
function [X, Y, residual_FR] = wrong_nullspace(A, B, C)
% A least-squares solution that is not of minimal norm: the brute-force z plus a null vector of M.
[X, Y, residual_FR, M] = dqverify_axyb_bruteforce(A, B, C);
N = null(M);
z = [X(:); Y(:)] + 0.1 * N(:, 1);
nx = numel(X);
X = reshape(z(1:nx), size(X));
Y = reshape(z(nx + 1:end), size(Y));
end
"""


def test_perturbed_x_fails_exactly_the_vectors_whose_tolerance_is_smaller(octave, corpus, vectors, tmp_path):
    tol = {vid: tolerance(v, "X") for vid, v in vectors.items()}
    levels = sorted(set(tol.values()))
    gaps = [(b / a, a, b) for a, b in zip(levels, levels[1:])]
    ratio, low, high = max(gaps)
    assert ratio > 10, "no wide gap between the X tolerances: the test cannot split the vectors"
    delta = math.sqrt(low * high)                     # far from every tolerance (brute-force errors ~1e-11)
    expected = {vid: ("FAIL" if tol[vid] < delta else "pass") for vid in vectors}
    assert "pass" in expected.values() and "FAIL" in expected.values()
    (tmp_path / "wrong_perturbed.m").write_text(PERTURBED)
    solvers = (f"struct('axyb', @(A, B, C) wrong_perturbed(A, B, C, false, {delta!r}), "
               f"'axyb_hermitian', @(A, B, C) wrong_perturbed(A, B, C, true, {delta!r}))")
    result = run_octave(octave, f"dqverify_grade_cli('{corpus}', {solvers})", tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    assert graded(result.stdout) == expected
    failing = sorted(vid for vid, state in expected.items() if state == "FAIL")
    assert f"verdict: FAIL ({len(failing)} of {len(vectors)} vectors failed" in result.stdout
    for line in result.stdout.splitlines():
        if line.startswith("[FAIL]"):
            assert re.search(r"X err \S+ > tol", line) and re.search(r"Y err \S+ <= tol", line), line


def test_least_squares_answer_of_larger_norm_fails_every_axyb_vector(octave, corpus, vectors, tmp_path):
    import scipy.io

    from dqverify.numeric.matrices import DQMatrix
    from dqverify.numeric.tiers import FLOAT64

    (tmp_path / "wrong_nullspace.m").write_text(NULLSPACE)
    answers = tmp_path / "answers"
    result = run_octave(octave, f"dqverify_grade_cli('{corpus}', struct('axyb', @wrong_nullspace), "
                                f"{{'axyb'}}, '{answers}')", tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    general = {vid: v for vid, v in vectors.items() if v["family"] == "axyb"}
    assert graded(result.stdout) == {vid: "FAIL" for vid in general}
    lines = {vid: next(line for line in result.stdout.splitlines() if line.startswith(f"[FAIL] {vid}:"))
             for vid in general}
    for vid, line in lines.items():
        assert re.search(r"[XY] err \S+ > tol", line), line
        if "residual_FR" in general[vid]["outputs"]:
            assert re.search(r"residual_FR err \S+ <= tol", line), line
    # the wrong answers really are least-squares solutions: the residual is the exact minimum
    for vid, v in general.items():
        got = scipy.io.loadmat(answers / f"{vid}.mat")
        A, B, C = (DQMatrix(np.asarray(scipy.io.loadmat(corpus / "vectors" / f"{vid}.mat")[k], float), FLOAT64)
                   for k in "ABC")
        X, Y = (DQMatrix(np.asarray(got[k], float).reshape(8, *v["outputs"][k]["shape"]), FLOAT64) for k in "XY")
        R = np.asarray((A @ X - Y @ B - C).data, float)
        minimum = math.sqrt(Fraction(v["details"]["residual_FR_squared"]))
        assert abs(math.sqrt(float(np.sum(R ** 2))) - minimum) < 1e-9 * max(1.0, minimum), vid


def test_bad_input_is_one_line_and_exit_2(octave, corpus, tmp_path):
    for code in (f"dqverify_grade_cli('{tmp_path / 'absent'}', {SOLVERS})",
                 f"dqverify_grade_cli('{corpus}', @dqverify_axyb_bruteforce)",
                 f"dqverify_grade_cli('{corpus}', @dqverify_axyb_bruteforce, 'no-such-family')",
                 f"dqverify_grade_cli('{corpus}', struct('axb', @dqverify_axyb_bruteforce))"):
        result = run_octave(octave, code)
        assert result.returncode == 2, (code, result.stdout, result.stderr)
        assert len(result.stderr.strip().splitlines()) == 1 and result.stderr.startswith("dqverify_grade: "), \
            result.stderr
        assert "error:" not in result.stderr and result.stdout == ""


def test_a_manifest_id_cannot_name_a_path_outside_the_corpus(octave, corpus, tmp_path):
    """MANIFEST.json may come from a stranger: an id such as ../../x must not be read or written."""
    import json
    import shutil

    tampered = tmp_path / "corpus"
    shutil.copytree(corpus, tampered)
    manifest = json.loads((tampered / "MANIFEST.json").read_text())
    manifest["vectors"] = ["../../outside"] + list(manifest["vectors"])
    (tampered / "MANIFEST.json").write_text(json.dumps(manifest))
    answers = tmp_path / "deep" / "answers"
    answers.mkdir(parents=True)
    result = run_octave(octave, f"dqverify_grade_cli('{tampered}', @dqverify_axyb_bruteforce, 'axyb', "
                                f"'{answers}')")
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert len(result.stderr.strip().splitlines()) == 1 and "vector id" in result.stderr
    assert not (tmp_path / "outside.mat").exists() and not list(answers.iterdir())


# --- static checks: MATLAB-compatible syntax, and make test cannot skip silently ----------------------
#: Octave-only syntax that MATLAB rejects (or reads differently), by pattern.
OCTAVE_ONLY = {
    "'#' comment": re.compile(r"#"),
    "'!' or '!='": re.compile(r"!"),
    "end<keyword>": re.compile(r"\b(endfunction|endif|endfor|endwhile|endswitch|end_try_catch|"
                               r"end_unwind_protect|unwind_protect)\b"),
    "increment operator": re.compile(r"\+\+|--(?!-)|[-+*/]="),
    "'**' power": re.compile(r"\*\*"),
    "double-quoted string": re.compile(r'"'),
    "Octave-only function": re.compile(r"\b(printf|puts|fputs|fdisp|fflush|columns|rows|isargout|"
                                       r"print_usage|inputParser\.addParamValue)\s*\("),
}


def _code(line: str) -> str:
    """A line without its '%' comment and without the contents of single-quoted strings."""
    out, quoted = [], False
    for i, ch in enumerate(line):
        if ch == "'":
            prev = line[i - 1] if i else " "
            if quoted:
                quoted = False
                out.append("'")
                continue
            if not (prev.isalnum() or prev in ")]}_.'"):
                quoted = True
            out.append("'")
            continue
        if quoted:
            out.append(" ")
            continue
        if ch == "%":
            break
        out.append(ch)
    return "".join(out)


def octave_only(text: str) -> list[str]:
    problems = []
    for number, line in enumerate(text.splitlines(), 1):
        code = _code(line)
        for what, pattern in OCTAVE_ONLY.items():
            if pattern.search(code):
                problems.append(f"line {number}: {what}: {line.strip()}")
    return problems


def test_m_files_use_only_syntax_matlab_accepts():
    files = sorted(CLIENT.glob("*.m"))
    assert {p.name for p in files} >= {"dqverify_grade.m", "dqverify_axyb_bruteforce.m", "dqverify_grade_cli.m"}
    for path in files:
        text = path.read_text()
        assert octave_only(text) == [], path.name
        first = re.search(r"^function\s+(?:\[[^\]]*\]\s*=\s*|\w+\s*=\s*)?(\w+)", text, re.M)
        assert first and first.group(1) == path.stem, f"{path.name}: MATLAB needs the function named as its file"
        # every function is closed by 'end' (MATLAB: all or none of a file's functions)
        code = [line.strip() for line in map(_code, text.splitlines()) if line.strip()]
        assert code[-1] == "end", path.name
        assert all(code[i - 1] == "end" for i, line in enumerate(code) if i and line.startswith("function ")), \
            path.name
    # the checker itself finds Octave-only syntax
    sample = 'x = 1;\nif x != 2\n  printf("%d\\n", x); # note\n  x += 1;\nendif\n'
    found = octave_only(sample)
    assert len(found) >= 5 and any("'!'" in f for f in found) and any("end<keyword>" in f for f in found)
    assert octave_only("s = 'it''s 100% fine';  % a comment with ! and \"quotes\"\ny = x';\n") == []


def test_make_installs_octave_and_make_test_requires_it():
    makefile = (ROOT / "Makefile").read_text()
    deps = makefile.split("\nsystem-deps:")[1].split("\n\n")[0]
    assert "octave" in deps and "--no-install-recommends" in deps and "need: sudo apt-get install" in deps
    test_target = makefile.split("\ntest:")[1].split("\n\n")[0]
    assert "DQVERIFY_REQUIRE_OCTAVE=1" in test_target


# --- every family: the Octave grader and the Python grader agree, line for line ------------------------
#: The calling convention of examples/octave/README.md: inputs and outputs in order, by operation.
CONVENTION = {
    "axyb": (("A", "B", "C"), ("X", "Y", "residual_FR")),
    "axyb-hermitian": (("A", "B", "C"), ("X", "Y", "residual_FR")),
    "dqsys": (("A", "B", "C", "D"), ("X",)),
    "products": (("X", "Z"), ("XZ", "XH", "psi_X", "psi_c_X", "R_X")),
    "qrank-pinv": (("A",), ("rank", "pinv")),
    "dq-eig": (("A",), ("eigenvalues",)),
    "handeye-axxb": (("A", "B"), ("X",)),
    "handeye-axyb": (("A", "B"), ("X", "Y")),
    "dq-exp": (("x", "operation"), ("exp",)),
    "dq-exp-decoupled": (("x", "operation"), ("exp",)),
    "dq-log": (("x", "operation"), ("log",)),
    "dq-log-decoupled": (("x", "operation"), ("log",)),
}

REPLAY = """\
function varargout = replay(folder, varargin)
% Returns the stored answers of the vector whose inputs equal the arguments.
persistent cache where
if isempty(where) || ~strcmp(where, folder)
    listing = dir(fullfile(folder, '*.mat'));
    cache = cell(1, numel(listing));
    for k = 1:numel(listing)
        cache{k} = load(fullfile(folder, listing(k).name));
    end
    where = folder;
end
for k = 1:numel(cache)
    c = cache{k};
    ok = c.n_in == numel(varargin) && c.n_out == nargout;
    for j = 1:numel(varargin) * ok
        stored = c.(sprintf('in_%d', j));
        ok = ok && isequal(double(varargin{j}(:)), stored(:));
    end
    if ok
        for j = 1:nargout
            varargout{j} = c.(sprintf('out_%d', j));
        end
        return
    end
end
error('replay: no stored answer for these inputs');
end
"""


#: The families of the oracle other than axyb (whose agreement the brute-force test shows).
OTHERS = tuple(f for f in ALL_FAMILIES if f not in FAMILIES)


@pytest.fixture(scope="module")
def full_corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("octave-others") / "corpus"
    code, _, err = run_cli("export", directory, "--families", ",".join(OTHERS))
    assert code == 0, err
    return directory


def test_octave_and_python_graders_agree_on_every_other_family(octave, full_corpus, tmp_path):
    """dqverify's own float64 answers, a third of them spoiled, graded by both graders: the same
    lines for every family and every vector (the axyb families: the brute-force test above)."""
    import scipy.io

    from dqverify.numeric.oracle import decode_value

    solved = tmp_path / "solved"
    assert run_cli("solve", full_corpus, solved)[0] == 0
    manifest = json.loads((full_corpus / "MANIFEST.json").read_text())
    replay = tmp_path / "replay"
    replay.mkdir()
    spoiled = set()
    for index, vid in enumerate(manifest["vectors"]):
        vector = json.loads((full_corpus / "vectors" / f"{vid}.json").read_text())
        path = solved / "vectors" / f"{vid}.json"
        document = json.loads(path.read_text())
        answers = {name: decode_value(vector["outputs"][name], value) for name, value in document["outputs"].items()}
        if index % 3 == 1:                              # spoil one output: an entry moved, or the rank
            name = next(iter(answers))
            if name == "rank":
                answers[name] = answers[name] + 1
            else:
                answers[name] = answers[name].copy()
                answers[name].reshape(-1)[-1] += 1e-3 * max(1.0, float(np.max(np.abs(answers[name]))))
            spoiled.add(vid)
            document["outputs"] = {n: (int(a) if vector["outputs"][n]["type"] == "int"
                                       else np.transpose(a, (1, 2, 0)).tolist() if vector["outputs"][n]["type"] in ("dq", "q")
                                       else a.tolist()) for n, a in answers.items()}
            path.write_text(json.dumps(document))
        inputs, outputs = CONVENTION[vector["operation"]]
        outputs = [n for n in outputs if n in vector["outputs"]]
        stored = scipy.io.loadmat(full_corpus / "vectors" / f"{vid}.mat")
        mat = {"n_in": float(len(inputs)), "n_out": float(len(outputs))}
        for j, name in enumerate(inputs, 1):
            if name == "operation":                     # passed as a string: stored as its character codes
                mat[f"in_{j}"] = np.array([float(ord(ch)) for ch in vector["operation"]])
            else:
                mat[f"in_{j}"] = stored[name] if name in vector["inputs"] else np.zeros((0, 0))
        for j, name in enumerate(outputs, 1):
            mat[f"out_{j}"] = np.asarray(answers[name], float)
        scipy.io.savemat(replay / f"{vid}.mat", mat)
    (tmp_path / "replay.m").write_text(REPLAY)
    select = ",".join(OTHERS)
    result = run_octave(octave, f"dqverify_grade_cli('{full_corpus}', @(varargin) replay('{replay}', varargin{{:}}), "
                                f"'{select}')", tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    code, out, err = run_cli("verify", full_corpus, solved)
    assert code == 1, out + err
    assert {vid for vid, state in graded(out).items() if state == "FAIL"} == spoiled
    assert {f["family"] for f in map(lambda v: json.loads((full_corpus / "vectors" / f"{v}.json").read_text()),
                                     spoiled)} == set(OTHERS)
    octave_lines = [re.sub(r" \(got [^)]*\)", "", line) for line in result.stdout.splitlines()]
    assert octave_lines == out.splitlines()
