"""An example pafl plugin, registered through the ``pafl.plugins`` entry point: three reward terms and a layout family
of drawn worlds (``slalom``), and (through the ``pafl.configs`` entry point) the config group options
``reward=altitude_hold``, ``world=drawn_slalom`` and the experiment ``experiment=altitude_hold`` that use them
(``pafl_example_plugin/configs/``)."""

import numpy as np
import torch

from pafl.registry import GENERATORS, REWARDS
from pafl.rewards import RewardState
from pafl.worlds.families import GeneratorError
from pafl.worlds.world import Case, World, geometry_from_lists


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


# ---------------------------------------------------------------------- a layout family for drawn worlds
@GENERATORS.register("slalom")
def slalom(rng: np.random.Generator, length: float = 20.0, width: float = 6.0, height: float = 3.0,
           fences: int = 4, gap: float = 1.4) -> World:
    """A corridor along x crossed by ``fences`` rows of poles, each open by a ``gap`` (m) on alternating sides, so
    the vehicle weaves; the gap's place along each fence is drawn. One case, end to end (``world=drawn_slalom``)."""
    if not (isinstance(fences, int) and fences >= 1):
        raise GeneratorError(f"world.family.fences={fences!r}: must be an integer >= 1")
    if not 0.8 < gap < width - 1.0:
        raise GeneratorError(f"world.family.gap={gap!r}: must lie in (0.8, {width - 1.0}) m")
    hw, poles = 0.5 * width, []
    for k in range(fences):
        x = (k + 1) * length / (fences + 1)
        side = 1.0 if k % 2 else -1.0
        centre = side * rng.uniform(0.3 * hw, hw - 0.5 * gap - 0.2)  # the gap's centre, on this fence's side
        for y in np.arange(-hw + 0.2, hw, 0.35):
            if abs(y - centre) > 0.5 * gap:
                poles.append([x, float(y), 0.08, 0.0, height])
    plates = [[0.5 * length, 0.0, 0.05, 0.5 * length, hw, 0.05, 0.0],
              [0.5 * length, 0.0, height - 0.05, 0.5 * length, hw, 0.05, 0.0]]
    case = Case("case0", (1.0, 0.0, 1.3), (length - 1.0, 0.0, 1.3), start_yaw=0.0, source="slalom")
    return World("slalom", geometry_from_lists(poles, plates, []), (0.0, -hw, 0.0), (length, hw, height), [case],
                 episode_time_s=5.0)
