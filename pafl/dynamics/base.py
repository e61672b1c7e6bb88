"""The dynamics contract: quadrotor parameters, batched state, and the backend interface.

Every backend takes the same action, collective thrust + body rates (CTBR), tracks it with the same
body-rate controller and thrust allocation with per-motor limits, passes it through first-order
motors and advances a rigid body at a physics substep finer than the control step. State tensors
have leading dimension ``num_envs``; quaternions follow :mod:`pafl.math3d`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, fields

import torch

from pafl.registry import from_section
from pafl.schema import NONNEG, POS, ranged, triple

GRAVITY = 9.81  # m/s^2, along world -z


@dataclass(frozen=True)
class QuadParams:
    """A quadrotor model (X configuration), SI units; read from ``configs/quad/*.yaml``.

    Attributes:
        mass: kg. arm_length: m, centre to motor. inertia: diagonal, kg m^2.
        thrust_min, thrust_max: per motor, N. torque_coeff: rotor drag torque / thrust, m.
        motor_tau: first-order motor time constant, s.
        omega_max: body-rate command limits (roll, pitch, yaw), rad/s.
        rate_gain: body-rate controller proportional gains, 1/s.
        drag: linear drag, N per m/s (isotropic, world frame).
    """

    mass: float = ranged(rule=POS)
    arm_length: float = ranged(rule=POS)
    inertia: tuple[float, float, float] = ranged(rule=triple(POS))
    thrust_min: float = ranged(rule=NONNEG)
    thrust_max: float = ranged(rule=POS)
    torque_coeff: float = ranged(rule=POS)
    motor_tau: float = ranged(rule=POS)
    omega_max: tuple[float, float, float] = ranged(rule=triple(POS))
    rate_gain: tuple[float, float, float] = ranged((20.0, 20.0, 10.0), triple(POS))
    drag: float = ranged(0.0, NONNEG)
    name: str = field(default="quad", compare=False)

    @classmethod
    def from_dict(cls, d: dict) -> QuadParams:
        kw = {k: tuple(v) if isinstance(v, (list, tuple)) else v for k, v in d.items()}
        return from_section(cls, kw, "quad", ValueError)

    @property
    def max_total_thrust(self) -> float:
        return 4.0 * self.thrust_max

    @property
    def hover_thrust(self) -> float:
        return self.mass * GRAVITY

    @property
    def a_max(self) -> float:
        """Largest mass-normalised collective thrust, m/s^2 (the point-mass bound uses it)."""
        return self.max_total_thrust / self.mass

    def allocation(self) -> torch.Tensor:
        """``(4, 4)`` map from motor thrusts to ``[T, tau_x, tau_y, tau_z]``.

        Motors sit at ``arm_length`` on the diagonals: front-left (+x,+y), back-left, back-right,
        front-right, spinning so that their drag torques alternate in sign.
        """
        a = self.arm_length / math.sqrt(2.0)
        x = torch.tensor([a, -a, -a, a])
        y = torch.tensor([a, a, -a, -a])
        spin = torch.tensor([1.0, -1.0, 1.0, -1.0])
        return torch.stack((torch.ones(4), y, -x, self.torque_coeff * spin))


@dataclass
class QuadState:
    """Batched vehicle state, leading dimension ``num_envs``.

    Attributes:
        pos: ``(N, 3)`` m, world. vel: ``(N, 3)`` m/s, world. quat: ``(N, 4)`` body->world.
        omega: ``(N, 3)`` rad/s, body. motor: ``(N, 4)`` actual motor thrusts, N.
    """

    pos: torch.Tensor
    vel: torch.Tensor
    quat: torch.Tensor
    omega: torch.Tensor
    motor: torch.Tensor

    @classmethod
    def zeros(cls, num_envs: int, device: str | torch.device) -> QuadState:
        z = lambda n: torch.zeros(num_envs, n, device=device)  # noqa: E731
        s = cls(z(3), z(3), z(4), z(3), z(4))
        s.quat[:, 0] = 1.0
        return s

    def clone(self) -> QuadState:
        return QuadState(*(getattr(self, f.name).clone() for f in fields(self)))

    def tensors(self) -> dict[str, torch.Tensor]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


class Dynamics(ABC):
    """A batched dynamics backend.

    Args:
        quad: the vehicle model.
        num_envs: batch size.
        dt: control period, s (the physics runs ``substeps`` steps inside it).
        substeps: physics steps per control step.
        device: torch device of the state.
    """

    def __init__(self, quad: QuadParams, num_envs: int, dt: float, substeps: int, device: str | torch.device):
        if substeps < 1 or dt <= 0:
            raise ValueError("dynamics: need dt > 0 and substeps >= 1")
        self.quad, self.num_envs, self.dt, self.substeps = quad, num_envs, dt, substeps
        self.device = torch.device(device)
        self.state = QuadState.zeros(num_envs, self.device)
        self._omega_max = torch.tensor(quad.omega_max, device=self.device)

    def action_to_ctbr(self, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Normalised actions ``(N, 4)`` in [-1, 1] -> collective thrust ``(N,)`` N, body rates ``(N, 3)``.

        ``a0 = -1`` is zero thrust and ``+1`` the full ``4 * thrust_max``; ``a1..3`` scale ``omega_max``.
        """
        a = action.clamp(-1.0, 1.0)
        thrust = 0.5 * (a[:, 0] + 1.0) * self.quad.max_total_thrust
        rates = a[:, 1:4] * self._omega_max
        return thrust, rates

    def hover_action(self, n: int) -> torch.Tensor:
        """``(n, 4)`` normalised action that holds hover."""
        a = torch.zeros(n, 4, device=self.device)
        a[:, 0] = 2.0 * self.quad.hover_thrust / self.quad.max_total_thrust - 1.0
        return a

    def reset(self, env_ids: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor,
              vel: torch.Tensor | None = None, omega: torch.Tensor | None = None) -> None:
        """Place envs ``env_ids`` at the given state; motors start at the hover thrust."""
        s = self.state
        s.pos[env_ids] = pos
        s.quat[env_ids] = quat / quat.norm(dim=-1, keepdim=True)
        s.vel[env_ids] = 0.0 if vel is None else vel
        s.omega[env_ids] = 0.0 if omega is None else omega
        s.motor[env_ids] = self.quad.hover_thrust / 4.0

    @abstractmethod
    def step(self, thrust: torch.Tensor, rates: torch.Tensor) -> None:
        """Advance every env by one control period under CTBR commands ``(N,)`` N and ``(N, 3)`` rad/s."""

    def load_obstacles(self, geometry) -> None:
        """Give the backend the world's obstacles (a :class:`~pafl.geometry.Geometry`); a backend with its
        own collision engine builds them there. The default ignores them (the env checks contact itself)."""
        return None

    def contacts(self) -> torch.Tensor | None:
        """``(N,)`` bool: obstacle contact the backend's engine saw during the last step; None without an engine."""
        return None
