"""Paper sdqo, Section 2: the identities among formulas (4), (6), (7), (8), decided with SymPy.

Each holds for generic real symbols (single quaternions and dual quaternions), so the verdict
is PROVED with no size parameter: the generic symbols already cover every value, and there is
no size left to reduce.  The power claims of Section 3 range over the exponent m; no finite
reduction covers every m (that needs an induction), so they keep their grid and say so.
"""
from __future__ import annotations

import sympy

from dqverify.proofs.authoring import Check, Claim, SymbolicCase, Verdict, grid_only, symbolic_identity_check
from dqverify.symbolic import hamilton_product

__all__ = ["claims"]


def _q(name):
    return tuple(sympy.Symbol(f"{name}{c}", real=True) for c in range(4))


def _conj(q):
    return (q[0], -q[1], -q[2], -q[3])


def _vec(q):
    return sympy.Matrix([list(q)]).T


def _sym(name, build, description=""):
    return Check(name, "symbolic", symbolic_identity_check(build, [()], [()], "none", name), description)


def _build_eq4(_):
    q, qd = _q("q"), _q("d")
    conj_minus = [a - b for a, b in zip(_conj(q) + _conj(qd), q + qd)]
    imaginary_part = [0, -2 * q[1], -2 * q[2], -2 * q[3], 0, -2 * qd[1], -2 * qd[2], -2 * qd[3]]
    p, pd = (0, *q[1:]), (0, *qd[1:])                         # an imaginary dual quaternion
    return SymbolicCase({}, [
        ("q^* - q^ = -2 Im(q^), so q^* = q^ forces a dual number", sympy.Matrix(conj_minus), sympy.Matrix(imaginary_part)),
        ("imaginary q^: q^* = -q^", sympy.Matrix(list(_conj(p) + _conj(pd))), -sympy.Matrix(list(p + pd))),
    ])


def _build_eq6(_):
    q, qd = _q("q"), _q("d")
    left = [a + b for a, b in zip(hamilton_product(q, _conj(qd)), hamilton_product(qd, _conj(q)))]
    right = [a + b for a, b in zip(hamilton_product(_conj(q), qd), hamilton_product(_conj(qd), q))]
    standard = hamilton_product(q, _conj(q))
    return SymbolicCase({}, [
        ("q q_d^* + q_d q^* = q^* q_d + q_d^* q", sympy.Matrix(left), sympy.Matrix(right)),
        ("q q_d^* + q_d q^* is real", sympy.Matrix(left[1:]), sympy.zeros(3, 1)),
        ("q^ q^^* = |q|^2 + (q q_d^* + q_d q^*) eps", sympy.Matrix([standard[0]]),
         sympy.Matrix([sum(c * c for c in q)])),
    ])


def _build_eq7(_):
    q = _q("q")
    p = (0, *_q("p")[1:])
    qd = tuple(sympy.Rational(1, 2) * c for c in hamilton_product(q, p))
    unit_condition = [a + b for a, b in zip(hamilton_product(q, _conj(qd)), hamilton_product(qd, _conj(q)))]
    return SymbolicCase({}, [("q_d = q p / 2 with p imaginary satisfies (6)", sympy.Matrix(unit_condition),
                              sympy.zeros(4, 1))])


def _build_eq8(_):
    q = _q("q")
    r = (0, *_q("r")[1:])
    rn = hamilton_product(hamilton_product(_conj(q), r), q)
    norm_q = sum(c * c for c in q)
    return SymbolicCase({}, [
        ("q^* r q is imaginary", sympy.Matrix([rn[0]]), sympy.zeros(1, 1)),
        ("|q^* r q|^2 = |q|^4 |r|^2 (a rotation for unit q)", sympy.Matrix([sum(c * c for c in rn)]),
         sympy.Matrix([norm_q**2 * sum(c * c for c in r)])),
    ])


def claims() -> list[Claim]:
    return [
        Claim(id="sdqo:eq4", title="Formula (4): the conjugate, and what it says about self-conjugate and imaginary q^",
              statement=r"$\hat q^*=q^*+q_d^*\epsilon$; if $\hat q=\hat q^*$ then $\hat q$ is a dual number; if $\hat q$ is "
                        r"imaginary then $\hat q^*=-\hat q$.", expected=Verdict.PROVED,
              checks=(_sym("both consequences", _build_eq4),)),
        Claim(id="sdqo:eq6", title="Formula (6): the unit condition",
              statement=r"$\hat q$ is a unit dual quaternion iff $q$ is a unit quaternion and "
                        r"$qq_d^*+q_dq^*=q^*q_d+q_d^*q=0$.", expected=Verdict.PROVED,
              reading="The two printed expressions are shown equal (and real) for all q, q_d, and q^ q^^* is "
                      "|q|^2 + (q q_d^* + q_d q^*) eps, so |q^| = 1 by (5) iff |q| = 1 and (6).",
              checks=(_sym("identities behind (6)", _build_eq6),)),
        Claim(id="sdqo:eq7", title="Formula (7): rotation followed by translation is a unit dual quaternion",
              statement=r"For a unit quaternion $q$ and imaginary $p^b$, $\hat q=q+\frac{\epsilon}{2}qp^b$ satisfies (6).",
              expected=Verdict.PROVED, checks=(_sym("(6) holds for q_d = q p / 2", _build_eq7),)),
        Claim(id="sdqo:eq8", title="Formula (8): r^n = q^* r^o q is a rotation of imaginary quaternions",
              statement=r"For a unit quaternion $q$ and imaginary $r^o$, $r^n=q^*r^oq$ is imaginary with $|r^n|=|r^o|$.",
              expected=Verdict.PROVED, checks=(_sym("imaginary and norm-preserving", _build_eq8),)),
    ]


def _dq_power(x, xd, m):
    """(x + eps x_d)^m by repeated dual quaternion products (Hamilton products written out)."""
    st, du = x, xd
    for _ in range(m - 1):
        st, du = hamilton_product(st, x), tuple(a + b for a, b in zip(hamilton_product(st, xd), hamilton_product(du, x)))
    return st, du


def _power_of(x, m):
    out = x
    for _ in range(m - 1):
        out = hamilton_product(out, x)
    return out


def _build_power_standard(sizes):
    (m,) = sizes
    x, xd = _q("x"), _q("d")
    st, _ = _dq_power(x, xd, m)
    return SymbolicCase({}, [(f"standard part of (x + eps x_d)^{m} is x^{m}", sympy.Matrix(st),
                              sympy.Matrix(_power_of(x, m)))])


def _build_power_formula(sizes):
    (m,) = sizes
    x, xd = _q("x"), _q("d")
    _, du = _dq_power(x, xd, m)
    printed = tuple(m * c for c in hamilton_product(_power_of(x, m - 1) if m > 1 else (1, 0, 0, 0), xd))
    return SymbolicCase({"x": _MatrixLike(x), "x_d": _MatrixLike(xd)},
                        [(f"dual part of (x + eps x_d)^{m} is m x^{m - 1} x_d (printed)", sympy.Matrix(du),
                          sympy.Matrix(printed))])


def _build_power_corrected(sizes):
    (m,) = sizes
    x, xd = _q("x"), _q("d")
    _, du = _dq_power(x, xd, m)
    corrected = [sympy.S.Zero] * 4
    for j in range(m):
        left = _power_of(x, j) if j else (1, 0, 0, 0)
        right = _power_of(x, m - 1 - j) if m - 1 - j else (1, 0, 0, 0)
        term = hamilton_product(hamilton_product(left, xd), right)
        corrected = [a + b for a, b in zip(corrected, term)]
    # dual numbers commute: there the printed form holds
    a, b = sympy.symbols("a b", real=True)
    _, du_real = _dq_power((a, 0, 0, 0), (b, 0, 0, 0), m)
    return SymbolicCase({}, [
        (f"dual part of (x + eps x_d)^{m} = sum_j x^j x_d x^({m}-1-j)", sympy.Matrix(du), sympy.Matrix(corrected)),
        ("for dual numbers: m a^(m-1) b", sympy.Matrix([du_real[0]]), sympy.Matrix([m * a ** (m - 1) * b])),
    ])


class _MatrixLike:
    """Lets a counterexample search substitute into a plain quaternion tuple."""

    def __init__(self, parts):
        self.components = tuple(sympy.ImmutableMatrix([[p]]) for p in parts)
        self.free_symbols = set().union(*(sympy.sympify(p).free_symbols for p in parts))

    def subs(self, values):
        return _MatrixLike(tuple(sympy.sympify(p.subs(values)) if hasattr(p, "subs") else p
                                 for p in (c[0, 0] for c in self.components)))


_EXPONENT = "m is an exponent, not a block size: every m needs an induction, not finitely many constant identities"


def power_claims() -> list[Claim]:
    grid, quick = [(1,), (2,), (3,), (4,)], [(1,), (2,), (3,)]
    return [
        Claim(id="sdqo:sec3/power", title="Section 3: the power function is a standard function",
              statement=r"$\hat f(\hat x)=\hat x^m$: its standard part is $x^m$, independent of $x_d$.",
              expected=Verdict.PROVED,
              checks=(Check("standard part of x^^m", "symbolic",
                            grid_only(symbolic_identity_check(_build_power_standard, grid, quick, "m", "sdqo:sec3/power"),
                                      _EXPONENT)),)),
        Claim(id="sdqo:sec3/power-formula", title="Section 3: the printed expansion (x^)^m = x^m + m eps x^(m-1) x_d",
              statement=r"$(\hat x)^m=x^m+m\epsilon x^{m-1}x_d$ for $\hat x=x+\epsilon x_d$.",
              expected=Verdict.REFUTED,
              reading="Read for a dual quaternion x^ (the section is about dual quaternion functions). Quaternions do "
                      "not commute, so the dual part is sum_j x^j x_d x^(m-1-j); the printed form is right for dual "
                      "numbers only.",
              checks=(Check("printed dual part", "symbolic",
                            symbolic_identity_check(_build_power_formula, grid, quick, "m",
                                                    "sdqo:sec3/power-formula")),)),
        Claim(id="sdqo:sec3/power-formula/corrected", title="Section 3: the expansion of (x^)^m, corrected",
              statement=r"$(\hat x)^m=x^m+\epsilon\sum_{j=0}^{m-1}x^jx_dx^{m-1-j}$; for dual numbers this is "
                        r"$x^m+m\epsilon x^{m-1}x_d$.", form="corrected", expected=Verdict.PROVED,
              checks=(Check("corrected dual part", "symbolic",
                            grid_only(symbolic_identity_check(_build_power_corrected, grid, quick, "m",
                                                              "sdqo:sec3/power-formula/corrected"), _EXPONENT)),)),
    ]
