"""AX - YB = C over dual quaternions (paper axyb, Theorems 3.5 and 3.6, Algorithms 4.1 and 4.3).

Everything is written once against a tier.  The real linear system is

    [U V] (psi^c(V_r(X)); psi^c(V_r(Y))) = psi^c(V_r(C)),    U = psi(A (x) I_p),
    V = -N psi(I_m (x) B^H) N,

with ``N`` a block sign matrix.  The paper prints ``N1 = diag[I, -I, -I, -I, -I, -I, -I, -I]``
(and an ``N2`` that the OCR shows with seven blocks, read as the same pattern with eight);
conjugation of a dual quaternion flips the i, j, k parts of *both* the standard and the dual
part, which needs ``diag[I, -I, -I, -I, I, -I, -I, -I]`` (the ``N3`` of Theorem 3.6).  Both
forms are built here (``form="printed"`` or ``"corrected"``) so that the registry can check
each; :func:`brute_force_matrix` builds the matrix column by column from the linear map
itself, sharing no code with the formula.

Hermitian case (Theorem 3.6).  Printed (11) takes the minimal *Euclidean* norm of the
coordinates (X^, Y^) of the GH-representation.  ``H_D`` is not an isometry (the off-diagonal
basis matrices have norm sqrt 2), so that is not the minimal F^R-norm.  The corrected solver
minimizes the F^R-norm: with ``P`` the orthogonal projector onto the Hermitian subspace,
``z = (M P)^+ c`` (all rational, so exact in the exact tier).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dqverify.conventions import CONJUGATION_SIGNS_DQ, N1_PRINTED_SIGNS, N2_PRINTED_SIGNS
from .matrices import DQMatrix
from .tiers import EXACT, Tier, common_tier

__all__ = [
    "PRINTED_N1_SIGNS",
    "PRINTED_N2_SIGNS",
    "CORRECTED_SIGNS",
    "FORMS",
    "sign_rows",
    "coefficient_blocks",
    "coefficient_matrix",
    "brute_force_matrix",
    "rhs_vector",
    "hermitian_basis_matrix",
    "hermitian_projector",
    "hermitian_from_coordinates",
    "hermitian_coordinates",
    "AXYBSolution",
    "solve_axyb",
    "solve_axyb_hermitian",
    "project_hermitian",
    "axyb_certificate",
    "general_solution",
    "exact_certificate",
    "residual_fr",
    "unknowns_from_vector",
    "perturbation_norm_bound",
]

#: Paper axyb, Theorem 3.5 as printed: N1 = diag[I, -I x 7]; N2 in its only conformable reading.
PRINTED_N1_SIGNS = N1_PRINTED_SIGNS
PRINTED_N2_SIGNS = N2_PRINTED_SIGNS
#: The conjugation signs (equal to N3 of Theorem 3.6).
CORRECTED_SIGNS = CONJUGATION_SIGNS_DQ
FORMS = ("printed", "corrected")


def sign_rows(matrix: np.ndarray, signs, block: int) -> np.ndarray:
    """``diag(signs (x) I_block) @ matrix`` without forming the diagonal matrix."""
    out = matrix.copy()
    for index, sign in enumerate(signs):
        if sign < 0:
            out[index * block:(index + 1) * block] = -out[index * block:(index + 1) * block]
    return out


def _sign_cols(matrix: np.ndarray, signs, block: int) -> np.ndarray:
    return sign_rows(matrix.T, signs, block).T


def coefficient_blocks(A: DQMatrix, B: DQMatrix, form: str = "corrected") -> tuple[np.ndarray, np.ndarray]:
    """``U = psi(A (x) I_p)`` and ``V = -N1 psi(I_m (x) B^H) N2`` (Theorem 3.5)."""
    if form not in FORMS:
        raise ValueError(f"form must be one of {FORMS}")
    (m, n), (n2, p) = A.shape, B.shape
    if n != n2:
        raise ValueError(f"A is {m}x{n} and B is {n2}x{p}: A needs as many columns as B has rows")
    tier = A.tier
    U = A.kron_identity_right(p).psi()
    core = B.H.kron_identity_left(m).psi()                       # 8mp x 8mn
    left, right = (PRINTED_N1_SIGNS, PRINTED_N2_SIGNS) if form == "printed" else (CORRECTED_SIGNS, CORRECTED_SIGNS)
    with tier.context():
        V = -_sign_cols(sign_rows(core, left, m * p), right, m * n)
    return U, V


def coefficient_matrix(A: DQMatrix, B: DQMatrix, form: str = "corrected") -> np.ndarray:
    """``[U V]``, of size 8mp x 8n(p + m)."""
    U, V = coefficient_blocks(A, B, form)
    return np.hstack([U, V])


def _unit_dq(shape: tuple[int, int], comp: int, i: int, j: int, tier: Tier) -> DQMatrix:
    data = tier.zeros((8, *shape))
    data[comp, i, j] = tier.scalar(1)
    return DQMatrix(data, tier)


def rhs_vector(C: DQMatrix) -> np.ndarray:
    """``psi^c(V_r(C))``."""
    return C.vec_rows().psi_c()


def brute_force_matrix(A: DQMatrix, B: DQMatrix) -> np.ndarray:
    """The matrix of ``(X, Y) -> psi^c(V_r(AX - YB))``, one column per real unknown, in the order
    ``psi^c(V_r(X))`` then ``psi^c(V_r(Y))``.  Shares no code with :func:`coefficient_matrix`."""
    (m, n), (_, p) = A.shape, B.shape
    tier = A.tier
    columns = []
    zero_x, zero_y = DQMatrix.zeros(n, p, tier), DQMatrix.zeros(m, n, tier)
    for comp in range(8):                       # psi^c order: component, then V_r (row-major) index
        for i in range(n):
            for j in range(p):
                columns.append(rhs_vector(A @ _unit_dq((n, p), comp, i, j, tier) - zero_y @ B))
    for comp in range(8):
        for i in range(m):
            for j in range(n):
                columns.append(rhs_vector(A @ zero_x - _unit_dq((m, n), comp, i, j, tier) @ B))
    return np.hstack(columns)


# --- Hermitian structure (Lemma 3.2, Definition 3.3, Theorem 3.4) --------------------------------

def _hermitian_coordinate_list(n: int) -> list[tuple[int, int, int]]:
    """Coordinates (component, u, v) of X^ in the paper's order: for each of the 8 components,
    the upper triangle row by row (diagonal included for the real parts 0 and 4, which are
    symmetric; excluded for the i, j, k parts, which are antisymmetric)."""
    coords = []
    for comp in range(8):
        symmetric = comp in (0, 4)
        for u in range(n):
            for v in range(u if symmetric else u + 1, n):
                coords.append((comp, u, v))
    return coords


def _hermitian_unit(n: int, comp: int, u: int, v: int, tier: Tier) -> DQMatrix:
    data = tier.zeros((8, n, n))
    one = tier.scalar(1)
    data[comp, u, v] = one
    if u != v:
        data[comp, v, u] = one if comp in (0, 4) else -one
    return DQMatrix(data, tier)


def hermitian_basis_matrix(n: int, tier: Tier = EXACT) -> np.ndarray:
    """``H_D`` (8n^2 x (4n^2 - 2n)): column k is ``psi^c(V_r(E_k))`` for the k-th Hermitian basis
    matrix, built from the map itself (the symbolic layer builds it from H1, H2 blocks)."""
    columns = [rhs_vector(_hermitian_unit(n, *c, tier)) for c in _hermitian_coordinate_list(n)]
    if not columns:
        return tier.zeros((8 * n * n, 0))
    return np.hstack(columns)


def hermitian_coordinates(X: DQMatrix) -> np.ndarray:
    """``X^`` of a Hermitian X (column vector), the inverse of :func:`hermitian_from_coordinates`."""
    n = X.shape[0]
    return np.array([[X.data[c, u, v]] for c, u, v in _hermitian_coordinate_list(n)], dtype=object)


def hermitian_from_coordinates(coords: np.ndarray, n: int, tier: Tier) -> DQMatrix:
    """The n x n Hermitian DQ matrix with GH coordinates ``coords`` (the inverse of :func:`hermitian_coordinates`)."""
    data = tier.zeros((8, n, n))
    with tier.context():
        for value, (c, u, v) in zip(np.asarray(coords).ravel(), _hermitian_coordinate_list(n)):
            data[c, u, v] = value
            if u != v:
                data[c, v, u] = value if c in (0, 4) else -value
    return DQMatrix(data, tier)


def hermitian_projector(n: int, tier: Tier = EXACT) -> np.ndarray:
    """Orthogonal projector ``H (H^T H)^-1 H^T`` onto the Hermitian subspace of psi^c(V_r(.))
    coordinates; ``H^T H`` is diagonal (entries 1 or 2), so this is rational."""
    H = hermitian_basis_matrix(n, tier)
    with tier.context():
        gram_inv = [tier.scalar(1) / sum((v * v for v in H[:, k]), tier.scalar(0)) for k in range(H.shape[1])]
        scaled = H * tier.asarray(np.array(gram_inv, dtype=object))
        return tier.matmul(scaled, H.T)


# --- solutions ---------------------------------------------------------------------------------

def unknowns_from_vector(z: np.ndarray, n: int, p: int, m: int, tier: Tier) -> tuple[DQMatrix, DQMatrix]:
    """Split ``(psi^c(V_r(X)); psi^c(V_r(Y)))`` into X (n x p) and Y (m x n)."""
    size_x = 8 * n * p
    vx = DQMatrix.from_psi_c(z[:size_x].reshape(-1, 1), tier)
    vy = DQMatrix.from_psi_c(z[size_x:].reshape(-1, 1), tier)
    return DQMatrix(vx.data.reshape(8, n, p), tier), DQMatrix(vy.data.reshape(8, m, n), tier)


def residual_fr(A: DQMatrix, B: DQMatrix, C: DQMatrix, X: DQMatrix, Y: DQMatrix) -> Any:
    """``||AX - YB - C||_{F^R}`` (its square in the exact tier, which has no square roots).

    The exact tier computes it fraction-free (:func:`_integer_scaled`): the exact solution of a
    problem with float or long decimal inputs has denominators of tens of thousands of digits,
    and products of such fractions entry by entry spend their time in gcds.
    """
    if A.tier.is_exact:
        return _exact_residual_squared(A, B, C, X, Y)
    R = A @ X - Y @ B - C
    return R.norm_FR()


def _integer_scaled(M: DQMatrix) -> tuple[DQMatrix, Any]:
    """``(Z, d)`` with ``M = Z / d``: ``Z`` integer-valued (exact tier), ``d`` the lcm of the denominators."""
    data, d = M.tier.integer_scaled(M.data)
    return DQMatrix(data, M.tier), d


def _exact_residual_squared(A, B, C, X, Y):
    """``||AX - YB - C||^2`` over integers: ``L (AX - YB - C)`` is an integer matrix for
    ``L = lcm(dA dX, dY dB, dC)``, so the square is ``||L R||^2 / L^2``."""
    tier = A.tier
    (Ai, dA), (Bi, dB), (Ci, dC), (Xi, dX), (Yi, dY) = map(_integer_scaled, (A, B, C, X, Y))
    left, right = dA * dX, dY * dB
    L = left * right // left.gcd(right)
    L = L * dC // L.gcd(dC)
    scaled = (Ai @ Xi).scale(L // left) - (Yi @ Bi).scale(L // right) - Ci.scale(L // dC)
    return scaled.norm_squared() / tier.scalar(L * L)


def exact_certificate(matrix: np.ndarray, rhs: np.ndarray) -> dict:
    """Exact ranks of the system matrix with and without the right-hand side (over Q).

    Consistent iff the ranks are equal.  The input is read exactly (floats are binary rationals).
    """
    exact_matrix = EXACT.asarray(matrix)
    exact_rhs = EXACT.asarray(rhs)
    rank = EXACT.rank(exact_matrix)
    # full row rank leaves no room for the right-hand side to raise the rank
    augmented = rank if rank == exact_matrix.shape[0] else EXACT.rank(np.hstack([exact_matrix, exact_rhs]))
    return {"rank": rank, "rank_augmented": augmented, "consistent": rank == augmented,
            "shape": list(exact_matrix.shape)}


@dataclass(frozen=True)
class AXYBSolution:
    """A solution of AX - YB = C in one tier.

    ``consistent`` is decided exactly (ranks over Q) in the exact and ball tiers; in float64
    and mp it is the numerical test (5) with the tier's tolerance, and ``certificate`` holds
    the exact ranks only when ``certify=True`` was asked for.
    """

    X: DQMatrix
    Y: DQMatrix
    tier: Tier
    consistent: bool
    consistency_basis: str
    residual: Any
    form: str
    hermitian: bool
    certificate: dict | None = None
    details: dict = field(default_factory=dict)


def _numerical_consistency(tier: Tier, M: np.ndarray, c: np.ndarray, z: np.ndarray) -> bool:
    with tier.context():
        r = M @ z - c
    scale = max(tier.max_abs(c), 1.0)
    eps = float(tier.eps)
    return tier.max_abs(r) <= 1e3 * max(M.shape) * eps * scale * max(tier.max_abs(M), 1.0)


def _consistency(tier: Tier, M, c, z, certify: bool) -> tuple[bool, str, dict | None]:
    if tier.certified or certify:        # exact and ball tiers decide consistency exactly, never by a tolerance
        cert = exact_certificate(M, c)
        basis = "exact ranks over Q" if tier.is_exact else \
            f"exact ranks over Q of the {tier.describe()} values (ball midpoints / binary floats, not the decimal input)"
        return cert["consistent"], basis, cert
    return _numerical_consistency(tier, M, c, z), f"numerical test (5) in {tier.describe()}", None


def _check_sizes(A: DQMatrix, B: DQMatrix, C: DQMatrix) -> None:
    (m, n), (n2, p), (mc, pc) = A.shape, B.shape, C.shape
    if 0 in (m, n, p):
        raise ValueError(f"empty matrix: A is {m}x{n}, B is {n2}x{p}")
    if n != n2 or (mc, pc) != (m, p):
        raise ValueError(f"sizes do not conform: A is {m}x{n}, B is {n2}x{p}, C is {mc}x{pc}; "
                         f"AX - YB = C needs A m x n, B n x p, C m x p")
    common_tier(A.tier, B.tier, C.tier, what="A, B and C must be in the same tier")


def solve_axyb(A: DQMatrix, B: DQMatrix, C: DQMatrix, form: str = "corrected", certify: bool = False) -> AXYBSolution:
    """Algorithm 4.1: test (5) and the minimal F^R-norm solution (7); the least-squares
    minimal-norm solution when the system is inconsistent."""
    _check_sizes(A, B, C)
    tier = A.tier
    (m, n), (_, p) = A.shape, B.shape
    M = coefficient_matrix(A, B, form)
    c = rhs_vector(C)
    z = tier.min_norm_solve(M, c)
    X, Y = unknowns_from_vector(z, n, p, m, tier)
    consistent, basis, cert = _consistency(tier, M, c, z, certify)
    return AXYBSolution(X, Y, tier, consistent, basis, residual_fr(A, B, C, X, Y), form, False, cert,
                        {"system_shape": list(M.shape)})


def general_solution(A: DQMatrix, B: DQMatrix, C: DQMatrix, y: np.ndarray, form: str = "corrected") -> tuple[DQMatrix, DQMatrix]:
    """Formula (6): the member ``[U V]^+ c + (I - [U V]^+ [U V]) y`` of the solution set."""
    _check_sizes(A, B, C)
    tier = A.tier
    (m, n), (_, p) = A.shape, B.shape
    M = coefficient_matrix(A, B, form)
    P = tier.pinv(M)
    with tier.context():
        z = tier.matmul(P, rhs_vector(C)) + tier.matmul(tier.identity(M.shape[1]) - tier.matmul(P, M), y)
    return unknowns_from_vector(z, n, p, m, tier)


def project_hermitian(M: np.ndarray, n: int, tier: Tier) -> np.ndarray:
    """``M diag(P, P)``, ``P`` the orthogonal projector onto the Hermitian n x n matrices
    (:func:`hermitian_projector`), by column operations instead of a product.

    ``P`` maps the coordinate (c, u, v) to half of itself plus half of its mirror (c, v, u), with the
    sign of ``X^H``: + for the real parts (components 0 and 4), - for the i, j, k parts.  So column
    (c, u, v) of ``M P`` is ``(M[:, (c, u, v)] + sign M[:, (c, v, u)]) / 2``: the diagonal stays
    for the real parts and vanishes for the others.  Exact halving: the same numbers as the product
    in every tier, at O(size of M) cost.
    """
    size = 8 * n * n
    index = np.arange(size).reshape(8, n, n)
    mirror = np.transpose(index, (0, 2, 1)).ravel()
    flip = np.array([sign < 0 for sign in CONJUGATION_SIGNS_DQ for _ in range(n * n)])
    half = tier.scalar("1/2")
    with tier.context():
        blocks = []
        for start in range(0, M.shape[1], size):
            block = M[:, start:start + size]
            partner = block[:, mirror]
            partner[:, flip] = -partner[:, flip]
            blocks.append((block + partner) * half)
        return np.hstack(blocks)


def _hermitian_system(A: DQMatrix, B: DQMatrix, C: DQMatrix, form: str):
    """The real system of Algorithm 4.3 and how its solution becomes (X, Y): ``(system, c, lift)``."""
    tier = A.tier
    n = A.shape[0]
    if A.shape != (n, n) or B.shape != (n, n):
        raise ValueError(f"the Hermitian problem needs square A, B, C of one size; got A {A.shape}, B {B.shape}")
    M = coefficient_matrix(A, B, "corrected")               # Theorem 3.6 prints V = -N3 psi N3
    c = rhs_vector(C)
    with tier.context():
        if form == "printed":
            H = hermitian_basis_matrix(n, tier)
            k = H.shape[1]
            MH = np.hstack([tier.matmul(M[:, :8 * n * n], H), tier.matmul(M[:, 8 * n * n:], H)])
            return MH, c, lambda coords: (hermitian_from_coordinates(coords[:k], n, tier),
                                          hermitian_from_coordinates(coords[k:], n, tier))
        return project_hermitian(M, n, tier), c, lambda z: unknowns_from_vector(z, n, n, n, tier)


def solve_axyb_hermitian(A: DQMatrix, B: DQMatrix, C: DQMatrix, form: str = "corrected",
                         certify: bool = False) -> AXYBSolution:
    """Algorithm 4.3: test (9) and a Hermitian solution.

    ``form="printed"`` follows (11): the minimal Euclidean norm of (X^, Y^).
    ``form="corrected"`` gives the minimal F^R-norm Hermitian (least-squares) solution:
    ``z = (M P)^+ c`` with ``M P`` from :func:`project_hermitian`.
    """
    _check_sizes(A, B, C)
    tier = A.tier
    system, c, lift = _hermitian_system(A, B, C, form)
    with tier.context():
        solution_vector = tier.min_norm_solve(system, c)
    X, Y = lift(solution_vector)
    consistent, basis, cert = _consistency(tier, system, c, solution_vector, certify)
    return AXYBSolution(X, Y, tier, consistent, basis, residual_fr(A, B, C, X, Y), form, True, cert,
                        {"system_shape": list(system.shape)})


def axyb_certificate(A: DQMatrix, B: DQMatrix, C: DQMatrix, *, hermitian: bool = False,
                     form: str = "corrected") -> dict:
    """The exact rank certificate that ``certify=True`` gives (:func:`exact_certificate` of the
    system the solver of ``form`` solves), without solving: for the command line's certificate
    beside a float64 or mp solve.  ``A``, ``B``, ``C`` in the exact tier (the input as given)."""
    _check_sizes(A, B, C)
    if hermitian:
        system, c, _ = _hermitian_system(A, B, C, form)
    else:
        system, c = coefficient_matrix(A, B, form), rhs_vector(C)
    return exact_certificate(system, c)


def perturbation_norm_bound(m: int, n: int, p: int, radius: Any, hermitian: bool = False):
    """Upper bound of ``||[dU dV]||_2`` (times ``||H_D||_2 = sqrt 2`` for the Hermitian system)
    when every real component of A (m x n) and B (n x p) moves by at most ``radius``.

    ``||psi(D)||_2 <= ||R(D_st)||_2 + ||R(D_I)||_2`` and ``||R(Q)||_2 = ||Q||_2 <= ||Q||_F``
    (R is a ``*``-homomorphism), so ``||psi(dA)||_2 <= 2 r sqrt(4mn)``; Kronecker products
    with I and the orthogonal sign matrices keep the 2-norm; ``||[P Q]||_2^2 <=
    ||P||_2^2 + ||Q||_2^2``.  Hence ``||[dU dV]||_2^2 <= 16 r^2 (mn + np)``.
    """
    from .sensitivity import sqrt_upper
    from .tiers import to_fraction

    r = to_fraction(radius)
    squared = 16 * r * r * (m * n + n * p)
    if hermitian:
        squared *= 2
    return sqrt_upper(squared)
