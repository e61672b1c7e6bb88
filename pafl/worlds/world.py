"""Map files -> :class:`World` (bounds, cases, and a :class:`~pafl.geometry.Geometry`).

A map file is YAML (``pafl/worlds/maps/*.yaml`` ship with the package; ``docs/worlds.md`` gives the
format). Slabs with holes and rectangular gates are decomposed into boxes here, so that the
geometry module deals only with cylinders, yawed boxes and annuli. Every malformed entry fails with
a :class:`WorldError` that names the file and the key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch
import yaml

from pafl.geometry import Geometry
from pafl.registry import WORLDS, check_keys
from pafl.worlds.gates import GateOpening

MAPS_DIR = Path(__file__).parent / "maps"
_TOP_KEYS = {"name", "description", "bounds", "waypoint_radius", "episode_time_s", "obstacles", "cases", "rooms",
             "doorways"}
_GROUPS = ("cylinders", "boxes", "slabs", "rect_gates", "circle_gates")


class WorldError(ValueError):
    """A map file that cannot be read as a world; the message names the file and key."""


@dataclass(frozen=True)
class Case:
    """One start/goal task: the vehicle must pass every waypoint in order, then reach the goal."""

    name: str
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    waypoints: tuple[tuple[float, float, float], ...] = ()
    start_yaw: float = 0.0  # rad
    source: str = ""
    gates: tuple[GateOpening | None, ...] = ()  # per waypoint: the gate it stands in (empty: none)

    @property
    def target_gates(self) -> list[GateOpening | None]:
        """Per target (waypoints then the goal): its gate, None where it is a point (sphere) target."""
        return [*(self.gates or (None,) * len(self.waypoints)), None]

    @property
    def targets(self) -> list[tuple[float, float, float]]:
        """Waypoints then the goal: what the vehicle must reach, in order."""
        return [*self.waypoints, self.goal]


@dataclass(frozen=True)
class Room:
    """An axis-aligned box of the flight volume that free space leaves only through :class:`Doorway` s."""

    name: str
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def contains(self, p: Any) -> bool:
        return all(a <= float(v) <= b for a, v, b in zip(self.lo, p, self.hi))


@dataclass(frozen=True)
class Doorway:
    """The free opening (an axis-aligned box through a wall) by which free space passes between two rooms."""

    name: str
    rooms: tuple[str, str]
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def region(self, margin: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The box shrunk by ``margin`` on every axis (to its mid-plane on an axis thinner than ``2 margin``):
        where the vehicle's centre can cross it while keeping ``margin`` from its jambs, sill and lintel."""
        mid = [(a + b) / 2 for a, b in zip(self.lo, self.hi)]
        return (tuple(min(a + margin, m) for a, m in zip(self.lo, mid)),
                tuple(max(b - margin, m) for b, m in zip(self.hi, mid)))


@dataclass
class World:
    """A world: obstacles, flight volume and its cases.

    Attributes:
        bounds_min, bounds_max: corners of the flight volume, metres; leaving it ends an episode.
        waypoint_radius: metres within which a waypoint or the goal counts as reached.
        episode_time_s: time limit of an episode, seconds.
        structure: optional, the layout's walls, floor and roof without its furniture (a drawn family's): what a
            guiding path is planned around with ``world.route_around: structure``. None: not told apart.
        rooms, doorways: optional, for walled worlds (Office): the map's claim that free space passes between
            its rooms only through these doorways; the point-mass bound through doorways
            (:func:`pafl.eval.pmm.pmm_bound_through_doorways`) rests on it.
    """

    name: str
    geometry: Geometry
    bounds_min: tuple[float, float, float]
    bounds_max: tuple[float, float, float]
    cases: list[Case]
    waypoint_radius: float = 0.3
    episode_time_s: float = 4.0
    description: str = ""
    source_file: str = ""
    spec: dict[str, Any] = field(default_factory=dict, repr=False)
    rooms: tuple[Room, ...] = ()
    doorways: tuple[Doorway, ...] = ()
    structure: Geometry | None = field(default=None, repr=False, compare=False)
    _bounds_cache: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def case(self, index: int) -> Case:
        if not 0 <= index < len(self.cases):
            raise WorldError(f"{self.source_file or self.name}: case {index} does not exist "
                             f"(the world has {len(self.cases)}: 0..{len(self.cases) - 1})")
        return self.cases[index]

    def room_of(self, p: Any) -> Room | None:
        """The first room containing point ``p`` (None: none, or the world has no rooms)."""
        return next((r for r in self.rooms if r.contains(p)), None)

    def routes(self, a: str, b: str) -> list[tuple[Doorway, ...]]:
        """Every simple route (no room twice) from room ``a`` to room ``b``, as its doorways in order; ``[()]``
        when ``a == b``. Any free path between the rooms crosses the doorways of one of these routes in order
        (erasing its loops leaves a simple route), which is what makes a bound over them a bound."""
        out: list[tuple[Doorway, ...]] = []

        def walk(room: str, seen: tuple[str, ...], doors: tuple[Doorway, ...]) -> None:
            if room == b:
                out.append(doors)
                return
            for d in self.doorways:
                if room in d.rooms:
                    nxt = d.rooms[1] if d.rooms[0] == room else d.rooms[0]
                    if nxt not in seen:
                        walk(nxt, (*seen, nxt), (*doors, d))

        walk(a, (a,), ())
        return out

    def inside_bounds(self, p: torch.Tensor) -> torch.Tensor:
        """``(..., 3)`` -> ``(...)`` bool, True inside the flight volume."""
        key = (p.device, p.dtype)
        if self._bounds_cache.get("key") != key:  # built once per device, not every control step
            self._bounds_cache = {"key": key, "lo": torch.tensor(self.bounds_min, device=p.device, dtype=p.dtype),
                                  "hi": torch.tensor(self.bounds_max, device=p.device, dtype=p.dtype)}
        return ((p >= self._bounds_cache["lo"]) & (p <= self._bounds_cache["hi"])).all(-1)


def map_path(name_or_path: str) -> Path:
    """A shipped map name (``columns``) or a path to a YAML file -> the file's path."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        if not p.is_file():
            raise WorldError(f"map file {p} does not exist")
        return p
    shipped = MAPS_DIR / f"{name_or_path}.yaml"
    if not shipped.is_file():
        names = sorted(f.stem for f in MAPS_DIR.glob("*.yaml"))
        raise WorldError(f"no shipped map '{name_or_path}'; shipped: {', '.join(names)} (or give a .yaml path)")
    return shipped


@WORLDS.register("map")
def load_world(file: str, device: str = "cpu") -> World:
    """Read a map file (shipped name or path) into a :class:`World`."""
    path = map_path(file)
    try:
        spec = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise WorldError(f"{path}: not valid YAML: {e}") from None
    return world_from_spec(spec, str(path), device)


def world_from_spec(spec: Any, where: str, device: str = "cpu") -> World:
    """Validate a parsed map (dict) and build the world; ``where`` names it in errors."""
    if not isinstance(spec, dict):
        raise WorldError(f"{where}: a map file must be a mapping with keys {sorted(_TOP_KEYS)}")
    check_keys(spec, _TOP_KEYS, where, WorldError)
    for key in ("name", "bounds", "obstacles", "cases"):
        if key not in spec:
            raise WorldError(f"{where}: missing key '{key}'")
    bounds = _mapping(spec["bounds"], f"{where}: bounds", {"min", "max"})
    lo, hi = _vec(bounds.get("min"), 3, f"{where}: bounds.min"), _vec(bounds.get("max"), 3, f"{where}: bounds.max")
    if any(a >= b for a, b in zip(lo, hi)):
        raise WorldError(f"{where}: bounds.min {lo} must be below bounds.max {hi} on every axis")
    obstacles = _mapping(spec["obstacles"], f"{where}: obstacles", set(_GROUPS))
    geometry, openings = _geometry(obstacles, where, device)
    cases_raw = spec["cases"]
    if not isinstance(cases_raw, list) or not cases_raw:
        raise WorldError(f"{where}: cases must be a non-empty list")
    cases = [_case(c, f"{where}: cases[{i}]", lo, hi, openings) for i, c in enumerate(cases_raw)]
    rooms, doorways = _rooms(spec.get("rooms"), spec.get("doorways"), cases, geometry, where)
    return World(
        name=str(spec["name"]), geometry=geometry, bounds_min=lo, bounds_max=hi, cases=cases,
        rooms=rooms, doorways=doorways,
        waypoint_radius=_positive(spec.get("waypoint_radius", 0.3), f"{where}: waypoint_radius"),
        episode_time_s=_positive(spec.get("episode_time_s", 4.0), f"{where}: episode_time_s"),
        description=str(spec.get("description", "")).strip(), source_file=where, spec=spec,
    )


def geometry_from_lists(cylinders: list, boxes: list, annuli: list, device: str = "cpu") -> Geometry:
    """Rows as plain lists (see :class:`Geometry`) -> tensors; boxes rows are ``cx,cy,cz,hx,hy,hz,yaw``."""
    t = lambda rows, n: torch.tensor(rows, dtype=torch.float32, device=device).reshape(-1, n)  # noqa: E731
    b = t(boxes, 7)
    return Geometry(t(cylinders, 5), b[:, 0:3].contiguous(), b[:, 3:6].contiguous(), b[:, 6].contiguous(), t(annuli, 7))


# ---------------------------------------------------------------------- parsing helpers
def _geometry(obs: dict, where: str, device: str) -> tuple[Geometry, dict[str, GateOpening]]:
    """The obstacles as a :class:`Geometry`, and the openings of the named gates."""
    cyl, boxes, ann, openings = [], [], [], {}
    for i, row in enumerate(_list(obs.get("cylinders", []), f"{where}: obstacles.cylinders")):
        cx, cy, r, z0, z1 = _vec(row, 5, f"{where}: obstacles.cylinders[{i}] ([cx, cy, radius, z_min, z_max])")
        if r <= 0 or z1 <= z0:
            raise WorldError(f"{where}: obstacles.cylinders[{i}] needs radius > 0 and z_max > z_min")
        cyl.append([cx, cy, r, z0, z1])
    for i, b in enumerate(_list(obs.get("boxes", []), f"{where}: obstacles.boxes")):
        k = f"{where}: obstacles.boxes[{i}]"
        b = _mapping(b, k, {"name", "center", "size", "yaw_deg"})
        c, s = _vec(b.get("center"), 3, f"{k}.center"), _vec(b.get("size"), 3, f"{k}.size")
        if min(s) <= 0:
            raise WorldError(f"{k}.size must be positive")
        boxes.append([*c, *(0.5 * v for v in s), math.radians(_number(b.get("yaw_deg", 0.0), f"{k}.yaw_deg"))])
    for i, sl in enumerate(_list(obs.get("slabs", []), f"{where}: obstacles.slabs")):
        boxes += _slab_boxes(_mapping(sl, f"{where}: obstacles.slabs[{i}]", {"name", "x", "y", "z", "holes"}),
                             f"{where}: obstacles.slabs[{i}]")
    for i, g in enumerate(_list(obs.get("rect_gates", []), f"{where}: obstacles.rect_gates")):
        k = f"{where}: obstacles.rect_gates[{i}]"
        g = _mapping(g, k, {"name", "center", "yaw_deg", "width", "height", "post"})
        gate = GateOpening.rect(str(g.get("name", k)), _vec(g.get("center"), 3, f"{k}.center"),
                                math.radians(_number(g.get("yaw_deg", 0.0), f"{k}.yaw_deg")),
                                _positive(g.get("width", 2.0), f"{k}.width"),
                                _positive(g.get("height", 2.0), f"{k}.height"),
                                _positive(g.get("post", 0.03), f"{k}.post"))
        boxes += _rect_gate_boxes(gate)
        if "name" in g:
            openings[gate.name] = gate
    for i, g in enumerate(_list(obs.get("circle_gates", []), f"{where}: obstacles.circle_gates")):
        k = f"{where}: obstacles.circle_gates[{i}]"
        g = _mapping(g, k, {"name", "center", "yaw_deg", "inner_radius", "outer_radius", "thickness"})
        c = _vec(g.get("center"), 3, f"{k}.center")
        r0 = _positive(g.get("inner_radius"), f"{k}.inner_radius")
        r1 = _positive(g.get("outer_radius"), f"{k}.outer_radius")
        if r1 <= r0:
            raise WorldError(f"{k}: outer_radius must exceed inner_radius")
        yaw = math.radians(_number(g.get("yaw_deg", 0.0), f"{k}.yaw_deg"))
        ann.append([*c, yaw, r0, r1, 0.5 * _positive(g.get("thickness"), f"{k}.thickness")])
        if "name" in g:
            openings[str(g["name"])] = GateOpening.circle(str(g["name"]), c, yaw, r0)
    return geometry_from_lists(cyl, boxes, ann, device), openings


def _slab_boxes(sl: dict, where: str) -> list[list[float]]:
    """A plate with axis-aligned rectangular holes -> boxes that tile the plate minus the holes."""
    x0, x1 = _vec(sl.get("x"), 2, f"{where}.x")
    y0, y1 = _vec(sl.get("y"), 2, f"{where}.y")
    z0, z1 = _vec(sl.get("z"), 2, f"{where}.z")
    holes = []
    for j, h in enumerate(_list(sl.get("holes", []), f"{where}.holes")):
        h = _mapping(h, f"{where}.holes[{j}]", {"x", "y", "name"})
        hx, hy = _vec(h.get("x"), 2, f"{where}.holes[{j}].x"), _vec(h.get("y"), 2, f"{where}.holes[{j}].y")
        if not (x0 <= hx[0] < hx[1] <= x1 and y0 <= hy[0] < hy[1] <= y1):
            raise WorldError(f"{where}.holes[{j}] must lie inside the slab")
        holes.append((hx, hy))
    xs = sorted({x0, x1, *(v for h in holes for v in h[0])})
    ys = sorted({y0, y1, *(v for h in holes for v in h[1])})
    cells = []  # grid cells not inside a hole, merged along x per row of y
    for ya, yb in zip(ys, ys[1:]):
        run = None
        for xa, xb in zip(xs, xs[1:]):
            cx, cy = 0.5 * (xa + xb), 0.5 * (ya + yb)
            solid = not any(h[0][0] <= cx <= h[0][1] and h[1][0] <= cy <= h[1][1] for h in holes)
            if solid:
                run = (run[0], xb) if run else (xa, xb)
            elif run:
                cells.append((run, (ya, yb)))
                run = None
        if run:
            cells.append((run, (ya, yb)))
    return [[0.5 * (a + b), 0.5 * (c + d), 0.5 * (z0 + z1), 0.5 * (b - a), 0.5 * (d - c), 0.5 * (z1 - z0), 0.0]
            for (a, b), (c, d) in cells]


def _rect_gate_boxes(g: GateOpening) -> list[list[float]]:
    """Two square posts at ±width/2 across the traversal direction plus a top bar (open bottom)."""
    cx, cy, cz = g.center
    w, h, t = g.width, g.height, g.post
    lat = (-math.sin(g.yaw), math.cos(g.yaw))  # across the gate
    posts = [[cx + s * 0.5 * w * lat[0], cy + s * 0.5 * w * lat[1], cz, 0.5 * t, 0.5 * t, 0.5 * h, g.yaw]
             for s in (-1.0, 1.0)]
    bar = [cx, cy, cz + 0.5 * h - 0.5 * t, 0.5 * t, 0.5 * (w + t), 0.5 * t, g.yaw]
    return [*posts, bar]


def _case(c: Any, where: str, lo: tuple, hi: tuple, openings: dict[str, GateOpening]) -> Case:
    c = _mapping(c, where, {"name", "start", "goal", "waypoints", "gates", "start_yaw_deg", "source"})
    for key in ("start", "goal"):
        if key not in c:
            raise WorldError(f"{where}: missing key '{key}'")
    start, goal = _vec(c["start"], 3, f"{where}.start"), _vec(c["goal"], 3, f"{where}.goal")
    wps = tuple(_vec(w, 3, f"{where}.waypoints[{j}]") for j, w in enumerate(_list(c.get("waypoints", []),
                                                                                  f"{where}.waypoints")))
    for label, p in [("start", start), ("goal", goal), *((f"waypoints[{j}]", w) for j, w in enumerate(wps))]:
        if not all(a <= v <= b for a, v, b in zip(lo, p, hi)):
            raise WorldError(f"{where}.{label} {list(p)} lies outside the bounds {list(lo)}..{list(hi)}")
    gates: tuple[GateOpening | None, ...] = ()
    if c.get("gates") is not None:
        names = _list(c["gates"], f"{where}.gates")
        if len(names) != len(wps):
            raise WorldError(f"{where}.gates names {len(names)} gates for {len(wps)} waypoints (one per waypoint, "
                             "null for a waypoint without a gate)")
        unknown = [g for g in names if g is not None and str(g) not in openings]
        if unknown:
            raise WorldError(f"{where}.gates: no gate named {unknown} in obstacles.rect_gates/circle_gates; "
                             f"named gates: {sorted(openings)}")
        gates = tuple(None if g is None else openings[str(g)] for g in names)
    return Case(name=str(c.get("name", where)), start=start, goal=goal, waypoints=wps, gates=gates,
                start_yaw=math.radians(_number(c.get("start_yaw_deg", 0.0), f"{where}.start_yaw_deg")),
                source=str(c.get("source", "")))


def _box(e: dict, where: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    for key in ("min", "max"):
        if key not in e:
            raise WorldError(f"{where}: missing key '{key}'")
    lo, hi = _vec(e["min"], 3, f"{where}.min"), _vec(e["max"], 3, f"{where}.max")
    if any(a >= b for a, b in zip(lo, hi)):
        raise WorldError(f"{where}: min {list(lo)} must be below max {list(hi)} on every axis")
    return lo, hi


def _rooms(rooms_raw: Any, doors_raw: Any, cases: list[Case], geometry: Geometry,
           where: str) -> tuple[tuple[Room, ...], tuple[Doorway, ...]]:
    rooms = []
    for i, r in enumerate(_list(rooms_raw, f"{where}: rooms")):
        r = _mapping(r, f"{where}: rooms[{i}]", {"name", "min", "max"})
        if "name" not in r:
            raise WorldError(f"{where}: rooms[{i}]: missing key 'name'")
        rooms.append(Room(str(r["name"]), *_box(r, f"{where}: rooms[{i}]")))
    names = [r.name for r in rooms]
    if len(set(names)) != len(names):
        raise WorldError(f"{where}: rooms: names must be unique, got {names}")
    doors_raw = _list(doors_raw, f"{where}: doorways")
    if doors_raw and not rooms:
        raise WorldError(f"{where}: doorways need rooms (the rooms they join)")
    doors = []
    for i, d in enumerate(doors_raw):
        at = f"{where}: doorways[{i}]"
        d = _mapping(d, at, {"name", "rooms", "min", "max"})
        for key in ("name", "rooms"):
            if key not in d:
                raise WorldError(f"{at}: missing key '{key}'")
        pair = _list(d["rooms"], f"{at}.rooms")
        if len(pair) != 2 or pair[0] == pair[1] or any(str(n) not in names for n in pair):
            raise WorldError(f"{at}.rooms must name two different rooms of 'rooms' ({names}), got {pair!r}")
        lo, hi = _box(d, at)
        mid = torch.tensor([[(a + b) / 2 for a, b in zip(lo, hi)]], dtype=torch.float32, device=geometry.device)
        if float(geometry.sdf(mid)[0]) <= 0:
            raise WorldError(f"{at} ({d['name']}): its centre {mid[0].tolist()} lies inside an obstacle")
        doors.append(Doorway(str(d["name"]), (str(pair[0]), str(pair[1])), lo, hi))
    if len({d.name for d in doors}) != len(doors):
        raise WorldError(f"{where}: doorways: names must be unique, got {[d.name for d in doors]}")
    for case in cases if rooms else ():
        for label, p in [("start", case.start), *((f"waypoints[{j}]", w) for j, w in enumerate(case.waypoints)),
                         ("goal", case.goal)]:
            if not any(r.contains(p) for r in rooms):
                raise WorldError(f"{where}: case '{case.name}': its {label} {list(p)} lies in no room of 'rooms'")
    return tuple(rooms), tuple(doors)


def _mapping(v: Any, where: str, allowed: set[str]) -> dict:
    if not isinstance(v, dict):
        raise WorldError(f"{where} must be a mapping with keys {sorted(allowed)}")
    check_keys(v, allowed, where, WorldError)
    return v


def _list(v: Any, where: str) -> list:
    if v is None:
        return []
    if not isinstance(v, list):
        raise WorldError(f"{where} must be a list")
    return v


def _vec(v: Any, n: int, where: str) -> tuple[float, ...]:
    if not isinstance(v, (list, tuple)) or len(v) != n:
        raise WorldError(f"{where} must be a list of {n} numbers, got {v!r}")
    return tuple(_number(x, f"{where} (got {v!r})") for x in v)


def _number(v: Any, where: str) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise WorldError(f"{where} must be a number, got {v!r}") from None
    if not math.isfinite(x):
        raise WorldError(f"{where} must be finite, got {v!r}")
    return x


def _positive(v: Any, where: str) -> float:
    x = _number(v, where)
    if not x > 0:
        raise WorldError(f"{where} must be a positive number, got {v!r}")
    return x
