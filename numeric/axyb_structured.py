"""A structured solver of AX - YB = C (paper axyb, Theorem 3.5 / Algorithm 4.1) that never forms [U V].

Algorithm 4.1 takes the pseudoinverse of the dense 8mp x 8n(p+m) matrix [U V]: O(n^6) time,
O(n^4) memory.  This module reaches the same minimal F^R-norm (least-squares) solution with
quaternion matrix products only, O(n^3) work per step.

1. **Orthogonal change of coordinates.**  Quaternion SVDs of the standard parts,
   ``A_st = U_A S_A V_A^H`` and ``B_st = U_B S_B V_B^H``, give
   ``A~ = U_A^H A V_A``, ``B~ = U_B^H B V_B``, ``C~ = U_A^H C V_B`` and
   ``X = V_A X~ V_B^H``, ``Y = U_A Y~ U_B^H``.  Unitary factors keep the F^R-norm, so the
   minimal-norm solution of the new problem maps to the minimal-norm solution of the old one.
   (The SVD is computed in float64; other tiers re-orthonormalize the factors in their own
   precision, so the change of coordinates stays exact to working precision.)
2. **Block structure.**  In the new coordinates the real system is
   ``[[D, 0], [K, D]] (z_st; z_I) = (c_st; c_I)`` with ``D(X, Y) = A~_st X - Y B~_st``
   (nearly diagonal: entry (i, j) is ``a_i X_ij - Y_ij b_j``) and ``K(X, Y) = A~_I X - Y B~_I``.
   Its condition number is roughly the *square* of that of ``D`` (dual coupling), which is
   what makes plain Krylov methods slow.
3. **Exact left preconditioning.**  When ``D`` is onto (every ``a_i^2 + b_j^2 > 0``), the whole
   system is onto, hence consistent, and any invertible ``E`` leaves its solution set
   unchanged.  With ``S = diag(a_i^2 + b_j^2)^(-1/2)`` and ``D_d^+`` the pseudoinverse of the
   diagonal, ``E = [[S, 0], [-S K D_d^+, S_d]]`` turns the system into
   ``[[S D, 0], [S_d K P_N, S_d D]]`` (``P_N = I - D_d^+ D``, the kernel of D).  Its Gram matrix is
   ``diag(I, S_d (Lambda + K P_N K^*) S_d)``: the Schur complement ``Lambda + K P_N K^*`` of
   ``M M^*``, whose spectrum after ``Lambda^(-1/2)`` lies in ``[1, 1 + ||Lambda^(-1/2) K P_N||^2]``;
   ``S_d`` scales its rows to about unit norm (:func:`_row_weights`).  LSQR from zero on
   ``E M z = E c`` therefore converges to the minimal-norm solution ``M^+ c``.
4. **Inactive cells** (``a_i^2 + b_j^2`` at the cut: rank-deficient standard parts, or m > n < p):
   their standard rows of M are zero, and E drops them (weight 0; a zero row does not change
   the least-squares solutions).  They form a grid ``I0 x J0``, and on it the Schur complement
   is exactly ``R -> A' A'^H R + R B'^H B'`` (:func:`_inactive_block`): E applies its inverse
   square root in the SVD bases of ``A'``, ``B'``.  If the rows kept form a consistent system
   (``K P_N`` reaches the dual rows of the inactive cells), LSQR on ``E M`` still gives
   ``M^+ c`` (A_st, B_st of rank n/2: about 15 iterations at every n); the true normal
   residual ``||M^T r|| / (||M|| ||r||)`` of the original system decides.  When it is not
   small, or cannot be (``K P_N`` zero on the whole grid, as for m = p = 2n: that phase is
   skipped), two more phases: the least-squares
   residual ``r*`` (shared by every least-squares solution) from LSQR on ``M R``, ``R`` the
   invertible right factor of :func:`_right_preconditioned_operator`; then the minimal-norm
   solution of the consistent ``M z = c - r*`` with E again.  Last resort, when the true
   residuals still miss the tolerance: unpreconditioned LSQR on the residual, whose corrections
   start from 0 and stay in the row space, so the limit is ``M^+ c`` whatever came before.
   (mp without an exactly diagonal D: unpreconditioned LSQR throughout.)  ``maxiter`` bounds
   each phase.

The Hermitian problem (Algorithm 4.3, corrected (11): minimal F^R-norm Hermitian least-squares
solution).  float64 with an invertible B_st and full-column-rank standard map: right-preconditioned
LSQR with :class:`HermitianEigen`, an exact least-squares solver built from the eigenbasis of
``G = B_st^H A_st`` (the consistent part, diagonal there), the 2n-dimensional cokernel in closed
form, and Woodbury for the dual coupling; M then has full column rank, so the least-squares
solution is unique and the right factor cannot change it.  Otherwise (rank-deficient standard
parts, mp) unpreconditioned LSQR in the SVD coordinates (:class:`HermitianStructured`), whose
iterates stay Hermitian and whose limit is ``(M P)^+ c``; it needs many iterations at large n and
says so (``converged``) rather than returning a silent answer.

Every solve reports, in ``details``: ``converged`` (the true residuals of the original system
pass LSQR's tests S1 or S2 at ``100 tol``), ``iterations`` (all phases), ``relative_residual``
``||r|| / ||c||``, ``normal_residual`` (``None`` when S1 decided: the normal residual of a
rounding-level residual means nothing), ``stop_reason`` and ``phases``.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np

from .axyb import AXYBSolution, _check_sizes, exact_certificate, coefficient_matrix, rhs_vector, residual_fr
from .krylov import lsqr
from dqverify.conventions import CONJUGATION_SIGNS_Q, QUATERNION_TABLE
from .matrices import DQMatrix, QMatrix
from .matrices import _quaternion_matmul as _qmul
from .qsvd import quaternion_svd
from .tiers import FLOAT64, Tier

__all__ = ["solve_axyb_structured", "StructuredProblem", "dual_adjoint_apply"]

_CONJ = np.array(CONJUGATION_SIGNS_Q).reshape(4, 1, 1)


def _qH(tier: Tier, q: np.ndarray) -> np.ndarray:
    """Conjugate transpose of a (4, m, n) quaternion component array."""
    with tier.context():
        return np.transpose(q, (0, 2, 1)) * _CONJ


class _Multiplier:
    """``X -> Q X`` and ``Y -> Y Q`` for a fixed quaternion matrix Q.

    A native tier (float64) builds, once, the real matrices of left and right multiplication
    from QUATERNION_TABLE (``e_a e_b = sign e_c``) so each product is a single BLAS call on the
    stacked components; other tiers use the table-driven product of :mod:`numeric.matrices`.
    """

    def __init__(self, tier: Tier, q: np.ndarray):
        self.tier, self.q = tier, q
        self.fast = tier.native
        if self.fast:
            _, m, n = q.shape
            self.left_block = np.zeros((4 * m, 4 * n))       # (QX)_c = sum sign Q_a X_b
            self.right_block = np.zeros((4 * m, 4 * n))      # (YQ)_c = sum sign Y_a Q_b
            for a in range(4):
                for b in range(4):
                    sign, c = QUATERNION_TABLE[a][b]
                    self.left_block[c * m:(c + 1) * m, b * n:(b + 1) * n] += sign * q[a]
                    self.right_block[a * m:(a + 1) * m, c * n:(c + 1) * n] += sign * q[b]

    def left(self, X: np.ndarray) -> np.ndarray:
        if not self.fast:
            return _qmul(self.tier, self.q, X)
        m = self.q.shape[1]
        return (self.left_block @ X.reshape(-1, X.shape[2])).reshape(4, m, X.shape[2])

    def right(self, Y: np.ndarray) -> np.ndarray:
        if not self.fast:
            return _qmul(self.tier, Y, self.q)
        rows, n = Y.shape[1], self.q.shape[2]
        stacked = np.transpose(Y, (1, 0, 2)).reshape(rows, -1)
        return np.transpose((stacked @ self.right_block).reshape(rows, 4, n), (1, 0, 2))


def dual_adjoint_apply(tier: Tier, A: np.ndarray, B: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The adjoint of ``(X, Y) -> AX - YB`` for the real inner product of all eight components:
    ``X = (A_st^H R_st + A_I^H R_I) + (A_st^H R_I) eps``, ``Y = -[(R_st B_st^H + R_I B_I^H) + (R_I B_st^H) eps]``.
    (Not a dual quaternion product: the dual part of R feeds the standard part of X.)"""
    a0h, a1h, b0h, b1h = _qH(tier, A[:4]), _qH(tier, A[4:]), _qH(tier, B[:4]), _qH(tier, B[4:])
    with tier.context():
        x0 = _qmul(tier, a0h, R[:4]) + _qmul(tier, a1h, R[4:])
        x1 = _qmul(tier, a0h, R[4:])
        y0 = -(_qmul(tier, R[:4], b0h) + _qmul(tier, R[4:], b1h))
        y1 = -_qmul(tier, R[4:], b0h)
    return np.concatenate([x0, x1]), np.concatenate([y0, y1])


def _sandwich(tier: Tier, left: np.ndarray, M: np.ndarray, right: np.ndarray) -> np.ndarray:
    """``left M right`` for an (8, ., .) dual quaternion array and quaternion ``left``, ``right``
    (both parts alike: the factors have no dual part)."""
    return np.concatenate([_qmul(tier, _qmul(tier, left, M[k:k + 4]), right) for k in (0, 4)])


def _orthonormalize(tier: Tier, U: np.ndarray, steps: int = 8) -> np.ndarray:
    """Newton-Schulz polar iteration ``U <- U (3I - U^H U) / 2`` in the tier's precision
    (quadratic convergence from a float64-unitary start)."""
    n = U.shape[2]
    eye = tier.zeros((4, n, n))
    eye[0] = tier.identity(n)
    limit = 64 * n * float(tier.eps)
    with tier.context():
        for _ in range(steps):
            defect = _qmul(tier, _qH(tier, U), U) - eye
            if tier.max_abs(defect) <= limit:
                break
            U = _qmul(tier, U, eye * tier.scalar(1.5) - (defect + eye) * tier.scalar(0.5))
    return U


def _unitary_factors(tier: Tier, Q: QMatrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    U, s, V = quaternion_svd(Q)
    U_t, V_t = np.array(U.data), np.array(V.data)
    if not tier.native:                   # the float64 factors, made unitary in the tier's precision
        U_t, V_t = _orthonormalize(tier, tier.asarray(U_t)), _orthonormalize(tier, tier.asarray(V_t))
    return U_t, np.asarray(s, dtype=np.float64), V_t


@dataclass(frozen=True, eq=False)
class StructuredProblem:
    """AX - YB = C in the SVD coordinates of the standard parts (step 1 of the module notes)."""

    tier: Tier
    A: np.ndarray          # A~ = U_A^H A V_A, (8, m, n)
    B: np.ndarray          # B~ = U_B^H B V_B, (8, n, p)
    C: np.ndarray          # C~ = U_A^H C V_B, (8, m, p)
    UA: np.ndarray
    VA: np.ndarray
    UB: np.ndarray
    VB: np.ndarray
    alpha: np.ndarray      # a_i padded to m (zeros where A has no i-th singular value)
    beta: np.ndarray       # b_j padded to p
    diagonal: bool         # apply D as the diagonal (off-diagonal part below working precision)
    offdiagonal: float     # largest off-diagonal entry of A~_st, B~_st (the error of the diagonal D)

    @classmethod
    def build(cls, A: DQMatrix, B: DQMatrix, C: DQMatrix) -> "StructuredProblem":
        tier = A.tier
        (m, n), (_, p) = A.shape, B.shape
        UA, a, VA = _unitary_factors(tier, A.standard)
        UB, b, VB = _unitary_factors(tier, B.standard)
        UAh, UBh = _qH(tier, UA), _qH(tier, UB)
        At, Bt, Ct = (_sandwich(tier, UAh, A.data, VA), _sandwich(tier, UBh, B.data, VB),
                      _sandwich(tier, UAh, C.data, VB))
        alpha, beta = np.zeros(m), np.zeros(p)
        alpha[:min(m, n)] = a
        beta[:min(n, p)] = b
        off = max(_off_diagonal(tier, At[:4], a), _off_diagonal(tier, Bt[:4], b))
        scale = max(float(a[0]) if a.size else 0.0, float(b[0]) if b.size else 0.0, 1.0)
        diagonal = off <= 64 * max(m, n, p) * float(tier.eps) * scale
        return cls(tier, At, Bt, Ct, UA, VA, UB, VB, alpha, beta, diagonal, off)

    @property
    def shapes(self) -> tuple[int, int, int]:
        return self.A.shape[1], self.A.shape[2], self.B.shape[2]

    # --- pieces of the operator -----------------------------------------------------------
    def _as_tier(self, values: np.ndarray) -> np.ndarray:
        return values if self.tier.native else self.tier.asarray(values)

    def lam(self) -> np.ndarray:
        """``a_i^2 + b_j^2`` (m x p, float64: used by the preconditioner only)."""
        return self.alpha[:, None] ** 2 + self.beta[None, :] ** 2

    @cached_property
    def _diagonal_factors(self) -> tuple[np.ndarray, np.ndarray]:
        """``a_i`` and ``b_j`` shaped to scale (4, rows, cols) arrays, in the tier."""
        m, n, p = self.shapes
        return (self._as_tier(self.alpha[:min(m, n)])[None, :, None],
                self._as_tier(self.beta[:min(n, p)])[None, None, :])

    def _pinv_factors(self, cut: float) -> tuple[np.ndarray, np.ndarray]:
        """``a_i / (a_i^2 + b_j^2)`` and ``b_j / (a_i^2 + b_j^2)`` (0 where that is <= cut^2)."""
        cached = self.__dict__.setdefault("_pinv_cache", {})
        if cut not in cached:
            m, n, p = self.shapes
            lam = self.lam()
            inv = np.where(lam > cut * cut, 1.0 / np.where(lam > 0, lam, 1.0), 0.0)
            k, l = min(m, n), min(n, p)
            cached[cut] = (self._as_tier(self.alpha[:k, None] * inv[:k, :])[None],
                           self._as_tier(self.beta[None, :l] * inv[:, :l])[None])
        return cached[cut]

    def _combine(self, X: np.ndarray, x_factor: np.ndarray, Y: np.ndarray, y_factor: np.ndarray) -> np.ndarray:
        """``x_factor * X - Y * y_factor`` on the m x p grid (X has n rows, Y has n columns)."""
        m, n, p = self.shapes
        k, l = min(m, n), min(n, p)
        tier = self.tier
        with tier.context():
            if m == n == p:
                return X * x_factor - Y * y_factor
            out = tier.zeros((4, m, p))
            out[:, :k, :] = X[:, :k, :] * x_factor
            out[:, :, :l] = out[:, :, :l] - Y[:, :, :l] * y_factor
        return out

    def _split_scaled(self, R: np.ndarray, x_factor: np.ndarray, y_factor: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(x_factor * R, -R * y_factor)`` placed into X (n x p) and Y (m x n)."""
        m, n, p = self.shapes
        k, l = min(m, n), min(n, p)
        tier = self.tier
        with tier.context():
            if m == n == p:
                return R * x_factor, -(R * y_factor)
            X, Y = tier.zeros((4, n, p)), tier.zeros((4, m, n))
            X[:, :k, :] = R[:, :k, :] * x_factor
            Y[:, :, :l] = -R[:, :, :l] * y_factor
        return X, Y

    def D(self, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """Standard-part map ``A~_st X - Y B~_st`` on (4, ., .) arrays."""
        tier = self.tier
        if not self.diagonal:
            with tier.context():
                return _qmul(tier, self.A[:4], X) - _qmul(tier, Y, self.B[:4])
        x_factor, y_factor = self._diagonal_factors
        return self._combine(X, x_factor, Y, y_factor)

    def D_adjoint(self, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tier = self.tier
        if not self.diagonal:
            with tier.context():
                return _qmul(tier, _qH(tier, self.A[:4]), R), -_qmul(tier, R, _qH(tier, self.B[:4]))
        return self._split_scaled(R, *self._diagonal_factors)

    def D_diagonal_pinv(self, R: np.ndarray, cut: float) -> tuple[np.ndarray, np.ndarray]:
        """Pseudoinverse of the *diagonal* of D (entries with ``a_i^2 + b_j^2 <= cut^2`` dropped)."""
        return self._split_scaled(R, *self._pinv_factors(cut))

    def D_diagonal_pinv_adjoint(self, X: np.ndarray, Y: np.ndarray, cut: float) -> np.ndarray:
        x_factor, y_factor = self._pinv_factors(cut)
        return self._combine(X, x_factor, Y, y_factor)

    @cached_property
    def _dual_multipliers(self) -> tuple[_Multiplier, _Multiplier, _Multiplier, _Multiplier]:
        tier = self.tier
        return (_Multiplier(tier, self.A[4:]), _Multiplier(tier, self.B[4:]),
                _Multiplier(tier, _qH(tier, self.A[4:])), _Multiplier(tier, _qH(tier, self.B[4:])))

    def K(self, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        a1, b1, _, _ = self._dual_multipliers
        with self.tier.context():
            return a1.left(X) - b1.right(Y)

    def K_adjoint(self, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        _, _, a1h, b1h = self._dual_multipliers
        with self.tier.context():
            return a1h.left(R), -b1h.right(R)

    # --- the full map and its adjoint on flat vectors ---------------------------------------
    def split(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        m, n, p = self.shapes
        return z[:8 * n * p].reshape(8, n, p), z[8 * n * p:].reshape(8, m, n)

    @staticmethod
    def join(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        return np.concatenate([X.ravel(), Y.ravel()])

    def apply(self, z: np.ndarray) -> np.ndarray:
        X, Y = self.split(z)
        with self.tier.context():
            st = self.D(X[:4], Y[:4])
            du = self.D(X[4:], Y[4:]) + self.K(X[:4], Y[:4])
        return np.concatenate([st.ravel(), du.ravel()])

    def apply_adjoint(self, r: np.ndarray) -> np.ndarray:
        m, n, p = self.shapes
        R0, R1 = r[:4 * m * p].reshape(4, m, p), r[4 * m * p:].reshape(4, m, p)
        with self.tier.context():
            dx0, dy0 = self.D_adjoint(R0)
            kx, ky = self.K_adjoint(R1)
            dx1, dy1 = self.D_adjoint(R1)
            X = np.concatenate([dx0 + kx, dx1])
            Y = np.concatenate([dy0 + ky, dy1])
        return self.join(X, Y)


def _off_diagonal(tier: Tier, Q: np.ndarray, s: np.ndarray) -> float:
    """Largest entry of ``Q - diag(s)`` over all four components."""
    residual = np.array(Q, copy=True)
    with tier.context():
        for i, value in enumerate(s):
            residual[0, i, i] = residual[0, i, i] - tier.scalar(float(value))
    return float(tier.max_abs(residual))


def _dual_row_norms(P: StructuredProblem, active: np.ndarray) -> np.ndarray:
    """``d``, an estimate of the squared row norms of ``K P_N`` (``P_N`` the projector onto the
    kernel of the standard block D), one per output cell (i, j).

    Kernel directions of D are ``(b_j, a_i) / sqrt(lambda_ij)`` per active cell; every unknown of
    an inactive cell (``lambda_ij`` at or below the cut) and every unknown that D never reaches is
    all kernel.  So ``d_ij ~ sum_i' |A_I,ii'|^2 share_X(i', j) + sum_j' |B_I,j'j|^2 share_Y(i, j')``
    (|q x| = |q| |x| spreads evenly over the four output components; the one cross term at
    (i, j) is left out).
    """
    m, n, p = P.shapes
    k, l = min(m, n), min(n, p)
    alpha2, beta2 = P.alpha ** 2, P.beta ** 2
    a1 = np.sum(np.asarray(P.A[4:], dtype=np.float64) ** 2, axis=0)      # |A_I,ii'|^2, m x n
    b1 = np.sum(np.asarray(P.B[4:], dtype=np.float64) ** 2, axis=0)      # |B_I,j'j|^2, n x p
    lam = P.lam()
    safe = np.where(active, lam, 1.0)
    share_x = np.ones((n, p))                              # X_ij lives in cell (i, j) for i < k
    share_x[:k, :] = np.where(active[:k, :], beta2[None, :] / safe[:k, :], 1.0)
    share_y = np.ones((m, n))                              # Y_ij lives in cell (i, j) for j < l
    share_y[:, :l] = np.where(active[:, :l], alpha2[:, None] / safe[:, :l], 1.0)
    return a1 @ share_x + share_y @ b1


def _row_weights(P: StructuredProblem, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Weights of the standard and dual rows of the left preconditioner (module notes, step 3).

    Standard rows: ``lambda^(-1/2)`` on active cells, 0 on inactive ones, whose rows of M are zero
    (dropping a zero row leaves the least-squares solutions alone).  Dual rows: ``S / sqrt(1 + S^2 d)``
    on active cells (the rows ``[S K P_N, S D]`` scaled back to about unit norm) and ``d^(-1/2)`` on
    inactive ones (their rows are ``K P_N`` alone); ``d`` from :func:`_dual_row_norms`.
    """
    lam = P.lam()
    d = _dual_row_norms(P, active)
    scaling = np.where(active, 1.0 / np.sqrt(np.where(active, lam, 1.0)), 0.0)
    dual = np.where(active, scaling / np.sqrt(1.0 + scaling ** 2 * d),
                    1.0 / np.sqrt(np.where(d > 0, d, 1.0)))
    return scaling, dual


def _inactive_grid(P: StructuredProblem, cut: float, active: np.ndarray):
    """``(I0, J0, A', B')`` of :func:`_inactive_block` (float64 copies), or None when there are no
    inactive cells or they do not form a grid."""
    if active.all():
        return None
    m, n, p = P.shapes
    k, l = min(m, n), min(n, p)
    row0, col0 = P.alpha <= cut, P.beta <= cut
    if not np.array_equal(~active, row0[:, None] & col0[None, :]):
        return None
    I0, J0 = np.flatnonzero(row0), np.flatnonzero(col0)
    rows_x = np.array([i for i in range(n) if i >= k or P.alpha[i] <= cut], dtype=int)
    cols_y = np.array([j for j in range(n) if j >= l or P.beta[j] <= cut], dtype=int)
    A1 = np.asarray(P.A[4:], dtype=np.float64)[:, I0][:, :, rows_x]
    B1 = np.asarray(P.B[4:], dtype=np.float64)[:, cols_y][:, :, J0]
    return I0, J0, A1, B1


def _inactive_block(P: StructuredProblem, cut: float, active: np.ndarray) -> Callable | None:
    """``S_cc^(-1/2)``, the exact inverse square root of the Schur complement on the inactive cells.

    The inactive cells form a grid ``I0 x J0`` (``alpha_i``, ``beta_j`` both at the cut).  The
    kernel unknowns that reach them are ``X[I0', J0]`` and ``Y[I0, J0']`` (``I0'`` the rows of X that
    D never reaches, ``J0'`` the columns of Y), all of them wholly in the kernel, so on those cells
    ``K P_N K^* R = A' A'^H R + R B'^H B'`` with ``A' = A~_I[I0, I0']`` and ``B' = B~_I[J0', J0]``:
    diagonal in the quaternion SVD bases of A' and B'.  ``None`` when there is nothing to do
    (no inactive cells, a non-native tier, or ``K P_N`` zero there: that is the inconsistent case).
    """
    grid = _inactive_grid(P, cut, active)
    if grid is None or not P.tier.native:
        return None
    I0, J0, A1, B1 = grid
    if not (A1.any() or B1.any()):
        return None

    def gram_basis(Q: np.ndarray, left: bool, size: int) -> tuple[np.ndarray, np.ndarray]:
        """Unitary U and squared singular values (padded to ``size``) with Q Q^H = U diag(s^2) U^H
        (``left``) or Q^H Q = V diag(s^2) V^H."""
        s2 = np.zeros(size)
        if Q.shape[1] == 0 or Q.shape[2] == 0:
            eye = np.zeros((4, size, size))
            eye[0] = np.eye(size)
            return eye, s2
        U, sv, V = quaternion_svd(QMatrix(Q, FLOAT64))
        s2[:sv.size] = sv ** 2
        return (np.array(U.data) if left else np.array(V.data)), s2

    U1, s1 = gram_basis(A1, True, I0.size)
    V2, s2 = gram_basis(B1, False, J0.size)
    total = s1[:, None] + s2[None, :]
    top = float(total.max(initial=0.0))
    if top == 0.0:
        return None
    weight = np.where(total > (cut * cut), 1.0 / np.sqrt(np.where(total > cut * cut, total, 1.0)), 1.0)[None]
    U1h, V2h = _qH(FLOAT64, U1), _qH(FLOAT64, V2)
    grid = np.ix_(I0, J0)

    def apply_block(R: np.ndarray) -> np.ndarray:       # R (4, m, p): its I0 x J0 block is replaced
        out = np.array(R, copy=True)
        block = R[:, grid[0], grid[1]]
        hat = _qmul(FLOAT64, _qmul(FLOAT64, U1h, block), V2) * weight
        out[:, grid[0], grid[1]] = _qmul(FLOAT64, _qmul(FLOAT64, U1, hat), V2h)
        return out

    return apply_block


def _preconditioned_operator(P: StructuredProblem, cut: float, active: np.ndarray) -> tuple[Callable, Callable, Callable, bool]:
    """``E M`` and its adjoint, ``c -> E c`` (step 3 of the module notes), and whether the dual
    rows of the inactive cells got :func:`_inactive_block` (a symmetric map) instead of weights."""
    tier = P.tier
    m, n, p = P.shapes
    scaling, dual = _row_weights(P, active)
    S = P._as_tier(scaling)[None]
    S_dual = P._as_tier(dual)[None]
    block = _inactive_block(P, cut, active)
    weigh = (lambda R: R * S_dual) if block is None else (lambda R: block(R) * active_dual + R * S_dual)
    if block is not None:
        active_dual = 1.0 - P._as_tier(np.where(active, 1.0, 0.0))[None]
        S_dual = S_dual * P._as_tier(np.where(active, 1.0, 0.0))[None]

    def project_kernel(X0, Y0, DX0):      # (I - D_d^+ D) on the standard part, given D(X0, Y0)
        px, py = P.D_diagonal_pinv(DX0, cut)
        return X0 - px, Y0 - py

    def project_kernel_adjoint(X0, Y0):  # (I - D^T D_d^{+T})
        dx, dy = P.D_adjoint(P.D_diagonal_pinv_adjoint(X0, Y0, cut))
        return X0 - dx, Y0 - dy

    def apply(z):
        X, Y = P.split(z)
        with tier.context():
            d0 = P.D(X[:4], Y[:4])
            top = d0 * S
            kx, ky = project_kernel(X[:4], Y[:4], d0)
            bottom = weigh(P.K(kx, ky) + P.D(X[4:], Y[4:]))
        return np.concatenate([top.ravel(), bottom.ravel()])

    def apply_adjoint(r):
        with tier.context():
            T0 = r[:4 * m * p].reshape(4, m, p) * S
            T1 = weigh(r[4 * m * p:].reshape(4, m, p))
            dx0, dy0 = P.D_adjoint(T0)
            kx, ky = project_kernel_adjoint(*P.K_adjoint(T1))
            dx1, dy1 = P.D_adjoint(T1)
            X = np.concatenate([dx0 + kx, dx1])
            Y = np.concatenate([dy0 + ky, dy1])
        return P.join(X, Y)

    def precondition(c):
        C0, C1 = c[:4 * m * p].reshape(4, m, p), c[4 * m * p:].reshape(4, m, p)
        with tier.context():
            top = C0 * S
            bottom = weigh(C1 - P.K(*P.D_diagonal_pinv(C0, cut)))
        return np.concatenate([top.ravel(), bottom.ravel()])

    return apply, apply_adjoint, precondition, block is not None


def _right_preconditioned_operator(P: StructuredProblem, active: np.ndarray) -> tuple[Callable, Callable, Callable]:
    """``M R`` and its adjoint, and ``w -> R w``, for the least-squares *residual* of a system
    that is not consistent (module notes, step 4; a diagonal D).

    ``R = [[T, 0], [-D^+ K T, T]]`` with ``T = P_N + D^* Lambda^(-3/2) D`` (unit scaling of the
    kernel of D, ``lambda^(-1/2)`` on its row space; zero on inactive cells) turns M into
    ``[[Lambda^(-1/2) D, 0], [Pi_c K T, Lambda^(-1/2) D]]``, ``Pi_c`` the inactive cells: the
    active rows become orthonormal and only ``K`` on the inactive rows is left.  R is invertible,
    so ``M R`` has the range of M and the same least-squares residual ``r* = c - P_range(M) c``;
    which solution R w is does not matter (its minimal norm is restored afterwards).
    """
    tier = P.tier
    m, n, p = P.shapes
    lam = P.lam()
    safe = np.where(active, lam, 1.0)
    f = P._as_tier(np.where(active, 1.0 / safe - safe ** -1.5, 0.0))[None]
    pinv = P._as_tier(np.where(active, 1.0 / safe, 0.0))[None]

    def T(X, Y):
        dx, dy = P.D_adjoint(P.D(X, Y) * f)
        return X - dx, Y - dy

    def lift(w):
        X, Y = P.split(w)
        with tier.context():
            x0, y0 = T(X[:4], Y[:4])
            x1, y1 = T(X[4:], Y[4:])
            cx, cy = P.D_adjoint(P.K(x0, y0) * pinv)
            return P.join(np.concatenate([x0, x1 - cx]), np.concatenate([y0, y1 - cy]))

    def apply(w):
        return P.apply(lift(w))

    def apply_adjoint(r):
        g = P.apply_adjoint(r)
        X, Y = P.split(g)
        with tier.context():
            x1, y1 = T(X[4:], Y[4:])
            kx, ky = P.K_adjoint(P.D(X[4:], Y[4:]) * pinv)
            x0, y0 = T(X[:4] - kx, Y[:4] - ky)
        return P.join(np.concatenate([x0, x1]), np.concatenate([y0, y1]))

    return apply, apply_adjoint, lift


def _herm(tier: Tier, X: np.ndarray) -> np.ndarray:
    """``(X + X^H) / 2``, the orthogonal projection onto Hermitian matrices, on an (8, n, n) array."""
    M = DQMatrix(X, tier)
    return (M + M.H).scale(0.5).data


def _default_tol(tier: Tier) -> float:
    return 64 * float(tier.eps)


def solve_axyb_structured(A: DQMatrix, B: DQMatrix, C: DQMatrix, *, hermitian: bool = False,
                          tol: float | None = None, maxiter: int | None = None,
                          certify: bool = False) -> AXYBSolution:
    """Minimal F^R-norm (least-squares) solution of AX - YB = C without forming [U V].

    Same answer as :func:`numeric.axyb.solve_axyb` (``hermitian=False``, corrected N signs of
    Theorem 3.5) or :func:`numeric.axyb.solve_axyb_hermitian` (corrected (11)); float64 and
    mp tiers.  ``details`` reports the method, the iterations, the convergence history, the
    true relative residual and normal-equation residual, and ``converged``: a solve that did not
    reach ``tol`` (within ``maxiter``) returns its last iterate with ``converged`` False.
    """
    _check_sizes(A, B, C)
    tier = A.tier
    if not tier.floating:
        raise ValueError(f"the structured solver is iterative: use the float64 or mp tier, not {tier.describe()} "
                         "(the exact and ball tiers solve with flint: numeric.axyb.solve_axyb)")
    (m, n), (_, p) = A.shape, B.shape
    if hermitian and not (m == n == p):
        raise ValueError(f"the Hermitian problem needs square A, B, C of one size; got A {A.shape}, B {B.shape}")
    tol = _default_tol(tier) if tol is None else tol
    if hermitian:
        run, X, Y, strategy, precond = _solve_hermitian(A, B, C, tol, maxiter or 20000)
    else:
        run, X, Y, strategy, precond = _solve_general(A, B, C, tol, maxiter)
    residual = residual_fr(A, B, C, X, Y)
    consistent = _residual_consistent(A, B, C, X, Y)
    basis = f"numerical residual test in {tier.describe()} (structured solve)"
    cert = None
    if certify:
        M = coefficient_matrix(A, B, "corrected")
        cert = exact_certificate(M, rhs_vector(C))
        consistent, basis = cert["consistent"], "exact ranks over Q of the dense system (--certify)"
    details = {"method": "structured", "strategy": strategy, "iterations": run.iterations,
               "converged": run.converged, "stop_reason": run.reason, "tolerance": tol,
               "relative_residual": run.check["relative_residual"],
               "normal_residual": run.check["normal_residual"],
               "operator_norm_estimate": run.check["operator_norm"],
               "history": run.residual_history, "normal_history": run.normal_history, **precond,
               "unknowns": 8 * n * p + 8 * m * n, "equations": 8 * m * p}
    return AXYBSolution(X, Y, tier, consistent, basis, residual, "corrected", hermitian, cert, details)


def _residual_consistent(A, B, C, X, Y) -> bool:
    tier = A.tier
    R = (A @ X - Y @ B - C).data
    scale = max(tier.max_abs(C.data), 1.0) * max(tier.max_abs(A.data), tier.max_abs(B.data), 1.0)
    dims = 8 * max(A.shape + B.shape)
    return tier.max_abs(R) <= 1e3 * dims * float(tier.eps) * scale * max(1.0, tier.max_abs(X.data), tier.max_abs(Y.data))


def _norm(tier: Tier, v: np.ndarray) -> float:
    with tier.context():
        return float(tier.sqrt(np.dot(v, v), nonnegative=True))


def _operator_norm(tier: Tier, apply: Callable, adjoint: Callable, start: np.ndarray, steps: int = 8) -> float:
    """A lower bound of ``||M||_2``: ``steps`` power iterations on ``M^T M`` from ``start``
    (deterministic: no random start, so no seed); every ``||M v|| / ||v||`` is <= ``||M||_2``."""
    v, best = start, 0.0
    with tier.context():
        for _ in range(steps):
            size = _norm(tier, v)
            if size == 0.0:
                break
            v = v / tier.scalar(size)
            image = apply(v)
            best = max(best, _norm(tier, image))
            v = adjoint(image)
    return best


def _power_start(tier: Tier, v: np.ndarray) -> np.ndarray:
    """``M^T c`` plus a fixed pattern, so that a zero ``M^T c`` still starts the power iteration."""
    pattern = ((np.arange(v.size) % 3) - 1) * 0.5
    pattern = pattern if tier.native else tier.asarray(pattern)
    with tier.context():
        return v + pattern


def _optimality(tier: Tier, apply: Callable, adjoint: Callable, c: np.ndarray, z: np.ndarray,
                norm_m: Callable[[], float]) -> dict:
    """The true (recomputed, not LSQR's running estimates) residuals of ``M z = c``:
    ``||r|| / ||c||`` and the relative normal-equation residual ``||M^T r|| / (||M|| ||r||)``.

    ``norm_m`` is called only when the compatible-system test S1 fails without it (it costs a
    few products): the fast consistent case never pays for it.  It must return a *lower* bound
    of ``||M||_2``, so that the normal residual is over-, never under-estimated.
    """
    with tier.context():
        r = c - apply(z)
        g = adjoint(r)
    rn, gn, cn, zn = _norm(tier, r), _norm(tier, g), _norm(tier, c), _norm(tier, z)
    check = {"relative_residual": rn / cn if cn > 0 else rn, "residual_norm": rn, "rhs_norm": cn,
             "solution_norm": zn, "normal_norm": gn, "operator_norm": None, "normal_residual": None,
             "residual": r, "norm": norm_m}
    return check


def _normal(check: dict) -> float:
    if check["operator_norm"] is None:
        check["operator_norm"] = check["norm"]()
    rn, norm_m = check["residual_norm"], check["operator_norm"]
    check["normal_residual"] = check["normal_norm"] / (norm_m * rn) if rn > 0 and norm_m > 0 else 0.0
    return check["normal_residual"]


def _accept(check: dict, tol: float) -> tuple[bool, str]:
    """Convergence in the original (unpreconditioned) problem: LSQR's rules S1 (a compatible
    system, ``||r|| <= t ||c||``, stricter than S1's ``t (||c|| + ||M|| ||z||)``) and S2
    (``||M^T r|| <= t ||M|| ||r||``) on the true residuals, with ``t = 100 tol`` (recomputed
    residuals carry rounding that LSQR's estimates do not)."""
    t = 100 * tol
    if check["residual_norm"] <= t * check["rhs_norm"]:
        return True, "compatible system solved (S1, true residual)"
    if _normal(check) <= t:
        return True, "least-squares solution reached (S2, true normal residual)"
    return False, "tolerance not reached (true residuals)"


def _solve_general(A, B, C, tol, maxiter):
    tier = A.tier
    P = StructuredProblem.build(A, B, C)
    lam = P.lam()
    top = float(max(P.alpha.max(initial=0.0), P.beta.max(initial=0.0)))
    m, n, p = P.shapes
    cut = 8 * max(m, n, p) * FLOAT64.eps * max(top, 1e-300)      # alpha, beta come from the float64 SVD
    active = lam > cut * cut
    onto = bool(active.all()) and top > 0
    c = np.concatenate([P.C[:4].ravel(), P.C[4:].ravel()])
    norm_cache: list = []

    def norm_m() -> float:                 # computed once, on first need
        if not norm_cache:
            norm_cache.append(_operator_norm(tier, P.apply, P.apply_adjoint, _power_start(tier, P.apply_adjoint(c))))
        return norm_cache[0]

    # Left preconditioning keeps the minimal-norm solution when the rows it keeps form a consistent
    # system: always when D is onto; with inactive cells (rank-deficient or non-onto standard parts)
    # when K P_N reaches their dual rows, which the true normal residual below decides.  Only with a
    # diagonal D (float64) are the rows of inactive cells exactly zero.
    use_left = top > 0 and (onto or P.diagonal)
    # K P_N zero on the inactive grid (m = p = 2n): the dual rows there are reached by the range
    # part of the standard unknowns only, so the weighted solution cannot be the least-squares one
    grid = _inactive_grid(P, cut, active) if use_left and not onto else None
    unreachable = grid is not None and not (grid[2].any() or grid[3].any())
    runs, z, check, accepted, reason, block_used = [], None, None, False, "", False
    if use_left:
        apply, adjoint, precondition, block_used = _preconditioned_operator(P, cut, active)
        strategy = ("left-preconditioned LSQR (standard parts onto: the system is consistent)" if onto else
                    "left-preconditioned LSQR (zero rows of the inactive cells dropped)")
    if use_left and not unreachable:
        run = lsqr(tier, apply, adjoint, precondition(c), tol=tol, maxiter=maxiter or 5000)
        runs.append(("left-preconditioned LSQR", run))
        z = run.x
        check = _optimality(tier, P.apply, P.apply_adjoint, c, z, norm_m)
        accepted, reason = _accept(check, tol)
    if unreachable:
        strategy = "K P_N is zero on the inactive cells: least squares in two phases"
    if not accepted and use_left and P.diagonal and not onto:
        # Not consistent: find the least-squares residual r* with a right preconditioner (any
        # least-squares solution will do), then the minimal-norm solution of the consistent
        # M z = c - r* with the left one (module notes, step 4).
        apply_r, adjoint_r, lift = _right_preconditioned_operator(P, active)
        run = lsqr(tier, apply_r, adjoint_r, c, tol=tol, maxiter=maxiter or 5000)
        runs.append(("right-preconditioned LSQR for the least-squares residual", run))
        with tier.context():
            consistent_part = P.apply(lift(run.x))
        run = lsqr(tier, apply, adjoint, precondition(consistent_part), tol=tol, maxiter=maxiter or 5000)
        runs.append(("left-preconditioned LSQR on the consistent part", run))
        z = run.x
        strategy += ((": " if unreachable else ", then ") + "right-preconditioned LSQR for the least-squares residual and "
                     "left-preconditioned LSQR on the consistent part")
        check = _optimality(tier, P.apply, P.apply_adjoint, c, z, norm_m)
        accepted, reason = _accept(check, tol)
    if not accepted:
        # Unpreconditioned LSQR on the residual: from a start in the row space of M, corrections
        # from 0 stay in it, so the limit is still M^+ c (a weighted solution is corrected, not kept).
        rhs = c if z is None else check["residual"]
        run = lsqr(tier, P.apply, P.apply_adjoint, rhs, tol=tol, maxiter=maxiter or 50000)
        runs.append(("unpreconditioned LSQR" if z is None else "unpreconditioned LSQR refinement", run))
        with tier.context():
            z = run.x if z is None else z + run.x
        strategy = ("unpreconditioned LSQR (standard parts not onto: least squares)" if len(runs) == 1 else
                    strategy + ", then unpreconditioned LSQR refinement (the preconditioned solution was not "
                    "the least-squares solution of the original system to the tolerance)")
        check = _optimality(tier, P.apply, P.apply_adjoint, c, z, norm_m)
        accepted, reason = _accept(check, tol)
    Xt, Yt = P.split(z)
    with tier.context():
        X = _sandwich(tier, P.VA, Xt, _qH(tier, P.VB))
        Y = _sandwich(tier, P.UA, Yt, _qH(tier, P.UB))
    precond = {"preconditioned": use_left, "diagonal_standard_part": P.diagonal,
               "svd_offdiagonal": P.offdiagonal, "inactive_cells": int((~active).sum()),
               "inactive_block": block_used,
               "min_sqrt_lambda": float(np.sqrt(lam.min())) if lam.size else 0.0,
               "phases": [{"method": name, "iterations": r.iterations, "converged": r.converged,
                           "stop_reason": r.reason} for name, r in runs]}
    summary = _Run(runs, accepted, reason, check)
    return summary, DQMatrix(X, tier), DQMatrix(Y, tier), strategy, precond


@dataclass(frozen=True)
class _Run:
    """The phases of one solve, summarized the way :class:`numeric.krylov.LSQRRun` is, with the
    verdict on the true residuals of the original problem."""

    runs: list
    converged: bool
    reason: str
    check: dict

    @property
    def iterations(self) -> int:
        return sum(run.iterations for _, run in self.runs)

    @property
    def residual_history(self) -> list:
        """LSQR's estimates phase by phase (each phase relative to its own right-hand side)."""
        return [value for index, (_, run) in enumerate(self.runs) for value in run.residual_history[index > 0:]]

    @property
    def normal_history(self) -> list:
        return [value for index, (_, run) in enumerate(self.runs) for value in run.normal_history[index > 0:]]


def _qherm(tier: Tier, Q: np.ndarray) -> np.ndarray:
    """``(Q + Q^H) / 2`` for a (4, n, n) quaternion array."""
    with tier.context():
        return (Q + _qH(tier, Q)) * tier.scalar(0.5)


class HermitianStructured:
    """The Hermitian problem (Algorithm 4.3, corrected (11)) in the SVD coordinates of the standard parts.

    ``X = V_A X^ V_A^H`` and ``Y = U_B Y^ U_B^H`` keep Hermitian matrices Hermitian and keep the
    F^R-norm; the residual is read in the coordinates ``U_A^H (.) V_B``.  The operator is
    ``F(X^, Y^) = A~ X^ W_X - W_Y Y^ B~`` with ``A~ = U_A^H A V_A``, ``B~ = U_B^H B V_B`` and the
    unitaries ``W_X = V_A^H V_B``, ``W_Y = U_A^H U_B``; its adjoint ends in ``herm`` on each part.
    Both changes of coordinates are orthogonal, so LSQR from 0 on ``F`` converges to the same
    minimal-norm Hermitian least-squares solution ``(M P)^+ c`` as on ``(X, Y) -> A herm(X) - herm(Y) B``;
    each product is one BLAS call (:class:`_Multiplier`).  No preconditioner: this is the route
    where :class:`HermitianEigen` does not apply (docs/DESIGN.md, the Hermitian notes).
    """

    def __init__(self, A: DQMatrix, B: DQMatrix, C: DQMatrix):
        tier = self.tier = A.tier
        self.n = n = A.shape[0]
        UA, a, VA = _unitary_factors(tier, A.standard)
        UB, b, VB = _unitary_factors(tier, B.standard)
        self.UA, self.VA, self.UB, self.VB = UA, VA, UB, VB
        UAh, UBh = _qH(tier, UA), _qH(tier, UB)
        self.At = _sandwich(tier, UAh, A.data, VA)
        self.Bt = _sandwich(tier, UBh, B.data, VB)
        self.Ct = _sandwich(tier, UAh, C.data, VB)
        with tier.context():
            WX, WY = _qmul(tier, _qH(tier, VA), VB), _qmul(tier, UAh, UB)
        M = lambda q: _Multiplier(tier, q)
        At, Bt = self.At, self.Bt
        self.a0, self.a1, self.a0h, self.a1h = M(At[:4]), M(At[4:]), M(_qH(tier, At[:4])), M(_qH(tier, At[4:]))
        self.b0, self.b1, self.b0h, self.b1h = M(Bt[:4]), M(Bt[4:]), M(_qH(tier, Bt[:4])), M(_qH(tier, Bt[4:]))
        self.wxm, self.wxh, self.wym, self.wyh = M(WX), M(_qH(tier, WX)), M(WY), M(_qH(tier, WY))
        self.c = self.Ct.ravel()
        for array in (self.UA, self.VA, self.UB, self.VB, self.At, self.Bt, self.Ct, self.c):
            array.setflags(write=False)
        self._frozen = True

    def __setattr__(self, name, value):
        if getattr(self, "_frozen", False):
            raise AttributeError(f"{type(self).__name__} is immutable")
        object.__setattr__(self, name, value)

    # unknowns: (X^_st, X^_I, Y^_st, Y^_I), four (4, n, n) Hermitian arrays, flattened
    def split(self, z):
        n = self.n
        return [z[k * 4 * n * n:(k + 1) * 4 * n * n].reshape(4, n, n) for k in range(4)]

    def apply(self, h):
        """``F(X^, Y^)`` in the residual coordinates, flattened (8, n, n)."""
        x0, x1, y0, y1 = self.split(h)
        with self.tier.context():
            ax0, ax1 = self.a0.left(x0), self.a0.left(x1) + self.a1.left(x0)
            yb0, yb1 = self.b0.right(y0), self.b0.right(y1) + self.b1.right(y0)
            r0 = self.wxm.right(ax0) - self.wym.left(yb0)
            r1 = self.wxm.right(ax1) - self.wym.left(yb1)
        return np.concatenate([r0.ravel(), r1.ravel()])

    def apply_adjoint(self, r):
        n, tier = self.n, self.tier
        r0, r1 = r[:4 * n * n].reshape(4, n, n), r[4 * n * n:].reshape(4, n, n)
        with tier.context():
            t0, t1 = self.wxh.right(r0), self.wxh.right(r1)
            x0 = _qherm(tier, self.a0h.left(t0) + self.a1h.left(t1))
            x1 = _qherm(tier, self.a0h.left(t1))
            u0, u1 = self.wyh.left(r0), self.wyh.left(r1)
            y0 = -_qherm(tier, self.b0h.right(u0) + self.b1h.right(u1))
            y1 = -_qherm(tier, self.b0h.right(u1))
        return np.concatenate([x0.ravel(), x1.ravel(), y0.ravel(), y1.ravel()])

    def unknowns(self, h) -> tuple[DQMatrix, DQMatrix]:
        x0, x1, y0, y1 = self.split(h)
        tier = self.tier
        with tier.context():
            X = _sandwich(tier, self.VA, np.concatenate([x0, x1]), _qH(tier, self.VA))
            Y = _sandwich(tier, self.UB, np.concatenate([y0, y1]), _qH(tier, self.UB))
        return DQMatrix(_herm(tier, X), tier), DQMatrix(_herm(tier, Y), tier)


# --- the Hermitian problem at scale: an O(n^3)-per-application pseudoinverse (issue #15) -----------
#
# Quaternion matrices are held as complex pairs ``Q = Q1 + Q2 j`` (component order 1, i, j, k of
# dqverify.conventions: ``Q1 = Q_1 + Q_i i``, ``Q2 = Q_j + Q_k i``), arrays of shape (..., 2, rows, cols).
# Then ``(P1 + P2 j)(R1 + R2 j) = (P1 R1 - P2 conj R2) + (P1 R2 + P2 conj R1) j`` is four complex BLAS
# products, and a complex scalar on the right is conjugated on the j part.

def _pair(components: np.ndarray) -> np.ndarray:
    q = np.asarray(components, dtype=np.float64)
    return np.stack([q[0] + 1j * q[1], q[2] + 1j * q[3]])


def _unpair(P: np.ndarray) -> np.ndarray:
    return np.stack([P[0].real, P[0].imag, P[1].real, P[1].imag])


def _mm(P: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Complex product, a batch against one fixed matrix as a single BLAS call."""
    if P.ndim == 2 and R.ndim == 3:
        k, n, m = R.shape
        out = P @ np.ascontiguousarray(R.transpose(1, 0, 2)).reshape(n, k * m)
        return out.reshape(P.shape[0], k, m).transpose(1, 0, 2)
    if R.ndim == 2 and P.ndim == 3:
        k, n, m = P.shape
        return (np.ascontiguousarray(P).reshape(k * n, m) @ R).reshape(k, n, R.shape[1])
    return P @ R


def _pmul(P: np.ndarray, R: np.ndarray) -> np.ndarray:
    P1, P2, R1, R2 = P[..., 0, :, :], P[..., 1, :, :], R[..., 0, :, :], R[..., 1, :, :]
    return np.stack([_mm(P1, R1) - _mm(P2, R2.conj()), _mm(P1, R2) + _mm(P2, R1.conj())], axis=-3)


def _emul(P: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Entrywise quaternion product of pair arrays."""
    P1, P2, R1, R2 = P[..., 0, :, :], P[..., 1, :, :], R[..., 0, :, :], R[..., 1, :, :]
    return np.stack([P1 * R1 - P2 * R2.conj(), P1 * R2 + P2 * R1.conj()], axis=-3)


def _pH(P: np.ndarray) -> np.ndarray:
    return np.stack([np.swapaxes(P[..., 0, :, :], -1, -2).conj(), -np.swapaxes(P[..., 1, :, :], -1, -2)], axis=-3)


def _pherm(P: np.ndarray) -> np.ndarray:
    return 0.5 * (P + _pH(P))


def _chi(P: np.ndarray) -> np.ndarray:
    """Complex adjoint for the embedding ``x1 + x2 j -> (x1; conj x2)``."""
    return np.block([[P[0], -P[1]], [P[1].conj(), P[0].conj()]])


def _unchi(M: np.ndarray) -> np.ndarray:
    n = M.shape[0] // 2
    return np.stack([M[:n, :n], -M[:n, n:]])


def _outer_sum(terms) -> np.ndarray:
    """``sum_t c_t U_t[:, l] q_t[l] W_t[l, :]`` for every l: rank-one quaternion matrices, (N, 2, n, n)."""
    out = 0
    for c, U, q, W in terms:
        Uq = _emul(U, q[:, None, :])
        U1, U2 = Uq[0].T[:, :, None], Uq[1].T[:, :, None]
        W1, W2 = W[0][:, None, :], W[1][:, None, :]
        out = out + c * np.stack([U1 * W1 - U2 * W2.conj(), U1 * W2 + U2 * W1.conj()], axis=1)
    return out


class _NotApplicable(Exception):
    """The eigenbasis pseudoinverse needs an invertible B_st and a G = B_st^H A_st whose complex
    adjoint splits its eigenvalues into n above and n below the real axis."""


class HermitianEigen:
    """Exact least-squares solver of the Hermitian problem (Algorithm 4.3, corrected (11); Theorem
    3.6), float64, built from the standard parts' eigenbasis; used as a right preconditioner.

    Unknowns ``z = (X0, X1, Y0, Y1)`` (Hermitian quaternion matrices), residual ``(R0, R1)``;
    ``M z = (M0(X0, Y0), M0(X1, Y1) + M1(X0, Y0))`` with ``M0(X, Y) = A_st X - Y B_st`` and
    ``M1(X, Y) = A_I X - Y B_I`` (the dual part of AX - YB, paper axyb Section 3).

    * ``M0^+`` (``L P0``).  On the range of M0, ``A X - Y B = E`` gives
      ``G X - X G^H = B^H E - E^H B`` (``G = B^H A``, the standard parts).  With ``G V = V Lambda``
      (quaternion eigenvectors from the complex adjoint, ``Lambda`` complex, Im > 0) and
      ``X^ = V^-1 X V^-H`` this is ``lambda_i X^1_ij - X^1_ij conj(lambda_j)`` on the complex part and
      ``(lambda_i - lambda_j) X^2_ij`` on the j part (``L``: divide, then ``Y = (A X - E) B^-1``).
      The cokernel of M0 (``herm(A^H R) = herm(R B^H) = 0``) is ``R = (B V^-H) diag(b) j V^-1``,
      2n real dimensions, so ``P0 = I - Q Q^T`` is explicit (``Q`` from the closed-form Gram matrix
      of that basis).  M0 has full column rank here, so ``M0^+ = L P0``.
    * The dual coupling.  ``z1 = M0^+ (c1 - M1 z0)`` leaves ``min ||M0 z0 - c0||^2 +
      ||Q^T (c1 - M1 z0)||^2``: in ``u = M0 z0`` that is ``(I + Z Z^T) u = P0 c0 + Z Q^T c1`` with
      ``Z = M0^+T M1^T Q`` (2n columns, built from rank-one pieces), solved by Woodbury with the
      2n x 2n ``K = I + Z^T Z``.  :meth:`T` is that solution map, ``T ~ M^+``.
    """

    def __init__(self, A: DQMatrix, B: DQMatrix, chunk: int = 64):
        A0, A1, B0, B1 = (_pair(np.asarray(q)) for q in (A.data[:4], A.data[4:], B.data[:4], B.data[4:]))
        n = self.n = A0.shape[-1]
        N = 2 * n
        self.A0, self.A1, self.B0, self.B1 = A0, A1, B0, B1
        self.A0h, self.A1h, self.B0h, self.B1h = _pH(A0), _pH(A1), _pH(B0), _pH(B1)
        chiB = _chi(B0)
        if not np.isfinite(chiB).all() or np.linalg.cond(chiB) > 1e10:
            raise _NotApplicable("B_st is singular or ill-conditioned")
        self.Binv = _unchi(np.linalg.inv(chiB))
        self.BinvH = _pH(self.Binv)
        G = _pmul(self.B0h, A0)
        lam, W = np.linalg.eig(_chi(G))
        order = np.argsort(-lam.imag)
        scale = max(float(np.abs(lam).max(initial=0.0)), 1e-300)
        if not (lam[order[n - 1]].imag > 1e-8 * scale and lam[order[n]].imag < -1e-8 * scale):
            raise _NotApplicable("G = B_st^H A_st has (nearly) real eigenvalues: M0 is (nearly) rank-deficient")
        top = order[:n]
        lam = lam[top]
        V = np.stack([W[:n, top], W[n:, top].conj()])
        V = V / np.sqrt(np.sum(np.abs(V) ** 2, axis=(0, 1)))[None, None, :]
        chiV = _chi(V)
        if np.linalg.cond(chiV) > 1e8:
            raise _NotApplicable("ill-conditioned eigenbasis")
        self.lam, self.V = lam, V
        self.Vinv = _unchi(np.linalg.inv(chiV))
        self.VH, self.VinvH = _pH(V), _pH(self.Vinv)
        self.F = _pmul(self.Vinv, self.B0h)                         # V^-1 B^H
        self.FH = _pH(self.F)
        d2 = lam[:, None] - lam[None, :]
        np.fill_diagonal(d2, 1.0)
        self.g1 = 1.0 / (lam[:, None] - lam.conj()[None, :])
        self.g2 = 1.0 / d2
        np.fill_diagonal(self.g2, 0.0)                              # the cokernel (j part of the diagonal)
        self.Pm = _pmul(B0, self.VinvH)                             # B V^-H: cokernel R(b) = Pm diag(b) j V^-1
        self.PmH = _pH(self.Pm)
        gamma = self._gram(_pmul(self.PmH, self.Pm), _pmul(self.Vinv, self.VinvH))
        try:
            self.Lc = np.linalg.cholesky(0.5 * (gamma + gamma.T))
        except np.linalg.LinAlgError as exc:
            raise _NotApplicable("cokernel basis degenerate") from exc
        self.gamma_inv = np.linalg.inv(gamma)
        self.Linv = np.linalg.inv(self.Lc)                          # Q = R-basis(Linv^T), orthonormal
        # explicit cokernel basis (rank one each) and the raw columns M0^+T M1^T R_l, then projected
        idx = np.concatenate([np.arange(n), np.arange(n)])
        betas = np.concatenate([np.ones(n), 1j * np.ones(n)])
        zero = np.zeros(N, complex)
        bj, bjH = np.stack([zero, betas]), np.stack([zero, -betas])    # beta j and (beta j)^H
        P, Rr = self.Pm[:, :, idx], self.Vinv[:, idx, :]
        basis = _outer_sum([(1.0, P, bj, Rr)])
        SB = _pmul(self.Vinv, self.B1h)                             # rows s_l = r_l B_I^H
        TB = _pmul(SB, self.BinvH)                                   # rows t_l = s_l B^-H (B^-1 p_l = r_l^H)
        aA = _pmul(self.A1h, self.Pm)                                # columns a_l = A_I^H p_l
        left = lambda U: _pmul(self.VH, U)
        right = lambda Wr: _pmul(Wr, self.V)
        gx = [(0.5, left(aA[:, :, idx]), bj, right(Rr)), (0.5, left(_pH(self.Vinv)[:, :, idx]), bjH, right(_pH(aA)[:, idx, :])),
              (-0.25, left(_pmul(self.A0h, self.Pm)[:, :, idx]), bj, right(TB[:, idx, :])),
              (-0.25, left(_pmul(self.A0h, _pH(SB))[:, :, idx]), bjH, right(Rr)),
              (-0.25, left(_pH(TB)[:, :, idx]), bjH, right(_pmul(self.PmH, A0)[:, idx, :])),
              (-0.25, left(_pH(self.Vinv)[:, :, idx]), bj, right(_pmul(SB, A0)[:, idx, :]))]
        yb = [(0.5, P, bj, TB[:, idx, :]), (0.5, _pH(SB)[:, :, idx], bjH, Rr)]
        raw = np.empty((N, 2, n, n), complex)
        g1c, g2c = self.g1.conj(), self.g2.conj()
        for s in range(0, N, chunk):
            part = slice(s, s + chunk)
            cut = lambda terms: [(c, U[:, :, part], q[:, part], Wr[:, part, :]) for c, U, q, Wr in terms]
            gXh = _outer_sum(cut(gx))
            Sp = np.stack([gXh[:, 0] * g1c, gXh[:, 1] * g2c], axis=1)
            raw[part] = _pmul(_pmul(self.FH, Sp - _pH(Sp)), self.Vinv) + _outer_sum(cut(yb))
        real = lambda Z: Z.reshape(N, -1).view(np.float64)
        coefficients = real(basis) @ real(raw).T                    # <R_l, raw_k>
        projected = real(raw) - (self.gamma_inv @ coefficients).T @ real(basis)
        Z = self.Linv @ projected                                    # Z_k = P0 sum_l raw_l Linv_kl
        K = np.eye(N) + Z @ Z.T
        try:
            self.Kc = np.linalg.cholesky(K)
        except np.linalg.LinAlgError as exc:
            raise _NotApplicable("capacitance matrix not positive definite") from exc
        self.Z = Z                                                   # (2n, 8 n^2) real view of 2n pair matrices
        for value in vars(self).values():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
        self._frozen = True

    def __setattr__(self, name, value):
        if getattr(self, "_frozen", False):
            raise AttributeError(f"{type(self).__name__} is immutable")
        object.__setattr__(self, name, value)

    def _gram(self, Gp: np.ndarray, Gv: np.ndarray) -> np.ndarray:
        """``<R(b), R(b')>`` for the cokernel basis: ``Gp_kl (beta j) Gv_lk`` (j part), in closed form."""
        GvT = np.stack([Gv[0].T, Gv[1].T])
        cols = []
        for beta in (1.0, 1j):
            t = np.stack([-Gp[1] * np.conj(beta), Gp[0] * beta])     # Gp (beta j), entrywise
            m2 = t[0] * GvT[1] + t[1] * GvT[0].conj()
            cols.append(np.concatenate([m2.real, m2.imag]))
        return np.concatenate(cols, axis=1)

    # --- pieces ---------------------------------------------------------------------------------
    def coef(self, E: np.ndarray) -> np.ndarray:
        """``(<R_l, E>)_l`` for the raw cokernel basis ``R_l`` (real 2n-vector)."""
        W = _pmul(self.PmH, E)
        w = (np.einsum('kj,jk->k', W[0], self.VinvH[1]) + np.einsum('kj,jk->k', W[1], self.VinvH[0].conj()))
        return np.concatenate([w.real, w.imag])

    def basis(self, coefficients: np.ndarray) -> np.ndarray:
        n = self.n
        b = (coefficients[:n] + 1j * coefficients[n:])[None, :]
        return _pmul(np.stack([-self.Pm[1] * b.conj(), self.Pm[0] * b]), self.Vinv)

    def P0(self, E: np.ndarray) -> np.ndarray:
        return E - self.basis(self.gamma_inv @ self.coef(E))

    def L(self, E: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        T = _pmul(_pmul(self.F, E), self.VinvH)
        S = T - _pH(T)
        Xh = np.stack([S[0] * self.g1, S[1] * self.g2])
        X = _pherm(_pmul(_pmul(self.V, Xh), self.VH))
        return X, _pherm(_pmul(_pmul(self.A0, X) - E, self.Binv))

    def LT(self, Xp: np.ndarray, Yp: np.ndarray) -> np.ndarray:
        YB = _pmul(Yp, self.BinvH)
        gXh = _pmul(_pmul(self.VH, Xp + _pherm(_pmul(self.A0h, YB))), self.V)
        Sp = np.stack([gXh[0] * self.g1.conj(), gXh[1] * self.g2.conj()])
        return _pmul(_pmul(self.FH, Sp - _pH(Sp)), self.Vinv) - YB

    def M1(self, X, Y):
        return _pmul(self.A1, X) - _pmul(Y, self.B1)

    def M1T(self, R):
        return _pherm(_pmul(self.A1h, R)), -_pherm(_pmul(R, self.B1h))

    def _woodbury(self, U: np.ndarray) -> np.ndarray:
        import scipy.linalg
        flat = U.reshape(-1).view(np.float64)
        coeffs = scipy.linalg.cho_solve((self.Kc, True), self.Z @ flat)
        return U - (coeffs @ self.Z).view(complex).reshape(U.shape)

    # --- the full map on flat real vectors ------------------------------------------------------
    def split_z(self, z):
        return z.view(complex).reshape(4, 2, self.n, self.n)

    def split_r(self, r):
        return r.view(complex).reshape(2, 2, self.n, self.n)

    @staticmethod
    def join(*parts) -> np.ndarray:
        return np.concatenate([np.ascontiguousarray(p).ravel() for p in parts]).view(np.float64)

    def rhs(self, C: DQMatrix) -> np.ndarray:
        return self.join(_pair(np.asarray(C.data[:4])), _pair(np.asarray(C.data[4:])))

    def apply(self, z):
        X0, X1, Y0, Y1 = self.split_z(z)
        return self.join(_pmul(self.A0, X0) - _pmul(Y0, self.B0),
                         _pmul(self.A0, X1) - _pmul(Y1, self.B0) + self.M1(X0, Y0))

    def apply_adjoint(self, r):
        R0, R1 = self.split_r(r)
        u, v = self.M1T(R1)
        return self.join(_pherm(_pmul(self.A0h, R0)) + u, _pherm(_pmul(self.A0h, R1)),
                         -_pherm(_pmul(R0, self.B0h)) + v, -_pherm(_pmul(R1, self.B0h)))

    def T(self, r):
        """``~ M^+ r``: Woodbury for the standard unknowns, then ``z1 = M0^+ (c1 - M1 z0)``."""
        c0, c1 = self.split_r(r)
        d = self.Linv @ self.coef(c1)
        u = self._woodbury(self.P0(c0) + (d @ self.Z).view(complex).reshape(c0.shape))
        X0, Y0 = self.L(self.P0(u))
        X1, Y1 = self.L(self.P0(c1 - self.M1(X0, Y0)))
        return self.join(X0, X1, Y0, Y1)

    def T_adjoint(self, z):
        X0, X1, Y0, Y1 = self.split_z(z)
        e1 = self.P0(self.LT(X1, Y1))
        mx, my = self.M1T(e1)
        rp = self._woodbury(self.P0(self.LT(X0 - mx, Y0 - my)))
        coeffs = self.Z @ rp.reshape(-1).view(np.float64)
        return self.join(self.P0(rp), e1 + self.basis(self.Linv.T @ coeffs))

    def unknowns(self, z) -> tuple[DQMatrix, DQMatrix]:
        X0, X1, Y0, Y1 = (_pherm(P) for P in self.split_z(z))
        X = np.concatenate([_unpair(X0), _unpair(X1)])
        Y = np.concatenate([_unpair(Y0), _unpair(Y1)])
        return DQMatrix(X, FLOAT64), DQMatrix(Y, FLOAT64)


def _solve_hermitian_eigen(A, B, C, tol, maxiter):
    """Right-preconditioned LSQR on ``M T`` (``T ~ M^+`` of :class:`HermitianEigen`), ``z = T w``,
    then LSQR on ``M T`` again on the recomputed residual while the true residuals of the
    original system improve.  M has full column rank here (M0 does, and M is block triangular
    with M0 on the diagonal), so the least-squares solution is unique: it is the minimal-norm
    one of corrected (11), and which right factor was used does not matter."""
    tier = A.tier
    H = HermitianEigen(A, B)
    c = H.rhs(C)
    apply_r = lambda w: H.apply(H.T(w))
    adjoint_r = lambda r: H.T_adjoint(H.apply_adjoint(r))
    norm_cache: list = []

    def norm_m() -> float:
        if not norm_cache:
            norm_cache.append(_operator_norm(tier, H.apply, H.apply_adjoint, _power_start(tier, H.apply_adjoint(c))))
        return norm_cache[0]

    run = lsqr(tier, apply_r, adjoint_r, c, tol=tol, maxiter=maxiter)
    runs = [("right-preconditioned LSQR (eigenbasis pseudoinverse of the standard Hermitian map)", run)]
    z = H.T(run.x)
    check = _optimality(tier, H.apply, H.apply_adjoint, c, z, norm_m)
    accepted, reason = _accept(check, tol)
    for _round in range(3):
        if accepted:
            break
        previous = check["normal_norm"]
        step = lsqr(tier, apply_r, adjoint_r, check["residual"], tol=tol, maxiter=maxiter)
        runs.append(("right-preconditioned LSQR refinement on the residual", step))
        trial = z + H.T(step.x)
        trial_check = _optimality(tier, H.apply, H.apply_adjoint, c, trial, norm_m)
        if trial_check["normal_norm"] >= previous:
            break                                         # at the rounding floor: keep the better iterate
        z, check = trial, trial_check
        accepted, reason = _accept(check, tol)
    X, Y = H.unknowns(z)
    strategy = ("right-preconditioned LSQR on M T, T the exact least-squares solver from the eigenbasis of "
                "G = B_st^H A_st and the 2n-dimensional cokernel (Woodbury for the dual coupling)")
    details = {"preconditioned": True, "hermitian_method": "eigenbasis",
               "phases": [{"method": name, "iterations": r.iterations, "converged": r.converged,
                           "stop_reason": r.reason} for name, r in runs]}
    return _Run(runs, accepted, reason, check), X, Y, strategy, details


def _solve_hermitian(A, B, C, tol, maxiter):
    tier = A.tier
    fallback = None
    if tier.native:
        try:
            return _solve_hermitian_eigen(A, B, C, tol, min(maxiter, 200))
        except _NotApplicable as exc:
            fallback = str(exc)
    H = HermitianStructured(A, B, C)
    c = H.c
    norm_m = lambda: _operator_norm(tier, H.apply, H.apply_adjoint, _power_start(tier, H.apply_adjoint(c)))
    run = lsqr(tier, H.apply, H.apply_adjoint, c, tol=tol, maxiter=maxiter)
    check = _optimality(tier, H.apply, H.apply_adjoint, c, run.x, norm_m)
    accepted, reason = _accept(check, tol)
    X, Y = H.unknowns(run.x)
    runs = [("unpreconditioned LSQR on the Hermitian subspace (SVD coordinates)", run)]
    details = {"preconditioned": False, "hermitian_method": "unpreconditioned",
               "phases": [{"method": name, "iterations": r.iterations, "converged": r.converged,
                           "stop_reason": r.reason} for name, r in runs]}
    if fallback:
        details["eigenbasis_not_used"] = fallback
    return _Run(runs, accepted and run.converged, reason if run.converged else run.reason, check), X, Y, \
        runs[0][0], details
