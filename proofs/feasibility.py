"""Linear feasibility with certificates checked in exact arithmetic.

A problem is the polyhedron ``P = {z in Q^n : A z <= b, lower <= z <= upper}`` with exact
rational data (``lower``/``upper`` may be ``None``: unbounded).  HiGHS (through
``scipy.optimize.linprog``) only *finds* candidates; every answer returned here has been
verified in exact rational arithmetic (python-flint ``fmpq``), so a float solver's error can
make a question *undecided*, never wrongly decided.

Certificates (each verified by :meth:`verify`):

* :class:`FeasiblePoint` ``z``: ``lower <= z <= upper`` and ``A z <= b``, checked exactly.
* :class:`FarkasCertificate` ``y >= 0`` (one weight per row of ``A``): with ``g = A^T y``,
  ``min_{lower <= z <= upper} g^T z > y^T b``.  Then ``P`` is empty, because every ``z`` in
  ``P`` has ``g^T z = y^T A z <= y^T b`` (Farkas' lemma, in its form with bounds).
* :class:`UpperBound` for ``max_{z in P} c^T z``: any ``y >= 0`` gives
  ``c^T z = y^T A z + (c - A^T y)^T z <= y^T b + max_{box} (c - A^T y)^T z`` on ``P``
  (weak duality with the bounds kept as bounds), so ``value`` is a rigorous upper bound.

>>> from fractions import Fraction as F
>>> square = LinearProblem.from_rows([[1, 1]], [1], lower=[0, 0], upper=[1, 1])
>>> answer = decide(square)                       # x + y <= 1 inside the unit square
>>> answer.status, answer.certificate.verify(square)
('feasible', True)
>>> empty = LinearProblem.from_rows([[1, 1]], [F(-1, 2)], lower=[0, 0], upper=[1, 1])
>>> answer = decide(empty)                        # x + y <= -1/2 cannot hold for x, y >= 0
>>> answer.status, answer.certificate.verify(empty), answer.certificate.gap > 0
('infeasible', True, True)
>>> bound = upper_bound(square, [2, 1])           # max 2x + y subject to x + y <= 1: 2
>>> bound.value >= 2, bound.value - 2 < F(1, 10**9), bound.verify(square)
(True, True, True)
"""
from __future__ import annotations

import importlib
import os
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Sequence

import flint
import numpy as np


def _preload_solver() -> None:
    """Import the LP solver before a fork, so that forked children (one per claim, many per mutant run)
    inherit it instead of each paying for ``import scipy.optimize`` (about 0.5 s)."""
    importlib.import_module("scipy.optimize")


if hasattr(os, "register_at_fork"):
    # logging (which scipy imports) registers fork handlers of its own when first imported; importing it
    # inside a fork hook would release a lock it never took, so it is imported here, outside any fork
    importlib.import_module("logging")
    os.register_at_fork(before=_preload_solver)

__all__ = ["LinearProblem", "FeasiblePoint", "FarkasCertificate", "UpperBound", "Answer", "decide",
           "upper_bound", "lower_bound", "to_fraction"]


def to_fraction(value: Any) -> Fraction:
    """An exact Fraction from an int, Fraction, fmpq, exact decimal string, or a float (its exact value)."""
    if isinstance(value, Fraction):
        return value
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return Fraction(int(value))
    if isinstance(value, flint.fmpq):
        return Fraction(int(value.p), int(value.q))
    if isinstance(value, flint.fmpz):
        return Fraction(int(value))
    if isinstance(value, (float, np.floating)):
        if not np.isfinite(value):
            raise ValueError(f"not a finite number: {value!r}")
        return Fraction(float(value))
    if isinstance(value, str):
        return Fraction(value)
    raise TypeError(f"cannot read {value!r} as an exact rational")


def _fmpq(value: Any) -> flint.fmpq:
    f = to_fraction(value)
    return flint.fmpq(f.numerator, f.denominator)


def _fraction(value: flint.fmpq) -> Fraction:
    return Fraction(int(value.p), int(value.q))


@dataclass(frozen=True)
class LinearProblem:
    """``{z : A z <= b, lower <= z <= upper}`` over Q.

    ``A`` is held as a python-flint ``fmpq_mat`` (exact) together with its float64 copy (for
    the LP solver only); :meth:`with_rhs` and :meth:`with_bounds` share both, so many problems
    with one constraint matrix (the mutants of an example, the entries of a threshold scan)
    build it once.
    """

    A: flint.fmpq_mat
    b: tuple[Fraction, ...]
    lower: tuple[Fraction | None, ...]
    upper: tuple[Fraction | None, ...]
    A_float: np.ndarray = field(repr=False, compare=False, default=None)
    row_names: tuple[str, ...] = field(default=(), compare=False)
    names: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        rows, cols = self.A.nrows(), self.A.ncols()
        if len(self.b) != rows:
            raise ValueError(f"A has {rows} rows but b has {len(self.b)} entries")
        if len(self.lower) != cols or len(self.upper) != cols:
            raise ValueError(f"A has {cols} columns; bounds have {len(self.lower)} and {len(self.upper)} entries")
        for lo, hi in zip(self.lower, self.upper):
            if lo is not None and hi is not None and lo > hi:
                raise ValueError(f"empty bound interval [{lo}, {hi}]")
        if self.A_float is None:
            object.__setattr__(self, "A_float", _float_matrix(self.A))
        object.__setattr__(self, "_b", flint.fmpq_mat(rows, 1, [_fmpq(v) for v in self.b]))
        object.__setattr__(self, "_lower", [None if v is None else _fmpq(v) for v in self.lower])
        object.__setattr__(self, "_upper", [None if v is None else _fmpq(v) for v in self.upper])
        object.__setattr__(self, "_b_float", np.array([float(v) for v in self.b]))
        object.__setattr__(self, "_lower_float", [None if v is None else float(v) for v in self.lower])
        object.__setattr__(self, "_upper_float", [None if v is None else float(v) for v in self.upper])

    @classmethod
    def from_rows(cls, A: Sequence[Sequence[Any]], b: Sequence[Any], lower: Sequence[Any] | None = None,
                  upper: Sequence[Any] | None = None, names: Sequence[str] = (),
                  row_names: Sequence[str] = ()) -> "LinearProblem":
        """From nested rows of exact numbers (ints, Fractions, fmpq, decimal strings)."""
        rows = [list(r) for r in A]
        cols = len(rows[0]) if rows else (len(lower) if lower is not None else 0)
        if any(len(r) != cols for r in rows):
            raise ValueError("the rows of A differ in length")
        matrix = flint.fmpq_mat(len(rows), cols, [_fmpq(v) for r in rows for v in r])
        bound = (lambda vs: tuple(None if v is None else to_fraction(v) for v in vs))
        return cls(matrix, tuple(to_fraction(v) for v in b),
                   bound(lower if lower is not None else [None] * cols),
                   bound(upper if upper is not None else [None] * cols),
                   names=tuple(names), row_names=tuple(row_names))

    @classmethod
    def from_integers(cls, numerators: np.ndarray, denominator: int, b: Sequence[Any], lower: Sequence[Any],
                      upper: Sequence[Any], names: Sequence[str] = (), row_names: Sequence[str] = ()) -> "LinearProblem":
        """``A = numerators / denominator`` (an integer array): the fast way to build a large exact matrix."""
        rows, cols = numerators.shape
        integer = flint.fmpz_mat(rows, cols, [int(v) for v in numerators.ravel()])
        matrix = flint.fmpq_mat(integer) / flint.fmpq(int(denominator))
        bound = (lambda vs: tuple(None if v is None else to_fraction(v) for v in vs))
        return cls(matrix, tuple(to_fraction(v) for v in b), bound(lower), bound(upper),
                   np.asarray(numerators, dtype=float) / float(denominator), tuple(row_names), tuple(names))

    @property
    def shape(self) -> tuple[int, int]:
        return self.A.nrows(), self.A.ncols()

    def replace(self, b: Sequence[Any] | None = None, lower: Sequence[Any] | None = None,
                upper: Sequence[Any] | None = None) -> "LinearProblem":
        """The same constraint matrix with another right-hand side and/or other bounds."""
        cast = (lambda vs: tuple(None if v is None else to_fraction(v) for v in vs))
        return LinearProblem(self.A, self.b if b is None else tuple(to_fraction(v) for v in b),
                             self.lower if lower is None else cast(lower), self.upper if upper is None else cast(upper),
                             self.A_float, self.row_names, self.names)

    def with_rhs(self, b: Sequence[Any]) -> "LinearProblem":
        """The same constraint matrix with another right-hand side."""
        return LinearProblem(self.A, tuple(to_fraction(v) for v in b), self.lower, self.upper, self.A_float,
                             self.row_names, self.names)

    def with_bounds(self, lower: Sequence[Any], upper: Sequence[Any]) -> "LinearProblem":
        """The same constraint matrix and right-hand side with other variable bounds."""
        cast = (lambda vs: tuple(None if v is None else to_fraction(v) for v in vs))
        return LinearProblem(self.A, self.b, cast(lower), cast(upper), self.A_float, self.row_names, self.names)


def _float_matrix(A: flint.fmpq_mat) -> np.ndarray:
    rows, cols = A.nrows(), A.ncols()
    out = np.empty((rows, cols))
    entries = A.entries()
    for k, value in enumerate(entries):
        out[k // cols, k % cols] = float(int(value.p)) / float(int(value.q)) if value != 0 else 0.0
    return out


def _column(values: Sequence[Fraction]) -> flint.fmpq_mat:
    return flint.fmpq_mat(len(values), 1, [_fmpq(v) for v in values])


def _row(y: Sequence[Any]) -> flint.fmpq_mat:
    return flint.fmpq_mat(1, len(y), [_fmpq(v) for v in y])


def _row_times_matrix(y: Sequence[Any], A: flint.fmpq_mat) -> list[flint.fmpq]:
    """``y^T A`` exactly."""
    product = _row(y) * A
    return product.entries()


def _dot_b(y: Sequence[Any], problem: "LinearProblem") -> flint.fmpq:
    """``y^T b`` exactly."""
    if not len(y):
        return flint.fmpq(0)
    return (_row(y) * problem._b)[0, 0]


def _box_min(g: Sequence[Any], lower, upper) -> flint.fmpq | None:
    """``min_{lower <= z <= upper} g^T z`` exactly (fmpq bounds); ``None`` when it is minus infinity."""
    total = flint.fmpq(0)
    for gj, lo, hi in zip(g, lower, upper):
        if gj > 0:
            if lo is None:
                return None
            total += gj * lo
        elif gj < 0:
            if hi is None:
                return None
            total += gj * hi
    return total


@dataclass(frozen=True)
class FeasiblePoint:
    """A point of the polyhedron; ``slack`` is ``min_r (b - A z)_r`` (exact, >= 0 when valid)."""

    z: tuple[Fraction, ...]
    slack: Fraction | None = None

    def verify(self, problem: LinearProblem) -> bool:
        """Exactly: ``lower <= z <= upper`` and ``A z <= b``."""
        if len(self.z) != problem.shape[1]:
            return False
        for value, lo, hi in zip(self.z, problem.lower, problem.upper):
            if (lo is not None and value < lo) or (hi is not None and value > hi):
                return False
        if problem.shape[0] == 0:
            return True
        product = problem.A * _column(self.z)
        return all(product[r, 0] <= problem._b[r, 0] for r in range(problem.shape[0]))

    def as_record(self, names: Sequence[str] = ()) -> dict:
        labels = names or [f"z{j}" for j in range(len(self.z))]
        return {"kind": "feasible point", "z": {label: str(v) for label, v in zip(labels, self.z)},
                "least_slack": None if self.slack is None else str(self.slack)}


@dataclass(frozen=True)
class FarkasCertificate:
    """Row weights ``y >= 0`` proving emptiness; ``gap = min_box (A^T y)^T z - y^T b > 0``."""

    y: tuple[Fraction, ...]
    gap: Fraction

    def verify(self, problem: LinearProblem) -> bool:
        """Exactly: ``y >= 0`` and ``min_{box} (A^T y)^T z > y^T b`` (recomputed, not trusted)."""
        if len(self.y) != problem.shape[0] or any(v < 0 for v in self.y):
            return False
        low = _box_min(_row_times_matrix(self.y, problem.A), problem._lower, problem._upper)
        if low is None:
            return False
        gap = low - _dot_b(self.y, problem)
        return gap > 0 and gap == _fmpq(self.gap)

    def as_record(self, row_names: Sequence[str] = ()) -> dict:
        labels = row_names or [f"row{r}" for r in range(len(self.y))]
        return {"kind": "Farkas certificate of infeasibility",
                "rule": "y >= 0 and min over the bounds of (A^T y)^T z exceeds y^T b, so A z <= b has no solution",
                "gap": str(self.gap), "support": len([v for v in self.y if v]),
                "y": {label: str(v) for label, v in zip(labels, self.y) if v}}


@dataclass(frozen=True)
class UpperBound:
    """``max_{z in P} c^T z <= value`` (exact), from the row weights ``y``; ``attained`` is the
    LP optimum in float64 (a point of ``P`` reaches about that value; not certified)."""

    c: tuple[Fraction, ...]
    y: tuple[Fraction, ...]
    value: Fraction
    attained: float

    def verify(self, problem: LinearProblem) -> bool:
        if len(self.y) != problem.shape[0] or any(v < 0 for v in self.y):
            return False
        g = _row_times_matrix(self.y, problem.A) if problem.shape[0] else [flint.fmpq(0)] * problem.shape[1]
        residual = [gj - _fmpq(cj) for cj, gj in zip(self.c, g)]          # max (c - g)^T z = -min (g - c)^T z
        low = _box_min(residual, problem._lower, problem._upper)
        if low is None:
            return False
        return _dot_b(self.y, problem) - low == _fmpq(self.value)


@dataclass(frozen=True)
class Answer:
    """``status`` is ``feasible``, ``infeasible`` or ``undecided``; the certificate is verified."""

    status: str
    certificate: FeasiblePoint | FarkasCertificate | None
    lp_margin: float | None = None
    note: str = ""


# --- the float side: HiGHS finds candidates ----------------------------------------------------

@dataclass(frozen=True)
class _Scaled:
    """``z ~ center + width * u`` with ``u`` in [-1, 1] where both bounds are finite (floats: the LP
    only proposes); rows ``A' = A diag(width) / norm``, ``b' = (b - A center) / norm``."""

    A: np.ndarray
    b: np.ndarray
    norms: np.ndarray
    bounds: list[tuple[float | None, float | None]]


def _scaled(problem: LinearProblem) -> _Scaled:
    center, width, bounds = [], [], []
    for lo, hi in zip(problem._lower_float, problem._upper_float):
        if lo is not None and hi is not None:
            center.append((lo + hi) / 2)
            width.append((hi - lo) / 2 if hi > lo else 1.0)
            bounds.append((-1.0, 1.0) if hi > lo else (0.0, 0.0))
        else:
            center.append(0.0)
            width.append(1.0)
            bounds.append((lo, hi))
    w, c = np.array(width), np.array(center)
    A = problem.A_float * w[None, :]
    shift = problem.A_float @ c if problem.shape[0] else np.zeros(0)
    b = problem._b_float - shift
    norms = np.abs(A).max(axis=1) if problem.shape[0] else np.zeros(0)
    norms = np.where(norms > 0, norms, 1.0)
    return _Scaled(A / norms[:, None], b / norms, norms, bounds)


def _point(scaled: _Scaled, u: np.ndarray, problem: LinearProblem) -> tuple[Fraction, ...]:
    """The exact point ``center + width * u`` (exact center and width, ``u`` clipped to its bounds)."""
    z = []
    for j, value in enumerate(u):
        lo, hi = problem.lower[j], problem.upper[j]
        blo, bhi = scaled.bounds[j]
        value = float(value)
        if blo is not None:
            value = max(value, blo)
        if bhi is not None:
            value = min(value, bhi)
        if lo is not None and hi is not None:
            z.append((lo + hi) / 2 + (hi - lo) / 2 * Fraction(value) if hi > lo else lo)
        else:
            z.append(Fraction(value))
    return tuple(z)


def _weights(scaled: _Scaled, marginals: np.ndarray, digits: int | None = 12) -> tuple[Fraction, ...]:
    """Row weights for the original rows from the scaled problem's duals (clipped at 0).

    With ``digits`` they are rounded to a common power-of-two denominator (about ``10^-digits``
    relative to the largest), which keeps a stored certificate short; ``None`` keeps every
    float exactly."""
    weights = np.maximum(-np.asarray(marginals, dtype=float), 0.0) / scaled.norms
    top = float(weights.max()) if weights.size else 0.0
    if digits is None or top == 0.0:
        return tuple(Fraction(float(w)) for w in weights)
    exponent = min(2000, max(0, int(np.ceil(np.log2(10.0 ** digits) - np.log2(top)))))
    scale = 2 ** exponent
    return tuple(Fraction(round(Fraction(float(w)) * scale), scale) for w in weights)


def decide(problem: LinearProblem) -> Answer:
    """Feasible (with a verified point) or infeasible (with a verified Farkas certificate).

    One LP finds both: maximize ``t`` subject to ``A' u + t <= b'`` and the bounds (rows
    scaled to unit inf-norm, bounded variables to [-1, 1]).  ``t* >= 0`` proposes the point
    ``u*``; ``t* < 0`` proposes the duals of the rows as Farkas weights.  The proposal is then
    verified exactly; when the verification fails the answer is ``undecided``.
    """
    from scipy.optimize import linprog

    rows, cols = problem.shape
    scaled = _scaled(problem)
    if rows == 0:
        u = np.array([0.0 if lo is None or hi is None else 0.0 for lo, hi in scaled.bounds])
        point = FeasiblePoint(_point(scaled, u, problem), None)
        return Answer("feasible", point, None) if point.verify(problem) else Answer("undecided", None, None)
    A_ub = np.hstack([scaled.A, np.ones((rows, 1))])
    objective = np.zeros(cols + 1)
    objective[-1] = -1.0
    result = linprog(objective, A_ub=A_ub, b_ub=scaled.b, bounds=[*scaled.bounds, (None, 1.0)], method="highs")
    if result.status != 0:
        return Answer("undecided", None, None, f"HiGHS: {result.message}")
    margin = float(-result.fun)
    if margin >= 0:
        z = _point(scaled, result.x[:cols], problem)
        point = FeasiblePoint(z)
        if point.verify(problem):
            product = problem.A * _column(z)
            slack = min(problem._b[r, 0] - product[r, 0] for r in range(rows))
            return Answer("feasible", FeasiblePoint(z, _fraction(slack)), margin)
        return Answer("undecided", None, margin, "the LP point failed the exact check (margin too small)")
    for candidate in (_weights(scaled, result.ineqlin.marginals), _weights(scaled, result.ineqlin.marginals, None)):
        low = _box_min(_row_times_matrix(candidate, problem.A), problem._lower, problem._upper)
        if low is None:
            continue
        gap = low - _dot_b(candidate, problem)
        if gap > 0:
            return Answer("infeasible", FarkasCertificate(candidate, _fraction(gap)), margin)
    return Answer("undecided", None, margin, "the LP duals failed the exact Farkas check")


def upper_bound(problem: LinearProblem, c: Sequence[Any]) -> UpperBound | None:
    """A rigorous upper bound of ``max c^T z`` over the polyhedron (``None`` if the LP fails,
    for example because the polyhedron is empty: use :func:`decide` for that)."""
    from scipy.optimize import linprog

    rows, cols = problem.shape
    c_exact = tuple(to_fraction(v) for v in c)
    scaled = _scaled(problem)
    width = [(hi - lo) / 2 if lo is not None and hi is not None and hi > lo else 1.0
             for lo, hi in zip(problem._lower_float, problem._upper_float)]
    center = [(hi + lo) / 2 if lo is not None and hi is not None else 0.0
              for lo, hi in zip(problem._lower_float, problem._upper_float)]
    cw = np.array([float(cj) * wj for cj, wj in zip(c_exact, width)])
    if rows:
        result = linprog(-cw, A_ub=scaled.A, b_ub=scaled.b, bounds=scaled.bounds, method="highs")
    else:
        result = linprog(-cw, bounds=scaled.bounds, method="highs")
    if result.status != 0:
        return None
    shift = float(sum(float(cj) * cen for cj, cen in zip(c_exact, center)))
    attained = float(-result.fun) + shift
    candidates = (_weights(scaled, result.ineqlin.marginals), _weights(scaled, result.ineqlin.marginals, None)) \
        if rows else ((),)
    c_q = [_fmpq(cj) for cj in c_exact]
    for candidate in candidates:
        g = _row_times_matrix(candidate, problem.A) if rows else [flint.fmpq(0)] * cols
        low = _box_min([gj - cj for cj, gj in zip(c_q, g)], problem._lower, problem._upper)
        if low is None:
            continue
        return UpperBound(c_exact, tuple(candidate), _fraction(_dot_b(candidate, problem) - low), attained)
    return None


def lower_bound(problem: LinearProblem, c: Sequence[Any]) -> tuple[Fraction, UpperBound] | None:
    """A rigorous lower bound of ``min c^T z``: ``-upper_bound(-c)``; returns (value, certificate)."""
    bound = upper_bound(problem, [-to_fraction(v) for v in c])
    return None if bound is None else (-bound.value, bound)
