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
   diagonal, ``E = [[S, 0], [-S K D_d^+, S]]`` turns the system into
   ``[[S D, 0], [S K (I - D_d^+ D), S D]]``, whose spread is that of ``D`` alone.  The dual
   block rows are then scaled back to about unit norm (:func:`_dual_row_equilibration`, one
   more invertible left factor).  LSQR from zero on ``E M z = E c`` therefore converges to the
   minimal-norm solution ``M^+ c``.
4. **Otherwise** (``D`` not onto: rank-deficient standard parts, or m > n < p) the system may
   be inconsistent, and left preconditioning would change the least-squares problem; LSQR runs
   unpreconditioned on ``M`` (still O(n^3) per step, more iterations).

The Hermitian problem (Algorithm 4.3, corrected: minimal F^R-norm Hermitian least-squares
solution) runs LSQR on ``(X, Y) -> A herm(X) - herm(Y) B``, whose adjoint ends in the
orthogonal projection ``herm``; iterates stay Hermitian, and the limit is ``(M P)^+ c``.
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


def _dual_row_equilibration(P: StructuredProblem, scaling: np.ndarray) -> np.ndarray:
    """``(1 + d)^(-1/2)``, ``d`` an estimate of the squared row norms of ``S K (I - D_d^+ D)``.

    The rows of the dual block ``[S K P_k, S D]`` have squared norm ``1 + d_ij`` (``S D`` has
    orthonormal rows).  Kernel directions of D are ``(b_j, a_i) / sqrt(lambda_ij)`` per entry, so
    ``d_ij ~ S_ij^2 (sum_i' |A_I,ii'|^2 b_j^2 / lambda_i'j + sum_j' |B_I,j'j|^2 a_i^2 / lambda_ij')``
    (|q x| = |q| |x| spreads evenly over the four output components; the one cross term at
    (i, j) is left out).  Scaling those rows back to about unit norm is one more invertible
    left factor: the solution set, and so the minimal-norm solution, stay the same.
    """
    m, n, p = P.shapes
    alpha2 = np.zeros(n)
    alpha2[:min(m, n)] = P.alpha[:min(m, n)] ** 2
    beta2 = np.zeros(n)
    beta2[:min(n, p)] = P.beta[:min(n, p)] ** 2
    a1 = np.sum(np.asarray(P.A[4:], dtype=np.float64) ** 2, axis=0)      # |A_I,ii'|^2, m x n
    b1 = np.sum(np.asarray(P.B[4:], dtype=np.float64) ** 2, axis=0)      # |B_I,j'j|^2, n x p
    # kernel share of each unknown entry: X (n x p) and Y (m x n); untouched entries are all kernel
    lam_x = alpha2[:, None] + P.beta[None, :] ** 2
    share_x = np.where(lam_x > 0, (P.beta[None, :] ** 2) / np.where(lam_x > 0, lam_x, 1.0), 1.0)
    share_x[min(m, n):, :] = 1.0
    lam_y = P.alpha[:, None] ** 2 + beta2[None, :]
    share_y = np.where(lam_y > 0, (P.alpha[:, None] ** 2) / np.where(lam_y > 0, lam_y, 1.0), 1.0)
    share_y[:, min(n, p):] = 1.0
    d = scaling ** 2 * (a1 @ share_x + share_y @ b1)
    return 1.0 / np.sqrt(1.0 + d)


def _preconditioned_operator(P: StructuredProblem, cut: float) -> tuple[Callable, Callable, Callable]:
    """``E M`` and its adjoint, and ``c -> E c`` (step 3 of the module notes)."""
    tier = P.tier
    m, n, p = P.shapes
    lam = P.lam()
    scaling = np.where(lam > 0, 1.0 / np.sqrt(np.where(lam > 0, lam, 1.0)), 1.0)
    S = P._as_tier(scaling)[None]
    S_dual = P._as_tier(scaling * _dual_row_equilibration(P, scaling))[None]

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
            bottom = (P.K(kx, ky) + P.D(X[4:], Y[4:])) * S_dual
        return np.concatenate([top.ravel(), bottom.ravel()])

    def apply_adjoint(r):
        with tier.context():
            T0 = r[:4 * m * p].reshape(4, m, p) * S
            T1 = r[4 * m * p:].reshape(4, m, p) * S_dual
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
            bottom = (C1 - P.K(*P.D_diagonal_pinv(C0, cut))) * S_dual
        return np.concatenate([top.ravel(), bottom.ravel()])

    return apply, apply_adjoint, precondition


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
    mp tiers.  ``details`` reports the method, the iterations, the convergence history and
    the final true residual.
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
        run, X, Y, strategy = _solve_hermitian(A, B, C, tol, maxiter or 20000)
        precond = {"preconditioned": False}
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
               "history": run.residual_history, "normal_history": run.normal_history, **precond,
               "unknowns": 8 * n * p + 8 * m * n, "equations": 8 * m * p}
    return AXYBSolution(X, Y, tier, consistent, basis, residual, "corrected", hermitian, cert, details)


def _residual_consistent(A, B, C, X, Y) -> bool:
    tier = A.tier
    R = (A @ X - Y @ B - C).data
    scale = max(tier.max_abs(C.data), 1.0) * max(tier.max_abs(A.data), tier.max_abs(B.data), 1.0)
    dims = 8 * max(A.shape + B.shape)
    return tier.max_abs(R) <= 1e3 * dims * float(tier.eps) * scale * max(1.0, tier.max_abs(X.data), tier.max_abs(Y.data))


def _solve_general(A, B, C, tol, maxiter):
    tier = A.tier
    P = StructuredProblem.build(A, B, C)
    lam = P.lam()
    top = float(max(P.alpha.max(initial=0.0), P.beta.max(initial=0.0)))
    m, n, p = P.shapes
    cut = 8 * max(m, n, p) * FLOAT64.eps * max(top, 1e-300)      # alpha, beta come from the float64 SVD
    onto = bool(lam.size and np.sqrt(lam.min()) > cut) and top > 0
    c = np.concatenate([P.C[:4].ravel(), P.C[4:].ravel()])
    if onto:
        apply, adjoint, precondition = _preconditioned_operator(P, cut)
        run = lsqr(tier, apply, adjoint, precondition(c), tol=tol, maxiter=maxiter or 5000)
        strategy = "left-preconditioned LSQR (standard parts onto: the system is consistent)"
    else:
        run = lsqr(tier, P.apply, P.apply_adjoint, c, tol=tol, maxiter=maxiter or 50000)
        strategy = "unpreconditioned LSQR (standard parts not onto: least squares)"
    Xt, Yt = P.split(run.x)
    with tier.context():
        X = _sandwich(tier, P.VA, Xt, _qH(tier, P.VB))
        Y = _sandwich(tier, P.UA, Yt, _qH(tier, P.UB))
    precond = {"preconditioned": onto, "diagonal_standard_part": P.diagonal,
               "svd_offdiagonal": P.offdiagonal,
               "min_sqrt_lambda": float(np.sqrt(lam.min())) if lam.size else 0.0}
    return run, DQMatrix(X, tier), DQMatrix(Y, tier), strategy, precond


def _solve_hermitian(A, B, C, tol, maxiter):
    tier = A.tier
    n = A.shape[0]
    size = 8 * n * n

    def apply(z):
        X = DQMatrix(_herm(tier, z[:size].reshape(8, n, n)), tier)
        Y = DQMatrix(_herm(tier, z[size:].reshape(8, n, n)), tier)
        return (A @ X - Y @ B).data.ravel()

    def adjoint(r):
        X, Y = dual_adjoint_apply(tier, A.data, B.data, r.reshape(8, n, n))
        return np.concatenate([_herm(tier, X).ravel(), _herm(tier, Y).ravel()])

    run = lsqr(tier, apply, adjoint, C.data.ravel(), tol=tol, maxiter=maxiter)
    X = _herm(tier, run.x[:size].reshape(8, n, n))
    Y = _herm(tier, run.x[size:].reshape(8, n, n))
    return run, DQMatrix(X, tier), DQMatrix(Y, tier), "unpreconditioned LSQR on the Hermitian subspace"
