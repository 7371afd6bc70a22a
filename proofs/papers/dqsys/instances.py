"""Instance generators for paper dqsys: rank-deficient, consistent, and inconsistent in each way.

Every generator takes a numpy Generator (seeded by the caller) and returns exact integer
matrices.  The *kind* an instance was built as is only an intention; what it really is gets
decided by brute force, and the checks tally that.

Kinds for the system AX = B, XC = D:

* ``consistent``: B = AX, D = XC for a random X;
* ``break (3.1)``: B0 gets a component outside the range of A0 that keeps (3.2)
  (``B0 = A0 X0 + R_A0 W R_C0`` and ``C1 = C0 T``), so only (3.1) can fail;
* ``break (3.2)``: D1 gets ``F C0`` added: (3.1) and (3.3) are unchanged, while
  A0 D1 - B0 C1 = B1 C0 - A1 D0 fails whenever A0 F C0 != 0;
* ``break (3.2a)``: D0 = X0' C0 with another X0', so (3.1) holds and A0 D0 = B0 C0 fails;
* ``break (3.3)``: B1 gets ``R_A0 W R_C0`` added, which keeps (3.1) and (3.2);
* ``random``: B and D random.
"""
from __future__ import annotations

import numpy as np

from dqverify.numeric import EXACT, DQMatrix, QMatrix
from dqverify.numeric.dqsys import R

__all__ = ["low_rank_q", "low_rank_dq", "system_instance", "SYSTEM_KINDS", "eta_hermitian", "eta_hermitian_low_rank",
           "quaternion_system"]

SYSTEM_KINDS = ("consistent", "break (3.1)", "break (3.2)", "break (3.2a)", "break (3.3)", "random")


def low_rank_q(rng: np.random.Generator, m: int, n: int, rank: int, bound: int = 2) -> QMatrix:
    """An integer quaternion matrix of rank at most ``rank`` (F G with F m x r, G r x n)."""
    if rank <= 0:
        return QMatrix.zeros(m, n)
    if rank >= min(m, n):
        return QMatrix.random_integer(m, n, rng, bound=bound)
    return QMatrix.random_integer(m, rank, rng, bound=bound) @ QMatrix.random_integer(rank, n, rng, bound=bound)


def low_rank_dq(rng: np.random.Generator, m: int, n: int, rank: int) -> DQMatrix:
    """Standard part of chosen rank (where the theorems break), random dual part."""
    return DQMatrix.from_parts(low_rank_q(rng, m, n, rank), QMatrix.random_integer(m, n, rng, bound=2))


def _random_rank(rng, m, n, deficient_bias: bool = True, least: int = 0) -> int:
    top = min(m, n)
    low = min(least, top)
    if deficient_bias and rng.integers(0, 4) and top > low:
        return int(rng.integers(low, top))
    return int(rng.integers(low, top + 1))


def system_instance(rng: np.random.Generator, kind: str, max_size: int = 3):
    """``(A, B, C, D)`` for AX = B, XC = D with A m x n, C k x l, X n x k."""
    m, n, k, l = (int(v) for v in rng.integers(1, max_size + 1, size=4))
    least = 1 if kind.startswith("break") else 0          # a zero A0 or C0 hides most violations
    A = low_rank_dq(rng, m, n, _random_rank(rng, m, n, least=least))
    C = low_rank_dq(rng, k, l, _random_rank(rng, k, l, least=least))
    A0, A1, C0, C1 = A.standard, A.dual, C.standard, C.dual
    X0 = QMatrix.random_integer(n, k, rng, bound=2)
    X1 = QMatrix.random_integer(n, k, rng, bound=2)
    W = QMatrix.random_integer(m, k, rng, bound=2)
    if kind == "break (3.1)":
        C1 = C0 @ QMatrix.random_integer(l, l, rng, bound=2)
        C = DQMatrix.from_parts(C0, C1)
        B0 = A0 @ X0 + R(A0) @ W @ R(C0)
    else:
        B0 = A0 @ X0
    D0 = X0 @ C0
    if kind == "break (3.2a)":
        D0 = QMatrix.random_integer(n, k, rng, bound=2) @ C0
    B1 = A0 @ X1 + A1 @ X0
    D1 = X0 @ C1 + X1 @ C0
    if kind == "break (3.3)":
        B1 = B1 + R(A0) @ W @ R(C0)
    if kind == "break (3.2)":
        D1 = D1 + QMatrix.random_integer(n, k, rng, bound=2) @ C0
    B, D = DQMatrix.from_parts(B0, B1), DQMatrix.from_parts(D0, D1)
    if kind == "random":
        B, D = DQMatrix.random_integer(m, k, rng, bound=2), DQMatrix.random_integer(n, l, rng, bound=2)
    return A, B, C, D


def eta_hermitian_low_rank(rng: np.random.Generator, n: int, eta: str) -> DQMatrix:
    """``F F^{eta*}`` for a DQ matrix F of n x r: eta-Hermitian, standard part of rank <= r."""
    r = int(rng.integers(0, n + 1))
    if r == 0:
        return DQMatrix.zeros(n, n)
    F = DQMatrix.random_integer(n, r, rng, bound=2)
    return F @ F.eta_conjugate(eta)


def eta_hermitian(rng: np.random.Generator, n: int, eta: str) -> DQMatrix:
    """A random eta-Hermitian DQ matrix (Z + Z^{eta*})."""
    Z = DQMatrix.random_integer(n, n, rng, bound=2)
    return Z + Z.eta_conjugate(eta)


def quaternion_system(rng: np.random.Generator, consistent: bool, max_size: int = 2):
    """Lemma 2.3: ``A2 Y B2 = C2``, ``A3 Y B3 = C3`` with rank-deficient coefficients."""
    p, q = (int(v) for v in rng.integers(1, max_size + 1, size=2))
    m2, n2, m3, n3 = (int(v) for v in rng.integers(1, max_size + 1, size=4))
    A2 = low_rank_q(rng, m2, p, _random_rank(rng, m2, p))
    B2 = low_rank_q(rng, q, n2, _random_rank(rng, q, n2))
    A3 = low_rank_q(rng, m3, p, _random_rank(rng, m3, p))
    B3 = low_rank_q(rng, q, n3, _random_rank(rng, q, n3))
    if consistent:
        Y = QMatrix.random_integer(p, q, rng, bound=2)
        return A2, B2, A2 @ Y @ B2, A3, B3, A3 @ Y @ B3
    return A2, B2, QMatrix.random_integer(m2, n2, rng, bound=2), A3, B3, QMatrix.random_integer(m3, n3, rng, bound=2)


def unit_matrix(shape, comp, i, j, tier=EXACT) -> QMatrix:
    data = tier.zeros((4, *shape))
    data[comp, i, j] = tier.scalar(1)
    return QMatrix(data, tier)
