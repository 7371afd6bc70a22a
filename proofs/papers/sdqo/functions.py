"""Paper sdqo, Sections 2-3 in the mp tier: formulas (1), (2), (5), (9)-(11), Theorems 2.1, 2.2,
the standard-function examples, Theorems 3.2, 3.5, 3.6 and Corollaries 3.3, 3.4.

A dual quaternion function is *standard* when the standard part of its value depends only on
the standard part of its argument.  Each standardness check draws an argument, redraws its
dual part keeping the standard part, and compares the standard parts of the two values in a
private mpmath context at 40 digits (agreement to 1e-30 counts as equal).

Finding: (9) prints ln q^ = (theta x + eps p^b)/2 for q^ = q + (eps/2) q p^b.  With exp the
power series of dual quaternions, exp((theta x + eps p^b)/2) = q^ only when p^b is parallel to
the axis x (or theta = 0): the dual part of exp(a + eps b) is int_0^1 e^{sa} b e^{(1-s)a} ds,
which is q b only if b commutes with a.  The proof of Theorem 3.5 relies on (9); its conclusion
still holds, because the standard part of ln q^ is ln q whatever (9) says.
"""
from __future__ import annotations

import mpmath
import numpy as np

from dqverify.numeric import EXACT, DQMatrix, QMatrix, mp_tier
from dqverify.numeric.dqeig import exact_hermitian_instance, hermitian_eig, perturbation_check
from dqverify.numeric.dqfunctions import (
    DualQuaternion,
    dot,
    paper_log,
    quaternion_exp,
    quaternion_log,
    rotation_quaternion,
    two_norm,
)
from dqverify.numeric.dual import DualNumber
from dqverify.proofs.checks import sampled_check
from dqverify.proofs.model import Check, Claim, Verdict

__all__ = ["claims"]

DPS = 40
TOL = 1e-30


def _ctx():
    ctx = mpmath.MPContext()
    ctx.dps = DPS
    return ctx


def _close(a, b) -> bool:
    return abs(float(a - b)) <= TOL * max(1.0, abs(float(a)), abs(float(b)))


def _random_dq(rng, ctx, appreciable: bool = True) -> DualQuaternion:
    st = tuple(ctx.mpf(int(v)) / 7 for v in rng.integers(-9, 10, size=4))
    if appreciable and all(v == 0 for v in st):
        st = (ctx.mpf(1),) + st[1:]
    if not appreciable:
        st = tuple(ctx.mpf(0) for _ in range(4))
    du = tuple(ctx.mpf(int(v)) / 5 for v in rng.integers(-9, 10, size=4))
    return DualQuaternion(st, du)


def _redraw_dual(rng, ctx, x: DualQuaternion) -> DualQuaternion:
    return DualQuaternion(x.st, tuple(ctx.mpf(int(v)) / 3 for v in rng.integers(-9, 10, size=4)))


def _vector(rng, ctx, n=2, all_infinitesimal=False):
    return [_random_dq(rng, ctx, appreciable=not all_infinitesimal) for _ in range(n)]


def _unit_axis(rng, ctx):
    v = [ctx.mpf(int(c)) for c in rng.integers(-5, 6, size=3)]
    if all(c == 0 for c in v):
        v[0] = ctx.mpf(1)
    norm = ctx.sqrt(sum(c * c for c in v))
    return tuple(c / norm for c in v)


# --- (1), (2), (5), (9), (10), (11) ---------------------------------------------------------------

def _eq12_sample(rng, tally):
    ctx = _ctx()
    theta = ctx.mpf(int(rng.integers(1, 628))) / 100                 # (0, 2 pi)
    x = _unit_axis(rng, ctx)
    q = rotation_quaternion(theta, x, ctx)
    tally.add("theta in (0, 2 pi)")
    exp_form = quaternion_exp((0, *(theta / 2 * c for c in x)), ctx)
    if not all(_close(a, b) for a, b in zip(q, exp_form)):
        return {"part": "(1) cos(theta/2) + x sin(theta/2) = e^(theta x / 2)", "theta": str(theta)}
    log = quaternion_log(q, ctx)
    if not all(_close(a, b) for a, b in zip(log, (0, *(theta / 2 * c for c in x)))):
        return {"part": "(2) ln q = theta x / 2", "theta": str(theta)}
    return None


def _eq5_sample(rng, tally):
    ctx = _ctx()
    appreciable = bool(rng.integers(0, 4))
    q = _random_dq(rng, ctx, appreciable)
    tally.add("appreciable" if appreciable else "infinitesimal")
    mag = q.magnitude(ctx)
    if appreciable:
        product = q * q.conj()                                    # a dual number (its i, j, k parts vanish)
        square = mag * mag
        if not (_close(square.std, product.st[0]) and _close(square.dual, product.du[0])
                and all(_close(c, 0) for c in product.st[1:] + product.du[1:])):
            return {"part": "|q^|^2 = q^ q^*, a dual number", "q": [str(c) for c in q.to_vector8()]}
    else:
        norm_d = ctx.sqrt(sum(c * c for c in q.du))
        if not (_close(mag.std, 0) and _close(mag.dual, norm_d)):
            return {"part": "|q^| = |q_d| eps for infinitesimal q^", "q": [str(c) for c in q.to_vector8()]}
    return None


def _eq9_sample(parallel: bool | None):
    def sample(rng, tally):
        ctx = _ctx()
        theta = ctx.mpf(int(rng.integers(1, 300))) / 100
        x = _unit_axis(rng, ctx)
        kind = parallel if parallel is not None else bool(rng.integers(0, 2))
        if kind:
            scale = ctx.mpf(int(rng.integers(-5, 6))) / 3
            p = tuple(scale * c for c in x)
        else:
            p = tuple(ctx.mpf(int(c)) / 3 for c in rng.integers(-5, 6, size=3))
            cross = (x[1] * p[2] - x[2] * p[1], x[2] * p[0] - x[0] * p[2], x[0] * p[1] - x[1] * p[0])
            if all(abs(c) < 1e-20 for c in cross):
                tally.add("drawn parallel")
                kind = True
        q_hat = DualQuaternion.from_rotation_translation(theta, x, p, ctx)
        via_paper = paper_log(theta, x, p).exp(ctx)
        via_series = paper_log(theta, x, p).exp(ctx, terms=60)           # independent evaluation
        if via_paper.max_abs_difference(via_series) > 1e-25:
            return {"part": "closed-form and series exponentials agree", "theta": str(theta)}
        difference = via_paper.max_abs_difference(q_hat)
        tally.add("p parallel to x" if kind else "p not parallel to x")
        holds = difference < 1e-25
        if parallel is None and holds != kind:
            return {"part": "(9) holds exactly when p^b is parallel to x", "theta": str(theta),
                    "x": [str(c) for c in x], "p": [str(c) for c in p], "difference": f"{difference:.3e}"}
        if parallel is False and not holds:
            return {"part": "(9): exp((theta x + eps p^b)/2) = q + (eps/2) q p^b", "theta": str(theta),
                    "axis x": [str(c) for c in x], "p^b": [str(c) for c in p],
                    "exp of the printed log": [str(c) for c in via_paper.to_vector8()],
                    "q^ of (7)": [str(c) for c in q_hat.to_vector8()], "max difference": f"{difference:.6e}"}
        return None
    return sample


def _norm_sample(rng, tally):
    ctx = _ctx()
    infinitesimal = not bool(rng.integers(0, 3))
    x = _vector(rng, ctx, 3, all_infinitesimal=infinitesimal)
    tally.add("all infinitesimal (11)" if infinitesimal else "appreciable (10)")
    norm = two_norm(x, ctx)
    gram = dot(x, x)
    if infinitesimal:
        expected = ctx.sqrt(sum(c * c for v in x for c in v.du))
        if not (_close(norm.std, 0) and _close(norm.dual, expected) and _close(gram.st[0], 0) and _close(gram.du[0], 0)):
            return {"part": "(11) read as sqrt(sum |(x_i)_d|^2) eps; x^* x = 0", "x": [str(v.to_vector8()) for v in x]}
    else:
        square = norm * norm
        if not (_close(square.std, gram.st[0]) and _close(square.dual, gram.du[0])):
            return {"part": "(10): ||x^||_2^2 = x^* x", "x": [str(v.to_vector8()) for v in x]}
    return None


# --- standardness ------------------------------------------------------------------------------

def _std(value) -> float:
    if isinstance(value, DualNumber):
        return value.std
    if isinstance(value, DualQuaternion):
        return value.st
    raise TypeError(type(value))


def _same_standard(a, b) -> bool:
    sa, sb = _std(a), _std(b)
    if isinstance(sa, tuple):
        return all(_close(u, v) for u, v in zip(sa, sb))
    return _close(sa, sb)


def _dual_min(a: DualNumber, b: DualNumber) -> DualNumber:
    return a if a <= b else b


def _dual_max(a: DualNumber, b: DualNumber) -> DualNumber:
    return a if a >= b else b


def _hermitian_from(rng, x_std: np.ndarray, x_dual: np.ndarray) -> DQMatrix:
    n = 2
    tier = mp_tier(DPS)
    data = tier.zeros((8, n, n))
    data[:4] = tier.asarray(x_std)
    data[4:] = tier.asarray(x_dual)
    M = DQMatrix(data, tier)
    return M + M.H


_FUNCTIONS = {
    "magnitude |x_1|": lambda x, ctx: x[0].magnitude(ctx),
    "2-norm ||x||_2": lambda x, ctx: two_norm(x, ctx),
    "power x_1^3": lambda x, ctx: x[0] * x[0] * x[0],
}


def _standard_sample(kind: str):
    def sample(rng, tally):
        ctx = _ctx()
        x = _vector(rng, ctx, 2)
        y = [_redraw_dual(rng, ctx, v) for v in x]
        f, g = _FUNCTIONS["magnitude |x_1|"], _FUNCTIONS["2-norm ||x||_2"]
        if kind in _FUNCTIONS:
            values = (_FUNCTIONS[kind](x, ctx), _FUNCTIONS[kind](y, ctx))
        elif kind == "sum":
            values = tuple(f(v, ctx) + g(v, ctx) for v in (x, y))
        elif kind == "product":
            values = tuple(f(v, ctx) * g(v, ctx) for v in (x, y))
        elif kind == "minimum":
            values = tuple(_dual_min(f(v, ctx), g(v, ctx) - DualNumber(ctx.mpf(1), ctx.mpf(0))) for v in (x, y))
        elif kind == "maximum":
            values = tuple(_dual_max(f(v, ctx), g(v, ctx) - DualNumber(ctx.mpf(1), ctx.mpf(0))) for v in (x, y))
        elif kind == "sum, product, min, max of three":
            fs = [f, g, lambda v, c: v[1].magnitude(c)]
            values = []
            for v in (x, y):
                parts = [h(v, ctx) for h in fs]
                total, prod = parts[0] + parts[1] + parts[2], parts[0] * parts[1] * parts[2]
                low = _dual_min(_dual_min(parts[0], parts[1]), parts[2])
                high = _dual_max(_dual_max(parts[0], parts[1]), parts[2])
                values.append((total, prod, low, high))
            if not all(_same_standard(a, b) for a, b in zip(*values)):
                return {"part": kind, "x": [str(c) for c in x[0].to_vector8()]}
            tally.add("checked")
            return None
        elif kind == "power m of a standard function":
            m = int(rng.integers(1, 6))
            values = (f(x, ctx) ** m, f(y, ctx) ** m)
        elif kind in ("log of a unit-valued standard function", "exp of a unit-valued standard function"):
            def unit(v):
                mag = v[0].magnitude(ctx)
                inverse = DualNumber(1 / mag.std, -mag.dual / (mag.std * mag.std))
                return v[0].dual_scale(inverse)                 # x^ / |x^|: unit, standard
            ux, uy = unit(x), unit(y)
            if not (ux.is_unit(tol=1e-30) and uy.is_unit(tol=1e-30)):
                return {"part": "x^ / |x^| is a unit dual quaternion", "x": [str(c) for c in x[0].to_vector8()]}
            if kind.startswith("log"):
                try:
                    values = (ux.log(ctx), uy.log(ctx))
                except ValueError:
                    tally.add("log undefined (negative real standard part)")
                    return None
            else:
                values = (ux.exp(ctx), uy.exp(ctx))
        elif kind == "composition":
            def composite(v):
                inner = g(v, ctx)                                     # R^-valued standard function of x^
                return DualQuaternion.from_dual_number(inner).magnitude(ctx)   # |.| applied to it
            values = (composite(x), composite(y))
        else:
            raise ValueError(kind)
        tally.add("checked")
        if not _same_standard(*values):
            return {"part": f"{kind} is standard", "x": [str(c) for c in x[0].to_vector8()],
                    "values": [str(values[0]), str(values[1])]}
        return None
    return sample


def _eigenvalue_standard_sample(rng, tally):
    tier = mp_tier(DPS)
    std = rng.integers(-3, 4, size=(4, 2, 2)).astype(object)
    A1 = _hermitian_from(rng, std, rng.integers(-3, 4, size=(4, 2, 2)).astype(object))
    A2 = _hermitian_from(rng, std, rng.integers(-3, 4, size=(4, 2, 2)).astype(object))
    e1, e2 = hermitian_eig(A1, tier), hermitian_eig(A2, tier)
    tally.add("2 x 2 Hermitian, dual part redrawn")
    for k, (a, b) in enumerate(zip(e1.values, e2.values)):
        if abs(float(a.std - b.std)) > 1e-25:
            return {"part": f"lambda_{k + 1} is standard", "values": [str(a), str(b)]}
    return None


# --- Theorems 2.1, 2.2 -------------------------------------------------------------------------------

_MULTIPLICITIES = [(1, 1), (2,), (2, 1), (1, 2), (3,), (1, 1, 1)]


def _thm21_sample(rng, tally):
    count = sum(v for k, v in tally.counts.items() if k.startswith("multiplicities"))
    multiplicities = _MULTIPLICITIES[count % len(_MULTIPLICITIES)]          # every pattern in turn
    n = sum(multiplicities)
    A, expected = exact_hermitian_instance(rng, n, multiplicities)
    tier = mp_tier(DPS)
    eig = hermitian_eig(A.to_tier(tier), tier)
    tally.add(f"multiplicities {multiplicities}")
    found = sorted(((float(v.std), float(v.dual)) for v in eig.values), reverse=True)
    want = sorted(((float(v.std), float(v.dual)) for v in expected), reverse=True)
    record = {"multiplicities": list(multiplicities), "expected": [str(v) for v in expected],
              "found": [str(v) for v in eig.values]}
    if len(eig.values) != n or any(abs(a[0] - b[0]) > 1e-25 or abs(a[1] - b[1]) > 1e-20 for a, b in zip(found, want)):
        return {"part": "Sigma^ of (13) has the constructed eigenvalues", **record}
    ordered = all(eig.values[i] >= eig.values[i + 1] for i in range(n - 1))
    if not ordered:
        return {"part": "(13) orders lambda_1 > ... and lambda_(i,1) >= ...", **record}
    if max(eig.residual(), eig.unitarity_residual(), eig.diagonalization_residual()) > 1e-25:
        return {"part": "Sigma^ = U^^* A^ U^ with U^ unitary", **record,
                "residuals": [eig.residual(), eig.unitarity_residual(), eig.diagonalization_residual()]}
    drift = perturbation_check(A.to_tier(tier), eig, tier.scalar("1e-15"), tier)
    if drift > 1e-10:
        return {"part": "independent check: eigenvalues of A + t A_d are lambda + t lambda_d + O(t^2)", **record,
                "deviation / t": drift}
    return None


def _quadratic_form(A: DQMatrix, x: DQMatrix) -> DualNumber:
    value = x.H @ A @ x                                    # 1 x 1, a dual number for Hermitian A
    return DualNumber(value.data[0, 0, 0], value.data[4, 0, 0])


def _thm22_sample(rng, tally):
    """PSD / PD against the definition: exact quadratic forms on exact instances with chosen eigenvalues."""
    from flint import fmpq as Fraction  # the exact tier's rationals, comparable with its entries

    pattern = sum(tally.counts.values()) % 4
    if pattern == 0:
        std, dual, label = [Fraction(2), Fraction(1)], [Fraction(1), Fraction(-3)], "positive, appreciable"
    elif pattern == 1:
        std, dual, label = [Fraction(2), Fraction(0)], [Fraction(1), Fraction(1)], "nonnegative, 0 + eps"
    elif pattern == 2:
        std, dual, label = [Fraction(2), Fraction(0)], [Fraction(1), Fraction(-1)], "0 - eps: negative"
    else:
        std, dual, label = [Fraction(1), Fraction(-1)], [Fraction(0), Fraction(0)], "negative standard part"
    A, values = exact_hermitian_instance(rng, 2, (1, 1), dual, standard_values=std)
    eig_values = sorted(values, reverse=True)
    nonnegative = all(v >= 0 for v in eig_values)
    positive_appreciable = all(v > 0 and v.is_appreciable() for v in eig_values)
    tally.add(label)
    # search for a violating vector: random exact vectors and the eigenvector directions
    worst_psd, worst_pd = None, None
    for trial in range(40):
        x = DQMatrix.random_integer(2, 1, rng, bound=2)
        if trial % 4 == 0:
            x = DQMatrix.from_parts(x.standard, QMatrix.zeros(2, 1))
        form = _quadratic_form(A, x)
        if form < 0:
            worst_psd = (x, form)
        if x.standard.data.any() and not (form > 0 and form.is_appreciable()):
            worst_pd = (x, form)
    # exact null vectors of the standard part: there the form is eps x^* A_d x
    from dqverify.proofs.bruteforce import solution_set

    real = A.standard.real_representation()
    space = solution_set(real, EXACT.zeros((real.shape[0], 1)))
    for k in range(space.null_basis.shape[1]):
        v = QMatrix.from_real_column(space.null_basis[:, k:k + 1], EXACT)
        column = DQMatrix.from_parts(v, QMatrix.zeros(2, 1))
        form = _quadratic_form(A, column)
        if form < 0:
            worst_psd = (column, form)
        if not (form > 0 and form.is_appreciable()):
            worst_pd = worst_pd or (column, form)
    if nonnegative and worst_psd is not None:
        return {"part": "nonnegative eigenvalues => x^* A x >= 0", "case": label, "form": str(worst_psd[1])}
    if not nonnegative and worst_psd is None:
        return {"part": "a negative eigenvalue => some x^* A x < 0", "case": label}
    if positive_appreciable and worst_pd is not None:
        return {"part": "positive appreciable eigenvalues => positive definite", "case": label, "form": str(worst_pd[1])}
    return None


def claims() -> list[Claim]:
    mp = f"mp tier, {DPS} digits, agreement to {TOL:g}"
    return [
        Claim(id="sdqo:eq1", title="Formulas (1) and (2): a rotation quaternion and its logarithm",
              statement=r"(1) $q=\cos(\theta/2)+x\sin(\theta/2)=e^{\frac\theta2x}$; (2) $\ln q=\frac\theta2x$.",
              expected=Verdict.CONFIRMED, reading="(2) with the principal logarithm, theta in (0, 2 pi).",
              checks=(Check("exp and log in mp", "mp", sampled_check(_eq12_sample, 40, 10, "mp", "sdqo:eq1", mp)),)),
        Claim(id="sdqo:eq5", title="Formula (5): the magnitude of a dual quaternion is a dual number",
              statement=r"$|\hat q|=|q|+\frac{qq_d^*+q_dq^*}{2|q|}\epsilon$ ($q\ne0$), $|q_d|\epsilon$ otherwise.",
              expected=Verdict.CONFIRMED,
              reading="Decided as: |q^|^2 = q^ q^* (a dual number) for appreciable q^, and |q_d| eps otherwise.",
              checks=(Check("against q^ q^*", "mp", sampled_check(_eq5_sample, 40, 10, "mp", "sdqo:eq5", mp,
                                                                 required_kinds=("appreciable", "infinitesimal"))),)),
        Claim(id="sdqo:eq9", title="Formula (9): the logarithm of a unit dual quaternion",
              statement=r"$\ln\hat q=\frac12(\theta x+\epsilon p^b)$ for $\hat q=q+\frac\epsilon2qp^b$.",
              expected=Verdict.REFUTED,
              reading="Checked as exp((theta x + eps p^b)/2) = q^, with exp the dual quaternion power series "
                      "(closed form, cross-checked against 60 series terms).",
              checks=(Check("exp of the printed logarithm", "mp",
                            sampled_check(_eq9_sample(False), 20, 5, "mp", "sdqo:eq9", mp + ", p^b not parallel to x")),)),
        Claim(id="sdqo:eq9/corrected", title="Formula (9), corrected: it holds exactly when p^b is parallel to the axis",
              statement=r"$\exp(\frac12(\theta x+\epsilon p^b))=q+\frac\epsilon2qp^b$ iff $p^b\parallel x$ (for "
                        r"$\theta\in(0,2\pi)$).", form="corrected", expected=Verdict.CONFIRMED,
              checks=(Check("parallel and generic translations", "mp",
                            sampled_check(_eq9_sample(None), 40, 10, "mp", "sdqo:eq9/corrected", mp,
                                          required_kinds=("p parallel to x", "p not parallel to x"))),)),
        Claim(id="sdqo:eq10", title="Formulas (10) and (11): the 2-norm of a dual quaternion vector",
              statement=r"(10) $\|\hat{\mathbf x}\|_2=\sqrt{\sum_i|\hat x_i|^2}$; (11) $\|\hat{\mathbf x}\|_2="
                        r"\sqrt{\sum_i|(x_i)_d|^2}\,\epsilon$ if every $\hat x_i$ is infinitesimal.",
              expected=Verdict.CONFIRMED,
              reading="(11) is printed as sqrt(sum |(x_i)_d|^2 eps): the square root of a nonzero infinitesimal dual "
                      "number does not exist, so it is read as sqrt(sum |(x_i)_d|^2) eps. Checked: ||x^||_2^2 = x^* x.",
              checks=(Check("against x^* x", "mp", sampled_check(_norm_sample, 40, 10, "mp", "sdqo:eq10", mp,
                                                                required_kinds=("appreciable (10)",
                                                                                "all infinitesimal (11)"))),)),
        Claim(id="sdqo:thm2.1", title="Theorem 2.1: eigendecomposition of a dual quaternion Hermitian matrix",
              statement=r"$\hat\Sigma=\hat U^*\hat A\hat U$ with $\hat U$ unitary and $\hat\Sigma$ as in (13), "
                        r"$\hat A\hat{\mathbf u}_{i,j}=\hat{\mathbf u}_{i,j}(\lambda_i+\lambda_{i,j}\epsilon)$ (14).",
              expected=Verdict.CONFIRMED,
              reading="Exact instances A^ = U^ Sigma^ U^^* with chosen (repeated) eigenvalues, U^ rational and unitary "
                      "(Cayley transform); decomposed in mp and cross-checked by first-order perturbation of A + t A_d.",
              checks=(Check("known spectra, repeated standard eigenvalues", "mp",
                            sampled_check(_thm21_sample, 18, 6, "mp", "sdqo:thm2.1",
                                          "n <= 3, multiplicities (1,1), (2), (2,1), (1,2), (3), (1,1,1); " + mp,
                                          required_kinds=("multiplicities (2, 1)", "multiplicities (3,)"))),)),
        Claim(id="sdqo:thm2.2", title="Theorem 2.2: n dual number eigenvalues; semidefiniteness by their signs",
              statement=r"$\hat A$ has exactly $n$ eigenvalues, all dual numbers; it is positive semidefinite (definite) "
                        r"iff they are nonnegative (positive and appreciable).", expected=Verdict.CONFIRMED,
              uses=("sdqo:thm2.1",),
              reading="Exact 2 x 2 instances with eigenvalue patterns: positive appreciable, 0 + eps, 0 - eps, negative; "
                      "the quadratic form x^* A^ x is evaluated exactly on random and eigenvector directions.",
              checks=(Check("the definition against the eigenvalues", "exact",
                            sampled_check(_thm22_sample, 24, 8, "exact", "sdqo:thm2.2",
                                          "2 x 2 exact instances, 40 random exact vectors each plus eigenvectors",
                                          required_kinds=("positive, appreciable", "nonnegative, 0 + eps",
                                                          "0 - eps: negative"))),)),
        Claim(id="sdqo:sec3/magnitude", title="Section 3: the magnitude is a standard function",
              statement=r"$|\hat x|$ has standard part $|x|$.", expected=Verdict.CONFIRMED, uses=("sdqo:eq5",),
              checks=(Check("dual part redrawn", "mp", sampled_check(_standard_sample("magnitude |x_1|"), 30, 8, "mp",
                                                                    "sdqo:sec3/magnitude", mp)),)),
        Claim(id="sdqo:sec3/2-norm", title="Section 3: the 2-norm is a standard function",
              statement=r"$\|\hat{\mathbf x}\|_2$ has standard part $\|\mathbf x\|_2$.", expected=Verdict.CONFIRMED,
              uses=("sdqo:eq10",),
              checks=(Check("dual part redrawn", "mp", sampled_check(_standard_sample("2-norm ||x||_2"), 30, 8, "mp",
                                                                    "sdqo:sec3/2-norm", mp)),)),
        Claim(id="sdqo:sec3/eigenvalue", title="Section 3: the k-th largest eigenvalue is a standard function",
              statement=r"$\hat\lambda_k(\hat A)$ has standard part $\lambda_k(A)$.", expected=Verdict.CONFIRMED,
              uses=("sdqo:thm2.1",),
              checks=(Check("dual part redrawn", "mp", sampled_check(_eigenvalue_standard_sample, 16, 5, "mp",
                                                                    "sdqo:sec3/eigenvalue", mp)),)),
        Claim(id="sdqo:thm3.2", title="Theorem 3.2: sums, products, minima and maxima of standard functions",
              statement=r"If $\hat f,\hat g$ are standard, so are $\hat f+\hat g$, $\hat f\hat g$, $\min$ and $\max$.",
              expected=Verdict.CONFIRMED,
              reading="Instantiated with f = |x_1| and g = ||x||_2 (and g - 1 for min/max so that both branches occur); "
                      "min and max in the paper's total order.",
              checks=tuple(Check(kind, "mp", sampled_check(_standard_sample(kind), 30, 8, "mp", f"sdqo:thm3.2/{kind}", mp))
                           for kind in ("sum", "product", "minimum", "maximum"))),
        Claim(id="sdqo:cor3.3", title="Corollary 3.3: the same for m functions",
              statement=r"Sums, products, minima and maxima of $m$ standard functions are standard.",
              expected=Verdict.CONFIRMED, uses=("sdqo:thm3.2",),
              checks=(Check("three functions", "mp", sampled_check(_standard_sample("sum, product, min, max of three"),
                                                                  30, 8, "mp", "sdqo:cor3.3", mp)),)),
        Claim(id="sdqo:cor3.4", title="Corollary 3.4: powers of a standard function",
              statement=r"$(\hat f)^m$ is standard.", expected=Verdict.CONFIRMED, uses=("sdqo:thm3.2",),
              checks=(Check("m in 1..5", "mp", sampled_check(_standard_sample("power m of a standard function"),
                                                            30, 8, "mp", "sdqo:cor3.4", mp)),)),
        Claim(id="sdqo:thm3.5", title="Theorem 3.5: log and exp of a standard unit dual quaternion function",
              statement=r"If $\hat f:\hat{\mathbb Q}\to\hat{\mathbb R}$ is a standard unit dual quaternion function, then "
                        r"$\ln\hat f$ and $e^{\hat f}$ are standard.", expected=Verdict.CONFIRMED,
              uses=("sdqo:eq9",),
              reading="The codomain is printed as the dual numbers, but the proof treats values as unit dual "
                      "quaternions; read as f^ with unit dual quaternion values (instantiated with x^/|x^|). The proof "
                      "uses (9), which is REFUTED; the conclusion holds because the standard part of ln q^ is ln q.",
              checks=(Check("logarithm", "mp", sampled_check(_standard_sample("log of a unit-valued standard function"),
                                                            30, 8, "mp", "sdqo:thm3.5/log", mp)),
                      Check("exponential", "mp", sampled_check(_standard_sample("exp of a unit-valued standard function"),
                                                              30, 8, "mp", "sdqo:thm3.5/exp", mp)))),
        Claim(id="sdqo:thm3.6", title="Theorem 3.6: composition of standard functions",
              statement=r"For standard $\hat f:\hat{\mathbb Q}\to\hat{\mathbb R}$ and $\hat g:\hat{\mathbb Q}^n\to\hat{\mathbb R}$, "
                        r"$\hat f\circ\hat g$ is standard.", expected=Verdict.CONFIRMED,
              reading="Instantiated with g = ||x||_2 and f = |.| (a dual number is a dual quaternion).",
              checks=(Check("composition", "mp", sampled_check(_standard_sample("composition"), 30, 8, "mp",
                                                              "sdqo:thm3.6", mp)),)),
    ]
