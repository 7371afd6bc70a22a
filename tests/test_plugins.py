"""Paper plugins (issue #16): the example paper installed through its entry point, papers loaded
with ``--papers-from`` from outside the repository, broken plugins, the authoring API and the
claim manifest.

The example (``examples/plugin-paper``) is installed into a temporary target directory with pip
(no network, no build isolation), never into the virtual environment, so the other tests keep
seeing the three built-in papers only.
"""
from __future__ import annotations

import ast
import importlib
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from dqverify.cli.main import main as cli_main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "plugin-paper"
EXAMPLE_FILE = EXAMPLE / "dqverify_roth" / "paper.py"
EXPECTED = {"roth:lem1": "PROVED", "roth:thm1": "CONFIRMED", "roth:thm2": "REFUTED", "roth:thm2/corrected": "CONFIRMED"}


def _env(**extra) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DQVERIFY_NO_PLUGINS")}
    env.update(extra)
    return env


#: Runs several ``dqverify`` command lines in one interpreter (one start-up), printing their exit codes.
_SEVERAL = """
import json, sys
from dqverify.cli.main import main
codes = [main(argv) for argv in json.loads(sys.argv[1])]
print("EXIT CODES " + json.dumps(codes))
"""


def _several(*argvs, cwd=None, **env):
    """Exit codes and output of the command lines ``argvs``, run in one fresh interpreter in ``cwd``."""
    out = subprocess.run([sys.executable, "-c", _SEVERAL, json.dumps([list(a) for a in argvs])], capture_output=True,
                         text=True, timeout=600, cwd=cwd, env=_env(**env))
    marker = [line for line in out.stdout.splitlines() if line.startswith("EXIT CODES ")]
    assert marker, out.stdout + out.stderr
    return json.loads(marker[-1][len("EXIT CODES "):]), out


def _errors(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.startswith("dqverify: error")]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The example paper, installed (with its entry point) into a temporary site directory."""
    base = tmp_path_factory.mktemp("plugin")
    source = base / "src"
    shutil.copytree(EXAMPLE, source, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    site = base / "site"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
                           "--no-index", "--target", str(site), str(source)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (site / "dqverify_roth" / "paper.py").is_file()
    return site


def test_the_installed_example_checks_reports_baselines_and_replays(installed, tmp_path):
    """Found through the entry point alone: check (with mutants), baseline, replay, list and report."""
    results = tmp_path / "results.json"
    env = {"PYTHONPATH": str(installed)}
    codes, out = _several(["check", "--paper", "roth", "--quick", "--mutants", "--no-progress", "--output", str(results)],
                          ["check", "--paper", "roth", "--quick", "--no-progress", "--baseline", str(results)],
                          ["check", "--claim", "roth:thm2", "--replay", str(results)],
                          cwd=tmp_path, **env)
    assert codes == [0, 0, 0], out.stdout + out.stderr
    document = json.loads(results.read_text())
    assert {c["id"]: c["verdict"] for c in document["claims"]} == EXPECTED
    assert document["papers"]["roth"]["source"].startswith("entry point roth = dqverify_roth")
    assert document["mutation"]["per_paper"]["roth"] == {"declared": 1, "killed": 1, "score": 1.0}
    refuted = next(c for c in document["claims"] if c["id"] == "roth:thm2")
    assert refuted["counterexample"]["seed"] and refuted["severity"] == "substantive"
    assert refuted["source"]["lines"] == [19, 22]
    assert document["summary"]["severity"]["roth"]["substantive"] == 1
    assert "4 unchanged, 0 changed" in out.stdout                      # the baseline
    assert "REPRODUCED" in out.stdout                                   # the replay

    report = tmp_path / "report"
    assert cli_main(["report", "--results", str(results), "--output", str(report), "--format", "html,tex"]) == 0
    html = (report / "report.html").read_text()
    assert "roth:thm2" in html and "W. E. Roth" in html          # the plugin's title heads its section
    assert "roth:thm2" in (report / "report.tex").read_text()


def test_installed_plugins_can_be_switched_off(installed, monkeypatch, capsys):
    monkeypatch.syspath_prepend(str(installed))
    importlib.invalidate_caches()
    monkeypatch.setenv("DQVERIFY_NO_PLUGINS", "1")
    assert cli_main(["list", "--paper", "roth"]) == 2
    assert "unknown paper 'roth'" in capsys.readouterr().err
    assert "dqverify_roth" not in sys.modules


def test_a_changed_plugin_verdict_fails_the_baseline(tmp_path, monkeypatch, capsys):
    """--baseline on a plugin paper: a claim whose verdict moved exits 1 and is named."""
    results = tmp_path / "base.json"
    assert cli_main(["check", "--papers-from", str(EXAMPLE_FILE), "--claim", "roth:thm2", "--quick",
                     "--no-progress", "--output", str(results)]) == 0
    document = json.loads(results.read_text())
    document["claims"][0]["verdict"] = "CONFIRMED"
    results.write_text(json.dumps(document))
    capsys.readouterr()
    assert cli_main(["check", "--papers-from", str(EXAMPLE_FILE), "--claim", "roth:thm2", "--quick",
                     "--no-progress", "--baseline", str(results)]) == 1
    assert "roth:thm2" in capsys.readouterr().out


def _tutorial_paper() -> str:
    """The ``claims.py`` of the README's tutorial ("Checking a paper of your own"), as printed there."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    after = text.split("<!-- tutorial: claims.py -->", 1)[1]
    return after.split("```python\n", 1)[1].split("```", 1)[0]


OUTSIDE = _tutorial_paper()


def test_a_paper_outside_the_repository_is_checked_with_papers_from(tmp_path):
    paper = tmp_path / "that" / "dir"
    paper.mkdir(parents=True)
    (paper / "claims.py").write_text(OUTSIDE)
    tree = ast.parse(OUTSIDE)
    imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names} | \
               {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert imported == {"dqverify"}, imported
    codes, out = _several(["check", "--papers-from", "that/dir/claims.py", "--paper", "mine", "--quick",
                           "--no-progress", "--output", "r.json"],
                          ["check", "--papers-from", "that/dir/claims.py", "--claim", "mine:lem2", "--replay", "r.json"],
                          cwd=tmp_path)
    assert codes == [0, 0] and "REPRODUCED" in out.stdout, out.stdout + out.stderr
    claims = json.loads((tmp_path / "r.json").read_text())["claims"]
    assert {c["id"]: c["verdict"] for c in claims} == {"mine:lem1": "CONFIRMED", "mine:lem2": "REFUTED"}


BROKEN = {
    "import": ("import no_such_module_for_dqverify\n", "cannot be loaded: ModuleNotFoundError"),
    "syntax": ("KEY = 'syn'\ndef claims(:\n", "SyntaxError"),
    "raises": ("KEY = 'raises'\ndef claims():\n    raise RuntimeError('boom\\nmore')\n", "claims() raised RuntimeError: boom"),
    "exits": ("import sys\nsys.exit(3)\n", "SystemExit"),
    "no-key": ("def claims():\n    return []\n", "defines no paper KEY"),
    "bad-id": ("from dqverify import authoring as dq\nKEY = 'badid'\ndef claims():\n"
               "    return [dq.Claim('badid:Theorem 1', 't', 's', dq.Verdict.NOT_CHECKED, pending='later')]\n",
               "bad claim id 'badid:Theorem 1'"),
    "builtin-key": ("KEY = 'axyb'\ndef claims():\n    return []\n", "already taken by the built-in paper axyb"),
    "builtin-id": ("from dqverify import authoring as dq\nKEY = 'axyb-copy'\ndef claims():\n"
                   "    return [dq.Claim('axyb:thm2.2', 't', 's', dq.Verdict.NOT_CHECKED, pending='x')]\n",
                   "bad claim id 'axyb:thm2.2'"),
    "roth-again": ("from dqverify import authoring as dq\nKEY = 'roth'\ndef claims():\n    return []\n",
                   "already taken by file"),
    "dangling": ("from dqverify import authoring as dq\nKEY = 'dang'\ndef claims():\n"
                 "    return [dq.Claim('dang:thm1', 't', 's', dq.Verdict.NOT_CHECKED, uses=('dang:lem9',), pending='x')]\n",
                 "dang:thm1 refers to the unknown claim dang:lem9"),
    "numbered": ("from dqverify import authoring as dq\nKEY = 'numb'\nNUMBERED_STATEMENTS = ('thm1', 'thm2')\n"
                 "def claims():\n    return [dq.Claim('numb:thm1', 't', 's', dq.Verdict.NOT_CHECKED, pending='x')]\n",
                 "numbered statement(s) without a claim: thm2"),
}


@pytest.mark.parametrize("name", sorted(BROKEN))
def test_a_broken_plugin_is_one_line_and_exit_2_and_hides_nothing(name, tmp_path, capsys):
    text, message = BROKEN[name]
    broken = tmp_path / f"{name}.py"
    broken.write_text(text)
    code = cli_main(["list", "--papers-from", str(EXAMPLE_FILE), "--papers-from", str(broken)])
    captured = capsys.readouterr()
    assert code == 2
    lines = _errors(captured.err)
    assert len(lines) == 1, captured.err
    assert str(broken) in lines[0] and message in lines[0], lines[0]
    assert "Traceback" not in captured.err
    assert "roth:thm2/corrected" in captured.out and "axyb:thm2.2" in captured.out     # the others are listed


def test_a_broken_plugin_does_not_hide_the_results_of_the_others(tmp_path, capsys):
    broken = tmp_path / "broken.py"
    broken.write_text("KEY = 'broken'\ndef claims():\n    raise ValueError('no claims today')\n")
    missing = tmp_path / "missing.py"
    results = tmp_path / "r.json"
    code = cli_main(["check", "--papers-from", str(broken), "--papers-from", str(missing), "--papers-from",
                     str(EXAMPLE_FILE), "--paper", "roth", "--quick", "--no-progress", "--output", str(results)])
    captured = capsys.readouterr()
    assert code == 2
    lines = _errors(captured.err)
    assert len(lines) == 2 and "no claims today" in lines[0] and "no such file" in lines[1], captured.err
    assert {c["id"]: c["verdict"] for c in json.loads(results.read_text())["claims"]} == EXPECTED


def test_paper_keys_are_checked_after_the_plugins_load(capsys):
    assert cli_main(["list", "--paper", "roth", "--papers-from", str(EXAMPLE_FILE)]) == 0
    assert "roth:lem1" in capsys.readouterr().out
    assert cli_main(["list", "--paper", "nosuch"]) == 2
    assert _errors(capsys.readouterr().err) == [
        "dqverify: error: unknown paper 'nosuch'; the papers are axyb, dqsys, sdqo (--papers-from FILE loads "
        "another; see `dqverify list --help`)"]


def test_papers_from_a_dotted_module_and_a_package_directory(tmp_path, monkeypatch, capsys):
    package = tmp_path / "pkgpaper"
    package.mkdir()
    (package / "__init__.py").write_text("from .statements import KEY, claims\n")
    (package / "statements.py").write_text(
        "from dqverify import authoring as dq\nKEY = 'pkg'\n"
        "def claims():\n    return [dq.Claim('pkg:def1', 't', 's', dq.Verdict.NOT_CHECKED, pending='later')]\n")
    assert cli_main(["list", "--papers-from", str(package)]) == 0
    assert "pkg:def1" in capsys.readouterr().out
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        assert cli_main(["list", "--papers-from", "pkgpaper", "--paper", "pkg"]) == 0
        assert "pkg:def1" in capsys.readouterr().out
    finally:
        for name in [m for m in sys.modules if m == "pkgpaper" or m.startswith("pkgpaper.")]:
            del sys.modules[name]


def test_the_help_says_that_a_plugin_runs_code(capsys):
    for command in ("check", "report", "list"):
        assert cli_main([command, "--help"]) == 0
        text = " ".join(capsys.readouterr().out.split())
        assert "--papers-from" in text and "runs its code" in text and "dqverify.papers" in text, command


def test_the_manifest_follows_its_schema_and_names_each_check(tmp_path, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    target = tmp_path / "manifest.json"
    assert cli_main(["list", "--papers-from", str(EXAMPLE_FILE), "--json", str(target)]) == 0
    manifest = json.loads(target.read_text())
    schema = json.loads((ROOT / "docs" / "claims-manifest.schema.json").read_text())
    jsonschema.Draft202012Validator(schema).validate(manifest)
    by_id = {c["id"]: c for c in manifest["claims"]}
    assert {"axyb:thm3.5", "roth:thm2"} <= set(by_id)
    assert by_id["roth:thm2"]["checks"][0]["function"].endswith(":_thm2_sample")
    assert by_id["roth:thm1"]["source"] == {"page": None, "equation": "Theorem 1", "lines": [14, 17], "file": "paper.md",
                                            "quote": ""}
    assert by_id["axyb:thm3.5"]["source"]["quote"] and by_id["axyb:thm3.5"]["severity_reason"]
    assert by_id["roth:thm1"]["mutants"] == ["drop-b"]
    assert by_id["axyb:thm3.5"]["checks"][0]["function"].startswith("dqverify.proofs.papers.axyb.")
    roth = next(p for p in manifest["papers"] if p["key"] == "roth")
    assert roth["numbered_statements"] == ["lem1", "thm1", "thm2"] and roth["title"].startswith("W. E. Roth")
    assert cli_main(["list", "--papers-from", str(EXAMPLE_FILE), "--paper", "roth"]) == 0
    table = capsys.readouterr().out
    assert "paper.md, Theorem 2, lines 19-22 [substantive]" in " ".join(table.split()) or "lines 19-22" in table


def test_the_authoring_api_is_explicit_and_importable():
    import dqverify
    from dqverify import authoring

    assert authoring is dqverify.authoring and "authoring" in dqverify.__all__
    assert len(authoring.__all__) == len(set(authoring.__all__))
    for name in authoring.__all__:
        assert getattr(authoring, name) is not None, name
    for name in ("Claim", "Check", "CheckResult", "CheckContext", "Verdict", "Mutant", "sampled_check",
                 "symbolic_identity_check", "Tally", "solution_set", "low_rank_q", "random_hermitian",
                 "eta_hermitian", "quaternion_rank", "penrose_residuals", "is_hermitian", "DQMatrix", "EXACT",
                 "mp_tier", "check_paper", "Source", "SEVERITIES"):
        assert name in authoring.__all__, name


def test_the_example_uses_the_documented_api_only():
    """Every dqverify name the example uses is exported by dqverify or dqverify.authoring."""
    import dqverify
    from dqverify import authoring

    tree = ast.parse(EXAMPLE_FILE.read_text())
    modules = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names} | \
              {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert modules <= {"__future__", "sympy", "dqverify"}, modules
    used = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)
            and isinstance(n.value, ast.Name) and n.value.id == "dq"}
    assert used <= set(authoring.__all__), used - set(authoring.__all__)
    assert {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module == "dqverify"
            for a in n.names} <= set(dqverify.__all__)


def test_the_example_is_not_shipped_in_the_wheel():
    """``dqverify.examples`` ships its *.txt data only; the plugin folder is a project of its own."""
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert project["tool"]["setuptools"]["package-data"]["dqverify.examples"] == ["*.txt"]
    assert not any("plugin" in p or "roth" in p for p in project["tool"]["setuptools"]["packages"])
    assert project["tool"]["setuptools"].get("include-package-data") is False
    assert not (EXAMPLE / "__init__.py").exists()
    importlib.import_module("dqverify.examples")


def test_check_paper_reports_a_broken_paper_as_its_one_line():
    from dqverify import authoring
    from dqverify.proofs.registry import PluginError

    class Broken:
        KEY = "b"

        @staticmethod
        def claims():
            return [authoring.Claim("b:Lemma", "t", "s", authoring.Verdict.NOT_CHECKED, pending="x")]

    with pytest.raises(PluginError, match="bad claim id 'b:Lemma'"):
        authoring.check_paper(Broken)


def test_a_plugin_file_may_import_its_sibling_modules(tmp_path, capsys):
    (tmp_path / "helpers_for_dq_test.py").write_text("LABEL = 'thm7'\n")
    (tmp_path / "claims.py").write_text(textwrap.dedent("""
        from dqverify import authoring as dq
        from helpers_for_dq_test import LABEL
        KEY = "sib"
        def claims():
            return [dq.Claim("sib:" + LABEL, "t", "s", dq.Verdict.NOT_CHECKED, pending="later")]
    """))
    try:
        assert cli_main(["list", "--papers-from", str(tmp_path / "claims.py")]) == 0
        assert "sib:thm7" in capsys.readouterr().out
    finally:
        sys.modules.pop("helpers_for_dq_test", None)
        if str(tmp_path) in sys.path:
            sys.path.remove(str(tmp_path))
