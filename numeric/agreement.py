"""Agreement between tiers, in decimal digits.

``agreement_digits(a, b)`` is ``-log10(max|a - b| / max(max|b|, tiny))``, capped at the
digits the coarser of the two tiers carries (:attr:`numeric.tiers.Tier.digits`: no answer agrees
to more digits than its tier holds); 0 when they disagree in the leading digit.

>>> from dqverify.numeric import EXACT, FLOAT64, DQMatrix, mp_tier
>>> X = DQMatrix.from_entries([[[1, 2, 3, 4, 5, 6, 7, 8]]], EXACT)
>>> agreement_digits(X.to_tier(FLOAT64), X)
17.0
>>> agreement_digits(X.to_tier(mp_tier(30)), X) == mp_tier(30).digits == 30
True
"""
from __future__ import annotations

import math
from fractions import Fraction

from .matrices import _Hyper
from .tiers import to_fraction

__all__ = ["agreement_digits"]


def agreement_digits(candidate: _Hyper, reference: _Hyper) -> float:
    """Decimal digits to which ``candidate`` agrees with ``reference`` (relative to its size)."""
    if candidate.shape != reference.shape:
        raise ValueError(f"shapes differ: {candidate.shape} and {reference.shape}")
    a = [to_fraction(v) for v in candidate.data.flat]
    b = [to_fraction(v) for v in reference.data.flat]
    error = max((abs(x - y) for x, y in zip(a, b)), default=Fraction(0))
    scale = max((abs(y) for y in b), default=Fraction(0))
    cap = min(candidate.tier.digits, reference.tier.digits)
    if error == 0:
        return cap
    relative = error / scale if scale else error
    return max(0.0, min(cap, -math.log10(float(relative))))
