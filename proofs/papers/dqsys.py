"""Paper dqsys: L.-M. Xie, Q.-W. Wang, "A system of dual quaternion matrix equations with
its applications" (``../shared/papers/001_f8653595ef0559e1.txt``).

Ground truth is brute force: the exact real linear system in all real unknowns, built
column by column from the linear map (:func:`numeric.dqsys.system_matrix`), solved by RREF
over Q (:mod:`proofs.bruteforce`).  Every check tallies its instances by kind.

Findings:

* Corollary 3.5 prints "(1) The matrix equation AX = B is consistent" as equivalent to (2);
  (3.17) is necessary for an eta-Hermitian solution but not for consistency, so the printed
  equivalence fails (A = diag(2, 1), B = [[0, 1], [1, 0]] is a replayable instance).
  ``cor3.5/corrected`` reads (1) as "AX = B has an eta-Hermitian solution".
* The proof of (2) <=> (3) in Theorem 3.2 argues each condition of (3.3) against its rank
  equality one by one.  R_A00 C00 L_B00 = 0 <=> (3.7) fails on its own (it needs R_A2 C2 = 0
  too); the theorem's joint equivalence holds.
* In the proof's setting ((3.1) and (3.2) hold), C2 L_B2 = 0, R_A3 C3 = 0 and C3 L_B3 = 0 never
  failed: they follow from (3.1) and (3.2) (e.g. C2 L_B2 = R_A0 (B1 C0 - A1 D0) C0^+ C0 and
  B1 C0 - A1 D0 = A0 D1 - B0 C1), so (3.5b), (3.6a) and (3.6b) are redundant in (3).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from numeric import EXACT, DQMatrix, QMatrix
from numeric.dqsys import (
    L,
    R,
    corollary33,
    corollary34,
    corollary35,
    image_dimension,
    lemma23,
    linear_map_matrix,
    pinv,
    quaternion_map_matrix,
    rank,
    stacked,
    system_matrix,
    theorem24,
    theorem32,
)
from numeric.notation import read_problem
from symbolic import DualQuaternionMatrix as SDQ

from ..bruteforce import solution_set
from ..checks import SymbolicCase, sampled_check, size_grid, symbolic_identity_check
from ..dqsys_instances import (
    SYSTEM_KINDS,
    eta_hermitian,
    eta_hermitian_low_rank,
    low_rank_dq,
    low_rank_q,
    quaternion_system,
    system_instance,
)
from ..model import Check, CheckContext, CheckResult, Claim, Verdict

NUMBERED_STATEMENTS = (
    "rem2.1", "def2.1", "def2.2", "prop2.2", "lem2.3", "thm2.4", "lem3.1", "thm3.2",
    "cor3.3", "cor3.4", "cor3.5", "rem3.6", "ex4.1",
)

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "dqsys-ex4.1.txt"
ETAS = ("i", "j", "k")


def _rows(M) -> list:
    m, n = M.shape
    return [[[str(v) for v in M.data[:, i, j]] for j in range(n)] for i in range(m)]


def _record(**matrices) -> dict:
    return {name: _rows(M) for name, M in matrices.items()}


def _sym(name, description, build, full, quick, size_names, role="decide") -> Check:
    return Check(name, "symbolic", symbolic_identity_check(build, full, quick, size_names, name), description, role)


def _random_q(rng, shape):
    return QMatrix.random_integer(*shape, rng, bound=2)


# --- Section 1: the projector identities -----------------------------------------------------

def _projector_sample(rng, tally):
    m, n = (int(v) for v in rng.integers(1, 4, size=2))
    r = int(rng.integers(0, min(m, n) + 1))
    A = low_rank_q(rng, m, n, r)
    tally.add("rank deficient" if rank(A) < min(m, n) else "full rank")
    P = pinv(A)
    penrose = {"AXA = A": A @ P @ A == A, "XAX = X": P @ A @ P == P,
               "(AX)* = AX": (A @ P).H == A @ P, "(XA)* = XA": (P @ A).H == P @ A}
    for name, ok in penrose.items():
        if not ok:
            return {"part": f"the M-P inverse satisfies {name}", **_record(A=A)}
    LA, RA = L(A), R(A)
    identities = {
        "L_A = L_A*": LA == LA.H, "L_A = L_A^2": LA == LA @ LA, "L_A = L_A^+": LA == pinv(LA),
        "R_A = R_A^2": RA == RA @ RA, "R_A = R_A*": RA == RA.H, "R_A = R_A^+": RA == pinv(RA),
    }
    for eta in ETAS:
        Ae = A.eta_conjugate(eta)
        identities[f"(L_A)^{eta}* = R_(A^{eta}*)"] = LA.eta_conjugate(eta) == R(Ae)
        identities[f"(R_A)^{eta}* = L_(A^{eta}*)"] = RA.eta_conjugate(eta) == L(Ae)
    for name, ok in identities.items():
        if not ok:
            return {"part": name, **_record(A=A)}
    return None


def _section1() -> list[Claim]:
    return [Claim(
        id="dqsys:sec1/projectors", title="Section 1: the M-P equations and the projector identities",
        statement=r"$A^\dagger$ satisfies $AXA=A$, $XAX=X$, $(AX)^*=AX$, $(XA)^*=XA$, and $L_A=(L_A)^*=(L_A)^2="
                  r"L_A^\dagger$, $R_A=(R_A)^2=(R_A)^*=R_A^\dagger$, $(L_A)^{\eta*}=R_{A^{\eta*}}$, "
                  r"$(R_A)^{\eta*}=L_{A^{\eta*}}$.",
        expected=Verdict.CONFIRMED,
        reading="Unnumbered identities of the introduction, checked for quaternion A and each eta in {i, j, k}.",
        checks=(Check("exact, every eta", "exact",
                      sampled_check(_projector_sample, 60, 15, "exact", "dqsys:sec1",
                                    "quaternion A, m, n in 1..3, rank chosen 0..min(m, n)",
                                    required_kinds=("rank deficient", "full rank"))),))]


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
              checks=(_sym("involution and product reversal", "generic DQ matrices", _build_def21,
                           size_grid((1, 2), 3), [(1, 1, 1), (2, 1, 2)], "m, n, p"),)),
        Claim(id="dqsys:def2.2", title="Definition 2.2: eta-Hermitian matrices",
              statement=r"$A^{\eta*}:=-\eta A^*\eta=A_0^{\eta*}+A_1^{\eta*}\epsilon$; $A$ is $\eta$-Hermitian if "
                        r"$A=A^{\eta*}$, $\eta\in\{i,j,k\}$.", expected=Verdict.PROVED,
              reading="The printed equality -eta A* eta = A0^eta* + A1^eta* eps is what is checked.",
              checks=(_sym("the eta-conjugate splits over the parts", "generic A, each eta", _build_def22,
                           [(1,), (2,), (3,)], [(1,), (2,)], "n"),)),
        Claim(id="dqsys:prop2.2", title="Proposition 2.2: rules of the eta-conjugate",
              statement=r"(1) $(A+B)^{\eta*}=A^{\eta*}+B^{\eta*}$; (2) $(AB)^{\eta*}=B^{\eta*}A^{\eta*}$; "
                        r"(3) $(A^{\eta*})^{\eta*}=A$.", expected=Verdict.PROVED, uses=("dqsys:def2.2",),
              checks=(_sym("(1), (2), (3) for each eta", "generic A, B in DQ^{n x n}", _build_prop22,
                           [(1,), (2,), (3,)], [(1,), (2,)], "n"),)),
    ]


# --- Lemma 2.3, Theorem 2.4, Lemma 3.1 ------------------------------------------------------------

def _lem23_sample(rng, tally):
    consistent = bool(tally.counts.get("sample", 0) % 2 == 0)
    tally.add("sample")
    A2, B2, C2, A3, B3, C3 = quaternion_system(rng, consistent)
    system = lemma23(A2, B2, C2, A3, B3, C3)
    p, q = system.unknown_shape
    M = quaternion_map_matrix([(p, q)], lambda Y: [A2 @ Y @ B2, A3 @ Y @ B3])
    truth = solution_set(M, stacked([C2, C3]))
    tally.add("consistent" if truth.consistent else "inconsistent")
    record = _record(A2=A2, B2=B2, C2=C2, A3=A3, B3=B3, C3=C3)
    conditions = system.conditions()
    if all(conditions.values()) != truth.consistent:
        return {"part": "the five conditions decide solvability", **record, "conditions": conditions}
    if truth.consistent:
        W = [_random_q(rng, (p, q)) for _ in range(4)]
        Y = system.general(*W)
        if not ((A2 @ Y @ B2 - C2).is_zero() and (A3 @ Y @ B3 - C3).is_zero()):
            return {"part": "the general formula solves the system", **record}
        image = image_dimension(lambda a, b, c, d: DQMatrix.from_parts(system.general(a, b, c, d),
                                                                          QMatrix.zeros(p, q)), [(p, q)] * 4)
        if image != truth.dimension:
            return {"part": "the general formula reaches the whole solution set", **record,
                    "formula_image_dimension": image, "solution_set_dimension": truth.dimension}
    return None


def _thm24_sample(rng, tally):
    consistent = bool(tally.counts.get("sample", 0) % 2 == 0)
    tally.add("sample")
    m, n, k, l = (int(v) for v in rng.integers(1, 3, size=4))
    A = low_rank_q(rng, m, n, int(rng.integers(0, min(m, n) + 1)))
    C = low_rank_q(rng, k, l, int(rng.integers(0, min(k, l) + 1)))
    A1, C1 = _random_q(rng, (m, n)), _random_q(rng, (k, l))
    if consistent:
        X0, Y0 = _random_q(rng, (n, k)), _random_q(rng, (n, k))
        B = A @ X0 + A1 @ Y0 @ R(C)
        D = X0 @ C + L(A) @ Y0 @ C1
    else:
        B, D = _random_q(rng, (m, k)), _random_q(rng, (n, l))
    system = theorem24(A, A1, B, C, C1, D)
    M = quaternion_map_matrix([(n, k), (n, k)], lambda X, Y: [A @ X + A1 @ Y @ R(C), X @ C + L(A) @ Y @ C1])
    truth = solution_set(M, stacked([B, D]))
    tally.add("consistent" if truth.consistent else "inconsistent")
    record = _record(A=A, A1=A1, B=B, C=C, C1=C1, D=D)
    conditions = system.conditions()
    if all(conditions.values()) != truth.consistent:
        return {"part": "(2.5) decides consistency of (2.4)", **record, "conditions": conditions}
    if truth.consistent:
        Us = [_random_q(rng, (n, k)) for _ in range(5)]
        X, Y = system.general(*Us)
        if not ((A @ X + A1 @ Y @ R(C) - B).is_zero() and (X @ C + L(A) @ Y @ C1 - D).is_zero()):
            return {"part": "the general formula solves (2.4)", **record}
        image = image_dimension(lambda *u: DQMatrix.from_parts(*system.general(*u)), [(n, k)] * 5)
        if image != truth.dimension:
            return {"part": "the general formula reaches the whole solution set", **record,
                    "formula_image_dimension": image, "solution_set_dimension": truth.dimension}
    return None


def _lem31_sample(rng, tally):
    n, m, l, k, l1, l2 = (int(v) for v in rng.integers(1, 4, size=6))
    A = low_rank_q(rng, n, m, int(rng.integers(0, min(n, m) + 1)))
    B = low_rank_q(rng, n, l, int(rng.integers(0, min(n, l) + 1)))
    C = low_rank_q(rng, k, m, int(rng.integers(0, min(k, m) + 1)))
    D = low_rank_q(rng, l1, l, int(rng.integers(0, min(l1, l) + 1)))
    E = low_rank_q(rng, k, l2, int(rng.integers(0, min(k, l2) + 1)))
    tally.add("rank-deficient D or E" if rank(D) < min(D.shape) or rank(E) < min(E.shape) else "full-rank D and E")
    Z = QMatrix.zeros
    left = rank(QMatrix.block([[A, B @ L(D)], [R(E) @ C, Z(k, l)]]))
    right = rank(QMatrix.block([[A, B, Z(n, l2)], [C, Z(k, l), E], [Z(l1, m), D, Z(l1, l2)]])) - rank(E) - rank(D)
    if left != right:
        return {"part": "rank identity", **_record(A=A, B=B, C=C, D=D, E=E), "left": left, "right": right}
    return None


def _quaternion_results() -> list[Claim]:
    return [
        Claim(id="dqsys:lem2.3", title="Lemma 2.3: A2 Y B2 = C2, A3 Y B3 = C3 over the quaternions",
              statement=r"Solvable iff $R_{A_2}C_2=0$, $C_2L_{B_2}=0$, $R_{A_3}C_3=0$, $C_3L_{B_3}=0$, "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0$; then $Y=\Phi+L_{A_2}L_{A_{00}}W_1+W_2R_{B_{00}}R_{B_2}+"
                        r"L_{A_2}W_3R_{B_3}+L_{A_3}W_4R_{B_2}$.", expected=Verdict.CONFIRMED,
              reading="Cited from He and Wang (2015); checked as printed here, including Phi.",
              checks=(Check("conditions, formula, reach", "exact",
                            sampled_check(_lem23_sample, 40, 10, "exact", "dqsys:lem2.3",
                                          "all sizes 1..2, coefficients of chosen (often deficient) rank, "
                                          "consistent and random right-hand sides alternately",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:thm2.4", title="Theorem 2.4: AX + A1 Y R_C = B, XC + L_A Y C1 = D",
              statement=r"Consistent iff (2.5) $AD=BC$, $R_{A_i}C_i=0$, $C_iL_{B_i}=0$ ($i=2,3$), "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0$; then $X=A^\dagger(B-A_1YR_C)+L_A(D-L_AYC_1)C^\dagger+"
                        r"L_AU_1R_C$ with $Y$ from Lemma 2.3.", expected=Verdict.CONFIRMED, uses=("dqsys:lem2.3",),
              reading="The sizes that make (2.4) conform: A1 is m x n and C1 is k x l when X, Y are n x k.",
              checks=(Check("conditions, formula, reach", "exact",
                            sampled_check(_thm24_sample, 30, 8, "exact", "dqsys:thm2.4",
                                          "m, n, k, l in 1..2, A, C of chosen rank",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:lem3.1", title="Lemma 3.1: a rank identity of Marsaglia and Styan",
              statement=r"$r\begin{bmatrix}A&BL_D\\R_EC&0\end{bmatrix}=r\begin{bmatrix}A&B&0\\C&0&E\\0&D&0"
                        r"\end{bmatrix}-r(E)-r(D)$.", expected=Verdict.CONFIRMED,
              checks=(Check("exact ranks", "exact",
                            sampled_check(_lem31_sample, 50, 12, "exact", "dqsys:lem3.1",
                                          "all sizes 1..3, every matrix of chosen rank",
                                          required_kinds=("rank-deficient D or E",))),)),
    ]


# --- Theorem 3.2 -------------------------------------------------------------------------------------

def _system_truth(A, B, C, D):
    n, k = A.shape[1], C.shape[0]
    M = system_matrix(A, C, (n, k))
    rhs = np.vstack([B.psi_c().reshape(-1, 1), D.psi_c().reshape(-1, 1)])
    return solution_set(M, rhs)


def _groups(conditions: dict[str, bool]) -> dict[str, bool]:
    return {g: all(v for k, v in conditions.items() if k.startswith(g)) for g in ("(3.1)", "(3.2)", "(3.3)")}


def _kind_of(groups: dict[str, bool], consistent: bool) -> str:
    failing = [g for g, ok in groups.items() if not ok]
    if consistent:
        return "consistent"
    if len(failing) == 1:
        return f"inconsistent, only {failing[0]} fails"
    return "inconsistent, several fail" if failing else "inconsistent, none fails"


def _next_kind(tally) -> str:
    count = tally.counts.get("sample", 0)
    tally.add("sample")
    return SYSTEM_KINDS[count % len(SYSTEM_KINDS)]


def _thm32_12_sample(rng, tally):
    A, B, C, D = system_instance(rng, _next_kind(tally))
    truth = _system_truth(A, B, C, D)
    conditions = theorem32(A, B, C, D).matrix_conditions()
    groups = _groups(conditions)
    tally.add(_kind_of(groups, truth.consistent))
    if all(groups.values()) != truth.consistent:
        return {"part": "(1) <=> (2)", **_record(A=A, B=B, C=C, D=D), "conditions": conditions,
                "consistent (brute force)": truth.consistent}
    return None


def _statement3(t) -> bool:
    mc, rc = t.matrix_conditions(), t.rank_conditions()
    return _groups(mc)["(3.2)"] and all(a == b for a, b in rc.values())


def _thm32_23_sample(rng, tally):
    A, B, C, D = system_instance(rng, _next_kind(tally))
    t = theorem32(A, B, C, D)
    two, three = all(t.matrix_conditions().values()), _statement3(t)
    tally.add("(2) holds" if two else "(2) fails")
    if two != three:
        return {"part": "(2) <=> (3)", **_record(A=A, B=B, C=C, D=D), "(2)": two, "(3)": three,
                "rank_conditions": {k: list(v) for k, v in t.rank_conditions().items()}}
    return None


_PAIRS = (
    ("(3.1) R_A0 B0 = 0", "(3.4) r[A0 B0] = r(A0)"),
    ("(3.1) D0 L_C0 = 0", "(3.4) r[C0; D0] = r(C0)"),
    ("(3.3) R_A2 C2 = 0", "(3.5) r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]"),
    ("(3.3) C2 L_B2 = 0", "(3.5) r[A0, A1 D0 - B1 C0] = r(A0)"),
    ("(3.3) R_A3 C3 = 0", "(3.6) r[C0; B0 C1 - A0 D1] = r(C0)"),
    ("(3.3) C3 L_B3 = 0", "(3.6) r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]"),
    ("(3.3) R_A00 C00 L_B00 = 0",
     "(3.7) r[B1C1 - A1D1, A0, B1C0 - A1D0; C0, 0, 0; B0C1 - A0D1, 0, 0] = r(A0) + r(C0)"),
)


def _thm32_steps_sample(joint: bool):
    """The proof's one-by-one equivalences, on instances where (3.1) and (3.2) hold (its setting).

    ``joint=True`` tests the (3.7) pair only where the other four conditions of (3.3) hold."""
    def sample(rng, tally):
        return _thm32_steps(rng, tally, joint)
    return sample


def _thm32_steps(rng, tally, joint: bool):
    kind = ("consistent", "break (3.3)", "random")[tally.counts.get("sample", 0) % 3]
    tally.add("sample")
    A, B, C, D = system_instance(rng, kind)
    t = theorem32(A, B, C, D)
    mc, rc = t.matrix_conditions(), t.rank_conditions()
    groups = _groups(mc)
    setting = groups["(3.1)"] and groups["(3.2)"]
    others = all(v for k, v in mc.items() if k.startswith("(3.3)") and "A00" not in k)
    for matrix_name, rank_name in _PAIRS:
        if not setting and not matrix_name.startswith("(3.1)"):
            continue
        if joint and "A00" in matrix_name and not others:
            continue
        left, right = rc[rank_name]
        agree = mc[matrix_name] == (left == right)
        tally.add(f"{matrix_name.split(' ', 1)[1]}: {'holds' if mc[matrix_name] else 'fails'}")
        if not agree:
            return {"part": f"{matrix_name} <=> {rank_name}", **_record(A=A, B=B, C=C, D=D),
                    "matrix condition": mc[matrix_name], "ranks": [left, right]}
    return None


def _thm32_formula_sample(rng, tally):
    A, B, C, D = system_instance(rng, "consistent")
    truth = _system_truth(A, B, C, D)
    t = theorem32(A, B, C, D)
    tally.add("rank-deficient A0 or C0" if rank(A.standard) < min(A.shape) or rank(C.standard) < min(C.shape)
              else "full-rank A0 and C0")
    record = _record(A=A, B=B, C=C, D=D)
    Us = [_random_q(rng, s) for s in t.parameter_shapes()]
    X = t.general(*Us)
    if not ((A @ X).exactly_equals(B) and (X @ C).exactly_equals(D)):
        return {"part": "(3.8)-(3.10) solve the system", **record}
    image = image_dimension(t.general, t.parameter_shapes())
    tally.add("formula reaches the solution set" if image == truth.dimension else "formula misses part")
    if image != truth.dimension:
        return {"part": "(3.8)-(3.10) reach the whole solution set", **record,
                "formula_image_dimension": image, "solution_set_dimension (brute force)": truth.dimension}
    return None


def _theorem32() -> list[Claim]:
    hyp = ("A in DQ^{m x n}, B in DQ^{m x k}, C in DQ^{k x l}, D in DQ^{n x l}",)
    uses = ("dqsys:thm2.4", "dqsys:lem2.3", "dqsys:lem3.1")
    describe = "sizes 1..3, A0 and C0 of chosen rank, kinds cycling through " + ", ".join(SYSTEM_KINDS)
    return [
        Claim(id="dqsys:thm3.2/(1)<=>(2)", title="Theorem 3.2 (1) <=> (2): consistency and (3.1)-(3.3)",
              statement=r"$(AX,XC)=(B,D)$ is consistent iff (3.1) $R_{A_0}B_0=0$, $D_0L_{C_0}=0$; (3.2) $A_0D_0="
                        r"B_0C_0$, $A_0D_1-B_0C_1=B_1C_0-A_1D_0$; (3.3) $R_{A_2}C_2=0,\dots,R_{A_{00}}C_{00}L_{B_{00}}=0$.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("against the real linear system in all 8nk unknowns", "exact",
                            sampled_check(_thm32_12_sample, 60, 36, "exact", "dqsys:thm3.2/(1)<=>(2)", describe,
                                          required_kinds=("consistent", "inconsistent, only (3.1) fails",
                                                          "inconsistent, only (3.2) fails",
                                                          "inconsistent, only (3.3) fails"))),),
              reading="Each way of being inconsistent is built on purpose: only (3.1), only (3.2), only (3.3) "
                      "failing (see proofs/dqsys_instances.py); the tally records what each instance really is."),
        Claim(id="dqsys:thm3.2/(2)<=>(3)", title="Theorem 3.2 (2) <=> (3): the rank conditions (3.4)-(3.7)",
              statement=r"(2) holds iff (3.2) and the rank equalities (3.4)-(3.7) hold.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("jointly", "exact",
                            sampled_check(_thm32_23_sample, 60, 15, "exact", "dqsys:thm3.2/(2)<=>(3)", describe,
                                          required_kinds=("(2) holds", "(2) fails"))),)),
        Claim(id="dqsys:thm3.2/proof-steps", title="Theorem 3.2, proof of (2) <=> (3): each condition with its rank form",
              statement=r"The proof argues (3.1) $\Leftrightarrow$ (3.4) and each condition of (3.3) $\Leftrightarrow$ its "
                        r"rank equality in (3.5)-(3.7) one by one, assuming (3.1) and (3.2).",
              expected=Verdict.REFUTED, hypotheses=hyp, uses=uses,
              reading="Each pair is tested on its own, in the proof's setting ((3.1) and (3.2) hold) for the "
                      "(3.3) pairs, and on every instance for the (3.1) pairs. The joint equivalence (2) <=> (3) "
                      "is a separate claim and holds.",
              checks=(Check("pair by pair", "exact",
                            sampled_check(_thm32_steps_sample(False), 60, 30, "exact", "dqsys:thm3.2/steps",
                                          "consistent, break (3.3) and random instances, sizes 1..3")),)),
        Claim(id="dqsys:thm3.2/proof-steps/corrected",
              title="Theorem 3.2, proof steps, corrected: (3.7) matches R_A00 C00 L_B00 = 0 only jointly",
              statement=r"Given (3.1), (3.2) and the other four conditions of (3.3), "
                        r"$R_{A_{00}}C_{00}L_{B_{00}}=0\Leftrightarrow$ (3.7); the other pairs hold one by one.",
              form="corrected", expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("pair by pair, (3.7) jointly", "exact",
                            sampled_check(_thm32_steps_sample(True), 60, 30, "exact", "dqsys:thm3.2/steps",
                                          "consistent, break (3.3) and random instances, sizes 1..3",
                                          required_kinds=("R_A00 C00 L_B00 = 0: holds",
                                                          "R_A00 C00 L_B00 = 0: fails"))),)),
        Claim(id="dqsys:thm3.2/(3.8)-(3.10)", title="Theorem 3.2: the general solution (3.8)-(3.10)",
              statement=r"$X=X_0+X_1\epsilon$ with (3.8) $X_0=A_0^\dagger B_0+L_{A_0}D_0C_0^\dagger+L_{A_0}UR_{C_0}$, "
                        r"(3.9) $X_1=\dots$, (3.10) $U=\Phi+\dots$ is the general solution.",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("solves, and reaches the whole solution set", "exact",
                            sampled_check(_thm32_formula_sample, 30, 8, "exact", "dqsys:thm3.2/formula",
                                          "consistent instances, sizes 1..3, random U, U1..U5; image dimension of "
                                          "the formula against the brute-force solution set",
                                          required_kinds=("rank-deficient A0 or C0",))),)),
        Claim(id="dqsys:thm3.2", title="Theorem 3.2: solvability and general solution of (AX, XC) = (B, D)",
              statement=r"(1) $\Leftrightarrow$ (2) $\Leftrightarrow$ (3), and the general solution (3.8)-(3.10).",
              expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              parts=("dqsys:thm3.2/(1)<=>(2)", "dqsys:thm3.2/(2)<=>(3)", "dqsys:thm3.2/(3.8)-(3.10)")),
    ]


# --- Corollaries 3.3-3.5, Remark 3.6 -----------------------------------------------------------------

def _one_sided_sample(side: str):
    def sample(rng, tally):
        consistent = tally.counts.get("sample", 0) % 2 == 0
        tally.add("sample")
        m, n, k = (int(v) for v in rng.integers(1, 4, size=3))
        coeff = low_rank_dq(rng, m, n, int(rng.integers(0, min(m, n) + 1)))
        if side == "AX=B":
            X = DQMatrix.random_integer(n, k, rng, bound=2)
            rhs = coeff @ X if consistent else DQMatrix.random_integer(m, k, rng, bound=2)
            conditions, ranks, general = corollary33(coeff, rhs)
            M = system_matrix(coeff, None, (n, k))
            shapes = [(n, k), (n, k)]
            solves = lambda Z: (coeff @ Z).exactly_equals(rhs)
        else:
            X = DQMatrix.random_integer(k, m, rng, bound=2)
            rhs = X @ coeff if consistent else DQMatrix.random_integer(k, n, rng, bound=2)
            conditions, ranks, general = corollary34(coeff, rhs)
            M = system_matrix(None, coeff, (k, m))
            shapes = [(k, m), (k, m)]
            solves = lambda Z: (Z @ coeff).exactly_equals(rhs)
        truth = solution_set(M, rhs.psi_c().reshape(-1, 1))
        tally.add("consistent" if truth.consistent else "inconsistent")
        record = _record(coefficient=coeff, rhs=rhs)
        two, three = all(conditions.values()), all(a == b for a, b in ranks.values())
        if two != truth.consistent or three != truth.consistent:
            return {"part": "(1) <=> (2) <=> (3)", **record, "(2)": two, "(3)": three, "consistent": truth.consistent}
        if truth.consistent:
            Z = general(*[_random_q(rng, s) for s in shapes])
            if not solves(Z):
                return {"part": "the general solution solves the equation", **record}
            image = image_dimension(general, shapes)
            if image != truth.dimension:
                return {"part": "the general solution reaches every solution", **record,
                        "formula_image_dimension": image, "solution_set_dimension": truth.dimension}
        return None
    return sample


def _eta_symmetrizer(n: int, eta: str) -> np.ndarray:
    return linear_map_matrix((n, n), lambda Z: (Z + Z.eta_conjugate(eta)).psi_c().reshape(-1, 1))


def _eta_truth(A: DQMatrix, B: DQMatrix, eta: str):
    """Brute force: eta-Hermitian X = (Z + Z^eta*)/2 ranges over all eta-Hermitian matrices."""
    n = A.shape[1]
    S = _eta_symmetrizer(n, eta)
    M = system_matrix(A, None, (n, n))
    composite = EXACT.matmul(M, S)
    target = B.psi_c().reshape(-1, 1) * EXACT.scalar(2)
    space = solution_set(composite, target)
    dimension = EXACT.rank(S) - EXACT.rank(composite)
    return space, dimension


def _cor35_instance(rng, tally, want_solution: bool):
    """B must be eta-Hermitian (the corollary's hypothesis), so A and B are n x n.

    With a solution: A = F F^{eta*} (eta-Hermitian, standard part of chosen rank) and
    B = A (A + c I), so X = A + c I is an eta-Hermitian solution.  Otherwise A of chosen rank
    and a random eta-Hermitian B."""
    eta = ETAS[int(rng.integers(0, 3))]
    n = int(rng.integers(1, 3))
    if want_solution:
        A = eta_hermitian_low_rank(rng, n, eta)
        X = A + DQMatrix.identity(n).scale(int(rng.integers(-2, 3)))
        B = A @ X
    else:
        A = low_rank_dq(rng, n, n, int(rng.integers(0, n + 1)))
        B = eta_hermitian(rng, n, eta)
    return A, B, eta


def _cor35_printed_sample(rng, tally):
    """(1) as printed, 'AX = B is consistent', against (2)."""
    eta = ETAS[int(rng.integers(0, 3))]
    n = int(rng.integers(1, 3))
    A = DQMatrix.random_integer(n, n, rng, bound=2)
    B = eta_hermitian(rng, n, eta)
    consistent = solution_set(system_matrix(A, None, (n, n)), B.psi_c().reshape(-1, 1)).consistent
    _, conditions, _ = corollary35(A, B, eta)
    two = all(conditions.values())
    tally.add(f"consistent, (2) {'holds' if two else 'fails'}" if consistent else "inconsistent")
    if consistent != two:
        return {"part": "(1) 'AX = B is consistent' <=> (2)", **_record(A=A, B=B), "eta": eta,
                "consistent (brute force)": consistent, "(2)": two,
                "failing": [k for k, v in conditions.items() if not v]}
    return None


def _cor35_corrected_sample(rng, tally):
    want = tally.counts.get("sample", 0) % 2 == 0
    tally.add("sample")
    A, B, eta = _cor35_instance(rng, tally, want)
    if A is None:
        return None
    space, dimension = _eta_truth(A, B, eta)
    tally.add(f"eta = {eta}")
    tally.add("has an eta-Hermitian solution" if space.consistent else "no eta-Hermitian solution")
    t32, conditions, general = corollary35(A, B, eta)
    two = all(conditions.values())
    record = {**_record(A=A, B=B), "eta": eta}
    if two != space.consistent:
        return {"part": "(1') eta-Hermitian solvability <=> (2)", **record, "(2)": two,
                "failing": [k for k, v in conditions.items() if not v]}
    if space.consistent:
        X = general(*[_random_q(rng, s) for s in t32.parameter_shapes()])
        if not (X.eta_conjugate(eta).exactly_equals(X) and (A @ X).exactly_equals(B)):
            return {"part": "the symmetrized formula gives eta-Hermitian solutions", **record}
        image = image_dimension(general, t32.parameter_shapes())
        if image != dimension:
            return {"part": "the formula reaches every eta-Hermitian solution", **record,
                    "formula_image_dimension": image, "solution_set_dimension": dimension}
    return None


def _rem36_sample(rng, tally):
    """eta-Hermitian solutions of XC = D are those of C^{eta*} X = D^{eta*} (Remark 3.6's 'same method')."""
    eta = ETAS[int(rng.integers(0, 3))]
    n, k = (int(v) for v in rng.integers(1, 3, size=2))
    C = low_rank_dq(rng, n, k, int(rng.integers(0, min(n, k) + 1)))
    X = eta_hermitian(rng, n, eta)
    D = X @ C if rng.integers(0, 2) else DQMatrix.random_integer(n, k, rng, bound=2)
    S = _eta_symmetrizer(n, eta)
    direct = solution_set(EXACT.matmul(system_matrix(None, C, (n, n)), S), D.psi_c().reshape(-1, 1) * EXACT.scalar(2))
    # the method of Corollary 3.5: Theorem 3.2 on (C^eta* X = D^eta*, X C = D), then symmetrize
    t32 = theorem32(C.eta_conjugate(eta), D.eta_conjugate(eta), C, D)
    reduced = all(t32.matrix_conditions().values())

    def general(*u):
        X = t32.general(*u)
        return (X + X.eta_conjugate(eta)).scale(EXACT.scalar(1) / 2)

    tally.add("has an eta-Hermitian solution" if direct.consistent else "no eta-Hermitian solution")
    if direct.consistent != reduced:
        return {"part": "XC = D eta-Hermitian solvability via Corollary 3.5 on C^eta* X = D^eta*",
                **_record(C=C, D=D), "eta": eta}
    if direct.consistent:
        Z = general(*[_random_q(rng, s) for s in t32.parameter_shapes()])
        if not (Z @ C).exactly_equals(D):
            return {"part": "the transferred formula solves XC = D", **_record(C=C, D=D), "eta": eta}
    return None


def _corollaries() -> list[Claim]:
    return [
        Claim(id="dqsys:cor3.3", title="Corollary 3.3: the equation AX = B",
              statement=r"$AX=B$ is solvable iff $R_{A_0}B_0=0$, $R_{A_2}C_2=0$ iff the two rank equalities; then "
                        r"$X_0=A_0^\dagger B_0+L_{A_0}W$, $X_1=A_0^\dagger(B_{11}-A_{11}W)+L_{A_0}W_1$, "
                        r"$W=A_2^\dagger C_2+L_{A_2}W_2$.", expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2",),
              checks=(Check("(1) <=> (2) <=> (3), formula, reach", "exact",
                            sampled_check(_one_sided_sample("AX=B"), 40, 10, "exact", "dqsys:cor3.3",
                                          "m, n, k in 1..3, A0 of chosen rank",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:cor3.4", title="Corollary 3.4: the equation XC = D",
              statement=r"$XC=D$ is solvable iff $D_0L_{C_0}=0$, $C_3L_{B_3}=0$ iff the two rank equalities; then "
                        r"$X_0=D_0C_0^\dagger+UR_{C_0}$, $X_1=(D_{11}-UC_{11})C_0^\dagger+U_1R_{C_0}$, "
                        r"$U=C_3B_3^\dagger+U_2R_{B_3}$.", expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2",),
              checks=(Check("(1) <=> (2) <=> (3), formula, reach", "exact",
                            sampled_check(_one_sided_sample("XC=D"), 40, 10, "exact", "dqsys:cor3.4",
                                          "m, n, k in 1..3, C0 of chosen rank",
                                          required_kinds=("consistent", "inconsistent"))),)),
        Claim(id="dqsys:cor3.5", title="Corollary 3.5: eta-Hermitian solutions of AX = B",
              statement=r"For $B^{\eta*}=B$: (1) the matrix equation $AX=B$ is consistent $\Leftrightarrow$ (2) "
                        r"(3.17), (3.18) $\Leftrightarrow$ (3) (3.17), (3.19)-(3.21); the general $\eta$-Hermitian "
                        r"solution is $X=(\widetilde X+\widetilde X^{\eta*})/2$ with (3.22)-(3.24).",
              expected=Verdict.REFUTED, uses=("dqsys:thm3.2", "dqsys:prop2.2"),
              reading="Statement (1) is printed as 'AX = B is consistent'; that is what is checked here.",
              checks=(Check("(1) as printed against (2)", "exact",
                            sampled_check(_cor35_printed_sample, 30, 10, "exact", "dqsys:cor3.5",
                                          "square A in DQ^{n x n}, n in 1..2, random eta-Hermitian B, random eta")),)),
        Claim(id="dqsys:cor3.5/corrected", title="Corollary 3.5, corrected: (1) is eta-Hermitian solvability",
              statement=r"For $B^{\eta*}=B$: $AX=B$ has an $\eta$-Hermitian solution iff (3.17) and (3.18) hold; the "
                        r"symmetrized formula gives every $\eta$-Hermitian solution.", form="corrected",
              expected=Verdict.CONFIRMED, uses=("dqsys:thm3.2", "dqsys:prop2.2"),
              reading="(3.21) prints A_1^eta without the star; read as A_1^eta*. The formula is Theorem 3.2 applied "
                      "to (3.26) followed by the symmetrization, as the proof says.",
              checks=(Check("against brute force over the eta-Hermitian subspace", "exact",
                            sampled_check(_cor35_corrected_sample, 40, 12, "exact", "dqsys:cor3.5/corrected",
                                          "m, n in 1..2, A0 of chosen rank, B = A X for eta-Hermitian X or random "
                                          "eta-Hermitian B, eta random",
                                          required_kinds=("has an eta-Hermitian solution",
                                                          "no eta-Hermitian solution"))),)),
        Claim(id="dqsys:rem3.6", title="Remark 3.6: eta-Hermitian solutions of XC = D by the same method",
              statement=r"The $\eta$-Hermitian solutions of $XC=D$ are obtained by the same method as in Corollary 3.5.",
              expected=Verdict.CONFIRMED, uses=("dqsys:cor3.5/corrected",),
              reading="Made checkable as the method of Corollary 3.5 transferred: X eta-Hermitian solves XC = D iff "
                      "it solves the system C^eta* X = D^eta*, X C = D (Proposition 2.2); Theorem 3.2 decides that "
                      "system and symmetrization gives eta-Hermitian solutions. No eta-Hermitian hypothesis on D.",
              checks=(Check("transfer to Corollary 3.5 against brute force", "exact",
                            sampled_check(_rem36_sample, 30, 10, "exact", "dqsys:rem3.6",
                                          "n, k in 1..2, C0 of chosen rank, random eta",
                                          required_kinds=("has an eta-Hermitian solution",
                                                          "no eta-Hermitian solution"))),)),
    ]


# --- Example 4.1 ---------------------------------------------------------------------------------------

def _ex41(context: CheckContext) -> CheckResult:
    _, d = read_problem(EXAMPLE)
    A, B, C, D, X = (d[k] for k in ("A", "B", "C", "D", "X"))
    P = {k: d[k].standard for k in ("P1", "P2")}                 # printed products (standard part carries them)
    t = theorem32(A, B, C, D)
    p = t.parts
    checks = {
        "A0 D0 = printed": (p["A0"] @ p["D0"]) == P["P1"],
        "B0 C0 = printed": (p["B0"] @ p["C0"]) == P["P1"],
        "A0 D1 - B0 C1 = printed": (p["A0"] @ p["D1"] - p["B0"] @ p["C1"]) == P["P2"],
        "B1 C0 - A1 D0 = printed": (p["B1"] @ p["C0"] - p["A1"] @ p["D0"]) == P["P2"],
        "printed X solves AX = B": (A @ X).exactly_equals(B),
        "printed X solves XC = D": (X @ C).exactly_equals(D),
    }
    printed_ranks = {"(3.4) r[A0 B0] = r(A0)": 2, "(3.4) r[C0; D0] = r(C0)": 2,
                     "(3.5) r[A0 B1 A1; 0 B0 A0] = r[A0 A1; 0 A0]": 4, "(3.5) r[A0, A1 D0 - B1 C0] = r(A0)": 2,
                     "(3.6) r[C0; B0 C1 - A0 D1] = r(C0)": 2, "(3.6) r[C0 0; D1 D0; C1 C0] = r[C0 0; C1 C0]": 4,
                     "(3.7) r[B1C1 - A1D1, A0, B1C0 - A1D0; C0, 0, 0; B0C1 - A0D1, 0, 0] = r(A0) + r(C0)": 4}
    ours = t.rank_conditions()
    ranks = {}
    for name, printed in printed_ranks.items():
        left, right = ours[name]
        ranks[name] = {"printed": printed, "left": left, "right": right}
        checks[f"rank {name}"] = left == right == printed
    truth = _system_truth(A, B, C, D)
    checks["the printed X is the general solution (the solution is unique)"] = truth.consistent and truth.dimension == 0
    evidence = {"checks": checks, "ranks": ranks, "solution_set_dimension": truth.dimension}
    scope = "exact: the printed X, both printed products, all 7 printed rank equalities and the solution set"
    failed = [k for k, v in checks.items() if not v]
    if failed:
        return CheckResult("refuted", scope, "exact", evidence, {"failed": failed}, 1, "; ".join(failed))
    return CheckResult("proved", scope, "exact", evidence, None, 1)


def _example() -> list[Claim]:
    return [Claim(id="dqsys:ex4.1", title="Example 4.1: a 2 x 2 instance with printed products, ranks and X",
                  statement=r"For the printed $A, B, C, D$: $A_0D_0=B_0C_0$, $A_0D_1-B_0C_1=B_1C_0-A_1D_0$ (printed), "
                            r"the printed ranks, and the general solution is the printed $X$.",
                  expected=Verdict.PROVED, uses=("dqsys:thm3.2",),
                  reading="Inputs from examples/dqsys-ex4.1.txt; 'general solution' read as: the solution set is "
                          "exactly {printed X}.",
                  checks=(Check("exact replay of every printed number", "exact", _ex41),))]


def claims() -> list[Claim]:
    everything = [*_section1(), *_section2(), *_quaternion_results(), *_theorem32(), *_corollaries(), *_example()]
    return everything
