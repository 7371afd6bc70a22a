"""Every tier against the exact tier and against brute force (SymPy's exact pinv)."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
import sympy
from hypothesis import given
from hypothesis import strategies as st

from dqverify.numeric import (EXACT, FLOAT64, DQMatrix, MpTier, QMatrix, TierMismatchError, ball_tier, mp_tier,
                              tier_by_name, to_fraction)
from tests.strategies import dq_matrices, small_ints
from tests.tiers_support import TIER_IDS, TIERS, assert_matches_exact


@pytest.mark.parametrize("tier", TIERS, ids=TIER_IDS)
def test_product_and_psi_agree_with_exact(tier):
    rng = np.random.default_rng(11)
    X, Z = DQMatrix.random_integer(3, 2, rng), DQMatrix.random_integer(2, 4, rng)
    exact = X @ Z
    ours = X.to_tier(tier) @ Z.to_tier(tier)
    assert ours.tier is tier
    assert_matches_exact(tier, ours.data, exact.data)
    assert_matches_exact(tier, X.to_tier(tier).psi() @ Z.to_tier(tier).psi(), exact.psi())


@pytest.mark.parametrize("tier", TIERS, ids=TIER_IDS)
def test_conjugations_and_kron(tier):
    rng = np.random.default_rng(12)
    X = DQMatrix.random_integer(2, 3, rng)
    Xt = X.to_tier(tier)
    assert_matches_exact(tier, Xt.H.H.data, X.data)
    for eta in "ijk":
        assert_matches_exact(tier, Xt.eta_conjugate(eta).eta_conjugate(eta).data, X.data)
    # A (x) I_k against numpy's kron on the exact components
    for c in range(8):
        want = np.kron(X.component(c), np.eye(2, dtype=int).astype(object))
        assert_matches_exact(tier, Xt.kron_identity_right(2).component(c), want)
        want = np.kron(np.eye(3, dtype=int).astype(object), X.component(c))
        assert_matches_exact(tier, Xt.kron_identity_left(3).component(c), want)


def test_matrices_are_immutable():
    X = DQMatrix.zeros(2, 2)
    with pytest.raises(AttributeError):
        X.foo = 1
    with pytest.raises(ValueError):
        X.data[0, 0, 0] = 1


def test_mp_precision_is_local():
    import mpmath

    before = mpmath.mp.dps
    high = mp_tier(60)
    third = high.scalar(1) / 3
    assert mpmath.mp.dps == before
    assert abs(to_fraction(third) - sympy.Rational(1, 3)) < sympy.Rational(1, 10**58)


def test_ball_precision_is_restored():
    import flint

    before = flint.ctx.prec
    tier = tier_by_name("ball", prec=300)
    with tier.context():
        assert flint.ctx.prec == 300
    assert flint.ctx.prec == before


def _rank_deficient_system(rng, m, n, r):
    left = rng.integers(-3, 4, size=(m, r))
    right = rng.integers(-3, 4, size=(r, n))
    A = (left @ right) if r else np.zeros((m, n), dtype=int)
    b = rng.integers(-3, 4, size=(m, 1))
    return A.astype(object), b.astype(object)


@pytest.mark.parametrize("tier", TIERS, ids=TIER_IDS)
@pytest.mark.parametrize("shape", [(4, 3, 2), (3, 5, 1), (5, 5, 3), (2, 2, 0), (3, 3, 3)])
def test_min_norm_solve_matches_sympy_pinv(tier, shape):
    """Rank-deficient and inconsistent systems: tier answer == SymPy's exact pinv(A) b."""
    m, n, r = shape
    rng = np.random.default_rng(sum(shape))
    A, b = _rank_deficient_system(rng, m, n, r)
    reference = sympy.Matrix(A.tolist()).pinv() * sympy.Matrix(b.tolist())
    reference = np.array([[to_fraction(str(v))] for v in reference], dtype=object)
    x = tier.min_norm_solve(tier.asarray(A), tier.asarray(b))
    assert_matches_exact(tier, x, reference, scale=100)


@pytest.mark.parametrize("tier", TIERS, ids=TIER_IDS)
def test_rank_in_every_tier(tier):
    rng = np.random.default_rng(5)
    for r in range(4):
        A, _ = _rank_deficient_system(rng, 4, 4, r)
        expected = sympy.Matrix(A.tolist()).rank()
        assert tier.rank(tier.asarray(A)) == expected


@given(dq_matrices(2, 3), dq_matrices(3, 2), small_ints)
def test_psi_identities_exact(X, Z, lam):
    """Paper axyb Theorem 2.2 in the exact tier, on Hypothesis-drawn integer matrices."""
    assert ((X @ Z).psi() == X.psi() @ Z.psi()).all()
    assert ((X @ Z).psi_c() == X.psi() @ Z.psi_c()).all()
    assert (X.scale(lam).psi_c() == X.psi_c() * EXACT.scalar(lam)).all()


@given(st.integers(1, 3), st.integers(1, 3), st.integers(0, 2**32 - 1))
def test_tier_cross_agreement(m, n, seed):
    """float64 and mp agree with each other to float64 accuracy on random products."""
    rng = np.random.default_rng(seed)
    X, Z = DQMatrix.random_integer(m, n, rng), DQMatrix.random_integer(n, 2, rng)
    mp = mp_tier(30)
    a = (X.to_tier(FLOAT64) @ Z.to_tier(FLOAT64))
    b = (X.to_tier(mp) @ Z.to_tier(mp))
    assert a.max_abs_difference(b) < 1e-12


def test_from_entries_validates():
    with pytest.raises(ValueError, match="components"):
        DQMatrix.from_entries([[[1, 2, 3]]])
    with pytest.raises(ValueError, match="different lengths"):
        DQMatrix.from_entries([[[0] * 8, [0] * 8], [[0] * 8]])


def test_psi_c_roundtrip():
    rng = np.random.default_rng(3)
    X = DQMatrix.random_integer(3, 2, rng)
    assert DQMatrix.from_psi_c(X.psi_c(), EXACT) == X


# --- fast exact minimal-norm solve (fraction-free flint) against SymPy ------------------------

def _exact_matrix(rng, rows, cols, rank=None, thirds=False):
    from fractions import Fraction
    if rank is None:
        values = rng.integers(-3, 4, (rows, cols))
    else:
        values = rng.integers(-3, 4, (rows, rank)) @ rng.integers(-3, 4, (rank, cols))
    values = values.astype(object)
    return EXACT.asarray(values * Fraction(1, 3) if thirds else values)


@pytest.mark.parametrize("rows, cols, rank, thirds", [
    (3, 5, None, False), (5, 3, None, True), (4, 4, 2, False), (6, 4, 3, True),
    (4, 7, 1, False), (3, 3, 0, False), (1, 1, None, True), (6, 6, 5, True)])
def test_exact_min_norm_solve_matches_sympy_pinv(rows, cols, rank, thirds):
    import sympy
    from fractions import Fraction
    rng = np.random.default_rng(rows * 100 + cols * 10 + (rank or 0))
    M = _exact_matrix(rng, rows, cols, rank, thirds)
    b = _exact_matrix(rng, rows, 2, None, not thirds)
    z = EXACT.min_norm_solve(M, b)
    Ms = sympy.Matrix(rows, cols, [sympy.Rational(str(v)) for v in M.flat])
    bs = sympy.Matrix(rows, 2, [sympy.Rational(str(v)) for v in b.flat])
    expected = Ms.pinv() * bs
    assert [Fraction(str(v)) for v in z.flat] == [Fraction(str(v)) for v in expected]
    assert EXACT.rank(M) == Ms.rank()


def test_ball_min_norm_solve_encloses_the_exact_solution_to_50_digits():
    """Radius-0 balls: the exact flint solution rounded outward, so every ball contains it and is
    at most 10^-50 wide relative to it (prec 180 bits)."""
    from dqverify.numeric import ball_tier
    from dqverify.numeric.axyb import coefficient_matrix, rhs_vector

    rng = np.random.default_rng(50)
    A, B, C = (DQMatrix.random_integer(2, 2, rng) for _ in range(3))
    M, c = coefficient_matrix(A, B), rhs_vector(C)
    exact = EXACT.min_norm_solve(M, c)
    tier = ball_tier(180)
    balls = tier.min_norm_solve(tier.asarray(M), tier.asarray(c))
    for ball, value in zip(balls.flat, exact.flat):
        assert tier.contains(ball, value)
        assert to_fraction(ball.rad()) <= abs(to_fraction(value)) * to_fraction("1e-50") or value == 0


# --- a tier owns its numbers (issue #14): tiers are values, and never mix silently ---------------

def test_tiers_compare_by_value():
    """Each mp tier owns a private context, yet two tiers that compute alike are equal and hash alike."""
    assert mp_tier(40) == mp_tier(40) and hash(mp_tier(40)) == hash(mp_tier(40))
    assert mp_tier(40) != mp_tier(60)
    assert ball_tier(200) == ball_tier(200) and ball_tier(200) != ball_tier(201)
    assert FLOAT64 != EXACT and FLOAT64 != mp_tier(16) and EXACT != ball_tier(200)
    assert tier_by_name("mp", dps=30) == mp_tier(30) and tier_by_name("exact") == EXACT
    assert len({FLOAT64, EXACT, mp_tier(40), mp_tier(40), mp_tier(41), ball_tier(200)}) == 5
    assert FLOAT64 != "float64"                       # a tier is not its name


def test_mp_tier_around_a_context_is_that_context():
    import mpmath

    ctx = mpmath.MPContext()
    ctx.dps = 33
    tier = MpTier.around(ctx)
    assert tier.ctx is ctx and tier == mp_tier(33) and tier.describe() == "mp(dps=33)"
    assert MpTier.around(tier) is tier
    with pytest.raises(TypeError, match="mpmath context"):
        MpTier.around(3)


@pytest.mark.parametrize("tier, eps", [(FLOAT64, Fraction(1, 2 ** 52)), (mp_tier(40), Fraction(1, 2 ** 135)),
                                       (EXACT, 0), (ball_tier(200), Fraction(1, 2 ** 199))], ids=TIER_IDS)
def test_eps_is_the_gap_after_one(tier, eps):
    """``eps`` is machine epsilon in every tier, ``2**(1 - bits)`` (mp(40) carries 136 bits; exact: 0);
    in the rounding tiers 1 + eps is the next number after 1 and 1 + eps/2 rounds back to 1."""
    assert to_fraction(tier.eps) == eps
    if tier.floating:
        with tier.context():
            one = tier.scalar(1)
            assert one + tier.eps != one and one + tier.eps / 2 == one


def test_digits_and_rank_cutoff_per_tier():
    assert (FLOAT64.digits, mp_tier(40).digits, EXACT.digits, ball_tier(200).digits) == (17.0, 40.0, math.inf, 60.0)
    assert FLOAT64.rank_cutoff(3.0, (4, 6)) == 6 * 2.0 ** -52 * 3.0
    assert FLOAT64.rank_cutoff(3.0, (4, 6), tol=0.25) == 0.25
    mp = mp_tier(30)
    assert mp.rank_cutoff(mp.scalar(2), (5, 2)) == 5 * mp.ctx.eps * 2
    assert EXACT.rank_cutoff(EXACT.scalar(7), (3, 3)) == 0 and ball_tier(100).rank_cutoff(1, (3, 3)) == 0


@pytest.mark.parametrize("tier", TIERS, ids=TIER_IDS)
def test_sqrt_per_tier(tier):
    root = tier.sqrt(tier.scalar(Fraction(9, 4)))
    assert_matches_exact(tier, np.array([root], dtype=object), np.array([Fraction(3, 2)], dtype=object))
    if tier.is_exact:
        with pytest.raises(ValueError, match="not the square of a rational"):
            tier.sqrt(tier.scalar(2))


def test_capability_flags():
    """The flags say what a tier can do; exactly one kind of arithmetic each."""
    mp, ball = mp_tier(30), ball_tier(100)
    assert (FLOAT64.floating, FLOAT64.native, FLOAT64.encloses, FLOAT64.certified) == (True, True, False, False)
    assert (mp.floating, mp.native, mp.encloses, mp.certified) == (True, False, False, False)
    assert (EXACT.floating, EXACT.is_exact, EXACT.certified, EXACT.encloses) == (False, True, True, False)
    assert (ball.floating, ball.encloses, ball.certified, ball.is_exact) == (False, True, True, False)


def _pair(tier_a, tier_b, cls=DQMatrix):
    rng = np.random.default_rng(14)
    X = cls.random_integer(2, 2, rng)
    return X.to_tier(tier_a), X.to_tier(tier_b)


@pytest.mark.parametrize("operation", ["+", "-", "@", "==", "from_parts", "block", "axyb"])
def test_mixing_precisions_raises_a_clear_error(operation):
    """mp(40) with mp(60) used to compute silently in mp(40); now it names both tiers."""
    from dqverify.numeric.axyb import solve_axyb

    a, b = _pair(mp_tier(40), mp_tier(60))
    act = {"+": lambda: a + b, "-": lambda: a - b, "@": lambda: a @ b, "==": lambda: a == b,
           "from_parts": lambda: DQMatrix.from_parts(a.standard, b.dual),
           "block": lambda: DQMatrix.block([[a, b]]),
           "axyb": lambda: solve_axyb(a, b, a)}[operation]
    with pytest.raises(TierMismatchError, match=r"mp\(dps=40\) and mp\(dps=60\).*\.to_tier\(") as info:
        act()
    assert isinstance(info.value, ValueError)
    assert {info.value.left, info.value.right} == {mp_tier(40), mp_tier(60)}


def test_mixing_kinds_raises_and_equal_tiers_combine():
    a, b = _pair(FLOAT64, EXACT, QMatrix)
    for act in (lambda: a + b, lambda: a @ b, lambda: a == b):
        with pytest.raises(TierMismatchError, match="float64 and exact"):
            act()
    assert a.exactly_equals(b)                        # the cross-tier comparison, on rational values
    x, y = _pair(mp_tier(40), mp_tier(40))            # two contexts, one tier: they combine
    assert (x + y).tier == mp_tier(40) and x == y and (x @ y).tier == mp_tier(40)
    assert (x == "not a matrix") is False
