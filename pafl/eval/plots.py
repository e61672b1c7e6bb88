"""Trajectory plots of one case: a top view (x-y) and a side view (the case's main horizontal axis vs z).

The world is drawn from its :class:`~pafl.geometry.Geometry`: cylinders as circles (top) and
rectangles (side), yawed boxes as rotated rectangles (top) and their extent along the side axis
(side), circular gates (annuli, normal horizontal along their yaw) as the segment they project to
(top) and the ellipses of their inner and outer rim (side). Plates that span much of the map (floor,
roof, storey slabs) would hide everything from above: boxes whose footprint covers more than
``_SKIP_FOOTPRINT`` of the map are left out of the top view, and the tiles of thin plates are drawn
faintly there (so that holes in a storey slab show as white); the side view draws them all.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.patches import Circle, Ellipse, Polygon, Rectangle  # noqa: E402

from pafl.worlds.world import Case, World  # noqa: E402

_SKIP_FOOTPRINT = 0.5  # boxes covering more than this fraction of the map's x-y area: side view only
_PLATE_ASPECT = 0.25  # a box thinner than this times its smaller horizontal size is a plate (faint from above)
_OBSTACLE = dict(facecolor="0.55", edgecolor="0.35", linewidth=0.4)
_PLATE = dict(facecolor="0.85", edgecolor="0.6", linewidth=0.4, alpha=0.5)
_GATE = dict(color="tab:purple", linewidth=2.0)
_CMAP = "viridis"


def plot_trajectories(world: World, trajectories: Sequence[Any], path: Any = None, title: str = "",
                      out_png_prefix: str = "trajectories", case: Case | int | None = None,
                      dt: float | None = None) -> tuple[Path, Path]:
    """Write ``<prefix>_top.png`` and ``<prefix>_side.png``; returns their paths.

    Args:
        world: the world to draw.
        trajectories: each a ``(T, 3)`` array or tensor of positions, m, or a dict with ``pos``
            ``(T, 3)``, optional ``vel`` ``(T, 3)`` m/s and optional ``success`` (default True).
            Successful ones are coloured by speed (from ``vel``, else from ``dt``, else one colour);
            failed ones are red with an x where they ended.
        path: guiding-path vertices ``(K, 3)`` (drawn dashed), or None.
        case: the case (or its index) whose start, waypoints and goal are marked; by default the case
            whose start and goal lie nearest the path's ends (else the first trajectory's start).
        dt: sample period of position-only trajectories, s, for their speed.
    """
    trajs = [_as_traj(t, dt) for t in trajectories]
    guide = None if path is None else _np(path)
    case = _pick_case(world, case, guide, trajs)
    lo, hi = np.array(world.bounds_min), np.array(world.bounds_max)
    side_axis = _side_axis(case)
    vmax = max([float(t["speed"].max()) for t in trajs if t["speed"] is not None and len(t["speed"])] + [1e-6])
    norm = Normalize(0.0, vmax)
    prefix = Path(out_png_prefix)
    prefix.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for view, axes in (("top", (0, 1)), ("side", (side_axis, 2))):
        span = hi[list(axes)] - lo[list(axes)]
        w = 8.0 if view == "top" else 11.0
        h = w * span[1] / span[0] if view == "top" else min(max(w * span[1] / span[0] * 2.0, 3.0), 6.0)
        fig, ax = plt.subplots(figsize=(w + 1.5, h + 0.8))
        (_draw_top if view == "top" else _draw_side)(ax, world, side_axis)
        mappable = _draw_flights(ax, trajs, guide, case, axes, norm)
        ax.set_xlim(lo[axes[0]], hi[axes[0]])
        ax.set_ylim(lo[axes[1]], hi[axes[1]])
        if view == "top":
            ax.set_aspect("equal")
        ax.set_xlabel(f"{'xyz'[axes[0]]} [m]")
        ax.set_ylabel(f"{'xyz'[axes[1]]} [m]")
        what = "top view" if view == "top" else f"side view ({'xyz'[side_axis]}-z)"
        ax.set_title(f"{title or world.name} — {what}", fontsize=10)
        if mappable is not None:
            fig.colorbar(mappable, ax=ax, label="speed [m/s]", fraction=0.04, pad=0.02,
                         shrink=0.8 if view == "top" else 1.0)
        ax.legend(loc="upper right", fontsize=7, framealpha=0.8)
        fig.tight_layout()
        f = prefix.with_name(f"{prefix.name}_{view}.png")
        fig.savefig(f, dpi=110)
        plt.close(fig)
        out.append(f)
    return out[0], out[1]


# ---------------------------------------------------------------------- inputs
def _np(x: Any) -> np.ndarray:
    """A tensor or array-like -> float numpy array."""
    if hasattr(x, "detach"):
        x = x.detach().cpu().numpy()
    return np.asarray(x, dtype=float)


def _as_traj(t: Any, dt: float | None) -> dict[str, Any]:
    d = t if isinstance(t, dict) else {"pos": t}
    pos = _np(d["pos"]).reshape(-1, 3)
    if d.get("vel") is not None:
        speed = np.linalg.norm(_np(d["vel"]).reshape(-1, 3), axis=1)
    elif dt is not None and len(pos) > 1:
        speed = np.linalg.norm(np.gradient(pos, dt, axis=0), axis=1)
    else:
        speed = None
    return {"pos": pos, "speed": speed, "success": bool(d.get("success", True))}


def _pick_case(world: World, case: Case | int | None, guide: np.ndarray | None, trajs: list) -> Case:
    if isinstance(case, Case):
        return case
    if isinstance(case, int):
        return world.case(case)
    if guide is not None and len(guide):
        ends = guide[0], guide[-1]
    elif trajs and len(trajs[0]["pos"]):
        ends = trajs[0]["pos"][0], None
    else:
        return world.cases[0]
    dist = lambda c: (np.linalg.norm(np.subtract(c.start, ends[0]))  # noqa: E731
                      + (0.0 if ends[1] is None else np.linalg.norm(np.subtract(c.goal, ends[1]))))
    return min(world.cases, key=dist)


def _side_axis(case: Case) -> int:
    """0 (x) or 1 (y): the horizontal axis along which start -> goal spans most (the case's points when
    start and goal coincide)."""
    span = np.abs(np.subtract(case.goal, case.start))[:2]
    if span.max() < 1e-6:
        pts = np.array([case.start, *case.waypoints, case.goal])
        span = np.ptp(pts, axis=0)[:2]
    return int(np.argmax(span))


# ---------------------------------------------------------------------- world
def _draw_top(ax, world: World, side_axis: int) -> None:
    geo = world.geometry.to("cpu")
    lo, hi = np.array(world.bounds_min), np.array(world.bounds_max)
    area = float(np.prod(hi[:2] - lo[:2]))
    cyl = _np(geo.cylinders)
    ax.add_collection(PatchCollection([Circle((c[0], c[1]), c[2]) for c in cyl], zorder=1, **_OBSTACLE))
    solid, plates = [], []
    for c, h, yaw in zip(_np(geo.box_center), _np(geo.box_half), _np(geo.box_yaw), strict=True):
        footprint = 4.0 * h[0] * h[1] / area
        if footprint > _SKIP_FOOTPRINT:
            continue
        poly = Polygon(_box_corners(c, h, yaw), closed=True)
        (plates if h[2] < _PLATE_ASPECT * min(h[0], h[1]) else solid).append(poly)
    ax.add_collection(PatchCollection(plates, zorder=0, **_PLATE))
    ax.add_collection(PatchCollection(solid, zorder=1, **_OBSTACLE))
    for a in _np(geo.annuli):
        lat = np.array([-math.sin(a[3]), math.cos(a[3])])
        for s in (-1.0, 1.0):
            seg = a[None, :2] + s * np.outer((a[4], a[5]), lat)
            ax.plot(seg[:, 0], seg[:, 1], solid_capstyle="butt", zorder=2, **_GATE)
        across = a[None, :2] + np.outer((-a[4], a[4]), lat)
        ax.plot(across[:, 0], across[:, 1], color=_GATE["color"], linewidth=0.6, linestyle=":", zorder=2)


def _draw_side(ax, world: World, side_axis: int) -> None:
    geo = world.geometry.to("cpu")
    i = side_axis
    rects = [Rectangle((c[i] - c[2], c[3]), 2 * c[2], c[4] - c[3]) for c in _np(geo.cylinders)]
    ax.add_collection(PatchCollection(rects, zorder=0, facecolor="0.6", edgecolor="none", alpha=0.25))
    boxes = []
    for c, h, yaw in zip(_np(geo.box_center), _np(geo.box_half), _np(geo.box_yaw), strict=True):
        ext = _box_corners(c, h, yaw)[:, i]
        boxes.append(Rectangle((ext.min(), c[2] - h[2]), np.ptp(ext), 2 * h[2]))
    ax.add_collection(PatchCollection(boxes, zorder=1, **_OBSTACLE))
    for a in _np(geo.annuli):
        lat_i = (-math.sin(a[3]), math.cos(a[3]))[i]  # the rim's in-plane horizontal direction, on axis i
        for r in (a[4], a[5]):
            w = max(2 * r * abs(lat_i), 2 * a[6])
            ax.add_patch(Ellipse((a[i], a[2]), w, 2 * r, fill=False, zorder=2, edgecolor=_GATE["color"],
                                 linewidth=1.5))


def _box_corners(c: np.ndarray, h: np.ndarray, yaw: float) -> np.ndarray:
    """``(4, 2)`` x-y corners of a box yawed about z (its local x axis along ``yaw``)."""
    ca, sa = math.cos(yaw), math.sin(yaw)
    local = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)]) * h[:2]
    return c[:2] + local @ np.array([[ca, sa], [-sa, ca]])


# ---------------------------------------------------------------------- flights
def _draw_flights(ax, trajs: list, guide: np.ndarray | None, case: Case, axes: tuple[int, int], norm: Normalize):
    """Guide, start/goal/waypoints and trajectories projected on ``axes``; returns the speed mappable."""
    i, j = axes
    if guide is not None:
        ax.plot(guide[:, i], guide[:, j], "--", color="k", linewidth=1.0, zorder=3, label="guiding path")
    mappable, failed_label = None, "failed"
    for t in trajs:
        p = t["pos"]
        if len(p) < 2:
            continue
        if not t["success"]:
            ax.plot(p[:, i], p[:, j], color="tab:red", linewidth=1.0, alpha=0.8, zorder=4, label=failed_label)
            failed_label = None
            ax.plot(p[-1, i], p[-1, j], "x", color="tab:red", markersize=8, mew=2, zorder=6)
        elif t["speed"] is not None:
            seg = np.stack((p[:-1][:, [i, j]], p[1:][:, [i, j]]), axis=1)
            lc = LineCollection(seg, cmap=_CMAP, norm=norm, linewidth=1.6, zorder=4)
            lc.set_array(0.5 * (t["speed"][:-1] + t["speed"][1:]))
            mappable = ax.add_collection(lc)
        else:
            ax.plot(p[:, i], p[:, j], color="tab:blue", linewidth=1.4, zorder=4)
    wps = np.array(case.waypoints).reshape(-1, 3)
    ax.plot(*np.array(case.start)[[i, j]], "o", color="tab:green", markersize=9, mec="k", zorder=7, label="start")
    ax.plot(*np.array(case.goal)[[i, j]], "*", color="gold", markersize=15, mec="k", zorder=7, label="goal")
    if len(wps):
        ax.plot(wps[:, i], wps[:, j], "D", color="tab:orange", markersize=7, mec="k", zorder=7, label="waypoints")
        for k, w in enumerate(wps, 1):
            ax.annotate(str(k), (w[i], w[j]), textcoords="offset points", xytext=(6, 6), fontsize=8, zorder=8)
    return mappable
