"""Hand-eye calibration (paper sdqo, Section 5, and issue #17): numeric.handeye, numeric.handeye_data, the CLI.

Seeds are fixed in the test bodies.  Tolerances, as measured (OpenCV 5.1.0, numpy 2.x):
* noise-free synthetic: our X, Y within 1e-9 of the truth (observed ~1e-15), OpenCV within 1e-6
  of ours (observed ~1e-14);
* noisy synthetic (0.2 deg / 0.002 per pose, 5 seeds): mean error of the default method within
  1.2x of the best OpenCV method's mean, of the paper's method within 1.5x (observed ratios of the
  paper's method about 1.15 rotation (ANDREFF best) and 1.4 translation);
* one small seeded scenario of each kind of the benchmark (bench/handeye.py: noise, 2 corrupted
  poses with robust=True, axes within 5 deg, small rotations, 4 poses, 40 poses): median of the
  default within 1.2x of the best OpenCV method's, as the benchmark demands;
* opencv-regression-24871: the exact answer to 1e-9 (observed 2e-15);
* tabb vs the published AA_RPI X/Z: paper's method observed 0.545 / 0.503 deg and 33.6 / 36.9 /
  34.8 mm (asserted < 0.6 deg and < 40 mm); the default's residuals within 2% of the paper's;
* ``method="paper"`` agrees with an independent mpmath implementation of paper sdqo's two-stage method
  written in this file (to 1e-10 asserted on noisy poses), which is itself exact on noise-free poses
  (1e-12 asserted), and ``method="paper"`` recovers the truth on noise-free poses (1e-9).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

from dqverify.numeric.handeye import (
    DegenerateMotionError, calibrate_handeye, check_frame_convention, dq_mul, homogeneous, homogeneous_to_dq, invert,
    paper_formulation_determines_dual_part, region_contains, rotation_angle_deg, rotation_from_quat,
    rotation_matrix, solve_handeye_axxb, solve_handeye_axyb,
)
from dqverify.numeric import handeye_data as hd

import cv2  # noqa: E402  (the test extra installs opencv-python-headless; a missing one must fail)

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
import handeye as bench  # noqa: E402  (bench/handeye.py: synthetic data and OpenCV wrappers)

DATA = hd.DATA_ROOT
# The data ship in the repository (data/handeye/): a missing copy is a failure, not a skip.
needs_data = pytest.mark.usefixtures("handeye_data_present")


@pytest.fixture
def handeye_data_present():
    assert DATA.is_dir(), f"hand-eye data missing at {DATA} (shipped in data/handeye/)"


def rot_err(M, T):
    return rotation_angle_deg(M[:3, :3].T @ T[:3, :3])


def trans_err(M, T):
    return float(np.linalg.norm(M[:3, 3] - T[:3, 3]))


# --- conversions ------------------------------------------------------------------------------------

def test_dq_conversion_is_homomorphism_and_unit():
    rng = np.random.default_rng(11)
    for _ in range(20):
        T1, T2 = bench.random_transform(rng), bench.random_transform(rng)
        x1, x2 = homogeneous_to_dq(T1), homogeneous_to_dq(T2)
        x12 = homogeneous_to_dq(T1 @ T2)
        prod = dq_mul(x1, x2)
        assert min(np.abs(prod - x12).max(), np.abs(prod + x12).max()) < 1e-12
        assert abs(np.linalg.norm(x1[:4]) - 1) < 1e-12 and abs(np.dot(x1[:4], x1[4:])) < 1e-12   # (5), (6)


# --- noise-free synthetic ----------------------------------------------------------------------------

@pytest.mark.parametrize("seed", [1, 2, 3])
def test_axxb_noise_free_recovers_X(seed):
    ps = bench.synthetic_poseset(seed, n=8)
    A, B = ps.motions()
    r = solve_handeye_axxb(A, B)
    X = ps.truth["cam2gripper"]
    assert np.abs(r.X - X).max() < 1e-9
    assert r.rotation_rms_deg < 1e-9 and r.translation_rms < 1e-9
    assert r.eigen_gap > 1e-3


@pytest.mark.parametrize("seed", [4, 5, 6])
def test_axyb_noise_free_recovers_X_and_Y(seed):
    ps = bench.synthetic_poseset(seed, n=8)
    A, B = ps.axyb()
    r = solve_handeye_axyb(A, B)
    assert np.abs(r.X - ps.truth["base2world"]).max() < 1e-9
    assert np.abs(r.Y - ps.truth["gripper2cam"]).max() < 1e-9


@pytest.mark.parametrize("stage2", ["dual", "translation"])
def test_both_stage2_forms_exact_on_noise_free(stage2):
    ps = bench.synthetic_poseset(7, n=6)
    assert np.abs(solve_handeye_axxb(*ps.motions(), stage2=stage2).X - ps.truth["cam2gripper"]).max() < 1e-9
    r = solve_handeye_axyb(*ps.axyb(), stage2=stage2)
    assert np.abs(r.Y - ps.truth["gripper2cam"]).max() < 1e-9


@pytest.mark.parametrize("method", ["PARK", "TSAI", "HORAUD", "ANDREFF", "DANIILIDIS"])
def test_opencv_hand_eye_agrees_on_noise_free(method):
    """Pins the convention mapping: gripper2base = hand, target2cam = eye, cam2gripper = X."""
    ps = bench.synthetic_poseset(8, n=8)
    ours = solve_handeye_axxb(*ps.motions()).X
    theirs = bench.opencv_hand_eye(ps, bench.HAND_EYE_METHODS[method])
    assert np.abs(ours - theirs).max() < 1e-6


@pytest.mark.parametrize("method", ["SHAH", "LI"])
def test_opencv_robot_world_agrees_on_noise_free(method):
    ps = bench.synthetic_poseset(9, n=8)
    r = solve_handeye_axyb(*ps.axyb())
    X, Y = bench.opencv_rwhe(ps, bench.RWHE_METHODS[method])
    assert np.abs(r.X - X).max() < 1e-6 and np.abs(r.Y - Y).max() < 1e-6


# --- noisy synthetic ---------------------------------------------------------------------------------

NOISY_SEEDS = (20240601, 20240602, 20240603, 20240604, 20240605)
RATIO = {"refined": 1.2, "paper": 1.5}   # ours at most this times the best OpenCV method (mean over NOISY_SEEDS)


def _mean_errors(model, method):
    errs = {}
    for seed in NOISY_SEEDS:
        ps = bench.synthetic_poseset(seed, rot_deg=0.2, trans=0.002)
        if model == "axxb":
            T = ps.truth["cam2gripper"]
            cands = {"ours": solve_handeye_axxb(*ps.motions(), method=method, uncertainty=False).X}
            cands.update({m: bench.opencv_hand_eye(ps, c) for m, c in bench.HAND_EYE_METHODS.items()})
            for k, X in cands.items():
                errs.setdefault(k, []).append((rot_err(X, T), trans_err(X, T)))
        else:
            tX, tY = ps.truth["base2world"], ps.truth["gripper2cam"]
            r = solve_handeye_axyb(*ps.axyb(), method=method, uncertainty=False)
            cands = {"ours": (r.X, r.Y)}
            cands.update({m: bench.opencv_rwhe(ps, c) for m, c in bench.RWHE_METHODS.items()})
            for k, (X, Y) in cands.items():
                errs.setdefault(k, []).append((rot_err(X, tX) + rot_err(Y, tY), trans_err(X, tX) + trans_err(Y, tY)))
    return {k: np.mean(v, axis=0) for k, v in errs.items()}


@pytest.mark.parametrize("method", ["refined", "paper"])
@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_noisy_within_factor_of_best_opencv(model, method):
    means = _mean_errors(model, method)
    ours = means.pop("ours")
    best_rot = min(v[0] for v in means.values())
    best_trans = min(v[1] for v in means.values())
    assert ours[0] <= RATIO[method] * best_rot, (ours, means)
    assert ours[1] <= RATIO[method] * best_trans, (ours, means)
    assert ours[0] < 0.5 and ours[0] > 0      # sanity: noise really entered


# --- invariances -------------------------------------------------------------------------------------

def _scale(T, s):
    T = np.array(T, float)
    T[:3, 3] *= s
    return T


@pytest.mark.parametrize("method,tol", [("paper", 1e-12), ("refined", 1e-9)])
@pytest.mark.parametrize("seed", [21, 22])
def test_translation_unit_invariance(seed, method, tol):
    """The paper's method is unit-invariant to rounding; the refinement's weights scale with the
    translations, so it is invariant up to the optimizer's tolerance."""
    ps = bench.synthetic_poseset(seed, rot_deg=0.3, trans=0.003)
    A, B = ps.motions()
    r_m = solve_handeye_axxb(A, B, method=method)
    r_mm = solve_handeye_axxb([_scale(a, 1000) for a in A], [_scale(b, 1000) for b in B], method=method)
    assert np.abs(r_mm.X[:3, :3] - r_m.X[:3, :3]).max() < tol
    assert np.abs(r_mm.X[:3, 3] - 1000 * r_m.X[:3, 3]).max() < 1e3 * tol
    assert abs(r_mm.rotation_rms_deg - r_m.rotation_rms_deg) < 1e-9
    assert abs(r_mm.translation_rms - 1000 * r_m.translation_rms) < 1e-6
    Aa, Ba = ps.axyb()
    y_m = solve_handeye_axyb(Aa, Ba, method=method)
    y_mm = solve_handeye_axyb([_scale(a, 1000) for a in Aa], [_scale(b, 1000) for b in Ba], method=method)
    assert np.abs(y_mm.Y[:3, :3] - y_m.Y[:3, :3]).max() < tol
    assert np.abs(y_mm.Y[:3, 3] - 1000 * y_m.Y[:3, 3]).max() < 1e3 * tol
    assert np.abs(y_mm.X[:3, 3] - 1000 * y_m.X[:3, 3]).max() < 1e3 * tol
    if method == "refined":
        assert y_mm.uncertainty["Y"]["translation_bound"] == pytest.approx(1000 * y_m.uncertainty["Y"]["translation_bound"],
                                                                           rel=1e-6)
        assert r_mm.uncertainty["X"]["rotation_bound_deg"] == pytest.approx(r_m.uncertainty["X"]["rotation_bound_deg"],
                                                                            rel=1e-6)


@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_quaternion_sign_flips_do_not_change_result(model):
    rng = np.random.default_rng(31)
    ps = bench.synthetic_poseset(32, rot_deg=0.3, trans=0.003)
    A, B = ps.motions() if model == "axxb" else ps.axyb()
    solve = solve_handeye_axxb if model == "axxb" else solve_handeye_axyb
    a = [homogeneous_to_dq(T) for T in A]
    b = [homogeneous_to_dq(T) for T in B]
    ref = solve(a, b)
    for _ in range(5):
        fa = [x * rng.choice([-1, 1]) for x in a]
        fb = [x * rng.choice([-1, 1]) for x in b]
        r = solve(fa, fb)
        assert np.abs(r.X - ref.X).max() < 1e-12
        if model == "axyb":
            assert np.abs(r.Y - ref.Y).max() < 1e-12
    # and the matrices give the same answer as the 8-vectors
    assert np.abs(solve(A, B).X - ref.X).max() < 1e-12


def test_near_180_degree_rotations_with_noise():
    """Scalar parts near 0: the first sign choice can be wrong; the re-signing pass must fix it."""
    rng = np.random.default_rng(41)
    X = bench.random_transform(rng, 0.3)
    A, B = [], []
    for k in range(8):
        axis = rng.standard_normal(3)
        Ak = homogeneous(rotation_matrix(axis, np.radians(179.7)), rng.standard_normal(3))
        Bk = invert(X) @ Ak @ X
        A.append(bench.perturb(rng, Ak, 0.3, 0.001))
        B.append(bench.perturb(rng, Bk, 0.3, 0.001))
    r = solve_handeye_axxb(A, B)
    assert rot_err(r.X, X) < 0.2                     # observed 0.125 deg
    # The scalar-part rule alone (one pass: all s_i = +1 here) is spoiled by one pair whose noisy
    # scalar parts straddle 0; the re-signing pass flips it and halves the error (0.252 -> 0.125 deg).
    from dqverify.numeric.handeye import _axxb_stage1
    a = np.array([homogeneous_to_dq(T) for T in A])
    b = np.array([homogeneous_to_dq(T) for T in B])
    q_naive, _, _, _ = _axxb_stage1(a, b, max_iter=1)
    q_fixed, _, s_fixed, iterations = _axxb_stage1(a, b)
    assert iterations >= 2 and np.any(s_fixed != np.where(a[:, 0] * b[:, 0] < 0, -1.0, 1.0))
    X_naive = homogeneous(rotation_from_quat(q_naive), [0, 0, 0])
    assert rot_err(X_naive, X) > 1.5 * rot_err(r.X, X)


# --- degenerate motions ------------------------------------------------------------------------------

def _pure_translations(n=5, seed=51):
    rng = np.random.default_rng(seed)
    X = bench.random_transform(rng)
    A = [homogeneous(np.eye(3), rng.standard_normal(3)) for _ in range(n)]
    return A, [invert(X) @ a @ X for a in A], X


def _single_axis(n=5, seed=52):
    rng = np.random.default_rng(seed)
    X = bench.random_transform(rng)
    axis = rng.standard_normal(3)
    A = [homogeneous(rotation_matrix(axis, rng.uniform(0.3, 2.5)), rng.standard_normal(3)) for _ in range(n)]
    return A, [invert(X) @ a @ X for a in A], X


def test_degenerate_pure_translations():
    A, B, _ = _pure_translations()
    with pytest.raises(DegenerateMotionError, match="pure translations"):
        solve_handeye_axxb(A, B)


def test_degenerate_single_axis():
    A, B, _ = _single_axis()
    with pytest.raises(DegenerateMotionError, match="single rotation axis"):
        solve_handeye_axxb(A, B)


def test_degenerate_one_motion():
    A, B, _ = _single_axis(n=1)
    with pytest.raises(DegenerateMotionError, match="at least 2 motion pairs"):
        solve_handeye_axxb(A, B)
    assert issubclass(DegenerateMotionError, ValueError)


def test_degenerate_axyb():
    rng = np.random.default_rng(53)
    Xw, Y = bench.random_transform(rng), bench.random_transform(rng)
    R0 = rotation_from_quat(rng.standard_normal(4))
    Bt = [homogeneous(R0, rng.standard_normal(3)) for _ in range(5)]
    with pytest.raises(DegenerateMotionError, match="pure translations"):
        solve_handeye_axyb([Y @ b @ invert(Xw) for b in Bt], Bt)
    axis = rng.standard_normal(3)
    Ba = [homogeneous(rotation_matrix(axis, rng.uniform(0, 3)), rng.standard_normal(3)) for _ in range(5)]
    with pytest.raises(DegenerateMotionError, match="single rotation axis"):
        solve_handeye_axyb([Y @ b @ invert(Xw) for b in Ba], Ba)
    with pytest.raises(DegenerateMotionError, match="at least 3 poses"):
        solve_handeye_axyb(Ba[:2], Ba[:2])


# --- the paper's formulation (28) as printed ---------------------------------------------------------

def test_printed_formulation_does_not_determine_dual_part_noisy():
    ps = bench.synthetic_poseset(61, rot_deg=0.3, trans=0.003)
    out = paper_formulation_determines_dual_part(*ps.motions())
    assert out["determined"] is False and out["stage2_nullity"] == 3
    assert out["stage2_gradient_norm"] <= out["stage2_gradient_tol"]
    # control: along the infeasible direction x_d = x the dual part does change (by lambda_min > 0),
    # so the flatness comes from the unit condition (6), not from a vanishing objective.
    assert out["infeasible_direction_derivative"] > 1e3 * out["stage2_gradient_tol"]
    assert abs(out["infeasible_direction_derivative"] - out["stage1_eigenvalues"][0]) < 1e-9
    assert out["least_squares_stage2_nullity"] == 0 and out["least_squares_determined"] is True
    out_y = paper_formulation_determines_dual_part(*ps.axyb(), model="axyb")
    assert out_y["stage2_nullity"] == 6 and out_y["determined"] is False
    assert out_y["least_squares_stage2_nullity"] == 0


def test_printed_formulation_noise_free_and_degenerate():
    ps = bench.synthetic_poseset(62, n=6)
    out = paper_formulation_determines_dual_part(*ps.motions())
    assert out["stage2_nullity"] == 3 and not out["determined"] and out["least_squares_stage2_nullity"] == 0
    A, B, _ = _single_axis(n=4)
    par = paper_formulation_determines_dual_part(A, B)
    assert par["least_squares_stage2_nullity"] == 1 and not par["least_squares_determined"]
    assert par["stage1_minimizer_multiplicity"] == 2
    one = paper_formulation_determines_dual_part(A[:1], B[:1])
    assert one["least_squares_stage2_nullity"] == 1 and not one["determined"]


# --- real data ---------------------------------------------------------------------------------------

@needs_data
def test_opencv_regression_known_answer():
    ps = hd.load_opencv_regression()
    assert len(ps.hand) == 4
    A, B = ps.motions()
    angles = sorted(rotation_angle_deg(a) for a in A)
    assert max(angles) > 175                      # the quaternion-sign edge case is present
    r = solve_handeye_axxb(A, B)
    assert np.abs(r.X - ps.truth["cam2gripper"]).max() < 1e-9
    r2 = solve_handeye_axyb(*ps.axyb())
    assert r2.rotation_rms_deg < 1e-9 and r2.translation_rms < 1e-9
    assert np.abs(invert(r2.Y) - ps.truth["cam2gripper"]).max() < 1e-9


@needs_data
def test_tabb_against_published():
    ps = hd.load_tabb()
    assert len(ps.hand) == len(ps.eye) == 88
    # README check: the published X, Z give mean rotation angle 0.388 deg on A_i X = Z B_i
    Aa, Ba = ps.axyb()
    Xp, Zp = ps.truth["base2world"], ps.truth["gripper2cam"]
    pub = np.mean([rotation_angle_deg((a @ Xp)[:3, :3].T @ (Zp @ b)[:3, :3]) for a, b in zip(Aa, Ba)])
    assert abs(pub - 0.3878) < 1e-3
    r = solve_handeye_axyb(Aa, Ba, method="paper")
    assert rot_err(r.X, Xp) < 0.6 and rot_err(r.Y, Zp) < 0.6
    assert trans_err(r.X, Xp) < 40 and trans_err(r.Y, Zp) < 40
    assert np.mean(r.rotation_residuals_deg) <= pub + 0.05
    rx = solve_handeye_axxb(*ps.motions(), method="paper")
    assert rot_err(rx.X, ps.truth["cam2gripper"]) < 0.6 and trans_err(rx.X, ps.truth["cam2gripper"]) < 40
    # the default (refined) minimizes the metric residual: it fits about as well (the published X, Z
    # come from reprojection errors, not from this model, so the distance to them is no criterion)
    for paper, default in ((r, solve_handeye_axyb(Aa, Ba)), (rx, solve_handeye_axxb(*ps.motions()))):
        assert default.rotation_rms_deg <= 1.02 * paper.rotation_rms_deg
        assert default.translation_rms <= 1.02 * paper.translation_rms


@needs_data
def test_ethz_alignment_and_solution():
    ps = hd.load_ethz()
    assert abs(ps.truth["time_offset_s"] - (-0.02)) <= 0.01 + 1e-9     # README: -0.02 s
    assert len(ps.pairs) > 50
    r = solve_handeye_axxb(*ps.motions())
    from scipy.spatial.transform import Rotation
    q = Rotation.from_matrix(r.X[:3, :3]).as_quat()                     # (x, y, z, w)
    ref = np.array([0.607, -0.372, 0.366, -0.599])                      # README
    q = q if np.dot(q, ref) > 0 else -q
    assert np.degrees(2 * np.arcsin(min(1.0, np.linalg.norm(q - ref) / 2))) < 2.0
    assert np.linalg.norm(r.X[:3, 3] - np.array([-0.001, -0.019, 0.005])) < 0.02   # README: ~5 mm scatter
    assert r.rotation_rms_deg < 2.0


@needs_data
def test_ethz_wrong_convention_is_inconsistent():
    """README: reading the eye file as T_E_W (not inverting) gives inconsistent results."""
    t_h, hand = hd.read_pose_csv(next((DATA / "ethz-asl-robot-arm-real").glob("*hinge.csv")))
    t_e, eye = hd.read_pose_csv(next((DATA / "ethz-asl-robot-arm-real").glob("*target_ir.csv")))
    wrong = hd.ethz_poseset(t_h, hand, t_e, [invert(T) for T in eye], offset=-0.02)
    right = hd.ethz_poseset(t_h, hand, t_e, eye, offset=-0.02)
    assert solve_handeye_axxb(*wrong.motions()).rotation_rms_deg > 5 * solve_handeye_axxb(*right.motions()).rotation_rms_deg


def test_slerp_alignment_on_synthetic_stream():
    """The interpolation and offset estimate recover a known shift on a smooth synthetic stream."""
    rng = np.random.default_rng(71)
    X = bench.random_transform(rng, 0.1)
    W = bench.random_transform(rng)

    def hand_at(t):
        w = np.array([np.sin(1.3 * t), np.cos(0.7 * t), 0.5 * np.sin(0.9 * t + 1)])
        return homogeneous(rotation_matrix(w, 0.8 + 0.6 * np.sin(0.5 * t)), [0.3 * np.sin(t), 0.2 * np.cos(t), 0.1 * t])

    t_h = np.arange(0, 20, 0.02)
    t_e = np.arange(0.5, 19.5, 1 / 30)
    shift = 0.035          # camera stamps lag: the pose seen at t_e happened at t_e - shift
    hand = [hand_at(t) for t in t_h]
    eye_w = [invert(invert(X) @ invert(hand_at(t - shift)) @ W) for t in t_e]        # T_W_E
    grid = np.round(np.arange(-0.1, 0.1001, 0.005), 6)
    off, _ = hd.estimate_time_offset(t_h, hand, t_e, [invert(T) for T in eye_w], grid=grid)
    assert abs(off - (-shift)) <= 0.005 + 1e-9
    ps = hd.ethz_poseset(t_h, hand, t_e, eye_w, offset=-shift)
    assert rot_err(solve_handeye_axxb(*ps.motions()).X, X) < 0.05


# --- command line ------------------------------------------------------------------------------------

def _parser():
    from dqverify.cli.handeye import add_parser as add_handeye_parser
    p = argparse.ArgumentParser(prog="dqverify")
    add_handeye_parser(p.add_subparsers(dest="command"))
    return p


@needs_data
def test_cli_opencv_poses_writes_json(tmp_path, capsys):
    from dqverify.cli.handeye import run as run_handeye
    poses = DATA / "opencv-regression-24871" / "poses.json"
    out = tmp_path / "he.json"
    code = run_handeye(_parser().parse_args(["handeye", "--robot", str(poses), "--camera", str(poses),
                                             "--output", str(out)]))
    assert code == 0
    doc = json.loads(out.read_text())
    assert doc["schema"] == "dqverify.handeye/1" and doc["model"] == "axxb"
    X = np.array(doc["result"]["X"])
    assert np.abs(X - np.array(doc["known_answer"]["X"])).max() < 1e-9
    assert doc["result"]["residuals"]["rotation_deg"]["rms"] < 1e-9
    assert not list(tmp_path.glob(".he.json.*"))                     # no temp file left behind
    text = capsys.readouterr().out
    assert "X (camera -> gripper" in text and "rotation residual" in text
    code = run_handeye(_parser().parse_args(["handeye", "--robot", str(poses), "--camera", str(poses),
                                             "--model", "axyb", "--format", "json"]))
    assert code == 0 and json.loads(capsys.readouterr().out)["result"]["Y"] is not None


def _tabb_files(tmp_path, n_robot, n_cam):
    src = DATA / "tabb-rwhe-dataset1"
    blocks = (src / "robot_cali.txt").read_text().split("\n\n")
    first, rest = blocks[0].split("\n", 1)
    mats = [rest] + blocks[1:]
    mats = [m.strip() for m in mats if m.strip()][:n_robot]
    robot = tmp_path / "robot.txt"
    robot.write_text(f"{n_robot}\n" + "\n\n".join(mats) + "\n")
    lines = (src / "cali.txt").read_text().splitlines()
    cam = tmp_path / "cali.txt"
    cam.write_text(f"{n_cam}\n" + "\n".join(lines[1:1 + n_cam]) + "\n")
    return robot, cam


@needs_data
def test_cli_bad_inputs(tmp_path):
    from dqverify.cli.errors import UsageError
    from dqverify.cli.handeye import run as run_handeye
    poses = DATA / "opencv-regression-24871" / "poses.json"

    def run(*argv):
        return run_handeye(_parser().parse_args(["handeye", *map(str, argv)]))

    with pytest.raises(UsageError, match="no such file"):
        run("--robot", tmp_path / "missing.txt", "--camera", poses)
    robot, cam = _tabb_files(tmp_path, 10, 9)
    with pytest.raises(UsageError, match="mismatched pose counts: 10 robot poses"):
        run("--robot", robot, "--camera", cam)
    robot, cam = _tabb_files(tmp_path, 10, 10)
    assert run("--robot", robot, "--camera", cam, "--model", "axyb") == 0
    with pytest.raises(UsageError, match="not a robot pose file"):
        run("--robot", cam, "--camera", cam)
    with pytest.raises(UsageError, match="poses JSON holds both"):
        run("--robot", poses, "--camera", cam)
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(UsageError, match="not JSON"):
        run("--robot", bad, "--camera", bad)
    # degenerate: the same pose repeated -> no motion
    doc = json.loads(poses.read_text())
    for k in ("R_gripper2base", "t_gripper2base", "R_target2cam", "t_target2cam"):
        doc[k] = [doc[k][0]] * 3
    deg = tmp_path / "deg.json"
    deg.write_text(json.dumps(doc))
    with pytest.raises(UsageError, match="degenerate motions: pure translations"):
        run("--robot", deg, "--camera", deg)
    with pytest.raises(UsageError, match="cannot write"):
        run("--robot", poses, "--camera", poses, "--output", tmp_path / "nodir" / "x.json")
    for msg_file in (bad,):
        try:
            run("--robot", msg_file, "--camera", msg_file)
        except UsageError as error:
            assert "\n" not in str(error)


# --- issue #17: the default method, diagnostics and warnings, robust, uncertainty ----------------------

# An independent implementation of paper sdqo's hand-eye method (Section 5: (26)-(29) solved by the
# two-stage method of Theorem 4.1, stage 2 read as least squares of the dual residual, as in
# sec5/two-stage/corrected), written here from the paper in mpmath at 30 digits and sharing no code
# with numeric/handeye.py: the quaternion product from i^2 = j^2 = k^2 = ijk = -1, the rotation
# quaternion by Shepperd's method, the stage matrices built column by column from the maps, stage 1
# by mpmath's symmetric eigensolver, stage 2 by the normal equations, and for AX = YB the signs
# started from an AX = XB solve on the relative motions A_1^-1 A_i X = X B_1^-1 B_i.
_MP = mpmath.MPContext()
_MP.dps = 30


def _mq(p, q):
    """Hamilton product of two 4-lists (q0 + q1 i + q2 j + q3 k)."""
    a0, a1, a2, a3 = p
    b0, b1, b2, b3 = q
    return [a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3, a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1, a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0]


def _mq_conj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def _mp_dq(T):
    """(q, q_d) with R v = q v q^* and q_d = t q / 2 (paper (7) with p^b = R^T t), Shepperd's method."""
    R = [[_MP.mpf(float(T[i][j])) for j in range(3)] for i in range(3)]
    t = [0] + [_MP.mpf(float(T[i][3])) for i in range(3)]
    tr = R[0][0] + R[1][1] + R[2][2]
    k = max(range(4), key=lambda c: tr if c == 0 else R[c - 1][c - 1])
    if k == 0:
        w = _MP.sqrt(1 + tr) / 2
        q = [w, (R[2][1] - R[1][2]) / (4 * w), (R[0][2] - R[2][0]) / (4 * w), (R[1][0] - R[0][1]) / (4 * w)]
    else:
        i, j, l = k - 1, k % 3, (k + 1) % 3
        s = _MP.sqrt(1 + R[i][i] - R[j][j] - R[l][l]) * 2
        q = [0] * 4
        q[0] = (R[l][j] - R[j][l]) / s
        q[1 + i], q[1 + j], q[1 + l] = s / 4, (R[j][i] + R[i][j]) / s, (R[l][i] + R[i][l]) / s
    return q, [c / 2 for c in _mq(t, q)]


def _mp_matrix_of(apply, n_in):
    """The real matrix of a linear map of n_in unknowns (column by column) and its value at 0."""
    zero = apply([_MP.mpf(0)] * n_in)
    cols = []
    for k in range(n_in):
        e = [_MP.mpf(0)] * n_in
        e[k] = _MP.mpf(1)
        cols.append([v - z for v, z in zip(apply(e), zero)])
    return _MP.matrix([[cols[k][r] for k in range(n_in)] for r in range(len(zero))]), _MP.matrix(zero)


def _mp_smallest_eigvec(rows):
    M = sum((C.T * C for C in rows), _MP.zeros(rows[0].cols))
    w, V = _MP.eigsy(M)
    k = min(range(M.rows), key=lambda i: w[i])
    return [V[r, k] for r in range(M.rows)]


def _mp_lstsq(J, r0):
    return _MP.lu_solve(J.T * J, -(J.T * r0))


def _mp_homogeneous(q, t):
    n = _MP.sqrt(sum(c * c for c in q))
    w, x, y, z = (c / n for c in q)
    R = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return np.array([[float(R[i][j]) for j in range(3)] + [float(t[i])] for i in range(3)] + [[0, 0, 0, 1]])


def _mp_signs(a, b, qx, qy):
    return [1 if sum(u * v for u, v in zip(_mq(ai[0], qx), _mq(qy, bi[0]))) >= 0 else -1 for ai, bi in zip(a, b)]


def _mp_axxb(As, Bs):
    """(28) by the two-stage method: X (4 x 4)."""
    a, b = [_mp_dq(A) for A in As], [_mp_dq(B) for B in Bs]
    s = [1 if ai[0][0] * bi[0][0] >= 0 else -1 for ai, bi in zip(a, b)]   # Re a_i = Re b_i for the right sign
    for _ in range(10):
        rows = [_mp_matrix_of(lambda q, ai=ai, bi=bi, si=si: [si * u - v for u, v in zip(_mq(ai[0], q), _mq(q, bi[0]))], 4)[0]
                for ai, bi, si in zip(a, b, s)]
        q = _mp_smallest_eigvec(rows)
        new = _mp_signs(a, b, q, q)
        if new == s:
            break
        s = new

    def dual(t):                                  # dual parts of s_i a^_i x^ - x^ b^_i with x_d = t q / 2
        qd = [c / 2 for c in _mq([0, *t], q)]
        out = []
        for ai, bi, si in zip(a, b, s):
            out += [si * (u + v) - (w + z) for u, v, w, z in zip(_mq(ai[0], qd), _mq(ai[1], q), _mq(q, bi[1]), _mq(qd, bi[0]))]
        return out

    t = _mp_lstsq(*_mp_matrix_of(dual, 3))
    return _mp_homogeneous(q, t)


def _mp_axyb(As, Bs):
    """(29) by the two-stage method: (X, Y)."""
    a, b = [_mp_dq(A) for A in As], [_mp_dq(B) for B in Bs]
    rel_a = [np.linalg.inv(As[0]) @ A for A in As[1:]]
    rel_b = [np.linalg.inv(Bs[0]) @ B for B in Bs[1:]]
    qx = _mp_dq(_mp_axxb(rel_a, rel_b))[0]
    qy = _mq(_mq(a[0][0], qx), _mq_conj(b[0][0]))
    s = _mp_signs(a, b, qx, qy)
    for _ in range(10):
        rows = [_mp_matrix_of(lambda z, ai=ai, bi=bi, si=si: [si * u - v for u, v in zip(_mq(ai[0], z[:4]), _mq(z[4:], bi[0]))], 8)[0]
                for ai, bi, si in zip(a, b, s)]
        z = _mp_smallest_eigvec(rows)
        nx, ny = _MP.sqrt(sum(c * c for c in z[:4])), _MP.sqrt(sum(c * c for c in z[4:]))
        qx, qy = [c / nx for c in z[:4]], [c / ny for c in z[4:]]
        new = _mp_signs(a, b, qx, qy)
        if new == s:
            break
        s = new

    def dual(t):
        qxd, qyd = [c / 2 for c in _mq([0, *t[:3]], qx)], [c / 2 for c in _mq([0, *t[3:]], qy)]
        out = []
        for ai, bi, si in zip(a, b, s):
            out += [si * (u + v) - (w + z) for u, v, w, z in zip(_mq(ai[0], qxd), _mq(ai[1], qx), _mq(qy, bi[1]), _mq(qyd, bi[0]))]
        return out

    t = _mp_lstsq(*_mp_matrix_of(dual, 6))
    return _mp_homogeneous(qx, t[:3]), _mp_homogeneous(qy, t[3:])


def test_independent_paper_method_is_exact_on_noise_free_poses():
    """The reference itself: noise-free poses, where (28) and (29) have the exact minimum 0 at the truth."""
    ps = bench.synthetic_poseset(7, n=6)
    assert np.abs(_mp_axxb(*ps.motions()) - ps.truth["cam2gripper"]).max() < 1e-12
    X, Y = _mp_axyb(*ps.axyb())
    assert np.abs(X - ps.truth["base2world"]).max() < 1e-12 and np.abs(Y - ps.truth["gripper2cam"]).max() < 1e-12


def test_paper_method_agrees_with_an_independent_implementation():
    # noisy poses: method="paper" against the independent mpmath implementation above (observed 6e-16 for
    # AX = XB, 2e-15 for AX = YB; the default, refined method differs by 5e-3 / 4e-3, so the check can fail)
    ps = bench.synthetic_poseset(20240607, n=8, rot_deg=0.3, trans=0.003)
    r = solve_handeye_axxb(*ps.motions(), method="paper")
    assert np.abs(r.X - _mp_axxb(*ps.motions())).max() < 1e-10
    assert r.method == "paper" and r.refinement is None and r.uncertainty is None
    y = solve_handeye_axyb(*ps.axyb(), method="paper")
    X, Y = _mp_axyb(*ps.axyb())
    assert np.abs(y.X - X).max() < 1e-10
    assert np.abs(y.Y - Y).max() < 1e-10
    assert np.abs(solve_handeye_axyb(*ps.axyb()).X - X).max() > 1e-4          # a different method is told apart
    # noise-free poses: the method must be exact (the truth, to float64 rounding)
    exact = bench.synthetic_poseset(20240607, n=8)
    assert np.abs(solve_handeye_axxb(*exact.motions(), method="paper").X - exact.truth["cam2gripper"]).max() < 1e-9
    e = solve_handeye_axyb(*exact.axyb(), method="paper")
    assert np.abs(e.X - exact.truth["base2world"]).max() < 1e-9 and np.abs(e.Y - exact.truth["gripper2cam"]).max() < 1e-9
    # the default starts from exactly that solution and records what it changed
    d = solve_handeye_axxb(*ps.motions())
    assert d.method == "refined" and d.refinement["status"] == "converged"
    assert d.refinement["rotation_change_deg"] == pytest.approx(rot_err(d.X, r.X), abs=1e-9)
    assert d.refinement["translation_change"] == pytest.approx(trans_err(d.X, r.X), abs=1e-12)
    assert d.refinement["weighted_cost"]["after"] <= d.refinement["weighted_cost"]["before"]
    assert d.refinement["rotation_rms_deg"]["before"] == pytest.approx(r.rotation_rms_deg, rel=1e-6)
    with pytest.raises(ValueError, match="method must be one of refined, paper"):
        solve_handeye_axxb(*ps.motions(), method="tsai")


def test_result_json_is_strict_and_complete():
    ps = bench.scenario_poseset(3, n=10, corrupt=1)
    for model in ("axxb", "axyb"):
        doc = calibrate_handeye(ps.hand, ps.eye, model=model, robust=True).to_json()
        json.dumps(doc, allow_nan=False)
        for key in ("method", "refinement", "diagnostics", "warnings", "robust", "uncertainty", "n_used"):
            assert key in doc
        diag = doc["diagnostics"]
        assert {"screw_congruence", "motion", "units", "conditioning", "frame_convention"} <= set(diag)
        assert diag["conditioning"]["stage2_condition_number"] >= 1
        assert diag["motion"]["rotation_angle_deg"]["min"] <= diag["motion"]["rotation_angle_deg"]["median"]


def _errors_of(model, ps, robust=False):
    """{method: errors (deg, mm; X then Y)} of the default and of every OpenCV method."""
    T = ps.truth
    if model == "axxb":
        out = {"default": bench.errors(calibrate_handeye(ps.hand, ps.eye, robust=robust, frame_check=False,
                                                         uncertainty=False).X, T["cam2gripper"], 1000)}
        out.update({m: bench.errors(bench.opencv_hand_eye(ps, c), T["cam2gripper"], 1000)
                    for m, c in bench.HAND_EYE_METHODS.items()})
        return out
    r = calibrate_handeye(ps.hand, ps.eye, model="axyb", robust=robust, uncertainty=False)
    out = {"default": bench.errors(r.X, T["base2world"], 1000) + bench.errors(r.Y, T["gripper2cam"], 1000)}
    for m, c in bench.RWHE_METHODS.items():
        X, Y = bench.opencv_rwhe(ps, c)
        out[m] = bench.errors(X, T["base2world"], 1000) + bench.errors(Y, T["gripper2cam"], 1000)
    return out


KINDS = {"noise": {}, "corrupted": {"corrupt": 2}, "parallel axes": {"kind": "parallel"},
         "small rotations": {"kind": "small"}, "few poses": {"n": 4}, "many poses": {"n": 40}}


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_default_matches_or_beats_opencv(model, kind):
    """One small seeded scenario of each kind of the benchmark: medians over 10 seeds within 1.2x."""
    spec = {"n": 20, **KINDS[kind]}
    runs = [_errors_of(model, bench.scenario_poseset(4200 + s, **spec), robust=kind == "corrupted") for s in range(10)]
    med = {m: np.median([run[m] for run in runs], axis=0) for m in runs[0]}
    ours = med.pop("default")
    best = np.min(np.array(list(med.values())), axis=0)
    assert np.all(ours <= 1.2 * best), (kind, ours, med)


def _scara(noise: bool, seed=5):
    rng = np.random.default_rng(seed)
    X, W = bench.random_transform(rng, 0.1), bench.random_transform(rng)
    hand = [homogeneous(rotation_matrix([0, 0, 1], rng.uniform(-1.5, 1.5)), [*rng.uniform(-0.3, 0.3, 2), 0.2])
            for _ in range(10)]
    eye = [invert(X) @ invert(h) @ W for h in hand]
    if noise:
        hand = [bench.perturb(rng, h, 0.05, 0.0005) for h in hand]
        eye = [bench.perturb(rng, e, 0.05, 0.0005) for e in eye]
    return hand, eye


@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_degenerate_motion_warnings_name_the_cause(model):
    def warnings_of(hand, eye):
        return " | ".join(calibrate_handeye(hand, eye, model=model, uncertainty=False).warnings)

    ps = bench.scenario_poseset(61, n=12, kind="parallel")
    text = warnings_of(ps.hand, ps.eye)
    assert "nearly parallel rotation axes: the axes spread" in text and "stage 1 ill-conditioned" in text
    assert "planar motion" in warnings_of(*_scara(True))
    ps = bench.scenario_poseset(62, n=12, kind="small")
    assert "small rotations: median rotation" in warnings_of(ps.hand, ps.eye)
    rng = np.random.default_rng(63)
    X, W = bench.random_transform(rng, 0.1), bench.random_transform(rng)
    hand = [homogeneous(rotation_matrix(rng.standard_normal(3), np.radians(0.3)), rng.uniform(-0.3, 0.3, 3))
            for _ in range(8)]
    eye = [bench.perturb(rng, invert(X) @ invert(h) @ W, 0.01, 0.0001) for h in hand]
    assert "pure translations: no motion rotates more than" in warnings_of(hand, eye)
    ps = bench.scenario_poseset(64, n=12)
    assert calibrate_handeye(ps.hand, ps.eye, model=model, uncertainty=False).warnings == ()
    # exactly planar: an error that names it
    with pytest.raises(DegenerateMotionError, match="single rotation axis.*planar motion"):
        calibrate_handeye(*_scara(False), model=model)


@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_units_and_frame_convention_warnings(model):
    ps = bench.scenario_poseset(71, n=12)
    eye_mm = [_scale(e, 1000) for e in ps.eye]
    r = calibrate_handeye(ps.hand, eye_mm, model=model, uncertainty=False)
    assert r.diagnostics["units"]["suspect"] and r.diagnostics["units"]["ratio"] == pytest.approx(1000, rel=0.02)
    assert any(w.startswith("units:") and "in mm and" in w and "in m?" in w for w in r.warnings), r.warnings
    inverted = [invert(e) for e in ps.eye]
    r = calibrate_handeye(ps.hand, inverted, model=model, uncertainty=False)
    assert any(w.startswith("frame convention: with the camera poses") for w in r.warnings), r.warnings
    frame = check_frame_convention(ps.hand, inverted, model=model)
    assert frame["suspect"] and frame["best"] in ("camera poses inverted", "robot poses inverted")
    assert frame["rotation_rms_deg"]["as given"] > 10 * frame["rotation_rms_deg"][frame["best"]]
    good = check_frame_convention(ps.hand, ps.eye, model=model)
    assert not good["suspect"] and good["best"] in ("as given", "both inverted")


def test_screw_congruence_per_pair_and_warning():
    ps = bench.scenario_poseset(81, n=12, corrupt=1)
    bad = ps.truth["corrupted"][0]
    r = calibrate_handeye(ps.hand, ps.eye, uncertainty=False)
    sc = r.diagnostics["screw_congruence"]
    assert len(sc["angle_diff_deg"]) == len(sc["pitch_diff"]) == len(sc["z"]) == 66
    assert sc["flagged"] and all(bad in pair for pair in sc["flagged"])
    assert any(w.startswith("screw congruence:") and f"poses [{bad}] fail" in w for w in r.warnings), r.warnings


@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_robust_recovers_corrupted_poses(model):
    """2 of 20 camera poses corrupted (bad detections): robust=True rejects exactly those and its
    answer is the answer without them.  The error against the noise-only error: the benchmark
    measures it on 30 seeds (within 1.2x: 18 poses instead of 20); on these 6 seeds within 1.5x."""
    pick = (lambda r: r.X) if model == "axxb" else (lambda r: r.Y)
    truth_key = "cam2gripper" if model == "axxb" else "gripper2cam"
    err_robust, err_clean = [], []
    for seed in range(91, 97):
        corrupted = bench.scenario_poseset(seed, n=20, corrupt=2)
        clean = bench.scenario_poseset(seed, n=20)                 # the same noise, no corruption
        bad = corrupted.truth["corrupted"]
        r = calibrate_handeye(corrupted.hand, corrupted.eye, model=model, robust=True, uncertainty=False)
        assert r.robust["rejected_poses"] == bad
        assert any(w.startswith("robust: rejected") and str(bad[0]) in w for w in r.warnings)
        keep = [k for k in range(20) if k not in bad]
        without = calibrate_handeye([corrupted.hand[k] for k in keep], [corrupted.eye[k] for k in keep], model=model,
                                    uncertainty=False)
        assert np.abs(pick(r) - pick(without)).max() < 1e-9
        c = calibrate_handeye(clean.hand, clean.eye, model=model, robust=True, uncertainty=False)
        assert c.robust["rejected_poses"] == [] and c.warnings == ()
        T = corrupted.truth[truth_key]
        err_robust.append(bench.errors(pick(r), T))
        err_clean.append(bench.errors(pick(c), T))
        plain = calibrate_handeye(corrupted.hand, corrupted.eye, model=model, uncertainty=False)
        assert bench.errors(pick(plain), T)[0] > 3 * err_robust[-1][0]
    ratio = np.median(err_robust, axis=0) / np.median(err_clean, axis=0)
    assert np.all(ratio <= 1.5), ratio


@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_uncertainty_fields_are_sane(model):
    ps = bench.scenario_poseset(101, n=20)
    r = calibrate_handeye(ps.hand, ps.eye, model=model)
    u = r.uncertainty
    assert u["available"] and u["confidence"] == 0.95 and u["clusters"] == 20
    names = ["X"] if model == "axxb" else ["X", "Y"]
    for name in names:
        block = u[name]
        for key in ("rotation_covariance_deg2", "translation_covariance"):
            V = np.array(block[key])
            assert V.shape == (3, 3) and np.allclose(V, V.T) and np.linalg.eigvalsh(V).min() > 0
        assert 0 < block["rotation_bound_deg"] < 1 and 0 < block["translation_bound"] < 0.01   # 0.1 deg / 1 mm noise
        assert all(h > 0 for h in block["rotation_halfwidth_deg"] + block["translation_halfwidth"])
    few = calibrate_handeye(ps.hand[:4], ps.eye[:4], model=model).uncertainty
    assert few["available"] is False and "at least 5" in few["reason"]
    assert solve_handeye_axxb(*ps.motions(), method="paper").uncertainty is None


def test_uncertainty_coverage_on_seeds():
    """The 95% regions hold the truth about 95% of the time (the benchmark measures 200 seeds)."""
    hits = []
    for seed in range(20):
        ps = bench.scenario_poseset(900000 + seed, n=20)
        r = calibrate_handeye(ps.hand, ps.eye, frame_check=False)
        y = calibrate_handeye(ps.hand, ps.eye, model="axyb")
        hits.append(region_contains(r.uncertainty, "X", r.X, ps.truth["cam2gripper"])
                    + region_contains(y.uncertainty, "Y", y.Y, ps.truth["gripper2cam"]))
    coverage = np.mean(hits, axis=0)
    assert np.all(coverage >= 0.8), coverage


def _poses_json(path, hand, eye):
    doc = {"R_gripper2base": [h[:3, :3].tolist() for h in hand], "t_gripper2base": [h[:3, 3].tolist() for h in hand],
           "R_target2cam": [e[:3, :3].tolist() for e in eye], "t_target2cam": [e[:3, 3].tolist() for e in eye]}
    path.write_text(json.dumps(doc))
    return path


def test_cli_method_robust_and_warnings(tmp_path, capsys):
    from dqverify.cli.handeye import run as run_handeye

    ps = bench.scenario_poseset(111, n=12, corrupt=1)
    poses = _poses_json(tmp_path / "poses.json", ps.hand, ps.eye)

    def run(*argv):
        code = run_handeye(_parser().parse_args(["handeye", "--robot", str(poses), "--camera", str(poses),
                                                 "--format", "json", *argv]))
        captured = capsys.readouterr()
        return code, json.loads(captured.out), captured.err

    code, doc, err = run("--robust")
    assert code == 0 and doc["method"] == "refined" and doc["robust"] is True
    assert doc["result"]["robust"]["rejected_poses"] == ps.truth["corrupted"]
    assert "warning: robust: rejected" in err
    code, doc, err = run()
    assert "warning: screw congruence:" in err and doc["result"]["warnings"]
    code, doc, err = run("--method", "paper", "--model", "axyb")
    paper = solve_handeye_axyb(*ps.axyb(), method="paper")
    assert doc["result"]["method"] == "paper" and np.abs(np.array(doc["result"]["Y"]) - paper.Y).max() < 1e-12
    mm = _poses_json(tmp_path / "mm.json", ps.hand, [_scale(e, 1000) for e in ps.eye])
    run_handeye(_parser().parse_args(["handeye", "--robot", str(mm), "--camera", str(mm)]))
    captured = capsys.readouterr()
    assert "warning: units:" in captured.err and "refinement (converged)" in captured.out
    assert "95% uncertainty of X" in captured.out
