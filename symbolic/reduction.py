"""Identities for every size, by reduction to finitely many identities among constant matrices.

A dual quaternion matrix is ``X = sum_c u_c X_c`` over the eight units ``u_c`` (component
order of :mod:`dqverify.conventions`) with real component matrices ``X_c``; the units
commute with real matrices.  So every expression built from products, sums, conjugation,
transposition, Kronecker products with identities, ``V_r``/``V_c`` and ``psi``/``psi^c`` is a
finite sum ``sum_w K_w (x) w`` over *words* ``w`` in the components of its inputs, with
constant coefficients ``K_w``: a dual quaternion (an 8-vector) for a dual quaternion matrix,
a constant matrix for a real block matrix.  Two such expressions agree for every size as
soon as their coefficients agree word by word.  That is a finite set of exact identities
among constant matrices, whatever the sizes are; the sizes only enter through symbolic
identity orders (``I_p``), which are compared as SymPy expressions.

The step from "coefficients agree" to "the identity holds for every size" uses standard
lemmas about real matrices: the mixed-product rule ``(A (x) B)(C (x) D) = AC (x) BD``, the
vec of a product ``V_r(L X R) = (L (x) R^T) V_r(X)``, and so on.  Each form records the
lemmas its construction used, and a :class:`Reduction` names them: they are its cited
assumptions.

Example: ``psi(X) = sum_c E_c (x) X_c`` with constant ``8 x 8`` matrices ``E_c``, and
``XZ = sum_{c,d} (u_c u_d) X_c Z_d``, so ``psi(XZ) = psi(X) psi(Z)`` for every ``m, n, p``
follows from the 64 identities ``E_c E_d = psi(u_c u_d) = sum_e T_cde E_e``:

>>> S = Structure.from_conventions()
>>> E, T = S.psi_units, S.structure_constants
>>> all(E[c] * E[d] == sum((T[c][d][e] * E[e] for e in range(8)), sympy.zeros(8, 8))
...     for c in range(8) for d in range(8))
True
>>> reduction = theorem_22(S)
>>> reduction.holds, reduction.counts["8x8"]
(True, 88)
>>> MIXED_PRODUCT in reduction.assumes
True

A mutated structure is refuted, with the failing constant identity and a size-1 witness:

>>> bad = theorem_22(S.with_table_sign(1, 2))          # i j = -k instead of +k
>>> bad.holds, bad.failures[0].label
(False, 'psi(XZ) = psi(X) psi(Z)')
>>> bad.witness["inputs"]["X"], bad.witness["inputs"]["Z"]
({'st.i': 1}, {'st.j': 1})

Identities whose entries are comparisons of indices (the H-representations of Lemma 3.2)
reduce instead to the finitely many *order types* of those indices
(:func:`h_representation`): all 75 order types of four indices occur at ``n = 4``.
"""
from __future__ import annotations

import itertools
import random
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache
from typing import Any, Callable, Iterable, Mapping, Sequence

import sympy
from sympy import ImmutableMatrix, Matrix

from dqverify.conventions import (
    COMPONENTS,
    CONJUGATION_SIGNS_DQ,
    CONJUGATION_SIGNS_Q,
    ETA_UNITS,
    N1_PRINTED_SIGNS,
    N2_PRINTED_SIGNS,
    PSI_PRINTED_PATTERN,
    QUATERNION_TABLE,
)
from dqverify.symbolic.structures import H_D_BLOCKS

__all__ = [
    "MIXED_PRODUCT", "KRON_BILINEAR", "KRON_IDENTITY", "TRANSPOSE_RULES", "VEC_PRODUCT_R", "VEC_PRODUCT_C",
    "VEC_BLOCK_COLUMN", "TRACE_RULES", "STP_DEFINITION", "STP_BILINEAR", "STP_ASSOCIATIVE", "STP_TRANSPOSE",
    "COEFFICIENTS", "ORDER_TYPES",
    "Structure", "Reducer", "DQForm", "BlockForm", "ConstantIdentity", "Reduction",
    "compare", "reduce_sides", "evaluate", "describe_word", "order_types",
    "symmetric_basis_entry", "antisymmetric_basis_entry", "symmetric_coordinate", "antisymmetric_coordinate",
    "definition_21", "theorem_22", "theorem_23", "definition_24", "lemma_25", "lemma_27", "lemma_28",
    "definition_33", "conjugation_signs", "theorem_35", "h_representation", "theorem_34",
    "conjugate_transpose_rules", "eta_split", "eta_rules",
]

# --- the cited lemmas (standard facts about real matrices) -----------------------------------

MIXED_PRODUCT = "the mixed-product rule (A (x) B)(C (x) D) = AC (x) BD"
KRON_BILINEAR = "bilinearity of the Kronecker product"
KRON_IDENTITY = "A (x) I_1 = A and I_a (x) I_b = I_ab"
TRANSPOSE_RULES = "(MN)^T = N^T M^T and (A (x) B)^T = A^T (x) B^T"
VEC_PRODUCT_R = "vec of a product, row-major: V_r(L X R) = (L (x) R^T) V_r(X)"
VEC_PRODUCT_C = "vec of a product: V_c(L X R) = (R^T (x) L) V_c(X)"
VEC_BLOCK_COLUMN = "V_r(k (x) W) = k (x) V_r(W) for a constant column k"
TRACE_RULES = "tr(K (x) W) = tr(K) tr(W), tr(AB) = tr(BA), tr(A^T) = tr(A), ||M||_F^2 = tr(M^T M)"
STP_DEFINITION = "the real STP of A (n columns) and B (p rows) with p = kn is (A (x) I_k) B, since lcm(n, kn) = kn"
STP_BILINEAR = "bilinearity of the real semi-tensor product"
STP_ASSOCIATIVE = "associativity of the real semi-tensor product (Cheng, Qi and Li 2011)"
STP_TRANSPOSE = "(A |x B)^T = B^T |x A^T for the real STP (from (A (x) I)^T = A^T (x) I)"
COEFFICIENTS = ("linearity: both sides are linear in the free parameters x_uv, so they agree iff their "
                "coefficients agree")
ORDER_TYPES = ("each coefficient is a comparison (=, <) of at most four indices, so it depends only on their "
               "order type, and all 75 order types of four indices occur for n = 4")


#: The order in which a reduction lists its cited lemmas: the principal ones first.
_LEMMA_ORDER = (VEC_PRODUCT_R, VEC_PRODUCT_C, MIXED_PRODUCT, STP_ASSOCIATIVE, STP_BILINEAR, STP_TRANSPOSE, TRACE_RULES,
                STP_DEFINITION, VEC_BLOCK_COLUMN, TRANSPOSE_RULES, KRON_BILINEAR, KRON_IDENTITY, COEFFICIENTS, ORDER_TYPES)


def _ordered(lemmas: Iterable[str]) -> tuple[str, ...]:
    rank = {lemma: i for i, lemma in enumerate(_LEMMA_ORDER)}
    return tuple(sorted(set(lemmas), key=lambda lemma: (rank.get(lemma, len(rank)), lemma)))


Vector = tuple  # 8 exact numbers: a dual quaternion in component order
Factor = tuple
Word = tuple    # a tuple of factors


# --- the structure: table, conjugation and psi pattern ----------------------------------------

@dataclass(frozen=True)
class Structure:
    """The conventions a reduction is computed from; mutate them to see a reduction fail.

    ``table`` is the quaternion table ``[a][b] = (sign, c)``, ``conjugation`` the eight DQ
    conjugation signs, ``conjugation_q`` the four quaternion ones, ``psi_pattern`` the printed
    4 x 4 block pattern of ``psi`` (axyb, Definition 2.1).  ``eps^2 = 0`` and ``eps`` central.

    >>> S = Structure.from_conventions()
    >>> S.product(S.unit(1), S.unit(2)) == S.unit(3)          # i j = k
    True
    >>> S.product(S.unit(4), S.unit(4)) == S.zero              # eps^2 = 0
    True
    """

    table: tuple = QUATERNION_TABLE
    conjugation: tuple = CONJUGATION_SIGNS_DQ
    conjugation_q: tuple = CONJUGATION_SIGNS_Q
    psi_pattern: tuple = PSI_PRINTED_PATTERN
    name: str = "dqverify.conventions"

    @classmethod
    def from_conventions(cls) -> "Structure":
        return cls()

    # mutations (for tests and mutants)
    def with_table_sign(self, a: int, b: int) -> "Structure":
        """The table with the sign of ``e_a e_b`` flipped."""
        rows = [list(r) for r in self.table]
        sign, c = rows[a][b]
        rows[a][b] = (-sign, c)
        return replace(self, table=tuple(tuple(r) for r in rows), name=f"{self.name}, sign of e_{a} e_{b} flipped")

    def with_transposed_pattern(self) -> "Structure":
        """The psi block pattern transposed (right instead of left multiplication, up to signs)."""
        pattern = tuple(tuple(self.psi_pattern[s][r] for s in range(4)) for r in range(4))
        return replace(self, psi_pattern=pattern, name=f"{self.name}, psi pattern transposed")

    def with_conjugation(self, signs: Sequence[int]) -> "Structure":
        return replace(self, conjugation=tuple(signs), name=f"{self.name}, conjugation signs {tuple(signs)}")

    # the algebra of dual quaternions (8-vectors)
    @property
    def zero(self) -> Vector:
        return (0,) * 8

    def unit(self, c: int) -> Vector:
        return tuple(1 if e == c else 0 for e in range(8))

    def product(self, p: Vector, q: Vector) -> Vector:
        """The dual quaternion product from the table and ``eps^2 = 0``."""
        out = [0] * 8
        for c, x in enumerate(p):
            if not x:
                continue
            for d, y in enumerate(q):
                if not y or (c >= 4 and d >= 4):
                    continue
                sign, e = self.table[c % 4][d % 4]
                out[e + 4 * (c >= 4 or d >= 4)] += sign * x * y
        return tuple(out)

    def conjugate(self, q: Vector, signs: Sequence[int] | None = None) -> Vector:
        signs = tuple(self.conjugation if signs is None else signs)
        if len(signs) == 4:                       # a quaternion: no dual components allowed
            if any(q[4:]):
                raise ValueError("quaternion conjugation of a dual quaternion")
            signs = signs + (1, 1, 1, 1)
        return tuple(s * x for s, x in zip(signs, q))

    @cached_property
    def structure_constants(self) -> tuple:
        """``T[c][d]`` is the 8-vector of ``u_c u_d``: ``u_c u_d = sum_e T[c][d][e] u_e``."""
        return tuple(tuple(self.product(self.unit(c), self.unit(d)) for d in range(8)) for c in range(8))

    def psi_constant(self, q: Vector) -> ImmutableMatrix:
        """``psi`` of the 1 x 1 dual quaternion ``q``: ``[[R(q_st), 0], [R(q_I), R(q_st)]]``."""
        def block(part):
            return Matrix(4, 4, lambda r, s: self.psi_pattern[r][s][0] * part[self.psi_pattern[r][s][1]])

        st, du = block(q[:4]), block(q[4:])
        return ImmutableMatrix(sympy.Matrix.vstack(sympy.Matrix.hstack(st, sympy.zeros(4, 4)),
                                                   sympy.Matrix.hstack(du, st)))

    @cached_property
    def psi_units(self) -> tuple:
        """The constant matrices ``E_c = psi(u_c)``: ``psi(X) = sum_c E_c (x) X_c`` (Definition 2.1)."""
        return tuple(self.psi_constant(self.unit(c)) for c in range(8))

    def sign_matrix(self, signs: Sequence[int]) -> ImmutableMatrix:
        """``diag(signs)``: the 8 x 8 constant of ``N = diag(signs) (x) I``."""
        return ImmutableMatrix(sympy.diag(*[int(s) for s in signs]))


def _add(p: Vector, q: Vector, sign: int = 1) -> Vector:
    return tuple(a + sign * b for a, b in zip(p, q))


# --- words ------------------------------------------------------------------------------------
# Factors (hashable tuples):
#   ("s", name)                       a real scalar (commutes)
#   ("L", name, c, transposed)        the component c of input `name`, or its transpose
#   ("kron", left, right)             left (x) right; each side a word or ("I", size)
#   ("vec", "r" | "c", name, c)       V_r / V_c of one component
#   ("stp", "left" | "right", words)  the real STP of the operand words (flattened)
#   ("tr", word)                      the trace of a word, in a canonical rotation (commutes)

def _is_scalar(f: Factor) -> bool:
    return f[0] in ("s", "tr")


@lru_cache(maxsize=None)
def _canonical_size(size: Any) -> Any:
    return sympy.factor(sympy.sympify(size))


def _identity(size: Any) -> tuple:
    return ("I", _canonical_size(size))


def _is_identity(side: Any) -> bool:
    return isinstance(side, tuple) and len(side) == 2 and side[0] == "I"


@lru_cache(maxsize=None)
def _is_one(size: Any) -> bool:
    return sympy.expand(size - 1) == 0


def _normal(word: Iterable[Factor], lemmas: set) -> Word:
    scalars, rest = [], []
    for f in word:
        for g in _normal_factor(f, lemmas):
            (scalars if _is_scalar(g) else rest).append(g)
    return tuple(sorted(scalars, key=repr)) + tuple(rest)


def _split_scalars(word: Word) -> tuple[Word, Word]:
    return tuple(f for f in word if _is_scalar(f)), tuple(f for f in word if not _is_scalar(f))


def _normal_factor(f: Factor, lemmas: set) -> tuple:
    kind = f[0]
    if kind == "kron":
        left, right = f[1], f[2]
        left = left if _is_identity(left) else _normal(left, lemmas)
        right = right if _is_identity(right) else _normal(right, lemmas)
        if _is_identity(left) and _is_identity(right):
            lemmas.add(KRON_IDENTITY)
            return ()
        for side, other, make in ((left, right, lambda w: ("kron", left, w)), (right, left, lambda w: ("kron", w, right))):
            if _is_identity(side):
                if _is_one(side[1]):
                    lemmas.add(KRON_IDENTITY)
                    return other
                scalars, body = _split_scalars(other)
                if scalars:
                    lemmas.add(KRON_BILINEAR)
                if len(body) > 1:
                    lemmas.add(MIXED_PRODUCT)
                return scalars + tuple(make((g,)) for g in body)
        return (("kron", left, right),)
    if kind == "stp":
        scalars, operands = [], []
        for w in f[2]:
            w = _normal(w, lemmas)
            s, body = _split_scalars(w)
            if s:
                lemmas.add(STP_BILINEAR)
                scalars.extend(s)
            if len(body) == 1 and body[0][0] == "stp" and body[0][1] == f[1]:
                lemmas.add(STP_ASSOCIATIVE)
                operands.extend(body[0][2])
            else:
                operands.append(body)
        return tuple(scalars) + (("stp", f[1], tuple(operands)),)
    if kind == "tr":
        return (("tr", _canonical_trace(_normal(f[1], lemmas))),)
    return (f,)


def _transpose_factor(f: Factor, lemmas: set) -> Factor:
    kind = f[0]
    if kind in ("s", "tr"):
        return f
    if kind == "L":
        return ("L", f[1], f[2], not f[3])
    if kind == "kron":
        return ("kron", *(s if _is_identity(s) else _transpose_word(s, lemmas) for s in f[1:]))
    if kind == "stp":
        lemmas.add(STP_TRANSPOSE)
        return ("stp", f[1], tuple(_transpose_word(w, lemmas) for w in reversed(f[2])))
    raise ValueError(f"cannot transpose {describe_word((f,))} (a column vector)")


def _transpose_word(word: Word, lemmas: set) -> Word:
    lemmas.add(TRANSPOSE_RULES)
    return _normal((_transpose_factor(f, lemmas) for f in reversed(word)), lemmas)


def _canonical_trace(word: Word) -> Word:
    scratch: set = set()
    candidates = []
    for w in (word, _transpose_word(word, scratch)):
        candidates += [w[i:] + w[:i] for i in range(max(len(w), 1))]
    return min(candidates, key=repr)


def _letters(word: Iterable[Factor]) -> list[tuple[str, int]]:
    """The (input, component) pairs in a word, recursively, in order."""
    out: list[tuple[str, int]] = []
    for f in word:
        if f[0] in ("L", "vec"):
            out.append((f[-3], f[-2]) if f[0] == "L" else (f[2], f[3]))
        elif f[0] == "kron":
            for side in f[1:]:
                if not _is_identity(side):
                    out += _letters(side)
        elif f[0] == "stp":
            for w in f[2]:
                out += _letters(w)
        elif f[0] == "tr":
            out += _letters(f[1])
    return out


def _scalar_names(word: Iterable[Factor]) -> list[str]:
    out = []
    for f in word:
        if f[0] == "s":
            out.append(f[1])
        elif f[0] == "kron":
            out += [n for side in f[1:] if not _is_identity(side) for n in _scalar_names(side)]
        elif f[0] == "stp":
            out += [n for w in f[2] for n in _scalar_names(w)]
        elif f[0] == "tr":
            out += _scalar_names(f[1])
    return out


def describe_word(word: Word) -> str:
    """A readable word: ``X[st.i] Z[I.k]``, ``(A[st.1] (x) I_p) V_r(X[I.j])``.

    >>> describe_word((("L", "X", 1, False), ("L", "Z", 7, True)))
    'X[st.i] Z[I.k]^T'
    """
    def side(s):
        return f"I_{s[1]}" if _is_identity(s) else describe_word(s)

    parts = []
    for f in word:
        kind = f[0]
        if kind == "s":
            parts.append(f[1])
        elif kind == "L":
            parts.append(f"{f[1]}[{COMPONENTS[f[2]]}]" + ("^T" if f[3] else ""))
        elif kind == "kron":
            parts.append(f"({side(f[1])} (x) {side(f[2])})")
        elif kind == "vec":
            parts.append(f"V_{f[1]}({f[2]}[{COMPONENTS[f[3]]}])")
        elif kind == "stp":
            joiner = " |x " if f[1] == "left" else " x| "
            parts.append("(" + joiner.join(describe_word(w) for w in f[2]) + ")")
        elif kind == "tr":
            parts.append(f"tr({describe_word(f[1])})")
    return " ".join(parts) if parts else "1"


# --- forms --------------------------------------------------------------------------------------

def _merge(*groups: Mapping) -> dict:
    out: dict = {}
    for g in groups:
        out.update(g)
    return out


@dataclass(frozen=True)
class DQForm:
    """A dual quaternion matrix expression ``sum_w q_w w``: words ``w`` with 8-vector coefficients.

    ``shape`` is ``(rows, cols)`` as SymPy expressions, or ``None`` for a central constant
    or scalar; ``shapes`` the shapes of the inputs; ``lemmas`` the cited facts used so far.
    """

    structure: Structure
    terms: Mapping[Word, Vector]
    shape: tuple | None
    shapes: Mapping[str, tuple] = field(default_factory=dict)
    lemmas: frozenset = frozenset()

    def _make(self, terms: dict, shape, lemmas: Iterable[str] = (), shapes: Mapping | None = None) -> "DQForm":
        # words whose coefficient cancels stay: their identity (0 = 0, or 0 = K) is still compared
        return DQForm(self.structure, dict(terms), shape, dict(shapes if shapes is not None else self.shapes),
                      frozenset(self.lemmas) | frozenset(lemmas))

    def _combine(self, other: "DQForm", sign: int) -> "DQForm":
        if self.shape is not None and other.shape is not None and not _same_shape(self.shape, other.shape):
            raise ValueError(f"cannot add shapes {self.shape} and {other.shape}")
        terms = dict(self.terms)
        for w, q in other.terms.items():
            terms[w] = _add(terms.get(w, self.structure.zero), q, sign)
        return self._make(terms, self.shape or other.shape, other.lemmas, _merge(self.shapes, other.shapes))

    def __add__(self, other: "DQForm") -> "DQForm":
        return self._combine(other, 1)

    def __sub__(self, other: "DQForm") -> "DQForm":
        return self._combine(other, -1)

    def __neg__(self) -> "DQForm":
        return self._make({w: tuple(-x for x in q) for w, q in self.terms.items()}, self.shape)

    def __matmul__(self, other: "DQForm") -> "DQForm":
        """The product: ``(q w)(q' w') = (q q') (w w')`` (units commute with real matrices)."""
        if self.shape is not None and other.shape is not None:
            if sympy.expand(self.shape[1] - other.shape[0]) != 0:
                raise ValueError(f"cannot multiply {self.shape} by {other.shape}")
            shape = (self.shape[0], other.shape[1])
        else:
            shape = self.shape or other.shape
        lemmas: set = set()
        terms: dict = {}
        for w1, q1 in self.terms.items():
            for w2, q2 in other.terms.items():
                w = _normal(w1 + w2, lemmas)
                terms[w] = _add(terms.get(w, self.structure.zero), self.structure.product(q1, q2))
        return self._make(terms, shape, lemmas | other.lemmas, _merge(self.shapes, other.shapes))

    def conjugate(self, signs: Sequence[int] | None = None) -> "DQForm":
        """Componentwise conjugation (the units' coefficients change sign, the words do not)."""
        return self._make({w: self.structure.conjugate(q, signs) for w, q in self.terms.items()}, self.shape)

    @property
    def T(self) -> "DQForm":
        """Componentwise transpose: each word reversed and transposed."""
        lemmas: set = set()
        terms: dict = {}
        for w, q in self.terms.items():
            tw = _transpose_word(w, lemmas)
            terms[tw] = _add(terms.get(tw, self.structure.zero), q)
        shape = None if self.shape is None else (self.shape[1], self.shape[0])
        return self._make(terms, shape, lemmas)

    def H(self, signs: Sequence[int] | None = None) -> "DQForm":
        """The conjugate transpose."""
        return self.T.conjugate(signs)

    def eta_conjugate(self, eta: str, signs: Sequence[int] | None = None) -> "DQForm":
        """``-eta A^H eta`` for ``eta`` in i, j, k."""
        unit = Reducer(self.structure).constant(self.structure.unit(ETA_UNITS[eta]))
        return -(unit @ self.H(signs) @ unit)

    def _kron(self, k: Any, side: str) -> "DQForm":
        lemmas: set = set()
        terms: dict = {}
        for w, q in self.terms.items():
            f = ("kron", w, _identity(k)) if side == "right" else ("kron", _identity(k), w)
            nw = _normal((f,), lemmas)
            terms[nw] = _add(terms.get(nw, self.structure.zero), q)
        rows, cols = self.shape
        return self._make(terms, (rows * k, cols * k), lemmas)

    def kron_identity_right(self, k: Any) -> "DQForm":
        """``X (x) I_k``, componentwise."""
        return self._kron(k, "right")

    def kron_identity_left(self, k: Any) -> "DQForm":
        """``I_k (x) X``, componentwise."""
        return self._kron(k, "left")

    def _vec(self, kind: str, around: str | Sequence[str]) -> "DQForm":
        names = (around,) if isinstance(around, str) else tuple(around)
        lemmas: set = set()
        terms: dict = {}
        for w, q in self.terms.items():
            scalars, body = _split_scalars(w)
            spots = [i for i, f in enumerate(body) if f[0] == "L" and f[1] in names]
            if len(spots) != 1 or body[spots[0]][3]:
                raise ValueError(f"V_{kind} needs exactly one untransposed letter of {names} in {describe_word(w)}")
            i = spots[0]
            _, name, c, _ = body[i]
            left, right = body[:i], body[i + 1:]
            rows, cols = self.shapes[name]
            if left or right:
                lemmas.add(VEC_PRODUCT_R if kind == "r" else VEC_PRODUCT_C)
            left_side = left if left else _identity(rows)
            right_side = _transpose_word(right, lemmas) if right else _identity(cols)
            kron = ("kron", left_side, right_side) if kind == "r" else ("kron", right_side, left_side)
            nw = _normal(scalars + (kron, ("vec", kind, name, c)), lemmas)
            terms[nw] = _add(terms.get(nw, self.structure.zero), q)
        rows, cols = self.shape
        return self._make(terms, (rows * cols, sympy.S.One), lemmas)

    def V_r(self, around: str | Sequence[str]) -> "DQForm":
        """``V_r`` (rows stacked), each word rewritten as ``(L (x) R^T) V_r(X)`` around an input of ``around``."""
        return self._vec("r", around)

    def V_c(self, around: str | Sequence[str]) -> "DQForm":
        """``V_c`` (columns stacked), each word rewritten as ``(R^T (x) L) V_c(X)``."""
        return self._vec("c", around)

    def _stp(self, other: "DQForm", kind: str) -> "DQForm":
        n, p = self.shape[1], other.shape[0]
        ratio = sympy.cancel(p / n)
        if _is_polynomial(ratio):                    # p = k n: t = lcm(n, p) = p
            k_left, k_right = ratio, sympy.S.One
        elif _is_polynomial(sympy.cancel(n / p)):    # n = k p: t = n
            k_left, k_right = sympy.S.One, sympy.cancel(n / p)
        else:
            raise ValueError(f"no evident common multiple of {n} and {p}: use stp_opaque")
        if kind == "left":
            left, right = self.kron_identity_right(k_left), other.kron_identity_right(k_right)
        else:
            left, right = self.kron_identity_left(k_left), other.kron_identity_left(k_right)
        product = left @ right
        return product._make(dict(product.terms), product.shape, {STP_DEFINITION})

    def stp_left(self, other: "DQForm") -> "DQForm":
        """``A |x B = (A (x) I_{t/n})(B (x) I_{t/p})`` where one size evidently divides the other."""
        return self._stp(other, "left")

    def stp_right(self, other: "DQForm") -> "DQForm":
        """``A x| B = (I_{t/n} (x) A)(I_{t/p} (x) B)`` where one size evidently divides the other."""
        return self._stp(other, "right")

    def stp_opaque(self, other: "DQForm", kind: str = "left") -> "DQForm":
        """The STP for any sizes, kept as a real STP of the components: ``(A |x B)_e = sum T_cde A_c |x B_d``."""
        lemmas: set = set()
        terms: dict = {}
        for w1, q1 in self.terms.items():
            for w2, q2 in other.terms.items():
                w = _normal((("stp", kind, (w1, w2)),), lemmas)
                terms[w] = _add(terms.get(w, self.structure.zero), self.structure.product(q1, q2))
        return self._make(terms, None, lemmas | other.lemmas, _merge(self.shapes, other.shapes))

    def real_trace(self) -> "BlockForm":
        """``Re tr`` of a square quaternion (or dual quaternion) matrix: component 0, words traced."""
        lemmas: set = {TRACE_RULES}
        terms: dict = {}
        for w, q in self.terms.items():
            scalars, body = _split_scalars(w)
            nw = _normal(scalars + (("tr", body),), lemmas)
            terms[nw] = terms.get(nw, sympy.zeros(1, 1)) + Matrix([[q[0]]])
        return BlockForm(self.structure, terms, frozenset(self.lemmas) | lemmas)


def _is_polynomial(expr: Any) -> bool:
    """True iff ``expr`` is a nonzero polynomial in the sizes with non-negative integer coefficients,
    so that it is a positive integer for all positive integer sizes."""
    expr = sympy.cancel(sympy.sympify(expr))
    numer, denom = sympy.fraction(expr)
    if denom != 1:
        return False
    if not expr.free_symbols:
        return bool(expr.is_integer and expr > 0)
    coeffs = sympy.Poly(numer, *sorted(expr.free_symbols, key=str)).coeffs()
    return bool(coeffs) and all(c.is_integer and c >= 0 for c in coeffs)


def _same_shape(a: tuple, b: tuple) -> bool:
    return all(sympy.expand(x - y) == 0 for x, y in zip(a, b))


@dataclass(frozen=True)
class BlockForm:
    """A real block matrix ``sum_w K_w (x) w`` with constant coefficient matrices ``K_w``."""

    structure: Structure
    terms: Mapping[Word, ImmutableMatrix]
    lemmas: frozenset = frozenset()

    def _make(self, terms: dict, lemmas: Iterable[str] = ()) -> "BlockForm":
        clean = {w: ImmutableMatrix(K) for w, K in terms.items()}
        return BlockForm(self.structure, clean, frozenset(self.lemmas) | frozenset(lemmas))

    def _combine(self, other: "BlockForm", sign: int) -> "BlockForm":
        terms = dict(self.terms)
        for w, K in other.terms.items():
            terms[w] = terms[w] + sign * K if w in terms else sign * K
        return self._make(terms, other.lemmas)

    def __add__(self, other: "BlockForm") -> "BlockForm":
        return self._combine(other, 1)

    def __sub__(self, other: "BlockForm") -> "BlockForm":
        return self._combine(other, -1)

    def __neg__(self) -> "BlockForm":
        return self._make({w: -K for w, K in self.terms.items()})

    def __matmul__(self, other: "BlockForm") -> "BlockForm":
        """``(K (x) W)(K' (x) W') = KK' (x) WW'``: the mixed-product rule."""
        lemmas: set = {MIXED_PRODUCT}
        terms: dict = {}
        for w1, K1 in self.terms.items():
            for w2, K2 in other.terms.items():
                w = _normal(w1 + w2, lemmas)
                terms[w] = terms[w] + K1 * K2 if w in terms else K1 * K2
        return self._make(terms, lemmas | other.lemmas)

    def lmul(self, D: Any) -> "BlockForm":
        """``(D (x) I) M``."""
        return self._make({w: ImmutableMatrix(D) * K for w, K in self.terms.items()}, {MIXED_PRODUCT})

    def rmul(self, D: Any) -> "BlockForm":
        """``M (D (x) I)``."""
        return self._make({w: K * ImmutableMatrix(D) for w, K in self.terms.items()}, {MIXED_PRODUCT})

    def scaled(self, name: str) -> "BlockForm":
        """Multiplied by the real scalar ``name``."""
        lemmas: set = {KRON_BILINEAR}
        return self._make({_normal((("s", name),) + w, lemmas): K for w, K in self.terms.items()}, lemmas)

    @property
    def T(self) -> "BlockForm":
        lemmas: set = set()
        terms: dict = {}
        for w, K in self.terms.items():
            tw = _transpose_word(w, lemmas)
            terms[tw] = terms[tw] + K.T if tw in terms else K.T
        return self._make(terms, lemmas)

    def trace(self) -> "BlockForm":
        """``tr(sum_w K_w (x) w) = sum_w tr(K_w) tr(w)``, traces of words in canonical rotation."""
        lemmas: set = {TRACE_RULES}
        terms: dict = {}
        for w, K in self.terms.items():
            scalars, body = _split_scalars(w)
            nw = _normal(scalars + (("tr", body),), lemmas)
            terms[nw] = terms.get(nw, sympy.zeros(1, 1)) + Matrix([[K.trace()]])
        return self._make(terms, lemmas)

    def vec_r(self) -> "BlockForm":
        """``V_r`` of a block column ``sum_w k_w (x) W``: ``sum_w k_w (x) V_r(W)`` (one letter per word)."""
        lemmas: set = {VEC_BLOCK_COLUMN}
        terms: dict = {}
        for w, K in self.terms.items():
            scalars, body = _split_scalars(w)
            if K.shape[1] != 1 or len(body) != 1 or body[0][0] != "L" or body[0][3]:
                raise ValueError(f"vec_r needs a constant column and one letter, got {describe_word(w)}")
            nw = scalars + (("vec", "r", body[0][1], body[0][2]),)
            terms[nw] = terms[nw] + K if nw in terms else K
        return self._make(terms, lemmas)


def psi(form: DQForm) -> BlockForm:
    """``psi(sum_w q_w w) = sum_w psi(q_w) (x) w`` with ``psi(q) = sum_e q_e E_e``."""
    E = form.structure.psi_units
    terms = {w: sum((q[e] * E[e] for e in range(8) if q[e]), sympy.zeros(8, 8)) for w, q in form.terms.items()}
    return BlockForm(form.structure, {}, form.lemmas)._make(terms, {KRON_BILINEAR})


def psi_c(form: DQForm) -> BlockForm:
    """``psi^c(sum_w q_w w) = sum_w q_w (x) w``: the eight components stacked."""
    return BlockForm(form.structure, {}, form.lemmas)._make({w: Matrix(8, 1, list(q)) for w, q in form.terms.items()},
                                                           {KRON_BILINEAR})


class Reducer:
    """Builds the generic inputs of a reduction over one :class:`Structure`.

    >>> R = Reducer(Structure.from_conventions())
    >>> m, n = sympy.symbols("m n", positive=True, integer=True)
    >>> X = R.generic("X", m, n)
    >>> len(X.terms), X.shape
    (8, (m, n))
    """

    def __init__(self, structure: Structure | None = None):
        self.structure = structure or Structure.from_conventions()

    def generic(self, name: str, rows: Any, cols: Any) -> DQForm:
        """``X = sum_c u_c X_c``, every component an independent real matrix."""
        S = self.structure
        shape = (sympy.sympify(rows), sympy.sympify(cols))
        return DQForm(S, {(("L", name, c, False),): S.unit(c) for c in range(8)}, shape, {name: shape})

    def part(self, name: str, rows: Any, cols: Any, which: str) -> DQForm:
        """The quaternion matrix ``X_st`` (components 0..3) or ``X_I`` (components 4..7, on units 1, i, j, k)."""
        S = self.structure
        shift = {"st": 0, "dual": 4}[which]
        shape = (sympy.sympify(rows), sympy.sympify(cols))
        return DQForm(S, {(("L", name, c + shift, False),): S.unit(c) for c in range(4)}, shape, {name: shape})

    def scalar(self, name: str) -> DQForm:
        """A real scalar ``name`` (central)."""
        return DQForm(self.structure, {(("s", name),): self.structure.unit(0)}, None)

    def dual_number(self, name: str) -> DQForm:
        """The dual number ``name0 + name1 eps`` (central)."""
        S = self.structure
        return DQForm(S, {(("s", f"{name}0"),): S.unit(0), (("s", f"{name}1"),): S.unit(4)}, None)

    def constant(self, q: Vector) -> DQForm:
        """A constant dual quaternion (a scalar times the identity)."""
        return DQForm(self.structure, {(): tuple(q)}, None)


# --- comparing, and the result ------------------------------------------------------------------

@dataclass(frozen=True)
class ConstantIdentity:
    """One identity among constant matrices: the coefficient of ``word`` on both sides."""

    label: str
    word: str
    lhs: ImmutableMatrix
    rhs: ImmutableMatrix

    @property
    def holds(self) -> bool:
        return self.lhs.shape == self.rhs.shape and all(x == 0 for x in (self.lhs - self.rhs))

    @property
    def shape(self) -> str:
        return f"{self.lhs.shape[0]}x{self.lhs.shape[1]}"


def _coefficient(form: DQForm | BlockForm, word: Word) -> ImmutableMatrix | None:
    value = form.terms.get(word)
    if value is None:
        return None
    return ImmutableMatrix(8, 1, list(value)) if isinstance(form, DQForm) else ImmutableMatrix(value)


def compare(label: str, lhs: DQForm | BlockForm, rhs: DQForm | BlockForm) -> list[ConstantIdentity]:
    """The identities ``coefficient of w in lhs == coefficient of w in rhs``, one per word."""
    if type(lhs) is not type(rhs):
        raise TypeError("both sides must be DQForms or both BlockForms")
    out = []
    for w in sorted(set(lhs.terms) | set(rhs.terms), key=repr):
        a, b = _coefficient(lhs, w), _coefficient(rhs, w)
        if a is None:
            a = ImmutableMatrix.zeros(*b.shape)
        if b is None:
            b = ImmutableMatrix.zeros(*a.shape)
        out.append(ConstantIdentity(label, describe_word(w), a, b))
    return out


@dataclass(frozen=True)
class Reduction:
    """What a reduction verified: the constant identities, the cited lemmas, and a witness on failure."""

    statements: tuple[str, ...]
    identities: tuple[ConstantIdentity, ...]
    assumes: tuple[str, ...]
    basis: str = "the structure constants"
    structure: str = "dqverify.conventions"
    witness: dict | None = None
    #: the compared forms ``(label, lhs, rhs)``, kept to evaluate them at concrete sizes
    sides: tuple = field(default=(), repr=False, compare=False)

    @property
    def holds(self) -> bool:
        return all(i.holds for i in self.identities)

    @property
    def failures(self) -> list[ConstantIdentity]:
        return [i for i in self.identities if not i.holds]

    @property
    def count(self) -> int:
        return len(self.identities)

    @property
    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for i in self.identities:
            out[i.shape] = out.get(i.shape, 0) + 1
        def area(shape: str) -> int:
            rows, cols = shape.split("x")
            return int(rows) * int(cols)

        return dict(sorted(out.items(), key=lambda kv: (-area(kv[0]), kv[0])))

    def per_statement(self) -> dict[str, int]:
        out = {s: 0 for s in self.statements}
        for i in self.identities:
            out[i.label] = out.get(i.label, 0) + 1
        return out

    def describe_counts(self) -> str:
        def kind(shape: str) -> str:
            if shape == "1x1":
                return "constant scalars"
            return f"{shape} constant {'columns' if shape.endswith('x1') else 'matrices'}"

        parts = [f"{n} among {kind(shape)}" for shape, n in self.counts.items()]
        if len(parts) == 1:
            return f"{self.count} identities among {kind(next(iter(self.counts)))}"
        return f"{self.count} identities: " + ", ".join(parts)


def _evaluate_word(word: Word, values: Mapping[str, Sequence[Any]], scalars: Mapping[str, Any],
                   sizes: Mapping[Any, int]) -> Any:
    result: Any = sympy.S.One
    for f in word:
        result = result * _evaluate_factor(f, values, scalars, sizes)
    return result


def _as_matrix(x: Any) -> Matrix:
    return Matrix(x) if isinstance(x, sympy.MatrixBase) else Matrix([[x]])


def _size(expr: Any, sizes: Mapping[Any, int]) -> int:
    value = sympy.sympify(expr).subs(sizes)
    return int(value.subs({s: 1 for s in value.free_symbols}))


def _real_stp(A: Matrix, B: Matrix, kind: str) -> Matrix:
    n, p = A.shape[1], B.shape[0]
    t = sympy.ilcm(n, p)
    if kind == "left":
        return sympy.kronecker_product(A, sympy.eye(t // n)) * sympy.kronecker_product(B, sympy.eye(t // p))
    return sympy.kronecker_product(sympy.eye(t // n), A) * sympy.kronecker_product(sympy.eye(t // p), B)


def _evaluate_factor(f: Factor, values, scalars, sizes) -> Any:
    kind = f[0]
    if kind == "s":
        return sympy.sympify(scalars[f[1]])
    if kind == "L":
        M = Matrix(values[f[1]][f[2]])
        return M.T if f[3] else M
    if kind == "kron":
        sides = [sympy.eye(_size(s[1], sizes)) if _is_identity(s) else _as_matrix(_evaluate_word(s, values, scalars, sizes))
                 for s in f[1:]]
        return sympy.kronecker_product(*sides)
    if kind == "vec":
        M = Matrix(values[f[2]][f[3]])
        return (M if f[1] == "r" else M.T).reshape(M.rows * M.cols, 1)       # reshape is row-major
    if kind == "stp":
        mats = [_as_matrix(_evaluate_word(w, values, scalars, sizes)) for w in f[2]]
        out = mats[0]
        for M in mats[1:]:
            out = _real_stp(out, M, f[1])
        return out
    if kind == "tr":
        return _as_matrix(_evaluate_word(f[1], values, scalars, sizes)).trace()
    raise ValueError(f"unknown factor {f!r}")


def evaluate(form: DQForm | BlockForm, values: Mapping[str, Sequence[Any]], scalars: Mapping[str, Any] | None = None,
             sizes: Mapping[Any, int] | None = None) -> Any:
    """The value of a form at concrete inputs: 8 component matrices (DQForm) or one real matrix (BlockForm).

    ``values[name]`` holds the 8 real component matrices of an input; ``sizes`` maps the size
    symbols (those of ``I_k``) to integers (missing ones are 1).  Used to check a reduction's
    forms against the symbolic layer at small sizes, and to evaluate witnesses.
    """
    scalars = scalars or {}
    sizes = sizes or {}
    pieces = [(K, _evaluate_word(w, values, scalars, sizes)) for w, K in form.terms.items()]
    if isinstance(form, DQForm):
        if not pieces:
            return None
        out = []
        for e in range(8):
            total = None
            for q, value in pieces:
                if q[e]:
                    term = q[e] * value
                    total = term if total is None else total + term
            out.append(total)
        shape = next(_as_matrix(v).shape for _, v in pieces)
        return [sympy.zeros(*shape) if t is None else _as_matrix(t) for t in out]
    total = None
    for K, value in pieces:
        term = sympy.kronecker_product(Matrix(K), _as_matrix(value))
        total = term if total is None else total + term
    return total


def _input_names(forms: Iterable[DQForm | BlockForm]) -> tuple[list[str], list[str]]:
    names: set = set()
    scal: set = set()
    for form in forms:
        for w in form.terms:
            names |= {n for n, _ in _letters(w)}
            scal |= set(_scalar_names(w))
    return sorted(names), sorted(scal)


def _witness(lhs, rhs, word: Word, label: str) -> dict | None:
    """A concrete instance with every size 1 where the two sides differ (or ``None``)."""
    names, scal = _input_names((lhs, rhs))
    chosen = {}
    for n, c in _letters(word):
        chosen.setdefault(n, set()).add(c)
    attempts = [({n: [1 if c in chosen.get(n, ()) else 0 for c in range(8)] for n in names},
                 {s: 1 for s in scal})]
    rng = random.Random(f"dqverify.reduction|{label}|{describe_word(word)}")
    for _ in range(12):
        attempts.append(({n: [rng.randint(-2, 2) for _ in range(8)] for n in names},
                         {s: rng.randint(-2, 2) for s in scal}))
    for components, scalar_values in attempts:
        values = {n: [Matrix([[x]]) for x in comps] for n, comps in components.items()}
        a, b = evaluate(lhs, values, scalar_values), evaluate(rhs, values, scalar_values)
        a_flat = [x for m in a for x in m] if isinstance(a, list) else list(a) if a is not None else None
        b_flat = [x for m in b for x in m] if isinstance(b, list) else list(b) if b is not None else None
        if a_flat is None:
            a_flat = [0] * len(b_flat)
        if b_flat is None:
            b_flat = [0] * len(a_flat)
        if any(x - y != 0 for x, y in zip(a_flat, b_flat)):
            return {"sizes": "every size parameter 1",
                    "inputs": {n: {COMPONENTS[c]: x for c, x in enumerate(comps) if x}
                               for n, comps in components.items() if any(comps)},
                    "scalars": dict(scalar_values),
                    "lhs": [str(x) for x in a_flat], "rhs": [str(x) for x in b_flat],
                    "note": "1 x 1 inputs given by their nonzero components; the two sides evaluated with the "
                            "reduction's own forms (dual quaternions as 8 components, block matrices as entries)"}
    return None


def reduce_sides(sides: Sequence[tuple[str, Any, Any]], structure: Structure, basis: str = "the structure constants",
                 extra_assumptions: Iterable[str] = ()) -> Reduction:
    """Compare each ``(label, lhs form, rhs form)`` word by word; collect the cited lemmas and a witness."""
    identities: list[ConstantIdentity] = []
    lemmas: set = set(extra_assumptions)
    witness = None
    for label, lhs, rhs in sides:
        found = compare(label, lhs, rhs)
        identities += found
        lemmas |= set(lhs.lemmas) | set(rhs.lemmas)
        if witness is None and any(not i.holds for i in found):
            for w in sorted(set(lhs.terms) | set(rhs.terms), key=repr):
                a, b = _coefficient(lhs, w), _coefficient(rhs, w)
                if a is None or b is None or a != b:
                    witness = _witness(lhs, rhs, w, label)
                    if witness is not None:
                        witness = {"identity": label, "word": describe_word(w), **witness}
                        break
    return Reduction(tuple(label for label, _, _ in sides), tuple(identities), _ordered(lemmas), basis,
                     structure.name, witness, tuple(sides))


# --- the catalogue: paper axyb, Sections 2 and 3 -------------------------------------------------

def _sizes(names: str):
    return sympy.symbols(names, positive=True, integer=True)


def definition_21(S: Structure) -> Reduction:
    """psi^c(X) is the first block column of psi(X): ``E_c e_1 = e_c`` (8 identities among 8 x 1 columns)."""
    m, n = _sizes("m n")
    X = Reducer(S).generic("X", m, n)
    first = Matrix(8, 1, list(S.unit(0)))
    return reduce_sides([("psi^c(X) = first block column of psi(X)", psi_c(X), psi(X).rmul(first))], S)


def theorem_22(S: Structure) -> Reduction:
    """Theorem 2.2: psi and psi^c are linear and multiplicative, for every m, n, p.

    >>> r = theorem_22(Structure.from_conventions())
    >>> r.per_statement()["psi(XZ) = psi(X) psi(Z)"], r.per_statement()["psi^c(XZ) = psi(X) psi^c(Z)"]
    (64, 64)
    """
    m, n, p = _sizes("m n p")
    R = Reducer(S)
    X, Y, Z = R.generic("X", m, n), R.generic("Y", m, n), R.generic("Z", n, p)
    lam = R.scalar("lambda")
    return reduce_sides([
        ("psi(X + Y) = psi(X) + psi(Y)", psi(X + Y), psi(X) + psi(Y)),
        ("psi(lambda X) = lambda psi(X)", psi(lam @ X), psi(X).scaled("lambda")),
        ("psi(XZ) = psi(X) psi(Z)", psi(X @ Z), psi(X) @ psi(Z)),
        ("psi^c(X + Y) = psi^c(X) + psi^c(Y)", psi_c(X + Y), psi_c(X) + psi_c(Y)),
        ("psi^c(lambda X) = lambda psi^c(X)", psi_c(lam @ X), psi_c(X).scaled("lambda")),
        ("psi^c(XZ) = psi(X) psi^c(Z)", psi_c(X @ Z), psi(X) @ psi_c(Z)),
    ], S)


def theorem_23(S: Structure) -> Reduction:
    """Theorem 2.3: ``||X||_{F^R}^2 = Re tr(X_st X_st^H) + Re tr(X_I X_I^H) = ||psi^c(X)||_F^2``."""
    m, n = _sizes("m n")
    R = Reducer(S)
    st, du = R.part("X", m, n, "st"), R.part("X", m, n, "dual")
    lhs = (st @ st.H()).real_trace() + (du @ du.H()).real_trace()
    column = psi_c(R.generic("X", m, n))
    rhs = (column.T @ column).trace()
    return reduce_sides([("||X||_{F^R}^2 = ||psi^c(X)||_F^2", lhs, rhs)], S)


def definition_24(S: Structure) -> Reduction:
    """Definition 2.4: when n = p both STPs are the ordinary product (``t = n``, ``A (x) I_1 = A``)."""
    m, n, q = _sizes("m n q")
    R = Reducer(S)
    A, B = R.generic("A", m, n), R.generic("B", n, q)
    return reduce_sides([("left STP = product when n = p", A.stp_left(B), A @ B),
                         ("right STP = product when n = p", A.stp_right(B), A @ B)], S)


def lemma_25(S: Structure, part: str) -> Reduction:
    """Lemma 2.5 (a), (b), (c) for the left and the right STP, reduced to the real STP's rules.

    (b) needs ``u_a (u_b u_c) = (u_a u_b) u_c`` (512 identities per STP), (c) needs
    ``conj(u_a u_b) = conj(u_b) conj(u_a)`` (64 per STP).
    """
    R = Reducer(S)
    A, B, C = R.generic("A", 1, 1), R.generic("B", 1, 1), R.generic("C", 1, 1)
    sides = []
    for kind in ("left", "right"):
        def stp(P, Q, kind=kind):
            return P.stp_opaque(Q, kind)

        if part == "a":
            a, b = R.dual_number("a"), R.dual_number("b")
            sides.append((f"{kind}: A(aB + bC) = aAB + bAC", stp(A, a @ B + b @ C), a @ stp(A, B) + b @ stp(A, C)))
            sides.append((f"{kind}: (aA + bB)C = aAC + bBC", stp(a @ A + b @ B, C), a @ stp(A, C) + b @ stp(B, C)))
        elif part == "b":
            sides.append((f"{kind}: A(BC) = (AB)C", stp(A, stp(B, C)), stp(stp(A, B), C)))
        elif part == "c":
            sides.append((f"{kind}: (AB)^H = B^H A^H", stp(A, B).H(), stp(B.H(), A.H())))
        else:
            raise ValueError("part is 'a', 'b' or 'c'")
    return reduce_sides(sides, S)


def lemma_27(S: Structure) -> Reduction:
    """Lemma 2.7: ``V_r(AX) = A |x V_r(X)`` and ``V_c(AX) = A x| V_c(X)`` for every m, n, p."""
    m, n, p = _sizes("m n p")
    R = Reducer(S)
    A, X = R.generic("A", m, n), R.generic("X", n, p)
    return reduce_sides([("V_r(AX) = A |x V_r(X)", (A @ X).V_r("X"), A.stp_left(X.V_r("X"))),
                         ("V_c(AX) = A x| V_c(X)", (A @ X).V_c("X"), A.stp_right(X.V_c("X")))], S)


def lemma_28(S: Structure) -> Reduction:
    """Lemma 2.8: ``V_c(conj(YB)) = B^H |x V_c(conj Y)``, ``V_r(conj(YB)) = B^H x| V_r(conj Y)``."""
    m, n, q = _sizes("m n q")
    R = Reducer(S)
    B, Y = R.generic("B", m, n), R.generic("Y", q, m)
    YB = (Y @ B).conjugate()
    return reduce_sides([
        ("V_c(conj(YB)) = B^H |x V_c(conj Y)", YB.V_c("Y"), B.H().stp_left(Y.conjugate().V_c("Y"))),
        ("V_r(conj(YB)) = B^H x| V_r(conj Y)", YB.V_r("Y"), B.H().stp_right(Y.conjugate().V_r("Y"))),
    ], S)


def definition_33(S: Structure) -> Reduction:
    """Definition 3.3 as used: ``V_r(psi^c(X)) = psi^c(V_r(X))`` (8 identities)."""
    m, n = _sizes("m n")
    X = Reducer(S).generic("X", m, n)
    return reduce_sides([("V_r(psi^c(X)) = psi^c(V_r(X))", psi_c(X).vec_r(), psi_c(X.V_r("X")))], S)


def conjugation_signs(S: Structure, signs: Sequence[int] | None = None) -> Reduction:
    """``psi^c(conj X) = N psi^c(X)`` with ``N = diag(signs) (x) I`` (default: the conjugation signs).

    >>> conjugation_signs(Structure.from_conventions()).holds
    True
    >>> conjugation_signs(Structure.from_conventions(), N1_PRINTED_SIGNS).holds     # axyb's printed N1
    False
    """
    m, n = _sizes("m n")
    X = Reducer(S).generic("X", m, n)
    signs = S.conjugation if signs is None else tuple(signs)
    return reduce_sides([(f"psi^c(conj X) = diag{tuple(signs)} psi^c(X)", psi_c(X.conjugate()),
                          psi_c(X).lmul(S.sign_matrix(signs)))], S)


def theorem_35(S: Structure, form: str = "corrected") -> Reduction:
    """Theorem 3.5: ``[U V](psi^c V_r X; psi^c V_r Y) = psi^c(V_r(AX - YB))`` for every m, n, p.

    ``U = psi(A (x) I_p)``, ``V = -N1 psi(I_m (x) B^H) N2``.  With the corrected ``N1 = N2`` (the
    conjugation signs) this holds; with the printed signs it fails.

    >>> S = Structure.from_conventions()
    >>> theorem_35(S, "corrected").holds, theorem_35(S, "printed").holds
    (True, False)
    >>> theorem_35(S, "printed").witness["inputs"]
    {'B': {'st.i': 1}, 'Y': {'I.1': 1}}
    """
    if form == "printed":
        n1, n2 = N1_PRINTED_SIGNS, N2_PRINTED_SIGNS
    elif form == "corrected":
        n1 = n2 = S.conjugation
    else:
        raise ValueError("form must be 'printed' or 'corrected'")
    m, n, p = _sizes("m n p")
    R = Reducer(S)
    A, B = R.generic("A", m, n), R.generic("B", n, p)
    X, Y = R.generic("X", n, p), R.generic("Y", m, n)
    U = psi(A.kron_identity_right(p))
    V = -(psi(B.H().kron_identity_left(m)).rmul(S.sign_matrix(n2)).lmul(S.sign_matrix(n1)))
    lhs = U @ psi_c(X.V_r("X")) + V @ psi_c(Y.V_r("Y"))
    rhs = psi_c((A @ X - Y @ B).V_r(("X", "Y")))
    return reduce_sides([(f"[U V](psi^c V_r X; psi^c V_r Y) = psi^c(V_r(AX - YB)) [{form} N1, N2]", lhs, rhs)], S)


# --- index patterns: the H-representations (Definition 3.1, Lemma 3.2, Theorem 3.4) -------------

def order_types(k: int) -> list[tuple[int, ...]]:
    """One representative of each order type (weak order) of ``k`` indices, values ``0..b-1``.

    >>> len(order_types(2)), len(order_types(3)), len(order_types(4))
    (3, 13, 75)
    """
    return [t for t in itertools.product(range(k), repeat=k) if set(t) == set(range(max(t) + 1))]


def symmetric_basis_entry(u: int, v: int, i: int, j: int) -> int:
    """Entry (i, j) of ``P_uv`` (Lemma 3.2): ones at (u, v) and (v, u)."""
    return int((i, j) == (u, v) or (i, j) == (v, u))


def antisymmetric_basis_entry(u: int, v: int, i: int, j: int) -> int:
    """Entry (i, j) of ``Q_uv`` (Lemma 3.2): ``q_uv = 1``, ``q_vu = -1``."""
    return int((i, j) == (u, v)) - int((i, j) == (v, u))


def symmetric_coordinate(i: int, j: int, u: int, v: int) -> int:
    """Coefficient of the parameter ``x_uv`` (u <= v) in entry (i, j) of a generic symmetric matrix."""
    return int((min(i, j), max(i, j)) == (u, v))


def antisymmetric_coordinate(i: int, j: int, u: int, v: int) -> int:
    """Coefficient of ``x_uv`` (u < v) in entry (i, j) of a generic antisymmetric matrix."""
    if i == j:
        return 0
    return (1 if i < j else -1) * int((min(i, j), max(i, j)) == (u, v))


def _one_based(t: Sequence[int]) -> tuple[int, ...]:
    return tuple(x + 1 for x in t)


def h_representation(kinds: Sequence[str] = ("symmetric", "antisymmetric"), uniqueness: bool = False,
                     basis_entry: Mapping[str, Callable] | None = None) -> Reduction:
    """Lemma 3.2 (and Definition 3.1's uniqueness) for every n, by the order types of the indices.

    Row (i, j) of ``H X~`` is ``sum_{u <= v} P_uv[i, j] x_uv``, and entry (i, j) of the generic
    symmetric ``X`` is ``sum_{u <= v} [(u, v) = (min, max)] x_uv``: the identity holds for every
    n iff the coefficients agree for every (i, j, u, v), and each coefficient depends only on the
    order type of (i, j, u, v).  ``uniqueness`` adds ``L H = I`` for the row selection ``L`` of
    the pairs u <= v (u < v), so H has full column rank and ``X~`` is unique.

    >>> r = h_representation(uniqueness=True)
    >>> r.holds, r.per_statement()
    (True, {'symmetric: V_r(X) = H1 X~': 44, 'antisymmetric: V_r(X) = H2 X~': 31, 'symmetric: L1 H1 = I': 26, 'antisymmetric: L2 H2 = I': 13})
    >>> wrong = {"symmetric": lambda u, v, i, j: int((i, j) == (u, v))}   # forgets (v, u)
    >>> h_representation(("symmetric",), basis_entry=wrong).holds
    False
    """
    entries = {"symmetric": symmetric_basis_entry, "antisymmetric": antisymmetric_basis_entry}
    entries.update(basis_entry or {})
    coordinates = {"symmetric": symmetric_coordinate, "antisymmetric": antisymmetric_coordinate}
    names = {"symmetric": "H1", "antisymmetric": "H2"}
    identities: list[ConstantIdentity] = []
    statements: list[str] = []
    witness = None
    for kind in kinds:
        label = f"{kind}: V_r(X) = {names[kind]} X~"
        statements.append(label)
        for i, j, u, v in order_types(4):
            if not (u <= v if kind == "symmetric" else u < v):
                continue
            want, got = coordinates[kind](i, j, u, v), entries[kind](u, v, i, j)
            ident = ConstantIdentity(label, f"(i, j, u, v) of order type {_one_based((i, j, u, v))}",
                                     ImmutableMatrix([[want]]), ImmutableMatrix([[got]]))
            identities.append(ident)
            if witness is None and not ident.holds:
                witness = {"identity": label, "n": max(i, j, u, v) + 1, "X": f"x_{u + 1}{v + 1} = 1, other parameters 0",
                           "row": f"V_r row of entry ({i + 1}, {j + 1})", "V_r(X) entry": want,
                           f"({names[kind]} X~) entry": got}
    if uniqueness:
        for kind in kinds:
            label = f"{kind}: L{names[kind][1]} {names[kind]} = I"
            statements.append(label)
            for u, v, u2, v2 in order_types(4):
                strict = kind == "antisymmetric"
                if not ((u < v and u2 < v2) if strict else (u <= v and u2 <= v2)):
                    continue
                want, got = int((u, v) == (u2, v2)), entries[kind](u2, v2, u, v)
                ident = ConstantIdentity(label, f"(u, v, u', v') of order type {_one_based((u, v, u2, v2))}",
                                         ImmutableMatrix([[want]]), ImmutableMatrix([[got]]))
                identities.append(ident)
                if witness is None and not ident.holds:
                    witness = {"identity": label, "n": max(u, v, u2, v2) + 1,
                               "entry": f"row ({u + 1}, {v + 1}) of V_r, column ({u2 + 1}, {v2 + 1}) of {names[kind]}",
                               "expected": want, "found": got}
    return Reduction(tuple(statements), tuple(identities), (COEFFICIENTS, ORDER_TYPES),
                     "the order types of the indices", "the bases of axyb Lemma 3.2", witness)


def theorem_34(S: Structure, blocks: Sequence[int] = H_D_BLOCKS) -> Reduction:
    """Theorem 3.4 for every n: Hermitian X has ``X_c^T = s_c X_c`` with ``conj(u_c) = s_c u_c``, so
    ``psi^c(V_r(X)) = [V_r(X_c)]_c`` is ``H_D X^`` iff block c of ``H_D`` is H1 exactly when ``s_c = +1``
    (8 identities), and Lemma 3.2 holds (order types).

    >>> theorem_34(Structure.from_conventions()).holds
    True
    >>> theorem_34(Structure.from_conventions(), (1, 2, 2, 2, 2, 2, 2, 2)).failures[0].word
    'X[I.1]^T'
    """
    n = _sizes("n")
    X = Reducer(S).generic("X", n, n)
    XH = X.H()
    identities = []
    label = "Hermitian X: block c of H_D matches the symmetry of X_c (X^H = X gives X_c^T = s_c X_c)"
    for c in range(8):
        word = (("L", "X", c, True),)
        coefficient = ImmutableMatrix(8, 1, list(XH.terms.get(word, S.zero)))
        expected = (1 if blocks[c] == 1 else -1) * ImmutableMatrix(8, 1, list(S.unit(c)))
        identities.append(ConstantIdentity(label, describe_word(word), coefficient, expected))
    stack = reduce_sides([("psi^c(V_r(X)) = [V_r(X_1); ...; V_r(X_8)]", psi_c(X.V_r("X")),
                           BlockForm(S, {(("vec", "r", "X", c),): Matrix(8, 1, list(S.unit(c))) for c in range(8)}))], S)
    lemma = h_representation()
    witness = None
    bad = [i for i in identities if not i.holds]
    if bad:
        c = next(c for c in range(8) if not identities[c].holds)
        witness = {"identity": label, "n": 2, "component": COMPONENTS[c],
                   "X": f"X = u_{COMPONENTS[c]} (x) M with M {'symmetric' if S.conjugation[c] == 1 else 'antisymmetric'} "
                        f"(X is Hermitian), e.g. M = [[0, 1], [{S.conjugation[c]}, 0]]",
                   "block used by H_D": f"H{blocks[c]}"}
    witness = witness or stack.witness or lemma.witness
    return Reduction((label, *stack.statements, *lemma.statements), (*identities, *stack.identities, *lemma.identities),
                     _ordered({*stack.assumes, *lemma.assumes, TRANSPOSE_RULES}),
                     "the structure constants and the order types of the indices", S.name, witness)


# --- paper dqsys, Section 2 ----------------------------------------------------------------------

def conjugate_transpose_rules(S: Structure) -> Reduction:
    """dqsys Definition 2.1: ``(A^*)^* = A``, ``(AB)^* = B^* A^*``, ``A^* = A_0^* + A_1^* eps`` for every size."""
    m, n, p = _sizes("m n p")
    R = Reducer(S)
    A, B = R.generic("A", m, n), R.generic("B", n, p)
    eps = R.constant(S.unit(4))
    parts = R.part("A", m, n, "st").H(S.conjugation_q) + R.part("A", m, n, "dual").H(S.conjugation_q) @ eps
    return reduce_sides([("(d*)* = d", A.H().H(), A), ("(AB)* = B* A*", (A @ B).H(), B.H() @ A.H()),
                         ("d* = d0* + d1* eps", A.H(), parts)], S)


def eta_split(S: Structure) -> Reduction:
    """dqsys Definition 2.2: ``-eta A^* eta = A_0^{eta*} + A_1^{eta*} eps`` for each eta, every size."""
    m, n = _sizes("m n")
    R = Reducer(S)
    A = R.generic("A", m, n)
    eps = R.constant(S.unit(4))
    sides = []
    for eta in ETA_UNITS:
        parts = R.part("A", m, n, "st").eta_conjugate(eta, S.conjugation_q) \
            + R.part("A", m, n, "dual").eta_conjugate(eta, S.conjugation_q) @ eps
        sides.append((f"-{eta} A* {eta} = A0^{eta}* + A1^{eta}* eps", A.eta_conjugate(eta), parts))
    return reduce_sides(sides, S)


def eta_rules(S: Structure) -> Reduction:
    """dqsys Proposition 2.2 (1)-(3) for each eta and every size."""
    m, n, p = _sizes("m n p")
    R = Reducer(S)
    A, B_same, B = R.generic("A", m, n), R.generic("B", m, n), R.generic("B", n, p)   # B is m x n in (1)
    sides = []
    for eta in ETA_UNITS:
        sides.append((f"(1) (A+B)^{eta}* = A^{eta}* + B^{eta}*", (A + B_same).eta_conjugate(eta),
                      A.eta_conjugate(eta) + B_same.eta_conjugate(eta)))
        sides.append((f"(2) (AB)^{eta}* = B^{eta}* A^{eta}*", (A @ B).eta_conjugate(eta),
                      B.eta_conjugate(eta) @ A.eta_conjugate(eta)))
        sides.append((f"(3) (A^{eta}*)^{eta}* = A", A.eta_conjugate(eta).eta_conjugate(eta), A))
    return reduce_sides(sides, S)
