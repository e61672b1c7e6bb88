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

import copy
from dataclasses import dataclass

import torch

from pafl.geometry import Geometry
from pafl.path.fast import point_tangent_kernel
from pafl.schema import NONNEG, NUM, POS, ranged


@dataclass
class GammaConfig:
    """Parameters of γ(t) (``env.gamma``). All metres."""

    clearance: float = ranged(0.15, NONNEG)
    start: float = ranged(0.25, NUM)
    step: float = ranged(0.2, POS)
    max_dist: float = ranged(4.5, POS)


class GuidingPath:
    """A polyline through a case's waypoints, or a stack of them (one per case) queried per env.

    Built from one polyline; :meth:`stack` joins several (the cases of a multi-case env), padded to one
    segment count with zero-length segments at the goal. Every query takes ``case``: ``(N,)`` long, the
    path each env follows; None means the first (the only one of a single path).

    Args:
        vertices: ``(K, 3)`` path vertices from start to goal.
        target_s: arc length of each target (waypoints then goal) along the path, ``(T,)``.
    """

    def __init__(self, vertices: torch.Tensor, target_s: torch.Tensor):
        self.vertices = vertices
        self.target_s = target_s
        self.paths = [self]
        d = vertices[1:] - vertices[:-1]
        seg_len = d.norm(dim=-1)
        cum = torch.cat((torch.zeros(1, device=vertices.device), torch.cumsum(seg_len, 0)))
        self._set(vertices[None, :-1], seg_len[None], (d / seg_len.clamp(min=1e-9)[:, None])[None], cum[None])

    def _set(self, a: torch.Tensor, seg_len: torch.Tensor, seg_dir: torch.Tensor, cum: torch.Tensor) -> None:
        """Stacked segments ``(C, S, ...)`` and cumulative lengths ``(C, S + 1)``."""
        self._a, self._seg_len, self._dir, self._cum = a, seg_len, seg_dir, cum
        self.lengths = cum[:, -1]  # (C,) m
        self.num_cases = len(cum)
        # the single path's views (what callers of one path read)
        self.a, self.seg_len, self.seg_dir, self.cum = a[0], seg_len[0], seg_dir[0], cum[0]
        self.length = float(self.lengths[0])

    @classmethod
    def stack(cls, paths: list[GuidingPath]) -> GuidingPath:
        """One object answering for several paths (case ``c`` is ``paths[c]``); ``length``, ``vertices`` and
        ``target_s`` stay those of the first, ``paths[c]`` keeps each one."""
        if len(paths) == 1:
            return paths[0]
        s = max(len(p.seg_len) for p in paths)

        def pad(t: torch.Tensor, n: int) -> torch.Tensor:  # repeat the last row up to n rows
            return torch.cat((t, t[-1:].expand(n - len(t), *t.shape[1:])))

        out = copy.copy(paths[0])
        out._set(torch.stack([pad(p.a, s) if len(p.a) < s else p.a for p in paths]),
                 torch.stack([torch.cat((p.seg_len, p.seg_len.new_zeros(s - len(p.seg_len)))) for p in paths]),
                 torch.stack([pad(p.seg_dir, s) for p in paths]),  # padded segments keep the goal's tangent
                 torch.stack([pad(p.cum, s + 1) for p in paths]))
        # padded segments start at the goal: their start point is the last vertex, not the last segment's start
        for c, p in enumerate(paths):
            out._a[c, len(p.seg_len):] = p.vertices[-1]
        out.paths = list(paths)
        return out

    @property
    def device(self) -> torch.device:
        return self.vertices.device

    def to(self, device: str | torch.device) -> GuidingPath:
        return GuidingPath.stack([GuidingPath(p.vertices.to(device), p.target_s.to(device)) for p in self.paths])

    def length_of(self, case: torch.Tensor | None, n: int) -> torch.Tensor:
        """``(n,)`` m: the length of each env's path."""
        return self.lengths[case] if case is not None else self.lengths[0].expand(n)

    def _locate(self, s: torch.Tensor, case: torch.Tensor | None) -> tuple[torch.Tensor | None, ...]:
        """Arc lengths ``(N, k)`` (per env) -> (case rows ``(N, k)``, segment index ``(N, k)``, s clamped).

        One path (``case`` None): no case rows (None), and the search runs on its own 1-D cumulative lengths
        instead of a per-env copy of them (the same indices and values, a fraction of the work)."""
        if case is None:
            s = torch.minimum(s.clamp(min=0.0), self.lengths[0])
            i = (torch.searchsorted(self.cum, s.contiguous(), right=True) - 1).clamp(0, len(self.seg_len) - 1)
            return None, i, s
        n = s.shape[0]
        c = case if case is not None else torch.zeros(n, dtype=torch.long, device=s.device)
        s = torch.minimum(s.clamp(min=0.0), self.lengths[c][:, None])
        cum = self._cum[c]
        i = (torch.searchsorted(cum, s.contiguous(), right=True) - 1).clamp(0, self._seg_len.shape[1] - 1)
        return c[:, None].expand_as(i), i, s

    def _per_env(self, s: torch.Tensor, case: torch.Tensor | None) -> torch.Tensor:
        """``s`` as ``(N, k)``: per env when ``case`` is given, else each value its own row."""
        return s.reshape(len(case), -1) if case is not None else s.reshape(-1, 1)

    def point_at(self, s: torch.Tensor, case: torch.Tensor | None = None) -> torch.Tensor:
        """Arc lengths ``(...)`` (``(N, ...)`` with ``case``) -> points ``(..., 3)`` (clamped to the path)."""
        return self.point_and_tangent_at(s, case)[0]

    def tangent_at(self, s: torch.Tensor, case: torch.Tensor | None = None) -> torch.Tensor:
        """Arc lengths ``(...)`` (``(N, ...)`` with ``case``) -> unit tangents ``(..., 3)``."""
        c, i, _ = self._locate(self._per_env(s, case), case)
        tan = self.seg_dir[i] if c is None else self._dir[c, i]
        return tan.reshape(*s.shape, 3)

    def point_and_tangent_at(self, s: torch.Tensor, case: torch.Tensor | None = None
                             ) -> tuple[torch.Tensor, torch.Tensor]:
        """:meth:`point_at` and :meth:`tangent_at` of the same arc lengths from one search: ``(..., 3)`` each.

        CPU float32 queries run the numba kernel of :mod:`pafl.path.fast` (the same floats, bit for bit, in one
        call); other devices and dtypes the torch code below, which is its reference."""
        if s.device.type == "cpu" and s.dtype == torch.float32 and self._a.dtype == torch.float32:
            return self._point_and_tangent_fast(s, case)
        return self._point_and_tangent_torch(s, case)

    def _point_and_tangent_torch(self, s: torch.Tensor, case: torch.Tensor | None
                                 ) -> tuple[torch.Tensor, torch.Tensor]:
        c, i, s2 = self._locate(self._per_env(s, case), case)
        if c is None:
            a, cum, tan = self.a[i], self.cum[i], self.seg_dir[i]
        else:
            a, cum, tan = self._a[c, i], self._cum[c, i], self._dir[c, i]
        pts = a + (s2 - cum)[..., None] * tan
        return pts.reshape(*s.shape, 3), tan.reshape(*s.shape, 3)

    def _point_and_tangent_fast(self, s: torch.Tensor, case: torch.Tensor | None
                                ) -> tuple[torch.Tensor, torch.Tensor]:
        q = self._per_env(s, case).contiguous()
        rows = case.contiguous() if case is not None else torch.zeros(len(q), dtype=torch.long)
        pts, tan = torch.empty(*q.shape, 3), torch.empty(*q.shape, 3)
        point_tangent_kernel(q.numpy(), rows.numpy(), self._a.numpy(), self._dir.numpy(), self._cum.numpy(),
                             self.lengths.numpy(), pts.numpy(), tan.numpy())
        return pts.reshape(*s.shape, 3), tan.reshape(*s.shape, 3)

    def project(self, p: torch.Tensor, s_prev: torch.Tensor | None = None,
                window: tuple[float, float] = (-2.0, 4.0), case: torch.Tensor | None = None
                ) -> tuple[torch.Tensor, torch.Tensor]:
        """Progress of points ``p`` ``(N, 3)``.

        Args:
            s_prev: ``(N,)`` previous progress; only segments overlapping
                ``[s_prev + window[0], s_prev + window[1]]`` are considered. None searches all.
            case: ``(N,)`` each env's path (None: the first).

        Returns:
            ``s`` ``(N,)`` arc length of the projection and ``dist`` ``(N,)`` distance to the path.
        """
        if case is None:
            a, seg_dir, seg_len, cum = self._a[0], self._dir[0], self._seg_len[0], self._cum[0].expand(len(p), -1)
        else:
            a, seg_dir, seg_len, cum = self._a[case], self._dir[case], self._seg_len[case], self._cum[case]
        rel = p[:, None, :] - a  # (N, S, 3)
        t = (rel * seg_dir).sum(-1).clamp(min=0.0)
        t = torch.minimum(t, seg_len)
        closest = a + t[..., None] * seg_dir
        dist = (p[:, None, :] - closest).norm(dim=-1)
        if s_prev is not None:
            lo, hi = s_prev[:, None] + window[0], s_prev[:, None] + window[1]
            outside = (cum[:, 1:] < lo) | (cum[:, :-1] > hi)
            dist = dist.masked_fill(outside, float("inf"))
        best = dist.argmin(-1)
        idx = torch.arange(len(p), device=p.device)
        return cum[idx, best] + t[idx, best], dist[idx, best]

    def gamma(self, p: torch.Tensor, s: torch.Tensor, geometry: Geometry, cfg: GammaConfig,
              case: torch.Tensor | None = None, layout: torch.Tensor | None = None) -> torch.Tensor:
        """Exact γ: arc length ``(N,)`` of the farthest visible candidate ahead of ``s`` (full walk).

        The first candidate (``s + cfg.start``) counts as visible, as in the reading this follows. ``layout``
        ``(N,)``: each env's layout where ``geometry`` is a bank of drawn layouts.
        """
        length = self.length_of(case, len(p))
        k = int(float(self.lengths.max()) / cfg.step) + 2
        cand_s = torch.minimum(s[:, None] + cfg.start + cfg.step * torch.arange(k, device=p.device), length[:, None])
        cand = self.point_at(cand_s, case)  # (N, k, 3)
        ok = geometry.segment_clear(p[:, None, :], cand, cfg.clearance, layout=layout)
        ok &= (cand - p[:, None, :]).norm(dim=-1) <= cfg.max_dist
        ok[:, 0] = True
        run = torch.cumprod(ok.to(torch.int32), dim=1)  # 1 until the first blocked candidate
        last = (run.sum(1) - 1).clamp(min=0)
        return cand_s[torch.arange(len(p), device=p.device), last]

    def gamma_update(self, p: torch.Tensor, s: torch.Tensor, gamma_s: torch.Tensor, geometry: Geometry,
                     cfg: GammaConfig, lookahead: int = 2, case: torch.Tensor | None = None,
                     layout: torch.Tensor | None = None) -> torch.Tensor:
        """Incremental γ for a control loop: test the previous γ and ``lookahead`` candidates past it.

        Keeps γ where it was if still visible, advances over consecutive visible candidates, and falls
        back to ``s + cfg.start`` when the previous γ is hidden. Costs ``lookahead + 1`` segment tests
        per env instead of a full walk; it reaches the full walk's answer within a few steps because
        it advances ``lookahead * cfg.step`` per call, more than the vehicle travels per control step.
        """
        return self.gamma_step(p, s, gamma_s, geometry, cfg, lookahead, case, layout)[0]

    def gamma_step(self, p: torch.Tensor, s: torch.Tensor, gamma_s: torch.Tensor, geometry: Geometry,
                   cfg: GammaConfig, lookahead: int = 2, case: torch.Tensor | None = None,
                   layout: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """:meth:`gamma_update` and the point there, ``(N,)`` m and ``(N, 3)`` (what ``point_at`` of it gives):
        the fallback ``s + cfg.start`` is looked up beside the candidates, so one search serves both."""
        length = self.length_of(case, len(p))
        first = torch.minimum(s + cfg.start, length)
        base = torch.maximum(gamma_s, first)
        steps = torch.arange(lookahead + 1, device=p.device) * cfg.step
        cand_s = torch.minimum(base[:, None] + steps, length[:, None])
        pts = self.point_at(torch.cat((cand_s, first[:, None]), 1), case)  # (N, lookahead + 2, 3)
        cand = pts[:, :-1]
        ok = geometry.segment_clear(p[:, None, :], cand, cfg.clearance, layout=layout)
        ok &= (cand - p[:, None, :]).norm(dim=-1) <= cfg.max_dist
        ok[:, 0] |= cand_s[:, 0] <= first + 1e-6  # the first candidate counts as visible, as in gamma()
        run = torch.cumprod(ok.to(torch.int32), dim=1)
        n_ok = run.sum(1)
        rows, last = torch.arange(len(p), device=p.device), (n_ok - 1).clamp(min=0)
        seen = n_ok > 0
        return torch.where(seen, cand_s[rows, last], first), torch.where(seen[:, None], cand[rows, last], pts[:, -1])
