"""Random standard dual quaternion functions (paper sdqo, Section 3), drawn with recorded seeds.

Theorems 3.2, 3.5, 3.6 and Corollaries 3.3, 3.4 speak of *all* standard functions, so their
checks draw a fresh function for every instance from the seeded generator of that instance
(``sampled_check`` records the seed pair, and the counterexample records the function's text):

* a smooth real function ``phi`` (a random expression tree of polynomials with rational
  coefficients, exp, sin, sqrt(1 + t^2), scaling, powers and compositions) is lifted to the dual
  numbers by dual arithmetic, which is exactly ``phi^(a + b eps) = phi(a) + phi'(a) b eps``;
* a standard *base* map from dual quaternion vectors to dual numbers (the magnitude |x_i|, the
  2-norm, the real part of x_i or of c^ x_i for a random constant c^, |x_i|^2);
* a standard function is ``phi^ o base`` (sometimes a sum of two), a dual quaternion valued one a
  random polynomial in x_i with dual quaternion coefficients (standard because the standard part
  map is a ring homomorphism), a unit-valued one that divided by its magnitude.

The *non-standard* functions used by the mutants add a multiple of a dual component of the
argument to the standard part of the value.

>>> import mpmath, numpy as np
>>> ctx = mpmath.MPContext(); ctx.dps = 30
>>> f = random_standard(np.random.default_rng(3), ctx)
>>> x = random_vector(np.random.default_rng(4), ctx)
>>> y = redraw_dual(np.random.default_rng(5), ctx, x)
>>> same_standard(f(x), f(y))
True
>>> g = non_standard(np.random.default_rng(3), ctx)
>>> same_standard(g(x), g(y))
False
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from dqverify.numeric.dqfunctions import DualQuaternion, two_norm
from dqverify.numeric.dual import DualNumber

__all__ = ["Function", "random_real", "random_standard", "non_standard", "random_dq_valued", "random_unit_valued",
           "random_vector", "redraw_dual", "same_standard", "TOLERANCE"]

TOLERANCE = 1e-30


@dataclass(frozen=True)
class Function:
    """A function with its text (for the record) and its kind (for the tally)."""

    text: str
    kind: str
    evaluate: Callable
    tags: tuple[str, ...] = ()

    def __call__(self, *args):
        return self.evaluate(*args)


def _rational(rng, low=-8, high=8, scale=4, nonzero=False):
    from fractions import Fraction

    value = 0
    while value == 0:
        value = int(rng.integers(low, high + 1))
        if not nonzero:
            break
    return Fraction(value, scale)


def _lift(value_and_derivative):
    """phi^(a + b eps) = phi(a) + phi'(a) b eps from phi(a), phi'(a)."""
    def lifted(t: DualNumber) -> DualNumber:
        value, slope = value_and_derivative(t.std)
        return DualNumber(value, slope * t.dual)
    return lifted


def random_real(rng, ctx, depth: int = 2) -> Function:
    """A smooth real function of one variable, lifted to the dual numbers (``phi^``)."""
    kinds = ["polynomial", "exp", "sin", "sqrt(1+t^2)", "power"] + (["scaled", "composition"] if depth > 0 else [])
    kind = kinds[int(rng.integers(0, len(kinds)))]
    mpf = ctx.mpf
    if kind == "polynomial":
        coefficients = [_rational(rng) for _ in range(int(rng.integers(2, 5)))]
        text = " + ".join(f"({c})t^{k}" for k, c in enumerate(coefficients))

        def poly(t):
            total = DualNumber(mpf(0), mpf(0))
            power = DualNumber(mpf(1), mpf(0))
            for c in coefficients:
                total = total + power * DualNumber(mpf(c.numerator) / c.denominator, mpf(0))
                power = power * t
            return total
        return Function(text, kind, poly)
    if kind == "exp":
        c = _rational(rng, -4, 4, 4, nonzero=True)
        k = mpf(c.numerator) / c.denominator
        return Function(f"exp(({c})t)", kind, _lift(lambda a: (ctx.exp(k * a), k * ctx.exp(k * a))))
    if kind == "sin":
        c = _rational(rng, -6, 6, 4, nonzero=True)
        k = mpf(c.numerator) / c.denominator
        return Function(f"sin(({c})t)", kind, _lift(lambda a: (ctx.sin(k * a), k * ctx.cos(k * a))))
    if kind == "sqrt(1+t^2)":
        return Function("sqrt(1 + t^2)", kind, _lift(lambda a: (ctx.sqrt(1 + a * a), a / ctx.sqrt(1 + a * a))))
    if kind == "power":
        m = int(rng.integers(2, 5))
        return Function(f"t^{m}", kind, lambda t: t ** m)
    inner = random_real(rng, ctx, depth - 1)
    if kind == "scaled":
        c = _rational(rng, nonzero=True)
        k = DualNumber(mpf(c.numerator) / c.denominator, mpf(0))
        return Function(f"({c}) * [{inner.text}]", "scaled", lambda t: k * inner(t))
    outer = random_real(rng, ctx, depth - 1)
    return Function(f"[{outer.text}] o [{inner.text}]", "composition", lambda t: outer(inner(t)))


def _constant_dq(rng, ctx) -> DualQuaternion:
    return DualQuaternion(tuple(ctx.mpf(int(v)) / 3 for v in rng.integers(-4, 5, size=4)),
                          tuple(ctx.mpf(int(v)) / 3 for v in rng.integers(-4, 5, size=4)))


def _base(rng, ctx, n: int) -> Function:
    """A standard map from DQ^n to the dual numbers."""
    kind = ["magnitude", "2-norm", "real part", "real part of c x_i", "squared magnitude"][int(rng.integers(0, 5))]
    i = int(rng.integers(0, n))
    if kind == "magnitude":
        return Function(f"|x_{i + 1}|", kind, lambda x: x[i].magnitude(ctx))
    if kind == "2-norm":
        return Function("||x||_2", kind, lambda x: two_norm(x, ctx))
    if kind == "real part":
        return Function(f"Re x_{i + 1}", kind, lambda x: DualNumber(x[i].st[0], x[i].du[0]))
    if kind == "squared magnitude":
        return Function(f"|x_{i + 1}|^2", kind, lambda x: x[i].magnitude_squared())
    c = _constant_dq(rng, ctx)

    def real_part(x):
        product = c * x[i]
        return DualNumber(product.st[0], product.du[0])
    return Function(f"Re(c x_{i + 1}), c = {[str(v) for v in c.to_vector8()]}", kind, real_part)


def random_standard(rng, ctx, n: int = 2) -> Function:
    """``phi^ o base`` (or the sum of two such): a standard function DQ^n -> dual numbers."""
    phi, base = random_real(rng, ctx), _base(rng, ctx, n)
    tags = (f"phi: {phi.kind.split(' ')[0]}", f"base: {base.kind}")
    first = Function(f"[{phi.text}]({base.text})", f"{phi.kind} of {base.kind}", lambda x: phi(base(x)), tags)
    if rng.integers(0, 3):
        return first
    phi2, base2 = random_real(rng, ctx), _base(rng, ctx, n)
    return Function(f"{first.text} + [{phi2.text}]({base2.text})", f"sum: {first.kind}",
                    lambda x: first(x) + phi2(base2(x)), tags + ("sum of two",))


def non_standard(rng, ctx, n: int = 2) -> Function:
    """A standard function plus ``c`` times the sum of the dual components of ``x_i`` in the *standard*
    part: not standard (also when ``x_i`` is a dual number, whose dual part has one component)."""
    f = random_standard(rng, ctx, n)
    i = int(rng.integers(0, n))
    c = _rational(rng, nonzero=True)
    weight = ctx.mpf(c.numerator) / c.denominator

    def polluted(x):
        value = f(x)
        return DualNumber(value.std + weight * sum(x[i].du), value.dual)
    return Function(f"{f.text} + ({c}) sum((x_{i + 1})_d) (in the standard part)", "not standard", polluted,
                    ("not standard",))


def random_dq_valued(rng, ctx, n: int = 2, standard: bool = True) -> Function:
    """``c0 + c1 x_i c2 + x_i c3 x_i``: standard, dual quaternion valued (``standard=False`` adds a dual
    component of the argument to the standard part)."""
    c0, c1, c2, c3 = (_constant_dq(rng, ctx) for _ in range(4))
    i = int(rng.integers(0, n))

    def h(x):
        xi = x[i]
        return c0 + c1 * xi * c2 + xi * c3 * xi
    text = f"c0 + c1 x_{i + 1} c2 + x_{i + 1} c3 x_{i + 1}, c = {[[str(v) for v in c.to_vector8()] for c in (c0, c1, c2, c3)]}"
    if standard:
        return Function(text, "polynomial in x_i", h, ("dual quaternion polynomial",))
    k = int(rng.integers(0, 4))

    def polluted(x):
        value = h(x)
        shifted = tuple(v + (x[i].du[k] if j == 0 else 0) for j, v in enumerate(value.st))
        return DualQuaternion(shifted, value.du)
    return Function(text + f" + (x_{i + 1})_d[{k}] in the standard part", "not standard", polluted,
                    ("not standard",))


def _normalized(h: Function, ctx) -> Function:
    def unit(x):
        value = h(x)
        mag = value.magnitude(ctx)
        return value.dual_scale(DualNumber(1 / mag.std, -mag.dual / (mag.std * mag.std)))
    return Function(f"h / |h|, h = {h.text}", f"unit: {h.kind}", unit, h.tags)


def random_unit_valued(rng, ctx, n: int = 2, standard: bool = True) -> Function:
    """``h / |h|`` for a random dual quaternion valued ``h``: unit dual quaternion values."""
    return _normalized(random_dq_valued(rng, ctx, n, standard), ctx)


def random_vector(rng, ctx, n: int = 2) -> list[DualQuaternion]:
    """Dual quaternions with appreciable standard parts (entries k/7 and k/5)."""
    out = []
    for _ in range(n):
        st = [ctx.mpf(int(v)) / 7 for v in rng.integers(-9, 10, size=4)]
        if all(v == 0 for v in st):
            st[0] = ctx.mpf(1)
        out.append(DualQuaternion(tuple(st), tuple(ctx.mpf(int(v)) / 5 for v in rng.integers(-9, 10, size=4))))
    return out


def redraw_dual(rng, ctx, x: list[DualQuaternion]) -> list[DualQuaternion]:
    """The same standard parts with new dual parts."""
    return [DualQuaternion(v.st, tuple(ctx.mpf(int(c)) / 3 for c in rng.integers(-9, 10, size=4))) for v in x]


def _standard_part(value):
    if isinstance(value, DualNumber):
        return (value.std,)
    if isinstance(value, DualQuaternion):
        return value.st
    raise TypeError(type(value))


def same_standard(a, b) -> bool:
    """Equal standard parts, to ``TOLERANCE`` relative to their size."""
    for u, v in zip(_standard_part(a), _standard_part(b)):
        if abs(float(u - v)) > TOLERANCE * max(1.0, abs(float(u)), abs(float(v))):
            return False
    return True
