"""Exact solvers for paper dqsys with certificates: AX = B, XC = D, one-sided, eta-Hermitian.

:func:`solve_dqsys` decides every problem on the exact real linear system in all ``8nk`` real
unknowns of X (:func:`numeric.dqsys.system_matrix`; ``psi^c`` order of
:meth:`numeric.matrices.DQMatrix.psi_c`), over Q with python-flint (:data:`numeric.tiers.EXACT`):

* ``consistent`` and the certificate ``{"rank", "rank_augmented", "unknowns"}`` are the exact
  ranks of the system matrix ``M`` without and with the right-hand side ``b``;
* ``solution_set_dimension`` is ``unknowns - rank`` (the real dimension of ``{X : M x = b}``);
  for eta-Hermitian X the system is restricted through the symmetrizer
  ``S : Z -> (Z + Z^{eta*}) / 2`` (an orthogonal projector onto the eta-Hermitian subspace,
  since ``Z -> Z^{eta*}`` permutes the real coordinates up to sign), so the matrix is ``M S``
  and the dimension is ``rank(S) - rank(M S)``, the dimension inside the eta-Hermitian subspace.

The returned X, when the system is consistent, is the paper's formula with every free parameter
zero: Theorem 3.2 (3.8)-(3.10) for the system, Corollary 3.3 for AX = B, Corollary 3.4 for
XC = D, and the symmetrized Corollary 3.5 formula ``(X~ + X~^{eta*}) / 2`` for eta-Hermitian X
(computed by :mod:`numeric.dqsys`).  ``formula_agrees`` says whether that X really solves the
problem, checked by exact dual quaternion products (and, for eta, ``X^{eta*} = X``).  Should it
not, X is the minimal-norm exact solution of the real system instead, the formula's value is
kept in ``X_formula``, and ``X_source`` says so: the returned X always solves a consistent problem.

When the problem is inconsistent, X is the minimal F^R-norm least-squares solution
``x = M^+ b`` (``(M S)^+ b`` for eta, which is eta-Hermitian because the row space of ``M S``
lies in the range of S), and ``residual_FR_squared`` is ``||AX - B||_{F^R}^2 + ||XC - D||_{F^R}^2``
(only the equations present), exact.  ``formula_agrees`` is then False: nothing solves the problem.

Examples
--------
>>> from dqverify.numeric.notation import parse_text
>>> m = parse_text("A = [2, 0 ; 0, 1]\\nB = [0, 1 ; 1, 0]")
>>> solve_dqsys(m["A"], m["B"]).consistent
True
>>> s = solve_dqsys(m["A"], m["B"], eta="j")   # X = A^-1 B is not symmetric
>>> s.consistent, s.certificate["rank"] < s.certificate["rank_augmented"]
(False, True)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .matrices import DQMatrix, QMatrix
from .tiers import EXACT

__all__ = ["DQSysSolution", "DQSysInputError", "solve_dqsys", "MAX_UNKNOWNS", "ETAS"]

#: Largest number of real unknowns (8nk) solved exactly: rank, RREF and pinv over Q cost.
MAX_UNKNOWNS = 600
ETAS = ("i", "j", "k")


class DQSysInputError(ValueError):
    """Bad input for :func:`solve_dqsys` (missing partner matrix, sizes, eta, too large)."""


@dataclass(frozen=True)
class DQSysSolution:
    """The answer of :func:`solve_dqsys`; every number is exact (``fmpq``)."""

    equations: tuple[str, ...]          # ("AX = B", "XC = D"), or one of them
    eta: str | None
    consistent: bool
    certificate: dict[str, int]
    solution_set_dimension: int         # real dimension (inside the eta-Hermitian subspace for eta)
    X: DQMatrix
    formula_agrees: bool
    X_source: str                       # "formula" or "real system (...)"
    residual_FR_squared: Any            # exact fmpq; 0 when consistent
    formula: str                        # which printed formula produced X_formula
    X_formula: DQMatrix | None = field(default=None)

    @property
    def sizes(self) -> dict[str, int]:
        n, k = self.X.shape
        return {"n": n, "k": k}


def _shape(M: DQMatrix) -> str:
    return f"{M.shape[0]}x{M.shape[1]}"


def _check_exact(name: str, M: Any) -> DQMatrix:
    if not isinstance(M, DQMatrix):
        raise DQSysInputError(f"{name} must be a DQMatrix, got {type(M).__name__}")
    if not M.tier.is_exact:
        raise DQSysInputError(f"{name} is in the {M.tier.describe()} tier; solve_dqsys is exact only "
                              f"(convert with .to_tier(EXACT))")
    if 0 in M.shape:
        raise DQSysInputError(f"{name} is {_shape(M)}; matrices must have at least one row and column")
    return M


def _x_shape(A, B, C, D, eta) -> tuple[tuple[int, int], tuple[str, ...]]:
    """Check which equations are given and that the sizes conform; return (shape of X, equations)."""
    if (A is None) != (B is None):
        have, lack = ("A", "B") if B is None else ("B", "A")
        raise DQSysInputError(f"{have} is given without {lack}: AX = B needs both A and B")
    if (C is None) != (D is None):
        have, lack = ("C", "D") if D is None else ("D", "C")
        raise DQSysInputError(f"{have} is given without {lack}: XC = D needs both C and D")
    if A is None and C is None:
        raise DQSysInputError("nothing to solve: give A and B (AX = B), C and D (XC = D), or all four")
    for name, M in (("A", A), ("B", B), ("C", C), ("D", D)):
        if M is not None:
            _check_exact(name, M)
    if eta is not None:
        if eta not in ETAS:
            raise DQSysInputError(f"eta must be one of i, j, k; got {eta!r}")
        if C is not None:
            raise DQSysInputError("eta-Hermitian solutions are for AX = B alone (Corollary 3.5); "
                                  "C and D must not be given")
        n, n2 = A.shape
        if n != n2 or B.shape != (n, n):
            raise DQSysInputError(f"eta-Hermitian solutions of AX = B (Corollary 3.5) need A and B square of "
                                  f"one size n x n; A is {_shape(A)}, B is {_shape(B)}")
        if not B.eta_conjugate(eta).exactly_equals(B):
            raise DQSysInputError(f"Corollary 3.5 needs B {eta}-Hermitian (B^{{{eta}*}} = B); the given B is not")
        return (n, n), ("AX = B",)
    if A is not None and C is not None:
        (m, n), (mb, k), (kc, l), (nd, ld) = A.shape, B.shape, C.shape, D.shape
        described = f"A is {_shape(A)}, B is {_shape(B)}, C is {_shape(C)}, D is {_shape(D)}"
        if mb != m or kc != k or nd != n or ld != l:
            raise DQSysInputError(f"sizes do not conform: {described}; AX = B, XC = D needs A m x n, B m x k, "
                                  f"C k x l, D n x l (X n x k)")
        return (n, k), ("AX = B", "XC = D")
    if A is not None:
        (m, n), (mb, k) = A.shape, B.shape
        if mb != m:
            raise DQSysInputError(f"sizes do not conform: A is {_shape(A)}, B is {_shape(B)}; "
                                  f"AX = B needs A m x n and B m x k (the same number of rows)")
        return (n, k), ("AX = B",)
    (k, l), (n, ld) = C.shape, D.shape
    if ld != l:
        raise DQSysInputError(f"sizes do not conform: C is {_shape(C)}, D is {_shape(D)}; "
                              f"XC = D needs C k x l and D n x l (the same number of columns)")
    return (n, k), ("XC = D",)


def _rhs(B: DQMatrix | None, D: DQMatrix | None) -> np.ndarray:
    """The right-hand side in the row order of :func:`numeric.dqsys.system_matrix`."""
    blocks = [M.psi_c().reshape(-1, 1) for M in (B, D) if M is not None]
    return np.vstack(blocks)


def _zeros(shape: tuple[int, int]) -> QMatrix:
    return QMatrix.zeros(*shape, EXACT)


def _formula(A, B, C, D, eta, x_shape) -> tuple[DQMatrix, str]:
    """The paper's formula with every free parameter zero."""
    from . import dqsys

    Z = _zeros(x_shape)
    if eta is not None:
        _, _, general = dqsys.corollary35(A, B, eta)
        return general(Z, Z, Z, Z, Z), "Corollary 3.5, (X~ + X~^{eta*})/2 with (3.22)-(3.24), U, U1..U5 = 0"
    if A is not None and C is not None:
        return dqsys.theorem32(A, B, C, D).general(Z, Z, Z, Z, Z), "Theorem 3.2 (3.8)-(3.10), U1..U5 = 0"
    if A is not None:
        _, _, general = dqsys.corollary33(A, B)
        return general(Z, Z), "Corollary 3.3, W1 = W2 = 0"
    _, _, general = dqsys.corollary34(C, D)
    return general(Z, Z), "Corollary 3.4, U1 = U2 = 0"


def _residual_squared(A, B, C, D, X: DQMatrix):
    total = EXACT.scalar(0)
    if A is not None:
        total += (A @ X - B).norm_squared()
    if C is not None:
        total += (X @ C - D).norm_squared()
    return EXACT.scalar(total)


def _solves(A, B, C, D, eta, X: DQMatrix) -> bool:
    if A is not None and not (A @ X).exactly_equals(B):
        return False
    if C is not None and not (X @ C).exactly_equals(D):
        return False
    if eta is not None and not X.eta_conjugate(eta).exactly_equals(X):
        return False
    return True


def solve_dqsys(A: DQMatrix | None = None, B: DQMatrix | None = None, C: DQMatrix | None = None,
                D: DQMatrix | None = None, *, eta: str | None = None) -> DQSysSolution:
    """Solve ``AX = B, XC = D`` (or one of them; or eta-Hermitian AX = B) exactly, with a certificate.

    Parameters
    ----------
    A, B : DQMatrix or None
        ``A`` m x n, ``B`` m x k (exact tier), for ``AX = B``; both or neither.
    C, D : DQMatrix or None
        ``C`` k x l, ``D`` n x l, for ``XC = D``; both or neither.  X is n x k.
    eta : {"i", "j", "k"} or None
        Ask for eta-Hermitian X (``X^{eta*} = X``) with ``AX = B``, Corollary 3.5: A and B square
        n x n, B eta-Hermitian, C and D absent.

    Returns
    -------
    DQSysSolution

    Raises
    ------
    DQSysInputError
        A matrix without its partner, sizes that do not conform (the message names them), a bad
        eta, a B that is not eta-Hermitian, or more than :data:`MAX_UNKNOWNS` real unknowns.
    """
    from .dqsys import linear_map_matrix, system_matrix

    x_shape, equations = _x_shape(A, B, C, D, eta)
    n, k = x_shape
    unknowns = 8 * n * k
    if unknowns > MAX_UNKNOWNS:
        raise DQSysInputError(f"problem too large for exact solving: X is {n}x{k}, so 8nk = {unknowns} real "
                              f"unknowns; the limit is {MAX_UNKNOWNS} (exact rank/RREF cost)")
    M = system_matrix(A, C, x_shape)
    b = _rhs(B, D)
    certificate: dict[str, int] = {"unknowns": unknowns}
    if eta is not None:
        S = linear_map_matrix(x_shape, lambda Z: (Z + Z.eta_conjugate(eta)).scale(EXACT.scalar(1) / 2)
                              .psi_c().reshape(-1, 1))
        M = EXACT.matmul(M, S)
        subspace = EXACT.rank(S)
        certificate["eta_hermitian_subspace_dimension"] = subspace
    else:
        subspace = unknowns
    rank = EXACT.rank(M)
    rank_augmented = EXACT.rank(np.hstack([M, b]))
    certificate = {"rank": rank, "rank_augmented": rank_augmented, **certificate}
    consistent = rank == rank_augmented
    dimension = subspace - rank

    formula_x, formula_name = _formula(A, B, C, D, eta, x_shape) if consistent else (None, _formula_name(A, C, eta))
    agrees = consistent and _solves(A, B, C, D, eta, formula_x)
    if agrees:
        X, source, kept = formula_x, "formula", None
    else:
        x = EXACT.matmul(EXACT.pinv(M), b)
        X = DQMatrix(np.asarray(x).reshape(8, n, k), EXACT)
        if consistent:
            source, kept = "real system (minimal norm): the formula does not solve the problem", formula_x
        else:
            source, kept = "real system (minimal-norm least squares): the problem is inconsistent", None
    residual = _residual_squared(A, B, C, D, X)
    if consistent and residual != 0:                       # pragma: no cover - a broken invariant
        raise AssertionError("the exact solution of a consistent system leaves a residual")
    return DQSysSolution(equations=equations, eta=eta, consistent=consistent, certificate=certificate,
                         solution_set_dimension=dimension, X=X, formula_agrees=agrees, X_source=source,
                         residual_FR_squared=residual, formula=formula_name, X_formula=kept)


def _formula_name(A, C, eta) -> str:
    if eta is not None:
        return "Corollary 3.5 (not evaluated: no eta-Hermitian solution exists)"
    if A is not None and C is not None:
        return "Theorem 3.2 (not evaluated: the system is inconsistent)"
    return ("Corollary 3.3" if A is not None else "Corollary 3.4") + " (not evaluated: the equation is inconsistent)"
