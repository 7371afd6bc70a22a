"""Paper sdqo, Section 5: hand-eye calibration as standard dual quaternion optimization.

Findings:

* (28) and (29) are equality constrained standard dual quaternion optimization problems, as
  stated (CONFIRMED).
* "Hence, they can be solved by the method proposed in the last section" fails: in stage 2
  (EQQOPII (21)) the objective is the *dual part* of sum 1/2 ||a^ x^ - x^ b^||^2, which is
  sum Re(r_i r_id^*) and is constant over every dual part allowed by the unit condition (6)
  (its gradient M x = lambda_min x is orthogonal to them).  Every feasible translation is
  optimal: the two-stage method leaves the translation undetermined (a 3-dimensional set for
  (28)).  ``sec5/two-stage/corrected`` replaces stage 2 by least squares of the dual residual,
  sum |r_id|^2 subject to (6), which determines the translation unless the rotation axes are
  all parallel; numeric/handeye.py implements that formulation.
"""
from __future__ import annotations

import mpmath
import sympy

from dqverify.numeric.dqfunctions import DualQuaternion, qconj, qmul
from dqverify.numeric.dual import DualNumber
from dqverify.proofs.authoring import Check, Claim, SymbolicCase, Tally, Verdict, sampled_check, symbolic_identity_check

__all__ = ["claims"]

DPS = 40


# --- (26), (27): the homogeneous equations are the unit dual quaternion equations ------------------

def _unit_quaternion(prefix):
    """All unit quaternions except -1, rationally: ((1 - |v|^2) + 2 v) / (1 + |v|^2)."""
    v = sympy.symbols(f"{prefix}1:4", real=True)
    n = 1 + sum(c * c for c in v)
    return tuple(sympy.Rational(1) * c for c in ((1 - sum(c * c for c in v)) / n, *(2 * c / n for c in v)))


def _sym_mul(a, b):
    from dqverify.symbolic import hamilton_product

    return hamilton_product(a, b)


def _build_composition(_):
    q1, q2 = _unit_quaternion("u"), _unit_quaternion("w")
    t1 = (0, *sympy.symbols("s1:4", real=True))
    t2 = (0, *sympy.symbols("t1:4", real=True))
    half = sympy.Rational(1, 2)

    def dq(q, t):                                   # T = (R(q), t)  ->  q + (eps/2) t q
        return q, tuple(half * c for c in _sym_mul(t, q))

    conj = lambda q: (q[0], -q[1], -q[2], -q[3])    # noqa: E731
    rotated = _sym_mul(_sym_mul(q1, t2), conj(q1))  # R1 t2 as the rotation q t q^*
    composite = dq(_sym_mul(q1, q2), tuple(a + b for a, b in zip(rotated, t1)))
    a, b = dq(q1, t1), dq(q2, t2)
    product = (_sym_mul(a[0], b[0]), tuple(x + y for x, y in zip(_sym_mul(a[0], b[1]), _sym_mul(a[1], b[0]))))
    simplify = lambda seq: sympy.Matrix([sympy.cancel(sympy.together(c)) for c in seq])   # noqa: E731
    return SymbolicCase({}, [
        ("dq(T1 T2) = dq(T1) dq(T2), standard part", simplify(composite[0]), simplify(product[0])),
        ("dq(T1 T2) = dq(T1) dq(T2), dual part", simplify(composite[1]), simplify(product[1])),
    ])


# --- (28), (29) are EQSDQO --------------------------------------------------------------------------

def _ctx():
    ctx = mpmath.MPContext()
    ctx.dps = DPS
    return ctx


def _unit_dq(rng, ctx):
    v = [ctx.mpf(int(c)) / 4 for c in rng.integers(-6, 7, size=3)]
    n = 1 + sum(c * c for c in v)
    q = ((1 - sum(c * c for c in v)) / n, *(2 * c / n for c in v))
    t = (ctx.mpf(0), *(ctx.mpf(int(c)) / 3 for c in rng.integers(-6, 7, size=3)))
    return DualQuaternion(q, tuple(c / 2 for c in qmul(t, q)))


def _objective(a_list, b_list, x, y=None):
    y = x if y is None else y
    total = DualNumber(0 * x.st[0], 0 * x.st[0])
    for a, b in zip(a_list, b_list):
        total = total + (a * x - y * b).magnitude_squared()
    return DualNumber(total.std / 2, total.dual / 2)


def _eqsdqo_sample(model: str):
    def sample(rng, tally: Tally):
        ctx = _ctx()
        a_list = [_unit_dq(rng, ctx) for _ in range(3)]
        b_list = [_unit_dq(rng, ctx) for _ in range(3)]
        x = _unit_dq(rng, ctx)
        x2 = DualQuaternion(x.st, tuple(ctx.mpf(int(c)) / 5 for c in rng.integers(-6, 7, size=4)))
        y = _unit_dq(rng, ctx) if model == "(29)" else None
        y2 = DualQuaternion(y.st, tuple(ctx.mpf(int(c)) / 7 for c in rng.integers(-6, 7, size=4))) if y else None
        tally.add(model)
        f1, f2 = _objective(a_list, b_list, x, y), _objective(a_list, b_list, x2, y2)
        h1, h2 = x.magnitude_squared(), x2.magnitude_squared()
        if abs(f1.std - f2.std) > 1e-30 or abs(h1.std - h2.std) > 1e-30:
            return {"part": f"{model}: objective and constraint are standard", "x": [str(c) for c in x.to_vector8()]}
        return None
    return sample


# --- the two-stage method on hand-eye data ----------------------------------------------------------

def _left(q):
    return [[q[0], -q[1], -q[2], -q[3]], [q[1], q[0], -q[3], q[2]], [q[2], q[3], q[0], -q[1]], [q[3], -q[2], q[1], q[0]]]


def _right(q):
    return [[q[0], -q[1], -q[2], -q[3]], [q[1], q[0], q[3], -q[2]], [q[2], -q[3], q[0], q[1]], [q[3], q[2], -q[1], q[0]]]


def _handeye_data(rng, ctx, parallel: bool, noisy: bool):
    """AX = XB data: b_i = x^* a_i x (ground truth x), optionally a small perturbation of b_i."""
    x = _unit_dq(rng, ctx)
    a_list = []
    for i in range(4):
        a = _unit_dq(rng, ctx)
        if parallel:                                   # every rotation about one axis (the first one's)
            axis = a_list[0].st[1:] if a_list else a.st[1:]
            angle = ctx.mpf(int(rng.integers(1, 9))) / 5
            norm = ctx.sqrt(sum(c * c for c in axis))
            q = (ctx.cos(angle), *(ctx.sin(angle) * c / norm for c in axis))
            a = DualQuaternion(q, tuple(c / 2 for c in qmul((0, *(ctx.mpf(int(c)) / 3 for c in rng.integers(-5, 6, 3))), q)))
        a_list.append(a)
    b_list = [x.conj() * a * x for a in a_list]
    if noisy:
        b_list = [b * _small_motion(rng, ctx) for b in b_list]
    return a_list, b_list, x


def _small_motion(rng, ctx):
    v = [ctx.mpf(int(c)) / 400 for c in rng.integers(-3, 4, size=3)]
    n = 1 + sum(c * c for c in v)
    q = ((1 - sum(c * c for c in v)) / n, *(2 * c / n for c in v))
    t = (ctx.mpf(0), *(ctx.mpf(int(c)) / 300 for c in rng.integers(-3, 4, size=3)))
    return DualQuaternion(q, tuple(c / 2 for c in qmul(t, q)))


def _stage1(ctx, a_list, b_list):
    M = ctx.zeros(4, 4)
    for a, b in zip(a_list, b_list):
        D = ctx.matrix(_left(a.st)) - ctx.matrix(_right(b.st))
        M += D.T * D
    values, vectors = ctx.eigsy(M)
    order = sorted(range(4), key=lambda k: values[k])
    q = tuple(vectors[r, order[0]] for r in range(4))
    return q, [values[k] for k in order]


def _dual_residual(a, b, q, t):
    xd = tuple(c / 2 for c in qmul(t, q))
    x = DualQuaternion(q, xd)
    r = a * x - x * b
    return r


def _two_stage_sample(corrected: bool):
    def sample(rng, tally: Tally):
        ctx = _ctx()
        # the printed check starts with noisy data: on noise-free data r_i = 0 makes it trivially flat
        kinds = ("generic, noise-free", "generic, noisy", "parallel axes") if corrected else \
            ("generic, noisy", "parallel axes", "generic, noise-free")
        kind = tally.cycle(kinds)
        tally.add(kind)
        a_list, b_list, truth = _handeye_data(rng, ctx, parallel=(kind == "parallel axes"), noisy=(kind == "generic, noisy"))
        q, eigenvalues = _stage1(ctx, a_list, b_list)
        ts = [(ctx.mpf(0), *(ctx.mpf(int(c)) / 2 for c in rng.integers(-5, 6, size=3))) for _ in range(4)]
        if not corrected:
            # the paper's stage 2: minimize the dual part of sum 1/2 ||r_i||^2 over x_d allowed by (6)
            values = []
            for t in ts:
                total = 0
                for a, b in zip(a_list, b_list):
                    r = _dual_residual(a, b, q, t)
                    total += qmul(r.st, qconj(r.du))[0]
                values.append(total)
            if max(values) - min(values) < ctx.mpf(10) ** -25:
                return {"part": "stage 2 of Theorem 4.1 determines the translation",
                        "case": kind, "stage-2 objective at four different translations": [str(v) for v in values],
                        "translations": [[str(c) for c in t[1:]] for t in ts],
                        "note": "the objective is constant on the whole feasible set of (6): every translation is optimal"}
            return None
        # corrected stage 2: least squares of the dual residual, subject to (6) via x_d = t q / 2
        rows, rhs = [], []
        zero = (ctx.mpf(0),) * 4
        for a, b in zip(a_list, b_list):
            base = _dual_residual(a, b, q, zero).du
            for comp in range(4):
                row = []
                for axis in range(3):
                    unit = [ctx.mpf(0)] * 4
                    unit[axis + 1] = ctx.mpf(1)
                    row.append(_dual_residual(a, b, q, tuple(unit)).du[comp] - base[comp])
                rows.append(row)
                rhs.append(-base[comp])
        J = ctx.matrix(rows)
        sigma = ctx.svd_r(J, compute_uv=False)
        rank = sum(1 for k in range(sigma.rows) if sigma[k] > ctx.mpf(10) ** -20 * sigma[0])
        determined = rank == 3
        if determined != (kind != "parallel axes"):
            return {"part": "least-squares stage 2 is determined exactly when the axes are not all parallel",
                    "case": kind, "rank": rank, "singular values": [str(sigma[k]) for k in range(sigma.rows)]}
        if kind == "generic, noise-free":
            t = ctx.lu_solve(J.T * J, J.T * ctx.matrix(rhs))
            truth_t = qmul(tuple(2 * c for c in truth.du), qconj(truth.st))
            sign = 1 if sum(a * b for a, b in zip(q, truth.st)) > 0 else -1
            if max(abs(t[k] - truth_t[k + 1]) for k in range(3)) > 1e-25 or \
                    max(abs(sign * a - b) for a, b in zip(q, truth.st)) > 1e-25:
                return {"part": "noise-free data recover the true hand-eye transform", "case": kind}
        return None
    return sample


def claims() -> list[Claim]:
    mp = f"mp tier, {DPS} digits"
    return [
        Claim(id="sdqo:eq26", title="Formulas (26), (27): the hand-eye equations as unit dual quaternion equations",
              statement=r"$A_iX=XB_i$ (23) and $A_iX=YB_i$ (25) may be rewritten as $\hat a_i\hat x=\hat x\hat b_i$ (26) and "
                        r"$\hat a_i\hat x=\hat y\hat b_i$ (27).", expected=Verdict.PROVED,
              reading="Holds because T -> q + (eps/2) t q is a homomorphism from rigid motions to unit dual quaternions "
                      "with kernel {1, -1} (so the equations agree up to the sign of each unit dual quaternion). The "
                      "homomorphism is proved symbolically with all unit quaternions but -1 parametrized rationally.",
              checks=(Check("composition law", "symbolic",
                            symbolic_identity_check(_build_composition, [()], [()], "none", "sdqo:eq26")),)),
        Claim(id="sdqo:eq28", title="Section 5: (28) and (29) are equality constrained standard DQ optimization problems",
              statement=r"(28) and (29) are EQSDQO problems (19).", expected=Verdict.CONFIRMED, uses=("sdqo:sec3/2-norm",),
              reading="The squared norm of a dual quaternion residual is the dual number |r^|^2; its standard part is "
                      "|r|^2. Decided by redrawing the dual parts of x^ (and y^) and comparing standard parts.",
              checks=(Check("(28)", "mp", sampled_check(_eqsdqo_sample("(28)"), 20, 6, "mp", "sdqo:eq28", mp)),
                      Check("(29)", "mp", sampled_check(_eqsdqo_sample("(29)"), 20, 6, "mp", "sdqo:eq29", mp)))),
        Claim(id="sdqo:sec5/two-stage", title="Section 5: the method of Section 4 solves (28) and (29)",
              statement=r"(28) and (29) ``can be solved by the method proposed in the last section'' (Theorem 4.1).",
              expected=Verdict.REFUTED, uses=("sdqo:thm4.1", "sdqo:eq28"),
              reading="Decided for (28): stage 1 is the smallest eigenvector of sum (L(a_i) - R(b_i))^T (L(a_i) - R(b_i)); "
                      "stage 2 minimizes the dual part of the objective over dual parts satisfying (6).",
              checks=(Check("stage 2 determines the translation", "mp",
                            sampled_check(_two_stage_sample(False), 12, 3, "mp", "sdqo:sec5/two-stage",
                                          "4 motions, noise-free, noisy and parallel-axis data; " + mp)),)),
        Claim(id="sdqo:sec5/two-stage/corrected",
              title="Section 5, corrected: stage 2 as least squares of the dual residual determines the translation",
              statement=r"With stage 2 $\min\sum_i|(r_i)_d|^2$ subject to (6), the translation is unique unless all rotation "
                        r"axes are parallel, and noise-free data give the true $\hat x$.", form="corrected",
              expected=Verdict.CONFIRMED, uses=("sdqo:eq28",),
              checks=(Check("rank of the stage-2 system, recovery", "mp",
                            sampled_check(_two_stage_sample(True), 12, 6, "mp", "sdqo:sec5/two-stage/corrected",
                                          "4 motions, noise-free, noisy and parallel-axis data; " + mp,
                                          required_kinds=("generic, noise-free", "generic, noisy", "parallel axes"))),)),
    ]
