"""A wheel that works: built from this checkout, installed into a fresh virtual environment
outside it, it provides one top-level import name and a working ``dqverify`` command.

The fresh environment gets the test environment's third-party packages as a plain path entry
(a ``.pth`` line, so the editable install's finder there never runs) and installs the wheel with
``--no-deps --no-index``: the network is not needed, and ``dqverify`` can only come from the wheel.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(argv, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in argv], capture_output=True, text=True, timeout=900, **kwargs)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    # build from a copy, so the checkout gets no build/ or egg-info litter
    source = out / "source"
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(".venv", ".git", "build", "*.egg-info", "__pycache__",
                                                              ".hypothesis", ".pytest_cache"))
    build = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-w", out, source],
                 cwd=out)
    assert build.returncode == 0, build.stderr[-3000:]
    noise = [line for line in (build.stdout + build.stderr).splitlines() if "eprecat" in line]
    assert not noise, "deprecation warnings while building:\n" + "\n".join(noise)
    wheels = sorted(out.glob("dqverify-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


def test_the_wheel_has_one_top_level_package(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    top = {name.split("/")[0] for name in names if not name.split("/")[0].endswith(".dist-info")}
    assert top == {"dqverify"}, top
    assert "dqverify/reports/templates/report.html.j2" in names
    assert "dqverify/examples/axyb-ex4.2.txt" in names
    assert "dqverify/cli/main.py" in names
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "dqverify = dqverify.cli.main:main" in zipfile.ZipFile(wheel).read(entry).decode()


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory) -> Path:
    home = tmp_path_factory.mktemp("venv")
    env_dir = home / "env"
    assert _run([sys.executable, "-m", "venv", "--without-pip", env_dir]).returncode == 0
    python = env_dir / "bin" / "python"
    site = Path(_run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip())
    deps = [p for p in map(Path, sys.path) if p.name == "site-packages" and p.is_dir()]
    (site / "test-dependencies.pth").write_text("".join(f"{p}\n" for p in deps))
    install = _run([python, "-m", "pip", "install", "--no-deps", "--no-index", wheel], cwd=home)
    assert install.returncode == 0, install.stderr[-3000:]
    assert "eprecat" not in install.stdout + install.stderr
    return env_dir


def _clean_env() -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    env["PYTHONNOUSERSITE"] = "1"
    return env


def test_the_installed_package_is_the_wheel_not_the_checkout(venv, tmp_path):
    python = venv / "bin" / "python"
    code = ("import dqverify, dqverify.numeric, dqverify.proofs, json; "
            "print(json.dumps([dqverify.__file__, dqverify.numeric.__file__, dqverify.proofs.__file__]))")
    # the test environment has the checkout installed in editable mode; the fresh venv must not see it
    out = _run([python, "-I", "-c", code], cwd=tmp_path, env=_clean_env())
    if out.returncode == 0 and str(ROOT) in out.stdout:
        pytest.fail(f"the fresh venv imports the checkout: {out.stdout}")
    assert out.returncode == 0, out.stderr[-2000:]
    for path in json.loads(out.stdout):
        assert str(venv) in path, path


def test_check_quick_axyb_from_the_wheel(venv, tmp_path):
    results = tmp_path / "results.json"
    out = _run([venv / "bin" / "dqverify", "check", "--quick", "--paper", "axyb", "--no-progress", "--json", results],
               cwd=tmp_path, env=_clean_env())
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    document = json.loads(results.read_text())
    assert document["schema"] == "dqverify.results/1"
    assert {c["id"].split(":")[0] for c in document["claims"]} == {"axyb"}
    assert all(c["verdict"] == c["expected"] for c in document["claims"])


def test_python_api_from_the_wheel(venv, tmp_path):
    code = """
import dqverify
A = dqverify.DQMatrix.from_rows([[[1, 0, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0, 0]]])
B = dqverify.DQMatrix.from_rows([[[2, 0, 0, 0, 0, 0, 0, 0]], [[0, 0, 1, 0, 0, 1, 0, 0]]])
C = dqverify.DQMatrix.from_rows([[[1, 0, 1, 0, 0, 0, 0, 3]]])
s = dqverify.solve_axyb(A, B, C)
assert s.consistent and A @ s.X - s.Y @ B == C
run = dqverify.check(["axyb:def2.1"], quick=True)
assert [o.verdict.value for o in run.outcomes] == ["PROVED"]
print("ok")
"""
    out = _run([venv / "bin" / "python", "-c", code], cwd=tmp_path, env=_clean_env())
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-3000:]
