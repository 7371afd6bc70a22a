"""Paper sdqo: mutants of the statements (issue #13): each changes one thing (a hypothesis dropped,
a sign or conjugation flipped, a factor or an order changed) and ``dqverify check --mutants``
expects it REFUTED.  :func:`attach` adds them to the claims of :mod:`.algebra`, :mod:`.functions`,
:mod:`.optimization` and :mod:`.handeye`.

One mutant of Theorem 3.5, "the values need not be unit", is *not* declared: it survives, because
the unit hypothesis is redundant for the conclusion; that is the claim
``sdqo:thm3.5/unit-not-needed``.
"""
from __future__ import annotations

import dataclasses
from fractions import Fraction

import mpmath

from dqverify.numeric.dqfunctions import (
    DualQuaternion,
    dot,
    paper_log,
    qconj,
    qmul,
    quaternion_exp,
    quaternion_log,
    rotation_quaternion,
    two_norm,
)
from dqverify.proofs.authoring import Check, Claim, FiniteSDQO, Mutant, random_sdqo_model as random_model, sampled_check

from . import functions, handeye
from .functions import family_sample, thm22_search

__all__ = ["attach"]

DPS = 40


def _ctx():
    ctx = mpmath.MPContext()
    ctx.dps = DPS
    return ctx


def _mutant(claim_id: str, name: str, kind: str, description: str, sample, method: str = "mp", full: int = 12,
            quick: int = 6, describe: str = "") -> Mutant:
    describe = describe or ("mp tier, 40 digits" if method == "mp" else "exact instances")
    return Mutant(name, kind, description,
                  (Check("mutated statement", method,
                         sampled_check(sample, full, quick, method, f"{claim_id}~{name}", describe)),))


def _far(a, b, tol=1e-25) -> bool:
    return abs(float(a - b)) > tol * max(1.0, abs(float(a)), abs(float(b)))


def _quaternion(rng, scale=1, nonzero=True):
    while True:
        q = tuple(Fraction(int(v), scale) for v in rng.integers(-3, 4, size=4))
        if not nonzero or any(q):
            return q


def _unit_quaternion(rng):
    """A rational unit quaternion ((1 - |v|^2) + 2 v) / (1 + |v|^2)."""
    v = [Fraction(int(c), 2) for c in rng.integers(-3, 4, size=3)]
    n = 1 + sum(c * c for c in v)
    return ((1 - sum(c * c for c in v)) / n, *(2 * c / n for c in v))


# --- formulas (1), (4)-(11) ----------------------------------------------------------------------

def _eq1(which: str):
    def sample(rng, tally):
        ctx = _ctx()
        theta = ctx.mpf(int(rng.integers(1, 628))) / 100
        x = functions._unit_axis(rng, ctx)
        tally.add("theta in (0, 2 pi)")
        if which == "angle":          # q = cos(theta) + x sin(theta) (the half angle dropped) = e^(theta x / 2)
            q = (ctx.cos(theta), *(ctx.sin(theta) * c for c in x))
            other = quaternion_exp((0, *(theta / 2 * c for c in x)), ctx)
        else:                         # ln q = theta x (the half dropped)
            q = quaternion_log(rotation_quaternion(theta, x, ctx), ctx)
            other = (0, *(theta * c for c in x))
        if any(_far(a, b) for a, b in zip(q, other)):
            return {"part": "the mutated (1)" if which == "angle" else "the mutated (2)", "theta": str(theta),
                    "x": [str(c) for c in x]}
        return None
    return sample


def _eq4_dual_not_conjugated(rng, tally):
    """With q^* := q^* + q_d eps (dual part not conjugated), q^ = q^* need not force a dual number."""
    st = (Fraction(int(rng.integers(-3, 4))), 0, 0, 0)          # real standard part: q^* = q^ under the mutation
    du = _quaternion(rng)
    tally.add("real standard part")
    mutated_conjugate = (qconj(st), du)
    if (mutated_conjugate[0], mutated_conjugate[1]) == (st, du) and any(du[1:]):
        return {"part": "q^ = q^* (dual part unconjugated) forces a dual number", "q": [str(v) for v in st + du]}
    return None


def _eq5(change: str):
    def sample(rng, tally):
        ctx = _ctx()
        q = functions._random_dq(rng, ctx, True)
        tally.add("appreciable")
        norm = ctx.sqrt(sum(c * c for c in q.st))
        left, right = qmul(q.st, qconj(q.du)), qmul(q.du, qconj(q.st))
        if change == "sign":           # (q q_d^* - q_d q^*) / (2|q|): an imaginary quaternion
            mutated = [(a - b) / (2 * norm) for a, b in zip(left, right)]
        else:                          # (q q_d^* + q_d q^*) / |q|: the 2 dropped
            mutated = [(a + b) / norm for a, b in zip(left, right)]
        true = q.magnitude(ctx)
        if not any(_far(a, b) for a, b in zip(mutated, (true.dual, 0, 0, 0))):
            return None
        return {"part": "the mutated (5)", "q": [str(c) for c in q.to_vector8()], "dual part of |q^|": str(true.dual),
                "mutated dual part": [str(c) for c in mutated]}
    return sample


def _eq6_one_term(rng, tally):
    """'unit iff |q| = 1 and q q_d^* = 0': a unit q^ of (7) has q q_d^* = -q p q^* / 2 != 0."""
    q = _unit_quaternion(rng)
    p = (0, *_quaternion(rng)[1:])
    if not any(p):
        return None
    qd = tuple(c / 2 for c in qmul(q, p))
    tally.add("unit q^ from (7)")
    product = qmul(q, qconj(qd))
    if any(product):
        return {"part": "a unit dual quaternion has q q_d^* = 0", "q": [str(c) for c in q], "q_d": [str(c) for c in qd]}
    return None


def _eq7_p_not_imaginary(rng, tally):
    q = _unit_quaternion(rng)
    p = (Fraction(int(rng.integers(1, 4))), *_quaternion(rng)[1:])   # a nonzero real part
    qd = tuple(c / 2 for c in qmul(q, p))
    tally.add("p with a real part")
    condition = [a + b for a, b in zip(qmul(q, qconj(qd)), qmul(qd, qconj(q)))]
    if any(condition):
        return {"part": "q_d = q p / 2 satisfies (6) for every p", "q": [str(c) for c in q], "p": [str(c) for c in p]}
    return None


def _eq8(change: str):
    def sample(rng, tally):
        if change == "r":
            q, r = _unit_quaternion(rng), (Fraction(int(rng.integers(1, 4))), *_quaternion(rng)[1:])
        else:
            q, r = _quaternion(rng), (0, *_quaternion(rng)[1:])
            if sum(c * c for c in q) == 1:
                return None
        rn = qmul(qmul(qconj(q), r), q)
        tally.add(change)
        if change == "r":
            if rn[0] != 0:
                return {"part": "q^* r q is imaginary for every r", "q": [str(c) for c in q], "r": [str(c) for c in r]}
        elif sum(c * c for c in rn) != sum(c * c for c in r):
            return {"part": "|q^* r q| = |r| for every q", "q": [str(c) for c in q], "r": [str(c) for c in r]}
        return None
    return sample


def _eq9(claim: str):
    def sample(rng, tally):
        ctx = _ctx()
        theta = ctx.mpf(int(rng.integers(1, 300))) / 100
        x = functions._unit_axis(rng, ctx)
        kind = ("parallel", "perpendicular", "generic")[int(rng.integers(0, 3))]
        if kind == "parallel":
            p = tuple(ctx.mpf(int(rng.integers(1, 6))) / 3 * c for c in x)
        else:
            w = [ctx.mpf(int(c)) / 3 for c in rng.integers(-5, 6, size=3)]
            if kind == "perpendicular":       # x cross w, nonzero
                p = (x[1] * w[2] - x[2] * w[1], x[2] * w[0] - x[0] * w[2], x[0] * w[1] - x[1] * w[0])
                if all(abs(c) < 1e-20 for c in p):
                    p = (x[1] - x[2], x[2] - x[0], x[0] - x[1]) if any(abs(a - b) > 1e-20 for a, b in
                                                                      zip(x, x[1:] + x[:1])) else (x[1], -x[0], 0 * x[0])
            else:
                p = tuple(w)
        tally.add(f"p {kind}")
        q_hat = DualQuaternion.from_rotation_translation(theta, x, p, ctx)
        holds = paper_log(theta, x, p).exp(ctx).max_abs_difference(q_hat) < 1e-25
        perpendicular = abs(sum(a * b for a, b in zip(x, p))) < 1e-25 and any(abs(c) > 1e-20 for c in p)
        predicted = perpendicular if claim == "perpendicular" else True
        if holds != predicted:
            return {"part": "(9) holds iff p is perpendicular to x" if claim == "perpendicular" else "(9) always holds",
                    "theta": str(theta), "x": [str(c) for c in x], "p": [str(c) for c in p], "(9) holds": holds}
        return None
    return sample


def _eq10(change: str):
    def sample(rng, tally):
        ctx = _ctx()
        x = functions._vector(rng, ctx, 3)
        tally.add("appreciable")
        norm = two_norm(x, ctx)
        if change == "root":                         # ||x||_2 = sum |x_i|^2 (no square root)
            total = sum((v.magnitude_squared() for v in x[1:]), x[0].magnitude_squared())
            if not (_far(total.std, norm.std) or _far(total.dual, norm.dual)):
                return None
        else:                                        # ||x||_2^2 = x^T x (no conjugation)
            plain = x[0] * x[0]
            for v in x[1:]:
                plain = plain + v * v
            square = norm * norm
            if not (_far(plain.st[0], square.std) or _far(plain.du[0], square.dual) or any(_far(c, 0) for c in plain.st[1:])):
                return None
        gram = dot(x, x)
        return {"part": "the mutated (10)", "x": [[str(c) for c in v.to_vector8()] for v in x], "x^* x": str(gram.st[0])}
    return sample


# --- Theorems 2.1, 2.2 ----------------------------------------------------------------------------

def _thm21(change: str):
    def sample(rng, tally):
        from dqverify.numeric import mp_tier
        from dqverify.numeric.dqeig import exact_hermitian_instance, hermitian_eig

        multiplicities = ((1, 1), (2, 1), (1, 1, 1))[int(rng.integers(0, 3))]
        n = sum(multiplicities)
        A, expected = exact_hermitian_instance(rng, n, multiplicities)
        tier = mp_tier(DPS)
        eig = hermitian_eig(A.to_tier(tier), tier)
        tally.add(f"multiplicities {multiplicities}")
        values = list(eig.values)
        if change == "ascending":
            if all(values[i] <= values[i + 1] for i in range(n - 1)):
                return None
            return {"part": "(13) lists the eigenvalues in ascending order", "found": [str(v) for v in values]}
        if all(abs(float(v.dual)) < 1e-20 for v in values):
            return None
        return {"part": "Sigma^ is the diagonal of the standard eigenvalues (no dual parts)",
                "found": [str(v) for v in values], "constructed": [str(v) for v in expected]}
    return sample


def _thm22(change: str):
    def sample(rng, tally):
        label = "nonnegative, 0 + eps" if change == "appreciable" else "0 - eps: negative"
        found = thm22_search(rng, label)
        tally.add(label)
        values = found["eigenvalues"]
        if change == "appreciable":      # positive eigenvalues (total order) => positive definite
            if all(v > 0 for v in values) and found["worst_pd"] is not None:
                x, form = found["worst_pd"]
                return {"part": "positive eigenvalues => positive definite", "eigenvalues": [str(v) for v in values],
                        "x": x.to_rows(), "x^* A x": str(form)}
            return None
        if all(v.std >= 0 for v in values) and found["worst_psd"] is not None:   # the dual-part sign dropped
            x, form = found["worst_psd"]
            return {"part": "eigenvalues with nonnegative standard parts => positive semidefinite",
                    "eigenvalues": [str(v) for v in values], "x": x.to_rows(), "x^* A x": str(form)}
        return None
    return sample


# --- Section 3: standardness ----------------------------------------------------------------------

def _power_dual_standard(rng, tally):
    """The dual part of x^^m depends only on x (m >= 1)."""
    m = int(rng.integers(1, 5))
    x, d1, d2 = _quaternion(rng), _quaternion(rng), _quaternion(rng)
    tally.add(f"m = {m}")

    def dual_part(d):
        st, du = x, d
        for _ in range(m - 1):
            st, du = qmul(st, x), tuple(a + b for a, b in zip(qmul(st, d), qmul(du, x)))
        return du
    if dual_part(d1) == dual_part(d2):
        return None
    return {"part": f"the dual part of (x + eps x_d)^{m} depends on x only", "x": [str(c) for c in x],
            "x_d": [[str(c) for c in d1], [str(c) for c in d2]]}


def _power_xd_left(rng, tally):
    """The dual part of (x + eps x_d)^m is m x_d x^(m-1)."""
    m = int(rng.integers(2, 5))
    x, d = _quaternion(rng), _quaternion(rng)
    tally.add(f"m = {m}")
    st, du = x, d
    power = (1, 0, 0, 0)
    for _ in range(m - 1):
        st, du = qmul(st, x), tuple(a + b for a, b in zip(qmul(st, d), qmul(du, x)))
        power = qmul(power, x)
    mutated = tuple(m * c for c in qmul(d, power))
    if mutated == du:
        return None
    return {"part": f"dual part of (x + eps x_d)^{m} = {m} x_d x^{m - 1}", "x": [str(c) for c in x],
            "x_d": [str(c) for c in d]}


# --- Sections 3-4: finite models --------------------------------------------------------------------

#: One standard part, active inequality: the dual part with the least f_d violates (g)_d <= 0.
_ACTIVE_MODEL = FiniteSDQO(xs=(0,), xds=(0, 1), f={0: 0}, f_d={(0, 0): 0, (0, 1): 1}, g={0: 0},
                           g_d={(0, 0): 1, (0, 1): 0}, h={0: 0}, h_d={(0, 0): 0, (0, 1): 0})


def _qopii_active_dropped(rng, tally):
    """QOPII without the active-constraint condition (g_i)_d <= 0: x_d^opt need not solve it.  Every
    other instance is the constructed model :data:`_ACTIVE_MODEL` (so no lucky draw is needed)."""
    model = _ACTIVE_MODEL if tally.cycle(("constructed", "random")) == "constructed" else random_model(rng)
    optima = model.sdqo_optima()
    if not optima:
        tally.add("SDQO infeasible")
        return None
    tally.add("SDQO solvable")
    x_opt, xd_opt = optima[0]
    candidates = [xd for xd in model.xds if model.h_d[(x_opt, xd)] == 0]
    best = min(model.f_d[(x_opt, xd)] for xd in candidates)
    if model.f_d[(x_opt, xd_opt)] == best:
        return None
    return {"part": "x_d^opt minimizes f_d over h_d = 0 alone", "model": model.as_record(),
            "SDQO optimum": [x_opt, xd_opt]}


def _converse_holds(rng, tally):
    """The converse of Proposition 3.1: x^I + eps x_d^I (QOPI, then QOPIII) is always an SDQO optimum."""
    model = random_model(rng)
    sdqo = model.sdqo_optima()
    tally.add("model")
    for x in model.qopi_optima():
        for xd in model.dual_problem_optima(x, dual_equality=False):
            if (x, xd) not in sdqo:
                return {"part": "x^I + eps x_d^I is a global optimum of SDQO", "model": model.as_record(),
                        "x^I": x, "x_d^I": xd, "SDQO optima": sdqo}
    return None


def _two_stage(change: str):
    def sample(rng, tally):
        model = random_model(rng, equality_only=True)
        sdqo = model.sdqo_optima()
        points = [x for x in model.xs if model.h[x] == 0]
        if not points:
            tally.add("(20) infeasible")
            return None
        level = min(model.f[x] for x in points)
        if change == "level":            # (21) over every x with h(x) = 0, not only those at level L^I
            candidates = [(x, xd) for x in points for xd in model.xds if model.h_d[(x, xd)] == 0]
        else:                            # (21) without h_d = 0
            candidates = [(x, xd) for x in points if model.f[x] == level for xd in model.xds]
        if not candidates:
            tally.add("(21) infeasible")
            return None
        tally.add("(21) solvable")
        best = min(model.f_d[c] for c in candidates)
        for point in (c for c in candidates if model.f_d[c] == best):
            if point not in sdqo:
                return {"part": "a global optimum of the mutated (21) is a global optimum of (19)",
                        "model": model.as_record(), "(21) optimum": list(point), "(19) optima": sdqo}
        return None
    return sample


# --- Section 5 --------------------------------------------------------------------------------------

def _eq26_body_frame(rng, tally):
    """T -> q + (eps/2) q t (translation on the right) is a homomorphism."""
    ctx = _ctx()
    tally.add("two rigid motions")

    def motion():
        v = [ctx.mpf(int(c)) / 4 for c in rng.integers(-6, 7, size=3)]
        n = 1 + sum(c * c for c in v)
        q = ((1 - sum(c * c for c in v)) / n, *(2 * c / n for c in v))
        t = (ctx.mpf(0), *(ctx.mpf(int(c)) / 3 for c in rng.integers(-6, 7, size=3)))
        return q, t

    (q1, t1), (q2, t2) = motion(), motion()

    def dq(q, t):
        return DualQuaternion(q, tuple(c / 2 for c in qmul(q, t)))
    composite = dq(qmul(q1, q2), tuple(a + b for a, b in zip(qmul(qmul(q1, t2), qconj(q1)), t1)))
    product = dq(q1, t1) * dq(q2, t2)
    if composite.max_abs_difference(product) < 1e-25:
        return None
    return {"part": "q + (eps/2) q t is a homomorphism of rigid motions", "q1": [str(c) for c in q1],
            "t1": [str(c) for c in t1], "q2": [str(c) for c in q2], "t2": [str(c) for c in t2]}


def _eq28_dual_part(rng, tally):
    """The dual part of the objective of (28) depends only on x (not on x_d)."""
    ctx = _ctx()
    a_list = [handeye._unit_dq(rng, ctx) for _ in range(3)]
    b_list = [handeye._unit_dq(rng, ctx) for _ in range(3)]
    x = handeye._unit_dq(rng, ctx)
    x2 = DualQuaternion(x.st, tuple(ctx.mpf(int(c)) / 5 for c in rng.integers(-6, 7, size=4)))
    tally.add("(28)")
    f1, f2 = handeye._objective(a_list, b_list, x), handeye._objective(a_list, b_list, x2)
    if abs(f1.dual - f2.dual) < 1e-25:
        return None
    return {"part": "the dual part of (28)'s objective is standard", "x": [str(c) for c in x.to_vector8()],
            "dual parts": [str(f1.dual), str(f2.dual)]}


def _parallel_axes_determined(rng, tally):
    """The corrected stage 2 determines the translation for every data set (even parallel axes)."""
    ctx = _ctx()
    a_list, b_list, _ = handeye._handeye_data(rng, ctx, parallel=True, noisy=False)
    q, _ = handeye._stage1(ctx, a_list, b_list)
    tally.add("parallel axes")
    zero = (ctx.mpf(0),) * 4
    rows = []
    for a, b in zip(a_list, b_list):
        base = handeye._dual_residual(a, b, q, zero).du
        for comp in range(4):
            row = []
            for axis in range(3):
                unit = [ctx.mpf(0)] * 4
                unit[axis + 1] = ctx.mpf(1)
                row.append(handeye._dual_residual(a, b, q, tuple(unit)).du[comp] - base[comp])
            rows.append(row)
    sigma = ctx.svd_r(ctx.matrix(rows), compute_uv=False)
    rank = sum(1 for k in range(sigma.rows) if sigma[k] > ctx.mpf(10) ** -20 * sigma[0])
    if rank == 3:
        return None
    return {"part": "stage 2 (least squares) determines the translation", "rank": rank,
            "singular values": [str(sigma[k]) for k in range(sigma.rows)]}


# --- the table ----------------------------------------------------------------------------------------

def _table() -> dict[str, tuple[Mutant, ...]]:
    t: dict[str, tuple[Mutant, ...]] = {}
    c = "sdqo:eq1"
    t[c] = (_mutant(c, "half-angle-dropped", "other", "q = cos(theta) + x sin(theta) = e^(theta x / 2)", _eq1("angle")),
            _mutant(c, "log-half-dropped", "other", "ln q = theta x", _eq1("log")))
    c = "sdqo:eq4"
    t[c] = (_mutant(c, "dual-part-not-conjugated", "conjugation", "q^* = q^* + q_d eps (the dual part not "
                    "conjugated): q^ = q^* forces a dual number", _eq4_dual_not_conjugated, "exact"),)
    c = "sdqo:eq5"
    t[c] = (_mutant(c, "minus-for-plus", "flip-sign", "|q^| = |q| + (q q_d^* - q_d q^*)/(2|q|) eps", _eq5("sign")),
            _mutant(c, "half-dropped", "other", "|q^| = |q| + (q q_d^* + q_d q^*)/|q| eps", _eq5("half")))
    c = "sdqo:eq6"
    t[c] = (_mutant(c, "one-term", "drop-condition", "unit iff |q| = 1 and q q_d^* = 0 (one term of (6) kept)",
                    _eq6_one_term, "exact"),)
    c = "sdqo:eq7"
    t[c] = (_mutant(c, "p-not-imaginary", "drop-condition", "q + (eps/2) q p satisfies (6) for p with a real part",
                    _eq7_p_not_imaginary, "exact"),)
    c = "sdqo:eq8"
    t[c] = (_mutant(c, "r-not-imaginary", "drop-condition", "q^* r q is imaginary for every r", _eq8("r"), "exact"),
            _mutant(c, "q-not-unit", "drop-condition", "|q^* r q| = |r| for every q (not only unit q)", _eq8("q"),
                    "exact"))
    c = "sdqo:eq9/corrected"
    t[c] = (_mutant(c, "perpendicular-for-parallel", "other", "(9) holds iff p^b is perpendicular to x",
                    _eq9("perpendicular"), full=20, quick=10),
            _mutant(c, "always", "drop-condition", "(9) holds for every p^b (the parallel condition dropped)",
                    _eq9("always"), full=20, quick=10))
    c = "sdqo:eq10"
    t[c] = (_mutant(c, "square-root-dropped", "other", "||x^||_2 = sum |x^_i|^2", _eq10("root")),
            _mutant(c, "conjugation-dropped", "conjugation", "||x^||_2^2 = x^T x (no conjugate)", _eq10("conjugate")))
    c = "sdqo:thm2.1"
    t[c] = (_mutant(c, "ascending-order", "other", "(13) orders the eigenvalues ascending", _thm21("ascending"),
                    full=6, quick=3),
            _mutant(c, "dual-parts-dropped", "drop-condition", "Sigma^ holds the standard eigenvalues only (no dual "
                    "parts)", _thm21("dual"), full=6, quick=3))
    c = "sdqo:thm2.2"
    t[c] = (_mutant(c, "appreciable-dropped", "drop-condition", "positive eigenvalues (total order, not appreciable) "
                    "=> positive definite", _thm22("appreciable"), "exact", full=6, quick=3),
            _mutant(c, "dual-sign-dropped", "drop-condition", "eigenvalues with nonnegative standard parts => "
                    "positive semidefinite", _thm22("dual"), "exact", full=6, quick=3))
    c = "sdqo:sec3/magnitude"
    t[c] = (_mutant(c, "dual-part-standard", "other", "the dual part of |x^| depends on x only",
                    functions._standard_sample("magnitude |x_1|", "dual")),)
    c = "sdqo:sec3/2-norm"
    t[c] = (_mutant(c, "dual-part-standard", "other", "the dual part of ||x^||_2 depends on x only",
                    functions._standard_sample("2-norm ||x||_2", "dual")),)
    c = "sdqo:sec3/eigenvalue"
    t[c] = (_mutant(c, "dual-part-standard", "other", "the dual part of lambda_k(A^) depends on A only",
                    lambda rng, tally: functions._eigenvalue_standard_sample(rng, tally, "dual"), full=6, quick=3),)
    c = "sdqo:thm3.2"
    t[c] = tuple(_mutant(c, f"{kind}-of-a-non-standard-f", "drop-condition",
                         f"the {kind} of a non-standard f^ and a standard g^ is standard", family_sample(kind, "f"))
                 for kind in ("sum", "product", "minimum", "maximum"))
    c = "sdqo:cor3.3"
    t[c] = (_mutant(c, "one-non-standard", "drop-condition", "m functions, one of them not standard",
                    family_sample("m functions", "f")),)
    c = "sdqo:cor3.4"
    t[c] = (_mutant(c, "power-of-a-non-standard-f", "drop-condition", "(f^)^m for a non-standard f^",
                    family_sample("power", "f")),)
    c = "sdqo:thm3.5"
    t[c] = (_mutant(c, "log-of-a-non-standard-f", "drop-condition", "ln f^ for a unit-valued f^ that is not standard",
                    family_sample("log", "f")),
            _mutant(c, "exp-of-a-non-standard-f", "drop-condition", "e^f^ for a unit-valued f^ that is not standard",
                    family_sample("exp", "f")))
    c = "sdqo:thm3.5/unit-not-needed"
    t[c] = (_mutant(c, "exp-of-a-non-standard-f", "drop-condition", "e^f^ for an f^ that is not standard",
                    family_sample("exp", "unit-f")),)
    c = "sdqo:thm3.6"
    t[c] = (_mutant(c, "inner-not-standard", "drop-condition", "f^ o g^ with g^ not standard",
                    family_sample("composition", "inner")),
            _mutant(c, "outer-not-standard", "drop-condition", "f^ o g^ with f^ not standard",
                    family_sample("composition", "outer")))
    c = "sdqo:sec3/power"
    t[c] = (_mutant(c, "dual-part-standard", "other", "the dual part of x^^m depends on x only", _power_dual_standard,
                    "exact"),)
    c = "sdqo:sec3/power-formula/corrected"
    t[c] = (_mutant(c, "x_d-on-the-left", "other", "the dual part of (x^)^m is m x_d x^(m-1)", _power_xd_left,
                    "exact"),)
    c = "sdqo:prop3.1/corrected"
    t[c] = (_mutant(c, "qopi-unrestricted", "drop-condition", "QOPI over every standard part (as printed)",
                    _prop31_printed, "exact", full=300, quick=100),
            _mutant(c, "qopii-active-set-dropped", "drop-condition", "QOPII (17) without (g_i)_d <= 0 on the active "
                    "set", _qopii_active_dropped, "exact", full=300, quick=100))
    c = "sdqo:prop3.1/converse"
    t[c] = (_mutant(c, "converse-holds", "other", "x^I + eps x_d^I is always a global optimum of SDQO",
                    _converse_holds, "exact", full=300, quick=100),)
    c = "sdqo:thm4.1"
    t[c] = (_mutant(c, "level-dropped", "drop-condition", "(21) over every x with h(x) = 0, not only f(x) = L^I",
                    _two_stage("level"), "exact", full=300, quick=100),
            _mutant(c, "dual-feasibility-dropped", "drop-condition", "(21) without h_d(x + eps x_d) = 0",
                    _two_stage("dual"), "exact", full=300, quick=100))
    c = "sdqo:eq26"
    t[c] = (_mutant(c, "translation-on-the-right", "other", "T -> q + (eps/2) q t (body frame) is a homomorphism",
                    _eq26_body_frame),)
    c = "sdqo:eq28"
    t[c] = (_mutant(c, "dual-part-standard", "other", "the dual part of (28)'s objective depends on x only",
                    _eq28_dual_part),)
    c = "sdqo:sec5/two-stage/corrected"
    t[c] = (_mutant(c, "parallel-axes-allowed", "drop-condition", "the translation is determined even when every "
                    "rotation axis is parallel", _parallel_axes_determined, full=4, quick=2),)
    return t


def _prop31_printed(rng, tally):
    from .optimization import _prop31_sample

    return _prop31_sample(False)(rng, tally)


def attach(claims: list[Claim]) -> list[Claim]:
    """The claims with their mutants (every claim named in the table must exist)."""
    table = _table()
    ids = {claim.id for claim in claims}
    missing = sorted(set(table) - ids)
    if missing:
        raise ValueError(f"mutants for unknown claims: {missing}")
    return [dataclasses.replace(claim, mutants=claim.mutants + table[claim.id]) if claim.id in table else claim
            for claim in claims]
