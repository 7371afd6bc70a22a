"""Exact quaternion matrices built from four real SymPy component matrices.

A quaternion matrix is ``Q = Q0 + Q1 i + Q2 j + Q3 k`` with real ``m x n`` components
``Q0..Q3`` (paper axyb, Section 2).  The product is written out with the Hamilton formulas
and is deliberately *not* driven by :data:`dqverify.conventions.QUATERNION_TABLE`: the numeric
layer uses the table, and the two implementations are cross-checked in the tests.

``sympy.Quaternion`` is never placed inside a ``Matrix`` (its rank is wrong, see DESIGN.md).

>>> P = QuaternionMatrix.generic("p", 2, 2)
>>> Q = QuaternionMatrix.generic("q", 2, 2)
>>> ((P @ Q).H).equals(Q.H @ P.H)
True
>>> from dqverify.symbolic.structures import is_zero_matrix
>>> is_zero_matrix(P.real_representation() * Q.real_representation()
...                - (P @ Q).real_representation())
True
"""
from __future__ import annotations

from math import gcd
from typing import Any, Iterable, Mapping, Sequence

import sympy
from sympy import ImmutableMatrix

from dqverify.conventions import CONJUGATION_SIGNS_Q, ETA_UNITS, PSI_PRINTED_PATTERN

__all__ = ["QuaternionMatrix", "hamilton_product", "unit_quaternion"]


def hamilton_product(p: Sequence[Any], q: Sequence[Any]) -> tuple[Any, Any, Any, Any]:
    """Hamilton product of two 4-tuples of components, written out explicitly.

    The entries may be SymPy scalars or conformable SymPy matrices; only ``+``, ``-`` and
    ``*`` are used, always in the order ``p[a] * q[b]`` (so non-commuting matrix components
    are handled correctly).

    Parameters
    ----------
    p, q : sequence of length 4
        Components ``(p0, p1, p2, p3)`` of ``p0 + p1 i + p2 j + p3 k``.

    Returns
    -------
    tuple
        The components of ``p q``.

    Examples
    --------
    >>> hamilton_product((0, 1, 0, 0), (0, 0, 1, 0))   # i j = k
    (0, 0, 0, 1)
    >>> hamilton_product((0, 0, 1, 0), (0, 1, 0, 0))   # j i = -k
    (0, 0, 0, -1)
    """
    p0, p1, p2, p3 = p
    q0, q1, q2, q3 = q
    r0 = p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3
    r1 = p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2
    r2 = p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1
    r3 = p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0
    return (r0, r1, r2, r3)


def unit_quaternion(eta: str) -> tuple[int, int, int, int]:
    """Return the 4-tuple of the unit ``"1"``, ``"i"``, ``"j"`` or ``"k"``.

    >>> unit_quaternion("j")
    (0, 0, 1, 0)
    """
    index = {"1": 0, **ETA_UNITS}.get(eta)
    if index is None:
        raise ValueError(f"unknown quaternion unit {eta!r}; expected '1', 'i', 'j' or 'k'")
    return tuple(1 if c == index else 0 for c in range(4))  # type: ignore[return-value]


def _as_real_scalar(r: Any) -> sympy.Expr:
    if isinstance(r, (sympy.MatrixBase, QuaternionMatrix)) or hasattr(r, "components"):
        raise TypeError("expected a real scalar")
    try:
        value = sympy.sympify(r, strict=True)
    except (sympy.SympifyError, TypeError) as exc:
        raise TypeError(f"expected a real scalar, got {type(r).__name__}") from exc
    if not isinstance(value, sympy.Expr) or value.is_real is False:
        raise TypeError(f"expected a real scalar, got {r!r}")
    return value


def _kron(left: sympy.MatrixBase, right: sympy.MatrixBase) -> ImmutableMatrix:
    """Kronecker product of two real matrices, written out (independent of SymPy's)."""
    m, n = left.shape
    p, q = right.shape
    return ImmutableMatrix(
        m * p, n * q, lambda r, s: left[r // p, s // q] * right[r % p, s % q]
    )


def _lcm(a: int, b: int) -> int:
    return a * b // gcd(a, b)


class QuaternionMatrix:
    """Immutable ``m x n`` quaternion matrix ``Q0 + Q1 i + Q2 j + Q3 k``.

    Parameters
    ----------
    components : sequence of 4 matrices
        Real component matrices ``(Q0, Q1, Q2, Q3)`` of equal shape; converted to
        ``sympy.ImmutableMatrix``.

    Notes
    -----
    Equality (``==``) and hashing are structural.  Use :meth:`equals` for mathematical
    equality (every component of the difference expands to zero).

    Examples
    --------
    >>> i = QuaternionMatrix.scalar(0, 1, 0, 0)
    >>> j = QuaternionMatrix.scalar(0, 0, 1, 0)
    >>> (i @ j).components[3]
    Matrix([[1]])
    >>> QuaternionMatrix.generic("a", 2, 3).shape
    (2, 3)
    """

    __slots__ = ("_components",)

    def __init__(self, components: Iterable[Any]):
        comps = tuple(ImmutableMatrix(c) for c in components)
        if len(comps) != 4:
            raise ValueError(f"a quaternion matrix needs 4 components, got {len(comps)}")
        shape = comps[0].shape
        if any(c.shape != shape for c in comps):
            raise ValueError(f"component shapes differ: {[c.shape for c in comps]}")
        object.__setattr__(self, "_components", comps)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("QuaternionMatrix is immutable")

    def __delattr__(self, name: str) -> None:
        raise AttributeError("QuaternionMatrix is immutable")

    def __reduce__(self):
        return (type(self), (self._components,))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_components(cls, components: Iterable[Any]) -> "QuaternionMatrix":
        """Build from 4 real component matrices (same as the constructor)."""
        return cls(components)

    @classmethod
    def zeros(cls, m: int, n: int) -> "QuaternionMatrix":
        """The ``m x n`` zero matrix."""
        z = sympy.zeros(m, n)
        return cls((z, z, z, z))

    @classmethod
    def identity(cls, n: int) -> "QuaternionMatrix":
        """The ``n x n`` identity (real part ``I_n``)."""
        z = sympy.zeros(n, n)
        return cls((sympy.eye(n), z, z, z))

    @classmethod
    def scalar(cls, q0: Any, q1: Any = 0, q2: Any = 0, q3: Any = 0) -> "QuaternionMatrix":
        """The ``1 x 1`` matrix ``[q0 + q1 i + q2 j + q3 k]``."""
        return cls(tuple(ImmutableMatrix([[sympy.sympify(x)]]) for x in (q0, q1, q2, q3)))

    @classmethod
    def generic(cls, name: str, m: int, n: int) -> "QuaternionMatrix":
        """Generic matrix with real symbols ``f"{name}_{c}_{i}_{j}"`` (c = 0..3, 0-based i, j).

        >>> QuaternionMatrix.generic("x", 1, 1).components[2]
        Matrix([[x_2_0_0]])
        """
        return cls(
            tuple(
                ImmutableMatrix(m, n, lambda i, j, c=c: sympy.Symbol(f"{name}_{c}_{i}_{j}", real=True))
                for c in range(4)
            )
        )

    # ------------------------------------------------------------------ basic data
    @property
    def components(self) -> tuple[ImmutableMatrix, ImmutableMatrix, ImmutableMatrix, ImmutableMatrix]:
        """The 4 real components ``(Q0, Q1, Q2, Q3)``."""
        return self._components

    @property
    def shape(self) -> tuple[int, int]:
        return self._components[0].shape

    @property
    def rows(self) -> int:
        return self.shape[0]

    @property
    def cols(self) -> int:
        return self.shape[1]

    def __repr__(self) -> str:
        return f"QuaternionMatrix({list(self._components)!r})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, QuaternionMatrix):
            return NotImplemented
        return self._components == other._components

    def __hash__(self) -> int:
        return hash((QuaternionMatrix, self._components))

    def entry(self, i: int, j: int) -> tuple[sympy.Expr, sympy.Expr, sympy.Expr, sympy.Expr]:
        """The 4 components of entry ``(i, j)`` (0-based)."""
        return tuple(c[i, j] for c in self._components)  # type: ignore[return-value]

    def row(self, i: int) -> "QuaternionMatrix":
        """Row ``i`` (0-based) as a ``1 x n`` quaternion matrix."""
        return QuaternionMatrix(c[i, :] for c in self._components)

    def col(self, j: int) -> "QuaternionMatrix":
        """Column ``j`` (0-based) as an ``m x 1`` quaternion matrix."""
        return QuaternionMatrix(c[:, j] for c in self._components)

    @staticmethod
    def hstack(*mats: "QuaternionMatrix") -> "QuaternionMatrix":
        """Horizontal concatenation."""
        return QuaternionMatrix(
            ImmutableMatrix(sympy.Matrix.hstack(*(m.components[c] for m in mats))) for c in range(4)
        )

    @staticmethod
    def vstack(*mats: "QuaternionMatrix") -> "QuaternionMatrix":
        """Vertical concatenation."""
        return QuaternionMatrix(
            ImmutableMatrix(sympy.Matrix.vstack(*(m.components[c] for m in mats))) for c in range(4)
        )

    # ------------------------------------------------------------------ arithmetic
    def _check_same_shape(self, other: "QuaternionMatrix") -> None:
        if self.shape != other.shape:
            raise ValueError(f"shape mismatch: {self.shape} vs {other.shape}")

    def __add__(self, other: object) -> "QuaternionMatrix":
        if not isinstance(other, QuaternionMatrix):
            return NotImplemented
        self._check_same_shape(other)
        return QuaternionMatrix(a + b for a, b in zip(self._components, other._components))

    def __sub__(self, other: object) -> "QuaternionMatrix":
        if not isinstance(other, QuaternionMatrix):
            return NotImplemented
        self._check_same_shape(other)
        return QuaternionMatrix(a - b for a, b in zip(self._components, other._components))

    def __neg__(self) -> "QuaternionMatrix":
        return QuaternionMatrix(-a for a in self._components)

    def scale(self, r: Any) -> "QuaternionMatrix":
        """Multiply by a real scalar ``r`` (real scalars are central)."""
        s = _as_real_scalar(r)
        return QuaternionMatrix(s * a for a in self._components)

    def __mul__(self, r: Any) -> "QuaternionMatrix":
        try:
            return self.scale(r)
        except TypeError:
            return NotImplemented

    __rmul__ = __mul__

    def __matmul__(self, other: object) -> "QuaternionMatrix":
        """Quaternion matrix product, by the Hamilton formulas on the components."""
        if not isinstance(other, QuaternionMatrix):
            return NotImplemented
        if self.cols != other.rows:
            raise ValueError(f"cannot multiply {self.shape} by {other.shape}")
        return QuaternionMatrix(hamilton_product(self._components, other._components))

    def lmul_scalar(self, q: Sequence[Any]) -> "QuaternionMatrix":
        """Left multiplication ``q A`` by a scalar quaternion ``q = (q0, q1, q2, q3)``."""
        qs = tuple(sympy.sympify(x) for x in q)
        if len(qs) != 4:
            raise ValueError("q must have 4 components")
        return QuaternionMatrix(hamilton_product(qs, self._components))

    def rmul_scalar(self, q: Sequence[Any]) -> "QuaternionMatrix":
        """Right multiplication ``A q`` by a scalar quaternion ``q = (q0, q1, q2, q3)``."""
        qs = tuple(sympy.sympify(x) for x in q)
        if len(qs) != 4:
            raise ValueError("q must have 4 components")
        return QuaternionMatrix(hamilton_product(self._components, qs))

    # ------------------------------------------------------------------ involutions
    def conjugate(self) -> "QuaternionMatrix":
        """Componentwise conjugate ``Q0 - Q1 i - Q2 j - Q3 k`` (paper axyb, Section 2)."""
        return QuaternionMatrix(s * a for s, a in zip(CONJUGATION_SIGNS_Q, self._components))

    def transpose(self) -> "QuaternionMatrix":
        """Plain transpose (no conjugation)."""
        return QuaternionMatrix(a.T for a in self._components)

    @property
    def T(self) -> "QuaternionMatrix":
        return self.transpose()

    def conjugate_transpose(self) -> "QuaternionMatrix":
        """Conjugate transpose ``Q^H``."""
        return self.conjugate().transpose()

    @property
    def H(self) -> "QuaternionMatrix":
        """Conjugate transpose ``Q^H``."""
        return self.conjugate_transpose()

    def eta_conjugate(self, eta: str) -> "QuaternionMatrix":
        """The eta-conjugate transpose ``A^{eta*} = -eta A^H eta`` for ``eta`` in i, j, k.

        >>> A = QuaternionMatrix.generic("a", 2, 3)
        >>> A.eta_conjugate("j").eta_conjugate("j").equals(A)
        True
        """
        if eta not in ETA_UNITS:
            raise ValueError(f"eta must be one of {sorted(ETA_UNITS)}, got {eta!r}")
        u = unit_quaternion(eta)
        return -(self.H.lmul_scalar(u).rmul_scalar(u))

    # ------------------------------------------------------------------ Kronecker, STP
    def kron_identity_right(self, k: int) -> "QuaternionMatrix":
        """``A ⊗ I_k`` (Kronecker product with a real identity, componentwise)."""
        e = sympy.eye(k)
        return QuaternionMatrix(_kron(a, e) for a in self._components)

    def kron_identity_left(self, k: int) -> "QuaternionMatrix":
        """``I_k ⊗ A`` (Kronecker product with a real identity, componentwise)."""
        e = sympy.eye(k)
        return QuaternionMatrix(_kron(e, a) for a in self._components)

    def stp_left(self, other: "QuaternionMatrix") -> "QuaternionMatrix":
        """Left semi-tensor product ``A ⋉ B = (A ⊗ I_{t/n})(B ⊗ I_{t/p})``, ``t = lcm(n, p)``.

        Paper axyb, Definition 2.4 (stated there for dual quaternion matrices).
        """
        t = _lcm(self.cols, other.rows)
        return self.kron_identity_right(t // self.cols) @ other.kron_identity_right(t // other.rows)

    def stp_right(self, other: "QuaternionMatrix") -> "QuaternionMatrix":
        """Right semi-tensor product ``A ⋊ B = (I_{t/n} ⊗ A)(I_{t/p} ⊗ B)`` (axyb, Def. 2.4)."""
        t = _lcm(self.cols, other.rows)
        return self.kron_identity_left(t // self.cols) @ other.kron_identity_left(t // other.rows)

    # ------------------------------------------------------------------ vector operators
    def V_r(self) -> "QuaternionMatrix":
        """Row vector representation ``[Row_1, ..., Row_m]^T`` (axyb, Definition 2.6)."""
        return QuaternionMatrix.vstack(*(self.row(i).transpose() for i in range(self.rows)))

    def V_c(self) -> "QuaternionMatrix":
        """Column vector representation ``[Col_1^T, ..., Col_n^T]^T`` (axyb, Definition 2.6)."""
        return QuaternionMatrix.vstack(*(self.col(j) for j in range(self.cols)))

    # ------------------------------------------------------------------ real representation
    def real_representation(self) -> ImmutableMatrix:
        """The ``4m x 4n`` real matrix with block ``(r, s)`` equal to ``sign * Q_c``.

        ``(sign, c) = PSI_PRINTED_PATTERN[r][s]`` is the 4 x 4 block pattern printed in
        paper axyb, Definition 2.1 (the diagonal blocks of psi).
        """
        return ImmutableMatrix(
            sympy.Matrix.vstack(
                *(
                    sympy.Matrix.hstack(*(sign * self._components[c] for (sign, c) in pattern_row))
                    for pattern_row in PSI_PRINTED_PATTERN
                )
            )
        )

    # ------------------------------------------------------------------ symbolic utilities
    def expand(self) -> "QuaternionMatrix":
        """Componentwise ``sympy.expand``."""
        return QuaternionMatrix(a.applyfunc(sympy.expand) for a in self._components)

    def equals(self, other: "QuaternionMatrix") -> bool:
        """True iff shapes agree and every component of ``self - other`` expands to 0."""
        if not isinstance(other, QuaternionMatrix) or self.shape != other.shape:
            return False
        return all(
            sympy.expand(x) == 0
            for a, b in zip(self._components, other._components)
            for x in (a - b)
        )

    def subs(self, mapping: Mapping[Any, Any]) -> "QuaternionMatrix":
        """Componentwise substitution."""
        return QuaternionMatrix(a.subs(mapping) for a in self._components)

    @property
    def free_symbols(self) -> set[sympy.Symbol]:
        out: set[sympy.Symbol] = set()
        for a in self._components:
            out |= a.free_symbols
        return out
