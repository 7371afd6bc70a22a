"""``dqverify oracle``: export a corpus, validate it, grade candidates right and wrong, bad input.

The commands run in-process through :func:`dqverify.cli.main.main` (the same parser and
``run_oracle`` that ``dqverify oracle`` wires in); one subprocess checks that bad input gives one
line on stderr and no traceback.  The exact outputs are re-checked here by exact dual quaternion
products, independently of the solvers that produced them.
"""
from __future__ import annotations

import hashlib
import io
import json
import re
import shutil
import subprocess
import sys
import time
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import scipy.io

from dqverify.numeric import oracle
from dqverify.numeric.axyb import brute_force_matrix, unknowns_from_vector
from dqverify.numeric.matrices import DQMatrix
from dqverify.numeric.tiers import EXACT, FLOAT64
from dqverify.cli import oracle as oracle_cli
from dqverify.cli.main import main as cli_main

ROOT = Path(__file__).resolve().parents[1]
SCHEMA_DOC = ROOT / "docs" / "oracle-vectors.schema.json"


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli_main(["oracle", *[str(a) for a in argv]])
    return code, out.getvalue(), err.getvalue()


def verdicts(stdout: str) -> dict[str, str]:
    return {m.group(2): m.group(1) for m in re.finditer(r"^\[(pass|FAIL)\] (\S+):", stdout, re.M)}


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("oracle") / "corpus"
    start = time.process_time()        # CPU time: the wall clock depends on who else shares the cores
    code, out, err = run("export", directory, "--seed", "0")
    elapsed = time.process_time() - start
    assert code == 0, err
    assert elapsed < 20, f"export took {elapsed:.1f}s of CPU"
    return directory


@pytest.fixture(scope="module")
def vectors(corpus) -> dict[str, dict]:
    _, items = oracle_cli.load_corpus(corpus)
    return {v["id"]: v for v in items}


@pytest.fixture(scope="module")
def ours(corpus, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("oracle") / "ours"
    code, _, err = run("solve", corpus, out)
    assert code == 0, err
    return out


def copy_candidate(ours: Path, tmp_path: Path) -> Path:
    target = tmp_path / "candidate"
    shutil.copytree(ours, target)
    return target


def edit_candidate(candidate: Path, vid: str, edit) -> None:
    path = candidate / "vectors" / f"{vid}.json"
    document = json.loads(path.read_text())
    edit(document["outputs"])
    path.write_text(json.dumps(document))


# --- the corpus -------------------------------------------------------------------------------------
def test_families_and_members(vectors):
    families = {}
    for v in vectors.values():
        families.setdefault(v["family"], []).append(v["member"])
    assert set(families) == set(oracle.FAMILIES)
    assert all(len(members) >= 3 for members in families.values())
    for kind in ("well-01", "ill-01", "rankdef-01", "inconsistent-01"):
        assert kind in families["axyb"]
    assert "axyb-rankdef-01" in vectors


def test_every_json_validates_against_the_schema(corpus, vectors):
    schema = json.loads(SCHEMA_DOC.read_text())
    assert schema == oracle.VECTOR_SCHEMA
    assert json.loads((corpus / oracle_cli.SCHEMA_FILE).read_text()) == schema
    validator = jsonschema.Draft202012Validator(schema)
    files = sorted((corpus / "vectors").glob("*.json"))
    assert len(files) == len(vectors)
    for path in files:
        validator.validate(json.loads(path.read_text()))
    broken = json.loads(files[0].read_text())
    broken["outputs"][next(iter(broken["outputs"]))]["exact"] = [[["1/0"]]]
    with pytest.raises(jsonschema.ValidationError):
        validator.validate(broken)


def test_manifest_hashes_match(corpus, vectors):
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    assert manifest["schema"] == "dqverify.vectors/1"
    listed = {entry["path"]: entry["sha256"] for entry in manifest["files"]}
    on_disk = {str(p.relative_to(corpus)) for p in corpus.rglob("*") if p.is_file()} - {"MANIFEST.json"}
    assert set(listed) == on_disk
    for name, digest in listed.items():
        assert hashlib.sha256((corpus / name).read_bytes()).hexdigest() == digest
    for vid in vectors:
        for ext in ("json", "mat", "npz"):
            assert f"vectors/{vid}.{ext}" in listed
    assert not list(corpus.rglob("*.tmp"))


def test_decimals_and_bounds(vectors):
    for v in vectors.values():
        for group in ("inputs", "outputs"):
            for name, value in v[group].items():
                decimals = np.asarray(value["decimal"], dtype=object).reshape(-1)
                for d in decimals:
                    digits = re.sub(r"[-.]|e.*$", "", d).lstrip("0")
                    assert len(digits) <= 50, (v["id"], name, d)
                if value["exact"] is None:
                    continue
                exact = np.asarray(value["exact"], dtype=object).reshape(-1)
                worst = max(abs(Fraction(d) - Fraction(e)) for d, e in zip(decimals, exact))
                assert worst <= Fraction(value["bound"]), (v["id"], name)
        tol = v["tolerance"]
        assert tol["absolute"] == pytest.approx(tol["c"] * tol["cond"] ** tol["cond_power"] * 2.0 ** -52 * tol["scale"])


def test_ball_output_encloses_the_exact_square(vectors):
    v = vectors["axyb-inconsistent-01"]
    value = v["outputs"]["residual_FR"]
    assert value["exact"] is None and 0 < value["bound"] < 1e-45
    r = Fraction(value["decimal"])
    square = Fraction(v["details"]["residual_FR_squared"])
    b = Fraction(value["bound"])
    assert (r - b) ** 2 <= square <= (r + b) ** 2


def test_exact_outputs_solve_the_equations(vectors):
    """Independent of the solvers: exact products recomputed from the stored rationals."""
    for vid in ("axyb-well-01", "axyb-ill-01", "axyb-rankdef-01", "axyb-hermitian-well-01"):
        v = vectors[vid]
        A, B, C = (DQMatrix(EXACT.asarray(oracle.reference_fractions(v["inputs"][k])), EXACT) for k in "ABC")
        X, Y = (DQMatrix(EXACT.asarray(oracle.reference_fractions(v["outputs"][k])), EXACT) for k in "XY")
        assert (A @ X - Y @ B).exactly_equals(C), vid
    v = vectors["dqsys-system-01"]
    A, B, C, D = (DQMatrix(EXACT.asarray(oracle.reference_fractions(v["inputs"][k])), EXACT) for k in "ABCD")
    X = DQMatrix(EXACT.asarray(oracle.reference_fractions(v["outputs"]["X"])), EXACT)
    assert (A @ X).exactly_equals(B) and (X @ C).exactly_equals(D)
    v = vectors["dq-eig-repeated-01"]
    eig = oracle.reference_fractions(v["outputs"]["eigenvalues"])
    assert eig[0, 0] == eig[0, 1] != eig[0, 2]


def test_mat_and_npz_equal_the_json(corpus, vectors):
    for vid, v in vectors.items():
        mat = scipy.io.loadmat(corpus / "vectors" / f"{vid}.mat")
        npz = np.load(corpus / "vectors" / f"{vid}.npz")
        assert str(mat["id"][0]) == vid
        for group in ("inputs", "outputs"):
            for name, value in v[group].items():
                ref = oracle.reference_array(value)
                assert np.array_equal(mat[name].reshape(ref.shape), ref), (vid, name)
                assert np.array_equal(npz[name].reshape(ref.shape), ref), (vid, name)
                if value["type"] in ("dq", "q"):
                    assert mat[name].shape == ref.shape == (8 if value["type"] == "dq" else 4, *value["shape"])
                if value["exact"] is not None:
                    cells = mat[f"{name}_exact"]
                    strings = [str(np.asarray(c).reshape(-1)[0]) for c in cells.reshape(-1)]
                    wanted = [oracle.frac_str(f) for f in oracle.reference_fractions(value).reshape(-1)]
                    assert strings == wanted, (vid, name)
                    assert list(npz[f"{name}_exact"].reshape(-1)) == wanted


# --- grading -----------------------------------------------------------------------------------------
def test_our_float64_solvers_pass(corpus, ours, vectors):
    code, out, _ = run("verify", corpus, ours)
    assert code == 0, out
    assert verdicts(out) == {vid: "pass" for vid in vectors}
    assert out.strip().splitlines()[-1].startswith("verdict: PASS")


def test_mat_candidate_passes(corpus, vectors, tmp_path):
    candidate = tmp_path / "matcand"
    candidate.mkdir()
    for vid, v in vectors.items():
        answers = oracle.float64_answers(v)
        scipy.io.savemat(candidate / f"{vid}.mat", {k: np.asarray(a, float) for k, a in answers.items()})
    code, out, _ = run("verify", corpus, candidate)
    assert code == 0, out


def test_sign_flip_fails_exactly_that_vector(corpus, ours, vectors, tmp_path):
    candidate = copy_candidate(ours, tmp_path)

    def flip(outputs):
        X = np.asarray(outputs["X"], dtype=float)
        index = np.unravel_index(np.argmax(np.abs(X)), X.shape)
        X[index] = -X[index]
        outputs["X"] = X.tolist()

    edit_candidate(candidate, "axyb-well-01", flip)
    code, out, _ = run("verify", corpus, candidate)
    assert code == 1
    assert {vid for vid, r in verdicts(out).items() if r == "FAIL"} == {"axyb-well-01"}
    assert "verdict: FAIL (1 of" in out


@pytest.mark.parametrize("mistake", ["transpose-instead-of-H", "psi-transposed-pattern"])
def test_wrong_conjugation_fails_exactly_the_products(corpus, ours, vectors, tmp_path, mistake):
    candidate = copy_candidate(ours, tmp_path)
    products = {vid for vid, v in vectors.items() if v["family"] == "products"}
    for vid in products:
        v = vectors[vid]
        X = oracle.reference_array(v["inputs"]["X"])

        def edit(outputs, X=X, v=v):
            if mistake == "transpose-instead-of-H":
                XT = np.transpose(X, (0, 2, 1))                        # X^T: no conjugation
                outputs["XH"] = np.transpose(XT, (1, 2, 0)).tolist()
            else:
                key = "psi_X" if "psi_X" in v["outputs"] else "R_X"
                outputs[key] = oracle.transposed_psi(X).tolist()

        edit_candidate(candidate, vid, edit)
    code, out, _ = run("verify", corpus, candidate)
    assert code == 1
    assert {vid for vid, r in verdicts(out).items() if r == "FAIL"} == products


def test_non_minimal_norm_solution_fails(corpus, ours, vectors, tmp_path):
    vid = "axyb-rankdef-01"
    v = vectors[vid]
    A, B, C = (DQMatrix(EXACT.asarray(oracle.reference_fractions(v["inputs"][k])), EXACT) for k in "ABC")
    M = brute_force_matrix(A, B)                                   # exact, column by column from the map
    projector = EXACT.identity(M.shape[1]) - EXACT.matmul(EXACT.pinv(M), M)   # onto the null space of M
    assert not (EXACT.matmul(M, projector) != 0).any()
    column = np.asarray(projector[:, 0], dtype=object)
    assert any(c != 0 for c in column)
    direction = np.array([[float(Fraction(int(c.p), int(c.q)))] for c in column])
    direction /= np.max(np.abs(direction))
    m, n = A.shape
    p = B.shape[1]
    answers = oracle.float64_answers(v)
    z = np.concatenate([answers["X"].reshape(-1, 1), answers["Y"].reshape(-1, 1)]) + direction
    X, Y = unknowns_from_vector(z, n, p, m, FLOAT64)
    Cf = C.to_tier(FLOAT64)
    assert FLOAT64.max_abs((A.to_tier(FLOAT64) @ X - Y @ B.to_tier(FLOAT64) - Cf).data) < 1e-10   # still solves
    assert X.norm_FR() ** 2 + Y.norm_FR() ** 2 > float(np.sum(answers["X"] ** 2) + np.sum(answers["Y"] ** 2))
    candidate = copy_candidate(ours, tmp_path)

    def edit(outputs):
        outputs["X"] = np.transpose(np.asarray(X.data, float), (1, 2, 0)).tolist()
        outputs["Y"] = np.transpose(np.asarray(Y.data, float), (1, 2, 0)).tolist()

    edit_candidate(candidate, vid, edit)
    code, out, _ = run("verify", corpus, candidate)
    assert code == 1
    assert {k for k, r in verdicts(out).items() if r == "FAIL"} == {vid}


def test_missing_candidate_file_fails(corpus, ours, tmp_path):
    candidate = copy_candidate(ours, tmp_path)
    (candidate / "vectors" / "dq-eig-n2-01.json").unlink()
    code, out, _ = run("verify", corpus, candidate)
    assert code == 1 and verdicts(out)["dq-eig-n2-01"] == "FAIL"


# --- bad input ---------------------------------------------------------------------------------------
def _one_line(code, err):
    assert code == 2
    lines = err.strip().splitlines()
    if len(lines) == 2 and lines[0].startswith("usage:"):     # argparse errors print the usage first
        lines = lines[1:]
    assert len(lines) == 1 and lines[0].startswith("dqverify: error:"), err
    assert "Traceback" not in err


def test_bad_verify_input_exit_2(corpus, ours, tmp_path):
    _one_line(*run("verify", tmp_path / "nope", ours)[::2])
    _one_line(*run("verify", corpus, tmp_path / "nope")[::2])
    candidate = copy_candidate(ours, tmp_path)
    (candidate / "vectors" / "axyb-well-01.json").write_text("{not json")
    _one_line(*run("verify", corpus, candidate)[::2])
    edit_candidate_ok = copy_candidate(ours, tmp_path / "b")
    edit_candidate(edit_candidate_ok, "axyb-well-01", lambda o: o.__setitem__("X", [[1, 2], [3]]))
    _one_line(*run("verify", corpus, edit_candidate_ok)[::2])
    tampered = tmp_path / "tampered"
    shutil.copytree(corpus, tampered)
    path = tampered / "vectors" / "axyb-well-01.json"
    path.write_text(path.read_text().replace('"-', '"', 1))
    _one_line(*run("verify", tampered, ours)[::2])


def test_bad_export_input_exit_2(tmp_path):
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    _one_line(*run("export", other)[::2])
    assert sorted(p.name for p in other.iterdir()) == ["notes.txt"]
    _one_line(*run("export", tmp_path / "x", "--families", "nonsense")[::2])
    _one_line(*run("export", tmp_path / "y", "--seed", "abc")[::2])


def test_reexport_over_an_older_corpus(tmp_path):
    directory = tmp_path / "c"
    assert run("export", directory, "--families", "products,dq-eig")[0] == 0
    assert run("export", directory, "--families", "products")[0] == 0
    manifest = json.loads((directory / "MANIFEST.json").read_text())
    assert all(vid.startswith("products-") for vid in manifest["vectors"])
    assert not list((directory / "vectors").glob("dq-eig-*"))


def test_subprocess_bad_input_one_line(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "dqverify", "oracle", "verify", str(tmp_path / "none"), str(tmp_path)],
                          cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
