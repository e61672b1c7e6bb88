"""Torch reference ray caster: every ray against every in-range primitive, exactly, on any device.

Each primitive is a solid given as the set of ray parameters ``t`` inside it: an interval
``[enter, exit]`` for the convex ones (cylinder: the quadratic of the side wall intersected with the
cap planes' slab; yawed box: three slabs in the box frame), an interval minus an interval for the
annulus (the faces' slab and the outer wall, minus the inner wall's). The first return is the
smallest ``t >= 0`` in the union, so a camera inside a solid reads 0. Rays are ``d_c = (1, a, b)``
(see :mod:`pafl.sensors.depth`), so ``t`` is the z-depth.

Memory is bounded by chunking over envs and pixels (``_CHUNK`` elements per rays x primitives
block); per env chunk only primitives whose bounding sphere meets the view frustum (cut at
``max_range``) of some env of the chunk are kept.
"""

from __future__ import annotations

import torch

from pafl.geometry import Geometry
from pafl.sensors.camera import CameraConfig

_CHUNK = 1 << 18  # elements per (rays x primitives) block; small blocks also cull per env
_TINY = 1e-12  # |direction component| below which a ray counts as parallel to a slab
_INF = float("inf")


def _slab(o: torch.Tensor, d: torch.Tensor, lo: torch.Tensor, hi: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Parameters where ``lo <= o + t d <= hi``: ``(enter, exit)``, empty as ``enter > exit``."""
    par = d.abs() < _TINY
    inv = 1.0 / torch.where(par, torch.ones_like(d), d)
    t1, t2 = (lo - o) * inv, (hi - o) * inv
    enter, exit_ = torch.minimum(t1, t2), torch.maximum(t1, t2)
    if par.any():  # parallel to the planes: inside for every t, or never
        inside = (o >= lo) & (o <= hi)
        inf = torch.full_like(enter, _INF)
        enter = torch.where(par, torch.where(inside, -inf, inf), enter)
        exit_ = torch.where(par, torch.where(inside, inf, -inf), exit_)
    return enter, exit_


def _disc(ou: torch.Tensor, ov: torch.Tensor, du: torch.Tensor, dv: torch.Tensor,
          r: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Parameters where ``(ou + t du)^2 + (ov + t dv)^2 <= r^2`` (an infinite cylinder's inside)."""
    a = du * du + dv * dv
    b = ou * du + ov * dv
    cross = ou * dv - ov * du
    disc = a * r * r - cross * cross  # = b^2 - a c, without the cancellation of far, thin cylinders
    inv = 1.0 / a.clamp(min=_TINY)
    sq = torch.sqrt(disc.clamp(min=0.0))
    inf = torch.full_like(disc, _INF)
    miss = disc < 0.0
    enter = torch.where(miss, inf, (-b - sq) * inv)
    exit_ = torch.where(miss, -inf, (sq - b) * inv)
    par = a < _TINY
    if par.any():  # parallel to the axis: inside for every t, or never
        inside = ou * ou + ov * ov <= r * r
        enter = torch.where(par, torch.where(inside, -inf, inf), enter)
        exit_ = torch.where(par, torch.where(inside, inf, -inf), exit_)
    return enter, exit_


def _first(enter: torch.Tensor, exit_: torch.Tensor) -> torch.Tensor:
    """First ``t >= 0`` of ``[enter, exit]``, ``inf`` when it has none."""
    hit = (enter <= exit_) & (exit_ >= 0)
    return torch.where(hit, enter.clamp(min=0.0), torch.full_like(enter, _INF))


def _to_yaw_frame(o: torch.Tensor, d: torch.Tensor, center: torch.Tensor, yaw: torch.Tensor) -> tuple:
    """Origins ``(n, 1, 3)`` and rays ``(n, P, 3)`` in frames ``(M,)`` yawed about z: six ``(n, ., M)``."""
    c, s = torch.cos(yaw), torch.sin(yaw)
    vx, vy, vz = o[..., 0:1] - center[:, 0], o[..., 1:2] - center[:, 1], o[..., 2:3] - center[:, 2]
    dx, dy, dz = d[..., 0:1], d[..., 1:2], d[..., 2:3]
    return (c * vx + s * vy, -s * vx + c * vy, vz, c * dx + s * dy, -s * dx + c * dy, dz.expand(*dx.shape[:-1], len(c)))


def _cylinders_t(o: torch.Tensor, d: torch.Tensor, cyl: torch.Tensor) -> torch.Tensor:
    """``(n, 1, 3)`` x ``(n, P, 3)`` x ``(C, 5)`` -> ``(n, P, C)`` first return (``inf`` = none)."""
    e1, x1 = _disc(o[..., 0:1] - cyl[:, 0], o[..., 1:2] - cyl[:, 1], d[..., 0:1], d[..., 1:2], cyl[:, 2])
    e2, x2 = _slab(o[..., 2:3].expand(*o.shape[:-1], len(cyl)), d[..., 2:3], cyl[:, 3], cyl[:, 4])
    return _first(torch.maximum(e1, e2), torch.minimum(x1, x2))


def _boxes_t(o: torch.Tensor, d: torch.Tensor, center: torch.Tensor, half: torch.Tensor,
             yaw: torch.Tensor) -> torch.Tensor:
    """``(n, P, B)`` first return on yawed boxes (slab method in the box frame)."""
    lx, ly, lz, dx, dy, dz = _to_yaw_frame(o, d, center, yaw)
    enter = torch.full(torch.broadcast_shapes(lx.shape, dx.shape), -_INF, device=d.device, dtype=d.dtype)
    exit_ = torch.full_like(enter, _INF)
    for lo, dd, h in ((lx, dx, half[:, 0]), (ly, dy, half[:, 1]), (lz, dz, half[:, 2])):
        e, x = _slab(lo.expand_as(enter), dd.expand_as(enter), -h, h)
        enter, exit_ = torch.maximum(enter, e), torch.minimum(exit_, x)
    return _first(enter, exit_)


def _annuli_t(o: torch.Tensor, d: torch.Tensor, ann: torch.Tensor) -> torch.Tensor:
    """``(n, P, A)`` first return on flat annuli: (faces' slab ∩ outer wall) minus the inner wall."""
    lu, lw, lz, du, dw, dz = _to_yaw_frame(o, d, ann[:, 0:3], ann[:, 3])
    es, xs = _slab(lu.expand(*du.shape), du, -ann[:, 6], ann[:, 6])
    eo, xo = _disc(lw, lz, dw, dz, ann[:, 5])
    ei, xi = _disc(lw, lz, dw, dz, ann[:, 4])
    enter, exit_ = torch.maximum(es, eo), torch.minimum(xs, xo)
    t = enter.clamp(min=0.0)
    in_hole = (ei < t) & (t < xi)
    t = torch.where(in_hole, xi, t)
    hit = (enter <= exit_) & (exit_ >= 0) & (t <= exit_)
    return torch.where(hit, t, torch.full_like(t, _INF))


def _bounding_spheres(g: Geometry) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """Per primitive kind: centres ``(M, 3)`` and radii ``(M,)`` of spheres around each primitive."""
    cyl = g.cylinders
    cyl_c = torch.stack((cyl[:, 0], cyl[:, 1], 0.5 * (cyl[:, 3] + cyl[:, 4])), -1)
    cyl_r = torch.sqrt(cyl[:, 2] ** 2 + (0.5 * (cyl[:, 4] - cyl[:, 3])) ** 2)
    ann = g.annuli
    ann_r = torch.sqrt(ann[:, 5] ** 2 + ann[:, 6] ** 2)
    return [(cyl_c, cyl_r), (g.box_center, g.box_half.norm(dim=-1)), (ann[:, 0:3], ann_r)]


def _in_view(o: torch.Tensor, rot: torch.Tensor, centre: torch.Tensor, radius: torch.Tensor,
             cam: CameraConfig) -> torch.Tensor:
    """``(M,)`` bool: the sphere meets the frustum (cut at ``max_range``) of some env of the chunk.

    Args:
        o: ``(n, 1, 3)`` camera centres; rot: ``(n, 3, 3)`` camera -> world.
        centre, radius: ``(M, 3)``, ``(M,)`` bounding spheres.
    """
    v = torch.einsum("nmi,nij->nmj", centre - o, rot)  # sphere centres in the camera frame (n, M, 3)
    x, y, z = v.unbind(-1)
    ta, tb = 0.5 * cam.width / cam.focal, 0.5 * cam.height / cam.focal
    ok = (x >= -radius) & (x <= cam.max_range + radius)
    ok &= (y.abs() - ta * x <= radius * (1.0 + ta * ta) ** 0.5) & (z.abs() - tb * x <= radius * (1.0 + tb * tb) ** 0.5)
    return ok.any(0)


def render_torch(geometry: Geometry, origin_w: torch.Tensor, rot_wc: torch.Tensor,
                 cam: CameraConfig) -> torch.Tensor:
    """Noise-free depth images, torch reference.

    Args:
        geometry: the obstacles (same device as the poses).
        origin_w: ``(N, 3)`` camera centres, world frame, metres.
        rot_wc: ``(N, 3, 3)`` camera -> world rotations.
        cam: intrinsics and range.

    Returns:
        ``(N, H, W)`` float32 z-depth in ``[0, max_range]``.
    """
    n_env = origin_w.shape[0]
    dev, dt = origin_w.device, origin_w.dtype
    rays = cam.rays_c(dev, dt)  # (P, 3)
    n_pix = rays.shape[0]
    out = torch.full((n_env, n_pix), _INF, device=dev, dtype=dt)
    spheres = _bounding_spheres(geometry)
    step = max(1, _CHUNK // (n_pix * max(1, geometry.num_primitives)))
    for i in range(0, n_env, step):
        o, rot = origin_w[i : i + step, None, :], rot_wc[i : i + step]  # (n, 1, 3), (n, 3, 3)
        keep = [_in_view(o, rot, c, r, cam) for c, r in spheres]  # per kind (M,)
        cyl = geometry.cylinders[keep[0]]
        box = (geometry.box_center[keep[1]], geometry.box_half[keep[1]], geometry.box_yaw[keep[1]])
        ann = geometry.annuli[keep[2]]
        kept = len(cyl) + len(box[0]) + len(ann)
        if kept == 0:
            continue
        pix_step = max(1, _CHUNK // (o.shape[0] * kept))  # bounds memory for big images or scenes
        for j in range(0, n_pix, pix_step):
            d = torch.einsum("nij,pj->npi", rot, rays[j : j + pix_step])  # (n, p, 3)
            best = out[i : i + step, j : j + pix_step]
            if len(cyl):
                best = torch.minimum(best, _cylinders_t(o, d, cyl).amin(-1))
            if len(box[0]):
                best = torch.minimum(best, _boxes_t(o, d, *box).amin(-1))
            if len(ann):
                best = torch.minimum(best, _annuli_t(o, d, ann).amin(-1))
            out[i : i + step, j : j + pix_step] = best
    return out.clamp_(max=cam.max_range).reshape(n_env, cam.height, cam.width).to(torch.float32)
