"""A guiding path as a polyline with batched queries: progress s(p), points, and γ(t).

``s(p)`` is the arc length of p's projection onto the polyline (closest segment), searched in a
window around the previous progress so that a path that passes near itself (two storeys of the
Racing arena) does not jump. ``γ(t)`` is the farthest point along the path, ahead of the
projection, that p sees along a segment keeping ``clearance`` from every obstacle: candidates sit
``gamma_step`` apart from ``gamma_start`` ahead of s(p), no farther than ``gamma_max_dist`` from p,
and the walk stops at the first blocked candidate (the reading in
``shared/reference/lmt_lpa_reward_params_flightbench.yaml``).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from pafl.geometry import Geometry


@dataclass
class GammaConfig:
    """Parameters of γ(t). All metres."""

    clearance: float = 0.15
    start: float = 0.25
    step: float = 0.2
    max_dist: float = 4.5


class GuidingPath:
    """A polyline through the case's waypoints.

    Args:
        vertices: ``(K, 3)`` path vertices from start to goal.
        target_s: arc length of each target (waypoints then goal) along the path, ``(T,)``.
    """

    def __init__(self, vertices: torch.Tensor, target_s: torch.Tensor):
        self.vertices = vertices
        self.a = vertices[:-1]
        d = vertices[1:] - vertices[:-1]
        self.seg_len = d.norm(dim=-1)
        self.seg_dir = d / self.seg_len.clamp(min=1e-9)[:, None]
        self.cum = torch.cat((torch.zeros(1, device=vertices.device), torch.cumsum(self.seg_len, 0)))
        self.length = float(self.cum[-1])
        self.target_s = target_s

    @property
    def device(self) -> torch.device:
        return self.vertices.device

    def to(self, device: str | torch.device) -> GuidingPath:
        return GuidingPath(self.vertices.to(device), self.target_s.to(device))

    def point_at(self, s: torch.Tensor) -> torch.Tensor:
        """Arc lengths ``(...)`` -> points ``(..., 3)`` (clamped to the path)."""
        s = s.clamp(0.0, self.length)
        i = (torch.searchsorted(self.cum, s.contiguous(), right=True) - 1).clamp(0, len(self.seg_len) - 1)
        return self.a[i] + (s - self.cum[i])[..., None] * self.seg_dir[i]

    def tangent_at(self, s: torch.Tensor) -> torch.Tensor:
        """Arc lengths ``(...)`` -> unit tangents ``(..., 3)``."""
        s = s.clamp(0.0, self.length)
        i = (torch.searchsorted(self.cum, s.contiguous(), right=True) - 1).clamp(0, len(self.seg_len) - 1)
        return self.seg_dir[i]

    def project(self, p: torch.Tensor, s_prev: torch.Tensor | None = None,
                window: tuple[float, float] = (-2.0, 4.0)) -> tuple[torch.Tensor, torch.Tensor]:
        """Progress of points ``p`` ``(N, 3)``.

        Args:
            s_prev: ``(N,)`` previous progress; only segments overlapping
                ``[s_prev + window[0], s_prev + window[1]]`` are considered. None searches all.

        Returns:
            ``s`` ``(N,)`` arc length of the projection and ``dist`` ``(N,)`` distance to the path.
        """
        rel = p[:, None, :] - self.a  # (N, S, 3)
        t = (rel * self.seg_dir).sum(-1).clamp(min=0.0)
        t = torch.minimum(t, self.seg_len)
        closest = self.a + t[..., None] * self.seg_dir
        dist = (p[:, None, :] - closest).norm(dim=-1)
        if s_prev is not None:
            lo, hi = s_prev[:, None] + window[0], s_prev[:, None] + window[1]
            outside = (self.cum[1:] < lo) | (self.cum[:-1] > hi)
            dist = dist.masked_fill(outside, float("inf"))
        best = dist.argmin(-1)
        idx = torch.arange(len(p), device=p.device)
        return self.cum[best] + t[idx, best], dist[idx, best]

    def gamma(self, p: torch.Tensor, s: torch.Tensor, geometry: Geometry, cfg: GammaConfig) -> torch.Tensor:
        """Exact γ: arc length ``(N,)`` of the farthest visible candidate ahead of ``s`` (full walk).

        The first candidate (``s + cfg.start``) counts as visible, as in the reading this follows.
        """
        k = int(self.length / cfg.step) + 2
        cand_s = (s[:, None] + cfg.start + cfg.step * torch.arange(k, device=p.device)).clamp(max=self.length)
        cand = self.point_at(cand_s)  # (N, k, 3)
        ok = geometry.segment_clear(p[:, None, :], cand, cfg.clearance)
        ok &= (cand - p[:, None, :]).norm(dim=-1) <= cfg.max_dist
        ok[:, 0] = True
        run = torch.cumprod(ok.to(torch.int32), dim=1)  # 1 until the first blocked candidate
        last = (run.sum(1) - 1).clamp(min=0)
        return cand_s[torch.arange(len(p), device=p.device), last]

    def gamma_update(self, p: torch.Tensor, s: torch.Tensor, gamma_s: torch.Tensor, geometry: Geometry,
                     cfg: GammaConfig, lookahead: int = 2) -> torch.Tensor:
        """Incremental γ for a control loop: test the previous γ and ``lookahead`` candidates past it.

        Keeps γ where it was if still visible, advances over consecutive visible candidates, and falls
        back to ``s + cfg.start`` when the previous γ is hidden. Costs ``lookahead + 1`` segment tests
        per env instead of a full walk; it reaches the full walk's answer within a few steps because
        it advances ``lookahead * cfg.step`` per call, more than the vehicle travels per control step.
        """
        first = (s + cfg.start).clamp(max=self.length)
        base = torch.maximum(gamma_s, first)
        steps = torch.arange(lookahead + 1, device=p.device) * cfg.step
        cand_s = (base[:, None] + steps).clamp(max=self.length)
        cand = self.point_at(cand_s)
        ok = geometry.segment_clear(p[:, None, :], cand, cfg.clearance)
        ok &= (cand - p[:, None, :]).norm(dim=-1) <= cfg.max_dist
        ok[:, 0] |= cand_s[:, 0] <= first + 1e-6  # the first candidate counts as visible, as in gamma()
        run = torch.cumprod(ok.to(torch.int32), dim=1)
        n_ok = run.sum(1)
        ahead = cand_s[torch.arange(len(p), device=p.device), (n_ok - 1).clamp(min=0)]
        return torch.where(n_ok > 0, ahead, first)
