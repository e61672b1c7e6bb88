"""Map files -> worlds: counts, decomposed slabs and gates where the map says, cases, bad input."""

from __future__ import annotations

import math
import textwrap

import pytest
import torch
import yaml

from pafl.registry import WORLDS
from pafl.worlds.forest import forest
from pafl.worlds.world import MAPS_DIR, WorldError, load_world, map_path, world_from_spec
from tests.helpers import SHIPPED_MAPS, shipped_world


def test_the_four_paper_worlds_ship():
    assert {"columns", "office", "racing", "racing_mw"} <= set(SHIPPED_MAPS)


@pytest.mark.parametrize("name", SHIPPED_MAPS)
def test_every_shipped_map_loads(name):
    w = load_world(name)
    assert w.name == name and w.cases and w.geometry.num_primitives > 0
    assert all(a < b for a, b in zip(w.bounds_min, w.bounds_max, strict=True))
    assert w.waypoint_radius > 0 and w.episode_time_s > 0
    g = w.geometry
    for t in g._tensors():
        assert t.dtype == torch.float32 and torch.isfinite(t).all()
    assert (g.cylinders[:, 2] > 0).all() and (g.box_half > 0).all()


def test_registered_as_map_world():
    w = WORLDS.build("map", file="columns")
    assert w.name == "columns" and str(MAPS_DIR) in w.source_file


@pytest.mark.parametrize("name", SHIPPED_MAPS)
def test_every_case_start_goal_and_waypoint_is_free(name):
    w = shipped_world(name)
    for case in w.cases:
        ends = torch.tensor([case.start, case.goal])
        assert (w.geometry.sdf(ends) >= 0.5).all(), case.name
        assert w.inside_bounds(ends).all()
        if case.waypoints:  # gate centres: 0.75 m in a circular gate, 0.97 m in a rectangular one
            assert (w.geometry.sdf(torch.tensor(case.waypoints)) >= 0.7).all(), case.name
        assert case.targets[-1] == case.goal and len(case.targets) == len(case.waypoints) + 1


def test_columns_counts():
    g = shipped_world("columns").geometry
    assert len(g.cylinders) == 101 and len(g.box_center) == 2 and len(g.annuli) == 0
    torch.testing.assert_close(g.cylinders[:, 2], torch.full((101,), 0.1))
    assert len(shipped_world("columns").cases) == 4


def test_racing_counts():
    w = shipped_world("racing")
    g = w.geometry
    assert len(g.cylinders) == 65 and len(g.annuli) == 2
    assert int((g.cylinders[:, 4] <= 2.8).sum()) == 18  # ground storey, the rest upstairs
    # 3 boxes per rectangular gate (2 posts + bar) + the slabs: ground 1, mid floor 13 tiles, ceiling 1
    assert len(g.box_center) == 5 * 3 + 1 + 13 + 1
    assert len(shipped_world("racing_mw").cases[0].waypoints) == 7


def test_racing_mid_floor_tiles_the_plate_minus_the_holes():
    w = shipped_world("racing")
    g = w.geometry
    mid = (g.box_center[:, 2] - 2.8).abs() < 1e-4
    slab = w.spec["obstacles"]["slabs"][1]
    holes = slab["holes"]
    area = 4 * (g.box_half[mid, 0] * g.box_half[mid, 1]).sum()
    plate = (slab["x"][1] - slab["x"][0]) * (slab["y"][1] - slab["y"][0])
    hole_area = sum((h["x"][1] - h["x"][0]) * (h["y"][1] - h["y"][0]) for h in holes)
    assert float(area) == pytest.approx(plate - hole_area, rel=1e-5)  # tiles cover it once, holes left out
    torch.testing.assert_close(g.box_half[mid, 2], torch.full((int(mid.sum()),), 0.025))
    centres = torch.tensor([[0.5 * sum(h["x"]), 0.5 * sum(h["y"]), 2.8] for h in holes])
    d_hole = g.sdf(centres)
    assert (d_hole > 0.5).all()  # the holes are empty at slab height
    half_widths = torch.tensor([0.5 * min(h["x"][1] - h["x"][0], h["y"][1] - h["y"][0]) for h in holes])
    assert (d_hole <= half_widths + 1e-4).all()  # and bounded by their rims
    solid = torch.tensor([[5.0, 5.0, 2.8], [-6.0, -9.0, 2.8], [0.0, -6.424 + 1.5, 2.8], [-4.7, -7.9, 2.8]])
    torch.testing.assert_close(g.sdf(solid), torch.full((4,), -0.025), atol=1e-5, rtol=0)


def test_rect_gate_posts_and_bar_where_expected():
    w = shipped_world("racing")
    g = w.geometry
    gates = _gates_only(w)
    for gate in w.spec["obstacles"]["rect_gates"]:
        c = torch.tensor(gate["center"])
        yaw = math.radians(gate["yaw_deg"])
        lat = torch.tensor([-math.sin(yaw), math.cos(yaw), 0.0])
        fwd = torch.tensor([math.cos(yaw), math.sin(yaw), 0.0])
        half_w, half_h, post = 0.5 * gate["width"], 0.5 * gate["height"], gate["post"]
        # centre of the opening: nearest is the bar's underside, h/2 - post (0.97), not a post (w/2 - post/2)
        assert float(g.sdf(c[None])) == pytest.approx(min(half_w - 0.5 * post, half_h - post), abs=1e-5)
        # 0.1 m inside each post's inner face at centre height, and inside each post
        near = torch.stack((c + (half_w - 0.5 * post - 0.1) * lat, c - (half_w - 0.5 * post - 0.1) * lat))
        torch.testing.assert_close(g.sdf(near), torch.full((2,), 0.1), atol=1e-5, rtol=0)
        posts = torch.stack((c + half_w * lat, c - half_w * lat))
        torch.testing.assert_close(g.sdf(posts), torch.full((2,), -0.5 * post), atol=1e-5, rtol=0)
        top = c + torch.tensor([0.0, 0.0, half_h - 0.5 * post])
        assert float(g.sdf(top[None])) == pytest.approx(-0.5 * post, abs=1e-5)
        # free space before and after the gate, and a fly-through clear of the gate itself
        assert float(g.sdf((c + 0.5 * fwd)[None])) > 0.9
        assert gates.segment_clear(c - 1.5 * fwd, c + 1.5 * fwd, 0.3)
        low = c - torch.tensor([0.0, 0.0, 0.9])  # open bottom: nothing under the opening but the ground
        assert gates.segment_clear(low - 1.5 * fwd, low + 1.5 * fwd, 0.05)


def test_rect_gate_alone_hand_values():
    spec = _spec(obstacles={"rect_gates": [{"center": [0.0, 0.0, 2.0], "yaw_deg": 90.0, "width": 1.0,
                                            "height": 1.0, "post": 0.1}]})
    g = world_from_spec(spec, "gate.yaml").geometry
    assert len(g.box_center) == 3
    # traversal along +y, so the posts sit on the x axis at +-0.5; inner faces at +-0.45, bar underside 2.4
    torch.testing.assert_close(g.sdf(torch.tensor([[0.0, 0.0, 2.0], [0.2, 0.0, 1.7], [0.0, 0.0, 1.0]])),
                               torch.tensor([0.4, 0.25, math.hypot(0.45, 0.5)]))


def _gates_only(w):
    """The world's gates without columns and floors (columns stand close to some gates)."""
    obs = {k: w.spec["obstacles"][k] for k in ("rect_gates", "circle_gates")}
    return world_from_spec({**w.spec, "obstacles": obs}, "gates-only").geometry


def test_circle_gate_centre_clearance_is_the_inner_radius():
    w = shipped_world("racing")
    gates = _gates_only(w)
    for gate in w.spec["obstacles"]["circle_gates"]:
        c = torch.tensor([gate["center"]])
        assert float(w.geometry.sdf(c)) == pytest.approx(gate["inner_radius"], abs=1e-5)
        yaw = math.radians(gate["yaw_deg"])
        fwd = torch.tensor([math.cos(yaw), math.sin(yaw), 0.0])
        assert gates.segment_clear(c[0] - 1.5 * fwd, c[0] + 1.5 * fwd, 0.3)  # fly-through is free
        ring = c[0] + torch.tensor([0.0, 0.0, 0.5 * (gate["inner_radius"] + gate["outer_radius"])])
        assert float(w.geometry.sdf(ring[None])) == pytest.approx(-0.5 * gate["thickness"], abs=1e-5)


def test_forest_is_reproducible_and_seeded():
    a, b, c = forest(seed=3), forest(seed=3), forest(seed=4)
    assert torch.equal(a.geometry.cylinders, b.geometry.cylinders)
    assert not torch.equal(a.geometry.cylinders, c.geometry.cylinders)
    assert len(a.geometry.cylinders) == 60 and len(a.cases) == 4
    for case in a.cases:
        assert float(a.geometry.sdf(torch.tensor([case.start, case.goal])).min()) >= 0.5
    r = a.geometry.cylinders[:, 2]
    assert (r >= 0.1).all() and (r <= 0.25).all()
    assert WORLDS.build("forest", seed=3).name == "forest-3"


# ---------------------------------------------------------------------- bad input
def _spec(**over) -> dict:
    spec = {"name": "tiny", "bounds": {"min": [-5.0, -5.0, 0.0], "max": [5.0, 5.0, 3.0]},
            "obstacles": {"cylinders": [[0.0, 0.0, 0.1, 0.0, 3.0]]},
            "cases": [{"name": "c0", "start": [-3.0, 0.0, 1.0], "goal": [3.0, 0.0, 1.0]}]}
    spec.update(over)
    return spec


def _write(tmp_path, text: str, name: str = "bad.yaml"):
    f = tmp_path / name
    f.write_text(textwrap.dedent(text))
    return f


def _raises(f, *fragments):
    with pytest.raises(WorldError) as e:
        load_world(str(f))
    msg = str(e.value)
    assert str(f) in msg, msg
    for frag in fragments:
        assert frag in msg, msg
    return msg


def test_good_tmp_file_loads(tmp_path):
    f = _write(tmp_path, yaml.safe_dump(_spec()))
    w = load_world(str(f))
    assert w.source_file == str(f) and len(w.geometry.cylinders) == 1


def test_malformed_yaml(tmp_path):
    f = _write(tmp_path, "name: x\nbounds: {min: [0, 0, 0], max: [1, 1\n")
    _raises(f, "not valid YAML")


def test_unknown_top_level_key(tmp_path):
    _raises(_write(tmp_path, yaml.safe_dump(_spec(obstacle={}))), "'obstacle'", "obstacles")


def test_unknown_nested_key(tmp_path):
    spec = _spec(obstacles={"boxes": [{"center": [0, 0, 1], "size": [1, 1, 1], "yaw": 30}]})
    _raises(_write(tmp_path, yaml.safe_dump(spec)), "obstacles.boxes[0]", "'yaw'", "yaw_deg")


def test_cylinder_with_four_numbers(tmp_path):
    spec = _spec(obstacles={"cylinders": [[0.0, 0.0, 0.1, 0.0, 3.0], [1.0, 1.0, 0.1, 3.0]]})
    _raises(_write(tmp_path, yaml.safe_dump(spec)), "obstacles.cylinders[1]", "5 numbers")


def test_start_outside_bounds(tmp_path):
    spec = _spec(cases=[{"start": [-6.0, 0.0, 1.0], "goal": [3.0, 0.0, 1.0]}])
    _raises(_write(tmp_path, yaml.safe_dump(spec)), "cases[0].start", "outside the bounds")


def test_missing_key_and_non_mapping(tmp_path):
    spec = _spec()
    del spec["cases"]
    _raises(_write(tmp_path, yaml.safe_dump(spec)), "missing key 'cases'")
    _raises(_write(tmp_path, "- just\n- a list\n", "list.yaml"), "must be a mapping")
    _raises(_write(tmp_path, "", "empty.yaml"), "must be a mapping")


def test_bad_numbers(tmp_path):
    spec = _spec(obstacles={"cylinders": [[0.0, 0.0, -0.1, 0.0, 3.0]]})
    _raises(_write(tmp_path, yaml.safe_dump(spec), "r.yaml"), "obstacles.cylinders[0]", "radius > 0")
    spec = _spec(obstacles={"circle_gates": [{"center": [0, 0, 1], "inner_radius": 1.0, "outer_radius": 0.5,
                                              "thickness": 0.03}]})
    _raises(_write(tmp_path, yaml.safe_dump(spec), "g.yaml"), "circle_gates[0]", "outer_radius")
    spec = _spec(obstacles={"slabs": [{"x": [0, 1], "y": [0, 1], "z": [0, 0.1], "holes": [{"x": [0.5, 2],
                                                                                           "y": [0, 1]}]}]})
    _raises(_write(tmp_path, yaml.safe_dump(spec), "s.yaml"), "slabs[0].holes[0]", "inside the slab")
    _raises(_write(tmp_path, yaml.safe_dump(_spec(waypoint_radius=0)), "w.yaml"), "waypoint_radius")
    spec = _spec(bounds={"min": [0, 0, 0], "max": [1, "a", 1]})
    _raises(_write(tmp_path, yaml.safe_dump(spec), "b.yaml"), "bounds.max")


def test_non_numeric_yaw_names_file_and_key(tmp_path):
    spec = _spec(obstacles={"boxes": [{"center": [0, 0, 1], "size": [1, 1, 1], "yaw_deg": "north"}]})
    _raises(_write(tmp_path, yaml.safe_dump(spec)), "obstacles.boxes[0]", "yaw_deg")


def test_missing_file(tmp_path):
    f = tmp_path / "nowhere.yaml"
    _raises(f, "does not exist")
    with pytest.raises(WorldError, match="shipped: .*columns"):
        map_path("no_such_map")


def test_case_index_out_of_range():
    with pytest.raises(WorldError, match="case 9 does not exist"):
        shipped_world("columns").case(9)
