"""Procedural layout families: each draws one layout (a :class:`World`, its cases included) from a numpy generator.

A family is a registered callable ``fn(rng, **params) -> World`` (registry kind ``world generator``,
:data:`pafl.registry.GENERATORS`); :mod:`pafl.worlds.bank` calls it once per layout seed to fill a bank. A family
checks its parameters first (:class:`GeneratorError` naming ``world.family.<key>``) and raises
:class:`NoRoom` when one draw leaves no room for a case, which the bank counts and draws again.

Two ship (``docs/worlds.md``, "Drawn worlds"):

* ``columns_forest``: the Columns map's kind of world (vertical columns between a floor and a roof plate over
  20 m x 20 m) with the column count, radius and positions drawn per layout; cases are straight-line start/goal
  pairs of 12-18 m in any direction, drawn with clearance from the columns.
* ``office_rooms``: a row of rooms joined by one doorway in each wall (door width and place drawn), furniture
  drawn in every room (desks, cabinets, pillars) away from the doors; cases run from the first room to the last
  and back, through every door (the map names its rooms and doorways, which the guiding path passes).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import torch

from pafl.registry import GENERATORS
from pafl.worlds.world import Case, Doorway, Room, World, geometry_from_lists

WAYPOINT_RADIUS = 0.3  # m, as the shipped maps
PLATE = 0.1  # m, floor and roof plate thickness (the Columns map's)


class GeneratorError(ValueError):
    """A family parameter out of range; the message names the key (``world.family.<key>``)."""


class NoRoom(RuntimeError):
    """One draw of a layout left no room for a case (the bank draws that layout again)."""


def _check(ok: bool, key: str, value, why: str) -> None:
    if not ok:
        raise GeneratorError(f"world.family.{key}={value!r}: {why}")


def _range(value: Sequence[float], key: str, lo: float = 0.0, strict: bool = True) -> tuple[float, float]:
    """A ``[min, max]`` pair, checked: two numbers, min <= max, both above ``lo`` (or at it, not ``strict``)."""
    _check(isinstance(value, Sequence) and not isinstance(value, str) and len(value) == 2, key, value,
           "give [min, max]")
    a, b = float(value[0]), float(value[1])
    _check(a <= b, key, value, "min must not exceed max")
    _check(a > lo if strict else a >= lo, key, value, f"values must be {'>' if strict else '>='} {lo}")
    return a, b


def _clearance(xy: np.ndarray, cyl: np.ndarray) -> np.ndarray:
    """``(n, 2)`` points -> ``(n,)`` horizontal distance to the nearest column surface (inf without columns)."""
    if not len(cyl):
        return np.full(len(xy), np.inf)
    return (np.linalg.norm(xy[:, None, :] - cyl[None, :, :2], axis=-1) - cyl[None, :, 2]).min(-1)


@GENERATORS.register("columns_forest")
def columns_forest(rng: np.random.Generator, half_size: float = 10.0, height: float = 2.8,
                   density: Sequence[float] = (0.2, 0.3), radius: Sequence[float] = (0.08, 0.14),
                   cases: int = 2, case_length: Sequence[float] = (12.0, 18.0), case_z: Sequence[float] = (1.1, 1.5),
                   keep_out: float = 0.8, episode_time_s: float = 4.0) -> World:
    """A forest of vertical columns between a floor and a roof plate, like the Columns map, drawn anew.

    Args:
        rng: the layout's generator.
        half_size: the flight volume spans ``[-half_size, half_size]`` in x and y (m; Columns: 10).
        height: floor to roof (m; Columns: 2.8).
        density: columns per m² of floor, drawn uniformly per layout (Columns: 101 / 400 = 0.25).
        radius: column radius range (m; Columns: 0.10), drawn per column.
        cases: start/goal pairs per layout.
        case_length: straight-line start-goal distance range (m; Columns' cases: 13.5 and 20).
        case_z: start and goal height range (m; Columns: 1.3).
        keep_out: starts and goals keep this far (m) from every column surface.
        episode_time_s: time limit of an episode.
    """
    _check(half_size > 2.0, "half_size", half_size, "must exceed 2 m")
    _check(PLATE < height <= 20.0, "height", height, f"must lie in ({PLATE}, 20] m")
    d_lo, d_hi = _range(density, "density", strict=False)
    _check(d_hi <= 2.0, "density", density, "more than 2 columns per m² leaves no flight volume")
    r_lo, r_hi = _range(radius, "radius")
    _check(isinstance(cases, int) and cases >= 1, "cases", cases, "must be an integer >= 1")
    l_lo, l_hi = _range(case_length, "case_length")
    z_lo, z_hi = _range(case_z, "case_z")
    _check(PLATE < z_lo and z_hi < height - PLATE, "case_z", case_z,
           f"must lie between the plates (0.1, {height - PLATE})")
    _check(keep_out >= 0.0, "keep_out", keep_out, "must be >= 0 m")
    _check(episode_time_s > 0.0, "episode_time_s", episode_time_s, "must be positive (s)")
    area = (2 * half_size) ** 2
    n = int(round(rng.uniform(d_lo, d_hi) * area))
    xy = rng.uniform(-half_size + 0.3, half_size - 0.3, size=(n, 2))
    r = rng.uniform(r_lo, r_hi, size=n)
    cyl = np.c_[xy, r, np.zeros(n), np.full(n, height)]
    span = half_size - 1.0
    drawn = []
    for k in range(cases):
        for _ in range(200):
            start = rng.uniform(-span, span, size=2)
            phi, length = rng.uniform(-math.pi, math.pi), rng.uniform(l_lo, l_hi)
            goal = start + length * np.array([math.cos(phi), math.sin(phi)])
            if np.abs(goal).max() > span or _clearance(np.stack((start, goal)), cyl).min() < keep_out:
                continue
            zs, zg = rng.uniform(z_lo, z_hi, size=2)
            drawn.append(Case(f"case{k}", (float(start[0]), float(start[1]), float(zs)),
                              (float(goal[0]), float(goal[1]), float(zg)), start_yaw=phi, source="columns_forest"))
            break
        else:
            raise NoRoom(f"columns_forest: no start/goal pair {l_lo}-{l_hi} m long keeps {keep_out} m from "
                         f"the {n} columns")
    s = half_size
    boxes = [[0.0, 0.0, 0.5 * PLATE, s, s, 0.5 * PLATE, 0.0], [0.0, 0.0, height - 0.5 * PLATE, s, s, 0.5 * PLATE, 0.0]]
    return World(name="columns_forest", geometry=geometry_from_lists(cyl.tolist(), boxes, []),
                 bounds_min=(-s, -s, 0.0), bounds_max=(s, s, height), cases=drawn, waypoint_radius=WAYPOINT_RADIUS,
                 episode_time_s=episode_time_s, description=f"columns_forest: {n} columns",
                 structure=geometry_from_lists([], boxes, []))  # floor and roof: a path planned around them is straight


@GENERATORS.register("office_rooms")
def office_rooms(rng: np.random.Generator, length: float = 14.0, width: float = 8.0, height: float = 3.0,
                 rooms: int = 3, door_width: Sequence[float] = (1.1, 1.6), door_height: float = 2.1,
                 wall_thickness: float = 0.2, furniture: Sequence[int] = (2, 4), keep_out: float = 0.8,
                 episode_time_s: float = 5.0) -> World:
    """A row of rooms along x, one doorway in each wall between them, furniture drawn in every room.

    Args:
        rng: the layout's generator.
        length, width, height: the flight volume ``[0, length] x [-width/2, width/2] x [0, height]`` (m).
        rooms: rooms in the row (walls between them: ``rooms - 1``, each about ``length / rooms`` apart, ±0.5 m).
        door_width: doorway width range (m), drawn per wall; doorways rise from the floor to ``door_height``.
        wall_thickness: m.
        furniture: pieces per room, drawn in ``[min, max]``: desks (1.6 x 0.8 x 0.75 m), cabinets (0.5 x 1.0 x
            1.8 m), pillars (radius 0.15-0.25 m, floor to roof), kept 1.3 m from every doorway's centre.
        keep_out: starts and goals keep this far (m) from every obstacle.
        episode_time_s: time limit of an episode.

    Cases: 0 from the first room to the last, 1 from the last to the first (start facing its first door).
    """
    _check(length > 4.0, "length", length, "must exceed 4 m")
    _check(width > 3.0, "width", width, "must exceed 3 m")
    _check(2.0 < height <= 10.0, "height", height, "must lie in (2, 10] m")
    _check(isinstance(rooms, int) and 2 <= rooms <= int(length // 3.0), "rooms", rooms,
           f"must be an integer in [2, {int(length // 3.0)}] (rooms at least 3 m long)")
    w_lo, w_hi = _range(door_width, "door_width")
    _check(w_hi <= width - 1.0, "door_width", door_width, f"must leave 0.5 m of wall each side (width {width} m)")
    _check(1.2 < door_height < height - PLATE, "door_height", door_height, f"must lie in (1.2, {height - PLATE}) m")
    _check(0.0 < wall_thickness <= 0.5, "wall_thickness", wall_thickness, "must lie in (0, 0.5] m")
    f_lo, f_hi = _range(furniture, "furniture", strict=False)
    _check(float(f_lo).is_integer() and float(f_hi).is_integer(), "furniture", furniture, "give whole counts")
    _check(keep_out >= 0.0, "keep_out", keep_out, "must be >= 0 m")
    _check(episode_time_s > 0.0, "episode_time_s", episode_time_s, "must be positive (s)")
    hw, t2 = 0.5 * width, 0.5 * wall_thickness
    boxes = [[0.5 * length, 0.0, 0.5 * PLATE, 0.5 * length, hw, 0.5 * PLATE, 0.0],
             [0.5 * length, 0.0, height - 0.5 * PLATE, 0.5 * length, hw, 0.5 * PLATE, 0.0],
             [0.5 * length, -hw + 0.5 * PLATE, 0.5 * height, 0.5 * length, 0.5 * PLATE, 0.5 * height, 0.0],
             [0.5 * length, hw - 0.5 * PLATE, 0.5 * height, 0.5 * length, 0.5 * PLATE, 0.5 * height, 0.0],
             [0.5 * PLATE, 0.0, 0.5 * height, 0.5 * PLATE, hw, 0.5 * height, 0.0],
             [length - 0.5 * PLATE, 0.0, 0.5 * height, 0.5 * PLATE, hw, 0.5 * height, 0.0]]
    walls = [k * length / rooms + rng.uniform(-0.5, 0.5) for k in range(1, rooms)]
    doors = []  # (x, y centre, width)
    for x in walls:
        dw = rng.uniform(w_lo, w_hi)
        yc = rng.uniform(-hw + 0.5 * dw + 0.4, hw - 0.5 * dw - 0.4)
        doors.append((x, yc, dw))
        y0, y1 = yc - 0.5 * dw, yc + 0.5 * dw
        boxes.append([x, 0.5 * (-hw + y0), 0.5 * height, t2, 0.5 * (y0 + hw), 0.5 * height, 0.0])
        boxes.append([x, 0.5 * (y1 + hw), 0.5 * height, t2, 0.5 * (hw - y1), 0.5 * height, 0.0])
        boxes.append([x, yc, 0.5 * (door_height + height), t2, 0.5 * dw, 0.5 * (height - door_height), 0.0])
    structure = geometry_from_lists([], [list(b) for b in boxes], [])  # plates and walls: no furniture yet
    edges = [PLATE, *walls, length - PLATE]
    cyl = []
    for k in range(rooms):
        x0, x1 = edges[k] + t2 + 0.3, edges[k + 1] - t2 - 0.3
        placed: list[np.ndarray] = []
        for _ in range(int(rng.integers(int(f_lo), int(f_hi) + 1))):
            for _ in range(50):
                c = np.array([rng.uniform(x0 + 0.4, x1 - 0.4), rng.uniform(-hw + 0.7, hw - 0.7)])
                if any(np.hypot(c[0] - dx, c[1] - dy) < 1.3 + 0.8 for dx, dy, _ in doors) or any(
                        np.linalg.norm(c - q) < 1.6 for q in placed):
                    continue
                placed.append(c)
                kind = rng.integers(3)
                if kind == 0:  # desk
                    boxes.append([c[0], c[1], PLATE + 0.375, 0.8, 0.4, 0.375, rng.uniform(0, math.pi)])
                elif kind == 1:  # cabinet
                    boxes.append([c[0], c[1], PLATE + 0.9, 0.25, 0.5, 0.9, rng.uniform(0, math.pi)])
                else:
                    cyl.append([c[0], c[1], rng.uniform(0.15, 0.25), 0.0, height])
                break
    geometry = geometry_from_lists(cyl, boxes, [])
    room_list = tuple(Room(f"room{k}", (edges[k] + (t2 if k else 0.0), -hw, 0.0),
                           (edges[k + 1] - (t2 if k < rooms - 1 else 0.0), hw, height)) for k in range(rooms))
    door_list = tuple(Doorway(f"D{k + 1}", (f"room{k}", f"room{k + 1}"), (x - t2, yc - 0.5 * dw, PLATE),
                              (x + t2, yc + 0.5 * dw, door_height)) for k, (x, yc, dw) in enumerate(doors))
    cases = [_room_case(rng, geometry, room_list[0], room_list[-1], doors[0], keep_out, "case0"),
             _room_case(rng, geometry, room_list[-1], room_list[0], doors[-1], keep_out, "case1")]
    return World(name="office_rooms", geometry=geometry, bounds_min=(0.0, -hw, 0.0), bounds_max=(length, hw, height),
                 cases=cases, waypoint_radius=WAYPOINT_RADIUS, episode_time_s=episode_time_s, rooms=room_list,
                 doorways=door_list, structure=structure,
                 description=f"office_rooms: {rooms} rooms, {len(boxes) - 6} wall and furniture boxes, {len(cyl)} "
                 f"pillars")


def _room_case(rng: np.random.Generator, geometry, a: Room, b: Room, door: tuple[float, float, float],
               keep_out: float, name: str) -> Case:
    """A start in room ``a`` and a goal in room ``b``, each ``keep_out`` from every obstacle, facing the first door."""
    def point(room: Room) -> np.ndarray:
        for _ in range(100):
            p = np.array([rng.uniform(room.lo[0] + 0.6, room.hi[0] - 0.6),
                          rng.uniform(room.lo[1] + 0.6, room.hi[1] - 0.6), rng.uniform(1.0, 1.5)])
            if float(geometry.sdf(torch.tensor(p[None], dtype=torch.float32))[0]) >= keep_out:
                return p
        raise NoRoom(f"office_rooms: no point of {room.name} keeps {keep_out} m from the obstacles")

    s, g = point(a), point(b)
    yaw = math.atan2(door[1] - s[1], door[0] - s[0])
    return Case(name, tuple(float(v) for v in s), tuple(float(v) for v in g), start_yaw=yaw, source="office_rooms")
