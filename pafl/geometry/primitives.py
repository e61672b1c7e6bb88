"""Primitives as batched tensors, with exact signed distance and segment clearance queries.

Primitives (all in the world frame, z up, metres):

* vertical finite cylinders ``(cx, cy, radius, z_min, z_max)``;
* boxes, yawed about z: centre, half extents, yaw (slabs with holes and rectangular gates are
  decomposed into boxes by the map loader, so they are exact boxes here);
* flat annuli (circular gates): centre, yaw of the normal, inner and outer radius, half thickness.

``sdf`` is exact for every primitive. ``segment_clear`` answers "does the straight segment a→b keep
at least ``clearance`` from every obstacle"; it is exact for cylinders taken as capsules (the side
wall, which is all that matters when columns meet floor and roof), conservative for boxes (the box
inflated by ``clearance`` in each axis, so corners are kept a little wider) and conservative by half
the sampling step for annuli (sampled every ``ANNULUS_STEP``). Conservative means a segment it
calls clear is clear.

A :class:`Geometry` may hold a bank of layouts (:meth:`Geometry.stack`, the drawn worlds of
:mod:`pafl.worlds.bank`): every query then takes ``layout``, the layout index of each leading row of its
points, and answers against that layout's primitives only, in the same one batched call (numba: a row
range per layout; torch: each row's layout gathered from padded per-layout tensors).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np
import torch

from pafl.geometry.fast import follow_torch_threads, nearest_kernel, sdf_kernel, segment_clear_kernel

ANNULUS_STEP = 0.05  # m, sample spacing of segment tests against annuli
_CHUNK = 1 << 21  # elements per (segments x primitives) block, bounds peak memory


@dataclass
class Geometry:
    """All obstacles of one world as tensors on one device.

    Attributes:
        cylinders: ``(C, 5)`` rows ``cx, cy, radius, z_min, z_max``.
        box_center: ``(B, 3)``; box_half: ``(B, 3)`` half extents; box_yaw: ``(B,)`` rad.
        annuli: ``(A, 7)`` rows ``cx, cy, cz, yaw, r_in, r_out, half_thickness``.
    """

    cylinders: torch.Tensor
    box_center: torch.Tensor
    box_half: torch.Tensor
    box_yaw: torch.Tensor
    annuli: torch.Tensor
    fast: bool = True  # numba kernels for CPU float32 queries (pafl.geometry.fast); torch otherwise
    offsets: torch.Tensor | None = None  # (L + 1, 3) long: layout l owns cylinders/boxes/annuli [off[l], off[l + 1])

    def __post_init__(self) -> None:
        self._np_cache: tuple | None = None
        self._pad_cache: tuple | None = None
        self._np64: tuple | None = None
        self._digest: str | None = None
        if self.offsets is None:
            self.offsets = torch.tensor([[0, 0, 0], [len(self.cylinders), len(self.box_center), len(self.annuli)]])
        self.offsets = self.offsets.to(torch.long).cpu()

    @classmethod
    def stack(cls, layouts: list[Geometry]) -> Geometry:
        """One geometry holding several layouts; queries then name each row's layout (``layout=``)."""
        if not layouts:
            raise ValueError("Geometry.stack: no layouts")
        if any(g.num_layouts != 1 for g in layouts):
            raise ValueError("Geometry.stack: stack single layouts only")
        dev = layouts[0].device
        parts = [torch.cat([g._tensors()[k].to(dev) for g in layouts]) for k in range(5)]
        counts = torch.tensor([[len(g.cylinders), len(g.box_center), len(g.annuli)] for g in layouts])
        off = torch.cat((torch.zeros(1, 3, dtype=torch.long), counts.cumsum(0)))
        return cls(*parts, fast=layouts[0].fast, offsets=off)

    @property
    def num_layouts(self) -> int:
        return len(self.offsets) - 1

    def layout(self, i: int) -> Geometry:
        """Layout ``i`` as a geometry of its own."""
        o0, o1 = self.offsets[i].tolist(), self.offsets[i + 1].tolist()
        t = self._tensors()
        sl = (t[0][o0[0]:o1[0]], t[1][o0[1]:o1[1]], t[2][o0[1]:o1[1]], t[3][o0[1]:o1[1]], t[4][o0[2]:o1[2]])
        return Geometry(*sl, fast=self.fast)

    def _rows_layout(self, layout: torch.Tensor | None, rows: int, what: str) -> torch.Tensor | None:
        """``(rows,)`` long layout per query row; None for a one-layout geometry queried without it."""
        if layout is None:
            if self.num_layouts > 1:
                raise ValueError(f"Geometry.{what}: this geometry holds {self.num_layouts} layouts; give layout=")
            return None
        layout = torch.as_tensor(layout, dtype=torch.long)
        if layout.dim() == 0:
            layout = layout.expand(1)
        if rows % max(1, layout.numel()) != 0:
            raise ValueError(f"Geometry.{what}: {layout.numel()} layout indices for {rows} query rows")
        return layout.reshape(-1, 1).expand(-1, rows // max(1, layout.numel())).reshape(-1)

    @classmethod
    def empty(cls, device: str | torch.device = "cpu") -> Geometry:
        z = lambda *s: torch.zeros(*s, device=device)  # noqa: E731
        return cls(z(0, 5), z(0, 3), z(0, 3), z(0), z(0, 7))

    def to(self, device: str | torch.device) -> Geometry:
        return Geometry(*(t.to(device) for t in self._tensors()), fast=self.fast, offsets=self.offsets)

    def _tensors(self) -> tuple[torch.Tensor, ...]:
        return (self.cylinders, self.box_center, self.box_half, self.box_yaw, self.annuli)

    @property
    def device(self) -> torch.device:
        return self.cylinders.device

    def digest(self) -> str:
        """SHA-256 (hex) of the obstacles' values: equal for equal geometry on any device (cache keys)."""
        if self._digest is None:
            h = hashlib.sha256()
            for t in self._tensors():
                h.update(t.detach().cpu().contiguous().numpy().tobytes())
            if self.num_layouts > 1:  # a single layout keeps the digest it always had (path caches stay valid)
                h.update(self.offsets.numpy().tobytes())
            self._digest = h.hexdigest()
        return self._digest

    def _use_fast(self, x: torch.Tensor) -> bool:
        return self.fast and x.device.type == "cpu" and x.dtype == torch.float32

    def _np(self) -> tuple:
        """The kernels' arrays: cylinders (each layout's sorted by cx), boxes, annuli, then the three offset arrays."""
        if self._np_cache is None:
            arrays = [t.detach().cpu().contiguous().numpy() for t in self._tensors()]
            cyl, off = arrays[0], self.offsets.numpy()
            order = [o0 + cyl[o0:o1, 0].argsort(kind="stable") for o0, o1 in zip(off[:-1, 0], off[1:, 0])]
            arrays[0] = cyl[np.concatenate(order)].copy() if len(cyl) else cyl
            self._np_cache = (*arrays, *(np.ascontiguousarray(off[:, k]) for k in range(3)))
        return self._np_cache

    def _np_layout(self, layout: torch.Tensor | None, rows: int) -> np.ndarray:
        return np.zeros(rows, dtype=np.int64) if layout is None else layout.contiguous().numpy()

    def _padded(self) -> tuple[torch.Tensor, ...]:
        """Per-layout primitives padded to one count: ``(L, C_max, 5)``, ``(L, B_max, 3)`` x2, ``(L, B_max)``,
        ``(L, A_max, 7)``; padding rows are primitives far away (never nearest, never hit)."""
        if self._pad_cache is None:
            far = 1.0e6
            fill = (torch.tensor([far, far, 0.0, 0.0, 0.0]), torch.tensor([far, far, far]), torch.zeros(3),
                    torch.zeros(()), torch.tensor([far, far, far, 0.0, 0.0, 0.0, 0.0]))
            kinds = (0, 1, 1, 1, 2)
            out = []
            for t, f, k in zip(self._tensors(), fill, kinds):
                off = self.offsets[:, k].tolist()
                width = max(1, max(b - a for a, b in zip(off[:-1], off[1:])))
                pad = f.to(t.device, t.dtype).expand(self.num_layouts, width, *t.shape[1:]).clone()
                for layout_i, (a, b) in enumerate(zip(off[:-1], off[1:])):
                    pad[layout_i, : b - a] = t[a:b]
                out.append(pad)
            self._pad_cache = tuple(out)
        return self._pad_cache

    @property
    def num_primitives(self) -> int:
        return len(self.cylinders) + len(self.box_center) + len(self.annuli)

    # ------------------------------------------------------------------ signed distance
    def sdf(self, points: torch.Tensor, layout: torch.Tensor | None = None) -> torch.Tensor:
        """Signed distance to the nearest obstacle surface (negative inside).

        Args:
            points: ``(M, ..., 3)`` world positions (any shape ``(..., 3)`` without ``layout``).
            layout: ``(M,)`` long, the layout of each leading row (a bank of layouts only; broadcast over the
                rest of the row).

        Returns:
            ``(M, ...)`` distances in metres; ``+inf`` for a world without obstacles.
        """
        shape = points.shape[:-1]
        p = points.reshape(-1, 3)
        lay = self._rows_layout(layout, p.shape[0], "sdf")
        if self._use_fast(p):
            arr = self._np()
            out = torch.empty(p.shape[0], dtype=torch.float32)
            follow_torch_threads()
            sdf_kernel(p.detach().contiguous().numpy(), self._np_layout(lay, p.shape[0]), *arr, out.numpy())
            return out.reshape(shape)
        out = torch.full((p.shape[0],), float("inf"), device=p.device, dtype=p.dtype)
        prims = self._tensors() if lay is None else self._padded()
        n_cyl, n_box, n_ann = (int(v) for v in self.offsets[-1])
        width = (lambda t: t.shape[1]) if lay is not None else len
        step = max(1, _CHUNK // max(1, width(prims[0]) + width(prims[1]) + width(prims[4])))
        for i in range(0, p.shape[0], step):
            q = p[i : i + step]
            cyl, bc, bh, by, ann = prims if lay is None else (t[lay[i : i + step].to(t.device)] for t in prims)
            d = out[i : i + step]
            if n_cyl:
                d = torch.minimum(d, _cylinder_sdf(q, cyl).amin(-1))
            if n_box:
                d = torch.minimum(d, _box_sdf(q, bc, bh, by).amin(-1))
            if n_ann:
                d = torch.minimum(d, _annulus_sdf(q, ann).amin(-1))
            out[i : i + step] = d
        if lay is not None:  # a layout without obstacles: +inf, not the distance to the padding far away
            empty = (self.offsets[1:] - self.offsets[:-1]).sum(-1) == 0
            out[empty[lay].to(out.device)] = float("inf")
        return out.reshape(shape)

    def nearest_primitive(self, point: torch.Tensor) -> tuple[str, int, float]:
        """The primitive nearest to one point of a single-layout geometry: its kind (``cylinder``, ``box`` or
        ``annulus``), its row in that kind's tensor and its signed distance (exact, the torch kernels)."""
        if self.num_layouts != 1:
            raise ValueError("Geometry.nearest_primitive: a single layout (Geometry.layout(i) of a bank)")
        if self.num_primitives == 0:
            raise ValueError("Geometry.nearest_primitive: a world without obstacles")
        q = point.reshape(1, 3).to(self.device, torch.float32)
        best = ("", -1, float("inf"))
        for kind, d in (("cylinder", _cylinder_sdf(q, self.cylinders)),
                        ("box", _box_sdf(q, self.box_center, self.box_half, self.box_yaw)),
                        ("annulus", _annulus_sdf(q, self.annuli))):
            if d.shape[1] and float(d.min()) < best[2]:
                best = (kind, int(d[0].argmin()), float(d.min()))
        return best

    # ------------------------------------------------------------------ nearest obstacles
    def nearest(self, points: torch.Tensor, k: int, far: float, layout: torch.Tensor | None = None
                ) -> tuple[torch.Tensor, torch.Tensor]:
        """The nearest surface point of each of the ``k`` nearest primitives (a point inside one: itself, at 0).

        Args:
            points: ``(M, 3)`` world positions. k: how many primitives. far: m; fewer within it are padded with
                the query point itself at distance ``far``. layout: ``(M,)`` (a bank of layouts only).

        Returns:
            ``(M, k, 3)`` surface points (world frame) and ``(M, k)`` their distances, nearest first. CPU float32
            queries use the numba kernel; others the torch reference (cylinders and boxes; annuli are left out).
        """
        p = points.reshape(-1, 3)
        lay = self._rows_layout(layout, p.shape[0], "nearest")
        if self._use_fast(p):
            pts = torch.empty(p.shape[0], k, 3, dtype=torch.float64)
            dist = torch.empty(p.shape[0], k, dtype=torch.float64)
            if self._np64 is None:
                self._np64 = tuple(a.astype(np.float64) if a.dtype.kind == "f" else a for a in self._np())
            follow_torch_threads()
            nearest_kernel(p.detach().double().contiguous().numpy(), self._np_layout(lay, p.shape[0]), *self._np64,
                           float(far), pts.numpy(), dist.numpy())
            return pts.float(), dist.float()
        prims = self._tensors() if lay is None else tuple(t[lay.to(t.device)] for t in self._padded())
        cyl, bc, bh, by = prims[0], prims[1], prims[2], prims[3]
        q_cyl = _cylinder_closest(p, cyl)  # (M, C, 3)
        q_box = _box_closest(p, bc, bh, by)  # (M, B, 3)
        q = torch.cat((q_cyl, q_box), dim=1)
        d = (q - p[:, None, :]).norm(dim=-1)
        pad = max(0, k - d.shape[1])
        d = torch.cat((d, d.new_full((len(p), pad), far)), 1)
        q = torch.cat((q, p[:, None, :].expand(-1, pad, 3)), 1)
        d, idx = d.topk(k, dim=1, largest=False)
        q = q.gather(1, idx[..., None].expand(-1, -1, 3))
        far_ = d >= far
        return torch.where(far_[..., None], p[:, None, :].expand_as(q), q), d.clamp(max=far)

    # ------------------------------------------------------------------ segments
    def segment_clear(self, a: torch.Tensor, b: torch.Tensor, clearance: float,
                      layout: torch.Tensor | None = None) -> torch.Tensor:
        """Whether each segment a→b keeps at least ``clearance`` from every obstacle.

        Args:
            a: ``(M, ..., 3)`` segment starts; b: ``(M, ..., 3)`` segment ends (broadcast together).
            clearance: metres.
            layout: ``(M,)`` long, the layout of each leading row (a bank of layouts only).

        Returns:
            ``(M, ...)`` bool, True where the whole segment is clear (conservative, see module doc).
        """
        a, b = torch.broadcast_tensors(a, b)
        shape = a.shape[:-1]
        a2, b2 = a.reshape(-1, 3), b.reshape(-1, 3)
        lay = self._rows_layout(layout, a2.shape[0], "segment_clear")
        if self._use_fast(a2):
            cyl, bc, bh, by, ann, co, bo, ao = self._np()
            res = torch.empty(a2.shape[0], dtype=torch.bool)
            follow_torch_threads()
            segment_clear_kernel(a2.detach().contiguous().numpy(), b2.detach().contiguous().numpy(),
                                 self._np_layout(lay, a2.shape[0]), float(clearance), cyl, bc, bh, by, ann,
                                 co, bo, ao, ANNULUS_STEP, res.numpy())
            return res.reshape(shape)
        clear = torch.ones(a2.shape[0], dtype=torch.bool, device=a.device)
        prims = self._tensors() if lay is None else self._padded()
        n_cyl, n_box, n_ann = (int(v) for v in self.offsets[-1])
        width = (lambda t: t.shape[1]) if lay is not None else len
        per_row = max(1, width(prims[0]) + width(prims[1]) + 64 * width(prims[4]))
        step = max(1, _CHUNK // per_row)
        for i in range(0, a2.shape[0], step):
            sa, sb = a2[i : i + step], b2[i : i + step]
            cyl, bc, bh, by, ann = prims if lay is None else (t[lay[i : i + step].to(t.device)] for t in prims)
            c = clear[i : i + step]
            if n_cyl:
                c &= (_segment_cylinder_distance(sa, sb, cyl) >= clearance).all(-1)
            if n_box:
                c &= ~_segment_hits_inflated_box(sa, sb, bc, bh, by, clearance).any(-1)
            if n_ann:
                c &= _segment_clear_of_annuli(sa, sb, ann, clearance)
            clear[i : i + step] = c
        return clear.reshape(shape)


# ---------------------------------------------------------------------- per-primitive kernels
def _rotate_into_yaw(v: torch.Tensor, yaw: torch.Tensor) -> torch.Tensor:
    """Express world vectors ``(N, M, 3)`` in frames yawed by ``yaw`` ``(M,)`` (x along yaw)."""
    c, s = torch.cos(yaw), torch.sin(yaw)
    x = c * v[..., 0] + s * v[..., 1]
    y = -s * v[..., 0] + c * v[..., 1]
    return torch.stack((x, y, v[..., 2]), dim=-1)


def _box_like_sdf(qx: torch.Tensor, qy: torch.Tensor, qz: torch.Tensor | None = None) -> torch.Tensor:
    """SDF from per-axis excess ``|local| - half`` (2-D when ``qz`` is None)."""
    qs = (qx, qy) if qz is None else (qx, qy, qz)
    outside = torch.sqrt(sum(q.clamp(min=0.0) ** 2 for q in qs))
    inside = torch.stack(qs, -1).amax(-1).clamp(max=0.0)
    return outside + inside


def _cylinder_sdf(p: torch.Tensor, cyl: torch.Tensor) -> torch.Tensor:
    """``(N, 3)`` x ``(C, 5)`` (or per row ``(N, C, 5)``, as every kernel here) -> ``(N, C)`` exact SDF of
    vertical finite cylinders."""
    dx = p[:, None, 0] - cyl[..., 0]
    dy = p[:, None, 1] - cyl[..., 1]
    dr = torch.sqrt(dx * dx + dy * dy) - cyl[..., 2]
    zc = 0.5 * (cyl[..., 3] + cyl[..., 4])
    dz = (p[:, None, 2] - zc).abs() - 0.5 * (cyl[..., 4] - cyl[..., 3])
    return _box_like_sdf(dr, dz)


def _box_sdf(p: torch.Tensor, center: torch.Tensor, half: torch.Tensor, yaw: torch.Tensor) -> torch.Tensor:
    """``(N, 3)`` -> ``(N, B)`` exact SDF of yawed boxes."""
    local = _rotate_into_yaw(p[:, None, :] - center, yaw)
    q = local.abs() - half
    return _box_like_sdf(q[..., 0], q[..., 1], q[..., 2])


def _annulus_sdf(p: torch.Tensor, ann: torch.Tensor) -> torch.Tensor:
    """``(N, 3)`` -> ``(N, A)`` exact SDF of flat annuli (normal = yaw direction, horizontal)."""
    local = _rotate_into_yaw(p[:, None, :] - ann[..., 0:3], ann[..., 3])
    u = local[..., 0]  # along the normal
    rho = torch.sqrt(local[..., 1] ** 2 + local[..., 2] ** 2)
    mid = 0.5 * (ann[..., 4] + ann[..., 5])
    half_w = 0.5 * (ann[..., 5] - ann[..., 4])
    return _box_like_sdf((rho - mid).abs() - half_w, u.abs() - ann[..., 6])


def _cylinder_closest(p: torch.Tensor, cyl: torch.Tensor) -> torch.Tensor:
    """``(N, 3)`` x ``(C, 5)`` (or ``(N, C, 5)``) -> ``(N, C, 3)`` nearest point of each solid vertical cylinder."""
    dx, dy = p[:, None, 0] - cyl[..., 0], p[:, None, 1] - cyl[..., 1]
    rho = torch.sqrt(dx * dx + dy * dy)
    s = torch.where(rho > 0, (cyl[..., 2] / rho.clamp(min=1e-12)).clamp(max=1.0), torch.zeros_like(rho))
    z = torch.minimum(torch.maximum(p[:, None, 2].expand_as(rho), cyl[..., 3]), cyl[..., 4])
    return torch.stack((cyl[..., 0] + s * dx, cyl[..., 1] + s * dy, z), -1)


def _box_closest(p: torch.Tensor, center: torch.Tensor, half: torch.Tensor, yaw: torch.Tensor) -> torch.Tensor:
    """``(N, 3)`` -> ``(N, B, 3)`` nearest point of each solid yawed box (its local point clamped to the box)."""
    local = _rotate_into_yaw(p[:, None, :] - center, yaw)
    q = torch.maximum(torch.minimum(local, half), -half)
    c, s = torch.cos(yaw), torch.sin(yaw)
    return torch.stack((center[..., 0] + c * q[..., 0] - s * q[..., 1], center[..., 1] + s * q[..., 0] + c * q[..., 1],
                        center[..., 2] + q[..., 2]), -1)


def _segment_cylinder_distance(a: torch.Tensor, b: torch.Tensor, cyl: torch.Tensor) -> torch.Tensor:
    """``(N, 3)`` segments x ``(C, 5)`` cylinders -> ``(N, C)`` distance to the capsule surface.

    Closest points between segment ``a + s d1`` and the axis ``p2 + t d2`` (both params in [0, 1])
    following the clamped solution of Ericson, Real-Time Collision Detection, 5.1.9.
    """
    d1 = (b - a)[:, None, :]  # (N, 1, 3)
    p2 = torch.stack((cyl[..., 0], cyl[..., 1], cyl[..., 3]), -1)  # (C, 3)
    h = (cyl[..., 4] - cyl[..., 3])  # axis direction is (0, 0, h)
    r = a[:, None, :] - p2  # (N, C, 3)
    aa = (d1 * d1).sum(-1)  # (N, 1)
    ee = h * h  # (C,)
    f = h * r[..., 2]  # d2 . r
    c = (d1 * r).sum(-1)  # d1 . r
    bb = h * d1[..., 2]  # d1 . d2
    denom = aa * ee - bb * bb
    s = torch.where(denom > 1e-12, ((bb * f - c * ee) / denom.clamp(min=1e-12)).clamp(0, 1), torch.zeros_like(c))
    t = (bb * s + f) / ee.clamp(min=1e-12)
    t_cl = t.clamp(0, 1)
    s = torch.where(t != t_cl, ((bb * t_cl - c) / aa.clamp(min=1e-12)).clamp(0, 1), s)
    s = torch.where(aa > 1e-12, s, torch.zeros_like(s))
    c1 = a[:, None, :] + s[..., None] * d1
    c2x, c2y = cyl[..., 0], cyl[..., 1]
    c2z = cyl[..., 3] + t_cl * h
    dist = torch.sqrt((c1[..., 0] - c2x) ** 2 + (c1[..., 1] - c2y) ** 2 + (c1[..., 2] - c2z) ** 2)
    return dist - cyl[..., 2]


def _segment_hits_inflated_box(a: torch.Tensor, b: torch.Tensor, center: torch.Tensor, half: torch.Tensor,
                               yaw: torch.Tensor, clearance: float) -> torch.Tensor:
    """``(N, 3)`` segments -> ``(N, B)`` bool: the segment meets the box grown by ``clearance``."""
    la = _rotate_into_yaw(a[:, None, :] - center, yaw)
    lb = _rotate_into_yaw(b[:, None, :] - center, yaw)
    d = lb - la
    hh = half + clearance
    tiny = torch.full_like(d, 1e-12)
    d_safe = torch.where(d.abs() < 1e-12, torch.where(d < 0, -tiny, tiny), d)
    t1 = (-hh - la) / d_safe
    t2 = (hh - la) / d_safe
    t_enter = torch.minimum(t1, t2).amax(-1)
    t_exit = torch.maximum(t1, t2).amin(-1)
    return (t_enter <= t_exit) & (t_exit >= 0.0) & (t_enter <= 1.0)


def _segment_clear_of_annuli(a: torch.Tensor, b: torch.Tensor, ann: torch.Tensor, clearance: float) -> torch.Tensor:
    """``(N, 3)`` segments -> ``(N,)`` bool, sampled every ``ANNULUS_STEP`` with a Lipschitz margin."""
    length = (b - a).norm(dim=-1)
    n = int(torch.ceil(length.max() / ANNULUS_STEP).item()) + 1 if len(a) else 1
    n = max(n, 2)
    t = torch.linspace(0.0, 1.0, n, device=a.device, dtype=a.dtype)
    pts = a[:, None, :] + t[None, :, None] * (b - a)[:, None, :]  # (N, n, 3)
    if ann.dim() == 3:  # per-row annuli: each sample point takes its segment's
        ann = ann.repeat_interleave(n, dim=0)
    d = _annulus_sdf(pts.reshape(-1, 3), ann).amin(-1).reshape(len(a), n).amin(-1)
    margin = 0.5 * length / (n - 1)
    return d >= clearance + margin
