"""Identities for every size, by reduction to constant identities (issue #13, item 4).

* every reduction of the catalogue holds for the real conventions;
* mutated structures (a flipped sign in the table, the transposed psi pattern, wrong
  conjugation signs, the printed N1, a wrong H_D block, a wrong H-basis) are refuted, with the
  failing constant identity and a concrete instance, and that instance also fails in the
  symbolic layer's own code;
* the reduction's forms, evaluated at concrete sizes, agree with the symbolic layer (the
  objects the grid checks use), so the reduction reasons about the same objects;
* the registry uses the reductions as deciding checks, and grid-only checks say so.
"""
from __future__ import annotations

import random

import pytest
import sympy

from dqverify.conventions import CONJUGATION_SIGNS_DQ, N1_PRINTED_SIGNS
from dqverify.proofs.checks import SymbolicCase, symbolic_identity_check
from dqverify.proofs.model import CheckContext, Verdict
from dqverify.proofs.reduction_checks import (
    GRID_ONLY,
    grid_only,
    reduction_check,
    structure_constant_check,
)
from dqverify.proofs.registry import default_registry
from dqverify.symbolic import DualQuaternionMatrix as SDQ
from dqverify.symbolic import H1, H2, H_D, H_D_BLOCKS, is_zero_matrix, stacked_unknowns, theorem_35_matrices
from dqverify.symbolic import reduction as red

S = red.Structure.from_conventions()
CATALOGUE = {
    "definition_21": red.definition_21, "theorem_22": red.theorem_22, "theorem_23": red.theorem_23,
    "definition_24": red.definition_24, "lemma_25a": lambda s: red.lemma_25(s, "a"),
    "lemma_25b": lambda s: red.lemma_25(s, "b"), "lemma_25c": lambda s: red.lemma_25(s, "c"),
    "lemma_27": red.lemma_27, "lemma_28": red.lemma_28, "definition_33": red.definition_33,
    "conjugation_signs": red.conjugation_signs, "theorem_34": red.theorem_34,
    "theorem_35 corrected": lambda s: red.theorem_35(s, "corrected"),
    "conjugate_transpose_rules": red.conjugate_transpose_rules, "eta_split": red.eta_split,
    "eta_rules": red.eta_rules, "h_representation": lambda s: red.h_representation(uniqueness=True),
}
m, n, p, q = sympy.symbols("m n p q", positive=True, integer=True)


# ------------------------------------------------------------------------------ the constants
def test_structure_constants_come_from_the_table():
    T = S.structure_constants
    assert T[1][2] == S.unit(3) and T[2][1] == tuple(-x for x in S.unit(3))       # ij = k, ji = -k
    assert T[5][2] == S.unit(7)                                                  # (eps i) j = eps k
    assert all(T[c][d] == S.zero for c in range(4, 8) for d in range(4, 8))      # eps^2 = 0
    assert all(T[0][d] == S.unit(d) and T[4][d % 4] == S.unit(4 + d % 4) for d in range(8))


def test_the_64_psi_identities_exactly():
    E, T = S.psi_units, S.structure_constants
    for c in range(8):
        for d in range(8):
            assert E[c] * E[d] == sum((T[c][d][e] * E[e] for e in range(8)), sympy.zeros(8, 8)), (c, d)


@pytest.mark.parametrize("rows, cols", [(1, 1), (2, 3), (3, 2)])
def test_psi_is_the_sum_of_E_c_kron_X_c(rows, cols):
    """The reduction's model of psi is the symbolic layer's psi: psi(X) = sum_c E_c (x) X_c."""
    X = SDQ.generic("x", rows, cols)
    model = sum((sympy.kronecker_product(S.psi_units[c], X.components[c]) for c in range(8)),
                sympy.zeros(8 * rows, 8 * cols))
    assert is_zero_matrix(model - X.psi())


def test_order_types_are_the_fubini_numbers():
    assert [len(red.order_types(k)) for k in range(1, 6)] == [1, 3, 13, 75, 541]


@pytest.mark.parametrize("size", [1, 2, 3, 4, 5])
def test_h_bases_are_the_symbolic_layer_bases(size):
    """The index-pattern model of H1 and H2 is the symbolic layer's H1(n), H2(n)."""
    pairs = [(u, v) for u in range(size) for v in range(u, size)]
    strict = [(u, v) for u, v in pairs if u < v]
    model1 = sympy.Matrix(size * size, len(pairs), lambda r, c: red.symmetric_basis_entry(*pairs[c], r // size, r % size))
    model2 = sympy.Matrix(size * size, len(strict),
                          lambda r, c: red.antisymmetric_basis_entry(*strict[c], r // size, r % size))
    assert model1 == sympy.Matrix(H1(size)) and model2 == sympy.Matrix(H2(size))
    assert H_D(size) == sympy.diag(*[H1(size) if b == 1 else H2(size) for b in H_D_BLOCKS])


# ------------------------------------------------------------------------------ the real conventions
@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_every_reduction_holds_for_the_conventions(name):
    reduction = CATALOGUE[name](S)
    assert reduction.holds, [f"{i.label}: {i.word}" for i in reduction.failures[:5]]
    assert reduction.count > 0 and reduction.assumes and reduction.witness is None


def test_counts_of_the_psi_homomorphism():
    per = red.theorem_22(S).per_statement()
    assert per["psi(XZ) = psi(X) psi(Z)"] == 64 and per["psi^c(XZ) = psi(X) psi^c(Z)"] == 64
    assert per["psi(X + Y) = psi(X) + psi(Y)"] == 16
    assert red.MIXED_PRODUCT in red.theorem_22(S).assumes
    assert red.VEC_PRODUCT_R in red.lemma_27(S).assumes and red.VEC_PRODUCT_C in red.lemma_27(S).assumes
    assert red.STP_ASSOCIATIVE in red.lemma_25(S, "b").assumes


def test_the_check_proves_for_every_size_and_names_its_lemma():
    result = structure_constant_check(red.theorem_22, "thm2.2")(CheckContext())
    assert result.outcome == "proved"
    assert result.scope.startswith("PROVED for every size, by reduction to the structure constants (176 identities")
    assert "88 among 8x8 constant matrices" in result.scope
    assert "the mixed-product rule (A (x) B)(C (x) D) = AC (x) BD" in result.scope
    assert result.evidence["cited_assumptions"] and result.evidence["identities"] == 176
    quick = structure_constant_check(red.theorem_22, "thm2.2")(CheckContext(quick=True, seed=5))
    assert quick == result                                   # finite: no seed, no --quick


# ------------------------------------------------------------------------------ mutations are refuted
def _instance(witness: dict, name: str, rows: int = 1, cols: int = 1) -> SDQ:
    """The 1 x 1 (or zero) symbolic matrix of a witness input."""
    values = witness["inputs"].get(name, {})
    comps = [sympy.Matrix(rows, cols, lambda i, j, c=c: values.get(red.COMPONENTS[c], 0)) for c in range(8)]
    return SDQ.from_components(comps)


def test_flipped_table_sign_refutes_psi_multiplicativity():
    bad = S.with_table_sign(1, 2)                            # i j = -k
    result = structure_constant_check(red.theorem_22, "thm2.2", bad)(CheckContext())
    assert result.outcome == "refuted"
    counter = result.counterexample
    assert counter["identity"] == "psi(XZ) = psi(X) psi(Z)"
    assert counter["shape"] == "8x8" and counter["constant_lhs"] != counter["constant_rhs"]
    assert counter["witness"]["inputs"] == {"X": {"st.i": 1}, "Z": {"st.j": 1}}
    assert "fail" in result.reason and "REFUTED" in result.scope


def test_transposed_psi_pattern_is_refuted():
    bad = S.with_transposed_pattern()
    for build in (red.theorem_22, red.definition_21):
        result = structure_constant_check(build, "psi", bad)(CheckContext())
        assert result.outcome == "refuted", build.__name__
        assert result.counterexample["witness"] is not None


def test_wrong_conjugation_signs_are_refuted():
    bad = S.with_conjugation(N1_PRINTED_SIGNS)               # the N1 error of axyb Theorem 3.5 as conjugation
    for build in (red.lemma_28, red.conjugate_transpose_rules, red.theorem_34):
        assert structure_constant_check(build, "conj", bad)(CheckContext()).outcome == "refuted", build.__name__
    assert red.conjugation_signs(S, N1_PRINTED_SIGNS).failures[0].word == "X[I.1]"


def test_theorem_35_printed_is_refuted_and_the_witness_fails_in_the_symbolic_layer():
    result = structure_constant_check(lambda s: red.theorem_35(s, "printed"), "thm3.5")(CheckContext())
    assert result.outcome == "refuted"
    witness = result.counterexample["witness"]
    A, X = _instance(witness, "A"), _instance(witness, "X")
    B, Y = _instance(witness, "B"), _instance(witness, "Y")
    U, V = theorem_35_matrices(A, B, "printed")
    lhs = sympy.Matrix.hstack(U, V) * stacked_unknowns(X, Y)
    rhs = (A @ X - Y @ B).V_r().psi_c()
    assert not is_zero_matrix(lhs - rhs)
    assert [str(x) for x in lhs] == witness["lhs"] and [str(x) for x in rhs] == witness["rhs"]
    U, V = theorem_35_matrices(A, B, "corrected")
    assert is_zero_matrix(sympy.Matrix.hstack(U, V) * stacked_unknowns(X, Y) - rhs)


def test_wrong_h_d_block_and_wrong_h_basis_are_refuted():
    blocks = (1, 2, 2, 2, 2, 2, 2, 2)                        # H2 for the real part of the dual part
    result = structure_constant_check(lambda s: red.theorem_34(s, blocks), "thm3.4")(CheckContext())
    assert result.outcome == "refuted" and result.counterexample["word"] == "X[I.1]^T"
    forgets = {"symmetric": lambda u, v, i, j: int((i, j) == (u, v))}
    result = structure_constant_check(lambda s: red.h_representation(basis_entry=forgets), "lem3.2")(CheckContext())
    assert result.outcome == "refuted"
    witness = result.counterexample["witness"]
    assert witness["n"] >= 2 and witness["V_r(X) entry"] != witness["(H1 X~) entry"]
    signs = {"antisymmetric": lambda u, v, i, j: int((i, j) == (u, v)) + int((i, j) == (v, u))}
    assert not red.h_representation(basis_entry=signs).holds


def test_refuted_counterexample_replays():
    run = structure_constant_check(red.theorem_22, "thm2.2", S.with_table_sign(3, 1))
    result = run(CheckContext())
    again = run.replay(result.counterexample)
    assert again.outcome == "refuted" and again.counterexample["word"] == result.counterexample["word"]
    assert structure_constant_check(red.theorem_22, "thm2.2").replay(result.counterexample).outcome == "proved"
    with pytest.raises(ValueError):
        run.replay({"identity": "no such identity", "word": "X"})


def test_a_failing_coefficient_without_witness_is_inconclusive():
    """Refuting needs an instance: real AB against BA differ word by word, but every 1 x 1 instance agrees."""
    A0, B0 = ("L", "A", 0, False), ("L", "B", 0, False)
    AB = red.DQForm(S, {(A0, B0): S.unit(0)}, (1, 1))
    BA = red.DQForm(S, {(B0, A0): S.unit(0)}, (1, 1))
    reduction = red.reduce_sides([("AB = BA for real A, B", AB, BA)], S)
    assert not reduction.holds and reduction.witness is None
    result = structure_constant_check(lambda s: reduction, "ab")(CheckContext())
    assert result.outcome == "inconclusive" and "does not decide" in result.reason
    R = red.Reducer(S)                                   # with units, i j != j i gives a 1 x 1 witness
    A, B = R.generic("A", 1, 1), R.generic("B", 1, 1)
    assert red.reduce_sides([("AB = BA", A @ B, B @ A)], S).witness is not None


# ------------------------------------------------------------------------------ agreement with the grid
def _random_dq(rng: random.Random, rows: int, cols: int) -> SDQ:
    return SDQ.from_components(sympy.Matrix(rows, cols, lambda i, j: rng.randint(-3, 3)) for _ in range(8))


def _values(**mats: SDQ) -> dict:
    return {name: M.components for name, M in mats.items()}


def _same_dq(value: list, M: SDQ) -> bool:
    return all(sympy.Matrix(a) == sympy.Matrix(b) for a, b in zip(value, M.components))


def _sides(reduction) -> dict:
    return {label: (lhs, rhs) for label, lhs, rhs in reduction.sides}


@pytest.mark.parametrize("sizes", [(1, 2, 3), (2, 2, 1), (3, 1, 2)])
def test_theorem_22_forms_agree_with_the_symbolic_layer(sizes):
    rng = random.Random(str(sizes))
    mm, nn, pp = sizes
    X, Y, Z = _random_dq(rng, mm, nn), _random_dq(rng, mm, nn), _random_dq(rng, nn, pp)
    sides = _sides(red.theorem_22(S))
    values, at = _values(X=X, Y=Y, Z=Z), {m: mm, n: nn, p: pp}
    lhs, rhs = sides["psi(XZ) = psi(X) psi(Z)"]
    assert red.evaluate(lhs, values, sizes=at) == (X @ Z).psi()
    assert red.evaluate(rhs, values, sizes=at) == X.psi() * Z.psi()
    lhs, rhs = sides["psi^c(XZ) = psi(X) psi^c(Z)"]
    assert red.evaluate(lhs, values, sizes=at) == (X @ Z).psi_c() == red.evaluate(rhs, values, sizes=at)
    lhs, _ = sides["psi(lambda X) = lambda psi(X)"]
    assert red.evaluate(lhs, values, {"lambda": 5}, at) == X.scale(5).psi()
    # and the grid check at the same size agrees: both prove it
    grid = symbolic_identity_check(lambda s: SymbolicCase({}, [("psi(XZ)", (SDQ.generic("X", *s[:2]) @ SDQ.generic(
        "Z", *s[1:])).psi(), SDQ.generic("X", *s[:2]).psi() * SDQ.generic("Z", *s[1:]).psi())]),
        [sizes], [sizes], "m, n, p", "grid")
    assert grid(CheckContext()).outcome == "proved"


@pytest.mark.parametrize("sizes", [(2, 3, 1), (1, 2, 2), (3, 2, 2)])
def test_vector_lemmas_agree_with_the_symbolic_layer(sizes):
    rng = random.Random(str(sizes))
    mm, nn, pp = sizes
    A, X = _random_dq(rng, mm, nn), _random_dq(rng, nn, pp)
    sides = _sides(red.lemma_27(S))
    at = {m: mm, n: nn, p: pp}
    lhs, rhs = sides["V_r(AX) = A |x V_r(X)"]
    assert _same_dq(red.evaluate(lhs, _values(A=A, X=X), sizes=at), (A @ X).V_r())
    assert _same_dq(red.evaluate(rhs, _values(A=A, X=X), sizes=at), A.stp_left(X.V_r()))
    lhs, rhs = sides["V_c(AX) = A x| V_c(X)"]
    assert _same_dq(red.evaluate(rhs, _values(A=A, X=X), sizes=at), A.stp_right(X.V_c()))
    B, Y = _random_dq(rng, mm, nn), _random_dq(rng, pp, mm)         # Lemma 2.8: B m x n, Y q x m (q = p here)
    sides = _sides(red.lemma_28(S))
    at = {m: mm, n: nn, q: pp}
    lhs, rhs = sides["V_c(conj(YB)) = B^H |x V_c(conj Y)"]
    assert _same_dq(red.evaluate(lhs, _values(B=B, Y=Y), sizes=at), (Y @ B).conjugate().V_c())
    assert _same_dq(red.evaluate(rhs, _values(B=B, Y=Y), sizes=at), B.H.stp_left(Y.conjugate().V_c()))


@pytest.mark.parametrize("form", ["printed", "corrected"])
@pytest.mark.parametrize("sizes", [(1, 1, 1), (2, 1, 2), (1, 2, 3)])
def test_theorem_35_forms_agree_with_the_symbolic_layer(form, sizes):
    rng = random.Random(f"{form}{sizes}")
    mm, nn, pp = sizes
    A, B = _random_dq(rng, mm, nn), _random_dq(rng, nn, pp)
    X, Y = _random_dq(rng, nn, pp), _random_dq(rng, mm, nn)
    reduction = red.theorem_35(S, form)
    (_, lhs, rhs), = reduction.sides
    values, at = _values(A=A, B=B, X=X, Y=Y), {m: mm, n: nn, p: pp}
    U, V = theorem_35_matrices(A, B, form)
    assert red.evaluate(lhs, values, sizes=at) == sympy.Matrix.hstack(U, V) * stacked_unknowns(X, Y)
    assert red.evaluate(rhs, values, sizes=at) == (A @ X - Y @ B).V_r().psi_c()
    assert reduction.holds is (form == "corrected")


@pytest.mark.parametrize("sizes", [(1, 1), (2, 3)])
def test_norm_and_eta_forms_agree_with_the_symbolic_layer(sizes):
    rng = random.Random(str(sizes))
    X = _random_dq(rng, *sizes)
    (_, lhs, rhs), = red.theorem_23(S).sides
    assert red.evaluate(lhs, _values(X=X))[0, 0] == X.norm_FR_squared() == red.evaluate(rhs, _values(X=X))[0, 0]
    for label, lhs, rhs in red.eta_split(S).sides:
        eta = label[1]
        assert _same_dq(red.evaluate(lhs, _values(A=X)), X.eta_conjugate(eta)), label
        assert _same_dq(red.evaluate(rhs, _values(A=X)), SDQ(X.st.eta_conjugate(eta), X.dual.eta_conjugate(eta)))


def test_lemma_25_forms_agree_with_the_symbolic_layer():
    rng = random.Random("lem2.5")
    A, B, C = (_random_dq(rng, 1, 2) for _ in range(3))          # lcm(2, 1) = 2: a proper STP
    sides = _sides(red.lemma_25(S, "b"))
    lhs, rhs = sides["left: A(BC) = (AB)C"]
    assert _same_dq(red.evaluate(lhs, _values(A=A, B=B, C=C)), A.stp_left(B.stp_left(C)))
    assert _same_dq(red.evaluate(rhs, _values(A=A, B=B, C=C)), A.stp_left(B).stp_left(C))
    sides = _sides(red.lemma_25(S, "c"))
    lhs, rhs = sides["right: (AB)^H = B^H A^H"]
    assert _same_dq(red.evaluate(lhs, _values(A=A, B=B)), A.stp_right(B).H)


# ------------------------------------------------------------------------------ the registry
EVERY_SIZE = ("axyb:def2.1", "axyb:thm2.2", "axyb:thm2.3", "axyb:def2.4", "axyb:lem2.5/(a)", "axyb:lem2.5/(b)",
              "axyb:lem2.5/(c)", "axyb:lem2.7", "axyb:lem2.8", "axyb:def3.1", "axyb:lem3.2", "axyb:def3.3",
              "axyb:thm3.4", "axyb:thm3.5/corrected", "dqsys:def2.1", "dqsys:def2.2", "dqsys:prop2.2")


@pytest.fixture(scope="module")
def registry():
    return default_registry()


@pytest.mark.parametrize("claim_id", EVERY_SIZE)
def test_claims_are_decided_by_a_reduction(registry, claim_id):
    claim = registry.get(claim_id)
    reductions = [c for c in claim.checks if getattr(c.replay, "kind", None) == "reduction"]
    assert reductions and all(c.role == "decide" for c in reductions), claim_id
    for check in reductions:
        result = check.run(CheckContext(quick=True))
        assert result.outcome == "proved" and result.scope.startswith("PROVED for every size"), claim_id
    deciding_grids = [c for c in claim.checks if c.method == "symbolic" and c not in reductions and c.role == "decide"]
    for check in deciding_grids:                  # a grid that still decides says why, or has no size at all
        scope = check.run(CheckContext(quick=True)).scope
        assert GRID_ONLY in scope or "no size parameter" in scope, (claim_id, check.name)


def test_printed_theorem_35_stays_refuted_by_the_reduction_too(registry):
    claim = registry.get("axyb:thm3.5")
    assert claim.expected is Verdict.REFUTED
    check = next(c for c in claim.checks if getattr(c.replay, "kind", None) == "reduction")
    assert check.run(CheckContext()).outcome == "refuted"


def test_grid_only_marks_the_scope_and_keeps_the_replay():
    run = symbolic_identity_check(lambda s: SymbolicCase({}, [("trivial", sympy.Matrix([[1]]), sympy.Matrix([[1]]))]),
                                  [(1,)], [(1,)], "m", "trivial")
    wrapped = grid_only(run, "m is an exponent")
    result = wrapped(CheckContext())
    assert result.outcome == "proved" and result.scope.endswith(f"{GRID_ONLY} (m is an exponent)")
    assert wrapped.replay is run.replay
    check = reduction_check("r", "d", red.definition_21)
    assert check.replay is not None and check.replay.kind == "reduction"
    assert CONJUGATION_SIGNS_DQ == S.conjugation
