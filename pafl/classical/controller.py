"""Tracking controllers: a reference (position, velocity, acceleration, yaw) -> collective thrust + body rates.

A controller is registered in ``CONTROLLERS`` and built with the vehicle model it assumes, the device,
and its gains from YAML (``policy.controller``); it outputs exactly what a learned policy's action
means (:meth:`pafl.dynamics.base.Dynamics.action_to_ctbr`), so it flies through the same rate
controller, motors and env. Written in batched torch: it is a few vector operations per step, and the
env's state is torch already.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from pafl.dynamics.base import GRAVITY, QuadParams, QuadState
from pafl.math3d import body_z, quat_to_matrix, wrap_angle, yaw_of
from pafl.registry import CONTROLLERS


@dataclass
class Reference:
    """What to track, one row per env: ``pos`` ``(N, 3)`` m, ``vel`` ``(N, 3)`` m/s, ``acc`` ``(N, 3)`` m/s^2
    (kinematic, world frame, gravity included), ``yaw`` ``(N,)`` rad."""

    pos: torch.Tensor
    vel: torch.Tensor
    acc: torch.Tensor
    yaw: torch.Tensor


@CONTROLLERS.register("geometric")
class GeometricController:
    """Differential-flatness tracking with a tilt-prioritised attitude law (after Faessler et al. RA-L 2018,
    Brescianini & D'Andrea 2018), the standard controller for point-mass references.

    Thrust acceleration ``a = acc_ref + kp (p_ref - p) + kv (v_ref - v) + g e_z``; its vertical part is kept
    in ``[min_up_g * g, a_lim]`` and the horizontal part is scaled into what is left of
    ``a_lim = thrust_fraction * a_max`` (the rest stays for the rate controller's torques). Collective thrust
    ``m a . z_b``; body rates ``k_tilt * angle(z_b -> a) * axis`` (body frame) plus ``k_yaw * yaw error``
    about world z.

    Args:
        quad: the vehicle model the controller assumes (mass, a_max). device: torch device.
        kp: 1/s^2, position gain. kv: 1/s, velocity gain. k_tilt: 1/s, tilt error -> roll/pitch rate.
        k_yaw: 1/s, yaw error -> yaw rate. thrust_fraction: share of the full thrust the controller asks.
        min_up_g: least vertical thrust acceleration, in g (keeps a saturated command from dropping).
    """

    def __init__(self, quad: QuadParams, device: str | torch.device = "cpu", kp: float = 16.0, kv: float = 8.0,
                 k_tilt: float = 12.0, k_yaw: float = 3.0, thrust_fraction: float = 0.9, min_up_g: float = 0.5):
        for k, v in {"kp": kp, "kv": kv, "k_tilt": k_tilt, "k_yaw": k_yaw}.items():
            if v < 0:
                raise ValueError(f"policy.controller.{k}={v} must be >= 0")
        if not 0.0 < thrust_fraction <= 1.0:
            raise ValueError(f"policy.controller.thrust_fraction={thrust_fraction} must lie in (0, 1]")
        if min_up_g * GRAVITY >= thrust_fraction * quad.a_max:
            raise ValueError(f"policy.controller.min_up_g={min_up_g} leaves no thrust to steer with")
        self.quad, self.device = quad, torch.device(device)
        self.kp, self.kv, self.k_tilt, self.k_yaw = kp, kv, k_tilt, k_yaw
        self.a_lim = thrust_fraction * quad.a_max
        self.a_up_min = min_up_g * GRAVITY
        self._g = torch.tensor([0.0, 0.0, GRAVITY], device=self.device)

    def thrust_acc(self, state: QuadState, ref: Reference) -> torch.Tensor:
        """``(N, 3)`` m/s^2 the thrust should give, world frame, within the limits."""
        a = ref.acc + self.kp * (ref.pos - state.pos) + self.kv * (ref.vel - state.vel) + self._g
        az = a[:, 2].clamp(self.a_up_min, self.a_lim)
        room = (self.a_lim**2 - az**2).clamp(min=0.0).sqrt()
        h = a[:, :2]
        h = h * (room / h.norm(dim=-1).clamp(min=1e-9)).clamp(max=1.0)[:, None]
        return torch.cat((h, az[:, None]), dim=-1)

    def __call__(self, state: QuadState, ref: Reference) -> tuple[torch.Tensor, torch.Tensor]:
        """Collective thrust ``(N,)`` N and body rates ``(N, 3)`` rad/s for ``state`` to follow ``ref``."""
        a = self.thrust_acc(state, ref)
        z_b = body_z(state.quat)
        z_d = a / a.norm(dim=-1, keepdim=True)
        thrust = (self.quad.mass * (a * z_b).sum(-1)).clamp(min=0.0)
        cross = torch.cross(z_b, z_d, dim=-1)
        angle = torch.atan2(cross.norm(dim=-1), (z_b * z_d).sum(-1))
        axis_w = cross / cross.norm(dim=-1, keepdim=True).clamp(min=1e-9)
        rot_t = quat_to_matrix(state.quat).transpose(-1, -2)  # world -> body
        tilt = (rot_t @ axis_w[..., None]).squeeze(-1) * (self.k_tilt * angle)[:, None]
        yaw_err = wrap_angle(ref.yaw - yaw_of(state.quat))
        yaw = rot_t[:, :, 2] * (self.k_yaw * yaw_err)[:, None]  # world z in the body frame
        return thrust, tilt + yaw
