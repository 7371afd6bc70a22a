"""Hostile input, interruption and odd files (issue #19): every reproducer of the issue, by heading.

Each test reproduces one failure the issue reports and checks the fix: one line on stderr and exit
code 2 for bad input (never a traceback), nothing outside the output path touched, inputs never
overwritten.  Commands run in-process through :func:`dqverify.cli.main.main` where they can; a
subprocess is used only for signals, pipes and start-up.
"""
from __future__ import annotations

import hashlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dqverify.cli import claims as cli_claims
from dqverify.cli import oracle as oracle_cli
from dqverify.cli.main import main as cli_main
from dqverify.proofs.model import Check, CheckResult, Claim, Verdict
from dqverify.proofs.registry import Registry
from dqverify.reports.mathml import statement_tex, tex_is_safe
from tests.signals_support import END_TIMEOUT, interrupt_a_running_check

ROOT = Path(__file__).resolve().parent.parent
EX42 = ROOT / "examples" / "axyb-ex4.2.txt"
POSES = ROOT / "data" / "handeye" / "opencv-regression-24871" / "poses.json"
TABB = ROOT / "data" / "handeye" / "tabb-rwhe-dataset1"
ETHZ = ROOT / "data" / "handeye" / "ethz-asl-robot-arm-real"
SMALL = "problem: axyb\nA = [ 1 + i ]\nB = [ 2 ]\nC = [ 3 - k ] + [ 1 ] eps\n"


# --- helpers -------------------------------------------------------------------------------------

def run(capsys, *argv) -> tuple[int, str, str]:
    """Run the command line in-process; (exit code, stdout, stderr)."""
    capsys.readouterr()
    code = cli_main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def assert_one_line_error(code: int, err: str, *words: str) -> str:
    assert "Traceback" not in err, err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dqverify: error: "), err
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


def digest(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def tree(directory: Path) -> dict[str, str]:
    """Relative path -> SHA-256 of every file under ``directory`` (symlinks as their target text)."""
    out = {}
    for path in sorted(Path(directory).rglob("*")):
        if path.is_symlink():
            out[str(path.relative_to(directory))] = "-> " + os.readlink(path)
        elif path.is_file():
            out[str(path.relative_to(directory))] = digest(path)
    return out


def problem_json(A: str, B: str, C: str) -> str:
    """A 1 x 1 axyb problem whose st.1 components are the JSON number *texts* A, B, C."""
    def matrix(value):
        return f"[[[{value}, 0, 0, 0, 0, 0, 0, 0]]]"
    return ('{"schema": "dqverify.problem/1", "problem": "axyb", "matrices": '
            f'{{"A": {matrix(A)}, "B": {matrix(B)}, "C": {matrix(C)}}}}}')


def _claim(claim_id: str, run, statement: str = "fake", expected=Verdict.PROVED) -> Claim:
    return Claim(id=claim_id, title="fake", statement=statement, expected=expected,
                 checks=(Check("fake", "exact", run),))


def _proved(context):
    return CheckResult("proved", "instantly", "exact")


@pytest.fixture
def fake_registry(monkeypatch):
    """Install a registry of the given claims (default: one claim that proves instantly)."""
    def install(*claims: Claim) -> Registry:
        registry = Registry(tuple(claims or (_claim("axyb:fast", _proved),)))
        monkeypatch.setattr(cli_claims, "default_registry", lambda: registry)
        return registry
    return install


@pytest.fixture
def marker_registry(fake_registry, tmp_path):
    """A registry whose only check leaves a marker file: whether the checks ran at all."""
    marker = tmp_path / "the-check-ran"

    def leaves_marker(context):
        marker.write_text("ran")
        return CheckResult("proved", "marked", "exact")
    fake_registry(_claim("axyb:marker", leaves_marker))
    return marker


@pytest.fixture
def results_file(fake_registry, tmp_path, capsys):
    """A valid results file of one fake claim whose statement the test chooses."""
    def make(statement: str) -> Path:
        fake_registry(_claim("axyb:fake", _proved, statement=statement))
        path = tmp_path / f"results-{len(list(tmp_path.glob('results-*')))}.json"
        code, _, err = run(capsys, "check", "--timeout", "0", "--no-progress", "--json", path)
        assert code == 0, err
        return path
    return make


@pytest.fixture(scope="module")
def products_corpus(tmp_path_factory) -> Path:
    """A small corpus (the products family, three vectors), exported once; copy it to modify it."""
    directory = tmp_path_factory.mktemp("corpus") / "C"
    assert cli_main(["oracle", "export", str(directory), "--families", "products"]) == 0
    return directory


@pytest.fixture
def corpus(products_corpus, tmp_path) -> Path:
    target = tmp_path / "C"
    shutil.copytree(products_corpus, target)
    return target


# === Safety ======================================================================================

def test_export_never_deletes_outside_the_corpus(corpus, tmp_path, capsys):
    """Reproducer: a MANIFEST entry {"path": "/abs/victim.txt"} made the next export delete the victim."""
    outside = tmp_path / "outside"
    outside.mkdir()
    victim = outside / "victim.txt"
    victim.write_text("precious\n")
    linked = outside / "linked.json"
    linked.write_text("also precious\n")
    (corpus / "vectors" / "evil-01.json").symlink_to(linked)          # a symlink leaving the corpus
    stranger = corpus / "vectors" / "stranger-01.json"                # someone else's file
    stranger.write_text("not dqverify's\n")
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    manifest["files"] += [
        {"path": str(victim), "sha256": digest(victim)},               # absolute
        {"path": "../outside/victim.txt", "sha256": digest(victim)},   # ..
        {"path": "vectors/../../outside/victim.txt", "sha256": digest(victim)},
        {"path": "vectors/evil-01.json", "sha256": digest(linked)},    # symlink, matching hash
        {"path": "vectors/stranger-01.json", "sha256": "0" * 64},      # a stranger's file, wrong hash
        {"path": "MANIFEST.json", "sha256": "0" * 64},
    ]
    (corpus / "MANIFEST.json").write_text(json.dumps(manifest))
    before = tree(outside)
    code, _, err = run(capsys, "oracle", "export", corpus, "--families", "products")
    assert code == 0, err
    assert tree(outside) == before
    assert (corpus / "vectors" / "evil-01.json").is_symlink() and stranger.read_text() == "not dqverify's\n"


def test_export_deletes_its_own_stale_files(corpus, capsys):
    """The cleanup still works for what an earlier export wrote and nobody changed."""
    stale = corpus / "vectors" / "old-vector-01.json"
    stale.write_text("{}\n")
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    manifest["files"].append({"path": "vectors/old-vector-01.json", "sha256": digest(stale)})
    (corpus / "MANIFEST.json").write_text(json.dumps(manifest))
    assert run(capsys, "oracle", "export", corpus, "--families", "products")[0] == 0
    assert not stale.exists()


def test_export_refuses_a_vectors_symlink_leaving_the_corpus(corpus, tmp_path, capsys):
    outside = tmp_path / "outside"
    (corpus / "vectors").rename(outside)
    (corpus / "vectors").symlink_to(outside, target_is_directory=True)
    before = tree(outside)
    code, _, err = run(capsys, "oracle", "export", corpus, "--families", "products", "--seed", "3")
    assert_one_line_error(code, err, "symbolic link")
    assert tree(outside) == before


def test_a_manifest_path_outside_the_corpus_is_refused_by_verify(corpus, tmp_path, capsys):
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    manifest["files"].append({"path": "/etc/hostname", "sha256": "0" * 64})
    (corpus / "MANIFEST.json").write_text(json.dumps(manifest))
    code, _, err = run(capsys, "oracle", "verify", corpus, tmp_path)
    assert_one_line_error(code, err, "outside the corpus")


SECRET = "SECRET-TEXT-4711"


@pytest.mark.parametrize("statement", [
    r"$\input{%s}$",
    r"text mode \input{%s} here",
    r"$^^5cinput{%s}$",
    r"$\csname input\endcsname{%s}$",
    r"$\catcode`\|=0 |input{%s}$",
    r"$\immediate\openin1=%s$",
])
def test_tex_in_a_results_file_never_reads_files(statement, results_file, tmp_path, capsys):
    """Reproducer: a statement $\\input{/path/secret.tex}$ put the file's text into report.pdf."""
    pypdf = pytest.importorskip("pypdf")
    if shutil.which("pdflatex") is None:
        pytest.fail("pdflatex is missing: run the setup (`make test` installs texlive-latex-base)")
    secret = tmp_path / "secret.tex"
    secret.write_text(SECRET + "\n")
    results = results_file(statement % secret)
    out = tmp_path / "out"
    code, _, err = run(capsys, "report", "--results", results, "--out", out, "--format", "tex,pdf")
    assert code == 0, err
    text = "".join(page.extract_text() for page in pypdf.PdfReader(out / "report.pdf").pages)
    assert SECRET not in text
    assert "secret.tex" in text                       # the statement is shown, as text
    assert sorted(p.name for p in tmp_path.iterdir() if p.is_file() and not p.name.startswith("results")) \
        == ["secret.tex"]                             # and TeX wrote nothing beside it


@pytest.mark.parametrize("snippet", [r"\input{x}", r"\include{x}", r"\openin", r"\openout", r"\write18{ls}",
                                     r"\write", r"\read", r"\catcode", r"\csname", r"\immediate", "^^5c",
                                     r"\scantokens", r"\def\x", r"\begin{filecontents}", r"\special{x}",
                                     r"\pdffiledump", r"\usepackage{x}", r"\end{document}"])
def test_statements_with_file_touching_tex_are_neutralized(snippet):
    for statement in (f"${snippet}$", f"in text {snippet}"):
        assert not tex_is_safe(statement)
        tex = str(statement_tex(statement))
        assert tex.startswith(r"\texttt{") and "\\" + snippet.lstrip("\\")[:3] not in tex.replace(r"\textbackslash{}", "")


def test_the_registry_statements_stay_typeset():
    from dqverify.proofs.registry import default_registry

    assert all(tex_is_safe(claim.statement) for claim in default_registry().claims)


def test_pdflatex_itself_refuses_absolute_reads(tmp_path):
    """Second line of defence: pdflatex runs with openin_any=p (and -no-shell-escape)."""
    from dqverify.reports.render import PdfError, compile_pdf

    if shutil.which("pdflatex") is None:
        pytest.fail("pdflatex is missing: run the setup")
    secret = tmp_path / "secret.tex"
    secret.write_text(SECRET + "\n")
    with pytest.raises(PdfError):
        compile_pdf("\\documentclass{article}\\begin{document}\\input{%s}\\end{document}\n" % secret, [])


def test_a_paper_key_that_is_tex_is_refused(results_file, tmp_path, capsys):
    results = results_file("plain")
    document = json.loads(results.read_text())
    document["claims"][0]["paper"] = r"x}\input{/etc/passwd}\iffalse{"
    results.write_text(json.dumps(document))
    code, _, err = run(capsys, "report", "--results", results, "--out", tmp_path / "out", "--format", "tex")
    assert_one_line_error(code, err, "paper key")


@pytest.fixture
def problem(tmp_path) -> Path:
    path = tmp_path / "p.txt"
    path.write_text(SMALL)
    return path


def test_solve_refuses_to_overwrite_its_input(problem, capsys):
    before = problem.read_bytes()
    for output in (problem, problem.parent / "." / problem.name):
        code, out, err = run(capsys, "solve", "axyb", "--input", problem, "--output", output)
        assert_one_line_error(code, err, "--output", "--input")
    assert problem.read_bytes() == before


def test_solve_refuses_an_output_that_is_a_symlink_to_its_input(problem, tmp_path, capsys):
    link = tmp_path / "link.json"
    link.symlink_to(problem)
    code, _, err = run(capsys, "solve", "axyb", "--input", problem, "--output", link)
    assert_one_line_error(code, err, "refusing")
    assert problem.read_text() == SMALL


def test_handeye_refuses_to_overwrite_a_pose_file(tmp_path, capsys):
    poses = tmp_path / "poses.json"
    shutil.copy(POSES, poses)
    before = digest(poses)
    code, _, err = run(capsys, "handeye", "--robot", poses, "--camera", poses, "--output", poses)
    assert_one_line_error(code, err, "--output", "--robot")
    assert digest(poses) == before


def test_oracle_solve_refuses_to_write_into_the_corpus(corpus, capsys):
    before = tree(corpus)
    for out in (corpus, corpus / "sub"):
        code, _, err = run(capsys, "oracle", "solve", corpus, out)
        assert_one_line_error(code, err, "corpus")
    assert tree(corpus) == before


def test_check_refuses_the_same_file_for_json_and_junit(marker_registry, tmp_path, capsys):
    results = tmp_path / "r.json"
    results.write_text("previous\n")
    code, _, err = run(capsys, "check", "--timeout", "0", "--json", results, "--junit", results)
    assert_one_line_error(code, err, "--output", "--junit")
    assert results.read_text() == "previous\n" and not marker_registry.exists()


def test_check_refuses_to_overwrite_its_baseline(marker_registry, tmp_path, capsys):
    baseline = tmp_path / "base.json"
    baseline.write_text("{}\n")
    code, _, err = run(capsys, "check", "--timeout", "0", "--baseline", baseline, "--json", baseline)
    assert_one_line_error(code, err, "--baseline")
    assert baseline.read_text() == "{}\n" and not marker_registry.exists()


def test_report_refuses_results_that_it_would_overwrite(results_file, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    results = out / "report.html"
    shutil.copy(results_file("plain"), results)
    before = digest(results)
    code, _, err = run(capsys, "report", "--results", results, "--out", out, "--format", "html")
    assert_one_line_error(code, err, "--results")
    assert digest(results) == before


# === Silent wrong answers ========================================================================

def _solve_json(capsys, path: Path, *extra) -> dict:
    code, out, err = run(capsys, "solve", "axyb", "--input", path, *extra)
    assert code == 0, err
    return json.loads(out)


def test_json_numbers_are_exact_tiny(tmp_path, capsys):
    """Reproducer: the JSON *number* 1e-400 became 0.0, so A = 1e-400, B = 0, C = 1 was inconsistent."""
    number, string = tmp_path / "number.json", tmp_path / "string.json"
    number.write_text(problem_json("1e-400", "0", "1"))
    string.write_text(problem_json('"1e-400"', "0", "1"))
    as_number, as_string = _solve_json(capsys, number), _solve_json(capsys, string)
    assert as_number["consistent"] is True
    assert as_number["X"] == as_string["X"] and as_number["X"][0][0][0] == "1" + "0" * 400


def test_json_numbers_are_exact_long(tmp_path, capsys):
    """Reproducer: 1.00000000000000000001 became exactly 1 in the exact tier."""
    long, one = tmp_path / "long.json", tmp_path / "one.json"
    long.write_text(problem_json("1.00000000000000000001", "1", "1"))
    one.write_text(problem_json("1", "1", "1"))
    assert _solve_json(capsys, long)["X"] != _solve_json(capsys, one)["X"]
    assert _solve_json(capsys, long)["X"][0][0][0].endswith("/20000000000000000000200000000000000000001")


def test_an_empty_claim_selection_is_a_usage_error(capsys):
    """Reproducer: --claim axyb:lem2.7 --paper sdqo ran 0 claims and said every verdict is as expected."""
    code, out, err = run(capsys, "check", "--claim", "axyb:lem2.7", "--paper", "sdqo")
    assert_one_line_error(code, err, "no claim is selected", "sdqo")
    assert "as expected" not in out


def _poses(tmp_path: Path, change) -> Path:
    document = json.loads(POSES.read_text())
    change(document)
    path = tmp_path / "poses.json"
    path.write_text(json.dumps(document))
    return path


def _scaled(R, factor):
    return [[factor * v for v in row] for row in R]


@pytest.mark.parametrize("name, change, words", [
    ("det -1", lambda d: d["R_gripper2base"].__setitem__(2, _scaled(d["R_gripper2base"][2], -1)),
     ["pose 2", "R_gripper2base[2]", "determinant"]),
    ("zeroed", lambda d: d["R_target2cam"].__setitem__(1, _scaled(d["R_target2cam"][1], 0)),
     ["pose 1", "R_target2cam[1]", "orthonormal"]),
    ("scaled x2", lambda d: d["R_gripper2base"].__setitem__(0, _scaled(d["R_gripper2base"][0], 2)),
     ["pose 0", "orthonormal"]),
    ("arbitrary", lambda d: d["R_gripper2base"].__setitem__(3, [[1, 2, 3], [4, 5, 6], [7, 8, 10]]),
     ["pose 3", "orthonormal"]),
    ("inf translation", lambda d: d["t_target2cam"].__setitem__(2, [float("inf"), 0, 0]), ["pose 2", "non-finite"]),
    ("1e308 translation", lambda d: d["t_gripper2base"].__setitem__(1, [1e308, 0, 0]), ["pose 1", "translation"]),
    ("truth not a matrix", lambda d: d.__setitem__("T_cam2gripper_true", "x"), ["T_cam2gripper_true"]),
])
def test_poses_that_are_not_rigid_motions_are_refused(name, change, words, tmp_path, capsys):
    """Reproducer: a negated, zeroed, arbitrary or doubled rotation gave exit 0 and a 127 degree error."""
    path = _poses(tmp_path, change)
    code, _, err = run(capsys, "handeye", "--robot", path, "--camera", path)
    assert_one_line_error(code, err, *words)


def test_tabb_robot_with_inf_is_refused_at_once(tmp_path, capsys):
    """Reproducer: a Tabb robot file with inf hung in np.linalg.svd."""
    lines = (TABB / "robot_cali.txt").read_text().splitlines()
    values = lines[2].split()
    values[1] = "inf"
    lines[2] = " ".join(values)
    robot = tmp_path / "robot_cali.txt"
    robot.write_text("\n".join(lines) + "\n")
    began = time.monotonic()
    code, _, err = run(capsys, "handeye", "--robot", robot, "--camera", TABB / "cali.txt", "--model", "axyb")
    assert_one_line_error(code, err, "matrix 0", "non-finite")
    assert time.monotonic() - began < 5


@pytest.mark.parametrize("column", [0, 2])            # the timestamp, a translation
def test_eth_csv_with_nan_is_refused(column, tmp_path, capsys):
    hand, eye = sorted(ETHZ.glob("*hinge*.csv"))[0], sorted(ETHZ.glob("*target_ir*.csv"))[0]
    rows = hand.read_text().splitlines()[:400]
    values = rows[10].split(",")
    values[column] = "nan"
    rows[10] = ",".join(values)
    robot = tmp_path / "hand.csv"
    robot.write_text("\n".join(rows) + "\n")
    camera = tmp_path / "eye.csv"
    camera.write_text("\n".join(eye.read_text().splitlines()[:240]) + "\n")
    code, _, err = run(capsys, "handeye", "--robot", robot, "--camera", camera)
    assert_one_line_error(code, err, "row 11", "non-finite")


# === Tracebacks instead of one line ==============================================================

@pytest.mark.parametrize("tier", ["exact", "ball", "mp", "float64"])
@pytest.mark.parametrize("value", ["1e4400", "1e309", "1e-320", "1e-400", "1" * 5000])
def test_huge_and_tiny_numbers_never_give_a_traceback(tier, value, tmp_path, capsys):
    """Reproducers: 1e4400 (exact: 'Exceeds the limit (4300 digits)'), 1e309 in float64/mp
    (OverflowError), 1e-320 (math domain error in agreement_digits)."""
    for text in (f"problem: axyb\nA = [ 1 ]\nB = [ 1 ]\nC = [ {value} ]\n",
                 f"problem: axyb\nA = [ {value} ]\nB = [ 1 ]\nC = [ 1 ]\n",
                 problem_json(value, "1", "1")):
        path = tmp_path / "p.txt"
        path.write_text(text)
        code, out, err = run(capsys, "solve", "axyb", "--input", path, "--tier", tier)
        assert "Traceback" not in err and code in (0, 2), err
        assert len(err.strip().splitlines()) == 1 and len(err) < 600, err
        if tier == "float64" and value != "1" * 5000 and code == 2:
            assert "float64 range" in err or "digits" in err
        if tier == "exact" and value in ("1e309", "1e-320", "1e-400"):
            assert code == 0                           # the exact tier holds these numbers


def test_entries_near_1e160_fail_with_one_line_or_solve(tmp_path, capsys):
    """Reproducer: ArithmeticError 'J-closed completion found 0 of 1 columns' in mp / structured."""
    path = tmp_path / "p.txt"
    path.write_text("problem: axyb\nA = [ 1e-160 ]\nB = [ 1e160 ]\nC = [ 1 ]\n")
    for argv in (["--tier", "mp"], ["--tier", "float64", "--method", "structured"], ["--tier", "float64"]):
        code, _, err = run(capsys, "solve", "axyb", "--input", path, *argv)
        assert "Traceback" not in err and code in (0, 2) and len(err.strip().splitlines()) == 1, err


@pytest.fixture
def candidate(corpus, tmp_path, capsys) -> Path:
    out = tmp_path / "ours"
    assert run(capsys, "oracle", "solve", corpus, out)[0] == 0
    return out


@pytest.mark.parametrize("value", ['"1e999"', '"1e99999999"', '"-1e99999999"', "1e999", '"NaN"', '"1/0"',
                                   '"' + "9" * 5000 + '/7"'])
def test_out_of_range_candidate_answers_fail_their_vector_quickly(value, corpus, candidate, capsys):
    """Reproducers: "1e999" (OverflowError), "1e99999999" (the grader ran for minutes); a NaN
    answer stopped grading instead of failing that vector."""
    path = sorted((candidate / "vectors").glob("*.json"))[0]
    document = json.loads(path.read_text())
    leaf = document["outputs"][next(iter(document["outputs"]))]
    while isinstance(leaf[0], list):
        leaf = leaf[0]
    leaf[0] = "__VALUE__"                              # the first number of the first output
    path.write_text(json.dumps(document).replace('"__VALUE__"', value))
    began = time.monotonic()
    code, out, err = run(capsys, "oracle", "verify", corpus, candidate)
    assert time.monotonic() - began < 10
    assert "Traceback" not in err
    if code == 2:                                      # "1/0" and over-long ratios are unreadable
        assert_one_line_error(code, err)
    else:
        assert code == 1 and f"[FAIL] {path.stem}" in out and out.count("[pass]") == 2, out


def _deep(depth: int = 100_000) -> str:
    return "[" * depth + "]" * depth


def test_deeply_nested_json_is_one_line_everywhere(corpus, candidate, tmp_path, capsys):
    """Reproducer: JSON nested 100 000 deep (candidate, manifest, poses, results, problem, baseline)
    gave a RecursionError."""
    deep = tmp_path / "deep.json"
    deep.write_text('{"a": ' + _deep() + "}")
    for argv in (["solve", "axyb", "--input", deep], ["report", "--results", deep, "--out", tmp_path / "o"],
                 ["handeye", "--robot", deep, "--camera", deep],
                 ["check", "--claim", "axyb:def2.1", "--baseline", deep],
                 ["check", "--claim", "axyb:thm3.5", "--replay", deep]):
        code, _, err = run(capsys, *argv)
        assert_one_line_error(code, err)
    shutil.copy(deep, next((candidate / "vectors").glob("*.json")))
    assert_one_line_error(*run(capsys, "oracle", "verify", corpus, candidate)[::2])
    shutil.copy(deep, corpus / "MANIFEST.json")
    assert_one_line_error(*run(capsys, "oracle", "verify", corpus, candidate)[::2])


def test_a_vector_missing_a_field_is_one_line(corpus, tmp_path, capsys):
    """Reproducer: a corpus vector missing a field gave a KeyError (vectors are validated against the schema)."""
    path = sorted((corpus / "vectors").glob("*.json"))[0]
    vector = json.loads(path.read_text())
    del vector["tolerance"]["c"]
    path.write_text(json.dumps(vector))
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    for entry in manifest["files"]:
        if entry["path"] == f"vectors/{path.name}":
            entry["sha256"] = digest(path)
    (corpus / "MANIFEST.json").write_text(json.dumps(manifest))
    code, _, err = run(capsys, "oracle", "verify", corpus, tmp_path)
    assert_one_line_error(code, err, "schema", "tolerance")


def _python_cli(*argv, **options) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "dqverify", *map(str, argv)], cwd=ROOT, **options)


def test_a_closed_pipe_is_one_line(tmp_path):
    """Reproducer: `solve ... --text | head -1` and `oracle verify ... | head -1` gave BrokenPipeError."""
    process = _python_cli("solve", "axyb", "--input", EX42, "--text", stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()                             # the reader is gone before anything is written
    err = process.stderr.read().decode()
    process.wait(timeout=60)
    assert process.returncode == 2 and "Traceback" not in err and "Exception ignored" not in err, err
    assert [line for line in err.splitlines() if line.startswith("dqverify: error")] == \
        ["dqverify: error: the output was closed before everything was written (broken pipe)"]


def test_a_full_disk_on_stdout_is_one_line():
    """Reproducer: `> /dev/full` gave an OSError traceback."""
    with open("/dev/full", "wb") as full:
        process = _python_cli("solve", "axyb", "--input", EX42, stdout=full, stderr=subprocess.PIPE)
        err = process.communicate(timeout=60)[1].decode()
    assert process.returncode == 2 and "Traceback" not in err and "Exception ignored" not in err, err
    errors = [line for line in err.splitlines() if line.startswith("dqverify: error")]
    assert len(errors) == 1 and "No space left on device" in errors[0]


@pytest.mark.parametrize("where", ["missing", "read-only", "a directory"])
def test_check_outputs_are_checked_before_the_run(where, marker_registry, tmp_path, capsys):
    """Reproducer: an unwritable --json/--junit failed after the whole run, and the results were lost."""
    target = {"missing": tmp_path / "no-such-dir" / "r.json", "read-only": Path("/sys/r.json"),
              "a directory": tmp_path}[where]
    for flag in ("--json", "--junit"):
        code, _, err = run(capsys, "check", "--timeout", "0", flag, target)
        assert_one_line_error(code, err, str(target))
        assert not marker_registry.exists()


def test_report_and_export_outputs_are_checked_before_the_run(marker_registry, tmp_path, capsys):
    for argv in (["report", "--out", "/sys/dqverify-report", "--format", "html"],
                 ["oracle", "export", "/sys/dqverify-corpus", "--families", "products"],
                 ["handeye", "--robot", POSES, "--camera", POSES, "--output", "/sys/he.json"]):
        code, _, err = run(capsys, *argv)
        assert_one_line_error(code, err, "/sys/")
    assert not marker_registry.exists() and not Path("/sys/dqverify-report").exists()


def test_a_full_disk_for_an_output_file_is_one_line(problem, capsys):
    """A device as --output is written in place, never replaced by a renamed file."""
    code, _, err = run(capsys, "solve", "axyb", "--input", problem, "--output", "/dev/full")
    assert "Traceback" not in err and code == 2 and err.count("dqverify: error") == 1, err
    assert Path("/dev/full").is_char_device()
    code, out, err = run(capsys, "solve", "axyb", "--input", problem, "--output", "/dev/null")
    assert code == 0 and out == "" and Path("/dev/null").is_char_device(), err


@pytest.mark.parametrize("argv, words", [
    (["check", "--timeout", "1e9"], ["--timeout", "allowed"]),
    (["oracle", "export", "{tmp}/D", "--seed", "-1"], ["--seed"]),
    (["oracle", "export", "{tmp}/D", "--seed", str(2 ** 64)], ["--seed"]),
    (["solve", "axyb", "--input", str(EX42), "--dps", "100000"], ["--dps", "1000"]),
])
def test_unbounded_arguments_are_capped(argv, words, tmp_path, capsys):
    code, _, err = run(capsys, *[a.format(tmp=tmp_path) for a in argv])
    assert_one_line_error(code, err, *words)
    assert not (tmp_path / "D").exists()              # no partial corpus that later exports refuse


@pytest.mark.parametrize("after, delay", [
    ("dqverify.cli.main", 0.0), ("dqverify.cli.main", 0.05), ("dqverify.cli.main", 0.15),
    ("dqverify.cli.main", 0.3),
    # inside gmpy2's import (its PyRun_String imports importlib.metadata), under mpmath's bare
    # `except:`: before the fix this Ctrl-C was lost every time and the check ran to the end
    ("importlib.metadata._adapters", 0.0),
])
def test_ctrl_c_during_start_up_exits_130(after, delay):
    """Reproducer: Ctrl-C in the first 0.3 s gave a KeyboardInterrupt traceback and exit -2;
    under load it also printed the one-line message and still ended killed by SIGINT (-2), or
    was lost and the check completed.

    ``-X importtime`` reports each import as it finishes; the signal is sent ``delay`` seconds
    after the import ``after`` finished, i.e. while the sub-commands (SymPy, numpy, rich) load,
    however slow the machine is.  The command checks a whole paper (tens of seconds), so it is
    always still running when the signal arrives: a signal that is lost shows as a timeout."""
    process = subprocess.Popen([sys.executable, "-X", "importtime", "-m", "dqverify", "check", "--paper", "axyb",
                                "--quick", "--timeout", "0", "--no-progress"], cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        lines = []
        for line in process.stderr:
            lines.append(line)
            if line.startswith("import time:") and line.rsplit("|", 1)[-1].strip() == after:
                break
        else:                                    # a property of the installed packages, not of dqverify
            pytest.skip(f"{after} is not imported while dqverify starts here")
        time.sleep(delay)
        process.send_signal(signal.SIGINT)
        try:
            out, rest = process.communicate(timeout=END_TIMEOUT)
        except subprocess.TimeoutExpired:
            pytest.fail(f"the Ctrl-C was lost: the check still runs {END_TIMEOUT} s after it")
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    err = [line for line in ("".join(lines) + rest).splitlines() if not line.startswith("import time:")]
    assert not any("Traceback" in line for line in err), "\n".join(err)
    assert err == ["dqverify: interrupted; nothing was written"]
    assert process.returncode == 130


# === Hangs and unbounded use =====================================================================

def test_input_from_a_fifo_is_read_once(tmp_path, capsys):
    """Reproducer: --input FIFO hung (the input was read twice)."""
    fifo = tmp_path / "p.fifo"
    os.mkfifo(fifo)
    writer = threading.Thread(target=lambda: fifo.write_text(SMALL), daemon=True)
    writer.start()
    code, out, err = run(capsys, "solve", "axyb", "--input", fifo)
    writer.join(timeout=5)
    assert code == 0 and json.loads(out)["consistent"] in (True, False), err


def test_pose_files_from_a_fifo_are_read_once(tmp_path, capsys):
    fifo = tmp_path / "poses.fifo"
    os.mkfifo(fifo)
    writer = threading.Thread(target=lambda: fifo.write_text(POSES.read_text()), daemon=True)
    writer.start()
    code, out, err = run(capsys, "handeye", "--robot", fifo, "--camera", fifo, "--format", "json")
    writer.join(timeout=5)
    assert code == 0 and json.loads(out)["n_poses"] > 0, err


def test_dash_means_standard_input(monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(SMALL.encode())))
    code, out, err = run(capsys, "solve", "axyb", "--input", "-")
    assert code == 0 and json.loads(out)["input"] == "-", err


def test_dev_stdin_works(problem):
    """Reproducer: --input /dev/stdin and <(cat p.txt) rejected a valid problem."""
    with open(problem, "rb") as stdin:
        process = _python_cli("solve", "axyb", "--input", "/dev/stdin", stdin=stdin, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE)
        out, err = process.communicate(timeout=60)
    assert process.returncode == 0, err
    assert json.loads(out)["schema"] == "dqverify.solution/1"


def test_dev_zero_is_refused_at_once(capsys):
    """Reproducer: --input /dev/zero read forever (and a 195 MB file was parsed before the size limit)."""
    began = time.monotonic()
    code, _, err = run(capsys, "solve", "axyb", "--input", "/dev/zero")
    assert_one_line_error(code, err, "larger than 64 MiB")
    assert time.monotonic() - began < 5
    code, _, err = run(capsys, "handeye", "--robot", "/dev/zero", "--camera", "/dev/zero")
    assert_one_line_error(code, err, "larger than 64 MiB")


def test_a_replay_gets_the_claims_budget(fake_registry, tmp_path, capsys):
    """Reproducer: the replay of a counterexample edited to sizes 4x4x4 ran unbounded."""
    def slow_replay(counterexample):
        time.sleep(60)
        return CheckResult("refuted", "slept", "exact")
    fake_registry(Claim(id="axyb:slow", title="t", statement="s", expected=Verdict.REFUTED,
                        checks=(Check("sleeps", "exact", _proved, replay=slow_replay),)))
    stored = tmp_path / "counterexample.json"
    stored.write_text(json.dumps({"sizes": [4, 4, 4], "seed": [0, 0]}))
    began = time.monotonic()
    code, _, err = run(capsys, "check", "--claim", "axyb:slow", "--replay", stored, "--timeout", "1")
    assert time.monotonic() - began < 10
    assert_one_line_error(code, err, "exceeded the 1 s budget")


# === Interruption ================================================================================

def test_check_json_and_junit_are_all_or_nothing(fake_registry, monkeypatch, tmp_path, capsys):
    """Reproducer: Ctrl-C after the first of two outputs left a new out.json beside an old out.xml
    and printed 'nothing was written'."""
    from dqverify.cli import check as check_cli

    fake_registry()
    results, junit = tmp_path / "out.json", tmp_path / "out.xml"
    results.write_text("old json\n")
    junit.write_text("old xml\n")

    def interrupted(document):
        raise KeyboardInterrupt
    monkeypatch.setattr(check_cli, "junit_xml", interrupted)
    code, _, err = run(capsys, "check", "--timeout", "0", "--no-progress", "--json", results, "--junit", junit)
    assert code == 130 and err.strip() == "dqverify: interrupted; nothing was written"
    assert (results.read_text(), junit.read_text()) == ("old json\n", "old xml\n")


def _interrupt_at_call(monkeypatch, module, name, call: int):
    """Make ``module.name`` raise KeyboardInterrupt on its ``call``-th call."""
    original = getattr(module, name)
    calls = {"n": 0}

    def wrapped(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == call:
            raise KeyboardInterrupt
        return original(*args, **kwargs)
    monkeypatch.setattr(module, name, wrapped)


def test_an_interrupted_multi_file_write_renames_nothing(fake_registry, monkeypatch, tmp_path, capsys):
    fake_registry()
    results, junit = tmp_path / "out.json", tmp_path / "out.xml"
    results.write_text("old json\n")
    junit.write_text("old xml\n")
    _interrupt_at_call(monkeypatch, os, "chmod", 2)     # while the second temporary is written
    code, _, err = run(capsys, "check", "--timeout", "0", "--no-progress", "--json", results, "--junit", junit)
    monkeypatch.undo()
    assert code == 130
    assert (results.read_text(), junit.read_text()) == ("old json\n", "old xml\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json", "out.xml"]      # no temporaries


def test_an_interrupted_report_leaves_the_old_report(results_file, monkeypatch, tmp_path, capsys):
    """Reproducer: Ctrl-C during `report` left new HTML beside old TeX."""
    results = results_file("plain")
    out = tmp_path / "out"
    assert run(capsys, "report", "--results", results, "--out", out, "--format", "html,tex")[0] == 0
    before = tree(out)
    document = json.loads(results.read_text())
    document["claims"][0]["title"] = "a new title"
    results.write_text(json.dumps(document))
    _interrupt_at_call(monkeypatch, os, "chmod", 2)
    code, _, err = run(capsys, "report", "--results", results, "--out", out, "--format", "html,tex")
    monkeypatch.undo()
    assert code == 130 and tree(out) == before


def test_an_interrupted_export_leaves_the_corpus_intact(corpus, monkeypatch, capsys):
    """Reproducer: Ctrl-C during `oracle export` into an existing corpus left it corrupted."""
    before = tree(corpus)
    _interrupt_at_call(monkeypatch, oracle_cli, "_npz_bytes", 2)
    code, _, err = run(capsys, "oracle", "export", corpus, "--families", "products", "--seed", "5")
    monkeypatch.undo()
    assert code == 130 and tree(corpus) == before
    oracle_cli.load_corpus(corpus)                     # hashes still match


def test_exports_are_byte_reproducible(products_corpus, tmp_path, capsys):
    """Reproducer: .mat files embedded their creation time, so two exports with one seed differed."""
    time.sleep(1.1)                                    # the header's clock has one-second resolution
    again = tmp_path / "again"
    assert run(capsys, "oracle", "export", again, "--families", "products")[0] == 0
    assert tree(again) == tree(products_corpus)


def test_sigterm_during_an_atomic_write_leaves_no_temporary(monkeypatch, tmp_path):
    """Reproducer: SIGTERM during an atomic write left a 128 KiB .tmp behind (SIGTERM now raises
    like Ctrl-C, and the writer removes its temporary on any exception)."""
    from dqverify.cli.files import write_bytes_atomic
    from dqverify.cli.main import Terminated

    target = tmp_path / "out.json"
    target.write_text("old\n")

    def terminated(*args):
        raise Terminated
    monkeypatch.setattr(os, "chmod", terminated)
    with pytest.raises(Terminated):
        write_bytes_atomic(target, b"x" * 131072)
    monkeypatch.undo()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"] and target.read_text() == "old\n"


def test_sigterm_kills_the_children_and_writes_nothing(tmp_path):
    """Reproducer: `kill -TERM` on `check` left forked children computing under PID 1."""
    interrupt_a_running_check(tmp_path, signal.SIGTERM)


# === Minor =======================================================================================

def test_duplicate_json_keys_are_refused(tmp_path, capsys):
    path = tmp_path / "p.json"
    path.write_text(problem_json("1", "1", "1")[:-2] + ', "A": [[[2, 0, 0, 0, 0, 0, 0, 0]]]}}')
    assert_one_line_error(*run(capsys, "solve", "axyb", "--input", path)[::2], "twice")


def test_a_byte_order_mark_is_accepted(tmp_path, capsys):
    path = tmp_path / "p.json"
    path.write_bytes(b"\xef\xbb\xbf" + problem_json("1", "1", "1").encode())
    assert _solve_json(capsys, path)["consistent"] is True


def test_repeated_families_count_once(tmp_path, capsys):
    code, out, _ = run(capsys, "oracle", "export", tmp_path / "C", "--families", "products,products")
    assert code == 0 and "wrote 3 vectors" in out


def test_a_long_number_is_not_echoed_whole(tmp_path, capsys):
    path = tmp_path / "p.txt"
    path.write_text(f"problem: axyb\nA = [ 1 ]\nB = [ 1 ]\nC = [ {'7' * 100_000} ]\n")
    line = assert_one_line_error(*run(capsys, "solve", "axyb", "--input", path)[::2])
    assert len(line) < 400


# === Fuzzing: exit 0/1/2 only, no traceback, one line, nothing outside the output changed ========

FUZZ = settings(max_examples=20, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

_number_text = st.one_of(
    st.integers(-10 ** 6, 10 ** 6).map(str),
    st.sampled_from(["1e-400", "1e400", "1e4400", "1e309", "1e-320", "1.00000000000000000001", "-0.0", "1e99999",
                     "NaN", "Infinity", "0.5e-3", "1" * 2000, "12345678901234567890e-30"]),
    st.sampled_from(['"1/3"', '"-37/100"', '"1/0"', '"x"', '"1e-5/3"', "true", "null", "[]", '"1e9999999"']),
)
_entry = (st.lists(_number_text, min_size=8, max_size=8)
          | st.lists(st.integers(-5, 5).map(str) | st.sampled_from(["1e-400", "1e300", "0.1", '"1/3"']),
                     min_size=8, max_size=8)).map(lambda v: "[" + ", ".join(v) + "]")
_matrix = (_entry.map(lambda e: f"[[{e}]]")
           | st.lists(st.lists(_entry, min_size=1, max_size=2), min_size=1, max_size=2).map(
               lambda rows: "[" + ", ".join("[" + ", ".join(r) + "]" for r in rows) + "]"))
_problem_text = st.builds(
    lambda a, b, c: '{"schema": "dqverify.problem/1", "problem": "axyb", "matrices": '
                    f'{{"A": {a}, "B": {b}, "C": {c}}}}}', _matrix, _matrix, _matrix)
_quaternion = st.lists(st.tuples(st.sampled_from(["+", "-"]), st.sampled_from(["1", "0.5", "1e400", "1e-400", "3/7",
                                                                              "1e9999", "2", ""]),
                                 st.sampled_from(["", "i", "j", "k"])), min_size=1, max_size=4).map(
    lambda terms: " ".join(f"{s} {n}{u}" for s, n, u in terms if n or u) or "0")
_notation = st.builds(lambda a, b, c, d: f"problem: axyb\nA = [ {a} ]\nB = [ {b} ]\nC = [ {c} ] + [ {d} ] eps\n",
                      _quaternion, _quaternion, _quaternion, _quaternion)


@pytest.fixture(scope="module")
def decoy(tmp_path_factory) -> Path:
    """Files next to every fuzzed input and output, hashed before and after each command."""
    directory = tmp_path_factory.mktemp("decoy")
    (directory / "a.txt").write_text("decoy\n")
    (directory / "sub").mkdir()
    (directory / "sub" / "b.json").write_text('{"decoy": true}\n')
    return directory


def _fuzz_run(capsys, decoy: Path, inputs: list[Path], argv: list) -> int:
    before_decoy, before_inputs = tree(decoy), {p: digest(p) for p in inputs}
    code, out, err = run(capsys, *argv)
    assert "Traceback" not in out + err
    assert code in (0, 1, 2), (code, err[-300:])
    assert len(err.strip().splitlines()) <= 1, err[-600:]
    assert tree(decoy) == before_decoy
    assert {p: digest(p) for p in inputs} == before_inputs
    return code


@FUZZ
@given(content=_problem_text | _notation, tier=st.sampled_from(["exact", "float64", "mp", "ball"]))
def test_fuzz_problems(content, tier, decoy, tmp_path_factory, capsys):
    work = tmp_path_factory.mktemp("fuzz-solve")
    path = work / "p.txt"
    path.write_text(content)
    _fuzz_run(capsys, decoy, [path], ["solve", "axyb", "--input", path, "--tier", tier, "--dps", "20",
                                      "--output", work / "out.json"])


_row3 = st.lists(st.one_of(st.floats(-2, 2), st.sampled_from([0.0, 1.0, -1.0, 1e308, float("inf"), float("nan")])),
                 min_size=3, max_size=3)


@FUZZ
@given(index=st.integers(0, 9), R=st.lists(_row3, min_size=3, max_size=3) | st.just("x"), t=_row3,
       which=st.sampled_from(["R_gripper2base", "R_target2cam"]))
def test_fuzz_poses(index, R, t, which, decoy, tmp_path_factory, capsys):
    work = tmp_path_factory.mktemp("fuzz-poses")
    document = json.loads(POSES.read_text())
    if index < len(document[which]):
        document[which][index] = R
        document[which.replace("R_", "t_")][index] = t
    path = work / "poses.json"
    path.write_text(json.dumps(document))
    _fuzz_run(capsys, decoy, [path], ["handeye", "--robot", path, "--camera", path, "--format", "json"])


_tex = st.sampled_from([r"\input{/etc/hostname}", r"\write18{touch /tmp/pwned}", "^^5c", r"\catcode`\|=0",
                        r"\csname x\endcsname", r"$\frac{1}{2}$", "$", "{", "}", r"\\", "%", "#", "&", "_", "~",
                        r"\begin{bmatrix}", r"\end{document}", "\u03b5", "<b>", "\x00"])


@pytest.fixture(scope="module")
def fuzz_results(tmp_path_factory) -> dict:
    directory = tmp_path_factory.mktemp("fuzz-results")
    registry = Registry((_claim("axyb:fake", _proved),))
    original = cli_claims.default_registry
    cli_claims.default_registry = lambda: registry
    try:
        assert cli_main(["check", "--timeout", "0", "--no-progress", "--json", str(directory / "r.json")]) == 0
    finally:
        cli_claims.default_registry = original
    return json.loads((directory / "r.json").read_text())


@FUZZ
@given(pieces=st.lists(_tex | st.text(max_size=6), max_size=6),
       field=st.sampled_from(["statement", "title", "scope", "reading", "paper", "id"]))
def test_fuzz_results_files(pieces, field, fuzz_results, decoy, tmp_path_factory, capsys):
    work = tmp_path_factory.mktemp("fuzz-report")
    document = json.loads(json.dumps(fuzz_results))
    document["claims"][0][field] = "".join(pieces)
    path = work / "r.json"
    path.write_text(json.dumps(document))
    code = _fuzz_run(capsys, decoy, [path], ["report", "--results", path, "--out", work / "out", "--format", "tex"])
    if code == 0:
        assert r"\input{/etc" not in (work / "out" / "report.tex").read_text().replace(r"\textbackslash{}", "\\x")
    assert not Path("/tmp/pwned").exists()


@FUZZ
@given(values=st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10 ** 30, 10 ** 30),
                                 st.sampled_from(['"1e999"', '"1e99999999"', '"NaN"', '"1/3"', '"x"', "null",
                                                  "true", '"' + "9" * 1200 + '"'])),
                       min_size=1, max_size=3),
       extra=st.booleans())
def test_fuzz_candidates(values, extra, products_corpus, decoy, tmp_path_factory, capsys):
    work = tmp_path_factory.mktemp("fuzz-candidate")
    vectors = work / "vectors"
    vectors.mkdir()
    for vid in json.loads((products_corpus / "MANIFEST.json").read_text())["vectors"]:
        numbers = [v if isinstance(v, str) else json.dumps(v) for v in values]
        entry = "[" + ", ".join((numbers * 8)[:8]) + "]"
        body = f'{{"outputs": {{"X": [[{entry}]]{", " + chr(34) + "Y" + chr(34) + ": 1" if extra else ""}}}}}'
        (vectors / f"{vid}.json").write_text(body)
    inputs = sorted(vectors.iterdir())
    _fuzz_run(capsys, decoy, inputs + [products_corpus / "MANIFEST.json"],
              ["oracle", "verify", products_corpus, work])


@FUZZ
@given(change=st.sampled_from(["absolute", "dotdot", "not a list", "deep", "bad hash", "no vectors", "vector id"]))
def test_fuzz_manifests(change, products_corpus, decoy, tmp_path_factory, capsys):
    work = tmp_path_factory.mktemp("fuzz-manifest")
    corpus = work / "C"
    shutil.copytree(products_corpus, corpus)
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    if change == "absolute":
        manifest["files"].append({"path": str(decoy / "a.txt"), "sha256": digest(decoy / "a.txt")})
    elif change == "dotdot":
        manifest["files"].append({"path": "../../" + decoy.name + "/a.txt", "sha256": "0" * 64})
    elif change == "not a list":
        manifest["files"] = {"a": 1}
    elif change == "bad hash":
        manifest["files"][0]["sha256"] = "0" * 64
    elif change == "no vectors":
        del manifest["vectors"]
    elif change == "vector id":
        manifest["vectors"].append("../../etc/passwd")
    text = ('{"files": ' + _deep(5000) + "}") if change == "deep" else json.dumps(manifest)
    (corpus / "MANIFEST.json").write_text(text)
    for argv in (["oracle", "verify", corpus, work], ["oracle", "export", corpus, "--families", "products"]):
        _fuzz_run(capsys, decoy, [], argv)
