"""Quaternion and rotation helpers: the one place the convention is fixed.

Convention: quaternions are ``(w, x, y, z)``, Hamilton product, unit norm, and rotate body-frame
vectors into the world frame: ``v_w = R(q) v_b``. The body frame is x forward (the camera's
optical axis), y left, z up (thrust direction); the world frame is z up, gravity along -z.
"""

from __future__ import annotations

import torch


def quat_mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Hamilton product ``a ⊗ b`` of ``(..., 4)`` quaternions."""
    aw, ax, ay, az = a.unbind(-1)
    bw, bx, by, bz = b.unbind(-1)
    return torch.stack((
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ), dim=-1)


def quat_to_matrix(q: torch.Tensor) -> torch.Tensor:
    """``(..., 4)`` unit quaternions -> ``(..., 3, 3)`` rotation matrices (body -> world)."""
    w, x, y, z = q.unbind(-1)
    return torch.stack((
        1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
    ), dim=-1).reshape(*q.shape[:-1], 3, 3)


def body_z(q: torch.Tensor) -> torch.Tensor:
    """Third column of ``R(q)``: the body z (thrust) axis in the world frame, ``(..., 4)`` -> ``(..., 3)``."""
    w, x, y, z = q.unbind(-1)
    return torch.stack((2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)), dim=-1)


def quat_from_yaw(yaw: torch.Tensor) -> torch.Tensor:
    """``(...)`` yaw angles (rad, about world z) -> ``(..., 4)`` quaternions."""
    h = 0.5 * yaw
    zero = torch.zeros_like(h)
    return torch.stack((torch.cos(h), zero, zero, torch.sin(h)), dim=-1)


def yaw_of(q: torch.Tensor) -> torch.Tensor:
    """Heading of the body x axis in the world xy plane, ``(..., 4)`` -> ``(...)`` rad."""
    w, x, y, z = q.unbind(-1)
    return torch.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def wrap_angle(a: torch.Tensor) -> torch.Tensor:
    """Wrap angles to ``[-pi, pi)``."""
    return torch.remainder(a + torch.pi, 2 * torch.pi) - torch.pi
