"""An example pafl plugin: one reward term, registered through the ``pafl.plugins`` entry point."""

import torch

from pafl.registry import REWARDS
from pafl.rewards import RewardState


@REWARDS.register("yaw_rate")
def yaw_rate(state: RewardState, deadband: float = 0.0) -> torch.Tensor:
    """|omega_z| beyond ``deadband`` (rad/s): give it a negative weight to keep the camera steady."""
    return (state.omega[:, 2].abs() - deadband).clamp(min=0.0)
