"""Hand-eye calibration (paper sdqo, Section 5): numeric.handeye, numeric.handeye_data, the CLI.

Seeds are fixed in the test bodies.  Tolerances, as measured (OpenCV 5.1.0, numpy 2.x):
* noise-free synthetic: our X, Y within 1e-9 of the truth (observed ~1e-15), OpenCV within 1e-6
  of ours (observed ~1e-14);
* noisy synthetic (0.2 deg / 0.002 per pose, 5 seeds): mean error within 1.5x of the best OpenCV
  method's mean (observed ratios about 1.15 rotation (ANDREFF best) and 1.4 translation);
* opencv-regression-24871: the exact answer to 1e-9 (observed 2e-15);
* tabb vs the published AA_RPI X/Z: observed 0.545 / 0.503 deg and 33.6 / 36.9 / 34.8 mm;
  asserted < 0.6 deg and < 40 mm.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from dqverify.numeric.handeye import (
    DegenerateMotionError, dq_mul, homogeneous, homogeneous_to_dq, invert, paper_formulation_determines_dual_part,
    rotation_angle_deg, rotation_from_quat, rotation_matrix, solve_handeye_axxb, solve_handeye_axyb,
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
RATIO = 1.5   # ours may be at most 1.5x the best OpenCV method (mean over NOISY_SEEDS)


def _mean_errors(model):
    errs = {}
    for seed in NOISY_SEEDS:
        ps = bench.synthetic_poseset(seed, rot_deg=0.2, trans=0.002)
        if model == "axxb":
            T = ps.truth["cam2gripper"]
            cands = {"ours": solve_handeye_axxb(*ps.motions()).X}
            cands.update({m: bench.opencv_hand_eye(ps, c) for m, c in bench.HAND_EYE_METHODS.items()})
            for k, X in cands.items():
                errs.setdefault(k, []).append((rot_err(X, T), trans_err(X, T)))
        else:
            tX, tY = ps.truth["base2world"], ps.truth["gripper2cam"]
            r = solve_handeye_axyb(*ps.axyb())
            cands = {"ours": (r.X, r.Y)}
            cands.update({m: bench.opencv_rwhe(ps, c) for m, c in bench.RWHE_METHODS.items()})
            for k, (X, Y) in cands.items():
                errs.setdefault(k, []).append((rot_err(X, tX) + rot_err(Y, tY), trans_err(X, tX) + trans_err(Y, tY)))
    return {k: np.mean(v, axis=0) for k, v in errs.items()}


@pytest.mark.parametrize("model", ["axxb", "axyb"])
def test_noisy_within_factor_of_best_opencv(model):
    means = _mean_errors(model)
    ours = means.pop("ours")
    best_rot = min(v[0] for v in means.values())
    best_trans = min(v[1] for v in means.values())
    assert ours[0] <= RATIO * best_rot, (ours, means)
    assert ours[1] <= RATIO * best_trans, (ours, means)
    assert ours[0] < 0.5 and ours[0] > 0      # sanity: noise really entered


# --- invariances -------------------------------------------------------------------------------------

def _scale(T, s):
    T = np.array(T, float)
    T[:3, 3] *= s
    return T


@pytest.mark.parametrize("seed", [21, 22])
def test_translation_unit_invariance(seed):
    ps = bench.synthetic_poseset(seed, rot_deg=0.3, trans=0.003)
    A, B = ps.motions()
    r_m = solve_handeye_axxb(A, B)
    r_mm = solve_handeye_axxb([_scale(a, 1000) for a in A], [_scale(b, 1000) for b in B])
    assert np.abs(r_mm.X[:3, :3] - r_m.X[:3, :3]).max() < 1e-12
    assert np.abs(r_mm.X[:3, 3] - 1000 * r_m.X[:3, 3]).max() < 1e-9 * 1000
    assert abs(r_mm.rotation_rms_deg - r_m.rotation_rms_deg) < 1e-9
    assert abs(r_mm.translation_rms - 1000 * r_m.translation_rms) < 1e-6
    Aa, Ba = ps.axyb()
    y_m = solve_handeye_axyb(Aa, Ba)
    y_mm = solve_handeye_axyb([_scale(a, 1000) for a in Aa], [_scale(b, 1000) for b in Ba])
    assert np.abs(y_mm.Y[:3, :3] - y_m.Y[:3, :3]).max() < 1e-12
    assert np.abs(y_mm.Y[:3, 3] - 1000 * y_m.Y[:3, 3]).max() < 1e-9 * 1000
    assert np.abs(y_mm.X[:3, 3] - 1000 * y_m.X[:3, 3]).max() < 1e-9 * 1000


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
    r = solve_handeye_axyb(Aa, Ba)
    assert rot_err(r.X, Xp) < 0.6 and rot_err(r.Y, Zp) < 0.6
    assert trans_err(r.X, Xp) < 40 and trans_err(r.Y, Zp) < 40
    assert np.mean(r.rotation_residuals_deg) <= pub + 0.05
    rx = solve_handeye_axxb(*ps.motions())
    assert rot_err(rx.X, ps.truth["cam2gripper"]) < 0.6 and trans_err(rx.X, ps.truth["cam2gripper"]) < 40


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
