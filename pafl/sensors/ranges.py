"""A ring of range rays around the vehicle: what a perceiving teacher knows of the obstacles near it.

The rays are fixed in the body frame (``azimuths`` evenly spaced round body z, or across a fan of
``azimuth_span_deg`` centred on body x, at each of ``elevations_deg`` above the body x-y plane) and report the
distance to the first obstacle surface of the vehicle's own layout, ``max_range`` where there is none nearer. It
is a coarse, all-round (or forward) cousin of the depth camera: the same
primitives and exact ray tests: :func:`pafl.sensors.depth_fast.range_kernel` on the CPU, the depth camera's torch
reference tests (:mod:`pafl.sensors.depth_torch`) on any other device, which also keep the kernel honest in the
tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from pafl.geometry import Geometry
from pafl.math3d import quat_to_matrix


@dataclass(frozen=True)
class RingConfig:
    """Ray layout of a :class:`RangeRing`.

    Attributes:
        azimuths: rays per elevation, evenly spaced round body z from body x (counter-clockwise seen from above).
        elevations_deg: elevation of each ring of rays above the body x-y plane, degrees, in (-90, 90).
        max_range: metres; farther surfaces (or none) read ``max_range``.
        azimuth_span_deg: 360 (default): all round. Less: a fan centred on body x, its first and last rays at
            -span/2 and +span/2 (one ray: along body x), e.g. the rays a forward camera's field of view holds.
    """

    azimuths: int = 16
    elevations_deg: tuple[float, ...] = (-25.0, 0.0, 25.0)
    max_range: float = 5.0
    azimuth_span_deg: float = 360.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "elevations_deg", tuple(float(e) for e in self.elevations_deg))
        if self.azimuths < 1:
            raise ValueError(f"ranges: azimuths={self.azimuths} must be >= 1")
        if not self.elevations_deg or any(not -90.0 < e < 90.0 for e in self.elevations_deg):
            raise ValueError(f"ranges: elevations_deg={list(self.elevations_deg)} needs values in (-90, 90)")
        if not self.max_range > 0.0:
            raise ValueError(f"ranges: max_range={self.max_range} must be positive (m)")
        if not 0.0 < self.azimuth_span_deg <= 360.0:
            raise ValueError(f"ranges: azimuth_span_deg={self.azimuth_span_deg} must be in (0, 360]")

    @property
    def num_rays(self) -> int:
        return self.azimuths * len(self.elevations_deg)

    def rays_b(self, device: str | torch.device = "cpu") -> torch.Tensor:
        """``(K, 3)`` unit rays in the body frame, elevation-major (all azimuths of the first elevation first)."""
        n, span = self.azimuths, math.radians(self.azimuth_span_deg)
        if self.azimuth_span_deg >= 360.0:
            azs = [2.0 * math.pi * i / n for i in range(n)]
        else:
            azs = [0.0] if n == 1 else [-span / 2 + span * i / (n - 1) for i in range(n)]
        out = []
        for e in self.elevations_deg:
            el = math.radians(e)
            for az in azs:
                out.append((math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)))
        return torch.tensor(out, device=device, dtype=torch.float32)


class RangeRing:
    """Body-frame range rays against a world's (or a bank of layouts') obstacles.

    Args:
        geometry: the obstacles; a bank of layouts takes ``layout`` per vehicle in :meth:`measure`.
        cfg: the ray layout.
        backend: ``auto`` (numba on the CPU, else torch), ``numba`` or ``torch`` (the reference, a layout at a time).
    """

    def __init__(self, geometry: Geometry, cfg: RingConfig = RingConfig(), backend: str = "auto") -> None:
        if backend not in ("auto", "numba", "torch"):
            raise ValueError(f"ranges: unknown backend '{backend}'; choose from auto, numba, torch")
        self.geometry, self.cfg = geometry, cfg
        self.backend = ("numba" if geometry.device.type == "cpu" else "torch") if backend == "auto" else backend
        self._rays_b = cfg.rays_b(geometry.device)
        self._scene = None

    def measure(self, pos: torch.Tensor, quat: torch.Tensor, layout: torch.Tensor | None = None,
                rot: torch.Tensor | None = None) -> torch.Tensor:
        """Ranges of a batch of poses.

        Args:
            pos: ``(N, 3)`` world positions, m. quat: ``(N, 4)`` body -> world ``(w, x, y, z)``.
            layout: ``(N,)`` long, each vehicle's layout (a bank of layouts only).
            rot: ``(N, 3, 3)`` R(q) where the caller has it already (else computed from ``quat``).

        Returns:
            ``(N, K)`` float32 metres in ``[0, max_range]``, rays as :meth:`RingConfig.rays_b` orders them.
        """
        rot = quat_to_matrix(quat) if rot is None else rot
        dirs = (rot @ self._rays_b.T).transpose(1, 2)  # (N, K, 3) world frame
        if self.backend == "numba":
            return self._numba(pos, dirs, layout)
        return self._trace(pos, dirs, layout)

    def _numba(self, pos: torch.Tensor, dirs: torch.Tensor, layout: torch.Tensor | None) -> torch.Tensor:
        from pafl.geometry.fast import follow_torch_threads
        from pafl.sensors.depth_fast import FastScene, range_kernel

        if self._scene is None:
            self._scene = FastScene.from_geometry(self.geometry)
        sc = self._scene
        out = torch.empty(dirs.shape[:2], dtype=torch.float32)
        org = pos.detach().cpu().double().contiguous().numpy()
        follow_torch_threads()
        range_kernel(org, dirs.detach().cpu().double().contiguous().numpy(),
                     float(self.cfg.max_range), sc.layouts(layout, len(pos)), sc.off, sc.kind, sc.frame, sc.shape,
                     sc.sphere, out.numpy())
        return out.to(pos.device)

    def _trace(self, pos: torch.Tensor, dirs: torch.Tensor, layout: torch.Tensor | None) -> torch.Tensor:
        """The torch reference: every ray against every primitive of its layout, exactly (one layout at a time)."""
        from pafl.sensors.depth_torch import _annuli_t, _boxes_t, _cylinders_t

        geo = self.geometry
        out = torch.full(dirs.shape[:2], float(self.cfg.max_range), device=pos.device)
        groups = [(None, torch.ones(len(pos), dtype=torch.bool, device=pos.device))] if geo.num_layouts == 1 else \
            [(i, layout == i) for i in layout.unique().tolist()]
        for i, mine in groups:
            g = geo if i is None else geo.layout(i)
            if g.num_primitives == 0:
                continue
            o, d = pos[mine][:, None, :], dirs[mine]
            best = out[mine]
            if len(g.cylinders):
                best = torch.minimum(best, _cylinders_t(o, d, g.cylinders).amin(-1))
            if len(g.box_center):
                best = torch.minimum(best, _boxes_t(o, d, g.box_center, g.box_half, g.box_yaw).amin(-1))
            if len(g.annuli):
                best = torch.minimum(best, _annuli_t(o, d, g.annuli).amin(-1))
            out[mine] = best
        return out
