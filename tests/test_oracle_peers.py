"""Issue #18: ``dqverify oracle peers`` grades public implementations like any candidate.

Expected findings (quatica 1.0.1): its Newton-Schulz pseudoinverses diverge to NaN on the
rank-deficient vectors, and its real-SVD path, which drops singular values below an absolute
1e-12, fails the well-scaled vector of condition 1e12.  DQ Robotics' exp/log pass every vector of
the decoupled convention and, in the power-series convention, pass where the two agree and are a
*convention difference* (not a failure) everywhere else.  OpenCV's calibrateRobotWorldHandEye
passes the AX = YB vectors.  A peer that is not installed is one line.
"""
from __future__ import annotations

import dataclasses
import io
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from dqverify.cli import oracle_peers
from dqverify.cli.main import main as cli_main


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli_main(["oracle", *[str(a) for a in argv]])
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("peers") / "corpus"
    assert run("export", directory, "--families", "qrank-pinv,products,handeye,dq-exp-log")[0] == 0
    return directory


def _row(out: str, peer: str) -> str:
    return next(line for line in out.splitlines() if f"| {peer} (" in line)


def test_quatica_findings(corpus, tmp_path):
    pytest.importorskip("quatica")
    report = tmp_path / "peers.md"
    code, out, _ = run("peers", corpus, "--peers", "quatica-newton-schulz-3,quatica-real-svd,quatica-rank",
                       "--output", report)
    assert code == 0
    ns3 = _row(out, "quatica-newton-schulz-3")
    assert "`qrank-pinv-rankdef-01`: NaN" in ns3 and "qrank-pinv-rankdef-02 (NaN)" in ns3
    svd = _row(out, "quatica-real-svd")
    assert "5 of 6" in svd and "`qrank-pinv-cond1e12-01`" in svd
    assert "--peers quatica-real-svd --vectors qrank-pinv-cond1e12-01" in svd
    # the reproducer starts from nothing: the family's export at the corpus's seed, then the grading
    assert ("`dqverify oracle export corpus --families qrank-pinv --seed 0 && dqverify oracle peers corpus "
            "--peers quatica-real-svd --vectors qrank-pinv-cond1e12-01`") in svd
    assert _cells(out, "quatica-real-svd")[5].endswith("× tol)")        # worst error, relative to the tolerance
    assert "6 of 6" in _row(out, "quatica-rank")
    assert report.read_text().startswith("## Peer implementations graded by the oracle")


def test_dqrobotics_and_opencv_pass(corpus):
    pytest.importorskip("dqrobotics")
    pytest.importorskip("cv2")
    code, out, _ = run("peers", corpus, "--peers", "dqrobotics-products,opencv-tsai")
    assert code == 0
    assert "3 of 3" in _row(out, "dqrobotics-products") and "2 of 2" in _row(out, "opencv-tsai")


def _cells(out: str, peer: str) -> list[str]:
    return [c.strip() for c in _row(out, peer).strip("|").split("|")]


def test_dqrobotics_exp_log_conventions(corpus):
    pytest.importorskip("dqrobotics", reason="dqrobotics (the peers extra) is not installed")
    from dqverify.cli.oracle import load_corpus

    _, vectors = load_corpus(corpus)
    differ = sorted(v["id"] for v in vectors if v["operation"] in ("dq-exp", "dq-log")
                    and not v["details"]["conventions_agree"])
    agree = [v["id"] for v in vectors if v["operation"] in ("dq-exp", "dq-log") and v["details"]["conventions_agree"]]
    assert len(differ) == 9 and len(agree) == 6
    code, out, _ = run("peers", corpus, "--peers", "dqrobotics-exp-log,dqrobotics-exp-log-decoupled")
    assert code == 0
    own = _cells(out, "dqrobotics-exp-log-decoupled")
    assert own[3] == "15 of 15" and own[4] == "none" and own[6] == "none"
    series = _cells(out, "dqrobotics-exp-log")
    assert series[3] == f"{len(agree)} of 15" and series[6] == "none"          # no failures
    assert series[4].startswith("9, answers equal the decoupled reference: ")
    assert sorted(series[4].split(": ", 1)[1].split(", ")) == differ


def test_a_wrong_answer_is_a_failure_not_a_convention(corpus, monkeypatch):
    """An answer that matches neither convention is a failure, even where a twin vector exists."""
    pytest.importorskip("dqrobotics", reason="dqrobotics (the peers extra) is not installed")
    import numpy as np

    from dqverify.cli.oracle import load_corpus

    real = oracle_peers.PEERS[[p.name for p in oracle_peers.PEERS].index("dqrobotics-exp-log")]

    def off(vector):
        return {k: a + 1e-9 for k, a in real.solve(vector).items()}

    monkeypatch.setattr(oracle_peers, "PEERS", (dataclasses.replace(real, solve=off),))
    rows, _ = oracle_peers.grade_peers(load_corpus(corpus)[1])
    assert rows[0]["passed"] == 0 and rows[0]["convention"] == [] and len(rows[0]["failed"]) == 15
    assert np.isfinite(rows[0]["worst_error"])


def test_opencv_robot_world_hand_eye_passes(corpus):
    pytest.importorskip("cv2", reason="opencv-python-headless is not installed")
    code, out, _ = run("peers", corpus, "--peers", "opencv-rwhe-shah,opencv-rwhe-li", "--families", "handeye")
    assert code == 0
    assert "2 of 2" in _row(out, "opencv-rwhe-shah") and "2 of 2" in _row(out, "opencv-rwhe-li")


def test_a_missing_peer_is_one_line_and_the_others_run(corpus, monkeypatch):
    ghost = dataclasses.replace(oracle_peers.PEERS[-1], name="ghost", module="no_such_module_dqverify",
                                distribution="ghost-lib")
    monkeypatch.setattr(oracle_peers, "PEERS", (ghost, oracle_peers.PEERS[-1]))
    code, out, _ = run("peers", corpus)
    assert code == 0
    assert out.splitlines()[0] == ("peer ghost: ghost-lib is not installed (pip install 'dqverify[peers]'); "
                                   "skipped")
    assert sum(line.startswith("| handeye |") for line in out.splitlines()) == (1 if _has("cv2") else 0)


def _has(module: str) -> bool:
    try:
        __import__(module)
        return True
    except ImportError:
        return False


def test_bad_peer_name_and_output_in_corpus_exit_2(corpus):
    code, _, err = run("peers", corpus, "--peers", "nobody")
    assert code == 2 and len(err.strip().splitlines()) == 1
    code, _, err = run("peers", corpus, "--output", corpus / "peers.md")
    assert code == 2 and len(err.strip().splitlines()) == 1 and not (corpus / "peers.md").exists()
