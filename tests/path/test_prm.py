"""Topological PRM: every shipped case gets a clear path through its waypoints; errors; determinism; cache."""

from __future__ import annotations

import pytest
import torch

import pafl.path.prm as prm
from pafl.path.prm import PathError, PRMConfig, cached_path, plan_path
from pafl.worlds.world import world_from_spec
from tests.helpers import SHIPPED_MAPS, prm_config, shipped_world

CASES = [(name, i) for name in SHIPPED_MAPS for i in range(len(shipped_world(name).cases))]


@pytest.mark.parametrize(("name", "case"), CASES, ids=[f"{n}-{i}" for n, i in CASES])
def test_every_case_gets_a_clear_path_through_its_targets(name, case, guide):
    w = shipped_world(name)
    c = w.case(case)
    path = guide(name, case)
    v = path.vertices
    assert v.dtype == torch.float32 and v.shape[1] == 3 and len(v) >= 2
    torch.testing.assert_close(v[0], torch.tensor(c.start))
    # clear at the contact clearance (and at the planning clearance): every edge and every vertex
    assert w.geometry.segment_clear(v[:-1], v[1:], 0.15).all()
    assert (w.geometry.sdf(v) >= 0.15).all()
    clearance = prm_config(name).clearance
    assert clearance >= 0.15
    assert w.geometry.segment_clear(v[:-1], v[1:], clearance - 1e-4).all()
    assert w.inside_bounds(v).all()
    # through every waypoint, then the goal, in order; target_s is where the path meets them
    targets = torch.tensor(c.targets)
    assert path.target_s.shape == (len(targets),)
    assert (path.target_s[1:] > path.target_s[:-1]).all()
    gap = (v[None, :, :] - targets[:, None, :]).norm(dim=-1)  # (T, K)
    assert (gap.amin(-1) <= 1e-4).all()
    k = gap.argmin(-1)
    assert (k[1:] > k[:-1]).all()
    torch.testing.assert_close(path.cum[k], path.target_s, atol=1e-3, rtol=1e-5)
    assert path.target_s[-1] == pytest.approx(path.length, abs=1e-3)
    # no longer than needed by much: at most 1.5 x the straight line through the targets
    pts = torch.cat((torch.tensor(c.start)[None], targets))
    assert path.length <= 1.5 * float((pts[1:] - pts[:-1]).norm(dim=-1).sum())


def test_deterministic_for_a_seed():
    w = shipped_world("columns")
    a, _ = plan_path(w, w.case(2), PRMConfig(clearance=0.3))
    b, _ = plan_path(w, w.case(2), PRMConfig(clearance=0.3))
    assert len(a.vertices) > 2  # the straight line is blocked: the roadmap was sampled and searched
    assert torch.equal(a.vertices, b.vertices) and torch.equal(a.target_s, b.target_s)


def test_alternatives_are_within_max_ratio():
    w = shipped_world("columns")
    cfg = prm_config("columns")
    path, legs = plan_path(w, w.case(0), cfg)
    assert len(legs) == 1 and len(legs[0]) >= 1
    lengths = [float((p[1:] - p[:-1]).norm(dim=-1).sum()) for p in legs[0]]
    assert lengths[0] == pytest.approx(path.length, rel=1e-5) and lengths == sorted(lengths)
    assert max(lengths) <= cfg.max_ratio * lengths[0] + 1e-4
    for p in legs[0]:
        assert w.geometry.segment_clear(p[:-1], p[1:], cfg.clearance).all()


def _room_world(goal, walls: bool) -> dict:
    """A 10 x 10 x 3 m world with one column between start and goal; optionally a closed box of walls
    (inner space 1 x 1 x 1 m around the goal)."""
    boxes = []
    if walls:
        gx, gy, gz = goal
        for dx, dy, dz, sx, sy, sz in [(-0.6, 0, 0, 0.2, 1.4, 1.4), (0.6, 0, 0, 0.2, 1.4, 1.4),
                                        (0, -0.6, 0, 1.4, 0.2, 1.4), (0, 0.6, 0, 1.4, 0.2, 1.4),
                                        (0, 0, -0.6, 1.4, 1.4, 0.2), (0, 0, 0.6, 1.4, 1.4, 0.2)]:
            boxes.append({"center": [gx + dx, gy + dy, gz + dz], "size": [sx, sy, sz]})
    return {"name": "room", "bounds": {"min": [-5.0, -5.0, 0.0], "max": [5.0, 5.0, 3.0]},
            "obstacles": {"cylinders": [[0.0, 0.0, 0.3, 0.0, 3.0]], "boxes": boxes},
            "cases": [{"name": "c0", "start": [-3.0, 0.0, 1.5], "goal": list(goal)}]}


def test_small_world_plans_around_the_column():
    w = world_from_spec(_room_world((3.0, 0.0, 1.5), walls=False), "room")
    path, _ = plan_path(w, w.case(0), PRMConfig(samples=100))
    assert len(path.vertices) >= 3  # the straight line is blocked by the column
    assert w.geometry.segment_clear(path.vertices[:-1], path.vertices[1:], 0.3).all()


def test_goal_inside_an_obstacle_raises():
    w = world_from_spec(_room_world((0.1, 0.0, 1.5), walls=False), "room")
    with pytest.raises(PathError, match=r"room/c0: the goal .* from an obstacle"):
        plan_path(w, w.case(0))


def test_goal_enclosed_by_walls_raises():
    w = world_from_spec(_room_world((3.0, 0.0, 1.5), walls=True), "room")
    assert float(w.geometry.sdf(torch.tensor([[3.0, 0.0, 1.5]]))) == pytest.approx(0.5)  # free inside
    with pytest.raises(PathError, match="no collision-free path"):
        plan_path(w, w.case(0), PRMConfig(samples=60, attempts=2))


def test_cache_hit_returns_the_same_path_without_planning(tmp_path, monkeypatch):
    w = shipped_world("columns")
    c = w.case(2)
    first = cached_path(w, c, PRMConfig(clearance=0.3), cache_dir=str(tmp_path))
    files = list((tmp_path / "paths").glob("*.pt"))
    assert len(files) == 1 and not list((tmp_path / "paths").glob("*.tmp"))

    def no_planning(*a, **k):
        raise AssertionError("planned again on a cache hit")

    monkeypatch.setattr(prm, "plan_path", no_planning)
    again = cached_path(w, c, PRMConfig(clearance=0.3), cache_dir=str(tmp_path))
    assert torch.equal(again.vertices, first.vertices) and torch.equal(again.target_s, first.target_s)
    # another config is another key
    with pytest.raises(AssertionError, match="planned again"):
        cached_path(w, c, PRMConfig(clearance=0.3, seed=1), cache_dir=str(tmp_path))


def test_cache_dir_defaults_to_pafl_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("PAFL_CACHE", str(tmp_path))
    w = shipped_world("racing")
    cached_path(w, w.case(3))  # a straight, unobstructed case: no roadmap needed
    assert len(list((tmp_path / "paths").glob("racing-case3-*.pt"))) == 1
