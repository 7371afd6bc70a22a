"""Eigenvalues of dual quaternion Hermitian matrices, paper sdqo Section 2.4 (Theorem 2.1, (12)-(14)).

For a Hermitian ``A^ = A + A_d eps`` (``A``, ``A_d`` quaternion Hermitian), Theorem 2.1 gives a
unitary ``U^`` and ``Sigma^ = U^^* A^ U^`` diagonal with dual number entries (13)

    ``lambda_1 + lambda_{1,1} eps, ..., lambda_1 + lambda_{1,k_1} eps, ..., lambda_r + lambda_{r,k_r} eps``,

``lambda_1 > ... > lambda_r`` the distinct right eigenvalues of ``A`` (multiplicities ``k_i``) and
``lambda_{i,1} >= ... >= lambda_{i,k_i}``.  :func:`hermitian_eig` computes it in the float64 or
mp tier:

1. **Standard part.**  The complex adjoint ``chi(A)`` (2n x 2n, Hermitian) is diagonalized.
   Its eigenvalues are those of ``A``, each twice.  Sorted descending, consecutive values
   within ``tol`` are grouped (the *tolerance policy*, below); a group of ``2 k_i`` complex
   eigenvalues is one quaternion eigenvalue ``lambda_i`` (their mean) of multiplicity ``k_i``.
   Each complex eigenvector ``(w1; w2)`` is the first column of ``chi(x)`` for the quaternion
   vector ``x = w1 - conj(w2) j``, and a quaternion-orthonormal basis ``U_i`` of the eigenspace
   is taken from the group's ``2 k_i`` vectors by pivoted Gram-Schmidt (right scalar
   coefficients, orthogonalized twice, against all earlier basis vectors too).
2. **Dual parts of the eigenvalues.**  (14) to first order reads
   ``(A - lambda_i I) u_d = u lambda_{i,j} - A_d u``; it is solvable iff
   ``U_i^* (u lambda_{i,j} - A_d u) = 0``, i.e. ``u = U_i v`` with ``v`` an eigenvector of the
   ``k_i x k_i`` compression ``U_i^* A_d U_i`` for the eigenvalue ``lambda_{i,j}``.  The
   compression is diagonalized by the same routine (its own tolerance), and ``U_i <- U_i V_i``.
3. **Dual parts of the eigenvectors.**  The minimal-norm solution of the first-order equation,
   orthogonal to the eigenspace of ``lambda_i``, is ``u_d = (A - lambda_i I)^+ (u lambda_{i,j} - A_d u)``
   with ``(A - lambda_i I)^+ = sum_{l != i} U_l U_l^* / (lambda_l - lambda_i)``.  In matrix form
   ``U_d = U K`` with ``K_ab = -(U^* A_d U)_ab / (lambda_a - lambda_b)`` across groups and
   ``K_ab = 0`` inside a group; ``K`` is skew-Hermitian, so ``U^ = U + U K eps`` is unitary
   (``U^^* U^ = I + (K + K^*) eps = I``).

Tolerance policy: two eigenvalues of ``chi`` count as equal when they differ by at most
``tol``; by default ``tol = n * sqrt(eps) * max(1, rho)`` with ``eps`` the tier's machine epsilon
(:attr:`numeric.tiers.Tier.eps`: ``2**-52``; ``mp``: ``ctx.eps``) and ``rho`` the largest ``|eigenvalue|`` (of ``A`` for the
standard part, of the compression for the dual parts).  Exactly repeated eigenvalues are split
by rounding only, ``O(n eps rho)``, far below ``tol``; genuinely distinct eigenvalues closer than
``tol`` are merged (then the dual parts are those of the merged group, correct to ``O(tol)``).
A group of odd complex size means the policy failed; ``ArithmeticError`` is raised.

:func:`exact_hermitian_instance` builds exact rational instances with known eigenvalues, and
:func:`perturbation_check` checks a decomposition independently: the eigenvalues of the
quaternion Hermitian ``A + t A_d`` are ``lambda_i + t lambda_{i,j} + O(t^2)``.

>>> import numpy as np
>>> from dqverify.numeric.tiers import FLOAT64
>>> A, expected = exact_hermitian_instance(np.random.default_rng(1), 3, (2, 1), [1, -2, 5],
...                                        standard_values=[3, -1])
>>> [str(v) for v in expected]
['3 + 1e', '3 + -2e', '-1 + 5e']
>>> eig = hermitian_eig(A, FLOAT64)
>>> max(abs(float(v.std - w.std)) + abs(float(v.dual - w.dual)) for v, w in zip(eig.values, expected)) < 1e-10
True
>>> eig.residual() < 1e-10 and eig.unitarity_residual() < 1e-12
True
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Sequence

import numpy as np

from .dual import DualNumber
from .matrices import DQMatrix, QMatrix
from .qlinalg import quaternion_pinv
from .tiers import EXACT, Tier, mp_tier, tier_by_name, to_fraction

__all__ = ["DQEig", "hermitian_eig", "exact_hermitian_instance", "perturbation_check",
           "quaternion_hermitian_eigvals"]


# --------------------------------------------------------------------------------------------
# tier helpers
# --------------------------------------------------------------------------------------------
def _resolve_tier(tier: Any) -> Tier:
    if isinstance(tier, str):
        tier = tier_by_name(tier)
    if not isinstance(tier, Tier):
        raise TypeError(f"expected a tier, got {type(tier).__name__}")
    if not tier.floating:
        raise ValueError(f"hermitian_eig runs in the float64 or mp tier, not {tier.describe()}")
    return tier


def _clean(tier: Tier, value: Any) -> Any:
    """The tier's own scalar: a plain ``float`` in float64 (numpy scalars otherwise leak into
    DualNumbers), the value itself in mp."""
    return tier.scalar(value)


def _chi_eigh(H: QMatrix) -> tuple[list[Any], list[QMatrix]]:
    """Eigenvalues (descending) of ``chi(H)`` and the matching eigenvectors as quaternion columns."""
    tier = H.tier
    n = H.shape[0]
    chi = H.complex_adjoint()
    if tier.native:
        values, vectors = np.linalg.eigh(chi)
        order = np.argsort(-values, kind="stable")
        out_values = [float(values[i]) for i in order]
        columns = []
        for i in order:
            w = vectors[:, i]
            x1, x2 = w[:n], -np.conj(w[n:])
            data = np.stack([x1.real, x1.imag, x2.real, x2.imag]).reshape(4, n, 1)
            columns.append(QMatrix(data, tier))
        return out_values, columns
    ctx = tier.ctx
    values, vectors = ctx.eighe(ctx.matrix(chi.tolist()))
    count = len(values)
    order = sorted(range(count), key=lambda i: -values[i])
    out_values = [ctx.mpf(values[i].real) if hasattr(values[i], "imag") else values[i] for i in order]
    columns = []
    for i in order:
        data = np.empty((4, n, 1), dtype=object)
        for r in range(n):
            z1 = ctx.mpc(vectors[r, i])
            z2 = -ctx.conj(ctx.mpc(vectors[n + r, i]))
            data[0, r, 0], data[1, r, 0] = z1.real, z1.imag
            data[2, r, 0], data[3, r, 0] = z2.real, z2.imag
        columns.append(QMatrix(data, tier))
    return out_values, columns


def _project_out(v: QMatrix, basis: Sequence[QMatrix]) -> QMatrix:
    for _ in range(2):                       # "twice is enough"
        for u in basis:
            v = v - u @ (u.H @ v)
    return v


def _group(values: Sequence[Any], tol: Any) -> list[list[int]]:
    groups: list[list[int]] = []
    for index, value in enumerate(values):
        if groups and values[groups[-1][-1]] - value <= tol:
            groups[-1].append(index)
        else:
            groups.append([index])
    return groups


def _default_tol(tier: Tier, n: int, values: Sequence[Any]) -> Any:
    rho = max((abs(v) for v in values), default=0)
    scale = rho if rho > 1 else 1
    return n * tier.sqrt(tier.eps) * scale


def _quaternion_eigh(H: QMatrix, tol: Any = None) -> tuple[list[tuple[Any, int]], QMatrix, Any]:
    """Quaternion Hermitian ``H = Q diag Q^*``: ``[(value, multiplicity), ...]`` descending,
    ``Q`` (columns grouped accordingly) and the tolerance used."""
    tier = H.tier
    n = H.shape[0]
    values, columns = _chi_eigh(H)
    if tol is None:
        tol = _default_tol(tier, n, values)
    else:
        tol = tier.scalar(tol)
    groups = _group(values, tol)
    basis: list[QMatrix] = []
    spectrum: list[tuple[Any, int]] = []
    for group in groups:
        if len(group) % 2:
            raise ArithmeticError(
                f"an eigenvalue group of chi has odd size {len(group)} at tol={float(tol):.3g}; "
                "the tolerance policy cannot pair the eigenvalues (pass another tol)")
        k = len(group) // 2
        candidates = [columns[i] for i in group]
        for _ in range(k):
            residuals = [_project_out(c, basis) for c in candidates]
            norms = [r.norm_squared() for r in residuals]
            best = max(range(len(residuals)), key=lambda i: norms[i])
            norm = tier.sqrt(norms[best])
            if not norm > 0.25:
                raise ArithmeticError("the eigenvectors of a group do not span a quaternion subspace of the "
                                      "expected dimension (tolerance policy failed)")
            basis.append(residuals[best].scale(1 / norm))
            candidates.pop(best)
        total = values[group[0]]
        for i in group[1:]:
            total = total + values[i]
        spectrum.append((total / len(group), k))
    return spectrum, QMatrix.block([basis]), tol


def quaternion_hermitian_eigvals(H: QMatrix) -> list[Any]:
    """The n right eigenvalues of a quaternion Hermitian matrix, descending, with multiplicity:
    the eigenvalues of ``chi(H)`` taken in pairs (averaged).  float64 or mp tier."""
    values, _ = _chi_eigh(H)
    return [(values[2 * i] + values[2 * i + 1]) / 2 for i in range(len(values) // 2)]


# --------------------------------------------------------------------------------------------
# the decomposition
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class DQEig:
    """Result of :func:`hermitian_eig`: ``A^ U^ = U^ Sigma^`` with ``U^`` unitary (Theorem 2.1).

    Attributes
    ----------
    values : list[DualNumber]
        The n eigenvalues ``lambda_i + lambda_{i,j} eps`` of (13), descending in the total order.
    vectors : DQMatrix
        ``U^ = U + U_d eps``; column ``c`` is the eigenvector (14) of ``values[c]``.
    matrix : DQMatrix
        The input ``A^`` in the working tier.
    tier : Tier
        The working tier (float64 or mp).
    standard_values : tuple
        The distinct ``lambda_1 > ... > lambda_r``.
    multiplicities : tuple[int, ...]
        ``(k_1, ..., k_r)``.
    tol, dual_tols :
        The tolerances used for the standard part and for each group's compression.
    """

    values: list
    vectors: DQMatrix
    matrix: DQMatrix
    tier: Tier
    standard_values: tuple
    multiplicities: tuple
    tol: Any
    dual_tols: tuple

    def sigma(self) -> DQMatrix:
        """``Sigma^ = diag(values)`` as a DQMatrix."""
        n = len(self.values)
        data = self.tier.zeros((8, n, n))
        for c, value in enumerate(self.values):
            data[0, c, c] = value.std
            data[4, c, c] = value.dual
        return DQMatrix(data, self.tier)

    def residual(self) -> float:
        """``max |A^ U^ - U^ Sigma^|`` over all 8 components (a float)."""
        diff = self.matrix @ self.vectors - self.vectors @ self.sigma()
        return self.tier.max_abs(diff.data)

    def unitarity_residual(self) -> float:
        """``max |U^^* U^ - I|`` over all 8 components (a float)."""
        n = len(self.values)
        diff = self.vectors.H @ self.vectors - DQMatrix.identity(n, self.tier)
        return self.tier.max_abs(diff.data)

    def diagonalization_residual(self) -> float:
        """``max |U^^* A^ U^ - Sigma^|`` (Theorem 2.1's form)."""
        diff = self.vectors.H @ self.matrix @ self.vectors - self.sigma()
        return self.tier.max_abs(diff.data)


def hermitian_eig(A: DQMatrix, tier: Any, tol: Any = None, dual_tol: Any = None) -> DQEig:
    """Eigen-decomposition (Theorem 2.1, (13), (14)) of a dual quaternion Hermitian matrix.

    Parameters
    ----------
    A : DQMatrix
        n x n, Hermitian (``A^* = A`` and ``A_d^* = A_d``); any tier, converted to ``tier``.
    tier : Tier or str
        float64 or an mp tier (its private context and dps).
    tol : optional
        Grouping tolerance for the standard eigenvalues (module docstring; default
        ``n sqrt(eps) max(1, rho(A))``).
    dual_tol : optional
        Grouping tolerance inside each compression ``U_i^* A_d U_i`` (same default rule).

    Returns
    -------
    DQEig

    Raises
    ------
    ValueError
        If ``A`` is not square or not Hermitian (to ``100 n eps max(1, max|A|)``).
    ArithmeticError
        If the tolerance policy cannot pair the complex eigenvalues.
    """
    tier = _resolve_tier(tier)
    m, n = A.shape
    if m != n:
        raise ValueError(f"a Hermitian matrix is square, got {m}x{n}")
    A = A.to_tier(tier)
    scale = max(1.0, tier.max_abs(A.data))
    defect = A.max_abs_difference(A.H)
    if defect > 100 * n * float(tier.eps) * scale:
        raise ValueError(f"the matrix is not Hermitian (max |A^* - A| = {defect:.3g})")
    st, du = A.standard, A.dual

    spectrum, U, used_tol = _quaternion_eigh(st, tol)
    columns: list[QMatrix] = []
    values: list[DualNumber] = []
    group_of: list[int] = []
    dual_tols = []
    start = 0
    for g, (lam, k) in enumerate(spectrum):
        Ui = QMatrix(U.data[:, :, start:start + k], tier)
        start += k
        C = Ui.H @ du @ Ui
        C = (C + C.H).scale(Fraction(1, 2))           # exactly Hermitian
        if k == 1:
            columns.append(Ui)
            values.append(DualNumber(_clean(tier, lam), _clean(tier, C.data[0, 0, 0])))
            group_of.append(g)
            dual_tols.append(None)
            continue
        dual_spectrum, V, dtol = _quaternion_eigh(C, dual_tol)
        dual_tols.append(dtol)
        columns.append(Ui @ V)
        for mu, kk in dual_spectrum:
            for _ in range(kk):
                values.append(DualNumber(_clean(tier, lam), _clean(tier, mu)))
                group_of.append(g)
    Ust = QMatrix.block([columns])

    # dual part of the eigenvectors: U_d = U K (minimal norm, orthogonal to each eigenspace)
    B = Ust.H @ du @ Ust
    K = tier.zeros((4, n, n))
    with tier.context():
        for a in range(n):
            for b in range(n):
                if group_of[a] == group_of[b]:
                    continue
                gap = spectrum[group_of[a]][0] - spectrum[group_of[b]][0]
                for c in range(4):
                    K[c, a, b] = -B.data[c, a, b] / gap
    Ud = Ust @ QMatrix(K, tier)
    vectors = DQMatrix.from_parts(Ust, Ud)
    return DQEig(values=values, vectors=vectors, matrix=A, tier=tier,
                 standard_values=tuple(_clean(tier, lam) for lam, _ in spectrum),
                 multiplicities=tuple(k for _, k in spectrum), tol=used_tol, dual_tols=tuple(dual_tols))


# --------------------------------------------------------------------------------------------
# exact instances with known eigenvalues
# --------------------------------------------------------------------------------------------
def _random_skew_hermitian(rng: np.random.Generator, n: int, bound: int) -> QMatrix:
    M = QMatrix.random_integer(n, n, rng, EXACT, bound)
    return M - M.H


def exact_hermitian_instance(rng: np.random.Generator, n: int, multiplicities: Sequence[int],
                             dual_values: Sequence[Any] | None = None, *,
                             standard_values: Sequence[Any] | None = None,
                             bound: int = 1) -> tuple[DQMatrix, list[DualNumber]]:
    """An exact rational Hermitian ``A^ = U^ Sigma^ U^^*`` with known eigenvalues (Theorem 2.1).

    ``U = (I - S)(I + S)^-1`` is the Cayley transform of a random integer skew-Hermitian
    quaternion ``S`` (entries of ``M - M^*``, ``M`` uniform in ``-bound..bound``): rational and
    unitary (``I + S`` is invertible, ``S`` having imaginary eigenvalues).  ``U^ = U (I + K eps)``
    with ``K`` another random integer skew-Hermitian matrix is a dual unitary matrix, and
    ``Sigma^ = diag(lambda_i + lambda_{i,j} eps)``.  Unitarity of ``U^`` and ``A^^* = A^`` are
    verified exactly (``ArithmeticError`` otherwise).

    Parameters
    ----------
    rng : numpy.random.Generator
    n : int
    multiplicities : sequence of int
        ``(k_1, ..., k_r)``, summing to ``n``.
    dual_values : sequence, optional
        The n dual parts ``lambda_{i,j}``, group by group in the order of ``multiplicities``
        (ints, Fractions or rational strings); default: random integers in ``-3..3``.
    standard_values : sequence, optional
        The r distinct standard eigenvalues, one per group (default: distinct random integers
        in ``-2n..2n``, descending).
    bound : int
        Entry bound of ``M`` (the Cayley and ``K`` generators).

    Returns
    -------
    (A^, expected) : (DQMatrix in the exact tier, list[DualNumber] of Fractions)
        ``expected`` is sorted descending in the total order, as :func:`hermitian_eig` returns.
    """
    multiplicities = tuple(int(k) for k in multiplicities)
    if sum(multiplicities) != n or any(k < 1 for k in multiplicities):
        raise ValueError(f"multiplicities {multiplicities} do not add up to n = {n}")
    r = len(multiplicities)
    if standard_values is None:
        pool = np.arange(-2 * n, 2 * n + 1)
        chosen = rng.choice(pool, size=r, replace=False)
        standard = [Fraction(int(v)) for v in sorted(chosen, reverse=True)]
    else:
        standard = [to_fraction(v) for v in standard_values]
        if len(standard) != r or len(set(standard)) != r:
            raise ValueError("give one distinct standard eigenvalue per group")
    if dual_values is None:
        duals = [Fraction(int(v)) for v in rng.integers(-3, 4, size=n)]
    else:
        duals = [to_fraction(v) for v in dual_values]
        if len(duals) != n:
            raise ValueError(f"give n = {n} dual parts")
    diag_std = [lam for lam, k in zip(standard, multiplicities) for _ in range(k)]

    eye = QMatrix.identity(n, EXACT)
    S = _random_skew_hermitian(rng, n, bound)
    inv = quaternion_pinv(eye + S)
    if not ((eye + S) @ inv).exactly_equals(eye):
        raise ArithmeticError("I + S is not invertible (cannot happen for skew-Hermitian S)")
    U = (eye - S) @ inv
    K = _random_skew_hermitian(rng, n, bound)
    Uhat = DQMatrix.from_parts(U, U @ K)
    sigma = EXACT.zeros((8, n, n))
    for c in range(n):
        sigma[0, c, c] = EXACT.scalar(diag_std[c])
        sigma[4, c, c] = EXACT.scalar(duals[c])
    Ahat = Uhat @ DQMatrix(sigma, EXACT) @ Uhat.H
    if not (Uhat.H @ Uhat).exactly_equals(DQMatrix.identity(n, EXACT)):
        raise ArithmeticError("the constructed U^ is not unitary")
    if not Ahat.H.exactly_equals(Ahat):
        raise ArithmeticError("the constructed A^ is not Hermitian")
    expected = sorted((DualNumber(s, d) for s, d in zip(diag_std, duals)), reverse=True)
    return Ahat, expected


# --------------------------------------------------------------------------------------------
# independent cross-check
# --------------------------------------------------------------------------------------------
def perturbation_check(A: DQMatrix, eig: DQEig, t: Any, tier: Any = None) -> float:
    """``max_k |mu_k(A + t A_d) - (lambda_k + t lambda_{k,d})| / t`` as a float.

    ``mu_k`` are the eigenvalues (descending) of the *quaternion* Hermitian matrix ``A + t A_d``,
    computed in ``tier`` (default ``mp_tier(60)``) from the complex adjoint only, without any dual
    arithmetic.  First-order perturbation theory for Hermitian matrices (degenerate eigenvalues
    included: the first-order shifts are the eigenvalues of ``U_i^* A_d U_i``) gives
    ``mu_k = lambda_k + t lambda_{k,d} + O(t^2)``, so the returned value is ``O(t)`` (plus the
    rounding errors of ``eig`` divided by ``t``) when ``eig`` is right, and ``O(1)`` when a dual
    part is wrong.  ``t > 0`` should be small against the gaps between distinct ``lambda_i``.
    """
    tier = mp_tier(60) if tier is None else _resolve_tier(tier)
    A = A.to_tier(tier)
    with tier.context():
        tt = tier.scalar(t)
        if not tt > 0:
            raise ValueError("t must be positive")
        M = A.standard + A.dual.scale(tt)
        mu = quaternion_hermitian_eigvals(M)
        worst = tier.scalar(0)
        for value, m_k in zip(eig.values, mu):
            predicted = tier.scalar(value.std) + tt * tier.scalar(value.dual)
            worst = max(worst, abs(m_k - predicted))
        return float(worst / tt)
