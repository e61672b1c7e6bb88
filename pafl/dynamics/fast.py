"""A numba CPU kernel for :class:`~pafl.dynamics.analytic.AnalyticDynamics` (``kernel: numba``).

The same mathematics as the torch step (rate controller with gyroscopic feed-forward, allocation with per-motor
limits, exact first-order motors, exact constant-acceleration translation per substep, exponential-map attitude),
one loop over envs and substeps instead of about 40 small torch ops per substep. The torch step stays the
reference and serves every other device; ``tests/dynamics`` holds the two together (float32 rounding apart: the
kernel works in float64 per env and rounds the state to float32 at the end of the control step, torch rounds
every op; the sums of the allocation product and the sine/cosine are not torch's, so results are not
bit-identical to the torch kernel, only to themselves).

Serial (one thread): 2048 envs x 4 substeps take well under a millisecond, and a parallel pool would spin against
torch's threads on a 2-core machine (see :mod:`pafl.geometry.fast`).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
import torch

from pafl.dynamics.base import GRAVITY, QuadParams, QuadState


@nb.njit(cache=True, fastmath=False, nogil=True)
def _step_kernel(pos, vel, quat, omega, motor, thrust, rates, out_pos, out_vel, out_quat, out_omega, out_motor,
                 par, alloc_t, alloc_inv_t, substeps):  # pragma: no cover - compiled
    """Advance every env ``substeps`` substeps; ``par`` = [h, mass, drag, thrust_min, thrust_max, motor_keep,
    Jx, Jy, Jz, kx, ky, kz, g]."""
    h, mass, drag, tmin, tmax, keep = par[0], par[1], par[2], par[3], par[4], par[5]
    J = par[6:9]
    kg = par[9:12]
    g = par[12]
    wc = np.empty(4)
    m = np.empty(4)
    w = np.empty(4)
    o = np.empty(3)
    gy = np.empty(3)
    mid = np.empty(3)
    for i in range(pos.shape[0]):
        px, py, pz = float(pos[i, 0]), float(pos[i, 1]), float(pos[i, 2])
        vx, vy, vz = float(vel[i, 0]), float(vel[i, 1]), float(vel[i, 2])
        qw, qx, qy, qz = float(quat[i, 0]), float(quat[i, 1]), float(quat[i, 2]), float(quat[i, 3])
        for k in range(3):
            o[k] = omega[i, k]
        for k in range(4):
            m[k] = motor[i, k]
        for _ in range(substeps):
            # rate controller: tau = J k (rates - omega) + omega x J omega
            jx, jy, jz = J[0] * o[0], J[1] * o[1], J[2] * o[2]
            gy[0] = o[1] * jz - o[2] * jy
            gy[1] = o[2] * jx - o[0] * jz
            gy[2] = o[0] * jy - o[1] * jx
            wc[0] = thrust[i]
            for k in range(3):
                wc[k + 1] = J[k] * kg[k] * (rates[i, k] - o[k]) + gy[k]
            # allocation with per-motor limits, first-order motors, the wrench they produce
            for j in range(4):
                c = wc[0] * alloc_inv_t[0, j] + wc[1] * alloc_inv_t[1, j] + wc[2] * alloc_inv_t[2, j] \
                    + wc[3] * alloc_inv_t[3, j]
                c = min(max(c, tmin), tmax)
                m[j] = c + (m[j] - c) * keep
            for j in range(4):
                w[j] = m[0] * alloc_t[0, j] + m[1] * alloc_t[1, j] + m[2] * alloc_t[2, j] + m[3] * alloc_t[3, j]
            # translation, exact for the substep's constant acceleration
            f = w[0] / mass
            ax = 2.0 * (qx * qz + qw * qy) * f - drag / mass * vx
            ay = 2.0 * (qy * qz - qw * qx) * f - drag / mass * vy
            az = -g + (1.0 - 2.0 * (qx * qx + qy * qy)) * f - drag / mass * vz
            px += vx * h + 0.5 * ax * h * h
            py += vy * h + 0.5 * ay * h * h
            pz += vz * h + 0.5 * az * h * h
            vx += ax * h
            vy += ay * h
            vz += az * h
            # body rates (midpoint for the attitude), attitude by the exponential map
            for k in range(3):
                od = (w[k + 1] - gy[k]) / J[k]
                mid[k] = o[k] + 0.5 * h * od
                o[k] = o[k] + h * od
            angle = math.sqrt(mid[0] * mid[0] + mid[1] * mid[1] + mid[2] * mid[2]) * h
            half = 0.5 * angle
            s = math.sin(half) / angle if angle > 1e-4 else 0.5 - angle * angle / 48.0
            dw, dx, dy, dz = math.cos(half), mid[0] * h * s, mid[1] * h * s, mid[2] * h * s
            nw = qw * dw - qx * dx - qy * dy - qz * dz
            nx = qw * dx + qx * dw + qy * dz - qz * dy
            ny = qw * dy - qx * dz + qy * dw + qz * dx
            nz = qw * dz + qx * dy - qy * dx + qz * dw
            nrm = math.sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
            qw, qx, qy, qz = nw / nrm, nx / nrm, ny / nrm, nz / nrm
        out_pos[i, 0], out_pos[i, 1], out_pos[i, 2] = px, py, pz
        out_vel[i, 0], out_vel[i, 1], out_vel[i, 2] = vx, vy, vz
        out_quat[i, 0], out_quat[i, 1], out_quat[i, 2], out_quat[i, 3] = qw, qx, qy, qz
        for k in range(3):
            out_omega[i, k] = o[k]
        for k in range(4):
            out_motor[i, k] = m[k]


class NumbaStep:
    """The analytic step as one numba call; the state gets fresh tensors, as the torch step gives it.

    Args:
        quad: the vehicle model. h: physics substep, s. substeps: per control step.
        alloc_t, alloc_inv_t: ``(4, 4)`` row-vector allocation maps (:class:`~pafl.dynamics.control.RotorController`).
        motor_keep: ``exp(-h / motor_tau)``.
    """

    def __init__(self, quad: QuadParams, h: float, substeps: int, alloc_t: torch.Tensor, alloc_inv_t: torch.Tensor,
                 motor_keep: float):
        self.substeps = substeps
        self.par = np.array([h, quad.mass, quad.drag, quad.thrust_min, quad.thrust_max, motor_keep, *quad.inertia,
                             *quad.rate_gain, GRAVITY], dtype=np.float64)
        self.alloc_t = alloc_t.double().cpu().numpy()
        self.alloc_inv_t = alloc_inv_t.double().cpu().numpy()

    def __call__(self, s: QuadState, thrust: torch.Tensor, rates: torch.Tensor) -> None:
        new = {k: torch.empty_like(v) for k, v in s.tensors().items()}
        arr = lambda t: t.detach().contiguous().numpy()  # noqa: E731
        _step_kernel(arr(s.pos), arr(s.vel), arr(s.quat), arr(s.omega), arr(s.motor), arr(thrust), arr(rates),
                     new["pos"].numpy(), new["vel"].numpy(), new["quat"].numpy(), new["omega"].numpy(),
                     new["motor"].numpy(), self.par, self.alloc_t, self.alloc_inv_t, self.substeps)
        s.pos, s.vel, s.quat, s.omega, s.motor = new["pos"], new["vel"], new["quat"], new["omega"], new["motor"]
