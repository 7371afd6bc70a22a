"""LSQR (Paige and Saunders, 1982) written once against a tier, for matrix-free operators.

Started from ``x = 0``, LSQR's iterates stay in the row space of the operator, so in exact
arithmetic it converges to the *minimal-norm least-squares* solution ``A^+ b`` of any system:
rectangular, rank-deficient or inconsistent.  That is the property the structured
``AX - YB = C`` solver relies on (:mod:`numeric.axyb_structured`).

Vectors are flat 1-D arrays of the tier (float64 arrays, or object arrays of ``mpf``); the
operator is a pair of callables ``apply`` / ``apply_adjoint``.  The tier supplies the square
roots (:meth:`numeric.tiers.Tier.sqrt`) and the default tolerance, ``32 eps``.  Stopping rules
are the paper's S1 (``||r|| <= btol ||b|| + atol ||A|| ||x||``, a compatible system) and S2
(``||A^T r|| <= atol ||A|| ||r||``, a least-squares solution).

>>> import numpy as np
>>> from dqverify.numeric.tiers import FLOAT64
>>> M = np.array([[1.0, 2.0], [2.0, 4.0], [0.0, 0.0]])      # rank 1, inconsistent right side
>>> run = lsqr(FLOAT64, lambda v: M @ v, lambda v: M.T @ v, np.array([1.0, 0.0, 1.0]), tol=1e-14)
>>> bool(np.allclose(run.x, np.linalg.pinv(M) @ [1.0, 0.0, 1.0], atol=1e-13))
True
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .tiers import Tier

__all__ = ["LSQRRun", "lsqr"]


def _norm(tier: Tier, v: np.ndarray) -> Any:
    return tier.sqrt(np.dot(v, v))


@dataclass(frozen=True)
class LSQRRun:
    """Result of :func:`lsqr`: the solution, the stopping reason and the history of the
    relative residual estimates ``||r_k|| / ||b||`` and ``||A^T r_k|| / (||A|| ||r_k||)``."""

    x: np.ndarray
    iterations: int
    converged: bool
    reason: str
    residual_history: list = field(default_factory=list)
    normal_history: list = field(default_factory=list)


def lsqr(tier: Tier, apply: Callable[[np.ndarray], np.ndarray], apply_adjoint: Callable[[np.ndarray], np.ndarray],
         b: np.ndarray, *, tol: float | None = None, maxiter: int = 1000) -> LSQRRun:
    """Minimal-norm least-squares solution of ``A x = b`` for the operator ``A`` given by
    ``apply`` (``x -> A x``) and ``apply_adjoint`` (``y -> A^T y``)."""
    tol = 32 * float(tier.eps) if tol is None else tol
    with tier.context():
        zero = tier.scalar(0)
        beta = bnorm = _norm(tier, b)
        x = apply_adjoint(b) * zero
        if beta == 0:
            return LSQRRun(x, 0, True, "right-hand side is zero", [0.0], [0.0])
        u = b / beta
        v = apply_adjoint(u)
        alpha = _norm(tier, v)
        if alpha == 0:
            return LSQRRun(x, 0, True, "right-hand side is orthogonal to the range", [1.0], [0.0])
        v = v / alpha
        w = v
        phibar, rhobar = beta, alpha
        anorm_sq = alpha * alpha
        residuals, normals = [1.0], [1.0]
        reason, converged, iteration = "iteration limit reached", False, 0
        xnorm_sq = zero
        for iteration in range(1, maxiter + 1):
            u = apply(v) - u * alpha
            beta = _norm(tier, u)
            if beta != 0:
                u = u / beta
            anorm_sq += beta * beta
            v = apply_adjoint(u) - v * beta
            alpha = _norm(tier, v)
            if alpha != 0:
                v = v / alpha
            anorm_sq += alpha * alpha
            rho = tier.sqrt(rhobar * rhobar + beta * beta)
            c, s = rhobar / rho, beta / rho
            theta = s * alpha
            rhobar = -c * alpha
            phi = c * phibar
            phibar = s * phibar
            x += w * (phi / rho)
            w = v - w * (theta / rho)
            xnorm_sq = np.dot(x, x)
            anorm = tier.sqrt(anorm_sq)
            relative_residual = float(phibar / bnorm)
            normal = float(abs(phibar * alpha * c) / (anorm * phibar)) if phibar != 0 else 0.0
            residuals.append(relative_residual)
            normals.append(normal)
            if phibar <= tol * bnorm + tol * anorm * tier.sqrt(xnorm_sq):
                reason, converged = "compatible system solved (S1)", True
                break
            if normal <= tol:
                reason, converged = "least-squares solution reached (S2)", True
                break
            if alpha == 0:
                reason, converged = "Krylov space exhausted", True
                break
    return LSQRRun(x, iteration, converged, reason, residuals, normals)
