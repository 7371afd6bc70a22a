"""Quaternion and dual quaternion matrices in any tier.

A :class:`QMatrix` holds a read-only array of shape ``(4, m, n)``; a :class:`DQMatrix`
holds ``(8, m, n)`` in the component order of :mod:`dqverify.conventions`.  Both are
immutable values: every operation returns a new matrix, and the arrays are flagged
read-only so nobody can change a value in place.

The product is driven by the quaternion table of the conventions module (the symbolic
layer writes the Hamilton formulas out by hand; tests compare the two).

>>> from dqverify.numeric.tiers import EXACT
>>> X = DQMatrix.from_entries([[[1, 2, 0, 1, 0, 1, 3, 0]]], EXACT)
>>> Z = DQMatrix.from_entries([[[0, 1, 1, 0, 2, 0, 0, 1]]], EXACT)
>>> bool(((X @ Z).psi() == X.psi() @ Z.psi()).all())          # paper axyb, Theorem 2.2 (1)
True
>>> bool(((X @ Z).psi_c() == X.psi() @ Z.psi_c()).all())      # Theorem 2.2 (2)
True
"""
from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from dqverify.conventions import (
    CONJUGATION_SIGNS_Q,
    ETA_UNITS,
    PSI_PRINTED_PATTERN,
    QUATERNION_TABLE,
)

from .tiers import EXACT, Tier, TierMismatchError, common_tier, to_fraction

__all__ = ["QMatrix", "DQMatrix", "quaternion_unit"]


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, copy=True)
    array.setflags(write=False)
    return array


def _quaternion_matmul(tier: Tier, left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Product of two (4, m, n) and (4, n, p) component arrays, from QUATERNION_TABLE."""
    if left.shape[2] != right.shape[1]:
        raise ValueError(f"cannot multiply {left.shape[1]}x{left.shape[2]} by {right.shape[1]}x{right.shape[2]}")
    if tier.is_exact and left.shape[1] * left.shape[2] * right.shape[2] >= _FLINT_PRODUCT_SIZE:
        return _quaternion_matmul_flint(tier, left, right)
    out = tier.zeros((4, left.shape[1], right.shape[2]))
    with tier.context():
        for a in range(4):
            for b in range(4):
                sign, c = QUATERNION_TABLE[a][b]
                term = left[a] @ right[b]
                out[c] = out[c] + term if sign > 0 else out[c] - term
    return out


#: From m * n * p this large on, exact quaternion products run in flint (big rationals are slow
#: as numpy objects; the table still drives the product).
_FLINT_PRODUCT_SIZE = 64


def _quaternion_matmul_flint(tier: Tier, left: np.ndarray, right: np.ndarray) -> np.ndarray:
    lefts = [tier.to_flint(left[a]) for a in range(4)]
    rights = [tier.to_flint(right[b]) for b in range(4)]
    sums: list = [None] * 4
    for a in range(4):
        for b in range(4):
            sign, c = QUATERNION_TABLE[a][b]
            term = lefts[a] * rights[b]
            term = term if sign > 0 else -term
            sums[c] = term if sums[c] is None else sums[c] + term
    return np.stack([tier.from_flint(total) for total in sums])


def _real_block(tier: Tier, parts: Sequence[np.ndarray]) -> np.ndarray:
    """The 4m x 4n block matrix of paper axyb Definition 2.1 for one quaternion part."""
    m, n = parts[0].shape
    out = tier.zeros((4 * m, 4 * n))
    with tier.context():
        for r, row in enumerate(PSI_PRINTED_PATTERN):
            for s, (sign, c) in enumerate(row):
                out[r * m:(r + 1) * m, s * n:(s + 1) * n] = parts[c] if sign > 0 else -parts[c]
    return out


class _Hyper:
    """Shared machinery of QMatrix (4 components) and DQMatrix (8 components)."""

    NCOMP = 0
    __slots__ = ("_data", "_tier")

    def __init__(self, data: np.ndarray, tier: Tier):
        data = np.asarray(data, dtype=tier.dtype)
        if data.ndim != 3 or data.shape[0] != self.NCOMP:
            raise ValueError(f"{type(self).__name__} needs an array of shape ({self.NCOMP}, m, n), got {data.shape}")
        object.__setattr__(self, "_data", _frozen(data))
        object.__setattr__(self, "_tier", tier)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    # --- construction -------------------------------------------------------------------
    @classmethod
    def from_entries(cls, rows: Iterable[Iterable[Sequence[Any]]], tier: Tier = EXACT):
        """Build from a list of rows whose entries are lists of components."""
        rows = [list(row) for row in rows]
        m = len(rows)
        n = len(rows[0]) if m else 0
        if any(len(row) != n for row in rows):
            raise ValueError("rows have different lengths")
        data = np.empty((cls.NCOMP, m, n), dtype=object)
        for i, row in enumerate(rows):
            for j, entry in enumerate(row):
                entry = list(entry)
                if len(entry) != cls.NCOMP:
                    raise ValueError(f"entry ({i + 1},{j + 1}) has {len(entry)} components, expected {cls.NCOMP}")
                data[:, i, j] = entry
        return cls(tier.asarray(data) if data.size else tier.zeros(data.shape), tier)

    from_rows = from_entries       # the JSON codec's reader: ``from_rows(M.to_rows(), tier) == M``

    def to_rows(self, number: Callable[[Fraction], str] = str) -> list:
        """The JSON codec's writer: rows of entries, each a list of ``NCOMP`` strings in component order.

        Every value is first turned into its exact rational (a float64 or mp value is the binary
        number it holds; a ball, its midpoint) and then written by ``number`` (default: the exact
        fraction, as in the problem and results JSON).

        >>> M = DQMatrix.from_rows([[[1, "1/2", 0, 0, 0, 0, 0, 3]]])
        >>> M.to_rows()
        [[['1', '1/2', '0', '0', '0', '0', '0', '3']]]
        >>> DQMatrix.from_rows(M.to_rows()) == M
        True
        """
        m, n = self.shape
        return [[[number(to_fraction(self._data[c, i, j])) for c in range(self.NCOMP)] for j in range(n)]
                for i in range(m)]

    @classmethod
    def from_components(cls, components: Sequence[Any], tier: Tier = EXACT):
        arrays = [np.asarray(c, dtype=object) for c in components]
        if len(arrays) != cls.NCOMP:
            raise ValueError(f"expected {cls.NCOMP} components, got {len(arrays)}")
        return cls(tier.asarray(np.stack(arrays)), tier)

    @classmethod
    def zeros(cls, m: int, n: int, tier: Tier = EXACT):
        return cls(tier.zeros((cls.NCOMP, m, n)), tier)

    @classmethod
    def identity(cls, n: int, tier: Tier = EXACT):
        data = tier.zeros((cls.NCOMP, n, n))
        data[0] = tier.identity(n)
        return cls(data, tier)

    @classmethod
    def block(cls, rows: Sequence[Sequence["_Hyper"]]):
        """Block matrix from rows of blocks (every block in one tier; widths and heights must agree)."""
        tier = common_tier(*(b.tier for row in rows for b in row), what="the blocks are in different tiers")
        data = np.concatenate([np.concatenate([b.data for b in row], axis=2) for row in rows], axis=1)
        return cls(data, tier)

    def is_zero(self) -> bool:
        """Exactly zero (exact tier), or zero within the tier's values as stored."""
        return bool((self._data == 0).all())

    @classmethod
    def random_integer(cls, m: int, n: int, rng: np.random.Generator, tier: Tier = EXACT, bound: int = 3):
        """Entries drawn uniformly from ``-bound..bound`` with the caller's generator."""
        return cls(tier.asarray(rng.integers(-bound, bound + 1, size=(cls.NCOMP, m, n)).astype(object)), tier)

    # --- access -------------------------------------------------------------------------
    @property
    def data(self) -> np.ndarray:
        """The read-only component array."""
        return self._data

    @property
    def tier(self) -> Tier:
        return self._tier

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self._data.shape[1]), int(self._data.shape[2]))

    def component(self, index: int) -> np.ndarray:
        return self._data[index]

    def _new(self, data: np.ndarray):
        return type(self)(data, self._tier)

    def to_tier(self, tier: Tier):
        """The same matrix in another tier (exact -> float rounds; ball -> exact takes midpoints)."""
        return type(self)(tier.asarray(self._data), tier)

    # --- linear structure ---------------------------------------------------------------
    def _check_same(self, other: "_Hyper") -> None:
        if type(other) is not type(self):
            raise TypeError(f"cannot combine {type(self).__name__} with {type(other).__name__}")
        if other.shape != self.shape:
            raise ValueError(f"shapes differ: {self.shape} and {other.shape}")
        if other.tier != self.tier:
            raise TierMismatchError(self.tier, other.tier, f"cannot combine two {type(self).__name__}s of different tiers")

    def __add__(self, other: "_Hyper"):
        self._check_same(other)
        with self._tier.context():
            return self._new(self._data + other._data)

    def __sub__(self, other: "_Hyper"):
        self._check_same(other)
        with self._tier.context():
            return self._new(self._data - other._data)

    def __neg__(self):
        with self._tier.context():
            return self._new(-self._data)

    def scale(self, factor: Any):
        """Multiply by a real scalar."""
        with self._tier.context():
            return self._new(self._data * self._tier.scalar(factor))

    def _signed(self, signs: Sequence[int]):
        data = self._tier.zeros(self._data.shape)
        with self._tier.context():
            for c, sign in enumerate(signs):
                data[c] = self._data[c] if sign > 0 else -self._data[c]
        return self._new(data)

    def transpose(self):
        return self._new(np.transpose(self._data, (0, 2, 1)))

    @property
    def T(self):
        return self.transpose()

    def conjugate_transpose(self):
        return self.conjugate().transpose()

    @property
    def H(self):
        """Conjugate transpose ``A^H``."""
        return self.conjugate_transpose()

    def _kron(self, k: int, identity_first: bool):
        m, n = self.shape
        data = self._tier.zeros((self.NCOMP, m * k, n * k))
        for c in range(self.NCOMP):
            for t in range(k):
                if identity_first:        # I_k (x) A: block diagonal
                    data[c, t * m:(t + 1) * m, t * n:(t + 1) * n] = self._data[c]
                else:                     # A (x) I_k: entry a_ij spread on a diagonal
                    data[c, t::k, t::k] = self._data[c]
        return self._new(data)

    def kron_identity_right(self, k: int):
        """``A (x) I_k``."""
        return self._kron(k, identity_first=False)

    def kron_identity_left(self, k: int):
        """``I_k (x) A``."""
        return self._kron(k, identity_first=True)

    def stp_left(self, other: "_Hyper"):
        """Left semi-tensor product, paper axyb Definition 2.4: ``(A (x) I_{t/n})(B (x) I_{t/p})``."""
        n, p = self.shape[1], other.shape[0]
        t = math.lcm(n, p)
        return self.kron_identity_right(t // n) @ other.kron_identity_right(t // p)

    def stp_right(self, other: "_Hyper"):
        """Right semi-tensor product, Definition 2.4: ``(I_{t/n} (x) A)(I_{t/p} (x) B)``."""
        n, p = self.shape[1], other.shape[0]
        t = math.lcm(n, p)
        return self.kron_identity_left(t // n) @ other.kron_identity_left(t // p)

    def vec_rows(self):
        """``V_r``, paper axyb Definition 2.6: the rows stacked into one column (no conjugation)."""
        m, n = self.shape
        return self._new(self._data.reshape(self.NCOMP, m * n, 1))

    def vec_cols(self):
        """``V_c``, Definition 2.6: the columns stacked into one column."""
        m, n = self.shape
        return self._new(np.transpose(self._data, (0, 2, 1)).reshape(self.NCOMP, m * n, 1))

    # --- comparison ---------------------------------------------------------------------
    def max_abs_difference(self, other: "_Hyper") -> float:
        """Largest componentwise difference after moving ``other`` to this tier (a float)."""
        if other.shape != self.shape:
            raise ValueError(f"shapes differ: {self.shape} and {other.shape}")
        diff = (self - other.to_tier(self._tier)).data
        return self._tier.max_abs(diff)

    def exactly_equals(self, other: "_Hyper") -> bool:
        """Exact equality of the rational values (both converted to the exact tier)."""
        if other.shape != self.shape or type(other) is not type(self):
            return False
        a = self.to_tier(EXACT).data
        b = other.to_tier(EXACT).data
        return bool((a == b).all())

    def norm_squared(self) -> Any:
        """Sum of squares of all real components (``||X||_{F^R}^2`` for a DQMatrix)."""
        with self._tier.context():
            total = self._tier.scalar(0)
            for value in self._data.flat:
                total = total + value * value
            return total

    def to_fraction_lists(self) -> list:
        """Nested lists of :class:`fractions.Fraction` in (component, row, col) order."""
        return [[[to_fraction(v) for v in row] for row in comp] for comp in self._data]

    def __eq__(self, other: object) -> bool:
        """Equal values in one tier.  Matrices of two tiers are not compared silently (is a
        float64 matrix equal to the exact one it was rounded from?): that raises
        :class:`numeric.tiers.TierMismatchError`; :meth:`exactly_equals` compares across tiers."""
        if not isinstance(other, type(self)):
            return False
        if other.tier != self.tier:
            raise TierMismatchError(self.tier, other.tier, f"cannot compare two {type(self).__name__}s of different "
                                    f"tiers (exactly_equals compares their rational values)")
        return self.shape == other.shape and bool((self._data == other._data).all())

    def __hash__(self) -> int:
        return hash((type(self).__name__, self.shape, tuple(str(v) for v in self._data.flat)))

    def __repr__(self) -> str:
        m, n = self.shape
        return f"<{type(self).__name__} {m}x{n} {self._tier.describe()}>"


def quaternion_unit(name: str) -> tuple[int, int, int, int]:
    """The unit ``i``, ``j`` or ``k`` as a 4-tuple."""
    if name not in ETA_UNITS:
        raise ValueError(f"eta must be one of i, j, k; got {name!r}")
    unit = [0, 0, 0, 0]
    unit[ETA_UNITS[name]] = 1
    return tuple(unit)


class QMatrix(_Hyper):
    """An ``m x n`` quaternion matrix ``A0 + A1 i + A2 j + A3 k``; data has shape (4, m, n)."""

    NCOMP = 4
    __slots__ = ()

    def __matmul__(self, other: "QMatrix") -> "QMatrix":
        if not isinstance(other, QMatrix):
            return NotImplemented
        if other.tier != self.tier:
            raise TierMismatchError(self.tier, other.tier, "cannot multiply quaternion matrices of different tiers")
        return QMatrix(_quaternion_matmul(self._tier, self._data, other._data), self._tier)

    def conjugate(self) -> "QMatrix":
        return self._signed(CONJUGATION_SIGNS_Q)

    def lmul_scalar(self, q: Sequence[Any]) -> "QMatrix":
        """``q A`` for a scalar quaternion q (4 components)."""
        m, _ = self.shape
        scalar = QMatrix(self._tier.asarray(np.array(q, dtype=object).reshape(4, 1, 1)), self._tier)
        return scalar.kron_identity_right(m) @ self

    def rmul_scalar(self, q: Sequence[Any]) -> "QMatrix":
        """``A q`` for a scalar quaternion q."""
        _, n = self.shape
        scalar = QMatrix(self._tier.asarray(np.array(q, dtype=object).reshape(4, 1, 1)), self._tier)
        return self @ scalar.kron_identity_right(n)

    def eta_conjugate(self, eta: str) -> "QMatrix":
        """``A^{eta*} = -eta A^H eta`` for eta in {i, j, k} (paper dqsys, Definition 2.2)."""
        unit = quaternion_unit(eta)
        return -(self.H.lmul_scalar(unit).rmul_scalar(unit))

    def real_representation(self) -> np.ndarray:
        """The 4m x 4n real matrix of the printed block pattern (the quaternion block of psi)."""
        return _real_block(self._tier, [self._data[c] for c in range(4)])

    def real_column(self) -> np.ndarray:
        """The 4m x n stack of the components (first block column of the real representation)."""
        m, n = self.shape
        return self._data.reshape(4 * m, n)

    @classmethod
    def from_real_column(cls, column: np.ndarray, tier: Tier) -> "QMatrix":
        rows, n = column.shape
        if rows % 4:
            raise ValueError("a real column block needs 4m rows")
        return cls(np.asarray(column).reshape(4, rows // 4, n), tier)

    def complex_adjoint(self) -> np.ndarray:
        """``chi(A) = [[A1, A2], [-conj(A2), conj(A1)]]`` with ``A = A1 + A2 j``, ``A1 = a0 + a1 i``,
        ``A2 = a2 + a3 i`` (2m x 2n complex).  Float64 gives complex128; mp gives mpc objects;
        ball gives acb objects.  The exact tier has no complex rationals: use psi there.
        """
        tier = self._tier
        a0, a1, a2, a3 = (self._data[c] for c in range(4))
        if tier.native:                                   # complex128 arrays, for LAPACK
            z1 = a0 + 1j * a1
            z2 = a2 + 1j * a3
            return np.block([[z1, z2], [-np.conj(z2), np.conj(z1)]])
        tier.complex(0, 0)              # a tier without complex numbers (exact) refuses, even for 0 x 0
        make = np.vectorize(tier.complex, otypes=[object])
        with tier.context():
            z1, z1c = make(a0, a1), make(a0, -a1)
            z2, z2c = make(a2, a3), make(a2, -a3)
            return np.block([[z1, z2], [-z2c, z1c]])

    @classmethod
    def from_complex_adjoint(cls, chi: np.ndarray, tier: Tier) -> "QMatrix":
        """Read ``A`` back from its complex adjoint ``[[A1, A2], [-conj(A2), conj(A1)]]``.

        Every block is held twice; both copies are averaged: ``A1 = (top-left + conj(bottom-right)) / 2``,
        ``A2 = (top-right - conj(bottom-left)) / 2``.  For a matrix that *is* an adjoint the two copies
        are equal and the average is exact (halving a float is exact).  For a matrix that is one only
        up to rounding, such as ``chi(A)^+`` from an SVD, this is the orthogonal projection onto the
        adjoints (the nearest one in the Frobenius norm, a ``*``-homomorphism image): reading the top
        block row alone keeps the rounding asymmetry, and the Penrose condition ``(AX)^H = AX``
        degraded like ``cond^2 eps`` (issue #15).
        """
        rows, cols = chi.shape
        m, n = rows // 2, cols // 2
        if tier.native:
            z1 = (chi[:m, :n] + np.conj(chi[m:, n:])) * 0.5
            z2 = (chi[:m, n:] - np.conj(chi[m:, :n])) * 0.5
            return cls(np.stack([z1.real, z1.imag, z2.real, z2.imag]), tier)
        conj = np.vectorize(lambda z: z.conjugate(), otypes=[object])
        half = tier.scalar(Fraction(1, 2))
        with tier.context():
            z1 = (chi[:m, :n] + conj(chi[m:, n:])) * half
            z2 = (chi[:m, n:] - conj(chi[m:, :n])) * half
        real = np.vectorize(lambda z: z.real, otypes=[object])
        imag = np.vectorize(lambda z: z.imag, otypes=[object])
        return cls(np.stack([real(z1), imag(z1), real(z2), imag(z2)]), tier)


class DQMatrix(_Hyper):
    """An ``m x n`` dual quaternion matrix ``X_st + X_I eps``; data has shape (8, m, n)."""

    NCOMP = 8
    __slots__ = ()

    @classmethod
    def from_parts(cls, standard: QMatrix, dual: QMatrix) -> "DQMatrix":
        if standard.shape != dual.shape:
            raise ValueError(f"standard part is {standard.shape}, dual part {dual.shape}")
        if standard.tier != dual.tier:
            raise TierMismatchError(standard.tier, dual.tier, "the standard and dual parts are in different tiers")
        return cls(np.concatenate([standard.data, dual.data]), standard.tier)

    @property
    def standard(self) -> QMatrix:
        return QMatrix(self._data[:4], self._tier)

    @property
    def dual(self) -> QMatrix:
        return QMatrix(self._data[4:], self._tier)

    def __matmul__(self, other: "DQMatrix") -> "DQMatrix":
        """``XY = X_st Y_st + (X_st Y_I + X_I Y_st) eps``."""
        if not isinstance(other, DQMatrix):
            return NotImplemented
        xs, xi, ys, yi = self.standard, self.dual, other.standard, other.dual
        return DQMatrix.from_parts(xs @ ys, xs @ yi + xi @ ys)

    def dual_scale(self, real: Any, dual: Any) -> "DQMatrix":
        """Multiply by the dual number ``real + dual eps`` (central)."""
        st, du = self.standard, self.dual
        return DQMatrix.from_parts(st.scale(real), du.scale(real) + st.scale(dual))

    def conjugate(self) -> "DQMatrix":
        return DQMatrix.from_parts(self.standard.conjugate(), self.dual.conjugate())

    def eta_conjugate(self, eta: str) -> "DQMatrix":
        """``A^{eta*} = -eta A^H eta`` applied to both parts (eps is central)."""
        return DQMatrix.from_parts(self.standard.eta_conjugate(eta), self.dual.eta_conjugate(eta))

    def psi(self) -> np.ndarray:
        """Real representation, paper axyb Definition 2.1: ``[[R(st), 0], [R(I), R(st)]]`` (8m x 8n)."""
        m, n = self.shape
        st = self.standard.real_representation()
        du = self.dual.real_representation()
        out = self._tier.zeros((8 * m, 8 * n))
        out[:4 * m, :4 * n] = st
        out[4 * m:, :4 * n] = du
        out[4 * m:, 4 * n:] = st
        return out

    def psi_c(self) -> np.ndarray:
        """``psi^c``, the first column block of psi (Definition 2.1): the 8 components stacked, 8m x n."""
        m, n = self.shape
        return self._data.reshape(8 * m, n)

    @classmethod
    def from_psi_c(cls, column: np.ndarray, tier: Tier) -> "DQMatrix":
        """Inverse of :meth:`psi_c`."""
        rows, n = column.shape
        if rows % 8:
            raise ValueError(f"psi^c has 8m rows; got {rows}")
        return cls(np.asarray(column).reshape(8, rows // 8, n), tier)

    def norm_FR(self) -> Any:
        """``||X||_{F^R} = sqrt(||X_st||_F^2 + ||X_I||_F^2)`` (paper axyb, Section 2.1)."""
        if self._tier.is_exact:          # a norm is seldom rational: say so before summing
            raise ValueError("the exact tier has no square roots; compare norm_squared() instead")
        return self._tier.sqrt(self.norm_squared(), nonnegative=True)      # a sum of squares is >= 0
