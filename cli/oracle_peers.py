"""``dqverify oracle peers DIR``: grade public implementations that overlap a family (issue #18).

Each adapter turns one vector's inputs into the peer's call and the peer's answer back into the
canonical arrays, and is graded by :func:`dqverify.numeric.oracle.grade_vector` on the outputs
it covers, like any candidate.  Adapters (the ``peers`` extra installs the libraries):

* **quatica** (quaternion matrices, numpy-quaternion arrays): ``utils.rank``; pseudoinverses by
  ``NewtonSchulzPseudoinverse`` (damped), ``HigherOrderNewtonSchulzPseudoinverse`` (third order)
  and the real-SVD path ``real_expand`` / ``compute_real_svd_pinv`` / ``real_contract``.
* **DQ Robotics** (``dqrobotics.DQ``, scalars with ``vec8`` in dqverify's component order): the
  ``products`` family entry by entry (``*``, ``+``, ``conj``).
* **DQ Robotics** ``exp`` / ``log`` on the ``dq-exp-log`` family, graded in both conventions: its own
  (decoupled) and the power series.  Where it fails a power-series vector but passes the vector with
  the same input in the decoupled convention, the table says *convention difference*, not failure.
* **OpenCV** ``calibrateRobotWorldHandEye`` (SHAH, LI) on the ``handeye-axyb`` vectors
  (``A_i X = Y B_i``: ``world2cam = A_i``, ``base2gripper = B_i``, the answer
  ``(base2world, gripper2cam) = (X, Y)``).
* **OpenCV** ``calibrateHandEye`` (five methods) on the ``handeye-axxb`` vectors: the motions
  ``A_k X = X B_k`` are fed as absolute poses ``gripper2base = [I, A_1, ...]`` and
  ``target2cam = [I, B_1^-1, ...]`` (then ``G_k X C_k = X`` for every k, as OpenCV's model needs).

A peer that is not installed is reported in one line and the others are graded.  A convention
difference is labelled as such in its own column of the table, not counted as a failure.
``--json FILE`` writes the rows as a ``dqverify.peers/1`` document (:func:`peers_document`,
``docs/peers.schema.json``), which ``dqverify report --peers FILE`` renders as the report's
"Peer implementations" section.
"""
from __future__ import annotations

import importlib
import importlib.metadata
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from dqverify.numeric.oracle import grade_vector, reference_array
from dqverify.schemas import PEERS_SCHEMA

__all__ = ["PEERS", "Peer", "grade_peers", "peers_document", "reproducer", "table_markdown"]


@dataclass(frozen=True)
class Peer:
    name: str                       # the adapter's id on the command line
    distribution: str               # the PyPI name whose version is reported
    module: str                     # imported to see whether the peer is installed
    operations: tuple[str, ...]     # the vector operations it covers
    solve: Callable[[dict], dict]   # vector -> {output: canonical array}
    note: str = ""
    convention: dict = field(default_factory=dict)   # output -> label of a convention difference


# --- quatica -----------------------------------------------------------------------------------------
def _quat_in(value: dict):
    import quaternion

    comps = reference_array(value)                       # (4, m, n)
    return quaternion.as_quat_array(np.ascontiguousarray(np.moveaxis(comps, 0, -1)))


def _quat_out(Q) -> np.ndarray:
    import quaternion

    return np.moveaxis(quaternion.as_float_array(np.asarray(Q)), -1, 0)


def _quatica_ns(vector: dict) -> dict:
    from quatica.solver import NewtonSchulzPseudoinverse

    return {"pinv": _quat_out(NewtonSchulzPseudoinverse().compute(_quat_in(vector["inputs"]["A"]))[0])}


def _quatica_ns_long(vector: dict) -> dict:
    from quatica.solver import NewtonSchulzPseudoinverse

    solver = NewtonSchulzPseudoinverse(max_iter=1000, tol=0.0, compute_residuals=False)
    return {"pinv": _quat_out(solver.compute(_quat_in(vector["inputs"]["A"]))[0])}


def _quatica_ns3(vector: dict) -> dict:
    from quatica.solver import HigherOrderNewtonSchulzPseudoinverse

    return {"pinv": _quat_out(HigherOrderNewtonSchulzPseudoinverse().compute(_quat_in(vector["inputs"]["A"]))[0])}


def _quatica_real_svd(vector: dict) -> dict:
    from quatica.utils import compute_real_svd_pinv, real_contract, real_expand

    Q = _quat_in(vector["inputs"]["A"])
    m, n = Q.shape
    return {"pinv": _quat_out(real_contract(compute_real_svd_pinv(real_expand(Q)), n, m))}


def _quatica_rank(vector: dict) -> dict:
    from quatica.utils import rank

    return {"rank": np.asarray(rank(_quat_in(vector["inputs"]["A"])))}


# --- DQ Robotics --------------------------------------------------------------------------------------
def _dqrobotics_products(vector: dict) -> dict:
    from dqrobotics import DQ, conj

    X, Z = (reference_array(vector["inputs"][k]) for k in ("X", "Z"))
    comps = X.shape[0]

    def dq(a, i, j):
        return DQ([float(v) for v in a[:, i, j]] + [0.0] * (8 - comps))

    def back(entries, m, n):
        out = np.zeros((comps, m, n))
        for (i, j), e in entries.items():
            out[:, i, j] = np.asarray(e.vec8())[:comps]
        return out

    m, k = X.shape[1:]
    p = Z.shape[2]
    XZ = {}
    for i in range(m):
        for j in range(p):
            total = DQ([0.0] * 8)
            for t in range(k):
                total = total + dq(X, i, t) * dq(Z, t, j)
            XZ[i, j] = total
    XH = {(j, i): conj(dq(X, i, j)) for i in range(m) for j in range(k)}
    return {"XZ": back(XZ, m, p), "XH": back(XH, k, m)}


def _dqrobotics_explog(vector: dict) -> dict:
    """``dqrobotics.exp`` / ``dqrobotics.log`` on the one dual quaternion ``x`` (DQ Robotics' own,
    decoupled convention, whichever convention the vector asks for)."""
    from dqrobotics import DQ, exp, log

    x = DQ([float(v) for v in reference_array(vector["inputs"]["x"]).reshape(-1)])
    if vector["operation"] in ("dq-exp", "dq-exp-decoupled"):
        return {"exp": np.asarray(exp(x).vec8(), float).reshape(8, 1, 1)}
    return {"log": np.asarray(log(x).vec8(), float).reshape(8, 1, 1)}


# --- OpenCV -------------------------------------------------------------------------------------------
def _opencv_handeye(method_name: str) -> Callable[[dict], dict]:
    def solve(vector: dict) -> dict:
        import cv2

        As, Bs = reference_array(vector["inputs"]["A"]), reference_array(vector["inputs"]["B"])
        gripper = [np.eye(4)] + list(As)
        target = [np.eye(4)] + [np.linalg.inv(B) for B in Bs]
        R, t = cv2.calibrateHandEye([g[:3, :3] for g in gripper], [g[:3, 3:] for g in gripper],
                                    [c[:3, :3] for c in target], [c[:3, 3:] for c in target],
                                    method=getattr(cv2, f"CALIB_HAND_EYE_{method_name}"))
        X = np.eye(4)
        X[:3, :3], X[:3, 3] = R, np.asarray(t).reshape(3)
        return {"X": X}
    return solve


def _opencv_rwhe(method_name: str) -> Callable[[dict], dict]:
    """``cv2.calibrateRobotWorldHandEye`` on ``A_i X = Y B_i``: OpenCV's model is
    ``world2cam_i base2world = gripper2cam base2gripper_i``, so ``world2cam = A_i``,
    ``base2gripper = B_i`` and the answer ``(base2world, gripper2cam)`` is ``(X, Y)``."""
    def solve(vector: dict) -> dict:
        import cv2

        As, Bs = reference_array(vector["inputs"]["A"]), reference_array(vector["inputs"]["B"])
        Rw, tw, Rg, tg = cv2.calibrateRobotWorldHandEye(
            [A[:3, :3].copy() for A in As], [A[:3, 3:].copy() for A in As],
            [B[:3, :3].copy() for B in Bs], [B[:3, 3:].copy() for B in Bs],
            method=getattr(cv2, f"CALIB_ROBOT_WORLD_HAND_EYE_{method_name}"))
        X, Y = np.eye(4), np.eye(4)
        X[:3, :3], X[:3, 3] = Rw, np.asarray(tw).reshape(3)
        Y[:3, :3], Y[:3, 3] = Rg, np.asarray(tg).reshape(3)
        return {"X": X, "Y": Y}
    return solve


PEERS: tuple[Peer, ...] = (
    Peer("quatica-rank", "quatica", "quatica", ("qrank-pinv",), _quatica_rank, "quatica.utils.rank"),
    Peer("quatica-newton-schulz", "quatica", "quatica", ("qrank-pinv",), _quatica_ns,
         "solver.NewtonSchulzPseudoinverse() (damped, defaults)"),
    Peer("quatica-newton-schulz-long", "quatica", "quatica", ("qrank-pinv",), _quatica_ns_long,
         "solver.NewtonSchulzPseudoinverse(max_iter=1000, tol=0) (damped, run long)"),
    Peer("quatica-newton-schulz-3", "quatica", "quatica", ("qrank-pinv",), _quatica_ns3,
         "solver.HigherOrderNewtonSchulzPseudoinverse() (third order, defaults)"),
    Peer("quatica-real-svd", "quatica", "quatica", ("qrank-pinv",), _quatica_real_svd,
         "utils.compute_real_svd_pinv on real_expand (cuts singular values below an absolute 1e-12)"),
    Peer("dqrobotics-products", "dqrobotics", "dqrobotics", ("products",), _dqrobotics_products,
         "DQ *, +, conj entry by entry"),
    Peer("dqrobotics-exp-log", "dqrobotics", "dqrobotics", ("dq-exp", "dq-log"), _dqrobotics_explog,
         "dqrobotics.exp, dqrobotics.log (graded in the power-series convention)"),
    Peer("dqrobotics-exp-log-decoupled", "dqrobotics", "dqrobotics", ("dq-exp-decoupled", "dq-log-decoupled"),
         _dqrobotics_explog, "dqrobotics.exp, dqrobotics.log (graded in the decoupled convention, its own)"),
    *(Peer(f"opencv-{m.lower()}", "opencv-python-headless", "cv2", ("handeye-axxb",), _opencv_handeye(m),
           f"cv2.calibrateHandEye(method=CALIB_HAND_EYE_{m})")
      for m in ("TSAI", "PARK", "HORAUD", "ANDREFF", "DANIILIDIS")),
    *(Peer(f"opencv-rwhe-{m.lower()}", "opencv-python-headless", "cv2", ("handeye-axyb",), _opencv_rwhe(m),
           f"cv2.calibrateRobotWorldHandEye(method=CALIB_ROBOT_WORLD_HAND_EYE_{m})")
      for m in ("SHAH", "LI")),
)


def _version(peer: Peer) -> str | None:
    try:
        importlib.import_module(peer.module)
    except Exception:                   # ImportError, or a broken install raising anything
        return None
    try:
        return importlib.metadata.version(peer.distribution)
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def _grade(vector: dict, answers: dict) -> dict:
    """Grade only the outputs the peer covers."""
    return grade_vector({**vector, "outputs": {k: s for k, s in vector["outputs"].items() if k in answers}}, answers)


def _ratio(error: float, tolerance: float) -> float:
    """``error / tolerance``; an exact output (tolerance 0, e.g. a rank) gives 0 or inf."""
    if tolerance > 0:
        return error / tolerance
    return 0.0 if error == 0 else math.inf


def _attempt(peer: Peer, vector: dict) -> tuple[bool, float, float, str, dict | None]:
    """(passed, worst error, worst error / tolerance, why it failed, the answers) of one peer on one vector."""
    try:
        with np.errstate(all="ignore"):
            answers = peer.solve(vector)
        grade = _grade(vector, answers)
    except Exception as error_:         # a peer crashing on a vector fails that vector
        return False, math.inf, math.inf, f"raised {type(error_).__name__}: {str(error_)[:80]}", None
    error = max((r["error"] for r in grade["outputs"].values()), default=0.0)
    ratio = max((_ratio(r["error"], r["tolerance"]) for r in grade["outputs"].values()), default=0.0)
    why = "; ".join(f"{k} err {r['error']:.3g} > tol {r['tolerance']:.3g}"
                    for k, r in grade["outputs"].items() if not r["passed"])
    if any(not np.all(np.isfinite(np.asarray(a, float))) for a in answers.values()):
        why = "NaN or inf in the answer; " + why
    return grade["passed"], error, ratio, why, answers


def _other_convention(vector: dict, answers: dict | None, lookup: dict[str, dict]) -> str | None:
    """The convention whose reference the failing ``answers`` match: that of the vector with the same
    input in another convention (``details.same_input``), graded by the same rule.  None when there is
    no such vector or the answers fail it too (then the failure is a failure)."""
    details = vector.get("details") or {}
    twin = lookup.get(details.get("same_input", ""))
    if answers is None or twin is None:
        return None
    convention = (twin.get("details") or {}).get("convention")
    if not convention or convention == details.get("convention"):
        return None
    try:
        return convention if _grade(twin, answers)["passed"] else None
    except Exception:                    # an answer of the wrong shape for the twin: no match
        return None


def reproducer(peer: str, vector: dict, seed: int | None = None) -> str:
    """One shell line that reproduces ``peer`` on ``vector``: with the corpus ``seed`` known, the export
    of the vector's family (exports are byte-reproducible per family and seed) and then the grading;
    without it, the grading on ``DIR``, the corpus directory."""
    grade = f"dqverify oracle peers {{}} --peers {peer} --vectors {vector['id']}"
    if seed is None:
        return grade.format("DIR")
    return f"dqverify oracle export corpus --families {vector['family']} --seed {seed} && " + grade.format("corpus")


def grade_peers(vectors: list[dict], names: list[str] | None = None,
                corpus: list[dict] | None = None, seed: int | None = None) -> tuple[list[dict], list[str]]:
    """Rows of the peers table, and one line per peer that is not installed.

    A vector the peer fails, but whose twin in another convention (same input, ``details.same_input``,
    looked up in ``corpus``, default ``vectors``) it passes, is a *convention difference*: listed in the
    row's ``convention``, counted neither as passed nor as failed.  ``worst_error`` is the largest
    absolute error, ``worst_ratio`` the largest error divided by its vector's tolerance (a pass is at
    most 1), both over the vectors that are not convention differences; ``reproducer`` is
    :func:`reproducer` of the first failing vector (``seed``: the corpus's, from its manifest)."""
    lookup = {v["id"]: v for v in (corpus if corpus is not None else vectors)}
    rows, missing = [], []
    for peer in PEERS:
        if names and peer.name not in names:
            continue
        covered = [v for v in vectors if v["operation"] in peer.operations]
        if not covered:
            continue
        version = _version(peer)
        if version is None:
            missing.append(f"peer {peer.name}: {peer.distribution} is not installed "
                           "(pip install 'dqverify[peers]'); skipped")
            continue
        passed, worst, worst_ratio, first, conventions, failed, matched = 0, 0.0, 0.0, None, [], [], set()
        for v in covered:
            ok, error, ratio, why, answers = _attempt(peer, v)
            if not ok:
                other = _other_convention(v, answers, lookup)
                legacy = [peer.convention[k] for k in peer.convention if k in v["outputs"]]
                if other is not None or legacy:
                    conventions.append(v["id"])
                    matched.add(other or ", ".join(legacy))
                    continue
            passed += ok
            worst, worst_ratio = max(worst, error), max(worst_ratio, ratio)
            if not ok:
                failed.append(v["id"] + (" (NaN)" if why.startswith("NaN") else ""))
            if not ok and first is None:
                first = (v, why)
        rows.append({"family": covered[0]["family"], "peer": peer.name, "distribution": peer.distribution,
                     "version": version, "call": peer.note, "passed": passed, "graded": len(covered),
                     "worst_error": worst, "worst_ratio": worst_ratio,
                     "first_failure": first[0]["id"] if first else None,
                     "failure": first[1] if first else None, "convention": conventions,
                     "convention_matched": sorted(matched), "failed": failed,
                     "reproducer": reproducer(peer.name, first[0], seed) if first else None})
    return rows, missing


def _finite(value: float) -> float | None:
    """A JSON number, or null for an error that is not finite (NaN or inf answers, a crash, a wrong
    shape or integer): JSON has no infinity."""
    return float(value) if math.isfinite(value) else None


def peers_document(rows: list[dict], missing: list[str], manifest: dict | None = None,
                   selection: dict | None = None) -> dict:
    """The rows as a ``dqverify.peers/1`` document (JSON Schema in ``docs/peers.schema.json``), the
    input of ``dqverify report --peers``.  Errors that are not finite become ``null``; ``corpus`` says
    which corpus was graded (its seed and families, from its manifest)."""
    manifest = manifest or {}
    corpus = {"seed": manifest.get("seed"), "families": list(manifest.get("families") or []),
              "vectors": len(manifest.get("vectors") or [])}
    return {"schema": PEERS_SCHEMA, "generator": "dqverify oracle peers", "corpus": corpus,
            "selection": {k: (list(v) if v else None) for k, v in (selection or {}).items()},
            "missing": list(missing),
            "rows": [dict(r, worst_error=_finite(r["worst_error"]), worst_ratio=_finite(r["worst_ratio"]))
                     for r in rows]}


def table_markdown(rows: list[dict]) -> str:
    """The peers table.  ``vectors passed`` counts the passes among all graded vectors; a convention
    difference (the answer equals the reference of another convention for the same input) has its own
    column and is not a failure; ``worst error`` (absolute, and divided by the vector's tolerance: a
    pass is at most 1) is over the vectors that are not convention differences."""
    lines = ["| family | peer (version) | call | vectors passed | convention differences (not failures) | "
             "worst error | first failing vector | reproducer |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fail = f"`{r['first_failure']}`: {r['failure']}" if r["first_failure"] else "none"
        if len(r["failed"]) > 1:
            fail += f" (all failing: {', '.join(r['failed'])})"
        conv = "none"
        if r["convention"]:
            matched = " / ".join(r.get("convention_matched") or ["other convention's"])
            conv = f"{len(r['convention'])}, answers equal the {matched} reference: {', '.join(r['convention'])}"
        repro = f"`{r['reproducer']}`" if r["reproducer"] else ""
        lines.append(f"| {r['family']} | {r['peer']} ({r['distribution']} {r['version']}) | {r['call']} | "
                     f"{r['passed']} of {r['graded']} | {conv} | {r['worst_error']:.3g} ({r['worst_ratio']:.3g} × tol) | "
                     f"{fail} | {repro} |")
    return "\n".join(lines) + "\n"
