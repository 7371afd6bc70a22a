"""Single dual quaternions and the dual quaternion functions of paper sdqo, Sections 2.2, 2.3 and 3.

A quaternion is a 4-tuple ``(q0, q1, q2, q3) = q0 + q1 i + q2 j + q3 k`` in the component order
of :mod:`dqverify.conventions`; a :class:`DualQuaternion` ``q^ = q + q_d eps`` (3) holds two such
tuples.  Products are driven by :data:`dqverify.conventions.QUATERNION_TABLE`.  Scalars may be
``int``, ``Fraction``, ``fmpq`` (exact), ``mpf`` (mp) or ``float``.

Functions that need transcendental values (``sqrt``, ``exp``, ``log``, ``cos``, ...) take ``ctx``,
which names the tier whose functions they use (:class:`numeric.tiers.Tier`: ``scalar``, ``sqrt``,
``exp``, ``log``, ``cos``, ``sin``, ``atan2``, ``eps``):

* ``None``: the float64 tier, through :mod:`math`;
* an ``mpmath.MPContext`` (wrapped by :meth:`numeric.tiers.MpTier.around`) or an
  :class:`numeric.tiers.MpTier` (or any tier with ``floating`` arithmetic): the mp tier.
  The global ``mpmath.mp`` is never used.

Exact rationals stay exact wherever the formula is rational: ``+``, ``-``, ``*``, ``conj``,
``inverse`` and the magnitude (5) when ``|q|`` is rational.

Findings recorded here (paper sdqo)
-----------------------------------
* (9), ``ln q^ = (1/2)(theta x + eps p^b)`` for ``q^ = q + (eps/2) q p^b`` (7), is **not** the
  logarithm of ``q^`` for the true dual quaternion exponential (the power series) unless
  ``p^b`` is parallel to the rotation axis ``x`` (or ``theta = 0``).  With ``a = theta x / 2``
  and ``p = p_par + p_perp``, ``exp((1/2)(theta x + eps p)) = q + eps/2 (p_par q + sinc(theta/2) p_perp)``,
  while ``q^ = q + eps/2 (p_par q + q p_perp)``.  :func:`paper_log` returns (9) as printed so a
  claim can compare; :meth:`DualQuaternion.log` is the true logarithm, which for (7) equals
  ``(1/2)(theta x + eps (p_par + (theta/2)/sin(theta/2) q p_perp))`` (``0 < theta < 2 pi``).
  The standard part ``(theta/2) x`` agrees with (2), so Theorem 3.5's conclusion survives even
  though its proof uses (9).
* (11) is printed (OCR) as ``sqrt(sum |(x_i)_d|^2 eps)``; the square root of a nonzero
  infinitesimal does not exist in the dual numbers, so :func:`two_norm` reads it as
  ``sqrt(sum |(x_i)_d|^2) eps``.

>>> from fractions import Fraction as F
>>> q = DualQuaternion((1, 2, 2, 4), (1, 0, -1, 3))          # |q| = 5 (Pythagorean quadruple)
>>> m = q.magnitude()                                          # (5)
>>> m
DualNumber(std=5, dual=Fraction(11, 5))
>>> m * m == q.magnitude_squared() and (q * q.conj()).st == (25, 0, 0, 0)
True
>>> q.inverse() * q == DualQuaternion.one()                   # printed inverse, exactly
True
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Iterable, Sequence

from dqverify.conventions import QUATERNION_TABLE
from .dual import DualNumber, _div, _is_scalar, scalar_sqrt
from .tiers import FLOAT64, MpTier, Tier

__all__ = [
    "DualQuaternion",
    "qmul",
    "qconj",
    "qnorm2",
    "qinv",
    "quaternion_exp",
    "quaternion_log",
    "rotation_quaternion",
    "axis_angle",
    "paper_log",
    "two_norm",
    "dot",
]

Quaternion = tuple  # a 4-tuple of scalars


# --------------------------------------------------------------------------------------------
# the tier of a ``ctx`` argument
# --------------------------------------------------------------------------------------------
def _tier(ctx: Any) -> Tier:
    """The tier whose arithmetic and functions ``ctx`` asks for: ``None`` is float64; an mpmath
    context or an mp tier is mp (any tier with ``floating`` arithmetic is taken as it is)."""
    if ctx is None:
        return FLOAT64
    if isinstance(ctx, Tier):
        if not ctx.floating:
            raise TypeError(f"ctx must be None (float64) or an mpmath context / mp tier, not the "
                            f"{ctx.describe()} tier (the sdqo functions round)")
        return ctx
    if hasattr(ctx, "mpf") and hasattr(ctx, "sqrt"):
        return MpTier.around(ctx)
    raise TypeError(f"ctx must be None (float64) or an mpmath context / mp tier, not {type(ctx).__name__}")


def _mp_context(ctx: Any) -> Any:
    """The mpmath context (or None) to hand to :func:`numeric.dual.scalar_sqrt`: ``None`` keeps
    exact values exact there, and float64 values take float64 roots by their type."""
    if ctx is None:
        return None
    return getattr(_tier(ctx), "ctx", None)


# --------------------------------------------------------------------------------------------
# quaternions as 4-tuples
# --------------------------------------------------------------------------------------------
def _q(values: Iterable[Any]) -> Quaternion:
    out = tuple(values)
    if len(out) != 4:
        raise ValueError(f"a quaternion has 4 components, got {len(out)}")
    return out


def qmul(a: Sequence[Any], b: Sequence[Any]) -> Quaternion:
    """Hamilton product ``ab`` written from :data:`dqverify.conventions.QUATERNION_TABLE`.

    >>> qmul((0, 1, 0, 0), (0, 0, 1, 0))     # i j = k
    (0, 0, 0, 1)
    """
    out = [0 * a[0] * b[0]] * 4
    for r in range(4):
        for s in range(4):
            sign, c = QUATERNION_TABLE[r][s]
            term = a[r] * b[s]
            out[c] = out[c] + term if sign > 0 else out[c] - term
    return tuple(out)


def qconj(a: Sequence[Any]) -> Quaternion:
    """``q^* = q0 - q1 i - q2 j - q3 k`` (Section 2.2)."""
    return (a[0], -a[1], -a[2], -a[3])


def qnorm2(a: Sequence[Any]) -> Any:
    """``|q|^2 = q0^2 + q1^2 + q2^2 + q3^2``."""
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]


def qinv(a: Sequence[Any]) -> Quaternion:
    """``q^-1 = q^* / |q|^2`` (Section 2.2), exact for rationals."""
    n2 = qnorm2(a)
    if n2 == 0:
        raise ZeroDivisionError("the zero quaternion has no inverse")
    return tuple(_div(c, n2) for c in qconj(a))


def _qscale(a: Sequence[Any], s: Any) -> Quaternion:
    return tuple(c * s for c in a)


def _qadd(a: Sequence[Any], b: Sequence[Any]) -> Quaternion:
    return tuple(x + y for x, y in zip(a, b))


def _qsub(a: Sequence[Any], b: Sequence[Any]) -> Quaternion:
    return tuple(x - y for x, y in zip(a, b))


def _split(a: Sequence[Any], tier: Tier) -> tuple[Any, Any, Quaternion | None]:
    """``a = a0 + alpha u`` with ``alpha = |Im a| >= 0``; ``u`` (4-tuple) is None when ``alpha = 0``."""
    a0 = a[0]
    alpha = tier.sqrt(a[1] * a[1] + a[2] * a[2] + a[3] * a[3])
    if alpha == 0:
        return a0, alpha, None
    return a0, alpha, (0 * a0, a[1] / alpha, a[2] / alpha, a[3] / alpha)


def quaternion_exp(q: Sequence[Any], ctx: Any = None) -> Quaternion:
    """``e^q = e^{q0} (cos|v| + (v/|v|) sin|v|)`` for ``q = q0 + v``; for imaginary ``q = (theta/2) x``
    this is the unit quaternion (1) of paper sdqo."""
    tier = _tier(ctx)
    a = tuple(tier.scalar(c) for c in _q(q))
    a0, alpha, u = _split(a, tier)
    scale = tier.exp(a0)
    if u is None:
        return (scale, 0 * scale, 0 * scale, 0 * scale)
    s = scale * tier.sin(alpha)
    return (scale * tier.cos(alpha), s * u[1], s * u[2], s * u[3])


def quaternion_log(q: Sequence[Any], ctx: Any = None) -> Quaternion:
    """Principal logarithm ``ln q = ln|q| + (v/|v|) atan2(|v|, q0)``; for a unit quaternion (1)
    it is ``(theta/2) x`` as in (2), with ``theta/2`` in ``[0, pi]``.

    Raises ``ValueError`` for ``q = 0`` and for negative real ``q`` (no unique axis).
    """
    tier = _tier(ctx)
    a = tuple(tier.scalar(c) for c in _q(q))
    n2 = qnorm2(a)
    if n2 == 0:
        raise ValueError("the zero quaternion has no logarithm")
    a0, alpha, u = _split(a, tier)
    real = tier.log(n2) / 2
    if u is None:
        if a0 < 0:
            raise ValueError("a negative real quaternion has no principal logarithm (the axis is arbitrary)")
        return (real, 0 * real, 0 * real, 0 * real)
    angle = tier.atan2(alpha, a0)
    return (real, angle * u[1], angle * u[2], angle * u[3])


def rotation_quaternion(theta: Any, axis: Sequence[Any], ctx: Any = None) -> Quaternion:
    """(1): ``q = cos(theta/2) + sin(theta/2)(x1 i + x2 j + x3 k)`` for a unit axis ``(x1, x2, x3)``."""
    tier = _tier(ctx)
    x = _axis(axis, tier)
    half = tier.scalar(theta) / 2
    c, s = tier.cos(half), tier.sin(half)
    return (c, s * x[0], s * x[1], s * x[2])


def axis_angle(q: Sequence[Any], ctx: Any = None) -> tuple[Any, tuple[Any, Any, Any]]:
    """Inverse of (1) for a unit quaternion: ``(theta, (x1, x2, x3))`` with ``theta`` in ``[0, 2 pi]``
    (``theta = 2 |ln q|`` by (2)).  ``theta = 0`` returns the axis ``(1, 0, 0)`` by convention."""
    tier = _tier(ctx)
    log = quaternion_log(q, ctx)
    half = tier.sqrt(log[1] * log[1] + log[2] * log[2] + log[3] * log[3])
    if half == 0:
        one = tier.scalar(1)
        return 0 * one, (one, 0 * one, 0 * one)
    return 2 * half, (log[1] / half, log[2] / half, log[3] / half)


def _axis(axis: Sequence[Any], tier: Tier) -> tuple[Any, Any, Any]:
    values = tuple(axis)
    if len(values) == 4:
        if values[0] != 0:
            raise ValueError("an axis given as a quaternion must be imaginary")
        values = values[1:]
    if len(values) != 3:
        raise ValueError("an axis has 3 components")
    x = tuple(tier.scalar(v) for v in values)
    n2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
    if abs(n2 - 1) > 1000 * tier.eps:
        raise ValueError(f"the rotation axis must be a unit vector (|x|^2 = {n2})")
    return x


def _vector3(p: Sequence[Any], tier: Tier) -> Quaternion:
    values = tuple(p)
    if len(values) == 4:
        if values[0] != 0:
            raise ValueError("a translation given as a quaternion must be imaginary")
        values = values[1:]
    if len(values) != 3:
        raise ValueError("a translation has 3 components")
    x = tuple(tier.scalar(v) for v in values)
    return (0 * x[0], x[0], x[1], x[2])


# --------------------------------------------------------------------------------------------
# dual quaternions
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DualQuaternion:
    """``q^ = q + q_d eps`` (3) with ``st = q`` and ``du = q_d`` as 4-tuples (immutable value).

    Equality is exact equality of the 8 components.
    """

    st: tuple
    du: tuple

    def __post_init__(self) -> None:
        object.__setattr__(self, "st", _q(self.st))
        object.__setattr__(self, "du", _q(self.du))

    # --- construction -----------------------------------------------------------------------
    @classmethod
    def from_vector8(cls, values: Sequence[Any]) -> "DualQuaternion":
        """From ``[st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]`` (the conventions' order)."""
        values = list(values)
        if len(values) != 8:
            raise ValueError(f"a dual quaternion has 8 components, got {len(values)}")
        return cls(tuple(values[:4]), tuple(values[4:]))

    def to_vector8(self) -> tuple:
        """The 8 components in the conventions' order."""
        return self.st + self.du

    @classmethod
    def one(cls) -> "DualQuaternion":
        return cls((1, 0, 0, 0), (0, 0, 0, 0))

    @classmethod
    def from_dual_number(cls, x: DualNumber) -> "DualQuaternion":
        z = 0 * x.std
        return cls((x.std, z, z, z), (x.dual, z, z, z))

    @classmethod
    def from_rotation_translation(cls, theta: Any, axis: Sequence[Any], p: Sequence[Any],
                                  ctx: Any = None) -> "DualQuaternion":
        """The unit dual quaternion (7) ``q^ = q + (eps/2) q p^b`` with ``q`` the rotation (1).

        ``theta`` in radians, ``axis`` a unit 3-vector (or imaginary 4-tuple), ``p`` the
        translation ``p^b`` as a 3-vector (or imaginary 4-tuple); ``ctx`` None (float64) or mp.
        """
        tier = _tier(ctx)
        q = rotation_quaternion(theta, axis, ctx)
        pq = _vector3(p, tier)
        return cls(q, _qscale(qmul(q, pq), tier.scalar(Fraction(1, 2))))

    def to_tuple(self) -> tuple:
        return self.to_vector8()

    # --- predicates ---------------------------------------------------------------------------
    def is_appreciable(self) -> bool:
        """``q != 0`` (Section 2.3); exactly the invertible dual quaternions."""
        return any(c != 0 for c in self.st)

    def is_dual_number(self) -> bool:
        """``q^ = q^*``, i.e. all imaginary components vanish (Section 2.3)."""
        return all(c == 0 for c in self.st[1:] + self.du[1:])

    def unit_defect(self) -> tuple[Any, Any]:
        """``(|q|^2 - 1, q q_d^* + q_d q^*)``: both vanish iff ``q^`` is a unit dual quaternion
        (``|q| = 1`` and (6)).  The second entry is the real part of the (real) quaternion (6)."""
        six = _qadd(qmul(self.st, qconj(self.du)), qmul(self.du, qconj(self.st)))
        return qnorm2(self.st) - 1, six[0]

    def is_unit(self, tol: Any = None) -> bool:
        """``|q^| = 1``: ``|q| = 1`` and (6) ``q q_d^* + q_d q^* = 0``.

        Exact comparison by default (right for rationals); pass ``tol`` for float/mp values.
        """
        six = _qadd(qmul(self.st, qconj(self.du)), qmul(self.du, qconj(self.st)))
        defects = (qnorm2(self.st) - 1,) + six
        if tol is None:
            return all(d == 0 for d in defects)
        return all(abs(d) <= tol for d in defects)

    # --- algebra ------------------------------------------------------------------------------
    def __add__(self, other: "DualQuaternion") -> "DualQuaternion":
        if not isinstance(other, DualQuaternion):
            return NotImplemented
        return DualQuaternion(_qadd(self.st, other.st), _qadd(self.du, other.du))

    def __sub__(self, other: "DualQuaternion") -> "DualQuaternion":
        if not isinstance(other, DualQuaternion):
            return NotImplemented
        return DualQuaternion(_qsub(self.st, other.st), _qsub(self.du, other.du))

    def __neg__(self) -> "DualQuaternion":
        return DualQuaternion(tuple(-c for c in self.st), tuple(-c for c in self.du))

    def __mul__(self, other: Any) -> "DualQuaternion":
        """``p^ q^ = pq + (p q_d + p_d q) eps`` (Section 2.3); a dual number or real scalar is central."""
        if isinstance(other, DualQuaternion):
            return DualQuaternion(qmul(self.st, other.st),
                                  _qadd(qmul(self.st, other.du), qmul(self.du, other.st)))
        if isinstance(other, DualNumber):
            return self.dual_scale(other)
        if _is_scalar(other):
            return self.scale(other)
        return NotImplemented

    def __rmul__(self, other: Any) -> "DualQuaternion":
        if isinstance(other, DualNumber):
            return self.dual_scale(other)
        if _is_scalar(other):
            return self.scale(other)
        return NotImplemented

    def scale(self, factor: Any) -> "DualQuaternion":
        """Multiply both parts by a real scalar."""
        return DualQuaternion(_qscale(self.st, factor), _qscale(self.du, factor))

    def dual_scale(self, x: DualNumber) -> "DualQuaternion":
        """Multiply by the (central) dual number ``x = a + b eps``: ``a q + (a q_d + b q) eps``."""
        return DualQuaternion(_qscale(self.st, x.std), _qadd(_qscale(self.du, x.std), _qscale(self.st, x.dual)))

    def conj(self) -> "DualQuaternion":
        """(4): ``q^* = q^* + q_d^* eps``."""
        return DualQuaternion(qconj(self.st), qconj(self.du))

    def inverse(self) -> "DualQuaternion":
        """The printed inverse (Section 2.3): ``q^^-1 = q^-1 - q^-1 q_d q^-1 eps`` for appreciable ``q^``.

        Exact for rationals.  Raises ``ZeroDivisionError`` when ``q^`` is infinitesimal.
        """
        if not self.is_appreciable():
            raise ZeroDivisionError("an infinitesimal dual quaternion is not invertible")
        inv = qinv(self.st)
        return DualQuaternion(inv, tuple(-c for c in qmul(qmul(inv, self.du), inv)))

    def magnitude_squared(self) -> DualNumber:
        """``|q^|^2`` as the dual number ``|q|^2 + (q q_d^* + q_d q^*) eps`` (the square of (5) when
        ``q != 0``; ``(|q_d| eps)^2 = 0`` when ``q = 0``).  Rational: no square root is taken.

        ``q q_d^* + q_d q^* = 2 Re(q q_d^*)`` is real; its real component is used.
        """
        if not self.is_appreciable():
            z = 0 * self.du[0]
            return DualNumber(z, z)
        six = _qadd(qmul(self.st, qconj(self.du)), qmul(self.du, qconj(self.st)))
        return DualNumber(qnorm2(self.st), six[0])

    def magnitude(self, ctx: Any = None) -> DualNumber:
        """The magnitude (5) of paper sdqo, a dual number:

        ``|q^| = |q| + (q q_d^* + q_d q^*) / (2|q|) eps`` if ``q != 0``, and ``|q_d| eps`` otherwise.

        ``|q|`` is taken with :func:`numeric.dual.scalar_sqrt`: exact for rationals whose
        ``|q|^2`` is a rational square (``ValueError`` otherwise), ``math.sqrt`` for floats,
        ``ctx.sqrt`` for mp (pass ``ctx``).
        """
        mctx = _mp_context(ctx)
        if not self.is_appreciable():
            z = 0 * self.du[0]
            return DualNumber(z, scalar_sqrt(qnorm2(self.du), mctx))
        norm = scalar_sqrt(qnorm2(self.st), mctx)
        six = _qadd(qmul(self.st, qconj(self.du)), qmul(self.du, qconj(self.st)))
        return DualNumber(norm, _div(six[0], 2 * norm))

    # --- exponential and logarithm -------------------------------------------------------------
    def exp(self, ctx: Any = None, terms: int | None = None) -> "DualQuaternion":
        """The dual quaternion exponential ``exp(a + b eps) = sum_k (a + b eps)^k / k!``
        ``= e^a + eps sum_{k>=1} 1/k! sum_{j=0}^{k-1} a^j b a^{k-1-j}``.

        ``terms=None`` (default) evaluates the dual part in closed form from the integral
        ``int_0^1 e^{s a} b e^{(1-s) a} ds``: with ``a = a0 + alpha u`` (``u`` a unit imaginary
        quaternion) split ``b = b_par + b_perp`` with ``b_par`` in span{1, u} and ``b_perp`` the
        imaginary part orthogonal to ``u``; then the dual part is
        ``b_par e^a + e^{a0} (sin(alpha)/alpha) b_perp``.

        ``terms=N`` instead sums the power series up to ``k = N - 1`` in the given context (an
        independent evaluation, also usable with exact rationals when ``ctx`` is ``"exact"``).
        """
        if terms is not None:
            return self._exp_series(ctx, terms)
        tier = _tier(ctx)
        a = tuple(tier.scalar(c) for c in self.st)
        b = tuple(tier.scalar(c) for c in self.du)
        ea = quaternion_exp(a, ctx)
        a0, alpha, u = _split(a, tier)
        if u is None:
            return DualQuaternion(ea, _qscale(b, ea[0]))
        b_par, b_perp = _parallel_split(b, u)
        sinc = tier.sin(alpha) / alpha
        dual = _qadd(qmul(b_par, ea), _qscale(b_perp, tier.exp(a0) * sinc))
        return DualQuaternion(ea, dual)

    def _exp_series(self, ctx: Any, terms: int) -> "DualQuaternion":
        if terms < 1:
            raise ValueError("terms must be positive")
        if ctx == "exact":
            conv = (lambda v: v)
        else:
            conv = _tier(ctx).scalar
        x = DualQuaternion(tuple(conv(c) for c in self.st), tuple(conv(c) for c in self.du))
        one = conv(1)
        zero = 0 * one
        power = DualQuaternion((one, zero, zero, zero), (zero,) * 4)     # x^0
        total = power
        factorial = 1
        for k in range(1, terms):
            power = power * x
            factorial *= k
            total = total + power.scale(_div(one, factorial) if ctx == "exact" else one / factorial)
        return total

    def log(self, ctx: Any = None) -> "DualQuaternion":
        """The logarithm inverse to :meth:`exp`: ``ln q^ = a + b eps`` with ``a = ln q`` (principal
        quaternion logarithm) and ``b`` solving ``D exp_a [b] = q_d``:

        ``b = q_d,par q^-1 + q_d,perp / (e^{a0} sinc(alpha))`` (split along ``u = Im a / |Im a|``),
        which exists because ``alpha = |Im ln q|`` lies in ``[0, pi)``.

        Raises ``ValueError`` for infinitesimal ``q^`` and negative real ``q``.
        """
        tier = _tier(ctx)
        q = tuple(tier.scalar(c) for c in self.st)
        qd = tuple(tier.scalar(c) for c in self.du)
        a = quaternion_log(q, ctx)
        a0, alpha, u = _split(a, tier)
        if u is None:
            return DualQuaternion(a, _qscale(qd, 1 / q[0]))
        d_par, d_perp = _parallel_split(qd, u)
        sinc = tier.sin(alpha) / alpha
        inv = qinv(q)
        b = _qadd(qmul(d_par, inv), _qscale(d_perp, 1 / (tier.exp(a0) * sinc)))
        return DualQuaternion(a, b)

    # --- the decoupled convention of DQ Robotics (additive, issue #18) ---------------------------------
    def exp_decoupled(self, ctx: Any = None) -> "DualQuaternion":
        """DQ Robotics' ``exp`` (decoupled): ``exp_D(a + b eps) = e^a + eps b e^a``.

        For pure ``a = (theta/2) n`` and ``b = t/2`` this is the rotation ``r = e^a`` followed by the
        translation ``t`` in the fixed frame, ``r + (eps/2) t r``.  It is *not* the power series
        :meth:`exp` (paper sdqo's standard function): the two agree exactly when ``b`` is parallel to
        ``a`` (or either is 0).  Inverse of :meth:`log_decoupled`.
        """
        tier = _tier(ctx)
        a = tuple(tier.scalar(c) for c in self.st)
        b = tuple(tier.scalar(c) for c in self.du)
        ea = quaternion_exp(a, ctx)
        return DualQuaternion(ea, qmul(b, ea))

    def log_decoupled(self, ctx: Any = None) -> "DualQuaternion":
        """DQ Robotics' ``log`` (decoupled): ``log_D(q + q_d eps) = ln q + eps q_d q^-1``; for a unit
        dual quaternion ``(theta/2) n + eps t/2`` with ``t = 2 q_d q^*`` the fixed-frame translation.

        Not paper sdqo's (9) either, whose dual part is the body-frame ``p^b / 2 = q^* q_d``.
        Raises ``ValueError`` like :meth:`log`.
        """
        tier = _tier(ctx)
        q = tuple(tier.scalar(c) for c in self.st)
        qd = tuple(tier.scalar(c) for c in self.du)
        return DualQuaternion(quaternion_log(q, ctx), qmul(qd, qinv(q)))

    # --- comparison ------------------------------------------------------------------------------
    def max_abs_difference(self, other: "DualQuaternion") -> float:
        """Largest componentwise ``|self - other|`` as a float (reporting only)."""
        from .tiers import to_fraction
        return max(abs(float(to_fraction(x) - to_fraction(y)))
                   for x, y in zip(self.to_vector8(), other.to_vector8()))

    def __repr__(self) -> str:
        return f"DualQuaternion(st={self.st!r}, du={self.du!r})"


def _parallel_split(b: Sequence[Any], u: Sequence[Any]) -> tuple[Quaternion, Quaternion]:
    """``b = b_par + b_perp`` with ``b_par`` in span{1, u} and ``b_perp`` imaginary, orthogonal to u."""
    along = b[1] * u[1] + b[2] * u[2] + b[3] * u[3]
    par = (b[0], along * u[1], along * u[2], along * u[3])
    perp = (0 * b[0], b[1] - par[1], b[2] - par[2], b[3] - par[3])
    return par, perp


def paper_log(theta: Any, x: Sequence[Any], p: Sequence[Any]) -> DualQuaternion:
    """Formula (9) **as printed**: ``ln q^ = (1/2)(theta x + eps p^b)`` for ``q^`` of (7).

    ``x`` the unit axis and ``p`` the translation ``p^b`` (3-vectors or imaginary 4-tuples).
    The arithmetic is that of the inputs (Fractions stay exact).  Not assumed correct: compare
    ``paper_log(...).exp(ctx)`` with :meth:`DualQuaternion.from_rotation_translation`; they agree
    only when ``p`` is parallel to ``x`` (see the module notes).
    """
    xs = tuple(x)[-3:] if len(tuple(x)) == 4 else tuple(x)
    ps = tuple(p)[-3:] if len(tuple(p)) == 4 else tuple(p)
    if len(xs) != 3 or len(ps) != 3:
        raise ValueError("x and p are 3-vectors (or imaginary quaternions)")
    zero = 0 * theta
    st = (zero,) + tuple(_div(theta * c, 2) for c in xs)
    du = (0 * ps[0],) + tuple(_div(c, 2) for c in ps)
    return DualQuaternion(st, du)


def dot(x: Sequence[DualQuaternion], y: Sequence[DualQuaternion]) -> DualQuaternion:
    """``x^* y = sum_i x_i^* y_i`` (Section 2.3)."""
    x, y = list(x), list(y)
    if len(x) != len(y) or not x:
        raise ValueError("dot needs two nonempty vectors of the same length")
    total = x[0].conj() * y[0]
    for a, b in zip(x[1:], y[1:]):
        total = total + a.conj() * b
    return total


def two_norm(x: Sequence[DualQuaternion], ctx: Any = None) -> DualNumber:
    """The 2-norm of a dual quaternion vector, paper sdqo (10) and (11).

    * Some ``x_i`` appreciable, (10): ``||x||_2 = sqrt(sum_i |x_i|^2)`` with ``|x_i|`` the
      magnitude (5).  ``|x_i|^2`` is formed as :meth:`DualQuaternion.magnitude_squared`, the
      square of (5) (``0`` for an infinitesimal ``x_i``), so only one square root is taken; the
      sum has a positive standard part, so :meth:`DualNumber.sqrt` applies.
    * All ``x_i`` infinitesimal, ``x_i = (x_i)_d eps``, (11).  The OCR prints
      ``sqrt(sum |(x_i)_d|^2 eps)``; read literally this is the square root of a nonzero
      infinitesimal, which does not exist in the dual numbers (:meth:`DualNumber.sqrt` raises).
      We read it as ``sqrt(sum |(x_i)_d|^2) eps``, the natural extension of (5)'s ``|q_d| eps``.

    ``ctx`` as for :meth:`DualQuaternion.magnitude` (exact rationals need a rational-square sum).
    """
    x = list(x)
    if not x:
        raise ValueError("two_norm needs a nonempty vector")
    mctx = _mp_context(ctx)
    if any(v.is_appreciable() for v in x):
        total = x[0].magnitude_squared()
        for v in x[1:]:
            total = total + v.magnitude_squared()
        return total.sqrt(mctx)
    total = qnorm2(x[0].du)
    for v in x[1:]:
        total = total + qnorm2(v.du)
    return DualNumber(0 * total, scalar_sqrt(total, mctx))
