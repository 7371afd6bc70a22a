"""Helpers to compare a tier's answer with an exact reference, honestly per tier."""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from dqverify.numeric import EXACT, FLOAT64, ball_tier, mp_tier, to_fraction

TIERS = [FLOAT64, mp_tier(40), EXACT, ball_tier(200)]
TIER_IDS = [t.describe() for t in TIERS]


def tolerance(tier, scale: float = 1.0) -> Fraction:
    if tier.name == "float64":
        return Fraction(1, 10**9) * Fraction(scale)
    if tier.name == "mp":
        return Fraction(1, 10 ** (tier.dps - 8)) * Fraction(scale)
    return Fraction(0)


def assert_matches_exact(tier, values: np.ndarray, exact: np.ndarray, scale: float = 1.0) -> None:
    """Exact tier: equal.  Ball: every ball contains the exact value.  Float tiers: within tolerance."""
    assert values.shape == exact.shape
    for got, want in zip(values.flat, exact.flat):
        want = to_fraction(want)
        if tier.name == "exact":
            assert to_fraction(got) == want
        elif tier.name == "ball":
            # exact containment test: |mid - want| <= rad, all in rationals
            assert abs(to_fraction(got) - want) <= to_fraction(got.rad()), (got, want)
        else:
            assert abs(to_fraction(got) - want) <= tolerance(tier, scale), (got, want)
