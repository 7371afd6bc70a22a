"""Paper axyb, Sections 1 and 3: the problems, the H- and GH-representations, Theorems
3.5 and 3.6, (Algorithms 4.1 and 4.3 are in :mod:`.algorithms`, the examples in :mod:`.examples`.)

Findings, each checked mechanically below:

* Theorem 3.5 prints ``N1 = diag[I, -I, -I, -I, -I, -I, -I, -I]``: the fifth block must be
  ``+I`` (conjugation keeps the real part of the dual part).  With the printed N1 (and N2 read
  the same way) the real system is not equivalent to AX - YB = C, and (7) returns pairs that
  do not solve a consistent equation.  ``/corrected`` uses diag[I, -I, -I, -I, I, -I, -I, -I].
* Theorem 3.6 (10) prints ``I_{16n^2}`` and ``y in R^{16n^2}``; the unknown (X^, Y^) has
  ``8n^2 - 4n`` entries, so (10) is not conformable as printed.
* Theorem 3.6 (11) minimizes the Euclidean norm of (X^, Y^); H_D is not an isometry (off-
  diagonal basis matrices have F-norm sqrt 2), so on rank-deficient instances (11) is not the
  minimal F^R-norm Hermitian solution.  ``/corrected`` minimizes the F^R-norm.
"""
from __future__ import annotations

import numpy as np
import sympy

from dqverify.numeric import EXACT, DQMatrix
from dqverify.numeric.axyb import (
    brute_force_matrix,
    coefficient_matrix,
    general_solution,
    hermitian_basis_matrix,
    rhs_vector,
    solve_axyb,
    solve_axyb_hermitian,
    unknowns_from_vector,
)
from dqverify.proofs.authoring import (
    Check, Claim, SymbolicCase, Verdict, axyb_ground_truth, fraction_rows, hermitian_ground_truth, reduction_check,
    sampled_check, size_grid,
)
from dqverify.symbolic import (
    H1,
    H2,
    H_D,
)
from dqverify.symbolic import DualQuaternionMatrix as SDQ
from dqverify.symbolic import reduction as reductions
from dqverify.symbolic import (
    antisymmetric_tilde,
    generic_antisymmetric,
    generic_symmetric,
    hermitian_hat,
    stacked_unknowns,
    symmetric_tilde,
    theorem_35_matrices,
    theorem_36_matrices,
    vec_r,
)

from .instances import (
    axyb_instance,
    axyb_instance_of_kind,
    from_sympy,
    hermitian_instance,
    instance_record,
    sym,
    to_symbolic,
)

__all__ = ['claims']

# --- Problems 1.1 and 1.2 --------------------------------------------------------------------

def _problem11_sample(rng, tally):
    A, B, C = axyb_instance_of_kind(rng, tally, tally.cycle(("consistent", "inconsistent")))
    truth = axyb_ground_truth(A, B, C)
    space = truth["space"]
    if not space.consistent:
        tally.add("S_D empty")
        return None
    tally.add("S_D nonempty")
    z_min = truth["minimal"]
    best = (z_min.T @ z_min)[0, 0]
    for _ in range(3):
        if space.dimension == 0:
            break
        t = EXACT.asarray(rng.integers(-2, 3, size=(space.dimension, 1)).astype(object))
        other = space.particular + space.null_basis @ t
        value = (other.T @ other)[0, 0]
        if value < best or (value == best and not (other == z_min).all()):
            return {"part": "the minimal F^R-norm element of S_D is unique", **instance_record(A, B, C)}
    (m, n), p = A.shape, B.shape[1]
    X, Y = unknowns_from_vector(z_min, n, p, m, EXACT)
    if not (A @ X - Y @ B).exactly_equals(C):
        return {"part": "the minimal element solves AX - YB = C", **instance_record(A, B, C)}
    return None


def _problem12_sample(rng, tally):
    A, B, C = hermitian_instance(rng, tally)
    truth = hermitian_ground_truth(A, B, C)
    if not truth["space"].consistent:
        tally.add("S_DH empty")
        return None
    tally.add("S_DH nonempty")
    n = A.shape[0]
    X, Y = unknowns_from_vector(truth["minimal"], n, n, n, EXACT)
    if not (X.H.exactly_equals(X) and Y.H.exactly_equals(Y) and (A @ X - Y @ B).exactly_equals(C)):
        return {"part": "the F^R-minimal Hermitian pair solves the equation", **instance_record(A, B, C)}
    return None


def _problems() -> list[Claim]:
    return [
        Claim(id="axyb:prob1.1", title="Problem 1.1: the minimal F^R-norm solution of AX - YB = C",
              statement=r"For $A\in\mathbb{DQ}^{m\times n}$, $B\in\mathbb{DQ}^{n\times p}$, $C\in\mathbb{DQ}^{m\times p}$, "
                        r"$S_D=\{(X,Y): X\in\mathbb{DQ}^{n\times p}, Y\in\mathbb{DQ}^{m\times n}, AX-YB=C\}$; find "
                        r"$(X_D,Y_D)\in S_D$ of least $\|(X;Y)\|_{F^R}$.",
              expected=Verdict.CONFIRMED,
              reading="Decided as well-posedness: the printed sizes conform, and whenever S_D is nonempty its "
                      "minimal F^R-norm element exists, is unique and solves the equation (brute force over Q).",
              checks=(Check("well-posed: unique minimal element of S_D", "exact",
                            sampled_check(_problem11_sample, 40, 10, "exact", "axyb:prob1.1",
                                          "m, n, p in 1..3, A/B rank-deficient half the time, C = AX0 - Y0B or random",
                                          required_kinds=("S_D nonempty", "S_D empty"))),)),
        Claim(id="axyb:prob1.2", title="Problem 1.2: the minimal F^R-norm Hermitian solution",
              statement=r"For $A,B,C\in\mathbb{DQ}^{n\times n}$, $S_{DH}=\{(X,Y)\ \text{Hermitian}: AX-YB=C\}$; find its "
                        r"element of least $\|(X;Y)\|_{F^R}$.",
              expected=Verdict.CONFIRMED,
              reading="Decided as well-posedness, as for Problem 1.1, over the Hermitian subspace.",
              checks=(Check("well-posed over Hermitian pairs", "exact",
                            sampled_check(_problem12_sample, 30, 8, "exact", "axyb:prob1.2",
                                          "n in 1..2, rank-deficient half the time, consistent half the time",
                                          required_kinds=("S_DH nonempty", "S_DH empty"))),)),
    ]


# --- Definition 3.1, Lemma 3.2, Definition 3.3, Theorem 3.4 -----------------------------------

_N_GRID = [(1,), (2,), (3,), (4,)]
_N_QUICK = [(1,), (2,), (3,)]


def _build_def31(sizes):
    (n,) = sizes
    sides = []
    for kind, H, make, tilde in (("symmetric", H1(n), generic_symmetric, symmetric_tilde),
                                 ("antisymmetric", H2(n), generic_antisymmetric, antisymmetric_tilde)):
        S = make("s", n)
        sides.append((f"{kind}: V_r(sum x_i e_i) = H x", vec_r(S), H * tilde(S)))
        rank = H.rank()
        sides.append((f"{kind}: H has full column rank (X~ is unique)", sympy.Matrix([[rank]]),
                      sympy.Matrix([[H.shape[1]]])))
    return SymbolicCase({}, sides)


def _build_lem32(sizes):
    (n,) = sizes
    S, Q = generic_symmetric("x1", n), generic_antisymmetric("x2", n)
    return SymbolicCase({}, [("V_r(X1) = H1 X1~", vec_r(S), H1(n) * symmetric_tilde(S)),
                             ("V_r(X2) = H2 X2~", vec_r(Q), H2(n) * antisymmetric_tilde(Q))])


def _build_def33(sizes):
    (n,) = sizes
    X = SDQ.generic("X", n, n)
    return SymbolicCase({"X": X}, [("V_r(psi^c(X)) = psi^c(V_r(X))", vec_r(X.psi_c()), X.V_r().psi_c())])


def _build_thm34(sizes):
    (n,) = sizes
    X = SDQ.generic_hermitian("h", n)
    return SymbolicCase({"X": X}, [("psi^c(V_r(X)) = H_D X^", X.V_r().psi_c(), H_D(n) * hermitian_hat(X))])


def _hd_cross_sample(rng, tally):
    n = int(rng.integers(1, 5))
    tally.add(f"n={n}")
    if not (from_sympy(H_D(n)) == hermitian_basis_matrix(n)).all():
        return {"part": "symbolic H_D (from H1, H2) differs from the numeric one (from the map)", "n": n}
    return None


def _representations() -> list[Claim]:
    return [
        Claim(id="axyb:def3.1", title="Definition 3.1: the H-representation of a real matrix subspace",
              statement=r"For a subspace with basis $e_1,\dots,e_p$ and $H=[V_r(e_1),\dots,V_r(e_p)]$: "
                        r"$V_r(X)=H\widetilde X$ with $\widetilde X=[x_1,\dots,x_p]^T$.",
              expected=Verdict.PROVED,
              reading="Checked for the two subspaces the paper uses (symmetric and antisymmetric n x n), with the "
                      "bases of Lemma 3.2: the representation holds and H has full column rank, so X~ is unique.",
              checks=(reduction_check("representation and uniqueness for every n, by the order types of the indices",
                                      "Each coefficient of V_r(X) - H X~ and of L H - I compares at most four indices; "
                                      "all their order types are checked (L selects the rows of the pairs u <= v).",
                                      lambda S: reductions.h_representation(uniqueness=True)),
                      sym("representation and uniqueness", "generic symmetric/antisymmetric matrices; the grid proof, "
                          "kept as independent evidence", _build_def31, _N_GRID, _N_QUICK, "n", role="corroborate"))),
        Claim(id="axyb:lem3.2", title="Lemma 3.2: H1 and H2 for symmetric and antisymmetric matrices",
              statement=r"$V_r(X_1)=H_1\widetilde{X_1}$ for $X_1\in\mathbb{R}^{n\times n}_S$ and "
                        r"$V_r(X_2)=H_2\widetilde{X_2}$ for $X_2\in\mathbb{R}^{n\times n}_A$.",
              expected=Verdict.PROVED,
              reading="The OCR prints V_r(O_12) in H2; read as V_r(Q_12), the antisymmetric basis defined next.",
              uses=("axyb:def3.1",),
              checks=(reduction_check("both representations for every n, by the order types of the indices",
                                      "Row (i, j) of H X~ against entry (i, j) of X: one constant identity per order "
                                      "type of (i, j, u, v).", lambda S: reductions.h_representation()),
                      sym("both representations", "generic symmetric X1 and antisymmetric X2; the grid proof, kept as "
                          "independent evidence", _build_lem32, _N_GRID, _N_QUICK, "n", role="corroborate"))),
        Claim(id="axyb:def3.3", title="Definition 3.3: the GH-representation",
              statement=r"$V_r\big([(X_1)_{st};\dots;(X_4)_I]\big)=H_D\widehat X$ with "
                        r"$H_D=\mathrm{diag}(H_{(X_1)_{st}},\dots,H_{(X_4)_I})$.",
              expected=Verdict.PROVED,
              reading="The definition is consistent with its use in Theorem 3.4 because V_r of the 8n x n stack "
                      "of components equals psi^c(V_r(X)); that identity is what is checked (generic X).",
              uses=("axyb:def2.1", "axyb:def2.6"),
              checks=(reduction_check("V_r of the stack is psi^c of V_r, every size",
                                      "psi^c(X) = sum_c e_c (x) X_c and V_r(e_c (x) X_c) = e_c (x) V_r(X_c).",
                                      reductions.definition_33),
                      sym("V_r of the stack is psi^c of V_r", "generic X; the grid proof, kept as independent evidence",
                          _build_def33, _N_QUICK, [(1,), (2,)], "n", role="corroborate"))),
        Claim(id="axyb:thm3.4", title="Theorem 3.4: GH-representation of a dual quaternion Hermitian matrix",
              statement=r"For $X\in\mathbb{DQ}^{n\times n}_H$: $\psi^c(V_r(X))=\mathcal H_D\widehat X$, "
                        r"$\mathcal H_D=\mathrm{diag}(H_1,H_2,H_2,H_2,H_1,H_2,H_2,H_2)$.",
              expected=Verdict.PROVED,
              reading="The OCR garbles both the left column (it repeats V_r(X_2)_I) and the block column of "
                      "H_D (it shows H1, H2, H2, H2, H2, H3, H4, H2, ...). Read as: real parts symmetric (H1), "
                      "i, j, k parts antisymmetric (H2), for the standard and the dual part alike.",
              uses=("axyb:lem3.2", "axyb:def3.3"),
              checks=(reduction_check("representation for every n, by the conjugation signs and the order types",
                                      "X^H = X gives X_c^T = s_c X_c with conj(u_c) = s_c u_c; block c of H_D must be H1 "
                                      "exactly when s_c = +1, and Lemma 3.2 holds for every n.", reductions.theorem_34),
                      sym("representation of generic Hermitian X", "generic Hermitian X; the grid proof, kept as "
                          "independent evidence", _build_thm34, _N_QUICK, [(1,), (2,)], "n", role="corroborate"),
                      Check("symbolic H_D equals the numeric H_D built from the map", "exact",
                            sampled_check(_hd_cross_sample, 8, 3, "exact", "axyb:thm3.4/cross", "n in 1..4"),
                            role="corroborate"))),
    ]


# --- Theorem 3.5 ----------------------------------------------------------------------------

def _build_thm35(form):
    def build(sizes):
        m, n, p = sizes
        A, B = SDQ.generic("A", m, n), SDQ.generic("B", n, p)
        X, Y = SDQ.generic("X", n, p), SDQ.generic("Y", m, n)
        U, V = theorem_35_matrices(A, B, form)
        return SymbolicCase({"A": A, "B": B, "X": X, "Y": Y}, [
            (f"[U V] (psi^c V_r X; psi^c V_r Y) = psi^c(V_r(AX - YB)) [{form} N1, N2]",
             sympy.Matrix.hstack(U, V) * stacked_unknowns(X, Y), (A @ X - Y @ B).V_r().psi_c())])
    return build


def printed_formula_7_sample(rng, tally):
    """Printed (7) on a consistent instance must give a solution."""
    A, B, _ = axyb_instance(rng, tally)
    (m, n), p = A.shape, B.shape[1]
    C = A @ DQMatrix.random_integer(n, p, rng) - DQMatrix.random_integer(m, n, rng) @ B
    tally.add("consistent")
    solution = solve_axyb(A, B, C, form="printed")
    if not (A @ solution.X - solution.Y @ B).exactly_equals(C):
        return {"part": "(7) with the printed N1, N2 does not solve a consistent equation",
                **instance_record(A, B, C), "X_D": solution.X.to_rows(), "Y_D": solution.Y.to_rows(),
                "residual_FR_squared": str(solution.residual)}
    return None


def _matrix_vs_map_sample(rng, tally):
    A, B, _ = axyb_instance(rng, tally)
    if not (coefficient_matrix(A, B, "corrected") == brute_force_matrix(A, B)).all():
        return {"part": "corrected [U V] differs from the matrix of the map", **instance_record(A, B, A)}
    return None


def _thm35_corrected_sample(rng, tally):
    A, B, C = axyb_instance_of_kind(rng, tally, tally.cycle(("consistent", "inconsistent")))
    truth = axyb_ground_truth(A, B, C)
    M = coefficient_matrix(A, B, "corrected")
    c = rhs_vector(C)
    P = EXACT.pinv(M)
    record = instance_record(A, B, C)
    test5 = bool((EXACT.matmul(EXACT.matmul(M, P) - EXACT.identity(M.shape[0]), c) == 0).all())
    tally.add("consistent" if truth["space"].consistent else "inconsistent")
    if test5 != truth["space"].consistent:
        return {"part": "(5) decides solvability", **record, "test (5)": test5}
    projector = EXACT.identity(M.shape[1]) - EXACT.matmul(P, M)
    if EXACT.rank(projector) != truth["space"].dimension:
        return {"part": "(6) reaches the whole solution set (dimension)", **record}
    if truth["space"].consistent:
        for _ in range(2):
            y = EXACT.asarray(rng.integers(-3, 4, size=(M.shape[1], 1)).astype(object))
            X, Y = general_solution(A, B, C, y)
            if not (A @ X - Y @ B).exactly_equals(C):
                return {"part": "(6) members solve the equation", **record, "y": fraction_rows(y)}
        if not (EXACT.matmul(P, c) == truth["minimal"]).all():
            return {"part": "(7) is the minimal F^R-norm solution", **record}
    return None


def _thm35() -> list[Claim]:
    statement = (r"With $U=\psi(A\otimes I_p)$, $V=-N_1\psi(I_m\otimes B^H)N_2$, $N_1=\mathrm{diag}[I_{mp},-I_{mp},"
                 r"\dots,-I_{mp}]$ (one $+$, seven $-$), $N_2=\mathrm{diag}[I_{mn},-I_{mn},\dots]$: (1) is solvable iff "
                 r"(5) $([U\,V][U\,V]^\dagger-I)\psi^c(V_r(C))=0$; $S_D$ is (6); the minimal $F^R$-norm solution is (7).")
    full, quick = size_grid((1, 2, 3), 3), size_grid((1, 2), 3)
    return [
        Claim(id="axyb:thm3.5", title="Theorem 3.5: solvability, general and minimal-norm solution of AX - YB = C",
              statement=statement, expected=Verdict.REFUTED,
              reading="N1 is printed as diag[I, -I, -I, -I, -I, -I, -I, -I]. The OCR shows N2 with seven blocks "
                      "diag[I, -I x 6]; the only conformable reading is eight blocks with the same pattern as N1, "
                      "which is what is checked. U, V and [U V] are built by symbolic/axyb.py.",
              uses=("axyb:thm2.2", "axyb:lem2.7", "axyb:lem2.8", "axyb:lem2.9"),
              checks=(sym("the printed [U V] represents the equation", "generic A, B, X, Y", _build_thm35("printed"),
                           full, quick, "m, n, p"),
                      reduction_check("the printed [U V] represents the equation, every size",
                                      "U psi^c(V_r X) and V psi^c(V_r Y) against psi^c(V_r(AX - YB)), word by word: "
                                      "128 identities among 8x1 columns; the printed N1 breaks some of them.",
                                      lambda S: reductions.theorem_35(S, "printed")),
                      Check("printed (7) solves consistent equations", "exact",
                            sampled_check(printed_formula_7_sample, 20, 5, "exact", "axyb:thm3.5/printed-7",
                                          "m, n, p in 1..3, C = AX0 - Y0B"), role="decide"))),
        Claim(id="axyb:thm3.5/corrected", title="Theorem 3.5, corrected: N1 and N2 are the conjugation sign matrices",
              statement=r"As Theorem 3.5 with $N_1=\mathrm{diag}[I,-I,-I,-I,I,-I,-I,-I]\otimes I_{mp}$ and "
                        r"$N_2=\mathrm{diag}[I,-I,-I,-I,I,-I,-I,-I]\otimes I_{mn}$ (so that "
                        r"$\psi^c(\overline Z)=N\psi^c(Z)$): (5), (6) and (7) hold.",
              form="corrected", expected=Verdict.CONFIRMED, uses=("axyb:thm2.2", "axyb:lem2.7", "axyb:lem2.8",
                                                                  "axyb:lem2.9"),
              checks=(reduction_check("the corrected [U V] represents the equation, every size",
                                      "U psi^c(V_r X) and V psi^c(V_r Y) against psi^c(V_r(AX - YB)), word by word: "
                                      "E_c e_d = T_cd and N E_c N e_d s_c = T_dc (128 identities among 8x1 columns).",
                                      lambda S: reductions.theorem_35(S, "corrected")),
                      sym("the corrected [U V] represents the equation", "generic A, B, X, Y; the grid proof, kept as "
                          "independent evidence", _build_thm35("corrected"), full, quick, "m, n, p", role="corroborate"),
                      Check("corrected [U V] equals the matrix of the map (X, Y) -> psi^c(V_r(AX - YB))", "exact",
                            sampled_check(_matrix_vs_map_sample, 20, 5, "exact", "axyb:thm3.5/map",
                                          "m, n, p in 1..3, numeric engine"), role="corroborate"),
                      Check("(5), (6), (7) against brute force", "exact",
                            sampled_check(_thm35_corrected_sample, 40, 10, "exact", "axyb:thm3.5/corrected",
                                          "m, n, p in 1..3, rank-deficient half the time; ground truth from the RREF "
                                          "of the map's matrix",
                                          required_kinds=("consistent", "inconsistent", "rank deficient"))))),
    ]


# --- Theorem 3.6 ----------------------------------------------------------------------------

def _printed_36_system(A, B):
    UH, VH = theorem_36_matrices(to_symbolic(A), to_symbolic(B))
    return from_sympy(sympy.Matrix.hstack(UH, VH))


def _thm36_9_sample(rng, tally):
    A, B, C = hermitian_instance(rng, tally)
    M = _printed_36_system(A, B)
    c = rhs_vector(C)
    test9 = bool((EXACT.matmul(EXACT.matmul(M, EXACT.pinv(M)) - EXACT.identity(M.shape[0]), c) == 0).all())
    truth = hermitian_ground_truth(A, B, C)
    tally.add("Hermitian-consistent" if truth["space"].consistent else "Hermitian-inconsistent")
    if test9 != truth["space"].consistent:
        return {"part": "(9) decides Hermitian solvability", **instance_record(A, B, C), "test (9)": test9}
    return None


def _thm36_10_shapes(context):
    from dqverify.proofs.authoring import CheckResult

    for n in (1, 2, 3):
        A, B = SDQ.generic("A", n, n), SDQ.generic("B", n, n)
        UH, VH = theorem_36_matrices(A, B)
        columns = UH.shape[1] + VH.shape[1]
        if columns != 16 * n * n:
            counter = {"n": n, "printed identity": f"I_(16n^2) = I_{16 * n * n}",
                       "[UH_D VH_D]^+ [UH_D VH_D] shape": [columns, columns],
                       "unknowns (X^, Y^)": columns, "formula": "8n^2 - 4n"}
            return CheckResult("refuted", "n = 1, 2, 3 (shapes of the printed matrices)", "symbolic", {}, counter, n,
                               f"(10) is not conformable: I_{16 * n * n} minus a {columns} x {columns} matrix")
    return CheckResult("proved", "n = 1, 2, 3", "symbolic", {}, None, 3)


def thm36_11_witness(context):
    """A constructed instance on which (11) is not F^R-minimal, whatever the seed.

    A = [[1, 1], [0, 0]], B = 0, C = [[1, 0], [0, 0]] (real): AX = C fixes the first row sums of the
    real part, x11 + x21 = 1 and x12 + x22 = 0, and X Hermitian makes x21 = x12 = t.  The F^R-norm
    of X is (1 - t)^2 + 2 t^2 + t^2 (the off-diagonal coordinate counts twice), least at t = 1/4;
    the Euclidean norm of the coordinates (1 - t, t, -t) that (11) minimizes is least at t = 1/3.
    """
    from dqverify.proofs.authoring import CheckResult

    def real(rows):
        return DQMatrix.from_rows([[[v, 0, 0, 0, 0, 0, 0, 0] for v in row] for row in rows])
    A, B, C = real([[1, 1], [0, 0]]), real([[0, 0], [0, 0]]), real([[1, 0], [0, 0]])
    M = _printed_36_system(A, B)
    coords = EXACT.pinv(M) @ rhs_vector(C)
    k = M.shape[1] // 2
    from dqverify.numeric.axyb import hermitian_from_coordinates

    X = hermitian_from_coordinates(coords[:k], 2, EXACT)
    Y = hermitian_from_coordinates(coords[k:], 2, EXACT)
    truth = hermitian_ground_truth(A, B, C)
    best = (truth["minimal"].T @ truth["minimal"])[0, 0]
    printed = X.norm_squared() + Y.norm_squared()
    scope = "one constructed instance (n = 2, A = [[1, 1], [0, 0]], B = 0, C = [[1, 0], [0, 0]]), exact"
    evidence = {"||(X;Y)||_FR^2 from (11)": str(printed), "minimal ||(X;Y)||_FR^2 (brute force)": str(best)}
    if printed > best and (A @ X - Y @ B).exactly_equals(C):
        counter = {"part": "(11) is not the minimal F^R-norm Hermitian solution", **instance_record(A, B, C),
                   "printed (11) X": X.to_rows(), "printed (11) Y": Y.to_rows(), **evidence}
        return CheckResult("refuted", scope, "exact", evidence, counter, 1,
                           "(11) solves the equation but not with the least F^R-norm (constructed instance)")
    return CheckResult("confirmed", scope, "exact", evidence, None, 1)


def thm36_11_sample(rng, tally):
    """Printed (11) against the brute-force minimal F^R-norm Hermitian pair, consistent rank-deficient n = 2."""
    A, B, C = hermitian_instance(rng, tally, consistent=True, deficient=True, max_size=2)
    if A.shape[0] < 2:
        return None
    M = _printed_36_system(A, B)
    coords = EXACT.pinv(M) @ rhs_vector(C)
    k = M.shape[1] // 2
    from dqverify.numeric.axyb import hermitian_from_coordinates

    X = hermitian_from_coordinates(coords[:k], 2, EXACT)
    Y = hermitian_from_coordinates(coords[k:], 2, EXACT)
    truth = hermitian_ground_truth(A, B, C)
    tally.add("consistent, n = 2")
    best = (truth["minimal"].T @ truth["minimal"])[0, 0]
    printed = X.norm_squared() + Y.norm_squared()
    if printed > best:
        return {"part": "(11) is not the minimal F^R-norm Hermitian solution", **instance_record(A, B, C),
                "printed (11) X": X.to_rows(), "printed (11) Y": Y.to_rows(),
                "||(X;Y)||_FR^2 from (11)": str(printed), "minimal ||(X;Y)||_FR^2 (brute force)": str(best)}
    return None


def _thm36_corrected_sample(rng, tally):
    A, B, C = hermitian_instance(rng, tally)
    n = A.shape[0]
    truth = hermitian_ground_truth(A, B, C)
    solution = solve_axyb_hermitian(A, B, C, "corrected")
    tally.add("Hermitian-consistent" if truth["space"].consistent else "Hermitian-inconsistent")
    record = instance_record(A, B, C)
    if solution.consistent != truth["space"].consistent:
        return {"part": "(9) decides Hermitian solvability", **record}
    z = np.vstack([solution.X.vec_rows().psi_c(), solution.Y.vec_rows().psi_c()])
    if not (z == truth["minimal"]).all():
        return {"part": "(11, corrected) is the minimal F^R-norm Hermitian (least-squares) solution", **record}
    # (10, corrected): members with y in R^(8n^2 - 4n) are Hermitian solutions, and reach all of them
    M = _printed_36_system(A, B)
    P = EXACT.pinv(M)
    projector = EXACT.identity(M.shape[1]) - EXACT.matmul(P, M)
    if EXACT.rank(projector) != truth["space"].dimension:
        return {"part": "(10, corrected) reaches the whole Hermitian solution set (dimension)", **record}
    if truth["space"].consistent:
        from dqverify.numeric.axyb import hermitian_from_coordinates

        y = EXACT.asarray(rng.integers(-3, 4, size=(M.shape[1], 1)).astype(object))
        coords = EXACT.matmul(P, rhs_vector(C)) + EXACT.matmul(projector, y)
        k = M.shape[1] // 2
        X = hermitian_from_coordinates(coords[:k], n, EXACT)
        Y = hermitian_from_coordinates(coords[k:], n, EXACT)
        if not (A @ X - Y @ B).exactly_equals(C):
            return {"part": "(10, corrected) members solve the equation", **record}
    return None


def _thm36() -> list[Claim]:
    hyp = ("A, B, C in DQ^{n x n}", "X, Y Hermitian")
    uses = ("axyb:thm3.4", "axyb:thm3.5/corrected", "axyb:lem2.9")
    reading = "V = -N3 psi(I_n (x) B^H) N3 with N3 = diag[I, -I, -I, -I, I, -I, -I, -I] as printed (this N3 is " \
              "the conjugation sign matrix, so Theorem 3.6 does not inherit the N1 error of Theorem 3.5)."
    return [
        Claim(id="axyb:thm3.6/(9)", title="Theorem 3.6 (9): the Hermitian solvability test",
              statement=r"(1) has a Hermitian solution iff $([U\mathcal H_D\ V\mathcal H_D][U\mathcal H_D\ V\mathcal H_D]"
                        r"^\dagger-I_{8n^2})\psi^c(V_r(C))=0$.", expected=Verdict.CONFIRMED, hypotheses=hyp,
              uses=uses, reading=reading,
              checks=(Check("(9) against brute force", "exact",
                            sampled_check(_thm36_9_sample, 30, 8, "exact", "axyb:thm3.6/(9)",
                                          "n in 1..2, rank-deficient half the time, C consistent or random",
                                          required_kinds=("Hermitian-consistent", "Hermitian-inconsistent"))),)),
        Claim(id="axyb:thm3.6/(10)", title="Theorem 3.6 (10): the Hermitian solution set",
              statement=r"$(\widehat X;\widehat Y)=[U\mathcal H_D\ V\mathcal H_D]^\dagger\psi^c(V_r(C))+(I_{16n^2}-"
                        r"[\cdot]^\dagger[\cdot])y$, $y\in\mathbb R^{16n^2}$.", expected=Verdict.REFUTED,
              hypotheses=hyp, uses=uses, reading=reading,
              checks=(Check("(10) is conformable", "symbolic", _thm36_10_shapes,
                            "Shapes of the printed matrices against the printed I_(16n^2)."),)),
        Claim(id="axyb:thm3.6/(11)", title="Theorem 3.6 (11): the minimal F^R-norm Hermitian solution",
              statement=r"$(\widehat{X_D};\widehat{Y_D})=[U\mathcal H_D\ V\mathcal H_D]^\dagger\psi^c(V_r(C))$ is the "
                        r"minimal $F^R$-norm Hermitian solution.", expected=Verdict.REFUTED, hypotheses=hyp,
              uses=uses, reading=reading,
              checks=(Check("(11) against the brute-force minimal F^R-norm Hermitian pair", "exact",
                            sampled_check(thm36_11_sample, 12, 4, "exact", "axyb:thm3.6/(11)",
                                          "n = 2, A (and sometimes B) rank-deficient, C = AX0 - Y0B with Hermitian "
                                          "X0, Y0")),
                      Check("(11) on a constructed instance", "exact", thm36_11_witness,
                            "A counterexample that needs no lucky draw: the off-diagonal coordinate counts twice.")),),
        Claim(id="axyb:thm3.6", title="Theorem 3.6: Hermitian solutions of AX - YB = C",
              statement=r"(9), (10) and (11) with $U=\psi(A\otimes I_n)$, $V=-N_3\psi(I_n\otimes B^H)N_3$.",
              expected=Verdict.REFUTED, hypotheses=hyp, uses=uses, reading=reading,
              parts=("axyb:thm3.6/(9)", "axyb:thm3.6/(10)", "axyb:thm3.6/(11)")),
        Claim(id="axyb:thm3.6/corrected", title="Theorem 3.6, corrected: (10) with I_(8n^2-4n), (11) minimizing the F^R-norm",
              statement=r"(10) holds with $I_{8n^2-4n}$ and $y\in\mathbb R^{8n^2-4n}$; the minimal $F^R$-norm "
                        r"Hermitian (least-squares) solution is $z=(M P)^\dagger\psi^c(V_r(C))$, $M=[U\ V]$, "
                        r"$P=\mathrm{diag}(\Pi,\Pi)$, $\Pi=\mathcal H_D(\mathcal H_D^T\mathcal H_D)^{-1}\mathcal H_D^T$.",
              form="corrected", expected=Verdict.CONFIRMED, hypotheses=hyp, uses=uses,
              checks=(Check("(9), (10'), (11') against brute force", "exact",
                            sampled_check(_thm36_corrected_sample, 30, 8, "exact", "axyb:thm3.6/corrected",
                                          "n in 1..2, rank-deficient half the time, consistent or random C",
                                          required_kinds=("Hermitian-consistent", "Hermitian-inconsistent",
                                                          "rank deficient"))),)),
    ]




def claims() -> list[Claim]:
    return [*_problems(), *_representations(), *_thm35(), *_thm36()]
