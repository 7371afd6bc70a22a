"""Issue #18: ``oracle verify --families / --vectors`` grade part of a corpus, with a summary per family."""
from __future__ import annotations

import io
import re
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from dqverify.cli.main import main as cli_main


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli_main(["oracle", *[str(a) for a in argv]])
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("select") / "corpus"
    assert run("export", directory, "--families", "axyb,products,qrank-pinv")[0] == 0
    return directory


@pytest.fixture(scope="module")
def only_axyb(corpus, tmp_path_factory) -> Path:
    """A candidate for the axyb family only (the others have no file)."""
    full = tmp_path_factory.mktemp("select") / "full"
    assert run("solve", corpus, full)[0] == 0
    for path in (full / "vectors").glob("*.json"):
        if not path.name.startswith("axyb-"):
            path.unlink()
    return full


def graded(out: str) -> dict[str, str]:
    return {m.group(2): m.group(1) for m in re.finditer(r"^\[(pass|FAIL)\] (\S+):", out, re.M)}


def test_whole_corpus_fails_for_missing_families(corpus, only_axyb):
    code, out, _ = run("verify", corpus, only_axyb)
    assert code == 1 and "no candidate file" in out
    assert "family axyb: 4 of 4 passed" in out and "family products: 0 of 3 passed" in out


def test_one_family_grades_only_it(corpus, only_axyb):
    code, out, _ = run("verify", corpus, only_axyb, "--families", "axyb")
    assert code == 0, out
    assert set(graded(out)) == {"axyb-well-01", "axyb-ill-01", "axyb-rankdef-01", "axyb-inconsistent-01"}
    assert "no candidate file" not in out
    assert "family axyb: 4 of 4 passed" in out and "family products" not in out
    assert out.strip().splitlines()[-1] == "verdict: PASS (all 4 vectors)"


def test_vectors_and_union(corpus, only_axyb):
    code, out, _ = run("verify", corpus, only_axyb, "--vectors", "axyb-well-01,axyb-ill-01")
    assert code == 0 and set(graded(out)) == {"axyb-well-01", "axyb-ill-01"}
    code, out, _ = run("verify", corpus, only_axyb, "--families", "axyb", "--vectors", "products-dq-square-01")
    assert code == 1 and graded(out)["products-dq-square-01"] == "FAIL" and len(graded(out)) == 5
    assert "family products: 0 of 1 passed" in out


@pytest.mark.parametrize("args", [("--families", "nonsense"), ("--families", "dq-eig"), ("--vectors", "axyb-nope-01")])
def test_unknown_selection_is_one_line_exit_2(corpus, only_axyb, args):
    code, out, err = run("verify", corpus, only_axyb, *args)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith("dqverify: error:")
