"""Paper axyb: instance generators and record helpers shared by Sections 1, 3 and 4.
"""
from __future__ import annotations

import numpy as np
import sympy

from dqverify.numeric import EXACT, DQMatrix
from dqverify.proofs.authoring import Check, Tally, random_hermitian, random_low_rank, symbolic_identity_check
from dqverify.symbolic import DualQuaternionMatrix as SDQ

__all__ = ["sym", "to_symbolic", "from_sympy", "axyb_instance", "axyb_instance_of_kind", "hermitian_instance",
           "instance_record"]


def sym(name, description, build, full, quick, size_names, role="decide"):
    return Check(name, "symbolic", symbolic_identity_check(build, full, quick, size_names, name), description, role)


def to_symbolic(X: DQMatrix) -> SDQ:
    exact = X.to_tier(EXACT)
    return SDQ.from_components(sympy.ImmutableMatrix([[sympy.Rational(int(v.p), int(v.q)) for v in row]
                                                      for row in exact.component(c)]) for c in range(8))


def from_sympy(M) -> np.ndarray:
    return EXACT.asarray(np.array([[str(v) for v in row] for row in sympy.Matrix(M).tolist()], dtype=object))


# --- instance generators ---------------------------------------------------------------------

def axyb_instance(rng, tally: Tally, max_size: int = 3, consistent: bool | None = None):
    """Sizes 1..max_size, A or B rank-deficient on purpose half the time, C consistent or random.

    ``consistent=False`` forces rank deficiency and a random C, so that inconsistency is likely
    (the tally records what each instance really is)."""
    m, n, p = (int(v) for v in rng.integers(1, max_size + 1, size=3))
    deficient = bool(rng.integers(0, 2)) if consistent is None else not consistent
    A = random_low_rank(rng, m, n, int(rng.integers(0, min(m, n))) if deficient else None)
    B = random_low_rank(rng, n, p, int(rng.integers(0, min(n, p))) if deficient and rng.integers(0, 2) else None)
    if consistent if consistent is not None else rng.integers(0, 2):
        C = A @ DQMatrix.random_integer(n, p, rng) - DQMatrix.random_integer(m, n, rng) @ B
    else:
        C = DQMatrix.random_integer(m, p, rng)
    tally.add("rank deficient" if deficient else "generic rank")
    return A, B, C


def _unimodular(rng, size: int) -> DQMatrix:
    """A random real integer matrix of determinant 1 (unit lower times unit upper triangular)."""
    lower = np.tril(rng.integers(-1, 2, size=(size, size)), -1) + np.eye(size, dtype=int)
    upper = np.triu(rng.integers(-1, 2, size=(size, size)), 1) + np.eye(size, dtype=int)
    data = np.zeros((8, size, size), dtype=object)
    data[0] = (lower @ upper).astype(object)
    return DQMatrix(EXACT.asarray(data), EXACT)


def axyb_instance_of_kind(rng, tally: Tally, kind: str, max_size: int = 3):
    """An instance that *is* of ``kind``: ``"consistent"`` (C = A X0 - Y0 B; A or B rank-deficient on
    purpose half the time) or ``"inconsistent"``, for certain: A = P [A'; 0] and B = [B' 0] Q with P, Q
    real unimodular, so that entry (m, p) of P^-1 (AX - YB) Q^-1 vanishes for every X, Y, and
    C = A X0 - Y0 B + P E_mp Q.  Use with ``tally.cycle(("consistent", "inconsistent"))``, so that both
    kinds occur whatever the seed."""
    m, n, p = (int(v) for v in rng.integers(1, max_size + 1, size=3))
    if kind == "inconsistent":
        A_hat = DQMatrix(np.concatenate([DQMatrix.random_integer(m - 1, n, rng).data,
                                         EXACT.zeros((8, 1, n))], axis=1), EXACT) if m > 1 else DQMatrix.zeros(1, n)
        B_hat = DQMatrix(np.concatenate([DQMatrix.random_integer(n, p - 1, rng).data,
                                         EXACT.zeros((8, n, 1))], axis=2), EXACT) if p > 1 else DQMatrix.zeros(n, 1)
        P, Q = _unimodular(rng, m), _unimodular(rng, p)
        A, B = P @ A_hat, B_hat @ Q
        corner = EXACT.zeros((8, m, p))
        corner[0, m - 1, p - 1] = EXACT.scalar(1)
        C = A @ DQMatrix.random_integer(n, p, rng) - DQMatrix.random_integer(m, n, rng) @ B + \
            P @ DQMatrix(corner, EXACT) @ Q
        deficient = m <= n or p <= n
    else:
        deficient = bool(rng.integers(0, 2))
        A = random_low_rank(rng, m, n, int(rng.integers(0, min(m, n))) if deficient else None)
        B = random_low_rank(rng, n, p, int(rng.integers(0, min(n, p))) if deficient and rng.integers(0, 2) else None)
        C = A @ DQMatrix.random_integer(n, p, rng) - DQMatrix.random_integer(m, n, rng) @ B
    tally.add("rank deficient" if deficient else "generic rank")
    return A, B, C


def hermitian_instance(rng, tally: Tally, consistent: bool | None = None, deficient: bool | None = None,
                        max_size: int = 2):
    n = int(rng.integers(1, max_size + 1))
    deficient = bool(rng.integers(0, 2)) if deficient is None else deficient
    rank = int(rng.integers(0, n)) if deficient else None
    A = random_low_rank(rng, n, n, rank)
    B = random_low_rank(rng, n, n, int(rng.integers(0, n)) if deficient and rng.integers(0, 2) else None)
    consistent = bool(rng.integers(0, 2)) if consistent is None else consistent
    if consistent:
        C = A @ random_hermitian(rng, n) - random_hermitian(rng, n) @ B
    else:
        C = DQMatrix.random_integer(n, n, rng)
    tally.add("rank deficient" if deficient else "generic rank")
    return A, B, C


def instance_record(A, B, C) -> dict:
    return {"A": A.to_rows(), "B": B.to_rows(), "C": C.to_rows(),
            "note": "entries are lists of 8 exact components [st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]"}
