"""High precision for AX - YB = C by mixed-precision iterative refinement (paper axyb, issue #15).

The answer is the minimal F^R-norm least-squares solution of the real system of Theorem 3.5
(corrected signs), ``z* = M^+ c`` with ``M = [U V]`` (Algorithm 4.1, (7)), or of its Hermitian
restriction, ``z* = (M P)^+ c`` (Algorithm 4.3 with the corrected (11)).  It is computed to 50 or
100 digits from *float64* solves: every residual is exact (python-flint ``fmpz_mat`` products of
the integer-scaled data; the iterate is a binary rational), every correction is a float64 solve.

Which system is refined (the minimal-norm property must survive rounding)
    Refining ``z`` itself, ``z += S(c - M z)`` with a float64 solver ``S ~ M^+``, would converge to
    *a* solution whose null-space part is the first solve's rounding (``~1e-13``) forever, and an
    inconsistent system would stall at ``S``'s error on the least-squares residual ``r* = c - M z*``
    (LSQR's error is relative to ``|r*|``, not to what is left to correct).  So:

    * the iterate is ``z = M^T w`` (general) or ``z = P M^T w`` (Hermitian), computed *exactly*:
      it lies in the row space of the (restricted) operator, which is the minimal-norm condition;
      ``w`` (m x p, the size of C) is what is refined.  This is the Gram system of the second kind
      ``M M^T w = c`` (its least-squares form ``M^T M M^T w = M^T c`` when M is not onto).
    * the correction is computed from the exact *gradient* ``h = M^T (c - M z)`` (``P M^T (.)``
      Hermitian), which kills ``r*`` exactly; ``dz = (M^T M)^+ h`` and ``dw = (M^T)^+ dz``.
      When M is onto (the float64 structured solver reports the standard parts onto: the
      system is consistent), ``(M^T M)^+ h = M^+ r`` and one solve is saved.

The exact state, updated by linearity
    Each float64 correction ``dw`` is rounded to 60 bits relative to its own largest entry
    (``dW``, integers below 2^60; the rounding is one more error the next step corrects) and
    ``dz = M^T dW`` (``P M^T dW``), ``z += dz``, ``r -= M dz`` are exact.  So ``z = M^T W`` and
    ``r = c - M z`` hold exactly at every step without recomputing them from ``W``: the products
    are with the small integers of ``dW`` and ``dz``, and the integers of ``r`` stay small
    because ``r`` is (its denominator grows, its numerators do not).  The gradient ``M^T r`` is
    computed only where it is used: every step of the least-squares paths, and on the onto path
    only once the corrections say the digits are reached (the convergence test).  Float64 data
    are read exactly from their mantissas and exponents (no rational conversion per entry), and
    the mp output is rounded once from ``mantissa 2^-k``.

Float64 corrections (module :mod:`numeric.axyb_structured` and :mod:`numeric.dqsys_structured`,
called, not copied)
    * general: ``M^+`` is :func:`numeric.axyb_structured.solve_axyb_structured`; ``(M^T)^+`` is a
      least-squares problem of the form ``A' W = B', W C' = D'`` (``M^T w = (J A^H J w, -J (J w) B^H)``
      with ``J`` the swap of the standard and dual parts), solved by
      :func:`numeric.dqsys_structured.solve_dqsys_structured`.  ``dz = M^+ (M^T)^+ h``.  Both at
      tolerance :data:`INNER_TOL` (4 eps): 13-14 digits per step, 50 digits in 4 corrections.
    * Hermitian, generic (``B_st`` invertible, the eigenvalues of ``B_st^H A_st`` off the real axis:
      the problem has full column rank): ``dz = (P M^T M P)^{-1} h`` by float64 conjugate gradients
      right-preconditioned by the eigenbasis least-squares solver ``T ~ M^+`` of
      :class:`numeric.axyb_structured.HermitianEigen` (built once; ``T^T F^T F T`` is nearly a
      projector, so 2 CG iterations per step; one solve per step, no transposed solve).  ``z`` is
      refined directly: with full column rank the least-squares solution is unique, so it is the
      minimal-norm one.  11-12 digits per step at n = 16 to 64.
    * Hermitian otherwise, ``8n^2 - 4n <= DENSE_HERMITIAN_MAX`` coordinates (and whenever
      ``dense=True``): the float64 real system in an
      orthonormal basis of the Hermitian pairs, ``N``, and a Cholesky factorization of ``G = N^T N``
      when its pivots are well inside full rank (cond(G) below about 1e10), else the
      eigendecomposition with small eigenvalues cut (rank-deficient problems keep their minimal
      norm through ``w``).  ``dw = N G^+ G^+ (Q^T h)``, so that ``P M^T dw = G^+ h``.  About 8 digits
      per step (the normal equations square the condition number), each step a few BLAS calls.
    * Hermitian otherwise, larger: the same CG unpreconditioned, in the SVD coordinates of
      :class:`numeric.axyb_structured.HermitianStructured` (full column rank assumed; a
      rank-deficient large problem reports that it did not converge).  As slow as the
      unpreconditioned Hermitian solver (about 11 500 CG iterations per step at n = 16).

Stopping and honesty
    The correction of step k estimates the error left before it; with the contraction
    ``q = |dz_k| / |dz_(k-1)|`` the error after step k is about ``|dz_k| q / (1 - q)``, times 10
    for margin.  ``converged`` is True only when that estimate is below ``10^-digits`` (relative
    to the largest entry) *and* the exact relative gradient ``|M^T r| / (|M|_F |r|)`` is below
    ``10^-digits``; a capped run (``max_steps``), a stalled contraction (``q > 0.5``) or a
    non-converged inner solve says so in ``reason``.

Certified enclosure (:func:`enclose_refined`)
    General problem, ``A_st`` or ``B_st`` square and invertible: ``C -> (A^-1 C, 0)`` (or
    ``(0, -C B^-1)``) is a right inverse of M, so M is onto and ``|M^+|_2 <= |A^-1|`` (``M^+`` is the
    minimal-norm right inverse).  With ``A^-1 = A0^-1 - A0^-1 A1 A0^-1 eps``,
    ``|A^-1| <= a + a^2 |A1|_F`` and ``a = |A0^-1|_2 <= |T|_F / (1 - |I - A0 T|_F)`` for a float64
    approximate inverse T (Neumann series).  As ``z~ = M^T w~`` is in the row space exactly,
    ``z* - z~ = M^+ (c - M z~)``: every entry lies within ``|M^+| |c - M z~|_2`` of ``z~``.
    Hermitian problem, small: ``|G^-1|_2 <= |G^-1|_inf <= |T|_inf / (1 - |I - T G|_inf)`` for the
    Gram matrix ``G = N^T N`` in the 0/+-1 coordinates of the Hermitian pairs (arb), and
    ``|t* - t~| <= |G^-1| sqrt(2) |P M^T (c - M z~)|_F``.  Every norm is bounded in arb from exact
    data; the balls are the refined midpoints widened by that bound.  Otherwise there is no
    enclosure, and ``reason`` says why.

>>> import numpy as np
>>> from dqverify.numeric import EXACT, DQMatrix
>>> rng = np.random.default_rng(3)
>>> A, B, C = (DQMatrix.random_integer(2, 2, rng, EXACT, bound=3) for _ in range(3))
>>> result = refine_axyb(A, B, C, digits=40)
>>> result.converged, result.digits_estimate >= 40
(True, True)
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import flint
import numpy as np

from dqverify.conventions import CONJUGATION_SIGNS_Q, QUATERNION_TABLE
from .matrices import DQMatrix, QMatrix
from .tiers import EXACT, FLOAT64, ball_tier, mp_tier

__all__ = ["RefinedAXYB", "Enclosure", "refine_axyb", "enclose_refined", "DENSE_HERMITIAN_MAX"]

#: Largest number of Hermitian-pair coordinates (8n^2 - 4n) for the dense float64 corrections
#: (n = 16: 1984; the eigendecomposition then takes a few seconds).
DENSE_HERMITIAN_MAX = 2000
#: Tolerance of the float64 inner solves unless ``tol`` is given.
INNER_TOL = 4 * 2.0 ** -52
#: Largest Gram size (8n^2 - 4n) for the dense certified Hermitian enclosure (arb products).
CERTIFY_HERMITIAN_MAX = 300


# --- exact integer-scaled dual quaternion matrices ------------------------------------------------

class _Exact:
    """``parts / den``: eight ``fmpz_mat`` (standard part 0..3, dual part 4..7) over one Python int."""

    __slots__ = ("parts", "den", "shape")

    def __init__(self, parts: list, den: int, shape: tuple[int, int]):
        self.parts, self.den, self.shape = parts, int(den), shape

    @classmethod
    def of(cls, M: DQMatrix) -> "_Exact":
        if M.tier.native:
            return cls.of_floats(np.asarray(M.data, dtype=np.float64))
        values = [EXACT.scalar(v) for v in M.to_tier(EXACT).data.flat]
        d = 1
        for v in values:
            q = int(v.q)
            d = d * q // math.gcd(d, q)
        ints = np.array([int(v.p) * (d // int(v.q)) for v in values], dtype=object).reshape(M.data.shape)
        return cls._from_ints(ints, d)

    @classmethod
    def of_floats(cls, values: np.ndarray) -> "_Exact":
        """The float64 array (8, r, c) exactly (every double is ``mantissa 2^e``), over one power of two."""
        if not np.all(np.isfinite(values)):
            raise ValueError("the input has entries that are not finite numbers")
        frac, expo = np.frexp(values)
        mant = np.ldexp(frac, 53).astype(np.int64)            # exact: |frac| < 1 has 53 bits
        expo = expo.astype(np.int64) - 53
        nonzero = mant != 0
        shift0 = int(-expo[nonzero].min()) if nonzero.any() else 0
        shift0 = max(shift0, 0)
        shifts = np.where(nonzero, expo + shift0, 0).ravel().tolist()
        ints = np.array([m << s for m, s in zip(mant.ravel().tolist(), shifts)], dtype=object)
        return cls._from_ints(ints.reshape(values.shape), 1 << shift0)

    @classmethod
    def rounded(cls, values: np.ndarray, bits: int = 60) -> "_Exact":
        """``values`` (8, r, c float64) rounded to multiples of ``2^(e - bits)``, ``2^e > max|values|``:
        a relative rounding of at most ``2^-bits``, with integers below ``2^bits`` (int64)."""
        top = float(np.max(np.abs(values))) if values.size else 0.0
        if top == 0.0:
            return cls.zeros(values.shape[1], values.shape[2])
        E = bits - math.frexp(top)[1]
        ints = np.rint(np.ldexp(values, E)).astype(np.int64)
        if E >= 0:
            return cls._from_ints(ints, 1 << E)
        scale = 1 << -E
        return cls._from_ints(np.array([v * scale for v in ints.ravel().tolist()], dtype=object).reshape(ints.shape), 1)

    @classmethod
    def _from_ints(cls, ints: np.ndarray, den: int) -> "_Exact":
        _, r, c = ints.shape
        return cls([flint.fmpz_mat(r, c, [int(x) for x in ints[k].ravel().tolist()]) for k in range(8)], den, (r, c))

    @classmethod
    def zeros(cls, r: int, c: int) -> "_Exact":
        return cls([flint.fmpz_mat(r, c) for _ in range(8)], 1, (r, c))

    def _with(self, parts, den):
        return _Exact(parts, den, (parts[0].nrows(), parts[0].ncols()))

    def rescaled(self, den: int) -> list:
        factor = den // self.den
        return [p * factor for p in self.parts] if factor != 1 else list(self.parts)

    def __add__(self, other: "_Exact") -> "_Exact":
        L = self.den * other.den // math.gcd(self.den, other.den)
        return self._with([a + b for a, b in zip(self.rescaled(L), other.rescaled(L))], L)

    def __neg__(self) -> "_Exact":
        return self._with([-p for p in self.parts], self.den)

    def __sub__(self, other: "_Exact") -> "_Exact":
        return self + (-other)

    def __matmul__(self, other: "_Exact") -> "_Exact":
        s0, s1 = _qprod(self.parts[:4], other.parts[:4]), _qprod(self.parts[:4], other.parts[4:])
        s2 = _qprod(self.parts[4:], other.parts[:4])
        return self._with(s0 + [a + b for a, b in zip(s1, s2)], self.den * other.den)

    @property
    def H(self) -> "_Exact":
        signs = CONJUGATION_SIGNS_Q + CONJUGATION_SIGNS_Q
        return self._with([p.transpose() if s > 0 else -p.transpose() for p, s in zip(self.parts, signs)], self.den)

    @property
    def J(self) -> "_Exact":
        """Swap the standard and dual parts (the real inner product pairs them, see ``adjoint``)."""
        return self._with(self.parts[4:] + self.parts[:4], self.den)

    def herm(self) -> "_Exact":
        """``(X + X^H) / 2`` exactly."""
        t = self + self.H
        return self._with(t.parts, t.den * 2)

    def ints(self) -> np.ndarray:
        r, c = self.shape
        return np.array([[int(x) for x in p.entries()] for p in self.parts], dtype=object).reshape(8, r, c)

    def floats(self) -> tuple[np.ndarray, int]:
        """``(F, e)`` with ``F * 2^e`` the value correctly rounded, ``max|F|`` about 1 (no underflow)."""
        ints = self.ints()
        top = max((abs(int(x)) for x in ints.flat), default=0)
        if top == 0:
            return np.zeros(ints.shape), 0
        e = top.bit_length() - self.den.bit_length()
        num, den = (1, 1 << e) if e >= 0 else (1 << -e, 1)
        scaled = np.array([int(x) * num / (self.den * den) for x in ints.flat], dtype=np.float64)
        return scaled.reshape(ints.shape), e

    def float64(self) -> np.ndarray:
        """The value in float64, within 2^-60 of the largest entry (truncated, not correctly rounded:
        it feeds a float64 correction).  Over a power of two the integers are shifted to int64,
        without a rational division per entry."""
        if self.den & (self.den - 1):
            F, e = self.floats()
            return np.ldexp(F, e)
        values = [int(x) for p in self.parts for x in p.entries()]
        top = max((abs(v) for v in values), default=0)
        shift = max(top.bit_length() - 62, 0)
        scaled = np.array([v >> shift for v in values] if shift else values, dtype=np.int64).astype(np.float64)
        return np.ldexp(scaled, shift - (self.den.bit_length() - 1)).reshape((8,) + self.shape)

    def norm_squared(self) -> flint.fmpq:
        total = sum((sum(int(x) ** 2 for x in p.entries()) for p in self.parts), 0)
        return flint.fmpq(total, self.den * self.den)

    def is_zero(self) -> bool:
        return all(p.is_zero() for p in self.parts)

    def to_tier(self, tier) -> DQMatrix:
        """The value in a floating tier, each entry rounded once by the tier (a power-of-two
        denominator goes straight to ``mantissa 2^-k``; otherwise through the exact tier)."""
        ctx = getattr(tier, "ctx", None)
        if ctx is None or self.den & (self.den - 1):
            return self.dq().to_tier(tier)
        k = self.den.bit_length() - 1
        values = [ctx.mpf((int(x), -k)) for p in self.parts for x in p.entries()]
        return DQMatrix(np.array(values, dtype=object).reshape((8,) + self.shape), tier)

    def dq(self) -> DQMatrix:
        ints = self.ints()
        return DQMatrix(np.vectorize(lambda x: flint.fmpq(int(x), self.den), otypes=[object])(ints), EXACT)


def _qprod(a: list, b: list) -> list:
    """Quaternion product of component lists, driven by QUATERNION_TABLE (e_a e_b = sign e_c)."""
    out: list = [None] * 4
    for i in range(4):
        for j in range(4):
            sign, c = QUATERNION_TABLE[i][j]
            term = a[i] * b[j]
            term = term if sign > 0 else -term
            out[c] = term if out[c] is None else out[c] + term
    return out


class _Operator:
    """``M (X, Y) = A X - Y B`` and its adjoint ``M^T w = (J A^H J w, -J (J w) B^H)`` (exact)."""

    def __init__(self, A: DQMatrix, B: DQMatrix, hermitian: bool):
        self.A, self.B = _Exact.of(A), _Exact.of(B)
        self.AH, self.BH = self.A.H, self.B.H
        self.hermitian = hermitian

    def apply(self, X: _Exact, Y: _Exact) -> _Exact:
        return self.A @ X - Y @ self.B

    def adjoint(self, w: _Exact) -> tuple[_Exact, _Exact]:
        v = w.J
        X, Y = (self.AH @ v).J, -((v @ self.BH).J)
        if self.hermitian:
            X, Y = X.herm(), Y.herm()
        return X, Y


# --- float64 corrections ---------------------------------------------------------------------------

def _scaled(values: np.ndarray) -> tuple[np.ndarray, int]:
    top = float(np.max(np.abs(values))) if values.size else 0.0
    if top == 0.0:
        return values, 0
    e = math.frexp(top)[1]
    return np.ldexp(values, -e), e


def _swap(data: np.ndarray) -> np.ndarray:
    return np.concatenate([data[4:], data[:4]])


class _Inner:
    """Float64 solves for the corrections; records inner iterations and inner convergence."""

    def __init__(self, A64: DQMatrix, B64: DQMatrix, hermitian: bool, tol: float | None):
        self.A64, self.B64, self.hermitian, self.tol = A64, B64, hermitian, tol
        self.iterations: list[int] = []
        self.failures: list[str] = []
        self.onto: bool | None = None

    def forward(self, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``M^+ R`` (structured float64 solver), R an (8, m, p) array."""
        from .axyb_structured import solve_axyb_structured

        Rs, e = _scaled(R)
        s = solve_axyb_structured(self.A64, self.B64, DQMatrix(Rs, FLOAT64), hermitian=self.hermitian, tol=self.tol)
        self.iterations.append(int(s.details.get("iterations", 0)))
        if not s.details.get("converged", True):
            self.failures.append(f"structured solve: {s.details.get('stop_reason', 'not converged')}")
        return np.ldexp(np.asarray(s.X.data, dtype=np.float64), e), np.ldexp(np.asarray(s.Y.data, dtype=np.float64), e)

    def transposed(self, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """A least-squares solution of ``M^T w = (X, Y)`` (the dqsys structured solver, general problem)."""
        scale = max(float(np.max(np.abs(X))) if X.size else 0.0, float(np.max(np.abs(Y))) if Y.size else 0.0)
        if scale == 0.0:
            return np.zeros((8, self.A64.shape[0], self.B64.shape[1]))
        e = math.frexp(scale)[1]
        X, Y = np.ldexp(X, -e), np.ldexp(Y, -e)
        if self.hermitian:
            raise ValueError("the Hermitian corrections do not use the transposed solve (see _HermitianNormal)")
        else:
            from .dqsys_structured import solve_dqsys_structured

            s = solve_dqsys_structured(self.A64.H, DQMatrix(_swap(X), FLOAT64), self.B64.H,
                                       DQMatrix(-_swap(Y), FLOAT64), tol=self.tol)
            self.iterations.append(int(s.details.get("iterations", 0)))
            if not s.details.get("converged", True):
                self.failures.append(f"transposed (dqsys) solve: {s.details.get('stop_reason', 'not converged')}")
            w = _swap(np.asarray(s.X.data, dtype=np.float64))
        return np.ldexp(w, e)

def _herm64(Z: np.ndarray) -> np.ndarray:
    signs = np.array(CONJUGATION_SIGNS_Q + CONJUGATION_SIGNS_Q, dtype=np.float64).reshape(8, 1, 1)
    return 0.5 * (Z + np.transpose(Z, (0, 2, 1)) * signs)


class _DenseHermitian:
    """Float64 real system of the Hermitian problem in an orthonormal basis of the Hermitian pairs."""

    def __init__(self, A64: DQMatrix, B64: DQMatrix):
        from .axyb import coefficient_matrix, hermitian_basis_matrix

        n = A64.shape[0]
        H = np.asarray(hermitian_basis_matrix(n, FLOAT64), dtype=np.float64)
        Ho = H / np.sqrt((H * H).sum(axis=0))
        self.Ho, self.size, self.k = Ho, 8 * n * n, H.shape[1]
        M = np.asarray(coefficient_matrix(A64, B64, "corrected"), dtype=np.float64)
        from scipy.sparse import csc_matrix

        Hs = self.Hs = csc_matrix(Ho)                     # at most two nonzeros per column
        self.N = np.hstack([(Hs.T @ M[:, :self.size].T).T, (Hs.T @ M[:, self.size:].T).T])
        self.shape_c = (8, A64.shape[0], B64.shape[1])
        G = self.N.T @ self.N
        self.cholesky = None
        if G.size:
            from scipy.linalg import cho_factor

            try:
                factor = cho_factor(G, lower=False, check_finite=False)
                d = np.abs(np.diag(factor[0]))
                # well inside full rank (cond(G) below about 1e10): Cholesky, 6x cheaper than eigh
                if d.min() > 1e-5 * d.max():
                    self.cholesky = factor
            except np.linalg.LinAlgError:
                pass
        if self.cholesky is not None:
            self.rank, self.factorization = G.shape[0], "Cholesky"
            return
        lam, V = np.linalg.eigh(G)
        keep = lam > max(lam.max(initial=0.0), 1e-300) * 64 * lam.size * FLOAT64.eps
        self.lam, self.V, self.keep = lam, V, keep
        self.rank, self.factorization = int(keep.sum()), "eigendecomposition"

    def correction(self, hX: np.ndarray, hY: np.ndarray) -> np.ndarray:
        """``dw`` with ``P M^T dw = (N^T N)^+ h`` for the Hermitian gradient pair h."""
        g = np.concatenate([self.Hs.T @ hX.ravel(), self.Hs.T @ hY.ravel()])
        if self.cholesky is not None:
            from scipy.linalg import cho_solve

            coef = cho_solve(self.cholesky, cho_solve(self.cholesky, g, check_finite=False), check_finite=False)
            return (self.N @ coef).reshape(self.shape_c)
        coef = self.V.T @ g
        coef = np.where(self.keep, coef / np.where(self.keep, self.lam, 1.0) ** 2, 0.0)
        return (self.N @ (self.V @ coef)).reshape(self.shape_c)


def _qherm64(Q: np.ndarray) -> np.ndarray:
    signs = np.array(CONJUGATION_SIGNS_Q, dtype=np.float64).reshape(4, 1, 1)
    return 0.5 * (Q + np.transpose(Q, (0, 2, 1)) * signs)


def _eigen_preconditioner(A64: DQMatrix, B64: DQMatrix):
    """``(E, "")`` with ``E`` the eigenbasis least-squares solver of the Hermitian problem
    (:class:`numeric.axyb_structured.HermitianEigen`, ``E.T ~ M^+``), or ``(None, why not)``: it
    needs an invertible B_st and a well-separated spectrum of ``B_st^H A_st`` (full column rank),
    and its coordinates must be the ones this module assumes (checked once on a test pair)."""
    from . import axyb_structured

    cls = getattr(axyb_structured, "HermitianEigen", None)
    if cls is None:
        return None, "no eigenbasis solver in numeric.axyb_structured"
    try:
        E = cls(A64, B64)
    except Exception as exc:                   # its own "not applicable" (singular B_st, close eigenvalues)
        return None, f"eigenbasis solver not applicable: {exc}"
    missing = [name for name in ("apply", "apply_adjoint", "T", "T_adjoint", "rhs", "unknowns")
               if not callable(getattr(E, name, None))]
    if missing:
        return None, f"eigenbasis solver without {', '.join(missing)}"
    n = A64.shape[0]
    probe = np.cos(np.arange(8 * n * n, dtype=np.float64)).reshape(8, n, n)
    X, Y = _herm64(probe), _herm64(probe[::-1])
    try:
        back = E.unknowns(_HermitianNormal.to_eigen(E, X, Y))
        same = (np.allclose(np.asarray(back[0].data, dtype=np.float64), X, atol=1e-12)
                and np.allclose(np.asarray(back[1].data, dtype=np.float64), Y, atol=1e-12))
    except (ValueError, TypeError, IndexError) as exc:
        return None, f"eigenbasis solver: unexpected coordinates ({exc})"
    if not same:
        return None, "eigenbasis solver: unexpected coordinates (layout check failed)"
    return E, ""


class _HermitianNormal:
    """``(P M^T M P)^{-1} h`` for a Hermitian gradient pair h, float64, by conjugate gradients on
    the Hermitian normal equations (built once, reused by every step).  One solve per step, from
    the exact gradient, so an inconsistent problem converges too (no least-squares residual
    enters the float64 solve).

    * Preconditioned (the generic case): with the eigenbasis least-squares solver
      ``T ~ M^+`` of :class:`numeric.axyb_structured.HermitianEigen` as a right factor, CG runs on
      ``T^T F^T F T y = T^T h`` and ``dz = T y``.  For ``T = M^+`` exactly, ``T^T F^T F T`` is the
      orthogonal projector onto the range of M and ``T T^T = (M^T M)^{-1}``, so CG needs one or two
      iterations (measured: 2 at n = 8 to 64, true relative residual 1e-14 to 2e-12).  T maps
      onto the Hermitian pairs, so ``T^T`` is injective and ``T^T (G dz - h) = 0`` gives ``G dz = h``.
    * Otherwise (B_st singular, close eigenvalues of ``B_st^H A_st``): plain CG in the SVD
      coordinates of :class:`numeric.axyb_structured.HermitianStructured` (the condition number of
      M squared: about 11 500 iterations at n = 16).
    """

    def __init__(self, A64: DQMatrix, B64: DQMatrix, tol: float | None, maxiter: int = 40000):
        n = self.n = A64.shape[0]
        self.E, self.not_preconditioned = _eigen_preconditioner(A64, B64)
        self.tol = tol or (1e-14 if self.E is not None else 1e-13)
        self.maxiter = 200 if self.E is not None else maxiter
        self.last_iterations, self.last_failure = 0, ""
        if self.E is not None:
            return
        from .axyb_structured import HermitianStructured

        self.H = HermitianStructured(A64, B64, DQMatrix(np.zeros((8, n, n)), FLOAT64))
        conj = np.array(CONJUGATION_SIGNS_Q, dtype=np.float64).reshape(4, 1, 1)
        self.VA, self.UB = np.asarray(self.H.VA, dtype=np.float64), np.asarray(self.H.UB, dtype=np.float64)
        self.VAh, self.UBh = np.transpose(self.VA, (0, 2, 1)) * conj, np.transpose(self.UB, (0, 2, 1)) * conj

    @property
    def preconditioned(self) -> bool:
        return self.E is not None

    @staticmethod
    def to_eigen(E, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """The pair (X, Y) in the unknowns of ``E`` (``E.rhs`` lays out one DQ matrix as its
        standard and dual parts; the unknowns are X's two parts then Y's)."""
        return np.concatenate([E.rhs(DQMatrix(X, FLOAT64)), E.rhs(DQMatrix(Y, FLOAT64))])

    @staticmethod
    def _sandwich(L: np.ndarray, Q: np.ndarray, R: np.ndarray) -> np.ndarray:
        return (QMatrix(L, FLOAT64) @ QMatrix(Q, FLOAT64) @ QMatrix(R, FLOAT64)).data

    def solve(self, hX: np.ndarray, hY: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = self.n
        self.last_iterations, self.last_failure = 0, ""
        scale = max(float(np.max(np.abs(hX), initial=0.0)), float(np.max(np.abs(hY), initial=0.0)))
        if scale == 0.0:
            return np.zeros((8, n, n)), np.zeros((8, n, n))
        hX, hY = _herm64(hX / scale), _herm64(hY / scale)
        if self.E is not None:
            E = self.E
            K = lambda v: E.T_adjoint(E.apply_adjoint(E.apply(E.T(v))))
            y, iterations, rel, breakdown = _cg(K, E.T_adjoint(self.to_eigen(E, hX, hY)), self.tol, self.maxiter)
            X, Y = E.unknowns(E.T(y) * scale)
        else:
            sw, H = self._sandwich, self.H
            parts = [sw(self.VAh, hX[:4], self.VA), sw(self.VAh, hX[4:], self.VA),
                     sw(self.UBh, hY[:4], self.UB), sw(self.UBh, hY[4:], self.UB)]
            b = np.concatenate([_qherm64(np.asarray(q, dtype=np.float64)).ravel() for q in parts])
            y, iterations, rel, breakdown = _cg(lambda v: H.apply_adjoint(H.apply(v)), b, self.tol, self.maxiter)
            X, Y = H.unknowns(y * scale)
        self.last_iterations = iterations
        if rel > self.tol and not (breakdown and rel <= 1e-10):
            self.last_failure = (f"CG on the Hermitian normal equations: relative residual {rel:.1e} "
                                 f"after {iterations} iterations" + (" (breakdown)" if breakdown else ""))
        return np.asarray(X.data, dtype=np.float64), np.asarray(Y.data, dtype=np.float64)


def _cg(K, b: np.ndarray, tol: float, maxiter: int) -> tuple[np.ndarray, int, float, bool]:
    """Conjugate gradients for ``K y = b``, K symmetric positive semidefinite and b in its range
    (up to rounding): ``(y, iterations, |b - K y| / |b|, breakdown)`` with the recursive residual.

    A semidefinite K (the preconditioned Hermitian normal equations are a projector on their
    range) leaves a rounding-level residual in its null space; once the search direction lies
    there (curvature below ``1e-12`` of the first one) the iteration stops *before* the step,
    with ``breakdown`` True: that part of y is annihilated by what follows (``T y``), and a step
    of size 1/curvature along it would only add noise."""
    y, r = np.zeros_like(b), b.copy()
    d, rr = r.copy(), float(r @ r)
    bb = rr
    stop = tol * tol * bb
    iterations, first, breakdown = 0, None, False
    while rr > stop and iterations < maxiter:
        Kd = K(d)
        dd = float(d @ d)
        curvature = float(d @ Kd) / dd if dd > 0 else 0.0
        first = curvature if first is None else first
        if not curvature > 1e-12 * first:
            breakdown = True
            break
        iterations += 1
        alpha = rr / (curvature * dd)
        y += alpha * d
        r -= alpha * Kd
        rr_new = float(r @ r)
        d = r + (rr_new / rr) * d
        rr = rr_new
    return y, iterations, math.sqrt(rr / bb) if bb > 0 else 0.0, breakdown


# --- the result ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Enclosure:
    """A certified enclosure of the exact minimal-norm solution: balls around the refined (X, Y).

    ``radius`` bounds ``|z* - z~|_2`` (all real components of X and Y together), so it bounds every
    entry; ``X`` and ``Y`` are ball-tier DQ matrices whose balls contain the exact solution.
    """

    X: DQMatrix
    Y: DQMatrix
    radius: float
    method: str
    bounds: dict = field(default_factory=dict)


@dataclass(frozen=True)
class RefinedAXYB:
    """Result of :func:`refine_axyb`.

    ``X``, ``Y``: the refined solution in ``mp_tier(digits)``; ``X_exact``, ``Y_exact``: the same
    iterate as exact binary rationals (EXACT tier).  ``digits_estimate``: decimal digits the
    contraction of the corrections says are correct (relative to the largest entry);
    ``converged``: both that estimate and the exact relative gradient reached ``digits``;
    ``reason``: why it stopped.  ``iterations``: refinement steps; ``inner_iterations``: the
    float64 solver iterations of every inner solve.  ``residual``: ``|AX - YB - C|_{F^R}``, and
    ``gradient``: ``|M^T r|_2 / (|M|_F |c|_2)`` (``|M|_F`` estimated from the norms of A and B; 0
    when ``r = 0``), computed exactly and rounded to float: the optimality of a least-squares
    solution, small for consistent and inconsistent problems alike.  ``enclosure``: an :class:`Enclosure` when asked for and available, with
    ``enclosure_reason`` otherwise.
    """

    X: DQMatrix
    Y: DQMatrix
    X_exact: DQMatrix
    Y_exact: DQMatrix
    hermitian: bool
    digits: int
    digits_estimate: float
    converged: bool
    reason: str
    iterations: int
    inner_iterations: tuple
    residual: float
    gradient: float
    history: tuple
    method: str
    seconds: float
    enclosure: Enclosure | None = None
    enclosure_reason: str = ""
    details: dict = field(default_factory=dict)


# --- the refinement --------------------------------------------------------------------------------

def _check(A: DQMatrix, B: DQMatrix, C: DQMatrix, hermitian: bool, digits: int) -> None:
    from .axyb import _check_sizes

    _check_sizes(A, B, C)
    if hermitian and not (A.shape[0] == A.shape[1] == B.shape[1]):
        raise ValueError(f"the Hermitian problem needs square A, B, C of one size; got A {A.shape}, B {B.shape}")
    if not (1 <= int(digits) <= 10000):
        raise ValueError(f"digits must be between 1 and 10000, got {digits}")


def _sqrt_up(value: flint.fmpq) -> float:
    """A float not below ``sqrt(value)`` (arb, then the upper endpoint)."""
    with flint.ctx.workprec(128):
        ball = flint.arb(value).sqrt()
        return float((ball.mid() + ball.rad()).mid()) * (1 + 2 ** -50)


def _ratio_float(num: flint.fmpq, den: flint.fmpq) -> float:
    if num == 0:
        return 0.0
    with flint.ctx.workprec(64):
        return float((flint.arb(num) / flint.arb(den)).sqrt().mid())


def refine_axyb(A: DQMatrix, B: DQMatrix, C: DQMatrix, *, hermitian: bool = False, digits: int = 50,
                max_steps: int | None = None, tol: float | None = None, enclose: bool = False,
                dense: bool | None = None) -> RefinedAXYB:
    """The minimal F^R-norm (least-squares) solution of AX - YB = C to ``digits`` decimal digits.

    General problem: Theorem 3.5 / Algorithm 4.1 (7) with the corrected signs; ``hermitian=True``:
    Algorithm 4.3 with the corrected (11), ``z = (M P)^+ c``.  A, B, C in any tier; they are read
    exactly (floats and mp numbers are binary rationals).  ``max_steps`` caps the refinement
    (default ``digits / 8 + 8``); ``tol`` is passed to the float64 inner solvers; ``enclose=True``
    adds a certified :class:`Enclosure` (:func:`enclose_refined`); ``dense`` forces (True) or
    forbids (False) the dense Hermitian corrections (default: the preconditioned structured
    corrections when they apply, else dense up to :data:`DENSE_HERMITIAN_MAX` coordinates).
    The method is in the module notes.
    """
    _check(A, B, C, hermitian, digits)
    start = time.perf_counter()
    digits = int(digits)
    (m, n), (_, p) = A.shape, B.shape
    op = _Operator(A, B, hermitian)
    Ce = _Exact.of(C)
    A64, B64 = A.to_tier(FLOAT64), B.to_tier(FLOAT64)
    # inner tolerance 4 eps: the float64 solves then give 13-14 digits per step, so 50 digits take
    # 4 corrections instead of 5 (the default 64 eps of the structured solvers gives about 12.5)
    inner = _Inner(A64, B64, hermitian, tol if tol is not None else INNER_TOL)
    inner.onto = False if hermitian else _clearly_onto(A64, B64)
    coords = 8 * n * n - 4 * n
    normal_solver = None
    if hermitian and dense is not True:
        normal_solver = _HermitianNormal(A64, B64, tol)
    # Hermitian corrections: the preconditioned structured solve whenever it applies; else dense
    # (small problems, and every rank-deficient one it can hold), else plain CG
    use_dense = hermitian and (dense is True or (dense is None and not normal_solver.preconditioned
                                                 and coords <= DENSE_HERMITIAN_MAX))
    if use_dense:
        normal_solver = None
    dense_solver = _DenseHermitian(A64, B64) if use_dense else None
    w_form = not hermitian or use_dense                    # iterate w (z = M^T w); else z directly
    steps_cap = int(max_steps) if max_steps is not None else digits // 8 + 8
    wanted = 10.0 ** -digits
    norm_M = math.sqrt(float(np.sum(np.asarray(A64.data) ** 2)) * p + float(np.sum(np.asarray(B64.data) ** 2)) * m) * 2

    c2 = Ce.norm_squared() or flint.fmpq(1)
    # The exact state: z = (Zx, Zy) = M^T W (P M^T W Hermitian; W itself is never needed) and
    # R = C - M z, both updated by the exact images of each rounded correction (linearity keeps
    # them exact; the integers of R stay small because R is).
    Zx, Zy = _Exact.zeros(n, p), _Exact.zeros(m, n)
    R = Ce
    Z64x, Z64y = np.zeros((8, n, p)), np.zeros((8, m, n))     # float64 shadow of z, for the scale only
    history: list[float] = []
    converged, reason, estimate = False, f"refinement limit reached ({steps_cap} steps)", math.inf
    gradient_rel, gradient = math.inf, None                  # gradient: the exact (hX, hY) of the current R
    steps = 0

    def exact_gradient(with_norm: bool = True):
        hX, hY = op.adjoint(R)
        rel = _ratio_float(hX.norm_squared() + hY.norm_squared(), c2) / norm_M if with_norm else math.inf
        return (hX, hY), rel

    while True:
        if R.is_zero():
            converged, reason, estimate, gradient_rel, gradient = True, "the exact residual is zero", 0.0, 0.0, None
            break
        needs_gradient = hermitian or inner.onto is False
        testing = len(history) >= 2 and estimate <= wanted        # the convergence test needs its norm
        if needs_gradient or testing:
            gradient, gradient_rel = exact_gradient(with_norm=testing)
        if len(history) >= 2 and estimate <= wanted and gradient_rel <= wanted:
            converged, reason = True, f"corrections and the exact gradient below 1e-{digits}"
            break
        if steps >= steps_cap:
            break
        if len(history) >= 2 and history[-1] > 0 and history[-1] / max(history[-2], 1e-300) > 0.5:
            reason = (f"the refinement stalled: the corrections shrank by only "
                      f"{history[-1] / history[-2]:.2f} at step {steps}")
            break
        if dense_solver is not None:
            dw = dense_solver.correction(gradient[0].float64(), gradient[1].float64())
        elif hermitian:
            dz = normal_solver.solve(gradient[0].float64(), gradient[1].float64())
            inner.iterations.append(normal_solver.last_iterations)
            if normal_solver.last_failure:
                inner.failures.append(normal_solver.last_failure)
        else:
            if inner.onto is False:
                qX, qY = inner.forward(inner.transposed(gradient[0].float64(), gradient[1].float64()))
            else:
                qX, qY = inner.forward(R.float64())                # M onto: (M^T M)^+ h = M^+ r
            dw = inner.transposed(qX, qY)
        steps += 1
        if w_form:
            dW = _Exact.rounded(dw)
            dZx, dZy = op.adjoint(dW)
            dX64, dY64 = _adjoint64(A64, B64, dw, hermitian)
        else:
            dX64, dY64 = dz
            dZx, dZy = _Exact.rounded(dX64).herm(), _Exact.rounded(dY64).herm()
        Zx, Zy = Zx + dZx, Zy + dZy
        R = R - op.apply(dZx, dZy)
        gradient, gradient_rel = None, math.inf
        Z64x, Z64y = Z64x + dX64, Z64y + dY64
        size = max(float(np.max(np.abs(dX64), initial=0.0)), float(np.max(np.abs(dY64), initial=0.0)))
        scale = max(float(np.max(np.abs(Z64x), initial=0.0)), float(np.max(np.abs(Z64y), initial=0.0)), 1e-300)
        history.append(size / scale)
        if len(history) >= 2:
            q = history[-1] / max(history[-2], 1e-300)
            estimate = 10 * history[-1] * max(q, 2.0 ** -52) / (1 - min(q, 0.5))
    if not converged and not math.isfinite(gradient_rel) and not R.is_zero():
        gradient, gradient_rel = exact_gradient()
    if inner.failures and converged:
        reason += f" (inner solves: {inner.failures[0]}; {len(inner.failures)} did not converge)"
    if not converged and inner.failures:
        reason += f"; inner solves: {inner.failures[0]}"
    residual = _sqrt_up(R.norm_squared()) if not R.is_zero() else 0.0
    X_exact, Y_exact = Zx.dq(), Zy.dq()
    tier = mp_tier(digits)
    X_mp, Y_mp = Zx.to_tier(tier), Zy.to_tier(tier)
    estimate_digits = math.inf if estimate == 0 else (-math.log10(estimate) if math.isfinite(estimate) else 0.0)
    if dense_solver is not None:
        engine = (f"dense float64 corrections ({dense_solver.factorization} of the {2 * dense_solver.k}-coordinate "
                  f"Hermitian Gram matrix, rank {dense_solver.rank})")
    elif hermitian:
        engine = ("float64 conjugate gradients on the Hermitian normal equations (P M^T M P), from the exact "
                  "gradient, " + ("right-preconditioned by the eigenbasis least-squares solver T ~ M^+ "
                                  "(axyb_structured.HermitianEigen)" if normal_solver.preconditioned else
                                  f"unpreconditioned, in SVD coordinates ({normal_solver.not_preconditioned})"))
    else:
        engine = ("structured float64 solvers: M^+ (axyb_structured) and (M^T)^+ (dqsys_structured)"
                  + ("; M onto, corrections from r" if inner.onto else "; corrections from the exact gradient"))
    method = (f"iterative refinement of the {'Hermitian ' if hermitian else ''}minimal-norm least-squares "
              f"solution, iterate {'z = ' + ('P ' if hermitian else '') + 'M^T w' if w_form else 'z (Hermitian pairs)'}"
              f" (exact, flint), exact residuals and gradients; {engine}")
    result = RefinedAXYB(
        X=X_mp, Y=Y_mp, X_exact=X_exact, Y_exact=Y_exact,
        hermitian=hermitian, digits=digits, digits_estimate=estimate_digits, converged=converged,
        reason=reason, iterations=steps, inner_iterations=tuple(inner.iterations), residual=residual,
        gradient=gradient_rel, history=tuple(history), method=method, seconds=time.perf_counter() - start,
        details={"w_form": w_form, "onto": inner.onto, "dense": use_dense,
                 "inner_failures": list(inner.failures)})
    if enclose:
        enclosure, why = enclose_refined(A, B, C, result, _op=op)
        from dataclasses import replace
        result = replace(result, enclosure=enclosure, enclosure_reason=why,
                         seconds=time.perf_counter() - start)
    return result


def _clearly_onto(A64: DQMatrix, B64: DQMatrix) -> bool:
    """M is onto when every ``a_i^2 + b_j^2 > 0`` (a_i, b_j the singular values of A_st, B_st padded
    with zeros to m and p; the standard block of M is then onto, and so is M).  Decided in float64
    with a wide margin (``1e-8`` of the largest): a nearly singular case takes the gradient path,
    which is right for every M, only one solve slower."""
    from .qsvd import quaternion_svd

    (m, n), (_, p) = A64.shape, B64.shape
    a, b = np.zeros(m), np.zeros(p)
    a[:min(m, n)] = quaternion_svd(A64.standard)[1]
    b[:min(n, p)] = quaternion_svd(B64.standard)[1]
    lam = np.sqrt(a[:, None] ** 2 + b[None, :] ** 2)
    return bool(lam.size) and float(lam.min()) > 1e-8 * max(float(lam.max()), 1e-300)


def _adjoint64(A64: DQMatrix, B64: DQMatrix, w: np.ndarray, hermitian: bool) -> tuple[np.ndarray, np.ndarray]:
    from .axyb_structured import dual_adjoint_apply

    X, Y = dual_adjoint_apply(FLOAT64, np.asarray(A64.data), np.asarray(B64.data), w)
    return (_herm64(X), _herm64(Y)) if hermitian else (X, Y)


# --- certified enclosure ---------------------------------------------------------------------------

def _arb_up(x: Any) -> flint.arb:
    """An arb holding one number that is an upper bound of the ball ``x``."""
    return flint.arb(x.mid() + x.rad()) if isinstance(x, flint.arb) else flint.arb(x)


def _frob(parts: list, den: int) -> flint.arb:
    total = sum((sum(int(v) ** 2 for v in p.entries()) for p in parts), 0)
    return flint.arb(flint.fmpq(total, den * den)).sqrt()


def _inverse_norm_bound(Q: list, den: int, left: bool) -> flint.arb | None:
    """Upper bound of ``|Q^-1|_2`` for the square quaternion matrix ``Q = parts / den`` (None if the
    Neumann test fails): ``T`` a float64 inverse, ``|Q^-1| <= |T|_F / (1 - |I - Q T|_F)``."""
    from .qlinalg import quaternion_pinv

    n = Q[0].nrows()
    data = np.array([[int(v) for v in p.entries()] for p in Q], dtype=object).reshape(4, n, n)
    Q64 = QMatrix(np.vectorize(lambda v: int(v) / den, otypes=[float])(data).astype(np.float64), FLOAT64)
    T = np.asarray(quaternion_pinv(Q64).data, dtype=np.float64)
    if not np.all(np.isfinite(T)):
        return None
    bits = 60
    Te = [flint.fmpz_mat(n, n, [int(v) for v in np.rint(np.ldexp(T[c], bits)).astype(object).ravel()]) for c in range(4)]
    prod = _qprod(Q, Te) if left else _qprod(Te, Q)           # (Q T or T Q) * den * 2^bits
    scale = den << bits
    eye = flint.fmpz_mat(n, n)
    for i in range(n):
        eye[i, i] = scale
    defect = [eye - prod[0]] + [-prod[c] for c in range(1, 4)]
    theta = _arb_up(_frob(defect, scale))
    if not theta < 1:
        return None
    t_norm = _arb_up(_frob(Te, 1 << bits))
    return _arb_up(t_norm / (1 - theta))


def enclose_refined(A: DQMatrix, B: DQMatrix, C: DQMatrix, result: RefinedAXYB, *, _op=None, _W=None
                    ) -> tuple[Enclosure | None, str]:
    """A certified enclosure of the exact minimal-norm solution around ``result`` (module notes),
    or ``(None, reason)``."""
    with flint.ctx.workprec(128):
        return _enclose(A, B, C, result, _op, _W)


def _enclose(A, B, C, result, op, W):
    hermitian = result.hermitian
    op = op or _Operator(A, B, hermitian)
    Zx, Zy = _Exact.of(result.X_exact), _Exact.of(result.Y_exact)
    R = _Exact.of(C) - op.apply(Zx, Zy)
    rho = _arb_up(flint.arb(R.norm_squared()).sqrt())
    (m, n), (_, p) = A.shape, B.shape
    if not hermitian:
        if not result.details.get("w_form"):
            return None, "the iterate is not kept in the row space (no w)"
        bounds = {}
        if m == n:
            a = _inverse_norm_bound(op.A.parts[:4], op.A.den, left=True)
            if a is not None:
                bounds["A"] = _arb_up(a + a * a * _frob(op.A.parts[4:], op.A.den))
        if n == p:
            b = _inverse_norm_bound(op.B.parts[:4], op.B.den, left=False)
            if b is not None:
                bounds["B"] = _arb_up(b + b * b * _frob(op.B.parts[4:], op.B.den))
        if not bounds:
            return None, ("no certified right inverse: neither A_st nor B_st is square and certifiably invertible "
                          "(rank-deficient or rectangular standard parts; no enclosure is claimed)")
        which = min(bounds, key=lambda k: float(bounds[k].mid()))
        norm_pinv = bounds[which]
        radius = _arb_up(norm_pinv * rho)
        method = (f"|M^+|_2 <= |{which}^-1| (a right inverse of M from {which}^-1, Neumann bound on a float64 "
                  f"inverse of {which}_st) times |c - M z~|_2 (z~ = M^T w~ exactly)")
        info = {"pinv_norm_bound": float(norm_pinv.mid()), "residual_norm_bound": float(rho.mid())}
    else:
        coords = 8 * n * n - 4 * n
        if coords > CERTIFY_HERMITIAN_MAX:
            return None, (f"the dense Hermitian certificate is limited to {CERTIFY_HERMITIAN_MAX} coordinates "
                          f"(this problem has {coords})")
        bound = _hermitian_gram_inverse_bound(A, B)
        if bound is None:
            return None, "the Hermitian Gram matrix is not certifiably invertible (rank-deficient problem)"
        hX, hY = op.adjoint(R)
        grad = _arb_up(flint.arb(hX.norm_squared() + hY.norm_squared()).sqrt())
        radius = _arb_up(bound * flint.arb(2).sqrt() * grad)
        method = ("|G^-1|_inf bound (Neumann, arb) for the Gram matrix of the Hermitian pairs in 0/+-1 coordinates, "
                  "times sqrt(2) |P M^T (c - M z~)|_F")
        info = {"gram_inverse_bound": float(bound.mid()), "gradient_norm_bound": float(grad.mid())}
    prec = max(64, math.ceil((result.digits + 15) * math.log2(10)) + 32)
    rad = radius.mid() + radius.rad()
    Xb, Yb = _balls(result.X_exact, rad, prec), _balls(result.Y_exact, rad, prec)
    info["radius_arb"] = str(radius)
    return Enclosure(Xb, Yb, float(rad.mid()) * (1 + 2 ** -50) if rad != 0 else 0.0, method, info), ""


def _balls(M: DQMatrix, rad: flint.arb, prec: int) -> DQMatrix:
    tier = ball_tier(prec)
    with flint.ctx.workprec(prec):
        extra = flint.arb(0, rad) if rad != 0 else flint.arb(0)
        data = np.vectorize(lambda v: flint.arb(v) + extra, otypes=[object])(M.data)
    return DQMatrix(data, tier)


def _hermitian_gram_inverse_bound(A: DQMatrix, B: DQMatrix) -> flint.arb | None:
    """Upper bound of ``|G^-1|_2`` for ``G = N^T N``, ``N = [M_X H, M_Y H]`` (exact data, arb)."""
    from .axyb import coefficient_matrix, hermitian_basis_matrix

    n = A.shape[0]
    M = coefficient_matrix(A.to_tier(EXACT), B.to_tier(EXACT), "corrected")
    H = np.asarray(hermitian_basis_matrix(n, FLOAT64), dtype=np.float64)
    size = 8 * n * n
    rows = M.shape[0]
    Mq = flint.fmpq_mat(rows, 2 * size, [EXACT.scalar(v) for v in M.flat])
    k = H.shape[1]
    Hb = flint.fmpq_mat(2 * size, 2 * k)
    for col in range(k):
        for row in np.flatnonzero(H[:, col]):
            Hb[int(row), col] = int(H[row, col])
            Hb[size + int(row), k + col] = int(H[row, col])
    N = Mq * Hb
    G = N.transpose() * N
    g = G.nrows()
    G64 = np.array([[float(G[i, j]) for j in range(g)] for i in range(g)])
    try:
        T = np.linalg.inv(G64)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(T)):
        return None
    Ta = flint.arb_mat(g, g, [flint.arb(float(v)) for v in T.ravel()])
    defect = flint.arb_mat(g, g)
    prod = Ta * flint.arb_mat(G)
    for i in range(g):
        defect[i, i] = 1
    defect = defect - prod
    theta = _max_row_sum(defect)
    t_inf = _max_row_sum(Ta)
    if not theta < 1:
        return None
    return _arb_up(_arb_up(t_inf) / (1 - theta))


def _max_row_sum(M: flint.arb_mat) -> flint.arb:
    """An upper bound of ``|M|_inf`` (an exact arb point)."""
    best = flint.arb(0)
    for i in range(M.nrows()):
        total = flint.arb(0)
        for j in range(M.ncols()):
            total += abs(M[i, j])
        total = _arb_up(total)
        if float(total.mid()) > float(best.mid()) or total > best:
            best = total
    return best
