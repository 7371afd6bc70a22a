"""The one place that fixes dqverify's conventions; every layer imports from here.

A quaternion is ``q0 + q1 i + q2 j + q3 k`` with ``i^2 = j^2 = k^2 = ijk = -1``.
A dual quaternion is ``st + I eps`` with ``eps^2 = 0`` and ``eps`` central.
Components are ordered ``[st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]``; a numeric
``m x n`` dual quaternion matrix is an array of shape ``(8, m, n)`` in that order.

The real representation psi is the one printed in paper axyb, Definition 2.1: each
4 x 4 block pattern below is the matrix of left multiplication ``p -> q p`` in the basis
(1, i, j, k).  That equality is itself a registered claim (``axyb:def2.1``), so the
pattern is stated here as printed, not derived from the table.

This module is pure Python on purpose: it has no dependencies, so it can be imported
by the symbolic layer, the numeric layer and the claim registry alike.

>>> quaternion_product_sign(1, 2)   # i j = +k
(1, 3)
>>> quaternion_product_sign(2, 1)   # j i = -k
(-1, 3)
>>> LEFT_MULTIPLICATION == PSI_PRINTED_PATTERN     # psi's block pattern is left multiplication
True
>>> RIGHT_MULTIPLICATION[1]                        # (q p)_i = p_i q_1 + p_1 q_i + p_k q_j - p_j q_k
((1, 1), (1, 0), (1, 3), (-1, 2))
"""
from __future__ import annotations

__all__ = [
    "COMPONENTS",
    "QUATERNION_UNITS",
    "QUATERNION_TABLE",
    "ETA_UNITS",
    "CONJUGATION_SIGNS_Q",
    "CONJUGATION_SIGNS_DQ",
    "PSI_PRINTED_PATTERN",
    "N1_PRINTED_SIGNS",
    "N2_OCR_SIGNS",
    "N2_PRINTED_SIGNS",
    "N3_PRINTED_SIGNS",
    "LEFT_MULTIPLICATION",
    "RIGHT_MULTIPLICATION",
    "quaternion_product_sign",
]

#: Component labels of a dual quaternion, in storage order.
COMPONENTS: tuple[str, ...] = ("st.1", "st.i", "st.j", "st.k", "I.1", "I.i", "I.j", "I.k")

#: Quaternion basis units, index 0..3.
QUATERNION_UNITS: tuple[str, ...] = ("1", "i", "j", "k")

#: ``QUATERNION_TABLE[a][b] = (sign, c)`` means ``e_a e_b = sign * e_c``.
QUATERNION_TABLE: tuple[tuple[tuple[int, int], ...], ...] = (
    ((1, 0), (1, 1), (1, 2), (1, 3)),      # 1*1, 1*i, 1*j, 1*k
    ((1, 1), (-1, 0), (1, 3), (-1, 2)),    # i*1, i*i = -1, i*j = k, i*k = -j
    ((1, 2), (-1, 3), (-1, 0), (1, 1)),    # j*1, j*i = -k, j*j = -1, j*k = i
    ((1, 3), (1, 2), (-1, 1), (-1, 0)),    # k*1, k*i = j, k*j = -i, k*k = -1
)

#: The units admissible as eta in eta-conjugation ``A^{eta*} = -eta A^* eta``.
ETA_UNITS: dict[str, int] = {"i": 1, "j": 2, "k": 3}

#: Signs of the components under quaternion conjugation.
CONJUGATION_SIGNS_Q: tuple[int, ...] = (1, -1, -1, -1)

#: Signs under dual quaternion conjugation ``conj(st) + conj(I) eps`` (both parts conjugated).
CONJUGATION_SIGNS_DQ: tuple[int, ...] = (1, -1, -1, -1, 1, -1, -1, -1)

#: Paper axyb, Definition 2.1, the 4 x 4 block pattern of each diagonal/sub-diagonal block of psi:
#: entry ``[r][s] = (sign, component)`` means block (r, s) is ``sign * X_component``.
PSI_PRINTED_PATTERN: tuple[tuple[tuple[int, int], ...], ...] = (
    ((1, 0), (-1, 1), (-1, 2), (-1, 3)),   # (X1, -X2, -X3, -X4)
    ((1, 1), (1, 0), (-1, 3), (1, 2)),     # (X2,  X1, -X4,  X3)
    ((1, 2), (1, 3), (1, 0), (-1, 1)),     # (X3,  X4,  X1, -X2)
    ((1, 3), (-1, 2), (1, 1), (1, 0)),     # (X4, -X3,  X2,  X1)
)


#: The sign patterns the papers print (block signs of 8 blocks, in component order).
#: Paper axyb, Theorem 3.5, N1 as printed: diag[I, -I, ..., -I].  (The conjugation signs
#: CONJUGATION_SIGNS_DQ are the corrected form: the fifth block is +I.)
N1_PRINTED_SIGNS: tuple[int, ...] = (1, -1, -1, -1, -1, -1, -1, -1)
#: N2 of Theorem 3.5 as the OCR shows it: seven blocks only (not conformable).
N2_OCR_SIGNS: tuple[int, ...] = (1, -1, -1, -1, -1, -1, -1)
#: The only conformable reading of N2: eight blocks with the same pattern.
N2_PRINTED_SIGNS: tuple[int, ...] = (1, -1, -1, -1, -1, -1, -1, -1)
#: N3 as printed in paper axyb, Theorem 3.6 (equal to the conjugation signs).
N3_PRINTED_SIGNS: tuple[int, ...] = (1, -1, -1, -1, 1, -1, -1, -1)


def _multiplication_pattern(side: str) -> tuple[tuple[tuple[int, int], ...], ...]:
    """``[r][s] = (sign, a)``: component r of ``p q`` (side "left") or ``q p`` (side "right") is
    the sum over s of ``sign * p_a * q_s``.  Derived from :data:`QUATERNION_TABLE`."""
    rows = []
    for r in range(4):
        row = []
        for s in range(4):
            for a in range(4):
                sign, c = QUATERNION_TABLE[a][s] if side == "left" else QUATERNION_TABLE[s][a]
                if c == r:
                    row.append((sign, a))
        rows.append(tuple(row))
    return tuple(rows)


#: The 4 x 4 matrix L(p) of ``q -> p q``: entry ``[r][s] = (sign, a)`` is ``sign * p_a``.
#: It equals the pattern axyb prints for psi (the claim ``axyb:def2.1`` checks that independently):
#:
#: >>> LEFT_MULTIPLICATION == PSI_PRINTED_PATTERN
#: True
LEFT_MULTIPLICATION = _multiplication_pattern("left")
#: The 4 x 4 matrix R(p) of ``q -> q p``, in the same form.
RIGHT_MULTIPLICATION = _multiplication_pattern("right")


def quaternion_product_sign(a: int, b: int) -> tuple[int, int]:
    """Return ``(sign, c)`` with ``e_a e_b = sign * e_c`` for basis indices 0..3."""
    return QUATERNION_TABLE[a][b]
