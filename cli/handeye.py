"""``dqverify handeye``: hand-eye calibration AX = XB / AX = YB from robot and camera pose files.

Dispatched by :mod:`dqverify.cli.main` through :func:`add_parser` and :func:`run`.  Bad input raises
:class:`dqverify.cli.errors.UsageError` with a one-line message (exit code 2).

Input formats (``../shared/handeye-data``; decided from the file content):

* ``poses.json`` (OpenCV regression set): both streams in one file, so pass it as ``--robot`` and
  ``--camera``; gripper2base and target2cam.
* robot text ``N`` + N 4 x 4 matrices (Tabb ``robot_cali.txt``): base -> gripper, inverted here.
* camera text ``N`` + N lines ``imageK.png K R t dist`` (Tabb ``cali.txt``): world -> camera.
* CSV ``t,x,y,z,qx,qy,qz,qw`` (ETH): robot = T_B_H (gripper2base), camera = T_W_E (camera pose in
  the target/world frame, inverted here); the streams are time-aligned (hand interpolated at the
  camera stamps plus an estimated or given constant offset) and strided motion pairs are built
  (:func:`numeric.handeye_data.load_ethz`).

Output: X (and Y) as 4 x 4 matrices and the residuals on stdout (``--format text``, default) or the
JSON document (``--format json``); ``--output FILE`` writes the JSON (schema
``dqverify.handeye/1``) through a temporary file and ``os.replace``.  ``--method`` (refined |
paper) and ``--robust`` choose the solver (:func:`dqverify.numeric.handeye.calibrate_handeye`); its
warnings (with numbers) go to stderr, one ``warning:`` line each, and into the JSON.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from dqverify.numeric.handeye import (
    DEFAULT_METHOD,
    METHODS,
    DegenerateMotionError,
    calibrate_handeye,
    invert,
    rotation_angle_deg,
)
from dqverify.schemas import HANDEYE_SCHEMA

from .errors import UsageError
from .files import check_output_file, read_input, refuse_overwrite, write_atomic  # one atomic writer

__all__ = ["add_parser", "run", "SCHEMA"]

SCHEMA = HANDEYE_SCHEMA

_EPILOG = """\
conventions: X of axxb is camera -> gripper (OpenCV cam2gripper) with A_ij = H_j^-1 H_i,
B_ij = E_j E_i^-1 (H gripper->base, E target->camera); axyb solves A_i X = Y B_i with
A_i = target->camera, B_i = base->gripper, X = base->world(target), Y = gripper->camera.

methods: refined (default) = the paper's two-stage solution refined by nonlinear least squares of
the metric residual on SE(3); paper = the two-stage method alone. Warnings (degenerate motion,
screw-congruence failures, units, frame convention, conditioning) go to stderr and the JSON.

examples:
  dqverify handeye --robot poses.json --camera poses.json
  dqverify handeye --robot poses.json --camera poses.json --robust --method paper
  dqverify handeye --robot robot_cali.txt --camera cali.txt --model axyb --output he.json
  dqverify handeye --robot hand.csv --camera eye.csv --time-offset auto
"""


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``handeye`` subcommand to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser(
        "handeye",
        help="hand-eye calibration AX = XB or AX = YB by unit dual quaternions (paper sdqo, Section 5)",
        description="Dual quaternion hand-eye calibration (paper sdqo (26)-(29), Theorem 4.1): rotation by a "
                    "symmetric eigenproblem, translation by linear least squares (--method paper), then by default "
                    "refined by nonlinear least squares on SE(3); with diagnostics, warnings and the uncertainty.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_EPILOG,
    )
    p.add_argument("--robot", metavar="FILE", type=Path, required=True,
                   help="robot poses: poses.json, Tabb robot_cali.txt or ETH hand CSV")
    p.add_argument("--camera", metavar="FILE", type=Path, required=True,
                   help="camera poses: poses.json, Tabb cali.txt or ETH eye CSV")
    p.add_argument("--model", choices=("axxb", "axyb"), default="axxb",
                   help="axxb (hand-eye, default) or axyb (robot-world/hand-eye)")
    p.add_argument("--output", metavar="FILE", type=Path, help="write the JSON result here (atomically)")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="what to print on stdout: text (matrices and residuals, default) or json")
    p.add_argument("--time-offset", default="auto", metavar="SECONDS|auto",
                   help="CSV streams only: hand(t_camera + offset); auto estimates it (default)")
    p.add_argument("--stride", type=int, default=None, metavar="N",
                   help="CSV streams only: camera frames between the poses of a motion pair (default 15)")
    p.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD,
                   help="refined (default: two-stage, then nonlinear least squares on SE(3)) or paper "
                        "(the paper's two-stage method alone)")
    p.add_argument("--robust", action="store_true",
                   help="reject outlier poses first (consensus on the screw-congruence test) and list them")
    return p


def _detect(path: Path) -> tuple[str, str]:
    """(kind, text) with kind in json | matrices | cali | csv."""
    if path.is_dir():
        raise UsageError(f"cannot read {path}: it is a directory; pass the pose file itself")
    raw = read_input(path, "pose file")               # at most 64 MiB
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise UsageError(f"cannot read {path}: it is not UTF-8 text") from None
    head = text.lstrip()
    if not head:
        raise UsageError(f"{path}: empty file")
    if head.startswith("{"):
        return "json", text
    first = head.splitlines()[0]
    if "," in first:
        return "csv", text
    if ".png" in text or ".jpg" in text:
        return "cali", text
    return "matrices", text


def _load(args) -> tuple[Any, dict]:
    from dqverify.numeric.handeye_data import (
        DataFormatError,
        PoseSet,
        ethz_poseset,
        read_opencv_poses,
        read_pose_csv,
        read_tabb_camera,
        read_tabb_robot,
    )

    same = args.camera == args.robot or (args.robot.exists() and args.camera.exists()
                                         and args.camera.resolve() == args.robot.resolve())
    rkind, rtext = _detect(args.robot)                   # each file is read once (FIFOs work)
    ckind, ctext = (rkind, rtext) if same else _detect(args.camera)
    info = {"robot": {"path": str(args.robot), "format": rkind}, "camera": {"path": str(args.camera), "format": ckind}}
    try:
        if rkind == "json" or ckind == "json":
            if rkind != "json" or ckind != "json":
                raise UsageError("a poses JSON holds both streams: pass the same poses.json as --robot and --camera")
            robot = read_opencv_poses(args.robot, rtext)
            camera = robot if same else read_opencv_poses(args.camera, ctext)
            ps = PoseSet(args.robot.name, robot.hand, camera.eye, "as in the file", robot.truth)
            info["robot"]["format"] = info["camera"]["format"] = "opencv-poses-json"
        elif rkind == "csv" or ckind == "csv":
            if rkind != "csv" or ckind != "csv":
                raise UsageError(f"--robot is {rkind} but --camera is {ckind}: pose streams need two CSV files")
            t_h, hand = read_pose_csv(args.robot, rtext)
            t_e, eye_w = read_pose_csv(args.camera, ctext)
            if t_e[-1] < t_h[0] or t_e[0] > t_h[-1]:
                raise UsageError(f"the time ranges of {args.robot} and {args.camera} do not overlap")
            offset: Any = args.time_offset
            if offset != "auto":
                try:
                    offset = float(offset)
                except ValueError:
                    raise UsageError(f"--time-offset must be a number of seconds or 'auto'; got {offset!r}") from None
            kw = {} if args.stride is None else {"stride": args.stride}
            if args.stride is not None and args.stride < 1:
                raise UsageError(f"--stride must be a positive number of frames; got {args.stride}")
            ps = ethz_poseset(t_h, hand, t_e, eye_w, offset=offset, name=args.robot.name, **kw)
            ps.unit = "as in the files (ETH: m)"
            info["robot"]["format"] = "pose-csv (T_B_H, gripper->base)"
            info["camera"]["format"] = "pose-csv (T_W_E, inverted to target->camera)"
            info["alignment"] = {"time_offset_s": ps.truth["time_offset_s"], "notes": ps.notes}
        else:
            if rkind != "matrices":
                raise UsageError(f"{args.robot}: not a robot pose file (expected N and N 4x4 matrices, a CSV or poses.json)")
            if ckind != "cali":
                raise UsageError(f"{args.camera}: not a camera pose file (expected N and N 'imageK.png K R t dist' lines, "
                                 f"a CSV or poses.json)")
            B = read_tabb_robot(args.robot, rtext)
            A = read_tabb_camera(args.camera, ctext)
            if len(A) != len(B):
                raise UsageError(f"mismatched pose counts: {len(B)} robot poses in {args.robot} but {len(A)} camera "
                                 f"poses in {args.camera}")
            ps = PoseSet(args.robot.name, [invert(b) for b in B], A, "as in the files (Tabb: mm)")
            info["robot"]["format"] = "matrices (base->gripper, inverted to gripper->base)"
            info["camera"]["format"] = "cali (world->camera)"
    except DataFormatError as error:
        raise UsageError(str(error).splitlines()[0]) from None
    if len(ps.hand) != len(ps.eye):
        raise UsageError(f"mismatched pose counts: {len(ps.hand)} robot poses but {len(ps.eye)} camera poses")
    info["robot"]["poses"] = len(ps.hand)
    info["camera"]["poses"] = len(ps.eye)
    return ps, info


def _matrix_text(name: str, M) -> str:
    rows = "\n".join("  [" + "  ".join(f"{v: .9f}" for v in row) + "]" for row in M)
    return f"{name} =\n{rows}"


def _summary_lines(result, unit: str) -> list:
    """Refinement, robust rejections and the 95% uncertainty, one line each."""
    lines = []
    ref = result.refinement
    if ref:
        change = f"moved X by {ref.get('rotation_change_deg', 0.0):.3g} deg, {ref.get('translation_change', 0.0):.3g}"
        if "rotation_change_Y_deg" in ref:
            change += f"; Y by {ref['rotation_change_Y_deg']:.3g} deg, {ref['translation_change_Y']:.3g}"
        lines.append(f"refinement ({ref.get('status')}): {change} ({unit}) from the two-stage solution")
    if result.robust is not None:
        rejected = result.robust.get("rejected_poses") or []
        lines.append(f"robust: rejected poses {rejected if rejected else 'none'}"
                     + (f", motions {result.robust['rejected_motions']}" if result.robust.get("rejected_motions")
                        and not rejected else ""))
    unc = result.uncertainty
    if unc and unc.get("available"):
        for name in ("X", "Y"):
            if name in unc:
                u = unc[name]
                lines.append(f"95% uncertainty of {name}: rotation within {u['rotation_bound_deg']:.3g} deg, "
                             f"translation within {u['translation_bound']:.3g} ({unit}) "
                             f"({unc['clusters']}-pose jackknife)")
    elif unc:
        lines.append(f"uncertainty: not available ({unc.get('reason')})")
    return lines


def run(args: argparse.Namespace) -> int:
    """Run ``dqverify handeye`` with parsed ``args``; 0 on success, :class:`UsageError` on bad input."""

    refuse_overwrite([("--output", args.output)], [("--robot", args.robot), ("--camera", args.camera)])
    check_output_file(args.output)                     # before anything is read or solved
    ps, info = _load(args)
    try:
        result = calibrate_handeye(ps.hand, ps.eye, model=args.model, pairs=ps.pairs,
                                   method=getattr(args, "method", DEFAULT_METHOD),
                                   robust=getattr(args, "robust", False))
    except DegenerateMotionError as error:
        raise UsageError(str(error)) from None
    except ValueError as error:
        raise UsageError(f"bad poses: {str(error).splitlines()[0]}") from None
    meanings = {
        "axxb": {"X": "camera -> gripper (cam2gripper)",
                 "equation": "A_ij X = X B_ij, A_ij = H_j^-1 H_i, B_ij = E_j E_i^-1"},
        "axyb": {"X": "base -> world/target (base2world)", "Y": "gripper -> camera (gripper2cam)",
                 "equation": "A_i X = Y B_i, A_i = target->camera, B_i = base->gripper"},
    }[args.model]
    doc = {
        "schema": SCHEMA,
        "model": args.model,
        "method": result.method,
        "robust": bool(getattr(args, "robust", False)),
        "inputs": info,
        "conventions": {**meanings, "H": "gripper -> base", "E": "target -> camera",
                        "dual_quaternion": "q + (eps/2) t q, R v = q v q*, components st.1..I.k",
                        "translation_unit": ps.unit},
        "n_poses": len(ps.hand),
        "n_equations": result.n,
        "result": result.to_json(),
    }
    if "cam2gripper" in ps.truth and args.model == "axxb":
        import numpy as np


        T = np.asarray(ps.truth["cam2gripper"])
        doc["known_answer"] = {"X": T.tolist(),
                               "rotation_error_deg": rotation_angle_deg(result.X[:3, :3].T @ T[:3, :3]),
                               "translation_error": float(np.linalg.norm(result.X[:3, 3] - T[:3, 3]))}
    for warning in result.warnings:                    # with numbers, naming the cause
        print(f"warning: {warning}", file=sys.stderr)
    sys.stderr.flush()
    text = json.dumps(doc, indent=1)
    if args.output is not None:

        write_atomic(Path(args.output), text + "\n")
    if args.format == "json":
        print(text)
    else:
        out = [f"dqverify handeye ({args.model}, method {result.method}, float64): {len(ps.hand)} poses, "
               f"{result.n} equations"]
        out.append(_matrix_text(f"X ({meanings['X']})", result.X))
        if result.Y is not None:
            out.append(_matrix_text(f"Y ({meanings['Y']})", result.Y))
        out.append(f"rotation residual: RMS {result.rotation_rms_deg:.6g} deg, max "
                   f"{result.rotation_residuals_deg.max():.6g} deg")
        out.append(f"translation residual: RMS {result.translation_rms:.6g}, max "
                   f"{result.translation_residuals.max():.6g} ({ps.unit})")
        out.append(f"stage-1 eigenvalue gap: {result.eigen_gap:.6g}")
        out.extend(_summary_lines(result, ps.unit))
        for note in info.get("alignment", {}).get("notes", []):
            out.append(f"alignment: {note}")
        if "known_answer" in doc:
            out.append(f"known answer: rotation error {doc['known_answer']['rotation_error_deg']:.3g} deg, "
                       f"translation error {doc['known_answer']['translation_error']:.3g}")
        if args.output is not None:
            out.append(f"wrote {args.output}")
        print("\n".join(out))
    sys.stdout.flush()
    return 0
