"""Hand-eye calibration AX = XB and AX = YB by unit dual quaternions, float64 tier.

Paper ``sdqo`` (Qi, *Standard dual quaternion optimization and its application in hand-eye
calibration*), Section 5: the matrix equations (22)-(25) are rewritten with unit dual quaternions
as ``a_i x = x b_i`` (26) and ``a_i x = y b_i`` (27) and solved as the least-squares problems (28)
and (29).  Theorem 4.1 splits an equality constrained *standard* dual quaternion optimization
problem into two quaternion problems: EQQOPI (20) for the standard part and EQQOPII (21) for the
dual part.  The solvers here follow that two-stage shape:

* stage 1 (rotation, the standard part): a 4 x 4 (AX = XB) or 8 x 8 (AX = YB) symmetric
  eigenproblem;
* stage 2 (translation, the dual part): linear least squares with the rotation fixed.

Every number is float64 (numpy/scipy); nothing here is certified.

Conventions
-----------
* A quaternion is stored as ``[q0, q1, q2, q3] = q0 + q1 i + q2 j + q3 k`` and a dual quaternion
  as the 8-vector in the project's component order ``[st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]``
  (:data:`dqverify.conventions.COMPONENTS`).
* A homogeneous 4 x 4 matrix ``T = [[R, t], [0, 1]]`` maps ``p -> R p + t``.  Its unit dual
  quaternion is ``q + (eps/2) t q`` with ``R v = q v q*`` (the *active* rotation).  Since
  ``t q = q p^b`` with the body-frame translation ``p^b = R^T t``, this is the paper's (7),
  ``q^ = q + (eps/2) q p^b``.  The paper's (8), ``r^n = q* r^o q``, is the same rotation read
  passively (coordinates of a fixed point in the new frame); we use the active reading because
  then ``T -> q^`` is a group homomorphism, ``dq(T1 T2) = dq(T1) dq(T2)``, so that A X = X B is
  exactly (26).
* ``q`` and ``-q`` give the same matrix.  Inputs may be given either as 4 x 4 matrices or as
  8-vectors of either sign; the solvers choose the signs themselves (see :func:`solve_handeye_axxb`).

Two-stage problems solved (exactly what each stage minimizes)
------------------------------------------------------------
Write ``C_i = L(a_i) - R(b_i)`` where ``L(p) q = p q`` and ``R(p) q = q p`` are the 4 x 4
matrices of left and right multiplication.

AX = XB (:func:`solve_handeye_axxb`)
    stage 1:  min_{|q| = 1}  sum_i |s_i a_i q - q b_i|^2  =  q^T M q,  M = sum_i C_i^T C_i
              (signs s_i in {+1, -1} chosen as described there): the eigenvector of the smallest
              eigenvalue of the symmetric 4 x 4 matrix M.
    stage 2:  with q fixed, q_d = (1/2) t q (which is exactly the set of q_d satisfying the unit
              condition (6)), min_{t in R^3}  sum_i |dual part of (s_i a^_i x^ - x^ b^_i)|^2,
              the squared dual residual  |s_i (a_i q_d + a_id q) - (q b_id + q_d b_i)|^2.
              When stage 1 is exact this equals (1/4) sum_i ||(R_Ai - I) t - (R_X t_Bi - t_Ai)||^2,
              the translation block of A_i X - X B_i.
AX = YB (:func:`solve_handeye_axyb`)
    stage 1:  min_{|q_x| = |q_y| = 1} sum_i |s_i a_i q_x - q_y b_i|^2 = z^T M z with the 8 x 8
              M = [[n I, -S], [-S^T, n I]], S = sum_i s_i L(a_i)^T R(b_i), z = (q_x, q_y); its
              smallest eigenvector is (u, v)/sqrt(2) with (u, v) the top singular pair of S.
    stage 2:  with (q_x, q_y) fixed and q_xd = (1/2) t_x q_x, q_yd = (1/2) t_y q_y,
              min_{t_x, t_y} sum_i |s_i (a_i q_xd + a_id q_x) - (q_y b_id + q_yd b_i)|^2.

The paper's own stage 2 is different: see :func:`paper_formulation_determines_dual_part`.

Methods
-------
``method="paper"`` is the two-stage method above, alone (the verification claims of paper sdqo use
it).  The default ``method="refined"`` starts from it and minimizes the *metric* residual on SE(3)
by nonlinear least squares (``scipy.optimize.least_squares``): per equation, the rotation vector
of ``(A_i X)^{-1} X B_i`` (``(A_i X)^{-1} Y B_i``) and the translation difference.

* AX = XB (motion pairs): the two blocks weighted by their residual scales, estimated from the
  data (variance components), so that the translations help to determine the rotation (what
  makes nearly parallel rotation axes well-posed) and the result does not depend on the unit.
* AX = YB (poses): maximum likelihood under isotropic noise on each measured pose; the
  covariance of each residual propagates the noise (lever arms couple rotation noise into the
  translation residual); the two variances are estimated from the residuals.

What the refinement changed is recorded in ``HandEyeResult.refinement``; the uncertainty of X
(and Y) is a one-step jackknife over poses (``HandEyeResult.uncertainty``); ``robust=True``
rejects outliers by consensus on the screw-congruence test; ``HandEyeResult.diagnostics`` and
``.warnings`` report the motion's conditioning (axis spread, rotation angles, planar motion, eigen
gap, stage-2 conditioning), the units test and the frame-convention test
(:func:`check_frame_convention`).

>>> import numpy as np
>>> T = homogeneous(rotation_matrix([0.0, 0.0, 1.0], np.pi / 2), [1.0, 2.0, 3.0])
>>> bool(np.allclose(dq_to_homogeneous(homogeneous_to_dq(T)), T))
True
>>> bool(np.allclose(homogeneous_to_dq(T @ T), dq_mul(homogeneous_to_dq(T), homogeneous_to_dq(T))))
True
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Sequence

import numpy as np

from dqverify.conventions import COMPONENTS, CONJUGATION_SIGNS_Q, LEFT_MULTIPLICATION, RIGHT_MULTIPLICATION

__all__ = [
    "COMPONENTS",
    "DegenerateMotionError",
    "HandEyeResult",
    "DEGENERACY_TOL",
    "RANK_TOL",
    "q_mul",
    "q_conj",
    "q_left",
    "q_right",
    "dq_mul",
    "dq_conj",
    "quat_from_rotation",
    "rotation_from_quat",
    "rotation_matrix",
    "homogeneous",
    "homogeneous_to_dq",
    "dq_to_homogeneous",
    "rotation_angle_deg",
    "rotation_angles_deg",
    "invert",
    "relative_motions",
    "solve_handeye_axxb",
    "solve_handeye_axyb",
    "calibrate_handeye",
    "check_frame_convention",
    "region_contains",
    "METHODS",
    "DEFAULT_METHOD",
    "CONFIDENCE",
    "paper_formulation_determines_dual_part",
]

#: Stage-1 degeneracy tolerance: the eigenvalue gap lambda_2 - lambda_1 of the stage-1 matrix
#: (and, for pure translations, its largest eigenvalue) is compared with ``DEGENERACY_TOL * n``
#: (n motions or poses).  For one motion pair with rotation angle theta the nonzero eigenvalues of
#: C^T C are 4 sin^2(theta/2), so 1e-10 treats rotations below about 3e-4 degrees as no rotation.
DEGENERACY_TOL = 1e-10
#: Relative tolerance on singular values of the stage-2 least-squares matrix (rank / nullity).
RANK_TOL = 1e-8


class DegenerateMotionError(ValueError):
    """The motions do not determine the calibration (too few, no rotation, or one rotation axis)."""


# --- quaternion and dual quaternion arithmetic ----------------------------------------------------

def q_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product of quaternions (last axis of length 4; broadcasts)."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    p0, p1, p2, p3 = np.moveaxis(p, -1, 0)
    q0, q1, q2, q3 = np.moveaxis(q, -1, 0)
    return np.stack([
        p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
        p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
        p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
        p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0,
    ], axis=-1)


def q_conj(q: np.ndarray) -> np.ndarray:
    """Quaternion conjugate."""
    return np.asarray(q, dtype=float) * np.array(CONJUGATION_SIGNS_Q, dtype=float)


def _pattern_matrix(pattern, p: np.ndarray) -> np.ndarray:
    p = np.moveaxis(np.asarray(p, dtype=float), -1, 0)
    return np.stack([np.stack([sign * p[a] for sign, a in row], -1) for row in pattern], -2)


def q_left(p: np.ndarray) -> np.ndarray:
    """4 x 4 matrix L(p) with ``L(p) q = p q`` (broadcasts over leading axes), from
    :data:`dqverify.conventions.LEFT_MULTIPLICATION`."""
    return _pattern_matrix(LEFT_MULTIPLICATION, p)


def q_right(p: np.ndarray) -> np.ndarray:
    """4 x 4 matrix R(p) with ``R(p) q = q p`` (broadcasts over leading axes), from
    :data:`dqverify.conventions.RIGHT_MULTIPLICATION`."""
    return _pattern_matrix(RIGHT_MULTIPLICATION, p)


def dq_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Dual quaternion product ``p q + (p q_d + p_d q) eps`` on 8-vectors."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    st = q_mul(p[..., :4], q[..., :4])
    du = q_mul(p[..., :4], q[..., 4:]) + q_mul(p[..., 4:], q[..., :4])
    return np.concatenate([st, du], axis=-1)


def dq_conj(q: np.ndarray) -> np.ndarray:
    """Dual quaternion conjugate ``q* + q_d* eps`` (the inverse of a unit dual quaternion)."""
    return np.asarray(q, dtype=float) * np.array([1.0, -1, -1, -1, 1, -1, -1, -1])


# --- rotations, homogeneous matrices ----------------------------------------------------------------

def quat_from_rotation(R: np.ndarray) -> np.ndarray:
    """Unit quaternion q (scalar part >= 0) with ``R v = q v q*`` (Shepperd's method).

    The input is first projected onto SO(3) by the SVD, so slightly non-orthogonal rotation blocks
    (as printed with 6 digits in data files) are accepted.
    """
    R = np.asarray(R, dtype=float)
    U, _, Vt = np.linalg.svd(R)
    R = U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt
    trace = np.trace(R)
    diag = np.diag(R)
    k = int(np.argmax([trace, *diag]))
    if k == 0:
        w = np.sqrt(1.0 + trace) / 2
        q = np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
                      (R[1, 0] - R[0, 1]) / (4 * w)])
    else:
        i = k - 1
        j, m = (i + 1) % 3, (i + 2) % 3
        s = np.sqrt(1.0 + R[i, i] - R[j, j] - R[m, m]) * 2  # 4 |q_i|
        q = np.empty(4)
        q[0] = (R[m, j] - R[j, m]) / s
        q[1 + i] = s / 4
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + m] = (R[m, i] + R[i, m]) / s
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def rotation_from_quat(q: np.ndarray) -> np.ndarray:
    """Rotation matrix R with ``R v = q v q*`` for a (normalized here) quaternion q."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rotation_matrix(axis: Sequence[float], angle: float) -> np.ndarray:
    """Rotation by ``angle`` (radians) about ``axis`` (normalized here)."""
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    q = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])
    return rotation_from_quat(q)


def homogeneous(R: np.ndarray, t: Sequence[float]) -> np.ndarray:
    """The 4 x 4 matrix ``[[R, t], [0, 1]]``."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.ravel(t)
    return T


def invert(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4 x 4 transformation."""
    T = np.asarray(T, dtype=float)
    R, t = T[:3, :3], T[:3, 3]
    return homogeneous(R.T, -R.T @ t)


def homogeneous_to_dq(T: np.ndarray) -> np.ndarray:
    """Unit dual quaternion ``q + (eps/2) t q`` (= paper sdqo (7)) of a 4 x 4 rigid transform.

    The sign is fixed by ``q0 >= 0`` (Shepperd's method).  The result satisfies (6),
    ``q q_d* + q_d q* = 0``, i.e. it has magnitude (5) equal to 1.
    """
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4):
        raise ValueError(f"a homogeneous transform is 4 x 4; got shape {T.shape}")
    q = quat_from_rotation(T[:3, :3])
    t = np.concatenate([[0.0], T[:3, 3]])
    return np.concatenate([q, 0.5 * q_mul(t, q)])


def dq_to_homogeneous(x: np.ndarray) -> np.ndarray:
    """4 x 4 transform of a unit dual quaternion 8-vector: R from q, t = 2 q_d q* (vector part).

    The standard part is normalized and the dual part is projected onto (6) first.
    """
    x = np.asarray(x, dtype=float)
    q = x[:4] / np.linalg.norm(x[:4])
    qd = x[4:] / np.linalg.norm(x[:4])
    qd = qd - np.dot(q, qd) * q          # enforce (6): <q, q_d> = 0
    t = 2 * q_mul(qd, q_conj(q))
    return homogeneous(rotation_from_quat(q), t[1:])


def rotation_angle_deg(R: np.ndarray) -> float:
    """Rotation angle of a 3 x 3 rotation (or the rotation block of a 4 x 4 matrix), in degrees."""
    R = np.asarray(R, dtype=float)[:3, :3]
    q = quat_from_rotation(R)
    return float(np.degrees(2 * np.arctan2(np.linalg.norm(q[1:]), abs(q[0]))))


def relative_motions(hand_poses: Sequence[np.ndarray], eye_poses: Sequence[np.ndarray],
                     pairs: Iterable[tuple[int, int]] | None = None):
    """Motion pairs (A_ij, B_ij) of AX = XB from absolute eye-in-hand poses.

    ``hand_poses[i]`` is gripper -> base (OpenCV ``gripper2base``), ``eye_poses[i]`` is
    target -> camera (``target2cam``), and X is camera -> gripper (``cam2gripper``).  Since
    ``H_i X E_i`` is the fixed target -> base transform, ``A_ij = H_j^{-1} H_i`` and
    ``B_ij = E_j E_i^{-1}`` satisfy ``A_ij X = X B_ij``.  ``pairs`` defaults to all ``i < j``.
    """
    n = len(hand_poses)
    if len(eye_poses) != n:
        raise ValueError(f"{n} hand poses but {len(eye_poses)} eye poses")
    if pairs is None:
        pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    P = np.array([tuple(p) for p in pairs], dtype=int).reshape(-1, 2)
    if not len(P):
        return [], []
    H = np.asarray(hand_poses, dtype=float)
    E = np.asarray(eye_poses, dtype=float)
    A = _invert_stack(H[P[:, 1]]) @ H[P[:, 0]]
    B = E[P[:, 1]] @ _invert_stack(E[P[:, 0]])
    return list(A), list(B)


def _invert_stack(T: np.ndarray) -> np.ndarray:
    """:func:`invert` of a stack (n, 4, 4) of rigid transforms."""
    Rt = np.swapaxes(T[:, :3, :3], 1, 2)
    out = np.zeros_like(T)
    out[:, :3, :3] = Rt
    out[:, :3, 3] = -(Rt @ T[:, :3, 3:])[:, :, 0]
    out[:, 3, 3] = 1.0
    return out


def rotation_angles_deg(R: np.ndarray) -> np.ndarray:
    """:func:`rotation_angle_deg` of a stack of rotations (or of 4 x 4 blocks), vectorized."""
    R = np.asarray(R, dtype=float)[:, :3, :3]
    if not len(R):
        return np.zeros(0)
    q = _quats_from_rotations(R)
    return np.degrees(2 * np.arctan2(np.linalg.norm(q[:, 1:], axis=1), np.abs(q[:, 0])))


# --- inputs -----------------------------------------------------------------------------------------

def _quats_from_rotations(R: np.ndarray) -> np.ndarray:
    """:func:`quat_from_rotation` of a stack (n, 3, 3), vectorized (the same operations)."""
    U, _, Vt = np.linalg.svd(R)
    ones = np.ones(len(R))
    d = np.sign(np.linalg.det(U @ Vt))
    R = (U * np.stack([ones, ones, d], -1)[:, None, :]) @ Vt
    trace = np.trace(R, axis1=1, axis2=2)
    k = np.argmax(np.stack([trace, R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]], 1), axis=1)
    q = np.empty((len(R), 4))
    sel = k == 0
    if sel.any():
        Rs = R[sel]
        w = np.sqrt(1.0 + trace[sel]) / 2
        q[sel] = np.stack([w, (Rs[:, 2, 1] - Rs[:, 1, 2]) / (4 * w), (Rs[:, 0, 2] - Rs[:, 2, 0]) / (4 * w),
                           (Rs[:, 1, 0] - Rs[:, 0, 1]) / (4 * w)], 1)
    for i in range(3):
        sel = k == i + 1
        if not sel.any():
            continue
        Rs = R[sel]
        j, m = (i + 1) % 3, (i + 2) % 3
        s = np.sqrt(1.0 + Rs[:, i, i] - Rs[:, j, j] - Rs[:, m, m]) * 2
        qs = np.empty((len(Rs), 4))
        qs[:, 0] = (Rs[:, m, j] - Rs[:, j, m]) / s
        qs[:, 1 + i] = s / 4
        qs[:, 1 + j] = (Rs[:, j, i] + Rs[:, i, j]) / s
        qs[:, 1 + m] = (Rs[:, m, i] + Rs[:, i, m]) / s
        q[sel] = qs
    q /= np.linalg.norm(q, axis=1)[:, None]
    return np.where(q[:, :1] >= 0, q, -q)


def _dq_from_matrices(T: np.ndarray) -> np.ndarray:
    """:func:`homogeneous_to_dq` of a stack (n, 4, 4), vectorized."""
    q = _quats_from_rotations(T[:, :3, :3])
    t = np.concatenate([np.zeros((len(T), 1)), T[:, :3, 3]], 1)
    return np.concatenate([q, 0.5 * q_mul(t, q)], 1)


def _as_dq(items: Sequence[Any], name: str) -> np.ndarray:
    """Stack 4 x 4 matrices or 8-vectors into an (n, 8) array of unit dual quaternions."""
    try:
        stack = np.asarray(items, dtype=float)
    except (ValueError, TypeError):
        stack = None
    if stack is not None and stack.ndim == 3 and stack.shape[1:] == (4, 4) and len(stack) \
            and np.isfinite(stack).all():
        out = _dq_from_matrices(stack)
        if np.isfinite(out).all():
            return out
    rows = []
    for k, item in enumerate(items):
        a = np.asarray(item, dtype=float)
        if a.shape == (4, 4):
            rows.append(homogeneous_to_dq(a))
        elif a.shape == (8,):
            norm = np.linalg.norm(a[:4])
            if not np.isfinite(a).all() or abs(norm - 1) > 1e-6 or abs(np.dot(a[:4], a[4:])) > 1e-6 * max(
                    1.0, np.linalg.norm(a[4:])):
                raise ValueError(f"{name}[{k}] is not a unit dual quaternion (|q| = {norm:.6g}; (6) fails)")
            rows.append(a)
        else:
            raise ValueError(f"{name}[{k}] must be a 4 x 4 matrix or an 8-vector; got shape {a.shape}")
        if not np.isfinite(rows[-1]).all():
            raise ValueError(f"{name}[{k}] has non-finite entries")
    return np.array(rows).reshape(-1, 8)


def _as_matrices(dq: np.ndarray) -> np.ndarray:
    """:func:`dq_to_homogeneous` of each row of an (n, 8) array, vectorized."""
    x = np.asarray(dq, dtype=float).reshape(-1, 8)
    norm = np.linalg.norm(x[:, :4], axis=1)[:, None]
    q = x[:, :4] / norm
    qd = x[:, 4:] / norm
    qd = qd - np.einsum("ni,ni->n", q, qd)[:, None] * q
    t = 2 * q_mul(qd, q_conj(q))
    w, a, b, c = np.moveaxis(q / np.linalg.norm(q, axis=1)[:, None], 1, 0)
    T = np.zeros((len(x), 4, 4))
    T[:, :3, :3] = np.stack([
        np.stack([1 - 2 * (b * b + c * c), 2 * (a * b - w * c), 2 * (a * c + w * b)], -1),
        np.stack([2 * (a * b + w * c), 1 - 2 * (a * a + c * c), 2 * (b * c - w * a)], -1),
        np.stack([2 * (a * c - w * b), 2 * (b * c + w * a), 1 - 2 * (a * a + b * b)], -1)], -2)
    T[:, :3, 3] = t[:, 1:]
    T[:, 3, 3] = 1.0
    return T


# --- result -----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class HandEyeResult:
    """Solution of AX = XB or AX = YB with its residuals and diagnostics (float64, not certified).

    Attributes
    ----------
    model : ``"axxb"`` or ``"axyb"``.
    X, Y : 4 x 4 transforms (Y is None for AX = XB).
    x_dq, y_dq : the unit dual quaternions (8-vectors, component order COMPONENTS).
    rotation_residuals_deg : per motion (axxb) or pose (axyb), the angle of
        ``(A_i X)^{-1} (X B_i)`` (or ``(A_i X)^{-1} (Y B_i)``) in degrees, for every input equation
        (also those ``robust`` rejected).
    translation_residuals : per motion/pose, ``||trans(A_i X) - trans(X B_i)||`` in data units.
    rotation_rms_deg, translation_rms : root mean squares of those over the equations used.
    eigenvalues : stage-1 eigenvalues of the paper's two-stage method, ascending.
    eigen_gap : ``lambda_2 - lambda_1`` of the stage-1 matrix (the degeneracy criterion).
    stage2_singular_values : singular values of the stage-2 least-squares matrix.
    sign_iterations : how many sign-alignment passes stage 1 needed.
    n : number of input equations (motions for axxb, poses for axyb).
    method : ``"refined"`` (default) or ``"paper"`` (the two-stage method alone).
    refinement : what the refinement did (None for ``"paper"``): residuals and X (Y) before and after.
    diagnostics : screw congruence per pair, rotation axes and angles, conditioning, units, ...
    warnings : one line each, with numbers, naming the cause.
    robust : the consensus step (None unless ``robust=True``): rejected poses / motions.
    uncertainty : covariance and 95% regions of X (and Y) (None when not computable).
    used : indices of the input equations the solution used (all unless ``robust`` rejected some).
    """

    model: str
    X: np.ndarray
    Y: np.ndarray | None
    x_dq: np.ndarray
    y_dq: np.ndarray | None
    rotation_residuals_deg: np.ndarray
    translation_residuals: np.ndarray
    rotation_rms_deg: float
    translation_rms: float
    eigenvalues: np.ndarray
    eigen_gap: float
    stage2_singular_values: np.ndarray
    sign_iterations: int
    n: int
    notes: tuple[str, ...] = field(default=())
    method: str = "paper"
    refinement: dict | None = None
    diagnostics: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = field(default=())
    robust: dict | None = None
    uncertainty: dict | None = None
    used: tuple[int, ...] | None = None

    def to_json(self) -> dict:
        """A JSON-ready dict (lists of floats)."""
        sv = self.stage2_singular_values
        return {
            "model": self.model,
            "method": self.method,
            "X": self.X.tolist(),
            "Y": None if self.Y is None else self.Y.tolist(),
            "x_dual_quaternion": dict(zip(COMPONENTS, self.x_dq.tolist())),
            "y_dual_quaternion": None if self.y_dq is None else dict(zip(COMPONENTS, self.y_dq.tolist())),
            "residuals": {
                "rotation_deg": {"per_pose": self.rotation_residuals_deg.tolist(),
                                 "rms": self.rotation_rms_deg},
                "translation": {"per_pose": self.translation_residuals.tolist(),
                                "rms": self.translation_rms, "unit": "data units"},
            },
            "stage1": {"eigenvalues": self.eigenvalues.tolist(), "eigen_gap": self.eigen_gap,
                       "eigen_gap_per_equation": self.eigen_gap / max(len(self.used or ()) or self.n, 1),
                       "degeneracy_tol": DEGENERACY_TOL, "sign_iterations": self.sign_iterations},
            "stage2": {"singular_values": sv.tolist(),
                       "condition_number": _jsonable(_condition(sv))},
            "refinement": _jsonable(self.refinement),
            "robust": _jsonable(self.robust),
            "uncertainty": _jsonable(self.uncertainty),
            "diagnostics": _jsonable(self.diagnostics),
            "warnings": list(self.warnings),
            "n": self.n,
            "n_used": self.n if self.used is None else len(self.used),
            "tier": "float64",
        }


def _condition(sv: np.ndarray) -> float | None:
    sv = np.asarray(sv, float)
    if sv.size == 0 or not np.all(np.isfinite(sv)) or sv.max() <= 0:
        return None
    return float(sv.max() / sv.min()) if sv.min() > 0 else float("inf")


def _jsonable(value):
    """numpy arrays and scalars -> lists and floats; non-finite floats -> None (strict JSON)."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    return value


def _residuals(A: np.ndarray, B: np.ndarray, X: np.ndarray, Y: np.ndarray, used=None):
    left = np.asarray(A, float) @ X
    right = Y @ np.asarray(B, float)
    w = _so3_log(np.swapaxes(left[:, :3, :3], 1, 2) @ right[:, :3, :3])
    rot = np.degrees(np.linalg.norm(w, axis=1))
    tra = np.linalg.norm(left[:, :3, 3] - right[:, :3, 3], axis=1)
    r, t = (rot, tra) if used is None else (rot[list(used)], tra[list(used)])
    return rot, tra, float(np.sqrt(np.mean(r ** 2))), float(np.sqrt(np.mean(t ** 2)))


# --- AX = XB ---------------------------------------------------------------------------------------

def _axxb_stage1_matrix(a: np.ndarray, b: np.ndarray, s: np.ndarray) -> np.ndarray:
    C = s[:, None, None] * q_left(a[:, :4]) - q_right(b[:, :4])
    return np.einsum("nki,nkj->ij", C, C)


def _axxb_stage1(a: np.ndarray, b: np.ndarray, max_iter: int = 10):
    """Rotation q_x: smallest eigenvector of M, with per-pair signs s_i aligned (see solve_handeye_axxb)."""
    s = np.where(a[:, 0] * b[:, 0] < 0, -1.0, 1.0)
    for iteration in range(1, max_iter + 1):
        M = _axxb_stage1_matrix(a, b, s)
        w, V = np.linalg.eigh(M)
        q = V[:, 0]
        aq = q_mul(a[:, :4], q)
        qb = q_mul(q, b[:, :4])
        inner = np.einsum("ni,ni->n", aq, qb)
        new = np.where(inner < 0, -1.0, 1.0)
        if np.array_equal(new, s):
            break
        s = new
    return q / np.linalg.norm(q), w, s, iteration


def _check_axxb(w: np.ndarray, n: int, tol: float, Am: np.ndarray | None = None) -> None:
    if w[-1] <= tol * n:
        raise DegenerateMotionError(
            f"degenerate motions: pure translations (no rotation in any of the {n} motion pairs; "
            f"largest stage-1 eigenvalue {w[-1]:.3g} <= {tol:g}*n), the rotation of X is undetermined")
    if w[1] - w[0] <= tol * n:
        raise DegenerateMotionError(
            f"degenerate motions: single rotation axis (all rotation axes parallel"
            f"{'' if Am is None else _planar_note(Am)}; stage-1 eigenvalue "
            f"gap {w[1] - w[0]:.3g} <= {tol:g}*n), the rotation of X about that axis is undetermined")


def _axxb_stage2_system(a: np.ndarray, b: np.ndarray, s: np.ndarray, q: np.ndarray):
    """J t = rhs: the dual parts of s_i a^_i x^ - x^ b^_i with x_d = (1/2) t q, stacked (4n x 3)."""
    E = np.zeros((3, 4))
    E[:, 1:] = np.eye(3)
    cols = []
    for k in range(3):
        tq = q_mul(E[k], q)                             # e_k q
        cols.append(0.5 * (s[:, None] * q_mul(a[:, :4], tq) - q_mul(tq, b[:, :4])))
    J = np.stack(cols, axis=-1).reshape(-1, 3)
    rhs = -(s[:, None] * q_mul(a[:, 4:], q) - q_mul(q, b[:, 4:])).reshape(-1)
    return J, rhs


def _paper_axxb(a: np.ndarray, b: np.ndarray, Am: np.ndarray, Bm: np.ndarray, degeneracy_tol: float,
                stage2: str) -> dict:
    """The paper's two-stage method on motion pairs (8-vectors a, b and their matrices Am, Bm)."""
    n = len(a)
    q, w, s, iterations = _axxb_stage1(a, b)
    _check_axxb(w, n, degeneracy_tol, Am)
    if stage2 == "dual":
        J, rhs = _axxb_stage2_system(a, b, s, q)
    elif stage2 == "translation":
        Rx = rotation_from_quat(q)
        J = (Am[:, :3, :3] - np.eye(3)).reshape(-1, 3)
        rhs = (np.einsum("ij,nj->ni", Rx, Bm[:, :3, 3]) - Am[:, :3, 3]).reshape(-1)
    else:
        raise ValueError(f"stage2 must be 'translation' or 'dual'; got {stage2!r}")
    t, *_ = np.linalg.lstsq(J, rhs, rcond=None)
    sv = np.linalg.svd(J, compute_uv=False)
    x = np.concatenate([q, 0.5 * q_mul(np.concatenate([[0.0], t]), q)])
    if x[0] < 0:
        x = -x
    return {"x": x, "X": dq_to_homogeneous(x), "eigenvalues": w, "gap": float(w[1] - w[0]), "sv": sv,
            "iterations": iterations}


# --- AX = YB ---------------------------------------------------------------------------------------

def _kron_rotation_init(Am: np.ndarray, Bm: np.ndarray):
    """Sign-free initial R_x, R_y from R_Ai R_X = R_Y R_Bi (linear in vec R_X, vec R_Y)."""
    I3 = np.eye(3)
    rows = [np.hstack([np.kron(I3, Ai[:3, :3]), -np.kron(Bi[:3, :3].T, I3)]) for Ai, Bi in zip(Am, Bm)]
    _, _, Vt = np.linalg.svd(np.vstack(rows), full_matrices=False)
    v = Vt[-1]
    Rx = v[:9].reshape(3, 3, order="F")
    Ry = v[9:].reshape(3, 3, order="F")
    if np.linalg.det(Rx) < 0:
        Rx, Ry = -Rx, -Ry
    return quat_from_rotation(Rx), quat_from_rotation(Ry)


def _axyb_stage1(a: np.ndarray, b: np.ndarray, qx: np.ndarray, qy: np.ndarray, max_iter: int = 10):
    n = len(a)
    La, Rb = q_left(a[:, :4]), q_right(b[:, :4])
    LtR = np.einsum("nki,nkj->nij", La, Rb)           # L(a_i)^T R(b_i)
    s = None
    for iteration in range(1, max_iter + 1):
        inner = np.einsum("ni,ni->n", q_mul(a[:, :4], qx), q_mul(qy, b[:, :4]))
        new = np.where(inner < 0, -1.0, 1.0)
        if s is not None and np.array_equal(new, s):
            break
        s = new
        S = np.einsum("n,nij->ij", s, LtR)
        M = np.block([[n * np.eye(4), -S], [-S.T, n * np.eye(4)]])
        w, V = np.linalg.eigh(M)
        z = V[:, 0]
        qx, qy = z[:4] / np.linalg.norm(z[:4]), z[4:] / np.linalg.norm(z[4:])
    return qx, qy, w, s, iteration


def _axyb_stage2_system(a, b, s, qx, qy):
    E = np.zeros((3, 4))
    E[:, 1:] = np.eye(3)
    cols = []
    for k in range(3):
        cols.append(0.5 * s[:, None] * q_mul(a[:, :4], q_mul(E[k], qx)))
    for k in range(3):
        cols.append(-0.5 * q_mul(q_mul(E[k], qy), b[:, :4]))
    J = np.stack(cols, axis=-1).reshape(-1, 6)
    rhs = -(s[:, None] * q_mul(a[:, 4:], qx) - q_mul(qy, b[:, 4:])).reshape(-1)
    return J, rhs


def _paper_axyb(a: np.ndarray, b: np.ndarray, Am: np.ndarray, Bm: np.ndarray, degeneracy_tol: float,
                stage2: str) -> dict:
    """The paper's two-stage method on poses (8-vectors a, b and their matrices Am, Bm)."""
    n = len(a)
    qx0, qy0 = _kron_rotation_init(Am, Bm)
    qx, qy, w, s, iterations = _axyb_stage1(a, b, qx0, qy0)
    gap = float(w[1] - w[0])
    if gap <= degeneracy_tol * n:
        rel = [rotation_angle_deg(Am[0][:3, :3].T @ Ai[:3, :3]) for Ai in Am]
        if max(rel) <= np.degrees(2 * np.sqrt(degeneracy_tol)):
            raise DegenerateMotionError(
                f"degenerate motions: pure translations (all {n} poses have one rotation; stage-1 eigenvalue "
                f"gap {gap:.3g} <= {degeneracy_tol:g}*n), the rotations of X and Y are undetermined")
        planar = _planar_note([invert(Bm[0]) @ Bi for Bi in Bm[1:]])
        raise DegenerateMotionError(
            f"degenerate motions: single rotation axis (all relative rotation axes parallel{planar}; stage-1 "
            f"eigenvalue gap {gap:.3g} <= {degeneracy_tol:g}*n), X and Y are undetermined")
    if stage2 == "dual":
        J, rhs = _axyb_stage2_system(a, b, s, qx, qy)
    elif stage2 == "translation":
        Ry = rotation_from_quat(qy)
        J = np.concatenate([Am[:, :3, :3], np.broadcast_to(-np.eye(3), (n, 3, 3))], axis=2).reshape(-1, 6)
        rhs = (np.einsum("ij,nj->ni", Ry, Bm[:, :3, 3]) - Am[:, :3, 3]).reshape(-1)
    else:
        raise ValueError(f"stage2 must be 'translation' or 'dual'; got {stage2!r}")
    t, *_ = np.linalg.lstsq(J, rhs, rcond=None)
    sv = np.linalg.svd(J, compute_uv=False)
    x = np.concatenate([qx, 0.5 * q_mul(np.concatenate([[0.0], t[:3]]), qx)])
    y = np.concatenate([qy, 0.5 * q_mul(np.concatenate([[0.0], t[3:]]), qy)])
    x = x if x[0] >= 0 else -x
    y = y if y[0] >= 0 else -y
    return {"x": x, "y": y, "X": dq_to_homogeneous(x), "Y": dq_to_homogeneous(y), "eigenvalues": w, "gap": gap,
            "sv": sv, "iterations": iterations}


# --- SO(3) / SE(3) helpers for the refinement (vectorized over leading axes) ----------------------------

def _hat(v: np.ndarray) -> np.ndarray:
    """Skew matrices [v]_x with [v]_x u = v x u."""
    v = np.asarray(v, dtype=float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return out


def _so3_exp(w: np.ndarray) -> np.ndarray:
    """Rotation matrices exp([w]_x) (Rodrigues)."""
    w = np.asarray(w, dtype=float)
    th = np.linalg.norm(w, axis=-1)[..., None, None]
    K = _hat(w)
    small = th < 1e-8
    ths = np.where(small, 1.0, th)
    a = np.where(small, 1 - th ** 2 / 6, np.sin(ths) / ths)
    b = np.where(small, 0.5 - th ** 2 / 24, (1 - np.cos(ths)) / ths ** 2)
    return np.eye(3) + a * K + b * (K @ K)


def _so3_log(R: np.ndarray) -> np.ndarray:
    """Rotation vectors w with exp([w]_x) = R, |w| <= pi."""
    R = np.asarray(R, dtype=float)
    cos = (np.trace(R, axis1=-2, axis2=-1) - 1) / 2
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)
    sin = np.linalg.norm(v, axis=-1) / 2
    th = np.arctan2(sin, cos)                   # accurate for small and large angles alike
    small = sin < 1e-8
    factor = np.where(small, 0.5 + th ** 2 / 12, th / (2 * np.where(small, 1.0, sin)))
    out = factor[..., None] * v
    near_pi = th > np.pi - 1e-3
    if np.any(near_pi):                         # the antisymmetric part vanishes: use quaternions
        from scipy.spatial.transform import Rotation
        out[near_pi] = Rotation.from_matrix(R[near_pi]).as_rotvec()
    return out


def _jl_inv(phi: np.ndarray) -> np.ndarray:
    """Inverse left Jacobian of SO(3): log(exp(d) exp(phi)) = phi + J_l^{-1}(phi) d + O(d^2)."""
    th = np.linalg.norm(phi, axis=-1)[..., None, None]
    K = _hat(phi)
    small = th < 1e-6
    ths = np.where(small, 1.0, th)
    c = np.where(small, 1 / 12 + th ** 2 / 720, 1 / ths ** 2 - (1 + np.cos(ths)) / (2 * ths * np.sin(ths)))
    return np.eye(3) - 0.5 * K + c * (K @ K)


def _retract(T: np.ndarray, d: np.ndarray) -> np.ndarray:
    """``[R exp([w]_x), t + v]`` for d = (w, v): the local coordinates of the refinement and of the covariance."""
    return homogeneous(T[:3, :3] @ _so3_exp(d[:3]), T[:3, 3] + d[3:6])


def _rotation_vector(T_est: np.ndarray, T_true: np.ndarray) -> np.ndarray:
    """w with R_true = R_est exp([w]_x) (radians): the coordinates in which the covariance is given."""
    return _so3_log(T_est[:3, :3].T @ T_true[:3, :3])


# --- the metric residual on SE(3) --------------------------------------------------------------------

def _axxb_metric(Am: np.ndarray, Bm: np.ndarray, X: np.ndarray, jac: bool = False):
    """Per motion: rotation vector of (A_i X)^{-1} (X B_i) and t(A_i X) - t(X B_i); optionally the
    Jacobians (m, 3, 6) with respect to d of X = _retract(X, d) at d = 0."""
    RA, tA, RB, tB = Am[:, :3, :3], Am[:, :3, 3], Bm[:, :3, :3], Bm[:, :3, 3]
    R, t = X[:3, :3], X[:3, 3]
    P = R.T @ np.swapaxes(RA, 1, 2) @ R                 # R^T R_A^T R
    er = _so3_log(P @ RB)
    et = RA @ t + tA - tB @ R.T - t
    if not jac:
        return er, et
    m = len(Am)
    Jr, Jt = np.zeros((m, 3, 6)), np.zeros((m, 3, 6))
    Jr[:, :, :3] = _jl_inv(er) @ (P - np.eye(3))
    Jt[:, :, :3] = R @ _hat(tB)
    Jt[:, :, 3:] = RA - np.eye(3)
    return er, et, Jr, Jt


def _axyb_metric(Am: np.ndarray, Bm: np.ndarray, X: np.ndarray, Y: np.ndarray, jac: bool = False):
    """Per pose: rotation vector of (A_i X)^{-1} (Y B_i) and t(A_i X) - t(Y B_i); optionally the
    Jacobians (n, 3, 12) with respect to (d_X, d_Y)."""
    RA, tA, RB, tB = Am[:, :3, :3], Am[:, :3, 3], Bm[:, :3, :3], Bm[:, :3, 3]
    Rx, tx, Ry, ty = X[:3, :3], X[:3, 3], Y[:3, :3], Y[:3, 3]
    Q = Rx.T @ np.swapaxes(RA, 1, 2) @ Ry               # R_X^T R_A^T R_Y
    er = _so3_log(Q @ RB)
    et = RA @ tx + tA - tB @ Ry.T - ty
    if not jac:
        return er, et
    n = len(Am)
    Jr, Jt = np.zeros((n, 3, 12)), np.zeros((n, 3, 12))
    Ji = _jl_inv(er)
    Jr[:, :, :3] = -Ji
    Jr[:, :, 6:9] = Ji @ Q
    Jt[:, :, 3:6] = RA
    Jt[:, :, 6:9] = Ry @ _hat(tB)
    Jt[:, :, 9:] = -np.eye(3)
    return er, et, Jr, Jt


def _axyb_noise_jacobians(Am: np.ndarray, Bm: np.ndarray, X: np.ndarray, Y: np.ndarray):
    """d(residual)/d(noise) (n, 6, 6) for the measurement model of :func:`solve_handeye_axyb`.

    Each *measured* pose T = [R, t] is perturbed as [exp([a]_x) R, t + b] (rotation about its own
    origin and translation, both in the parent frame).  A_i (target -> camera) is measured as is;
    B_i (base -> gripper) is the inverse of the measured gripper -> base pose.
    """
    RA, RB, tB = Am[:, :3, :3], Bm[:, :3, :3], Bm[:, :3, 3]
    Rx, tx, Ry = X[:3, :3], X[:3, 3], Y[:3, :3]
    er, _ = _axyb_metric(Am, Bm, X, Y)
    Ji = _jl_inv(er)
    RAt = np.swapaxes(RA, 1, 2)
    E = Rx.T @ RAt @ Ry @ RB
    n = len(Am)
    GA, GB = np.zeros((n, 6, 6)), np.zeros((n, 6, 6))
    GA[:, :3, :3] = -Ji @ (Rx.T @ RAt)
    GA[:, 3:, :3] = -_hat(RA @ tx)
    GA[:, 3:, 3:] = np.eye(3)
    tM = -(np.swapaxes(RB, 1, 2) @ tB[:, :, None])[:, :, 0]   # translation of the measured pose B_i^{-1}
    GB[:, :3, :3] = -Ji @ E
    GB[:, 3:, :3] = Ry @ RB @ _hat(tM)
    GB[:, 3:, 3:] = Ry @ RB
    return GA, GB


# --- the refinement --------------------------------------------------------------------------------

def _translation_scale(*stacks: np.ndarray) -> float:
    values = np.concatenate([np.linalg.norm(S[:, :3, 3], axis=1) for S in stacks])
    return float(max(np.median(values), 1e-300)) if values.size else 1.0


def _is_exact(rot_rms_deg: float, trans_rms: float, scale: float) -> bool:
    return rot_rms_deg < 1e-9 and trans_rms < 1e-9 * max(scale, 1e-300)


def _least_squares(fun, jac, p: int):
    from scipy.optimize import least_squares

    return least_squares(fun, np.zeros(p), jac=jac, method="lm", xtol=1e-10, ftol=1e-10, gtol=1e-10)


def _axxb_weights(er: np.ndarray, et: np.ndarray, scale: float) -> tuple[float, float]:
    """Rotation and translation residual scales (variance components, half the 6 parameters each)."""
    dof = max(3 * len(er) - 3, 1)
    sr = float(np.sqrt(np.sum(er ** 2) / dof))
    st = float(np.sqrt(np.sum(et ** 2) / dof))
    return max(sr, 1e-12), max(st, 1e-12 * scale)


def _refine_axxb(Am: np.ndarray, Bm: np.ndarray, X0: np.ndarray, rounds: int = 2):
    """Weighted nonlinear least squares of the metric residual of A_i X = X B_i from X0.

    The two blocks are weighted by 1/sigma_rot and 1/sigma_trans, estimated from the residuals
    (variance components, re-estimated ``rounds`` times), so the result does not depend on the
    translation unit.  Returns (X, record, (sigma_rot, sigma_trans)).
    """
    scale = _translation_scale(Am, Bm)
    er0, et0 = _axxb_metric(Am, Bm, X0)
    X, nfev, status = X0, 0, "converged"
    er, et = er0, et0
    sr, st = _axxb_weights(er, et, scale)
    for _ in range(rounds):
        base = X

        def fun(d, base=base, sr=sr, st=st):
            e1, e2 = _axxb_metric(Am, Bm, _retract(base, d))
            return np.concatenate([e1.ravel() / sr, e2.ravel() / st])

        def jac(d, base=base, sr=sr, st=st):
            _, _, J1, J2 = _axxb_metric(Am, Bm, _retract(base, d), jac=True)
            return np.concatenate([J1.reshape(-1, 6) / sr, J2.reshape(-1, 6) / st])

        sol = _least_squares(fun, jac, 6)
        nfev += int(sol.nfev)
        if not np.all(np.isfinite(sol.x)):
            status = "failed (non-finite step); kept the two-stage solution"
            X = X0
            break
        X = _retract(base, sol.x)
        er, et = _axxb_metric(Am, Bm, X)
        sr, st = _axxb_weights(er, et, scale)
    cost0 = float(np.sum((er0 / sr) ** 2) + np.sum((et0 / st) ** 2))
    cost = float(np.sum((er / sr) ** 2) + np.sum((et / st) ** 2))
    if cost > cost0:                     # never worse than the start in the final weights
        X, er, et, cost, status = X0, er0, et0, cost0, "no improvement; kept the two-stage solution"
    record = {
        "objective": "sum_i |w(A_i X, X B_i)|^2 / s_rot^2 + |t(A_i X) - t(X B_i)|^2 / s_trans^2 over X in SE(3), "
                     "w the rotation vector of (A_i X)^-1 X B_i (scipy.optimize.least_squares, Levenberg-Marquardt)",
        "start": "the paper's two-stage solution",
        "weights": {"sigma_rotation_deg": float(np.degrees(sr)), "sigma_translation": st,
                    "estimated": "from the residuals (variance components), re-estimated each round"},
        "rotation_change_deg": rotation_angle_deg(X0[:3, :3].T @ X[:3, :3]),
        "translation_change": float(np.linalg.norm(X[:3, 3] - X0[:3, 3])),
        "rotation_rms_deg": {"before": _rms_deg(er0), "after": _rms_deg(er)},
        "translation_rms": {"before": _rms_norm(et0), "after": _rms_norm(et)},
        "weighted_cost": {"before": cost0, "after": cost},
        "evaluations": nfev,
        "status": status,
    }
    return X, record, (sr, st)


def _rms_deg(er: np.ndarray) -> float:
    return float(np.degrees(np.sqrt(np.mean(np.sum(er ** 2, axis=1))))) if len(er) else 0.0


def _rms_norm(et: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum(et ** 2, axis=1)))) if len(et) else 0.0


def _variance_components(r: np.ndarray, Ks: Sequence[np.ndarray], v: np.ndarray, floors: np.ndarray,
                         iterations: int = 25) -> np.ndarray:
    """Maximum-likelihood variances v with r_i ~ N(0, sum_k v_k K_ik) (Fisher scoring)."""
    v = np.maximum(np.asarray(v, float), floors)
    for _ in range(iterations):
        C = sum(vk * K for vk, K in zip(v, Ks))
        try:
            Ci = np.linalg.inv(C)
        except np.linalg.LinAlgError:
            break
        P = [Ci @ K for K in Ks]
        F = np.array([[np.einsum("nij,nji->", Pk, Pl) for Pl in P] for Pk in P])
        z = np.einsum("nij,nj->ni", Ci, r)
        u = np.array([np.einsum("ni,nij,nj->", z, K, z) for K in Ks])
        try:
            new = np.linalg.solve(F, u)
        except np.linalg.LinAlgError:
            break
        new = np.maximum(new, floors)
        done = np.all(np.abs(new - v) <= 1e-6 * v)
        v = new
        if done:
            break
    return v


def _whitening(Ks: Sequence[np.ndarray], v: np.ndarray) -> np.ndarray:
    """W_i with W_i C_i W_i^T = I for C_i = sum_k v_k K_ik."""
    C = sum(vk * K for vk, K in zip(v, Ks))
    jitter = 0.0
    for _ in range(8):
        try:
            return np.linalg.inv(np.linalg.cholesky(C + jitter * np.eye(C.shape[-1])))
        except np.linalg.LinAlgError:           # rank-deficient noise model: regularize a little
            jitter = 1e-12 * float(np.max(np.abs(np.diagonal(C, axis1=1, axis2=2)))) if jitter == 0 else 100 * jitter
    raise np.linalg.LinAlgError("the residual covariance is singular")


def _axyb_covariance_parts(Am, Bm, X, Y):
    GA, GB = _axyb_noise_jacobians(Am, Bm, X, Y)

    def outer(G, sl):
        return np.einsum("nik,njk->nij", G[:, :, sl], G[:, :, sl])
    rot = outer(GA, slice(0, 3)) + outer(GB, slice(0, 3))
    tra = outer(GA, slice(3, 6)) + outer(GB, slice(3, 6))
    return rot, tra


def _refine_axyb(Am: np.ndarray, Bm: np.ndarray, X0: np.ndarray, Y0: np.ndarray, rounds: int = 3):
    """Maximum likelihood of (X, Y) under isotropic pose noise (see :func:`_axyb_noise_jacobians`).

    Each residual r_i = (rotation vector, translation difference) of A_i X = Y B_i is whitened by
    its covariance ``v_rot K_rot,i + v_trans K_trans,i`` (the noise propagated through the
    equation, which couples rotation noise into the translation residual by the lever arms); the
    two variances are estimated by maximum likelihood from the residuals.  Returns (X, Y, record,
    whitening matrices W_i (n, 6, 6), variances).
    """
    scale = _translation_scale(Am, Bm)
    er0, et0 = _axyb_metric(Am, Bm, X0, Y0)
    v = np.array([np.mean(er0 ** 2) / 2, np.mean(et0 ** 2) / 2])
    # floors: neither variance may collapse (with few poses the likelihood can grow without bound
    # as one variance goes to 0); 1e-4 of the crude start is a sigma of 1% of it
    floors = np.maximum(1e-4 * v, [1e-24, 1e-24 * scale ** 2])
    X, Y, nfev, status = X0, Y0, 0, "converged"
    for _ in range(rounds):
        Ks = _axyb_covariance_parts(Am, Bm, X, Y)
        er, et = _axyb_metric(Am, Bm, X, Y)
        v = _variance_components(np.concatenate([er, et], 1), Ks, v, floors)
        W = _whitening(Ks, v)
        bX, bY = X, Y

        def fun(d, bX=bX, bY=bY, W=W):
            e1, e2 = _axyb_metric(Am, Bm, _retract(bX, d[:6]), _retract(bY, d[6:]))
            return np.einsum("nij,nj->ni", W, np.concatenate([e1, e2], 1)).ravel()

        def jac(d, bX=bX, bY=bY, W=W):
            _, _, J1, J2 = _axyb_metric(Am, Bm, _retract(bX, d[:6]), _retract(bY, d[6:]), jac=True)
            return np.einsum("nij,njk->nik", W, np.concatenate([J1, J2], 1)).reshape(-1, 12)

        sol = _least_squares(fun, jac, 12)
        nfev += int(sol.nfev)
        if not np.all(np.isfinite(sol.x)):
            status = "failed (non-finite step); kept the two-stage solution"
            X, Y = X0, Y0
            break
        X, Y = _retract(bX, sol.x[:6]), _retract(bY, sol.x[6:])
    Ks = _axyb_covariance_parts(Am, Bm, X, Y)
    W = _whitening(Ks, v)
    er, et = _axyb_metric(Am, Bm, X, Y)
    cost = float(np.sum(np.einsum("nij,nj->ni", W, np.concatenate([er, et], 1)) ** 2))
    W0 = _whitening(_axyb_covariance_parts(Am, Bm, X0, Y0), v)
    cost0 = float(np.sum(np.einsum("nij,nj->ni", W0, np.concatenate([er0, et0], 1)) ** 2))
    if cost > cost0:
        X, Y, W, er, et, cost, status = X0, Y0, W0, er0, et0, cost0, "no improvement; kept the two-stage solution"
    record = {
        "objective": "maximum likelihood: sum_i r_i^T C_i^-1 r_i over X, Y in SE(3), r_i = (rotation vector of "
                     "(A_i X)^-1 Y B_i, t(A_i X) - t(Y B_i)), C_i = v_rot K_rot,i + v_trans K_trans,i the covariance "
                     "of r_i under isotropic noise on each measured pose (A_i, and the gripper pose B_i^-1) "
                     "(scipy.optimize.least_squares, Levenberg-Marquardt)",
        "start": "the paper's two-stage solution",
        "weights": {"sigma_rotation_deg": float(np.degrees(np.sqrt(v[0]))), "sigma_translation": float(np.sqrt(v[1])),
                    "estimated": "per measured pose, by maximum likelihood from the residuals"},
        "rotation_change_deg": rotation_angle_deg(X0[:3, :3].T @ X[:3, :3]),
        "translation_change": float(np.linalg.norm(X[:3, 3] - X0[:3, 3])),
        "rotation_change_Y_deg": rotation_angle_deg(Y0[:3, :3].T @ Y[:3, :3]),
        "translation_change_Y": float(np.linalg.norm(Y[:3, 3] - Y0[:3, 3])),
        "rotation_rms_deg": {"before": _rms_deg(er0), "after": _rms_deg(er)},
        "translation_rms": {"before": _rms_norm(et0), "after": _rms_norm(et)},
        "weighted_cost": {"before": cost0, "after": cost},
        "evaluations": nfev,
        "status": status,
    }
    return X, Y, record, W, v


# --- uncertainty -------------------------------------------------------------------------------------

#: Confidence level of the reported regions and intervals.
CONFIDENCE = 0.95
#: Fewest poses (jackknife clusters) for which an uncertainty is reported.
MIN_UNCERTAINTY_CLUSTERS = 5


def _one_step_jackknife(J: np.ndarray, r: np.ndarray, clusters: Sequence[np.ndarray]):
    """Jackknife covariance of the least-squares estimate from one Gauss-Newton step per cluster.

    J (m, k, p) and r (m, k) are the whitened Jacobian and residual blocks at the solution; removing
    the equations of cluster c moves the estimate by about ``(H - H_c)^{-1} g_c`` (H = sum J^T J,
    g_c the gradient of the removed equations).  Returns (V, shifts) or (None, reason).
    """
    HJ = np.einsum("mki,mkj->mij", J, J)
    g = np.einsum("mki,mk->mi", J, r)
    H = HJ.sum(0)
    shifts = []
    for mask in clusters:
        Hc = H - HJ[mask].sum(0)
        sv = np.linalg.svd(Hc, compute_uv=False)
        if sv[-1] <= 1e-12 * sv[0]:
            return None, "leaving one pose out makes the problem singular (too few or degenerate poses)"
        shifts.append(np.linalg.solve(Hc, g[mask].sum(0)))
    D = np.array(shifts)
    n = len(D)
    Dm = D - D.mean(0)
    return (n - 1) / n * (Dm.T @ Dm), D


def _uncertainty_block(V: np.ndarray, offset: int, n: int, c: float, tq: float) -> dict:
    deg = np.degrees(1.0)
    Vr = V[offset:offset + 3, offset:offset + 3]
    Vt = V[offset + 3:offset + 6, offset + 3:offset + 6]
    Vrt = V[offset:offset + 3, offset + 3:offset + 6]
    sr = np.sqrt(np.clip(np.diag(Vr), 0, None))
    st = np.sqrt(np.clip(np.diag(Vt), 0, None))
    return {
        "rotation_covariance_deg2": (Vr * deg ** 2).tolist(),
        "translation_covariance": Vt.tolist(),
        "rotation_translation_covariance_deg": (Vrt * deg).tolist(),
        "rotation_sd_deg": (sr * deg).tolist(),
        "translation_sd": st.tolist(),
        "rotation_halfwidth_deg": (tq * sr * deg).tolist(),
        "translation_halfwidth": (tq * st).tolist(),
        "rotation_bound_deg": float(np.sqrt(c * max(np.linalg.eigvalsh(Vr).max(), 0.0)) * deg),
        "translation_bound": float(np.sqrt(c * max(np.linalg.eigvalsh(Vt).max(), 0.0))),
    }


def _uncertainty(J, r, clusters, names, unit_of_cluster: str) -> dict:
    from scipy import stats

    n = len(clusters)
    base = {"method": f"one-step jackknife over {unit_of_cluster}s: leave one {unit_of_cluster} out, one "
                      "Gauss-Newton step of the weighted least squares from the solution",
            "confidence": CONFIDENCE, "clusters": n,
            "coordinates": "R_true = R exp([w]_x) (w in degrees, in the frame of the estimate), t_true = t + v",
            "region": "ellipsoid d^T V^-1 d <= threshold for d = w (rotation) and d = v (translation) separately; "
                      "bound = its largest radius; halfwidth = per-coordinate interval t(n-1) * sd"}
    if n < MIN_UNCERTAINTY_CLUSTERS:
        return {**base, "available": False,
                "reason": f"{n} {unit_of_cluster}s; the uncertainty needs at least {MIN_UNCERTAINTY_CLUSTERS}"}
    V, detail = _one_step_jackknife(J, r, clusters)
    if V is None:
        return {**base, "available": False, "reason": detail}
    c = float(3 * (n - 1) / (n - 3) * stats.f.ppf(CONFIDENCE, 3, n - 3))
    tq = float(stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1))
    out = {**base, "available": True, "threshold": c,
           "threshold_formula": "3 (n-1)/(n-3) F(3, n-3; 0.95), n = clusters", "t_quantile": tq,
           "covariance": V.tolist()}
    for k, name in enumerate(names):
        out[name] = _uncertainty_block(V, 6 * k, n, c, tq)
    return out


def region_contains(uncertainty: dict, name: str, estimate: np.ndarray, truth: np.ndarray) -> tuple[bool, bool]:
    """Do the 95% regions of ``uncertainty[name]`` (rotation, translation) contain ``truth``?"""
    block = uncertainty[name]
    w = np.degrees(_rotation_vector(np.asarray(estimate, float), np.asarray(truth, float)))
    v = np.asarray(truth, float)[:3, 3] - np.asarray(estimate, float)[:3, 3]
    c = uncertainty["threshold"]

    def inside(V, d):
        V = np.asarray(V, float)
        return bool(d @ np.linalg.lstsq(V, d, rcond=None)[0] <= c)
    return inside(block["rotation_covariance_deg2"], w), inside(block["translation_covariance"], v)


# --- diagnostics: screw congruence, motion, units, frame convention ----------------------------------

#: A pair fails the screw-congruence test above this robust z-score (angle or pitch).
CONGRUENCE_Z = 5.0
#: Warn below this spread of the rotation axes (degrees).
PARALLEL_AXES_DEG = 15.0
#: Warn when the median rotation angle of the motions is below this (degrees).
SMALL_ROTATION_DEG = 10.0
#: Planar motion: parallel axes and translations within this fraction of the plane perpendicular to them.
PLANAR_FRACTION = 0.05
#: Warn when the stage-1 eigen gap per equation is below this (per model: the AX = YB gap, over
#: absolute poses, is smaller; generic 20-pose sets give about 0.55 and 0.15, axes within 5 degrees
#: 0.002 and 0.0005, rotations of 4 degrees 0.003 and 0.0008).
EIGEN_GAP_PER_EQUATION_WARN = {"axxb": 0.01, "axyb": 0.002}
#: Warn when the condition number of stage 2 (or of the refinement) is above this.
CONDITION_WARN = 1e3


def _screw(Tm: np.ndarray):
    """Rotation angles (rad), unit axes and pitches t . axis of rigid motions (m, 4, 4)."""
    w = _so3_log(Tm[:, :3, :3])
    th = np.linalg.norm(w, axis=1)
    axes = w / np.maximum(th, 1e-300)[:, None]
    return th, axes, np.einsum("ni,ni->n", axes, Tm[:, :3, 3])


def _robust_sigma(x: np.ndarray, floor: float) -> float:
    return max(float(np.median(np.abs(x))) / 0.6745 if len(x) else 0.0, floor)


def _screw_congruence(Ma: np.ndarray, Mb: np.ndarray, scale: float) -> dict:
    """The screw invariants of congruent motions agree: angle(A) = angle(B), pitch(A) = pitch(B).

    Robust z-scores per motion pair.  Angle: |angle(A) - angle(B)| over its median-based sigma
    s_a.  Pitch: the axis is known to about s / (2 sin(theta/2)), so the pitch difference has
    variance about alpha + beta L^2 with L^2 = (|t_A,perp|^2 + |t_B,perp|^2) / (8 sin^2(theta/2))
    (t_perp the translation across the axis), beta = s_a^2 / 2 and alpha (the translation noise)
    from the median; pairs whose axis is not defined (2 sin(theta/2) < 20 s_a) skip the pitch test.
    """
    ta, na, da = _screw(Ma)
    tb, nb, db = _screw(Mb)
    dth = np.abs(ta - tb)
    near_pi = (ta > np.radians(170)) | (tb > np.radians(170))     # the axis sign is ambiguous there
    dd = np.where(near_pi, np.abs(np.abs(da) - np.abs(db)), np.abs(da - db))
    s_a = _robust_sigma(dth, np.radians(1e-6))
    z_angle = dth / s_a
    sin_half = np.sin(np.minimum(ta, tb) / 2)
    defined = 2 * sin_half >= 20 * s_a
    tpa = Ma[:, :3, 3] - da[:, None] * na
    tpb = Mb[:, :3, 3] - db[:, None] * nb
    L2 = (np.sum(tpa ** 2, 1) + np.sum(tpb ** 2, 1)) / (8 * np.maximum(sin_half, 1e-12) ** 2)
    beta = s_a ** 2 / 2
    resid = np.maximum(dd ** 2 - beta * L2, 0)[defined]
    alpha = max(float(np.median(resid)) / 0.455 if resid.size else 0.0, (1e-9 * scale) ** 2)
    z_pitch = np.where(defined, dd / np.sqrt(alpha + beta * L2), 0.0)
    z = np.maximum(z_angle, z_pitch)
    return {"angle_a": ta, "angle_b": tb, "pitch_a": da, "pitch_b": db, "angle_diff": dth, "pitch_diff": dd,
            "z": z, "z_angle": z_angle, "z_pitch": z_pitch, "pitch_tested": defined,
            "flagged": np.flatnonzero(z > CONGRUENCE_Z)}


def _axis_spread_deg(angles: np.ndarray, axes: np.ndarray):
    """Spread of the rotation axes (degrees, sign-free), weighted by sin^2(theta/2); and the mean axis."""
    w = np.sin(angles / 2) ** 2
    if w.sum() <= 0:
        return 0.0, np.array([0.0, 0.0, 1.0])
    S = np.einsum("n,ni,nj->ij", w, axes, axes) / w.sum()
    lam, vec = np.linalg.eigh(S)
    return float(np.degrees(np.arctan(np.sqrt(max(lam[1], 0.0) / max(lam[2], 1e-300))))), vec[:, 2]


def _out_of_plane(Tm: np.ndarray, normal: np.ndarray) -> float:
    t = Tm[:, :3, 3]
    total = float(np.sum(t ** 2))
    return float(np.sqrt(np.sum((t @ normal) ** 2) / total)) if total > 0 else 0.0


def _planar_note(motions) -> str:
    Tm = np.asarray(motions, float).reshape(-1, 4, 4)
    if not len(Tm):
        return ""
    th, axes, _ = _screw(Tm)
    k = int(np.argmax(th))
    if th[k] <= 0:
        return ""
    frac = _out_of_plane(Tm, axes[k])
    if frac < PLANAR_FRACTION:
        return (f"; planar motion: the translations lie in the plane perpendicular to the axis "
                f"(out-of-plane {100 * frac:.2g}%)")
    return ""


_UNIT_FACTORS = ((1000.0, "mm against m"), (100.0, "cm against m"), (10.0, "mm against cm"),
                 (25.4, "mm against inches"), (39.37, "inches against m"), (304.8, "mm against feet"))


def _units_check(pa: np.ndarray, pb: np.ndarray, angles: np.ndarray, labels: tuple[str, str]) -> dict:
    """Screw pitches are in translation units: pitch(B) = k pitch(A) with k != 1 means mixed units."""
    ok = angles > np.radians(5)
    pa, pb = pa[ok], pb[ok]
    out = {"pairs": int(ok.sum()), "ratio": None, "suspect": False,
           "test": f"pitch({labels[1]}) = k pitch({labels[0]}) by least squares over motions rotating > 5 deg"}
    if len(pa) < 3 or np.sum(pa ** 2) <= 0:
        out["note"] = "too few motions with a defined pitch"
        return out
    k = float(np.sum(pa * pb) / np.sum(pa ** 2))
    rss1 = float(np.sum((pb - pa) ** 2))
    rssk = float(np.sum((pb - k * pa) ** 2))
    out.update({"ratio": k, "rss_ratio_1": rss1, "rss_ratio_k": rssk})
    if (k > 2 or 0 < k < 0.5) and rssk < 0.1 * rss1:
        out["suspect"] = True
        big = max(k, 1 / k)
        name = next((label for f, label in _UNIT_FACTORS if abs(np.log(big / f)) < np.log(1.1)), None)
        hi, lo = (labels[1], labels[0]) if k > 1 else (labels[0], labels[1])
        guess = f": {hi} in {name.split(' against ')[0]} and {lo} in {name.split(' against ')[1]}?" if name else ""
        out["warning"] = (f"units: the {hi} translations look {big:.4g}x the {lo}'s (screw pitch ratio "
                          f"{k:.4g} over {len(pa)} motions; residual {rssk / max(rss1, 1e-300):.2g} of that "
                          f"at ratio 1){guess} the result is meaningless in mixed units")
    return out


def _motion_diagnostics(Ma: np.ndarray, Mb: np.ndarray, labels: tuple[str, str], scale: float) -> tuple[dict, list]:
    """Solution-free diagnostics of congruent motion pairs (Ma_k X = X Mb_k) and their warnings."""
    warns = []
    cong = _screw_congruence(Ma, Mb, scale)
    th, axes, _ = _screw(Ma)
    spread, normal = _axis_spread_deg(th, axes)
    angles = np.degrees(th)
    out_of_plane = _out_of_plane(Ma, normal)
    motion = {"rotation_angle_deg": {"min": float(angles.min()), "median": float(np.median(angles)),
                                     "max": float(angles.max())},
              "axis_spread_deg": spread, "mean_axis": normal.tolist(),
              "out_of_plane_fraction": out_of_plane,
              "thresholds": {"parallel_axes_deg": PARALLEL_AXES_DEG, "small_rotation_deg": SMALL_ROTATION_DEG,
                             "planar_fraction": PLANAR_FRACTION}}
    causes = []
    if angles.max() < 1.0:
        warns.append(f"pure translations: no motion rotates more than {angles.max():.3g} deg; the rotation "
                     f"of X is nearly undetermined")
        causes.append("pure translations")
    else:
        if spread < PARALLEL_AXES_DEG and out_of_plane < PLANAR_FRACTION:
            warns.append(f"planar motion: the rotation axes spread only {spread:.3g} deg (warn below "
                         f"{PARALLEL_AXES_DEG:g}) and the translations lie within {100 * out_of_plane:.2g}% of the "
                         f"plane perpendicular to them; the translation of X along that normal is not determined")
            causes.append("planar motion")
        elif spread < PARALLEL_AXES_DEG:
            warns.append(f"nearly parallel rotation axes: the axes spread {spread:.3g} deg (warn below "
                         f"{PARALLEL_AXES_DEG:g}); the rotation of X about the common axis rests on the "
                         f"translations (the paper's stage 1 alone is unreliable here)")
            causes.append("nearly parallel rotation axes")
        if np.median(angles) < SMALL_ROTATION_DEG:
            warns.append(f"small rotations: median rotation {np.median(angles):.3g} deg, smallest "
                         f"{angles.min():.3g} deg (warn below a median of {SMALL_ROTATION_DEG:g}); rotation "
                         f"noise is amplified")
            causes.append("small rotations")
    motion["causes"] = causes
    units = _units_check(cong["pitch_a"], cong["pitch_b"], np.minimum(cong["angle_a"], cong["angle_b"]), labels)
    if units.get("warning"):
        warns.append(units["warning"])
    return {"screw": cong, "motion": motion, "units": units}, warns


def _congruence_json(cong: dict, pairs=None, per_pose: int | None = None) -> dict:
    out = {"threshold_z": CONGRUENCE_Z,
           "median_angle_diff_deg": float(np.degrees(np.median(cong["angle_diff"]))),
           "median_pitch_diff": float(np.median(cong["pitch_diff"])),
           "max_angle_diff_deg": float(np.degrees(cong["angle_diff"].max())),
           "max_pitch_diff": float(cong["pitch_diff"].max()),
           "flagged": [list(map(int, pairs[k])) if pairs is not None else int(k) for k in cong["flagged"]],
           "test": "per motion pair, |angle(A) - angle(B)| and |pitch(A) - pitch(B)| (congruent motions have "
                   "equal screw invariants); z = the larger of the two over its robust (median) sigma"}
    if per_pose is None:
        out.update({"angle_diff_deg": np.degrees(cong["angle_diff"]).tolist(),
                    "pitch_diff": cong["pitch_diff"].tolist(), "z": cong["z"].tolist()})
    else:
        P = np.asarray(pairs)
        med_z, med_a = [], []
        for k in range(per_pose):
            m = (P[:, 0] == k) | (P[:, 1] == k)
            med_z.append(float(np.median(cong["z"][m])) if m.any() else None)
            med_a.append(float(np.degrees(np.median(cong["angle_diff"][m]))) if m.any() else None)
        out.update({"per_pose_median_angle_diff_deg": med_a, "per_pose_median_z": med_z,
                    "pairs": "all pose pairs (i, j), i < j: A_j^-1 A_i X = X B_j^-1 B_i"})
    return out


def _congruence_warning(cong: dict, describe, pairs=None) -> str | None:
    """A warning when the failures are more than chance: at least 2 pairs and 1% of them, or a pose
    most of whose pairs fail."""
    flagged = cong["flagged"]
    suspects = []
    if pairs is not None and len(flagged):
        suspects, _ = _vote(np.asarray(pairs), cong["z"] > CONGRUENCE_Z, int(np.max(pairs)) + 1)
    if not suspects and len(flagged) < max(2, 0.01 * len(cong["z"])):
        return None
    k = int(flagged[np.argmax(cong["z"][flagged])])
    return (f"screw congruence: {len(flagged)} of {len(cong['z'])} motion pairs disagree beyond "
            f"{CONGRUENCE_Z:g} robust sigmas (worst {describe(k)}: rotation {np.degrees(cong['angle_a'][k]):.4g} "
            f"vs {np.degrees(cong['angle_b'][k]):.4g} deg, pitch {cong['pitch_a'][k]:.4g} vs {cong['pitch_b'][k]:.4g})"
            + (f"; most pairs of poses {sorted(int(p) for p in suspects)} fail" if suspects else "")
            + "; outliers, stale poses or bad time alignment? (robust=True / --robust rejects them)")


def _conditioning_warnings(model: str, gap: float, n_used: int, sv: np.ndarray, causes: Sequence[str],
                           refined_condition: float | None) -> list:
    warns = []
    cause = f" ({', '.join(causes)})" if causes else ""
    per = gap / max(n_used, 1)
    limit = EIGEN_GAP_PER_EQUATION_WARN[model]
    if per < limit:
        warns.append(f"stage 1 ill-conditioned: eigen gap {gap:.3g} = {per:.3g} per equation (warn below "
                     f"{limit:g}){cause}; the two-stage rotation is unreliable")
    cond = _condition(sv)
    if cond is not None and cond > CONDITION_WARN:
        warns.append(f"stage 2 ill-conditioned: condition number {cond:.3g} of the translation least squares "
                     f"(warn above {CONDITION_WARN:g}){cause}")
    if refined_condition is not None and refined_condition > CONDITION_WARN ** 2:
        warns.append(f"refinement ill-conditioned: condition number {refined_condition:.3g} of the weighted normal "
                     f"equations{cause}; some direction of X is barely determined (see the uncertainty)")
    return warns


def _frame_variants(hand, eye, model: str, pairs=None) -> dict:
    """Rotation residual RMS of the paper's solution with the robot and/or camera poses inverted."""
    H = [np.asarray(h, float) for h in hand]
    E = [np.asarray(e, float) for e in eye]
    if model == "axxb" and pairs is None:
        pairs = [(i, j) for i in range(len(H)) for j in range(i + 1, len(H))]
    if model == "axxb" and len(pairs) > 120:           # a deterministic subset keeps this cheap
        pairs = [pairs[k] for k in np.linspace(0, len(pairs) - 1, 120).astype(int)]
    variants = {"as given": (H, E), "camera poses inverted": (H, [invert(e) for e in E]),
                "robot poses inverted": ([invert(h) for h in H], E),
                "both inverted": ([invert(h) for h in H], [invert(e) for e in E])}
    rms = {}
    for name, (h, e) in variants.items():
        try:
            if model == "axxb":
                A, B = relative_motions(h, e, pairs)
            else:
                A, B = e, [invert(x) for x in h]
            a, b = _as_dq(A, "A"), _as_dq(B, "B")
            Am, Bm = _as_matrices(a), _as_matrices(b)
            P = (_paper_axxb if model == "axxb" else _paper_axyb)(a, b, Am, Bm, DEGENERACY_TOL, "dual")
            rot, *_ = _residuals(Am, Bm, P["X"], P.get("Y", P["X"]))
            rms[name] = float(np.sqrt(np.mean(rot ** 2)))
        except (DegenerateMotionError, ValueError, np.linalg.LinAlgError):
            rms[name] = None
    return rms


def check_frame_convention(hand: Sequence[Any], eye: Sequence[Any], *, model: str = "axxb",
                           pairs: Iterable[tuple[int, int]] | None = None) -> dict:
    """Does inverting the camera (or robot) poses fit better than the poses as given?

    ``hand`` are gripper -> base poses, ``eye`` target -> camera poses (OpenCV's convention, as
    :func:`relative_motions`).  A camera pose given as camera -> target, or a robot pose given as
    base -> gripper (or an eye-to-hand setup passed as eye-in-hand), leaves every motion's screw
    invariants unchanged but no X fits: the rotation residual of the solution shows it.  Each of
    the four readings is solved by the paper's method; the result names the best and, when it is
    not "as given" and fits at least 3x better (and by more than 0.1 degree), a warning.  Inverting
    either stream alone fits equally well (the test tells that one stream is inverted, not which),
    and inverting both is consistent again (not detectable).
    """
    if model not in ("axxb", "axyb"):
        raise ValueError(f"model must be 'axxb' or 'axyb'; got {model!r}")
    rms = _frame_variants(hand, eye, model, None if pairs is None else list(pairs))
    known = {k: v for k, v in rms.items() if v is not None}
    out = {"rotation_rms_deg": rms, "best": None, "suspect": False,
           "test": "rotation residual RMS of the paper's solution for each reading of the poses"}
    if not known:
        return out
    best = min(known, key=known.get)
    out["best"] = best
    given = rms.get("as given")
    if best != "as given" and (given is None or (known[best] * 3 < given and given - known[best] > 0.1)):
        out["suspect"] = True
        cam, rob = known.get("camera poses inverted"), known.get("robot poses inverted")
        if cam is not None and rob is not None and abs(cam - rob) <= 1e-3 * max(cam, rob) + 1e-12:
            # inverting either stream alone fits equally well: the test cannot tell which one it is
            what = "camera poses (or, equally well, the robot poses) inverted"
            hint = ("one stream is in the inverse convention: camera -> target given for target -> camera, "
                    "or base -> gripper for gripper -> base (an eye-to-hand setup passed as eye-in-hand)")
        else:
            what = best
            hint = {"camera poses inverted": "camera -> target given for target -> camera?",
                    "robot poses inverted": "base -> gripper given for gripper -> base, or an eye-to-hand setup "
                                            "passed as eye-in-hand?",
                    "both inverted": "both pose streams in the inverse convention?"}[best]
        given_text = "no solution" if given is None else f"{given:.3g} deg"
        out["warning"] = (f"frame convention: with the {what} the rotation residual RMS is {known[best]:.3g} deg "
                          f"against {given_text} as given ({hint})")
    return out


# --- outlier rejection (consensus on the screw-congruence test) -----------------------------------------

def _vote(pairs: np.ndarray, bad: np.ndarray, n_units: int, min_pairs: int = 3, fraction: float = 0.5):
    """Greedily reject the pose with the largest share of failing pairs while that share exceeds
    ``fraction`` (over its pairs among the poses not yet rejected)."""
    active = np.ones(len(pairs), bool)
    rejected = []
    while True:
        best, best_share = None, fraction
        for k in range(n_units):
            if k in rejected:
                continue
            m = active & ((pairs[:, 0] == k) | (pairs[:, 1] == k))
            if m.sum() < min_pairs:
                continue
            share = float(bad[m].mean())
            if share > best_share:
                best, best_share = k, share
        if best is None:
            return rejected, active
        rejected.append(best)
        active &= ~((pairs[:, 0] == best) | (pairs[:, 1] == best))


#: Post-fit outliers: a normalized residual e (6 components) beyond sqrt(q) median(e), with q the
#: ratio of the 0.9999 quantile of chi^2(6) to its median (27.86 / 5.35): about 2.28 medians.
POST_FIT_FACTOR = float(np.sqrt(27.856 / 5.348))


def _reject_motions(P, bad: np.ndarray, candidates: np.ndarray, min_pairs: int = 3):
    """(rejected poses, kept mask) among ``candidates`` (a mask over the motions), from failures ``bad``.

    With pose indices P a motion can only be wrong through one of its poses: poses most of whose
    pairs fail are rejected with all their pairs, and a failing motion is rejected by itself only
    when one of its poses has fewer than ``min_pairs`` pairs (no vote possible).  Without P every
    failing motion is rejected.
    """
    if P is None:
        return [], candidates & ~bad
    idx = np.flatnonzero(candidates)
    sub = P[idx]
    rejected, active = _vote(sub, bad[idx], int(P.max()) + 1, min_pairs=min_pairs)
    keep = np.zeros(len(bad), bool)
    keep[idx[active]] = True
    counts = np.bincount(sub[active].ravel(), minlength=int(P.max()) + 1)
    weak = (counts[P[:, 0]] < min_pairs) | (counts[P[:, 1]] < min_pairs)
    keep &= ~(bad & weak)
    return rejected, keep


def _post_fit_outliers(e: np.ndarray) -> np.ndarray:
    """Equations whose normalized residual is an outlier of a (robustly scaled) chi distribution."""
    return e > POST_FIT_FACTOR * float(np.median(e))


# --- public solvers -------------------------------------------------------------------------------------

#: Methods of :func:`solve_handeye_axxb` / :func:`solve_handeye_axyb`.
METHODS = ("refined", "paper")
DEFAULT_METHOD = "refined"


def _check_method(method: str) -> None:
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}; got {method!r}")


def _pairs_array(pairs, n: int):
    if pairs is None:
        return None
    P = np.array([tuple(map(int, p)) for p in pairs], dtype=int).reshape(-1, 2)
    if len(P) != n:
        raise ValueError(f"pairs gives {len(P)} pose pairs for {n} motions")
    if len(P) and P.min() < 0:
        raise ValueError("pairs must hold non-negative pose indices")
    return P


def solve_handeye_axxb(A_list: Sequence[Any], B_list: Sequence[Any], *, method: str = DEFAULT_METHOD,
                       robust: bool = False, pairs: Iterable[tuple[int, int]] | None = None,
                       uncertainty: bool = True, degeneracy_tol: float = DEGENERACY_TOL,
                       stage2: str = "dual") -> HandEyeResult:
    """Solve A_i X = X B_i (paper sdqo (23), as (26) / (28)).

    Parameters
    ----------
    A_list, B_list : motion pairs, each a 4 x 4 rigid transform or a unit dual quaternion 8-vector
        (either sign).  For eye-in-hand poses build them with :func:`relative_motions`.
    method : ``"refined"`` (default): the two-stage solution, refined by weighted nonlinear least
        squares of the metric residual on SE(3) (:func:`_refine_axxb`; rotation and translation
        residuals weighted by their estimated scales, so the translations also determine the
        rotation: with nearly parallel axes that is what makes it well-posed).  ``"paper"``: the
        paper's two-stage method alone (below), as the verification claims use it.
    robust : reject outliers first by consensus on the screw-congruence test (per motion pair, the
        rotation angles and the pitches of A_i and B_i must agree), by pose when ``pairs`` says which
        poses each motion joins; then once more by the residuals of the fit.
    pairs : the pose indices (i, j) of each motion (as :func:`relative_motions`); used to reject and
        report poses and to compute the uncertainty over poses (the motions of all pairs i < j are
        not independent).  Without it every motion counts as independent.
    uncertainty : compute the covariance of X (method ``"refined"`` only; one-step jackknife).

    The two-stage method: stage 1 (standard part, EQQOPI (20)) minimizes ``sum_i |s_i a_i q - q b_i|^2``
    over unit quaternions q: the eigenvector of the smallest eigenvalue of the symmetric 4 x 4
    matrix ``M = sum_i C_i^T C_i``, ``C_i = s_i L(a_i) - R(b_i)``.  The signs: a^_i and -a^_i are the
    same motion, but ``a q - q b`` and ``-a q - q b`` are different residuals.  At the true X the
    scalar parts agree (``a_i = q b_i q*`` are conjugate), so we start with ``s_i`` making
    ``s_i a_i0 b_i0 >= 0`` (Daniilidis' alignment), then re-choose each ``s_i`` as the sign of
    ``<a_i q, q b_i>`` with the current q and re-solve until the signs are stable.  The second pass
    matters for rotations near 180 degrees, where both scalar parts are near zero and noise can
    flip the first choice.

    Stage 2 (dual part) fixes q and writes ``q_d = (1/2) t q``, which is exactly the solution set
    of the unit condition (6) ``q q_d* + q_d q* = 0``; it minimizes, over t in R^3, the sum of
    squared dual parts of the residuals, ``sum_i |s_i(a_i q_d + a_id q) - (q b_id + q_d b_i)|^2``
    (linear least squares, ``numpy.linalg.lstsq``; the default ``stage2="dual"``).  With
    ``stage2="translation"`` it instead minimizes the translation block of A_i X - X B_i,
    ``sum_i ||(R_Ai - I) t - (R_X t_Bi - t_Ai)||^2`` (as Tsai/Park/Horaud); the two coincide up to
    the factor 1/4 when stage 1 is exact, and on 30 noisy synthetic seeds the dual form was
    slightly more accurate (mean translation error 0.00363 vs 0.00391).  The dual form is a
    least-squares reading of the dual part; it is *not* the dual part of the objective (28) as printed, which does not determine
    ``q_d`` at all (:func:`paper_formulation_determines_dual_part`).

    Scaling every translation by ``s`` scales the stage-2 right-hand side, hence t, by ``s``
    and leaves stage 1 unchanged (translation-unit invariance); the refinement's weights scale
    with the translations, so it is invariant too.

    Raises
    ------
    DegenerateMotionError
        fewer than 2 motions; pure translations (largest stage-1 eigenvalue ``<= tol * n``);
        a single rotation axis (eigenvalue gap ``lambda_2 - lambda_1 <= tol * n``), with
        ``tol = degeneracy_tol`` (default :data:`DEGENERACY_TOL` = 1e-10); after ``robust``
        rejection, too few motions left.
    """
    _check_method(method)
    if len(A_list) != len(B_list):
        raise ValueError(f"{len(A_list)} A motions but {len(B_list)} B motions")
    n = len(A_list)
    if n < 2:
        raise DegenerateMotionError(
            f"degenerate motions: AX = XB needs at least 2 motion pairs with non-parallel rotation axes; got {n}")
    a, b = _as_dq(A_list, "A"), _as_dq(B_list, "B")
    Am, Bm = _as_matrices(a), _as_matrices(b)
    P = _pairs_array(pairs, n)
    scale = _translation_scale(Am, Bm)
    pre, warns = _motion_diagnostics(Am, Bm, ("robot (A)", "camera (B)"), scale)
    cong = pre["screw"]

    def describe(k):
        return f"motion {k}" + (f" (poses {P[k, 0]}, {P[k, 1]})" if P is not None else "")

    used = np.arange(n)
    robust_info = None
    if robust:
        bad = cong["z"] > CONGRUENCE_Z
        rejected_poses, keep = _reject_motions(P, bad, np.ones(n, bool))
        used = np.flatnonzero(keep)
        robust_info = {"method": "consensus on the screw-congruence test (pairs beyond z = "
                                 f"{CONGRUENCE_Z:g}; a pose is rejected when more than half of its pairs fail), "
                                 "then once more on the residuals of the fit (beyond 2.28 times their median: the 0.9999 "
                                 "quantile of a chi distribution with 6 degrees of freedom)",
                       "rejected_poses": sorted(int(k) for k in rejected_poses),
                       "rejected_by_congruence": [int(k) for k in np.flatnonzero(~keep)]}
        if len(used) < 2:
            raise DegenerateMotionError(
                f"degenerate motions: robust rejection left {len(used)} of {n} motion pairs")
    elif len(cong["flagged"]):
        warns.append(_congruence_warning(cong, describe, P))

    def solve(idx):
        paper = _paper_axxb(a[idx], b[idx], Am[idx], Bm[idx], degeneracy_tol, stage2)
        X, record, sig = paper["X"], None, None
        if method == "refined":
            rot0, tra0, rr, tr = _residuals(Am[idx], Bm[idx], X, X)
            if _is_exact(rr, tr, scale):
                er, et = _axxb_metric(Am[idx], Bm[idx], X)
                record = {"status": "skipped: the two-stage solution fits exactly", "rotation_change_deg": 0.0,
                          "translation_change": 0.0}
                sig = _axxb_weights(er, et, scale)
            else:
                X, record, sig = _refine_axxb(Am[idx], Bm[idx], X)
        return paper, X, record, sig

    paper, X, record, sig = solve(used)
    if robust and method == "refined":
        er, et = _axxb_metric(Am[used], Bm[used], X)
        e = np.sqrt(np.sum((er / sig[0]) ** 2, 1) + np.sum((et / sig[1]) ** 2, 1))
        out = _post_fit_outliers(e)
        if out.any():
            bad = np.zeros(n, bool)
            bad[used[out]] = True
            candidates = np.zeros(n, bool)
            candidates[used] = True
            more_poses, keep = _reject_motions(P, bad, candidates)
            if 2 <= keep.sum() < len(used):
                robust_info["rejected_by_residual"] = [int(k) for k in used if not keep[k]]
                used = np.flatnonzero(keep)
                robust_info["rejected_poses"] = sorted(set(robust_info["rejected_poses"]) | set(map(int, more_poses)))
                paper, X, record, sig = solve(used)
    if robust_info is not None:
        robust_info["rejected_motions"] = [int(k) for k in sorted(set(range(n)) - set(used.tolist()))]
        robust_info["kept_motions"] = int(len(used))
        if robust_info["rejected_motions"]:
            poses = robust_info["rejected_poses"]
            warns.append(f"robust: rejected {len(robust_info['rejected_motions'])} of {n} motions"
                         + (f", poses {poses}" if poses else "")
                         + f" (screw congruence / residuals); solved with {len(used)}")
    x = paper["x"] if method == "paper" else homogeneous_to_dq(X)
    unc = None
    refined_cond = None
    if method == "refined":
        er, et, Jr, Jt = _axxb_metric(Am[used], Bm[used], X, jac=True)
        J = np.concatenate([Jr / sig[0], Jt / sig[1]], 1)
        r = np.concatenate([er / sig[0], et / sig[1]], 1)
        refined_cond = _condition(np.sqrt(np.abs(np.linalg.eigvalsh(np.einsum("mki,mkj->ij", J, J)))))
        if uncertainty:
            if P is not None:
                Pu = P[used]
                clusters = [(Pu[:, 0] == k) | (Pu[:, 1] == k) for k in np.unique(Pu)]
                unit = "pose"
            else:
                clusters = [np.arange(len(used)) == k for k in range(len(used))]
                unit = "motion"
            unc = _uncertainty(J, r, clusters, ["X"], unit)
    rot, tra, rrms, trms = _residuals(Am, Bm, X, X, used)
    warns += _conditioning_warnings("axxb", paper["gap"], len(used), paper["sv"], pre["motion"]["causes"],
                                    refined_cond)
    diagnostics = {"screw_congruence": _congruence_json(cong, P),
                   "motion": pre["motion"], "units": pre["units"],
                   "conditioning": {"stage1_eigen_gap": paper["gap"],
                                    "stage1_eigen_gap_per_equation": paper["gap"] / len(used),
                                    "stage2_condition_number": _condition(paper["sv"]),
                                    "refined_condition_number": refined_cond},
                   "frame_convention": {"note": "needs the absolute poses: calibrate_handeye(hand, eye) or the "
                                                "command line test it"}}
    return HandEyeResult("axxb", X, None, x, None, rot, tra, rrms, trms, paper["eigenvalues"], paper["gap"],
                         paper["sv"], paper["iterations"], n, method=method, refinement=record,
                         diagnostics=diagnostics, warnings=tuple(w for w in warns if w), robust=robust_info,
                         uncertainty=unc, used=tuple(int(k) for k in used))


def solve_handeye_axyb(A_list: Sequence[Any], B_list: Sequence[Any], *, method: str = DEFAULT_METHOD,
                       robust: bool = False, uncertainty: bool = True,
                       degeneracy_tol: float = DEGENERACY_TOL, stage2: str = "dual") -> HandEyeResult:
    """Solve A_i X = Y B_i (paper sdqo (25), as (27) / (29); Zhuang-Roth-Sudhakar, Li-Wang-Wu).

    ``A_i`` and ``B_i`` are absolute poses (robot-world/hand-eye: ``A_i`` world -> camera,
    ``B_i`` base -> gripper, X base -> world, Y gripper -> camera, as OpenCV's
    ``calibrateRobotWorldHandEye``), each a 4 x 4 transform or a unit dual quaternion 8-vector.

    ``method="refined"`` (default) refines the two-stage solution by maximum likelihood under
    isotropic noise on each measured pose (A_i, and the gripper pose B_i^-1), with the two noise
    variances estimated from the residuals (:func:`_refine_axyb`); ``method="paper"`` is the
    two-stage method alone.  ``robust`` rejects poses by consensus on the screw-congruence test of
    the relative motions (A_j^-1 A_i X = X B_j^-1 B_i), then by the whitened residuals of the fit.
    The diagnostics include the frame-convention test (A or B inverted).

    Stage 1 (standard part) minimizes ``sum_i |s_i a_i q_x - q_y b_i|^2`` subject to
    ``|q_x| = |q_y| = 1``.  It equals ``z^T M z`` with ``z = (q_x, q_y)`` and
    ``M = [[n I, -S], [-S^T, n I]]``, ``S = sum_i s_i L(a_i)^T R(b_i)``; the eigenvectors of M are
    ``(u, +-v)/sqrt(2)`` for the singular pairs of S (eigenvalues ``n -+ sigma_k``), so the smallest
    eigenvector of the 8 x 8 M, with each half normalized, is the exact minimizer under the two
    unit constraints.  Signs ``s_i`` start from a sign-free linear estimate of ``R_X, R_Y``
    (``R_Ai R_X = R_Y R_Bi``, Kronecker form, as Shah's method) and are re-chosen as the sign of
    ``<a_i q_x, q_y b_i>`` until stable.

    Stage 2 (dual part) fixes (q_x, q_y), writes ``q_xd = (1/2) t_x q_x`` and
    ``q_yd = (1/2) t_y q_y`` (the solutions of (6)) and minimizes over (t_x, t_y) in R^6 the sum of
    squared dual parts ``sum_i |s_i (a_i q_xd + a_id q_x) - (q_y b_id + q_yd b_i)|^2``
    (default ``stage2="dual"``), or with ``stage2="translation"`` the translation block
    ``sum_i ||R_Ai t_x + t_Ai - R_Y t_Bi - t_y||^2``.

    Raises
    ------
    DegenerateMotionError
        fewer than 3 poses (2 motions); all poses with one rotation (pure translations); or
        all relative rotation axes parallel: the stage-1 gap ``lambda_2 - lambda_1 = sigma_1 -
        sigma_2 <= degeneracy_tol * n``.
    """
    _check_method(method)
    if len(A_list) != len(B_list):
        raise ValueError(f"{len(A_list)} A poses but {len(B_list)} B poses")
    n = len(A_list)
    if n < 3:
        raise DegenerateMotionError(
            f"degenerate motions: AX = YB needs at least 3 poses (2 relative motions with non-parallel "
            f"rotation axes); got {n}")
    a, b = _as_dq(A_list, "A"), _as_dq(B_list, "B")
    Am, Bm = _as_matrices(a), _as_matrices(b)
    scale = _translation_scale(Am, Bm)
    P = np.array([(i, j) for i in range(n) for j in range(i + 1, n)])
    inv_a = np.array([invert(T) for T in Am])
    inv_b = np.array([invert(T) for T in Bm])
    Ma = np.einsum("nij,njk->nik", inv_a[P[:, 1]], Am[P[:, 0]])     # A_j^-1 A_i
    Mb = np.einsum("nij,njk->nik", inv_b[P[:, 1]], Bm[P[:, 0]])     # B_j^-1 B_i
    pre, warns = _motion_diagnostics(Mb, Ma, ("robot (B)", "camera (A)"), scale)
    # _motion_diagnostics takes the robot side first; the congruence is symmetric
    cong = pre["screw"]
    used = np.arange(n)
    robust_info = None
    if robust:
        bad = cong["z"] > CONGRUENCE_Z
        rejected, _ = _vote(P, bad, n)
        used = np.array(sorted(set(range(n)) - set(rejected)))
        robust_info = {"method": "consensus on the screw-congruence test of the relative motions (pairs beyond "
                                 f"z = {CONGRUENCE_Z:g}; a pose is rejected when more than half of its pairs fail), "
                                 "then once more on the whitened residuals of the fit (beyond 2.28 times their median: the "
                                 "0.9999 quantile of a chi distribution with 6 degrees of freedom)",
                       "rejected_by_congruence": sorted(int(k) for k in rejected)}
        if len(used) < 3:
            raise DegenerateMotionError(f"degenerate motions: robust rejection left {len(used)} of {n} poses")
    elif len(cong["flagged"]):
        warns.append(_congruence_warning(cong, lambda k: f"poses ({P[k, 0]}, {P[k, 1]})", P))

    def solve(idx):
        paper = _paper_axyb(a[idx], b[idx], Am[idx], Bm[idx], degeneracy_tol, stage2)
        X, Y, record, W = paper["X"], paper["Y"], None, None
        if method == "refined":
            _, _, rr, tr = _residuals(Am[idx], Bm[idx], X, Y)
            if _is_exact(rr, tr, scale):
                record = {"status": "skipped: the two-stage solution fits exactly", "rotation_change_deg": 0.0,
                          "translation_change": 0.0}
                Ks = _axyb_covariance_parts(Am[idx], Bm[idx], X, Y)
                W = _whitening(Ks, np.array([1e-24, 1e-24 * scale ** 2]))
            else:
                X, Y, record, W, _ = _refine_axyb(Am[idx], Bm[idx], X, Y)
        return paper, X, Y, record, W

    paper, X, Y, record, W = solve(used)
    if robust and method == "refined":
        er, et = _axyb_metric(Am[used], Bm[used], X, Y)
        e = np.linalg.norm(np.einsum("nij,nj->ni", W, np.concatenate([er, et], 1)), axis=1)
        out = _post_fit_outliers(e)
        if out.any() and len(used) - out.sum() >= 3:
            robust_info["rejected_by_residual"] = [int(k) for k in used[out]]
            used = used[~out]
            paper, X, Y, record, W = solve(used)
    if robust_info is not None:
        robust_info["rejected_poses"] = [int(k) for k in sorted(set(range(n)) - set(used.tolist()))]
        robust_info["kept_poses"] = int(len(used))
        if robust_info["rejected_poses"]:
            warns.append(f"robust: rejected poses {robust_info['rejected_poses']} of {n} (screw congruence / "
                         f"residuals); solved with {len(used)}")
    unc, refined_cond = None, None
    if method == "paper":
        x, y = paper["x"], paper["y"]
    else:
        x, y = homogeneous_to_dq(X), homogeneous_to_dq(Y)
        er, et, Jr, Jt = _axyb_metric(Am[used], Bm[used], X, Y, jac=True)
        J = np.einsum("nij,njk->nik", W, np.concatenate([Jr, Jt], 1))
        r = np.einsum("nij,nj->ni", W, np.concatenate([er, et], 1))
        refined_cond = _condition(np.sqrt(np.abs(np.linalg.eigvalsh(np.einsum("mki,mkj->ij", J, J)))))
        if uncertainty:
            clusters = [np.arange(len(used)) == k for k in range(len(used))]
            unc = _uncertainty(J, r, clusters, ["X", "Y"], "pose")
    rot, tra, rrms, trms = _residuals(Am, Bm, X, Y, used)
    frame = check_frame_convention([invert(T) for T in Bm], Am, model="axyb")
    if frame.get("warning"):
        warns.append(frame["warning"])
    warns += _conditioning_warnings("axyb", paper["gap"], len(used), paper["sv"], pre["motion"]["causes"],
                                    refined_cond)
    diagnostics = {"screw_congruence": _congruence_json(cong, P, per_pose=n),
                   "motion": pre["motion"], "units": pre["units"],
                   "conditioning": {"stage1_eigen_gap": paper["gap"],
                                    "stage1_eigen_gap_per_equation": paper["gap"] / len(used),
                                    "stage2_condition_number": _condition(paper["sv"]),
                                    "refined_condition_number": refined_cond},
                   "frame_convention": frame}
    return HandEyeResult("axyb", X, Y, x, y, rot, tra, rrms, trms, paper["eigenvalues"], paper["gap"], paper["sv"],
                         paper["iterations"], n, method=method, refinement=record, diagnostics=diagnostics,
                         warnings=tuple(w for w in warns if w), robust=robust_info, uncertainty=unc,
                         used=tuple(int(k) for k in used))


def _axxb_from_poses(base: HandEyeResult, H: np.ndarray, E: np.ndarray, P: np.ndarray, Am: np.ndarray,
                     Bm: np.ndarray, robust: bool, uncertainty: bool) -> HandEyeResult:
    """Refine an AX = XB result of the paper's method with the absolute poses: maximum likelihood of
    (X, W) in H_i X E_i = W (W = target -> base), i.e. H_i X = W E_i^-1, the AX = YB model with
    A_i = H_i measured and B_i = E_i^-1 the inverse of a measured pose (:func:`_refine_axyb`).
    Every pose enters once, so the residuals are independent (the motions of all pairs are not)."""
    from dataclasses import replace

    used = np.array(base.used, dtype=int)
    poses = sorted(set(P[used].ravel().tolist()))
    Einv = _invert_stack(E)
    X0 = base.X
    Ws = H[poses] @ X0 @ E[poses]
    U, _, Vt = np.linalg.svd(Ws[:, :3, :3].sum(0))
    W0 = homogeneous(U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt, Ws[:, :3, 3].mean(0))
    X, W, record, Wh, _ = _refine_axyb(H[poses], Einv[poses], X0, W0)
    robust_info = None if base.robust is None else dict(base.robust)
    warns = [w for w in base.warnings if not w.startswith("robust:")]
    if robust:
        er, et = _axyb_metric(H[poses], Einv[poses], X, W)
        out = _post_fit_outliers(np.linalg.norm(np.einsum("nij,nj->ni", Wh, np.concatenate([er, et], 1)), axis=1))
        if out.any() and len(poses) - out.sum() >= 3:
            drop = {poses[k] for k in np.flatnonzero(out)}
            poses = [k for k in poses if k not in drop]
            removed = [int(m) for m in used if P[m, 0] in drop or P[m, 1] in drop]
            used = np.array([m for m in used if P[m, 0] not in drop and P[m, 1] not in drop], dtype=int)
            robust_info["rejected_poses"] = sorted(set(robust_info["rejected_poses"]) | {int(k) for k in drop})
            robust_info["rejected_by_residual"] = removed
            robust_info["rejected_motions"] = [int(k) for k in sorted(set(range(base.n)) - set(used.tolist()))]
            robust_info["kept_motions"] = int(len(used))
            X, W, record, Wh, _ = _refine_axyb(H[poses], Einv[poses], X, W)
        if robust_info["rejected_motions"]:
            rp = robust_info["rejected_poses"]
            warns.append(f"robust: rejected {len(robust_info['rejected_motions'])} of {base.n} motions"
                         + (f", poses {rp}" if rp else "") + f" (screw congruence / residuals); solved with {len(used)}")
    record = {**record,
              "objective": "maximum likelihood over X and the target pose W of H_i X E_i = W (every pose once): "
                           "sum_i r_i^T C_i^-1 r_i, r_i = (rotation vector of (H_i X)^-1 W E_i^-1, t(H_i X) - "
                           "t(W E_i^-1)), C_i the covariance of r_i under isotropic noise on each measured pose "
                           "(gripper and camera), the two variances estimated from the residuals "
                           "(scipy.optimize.least_squares, Levenberg-Marquardt)",
              "start": "the paper's two-stage solution for X, and the mean of H_i X E_i for W",
              "poses": len(poses)}
    record["rotation_change_W_deg"] = record.pop("rotation_change_Y_deg")
    record["translation_change_W"] = record.pop("translation_change_Y")
    er, et, Jr, Jt = _axyb_metric(H[poses], Einv[poses], X, W, jac=True)
    J = np.einsum("nij,njk->nik", Wh, np.concatenate([Jr, Jt], 1))
    r = np.einsum("nij,nj->ni", Wh, np.concatenate([er, et], 1))
    refined_cond = _condition(np.sqrt(np.abs(np.linalg.eigvalsh(np.einsum("mki,mkj->ij", J, J)))))
    unc = _uncertainty(J, r, [np.arange(len(poses)) == k for k in range(len(poses))], ["X", "W"], "pose") \
        if uncertainty else None
    rot, tra, rrms, trms = _residuals(Am, Bm, X, X, used)
    if refined_cond is not None and refined_cond > CONDITION_WARN ** 2:
        warns += _conditioning_warnings("axxb", np.inf, 1, np.ones(1), base.diagnostics["motion"]["causes"],
                                        refined_cond)
    diagnostics = {**base.diagnostics,
                   "conditioning": {**base.diagnostics["conditioning"], "refined_condition_number": refined_cond}}
    return replace(base, X=X, x_dq=homogeneous_to_dq(X), rotation_residuals_deg=rot, translation_residuals=tra,
                   rotation_rms_deg=rrms, translation_rms=trms, method="refined", refinement=record,
                   diagnostics=diagnostics, warnings=tuple(warns), robust=robust_info, uncertainty=unc,
                   used=tuple(int(k) for k in used))


def calibrate_handeye(hand: Sequence[Any], eye: Sequence[Any], *, model: str = "axxb",
                      pairs: Iterable[tuple[int, int]] | None = None, method: str = DEFAULT_METHOD,
                      robust: bool = False, uncertainty: bool = True, frame_check: bool = True) -> HandEyeResult:
    """Hand-eye calibration from absolute poses, as OpenCV's ``calibrateHandEye`` takes them.

    ``hand[i]`` is gripper -> base, ``eye[i]`` target -> camera.  ``model="axxb"``: X = camera ->
    gripper from the motion pairs ``pairs`` (default all i < j, :func:`relative_motions`);
    ``model="axyb"``: A_i = eye[i], B_i = hand[i]^-1, X = base -> target, Y = gripper -> camera.
    Adds the frame-convention test (:func:`check_frame_convention`) to the diagnostics.

    For AX = XB the diagnostics, the robust rejection and the paper's solution come from the motion
    pairs (:func:`solve_handeye_axxb`); the default method then refines with the absolute poses, by
    maximum likelihood of X and the target pose W in H_i X E_i = W (:func:`_axxb_from_poses`):
    every pose enters once, which is more accurate than the motion pairs (they share poses) and
    makes the pose jackknife of the uncertainty exact in its assumptions.  The uncertainty then also
    holds ``W`` (target -> base).
    """
    if model not in ("axxb", "axyb"):
        raise ValueError(f"model must be 'axxb' or 'axyb'; got {model!r}")
    hand = [np.asarray(h, float) for h in hand]
    eye = [np.asarray(e, float) for e in eye]
    if len(hand) != len(eye):
        raise ValueError(f"{len(hand)} robot poses but {len(eye)} camera poses")
    if model == "axyb":
        return solve_handeye_axyb(eye, [invert(h) for h in hand], method=method, robust=robust,
                                  uncertainty=uncertainty)
    _check_method(method)
    n = len(hand)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)] if pairs is None else [tuple(p) for p in pairs]
    A, B = relative_motions(hand, eye, pairs)
    result = solve_handeye_axxb(A, B, method="paper", robust=robust, pairs=pairs, uncertainty=False)
    if method == "refined":
        if max(result.rotation_rms_deg, 0.0) < 1e-9 and \
                result.translation_rms < 1e-9 * _translation_scale(np.array(A), np.array(B)):
            result = solve_handeye_axxb(A, B, method="refined", robust=robust, pairs=pairs, uncertainty=uncertainty)
        else:
            result = _axxb_from_poses(result, np.array(hand), np.array(eye), _pairs_array(pairs, len(A)),
                                      _as_matrices(_as_dq(A, "A")), _as_matrices(_as_dq(B, "B")), robust,
                                      uncertainty)
    if not frame_check:
        return result
    from dataclasses import replace

    frame = check_frame_convention(hand, eye, model="axxb", pairs=pairs)
    diagnostics = {**result.diagnostics, "frame_convention": frame}
    warns = result.warnings + ((frame["warning"],) if frame.get("warning") else ())
    return replace(result, diagnostics=diagnostics, warnings=warns)


# --- the paper's formulation (28) as printed --------------------------------------------------------

def _dual_objective_axxb(a, b, s, q, qd):
    """Dual part of f(x^) = sum_i (1/2)|s_i a^_i x^ - x^ b^_i|^2 with the dual magnitude (5), (10).

    For r^ = r + r_d eps, |r^|^2 = |r|^2 + 2 <r, r_d> eps (also when r = 0, where |r^| = |r_d| eps
    and |r^|^2 = 0), so f = sum (1/2)|r_i|^2 + eps sum <r_i, r_id>.
    """
    r = s[:, None] * q_mul(a[:, :4], q) - q_mul(q, b[:, :4])
    rd = s[:, None] * (q_mul(a[:, :4], qd) + q_mul(a[:, 4:], q)) - (q_mul(q, b[:, 4:]) + q_mul(qd, b[:, :4]))
    return float(np.einsum("ni,ni->", r, rd)), float(0.5 * np.einsum("ni,ni->", r, r))


def _dual_objective_axyb(a, b, s, qx, qy, qxd, qyd):
    r = s[:, None] * q_mul(a[:, :4], qx) - q_mul(qy, b[:, :4])
    rd = s[:, None] * (q_mul(a[:, :4], qxd) + q_mul(a[:, 4:], qx)) - (q_mul(qy, b[:, 4:]) + q_mul(qyd, b[:, :4]))
    return float(np.einsum("ni,ni->", r, rd)), float(0.5 * np.einsum("ni,ni->", r, r))


def paper_formulation_determines_dual_part(A_list: Sequence[Any], B_list: Sequence[Any], *,
                                           model: str = "axxb", rank_tol: float = RANK_TOL,
                                           degeneracy_tol: float = DEGENERACY_TOL) -> dict:
    """Does problem (28) (or (29)) *as printed* determine the dual part (the translation) of x^?

    In dual-number arithmetic the 2-norm (10) of a dual quaternion r^ = r + r_d eps is the
    magnitude (5), and ``|r^|^2 = |r|^2 + 2 <r, r_d> eps``.  Hence the objective of (28) is

        f(x^) = sum_i (1/2)|r_i|^2  +  eps sum_i <r_i, r_id>,
        r_i = a_i x - x b_i,  r_id = a_i x_d + a_id x - x b_id - x_d b_i,

    and ``||x^||^2 = 1`` means ``|x| = 1`` and (6) ``<x, x_d> = 0``.  Theorem 4.1 minimizes the
    standard part first (EQQOPI (20), stage 1: x the smallest eigenvector of M, ``M x = lambda x``)
    and then the dual part ``f_d`` over the x_d allowed by (6) (EQQOPII (21)).  But ``f_d`` is
    *affine* in x_d with gradient ``sum_i C_i^T r_i = M x = lambda x``, which is orthogonal to
    every feasible x_d.  So at a stage-1 minimizer ``f_d`` is constant on the feasible set: every
    x_d satisfying (6) is a minimizer of (21), a 3-dimensional set (6 for (29)).  For noise-free
    data even ``r_i = 0`` and ``f_d = 0`` identically.  The printed problem determines the
    rotation and never the translation.

    This function checks that numerically on the given data (it does not raise on degenerate
    data): it evaluates ``f_d`` at the stage-1 minimizer along the feasible directions, finds its
    gradient there (``stage2_gradient_norm``, zero up to rounding), and reports the dimension of
    the minimizer set of (21), ``stage2_nullity`` (3 for axxb, 6 for axyb when the gradient
    vanishes; ``None`` if ``f_d`` were unbounded below).  As a control it reports the gradient of
    ``f_d`` along the infeasible direction x_d = x (nonzero for noisy data), which shows that (6)
    is what makes ``f_d`` flat.

    It also reports the conventional least-squares stage 2 used by :func:`solve_handeye_axxb` /
    :func:`solve_handeye_axyb` (``min sum_i |r_id|^2`` subject to (6)): the nullity of its 4n x 3
    (4n x 6) matrix, singular values ``<= rank_tol * sigma_max`` counted as zero.  That one is
    determined (nullity 0) for >= 2 motions with non-parallel axes, and has nullity >= 1 for a
    single motion pair or parallel axes (the translation along the common axis is free).

    Returns
    -------
    dict with ``stage2_nullity`` (int or None), ``determined`` (bool, for the printed problem),
    ``least_squares_stage2_nullity``, ``least_squares_determined`` and the numbers behind them.
    """
    if model not in ("axxb", "axyb"):
        raise ValueError(f"model must be 'axxb' or 'axyb'; got {model!r}")
    if len(A_list) != len(B_list) or len(A_list) == 0:
        raise ValueError(f"need equally many A and B (at least 1); got {len(A_list)} and {len(B_list)}")
    a, b = _as_dq(A_list, "A"), _as_dq(B_list, "B")
    n = len(a)
    E = np.zeros((3, 4))
    E[:, 1:] = np.eye(3)
    rng = np.random.default_rng(0)
    if model == "axxb":
        q, w, s, _ = _axxb_stage1(a, b)
        dim = 3
        feasible = [0.5 * q_mul(E[k], q) for k in range(3)]       # basis of {x_d : <x, x_d> = 0}

        def fd(delta):
            return _dual_objective_axxb(a, b, s, q, delta)[0]
        base = np.zeros(4)
        infeasible = q
        fd0, f_st = _dual_objective_axxb(a, b, s, q, base)
        J, _ = _axxb_stage2_system(a, b, s, q)
        scale = np.sqrt(np.einsum("ni,ni->", a[:, 4:], a[:, 4:]) + np.einsum("ni,ni->", b[:, 4:], b[:, 4:]) + n)
    else:
        if n >= 2:
            qx, qy = _kron_rotation_init(_as_matrices(a), _as_matrices(b))
        else:
            qx, qy = np.array([1.0, 0, 0, 0]), q_mul(a[0, :4], q_conj(b[0, :4]))
        qx, qy, w, s, _ = _axyb_stage1(a, b, qx, qy)
        dim = 6
        feasible = [np.concatenate([0.5 * q_mul(E[k], qx), np.zeros(4)]) for k in range(3)] + \
                   [np.concatenate([np.zeros(4), 0.5 * q_mul(E[k], qy)]) for k in range(3)]

        def fd(delta):
            return _dual_objective_axyb(a, b, s, qx, qy, delta[:4], delta[4:])[0]
        base = np.zeros(8)
        infeasible = np.concatenate([qx, qy])
        fd0, f_st = _dual_objective_axyb(a, b, s, qx, qy, base[:4], base[4:])
        J, _ = _axyb_stage2_system(a, b, s, qx, qy)
        scale = np.sqrt(np.einsum("ni,ni->", a[:, 4:], a[:, 4:]) + np.einsum("ni,ni->", b[:, 4:], b[:, 4:]) + n)
    # f_d is affine in x_d: its gradient along each feasible direction is one difference.
    grad = np.array([fd(base + d) - fd0 for d in feasible])
    # affinity check on random feasible combinations (second differences vanish)
    c1, c2 = rng.standard_normal(dim), rng.standard_normal(dim)
    d1 = sum(c * d for c, d in zip(c1, feasible))
    d2 = sum(c * d for c, d in zip(c2, feasible))
    second_difference = fd(base + d1 + d2) - fd(base + d1) - fd(base + d2) + fd0
    control = fd(base + infeasible) - fd0
    # Tolerance: the gradient could be as large as sum_i |r_i| |C_i d_k| <= sum_i |r_i| (|C_i| <= 2,
    # |d_k| = 1/2); we call it zero below 1e-8 of that scale plus the rounding of the differences.
    r_sum = float(np.sqrt(2 * max(f_st, 0.0)) * np.sqrt(n))    # >= sum_i |r_i| by Cauchy-Schwarz
    grad_tol = 1e-8 * r_sum + 1e-12 * (1.0 + abs(fd0))
    grad_norm = float(np.linalg.norm(grad))
    if grad_norm <= grad_tol:
        nullity, determined = dim, False
        minimizer_set = f"every feasible dual part: a {dim}-dimensional affine set"
    else:
        nullity, determined = None, False
        minimizer_set = "empty: the dual part of the objective is unbounded below on the feasible set"
    sv = np.linalg.svd(J, compute_uv=False)
    ls_rank = int(np.sum(sv > rank_tol * max(sv.max(), np.finfo(float).tiny))) if sv.size and sv.max() > 0 else 0
    ls_nullity = dim - ls_rank
    multiplicity = int(np.sum(w - w[0] <= degeneracy_tol * n))
    return {
        "model": model,
        "n": n,
        "stage1_eigenvalues": w.tolist(),
        "stage1_minimizer_multiplicity": multiplicity,
        "stage1_objective": f_st,
        "stage2_nullity": nullity,
        "determined": determined,
        "stage2_minimizer_set": minimizer_set,
        "stage2_gradient_norm": grad_norm,
        "stage2_gradient_tol": grad_tol,
        "stage2_second_difference": float(second_difference),
        "infeasible_direction_derivative": float(control),
        "stage1_eigenvalue_times_norm": float(w[0] * (1.0 if model == "axxb" else 2.0)),
        "least_squares_stage2_nullity": ls_nullity,
        "least_squares_determined": ls_nullity == 0 and multiplicity == 1,
        "least_squares_singular_values": sv.tolist(),
        "rank_tol": rank_tol,
        "data_scale": float(scale),
        "explanation": (
            "(28)/(29) as printed: with the dual-number norm (10), the dual part of the objective is "
            "sum <r_i, r_id>, affine in the dual part of x with gradient M x = lambda x, orthogonal to "
            "every x_d allowed by (6); so EQQOPII (21) is minimized by every feasible x_d and the "
            "translation is not determined. The least-squares stage 2 (min sum |r_id|^2 s.t. (6)) "
            "is determined iff its stacked matrix has full column rank."),
    }
