"""Quaternion rank and Moore-Penrose inverse in every tier.

Exact and ball tiers go through the real representation: it is an injective
``*``-homomorphism (``R(A^H) = R(A)^T``, ``R(AB) = R(A) R(B)``), so
``R(A)^+ = R(A^+)`` and ``rank_R R(A) = 4 rank_Q A``.  The exact Moore-Penrose inverse of
``R(A)`` comes from a full-rank factorization (:meth:`numeric.tiers.ExactTier.pinv`).

The float64 and mp tiers use the complex adjoint ``chi`` (also a ``*``-homomorphism,
``rank_C chi(A) = 2 rank_Q A``) and its SVD, with the tolerance policy of
:mod:`numeric.tiers`; singular values of ``chi(A)`` come in equal pairs, so the rank is the
count above the tolerance divided by two, rounded up (a split pair is reported).

>>> from dqverify.numeric.tiers import EXACT
>>> A = QMatrix.from_entries([[[1, 0, 0, 0], [0, 1, 0, 0]], [[0, 1, 0, 0], [-1, 0, 0, 0]]], EXACT)
>>> quaternion_rank(A)       # row 2 = i * row 1
1
"""
from __future__ import annotations

import numpy as np

from .matrices import QMatrix
from .tiers import Tier

__all__ = ["quaternion_rank", "quaternion_pinv", "penrose_residuals", "left_projector", "right_projector"]


def _numeric_rank_from_chi(tier: Tier, chi: np.ndarray, tol: float | None) -> int:
    """Rank of ``chi`` by the tier's :meth:`~numeric.tiers.Tier.rank_cutoff` (LAPACK for a native
    tier, mpmath's SVD otherwise), halved and rounded up."""
    if tier.native:
        sigma = np.linalg.svd(chi, compute_uv=False)
        cut = tier.rank_cutoff(sigma[0] if sigma.size else 0.0, chi.shape, tol)
        count = int((sigma > cut).sum())
    else:
        ctx = tier.ctx
        sigma = ctx.svd_c(ctx.matrix(chi.tolist()), compute_uv=False)
        values = [sigma[i] for i in range(sigma.rows)]
        cut = tier.rank_cutoff(values[0] if values else ctx.mpf(0), chi.shape, tol)
        count = sum(1 for s in values if s > cut)
    return (count + 1) // 2


def quaternion_rank(matrix: QMatrix, tol: float | None = None) -> int:
    """Rank over the quaternions.

    Exact tier: ``rank_Q(A) = rank_R(R(A)) / 4``, decided over the rationals.  Ball tier:
    the exact rank of the midpoints.  float64/mp: singular values of ``chi(A)`` above
    ``max(2m, 2n) * eps * sigma_max`` (or ``tol``), halved.
    """
    tier = matrix.tier
    if 0 in matrix.shape:
        return 0
    if not tier.floating:                 # exact ranks (of the midpoints, for balls)
        real_rank = tier.rank(matrix.real_representation())
        if real_rank % 4:
            raise ArithmeticError(f"real representation rank {real_rank} is not a multiple of 4")
        return real_rank // 4
    return _numeric_rank_from_chi(tier, matrix.complex_adjoint(), tol)


def quaternion_pinv(matrix: QMatrix, tol: float | None = None) -> QMatrix:
    """Quaternion Moore-Penrose inverse ``A^+`` (n x m).

    Exact/ball: the first block column of ``R(A)^+``.  float64/mp: read back from
    ``chi(A)^+`` computed by SVD with the tier's tolerance policy.
    """
    tier = matrix.tier
    m, n = matrix.shape
    if not tier.floating:
        real_pinv = tier.pinv(matrix.real_representation())          # 4n x 4m
        return QMatrix.from_real_column(real_pinv[:, :m], tier)
    chi = matrix.complex_adjoint()
    if tier.native:
        u, sigma, vh = np.linalg.svd(chi, full_matrices=False)
        cut = tier.rank_cutoff(sigma[0] if sigma.size else 0.0, chi.shape, tol)
        inv = np.array([1.0 / s if s > cut else 0.0 for s in sigma])
        chi_pinv = (vh.conj().T * inv) @ u.conj().T
        return QMatrix.from_complex_adjoint(chi_pinv, tier)
    ctx = tier.ctx
    u, sigma, v = ctx.svd_c(ctx.matrix(chi.tolist()), full_matrices=False)
    values = [sigma[i] for i in range(sigma.rows)]
    cut = tier.rank_cutoff(values[0] if values else ctx.mpf(0), chi.shape, tol)
    rows, cols = chi.shape
    out = np.empty((cols, rows), dtype=object)
    out[...] = ctx.mpc(0)
    for t, s in enumerate(values):
        if s <= cut:
            continue
        for i in range(cols):
            vi = ctx.conj(v[t, i]) / s
            for j in range(rows):
                out[i, j] += vi * ctx.conj(u[j, t])
    return QMatrix.from_complex_adjoint(out, tier)


def left_projector(matrix: QMatrix, pinv: QMatrix | None = None) -> QMatrix:
    """``L_A = I - A^+ A`` (paper dqsys notation)."""
    pinv = quaternion_pinv(matrix) if pinv is None else pinv
    return QMatrix.identity(matrix.shape[1], matrix.tier) - pinv @ matrix


def right_projector(matrix: QMatrix, pinv: QMatrix | None = None) -> QMatrix:
    """``R_A = I - A A^+``."""
    pinv = quaternion_pinv(matrix) if pinv is None else pinv
    return QMatrix.identity(matrix.shape[0], matrix.tier) - matrix @ pinv


def penrose_residuals(matrix: QMatrix, pinv: QMatrix) -> tuple[float, float, float, float]:
    """Largest entry of ``AXA - A``, ``XAX - X``, ``(AX)^H - AX``, ``(XA)^H - XA`` (as floats;
    exactly 0.0 in the exact tier when the Penrose equations hold)."""
    a, x = matrix, pinv
    ax, xa = a @ x, x @ a
    residuals = (ax @ a - a, xa @ x - x, ax.H - ax, xa.H - xa)
    return tuple(r.tier.max_abs(r.data) for r in residuals)
