"""The system AX = B, XC = D over dual quaternions (paper dqsys), formula by formula.

Each function computes exactly what the paper prints, with quaternion Moore-Penrose
inverses (:func:`numeric.qlinalg.quaternion_pinv`), so that the registry can compare every
printed condition and formula with brute force on the real linear system
(:func:`system_matrix`).  Notation follows the paper: ``L_A = I - A^+ A``,
``R_A = I - A A^+``; quaternion matrices are :class:`QMatrix`, dual quaternion matrices
:class:`DQMatrix` with parts ``A = A_0 + A_1 eps``.
"""
from __future__ import annotations

import contextlib
from contextvars import ContextVar
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Iterator

import numpy as np

from .matrices import DQMatrix, QMatrix
from .qlinalg import quaternion_pinv, quaternion_rank
from .tiers import EXACT

__all__ = [
    "pinv", "rank", "L", "R", "lemma23", "theorem24", "Theorem32", "theorem32", "corollary33", "corollary34",
    "corollary35", "system_matrix", "linear_map_matrix", "real_solution_set_dimension", "image_dimension",
    "quaternion_map_matrix", "stacked", "numerical_evaluation", "corollary33_terms", "corollary34_terms",
    "corollary35_terms",
]


class _Evaluation:
    """The settings of :func:`numerical_evaluation`: the absolute cutoff and the inverses computed so far."""

    def __init__(self, cutoff: Any):
        self.cutoff = cutoff
        self.inverses: dict[int, tuple[QMatrix, QMatrix]] = {}      # id -> (matrix, its inverse)
        self.ranks: dict[int, tuple[QMatrix, int]] = {}


_EVALUATION: ContextVar[_Evaluation | None] = ContextVar("dqsys_numerical_evaluation", default=None)


@contextlib.contextmanager
def numerical_evaluation(cutoff: Any) -> Iterator[None]:
    """Evaluate the paper's formulas in a rounding tier (float64, mp) inside this block.

    The paper's quantities are built from projectors: ``R_A0 A11`` is *exactly* zero when A_0 is onto,
    but rounding leaves entries of about ``eps``, whose Moore-Penrose inverse, by the tiers' relative
    rule alone (``max(rows, cols) eps sigma_max`` of that matrix itself), would be about ``1/eps``.
    Inside this block :func:`pinv`, :func:`L`, :func:`R` and :func:`rank` of a floating tier count a
    singular value as zero when it is at most ``max(cutoff, 4 max(rows, cols) eps ||A||_F)``: ``cutoff``
    absolute, on the scale of the (normalized) data.  Each matrix object's inverse and rank are computed
    once.
    Exact and ball matrices are unaffected.  Nothing outside the block changes (a context variable).
    """
    token = _EVALUATION.set(_Evaluation(cutoff))
    try:
        yield
    finally:
        _EVALUATION.reset(token)


def _cutoff(A: QMatrix, evaluation: _Evaluation) -> Any:
    tier = A.tier
    with tier.context():
        flat = A.data.ravel()
        frobenius = tier.sqrt(np.dot(flat, flat), nonnegative=True) if flat.size else tier.scalar(0)
        relative = 4 * max(A.shape) * tier.eps * frobenius
        cutoff = tier.scalar(evaluation.cutoff)
        return relative if relative > cutoff else cutoff


def pinv(A: QMatrix) -> QMatrix:
    """``A^+``, the quaternion Moore-Penrose inverse; inside :func:`numerical_evaluation`, with its cutoff."""
    evaluation = _EVALUATION.get()
    if evaluation is None or not A.tier.floating:
        return quaternion_pinv(A)
    known = evaluation.inverses.get(id(A))
    if known is not None and known[0] is A:
        return known[1]
    inverse = quaternion_pinv(A, _cutoff(A, evaluation))
    evaluation.inverses[id(A)] = (A, inverse)           # holding A keeps its id from being reused
    return inverse


def L(A: QMatrix) -> QMatrix:
    """``L_A = I - A^+ A``."""
    return QMatrix.identity(A.shape[1], A.tier) - pinv(A) @ A


def R(A: QMatrix) -> QMatrix:
    """``R_A = I - A A^+``."""
    return QMatrix.identity(A.shape[0], A.tier) - A @ pinv(A)


def rank(A: QMatrix) -> int:
    """``r(A)``, the quaternion rank; inside :func:`numerical_evaluation`, with its cutoff."""
    evaluation = _EVALUATION.get()
    if evaluation is None or not A.tier.floating or 0 in A.shape:
        return quaternion_rank(A)
    known = evaluation.ranks.get(id(A))
    if known is not None and known[0] is A:
        return known[1]
    value = quaternion_rank(A, _cutoff(A, evaluation))
    evaluation.ranks[id(A)] = (A, value)
    return value


@dataclass
class TwoEquationSystem:
    """Lemma 2.3: ``A2 Y B2 = C2``, ``A3 Y B3 = C3`` and the printed quantities."""

    A2: QMatrix
    B2: QMatrix
    C2: QMatrix
    A3: QMatrix
    B3: QMatrix
    C3: QMatrix
    A00: QMatrix = field(init=False)
    B00: QMatrix = field(init=False)
    C00: QMatrix = field(init=False)
    D00: QMatrix = field(init=False)
    Phi: QMatrix = field(init=False)

    def __post_init__(self) -> None:
        A2, B2, C2, A3, B3, C3 = self.A2, self.B2, self.C2, self.A3, self.B3, self.C3
        self.A00 = A3 @ L(A2)
        self.B00 = R(B2) @ B3
        self.C00 = C3 - A3 @ pinv(A2) @ C2 @ pinv(B2) @ B3
        self.D00 = R(self.A00) @ A3
        A00, B00, C00, D00 = self.A00, self.B00, self.C00, self.D00
        self.Phi = (pinv(A2) @ C2 @ pinv(B2) + L(A2) @ pinv(A00) @ C00 @ pinv(B3)
                    - L(A2) @ pinv(A00) @ A3 @ pinv(D00) @ R(A00) @ C00 @ pinv(B3)
                    + pinv(D00) @ R(A00) @ C00 @ pinv(B00) @ R(B2))
        # the projectors of the general solution, computed once
        self._left1 = L(A2) @ L(A00)
        self._right2 = R(B00) @ R(B2)
        self._L_A2, self._R_B3, self._L_A3, self._R_B2 = L(A2), R(B3), L(A3), R(B2)

    def conditions(self) -> dict[str, bool]:
        """The five printed conditions of Lemma 2.3, each decided exactly."""
        return {
            "R_A2 C2 = 0": (R(self.A2) @ self.C2).is_zero(),
            "C2 L_B2 = 0": (self.C2 @ L(self.B2)).is_zero(),
            "R_A3 C3 = 0": (R(self.A3) @ self.C3).is_zero(),
            "C3 L_B3 = 0": (self.C3 @ L(self.B3)).is_zero(),
            "R_A00 C00 L_B00 = 0": (R(self.A00) @ self.C00 @ L(self.B00)).is_zero(),
        }

    def condition_terms(self) -> dict[str, tuple[QMatrix, list[QMatrix]]]:
        """The five conditions of :meth:`conditions` as ``(left-hand side, its terms)``: each holds when the
        left-hand side is zero; a rounding tier compares its size with the terms' (numerical judgement)."""
        return {
            "R_A2 C2 = 0": (R(self.A2) @ self.C2, [self.C2]),
            "C2 L_B2 = 0": (self.C2 @ L(self.B2), [self.C2]),
            "R_A3 C3 = 0": (R(self.A3) @ self.C3, [self.C3]),
            "C3 L_B3 = 0": (self.C3 @ L(self.B3), [self.C3]),
            "R_A00 C00 L_B00 = 0": (R(self.A00) @ self.C00 @ L(self.B00), [self.C00]),
        }

    @property
    def unknown_shape(self) -> tuple[int, int]:
        return (self.A2.shape[1], self.B2.shape[0])

    def general(self, W1: QMatrix, W2: QMatrix, W3: QMatrix, W4: QMatrix) -> QMatrix:
        """``Y = Phi + L_A2 L_A00 W1 + W2 R_B00 R_B2 + L_A2 W3 R_B3 + L_A3 W4 R_B2``."""
        return (self.Phi + self._left1 @ W1 + W2 @ self._right2
                + self._L_A2 @ W3 @ self._R_B3 + self._L_A3 @ W4 @ self._R_B2)


def lemma23(A2, B2, C2, A3, B3, C3) -> TwoEquationSystem:
    """Lemma 2.3 for A2 Y B2 = C2, A3 Y B3 = C3 (2.3): its solvability conditions and general solution."""
    return TwoEquationSystem(A2, B2, C2, A3, B3, C3)


@dataclass
class CoupledSystem:
    """Theorem 2.4: ``AX + A1 Y R_C = B``, ``XC + L_A Y C1 = D``."""

    A: QMatrix
    A1: QMatrix
    B: QMatrix
    C: QMatrix
    C1: QMatrix
    D: QMatrix
    inner: TwoEquationSystem = field(init=False)

    def __post_init__(self) -> None:
        A, A1, B, C, C1, D = self.A, self.A1, self.B, self.C, self.C1, self.D
        self.inner = lemma23(R(A) @ A1, R(C), R(A) @ B, L(A), C1 @ L(C), D @ L(C))
        self._A_pinv, self._C_pinv, self._L_A, self._R_C = pinv(A), pinv(C), L(A), R(C)

    def conditions(self) -> dict[str, bool]:
        out = {"AD = BC": (self.A @ self.D - self.B @ self.C).is_zero()}
        out.update(self.inner.conditions())
        return out

    def general(self, U1, U2, U3, U4, U5) -> tuple[QMatrix, QMatrix]:
        A1, B, C1, D = self.A1, self.B, self.C1, self.D
        Y = self.inner.general(U2, U3, U4, U5)
        LA, RC = self._L_A, self._R_C
        X = self._A_pinv @ (B - A1 @ Y @ RC) + LA @ (D - LA @ Y @ C1) @ self._C_pinv + LA @ U1 @ RC
        return X, Y


def theorem24(A, A1, B, C, C1, D) -> CoupledSystem:
    """Theorem 2.4 for the system (2.4): the conditions (2.5) and the general solution."""
    return CoupledSystem(A, A1, B, C, C1, D)


def _block(rows) -> QMatrix:
    return QMatrix.block(rows)


def _zeros(m, n, tier=EXACT) -> QMatrix:
    return QMatrix.zeros(m, n, tier)


@dataclass
class Theorem32:
    """Every printed quantity, condition and formula of Theorem 3.2 for given A, B, C, D."""

    A: DQMatrix
    B: DQMatrix
    C: DQMatrix
    D: DQMatrix

    def __post_init__(self) -> None:
        A0, A1, B0, B1 = self.A.standard, self.A.dual, self.B.standard, self.B.dual
        C0, C1, D0, D1 = self.C.standard, self.C.dual, self.D.standard, self.D.dual
        self.parts = dict(A0=A0, A1=A1, B0=B0, B1=B1, C0=C0, C1=C1, D0=D0, D1=D1)
        X0p = pinv(A0) @ B0 + L(A0) @ D0 @ pinv(C0)
        self.X0_particular = X0p
        self.B11 = B1 - A1 @ X0p
        self.D11 = D1 - X0p @ C1
        self.A11 = A1 @ L(A0)
        self.C11 = R(C0) @ C1
        self.coupled = theorem24(A0, self.A11, self.B11, C0, self.C11, self.D11)
        self.inner = self.coupled.inner                      # A2 = R_A0 A11, B2 = R_C0, ... as printed
        self._A0_pinv, self._C0_pinv, self._L_A0, self._R_C0 = pinv(A0), pinv(C0), L(A0), R(C0)

    def matrix_conditions(self) -> dict[str, bool]:
        """(3.1), (3.2), (3.3) one by one."""
        p = self.parts
        A0, A1, B0, B1, C0, C1, D0, D1 = (p[k] for k in ("A0", "A1", "B0", "B1", "C0", "C1", "D0", "D1"))
        out = {
            "(3.1) R_A0 B0 = 0": (R(A0) @ B0).is_zero(),
            "(3.1) D0 L_C0 = 0": (D0 @ L(C0)).is_zero(),
            "(3.2) A0 D0 = B0 C0": (A0 @ D0 - B0 @ C0).is_zero(),
            "(3.2) A0 D1 - B0 C1 = B1 C0 - A1 D0": (A0 @ D1 - B0 @ C1 - B1 @ C0 + A1 @ D0).is_zero(),
        }
        for name, value in self.inner.conditions().items():
            out[f"(3.3) {name}"] = value
        return out

    def matrix_condition_terms(self) -> dict[str, tuple[QMatrix, list[QMatrix]]]:
        """(3.1), (3.2), (3.3) as ``(left-hand side, its terms)`` (see :meth:`TwoEquationSystem.condition_terms`);
        the keys are those of :meth:`matrix_conditions`."""
        p = self.parts
        A0, A1, B0, B1, C0, C1, D0, D1 = (p[k] for k in ("A0", "A1", "B0", "B1", "C0", "C1", "D0", "D1"))
        a0d0, b0c0 = A0 @ D0, B0 @ C0
        products = [A0 @ D1, B0 @ C1, B1 @ C0, A1 @ D0]
        out = {
            "(3.1) R_A0 B0 = 0": (R(A0) @ B0, [B0]),
            "(3.1) D0 L_C0 = 0": (D0 @ L(C0), [D0]),
            "(3.2) A0 D0 = B0 C0": (a0d0 - b0c0, [a0d0, b0c0]),
            "(3.2) A0 D1 - B0 C1 = B1 C0 - A1 D0": (products[0] - products[1] - products[2] + products[3], products),
        }
        for name, value in self.inner.condition_terms().items():
            out[f"(3.3) {name}"] = value
        return out

    def rank_conditions(self) -> dict[str, tuple[int, int]]:
        """(3.4)-(3.7): each as (left rank, right rank); the condition holds when they are equal."""
        p = self.parts
        A0, A1, B0, B1, C0, C1, D0, D1 = (p[k] for k in ("A0", "A1", "B0", "B1", "C0", "C1", "D0", "D1"))
        t = A0.tier
        m, n = A0.shape
        k, l = C0.shape
        Z = _zeros
        return {
            "(3.4) r[A0 B0] = r(A0)": (rank(_block([[A0, B0]])), rank(A0)),
            "(3.4) r[C0; D0] = r(C0)": (rank(_block([[C0], [D0]])), rank(C0)),
            "(3.5) r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]":
                (rank(_block([[A0, B1, A1], [Z(m, n, t), B0, A0]])), rank(_block([[A0, A1], [Z(m, n, t), A0]]))),
            "(3.5) r[A0, A1 D0 - B1 C0] = r(A0)": (rank(_block([[A0, A1 @ D0 - B1 @ C0]])), rank(A0)),
            "(3.6) r[C0; B0 C1 - A0 D1] = r(C0)": (rank(_block([[C0], [B0 @ C1 - A0 @ D1]])), rank(C0)),
            "(3.6) r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]":
                (rank(_block([[C0, Z(k, l, t)], [D1, D0], [C1, C0]])), rank(_block([[C0, Z(k, l, t)], [C1, C0]]))),
            "(3.7) r[B1C1 - A1D1, A0, B1C0 - A1D0; C0, 0, 0; B0C1 - A0D1, 0, 0] = r(A0) + r(C0)":
                (rank(_block([[B1 @ C1 - A1 @ D1, A0, B1 @ C0 - A1 @ D0],
                              [C0, Z(k, n, t), Z(k, l, t)],
                              [B0 @ C1 - A0 @ D1, Z(m, n, t), Z(m, l, t)]])), rank(A0) + rank(C0)),
        }

    def general(self, U1, U2, U3, U4, U5) -> DQMatrix:
        """(3.8)-(3.10): X = X0 + X1 eps with U from (3.10)."""
        LA0, RC0 = self._L_A0, self._R_C0
        U = self.inner.general(U2, U3, U4, U5)
        X0 = self.X0_particular + LA0 @ U @ RC0
        X1 = (self._A0_pinv @ (self.B11 - self.A11 @ U @ RC0) + LA0 @ (self.D11 - LA0 @ U @ self.C11) @ self._C0_pinv
              + LA0 @ U1 @ RC0)
        return DQMatrix.from_parts(X0, X1)

    def parameter_shapes(self) -> list[tuple[int, int]]:
        n, k = self.parts["A0"].shape[1], self.parts["C0"].shape[0]
        return [(n, k)] * 5


def theorem32(A, B, C, D) -> Theorem32:
    """Theorem 3.2 for (AX, XC) = (B, D): the conditions (3.1)-(3.7) and the solution (3.8)-(3.10)."""
    return Theorem32(A, B, C, D)


def corollary33(A: DQMatrix, B: DQMatrix):
    """Corollary 3.3 (AX = B): conditions (2), ranks (3), and the general solution."""
    A0, A1, B0, B1 = A.standard, A.dual, B.standard, B.dual
    B11 = B1 - A1 @ pinv(A0) @ B0
    A11 = A1 @ L(A0)
    A2 = R(A0) @ A11
    C2 = R(A0) @ B11
    m, n = A0.shape
    conditions = {"R_A0 B0 = 0": (R(A0) @ B0).is_zero(), "R_A2 C2 = 0": (R(A2) @ C2).is_zero()}
    Z = QMatrix.zeros(m, n, A0.tier)
    ranks = {"r[A0 B0] = r(A0)": (rank(QMatrix.block([[A0, B0]])), rank(A0)),
             "r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]": (rank(QMatrix.block([[A0, B1, A1], [Z, B0, A0]])),
                                                      rank(QMatrix.block([[A0, A1], [Z, A0]])))}

    def general(W1: QMatrix, W2: QMatrix) -> DQMatrix:
        W = pinv(A2) @ C2 + L(A2) @ W2
        X0 = pinv(A0) @ B0 + L(A0) @ W
        X1 = pinv(A0) @ (B11 - A11 @ W) + L(A0) @ W1
        return DQMatrix.from_parts(X0, X1)

    return conditions, ranks, general


def corollary34(C: DQMatrix, D: DQMatrix):
    """Corollary 3.4 (XC = D): conditions (2), ranks (3), and the general solution."""
    C0, C1, D0, D1 = C.standard, C.dual, D.standard, D.dual
    D11 = D1 - D0 @ pinv(C0) @ C1
    C11 = R(C0) @ C1
    B3 = C11 @ L(C0)
    C3 = D11 @ L(C0)
    m, n = C0.shape
    conditions = {"D0 L_C0 = 0": (D0 @ L(C0)).is_zero(), "C3 L_B3 = 0": (C3 @ L(B3)).is_zero()}
    Z = QMatrix.zeros(m, n, C0.tier)
    ranks = {"r[C0; D0] = r(C0)": (rank(QMatrix.block([[C0], [D0]])), rank(C0)),
             "r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]": (rank(QMatrix.block([[C0, Z], [D1, D0], [C1, C0]])),
                                                       rank(QMatrix.block([[C0, Z], [C1, C0]])))}

    def general(U1: QMatrix, U2: QMatrix) -> DQMatrix:
        U = C3 @ pinv(B3) + U2 @ R(B3)
        X0 = D0 @ pinv(C0) + U @ R(C0)
        X1 = (D11 - U @ C11) @ pinv(C0) + U1 @ R(C0)
        return DQMatrix.from_parts(X0, X1)

    return conditions, ranks, general


def corollary35(A: DQMatrix, B: DQMatrix, eta: str):
    """Corollary 3.5: eta-Hermitian solutions of AX = B (B^{eta*} = B).

    It is Theorem 3.2 applied to ``AX = B, X A^{eta*} = B^{eta*}`` (system (3.26)), followed by
    the symmetrization ``X = (X~ + X~^{eta*}) / 2``.  Returns the Theorem 3.2 object of that
    system, the printed conditions (3.17), (3.18) and a function producing eta-Hermitian X.
    """
    C, D = A.eta_conjugate(eta), B.eta_conjugate(eta)
    t32 = theorem32(A, B, C, D)
    A0, A1, B0, B1 = A.standard, A.dual, B.standard, B.dual
    inner = t32.inner
    conditions = {
        "(3.17) A0 B0 = B0 A0^eta*": (A0 @ B0 - B0 @ A0.eta_conjugate(eta)).is_zero(),
        "(3.17) A0 B1 - B0 A1^eta* = B1 A0^eta* - A1 B0":
            (A0 @ B1 - B0 @ A1.eta_conjugate(eta) - B1 @ A0.eta_conjugate(eta) + A1 @ B0).is_zero(),
        "(3.18) R_A0 B0 = 0": (R(A0) @ B0).is_zero(),
        "(3.18) R_A2 C2 = 0": (R(inner.A2) @ inner.C2).is_zero(),
        "(3.18) R_{B2^eta*} C3 = 0": (R(inner.B2.eta_conjugate(eta)) @ inner.C3).is_zero(),
        "(3.18) R_A00 C00 L_B00 = 0": (R(inner.A00) @ inner.C00 @ L(inner.B00)).is_zero(),
    }

    def general(U1, U2, U3, U4, U5) -> DQMatrix:
        X = t32.general(U1, U2, U3, U4, U5)
        return (X + X.eta_conjugate(eta)).scale(Fraction(1, 2))        # exactly 1/2 in every tier

    return t32, conditions, general


def corollary33_terms(A: DQMatrix, B: DQMatrix) -> dict[str, tuple[QMatrix, list[QMatrix]]]:
    """Corollary 3.3's conditions (2) as ``(left-hand side, its terms)``, keys as in :func:`corollary33`."""
    A0, A1, B0, B1 = A.standard, A.dual, B.standard, B.dual
    B11 = B1 - A1 @ pinv(A0) @ B0
    A2 = R(A0) @ (A1 @ L(A0))
    C2 = R(A0) @ B11
    return {"R_A0 B0 = 0": (R(A0) @ B0, [B0]), "R_A2 C2 = 0": (R(A2) @ C2, [C2])}


def corollary34_terms(C: DQMatrix, D: DQMatrix) -> dict[str, tuple[QMatrix, list[QMatrix]]]:
    """Corollary 3.4's conditions (2) as ``(left-hand side, its terms)``, keys as in :func:`corollary34`."""
    C0, C1, D0, D1 = C.standard, C.dual, D.standard, D.dual
    D11 = D1 - D0 @ pinv(C0) @ C1
    B3 = (R(C0) @ C1) @ L(C0)
    C3 = D11 @ L(C0)
    return {"D0 L_C0 = 0": (D0 @ L(C0), [D0]), "C3 L_B3 = 0": (C3 @ L(B3), [C3])}


def corollary35_terms(A: DQMatrix, B: DQMatrix, eta: str, t32: "Theorem32 | None" = None
                      ) -> dict[str, tuple[QMatrix, list[QMatrix]]]:
    """Corollary 3.5's conditions (3.17), (3.18) as ``(left-hand side, its terms)``, keys as in
    :func:`corollary35` (``t32``: its Theorem 3.2 object, when already built)."""
    if t32 is None:
        t32 = theorem32(A, B, A.eta_conjugate(eta), B.eta_conjugate(eta))
    inner = t32.inner
    A0, A1, B0, B1 = A.standard, A.dual, B.standard, B.dual
    a0e, a1e = A0.eta_conjugate(eta), A1.eta_conjugate(eta)
    first = [A0 @ B0, B0 @ a0e]
    second = [A0 @ B1, B0 @ a1e, B1 @ a0e, A1 @ B0]
    return {
        "(3.17) A0 B0 = B0 A0^eta*": (first[0] - first[1], first),
        "(3.17) A0 B1 - B0 A1^eta* = B1 A0^eta* - A1 B0": (second[0] - second[1] - second[2] + second[3], second),
        "(3.18) R_A0 B0 = 0": (R(A0) @ B0, [B0]),
        "(3.18) R_A2 C2 = 0": (R(inner.A2) @ inner.C2, [inner.C2]),
        "(3.18) R_{B2^eta*} C3 = 0": (R(inner.B2.eta_conjugate(eta)) @ inner.C3, [inner.C3]),
        "(3.18) R_A00 C00 L_B00 = 0": (R(inner.A00) @ inner.C00 @ L(inner.B00), [inner.C00]),
    }


# --- brute force: the real linear system ---------------------------------------------------------

def linear_map_matrix(shape: tuple[int, int], apply: Callable[[DQMatrix], np.ndarray], tier=EXACT) -> np.ndarray:
    """The real matrix of a linear map on DQ matrices of ``shape`` (columns = images of unit matrices
    in psi^c order)."""
    columns = []
    for comp in range(8):
        for i in range(shape[0]):
            for j in range(shape[1]):
                data = tier.zeros((8, *shape))
                data[comp, i, j] = tier.scalar(1)
                columns.append(apply(DQMatrix(data, tier)))
    return np.hstack(columns)


def system_matrix(A: DQMatrix | None, C: DQMatrix | None, x_shape: tuple[int, int]) -> np.ndarray:
    """Real matrix of ``X -> (psi^c(AX); psi^c(XC))`` (either part may be omitted)."""
    def apply(X):
        blocks = []
        if A is not None:
            blocks.append((A @ X).psi_c().reshape(-1, 1))
        if C is not None:
            blocks.append((X @ C).psi_c().reshape(-1, 1))
        return np.vstack(blocks)
    return linear_map_matrix(x_shape, apply, A.tier if A is not None else C.tier)


def real_solution_set_dimension(matrix: np.ndarray) -> int:
    return matrix.shape[1] - EXACT.rank(matrix)


def _unit_parameters(shapes: list[tuple[int, int]], tier):
    """Every parameter list with one real component of one quaternion parameter set to 1."""
    zeros = [QMatrix.zeros(*shape, tier) for shape in shapes]
    for index, shape in enumerate(shapes):
        for comp in range(4):
            for i in range(shape[0]):
                for j in range(shape[1]):
                    data = tier.zeros((4, *shape))
                    data[comp, i, j] = tier.scalar(1)
                    params = list(zeros)
                    params[index] = QMatrix(data, tier)
                    yield params


def image_dimension(formula: Callable[..., DQMatrix], shapes: list[tuple[int, int]], tier=EXACT) -> int:
    """Real dimension of the image of an affine formula in quaternion parameters of the given shapes:
    the rank of the images of unit parameters minus the image of zero."""
    base = formula(*[QMatrix.zeros(*shape, tier) for shape in shapes]).psi_c().reshape(-1, 1)
    columns = [formula(*params).psi_c().reshape(-1, 1) - base for params in _unit_parameters(shapes, tier)]
    if not columns:
        return 0
    return EXACT.rank(np.hstack(columns))


def quaternion_map_matrix(shapes: list[tuple[int, int]], apply: Callable[..., list[QMatrix]], tier=EXACT) -> np.ndarray:
    """Real matrix of a linear map of several quaternion unknowns (columns: units of each unknown in
    component order), the outputs stacked as real columns."""
    return np.hstack([stacked(apply(*params)) for params in _unit_parameters(shapes, tier)])


def stacked(outputs: list[QMatrix]) -> np.ndarray:
    """The real columns of ``outputs``, stacked into one column."""
    return np.vstack([out.real_column().reshape(-1, 1) for out in outputs])
