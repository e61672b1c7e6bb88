"""How the policy's four commands reach the vehicle (``env.action``), one registered entry each.

The env turns the policy's normalised action into collective thrust and body rates (CTBR,
:meth:`pafl.dynamics.base.Dynamics.action_to_ctbr`), then hands the rates to the configured map:

* ``ctbr`` (default): the rates as commanded: every Table I policy's, and the paper's.
* ``yaw_to_velocity``: yaw hard-wired to the direction of flight, as DiffPhysDrone and DiffAero fix it instead of
  rewarding it (issue "Perceive, don't memorise (2 of 2)"): the policy keeps its thrust and its authority about the
  horizontal axes, but the rate about the world's vertical is set to turn the heading ψ (body x projected on the
  horizontal plane, the camera's heading) towards the horizontal velocity's direction ψ_v, ``gain · wrap(ψ_v − ψ)``
  rad/s within the drone's yaw rate limit, and zero below ``min_speed``. With ω the commanded body rates and R = R(q),
  the world-frame rate is ``R ω``; the map replaces its vertical component: ``ω' = ω + (ψ̇ − (R ω)_z) Rᵀ e_z``.
"""

from __future__ import annotations

import torch

from pafl.math3d import wrap_angle
from pafl.registry import ACTIONS


@ACTIONS.register("ctbr")
class BodyRates:
    """The policy's body rates, unchanged."""

    def __init__(self, omega_max: torch.Tensor) -> None:
        del omega_max

    def __call__(self, rates: torch.Tensor, rot: torch.Tensor, vel: torch.Tensor) -> torch.Tensor:
        return rates


@ACTIONS.register("yaw_to_velocity")
class YawToVelocity:
    """The rate about the world's vertical set to point the heading along the horizontal velocity.

    Args:
        omega_max: ``(3,)`` rad/s, the drone's body-rate limits (provided by the env); the vertical rate stays
            within the yaw limit, and every body rate of the result within its own.
        gain: 1/s, yaw rate per radian of heading error.
        min_speed: m/s of horizontal speed below which the vertical rate is zero (the direction is undefined).
    """

    def __init__(self, omega_max: torch.Tensor, gain: float = 4.0, min_speed: float = 0.5) -> None:
        if not gain > 0.0:
            raise ValueError(f"env.action.gain={gain}: a yaw gain > 0 (1/s)")
        if not min_speed >= 0.0:
            raise ValueError(f"env.action.min_speed={min_speed}: a speed >= 0 (m/s)")
        self.omega_max = torch.as_tensor(omega_max, dtype=torch.float32)
        self.gain, self.min_speed = float(gain), float(min_speed)

    def yaw_rate(self, rot: torch.Tensor, vel: torch.Tensor) -> torch.Tensor:
        """``(N,)`` rad/s: the vertical rate that turns the heading towards the horizontal velocity."""
        heading = torch.atan2(rot[:, 1, 0], rot[:, 0, 0])
        error = wrap_angle(torch.atan2(vel[:, 1], vel[:, 0]) - heading)
        limit = float(self.omega_max[2])
        rate = (self.gain * error).clamp(-limit, limit)
        return torch.where(vel[:, :2].norm(dim=-1) >= self.min_speed, rate, torch.zeros_like(rate))

    def __call__(self, rates: torch.Tensor, rot: torch.Tensor, vel: torch.Tensor) -> torch.Tensor:
        vertical = torch.einsum("nj,nj->n", rot[:, 2, :], rates)  # (R ω)_z
        out = rates + (self.yaw_rate(rot, vel) - vertical)[:, None] * rot[:, 2, :]
        limit = self.omega_max.to(rates.device)
        return torch.maximum(torch.minimum(out, limit), -limit)
