"""Agreement between tiers, in decimal digits.

``agreement_digits(a, b)`` is ``-log10(max|a - b| / max(max|b|, tiny))``, capped at the
precision of the better tier; 0 when they disagree in the leading digit.

>>> from dqverify.numeric import EXACT, FLOAT64, DQMatrix
>>> X = DQMatrix.from_entries([[[1, 2, 3, 4, 5, 6, 7, 8]]], EXACT)
>>> agreement_digits(X.to_tier(FLOAT64), X)
17.0
"""
from __future__ import annotations

import math
from fractions import Fraction

from .matrices import _Hyper
from .tiers import to_fraction

__all__ = ["agreement_digits", "MAX_DIGITS"]

#: Reported when two values agree exactly.
MAX_DIGITS = {"float64": 17.0, "mp": None, "exact": math.inf, "ball": None}


def _cap(tier) -> float:
    if tier.name == "float64":
        return 17.0
    if tier.name == "mp":
        return float(tier.dps)
    if tier.name == "ball":
        return float(math.floor(tier.prec * math.log10(2)))
    return math.inf


def agreement_digits(candidate: _Hyper, reference: _Hyper) -> float:
    """Decimal digits to which ``candidate`` agrees with ``reference`` (relative to its size)."""
    if candidate.shape != reference.shape:
        raise ValueError(f"shapes differ: {candidate.shape} and {reference.shape}")
    a = [to_fraction(v) for v in candidate.data.flat]
    b = [to_fraction(v) for v in reference.data.flat]
    error = max((abs(x - y) for x, y in zip(a, b)), default=Fraction(0))
    scale = max((abs(y) for y in b), default=Fraction(0))
    cap = min(_cap(candidate.tier), _cap(reference.tier))
    if error == 0:
        return cap
    relative = error / scale if scale else error
    return max(0.0, min(cap, -math.log10(float(relative))))
