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
  (:data:`numeric.conventions.COMPONENTS`).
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

from dqverify.conventions import COMPONENTS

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
    "invert",
    "relative_motions",
    "solve_handeye_axxb",
    "solve_handeye_axyb",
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
    return np.asarray(q, dtype=float) * np.array([1.0, -1.0, -1.0, -1.0])


def q_left(p: np.ndarray) -> np.ndarray:
    """4 x 4 matrix L(p) with ``L(p) q = p q`` (broadcasts over leading axes)."""
    p0, p1, p2, p3 = np.moveaxis(np.asarray(p, dtype=float), -1, 0)
    return np.stack([
        np.stack([p0, -p1, -p2, -p3], -1),
        np.stack([p1, p0, -p3, p2], -1),
        np.stack([p2, p3, p0, -p1], -1),
        np.stack([p3, -p2, p1, p0], -1),
    ], -2)


def q_right(p: np.ndarray) -> np.ndarray:
    """4 x 4 matrix R(p) with ``R(p) q = q p`` (broadcasts over leading axes)."""
    p0, p1, p2, p3 = np.moveaxis(np.asarray(p, dtype=float), -1, 0)
    return np.stack([
        np.stack([p0, -p1, -p2, -p3], -1),
        np.stack([p1, p0, p3, -p2], -1),
        np.stack([p2, -p3, p0, p1], -1),
        np.stack([p3, p2, -p1, p0], -1),
    ], -2)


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
    A, B = [], []
    for i, j in pairs:
        A.append(invert(hand_poses[j]) @ hand_poses[i])
        B.append(eye_poses[j] @ invert(eye_poses[i]))
    return A, B


# --- inputs -----------------------------------------------------------------------------------------

def _as_dq(items: Sequence[Any], name: str) -> np.ndarray:
    """Stack 4 x 4 matrices or 8-vectors into an (n, 8) array of unit dual quaternions."""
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
    return np.array([dq_to_homogeneous(x) for x in dq])


# --- result -----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class HandEyeResult:
    """Solution of AX = XB or AX = YB with its residuals (float64, not certified).

    Attributes
    ----------
    model : ``"axxb"`` or ``"axyb"``.
    X, Y : 4 x 4 transforms (Y is None for AX = XB).
    x_dq, y_dq : the unit dual quaternions (8-vectors, component order COMPONENTS).
    rotation_residuals_deg : per motion (axxb) or pose (axyb), the angle of
        ``(A_i X)^{-1} (X B_i)`` (or ``(A_i X)^{-1} (Y B_i)``) in degrees.
    translation_residuals : per motion/pose, ``||trans(A_i X) - trans(X B_i)||`` in data units.
    rotation_rms_deg, translation_rms : root mean squares of those.
    eigenvalues : stage-1 eigenvalues, ascending.
    eigen_gap : ``lambda_2 - lambda_1`` of the stage-1 matrix (the degeneracy criterion).
    stage2_singular_values : singular values of the stage-2 least-squares matrix.
    sign_iterations : how many sign-alignment passes stage 1 needed.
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

    def to_json(self) -> dict:
        """A JSON-ready dict (lists of floats)."""
        return {
            "model": self.model,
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
                       "degeneracy_tol": DEGENERACY_TOL, "sign_iterations": self.sign_iterations},
            "stage2": {"singular_values": self.stage2_singular_values.tolist()},
            "n": self.n,
            "tier": "float64",
        }


def _residuals(A: np.ndarray, B: np.ndarray, X: np.ndarray, Y: np.ndarray):
    rot, tra = [], []
    for Ai, Bi in zip(A, B):
        left, right = Ai @ X, Y @ Bi
        rot.append(rotation_angle_deg(left[:3, :3].T @ right[:3, :3]))
        tra.append(float(np.linalg.norm(left[:3, 3] - right[:3, 3])))
    rot, tra = np.array(rot), np.array(tra)
    return rot, tra, float(np.sqrt(np.mean(rot ** 2))), float(np.sqrt(np.mean(tra ** 2)))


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


def _check_axxb(w: np.ndarray, n: int, tol: float) -> None:
    if w[-1] <= tol * n:
        raise DegenerateMotionError(
            f"degenerate motions: pure translations (no rotation in any of the {n} motion pairs; "
            f"largest stage-1 eigenvalue {w[-1]:.3g} <= {tol:g}*n), the rotation of X is undetermined")
    if w[1] - w[0] <= tol * n:
        raise DegenerateMotionError(
            f"degenerate motions: single rotation axis (all rotation axes parallel; stage-1 eigenvalue "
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


def solve_handeye_axxb(A_list: Sequence[Any], B_list: Sequence[Any], *,
               degeneracy_tol: float = DEGENERACY_TOL, stage2: str = "dual") -> HandEyeResult:
    """Solve A_i X = X B_i (paper sdqo (23), as (26) / (28)) in two stages (Theorem 4.1).

    Parameters
    ----------
    A_list, B_list : motion pairs, each a 4 x 4 rigid transform or a unit dual quaternion 8-vector
        (either sign).  For eye-in-hand poses build them with :func:`relative_motions`.

    Stage 1 (standard part, EQQOPI (20)) minimizes ``sum_i |s_i a_i q - q b_i|^2`` over unit
    quaternions q: the eigenvector of the smallest eigenvalue of the symmetric 4 x 4 matrix
    ``M = sum_i C_i^T C_i``, ``C_i = s_i L(a_i) - R(b_i)``.  The signs: a^_i and -a^_i are the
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
    and leaves stage 1 unchanged (translation-unit invariance).

    Raises
    ------
    DegenerateMotionError
        fewer than 2 motions; pure translations (largest stage-1 eigenvalue ``<= tol * n``);
        a single rotation axis (eigenvalue gap ``lambda_2 - lambda_1 <= tol * n``), with
        ``tol = degeneracy_tol`` (default :data:`DEGENERACY_TOL` = 1e-10).
    """
    if len(A_list) != len(B_list):
        raise ValueError(f"{len(A_list)} A motions but {len(B_list)} B motions")
    n = len(A_list)
    if n < 2:
        raise DegenerateMotionError(
            f"degenerate motions: AX = XB needs at least 2 motion pairs with non-parallel rotation axes; got {n}")
    a, b = _as_dq(A_list, "A"), _as_dq(B_list, "B")
    q, w, s, iterations = _axxb_stage1(a, b)
    _check_axxb(w, n, degeneracy_tol)
    Am, Bm = _as_matrices(a), _as_matrices(b)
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
    X = dq_to_homogeneous(x)
    rot, tra, rrms, trms = _residuals(Am, Bm, X, X)
    return HandEyeResult("axxb", X, None, x, None, rot, tra, rrms, trms, w, float(w[1] - w[0]), sv,
                         iterations, n)


# --- AX = YB ---------------------------------------------------------------------------------------

def _kron_rotation_init(Am: np.ndarray, Bm: np.ndarray):
    """Sign-free initial R_x, R_y from R_Ai R_X = R_Y R_Bi (linear in vec R_X, vec R_Y)."""
    I3 = np.eye(3)
    rows = [np.hstack([np.kron(I3, Ai[:3, :3]), -np.kron(Bi[:3, :3].T, I3)]) for Ai, Bi in zip(Am, Bm)]
    _, _, Vt = np.linalg.svd(np.vstack(rows))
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


def solve_handeye_axyb(A_list: Sequence[Any], B_list: Sequence[Any], *,
               degeneracy_tol: float = DEGENERACY_TOL, stage2: str = "dual") -> HandEyeResult:
    """Solve A_i X = Y B_i (paper sdqo (25), as (27) / (29); Zhuang-Roth-Sudhakar, Li-Wang-Wu).

    ``A_i`` and ``B_i`` are absolute poses (robot-world/hand-eye: ``A_i`` world -> camera,
    ``B_i`` base -> gripper, X base -> world, Y gripper -> camera, as OpenCV's
    ``calibrateRobotWorldHandEye``), each a 4 x 4 transform or a unit dual quaternion 8-vector.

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
    if len(A_list) != len(B_list):
        raise ValueError(f"{len(A_list)} A poses but {len(B_list)} B poses")
    n = len(A_list)
    if n < 3:
        raise DegenerateMotionError(
            f"degenerate motions: AX = YB needs at least 3 poses (2 relative motions with non-parallel "
            f"rotation axes); got {n}")
    a, b = _as_dq(A_list, "A"), _as_dq(B_list, "B")
    Am, Bm = _as_matrices(a), _as_matrices(b)
    qx0, qy0 = _kron_rotation_init(Am, Bm)
    qx, qy, w, s, iterations = _axyb_stage1(a, b, qx0, qy0)
    gap = float(w[1] - w[0])
    if gap <= degeneracy_tol * n:
        rel = [rotation_angle_deg(Am[0][:3, :3].T @ Ai[:3, :3]) for Ai in Am]
        if max(rel) <= np.degrees(2 * np.sqrt(degeneracy_tol)):
            raise DegenerateMotionError(
                f"degenerate motions: pure translations (all {n} poses have one rotation; stage-1 eigenvalue "
                f"gap {gap:.3g} <= {degeneracy_tol:g}*n), the rotations of X and Y are undetermined")
        raise DegenerateMotionError(
            f"degenerate motions: single rotation axis (all relative rotation axes parallel; stage-1 "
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
    X, Y = dq_to_homogeneous(x), dq_to_homogeneous(y)
    rot, tra, rrms, trms = _residuals(Am, Bm, X, Y)
    return HandEyeResult("axyb", X, Y, x, y, rot, tra, rrms, trms, w, gap, sv, iterations, n)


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
