"""Drawn worlds: families draw reproducible layouts with clear cases, banks keep their splits apart, and every bad
setting fails with one message naming its key before anything trains."""

import numpy as np
import pytest
import torch

from pafl.registry import GENERATORS, WORLDS, RegistryError
from pafl.worlds.bank import check_splits, route_world
from pafl.worlds.families import GeneratorError, NoRoom
from pafl.worlds.world import Case, World, geometry_from_lists

SPLITS = {"train": [0, 3], "val": [100, 2], "test": [200, 2]}


def _bank(family, split="train", **kw):
    return WORLDS.build("drawn", family=family, splits=kw.pop("splits", SPLITS), split=split, **kw)


@pytest.mark.parametrize("family", ["columns_forest", "office_rooms"])
def test_layouts_reproduce_and_cases_keep_clear(family):
    a = GENERATORS.get(family)(np.random.default_rng([7, 0]))
    b = GENERATORS.get(family)(np.random.default_rng([7, 0]))
    c = GENERATORS.get(family)(np.random.default_rng([8, 0]))
    assert a.geometry.digest() == b.geometry.digest() != c.geometry.digest()
    for case in a.cases:
        ends = torch.tensor([case.start, case.goal])
        assert (a.geometry.sdf(ends) >= 0.8 - 1e-6).all()  # keep_out
        assert a.inside_bounds(ends).all()


def test_forest_density_and_radius_as_drawn():
    w = GENERATORS.get("columns_forest")(np.random.default_rng([1, 0]), density=[0.25, 0.25], radius=[0.1, 0.1])
    assert len(w.geometry.cylinders) == 100  # 0.25 / m² over 20 m x 20 m
    torch.testing.assert_close(w.geometry.cylinders[:, 2], torch.full((100,), 0.1))


def test_rooms_cases_cross_every_door():
    w = GENERATORS.get("office_rooms")(np.random.default_rng([3, 0]))
    assert [d.name for d in w.doorways] == ["D1", "D2"]
    assert w.room_of(w.cases[0].start).name == "room0" and w.room_of(w.cases[0].goal).name == "room2"
    assert w.room_of(w.cases[1].start).name == "room2" and w.room_of(w.cases[1].goal).name == "room0"


@pytest.mark.parametrize("family", [{"name": "columns_forest"}, {"name": "office_rooms"}])
def test_bank_flattens_layouts_and_paths_pass_clear(family):
    bank = _bank(family)
    assert bank.count == 3 and len(bank.cases) == 6 and bank.seed_range == "seeds 0-2"
    assert bank.case_layout == [0, 0, 1, 1, 2, 2] and bank.case_group == [0, 1] * 3
    assert bank.geometry.num_layouts == 3
    for c, path in enumerate(bank.case_paths):
        v = path.vertices
        lay = torch.full((len(v) - 1,), bank.case_layout[c])
        assert bank.geometry.segment_clear(v[:-1], v[1:], 0.45, layout=lay).all()  # the planner's clearance
        torch.testing.assert_close(v[-1], torch.tensor(bank.cases[c].goal))
    test = _bank(family, split="test")
    assert {w.geometry.digest() for w in test.layouts}.isdisjoint({w.geometry.digest() for w in bank.layouts})


def test_route_around_the_structure_only_crosses_furniture_never_walls():
    """world.route_around=structure: office_rooms' structure is its 6 plates and 3 boxes per wall (no furniture); the
    guiding paths keep the planner's clearance from it, the same draws and cases as the default bank, and some paths
    now cross furniture (some of these 8 layouts' do); columns_forest's structure is its floor and roof, so its paths
    are the straight start-goal lines; a world without a structure, or another value, is one message naming the
    key."""
    w = GENERATORS.get("office_rooms")(np.random.default_rng([3, 0]), rooms=3)
    assert w.structure.num_primitives == 6 + 3 * 2 and len(w.structure.cylinders) == 0
    splits = {"train": [0, 8], "val": [100, 2], "test": [200, 2]}
    bank = _bank({"name": "office_rooms"}, splits=splits, route_around="structure")
    full = _bank({"name": "office_rooms"}, splits=splits)
    assert [c.start for c in bank.cases] == [c.start for c in full.cases]
    crossing = 0
    for c, path in enumerate(bank.case_paths):
        v, layout = path.vertices, bank.layouts[bank.case_layout[c]]
        assert layout.structure.segment_clear(v[:-1], v[1:], 0.45).all()  # the planner's clearance, walls only
        crossing += int(not layout.geometry.segment_clear(v[:-1], v[1:], 0.15).all())
    assert crossing > 0
    forest = _bank({"name": "columns_forest"}, route_around="structure")  # floor and roof: straight lines
    for c, path in enumerate(forest.case_paths):
        assert len(path.vertices) == 2
        torch.testing.assert_close(path.vertices, torch.tensor([forest.cases[c].start, forest.cases[c].goal]))
    bare = World(name="bare", geometry=w.geometry, bounds_min=w.bounds_min, bounds_max=w.bounds_max, cases=w.cases)
    with pytest.raises(RegistryError, match="world.route_around=structure: bare does not tell its structure"):
        route_world(bare, "structure")
    with pytest.raises(RegistryError, match="world.route_around='walls': choose from all, structure"):
        _bank({"name": "office_rooms"}, route_around="walls")


def test_splits_must_be_disjoint_and_non_empty():
    with pytest.raises(RegistryError, match=r"world.splits: the test seeds 2..3 overlap the train seeds 0..2"):
        check_splits({"train": [0, 3], "val": [100, 2], "test": [2, 2]})
    with pytest.raises(RegistryError, match=r"world.splits.train=\[0, 0\]: a bank of 0 layouts"):
        check_splits({"train": [0, 0], "val": [100, 2], "test": [200, 2]})
    with pytest.raises(RegistryError, match="world.splits"):
        check_splits({"train": [0, 3], "test": [200, 2]})


@pytest.mark.parametrize("key, value", [("density", [-0.1, 0.2]), ("radius", [0.2, 0.1]), ("cases", 0),
                                        ("case_z", [0.0, 1.0]), ("half_size", 1.0)])
def test_a_family_parameter_out_of_range_names_its_key(key, value):
    with pytest.raises(GeneratorError, match=rf"world.family.{key}="):
        _bank({"name": "columns_forest", key: value})


def test_unknown_family_parameter_names_the_key():
    with pytest.raises(RegistryError, match=r"no parameter\(s\) \['num_trees'\]"):
        _bank({"name": "columns_forest", "num_trees": 3})


def test_a_family_that_leaves_no_room_for_a_case():
    with pytest.raises(RegistryError, match=r"world.family \(columns_forest\): layout seed 0: none of "
                                            r"world.max_redraws=3 draws left room"):
        _bank({"name": "columns_forest", "keep_out": 4.0, "density": [1.5, 1.5]}, max_redraws=3)


@GENERATORS.register("_test_walled_goal")
def _walled_goal(rng, walled: float = 0.5) -> World:
    """A test family: with probability ``walled`` its goal is boxed in, so no path reaches it."""
    boxes = [[0.0, 0.0, -0.05, 10.0, 10.0, 0.05, 0.0]]
    if rng.uniform() < walled:  # a closed box round the goal (the planner's clearance cannot pass it)
        boxes += [[5.0, 0.0, 1.0, 1.0, 0.05, 1.2, 0.0], [5.0, -1.0, 1.0, 1.0, 0.05, 1.2, 0.0]]
        boxes += [[4.0, -0.5, 1.0, 0.05, 0.6, 1.2, 0.0], [6.0, -0.5, 1.0, 0.05, 0.6, 1.2, 0.0]]
        boxes += [[5.0, -0.5, 2.2, 1.0, 0.6, 0.05, 0.0]]
    return World("walled", geometry_from_lists([], boxes, []), (-10.0, -10.0, 0.0), (10.0, 10.0, 3.0),
                 [Case("case0", (-5.0, -0.5, 1.0), (5.0, -0.5, 1.0))])


def test_a_goal_no_path_reaches_is_drawn_again_and_counted():
    bank = _bank({"name": "_test_walled_goal", "walled": 0.5}, splits={"train": [0, 6], "val": [100, 1],
                                                                       "test": [200, 1]})
    assert bank.redraws > 0 and bank.count == 6
    with pytest.raises(RegistryError, match="world.max_redraws=2 draws"):
        _bank({"name": "_test_walled_goal", "walled": 1.0}, max_redraws=2)


def test_forest_world_names_a_bad_count():
    with pytest.raises(ValueError, match=r"world.num_columns=-4: must be an integer >= 0"):
        WORLDS.build("forest", num_columns=-4)


def test_noroom_is_what_a_family_raises_for_a_full_layout():
    with pytest.raises(NoRoom):
        GENERATORS.get("columns_forest")(np.random.default_rng(0), keep_out=5.0, density=[1.0, 1.0])
