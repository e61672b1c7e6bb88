"""A seeded procedural world: a random forest of vertical columns between floor and roof."""

from __future__ import annotations

import math

import torch

from pafl.registry import WORLDS
from pafl.worlds.world import Case, World, geometry_from_lists


@WORLDS.register("forest")
def forest(seed: int = 0, num_columns: int = 60, half_size: float = 10.0, height: float = 2.8,
           radius: tuple[float, float] = (0.1, 0.25), keep_out: float = 0.8, device: str = "cpu") -> World:
    """A square forest of columns; the same ``seed`` gives the same world.

    Args:
        seed: generator seed.
        num_columns: how many columns.
        half_size: the forest spans ``[-half_size, half_size]`` in x and y (m).
        height: floor-to-roof height (m); floor and roof are 0.1 m boxes at its ends.
        radius: column radius range (m), drawn uniformly.
        keep_out: columns keep this far (m, surface) from the case starts and goals.
    """
    checks = [(isinstance(num_columns, int) and num_columns >= 0, "num_columns", num_columns, "an integer >= 0"),
              (half_size > 2.0, "half_size", half_size, "> 2 m (the cases lie 2 m inside it)"),
              (height > 0.1, "height", height, "> 0.1 m (the floor and roof plates)"),
              (len(radius) == 2 and 0.0 < radius[0] <= radius[1], "radius", list(radius),
               "[min, max] with 0 < min <= max"),
              (keep_out >= 0.0, "keep_out", keep_out, ">= 0 m")]
    for ok, key, value, want in checks:
        if not ok:
            raise ValueError(f"world.{key}={value!r}: must be {want}")
    g = torch.Generator().manual_seed(seed)
    z = 0.5 * height
    span = half_size - 2.0
    cases = [
        Case("case0", (0.0, -span, z), (0.0, span, z), start_yaw=math.pi / 2, source="forest"),
        Case("case1", (-span, 0.0, z), (span, 0.0, z), start_yaw=0.0, source="forest"),
        Case("case2", (-span, -span, z), (span, span, z), start_yaw=math.pi / 4, source="forest"),
        Case("case3", (span, -span, z), (-span, span, z), start_yaw=3 * math.pi / 4, source="forest"),
    ]
    ends = torch.tensor([c.start[:2] for c in cases] + [c.goal[:2] for c in cases])
    cyl: list[list[float]] = []
    for _ in range(1000 * max(1, num_columns)):
        if len(cyl) == num_columns:
            break
        xy = (torch.rand(2, generator=g) * 2 - 1) * (half_size - 0.5)
        r = radius[0] + (radius[1] - radius[0]) * torch.rand(1, generator=g).item()
        if ((ends - xy).norm(dim=-1) - r).min() < keep_out:
            continue
        cyl.append([xy[0].item(), xy[1].item(), r, 0.0, height])
    if len(cyl) < num_columns:
        raise ValueError(f"forest: could place only {len(cyl)} of {num_columns} columns with keep_out={keep_out}")
    s = half_size
    boxes = [[0.0, 0.0, 0.05, s, s, 0.05, 0.0], [0.0, 0.0, height - 0.05, s, s, 0.05, 0.0]]
    return World(name=f"forest-{seed}", geometry=geometry_from_lists(cyl, boxes, [], device),
                 bounds_min=(-s, -s, 0.0), bounds_max=(s, s, height), cases=cases,
                 waypoint_radius=0.3, episode_time_s=4.0,
                 description=f"procedural forest, seed {seed}, {num_columns} columns",
                 source_file=f"forest(seed={seed})")
