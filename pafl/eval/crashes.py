"""What a policy crashes into on drawn layouts, and whether its camera had the surface in view before.

For every flight that ended in an obstacle (outcome ``crash``): the obstacle surface point nearest to where it
ended (the surface it came within ``env.clearance`` of), the primitive that surface belongs to, named by its shape,
and, for each lag of ``lags`` control steps, whether that point lay inside the camera's image (and within its range)
at the pose the vehicle had that many steps before the end. A crash whose surface was in view 0.3 s before is one
the student could have seen coming; one outside the view is one a wider camera or a memory would have to catch.

Shape names are family-agnostic: ``cylinder r 0.2 m`` (radius to 0.1 m); ``wall`` (a box as tall as the layout's
flight volume and at most 0.3 m thick); ``floor or roof`` (a slab at most 0.15 m thick, both horizontal sides over
2 m); otherwise ``box A x B x H m`` (horizontal sides to 0.1 m, the longer first, and the height to 0.01 m). The
rooms family's desks are ``box 1.6 x 0.8 x 0.75 m``, its cabinets ``box 1.0 x 0.5 x 1.80 m``, its pillars
cylinders (:mod:`pafl.worlds.families`).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import torch

from pafl.eval.flights import Flight
from pafl.sensors.camera import CameraConfig
from pafl.sensors.depth import camera_pose
from pafl.worlds.bank import LayoutBank
from pafl.worlds.world import World

LAGS = (5, 15, 25)  # control steps before the end (50 Hz: 0.1, 0.3, 0.5 s)


@dataclass(frozen=True)
class Crash:
    """One crashed flight: its index among the flights, its bank case, what it hit, and per lag whether it saw it."""

    flight: int
    case: int
    surface: str
    seen: dict[int, bool]


def shape_name(world: World, kind: str, row: int) -> str:
    """The name of primitive ``row`` of ``kind`` in ``world`` (see the module docstring)."""
    g = world.geometry
    if kind == "cylinder":
        return f"cylinder r {float(g.cylinders[row, 2]):.1f} m"
    if kind == "annulus":
        return "annulus"
    a, b, h = (2.0 * float(v) for v in g.box_half[row])
    a, b = max(a, b), min(a, b)
    span = world.bounds_max[2] - world.bounds_min[2]
    if h >= 0.95 * span and b <= 0.3:
        return "wall"
    if h <= 0.15 and b > 2.0:
        return "floor or roof"
    return f"box {a:.1f} x {b:.1f} x {h:.2f} m"


def in_view(cam: CameraConfig, pos: torch.Tensor, quat: torch.Tensor, point: torch.Tensor) -> bool:
    """Whether the world ``point`` lies inside the image of ``cam`` mounted on a vehicle at ``pos``, ``quat``."""
    origin, rot_wc = camera_pose(cam, pos.reshape(1, 3).float(), quat.reshape(1, 4).float())
    p_c = (point.reshape(1, 3).float() - origin) @ rot_wc[0]  # world -> camera frame (rows times R_wc)
    return bool(cam.sees(p_c)[0])


def find_crashes(flights: Sequence[Flight], cases: torch.Tensor, bank: LayoutBank, cam: CameraConfig,
                 lags: Sequence[int] = LAGS) -> list[Crash]:
    """Every crashed flight of ``flights`` (flown on ``bank``, ``cases[i]`` the bank case of flight ``i``)."""
    out = []
    for i, f in enumerate(flights):
        if f.outcome != "crash":
            continue
        if f.quat is None:
            raise ValueError("find_crashes: the flights carry no attitude (Flight.quat)")
        c = int(cases[i])
        layout = bank.layouts[bank.case_layout[c]]
        end = f.pos[-1].float()
        kind, row, _ = layout.geometry.nearest_primitive(end)
        point = layout.geometry.nearest(end.reshape(1, 3), 1, 10.0)[0][0, 0]
        seen = {}
        for k in lags:
            j = max(0, f.pos.shape[0] - 1 - int(k))
            seen[int(k)] = in_view(cam, f.pos[j], f.quat[j], point)
        out.append(Crash(i, c, shape_name(layout, kind, row), seen))
    return out


def summary(crashes: Sequence[Crash], flights: int, dt: float, lags: Sequence[int] = LAGS) -> dict:
    """Counts per surface (most first) and, per lag, the share of crashes whose surface was in view then."""
    n = len(crashes)
    return {"flights": flights, "crashes": n,
            "surfaces": dict(Counter(c.surface for c in crashes).most_common()),
            "in_view_before": [{"steps": int(k), "s": round(k * dt, 3),
                                "share": (sum(c.seen[int(k)] for c in crashes) / n) if n else None}
                               for k in lags]}


def markdown(s: dict, title: str) -> str:
    """Two small tables: what was hit, and how often it was in view before."""
    lines = [f"## {title}: {s['crashes']} crashes in {s['flights']} flights", "",
             "| surface hit | crashes |", "|---|---|"]
    lines += [f"| {name} | {count} |" for name, count in s["surfaces"].items()]
    lines += ["", "| in the camera's view before the crash | share of crashes |", "|---|---|"]
    lines += [f"| {r['s']:.1f} s ({r['steps']} steps) | "
              + ("–" if r["share"] is None else f"{100 * r['share']:.0f} %") + " |" for r in s["in_view_before"]]
    return "\n".join(lines) + "\n"
