"""Paper sdqo, Section 2: the identities among formulas (4), (6), (7), (8), decided with SymPy.

Each holds for generic real symbols (single quaternions and dual quaternions), so the verdict
is PROVED with no size parameter.
"""
from __future__ import annotations

import sympy

from symbolic import hamilton_product

from ..checks import SymbolicCase, symbolic_identity_check
from ..model import Check, Claim, Verdict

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
