"""Guard ``recovery``: take over on excessive tilt, low altitude while descending, or a predicted
contact, then brake and hover with a state-based controller (the paper's HITL safety controller).

Watcher (true state, every control step), any of:

* ``tilt``: the thrust axis more than ``max_tilt_deg`` from world up;
* ``low``: below ``min_height`` above the floor of the flight volume while descending, or predicted
  there within ``horizon_s`` at the current vertical speed;
* ``contact``: the straight segment ``p -> p + v horizon_s`` comes within ``clearance`` of an
  obstacle. The flight volume's sides are not obstacles here: in the shipped worlds they are no
  walls, and goals lie so close to them (Columns: 2.5 m) that every fast arrival would fire.

Recovery (normalised CTBR from the state, nominal model): a desired acceleration that brakes the
velocity (``brake_gain``), holds the altitude of the take-over (at least ``min_height +
hold_margin``) with a PD loop, and pushes away from obstacles nearer than ``repel_distance``:
along the SDF gradient where it is, and sideways from the obstacle nearest to its straight path
of the next ``dodge_horizon_s``; gravity compensated; vertical demand first, the horizontal share
limited by what ``0.9 a_max`` leaves. The thrust axis is turned towards it at ``attitude_gain`` (body rates, yaw
rate 0), and the collective thrust is the demand projected on the current thrust axis.
"""

from __future__ import annotations

import math

import torch

from pafl.dynamics import QuadParams, QuadState
from pafl.dynamics.base import GRAVITY
from pafl.guards.base import Guard
from pafl.math3d import quat_to_matrix
from pafl.registry import GUARDS
from pafl.worlds import World

_SDF_STEP = 0.02  # m, central differences of the SDF gradient
_THRUST_SHARE = 0.9  # of a_max the recovery may demand
_DODGE_SAMPLES = 11  # points along the predicted straight path
_FREE_RANGE_M, _FREE_STEP_M = 30.0, 0.05  # free distance ahead: how far and how finely it is sampled


@GUARDS.register("recovery")
class RecoveryGuard(Guard):
    """Watcher + brake-and-hover controller.

    Args:
        quad, world, num_envs, device: see :class:`~pafl.guards.base.Guard`.
        max_tilt_deg: tilt that triggers, deg. min_height: m above the flight volume's floor.
        horizon_s: look-ahead of the low and contact predictions, s. clearance: m, predicted contact distance.
        brake_gain: 1/s, horizontal velocity feedback. height_gains: (P 1/s^2, D 1/s) of the altitude hold.
        hold_margin: m, the hold altitude is at least ``min_height + hold_margin``.
        repel_distance: m, obstacles nearer than this push the vehicle away. repel_gain: 1/s^2.
        dodge_horizon_s: s, look-ahead along the velocity for the sideways push.
        attitude_gain: 1/s, thrust-axis error -> body rate.
    """

    def __init__(self, quad: QuadParams, world: World, num_envs: int, device: str | torch.device = "cpu",
                 max_tilt_deg: float = 100.0, min_height: float = 0.5, horizon_s: float = 0.3,
                 clearance: float = 0.15, brake_gain: float = 8.0, height_gains: tuple[float, float] = (6.0, 4.0),
                 hold_margin: float = 0.3, repel_distance: float = 0.5, repel_gain: float = 60.0,
                 dodge_horizon_s: float = 0.5, attitude_gain: float = 10.0):
        super().__init__(quad, world, num_envs, device)
        if not (0 < max_tilt_deg <= 180 and horizon_s >= 0 and clearance >= 0 and min_height >= 0):
            raise ValueError("guard 'recovery': need 0 < max_tilt_deg <= 180, horizon_s, clearance, min_height >= 0")
        self.cos_tilt = math.cos(math.radians(max_tilt_deg))
        self.min_height, self.horizon_s, self.clearance = min_height, horizon_s, clearance
        self.brake_gain, (self.kp_z, self.kd_z) = brake_gain, tuple(height_gains)
        self.hold_margin, self.repel_distance, self.repel_gain = hold_margin, repel_distance, repel_gain
        self.attitude_gain, self.dodge_horizon_s = attitude_gain, dodge_horizon_s
        self.floor = float(world.bounds_min[2])
        self.z_hold = torch.zeros(num_envs, device=self.device)
        self._omega_max = torch.tensor(quad.omega_max, device=self.device)

    # ------------------------------------------------------------------ watcher
    def watch(self, state: QuadState) -> torch.Tensor:
        p, v = state.pos, state.vel
        up = quat_to_matrix(state.quat)[:, 2, 2]  # world-z component of the thrust axis
        tilt = up < self.cos_tilt
        height = p[:, 2] - self.floor
        low = (v[:, 2] < 0) & ((height < self.min_height) | (height + v[:, 2] * self.horizon_s < self.min_height))
        ahead = p + v * self.horizon_s
        contact = ~self.world.geometry.segment_clear(p, ahead, self.clearance)
        bits = [tilt, low, contact]
        return sum(b.long() << i for i, b in enumerate(bits))

    def take_over(self, state: QuadState, new: torch.Tensor) -> None:
        self.z_hold[new] = state.pos[new, 2].clamp(min=self.floor + self.min_height + self.hold_margin)
        self.margin[new] = self.free_distance(state.pos[new], state.vel[new]) - self.stop_distance(
            state.vel[new], state.quat[new])

    def free_distance(self, p: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
        """``(M,)`` m along the velocity until within ``clearance`` of an obstacle or out of the volume."""
        s = torch.arange(0.0, _FREE_RANGE_M, _FREE_STEP_M, device=p.device)
        v_hat = v / v.norm(dim=-1, keepdim=True).clamp(min=1e-6)
        ray = p[:, None] + s[None, :, None] * v_hat[:, None]  # (M, S, 3)
        flat = ray.reshape(-1, 3)
        blocked = ((self.world.geometry.sdf(flat) < self.clearance) | ~self.world.inside_bounds(flat))
        blocked = blocked.reshape(len(p), len(s))
        first = torch.where(blocked.any(-1), blocked.float().argmax(-1), len(s) - 1)
        return s[first]

    def stop_distance(self, v: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
        """``(M,)`` least distance to a stop: turn the thrust axis to full braking at ``omega_max``, then
        brake with all the horizontal thrust that full thrust leaves after gravity (nominal model)."""
        a_max = self.quad.a_max
        a_brake = math.sqrt(max(a_max**2 - GRAVITY**2, 1e-6))
        speed = v.norm(dim=-1)
        v_hat = v / speed[:, None].clamp(min=1e-6)
        brake_axis = -a_brake * v_hat
        brake_axis[:, 2] += GRAVITY
        brake_axis = brake_axis / brake_axis.norm(dim=-1, keepdim=True)
        turn = torch.acos((quat_to_matrix(quat)[:, :, 2] * brake_axis).sum(-1).clamp(-1.0, 1.0))
        return speed * turn / max(self.quad.omega_max[:2]) + speed**2 / (2 * a_brake)

    # ------------------------------------------------------------------ recovery controller
    def desired_acceleration(self, state: QuadState) -> torch.Tensor:
        """``(N, 3)`` world acceleration the recovery asks of the thrust (gravity included), m/s^2."""
        p, v = state.pos, state.vel
        a_max = _THRUST_SHARE * self.quad.a_max
        push = self._repulsion(p, v)
        az = GRAVITY + self.kp_z * (self.z_hold - p[:, 2]) - self.kd_z * v[:, 2] + push[:, 2]
        az = az.clamp(0.2 * GRAVITY, a_max)
        a_h = -self.brake_gain * v[:, :2] + push[:, :2]
        budget = torch.sqrt((a_max**2 - az**2).clamp(min=0.0))
        scale = (budget / a_h.norm(dim=-1).clamp(min=1e-9)).clamp(max=1.0)
        return torch.cat((a_h * scale[:, None], az[:, None]), dim=-1)

    def recover(self, state: QuadState) -> torch.Tensor:
        rot = quat_to_matrix(state.quat)
        b_z = rot[:, :, 2]
        a_des = self.desired_acceleration(state)
        target = a_des / a_des.norm(dim=-1, keepdim=True)
        axis = torch.cross(b_z, target, dim=-1)
        sin_a, cos_a = axis.norm(dim=-1), (b_z * target).sum(-1)
        angle = torch.atan2(sin_a, cos_a)
        # exactly upside down the axis is undefined: roll about body x
        axis = torch.where((sin_a < 1e-6)[:, None], rot[:, :, 0], axis / sin_a.clamp(min=1e-9)[:, None])
        err_b = (rot.transpose(-1, -2) @ (axis * angle[:, None])[:, :, None]).squeeze(-1)
        rates = self.attitude_gain * err_b
        rates[:, 2] = 0.0
        thrust = (self.quad.mass * (a_des * b_z).sum(-1)).clamp(0.0, self.quad.max_total_thrust)
        a0 = 2.0 * thrust / self.quad.max_total_thrust - 1.0
        return torch.cat((a0[:, None], rates / self._omega_max), dim=-1).clamp(-1.0, 1.0)

    def _sdf_and_gradient(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``(M, 3)`` points -> SDF ``(M,)`` and its gradient ``(M, 3)`` (central differences)."""
        eye = torch.eye(3, device=x.device) * _SDF_STEP
        probes = torch.cat((x[:, None] + eye, x[:, None] - eye), dim=1)  # (M, 6, 3)
        d = self.world.geometry.sdf(probes.reshape(-1, 3)).reshape(-1, 6)
        grad = torch.nan_to_num((d[:, :3] - d[:, 3:]) / (2 * _SDF_STEP), nan=0.0, posinf=0.0, neginf=0.0)
        return 0.5 * (d[:, :3] + d[:, 3:]).mean(-1), grad

    def _repulsion(self, p: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
        """``(N, 3)`` push away from obstacles nearer than ``repel_distance``: along the SDF gradient here,
        and sideways (horizontal, across the velocity) from the obstacle nearest to the straight path of the next
        ``dodge_horizon_s``, so that the brake also steers around what it is heading for."""
        if self.world.geometry.num_primitives == 0:
            return torch.zeros_like(p)
        n, k = len(p), _DODGE_SAMPLES
        d_here, g_here = self._sdf_and_gradient(p)
        t = torch.linspace(0.0, self.dodge_horizon_s, k, device=p.device)
        path = p[:, None] + t[None, :, None] * v[:, None]  # (N, K, 3)
        d_path = self.world.geometry.sdf(path.reshape(-1, 3)).reshape(n, k)
        nearest = path[torch.arange(n, device=p.device), d_path.argmin(-1)]
        d_near, g_near = self._sdf_and_gradient(nearest)
        v_hat = v / v.norm(dim=-1, keepdim=True).clamp(min=1e-6)
        side = g_near - (g_near * v_hat).sum(-1, keepdim=True) * v_hat
        side[:, 2] = 0.0  # steer sideways only: the altitude hold owns the vertical
        head_on = torch.cross(v_hat, torch.tensor([0.0, 0.0, 1.0], device=p.device).expand_as(v_hat), dim=-1)
        side = torch.where((side.norm(dim=-1) < 1e-3)[:, None], head_on, side)
        side = side / side.norm(dim=-1, keepdim=True).clamp(min=1e-9)
        strength = lambda d: self.repel_gain * (self.repel_distance - d).clamp(min=0.0)[:, None]  # noqa: E731
        return strength(d_here) * g_here + strength(d_near) * side
