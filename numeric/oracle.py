"""Reference oracle: exact test vectors for dual quaternion matrix equations (``dqverify.vectors/1``).

Every vector has exact rational inputs and, for each output, the exact rational answer (solved in
the :data:`numeric.tiers.EXACT` tier) where it exists, 50-significant-digit decimals and a
certified bound on ``|decimal - true value|``.  An output without an exact rational value (a
square root) is enclosed with ball arithmetic (:func:`numeric.tiers.ball_tier`); its bound is the
ball radius plus the decimal rounding.

Each vector states a tolerance policy for a float64 implementation::

    tolerance = c * cond**cond_power * 2**-52 * scale + bound

and an answer passes when ``max |candidate - reference|`` over every entry and component of
every output is at most the tolerance (integer outputs must be equal).  ``cond`` is the 2-norm
condition number ``sigma_max / sigma_min_nonzero`` of the real system matrix, computed in mpmath
at 30 digits from the exact rationals (the ranks come from the exact tier).

:func:`build_corpus` generates the vectors; :func:`float64_answers` runs this project's own
float64 solvers on one vector (a candidate implementation used by the tests).
"""
from __future__ import annotations

import decimal
import math
from fractions import Fraction
from typing import Any, Callable, Sequence

import mpmath
import numpy as np

from dqverify.conventions import PSI_PRINTED_PATTERN
from dqverify.schemas import VECTORS_SCHEMA

from .matrices import DQMatrix, QMatrix
from .tiers import EXACT, FLOAT64, ball_tier, to_fraction

__all__ = [
    "SCHEMA_ID", "COMPONENTS", "DIGITS", "UNIT_ROUNDOFF", "FAMILIES", "VECTOR_SCHEMA",
    "build_corpus", "build_family", "float64_answers", "reference_array", "decode_value",
    "grade_vector", "frac_str", "decimal_str", "DEFINITIONS", "FAMILY_DOCS", "LARGE_SIZES",
]

SCHEMA_ID = VECTORS_SCHEMA
COMPONENTS = ["st.1", "st.i", "st.j", "st.k", "I.1", "I.i", "I.j", "I.k"]
DIGITS = 50
UNIT_ROUNDOFF = FLOAT64.eps
FAMILIES = ("axyb", "axyb-hermitian", "dqsys", "products", "qrank-pinv", "dq-eig", "handeye", "dq-exp-log")
_NCOMP = {"dq": 8, "q": 4}


# --- what every family computes: the corpus README is written from these (issue #18) -----------------
#: The definitions a stranger needs to compute every output from the inputs alone.  The corpus
#: README prints them; ``tests/test_oracle_readme.py`` builds a passing candidate from them.
DEFINITIONS = """\
- **Quaternions.** `q = q0 + q1 i + q2 j + q3 k` with `i^2 = j^2 = k^2 = ijk = -1`, so
  `ij = k = -ji`, `jk = i = -kj`, `ki = j = -ik`. Products do not commute.
  The conjugate is `conj(q) = q0 - q1 i - q2 j - q3 k`.
- **Dual quaternions.** `p = st + I eps` with quaternions `st` (standard part) and `I` (dual part),
  `eps^2 = 0` and `eps` commuting with everything: `(a + b eps)(c + d eps) = ac + (ad + bc) eps`.
  The conjugate is `conj(st) + conj(I) eps` (both parts conjugated). Components are stored in the
  order `[st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]`; a quaternion (`type` `q`) has the first four.
- **Matrices.** `(XZ)_ij = sum_k X_ik Z_kj`, keeping the order of every factor. `X^H` is the
  conjugate transpose: `(X^H)_ij = conj(X_ji)`. X is **Hermitian** when `X^H = X` (then the
  diagonal entries have only the components `st.1` and `I.1`).
- **The F^R-norm.** `||X||_FR = sqrt(||X_st||_F^2 + ||X_I||_F^2)`: the square root of the sum of
  the squares of all 8 real components of all entries (paper axyb, Section 2.1). For a quaternion
  matrix it is the ordinary Frobenius norm of its 4 components.
- **Real representation.** `R(Q)` of an m x n quaternion matrix `Q = Q0 + Q1 i + Q2 j + Q3 k` is the
  4m x 4n real block matrix
  `[[Q0, -Q1, -Q2, -Q3], [Q1, Q0, -Q3, Q2], [Q2, Q3, Q0, -Q1], [Q3, -Q2, Q1, Q0]]`
  (blocks m x n; `R(QZ) = R(Q) R(Z)` and `R(Q^H) = R(Q)^T`).
  `psi(X) = [[R(X_st), 0], [R(X_I), R(X_st)]]` (8m x 8n, paper axyb, Definition 2.1) and
  `psi_c(X)` is its first block column: the 8 components stacked, `[X_st.1; X_st.i; ...; X_I.k]`
  (8m x n).
- **Minimal-norm least squares.** Every linear problem below is a real linear system `M z = c` in
  the real components of its unknowns. Its answer is `z = M^+ c`: among the `z` that minimize
  `||M z - c||_2` (all of them solve it when the system is consistent) the one of least
  `||z||_2`. For matrix unknowns `||z||_2^2` is the sum of their squared F^R-norms, so the answer
  is the least-squares solution of minimal F^R-norm. Build `M` column by column by applying the
  map to each unit unknown, and solve with any SVD-based pseudoinverse.
"""

#: family -> the problem and, per output, ``(kind, meaning)``; ``kind`` says whether an output is
#: a matrix, a norm (not squared), an integer or a list of eigenvalues.
FAMILY_DOCS: dict[str, dict] = {
    "axyb": {
        "problem": "Given dual quaternion matrices A (m x n), B (n x p) and C (m x p), find X (n x p) and "
                   "Y (m x n) that minimize `||AX - YB - C||_FR` and, among those, minimize "
                   "`||X||_FR^2 + ||Y||_FR^2` (paper axyb, Theorem 3.5 with corrected signs). The unknown "
                   "vector is `z = (every component of X; every component of Y)` and `M z` lists the "
                   "components of `AX - YB`. `details.consistent` says whether `AX - YB = C` is solvable.",
        "outputs": {"X": ("matrix", "dual quaternion n x p: the minimal-norm (least-squares) X"),
                    "Y": ("matrix", "dual quaternion m x n: the minimal-norm (least-squares) Y"),
                    "residual_FR": ("norm", "only in inconsistent vectors: `||AX - YB - C||_FR` at the answer, "
                                            "the norm itself, NOT its square (a square root, so `exact` is null; "
                                            "`details.residual_FR_squared` holds the exact square)")},
    },
    "axyb-hermitian": {
        "problem": "As `axyb` with A, B, C square (n x n) and X, Y restricted to Hermitian matrices: minimize "
                   "`||AX - YB - C||_FR` over Hermitian X and Y, then `||X||_FR^2 + ||Y||_FR^2` (paper axyb, "
                   "Theorem 3.6, corrected). Brute force: with the orthogonal projection "
                   "`herm(X) = (X + X^H) / 2`, the map `z -> AX' - Y'B` with `X' = herm(X)`, `Y' = herm(Y)` "
                   "has matrix `M P`; the answer is `herm` of `(M P)^+ c` (equal to it).",
        "outputs": {"X": ("matrix", "Hermitian dual quaternion n x n"),
                    "Y": ("matrix", "Hermitian dual quaternion n x n"),
                    "residual_FR": ("norm", "only in inconsistent vectors: `||AX - YB - C||_FR` (the norm, not "
                                            "its square)")},
    },
    "dqsys": {
        "problem": "The system `AX = B, XC = D` (either equation may be absent: the inputs say which). A is "
                   "m x n, B m x k, C k x q, D n x q, the unknown X n x k. Minimize "
                   "`||AX - B||_FR^2 + ||XC - D||_FR^2`, then `||X||_FR` (paper dqsys): `M z` stacks the "
                   "components of `AX` and then of `XC`.",
        "outputs": {"X": ("matrix", "dual quaternion n x k: the minimal-norm (least-squares) solution")},
    },
    "products": {
        "problem": "Exact products and representations of X and Z (no solving; `type` `q` inputs are "
                   "quaternion matrices).",
        "outputs": {"XZ": ("matrix", "the product XZ (same type as X)"),
                    "XH": ("matrix", "the conjugate transpose X^H"),
                    "psi_X": ("matrix", "dual quaternion X only: psi(X), real 8m x 8n"),
                    "psi_c_X": ("matrix", "dual quaternion X only: psi_c(X), real 8m x n"),
                    "R_X": ("matrix", "quaternion X only: R(X), real 4m x 4n")},
    },
    "qrank-pinv": {
        "problem": "A quaternion matrix A (m x n). Its rank is `rank(R(A)) / 4` (R(A) has rank 4 r for "
                   "quaternion rank r). Its Moore-Penrose inverse A^+ (n x m) is the unique quaternion "
                   "matrix with `A A^+ A = A`, `A^+ A A^+ = A^+`, `(A A^+)^H = A A^+`, `(A^+ A)^H = A^+ A`; "
                   "`R(A^+) = R(A)^+`, so its 4 components are the first block column of `R(A)^+`.",
        "outputs": {"rank": ("integer", "the quaternion rank r (must be equal)"),
                    "pinv": ("matrix", "A^+, quaternion n x m")},
    },
    "dq-eig": {
        "problem": "A Hermitian dual quaternion matrix `A = A_st + A_I eps` (n x n) has n dual-number "
                   "eigenvalues `lambda + lambda_d eps` (paper sdqo, Theorem 2.1): the standard parts are "
                   "the eigenvalues of the quaternion Hermitian matrix A_st (real, each counted once per "
                   "quaternion eigenvector); for each distinct standard eigenvalue with orthonormal "
                   "quaternion eigenvectors U (n x k), the dual parts are the k eigenvalues of the Hermitian "
                   "`U^H A_I U`. In real terms: `R(A_st)` is symmetric and has each standard eigenvalue 4 "
                   "times; with Q an orthonormal basis (4n x 4k) of its eigenspace for one eigenvalue, "
                   "`Q^T R(A_I) Q` has each dual part 4 times. Order: descending by standard part, ties "
                   "descending by dual part.",
        "outputs": {"eigenvalues": ("list", "real 2 x n: row 0 the standard parts, row 1 the dual parts, "
                                            "column c the c-th eigenvalue in that order")},
    },
    "handeye": {
        "problem": "Noise-free hand-eye data: `A` and `B` are stacks (k x 4 x 4) of homogeneous rigid "
                   "transforms `[[R, t], [0 0 0 1]]`. Operation `handeye-axxb`: find the rigid X with "
                   "`A_i X = X B_i` for every i. Operation `handeye-axyb`: find rigid X and Y with "
                   "`A_i X = Y B_i`. The data are exact, so X (and Y) are unique: the null space of the "
                   "stacked linear equations in the entries of X (and Y), scaled so that the bottom-right "
                   "entry is 1.",
        "outputs": {"X": ("matrix", "4 x 4 homogeneous transform"),
                    "Y": ("matrix", "`handeye-axyb` only: 4 x 4 homogeneous transform")},
    },
    "dq-exp-log": {
        "problem": "Exponential and logarithm of one dual quaternion `x = a + b eps` (a 1 x 1 `dq` value: a = st, "
                   "b = I), in two conventions; the operation names the function and the convention "
                   "(`details.convention` repeats it). Notation: `alpha = |Im a|`, `u = Im a / alpha` (a unit "
                   "imaginary quaternion), and for a quaternion d, with `s = d.i u.i + d.j u.j + d.k u.k`: "
                   "`d_par = d.1 + s u` (its part in span{1, u}) and `d_perp = Im d - s u`. "
                   "**Power series** (paper sdqo, Section 3: the standard dual quaternion functions; "
                   "`e^q = cos|q| + (q/|q|) sin|q|` for imaginary q, (1)-(2)). Operation `dq-exp`: x is pure "
                   "(`st.1 = I.1 = 0`) and `exp(x) = sum_k x^k / k!`; in closed form "
                   "`exp(x) = e^a + eps (b_par e^a + (sin(alpha) / alpha) b_perp)` (`1 + b eps` when a = 0). "
                   "Operation `dq-log`: x is a unit dual quaternion `q + q_d eps` (`|q| = 1`, "
                   "`Re(conj(q) q_d) = 0`, q != -1) and `log(x)` is the principal logarithm, the unique pure "
                   "`a + b eps` with `exp(a + b eps) = x` and `|a| < pi`: `alpha = atan2(|Im q|, q.1)` in [0, pi), "
                   "`a = alpha u` with `u = Im q / |Im q|`, and `b = d_par conj(q) + (alpha / sin(alpha)) d_perp` "
                   "for `d = q_d` (`a = 0`, `b = q_d` when q = 1). "
                   "**Decoupled** (DQ Robotics' `exp` and `log`). Operation `dq-exp-decoupled`: "
                   "`exp_D(a + b eps) = e^a + (b e^a) eps`. Operation `dq-log-decoupled`: "
                   "`log_D(q + q_d eps) = alpha u + (q_d conj(q)) eps`, the same standard part as the principal "
                   "log (half the rotation angle theta = 2 alpha times the axis) and half the fixed-frame "
                   "translation `t = 2 q_d conj(q)` as dual part. Each convention is consistent with itself "
                   "(`exp_D(log_D(x)) = x`), but the two differ unless b (for the log: the translation) is parallel "
                   "to u or either is 0 (`details.conventions_agree`). Neither is paper sdqo's (9), "
                   "`ln x = (theta x_axis + eps p^b) / 2` with the body-frame `p^b = 2 conj(q) q_d`, which is the "
                   "power-series log only in that parallel case. No sign is normalized: the log is that of x "
                   "itself, not of -x (the same rigid motion). Every input is given in both conventions: "
                   "`details.same_input` names the vector of the other convention. Edge cases: small angle "
                   "(alpha = 1e-6 for exp, about 2e-7 for log), theta near pi and exactly pi, zero translation, pure translation (a = 0), "
                   "translation parallel to the axis, and theta near 2 pi (alpha near pi, where the principal log "
                   "is ill-conditioned: see `cond`).",
        "outputs": {"exp": ("matrix", "operations `dq-exp` and `dq-exp-decoupled`: exp(x), a unit dual quaternion "
                                      "(1 x 1)"),
                    "log": ("matrix", "operations `dq-log` and `dq-log-decoupled`: log(x), a pure dual quaternion "
                                      "(1 x 1, `st.1 = I.1 = 0`)")},
    },
}


# --- numbers ---------------------------------------------------------------------------------------
def frac_str(value: Any) -> str:
    """``"p/q"`` (or ``"p"``) of an exact rational.

    >>> frac_str(Fraction(-3, 4)), frac_str(2)
    ('-3/4', '2')
    """
    f = to_fraction(value)
    return str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"


def decimal_str(value: Fraction, digits: int = DIGITS) -> str:
    """``value`` correctly rounded to ``digits`` significant digits (half-even).

    >>> decimal_str(Fraction(1, 3), 5)
    '0.33333'
    """
    f = to_fraction(value)
    ctx = decimal.Context(prec=digits, rounding=decimal.ROUND_HALF_EVEN)
    d = ctx.divide(decimal.Decimal(f.numerator), decimal.Decimal(f.denominator))
    text = str(d)
    if "E" in text:
        text = format(d, "e") if abs(d.adjusted()) > 20 else format(d, "f")
    return text


def _upper_float(value: Fraction) -> float:
    """A float >= the nonnegative rational ``value``."""
    x = float(value)
    if Fraction(x) < value:
        x = math.nextafter(x, math.inf)
    return x


# --- encoding of values ---------------------------------------------------------------------------
def _fractions(array: np.ndarray) -> np.ndarray:
    out = np.empty(np.shape(array), dtype=object)
    for index, v in np.ndenumerate(np.asarray(array, dtype=object)):
        out[index] = to_fraction(v)
    return out


def _layout(kind: str, array: np.ndarray) -> np.ndarray:
    """Canonical array -> JSON layout: dq/q (c, m, n) -> rows, entries, components."""
    return np.transpose(array, (1, 2, 0)) if kind in _NCOMP else array


def _unlayout(kind: str, array: np.ndarray) -> np.ndarray:
    return np.transpose(array, (2, 0, 1)) if kind in _NCOMP else array


def encode_exact(kind: str, array: Any) -> dict:
    """A value with exact rationals: ``kind`` is ``dq`` (8, m, n), ``q`` (4, m, n) or ``real``."""
    fr = _fractions(array)
    laid = _layout(kind, fr)
    decimals = np.empty(laid.shape, dtype=object)
    exact = np.empty(laid.shape, dtype=object)
    bound = Fraction(0)
    for index, f in np.ndenumerate(laid):
        d = decimal_str(f)
        decimals[index] = d
        exact[index] = frac_str(f)
        bound = max(bound, abs(Fraction(d) - f))
    shape = list(fr.shape[1:]) if kind in _NCOMP else list(fr.shape)
    return {"type": kind, "shape": shape, "exact": exact.tolist(), "decimal": decimals.tolist(),
            "bound": _upper_float(bound), "bound_basis": "decimal rounding of the exact value"}


def encode_ball(value: Any) -> dict:
    """A real scalar enclosed by a ball (an ``arb``): no exact value, decimals of the midpoint."""
    mid = to_fraction(value)
    rad = to_fraction(value.rad())
    d = decimal_str(mid)
    bound = rad + abs(Fraction(d) - mid)
    return {"type": "real", "shape": [], "exact": None, "decimal": d, "bound": _upper_float(bound),
            "bound_basis": "ball arithmetic (python-flint arb, 200 bits): radius plus decimal rounding"}


def _encode_ball_matrix(M) -> dict:
    """A dual quaternion matrix of balls (``arb``): decimals of the midpoints, no exact value;
    the bound is the largest radius plus the decimal rounding."""
    laid = _layout("dq", np.asarray(M.data, dtype=object))
    decimals = np.empty(laid.shape, dtype=object)
    bound = Fraction(0)
    for index, value in np.ndenumerate(laid):
        mid = to_fraction(value)
        d = decimal_str(mid)
        decimals[index] = d
        bound = max(bound, to_fraction(value.rad()) + abs(Fraction(d) - mid))
    return {"type": "dq", "shape": list(M.shape), "exact": None, "decimal": decimals.tolist(),
            "bound": _upper_float(bound),
            "bound_basis": "ball arithmetic (python-flint arb, 200 bits): largest radius plus decimal rounding"}


def encode_int(value: int) -> dict:
    return {"type": "int", "shape": [], "exact": str(int(value)), "decimal": str(int(value)), "bound": 0.0,
            "bound_basis": "exact integer"}


def reference_array(value: dict) -> np.ndarray:
    """The canonical float64 array of an encoded value (dq/q: (c, m, n); real: its shape)."""
    arr = np.vectorize(lambda s: float(Fraction(s)), otypes=[float])(np.asarray(value["decimal"], dtype=object))
    return _unlayout(value["type"], np.asarray(arr, dtype=float))


def reference_fractions(value: dict) -> np.ndarray:
    arr = np.vectorize(Fraction, otypes=[object])(np.asarray(value["exact"], dtype=object))
    return _unlayout(value["type"], arr)


def expected_shape(value: dict) -> tuple[int, ...]:
    kind = value["type"]
    if kind in _NCOMP:
        return (_NCOMP[kind], *value["shape"])
    return tuple(value["shape"])


def decode_value(spec: dict, candidate: Any, layout: str = "json") -> np.ndarray:
    """A candidate's answer for one output, as the canonical float64 array.

    JSON candidates give either the nested list (JSON layout: rows, entries, components; numbers
    or numeric strings) or an object with ``"decimal"``, ``"exact"`` or ``"value"``.  ``.mat``
    candidates give the canonical array ((8, m, n), (4, m, n) or the real shape).
    Raises ``ValueError`` when the value cannot be read or has the wrong shape.
    """
    if isinstance(candidate, dict):
        for key in ("decimal", "value", "exact"):
            if key in candidate and candidate[key] is not None:
                candidate = candidate[key]
                break
        else:
            raise ValueError("the output object has no 'decimal', 'value' or 'exact'")

    def number(x):
        # Out-of-range answers become +-inf (and fail their vector); nothing here can take long:
        # decimal strings go straight to float (any exponent), ratios are at most 1000 characters.
        if isinstance(x, bool):
            raise ValueError("booleans are not numbers")
        if isinstance(x, str):
            text = x.strip()
            if len(text) > 1000:
                raise ValueError(f"a number of {len(text)} characters (at most 1000)")
            if "/" not in text:
                return float(text)
            value = Fraction(text)
            try:
                return float(value)
            except OverflowError:
                return math.copysign(math.inf, value)
        try:
            return float(x)
        except OverflowError:                      # a huge Python int
            return math.copysign(math.inf, x)

    try:
        raw = np.asarray(candidate, dtype=object)
        arr = np.vectorize(number, otypes=[float])(raw) if raw.size else raw.astype(float)
        arr = np.asarray(arr, dtype=float)
    except (TypeError, ValueError, ZeroDivisionError) as error:
        raise ValueError(f"not a numeric array: {error}") from None
    if layout == "json":
        want_json = tuple(_layout(spec["type"], np.zeros(expected_shape(spec))).shape)
        if arr.shape != want_json:
            raise ValueError(f"shape {list(arr.shape)}, expected {list(want_json)} (rows, entries, components)")
        arr = _unlayout(spec["type"], arr)
    else:
        want = expected_shape(spec)
        if arr.shape != want and arr.size == int(np.prod(want)):
            arr = arr.reshape(want)                      # MATLAB drops trailing singleton dimensions
        if arr.shape != want:
            raise ValueError(f"shape {list(arr.shape)}, expected {list(want)}")
    return arr                     # non-finite entries are kept: they fail their vector in grade_vector


# --- condition numbers (mp, from exact rationals) -------------------------------------------------
_MP = mpmath.MPContext()
_MP.dps = 30


def condition_number(matrix: np.ndarray) -> float:
    """``sigma_max / sigma_rank`` of an exact real matrix: rank exactly, singular values in mp (30 digits)."""
    ex = EXACT.asarray(matrix)
    rank = EXACT.rank(ex)
    if rank == 0:
        return 1.0
    rows = [[_MP.mpf(int(f.numerator)) / int(f.denominator) for f in map(to_fraction, row)] for row in ex]
    M = _MP.matrix(rows)
    if M.rows > M.cols:
        M = M.T
    sigma = sorted((abs(s) for s in _MP.svd_r(M, compute_uv=False)), reverse=True)
    return float(sigma[0] / sigma[rank - 1])


def _tolerance(c: float, cond: float, power: int, scale: float, note: str) -> dict:
    return {"policy": "tolerance = c * cond**cond_power * unit_roundoff * scale + bound (per output)",
            "error": "max over entries and components of |candidate - reference|",
            "c": float(c), "cond": float(cond), "cond_power": int(power), "unit_roundoff": UNIT_ROUNDOFF,
            "scale": float(scale), "absolute": float(c * cond ** power * UNIT_ROUNDOFF * scale), "note": note}


def _scale(*values: dict) -> float:
    top = 1.0
    for v in values:
        if v["type"] != "int":
            top = max(top, float(np.max(np.abs(reference_array(v)))) if np.size(reference_array(v)) else 0.0)
    return top


def _vector(family: str, vid: str, member: str, operation: str, description: str, inputs: dict, outputs: dict,
            tolerance: dict, details: dict | None = None) -> dict:
    return {"schema": SCHEMA_ID, "id": vid, "family": family, "member": member, "operation": operation,
            "description": description, "components": COMPONENTS, "digits": DIGITS,
            "inputs": inputs, "outputs": outputs, "tolerance": tolerance, "details": details or {}}


# --- instance helpers ------------------------------------------------------------------------------
def _rand(rng, m, n, cls=DQMatrix, bound=3):
    return cls.random_integer(m, n, rng, EXACT, bound)


def _lowrank(rng, m, n, r, cls=DQMatrix):
    return _rand(rng, m, r, cls, 2) @ _rand(rng, r, n, cls, 2)


def _small(k: int):
    return EXACT.scalar(Fraction(1, 10 ** k))


def _dq(M: DQMatrix | QMatrix) -> dict:
    return encode_exact("dq" if isinstance(M, DQMatrix) else "q", M.data)


def _hermitian(rng, n):
    R = _rand(rng, n, n, bound=2)
    return R + R.H


def _ball_sqrt(value: Any):
    tier = ball_tier(200)
    return tier.sqrt(tier.scalar(to_fraction(value)))


# --- families --------------------------------------------------------------------------------------
def _family_axyb(rng) -> list[dict]:
    from .axyb import coefficient_matrix, residual_fr, solve_axyb

    out = []
    cases = []
    A, B = _rand(rng, 2, 2), _rand(rng, 2, 2)
    cases.append(("well-01", "well-conditioned, consistent", A, B, True))
    A = _lowrank(rng, 2, 2, 1) + _rand(rng, 2, 2, bound=1).scale(_small(3))
    B = _lowrank(rng, 2, 2, 1) + _rand(rng, 2, 2, bound=1).scale(_small(3))
    cases.append(("ill-01", "ill-conditioned: A = F G + 1e-3 E and B likewise (nearly rank 1), consistent",
                  A, B, True))
    cases.append(("rankdef-01", "rank-deficient A and B (rank 1), consistent", _lowrank(rng, 2, 2, 1),
                  _lowrank(rng, 2, 2, 1), True))
    cases.append(("inconsistent-01", "rank-deficient A and B, C random: inconsistent, least-squares answer",
                  _lowrank(rng, 2, 2, 1), _lowrank(rng, 2, 2, 1), False))
    for member, text, A, B, consistent in cases:
        if consistent:
            C = A @ _rand(rng, 2, 2) - _rand(rng, 2, 2) @ B
        else:
            C = _rand(rng, 2, 2)
        sol = solve_axyb(A, B, C)
        if sol.consistent != consistent:
            C = _rand(rng, 2, 2, bound=5)
            sol = solve_axyb(A, B, C)
        if sol.consistent != consistent:                      # pragma: no cover - generator invariant
            raise ArithmeticError(f"axyb {member}: consistency is not as built")
        M = coefficient_matrix(A, B)
        cond = condition_number(M)
        outputs = {"X": _dq(sol.X), "Y": _dq(sol.Y)}
        if not consistent:
            outputs["residual_FR"] = encode_ball(_ball_sqrt(residual_fr(A, B, C, sol.X, sol.Y)))
        power = 1 if consistent and member != "rankdef-01" else 2
        out.append(_vector("axyb", f"axyb-{member}", member, "axyb",
                           f"AX - YB = C, minimal F^R-norm (least-squares if inconsistent) solution; {text}",
                           {"A": _dq(A), "B": _dq(B), "C": _dq(C)}, outputs,
                           _tolerance(64 * 8, cond, power, _scale(*outputs.values(), _dq(C)),
                                      "cond of [U V] (Theorem 3.5, corrected N); cond**2 for least squares"
                                      " and rank-deficient systems"),
                           {"consistent": bool(consistent), "rank": int(EXACT.rank(EXACT.asarray(M))),
                            "system_shape": list(M.shape), "residual_FR_squared": frac_str(sol.residual)}))
    return out


def _family_axyb_hermitian(rng) -> list[dict]:
    from .axyb import coefficient_matrix, hermitian_projector, residual_fr, solve_axyb_hermitian

    out = []
    cases = [("well-01", "well-conditioned, consistent", _rand(rng, 2, 2), _rand(rng, 2, 2), True),
             ("ill-01", "ill-conditioned: A = F G + 1e-3 E and B likewise, consistent",
              _lowrank(rng, 2, 2, 1) + _rand(rng, 2, 2, bound=1).scale(_small(3)),
              _lowrank(rng, 2, 2, 1) + _rand(rng, 2, 2, bound=1).scale(_small(3)), True),
             ("rankdef-01", "rank-deficient A and B, consistent", _lowrank(rng, 2, 2, 1), _lowrank(rng, 2, 2, 1), True),
             ("inconsistent-01", "random C: inconsistent, least-squares Hermitian answer", _rand(rng, 2, 2),
              _rand(rng, 2, 2), False)]
    P = hermitian_projector(2, EXACT)
    zero = EXACT.zeros(P.shape)
    PP = np.block([[P, zero], [zero, P]])
    for member, text, A, B, consistent in cases:
        C = A @ _hermitian(rng, 2) - _hermitian(rng, 2) @ B if consistent else _rand(rng, 2, 2)
        sol = solve_axyb_hermitian(A, B, C)
        if sol.consistent != consistent:                      # pragma: no cover
            raise ArithmeticError(f"axyb-hermitian {member}: consistency is not as built")
        MP = EXACT.matmul(coefficient_matrix(A, B), PP)
        cond = condition_number(MP)
        outputs = {"X": _dq(sol.X), "Y": _dq(sol.Y)}
        if not consistent:
            outputs["residual_FR"] = encode_ball(_ball_sqrt(residual_fr(A, B, C, sol.X, sol.Y)))
        out.append(_vector("axyb-hermitian", f"axyb-hermitian-{member}", member, "axyb-hermitian",
                           f"AX - YB = C with X, Y Hermitian, minimal F^R-norm (corrected Theorem 3.6); {text}",
                           {"A": _dq(A), "B": _dq(B), "C": _dq(C)}, outputs,
                           _tolerance(64 * 8, cond, 1 if consistent and "rankdef" not in member else 2, _scale(*outputs.values(), _dq(C)),
                                      "cond of [U V] P (P the projector onto Hermitian pairs)"),
                           {"consistent": bool(consistent)}))
    return out


def _dqsys_system(A, B, C, D, x_shape):
    from .dqsys import system_matrix

    M = system_matrix(A, C, x_shape)
    blocks = [m.psi_c().reshape(-1, 1) for m in (B, D) if m is not None]
    return M, np.vstack(blocks)


def _family_dqsys(rng) -> list[dict]:
    from .dqsys_solve import solve_dqsys

    out = []
    X0, X1 = _rand(rng, 2, 2), _rand(rng, 2, 2)
    A, C = _rand(rng, 2, 2), _rand(rng, 2, 2)
    Ar = _lowrank(rng, 2, 2, 1)
    Cw = _rand(rng, 2, 2)
    Ai = _lowrank(rng, 2, 2, 1) + _rand(rng, 2, 2, bound=1).scale(_small(3))
    cases = [("system-01", "AX = B, XC = D, consistent", A, A @ X0, C, X0 @ C, True),
             ("onesided-ax-ill-01", "AX = B only, A = F G + 1e-3 E (nearly rank 1), consistent",
              Ai, Ai @ X0, None, None, True),
             ("onesided-ax-rankdef-01", "AX = B only, A rank 1: many solutions, minimal norm", Ar, Ar @ X0, None, None, True),
             ("onesided-xc-01", "XC = D only, well-conditioned", None, None, Cw, X1 @ Cw, True),
             ("inconsistent-01", "AX = B, XC = D with B = A X0, D = X1 C: inconsistent, least squares",
              Ar, Ar @ X0, C, X1 @ C, False)]
    for member, text, A_, B_, C_, D_, consistent in cases:
        sol = solve_dqsys(A_, B_, C_, D_)
        if sol.consistent != consistent:                      # pragma: no cover
            raise ArithmeticError(f"dqsys {member}: consistency is not as built")
        M, b = _dqsys_system(A_, B_, C_, D_, (2, 2))
        x = EXACT.matmul(EXACT.pinv(M), b)
        X = DQMatrix(np.asarray(x).reshape(8, 2, 2), EXACT)
        if consistent and not (sol.solution_set_dimension > 0 or X.exactly_equals(sol.X)):  # pragma: no cover
            raise ArithmeticError(f"dqsys {member}: the unique solution disagrees with solve_dqsys")
        inputs = {k: _dq(v) for k, v in (("A", A_), ("B", B_), ("C", C_), ("D", D_)) if v is not None}
        outputs = {"X": _dq(X)}
        out.append(_vector("dqsys", f"dqsys-{member}", member, "dqsys",
                           f"{' , '.join(sol.equations)}: minimal F^R-norm (least-squares) solution X; {text}",
                           inputs, outputs,
                           _tolerance(64 * 8, condition_number(M), 1 if consistent and "rankdef" not in member else 2,
                                      _scale(outputs["X"], *inputs.values()), "cond of the real system matrix of X -> (AX, XC)"),
                           {"consistent": bool(consistent), "certificate": {k: int(v) for k, v in sol.certificate.items()},
                            "solution_set_dimension": int(sol.solution_set_dimension)}))
    return out


def _family_products(rng) -> list[dict]:
    out = []
    for member, (m, n, p), cls in (("dq-square-01", (2, 2, 2), DQMatrix), ("dq-rect-01", (2, 3, 1), DQMatrix),
                                   ("q-rect-01", (3, 2, 2), QMatrix)):
        X, Z = _rand(rng, m, n, cls), _rand(rng, n, p, cls)
        outputs = {"XZ": _dq(X @ Z), "XH": _dq(X.H)}
        if cls is DQMatrix:
            outputs["psi_X"] = encode_exact("real", X.psi())
            outputs["psi_c_X"] = encode_exact("real", X.psi_c())
            what = "dual quaternion product XZ, X^H, psi(X) (Definition 2.1) and psi^c(X)"
        else:
            outputs["R_X"] = encode_exact("real", X.real_representation())
            what = "quaternion product XZ, X^H and the real representation R(X) (psi's quaternion block)"
        scale = n * float(np.max(np.abs(reference_array(_dq(X))))) * float(np.max(np.abs(reference_array(_dq(Z)))))
        out.append(_vector("products", f"products-{member}", member, "products", what,
                           {"X": _dq(X), "Z": _dq(Z)}, outputs,
                           _tolerance(16, 1.0, 1, max(scale, 1.0), "products of exact integers: cond = 1, "
                                      "scale = n max|X| max|Z|")))
    return out


def _scaled_unitary(rng, sigma: list[Fraction]) -> QMatrix:
    """``U diag(sigma) V^H`` with exact rational unitary U, V (one quaternion Householder reflector each)."""
    n = len(sigma)
    data = np.asarray(QMatrix.zeros(n, n, EXACT).data).copy()
    for i, s in enumerate(sigma):
        data[0, i, i] = EXACT.scalar(s)
    M = DQMatrix.from_parts(QMatrix(data, EXACT), QMatrix.zeros(n, n, EXACT))
    M = _unitary_sandwich([_householder(rng, n)], M, [_householder(rng, n)])
    return M.standard


def _family_qrank(rng) -> list[dict]:
    from .qlinalg import quaternion_pinv, quaternion_rank

    out = []
    cases = [("well-01", "square, well-conditioned", _rand(rng, 2, 2, QMatrix)),
             ("fullrank-rect-01", "2 x 3, full row rank", _rand(rng, 2, 3, QMatrix)),
             ("rankdef-01", "3 x 3 of rank 2 (F G)", _lowrank(rng, 3, 3, 2, QMatrix)),
             ("ill-01", "3 x 3 nearly rank 2: F G + 1e-3 E", _lowrank(rng, 3, 3, 2, QMatrix)
              + _rand(rng, 3, 3, QMatrix, 1).scale(_small(3)))]
    cases += [("rankdef-02", "4 x 3 of rank 1 (F G)", _lowrank(rng, 4, 3, 1, QMatrix)),
              ("cond1e12-01", "3 x 3, well scaled, singular values 1, 1/2, 1e-12 (exact unitary factors): "
                              "full rank, cond 1e12", _scaled_unitary(rng, [Fraction(1), Fraction(1, 2),
                                                                            Fraction(1, 10 ** 12)]))]
    for member, text, A in cases:
        rank = quaternion_rank(A)
        P = quaternion_pinv(A)
        cond = condition_number(A.real_representation())
        outputs = {"rank": encode_int(rank), "pinv": _dq(P)}
        out.append(_vector("qrank-pinv", f"qrank-pinv-{member}", member, "qrank-pinv",
                           f"quaternion rank and Moore-Penrose inverse A^+; {text}", {"A": _dq(A)}, outputs,
                           _tolerance(64, cond, 2 if "rankdef" in member else 1, _scale(outputs["pinv"]),
                                      "cond of R(A) (= cond of A), squared when A is rank-deficient; "
                                      "rank must be equal"),
                           {"rank": int(rank)}))
    return out


def _family_dqeig(rng) -> list[dict]:
    from .dqeig import exact_hermitian_instance

    out = []
    for member, n, mult, std in (("distinct-01", 3, (1, 1, 1), None), ("repeated-01", 3, (2, 1), None),
                                 ("n2-01", 2, (1, 1), None),
                                 ("close-01", 3, (1, 1, 1), (Fraction(101, 100), Fraction(1), Fraction(-1)))):
        A, expected = exact_hermitian_instance(rng, n, mult, standard_values=std)
        values = np.empty((2, n), dtype=object)
        for c, v in enumerate(expected):
            values[0, c], values[1, c] = to_fraction(v.std), to_fraction(v.dual)
        std = sorted({to_fraction(v.std) for v in expected})
        gap = min((b - a for a, b in zip(std, std[1:])), default=Fraction(1))
        norm = float(np.max(np.abs(reference_array(_dq(A)))))
        cond = 1.0 + n * norm / float(gap)
        outputs = {"eigenvalues": encode_exact("real", values)}
        out.append(_vector("dq-eig", f"dq-eig-{member}", member, "dq-eig",
                           f"eigenvalues lambda + lambda_d eps of a dual quaternion Hermitian {n} x {n} matrix "
                           f"(paper sdqo, Theorem 2.1), multiplicities {list(mult)}; row 0 standard parts, "
                           "row 1 dual parts, descending in the total order"
                           + ("; ill-conditioned: standard eigenvalues 1.01 and 1 are close" if std else ""),
                           {"A": _dq(A)}, outputs,
                           _tolerance(1024, cond, 2, max(1.0, norm), "cond = 1 + n max|A| / (smallest gap "
                                      "between distinct standard eigenvalues); dual parts are first-order sensitive"),
                           {"multiplicities": list(mult)}))
    return out


# rational unit quaternions (norm 5, 9 or 25 in the squared sense) with 2^a 5^b denominators
_UNIT_QUATS = [(1, 2, 2, 4), (2, 4, 1, 2), (4, 2, 2, 1), (2, 1, 4, 2), (4, 0, 3, 0), (3, 0, 0, 4), (0, 3, 4, 0)]


def _rot(q) -> list[list[Fraction]]:
    w, x, y, z = (Fraction(v, 5) for v in q)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def _pose(q, t) -> np.ndarray:
    T = np.empty((4, 4), dtype=object)
    R = _rot(q)
    for i in range(3):
        for j in range(3):
            T[i, j] = R[i][j]
        T[i, 3] = Fraction(t[i])
    T[3, :] = [Fraction(0), Fraction(0), Fraction(0), Fraction(1)]
    return T


def _inv_pose(T: np.ndarray) -> np.ndarray:
    R, t = T[:3, :3], T[:3, 3]
    out = np.empty((4, 4), dtype=object)
    out[:3, :3] = R.T
    out[:3, 3] = -(R.T @ t)
    out[3, :] = [Fraction(0), Fraction(0), Fraction(0), Fraction(1)]
    return out


def _family_handeye(rng) -> list[dict]:
    out = []
    tvals = lambda: [Fraction(int(v), 100) for v in rng.integers(-200, 201, size=3)]  # noqa: E731
    X = _pose((4, 2, 2, 1), [Fraction(1, 10), Fraction(-1, 4), Fraction(3, 5)])
    for member, idx in (("axxb-01", (0, 1, 2)), ("axxb-02", (1, 2, 3, 5))):
        Bs = [_pose(_UNIT_QUATS[i], tvals()) for i in idx]
        As = [X @ B @ _inv_pose(X) for B in Bs]
        inputs = {"A": encode_exact("real", np.stack(As)), "B": encode_exact("real", np.stack(Bs))}
        outputs = {"X": encode_exact("real", X)}
        out.append(_vector("handeye", f"handeye-{member}", member, "handeye-axxb",
                           f"hand-eye AX = XB from {len(idx)} noise-free motions (A_i = X B_i X^-1), X known; "
                           "4 x 4 homogeneous transforms, rationals with exact decimals", inputs, outputs,
                           _tolerance(1e4, 1.0, 1, _scale(outputs["X"]), "noise-free exact data: cond = 1, "
                                      "c covers the two-stage eigen/least-squares solver")))
    Y = _pose((2, 1, 4, 2), [Fraction(-1, 2), Fraction(3, 4), Fraction(1, 5)])
    Bs = [_pose(_UNIT_QUATS[i], tvals()) for i in (0, 2, 4, 6)]
    As = [Y @ B @ _inv_pose(X) for B in Bs]
    inputs = {"A": encode_exact("real", np.stack(As)), "B": encode_exact("real", np.stack(Bs))}
    outputs = {"X": encode_exact("real", X), "Y": encode_exact("real", Y)}
    out.append(_vector("handeye", "handeye-axyb-01", "axyb-01", "handeye-axyb",
                       "robot-world/hand-eye AX = YB from 4 noise-free poses (A_i = Y B_i X^-1), X and Y known",
                       inputs, outputs, _tolerance(1e4, 1.0, 1, _scale(*outputs.values()), "noise-free exact data: cond = 1")))
    # a second AX = YB vector (OpenCV's calibrateRobotWorldHandEye is graded on these): 5 poses, one of them
    # a rotation by exactly 180 degrees, translations up to 2 (drawn after axyb-01, so the others stay)
    Bs = [_pose(_UNIT_QUATS[i], tvals()) for i in (1, 3, 5, 6, 0)]
    As = [Y @ B @ _inv_pose(X) for B in Bs]
    inputs = {"A": encode_exact("real", np.stack(As)), "B": encode_exact("real", np.stack(Bs))}
    outputs = {"X": encode_exact("real", X), "Y": encode_exact("real", Y)}
    out.append(_vector("handeye", "handeye-axyb-02", "axyb-02", "handeye-axyb",
                       "robot-world/hand-eye AX = YB from 5 noise-free poses (A_i = Y B_i X^-1), one rotation by "
                       "exactly 180 degrees, X and Y known",
                       inputs, outputs, _tolerance(1e4, 1.0, 1, _scale(*outputs.values()), "noise-free exact data: cond = 1")))
    return out


# --- exp and log of dual quaternions in two conventions (issue #18) -------------------------------------
#: operation -> (function, convention); the closed forms are in ``FAMILY_DOCS["dq-exp-log"]``.
EXPLOG_OPERATIONS = {"dq-exp": ("exp", "power-series"), "dq-log": ("log", "power-series"),
                     "dq-exp-decoupled": ("exp", "decoupled"), "dq-log-decoupled": ("log", "decoupled")}
#: Binary precision of the ball enclosures of the exp/log reference answers.
EXPLOG_PREC = 200


def _explog_closed_form(op: str, x: Sequence[Any], tier, axis_zero: bool) -> list:
    """The 8 components of ``op(x)`` for the 8 components ``x`` (values of ``tier``), by the closed forms of
    ``FAMILY_DOCS["dq-exp-log"]``.  A reference written here on its own, apart from
    :mod:`numeric.dqfunctions` (whose float64 methods are this project's candidate).

    Power series, paper sdqo Section 3 with (1)-(2): ``exp(a + b eps) = e^a + eps (b_par e^a + e^{a0}
    sinc(alpha) b_perp)``, and the principal log inverting it; decoupled (DQ Robotics):
    ``exp_D(a + b eps) = e^a + eps b e^a``, ``log_D(q + q_d eps) = ln q + eps q_d q^-1``.  Both are written
    for every appreciable input (not only pure / unit ones), so that the Jacobian of the 8 -> 8 map is
    defined at a rounded input.  ``axis_zero`` says (from the exact input) that ``Im`` of the standard
    part vanishes, so that no comparison of a ball with 0 is needed.
    """
    from .dqfunctions import qmul

    func, convention = EXPLOG_OPERATIONS[op]
    with tier.context():
        st, du = tuple(x[:4]), tuple(x[4:])
        zero = 0 * st[0]
        if func == "exp":
            scale = tier.exp(st[0])
            if axis_zero:
                return [scale, zero, zero, zero] + [scale * c for c in du]
            alpha = tier.sqrt(st[1] * st[1] + st[2] * st[2] + st[3] * st[3])
            u = tuple(c / alpha for c in st[1:])
            sin = tier.sin(alpha)
            ea = (scale * tier.cos(alpha), scale * sin * u[0], scale * sin * u[1], scale * sin * u[2])
            if convention == "decoupled":
                return list(ea) + list(qmul(du, ea))
            along = du[1] * u[0] + du[2] * u[1] + du[3] * u[2]
            par = (du[0], along * u[0], along * u[1], along * u[2])
            perp = (zero, du[1] - par[1], du[2] - par[2], du[3] - par[3])
            sinc = scale * sin / alpha
            return list(ea) + [p + sinc * r for p, r in zip(qmul(par, ea), perp)]
        n2 = st[0] * st[0] + st[1] * st[1] + st[2] * st[2] + st[3] * st[3]
        real = tier.log(n2) / 2
        inv = (st[0] / n2, -st[1] / n2, -st[2] / n2, -st[3] / n2)
        if axis_zero:
            return [real, zero, zero, zero] + list(qmul(du, inv))
        r = tier.sqrt(st[1] * st[1] + st[2] * st[2] + st[3] * st[3])
        alpha = tier.atan2(r, st[0])
        u = tuple(c / r for c in st[1:])
        a = [real, alpha * u[0], alpha * u[1], alpha * u[2]]
        if convention == "decoupled":
            return a + list(qmul(du, inv))
        along = du[1] * u[0] + du[2] * u[1] + du[3] * u[2]
        par = (du[0], along * u[0], along * u[1], along * u[2])
        perp = (zero, du[1] - par[1], du[2] - par[2], du[3] - par[3])
        factor = alpha / (tier.sqrt(n2) * tier.sin(alpha))            # 1 / (e^{a0} sinc(alpha))
        return a + [p + factor * c for p, c in zip(qmul(par, inv), perp)]


def explog_reference(op: str, x: Sequence[Fraction]):
    """Ball enclosures (python-flint ``arb``, :data:`EXPLOG_PREC` bits) of the 8 components of ``op(x)``
    for exact rational ``x``."""
    ball = ball_tier(EXPLOG_PREC)
    fx = [to_fraction(c) for c in x]
    return _explog_closed_form(op, [ball.scalar(c) for c in fx], ball, all(c == 0 for c in fx[1:4]))


def explog_condition(op: str, x: Sequence[Fraction]) -> float:
    """``max(1, ||J||_2)`` for the Jacobian J of the 8 -> 8 real map ``op`` at ``x``: central differences
    of the closed form in mpmath at 40 digits (step 1e-15: the error is about 1e-25, the value only
    sets a tolerance)."""
    from .tiers import MpTier

    mp = MpTier(40)
    h = mp.scalar(Fraction(1, 10 ** 15))
    base = [mp.scalar(to_fraction(c)) for c in x]
    J = np.zeros((8, 8))
    for k in range(8):
        cols = []
        for sign in (1, -1):
            point = list(base)
            point[k] = point[k] + sign * h
            cols.append(_explog_closed_form(op, point, mp, all(c == 0 for c in point[1:4])))
        J[:, k] = [float((p - m) / (2 * h)) for p, m in zip(*cols)]
    return max(1.0, float(np.linalg.svd(J, compute_uv=False)[0]))


_W = {1: (2, 3, 6, 7), 2: (1, 4, 8, 9), 3: (2, 6, 9, 11), 4: (6, 2, 3, 7)}     # rational unit directions


def _direction(k: int, scale: Fraction | int = 1) -> tuple:
    *v, n = _W[k]
    return tuple(Fraction(c, n) * Fraction(scale) for c in v)


def _fr3(*values) -> tuple:
    return tuple(Fraction(v) for v in values)


def _unit_dq(v: tuple, t: tuple) -> list:
    """The exact unit dual quaternion ``q + (eps/2) t q`` with ``q = ((1 - |v|^2) + 2 v) / (1 + |v|^2)``
    (a rational point of the unit sphere; ``tan(theta/4) = |v|``) and the fixed-frame translation ``t``."""
    from .dqfunctions import qmul

    s = sum(c * c for c in v)
    q = ((1 - s) / (1 + s),) + tuple(2 * c / (1 + s) for c in v)
    return list(q) + [c / 2 for c in qmul((Fraction(0),) + tuple(t), q)]


def _explog_cases() -> list[tuple[str, str, list]]:
    """(edge case, description, x) for the exponential (pure x) and the logarithm (unit x)."""
    F = Fraction
    z3 = _fr3(0, 0, 0)
    pure = lambda a, b: [F(0), *a, F(0), *b]                           # noqa: E731
    exp = [("generic-01", "generic: b neither parallel nor orthogonal to a", pure(_direction(2, F(9, 10)), _fr3(F(1, 2), F(-3, 4), F(1, 5)))),
           ("small-angle-01", "small angle: |a| = 1e-6 (theta = 2e-6)", pure(_direction(1, F(1, 10 ** 6)), _fr3(F(3, 10), F(1, 4), F(-1, 2)))),
           ("near-pi-01", "theta = 2|a| = 3.1414, near pi", pure(_direction(3, F(15707, 10000)), _fr3(F(-1, 5), F(2, 5), F(7, 10)))),
           ("zero-translation-01", "zero translation: b = 0", pure(_direction(4, F(6, 5)), z3)),
           ("pure-translation-01", "pure translation: a = 0", pure(z3, _fr3(F(1, 4), F(-1, 2), F(3, 5)))),
           ("parallel-01", "b parallel to a (the two conventions agree)", pure(_direction(1, F(7, 10)), _direction(1, F(5, 4)))),
           ("near-2pi-01", "theta = 2|a| = 6.28, near 2 pi", pure(_direction(2, F(314, 100)), _fr3(F(1, 3), F(1, 3), F(-2, 3))))]
    log = [("generic-01", "generic rotation (theta about 2.3) and translation",
            _unit_dq(_fr3(F(1, 3), F(-1, 2), F(1, 5)), _fr3(F(1, 2), 1, F(-3, 2)))),
           ("small-angle-01", "small angle: theta = 4 atan(1e-7), about 4e-7",
            _unit_dq(_direction(1, F(1, 10 ** 7)), _fr3(F(3, 10), F(-1, 5), F(1, 2)))),
           ("near-pi-01", "theta = 4 atan(0.9999), just below pi",
            _unit_dq(_direction(3, F(9999, 10000)), _fr3(1, F(1, 2), F(-1, 4)))),
           ("pi-01", "theta = pi exactly (st.1 = 0)", _unit_dq(_direction(1), _fr3(F(-1, 2), F(1, 5), F(2, 5)))),
           ("zero-translation-01", "zero translation", _unit_dq(_fr3(F(1, 2), F(1, 4), F(-1, 3)), z3)),
           ("pure-translation-01", "pure translation: q = 1", _unit_dq(z3, _fr3(F(2, 5), F(-3, 10), 1))),
           ("parallel-01", "translation parallel to the rotation axis (the two conventions agree)",
            _unit_dq(_direction(2, F(2, 5)), _direction(2, F(3, 2)))),
           ("near-2pi-01", "theta = 4 atan(1000), within 0.004 of 2 pi: the principal log is ill-conditioned",
            _unit_dq(_direction(1, 1000), _fr3(F(1, 2), F(-1, 2), F(1, 4))))]
    return [("exp", *c) for c in exp] + [("log", *c) for c in log]


def _explog_value(components: list, pure: bool) -> dict:
    """Encode 8 balls as a 1 x 1 ``dq`` value; for a log (``pure``) the real components are exactly 0
    (``Re ln q = ln|q| = 0`` and ``Re b = 0`` by (6)), which is checked on the balls and then stored exactly."""
    ball = ball_tier(EXPLOG_PREC)
    values = list(components)
    if pure:
        for c in (0, 4):
            if not values[c].contains(0):                      # pragma: no cover - generator invariant
                raise ArithmeticError("the log of a unit dual quaternion has a nonzero real part")
            values[c] = ball.scalar(0)
    data = np.empty((8, 1, 1), dtype=object)
    for c, v in enumerate(values):
        data[c, 0, 0] = v
    return _encode_ball_matrix(DQMatrix(data, ball))


def _family_explog(rng) -> list[dict]:
    del rng                                                    # every input is fixed: the edge cases are chosen
    out = []
    for func, case, text, x in _explog_cases():
        refs = {op: explog_reference(op, x) for op, (f, _) in EXPLOG_OPERATIONS.items() if f == func}
        ops = list(refs)
        gap = max(abs(float(p.mid() - q.mid())) for p, q in zip(*refs.values()))
        agree = gap < 1e-40
        if func == "exp":
            theta = 2 * math.sqrt(sum(float(c) ** 2 for c in x[1:4]))
        else:
            theta = 2 * math.atan2(math.sqrt(sum(float(c) ** 2 for c in x[1:4])), float(x[0]))
        for op in ops:
            convention = EXPLOG_OPERATIONS[op][1]
            suffix = "" if convention == "power-series" else "-decoupled"
            member = f"{func}{suffix}-{case}"
            twin_op = next(o for o in ops if o != op)
            twin = f"dq-exp-log-{func}{'' if EXPLOG_OPERATIONS[twin_op][1] == 'power-series' else '-decoupled'}-{case}"
            inputs = {"x": encode_exact("dq", np.asarray(x, dtype=object).reshape(8, 1, 1))}
            outputs = {func: _explog_value(refs[op], pure=func == "log")}
            cond = explog_condition(op, x)
            what = ("power series, paper sdqo (standard dual quaternion functions)" if convention == "power-series"
                    else "decoupled convention (DQ Robotics)")
            out.append(_vector("dq-exp-log", f"dq-exp-log-{member}", member, op,
                               f"{'exp of a pure' if func == 'exp' else 'principal log of a unit'} dual quaternion, "
                               f"{what}; {text}", inputs, outputs,
                               _tolerance(64, cond, 1, _scale(inputs["x"], *outputs.values()),
                                          "cond = max(1, 2-norm of the Jacobian of the 8 -> 8 real map at x; mpmath, "
                                          "central differences); scale = max(1, max|x|, max|output|)"),
                               {"convention": convention, "function": func, "same_input": twin,
                                "conventions_agree": bool(agree), "rotation_angle": theta,
                                "reference": f"closed form in ball arithmetic (python-flint arb, {EXPLOG_PREC} bits)"}))
    return out


# --- larger vectors (issue #18): exact answers by an exact unitary change of coordinates ------------
#: Sizes of the larger axyb vectors written by ``oracle export --large``.
LARGE_SIZES = (16, 32, 64)


def _householder(rng, n: int):
    """``(v, s)`` of the exact quaternion Householder reflector ``H = I - 2 v v^H / s`` (``s = v^H v``)."""
    while True:
        v = QMatrix.random_integer(n, 1, rng, EXACT, 2)
        s = sum(to_fraction(x) ** 2 for x in np.asarray(v.data).reshape(-1))
        if s:
            return DQMatrix.from_parts(v, QMatrix.zeros(n, 1, EXACT)), s


def _reflect_left(H, X: DQMatrix) -> DQMatrix:
    v, s = H
    return X - (v @ (v.H @ X)).scale(Fraction(2) / s)


def _reflect_right(X: DQMatrix, H) -> DQMatrix:
    v, s = H
    return X - ((X @ v) @ v.H).scale(Fraction(2) / s)


def _unitary_sandwich(left: tuple, M: DQMatrix, right_h: tuple) -> DQMatrix:
    """``(H_1 ... H_k) M (G_1 ... G_l)^H`` for reflectors ``left = (H_1, ..)``, ``right_h = (G_1, ..)``."""
    for H in reversed(left):
        M = _reflect_left(H, M)
    for G in reversed(right_h):             # (G_1 G_2)^H = G_2 G_1: G_1 is applied last
        M = _reflect_right(M, G)
    return M


def _int_scalar_dq(rng) -> np.ndarray:
    """A dual quaternion scalar with small integer components and a standard part of norm >= 1."""
    while True:
        q = rng.integers(-3, 4, size=8)
        if np.any(q[:4]):
            return q


def _left_matrix(a: np.ndarray) -> np.ndarray:
    """8 x 8 integer matrix of ``x -> a x`` on the components of dual quaternion scalars."""
    A = DQMatrix(EXACT.asarray(np.asarray(a, dtype=object).reshape(8, 1, 1)), EXACT)
    return np.array([[int(to_fraction(v)) for v in row] for row in A.psi()], dtype=np.int64)


def _right_matrix(b: np.ndarray) -> np.ndarray:
    """8 x 8 integer matrix of ``y -> y b``."""
    B = DQMatrix(EXACT.asarray(np.asarray(b, dtype=object).reshape(8, 1, 1)), EXACT)
    out = np.zeros((8, 8), dtype=np.int64)
    for k in range(8):
        e = np.zeros((8, 1, 1), dtype=object)
        e[k, 0, 0] = 1
        y = DQMatrix(EXACT.asarray(e), EXACT) @ B
        out[:, k] = [int(to_fraction(v)) for v in np.asarray(y.data).reshape(-1)]
    return out


def _min_norm_exact(M: np.ndarray, c: np.ndarray) -> list:
    """``M^+ c`` over Q for a small integer matrix ``M`` (full row rank: ``M^T (M M^T)^-1 c``)."""
    import flint

    Mz = flint.fmpz_mat([[int(x) for x in row] for row in M])
    if Mz.rank() == M.shape[0]:
        w = flint.fmpq_mat(Mz * Mz.transpose()).solve(flint.fmpq_mat([[EXACT.scalar(x)] for x in c]))
        z = flint.fmpq_mat(Mz.transpose()) * w
        return [z[i, 0] for i in range(M.shape[1])]
    z = EXACT.matmul(EXACT.pinv(EXACT.asarray(M.astype(object))), EXACT.asarray(np.asarray(c, object).reshape(-1, 1)))
    return list(np.asarray(z).reshape(-1))


def _large_tolerance(n: int, cond: float, scale: float) -> dict:
    # What float64 can be expected to reach grows with the size: c = 64 n (the 2 x 2 vectors use
    # c = 512); a backward-stable solver's error is about n * cond * u * scale.
    return _tolerance(64 * n, cond, 1, scale,
                      f"size-stratified: c = 64 n for n = {n}; cond of [U V] (P) from the exactly decoupled "
                      "8 x 16 (16 x 16 Hermitian) blocks, computed in float64")


def _large_axyb(rng, n: int) -> dict:
    """``A = U_A D_A V_A^H``, ``B = U_B D_B V_B^H`` with exact rational unitary ``U, V`` (two quaternion
    Householder reflectors each) and diagonal dual quaternion ``D``: in the coordinates
    ``X~ = V_A^H X V_B``, ``Y~ = U_A^H Y U_B`` the system splits into n^2 independent 8 x 16 systems
    ``a_i X~_ij - Y~_ij b_j = C~_ij``, each solved exactly (minimal norm) over Q.  Unitary maps keep the
    F^R-norm, so the minimal-norm answer maps back exactly."""
    UA, VA, UB, VB = ([_householder(rng, n), _householder(rng, n)] for _ in range(4))
    a = [_int_scalar_dq(rng) for _ in range(n)]
    b = [_int_scalar_dq(rng) for _ in range(n)]
    DA, DB = (DQMatrix.zeros(n, n, EXACT) for _ in range(2))
    da, db = np.asarray(DA.data).copy(), np.asarray(DB.data).copy()
    for i in range(n):
        da[:, i, i] = EXACT.asarray(a[i].astype(object))
        db[:, i, i] = EXACT.asarray(b[i].astype(object))
    DA, DB = DQMatrix(da, EXACT), DQMatrix(db, EXACT)
    Ct = DQMatrix.random_integer(n, n, rng, EXACT, 3)
    L = [_left_matrix(x) for x in a]
    R = [_right_matrix(x) for x in b]
    Xt, Yt = np.empty((8, n, n), dtype=object), np.empty((8, n, n), dtype=object)
    blocks = np.empty((n * n, 8, 16))
    ctd = np.asarray(Ct.data)
    for i in range(n):
        for j in range(n):
            M = np.hstack([L[i], -R[j]])
            blocks[i * n + j] = M
            z = _min_norm_exact(M, ctd[:, i, j])
            Xt[:, i, j], Yt[:, i, j] = z[:8], z[8:]
    sigma = np.linalg.svd(blocks, compute_uv=False)
    cond = float(sigma.max() / sigma[sigma > 1e-12 * sigma.max()].min())
    A = _unitary_sandwich(UA, DA, VA)
    B = _unitary_sandwich(UB, DB, VB)
    C = _unitary_sandwich(UA, Ct, VB)
    # X~, Y~ are exact, but their n^2 denominators differ, so X = V_A X~ V_B^H would carry their lcm
    # (thousands of digits): X and Y are enclosed with ball arithmetic instead (exact: null).
    ball = ball_tier(200)
    to_ball = lambda H: (H[0].to_tier(ball), H[1])                     # noqa: E731
    X = _unitary_sandwich([to_ball(H) for H in VA], DQMatrix(ball.asarray(Xt), ball), [to_ball(H) for H in VB])
    Y = _unitary_sandwich([to_ball(H) for H in UA], DQMatrix(ball.asarray(Yt), ball), [to_ball(H) for H in UB])
    w = DQMatrix.random_integer(n, 1, rng, EXACT, 3)                  # Freivalds: A (X w) - Y (B w) - C w = 0
    Ab, Bb, Cb, wb = (M.to_tier(ball) for M in (A, B, C, w))
    check = (Ab @ (X @ wb) - Y @ (Bb @ wb) - Cb @ wb).data
    if not all(v.contains(0) for v in np.asarray(check).reshape(-1)):  # pragma: no cover - generator invariant
        raise ArithmeticError(f"axyb n{n}: the enclosed answer does not solve the system")
    outputs = {"X": _encode_ball_matrix(X), "Y": _encode_ball_matrix(Y)}
    return _vector("axyb", f"axyb-n{n}-01", f"n{n}-01", "axyb",
                   f"AX - YB = C, minimal F^R-norm solution, {n} x {n} dense dual quaternion matrices, "
                   "well-conditioned and consistent (exact answer: exact unitary change of coordinates)",
                   {"A": _dq(A), "B": _dq(B), "C": _dq(C)}, outputs,
                   _large_tolerance(n, cond, _scale(*outputs.values(), _dq(C))),
                   {"consistent": True, "size": n, "system_shape": [8 * n * n, 16 * n * n],
                    "certified_by": "X~, Y~ exact over Q (python-flint fmpq) in the decoupled coordinates, minimal "
                                    "by the exact orthogonal decoupling; X, Y enclosed by ball arithmetic (arb, 200 "
                                    "bits); A (X w) - Y (B w) = C w checked in ball arithmetic for a random w"})


def _large_axyb_hermitian(rng, n: int) -> dict:
    """``A = U D_A V^H``, ``B = U D_B V^H``: Hermitian X, Y map to Hermitian ``X~ = V^H X V``,
    ``Y~ = U^H Y U``, and the system splits into blocks {(i, j), (j, i)} (16 x 16) and {(i, i)}
    (8 x 4).  Every block has full column rank (checked exactly), so the Hermitian solution is
    unique: ``X = V X0 V^H``, ``Y = U Y0 U^H`` for the integer Hermitian ``X0, Y0`` that built C."""
    import flint

    U, V = [_householder(rng, n), _householder(rng, n)], [_householder(rng, n), _householder(rng, n)]
    a = [_int_scalar_dq(rng) for _ in range(n)]
    b = [_int_scalar_dq(rng) for _ in range(n)]
    da, db = np.asarray(DQMatrix.zeros(n, n, EXACT).data).copy(), np.asarray(DQMatrix.zeros(n, n, EXACT).data).copy()
    for i in range(n):
        da[:, i, i] = EXACT.asarray(a[i].astype(object))
        db[:, i, i] = EXACT.asarray(b[i].astype(object))
    DA, DB = DQMatrix(da, EXACT), DQMatrix(db, EXACT)
    X0, Y0 = _hermitian(rng, n), _hermitian(rng, n)
    L = [_left_matrix(x) for x in a]
    R = [_right_matrix(x) for x in b]
    K = np.diag([1, -1, -1, -1, 1, -1, -1, -1])
    sigmas = []
    for i in range(n):
        D = np.hstack([L[i][:, [0, 4]], -R[i][:, [0, 4]]])
        if flint.fmpz_mat(D.tolist()).rank() != 4:                # pragma: no cover - generator invariant
            raise ArithmeticError(f"axyb-hermitian n{n}: diagonal block {i} is rank-deficient")
        sigmas.append(np.linalg.svd(D.astype(float), compute_uv=False))
        for j in range(i + 1, n):
            M = np.block([[L[i], -R[j]], [L[j] @ K, -R[i] @ K]])
            if flint.fmpz_mat(M.tolist()).rank() != 16:          # pragma: no cover - generator invariant
                raise ArithmeticError(f"axyb-hermitian n{n}: block ({i}, {j}) is rank-deficient")
            sigmas.append(np.linalg.svd(M.astype(float), compute_uv=False) / math.sqrt(2))
    sigma = np.concatenate(sigmas)
    cond = float(sigma.max() / sigma.min())
    A = _unitary_sandwich(U, DA, V)
    B = _unitary_sandwich(U, DB, V)
    X = _unitary_sandwich(V, X0, V)
    Y = _unitary_sandwich(U, Y0, U)
    C = _unitary_sandwich(U, DA @ X0 - Y0 @ DB, V)                  # = A X - Y B, since V^H V = U^H U = I
    w = DQMatrix.random_integer(n, 1, rng, EXACT, 3)                # Freivalds, exactly over Q
    if not (A @ (X @ w) - Y @ (B @ w)).exactly_equals(C @ w):     # pragma: no cover - generator invariant
        raise ArithmeticError(f"axyb-hermitian n{n}: the exact answer does not solve the system")
    if not (X.H.exactly_equals(X) and Y.H.exactly_equals(Y)):     # pragma: no cover
        raise ArithmeticError(f"axyb-hermitian n{n}: X or Y is not Hermitian")
    outputs = {"X": _dq(X), "Y": _dq(Y)}
    return _vector("axyb-hermitian", f"axyb-hermitian-n{n}-01", f"n{n}-01", "axyb-hermitian",
                   f"AX - YB = C with X, Y Hermitian, {n} x {n} dense dual quaternion matrices, consistent with a "
                   "unique Hermitian solution (exact answer: exact unitary change of coordinates)",
                   {"A": _dq(A), "B": _dq(B), "C": _dq(C)}, outputs,
                   _large_tolerance(n, cond, _scale(*outputs.values(), _dq(C))),
                   {"consistent": True, "size": n,
                    "certified_by": "exact rational arithmetic (python-flint fmpq): C = A X - Y B exactly, X and Y "
                                    "Hermitian; uniqueness from exact ranks of the decoupled blocks"})


_BUILDERS: dict[str, Callable] = {
    "axyb": _family_axyb, "axyb-hermitian": _family_axyb_hermitian, "dqsys": _family_dqsys,
    "products": _family_products, "qrank-pinv": _family_qrank, "dq-eig": _family_dqeig, "handeye": _family_handeye,
    "dq-exp-log": _family_explog,
}


_LARGE_BUILDERS: dict[str, Callable] = {"axyb": _large_axyb, "axyb-hermitian": _large_axyb_hermitian}


def build_family(family: str, seed: int = 0, large: tuple[int, ...] = ()) -> list[dict]:
    """The vectors of one family, deterministic in ``seed``; ``large`` adds the axyb and
    axyb-hermitian vectors of those sizes (each from its own random stream, so the small vectors
    do not change)."""
    if family not in _BUILDERS:
        raise ValueError(f"unknown family {family!r}; families: {', '.join(FAMILIES)}")
    rng = np.random.default_rng([int(seed), FAMILIES.index(family)])
    out = _BUILDERS[family](rng)
    if family in _LARGE_BUILDERS:
        for n in large:
            out.append(_LARGE_BUILDERS[family](np.random.default_rng([int(seed), FAMILIES.index(family), 1000 + int(n)]),
                                               int(n)))
    return out


def build_corpus(families=FAMILIES, seed: int = 0, large: tuple[int, ...] = ()) -> list[dict]:
    return [v for f in families for v in build_family(f, seed, large)]


# --- our float64 implementation as a candidate ------------------------------------------------------
def _float_dq(value: dict):
    cls = DQMatrix if value["type"] == "dq" else QMatrix
    return cls(reference_array(value), FLOAT64)


def float64_answers(vector: dict) -> dict[str, np.ndarray]:
    """This project's float64 solvers on one vector: output name -> canonical float64 array."""
    op, inp = vector["operation"], vector["inputs"]
    if op in ("axyb", "axyb-hermitian"):
        from .axyb import residual_fr, solve_axyb, solve_axyb_hermitian

        A, B, C = (_float_dq(inp[k]) for k in "ABC")
        if max(A.shape + B.shape) > 8:                  # the dense [U V] would be 8mp x 8n(m+p)
            from .axyb_structured import solve_axyb_structured

            sol = solve_axyb_structured(A, B, C, hermitian=op == "axyb-hermitian")
        else:
            sol = (solve_axyb if op == "axyb" else solve_axyb_hermitian)(A, B, C)
        out = {"X": np.asarray(sol.X.data, float), "Y": np.asarray(sol.Y.data, float)}
        if "residual_FR" in vector["outputs"]:
            out["residual_FR"] = np.asarray(float(residual_fr(A, B, C, sol.X, sol.Y)))
        return out
    if op == "dqsys":
        from .dqsys import system_matrix

        mats = {k: _float_dq(v) for k, v in inp.items()}
        A, C = mats.get("A"), mats.get("C")
        n = A.shape[1] if A is not None else mats["D"].shape[0]
        k = mats["B"].shape[1] if A is not None else C.shape[0]
        M = np.asarray(system_matrix(A, C, (n, k)), float)
        b = np.vstack([mats[key].psi_c().reshape(-1, 1) for key in ("B", "D") if key in mats])
        x = FLOAT64.min_norm_solve(M, np.asarray(b, float))
        return {"X": np.asarray(x, float).reshape(8, n, k)}
    if op == "products":
        X, Z = _float_dq(inp["X"]), _float_dq(inp["Z"])
        out = {"XZ": np.asarray((X @ Z).data, float), "XH": np.asarray(X.H.data, float)}
        if isinstance(X, DQMatrix):
            out["psi_X"] = np.asarray(X.psi(), float)
            out["psi_c_X"] = np.asarray(X.psi_c(), float)
        else:
            out["R_X"] = np.asarray(X.real_representation(), float)
        return out
    if op == "qrank-pinv":
        from .qlinalg import quaternion_pinv, quaternion_rank

        A = _float_dq(inp["A"])
        return {"rank": np.asarray(quaternion_rank(A)), "pinv": np.asarray(quaternion_pinv(A).data, float)}
    if op == "dq-eig":
        from .dqeig import hermitian_eig

        eig = hermitian_eig(_float_dq(inp["A"]), FLOAT64)
        return {"eigenvalues": np.array([[float(v.std) for v in eig.values], [float(v.dual) for v in eig.values]])}
    if op in ("handeye-axxb", "handeye-axyb"):
        from . import handeye

        As, Bs = list(reference_array(inp["A"])), list(reference_array(inp["B"]))
        if op == "handeye-axxb":
            return {"X": np.asarray(handeye.solve_handeye_axxb(As, Bs).X, float)}
        res = handeye.solve_handeye_axyb(As, Bs)
        return {"X": np.asarray(res.X, float), "Y": np.asarray(res.Y, float)}
    if op in EXPLOG_OPERATIONS:
        from .dqfunctions import DualQuaternion

        x = DualQuaternion.from_vector8([float(c) for c in reference_array(inp["x"]).reshape(-1)])
        func, convention = EXPLOG_OPERATIONS[op]
        name = func if convention == "power-series" else f"{func}_decoupled"
        return {func: np.asarray(getattr(x, name)().to_vector8(), float).reshape(8, 1, 1)}
    raise ValueError(f"unknown operation {op!r}")


def transposed_psi(X: np.ndarray) -> np.ndarray:
    """psi built with the *transposed* block pattern (a deliberate convention error, for tests)."""
    comps = X.shape[0]
    m, n = X.shape[1:]

    def block(parts):
        out = np.zeros((4 * m, 4 * n))
        for r, row in enumerate(PSI_PRINTED_PATTERN):
            for s, (sign, c) in enumerate(row):
                out[s * m:(s + 1) * m, r * n:(r + 1) * n] = sign * parts[c]
        return out

    if comps == 4:
        return block(X)
    out = np.zeros((8 * m, 8 * n))
    out[:4 * m, :4 * n] = block(X[:4])
    out[4 * m:, :4 * n] = block(X[4:])
    out[4 * m:, 4 * n:] = block(X[:4])
    return out


# --- grading -----------------------------------------------------------------------------------------
def grade_vector(vector: dict, answers: dict[str, np.ndarray]) -> dict:
    """Grade canonical float64 arrays ``answers`` (output name -> array) against ``vector``.

    Returns ``{"passed", "outputs": {name: {"error", "tolerance", "passed"}}, "worst"}``; a missing
    output fails.
    """
    tol = vector["tolerance"]
    base = float(tol["c"]) * float(tol["cond"]) ** int(tol["cond_power"]) * float(tol["unit_roundoff"]) * float(tol["scale"])
    result = {}
    for name, spec in vector["outputs"].items():
        if name not in answers:
            result[name] = {"error": math.inf, "tolerance": base, "passed": False, "missing": True}
            continue
        cand = np.asarray(answers[name], dtype=float)
        if spec["type"] == "int":
            ok = cand.size == 1 and float(cand.reshape(-1)[0]) == float(int(spec["exact"]))
            err = 0.0 if ok else math.inf
            result[name] = {"error": err, "tolerance": 0.0, "passed": ok}
            continue
        ref = reference_array(spec)
        if cand.shape != ref.shape:
            result[name] = {"error": math.inf, "tolerance": base, "passed": False, "shape": list(cand.shape)}
            continue
        err = float(np.max(np.abs(cand - ref))) if ref.size else 0.0
        if not np.all(np.isfinite(cand)):
            err = math.inf                          # NaN or inf in the answer: this vector fails
        limit = base + float(spec["bound"])
        result[name] = {"error": err, "tolerance": limit, "passed": bool(err <= limit)}
    return {"passed": all(r["passed"] for r in result.values()), "outputs": result}


# --- JSON Schema of a vector file ----------------------------------------------------------------
VECTOR_SCHEMA: dict = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://dqverify.invalid/schemas/dqverify.vectors-1.schema.json",
    "title": "dqverify.vectors/1 test vector",
    "type": "object",
    "required": ["schema", "id", "family", "member", "operation", "description", "components", "digits",
                 "inputs", "outputs", "tolerance"],
    "properties": {
        "schema": {"const": SCHEMA_ID},
        "id": {"type": "string", "pattern": "^[a-z0-9][a-z0-9-]*$"},
        "family": {"enum": list(FAMILIES)},
        "member": {"type": "string"},
        "operation": {"enum": ["axyb", "axyb-hermitian", "dqsys", "products", "qrank-pinv", "dq-eig",
                               "handeye-axxb", "handeye-axyb", *EXPLOG_OPERATIONS]},
        "description": {"type": "string"},
        "components": {"const": COMPONENTS},
        "digits": {"const": DIGITS},
        "inputs": {"type": "object", "minProperties": 1, "additionalProperties": {"$ref": "#/$defs/value"}},
        "outputs": {"type": "object", "minProperties": 1, "additionalProperties": {"$ref": "#/$defs/value"}},
        "tolerance": {
            "type": "object",
            "required": ["policy", "error", "c", "cond", "cond_power", "unit_roundoff", "scale", "absolute"],
            "properties": {
                "policy": {"type": "string"}, "error": {"type": "string"}, "note": {"type": "string"},
                "c": {"type": "number", "exclusiveMinimum": 0}, "cond": {"type": "number", "minimum": 1},
                "cond_power": {"type": "integer", "minimum": 0}, "unit_roundoff": {"const": UNIT_ROUNDOFF},
                "scale": {"type": "number", "exclusiveMinimum": 0}, "absolute": {"type": "number", "minimum": 0},
            },
        },
        "details": {"type": "object"},
    },
    "$defs": {
        "rational": {"type": "string", "pattern": "^-?[0-9]+(/[1-9][0-9]*)?$"},
        "decimal": {"type": "string", "pattern": "^-?[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?$"},
        "rationals": {"anyOf": [{"$ref": "#/$defs/rational"},
                                {"type": "array", "items": {"$ref": "#/$defs/rationals"}}]},
        "decimals": {"anyOf": [{"$ref": "#/$defs/decimal"},
                               {"type": "array", "items": {"$ref": "#/$defs/decimals"}}]},
        "value": {
            "type": "object",
            "required": ["type", "shape", "exact", "decimal", "bound"],
            "properties": {
                "type": {"enum": ["dq", "q", "real", "int"]},
                "shape": {"type": "array", "items": {"type": "integer", "minimum": 0}},
                "exact": {"anyOf": [{"type": "null"}, {"$ref": "#/$defs/rationals"}]},
                "decimal": {"$ref": "#/$defs/decimals"},
                "bound": {"type": "number", "minimum": 0},
                "bound_basis": {"type": "string"},
            },
            "allOf": [
                {"if": {"properties": {"type": {"const": "dq"}}},
                 "then": {"properties": {"shape": {"minItems": 2, "maxItems": 2}}}},
                {"if": {"properties": {"type": {"const": "q"}}},
                 "then": {"properties": {"shape": {"minItems": 2, "maxItems": 2}}}},
            ],
        },
    },
}
