"""Paper axyb: mutants of the statements of Sections 1-4 (issue #13).

A mutant is the statement with one thing changed (a sign, a conjugation, a transpose for a
conjugate transpose, a size, a dropped hypothesis); ``dqverify check --mutants`` expects each to
be REFUTED.  The mutants are attached to their claims by :func:`attach` (the claims are built in
:mod:`.representations`, :mod:`.theorems` and :mod:`.algorithms`); the mutants of the examples
are in :mod:`.examples`.

Every mutant here is decided by exact random instances of the numeric engine (an independent
implementation of the algebra), so a mutant dies on its first failing instance and costs a
fraction of a second; the symbolic proofs of the claims themselves are not re-run.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from dqverify.numeric import EXACT, DQMatrix, QMatrix
from dqverify.numeric.axyb import (
    CORRECTED_SIGNS,
    PRINTED_N1_SIGNS,
    brute_force_matrix,
    coefficient_matrix,
    hermitian_basis_matrix,
    rhs_vector,
    sign_rows,
    solve_axyb,
    solve_axyb_hermitian,
    unknowns_from_vector,
)
from dqverify.proofs.authoring import (
    Check, Claim, Mutant, axyb_ground_truth, fraction_rows, hermitian_ground_truth, random_hermitian, sampled_check,
)

from .instances import axyb_instance, hermitian_instance, instance_record

__all__ = ["MUTANTS", "attach"]


def _mutant(claim_id: str, name: str, kind: str, description: str, sample, full: int = 12, quick: int = 6,
            describe: str = "exact random instances, numeric engine") -> Mutant:
    label = f"{claim_id}~{name}"
    return Mutant(name, kind, description,
                  (Check("mutated statement on exact instances", "exact",
                         sampled_check(sample, full, quick, "exact", label, describe)),))


def _same(left, right) -> bool:
    """Exact equality of two DQ matrices or exact arrays (False when the shapes differ)."""
    if isinstance(left, DQMatrix) and isinstance(right, DQMatrix):
        return left.shape == right.shape and left.exactly_equals(right)
    left, right = np.asarray(left), np.asarray(right)
    return left.shape == right.shape and bool((left == right).all())


def _identity_sample(build, part: str):
    """``build(rng, tally)`` returns (lhs, rhs, record); the mutant fails where they differ."""
    def sample(rng, tally):
        lhs, rhs, record = build(rng, tally)
        if _same(lhs, rhs):
            return None
        shapes = [list(getattr(v, "shape", np.shape(v))) for v in (lhs, rhs)]
        return {"part": part, "shapes": shapes, **record}
    return sample


def _sizes(rng, low=1, high=3, count=3):
    return tuple(int(v) for v in rng.integers(low, high + 1, size=count))


def _dq(rng, m, n):
    return DQMatrix.random_integer(m, n, rng)


def _rows(X: DQMatrix) -> list:
    return X.to_rows()


# --- Definition 2.1, Theorems 2.2, 2.3 --------------------------------------------------------------

def _left_regular_transposed(rng, tally):
    """The printed R(P) pattern transposed, as the matrix of p -> q p."""
    tally.add("quaternions")
    q, p = QMatrix.random_integer(1, 1, rng), QMatrix.random_integer(1, 1, rng)
    lhs = EXACT.matmul(q.real_representation().T, p.real_column())
    return lhs, (q @ p).real_column(), {"q": _rows(q), "p": _rows(p)}


def _left_regular_sign(rng, tally):
    """R(P) with the sign of P_2 in its first row flipped (+P_2 for -P_2)."""
    tally.add("quaternions")
    q, p = QMatrix.random_integer(1, 1, rng), QMatrix.random_integer(1, 1, rng)
    R = q.real_representation().copy()
    R[0, 1] = -R[0, 1]
    return EXACT.matmul(R, p.real_column()), (q @ p).real_column(), {"q": _rows(q), "p": _rows(p)}


def _psi_c_second_block(rng, tally):
    m, n = _sizes(rng, count=2)
    tally.add("sizes up to 3")
    X = _dq(rng, m, n)
    return X.psi_c(), X.psi()[:, n:2 * n], {"X": _rows(X)}


def _psi_order_swapped(rng, tally):
    n = int(rng.integers(1, 3))
    tally.add("square")
    X, Z = _dq(rng, n, n), _dq(rng, n, n)
    return (X @ Z).psi(), EXACT.matmul(Z.psi(), X.psi()), {"X": _rows(X), "Z": _rows(Z)}


def _psi_transposed_pattern(rng, tally):
    """psi built with the transposed block pattern is not multiplicative."""
    m, n, p = _sizes(rng, high=2)
    tally.add("sizes up to 2")
    X, Z = _dq(rng, m, n), _dq(rng, n, p)
    return _transpose_patterns(X @ Z), EXACT.matmul(_transpose_patterns(X), _transpose_patterns(Z)), \
        {"X": _rows(X), "Z": _rows(Z)}


def _transpose_patterns(M: DQMatrix) -> np.ndarray:
    """psi(M) with each R(.) block replaced by its pattern transposed: R(P)^T = R(conj P)."""
    return DQMatrix.from_parts(M.standard.conjugate(), M.dual.conjugate()).psi()


def _psi_c_conjugated(rng, tally):
    m, n, p = _sizes(rng, high=2)
    tally.add("sizes up to 2")
    X, Z = _dq(rng, m, n), _dq(rng, n, p)
    return (X.conjugate() @ Z).psi_c(), EXACT.matmul(X.psi(), Z.psi_c()), {"X": _rows(X), "Z": _rows(Z)}


def _norm_dual_dropped(rng, tally):
    m, n = _sizes(rng, count=2)
    X = _dq(rng, m, n)
    tally.add("sizes up to 3")
    column = X.psi_c()
    return np.array([[X.standard.norm_squared()]], dtype=object), EXACT.matmul(column.T, column), {"X": _rows(X)}


def _norm_psi_for_psi_c(rng, tally):
    m, n = _sizes(rng, count=2)
    X = _dq(rng, m, n)
    tally.add("sizes up to 3")
    full = X.psi()
    frobenius = sum((v * v for v in full.ravel()), EXACT.scalar(0))
    return np.array([[X.norm_squared()]], dtype=object), np.array([[frobenius]], dtype=object), {"X": _rows(X)}


# --- Definition 2.4, Lemma 2.5 ------------------------------------------------------------------

def _stp_kron_sides(rng, tally):
    """A |x B = (I (x) A)(I (x) B) (the identity on the wrong side)."""
    m, n, p = int(rng.integers(1, 3)), int(rng.integers(1, 4)), int(rng.integers(1, 4))
    if n == p:
        p = n + 1
    tally.add("n != p")
    A, B = _dq(rng, m, n), _dq(rng, p, 2)
    t = math.lcm(n, p)
    mutated = A.kron_identity_left(t // n) @ B.kron_identity_left(t // p)
    return A.stp_left(B), mutated, {"A": _rows(A), "B": _rows(B)}


def _stp_product_for_lcm(rng, tally):
    """t = n p instead of lcm(n, p)."""
    n = int(rng.integers(2, 4))
    tally.add("n = p >= 2")
    A, B = _dq(rng, 1, n), _dq(rng, n, 1)
    t = n * n
    mutated = A.kron_identity_right(t // n) @ B.kron_identity_right(t // n)
    return A.stp_left(B), mutated, {"A": _rows(A), "B": _rows(B)}


def _stp_quaternion_scalar(rng, tally):
    """Bilinearity with a dual *quaternion* scalar a (the hypothesis 'a dual number' dropped)."""
    m, n = _sizes(rng, high=2, count=2)
    tally.add("sizes up to 2")
    A, B = _dq(rng, m, n), _dq(rng, m, n)
    a = _dq(rng, 1, 1)
    return A.stp_left(_scalar_left(a, B)), _scalar_left(a, A.stp_left(B)), {"A": _rows(A), "B": _rows(B), "a": _rows(a)}


def _scalar_left(a: DQMatrix, M: DQMatrix) -> DQMatrix:
    """a M for a 1 x 1 dual quaternion a: diag(a, ..., a) M."""
    return a.kron_identity_right(M.shape[0]) @ M


def _stp_mixed_associativity(rng, tally):
    """A |x (B x| C) = (A |x B) x| C (left and right STP mixed)."""
    m, n = 1, 2
    tally.add("1 x 2")
    A, B, C = _dq(rng, m, n), _dq(rng, m, n), _dq(rng, m, n)
    return A.stp_left(B.stp_right(C)), A.stp_left(B).stp_right(C), {"A": _rows(A), "B": _rows(B), "C": _rows(C)}


def _stp_no_reversal(rng, tally):
    m, n = _sizes(rng, high=2, count=2)
    tally.add("sizes up to 2")
    A, B = _dq(rng, m, n), _dq(rng, m, n)
    return A.stp_left(B).H, A.H.stp_left(B.H), {"A": _rows(A), "B": _rows(B)}


def _stp_transpose_for_h(rng, tally):
    m, n = _sizes(rng, high=2, count=2)
    tally.add("sizes up to 2")
    A, B = _dq(rng, m, n), _dq(rng, m, n)
    return A.stp_left(B).T, B.T.stp_left(A.T), {"A": _rows(A), "B": _rows(B)}


# --- Definition 2.6, Lemmas 2.7, 2.8 ------------------------------------------------------------

def _vr_is_vc(rng, tally):
    m, n = int(rng.integers(2, 4)), int(rng.integers(2, 4))
    tally.add("m, n >= 2")
    A = _dq(rng, m, n)
    return A.vec_rows(), A.vec_cols(), {"A": _rows(A)}


def _vr_conjugated(rng, tally):
    m, n = _sizes(rng, count=2)
    tally.add("sizes up to 3")
    A = _dq(rng, m, n)
    return A.vec_rows(), A.H.vec_cols(), {"A": _rows(A)}


def _lem27_right_stp(rng, tally):
    m, n, p = int(rng.integers(1, 3)), int(rng.integers(2, 4)), int(rng.integers(2, 4))
    tally.add("n, p >= 2")
    A, X = _dq(rng, m, n), _dq(rng, n, p)
    return (A @ X).vec_rows(), A.stp_right(X.vec_rows()), {"A": _rows(A), "X": _rows(X)}


def _lem27_vc_left(rng, tally):
    m, n, p = int(rng.integers(1, 3)), int(rng.integers(2, 4)), int(rng.integers(2, 4))
    tally.add("n, p >= 2")
    A, X = _dq(rng, m, n), _dq(rng, n, p)
    return (A @ X).vec_cols(), A.stp_left(X.vec_cols()), {"A": _rows(A), "X": _rows(X)}


def _lem28(kind: str):
    def build(rng, tally):
        m, n, q = _sizes(rng, high=2)
        tally.add("sizes up to 2")
        B, Y = _dq(rng, m, n), _dq(rng, q, m)
        if kind == "lhs":
            lhs, rhs = (Y @ B).vec_cols(), B.H.stp_left(Y.conjugate().vec_cols())
        elif kind == "rhs":
            lhs, rhs = (Y @ B).conjugate().vec_cols(), B.H.stp_left(Y.vec_cols())
        elif kind == "transpose":
            lhs, rhs = (Y @ B).conjugate().vec_cols(), B.T.stp_left(Y.conjugate().vec_cols())
        else:                              # overline on Y only: V_c(conj(Y) B)
            lhs, rhs = (Y.conjugate() @ B).vec_cols(), B.H.stp_left(Y.conjugate().vec_cols())
        return lhs, rhs, {"B": _rows(B), "Y": _rows(Y)}
    return build


# --- Lemma 2.9 ----------------------------------------------------------------------------------

def _real_system(rng, tally, consistent: bool | None = None):
    m, n = (int(v) for v in rng.integers(1, 5, size=2))
    r = int(rng.integers(0, min(m, n) + 1))
    A = EXACT.asarray((rng.integers(-3, 4, size=(m, r)) @ rng.integers(-3, 4, size=(r, n))).astype(object)) if r \
        else EXACT.zeros((m, n))
    wanted = bool(rng.integers(0, 2)) if consistent is None else consistent
    b = EXACT.matmul(A, EXACT.asarray(rng.integers(-3, 4, size=(n, 1)).astype(object))) if wanted else \
        EXACT.asarray(rng.integers(-3, 4, size=(m, 1)).astype(object))
    tally.add("consistent" if wanted else "random b")
    return A, b


def _lem29_drop_solvability(rng, tally):
    """'A^+ b solves A x = b' without the hypothesis A A^+ b = b."""
    A, b = _real_system(rng, tally, consistent=False)
    x = EXACT.matmul(EXACT.pinv(A), b)
    if (EXACT.matmul(A, x) == b).all():
        return None
    return {"part": "A^+ b solves A x = b for every b", "A": fraction_rows(A), "b": fraction_rows(b)}


def _lem29_projector_side(rng, tally):
    """x = A^+ b + (I - A A^+) y (the projector on the wrong side)."""
    A, b = _real_system(rng, tally, consistent=True)
    m, n = A.shape
    P = EXACT.pinv(A)
    y = EXACT.asarray(rng.integers(-3, 4, size=(m, 1)).astype(object))
    if m != n:
        return {"part": "x = A^+ b + (I - A A^+) y is conformable", "A": fraction_rows(A), "shapes": [[n, 1], [m, 1]]}
    x = EXACT.matmul(P, b) + EXACT.matmul(EXACT.identity(m) - EXACT.matmul(A, P), y)
    if (EXACT.matmul(A, x) == b).all():
        return None
    return {"part": "x = A^+ b + (I - A A^+) y solves A x = b", "A": fraction_rows(A), "b": fraction_rows(b),
            "y": fraction_rows(y)}


def _lem29_transpose_for_pinv(rng, tally):
    """A^T b (transpose for the pseudoinverse) is the minimal-norm solution."""
    A, b = _real_system(rng, tally, consistent=True)
    if not (EXACT.matmul(A.T, b) == EXACT.matmul(EXACT.pinv(A), b)).all():
        return {"part": "A^T b is the minimal norm solution", "A": fraction_rows(A), "b": fraction_rows(b)}
    return None


# --- Section 3: H-representations ---------------------------------------------------------------

def _def31_repeated_basis(rng, tally):
    """A spanning list with a repeated element in place of a basis: H loses full column rank."""
    from dqverify.symbolic import H1

    from .instances import from_sympy

    n = int(rng.integers(1, 4))
    tally.add(f"n = {n}")
    H = from_sympy(H1(n))
    repeated = np.hstack([H, H[:, :1]])
    rank = EXACT.rank(repeated)
    if rank == repeated.shape[1]:
        return None
    return {"part": "H has full column rank (X~ unique)", "n": n, "rank": rank, "columns": repeated.shape[1]}


def _lem32_h1_for_antisymmetric(rng, tally):
    from dqverify.symbolic import H1, antisymmetric_tilde, vec_r

    import sympy

    n = int(rng.integers(2, 4))
    tally.add(f"n = {n}")
    upper = sympy.Matrix(n, n, lambda u, v: int(rng.integers(-3, 4)) if u < v else 0)
    X2 = upper - upper.T
    lhs, tilde = vec_r(X2), antisymmetric_tilde(X2)
    H = H1(n)
    if H.shape[1] != tilde.shape[0]:
        return {"part": "V_r(X2) = H1 X2~", "shapes": [list(H.shape), list(tilde.shape)], "X2": str(X2.tolist())}
    if lhs != H * tilde:
        return {"part": "V_r(X2) = H1 X2~", "X2": str(X2.tolist())}
    return None


def _def33_vc_for_vr(rng, tally):
    n = int(rng.integers(2, 4))
    tally.add(f"n = {n}")
    X = _dq(rng, n, n)
    return X.psi_c().reshape(-1, 1, order="F"), X.vec_rows().psi_c(), {"X": _rows(X)}


def _hd_mutated(n: int, blocks) -> np.ndarray:
    from dqverify.symbolic import H1, H2

    import sympy

    from .instances import from_sympy

    return from_sympy(sympy.diag(*[H1(n) if b == 1 else H2(n) for b in blocks]))


def _thm34(blocks, part):
    def sample(rng, tally):
        from dqverify.numeric.axyb import hermitian_coordinates

        n = int(rng.integers(2, 4))
        tally.add(f"n = {n}")
        X = random_hermitian(rng, n)
        H = _hd_mutated(n, blocks)
        coords = hermitian_coordinates(X)
        if H.shape[1] != coords.shape[0]:
            return {"part": part, "n": n, "shapes": [list(H.shape), list(coords.shape)]}
        if (EXACT.matmul(H, coords) == X.vec_rows().psi_c()).all():
            return None
        return {"part": part, "n": n, "X": _rows(X)}
    return sample


# --- Theorem 3.5 and Algorithm 4.1 ----------------------------------------------------------------

def _system(A: DQMatrix, B: DQMatrix, *, left=CORRECTED_SIGNS, right=CORRECTED_SIGNS, transpose=False,
            kron_u_left=False, u_size=None, v_sign=-1) -> np.ndarray:
    """[U V] of Theorem 3.5 with one thing changed."""
    (m, n), p = A.shape, B.shape[1]
    U = (A.kron_identity_left(p) if kron_u_left else A.kron_identity_right(u_size or p)).psi()
    Bt = B.T if transpose else B.H
    core = Bt.kron_identity_left(m).psi()
    V = sign_rows(sign_rows(core, left, m * p).T, right, m * n).T
    with EXACT.context():
        V = V if v_sign > 0 else -V
    if U.shape[0] != V.shape[0]:
        return None
    return np.hstack([U, V])


def _thm35_matrix(**change):
    def sample(rng, tally):
        A, B, _ = axyb_instance(rng, tally, max_size=2)
        if change.get("kron_u_left"):           # A (x) I_p = I_p (x) A when p = 1: take m = p = 2
            A, B = _dq(rng, 2, int(rng.integers(1, 3))), None
            B = _dq(rng, A.shape[1], 2)
        M = _system(A, B, **change)
        truth = brute_force_matrix(A, B)
        if M is not None and M.shape == truth.shape and (M == truth).all():
            return None
        return {"part": "[U V] (psi^c V_r X; psi^c V_r Y) = psi^c V_r(AX - YB)", **instance_record(A, B, A),
                "shapes": [None if M is None else list(M.shape), list(truth.shape)]}
    return sample


def _thm35_always_solvable(rng, tally):
    """(1) is solvable for every C (the condition (5) dropped)."""
    A, B, C = axyb_instance(rng, tally, max_size=2, consistent=False)
    if axyb_ground_truth(A, B, C)["space"].consistent:
        return None
    return {"part": "AX - YB = C is solvable (no condition)", **instance_record(A, B, C)}


def _thm35_projector_added(rng, tally):
    """(7) with a null-space term added: [U V]^+ c + (I - [U V]^+ [U V]) 1 is still minimal."""
    A, B, C = axyb_instance(rng, tally, max_size=2, consistent=True)
    M, c = coefficient_matrix(A, B), rhs_vector(C)
    P = EXACT.pinv(M)
    ones = EXACT.asarray(np.ones((M.shape[1], 1), dtype=int).astype(object))
    z = EXACT.matmul(P, c) + EXACT.matmul(EXACT.identity(M.shape[1]) - EXACT.matmul(P, M), ones)
    truth = axyb_ground_truth(A, B, C)["minimal"]
    if (z == truth).all():
        return None
    return {"part": "(7) + (I - M^+ M) 1 is the minimal F^R-norm solution", **instance_record(A, B, C)}


def _thm35_projector_wrong_side(rng, tally):
    """(6) with the projector I - [U V][U V]^+ (the range side) in place of I - [U V]^+ [U V]."""
    A, B, C = axyb_instance(rng, tally, max_size=2, consistent=True)
    M, c = coefficient_matrix(A, B), rhs_vector(C)
    rows, cols = M.shape
    P = EXACT.pinv(M)
    if rows != cols:
        return {"part": "(6) with I - [U V][U V]^+ is conformable", **instance_record(A, B, C),
                "shapes": [[cols, 1], [rows, rows]]}
    y = EXACT.asarray(rng.integers(-2, 3, size=(rows, 1)).astype(object))
    z = EXACT.matmul(P, c) + EXACT.matmul(EXACT.identity(rows) - EXACT.matmul(M, P), y)
    if (EXACT.matmul(M, z) == c).all():
        return None
    return {"part": "(6) with I - [U V][U V]^+ gives solutions", **instance_record(A, B, C)}


def _printed_algorithm_solves(rng, tally):
    """Algorithm 4.1 with the printed N1 (Theorem 3.5 as printed) solves consistent equations."""
    A, B, _ = axyb_instance(rng, tally, max_size=2)
    (m, n), p = A.shape, B.shape[1]
    C = A @ _dq(rng, n, p) - _dq(rng, m, n) @ B
    solution = solve_axyb(A, B, C, form="printed")
    if (A @ solution.X - solution.Y @ B).exactly_equals(C):
        return None
    return {"part": "Algorithm 4.1 (printed N1) solves a consistent equation", **instance_record(A, B, C)}


def _least_squares_solves(rng, tally):
    """The output of Algorithm 4.1 solves the equation even when (5) fails."""
    A, B, C = axyb_instance(rng, tally, max_size=2, consistent=False)
    solution = solve_axyb(A, B, C)
    if (A @ solution.X - solution.Y @ B).exactly_equals(C):
        return None
    return {"part": "the returned pair solves AX - YB = C", **instance_record(A, B, C)}


# --- Problems 1.1, 1.2 ----------------------------------------------------------------------------

def _prob11_sign(rng, tally):
    """The minimal element of S_D solves AX + YB = C."""
    A, B, C = axyb_instance(rng, tally, max_size=2, consistent=True)
    truth = axyb_ground_truth(A, B, C)
    (m, n), p = A.shape, B.shape[1]
    X, Y = unknowns_from_vector(truth["minimal"], n, p, m, EXACT)
    if (A @ X + Y @ B).exactly_equals(C):
        return None
    return {"part": "the minimal element solves AX + YB = C", **instance_record(A, B, C)}


def _prob11_always_nonempty(rng, tally):
    """S_D is nonempty for every C (so the problem always has a solution)."""
    return _thm35_always_solvable(rng, tally)


def _prob12_hermitian_dropped(rng, tally):
    """The minimal F^R-norm solution of AX - YB = C (no Hermitian constraint) is a Hermitian pair (n = 2)."""
    A, B = _dq(rng, 2, 2), _dq(rng, 2, 2)
    C = A @ random_hermitian(rng, 2) - random_hermitian(rng, 2) @ B
    tally.add("n = 2, consistent")
    solution = solve_axyb(A, B, C)
    if solution.X.H.exactly_equals(solution.X) and solution.Y.H.exactly_equals(solution.Y):
        return None
    return {"part": "the general minimal solution is Hermitian", **instance_record(A, B, C)}


def _prob12_symmetric(rng, tally):
    """Hermitian read as symmetric (transpose for conjugate transpose): the minimal Hermitian pair is symmetric."""
    A, B = _dq(rng, 2, 2), _dq(rng, 2, 2)                 # n = 2: for n = 1 Hermitian and symmetric agree
    C = A @ random_hermitian(rng, 2) - random_hermitian(rng, 2) @ B
    tally.add("n = 2, consistent")
    truth = hermitian_ground_truth(A, B, C)
    n = 2
    X, Y = unknowns_from_vector(truth["minimal"], n, n, n, EXACT)
    if X.T.exactly_equals(X) and Y.T.exactly_equals(Y):
        return None
    return {"part": "the minimal Hermitian pair is symmetric (X^T = X)", **instance_record(A, B, C)}


# --- Theorem 3.6 and Algorithm 4.3 ----------------------------------------------------------------

def _hermitian_test_matrix(A: DQMatrix, B: DQMatrix, *, with_hd=True, left=CORRECTED_SIGNS, transpose=False):
    n = A.shape[0]
    U = A.kron_identity_right(n).psi()
    Bt = B.T if transpose else B.H
    core = Bt.kron_identity_left(n).psi()
    V = sign_rows(sign_rows(core, left, n * n).T, left, n * n).T
    with EXACT.context():
        V = -V
    if not with_hd:
        return np.hstack([U, V])
    H = hermitian_basis_matrix(n)
    return np.hstack([EXACT.matmul(U, H), EXACT.matmul(V, H)])


def _thm36_9(**change):
    def sample(rng, tally):
        A, B, C = hermitian_instance(rng, tally)
        M = _hermitian_test_matrix(A, B, **change)
        c = rhs_vector(C)
        test = bool((EXACT.matmul(EXACT.matmul(M, EXACT.pinv(M)), c) == c).all())
        truth = hermitian_ground_truth(A, B, C)["space"].consistent
        tally.add("Hermitian-consistent" if truth else "Hermitian-inconsistent")
        if test == truth:
            return None
        return {"part": "(9) decides Hermitian solvability", **instance_record(A, B, C), "test": test,
                "Hermitian solution exists": truth}
    return sample


def _thm36_projector_dropped(rng, tally):
    """(11, corrected) without the Hermitian projector: z = M^+ c is a Hermitian pair."""
    return _prob12_hermitian_dropped(rng, tally)


def _thm36_11_printed(rng, tally):
    from .theorems import thm36_11_sample

    return thm36_11_sample(rng, tally)


def _witness_11(claim_id: str, name: str, description: str, sample=None) -> Mutant:
    """The printed (11): refuted by the constructed instance of Theorem 3.6 (11) (no lucky draw needed),
    and by random rank-deficient instances."""
    from .theorems import thm36_11_witness

    sampled = _mutant(claim_id, name, "other", description, sample or _thm36_11_printed, 12, 6).checks[0]
    return Mutant(name, "other", description,
                  (Check("mutated statement on a constructed instance", "exact", thm36_11_witness), sampled))


def _thm36_10_size(rng, tally):
    """(10) with I_(16 n^2): the identity must match the (8n^2 - 4n) coordinates."""
    n = int(rng.integers(1, 4))
    tally.add(f"n = {n}")
    columns = hermitian_basis_matrix(n).shape[1] * 2
    if columns == 16 * n * n:
        return None
    return {"part": "(10) with I_(16 n^2) is conformable", "n": n, "unknowns": columns, "identity": 16 * n * n}


def _alg43_general_is_hermitian(rng, tally):
    return _prob12_hermitian_dropped(rng, tally)


def _alg43_printed(rng, tally):
    """Algorithm 4.3 with the printed (11) (Euclidean norm of the coordinates) is F^R-minimal."""
    A, B, C = hermitian_instance(rng, tally, consistent=True, deficient=True, max_size=2)
    if A.shape[0] < 2:
        return None
    printed = solve_axyb_hermitian(A, B, C, "printed")
    truth = hermitian_ground_truth(A, B, C)
    best = (truth["minimal"].T @ truth["minimal"])[0, 0]
    value = printed.X.norm_squared() + printed.Y.norm_squared()
    if value <= best:
        return None
    return {"part": "the printed (11) output is F^R-minimal", **instance_record(A, B, C),
            "||(X;Y)||^2 printed": str(value), "minimal": str(best)}


# --- the table -----------------------------------------------------------------------------------

def _identity(claim_id, name, kind, description, build, full=10, quick=5):
    return _mutant(claim_id, name, kind, description, _identity_sample(build, description), full, quick)


def _mutants() -> dict[str, tuple[Mutant, ...]]:
    t = {}
    c = "axyb:def2.1"
    t[c] = (_identity(c, "psi-pattern-transposed", "transpose", "the printed R(P) pattern transposed is p -> q p",
                      _left_regular_transposed),
            _identity(c, "psi-pattern-sign-flipped", "flip-sign", "R(P) with +P_2 for -P_2 in its first row is "
                      "p -> q p", _left_regular_sign),
            _identity(c, "psi-c-second-block", "other", "psi^c(X) is the second column block of psi(X)",
                      _psi_c_second_block))
    c = "axyb:thm2.2"
    t[c] = (_identity(c, "product-order-swapped", "other", "psi(XZ) = psi(Z) psi(X)", _psi_order_swapped),
            _identity(c, "transposed-pattern", "transpose", "psi with the transposed R pattern is multiplicative",
                      _psi_transposed_pattern),
            _identity(c, "psi-c-conjugated", "conjugation", "psi^c(conj(X) Z) = psi(X) psi^c(Z)", _psi_c_conjugated))
    c = "axyb:thm2.3"
    t[c] = (_identity(c, "dual-part-dropped", "drop-condition", "||X_st||_F^2 = ||psi^c(X)||_F^2 (the dual part "
                      "dropped from the F^R-norm)", _norm_dual_dropped),
            _identity(c, "psi-for-psi-c", "other", "||X||_FR^2 = ||psi(X)||_F^2", _norm_psi_for_psi_c))
    c = "axyb:def2.4"
    t[c] = (_identity(c, "identity-on-the-left", "transpose", "A |x B = (I (x) A)(I (x) B)", _stp_kron_sides),
            _identity(c, "product-for-lcm", "swap-size", "t = n p instead of lcm(n, p)", _stp_product_for_lcm))
    t["axyb:lem2.5/(a)"] = (_identity("axyb:lem2.5/(a)", "dual-quaternion-scalar", "drop-condition",
                                      "A |x (a B) = a (A |x B) for a dual quaternion a (not a dual number)",
                                      _stp_quaternion_scalar),)
    t["axyb:lem2.5/(b)"] = (_identity("axyb:lem2.5/(b)", "left-right-mixed", "other",
                                      "A |x (B x| C) = (A |x B) x| C", _stp_mixed_associativity),)
    t["axyb:lem2.5/(c)"] = (_identity("axyb:lem2.5/(c)", "no-reversal", "other", "(A |x B)^H = A^H |x B^H",
                                      _stp_no_reversal),
                            _identity("axyb:lem2.5/(c)", "transpose-for-h", "transpose",
                                      "(A |x B)^T = B^T |x A^T", _stp_transpose_for_h))
    c = "axyb:def2.6"
    t[c] = (_identity(c, "vr-is-vc", "transpose", "V_r(A) = V_c(A)", _vr_is_vc),
            _identity(c, "vr-of-conjugate-transpose", "conjugation", "V_r(A) = V_c(A^H)", _vr_conjugated))
    c = "axyb:lem2.7"
    t[c] = (_identity(c, "right-stp-for-vr", "other", "V_r(AX) = A x| V_r(X)", _lem27_right_stp),
            _identity(c, "left-stp-for-vc", "other", "V_c(AX) = A |x V_c(X)", _lem27_vc_left))
    c = "axyb:lem2.8"
    t[c] = (_identity(c, "conjugation-dropped-left", "conjugation", "V_c(YB) = B^H |x V_c(conj Y)", _lem28("lhs")),
            _identity(c, "conjugation-dropped-right", "conjugation", "V_c(conj(YB)) = B^H |x V_c(Y)", _lem28("rhs")),
            _identity(c, "transpose-for-h", "transpose", "V_c(conj(YB)) = B^T |x V_c(conj Y)", _lem28("transpose")),
            _identity(c, "overline-on-y-only", "conjugation", "V_c(conj(Y) B) = B^H |x V_c(conj Y)", _lem28("y")))
    c = "axyb:lem2.9"
    t[c] = (_mutant(c, "solvability-dropped", "drop-condition", "A^+ b solves A x = b for every b",
                    _lem29_drop_solvability, 20, 10),
            _mutant(c, "projector-on-the-left", "transpose", "x = A^+ b + (I - A A^+) y solves A x = b",
                    _lem29_projector_side, 20, 10),
            _mutant(c, "transpose-for-pseudoinverse", "transpose", "A^T b is the minimal norm solution",
                    _lem29_transpose_for_pinv, 20, 10))
    c = "axyb:def3.1"
    t[c] = (_mutant(c, "repeated-basis-element", "drop-condition", "H from a spanning list with a repeated element "
                    "(not a basis) still has full column rank", _def31_repeated_basis, 6, 3),)
    c = "axyb:lem3.2"
    t[c] = (_mutant(c, "h1-for-antisymmetric", "swap-size", "V_r(X2) = H1 X2~ for antisymmetric X2",
                    _lem32_h1_for_antisymmetric, 6, 3),)
    c = "axyb:def3.3"
    t[c] = (_identity(c, "vc-for-vr", "transpose", "V_c(psi^c(X)) = psi^c(V_r(X))", _def33_vc_for_vr),)
    c = "axyb:thm3.4"
    t[c] = (_mutant(c, "real-parts-antisymmetric", "swap-size", "H_D = diag(H2, H1, H1, H1, H2, H1, H1, H1)",
                    _thm34((2, 1, 1, 1, 2, 1, 1, 1), "psi^c(V_r(X)) = H_D X^"), 6, 3),
            _mutant(c, "dual-real-part-antisymmetric", "other", "H_D with H2 for the real part of the dual part",
                    _thm34((1, 2, 2, 2, 2, 2, 2, 2), "psi^c(V_r(X)) = H_D X^"), 6, 3))
    c = "axyb:thm3.5/corrected"
    t[c] = (_mutant(c, "n1-fifth-block-flipped-back", "flip-sign", "N1 with its fifth block -I again (as printed)",
                    _thm35_matrix(left=PRINTED_N1_SIGNS)),
            _mutant(c, "n2-fifth-block-flipped-back", "flip-sign", "N2 with its fifth block -I again (as printed)",
                    _thm35_matrix(right=PRINTED_N1_SIGNS)),
            _mutant(c, "transpose-for-conjugate-transpose", "transpose", "V = -N psi(I_m (x) B^T) N",
                    _thm35_matrix(transpose=True)),
            _mutant(c, "kronecker-order-in-u", "other", "U = psi(I_p (x) A)", _thm35_matrix(kron_u_left=True)),
            _mutant(c, "size-swapped-in-u", "swap-size", "U = psi(A (x) I_n) (n for p)",
                    _thm35_size_swapped),
            _mutant(c, "v-sign-flipped", "flip-sign", "V = +N psi(I_m (x) B^H) N", _thm35_matrix(v_sign=1)),
            _mutant(c, "condition-5-dropped", "drop-condition", "(1) is solvable for every C (no test (5))",
                    _thm35_always_solvable),
            _mutant(c, "projector-wrong-side-in-6", "transpose", "(6) with I - [U V][U V]^+ for I - [U V]^+ [U V]",
                    _thm35_projector_wrong_side),
            _mutant(c, "null-term-in-7", "other", "(7) plus a null-space term is the minimal solution",
                    _thm35_projector_added))
    c = "axyb:thm3.6/(9)"
    t[c] = (_mutant(c, "hd-dropped", "drop-condition", "(9) with [U V] for [U H_D  V H_D] (general solvability)",
                    _thm36_9(with_hd=False), 16, 8),
            _mutant(c, "n3-fifth-block-flipped", "flip-sign", "(9) with N3 = diag[I, -I x 7]",
                    _thm36_9(left=PRINTED_N1_SIGNS), 16, 8),
            _mutant(c, "transpose-for-conjugate-transpose", "transpose", "(9) with psi(I_n (x) B^T)",
                    _thm36_9(transpose=True), 16, 8))
    c = "axyb:thm3.6/corrected"
    t[c] = (_witness_11(c, "euclidean-norm-of-coordinates", "(11) as printed: the minimal Euclidean norm of (X^, Y^)"),
            _mutant(c, "projector-dropped", "drop-condition", "z = M^+ c (no Hermitian projector) is a Hermitian pair",
                    _thm36_projector_dropped),
            _mutant(c, "identity-16n2", "swap-size", "(10) with I_(16 n^2) and y in R^(16 n^2)", _thm36_10_size, 3, 3))
    c = "axyb:alg4.1/corrected"
    t[c] = (_mutant(c, "printed-n1", "flip-sign", "Algorithm 4.1 with the printed N1", _printed_algorithm_solves),
            _mutant(c, "least-squares-solves", "drop-condition", "the output solves AX - YB = C even when (5) fails",
                    _least_squares_solves))
    c = "axyb:alg4.3/corrected"
    t[c] = (_witness_11(c, "printed-11", "Algorithm 4.3 with the printed (11)", _alg43_printed),
            _mutant(c, "hermitian-dropped", "drop-condition", "Algorithm 4.1's general solution is Hermitian",
                    _alg43_general_is_hermitian))
    c = "axyb:prob1.1"
    t[c] = (_mutant(c, "sign-flipped", "flip-sign", "the minimal element of S_D solves AX + YB = C", _prob11_sign),
            _mutant(c, "always-nonempty", "drop-condition", "S_D is nonempty for every C", _prob11_always_nonempty))
    c = "axyb:prob1.2"
    t[c] = (_mutant(c, "hermitian-dropped", "drop-condition", "the minimal F^R-norm general solution is Hermitian",
                    _prob12_hermitian_dropped),
            _mutant(c, "symmetric-for-hermitian", "transpose", "the minimal Hermitian pair is symmetric (X^T = X)",
                    _prob12_symmetric))
    return t


def _thm35_size_swapped(rng, tally):
    """U = psi(A (x) I_n) in place of psi(A (x) I_p)."""
    A, B, _ = axyb_instance(rng, tally, max_size=3)
    n, p = A.shape[1], B.shape[1]
    if n == p:
        return None
    M = _system(A, B, u_size=n)
    truth = brute_force_matrix(A, B)
    if M is not None and M.shape == truth.shape and (M == truth).all():
        return None
    return {"part": "[U V] with U = psi(A (x) I_n)", **instance_record(A, B, A),
            "shapes": [None if M is None else list(M.shape), list(truth.shape)]}


MUTANTS = _mutants


def attach(claims: list[Claim]) -> list[Claim]:
    """The claims with their mutants (every claim named in the table must exist)."""
    table = _mutants()
    ids = {claim.id for claim in claims}
    missing = sorted(set(table) - ids)
    if missing:
        raise ValueError(f"mutants for unknown claims: {missing}")
    return [dataclasses.replace(claim, mutants=claim.mutants + table[claim.id]) if claim.id in table else claim
            for claim in claims]
