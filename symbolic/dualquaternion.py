"""Exact dual quaternion matrices ``X = X_st + X_I eps`` on SymPy (paper axyb, Section 2).

Components are ordered ``[st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]`` as fixed in
:mod:`dqverify.conventions`.  The real representation ``psi`` is the one printed in paper axyb,
Definition 2.1, and ``psi_c`` is its first block column.

>>> X = DualQuaternionMatrix.generic("x", 1, 2)
>>> Z = DualQuaternionMatrix.generic("z", 2, 1)
>>> from dqverify.symbolic.structures import is_zero_matrix
>>> is_zero_matrix(X.psi() * Z.psi() - (X @ Z).psi())          # Proposition 2.2 (1)
True
>>> is_zero_matrix(X.psi() * Z.psi_c() - (X @ Z).psi_c())      # Proposition 2.2 (2)
True
"""
from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

import sympy
from sympy import ImmutableMatrix

from dqverify.conventions import ETA_UNITS
from dqverify.symbolic.quaternion import QuaternionMatrix, _as_real_scalar, _lcm, unit_quaternion

__all__ = ["DualQuaternionMatrix"]


class DualQuaternionMatrix:
    """Immutable ``m x n`` dual quaternion matrix ``X_st + X_I eps`` with ``eps^2 = 0``.

    Parameters
    ----------
    st, dual : QuaternionMatrix
        The standard part ``X_st`` and the dual (infinitesimal) part ``X_I``, same shape.

    Notes
    -----
    ``==`` and ``hash`` are structural; :meth:`equals` is mathematical equality.

    Examples
    --------
    >>> X = DualQuaternionMatrix.generic("x", 2, 2)
    >>> len(X.components), X.shape
    (8, (2, 2))
    >>> (X @ DualQuaternionMatrix.identity(2)).equals(X)
    True
    """

    __slots__ = ("_st", "_dual")

    def __init__(self, st: QuaternionMatrix, dual: QuaternionMatrix):
        if not isinstance(st, QuaternionMatrix) or not isinstance(dual, QuaternionMatrix):
            raise TypeError("st and dual must be QuaternionMatrix instances")
        if st.shape != dual.shape:
            raise ValueError(f"st and dual shapes differ: {st.shape} vs {dual.shape}")
        object.__setattr__(self, "_st", st)
        object.__setattr__(self, "_dual", dual)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("DualQuaternionMatrix is immutable")

    def __delattr__(self, name: str) -> None:
        raise AttributeError("DualQuaternionMatrix is immutable")

    def __reduce__(self):
        return (type(self), (self._st, self._dual))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_components(cls, components: Iterable[Any]) -> "DualQuaternionMatrix":
        """Build from 8 real matrices in convention order ``[st.1, st.i, st.j, st.k, I.1, ..., I.k]``."""
        comps = list(components)
        if len(comps) != 8:
            raise ValueError(f"a dual quaternion matrix needs 8 components, got {len(comps)}")
        return cls(QuaternionMatrix(comps[:4]), QuaternionMatrix(comps[4:]))

    @classmethod
    def zeros(cls, m: int, n: int) -> "DualQuaternionMatrix":
        z = QuaternionMatrix.zeros(m, n)
        return cls(z, z)

    @classmethod
    def identity(cls, n: int) -> "DualQuaternionMatrix":
        return cls(QuaternionMatrix.identity(n), QuaternionMatrix.zeros(n, n))

    @classmethod
    def generic(cls, name: str, m: int, n: int) -> "DualQuaternionMatrix":
        """Generic matrix with real symbols ``f"{name}_{c}_{i}_{j}"``, ``c = 0..7`` in convention order.

        >>> DualQuaternionMatrix.generic("y", 1, 1).components[5]
        Matrix([[y_5_0_0]])
        """
        return cls.from_components(
            ImmutableMatrix(m, n, lambda i, j, c=c: sympy.Symbol(f"{name}_{c}_{i}_{j}", real=True))
            for c in range(8)
        )

    @classmethod
    def generic_hermitian(cls, name: str, n: int) -> "DualQuaternionMatrix":
        """Generic Hermitian ``n x n`` matrix (``X^H = X``).

        Component 0 and 4 (real parts) are symmetric, the others antisymmetric, with the
        upper-triangle symbols ``f"{name}_{c}_{i}_{j}"`` (``i <= j``, resp. ``i < j``).

        >>> X = DualQuaternionMatrix.generic_hermitian("h", 2)
        >>> X.H.equals(X)
        True
        """

        def comp(c: int) -> ImmutableMatrix:
            symmetric = c in (0, 4)

            def f(i: int, j: int) -> sympy.Expr:
                if i == j:
                    return sympy.Symbol(f"{name}_{c}_{i}_{i}", real=True) if symmetric else sympy.S.Zero
                lo, hi = min(i, j), max(i, j)
                s = sympy.Symbol(f"{name}_{c}_{lo}_{hi}", real=True)
                return s if (symmetric or i < j) else -s

            return ImmutableMatrix(n, n, f)

        return cls.from_components(comp(c) for c in range(8))

    # ------------------------------------------------------------------ data
    @property
    def st(self) -> QuaternionMatrix:
        """Standard part ``X_st``."""
        return self._st

    @property
    def dual(self) -> QuaternionMatrix:
        """Dual (infinitesimal) part ``X_I``."""
        return self._dual

    @property
    def components(self) -> tuple[ImmutableMatrix, ...]:
        """The 8 real components in convention order."""
        return self._st.components + self._dual.components

    @property
    def shape(self) -> tuple[int, int]:
        return self._st.shape

    @property
    def rows(self) -> int:
        return self.shape[0]

    @property
    def cols(self) -> int:
        return self.shape[1]

    def __repr__(self) -> str:
        return f"DualQuaternionMatrix({self._st!r}, {self._dual!r})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, DualQuaternionMatrix):
            return NotImplemented
        return self._st == other._st and self._dual == other._dual

    def __hash__(self) -> int:
        return hash((DualQuaternionMatrix, self._st, self._dual))

    def entry(self, i: int, j: int) -> tuple[sympy.Expr, ...]:
        """The 8 components of entry ``(i, j)`` (0-based)."""
        return self._st.entry(i, j) + self._dual.entry(i, j)

    def row(self, i: int) -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(self._st.row(i), self._dual.row(i))

    def col(self, j: int) -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(self._st.col(j), self._dual.col(j))

    @staticmethod
    def hstack(*mats: "DualQuaternionMatrix") -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(
            QuaternionMatrix.hstack(*(m.st for m in mats)),
            QuaternionMatrix.hstack(*(m.dual for m in mats)),
        )

    @staticmethod
    def vstack(*mats: "DualQuaternionMatrix") -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(
            QuaternionMatrix.vstack(*(m.st for m in mats)),
            QuaternionMatrix.vstack(*(m.dual for m in mats)),
        )

    # ------------------------------------------------------------------ arithmetic
    def __add__(self, other: object) -> "DualQuaternionMatrix":
        if not isinstance(other, DualQuaternionMatrix):
            return NotImplemented
        return DualQuaternionMatrix(self._st + other._st, self._dual + other._dual)

    def __sub__(self, other: object) -> "DualQuaternionMatrix":
        if not isinstance(other, DualQuaternionMatrix):
            return NotImplemented
        return DualQuaternionMatrix(self._st - other._st, self._dual - other._dual)

    def __neg__(self) -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(-self._st, -self._dual)

    def scale(self, r: Any) -> "DualQuaternionMatrix":
        """Multiply by a real scalar."""
        s = _as_real_scalar(r)
        return DualQuaternionMatrix(self._st.scale(s), self._dual.scale(s))

    def __mul__(self, r: Any) -> "DualQuaternionMatrix":
        try:
            return self.scale(r)
        except TypeError:
            return NotImplemented

    __rmul__ = __mul__

    def dual_scale(self, a0: Any, a1: Any) -> "DualQuaternionMatrix":
        """Multiply by the (central) dual number ``a0 + a1 eps``, ``a0, a1`` real.

        ``(a0 + a1 eps)(X_st + X_I eps) = a0 X_st + (a0 X_I + a1 X_st) eps``.
        """
        s0, s1 = _as_real_scalar(a0), _as_real_scalar(a1)
        return DualQuaternionMatrix(self._st.scale(s0), self._dual.scale(s0) + self._st.scale(s1))

    def __matmul__(self, other: object) -> "DualQuaternionMatrix":
        """``XY = X_st Y_st + (X_st Y_I + X_I Y_st) eps`` (paper axyb, Section 2)."""
        if not isinstance(other, DualQuaternionMatrix):
            return NotImplemented
        return DualQuaternionMatrix(
            self._st @ other._st, self._st @ other._dual + self._dual @ other._st
        )

    def lmul_scalar(self, q: Sequence[Any]) -> "DualQuaternionMatrix":
        """Left multiplication by a scalar quaternion ``q`` (4-tuple, dual part zero)."""
        return DualQuaternionMatrix(self._st.lmul_scalar(q), self._dual.lmul_scalar(q))

    def rmul_scalar(self, q: Sequence[Any]) -> "DualQuaternionMatrix":
        """Right multiplication by a scalar quaternion ``q`` (4-tuple, dual part zero)."""
        return DualQuaternionMatrix(self._st.rmul_scalar(q), self._dual.rmul_scalar(q))

    # ------------------------------------------------------------------ involutions
    def conjugate(self) -> "DualQuaternionMatrix":
        """``conj(X) = conj(X_st) + conj(X_I) eps`` (both parts conjugated)."""
        return DualQuaternionMatrix(self._st.conjugate(), self._dual.conjugate())

    def transpose(self) -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(self._st.transpose(), self._dual.transpose())

    @property
    def T(self) -> "DualQuaternionMatrix":
        return self.transpose()

    def conjugate_transpose(self) -> "DualQuaternionMatrix":
        """``X^H = X_st^H + X_I^H eps``."""
        return DualQuaternionMatrix(self._st.H, self._dual.H)

    @property
    def H(self) -> "DualQuaternionMatrix":
        return self.conjugate_transpose()

    def eta_conjugate(self, eta: str) -> "DualQuaternionMatrix":
        """``X^{eta*} = -eta X^H eta`` for ``eta`` in i, j, k (applied to both parts)."""
        if eta not in ETA_UNITS:
            raise ValueError(f"eta must be one of {sorted(ETA_UNITS)}, got {eta!r}")
        u = unit_quaternion(eta)
        return -(self.H.lmul_scalar(u).rmul_scalar(u))

    # ------------------------------------------------------------------ Kronecker, STP
    def kron_identity_right(self, k: int) -> "DualQuaternionMatrix":
        """``X ⊗ I_k``."""
        return DualQuaternionMatrix(self._st.kron_identity_right(k), self._dual.kron_identity_right(k))

    def kron_identity_left(self, k: int) -> "DualQuaternionMatrix":
        """``I_k ⊗ X``."""
        return DualQuaternionMatrix(self._st.kron_identity_left(k), self._dual.kron_identity_left(k))

    def stp_left(self, other: "DualQuaternionMatrix") -> "DualQuaternionMatrix":
        """Left STP ``A ⋉ B = (A ⊗ I_{t/n})(B ⊗ I_{t/p})``, ``t = lcm(n, p)`` (axyb, Def. 2.4).

        >>> A = DualQuaternionMatrix.generic("a", 1, 2)
        >>> B = DualQuaternionMatrix.generic("b", 3, 1)
        >>> A.stp_left(B).shape
        (3, 2)
        """
        t = _lcm(self.cols, other.rows)
        return self.kron_identity_right(t // self.cols) @ other.kron_identity_right(t // other.rows)

    def stp_right(self, other: "DualQuaternionMatrix") -> "DualQuaternionMatrix":
        """Right STP ``A ⋊ B = (I_{t/n} ⊗ A)(I_{t/p} ⊗ B)`` (axyb, Def. 2.4)."""
        t = _lcm(self.cols, other.rows)
        return self.kron_identity_left(t // self.cols) @ other.kron_identity_left(t // other.rows)

    # ------------------------------------------------------------------ vector operators
    def V_r(self) -> "DualQuaternionMatrix":
        """Row vector representation ``[Row_1(A), ..., Row_m(A)]^T`` (axyb, Definition 2.6).

        ``^T`` is the plain transpose (no conjugation); the result is ``mn x 1``.
        """
        return DualQuaternionMatrix(self._st.V_r(), self._dual.V_r())

    def V_c(self) -> "DualQuaternionMatrix":
        """Column vector representation ``[Col_1(A)^T, ..., Col_n(A)^T]^T`` (axyb, Def. 2.6)."""
        return DualQuaternionMatrix(self._st.V_c(), self._dual.V_c())

    # ------------------------------------------------------------------ real representation
    def psi(self) -> ImmutableMatrix:
        """Real representation ``psi(X)``, ``8m x 8n`` (paper axyb, Definition 2.1).

        ``psi(X) = [[R(X_st), 0], [R(X_I), R(X_st)]]`` with ``R`` the printed 4 x 4 block
        pattern :data:`dqverify.conventions.PSI_PRINTED_PATTERN`.
        """
        r_st = self._st.real_representation()
        r_i = self._dual.real_representation()
        zero = sympy.zeros(*r_st.shape)
        return ImmutableMatrix(
            sympy.Matrix.vstack(sympy.Matrix.hstack(r_st, zero), sympy.Matrix.hstack(r_i, r_st))
        )

    def psi_c(self) -> ImmutableMatrix:
        """First block column ``psi^c(X)``: the 8 components stacked, ``8m x n`` (axyb, Def. 2.1)."""
        return ImmutableMatrix(sympy.Matrix.vstack(*self.components))

    def norm_FR_squared(self) -> sympy.Expr:
        """``||X||_{F^R}^2 = ||X_st||_F^2 + ||X_I||_F^2`` (axyb, before Proposition 2.3).

        ``||Q||_F^2`` is the real part of ``sum_ij q_ij conj(q_ij)``, computed with the
        quaternion product as the real part of ``trace(Q Q^H)``, so it does not just sum
        squares of the entries of ``psi^c``.

        >>> X = DualQuaternionMatrix.generic("x", 2, 1)
        >>> sympy.expand(X.norm_FR_squared() - (X.psi_c().T * X.psi_c())[0, 0])  # Prop. 2.3
        0
        """

        def frob2(q: QuaternionMatrix) -> sympy.Expr:
            real_part = (q @ q.H).components[0]
            return sympy.expand(real_part.trace())

        return sympy.expand(frob2(self._st) + frob2(self._dual))

    # ------------------------------------------------------------------ symbolic utilities
    def expand(self) -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(self._st.expand(), self._dual.expand())

    def equals(self, other: "DualQuaternionMatrix") -> bool:
        """True iff shapes agree and every component of ``self - other`` expands to 0."""
        if not isinstance(other, DualQuaternionMatrix):
            return False
        return self._st.equals(other._st) and self._dual.equals(other._dual)

    def subs(self, mapping: Mapping[Any, Any]) -> "DualQuaternionMatrix":
        return DualQuaternionMatrix(self._st.subs(mapping), self._dual.subs(mapping))

    @property
    def free_symbols(self) -> set[sympy.Symbol]:
        return self._st.free_symbols | self._dual.free_symbols
