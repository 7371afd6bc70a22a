"""Issue #18: the larger axyb vectors (``oracle export --large``), tested at n = 16 (and 8).

The generator's answers are exact (Hermitian) or ball-enclosed (general) through an exact unitary
change of coordinates; here they are re-checked in float64 against the stored inputs, graded
against dqverify's structured solver, and a perturbation just beyond the size-stratified
tolerance fails.
"""
from __future__ import annotations

import io
import json
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from dqverify.cli.main import main as cli_main
from dqverify.numeric import oracle
from dqverify.numeric.axyb_structured import solve_axyb_structured
from dqverify.numeric.matrices import DQMatrix
from dqverify.numeric.tiers import FLOAT64


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli_main(["oracle", *[str(a) for a in argv]])
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("large") / "corpus"
    code, _, err = run("export", directory, "--families", "axyb", "--large", "16")
    assert code == 0, err
    return directory


def _dq(value):
    return DQMatrix(oracle.reference_array(value), FLOAT64)


def test_large_vector_is_listed_and_documented(corpus):
    manifest = json.loads((corpus / "MANIFEST.json").read_text())
    assert "axyb-n16-01" in manifest["vectors"] and manifest["large"] == [16]
    v = json.loads((corpus / "vectors" / "axyb-n16-01.json").read_text())
    assert v["inputs"]["A"]["shape"] == [16, 16] and v["outputs"]["X"]["exact"] is None
    assert 0 < v["outputs"]["X"]["bound"] < 1e-40
    assert v["tolerance"]["c"] == 64 * 16 and "size-stratified" in v["tolerance"]["note"]
    A, B, C, X, Y = (_dq(v[g][k]) for g, k in [("inputs", "A"), ("inputs", "B"), ("inputs", "C"),
                                                 ("outputs", "X"), ("outputs", "Y")])
    assert FLOAT64.max_abs((A @ X - Y @ B - C).data) < 1e-10


def test_structured_solver_passes_and_a_perturbation_fails(corpus, tmp_path):
    out = tmp_path / "ours"
    assert run("solve", corpus, out)[0] == 0
    code, text, _ = run("verify", corpus, out, "--vectors", "axyb-n16-01")
    assert code == 0, text
    path = out / "vectors" / "axyb-n16-01.json"
    document = json.loads(path.read_text())
    v = json.loads((corpus / "vectors" / "axyb-n16-01.json").read_text())
    X = np.asarray(document["outputs"]["X"])
    X[0, 0, 0] += 1.02 * v["tolerance"]["absolute"] + 1e-13
    document["outputs"]["X"] = X.tolist()
    path.write_text(json.dumps(document))
    code, text, _ = run("verify", corpus, out, "--vectors", "axyb-n16-01")
    assert code == 1


def test_minimal_norm_beats_another_solution(corpus):
    """The stored answer is minimal: adding a solution of the homogeneous system only grows the norm."""
    v = json.loads((corpus / "vectors" / "axyb-n16-01.json").read_text())
    A, B = _dq(v["inputs"]["A"]), _dq(v["inputs"]["B"])
    X, Y = _dq(v["outputs"]["X"]), _dq(v["outputs"]["Y"])
    sol = solve_axyb_structured(A, B, _dq(v["inputs"]["C"]))
    assert FLOAT64.max_abs((sol.X - X).data) < 1e-9
    W = DQMatrix(np.random.default_rng(0).standard_normal((8, 16, 16)), FLOAT64)
    X2, Y2 = X + W @ B, Y + A @ W                      # A(X + W B) - (Y + A W) B = A X - Y B
    assert X2.norm_FR() ** 2 + Y2.norm_FR() ** 2 > X.norm_FR() ** 2 + Y.norm_FR() ** 2


def test_large_hermitian_is_exact_and_the_structured_solver_passes():
    v = oracle.build_family("axyb-hermitian", 0, large=(8,))[-1]
    assert v["id"] == "axyb-hermitian-n8-01" and v["outputs"]["X"]["exact"] is not None
    A, B, C = (DQMatrix(oracle.reference_array(v["inputs"][k]), FLOAT64) for k in "ABC")
    sol = solve_axyb_structured(A, B, C, hermitian=True)
    grade = oracle.grade_vector(v, {"X": np.asarray(sol.X.data), "Y": np.asarray(sol.Y.data)})
    assert grade["passed"], grade


def test_large_sizes_out_of_range_exit_2(tmp_path):
    code, _, err = run("export", tmp_path / "c", "--large", "65")
    assert code == 2 and len(err.strip().splitlines()) == 1
    code, _, err = run("export", tmp_path / "c", "--large", "x")
    assert code == 2 and len(err.strip().splitlines()) == 1
