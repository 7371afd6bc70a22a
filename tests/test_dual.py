"""Dual numbers, single dual quaternions and their functions (paper sdqo, Sections 2.1-2.3 and 3).

Reference values come from independent computations: Python's lexicographic tuple order for
the total order, SymPy with a symbol ``eps`` (``eps**2 -> 0``) for dual arithmetic,
``sympy.Quaternion`` for Hamilton products, hand derivations for exp/log values.
"""
from __future__ import annotations

import math
from fractions import Fraction

import flint
import mpmath
import pytest
import sympy
from hypothesis import assume, given
from hypothesis import strategies as st

from dqverify.numeric.dqfunctions import (
    DualQuaternion,
    axis_angle,
    dot,
    paper_log,
    qmul,
    quaternion_exp,
    quaternion_log,
    rotation_quaternion,
    two_norm,
)
from dqverify.numeric.dual import DualNumber, scalar_sqrt

fractions = st.fractions(min_value=-5, max_value=5, max_denominator=6)
small = st.integers(-3, 3)
duals = st.builds(DualNumber, fractions, fractions)
# pairs with equal standard parts occur often, so the tie-breaking rule is exercised
tied_duals = st.builds(DualNumber, st.sampled_from([Fraction(-1), Fraction(0), Fraction(1, 2)]), fractions)
any_duals = st.one_of(duals, tied_duals)
quats = st.tuples(small, small, small, small)
dqs = st.builds(DualQuaternion, quats, quats)


def _ctx(dps: int = 50):
    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


# ------------------------------------------------------------------------------------------
# Section 2.1: the total order
# ------------------------------------------------------------------------------------------
@given(any_duals, any_duals)
def test_total_order_matches_lexicographic_reference(p, q):
    ref = (p.std, p.dual) <= (q.std, q.dual)       # independent: tuple order
    assert (p <= q) == ref
    assert (p < q) == ((p.std, p.dual) < (q.std, q.dual))
    assert (p >= q) == ((p.std, p.dual) >= (q.std, q.dual))
    assert (p > q) == ((p.std, p.dual) > (q.std, q.dual))


@given(any_duals, any_duals)
def test_total_order_antisymmetric_and_total(p, q):
    assert p <= q or q <= p                       # totality
    if p <= q and q <= p:                         # antisymmetry
        assert p == q
    assert (p < q) + (p == q) + (p > q) == 1      # trichotomy


@given(any_duals, any_duals, any_duals)
def test_total_order_transitive_and_translation_invariant(p, q, r):
    if p <= q and q <= r:
        assert p <= r
    if p <= q:
        assert p + r <= q + r


@given(any_duals)
def test_sign_predicates_follow_the_order(p):
    assert p.is_positive() == (p.std > 0 or (p.std == 0 and p.dual > 0))
    assert p.is_nonnegative() == (p.std > 0 or (p.std == 0 and p.dual >= 0))
    assert p.is_appreciable() == (p.std != 0)
    assert p.is_positive() != p.is_nonpositive()


def test_order_examples():
    # an infinitesimal positive number is below every positive real, above 0
    tiny = DualNumber(0, 10 ** 9)
    assert 0 < tiny < DualNumber(Fraction(1, 10 ** 9), -10 ** 9)
    assert sorted([DualNumber(1, 2), DualNumber(0, 5), DualNumber(1, -3)]) == [
        DualNumber(0, 5), DualNumber(1, -3), DualNumber(1, 2)]
    assert DualNumber(2, 0) == 2 and hash(DualNumber(2, 0)) == hash(2)


# ------------------------------------------------------------------------------------------
# dual arithmetic against SymPy with eps**2 = 0
# ------------------------------------------------------------------------------------------
EPS = sympy.Symbol("eps")


def _sym(x: DualNumber):
    return sympy.Rational(x.std) + sympy.Rational(x.dual) * EPS


def _parts(expr) -> tuple[Fraction, Fraction]:
    expr = sympy.expand(expr)
    assert sympy.degree(expr, EPS) <= 1
    c0, c1 = expr.coeff(EPS, 0), expr.coeff(EPS, 1)
    return Fraction(int(c0.p), int(c0.q)), Fraction(int(c1.p), int(c1.q))


def _truncate(expr):
    """Drop eps^2 and higher: the Taylor polynomial of degree 1 in eps."""
    return sympy.series(expr, EPS, 0, 2).removeO()


@given(duals, duals)
def test_arithmetic_against_sympy(p, q):
    assert (p + q).to_fractions() == _parts(_sym(p) + _sym(q))
    assert (p - q).to_fractions() == _parts(_sym(p) - _sym(q))
    assert (p * q).to_fractions() == _parts(_truncate(_sym(p) * _sym(q)))
    assert (-p).to_fractions() == _parts(-_sym(p))
    assert (p ** 3).to_fractions() == _parts(_truncate(_sym(p) ** 3))


@given(duals, duals)
def test_division_against_sympy_series(p, q):
    assume(q.std != 0)
    assert (p / q).to_fractions() == _parts(_truncate(_sym(p) / _sym(q)))
    assert (p / q) * q == p


def test_division_by_infinitesimal_is_undefined():
    with pytest.raises(ZeroDivisionError):
        DualNumber(1, 2) / DualNumber(0, 3)


def test_arithmetic_in_every_scalar_type():
    ctx = _ctx(30)
    for a, b, c, d in [(3, 1, 2, 5), (Fraction(3), Fraction(1), Fraction(2), Fraction(5)),
                       (flint.fmpq(3), flint.fmpq(1), flint.fmpq(2), flint.fmpq(5)),
                       (3.0, 1.0, 2.0, 5.0), (ctx.mpf(3), ctx.mpf(1), ctx.mpf(2), ctx.mpf(5))]:
        quotient = DualNumber(a, b) / DualNumber(c, d)
        # (3 + e)/(2 + 5e) = 3/2 + (1*2 - 3*5)/4 e = 3/2 - 13/4 e
        assert float(quotient.std) == 1.5 and float(quotient.dual) == -3.25
    assert isinstance((DualNumber(3, 1) / DualNumber(2, 5)).std, Fraction)


# ------------------------------------------------------------------------------------------
# square roots, and why (11) cannot be read literally
# ------------------------------------------------------------------------------------------
@given(fractions.filter(lambda v: v > 0), fractions)
def test_sqrt_of_exact_square(a, b):
    x = DualNumber(a * a, b)
    root = x.sqrt()
    assert root * root == x and root.std > 0


def test_sqrt_tiers_and_errors():
    ctx = _ctx(40)
    r = DualNumber(ctx.mpf(2), ctx.mpf(1)).sqrt(ctx)
    assert abs(r.std - ctx.sqrt(2)) < ctx.mpf(10) ** -38 and abs(r.dual - 1 / (2 * ctx.sqrt(2))) < ctx.mpf(10) ** -38
    f = DualNumber(2.0, 1.0).sqrt()
    assert f.std == math.sqrt(2.0)
    assert DualNumber(flint.fmpq(9, 4), flint.fmpq(3)).sqrt() == DualNumber(flint.fmpq(3, 2), flint.fmpq(1))
    assert DualNumber(0, 0).sqrt() == DualNumber(0, 0)
    with pytest.raises(ValueError, match="not the square of a rational"):
        DualNumber(Fraction(2), 0).sqrt()
    with pytest.raises(ValueError, match="infinitesimal"):
        DualNumber(0, 4).sqrt()                   # sqrt(4 eps) does not exist
    with pytest.raises(ValueError):
        DualNumber(-1, 0).sqrt()
    assert scalar_sqrt(Fraction(2), ctx) == ctx.sqrt(2)


@given(fractions, fractions)
def test_no_dual_number_squares_to_a_nonzero_infinitesimal(x, y):
    square = DualNumber(x, y) * DualNumber(x, y)
    assert not (square.std == 0 and square.dual != 0)


# ------------------------------------------------------------------------------------------
# Section 2.3: dual quaternions
# ------------------------------------------------------------------------------------------
def _sympy_quat(q):
    return sympy.Quaternion(*[sympy.Rational(c) for c in q])


def _sq_tuple(s):
    return tuple(Fraction(int(sympy.Rational(c).p), int(sympy.Rational(c).q)) for c in (s.a, s.b, s.c, s.d))


@given(quats, quats)
def test_hamilton_product_against_sympy(a, b):
    assert tuple(Fraction(c) for c in qmul(a, b)) == _sq_tuple(_sympy_quat(a) * _sympy_quat(b))


@given(dqs, dqs)
def test_dual_quaternion_product_against_eps_expansion(p, q):
    product = p * q
    assert tuple(Fraction(c) for c in product.st) == _sq_tuple(_sympy_quat(p.st) * _sympy_quat(q.st))
    dual = _sympy_quat(p.st) * _sympy_quat(q.du) + _sympy_quat(p.du) * _sympy_quat(q.st)
    assert tuple(Fraction(c) for c in product.du) == _sq_tuple(dual)
    assert (p * q).conj() == q.conj() * p.conj()           # (pq)^* = q^* p^*
    assert DualQuaternion.from_vector8(p.to_vector8()) == p


@given(dqs)
def test_inverse_exact(q):
    assume(q.is_appreciable())
    inv = q.inverse()
    assert inv * q == DualQuaternion.one() and q * inv == DualQuaternion.one()
    qf = DualQuaternion(tuple(flint.fmpq(c) for c in q.st), tuple(flint.fmpq(c) for c in q.du))
    assert qf.inverse() * qf == DualQuaternion.one()


def test_infinitesimal_is_not_invertible():
    with pytest.raises(ZeroDivisionError):
        DualQuaternion((0, 0, 0, 0), (1, 0, 0, 0)).inverse()


# Pythagorean quadruples a^2 + b^2 + c^2 + d^2 = e^2 make |q| rational
QUADRUPLES = [((1, 2, 2, 0), 3), ((2, 3, 6, 0), 7), ((1, 4, 8, 0), 9), ((2, 6, 9, 0), 11),
              ((1, 1, 1, 1), 2), ((1, 2, 4, 10), 11), ((2, 4, 5, 6), 9)]


@pytest.mark.parametrize("quadruple,norm", QUADRUPLES)
@given(du=quats, perm=st.permutations([0, 1, 2, 3]), sign=st.sampled_from([1, -1]),
       scale=st.sampled_from([Fraction(1), Fraction(1, 3), Fraction(5, 2)]))
def test_magnitude_squared_is_q_qconj(quadruple, norm, du, perm, sign, scale):
    st_part = tuple(sign * scale * quadruple[i] for i in perm)
    q = DualQuaternion(st_part, tuple(Fraction(c) for c in du))
    m = q.magnitude()                                       # (5), exact
    assert m.std == scale * norm
    qq = q * q.conj()
    assert qq.st[1:] == (0, 0, 0) and qq.du[1:] == (0, 0, 0)  # q q^* is a dual number
    assert m * m == DualNumber(qq.st[0], qq.du[0])
    assert m * m == q.magnitude_squared()


def test_magnitude_infinitesimal_and_mp():
    assert DualQuaternion((0, 0, 0, 0), (2, 3, 6, 0)).magnitude() == DualNumber(0, 7)
    ctx = _ctx(50)
    q = DualQuaternion((ctx.mpf(1), 1, 1, 0), (0, 2, 0, -1))
    m = q.magnitude(ctx)
    # |q| = sqrt(3); q q_d^* + q_d q^* = 2 Re(q q_d^*) = 2 (1*0 + 1*2 + 1*0 + 0*(-1)) = 4
    assert abs(m.std - ctx.sqrt(3)) < ctx.mpf(10) ** -48
    assert abs(m.dual - 4 / (2 * ctx.sqrt(3))) < ctx.mpf(10) ** -48
    with pytest.raises(ValueError):
        DualQuaternion((1, 1, 0, 0), (0, 0, 0, 0)).magnitude()   # sqrt(2) is not rational


def test_unit_dual_quaternion_from_rotation_translation_mp():
    ctx = _ctx(50)
    axis = (ctx.mpf(2) / 7, ctx.mpf(3) / 7, ctx.mpf(6) / 7)
    q = DualQuaternion.from_rotation_translation(ctx.mpf("1.3"), axis, (1, -2, ctx.mpf("0.5")), ctx)
    norm_defect, six = q.unit_defect()                       # |q|^2 - 1 and (6)
    assert abs(norm_defect) < ctx.mpf(10) ** -45 and abs(six) < ctx.mpf(10) ** -45
    assert q.is_unit(tol=ctx.mpf(10) ** -45)
    # the second form of (6): q^* q_d + q_d^* q = 0 too
    other = [x + y for x, y in zip(qmul(q.st[:1] + tuple(-c for c in q.st[1:]), q.du),
                                   qmul(q.du[:1] + tuple(-c for c in q.du[1:]), q.st))]
    assert max(abs(c) for c in other) < ctx.mpf(10) ** -45
    m = q.magnitude(ctx)
    assert abs(m.std - 1) < ctx.mpf(10) ** -45 and abs(m.dual) < ctx.mpf(10) ** -45
    # a unit dual quaternion's inverse is its conjugate
    assert (q.inverse() - q.conj()).max_abs_difference(DualQuaternion((0,) * 4, (0,) * 4)) < 1e-45
    assert mpmath.mp.dps == 15                              # the global context is untouched


def test_exact_unit_dual_quaternion():
    q = (Fraction(1, 3), Fraction(2, 3), Fraction(2, 3), Fraction(0))   # |q| = 1
    p = (0, Fraction(5), Fraction(-1, 2), Fraction(7))
    qd = tuple(c / 2 for c in qmul(q, p))                                # (7)
    assert DualQuaternion(q, qd).is_unit()
    assert not DualQuaternion(q, (1, 0, 0, 0)).is_unit()


# ------------------------------------------------------------------------------------------
# exp and log, (1), (2), (9)
# ------------------------------------------------------------------------------------------
def test_quaternion_exp_log_unit_1_2():
    ctx = _ctx(50)
    axis = (ctx.mpf(1) / 3, ctx.mpf(2) / 3, -ctx.mpf(2) / 3)
    for theta in (ctx.mpf("0.4"), ctx.mpf(3), ctx.mpf(6)):
        q = rotation_quaternion(theta, axis, ctx)                         # (1)
        half = [0] + [theta / 2 * x for x in axis]
        e = quaternion_exp(half, ctx)
        assert max(abs(a - b) for a, b in zip(e, q)) < ctx.mpf(10) ** -45
        log = quaternion_log(q, ctx)                                      # (2)
        assert max(abs(a - b) for a, b in zip(log, half)) < ctx.mpf(10) ** -45
        angle, ax = axis_angle(q, ctx)
        assert abs(angle - theta) < ctx.mpf(10) ** -45
        assert max(abs(a - b) for a, b in zip(ax, axis)) < ctx.mpf(10) ** -45


def _mp_dq(ctx, values):
    return DualQuaternion.from_vector8([ctx.mpf(v) for v in values])


@pytest.mark.parametrize("values", [
    ("0.9", "0.3", "-0.2", "0.5", "0.1", "1.5", "-2", "0.25"),
    ("-0.5", "1.2", "0.7", "-1.1", "2", "0", "1", "-3"),
    ("2", "0", "0", "0", "1", "2", "3", "4"),                  # real standard part
])
def test_exp_log_roundtrip_mp(values):
    ctx = _ctx(50)
    q = _mp_dq(ctx, values)
    log = q.log(ctx)
    assert log.exp(ctx).max_abs_difference(q) < 1e-40           # exp(log q^) = q^
    # the power series (an independent evaluation of exp) agrees with the closed form
    assert log.exp(ctx, terms=150).max_abs_difference(q) < 1e-40
    assert q.exp(ctx).max_abs_difference(q.exp(ctx, terms=150)) < 1e-40
    assert q.exp(ctx).log(ctx).max_abs_difference(q) < 1e-40     # |Im q| < pi: principal branch


def test_exp_series_exact_dual_part_is_sum_formula():
    # exp(a + b e) dual part = sum_k 1/k! sum_j a^j b a^(k-1-j); the exact truncated series of
    # a nilpotent-free small case: a = i, b = j, 6 terms, computed by hand with a^2 = -1:
    # k=1: b; k=2: (ab + ba)/2 = 0; k=3: (a^2 b + a b a + b a^2)/6 = (-j + j - j)/6 = -j/6;
    # k=4: (a^3 b + a^2 b a + a b a^2 + b a^3)/24 = 0; k=5: 5 terms = (j - j + j - j + j)/120 = j/120
    q = DualQuaternion((0, 1, 0, 0), (0, 0, 1, 0))
    series = q.exp("exact", terms=6)
    assert series.du == (0, 0, 1 - Fraction(1, 6) + Fraction(1, 120), 0)
    assert series.st == (1 - Fraction(1, 2) + Fraction(1, 24), 1 - Fraction(1, 6) + Fraction(1, 120), 0, 0)


def test_paper_log_9_parallel_translation_is_right():
    ctx = _ctx(50)
    theta = ctx.mpf("1.1")
    axis = (ctx.mpf(2) / 3, ctx.mpf(-1) / 3, ctx.mpf(2) / 3)
    p = tuple(ctx.mpf("2.5") * c for c in axis)                 # p parallel to the axis
    q = DualQuaternion.from_rotation_translation(theta, axis, p, ctx)
    assert paper_log(theta, axis, p).exp(ctx).max_abs_difference(q) < 1e-40
    assert q.log(ctx).max_abs_difference(paper_log(theta, axis, p)) < 1e-40


def test_paper_log_9_fails_for_generic_translation():
    """Finding in (9): exp((1/2)(theta x + eps p)) != q + (eps/2) q p for p not parallel to x.

    Hand computation for theta = pi/2, x = k, p = i (so a = (pi/4) k, b = i/2 anticommutes with a):
    exp(a + b eps) has dual part sinc(pi/4) i / 2 = (sqrt(2)/pi) i, while (7) gives
    q_d = (1/2)(cos(pi/4) + k sin(pi/4)) i = (sqrt(2)/4)(i + j).
    """
    ctx = _ctx(50)
    theta = ctx.pi / 2
    q = DualQuaternion.from_rotation_translation(theta, (0, 0, 1), (1, 0, 0), ctx)
    r2 = ctx.sqrt(2)
    expected_q = DualQuaternion((r2 / 2, 0, 0, r2 / 2), (0, r2 / 4, r2 / 4, 0))
    assert q.max_abs_difference(expected_q) < 1e-45
    printed = paper_log(theta, (0, 0, 1), (1, 0, 0)).exp(ctx)
    expected_printed = DualQuaternion((r2 / 2, 0, 0, r2 / 2), (0, r2 / ctx.pi, 0, 0))
    assert printed.max_abs_difference(expected_printed) < 1e-45
    assert printed.max_abs_difference(q) > 1e-3                 # 0.3535..., the j component
    assert abs(printed.max_abs_difference(q) - float(r2 / 4)) < 1e-12
    # the true log has the right standard part (theta/2) x but a different dual part than p/2
    log = q.log(ctx)
    assert max(abs(a - b) for a, b in zip(log.st, (0, 0, 0, ctx.pi / 4))) < 1e-45
    assert max(abs(a - b) for a, b in zip(log.du, (0, ctx.mpf(1) / 2, 0, 0))) > 1e-3
    # hand-derived corrected dual part: (1/2) (theta/2)/sin(theta/2) q p = (pi/8)(i + j)
    assert max(abs(a - b) for a, b in zip(log.du, (0, ctx.pi / 8, ctx.pi / 8, 0))) < 1e-45


def test_paper_log_9_generic_float():
    q = DualQuaternion.from_rotation_translation(0.8, (0.6, 0.0, 0.8), (1.0, 2.0, -1.0))
    assert paper_log(0.8, (0.6, 0.0, 0.8), (1.0, 2.0, -1.0)).exp().max_abs_difference(q) > 1e-3
    assert q.log().exp().max_abs_difference(q) < 1e-14


# ------------------------------------------------------------------------------------------
# (10), (11): the 2-norm
# ------------------------------------------------------------------------------------------
def test_two_norm_10_exact():
    x = [DualQuaternion((1, 2, 2, 0), (1, 0, 3, -1)), DualQuaternion((0, 0, 0, 4), (2, 1, 1, 5)),
         DualQuaternion((0, 0, 0, 0), (7, 7, 7, 7))]       # an infinitesimal entry adds nothing
    norm = two_norm(x)
    assert norm.std == 5                                   # sqrt(9 + 16)
    xx = dot(x, x)                                         # x^* x, a positive dual number
    assert xx.st[1:] == (0, 0, 0) and xx.du[1:] == (0, 0, 0)
    assert norm * norm == DualNumber(xx.st[0], xx.du[0])
    assert DualNumber(xx.st[0], xx.du[0]).is_positive()


def test_two_norm_10_mp_is_sqrt_of_x_star_x():
    ctx = _ctx(50)
    x = [_mp_dq(ctx, ("0.3", "-1", "2", "0.5", "1", "2", "-0.5", "0")),
         _mp_dq(ctx, ("1.5", "0.2", "0", "-0.7", "0", "3", "1", "1"))]
    norm = two_norm(x, ctx)
    xx = dot(x, x)
    assert abs(norm.std ** 2 - xx.st[0]) < 1e-45 and abs(2 * norm.std * norm.dual - xx.du[0]) < 1e-45
    # it is also sqrt(sum |x_i|^2) with the magnitudes (5) taken literally
    total = sum((v.magnitude(ctx) * v.magnitude(ctx) for v in x[1:]), x[0].magnitude(ctx) * x[0].magnitude(ctx))
    literal = total.sqrt(ctx)
    assert abs(literal.std - norm.std) < 1e-45 and abs(literal.dual - norm.dual) < 1e-45


def test_two_norm_11_infinitesimal_reading():
    x = [DualQuaternion((0, 0, 0, 0), (1, 2, 2, 0)), DualQuaternion((0, 0, 0, 0), (0, 0, 0, 4))]
    assert two_norm(x) == DualNumber(0, 5)                # sqrt(9 + 16) eps
    # the literal OCR reading sqrt(25 eps) has no value in the dual numbers
    with pytest.raises(ValueError):
        DualNumber(0, 25).sqrt()
