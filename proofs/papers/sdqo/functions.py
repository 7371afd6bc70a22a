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
from dqverify.proofs.authoring import Check, Claim, Verdict, sampled_check

from . import families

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
    appreciable = tally.cycle((True, True, True, False))          # both kinds, whatever the seed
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
        kind = parallel if parallel is not None else tally.cycle((True, False))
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
    infinitesimal = tally.cycle((False, False, True))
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


def _standard_sample(kind: str, part: str = "standard"):
    """The fixed function ``kind`` of :data:`_FUNCTIONS` is standard (``part="dual"``: a mutant, its dual
    part too depends on x only)."""
    def sample(rng, tally):
        ctx = _ctx()
        x = _vector(rng, ctx, 2)
        y = [_redraw_dual(rng, ctx, v) for v in x]
        values = (_FUNCTIONS[kind](x, ctx), _FUNCTIONS[kind](y, ctx))
        tally.add("checked")
        same = _same_standard(*values) if part == "standard" else _close(values[0].dual, values[1].dual)
        if not same:
            return {"part": f"{kind} is standard" if part == "standard" else f"the dual part of {kind} depends on x only",
                    "x": [str(c) for c in x[0].to_vector8()], "values": [str(values[0]), str(values[1])]}
        return None
    return sample


# --- universal statements: random families of standard functions ----------------------------------

_OPERATIONS = ("sum", "product", "minimum", "maximum")


def _combine(kind: str, values):
    if kind == "sum":
        total = values[0]
        for v in values[1:]:
            total = total + v
        return total
    if kind == "product":
        total = values[0]
        for v in values[1:]:
            total = total * v
        return total
    pick = _dual_min if kind == "minimum" else _dual_max
    best = values[0]
    for v in values[1:]:
        best = pick(best, v)
    return best


def _record(x, functions, values) -> dict:
    return {"functions": [f.text for f in functions], "x": [[str(c) for c in v.to_vector8()] for v in x],
            "standard parts of the two values": [str(families._standard_part(v)[0]) for v in values]}


def family_sample(statement: str, drop: str = ""):
    """One instance of a universal statement over standard functions, the functions drawn from the
    instance's seeded generator (:mod:`.families`).  ``drop`` names the hypothesis a mutant drops
    ("f": the first function is not standard; "inner"/"outer" for the composition; "unit")."""
    def sample(rng, tally):
        ctx = _ctx()
        x = families.random_vector(rng, ctx)
        y = families.redraw_dual(rng, ctx, x)
        if statement in _OPERATIONS or statement == "m functions":
            count = int(rng.integers(2, 6)) if statement == "m functions" else 2
            functions = [families.non_standard(rng, ctx) if drop == "f" and k == 0 else families.random_standard(rng, ctx)
                         for k in range(count)]
            if statement in ("minimum", "maximum") and not drop:
                # both branches, whatever the seed: on every other instance the pair is swapped so that
                # the second function is the one the operation picks
                a, b = functions[0](x), functions[1](x)
                picks_first = _combine(statement, [a, b]) is a
                if picks_first == (tally.cycle(("first", "second")) == "second"):
                    functions.reverse()
            for f in functions:
                for tag in f.tags:
                    tally.add(tag)
            kinds = _OPERATIONS if statement == "m functions" else (statement,)
            for kind in kinds:
                if kind in ("minimum", "maximum") and count == 2:
                    a, b = functions[0](x), functions[1](x)
                    chosen = _combine(kind, [a, b])
                    tally.add(f"{kind}: first" if chosen is a else f"{kind}: second")
                values = [_combine(kind, [f(v) for f in functions]) for v in (x, y)]
                if not families.same_standard(*values):
                    return {"part": f"the {kind} of {count} standard functions is standard", **_record(x, functions, values)}
            return None
        if statement == "power":
            f = families.non_standard(rng, ctx) if drop == "f" else families.random_standard(rng, ctx)
            m = int(rng.integers(1, 6))
            for tag in f.tags:
                tally.add(tag)
            tally.add(f"m = {m}")
            values = [f(v) ** m for v in (x, y)]
            if not families.same_standard(*values):
                return {"part": f"(f^)^{m} is standard", **_record(x, [f], values), "m": m}
            return None
        if statement in ("log", "exp"):
            unit, standard = "unit" not in drop.split("-"), "f" not in drop.split("-")
            h = families.random_unit_valued(rng, ctx, standard=standard) if unit else \
                families.random_dq_valued(rng, ctx, standard=standard)
            for tag in h.tags:
                tally.add(tag)
            arguments = [h(v) for v in (x, y)]
            if not arguments[0].is_appreciable():
                tally.add("infinitesimal value")
                return None
            if unit and not all(a.is_unit(tol=1e-30) for a in arguments):
                return {"part": "h / |h| is a unit dual quaternion", "function": h.text}
            try:
                values = [a.log(ctx) if statement == "log" else a.exp(ctx) for a in arguments]
            except ValueError:
                tally.add("log undefined (negative real standard part)")
                return None
            tally.add("unit values" if unit else "values not unit")
            if not families.same_standard(*values):
                return {"part": f"{statement} of a standard {'unit ' if unit else ''}dual quaternion function is standard",
                        **_record(x, [h], values)}
            return None
        if statement == "composition":
            g = families.non_standard(rng, ctx) if drop == "inner" else families.random_standard(rng, ctx)
            f = families.non_standard(rng, ctx, n=1) if drop == "outer" else families.random_standard(rng, ctx, n=1)
            for tag in g.tags:
                tally.add("inner " + tag)
            for tag in f.tags:
                tally.add("outer " + tag)
            values = [f([DualQuaternion.from_dual_number(g(v))]) for v in (x, y)]
            if not families.same_standard(*values):
                return {"part": "f^ o g^ is standard", **_record(x, [f, g], values)}
            return None
        raise ValueError(statement)
    return sample


def _eigenvalue_standard_sample(rng, tally, part: str = "standard"):
    """The k-th eigenvalue is standard (``part="dual"``: a mutant, its dual part too depends on A only)."""
    tier = mp_tier(DPS)
    std = rng.integers(-3, 4, size=(4, 2, 2)).astype(object)
    A1 = _hermitian_from(rng, std, rng.integers(-3, 4, size=(4, 2, 2)).astype(object))
    A2 = _hermitian_from(rng, std, rng.integers(-3, 4, size=(4, 2, 2)).astype(object))
    e1, e2 = hermitian_eig(A1, tier), hermitian_eig(A2, tier)
    tally.add("2 x 2 Hermitian, dual part redrawn")
    for k, (a, b) in enumerate(zip(e1.values, e2.values)):
        differ = abs(float(a.std - b.std)) > 1e-25 if part == "standard" else abs(float(a.dual - b.dual)) > 1e-20
        if differ:
            what = "is standard" if part == "standard" else "has a dual part that depends on A only"
            return {"part": f"lambda_{k + 1} {what}", "values": [str(a), str(b)]}
    return None


# --- Theorems 2.1, 2.2 -------------------------------------------------------------------------------

_MULTIPLICITIES = [(1, 1), (2,), (2, 1), (1, 2), (3,), (1, 1, 1)]


def _thm21_sample(rng, tally):
    multiplicities = tally.cycle(_MULTIPLICITIES)          # every pattern in turn (by the index: replayable)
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


_THM22_PATTERNS = ("positive, appreciable", "nonnegative, 0 + eps", "0 - eps: negative", "negative standard part")


def thm22_search(rng, label: str) -> dict:
    """An exact 2 x 2 instance with the eigenvalue pattern ``label`` (one of :data:`_THM22_PATTERNS`) and
    a search for vectors violating semidefiniteness / definiteness (random exact vectors, and the
    exact null vectors of the standard part, where the form is eps x^* A_d x)."""
    from flint import fmpq as Fraction  # the exact tier's rationals, comparable with its entries

    std, dual = {
        "positive, appreciable": ([Fraction(2), Fraction(1)], [Fraction(1), Fraction(-3)]),
        "nonnegative, 0 + eps": ([Fraction(2), Fraction(0)], [Fraction(1), Fraction(1)]),
        "0 - eps: negative": ([Fraction(2), Fraction(0)], [Fraction(1), Fraction(-1)]),
        "negative standard part": ([Fraction(1), Fraction(-1)], [Fraction(0), Fraction(0)]),
    }[label]
    A, values = exact_hermitian_instance(rng, 2, (1, 1), dual, standard_values=std)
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
    from dqverify.proofs.authoring import solution_set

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
    return {"label": label, "eigenvalues": sorted(values, reverse=True), "worst_psd": worst_psd, "worst_pd": worst_pd}


def _thm22_sample(rng, tally):
    """PSD / PD against the definition: exact quadratic forms on exact instances with chosen eigenvalues."""
    label = tally.cycle(_THM22_PATTERNS)
    found = thm22_search(rng, label)
    eig_values, worst_psd, worst_pd = found["eigenvalues"], found["worst_psd"], found["worst_pd"]
    nonnegative = all(v >= 0 for v in eig_values)
    positive_appreciable = all(v > 0 and v.is_appreciable() for v in eig_values)
    tally.add(label)
    if nonnegative and worst_psd is not None:
        return {"part": "nonnegative eigenvalues => x^* A x >= 0", "case": label, "form": str(worst_psd[1])}
    if not nonnegative and worst_psd is None:
        return {"part": "a negative eigenvalue => some x^* A x < 0", "case": label}
    if positive_appreciable and worst_pd is not None:
        return {"part": "positive appreciable eigenvalues => positive definite", "case": label, "form": str(worst_pd[1])}
    return None


_FAMILY = ("phi^ o b^: phi a random expression tree of polynomials, exp, sin, sqrt(1 + t^2), scalings, powers and "
           "compositions with random rational coefficients, lifted by dual arithmetic to phi(t) + phi'(t) t_d eps; b^ a "
           "random standard base map: |x_i|, ||x||_2, Re x_i, Re(c^ x_i), |x_i|^2; sometimes a sum of two")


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
              reading="For all standard functions: every instance draws a fresh pair f^, g^ at random (" + _FAMILY + "); "
                      "min and max in the paper's total order, and both branches of each must occur.",
              checks=tuple(Check(kind, "mp", sampled_check(family_sample(kind), 30, 8, "mp", f"sdqo:thm3.2/{kind}",
                                                           mp + "; random standard f^, g^ per instance",
                                                           required_kinds=((f"{kind}: first", f"{kind}: second")
                                                                           if kind in ("minimum", "maximum") else ())))
                           for kind in _OPERATIONS)),
        Claim(id="sdqo:cor3.3", title="Corollary 3.3: the same for m functions",
              statement=r"Sums, products, minima and maxima of $m$ standard functions are standard.",
              expected=Verdict.CONFIRMED, uses=("sdqo:thm3.2",),
              reading="m in 2..5 random standard functions per instance (" + _FAMILY + ").",
              checks=(Check("m random functions", "mp", sampled_check(family_sample("m functions"), 30, 8, "mp",
                                                                     "sdqo:cor3.3", mp + "; m in 2..5 random standard "
                                                                     "functions per instance")),)),
        Claim(id="sdqo:cor3.4", title="Corollary 3.4: powers of a standard function",
              statement=r"$(\hat f)^m$ is standard.", expected=Verdict.CONFIRMED, uses=("sdqo:thm3.2",),
              reading="m in 1..5 and a random standard function per instance (" + _FAMILY + ").",
              checks=(Check("random f^, m in 1..5", "mp", sampled_check(family_sample("power"), 30, 8, "mp", "sdqo:cor3.4",
                                                                       mp + "; random standard f^ per instance")),)),
        Claim(id="sdqo:thm3.5", title="Theorem 3.5: log and exp of a standard unit dual quaternion function",
              statement=r"If $\hat f:\hat{\mathbb Q}\to\hat{\mathbb R}$ is a standard unit dual quaternion function, then "
                        r"$\ln\hat f$ and $e^{\hat f}$ are standard.", expected=Verdict.CONFIRMED,
              uses=("sdqo:eq9",),
              reading="The codomain is printed as the dual numbers, but the proof treats values as unit dual "
                      "quaternions; read as f^ with unit dual quaternion values: h^/|h^| for a random dual quaternion "
                      "polynomial h^ in x^_i with random dual quaternion coefficients, per instance. The proof "
                      "uses (9), which is REFUTED; the conclusion holds because the standard part of ln q^ is ln q.",
              checks=(Check("logarithm", "mp", sampled_check(family_sample("log"), 30, 8, "mp", "sdqo:thm3.5/log",
                                                            mp + "; a random standard unit-valued f^ per instance")),
                      Check("exponential", "mp", sampled_check(family_sample("exp"), 30, 8, "mp", "sdqo:thm3.5/exp",
                                                              mp + "; a random standard unit-valued f^ per instance")))),
        Claim(id="sdqo:thm3.5/unit-not-needed",
              title="Theorem 3.5 without its unit hypothesis: log and exp of any standard dual quaternion function",
              statement=r"If $\hat f$ is a standard dual quaternion valued function (with appreciable values whose "
                        r"standard parts are not negative reals, for $\ln$), then $\ln\hat f$ and $e^{\hat f}$ are "
                        r"standard.", form="corrected", expected=Verdict.CONFIRMED, uses=("sdqo:thm3.5",),
              reading="Found as a mutant of Theorem 3.5 (the unit hypothesis dropped) that no instance refutes: the "
                      "standard part is a ring homomorphism of the dual quaternions onto the quaternions, so the "
                      "standard part of exp(q^) is exp(q) and that of ln(q^) is ln(q), unit or not. The unit "
                      "hypothesis is redundant for the conclusion (it matters for (9) only).",
              checks=(Check("logarithm", "mp", sampled_check(family_sample("log", "unit"), 30, 8, "mp",
                                                            "sdqo:thm3.5/unit-not-needed/log",
                                                            mp + "; a random standard dual quaternion polynomial per "
                                                            "instance, values not unit")),
                      Check("exponential", "mp", sampled_check(family_sample("exp", "unit"), 30, 8, "mp",
                                                              "sdqo:thm3.5/unit-not-needed/exp",
                                                              mp + "; a random standard dual quaternion polynomial per "
                                                              "instance, values not unit")))),
        Claim(id="sdqo:thm3.6", title="Theorem 3.6: composition of standard functions",
              statement=r"For standard $\hat f:\hat{\mathbb Q}\to\hat{\mathbb R}$ and $\hat g:\hat{\mathbb Q}^n\to\hat{\mathbb R}$, "
                        r"$\hat f\circ\hat g$ is standard.", expected=Verdict.CONFIRMED,
              reading="A random standard g^ on DQ^2 and a random standard f^ on DQ per instance (" + _FAMILY + "); a "
                      "dual number is a dual quaternion.",
              checks=(Check("composition", "mp", sampled_check(family_sample("composition"), 30, 8, "mp",
                                                              "sdqo:thm3.6", mp + "; random standard f^, g^ per "
                                                              "instance")),)),
    ]
