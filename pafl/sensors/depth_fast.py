"""Numba CPU ray caster: the same solids as :mod:`pafl.sensors.depth_torch`, rasterised per primitive.

Per env (in parallel over envs), each primitive is culled three times before any ray is cast:

1. bounding sphere against the range sphere of the frustum (``CameraConfig.cull_radius``);
2. its bounding box (8 corners) clipped to the z-depth slab ``[NEAR, max_range]`` of the camera and
   projected: only pixels whose centre falls inside that screen rectangle can see it (an empty
   rectangle is a primitive out of view);
3. per pixel, a primitive whose nearest clipped z-depth is not nearer than the pixel's current
   return is skipped (early z).

The surviving rays get the exact test: the side wall's quadratic with the cap planes for
cylinders, three slabs in the box frame for yawed boxes, the faces' slab and the outer wall minus
the inner wall for annuli. Arithmetic is float64; the image is float32.

Threads: torch's intra-op count, or ``PAFL_NUMBA_THREADS`` where set (:func:`pafl.geometry.fast.follow_torch_threads`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb
import numpy as np
import torch

from pafl.geometry import Geometry
from pafl.geometry.fast import _PAR, follow_torch_threads  # numba options; numba's threads follow torch's
from pafl.sensors.camera import CameraConfig

NEAR = 1e-6  # m, near plane of the culling rectangle; returns nearer than this are not looked for
_CYL, _BOX, _ANN = 0, 1, 2


@dataclass(frozen=True)
class FastScene:
    """A :class:`Geometry` as float64 arrays for the kernel.

    Attributes:
        kind: ``(M,)`` int64, 0 cylinder, 1 box, 2 annulus (boxes first: floors bound early z).
        frame: ``(M, 5)`` primitive frame ``x, y, z, cos yaw, sin yaw`` (cylinders: ``cx, cy, 0, 1, 0``).
        shape: ``(M, 3)`` cylinder ``r, z_min, z_max``; box half extents; annulus ``r_in, r_out, half_thickness``.
        sphere: ``(M, 4)`` bounding sphere ``x, y, z, radius``.
        corners: ``(M, 8, 3)`` bounding-box corners, corner ``k`` at ``(±, ±, ±)`` by bits 0, 1, 2 of ``k``.
        off: ``(L + 1,)`` int64: layout ``l`` of a bank (:meth:`Geometry.stack`) owns primitives ``off[l]:off[l+1]``.
    """

    kind: np.ndarray
    frame: np.ndarray
    shape: np.ndarray
    sphere: np.ndarray
    corners: np.ndarray
    off: np.ndarray

    @classmethod
    def from_geometry(cls, g: Geometry) -> FastScene:
        """The scene of every layout of ``g``, one block per layout (boxes first within each)."""
        blocks = [cls._one(g.layout(i) if g.num_layouts > 1 else g) for i in range(g.num_layouts)]
        off = np.concatenate(([0], np.cumsum([len(b[0]) for b in blocks]))).astype(np.int64)
        return cls(*(np.ascontiguousarray(np.concatenate([b[k] for b in blocks])) for k in range(5)), off)

    @staticmethod
    def _one(g: Geometry) -> tuple[np.ndarray, ...]:
        f64 = lambda t: t.detach().cpu().double().numpy().reshape(-1, t.shape[-1] if t.dim() > 1 else 1)  # noqa: E731
        cyl, bc, bh, by, ann = f64(g.cylinders), f64(g.box_center), f64(g.box_half), f64(g.box_yaw)[:, 0], f64(g.annuli)
        nb_, nc, na = len(bc), len(cyl), len(ann)
        kind = np.concatenate((np.full(nb_, _BOX), np.full(nc, _CYL), np.full(na, _ANN))).astype(np.int64)
        centre = np.concatenate((bc, np.c_[cyl[:, 0], cyl[:, 1], 0.5 * (cyl[:, 3] + cyl[:, 4])], ann[:, 0:3]))
        yaw = np.concatenate((by, np.zeros(nc), ann[:, 3]))
        half = np.concatenate((bh, np.c_[cyl[:, 2], cyl[:, 2], 0.5 * (cyl[:, 4] - cyl[:, 3])],
                               np.c_[ann[:, 6], ann[:, 5], ann[:, 5]]))  # local box of every primitive
        shape = np.concatenate((bh, cyl[:, 2:5], ann[:, 4:7]))
        frame = np.c_[centre, np.cos(yaw), np.sin(yaw)]
        frame[nb_ : nb_ + nc, 2] = 0.0  # cylinders: z is absolute (z_min, z_max in shape)
        signs = np.array([[(k >> b & 1) * 2.0 - 1.0 for b in range(3)] for k in range(8)])  # (8, 3)
        local = signs[None] * half[:, None, :]  # (M, 8, 3)
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        corners = np.stack((centre[:, None, 0] + c * local[..., 0] - s * local[..., 1],
                            centre[:, None, 1] + s * local[..., 0] + c * local[..., 1],
                            centre[:, None, 2] + local[..., 2]), -1)
        sphere = np.c_[centre, np.linalg.norm(half, axis=-1)]
        arr = lambda x: np.ascontiguousarray(x, dtype=np.float64)  # noqa: E731
        return (kind, arr(frame).reshape(-1, 5), arr(shape).reshape(-1, 3), arr(sphere).reshape(-1, 4),
                arr(corners).reshape(-1, 8, 3))

    def layouts(self, layout: torch.Tensor | None, n: int) -> np.ndarray:
        """``(n,)`` int64 layout per env (zeros for a one-layout scene); a bank needs ``layout``."""
        if layout is None:
            if len(self.off) > 2:
                raise ValueError(f"depth: the scene holds {len(self.off) - 1} layouts; give layout=")
            return np.zeros(n, dtype=np.int64)
        return layout.detach().cpu().to(torch.int64).contiguous().numpy()


def render_numba(scene: FastScene, origin_w: torch.Tensor, rot_wc: torch.Tensor, cam: CameraConfig,
                 layout: torch.Tensor | None = None) -> torch.Tensor:
    """Noise-free depth images, numba kernel.

    Args:
        scene: :meth:`FastScene.from_geometry` of the world.
        origin_w: ``(N, 3)`` camera centres, world frame, metres (CPU).
        rot_wc: ``(N, 3, 3)`` camera -> world rotations (CPU).
        cam: intrinsics and range.
        layout: ``(N,)`` each env's layout in a bank of layouts (None: the one layout).

    Returns:
        ``(N, H, W)`` float32 z-depth in ``[0, max_range]``.
    """
    a, b = (x.numpy() for x in cam.pixel_slopes(dtype=torch.float64))
    org = origin_w.detach().cpu().double().contiguous().numpy()
    rot = rot_wc.detach().cpu().double().contiguous().numpy()
    out = torch.empty((org.shape[0], cam.height, cam.width), dtype=torch.float32)
    follow_torch_threads()
    depth_kernel(org, rot, a, b, cam.focal, float(cam.max_range), cam.cull_radius(), scene.layouts(layout, len(org)),
                 scene.off, scene.kind, scene.frame, scene.shape, scene.sphere, scene.corners, out.numpy())
    return out


# ---------------------------------------------------------------------- exact ray tests
@nb.njit(cache=True, inline="always")
def _slab(o, d, lo, hi):
    """``(enter, exit)`` of ``lo <= o + t d <= hi``; empty as ``enter > exit``."""
    if abs(d) < 1e-12:
        if lo <= o <= hi:
            return -np.inf, np.inf
        return np.inf, -np.inf
    t1, t2 = (lo - o) / d, (hi - o) / d
    return min(t1, t2), max(t1, t2)


@nb.njit(cache=True, inline="always")
def _disc(ou, ov, du, dv, r):
    """``(enter, exit)`` of ``(ou + t du)^2 + (ov + t dv)^2 <= r^2``."""
    a = du * du + dv * dv
    c = ou * ou + ov * ov - r * r
    if a < 1e-12:
        if c <= 0.0:
            return -np.inf, np.inf
        return np.inf, -np.inf
    b = ou * du + ov * dv
    cross = ou * dv - ov * du
    disc = a * r * r - cross * cross  # = b^2 - a c, without the cancellation of far, thin cylinders
    if disc < 0.0:
        return np.inf, -np.inf
    sq = math.sqrt(disc)
    q = -(b + sq) if b >= 0.0 else -(b - sq)
    r1 = q / a
    r2 = c / q if q != 0.0 else r1
    return min(r1, r2), max(r1, r2)


@nb.njit(cache=True, inline="always")
def _ray_t(kind, lx, ly, lz, dx, dy, dz, p0, p1, p2):
    """First ``t >= 0`` inside the primitive (local frame), ``inf`` when none."""
    if kind == _BOX:
        e0, x0 = _slab(lx, dx, -p0, p0)
        e1, x1 = _slab(ly, dy, -p1, p1)
        e2, x2 = _slab(lz, dz, -p2, p2)
        enter, exit_ = max(e0, max(e1, e2)), min(x0, min(x1, x2))
        return max(enter, 0.0) if enter <= exit_ and exit_ >= 0.0 else np.inf
    if kind == _CYL:
        e0, x0 = _disc(lx, ly, dx, dy, p0)
        e1, x1 = _slab(lz, dz, p1, p2)
        enter, exit_ = max(e0, e1), min(x0, x1)
        return max(enter, 0.0) if enter <= exit_ and exit_ >= 0.0 else np.inf
    e0, x0 = _slab(lx, dx, -p2, p2)  # annulus: x along the normal, (y, z) its plane
    e1, x1 = _disc(ly, lz, dy, dz, p1)
    enter, exit_ = max(e0, e1), min(x0, x1)
    if enter > exit_ or exit_ < 0.0:
        return np.inf
    t = max(enter, 0.0)
    ei, xi = _disc(ly, lz, dy, dz, p0)
    if ei < t < xi:
        t = xi
    return t if t <= exit_ else np.inf


# ---------------------------------------------------------------------- culling
@nb.njit(cache=True, inline="always")
def _project(x, y, z, f, w, h, box):
    """Grow the screen box ``[umin, umax, vmin, vmax, zmin]`` by the camera-frame point ``(x, y, z)``."""
    u, v = 0.5 * w - f * y / x, 0.5 * h - f * z / x
    box[0], box[1] = min(box[0], u), max(box[1], u)
    box[2], box[3] = min(box[2], v), max(box[3], v)
    box[4] = min(box[4], x)


@nb.njit(cache=True)
def _screen_rect(corners, o, rot, f, w, h, far, cc, box):
    """Pixel rectangle ``(i0, i1, j0, j1)`` that can see the hull of ``corners`` between NEAR and far.

    ``cc`` ``(8, 3)`` and ``box`` ``(5,)`` are scratch; ``box[4]`` ends as the hull's nearest z-depth.
    """
    for k in range(8):
        vx, vy, vz = corners[k, 0] - o[0], corners[k, 1] - o[1], corners[k, 2] - o[2]
        for m in range(3):
            cc[k, m] = vx * rot[0, m] + vy * rot[1, m] + vz * rot[2, m]
    box[0], box[1], box[2], box[3], box[4] = np.inf, -np.inf, np.inf, -np.inf, np.inf
    for k in range(8):
        if NEAR <= cc[k, 0] <= far:
            _project(cc[k, 0], cc[k, 1], cc[k, 2], f, w, h, box)
        for bit in (1, 2, 4):  # the box edges from corner k, each visited once
            if k & bit:
                continue
            m = k | bit
            for plane in (NEAR, far):
                xa, xb = cc[k, 0], cc[m, 0]
                if (xa - plane) * (xb - plane) < 0.0:
                    s = (plane - xa) / (xb - xa)
                    _project(plane, cc[k, 1] + s * (cc[m, 1] - cc[k, 1]), cc[k, 2] + s * (cc[m, 2] - cc[k, 2]),
                             f, w, h, box)
    if box[4] == np.inf:
        return 0, -1, 0, -1
    j0 = int(math.ceil(max(box[0], -2.0) - 0.5 - 1e-9))
    j1 = int(math.floor(min(box[1], w + 2.0) - 0.5 + 1e-9))
    i0 = int(math.ceil(max(box[2], -2.0) - 0.5 - 1e-9))
    i1 = int(math.floor(min(box[3], h + 2.0) - 0.5 + 1e-9))
    return max(i0, 0), min(i1, int(h) - 1), max(j0, 0), min(j1, int(w) - 1)


# ---------------------------------------------------------------------- the kernel
@nb.njit(**_PAR)
def depth_kernel(org, rot, a, b, f, far, reach, lay, off, kind, frame, shape, sphere, corners, out):
    n_env, h, w = out.shape
    for n in nb.prange(n_env):
        img = out[n]
        img[:, :] = far
        o, r = org[n], rot[n]
        cc = np.empty((8, 3))
        box = np.empty(5)
        for k in range(off[lay[n]], off[lay[n] + 1]):
            sx, sy, sz = sphere[k, 0] - o[0], sphere[k, 1] - o[1], sphere[k, 2] - o[2]
            if math.sqrt(sx * sx + sy * sy + sz * sz) - sphere[k, 3] > reach:
                continue
            i0, i1, j0, j1 = _screen_rect(corners[k], o, r, f, w, h, far, cc, box)
            if i0 > i1 or j0 > j1:
                continue
            _raster(img, kind[k], frame[k], shape[k], o, r, a, b, box[4], i0, i1, j0, j1)


@nb.njit(cache=True)
def _raster(img, kind, fr, sh, o, r, a, b, zmin, i0, i1, j0, j1):
    """Cast the rays of pixels ``[i0, i1] x [j0, j1]`` at one primitive; keep the nearest returns."""
    cs, sn = fr[3], fr[4]
    vx, vy, vz = o[0] - fr[0], o[1] - fr[1], o[2] - fr[2]
    lx, ly, lz = cs * vx + sn * vy, -sn * vx + cs * vy, vz
    # camera axes (optical, left, up) in the primitive frame
    e0x, e0y, e0z = cs * r[0, 0] + sn * r[1, 0], -sn * r[0, 0] + cs * r[1, 0], r[2, 0]
    e1x, e1y, e1z = cs * r[0, 1] + sn * r[1, 1], -sn * r[0, 1] + cs * r[1, 1], r[2, 1]
    e2x, e2y, e2z = cs * r[0, 2] + sn * r[1, 2], -sn * r[0, 2] + cs * r[1, 2], r[2, 2]
    p0, p1, p2 = sh[0], sh[1], sh[2]
    for i in range(i0, i1 + 1):
        bi = b[i]
        rx, ry, rz = e0x + bi * e2x, e0y + bi * e2y, e0z + bi * e2z
        for j in range(j0, j1 + 1):
            if img[i, j] <= zmin:
                continue
            aj = a[j]
            t = _ray_t(kind, lx, ly, lz, rx + aj * e1x, ry + aj * e1y, rz + aj * e1z, p0, p1, p2)
            if t < img[i, j]:
                img[i, j] = t


# ---------------------------------------------------------------------- free rays (the teacher's range ring)
_AZ_BINS = 64  # world-azimuth bins of the range kernel's rays


@nb.njit(cache=True, inline="always")
def _az_bin(a):
    return int(math.floor((a + math.pi) / (2.0 * math.pi) * _AZ_BINS))


@nb.njit(cache=True, inline="always")
def _ray_test(o, dirs_n, k, kind, fr, sh, out_n):
    """The exact test of ray ``k`` at one primitive; keeps the nearer return."""
    cs, sn = fr[3], fr[4]
    vx, vy, vz = o[0] - fr[0], o[1] - fr[1], o[2] - fr[2]
    dx, dy, dz = dirs_n[k, 0], dirs_n[k, 1], dirs_n[k, 2]
    t = _ray_t(kind, cs * vx + sn * vy, -sn * vx + cs * vy, vz, cs * dx + sn * dy, -sn * dx + cs * dy, dz,
               sh[0], sh[1], sh[2])
    if t < out_n[k]:
        out_n[k] = t


@nb.njit(**_PAR)
def range_kernel(org, dirs, far, lay, off, kind, frame, shape, sphere, out):
    """Distance along each unit ray ``dirs[n, k]`` (world frame) from ``org[n]`` to the first surface of env
    ``n``'s layout, ``far`` where none is nearer (:func:`_ranges_one` per env)."""
    for n in nb.prange(out.shape[0]):
        _ranges_one(org[n], dirs[n], far, off[lay[n]], off[lay[n] + 1], kind, frame, shape, sphere, out[n])


@nb.njit(cache=True)
def _ranges_one(o, dn, far, p_lo, p_hi, kind, frame, shape, sphere, on):
    """One env's rays against primitives ``[p_lo, p_hi)``.

    Culling: a primitive whose bounding sphere lies beyond ``far`` is skipped. A vertical cylinder outside which
    the origin stands (in x-y) can only be hit by rays whose x-y direction lies within ``asin(r / d)`` of its
    bearing: the rays are binned by world azimuth, and only those bins are tested. Other primitives test every
    ray whose line meets their bounding sphere. (A serial function called by the parallel kernel: numba's
    parallel passes over the inlined ray tests cost most of the kernel's compile time.)"""
    n_ray = on.shape[0]
    start = np.zeros(_AZ_BINS + 1, dtype=np.int64)
    idx = np.empty(n_ray, dtype=np.int64)
    bins = np.empty(n_ray, dtype=np.int64)
    for k in range(n_ray):
        on[k] = far
        bins[k] = min(_az_bin(math.atan2(dn[k, 1], dn[k, 0])), _AZ_BINS - 1)
        start[bins[k] + 1] += 1
    for b in range(_AZ_BINS):
        start[b + 1] += start[b]
    fill = start[:-1].copy()
    for k in range(n_ray):
        idx[fill[bins[k]]] = k
        fill[bins[k]] += 1
    for p in range(p_lo, p_hi):
        sx, sy, sz = sphere[p, 0] - o[0], sphere[p, 1] - o[1], sphere[p, 2] - o[2]
        rad = sphere[p, 3]
        d2 = sx * sx + sy * sy + sz * sz
        if math.sqrt(d2) - rad > far:
            continue
        # a vertical cylinder the origin stands outside (in x-y): the rays of its azimuth bins; else every ray whose
        # line meets the bounding sphere. One call site of the ray test: each inlined copy costs seconds of compile.
        binned = False
        b0, n_seg = 0, 1
        if kind[p] == _CYL:
            dxy = math.sqrt(sx * sx + sy * sy)
            if dxy > shape[p, 0]:
                beta = math.atan2(sy, sx)
                w = math.asin(shape[p, 0] / dxy) + 1e-9
                binned = True
                b0 = _az_bin(beta - w)
                n_seg = _az_bin(beta + w) - b0 + 1
        for seg in range(n_seg):
            lo, hi = 0, n_ray
            if binned:
                bb = (b0 + seg) % _AZ_BINS
                lo, hi = start[bb], start[bb + 1]
            for j in range(lo, hi):
                k = j
                if binned:
                    k = idx[j]
                else:
                    along = sx * dn[k, 0] + sy * dn[k, 1] + sz * dn[k, 2]
                    if (d2 - along * along > rad * rad or along < -rad) and d2 > rad * rad:
                        continue  # the ray's line misses the sphere, or the sphere lies behind the origin
                _ray_test(o, dn, k, kind[p], frame[p], shape[p], on)
