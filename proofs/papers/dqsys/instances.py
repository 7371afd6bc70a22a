"""Instance generators for paper dqsys: rank-deficient, consistent, and inconsistent in each way.

Every generator takes a numpy Generator (seeded by the caller) and returns exact integer
matrices.  The *kind* an instance was built as is only an intention; what it really is gets
decided by brute force, and the checks tally that.

The general generators (``low_rank_q``, ``low_rank_dq``, ``eta_hermitian``,
``eta_hermitian_low_rank``, ``failing``, ``directed``) are the authoring API's
(:mod:`dqverify.proofs.authoring`); they are re-exported here for the modules of this paper.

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
from dqverify.proofs.authoring import directed, eta_hermitian, eta_hermitian_low_rank, failing, low_rank_dq, low_rank_q

__all__ = ["low_rank_q", "low_rank_dq", "system_instance", "SYSTEM_KINDS", "eta_hermitian", "eta_hermitian_low_rank",
           "quaternion_system"]

SYSTEM_KINDS = ("consistent", "break (3.1)", "break (3.2)", "break (3.2a)", "break (3.3)", "random")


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



# --- coverage-directed instances (issue #13): exactly one condition fails ---------------------------
#
# For every condition of a theorem there is a kind "break <slug>" whose instances fail exactly that
# condition while every other condition holds.  Each kind has a construction that keeps the other
# conditions by design (the comments say why); draws are repeated from the caller's generator until
# exactly that one fails (at most ``tries`` draws), so an instance is a function of the seed alone.
# The checks tally what every instance really was, and require every kind (``required_kinds``).

def _q(rng: np.random.Generator, m: int, n: int) -> QMatrix:
    return QMatrix.random_integer(m, n, rng, bound=2)


def _size(rng: np.random.Generator, low: int, high: int) -> int:
    return int(rng.integers(low, max(low, high) + 1))


def _rank_below(rng: np.random.Generator, m: int, n: int, gap: int = 1, least: int = 0) -> int:
    """A rank in ``least .. min(m, n) - gap`` (at least 0): leaves room for a projector to be nonzero."""
    top = max(0, min(m, n) - gap)
    return int(rng.integers(min(least, top), top + 1))


def _only(names: dict[str, str], conditions_of, *slugs: str):
    """An ``accept`` for :func:`directed`: exactly the conditions ``slugs`` fail."""
    return lambda instance: failing(conditions_of(instance), names) == list(slugs)


def _dq(standard: QMatrix, dual: QMatrix) -> DQMatrix:
    return DQMatrix.from_parts(standard, dual)


def _L(A: QMatrix) -> QMatrix:
    from dqverify.numeric.dqsys import L
    return L(A)


# --- Theorem 3.2 -----------------------------------------------------------------------------------

#: Theorem 3.2 (2): slug -> the condition's name in :meth:`numeric.dqsys.Theorem32.matrix_conditions`.
THM32_CONDITIONS = {
    "ra0b0": "(3.1) R_A0 B0 = 0",
    "d0lc0": "(3.1) D0 L_C0 = 0",
    "a0d0": "(3.2) A0 D0 = B0 C0",
    "a0d1": "(3.2) A0 D1 - B0 C1 = B1 C0 - A1 D0",
    "ra2c2": "(3.3) R_A2 C2 = 0",
    "c2lb2": "(3.3) C2 L_B2 = 0",
    "ra3c3": "(3.3) R_A3 C3 = 0",
    "c3lb3": "(3.3) C3 L_B3 = 0",
    "ra00": "(3.3) R_A00 C00 L_B00 = 0",
}
#: C2 L_B2 = 0 and R_A3 C3 = 0 follow from (3.1) and (3.2) (claim dqsys:thm3.2/redundant-c2lb2-ra3c3):
#: no instance fails either alone.  Each of the other seven can fail alone.
THM32_REDUNDANT = ("c2lb2", "ra3c3")
THM32_INDEPENDENT = tuple(s for s in THM32_CONDITIONS if s not in THM32_REDUNDANT)
#: (3.7), the rank form of R_A00 C00 L_B00 = 0, as named by Theorem32.rank_conditions.
RANK_37 = "(3.7) r[B1C1 - A1D1, A0, B1C0 - A1D0; C0, 0, 0; B0C1 - A0D1, 0, 0] = r(A0) + r(C0)"
THM32_KINDS = ("consistent", "consistent, A0 and C0 deficient", *(f"break {s}" for s in THM32_INDEPENDENT),
               "break ra2c2, (3.7) fails",       # only R_A2 C2 = 0 fails, yet (3.7) fails too (proof steps)
               "break a0d1 with c2lb2",          # (3.1), (3.2a) hold; (3.2b) and C2 L_B2 = 0 fail
               "break a0d1 with ra3c3",          # (3.1), (3.2a) hold; (3.2b) and R_A3 C3 = 0 fail
               "break ra0b0 with others",        # B0 += R_A0 V: R_A0 B0 = 0 fails, others may fail too
               "break d0lc0 with others",        # D0 += V L_C0: D0 L_C0 = 0 fails, others may fail too
               "random")


def _solved(rng, A0, A1, C0, C1):
    """[B0, B1, D0, D1] of a consistent system for A = A0 + A1 eps, C = C0 + C1 eps (X random)."""
    n, k = A0.shape[1], C0.shape[0]
    X0, X1 = _q(rng, n, k), _q(rng, n, k)
    return [A0 @ X0, A0 @ X1 + A1 @ X0, X0 @ C0, X0 @ C1 + X1 @ C0]


def _system(A0, A1, B0, B1, C0, C1, D0, D1):
    return _dq(A0, A1), _dq(B0, B1), _dq(C0, C1), _dq(D0, D1)


def _system_from(rng, A0, A1, C0, C1):
    """The consistent system of :func:`_solved` as (A, B, C, D)."""
    B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
    return _system(A0, A1, B0, B1, C0, C1, D0, D1)


def _thm32_build(kind: str, s: int):
    """A one-draw builder for ``kind`` (see :func:`theorem32_instance`)."""
    L = _L

    def build(rng):
        if kind == "consistent, A0 and C0 deficient":
            # A0 3 x 2 and C0 2 x 3 of rank 1, A1, C1 random: no condition holds trivially, and the
            # projectors of conj(A0), A0^T, ... are nonzero too (their ranks differ from rank A0)
            m, n, k, l = 3, 2, 2, 3
            A0, C0 = low_rank_q(rng, m, n, 1), low_rank_q(rng, k, l, 1)
            A1, C1 = _q(rng, m, n), _q(rng, k, l)
            return _system_from(rng, A0, A1, C0, C1)
        if kind == "break ra0b0 with others":
            m, n, k, l = _size(rng, 2, s), _size(rng, 1, s), _size(rng, 1, s), _size(rng, 2, s)
            A0, C0 = low_rank_q(rng, m, n, _rank_below(rng, m, n + 1, 1)), low_rank_q(rng, k, l, _rank_below(rng, k + 1, l, 1))
            A1, C1 = _q(rng, m, n), _q(rng, k, l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            return _system(A0, A1, B0 + R(A0) @ _q(rng, m, k), B1, C0, C1, D0, D1)
        if kind == "break d0lc0 with others":
            m, n, k, l = _size(rng, 2, s), _size(rng, 1, s), _size(rng, 1, s), _size(rng, 2, s)
            A0, C0 = low_rank_q(rng, m, n, _rank_below(rng, m, n + 1, 1)), low_rank_q(rng, k, l, _rank_below(rng, k + 1, l, 1))
            A1, C1 = _q(rng, m, n), _q(rng, k, l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            return _system(A0, A1, B0, B1, C0, C1, D0 + _q(rng, n, l) @ L(C0), D1)
        if kind == "break ra0b0":
            # B0 += R_A0 V R_[C0 C1]: A0^+ R_A0 = 0 keeps X0' = A0^+ B0 + L_A0 D0 C0^+, hence all of
            # (3.3); R_[C0 C1] kills C0 and C1, which keeps (3.2)
            m, n, k, l = _size(rng, 2, s), _size(rng, 1, s), _size(rng, 2, s), _size(rng, 1, s)
            A0, A1 = low_rank_q(rng, m, n, _rank_below(rng, m, n + 1, 1)), _q(rng, m, n)
            F = _q(rng, k, _size(rng, 1, k - 1))
            C0, C1 = F @ low_rank_q(rng, F.shape[1], l, _size(rng, 1, l)), F @ _q(rng, F.shape[1], l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            B0 = B0 + R(A0) @ _q(rng, m, k) @ R(QMatrix.block([[C0, C1]]))
            return _system(A0, A1, B0, B1, C0, C1, D0, D1)
        if kind == "break d0lc0":
            # D0 += L_[A0; A1] V L_C0: the mirror image
            m, n, k, l = _size(rng, 1, s), _size(rng, 2, s), _size(rng, 1, s), _size(rng, 2, s)
            E = _q(rng, _size(rng, 1, n - 1), n)
            A0, A1 = low_rank_q(rng, m, E.shape[0], _size(rng, 1, m)) @ E, _q(rng, m, E.shape[0]) @ E
            C0, C1 = low_rank_q(rng, k, l, _rank_below(rng, k + 1, l, 1)), _q(rng, k, l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            D0 = D0 + L(QMatrix.block([[A0], [A1]])) @ _q(rng, n, l) @ L(C0)
            return _system(A0, A1, B0, B1, C0, C1, D0, D1)
        if kind == "break a0d0":
            # A1 = A0 S, C1 = T C0 (so A2 = 0 and B3 = 0), B0 = A0 X0, D0 = X0' C0, B1 = A0 Y and
            # D1 = (Y + X0 T - S X0') C0: (3.1), (3.2b) and (3.3) hold, A0 D0 = B0 C0 may fail
            m, n, k, l = (_size(rng, 1, s) for _ in range(4))
            A0 = low_rank_q(rng, m, n, _size(rng, 1, min(m, n)))
            C0 = low_rank_q(rng, k, l, _size(rng, 1, min(k, l)))
            S, T, Y, X0, X0b = _q(rng, n, n), _q(rng, k, k), _q(rng, n, k), _q(rng, n, k), _q(rng, n, k)
            return _system(A0, A0 @ S, A0 @ X0, A0 @ Y, C0, T @ C0, X0b @ C0, (Y + X0 @ T - S @ X0b) @ C0)
        if kind == "break a0d1":
            # D1 += F C0: only A0 D1 - B0 C1 = B1 C0 - A1 D0 moves (F C0 L_C0 = 0 keeps C3)
            m, n, k, l = (_size(rng, 1, s) for _ in range(4))
            A0, C0 = low_rank_q(rng, m, n, _size(rng, 1, min(m, n))), low_rank_q(rng, k, l, _size(rng, 1, min(k, l)))
            A1, C1 = _q(rng, m, n), _q(rng, k, l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            return _system(A0, A1, B0, B1, C0, C1, D0, D1 + _q(rng, n, k) @ C0)
        if kind == "break ra2c2":
            # B1 += R_A0 V R_[C0 B3] (B3 = R_C0 C1 L_C0): keeps (3.2b), C2 L_B2 = 0 and C00
            m, n, k, l = _size(rng, 2, s), _size(rng, 1, s), _size(rng, 2, s), _size(rng, 1, s)
            rank_a, rank_c = _rank_below(rng, m, n + 1, 1), _rank_below(rng, k, l + 1, 1)
            A0, C0 = low_rank_q(rng, m, n, rank_a), low_rank_q(rng, k, l, rank_c)
            A1 = low_rank_q(rng, m, n, _size(rng, 0, m - rank_a - 1))     # room for R_A2 R_A0 != 0
            C1 = low_rank_q(rng, k, l, _size(rng, 0, k - rank_c - 1))     # and for R_[C0 B3] != 0
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            B1 = B1 + R(A0) @ _q(rng, m, k) @ R(QMatrix.block([[C0, R(C0) @ C1 @ L(C0)]]))
            return _system(A0, A1, B0, B1, C0, C1, D0, D1)
        if kind == "break ra2c2, (3.7) fails":
            # B1 += R_A0 V R_C0: keeps (3.1), (3.2); C00 moves, and (3.7) fails with R_A2 C2 = 0
            m, n, k, l = (_size(rng, 2, s) for _ in range(4))
            A0, C0 = low_rank_q(rng, m, n, _rank_below(rng, m, n, 1)), low_rank_q(rng, k, l, _rank_below(rng, k, l, 1))
            A1, C1 = low_rank_q(rng, m, n, _size(rng, 0, 1)), _q(rng, k, l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            return _system(A0, A1, B0, B1 + R(A0) @ _q(rng, m, k) @ R(C0), C0, C1, D0, D1)
        if kind == "break c3lb3":
            # D1 += A00 W L_C0 with A00 = L_A0 L_A2: keeps (3.2b) (A0 A00 = 0), R_A3 C3 and R_A00 C00
            m, n, k, l = _size(rng, 1, s), _size(rng, 2, s), _size(rng, 1, s), _size(rng, 2, s)
            rank_a, rank_c = _rank_below(rng, m + 1, n, 1), _rank_below(rng, k + 1, l, 1)
            A0, C0 = low_rank_q(rng, m, n, rank_a), low_rank_q(rng, k, l, rank_c)
            A1 = low_rank_q(rng, m, n, _size(rng, 0, n - rank_a - 1))     # room for L_A0 L_A2 != 0
            C1 = low_rank_q(rng, k, l, _size(rng, 0, l - rank_c - 1))     # and for L_C0 L_B3 != 0
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            A2 = R(A0) @ A1 @ L(A0)
            return _system(A0, A1, B0, B1, C0, C1, D0, D1 + L(A0) @ L(A2) @ _q(rng, n, l) @ L(C0))
        if kind == "break ra00":
            # D1 += L_A0 W B3 (keeps C3 L_B3, R_A3 C3, (3.2b)) or B1 += A2 W R_C0 (keeps R_A2 C2, C2 L_B2)
            m, n, k, l = (_size(rng, 2, s) for _ in range(4))
            A0, C0 = low_rank_q(rng, m, n, _rank_below(rng, m, n, 1)), low_rank_q(rng, k, l, _rank_below(rng, k, l, 1))
            A1, C1 = _q(rng, m, n), _q(rng, k, l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            if rng.integers(0, 2):
                D1 = D1 + L(A0) @ _q(rng, n, k) @ R(C0) @ C1 @ L(C0)
            else:
                B1 = B1 + R(A0) @ A1 @ L(A0) @ _q(rng, n, k) @ R(C0)
            return _system(A0, A1, B0, B1, C0, C1, D0, D1)
        if kind == "break a0d1 with c2lb2":
            # B1 += R_A0 V: (3.1) and (3.2a) hold, B1 C0 moves out of the range of A0
            m, n, k, l = _size(rng, 2, s), _size(rng, 1, s), _size(rng, 1, s), _size(rng, 1, s)
            A0, C0 = low_rank_q(rng, m, n, _rank_below(rng, m, n + 1, 1)), low_rank_q(rng, k, l, _size(rng, 1, min(k, l)))
            A1, C1 = low_rank_q(rng, m, n, _size(rng, 0, 1)), _q(rng, k, l)
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            return _system(A0, A1, B0, B1 + R(A0) @ _q(rng, m, k), C0, C1, D0, D1)
        if kind == "break a0d1 with ra3c3":
            # D1 += V L_C0: the mirror image
            m, n, k, l = _size(rng, 1, s), _size(rng, 1, s), _size(rng, 1, s), _size(rng, 2, s)
            A0, C0 = low_rank_q(rng, m, n, _size(rng, 1, min(m, n))), low_rank_q(rng, k, l, _rank_below(rng, k + 1, l, 1))
            A1, C1 = _q(rng, m, n), low_rank_q(rng, k, l, _size(rng, 0, 1))
            B0, B1, D0, D1 = _solved(rng, A0, A1, C0, C1)
            return _system(A0, A1, B0, B1, C0, C1, D0, D1 + _q(rng, n, l) @ L(C0))
        raise ValueError(f"unknown kind {kind!r}; one of {', '.join(THM32_KINDS)}")

    return build


def theorem32_instance(rng: np.random.Generator, kind: str, max_size: int = 3, tries: int = 16):
    """``(A, B, C, D)`` of kind ``kind`` (one of :data:`THM32_KINDS`), a function of ``rng`` alone.

    * ``consistent``: B = AX, D = XC for a random X, with A0 and C0 of chosen rank;
    * ``consistent, A0 and C0 deficient``: the same with A0 (3 x 2) and C0 (2 x 3) of rank 1;
    * ``break <slug>``: exactly the condition ``THM32_CONDITIONS[slug]`` of Theorem 3.2 (2) fails,
      the other eight hold (the issue's example: ``break c3lb3`` with A and C of size 1 x 2);
    * ``break ra2c2, (3.7) fails``: only R_A2 C2 = 0 fails, and the rank equality (3.7) fails too;
    * ``break a0d1 with c2lb2`` / ``... with ra3c3``: (3.1), (3.2a) hold, and (3.2b) fails together
      with the redundant condition (which cannot fail alone; other conditions of (3.3) may fail too);
    * ``break ra0b0 with others``: B0 += R_A0 V, so R_A0 B0 = 0 fails, and (3.2) may fail too;
      ``break d0lc0 with others``: D0 += V L_C0, its mirror image;
    * ``random``: B and D random.
    """
    from dqverify.numeric.dqsys import theorem32

    if kind in ("consistent", "random"):
        return system_instance(rng, kind, max_size)
    build = _thm32_build(kind, max_size)
    if kind == "consistent, A0 and C0 deficient":
        return build(rng)
    conditions = lambda inst: theorem32(*inst).matrix_conditions()        # noqa: E731
    if kind == "break ra2c2, (3.7) fails":
        def accept(inst):
            t = theorem32(*inst)
            left, right = t.rank_conditions()[RANK_37]
            return failing(t.matrix_conditions(), THM32_CONDITIONS) == ["ra2c2"] and left != right
        return directed(rng, build, accept, 2 * tries)
    if kind in ("break ra0b0 with others", "break d0lc0 with others"):
        slug = kind.split()[1]
        return directed(rng, build, lambda inst: slug in failing(conditions(inst), THM32_CONDITIONS), tries)
    if " with " in kind:
        wanted = set(kind.split(" ", 1)[1].split(" with "))
        setting = {"ra0b0", "d0lc0", "a0d0"}

        def accept(inst):
            down = set(failing(conditions(inst), THM32_CONDITIONS))
            return wanted <= down and not down & setting
        return directed(rng, build, accept, tries)
    return directed(rng, build, _only(THM32_CONDITIONS, conditions, kind.split(" ", 1)[1]), tries)


# --- Corollaries 3.3 and 3.4: one equation -----------------------------------------------------------

#: Corollary 3.3 (2) (``numeric.dqsys.corollary33`` names) and Corollary 3.4 (2).
COR33_CONDITIONS = {"ra0b0": "R_A0 B0 = 0", "ra2c2": "R_A2 C2 = 0"}
COR34_CONDITIONS = {"d0lc0": "D0 L_C0 = 0", "c3lb3": "C3 L_B3 = 0"}
COR33_KINDS = ("consistent", "consistent, A0 deficient", "break ra0b0", "break ra2c2", "random")
COR34_KINDS = ("consistent", "consistent, C0 deficient", "break d0lc0", "break c3lb3", "random")


def one_sided_instance(rng: np.random.Generator, side: str, kind: str, max_size: int = 3, tries: int = 12):
    """``(coefficient, right-hand side)`` for AX = B (``side="AX=B"``) or XC = D (``"XC=D"``).

    ``consistent``: B = AX (D = XC); ``consistent, A0 deficient``: the same with A0 3 x 2 of
    rank 1 (C0 2 x 3 of rank 1), where R_A0 A1 A0^+ A0 and the projectors of A0^T are nonzero;
    ``break ra0b0``: B0 += R_A0 V (A0^+ R_A0 = 0 keeps
    B11 = B1 - A1 A0^+ B0, hence R_A2 C2); ``break ra2c2``: B1 += R_A0 V with A1 of low rank
    (room for R_A2 R_A0 != 0); XC = D mirrors them (``break d0lc0``: D0 += V L_C0, ``break
    c3lb3``: D1 += V L_C0); ``random``: a random right-hand side.
    """
    from dqverify.numeric.dqsys import corollary33, corollary34

    left = side == "AX=B"

    def build(rng):
        m, n, k = (_size(rng, 1, max_size) for _ in range(3))
        if kind.startswith("consistent, "):
            m, n = (3, 2) if left else (2, 3)
            coeff = _dq(low_rank_q(rng, m, n, 1), _q(rng, m, n))
        elif kind.startswith("break"):
            # room: A0 (m x n) of rank < m for AX = B; C0 (m x n) of rank < n for XC = D
            rank = _rank_below(rng, m, n + 1, 1) if left else _rank_below(rng, m + 1, n, 1)
            room = (m if left else n) - rank - 1
            coeff = _dq(low_rank_q(rng, m, n, rank), low_rank_q(rng, m, n, _size(rng, 0, room)))
        else:
            coeff = low_rank_dq(rng, m, n, int(rng.integers(0, min(m, n) + 1)))
        if kind == "random":
            return coeff, (DQMatrix.random_integer(m, k, rng, bound=2) if left else DQMatrix.random_integer(k, n, rng, bound=2))
        X = DQMatrix.random_integer(n, k, rng, bound=2) if left else DQMatrix.random_integer(k, m, rng, bound=2)
        rhs = coeff @ X if left else X @ coeff
        P0, P1 = rhs.standard, rhs.dual
        if kind in ("break ra0b0", "break ra2c2"):
            move = R(coeff.standard) @ _q(rng, m, k)
            P0, P1 = (P0 + move, P1) if kind == "break ra0b0" else (P0, P1 + move)
        elif kind in ("break d0lc0", "break c3lb3"):
            move = _q(rng, k, n) @ _L(coeff.standard)
            P0, P1 = (P0 + move, P1) if kind == "break d0lc0" else (P0, P1 + move)
        elif not kind.startswith("consistent"):
            raise ValueError(f"unknown kind {kind!r}")
        return coeff, _dq(P0, P1)

    if not kind.startswith("break"):
        return build(rng)
    names = COR33_CONDITIONS if left else COR34_CONDITIONS
    conditions = (lambda inst: corollary33(*inst)[0]) if left else (lambda inst: corollary34(*inst)[0])
    return directed(rng, build, _only(names, conditions, kind.split(" ", 1)[1]), tries)


# --- Lemma 2.3 and Theorem 2.4: quaternion systems -------------------------------------------------------

#: Lemma 2.3: slug -> the condition's name in ``numeric.dqsys.TwoEquationSystem.conditions``.
LEM23_CONDITIONS = {"ra2c2": "R_A2 C2 = 0", "c2lb2": "C2 L_B2 = 0", "ra3c3": "R_A3 C3 = 0",
                    "c3lb3": "C3 L_B3 = 0", "ra00": "R_A00 C00 L_B00 = 0"}
LEM23_KINDS = ("consistent", "consistent, D00 and B3 L_B00 nonzero", *(f"break {s}" for s in LEM23_CONDITIONS),
               "random")


def lemma23_instance(rng: np.random.Generator, kind: str, max_size: int = 2, tries: int = 16):
    """``(A2, B2, C2, A3, B3, C3)`` for A2 Y B2 = C2, A3 Y B3 = C3, of kind ``kind`` (:data:`LEM23_KINDS`).

    From a consistent system (C2 = A2 Y B2, C3 = A3 Y B3), one right-hand side moves:
    ``break ra2c2``: C2 += R_A2 W B2; ``break c2lb2``: C2 += A2 W L_B2 (both keep C00, as
    A2^+ R_A2 = 0 and L_B2 B2^+ = 0); ``break ra3c3``: C3 += R_A3 W B00; ``break c3lb3``:
    C3 += A00 W L_B3; ``break ra00``: C3 += A3 W B3.  For the breaks (and ``consistent, D00 and B3
    L_B00 nonzero``), sizes 2 to ``max_size + 1`` and ranks that leave every projector room.
    """
    from dqverify.numeric.dqsys import lemma23

    if kind in ("consistent", "random"):
        return quaternion_system(rng, kind == "consistent", max_size)
    target = "ra00" if kind == "consistent, D00 and B3 L_B00 nonzero" else kind.split(" ", 1)[1]
    if target not in LEM23_CONDITIONS:
        raise ValueError(f"unknown kind {kind!r}; one of {', '.join(LEM23_KINDS)}")
    L = _L

    top = max_size + 1

    def _room(rng):
        # every projector the breaks need is nonzero: A2 (m2 x p) and B2 (q x n2) of rank 1 with
        # m2, n2 >= 2 (R_A2, L_B2 != 0); A3 of rank 1 with m3 >= 2 for ra3c3 (R_A3 != 0), B3 of rank 1
        # with n3 >= 2 for c3lb3 (L_B3 != 0), otherwise of rank >= 2 (D00 = R_A00 A3, B3 L_B00 != 0)
        p, q = _size(rng, 2, top), _size(rng, 2, top)
        A2, B2 = low_rank_q(rng, _size(rng, 2, top), p, 1), low_rank_q(rng, q, _size(rng, 2, top), 1)
        m3, n3 = _size(rng, 2, top), _size(rng, 2, top)
        A3 = low_rank_q(rng, m3, p, 1) if target == "ra3c3" else _q(rng, m3, p)
        B3 = low_rank_q(rng, q, n3, 1) if target == "c3lb3" else _q(rng, q, n3)
        Y = _q(rng, p, q)
        return A2, B2, A2 @ Y @ B2, A3, B3, A3 @ Y @ B3

    def build(rng):
        A2, B2, C2, A3, B3, C3 = _room(rng)
        inner = lemma23(A2, B2, C2, A3, B3, C3)
        p, q = A2.shape[1], B2.shape[0]
        if target == "ra2c2":
            C2 = C2 + R(A2) @ _q(rng, A2.shape[0], q) @ B2
        elif target == "c2lb2":
            C2 = C2 + A2 @ _q(rng, p, B2.shape[1]) @ L(B2)
        elif target == "ra3c3":
            C3 = C3 + R(A3) @ _q(rng, A3.shape[0], q) @ inner.B00
        elif target == "c3lb3":
            C3 = C3 + inner.A00 @ _q(rng, p, B3.shape[1]) @ L(B3)
        else:
            C3 = C3 + A3 @ _q(rng, p, q) @ B3
        return A2, B2, C2, A3, B3, C3

    if kind == "consistent, D00 and B3 L_B00 nonzero":
        def accept(inst):
            inner = lemma23(*inst)
            return not (R(inner.A00) @ inner.A3).is_zero() and not (inner.B3 @ L(inner.B00)).is_zero()
        return directed(rng, _room, accept, tries)
    return directed(rng, build, _only(LEM23_CONDITIONS, lambda inst: lemma23(*inst).conditions(), target), tries)


#: Theorem 2.4 (2.5): slug -> the condition's name in ``numeric.dqsys.CoupledSystem.conditions``.
THM24_CONDITIONS = {"adbc": "AD = BC", **LEM23_CONDITIONS}
#: C2 L_B2 = 0 and R_A3 C3 = 0 follow from AD = BC (claim dqsys:thm2.4/redundant-c2lb2-ra3c3).
THM24_REDUNDANT = ("c2lb2", "ra3c3")
THM24_KINDS = ("consistent", "break adbc", "break ra2c2", "break c3lb3", "break ra00",
               "break adbc with c2lb2", "break adbc with ra3c3", "random")


def theorem24_instance(rng: np.random.Generator, kind: str, max_size: int = 2, tries: int = 32):
    """``(A, A1, B, C, C1, D)`` for AX + A1 Y R_C = B, XC + L_A Y C1 = D (Theorem 2.4).

    ``consistent``: B, D from random X, Y; ``break adbc``: B += A F (keeps R_A B and D);
    ``break ra2c2``: B += R_A V R_[C C1]; ``break c3lb3``: D += L_A L_A2 W L_C; ``break ra00``:
    D += L_A W C1 L_C; ``break adbc with c2lb2``: B += R_A V; ``break adbc with ra3c3``:
    D += W L_C (the last two fail AD = BC and the redundant condition, others may fail too);
    ``random``: B, D random.  A and C of chosen (often deficient) rank; for the breaks, sizes up
    to ``max_size + 1`` and ranks that leave the projectors room to be nonzero.
    """
    from dqverify.numeric.dqsys import theorem24

    L = _L
    top = max_size + 1

    def build(rng):
        if kind in ("consistent", "random"):
            m, n, k, l = (_size(rng, 1, max_size) for _ in range(4))
            A, C = low_rank_q(rng, m, n, _random_rank(rng, m, n)), low_rank_q(rng, k, l, _random_rank(rng, k, l))
            A1, C1 = _q(rng, m, n), _q(rng, k, l)
        elif kind == "break ra2c2":
            m, n, k, l = _size(rng, 2, top), _size(rng, 1, top), _size(rng, 2, top), _size(rng, 1, top)
            rank_a = _rank_below(rng, m, n + 1, 1)
            A, A1 = low_rank_q(rng, m, n, rank_a), low_rank_q(rng, m, n, _size(rng, 0, m - rank_a - 1))
            F = _q(rng, k, _size(rng, 1, k - 1))                       # [C C1] = F [G G1]: room for R_[C C1]
            C, C1 = F @ _q(rng, F.shape[1], l), F @ _q(rng, F.shape[1], l)
        elif kind == "break c3lb3":
            m, n, k, l = _size(rng, 1, top), _size(rng, 2, top), _size(rng, 1, top), _size(rng, 2, top)
            rank_a, rank_c = _rank_below(rng, m + 1, n, 1), _rank_below(rng, k + 1, l, 1)
            A, A1 = low_rank_q(rng, m, n, rank_a), low_rank_q(rng, m, n, _size(rng, 0, n - rank_a - 1))
            C, C1 = low_rank_q(rng, k, l, rank_c), low_rank_q(rng, k, l, _size(rng, 0, l - rank_c - 1))
        elif kind == "break ra00":
            m, n, k, l = (_size(rng, 2, top) for _ in range(4))        # A, C of rank 1: room for D00, B3 L_B00
            A, C, A1, C1 = low_rank_q(rng, m, n, 1), low_rank_q(rng, k, l, 1), _q(rng, m, n), _q(rng, k, l)
        else:
            m, n, k, l = (_size(rng, 1, top) for _ in range(4))
            A, C = low_rank_q(rng, m, n, _random_rank(rng, m, n, least=1)), low_rank_q(rng, k, l, _random_rank(rng, k, l, least=1))
            A1, C1 = _q(rng, m, n), _q(rng, k, l)
        if kind == "random":
            return A, A1, _q(rng, m, k), C, C1, _q(rng, n, l)
        X, Y = _q(rng, n, k), _q(rng, n, k)
        B, D = A @ X + A1 @ Y @ R(C), X @ C + L(A) @ Y @ C1
        if kind == "break adbc":
            B = B + A @ _q(rng, n, k)
        elif kind == "break ra2c2":
            B = B + R(A) @ _q(rng, m, k) @ R(QMatrix.block([[C, C1]]))
        elif kind == "break c3lb3":
            D = D + L(A) @ L(R(A) @ A1) @ _q(rng, n, l) @ L(C)
        elif kind == "break ra00":
            D = D + L(A) @ _q(rng, n, k) @ C1 @ L(C)
        elif kind == "break adbc with c2lb2":
            B = B + R(A) @ _q(rng, m, k)
        elif kind == "break adbc with ra3c3":
            D = D + _q(rng, n, l) @ L(C)
        elif kind != "consistent":
            raise ValueError(f"unknown kind {kind!r}; one of {', '.join(THM24_KINDS)}")
        return A, A1, B, C, C1, D

    if not kind.startswith("break"):
        return build(rng)
    conditions = lambda inst: theorem24(*inst).conditions()       # noqa: E731
    if " with " in kind:
        wanted = set(kind.split(" ", 1)[1].split(" with "))
        return directed(rng, build, lambda inst: wanted <= set(failing(conditions(inst), THM24_CONDITIONS)), tries)
    return directed(rng, build, _only(THM24_CONDITIONS, conditions, kind.split(" ", 1)[1]), tries)


# --- Corollary 3.5: eta-Hermitian solutions ----------------------------------------------------------------

#: Corollary 3.5 (2) = (3.17), (3.18): slug -> the condition's name in ``numeric.dqsys.corollary35``.
COR35_CONDITIONS = {
    "a0b0": "(3.17) A0 B0 = B0 A0^eta*",
    "a0b1": "(3.17) A0 B1 - B0 A1^eta* = B1 A0^eta* - A1 B0",
    "ra0b0": "(3.18) R_A0 B0 = 0",
    "ra2c2": "(3.18) R_A2 C2 = 0",
    "rb2c3": "(3.18) R_{B2^eta*} C3 = 0",
    "ra00": "(3.18) R_A00 C00 L_B00 = 0",
}
#: R_{B2^eta*} C3 = 0 is R_A3 C3 = 0 of Theorem 3.2 for the system (3.26): it follows from the others
#: (claim dqsys:cor3.5/redundant-rb2c3).
COR35_REDUNDANT = ("rb2c3",)
COR35_KINDS = ("has an eta-Hermitian solution", "has an eta-Hermitian solution, n = 2, A0 != 0",
               *(f"break {s}" for s in COR35_CONDITIONS if s not in COR35_REDUNDANT),
               "break rb2c3 and others", "random")


def _eta_sym(rng, n: int, eta: str) -> QMatrix:
    Z = _q(rng, n, n)
    return Z + Z.eta_conjugate(eta)


def cor35_instance(rng: np.random.Generator, kind: str, eta: str, max_size: int = 2, tries: int = 48):
    """``(A, B)`` with B eta-Hermitian (the corollary's hypothesis), A and B n x n.

    ``has an eta-Hermitian solution``: A = F F^{eta*} and B = A (A + c I) (``..., n = 2, A0 != 0``:
    with F of 2 x 1 or 2 x 2, so A0 = F0 F0^{eta*} != 0 when F0 != 0); ``random``: A of
    chosen rank, B a random eta-Hermitian matrix.  ``break <slug>``: exactly that condition of
    (3.17)-(3.18) fails, from the family that produces it: ``a0b0``: A1 = 0, B1 = 0,
    B0 = A0 H A0^{eta*}; ``a0b1``: A0 invertible, B0 = 0; ``ra0b0``: A = 0, B = B0; ``ra2c2``:
    A = 0, B = B1 eps; ``ra00``: A = A1 eps.  ``break rb2c3 and others``: R_{B2^eta*} C3 = 0 fails
    (it can fail only with others, as it is redundant).
    """
    from dqverify.numeric.dqsys import corollary35

    if kind.startswith("has an eta-Hermitian solution"):
        n = _size(rng, 1, max_size) if kind == "has an eta-Hermitian solution" else 2
        if kind == "has an eta-Hermitian solution":
            A = eta_hermitian_low_rank(rng, n, eta)
        else:
            F = DQMatrix.random_integer(n, _size(rng, 1, n), rng, bound=2)
            A = F @ F.eta_conjugate(eta)
        return A, A @ (A + DQMatrix.identity(n).scale(int(rng.integers(-2, 3))))
    if kind == "random":
        n = _size(rng, 1, max_size)
        return low_rank_dq(rng, n, n, int(rng.integers(0, n + 1))), eta_hermitian(rng, n, eta)
    target = kind.split(" ", 1)[1]

    def build(rng):
        n = _size(rng, 1, max_size)
        zero = QMatrix.zeros(n, n)
        if target == "a0b0":
            A0 = low_rank_q(rng, n, n, _size(rng, 1, n))
            return _dq(A0, zero), _dq(A0 @ _eta_sym(rng, n, eta) @ A0.eta_conjugate(eta), zero)
        if target == "a0b1":
            return _dq(low_rank_q(rng, n, n, n), _q(rng, n, n)), _dq(zero, _eta_sym(rng, n, eta))
        if target == "ra0b0":
            return _dq(zero, zero), _dq(_eta_sym(rng, n, eta), zero)
        if target == "ra2c2":
            return _dq(zero, zero), _dq(zero, _eta_sym(rng, n, eta))
        if target == "ra00":
            return _dq(zero, low_rank_q(rng, n, n, _size(rng, 1, n))), _dq(zero, _eta_sym(rng, n, eta))
        if target == "rb2c3 and others":
            A0 = low_rank_q(rng, n, n, int(rng.integers(0, n + 1)))
            return _dq(A0, _q(rng, n, n)), _dq(A0 @ _eta_sym(rng, n, eta) @ A0.eta_conjugate(eta), _eta_sym(rng, n, eta))
        raise ValueError(f"unknown kind {kind!r}; one of {', '.join(COR35_KINDS)}")

    def accept(inst):
        down = failing(corollary35(*inst, eta)[1], COR35_CONDITIONS)
        return "rb2c3" in down if target == "rb2c3 and others" else down == [target]

    return directed(rng, build, accept, tries)
