"""Benchmark: dqverify's two-stage dual quaternion hand-eye solvers against OpenCV.

Compares :func:`numeric.handeye.solve_handeye_axxb` with ``cv2.calibrateHandEye`` (TSAI, PARK, HORAUD,
ANDREFF, DANIILIDIS) and :func:`numeric.handeye.solve_handeye_axyb` with
``cv2.calibrateRobotWorldHandEye`` (SHAH, LI), on synthetic data (noise-free and noisy, fixed
seeds recorded in the output) and on every real data set in ``../shared/handeye-data``.

Errors against ground truth (rotation angle in degrees, translation norm in data units) where it
is known: synthetic, the exact answer of opencv-regression-24871, and Tabb's published AA_RPI X/Z
(itself an estimate from a reprojection-error method, so "error" there means distance to it).
Residuals of A_i X = X B_i (A_i X = Y B_i) everywhere, computed the same way for every method.

Convention mapping (verified on the noise-free synthetic rows, which must agree to ~1e-12):
``calibrateHandEye(R/t_gripper2base = hand, R/t_target2cam = eye) -> cam2gripper`` is our X with
motion pairs A_ij = H_j^-1 H_i, B_ij = E_j E_i^-1 over all i < j;
``calibrateRobotWorldHandEye(R/t_world2cam = eye, R/t_base2gripper = inv(hand)) ->
(base2world, gripper2cam)`` is our (X, Y) with A_i = eye_i, B_i = inv(hand_i).

Writes ``bench/handeye-results.json`` and ``bench/handeye.png``.  Run: ``make bench-handeye``.
"""
from __future__ import annotations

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

from dqverify.numeric.handeye import (  # noqa: E402
    homogeneous, invert, relative_motions, rotation_angle_deg, rotation_from_quat, solve_handeye_axxb, solve_handeye_axyb,
)
from dqverify.numeric.handeye_data import PoseSet, load_ethz, load_opencv_regression, load_tabb  # noqa: E402

HAND_EYE_METHODS = {
    "TSAI": cv2.CALIB_HAND_EYE_TSAI, "PARK": cv2.CALIB_HAND_EYE_PARK, "HORAUD": cv2.CALIB_HAND_EYE_HORAUD,
    "ANDREFF": cv2.CALIB_HAND_EYE_ANDREFF, "DANIILIDIS": cv2.CALIB_HAND_EYE_DANIILIDIS,
}
RWHE_METHODS = {"SHAH": cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH, "LI": cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI}

#: Seeds of the synthetic data (recorded in the results JSON).
SYNTHETIC_SEEDS = (20240601, 20240602, 20240603, 20240604, 20240605)
NOISE_ROT_DEG = 0.2       # per-pose rotation noise (std of each axis-angle component, degrees)
NOISE_TRANS = 0.002       # per-pose translation noise (std per coordinate, units of the 1.0-scale scene)
N_POSES = 12


# --- synthetic data ---------------------------------------------------------------------------------

def random_transform(rng: np.random.Generator, tscale: float = 1.0) -> np.ndarray:
    q = rng.standard_normal(4)
    return homogeneous(rotation_from_quat(q / np.linalg.norm(q)), rng.standard_normal(3) * tscale)


def perturb(rng: np.random.Generator, T: np.ndarray, rot_deg: float, trans: float) -> np.ndarray:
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
    # robot-world/hand-eye truth: base2world = inv(W) (world = target), gripper2cam = inv(X)
    return PoseSet(f"synthetic-{seed}", hand, eye, "unit",
                   {"cam2gripper": X, "base2world": invert(W), "gripper2cam": invert(X)})


# --- running the methods -----------------------------------------------------------------------------

def opencv_hand_eye(ps: PoseSet, method: int) -> np.ndarray:
    R, t = cv2.calibrateHandEye([h[:3, :3] for h in ps.hand], [h[:3, 3:4].copy() for h in ps.hand],
                                [e[:3, :3] for e in ps.eye], [e[:3, 3:4].copy() for e in ps.eye], method=method)
    return homogeneous(R, t.ravel())


def opencv_rwhe(ps: PoseSet, method: int):
    b2g = [invert(h) for h in ps.hand]
    Rb, tb, Rg, tg = cv2.calibrateRobotWorldHandEye([e[:3, :3] for e in ps.eye], [e[:3, 3:4].copy() for e in ps.eye],
                                                    [b[:3, :3] for b in b2g], [b[:3, 3:4].copy() for b in b2g],
                                                    method=method)
    return homogeneous(Rb, tb.ravel()), homogeneous(Rg, tg.ravel())


def errors(est: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    if not np.all(np.isfinite(est)):
        return float("nan"), float("nan")
    return (rotation_angle_deg(est[:3, :3].T @ truth[:3, :3]), float(np.linalg.norm(est[:3, 3] - truth[:3, 3])))


def residual_rms(A, B, X, Y) -> tuple[float, float]:
    if not np.all(np.isfinite(X)) or not np.all(np.isfinite(Y)):
        return float("nan"), float("nan")
    rot, tra = [], []
    for a, b in zip(A, B):
        left, right = a @ X, Y @ b
        rot.append(rotation_angle_deg(left[:3, :3].T @ right[:3, :3]))
        tra.append(np.linalg.norm(left[:3, 3] - right[:3, 3]))
    return float(np.sqrt(np.mean(np.square(rot)))), float(np.sqrt(np.mean(np.square(tra))))


def run_dataset(ps: PoseSet) -> list[dict]:
    """All methods on one pose set; OpenCV always sees all pairs i < j of ps.hand/ps.eye."""
    rows = []
    A, B = relative_motions(ps.hand, ps.eye)            # all pairs, as OpenCV forms them
    truth = ps.truth.get("cam2gripper")
    candidates = []
    t0 = time.perf_counter()
    ours = solve_handeye_axxb(A, B)
    candidates.append(("dqverify axxb", ours.X, time.perf_counter() - t0))
    for name, code in HAND_EYE_METHODS.items():
        t0 = time.perf_counter()
        X = opencv_hand_eye(ps, code)
        candidates.append((f"cv2 {name}", X, time.perf_counter() - t0))
    for name, X, seconds in candidates:
        rr, tr = residual_rms(A, B, X, X)
        re, te = errors(X, truth) if truth is not None else (None, None)
        rows.append({"dataset": ps.name, "model": "axxb", "method": name, "rot_err_deg": re, "trans_err": te,
                     "rot_res_rms_deg": rr, "trans_res_rms": tr, "unit": ps.unit, "seconds": seconds,
                     "n_poses": len(ps.hand), "n_motions": len(A)})
    Aa, Ba = ps.axyb()
    tX, tY = ps.truth.get("base2world"), ps.truth.get("gripper2cam")
    candidates = []
    t0 = time.perf_counter()
    r = solve_handeye_axyb(Aa, Ba)
    candidates.append(("dqverify axyb", r.X, r.Y, time.perf_counter() - t0))
    for name, code in RWHE_METHODS.items():
        t0 = time.perf_counter()
        X, Y = opencv_rwhe(ps, code)
        candidates.append((f"cv2 {name}", X, Y, time.perf_counter() - t0))
    for name, X, Y, seconds in candidates:
        rr, tr = residual_rms(Aa, Ba, X, Y)
        ex = errors(X, tX) if tX is not None else (None, None)
        ey = errors(Y, tY) if tY is not None else (None, None)
        rows.append({"dataset": ps.name, "model": "axyb", "method": name, "rot_err_deg": ex[0], "trans_err": ex[1],
                     "rot_err_Y_deg": ey[0], "trans_err_Y": ey[1], "rot_res_rms_deg": rr, "trans_res_rms": tr,
                     "unit": ps.unit, "seconds": seconds, "n_poses": len(ps.hand), "n_motions": len(Aa)})
    return rows


def ethz_subsampled(every: int = 15) -> PoseSet:
    """ETH aligned frames, every ``every``-th (0.5 s), so that all-pairs input stays small."""
    ps = load_ethz()
    keep = list(range(0, len(ps.hand), every))
    sub = PoseSet(f"{ps.name} (every {every}th aligned frame)", [ps.hand[k] for k in keep],
                  [ps.eye[k] for k in keep], ps.unit, {}, None, ps.notes)
    return sub, ps


def fmt(v, digits=4):
    if v is None:
        return "-"
    if isinstance(v, float) and not np.isfinite(v):
        return "nan"
    return f"{v:.{digits}g}"


def main() -> int:
    all_rows, meta = [], {}
    sets = [synthetic_poseset(SYNTHETIC_SEEDS[0])]
    sets += [synthetic_poseset(s, rot_deg=NOISE_ROT_DEG, trans=NOISE_TRANS) for s in SYNTHETIC_SEEDS]
    for k, s in enumerate(sets):
        if k:
            s.name = f"synthetic-noisy-{SYNTHETIC_SEEDS[k - 1]}"
        else:
            s.name = f"synthetic-noisefree-{SYNTHETIC_SEEDS[0]}"
    sets.append(load_opencv_regression())
    sets.append(load_tabb())
    ethz_sub, ethz_full = ethz_subsampled()
    sets.append(ethz_sub)
    for ps in sets:
        all_rows.extend(run_dataset(ps))
    # our default ETH pairs (strided) for reference
    A, B = ethz_full.motions()
    r = solve_handeye_axxb(A, B)
    all_rows.append({"dataset": ethz_full.name + " (strided pairs, our default)", "model": "axxb",
                     "method": "dqverify axxb", "rot_err_deg": None, "trans_err": None,
                     "rot_res_rms_deg": r.rotation_rms_deg, "trans_res_rms": r.translation_rms, "unit": "m",
                     "seconds": None, "n_poses": len(ethz_full.hand), "n_motions": len(A), "X": r.X.tolist()})
    meta["ethz_notes"] = ethz_full.notes

    # aggregate the noisy synthetic runs: mean errors per method
    summary = {}
    for row in all_rows:
        if row["dataset"].startswith("synthetic-noisy"):
            key = (row["model"], row["method"])
            summary.setdefault(key, []).append((row["rot_err_deg"], row["trans_err"]))
    noisy_summary = [{"model": m, "method": meth, "mean_rot_err_deg": float(np.nanmean([v[0] for v in vals])),
                      "mean_trans_err": float(np.nanmean([v[1] for v in vals]))}
                     for (m, meth), vals in summary.items()]

    header = f"{'dataset':44s} {'model':5s} {'method':16s} {'rot err':>10s} {'trans err':>10s} " \
             f"{'rot res':>10s} {'trans res':>10s} unit"
    print(header)
    print("-" * len(header))
    for row in all_rows:
        print(f"{row['dataset'][:44]:44s} {row['model']:5s} {row['method']:16s} {fmt(row['rot_err_deg']):>10s} "
              f"{fmt(row['trans_err']):>10s} {fmt(row['rot_res_rms_deg']):>10s} {fmt(row['trans_res_rms']):>10s} "
              f"{row['unit']}")
    print("\nnoisy synthetic, mean over seeds", SYNTHETIC_SEEDS, f"(rot noise {NOISE_ROT_DEG} deg, "
          f"trans noise {NOISE_TRANS}):")
    for s in noisy_summary:
        print(f"  {s['model']:5s} {s['method']:16s} rot {s['mean_rot_err_deg']:.4g} deg  trans {s['mean_trans_err']:.4g}")
    print("rot err / trans err: distance to ground truth (tabb: to the published AA_RPI X/Z); "
          "res: RMS residual of AX = XB / AX = YB (deg, data units)")

    doc = {"schema": "dqverify.handeye-bench/1", "opencv": cv2.__version__, "numpy": np.__version__,
           "seeds": list(SYNTHETIC_SEEDS), "noise": {"rot_deg": NOISE_ROT_DEG, "trans": NOISE_TRANS},
           "n_synthetic_poses": N_POSES, "rows": all_rows, "noisy_summary": noisy_summary, "meta": meta,
           "generated": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    out = HERE / "handeye-results.json"
    fd, tmp = tempfile.mkstemp(dir=HERE, prefix=".handeye-results.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(doc, fh, indent=1, default=float)
    os.chmod(tmp, 0o644)
    os.replace(tmp, out)
    plot(all_rows, HERE / "handeye.png")
    print(f"wrote {out} and {HERE / 'handeye.png'}")
    return 0


def plot(rows, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    datasets = []
    for r in rows:
        if r["dataset"] not in datasets:
            datasets.append(r["dataset"])
    fig, axes = plt.subplots(1, 2, figsize=(15, 6))
    for ax, key, label in ((axes[0], "rot_res_rms_deg", "rotation residual RMS (deg)"),
                           (axes[1], "trans_res_rms", "translation residual RMS (data units, relative to ours)")):
        methods = []
        for r in rows:
            if r["method"] not in methods:
                methods.append(r["method"])
        width = 0.8 / len(methods)
        for k, meth in enumerate(methods):
            vals = []
            for d in datasets:
                match = [r for r in rows if r["dataset"] == d and r["method"] == meth]
                v = match[0][key] if match else np.nan
                if key == "trans_res_rms":
                    ours = [r for r in rows if r["dataset"] == d and r["method"].startswith("dqverify")
                            and (not match or r["model"] == match[0]["model"])]
                    base = ours[0][key] if ours else np.nan
                    v = v / base if base and np.isfinite(base) and base > 0 else np.nan
                vals.append(v if v is not None else np.nan)
            ax.bar(np.arange(len(datasets)) + k * width, vals, width, label=meth)
        ax.set_yscale("log")
        ax.set_xticks(np.arange(len(datasets)) + 0.4)
        ax.set_xticklabels([d[:22] for d in datasets], rotation=60, ha="right", fontsize=7)
        ax.set_ylabel(label)
    axes[0].legend(fontsize=7, ncol=2)
    fig.suptitle(f"hand-eye: dqverify two-stage DQ solvers vs OpenCV {cv2.__version__}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
