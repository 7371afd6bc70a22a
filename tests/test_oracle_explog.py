"""Issue #18: the ``dq-exp-log`` family (exp and log of dual quaternions in two conventions).

The references are ball enclosures of closed forms (numeric/oracle.py).  Here they are checked
against computations that share nothing with them: the truncated power series ``sum_k x^k / k!``
in mpmath at 60 digits with a dual quaternion product written in this file (for ``dq-exp``; for
``dq-log``, the series of the reference log must give back the input), and the decoupled
formulas ``e^a + eps b e^a`` and ``exp_D(log_D(x)) = x``.  Then grading: the reference passes, an
answer moved by 1.02 x the tolerance fails, by 0.98 x passes.
"""
from __future__ import annotations

import copy
import io
import json
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction

import mpmath
import pytest

from dqverify.cli.main import main as cli_main
from dqverify.numeric import oracle

MP = mpmath.MPContext()
MP.dps = 60
TERMS = 90                   # |x| <= 3.2 here: 3.2**90 / 90! < 1e-90


@pytest.fixture(scope="module")
def family() -> dict[str, dict]:
    return {v["id"]: v for v in oracle.build_family("dq-exp-log")}


def mp_values(value: dict) -> list:
    """The 8 components of a 1 x 1 dq value, from its exact rationals or its 50-digit decimals."""
    raw = value["exact"] if value["exact"] is not None else value["decimal"]
    return [MP.mpf(Fraction(c).numerator) / Fraction(c).denominator for c in raw[0][0]]


def qmul(p, q):
    a0, a1, a2, a3 = p
    b0, b1, b2, b3 = q
    return [a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3, a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1, a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0]


def dqmul(x, y):
    return qmul(x[:4], y[:4]) + [u + v for u, v in zip(qmul(x[:4], y[4:]), qmul(x[4:], y[:4]))]


def exp_series(x):
    """sum_{k < TERMS} x^k / k!, term by term."""
    term = [MP.mpf(1)] + [MP.mpf(0)] * 7
    total = list(term)
    for k in range(1, TERMS):
        term = [c / k for c in dqmul(term, x)]
        total = [t + c for t, c in zip(total, term)]
    return total


def qexp(a):
    alpha = MP.sqrt(a[1] ** 2 + a[2] ** 2 + a[3] ** 2)
    if alpha == 0:
        return [MP.mpf(1), 0, 0, 0]
    return [MP.cos(alpha)] + [MP.sin(alpha) * c / alpha for c in a[1:]]


def exp_decoupled(x):
    ea = qexp(x[:4])
    return ea + qmul(x[4:], ea)


def gap(p, q) -> float:
    return float(max(abs(u - v) for u, v in zip(p, q)))


def test_members_edge_cases_and_twins(family):
    members = {v["member"] for v in family.values()}
    for f in ("exp", "exp-decoupled", "log", "log-decoupled"):
        for case in ("generic-01", "small-angle-01", "near-pi-01", "zero-translation-01", "pure-translation-01",
                     "parallel-01", "near-2pi-01"):
            assert f"{f}-{case}" in members
    assert "log-pi-01" in members and "log-decoupled-pi-01" in members
    for v in family.values():
        twin = family[v["details"]["same_input"]]
        assert twin["inputs"] == v["inputs"] and twin["details"]["same_input"] == v["id"]
        assert {v["details"]["convention"], twin["details"]["convention"]} == {"power-series", "decoupled"}
        assert v["operation"] in oracle.EXPLOG_OPERATIONS and v["tolerance"]["cond"] >= 1
    assert family["dq-exp-log-log-pi-01"]["inputs"]["x"]["exact"][0][0][0] == "0"    # theta = pi exactly


def test_power_series_exp_matches_the_truncated_series(family):
    for v in family.values():
        if v["operation"] != "dq-exp":
            continue
        ref = mp_values(v["outputs"]["exp"])
        assert gap(ref, exp_series(mp_values(v["inputs"]["x"]))) < 1e-45, v["id"]


def test_power_series_log_inverts_the_truncated_series(family):
    for v in family.values():
        if v["operation"] != "dq-log":
            continue
        x, log = mp_values(v["inputs"]["x"]), mp_values(v["outputs"]["log"])
        assert log[0] == 0 and log[4] == 0                                # pure
        assert MP.sqrt(sum(c * c for c in log[1:4])) < MP.pi               # the principal branch
        # exp is Lipschitz with constant cond_exp ~ 1.5 here: 50-digit decimals give back x to ~1e-49
        assert gap(exp_series(log), x) < 1e-45, v["id"]


def test_decoupled_convention(family):
    for v in family.values():
        x = mp_values(v["inputs"]["x"])
        if v["operation"] == "dq-exp-decoupled":
            assert gap(mp_values(v["outputs"]["exp"]), exp_decoupled(x)) < 1e-45, v["id"]
        elif v["operation"] == "dq-log-decoupled":
            log = mp_values(v["outputs"]["log"])
            assert log[0] == 0 and log[4] == 0
            assert gap(exp_decoupled(log), x) < 1e-45, v["id"]


def test_conventions_differ_exactly_off_the_parallel_cases(family):
    differ = set()
    for v in family.values():
        if v["details"]["convention"] != "power-series":
            continue
        twin = family[v["details"]["same_input"]]
        name = v["details"]["function"]
        d = gap(mp_values(v["outputs"][name]), mp_values(twin["outputs"][name]))
        assert (d < 1e-40) == v["details"]["conventions_agree"], v["id"]
        if d > 1e-12:                                         # well beyond every tolerance
            differ.add(v["member"])
    # they agree for zero translation, pure translation and a translation parallel to the axis
    assert {m.split("-", 1)[1] for m in differ} == {"generic-01", "small-angle-01", "near-pi-01", "near-2pi-01",
                                                    "pi-01"}


def test_grading_accepts_the_reference_and_rejects_just_beyond_tolerance(family):
    for v in family.values():
        name = v["details"]["function"]
        ref = oracle.reference_array(v["outputs"][name])
        assert oracle.grade_vector(v, {name: ref})["passed"], v["id"]
        t = v["tolerance"]
        tol = t["c"] * t["cond"] * t["unit_roundoff"] * t["scale"] + v["outputs"][name]["bound"]
        for factor, passes in ((0.98, True), (1.02, False)):
            moved = ref.copy()
            moved[5, 0, 0] += factor * tol
            assert oracle.grade_vector(v, {name: moved})["passed"] is passes, (v["id"], factor)
        other = family[v["details"]["same_input"]]
        if not v["details"]["conventions_agree"]:           # the other convention's answer fails
            assert not oracle.grade_vector(v, {name: oracle.reference_array(other["outputs"][name])})["passed"]


def test_float64_candidate_passes_and_verify_selects_the_family(tmp_path, family):
    def run(*argv):
        out, err = io.StringIO(), io.StringIO()
        with redirect_stdout(out), redirect_stderr(err):
            code = cli_main(["oracle", *[str(a) for a in argv]])
        return code, out.getvalue()

    corpus = tmp_path / "corpus"
    assert run("export", corpus, "--families", "dq-exp-log,products")[0] == 0
    assert run("solve", corpus, tmp_path / "ours")[0] == 0
    code, out = run("verify", corpus, tmp_path / "ours", "--families", "dq-exp-log")
    assert code == 0 and "family dq-exp-log: 30 of 30 passed" in out
    vid = "dq-exp-log-log-generic-01"
    path = tmp_path / "ours" / "vectors" / f"{vid}.json"
    doc = json.loads(path.read_text())
    twin = copy.deepcopy(family["dq-exp-log-log-decoupled-generic-01"]["outputs"]["log"]["decimal"])
    doc["outputs"]["log"] = twin                             # the decoupled answer to the power-series vector
    path.write_text(json.dumps(doc))
    code, out = run("verify", corpus, tmp_path / "ours", "--families", "dq-exp-log")
    assert code == 1 and f"[FAIL] {vid}:" in out and "family dq-exp-log: 29 of 30 passed" in out
