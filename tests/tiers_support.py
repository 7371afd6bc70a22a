"""Helpers to compare a tier's answer with an exact reference, honestly per tier."""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from dqverify.numeric import EXACT, FLOAT64, ball_tier, mp_tier, to_fraction

TIERS = [FLOAT64, mp_tier(40), EXACT, ball_tier(200)]
TIER_IDS = [t.describe() for t in TIERS]


def tolerance(tier, scale: float = 1.0) -> Fraction:
    """The error a rounding tier's answer may carry against exact: 8 fewer digits than the tier
    holds (float64: 17 - 8 = 9, so 1e-9; mp at 40 digits: 1e-32); 0 for exact and ball answers,
    which are compared exactly or by containment."""
    if tier.is_exact or tier.encloses:
        return Fraction(0)
    return Fraction(1, 10 ** (int(tier.digits) - 8)) * Fraction(scale)


def assert_matches_exact(tier, values: np.ndarray, exact: np.ndarray, scale: float = 1.0) -> None:
    """Exact tier: equal.  Ball: every ball contains the exact value.  Float tiers: within tolerance."""
    assert values.shape == exact.shape
    for got, want in zip(values.flat, exact.flat):
        want = to_fraction(want)
        if tier.is_exact:
            assert to_fraction(got) == want
        elif tier.encloses:
            # exact containment test: |mid - want| <= rad, all in rationals
            assert abs(to_fraction(got) - want) <= to_fraction(got.rad()), (got, want)
        else:
            assert abs(to_fraction(got) - want) <= tolerance(tier, scale), (got, want)
