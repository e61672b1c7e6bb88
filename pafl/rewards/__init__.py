"""Reward terms (pure batched functions, registered by name) and the one composer that weights them."""

from pafl.rewards import terms  # noqa: F401  (registers the paper's terms)
from pafl.rewards.composer import RewardComposer, RewardState

__all__ = ["RewardComposer", "RewardState"]
