"""Paper axyb, Examples 4.2 and 4.4, held against the printed numbers.

The printed inputs are parsed exactly as 2-decimal rationals from ``examples/``.  The printed
outputs are rounded to 2 decimals too.  Two tests compare them:

**Joint consistency (deciding).**  The printed solution is CONFIRMED only if *one* rounding of
the printed inputs (every input within +-0.005 of its printed value) has an exact minimal
F^R-norm solution whose every entry lies within +-0.005 of its printed value.  With ``x`` the
64 unknowns (psi^c(V_r(X)); psi^c(V_r(Y))) and ``a`` the 96 input components, the minimal-norm
solution ``x(a) = M(a)^+ c(a)`` is characterized, when ``M(a)`` has full row rank, by

    (i)  M(a) x = c(a)                                    (32 rows: AX - YB = C)
    (ii) n_W(a)^T x = 0 for the 32 basis matrices W       (x is orthogonal to null M(a))

where ``n_W(a)`` are the coordinates of the pair ``(W B, A W)``: ``A (W B) - (A W) B = 0``, so
these pairs lie in the null space.  (i) and (ii) are *bilinear*: linear in ``x`` for fixed
``a`` and linear in ``a`` for fixed ``x``.  Writing ``x = r + xi`` and ``a = a0 + delta`` around a
reference point (the printed numbers), each equation becomes linear in ``(xi, delta)`` plus
the sum of ``delta_i xi_j`` terms, which is bounded by ``sum |coefficient| |delta_i|max |xi_j|max``
(about 8e-4 per row): that is the certified remainder.  So:

* the linear problem with every row widened by its remainder is a *relaxation*: when it is
  infeasible (a Farkas certificate verified in exact arithmetic, :mod:`proofs.feasibility`),
  no rounding explains the printed numbers, and the example is REFUTED;
* a rounding that does explain them is CONFIRMED by exhibiting it: HiGHS proposes one (the
  linearization with the widest margin, re-linearized at the exact solution until it fits),
  the exact solution at that rounding is computed over Q, and every printed entry is checked
  against it exactly.  The point also satisfies the relaxed rows exactly (a self-check).

(i) needs ``M(a)`` to keep full row rank over the whole box, which is certified exactly:
``lambda_min(M0 M0^T) > d^2`` with ``d >= ||M(a) - M0||_2`` (:func:`numeric.axyb.perturbation_norm_bound`
plus the moved entries; each input's coefficient pattern is a signed partial permutation, of
2-norm 1), by the leading principal minors over Q.

A *linearization of the solution map* with a second-order remainder from
:mod:`numeric.sensitivity` was tried first and is too coarse: its remainder is 0.03-0.04 per
entry for Example 4.2, more than the output rounding itself, so it can neither confirm (the
shrunk boxes are empty) nor catch an entry moved by 0.05.  The bilinear form above has a
remainder about 50 times smaller.

**Detection threshold.**  For each printed entry and direction the scan frees that entry (box
+-0.25, remainder widened to match) and bounds how far it can move while every other entry
stays explained: a certified LP upper bound ``hi`` (dual weights checked exactly).  A move
larger than ``hi + 0.005`` (and at most 0.245) is then certainly refuted.  The example's
detection threshold is the largest of these; the inputs get the same scan.

**Entry by entry (corroborating).**  Each printed entry against the exact solution of the
printed data, within the certified worst-case movement bound of
:func:`numeric.sensitivity.certified_perturbation_bound` plus 0.005: the earlier, weaker test
(each entry may use its own rounding), kept as evidence.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction
from importlib import resources
from pathlib import Path

import flint
import numpy as np

from dqverify.conventions import COMPONENTS
from dqverify.numeric import EXACT, FLOAT64, DQMatrix
from dqverify.numeric.axyb import (
    coefficient_matrix,
    perturbation_norm_bound,
    residual_fr,
    rhs_vector,
    solve_axyb,
    solve_axyb_hermitian,
)
from dqverify.numeric.notation import read_problem
from dqverify.numeric.sensitivity import certified_perturbation_bound
from dqverify.numeric.tiers import to_fraction
from dqverify.proofs.authoring import Check, CheckContext, CheckResult, Claim, FeasiblePoint, LinearProblem, Mutant, Verdict
from dqverify.proofs.authoring import certified_lower_bound as lower_bound
from dqverify.proofs.authoring import certified_upper_bound as upper_bound
from dqverify.proofs.authoring import decide_feasibility as decide

__all__ = ["claims", "EXAMPLES_DIR", "ROUNDING", "SCAN", "OUTPUT_MOVE", "INPUT_MOVE", "joint_test",
           "detection_thresholds", "example"]

EXAMPLES_DIR = Path(str(resources.files("dqverify.examples")))
#: half a unit of the second decimal: the rounding of every printed number
ROUNDING = Fraction(1, 200)
#: the threshold scan frees one entry within +-SCAN; its thresholds hold for moves up to SCAN - ROUNDING
SCAN = Fraction(1, 4)
#: the move of a printed output entry in its mutants, and of a printed input entry
OUTPUT_MOVE = Fraction(1, 20)
INPUT_MOVE = Fraction(1, 5)
#: a printed residual "of floating-point size": what a float64 solve of a consistent system attains
RESIDUAL_FLOAT_LEVEL = 1e-10


def _load(name: str) -> dict:
    _, matrices = read_problem(EXAMPLES_DIR / name)
    return matrices


def _labels(n: int, p: int, m: int) -> list[str]:
    """Names of the entries of (psi^c(V_r(X)); psi^c(V_r(Y))) in order."""
    labels = []
    for name, rows, cols in (("X", n, p), ("Y", m, n)):
        for comp in COMPONENTS:
            for i in range(rows):
                for j in range(cols):
                    labels.append(f"{name}[{i + 1},{j + 1}] {comp}")
    return labels


def _input_labels(shapes: dict[str, tuple[int, int]]) -> list[str]:
    labels = []
    for name in "ABC":
        rows, cols = shapes[name]
        for comp in COMPONENTS:
            for i in range(rows):
                for j in range(cols):
                    labels.append(f"{name}[{i + 1},{j + 1}] {comp}")
    return labels


def _slug(label: str) -> str:
    """``X[1,2] st.i`` -> ``x12-st.i`` (mutant names are lower-case slugs)."""
    name, comp = label.split(" ")
    return name.replace("[", "").replace(",", "").replace("]", "").lower() + "-" + comp.lower()


def _stack(X, Y) -> np.ndarray:
    return np.vstack([X.vec_rows().psi_c(), Y.vec_rows().psi_c()])


# --- the examples ------------------------------------------------------------------------------

#: Example 4.4 prints X[1,1] st.i = +0.09 where Algorithm 4.1 gives -0.088: read as a sign typo.
EX44_SIGN_TYPO = {"X[1,1] st.i": Fraction(-9, 100)}

_SOURCES = {
    "ex4.2": ("axyb-ex4.2.txt", "axyb-ex4.2-printed-solution.txt", "6.80e-15", {}),
    "ex4.4/general": ("axyb-ex4.4.txt", "axyb-ex4.4-printed-solution.txt", "1.67e-14", {}),
    "ex4.4/general/corrected": ("axyb-ex4.4.txt", "axyb-ex4.4-printed-solution.txt", "1.67e-14", EX44_SIGN_TYPO),
}


@dataclass(frozen=True)
class Example:
    """An example's printed numbers, flattened: ``inputs`` (A, B, C components, in
    :func:`_input_labels` order) and ``outputs`` (psi^c(V_r(X)); psi^c(V_r(Y))), exact."""

    key: str
    sizes: tuple[int, int, int]
    inputs: tuple[Fraction, ...]
    input_labels: tuple[str, ...]
    outputs: tuple[Fraction, ...]
    output_labels: tuple[str, ...]
    residual: str
    corrections: tuple[tuple[str, Fraction], ...]

    def matrices(self, inputs=None) -> dict[str, DQMatrix]:
        """The input matrices (exact), from ``inputs`` (default: the printed ones)."""
        values = self.inputs if inputs is None else inputs
        m, n, p = self.sizes
        out, start = {}, 0
        for name, shape in (("A", (m, n)), ("B", (n, p)), ("C", (m, p))):
            size = 8 * shape[0] * shape[1]
            out[name] = DQMatrix(EXACT.asarray(np.array(values[start:start + size], dtype=object).reshape(8, *shape)),
                                 EXACT)
            start += size
        return out


@functools.lru_cache(maxsize=None)
def example(key: str) -> Example:
    """The printed data of ``ex4.2``, ``ex4.4/general`` or ``ex4.4/general/corrected``."""
    inputs_file, outputs_file, residual, corrections = _SOURCES[key]
    data, printed = _load(inputs_file), _load(outputs_file)
    (m, n), p = data["A"].shape, data["B"].shape[1]
    inputs = tuple(to_fraction(v) for name in "ABC" for v in data[name].data.ravel())
    outputs = [to_fraction(v) for v in _stack(printed["X"], printed["Y"]).ravel()]
    labels = _labels(n, p, m)
    for label, value in corrections.items():
        outputs[labels.index(label)] = value
    return Example(key, (m, n, p), inputs, tuple(_input_labels({k: data[k].shape for k in "ABC"})), tuple(outputs),
                   tuple(labels), residual, tuple(corrections.items()))


# --- the coefficient structure: which input component sits where ------------------------------

@dataclass(frozen=True)
class _Structure:
    """For sizes (m, n, p): every entry of M = [U V], of c and of the null-space generators
    n_W is plus or minus one input component (``index``, -1 for a structural zero)."""

    m_index: np.ndarray
    m_sign: np.ndarray
    c_index: np.ndarray
    c_sign: np.ndarray
    n_index: np.ndarray
    n_sign: np.ndarray
    partial_permutation: bool


def _decode(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    codes = np.rint(np.abs(values)).astype(int)
    if not np.array_equal(codes, np.abs(values)):
        raise ArithmeticError("a coefficient is not a single input component")
    return codes - 1, np.sign(values).astype(int)


def _coded(shape, start: int) -> DQMatrix:
    size = 8 * shape[0] * shape[1]
    return DQMatrix(np.arange(start, start + size, dtype=float).reshape(8, *shape), FLOAT64)


def _vec(X: DQMatrix) -> np.ndarray:
    return np.asarray(X.vec_rows().psi_c()).ravel()


def _null_rows(A: DQMatrix, B: DQMatrix, n: int) -> np.ndarray:
    """Rows ``n_W = coordinates of (W B, A W)`` for every unit W of DQ^{n x n} (8 n^2 of them), from two
    products with the units stacked (vertically for W B, horizontally for A W)."""
    tier = A.tier
    count = 8 * n * n
    down, across = tier.zeros((8, count * n, n)), tier.zeros((8, n, count * n))
    for e, (c, u, v) in enumerate(np.ndindex((8, n, n))):
        down[c, e * n + u, v] = tier.scalar(1)
        across[c, u, e * n + v] = tier.scalar(1)
    WB = (DQMatrix(down, tier) @ B).data
    AW = (A @ DQMatrix(across, tier)).data
    rows = [np.concatenate([WB[:, e * n:(e + 1) * n, :].reshape(-1), AW[:, :, e * n:(e + 1) * n].reshape(-1)])
            for e in range(count)]
    return np.array(rows, dtype=A.data.dtype)


@functools.lru_cache(maxsize=None)
def _structure(m: int, n: int, p: int) -> _Structure:
    A, B, C = _coded((m, n), 1), _coded((n, p), 1 + 8 * m * n), _coded((m, p), 1 + 8 * m * n + 8 * n * p)
    m_index, m_sign = _decode(np.asarray(coefficient_matrix(A, B), dtype=float))
    c_index, c_sign = _decode(np.asarray(rhs_vector(C), dtype=float).ravel())
    n_index, n_sign = _decode(_null_rows(A, B, n).astype(float))
    structure = _Structure(m_index, m_sign, c_index, c_sign, n_index, n_sign, False)
    # validate the decoding against the exact builders on one rational instance
    rng = np.random.default_rng(20250613)
    total = 8 * (m * n + n * p + m * p)
    values = [Fraction(int(v), 7) for v in rng.integers(-20, 21, size=total)]
    ex = Example("check", (m, n, p), tuple(values), (), (), (), "", ())
    mats = ex.matrices()
    M0, c0, N0 = _assemble(structure, np.array(values, dtype=object))
    exact = (np.vectorize(to_fraction, otypes=[object]))
    if not (np.array_equal(M0, exact(coefficient_matrix(mats["A"], mats["B"])))
            and np.array_equal(c0, exact(rhs_vector(mats["C"]).ravel()))
            and np.array_equal(N0, exact(_null_rows(mats["A"], mats["B"], n)))):
        raise ArithmeticError("the decoded coefficient structure differs from the exact builders")
    permutation = True
    for index in range(8 * (m * n + n * p)):
        rows, cols = np.nonzero(m_index == index)
        if len(set(rows)) != len(rows) or len(set(cols)) != len(cols):
            permutation = False
    return _Structure(m_index, m_sign, c_index, c_sign, n_index, n_sign, permutation)


def _assemble(structure: _Structure, values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M(a), c(a), N(a) (rows n_W) from the structure and the input components ``values`` (a numpy
    array: float, or object holding exact numbers)."""
    def fill(index, sign):
        return np.where(index >= 0, sign * values[np.maximum(index, 0)], 0 * values[0])
    return fill(structure.m_index, structure.m_sign), fill(structure.c_index, structure.c_sign), \
        fill(structure.n_index, structure.n_sign)


def _assemble_float(structure: _Structure, values: np.ndarray):
    return _assemble(structure, np.asarray(values, dtype=float))


def _scaled_integers(values) -> tuple[np.ndarray, int]:
    """Exact rationals as (integer numerators in an object array, common denominator)."""
    denominator = 1
    for v in values:
        denominator = math.lcm(denominator, v.denominator)
    return np.array([int(v * denominator) for v in values], dtype=object), denominator


# --- the relaxed joint problem ------------------------------------------------------------------

@dataclass(frozen=True)
class _Joint:
    """The linear rows of (i) and (ii) around a fixed reference (an example's printed numbers):
    variables (xi, delta) = (x - r, a - a0); ``problem`` holds the exact constraint matrix."""

    example: Example
    problem: LinearProblem
    targets: tuple[Fraction, ...]          # t for the rows  L(xi, delta) = t  (before the remainder)
    row_terms: tuple[tuple[tuple[int, int], ...], ...]    # (input i, output j) of every bilinear term per row
    outputs: int
    inputs: int
    M0: tuple[np.ndarray, int]                          # (integer numerators, denominator) of M(a0)
    terms: tuple[np.ndarray, np.ndarray, np.ndarray]      # (row, input, output) of every bilinear term


def _row_terms(index: np.ndarray) -> list[tuple[tuple[int, int], ...]]:
    return [tuple((int(i), int(j)) for j, i in enumerate(row) if i >= 0) for row in index]


@functools.lru_cache(maxsize=None)
def _joint(key: str) -> _Joint:
    """(i) and (ii) linearized at the example's printed numbers, in exact integer arithmetic."""
    ex = example(key)
    s = _structure(*ex.sizes)
    a, da = _scaled_integers(ex.inputs)                 # inputs = a / da
    r, dr = _scaled_integers(ex.outputs)                # reference outputs = r / dr
    M0, c0, N0 = _assemble(s, a)                        # numerators over da
    rows, cols = M0.shape
    count = N0.shape[0]
    inputs = len(a)
    # coefficient of delta_i (over dr): sum_j (M_i)_rj r_j - (c_i)_r, and sum_j (n_W,i)_j r_j
    D1 = np.zeros((rows, inputs), dtype=object)
    mask = s.m_index >= 0
    np.add.at(D1, (np.nonzero(mask)[0], s.m_index[mask]), s.m_sign[mask] * r[np.nonzero(mask)[1]])
    np.add.at(D1, (np.arange(rows), s.c_index), -s.c_sign * dr)
    D2 = np.zeros((count, inputs), dtype=object)
    mask = s.n_index >= 0
    np.add.at(D2, (np.nonzero(mask)[0], s.n_index[mask]), s.n_sign[mask] * r[np.nonzero(mask)[1]])
    t1 = c0 * dr - M0.dot(r)                            # over da * dr
    t2 = -N0.dot(r)
    common = math.lcm(da, dr)
    equations = np.vstack([np.hstack([M0 * (common // da), D1 * (common // dr)]),
                           np.hstack([N0 * (common // da), D2 * (common // dr)])])
    targets = tuple(Fraction(int(t), da * dr) for t in np.concatenate([t1, t2]))
    names = [f"AX-YB=C row {k + 1}" for k in range(rows)] + [f"x orthogonal to (WB, AW), W{k + 1}"
                                                             for k in range(count)]
    row_names = [f"{name} (<=)" for name in names] + [f"{name} (>=)" for name in names]
    zero = [Fraction(0)] * (cols + inputs)
    problem = LinearProblem.from_integers(np.vstack([equations, -equations]), common, [Fraction(0)] * 2 * len(names),
                                          zero, zero,
                                          names=[*ex.output_labels, *(f"delta {label}" for label in ex.input_labels)],
                                          row_names=row_names)
    terms = tuple(_row_terms(s.m_index) + _row_terms(s.n_index))
    flat = [(row, i, j) for row, pairs in enumerate(terms) for i, j in pairs]
    arrays = tuple(np.array(column, dtype=int) for column in zip(*flat))
    return _Joint(ex, problem, targets, terms, cols, inputs, (M0, da), arrays)


def _boxes(joint: _Joint, outputs, inputs, free_outputs=(), free_inputs=()):
    """Bounds of (xi, delta) and the largest |xi_j|, |delta_i| over them."""
    ex = joint.example
    lower, upper = [], []
    for j, (p, r) in enumerate(zip(outputs, ex.outputs)):
        if j in free_outputs:
            lower.append(-SCAN)
            upper.append(SCAN)
        else:
            lower.append(p - r - ROUNDING)
            upper.append(p - r + ROUNDING)
    for i, (a, a0) in enumerate(zip(inputs, ex.inputs)):
        if i in free_inputs:
            lower.append(-SCAN)
            upper.append(SCAN)
        else:
            lower.append(a - a0 - ROUNDING)
            upper.append(a - a0 + ROUNDING)
    size = [max(abs(lo), abs(hi)) for lo, hi in zip(lower, upper)]
    return lower, upper, size[:joint.outputs], size[joint.outputs:]


def _remainders(joint: _Joint, xi, delta) -> list[Fraction]:
    """Per row: sum of |delta_i|max |xi_j|max over its bilinear terms, in exact integer arithmetic."""
    denominator = 1
    for value in (*xi, *delta):
        denominator = math.lcm(denominator, value.denominator)
    xs = np.array([int(v * denominator) for v in xi], dtype=object)
    ds = np.array([int(v * denominator) for v in delta], dtype=object)
    rows, inputs, outputs = joint.terms
    totals = np.zeros(len(joint.row_terms), dtype=object)
    np.add.at(totals, rows, ds[inputs] * xs[outputs])
    square = denominator * denominator
    return [Fraction(int(t), square) for t in totals]


def _relaxed(joint: _Joint, outputs, inputs, free_outputs=(), free_inputs=()) -> tuple[LinearProblem, list]:
    """The rows widened by their certified remainder sum |delta_i| |xi_j| over the bilinear terms."""
    lower, upper, xi, delta = _boxes(joint, outputs, inputs, free_outputs, free_inputs)
    remainder = _remainders(joint, xi, delta)
    b = [t + e for t, e in zip(joint.targets, remainder)] + [-(t - e) for t, e in zip(joint.targets, remainder)]
    return joint.problem.replace(b, lower, upper), remainder


@functools.lru_cache(maxsize=None)
def _positive_definite(key: str, d: Fraction) -> bool:
    """lambda_min(M0 M0^T) > d^2, exactly: every leading principal minor of M0 M0^T - d^2 I is positive
    (Sylvester), computed on the integer matrix q (M0 M0^T) - p I where d^2 = p / (q denominator^2)."""
    numerators, denominator = _joint(key).M0
    gram = numerators.dot(numerators.T)                 # M0 M0^T times denominator^2
    shift = d * d * denominator * denominator
    size = gram.shape[0]
    rows = [[int(gram[i, j]) * shift.denominator - (shift.numerator if i == j else 0) for j in range(size)]
            for i in range(size)]
    return all(flint.fmpz_mat([row[:k] for row in rows[:k]]).det() > 0 for k in range(1, size + 1))


def _rank_kept(joint: _Joint, inputs, free_inputs=()) -> tuple[bool, Fraction]:
    """Certify that M(a) keeps full row rank for every a in the input box."""
    ex = joint.example
    m, n, p = ex.sizes
    structure = _structure(m, n, p)
    extra = Fraction(0)
    coefficient_inputs = 8 * (m * n + n * p)
    for i, (a, a0) in enumerate(zip(inputs, ex.inputs)):
        if i >= coefficient_inputs:
            continue                                   # C enters c only
        reach = SCAN if i in free_inputs else abs(a - a0) + ROUNDING
        if reach > ROUNDING:
            norm = 1 if structure.partial_permutation else int((structure.m_index == i).sum())
            extra += (reach - ROUNDING) * norm
    d = perturbation_norm_bound(m, n, p, ROUNDING) + extra
    return _positive_definite(ex.key, to_fraction(d)), to_fraction(d)


# --- confirming: one rounding, and its exact solution -------------------------------------------

def _exact_solution(ex: Example, inputs) -> list[Fraction]:
    mats = ex.matrices(inputs)
    solution = solve_axyb(mats["A"], mats["B"], mats["C"])
    return [to_fraction(v) for v in _stack(solution.X, solution.Y).ravel()]


def _candidate_rounding(ex: Example, outputs, free_outputs=(), rounds: int = 4):
    """A rounding of the inputs whose exact solution explains the printed outputs, or None.

    HiGHS proposes it from the linearization of (i), (ii) (no remainder) with the widest margin
    inside the output boxes; the exact solution there is computed over Q; when some entry
    misses, the linearization is redone at that exact point (a Newton step)."""
    from scipy.optimize import linprog

    structure = _structure(*ex.sizes)
    a_printed = np.array([float(v) for v in ex.inputs])
    p = np.array([float(v) for v in outputs])
    h = float(ROUNDING)
    ref_a = a_printed.copy()
    M, c, N = _assemble_float(structure, ref_a)
    ref_x = np.linalg.pinv(M) @ c
    ref_x = np.where([j in free_outputs for j in range(len(p))], ref_x, p)
    cols, inputs = len(p), len(ex.inputs)
    tried = []
    for attempt in range(rounds):
        M, c, N = _assemble_float(structure, ref_a)
        D1 = np.zeros((M.shape[0], inputs))
        np.add.at(D1, (np.nonzero(structure.m_index >= 0)[0], structure.m_index[structure.m_index >= 0]),
                  (structure.m_sign * ref_x[None, :])[structure.m_index >= 0])
        np.add.at(D1, (np.arange(M.shape[0]), structure.c_index), -structure.c_sign)
        D2 = np.zeros((N.shape[0], inputs))
        np.add.at(D2, (np.nonzero(structure.n_index >= 0)[0], structure.n_index[structure.n_index >= 0]),
                  (structure.n_sign * ref_x[None, :])[structure.n_index >= 0])
        A_eq = np.hstack([np.vstack([np.hstack([M, D1]), np.hstack([N, D2])]), np.zeros((M.shape[0] + N.shape[0], 1))])
        b_eq = np.concatenate([c - M @ ref_x, -N @ ref_x])
        bounded = [j for j in range(cols) if j not in free_outputs]
        A_ub = np.zeros((2 * len(bounded), cols + inputs + 1))
        b_ub = np.zeros(2 * len(bounded))
        for k, j in enumerate(bounded):
            A_ub[2 * k, j], A_ub[2 * k, -1], b_ub[2 * k] = 1.0, 1.0, p[j] + h - ref_x[j]
            A_ub[2 * k + 1, j], A_ub[2 * k + 1, -1], b_ub[2 * k + 1] = -1.0, 1.0, -(p[j] - h - ref_x[j])
        bounds = [(None, None)] * cols + [(lo - r, hi - r) for lo, hi, r in
                                          zip(a_printed - h * (1 - 1e-9), a_printed + h * (1 - 1e-9), ref_a)] + \
                 [(None, h)]
        objective = np.zeros(cols + inputs + 1)
        objective[-1] = -1.0
        result = linprog(objective, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=bounds, method="highs")
        if result.status != 0:
            return None, tried
        proposed = ref_a + result.x[cols:cols + inputs]
        rounding = []
        for value, a0 in zip(proposed, ex.inputs):
            q = Fraction(round(float(value) * 10**9), 10**9)
            rounding.append(min(max(q, a0 - ROUNDING), a0 + ROUNDING))
        x = _exact_solution(ex, rounding)
        miss = max((abs(x[j] - outputs[j]) for j in range(cols) if j not in free_outputs), default=Fraction(0))
        tried.append({"round": attempt + 1, "lp_margin": f"{-result.fun:.3e}", "largest_miss": f"{float(miss):.6f}"})
        if miss <= ROUNDING:
            return (rounding, x), tried
        ref_a = np.array([float(v) for v in rounding])
        ref_x = np.array([float(v) for v in x])
    return None, tried


# --- the joint test -------------------------------------------------------------------------------

@dataclass(frozen=True)
class JointResult:
    status: str                 # "explained", "not explained" or "undecided"
    record: dict                # JSON-ready certificate and numbers
    reason: str = ""


def joint_test(key: str, outputs=None, inputs=None, free_outputs=(), confirm: bool = True) -> JointResult:
    """Does one rounding of ``inputs`` (default: the printed ones) explain every ``outputs`` entry
    (default: the printed ones) within +-0.005?  Entries in ``free_outputs`` are left free."""
    joint = _joint(key)
    ex = joint.example
    outputs = list(ex.outputs if outputs is None else outputs)
    inputs = list(ex.inputs if inputs is None else inputs)
    kept, d = _rank_kept(joint, inputs)
    base = {"outputs": len(outputs), "inputs": len(inputs), "free outputs": [ex.output_labels[j] for j in free_outputs],
            "rank certificate": f"lambda_min(M0 M0^T) > d^2 with d = {float(d):.4f} >= ||M(a) - M0||_2 over the "
                                f"input box: {kept}"}
    if not kept:
        return JointResult("undecided", base, "M(a) may lose full row rank inside the input box")
    problem, remainder = _relaxed(joint, outputs, inputs, free_outputs)
    base["largest certified remainder of a row"] = f"{float(max(remainder)):.3e}"
    answer = decide(problem)
    if answer.status == "infeasible":
        record = {**base, "relaxed LP": "infeasible", "farkas": answer.certificate.as_record(problem.row_names),
                  "lp_margin": f"{answer.lp_margin:.3e}"}
        return JointResult("not explained", record, "no rounding of the inputs explains every printed entry "
                                                    "(Farkas certificate, verified exactly)")
    if not confirm:
        return JointResult("undecided", {**base, "relaxed LP": answer.status}, "not confirmed (confirm=False)")
    found, tried = _candidate_rounding(ex, outputs, free_outputs)
    base["search"] = tried
    if found is None:
        return JointResult("undecided", {**base, "relaxed LP": answer.status},
                           "the relaxation is feasible but no explaining rounding was found")
    rounding, x = found
    xi = [xv - r for xv, r in zip(x, ex.outputs)]
    delta = [a - a0 for a, a0 in zip(rounding, ex.inputs)]
    explained_outputs = [x[j] if j in free_outputs else outputs[j] for j in range(len(x))]
    on_relaxed = FeasiblePoint(tuple(xi + delta)).verify(_relaxed(joint, explained_outputs, inputs)[0])
    if not on_relaxed:
        raise ArithmeticError("an exact solution violates the relaxed rows: the remainder bound is wrong")
    misses = [abs(xv - o) for j, (xv, o) in enumerate(zip(x, outputs)) if j not in free_outputs]
    record = {**base, "relaxed LP": answer.status,
              "rounding": {label: str(v) for label, v in zip(ex.input_labels, rounding)},
              "largest |delta|": str(max(abs(v) for v in delta)),
              "exact solution at the rounding (12 digits shown; checked exactly)":
                  {label: f"{float(v):.12f}" for label, v in zip(ex.output_labels, x)},
              "largest |x - printed|": f"{float(max(misses)):.6f}",
              "the point satisfies the relaxed rows exactly": on_relaxed}
    return JointResult("explained", record)


def _thresholds(key: str, which: str) -> list[dict]:
    """Per entry (``which`` = "outputs" or "inputs") and direction: a certified bound on how far the
    entry can move with every other printed entry still explained, and the move it is sure to catch."""
    joint = _joint(key)
    ex = joint.example
    count = joint.outputs if which == "outputs" else joint.inputs
    labels = ex.output_labels if which == "outputs" else ex.input_labels
    rows = []
    for k in range(count):
        free = dict(free_outputs=(k,)) if which == "outputs" else dict(free_inputs=(k,))
        if which == "inputs" and not _rank_kept(joint, ex.inputs, (k,))[0]:
            rows.append({"entry": labels[k], "certified": False, "why": "rank not certified over the scan box"})
            continue
        problem, _ = _relaxed(joint, ex.outputs, ex.inputs, **free)
        column = k if which == "outputs" else joint.outputs + k
        c = [Fraction(0)] * problem.shape[1]
        c[column] = Fraction(1)
        high = upper_bound(problem, c)
        low = lower_bound(problem, c)
        if high is None or low is None:
            rows.append({"entry": labels[k], "certified": False, "why": "LP failed"})
            continue
        up = high.value + ROUNDING
        down = -low[0] + ROUNDING
        rows.append({"entry": labels[k], "certified": True, "up": up, "down": down,
                     "up_lp": high.attained + float(ROUNDING), "down_lp": low[1].attained + float(ROUNDING)})
    return rows


def detection_thresholds(key: str, which: str = "outputs") -> dict:
    """The scan of :func:`_thresholds` summarized: the example's detection threshold is the largest
    certified move over every entry and direction (valid for moves up to SCAN - ROUNDING)."""
    rows = _thresholds(key, which)
    certified = [r for r in rows if r["certified"]]
    if len(certified) != len(rows):
        return {"certified": False, "uncertified entries": [r["entry"] for r in rows if not r["certified"]]}
    top = max(certified, key=lambda r: max(r["up"], r["down"]))
    low = min(certified, key=lambda r: min(r["up"], r["down"]))
    threshold = max(top["up"], top["down"])
    return {"certified": True, "threshold_decimal": f"{float(threshold):.4f}",
            "threshold_upper_bound": str(Fraction(math.ceil(threshold * 10**6), 10**6)),
            "hardest entry": top["entry"], "easiest entry": low["entry"],
            "smallest entry threshold": f"{float(min(low['up'], low['down'])):.4f}",
            "valid for moves up to": str(SCAN - ROUNDING),
            "per entry": {r["entry"]: [f"+{float(r['up']):.4f}", f"-{float(r['down']):.4f}"] for r in certified}}


def _unexplained(key: str) -> dict:
    """Which printed entries cannot be explained together with the others?  Each entry in turn is
    freed; an entry whose freeing makes the rest explained (an exhibited rounding) while the full
    set is not (Farkas) is listed by name, with the range the other entries force it into."""
    joint = _joint(key)
    ex = joint.example
    culprits = []
    for k in range(joint.outputs):
        problem, _ = _relaxed(joint, ex.outputs, ex.inputs, free_outputs=(k,))
        if decide(problem).status == "infeasible":
            continue                                  # freeing k alone does not help
        rest = joint_test(key, free_outputs=(k,))
        if rest.status != "explained":
            continue
        c = [Fraction(0)] * problem.shape[1]
        c[k] = Fraction(1)
        high, low = upper_bound(problem, c), lower_bound(problem, c)
        forced = None if high is None or low is None else \
            [f"{float(ex.outputs[k] + low[0]):.4f}", f"{float(ex.outputs[k] + high.value):.4f}"]
        culprits.append({"entry": ex.output_labels[k], "printed": str(ex.outputs[k]),
                         "value at the explaining rounding": rest.record[
                             "exact solution at the rounding (12 digits shown; checked exactly)"][ex.output_labels[k]],
                         "range forced by the other entries (certified)": forced,
                         "largest |x - printed| of the other entries there": rest.record["largest |x - printed|"]})
    return {"entries that cannot be explained": [row["entry"] for row in culprits], "details": culprits}


def _scope(ex: Example, result: JointResult, extra: str = "") -> str:
    remainder = result.record.get("largest certified remainder of a row", "?")
    return (f"joint consistency: one rounding of the {len(ex.inputs)} printed inputs (each within +-0.005) must "
            f"explain all {len(ex.outputs)} printed outputs (each within +-0.005); relaxation of (i) AX - YB = C and "
            f"(ii) x orthogonal to the null pairs (WB, AW), certified bilinear remainder <= {remainder} per row, "
            f"decided by exact certificates (a Farkas certificate, or an exhibited rounding with its exact "
            f"solution){extra}")


def _joint_check(key: str, mutation: tuple | None = None):
    """The deciding check: ``mutation`` None (the printed numbers), or (``"output"``/``"input"``,
    index, move) for a mutant."""
    def run(context: CheckContext) -> CheckResult:
        ex = example(key)
        if mutation is not None and ex.sizes != _SIZES[key]:
            raise ValueError(f"{key} is {ex.sizes}, but its mutants were named for {_SIZES[key]}")
        outputs, inputs = list(ex.outputs), list(ex.inputs)
        moved = None
        if mutation is not None:
            kind, index, move = mutation
            target = outputs if kind == "output" else inputs
            target[index] += move
            labels = ex.output_labels if kind == "output" else ex.input_labels
            moved = f"{labels[index]} moved by {'+' if move > 0 else ''}{move} (printed {target[index] - move})"
        result = joint_test(key, outputs, inputs)
        evidence = {"joint": dict(result.record)}
        if "farkas" in result.record:               # the full certificate goes with the counterexample
            farkas = result.record["farkas"]
            evidence["joint"]["farkas"] = {k: farkas[k] for k in ("kind", "gap", "support")}
        if moved:
            evidence["mutation"] = moved
        extra = ""
        if mutation is None and result.status == "explained":
            scans = {"outputs": detection_thresholds(key, "outputs")}
            if not context.quick:
                scans["inputs"] = detection_thresholds(key, "inputs")
            evidence["detection threshold"] = scans
            parts = []
            for which, scan in scans.items():
                if scan.get("certified"):
                    parts.append(f"{which}: every single printed {which[:-1]} moved by more than "
                                 f"{scan['threshold_decimal']} (up to {float(SCAN - ROUNDING):g}) is refuted "
                                 f"(hardest: {scan['hardest entry']})")
                else:
                    parts.append(f"{which}: threshold scan not certified")
            if context.quick:
                parts.append("input scan skipped (--quick)")
            extra = "; detection threshold, " + "; ".join(parts)
        if mutation is None and key == "ex4.4/general" and result.status == "not explained":
            evidence["unexplained"] = _unexplained(key)
        scope = _scope(ex, result, extra)
        if result.status == "not explained":
            counter = {"part": "one rounding of the inputs explains every printed entry",
                       "farkas": result.record["farkas"], **({"mutation": moved} if moved else {})}
            reason = result.reason
            if "unexplained" in evidence:
                names = evidence["unexplained"]["entries that cannot be explained"]
                counter["entries that cannot be explained"] = names
                reason += "; cannot be explained: " + (", ".join(names) or "no single entry")
            return CheckResult("refuted", scope, "exact", evidence, counter, 1, reason)
        if result.status == "explained":
            return CheckResult("confirmed", scope, "exact", evidence, None, 1)
        return CheckResult("inconclusive", scope, "exact", evidence, None, 1, result.reason)
    return run


def _residual_check(key: str, move: Fraction = Fraction(0)):
    """The printed residual: every rounding of the inputs gives a consistent system (full row rank,
    certified), so the minimal residual is 0 and a float64 solve attains rounding-error size."""
    def run(context: CheckContext) -> CheckResult:
        ex = example(key)
        claimed = Fraction(ex.residual) + move
        kept, d = _rank_kept(_joint(key), ex.inputs)
        mats = {k: v.to_tier(FLOAT64) for k, v in ex.matrices().items()}
        floating = solve_axyb(mats["A"], mats["B"], mats["C"])
        evidence = {"claimed residual": str(float(claimed)), "full row rank over the whole input box": kept,
                    "float64 residual_FR of Algorithm 4.1": f"{floating.residual:.3e}",
                    "floating-point size": f"<= {RESIDUAL_FLOAT_LEVEL:g}"}
        scope = ("the system [U V] z = c has full row rank for every rounding of the inputs (exact certificate), so "
                 "its minimal residual is 0; a printed residual must be of floating-point size")
        if not kept:
            return CheckResult("inconclusive", scope, "exact", evidence, None, 1, "rank not certified over the box")
        if float(claimed) <= RESIDUAL_FLOAT_LEVEL:
            return CheckResult("confirmed", scope, "exact", evidence, None, 1)
        counter = {"part": "the printed residual", **evidence,
                   "why": "every rounding of the inputs gives a consistent system, so no computation of the "
                          "minimal-norm solution has a residual of this size"}
        return CheckResult("refuted", scope, "exact", evidence, counter, 1,
                           f"the residual {float(claimed):.3g} is not attainable: the system is consistent")
    return run


#: sizes (m, n, p) of the examples, for naming mutants without reading the files
_SIZES = {"ex4.2": (2, 2, 2), "ex4.4/general/corrected": (2, 2, 2)}


def _move_text(move: Fraction) -> str:
    return ("+" if move > 0 else "-") + f"{float(abs(move)):g}"


def example_mutants(key: str) -> tuple[Mutant, ...]:
    """A mutant per printed number and direction: every output entry moved by 0.05, every input
    entry by 0.2 (the inputs are determined by the outputs only to about 0.15, see the input scan),
    and the printed residual moved by 0.05."""
    m, n, p = _SIZES[key]
    mutants = []
    for k, label in enumerate(_labels(n, p, m)):
        for move in (OUTPUT_MOVE, -OUTPUT_MOVE):
            mutants.append(Mutant(f"entry-{_slug(label)}{_move_text(move)}", "move-number",
                                  f"printed {label} moved by {_move_text(move)}",
                                  (Check("joint consistency of the printed numbers", "exact",
                                         _joint_check(key, ("output", k, move))),)))
    for i, label in enumerate(_input_labels({"A": (m, n), "B": (n, p), "C": (m, p)})):
        for move in (INPUT_MOVE, -INPUT_MOVE):
            mutants.append(Mutant(f"input-{_slug(label)}{_move_text(move)}", "move-number",
                                  f"printed input {label} moved by {_move_text(move)}",
                                  (Check("joint consistency of the printed numbers", "exact",
                                         _joint_check(key, ("input", i, move))),)))
    mutants.append(Mutant("residual+0.05", "move-number", "printed residual moved by +0.05",
                          (Check("the printed residual", "exact", _residual_check(key, OUTPUT_MOVE)),)))
    return tuple(mutants)


# --- entry by entry (the earlier test, kept as evidence) ------------------------------------------

def _compare(printed: np.ndarray, exact: np.ndarray, bound: list[Fraction], labels: list[str]) -> tuple[list, list]:
    table, mismatches = [], []
    for k, label in enumerate(labels):
        p, e = to_fraction(printed[k, 0]), to_fraction(exact[k, 0])
        allowed = bound[k] + ROUNDING
        ok = abs(p - e) <= allowed
        row = {"entry": label, "printed": f"{float(p):.2f}", "ours": f"{float(e):.6f}",
               "movement_bound": f"{float(bound[k]):.4f}", "allowed": f"{float(allowed):.4f}",
               "difference": f"{float(abs(p - e)):.4f}", "within_rounding": bool(abs(p - e) <= ROUNDING),
               "match": bool(ok)}
        table.append(row)
        if not ok:
            mismatches.append(row)
    return table, mismatches


def _general_bound(data: dict):
    A, B = data["A"], data["B"]
    (m, n), p = A.shape, B.shape[1]
    return certified_perturbation_bound(lambda x: (coefficient_matrix(x["A"], x["B"]), rhs_vector(x["C"])),
                                        {k: data[k] for k in "ABC"}, ROUNDING,
                                        perturbation_norm_bound(m, n, p, ROUNDING))


def _ex42_entrywise(context: CheckContext) -> CheckResult:
    data = _load("axyb-ex4.2.txt")
    printed = _load("axyb-ex4.2-printed-solution.txt")
    A, B, C = data["A"], data["B"], data["C"]
    (m, n), p = A.shape, B.shape[1]
    exact = solve_axyb(A, B, C, certify=True)
    bound = _general_bound(data)
    z = _stack(exact.X, exact.Y)
    if not (z == bound.solution).all():
        raise ArithmeticError("the saddle-point solution differs from the pseudoinverse solution")
    table, mismatches = _compare(_stack(printed["X"], printed["Y"]), z, bound.bound, _labels(n, p, m))
    printed_form = solve_axyb(A, B, C, form="printed")
    far = sum(1 for r in table if not r["within_rounding"])
    remainder = [b - f for b, f in zip(bound.bound, bound.first_order)]
    evidence = {
        "comparison": table,
        "certificate": exact.certificate,
        "exact_residual_FR_squared": str(exact.residual),
        "printed_X_Y_residual_FR": f"{float(residual_fr(*(M.to_tier(FLOAT64) for M in (A, B, C, printed['X'], printed['Y'])))):.3e}",
        "printed_formula_N1_residual_FR_squared": str(printed_form.residual),
        "source_of_printed_numbers": "The printed X, Y agree with the minimal-norm solution computed with the "
                                     "corrected N1 (every entry within the certified bound); the printed N1 of "
                                     "Theorem 3.5 gives a pair with a nonzero residual, so it did not produce them.",
        "entries_beyond_output_rounding": far,
        "max_movement_bound": f"{float(max(bound.bound)):.4f}",
        "max_second_order_remainder_of_the_linearized_solution_map": f"{float(max(remainder)):.4f}",
        "contraction": f"{float(bound.contraction):.3f}",
        "note": "Each entry may use its own rounding of the inputs here; the joint check decides.",
    }
    scope = (f"entry by entry: exact solution of the printed 2-decimal data; {len(table)} entries compared; certified "
             f"movement bound for inputs moved by <= 0.005 ({bound.parameters} input components, {bound.form} saddle "
             f"point, contraction {float(bound.contraction):.3f}); {far} entries differ by more than 0.005 but lie "
             f"within the bound")
    if mismatches or not exact.consistent:
        counter = {"mismatches": mismatches, "consistent": exact.consistent}
        return CheckResult("refuted", scope, "exact", evidence, counter, len(table),
                           f"{len(mismatches)} printed entries lie outside the certified bound")
    return CheckResult("confirmed", scope, "exact", evidence, None, len(table))


# --- Example 4.4: the Hermitian claim ------------------------------------------------------------

def _ex44_hermitian(context: CheckContext) -> CheckResult:
    data = _load("axyb-ex4.4.txt")
    printed = _load("axyb-ex4.4-printed-solution.txt")
    A, B, C = data["A"], data["B"], data["C"]
    X, Y = printed["X"], printed["Y"]
    n = A.shape[0]
    hermitian = {"X": X.H.exactly_equals(X), "Y": Y.H.exactly_equals(Y)}
    deviation = {k: f"{M.H.max_abs_difference(M):.2f}" for k, M in (("X", X), ("Y", Y))}
    exact = solve_axyb_hermitian(A, B, C, certify=True)
    ls_residual = float(exact.residual) ** 0.5
    general = solve_axyb(A, B, C, certify=True)
    bound = _general_bound(data)
    table, mismatches = _compare(_stack(X, Y), _stack(general.X, general.Y), bound.bound, _labels(n, n, n))
    evidence = {
        "printed_X_is_Hermitian": hermitian["X"], "printed_Y_is_Hermitian": hermitian["Y"],
        "max |M^H - M| of the printed matrices": deviation,
        "hermitian_system_certificate": exact.certificate,
        "hermitian_least_squares_residual_FR": f"{ls_residual:.6f}",
        "claimed_residual_FR": "1.67e-14",
        "residual_note": "The Hermitian system for the printed data is inconsistent (exact ranks differ), so no "
                         "Hermitian pair has a residual below the least-squares value above.",
        "what_the_printed_numbers_are": "The printed X, Y are compared with the general (non-Hermitian) minimal "
                                        "F^R-norm solution of Algorithm 4.1 on the same data: "
                                        f"{len(table) - len(mismatches)} of {len(table)} entries agree within the "
                                        "certified bound; claims axyb:ex4.4/general and /general/corrected decide "
                                        "that jointly.",
        "comparison_with_general_solution": table,
        "general_solution_certificate": general.certificate,
    }
    scope = (f"exact: Hermitian test of the printed X, Y; exact rank certificate of the Hermitian system "
             f"{exact.certificate['shape']}; least-squares residual; comparison with Algorithm 4.1 under a certified "
             f"0.005 input-rounding bound")
    failures = []
    if not all(hermitian.values()):
        failures.append("the printed 'Hermitian solution' is not Hermitian")
    if not exact.consistent and ls_residual > 1e-6:
        failures.append(f"the Hermitian system is inconsistent: no Hermitian pair has residual below {ls_residual:.4f}, "
                        "not 1.67e-14")
    if failures:
        counter = {"findings": failures, "printed_X": deviation["X"], "printed_Y": deviation["Y"],
                   "certificate": exact.certificate, "least_squares_residual": f"{ls_residual:.6f}"}
        return CheckResult("refuted", scope, "exact", evidence, counter, 1, "; ".join(failures))
    return CheckResult("confirmed", scope, "exact", evidence, None, 1)


def claims() -> list[Claim]:
    reading = "Inputs parsed exactly as 2-decimal rationals from examples/axyb-ex4.*.txt; printed outputs likewise."
    joint = "Joint consistency: one rounding of the inputs explains every printed entry (exact certificates)."
    return [
        Claim(id="axyb:ex4.2", title="Example 4.2: the printed minimal F^R-norm solution of a 2 x 2 instance",
              statement=r"For the printed $A, B, C\in\mathbb{DQ}^{2\times2}$, Algorithm 4.1 gives the printed $X, Y$ "
                        r"with $\|AX-YB-C\|_{F^R}=6.80\times10^{-15}$.",
              expected=Verdict.CONFIRMED, reading=reading, uses=("axyb:alg4.1/corrected",),
              checks=(Check("joint consistency of the printed numbers", "exact", _joint_check("ex4.2"), joint),
                      Check("the printed residual", "exact", _residual_check("ex4.2"),
                            "Full row rank over the input box; the residual is of floating-point size."),
                      Check("printed X, Y entry by entry against a certified rounding bound", "exact",
                            _ex42_entrywise, "Exact minimal-norm solution; certified movement bound per entry.",
                            role="corroborate")),
              mutants=example_mutants("ex4.2")),
        Claim(id="axyb:ex4.4", title="Example 4.4: the printed minimal F^R-norm Hermitian solution",
              statement=r"For the printed $A, B, C\in\mathbb{DQ}^{2\times2}$, Algorithm 4.3 gives the printed "
                        r"Hermitian $X, Y$ with $\|AX-YB-C\|_{F^R}=1.67\times10^{-14}$.",
              expected=Verdict.REFUTED, reading=reading, uses=("axyb:alg4.3", "axyb:ex4.4/general"),
              checks=(Check("printed X, Y are Hermitian and attain the residual", "exact", _ex44_hermitian,
                            "Hermitian test, exact rank certificate, least-squares residual, what the numbers are."),)),
        Claim(id="axyb:ex4.4/general",
              title="Example 4.4: the printed X, Y are the general minimal F^R-norm solution (Algorithm 4.1)",
              statement=r"For the printed $A, B, C$ of Example 4.4, the printed $X, Y$ are, to their 2-decimal "
                        r"rounding, the minimal $F^R$-norm solution of $AX-YB=C$ (Algorithm 4.1), with "
                        r"$\|AX-YB-C\|_{F^R}=1.67\times10^{-14}$.",
              expected=Verdict.REFUTED, uses=("axyb:alg4.1/corrected",),
              reading=reading + " What the printed numbers are, since they are not Hermitian (axyb:ex4.4).",
              checks=(Check("joint consistency of the printed numbers", "exact", _joint_check("ex4.4/general"),
                            joint + " Entries that cannot be explained are named."),
                      Check("the printed residual", "exact", _residual_check("ex4.4/general"),
                            "Full row rank over the input box; the residual is of floating-point size."))),
        Claim(id="axyb:ex4.4/general/corrected",
              title="Example 4.4, corrected: with X[1,1] st.i = -0.09 the printed X, Y are Algorithm 4.1's solution",
              statement=r"With the entry $(X_{11})_{st}$'s $i$-part read as $-0.09$ (printed $+0.09$), the printed "
                        r"$X, Y$ of Example 4.4 are, to their rounding, the minimal $F^R$-norm solution of "
                        r"$AX-YB=C$ for the printed $A, B, C$.",
              form="corrected", expected=Verdict.CONFIRMED, uses=("axyb:alg4.1/corrected",),
              reading=reading + " The sign of X[1,1] st.i is read as a typo (axyb:ex4.4/general names that entry).",
              checks=(Check("joint consistency of the printed numbers", "exact",
                            _joint_check("ex4.4/general/corrected"), joint),
                      Check("the printed residual", "exact", _residual_check("ex4.4/general/corrected"),
                            "Full row rank over the input box; the residual is of floating-point size.")),
              mutants=example_mutants("ex4.4/general/corrected")),
    ]
