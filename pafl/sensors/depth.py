"""The depth camera: pinhole model, mount on the body, two ray-casting kernels, noise.

Conventions (``docs/sensors.md`` has the picture):

* Camera frame ``_c``: x along the optical axis, y left, z up, i.e. the body frame's axes
  (:mod:`pafl.math3d`) after the mount. The mount is a position ``mount_pos`` in the body frame
  and a pitch ``mount_pitch_deg`` about body y, positive tilting the optical axis *up*.
* Image: row 0 at the top, column 0 at the left, pixel ``(i, j)`` centred at ``(j + 0.5, i + 0.5)``;
  square pixels, focal length ``f = (height / 2) / tan(vfov / 2)`` pixels (the field of view is
  vertical, as in Flightmare's ``RGBCamera`` and PyBullet's ``computeProjectionMatrixFOV``).
* Output: z-depth (distance along the optical axis, what a depth camera reports) in metres,
  clipped to ``[0, max_range]``; a ray with no return within ``max_range`` of z-depth reads
  ``max_range``; a camera inside an obstacle reads 0.

The ray through pixel ``(i, j)`` is ``d_c = (1, a_j, b_i)`` with ``a_j = -(j + 0.5 - W/2) / f``,
``b_i = -(i + 0.5 - H/2) / f``: its x component is 1, so a hit at ray parameter ``t`` has z-depth ``t``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import torch

from pafl.geometry import Geometry
from pafl.math3d import quat_to_matrix
from pafl.registry import SENSORS
from pafl.sensors.camera import CameraConfig

BACKENDS = ("auto", "numba", "torch")


def camera_pose(cam: CameraConfig, pos_w: torch.Tensor, quat: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Vehicle pose -> camera pose.

    Args:
        cam: the camera.
        pos_w: ``(N, 3)`` body positions, world frame, metres.
        quat: ``(N, 4)`` body -> world unit quaternions ``(w, x, y, z)``.

    Returns:
        ``origin_w (N, 3)`` camera centres and ``rot_wc (N, 3, 3)`` camera -> world rotations.
    """
    r_wb = quat_to_matrix(quat)
    t_b = torch.tensor(cam.mount_pos, device=pos_w.device, dtype=pos_w.dtype)
    origin = pos_w + r_wb @ t_b
    return origin, r_wb @ cam.mount_matrix(pos_w.device, pos_w.dtype)


def add_noise(depth: torch.Tensor, cam: CameraConfig, generator: torch.Generator) -> torch.Tensor:
    """Noise on returns: ``z + N(0, (noise_k z^2)^2)``, then dropout to ``max_range``, clipped to range.

    Pixels without a return (``max_range``) stay as they are.

    Args:
        depth: ``(N, H, W)`` noise-free z-depth, metres.
        cam: gives ``noise_k``, ``dropout`` and ``max_range``.
        generator: the one source of randomness (on ``depth``'s device).

    Returns:
        ``(N, H, W)`` noisy z-depth, a new tensor.
    """
    ret = depth < cam.max_range
    out = depth.clone()
    if cam.noise_k > 0.0:
        eps = torch.randn(depth.shape, generator=generator, device=depth.device, dtype=depth.dtype)
        out = torch.where(ret, out + cam.noise_k * depth * depth * eps, out)
    if cam.dropout > 0.0:
        u = torch.rand(depth.shape, generator=generator, device=depth.device, dtype=depth.dtype)
        out = torch.where(ret & (u < cam.dropout), torch.full_like(out, cam.max_range), out)
    return out.clamp_(0.0, cam.max_range)


@SENSORS.register("none")
def no_sensor(geometry: Geometry) -> None:
    """No sensor (``sensor=none``: runs that need no images)."""
    return None


@SENSORS.register("depth")
class DepthCamera:
    """A depth camera on every vehicle of a batch, rendering the world's primitives exactly.

    Args:
        geometry: the world's obstacles (its device is the rendering device).
        camera: a :class:`CameraConfig` or its mapping (``configs/sensor/depth.yaml``); None: defaults.
        backend: ``numba`` (CPU kernel, :mod:`pafl.sensors.depth_fast`), ``torch`` (reference,
            any device, :mod:`pafl.sensors.depth_torch`) or ``auto`` (numba on CPU, else torch).
        generator: source of the noise; None: a generator on the geometry's device seeded with 0.
    """

    def __init__(self, geometry: Geometry, camera: CameraConfig | Mapping[str, Any] | None = None,
                 backend: str = "auto", generator: torch.Generator | None = None) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"depth camera: unknown backend '{backend}'; choose from {', '.join(BACKENDS)}")
        if camera is None:
            camera = CameraConfig()
        self.cam = camera if isinstance(camera, CameraConfig) else CameraConfig.from_dict(camera)
        self.geometry = geometry
        self.device = geometry.device
        if backend == "auto":
            backend = "numba" if self.device.type == "cpu" else "torch"
        if backend == "numba" and self.device.type != "cpu":
            raise ValueError("depth camera: the numba backend renders on the CPU; use backend=torch on "
                             f"{self.device}")
        self.backend = backend
        self.generator = generator or torch.Generator(device=self.device).manual_seed(0)
        self._scene = None  # the numba kernel's float64 scene, built on first use

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)`` of one image."""
        return self.cam.height, self.cam.width

    def render(self, pos: torch.Tensor, quat: torch.Tensor, noise: bool = True,
               layout: torch.Tensor | None = None) -> torch.Tensor:
        """Depth images of a batch of vehicle poses.

        Args:
            pos: ``(N, 3)`` body positions, world frame, metres.
            quat: ``(N, 4)`` body -> world quaternions ``(w, x, y, z)``.
            noise: apply the configured noise model (no effect when ``noise_k`` and ``dropout`` are 0).
            layout: ``(N,)`` each vehicle's layout where the geometry is a bank of drawn layouts.

        Returns:
            ``(N, H, W)`` float32 z-depth in ``[0, max_range]`` metres, on the geometry's device.
        """
        pos = pos.to(self.device, torch.float32).reshape(-1, 3)
        quat = quat.to(self.device, torch.float32).reshape(-1, 4)
        origin, rot = camera_pose(self.cam, pos, quat)
        if self.backend == "numba":
            from pafl.sensors.depth_fast import FastScene, render_numba

            if self._scene is None:
                self._scene = FastScene.from_geometry(self.geometry)
            depth = render_numba(self._scene, origin, rot, self.cam, layout)
        elif self.geometry.num_layouts > 1:  # the torch reference renders a bank one layout at a time
            from pafl.sensors.depth_torch import render_torch

            if layout is None:
                raise ValueError(f"depth: the geometry holds {self.geometry.num_layouts} layouts; give layout=")
            layout = layout.to(self.device)
            depth = torch.empty(len(pos), self.cam.height, self.cam.width, device=self.device)
            for i in layout.unique().tolist():
                mine = layout == i
                depth[mine] = render_torch(self.geometry.layout(i), origin[mine], rot[mine], self.cam)
        else:
            from pafl.sensors.depth_torch import render_torch

            depth = render_torch(self.geometry, origin, rot, self.cam)
        if noise and (self.cam.noise_k > 0.0 or self.cam.dropout > 0.0):
            depth = add_noise(depth, self.cam, self.generator)
        return depth
