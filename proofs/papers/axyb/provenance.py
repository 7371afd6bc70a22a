"""Where each claim of paper axyb is printed, and how much each refuted one matters (issue #16).

:data:`SOURCES` maps every claim id to a :class:`~dqverify.proofs.authoring.Source`: the OCR'd
text ``000_012be04306e63811.txt`` (``shared/papers/``), the paper's label, the line span where the
statement is printed and a verbatim quote from it.  A corrected or derived claim points at the
printed statement it corrects or is derived from.  ``page`` is estimated from the span's
position (the text has no page markers; the rule is in the ``Source`` docstring).

:data:`SEVERITY` maps every claim expected REFUTED to ``(severity, reason)``.  Severity is
judged on the claim's own statement: *substantive* when it is false as mathematics (its
corrected form is a different formula, method or hypothesis), *presentational* when it is
false only as written (a sign, a size, a word, one printed digit, a reference) and the
evidently intended statement holds.  The reason says what the counterexample shows and what
survives.  ``tests/test_provenance.py`` checks both tables against the claims and the text.
"""
from __future__ import annotations

from dqverify.proofs.authoring import Claim, Source, with_provenance

__all__ = ["FILE", "SOURCES", "SEVERITY", "annotate"]

FILE = "000_012be04306e63811.txt"

SOURCES: dict[str, Source] = {
    'axyb:prob1.1': Source(file=FILE, page=3, equation='Problem 1.1', lines=(43, 51),
                              quote='is called the minimal  $F^R$ -norm solution of AX - YB = C'),
    'axyb:prob1.2': Source(file=FILE, page=3, equation='Problem 1.2', lines=(53, 61),
                              quote='is called the minimal  $F^R$ -norm Hermitian solution of AX - YB = C'),
    'axyb:def2.1': Source(file=FILE, page=5, equation='Definition 2.1', lines=(126, 132),
                             quote='The first column block of  $\\psi(X)$  is'),
    'axyb:thm2.2': Source(file=FILE, page=6, equation='Theorem 2.2', lines=(136, 139),
                             quote='\\psi(XZ) = \\psi(X)\\psi(Z)'),
    'axyb:thm2.3': Source(file=FILE, page=6, equation='Theorem 2.3', lines=(149, 151),
                             quote='then  $\\|X\\|_{F^R} = \\|\\psi^c(X)\\|_F$'),
    'axyb:def2.4': Source(file=FILE, page=6, equation='Definition 2.4', lines=(161, 169),
                             quote='A \\ltimes B = (A \\otimes I_{t/n})(B \\otimes I_{t/p})'),
    'axyb:lem2.5': Source(file=FILE, page=6, equation='Lemma 2.5', lines=(171, 175),
                             quote='a, b be dual numbers'),
    'axyb:lem2.5/(a)': Source(file=FILE, page=6, equation='Lemma 2.5 (a)', lines=(173, 173),
                                 quote='A \\bowtie (aB + bC) = aA \\bowtie B + bA \\bowtie C'),
    'axyb:lem2.5/(b)': Source(file=FILE, page=7, equation='Lemma 2.5 (b)', lines=(174, 174),
                                 quote='A \\bowtie (B \\bowtie C) = (A \\bowtie B) \\bowtie C'),
    'axyb:lem2.5/(c)': Source(file=FILE, page=7, equation='Lemma 2.5 (c)', lines=(175, 175),
                                 quote='(A \\bowtie B)^H = B^H \\bowtie A^H'),
    'axyb:def2.6': Source(file=FILE, page=7, equation='Definition 2.6', lines=(177, 183),
                             quote='are called the column vector representation and the row vector representation'),
    'axyb:lem2.7': Source(file=FILE, page=7, equation='Lemma 2.7, (3)', lines=(187, 192),
                             quote='V_r(AX) = A \\ltimes V_r(X)'),
    'axyb:lem2.8': Source(file=FILE, page=7, equation='Lemma 2.8, (4)', lines=(194, 199),
                             quote='V_{c}(\\overline{YB}) = B^{H} \\ltimes V_{c}(\\overline{Y})'),
    'axyb:lem2.9': Source(file=FILE, page=7, equation='Lemma 2.9', lines=(203, 207),
                             quote='is the minimal norm solution of the linear system Ax = b'),
    'axyb:def3.1': Source(file=FILE, page=7, equation='Definition 3.1', lines=(213, 217),
                             quote='is called an  $\\mathcal{H}$ -representation of  $V_r(X)$'),
    'axyb:lem3.2': Source(file=FILE, page=8, equation='Lemma 3.2', lines=(219, 238),
                             quote='V_r(X_2) = H_2\\widetilde{X_2}'),
    'axyb:def3.3': Source(file=FILE, page=8, equation='Definition 3.3', lines=(242, 252),
                             quote='is called the GH-representation of'),
    'axyb:thm3.4': Source(file=FILE, page=9, equation='Theorem 3.4', lines=(256, 260),
                             quote='where  $H_1$ ,  $H_2$  are matrices defined in Lemma 3.2.'),
    'axyb:thm3.5': Source(file=FILE, page=9, equation='Theorem 3.5, (5)-(7)', lines=(264, 281),
                             quote='N_1 &= diag[I_{mp}, -I_{mp}, -I_{mp}, -I_{mp}, -I_{mp}'),
    'axyb:thm3.5/corrected': Source(file=FILE, page=9, equation='Theorem 3.5, (5)-(7)', lines=(264, 281),
                                       quote='N_1 &= diag[I_{mp}, -I_{mp}, -I_{mp}, -I_{mp}, -I_{mp}'),
    'axyb:thm3.6/(9)': Source(file=FILE, page=10, equation='Theorem 3.6, (9)', lines=(325, 328),
                                 quote='(1) has a Hermitian solution if and only if'),
    'axyb:thm3.6/(10)': Source(file=FILE, page=11, equation='Theorem 3.6, (10)', lines=(330, 334),
                                  quote='and  $y \\in \\mathbb{R}^{16n^2}$  is an arbitrary vector'),
    'axyb:thm3.6/(11)': Source(file=FILE, page=11, equation='Theorem 3.6, (11)', lines=(336, 339),
                                  quote='Then, the minimal  $F^R$ -norm Hermitian solution'),
    'axyb:thm3.6': Source(file=FILE, page=10, equation='Theorem 3.6, (9)-(11)', lines=(321, 339),
                             quote='V &= -N_3 \\psi(I_n \\otimes B^H) N_3'),
    'axyb:thm3.6/corrected': Source(file=FILE, page=11, equation='Theorem 3.6, (10)-(11)', lines=(330, 339),
                                       quote='and  $y \\in \\mathbb{R}^{16n^2}$  is an arbitrary vector'),
    'axyb:alg4.1': Source(file=FILE, page=11, equation='Algorithm 4.1', lines=(367, 378),
                             quote='If (5) holds, then calculate the minimal  $F^R$ -norm solution according to (7)'),
    'axyb:alg4.1/corrected': Source(file=FILE, page=11, equation='Algorithm 4.1', lines=(367, 378),
                                       quote='Calculate the matrix |U V|'),
    'axyb:ex4.2': Source(file=FILE, page=12, equation='Example 4.2', lines=(380, 388),
                            quote='is 6.80e - 15'),
    'axyb:alg4.3': Source(file=FILE, page=12, equation='Algorithm 4.3', lines=(390, 399),
                             quote='then calculate the minimal  $F^R$ -norm Hermitian solution according to (11)'),
    'axyb:alg4.3/corrected': Source(file=FILE, page=12, equation='Algorithm 4.3', lines=(390, 399),
                                       quote='then calculate the minimal  $F^R$ -norm Hermitian solution according to (11)'),
    'axyb:ex4.4': Source(file=FILE, page=13, equation='Example 4.4', lines=(401, 417),
                            quote='is 1.67e - 14'),
    'axyb:ex4.4/general': Source(file=FILE, page=13, equation='Example 4.4, the printed X and Y', lines=(411, 417),
                                    quote='X &= \\begin{bmatrix} -0.31 + 0.09i - 0.12j - 0.16k'),
    'axyb:ex4.4/general/corrected': Source(file=FILE, page=13, equation='Example 4.4, X[1,1]', lines=(413, 413),
                                              quote='X &= \\begin{bmatrix} -0.31 + 0.09i - 0.12j - 0.16k'),
}

SEVERITY: dict[str, tuple[str, str]] = {
    'axyb:thm3.5': (
        'presentational',
        'one sign: block 5 of N1 is printed -I, but conjugation keeps the real part of the dual part '
        "(+I); the proof uses N1 as that sign matrix, the paper's own N3 has +I there, and with it "
        '(5)-(7) hold for every size (thm3.5/corrected)'),
    'axyb:thm3.6/(10)': (
        'presentational',
        'a wrong size: I_{16n^2} and y in R^{16n^2}, where (X^; Y^) has 8n^2 - 4n entries; with that size '
        '(10) holds (thm3.6/corrected)'),
    'axyb:thm3.6/(11)': (
        'substantive',
        '(11) minimizes the Euclidean norm of the GH coordinates, not the F^R-norm (H_D is not an '
        'isometry): on rank-deficient instances it returns a Hermitian solution of larger F^R-norm; the '
        'minimal one needs the projector P, a different formula (thm3.6/corrected)'),
    'axyb:thm3.6': (
        'substantive',
        'it includes (11), whose minimality is false (thm3.6/(11)); (9) holds and (10) is only a wrong '
        'size'),
    'axyb:alg4.1': (
        'presentational',
        'it forms [U V] with the N1 of Theorem 3.5 and inherits that one-sign typo; with the corrected N1 '
        'it returns the minimal F^R-norm solution in every tier (alg4.1/corrected)'),
    'axyb:alg4.3': (
        'substantive',
        'it outputs (11), which is not the minimal F^R-norm Hermitian solution on rank-deficient '
        'instances (thm3.6/(11)); the corrected algorithm uses a different formula (alg4.3/corrected)'),
    'axyb:ex4.4': (
        'substantive',
        "the printed 'Hermitian solution' is not Hermitian (|X^H - X| up to 1.08) and for the printed "
        'data the Hermitian system is inconsistent (exact ranks 24 and 25), so no reading of the printed '
        'numbers makes the example hold'),
    'axyb:ex4.4/general': (
        'presentational',
        'one sign in one printed entry: with X[1,1] st.i read as -0.09 instead of +0.09, one rounding of '
        'the inputs explains all 64 printed entries (ex4.4/general/corrected)'),
}


def annotate(claims: list[Claim]) -> list[Claim]:
    """The claims with their source and, for the refuted ones, their severity (:func:`with_provenance`)."""
    return with_provenance(claims, SOURCES, SEVERITY)
