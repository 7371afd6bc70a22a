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

The other tiers (issue #21): :func:`solve_dqsys_tier` solves in float64, mp or ball, by the
paper's route (conditions, rank conditions and formula evaluated in the tier with the tolerance
``TOLERANCE_FACTOR * max(m, n, k, l) * eps``, :func:`numeric.dqsys.numerical_evaluation`) and by the
minimal-norm least-squares route (:mod:`numeric.dqsys_structured`, or the dense real system).
Consistency is certified only by the exact reference (:func:`exact_verdict`); without it, it is the
tier's numerical judgement and ``consistency_basis`` says so.  The ball tier encloses the exact
solution.  The command line runs the reference within a time budget: :func:`solve_dqsys_numerically`,
then :func:`exact_verdict` or :func:`refined_verdict`, then :func:`with_verdict`.

Examples
--------
>>> from dqverify.numeric.notation import parse_text
>>> m = parse_text("A = [2, 0 ; 0, 1]\\nB = [0, 1 ; 1, 0]")
>>> solve_dqsys(m["A"], m["B"]).consistent
True
>>> s = solve_dqsys(m["A"], m["B"], eta="j")   # X = A^-1 B is not symmetric
>>> s.consistent, s.certificate["rank"] < s.certificate["rank_augmented"]
(False, True)
>>> from dqverify.numeric.tiers import FLOAT64
>>> f = solve_dqsys_tier(m["A"], m["B"], tier=FLOAT64)   # certified by the exact reference (32 unknowns)
>>> f.consistent, f.consistency_basis.startswith("exact ranks over Q"), f.X_source
(True, True, 'formula')
>>> g = solve_dqsys_tier(m["A"], m["B"], tier=FLOAT64, certify=False)
>>> g.consistent, "NOT certified" in g.consistency_basis
(True, True)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from .matrices import DQMatrix, QMatrix
from .tiers import EXACT, Tier

__all__ = ["DQSysSolution", "DQSysInputError", "solve_dqsys", "check_problem", "MAX_UNKNOWNS", "ETAS",
           "DQSysTierSolution", "solve_dqsys_tier", "solve_dqsys_numerically", "exact_verdict", "with_verdict",
           "refined_verdict", "verdict_digits", "exact_cost_estimate", "exact_minimal_norm", "exact_conditions",
           "TOLERANCE_FACTOR"]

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


def _check_matrix(name: str, M: Any, any_tier: bool) -> DQMatrix:
    if not isinstance(M, DQMatrix):
        raise DQSysInputError(f"{name} must be a DQMatrix, got {type(M).__name__}")
    if not any_tier and not M.tier.is_exact:
        raise DQSysInputError(f"{name} is in the {M.tier.describe()} tier; solve_dqsys is exact only "
                              f"(convert with .to_tier(EXACT), or use solve_dqsys_tier)")
    if 0 in M.shape:
        raise DQSysInputError(f"{name} is {_shape(M)}; matrices must have at least one row and column")
    return M


def check_problem(A, B, C, D, eta, *, any_tier: bool = False) -> tuple[tuple[int, int], tuple[str, ...]]:
    """Check which equations are given and that the sizes conform; return (shape of X, equations).

    ``any_tier=False`` also insists on the exact tier (:func:`solve_dqsys`).  Raises
    :class:`DQSysInputError` with a message naming the sizes.
    """
    return _x_shape(A, B, C, D, eta, any_tier)


def _x_shape(A, B, C, D, eta, any_tier: bool = False) -> tuple[tuple[int, int], tuple[str, ...]]:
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
            _check_matrix(name, M, any_tier)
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


def _zeros(shape: tuple[int, int], tier: Tier = EXACT) -> QMatrix:
    return QMatrix.zeros(*shape, tier)


def _formula(A, B, C, D, eta, x_shape) -> tuple[DQMatrix, str]:
    """The paper's formula with every free parameter zero (in the tier of the matrices)."""
    from . import dqsys

    Z = _zeros(x_shape, next(M for M in (A, C) if M is not None).tier)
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
        x = EXACT.min_norm_solve(M, b)                 # fraction-free flint: M^+ b without forming M^+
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


# --- every tier: the paper's route, least squares, and what certifies consistency -----------------

#: The relative tolerance of the numerical judgements of a rounding tier is this many times
#: ``max(m, n, k, l) * eps`` (float64: about 2.2e-13 per dimension; mp: the same multiple of its eps).
TOLERANCE_FACTOR = 1000


@dataclass(frozen=True)
class DQSysTierSolution:
    """The answer of :func:`solve_dqsys_tier` in a float64, mp or ball tier.

    ``consistent`` is certified (``consistency_basis`` says by what) when ``reference``, the exact
    solve of the input as given, exists; otherwise it is the numerical judgement
    ``backward_error <= tolerance["relative"]`` of the minimal-norm least-squares solution, and
    ``consistency_basis`` says so.  ``conditions`` and ``rank_conditions`` are the paper's, evaluated in
    the tier with the tolerance of ``tolerance`` (floating tiers) or exactly (ball); ``X_formula`` is the
    paper's formula with free parameters zero, evaluated in the tier; ``X_min_norm`` the minimal-norm
    least-squares solution.  ``X`` is the formula's when the problem is consistent and the formula
    solves it (by the exact reference where there is one, else numerically), else ``X_min_norm``.
    """

    tier: Tier
    equations: tuple[str, ...]
    eta: str | None
    consistent: bool
    consistency_basis: str
    numerical_consistent: bool | None      # the tier's own judgement (None: ball, which has none)
    certificate: dict | None
    solution_set_dimension: int | None
    dimension_basis: str
    X: DQMatrix
    X_source: str
    formula: str
    formula_agrees: bool | None            # the tier's numerical judgement (None: not evaluated)
    formula_backward_error: float | None
    X_formula: DQMatrix | None
    X_min_norm: DQMatrix
    conditions: dict
    rank_conditions: dict
    tolerance: dict
    residual_FR: Any
    backward_error: float | None
    method: str
    solver: dict | None
    reference: DQSysSolution | None = None
    inputs: tuple = ()                     # A, B, C, D as given (the references take them exactly)
    verdict: dict | None = None            # the exact reference as plain data (exact_verdict)

    @property
    def sizes(self) -> dict[str, int]:
        n, k = self.X.shape
        return {"n": n, "k": k}


def _pow2(value: float) -> Fraction:
    """The power of two nearest ``value`` (> 0), as an exact rational: scaling by it is exact in binary tiers."""
    if not value > 0 or not math.isfinite(value):
        return Fraction(1)
    exponent = round(math.log2(value))
    return Fraction(2) ** exponent


def _max_abs(M: DQMatrix | None) -> float:
    return 0.0 if M is None else float(M.tier.max_abs(M.data))


def _backward_error(A, B, C, D, X: DQMatrix) -> tuple[Any, float]:
    """``||r||`` and the normwise backward error ``||r|| / (||M|| ||X|| + ||b||)`` with
    ``||M|| = sqrt(||A||^2 + ||C||^2)`` (F^R norms), in X's tier."""
    tier = X.tier
    # mp products are slow in mpmath: a non-native rounding tier sums exactly (flint) and rounds once
    work = EXACT if tier.floating and not tier.native else tier
    A, B, C, D, Xw = (None if M is None else M.to_tier(work) for M in (A, B, C, D, X))
    with work.context():
        r2, b2, m2 = work.scalar(0), work.scalar(0), work.scalar(0)
        for M, N, image in ((A, B, None if A is None else A @ Xw), (C, D, None if C is None else Xw @ C)):
            if M is None:
                continue
            flat = (image - N).data.ravel()
            r2 = r2 + np.dot(flat, flat)
            b2 = b2 + np.dot(N.data.ravel(), N.data.ravel())
            m2 = m2 + np.dot(M.data.ravel(), M.data.ravel())
        x2 = np.dot(Xw.data.ravel(), Xw.data.ravel())
    with tier.context():
        r2, b2, m2, x2 = (tier.scalar(v) for v in (r2, b2, m2, x2))
        residual = tier.sqrt(r2, nonnegative=True)
        scale = tier.sqrt(m2, nonnegative=True) * tier.sqrt(x2, nonnegative=True) + tier.sqrt(b2, nonnegative=True)
        error = float(residual / scale) if scale > 0 else float(residual)
    return residual, error


def _judge(terms: dict, tol: float | None) -> dict:
    """Each paper condition ``(lhs, its terms)`` as {"holds", "size"}: exactly zero (certified tiers)
    or ``max|lhs| <= tol * max(1, max|terms|)`` (rounding tiers; the data are normalized to unit size)."""
    out = {}
    for name, (lhs, parts) in terms.items():
        if lhs.tier.floating:
            size = float(lhs.tier.max_abs(lhs.data))
            scale = max([1.0] + [float(p.tier.max_abs(p.data)) for p in parts])
            out[name] = {"holds": bool(size <= tol * scale), "size": size / scale}
        else:
            exact = lhs.to_tier(EXACT) if not lhs.tier.is_exact else lhs
            out[name] = {"holds": bool(exact.is_zero()), "size": None}
    return out


def _paper_route(A, B, C, D, eta, x_shape, tol):
    """The paper's conditions, rank conditions and formula (free parameters 0) in the matrices' tier.

    The data are first scaled by powers of two (exact in binary tiers) so that A, C and the larger of
    B, D have largest entry about 1; ``numerical_evaluation(tol)`` then makes singular values <= tol
    (absolute, on that scale) count as zero in every Moore-Penrose inverse and rank of the formulas.
    The solution set of a consistent problem scales along, ``X = beta X'``.
    """
    from . import dqsys

    alpha = _pow2(_max_abs(A)) if A is not None else Fraction(1)
    gamma = _pow2(_max_abs(C)) if C is not None else Fraction(1)
    beta = _pow2(max(_max_abs(B) / float(alpha) if A is not None else 0.0,
                     _max_abs(D) / float(gamma) if C is not None else 0.0))
    A1 = None if A is None else A.scale(1 / alpha)
    B1 = None if B is None else B.scale(1 / (alpha * beta))
    C1 = None if C is None else C.scale(1 / gamma)
    D1 = None if D is None else D.scale(1 / (gamma * beta))
    tier = (A1 if A1 is not None else C1).tier
    Z = _zeros(x_shape, tier)
    with dqsys.numerical_evaluation(tol if tier.floating else 0):
        if eta is not None:
            t32, _, general = dqsys.corollary35(A1, B1, eta)
            terms = dqsys.corollary35_terms(A1, B1, eta, t32)
            ranks: dict = {}
            X = general(Z, Z, Z, Z, Z)
            name = "Corollary 3.5, (X~ + X~^{eta*})/2 with (3.22)-(3.24), U, U1..U5 = 0"
        elif A is not None and C is not None:
            t32 = dqsys.theorem32(A1, B1, C1, D1)
            terms, ranks = t32.matrix_condition_terms(), t32.rank_conditions()
            X = t32.general(Z, Z, Z, Z, Z)
            name = "Theorem 3.2 (3.8)-(3.10), U1..U5 = 0"
        elif A is not None:
            _, ranks, general = dqsys.corollary33(A1, B1)
            terms, X = dqsys.corollary33_terms(A1, B1), general(Z, Z)
            name = "Corollary 3.3, W1 = W2 = 0"
        else:
            _, ranks, general = dqsys.corollary34(C1, D1)
            terms, X = dqsys.corollary34_terms(C1, D1), general(Z, Z)
            name = "Corollary 3.4, U1 = U2 = 0"
        conditions = _judge(terms, tol)
    rank_conditions = {key: {"ranks": [int(left), int(right)], "holds": int(left) == int(right)}
                       for key, (left, right) in ranks.items()}
    return conditions, rank_conditions, X.scale(beta), name


def exact_conditions(A, B, C, D, eta=None) -> tuple[dict, dict]:
    """The paper's conditions and rank conditions of the problem, decided exactly (the input taken exactly):
    ``({name: {"holds", "size": None}}, {name: {"ranks": [left, right], "holds"}})``."""
    A, B, C, D = (None if M is None else M.to_tier(EXACT) for M in (A, B, C, D))
    x_shape, _ = _x_shape(A, B, C, D, eta)
    conditions, ranks, _, _ = _paper_route(A, B, C, D, eta, x_shape, None)
    return conditions, ranks


def exact_minimal_norm(A, B, C, D, eta=None) -> DQMatrix:
    """The exact minimal F^R-norm least-squares solution (eta: over eta-Hermitian X), by the real system
    (fraction-free flint, :meth:`numeric.tiers.ExactTier.min_norm_solve`); the input is taken exactly."""
    from .dqsys import system_matrix

    A, B, C, D = (None if M is None else M.to_tier(EXACT) for M in (A, B, C, D))
    x_shape, _ = _x_shape(A, B, C, D, eta)
    if eta is not None:                 # system (3.26): its minimal-norm solution is eta-Hermitian
        C, D = A.eta_conjugate(eta), B.eta_conjugate(eta)
    x = EXACT.min_norm_solve(system_matrix(A, C, x_shape), _rhs(B, D))
    X = DQMatrix(np.asarray(x).reshape(8, *x_shape), EXACT)
    return X if eta is None else (X + X.eta_conjugate(eta)).scale(Fraction(1, 2))


def _dense_minimal_norm(A, B, C, D, eta, x_shape) -> DQMatrix:
    """Minimal-norm least squares on the real system in the matrices' tier (brute force)."""
    from .dqsys import system_matrix

    if eta is not None:
        C, D = A.eta_conjugate(eta), B.eta_conjugate(eta)
    tier = A.tier if A is not None else C.tier
    x = tier.min_norm_solve(system_matrix(A, C, x_shape), _rhs(B, D))
    X = DQMatrix(np.asarray(x).reshape(8, *x_shape), tier)
    return X if eta is None else (X + X.eta_conjugate(eta)).scale(Fraction(1, 2))


def solve_dqsys_tier(A: DQMatrix | None = None, B: DQMatrix | None = None, C: DQMatrix | None = None,
                     D: DQMatrix | None = None, *, tier: Tier, eta: str | None = None, method: str = "structured",
                     certify: bool | None = None, paper_route: bool = True) -> DQSysTierSolution:
    """Solve ``AX = B, XC = D`` (one of them; or eta-Hermitian ``AX = B``) in a float64, mp or ball tier.

    Parameters
    ----------
    A, B, C, D : DQMatrix or None
        As for :func:`solve_dqsys`, in any tier: *the input as given*.  They are converted to ``tier``
        for the computation; the exact reference (certificate) is computed from their exact values.
    tier : Tier
        float64 or mp (rounding), or ball.  The exact tier is :func:`solve_dqsys`.
    method : {"structured", "dense"}
        How the minimal-norm least-squares solution is computed in a rounding tier:
        :func:`numeric.dqsys_structured.solve_dqsys_structured` (never forms the real system; mp by
        refinement with exact residuals), or the tier's pseudoinverse of the real ``8nk``-unknown system.
        The ball tier encloses the exact solution (``method`` is ignored).
    certify : bool or None
        Compute the exact reference (:func:`exact_verdict`: ranks over Q of the input as given): the
        certificate of consistency, the solution-set dimension and the digits of agreement.  Default:
        when ``8nk <= MAX_UNKNOWNS``.  The ball tier always computes it (it encloses the exact solution).
    paper_route : bool
        Evaluate the paper's conditions and formula in the tier (floating: with the tolerance).

    What certifies consistency: the exact reference when it was computed (``consistency_basis`` says
    "exact ranks over Q of the input as given"); otherwise ``consistent`` is a *numerical judgement*,
    and ``consistency_basis`` says so: the normwise backward error of the minimal-norm least-squares
    solution, ``||r|| / (||M|| ||X|| + ||b||)`` with ``||M|| = sqrt(||A||^2 + ||C||^2)``, at most the
    tolerance ``TOLERANCE_FACTOR * max(m, n, k, l) * eps`` of the tier.
    """
    x_shape, _ = _x_shape(A, B, C, D, eta, any_tier=True)
    unknowns = 8 * x_shape[0] * x_shape[1]
    certify = (unknowns <= MAX_UNKNOWNS) if certify is None else certify
    solution = solve_dqsys_numerically(A, B, C, D, tier=tier, eta=eta, method=method, paper_route=paper_route)
    if certify and not tier.encloses:
        solution = with_verdict(solution, exact_verdict(solution))
    return solution


def solve_dqsys_numerically(A=None, B=None, C=None, D=None, *, tier: Tier, eta: str | None = None,
                            method: str = "structured", paper_route: bool = True,
                            maxiter: int | None = None) -> DQSysTierSolution:
    """The first half of :func:`solve_dqsys_tier`, without the exact reference (except in the ball tier,
    whose answer *is* the exact one enclosed): consistency is the tier's numerical judgement.
    :func:`with_verdict` adds a reference computed later (the command line runs it within a budget)."""
    from .dqsys_structured import solve_dqsys_structured

    x_shape, equations = _x_shape(A, B, C, D, eta, any_tier=True)
    n, k = x_shape
    unknowns = 8 * n * k
    if tier.is_exact:
        raise DQSysInputError("the exact tier is solve_dqsys (brute force over Q)")
    if method not in ("structured", "dense"):
        raise DQSysInputError(f"method must be 'structured' or 'dense', not {method!r}")
    inputs = (A, B, C, D)                  # as given; taken exactly (to_tier(EXACT)) where a reference needs it
    if tier.encloses and unknowns > MAX_UNKNOWNS:
        raise DQSysInputError(f"the ball tier encloses the exact solution: it needs the exact solve, limited to "
                              f"{MAX_UNKNOWNS} real unknowns (this problem has {unknowns})")
    given = tuple(None if M is None else M.to_tier(tier) for M in (A, B, C, D))
    dims = max([n, k] + [d for M in (A, C) if M is not None for d in M.shape])
    tol = float(TOLERANCE_FACTOR * dims * tier.eps) if tier.floating else None
    tolerance = {"relative": tol,
                 "rule": (f"{TOLERANCE_FACTOR} * max(m, n, k, l) * eps of {tier.describe()}: consistency and "
                          "'formula solves it' when the normwise backward error ||r|| / (||M|| ||X|| + ||b||) "
                          "is at most this; a paper condition holds when max|lhs| <= this * max(1, max|terms|) "
                          "after scaling A, C and max(B, D) to unit size; singular values of the formulas' "
                          "inverses and ranks count as zero below max(this, 4 max(rows, cols) eps ||.||_F)")
                 if tier.floating else "none: ranks and conditions are decided exactly (the ball tier "
                                       "encloses the exact solution)"}
    solver = None
    Ag, Bg, Cg, Dg = given
    res_C, res_D = (None, None) if eta is not None else (Cg, Dg)
    reference = None
    conditions: dict = {}
    rank_conditions: dict = {}
    X_formula, formula_error, formula_agrees = None, None, None
    formula = _formula_name(A, C, eta).split(" (")[0]
    if tier.encloses:                     # the exact solution, enclosed; conditions decided exactly
        exact_inputs = _exactly(inputs)
        reference = solve_dqsys(*exact_inputs, eta=eta)
        exact_ls = reference.X if not reference.consistent else exact_minimal_norm(*exact_inputs, eta=eta)
        X_ls, method = exact_ls.to_tier(tier), "exact (enclosed in balls)"
        conditions, rank_conditions, _, _ = _paper_route(*exact_inputs, eta, x_shape, None)
        if reference.consistent and reference.formula_agrees:
            X_formula = reference.X.to_tier(tier)
        formula = reference.formula
        formula_agrees = reference.formula_agrees if reference.consistent else None
    else:
        if method == "structured":
            structured = solve_dqsys_structured(Ag, Bg, Cg, Dg, eta=eta, maxiter=maxiter)   # LSQR limit
            X_ls, solver = structured.X, structured.details
        else:
            X_ls = _dense_minimal_norm(Ag, Bg, Cg, Dg, eta, x_shape)
        if paper_route:
            conditions, rank_conditions, X_formula, formula = _paper_route(Ag, Bg, Cg, Dg, eta, x_shape, tol)
            _, formula_error = _backward_error(Ag, Bg, res_C, res_D, X_formula)
            formula_agrees = bool(formula_error <= tol) and (eta is None or X_formula.eta_conjugate(eta) == X_formula)
        else:
            formula += " (not evaluated in this tier at this size)"
    _, ls_error = _backward_error(Ag, Bg, res_C, res_D, X_ls)
    numerical = bool(ls_error <= tol) if tier.floating else None
    if reference is not None:
        consistent = reference.consistent
        basis = "exact ranks over Q of the input as given (the ball tier encloses the exact solution)"
        dimension, dimension_basis = reference.solution_set_dimension, "exact ranks over Q"
    else:
        consistent = bool(numerical)
        basis = (f"numerical judgement in {tier.describe()}, NOT certified: backward error {ls_error:.3g} of the "
                 f"minimal-norm least-squares solution {'<=' if consistent else '>'} tolerance {tol:.3g}")
        if solver is not None and solver.get("injective"):
            dimension, dimension_basis = 0, (f"numerical: with singular values <= "
                                             f"{solver['singular_value_cutoff']:.3g} counted as 0, the standard "
                                             "parts make the map injective")
        else:
            dimension, dimension_basis = None, "not determined without the exact reference"
    trust_formula = reference.formula_agrees if reference is not None else formula_agrees
    X, source = _choose(consistent, bool(trust_formula), X_formula, X_ls, method)
    residual, error = _backward_error(Ag, Bg, res_C, res_D, X)
    return DQSysTierSolution(
        tier=tier, equations=equations, eta=eta, consistent=consistent, consistency_basis=basis,
        numerical_consistent=numerical, certificate=None if reference is None else dict(reference.certificate),
        solution_set_dimension=dimension, dimension_basis=dimension_basis, X=X, X_source=source, formula=formula,
        formula_agrees=formula_agrees, formula_backward_error=formula_error, X_formula=X_formula, X_min_norm=X_ls,
        conditions=conditions, rank_conditions=rank_conditions, tolerance=tolerance, residual_FR=residual,
        backward_error=error, method=method, solver=solver, reference=reference, inputs=inputs,
        verdict=None if reference is None else _verdict_of(reference, X, source, X_formula, X_ls, inputs, eta))


def _exactly(matrices: tuple) -> tuple:
    return tuple(M if M is None or M.tier.is_exact else M.to_tier(EXACT) for M in matrices)


def _choose(consistent: bool, formula_solves: bool, X_formula, X_ls, method: str):
    """X and where it came from: the formula's when it solves a consistent problem, else minimal norm."""
    if consistent and X_formula is not None and formula_solves:
        return X_formula, "formula"
    if consistent:
        return X_ls, ("minimal-norm solution (" + method + ")" + ("" if X_formula is None else
                      ": the formula does not solve the problem"))
    return X_ls, f"minimal-norm least squares ({method}): the problem is inconsistent"


def _digits(candidate: DQMatrix, reference: DQMatrix) -> float:
    from .agreement import agreement_digits

    try:
        return float(agreement_digits(candidate, reference))
    except (OverflowError, ValueError):
        return 0.0


def _verdict_of(reference: DQSysSolution, X, source, X_formula, X_ls, inputs, eta) -> dict:
    """Plain data (picklable) from an exact reference: the certificate and the digits of agreement of the
    formula's X and of the minimal-norm X with their exact counterparts (computed only where needed)."""
    verdict = {"kind": "exact", "consistent": bool(reference.consistent),
               "certificate": {key: int(v) for key, v in reference.certificate.items()},
               "solution_set_dimension": int(reference.solution_set_dimension),
               "formula_agrees": bool(reference.formula_agrees), "X_source": reference.X_source,
               "formula": reference.formula, "digits_formula": None, "digits_min_norm": None}
    if reference.formula_agrees and X_formula is not None:
        verdict["digits_formula"] = _digits(X_formula, reference.X)
    uses_min_norm = not (reference.consistent and reference.formula_agrees and X_formula is not None)
    if uses_min_norm:
        exact_ls = reference.X if not reference.consistent else exact_minimal_norm(*inputs, eta=eta)
        verdict["digits_min_norm"] = _digits(X_ls, exact_ls)
    return verdict


def exact_verdict(solution: DQSysTierSolution) -> dict:
    """The exact reference of ``solution``'s input (:func:`solve_dqsys` of its exact values), as plain
    data for :func:`with_verdict`: consistency, certificate, dimension, whether the paper's formula solves
    it exactly, and the digits of ``X_formula`` / ``X_min_norm`` against their exact counterparts."""
    reference = solve_dqsys(*_exactly(solution.inputs), eta=solution.eta)
    return _verdict_of(reference, solution.X, solution.X_source, solution.X_formula, solution.X_min_norm,
                       solution.inputs, solution.eta)


def with_verdict(solution: DQSysTierSolution, verdict: dict) -> DQSysTierSolution:
    """``solution`` with its consistency certified by an exact ``verdict`` (:func:`exact_verdict`): X is
    re-chosen (the formula's when the exact reference says it solves the problem) and the basis says
    how the tier's own judgement compared."""
    import dataclasses

    consistent = verdict["consistent"]
    basis = "exact ranks over Q of the input as given (exact reference solve)"
    if solution.numerical_consistent is not None and solution.numerical_consistent != consistent:
        tol = solution.tolerance["relative"]
        basis += (f"; the {solution.tier.describe()} judgement (tolerance {tol:.3g}) says "
                  f"{'consistent' if solution.numerical_consistent else 'inconsistent'}")
    X, source = _choose(consistent, verdict["formula_agrees"], solution.X_formula, solution.X_min_norm,
                        solution.method)
    Ag, Bg, Cg, Dg = (None if M is None else M.to_tier(solution.tier) for M in solution.inputs)
    if solution.eta is not None:
        Cg = Dg = None
    residual, error = _backward_error(Ag, Bg, Cg, Dg, X)
    return dataclasses.replace(solution, consistent=consistent, consistency_basis=basis,
                               certificate=dict(verdict["certificate"]),
                               solution_set_dimension=verdict["solution_set_dimension"],
                               dimension_basis="exact ranks over Q", X=X, X_source=source, residual_FR=residual,
                               backward_error=error, verdict=verdict)


def verdict_digits(solution: DQSysTierSolution) -> tuple[float | None, str]:
    """Digits of agreement of ``solution.X`` with its exact counterpart, and what that counterpart is."""
    verdict = solution.verdict
    if verdict is None:
        return None, "no exact reference"
    if solution.X_source == "formula":
        return verdict["digits_formula"], "the exact solution (the paper's formula evaluated over Q)"
    return verdict["digits_min_norm"], "the exact minimal-norm least-squares solution"


def exact_cost_estimate(A=None, B=None, C=None, D=None, eta: str | None = None) -> float:
    """Predicted seconds of :func:`solve_dqsys` on this machine class: building and reducing the real
    system grows as ``g^2`` for ``g = 8nk`` real unknowns, and with the bits ``b`` of the inputs' largest
    numerator plus denominator; measured on 2 cores, ``0.1 + 3.5e-5 g^2 (1 + b / 12)`` s (integers
    n = 2..8: 0.12 .. 10.7 s; 17-digit inputs at n = 4: 4.2 s)."""
    x_shape, _ = _x_shape(A, B, C, D, eta, any_tier=True)
    g = 8 * x_shape[0] * x_shape[1]
    bits = 1
    for M in _exactly((A, B, C, D)):
        if M is None:
            continue
        for v in M.data.flat:
            if v:
                bits = max(bits, int(v.p).bit_length() + int(v.q).bit_length())
    return 0.1 + EXACT_SECONDS_PER_UNIT * g * g * (1 + bits / 12)


#: The constant of :func:`exact_cost_estimate` (seconds per squared unknown, 2-core machine).
EXACT_SECONDS_PER_UNIT = 3.5e-5


def refined_verdict(solution: DQSysTierSolution, digits: int) -> dict:
    """A reference computed independently of the tier's arithmetic: the minimal-norm least-squares
    solution refined with exact residuals in ``mp_tier(digits)``
    (:func:`numeric.dqsys_structured.solve_dqsys_structured`), and the digits of ``solution.X_min_norm``
    against it (and of ``solution.X`` when that is the minimal-norm solution).  No certificate: it does
    not decide consistency; its backward error is reported."""
    from .dqsys_structured import solve_dqsys_structured
    from .tiers import mp_tier

    fine = mp_tier(int(digits))
    given = [None if M is None else M.to_tier(fine) for M in solution.inputs]
    refined = solve_dqsys_structured(*given, eta=solution.eta)
    history = refined.details.get("history") or [0.0]
    known = float(fine.digits) if refined.details.get("converged") else \
        max(0.0, min(float(fine.digits), -math.log10(max(history[-1], 1e-300))))
    Ag, Bg, Cg, Dg = given
    if solution.eta is not None:
        Cg = Dg = None
    _, error = _backward_error(Ag, Bg, Cg, Dg, refined.X)
    return {"kind": "refined", "digits_min_norm": min(_digits(solution.X_min_norm, refined.X), known),
            "digits_X": min(_digits(solution.X, refined.X), known),
            "reference_digits": known, "reference_backward_error": error,
            "reference_converged": bool(refined.details.get("converged")),
            "reference_method": refined.details["strategy"]}
