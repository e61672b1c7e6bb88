"""Gate openings: a waypoint in a gate is passed by flying through the opening, forwards."""

from __future__ import annotations

import math

import pytest
import torch

from pafl.worlds import load_world
from pafl.worlds.gates import DISC, RECT, GateOpening, Openings


def _one(gate: GateOpening | None, radius: float = 0.3) -> Openings:
    return Openings(torch.tensor([gate.center if gate else (0.0, 0.0, 1.0)]), [gate], radius)


def _step(o: Openings, a, b) -> tuple[bool, float]:
    hit, off = o.reached(torch.tensor([a], dtype=torch.float32), torch.tensor([b], dtype=torch.float32),
                         torch.zeros(1, dtype=torch.long))
    return bool(hit[0]), float(off[0])


def test_circle_gate_inside_outside_and_backwards():
    o = _one(GateOpening.circle("c", (0.0, 0.0, 2.0), 0.0, 0.75))  # traversal along +x
    assert _step(o, (-0.1, 0.5, 2.3), (0.1, 0.5, 2.3)) == (True, pytest.approx(math.hypot(0.5, 0.3), abs=1e-6))
    assert not _step(o, (-0.1, 0.0, 2.8), (0.1, 0.0, 2.8))[0]  # 0.8 m above the centre: through the ring
    assert not _step(o, (0.1, 0.0, 2.0), (-0.1, 0.0, 2.0))[0]  # backwards
    assert not _step(o, (-0.3, 0.0, 2.0), (-0.1, 0.0, 2.0))[0]  # not yet at the plane


def test_rect_gate_open_bottom_under_the_bar_between_the_posts():
    # yaw 90°: traversal along +y, posts at x = ±1, bar at z 2.0 - 0.03 .. 2.0, open down to z 0
    g = GateOpening.rect("r", (5.0, 0.0, 1.0), math.pi / 2, 2.0, 2.0, 0.03)
    assert g.kind == RECT and g.clear_box == pytest.approx((0.985, -1.0, 0.97))
    o = _one(g)
    assert _step(o, (5.9, -0.1, 0.2), (5.9, 0.1, 0.2))[0]  # low and near a post: still through
    assert not _step(o, (6.1, -0.1, 1.0), (6.1, 0.1, 1.0))[0]  # beside the post
    assert not _step(o, (5.0, -0.1, 2.1), (5.0, 0.1, 2.1))[0]  # over the bar
    assert not _step(o, (5.0, -0.1, 1.0), (5.0, -0.05, 1.0))[0]  # short of the plane


def test_a_long_step_through_the_gate_counts_at_its_crossing_point():
    o = _one(GateOpening.circle("c", (0.0, 0.0, 2.0), 0.0, 0.75))
    hit, off = _step(o, (-0.3, -0.6, 2.0), (0.3, 0.6, 2.0))  # crosses at the centre
    assert hit and off == pytest.approx(0.0, abs=1e-6)


def test_point_waypoints_keep_the_sphere():
    o = _one(None, radius=0.3)
    assert _step(o, (-1.0, 0.25, 1.0), (1.0, 0.25, 1.0))[0]
    assert not _step(o, (-1.0, 0.35, 1.0), (1.0, 0.35, 1.0))[0]


def test_racing_mw_names_a_gate_for_every_waypoint():
    case = load_world("racing_mw").case(0)
    kinds = [g.kind for g in case.gates]
    assert kinds == [DISC, RECT, RECT, DISC, RECT, RECT, RECT]
    assert case.target_gates[-1] is None  # the goal is a point
    for w, g in zip(case.waypoints, case.gates):
        assert math.dist(w, g.center) < 0.02


def test_walking_the_guiding_path_passes_every_gate_in_order():
    """The guiding path goes through each gate forwards: walked in 0.2 m steps (10 m/s at 50 Hz) it
    passes every target in order, each within 1 m of path of its arc length (the env's miss margin)."""
    from pafl.experiment import build_env
    from tests.helpers import composed

    env = build_env(composed("experiment=racing_mw_teacher"), num_envs=1)
    s = torch.arange(0.0, float(env.path.length) + 0.2, 0.2).clamp(max=float(env.path.length))
    pts = env.path.point_at(s)
    idx, passed_at = 0, []
    for k in range(1, len(pts)):
        hit, _ = env.openings.reached(pts[k - 1 : k], pts[k : k + 1], torch.tensor([idx]))
        if bool(hit[0]):
            passed_at.append(float(s[k]))
            idx += 1
            if idx == len(env.targets):
                break
        else:
            assert float(s[k]) <= float(env.target_s[idx]) + 1.0, f"target {idx} missed"
    assert idx == len(env.targets)
    assert passed_at == pytest.approx(env.target_s.tolist(), abs=0.25)


def test_case_gates_must_match_waypoints_and_exist(tmp_path):
    from pafl.worlds import WorldError

    base = ("name: t\nbounds: {min: [0, 0, 0], max: [10, 10, 5]}\nobstacles:\n  circle_gates:\n"
            "    - {name: g1, center: [5, 5, 2], yaw_deg: 0, inner_radius: 0.75, outer_radius: 1.0, thickness: 0.03}\n"
            "cases:\n  - {start: [1, 1, 1], goal: [9, 9, 1], waypoints: [[5, 5, 2]], gates: %s}\n")
    f = tmp_path / "m.yaml"
    f.write_text(base % "[g1]")
    assert load_world(str(f)).case(0).gates[0].name == "g1"
    f.write_text(base % "[g2]")
    with pytest.raises(WorldError, match="no gate named"):
        load_world(str(f))
    f.write_text(base % "[g1, g1]")
    with pytest.raises(WorldError, match="2 gates for 1 waypoints"):
        load_world(str(f))
