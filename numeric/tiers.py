"""Tiers of exactness: one small interface over numpy, mpmath, python-flint fmpq and arb.

An algorithm is written once against a :class:`Tier` (as mpmath writes algorithms once
against a context).  Real matrices of a tier are 2-D numpy arrays: ``float64`` arrays for
:data:`FLOAT64`, object arrays of ``ctx.mpf`` / ``fmpq`` / ``arb`` for the others.

Precision is always local.  The mp tier owns a private ``mpmath.MPContext``; the global
``mpmath.mp`` is never touched.  python-flint's arb precision is process-wide, so the ball
tier sets it only inside :meth:`Tier.context`, a ``workprec`` block that restores it.

Tolerance policy of the numerical tiers (float64, mp): a singular value counts as nonzero
when ``sigma > max(rows, cols) * eps * sigma_max`` with ``eps`` the tier's machine epsilon
(``2**-52`` for float64, ``2**(1 - prec)`` for mp), unless a caller passes ``tol``
(:meth:`Tier.rank_cutoff`).
The exact tier decides rank exactly; the ball tier takes the rank from the exact
midpoints and certifies the rest (see :meth:`BallTier.pinv`).

A tier owns its numbers (issue #14).  Everything an algorithm needs to know about the arithmetic
it runs in is asked of the tier, never read off its name:

* what the numbers are: :attr:`Tier.eps` (the spacing of the numbers at 1, machine epsilon),
  :attr:`Tier.digits` (decimal digits carried), :meth:`Tier.scalar`, :meth:`Tier.complex`;
* what the tier can do: :attr:`Tier.floating` (plain rounding arithmetic at a fixed precision,
  where SVD ranks with a cutoff, iterative solvers and eigensolvers apply: float64, mp),
  :attr:`Tier.native` (hardware float64 in numpy arrays, handed to BLAS and LAPACK),
  :attr:`Tier.encloses` (every value is a ball containing the true value), :attr:`Tier.is_exact`
  and :attr:`Tier.certified` (answers are exact or enclosures: exact, ball);
* its functions: :meth:`Tier.sqrt`, :meth:`Tier.exp`, :meth:`Tier.log`, :meth:`Tier.cos`,
  :meth:`Tier.sin`, :meth:`Tier.atan2`, and :meth:`Tier.rank_cutoff`, the tolerance policy above.

Machine epsilon is computed here and nowhere else, and so are the square roots of each tier.

Tiers are values: two tiers are equal when they compute alike (same kind, same precision), so
``mp_tier(40) == mp_tier(40)`` although each owns a private context.  Matrices of unequal tiers
never combine silently: :class:`TierMismatchError` says which two met.

>>> mp_tier(40) == mp_tier(40), mp_tier(40) == mp_tier(60), ball_tier(200) == ball_tier(200)
(True, False, True)
>>> len({FLOAT64, EXACT, mp_tier(40), mp_tier(40), ball_tier(100)})
4
>>> FLOAT64.eps == 2.0 ** -52 and 1.0 + FLOAT64.eps != 1.0 and 1.0 + FLOAT64.eps / 2 == 1.0
True
>>> mp = mp_tier(30); one = mp.scalar(1)
>>> one + mp.eps != one and one + mp.eps / 2 == one        # the same definition in mp
True
>>> FLOAT64.digits, mp.digits, EXACT.digits, ball_tier(200).digits
(17.0, 30.0, inf, 60.0)
>>> EXACT.sqrt(EXACT.scalar("9/4")), FLOAT64.sqrt(2.25), str(mp_tier(20).sqrt(2))
(3/2, 1.5, '1.4142135623730950488')

>>> import numpy as np
>>> A = EXACT.asarray([[1, 2], [2, 4]])
>>> EXACT.rank(A)
1
>>> P = EXACT.pinv(A)
>>> bool((A @ P @ A == A).all())   # first Penrose equation, exactly
True
"""
from __future__ import annotations

import contextlib
import math
from fractions import Fraction
from typing import Any, Iterator

import flint
import mpmath
import numpy as np

__all__ = [
    "Tier",
    "Float64Tier",
    "MpTier",
    "ExactTier",
    "BallTier",
    "FLOAT64",
    "EXACT",
    "mp_tier",
    "ball_tier",
    "tier_by_name",
    "to_fraction",
    "rational_sqrt",
    "common_tier",
    "TierMismatchError",
    "TIER_NAMES",
]

TIER_NAMES = ("float64", "mp", "exact", "ball")


def _is_mpf(value: Any) -> bool:
    """True for an mpmath real from any context (each context has its own mpf class)."""
    return hasattr(value, "_mpf_")


def to_fraction(value: Any) -> Fraction:
    """Exact rational value of a number from any tier (a ball gives its midpoint).

    Strings may hold decimals or ratios: ``"0.83"``, ``"-37/100"``.

    >>> to_fraction("-0.37"), to_fraction(0.5), to_fraction(flint.fmpq(2, 3))
    (Fraction(-37, 100), Fraction(1, 2), Fraction(2, 3))
    """
    if isinstance(value, Fraction):
        return value
    if isinstance(value, bool):
        raise TypeError("booleans are not numbers here")
    if isinstance(value, (int, np.integer)):
        return Fraction(int(value))
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(float(value)):
            raise ValueError(f"non-finite value {value!r}")
        return Fraction(float(value))
    if isinstance(value, str):
        text = value.strip()
        if not text:
            raise ValueError("empty number")
        return Fraction(text)
    if isinstance(value, flint.fmpq):
        return Fraction(int(value.p), int(value.q))
    if isinstance(value, flint.fmpz):
        return Fraction(int(value))
    if isinstance(value, flint.arb):
        man, exp = value.mid().man_exp()
        return Fraction(int(man)) * (Fraction(2) ** int(exp))
    if _is_mpf(value):
        sign, man, exp, _ = value._mpf_
        if not man and exp:
            raise ValueError(f"non-finite value {value!r}")
        return (-1 if sign else 1) * Fraction(int(man)) * (Fraction(2) ** int(exp))
    raise TypeError(f"cannot read {type(value).__name__} as an exact number")


def rational_sqrt(value: Fraction) -> Fraction:
    """The exact square root of a nonnegative rational that is the square of a rational.

    Rationals have no other square roots; ``ValueError`` says so rather than rounding.

    >>> rational_sqrt(Fraction(16, 9))
    Fraction(4, 3)
    >>> rational_sqrt(Fraction(2))
    Traceback (most recent call last):
    ...
    ValueError: 2 is not the square of a rational; the exact tier has no square roots
    """
    value = Fraction(value)
    if value < 0:
        raise ValueError(f"square root of a negative number {value}")
    num, den = value.numerator, value.denominator
    rn, rd = math.isqrt(num), math.isqrt(den)
    if rn * rn != num or rd * rd != den:
        raise ValueError(f"{value} is not the square of a rational; the exact tier has no square roots")
    return Fraction(rn, rd)


class TierMismatchError(ValueError):
    """Values of two different tiers met in one operation.

    Matrices never convert silently: ``mp(dps=40) + mp(dps=60)`` would otherwise compute at 40
    digits and call the answer 60-digit-safe, or the other way round.  The caller decides which
    tier the operation runs in and converts with ``.to_tier(...)``.  A ``ValueError``, so callers
    that already refuse mixed tiers as bad input keep doing so.
    """

    def __init__(self, left: "Tier", right: "Tier", what: str = "values of two tiers do not combine"):
        self.left, self.right = left, right
        super().__init__(f"{what}: {left.describe()} and {right.describe()}; convert one to the other's tier "
                         f"with .to_tier(...) first (e.g. X.to_tier(Y.tier))")


def common_tier(*tiers: "Tier", what: str = "values of two tiers do not combine") -> "Tier":
    """The one tier that all ``tiers`` are equal to; :class:`TierMismatchError` otherwise.

    >>> common_tier(mp_tier(40), mp_tier(40)) == mp_tier(40)
    True
    >>> common_tier(mp_tier(40), mp_tier(60))
    Traceback (most recent call last):
    ...
    dqverify.numeric.tiers.TierMismatchError: values of two tiers do not combine: mp(dps=40) and mp(dps=60); ...
    """
    first = tiers[0]
    for other in tiers[1:]:
        if other != first:
            raise TierMismatchError(first, other, what)
    return first


class Tier:
    """Interface of a tier.  Subclasses implement the scalar conversion and linear algebra.

    The flags say what a tier can do, so algorithms branch on capabilities, not on names:

    ``is_exact``
        values are exact rationals (fmpq): ranks, consistency and solutions are exact.
    ``certified``
        every answer is exact or a rigorous enclosure (exact, ball): ranks and consistency are
        decided exactly, never by a tolerance.
    ``floating``
        plain rounding arithmetic at a fixed precision (float64, mp): SVD ranks with a cutoff,
        Krylov solvers and eigensolvers apply, answers carry rounding errors.
    ``native``
        numpy float64 arrays (float64 only): products go to BLAS, SVDs and eigensolvers to
        LAPACK, complex values are complex128.  The precision is the hardware's, fixed.
    ``encloses``
        every value is a ball known to contain the true value (ball): compare by containment,
        report radii.

    One number with them: ``magnitude_log2``, the largest ``|log2 |x||`` of a nonzero value the
    tier holds without overflow to inf or underflow to 0 (float64 1022, the normal range), or
    ``None`` when the exponent is unbounded (exact rationals, mpmath and arb exponents).
    """

    name: str = "?"
    is_exact: bool = False
    certified: bool = False
    floating: bool = False
    native: bool = False
    encloses: bool = False
    magnitude_log2: int | None = None

    # --- identity: tiers are values ----------------------------------------------------------
    def _key(self) -> tuple:
        """What makes two tiers compute alike: the kind and the precision."""
        return (self.name,)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Tier):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    # --- what the numbers are ----------------------------------------------------------------
    @property
    def eps(self) -> Any:
        """Machine epsilon, a scalar of the tier: the gap between 1 and the next number the tier
        holds, so one rounding moves a value by at most ``eps / 2`` relative to it.  float64
        ``2**-52``, mp ``ctx.eps = 2**(1 - prec)``, ball ``2**(1 - prec)`` (the midpoints' spacing;
        the radii carry the rounding), exact 0.  The tolerances of the rounding tiers are
        multiples of it."""
        raise NotImplementedError

    @property
    def digits(self) -> float:
        """Decimal digits the tier's numbers carry (a float; ``inf`` for exact): float64 17 (the
        digits that tell any two doubles apart), mp its ``dps``, ball ``floor(prec * log10 2)``.
        Two values cannot be said to agree to more digits than this."""
        raise NotImplementedError

    def scalar(self, value: Any) -> Any:
        """``value`` (a number of any tier, an int, Fraction or decimal string) as this tier's number."""
        raise NotImplementedError

    def complex(self, real: Any, imag: Any) -> Any:
        """The complex number ``real + imag i`` of two of this tier's numbers (for the complex adjoint)."""
        raise NotImplementedError(f"the {self.describe()} tier has no complex numbers; use the real representation")

    # --- functions ---------------------------------------------------------------------------
    def sqrt(self, value: Any, *, nonnegative: bool = False) -> Any:
        """Square root in the tier's arithmetic.

        ``nonnegative=True`` says the caller knows the true value is ``>= 0`` (a sum of squares):
        an enclosure may then drop the negative part of its ball instead of giving up.  The
        exact tier returns exact roots of rational squares only (``ValueError`` otherwise).
        """
        raise NotImplementedError

    def exp(self, value: Any) -> Any:
        """``e^value`` (rounding and enclosing tiers; rationals have no exponentials)."""
        raise ValueError(f"the {self.describe()} tier has no exponential")

    def log(self, value: Any) -> Any:
        """Natural logarithm."""
        raise ValueError(f"the {self.describe()} tier has no logarithm")

    def cos(self, value: Any) -> Any:
        raise ValueError(f"the {self.describe()} tier has no cosine")

    def sin(self, value: Any) -> Any:
        raise ValueError(f"the {self.describe()} tier has no sine")

    def atan2(self, y: Any, x: Any) -> Any:
        """The angle of ``(x, y)`` in ``(-pi, pi]``."""
        raise ValueError(f"the {self.describe()} tier has no arctangent")

    def rank_cutoff(self, sigma_max: Any, shape: tuple[int, ...], tol: Any = None) -> Any:
        """Singular values above this count toward the rank (module notes: the tolerance policy).

        ``tol`` when the caller gives one, else ``max(shape) * eps * sigma_max``: a matrix that
        is rank-deficient in exact arithmetic keeps singular values of about that size after
        rounding.  The exact and ball tiers decide ranks exactly and return 0.

        >>> FLOAT64.rank_cutoff(2.0, (3, 4)) == 4 * 2.0 ** -52 * 2.0
        True
        """
        if tol is not None:
            return self.scalar(tol)
        return max(shape) * self.eps * sigma_max

    # --- arrays ----------------------------------------------------------------------------
    @property
    def dtype(self) -> Any:
        return object

    def context(self) -> contextlib.AbstractContextManager:
        """Context in which elementwise arithmetic of this tier is valid."""
        return contextlib.nullcontext()

    def asarray(self, rows: Any) -> np.ndarray:
        """Convert nested numbers (any tier, ints, Fractions, strings) to this tier's array."""
        source = np.asarray(rows, dtype=object)
        out = np.empty(source.shape, dtype=self.dtype)
        with self.context():
            for index, value in np.ndenumerate(source):
                out[index] = self.scalar(value)
        return out

    def zeros(self, shape: tuple[int, ...]) -> np.ndarray:
        out = np.empty(shape, dtype=self.dtype)
        out[...] = self.scalar(0)
        return out

    def identity(self, n: int) -> np.ndarray:
        out = self.zeros((n, n))
        one = self.scalar(1)
        for i in range(n):
            out[i, i] = one
        return out

    def describe(self) -> str:
        return self.name

    # --- comparisons --------------------------------------------------------------------
    def max_abs(self, array: np.ndarray) -> float:
        """Largest absolute entry, as a float (for reporting only)."""
        if array.size == 0:
            return 0.0
        return max(abs(float(to_fraction(v))) for v in array.flat)

    # --- real linear algebra ------------------------------------------------------------
    def rank(self, matrix: np.ndarray, tol: float | None = None) -> int:
        raise NotImplementedError

    def pinv(self, matrix: np.ndarray, tol: float | None = None) -> np.ndarray:
        raise NotImplementedError

    def min_norm_solve(self, matrix: np.ndarray, rhs: np.ndarray, tol: float | None = None) -> np.ndarray:
        """Minimal-norm least-squares solution ``matrix^+ rhs`` (rank-deficient systems too)."""
        with self.context():
            return self.matmul(self.pinv(matrix, tol), rhs)

    def matmul(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        """Real matrix product; exact and ball tiers hand large products to python-flint."""
        with self.context():
            return left @ right

    def __repr__(self) -> str:
        return f"<tier {self.describe()}>"


class Float64Tier(Tier):
    """numpy float64; fast, never trusted alone."""

    name = "float64"
    floating = True
    native = True
    magnitude_log2 = 1022          # normal doubles: 2**-1022 .. 2**1024 (exclusive)

    @property
    def dtype(self) -> Any:
        return np.float64

    @property
    def eps(self) -> float:
        return 2.0 ** -52                      # np.finfo(np.float64).eps

    @property
    def digits(self) -> float:
        return 17.0

    def complex(self, real: Any, imag: Any) -> complex:
        return complex(real, imag)

    def sqrt(self, value: Any, *, nonnegative: bool = False) -> float:
        return math.sqrt(value)

    def exp(self, value: Any) -> float:
        return math.exp(value)

    def log(self, value: Any) -> float:
        return math.log(value)

    def cos(self, value: Any) -> float:
        return math.cos(value)

    def sin(self, value: Any) -> float:
        return math.sin(value)

    def atan2(self, y: Any, x: Any) -> float:
        return math.atan2(y, x)

    def scalar(self, value: Any) -> float:
        if isinstance(value, (float, int, np.floating, np.integer)) and not isinstance(value, bool):
            return float(value)
        if _is_mpf(value):
            return float(value)
        if isinstance(value, flint.arb):
            return float(value.mid())
        return float(to_fraction(value))

    def asarray(self, rows: Any) -> np.ndarray:
        source = np.asarray(rows, dtype=object)
        out = np.empty(source.shape, dtype=np.float64)
        for index, value in np.ndenumerate(source):
            out[index] = self.scalar(value)
        return out

    def _tol(self, sigma: np.ndarray, shape: tuple[int, int], tol: float | None) -> float:
        return self.rank_cutoff(float(sigma[0]) if sigma.size else 0.0, shape, tol)

    def rank(self, matrix: np.ndarray, tol: float | None = None) -> int:
        if matrix.size == 0:
            return 0
        sigma = np.linalg.svd(matrix, compute_uv=False)
        return int((sigma > self._tol(sigma, matrix.shape, tol)).sum())

    def pinv(self, matrix: np.ndarray, tol: float | None = None) -> np.ndarray:
        if matrix.size == 0:
            return np.zeros(matrix.shape[::-1])
        u, sigma, vt = np.linalg.svd(matrix, full_matrices=False)
        cut = self._tol(sigma, matrix.shape, tol)
        inv = np.array([1.0 / s if s > cut else 0.0 for s in sigma])
        return (vt.T * inv) @ u.T

    def max_abs(self, array: np.ndarray) -> float:
        return float(np.max(np.abs(array))) if array.size else 0.0


class MpTier(Tier):
    """mpmath at a chosen number of digits, in a private context."""

    name = "mp"
    floating = True

    def __init__(self, dps: int = 50):
        if dps < 5:
            raise ValueError("mp tier needs at least 5 digits")
        self.ctx = mpmath.MPContext()
        self.ctx.dps = int(dps)

    @classmethod
    def around(cls, ctx: Any) -> "MpTier":
        """The mp tier whose arithmetic is the caller's own ``mpmath`` context (shared, not copied).

        For callers that hold a context rather than a tier (the sdqo functions take either).
        The tier follows the context: change its precision and the tier's changes with it.
        An mp tier is returned as it is.

        >>> import mpmath
        >>> ctx = mpmath.MPContext(); ctx.dps = 25
        >>> MpTier.around(ctx) == mp_tier(25) and MpTier.around(ctx).ctx is ctx
        True
        """
        if isinstance(ctx, MpTier):
            return ctx
        if not (hasattr(ctx, "mpf") and hasattr(ctx, "prec")):
            raise TypeError(f"expected an mpmath context, not {type(ctx).__name__}")
        tier = cls.__new__(cls)
        tier.ctx = ctx
        return tier

    @property
    def dps(self) -> int:
        return int(self.ctx.dps)

    def _key(self) -> tuple:
        return (self.name, int(self.ctx.prec))

    def describe(self) -> str:
        return f"mp(dps={self.dps})"

    @property
    def eps(self) -> Any:
        return self.ctx.eps

    @property
    def digits(self) -> float:
        return float(self.dps)

    def complex(self, real: Any, imag: Any) -> Any:
        return self.ctx.mpc(real, imag)

    def sqrt(self, value: Any, *, nonnegative: bool = False) -> Any:
        return self.ctx.sqrt(value)

    def exp(self, value: Any) -> Any:
        return self.ctx.exp(value)

    def log(self, value: Any) -> Any:
        return self.ctx.ln(value)

    def cos(self, value: Any) -> Any:
        return self.ctx.cos(value)

    def sin(self, value: Any) -> Any:
        return self.ctx.sin(value)

    def atan2(self, y: Any, x: Any) -> Any:
        return self.ctx.atan2(y, x)

    def scalar(self, value: Any) -> Any:
        if _is_mpf(value):
            return self.ctx.mpf(value)
        if isinstance(value, (float, np.floating)):
            return self.ctx.mpf(float(value))
        if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
            return self.ctx.mpf(int(value))
        fraction = to_fraction(value)
        return self.ctx.mpf(fraction.numerator) / fraction.denominator

    def _svd(self, matrix: np.ndarray):
        mat = self.ctx.matrix(matrix.tolist())
        u, s, v = self.ctx.svd_r(mat, full_matrices=False)
        return u, [s[i] for i in range(s.rows)], v

    def _cut(self, sigma: list, shape: tuple[int, int], tol: float | None) -> Any:
        return self.rank_cutoff(sigma[0] if sigma else self.ctx.mpf(0), shape, tol)

    def rank(self, matrix: np.ndarray, tol: float | None = None) -> int:
        if matrix.size == 0:
            return 0
        _, sigma, _ = self._svd(matrix)
        cut = self._cut(sigma, matrix.shape, tol)
        return sum(1 for s in sigma if s > cut)

    def pinv(self, matrix: np.ndarray, tol: float | None = None) -> np.ndarray:
        rows, cols = matrix.shape
        if matrix.size == 0:
            return self.zeros((cols, rows))
        u, sigma, v = self._svd(matrix)
        cut = self._cut(sigma, matrix.shape, tol)
        out = self.zeros((cols, rows))
        for t, s in enumerate(sigma):
            if s <= cut:
                continue
            inv = 1 / s
            for i in range(cols):
                vi = v[t, i] * inv
                for j in range(rows):
                    out[i, j] += vi * u[j, t]
        return out


#: A word-size prime for the modular rank shortcut of :meth:`ExactTier.rank`.
_RANK_PRIME = 2 ** 61 - 1


def _common_denominator(values) -> flint.fmpz:
    """The least common multiple of the denominators of some fmpq values."""
    d = flint.fmpz(1)
    for q in {v.q for v in values}:
        d = d * q // d.gcd(q)
    return d


def _pivots(reduced, rank: int) -> list[int]:
    """Pivot columns of a reduced row echelon form with ``rank`` nonzero rows."""
    pivots, col = [], 0
    for row in range(rank):
        while reduced[row, col] == 0:
            col += 1
        pivots.append(col)
    return pivots


def _solve_rational(gram: flint.fmpz_mat, rhs: flint.fmpq_mat) -> flint.fmpq_mat:
    """``gram^-1 rhs`` for an integer ``gram`` (flint's multimodular solver; raises
    ZeroDivisionError when ``gram`` is singular)."""
    values = [rhs[i, j] for i in range(rhs.nrows()) for j in range(rhs.ncols())]
    scale = _common_denominator(values)
    integer_rhs = flint.fmpz_mat(rhs.nrows(), rhs.ncols(), [v.p * (scale // v.q) for v in values])
    return gram.solve(integer_rhs) * flint.fmpq(1, scale)


def _flint_rows(matrix: np.ndarray) -> list[list[Any]]:
    return [[value for value in row] for row in matrix]


def _integer_solve(gram: flint.fmpz_mat, rhs: flint.fmpz_mat) -> tuple[flint.fmpz_mat, flint.fmpz]:
    """``(Y, D)`` with ``gram^-1 rhs = Y / D`` for an invertible integer ``gram`` and integer ``rhs``:
    flint's p-adic (Dixon) solve, its fractions brought over one common denominator ``D``, so the
    products that follow stay integer (no gcd per entry and per operation)."""
    solution = gram.solve(rhs)
    rows, cols = solution.nrows(), solution.ncols()
    entries = [solution[i, j] for i in range(rows) for j in range(cols)]
    D = _common_denominator(entries)
    return flint.fmpz_mat(rows, cols, [v.p * (D // v.q) for v in entries]), D


class _Reduced:
    """An exact matrix as ``M = (K E) / d``: ``K`` an integer flint matrix of its distinct nonzero
    columns (distinct up to sign), ``E`` the 0/±1 matrix that puts them back, ``d`` a common
    denominator (issue #20).

    Column ``j`` of ``M`` is ``sign[j] * K[:, index[j]] / d`` (``index[j] = -1``: a zero column), and
    ``sizes[t]`` counts the columns of class ``t``, so ``E E^T = diag(sizes)``.  ``E`` has full row
    rank, hence ``rank M = rank K``, and when ``K`` has full column rank ``M = K E`` is a full-rank
    factorization: ``M^+ = E^T diag(sizes)^-1 K^+ d``.  The Hermitian system ``M P`` of paper axyb
    (P the projector onto Hermitian pairs) has equal columns for the (u, v) and (v, u) entries and
    zero columns for the antisymmetric diagonals, so there ``K`` is 8n^2 x (8n^2 - 4n) instead of
    8n^2 x 16n^2, and of full column rank on generic input.
    """

    __slots__ = ("K", "d", "index", "sign", "sizes")

    def __init__(self, tier: "ExactTier", matrix: np.ndarray):
        rows, cols = matrix.shape
        values = map(tier.scalar, np.asarray(matrix, dtype=object).ravel().tolist())
        nonzero = [(i, v) for i, v in enumerate(values) if v]
        d = _common_denominator([v for _, v in nonzero])
        columns: dict[int, list] = {}
        for i, v in nonzero:                       # row-major: each column's entries by increasing row
            row, col = divmod(i, cols)
            columns.setdefault(col, []).append((row, v.p * (d // v.q)))
        classes: dict[tuple, int] = {}
        representatives: list[list] = []
        index, sign, sizes = [-1] * cols, [0] * cols, []
        for col in range(cols):
            entries = columns.get(col)
            if not entries:
                continue
            flip = entries[0][1] < 0               # the class key has a positive first entry
            key = tuple((row, -v if flip else v) for row, v in entries)
            t = classes.get(key)
            if t is None:
                t = classes[key] = len(representatives)
                representatives.append(key)
                sizes.append(0)
            index[col], sign[col] = t, (-1 if flip else 1)
            sizes[t] += 1
        K = flint.fmpz_mat(rows, len(representatives))
        for t, key in enumerate(representatives):
            for row, v in key:
                K[row, t] = v
        self.K, self.d, self.index, self.sign, self.sizes = K, d, index, sign, sizes


class ExactTier(Tier):
    """Rationals through python-flint ``fmpq``; ranks and pseudoinverses are exact."""

    name = "exact"
    is_exact = True
    certified = True

    @property
    def eps(self) -> flint.fmpq:
        return flint.fmpq(0)

    @property
    def digits(self) -> float:
        return math.inf

    def sqrt(self, value: Any, *, nonnegative: bool = False) -> flint.fmpq:
        """The exact root of a rational square (:func:`rational_sqrt`); ``ValueError`` otherwise."""
        root = rational_sqrt(to_fraction(value))
        return flint.fmpq(root.numerator, root.denominator)

    def rank_cutoff(self, sigma_max: Any, shape: tuple[int, ...], tol: Any = None) -> flint.fmpq:
        return flint.fmpq(0)

    def asarray(self, rows: Any) -> np.ndarray:
        source = np.asarray(rows, dtype=object)
        scalar = self.scalar
        return np.array([scalar(v) for v in source.ravel().tolist()], dtype=object).reshape(source.shape)

    def scalar(self, value: Any) -> flint.fmpq:
        if isinstance(value, flint.fmpq):
            return value
        if isinstance(value, flint.fmpz):
            return flint.fmpq(value)
        fraction = to_fraction(value)
        return flint.fmpq(fraction.numerator, fraction.denominator)

    def to_flint(self, matrix: np.ndarray) -> flint.fmpq_mat:
        rows, cols = matrix.shape
        return flint.fmpq_mat(rows, cols, [self.scalar(v) for v in matrix.flat])

    def from_flint(self, matrix: flint.fmpq_mat) -> np.ndarray:
        out = np.empty((matrix.nrows(), matrix.ncols()), dtype=object)
        for i in range(matrix.nrows()):
            for j in range(matrix.ncols()):
                out[i, j] = matrix[i, j]
        return out

    def integer_scaled(self, array: np.ndarray) -> tuple[np.ndarray, flint.fmpz]:
        """``(Z, d)`` with ``array = Z / d``: ``Z`` an array of the same shape holding integers (as
        fmpq), ``d`` the least common denominator, for fraction-free products.

        >>> Z, d = EXACT.integer_scaled(EXACT.asarray([["1/2", "-2/3"]]))
        >>> Z.tolist(), d
        ([[3, -4]], 6)
        """
        values = [self.scalar(v) for v in np.asarray(array, dtype=object).flat]
        d = _common_denominator(values)
        scaled = [flint.fmpq(v.p * (d // v.q)) for v in values]
        return np.array(scaled, dtype=object).reshape(np.shape(array)), d

    def to_integer(self, matrix: np.ndarray) -> tuple[flint.fmpz_mat, flint.fmpz]:
        """``(Z, d)`` with ``matrix = Z / d``, ``Z`` an integer flint matrix (fraction-free work)."""
        rows, cols = matrix.shape
        flat = np.asarray(matrix, dtype=object).ravel()
        nonzero = np.flatnonzero(flat != 0)               # structured systems are mostly zeros
        values = [self.scalar(v) for v in flat[nonzero]]
        d = _common_denominator(values)
        entries = [0] * flat.size
        for index, v in zip(nonzero.tolist(), values):
            entries[index] = v.p * (d // v.q)
        return flint.fmpz_mat(rows, cols, entries), d

    def rank(self, matrix: np.ndarray, tol: float | None = None) -> int:
        """Exact rank over Q.  Zero columns and columns equal up to sign to an earlier one are
        dropped first (:class:`_Reduced`: the rank is that of the distinct columns ``K``).  The rank
        of ``K`` modulo the prime ``2^61 - 1`` is a lower bound (a nonzero minor mod p is nonzero
        over Z); when it is already ``min(rows, cols)`` of ``K`` it is the rank, otherwise the
        fraction-free rank over Z decides."""
        if matrix.size == 0:
            return 0
        integer = _Reduced(self, matrix).K
        if integer.ncols() == 0:
            return 0
        modular = flint.nmod_mat(integer, _RANK_PRIME).rank()
        if modular == min(integer.nrows(), integer.ncols()):
            return int(modular)
        return int(integer.rank())

    def min_norm_solve(self, matrix: np.ndarray, rhs: np.ndarray, tol: float | None = None) -> np.ndarray:
        """Exact ``matrix^+ rhs`` by fraction-free flint linear algebra (no pseudoinverse formed).

        The matrix is first written ``M = K E / d`` (:class:`_Reduced`: common denominator ``d``,
        ``K`` its distinct nonzero columns up to sign, ``E`` a 0/±1 matrix with
        ``E E^T = W = diag(sizes)``).  The rank of ``K`` modulo a word-size prime decides, with
        certainty, between

        * ``K`` of full row rank (so is ``M``): ``M^+ b = d E^T K^T (K W K^T)^-1 b``;
        * ``K`` of full column rank: ``M = K E`` is a full-rank factorization,
          ``M^+ b = d E^T W^-1 (K^T K)^-1 K^T b``;

        each by one integer Gram solve (flint's p-adic solver), the fractions over one common
        denominator so the products around it stay integer.  Otherwise (rank-deficient, or the
        prime divides a minor): :meth:`min_norm_solve_factored`.  The minimal-norm least-squares
        solution is unique, so every route gives the same rationals; ``pinv`` stays the
        independent reference (tests compare the three).
        """
        rows, cols = matrix.shape
        if matrix.size == 0:
            return self.zeros((cols, rhs.shape[1]))
        reduced = _Reduced(self, matrix)
        K = reduced.K
        k = K.ncols()
        if k == 0:
            return self.zeros((cols, rhs.shape[1]))
        b, db = self.to_integer(rhs)                     # rhs = b / db
        modular = int(flint.nmod_mat(K, _RANK_PRIME).rank())
        KT = K.transpose()
        weights = reduced.sizes
        if modular == rows and rows <= k:
            KW = K
            if any(w != 1 for w in weights):             # K W: column t times its class size
                KW = flint.fmpz_mat(K)
                for t, w in enumerate(weights):
                    if w != 1:
                        for r in range(rows):
                            KW[r, t] = K[r, t] * w
            Y, D = _integer_solve(KW * KT, b)
            top = KT * Y                                  # M^+ b = d E^T (K^T Y) / (D db)
            divisor = [D * db] * k
        elif modular == k and k <= rows:
            top, D = _integer_solve(KT * K, KT * b)       # M^+ b = d E^T W^-1 H / (D db)
            divisor = [D * db * w for w in weights]
        else:
            return self.min_norm_solve_factored(matrix, rhs)
        d = reduced.d
        out = self.zeros((cols, rhs.shape[1]))
        for j, (t, s) in enumerate(zip(reduced.index, reduced.sign)):
            if t < 0:
                continue
            for c in range(rhs.shape[1]):
                value = top[t, c]
                if value:
                    out[j, c] = flint.fmpq(value * d if s > 0 else -value * d, divisor[t])
        return out

    def min_norm_solve_factored(self, matrix: np.ndarray, rhs: np.ndarray, tol: float | None = None) -> np.ndarray:
        """Exact ``matrix^+ rhs`` without the column reduction of :meth:`min_norm_solve` (the
        route before issue #20, kept for rank-deficient systems and as a reference in the tests).

        Full row rank: ``M^T (M M^T)^-1 b``; full column rank: ``(M^T M)^-1 M^T b``; otherwise
        the full-rank factorization ``M = F G`` from the integer rref, ``G^+ F^+ b`` with
        ``G^+ = G^T (G G^T)^-1`` and ``F^+ = (F^T F)^-1 F^T``.
        """
        rows, cols = matrix.shape
        if matrix.size == 0:
            return self.zeros((cols, rhs.shape[1]))
        M, d = self.to_integer(matrix)                    # matrix = M / d, so matrix^+ = d M^+
        b = self.to_flint(rhs)
        try:
            if rows <= cols:
                z = flint.fmpq_mat(M.transpose()) * _solve_rational(M * M.transpose(), b)
            else:
                z = _solve_rational(M.transpose() * M, flint.fmpq_mat(M.transpose()) * b)
        except ZeroDivisionError:                         # rank-deficient: factor exactly
            reduced, den, rank = M.rref()
            if rank == 0:
                return self.zeros((cols, rhs.shape[1]))
            pivots = _pivots(reduced, rank)
            F = flint.fmpz_mat([[M[i, j] for j in pivots] for i in range(rows)])
            G = flint.fmpz_mat([[reduced[i, j] for j in range(cols)] for i in range(rank)])
            # M = F (G / den), so M^+ = den G^+ F^+
            y = _solve_rational(F.transpose() * F, flint.fmpq_mat(F.transpose()) * b)
            z = flint.fmpq_mat(G.transpose()) * _solve_rational(G * G.transpose(), y) * flint.fmpq(den)
        return self.from_flint(z * flint.fmpq(d))

    def matmul(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        if left.size * right.shape[-1] < 4096 or left.ndim != 2 or right.ndim != 2:
            return left @ right
        return self.from_flint(self.to_flint(left) * self.to_flint(right))

    def pivot_columns(self, matrix: np.ndarray) -> list[int]:
        """Pivot columns of the reduced row echelon form (exact, fraction-free over Z)."""
        if matrix.size == 0:
            return []
        reduced, _, rank = self.to_integer(matrix)[0].rref()
        return _pivots(reduced, rank)

    def full_rank_factorization(self, matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``matrix = F G`` with F the pivot columns (full column rank) and G the nonzero rref rows."""
        rows, cols = matrix.shape
        reduced, rank = self.to_flint(matrix).rref()
        pivots = self.pivot_columns(matrix)
        left = matrix[:, pivots]
        right = np.empty((rank, cols), dtype=object)
        for i in range(rank):
            for j in range(cols):
                right[i, j] = reduced[i, j]
        return left, right

    def pinv(self, matrix: np.ndarray, tol: float | None = None) -> np.ndarray:
        """Exact Moore-Penrose inverse ``G^T (G G^T)^-1 (F^T F)^-1 F^T`` from ``matrix = F G``."""
        rows, cols = matrix.shape
        if matrix.size == 0 or self.rank(matrix) == 0:
            return self.zeros((cols, rows))
        left, right = self.full_rank_factorization(matrix)
        f = self.to_flint(left)
        g = self.to_flint(right)
        middle = (g * g.transpose()).inv() * (f.transpose() * f).inv()
        return self.from_flint(g.transpose() * middle * f.transpose())

    def max_abs(self, array: np.ndarray) -> float:
        return float(max((abs(to_fraction(v)) for v in array.flat), default=0))


class BallTier(Tier):
    """python-flint ``arb`` balls at a chosen binary precision: certified enclosures."""

    name = "ball"
    certified = True
    encloses = True

    def __init__(self, prec: int = 200):
        if prec < 30:
            raise ValueError("ball tier needs at least 30 bits")
        self.prec = int(prec)

    def _key(self) -> tuple:
        return (self.name, self.prec)

    def describe(self) -> str:
        return f"ball(prec={self.prec})"

    @property
    def eps(self) -> flint.arb:
        return self.scalar(Fraction(1, 2 ** (self.prec - 1)))

    @property
    def digits(self) -> float:
        return float(math.floor(self.prec * math.log10(2)))

    def complex(self, real: Any, imag: Any) -> flint.acb:
        return flint.acb(real, imag)

    def sqrt(self, value: Any, *, nonnegative: bool = False) -> flint.arb:
        """An enclosure of the square root; with ``nonnegative=True`` of the root of the ball's
        nonnegative part (a sum of squares whose ball reaches below 0 still has a finite root)."""
        with self.context():
            ball = value if isinstance(value, flint.arb) else self.scalar(value)
            return ball.nonnegative_part().sqrt() if nonnegative else ball.sqrt()

    def exp(self, value: Any) -> flint.arb:
        with self.context():
            return value.exp()

    def log(self, value: Any) -> flint.arb:
        with self.context():
            return value.log()

    def cos(self, value: Any) -> flint.arb:
        with self.context():
            return value.cos()

    def sin(self, value: Any) -> flint.arb:
        with self.context():
            return value.sin()

    def atan2(self, y: Any, x: Any) -> flint.arb:
        with self.context():
            return flint.arb.atan2(y, x)

    def rank_cutoff(self, sigma_max: Any, shape: tuple[int, ...], tol: Any = None) -> flint.arb:
        return self.scalar(0)

    @contextlib.contextmanager
    def context(self) -> Iterator[None]:
        with flint.ctx.workprec(self.prec):
            yield

    def scalar(self, value: Any) -> flint.arb:
        with self.context():
            if isinstance(value, flint.arb):
                return +value
            if isinstance(value, (float, np.floating)):
                return flint.arb(float(value))
            fraction = to_fraction(value)
            return flint.arb(flint.fmpq(fraction.numerator, fraction.denominator))

    def to_flint(self, matrix: np.ndarray) -> flint.arb_mat:
        rows, cols = matrix.shape
        with self.context():
            return flint.arb_mat(rows, cols, [self.scalar(v) for v in matrix.flat])

    def from_flint(self, matrix: flint.arb_mat) -> np.ndarray:
        out = np.empty((matrix.nrows(), matrix.ncols()), dtype=object)
        for i in range(matrix.nrows()):
            for j in range(matrix.ncols()):
                out[i, j] = matrix[i, j]
        return out

    def matmul(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        if left.size * right.shape[-1] < 4096 or left.ndim != 2 or right.ndim != 2:
            with self.context():
                return left @ right
        with self.context():
            return self.from_flint(self.to_flint(left) * self.to_flint(right))

    def is_exact_array(self, matrix: np.ndarray) -> bool:
        return all(v.rad() == 0 for v in matrix.flat)

    def rank(self, matrix: np.ndarray, tol: float | None = None) -> int:
        """Rank of the midpoint matrix, decided exactly (valid for radius-0 input)."""
        return EXACT.rank(EXACT.asarray(matrix))

    def pinv(self, matrix: np.ndarray, tol: float | None = None) -> np.ndarray:
        """Certified enclosure of the Moore-Penrose inverse.

        The pivot columns are chosen exactly on the midpoints; with ``F`` those columns,
        ``G = (F^T F)^-1 F^T M`` and ``M^+ = G^T (G G^T)^-1 (F^T F)^-1 F^T``, every inverse
        certified by arb.  The enclosure is rigorous for radius-0 input; for wider balls
        it assumes the rank is constant across the balls (true whenever it is full).
        """
        rows, cols = matrix.shape
        if matrix.size == 0:
            return self.zeros((cols, rows))
        pivots = EXACT.pivot_columns(EXACT.asarray(matrix))
        if not pivots:
            return self.zeros((cols, rows))
        with self.context():
            m = self.to_flint(matrix)
            f = self.to_flint(matrix[:, pivots])
            ft = f.transpose()
            gram_f = ft * f
            g = gram_f.solve(ft * m)
            gt = g.transpose()
            result = gt * (g * gt).solve(gram_f.solve(ft))
            return self.from_flint(result)

    def min_norm_solve(self, matrix: np.ndarray, rhs: np.ndarray, tol: float | None = None) -> np.ndarray:
        """Certified enclosure of ``matrix^+ rhs``.

        Radius-0 input (exact midpoints): the exact rational solution from flint
        (:meth:`ExactTier.min_norm_solve`), rounded outward into balls of this precision, so
        every ball contains the true value (about ``prec * log10(2)`` digits).  Wider balls go
        through the certified pseudoinverse :meth:`pinv`.
        """
        if self.is_exact_array(matrix) and self.is_exact_array(rhs):
            exact = EXACT.min_norm_solve(EXACT.asarray(matrix), EXACT.asarray(rhs))
            with self.context():
                return np.array([flint.arb(v) for v in exact.ravel().tolist()], dtype=object).reshape(exact.shape)
        return super().min_norm_solve(matrix, rhs, tol)

    def widen(self, array: np.ndarray, radius: Any) -> np.ndarray:
        """Each entry as a ball of the given extra radius (for input uncertainty)."""
        r = to_fraction(radius)
        out = np.empty(array.shape, dtype=object)
        with self.context():
            extra = flint.arb(flint.fmpq(r.numerator, r.denominator))
            for index, value in np.ndenumerate(array):
                ball = self.scalar(value)
                out[index] = ball + extra * flint.arb(0, 1)
        return out

    @staticmethod
    def contains(ball: flint.arb, value: Any) -> bool:
        """Exact containment ``|mid - value| <= rad`` in rationals (independent of the working precision)."""
        return abs(to_fraction(ball) - to_fraction(value)) <= to_fraction(ball.rad())

    def max_radius(self, array: np.ndarray) -> float:
        return max((float(v.rad()) for v in array.flat), default=0.0)


FLOAT64 = Float64Tier()
EXACT = ExactTier()


def mp_tier(dps: int = 50) -> MpTier:
    """An mp tier at ``dps`` decimal digits (a fresh private context)."""
    return MpTier(dps)


def ball_tier(prec: int = 200) -> BallTier:
    """A ball tier at ``prec`` bits."""
    return BallTier(prec)


def tier_by_name(name: str, *, dps: int = 50, prec: int = 200) -> Tier:
    """Look a tier up by its name: float64, mp, exact or ball."""
    if name == "float64":
        return FLOAT64
    if name == "exact":
        return EXACT
    if name == "mp":
        return mp_tier(dps)
    if name == "ball":
        return ball_tier(prec)
    raise ValueError(f"unknown tier {name!r}; choose one of {', '.join(TIER_NAMES)}")
