"""An example pafl plugin, registered through the ``pafl.plugins`` entry point: three reward terms, and (through
the ``pafl.configs`` entry point) the config group option ``reward=altitude_hold`` and the experiment
``experiment=altitude_hold`` that use them (``pafl_example_plugin/configs/``)."""

import torch

from pafl.registry import REWARDS
from pafl.rewards import RewardState


@REWARDS.register("yaw_rate")
def yaw_rate(state: RewardState, deadband: float = 0.0) -> torch.Tensor:
    """|omega_z| beyond ``deadband`` (rad/s): give it a negative weight to keep the camera steady."""
    return (state.omega[:, 2].abs() - deadband).clamp(min=0.0)


@REWARDS.register("altitude_error")
def altitude_error(state: RewardState, z_ref: float = 1.3) -> torch.Tensor:
    """|z - z_ref| (m): give it a negative weight to hold an altitude."""
    return (state.pos[:, 2] - z_ref).abs()


@REWARDS.register("tilt")
def tilt(state: RewardState) -> torch.Tensor:
    """1 - cos(tilt): 0 level, 1 on the side (body z against world z, the entry R_22 of R(q))."""
    return 1.0 - state.rot[:, 2, 2]
