"""Issue #18: an outsider can pass the corpus from its README alone.

``tests/oracle_readme_solver.py`` implements every family from the definitions the exported README
prints (numpy only, brute force); its answers, written as a candidate, pass ``oracle verify``.  The
README itself is checked to define what that solver needs: the F^R-norm, every output of every
family with its kind (norm or matrix), and a worked example per family.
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

from . import oracle_readme_solver as outsider


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli_main(["oracle", *[str(a) for a in argv]])
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("readme") / "corpus"
    code, _, err = run("export", directory)
    assert code == 0, err
    return directory


def test_readme_defines_what_an_outsider_needs(corpus):
    text = (corpus / "README.md").read_text()
    assert "**The F^R-norm.**" in text and "||X||_FR = sqrt(" in text
    for family, doc in oracle.FAMILY_DOCS.items():
        assert f"### `{family}`" in text
        section = text.split(f"### `{family}`")[1].split("\n### ")[0]
        assert "Worked example, `vectors/" in section and "Expected outputs:" in section
        for name, (kind, _) in doc["outputs"].items():
            assert f"| `{name}` | {kind} |" in section, (family, name)
    assert "| `residual_FR` | norm |" in text and "NOT its square" in text
    for path in (corpus / "vectors").glob("*.json"):
        v = json.loads(path.read_text())
        for name in v["outputs"]:
            assert name in oracle.FAMILY_DOCS[v["family"]]["outputs"], (v["id"], name)


def _layout(kind: str, array: np.ndarray):
    if kind == "int":
        return int(array)
    return np.asarray(array, dtype=float).tolist()


def test_outsider_solver_from_the_readme_passes(corpus, tmp_path):
    candidate = tmp_path / "outsider"
    candidate.mkdir()
    for path in sorted((corpus / "vectors").glob("*.json")):
        vector = json.loads(path.read_text())
        answers = outsider.solve(vector)
        outputs = {k: _layout(vector["outputs"][k]["type"], a) for k, a in answers.items()}
        (candidate / path.name).write_text(json.dumps({"outputs": outputs}))
    code, out, _ = run("verify", corpus, candidate)
    assert code == 0, out
    assert "verdict: PASS" in out


def test_outsider_squared_residual_fails(corpus, tmp_path):
    """Reporting ``residual_FR`` squared (the README says: the norm) fails exactly those vectors."""
    candidate = tmp_path / "squared"
    candidate.mkdir()
    wrong = set()
    for path in sorted((corpus / "vectors").glob("axyb*.json")):
        vector = json.loads(path.read_text())
        answers = outsider.solve(vector)
        if "residual_FR" in answers:
            answers["residual_FR"] = answers["residual_FR"] ** 2
            wrong.add(vector["id"])
        outputs = {k: _layout(vector["outputs"][k]["type"], a) for k, a in answers.items()}
        (candidate / path.name).write_text(json.dumps({"outputs": outputs}))
    code, out, _ = run("verify", corpus, candidate, "--families", "axyb,axyb-hermitian")
    assert code == 1
    failed = {line.split()[1].rstrip(":") for line in out.splitlines() if line.startswith("[FAIL]")}
    assert failed == wrong and len(wrong) == 2
