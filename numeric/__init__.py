"""Numeric engine of dqverify: tiers, quaternion and dual quaternion matrices, linear algebra."""
from .matrices import DQMatrix, QMatrix, quaternion_unit
from .qlinalg import left_projector, penrose_residuals, quaternion_pinv, quaternion_rank, right_projector
from .tiers import (
    EXACT,
    FLOAT64,
    TIER_NAMES,
    BallTier,
    ExactTier,
    Float64Tier,
    MpTier,
    Tier,
    TierMismatchError,
    ball_tier,
    mp_tier,
    tier_by_name,
    to_fraction,
)

__all__ = [
    "DQMatrix", "QMatrix", "quaternion_unit",
    "quaternion_rank", "quaternion_pinv", "penrose_residuals", "left_projector", "right_projector",
    "Tier", "Float64Tier", "MpTier", "ExactTier", "BallTier", "FLOAT64", "EXACT", "TIER_NAMES", "TierMismatchError",
    "mp_tier", "ball_tier", "tier_by_name", "to_fraction",
]
