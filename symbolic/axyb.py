"""The matrices of paper axyb, Theorems 3.5 and 3.6, built exactly with SymPy.

Independent of :mod:`numeric.axyb`: here ``N1``, ``N2``, ``N3`` are explicit sign matrices
multiplied in, exactly as printed, and ``H_D`` comes from the ``H1``/``H2`` blocks of
Lemma 3.2 (the numeric layer builds ``H_D`` from the map and applies signs by rows).

>>> from dqverify.symbolic.dualquaternion import DualQuaternionMatrix as DQ
>>> A, B = DQ.generic("a", 1, 1), DQ.generic("b", 1, 1)
>>> theorem_35_matrices(A, B, "printed")[1].shape
(8, 8)
"""
from __future__ import annotations

import sympy
from sympy import ImmutableMatrix

from .dualquaternion import DualQuaternionMatrix
from .structures import H_D, conjugation_sign_matrix, printed_N1, printed_N2, printed_N3

__all__ = ["theorem_35_matrices", "theorem_36_matrices", "stacked_unknowns"]


def theorem_35_matrices(A: DualQuaternionMatrix, B: DualQuaternionMatrix, form: str = "printed"):
    """``(U, V)`` of Theorem 3.5: ``U = psi(A (x) I_p)``, ``V = -N1 psi(I_m (x) B^H) N2``.

    ``form="printed"``: N1, N2 as printed (first block +, seven blocks -).
    ``form="corrected"``: both replaced by the conjugation signs diag[I, -I, -I, -I, I, -I, -I, -I].
    """
    m, n = A.shape
    p = B.shape[1]
    U = A.kron_identity_right(p).psi()
    core = B.H.kron_identity_left(m).psi()
    if form == "printed":
        left, right = printed_N1(m, p), printed_N2(m, n)
    elif form == "corrected":
        left, right = conjugation_sign_matrix(m * p), conjugation_sign_matrix(m * n)
    else:
        raise ValueError("form must be 'printed' or 'corrected'")
    return ImmutableMatrix(U), ImmutableMatrix(-left * core * right)


def theorem_36_matrices(A: DualQuaternionMatrix, B: DualQuaternionMatrix):
    """``(U H_D, V H_D)`` of Theorem 3.6 as printed: ``V = -N3 psi(I_n (x) B^H) N3``."""
    n = A.shape[0]
    U = A.kron_identity_right(n).psi()
    N3 = printed_N3(n)
    V = -N3 * B.H.kron_identity_left(n).psi() * N3
    hd = H_D(n)
    return ImmutableMatrix(U * hd), ImmutableMatrix(V * hd)


def stacked_unknowns(X: DualQuaternionMatrix, Y: DualQuaternionMatrix) -> ImmutableMatrix:
    """``(psi^c(V_r(X)); psi^c(V_r(Y)))``."""
    return ImmutableMatrix(sympy.Matrix.vstack(X.V_r().psi_c(), Y.V_r().psi_c()))
