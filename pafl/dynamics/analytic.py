"""Analytic quadrotor model in batched torch: rate controller -> allocation -> motors -> rigid body."""

from __future__ import annotations

import torch

from pafl.dynamics.base import GRAVITY, Dynamics, QuadParams
from pafl.dynamics.control import RotorController
from pafl.dynamics.fast import NumbaStep
from pafl.math3d import body_z, quat_mul
from pafl.registry import DYNAMICS


@DYNAMICS.register("analytic")
class AnalyticDynamics(Dynamics):
    """Rigid body with gravity and linear drag, integrated exactly for constant acceleration per
    substep (so free fall is exact), motors as exact first-order lags, attitude by the exponential
    map of the body rate. No Python loop over envs.

    Args:
        kernel: ``torch`` (the reference, any device) or ``numba`` (CPU only, :mod:`pafl.dynamics.fast`: one
            compiled loop instead of ~40 small torch ops per substep; the same physics to float32 rounding, not
            bit-identical to the torch kernel). Others as :class:`~pafl.dynamics.base.Dynamics`.
    """

    KERNELS = ("torch", "numba")

    def __init__(self, quad: QuadParams, num_envs: int, dt: float = 0.02, substeps: int = 4,
                 device: str | torch.device = "cpu", kernel: str = "torch"):
        super().__init__(quad, num_envs, dt, substeps, device)
        if kernel not in self.KERNELS:
            raise ValueError(f"dynamics.kernel={kernel!r}: choose one of {', '.join(self.KERNELS)}")
        if kernel == "numba" and self.device.type != "cpu":
            raise ValueError(f"dynamics.kernel=numba runs on the CPU only, not on {self.device}: use kernel=torch")
        self._h = dt / substeps
        self._rotors = RotorController(quad, self._h, self.device)
        self._gravity = torch.tensor([0.0, 0.0, -GRAVITY], device=self.device)
        self.kernel = kernel
        self._numba = None
        if kernel == "numba":
            r = self._rotors
            self._numba = NumbaStep(quad, self._h, substeps, r.alloc_t, r.alloc_inv_t, r.motor_keep)

    def step(self, thrust: torch.Tensor, rates: torch.Tensor) -> None:
        if self._numba is not None:
            self._numba(self.state, thrust, rates)
            return
        s, q, h = self.state, self.quad, self._h
        J = self._rotors.inertia
        for _ in range(self.substeps):
            s.motor, w, gyro = self._rotors.step(thrust, rates, s.omega, s.motor)  # actual [T, tau]
            acc = self._gravity + body_z(s.quat) * (w[:, :1] / q.mass) - (q.drag / q.mass) * s.vel
            s.pos = s.pos + s.vel * h + 0.5 * acc * h * h
            s.vel = s.vel + acc * h
            omega_dot = (w[:, 1:] - gyro) / J
            omega_mid = s.omega + 0.5 * h * omega_dot
            s.omega = s.omega + h * omega_dot
            s.quat = _integrate_quat(s.quat, omega_mid, h)


def _integrate_quat(quat: torch.Tensor, omega_b: torch.Tensor, h: float) -> torch.Tensor:
    """Rotate ``quat`` by the body rate ``omega_b`` held for ``h`` seconds (exponential map)."""
    angle = omega_b.norm(dim=-1, keepdim=True) * h
    half = 0.5 * angle
    # sin(x)/x without the 0/0: the series is exact to float32 precision below 1e-4
    k = torch.where(angle > 1e-4, torch.sin(half) / angle.clamp(min=1e-12), 0.5 - angle * angle / 48.0)
    dq = torch.cat((torch.cos(half), omega_b * h * k), dim=-1)
    out = quat_mul(quat, dq)
    return out / out.norm(dim=-1, keepdim=True)
