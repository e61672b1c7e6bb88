"""A depth camera's configuration (``sensor.camera``): intrinsics, range, mount and noise.

Its own module below the camera and its ray-casting kernels (:mod:`pafl.sensors.depth`, ``depth_fast``,
``depth_torch``), which all read it; conventions in :mod:`pafl.sensors.depth`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import torch

from pafl.registry import from_section


@dataclass(frozen=True)
class CameraConfig:
    """Intrinsics, range, mount and noise of one depth camera.

    Attributes:
        width, height: image size in pixels.
        vfov_deg: vertical field of view, degrees (the horizontal one follows from the aspect).
        max_range: metres of z-depth; farther or no return reads ``max_range``.
        mount_pos: camera position in the body frame, metres.
        mount_pitch_deg: optical axis above the body x axis, degrees (positive = tilted up).
        noise_k: Gaussian noise std ``noise_k * z**2`` on returns, 1/m (0 disables).
        dropout: probability that a return is lost (reads ``max_range``), in [0, 1).
    """

    width: int = 64
    height: int = 48
    vfov_deg: float = 70.0
    max_range: float = 10.0
    mount_pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    mount_pitch_deg: float = 0.0
    noise_k: float = 0.0
    dropout: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "mount_pos", tuple(float(v) for v in self.mount_pos))
        checks = [
            (self.width > 0 and self.height > 0, "width and height must be positive"),
            (0.0 < self.vfov_deg < 180.0, "vfov_deg must lie in (0, 180)"),
            (self.max_range > 0.0, "max_range must be positive"),
            (len(self.mount_pos) == 3, "mount_pos needs 3 numbers"),
            (self.noise_k >= 0.0, "noise_k must be >= 0"),
            (0.0 <= self.dropout < 1.0, "dropout must lie in [0, 1)"),
        ]
        for ok, msg in checks:
            if not ok:
                raise ValueError(f"camera: {msg} (got {self})")

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> CameraConfig:
        """A config mapping -> :class:`CameraConfig`; unknown keys fail with the allowed ones."""
        return from_section(cls, {k: (tuple(v) if k == "mount_pos" else v) for k, v in d.items()}, "camera", ValueError)

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    @property
    def focal(self) -> float:
        """Focal length in pixels (square pixels)."""
        return 0.5 * self.height / math.tan(math.radians(0.5 * self.vfov_deg))

    @property
    def hfov_deg(self) -> float:
        """Horizontal field of view, degrees."""
        return math.degrees(2.0 * math.atan(self.half_slopes[0]))

    def pixel_slopes(self, device: str | torch.device = "cpu",
                     dtype: torch.dtype = torch.float32) -> tuple[torch.Tensor, torch.Tensor]:
        """``a (W,)`` and ``b (H,)``: the camera-frame ray of pixel ``(i, j)`` is ``(1, a[j], b[i])``."""
        f = self.focal
        a = -(torch.arange(self.width, dtype=torch.float64) + 0.5 - 0.5 * self.width) / f
        b = -(torch.arange(self.height, dtype=torch.float64) + 0.5 - 0.5 * self.height) / f
        return a.to(device, dtype), b.to(device, dtype)

    def rays_c(self, device: str | torch.device = "cpu", dtype: torch.dtype = torch.float32) -> torch.Tensor:
        """``(H*W, 3)`` camera-frame rays, row-major, x component 1 (so ray parameter = z-depth)."""
        a, b = self.pixel_slopes(device, dtype)
        bb, aa = torch.meshgrid(b, a, indexing="ij")
        return torch.stack((torch.ones_like(aa), aa, bb), -1).reshape(-1, 3)

    @property
    def half_slopes(self) -> tuple[float, float]:
        """``tan`` of half the horizontal and half the vertical field of view: the image edges' slopes y/x, z/x."""
        return 0.5 * self.width / self.focal, 0.5 * self.height / self.focal

    def cull_radius(self) -> float:
        """Euclidean reach of the frustum cut at ``max_range`` z-depth (its corner ray), metres."""
        a, b = self.half_slopes
        return self.max_range * math.sqrt(1.0 + a * a + b * b)

    def sees(self, points_c: torch.Tensor) -> torch.Tensor:
        """``(N, 3)`` camera-frame points (x the optical axis, y left, z up) -> ``(N,)`` bool: inside the image and
        within ``max_range`` z-depth."""
        x, y, z = points_c.unbind(-1)
        a, b = self.half_slopes
        return (x > 0) & (x <= self.max_range) & (y.abs() <= a * x) & (z.abs() <= b * x)

    def mount_matrix(self, device: str | torch.device = "cpu", dtype: torch.dtype = torch.float32) -> torch.Tensor:
        """``(3, 3)`` camera -> body rotation (columns: optical axis, left, up in the body frame)."""
        th = math.radians(self.mount_pitch_deg)
        c, s = math.cos(th), math.sin(th)
        return torch.tensor([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]], device=device, dtype=dtype)
