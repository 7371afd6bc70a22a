"""Sign matrices, the printed N-matrices and the H-representation (paper axyb, Section 3).

All results are ``sympy.ImmutableMatrix``.  ``vec_r`` of a real matrix is the row-major
stacking into a column (``V_r`` of paper axyb, Definition 2.6, for real matrices).

>>> from dqverify.symbolic.dualquaternion import DualQuaternionMatrix
>>> X = DualQuaternionMatrix.generic("x", 2, 1)
>>> is_zero_matrix(X.conjugate().psi_c() - conjugation_sign_matrix(2) * X.psi_c())
True
>>> H1(2).shape, H2(2).shape
((4, 3), (4, 1))
"""
from __future__ import annotations

from typing import Any, Sequence

import sympy
from sympy import ImmutableMatrix

from dqverify.conventions import (
    CONJUGATION_SIGNS_DQ,
    N1_PRINTED_SIGNS,
    N2_OCR_SIGNS,
    N2_PRINTED_SIGNS,
    N3_PRINTED_SIGNS,
)

__all__ = [
    "H_D_BLOCKS",
    "N1_PRINTED_SIGNS",
    "N2_OCR_SIGNS",
    "N2_PRINTED_SIGNS",
    "N3_PRINTED_SIGNS",
    "H1",
    "H2",
    "H_D",
    "antisymmetric_tilde",
    "block_diag",
    "conjugation_sign_matrix",
    "generic_antisymmetric",
    "generic_symmetric",
    "hermitian_hat",
    "is_zero_matrix",
    "printed_N1",
    "printed_N2",
    "printed_N3",
    "sign_matrix",
    "symmetric_tilde",
    "vec_r",
]

# The printed sign patterns (N1, N2 as OCR'd and as read, N3) live in dqverify.conventions.

#: The blocks of H_D in paper axyb, Theorem 3.4 (as read): 1 for H1 (the real parts, symmetric
#: in a Hermitian matrix), 2 for H2 (the i, j, k parts, antisymmetric), in component order.
H_D_BLOCKS: tuple[int, ...] = (1, 2, 2, 2, 1, 2, 2, 2)


def is_zero_matrix(M: Any) -> bool:
    """True iff every entry of ``M`` expands to zero (``sympy.expand``, no string comparison).

    >>> a = sympy.Symbol("a")
    >>> is_zero_matrix(sympy.Matrix([[(a + 1)**2 - a**2 - 2*a - 1]]))
    True
    """
    return all(sympy.expand(x) == 0 for x in sympy.Matrix(M))


def block_diag(*blocks: Any) -> ImmutableMatrix:
    """Block diagonal matrix of real matrices (``sympy.diag`` on matrix arguments)."""
    return ImmutableMatrix(sympy.diag(*(sympy.Matrix(b) for b in blocks)))


def sign_matrix(signs: Sequence[int], block: int) -> ImmutableMatrix:
    """``diag(signs[0] I_block, ..., signs[-1] I_block)``, usually for 8 signs.

    >>> sign_matrix((1, -1), 1)
    Matrix([
    [1,  0],
    [0, -1]])
    """
    if block < 0:
        raise ValueError("block must be non-negative")
    return block_diag(*(int(s) * sympy.eye(block) for s in signs))


def conjugation_sign_matrix(block: int) -> ImmutableMatrix:
    """``sign_matrix(CONJUGATION_SIGNS_DQ, block)``, so ``psi^c(conj X) = N psi^c(X)`` for ``m = block``.

    >>> conjugation_sign_matrix(1).shape
    (8, 8)
    """
    return sign_matrix(CONJUGATION_SIGNS_DQ, block)


def printed_N1(m: int, p: int) -> ImmutableMatrix:
    """``N1 = diag[I_mp, -I_mp, -I_mp, -I_mp, -I_mp, -I_mp, -I_mp, -I_mp]`` as printed.

    Paper axyb, Theorem 3.5 (``V = -N1 psi(I_m ⊗ B^H) N2``).  Note this is *not* the
    conjugation sign pattern (which has ``+I`` in block 5); the registry checks the printed
    version as it stands.
    """
    return sign_matrix(N1_PRINTED_SIGNS, m * p)


def printed_N2(m: int, n: int) -> ImmutableMatrix:
    """``N2`` of paper axyb, Theorem 3.5, read as ``diag[I_mn, -I_mn x 7]`` (8 blocks).

    The OCR text shows only seven blocks, ``diag[I_mn, -I_mn, -I_mn, -I_mn, -I_mn, -I_mn,
    -I_mn]`` (:data:`N2_OCR_SIGNS`).  Seven blocks would not be conformable with
    ``psi(I_m ⊗ B^H)``, which has ``8mn`` columns; the 8-block reading with the same sign
    pattern as ``N1`` (first ``+``, seven ``-``) is the reading used here.

    >>> printed_N2(1, 2).shape
    (16, 16)
    """
    return sign_matrix(N2_PRINTED_SIGNS, m * n)


def printed_N3(n: int) -> ImmutableMatrix:
    """``N3 = diag[I, -I, -I, -I, I, -I, -I, -I]`` with ``n^2`` blocks (axyb, Theorem 3.6)."""
    return sign_matrix(N3_PRINTED_SIGNS, n * n)


def vec_r(M: Any) -> ImmutableMatrix:
    """Row-major stacking of a real matrix into a column vector.

    >>> vec_r(sympy.Matrix([[1, 2], [3, 4]])).T
    Matrix([[1, 2, 3, 4]])
    """
    M = sympy.Matrix(M)
    m, n = M.shape
    return ImmutableMatrix(m * n, 1, lambda r, _c: M[r // n, r % n])


def _upper_pairs(n: int, strict: bool) -> list[tuple[int, int]]:
    return [(u, v) for u in range(n) for v in range(u + (1 if strict else 0), n)]


def H1(n: int) -> ImmutableMatrix:
    """H-representation matrix of real symmetric ``n x n`` matrices (axyb, Lemma 3.2).

    Columns are ``V_r(P_uv)`` for ``u <= v`` in the order ``(1,1), (1,2), ..., (1,n), (2,2),
    ..., (n,n)``; ``P_uv`` has ones at ``(u, v)`` and ``(v, u)``.  Shape ``n^2 x n(n+1)/2``.

    >>> S = generic_symmetric("s", 3)
    >>> is_zero_matrix(vec_r(S) - H1(3) * symmetric_tilde(S))
    True
    """
    columns = []
    for u, v in _upper_pairs(n, strict=False):
        P = sympy.zeros(n, n)
        P[u, v] = 1
        P[v, u] = 1
        columns.append(vec_r(P))
    return ImmutableMatrix(sympy.Matrix.hstack(*columns)) if columns else ImmutableMatrix.zeros(n * n, 0)


def H2(n: int) -> ImmutableMatrix:
    """H-representation matrix of real antisymmetric ``n x n`` matrices (axyb, Lemma 3.2).

    Columns are ``V_r(Q_uv)`` for ``u < v`` in the order ``(1,2), ..., (1,n), (2,3), ...,
    (n-1,n)``; ``q_uv = 1``, ``q_vu = -1``.  Shape ``n^2 x n(n-1)/2``.

    >>> H2(1).shape
    (1, 0)
    """
    columns = []
    for u, v in _upper_pairs(n, strict=True):
        Q = sympy.zeros(n, n)
        Q[u, v] = 1
        Q[v, u] = -1
        columns.append(vec_r(Q))
    return ImmutableMatrix(sympy.Matrix.hstack(*columns)) if columns else ImmutableMatrix.zeros(n * n, 0)


def H_D(n: int) -> ImmutableMatrix:
    """``blockdiag(H1, H2, H2, H2, H1, H2, H2, H2)`` (Hermitian reading of axyb, Theorem 3.4).

    A dual quaternion Hermitian matrix has symmetric real parts and antisymmetric
    ``i, j, k`` parts, in both the standard and the dual part, so
    ``psi^c(V_r(X)) = H_D(n) * hermitian_hat(X)``.  (The OCR of Theorem 3.4 is garbled; this
    is the reading used.)  Shape ``8n^2 x (4n^2 - 2n)``.

    >>> from dqverify.symbolic.dualquaternion import DualQuaternionMatrix
    >>> X = DualQuaternionMatrix.generic_hermitian("h", 2)
    >>> is_zero_matrix(X.V_r().psi_c() - H_D(2) * hermitian_hat(X))
    True
    """
    h = {1: H1(n), 2: H2(n)}
    return block_diag(*(h[b] for b in H_D_BLOCKS))


def symmetric_tilde(X: Any) -> ImmutableMatrix:
    """``X~ = (x_11, ..., x_1n, x_22, ..., x_nn)^T``: upper triangle incl. diagonal (Lemma 3.2)."""
    X = sympy.Matrix(X)
    n = X.rows
    if X.shape != (n, n):
        raise ValueError("square matrix expected")
    return ImmutableMatrix([[X[u, v]] for u, v in _upper_pairs(n, strict=False)])


def antisymmetric_tilde(X: Any) -> ImmutableMatrix:
    """``X~ = (x_12, ..., x_1n, x_23, ..., x_(n-1)n)^T``: strict upper triangle (Lemma 3.2)."""
    X = sympy.Matrix(X)
    n = X.rows
    if X.shape != (n, n):
        raise ValueError("square matrix expected")
    pairs = _upper_pairs(n, strict=True)
    if not pairs:
        return ImmutableMatrix.zeros(0, 1)
    return ImmutableMatrix([[X[u, v]] for u, v in pairs])


def hermitian_hat(X: Any) -> ImmutableMatrix:
    """Coordinate vector ``X^`` of a Hermitian dual quaternion matrix (axyb, Theorem 3.4).

    The stack of ``symmetric_tilde`` of components 0 and 4 and ``antisymmetric_tilde`` of
    the others, in component order, matching :func:`H_D`.
    """
    comps = X.components
    parts = [
        symmetric_tilde(comps[c]) if H_D_BLOCKS[c] == 1 else antisymmetric_tilde(comps[c]) for c in range(8)
    ]
    return ImmutableMatrix(sympy.Matrix.vstack(*parts))


def generic_symmetric(name: str, n: int) -> ImmutableMatrix:
    """Generic real symmetric matrix with symbols ``f"{name}_{u}_{v}"``, ``u <= v``."""
    return ImmutableMatrix(
        n, n, lambda i, j: sympy.Symbol(f"{name}_{min(i, j)}_{max(i, j)}", real=True)
    )


def generic_antisymmetric(name: str, n: int) -> ImmutableMatrix:
    """Generic real antisymmetric matrix with symbols ``f"{name}_{u}_{v}"``, ``u < v``."""

    def f(i: int, j: int) -> sympy.Expr:
        if i == j:
            return sympy.S.Zero
        s = sympy.Symbol(f"{name}_{min(i, j)}_{max(i, j)}", real=True)
        return s if i < j else -s

    return ImmutableMatrix(n, n, f)
