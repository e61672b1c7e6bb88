"""Rooms and doorways in map files, and the point-mass bound through the doorways (pafl.eval.pmm)."""

import copy

import numpy as np
import pytest
import torch

from pafl.dynamics.base import GRAVITY
from pafl.eval.pmm import doorway_bound_for_case, pmm_bound_through_doorways, pmm_min_time
from pafl.worlds.world import WorldError, world_from_spec
from tests.helpers import quad_params, shipped_world

QUAD = quad_params("planner")
A_MAX = QUAD.a_max


def _corridor(door_y=(2.0, 4.0), door_z=(0.9, 1.1)) -> dict:
    """Two rooms split by a full-height wall at x = 0 with one doorway; start and goal on the line y = 0."""
    wall = [{"name": "wall_s", "center": [0.0, (door_y[0] - 10.0) / 2, 1.5], "size": [0.2, door_y[0] + 10.0, 3.0]},
            {"name": "wall_n", "center": [0.0, (door_y[1] + 10.0) / 2, 1.5], "size": [0.2, 10.0 - door_y[1], 3.0]}]
    return {"name": "corridor", "bounds": {"min": [-10, -10, 0], "max": [10, 10, 3]},
            "obstacles": {"boxes": wall},
            "rooms": [{"name": "w", "min": [-10, -10, 0], "max": [0, 10, 3]},
                      {"name": "e", "min": [0, -10, 0], "max": [10, 10, 3]}],
            "doorways": [{"name": "door", "rooms": ["w", "e"], "min": [-0.1, door_y[0], door_z[0]],
                          "max": [0.1, door_y[1], door_z[1]]}],
            "cases": [{"start": [-5, 0, 1], "goal": [5, 0, 1]}]}


def test_office_rooms_and_routes():
    w = shipped_world("office")
    assert [r.name for r in w.rooms] == ["west", "south", "storage", "storage_aisle", "meeting"]
    assert [d.name for d in w.doorways] == ["D1", "D2", "D3", "D4", "D5", "R1w", "R1o", "R1e"]
    c = w.case(1)
    assert (w.room_of(c.start).name, w.room_of(c.goal).name) == ("west", "storage_aisle")
    routes = {tuple(d.name for d in r) for r in w.routes("west", "storage")}
    assert routes == {("D1", "D5"), ("D2", "D4"), ("D1", "D3", "D4"), ("D2", "D3", "D5")}
    into_aisle = {tuple(d.name for d in r) for r in w.routes("west", "storage_aisle")}
    assert into_aisle == {(*r, past) for r in routes for past in ("R1w", "R1o", "R1e")}
    assert w.routes("south", "south") == [()]


def test_office_free_space_changes_room_only_through_a_doorway():
    """The map's claim the bound rests on, checked on a 0.1 m grid: every cell the vehicle's centre may occupy
    (0.15 m from every obstacle) lies in a room or doorway; a step between neighbouring free cells leaves a room
    only into one of that room's doorways (or from a doorway into one sharing a room with it); and every free
    cell in a doorway lies in the region the bound searches (some doorway of the same rooms, shrunk by 0.15 m)."""
    w = shipped_world("office")
    xs = torch.arange(-9.95, 10.0, 0.1)
    zs = torch.arange(0.25, 2.9, 0.1)
    grid = torch.stack(torch.meshgrid(xs, xs, zs, indexing="ij"), -1)  # (X, Y, Z, 3)
    free = (w.geometry.sdf(grid.reshape(-1, 3)) > 0.15).reshape(grid.shape[:3])
    inside = lambda lo, hi: ((grid >= torch.tensor(lo)) & (grid <= torch.tensor(hi))).all(-1)  # noqa: E731
    label = torch.full(grid.shape[:3], -1, dtype=torch.long)
    names = [r.name for r in w.rooms]
    for i, r in enumerate(w.rooms):
        label[inside(r.lo, r.hi) & (label < 0)] = i
    for j, d in enumerate(w.doorways):  # doorway cells override their rooms
        label[inside(d.lo, d.hi)] = len(names) + j
    assert bool((label[free] >= 0).all())
    doors = {len(names) + j: d for j, d in enumerate(w.doorways)}
    allowed = {(i, i) for i in range(len(names) + len(doors))}
    for k, d in doors.items():
        for room in d.rooms:
            allowed |= {(names.index(room), k), (k, names.index(room))}
        allowed |= {(k, m) for m, e in doors.items() if set(d.rooms) & set(e.rooms)}
    crossings = 0
    for axis in range(3):
        a, b = label.narrow(axis, 0, label.shape[axis] - 1), label.narrow(axis, 1, label.shape[axis] - 1)
        both = free.narrow(axis, 0, free.shape[axis] - 1) & free.narrow(axis, 1, free.shape[axis] - 1)
        pairs = set(zip(a[both].tolist(), b[both].tolist()))
        assert pairs <= allowed, sorted(pairs - allowed)
        crossings += sum(1 for p, q in pairs if p != q and (p < len(names) or q < len(names)))
    assert crossings >= 2 * len(doors)  # every doorway is entered from both sides
    for d in w.doorways:
        cells = grid[free & inside(d.lo, d.hi)]
        covered = torch.zeros(len(cells), dtype=torch.bool)
        for e in w.doorways:
            if set(e.rooms) == set(d.rooms):
                lo, hi = (torch.tensor(v) for v in e.region(0.15))
                thin = hi - lo <= 0  # the axis the region collapses to its mid-plane: any value across the wall
                covered |= (((cells >= lo - 1e-4) & (cells <= hi + 1e-4)) | thin).all(-1)
        assert bool(covered.all()), (d.name, cells[~covered][:5].tolist())


A_H = np.sqrt(A_MAX**2 - GRAVITY**2)  # m/s^2, the horizontal thrust left when holding height


def test_bound_through_a_doorway_off_the_line():
    """Start and goal 10 m apart on y = 0, the only doorway at y 2..4 (its region, shrunk by 0.15 m: y 2.15..3.85):
    the shortest horizontal track bends at the region's near edge, 2 sqrt(5^2 + 2.15^2) m, and the bound is the
    level flight over that length, sqrt(2 L / sqrt(a^2 - g^2)): strictly above the straight line."""
    w = world_from_spec(_corridor(), "corridor")
    (r,) = pmm_bound_through_doorways(w, w.case(0), QUAD, margin=0.15)
    assert r.doorways == ("door",)
    np.testing.assert_allclose(r.crossings_xy, [[0.0, 2.15]], atol=1e-6)
    length = 2 * np.hypot(5.0, 2.15)
    assert r.length_m == pytest.approx(length, rel=1e-9)
    assert r.time == pytest.approx(np.sqrt(2 * length / A_H), rel=1e-9)
    straight = pmm_min_time([(-5, 0, 1), (5, 0, 1)], A_MAX)
    assert straight == pytest.approx(np.sqrt(2 * 10 / A_H), rel=1e-6)
    assert r.time > straight * 1.02
    far = world_from_spec(_corridor(door_y=(4.0, 6.0)), "corridor")
    assert pmm_bound_through_doorways(far, far.case(0), QUAD, 0.15)[0].time > r.time  # farther door, slower


def test_bound_is_the_straight_line_where_the_doorway_spans_it():
    w = world_from_spec(_corridor(door_y=(-2.0, 2.0)), "corridor")
    (r,) = pmm_bound_through_doorways(w, w.case(0), QUAD, margin=0.15)
    assert r.time == pytest.approx(pmm_min_time([(-5, 0, 1), (5, 0, 1)], A_MAX), rel=1e-9)
    assert doorway_bound_for_case(w, w.case(0), QUAD, 0.15) == r.time
    assert doorway_bound_for_case(shipped_world("columns"), shipped_world("columns").case(0), QUAD, 0.15) is None


def test_world_without_rooms_gives_the_straight_bound():
    w = shipped_world("columns")
    case = w.case(0)
    (r,) = pmm_bound_through_doorways(w, case, QUAD, margin=0.15)
    assert r.doorways == () and r.crossings_xy.shape == (0, 2)
    level = abs(case.goal[2] - case.start[2]) < 1e-9
    if level:  # the straight-line bound from rest is exact for one segment: the two agree
        assert r.time == pytest.approx(pmm_min_time([case.start, case.goal], A_MAX), rel=1e-9)
    else:
        assert r.time <= pmm_min_time([case.start, case.goal], A_MAX) + 1e-9


def test_the_goal_radius_and_the_start_spread_lower_it_by_what_they_cut():
    """Doorway spanning the line, the goal counted within 0.3 m and the start anywhere in a 0.2 m cube: the
    horizontal track is 10 - 0.3 - 0.2 m and the height may drop by up to 0.5 m; the bound is the least T with
    a T^2 / 2 = sqrt(L^2 + (-0.5 + g T^2 / 2)^2) (checked as that equation's residual), between the level flight
    over L and the straight line over 10 m."""
    w = world_from_spec(_corridor(door_y=(-2.0, 2.0)), "corridor")
    exact = pmm_bound_through_doorways(w, w.case(0), QUAD, 0.15)[0].time
    (r,) = pmm_bound_through_doorways(w, w.case(0), QUAD, 0.15, target_radius=0.3, start_spread=0.2)
    assert r.length_m == pytest.approx(9.5, rel=1e-9)
    tau = r.time**2
    assert A_MAX * tau / 2 == pytest.approx(np.hypot(9.5, -0.5 + GRAVITY * tau / 2), rel=1e-9)
    assert r.time < np.sqrt(2 * 9.5 / A_H) < exact


def _bang_bang_through(points: np.ndarray) -> float:
    """s: a feasible point-mass flight through ``points`` in order: rest to rest on every leg, accelerating along
    it for half the leg and braking for the other half at ``alpha``, the most that the thrust norm allows both
    ways along a leg that climbs or sinks at ``e_z`` (``||alpha e + g z|| <= a``)."""
    d = np.diff(points, axis=0)
    legs = np.linalg.norm(d, axis=1)
    ez = np.abs(d[:, 2]) / legs
    alpha = np.sqrt((GRAVITY * ez) ** 2 + A_MAX**2 - GRAVITY**2) - GRAVITY * ez
    return float(np.sum(2 * np.sqrt(legs / alpha)))


def test_office_bounds_are_below_feasible_flights_through_each_route():
    """Every Office case and route: the bound through the route's doorways is at most the time of a feasible
    point-mass flight along it (rest to rest through each doorway's region: its centre, at the case height
    where the region allows), and the case's bound (its fastest route) is at least the straight-line bound."""
    w = shipped_world("office")
    for case in w.cases:
        routes = pmm_bound_through_doorways(w, case, QUAD, 0.15)
        for r in routes:
            regions = [next(d for d in w.doorways if d.name == n).region(0.15) for n in r.doorways]
            via = [np.clip([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, case.start[2]], lo, hi) for lo, hi in regions]
            assert r.time <= _bang_bang_through(np.array([case.start, *via, case.goal])), (case.name, r.doorways)
        assert routes[0].time >= pmm_min_time([case.start, case.goal], A_MAX) - 1e-9
        assert routes[0].time == min(r.time for r in routes)


@pytest.mark.parametrize("seed", range(6))
def test_the_bound_is_below_random_feasible_flights_through_a_doorway(seed):
    """A feasible point-mass flight from rest (thrust norm a, direction drawn piecewise constant, integrated
    exactly) that crosses x = 0 once; a corridor whose doorway holds the crossing, with the flight's start and end
    as the case: the bound (end velocity free, as the flight's) is at most the flight's time."""
    rng = np.random.default_rng(seed)
    pieces, dt = 12, 0.1
    g_w = np.array([0.0, 0.0, -GRAVITY])
    p, v, track = np.zeros(3), np.zeros(3), [np.zeros(3)]
    for _ in range(pieces):
        yaw = rng.uniform(-1.0, 1.0)
        up = GRAVITY * rng.uniform(0.9, 1.1)
        side = np.sqrt(A_MAX**2 - up**2)
        acc = np.array([side * np.cos(yaw), side * np.sin(yaw), up]) + g_w  # ||thrust|| = a_max
        for _ in range(10):  # exact for constant acceleration, sampled to find the crossing
            h = dt / 10
            p, v = p + v * h + acc * h * h / 2, v + acc * h
            track.append(p)
    track = np.array(track)
    x0 = (track[0, 0] + track[-1, 0]) / 2
    i = int(np.argmax(track[:, 0] >= x0))
    y_cross = float(track[i, 1])
    spec = _corridor(door_y=(y_cross - 0.5, y_cross + 0.5), door_z=(0.0, 3.0))
    shift = np.array([-x0, 0.0, 1.5 - track[0, 2]])
    spec["cases"] = [{"start": (track[0] + shift).tolist(), "goal": (track[-1] + shift).tolist()}]
    spec["bounds"] = {"min": [-30, -30, -10], "max": [30, 30, 10]}
    spec["rooms"] = [{"name": "w", "min": [-30, -30, -10], "max": [0, 30, 10]},
                     {"name": "e", "min": [0, -30, -10], "max": [30, 30, 10]}]
    w = world_from_spec(spec, "corridor")
    bound = pmm_bound_through_doorways(w, w.case(0), QUAD, margin=0.0)[0].time
    assert bound <= pieces * dt + 1e-9
    assert bound >= pmm_min_time([spec["cases"][0]["start"], spec["cases"][0]["goal"]], A_MAX) * 0.99


@pytest.mark.parametrize("edit, message", [
    (lambda s: s["doorways"][0].update(rooms=["w", "x"]), "must name two different rooms"),
    (lambda s: s["doorways"][0].update(rooms=["w", "w"]), "must name two different rooms"),
    (lambda s: s["doorways"][0].update(min=[-0.1, -9.0, 0.9], max=[0.1, -8.0, 1.1]), "inside an obstacle"),
    (lambda s: s["rooms"].__setitem__(1, {"name": "w", "min": [0, -10, 0], "max": [10, 10, 3]}), "unique"),
    (lambda s: s["rooms"][1].update(max=[4, 10, 3]), "lies in no room"),
    (lambda s: s["rooms"][0].update(min=[1, -10, 0]), "must be below max"),
    (lambda s: s.pop("rooms"), "doorways need rooms"),
    (lambda s: s["doorways"][0].pop("rooms"), "missing key 'rooms'"),
    (lambda s: s["doorways"][0].update(width=1.0), "width"),
])
def test_bad_rooms_and_doorways_name_the_key(edit, message):
    spec = copy.deepcopy(_corridor())
    edit(spec)
    with pytest.raises(WorldError, match=message):
        world_from_spec(spec, "corridor")
