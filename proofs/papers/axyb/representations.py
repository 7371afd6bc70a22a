"""Paper axyb: Y. Zhang, Y. Li, R. Tao, T. Wang, "Solving dual quaternion matrix equation
AX - YB = C", Filomat (2025) (``../shared/papers/000_012be04306e63811.txt``).

Section 2 is decided here: for every size, by reduction to the structure constants
(:mod:`dqverify.symbolic.reduction`, each check names the standard lemma it assumes), with
the symbolic proofs over size grids (each check states its grid) and exact seeded random
integer instances of the independent numeric implementation as corroborating evidence.
Where no finite reduction exists the grid check decides, and its scope says so.
Sections 1 and 3 are in :mod:`.theorems`, Section 4 in
:mod:`.algorithms` and :mod:`.examples`.
"""
from __future__ import annotations

import sympy

from dqverify.numeric import EXACT, DQMatrix
from dqverify.proofs.authoring import (
    Check, Claim, SymbolicCase, Tally, Verdict, fraction_rows, grid_only, reduction_check, sampled_check, size_grid,
    symbolic_identity_check,
)
from dqverify.symbolic import DualQuaternionMatrix as SDQ
from dqverify.symbolic import QuaternionMatrix as SQ
from dqverify.symbolic import hamilton_product
from dqverify.symbolic import reduction as reductions

__all__ = ['claims']

FULL = (1, 2, 3)
QUICK = (1, 2)


def _grid(arity: int) -> tuple[list, list]:
    return size_grid(FULL, arity), size_grid(QUICK, arity)


def _symbolic(name: str, description: str, build, arity: int, size_names: str, role: str = "decide",
              no_reduction: str = "", full: list | None = None) -> Check:
    """A grid check; ``no_reduction`` gives the reason no finite reduction exists (said in its scope)."""
    grid, quick = _grid(arity)
    full = grid if full is None else full
    run = symbolic_identity_check(build, full, quick, size_names, name)
    return Check(name, "symbolic", grid_only(run, no_reduction) if no_reduction else run, description, role)


def _reduction(name: str, description: str, build) -> Check:
    """The deciding check for every size: ``build(structure)`` is a reduction of :mod:`dqverify.symbolic.reduction`."""
    return reduction_check(name, description, build)


_GRID = "the grid proof, kept as independent evidence"


# --- Definition 2.1 -------------------------------------------------------------------------

def _build_left_regular(_sizes):
    """The printed 4 x 4 pattern is the matrix of p -> q p in the basis (1, i, j, k)."""
    q = SQ.generic("q", 1, 1)
    block = q.real_representation()
    q_parts = tuple(c[0, 0] for c in q.components)
    columns = []
    for unit in range(4):
        basis = [0, 0, 0, 0]
        basis[unit] = 1
        columns.append(list(hamilton_product(q_parts, tuple(basis))))
    left_regular = sympy.ImmutableMatrix(4, 4, lambda r, s: columns[s][r])
    return SymbolicCase({"q": q}, [("printed block of psi == left multiplication by q", block, left_regular)])


def _build_psi_c_block(sizes):
    m, n = sizes
    X = SDQ.generic("X", m, n)
    first_block_column = X.psi()[:, :n]
    return SymbolicCase({"X": X}, [("psi^c(X) == first column block of psi(X)", X.psi_c(), first_block_column)])


def _def21() -> Claim:
    return Claim(
        id="axyb:def2.1",
        title="Definition 2.1: the real representation psi and its first column block psi^c",
        statement=r"$\psi(X) = \begin{bmatrix} R(X_{st}) & O \\ R(X_I) & R(X_{st}) \end{bmatrix}$ with "
                  r"$R(P) = \begin{bmatrix} P_1 & -P_2 & -P_3 & -P_4 \\ P_2 & P_1 & -P_4 & P_3 \\ "
                  r"P_3 & P_4 & P_1 & -P_2 \\ P_4 & -P_3 & P_2 & P_1 \end{bmatrix}$, and $\psi^c(X)$ "
                  r"is the first column block of $\psi(X)$.",
        expected=Verdict.PROVED,
        reading="The OCR prints psi^c with a brace; read as the 8m x n column of the eight components.",
        checks=(
            _symbolic("printed pattern is the left-regular representation",
                      "The printed 4x4 block pattern equals the matrix of p -> qp (Hamilton product written out).",
                      _build_left_regular, 0, "none"),
            _reduction("psi^c is the first column block, every size",
                       "psi(X) = sum_c E_c (x) X_c, so its first block column is sum_c (E_c e_1) (x) X_c: "
                       "E_c e_1 = e_c for the 8 units.", reductions.definition_21),
            _symbolic("psi^c is the first column block",
                      "psi^c(X) equals the first n columns of psi(X); " + _GRID, _build_psi_c_block, 2, "m, n",
                      role="corroborate"),
        ),
    )


# --- Theorem 2.2 ----------------------------------------------------------------------------

_LAMBDA = sympy.Symbol("lambda", real=True)


def _build_psi_sum(sizes):
    m, n = sizes
    X, Y = SDQ.generic("X", m, n), SDQ.generic("Y", m, n)
    return SymbolicCase({"X": X, "Y": Y}, [("psi(X+Y) = psi(X)+psi(Y)", (X + Y).psi(), X.psi() + Y.psi())])


def _build_psi_scale(sizes):
    m, n = sizes
    X = SDQ.generic("X", m, n)
    return SymbolicCase({"X": X}, [("psi(lambda X) = lambda psi(X)", X.scale(_LAMBDA).psi(), _LAMBDA * X.psi())])


def _build_psi_product(sizes):
    m, n, p = sizes
    X, Z = SDQ.generic("X", m, n), SDQ.generic("Z", n, p)
    return SymbolicCase({"X": X, "Z": Z}, [("psi(XZ) = psi(X)psi(Z)", (X @ Z).psi(), X.psi() * Z.psi())])


def _build_psic_sum(sizes):
    m, n = sizes
    X, Y = SDQ.generic("X", m, n), SDQ.generic("Y", m, n)
    return SymbolicCase({"X": X, "Y": Y}, [("psi^c(X+Y) = psi^c(X)+psi^c(Y)", (X + Y).psi_c(), X.psi_c() + Y.psi_c())])


def _build_psic_scale(sizes):
    m, n = sizes
    X = SDQ.generic("X", m, n)
    return SymbolicCase({"X": X}, [("psi^c(lambda X) = lambda psi^c(X)", X.scale(_LAMBDA).psi_c(), _LAMBDA * X.psi_c())])


def _build_psic_product(sizes):
    m, n, p = sizes
    X, Z = SDQ.generic("X", m, n), SDQ.generic("Z", n, p)
    return SymbolicCase({"X": X, "Z": Z}, [("psi^c(XZ) = psi(X)psi^c(Z)", (X @ Z).psi_c(), X.psi() * Z.psi_c())])


def _numeric_psi_sample(rng, tally: Tally):
    """Independent implementation (numeric, table-driven product), exact tier, sizes 1..5."""
    m, n, p = (int(v) for v in rng.integers(1, 6, size=3))
    tally.add("sizes up to 5")
    X, Y = DQMatrix.random_integer(m, n, rng), DQMatrix.random_integer(m, n, rng)
    Z = DQMatrix.random_integer(n, p, rng)
    lam = int(rng.integers(-5, 6))
    identities = {
        "psi(X+Y)": ((X + Y).psi(), X.psi() + Y.psi()),
        "psi(lambda X)": (X.scale(lam).psi(), X.psi() * EXACT.scalar(lam)),
        "psi(XZ)": ((X @ Z).psi(), X.psi() @ Z.psi()),
        "psi^c(X+Y)": ((X + Y).psi_c(), X.psi_c() + Y.psi_c()),
        "psi^c(lambda X)": (X.scale(lam).psi_c(), X.psi_c() * EXACT.scalar(lam)),
        "psi^c(XZ)": ((X @ Z).psi_c(), X.psi() @ Z.psi_c()),
    }
    for name, (lhs, rhs) in identities.items():
        if not (lhs == rhs).all():
            return {"identity": name, "sizes": [m, n, p], "lambda": lam,
                    "X": fraction_rows(X.psi_c()), "Y": fraction_rows(Y.psi_c()), "Z": fraction_rows(Z.psi_c())}
    return None


def _thm22() -> Claim:
    return Claim(
        id="axyb:thm2.2",
        title="Theorem 2.2: psi and psi^c are linear and multiplicative",
        statement=r"For $X, Y \in \mathbb{DQ}^{m\times n}$, $Z \in \mathbb{DQ}^{n\times p}$, $\lambda\in\mathbb{R}$: "
                  r"(1) $\psi(X+Y)=\psi(X)+\psi(Y)$, $\psi(\lambda X)=\lambda\psi(X)$, $\psi(XZ)=\psi(X)\psi(Z)$; "
                  r"(2) $\psi^c(X+Y)=\psi^c(X)+\psi^c(Y)$, $\psi^c(\lambda X)=\lambda\psi^c(X)$, "
                  r"$\psi^c(XZ)=\psi(X)\psi^c(Z)$.",
        expected=Verdict.PROVED,
        hypotheses=("X, Y are m x n", "Z is n x p", "lambda is real"),
        uses=("axyb:def2.1",),
        checks=(
            _reduction("(1), (2) for every size, by the structure constants",
                       "psi(X) = sum_c E_c (x) X_c and XZ = sum_{c,d} (u_c u_d) X_c Z_d: the six identities reduce to "
                       "E_c E_d = sum_e T_cde E_e (64 among 8x8 matrices), E_c e_d = T_cd (64 columns) and linearity.",
                       reductions.theorem_22),
            _symbolic("(1) additivity of psi", "generic X, Y", _build_psi_sum, 2, "m, n", role="corroborate"),
            _symbolic("(1) homogeneity of psi", "generic X and a real symbol lambda", _build_psi_scale, 2, "m, n",
                      role="corroborate"),
            _symbolic("(1) multiplicativity of psi", "generic X, Z", _build_psi_product, 3, "m, n, p",
                      role="corroborate"),
            _symbolic("(2) additivity of psi^c", "generic X, Y", _build_psic_sum, 2, "m, n", role="corroborate"),
            _symbolic("(2) homogeneity of psi^c", "generic X, lambda", _build_psic_scale, 2, "m, n",
                      role="corroborate"),
            _symbolic("(2) psi^c(XZ) = psi(X) psi^c(Z)", "generic X, Z", _build_psic_product, 3, "m, n, p",
                      role="corroborate"),
            Check("all six identities, exact random instances", "exact",
                  sampled_check(_numeric_psi_sample, 40, 8, "exact", "axyb:thm2.2/exact",
                                "integer entries in [-3, 3], m, n, p uniform in 1..5, numeric engine"),
                  "Independent numeric implementation at sizes beyond the symbolic grid.", role="corroborate"),
        ),
    )


# --- Theorem 2.3 ----------------------------------------------------------------------------

def _build_norm(sizes):
    m, n = sizes
    X = SDQ.generic("X", m, n)
    column = X.psi_c()
    frobenius_squared = sum((v * v for v in column), sympy.S.Zero)
    return SymbolicCase({"X": X}, [("||X||_{F^R}^2 = ||psi^c(X)||_F^2", X.norm_FR_squared(), frobenius_squared)])


def _thm23() -> Claim:
    return Claim(
        id="axyb:thm2.3",
        title="Theorem 2.3: the F^R-norm equals the Frobenius norm of psi^c",
        statement=r"$\|X\|_{F^R} = \|\psi^c(X)\|_F$, where $\|X\|_{F^R} = \sqrt{\|X_{st}\|_F^2 + \|X_I\|_F^2}$.",
        expected=Verdict.PROVED,
        reading="Both sides are non-negative, so the check compares their squares; ||Q||_F^2 is computed as "
                "Re tr(Q Q^H) with the quaternion product, independently of the entries of psi^c.",
        uses=("axyb:def2.1",),
        checks=(_reduction("squared norms agree for every size",
                           "Re tr(Q Q^H) = sum_{c,d} Re(e_c conj(e_d)) tr(Q_c Q_d^T) against tr(psi^c(X)^T psi^c(X)) = "
                           "sum_{c,d} (e_c . e_d) tr(X_c^T X_d): one identity per pair {c, d}.", reductions.theorem_23),
                _symbolic("squared norms agree", "generic X; " + _GRID, _build_norm, 2, "m, n", role="corroborate")),
    )


# --- Definition 2.4 -------------------------------------------------------------------------

def _build_stp_reduces(sizes):
    m, n, q = sizes
    A, B = SDQ.generic("A", m, n), SDQ.generic("B", n, q)
    return SymbolicCase({"A": A, "B": B}, [
        ("left STP = product when n = p", A.stp_left(B), A @ B),
        ("right STP = product when n = p", A.stp_right(B), A @ B),
    ])


def _build_stp_kron(sizes):
    """The STPs against sympy's own Kronecker product on the components."""
    m, n, p = sizes
    q = 2
    A, B = SDQ.generic("A", m, n), SDQ.generic("B", p, q)
    t = sympy.ilcm(n, p)

    def kron_right(M, k):
        return SDQ.from_components(sympy.kronecker_product(c, sympy.eye(k)) for c in M.components)

    def kron_left(M, k):
        return SDQ.from_components(sympy.kronecker_product(sympy.eye(k), c) for c in M.components)

    return SymbolicCase({"A": A, "B": B}, [
        ("A |x B = (A (x) I_{t/n})(B (x) I_{t/p})", A.stp_left(B), kron_right(A, t // n) @ kron_right(B, t // p)),
        ("A x| B = (I_{t/n} (x) A)(I_{t/p} (x) B)", A.stp_right(B), kron_left(A, t // n) @ kron_left(B, t // p)),
    ])


def _def24() -> Claim:
    return Claim(
        id="axyb:def2.4",
        title="Definition 2.4: left and right semi-tensor products",
        statement=r"For $A\in\mathbb{DQ}^{m\times n}$, $B\in\mathbb{DQ}^{p\times q}$, $t=\mathrm{lcm}(n,p)$: "
                  r"$A\ltimes B=(A\otimes I_{t/n})(B\otimes I_{t/p})$, $A\rtimes B=(I_{t/n}\otimes A)(I_{t/p}\otimes B)$; "
                  r"if $n=p$ both reduce to the ordinary product.",
        expected=Verdict.PROVED,
        reading="The definition is checked for well-formedness: our STPs equal the printed Kronecker formulas "
                "built with sympy.kronecker_product, and the stated reduction when n = p holds.",
        checks=(
            _reduction("STP reduces to the product when n = p, every size",
                       "t = lcm(n, n) = n and A (x) I_1 = A: both STPs have the words A_c B_d of the product.",
                       reductions.definition_24),
            _symbolic("STP equals the printed Kronecker formula", "q = 2, generic A, B", _build_stp_kron, 3, "m, n, p",
                      no_reduction="it compares the code's STP with sympy.kronecker_product at each size, an "
                                   "implementation check rather than an identity"),
            _symbolic("STP reduces to the product when n = p", "generic A (m x n), B (n x q); " + _GRID,
                      _build_stp_reduces, 3, "m, n, q", role="corroborate"),
        ),
    )


# --- Lemma 2.5 ------------------------------------------------------------------------------

_A0, _A1, _B0, _B1 = sympy.symbols("a0 a1 b0 b1", real=True)


def _stp(kind):
    return (lambda X, Y: X.stp_left(Y)) if kind == "left" else (lambda X, Y: X.stp_right(Y))


def _build_lem25a(sizes):
    m, n = sizes
    A, B, C = SDQ.generic("A", m, n), SDQ.generic("B", m, n), SDQ.generic("C", m, n)
    sides = []
    for kind in ("left", "right"):
        stp = _stp(kind)
        sides.append((f"{kind}: A(aB + bC) = aAB + bAC",
                      stp(A, B.dual_scale(_A0, _A1) + C.dual_scale(_B0, _B1)),
                      stp(A, B).dual_scale(_A0, _A1) + stp(A, C).dual_scale(_B0, _B1)))
        sides.append((f"{kind}: (aA + bB)C = aAC + bBC",
                      stp(A.dual_scale(_A0, _A1) + B.dual_scale(_B0, _B1), C),
                      stp(A, C).dual_scale(_A0, _A1) + stp(B, C).dual_scale(_B0, _B1)))
    return SymbolicCase({"A": A, "B": B, "C": C}, sides)


def _build_lem25b(sizes):
    m, n = sizes
    A, B, C = SDQ.generic("A", m, n), SDQ.generic("B", m, n), SDQ.generic("C", m, n)
    sides = []
    for kind in ("left", "right"):
        stp = _stp(kind)
        sides.append((f"{kind}: A(BC) = (AB)C", stp(A, stp(B, C)), stp(stp(A, B), C)))
    return SymbolicCase({"A": A, "B": B, "C": C}, sides)


def _build_lem25c(sizes):
    m, n = sizes
    A, B = SDQ.generic("A", m, n), SDQ.generic("B", m, n)
    sides = []
    for kind in ("left", "right"):
        stp = _stp(kind)
        sides.append((f"{kind}: (AB)^H = B^H A^H", stp(A, B).H, stp(B.H, A.H)))
    return SymbolicCase({"A": A, "B": B}, sides)


_LEM25_HYP = ("A, B, C in DQ^{m x n} (as printed: all three of the same size)", "a, b dual numbers")


def _lem25_parts() -> list[Claim]:
    common = dict(expected=Verdict.PROVED, hypotheses=_LEM25_HYP, uses=("axyb:def2.4",),
                  reading="The hypothesis prints A, B, C in DQ^{m x n}; the checks use exactly that, "
                          "for both the left and the right STP (the symbol |x| stands for either).")
    return [
        Claim(id="axyb:lem2.5/(a)", title="Lemma 2.5 (a): the STP is bilinear over dual numbers",
              statement=r"$A\bowtie(aB+bC)=aA\bowtie B+bA\bowtie C$, $(aA+bB)\bowtie C=aA\bowtie C+bB\bowtie C$",
              checks=(_reduction("bilinearity for every size, from the real STP's",
                                 "(A |x B)_e = sum T_cde A_c |x B_d; dual numbers are central: the coefficients of "
                                 "a_s (A_c |x B_d) agree on both sides.", lambda S: reductions.lemma_25(S, "a")),
                      _symbolic("bilinearity, left and right STP", "generic A, B, C and dual numbers a0+a1 eps, b0+b1 eps",
                                _build_lem25a, 2, "m, n", role="corroborate"),), **common),
        Claim(id="axyb:lem2.5/(b)", title="Lemma 2.5 (b): the STP is associative",
              statement=r"$A\bowtie(B\bowtie C)=(A\bowtie B)\bowtie C$",
              checks=(_reduction("associativity for every size, from the real STP's",
                                 "u_a (u_b u_c) = (u_a u_b) u_c for all 512 unit triples, each STP.",
                                 lambda S: reductions.lemma_25(S, "b")),
                      _symbolic("associativity, left and right STP", "generic A, B, C; (3, 2) is left out of the "
                                "grid (over 100 s, the same lcm case as (2, 3)) now that the reduction decides",
                                _build_lem25b, 2, "m, n", role="corroborate",
                                full=[s for s in size_grid(FULL, 2) if s != (3, 2)]),),
              **common),
        Claim(id="axyb:lem2.5/(c)", title="Lemma 2.5 (c): conjugate transpose reverses the STP",
              statement=r"$(A\bowtie B)^H=B^H\bowtie A^H$",
              checks=(_reduction("reversal for every size, from the real STP's",
                                 "conj(u_a u_b) = conj(u_b) conj(u_a) for all 64 unit pairs, each STP.",
                                 lambda S: reductions.lemma_25(S, "c")),
                      _symbolic("reversal, left and right STP", "generic A, B", _build_lem25c, 2, "m, n",
                                role="corroborate"),), **common),
    ]


def _lem25() -> Claim:
    return Claim(id="axyb:lem2.5", title="Lemma 2.5: properties of the STP of dual quaternion matrices",
                 statement=r"(a) bilinearity, (b) associativity, (c) $(A\bowtie B)^H=B^H\bowtie A^H$",
                 expected=Verdict.PROVED, hypotheses=_LEM25_HYP, uses=("axyb:def2.4",),
                 parts=("axyb:lem2.5/(a)", "axyb:lem2.5/(b)", "axyb:lem2.5/(c)"))


# --- Definition 2.6, Lemmas 2.7 and 2.8 ------------------------------------------------------

def _build_vec(sizes):
    m, n = sizes
    A = SDQ.generic("A", m, n)
    by_vec_c = SDQ.from_components(c.vec() for c in A.components)           # sympy stacks columns
    by_vec_r = SDQ.from_components(c.T.vec() for c in A.components)
    return SymbolicCase({"A": A}, [("V_c(A) = column stacking", A.V_c(), by_vec_c),
                                   ("V_r(A) = row stacking", A.V_r(), by_vec_r),
                                   ("V_r(A) = V_c(A^T)", A.V_r(), A.T.V_c())])


def _numeric_vec_sample(rng, tally: Tally):
    """The numeric engine's V_r / V_c against the symbolic layer on one integer matrix."""
    m, n = (int(v) for v in rng.integers(1, 5, size=2))
    tally.add("sizes up to 4")
    A = DQMatrix.random_integer(m, n, rng)
    symbolic = SDQ.from_components(sympy.ImmutableMatrix(A.component(c).tolist()) for c in range(8))
    for name, ours, theirs in (("V_r", A.vec_rows(), symbolic.V_r()), ("V_c", A.vec_cols(), symbolic.V_c())):
        if any(sympy.ImmutableMatrix(ours.component(c).tolist()) != theirs.components[c] for c in range(8)):
            return {"operator": name, "A": fraction_rows(A.psi_c())}
    return None


def _def26() -> Claim:
    return Claim(
        id="axyb:def2.6",
        title="Definition 2.6: the vector operators V_c and V_r",
        statement=r"$V_c(A)=[\mathrm{Col}_1(A)^T,\dots,\mathrm{Col}_n(A)^T]^T$, "
                  r"$V_r(A)=[\mathrm{Row}_1(A),\dots,\mathrm{Row}_m(A)]^T$.",
        expected=Verdict.PROVED,
        reading="^T is the plain transpose (no conjugation), so V_r(A) is the mn x 1 column of the rows.",
        checks=(
            _symbolic("V_c and V_r against sympy's vec", "generic A", _build_vec, 2, "m, n",
                      no_reduction="V_c and V_r are definitions; the check compares the code with sympy's vec at "
                                   "each size"),
            Check("numeric engine agrees with the symbolic layer", "exact",
                  sampled_check(_numeric_vec_sample, 20, 5, "exact", "axyb:def2.6/exact",
                                "integer entries, m, n in 1..4"), role="corroborate"),
        ),
    )


def _build_lem27(sizes):
    m, n, p = sizes
    A, X = SDQ.generic("A", m, n), SDQ.generic("X", n, p)
    return SymbolicCase({"A": A, "X": X}, [("V_r(AX) = A |x V_r(X)", (A @ X).V_r(), A.stp_left(X.V_r())),
                                           ("V_c(AX) = A x| V_c(X)", (A @ X).V_c(), A.stp_right(X.V_c()))])


def _build_lem28(sizes):
    m, n, q = sizes
    B, Y = SDQ.generic("B", m, n), SDQ.generic("Y", q, m)
    YB_bar = (Y @ B).conjugate()
    return SymbolicCase({"B": B, "Y": Y}, [
        ("V_c(conj(YB)) = B^H |x V_c(conj Y)", YB_bar.V_c(), B.H.stp_left(Y.conjugate().V_c())),
        ("V_r(conj(YB)) = B^H x| V_r(conj Y)", YB_bar.V_r(), B.H.stp_right(Y.conjugate().V_r())),
    ])


def _numeric_vec_identities(rng, tally: Tally):
    m, n, p = (int(v) for v in rng.integers(1, 5, size=3))
    tally.add("sizes up to 4")
    A, X = DQMatrix.random_integer(m, n, rng), DQMatrix.random_integer(n, p, rng)
    B, Y = DQMatrix.random_integer(m, n, rng), DQMatrix.random_integer(p, m, rng)
    pairs = {
        "lem2.7 V_r": ((A @ X).vec_rows(), A.stp_left(X.vec_rows())),
        "lem2.7 V_c": ((A @ X).vec_cols(), A.stp_right(X.vec_cols())),
        "lem2.8 V_c": ((Y @ B).conjugate().vec_cols(), B.H.stp_left(Y.conjugate().vec_cols())),
        "lem2.8 V_r": ((Y @ B).conjugate().vec_rows(), B.H.stp_right(Y.conjugate().vec_rows())),
    }
    for name, (lhs, rhs) in pairs.items():
        if not lhs.exactly_equals(rhs):
            return {"identity": name, "sizes": [m, n, p]}
    return None


def _lem27() -> Claim:
    return Claim(
        id="axyb:lem2.7",
        title="Lemma 2.7: vector operators of a product",
        statement=r"For $A\in\mathbb{DQ}^{m\times n}$, $X\in\mathbb{DQ}^{n\times p}$: "
                  r"$V_r(AX)=A\ltimes V_r(X)$, $V_c(AX)=A\rtimes V_c(X)$.",
        expected=Verdict.PROVED, uses=("axyb:def2.4", "axyb:def2.6"),
        checks=(
            _reduction("both identities for every size, by the vec of a product",
                       "V_r(A_c X_d) = (A_c (x) I_p) V_r(X_d) and A |x V_r(X) = (A (x) I_p) V_r(X) (lcm(n, np) = np): "
                       "the same words with the same unit products on both sides.", reductions.lemma_27),
            _symbolic("both identities", "generic A, X; " + _GRID, _build_lem27, 3, "m, n, p", role="corroborate"),
            Check("numeric engine, exact random instances", "exact",
                  sampled_check(_numeric_vec_identities, 30, 6, "exact", "axyb:lem2.7/exact",
                                "integer entries, sizes 1..4; Lemmas 2.7 and 2.8 together"), role="corroborate"),
        ),
    )


def _lem28() -> Claim:
    return Claim(
        id="axyb:lem2.8",
        title="Lemma 2.8: vector operators of a conjugated product",
        statement=r"For $B\in\mathbb{DQ}^{m\times n}$, $Y\in\mathbb{DQ}^{q\times m}$: "
                  r"$V_c(\overline{YB})=B^H\ltimes V_c(\overline{Y})$, $V_r(\overline{YB})=B^H\rtimes V_r(\overline{Y})$.",
        expected=Verdict.PROVED, uses=("axyb:def2.4", "axyb:def2.6"),
        reading="The overline covers the whole product YB (conj(YB), not conj(Y) B).",
        checks=(
            _reduction("both identities for every size, by the vec of a product",
                       "V_c(Y_c B_d) = (B_d^T (x) I_q) V_c(Y_c): the identities reduce to conj(u_c u_d) = "
                       "conj(u_d) conj(u_c) (64 unit pairs, each vector operator).", reductions.lemma_28),
            _symbolic("both identities", "generic B, Y; " + _GRID, _build_lem28, 3, "m, n, q", role="corroborate"),
            Check("numeric engine, exact random instances", "exact",
                  sampled_check(_numeric_vec_identities, 30, 6, "exact", "axyb:lem2.8/exact",
                                "integer entries, sizes 1..4; Lemmas 2.7 and 2.8 together"), role="corroborate"),
        ),
    )


# --- Lemma 2.9 ------------------------------------------------------------------------------

def _lem29_sample(rng, tally: Tally):
    """One real system Ax = b over Q, rank chosen on purpose (often deficient), b consistent or not."""
    import numpy as np

    from dqverify.numeric.tiers import EXACT as Q

    m, n = (int(v) for v in rng.integers(1, 6, size=2))
    r = int(rng.integers(0, min(m, n) + 1))
    left = rng.integers(-3, 4, size=(m, r))
    right = rng.integers(-3, 4, size=(r, n))
    A = Q.asarray((left @ right).astype(object)) if r else Q.zeros((m, n))
    consistent_wanted = bool(rng.integers(0, 2))
    if consistent_wanted:
        b = A @ Q.asarray(rng.integers(-3, 4, size=(n, 1)).astype(object))
    else:
        b = Q.asarray(rng.integers(-3, 4, size=(m, 1)).astype(object))
    rank_a = Q.rank(A)
    solvable = Q.rank(np.hstack([A, b])) == rank_a                  # ground truth, no pseudoinverse
    tally.add("consistent" if solvable else "inconsistent")
    tally.add("rank deficient" if rank_a < min(m, n) else "full rank")
    P = Q.pinv(A)
    penrose = [(A @ P @ A == A).all(), (P @ A @ P == P).all(), ((A @ P).T == A @ P).all(), ((P @ A).T == P @ A).all()]
    if not all(penrose):
        return {"part": "exact pseudoinverse failed a Penrose equation", "A": fraction_rows(A)}
    test = bool((A @ P @ b == b).all())
    instance = {"A": fraction_rows(A), "b": fraction_rows(b)}
    if test != solvable:
        return {"part": "solvable iff A A^+ b = b", **instance, "A A^+ b == b": test, "solvable": solvable}
    if not solvable:
        return None
    projector = Q.identity(n) - P @ A
    x_min = P @ b
    for _ in range(3):                                                # every member of the family solves
        y = Q.asarray(rng.integers(-4, 5, size=(n, 1)).astype(object))
        x = x_min + projector @ y
        if not (A @ x == b).all():
            return {"part": "x = A^+ b + (I - A^+ A) y solves", **instance, "y": fraction_rows(y)}
    # every solution is in the family, and A^+ b has the least norm: solutions are x_p + null(A)
    reduced, rank = Q.to_flint(np.hstack([A, b])).rref()
    pivots = Q.pivot_columns(A)
    x_p = Q.zeros((n, 1))
    for row, col in enumerate(pivots):
        x_p[col, 0] = reduced[row, n]
    free = [c for c in range(n) if c not in pivots]
    null_basis = []
    for f in free:
        v = Q.zeros((n, 1))
        v[f, 0] = Q.scalar(1)
        for row, col in enumerate(pivots):
            v[col, 0] = -reduced[row, f]
        null_basis.append(v)
    if not (A @ x_p == b).all():
        return {"part": "brute-force particular solution", **instance}
    for v in null_basis:
        if not (A @ v == Q.zeros((m, 1))).all():
            return {"part": "brute-force null space", **instance}
        if (v.T @ x_min)[0, 0] != 0:
            return {"part": "A^+ b is orthogonal to null(A), hence of least norm", **instance}
    coeffs = rng.integers(-4, 5, size=len(null_basis))
    x_any = x_p + sum((v * Q.scalar(int(c)) for v, c in zip(null_basis, coeffs)), Q.zeros((n, 1)))
    if not (x_min + projector @ x_any == x_any).all():
        return {"part": "every solution has the parametric form (y = x)", **instance}
    norm_min = (x_min.T @ x_min)[0, 0]
    norm_any = (x_any.T @ x_any)[0, 0]
    if norm_min > norm_any:
        return {"part": "A^+ b is the minimal norm solution", **instance, "other": fraction_rows(x_any)}
    return None


def _lem29() -> Claim:
    return Claim(
        id="axyb:lem2.9",
        title="Lemma 2.9: solvability and general solution of a real linear system",
        statement=r"$Ax=b$ ($A\in\mathbb{R}^{m\times n}$) is solvable iff $AA^\dagger b=b$; then "
                  r"$x=A^\dagger b+(I-A^\dagger A)y$, $y\in\mathbb{R}^n$ arbitrary, and $A^\dagger b$ is the "
                  r"minimal norm solution.",
        expected=Verdict.CONFIRMED,
        reading="Checked over the rationals (a real field suffices for the algebra; the exact tier makes every "
                "comparison exact).  Ground truth for solvability is rank[A b] = rank A, with no pseudoinverse.",
        checks=(
            Check("exact: solvability, parametric form, minimal norm", "exact",
                  sampled_check(_lem29_sample, 150, 30, "exact", "axyb:lem2.9",
                                "A = L R with integer factors of chosen rank 0..min(m, n), m, n in 1..5; "
                                "b = A x0 or random",
                                required_kinds=("consistent", "inconsistent", "rank deficient")),
                  "Exact pseudoinverse (full-rank factorization, all four Penrose equations verified), rank test "
                  "against A A^+ b = b, brute-force solution set from the RREF."),
        ),
    )




def claims() -> list[Claim]:
    return [_def21(), _thm22(), _thm23(), _def24(), _lem25(), *_lem25_parts(), _def26(), _lem27(), _lem28(),
            _lem29()]
