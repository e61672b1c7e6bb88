"""Rooms and doorways in map files, and the point-mass bound through the doorways (pafl.eval.pmm)."""

import copy

import numpy as np
import pytest
import torch

from pafl.dynamics.base import GRAVITY
from pafl.eval.pmm import pmm_bound_through_doorways, pmm_min_time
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


def test_bound_through_a_doorway_off_the_line():
    """Start and goal 10 m apart on y = 0, the only doorway at y 2..4 (z fixed at 1 m: the doorway is thinner
    than twice the margin there): by symmetry the bound crosses at the doorway's near edge, (0, 2.15, 1)."""
    w = world_from_spec(_corridor(), "corridor")
    (r,) = pmm_bound_through_doorways(w, w.case(0), QUAD, margin=0.15)
    assert r.doorways == ("door",)
    np.testing.assert_allclose(r.points, [[0.0, 2.15, 1.0]], atol=0.01)
    assert r.time == pytest.approx(pmm_min_time([(-5, 0, 1), tuple(r.points[0]), (5, 0, 1)], A_MAX), rel=1e-9)
    straight = pmm_min_time([(-5, 0, 1), (5, 0, 1)], A_MAX)
    assert straight == pytest.approx(np.sqrt(2 * 10 / np.sqrt(A_MAX**2 - GRAVITY**2)), rel=1e-6)
    centre = pmm_min_time([(-5, 0, 1), (0, 3, 1), (5, 0, 1)], A_MAX)
    assert straight < r.time < centre
    far = world_from_spec(_corridor(door_y=(4.0, 6.0)), "corridor")
    assert pmm_bound_through_doorways(far, far.case(0), QUAD, 0.15)[0].time > r.time  # farther door, slower


def test_bound_is_the_straight_line_where_the_doorway_spans_it():
    w = world_from_spec(_corridor(door_y=(-2.0, 2.0)), "corridor")
    (r,) = pmm_bound_through_doorways(w, w.case(0), QUAD, margin=0.15)
    assert r.time == pytest.approx(pmm_min_time([(-5, 0, 1), (5, 0, 1)], A_MAX), rel=1e-9)


def test_world_without_rooms_gives_the_straight_bound():
    w = shipped_world("columns")
    case = w.case(0)
    (r,) = pmm_bound_through_doorways(w, case, QUAD, margin=0.15)
    assert r.doorways == () and r.points.shape == (0, 3)
    assert r.time == pytest.approx(pmm_min_time([case.start, case.goal], A_MAX), rel=1e-12)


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


def test_the_goal_counts_within_the_target_radius():
    """The goal is reached within waypoint_radius: with the doorway spanning the line, the bound is the time to
    the nearest face of the goal's cube, under the straight-line time to the goal itself."""
    w = world_from_spec(_corridor(door_y=(-2.0, 2.0)), "corridor")
    exact = pmm_bound_through_doorways(w, w.case(0), QUAD, 0.15)[0].time
    near = pmm_bound_through_doorways(w, w.case(0), QUAD, 0.15, target_radius=0.3)[0].time
    horizontal = np.sqrt(2 * (10 - 0.3) / np.sqrt(A_MAX**2 - GRAVITY**2))  # to the cube's near face at z = 1
    assert np.sqrt(2 * (10 - 0.3 * np.sqrt(3)) / (A_MAX + GRAVITY)) < near <= horizontal + 1e-9 < exact
