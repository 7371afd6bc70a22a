"""Paper dqsys, Section 2: Remark 2.1, Definitions 2.1 and 2.2, Proposition 2.2.

The identities are decided for every size by reduction to the structure constants
(:mod:`dqverify.symbolic.reduction`); the symbolic proofs over size grids stay as
corroborating evidence.
"""
from __future__ import annotations

from dqverify.numeric import DQMatrix
from dqverify.proofs.authoring import (
    Check, CheckContext, CheckResult, Claim, SymbolicCase, Verdict, reduction_check, size_grid,
)
from dqverify.symbolic import DualQuaternionMatrix as SDQ
from dqverify.symbolic import reduction as reductions

from .common import ETAS, sym

__all__ = ["claims"]


# --- Section 2: definitions, Proposition 2.2 ----------------------------------------------------

def _rem21(context: CheckContext) -> CheckResult:
    i = DQMatrix.from_entries([[[0, 1, 0, 0, 0, 0, 0, 0]]])
    j = DQMatrix.from_entries([[[0, 0, 1, 0, 0, 0, 0, 0]]])
    e = DQMatrix.from_entries([[[0, 0, 0, 0, 0, 1, 0, 0]]])      # i eps
    witnesses = {"i j != j i": not (i @ j).exactly_equals(j @ i),
                 "(i eps) j != j (i eps)": not (e @ j).exactly_equals(j @ e)}
    if all(witnesses.values()):
        return CheckResult("proved", "by witness: i j = k but j i = -k (and likewise with eps)", "exact",
                           {"witnesses": list(witnesses)}, None, 2)
    return CheckResult("refuted", "witness", "exact", {}, {"part": "the witnesses commute"}, 2)


def _build_def21(sizes):
    m, n, p = sizes
    A, B = SDQ.generic("a", m, n), SDQ.generic("b", n, p)
    return SymbolicCase({"A": A, "B": B}, [("(d*)* = d", A.H.H, A), ("(AB)* = B* A*", (A @ B).H, B.H @ A.H),
                                           ("d* = d0* + d1* eps", A.H, SDQ(A.st.H, A.dual.H))])


def _build_def22(sizes):
    (n,) = sizes
    A = SDQ.generic("a", n, n)
    sides = []
    for eta in ETAS:
        unit = {"i": (0, 1, 0, 0), "j": (0, 0, 1, 0), "k": (0, 0, 0, 1)}[eta]
        direct = -(A.H.lmul_scalar(unit).rmul_scalar(unit))
        sides.append((f"-{eta} A* {eta} = A0^{eta}* + A1^{eta}* eps", direct,
                      SDQ(A.st.eta_conjugate(eta), A.dual.eta_conjugate(eta))))
    return SymbolicCase({"A": A}, sides)


def _build_prop22(sizes):
    (n,) = sizes
    A, B = SDQ.generic("a", n, n), SDQ.generic("b", n, n)
    sides = []
    for eta in ETAS:
        sides.append((f"(1) (A+B)^{eta}* = A^{eta}* + B^{eta}*", (A + B).eta_conjugate(eta),
                      A.eta_conjugate(eta) + B.eta_conjugate(eta)))
        sides.append((f"(2) (AB)^{eta}* = B^{eta}* A^{eta}*", (A @ B).eta_conjugate(eta),
                      B.eta_conjugate(eta) @ A.eta_conjugate(eta)))
        sides.append((f"(3) (A^{eta}*)^{eta}* = A", A.eta_conjugate(eta).eta_conjugate(eta), A))
    return SymbolicCase({"A": A, "B": B}, sides)


def _section2() -> list[Claim]:
    return [
        Claim(id="dqsys:rem2.1", title="Remark 2.1: dual quaternions do not commute",
              statement=r"Multiplication in $\mathbb{DQ}$ is not commutative.", expected=Verdict.PROVED,
              checks=(Check("witness", "exact", _rem21),)),
        Claim(id="dqsys:def2.1", title="Definition 2.1: the conjugate d* = d0* + d1* eps",
              statement=r"$d^*=d_0^*+d_1^*\epsilon$; for matrices $A^*=A_0^*+A_1^*\epsilon$.",
              expected=Verdict.PROVED,
              reading="Checked for well-formedness: an involution, reversing products (the property the paper uses).",
              checks=(reduction_check("involution and product reversal for every size",
                                      "(A^*)_c = s_c A_c^T: the rules reduce to s_c^2 = 1, conj(u_a u_b) = conj(u_b) "
                                      "conj(u_a) and the signs of the parts (80 identities among 8x1 columns).",
                                      reductions.conjugate_transpose_rules),
                      sym("involution and product reversal", "generic DQ matrices; the grid proof, kept as independent "
                          "evidence", _build_def21, size_grid((1, 2), 3), [(1, 1, 1), (2, 1, 2)], "m, n, p",
                          role="corroborate"),)),
        Claim(id="dqsys:def2.2", title="Definition 2.2: eta-Hermitian matrices",
              statement=r"$A^{\eta*}:=-\eta A^*\eta=A_0^{\eta*}+A_1^{\eta*}\epsilon$; $A$ is $\eta$-Hermitian if "
                        r"$A=A^{\eta*}$, $\eta\in\{i,j,k\}$.", expected=Verdict.PROVED,
              reading="The printed equality -eta A* eta = A0^eta* + A1^eta* eps is what is checked.",
              checks=(reduction_check("the eta-conjugate splits over the parts, every size",
                                      "-eta conj(u_c) eta against the quaternion eta-conjugates of the standard and "
                                      "the dual part, for each eta and unit.", reductions.eta_split),
                      sym("the eta-conjugate splits over the parts", "generic A, each eta; the grid proof, kept as "
                          "independent evidence", _build_def22, [(1,), (2,), (3,)], [(1,), (2,)], "n",
                          role="corroborate"),)),
        Claim(id="dqsys:prop2.2", title="Proposition 2.2: rules of the eta-conjugate",
              statement=r"(1) $(A+B)^{\eta*}=A^{\eta*}+B^{\eta*}$; (2) $(AB)^{\eta*}=B^{\eta*}A^{\eta*}$; "
                        r"(3) $(A^{\eta*})^{\eta*}=A$.", expected=Verdict.PROVED, uses=("dqsys:def2.2",),
              checks=(reduction_check("(1), (2), (3) for each eta, every size",
                                      "(AB)^{eta*} reduces to -eta conj(u_a u_b) eta = (-eta conj(u_b) eta)(-eta "
                                      "conj(u_a) eta), using eta^2 = -1; (3) to the involution on each unit.",
                                      reductions.eta_rules),
                      sym("(1), (2), (3) for each eta", "generic A, B in DQ^{n x n}; the grid proof, kept as independent "
                          "evidence", _build_prop22, [(1,), (2,), (3,)], [(1,), (2,)], "n", role="corroborate"),)),
    ]


def claims() -> list[Claim]:
    return [*_section2()]
