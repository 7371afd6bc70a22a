"""Exact dual quaternion algebra on SymPy (the ``symbolic`` tier of dqverify).

Quaternion and dual quaternion matrices are immutable values built from real
``sympy.ImmutableMatrix`` components; conventions come from :mod:`dqverify.conventions`.
"""
from dqverify.symbolic.axyb import stacked_unknowns, theorem_35_matrices, theorem_36_matrices
from dqverify.symbolic.dualquaternion import DualQuaternionMatrix
from dqverify.symbolic.quaternion import QuaternionMatrix, hamilton_product, unit_quaternion
from dqverify.symbolic.structures import (
    H1,
    H2,
    H_D,
    H_D_BLOCKS,
    N1_PRINTED_SIGNS,
    N2_OCR_SIGNS,
    N2_PRINTED_SIGNS,
    N3_PRINTED_SIGNS,
    antisymmetric_tilde,
    block_diag,
    conjugation_sign_matrix,
    generic_antisymmetric,
    generic_symmetric,
    hermitian_hat,
    is_zero_matrix,
    printed_N1,
    printed_N2,
    printed_N3,
    sign_matrix,
    symmetric_tilde,
    vec_r,
)

__all__ = [
    "theorem_35_matrices",
    "theorem_36_matrices",
    "stacked_unknowns",
    "QuaternionMatrix",
    "DualQuaternionMatrix",
    "hamilton_product",
    "unit_quaternion",
    "H1",
    "H2",
    "H_D",
    "H_D_BLOCKS",
    "N1_PRINTED_SIGNS",
    "N2_OCR_SIGNS",
    "N2_PRINTED_SIGNS",
    "N3_PRINTED_SIGNS",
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
