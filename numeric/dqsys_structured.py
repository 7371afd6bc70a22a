"""A structured solver of AX = B, XC = D (paper dqsys) that never forms the 8nk-unknown real matrix.

The brute-force reference (:func:`numeric.dqsys_solve.solve_dqsys`) builds the real matrix of
``X -> (AX, XC)`` column by column: ``16nk x 8nk`` for square sizes, O(n^6) to factor.  This module
reaches the same *minimal F^R-norm least-squares* solution ``x = M^+ b`` with quaternion matrix
products only, O(n^3) work per step.

1. **Orthogonal change of coordinates.**  Quaternion SVDs of the standard parts (:mod:`numeric.qsvd`),
   ``A_0 = U_A S_A V_A^H`` and ``C_0 = U_C S_C V_C^H``, give ``A~ = U_A^H A V_A``,
   ``C~ = U_C^H C V_C``, ``B~ = U_A^H B U_C``, ``D~ = V_A^H D V_C`` and ``X = V_A X~ U_C^H``:
   ``A~ X~ = B~``, ``X~ C~ = D~``.  Unitary factors keep the F^R-norm of X and of both residuals, so
   the minimal-norm least-squares solution maps to the one of the original problem.
2. **Block structure.**  In these coordinates the real system is ``[[D, 0], [K, D]] (x_0; x_1) =
   (b_0; b_1)`` with ``D(X) = (A~_0 X, X C~_0)`` *diagonal*: entry ``X_ij`` goes to ``a_i X_ij`` in
   AX and to ``X_ij c_j`` in XC, so ``D^T D = diag(lambda_ij)``, ``lambda_ij = a_i^2 + c_j^2``, and
   ``K(X) = (A~_1 X, X C~_1)`` (the dual parts).  Each step costs four quaternion products.
3. **Right preconditioning when D is injective** (every ``lambda_ij > 0``: for each (i, j), ``a_i > 0``
   or ``c_j > 0``; true whenever one of A_0, C_0 has full column resp. row rank, so one rank-deficient
   standard part is included).  Then M is injective, the least-squares solution is unique, and any
   invertible right factor P keeps it: ``x = P y`` with ``y`` the least-squares solution of ``M P y = b``.
   ``P = [[S_0, 0], [-D^+ K S_0, S]]`` (``S = lambda^(-1/2)``) gives
   ``M P = [[D S_0, 0], [(I - D D^+) K S_0, D S]]``, whose normal matrix is block diagonal,
   ``diag(E (I + G) E, I)``: the dual coupling no longer squares the condition number.  ``S_0 = S E``
   adds a column equilibration ``E = (1 + diag G)^(-1/2)`` from a closed-form estimate of the column
   norms of ``(I - D D^+) K S`` (:func:`_column_equilibration`).  LSQR (:func:`numeric.krylov.lsqr`)
   runs on ``M P``.
4. **Otherwise** (both standard parts rank-deficient in a matching way, or wide, so that some
   ``lambda_ij = 0``): M has a null space, and only an orthogonal right factor would keep the
   *minimal-norm* property; LSQR runs unpreconditioned on M (from 0 it converges to ``M^+ b``; still
   O(n^3) per step, more iterations).

float64 (a *native* tier) solves in these coordinates directly; singular values at most
``8 max(m, n, k, l) eps sigma_max`` count as zero (the numerical rank of A_0 and C_0).

Other rounding tiers (mp) refine (:func:`solve_dqsys_structured`): the iterate lives in the tier, the
residual ``r = b - M x`` and the gradient ``h = M^T r`` are computed *exactly* (the tier's numbers are
binary rationals; python-flint products, :data:`numeric.tiers.EXACT`), and the correction
``(M^T M)^+ h`` comes from the float64 solver above (two LSQR solves: ``w = (M^T)^+ h``, the part of r
in the range of M, then ``M^+ w``).  The gradient, not r itself, feeds the float64 solve, so an
inconsistent problem refines as well as a consistent one.  Each step gains about 12 digits.  With a
null space, the iterate is kept as ``x = M^T y`` (exactly in the row space of M: the minimal-norm
condition), ``y`` corrected by ``(M^T)^+ (M^T M)^+ h``.

eta-Hermitian X with ``AX = B`` (Corollary 3.5): the minimal-norm least-squares eta-Hermitian solution is
the minimal-norm least-squares solution of the paper's system (3.26), ``AX = B``, ``X A^{eta*} = B^{eta*}``
(:func:`eta_system`), which this solver handles as any other; its answer is eta-Hermitian and is
symmetrized once more, ``(X + X^{eta*}) / 2``, to clear the rounding.

>>> import numpy as np
>>> from dqverify.numeric.tiers import FLOAT64
>>> rng = np.random.default_rng(1)
>>> A, C, X = (DQMatrix(rng.standard_normal((8, 3, 3)), FLOAT64) for _ in range(3))
>>> s = solve_dqsys_structured(A, A @ X, C, X @ C)
>>> s.details["strategy"].startswith("right-preconditioned"), s.X.max_abs_difference(X) < 1e-12
(True, True)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Callable

import numpy as np

from dqverify.conventions import CONJUGATION_SIGNS_Q, QUATERNION_TABLE

from .krylov import LSQRRun, lsqr
from .matrices import DQMatrix, QMatrix
from .matrices import _quaternion_matmul as _qmul
from .qsvd import quaternion_svd
from .tiers import EXACT, FLOAT64, Tier

__all__ = ["solve_dqsys_structured", "DQSysStructuredSolution", "eta_system", "apply_system",
           "apply_system_adjoint"]

_CONJ = np.array(CONJUGATION_SIGNS_Q, dtype=np.float64).reshape(4, 1, 1)


# --- the map X -> (AX, XC) and its adjoint, in any tier --------------------------------------------

def apply_system(A: DQMatrix | None, C: DQMatrix | None, X: DQMatrix) -> tuple[DQMatrix | None, DQMatrix | None]:
    """``(AX, XC)`` (None for an absent equation)."""
    return (None if A is None else A @ X), (None if C is None else X @ C)


def apply_system_adjoint(A: DQMatrix | None, C: DQMatrix | None, RA: DQMatrix | None,
                         RC: DQMatrix | None) -> DQMatrix:
    """The adjoint of ``X -> (AX, XC)`` for the real inner product of all eight components.

    ``X -> AX`` has adjoint ``R -> (A_0^H R_0 + A_1^H R_1) + (A_0^H R_1) eps`` and ``X -> XC`` has
    ``R -> (R_0 C_0^H + R_1 C_1^H) + (R_1 C_0^H) eps``: not dual quaternion products (the dual part
    of R feeds the standard part of X).
    """
    parts = []
    if A is not None:
        a0h, a1h = A.standard.H, A.dual.H
        r0, r1 = RA.standard, RA.dual
        parts.append((a0h @ r0 + a1h @ r1, a0h @ r1))
    if C is not None:
        c0h, c1h = C.standard.H, C.dual.H
        r0, r1 = RC.standard, RC.dual
        parts.append((r0 @ c0h + r1 @ c1h, r1 @ c0h))
    st, du = parts[0]
    for s, d in parts[1:]:
        st, du = st + s, du + d
    return DQMatrix.from_parts(st, du)


def eta_system(A: DQMatrix, B: DQMatrix, eta: str) -> tuple[DQMatrix, DQMatrix, DQMatrix, DQMatrix]:
    """System (3.26) of paper dqsys: ``AX = B``, ``X A^{eta*} = B^{eta*}``.

    Its minimal-norm least-squares solution is the minimal-norm least-squares *eta-Hermitian*
    solution of ``AX = B`` (B eta-Hermitian): the objective ``f(X) = g(X) + g(X^{eta*})``,
    ``g(X) = ||AX - B||^2``, is convex and symmetric under ``X -> X^{eta*}`` (a signed permutation,
    an isometry), so its minimal-norm minimizer is eta-Hermitian, and on eta-Hermitian X it is ``2 g``.
    """
    return A, B, A.eta_conjugate(eta), B.eta_conjugate(eta)


# --- float64 quaternion products by BLAS --------------------------------------------------------

def _qH(q: np.ndarray) -> np.ndarray:
    """Conjugate transpose of a float64 (4, m, n) component array."""
    return np.transpose(q, (0, 2, 1)) * _CONJ


class _Multiplier:
    """``X -> Q X`` and ``Y -> Y Q`` for a fixed float64 quaternion matrix Q (4, m, n), each a single
    BLAS call on the stacked components (the real matrices of left and right multiplication are built
    once from QUATERNION_TABLE, ``e_a e_b = sign e_c``)."""

    def __init__(self, q: np.ndarray):
        _, m, n = q.shape
        self.m, self.n = m, n
        self.left_block = np.zeros((4 * m, 4 * n))       # (QX)_c = sum sign Q_a X_b
        self.right_block = np.zeros((4 * m, 4 * n))      # (YQ)_c = sum sign Y_a Q_b
        for a in range(4):
            for b in range(4):
                sign, c = QUATERNION_TABLE[a][b]
                self.left_block[c * m:(c + 1) * m, b * n:(b + 1) * n] += sign * q[a]
                self.right_block[a * m:(a + 1) * m, c * n:(c + 1) * n] += sign * q[b]

    def left(self, X: np.ndarray) -> np.ndarray:
        return (self.left_block @ X.reshape(4 * self.n, -1)).reshape(4, self.m, X.shape[2])

    def right(self, Y: np.ndarray) -> np.ndarray:
        rows = Y.shape[1]
        stacked = np.transpose(Y, (1, 0, 2)).reshape(rows, 4 * self.m)
        return np.transpose((stacked @ self.right_block).reshape(rows, 4, self.n), (1, 0, 2))


def _sandwich(left: np.ndarray, M: np.ndarray, right: np.ndarray) -> np.ndarray:
    """``left M right`` for a float64 (8, ., .) array and quaternion (4, ., .) factors."""
    return np.concatenate([_qmul(FLOAT64, _qmul(FLOAT64, left, M[k:k + 4]), right) for k in (0, 4)])


def _identity(n: int) -> np.ndarray:
    eye = np.zeros((4, n, n))
    eye[0] = np.eye(n)
    return eye


# --- the problem in SVD coordinates (float64) --------------------------------------------------------

#: Outputs are pairs (part of AX, part of XC); None stands for an absent equation.
_Pair = tuple


def _pair_op(f: Callable, *pairs: _Pair) -> _Pair:
    return tuple(None if items[0] is None else f(*items) for items in zip(*pairs))


class _Coordinates:
    """AX = B, XC = D in the SVD coordinates of A_0 and C_0, float64 (module notes, steps 1 and 2)."""

    def __init__(self, A: np.ndarray | None, B: np.ndarray | None, C: np.ndarray | None,
                 D: np.ndarray | None, x_shape: tuple[int, int]):
        n, k = x_shape
        self.n, self.k = n, k
        self.has_A, self.has_C = A is not None, C is not None
        self.m = A.shape[1] if self.has_A else 0
        self.l = C.shape[2] if self.has_C else 0
        a, c = np.zeros(n), np.zeros(k)
        self.VA, self.UC = _identity(n), _identity(k)
        self.UA = self.VC = None
        off, top = 0.0, 0.0
        if self.has_A:
            U, s, V = quaternion_svd(QMatrix(A[:4], FLOAT64))
            self.UA, self.VA = np.array(U.data), np.array(V.data)
            a[:s.size] = s
            top = max(top, float(s[0]) if s.size else 0.0)
        if self.has_C:
            U, s, V = quaternion_svd(QMatrix(C[:4], FLOAT64))
            self.UC, self.VC = np.array(U.data), np.array(V.data)
            c[:s.size] = s
            top = max(top, float(s[0]) if s.size else 0.0)
        dims = max(self.m, n, k, self.l)
        #: singular values at most this count as zero (numerical ranks of A_0, C_0)
        self.cut = 8 * dims * FLOAT64.eps * top
        self.rank_A = int((a > self.cut).sum()) if self.has_A else 0
        self.rank_C = int((c > self.cut).sum()) if self.has_C else 0
        a[a <= self.cut], c[c <= self.cut] = 0.0, 0.0
        self.a, self.c = a, c
        self.At = self.Ct = None
        if self.has_A:
            self.At = _sandwich(_qH(self.UA), A, self.VA)
            off = max(off, _off_diagonal(self.At[:4], a[:min(self.m, n)]))
            self.Bt = _sandwich(_qH(self.UA), B, self.UC)
        if self.has_C:
            self.Ct = _sandwich(_qH(self.UC), C, self.VC)
            off = max(off, _off_diagonal(self.Ct[:4], c[:min(k, self.l)]))
            self.Dt = _sandwich(_qH(self.VA), D, self.VC)
        self.offdiagonal = off
        #: apply the standard parts as their diagonal (the rest is the SVD's backward error)
        self.diagonal = off <= 64 * dims * FLOAT64.eps * max(top, 1.0)
        self.lam = (a[:, None] ** 2 if self.has_A else 0.0) + (c[None, :] ** 2 if self.has_C else 0.0) \
            + np.zeros((n, k))
        self.injective = bool((self.lam > 0).all())
        self._mult = {}
        if self.has_A:
            self._mult["A1"], self._mult["A1H"] = _Multiplier(self.At[4:]), _Multiplier(_qH(self.At[4:]))
            if not self.diagonal:
                self._mult["A0"], self._mult["A0H"] = _Multiplier(self.At[:4]), _Multiplier(_qH(self.At[:4]))
        if self.has_C:
            self._mult["C1"], self._mult["C1H"] = _Multiplier(self.Ct[4:]), _Multiplier(_qH(self.Ct[4:]))
            if not self.diagonal:
                self._mult["C0"], self._mult["C0H"] = _Multiplier(self.Ct[:4]), _Multiplier(_qH(self.Ct[:4]))

    # --- coordinates ------------------------------------------------------------------------------
    def x_in(self, X: np.ndarray) -> np.ndarray:
        """``X~ = V_A^H X U_C`` of an (8, n, k) array."""
        return _sandwich(_qH(self.VA), X, self.UC)

    def x_out(self, Xt: np.ndarray) -> np.ndarray:
        """``X = V_A X~ U_C^H``."""
        return _sandwich(self.VA, Xt, _qH(self.UC))

    def r_out(self, R: _Pair) -> _Pair:
        """Residual pairs back to the original coordinates: ``U_A R U_C^H``, ``V_A R V_C^H``."""
        RA, RC = R
        return (None if RA is None else _sandwich(self.UA, RA, _qH(self.UC)),
                None if RC is None else _sandwich(self.VA, RC, _qH(self.VC)))

    @property
    def rhs(self) -> _Pair:
        return (self.Bt if self.has_A else None, self.Dt if self.has_C else None)

    # --- the blocks D and K on (4, n, k) arrays ---------------------------------------------------
    def d_diag(self, X: np.ndarray) -> _Pair:
        """The diagonal of D: ``(a_i X_ij, X_ij c_j)`` placed into AX (m x k) and XC (n x l)."""
        RA = RC = None
        if self.has_A:
            p = min(self.m, self.n)
            if p == self.m:                        # every row of AX is reached (no zero padding)
                RA = self.a[None, :p, None] * X[:, :p, :]
            else:
                RA = np.zeros((4, self.m, self.k))
                RA[:, :p, :] = self.a[None, :p, None] * X
        if self.has_C:
            q = min(self.k, self.l)
            if q == self.l:
                RC = X[:, :, :q] * self.c[None, None, :q]
            else:
                RC = np.zeros((4, self.n, self.l))
                RC[:, :, :q] = X * self.c[None, None, :q]
        return RA, RC

    def d_diag_T(self, R: _Pair) -> np.ndarray:
        RA, RC = R
        p, q = min(self.m, self.n), min(self.k, self.l)
        if RA is not None and p == self.n:         # the A part fills the n x k grid
            out = self.a[None, :, None] * RA[:, :p, :]
        else:
            out = np.zeros((4, self.n, self.k))
            if RA is not None:
                out[:, :p, :] += self.a[None, :p, None] * RA[:, :p, :]
        if RC is not None:
            if q == self.k:
                out += RC[:, :, :q] * self.c[None, None, :q]
            else:
                out[:, :, :q] += RC * self.c[None, None, :q]
        return out

    def d(self, X: np.ndarray) -> _Pair:
        if self.diagonal:
            return self.d_diag(X)
        return (self._mult["A0"].left(X) if self.has_A else None, self._mult["C0"].right(X) if self.has_C else None)

    def d_T(self, R: _Pair) -> np.ndarray:
        if self.diagonal:
            return self.d_diag_T(R)
        RA, RC = R
        out = np.zeros((4, self.n, self.k))
        if RA is not None:
            out += self._mult["A0H"].left(RA)
        if RC is not None:
            out += self._mult["C0H"].right(RC)
        return out

    def kk(self, X: np.ndarray) -> _Pair:
        return (self._mult["A1"].left(X) if self.has_A else None, self._mult["C1"].right(X) if self.has_C else None)

    def kk_T(self, R: _Pair) -> np.ndarray:
        RA, RC = R
        out = np.zeros((4, self.n, self.k))
        if RA is not None:
            out += self._mult["A1H"].left(RA)
        if RC is not None:
            out += self._mult["C1H"].right(RC)
        return out

    # --- flat vectors: x = (X_0, X_1); r = (AX_0, XC_0, AX_1, XC_1) ---------------------------------
    @cached_property
    def _r_sizes(self) -> tuple[int, int]:
        return (4 * self.m * self.k if self.has_A else 0, 4 * self.n * self.l if self.has_C else 0)

    def split_x(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        size = 4 * self.n * self.k
        return x[:size].reshape(4, self.n, self.k), x[size:].reshape(4, self.n, self.k)

    def split_r(self, r: np.ndarray) -> tuple[_Pair, _Pair]:
        sa, sc = self._r_sizes
        half = sa + sc

        def pair(block):
            return (block[:sa].reshape(4, self.m, self.k) if self.has_A else None,
                    block[sa:].reshape(4, self.n, self.l) if self.has_C else None)
        return pair(r[:half]), pair(r[half:])

    @staticmethod
    def join_r(R0: _Pair, R1: _Pair) -> np.ndarray:
        return np.concatenate([M.ravel() for M in (*R0, *R1) if M is not None])

    def r_from_pair8(self, R: _Pair) -> np.ndarray:
        """Flat r from a pair of (8, ., .) arrays."""
        return self.join_r(_pair_op(lambda M: M[:4], R), _pair_op(lambda M: M[4:], R))

    def r_to_pair8(self, r: np.ndarray) -> _Pair:
        R0, R1 = self.split_r(r)
        return _pair_op(lambda s, d: np.concatenate([s, d]), R0, R1)

    # --- M and M^T ----------------------------------------------------------------------------------
    def apply(self, x: np.ndarray) -> np.ndarray:
        X0, X1 = self.split_x(x)
        out1 = _pair_op(np.add, self.d(X1), self.kk(X0))
        return self.join_r(self.d(X0), out1)

    def apply_T(self, r: np.ndarray) -> np.ndarray:
        R0, R1 = self.split_r(r)
        return np.concatenate([(self.d_T(R0) + self.kk_T(R1)).ravel(), self.d_T(R1).ravel()])

    # --- right preconditioning (module notes, step 3) --------------------------------------------
    @cached_property
    def scaling(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(S, S_0, 1 / lambda)`` on the n x k grid (lambda > 0 everywhere: D injective)."""
        lam_inv = 1.0 / self.lam
        S = np.sqrt(lam_inv)
        return S, S * _column_equilibration(self, S), lam_inv

    def precondition(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, _Pair]:
        """``x = P y`` (and K x_0, reused by :meth:`apply_P`)."""
        S, S0, lam_inv = self.scaling
        Y0, Y1 = self.split_x(y)
        X0 = Y0 * S0
        kx = self.kk(X0)
        X1 = Y1 * S - lam_inv * self.d_diag_T(kx)
        return X0, X1, kx

    def apply_P(self, y: np.ndarray) -> np.ndarray:
        X0, X1, kx = self.precondition(y)
        return self.join_r(self.d(X0), _pair_op(np.add, self.d(X1), kx))

    def apply_P_T(self, r: np.ndarray) -> np.ndarray:
        S, S0, lam_inv = self.scaling
        R0, R1 = self.split_r(r)
        g1 = self.d_T(R1)
        t = _pair_op(np.subtract, R1, self.d_diag(lam_inv * g1))
        return np.concatenate([((self.d_T(R0) + self.kk_T(t)) * S0).ravel(), (g1 * S).ravel()])

    def standard_start(self, r: np.ndarray) -> np.ndarray:
        """``y`` with ``P y = (D^+ b_0, D^+ (b_1 - K D^+ b_0))``: the solution when the system is consistent
        (D injective determines X_0 from the standard equations, then X_1 from the dual ones).  Any start
        is fine for the unique least-squares solution; LSQR corrects the rest."""
        S, S0, lam_inv = self.scaling
        R0, R1 = self.split_r(r)
        return np.concatenate([(lam_inv * self.d_diag_T(R0) / S0).ravel(), (lam_inv * self.d_diag_T(R1) / S).ravel()])

    def precondition_T(self, x: np.ndarray) -> np.ndarray:
        """``P^T x`` (for the normal-equation solves of the refinement)."""
        S, S0, lam_inv = self.scaling
        X0, X1 = self.split_x(x)
        t = self.d_diag(lam_inv * X1)
        return np.concatenate([((X0 - self.kk_T(t)) * S0).ravel(), (X1 * S).ravel()])


def _off_diagonal(Q: np.ndarray, s: np.ndarray) -> float:
    """Largest entry of ``Q - diag(s)`` over all four components."""
    residual = np.array(Q, copy=True)
    for i, value in enumerate(s):
        residual[0, i, i] -= value
    return float(np.max(np.abs(residual))) if residual.size else 0.0


def _column_equilibration(P: _Coordinates, S: np.ndarray) -> np.ndarray:
    """``(1 + d)^(-1/2)``, ``d`` an estimate of the squared column norms of ``(I - D D^+) K S``.

    Column (i, j) of ``K S`` is ``S_ij (A~_1[:, i] q in column j of AX; q C~_1[j, :] in row i of XC)``
    for a unit quaternion q (``|p q| = |p|``).  ``I - D D^+`` keeps the share ``c_j^2 / lambda_i'j`` of
    the AX slot (i', j) (the rest lies along the range direction ``(a_i', c_j)`` of unknown (i', j)),
    the share ``a_i^2 / lambda_ij'`` of the XC slot (i, j'), and all of a slot no unknown reaches
    (rows i' >= n of AX, columns j' >= k of XC).  Cross terms between slots are left out.  The factor
    is one more invertible right factor: it changes nothing but the iteration count.
    """
    n, k = P.n, P.k
    lam = P.lam
    d = np.zeros((n, k))
    if P.has_A:
        a1 = np.sum(P.At[4:] ** 2, axis=0)                      # |A~_1[i', i]|^2, m x n
        share = np.ones((P.m, k))
        rows = min(P.m, n)
        c2 = (P.c[None, :] ** 2) if P.has_C else np.zeros((1, k))
        share[:rows] = c2 / lam[:rows]
        d += a1.T @ share
    if P.has_C:
        c1 = np.sum(P.Ct[4:] ** 2, axis=0)                      # |C~_1[j, j']|^2, k x l
        share = np.ones((n, P.l))
        cols = min(k, P.l)
        a2 = (P.a[:, None] ** 2) if P.has_A else np.zeros((n, 1))
        share[:, :cols] = a2 / lam[:, :cols]
        d += share @ c1.T
    return 1.0 / np.sqrt(1.0 + S ** 2 * d)


# --- solving ----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DQSysStructuredSolution:
    """The minimal-norm least-squares X of :func:`solve_dqsys_structured`, in the tier of the input.

    ``residual_FR`` is ``sqrt(||AX - B||^2 + ||XC - D||^2)`` (the equations present) and
    ``relative_residual`` that over ``sqrt(||B||^2 + ||D||^2)``, computed in the tier.  ``details``
    reports the strategy, iterations, convergence and (mp) the refinement steps.
    """

    X: DQMatrix
    tier: Tier
    residual_FR: Any
    relative_residual: float
    details: dict = field(default_factory=dict)


def _shape(A, B, C, D) -> tuple[int, int]:
    if A is not None:
        return A.shape[1], B.shape[1]
    return D.shape[0], C.shape[0]


def _float_data(M: DQMatrix | None) -> np.ndarray | None:
    if M is None:
        return None
    return np.asarray(M.data if M.tier.native else M.to_tier(FLOAT64).data, dtype=np.float64)


def _lsqr_f64(apply, adjoint, b, tol, maxiter):
    return lsqr(FLOAT64, apply, adjoint, b, tol=tol, maxiter=maxiter)


def _solve_float64(P: _Coordinates, rhs: np.ndarray, tol: float, maxiter: int | None):
    """One float64 minimal-norm least-squares solve in the coordinates of P; returns (x~, run, strategy)."""
    if P.injective:
        start = P.standard_start(rhs)
        rest = rhs - P.apply_P(start)
        if np.linalg.norm(rest) <= tol * np.linalg.norm(rhs):      # consistent: the start solves it
            run = LSQRRun(np.zeros_like(start), 0, True, "the standard-part start solves the system", [1.0], [0.0])
        else:
            run = _lsqr_f64(P.apply_P, P.apply_P_T, rest, tol, maxiter or 5000)
        X0, X1, _ = P.precondition(start + run.x)
        x = np.concatenate([X0.ravel(), X1.ravel()])
        strategy = ("right-preconditioned LSQR from the standard-part start (D injective: the least-squares "
                    "solution is unique)")
    else:
        run = _lsqr_f64(P.apply, P.apply_T, rhs, tol, maxiter or 50000)
        x = run.x
        strategy = "unpreconditioned LSQR (D not injective: minimal norm over a null space)"
    return x, run, strategy


def _default_tol(tier: Tier) -> float:
    return 64 * float(FLOAT64.eps) if tier.native else 1e-13


def solve_dqsys_structured(A: DQMatrix | None = None, B: DQMatrix | None = None, C: DQMatrix | None = None,
                           D: DQMatrix | None = None, *, eta: str | None = None, tol: float | None = None,
                           maxiter: int | None = None, max_refinements: int | None = None
                           ) -> DQSysStructuredSolution:
    """Minimal F^R-norm least-squares solution of ``AX = B, XC = D`` (or one of them; or eta-Hermitian
    ``AX = B``) without forming the real system; float64 and mp tiers.

    Same answer as the brute force :func:`numeric.dqsys_solve.solve_dqsys` on an inconsistent problem,
    and its minimal-norm solution on a consistent one.  Sizes and eta are checked by
    :func:`numeric.dqsys_solve.check_problem`.
    """
    from .dqsys_solve import check_problem

    x_shape, _ = check_problem(A, B, C, D, eta, any_tier=True)
    given = [M for M in (A, B, C, D) if M is not None]
    tier = given[0].tier
    for M in given[1:]:
        if M.tier != tier:
            from .tiers import TierMismatchError
            raise TierMismatchError(tier, M.tier, "A, B, C, D are in different tiers")
    if not tier.floating:
        raise ValueError(f"the structured solver is iterative: use the float64 or mp tier, not {tier.describe()} "
                         "(the exact and ball tiers solve the real system: numeric.dqsys_solve)")
    if eta is not None:
        A, B, C, D = eta_system(A, B, eta)
    inner_tol = _default_tol(tier) if tol is None else tol
    P = _Coordinates(_float_data(A), _float_data(B), _float_data(C), _float_data(D), x_shape)
    n, k = x_shape
    details: dict[str, Any] = {"method": "structured", "unknowns": 8 * n * k,
                               "equations": 8 * (P.m * k + n * P.l), "injective": P.injective,
                               "rank_A0": P.rank_A if A is not None else None,
                               "rank_C0": P.rank_C if C is not None else None,
                               "singular_value_cutoff": P.cut, "diagonal_standard_part": P.diagonal,
                               "svd_offdiagonal": P.offdiagonal, "tolerance": inner_tol}
    if tier.native:
        xt, run, strategy = _solve_float64(P, P.r_from_pair8(P.rhs), inner_tol, maxiter)
        X0, X1 = P.split_x(xt)
        X = DQMatrix(P.x_out(np.concatenate([X0, X1])), FLOAT64)
        details.update(strategy=strategy, iterations=run.iterations, converged=run.converged,
                       stop_reason=run.reason, history=run.residual_history)
    else:
        X, info = _refine(tier, A, B, C, D, P, x_shape, inner_tol, maxiter, max_refinements)
        details.update(info)
    if eta is not None:
        X = (X + X.eta_conjugate(eta)).scale(EXACT.scalar(1) / 2)
    residual, relative = _residual(A, B, C, D, X, eta)
    return DQSysStructuredSolution(X, tier, residual, relative, details)


def _residual(A, B, C, D, X, eta):
    """``||AX - B||_{F^R}`` over the equations of the problem (for eta: AX = B alone), and relative.

    A native tier computes it in its own arithmetic (BLAS); another rounding tier (mp) exactly, with
    flint products of the binary rationals it holds, rounded once (faster than mpmath products, and
    exact)."""
    tier = X.tier
    if eta is not None:
        C = D = None
    if not tier.native:
        Xe = _exact(X)
        total, size = EXACT.scalar(0), EXACT.scalar(0)
        for M, N, image in ((A, B, None if A is None else _exact(A) @ Xe), (C, D, None if C is None else Xe @ _exact(C))):
            if M is not None:
                total += (image - _exact(N)).norm_squared()
                size += _exact(N).norm_squared()
        with tier.context():
            residual = tier.sqrt(tier.scalar(total), nonnegative=True)
            relative = float(residual / tier.sqrt(tier.scalar(size))) if size != 0 else float(residual)
        return residual, relative
    with tier.context():
        total, size = tier.scalar(0), tier.scalar(0)
        for M, N, R in ((A, B, None if A is None else A @ X), (C, D, None if C is None else X @ C)):
            if M is not None:
                total = total + _squares((R - N).data)
                size = size + _squares(N.data)
        residual = tier.sqrt(total, nonnegative=True)
        relative = float(residual / tier.sqrt(size)) if size != 0 else float(residual)
    return residual, relative


def _squares(data: np.ndarray) -> Any:
    """Sum of squares of all entries, in the array's own arithmetic (one BLAS call for float64)."""
    flat = data.ravel()
    return np.dot(flat, flat)


# --- refinement for the other rounding tiers (mp) ----------------------------------------------------

def _exact(M: DQMatrix | None) -> DQMatrix | None:
    return None if M is None else M.to_tier(EXACT)


def _refine(tier, A, B, C, D, P: _Coordinates, x_shape, inner_tol, maxiter, max_refinements):
    """Iterative refinement (module notes): the iterate in ``tier``, exact residuals, float64 corrections."""
    n, k = x_shape
    Ae, Be, Ce, De = (_exact(M) for M in (A, B, C, D))
    digits = float(tier.digits)
    steps_cap = max_refinements if max_refinements is not None else int(digits / 8) + 6
    eps = float(tier.eps)
    X = DQMatrix.zeros(n, k, tier)
    Y = None if P.injective else (None if A is None else DQMatrix.zeros(*B.shape, tier),
                                  None if C is None else DQMatrix.zeros(*D.shape, tier))
    history, iterations, converged, reason = [], [], False, "refinement limit reached"

    def f64(M: DQMatrix) -> np.ndarray:
        return np.asarray(M.to_tier(FLOAT64).data, dtype=np.float64)

    def solve(apply, adjoint, rhs):
        run = _lsqr_f64(apply, adjoint, rhs, inner_tol, maxiter or (5000 if P.injective else 50000))
        iterations.append(run.iterations)
        return run.x

    for step in range(steps_cap):
        Xe = X.to_tier(EXACT)
        AXe, XCe = apply_system(Ae, Ce, Xe)
        RA = None if Ae is None else Be - AXe
        RC = None if Ce is None else De - XCe
        h = apply_system_adjoint(Ae, Ce, RA, RC)                 # exact gradient M^T r
        if h.is_zero():
            converged, reason = True, "exact gradient is zero (least-squares solution reached)"
            break
        ht = P.x_in(f64(h))
        hflat = np.concatenate([ht[:4].ravel(), ht[4:].ravel()])
        if P.injective:
            z = P.precondition_T(hflat)
            w = solve(P.apply_P_T, P.apply_P, z)                  # ((MP)^T)^+ P^T h: r's part in range(M)
            start = P.standard_start(w)                           # w is in the range: the start nearly solves
            rest = w - P.apply_P(start)
            y = start if np.linalg.norm(rest) <= inner_tol * np.linalg.norm(w) else \
                start + solve(P.apply_P, P.apply_P_T, rest)
            X0, X1, _ = P.precondition(y)
            delta = DQMatrix(P.x_out(np.concatenate([X0, X1])), FLOAT64).to_tier(tier)
            with tier.context():
                X = X + delta
            size = float(np.max(np.abs(np.concatenate([X0, X1])))) if X0.size else 0.0
        else:
            w = solve(P.apply_T, P.apply, hflat)                  # (M^T)^+ h
            g = solve(P.apply, P.apply_T, w)                      # (M^T M)^+ h
            dy = solve(P.apply_T, P.apply, g)                     # (M^T)^+ (M^T M)^+ h
            dY = P.r_out(P.r_to_pair8(dy))
            with tier.context():
                Y = tuple(None if y is None else y + DQMatrix(d, FLOAT64).to_tier(tier) for y, d in zip(Y, dY))
            Ye = tuple(None if y is None else y.to_tier(EXACT) for y in Y)
            X = apply_system_adjoint(Ae, Ce, *Ye).to_tier(tier)   # x = M^T y: in the row space of M
            size = float(np.max(np.abs(g)))
        scale = X.tier.max_abs(X.data)                           # relative to the new iterate
        history.append(size / scale if scale > 0 else size)
        if step > 0 and size <= 4 * eps * scale:
            converged, reason = True, f"correction below the {tier.describe()} precision"
            break
    strategy = ("iterative refinement: exact residuals and gradients (flint), float64 "
                + ("right-preconditioned LSQR corrections (D injective)" if P.injective else
                   "unpreconditioned LSQR corrections, iterate kept as M^T y (D not injective)"))
    return X, {"strategy": strategy, "iterations": int(sum(iterations)), "refinements": len(history),
               "converged": converged, "stop_reason": reason, "history": history,
               "inner_iterations": iterations}
