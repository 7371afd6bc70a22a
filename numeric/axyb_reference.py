"""Reference solutions of AX - YB = C for the agreement of a float64 or mp solve (issue #20).

A float64 or mp answer is only worth its digits when they are measured against something that
does not share its errors.  Two references, both of the problem *as given* (exact rationals, not
their rounding to binary), and both independent of the solve they check:

``exact``
    the exact minimal F^R-norm solution (:func:`numeric.axyb.solve_axyb`,
    :func:`numeric.axyb.solve_axyb_hermitian` in the exact tier).  Exact, but for inputs with long
    decimals or binary floats its cost grows like ``g^3 b`` (``g`` the size of the Gram system,
    ``b`` the bits of the integer system): about 10 s at n = 8 on 17-digit inputs.
:func:`exact_cost_estimate` predicts it before anything runs.

``refined``
    mixed-precision iterative refinement of the same Gram system the exact solver solves
    (Wilkinson; Moler 1967): residuals computed *exactly* over the integers (the sparse integer
    system, Python integers), corrections from the float64 Cholesky factor of the Gram matrix,
    until the corrections say the wanted digits are known.  The unknowns of the Gram system are kept, so the minimal-norm
    property holds exactly (``z = N^T w`` lies in the row space of ``N`` by construction); a
    refinement of ``z`` itself would inherit the null-space error of its first float64 solve.
    Starting from 0, it never looks at the solution it is compared with.  About 0.1 to 0.3 s at
    n = 8, general or Hermitian.

The systems (as in :meth:`numeric.tiers.ExactTier.min_norm_solve`):

* general problem, ``N = [U V]`` (8mp x 8n(p+m)) of full row rank: ``z = N^T w`` with
  ``(N N^T) w = c``; of full column rank: ``(N^T N) z = N^T c``;
* Hermitian problem, ``N = [M_X H, M_Y H]`` in the coordinates of the Hermitian pairs (H the
  basis of :func:`numeric.axyb.hermitian_basis_matrix`), of full column rank on generic input:
  ``(N^T N) h = N^T c``, ``(X, Y)`` from the coordinates ``h``.  Both forms of Algorithm 4.3 have
  this one solution when ``N`` has full column rank; when it has not, they differ and the
  refinement declines (the exact reference decides then).

The refinement declines, with :class:`ReferenceUnavailable` saying why, when the Gram matrix is
numerically singular or too ill-conditioned for float64 corrections (reciprocal condition
estimate below :data:`RCOND_MIN`), or when the corrections stop shrinking.

>>> import numpy as np
>>> from dqverify.numeric import EXACT, DQMatrix
>>> rng = np.random.default_rng(7)
>>> A, B, C = (DQMatrix.random_integer(2, 2, rng, EXACT, bound=3) for _ in range(3))
>>> refined = refined_reference(A, B, C, digits=30)
>>> exact = exact_reference(A, B, C)
>>> refined.digits >= 30 and agreement_digits(refined.X, exact.X) >= 30
True
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

import flint
import numpy as np

from .agreement import agreement_digits
from .axyb import (
    coefficient_matrix,
    hermitian_basis_matrix,
    hermitian_from_coordinates,
    solve_axyb,
    solve_axyb_hermitian,
    unknowns_from_vector,
)
from .matrices import DQMatrix
from .tiers import EXACT, FLOAT64

__all__ = ["Reference", "ReferenceUnavailable", "refined_reference", "exact_reference", "exact_cost_estimate",
           "RCOND_MIN", "EXACT_SECONDS_PER_UNIT"]

#: Below this reciprocal condition number (1-norm) of the float64 Gram matrix, float64
#: corrections gain too little per step (each step multiplies the error by about cond * 2^-52).
RCOND_MIN = 1e-11
#: Steps after which a refinement that has not reached its digits gives up.
MAX_STEPS = 40
#: Cost model of the exact reference: seconds per unit of ``g^3 (2b + log2 g)`` (one core of the
#: 2-core reference machine under load; fitted to exact solves at n = 2..8 of float, 2-decimal
#: and small-integer inputs, within a factor 2.5; the Hermitian solve costs about twice as much).
EXACT_SECONDS_PER_UNIT = 1.5e-9
#: ... plus this per entry of the real system (building and reducing it, the certificate).
EXACT_SECONDS_PER_ENTRY = 3e-6

Progress = Callable[[str], None]


class ReferenceUnavailable(ValueError):
    """The refined reference cannot be computed for this problem; the message says why."""


@dataclass(frozen=True)
class Reference:
    """A reference solution (X, Y) in the exact tier.

    ``digits`` is how many decimal digits of it are known (relative to the largest entry, as
    :func:`numeric.agreement.agreement_digits` counts): ``inf`` for the exact reference, the
    refinement's error estimate for the refined one.
    """

    X: DQMatrix
    Y: DQMatrix
    kind: str
    digits: float
    method: str
    details: dict = field(default_factory=dict)


# --- the integer system ----------------------------------------------------------------------

def _integers(values: list, d: Any) -> list[int]:
    return [int(v.p) * int(d // v.q) for v in values]


def _lcm_of_denominators(*matrices: DQMatrix) -> int:
    d = flint.fmpz(1)
    for M in matrices:
        for q in {EXACT.scalar(v).q for v in M.data.flat}:
            d = d * q // d.gcd(q)
    return int(d)


class _Sparse:
    """An integer matrix with few nonzeros, applied to vectors of Python integers (object arrays):
    products and sums of the nonzeros only, each a numpy loop in C over Python's big integers."""

    def __init__(self, shape: tuple[int, int], rows: np.ndarray, cols: np.ndarray, values: np.ndarray):
        self.shape = shape
        self._by_row = self._layout(rows, cols, values, shape[0])
        order = np.argsort(cols, kind="stable")
        self._by_col = self._layout(cols[order], rows[order], values[order], shape[1])

    @staticmethod
    def _layout(major, minor, values, size):
        if not major.size:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, minor, values, size
        starts = np.flatnonzero(np.r_[True, major[1:] != major[:-1]])
        return major[starts], starts, minor, values, size

    @staticmethod
    def _apply(layout, x: np.ndarray) -> np.ndarray:
        heads, starts, minor, values, size = layout
        out = np.zeros(size, dtype=object)
        if values.size:
            out[heads] = np.add.reduceat(values * x[minor], starts)
        return out

    def matvec(self, x: np.ndarray) -> np.ndarray:
        return self._apply(self._by_row, x)

    def rmatvec(self, y: np.ndarray) -> np.ndarray:
        return self._apply(self._by_col, y)


def _system_integers(A: DQMatrix, B: DQMatrix, form: str) -> tuple[_Sparse, int]:
    """The integer system ``[U V] * d`` as a :class:`_Sparse` matrix, and ``d``.

    Every entry of ``[U V]`` is 0 or plus or minus one component of A or B (psi, Kronecker
    products with I and sign changes only move and negate).  So the float64 system built from
    *markers* (component k of A or B replaced by the number k + 1, exact in float64) says which
    component lands where, with which sign; the exact integers are then gathered at once instead
    of being converted entry by entry.
    """
    a_values = [EXACT.scalar(v) for v in A.data.flat]
    b_values = [EXACT.scalar(v) for v in B.data.flat]
    d = _lcm_of_denominators(A, B)
    table = np.array([0] + _integers(a_values, d) + _integers(b_values, d), dtype=object)
    na, nb = len(a_values), len(b_values)
    mark_a = DQMatrix(np.arange(1, na + 1, dtype=np.float64).reshape(A.data.shape), FLOAT64)
    mark_b = DQMatrix(np.arange(na + 1, na + nb + 1, dtype=np.float64).reshape(B.data.shape), FLOAT64)
    pattern = coefficient_matrix(mark_a, mark_b, form)
    rows, cols = np.nonzero(pattern)
    marks = pattern[rows, cols]
    index = np.abs(marks).astype(np.int64)
    if not np.array_equal(index, np.abs(marks)) or index.max(initial=0) > na + nb:
        raise AssertionError("the system is not made of single components")        # guarded by the tests
    values = table[index]
    negative = marks < 0
    values[negative] = -values[negative]
    keep = values != 0                                     # components that are 0 in A or B
    return _Sparse(pattern.shape, rows[keep], cols[keep], values[keep]), d


class _Basis:
    """``x -> Hb x`` and ``y -> Hb^T y`` for ``Hb = diag(H, H)``, H the 0/±1 coordinate basis of
    the Hermitian matrices (:func:`numeric.axyb.hermitian_basis_matrix`): one or two nonzeros per
    column, one per row."""

    def __init__(self, H: np.ndarray):
        size, k = H.shape
        first, second = np.full(k, size), np.full(k, size)         # index ``size``: a padded zero
        neg1, neg2 = np.zeros(k, dtype=bool), np.zeros(k, dtype=bool)
        for t in range(k):
            rows = np.flatnonzero(H[:, t])
            first[t], neg1[t] = rows[0], H[rows[0], t] < 0
            if rows.size > 1:
                second[t], neg2[t] = rows[1], H[rows[1], t] < 0
        self.size, self.k = size, k
        self.first, self.second, self.neg1, self.neg2 = first, second, neg1, neg2

    def _transpose_one(self, y: np.ndarray) -> np.ndarray:            # H^T y for one block
        padded = np.append(y, 0)
        a, b = padded[self.first], padded[self.second]
        a[self.neg1] = -a[self.neg1]
        b[self.neg2] = -b[self.neg2]
        return a + b

    def _apply_one(self, x: np.ndarray) -> np.ndarray:                 # H x for one block
        out = np.zeros(self.size + 1, dtype=object)
        signed1, signed2 = x.copy(), x.copy()
        signed1[self.neg1] = -signed1[self.neg1]
        signed2[self.neg2] = -signed2[self.neg2]
        out[self.first] = signed1                  # every row of H has at most one nonzero, so the
        out[self.second] = signed2                 # indices never collide (but the padded one, dropped)
        return out[:self.size]

    def apply(self, x: np.ndarray) -> np.ndarray:
        return np.concatenate([self._apply_one(x[:self.k]), self._apply_one(x[self.k:])])

    def transpose(self, y: np.ndarray) -> np.ndarray:
        return np.concatenate([self._transpose_one(y[:self.size]), self._transpose_one(y[self.size:])])


@dataclass
class _System:
    """``N x = c`` over the integers: ``N / d`` and ``c / dc`` are the true matrix and right side;
    ``N`` is given by ``matvec`` and ``rmatvec`` on object arrays of Python integers."""

    matvec: Callable
    rmatvec: Callable
    d: int
    c: np.ndarray             # object array of Python ints
    dc: int
    floats: np.ndarray        # N / d in float64
    lift: Callable            # exact solution coordinates (object array of fmpq) -> (X, Y)
    kind: str                 # "general" or "hermitian"


def _integer_system(A: DQMatrix, B: DQMatrix, C: DQMatrix, hermitian: bool, form: str) -> _System:
    (m, n), (_, p) = A.shape, B.shape
    c_values = [EXACT.scalar(v) for v in C.data.flat]
    dc = _lcm_of_denominators(C)
    c = np.array(_integers(c_values, dc), dtype=object)
    A64, B64 = A.to_tier(FLOAT64), B.to_tier(FLOAT64)
    if not hermitian:
        N, d = _system_integers(A, B, form)
        floats = coefficient_matrix(A64, B64, form)
        return _System(N.matvec, N.rmatvec, d, c, dc, floats,
                       lambda z: unknowns_from_vector(z, n, p, m, EXACT), "general")
    M, d = _system_integers(A, B, "corrected")                 # Theorem 3.6: V = -N3 psi N3 in both forms
    H = hermitian_basis_matrix(n, FLOAT64)
    basis = _Basis(H)
    k, size = H.shape[1], 8 * n * n
    M64 = coefficient_matrix(A64, B64, "corrected")
    floats = np.hstack([M64[:, :size] @ H, M64[:, size:] @ H])

    def lift(coords):
        return hermitian_from_coordinates(coords[:k], n, EXACT), hermitian_from_coordinates(coords[k:], n, EXACT)

    return _System(lambda x: M.matvec(basis.apply(x)), lambda y: basis.transpose(M.rmatvec(y)),
                   d, c, dc, floats, lift, "hermitian")


# --- the refinement ----------------------------------------------------------------------------

def _floats(values: list, den: int) -> np.ndarray:
    """Correctly rounded ``v / den`` (Python's integer true division rounds correctly at any size)."""
    return np.array([int(v) / den for v in values], dtype=np.float64)


def refined_reference(A: DQMatrix, B: DQMatrix, C: DQMatrix, *, hermitian: bool = False, form: str = "corrected",
                      digits: float = 20.0, progress: Progress | None = None) -> Reference:
    """The minimal F^R-norm (least-squares) solution of the problem as given (A, B, C exact),
    by iterative refinement with exact residuals, to at least ``digits`` known digits.

    Raises :class:`ReferenceUnavailable` when the Gram matrix is rank-deficient or too
    ill-conditioned for float64 corrections, or the refinement stalls.
    """
    say = progress or (lambda message: None)
    say("building the integer system")
    system = _integer_system(A, B, C, hermitian, form)
    d, c, dc, Nf = system.d, system.c, system.dc, system.floats
    N, NT = system.matvec, system.rmatvec
    rows, cols = Nf.shape
    row_form = system.kind == "general" and rows <= cols       # minimal norm: z = N^T w, (N N^T) w = c
    if system.kind == "hermitian" and rows < cols:
        raise ReferenceUnavailable(f"the Hermitian system has more coordinates ({cols}) than equations ({rows})")
    gram = Nf @ Nf.T if row_form else Nf.T @ Nf
    size = gram.shape[0]
    shape = f"{size} x {size} Gram system {'N N^T' if row_form else 'N^T N'} of the {rows} x {cols} real system"
    try:                                   # numpy only: scipy.linalg would add its import to every solve
        lower = np.linalg.cholesky(gram)
        inverse_lower = np.linalg.inv(lower)
    except np.linalg.LinAlgError:
        raise ReferenceUnavailable(f"the {shape} is numerically singular (the system is rank-deficient "
                                   f"or nearly so)") from None
    inverse = inverse_lower.T @ inverse_lower                       # the corrections: x += S^-1 r
    rcond = 1.0 / (np.abs(gram).sum(axis=0).max() * np.abs(inverse).sum(axis=0).max()) if size else 1.0
    if not rcond > RCOND_MIN:
        raise ReferenceUnavailable(f"the {shape} is too ill-conditioned for float64 corrections (reciprocal "
                                   f"condition {rcond:.1e} < {RCOND_MIN:g})")

    # x = X / 2^E with X integer; the residual r = t - S x is exact, then rounded to float64.
    den_base = dc * d * d                                           # r = R / (den_base * 2^E)

    def residual(X, E):
        scale = 1 << E
        if row_form:                                               # c - N N^T x
            R = c * (d * d * scale) - N(NT(X)) * dc
        else:                                                      # N^T (c - N x)
            R = NT(c * (d * scale) - N(X) * dc)
        return _floats(R, den_base * scale)

    def change(delta):                                             # the change of z, in float64
        return Nf.T @ delta if row_form else delta

    wanted = float(digits)
    column_sums = float(np.abs(Nf).sum(axis=0).max(initial=0.0)) if row_form else 1.0    # ||N||_1: z = N^T x
    X = np.zeros(size, dtype=object)
    E = None
    z_float = np.zeros(cols if row_form else size)
    history: list[float] = []
    known = 0.0
    for step in range(1, MAX_STEPS + 1):
        if E is None:                                              # x = 0: the residual is the right side
            r = _floats(c, dc)
            r = r if row_form else Nf.T @ r
        else:
            r = residual(X, E)
        delta = inverse @ r
        if E is None:
            top = float(np.abs(delta).max(initial=0.0))
            if top == 0.0:
                known = math.inf                                   # c = 0: the solution is 0
                break
            E = max(0, math.ceil((wanted + 12) * math.log2(10)) - math.floor(math.log2(top)) + 8)
        X = X + np.array([int(v) for v in np.rint(np.ldexp(delta, E))], dtype=object)
        dz = change(delta)
        z_float += dz
        scale = float(np.abs(z_float).max(initial=0.0)) or 1.0
        history.append(float(np.abs(dz).max(initial=0.0)) / scale)
        floor = 2.0 ** -E * column_sums * 4 / scale                # x is rounded to multiples of 2^-E
        if step >= 2 and history[-1] <= floor:
            known = -math.log10(floor)
            say(f"refinement step {step}: {known:.1f} digits known (the resolution of the iterate)")
            break
        if step >= 2:
            ratios = [b / a if a > 0 else 0.0 for a, b in list(zip(history[:-1], history[1:]))[-2:]]
            ratio = max(ratios)
            if ratios[-1] > 0.5:
                raise ReferenceUnavailable(f"the refinement of the {shape} stalled (the corrections shrank by "
                                           f"only {ratios[-1]:.2f} at step {step}; reciprocal condition {rcond:.1e})")
            # the error left after adding this correction: about ratio times the correction
            estimate = 10 * history[-1] * max(ratio, 2.0 ** -52) / (1.0 - min(ratio, 0.5))     # x10: margin
            known = -math.log10(max(estimate, floor))
            say(f"refinement step {step}: {known:.1f} digits known")
            if step >= 3 and known >= wanted:
                break
    else:
        raise ReferenceUnavailable(f"the refinement of the {shape} did not reach {wanted:g} digits in {MAX_STEPS} steps")
    E = E or 0
    if row_form:
        Z = NT(X)                                                  # z = N^T x / d = N^T X / (d 2^E)
        den = d * (1 << E)
    else:
        Z, den = X, 1 << E
    z = np.array([flint.fmpq(int(v), den) for v in Z], dtype=object).reshape(-1, 1)
    Xr, Yr = system.lift(z)
    method = (f"iterative refinement of the {shape}: exact residuals over Q, corrections from its float64 "
              f"Cholesky factor, {len(history)} steps")
    return Reference(Xr, Yr, "refined", known, method,
                     {"steps": len(history), "corrections": history, "rcond": rcond, "gram_size": size,
                      "exponent": E})


def exact_reference(A: DQMatrix, B: DQMatrix, C: DQMatrix, *, hermitian: bool = False,
                    form: str = "corrected") -> Reference:
    """The exact solution (the exact tier's solver), with its certificate in ``details``."""
    solver = solve_axyb_hermitian if hermitian else solve_axyb
    solution = solver(A, B, C, form=form)
    return Reference(solution.X, solution.Y, "exact", math.inf, "exact minimal-norm solution over Q (python-flint)",
                     {"certificate": solution.certificate})


def exact_cost_estimate(A: DQMatrix, B: DQMatrix, *, hermitian: bool = False) -> float:
    """Predicted seconds of :func:`exact_reference` on this machine class (A, B exact).

    The exact solver's time is one p-adic Gram solve: ``g^3 (2b + log2 g)`` units for a Gram
    system of size ``g`` whose integer system has ``b``-bit entries (:data:`EXACT_SECONDS_PER_UNIT`),
    plus the cost of building and reducing the real system (:data:`EXACT_SECONDS_PER_ENTRY`).
    """
    (m, n), (_, p) = A.shape, B.shape
    rows, cols = 8 * m * p, 8 * n * (p + m)
    d = _lcm_of_denominators(A, B)
    bits = 1
    for M in (A, B):
        for v in M.data.flat:
            v = EXACT.scalar(v)
            if v:
                bits = max(bits, (abs(int(v.p)) * (d // int(v.q))).bit_length())
    g, factor = (8 * n * n - 4 * n, 2.0) if hermitian else (min(rows, cols), 1.0)
    return (factor * EXACT_SECONDS_PER_UNIT * g ** 3 * (2 * bits + math.log2(max(g, 2)))
            + EXACT_SECONDS_PER_ENTRY * rows * cols)


def reference_agreement(candidate_X: DQMatrix, candidate_Y: DQMatrix, reference: Reference) -> tuple[float, float]:
    """Digits of agreement of (X, Y) with the reference, at most the digits the reference is known to."""
    cap = reference.digits
    return (min(agreement_digits(candidate_X, reference.X), cap),
            min(agreement_digits(candidate_Y, reference.Y), cap))
