"""Benchmark: dqverify's hand-eye solvers against every OpenCV method, scenario by scenario.

``make bench-handeye`` runs this file.  It compares dqverify's default method (``refined``: the
paper's two-stage dual quaternion solution, refined on SE(3)) and the paper's method alone
(``paper``) with ``cv2.calibrateHandEye`` (TSAI, PARK, HORAUD, ANDREFF, DANIILIDIS) for AX = XB,
and with ``cv2.calibrateRobotWorldHandEye`` (SHAH, LI) for AX = YB.

Synthetic scenarios (:data:`SCENARIOS`; eye-in-hand, metres, errors reported in degrees and mm):
the noise sweep, 2 of 20 corrupted camera poses (dqverify with ``robust=True``), rotation axes
within 5 degrees of one axis, small rotations, 3 to 5 poses and 100 poses.  Each is run on
``--seeds`` seeds (default 20, recorded); the table gives the median errors over the seeds.  A
scenario PASSes when dqverify's default is within 1.2x of the best OpenCV method's median on
rotation and on translation (for AX = YB: of X and of Y), else the table prints FAIL and the
exit code is 1.  The uncertainty's coverage (how often the true X, Y lie inside the 95% regions)
is measured on ``--coverage-seeds`` seeds (default 200) of the 0.1 deg / 1 mm scenario.  The real
data sets in ``data/handeye`` are solved by every method too (residuals; distance to the known
or published answer).

Convention mapping (pinned by tests/test_handeye.py on noise-free data):
``calibrateHandEye(R/t_gripper2base = hand, R/t_target2cam = eye) -> cam2gripper`` is our X with
motion pairs A_ij = H_j^-1 H_i, B_ij = E_j E_i^-1 over all i < j;
``calibrateRobotWorldHandEye(R/t_world2cam = eye, R/t_base2gripper = inv(hand)) ->
(base2world, gripper2cam)`` is our (X, Y) with A_i = eye_i, B_i = inv(hand_i).

Writes ``bench/handeye-results.json`` and ``bench/handeye.png`` (error against noise level per
method).  Run: ``make bench-handeye`` or ``.venv/bin/python bench/handeye.py [--seeds N]``.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import cv2  # noqa: E402
import scipy  # noqa: E402

from dqverify.numeric.handeye import (  # noqa: E402
    calibrate_handeye, homogeneous, invert, region_contains, relative_motions, rotation_angle_deg,
    rotation_from_quat, rotation_matrix, solve_handeye_axxb, solve_handeye_axyb,
)
from dqverify.numeric.handeye_data import PoseSet, load_ethz, load_opencv_regression, load_tabb  # noqa: E402

try:                                                  # TSAI logs an error on degenerate input
    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
except AttributeError:                                # pragma: no cover (older OpenCV)
    pass

HAND_EYE_METHODS = {
    "TSAI": cv2.CALIB_HAND_EYE_TSAI, "PARK": cv2.CALIB_HAND_EYE_PARK, "HORAUD": cv2.CALIB_HAND_EYE_HORAUD,
    "ANDREFF": cv2.CALIB_HAND_EYE_ANDREFF, "DANIILIDIS": cv2.CALIB_HAND_EYE_DANIILIDIS,
}
RWHE_METHODS = {"SHAH": cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH, "LI": cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI}

#: dqverify's default must be within this factor of the best OpenCV method (issue #17).
RATIO = 1.2
#: Noise levels of the sweep: rotation (deg, per axis-angle component) and translation (m, per coordinate).
NOISE_LEVELS = ((0.05, 0.0005), (0.1, 0.001), (0.2, 0.002), (0.5, 0.005), (1.0, 0.01))

#: The scenarios: name, model-independent pose generator settings, and whether dqverify runs robust.
SCENARIOS = [
    *({"name": f"noise {r:g} deg / {1000 * t:g} mm", "n": 20, "rot": r, "trans": t, "kind": "generic",
       "sweep": True, "seeds_factor": 2 if r == 0.1 else 1} for r, t in NOISE_LEVELS),
    {"name": "2 of 20 corrupted, no --robust", "n": 20, "rot": 0.1, "trans": 0.001, "kind": "generic",
     "corrupt": 2, "verdict": False},
    {"name": "2 of 20 corrupted, --robust", "n": 20, "rot": 0.1, "trans": 0.001, "kind": "generic", "corrupt": 2,
     "robust": True, "reference": "noise 0.1 deg / 1 mm"},
    {"name": "rotation axes within 5 deg", "n": 20, "rot": 0.1, "trans": 0.001, "kind": "parallel"},
    {"name": "small rotations (2 deg)", "n": 20, "rot": 0.1, "trans": 0.001, "kind": "small"},
    {"name": "3 poses", "n": 3, "rot": 0.1, "trans": 0.001, "kind": "generic", "seeds_factor": 2},
    {"name": "4 poses", "n": 4, "rot": 0.1, "trans": 0.001, "kind": "generic", "seeds_factor": 2},
    {"name": "5 poses", "n": 5, "rot": 0.1, "trans": 0.001, "kind": "generic", "seeds_factor": 2},
    {"name": "100 poses", "n": 100, "rot": 0.1, "trans": 0.001, "kind": "generic"},
]
COVERAGE_SCENARIO = {"n": 20, "rot": 0.1, "trans": 0.001, "kind": "generic"}

# --- the older synthetic generator (unit scale), kept for tests/test_handeye.py ------------------------

SYNTHETIC_SEEDS = (20240601, 20240602, 20240603, 20240604, 20240605)
NOISE_ROT_DEG = 0.2
NOISE_TRANS = 0.002
N_POSES = 12


def random_transform(rng: np.random.Generator, tscale: float = 1.0) -> np.ndarray:
    q = rng.standard_normal(4)
    return homogeneous(rotation_from_quat(q / np.linalg.norm(q)), rng.standard_normal(3) * tscale)


def perturb(rng: np.random.Generator, T: np.ndarray, rot_deg: float, trans: float) -> np.ndarray:
    """[exp(w) R, t + dt]: rotation noise about the pose's origin in its parent frame, w ~ N(0, rot_deg^2 I)."""
    if rot_deg == 0 and trans == 0:
        return T
    w = np.radians(rot_deg) * rng.standard_normal(3)
    angle = np.linalg.norm(w)
    R = rotation_from_quat(np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * w / max(angle, 1e-300)]))
    return homogeneous(R @ T[:3, :3], T[:3, 3] + trans * rng.standard_normal(3))


def synthetic_poseset(seed: int, n: int = N_POSES, rot_deg: float = 0.0, trans: float = 0.0) -> PoseSet:
    """Eye-in-hand poses with known X = cam2gripper and target2base W (H_i X E_i = W), plus noise."""
    rng = np.random.default_rng(seed)
    X = random_transform(rng, 0.2)
    W = random_transform(rng, 1.0)
    hand = [random_transform(rng, 1.0) for _ in range(n)]
    eye = [invert(X) @ invert(h) @ W for h in hand]
    hand = [perturb(rng, h, rot_deg, trans) for h in hand]
    eye = [perturb(rng, e, rot_deg, trans) for e in eye]
    return PoseSet(f"synthetic-{seed}", hand, eye, "unit",
                   {"cam2gripper": X, "base2world": invert(W), "gripper2cam": invert(X)})


# --- the scenario generator (metres) ---------------------------------------------------------------

def _random_rotation(rng):
    q = rng.standard_normal(4)
    return rotation_from_quat(q / np.linalg.norm(q))


def _exp(w):
    angle = float(np.linalg.norm(w))
    return np.eye(3) if angle < 1e-300 else rotation_matrix(w / angle, angle)


def scenario_poseset(seed: int, n: int = 20, rot: float = 0.1, trans: float = 0.001, kind: str = "generic",
                     corrupt: int = 0, **_) -> PoseSet:
    """Eye-in-hand poses in metres: a camera 0.1 m from the flange, a target 0.6 m from the base.

    ``kind``: ``generic`` (gripper orientations spread 30 deg per axis about a common one),
    ``parallel`` (every gripper rotation about an axis within 5 deg of one axis, angles up to
    60 deg), ``small`` (2 deg per axis).  Gripper positions spread +-0.15 m.  Noise on every pose
    (gripper2base and target2cam): :func:`perturb` with ``rot`` degrees and ``trans`` metres.
    ``corrupt`` camera poses are then moved by a random 5-20 deg and 20-100 mm (bad detections).
    """
    rng = np.random.default_rng(seed)
    X = homogeneous(_random_rotation(rng), rng.uniform(-0.1, 0.1, 3))
    W = homogeneous(_random_rotation(rng), np.array([0.6, 0.0, 0.0]) + rng.uniform(-0.1, 0.1, 3))
    R0 = _random_rotation(rng)
    axis0 = rng.standard_normal(3)
    axis0 /= np.linalg.norm(axis0)
    hand = []
    for _ in range(n):
        if kind == "generic":
            R = _exp(np.radians(30) * rng.standard_normal(3)) @ R0
        elif kind == "parallel":
            d = rng.standard_normal(3)
            d -= d.dot(axis0) * axis0
            d /= np.linalg.norm(d)
            tilt = np.radians(5) * np.sqrt(rng.uniform())
            R = rotation_matrix(np.cos(tilt) * axis0 + np.sin(tilt) * d, np.radians(rng.uniform(-60, 60))) @ R0
        elif kind == "small":
            R = _exp(np.radians(2) * rng.standard_normal(3)) @ R0
        else:
            raise ValueError(kind)
        hand.append(homogeneous(R, np.array([0.4, 0.0, 0.3]) + rng.uniform(-0.15, 0.15, 3)))
    eye = [invert(X) @ invert(h) @ W for h in hand]
    hand = [perturb(rng, h, rot, trans) for h in hand]
    eye = [perturb(rng, e, rot, trans) for e in eye]
    bad = sorted(rng.choice(n, corrupt, replace=False).tolist()) if corrupt else []
    for k in bad:
        D = homogeneous(rotation_matrix(rng.standard_normal(3), np.radians(rng.uniform(5, 20))),
                        rng.standard_normal(3) / np.sqrt(3) * rng.uniform(0.02, 0.1))
        eye[k] = D @ eye[k]
    return PoseSet(f"scenario-{kind}-{seed}", hand, eye, "m",
                   {"cam2gripper": X, "base2world": invert(W), "gripper2cam": invert(X), "corrupted": bad})


# --- running the methods -----------------------------------------------------------------------------

def opencv_hand_eye(ps: PoseSet, method: int) -> np.ndarray:
    try:
        R, t = cv2.calibrateHandEye([h[:3, :3] for h in ps.hand], [h[:3, 3:4].copy() for h in ps.hand],
                                    [e[:3, :3] for e in ps.eye], [e[:3, 3:4].copy() for e in ps.eye], method=method)
    except cv2.error:
        return np.full((4, 4), np.nan)
    return homogeneous(R, t.ravel())


def opencv_rwhe(ps: PoseSet, method: int):
    b2g = [invert(h) for h in ps.hand]
    try:
        Rb, tb, Rg, tg = cv2.calibrateRobotWorldHandEye([e[:3, :3] for e in ps.eye], [e[:3, 3:4].copy() for e in ps.eye],
                                                        [b[:3, :3] for b in b2g], [b[:3, 3:4].copy() for b in b2g],
                                                        method=method)
    except cv2.error:
        return np.full((4, 4), np.nan), np.full((4, 4), np.nan)
    return homogeneous(Rb, tb.ravel()), homogeneous(Rg, tg.ravel())


def errors(est: np.ndarray, truth: np.ndarray, scale: float = 1.0) -> tuple[float, float]:
    """(rotation error in degrees, translation error times ``scale``); inf for a failed method."""
    if not np.all(np.isfinite(est)):
        return float("inf"), float("inf")
    return (rotation_angle_deg(est[:3, :3].T @ truth[:3, :3]), scale * float(np.linalg.norm(est[:3, 3] - truth[:3, 3])))


def residual_rms(A, B, X, Y) -> tuple[float, float]:
    if not np.all(np.isfinite(X)) or not np.all(np.isfinite(Y)):
        return float("nan"), float("nan")
    rot, tra = [], []
    for a, b in zip(A, B):
        left, right = a @ X, Y @ b
        rot.append(rotation_angle_deg(left[:3, :3].T @ right[:3, :3]))
        tra.append(np.linalg.norm(left[:3, 3] - right[:3, 3]))
    return float(np.sqrt(np.mean(np.square(rot)))), float(np.sqrt(np.mean(np.square(tra))))


def run_seed(ps: PoseSet, robust: bool = False) -> dict:
    """Errors (deg, mm) of every method on one pose set; the uncertainty's coverage for the default."""
    T = ps.truth
    out = {"axxb": {}, "axyb": {}, "seconds": {}}
    t0 = time.perf_counter()
    r = calibrate_handeye(ps.hand, ps.eye, robust=robust, frame_check=False)
    out["seconds"]["dqverify axxb"] = time.perf_counter() - t0
    out["axxb"]["default"] = errors(r.X, T["cam2gripper"], 1000)
    if r.uncertainty and r.uncertainty.get("available"):
        out["cover_axxb"] = region_contains(r.uncertainty, "X", r.X, T["cam2gripper"])
    if robust:
        out["rejected_axxb"] = r.robust["rejected_poses"]
    A, B = relative_motions(ps.hand, ps.eye)
    out["axxb"]["paper"] = errors(solve_handeye_axxb(A, B, method="paper", uncertainty=False).X, T["cam2gripper"], 1000)
    for name, code in HAND_EYE_METHODS.items():
        out["axxb"][name] = errors(opencv_hand_eye(ps, code), T["cam2gripper"], 1000)
    t0 = time.perf_counter()
    r = calibrate_handeye(ps.hand, ps.eye, model="axyb", robust=robust)
    out["seconds"]["dqverify axyb"] = time.perf_counter() - t0
    out["axyb"]["default"] = errors(r.X, T["base2world"], 1000) + errors(r.Y, T["gripper2cam"], 1000)
    if r.uncertainty and r.uncertainty.get("available"):
        out["cover_axyb"] = (region_contains(r.uncertainty, "X", r.X, T["base2world"])
                             + region_contains(r.uncertainty, "Y", r.Y, T["gripper2cam"]))
    if robust:
        out["rejected_axyb"] = r.robust["rejected_poses"]
    Aa, Ba = ps.axyb()
    p = solve_handeye_axyb(Aa, Ba, method="paper", uncertainty=False)
    out["axyb"]["paper"] = errors(p.X, T["base2world"], 1000) + errors(p.Y, T["gripper2cam"], 1000)
    for name, code in RWHE_METHODS.items():
        X, Y = opencv_rwhe(ps, code)
        out["axyb"][name] = errors(X, T["base2world"], 1000) + errors(Y, T["gripper2cam"], 1000)
    return out


def _scenario_task(task):
    spec, seed = task
    ps = scenario_poseset(seed, **spec)
    run = run_seed(ps, robust=spec.get("robust", False))
    run["corrupted"] = ps.truth["corrupted"]
    return run


def summarize(spec: dict, seeds: list[int], runs: list[dict]) -> dict:
    summary = {}
    for model, opencv in (("axxb", HAND_EYE_METHODS), ("axyb", RWHE_METHODS)):
        med = {m: np.median(np.array([run[model][m] for run in runs]), axis=0).tolist()
               for m in ("default", "paper", *opencv)}
        best = np.min(np.array([med[m] for m in opencv]), axis=0)
        best_by = [list(opencv)[int(k)] for k in np.argmin(np.array([med[m] for m in opencv]), axis=0)]
        ratio = (np.array(med["default"]) / best).tolist()
        cover = [run[f"cover_{model}"] for run in runs if f"cover_{model}" in run]
        summary[model] = {"median": med, "best_opencv": best.tolist(), "best_opencv_method": best_by,
                          "ratio": ratio, "pass": bool(np.all(np.array(ratio) <= RATIO)),
                          "coverage": np.mean(np.array(cover, float), axis=0).tolist() if cover else None,
                          "coverage_seeds": len(cover)}
        if spec.get("robust"):
            hits = [set(run[f"rejected_{model}"]) == set(run["corrupted"]) for run in runs]
            summary[model]["rejected_exactly_the_corrupted"] = float(np.mean(hits))
    seconds = {k: float(np.mean([run["seconds"][k] for run in runs])) for k in runs[0]["seconds"]}
    return {"spec": spec, "seeds": seeds, "summary": summary, "mean_seconds": seconds}


def _coverage_task(seed: int):
    ps = scenario_poseset(seed, **COVERAGE_SCENARIO)
    T = ps.truth
    r = calibrate_handeye(ps.hand, ps.eye, frame_check=False)
    axxb = region_contains(r.uncertainty, "X", r.X, T["cam2gripper"])
    r = calibrate_handeye(ps.hand, ps.eye, model="axyb")
    axyb = (region_contains(r.uncertainty, "X", r.X, T["base2world"])
            + region_contains(r.uncertainty, "Y", r.Y, T["gripper2cam"]))
    return axxb, axyb


def coverage(seeds: list[int], pool_map=map) -> dict:
    hits = {"axxb": [], "axyb": []}
    for axxb, axyb in pool_map(_coverage_task, seeds):
        hits["axxb"].append(axxb)
        hits["axyb"].append(axyb)
    return {"seeds": len(seeds), "scenario": COVERAGE_SCENARIO,
            "axxb": dict(zip(("X rotation", "X translation"), np.mean(hits["axxb"], axis=0).tolist())),
            "axyb": dict(zip(("X rotation", "X translation", "Y rotation", "Y translation"),
                             np.mean(hits["axyb"], axis=0).tolist()))}


# --- real data ---------------------------------------------------------------------------------------

def ethz_subsampled(every: int = 15):
    """ETH aligned frames, every ``every``-th (0.5 s), so that all-pairs input stays small."""
    ps = load_ethz()
    keep = list(range(0, len(ps.hand), every))
    sub = PoseSet(f"{ps.name} (every {every}th aligned frame)", [ps.hand[k] for k in keep],
                  [ps.eye[k] for k in keep], ps.unit, {}, None, ps.notes)
    return sub, ps


def run_real(ps: PoseSet) -> list[dict]:
    rows = []
    A, B = relative_motions(ps.hand, ps.eye)
    truth = ps.truth.get("cam2gripper")
    default = calibrate_handeye(ps.hand, ps.eye)
    cands = [("dqverify default", default.X), ("dqverify paper", solve_handeye_axxb(A, B, method="paper").X)]
    cands += [(f"cv2 {m}", opencv_hand_eye(ps, c)) for m, c in HAND_EYE_METHODS.items()]
    for name, X in cands:
        rr, tr = residual_rms(A, B, X, X)
        re, te = errors(X, truth) if truth is not None else (None, None)
        rows.append({"dataset": ps.name, "model": "axxb", "method": name, "rot_err_deg": re, "trans_err": te,
                     "rot_res_rms_deg": rr, "trans_res_rms": tr, "unit": ps.unit, "n_poses": len(ps.hand),
                     "warnings": list(default.warnings) if name == "dqverify default" else None})
    Aa, Ba = ps.axyb()
    tX, tY = ps.truth.get("base2world"), ps.truth.get("gripper2cam")
    default = calibrate_handeye(ps.hand, ps.eye, model="axyb")
    p = solve_handeye_axyb(Aa, Ba, method="paper")
    cands = [("dqverify default", default.X, default.Y), ("dqverify paper", p.X, p.Y)]
    cands += [(f"cv2 {m}", *opencv_rwhe(ps, c)) for m, c in RWHE_METHODS.items()]
    for name, X, Y in cands:
        rr, tr = residual_rms(Aa, Ba, X, Y)
        ex = errors(X, tX) if tX is not None else (None, None)
        ey = errors(Y, tY) if tY is not None else (None, None)
        rows.append({"dataset": ps.name, "model": "axyb", "method": name, "rot_err_deg": ex[0], "trans_err": ex[1],
                     "rot_err_Y_deg": ey[0], "trans_err_Y": ey[1], "rot_res_rms_deg": rr, "trans_res_rms": tr,
                     "unit": ps.unit, "n_poses": len(ps.hand),
                     "warnings": list(default.warnings) if name == "dqverify default" else None})
    return rows


# --- printing ------------------------------------------------------------------------------------------

def fmt(v, digits=3):
    if v is None:
        return "-"
    if isinstance(v, float) and not np.isfinite(v):
        return "fail"
    return f"{v:.{digits}g}"


def _pair(values, k=0):
    return f"{fmt(values[k])}/{fmt(values[k + 1])}"


def print_tables(results: list[dict]) -> bool:
    ok = True
    for model, opencv, title in (("axxb", HAND_EYE_METHODS, "AX = XB (X = cam2gripper): median rotation error deg / "
                                                             "translation error mm"),
                                 ("axyb", RWHE_METHODS, "AX = YB (X = base2world, Y = gripper2cam): median "
                                                        "rotation error deg / translation error mm")):
        blocks = [("", 0)] if model == "axxb" else [("X ", 0), ("Y ", 2)]
        print(f"\n{title}")
        head = f"{'scenario':32s} {'':2s}{'default':>13s} {'paper':>13s} " + " ".join(f"{m:>13s}" for m in opencv) + \
               f" {'ratio':>11s}  verdict"
        print(head)
        print("-" * len(head))
        for res in results:
            s = res["summary"][model]
            med = s["median"]
            verdict_on = res["spec"].get("verdict", True)
            for label, k in blocks:
                ratio = f"{s['ratio'][k]:.2f}/{s['ratio'][k + 1]:.2f}"
                passed = all(r <= RATIO for r in s["ratio"][k:k + 2])
                verdict = ("PASS" if passed else "FAIL") if verdict_on else "-"
                if verdict_on and not passed:
                    ok = False
                best = f" best {s['best_opencv_method'][k]}/{s['best_opencv_method'][k + 1]}"
                print(f"{res['spec']['name'][:32]:32s} {label:2s}{_pair(med['default'], k):>13s} "
                      f"{_pair(med['paper'], k):>13s} " + " ".join(f"{_pair(med[m], k):>13s}" for m in opencv)
                      + f" {ratio:>11s}  {verdict}{best}")
    return ok


def print_robust(results: list[dict]) -> bool:
    ok = True
    names = {r["spec"]["name"]: r for r in results}
    for res in results:
        ref = res["spec"].get("reference")
        if not ref:
            continue
        base = names[ref]
        print(f"\n--robust on '{res['spec']['name']}' against '{ref}' (same seeds, same noise):")
        for model in ("axxb", "axyb"):
            rob = np.array(res["summary"][model]["median"]["default"])
            clean = np.array(base["summary"][model]["median"]["default"])
            ratio = rob / clean
            passed = bool(np.all(ratio <= RATIO))
            ok &= passed
            print(f"  {model}: robust {' / '.join(fmt(v) for v in rob)}, noise only {' / '.join(fmt(v) for v in clean)}, "
                  f"ratio {' / '.join(f'{v:.2f}' for v in ratio)}: {'PASS' if passed else 'FAIL'}; exactly the corrupted "
                  f"poses rejected in {100 * res['summary'][model]['rejected_exactly_the_corrupted']:.0f}% of the seeds")
    return ok


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=30,
                        help="seeds per scenario (default 30; twice as many for the cheap 3-5 pose scenarios and for "
                             "0.1 deg / 1 mm, the reference of the --robust scenario)")
    parser.add_argument("--coverage-seeds", type=int, default=200, help="seeds of the coverage run (default 200)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="worker processes (default 2)")
    parser.add_argument("--no-real", action="store_true", help="skip the real data sets")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    print(f"hand-eye benchmark: dqverify default (refined) and paper against OpenCV {cv2.__version__} "
          f"(numpy {np.__version__}, scipy {scipy.__version__}); {args.seeds} seeds per scenario, medians; "
          f"PASS = default within {RATIO}x of the best OpenCV method on rotation and translation")
    seeds_of = {}
    for k, spec in enumerate(SCENARIOS):
        seeds_of[spec["name"]] = [1000 * (k + 1) + s for s in range(args.seeds * spec.get("seeds_factor", 1))]
    for spec in SCENARIOS:
        if spec.get("reference"):               # the same seeds (and noise) as the reference scenario
            seeds_of[spec["name"]] = seeds_of[spec["reference"]]
    tasks = [(spec, seed) for spec in SCENARIOS for seed in seeds_of[spec["name"]]]
    pool = None
    if args.jobs > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("fork"))
    pool_map = (lambda f, xs: pool.map(f, xs, chunksize=4)) if pool else map
    runs = list(pool_map(_scenario_task, tasks))
    results, k = [], 0
    for spec in SCENARIOS:
        seeds = seeds_of[spec["name"]]
        results.append(summarize(spec, seeds, runs[k:k + len(seeds)]))
        k += len(seeds)
    ok = print_tables(results)
    ok &= print_robust(results)
    cov = coverage([900000 + s for s in range(args.coverage_seeds)], pool_map)
    if pool:
        pool.shutdown()
    print(f"\nuncertainty coverage of the 95% regions ({cov['seeds']} seeds, 20 poses, 0.1 deg / 1 mm; target about 0.95):")
    for model in ("axxb", "axyb"):
        print(f"  {model}: " + ", ".join(f"{k} {v:.3f}" for k, v in cov[model].items()))
    print("  per scenario, over its seeds (axxb: X rotation/translation; axyb: X rot/trans, Y rot/trans):")
    for r in results:
        cx, cy = r["summary"]["axxb"]["coverage"], r["summary"]["axyb"]["coverage"]
        if cx or cy:
            print(f"    {r['spec']['name'][:32]:32s} axxb " + ("/".join(f"{v:.2f}" for v in cx) if cx else "-")
                  + "   axyb " + ("/".join(f"{v:.2f}" for v in cy) if cy else "-"))
    real = []
    if not args.no_real:
        sub, _ = ethz_subsampled()
        for ps in (load_opencv_regression(), load_tabb(), sub):
            real.extend(run_real(ps))
        print("\nreal data (errors: to the known answer, or to Tabb's published X/Z; res: RMS residual of the "
              "equations, deg and data units)")
        head = f"{'dataset':40s} {'model':5s} {'method':16s} {'rot err':>9s} {'trans err':>9s} {'rot res':>9s} " \
               f"{'trans res':>9s} unit"
        print(head)
        print("-" * len(head))
        for row in real:
            print(f"{row['dataset'][:40]:40s} {row['model']:5s} {row['method']:16s} {fmt(row['rot_err_deg']):>9s} "
                  f"{fmt(row['trans_err']):>9s} {fmt(row['rot_res_rms_deg']):>9s} {fmt(row['trans_res_rms']):>9s} "
                  f"{row['unit']}")
            for w in row.get("warnings") or []:
                print(f"{'':40s}   warning: {w}")
    doc = {"schema": "dqverify.handeye-bench/2", "opencv": cv2.__version__, "numpy": np.__version__,
           "scipy": scipy.__version__, "ratio": RATIO, "scenarios": results, "coverage": cov, "real": real,
           "all_pass": bool(ok), "seconds": time.perf_counter() - start,
           "generated": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    out = HERE / "handeye-results.json"
    fd, tmp = tempfile.mkstemp(dir=HERE, prefix=".handeye-results.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(doc, fh, indent=1, default=float)
    os.chmod(tmp, 0o644)
    os.replace(tmp, out)
    plot(results, HERE / "handeye.png")
    print(f"\n{'every scenario PASSes' if ok else 'FAIL in some scenario (see above)'}; "
          f"{time.perf_counter() - start:.0f} s; wrote {out} and {HERE / 'handeye.png'}")
    return 0 if ok else 1


def plot(results: list[dict], path: Path) -> None:
    """Median error against noise level, per method (the noise sweep)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sweep = [r for r in results if r["spec"].get("sweep")]
    levels = [r["spec"]["rot"] for r in sweep]
    fig, axes = plt.subplots(3, 2, figsize=(11, 12))
    panels = [("axxb", 0, "AX = XB: X"), ("axyb", 0, "AX = YB: X"), ("axyb", 2, "AX = YB: Y")]
    for row, (model, k, title) in enumerate(panels):
        methods = ["default", "paper", *(HAND_EYE_METHODS if model == "axxb" else RWHE_METHODS)]
        for col, unit in enumerate(("rotation error (deg)", "translation error (mm)")):
            ax = axes[row, col]
            for m in methods:
                vals = [r["summary"][model]["median"][m][k + col] for r in sweep]
                style = {"default": dict(lw=2.5, color="k", marker="o"),
                         "paper": dict(lw=1.5, color="0.5", ls="--", marker="s")}.get(m, dict(lw=1, marker="."))
                ax.plot(levels, vals, label=f"dqverify {m}" if m in ("default", "paper") else f"cv2 {m}", **style)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("noise level: rotation deg (translation 10 mm per deg)")
            ax.set_ylabel(f"median {unit}")
            ax.set_title(title)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle(f"hand-eye, 20 poses: dqverify against OpenCV {cv2.__version__}, median over seeds")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
