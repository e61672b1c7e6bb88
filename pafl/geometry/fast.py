"""Numba CPU kernels for the two hot queries, ``sdf`` and ``segment_clear``.

Same mathematics as the torch kernels in :mod:`pafl.geometry.primitives` (which stay the
reference and serve every other device; ``tests/geometry`` holds the two together), but one pass
per query with early exits and a cheap bounding test per primitive, in parallel over queries.

Every kernel serves a bank of layouts (:meth:`pafl.geometry.Geometry.stack`): the primitives of all
layouts lie in one array per kind, layout ``l`` owning rows ``off[l]:off[l + 1]``, and each query
carries its layout index ``lay[i]``; a single world is a bank of one layout (every ``lay`` 0).

Threads: the kernels run on torch's intra-op thread count (:func:`follow_torch_threads`, called before each
kernel), so ``OMP_NUM_THREADS`` (or ``torch.set_num_threads``) sets both; ``PAFL_NUMBA_THREADS`` fixes numba's
instead. On a quiet 2-core machine two threads halve the range kernel of the drawn teachers (docs/speed.md); on a
machine shared with other busy processes run with ``OMP_NUM_THREADS=1``, as for torch: there 32 steps of 1024
envs took 4.4 s with 2 numba threads and 0.16 s with 1 (the parallel workers spin against each other's).
"""

from __future__ import annotations

import math
import os

import numba as nb
import numpy as np
import torch

# numba's OpenMP layer shares libgomp with torch: launching its pool (nb.set_num_threads, or the first
# parallel call) resets torch's intra-op thread count to every core (measured: OMP_NUM_THREADS=1 -> 2).
# Two trainings side by side then each ran a spinning second libgomp thread on this 2-core machine,
# 3-5x slower per PPO iteration. Torch's count is restored once the pool is up (end of this module).
_TORCH_THREADS = torch.get_num_threads()
_FIXED_THREADS = os.environ.get("PAFL_NUMBA_THREADS")


def numba_threads() -> int:
    """Numba's thread count for the next kernel: ``PAFL_NUMBA_THREADS`` where set, else torch's intra-op count
    (at most numba's pool, ``NUMBA_NUM_THREADS``)."""
    n = int(_FIXED_THREADS) if _FIXED_THREADS else torch.get_num_threads()
    return max(1, min(n, nb.config.NUMBA_NUM_THREADS))


def follow_torch_threads() -> None:
    """Give numba's parallel kernels :func:`numba_threads` (a thread-local setting; a no-op when unchanged). Every
    kernel returns the same numbers on any thread count: each query, ray or env is one iteration of its own."""
    n = numba_threads()
    if nb.get_num_threads() != n:
        nb.set_num_threads(n)


nb.set_num_threads(numba_threads())  # launches the pool (torch's count restored below)
_PAR = {"parallel": True, "cache": True, "fastmath": False, "nogil": True}


@nb.njit(cache=True, inline="always")
def _cyl_sdf(px, py, pz, c):
    dx, dy = px - c[0], py - c[1]
    dr = math.sqrt(dx * dx + dy * dy) - c[2]
    dz = abs(pz - 0.5 * (c[3] + c[4])) - 0.5 * (c[4] - c[3])
    o = math.sqrt(max(dr, 0.0) ** 2 + max(dz, 0.0) ** 2)
    return o + min(max(dr, dz), 0.0)


@nb.njit(cache=True, inline="always")
def _box_sdf(px, py, pz, cen, half, yaw):
    vx, vy, vz = px - cen[0], py - cen[1], pz - cen[2]
    cs, sn = math.cos(yaw), math.sin(yaw)
    lx, ly = cs * vx + sn * vy, -sn * vx + cs * vy
    qx, qy, qz = abs(lx) - half[0], abs(ly) - half[1], abs(vz) - half[2]
    o = math.sqrt(max(qx, 0.0) ** 2 + max(qy, 0.0) ** 2 + max(qz, 0.0) ** 2)
    return o + min(max(qx, max(qy, qz)), 0.0)


@nb.njit(cache=True, inline="always")
def _ann_sdf(px, py, pz, a):
    vx, vy, vz = px - a[0], py - a[1], pz - a[2]
    cs, sn = math.cos(a[3]), math.sin(a[3])
    u = cs * vx + sn * vy
    w = -sn * vx + cs * vy
    rho = math.sqrt(w * w + vz * vz)
    qx = abs(rho - 0.5 * (a[4] + a[5])) - 0.5 * (a[5] - a[4])
    qy = abs(u) - a[6]
    o = math.sqrt(max(qx, 0.0) ** 2 + max(qy, 0.0) ** 2)
    return o + min(max(qx, qy), 0.0)


@nb.njit(**_PAR)
def sdf_kernel(p, lay, cyl, box_c, box_h, box_yaw, ann, co, bo, ao, out):
    for i in nb.prange(p.shape[0]):
        px, py, pz = p[i, 0], p[i, 1], p[i, 2]
        m = lay[i]
        best = np.inf
        for j in range(bo[m], bo[m + 1]):  # boxes first: floors and walls bound the search early
            best = min(best, _box_sdf(px, py, pz, box_c[j], box_h[j], box_yaw[j]))
        for j in range(co[m], co[m + 1]):
            c = cyl[j]
            dx, dy = px - c[0], py - c[1]
            reach = best + c[2]  # the side wall is at least sqrt(d2) - r away
            if reach > 0.0 and dx * dx + dy * dy >= reach * reach:
                continue
            best = min(best, _cyl_sdf(px, py, pz, c))
        for j in range(ao[m], ao[m + 1]):
            best = min(best, _ann_sdf(px, py, pz, ann[j]))
        out[i] = best


@nb.njit(cache=True, inline="always")
def _seg_capsule_dist(ax, ay, az, bx, by, bz, c):
    """Ericson 5.1.9, the axis being (cx, cy, z_min) + t (0, 0, h)."""
    d1x, d1y, d1z = bx - ax, by - ay, bz - az
    h = c[4] - c[3]
    rx, ry, rz = ax - c[0], ay - c[1], az - c[3]
    aa = d1x * d1x + d1y * d1y + d1z * d1z
    ee = h * h
    f = h * rz
    cc = d1x * rx + d1y * ry + d1z * rz
    bb = h * d1z
    denom = aa * ee - bb * bb
    s = min(max((bb * f - cc * ee) / denom, 0.0), 1.0) if denom > 1e-12 else 0.0
    t = (bb * s + f) / max(ee, 1e-12)
    tc = min(max(t, 0.0), 1.0)
    if t != tc:
        s = min(max((bb * tc - cc) / max(aa, 1e-12), 0.0), 1.0)
    if aa <= 1e-12:
        s = 0.0
    ex = ax + s * d1x - c[0]
    ey = ay + s * d1y - c[1]
    ez = az + s * d1z - (c[3] + tc * h)
    return math.sqrt(ex * ex + ey * ey + ez * ez) - c[2]


@nb.njit(cache=True, inline="always")
def _slab(la, d, hh, t_enter, t_exit):
    if abs(d) < 1e-12:
        d = -1e-12 if d < 0 else 1e-12
    t1 = (-hh - la) / d
    t2 = (hh - la) / d
    return max(t_enter, min(t1, t2)), min(t_exit, max(t1, t2))


@nb.njit(cache=True, inline="always")
def _seg_hits_box(ax, ay, az, bx, by, bz, cen, half, yaw, clearance):
    cs, sn = math.cos(yaw), math.sin(yaw)
    vx, vy = ax - cen[0], ay - cen[1]
    lax, lay, laz = cs * vx + sn * vy, -sn * vx + cs * vy, az - cen[2]
    wx, wy = bx - cen[0], by - cen[1]
    dx, dy, dz = cs * wx + sn * wy - lax, -sn * wx + cs * wy - lay, bz - cen[2] - laz
    t_enter, t_exit = _slab(lax, dx, half[0] + clearance, -np.inf, np.inf)
    t_enter, t_exit = _slab(lay, dy, half[1] + clearance, t_enter, t_exit)
    t_enter, t_exit = _slab(laz, dz, half[2] + clearance, t_enter, t_exit)
    return t_enter <= t_exit and t_exit >= 0.0 and t_enter <= 1.0


@nb.njit(cache=True, inline="always")
def _first_at_least(xs, lo, hi, v, strict):
    """The first index in ``[lo, hi)`` of the ascending ``xs`` with ``xs[i] >= v`` (``> v`` if ``strict``), else
    ``hi``: numpy's ``searchsorted`` left (right) on ``xs[lo:hi]`` plus ``lo``, without its seconds of compile."""
    while lo < hi:
        mid = (lo + hi) // 2
        if xs[mid] < v or (strict and xs[mid] == v):
            lo = mid + 1
        else:
            hi = mid
    return lo


@nb.njit(**_PAR)
def segment_clear_kernel(a, b, lay, clearance, cyl, box_c, box_h, box_yaw, ann, co, bo, ao, step, out):
    r_reach = (cyl[:, 2].max() if cyl.shape[0] else 0.0) + clearance
    for i in nb.prange(a.shape[0]):
        ax, ay, az = a[i, 0], a[i, 1], a[i, 2]
        bx, by, bz = b[i, 0], b[i, 1], b[i, 2]
        lo_x, hi_x = min(ax, bx), max(ax, bx)
        lo_y, hi_y = min(ay, by), max(ay, by)
        lm = lay[i]
        c0, c1 = co[lm], co[lm + 1]
        ok = True
        # each layout's cylinders arrive sorted by cx: only those whose x-range can reach the segment's are tested
        j0 = _first_at_least(cyl[:, 0], c0, c1, lo_x - r_reach, False)
        j1 = _first_at_least(cyl[:, 0], c0, c1, hi_x + r_reach, True)
        for j in range(j0, j1):
            c = cyl[j]
            m = c[2] + clearance
            if c[0] + m < lo_x or c[0] - m > hi_x or c[1] + m < lo_y or c[1] - m > hi_y:
                continue
            if _seg_capsule_dist(ax, ay, az, bx, by, bz, c) < clearance:
                ok = False
                break
        if ok:
            for j in range(bo[lm], bo[lm + 1]):
                if _seg_hits_box(ax, ay, az, bx, by, bz, box_c[j], box_h[j], box_yaw[j], clearance):
                    ok = False
                    break
        if ok and ao[lm + 1] > ao[lm]:
            length = math.sqrt((bx - ax) ** 2 + (by - ay) ** 2 + (bz - az) ** 2)
            n = max(int(math.ceil(length / step)) + 1, 2)
            margin = 0.5 * length / (n - 1)
            for k in range(n):
                t = k / (n - 1)
                px, py, pz = ax + t * (bx - ax), ay + t * (by - ay), az + t * (bz - az)
                for j in range(ao[lm], ao[lm + 1]):
                    if _ann_sdf(px, py, pz, ann[j]) < clearance + margin:
                        ok = False
                        break
                if not ok:
                    break
        out[i] = ok


@nb.njit(cache=True, inline="always")
def _keep_nearest(best, pts, d, qx, qy, qz):
    """Insert a surface point at distance ``d`` into the sorted ``best`` (k,) / ``pts`` (k, 3) if it is nearer."""
    k = best.shape[0]
    if d >= best[k - 1]:
        return
    j = k - 1
    while j > 0 and best[j - 1] > d:
        best[j] = best[j - 1]
        pts[j, 0], pts[j, 1], pts[j, 2] = pts[j - 1, 0], pts[j - 1, 1], pts[j - 1, 2]
        j -= 1
    best[j] = d
    pts[j, 0], pts[j, 1], pts[j, 2] = qx, qy, qz


@nb.njit(**_PAR)
def nearest_kernel(p, lay, cyl, box_c, box_h, box_yaw, ann, co, bo, ao, far, out_pts, out_d):
    """Per query, the nearest surface point of each of its ``k`` nearest primitives (solid: a point inside one gets
    its own position at distance 0), nearest first; ``far`` and the query point itself where fewer lie within
    ``far``. Cylinders and boxes exactly (the clamped point); annuli by one projection along the SDF's gradient."""
    k = out_d.shape[1]
    h = 1e-4
    for i in nb.prange(p.shape[0]):
        px, py, pz = p[i, 0], p[i, 1], p[i, 2]
        lm = lay[i]
        best, pts = out_d[i], out_pts[i]
        for j in range(k):
            best[j] = far
            pts[j, 0], pts[j, 1], pts[j, 2] = px, py, pz
        for j in range(co[lm], co[lm + 1]):
            c = cyl[j]
            dx, dy = px - c[0], py - c[1]
            rho = math.sqrt(dx * dx + dy * dy)
            if rho - c[2] >= best[k - 1]:
                continue
            s = min(1.0, c[2] / rho) if rho > 0.0 else 0.0
            qx, qy, qz = c[0] + s * dx, c[1] + s * dy, min(max(pz, c[3]), c[4])
            _keep_nearest(best, pts, math.sqrt((qx - px) ** 2 + (qy - py) ** 2 + (qz - pz) ** 2), qx, qy, qz)
        for j in range(bo[lm], bo[lm + 1]):
            cen, half, yaw = box_c[j], box_h[j], box_yaw[j]
            cs, sn = math.cos(yaw), math.sin(yaw)
            vx, vy, vz = px - cen[0], py - cen[1], pz - cen[2]
            lx = min(max(cs * vx + sn * vy, -half[0]), half[0])
            ly = min(max(-sn * vx + cs * vy, -half[1]), half[1])
            lz = min(max(vz, -half[2]), half[2])
            qx, qy, qz = cen[0] + cs * lx - sn * ly, cen[1] + sn * lx + cs * ly, cen[2] + lz
            _keep_nearest(best, pts, math.sqrt((qx - px) ** 2 + (qy - py) ** 2 + (qz - pz) ** 2), qx, qy, qz)
        for j in range(ao[lm], ao[lm + 1]):
            a = ann[j]
            d = _ann_sdf(px, py, pz, a)
            if d >= best[k - 1]:
                continue
            gx = (_ann_sdf(px + h, py, pz, a) - _ann_sdf(px - h, py, pz, a)) / (2 * h)
            gy = (_ann_sdf(px, py + h, pz, a) - _ann_sdf(px, py - h, pz, a)) / (2 * h)
            gz = (_ann_sdf(px, py, pz + h, a) - _ann_sdf(px, py, pz - h, a)) / (2 * h)
            dd = max(d, 0.0)
            _keep_nearest(best, pts, dd, px - dd * gx, py - dd * gy, pz - dd * gz)


@nb.njit(**_PAR)
def _touch(x):
    for i in nb.prange(x.shape[0]):
        x[i] = 0.0


_touch(np.zeros(1))  # the pool is up now
torch.set_num_threads(_TORCH_THREADS)
