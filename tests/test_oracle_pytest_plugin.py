"""Issue #18: the pytest plugin (``pytest --dqverify-oracle=MODULE``), run in a subprocess.

A deliberately wrong solver (the README-only solver of ``tests/oracle_readme_solver.py`` with
XZ computed as ZX, and one sign flipped in axyb-well-01) fails exactly those vectors, each as its
own test; the right solver passes every one.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent

WRONG = '''
import numpy as np
import oracle_readme_solver as right


def _json(kind, a):
    return int(a) if kind == "int" else np.asarray(a, dtype=float).tolist()


def solve(vector):
    answers = right.solve(vector)
    if vector["operation"] == "products":
        X, Z = (right.value(vector["inputs"][k]) for k in "XZ")
        if X.shape[1] == Z.shape[0] and Z.shape[1] == X.shape[0]:
            answers["XZ"] = right.mul(Z, X)[: X.shape[0], : Z.shape[1]]    # quaternions do not commute
        else:
            answers["XZ"] = -answers["XZ"]
    if vector["id"] == "axyb-well-01":
        answers["X"] = -answers["X"]
    return {k: _json(vector["outputs"][k]["type"], a) for k, a in answers.items()}
'''

RIGHT = '''
import numpy as np
import oracle_readme_solver as right


def solve(vector):
    out = right.solve(vector)
    return {k: (int(a) if vector["outputs"][k]["type"] == "int" else np.asarray(a, float).tolist()) for k, a in out.items()}
'''


def _pytest(tmp_path: Path, module: str, *extra: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-q", "-rf",
                           f"--dqverify-oracle={module}", "--dqverify-families=axyb,products", *extra],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)


@pytest.fixture()
def workdir(tmp_path: Path) -> Path:
    shutil.copy(HERE / "oracle_readme_solver.py", tmp_path / "oracle_readme_solver.py")
    (tmp_path / "wrong_solver.py").write_text(WRONG)
    (tmp_path / "right_solver.py").write_text(RIGHT)
    return tmp_path


def test_wrong_solver_shows_the_failing_vectors(workdir):
    proc = _pytest(workdir, "wrong_solver")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    failed = {line.split()[1] for line in proc.stdout.splitlines() if line.startswith("FAILED ")}
    assert failed == {"dqverify-oracle::axyb-well-01", "dqverify-oracle::products-dq-square-01",
                      "dqverify-oracle::products-dq-rect-01", "dqverify-oracle::products-q-rect-01"}, proc.stdout
    assert "4 failed, 3 passed" in proc.stdout
    assert "XZ err" in proc.stdout and "> tol" in proc.stdout


def test_right_solver_passes_every_vector(workdir):
    proc = _pytest(workdir, "right_solver")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "7 passed" in proc.stdout


def test_bad_module_is_a_usage_error(workdir):
    proc = _pytest(workdir, "no_such_solver_module")
    assert proc.returncode == 4 and "cannot import 'no_such_solver_module'" in proc.stderr
