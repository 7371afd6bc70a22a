"""Tests of the symbolic layer (exact SymPy algebra of quaternion and DQ matrices).

Identities are checked on generic symbolic matrices at fixed small sizes, and the product is
cross-checked against independent hand-written integer arithmetic and against the
multiplication table of :mod:`dqverify.conventions`.
"""
from __future__ import annotations

import pickle
import random

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from dqverify.conventions import (
    CONJUGATION_SIGNS_DQ,
    PSI_PRINTED_PATTERN,
    QUATERNION_TABLE,
)
from dqverify.symbolic import (
    H1,
    H2,
    H_D,
    DualQuaternionMatrix,
    QuaternionMatrix,
    antisymmetric_tilde,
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

#: Fixed seed for the brute-force numeric cross-checks (never the global random state).
SEED = 20240917

QM = QuaternionMatrix
DQM = DualQuaternionMatrix


def unit(c: int) -> QuaternionMatrix:
    comps = [0, 0, 0, 0]
    comps[c] = 1
    return QM.scalar(*comps)


ONE, I, J, K = (unit(c) for c in range(4))


# --------------------------------------------------------------------------- quaternion product
@pytest.mark.parametrize(
    "a, b, expected",
    [
        (I, J, K), (J, I, -K), (J, K, I), (K, J, -I), (K, I, J), (I, K, -J),
        (I, I, -ONE), (J, J, -ONE), (K, K, -ONE), (ONE, I, I), (K, ONE, K),
    ],
)
def test_unit_products(a, b, expected):
    assert (a @ b) == expected


def test_ijk_is_minus_one():
    assert (I @ J @ K) == -ONE


def test_product_matches_conventions_table():
    """The explicit Hamilton product agrees with QUATERNION_TABLE (an independent source)."""
    P = QM.generic("p", 1, 1)
    Q = QM.generic("q", 1, 1)
    p, q = P.entry(0, 0), Q.entry(0, 0)
    expected = [sympy.S.Zero] * 4
    for a in range(4):
        for b in range(4):
            sign, c = QUATERNION_TABLE[a][b]
            expected[c] += sign * p[a] * q[b]
    assert (P @ Q).equals(QM.scalar(*expected))


@pytest.mark.parametrize("n", [1, 2])
def test_associativity_generic(n):
    P, Q, R = (QM.generic(s, n, n) for s in "pqr")
    assert ((P @ Q) @ R).equals(P @ (Q @ R))


def test_associativity_rectangular_dq():
    X, Y, Z = DQM.generic("x", 1, 2), DQM.generic("y", 2, 2), DQM.generic("z", 2, 1)
    assert ((X @ Y) @ Z).equals(X @ (Y @ Z))


@pytest.mark.parametrize("m, n, p", [(1, 1, 1), (2, 3, 2)])
def test_conjugate_transpose_of_product(m, n, p):
    P, Q = QM.generic("p", m, n), QM.generic("q", n, p)
    assert (P @ Q).H.equals(Q.H @ P.H)
    X, Y = DQM.generic("x", m, n), DQM.generic("y", n, p)
    assert (X @ Y).H.equals(Y.H @ X.H)


def test_conjugate_is_not_multiplicative():
    P, Q = QM.generic("p", 1, 1), QM.generic("q", 1, 1)
    assert not (P @ Q).conjugate().equals(P.conjugate() @ Q.conjugate())
    # ... but it is anti-multiplicative for scalars
    assert (P @ Q).conjugate().equals(Q.conjugate() @ P.conjugate())


def test_quaternion_product_not_commutative_generic():
    P, Q = QM.generic("p", 1, 1), QM.generic("q", 1, 1)
    assert not (P @ Q).equals(Q @ P)


def test_real_scalars_and_linear_ops():
    P, Q = QM.generic("p", 2, 2), QM.generic("q", 2, 2)
    r = sympy.Symbol("r", real=True)
    assert (r * (P + Q)).equals(P * r + Q.scale(r))
    assert (P - P).equals(QM.zeros(2, 2))
    assert (QM.identity(2) @ P).equals(P)
    assert (P + (-P)).equals(QM.zeros(2, 2))
    with pytest.raises(TypeError):
        P * sympy.I
    with pytest.raises(TypeError):
        P * sympy.eye(2)


# --------------------------------------------------------------------------- immutability, validation
def test_immutable_and_structural_equality():
    P = QM.generic("p", 2, 1)
    with pytest.raises(AttributeError):
        P._components = ()
    with pytest.raises(AttributeError):
        P.foo = 1
    assert P == QM.generic("p", 2, 1)
    assert hash(P) == hash(QM.generic("p", 2, 1))
    assert P != QM.generic("q", 2, 1)
    X = DQM.generic("x", 1, 2)
    with pytest.raises(AttributeError):
        X._st = None
    assert {X, DQM.generic("x", 1, 2)} == {X}
    assert pickle.loads(pickle.dumps(X)) == X


def test_constructor_validation():
    with pytest.raises(ValueError):
        QM([sympy.zeros(1, 1)] * 3)
    with pytest.raises(ValueError):
        QM([sympy.zeros(1, 1)] * 3 + [sympy.zeros(1, 2)])
    with pytest.raises(ValueError):
        DQM.from_components([sympy.zeros(1, 1)] * 7)
    with pytest.raises(ValueError):
        DQM(QM.zeros(1, 1), QM.zeros(2, 1))
    with pytest.raises(ValueError):
        QM.generic("p", 1, 2) @ QM.generic("q", 1, 2)


def test_generic_symbol_names_and_components():
    X = DQM.generic("x", 2, 3)
    assert X.shape == (2, 3) and X.rows == 2 and X.cols == 3
    assert len(X.components) == 8
    assert X.components[6][1, 2] == sympy.Symbol("x_6_1_2", real=True)
    assert len(X.free_symbols) == 8 * 6
    assert DQM.from_components(X.components) == X
    assert X.st.components == X.components[:4]
    assert X.dual.components == X.components[4:]


# --------------------------------------------------------------------------- psi, psi^c
def test_real_representation_is_left_multiplication():
    """Block (r, s) of the printed pattern = coefficient of e_r in q e_s (via the product)."""
    Q = QM.generic("q", 1, 1)
    R = Q.real_representation()
    for s in range(4):
        column = (Q @ unit(s)).entry(0, 0)
        for r in range(4):
            assert sympy.expand(R[r, s] - column[r]) == 0


def test_real_representation_follows_printed_pattern():
    Q = QM.generic("q", 2, 3)
    R = Q.real_representation()
    assert R.shape == (8, 12)
    for r in range(4):
        for s in range(4):
            sign, c = PSI_PRINTED_PATTERN[r][s]
            assert R[2 * r:2 * r + 2, 3 * s:3 * s + 3] == sign * Q.components[c]


@pytest.mark.parametrize("m, n, p", [(1, 2, 1), (2, 1, 2)])
def test_psi_homomorphism(m, n, p):
    X, Z = DQM.generic("x", m, n), DQM.generic("z", n, p)
    assert X.psi().shape == (8 * m, 8 * n)
    assert is_zero_matrix(X.psi() * Z.psi() - (X @ Z).psi())
    assert is_zero_matrix(X.psi() * Z.psi_c() - (X @ Z).psi_c())


def test_psi_linear():
    X, Y = DQM.generic("x", 2, 1), DQM.generic("y", 2, 1)
    lam = sympy.Symbol("lam", real=True)
    assert is_zero_matrix((X + Y).psi() - X.psi() - Y.psi())
    assert is_zero_matrix((X * lam).psi() - lam * X.psi())
    assert is_zero_matrix((X + Y).psi_c() - X.psi_c() - Y.psi_c())


@pytest.mark.parametrize("m, n", [(1, 1), (2, 3)])
def test_psi_c_is_first_block_column(m, n):
    X = DQM.generic("x", m, n)
    assert X.psi_c().shape == (8 * m, n)
    assert X.psi_c() == X.psi()[:, :n]
    # and the last 4 blocks of the st-half of the top are zero
    assert X.psi()[: 4 * m, 4 * n:] == sympy.zeros(4 * m, 4 * n)


def test_conjugation_sign_matrix_relation():
    X = DQM.generic("x", 2, 3)
    N = conjugation_sign_matrix(2)
    assert N.shape == (16, 16)
    assert is_zero_matrix(X.conjugate().psi_c() - N * X.psi_c())
    assert N == sign_matrix(CONJUGATION_SIGNS_DQ, 2)


def test_norm_FR_matches_psi_c():
    """Proposition 2.3: ||X||_{F^R} = ||psi^c(X)||_F (squared)."""
    X = DQM.generic("x", 2, 2)
    v = X.psi_c()
    assert sympy.expand(X.norm_FR_squared() - sum(e**2 for e in v)) == 0


def test_dual_scale_is_product_with_dual_scalar():
    X = DQM.generic("x", 2, 3)
    a0, a1 = sympy.symbols("a0 a1", real=True)
    left = DQM.from_components([a0 * sympy.eye(2)] + [sympy.zeros(2, 2)] * 3
                               + [a1 * sympy.eye(2)] + [sympy.zeros(2, 2)] * 3)
    right = DQM.from_components([a0 * sympy.eye(3)] + [sympy.zeros(3, 3)] * 3
                                + [a1 * sympy.eye(3)] + [sympy.zeros(3, 3)] * 3)
    assert X.dual_scale(a0, a1).equals(left @ X)
    assert X.dual_scale(a0, a1).equals(X @ right)


# --------------------------------------------------------------------------- eta-conjugates
@pytest.mark.parametrize("eta", ["i", "j", "k"])
def test_eta_conjugate_involution(eta):
    A = QM.generic("a", 2, 3)
    assert A.eta_conjugate(eta).shape == (3, 2)
    assert A.eta_conjugate(eta).eta_conjugate(eta).equals(A)
    X = DQM.generic("x", 2, 1)
    assert X.eta_conjugate(eta).eta_conjugate(eta).equals(X)


@pytest.mark.parametrize(
    "eta, unit_matrix, signs",
    [("i", I, (1, -1, 1, 1)), ("j", J, (1, 1, -1, 1)), ("k", K, (1, 1, 1, -1))],
)
def test_eta_conjugate_scalar_by_hand(eta, unit_matrix, signs):
    """q^{i*} = -i conj(q) i = q0 - q1 i + q2 j + q3 k, worked by hand (and similarly j, k)."""
    q = QM.generic("q", 1, 1)
    via_product = -(unit_matrix @ q.conjugate() @ unit_matrix)
    assert q.eta_conjugate(eta).equals(via_product)
    by_hand = QM.scalar(*(s * x for s, x in zip(signs, q.entry(0, 0))))
    assert q.eta_conjugate(eta).equals(by_hand)


def test_eta_conjugate_rejects_bad_unit():
    with pytest.raises(ValueError):
        QM.generic("a", 1, 1).eta_conjugate("1")


def test_lmul_rmul_scalar_match_matmul():
    A = QM.generic("a", 2, 2)
    q = sympy.symbols("c0:4", real=True)
    qI = QM(tuple(x * sympy.eye(2) for x in q))
    assert A.lmul_scalar(q).equals(qI @ A)
    assert A.rmul_scalar(q).equals(A @ qI)


# --------------------------------------------------------------------------- Kronecker and STP
@pytest.mark.parametrize("k", [1, 2, 3])
def test_kron_identity_matches_sympy(k):
    A = QM.generic("a", 2, 3)
    for c in range(4):
        assert A.kron_identity_right(k).components[c] == sympy.kronecker_product(
            A.components[c], sympy.eye(k))
        assert A.kron_identity_left(k).components[c] == sympy.kronecker_product(
            sympy.eye(k), A.components[c])


def test_kron_mixed_product():
    A, B = DQM.generic("a", 2, 1), DQM.generic("b", 1, 2)
    assert (A.kron_identity_right(2) @ B.kron_identity_right(2)).equals(
        (A @ B).kron_identity_right(2))
    assert (A.kron_identity_left(3) @ B.kron_identity_left(3)).equals(
        (A @ B).kron_identity_left(3))


def test_stp_reduces_to_product_when_sizes_match():
    A, B = DQM.generic("a", 2, 3), DQM.generic("b", 3, 1)
    assert A.stp_left(B) == A @ B
    assert A.stp_right(B) == A @ B
    P, Q = QM.generic("p", 1, 2), QM.generic("q", 2, 2)
    assert P.stp_left(Q).equals(P @ Q)
    assert P.stp_right(Q).equals(P @ Q)


@pytest.mark.parametrize(
    "m, n, p, q, shape",
    [(1, 2, 3, 1, (3, 2)), (2, 4, 2, 1, (2, 2)), (1, 2, 4, 3, (2, 3)), (2, 3, 1, 2, (2, 6))],
)
def test_stp_shapes(m, n, p, q, shape):
    """A in DQ^{m x n}, B in DQ^{p x q}: both STPs are (m t/n) x (q t/p), t = lcm(n, p)."""
    A, B = DQM.generic("a", m, n), DQM.generic("b", p, q)
    assert A.stp_left(B).shape == shape
    assert A.stp_right(B).shape == shape


def _sympy_kron_q(A: QuaternionMatrix, left: int, right: int) -> QuaternionMatrix:
    return QM(sympy.kronecker_product(sympy.eye(left), c, sympy.eye(right)) for c in A.components)


def test_stp_against_explicit_kronecker():
    A, B = QM.generic("a", 1, 2), QM.generic("b", 3, 2)  # t = 6
    expected_left = _sympy_kron_q(A, 1, 3) @ _sympy_kron_q(B, 1, 2)
    expected_right = _sympy_kron_q(A, 3, 1) @ _sympy_kron_q(B, 2, 1)
    assert A.stp_left(B).equals(expected_left)
    assert A.stp_right(B).equals(expected_right)
    assert not A.stp_left(B).equals(A.stp_right(B))
    X, Y = DQM.generic("x", 1, 2), DQM.generic("y", 3, 1)
    exp = DQM(_sympy_kron_q(X.st, 1, 3), _sympy_kron_q(X.dual, 1, 3)) @ DQM(
        _sympy_kron_q(Y.st, 1, 2), _sympy_kron_q(Y.dual, 1, 2))
    assert X.stp_left(Y).equals(exp)


def test_stp_associative_and_H():
    """Lemma 2.5 (b), (c) at one mismatched size."""
    A, B, C = DQM.generic("a", 1, 2), DQM.generic("b", 1, 1), DQM.generic("c", 1, 2)
    assert A.stp_left(B).stp_left(C).equals(A.stp_left(B.stp_left(C)))
    assert A.stp_left(B).H.equals(B.H.stp_left(A.H))
    assert A.stp_right(B).H.equals(B.H.stp_right(A.H))


# --------------------------------------------------------------------------- vector operators
@pytest.mark.parametrize("m, n", [(1, 1), (2, 3), (3, 2)])
def test_vector_operators_against_sympy_vec(m, n):
    X = DQM.generic("x", m, n)
    assert X.V_c().shape == (m * n, 1)
    assert X.V_r().shape == (m * n, 1)
    for c in range(8):
        assert X.V_c().components[c] == X.components[c].vec()
        assert X.V_r().components[c] == X.components[c].T.vec()
        assert X.V_r().components[c] == vec_r(X.components[c])


def test_lemma_2_7_vector_operators_of_product():
    A, X = DQM.generic("a", 2, 3), DQM.generic("x", 3, 2)
    assert (A @ X).V_r().equals(A.stp_left(X.V_r()))
    assert (A @ X).V_c().equals(A.stp_right(X.V_c()))


def test_lemma_2_8_conjugated_product():
    B, Y = DQM.generic("b", 2, 3), DQM.generic("y", 2, 2)
    assert (Y @ B).conjugate().V_c().equals(B.H.stp_left(Y.conjugate().V_c()))
    assert (Y @ B).conjugate().V_r().equals(B.H.stp_right(Y.conjugate().V_r()))


# --------------------------------------------------------------------------- structures
def test_printed_N_matrices():
    N1 = printed_N1(2, 3)
    assert N1.shape == (48, 48)
    assert list(N1.diagonal()) == [1] * 6 + [-1] * 42
    N2 = printed_N2(1, 2)
    assert N2.shape == (16, 16)
    assert list(N2.diagonal()) == [1] * 2 + [-1] * 14
    N3 = printed_N3(2)
    assert N3 == conjugation_sign_matrix(4)
    # the printed N1 differs from the conjugation sign pattern in block 5
    assert printed_N1(1, 1) != conjugation_sign_matrix(1)
    assert N1 * N1 == sympy.eye(48)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_H1_H2_representation(n):
    S = generic_symmetric("s", n)
    A = generic_antisymmetric("t", n)
    assert S == S.T and A == -A.T
    assert H1(n).shape == (n * n, n * (n + 1) // 2)
    assert H2(n).shape == (n * n, n * (n - 1) // 2)
    assert is_zero_matrix(vec_r(S) - H1(n) * symmetric_tilde(S))
    assert is_zero_matrix(vec_r(A) - H2(n) * antisymmetric_tilde(A))
    # coordinates are the independent entries, hence H1, H2 have full column rank
    assert H1(n).rank() == n * (n + 1) // 2
    assert H2(n).rank() == n * (n - 1) // 2


def test_symmetric_tilde_order():
    M = sympy.Matrix(3, 3, lambda i, j: 10 * (i + 1) + (j + 1))
    assert list(symmetric_tilde(M)) == [11, 12, 13, 22, 23, 33]
    assert list(antisymmetric_tilde(M)) == [12, 13, 23]


@pytest.mark.parametrize("n", [1, 2, 3])
def test_H_D_hermitian(n):
    X = DQM.generic_hermitian("h", n)
    assert X.H.equals(X)
    assert H_D(n).shape == (8 * n * n, 4 * n * n - 2 * n)
    assert is_zero_matrix(X.V_r().psi_c() - H_D(n) * hermitian_hat(X))


# --------------------------------------------------------------------------- brute-force numeric
def _hamilton_int(p, q):
    """Independent scalar Hamilton product on Python int 4-lists (index form)."""
    a, b, c, d = p
    e, f, g, h = q
    return [
        a * e - b * f - c * g - d * h,
        a * f + b * e + c * h - d * g,
        a * g - b * h + c * e + d * f,
        a * h + b * g - c * f + d * e,
    ]


def _int_qmatmul(P, Q):
    """P, Q: nested lists [row][col] -> 4-list of ints."""
    m, n, p = len(P), len(Q), len(Q[0])
    out = [[[0, 0, 0, 0] for _ in range(p)] for _ in range(m)]
    for i in range(m):
        for j in range(p):
            for k in range(n):
                prod = _hamilton_int(P[i][k], Q[k][j])
                out[i][j] = [x + y for x, y in zip(out[i][j], prod)]
    return out


def _random_values(rng, M, lo=-5, hi=5):
    return {s: rng.randint(lo, hi) for s in sorted(M.free_symbols, key=str)}


def _as_int_entries(M, c_offset, m, n):
    return [[[int(M.components[c_offset + c][i, j]) for c in range(4)] for j in range(n)]
            for i in range(m)]


def test_brute_force_quaternion_product():
    rng = random.Random(SEED)
    X, Z = QM.generic("x", 2, 3), QM.generic("z", 3, 2)
    product = X @ Z
    for _ in range(5):
        values = {**_random_values(rng, X), **_random_values(rng, Z)}
        x_int = _as_int_entries(X.subs(values), 0, 2, 3)
        z_int = _as_int_entries(Z.subs(values), 0, 3, 2)
        expected = _int_qmatmul(x_int, z_int)
        got = product.subs(values)
        for i in range(2):
            for j in range(2):
                assert [int(v) for v in got.entry(i, j)] == expected[i][j]


def test_brute_force_dual_quaternion_product():
    rng = random.Random(SEED + 1)
    X, Z = DQM.generic("x", 2, 2), DQM.generic("z", 2, 1)
    product = X @ Z
    for _ in range(3):
        values = {**_random_values(rng, X), **_random_values(rng, Z)}
        Xv, Zv = X.subs(values), Z.subs(values)
        xs, xi = _as_int_entries(Xv, 0, 2, 2), _as_int_entries(Xv, 4, 2, 2)
        zs, zi = _as_int_entries(Zv, 0, 2, 1), _as_int_entries(Zv, 4, 2, 1)
        exp_st = _int_qmatmul(xs, zs)
        a, b = _int_qmatmul(xs, zi), _int_qmatmul(xi, zs)
        got = product.subs(values)
        for i in range(2):
            entry = [int(v) for v in got.entry(i, 0)]
            assert entry[:4] == exp_st[i][0]
            assert entry[4:] == [u + v for u, v in zip(a[i][0], b[i][0])]


small_int = st.integers(min_value=-4, max_value=4)


@settings(max_examples=25, derandomize=True, deadline=None)
@given(st.lists(small_int, min_size=8, max_size=8), st.lists(small_int, min_size=8, max_size=8))
def test_psi_c_of_product_integer_scalars(x, z):
    """psi^c(xz) = psi(x) psi^c(z) for 1 x 1 dual quaternions with small integer entries."""
    X = DQM.from_components([[[v]] for v in x])
    Z = DQM.from_components([[[v]] for v in z])
    assert (X @ Z).psi_c() == X.psi() * Z.psi_c()
    st_part = _hamilton_int(x[:4], z[:4])
    dual = [u + v for u, v in zip(_hamilton_int(x[:4], z[4:]), _hamilton_int(x[4:], z[:4]))]
    assert list((X @ Z).psi_c()) == st_part + dual
