"""The action path every backend shares: body-rate controller -> thrust allocation -> motors.

One physics substep of it, batched in torch: the body-rate P controller with gyroscopic
feed-forward gives a torque command, the allocation inverse turns ``[T, tau]`` into per-motor
thrusts clamped to ``[thrust_min, thrust_max]``, and the motors follow that command as exact
first-order lags. What a backend does with the resulting wrench (integrate it in torch, or hand it
to a rigid-body engine) is its own business.
"""

from __future__ import annotations

import math

import torch

from pafl.dynamics.base import QuadParams


class RotorController:
    """Rate controller, allocation with per-motor limits and first-order motors for one ``h``.

    Args:
        quad: the vehicle model.
        h: physics substep, s (the motor lag is exact for a command held over ``h``).
        device: torch device of the batched tensors.
    """

    def __init__(self, quad: QuadParams, h: float, device: str | torch.device):
        alloc = quad.allocation()
        self.quad = quad
        self.alloc_t = alloc.T.contiguous().to(device)  # motor (N,4) @ -> wrench (N,4)
        self.alloc_inv_t = torch.linalg.inv(alloc).T.contiguous().to(device)
        self.inertia = torch.tensor(quad.inertia, device=device)
        self.gain = torch.tensor(quad.rate_gain, device=device)
        self.motor_keep = math.exp(-h / quad.motor_tau)

    def gyro(self, omega: torch.Tensor) -> torch.Tensor:
        """Gyroscopic term ``omega x J omega``, ``(N, 3)`` N m."""
        return torch.cross(omega, self.inertia * omega, dim=-1)

    def step(self, thrust: torch.Tensor, rates: torch.Tensor, omega: torch.Tensor,
             motor: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """One substep of the action path.

        Args:
            thrust: ``(N,)`` commanded collective thrust, N. rates: ``(N, 3)`` commanded body rates, rad/s.
            omega: ``(N, 3)`` body rates now, rad/s. motor: ``(N, 4)`` motor thrusts now, N.

        Returns:
            ``motor`` ``(N, 4)`` after the substep, the wrench ``(N, 4)`` ``[T, tau_x, tau_y, tau_z]``
            they produce (N, N m, body frame), and the gyroscopic term ``(N, 3)`` used in the command.
        """
        q = self.quad
        gyro = self.gyro(omega)
        tau_cmd = self.inertia * self.gain * (rates - omega) + gyro
        wrench_cmd = torch.cat((thrust[:, None], tau_cmd), dim=-1)
        motor_cmd = (wrench_cmd @ self.alloc_inv_t).clamp(q.thrust_min, q.thrust_max)
        motor = motor_cmd + (motor - motor_cmd) * self.motor_keep
        return motor, motor @ self.alloc_t, gyro
