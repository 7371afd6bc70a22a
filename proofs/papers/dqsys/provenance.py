"""Where each claim of paper dqsys is printed, and how much each refuted one matters (issue #16).

:data:`SOURCES` maps every claim id to a :class:`~dqverify.proofs.authoring.Source`: the OCR'd
text ``001_f8653595ef0559e1.txt`` (``shared/papers/``), the paper's label, the line span where the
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

FILE = "001_f8653595ef0559e1.txt"

SOURCES: dict[str, Source] = {
    'dqsys:sec1/projectors': Source(file=FILE, page=2, equation='Section 1, M-P equations and projectors', lines=(37, 43),
                                       quote='AXA = A, \\quad XAX = X, \\quad (AX)^* = AX, \\quad (XA)^* = XA'),
    'dqsys:rem2.1': Source(file=FILE, page=3, equation='Remark 2.1', lines=(71, 71),
                              quote='dual quaternions similarly'),
    'dqsys:def2.1': Source(file=FILE, page=4, equation='Definition 2.1', lines=(73, 75),
                              quote='d^* = d_0^* + d_1^* \\epsilon'),
    'dqsys:def2.2': Source(file=FILE, page=4, equation='Definition 2.2', lines=(83, 87),
                              quote='is termed an  $\\eta$ -Hermitian matrix'),
    'dqsys:prop2.2': Source(file=FILE, page=4, equation='Proposition 2.2', lines=(89, 91),
                               quote='(AB)^{\\eta^*} = B^{\\eta^*} A^{\\eta^*}'),
    'dqsys:lem2.3': Source(file=FILE, page=5, equation='Lemma 2.3, (2.3)', lines=(119, 141),
                              quote='is solvable if and only if'),
    'dqsys:thm2.4': Source(file=FILE, page=5, equation='Theorem 2.4, (2.4)-(2.5)', lines=(143, 164),
                              quote='is consistent if and only if'),
    'dqsys:thm2.4/redundant-c2lb2-ra3c3': Source(file=FILE, page=5, equation='Theorem 2.4, (2.5)', lines=(152, 155),
                                                    quote='AD = BC, R_{A_i}C_i = 0, C_i L_{B_i} = 0, (i = 2, 3)'),
    'dqsys:lem3.1': Source(file=FILE, page=6, equation='Lemma 3.1', lines=(200, 202),
                              quote='- r(E) - r(D)'),
    'dqsys:thm3.2/(1)<=>(2)': Source(file=FILE, page=6, equation='Theorem 3.2 (1)-(2), (3.1)-(3.3)', lines=(204, 218),
                                        quote='(1) The system (1.1) is consistent.'),
    'dqsys:thm3.2/(2)<=>(3)': Source(file=FILE, page=7, equation='Theorem 3.2 (3), (3.4)-(3.7)', lines=(220, 232),
                                        quote='together with the fulfillment of the rank equality conditions'),
    'dqsys:thm3.2/proof-steps': Source(file=FILE, page=8, equation='Theorem 3.2, proof of (2) <=> (3)', lines=(316, 339),
                                          quote='We only need to demonstrate (3.1)  $\\iff$  (3.4) and (3.3)  $\\iff$  (3.5)-(3.7)'),
    'dqsys:thm3.2/proof-steps/corrected': Source(file=FILE, page=8, equation='Theorem 3.2, proof of (2) <=> (3)', lines=(316, 339),
                                                    quote='i.e.  $(3.3) \\iff (3.5) - (3.7)$'),
    'dqsys:thm3.2/(3.8)-(3.10)': Source(file=FILE, page=7, equation='Theorem 3.2, (3.8)-(3.10)', lines=(234, 244),
                                           quote='the general solution of the system (1.1) can be expressed as'),
    'dqsys:thm3.2/redundant-c2lb2-ra3c3': Source(file=FILE, page=7, equation='Theorem 3.2, (3.1)-(3.3)', lines=(213, 218),
                                                    quote='R_{A_2}C_2 = 0, C_2L_{B_2} = 0, R_{A_3}C_3 = 0, C_3L_{B_3} = 0'),
    'dqsys:thm3.2/redundant-ranks': Source(file=FILE, page=7, equation='Theorem 3.2, (3.4)-(3.7)', lines=(220, 232),
                                              quote='together with the fulfillment of the rank equality conditions'),
    'dqsys:thm3.2': Source(file=FILE, page=6, equation='Theorem 3.2', lines=(204, 244),
                              quote='Then the following statements hold the same meaning:'),
    'dqsys:cor3.3': Source(file=FILE, page=10, equation='Corollary 3.3', lines=(343, 365),
                              quote='(1) The matrix equation AX = B is solvable.'),
    'dqsys:cor3.3/redundant-rank': Source(file=FILE, page=10, equation='Corollary 3.3 (3)', lines=(352, 353),
                                             quote='r \\begin{bmatrix} A_0 & B_0 \\end{bmatrix} = r(A_0)'),
    'dqsys:cor3.4': Source(file=FILE, page=10, equation='Corollary 3.4', lines=(367, 390),
                              quote='(1) The matrix equation XC = D is solvable.'),
    'dqsys:cor3.4/redundant-rank': Source(file=FILE, page=11, equation='Corollary 3.4 (3)', lines=(378, 378),
                                             quote='r \\begin{bmatrix} C_0 \\\\ D_0 \\end{bmatrix} = r(C_0)'),
    'dqsys:cor3.5': Source(file=FILE, page=11, equation='Corollary 3.5, (3.17)-(3.24)', lines=(392, 437),
                              quote='(1) The matrix equation AX = B is consistent.'),
    'dqsys:cor3.5/corrected': Source(file=FILE, page=11, equation='Corollary 3.5, (3.17)-(3.24)', lines=(392, 437),
                                        quote='(1) The matrix equation AX = B is consistent.'),
    'dqsys:cor3.5/redundant-rb2c3': Source(file=FILE, page=11, equation='Corollary 3.5, (3.17)-(3.18)', lines=(410, 413),
                                              quote='R_{B_2^{\\eta^*}}C_3 = 0'),
    'dqsys:rem3.6': Source(file=FILE, page=12, equation='Remark 3.6', lines=(460, 460),
                              quote='-Hermitian solutions for the dual quaternion matrix equation XC = D'),
    'dqsys:ex4.1': Source(file=FILE, page=13, equation='Example 4.1', lines=(466, 498),
                             quote='Thus, by Theorem 3.2, we conclude that the system'),
}

SEVERITY: dict[str, tuple[str, str]] = {
    'dqsys:thm3.2/proof-steps': (
        'substantive',
        "the proof's pairwise step R_A00 C00 L_B00 = 0 <=> (3.7) is false on its own (an instance failing "
        'only R_A2 C2 = 0 fails (3.7) too); the steps need the settings of thm3.2/proof-steps/corrected, '
        'while Theorem 3.2 itself holds (thm3.2/(2)<=>(3))'),
    'dqsys:cor3.5': (
        'presentational',
        "one word: (1) says 'AX = B is consistent' where the corollary, its solution formula and its "
        "proof (system (3.26)) are about eta-Hermitian solutions; read as 'has an eta-Hermitian "
        "solution', the equivalences hold (cor3.5/corrected)"),
}


def annotate(claims: list[Claim]) -> list[Claim]:
    """The claims with their source and, for the refuted ones, their severity (:func:`with_provenance`)."""
    return with_provenance(claims, SOURCES, SEVERITY)
