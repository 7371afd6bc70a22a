"""``bench/axyb.py --quick``: the benchmark runs end to end and writes a well-formed results file.

Speed targets are judged by ``make bench`` on an idle machine, never here: this test checks
only that every requested measurement ran and that each target got a verdict.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_quick_bench_writes_results_and_plot(tmp_path):
    out = subprocess.run([sys.executable, "bench/axyb.py", "--quick", "--skip-check", "--out", str(tmp_path)],
                         cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    document = json.loads((tmp_path / "results.json").read_text())
    assert document["schema"] == "dqverify.axyb-bench/1"
    assert (tmp_path / "axyb.png").stat().st_size > 10_000
    assert all(record["status"] == "ok" for record in document["measurements"])
    verdicts = {target["id"]: target["verdict"] for target in document["targets"]}
    assert len(verdicts) == 10 and set(verdicts.values()) <= {"PASS", "FAIL", "SKIPPED"}
    assert verdicts["command64"] == "SKIPPED" and verdicts["command8"] in ("PASS", "FAIL")   # row 7, issue #20
    assert verdicts["speedup16"] == "SKIPPED"              # n = 16 is not part of --quick
    rows = document["comparisons"]["dense_vs_structured_rows"]
    assert rows and all(row["rel_difference"] <= 1e-10 for row in rows)
    assert "targets" in out.stdout
