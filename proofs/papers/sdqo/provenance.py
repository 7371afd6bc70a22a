"""Where each claim of paper sdqo is printed, and how much each refuted one matters (issue #16).

:data:`SOURCES` maps every claim id to a :class:`~dqverify.proofs.authoring.Source`: the OCR'd
text ``002_b9cadaf629cca398.txt`` (``shared/papers/``), the paper's label, the line span where the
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

FILE = "002_b9cadaf629cca398.txt"

SOURCES: dict[str, Source] = {
    'sdqo:eq4': Source(file=FILE, page=4, equation='(4)', lines=(73, 77),
                          quote='then \\hat{q} is a dual number'),
    'sdqo:eq6': Source(file=FILE, page=4, equation='(6)', lines=(99, 105),
                          quote='qq_d^* + q_dq^* = q^*q_d + q_d^*q = 0. \\quad (6)'),
    'sdqo:eq7': Source(file=FILE, page=5, equation='(7)', lines=(107, 113),
                          quote='\\hat{q} = q + \\frac{\\epsilon}{2}qp^b, \\quad (7)'),
    'sdqo:eq8': Source(file=FILE, page=5, equation='(8)', lines=(115, 119),
                          quote='r^n = q^*r^oq, \\quad (8)'),
    'sdqo:eq1': Source(file=FILE, page=3, equation='(1), (2)', lines=(53, 59),
                          quote='\\ln q = \\frac{\\theta}{2}x. \\quad (2)'),
    'sdqo:eq5': Source(file=FILE, page=4, equation='(5)', lines=(79, 83),
                          quote='which is a dual number.'),
    'sdqo:eq9': Source(file=FILE, page=5, equation='(9)', lines=(121, 123),
                          quote='\\ln \\hat{q} = \\frac{1}{2}(\\theta x + \\epsilon p^b). \\quad (9)'),
    'sdqo:eq9/corrected': Source(file=FILE, page=5, equation='(9)', lines=(121, 123),
                                    quote='\\ln \\hat{q} = \\frac{1}{2}(\\theta x + \\epsilon p^b). \\quad (9)'),
    'sdqo:eq10': Source(file=FILE, page=6, equation='(10), (11)', lines=(131, 137),
                           quote='its 2-norm is defined as'),
    'sdqo:thm2.1': Source(file=FILE, page=7, equation='Theorem 2.1, (13)-(14)', lines=(169, 177),
                             quote='Then there are unitary matrix'),
    'sdqo:thm2.2': Source(file=FILE, page=7, equation='Theorem 2.2', lines=(179, 179),
                             quote='has exactly n eigenvalues, which are all dual numbers'),
    'sdqo:sec3/magnitude': Source(file=FILE, page=9, equation='Section 3, after Proposition 3.1', lines=(227, 227),
                                     quote='By (5), the magnitude function is also a standard quaternion function.'),
    'sdqo:sec3/2-norm': Source(file=FILE, page=9, equation='Section 3, after Proposition 3.1', lines=(227, 227),
                                  quote='the 2-norm function is also a standard quaternion function'),
    'sdqo:sec3/eigenvalue': Source(file=FILE, page=9, equation='Section 3, after Proposition 3.1', lines=(227, 227),
                                      quote='is the k th largest eigenvalue of A'),
    'sdqo:thm3.2': Source(file=FILE, page=9, equation='Theorem 3.2', lines=(231, 231),
                             quote='Then their sum, product, minimum and maximum functions are still standard'),
    'sdqo:cor3.3': Source(file=FILE, page=10, equation='Corollary 3.3', lines=(253, 253),
                             quote='are m standard dual quaternion functions'),
    'sdqo:cor3.4': Source(file=FILE, page=10, equation='Corollary 3.4', lines=(255, 255),
                             quote='is still a standard dual quaternion function'),
    'sdqo:thm3.5': Source(file=FILE, page=10, equation='Theorem 3.5', lines=(257, 257),
                             quote='Then its logarithm and exponential functions are still standard'),
    'sdqo:thm3.5/unit-not-needed': Source(file=FILE, page=10, equation='Theorem 3.5', lines=(257, 257),
                                             quote='is a standard unit dual quaternion function'),
    'sdqo:thm3.6': Source(file=FILE, page=10, equation='Theorem 3.6', lines=(277, 277),
                             quote='Then their composite function'),
    'sdqo:sec3/power': Source(file=FILE, page=9, equation='Section 3, after Proposition 3.1', lines=(227, 227),
                                 quote='A simple example is the power function.'),
    'sdqo:sec3/power-formula': Source(file=FILE, page=9, equation='Section 3, after Proposition 3.1', lines=(227, 227),
                                         quote='= x^m + m\\epsilon x^{m-1}x_d'),
    'sdqo:sec3/power-formula/corrected': Source(file=FILE, page=9, equation='Section 3, after Proposition 3.1', lines=(227, 227),
                                                   quote='= x^m + m\\epsilon x^{m-1}x_d'),
    'sdqo:prop3.1': Source(file=FILE, page=8, equation='Proposition 3.1, (15)-(17)', lines=(205, 213),
                              quote='This proposition holds by the definition of global optimal solutions'),
    'sdqo:prop3.1/corrected': Source(file=FILE, page=8, equation='Proposition 3.1, (15)-(17)', lines=(205, 213),
                                        quote='Then \\mathbf{x}^{opt} is a global optimal solution of **QOPI**'),
    'sdqo:prop3.1/converse': Source(file=FILE, page=8, equation='Proposition 3.1, the converse', lines=(215, 223),
                                       quote='However, the inverse of this proposition is not true.'),
    'sdqo:thm4.1': Source(file=FILE, page=11, equation='Theorem 4.1, (19)-(21)', lines=(293, 301),
                             quote='is a global optimal solution of **EQSDQO** (19)'),
    'sdqo:sec3/cross-references': Source(file=FILE, page=9, equation='Section 3, after Proposition 3.1', lines=(227, 227),
                                            quote='By Theorem 2.3, this is also a standard dual quaternion function.'),
    'sdqo:eq26': Source(file=FILE, page=12, equation='(26), (27)', lines=(335, 343),
                           quote='we may rewrite (23) and (25) as'),
    'sdqo:eq28': Source(file=FILE, page=12, equation='(28), (29)', lines=(343, 351),
                           quote='they are equality constrained standard dual quaternion optimization problems'),
    'sdqo:sec5/two-stage': Source(file=FILE, page=12, equation='Section 5, after (29)', lines=(351, 351),
                                     quote='Hence, they can be solved by the method proposed in the last section.'),
    'sdqo:sec5/two-stage/corrected': Source(file=FILE, page=12, equation='Section 5, after (29)', lines=(351, 351),
                                               quote='Hence, they can be solved by the method proposed in the last section.'),
}

SEVERITY: dict[str, tuple[str, str]] = {
    'sdqo:eq9': (
        'substantive',
        'false unless p^b is parallel to the axis x: the dual part of exp(a + eps b) is the integral of '
        'e^{sa} b e^{(1-s)a} over [0, 1], so (9) holds only in that special case (eq9/corrected); Theorem '
        '3.5, which cites it, still holds'),
    'sdqo:sec3/power-formula': (
        'substantive',
        'false for dual quaternions, since x and x_d need not commute: the dual part is sum_j x^j x_d '
        'x^(m-1-j), a different formula (sec3/power-formula/corrected); the conclusion drawn from it, '
        'that the power is standard, survives (sec3/power)'),
    'sdqo:prop3.1': (
        'substantive',
        'QOPI (16) ignores whether a standard part admits a feasible dual part: with h^(x^) = x^2 (x - 1) '
        '+ eps, x = 0 solves QOPI but no x^ with standard part 0 is feasible; the corrected form '
        'restricts QOPI to dual-feasible standard parts'),
    'sdqo:sec3/cross-references': (
        'presentational',
        'a wrong reference: the paper has no Theorem 2.3; the fact it is cited for (the k-th eigenvalue '
        'is standard) follows from Theorem 2.1 and holds (sec3/eigenvalue)'),
    'sdqo:sec5/two-stage': (
        'substantive',
        'stage 2 of Theorem 4.1 minimizes the dual part of the objective, which is constant over the dual '
        'parts allowed by (6), so every translation is optimal and the method does not determine it; '
        'least squares of the dual residual does (sec5/two-stage/corrected)'),
}


def annotate(claims: list[Claim]) -> list[Claim]:
    """The claims with their source and, for the refuted ones, their severity (:func:`with_provenance`)."""
    return with_provenance(claims, SOURCES, SEVERITY)
