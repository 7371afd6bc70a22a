"""Dual numbers ``a + b eps`` (``eps^2 = 0``) over any scalar type, with the total order of paper sdqo.

Paper sdqo (Qi), Section 2.1: a dual number is ``q^ = q + q_d eps`` with ``q`` the standard
part and ``q_d`` the dual (infinitesimal) part; ``q^`` is *appreciable* when ``q != 0``.
The total order is ``p^ <= q^`` iff ``p < q``, or ``p = q`` and ``p_d <= q_d``; positive,
nonnegative, nonpositive and negative are read off that order.

The scalar type is whatever the caller stores: ``int``, :class:`fractions.Fraction`,
``flint.fmpq`` (exact tier), an ``mpf`` of a private mpmath context (mp tier) or ``float``
(float64 tier).  Arithmetic uses the scalars' own operators; ``int / int`` becomes a
``Fraction`` so exact inputs stay exact.

>>> from fractions import Fraction as F
>>> x = DualNumber(F(1), F(2)); y = DualNumber(F(3), F(-1))
>>> x * y                                   # (1 + 2e)(3 - e) = 3 + 5e
DualNumber(std=Fraction(3, 1), dual=Fraction(5, 1))
>>> (x / y) * y == x                         # division by an appreciable dual number
True
>>> DualNumber(0, 1) > 0 > DualNumber(0, -5) and DualNumber(1, -100) > DualNumber(0, 100)
True
>>> DualNumber(F(9, 4), F(3)).sqrt()         # sqrt(a + b e) = sqrt(a) + b / (2 sqrt(a)) e
DualNumber(std=Fraction(3, 2), dual=Fraction(1, 1))
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from .tiers import EXACT, FLOAT64, MpTier, rational_sqrt

__all__ = ["DualNumber", "scalar_sqrt", "as_dual"]


def _is_mpf(value: Any) -> bool:
    return hasattr(value, "_mpf_")


def _div(a: Any, b: Any) -> Any:
    """``a / b`` keeping integers exact (``int / int`` is a Fraction)."""
    if isinstance(a, int) and isinstance(b, int) and not isinstance(a, bool) and not isinstance(b, bool):
        return Fraction(a, b)
    return a / b


def scalar_sqrt(value: Any, ctx: Any = None) -> Any:
    """Square root of a nonnegative real scalar in its own tier.

    The scalar's type says which tier it belongs to; the root is that tier's
    (:meth:`numeric.tiers.Tier.sqrt`), so square roots are taken in one place:

    * ``float``: the float64 tier (:func:`math.sqrt`);
    * ``mpf``: the mp tier of ``ctx`` (an ``mpmath.MPContext``; when omitted, the value's own context);
    * ``int`` / ``Fraction`` / ``fmpq``: exact, only for squares of rationals (``ValueError``
      otherwise; :func:`numeric.tiers.rational_sqrt`), and of the same type.  With an mp ``ctx``
      given, an exact value is instead rounded into ``ctx`` and its mp square root returned.

    >>> scalar_sqrt(Fraction(16, 9)), scalar_sqrt(flint.fmpq(1, 4)), scalar_sqrt(2.25)
    (Fraction(4, 3), 1/2, 1.5)
    """
    if isinstance(value, bool):
        raise TypeError("booleans are not numbers here")
    if isinstance(value, float):
        return FLOAT64.sqrt(value)
    if _is_mpf(value):
        return MpTier.around(ctx if ctx is not None else value.context).sqrt(value)
    if ctx is not None and hasattr(ctx, "mpf"):
        tier = MpTier.around(ctx)
        return tier.sqrt(tier.scalar(value))
    if isinstance(value, flint.fmpq):
        return EXACT.sqrt(value)
    if isinstance(value, (int, Fraction)):
        root = rational_sqrt(Fraction(value))
        return root if root.denominator != 1 or isinstance(value, Fraction) else int(root)
    try:                                  # numpy floats and other float-likes
        return FLOAT64.sqrt(float(value))
    except TypeError as exc:              # pragma: no cover - defensive
        raise TypeError(f"no square root for {type(value).__name__}") from exc


def as_dual(value: Any) -> "DualNumber":
    """A dual number from a DualNumber (unchanged) or a real scalar (zero dual part)."""
    if isinstance(value, DualNumber):
        return value
    if isinstance(value, bool):
        raise TypeError("booleans are not numbers here")
    return DualNumber(value, 0 * value)


@functools.total_ordering
@dataclass(frozen=True, eq=False)
class DualNumber:
    """The dual number ``std + dual eps`` of paper sdqo, Section 2.1 (an immutable value).

    Parameters
    ----------
    std : scalar
        Standard (real) part ``q``.
    dual : scalar
        Dual (infinitesimal) part ``q_d``; defaults to 0.

    Notes
    -----
    Equality is of both parts.  The ordering operators implement the paper's total order:
    ``p^ < q^`` iff ``p < q`` or (``p = q`` and ``p_d < q_d``).  Scalars compare as dual
    numbers with zero dual part.
    """

    std: Any
    dual: Any = 0

    # --- predicates -----------------------------------------------------------------------
    def is_appreciable(self) -> bool:
        """``q != 0`` (Section 2.1); otherwise the number is infinitesimal."""
        return bool(self.std != 0)

    def is_infinitesimal(self) -> bool:
        return not self.is_appreciable()

    def is_positive(self) -> bool:
        """``q^ > 0`` in the total order: ``q > 0``, or ``q = 0`` and ``q_d > 0``."""
        return self > 0

    def is_nonnegative(self) -> bool:
        """``q^ >= 0`` in the total order."""
        return self >= 0

    def is_negative(self) -> bool:
        return self < 0

    def is_nonpositive(self) -> bool:
        return self <= 0

    # --- arithmetic -----------------------------------------------------------------------
    def __add__(self, other: Any) -> "DualNumber":
        try:
            o = as_dual(other)
        except TypeError:
            return NotImplemented
        return DualNumber(self.std + o.std, self.dual + o.dual)

    __radd__ = __add__

    def __sub__(self, other: Any) -> "DualNumber":
        try:
            o = as_dual(other)
        except TypeError:
            return NotImplemented
        return DualNumber(self.std - o.std, self.dual - o.dual)

    def __rsub__(self, other: Any) -> "DualNumber":
        try:
            o = as_dual(other)
        except TypeError:
            return NotImplemented
        return o - self

    def __neg__(self) -> "DualNumber":
        return DualNumber(-self.std, -self.dual)

    def __pos__(self) -> "DualNumber":
        return self

    def __mul__(self, other: Any) -> "DualNumber":
        """``(a + b e)(c + d e) = ac + (ad + bc) e``."""
        if not isinstance(other, DualNumber):
            if isinstance(other, bool) or not _is_scalar(other):
                return NotImplemented
            return DualNumber(self.std * other, self.dual * other)
        return DualNumber(self.std * other.std, self.std * other.dual + self.dual * other.std)

    __rmul__ = __mul__

    def __truediv__(self, other: Any) -> "DualNumber":
        """``(a + b e)/(c + d e) = a/c + (bc - ad)/c^2 e`` for an appreciable divisor (c != 0).

        Division by an infinitesimal dual number is undefined; it raises ``ZeroDivisionError``.
        """
        if not isinstance(other, DualNumber):
            if isinstance(other, bool) or not _is_scalar(other):
                return NotImplemented
            other = as_dual(other)
        a, b, c, d = self.std, self.dual, other.std, other.dual
        if c == 0:
            raise ZeroDivisionError("division by an infinitesimal dual number is undefined")
        return DualNumber(_div(a, c), _div(b * c - a * d, c * c))

    def __rtruediv__(self, other: Any) -> "DualNumber":
        try:
            o = as_dual(other)
        except TypeError:
            return NotImplemented
        return o / self

    def __pow__(self, exponent: int) -> "DualNumber":
        """Integer powers: ``(a + b e)^m = a^m + m a^(m-1) b e`` (paper sdqo, Section 3)."""
        if not isinstance(exponent, int) or isinstance(exponent, bool):
            return NotImplemented
        if exponent < 0:
            return (1 / self) ** (-exponent)          # 1/self raises for an infinitesimal
        if exponent == 0:
            return DualNumber(self.std ** 0, 0 * self.dual)
        return DualNumber(self.std ** exponent, exponent * self.std ** (exponent - 1) * self.dual)

    def conjugate(self) -> "DualNumber":
        """A dual number is its own conjugate (4)."""
        return self

    def sqrt(self, ctx: Any = None) -> "DualNumber":
        """Square root of a nonnegative dual number (used by the 2-norm (10), (11)).

        ``sqrt(a + b e) = sqrt(a) + b / (2 sqrt(a)) e`` for ``a > 0``; for ``a = 0`` only
        ``b = 0`` has a square root, namely 0.  The square root of a nonzero infinitesimal
        ``b e`` is **undefined** in the dual numbers: ``(x + y e)^2 = x^2 + 2xy e`` equals
        ``b e`` only if ``x = 0``, and then the square is 0.  This is why formula (11) of
        paper sdqo, printed as ``sqrt(sum |(x_i)_d|^2 eps)``, cannot be read literally
        (see :func:`numeric.dqfunctions.two_norm`).

        ``ctx``: an ``mpmath.MPContext`` for mp values (the standard part's root is
        ``ctx.sqrt``); floats use :func:`math.sqrt`; exact rationals must be squares of
        rationals (``ValueError`` otherwise).

        Raises
        ------
        ValueError
            For a negative dual number (total order), a nonzero infinitesimal, or an exact
            standard part that is not a rational square.
        """
        if self.std < 0 or (self.std == 0 and self.dual < 0):
            raise ValueError(f"square root of the negative dual number {self}")
        if self.std == 0:
            if self.dual == 0:
                return DualNumber(self.std, self.dual)
            raise ValueError("the square root of a nonzero infinitesimal b*eps is undefined in the dual numbers")
        root = scalar_sqrt(self.std, ctx)
        return DualNumber(root, _div(self.dual, 2 * root))

    # --- comparison: the total order of Section 2.1 ---------------------------------------------
    def __eq__(self, other: object) -> bool:
        if isinstance(other, DualNumber):
            return bool(self.std == other.std and self.dual == other.dual)
        if _is_scalar(other):
            return bool(self.std == other and self.dual == 0)
        return NotImplemented

    def __hash__(self) -> int:
        if self.dual == 0:
            return hash(self.std)
        return hash((self.std, self.dual))

    def __lt__(self, other: Any) -> bool:
        """``p^ < q^`` iff ``p < q``, or ``p = q`` and ``p_d < q_d`` (Section 2.1)."""
        if not isinstance(other, DualNumber):
            if isinstance(other, bool) or not _is_scalar(other):
                return NotImplemented
            other = as_dual(other)
        if self.std != other.std:
            return bool(self.std < other.std)
        return bool(self.dual < other.dual)

    # --- conversions ----------------------------------------------------------------------
    def to_fractions(self) -> tuple[Fraction, Fraction]:
        """Both parts as exact Fractions (a float or mpf gives its exact binary value)."""
        from .tiers import to_fraction
        return to_fraction(self.std), to_fraction(self.dual)

    def __float__(self) -> float:  # pragma: no cover - convenience
        raise TypeError("a dual number has no float value; use float(x.std) and float(x.dual)")

    def __repr__(self) -> str:
        return f"DualNumber(std={self.std!r}, dual={self.dual!r})"

    def __str__(self) -> str:
        return f"{self.std} + {self.dual}e"


def _is_scalar(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float, Fraction, flint.fmpq, flint.fmpz)):
        return True
    if _is_mpf(value):
        return True
    try:
        import numpy as np
        return isinstance(value, (np.integer, np.floating))
    except ImportError:  # pragma: no cover
        return False
