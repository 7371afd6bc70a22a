"""Readers for the public hand-eye data sets in ``../shared/handeye-data`` (formats from their READMEs).

Every reader returns poses in one eye-in-hand convention (OpenCV's):

* ``hand[i]``: gripper -> base (``gripper2base``; maps gripper coordinates to base coordinates);
* ``eye[i]``: target -> camera (``target2cam``);
* the AX = XB unknown is X = camera -> gripper (``cam2gripper``), with motion pairs from
  :func:`numeric.handeye.relative_motions`;
* the AX = YB form (robot-world/hand-eye) is ``A_i = eye[i]`` (world/target -> camera),
  ``B_i = hand[i]^{-1}`` (base -> gripper), X = base -> world, Y = gripper -> camera.

Conversions the READMEs demand (applied here, nowhere else):

* tabb ``robot_cali.txt`` holds Tabb's B_i = base -> gripper; ``hand = inv(B_i)``.
  ``cali.txt`` [R|t] is world -> camera, used as is.  Published X = wTb (base -> world),
  Z = cTg (gripper -> camera); the eye-in-hand X is ``inv(Z)``.  Units mm.
* ethz ``base_link_sr300_hinge.csv`` is T_B_H (hand in base = gripper2base, as is);
  ``target_ir.csv`` is T_W_E (eye in world = camera -> target), so ``eye = inv(T_W_E)``.
  Units m.  CSV rows ``t, x, y, z, q_x, q_y, q_z, q_w`` (Hamilton, scalar last).
* opencv ``poses.json`` holds gripper2base and target2cam directly and the exact cam2gripper.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from .handeye import homogeneous, invert, relative_motions, rotation_angle_deg, rotation_angles_deg

__all__ = [
    "PoseSet",
    "DataFormatError",
    "read_opencv_poses",
    "read_tabb_robot",
    "read_tabb_camera",
    "read_tabb_published",
    "read_pose_csv",
    "interpolate_poses",
    "estimate_time_offset",
    "align_streams",
    "strided_pairs",
    "load_opencv_regression",
    "load_tabb",
    "load_ethz",
    "DATA_ROOT",
    "check_pose",
    "ROTATION_TOLERANCE",
    "MAX_TRANSLATION",
]

#: A pose's rotation must be orthonormal with determinant +1 within this (max |R^T R - I| entry and
#: |det R - 1|); the public data sets are within 1.3e-6.  Anything else is not a rotation, and
#: projecting it silently onto one would give a wrong calibration.
ROTATION_TOLERANCE = 1e-4
#: Translations larger than this (in the file's unit) are refused as corrupt: squares of them
#: overflow the least-squares stage long before they could be meant.
MAX_TRANSLATION = 1e9


def check_pose(T, where: str) -> np.ndarray:
    """``T`` as a finite 4 x 4 rigid transform, or :class:`DataFormatError` naming ``where``.

    >>> check_pose(np.diag([1.0, -1.0, 1.0, 1.0]), "pose 3")
    Traceback (most recent call last):
    ...
    dqverify.numeric.handeye_data.DataFormatError: pose 3: the rotation has determinant -1 (a reflection), not +1
    """
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4):
        raise DataFormatError(f"{where}: a pose is a 4 x 4 matrix, not shape {list(T.shape)}")
    if not np.all(np.isfinite(T)):
        raise DataFormatError(f"{where}: the pose has non-finite entries (nan or inf)")
    if not np.allclose(T[3], [0, 0, 0, 1], rtol=0, atol=ROTATION_TOLERANCE):
        raise DataFormatError(f"{where}: the last row is {T[3].tolist()}, not [0, 0, 0, 1]")
    R, t = T[:3, :3], T[:3, 3]
    if float(np.max(np.abs(t))) > MAX_TRANSLATION:
        raise DataFormatError(f"{where}: the translation {float(np.max(np.abs(t))):.3g} is beyond {MAX_TRANSLATION:g} "
                              f"(in the file's unit)")
    deviation = float(np.max(np.abs(R.T @ R - np.eye(3))))
    det = float(np.linalg.det(R))
    if deviation > ROTATION_TOLERANCE:
        raise DataFormatError(f"{where}: the rotation is not orthonormal (max |R^T R - I| = {deviation:.3g} > "
                              f"{ROTATION_TOLERANCE:g})")
    if abs(det - 1) > ROTATION_TOLERANCE:
        raise DataFormatError(f"{where}: the rotation has determinant {det:.6g}"
                              f"{' (a reflection)' if det < 0 else ''}, not +1")
    return T

def _data_root() -> Path:
    """``$DQVERIFY_HANDEYE_DATA``, else the copy shipped in the checkout (``data/handeye/``),
    else ``../shared/handeye-data`` beside the checkout."""
    import os

    checkout = Path(__file__).resolve().parent.parent
    candidates = [os.environ.get("DQVERIFY_HANDEYE_DATA", ""), checkout / "data" / "handeye",
                  checkout.parent / "shared" / "handeye-data"]
    for candidate in candidates:
        if candidate and Path(candidate).is_dir():
            return Path(candidate)
    return Path(candidates[1])


#: Default location of the data sets.
DATA_ROOT = _data_root()


class DataFormatError(ValueError):
    """A data file does not have the expected format (one-line message)."""


@dataclass
class PoseSet:
    """Absolute eye-in-hand poses in OpenCV's convention (see the module docstring)."""

    name: str
    hand: list            # gripper -> base, 4 x 4
    eye: list             # target -> camera, 4 x 4
    unit: str
    truth: dict = field(default_factory=dict)   # e.g. {"cam2gripper": 4x4, "base2world": 4x4, ...}
    pairs: list | None = None                    # motion pairs (i, j) to use; None: all i < j
    notes: list = field(default_factory=list)

    def motions(self):
        """(A_list, B_list) of AX = XB (X = cam2gripper)."""
        return relative_motions(self.hand, self.eye, self.pairs)

    def axyb(self):
        """(A_list, B_list) of AX = YB: A_i = target2cam, B_i = base2gripper."""
        return list(self.eye), [invert(h) for h in self.hand]


def _numbers(text: str, path) -> list[float]:
    try:
        return [float(v) for v in text.split()]
    except ValueError as error:
        raise DataFormatError(f"{path}: not a list of numbers ({error})") from None


def _text(path: Path, text: str | None) -> str:
    """The file's text: ``text`` when the caller has read it already (read once: FIFOs work)."""
    if text is not None:
        return text
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise DataFormatError(f"{path}: cannot read it ({getattr(error, 'strerror', None) or error})") from None


def read_opencv_poses(path, text: str | None = None) -> PoseSet:
    """``poses.json`` of opencv-regression-24871: R/t gripper2base and target2cam, exact X."""
    path = Path(path)
    try:
        doc = json.loads(_text(path, text))
    except json.JSONDecodeError as error:
        raise DataFormatError(f"{path}: not JSON ({error.msg} at line {error.lineno})") from None
    except RecursionError:
        raise DataFormatError(f"{path}: the JSON is nested too deeply") from None
    except (OSError, UnicodeDecodeError) as error:
        raise DataFormatError(f"{path}: cannot read it ({getattr(error, 'strerror', None) or error})") from None
    keys = ("R_gripper2base", "t_gripper2base", "R_target2cam", "t_target2cam")
    if not isinstance(doc, dict) or any(k not in doc for k in keys):
        raise DataFormatError(f"{path}: a poses JSON needs keys {', '.join(keys)}")
    try:
        hand = [homogeneous(np.array(R, float).reshape(3, 3), np.array(t, float).reshape(3))
                for R, t in zip(doc["R_gripper2base"], doc["t_gripper2base"], strict=True)]
        eye = [homogeneous(np.array(R, float).reshape(3, 3), np.array(t, float).reshape(3))
               for R, t in zip(doc["R_target2cam"], doc["t_target2cam"], strict=True)]
    except (ValueError, TypeError) as error:
        raise DataFormatError(f"{path}: bad pose entries ({error})") from None
    if len(hand) != len(eye):
        raise DataFormatError(f"{path}: {len(hand)} gripper poses but {len(eye)} target poses")
    for k, T in enumerate(hand):
        check_pose(T, f"{path}: pose {k} (R_gripper2base[{k}], t_gripper2base[{k}])")
    for k, T in enumerate(eye):
        check_pose(T, f"{path}: pose {k} (R_target2cam[{k}], t_target2cam[{k}])")
    truth = {}
    if "T_cam2gripper_true" in doc:
        try:
            known = np.array(doc["T_cam2gripper_true"], float)
        except (ValueError, TypeError):
            raise DataFormatError(f"{path}: T_cam2gripper_true is not a 4 x 4 matrix of numbers") from None
        truth["cam2gripper"] = check_pose(known, f"{path}: T_cam2gripper_true")
    return PoseSet("opencv-regression-24871", hand, eye, "m", truth)


def read_tabb_robot(path, text: str | None = None) -> list:
    """``robot_cali.txt``: N, then N row-major 4 x 4 matrices B_i = base -> gripper (mm)."""
    path = Path(path)
    values = _numbers(_text(path, text), path)
    if not values or values[0] != int(values[0]) or values[0] < 1:
        raise DataFormatError(f"{path}: the first number must be the pose count N")
    n = int(values[0])
    if len(values) != 1 + 16 * n:
        raise DataFormatError(f"{path}: N = {n} needs {16 * n} matrix entries; found {len(values) - 1}")
    mats = np.array(values[1:]).reshape(n, 4, 4)
    for k, T in enumerate(mats):
        if np.all(np.isfinite(T)) and not np.allclose(T[3], [0, 0, 0, 1]):
            raise DataFormatError(f"{path}: matrix {k} is not homogeneous (last row {T[3].tolist()})")
        check_pose(T, f"{path}: matrix {k}")
    return list(mats)


def read_tabb_camera(path, text: str | None = None) -> list:
    """``cali.txt``: N, then per image ``name K(9) R(9) t(3) dist(8)``; [R|t] = world -> camera (mm)."""
    path = Path(path)
    lines = [ln.split() for ln in _text(path, text).splitlines() if ln.strip()]
    if not lines or len(lines[0]) != 1 or not lines[0][0].isdigit():
        raise DataFormatError(f"{path}: the first line must be the image count N")
    n = int(lines[0][0])
    if len(lines) - 1 != n:
        raise DataFormatError(f"{path}: N = {n} but {len(lines) - 1} image lines")
    poses = []
    for k, parts in enumerate(lines[1:]):
        if len(parts) != 30:
            raise DataFormatError(f"{path}: image line {k + 1} has {len(parts)} fields; expected name + 29 numbers")
        nums = _numbers(" ".join(parts[1:]), path)
        R = np.array(nums[9:18]).reshape(3, 3)
        t = np.array(nums[18:21])
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, t
        check_pose(T, f"{path}: image line {k + 1} ({parts[0][:40]})")
        poses.append(homogeneous(R, t))
    return poses


def read_tabb_published(path) -> dict:
    """``rwhe_AA_RPI_transformations.txt``: ``X`` (wTb, base -> world) and ``Z 0`` (cTg), mm."""
    path = Path(path)
    lines = [ln.strip() for ln in path.read_text(encoding="utf-8").splitlines() if ln.strip()]
    out, k = {}, 0
    while k < len(lines):
        label = lines[k]
        if label in ("X", "Z 0", "Z"):
            rows = [_numbers(lines[k + r], path) for r in range(1, 5)]
            out["X" if label == "X" else "Z"] = np.array(rows, float)
            k += 5
        else:
            k += 1
    if set(out) != {"X", "Z"}:
        raise DataFormatError(f"{path}: expected blocks 'X' and 'Z 0' of 4 rows each")
    return out


def read_pose_csv(path, text: str | None = None) -> tuple[np.ndarray, list]:
    """ETH CSV ``t, x, y, z, q_x, q_y, q_z, q_w`` (no header): times and local -> parent poses."""
    import io

    path = Path(path)
    try:
        data = np.loadtxt(io.StringIO(_text(path, text)), delimiter=",", ndmin=2)
    except ValueError as error:
        raise DataFormatError(f"{path}: not a numeric CSV ({error})") from None
    if data.shape[1] != 8:
        raise DataFormatError(f"{path}: expected 8 columns t,x,y,z,qx,qy,qz,qw; found {data.shape[1]}")
    bad = np.flatnonzero(~np.all(np.isfinite(data), axis=1))
    if bad.size:
        raise DataFormatError(f"{path}: row {int(bad[0]) + 1} has a non-finite value (nan or inf)")
    big = np.flatnonzero(np.max(np.abs(data[:, 1:4]), axis=1) > MAX_TRANSLATION)
    if big.size:
        raise DataFormatError(f"{path}: row {int(big[0]) + 1}: the translation is beyond {MAX_TRANSLATION:g}")
    t = data[:, 0]
    if np.any(np.diff(t) <= 0):
        raise DataFormatError(f"{path}: timestamps are not strictly increasing")
    norms = np.linalg.norm(data[:, 4:], axis=1)
    if np.any(np.abs(norms - 1) > 1e-3):
        raise DataFormatError(f"{path}: quaternion columns are not unit (|q| in [{norms.min():.4g}, {norms.max():.4g}])")
    R = Rotation.from_quat(data[:, 4:])          # scipy order (x, y, z, w), as the file
    poses = [homogeneous(Rk, tk) for Rk, tk in zip(R.as_matrix(), data[:, 1:4])]
    return t, poses


def interpolate_poses(t_src: np.ndarray, poses: Sequence[np.ndarray], t_query: np.ndarray) -> list:
    """Poses at ``t_query`` (inside ``[t_src[0], t_src[-1]]``): SLERP rotations, linear translations."""
    t_src = np.asarray(t_src, float)
    t_query = np.asarray(t_query, float)
    mats = np.array(poses)
    slerp = Slerp(t_src, Rotation.from_matrix(mats[:, :3, :3]))
    R = slerp(t_query).as_matrix()
    trans = np.stack([np.interp(t_query, t_src, mats[:, k, 3]) for k in range(3)], axis=1)
    return [homogeneous(Rk, tk) for Rk, tk in zip(R, trans)]


def strided_pairs(n: int, stride: int, step: int = 1) -> list[tuple[int, int]]:
    """Pairs (i, i + stride) for i = 0, step, 2 step, ... < n - stride."""
    return [(i, i + stride) for i in range(0, n - stride, step)]


def _angle_disagreement(hand, eye, pairs) -> np.ndarray:
    A, B = relative_motions(hand, eye, pairs)
    if not A:
        return np.zeros(0)
    return np.abs(rotation_angles_deg(np.array(A)) - rotation_angles_deg(np.array(B)))


def align_streams(t_hand, hand, t_eye, eye, offset: float, margin: float = 0.0):
    """Hand poses interpolated at ``t_eye + offset`` (the faster stream onto the slower one).

    Camera frames whose shifted stamp falls outside the hand stream (plus ``margin``) are dropped.
    Returns ``(t_kept, hand_at_eye, eye_kept)``.
    """
    t_eye = np.asarray(t_eye, float)
    shifted = t_eye + offset
    keep = (shifted >= t_hand[0] + margin) & (shifted <= t_hand[-1] - margin)
    idx = np.flatnonzero(keep)
    hand_i = interpolate_poses(t_hand, hand, shifted[idx])
    return t_eye[idx], hand_i, [eye[k] for k in idx]


def estimate_time_offset(t_hand, hand, t_eye, eye, *, grid: np.ndarray | None = None,
                         stride: int = 15, step: int = 5) -> tuple[float, np.ndarray]:
    """Constant offset delta (s) with hand(t_eye + delta) matching eye(t_eye).

    Criterion: the rotation angle is a screw invariant of a motion pair (the angle of A_ij equals
    that of B_ij = X^{-1} A_ij X for every X), so for each delta on ``grid`` (default -0.2 s to
    0.2 s by 0.005 s) we form pairs (i, i + stride) of aligned frames and take the median
    |angle(A_ij) - angle(B_ij)| in degrees; the minimizer is returned with the curve.
    """
    if grid is None:
        grid = np.round(np.arange(-0.2, 0.2 + 1e-9, 0.005), 6)
    scores = []
    for delta in grid:
        _, h, e = align_streams(t_hand, hand, t_eye, eye, float(delta), margin=0.25)
        pairs = strided_pairs(len(h), stride, step)
        scores.append(float(np.median(_angle_disagreement(h, e, pairs))))
    scores = np.array(scores)
    return float(grid[int(np.argmin(scores))]), np.column_stack([grid, scores])


# --- whole data sets ------------------------------------------------------------------------------

def load_opencv_regression(root=None) -> PoseSet:
    root = Path(root) if root else DATA_ROOT / "opencv-regression-24871"
    return read_opencv_poses(root / "poses.json")


def load_tabb(root=None) -> PoseSet:
    """Tabb dataset 1: hand = inv(robot_cali B_i), eye = cali.txt A_i, truth from AA_RPI (mm)."""
    root = Path(root) if root else DATA_ROOT / "tabb-rwhe-dataset1"
    B = read_tabb_robot(root / "robot_cali.txt")
    A = read_tabb_camera(root / "cali.txt")
    if len(A) != len(B):
        raise DataFormatError(f"{root}: {len(B)} robot poses but {len(A)} camera poses")
    pub = read_tabb_published(root / "rwhe_AA_RPI_transformations.txt")
    truth = {"base2world": pub["X"], "gripper2cam": pub["Z"], "cam2gripper": invert(pub["Z"]),
             "source": "Tabb AA_RPI (published X = wTb, Z = cTg), an iterative reprojection-error method"}
    return PoseSet("tabb-rwhe-dataset1", [invert(b) for b in B], A, "mm", truth)


#: ETH stream alignment choices (documented in :func:`load_ethz`).
ETHZ_STRIDE = 15        # camera frames (0.5 s at 30 Hz) between the two poses of a motion pair
ETHZ_STEP = 5           # camera frames between consecutive motion pairs
ETHZ_MIN_ANGLE = 5.0    # degrees: pairs whose hand rotation is smaller are dropped


def load_ethz(root=None, *, offset: float | str = "auto", stride: int = ETHZ_STRIDE,
              step: int = ETHZ_STEP, min_angle_deg: float = ETHZ_MIN_ANGLE) -> PoseSet:
    """ETH ASL robot_arm_w_color_camera_real: align the streams, build strided motion pairs.

    * hand = T_B_H (50 Hz), eye = inv(T_W_E) (30 Hz; the file is the eye's pose in the world).
    * The 50 Hz hand stream is interpolated (SLERP / linear) at the 30 Hz camera stamps shifted by
      a constant offset: hand(t_eye + offset).  ``offset="auto"`` estimates it with
      :func:`estimate_time_offset` (README: the streams are not time-aligned and ETH's pipeline
      estimates an offset; the README found -0.02 s on a 0.02 s grid).
    * Motion pairs are (i, i + stride) on the aligned camera frames every ``step`` frames, keeping
      pairs whose hand rotation is at least ``min_angle_deg`` (small rotations make the axes
      ill-conditioned); defaults 15 / 5 / 5 degrees (see the module constants).
    """
    root = Path(root) if root else DATA_ROOT / "ethz-asl-robot-arm-real"
    hand_files = sorted(root.glob("*base_link*hinge*.csv"))
    eye_files = sorted(root.glob("*target_ir*.csv"))
    if len(hand_files) != 1 or len(eye_files) != 1:
        raise DataFormatError(f"{root}: expected one *base_link*hinge*.csv and one *target_ir*.csv")
    t_hand, hand = read_pose_csv(hand_files[0])
    t_eye, eye_in_world = read_pose_csv(eye_files[0])
    return ethz_poseset(t_hand, hand, t_eye, eye_in_world, offset=offset, stride=stride, step=step,
                        min_angle_deg=min_angle_deg)


def ethz_poseset(t_hand, hand, t_eye, eye_in_world, *, offset="auto", stride=ETHZ_STRIDE, step=ETHZ_STEP,
                 min_angle_deg=ETHZ_MIN_ANGLE, name="ethz-asl-robot-arm-real") -> PoseSet:
    """Build the aligned PoseSet from two ETH-style streams (see :func:`load_ethz`)."""
    eye = [invert(T) for T in eye_in_world]              # T_W_E -> target2cam
    notes = []
    if offset == "auto":
        offset, curve = estimate_time_offset(t_hand, hand, t_eye, eye)
        notes.append(f"time offset estimated: hand(t_eye {offset:+.3f} s), median angle mismatch "
                     f"{curve[:, 1].min():.3f} deg")
    else:
        offset = float(offset)
        notes.append(f"time offset given: {offset:+.3f} s")
    _, h, e = align_streams(t_hand, hand, t_eye, eye, offset)
    pairs = [(i, j) for i, j in strided_pairs(len(h), stride, step)
             if rotation_angle_deg(invert(h[j]) @ h[i]) >= min_angle_deg]
    notes.append(f"{len(h)} aligned frames, {len(pairs)} motion pairs (stride {stride}, step {step}, "
                 f"hand rotation >= {min_angle_deg} deg)")
    ps = PoseSet(name, h, e, "m", {"time_offset_s": offset}, pairs, notes)
    return ps
